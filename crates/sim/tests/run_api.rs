//! The run protocol: observer, checkpoint/resume, nonlinear indentation of the paper shell.

#![allow(clippy::field_reassign_with_default, clippy::needless_range_loop)]

use shellindent_sim::config::SimConfig;
use shellindent_sim::run::{run, Progress};

fn small_paper_shell() -> SimConfig {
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

/// Resuming from the checkpoint after step 2 reproduces steps 3..4 of a straight run; the
/// force grows with depth and the observer sees every step.
#[test]
fn checkpoint_resume_reproduces_run() {
    let cfg = small_paper_shell();
    let mut seen = 0;
    let mut after_two: Option<shellindent_sim::run::Checkpoint> = None;
    let full = run(&cfg, None, &mut |p| {
        if let Progress::Step {
            result, checkpoint, ..
        } = p
        {
            seen += 1;
            assert_eq!(checkpoint.steps.last(), Some(result));
            if result.step == 2 {
                after_two = Some(checkpoint.clone());
            }
        }
    })
    .expect("run");
    assert_eq!(seen, 5);
    // resuming from the checkpoint handed to the observer after step 2 gives the same run
    let from_observer = run(&cfg, after_two, &mut |_| {}).expect("resume from observer checkpoint");
    // Forces agree to 1e-6 relative. The inflated state (step 0, δ = 0) carries a force of
    // round-off size (~1e-10 N: the contact reaction at zero depth), so the comparison floor
    // is 1e-6 of the run's largest force rather than an absolute 1e-9 N, which asked for
    // agreement to 1e-15 N (bit level; parallel sums differ in their last digits).
    let scale = full.steps.iter().map(|s| s.force.abs()).fold(0.0, f64::max);
    let agree = |a: f64, b: f64| (a - b).abs() <= 1e-6 * b.abs().max(1e-6 * scale);
    for (a, b) in from_observer.steps.iter().zip(&full.steps) {
        assert!(agree(a.force, b.force), "{} vs {}", a.force, b.force);
    }
    assert_eq!(full.steps.len(), 5);
    for w in full.steps.windows(2) {
        assert!(w[1].force > w[0].force, "{:?}", full.steps);
        assert!(w[1].stats.status.is_success());
    }
    let mut half = cfg.clone();
    half.indent.steps = 2;
    half.indent.depth = cfg.indent.depth / 2.0;
    let first = run(&half, None, &mut |_| {}).expect("run");
    let dir = std::env::temp_dir().join(format!("shellindent-ck-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("ck.json");
    // the checkpoint of the shallower run (half the depth in half the steps) continues to
    // the full depth: only [indent] depth and steps differ
    first.checkpoint.save(&path).expect("save");
    let ck = shellindent_sim::run::Checkpoint::load(&path).expect("load");
    // the [solver] controls may change on resume (here an iteration limit no solve reaches)
    let mut cfg_resume = cfg.clone();
    cfg_resume.solver.max_iter += 10;
    let resumed = run(&cfg_resume, Some(ck), &mut |_| {}).unwrap_or_else(|e| panic!("resume: {e}"));
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(resumed.steps.len(), 5);
    for (a, b) in resumed.steps.iter().zip(&full.steps) {
        assert!((a.depth - b.depth).abs() < 1e-15);
        assert!(agree(a.force, b.force), "{} vs {}", a.force, b.force);
    }
    // a checkpoint of another configuration is refused
    let mut other = cfg.clone();
    other.shell.pressure *= 2.0;
    assert!(run(&other, Some(resumed.checkpoint.clone()), &mut |_| {}).is_err());
    // a continuation onto another spacing renumbers the recorded steps: the half run's
    // ends δ/4, δ/2 (steps 1, 2 of 2) are steps 2, 4 of 8 to δ, and steps 5..8 follow; the
    // depths recorded are kept and the states at 3δ/4 and δ are the straight run's
    let mut finer = cfg.clone();
    finer.indent.steps = 8;
    let refined = run(&finer, Some(first.checkpoint.clone()), &mut |_| {})
        .unwrap_or_else(|e| panic!("re-spaced resume: {e}"));
    let numbers: Vec<usize> = refined.steps.iter().map(|s| s.step).collect();
    assert_eq!(numbers, [0, 2, 4, 5, 6, 7, 8], "{:?}", refined.steps);
    for (a, b) in refined.steps.iter().zip(&first.steps) {
        assert_eq!(a.depth, b.depth);
        assert_eq!(a.force, b.force);
    }
    for (k, full_k) in [(6, 3), (8, 4)] {
        let a = refined.steps.iter().find(|s| s.step == k).expect("step");
        let b = &full.steps[full_k];
        assert!(
            (a.depth - b.depth).abs() <= 1e-15 * b.depth,
            "{} {}",
            a.depth,
            b.depth
        );
        assert!(agree(a.force, b.force), "{} vs {}", a.force, b.force);
    }
    // where a recorded step end would lie inside a new step followed by more records the
    // mapping is refused (δ/4 inside the first of 3 steps to δ), and so is a depth below
    // the last recorded one
    let mut thirds = cfg.clone();
    thirds.indent.steps = 3;
    match run(&thirds, Some(full.checkpoint.clone()), &mut |_| {}) {
        Err(e) => assert!(e.to_string().contains("cannot be re-spaced"), "{e}"),
        Ok(_) => panic!("a step end inside a new step is refused"),
    }
    let mut shallower = cfg.clone();
    shallower.indent.depth = cfg.indent.depth / 2.0;
    match run(&shallower, Some(full.checkpoint.clone()), &mut |_| {}) {
        Err(e) => assert!(e.to_string().contains("beyond [indent] depth"), "{e}"),
        Ok(_) => panic!("a depth below the recorded one is refused"),
    }
}

/// Every geometry / edge condition runs through the protocol: the force is positive and
/// grows with depth, every state is converged.
#[test]
fn sphere_and_edge_conditions_run() {
    use shellindent_sim::config::{EdgeCondition, Geometry};
    let mut base = SimConfig::default();
    base.shell.thickness = 1e-2;
    base.shell.pressure = 1e6;
    base.mesh.h_min = 0.03;
    base.mesh.r_fine = 0.1;
    base.mesh.h_max = 0.12;
    base.mesh.growth = 0.3;
    base.indent.depth = 2e-3;
    base.indent.steps = 2;
    base.stability.track = false;
    let mut cases = vec![];
    let mut c = base.clone();
    c.mesh.geometry = Geometry::Sphere;
    cases.push(c);
    for edge in [EdgeCondition::Pinned, EdgeCondition::Clamped] {
        let mut c = base.clone();
        c.mesh.cap_angle = 1.0;
        c.mesh.edge = edge;
        c.mesh.edge_follows_inflation = false;
        cases.push(c);
    }
    for c in cases {
        let r = run(&c, None, &mut |_| {}).expect("run");
        assert_eq!(r.steps.len(), 3);
        assert!(
            r.steps.iter().all(|s| s.stats.status.is_success()),
            "{:?}",
            r.steps
        );
        assert!(
            r.steps[1].force > 0.0 && r.steps[2].force > r.steps[1].force,
            "{:?} {:?}",
            c.mesh,
            r.steps
        );
    }
}

/// A rigid spherical tip much smaller than the bending length acts as a point load:
/// same stiffness within 1 % (small indentation of the paper shell).
#[test]
fn small_spherical_tip_matches_point_indenter() {
    let mut cfg = small_paper_shell();
    cfg.indent.depth = 1e-5;
    cfg.indent.steps = 1;
    cfg.solver.rtol = 1e-12;
    cfg.solver.stagnation_rtol = 1e-10;
    let point = run(&cfg, None, &mut |_| {}).expect("point");
    let mut tip = cfg.clone();
    tip.indent.tip_radius = 0.3 * cfg.mesh.h_min;
    let sphere = run(&tip, None, &mut |_| {}).expect("tip");
    let (fp, ft) = (point.steps[1].force, sphere.steps[1].force);
    println!("point {fp:.6e} N, tip {ft:.6e} N");
    assert!(fp > 0.0 && (ft / fp - 1.0).abs() < 1e-2, "{fp} {ft}");
}

/// A solve cut by `solver.max_iter` keeps its descent (`solver.max_continuations`): with two
/// Newton iterations per solve, too few for any load step of this run, and no halving
/// allowed, each step goes on from the cut solve's last iterate at the same depth and ends at
/// the equilibrium of the uncut run (same depths, forces to 1e-6, states to the residual's
/// reach); the cut solves descend and are never recorded. Without continuations the same cut
/// run fails.
#[test]
fn a_cut_solve_continues_to_the_uncut_equilibrium() {
    let mut cfg = small_paper_shell();
    cfg.indent.steps = 2;
    let full = run(&cfg, None, &mut |_| {}).expect("uncut run");
    let most = full.steps.iter().map(|s| s.stats.iterations).max();
    assert!(
        most > Some(2),
        "the uncut solves need more than 2 iterations: {most:?}"
    );
    let mut cut_cfg = cfg.clone();
    cut_cfg.solver.max_iter = 2;
    cut_cfg.solver.max_halvings = 0;
    cut_cfg.solver.max_continuations = 50;
    // with one iteration per solve and the continued starts extrapolated along the descent
    // (solver.extrapolate_cuts), where the energy falls
    let mut extrapolated_cfg = cut_cfg.clone();
    extrapolated_cfg.solver.max_iter = 1;
    extrapolated_cfg.solver.extrapolate_cuts = true;
    for cut_cfg in [cut_cfg.clone(), extrapolated_cfg] {
        let (mut continued, mut continuations) = (0, 0);
        let cut = run(&cut_cfg, None, &mut |p| {
            if let Progress::Cut {
                extrapolation: Some(e),
                ..
            } = p
            {
                assert!(e.factor >= 1.0 && e.energy_change < 0.0, "{e:?}");
            }
            if let Progress::Solve { kind, stats, .. } = p {
                if kind.starts_with("step (max_iter reached") {
                    continued += 1;
                    assert_eq!(
                        stats.status,
                        shellindent_sim::solver::NewtonStatus::MaxIterations
                    );
                    // a descent: the energy does not rise (beyond the line search's round-off)
                    assert!(stats.energy_change <= 1e-9, "{stats:?}");
                }
                if kind == "continued step" {
                    continuations += 1;
                }
            }
        })
        .unwrap_or_else(|e| panic!("cut run with continuations: {e}"));
        assert!(
            continued >= 2 && continuations >= 2,
            "{continued} cut, {continuations} continued"
        );
        assert_eq!(cut.steps.len(), full.steps.len());
        // forces to 1e-6 of the largest (the inflated state's is of round-off size, ~1e-10 N)
        let scale = full.steps.iter().map(|s| s.force.abs()).fold(0.0, f64::max);
        for (a, b) in cut.steps.iter().zip(&full.steps) {
            assert!(a.stats.status.is_success(), "recorded: {:?}", a.stats);
            assert_eq!(a.depth, b.depth);
            // the record carries the whole chain's iterations: more than one solve's limit
            assert!(
                a.stats.iterations > cut_cfg.solver.max_iter,
                "step {}: {:?}",
                a.step,
                a.stats
            );
            assert!(
                (a.force - b.force).abs() <= 1e-6 * scale,
                "step {}: F {} vs {}",
                a.step,
                a.force,
                b.force
            );
        }
        // the states: the largest displacement difference against the largest displacement
        let du = cut
            .x
            .iter()
            .zip(&full.x)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        let u = full
            .x
            .iter()
            .zip(&full.model.x_ref)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            du <= 1e-6 * u,
            "max |x_cut - x_full| = {du:e} m of max |u| = {u:e} m"
        );
    }
    let mut none = cut_cfg.clone();
    none.solver.max_continuations = 0;
    assert!(
        run(&none, None, &mut |_| {}).is_err(),
        "without continuations the cut run fails"
    );
}

/// A solve cut by `max_iter` far from any equilibrium is not continued (module
/// `run::descent_continuation`: its residual above 1e-2 of the force scale and not fallen a
/// hundredfold), and the log says why; the step halves instead, the solves cut nearer the
/// equilibrium are continued, and the run ends at the uncut run's force. One load step of
/// 15 mm on the small cap with one Newton iteration per solve: measured, the first solve ends
/// at residual 2.9e-2 and is refused, the half step (7.5 mm) and then 15 mm are reached by
/// continued cuts.
#[test]
fn a_cut_solve_far_from_equilibrium_is_not_continued() {
    let mut cfg = small_paper_shell();
    cfg.indent.depth = 1.5e-2;
    cfg.indent.steps = 1;
    let full = run(&cfg, None, &mut |_| {}).expect("uncut run");
    cfg.solver.max_iter = 1;
    cfg.solver.max_continuations = 200;
    let (mut refused, mut continued) = (Vec::new(), 0);
    let cut = run(&cfg, None, &mut |p| {
        if let Progress::Solve {
            kind, stats, depth, ..
        } = p
        {
            if kind.contains("not continued") {
                refused.push((kind, depth, stats));
            }
            if kind.starts_with("step (max_iter reached: the next solve continues") {
                continued += 1;
            }
        }
    })
    .expect("cut run");
    assert!(
        !refused.is_empty() && continued > 0,
        "{continued} continued"
    );
    for (kind, depth, st) in &refused {
        // the rule's inputs, checked here: a fall of the energy, a residual neither near
        // equilibrium nor fallen a hundredfold
        assert!(kind.contains("the residual neither fell"), "{kind}");
        assert!(st.energy_change < 0.0, "{st:?}");
        assert!(
            st.residual > 1e-2 && st.residual > 1e-2 * st.start_residual,
            "{st:?}"
        );
        assert!(*depth > full.steps[0].depth);
    }
    // the step was halved below its target, then reached it
    assert!(cut.steps.len() > full.steps.len(), "a sub-step recorded");
    let (a, b) = (
        cut.steps.last().expect("cut run steps"),
        full.steps.last().expect("uncut run steps"),
    );
    assert_eq!(a.depth, b.depth);
    assert!(
        (a.force - b.force).abs() <= 1e-6 * b.force.abs(),
        "F {} vs {}",
        a.force,
        b.force
    );
}
