//! The lowest eigenpairs of the whole shell's Hessian at the last state of a run
//! (`DIR/checkpoint.json`) or at an iterate a run handed over (`DIR/cut_state.json`, written
//! by `shellindent simulate` for a solve cut by `max_iter`, see `run::Progress::Cut`): per
//! mode its eigenvalue (lumped metric, Pa/m), its dominant azimuthal number and where it
//! lives (the ring of largest normal amplitude, its radius and the radii holding half of the
//! mode's power), beside the state's own residual and energy. Shift-invert Lanczos on the
//! Cholesky factor ([`shellindent_sim::stability::analyse`]); a state whose Hessian is not
//! positive definite is reported as such with its eigenpairs below zero.
//!
//! `cargo run -p shellindent-sim --release --example state_modes -- DIR [cut] [COUNT]`
//! (COUNT eigenpairs, default 4, at most 20).

use shellindent_sim::modes::lumped_metric;
use shellindent_sim::run::{loaded_state, newton_options, Checkpoint};
use shellindent_sim::solver::Factorizer;
use shellindent_sim::spectrum::ring_spectra;
use shellindent_sim::stability::{analyse, normal_component};
use std::time::Instant;

fn fail(msg: String) -> ! {
    eprintln!("state_modes: {msg}");
    std::process::exit(1);
}

/// A cut iterate as `simulate` writes it.
#[derive(serde::Deserialize)]
struct CutState {
    step: usize,
    depth: f64,
    x: Vec<f64>,
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: state_modes DIR [cut] [COUNT]";
    let dir = std::path::Path::new(args.get(1).unwrap_or_else(|| fail(usage.into())));
    let cut = args.get(2).is_some_and(|a| a == "cut");
    let count = match args
        .get(if cut { 3 } else { 2 })
        .map(|s| s.parse::<usize>())
    {
        None => 4,
        Some(Ok(c)) if (1..=20).contains(&c) => c,
        Some(_) => fail(format!("COUNT: expected an integer in 1..=20 ({usage})")),
    };
    let path = dir.join("checkpoint.json");
    let ck = Checkpoint::load(&path).unwrap_or_else(|e| fail(format!("{}: {e}", path.display())));
    let (model, mut x) = loaded_state(&ck).unwrap_or_else(|e| fail(e.to_string()));
    let last = ck.steps.last().unwrap_or_else(|| fail("no steps".into()));
    let (mut label, mut depth) = (format!("step {}", last.step), last.depth);
    if cut {
        let p = dir.join("cut_state.json");
        let text =
            std::fs::read_to_string(&p).unwrap_or_else(|e| fail(format!("{}: {e}", p.display())));
        let c: CutState =
            serde_json::from_str(&text).unwrap_or_else(|e| fail(format!("{}: {e}", p.display())));
        if c.x.len() != x.len() {
            fail(format!(
                "{}: {} values, the model has {}",
                p.display(),
                c.x.len(),
                x.len()
            ));
        }
        (x, label, depth) = (c.x, format!("cut iterate of step {}", c.step), c.depth);
    }
    let delta = shellindent_sim::tables::scales(&ck.config)
        .map(|sc| sc.depth_to_dimensionless(depth))
        .unwrap_or(f64::NAN);
    let t0 = Instant::now();
    let mut g = vec![0.0; model.ndof()];
    let mut h = vec![0.0; model.pattern.nnz()];
    let (e, _) = model.assemble(&x, &mut g, &mut h);
    let opts = newton_options(&ck.config);
    let residual = (0..g.len())
        .filter(|&d| !model.fixed[d])
        .map(|d| {
            if model.is_angle(d) {
                g[d].abs() / opts.moment_arm
            } else {
                g[d].abs()
            }
        })
        .fold(0.0, f64::max)
        / opts.force_scale;
    println!(
        "{label}: Δ = {delta:.4}, energy {e:.6e} J, residual {residual:.3e} of the force scale"
    );
    let mut fact = Factorizer::new(&model).unwrap_or_else(|e| fail(e));
    let spd = fact.factorize(&model, &h);
    println!("unshifted Cholesky: positive definite {spd}");
    let metric = lumped_metric(&model);
    let (stab, ep) = analyse(&model, &mut fact, &h, &metric, count, spd)
        .unwrap_or_else(|e| fail(format!("eigen-solve: {e:?}")));
    println!(
        "{} Lanczos steps, {:.0} s; mode: eigenvalue (Pa/m), dominant m (share of power), ring of largest amplitude r (m), r range of the central half of its power",
        stab.lanczos_steps,
        t0.elapsed().as_secs_f64()
    );
    for (k, (l, v)) in ep.values.iter().zip(&ep.vectors).enumerate() {
        let sp = ring_spectra(&model.mesh, &normal_component(&model, v), 40);
        // power per ring (sum over m ≥ 0 of a_m², weighted by the ring's circumference)
        let power: Vec<(f64, f64, usize)> = sp
            .iter()
            .map(|s| {
                let p: f64 = s.amplitude.iter().map(|a| a * a).sum::<f64>() * s.r;
                let m = (1..s.amplitude.len())
                    .max_by(|&a, &b| s.amplitude[a].total_cmp(&s.amplitude[b]))
                    .unwrap_or(0);
                (s.r, p, m)
            })
            .collect();
        let total: f64 = power.iter().map(|p| p.1).sum();
        let mut acc = 0.0;
        let (mut r25, mut r75) = (f64::NAN, f64::NAN);
        for p in &power {
            acc += p.1;
            if r25.is_nan() && acc >= 0.25 * total {
                r25 = p.0;
            }
            if r75.is_nan() && acc >= 0.75 * total {
                r75 = p.0;
            }
        }
        let peak = power.iter().max_by(|a, b| a.1.total_cmp(&b.1)).copied();
        let m = shellindent_sim::stability::azimuthal_number(&model, v);
        println!(
            "mode {k}: {l:.4e}, m {:?}, peak at r {:.4} (ring's own m {}), half of the power in r {r25:.4}..{r75:.4}",
            m,
            peak.map(|p| p.0).unwrap_or(f64::NAN),
            peak.map(|p| p.2).unwrap_or(0)
        );
    }
}
