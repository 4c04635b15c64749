//! What a wrinkle mesh resolves, before any solve (issue 10, item 2): builds the mesh of a
//! simulation config and prints its node and triangle counts, triangle angles, and, on
//! rings across the wrinkled zone the theory expects at the final depth (`L_I`, `L_O` of
//! `shellindent ft`, `m*` of `shellindent wrinkles`), the nodes per wavelength `2πr/m`
//! along the ring (`n_k/m`) for m = m* and for the largest m asked for, and the ring
//! spacing.
//!
//! `cargo run -p shellindent-sim --release --example wrinkle_mesh_report -- CONFIG.toml [M_MAX]`

use shellindent_sim::config::SimConfig;
use shellindent_sim::run::build_model;
use shellindent_sim::wrinkle_mesh::expected;

fn fail(msg: String) -> ! {
    eprintln!("wrinkle_mesh_report: {msg}");
    std::process::exit(1);
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let Some(path) = args.get(1) else {
        fail("usage: wrinkle_mesh_report CONFIG.toml [M_MAX]".into())
    };
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| fail(format!("{path}: {e}")));
    let cfg = SimConfig::from_toml_str(&text).unwrap_or_else(|e| fail(format!("{path}: {e}")));
    let (model, _, _) = build_model(&cfg).unwrap_or_else(|e| fail(e.to_string()));
    let mesh = &model.mesh;
    let q = mesh.quality();
    println!(
        "nodes {}, triangles {}, rings {}, angles {:.1}..{:.1} deg, edges {:.3e}..{:.3e} m",
        mesh.n_nodes(),
        q.n_tris,
        mesh.rings.len(),
        q.min_angle_deg,
        q.max_angle_deg,
        q.min_edge,
        q.max_edge
    );
    let Some(e) = expected(&cfg) else {
        println!("no wrinkles expected at the final depth (below the onset)");
        return;
    };
    let m_max: f64 = match args.get(2).map(|s| s.parse::<f64>()) {
        None => 1.6 * e.m,
        Some(Ok(v)) if v.is_finite() && v >= 1.0 => v,
        Some(_) => fail(format!("M_MAX = {}: expected a number >= 1", args[2])),
    };
    println!(
        "expected at Δ = {:.4}: L_I = {:.4e} m, L_O = {:.4e} m, m* = {:.3}; M_MAX = {m_max:.2}",
        e.delta, e.l_inner, e.l_outer, e.m
    );
    println!(
        "s (m)  s/L_O  nodes_on_ring  per_wavelength(m*)  per_wavelength(M_MAX)  ring_spacing (m)"
    );
    let mut worst = f64::INFINITY;
    for k in 1..mesh.rings.len() - 1 {
        let s = mesh.ring_s[k];
        let n = mesh.rings[k].len() as f64;
        let inside = s >= e.l_inner && s <= e.l_outer;
        if inside {
            worst = worst.min(n / m_max);
        }
        let every = (mesh.rings.len() / 40).max(1);
        if k % every == 0 || (inside && n / m_max < 12.0) {
            println!(
                "{s:.5}  {:.3}  {n}  {:.1}  {:.1}  {:.3e}",
                s / e.l_outer,
                n / e.m,
                n / m_max,
                mesh.ring_s[k + 1] - s
            );
        }
    }
    println!("fewest nodes per wavelength at M_MAX on a ring in L_I..L_O: {worst:.2}");
}
