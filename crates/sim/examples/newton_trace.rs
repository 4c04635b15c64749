//! Reruns Newton from the last state of a run folder (`DIR/checkpoint.json`) with the
//! solver's trace on (`SHELLINDENT_NEWTON_TRACE`): per iteration the residual, the shift,
//! the relative residual of the linear solve and the accepted line-search step; then, per
//! ring, the dominant azimuthal harmonic of the start state and of the change the solve
//! made, with their phases (a change in quadrature with the wrinkles is a rotation of the
//! pattern).
//!
//! `cargo run -p shellindent-sim --release --example newton_trace -- DIR [MAX_ITER]`

use shellindent_sim::run::{loaded_state, newton_options, Checkpoint};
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
    let (model, mut x) = loaded_state(&ck).unwrap_or_else(|e| fail(e.to_string()));
    let x_start = x.clone();
    let opts = NewtonOptions {
        max_iter,
        stagnation_tol: 0.0,
        ..newton_options(&cfg)
    };
    std::env::set_var("SHELLINDENT_NEWTON_TRACE", "1");
    let mut newton = Newton::new(&model).unwrap_or_else(|e| fail(e));
    let st = newton.solve(&model, &mut x, &opts);
    println!(
        "{:?} after {} iterations, residual {:.3e}, shifts {}, stable {}",
        st.status, st.iterations, st.residual, st.shifts, st.stable
    );
    // where did the solve move the state? per ring: the dominant azimuthal harmonic of the
    // vertical displacement of the start state and of the change, and their phases
    println!("ring r [m]   m   start amplitude  phase   change amplitude  phase (rad, of m)");
    for ring in model.mesh.rings.iter().step_by(4) {
        let p0 = model.mesh.nodes[ring[0]];
        let r = (p0[0] * p0[0] + p0[1] * p0[1]).sqrt();
        if r < 1e-9 {
            continue;
        }
        let harmonic = |f: &dyn Fn(usize) -> f64, m: f64| {
            let (mut c, mut s) = (0.0, 0.0);
            for &i in ring {
                let q = model.mesh.nodes[i];
                let phi = q[1].atan2(q[0]);
                c += f(i) * (m * phi).cos();
                s += f(i) * (m * phi).sin();
            }
            let k = 2.0 / ring.len() as f64;
            ((c * c + s * s).sqrt() * k, s.atan2(c))
        };
        let w0 = |i: usize| x_start[3 * i + 2] - model.x_ref[3 * i + 2];
        let dw = |i: usize| x[3 * i + 2] - x_start[3 * i + 2];
        let (m, a0, ph0) = (2..=(ring.len() / 2).min(30))
            .map(|m| {
                let (a, ph) = harmonic(&w0, m as f64);
                (m, a, ph)
            })
            .fold((0, 0.0, 0.0), |b, c| if c.1 > b.1 { c } else { b });
        let (a1, ph1) = harmonic(&dw, m as f64);
        println!("{r:10.4} {m:3} {a0:16.3e} {ph0:7.3} {a1:18.3e} {ph1:7.3}");
    }
}
