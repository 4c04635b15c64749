//! `shellindent paper --sim` on a run that wrinkles: the small example
//! `examples/small_wrinkling.toml` (2144 nodes, about 26 s CPU) simulated by the program, then
//! drawn over the theory; its points are checked against the tension-field theory, computed
//! by the program's own `ft` (an independent model: a 1D boundary-value problem).

use std::path::Path;
use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_shellindent"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// The points of `sim_points.csv` (`figure,label,x,y`) of `figure` whose label contains
/// `needle` and not `not`.
fn points(dir: &Path, figure: &str, needle: &str, not: &str) -> Vec<(f64, f64)> {
    let path = dir.join("sim_points.csv");
    std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .lines()
        .skip(1)
        .filter_map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let keep =
                f[0] == figure && f[1].contains(needle) && (not.is_empty() || !f[1].contains(not));
            keep.then(|| (f[2].parse().expect("x"), f[3].parse().expect("y")))
        })
        .collect()
}

#[test]
fn a_small_wrinkling_run_is_drawn_over_the_theory() {
    let base = std::env::temp_dir().join(format!("shellindent-papersim-{}", std::process::id()));
    let runs = base.join("runs");
    let run_dir = runs.join("small_wrinkling");
    let cfg = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/small_wrinkling.toml"
    );
    let out = run(&["simulate", cfg, "--out", run_dir.to_str().expect("utf-8")]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // a folder of run folders, as the README's series are laid out
    let fig = base.join("paper");
    let out = run(&[
        "paper",
        "--sim",
        runs.to_str().expect("utf-8"),
        "--out",
        fig.to_str().expect("utf-8"),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(!err.contains("never wrinkled"), "{err}");
    // the run is τ = 52.5, t/R = 3e-4: the other three series of the paper are named missing
    for tau in ["26.2", "177", "378"] {
        assert!(
            err.contains(&format!("no run of the paper's series τ = {tau},")),
            "{tau}: {err}"
        );
    }
    assert!(!err.contains("series τ = 52.5,"), "{err}");

    // fig. 2: L_I < L_O at every wrinkled step, all past the onset of the hoop compression;
    // at the last step the hoop-stress L_O within 10 % of the tension field's (the issue's
    // target; measured +2.5 % on this cap, the envelope's +8.3 %)
    let hoop = points(&fig, "fig2", "σ_{θθ} < 0", "");
    let env = points(&fig, "fig2", "τ = 52.5", "σ_{θθ}");
    assert!(hoop.len() >= 4 && hoop.len() % 2 == 0, "{hoop:?}");
    assert_eq!(env.len(), hoop.len(), "one envelope pair per hoop pair");
    for p in hoop.chunks(2) {
        assert_eq!(p[0].0, p[1].0, "the pair of one step");
        assert!(p[0].1 < p[1].1 && p[0].0 > 2.48, "{p:?}");
    }
    let (d_last, lo_last) = hoop[hoop.len() - 1];
    let ft = run(&["ft", "--delta", &format!("{d_last}"), "--json"]);
    assert!(ft.status.success());
    let ft: serde_json::Value = serde_json::from_slice(&ft.stdout).expect("JSON");
    let lo_ft = ft["l_outer"].as_f64().expect("L_O");
    assert!(
        (lo_last / lo_ft - 1.0).abs() < 0.10,
        "L_O = {lo_last} at Δ = {d_last}, tension field {lo_ft}"
    );

    // fig. 3: a force point per state, F rising with Δ; at the last within 15 % of the
    // tension field (measured +10.4 %: the clamped 0.15 rad cap and the point load on 5 mm
    // elements stiffen it; the axisymmetric model with bending is +3.8 %)
    let f = points(&fig, "fig3", "τ = 52.5", "");
    assert!(f.len() >= hoop.len() / 2 + 3, "{f:?}");
    assert!(
        f.windows(2).all(|w| w[1].0 > w[0].0 && w[1].1 > w[0].1),
        "{f:?}"
    );
    let (df, ff) = f[f.len() - 1];
    assert_eq!(df, d_last);
    let f_ft = ft["force"].as_f64().expect("F");
    assert!(
        (ff / f_ft - 1.0).abs() < 0.15,
        "F = {ff}, tension field {f_ft}"
    );

    // fig. 4: the last step's trough at r < 0 and crest at r > 0, meeting at the pole at
    // ζ = −δ, the trough below the crest at the same |r| in the wrinkled zone
    let sec = points(&fig, "fig4", "Δ = 4.4", "");
    let crest: Vec<(f64, f64)> = sec.iter().copied().filter(|p| p.0 > 0.0).collect();
    let trough: Vec<(f64, f64)> = sec.iter().copied().filter(|p| p.0 < 0.0).collect();
    assert!(crest.len() > 10 && crest.len() == trough.len(), "{sec:?}");
    // and the same series in the figure's own CSV
    assert!(fig.join("fig4_simulation-52-5-4-4.csv").is_file());
    let pole: Vec<f64> = sec.iter().filter(|p| p.0 == 0.0).map(|p| p.1).collect();
    assert!(
        !pole.is_empty() && pole.iter().all(|z| (z + 1.0).abs() < 1e-3),
        "{pole:?}"
    );
    // inside the wrinkled zone (σ̄_θθ < 0) of that step, at x = L/Δ^{1/2}; outside it the
    // two sections differ by the mesh's sub-percent asymmetry either way
    let li = hoop[hoop.len() - 2].1;
    let zone = |x: f64| x > li / d_last.sqrt() && x < lo_last / d_last.sqrt();
    assert!(crest.iter().filter(|c| zone(c.0)).count() > 5);
    for c in crest.iter().filter(|c| zone(c.0)) {
        let t = trough
            .iter()
            .find(|t| (t.0 + c.0).abs() < 1e-12)
            .expect("a trough point at -r");
        assert!(t.1 <= c.1 + 1e-12, "trough {t:?} above crest {c:?}");
    }
    let _ = std::fs::remove_dir_all(&base);
}

/// A sector run (`[symmetry] sectors = 10` on the same small example, about 4 s): simulated
/// by the program, drawn by `paper --sim` with "m imposed" in its labels and a note saying
/// that only multiples of 10 exist in it; its last hoop L_O within 10 % of the tension field.
#[test]
fn a_sector_run_is_drawn_and_labelled_m_imposed() {
    let base = std::env::temp_dir().join(format!("shellindent-papersec-{}", std::process::id()));
    let run_dir = base.join("c10");
    std::fs::create_dir_all(&base).expect("temp folder");
    let example = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/small_wrinkling.toml"
    ))
    .expect("example");
    let cfg = base.join("c10.toml");
    std::fs::write(&cfg, format!("{example}\n[symmetry]\nsectors = 10\n")).expect("config");
    let out = run(&[
        "simulate",
        cfg.to_str().expect("utf-8"),
        "--out",
        run_dir.to_str().expect("utf-8"),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(run_dir.join("summary.json")).expect("summary.json"),
    )
    .expect("JSON");
    assert_eq!(summary["config"]["symmetry"]["sectors"], 10);
    assert_eq!(summary["onset"]["method"], "sector seed");
    let fig = base.join("paper");
    let out = run(&[
        "paper",
        "--sim",
        run_dir.to_str().expect("utf-8"),
        "--out",
        fig.to_str().expect("utf-8"),
    ]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(
        err.contains("sectors = 10") && err.contains("only multiples of 10"),
        "{err}"
    );
    let hoop = points(&fig, "fig2", "m = 10k imposed: σ_{θθ} < 0", "");
    assert!(hoop.len() >= 2, "{hoop:?}");
    assert!(!points(&fig, "fig3", "m = 10k imposed", "").is_empty());
    assert!(!points(&fig, "fig4", "m = 10k imposed", "").is_empty());
    let (d_last, lo_last) = hoop[hoop.len() - 1];
    let ft = run(&["ft", "--delta", &format!("{d_last}"), "--json"]);
    let ft: serde_json::Value = serde_json::from_slice(&ft.stdout).expect("JSON");
    let lo_ft = ft["l_outer"].as_f64().expect("L_O");
    assert!(
        (lo_last / lo_ft - 1.0).abs() < 0.10,
        "L_O = {lo_last} at Δ = {d_last}, tension field {lo_ft}"
    );
    let _ = std::fs::remove_dir_all(&base);
}
