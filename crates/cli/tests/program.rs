//! The program itself: outputs, and bad input rejected with a one-line error.

use std::process::{Command, Output};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_shellindent"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = run(args);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

#[test]
fn axisym_json_has_the_documented_fields() {
    let v = json(&["axisym", "--delta", "4", "--json"]);
    for key in [
        "delta",
        "tau",
        "nu",
        "force",
        "hoop_min",
        "rho_hoop_min",
        "compressive_zone",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    // F(4) = 6.40834579865 (bench/REFERENCE.md, an independent scipy computation).
    let f = v["force"].as_f64().expect("number");
    assert!((f / 6.40834579865 - 1.0).abs() < 1e-6);
    assert!(v["tau"].is_null());
    let several = json(&["axisym", "--delta", "1,2,4", "--json"]);
    assert_eq!(several.as_array().map(|a| a.len()), Some(3));
    let onset = json(&["axisym", "--onset", "--json"]);
    assert!((onset["delta_c"].as_f64().expect("number") - 2.5196073).abs() < 1e-6);
}

#[test]
fn ft_and_constants_json() {
    let v = json(&["ft", "--delta", "10", "--json"]);
    // Δ = 10: F = 17.7956632315, L_O = 2.80620065464 (bench/REFERENCE.md).
    assert!((v["force"].as_f64().expect("number") / 17.7956632315 - 1.0).abs() < 1e-6);
    assert!((v["l_outer"].as_f64().expect("number") / 2.80620065464 - 1.0).abs() < 1e-6);
    let c = json(&["constants", "--json"]);
    assert!((c["stiffness"].as_f64().expect("number") - 1.990001).abs() < 1e-6);
    for key in [
        "lambda_outer",
        "mu",
        "core_a",
        "core_f",
        "lambda_inner",
        "gas_work",
        "gas_work_mirror",
    ] {
        assert!(c[key].is_number(), "missing {key}");
    }
}

/// Every depth argument takes one value, a list or a range (issue 9, item 7).
#[test]
fn depth_arguments_take_a_value_a_list_or_a_range() {
    let one = json(&["curve", "--depth", "0.01", "--json"]);
    let points = one["points"].as_array().expect("points");
    assert_eq!(points.len(), 1);
    assert_eq!(points[0]["depth"].as_f64(), Some(0.01));
    let two = json(&["curve", "--depth", "0.01,0.02", "--json"]);
    assert_eq!(two["points"].as_array().map(Vec::len), Some(2));
    // The first depth of a list is solved as the single depth is.
    assert_eq!(two["points"][0], points[0]);
    assert_eq!(two["points"][1]["depth"].as_f64(), Some(0.02));
    let w = json(&["wrinkles", "--delta", "10,20", "--json"]);
    let rows = w.as_array().expect("two records");
    assert_eq!(rows.len(), 2);
    // F(10) = 17.7956632315 (bench/REFERENCE.md, an independent scipy computation).
    let f = rows[0]["force"].as_f64().expect("number");
    assert!((f / 17.7956632315 - 1.0).abs() < 1e-6, "{f}");
    let ft = json(&["ft", "--delta", "5:10:2", "--json"]);
    assert_eq!(ft.as_array().map(Vec::len), Some(2));
    assert!((ft[1]["force"].as_f64().expect("number") / 17.7956632315 - 1.0).abs() < 1e-6);
}

#[test]
fn csv_sweep_has_a_header_and_one_row_per_depth() {
    let out = run(&["axisym", "--sweep", "0.5:2:4", "--csv"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).expect("utf-8");
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 5);
    assert!(lines[0].starts_with("delta (δR/ℓ_p²),"));
}

/// Each bad input exits non-zero with one line on standard error naming the value, and
/// prints nothing on standard output.
#[test]
fn bad_input_is_a_one_line_error() {
    let cases: &[(&[&str], &str)] = &[
        (&["axisym", "--delta", "-1"], "-1"),
        (&["axisym", "--delta", "0"], "0"),
        (&["axisym", "--delta", "nan"], "NaN"),
        (&["axisym", "--delta", "abc"], "abc"),
        (&["axisym", "--delta", "4", "--tau", "0"], "--tau"),
        (&["axisym", "--delta", "4", "--nu", "0.5"], "0.5"),
        (&["axisym", "--sweep", "1:2"], "1:2"),
        (&["axisym", "--sweep", "5:1:10"], "5:1:10"),
        (&["axisym", "--sweep", "1:5:x"], "x"),
        (&["axisym"], "exactly one"),
        (&["ft", "--delta", "2"], "not wrinkled"),
        (&["ft", "--sweep", "1:10:5"], "not wrinkled"),
        (&["ft", "--delta", "inf"], "inf"),
        (&["wrinkles", "--delta", "15", "--tau", "-3"], "-3"),
        (&["wrinkles", "--delta", "1"], "axisym"),
        (&["wrinkles", "--delta", "10,1"], "Δ = 1"),
        (&["curve", "--depth", "0.02,0.01"], "increase"),
        (&["curve", "--depth", "0.01,-1"], "-1"),
        (&["curve", "--depth", "0.01:0.02:1"], "count 1"),
        (&["axisym", "--delta", "1,2", "--log"], "--log"),
        (&["axisym", "--delta", "1", "--sweep", "1:2:3"], "--sweep"),
        (&["axisym", "--onset", "--delta", "2"], "--delta"),
        (&["axisym", "--delta", "4", "--json", "--csv"], "--csv"),
        (
            &["paper", "--sim", "/nonexistent/sim.csv", "--out", "/tmp"],
            "/nonexistent/sim.csv",
        ),
    ];
    for (args, needle) in cases {
        let out = run(args);
        assert!(!out.status.success(), "{args:?} succeeded");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(
            err.contains(needle),
            "{args:?}: {err:?} should name {needle:?}"
        );
        assert!(out.stdout.is_empty(), "{args:?} wrote to stdout");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn paper_writes_every_figure_and_the_table() {
    let dir = std::env::temp_dir().join(format!("shellindent-paper-{}", std::process::id()));
    let sim = dir.with_extension("sim.csv");
    std::fs::write(
        &sim,
        "figure,label,x,y\nfig3,τ = 52.5,5,8.9\nfig3,τ = 52.5,10,18\n",
    )
    .expect("write");
    let out = run(&[
        "paper",
        "--out",
        dir.to_str().expect("utf-8"),
        "--sim",
        sim.to_str().expect("utf-8"),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in [
        "fig2.svg",
        "fig2.png",
        "fig3.svg",
        "fig3.png",
        "fig4.svg",
        "fig4.png",
        "table.md",
        "table.json",
    ] {
        let p = dir.join(f);
        assert!(
            p.metadata().map(|m| m.len() > 100).unwrap_or(false),
            "{f} missing or empty"
        );
    }
    let csvs = std::fs::read_dir(&dir)
        .expect("listing")
        .filter(|e| {
            e.as_ref()
                .map(|e| e.path().extension().is_some_and(|x| x == "csv"))
                .unwrap_or(false)
        })
        .count();
    assert!(csvs >= 12, "{csvs} CSV files");
    let svg = std::fs::read_to_string(dir.join("fig3.svg")).expect("svg");
    assert!(svg.contains("simulation"));
    // No temporary files are left behind.
    assert!(std::fs::read_dir(&dir).expect("listing").all(|e| !e
        .expect("entry")
        .file_name()
        .to_string_lossy()
        .ends_with(".tmp")));
    let table: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("table.json")).expect("json"))
            .expect("valid");
    let rows = table["constants"].as_array().expect("rows");
    let agree = rows.iter().filter(|r| r["agrees"] == true).count();
    assert!(agree >= rows.len() - 1, "{agree} of {} agree", rows.len());
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_file(&sim);
}

#[test]
fn paper_refuses_an_unwritable_folder_before_working() {
    // A folder inside a regular file cannot be created.
    let file = std::env::temp_dir().join(format!("shellindent-file-{}", std::process::id()));
    std::fs::write(&file, "x").expect("write");
    let target = file.join("out");
    // The folder is prepared before any figure is computed (`paper::run`), so this fails
    // at once; how fast is not asserted here (no wall time in tests).
    let out = run(&["paper", "--out", target.to_str().expect("utf-8")]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("cannot create the output folder"), "{err}");
    assert!(out.stdout.is_empty());
    let _ = std::fs::remove_file(&file);
}

#[test]
fn simulate_rejects_bad_configurations_in_one_line() {
    let dir = std::env::temp_dir().join(format!("shellindent-simcfg-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let cases = [
        ("unknown.toml", "colour = 3\n", "colour"),
        (
            "hmin.toml",
            "[mesh]\nh_min = 0.1\nh_max = 0.01\n",
            "mesh.h_min",
        ),
        ("angle.toml", "[mesh]\ncap_angle = 4.0\n", "mesh.cap_angle"),
        ("young.toml", "[shell]\nyoung = -1.0\n", "shell.young"),
        (
            "imperfection.toml",
            "[imperfection]\namplitude = 1.0\n",
            "imperfection.amplitude",
        ),
        ("mode.toml", "[imperfection]\nm = 9999\n", "imperfection.m"),
        (
            "wavelength.toml",
            "[mesh]\nwavelength_elements = 2.0\n",
            "mesh.wavelength_elements",
        ),
    ];
    for (name, body, needle) in cases {
        let p = dir.join(name);
        std::fs::write(&p, body).expect("write");
        let out = run(&[
            "simulate",
            p.to_str().expect("utf-8"),
            "--out",
            dir.join("out").to_str().expect("utf-8"),
        ]);
        assert!(!out.status.success(), "{name}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.trim_end().lines().count(), 1, "{name}: {err}");
        assert!(err.contains(needle), "{name}: {err}");
    }
    let out = run(&["simulate", "/nonexistent/config.toml"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/config.toml"));
    let _ = std::fs::remove_dir_all(&dir);
}

/// A small run writes F(δ), VTU files with a PVD index and a summary, and a second run of
/// the same configuration resumes from the checkpoint instead of starting again.
#[test]
fn simulate_writes_its_outputs_and_resumes() {
    let dir = std::env::temp_dir().join(format!("shellindent-sim-{}", std::process::id()));
    let cfg = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/small_indentation.toml"
    );
    let out = run(&["simulate", cfg, "--out", dir.to_str().expect("utf-8")]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(dir.join("force.csv")).expect("force.csv");
    assert_eq!(csv.lines().count(), 6, "{csv}");
    assert!(csv.starts_with("step,depth (m),force (N)"));
    for f in [
        "simulation.pvd",
        "summary.json",
        "checkpoint.json",
        "step_0004.vtu",
    ] {
        assert!(dir.join(f).exists(), "{f}");
    }
    // The force at 2 mm is within 2 % of the axisymmetric model with bending, the
    // independent theory of the same shell (a coarse mesh).
    let last: Vec<f64> = csv
        .lines()
        .last()
        .expect("row")
        .split(',')
        .map(|v| v.parse().expect("number"))
        .collect();
    let theory = json(&["curve", "--depth", "0.002:0.003:2", "--json"]);
    let f_theory = theory["points"][0]["force"].as_f64().expect("number");
    assert!(
        (last[2] / f_theory - 1.0).abs() < 0.02,
        "F = {} vs {f_theory}",
        last[2]
    );
    // one wrinkles.csv row per load step, 0 to 4, and each step's profile
    let rows = |d: &std::path::Path| -> Vec<String> {
        std::fs::read_to_string(d.join("wrinkles.csv"))
            .expect("wrinkles.csv")
            .lines()
            .skip(1)
            .map(|l| l.split(',').next().unwrap_or("").to_string())
            .collect()
    };
    assert_eq!(rows(&dir), ["0", "1", "2", "3", "4"]);
    assert!(dir.join("profile_0004.csv").exists() && dir.join("spectrum_0004.csv").exists());
    let again = run(&["simulate", cfg, "--out", dir.to_str().expect("utf-8")]);
    assert!(again.status.success());
    assert!(String::from_utf8_lossy(&again.stderr).contains("resuming after load step 4"));
    assert_eq!(
        rows(&dir),
        ["0", "1", "2", "3", "4"],
        "resumed run: no row twice"
    );
    // the paper's figures from this run: force points only, and a note that it never wrinkled
    let paper = dir.join("paper");
    let out = run(&[
        "paper",
        "--sim",
        dir.to_str().expect("utf-8"),
        "--out",
        paper.to_str().expect("utf-8"),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("never wrinkled"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A run resumed with another `[indent]` spacing has its recorded steps renumbered onto the
/// new one, with the files, tables and ParaView index to match; a spacing that would put a
/// recorded step end inside a new step is refused with one line and leaves the folder as it
/// was.
#[test]
fn simulate_resumed_onto_another_spacing_renumbers_its_steps() {
    let dir = std::env::temp_dir().join(format!("shellindent-respace-{}", std::process::id()));
    let out = dir.join("out");
    std::fs::create_dir_all(&dir).expect("dir");
    let example = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/small_indentation.toml"
    ))
    .expect("example");
    assert!(example.contains("depth = 2e-3\nsteps = 4"));
    let simulate = |depth: &str, steps: usize| {
        let cfg = dir.join(format!("cfg_{steps}.toml"));
        let text = example.replace(
            "depth = 2e-3\nsteps = 4",
            &format!("depth = {depth}\nsteps = {steps}"),
        );
        std::fs::write(&cfg, text).expect("config");
        run(&[
            "simulate",
            cfg.to_str().expect("utf-8"),
            "--out",
            out.to_str().expect("utf-8"),
        ])
    };
    let column = |file: &str, name: &str| -> Vec<String> {
        let text = std::fs::read_to_string(out.join(file)).expect(file);
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().expect("header").split(',').collect();
        let c = header.iter().position(|h| *h == name).expect(name);
        lines
            .map(|l| l.split(',').nth(c).unwrap_or("").to_string())
            .collect()
    };
    let ok = |o: Output| assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    ok(simulate("2e-3", 4));
    let depths = column("force.csv", "depth (m)");
    let profile_3 = std::fs::read(out.join("profile_0003.csv")).expect("profile 3");
    // 0.5 mm steps onto 0.25 mm ones: step k is step 2k, nothing to solve
    let o = simulate("2e-3", 8);
    ok(o.clone());
    assert!(String::from_utf8_lossy(&o.stderr).contains("re-spaced"));
    let steps = |f| column(f, "step").join(" ");
    assert_eq!(steps("force.csv"), "0 2 4 6 8");
    assert_eq!(
        column("force.csv", "depth (m)"),
        depths,
        "recorded depths kept"
    );
    assert_eq!(steps("wrinkles.csv"), "0 2 4 6 8");
    assert_eq!(
        std::fs::read(out.join("profile_0006.csv")).ok(),
        Some(profile_3)
    );
    assert!(!out.join("profile_0003.csv").exists() && !out.join("step_0001.vtu").exists());
    // then deeper at the new spacing: steps 9 and 10 follow, each once
    ok(simulate("2.5e-3", 10));
    assert_eq!(steps("force.csv"), "0 2 4 6 8 9 10");
    assert_eq!(steps("wrinkles.csv"), "0 2 4 6 8 9 10");
    let pvd = std::fs::read_to_string(out.join("simulation.pvd")).expect("pvd");
    let files: Vec<&str> = pvd
        .lines()
        .filter_map(|l| l.split("file=\"").nth(1)?.split('"').next())
        .collect();
    let expected: Vec<String> = [0, 2, 4, 6, 8, 9, 10]
        .iter()
        .map(|k| format!("step_{k:04}.vtu"))
        .collect();
    assert_eq!(files, expected);
    for f in &expected {
        assert!(out.join(f).exists(), "{f}");
    }
    // 4 steps to 3 mm would put the end of step 2 (0.5 mm) inside the first (0.75 mm),
    // followed by a record in the second
    let before = std::fs::read(out.join("checkpoint.json")).expect("checkpoint");
    let o = simulate("3e-3", 4);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("cannot be re-spaced"), "{err}");
    assert_eq!(
        std::fs::read(out.join("checkpoint.json")).ok(),
        Some(before)
    );
    assert_eq!(steps("force.csv"), "0 2 4 6 8 9 10");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn profiles_are_written_as_csv() {
    let dir = std::env::temp_dir().join(format!("shellindent-prof-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    for (args, name) in [
        (vec!["ft", "--delta", "10"], "ft.csv"),
        (vec!["axisym", "--delta", "4"], "membrane.csv"),
        (
            vec!["axisym", "--delta", "4", "--tau", "52.5"],
            "bending.csv",
        ),
    ] {
        let path = dir.join(name);
        let mut a = args.clone();
        a.extend(["--profile", path.to_str().expect("utf-8")]);
        let out = run(&a);
        assert!(
            out.status.success(),
            "{a:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = std::fs::read_to_string(&path).expect("profile written");
        let mut lines = text.lines();
        assert!(lines.next().expect("header").starts_with("rho (r/l_p),Z"));
        let rows: Vec<Vec<f64>> = lines
            .map(|l| l.split(',').map(|v| v.parse().expect("number")).collect())
            .collect();
        assert!(rows.len() > 50);
        // Far from the indenter the shell is undeformed: Z → 0 and σ_rr, σ_θθ → 1/2.
        let last = rows.last().expect("row");
        assert!(
            last[1].abs() < 1e-6 && (last[4] - 0.5).abs() < 0.05 && (last[5] - 0.5).abs() < 0.05,
            "{last:?}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A solve cut by `max_iter` (2 iterations, no halving allowed) is continued from its last
/// iterate: the run ends at the forces of the uncut run, its log names the cut solves, and
/// each cut iterate leaves its profile and spectrum (and the latest its state) beside the
/// recorded steps, which are only the converged ones.
#[test]
fn simulate_continues_a_cut_solve_and_shows_the_iterate() {
    let dir = std::env::temp_dir().join(format!("shellindent-simcut-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let base = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/small_indentation.toml"
    ))
    .expect("example");
    let forces = |name: &str, solver: &str| -> (Vec<f64>, String) {
        let cfg = dir.join(format!("{name}.toml"));
        std::fs::write(&cfg, format!("{base}\n[solver]\n{solver}")).expect("write");
        let out_dir = dir.join(name);
        let out = run(&[
            "simulate",
            cfg.to_str().expect("utf-8"),
            "--out",
            out_dir.to_str().expect("utf-8"),
            "--fresh",
        ]);
        let err = String::from_utf8_lossy(&out.stderr).to_string();
        assert!(out.status.success(), "{name}: {err}");
        let csv = std::fs::read_to_string(out_dir.join("force.csv")).expect("force.csv");
        let f = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(2).expect("force").parse().expect("number"))
            .collect();
        (f, err)
    };
    let (uncut, _) = forces("uncut", "max_iter = 50\n");
    // one iteration per solve: every solve of this run needs at least two
    let (cut, log) = forces(
        "cut",
        "max_iter = 1\nmax_halvings = 0\nmax_continuations = 50\n",
    );
    assert_eq!(cut.len(), uncut.len());
    // both runs stop below rtol = 1e-9 of pR² (1e-4 N per DOF), wherever the last Newton
    // step lands (1e-14 … 8e-10 here): measured, the forces differ by 1.9e-7 of the largest,
    // and two states of this mesh that meet rtol at 7e-10 and 3e-14 by 3e-6 (max_iter = 2);
    // the iterate one iteration short (residual 1e-6) is not recorded
    let scale = uncut.iter().fold(0.0f64, |a, f| a.max(f.abs()));
    for (a, b) in cut.iter().zip(&uncut) {
        assert!((a - b).abs() <= 1e-5 * scale, "F {a} vs {b} N");
    }
    assert!(log.contains("max_iter reached"), "{log}");
    assert!(log.contains("continued step"), "{log}");
    let cut_dir = dir.join("cut");
    assert!(cut_dir.join("spectrum_0001_cut1.csv").exists());
    assert!(cut_dir.join("profile_0001_cut1.csv").exists());
    let state: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(cut_dir.join("cut_state.json")).expect("cut_state.json"),
    )
    .expect("json");
    assert!(
        state["x"].as_array().is_some_and(|x| !x.is_empty()),
        "{state}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `simulate --from DIR`: the coarse run's last state (1 mm, on a mesh twice as coarse)
/// carried onto the example's mesh and solved there, the run going on to 2 mm: its forces at
/// 1 and 2 mm are the straight run's (within 1e-6: the meshes' differ by 1e-3), the folder
/// says what was carried; another shell and a folder without a run are refused in one line.
#[test]
fn simulate_from_another_mesh_reaches_the_straight_runs_state() {
    let dir = std::env::temp_dir().join(format!("shellindent-simfrom-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let base = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/small_indentation.toml"
    ))
    .expect("example");
    let write = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).expect("write");
        p.to_str().expect("utf-8").to_string()
    };
    let fine = write("fine.toml", &base);
    let coarse = write(
        "coarse.toml",
        &base
            .replace("h_min = 2e-3", "h_min = 4e-3")
            .replace("h_max = 2e-2", "h_max = 4e-2")
            .replace("r_fine = 1e-2", "r_fine = 2e-2")
            .replace("depth = 2e-3", "depth = 1e-3")
            .replace("steps = 4", "steps = 2"),
    );
    let out = |name: &str| dir.join(name).to_str().expect("utf-8").to_string();
    let sim = |args: &[&str]| {
        let o = run(args);
        let err = String::from_utf8_lossy(&o.stderr).to_string();
        (o.status.success(), err)
    };
    let forces = |name: &str| -> Vec<(f64, f64)> {
        let csv = std::fs::read_to_string(dir.join(name).join("force.csv")).expect("force.csv");
        csv.lines()
            .skip(1)
            .map(|l| {
                let v: Vec<f64> = l.split(',').map(|x| x.parse().expect("number")).collect();
                (v[1], v[2])
            })
            .collect()
    };
    let (ok, err) = sim(&["simulate", &coarse, "--out", &out("coarse"), "--fresh"]);
    assert!(ok, "{err}");
    let (ok, err) = sim(&["simulate", &fine, "--out", &out("straight"), "--fresh"]);
    assert!(ok, "{err}");
    let (ok, log) = sim(&[
        "simulate",
        &fine,
        "--out",
        &out("carried"),
        "--fresh",
        "--from",
        &out("coarse"),
    ]);
    assert!(ok, "{log}");
    assert!(
        log.contains("carried the state at δ = 1.00000e-3 m"),
        "{log}"
    );
    let (c, s, k) = (forces("carried"), forces("straight"), forces("coarse"));
    let at = |rows: &[(f64, f64)], d: f64| {
        rows.iter()
            .find(|r| (r.0 - d).abs() < 1e-12)
            .map(|r| r.1)
            .expect("depth")
    };
    for d in [1e-3, 2e-3] {
        let (a, b) = (at(&c, d), at(&s, d));
        assert!((a / b - 1.0).abs() < 1e-6, "δ = {d}: F {a} vs {b} N");
    }
    assert!(
        (at(&k, 1e-3) / at(&s, 1e-3) - 1.0).abs() > 1e-4,
        "{k:?} {s:?}"
    );
    let info: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("carried").join("mesh_transfer.json")).expect("json"),
    )
    .expect("json");
    assert_eq!(info["step"], 2, "{info}");
    assert!(
        info["nodes"].as_u64() > info["nodes_from"].as_u64(),
        "{info}"
    );
    // another shell, and a folder with no run
    let other = write("other.toml", &format!("{base}\n[shell]\nradius = 2.0\n"));
    let (ok, err) = sim(&[
        "simulate",
        &other,
        "--out",
        &out("other"),
        "--fresh",
        "--from",
        &out("coarse"),
    ]);
    assert!(!ok && err.contains("shell.radius = 1 in"), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
    let (ok, err) = sim(&[
        "simulate",
        &fine,
        "--out",
        &out("none"),
        "--fresh",
        "--from",
        &out("nowhere"),
    ]);
    assert!(
        !ok && err.contains("--from") && err.contains("checkpoint"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
