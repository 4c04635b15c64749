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
    let t0 = std::time::Instant::now();
    let out = run(&["paper", "--out", target.to_str().expect("utf-8")]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("cannot create the output folder"), "{err}");
    assert!(t0.elapsed().as_secs_f64() < 5.0);
    let _ = std::fs::remove_file(&file);
}
