//! The wrinkle number that minimizes the energy (issue 10, item 4): from the last state of
//! a simulation (`shellindent simulate CFG --out DIR` leaves `DIR/checkpoint.json`), seeds
//! each m of a range ([`shellindent_sim::seeding`]), converges each to a stable
//! equilibrium at the same depth on the same mesh, and prints the total energy against m
//! with the minimizer, beside the state the loading reached.
//!
//! `cargo run -p shellindent-sim --release --example seed_wrinkles -- DIR M_MIN M_MAX
//! [AMPLITUDE_IN_T] [OUT.csv]`
//!
//! The seed's annulus is the wrinkled zone of the loaded state (envelope definition),
//! widened by a quarter of its width on both sides; its amplitude defaults to 2 t.

use shellindent_sim::run::{loaded_state, newton_options, Checkpoint, InflatedReference};
use shellindent_sim::seeding::seed_and_solve;
use shellindent_sim::solver::{Newton, NewtonOptions};
use shellindent_sim::wrinkles::measure;
use std::io::Write;
use std::time::Instant;

fn fail(msg: String) -> ! {
    eprintln!("seed_wrinkles: {msg}");
    std::process::exit(1);
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 4 {
        fail("usage: seed_wrinkles DIR M_MIN M_MAX [AMPLITUDE_IN_T] [OUT.csv]".into());
    }
    let dir = std::path::Path::new(&args[1]);
    let parse = |s: &str, what: &str| -> usize {
        match s.parse::<usize>() {
            Ok(v) if (2..=200).contains(&v) => v,
            _ => fail(format!("{what} = {s}: expected an integer in 2..=200")),
        }
    };
    let (m0, m1) = (parse(&args[2], "M_MIN"), parse(&args[3], "M_MAX"));
    if m1 < m0 {
        fail(format!("M_MAX = {m1} is below M_MIN = {m0}"));
    }
    let amp_t: f64 = match args.get(4).map(|s| s.parse::<f64>()) {
        None => 2.0,
        Some(Ok(v)) if v.is_finite() && v > 0.0 && v <= 100.0 => v,
        Some(_) => fail(format!(
            "AMPLITUDE_IN_T = {}: expected a number in (0, 100]",
            args[4]
        )),
    };
    let ck = Checkpoint::load(&dir.join("checkpoint.json"))
        .unwrap_or_else(|e| fail(format!("{}: {e}", dir.join("checkpoint.json").display())));
    let cfg = ck.config.clone();
    let (model, x) = loaded_state(&ck).unwrap_or_else(|e| fail(e.to_string()));
    let last = ck
        .steps
        .last()
        .unwrap_or_else(|| fail("checkpoint without steps".into()));
    let reference = InflatedReference::new(&cfg, ck.steps[0].volume);
    let (m_loaded, _) = measure(
        &model,
        &x,
        reference.strain,
        reference.lift,
        reference.volume,
    );
    let Some((li, lo)) = m_loaded.zone_envelope else {
        fail(format!(
            "the last state (δ = {} m) is not wrinkled: no envelope zone to seed (Δ below the onset?)",
            last.depth
        ));
    };
    let w = lo - li;
    let zone = ((li - 0.25 * w).max(0.0), lo + 0.25 * w);
    let s = &cfg.shell;
    let opts = NewtonOptions {
        max_iter: 200,
        ..newton_options(&cfg)
    };
    let mut newton = Newton::new(&model).unwrap_or_else(|e| fail(e));
    let e_loaded = model.energy(&x).0;
    let amplitude = amp_t * s.thickness;
    println!(
        "state of the loading: δ = {:.6e} m, m = {:?}, envelope {:.3e} m, zone ({li:.4}, {lo:.4}) m, E = {e_loaded:.10e} J",
        last.depth, m_loaded.m, m_loaded.amplitude
    );
    println!(
        "seeds: m = {m0}..={m1}, amplitude {amp_t} t on s in ({:.4}, {:.4}) m; nodes {}",
        zone.0,
        zone.1,
        model.n_nodes()
    );
    let mut rows = vec![format!(
        "m_seed,m,energy (J),energy - loaded (J),amplitude (m),iterations,shifts,status,seconds"
    )];
    let mut best: Option<(usize, f64)> = None;
    for m in m0..=m1 {
        let t = Instant::now();
        let r = seed_and_solve(
            &model,
            &mut newton,
            &x,
            m,
            amplitude,
            zone,
            &opts,
            &reference,
        );
        let secs = t.elapsed().as_secs_f64();
        match r {
            Ok(sd) => {
                let mm = sd.measures.m.map(|v| v.to_string()).unwrap_or("-".into());
                println!(
                    "m_seed {m:3}: m = {mm:>3}, E − E_loaded = {:+.6e} J, A = {:.3e} m, {:?} after {} iterations ({} shifts), {secs:.1} s",
                    sd.energy - e_loaded,
                    sd.measures.amplitude,
                    sd.stats.status,
                    sd.stats.iterations,
                    sd.stats.shifts
                );
                rows.push(format!(
                    "{m},{mm},{:.12e},{:.6e},{:.6e},{},{},{:?},{secs:.2}",
                    sd.energy,
                    sd.energy - e_loaded,
                    sd.measures.amplitude,
                    sd.stats.iterations,
                    sd.stats.shifts,
                    sd.stats.status
                ));
                if sd.measures.m == Some(m) && best.is_none_or(|b| sd.energy < b.1) {
                    best = Some((m, sd.energy));
                }
            }
            Err(st) => {
                println!(
                    "m_seed {m:3}: no stable equilibrium: {:?} after {} iterations (residual {:.2e}), {secs:.1} s",
                    st.status, st.iterations, st.residual
                );
                rows.push(format!(
                    "{m},,,,,{},{},{:?},{secs:.2}",
                    st.iterations, st.shifts, st.status
                ));
            }
        }
        std::io::stdout().flush().ok();
    }
    match best {
        Some((m, e)) => println!(
            "minimizer among the seeds that kept their number: m = {m} (E − E_loaded = {:+.6e} J)",
            e - e_loaded
        ),
        None => println!("no seed kept its number"),
    }
    if let Some(out) = args.get(5) {
        let text = rows.join("\n") + "\n";
        if let Err(e) = shellindent_files::write_atomic(std::path::Path::new(out), text.as_bytes())
        {
            fail(format!("{out}: {e}"));
        }
    }
}
