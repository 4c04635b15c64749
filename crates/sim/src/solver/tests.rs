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

/// The benchmark's clamped cap (0.5 rad, uniform element size `h`) at the stress-free sphere
/// under pressure, and its Hessian there (positive definite).
fn pressurized_cap(h: f64) -> (ShellModel, Vec<f64>) {
    let mesh = Mesh::cap(1.0, 0.5, &Sizing::uniform(h), 0);
    let mat = Material {
        young: 70e9,
        poisson: 0.3,
        thickness: 3e-4,
    };
    let mut m = ShellModel::new(mesh, mat, 1e5);
    let e = m.mesh.edge_ring();
    m.clamp_ring(e);
    let mut g = vec![0.0; m.ndof()];
    let mut hv = vec![0.0; m.pattern.nnz()];
    m.assemble(&m.x_ref, &mut g, &mut hv);
    (m, hv)
}

/// The tree-parallel LLᵀ (`supernodal.rs`) against faer's own numeric LLᵀ on the same
/// symbolic structure: the same factor to round-off, whether the tree is cut for 1 or 4
/// threads; an indefinite matrix is refused as faer refuses it.
#[test]
fn tree_parallel_llt_matches_faers_factor() {
    use faer::sparse::linalg::cholesky::SymbolicCholeskyRaw as Raw;
    let (m, h) = pressurized_cap(0.02);
    let mut f = Factorizer::with_ordering(&m, Ordering::Metis).expect("symbolic");
    f.set_tree_parallel(false);
    assert!(f.factorize(&m, &h));
    let reference = f.values().to_vec();
    let scale = reference.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let (Raw::Supernodal(sn), Some(perm)) = (f.symbolic().raw(), f.symbolic().perm()) else {
        panic!("expected a supernodal factor with a permutation");
    };
    let p = &m.pattern;
    for threads in [1, 4] {
        let plan =
            super::supernodal::TreePlan::new(sn, &p.col_ptr, &p.row_idx, perm.arrays().1, threads);
        let (subtrees, top) = plan.cut();
        if threads > 1 {
            assert!(subtrees >= 4 && top >= 1, "cut {subtrees} / {top}");
        } else {
            assert!(subtrees >= 1 && top == 0, "cut {subtrees} / {top}");
        }
        let mut values = vec![f64::NAN; reference.len()];
        assert!(plan.factorize(&h, &mut values, faer::Par::rayon(0)));
        let diff = values
            .iter()
            .zip(&reference)
            .fold(0.0f64, |a, (u, v)| a.max((u - v).abs()));
        assert!(
            diff <= 1e-12 * scale,
            "{threads} threads: {diff} vs {scale}"
        );
        let neg: Vec<f64> = h.iter().map(|v| -v).collect();
        assert!(!plan.factorize(&neg, &mut values, faer::Par::rayon(0)));
    }
    // through the factorizer (its default) and a solve
    f.set_tree_parallel(true);
    assert!(f.factorize(&m, &h));
    let ones = vec![1.0; m.ndof()];
    let mut x = vec![0.0; m.ndof()];
    p.sym_matvec(&h, &ones, &mut x);
    f.solve(&mut x);
    let err = x.iter().fold(0.0f64, |a, v| a.max((v - 1.0).abs()));
    assert!(err < 1e-8, "max |x - 1| = {err}");
}

/// METIS's order postordered by its elimination tree (the default) against the same order as
/// METIS returns it: the same solve to round-off, the same fill up to amalgamation, and
/// fewer supernodes (faer amalgamates only a supernode numbered right before its parent).
#[test]
fn postordered_metis_has_fewer_supernodes_and_the_same_solution() {
    let (m, h) = pressurized_cap(0.02);
    let raw = crate::pattern::metis_entity_order(&m.pattern.entity_adjacency(), m.n_nodes())
        .expect("metis");
    let raw = crate::pattern::entity_order_to_dofs(&raw, m.n_nodes());
    let mut f_raw = Factorizer::with_dof_permutation(&m, &raw).expect("symbolic");
    let mut f_post = Factorizer::with_ordering(&m, Ordering::Metis).expect("symbolic");
    let (n_raw, n_post) = (
        f_raw.supernode_widths().len(),
        f_post.supernode_widths().len(),
    );
    assert!(
        n_post > 0 && 2 * n_post < n_raw,
        "{n_post} vs {n_raw} supernodes"
    );
    // amalgamation adds explicit zeros, a few per cent at most
    let (z_raw, z_post) = (f_raw.factor_nnz() as f64, f_post.factor_nnz() as f64);
    assert!(z_post < 1.1 * z_raw, "{z_post} vs {z_raw} factor entries");
    let ones = vec![1.0; m.ndof()];
    let mut b = vec![0.0; m.ndof()];
    m.pattern.sym_matvec(&h, &ones, &mut b);
    for f in [&mut f_raw, &mut f_post] {
        assert!(f.factorize(&m, &h));
        let mut x = b.clone();
        f.solve(&mut x);
        let err = x.iter().fold(0.0f64, |a, v| a.max((v - 1.0).abs()));
        assert!(err < 1e-8, "max |x - 1| = {err}");
    }
    // a DOF ordering that is not a permutation is refused with the offending entry
    let mut bad = raw.clone();
    bad[1] = bad[0];
    let msg = Factorizer::with_dof_permutation(&m, &bad)
        .err()
        .expect("refused");
    assert!(msg.contains("not a permutation"), "{msg}");
    assert!(Factorizer::with_dof_permutation(&m, &raw[1..]).is_err());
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
