//! Contact with a rigid indenter tip: a node-wise penalty on the shell nodes.

/// Rigid, frictionless spherical indenter tip, enforced by a node-wise penalty
/// `κ/2 · max(0, a − |x_i − c|)²` (Wriggers, *Computational Contact Mechanics*, 2006, §6.3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tip {
    /// centre c \[m\]
    pub centre: [f64; 3],
    /// radius a \[m\]
    pub radius: f64,
    /// penalty stiffness κ per node \[N/m\]
    pub stiffness: f64,
}

impl Tip {
    /// Penalty energy, gradient and Hessian (3×3) of a node at `x`; `None` without contact.
    pub fn node_terms(&self, x: [f64; 3]) -> Option<(f64, [f64; 3], [[f64; 3]; 3])> {
        let r = [
            x[0] - self.centre[0],
            x[1] - self.centre[1],
            x[2] - self.centre[2],
        ];
        let d = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
        let gap = self.radius - d;
        if gap <= 0.0 || d == 0.0 {
            return None;
        }
        let n = [r[0] / d, r[1] / d, r[2] / d];
        let k = self.stiffness;
        let g = [-k * gap * n[0], -k * gap * n[1], -k * gap * n[2]];
        let mut h = [[0.0; 3]; 3];
        for a in 0..3 {
            for b in 0..3 {
                let id = if a == b { 1.0 } else { 0.0 };
                h[a][b] = k * (n[a] * n[b] - gap / d * (id - n[a] * n[b]));
            }
        }
        Some((0.5 * k * gap * gap, g, h))
    }

    /// Moves every free node of `x` (its first `n_nodes` nodes, coordinates first) that lies
    /// inside the tip onto its surface, along the ray from the centre: a predictor that the
    /// penalty does not push back (a point load's tangent puts the nodes about the pole
    /// inside the sphere, its cone being steeper than the sphere near its lowest point).
    pub fn push_out(&self, x: &mut [f64], n_nodes: usize, fixed: &[bool]) {
        for i in 0..n_nodes {
            let r: [f64; 3] = std::array::from_fn(|c| x[3 * i + c] - self.centre[c]);
            let d = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
            if d < self.radius && d > 0.0 {
                for c in 0..3 {
                    if !fixed[3 * i + c] {
                        x[3 * i + c] = self.centre[c] + self.radius * r[c] / d;
                    }
                }
            }
        }
    }

    /// Force pushing the tip up (+z) exerted by the shell in state `x` \[N\].
    pub fn force(&self, x: &[f64]) -> f64 {
        (0..x.len() / 3)
            .filter_map(|i| self.node_terms([x[3 * i], x[3 * i + 1], x[3 * i + 2]]))
            .map(|(_, g, _)| g[2])
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Tip penalty gradient and Hessian against central differences (error ∝ ε²).
    #[test]
    fn tip_penalty_derivatives_match_finite_differences() {
        let tip = Tip {
            centre: [0.1, -0.2, 0.3],
            radius: 1.0,
            stiffness: 7.0,
        };
        let x = [0.4, 0.1, -0.2];
        let (_, g, h) = tip.node_terms(x).expect("contact");
        let e = |y: [f64; 3]| tip.node_terms(y).map(|t| t.0).unwrap_or(0.0);
        let gr = |y: [f64; 3]| tip.node_terms(y).map(|t| t.1).unwrap_or([0.0; 3]);
        let mut errs = vec![];
        for eps in [1e-3, 5e-4] {
            let mut err: f64 = 0.0;
            for k in 0..3 {
                let (mut p, mut m) = (x, x);
                p[k] += eps;
                m[k] -= eps;
                err = err.max(((e(p) - e(m)) / (2.0 * eps) - g[k]).abs());
                let (gp, gm) = (gr(p), gr(m));
                for l in 0..3 {
                    err = err.max(((gp[l] - gm[l]) / (2.0 * eps) - h[l][k]).abs());
                }
            }
            errs.push(err);
        }
        assert!(errs[0] < 1e-4 && errs[0] / errs[1] > 3.0, "{errs:?}");
        assert!(tip.node_terms([5.0, 0.0, 0.0]).is_none());
    }

    /// `push_out` puts the free nodes inside the tip on its surface (no penalty left), leaves
    /// the nodes outside and the fixed coordinates alone.
    #[test]
    fn pushed_out_nodes_lie_on_the_tip() {
        let tip = Tip {
            centre: [0.0, 0.0, 1.0],
            radius: 0.5,
            stiffness: 1.0,
        };
        let mut x = vec![0.1, 0.0, 0.8, 0.0, 0.3, 0.3, 0.2, 0.1, 0.9];
        let fixed = [false, false, false, false, false, false, false, false, true];
        tip.push_out(&mut x, 3, &fixed);
        let d = ((x[0] - 0.0f64).powi(2) + x[1].powi(2) + (x[2] - 1.0).powi(2)).sqrt();
        let w = tip
            .node_terms([x[0], x[1], x[2]])
            .map(|t| t.0)
            .unwrap_or(0.0);
        assert!((d - 0.5).abs() < 1e-15 && w < 1e-30, "{d} {w}");
        assert!(
            (x[0] / (1.0 - x[2]) - 0.5).abs() < 1e-14,
            "along the ray: {x:?}"
        );
        assert_eq!(&x[3..6], &[0.0, 0.3, 0.3]);
        assert_eq!(x[8], 0.9);
    }
}
