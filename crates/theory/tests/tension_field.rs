//! The tension-field (wrinkled) model against independent truth: a scipy computation of
//! the same free-boundary problem in its own variables (`bench/ref_ft.py`, numbers in
//! `bench/REFERENCE.md`), the onset of the axisymmetric model, the large-Δ asymptotes of
//! the SI, and the continuity of the radial displacement integrated numerically.

mod reference;

use shellindent_theory::asymptotics::{asymptotes, Constants};
use shellindent_theory::membrane::MembraneShell;
use shellindent_theory::quadrature::simpson;
use shellindent_theory::tension_field::{TensionField, TensionFieldSolution};
use shellindent_theory::Model;

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

/// F, C, L_I, L_O at Δ = 3, 5, 10, 100, 1000 against `bench/ref_ft_default.jsonl`
/// (`bench/ref_ft.py`, tol 1e-8; REFERENCE.md section D), each quantity at 3× its measured
/// worst error (below).
#[test]
fn matches_the_independent_computation() {
    let ft = TensionField::default();
    let mut prev: Option<TensionFieldSolution> = None;
    let refs = reference::lines("ref_ft_default.jsonl");
    assert!(refs.len() >= 4);
    let mut worst: f64 = 0.0;
    for r in &refs {
        let d = reference::num(r, "Delta");
        let s = ft.solve_depth(d, prev.as_ref()).expect("converges");
        for (got, key, measured) in [
            (s.force, "F", MEASURED_F),
            (s.c, "C", MEASURED_C),
            (s.l_inner, "L_I", MEASURED_L_I),
            (s.l_outer, "L_O", MEASURED_L_O),
        ] {
            let want = reference::num(r, key);
            let e = rel(got, want);
            eprintln!("Δ = {d}: {key} = {got} vs {want}, rel {e:.2e}");
            worst = worst.max(e);
            assert!(e < 3.0 * measured, "Δ = {d}: {key} = {got} vs {want}");
        }
        prev = Some(s);
    }
    eprintln!("tension field: worst relative error {worst:.2e}");
}

/// The worst measured relative errors at the default tol 1e-6 over the reference depths, with
/// the secant predictor of the sweeps (issue 11: a sweep steps from its last two solutions on a
/// coarsened mesh; the worst is Δ = 5, reached from Δ = 3). They follow the stated meaning of
/// `--tol` (F ≈ tol/100, L_O ≈ tol/10, L_I ≈ tol); each is asserted at 3×. (Before the
/// predictor, cold starts on the initial mesh gave 1.5e-10 for all four.)
const MEASURED_F: f64 = 4.8e-9;
const MEASURED_C: f64 = 5.4e-8;
const MEASURED_L_O: f64 = 2.4e-8;
const MEASURED_L_I: f64 = 6.3e-7;

/// Radial displacement: the tensile regions give u_r = ρΨ' − νΨ − ρZ; across the annulus
/// it is integrated here by Simpson's rule from u_r' = C/ρ − Z'²/2 − Z (SI eq. Uwrink),
/// independently of the closed-form closure condition imposed in the solver.
fn displacement_jump(s: &TensionFieldSolution, nu: f64) -> f64 {
    let (li, lo) = (s.l_inner, s.l_outer);
    let u_inner = {
        let p = s.profiles_with(nu, 4);
        // The core's last mesh node is at L_I.
        let i = p
            .rho
            .iter()
            .position(|&r| (r - li).abs() < 1e-9 * li)
            .expect("node at L_I");
        p.u_r[i]
    };
    let n = 20_000;
    // Geometric nodes: the integrand has C/ρ; substitute ρ = L_I e^u.
    let (u0, u1) = (0.0, (lo / li).ln());
    let g = |u: f64| {
        let r = li * u.exp();
        // Central differences of the mean shape (a cubic in the annulus: exact but for
        // rounding, and a step of 1e-4 ρ keeps that below 1e-8).
        let h = 1e-4 * r;
        let slope = (s.mean_shape(r + h) - s.mean_shape(r - h)) / (2.0 * h);
        (s.c / r - 0.5 * slope * slope - s.mean_shape(r)) * r
    };
    let u_at_lo = u_inner + simpson(g, u0, u1, n);
    let size = simpson(|u| g(u).abs(), u0, u1, n);
    let p = s.profiles_with(nu, 4);
    let j = p
        .rho
        .iter()
        .rposition(|&r| (r - lo).abs() < 1e-9 * lo)
        .expect("node at L_O");
    // Relative to the size of the terms that cancel in the displacement balance.
    (u_at_lo - p.u_r[j]).abs() / (1.0 + u_inner.abs() + size)
}

#[test]
fn radial_displacement_is_continuous_and_hoop_stress_tensile() {
    let ft = TensionField::default();
    // The 200-point sweep of the benchmark (`examples/sweeps.rs`, `shellindent ft --sweep
    // 2.6:1000:200 --log`).
    let deltas: Vec<f64> = (0..200)
        .map(|i| 2.6 * (1000.0f64 / 2.6).powf(i as f64 / 199.0))
        .collect();
    for (d, s) in deltas.iter().zip(ft.sweep(&deltas)) {
        let s = s.expect("converges");
        let jump = displacement_jump(&s, 0.3);
        assert!(
            jump < 1e-6,
            "Δ = {d}: u_r jumps by {jump:e} across the annulus"
        );
        let (inner, outer) = s.tensile_hoop_minimum();
        assert!(
            inner > -1e-6 && outer > -1e-6,
            "Δ = {d}: σ_θθ min {inner:e}, {outer:e}"
        );
        // In the annulus σ_θθ = 0 by construction, and σ_rr = C/ρ > 0.
        assert!(s.c > 0.0);
    }
}

#[test]
fn wrinkled_zone_closes_on_the_onset() {
    let onset = MembraneShell::default().onset(1e-10).expect("converges");
    let ft = TensionField::default();
    let start = ft.solve_depth(2.7, None).expect("converges");
    let mut widths = vec![];
    let mut prev = start;
    for eps in [1e-1, 1e-2, 1e-3] {
        let s = ft
            .solve_depth(onset.delta_c + eps, Some(&prev))
            .expect("converges");
        let mid = 0.5 * (s.l_inner + s.l_outer);
        widths.push(s.l_outer - s.l_inner);
        assert!(
            (mid - onset.rho_c).abs() < 3.0 * eps.sqrt(),
            "ε = {eps}: mid {mid} vs ρ_c {}",
            onset.rho_c
        );
        prev = s;
    }
    // The annulus shrinks like (Δ − Δ_c)^{1/2}: a factor ≈ √10 per decade.
    for w in widths.windows(2) {
        let ratio = w[0] / w[1];
        assert!((2.5..4.0).contains(&ratio), "widths {widths:?}");
    }
    assert!((prev.l_inner - onset.rho_c).abs() < 0.05 && (prev.l_outer - onset.rho_c).abs() < 0.05);
}

#[test]
fn approaches_the_large_indentation_asymptotes() {
    let c = Constants::compute();
    let ft = TensionField::default();
    let deltas = [10.0, 100.0, 1000.0, 10000.0];
    let sols: Vec<TensionFieldSolution> = ft
        .sweep(&deltas)
        .into_iter()
        .map(|s| s.expect("converges"))
        .collect();
    let mut prev_err = [f64::INFINITY; 4];
    for (d, s) in deltas.iter().zip(&sols) {
        let (li, lo, cc, f) = asymptotes(&c, *d);
        let err = [
            rel(s.l_outer, lo),
            rel(s.l_inner, li),
            rel(s.force, f),
            rel(s.c, cc),
        ];
        eprintln!("Δ = {d}: relative distance to the asymptotes (L_O, L_I, F, C) = {:.2e} {:.2e} {:.2e} {:.2e}", err[0], err[1], err[2], err[3]);
        for k in 0..4 {
            assert!(
                err[k] < prev_err[k],
                "Δ = {d}: not approaching ({err:?} after {prev_err:?})"
            );
        }
        // Measured distances (L_O, L_I, F, C): 1.67e-2, 1.17e-2, 1.94e-3, 5.19e-3 at Δ = 1e3
        // and 4.76e-3, 1.56e-3, 2.34e-4, 6.76e-4 at Δ = 1e4; bounds 2× those.
        let bound = match *d as i64 {
            1000 => Some([3.4e-2, 2.4e-2, 3.9e-3, 1.04e-2]),
            10000 => Some([9.6e-3, 3.2e-3, 4.7e-4, 1.36e-3]),
            _ => None,
        };
        if let Some(b) = bound {
            for k in 0..4 {
                assert!(err[k] < b[k], "Δ = {d}: {err:?} vs bounds {b:?}");
            }
        }
        prev_err = err;
    }
}
