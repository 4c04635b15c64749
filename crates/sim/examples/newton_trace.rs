//! Reruns Newton from the last state of a run folder (`DIR/checkpoint.json`) with the
//! solver's trace on (`SHELLINDENT_NEWTON_TRACE`): per iteration the residual, the shift,
//! the relative residual of the linear solve and the accepted line-search step.
//!
//! `cargo run -p shellindent-sim --release --example newton_trace -- DIR [MAX_ITER]`

use shellindent_sim::run::{build_model, Checkpoint};
use shellindent_sim::solver::{Newton, NewtonOptions};

fn fail(msg: String) -> ! {
    eprintln!("newton_trace: {msg}");
    std::process::exit(1);
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let Some(dir) = args.get(1) else {
        fail("usage: newton_trace DIR [MAX_ITER]".into())
    };
    let max_iter = match args.get(2).map(|s| s.parse::<usize>()) {
        None => 20,
        Some(Ok(v)) if (1..=1000).contains(&v) => v,
        Some(_) => fail(format!(
            "MAX_ITER = {}: expected an integer in 1..=1000",
            args[2]
        )),
    };
    let path = std::path::Path::new(dir).join("checkpoint.json");
    let ck = Checkpoint::load(&path).unwrap_or_else(|e| fail(format!("{}: {e}", path.display())));
    let cfg = ck.config.clone();
    let (mut model, pole, _) = build_model(&cfg).unwrap_or_else(|e| fail(e.to_string()));
    if ck.x.len() != model.ndof() {
        fail("checkpoint state does not match the model of its configuration".into());
    }
    if cfg.indent.tip_radius != 0.0 {
        fail("only the point indenter is supported (tip_radius = 0)".into());
    }
    model.fixed[3 * pole + 2] = true;
    let mut x = ck.x.clone();
    let s = &cfg.shell;
    let opts = NewtonOptions {
        force_scale: s.pressure * s.radius * s.radius,
        rtol: cfg.solver.rtol,
        moment_arm: cfg.mesh.h_min,
        max_iter,
        stagnation_tol: 0.0,
        follow_saddle: false,
    };
    std::env::set_var("SHELLINDENT_NEWTON_TRACE", "1");
    let mut newton = Newton::new(&model).unwrap_or_else(|e| fail(e));
    let st = newton.solve(&model, &mut x, &opts);
    println!(
        "{:?} after {} iterations, residual {:.3e}, shifts {}, stable {}",
        st.status, st.iterations, st.residual, st.shifts, st.stable
    );
}
