//! Phase pinning on a small wrinkled state (examples/small_wrinkling.toml, 2144 nodes, the
//! paper's shell at τ = 52.5 indented to Δ = 4.4 beyond its onset).

use shellindent_sim::config::SimConfig;
use shellindent_sim::run::{loaded_state, newton_options, run};
use shellindent_sim::solver::phase_pinning::rotation_generator;
use shellindent_sim::solver::{Newton, PhasePin};

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The converged wrinkled state x* (unpinned), its pattern turned to first order by
/// φ = 0.02 rad (x* + φ T, mφ = 0.2 rad), solved again with and without the pin: the pinned
/// solve converges with the phase held at φ, its multiplier force (the mesh's lattice
/// torque) is far below the indentation force per DOF, and its force and energy equal the
/// unpinned state's: a turned copy of the same equilibrium.
#[test]
fn pinned_solve_converges_to_a_turned_copy_of_the_equilibrium() {
    let src = include_str!("../../../examples/small_wrinkling.toml");
    let mut cfg = SimConfig::from_toml_str(src).expect("config");
    cfg.solver.phase_pinning = false;
    let res = run(&cfg, None, &mut |_| {}).expect("run");
    let last = res.steps.last().expect("steps");
    assert!(
        res.onset.is_some() && last.wrinkle_m.is_some(),
        "not wrinkled: {last:?}"
    );
    let (model, xs) = loaded_state(&res.checkpoint).expect("state");
    let pole_z = 3 * model.mesh.rings[0][0] + 2;
    let mut opts = newton_options(&cfg);
    opts.rtol = 1e-9;
    let mut newton = Newton::new(&model).expect("factorizer");
    // the reference: x* polished unpinned
    let mut x_ref = xs.clone();
    let s_ref = newton.solve(&model, &mut x_ref, &opts);
    let (e_ref, _) = model.energy(&x_ref);
    let f_ref = -newton.gradient()[pole_z];
    assert!(s_ref.at_stable_equilibrium(), "{s_ref:?}");
    let t = rotation_generator(&model, &x_ref);
    let phi = 0.02;
    let start: Vec<f64> = x_ref.iter().zip(&t).map(|(x, t)| x + phi * t).collect();
    // pinned at the turned phase
    let pin = PhasePin::at(&model, &start).expect("a wrinkled state has a phase");
    let mut x_pin = start.clone();
    let s_pin = newton.solve_pinned(&model, &mut x_pin, &opts, Some(&pin));
    let (e_pin, _) = model.energy(&x_pin);
    let f_pin = -newton.gradient()[pole_z];
    // unpinned from the same start
    let mut x_free = start.clone();
    let s_free = newton.solve(&model, &mut x_free, &opts);
    let (e_free, _) = model.energy(&x_free);
    let phase = |x: &[f64]| {
        let d: Vec<f64> = x.iter().zip(&x_ref).map(|(a, b)| a - b).collect();
        dot(&d, &t) / dot(&t, &t)
    };
    eprintln!(
        "reference {s_ref:?}\n  E {e_ref:.10e} J, F {f_ref:.8e} N\npinned {s_pin:?}\n  E {e_pin:.10e} J, F {f_pin:.8e} N, phase {:.4e} rad\nunpinned {s_free:?}\n  E {e_free:.10e} J, phase {:.4e} rad",
        phase(&x_pin),
        phase(&x_free)
    );
    assert!(s_pin.status.is_success() && s_pin.stable, "{s_pin:?}");
    assert!(s_pin.pin_force > 0.0);
    // the constraint holds, and the phase read with x*'s generator stays φ to the
    // second-order difference of the two generators, (mφ)²/2 = 2 % for m = 10
    let d: Vec<f64> = x_pin.iter().zip(&start).map(|(a, b)| a - b).collect();
    let t0 = pin.generator();
    assert!(dot(&d, t0).abs() < 1e-9 * dot(&d, &d).sqrt() * dot(t0, t0).sqrt());
    assert!(
        (phase(&x_pin) - phi).abs() < 0.05 * phi,
        "{}",
        phase(&x_pin)
    );
    let force_per_dof = f_ref / opts.force_scale;
    assert!(
        s_pin.pin_force < 1e-3 * force_per_dof,
        "multiplier force {:.3e} vs F/(pR²) {force_per_dof:.3e}",
        s_pin.pin_force
    );
    assert!((f_pin - f_ref).abs() < 1e-5 * f_ref, "{f_pin} vs {f_ref}");
    assert!(
        (e_pin - e_ref).abs() < 1e-7 * e_ref.abs(),
        "{e_pin} vs {e_ref}"
    );
}
