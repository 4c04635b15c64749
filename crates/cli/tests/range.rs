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

/// One line of bench/ref_axisym_large.jsonl: Δ, F and the compressive annulus.
struct LargeRef {
    delta: f64,
    force: f64,
    zone: (f64, f64),
}

/// The independent scipy references at large depth (bench/ref_axisym_large.py: another
/// formulation, t = ρ^{1/3} with unknowns Ψ, ρΨ', Z, its own continuation; F changes by
/// ≤ 7e-12 from 10× its tolerance, and by ≤ 1.4e-12 between its two continuation paths).
fn large_references() -> Vec<LargeRef> {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../bench/ref_axisym_large.jsonl"
    ))
    .expect("bench/ref_axisym_large.jsonl");
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let r: serde_json::Value = serde_json::from_str(l).expect("a JSON line");
            let z = r["compressive_zone"].as_array().expect("the annulus");
            LargeRef {
                delta: r["delta"].as_f64().expect("Δ"),
                force: r["F"].as_f64().expect("F"),
                zone: (
                    z[0].as_f64().expect("ρ₁"),
                    z[z.len() - 1].as_f64().expect("ρ₂"),
                ),
            }
        })
        .collect()
}

/// The membrane model over its accepted range 0.05 ≤ Δ ≤ 10⁴ (issue 11, item 5), through
/// mirror buckling, as a user runs it: a geometric sweep of 60 depths (about 0.4 s of CPU),
/// every depth solved, F/Δ increasing towards the mirror-buckling limit π (the pressure on the
/// inverted cap of radius √Δ; the paper's k = π); then the depths of
/// bench/ref_axisym_large.jsonl (Δ = 100 … 10⁴) as one list, F within 1e-8 of the references
/// (F is right to about tol/100 at the default tol 1e-6, the stated meaning of `--tol`; the
/// references are good to ~1e-11; measured 3e-13 … 2e-12) and the ends of the compressive
/// annulus within 1e-6 relative (about tol; measured ≤ 1e-9: the outer end is the ridge,
/// at ρ = √(F/π)), and F at Δ = 1 … 20 within 1e-8 of (B).
#[test]
fn membrane_sweep_over_its_range() {
    let v = json(&["axisym", "--sweep", "0.05:10000:60", "--log", "--json"]);
    let f = forces(&v);
    assert_eq!(f.len(), 60);
    for w in f.windows(2) {
        let (k0, k1) = (w[0].1 / w[0].0, w[1].1 / w[1].0);
        assert!(k1 > k0, "F/Δ falls from {k0} to {k1} at Δ = {}", w[1].0);
    }
    let (d_end, f_end) = f[59];
    assert!((d_end / 1e4 - 1.0).abs() < 1e-12, "last depth {d_end}");
    let k_end = f_end / d_end;
    assert!(
        k_end < std::f64::consts::PI && k_end > 3.0,
        "F/Δ = {k_end} at Δ = 10⁴"
    );
    let refs = large_references();
    assert!(
        refs.iter().any(|r| r.delta == 1e4),
        "a reference at Δ = 10⁴"
    );
    let list: Vec<String> = refs.iter().map(|r| r.delta.to_string()).collect();
    let deep = json(&["axisym", "--delta", &list.join(","), "--json"]);
    let recs = deep.as_array().expect("records");
    assert_eq!(recs.len(), refs.len());
    for (rec, r) in recs.iter().zip(&refs) {
        let fo = rec["force"].as_f64().expect("F");
        let z = rec["compressive_zone"].as_array().expect("an annulus");
        let (z1, z2) = (z[0].as_f64().expect("ρ₁"), z[1].as_f64().expect("ρ₂"));
        let (e, e1, e2) = (
            (fo / r.force - 1.0).abs(),
            (z1 / r.zone.0 - 1.0).abs(),
            (z2 / r.zone.1 - 1.0).abs(),
        );
        eprintln!(
            "Δ = {}: F = {fo} (rel. {e:.1e}), annulus [{z1}, {z2}] (rel. {e1:.1e}, {e2:.1e}), {} nodes",
            r.delta, rec["solver"]["nodes"]
        );
        assert!(e < 1e-8, "Δ = {}: F = {fo} vs {}", r.delta, r.force);
        assert!(
            e1 < 1e-6 && e2 < 1e-6,
            "Δ = {}: annulus [{z1}, {z2}] vs {:?}",
            r.delta,
            r.zone
        );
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

/// The large-depth law past mirror buckling, Δ = F/π + I√F + O(1) with I = √(2/π) from the
/// core problem where the inverted cap Ψ = F/(2πρ) − ρ/2 meets Föppl's point-load core
/// (derivation and the independent scipy solution, I = 0.79788456080 = √(2/π) to 1e-12:
/// bench/ref_mirror_core.py). The leading correction √(2F/π) is 44 at Δ = 10³ and 140 at
/// 10⁴; the O(1) remainder must stay below 1 (the scipy references give 0.2304, 0.2283,
/// 0.2279, 0.2277 at Δ = 100, 10³, 3·10³, 10⁴), and be the same to 0.005 at 3·10³ and 10⁴
/// (it tends to a constant, its next term O(Δ^{-1/2}) ≈ 0.03/√Δ by those values, 3e-4
/// here): a check of F to about 5e-7 relative at 10⁴ that needs neither collocation code.
#[test]
fn membrane_follows_the_mirror_buckling_law() {
    let v = json(&["axisym", "--delta", "1000,3000,10000", "--json"]);
    let rem: Vec<f64> = forces(&v)
        .into_iter()
        .map(|(d, f)| {
            let r = d - f / std::f64::consts::PI - (2.0 * f / std::f64::consts::PI).sqrt();
            eprintln!("Δ = {d}: F/Δ = {}, Δ − F/π − √(2F/π) = {r}", f / d);
            r
        })
        .collect();
    assert!(rem.iter().all(|r| r.abs() < 1.0), "remainders {rem:?}");
    assert!((rem[2] - rem[1]).abs() < 0.005, "remainders {rem:?}");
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
    rejected(&["axisym", "--delta", "2e4"], &["2e4", "1e4"]);
    rejected(
        &["axisym", "--sweep", "1:1e5:50", "--log"],
        &["out of range", "1e4"],
    );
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
