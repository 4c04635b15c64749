//! The sixth-order method (`Method::Mirk6`) against closed-form solutions: observed order of
//! the nodes and of the interpolant (values and slopes), every reference problem at the
//! benchmark tolerance, and its collocation Jacobian against differences of its residuals.

use shellindent_bvp::almost_block_diagonal::BlockJacobian;
use shellindent_bvp::collocation::{Collocation, Rhs};
use shellindent_bvp::mirk6;
use shellindent_bvp::reference_problems::{self as refp, Reference};
use shellindent_bvp::{solve, BvpProblem, Guess, Method, Options, Status};

fn sixth(tol: f64) -> Options {
    Options {
        tol,
        method: Method::Mirk6,
        ..Default::default()
    }
}

/// Max errors of `y_0` at the nodes, of `y_0` and of `y_0'` (= `y_1` for these problems)
/// on 1001 points, against the closed form (`y_0'` by a central difference of it).
fn errors(p: &dyn Reference, sol: &shellindent_bvp::Solution) -> (f64, f64, f64) {
    let nodes = sol
        .x
        .iter()
        .zip(sol.component(0))
        .map(|(&x, y)| (y - p.exact(x)).abs())
        .fold(0.0, f64::max);
    let (a, b) = sol.interpolant.domain();
    let (mut val, mut der) = (0.0f64, 0.0f64);
    for i in 0..=1000 {
        let x = a + (b - a) * i as f64 / 1000.0;
        val = val.max((sol.eval(x)[0] - p.exact(x)).abs());
        if i > 0 && i < 1000 {
            // A fourth-order central difference of the closed form (error ~1e-13).
            let e = 1e-4 * (b - a);
            let d = |h: f64| p.exact(x + h) - p.exact(x - h);
            let exact_slope = (8.0 * d(e) - d(2.0 * e)) / (12.0 * e);
            der = der.max((sol.interpolant.derivative(x)[0] - exact_slope).abs());
        }
    }
    (nodes, val, der)
}

#[test]
fn observed_order_is_six_at_the_nodes_and_between_them() {
    let problems: Vec<Box<dyn Reference>> = vec![
        Box::new(refp::Exponential { analytic: true }),
        Box::new(refp::Bratu { upper: false }),
        Box::new(refp::Emden { analytic: true }),
    ];
    for p in problems {
        let g0 = p.guess();
        let (a, b) = (g0.x[0], g0.x[g0.x.len() - 1]);
        let mut errs = vec![];
        for m in [5usize, 9, 17] {
            let x: Vec<f64> = (0..m)
                .map(|i| a + (b - a) * i as f64 / (m - 1) as f64)
                .collect();
            let guess = Guess::from_fn(x, vec![], |t| vec![p.exact(t), 0.0]);
            let opt = Options {
                tol: 1e-12,
                fixed_mesh: true,
                method: Method::Mirk6,
                ..Default::default()
            };
            let sol = solve(p.as_ref(), guess, &opt).expect("valid");
            assert_eq!(
                sol.status,
                Status::Converged,
                "{}: {}",
                p.name(),
                sol.message
            );
            errs.push(errors(p.as_ref(), &sol));
        }
        eprintln!("{}: (nodes, values, slopes) {errs:?}", p.name());
        for w in errs.windows(2) {
            let node = (w[0].0 / w[1].0).log2();
            let value = (w[0].1 / w[1].1).log2();
            assert!((5.6..6.6).contains(&node), "{}: nodes {errs:?}", p.name());
            assert!((5.5..6.6).contains(&value), "{}: values {errs:?}", p.name());
            let slope = (w[0].2 / w[1].2).log2();
            assert!((4.5..5.6).contains(&slope), "{}: slopes {errs:?}", p.name());
        }
    }
}

/// At tol 1e-6 and 1e-8 every reference problem converges, with errors against the closed
/// form below the tolerance (the nodes and errors of the fourth-order method are printed
/// beside them).
#[test]
fn every_reference_problem_solves_at_tol_1e_6() {
    for p in refp::all() {
        let s6 = solve(p.as_ref(), p.guess(), &sixth(1e-6)).expect("valid input");
        assert!(s6.converged(), "{}: {}", p.name(), s6.message);
        let s4 = solve(p.as_ref(), p.guess(), &Options::with_tol(1e-6)).expect("valid input");
        let (e6, e4) = (errors(p.as_ref(), &s6).1, errors(p.as_ref(), &s4).1);
        eprintln!(
            "{:16} sixth order: {:4} nodes, error {e6:.2e}; fourth: {:4} nodes, error {e4:.2e}",
            p.name(),
            s6.x.len(),
            s4.x.len()
        );
        let s8 = solve(p.as_ref(), p.guess(), &sixth(1e-8)).expect("valid input");
        let e8 = errors(p.as_ref(), &s8).1;
        eprintln!(
            "{:16} sixth order at tol 1e-8: {:4} nodes, error {e8:.2e}",
            p.name(),
            s8.x.len()
        );
        assert!(
            e6 < 1e-6 && e8 < 1e-8,
            "{}: errors {e6:.2e}, {e8:.2e}",
            p.name()
        );
        for (got, want) in s6.p.iter().zip(p.exact_parameters()) {
            assert!((got - want).abs() < 1e-8, "{}: p = {got}", p.name());
        }
    }
}

/// The analytic Jacobian blocks of the sixth-order residuals against central differences
/// of those residuals, with a parameter (Sturm–Liouville) and the singular term (Emden).
#[test]
fn jacobian_blocks_match_differences_of_the_residuals() {
    fn check<P: BvpProblem>(p: &P, x: &[f64], y: &[f64], par: &[f64], singular: bool) {
        let (n, k, m) = (p.dimension(), p.parameters(), x.len());
        let (s, d) = if singular {
            let s = p.singular_term().expect("S");
            // (I − S)^{-1} for the diagonal S of Emden's problem.
            let d = (0..n * n)
                .map(|i| {
                    if i % (n + 1) == 0 {
                        1.0 / (1.0 - s[i])
                    } else {
                        0.0
                    }
                })
                .collect();
            (Some(s), Some(d))
        } else {
            (None, None)
        };
        let rhs = Rhs::new(p, x[0], s, d);
        let mut col = Collocation::default();
        mirk6::residuals_into(&rhs, x, y, par, &mut col);
        let mut jac = BlockJacobian::zeros(n, k, m);
        let mut work = mirk6::JacobianWork::default();
        mirk6::jacobian_blocks(&rhs, x, y, par, &col, &mut jac, &mut work);
        let res = |y: &[f64], par: &[f64]| {
            let mut c = Collocation::default();
            mirk6::residuals_into(&rhs, x, y, par, &mut c);
            c.res
        };
        let e = 1e-6;
        for node in 0..m {
            for c in 0..n {
                let (mut yp, mut ym) = (y.to_vec(), y.to_vec());
                yp[node * n + c] += e;
                ym[node * n + c] -= e;
                let (rp, rm) = (res(&yp, par), res(&ym, par));
                for i in 0..m - 1 {
                    for r in 0..n {
                        let fd = (rp[i * n + r] - rm[i * n + r]) / (2.0 * e);
                        let an = if node == i {
                            jac.a[(i * n + r) * n + c]
                        } else if node == i + 1 {
                            jac.c[(i * n + r) * n + c]
                        } else {
                            0.0
                        };
                        assert!((fd - an).abs() < 1e-6 * (1.0 + fd.abs()), "y: {fd} vs {an}");
                    }
                }
            }
        }
        for c in 0..k {
            let (mut pp, mut pm) = (par.to_vec(), par.to_vec());
            pp[c] += e;
            pm[c] -= e;
            let (rp, rm) = (res(y, &pp), res(y, &pm));
            for idx in 0..(m - 1) * n {
                let fd = (rp[idx] - rm[idx]) / (2.0 * e);
                let an = jac.p[idx * k + c];
                assert!((fd - an).abs() < 1e-6 * (1.0 + fd.abs()), "p: {fd} vs {an}");
            }
        }
    }
    let x: Vec<f64> = (0..6).map(|i| 0.1 + 0.5 * i as f64).collect();
    let y: Vec<f64> = (0..12).map(|i| (0.3 * i as f64).sin()).collect();
    check(
        &refp::SturmLiouville { analytic: true },
        &x,
        &y,
        &[1.3],
        false,
    );
    check(&refp::Bratu { upper: false }, &x, &y, &[], false);
    let xe: Vec<f64> = (0..6).map(|i| 0.2 * i as f64).collect();
    check(&refp::Emden { analytic: true }, &xe, &y, &[], true);
}
