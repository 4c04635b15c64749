//! The whole range of the models and the one accuracy knob, run as a user runs the program
//! (issue 11, items 5 and 6): the membrane sweep over its range, τ = 10⁸, depths beyond the
//! accepted range rejected before any work, and `--tol` with its stated meaning.

use std::process::{Command, Output};
use std::time::Instant;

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

fn forces(v: &serde_json::Value) -> Vec<(f64, f64)> {
    v.as_array()
        .expect("an array of records")
        .iter()
        .map(|r| {
            (
                r["delta"].as_f64().expect("Δ"),
                r["force"].as_f64().expect("F"),
            )
        })
        .collect()
}

/// A rejected input: non-zero exit, nothing on stdout, one line on stderr naming `what`.
fn rejected(args: &[&str], what: &[&str]) {
    let t = Instant::now();
    let out = run(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "{args:?} was accepted");
    assert!(out.stdout.is_empty(), "{args:?} printed {:?}", out.stdout);
    assert_eq!(err.trim().lines().count(), 1, "{args:?}: {err}");
    for w in what {
        assert!(err.contains(w), "{args:?}: {err:?} does not name {w:?}");
    }
    eprintln!("{args:?} rejected in {:?}: {}", t.elapsed(), err.trim());
}

/// The membrane model over its accepted range 0.05 ≤ Δ ≤ 10³ (a geometric sweep of 40
/// depths, through mirror buckling; issue 11's Δ = 10⁴ is not reached, see
/// `MEMBRANE_MAX_DEPTH`): every depth solved, F/Δ increasing towards the mirror-buckling
/// limit π (the pressure on the inverted cap of radius √Δ), F at Δ = 1, 2, 4, 10, 20 within
/// 1e-8 of the references (B), and at the depths of bench/ref_axisym_large.jsonl (Δ ≥ 100,
/// an independent scipy computation in another formulation) within 1e-8.
#[test]
fn membrane_sweep_over_its_range() {
    let v = json(&["axisym", "--sweep", "0.05:1000:40", "--log", "--json"]);
    let f = forces(&v);
    assert_eq!(f.len(), 40);
    for w in f.windows(2) {
        let (k0, k1) = (w[0].1 / w[0].0, w[1].1 / w[1].0);
        assert!(k1 > k0, "F/Δ falls from {k0} to {k1} at Δ = {}", w[1].0);
    }
    let k_end = f[39].1 / f[39].0;
    assert!(
        k_end < std::f64::consts::PI && k_end > 2.9,
        "F/Δ = {k_end} at Δ = 1000"
    );
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../bench/ref_axisym_large.jsonl"
    ))
    .expect("bench/ref_axisym_large.jsonl");
    let refs: Vec<(f64, f64)> = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let r: serde_json::Value = serde_json::from_str(l).expect("a JSON line");
            (r["delta"].as_f64().expect("Δ"), r["F"].as_f64().expect("F"))
        })
        .filter(|&(d, _)| d <= 1e3)
        .collect();
    assert!(refs.len() >= 2, "references at Δ = 100 and 300 at least");
    let list: Vec<String> = refs.iter().map(|(d, _)| d.to_string()).collect();
    let deep = json(&["axisym", "--delta", &list.join(","), "--json"]);
    for ((d, fo), (_, r)) in forces(&deep).into_iter().zip(&refs) {
        eprintln!(
            "Δ = {d}: F = {fo}, reference {r}, rel. {:.1e}",
            (fo / r - 1.0).abs()
        );
        assert!((fo / r - 1.0).abs() < 1e-8, "Δ = {d}: F = {fo} vs {r}");
    }
    // bench/REFERENCE.md (B), an independent scipy computation in another formulation.
    let list = json(&["axisym", "--delta", "1,2,4,10,20", "--json"]);
    let refs = [
        1.10797200052,
        2.66967567281,
        6.40834579865,
        19.8893193401,
        45.3269846062,
    ];
    for ((d, fo), r) in forces(&list).into_iter().zip(refs) {
        assert!((fo / r - 1.0).abs() < 1e-8, "Δ = {d}: F = {fo} vs {r}");
    }
}

/// τ = 10⁸: beyond the reach of the bending solver, the membrane model stands in and says
/// so; bending would change F by ≈ 2.6/(τΔ) ≈ 6.5e-9 at Δ = 4, so F is the membrane's
/// reference within 1e-8.
#[test]
fn bending_at_tau_ten_to_the_eighth() {
    let out = run(&["axisym", "--tau", "1e8", "--delta", "4", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("membrane model"),
        "no note of the switch: {err:?}"
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let f = v["force"].as_f64().expect("F");
    assert!((f / 6.40834579865 - 1.0).abs() < 1e-8, "F = {f}");
    assert_eq!(v["tau"].as_f64(), Some(1e8));
}

/// Depths beyond the accepted range, and tolerances outside [1e-12, 1e-2], are one-line
/// errors naming the value and the range, before any work.
#[test]
fn out_of_range_is_rejected_at_once() {
    rejected(&["ft", "--delta", "1e308"], &["1e308", "1e4"]);
    rejected(
        &["ft", "--sweep", "3:1e6:5", "--log"],
        &["out of range", "1e4"],
    );
    rejected(&["axisym", "--delta", "2e4"], &["2e4", "1e3"]);
    rejected(&["wrinkles", "--delta", "1e5"], &["1e5", "1e4"]);
    // τ beyond the bending solver's reach where bending still matters (τΔ < 260: the
    // membrane standing in would be off by more than 1 %).
    rejected(
        &["axisym", "--tau", "1e8", "--sweep", "1e-7:1:5", "--log"],
        &["Δ = 0.0000001", "τΔ ≥ 260", "2.600e-6"],
    );
    for tol in ["0", "1", "-1e-6", "nan", "1e-13"] {
        rejected(
            &["axisym", "--delta", "4", &format!("--tol={tol}")],
            &["--tol", "[1e-12, 1e-2]"],
        );
    }
    rejected(&["ft", "--delta", "4", "--tol", "0.5"], &["--tol"]);
}

/// `--tol` means what its help says: F right to about tol/100 relative, L_O to about tol/10.
/// At the default, F within 1e-8 of the references; at 1e-4, within 1e-5 (and not better
/// than the default: the knob acts).
#[test]
fn tol_sets_the_accuracy_of_f() {
    let refs_ft = [
        (10.0, 17.7956632315, 2.80620065464),
        (100.0, 195.956785145, 11.1452929724),
    ];
    let dflt = json(&["ft", "--delta", "10,100", "--json"]);
    let loose = json(&["ft", "--delta", "10,100", "--json", "--tol", "1e-4"]);
    for (i, (d, f, lo)) in refs_ft.iter().enumerate() {
        let e = (dflt[i]["force"].as_f64().expect("F") / f - 1.0).abs();
        let el = (dflt[i]["l_outer"].as_f64().expect("L_O") / lo - 1.0).abs();
        assert!(
            e < 1e-8 && el < 1e-8,
            "Δ = {d}: default tol gives {e:e}, {el:e}"
        );
        let e4 = (loose[i]["force"].as_f64().expect("F") / f - 1.0).abs();
        assert!(e4 < 1e-5, "Δ = {d}: tol 1e-4 gives {e4:e}");
    }
    let a = json(&["axisym", "--delta", "1,4", "--json", "--tol", "1e-4"]);
    let e: Vec<f64> = forces(&a)
        .iter()
        .zip([1.10797200052, 6.40834579865])
        .map(|((_, f), r)| (f / r - 1.0).abs())
        .collect();
    assert!(e.iter().all(|&e| e < 1e-5), "tol 1e-4: {e:?}");
    assert!(
        e.iter().any(|&e| e > 1e-8),
        "tol 1e-4 as accurate as 1e-6: {e:?}"
    );
}

/// `--tol 1e-8` on the tension-field list that used to fail at Δ ≈ 6.05 (TooManyNodes at
/// 83 227 nodes: the solver refined the mesh from the residuals of Newton iterates that had
/// not converged yet): every depth solved, F within 1e-9 of the references (D) (their trusted
/// digits) and meshes of a few thousand nodes.
#[test]
fn tight_tolerance_reaches_the_whole_list() {
    let refs = [
        (3.0, 4.44612429255),
        (5.0, 8.17348183336),
        (10.0, 17.7956632315),
        (100.0, 195.956785145),
        (1000.0, 1986.14044702),
    ];
    let v = json(&[
        "ft",
        "--delta",
        "3,5,10,100,1000",
        "--tol",
        "1e-8",
        "--json",
    ]);
    let recs = v.as_array().expect("records");
    assert_eq!(recs.len(), refs.len());
    for (r, (d, f)) in recs.iter().zip(refs) {
        let fo = r["force"].as_f64().expect("F");
        let nodes = r["solver"]["nodes"].as_u64().expect("nodes");
        eprintln!(
            "Δ = {d}: F rel. err. {:.1e}, {nodes} nodes",
            (fo / f - 1.0).abs()
        );
        assert!((fo / f - 1.0).abs() < 1e-9, "Δ = {d}: F = {fo} vs {f}");
        assert!(nodes < 5000, "Δ = {d}: {nodes} nodes");
    }
}
