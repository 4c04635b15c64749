//! The energy against the wrinkle number on pure-m states (issue 10, item 4), m imposed by
//! cyclic symmetry ([`shellindent_sim::pure_m`]): for each m of a range, the shell of CFG is
//! meshed with m-fold symmetry (the same sizing for every m; the ring counts rounded to
//! multiples of m), one sector is loaded from the undeformed shell to the configured depth
//! with the m-seed, and the states at the recorded depths are written to
//! `OUTDIR/energy_against_m.csv` (rewritten whole after each m), with the stability of each
//! pure-m state on the whole shell. At the end, per depth, the discrete minimum of E and
//! the vertex of the parabola through it and its neighbours (m_min), beside the theory's m*
//! and its prefactor (`shellindent wrinkles`).
//!
//! `cargo run -p shellindent-sim --release --example energy_against_m -- CFG M_LO M_HI OUTDIR
//! [--step K] [--deltas D1,D2,..] [--amplitude A_T] [--no-full-check] [--full-eigen]`
//!
//! `--deltas`: dimensionless depths Δ to record (default: the configured final depth);
//! `--amplitude`: seed amplitude in thicknesses (default 0.5); `--no-full-check` skips the
//! factorization of the whole shell's Hessian; `--full-eigen` adds, where it is not
//! positive definite, its lowest eigenvalue and the mode's m (Lanczos). Energies in J, force in N and in pℓ_p²,
//! lengths in ℓ_p.

use shellindent_sim::config::SimConfig;
use shellindent_sim::pure_m::{load_pure_m, PureMOptions, PureMState};
use shellindent_theory::energies::energies;
use shellindent_theory::tension_field::TensionField;
use shellindent_theory::{Model, Scales};
use std::time::Instant;

fn fail(msg: String) -> ! {
    eprintln!("energy_against_m: {msg}");
    std::process::exit(1);
}

const HEADER: &str = "m,delta,depth_m,sector_nodes,full_nodes,E_total_J,E_stretch_J,E_bend_J,E_gas_J,E_axisym_J,E_minus_axisym_J,axisym_amplitude_t,F_N,F_pl2,L_I_hoop,L_I_env,L_O_hoop,L_O_env,amplitude_t,dominant_m,m_fraction,newton_status,stable_full,lowest_eig,lowest_mode_m,loading_its,wall_s";

fn row(s: &PureMState, sc: &Scales, t: f64, wall: f64) -> String {
    let l = |v: Option<(f64, f64)>, i: usize| {
        v.map(|z| {
            format!(
                "{:.6}",
                sc.radius_to_dimensionless(if i == 0 { z.0 } else { z.1 })
            )
        })
        .unwrap_or_else(|| "nan".into())
    };
    let me = &s.measures;
    let (stable, eig, mode) = match &s.full {
        None => ("unchecked".to_string(), "nan".to_string(), "".to_string()),
        Some(f) => (
            f.stable.to_string(),
            f.lowest
                .map(|l| format!("{:e}", l.0))
                .unwrap_or("nan".into()),
            f.lowest
                .and_then(|l| l.1)
                .map(|m| m.to_string())
                .unwrap_or_default(),
        ),
    };
    format!(
        "{},{:.6},{:.6e},{},{},{:.12e},{:.12e},{:.12e},{:.12e},{:.12e},{:.6e},{:.4},{:.9e},{:.6},{},{},{},{},{:.4},{},{:.3},{:?},{},{},{},{},{:.1}",
        s.m,
        s.delta,
        s.depth,
        s.nodes.0,
        s.nodes.1,
        s.total,
        s.energies.0,
        s.energies.1,
        s.energies.2,
        s.axisymmetric_total,
        s.total - s.axisymmetric_total,
        s.axisymmetric_amplitude / t,
        s.force,
        sc.force_to_dimensionless(s.force),
        l(me.zone_hoop, 0),
        l(me.zone_envelope, 0),
        l(me.zone_hoop, 1),
        l(me.zone_envelope, 1),
        me.amplitude / t,
        me.m.map(|m| m.to_string()).unwrap_or_default(),
        me.m_fraction,
        s.stats.status,
        stable,
        eig,
        mode,
        s.iterations,
        wall
    )
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: energy_against_m CFG M_LO M_HI OUTDIR [--step K] [--deltas D1,D2] [--amplitude A_T] [--no-full-check] [--full-eigen]";
    if args.len() < 5 {
        fail(usage.into());
    }
    let text = std::fs::read_to_string(&args[1])
        .unwrap_or_else(|e| fail(format!("cannot read {}: {e}", args[1])));
    let cfg = SimConfig::from_toml_str(&text).unwrap_or_else(|e| fail(format!("{}: {e}", args[1])));
    let int = |s: &str, what: &str, lo: usize| -> usize {
        match s.parse::<usize>() {
            Ok(v) if (lo..=400).contains(&v) => v,
            _ => fail(format!("{what} = {s}: expected an integer in {lo}..=400")),
        }
    };
    let (m_lo, m_hi) = (int(&args[2], "M_LO", 2), int(&args[3], "M_HI", 2));
    if m_hi < m_lo {
        fail(format!("M_HI = {m_hi} is below M_LO = {m_lo}"));
    }
    let out = std::path::PathBuf::from(&args[4]);
    let sc = cfg
        .shell
        .scales()
        .unwrap_or_else(|e| fail(format!("{}: {e}", args[1])));
    let mut step = 1;
    let mut deltas = vec![sc.depth_to_dimensionless(cfg.indent.depth)];
    let mut opts = PureMOptions {
        seed_amplitude_t: 0.5,
        full_check: true,
        full_eigen: false,
    };
    let mut i = 5;
    while i < args.len() {
        let val = || {
            args.get(i + 1)
                .unwrap_or_else(|| fail(format!("{} needs a value", args[i])))
        };
        match args[i].as_str() {
            "--step" => {
                step = int(val(), "--step", 1);
                i += 1;
            }
            "--deltas" => {
                deltas = val()
                    .split(',')
                    .map(|d| match d.parse::<f64>() {
                        Ok(v) if v.is_finite() && v > 0.0 => v,
                        _ => fail(format!("--deltas: {d} is not a positive number")),
                    })
                    .collect();
                i += 1;
            }
            "--amplitude" => {
                opts.seed_amplitude_t = match val().parse::<f64>() {
                    Ok(v) if v.is_finite() && v > 0.0 && v <= 10.0 => v,
                    _ => fail(format!(
                        "--amplitude = {}: expected a number in (0, 10]",
                        val()
                    )),
                };
                i += 1;
            }
            "--no-full-check" => opts.full_check = false,
            "--full-eigen" => opts.full_eigen = true,
            other => fail(format!("unknown option {other}; {usage}")),
        }
        i += 1;
    }
    let d_final = sc.depth_to_dimensionless(cfg.indent.depth);
    if let Some(d) = deltas.iter().find(|&&d| d > d_final * (1.0 + 1e-9)) {
        fail(format!(
            "--deltas: Δ = {d} is beyond the configured depth (Δ = {d_final:.4}, indent.depth)"
        ));
    }
    std::fs::create_dir_all(&out)
        .unwrap_or_else(|e| fail(format!("cannot create {}: {e}", out.display())));
    let csv = out.join("energy_against_m.csv");
    let mut lines = vec![HEADER.to_string()];
    let mut all: Vec<PureMState> = Vec::new();
    let t = cfg.shell.thickness;
    for m in (m_lo..=m_hi).step_by(step) {
        let t0 = Instant::now();
        let states = load_pure_m(&cfg, m, &deltas, opts, &mut |l| {
            eprintln!("[{:7.1} s] {l}", t0.elapsed().as_secs_f64())
        })
        .unwrap_or_else(|e| fail(format!("m = {m}: {e}")));
        let wall = t0.elapsed().as_secs_f64();
        for st in &states {
            lines.push(row(st, &sc, t, wall));
            eprintln!(
                "m {m}: Δ {:.3}, E {:.9e} J, E − E_axisym {:.4e} J, F {:.4} pℓ², dominant m {:?}, stable on the whole shell {:?} ({wall:.0} s)",
                st.delta,
                st.total,
                st.total - st.axisymmetric_total,
                sc.force_to_dimensionless(st.force),
                st.measures.m,
                st.full.map(|f| f.stable)
            );
        }
        all.extend(states);
        let tmp = out.join("energy_against_m.csv.tmp");
        std::fs::write(&tmp, lines.join("\n") + "\n")
            .and_then(|_| std::fs::rename(&tmp, &csv))
            .unwrap_or_else(|e| fail(format!("cannot write {}: {e}", csv.display())));
    }
    for &d in &deltas {
        let mut pts: Vec<(f64, f64)> = all
            .iter()
            .filter(|s| (s.delta - d).abs() < 1e-6 * d)
            .map(|s| (s.m as f64, s.total))
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        let theory = TensionField::default()
            .solve_depth(d, None)
            .ok()
            .and_then(|sol| energies(&sol, sc.tau, cfg.shell.poisson).ok());
        let k = (0..pts.len()).min_by(|&a, &b| pts[a].1.total_cmp(&pts[b].1));
        let vertex = match k {
            Some(k) if k > 0 && k + 1 < pts.len() => {
                let ((x0, y0), (x1, y1), (x2, y2)) = (pts[k - 1], pts[k], pts[k + 1]);
                let den = (x0 - x1) * (x0 - x2) * (x1 - x2);
                let a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / den;
                let b = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / den;
                format!(
                    "m_min = {:.2} (parabola through m = {x0}, {x1}, {x2})",
                    -b / (2.0 * a)
                )
            }
            Some(k) => format!(
                "discrete minimum at the range end m = {}: no m_min bracketed",
                pts[k].0
            ),
            None => "no states".into(),
        };
        println!(
            "Δ = {d:.3}: {vertex}; theory m* = {}, prefactor {}",
            theory
                .as_ref()
                .map(|e| format!("{:.2}", e.wrinkle_number))
                .unwrap_or("n/a".into()),
            theory
                .as_ref()
                .map(|e| format!("{:.3}", e.scaling_prefactor))
                .unwrap_or("n/a".into())
        );
    }
    println!("wrote {}", csv.display());
}
