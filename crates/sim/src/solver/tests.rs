//! Tests of the Newton solver and the factorizer.

use super::*;
use crate::mesh::{Mesh, Sizing};
use crate::model::ShellModel;
use crate::shell::Material;

fn crumpled() -> (ShellModel, Vec<f64>) {
    let m = ShellModel::clamped_test_cap(0.6, 0.08, 0.0);
    let mut x = m.x_ref.clone();
    for (d, v) in x.iter_mut().enumerate() {
        if !m.fixed[d] {
            *v += 0.03 * ((d as f64) * 1.37).sin();
        }
    }
    (m, x)
}

/// From a crumpled state (indefinite Hessian) Newton with shifts and line search
/// returns to the stress-free reference, which is stable.
#[test]
fn recovers_reference_from_crumpled_state_with_shifts() {
    let (m, mut x) = crumpled();
    let mut nt = Newton::new(&m).expect("factorizer");
    let st = nt.solve(&m, &mut x, &NewtonOptions::new(1e-4, 1e-10, 0.08));
    assert!(st.status.is_success(), "{st:?}");
    assert!(st.shifts > 0, "expected an indefinite start: {st:?}");
    assert!(st.stable);
    // every factorization has its cause: the shifts, the failed unshifted attempt before
    // them (no factor held at the start), the final certificate
    let c = st.causes;
    assert_eq!(c.total(), st.factorizations, "{c:?}");
    assert_eq!(c.shift as usize, st.shifts, "{c:?}");
    assert_eq!(c.certificate, 1, "{c:?}");
    assert!(c.no_factor >= 1, "{c:?}");
    let err = x
        .iter()
        .zip(&m.x_ref)
        .take(3 * m.n_nodes())
        .fold(0.0f64, |a, (u, v)| a.max((u - v).abs()));
    assert!(err < 1e-6, "max deviation {err}");
}

/// Nested dissection gives a permutation, and the same Newton step as AMD.
#[test]
fn nested_dissection_amd_and_metis_agree() {
    let (m, x) = crumpled();
    let fwd = m.nested_dissection_order();
    let mut sorted = fwd.clone();
    sorted.sort_unstable();
    assert!(sorted.iter().enumerate().all(|(i, &v)| i == v));
    let mut g = vec![0.0; m.ndof()];
    let mut h = vec![0.0; m.pattern.nnz()];
    m.assemble(&m.x_ref, &mut g, &mut h);
    let _ = x;
    let rhs: Vec<f64> = (0..m.ndof())
        .map(|i| {
            if m.fixed[i] {
                0.0
            } else {
                (i as f64 * 0.1).cos()
            }
        })
        .collect();
    let mut sols = vec![];
    let metis = crate::pattern::metis_nested_dissection(&m.pattern.entity_adjacency(), m.n_nodes())
        .expect("metis");
    let mut sorted = metis.clone();
    sorted.sort_unstable();
    assert!(
        sorted.iter().enumerate().all(|(i, &v)| i == v),
        "a permutation"
    );
    for ord in [Ordering::NestedDissection, Ordering::Amd, Ordering::Metis] {
        let mut f = Factorizer::with_ordering(&m, ord).expect("symbolic");
        assert!(f.factorize(&m, &h));
        let mut r = rhs.clone();
        f.solve(&mut r);
        sols.push(r);
    }
    let scale = sols[1].iter().fold(0.0f64, |a, b| a.max(b.abs()));
    for other in [&sols[0], &sols[2]] {
        let diff = other
            .iter()
            .zip(&sols[1])
            .fold(0.0f64, |a, (u, v)| a.max((u - v).abs()));
        assert!(diff <= 1e-8 * scale, "{diff} vs {scale}");
    }
}

/// Running out of iterations is reported as a status, not a panic.
#[test]
fn iteration_limit_is_a_status() {
    let (m, mut x) = crumpled();
    let mut nt = Newton::new(&m).expect("factorizer");
    let mut opt = NewtonOptions::new(1e-4, 1e-10, 0.08);
    opt.max_iter = 1;
    let st = nt.solve(&m, &mut x, &opt);
    assert_eq!(st.status, NewtonStatus::MaxIterations);
    assert_eq!(st.iterations, 1);
    assert!(st.factorizations >= 2);
}

/// A load path of a pressurized clamped cap pushed at its pole (load steps solved one after
/// the other, each starting from the last state with the factor of the last certificate,
/// as a run does): both refactorization rules reach the states of exact Newton (a
/// factorization per iteration) with fewer factorizations, every one of them counted under
/// its cause.
#[test]
fn refactorization_rules_reach_the_exact_newton_states() {
    let mesh = Mesh::cap(1.0, 0.5, &Sizing::uniform(0.05), 0);
    let mat = Material {
        young: 1.0,
        poisson: 0.3,
        thickness: 0.01,
    };
    let mut m = ShellModel::new(mesh, mat, 1e-4);
    let e = m.mesh.edge_ring();
    m.clamp_ring(e);
    let path = |m: &mut ShellModel, policy: Refactorization, cg: usize| {
        let mut nt = Newton::new(m).expect("factorizer");
        let mut opt = NewtonOptions::new(1e-4, 1e-11, 0.05);
        opt.cg_iterations = cg;
        opt.refactorization = policy;
        let mut x = m.x_ref.clone();
        let (mut fact, mut cg_its) = (0, 0);
        for k in 1..=6 {
            m.point_loads = vec![(0, [0.0, 0.0, -4e-6 * k as f64])];
            let st = nt.solve(m, &mut x, &opt);
            assert!(
                st.status.is_success() && st.stable,
                "step {k}, {policy:?}: {st:?}"
            );
            assert_eq!(st.causes.total(), st.factorizations, "{st:?}");
            fact += st.factorizations;
            cg_its += st.cg_iterations;
        }
        eprintln!("{policy:?}, cg {cg}: {fact} factorizations, {cg_its} CG iterations");
        (x, fact)
    };
    let (x_exact, f_exact) = path(&mut m, Refactorization::SkiRental, 0);
    let (x_half, f_half) = path(&mut m, Refactorization::HalfLimit, 20);
    let (x_ski, f_ski) = path(&mut m, Refactorization::SkiRental, 20);
    assert!(2 * f_half < f_exact, "{f_half} vs {f_exact}");
    assert!(2 * f_ski < f_exact, "{f_ski} vs {f_exact}");
    let diff = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .fold(0.0f64, |s, (u, v)| s.max((u - v).abs()))
    };
    let scale = diff(&x_exact, &m.x_ref);
    assert!(
        diff(&x_ski, &x_exact) <= 1e-6 * scale,
        "{} vs {scale}",
        diff(&x_ski, &x_exact)
    );
    assert!(diff(&x_half, &x_exact) <= 1e-6 * scale);
}

/// The LDLᵀ pivot count is the inertia: on a diagonal matrix in the model's pattern (the
/// ordering permutes it, the count is invariant) the negative pivots are the negative
/// entries, for the small cap (simplicial factor) and a larger one (supernodal).
#[test]
fn negative_pivots_count_the_negative_eigenvalues() {
    for h in [0.08, 0.02] {
        let mesh = Mesh::cap(1.0, 0.6, &Sizing::uniform(h), 0);
        let mat = Material {
            young: 1.0,
            poisson: 0.3,
            thickness: 0.02,
        };
        let m = ShellModel::new(mesh, mat, 0.0);
        let mut fact = Factorizer::new(&m).expect("factorizer");
        let n = m.ndof();
        let mut hval = vec![0.0; m.pattern.nnz()];
        let negative = [3, n / 2, n - 1];
        for d in 0..n {
            hval[m.pattern.diag(d)] = if negative.contains(&d) {
                -2.0
            } else {
                1.0 + d as f64
            };
        }
        assert_eq!(fact.negative_pivots(), None, "no LDLᵀ factor held yet");
        assert!(fact.factorize_indefinite(&m, &hval));
        assert_eq!(
            fact.negative_pivots(),
            Some(3),
            "supernodal {}",
            fact.is_supernodal()
        );
        assert!(!fact.factorize(&m, &hval));
    }
}
