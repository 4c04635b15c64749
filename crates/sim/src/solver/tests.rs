//! Tests of the Newton solver and the factorizer.

use super::*;
use crate::mesh::{Mesh, Sizing};
use crate::model::ShellModel;
use crate::shell::Material;

fn crumpled() -> (ShellModel, Vec<f64>) {
    let mesh = Mesh::cap(1.0, 0.6, &Sizing::uniform(0.08), 0);
    let mat = Material {
        young: 1.0,
        poisson: 0.3,
        thickness: 0.02,
    };
    let mut m = ShellModel::new(mesh, mat, 0.0);
    let e = m.mesh.edge_ring();
    m.clamp_ring(e);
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
