//! A solve depends on its inputs and its guess only, never on what the process solved before
//! (issue 11: the Python curve was seen to differ from the program by up to 3e-10 in F).
//!
//! The cause found: not solver state (the BVP workspace, the Jacobian factorization and the
//! predictors live inside one solve; the only state kept between solves is the per-thread
//! pool of zeroed work arrays, the cached core coefficient `a(F)` and the process-wide onset
//! Δ_c, all pure functions of their inputs) but a stale Python extension: a module built at an
//! older commit than the program it was compared with (3.0e-10 at δ = 0.0755 m, the same
//! cold or after other solves). These tests keep the property itself checked:
//!
//! - the library, after solves of every model (and in another thread), returns the same
//!   numbers **to the last bit** as the program in a fresh process, for one depth and for a
//!   sweep (same inputs, same guesses);
//! - a depth solved inside a sweep starts from another guess (the secant predictor), so it
//!   agrees with the cold solve to the solver's accuracy, not to the bit: F to tol/100, L_O
//!   to tol/10 and L_I to tol at the default tol = 1e-6 (the meaning of `--tol`).

use shellindent_theory::bending::BendingShell;
use shellindent_theory::continuation::sweep;
use shellindent_theory::membrane::MembraneShell;
use shellindent_theory::tension_field::{TensionField, TensionFieldSolution};
use shellindent_theory::{Model, ModelSolution};
use std::process::Command;

/// The records of `shellindent ARGS --json`, each as the numbers of `KEYS` read from the
/// program's text with Rust's correctly rounded parser (serde_json's default float parser
/// may miss the last bit, which this comparison must not).
fn program(args: &[&str], keys: &[&str]) -> Vec<Vec<f64>> {
    let out = Command::new(env!("CARGO_BIN_EXE_shellindent"))
        .args(args)
        .arg("--json")
        .output()
        .expect("the binary runs");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).expect("UTF-8");
    let column = |key: &str| -> Vec<f64> {
        let tag = format!("\"{key}\": ");
        text.match_indices(&tag)
            .map(|(i, _)| {
                let rest = &text[i + tag.len()..];
                let end = rest.find([',', '\n', '}']).unwrap_or(rest.len());
                rest[..end]
                    .trim()
                    .parse::<f64>()
                    .unwrap_or_else(|e| panic!("{key}: {:?}: {e}", &rest[..end]))
            })
            .collect()
    };
    let columns: Vec<Vec<f64>> = keys.iter().map(|k| column(k)).collect();
    (0..columns[0].len())
        .map(|r| columns.iter().map(|c| c[r]).collect())
        .collect()
}

const WRINKLED: [&str; 5] = ["force", "c", "l_inner", "l_outer", "nodes"];

/// (F, C, L_I, L_O, nodes) of a tension-field solution, as [`WRINKLED`] reads them.
fn wrinkled(s: &TensionFieldSolution) -> Vec<f64> {
    vec![s.force, s.c, s.l_inner, s.l_outer, s.stats().nodes as f64]
}

/// Solves of every model at other depths, to leave whatever state a solve could leave.
fn other_solves() {
    let tf = TensionField::default();
    sweep(&tf, &[3.0, 10.0, 100.0])
        .into_result()
        .expect("tension-field sweep");
    tf.solve_depth(7.5, None).expect("tension field at 7.5");
    sweep(&MembraneShell::default(), &[1.0, 4.0, 20.0])
        .into_result()
        .expect("membrane sweep");
    BendingShell::new(52.5, 0.3)
        .expect("τ = 52.5")
        .solve_depth(1.0, None)
        .expect("bending at Δ = 1");
}

#[test]
fn a_solve_after_other_solves_equals_a_fresh_process_to_the_bit() {
    let fresh_one = program(&["ft", "--delta", "5"], &WRINKLED).remove(0);
    let fresh_sweep = program(&["ft", "--sweep", "4:6:3"], &WRINKLED);
    let fresh_membrane = program(&["axisym", "--delta", "4"], &["force", "nodes"]).remove(0);

    let tf = TensionField::default();
    let first = wrinkled(&tf.solve_depth(5.0, None).expect("Δ = 5"));
    other_solves();
    let after = wrinkled(&tf.solve_depth(5.0, None).expect("Δ = 5"));
    let in_thread = std::thread::spawn(|| {
        other_solves();
        wrinkled(
            &TensionField::default()
                .solve_depth(5.0, None)
                .expect("Δ = 5"),
        )
    })
    .join()
    .expect("the thread ends");
    for got in [first, after, in_thread] {
        assert_eq!(got, fresh_one, "one depth: library vs fresh process");
    }

    let swept: Vec<Vec<f64>> = sweep(&tf, &[4.0, 5.0, 6.0])
        .into_result()
        .expect("sweep 4, 5, 6")
        .iter()
        .map(wrinkled)
        .collect();
    assert_eq!(swept, fresh_sweep, "sweep: library vs fresh process");

    let m = MembraneShell::default()
        .solve_depth(4.0, None)
        .expect("Δ = 4");
    assert_eq!(vec![m.force, m.stats().nodes as f64], fresh_membrane);

    // Inside the sweep Δ = 5 starts from the secant predictor: the same state to the
    // solver's accuracy (tol = 1e-6: F to 1e-8, L_O to 1e-7, L_I to 1e-6).
    let (s, c) = (&swept[1], &fresh_one);
    for (what, i, acc) in [("F", 0, 1e-8), ("L_O", 3, 1e-7), ("L_I", 2, 1e-6)] {
        let rel = (s[i] / c[i] - 1.0).abs();
        eprintln!("Δ = 5, {what}: sweep vs cold {rel:.2e}");
        assert!(
            rel < acc,
            "{what}: sweep {} vs cold {}: {rel:.2e}",
            s[i],
            c[i]
        );
    }
}
