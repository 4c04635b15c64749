//! The tension-field model between the onset Δ_c ≈ 2.5196 and Δ = 3.5, through every way a
//! user reaches it (one depth, a list, a coarse and a fine sweep, as `shellindent ft` calls
//! the model), against an independent scipy computation (`bench/ref_ft.py --near-onset`,
//! stored in `bench/ref_ft_near_onset.jsonl`, produced by
//! `python bench/ref_ft.py --near-onset --deltas 2.5205 2.521 2.522 2.525 2.741 3.045` followed
//! by the 98 depths 2.53, 2.54, …, 3.5; tol 1e-8, trusted to ~1e-10 as in `bench/REFERENCE.md` (D)).
//!
//! The equations also admit a wrinkled annulus of zero width (L_I = L_O, where the closure
//! as printed reads 0 = 0); these tests fail if the solver returns it, and check that the
//! width grows out of the onset like (Δ − Δ_c)^{1/2}.

use shellindent_theory::tension_field::{onset_depth, TensionField, TensionFieldSolution};
use shellindent_theory::Model;

/// One line of the reference file.
struct Reference {
    delta: f64,
    force: f64,
    c: f64,
    l_inner: f64,
    l_outer: f64,
}

fn references() -> Vec<Reference> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../bench/ref_ft_near_onset.jsonl"
    );
    let text = std::fs::read_to_string(path).expect("bench/ref_ft_near_onset.jsonl");
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).expect("a JSON line");
            let get = |k: &str| v[k].as_f64().expect(k);
            Reference {
                delta: get("Delta"),
                force: get("F"),
                c: get("C"),
                l_inner: get("L_I"),
                l_outer: get("L_O"),
            }
        })
        .collect()
}

fn reference_at(refs: &[Reference], delta: f64) -> &Reference {
    refs.iter()
        .find(|r| (r.delta - delta).abs() < 1e-9)
        .unwrap_or_else(|| panic!("no reference value at Δ = {delta}"))
}

/// The same spacing as `shellindent ft --sweep a:b:n`.
fn linear_sweep(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| a + (b - a) * (i as f64 / (n - 1) as f64))
        .collect()
}

/// What `shellindent ft --delta LIST` and `--sweep` do: each depth from the last solution.
fn as_the_program_does(model: &TensionField, deltas: &[f64]) -> Vec<TensionFieldSolution> {
    let mut out: Vec<TensionFieldSolution> = vec![];
    for &d in deltas {
        let s = model
            .solve_depth(d, out.last())
            .unwrap_or_else(|e| panic!("Δ = {d}: {e}"));
        out.push(s);
    }
    out
}

/// F, C, L_I, L_O within 1e-6 relative (the solver's tolerance; the reference is good to
/// ~1e-10), and the width L_O − L_I within 1e-6 of L_O.
fn check(label: &str, s: &TensionFieldSolution, refs: &[Reference]) {
    let r = reference_at(refs, s.delta);
    for (got, want, what) in [
        (s.force, r.force, "F"),
        (s.c, r.c, "C"),
        (s.l_inner, r.l_inner, "L_I"),
        (s.l_outer, r.l_outer, "L_O"),
    ] {
        assert!(
            (got / want - 1.0).abs() < 1e-6,
            "{label}, Δ = {}: {what} = {got} vs the reference {want}",
            s.delta
        );
    }
    let (w, w_ref) = (s.l_outer - s.l_inner, r.l_outer - r.l_inner);
    assert!(
        w > 0.0 && (w - w_ref).abs() < 1e-6 * r.l_outer,
        "{label}, Δ = {}: width L_O − L_I = {w} vs the reference {w_ref}",
        s.delta
    );
}

#[test]
fn one_depth_at_a_time() {
    let refs = references();
    let model = TensionField::default();
    for d in [2.5205, 2.53, 2.741, 3.045, 3.35, 3.5] {
        let s = model
            .solve_depth(d, None)
            .unwrap_or_else(|e| panic!("Δ = {d}: {e}"));
        check("one depth", &s, &refs);
    }
}

#[test]
fn a_list_up_and_down() {
    let refs = references();
    let model = TensionField::default();
    for list in [[2.741, 3.045, 3.35], [3.35, 3.045, 2.741]] {
        for s in as_the_program_does(&model, &list) {
            check("list", &s, &refs);
        }
    }
}

#[test]
fn a_coarse_sweep() {
    let refs = references();
    let model = TensionField::default();
    for s in as_the_program_does(&model, &linear_sweep(2.6, 3.4, 5)) {
        check("--sweep 2.6:3.4:5", &s, &refs);
    }
}

#[test]
fn a_fine_sweep() {
    let refs = references();
    let model = TensionField::default();
    for s in as_the_program_does(&model, &linear_sweep(2.53, 3.5, 98)) {
        check("--sweep 2.53:3.5:98", &s, &refs);
    }
}

/// Close to the onset the annulus opens like `L_O − L_I ≈ w₁ (Δ − Δ_c)^{1/2}`: the local
/// exponent between neighbouring depths tends to 1/2, and the prefactor to a constant.
#[test]
fn the_width_grows_like_a_square_root() {
    let dc = onset_depth().expect("onset");
    let model = TensionField::default();
    let deltas = [2.5205, 2.521, 2.522, 2.525];
    let sols = as_the_program_does(&model, &deltas);
    let w: Vec<f64> = sols.iter().map(|s| s.l_outer - s.l_inner).collect();
    assert!(w.iter().all(|&x| x > 0.0), "widths {w:?}");
    for k in 1..deltas.len() {
        let slope = (w[k] / w[k - 1]).ln() / ((deltas[k] - dc) / (deltas[k - 1] - dc)).ln();
        println!(
            "Δ = {} … {}: d ln w / d ln(Δ − Δ_c) = {slope:.4}",
            deltas[k - 1],
            deltas[k]
        );
        assert!((slope - 0.5).abs() < 0.03, "local exponent {slope}");
    }
    let pre: Vec<f64> = w
        .iter()
        .zip(deltas)
        .map(|(w, d)| w / (d - dc).sqrt())
        .collect();
    println!("w/(Δ − Δ_c)^(1/2) = {pre:?}");
    assert!((pre[0] / pre[3] - 1.0).abs() < 0.03, "prefactors {pre:?}");
}
