//! The Newton trace (`SHELLINDENT_NEWTON_TRACE=1`): one line per Newton direction.

use super::EnergyProblem;
use super::{Newton, NewtonStats};

impl Newton {
    /// One line of the Newton trace (`SHELLINDENT_NEWTON_TRACE`): the relative residual of
    /// the linear solve (H d + g, max norm), the step, its stiffness and the worst DOF.
    pub(super) fn trace_direction<M: EnergyProblem + ?Sized>(
        &self,
        model: &M,
        dir: &[f64],
        pd: bool,
        shift: f64,
        st: &NewtonStats,
    ) {
        let n = dir.len();
        let mut hd = vec![0.0; n];
        model.pattern().sym_matvec(&self.hval, dir, &mut hd);
        let (mut r, mut gm, mut dm, mut dhd, mut dd) = (0.0f64, 0.0f64, 0.0f64, 0.0, 0.0);
        let mut worst = 0;
        for d in 0..n {
            if !model.fixed()[d] {
                r = r.max((hd[d] + self.grad[d]).abs());
                if self.grad[d].abs() > gm {
                    gm = self.grad[d].abs();
                    worst = d;
                }
                if !model.is_angle(d) {
                    dm = dm.max(dir[d].abs());
                    dhd += dir[d] * hd[d];
                    dd += dir[d] * dir[d];
                }
            }
        }
        let wn = if model.is_angle(worst) { 0 } else { worst / 3 };
        let p = model.reference_node(wn);
        eprintln!(
            "newton {:3}: residual {:.3e}, pd {pd}, shift {shift:.2e}, linear solve {:.2e}, max |step| {dm:.2e} m, step stiffness {:.2e} N/m, worst dof {worst} (angle {}, r {:.4} m), cg {}, factorizations {}",
            st.iterations,
            st.residual,
            r / gm,
            dhd / dd,
            model.is_angle(worst),
            (p[0] * p[0] + p[1] * p[1]).sqrt(),
            st.cg_iterations,
            st.factorizations
        );
    }
}
