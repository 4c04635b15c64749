//! Can dynamic relaxation hop between wrinkle numbers (issue 10, item 4)? From the last
//! state of a simulation (`DIR/checkpoint.json`), the same start as `seed_wrinkles` (the
//! state made axisymmetric plus a seed of number M_SEED and amplitude A t on the wrinkled
//! zone widened by a quarter on both sides), relaxed by damped fictitious dynamics
//! ([`shellindent_sim::dynamic_relaxation`]) instead of Newton, then polished by Newton
//! (which must end at a stable state). Prints the trajectory (energy relative to the loaded
//! state, residual, dominant m) and the end state's m and energy.
//!
//! `cargo run -p shellindent-sim --release --example hop_wrinkles -- DIR M_SEED DAMPING
//! [A_IN_T] [MAX_STEPS] [DT] [MASS]` with DAMPING `fire` or a damping ratio ζ (viscous),
//! A = 3, MAX_STEPS = 3000, DT = 0.2 (fire) / 0.5 (viscous), MASS `loaded` (default: the
//! Hessian of the loaded state re-solved by Newton, a stable state of the same depth, so
//! positive definite and unshifted; uncapped it diverged from the seeds tried), `start` (the
//! Hessian of the seeded start shifted by μ|diag| to positive definite), `start-uniform`
//! (shifted by μI on Newton's ladder) or `diagonal` (of the start Hessian). Moves are capped
//! at 0.1 t per step.
//!
//! A hop out of a converged state: with `[START.json]` (a converged, stable state of the same
//! mesh and depth, written by `seed_wrinkles … STATES_DIR`) the start is that state plus a
//! *kick*, the seed pattern of number M_SEED and amplitude A t on the state's own wrinkled
//! zone (widened by a quarter), released from rest; MASS `loaded` then means the Hessian of
//! START (positive definite). As a control, Newton alone is first run from the same kicked
//! start: if it already ends at the new number the kick, not the dynamics, made the hop.

use shellindent_sim::dynamic_relaxation::{relax, Damping, FireParameters, RelaxOptions};
use shellindent_sim::run::{loaded_state, newton_options, Checkpoint, InflatedReference};
use shellindent_sim::seeding::{axisymmetrize, seed};
use shellindent_sim::shell_relaxation::{MassMatrix, ShellLandscape};
use shellindent_sim::solver::{Newton, NewtonOptions};
use shellindent_sim::wrinkles::measure;
use std::io::Write;
use std::time::Instant;

fn fail(msg: String) -> ! {
    eprintln!("hop_wrinkles: {msg}");
    std::process::exit(1);
}

fn number<T: std::str::FromStr>(args: &[String], i: usize, default: T, what: &str) -> T {
    match args.get(i) {
        None => default,
        Some(s) => s
            .parse::<T>()
            .unwrap_or_else(|_| fail(format!("{what} = {s}: not a number"))),
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 4 {
        fail(
            "usage: hop_wrinkles DIR M_SEED fire|ZETA [A_IN_T] [MAX_STEPS] [DT] [MASS] [START.json]"
                .into(),
        );
    }
    let dir = std::path::Path::new(&args[1]);
    let m_seed: usize = number(&args, 2, 0, "M_SEED");
    if !(2..=200).contains(&m_seed) {
        fail(format!("M_SEED = {m_seed}: expected an integer in 2..=200"));
    }
    let fire = args[3] == "fire";
    let damping = if fire {
        Damping::Fire(FireParameters::default())
    } else {
        let z: f64 = number(&args, 3, 0.0, "ZETA");
        if !(z.is_finite() && z > 0.0 && z <= 10.0) {
            fail(format!(
                "ZETA = {}: expected a number in (0, 10] or `fire`",
                args[3]
            ));
        }
        Damping::Viscous { ratio: z }
    };
    let amp_t: f64 = number(&args, 4, 3.0, "A_IN_T");
    let max_steps: usize = number(&args, 5, 3000, "MAX_STEPS");
    let dt: f64 = number(&args, 6, if fire { 0.2 } else { 0.5 }, "DT");
    if !(amp_t > 0.0 && amp_t <= 100.0 && dt > 0.0 && dt <= 2.0 && max_steps > 0) {
        fail("A_IN_T in (0, 100], DT in (0, 2], MAX_STEPS ≥ 1 expected".into());
    }
    let (mass, mass_at_loaded) = match args.get(7).map(String::as_str) {
        None | Some("loaded") => (MassMatrix::Hessian, true),
        Some("start") => (MassMatrix::Hessian, false),
        Some("start-uniform") => (MassMatrix::HessianUniformShift, false),
        Some("diagonal") => (MassMatrix::Diagonal, false),
        Some(s) => fail(format!(
            "MASS = {s}: expected `loaded`, `start`, `start-uniform` or `diagonal`"
        )),
    };
    let ck = Checkpoint::load(&dir.join("checkpoint.json"))
        .unwrap_or_else(|e| fail(format!("{}: {e}", dir.join("checkpoint.json").display())));
    let cfg = ck.config.clone();
    let (model, x) = loaded_state(&ck).unwrap_or_else(|e| fail(e.to_string()));
    let reference = InflatedReference::new(&cfg, ck.steps[0].volume);
    let meas = |y: &[f64]| {
        measure(
            &model,
            y,
            reference.strain,
            reference.lift,
            reference.volume,
        )
        .0
    };
    let start_state: Option<Vec<f64>> = args.get(8).map(|p| {
        let text = std::fs::read_to_string(p).unwrap_or_else(|e| fail(format!("{p}: {e}")));
        let v: Vec<f64> = serde_json::from_str(&text).unwrap_or_else(|e| fail(format!("{p}: {e}")));
        if v.len() != x.len() {
            fail(format!(
                "{p}: {} values, the mesh of {} has {} DOFs",
                v.len(),
                dir.display(),
                x.len()
            ));
        }
        v
    });
    if start_state.is_none() {
        if let Some(why) = ck.not_wrinkled() {
            fail(format!(
                "{}: {why}; no wrinkled zone to seed",
                dir.display()
            ));
        }
    }
    let loaded = meas(start_state.as_deref().unwrap_or(&x));
    let Some((li, lo)) = loaded.zone_envelope else {
        fail("the start state is not wrinkled: no zone to seed".into());
    };
    let w = lo - li;
    let zone = ((li - 0.25 * w).max(0.0), lo + 0.25 * w);
    let s = &cfg.shell;
    let opts = NewtonOptions {
        max_iter: 200,
        ..newton_options(&cfg)
    };
    let mut newton = Newton::new(&model).unwrap_or_else(|e| fail(e));
    let mut xl = x.clone();
    let ls = newton.solve(&model, &mut xl, &opts);
    println!(
        "the loaded state re-solved: {:?} after {} iterations (residual {:.2e}), positive definite Hessian: {}, E − E_loaded = {:+.3e} J",
        ls.status, ls.iterations, ls.residual, ls.stable, model.energy(&xl).0 - model.energy(&x).0
    );
    let e_loaded = model.energy(&x).0;
    let mut y = match &start_state {
        None => seed(
            &model,
            &axisymmetrize(&model, &x),
            m_seed,
            amp_t * s.thickness,
            zone,
        ),
        Some(z) => {
            println!(
                "start: the state of {} (m = {:?}, E − E_loaded = {:+.6e} J), kicked by m = {m_seed} of {amp_t} t",
                args[8],
                loaded.m,
                model.energy(z).0 - e_loaded
            );
            seed(&model, z, m_seed, amp_t * s.thickness, zone)
        }
    };
    if start_state.is_some() {
        let t = Instant::now();
        let mut c = y.clone();
        let cs = newton.solve(&model, &mut c, &opts);
        let cm = meas(&c);
        println!(
            "control, Newton alone from the kicked start: {:?} after {} iterations ({} shifts, residual {:.2e}), stable {}: m = {:?}, E − E_loaded = {:+.6e} J, {:.1} s",
            cs.status,
            cs.iterations,
            cs.shifts,
            cs.residual,
            cs.stable,
            cm.m,
            model.energy(&c).0 - e_loaded,
            t.elapsed().as_secs_f64()
        );
    }
    println!(
        "loaded state: m = {:?}, E = {e_loaded:.10e} J; start: seed m = {m_seed}, {amp_t} t on ({:.4}, {:.4}) m, E − E_loaded = {:+.4e} J; {damping:?}, dt {dt}, mass {mass:?}, {} nodes",
        loaded.m,
        zone.0,
        zone.1,
        model.energy(&y).0 - e_loaded,
        model.n_nodes()
    );
    let t0 = Instant::now();
    let x_mass = match (&start_state, mass_at_loaded) {
        (Some(z), true) => z,
        (None, true) => &xl,
        (_, false) => &y,
    };
    let mut land = ShellLandscape::new(&model, x_mass, mass, &opts).unwrap_or_else(|e| fail(e));
    println!(
        "mass built in {:.1} s (at the loaded state: {mass_at_loaded}; Hessian positive definite: {}, shift {:.3e})",
        t0.elapsed().as_secs_f64(),
        land.start_stable,
        land.shift
    );
    let ro = RelaxOptions {
        damping,
        dt,
        dt_max: if fire { 1.0 } else { dt },
        max_steps,
        rtol: opts.stagnation_tol,
        max_move: 0.1 * s.thickness,
    };
    let t1 = Instant::now();
    let every = (max_steps / 60).max(10);
    let st = relax(&mut land, &mut y, &ro, |k, yk, e, r| {
        if k % every == 0 {
            let mk = meas(yk);
            println!(
                "step {k:6}: E − E_loaded = {:+.6e} J, residual {r:.2e}, m = {:?}, envelope {:.3e} m, {:.0} s",
                e - e_loaded,
                mk.m,
                mk.amplitude,
                t1.elapsed().as_secs_f64()
            );
            std::io::stdout().flush().ok();
        }
    });
    let relaxed = meas(&y);
    println!(
        "relaxation: {:?} after {} steps ({} evaluations, {} resets, largest kinetic energy {:.3e} J, {} moves capped at 0.1 t), residual {:.2e}, E − E_loaded = {:+.6e} J, m = {:?}, {:.1} s",
        st.status,
        st.steps,
        st.evaluations,
        st.resets,
        st.kinetic_max,
        st.limited,
        st.residual,
        st.energy - e_loaded,
        relaxed.m,
        t1.elapsed().as_secs_f64()
    );
    let t2 = Instant::now();
    let ns = newton.solve(&model, &mut y, &opts);
    let fin = meas(&y);
    println!(
        "Newton polish: {:?} after {} iterations (residual {:.2e}, {} shifts), stable {}: m = {:?}, E − E_loaded = {:+.6e} J, envelope {:.3e} m, {:.1} s",
        ns.status,
        ns.iterations,
        ns.residual,
        ns.shifts,
        ns.stable,
        fin.m,
        model.energy(&y).0 - e_loaded,
        fin.amplitude,
        t2.elapsed().as_secs_f64()
    );
}
