//! Reference check of the Rust side of bench/sweeps.sh (kept in bench/ as
//! `sweeps_refcheck.rs`; to run it, copy it to crates/theory/examples/refcheck.rs and
//! `cargo run --release -p shellindent-theory --example refcheck`).
//! Prints F (and C, L_I, L_O) at the depths of bench/REFERENCE.md, and compares
//! `MembraneSolution::profiles` with `MembraneSolution::state` at Δ = 4 (profiles reads the
//! unknowns (Z, ω, σ) as if they were (Z, W, U): its Ψ, σ_rr, σ_θθ, u_r are wrong).
use shellindent_theory::membrane::MembraneShell;
use shellindent_theory::Model;
use shellindent_theory::tension_field::TensionField;
fn main() {
    let m = MembraneShell::default();
    let mut prev = None;
    for d in [1.0, 2.0, 4.0, 10.0, 20.0] {
        let s = m.solve_depth(d, prev.as_ref()).expect("axisym");
        println!("{{\"model\":\"axisym\",\"delta\":{d},\"F\":{:.15e}}}", s.force);
        prev = Some(s);
    }
    let t = TensionField::default();
    let mut prev = None;
    for d in [3.0, 5.0, 10.0, 100.0, 1000.0] {
        let s = t.solve_depth(d, prev.as_ref()).expect("tension field");
        println!(
            "{{\"model\":\"tension_field\",\"delta\":{d},\"F\":{:.15e},\"C\":{:.15e},\"L_I\":{:.15e},\"L_O\":{:.15e}}}",
            s.force, s.c, s.l_inner, s.l_outer
        );
        prev = Some(s);
    }
    let s = m.solve_depth(4.0, None).expect("axisym");
    let p = s.profiles_for(0.3);
    for &r in &[0.1f64, 0.5, 1.0, 2.0, 4.0] {
        let i = (0..p.rho.len())
            .min_by(|&a, &b| (p.rho[a] - r).abs().total_cmp(&(p.rho[b] - r).abs()))
            .unwrap_or(0);
        let st = s.state(p.rho[i]);
        println!(
            "Δ = 4, ρ = {:.4}: profiles() Ψ {:.6} σ_rr {:.6} σ_θθ {:.6} | state() Ψ {:.6} σ_rr {:.6} σ_θθ {:.6}",
            p.rho[i], p.psi[i], p.sigma_rr[i], p.sigma_tt[i], st[2], st[3], st[4]
        );
    }
}
