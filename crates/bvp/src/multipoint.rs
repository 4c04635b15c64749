//! Multipoint problems: several regions joined at interior points, which may be unknowns.
//!
//! Region `r` lives on its own interval `[a_r, b_r]`, given by
//! [`MultipointProblem::intervals`] as functions of the parameters `p` (a free boundary is
//! simply an end that is a parameter). Regions usually share their ends (`b_r = a_{r+1}`),
//! but each may use its own independent variable (a stretched coordinate near a
//! singularity, say), so the intervals are not required to join. Each region is mapped onto
//! `s ∈ [0, 1]` by `x = a_r + s (b_r - a_r)`, so that with `L_r = b_r - a_r`
//!
//! ```text
//!   d y_r / ds = L_r f_r(x_r + s L_r, y_r, p),
//! ```
//!
//! and all regions become one two-point problem on `[0, 1]` for the stacked unknown
//! `Y = (y_0, y_1, …, y_{R-1})` of dimension `Σ n_r`. Its boundary conditions see every
//! region's values at both of its ends, so interface conditions such as
//! `y_0(x_1⁻) = y_1(x_1⁺)` are ordinary boundary conditions of the stacked problem.
//! A singular term `S y / (x - a_0)` of the first region maps to `S y_0 / s` unchanged.

use crate::{BvpProblem, Guess, Solution};

/// A problem posed on several regions.
pub trait MultipointProblem {
    /// The number of regions `R`.
    fn regions(&self) -> usize;
    /// The dimension `n_r` of region `r`.
    fn dimension(&self, region: usize) -> usize;
    /// The number of unknown parameters (breakpoints that are free count among them).
    fn parameters(&self) -> usize {
        0
    }
    /// The interval `[a_r, b_r]` of each region for parameters `p` (`a_r < b_r`).
    fn intervals(&self, p: &[f64], ends: &mut [(f64, f64)]);
    /// The right-hand side of region `r` in the physical variable `x`.
    fn rhs(&self, region: usize, x: f64, y: &[f64], p: &[f64], f: &mut [f64]);
    /// The Jacobians `∂f_r/∂y` (`n_r × n_r`) and `∂f_r/∂p` (`n_r × k`) of region `r`, row-major;
    /// `false` (the default) for finite differences.
    fn rhs_jacobian(
        &self,
        _region: usize,
        _x: f64,
        _y: &[f64],
        _p: &[f64],
        _dfdy: &mut [f64],
        _dfdp: &mut [f64],
    ) -> bool {
        false
    }
    /// The `Σ n_r + k` boundary and interface residuals; `left[r]` and `right[r]` are region
    /// `r`'s values at `a_r` and `b_r`.
    fn bc(&self, left: &[&[f64]], right: &[&[f64]], p: &[f64], g: &mut [f64]);
    /// The singular term `S` (`n_0 × n_0`) of the first region at `a_0`, if any.
    fn singular_term(&self) -> Option<Vec<f64>> {
        None
    }
}

/// Region intervals `(a_r, b_r)` and their derivatives in each parameter.
type IntervalsAndDerivatives = (Vec<(f64, f64)>, Vec<Vec<(f64, f64)>>);
/// The parameters last seen, with their [`IntervalsAndDerivatives`].
type IntervalCache = (Vec<f64>, Vec<(f64, f64)>, Vec<Vec<(f64, f64)>>);

/// The stacked two-point problem on `[0, 1]` of a [`MultipointProblem`].
pub struct Multipoint<'a, M: MultipointProblem + ?Sized> {
    pub problem: &'a M,
    offsets: Vec<usize>,
    /// The intervals and their derivatives in p (row c: d(a_r, b_r)/dp_c) for the last p
    /// seen: the same p comes back at every node.
    cache: std::cell::RefCell<Option<IntervalCache>>,
}

impl<'a, M: MultipointProblem + ?Sized> Multipoint<'a, M> {
    pub fn new(problem: &'a M) -> Self {
        let mut offsets = vec![0];
        for r in 0..problem.regions() {
            offsets.push(offsets[r] + problem.dimension(r));
        }
        Multipoint {
            problem,
            offsets,
            cache: std::cell::RefCell::new(None),
        }
    }

    /// Intervals at `p` and their derivatives in each parameter (central differences),
    /// computed once per distinct `p`.
    fn intervals_and_derivatives(&self, p: &[f64]) -> IntervalsAndDerivatives {
        if let Some((cp, iv, d)) = self.cache.borrow().as_ref() {
            if cp.as_slice() == p {
                return (iv.clone(), d.clone());
            }
        }
        let iv = self.intervals(p);
        let mut d = Vec::with_capacity(p.len());
        for c in 0..p.len() {
            let hp = 1e-6 * (1.0 + p[c].abs());
            let mut pp = p.to_vec();
            pp[c] += hp;
            let up = self.intervals(&pp);
            pp[c] -= 2.0 * hp;
            let dn = self.intervals(&pp);
            d.push(
                up.iter()
                    .zip(&dn)
                    .map(|(u, w)| ((u.0 - w.0) / (2.0 * hp), (u.1 - w.1) / (2.0 * hp)))
                    .collect(),
            );
        }
        *self.cache.borrow_mut() = Some((p.to_vec(), iv.clone(), d.clone()));
        (iv, d)
    }

    /// Where region `r`'s components sit in the stacked vector.
    pub fn range(&self, region: usize) -> std::ops::Range<usize> {
        self.offsets[region]..self.offsets[region + 1]
    }

    /// The regions' intervals for parameters `p`.
    pub fn intervals(&self, p: &[f64]) -> Vec<(f64, f64)> {
        let mut x = vec![(0.0, 1.0); self.problem.regions()];
        self.problem.intervals(p, &mut x);
        x
    }

    /// A stacked initial guess on the mesh `s` of `[0, 1]` from a function of the region and the
    /// physical position.
    pub fn guess(
        &self,
        s: Vec<f64>,
        p: Vec<f64>,
        mut y: impl FnMut(usize, f64) -> Vec<f64>,
    ) -> Guess {
        let xb = self.intervals(&p);
        let mut vals = Vec::with_capacity(s.len() * self.offsets[self.offsets.len() - 1]);
        for &si in &s {
            for r in 0..self.problem.regions() {
                let x = xb[r].0 + si * (xb[r].1 - xb[r].0);
                vals.extend(y(r, x));
            }
        }
        Guess { x: s, y: vals, p }
    }

    /// Region `r` of a solution: the physical positions of the mesh nodes and the values there.
    pub fn region(&self, sol: &Solution, region: usize) -> (Vec<f64>, Vec<Vec<f64>>) {
        let (a, b) = self.intervals(&sol.p)[region];
        let n = self.offsets[self.offsets.len() - 1];
        let rg = self.range(region);
        let x = sol.x.iter().map(|s| a + s * (b - a)).collect();
        let y = (0..sol.x.len())
            .map(|i| sol.y[i * n + rg.start..i * n + rg.end].to_vec())
            .collect();
        (x, y)
    }

    /// Region `r` of a solution at the position `x` of that region's variable.
    pub fn eval(&self, sol: &Solution, region: usize, x: f64) -> Vec<f64> {
        let (a, b) = self.intervals(&sol.p)[region];
        let all = sol.eval((x - a) / (b - a));
        all[self.range(region)].to_vec()
    }
}

impl<M: MultipointProblem + ?Sized> BvpProblem for Multipoint<'_, M> {
    fn dimension(&self) -> usize {
        self.offsets[self.offsets.len() - 1]
    }
    fn parameters(&self) -> usize {
        self.problem.parameters()
    }
    fn rhs(&self, s: f64, y: &[f64], p: &[f64], f: &mut [f64]) {
        let xb = match self.cache.borrow().as_ref() {
            Some((cp, iv, _)) if cp.as_slice() == p => iv.clone(),
            _ => self.intervals(p),
        };
        for r in 0..self.problem.regions() {
            let len = xb[r].1 - xb[r].0;
            let rg = self.range(r);
            let x = xb[r].0 + s * len;
            self.problem
                .rhs(r, x, &y[rg.clone()], p, &mut f[rg.clone()]);
            for v in &mut f[rg] {
                *v *= len;
            }
        }
    }
    fn rhs_jacobian(
        &self,
        s: f64,
        y: &[f64],
        p: &[f64],
        dfdy: &mut [f64],
        dfdp: &mut [f64],
    ) -> bool {
        let n = self.dimension();
        let k = self.parameters();
        let (xb, dxb) = self.intervals_and_derivatives(p);
        dfdy.iter_mut().for_each(|v| *v = 0.0);
        for r in 0..self.problem.regions() {
            let rg = self.range(r);
            let nr = rg.len();
            let mut jy = vec![0.0; nr * nr];
            let mut jp = vec![0.0; nr * k];
            let len = xb[r].1 - xb[r].0;
            let x = xb[r].0 + s * len;
            if !self
                .problem
                .rhs_jacobian(r, x, &y[rg.clone()], p, &mut jy, &mut jp)
            {
                return false;
            }
            for i in 0..nr {
                for j in 0..nr {
                    dfdy[(rg.start + i) * n + rg.start + j] = len * jy[i * nr + j];
                }
            }
            if k > 0 {
                // d/dp [L f(x(s, p), y, p)] = L' f + L (f_x x' + f_p); breakpoint derivatives
                // and f_x by central differences.
                let mut f0 = vec![0.0; nr];
                self.problem.rhs(r, x, &y[rg.clone()], p, &mut f0);
                let hx = 1e-6 * (1.0 + x.abs());
                let mut fp = vec![0.0; nr];
                let mut fm = vec![0.0; nr];
                self.problem.rhs(r, x + hx, &y[rg.clone()], p, &mut fp);
                self.problem.rhs(r, x - hx, &y[rg.clone()], p, &mut fm);
                let fx: Vec<f64> = fp
                    .iter()
                    .zip(&fm)
                    .map(|(a, b)| (a - b) / (2.0 * hx))
                    .collect();
                for c in 0..k {
                    let (da, db) = dxb[c][r];
                    let dx0 = da;
                    let dlen = db - da;
                    let dx = dx0 + s * dlen;
                    for i in 0..nr {
                        dfdp[(rg.start + i) * k + c] =
                            dlen * f0[i] + len * (fx[i] * dx + jp[i * k + c]);
                    }
                }
            }
        }
        true
    }
    fn bc(&self, ya: &[f64], yb: &[f64], p: &[f64], g: &mut [f64]) {
        let regions = self.problem.regions();
        let left: Vec<&[f64]> = (0..regions).map(|r| &ya[self.range(r)]).collect();
        let right: Vec<&[f64]> = (0..regions).map(|r| &yb[self.range(r)]).collect();
        self.problem.bc(&left, &right, p, g);
    }
    fn singular_term(&self) -> Option<Vec<f64>> {
        let s0 = self.problem.singular_term()?;
        let n = self.dimension();
        let n0 = self.problem.dimension(0);
        let mut s = vec![0.0; n * n];
        for i in 0..n0 {
            for j in 0..n0 {
                s[i * n + j] = s0[i * n0 + j];
            }
        }
        Some(s)
    }
}
