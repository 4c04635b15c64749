//! The rigid spherical tip on one sector (`[symmetry] sectors` with `indent.tip_radius > 0`):
//! below the onset the sector run is the whole shell's solution with the same tip on the same
//! mesh, its contact force is the reaction at the clamped edge (force balance), it resumes
//! from its checkpoint, and as the tip shrinks its force tends to the point indenter's at the
//! order that the contact geometry predicts.

#![allow(clippy::field_reassign_with_default)]

use shellindent_sim::config::SimConfig;
use shellindent_sim::model::ShellModel;
use shellindent_sim::pure_m::sector_model;
use shellindent_sim::run::sectors::tip_at;
use shellindent_sim::run::{newton_options, run, Checkpoint, Progress, RunResult};
use shellindent_sim::solver::Newton;

/// The paper's shell (τ = 52.5) on a 0.3 rad cap with a fine pole, `m` sectors, tip `a`.
fn fine_pole(m: usize, a: f64, h_min: f64, depth: f64) -> SimConfig {
    let mut cfg = SimConfig::default();
    cfg.mesh.cap_angle = 0.3;
    cfg.mesh.h_min = h_min;
    cfg.mesh.r_fine = 5e-3;
    cfg.mesh.h_max = 1.5e-2;
    cfg.indent.depth = depth;
    cfg.indent.steps = 2;
    cfg.indent.tip_radius = a;
    cfg.stability.track = false;
    cfg.symmetry.sectors = m;
    cfg
}

/// The z-reactions of the clamped edge, Σ ∂E/∂z over its nodes, at `x` (tip as in `model`).
fn edge_reaction(model: &ShellModel, x: &[f64]) -> f64 {
    let mut g = vec![0.0; x.len()];
    let mut h = vec![0.0; model.pattern.nnz()];
    model.assemble(x, &mut g, &mut h);
    let e = model.mesh.edge_ring();
    model.mesh.rings[e].iter().map(|&i| g[3 * i + 2]).sum()
}

/// The largest distance from the axis of a node in contact with the tip of `r`'s model.
fn contact_radius(r: &RunResult) -> f64 {
    let tip = r.model.tip.expect("a tip");
    (0..r.model.n_nodes())
        .filter(|&i| {
            tip.node_terms([r.x[3 * i], r.x[3 * i + 1], r.x[3 * i + 2]])
                .is_some()
        })
        .map(|i| r.x[3 * i].hypot(r.x[3 * i + 1]))
        .fold(0.0, f64::max)
}

/// Below the onset (Δ = 2.1, τ = 52.5; wrinkling starts near Δ 3.3 on such caps) a 10-sector
/// run with a 4 mm tip (contact over ~4 rings) is the whole shell's equilibrium with the same
/// tip on the same m-fold mesh, solved independently (the whole-shell `ShellModel`, no
/// reduction, from its own inflation; at each quarter of δ the point indenter's equilibrium,
/// then the tip's from it): F and every coordinate agree
/// to 1e-6 relative. The contact force is the change of the clamped edge's z-reaction
/// since inflation (the net pressure force on a cap depends only on its fixed edge, so
/// F = Σ_edge ∂E/∂z(δ) − Σ_edge ∂E/∂z(0); asserted to 1e-6 of F). Resumed from the checkpoint
/// of its first step, the run ends where the straight run ends.
#[test]
fn sector_tip_run_is_the_whole_shell_solution_with_that_tip() {
    let (a, depth) = (4e-3, 1e-2);
    let mut cfg = fine_pole(10, a, 2.5e-4, depth);
    cfg.solver.rtol = 1e-10;
    cfg.solver.stagnation_rtol = 1e-9;
    let mut first: Option<Checkpoint> = None;
    let res = run(&cfg, None, &mut |p| {
        if let Progress::Step { checkpoint, .. } = p {
            if checkpoint.steps.len() == 2 {
                first = Some(checkpoint.clone());
            }
        }
    })
    .expect("sector run with a tip");
    let last = res.steps.last().expect("steps");
    assert!((last.depth - depth).abs() < 1e-12);
    let c_r = contact_radius(&res);
    assert!(
        c_r > 3.0 * cfg.mesh.h_min,
        "contact to r = {c_r:.3e} m only"
    );

    // the whole shell on the same mesh: inflation, then the tip at δ/2 and δ
    let (c, pole, q) = sector_model(&cfg, 10).expect("sector model");
    let mut full = c.full.clone();
    let opts = newton_options(&cfg);
    let mut x = c.expand(&q);
    let mut newton = Newton::new(&full).expect("newton");
    let st = newton.solve(&full, &mut x, &opts);
    assert!(st.at_stable_equilibrium(), "{st:?}");
    let z0 = x[3 * pole + 2];
    let ck = &res.checkpoint;
    assert!((z0 - ck.z_inflated).abs() < 1e-12, "{z0} {}", ck.z_inflated);
    let reaction0 = edge_reaction(&full, &x);
    let mut before: Option<Vec<f64>> = None;
    for k in 1..=4 {
        // guess: for the first quarter the point indenter's equilibrium (pole held), then
        // the secant through the last two states
        let d = depth * k as f64 / 4.0;
        let now = x.clone();
        if let Some(b) = &before {
            for (v, w) in x.iter_mut().zip(b) {
                *v += *v - w;
            }
        } else {
            full.fixed[3 * pole + 2] = true;
            x[3 * pole + 2] = z0 - d;
            let st = newton.solve(&full, &mut x, &opts);
            assert!(
                st.at_stable_equilibrium(),
                "whole shell, point load: {st:?}"
            );
            full.fixed[3 * pole + 2] = false;
        }
        full.tip = tip_at(&cfg, z0, d);
        let st = newton.solve(&full, &mut x, &opts);
        assert!(
            st.at_stable_equilibrium(),
            "whole shell, tip, quarter {k}: {st:?}"
        );
        before = Some(now);
    }
    let tip = full.tip.expect("tip");
    let fw = tip.force(&x);
    let dx = x[..3 * full.n_nodes()]
        .iter()
        .zip(&res.x)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!(
        "tip {a} m, contact to r = {c_r:.3e} m: sector F {:.10e} N, whole shell {fw:.10e} N, max |Δx| {dx:.2e} m",
        last.force
    );
    assert!((last.force / fw - 1.0).abs() < 1e-6, "{} {fw}", last.force);
    assert!(dx < 1e-6 * depth, "max |Δx| {dx:.3e} m");

    // force balance at the sector run's state
    let reaction = edge_reaction(&full, &res.x);
    let balance = reaction - reaction0;
    eprintln!("edge reaction change {balance:.10e} N");
    assert!(
        (balance / last.force - 1.0).abs() < 1e-6,
        "{balance} {}",
        last.force
    );

    // resumed from step 1
    let resumed = run(&cfg, first, &mut |_| {}).expect("resumed");
    let end = resumed.steps.last().expect("steps");
    assert!((end.depth - depth).abs() < 1e-12 && end.step == 2);
    // (the resumed run may sub-step step 2 otherwise: the same equilibrium to the tolerance)
    assert!(
        (end.force / last.force - 1.0).abs() < 1e-8,
        "{} {}",
        end.force,
        last.force
    );
}

/// As the tip radius a → 0 the force at a fixed depth tends to the point indenter's. Away
/// from the tip this cap's near field is a cone (the contact radius c ≈ a sin α grows in
/// proportion to a, α ≈ 0.2 rad here), and a sphere tangent to that cone has its lowest
/// point a(1/cos α − 1) above the cone's apex: the tip at depth δ acts as a point load at
/// δ + a(1/cos α − 1), so F_tip/F_point − 1 ≈ (d ln F/d ln δ) a(1/cos α − 1)/δ, first order in
/// a (the plate-like near field of a bending-dominated contact would give a faster decay).
/// Asserted on a 10-sector cap with 0.25 mm pole elements at Δ = 2.1: F_tip > F_point, the
/// observed order between halvings of a in [0.7, 1.4], and the measured difference within a
/// factor 2 of the cone estimate (α from the measured contact radius, d ln F/d ln δ from the
/// point runs at δ and 0.9 δ).
#[test]
fn a_shrinking_tip_tends_to_the_point_indenter() {
    let (h, depth) = (2.5e-4, 1e-2);
    let point = |d: f64| {
        run(&fine_pole(10, 0.0, h, d), None, &mut |_| {})
            .expect("point")
            .steps
            .last()
            .expect("steps")
            .force
    };
    let f0 = point(depth);
    let slope = (f0 / point(0.9 * depth)).ln() / (1.0f64 / 0.9).ln();
    let mut rel = vec![];
    for a in [8e-3, 4e-3, 2e-3] {
        let r = run(&fine_pole(10, a, h, depth), None, &mut |_| {}).expect("tip");
        let f = r.steps.last().expect("steps").force;
        let c = contact_radius(&r);
        let alpha = (c / a).asin();
        let estimate = slope * a * (1.0 / alpha.cos() - 1.0) / depth;
        let e = f / f0 - 1.0;
        eprintln!(
            "a {a:.0e} m: F {f:.8e} N, F/F_point − 1 = {e:.4e}, contact r {c:.3e} m (α {alpha:.3}), cone estimate {estimate:.4e}"
        );
        assert!(e > 0.0, "a = {a}: {f} vs point {f0}");
        assert!(
            e / estimate > 0.5 && e / estimate < 2.0,
            "a = {a}: {e} vs {estimate}"
        );
        rel.push(e);
    }
    let orders: Vec<f64> = rel.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    eprintln!("d ln F/d ln δ {slope:.3}; observed orders {orders:?}");
    for o in &orders {
        assert!((0.7..1.4).contains(o), "orders {orders:?}");
    }
}
