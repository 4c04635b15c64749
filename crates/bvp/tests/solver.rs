//! The solver against closed-form solutions: scipy's test problems, Bratu's problem,
//! the order of accuracy, Jacobians, failures, bad input, multipoint and continuation.

use shellindent_bvp::almost_block_diagonal::BlockJacobian;
use shellindent_bvp::collocation::{jacobian_blocks, residuals, Rhs};
use shellindent_bvp::multipoint::{Multipoint, MultipointProblem};
use shellindent_bvp::reference_problems::{self as refp, Reference};
use shellindent_bvp::{solve, BvpError, BvpProblem, Guess, Options, Status};

fn max_error(p: &dyn Reference, sol: &shellindent_bvp::Solution) -> f64 {
    let (a, b) = sol.interpolant.domain();
    (0..=1000)
        .map(|i| a + (b - a) * i as f64 / 1000.0)
        .map(|x| (sol.eval(x)[0] - p.exact(x)).abs())
        .fold(0.0, f64::max)
}

#[test]
fn every_reference_problem_solves_at_tol_1e_6() {
    let tol = 1e-6;
    for p in refp::all() {
        let sol = solve(p.as_ref(), p.guess(), &Options::with_tol(tol)).expect("valid input");
        assert_eq!(
            sol.status,
            Status::Converged,
            "{}: {}",
            p.name(),
            sol.message
        );
        let err = max_error(p.as_ref(), &sol);
        eprintln!(
            "{}: max error {err:.3e}, {} nodes",
            p.name(),
            sol.stats.nodes
        );
        // The residual tolerance bounds the error up to the problem's conditioning; on these
        // well-conditioned problems the error is well below tol: measured at most 4.1e-8
        // (sturm_liouville; exp 2.2e-8, bratu 1.2e-8, emden 9.1e-9, shock 3.6e-9), bound 3×.
        assert!(err < 1.2e-7, "{}: max error {err:e}", p.name());
        assert!(sol.stats.max_rms_residual < tol, "{}", p.name());
        for (got, want) in sol.p.iter().zip(p.exact_parameters()) {
            assert!((got - want).abs() < 10.0 * tol, "{}: p = {got}", p.name());
        }
        // The interpolant reproduces the nodal values and slopes.
        let n = sol.dimension();
        for (i, &x) in sol.x.iter().enumerate() {
            let y = sol.eval(x);
            let d = sol.interpolant.derivative(x);
            for j in 0..n {
                assert!((y[j] - sol.y[i * n + j]).abs() <= 1e-10 * (1.0 + y[j].abs()));
                assert!((d[j] - sol.yp[i * n + j]).abs() <= 1e-10 * (1.0 + d[j].abs()));
            }
        }
    }
}

#[test]
fn bratu_branches_are_distinct() {
    let lower = refp::Bratu { upper: false };
    let upper = refp::Bratu { upper: true };
    let opt = Options::with_tol(1e-8);
    let sl = solve(&lower, lower.guess(), &opt).expect("valid");
    let su = solve(&upper, upper.guess(), &opt).expect("valid");
    // y(1/2) = 2 ln cosh(θ/4): ≈ 0.140 on the lower branch and ≈ 4.0 on the upper.
    let mid = |t: f64| 2.0 * (t / 4.0).cosh().ln();
    assert!((sl.eval(0.5)[0] - mid(lower.theta())).abs() < 1e-7);
    assert!((su.eval(0.5)[0] - mid(upper.theta())).abs() < 1e-6);
    assert!(su.eval(0.5)[0] > 3.9 && sl.eval(0.5)[0] < 0.2);
}

/// The collocation solution converges as h⁴ at the nodes (and between them: the cubic is
/// fourth-order accurate).
#[test]
fn observed_order_of_accuracy_is_four() {
    let problems: Vec<Box<dyn Reference>> = vec![
        Box::new(refp::Exponential { analytic: true }),
        Box::new(refp::Bratu { upper: false }),
        Box::new(refp::Emden { analytic: true }),
    ];
    for p in problems {
        let g0 = p.guess();
        let (a, b) = (g0.x[0], g0.x[g0.x.len() - 1]);
        let mut errors = vec![];
        for m in [9usize, 17, 33, 65] {
            let x: Vec<f64> = (0..m)
                .map(|i| a + (b - a) * i as f64 / (m - 1) as f64)
                .collect();
            let guess = Guess::from_fn(x, vec![], |t| {
                let y = p.exact(t);
                vec![y, 0.0]
            });
            let opt = Options {
                tol: 1e-10,
                fixed_mesh: true,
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
            errors.push(max_error(p.as_ref(), &sol));
        }
        eprintln!("{}: errors {errors:?}", p.name());
        for w in errors.windows(2) {
            let order = (w[0] / w[1]).log2();
            assert!(
                (3.6..4.6).contains(&order),
                "{}: errors {errors:?}",
                p.name()
            );
        }
    }
}

/// Analytic and difference Jacobians of the collocation system agree, blockwise.
#[test]
fn analytic_and_difference_jacobians_agree() {
    fn blocks<P: BvpProblem>(p: &P, x: &[f64], y: &[f64], par: &[f64]) -> BlockJacobian {
        let rhs = Rhs::new(
            p,
            x[0],
            p.singular_term(),
            p.singular_term().map(|s| {
                // (I - S)^{-1} for the 2 × 2 diagonal S of these problems.
                vec![1.0 / (1.0 - s[0]), 0.0, 0.0, 1.0 / (1.0 - s[3])]
            }),
        );
        let col = residuals(&rhs, x, y, par);
        let mut j = BlockJacobian::zeros(p.dimension(), p.parameters(), x.len());
        jacobian_blocks(&rhs, x, y, par, &col, &mut j, &mut Default::default());
        j
    }
    let x: Vec<f64> = (0..7).map(|i| 0.05 + i as f64 * 0.15).collect();
    let y: Vec<f64> = (0..14).map(|i| 0.3 + 0.1 * (i as f64).sin()).collect();
    let pairs: Vec<(BlockJacobian, BlockJacobian)> = vec![
        (
            blocks(&refp::SturmLiouville { analytic: true }, &x, &y, &[1.3]),
            blocks(&refp::SturmLiouville { analytic: false }, &x, &y, &[1.3]),
        ),
        (
            blocks(&refp::Emden { analytic: true }, &x, &y, &[]),
            blocks(&refp::Emden { analytic: false }, &x, &y, &[]),
        ),
        (
            blocks(&refp::Exponential { analytic: true }, &x, &y, &[]),
            blocks(&refp::Exponential { analytic: false }, &x, &y, &[]),
        ),
    ];
    for (an, fd) in pairs {
        for (u, v) in
            an.a.iter()
                .chain(&an.c)
                .chain(&an.p)
                .zip(fd.a.iter().chain(&fd.c).chain(&fd.p))
        {
            assert!((u - v).abs() < 1e-6 * (1.0 + u.abs()), "{u} vs {v}");
        }
    }
    // And the solves agree.
    for analytic in [true, false] {
        let p = refp::SturmLiouville { analytic };
        let sol = solve(&p, p.guess(), &Options::with_tol(1e-6)).expect("valid");
        assert!(sol.converged());
        assert!((sol.p[0] - 1.0).abs() < 1e-6);
    }
}

#[test]
fn too_many_nodes_is_reported() {
    let p = refp::Exponential { analytic: true };
    let guess = Guess::from_fn(vec![0.0, 1.0], vec![], |_| vec![0.0, 0.0]);
    let opt = Options {
        tol: 1e-5,
        max_nodes: 5,
        ..Default::default()
    };
    let sol = solve(&p, guess, &opt).expect("valid");
    assert_eq!(sol.status, Status::TooManyNodes);
    assert!(sol.message.contains("max_nodes"));
}

/// `y' = 0` with `y₁(a) = 0`, `y₁(b) = 1` has no solution: the Jacobian is singular
/// (scipy's `undefined_fun`).
struct Undefined;
impl BvpProblem for Undefined {
    fn dimension(&self) -> usize {
        2
    }
    fn rhs(&self, _x: f64, _y: &[f64], _p: &[f64], f: &mut [f64]) {
        f[0] = 0.0;
        f[1] = 0.0;
    }
    fn bc(&self, ya: &[f64], yb: &[f64], _p: &[f64], g: &mut [f64]) {
        g[0] = ya[0];
        g[1] = yb[0] - 1.0;
    }
}

#[test]
fn singular_jacobian_is_reported() {
    let guess = Guess::from_fn(vec![0.0, 0.25, 0.5, 0.75, 1.0], vec![], |_| vec![0.0, 0.0]);
    let sol = solve(&Undefined, guess, &Options::default()).expect("valid");
    assert_eq!(sol.status, Status::SingularJacobian);
}

/// Bratu with λ = 5 > λ_c ≈ 3.51 has no solution at all.
struct BratuLambda(f64);
impl BvpProblem for BratuLambda {
    fn dimension(&self) -> usize {
        2
    }
    fn rhs(&self, _x: f64, y: &[f64], _p: &[f64], f: &mut [f64]) {
        f[0] = y[1];
        f[1] = -self.0 * y[0].exp();
    }
    fn bc(&self, ya: &[f64], yb: &[f64], _p: &[f64], g: &mut [f64]) {
        g[0] = ya[0];
        g[1] = yb[0];
    }
}

#[test]
fn a_problem_without_solution_does_not_converge() {
    let guess = Guess::from_fn(vec![0.0, 0.25, 0.5, 0.75, 1.0], vec![], |_| vec![0.0, 0.0]);
    let opt = Options {
        tol: 1e-6,
        max_nodes: 2000,
        ..Default::default()
    };
    let sol = solve(&BratuLambda(5.0), guess, &opt).expect("valid");
    assert_ne!(sol.status, Status::Converged, "{}", sol.message);
    assert!(!sol.message.is_empty());
}

#[test]
fn continuation_reuses_the_previous_solution() {
    let opt = Options::with_tol(1e-8);
    let guess = Guess::from_fn(vec![0.0, 0.25, 0.5, 0.75, 1.0], vec![], |_| vec![0.0, 0.0]);
    let first = solve(&BratuLambda(1.0), guess.clone(), &opt).expect("valid");
    assert!(first.converged());
    let cold = solve(&BratuLambda(1.05), guess, &opt).expect("valid");
    let warm = solve(&BratuLambda(1.05), &first, &opt).expect("valid");
    assert!(cold.converged() && warm.converged());
    assert!(warm.stats.newton_iterations <= cold.stats.newton_iterations);
    assert!((warm.eval(0.5)[0] - cold.eval(0.5)[0]).abs() < 1e-7);
}

#[test]
fn bad_input_is_a_typed_error() {
    let p = refp::Exponential { analytic: true };
    let ok_x = vec![0.0, 0.5, 1.0];
    let ok_y = vec![0.0; 6];
    let cases: Vec<(Guess, Options)> = vec![
        (
            Guess {
                x: ok_x.clone(),
                y: vec![0.0; 5],
                p: vec![],
            },
            Options::default(),
        ),
        (
            Guess {
                x: ok_x.clone(),
                y: ok_y.clone(),
                p: vec![1.0],
            },
            Options::default(),
        ),
        (
            Guess {
                x: ok_x.clone(),
                y: vec![0.0, f64::NAN, 0.0, 0.0, 0.0, 0.0],
                p: vec![],
            },
            Options::default(),
        ),
        (
            Guess {
                x: vec![0.0, 0.7, 0.5, 1.0],
                y: vec![0.0; 8],
                p: vec![],
            },
            Options::default(),
        ),
        (
            Guess {
                x: vec![1.0, 0.5, 0.0],
                y: ok_y.clone(),
                p: vec![],
            },
            Options::default(),
        ),
        (
            Guess {
                x: vec![0.0],
                y: vec![0.0; 2],
                p: vec![],
            },
            Options::default(),
        ),
        (
            Guess {
                x: ok_x.clone(),
                y: ok_y.clone(),
                p: vec![],
            },
            Options::with_tol(0.0),
        ),
        (
            Guess {
                x: ok_x.clone(),
                y: ok_y.clone(),
                p: vec![],
            },
            Options::with_tol(-1e-3),
        ),
        (
            Guess {
                x: ok_x.clone(),
                y: ok_y.clone(),
                p: vec![],
            },
            Options::with_tol(f64::NAN),
        ),
    ];
    let expected = [
        "initial values",
        "parameter guess",
        "non-finite",
        "increase strictly",
        "a < b",
        "mesh nodes",
        "tol = 0",
        "tol = -0.001",
        "tol = NaN",
    ];
    for ((g, o), want) in cases.into_iter().zip(expected) {
        let err: BvpError = solve(&p, g, &o).expect_err("bad input");
        let msg = err.to_string();
        assert!(msg.contains(want), "{msg:?} should mention {want:?}");
    }
}

/// A free-boundary (obstacle) problem as a two-region multipoint problem: `u'' = 1` on
/// `(0, s)`, `u'' = 0` on `(s, 1)`, `u(0) = a`, `u(1) = 0`, `u` and `u'` continuous at `s`,
/// and contact `u'(s) = 0` there. The solution is `u = (x - s)²/2` with `s = √(2a)`, then
/// `u = 0`.
struct Obstacle {
    a: f64,
}
impl MultipointProblem for Obstacle {
    fn regions(&self) -> usize {
        2
    }
    fn dimension(&self, _region: usize) -> usize {
        2
    }
    fn parameters(&self) -> usize {
        1
    }
    fn intervals(&self, p: &[f64], x: &mut [(f64, f64)]) {
        x.copy_from_slice(&[(0.0, p[0]), (p[0], 1.0)]);
    }
    fn rhs(&self, region: usize, _x: f64, y: &[f64], _p: &[f64], f: &mut [f64]) {
        f[0] = y[1];
        f[1] = if region == 0 { 1.0 } else { 0.0 };
    }
    fn rhs_jacobian(
        &self,
        _region: usize,
        _x: f64,
        _y: &[f64],
        _p: &[f64],
        dfdy: &mut [f64],
        dfdp: &mut [f64],
    ) -> bool {
        dfdy.copy_from_slice(&[0.0, 1.0, 0.0, 0.0]);
        dfdp.copy_from_slice(&[0.0, 0.0]);
        true
    }
    fn bc(&self, left: &[&[f64]], right: &[&[f64]], _p: &[f64], g: &mut [f64]) {
        g[0] = left[0][0] - self.a;
        g[1] = right[0][0] - left[1][0];
        g[2] = right[0][1] - left[1][1];
        g[3] = right[0][1];
        g[4] = right[1][0];
    }
}

#[test]
fn multipoint_free_boundary_is_found() {
    for analytic in [true, false] {
        let obstacle = Obstacle { a: 0.18 };
        let wrapped = Multipoint::new(&obstacle);
        let s: Vec<f64> = (0..6).map(|i| i as f64 / 5.0).collect();
        let guess = wrapped.guess(s, vec![0.5], |r, x| {
            if r == 0 {
                vec![0.18 * (1.0 - x / 0.5), -0.36]
            } else {
                vec![0.0, 0.0]
            }
        });
        let sol = if analytic {
            solve(&wrapped, guess, &Options::with_tol(1e-8))
        } else {
            struct NoJac<'a>(&'a Multipoint<'a, Obstacle>);
            impl BvpProblem for NoJac<'_> {
                fn dimension(&self) -> usize {
                    self.0.dimension()
                }
                fn parameters(&self) -> usize {
                    self.0.parameters()
                }
                fn rhs(&self, x: f64, y: &[f64], p: &[f64], f: &mut [f64]) {
                    self.0.rhs(x, y, p, f)
                }
                fn bc(&self, ya: &[f64], yb: &[f64], p: &[f64], g: &mut [f64]) {
                    self.0.bc(ya, yb, p, g)
                }
            }
            solve(&NoJac(&wrapped), guess, &Options::with_tol(1e-8))
        }
        .expect("valid");
        assert!(sol.converged(), "{}", sol.message);
        let s_exact = (2.0f64 * 0.18).sqrt();
        assert!((sol.p[0] - s_exact).abs() < 1e-9, "s = {}", sol.p[0]);
        for x in [0.1, 0.3, 0.55, 0.7, 0.9] {
            let y = wrapped.eval(&sol, if x < sol.p[0] { 0 } else { 1 }, x);
            let u = if x < s_exact {
                0.5 * (x - s_exact).powi(2)
            } else {
                0.0
            };
            assert!((y[0] - u).abs() < 1e-9, "u({x}) = {} vs {u}", y[0]);
        }
    }
}
