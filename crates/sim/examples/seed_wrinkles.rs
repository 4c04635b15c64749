//! The wrinkle number that minimizes the energy (issue 10, item 4): from the last state of
//! a simulation (`shellindent simulate CFG --out DIR` leaves `DIR/checkpoint.json`), seeds
//! each m of a range ([`shellindent_sim::seeding`]), converges each to a stable
//! equilibrium at the same depth on the same mesh, and prints the total energy against m
//! with the minimizer, beside the state the loading reached.
//!
//! `cargo run -p shellindent-sim --release --example seed_wrinkles -- DIR M_MIN M_MAX
//! [AMPLITUDE_IN_T] [OUT.csv] [ZONE] [STATES_DIR]`
//!
//! ZONE is the seed's annulus: `loaded` (default), the wrinkled zone of the loaded state
//! (envelope definition) widened by a quarter of its width on both sides; `ft`, the
//! tension field's L_I..L_O at the state's depth (`shellindent ft`; also for a loaded state
//! that never wrinkled); or `S0:S1`, geodesic distances in m. The amplitude defaults to 2 t.
//! Each end state is also described on six circles across the annulus (the dominant m ≥ 1
//! of the ring's spectrum and its share of the non-axisymmetric amplitude), which shows a
//! mixed pattern; with STATES_DIR each converged state is written to
//! `STATES_DIR/seed_mM.json` (the DOF vector, for `hop_wrinkles`).

use shellindent_sim::run::{loaded_state, newton_options, Checkpoint, InflatedReference};
use shellindent_sim::seeding::seed_and_solve;
use shellindent_sim::solver::{Newton, NewtonOptions};
use shellindent_sim::wrinkle_mesh::expected;
use shellindent_sim::wrinkles::{measure, RingProfile};
use std::io::Write;
use std::time::Instant;

fn fail(msg: String) -> ! {
    eprintln!("seed_wrinkles: {msg}");
    std::process::exit(1);
}

/// The dominant m ≥ 1 on six circles across `zone`, with its share of Σ_{m≥1} a_m.
fn circles(profiles: &[RingProfile], zone: (f64, f64)) -> String {
    let inside: Vec<&RingProfile> = profiles
        .iter()
        .filter(|p| p.r > zone.0 && p.r < zone.1 && p.spectrum.len() > 2)
        .collect();
    if inside.is_empty() {
        return "no ring in the annulus".into();
    }
    (0..6)
        .map(|j| {
            let p = inside[(j * (inside.len() - 1)) / 5];
            let (m, a) = p.spectrum[1..]
                .iter()
                .enumerate()
                .fold((0, 0.0), |b, (i, &v)| if v > b.1 { (i + 1, v) } else { b });
            let total: f64 = p.spectrum[1..].iter().sum();
            format!(
                "r {:.1} mm: m {m} ({:.0} %)",
                1e3 * p.r,
                100.0 * a / total.max(1e-300)
            )
        })
        .collect::<Vec<_>>()
        .join("; ")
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
    let zone = match args.get(6).map(String::as_str) {
        None | Some("loaded") => {
            if let Some(why) = ck.not_wrinkled() {
                fail(format!(
                    "{}: {why}; no wrinkled zone to seed (ZONE = ft or S0:S1 seeds one anyway)",
                    dir.display()
                ));
            }
            let Some((li, lo)) = m_loaded.zone_envelope else {
                fail(format!(
                    "the last state (δ = {} m) is not wrinkled: no envelope zone to seed (Δ below the onset?); ZONE = ft seeds the tension field's zone",
                    last.depth
                ));
            };
            let w = lo - li;
            ((li - 0.25 * w).max(0.0), lo + 0.25 * w)
        }
        Some("ft") => {
            let mut c = cfg.clone();
            c.indent.depth = last.depth;
            let Some(e) = expected(&c) else {
                fail(format!(
                    "ZONE = ft: the tension field has no wrinkled zone at δ = {} m (below its onset)",
                    last.depth
                ));
            };
            (e.l_inner, e.l_outer)
        }
        Some(z) => {
            let v: Vec<f64> = z.split(':').filter_map(|t| t.parse().ok()).collect();
            let cap = cfg.mesh.cap_angle * cfg.shell.radius;
            if v.len() != 2 || !(v[0] >= 0.0 && v[0] < v[1] && v[1] <= cap) {
                fail(format!(
                    "ZONE = {z}: expected `loaded`, `ft` or S0:S1 with 0 <= S0 < S1 <= {cap} m"
                ));
            }
            (v[0], v[1])
        }
    };
    let states_dir = args.get(7).map(std::path::PathBuf::from);
    if let Some(d) = &states_dir {
        if !d.is_dir() {
            fail(format!("STATES_DIR = {}: not a folder", d.display()));
        }
    }
    let s = &cfg.shell;
    let opts = NewtonOptions {
        max_iter: 200,
        ..newton_options(&cfg)
    };
    let mut newton = Newton::new(&model).unwrap_or_else(|e| fail(e));
    let e_loaded = model.energy(&x).0;
    let amplitude = amp_t * s.thickness;
    println!(
        "state of the loading: δ = {:.6e} m, m = {:?}, envelope {:.3e} m, zone envelope {:?} hoop {:?} m, E = {e_loaded:.10e} J",
        last.depth, m_loaded.m, m_loaded.amplitude, m_loaded.zone_envelope, m_loaded.zone_hoop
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
                    "m_seed {m:3}: m = {mm:>3} ({:.0} % of the power), E − E_loaded = {:+.6e} J, A = {:.3e} m at r = {:.4} m, {:?} after {} iterations ({} shifts, residual {:.2e}), {secs:.1} s",
                    100.0 * sd.measures.m_fraction,
                    sd.energy - e_loaded,
                    sd.measures.amplitude,
                    sd.measures.amplitude_radius,
                    sd.stats.status,
                    sd.stats.iterations,
                    sd.stats.shifts,
                    sd.stats.residual
                );
                let (_, profiles) = measure(
                    &model,
                    &sd.x,
                    reference.strain,
                    reference.lift,
                    reference.volume,
                );
                println!("  circles: {}", circles(&profiles, zone));
                println!(
                    "  energies: stretching {:.9e}, bending {:.9e}, gas work {:.9e} J; zone envelope {:?}, hoop {:?} m",
                    sd.measures.stretching,
                    sd.measures.bending,
                    sd.measures.gas,
                    sd.measures.zone_envelope,
                    sd.measures.zone_hoop
                );
                if let Some(d) = &states_dir {
                    let path = d.join(format!("seed_m{m}.json"));
                    let text = serde_json::to_string(&sd.x).unwrap_or_else(|e| fail(e.to_string()));
                    if let Err(e) = shellindent_files::write_atomic(&path, text.as_bytes()) {
                        fail(format!("{}: {e}", path.display()));
                    }
                }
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
