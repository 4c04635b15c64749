//! The C¹ piecewise-polynomial solution that collocation produces: the cubic Hermite of
//! the fourth-order method, or the sixth-order interpolant of [`crate::mirk6`].

/// A C¹ piecewise-polynomial interpolant through `(x_i, y_i, y'_i)`.
///
/// For the fourth-order method, between nodes it is the cubic whose values and slopes match
/// at both ends, the solution of the collocation method itself (fourth-order accurate in `y`,
/// third in `y'`). For the sixth-order method it is the corrected quintic of
/// [`crate::mirk6`] (sixth order in `y`, fifth in `y'`). Outside `[x_0, x_{m-1}]` the end
/// pieces are extended.
#[derive(Debug, Clone)]
pub struct Interpolant {
    x: Vec<f64>,
    y: Vec<f64>,
    yp: Vec<f64>,
    n: usize,
    /// Sixth-order method only: `4n` numbers per interval (see [`crate::mirk6`]).
    interior: Vec<f64>,
}

impl Interpolant {
    /// The cubic Hermite interpolant, from node-major values and slopes (`y[i * n + j]`).
    pub fn new(x: Vec<f64>, y: Vec<f64>, yp: Vec<f64>, n: usize) -> Self {
        Interpolant {
            x,
            y,
            yp,
            n,
            interior: Vec::new(),
        }
    }

    /// The sixth-order interpolant of [`crate::mirk6`].
    pub(crate) fn sixth_order(
        x: Vec<f64>,
        y: Vec<f64>,
        yp: Vec<f64>,
        n: usize,
        interior: Vec<f64>,
    ) -> Self {
        Interpolant {
            x,
            y,
            yp,
            n,
            interior,
        }
    }

    /// The slopes `y'` at the nodes, node-major.
    pub fn node_slopes(&self) -> &[f64] {
        &self.yp
    }

    /// Number of components.
    pub fn dimension(&self) -> usize {
        self.n
    }

    /// The interval `[a, b]`.
    pub fn domain(&self) -> (f64, f64) {
        (self.x[0], self.x[self.x.len() - 1])
    }

    /// The index `i` of the interval `[x_i, x_{i+1}]` holding `t` (clamped at the ends).
    pub fn interval(&self, t: f64) -> usize {
        let m = self.x.len();
        let i = self.x.partition_point(|&v| v <= t);
        i.saturating_sub(1).min(m - 2)
    }

    /// Values and derivatives at `t` on interval `i`.
    pub fn eval_interval(&self, i: usize, t: f64, y: &mut [f64], dy: &mut [f64]) {
        let n = self.n;
        let (x0, x1) = (self.x[i], self.x[i + 1]);
        let h = x1 - x0;
        let s = (t - x0) / h;
        if !self.interior.is_empty() {
            crate::mirk6::eval_sixth(
                n,
                h,
                s,
                &self.y[i * n..(i + 1) * n],
                &self.yp[i * n..(i + 1) * n],
                &self.yp[(i + 1) * n..(i + 2) * n],
                &self.interior[i * 4 * n..(i + 1) * 4 * n],
                y,
                dy,
            );
            return;
        }
        let s2 = s * s;
        let s3 = s2 * s;
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        let d00 = (6.0 * s2 - 6.0 * s) / h;
        let d10 = 3.0 * s2 - 4.0 * s + 1.0;
        let d01 = (-6.0 * s2 + 6.0 * s) / h;
        let d11 = 3.0 * s2 - 2.0 * s;
        for j in 0..n {
            let (ya, yb) = (self.y[i * n + j], self.y[(i + 1) * n + j]);
            let (pa, pb) = (self.yp[i * n + j], self.yp[(i + 1) * n + j]);
            y[j] = h00 * ya + h10 * h * pa + h01 * yb + h11 * h * pb;
            dy[j] = d00 * ya + d10 * pa + d01 * yb + d11 * pb;
        }
    }

    /// Values at `t`.
    pub fn eval(&self, t: f64) -> Vec<f64> {
        let mut y = vec![0.0; self.n];
        let mut d = vec![0.0; self.n];
        self.eval_interval(self.interval(t), t, &mut y, &mut d);
        y
    }

    /// Values at the increasing points `ts`, node-major (`ts.len() × n`).
    pub fn eval_many(&self, ts: &[f64]) -> Vec<f64> {
        let n = self.n;
        let mut out = vec![0.0; ts.len() * n];
        let mut d = vec![0.0; n];
        let mut i = 0;
        let last = self.x.len() - 2;
        for (k, &t) in ts.iter().enumerate() {
            while i < last && self.x[i + 1] <= t {
                i += 1;
            }
            self.eval_interval(i, t, &mut out[k * n..(k + 1) * n], &mut d);
        }
        out
    }

    /// Derivatives at `t`.
    pub fn derivative(&self, t: f64) -> Vec<f64> {
        let mut y = vec![0.0; self.n];
        let mut d = vec![0.0; self.n];
        self.eval_interval(self.interval(t), t, &mut y, &mut d);
        d
    }
}
