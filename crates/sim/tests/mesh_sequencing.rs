//! Mesh sequencing (`run::mesh_transfer`): a run's last state carried onto a finer mesh of
//! the same shell and converged there is the finer mesh's own equilibrium (the state of its
//! straight run from the undeformed shell), and the run goes on from it; other shells are
//! refused with one line.

#![allow(clippy::field_reassign_with_default)]

use shellindent_sim::config::SimConfig;
use shellindent_sim::run::mesh_transfer::carry;
use shellindent_sim::run::{run, Checkpoint, RunError};

/// The small cap of `run_api` (0.3 rad, h 1 mm at the pole to 1.5 cm), below the onset.
fn fine() -> SimConfig {
    let mut cfg = SimConfig::default();
    cfg.mesh.cap_angle = 0.3;
    cfg.mesh.h_min = 1e-3;
    cfg.mesh.r_fine = 5e-3;
    cfg.mesh.h_max = 1.5e-2;
    cfg.indent.depth = 2e-3;
    cfg.indent.steps = 4;
    cfg.stability.track = false;
    cfg
}

/// The same shell on a mesh twice as coarse.
fn coarse() -> SimConfig {
    let mut cfg = fine();
    cfg.mesh.h_min = 2e-3;
    cfg.mesh.r_fine = 1e-2;
    cfg.mesh.h_max = 3e-2;
    cfg
}

fn max_deflection(ck: &Checkpoint) -> f64 {
    let (model, x) = shellindent_sim::run::loaded_state(ck).expect("model");
    (0..model.n_nodes())
        .map(|i| {
            let d: f64 = (0..3)
                .map(|c| (x[3 * i + c] - model.x_ref[3 * i + c]).powi(2))
                .sum();
            d.sqrt()
        })
        .fold(0.0, f64::max)
}

/// The coarse run to 1 mm (2 steps) carried onto the fine mesh: the carried state is solved
/// at 1 mm, the run goes on to 2 mm; F at both depths and max|u| at 2 mm are those of the
/// fine mesh's straight run (to 1e-6 relative: the Newton tolerance is 1e-8 of pR², the
/// meshes' F differ by 2e-3), not the coarse mesh's.
#[test]
fn a_carried_state_converges_to_the_fine_meshs_equilibrium() {
    let mut c = coarse();
    c.indent.depth = 1e-3;
    c.indent.steps = 2;
    let coarse_run = run(&c, None, &mut |_| {}).expect("coarse run");
    let straight = run(&fine(), None, &mut |_| {}).expect("fine run");
    let carried = carry(
        &coarse_run.checkpoint,
        &fine(),
        "the coarse run",
        &mut |_| {},
    )
    .expect("carry");
    assert_eq!(carried.nodes.0, coarse_run.model.n_nodes());
    assert_eq!(carried.nodes.1, straight.model.n_nodes());
    assert!(carried.nodes.1 > 2 * carried.nodes.0, "{:?}", carried.nodes);
    let at = |steps: &[shellindent_sim::run::StepResult], d: f64| {
        steps
            .iter()
            .find(|s| (s.depth - d).abs() < 1e-12)
            .map(|s| s.force)
            .expect("depth recorded")
    };
    let f_carried = carried.checkpoint.steps.last().expect("last").force;
    let f_fine = at(&straight.steps, 1e-3);
    let f_coarse = at(&coarse_run.steps, 1e-3);
    println!("F(1 mm): carried {f_carried}, fine {f_fine}, coarse {f_coarse}");
    assert!(
        (f_carried / f_fine - 1.0).abs() < 1e-6,
        "{f_carried} vs {f_fine}"
    );
    assert!(
        (f_coarse / f_fine - 1.0).abs() > 1e-4,
        "the meshes must differ to tell"
    );
    let last = carried.checkpoint.steps.last().expect("last");
    assert!(
        last.stats.stable && last.stats.status.is_success(),
        "{last:?}"
    );
    let went_on = run(&fine(), Some(carried.checkpoint), &mut |_| {}).expect("resume");
    let (a, b) = (
        went_on.steps.last().expect("a"),
        straight.steps.last().expect("b"),
    );
    assert_eq!(a.depth, b.depth);
    assert!(
        (a.force / b.force - 1.0).abs() < 1e-6,
        "{} vs {}",
        a.force,
        b.force
    );
    let (ua, ub) = (
        max_deflection(&went_on.checkpoint),
        max_deflection(&straight.checkpoint),
    );
    assert!((ua / ub - 1.0).abs() < 1e-6, "{ua} vs {ub}");
}

#[test]
fn other_shells_and_depths_are_refused_in_one_line() {
    let mut c = coarse();
    c.indent.depth = 5e-4;
    c.indent.steps = 1;
    let ck = run(&c, None, &mut |_| {}).expect("coarse run").checkpoint;
    let refused = |cfg: SimConfig, ck: &Checkpoint, what: &str| {
        let e = carry(ck, &cfg, "DIR", &mut |_| {}).expect_err(what);
        let msg = e.to_string();
        assert!(matches!(e, RunError::Checkpoint(_)), "{msg}");
        assert!(msg.contains(what) && !msg.contains('\n'), "{msg}");
    };
    let mut f = fine();
    f.shell.radius = 2.0;
    refused(f, &ck, "shell.radius = 1 in DIR, 2 here");
    let mut f = fine();
    f.shell.thickness = 2e-4;
    refused(f, &ck, "shell.thickness");
    let mut f = fine();
    f.shell.pressure = 5e4;
    refused(f, &ck, "shell.pressure");
    let mut f = fine();
    f.mesh.cap_angle = 0.25;
    refused(f, &ck, "mesh.cap_angle");
    let mut f = fine();
    f.symmetry.sectors = 5;
    refused(f, &ck, "symmetry.sectors");
    let mut f = fine();
    f.indent.depth = 4e-4;
    refused(f, &ck, "beyond [indent] depth");
    let mut only_inflated = ck.clone();
    only_inflated.steps.truncate(1);
    refused(fine(), &only_inflated, "no loaded state");
}
