//! The loading path on one sector (`[symmetry] sectors = m`, `run::sectors`): the sector
//! run's states are equilibria of the whole shell (symmetric criticality) with the same
//! force, stable on the whole shell below the onset; its force agrees with the whole-shell
//! run of the ordinary mesh; beyond the onset it wrinkles with the imposed m; bad input.

#![allow(clippy::field_reassign_with_default)]

use shellindent_sim::config::{Geometry, SimConfig};
use shellindent_sim::model::ShellModel;
use shellindent_sim::run::{run, Progress};
use shellindent_sim::solver::Factorizer;

fn small(sectors: usize) -> SimConfig {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/small_wrinkling.toml"
    ))
    .expect("examples/small_wrinkling.toml");
    let mut cfg = SimConfig::from_toml_str(&text).expect("config");
    cfg.symmetry.sectors = sectors;
    cfg
}

/// The whole shell's residual at `x` (max |∂E/∂x| over its free DOFs, angles by the
/// element size, over pR²), its indenter force −∂E/∂z_pole, and whether its Hessian is
/// positive definite.
fn whole_shell_check(model: &ShellModel, x: &[f64], pole: usize, arm: f64) -> (f64, f64, bool) {
    let n = x.len();
    let mut g = vec![0.0; n];
    let mut h = vec![0.0; model.pattern.nnz()];
    model.assemble(x, &mut g, &mut h);
    let nn = model.n_nodes();
    let r = (0..n)
        .filter(|&d| !model.fixed[d])
        .map(|d| {
            if d >= 3 * nn {
                g[d].abs() / arm
            } else {
                g[d].abs()
            }
        })
        .fold(0.0, f64::max)
        / (model.pressure * model.mesh.radius.powi(2));
    let mut fact = Factorizer::new(model).expect("factorizer");
    (r, -g[3 * pole + 2], fact.factorize(model, &h))
}

/// small_wrinkling (τ = 52.5, 0.15 rad cap, 4 steps to Δ = 4.4) with 10 sectors: at every
/// recorded depth the expanded sector state is an equilibrium of the whole shell on the same
/// mesh (residual at the run's tolerance), whose reaction is the recorded force to 1e-8;
/// below the onset the whole shell's Hessian is positive definite there. The run's onset
/// lies between Δ = 2.2 and 4.4 and the last state is wrinkled with m = 10 (the whole
/// shell's run wrinkles with m = 10 too). Below the onset the force is the whole-shell run's
/// on the ordinary (not m-fold) mesh within 1 % (two meshes of the same sizing).
#[test]
fn sector_states_are_whole_shell_equilibria() {
    let cfg = small(10);
    let mut states: Vec<(usize, f64, f64, Vec<f64>)> = vec![];
    let mut model: Option<ShellModel> = None;
    let res = run(&cfg, None, &mut |p| {
        if let Progress::Step {
            result,
            model: m,
            checkpoint,
        } = p
        {
            states.push((
                result.step,
                result.depth,
                result.force,
                checkpoint.x.clone(),
            ));
            model.get_or_insert_with(|| m.clone());
        }
    })
    .expect("sector run");
    assert_eq!(states.len(), 5);
    let mut model = model.expect("model");
    // the pole: the node on the axis at the top
    let pole = (0..model.n_nodes())
        .max_by(|&a, &b| model.mesh.nodes[a][2].total_cmp(&model.mesh.nodes[b][2]))
        .expect("nodes");
    let pole_z = 3 * pole + 2;
    model.fixed[pole_z] = true;
    let arm = cfg.mesh.h_min;
    let onset = res.onset.as_ref().expect("the sector run wrinkled");
    assert_eq!(onset.method, "sector seed");
    for (step, depth, force, x) in &states[1..] {
        let (r, f, pd) = whole_shell_check(&model, x, pole, arm);
        eprintln!(
            "step {step}: whole-shell residual {r:.2e}, F {f:.9e} vs sector {force:.9e} N, whole-shell Hessian positive definite {pd}"
        );
        assert!(r < 1e-7, "step {step}: whole-shell residual {r:e}");
        assert!(
            (f - force).abs() < 1e-8 * force.abs(),
            "step {step}: {f} vs {force}"
        );
        if *depth < onset.stable_depth * (1.0 + 1e-9) {
            assert!(
                pd,
                "step {step}: not stable on the whole shell below the onset"
            );
        }
    }
    let sc = shellindent_sim::tables::scales(&cfg).expect("scales");
    let delta_c = sc.depth_to_dimensionless(onset.depth);
    assert!((2.2..=4.41).contains(&delta_c), "Δ_c {delta_c}");
    let last = res.steps.last().expect("steps");
    let me = last.measures.as_ref().expect("measures");
    assert_eq!(me.m, Some(10), "{me:?}");
    assert!(me.amplitude > 0.5 * cfg.shell.thickness, "{me:?}");
    // the ordinary whole-shell mesh below the onset
    let mut whole = small(0);
    whole.indent.depth = 2.0 * cfg.indent.depth / 4.0;
    whole.indent.steps = 2;
    whole.stability.track = false;
    let w = run(&whole, None, &mut |_| {}).expect("whole-shell run");
    let (fw, fs) = (w.steps[2].force, res.steps[2].force);
    assert!((w.steps[2].depth - res.steps[2].depth).abs() < 1e-12);
    eprintln!("Δ_c {delta_c:.3}; below the onset: sector {fs} N, whole-shell run on the ordinary mesh {fw} N");
    assert!((fs / fw - 1.0).abs() < 0.01, "sector {fs} N, whole {fw} N");
}

/// `[symmetry] sectors` out of range or with what a sector cannot carry: one line naming
/// the key before any work; a sector checkpoint does not resume another symmetry.
#[test]
fn bad_sector_input_is_refused_in_one_line() {
    let one_line = |cfg: &SimConfig, what: &str| {
        let e = run(cfg, None, &mut |_| {})
            .expect_err("refused")
            .to_string();
        assert!(
            e.contains("symmetry.sectors") && e.contains(what) && !e.contains('\n'),
            "{e}"
        );
    };
    one_line(&small(1), "2..=400");
    one_line(&small(401), "2..=400");
    let mut c = small(7);
    c.mesh.geometry = Geometry::Sphere;
    one_line(&c, "whole sphere");
    // a tip is carried (sector tests in tests/sector_tip.rs); bad radii are refused as for
    // the whole shell
    for a in [-1e-3, f64::NAN, 2.0] {
        let mut c = small(7);
        c.indent.tip_radius = a;
        let e = run(&c, None, &mut |_| {}).expect_err("refused").to_string();
        assert!(e.contains("indent.tip_radius") && !e.contains('\n'), "{e}");
    }
    let mut c = small(7);
    c.imperfection.amplitude = 1e-5;
    one_line(&c, "imperfection");
    // the TOML key is parsed and checked
    let e = SimConfig::from_toml_str("[symmetry]\nsectors = 1\n").expect_err("refused");
    assert!(e.to_string().contains("symmetry.sectors"), "{e}");
    assert!(SimConfig::from_toml_str("[symmetry]\nsector = 7\n").is_err());
    // a checkpoint of 10 sectors is not one of 5
    let mut c = small(10);
    c.indent.steps = 1;
    c.indent.depth /= 4.0;
    let mut ck = None;
    run(&c, None, &mut |p| {
        if let Progress::Step { checkpoint, .. } = p {
            ck = Some(checkpoint.clone());
        }
    })
    .expect("run");
    c.symmetry.sectors = 5;
    let e = run(&c, ck, &mut |_| {}).expect_err("refused").to_string();
    assert!(e.contains("configuration differs"), "{e}");
}

/// The τ = 26.2 sector example parses, with 7 sectors on the hemisphere and a rounded tip.
#[test]
fn the_tau26_sector_example_parses() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/paper_tau26_sectors.toml"
    ))
    .expect("examples/paper_tau26_sectors.toml");
    let cfg = SimConfig::from_toml_str(&text).expect("config");
    assert_eq!(cfg.symmetry.sectors, 7);
    assert!((cfg.mesh.cap_angle - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
    // its tip: several pole elements wide, well below ℓ_p = R (pR/Et)^{1/2}
    let s = &cfg.shell;
    let l_p = s.radius * (s.pressure * s.radius / (s.young * s.thickness)).sqrt();
    let a = cfg.indent.tip_radius;
    assert!(
        a > 4.0 * cfg.mesh.h_min && a < 0.02 * l_p,
        "a = {a} m, ℓ_p = {l_p} m"
    );
}
