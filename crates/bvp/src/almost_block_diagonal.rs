//! Gaussian elimination with partial pivoting for the collocation Jacobian, in `O(m n³)`.
//!
//! # The matrix
//!
//! Unknowns are ordered node by node, then the parameters:
//! `z = (y_0, y_1, …, y_{m-1}, p)`, `y_i ∈ ℝⁿ`, `p ∈ ℝᵏ`, so `mn + k` unknowns. The rows are
//! the `m - 1` collocation residuals (`n` rows each), then the `n + k` boundary residuals. Row
//! block `i` of the collocation part touches only `y_i`, `y_{i+1}` and `p`:
//!
//! ```text
//!            y_0   y_1   y_2  …  y_{m-2} y_{m-1}   p
//!   col_0  [ A_0   C_0                             P_0 ]
//!   col_1  [       A_1   C_1                       P_1 ]
//!    …     [              …     …                   …  ]
//!   col_m-2[                     A_m-2   C_m-2     P_m-2]
//!   bc     [ Ba                          Bb        Bp  ]
//! ```
//!
//! # The elimination
//!
//! Take the *border* `w = (y_{m-1}, p)` (`n + k` columns) apart and put the boundary rows
//! first. Eliminating the columns of `y_0` then involves only the `n + k` boundary rows and
//! the `n` rows of `col_0`: a window of `2n + k` rows. Partial pivoting picks `n` pivot rows
//! from the window; the `n + k` rows left over now carry fill in the columns of `y_1` (and the
//! border) only, and join the rows of `col_1` in the next window, and so on. Because the rows
//! outside the window have zeros in the columns being eliminated, this *is* Gaussian
//! elimination with row partial pivoting of the whole matrix, hence as stable, while the
//! work is `O(m n³)` and the storage `O(m n²)`. The last `n + k` rows left over form a
//! dense system for the border, solved with partial pivoting; back substitution then
//! recovers `y_{m-2}, …, y_0`.
//!
//! The factorization is kept so that further right-hand sides (the damped Newton method
//! re-uses one Jacobian for several residuals) cost `O(m n²)`.

/// The collocation Jacobian in block form; see the module documentation.
#[derive(Debug, Clone)]
pub struct BlockJacobian {
    pub n: usize,
    pub k: usize,
    pub m: usize,
    /// `A_i`, `m - 1` blocks of `n × n`.
    pub a: Vec<f64>,
    /// `C_i`, `m - 1` blocks of `n × n`.
    pub c: Vec<f64>,
    /// `P_i`, `m - 1` blocks of `n × k`.
    pub p: Vec<f64>,
    /// `Ba`, `Bb` (`(n+k) × n`) and `Bp` (`(n+k) × k`).
    pub ba: Vec<f64>,
    pub bb: Vec<f64>,
    pub bp: Vec<f64>,
}

impl BlockJacobian {
    pub fn zeros(n: usize, k: usize, m: usize) -> Self {
        let q = m - 1;
        BlockJacobian {
            n,
            k,
            m,
            a: crate::scratch::take(q * n * n),
            c: crate::scratch::take(q * n * n),
            p: crate::scratch::take(q * n * k),
            ba: vec![0.0; (n + k) * n],
            bb: vec![0.0; (n + k) * n],
            bp: vec![0.0; (n + k) * k],
        }
    }

    /// The matrix as dense rows (for tests only: `O(m² n²)` memory).
    pub fn to_dense(&self) -> Vec<Vec<f64>> {
        let (n, k, m) = (self.n, self.k, self.m);
        let size = m * n + k;
        let mut d = vec![vec![0.0; size]; size];
        for i in 0..m - 1 {
            for r in 0..n {
                let row = &mut d[i * n + r];
                for c in 0..n {
                    row[i * n + c] = self.a[(i * n + r) * n + c];
                    row[(i + 1) * n + c] = self.c[(i * n + r) * n + c];
                }
                for c in 0..k {
                    row[m * n + c] = self.p[(i * n + r) * k + c];
                }
            }
        }
        for r in 0..n + k {
            let row = &mut d[(m - 1) * n + r];
            for c in 0..n {
                row[c] = self.ba[r * n + c];
                row[(m - 1) * n + c] = self.bb[r * n + c];
            }
            for c in 0..k {
                row[m * n + c] = self.bp[r * k + c];
            }
        }
        d
    }
}

impl Drop for BlockJacobian {
    fn drop(&mut self) {
        crate::scratch::give(std::mem::take(&mut self.a));
        crate::scratch::give(std::mem::take(&mut self.c));
        crate::scratch::give(std::mem::take(&mut self.p));
    }
}

/// The matrix is singular to working precision.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Singular;

/// Relative size below which a pivot counts as zero.
pub(crate) const PIVOT_TOL: f64 = 1e-13;

/// A factorized collocation Jacobian: by windows of dense rows (the default), or by sparse
/// rows ([`crate::sparse_elimination`]) when the blocks are large and mostly zeros.
#[derive(Debug, Clone)]
pub enum Factorization {
    Windows(crate::window_elimination::WindowFactorization),
    Sparse(crate::sparse_elimination::SparseFactorization),
}

/// Block size from which sparse rows are considered, and the largest fraction of non-zeros
/// in the collocation blocks for which they are used.
const SPARSE_MIN_N: usize = 8;
const SPARSE_MAX_DENSITY: f64 = 0.2;

impl Factorization {
    /// Factorize `J` by Gaussian elimination with partial pivoting, choosing the storage.
    pub fn new(j: &BlockJacobian) -> Result<Self, Singular> {
        if Self::wants_sparse_rows(j) {
            crate::sparse_elimination::SparseFactorization::new(j).map(Factorization::Sparse)
        } else {
            crate::window_elimination::WindowFactorization::new(j).map(Factorization::Windows)
        }
    }

    /// Large blocks that are mostly zeros go to sparse rows.
    fn wants_sparse_rows(j: &BlockJacobian) -> bool {
        j.n >= SPARSE_MIN_N
            && crate::sparse_elimination::SparseFactorization::block_density(j)
                <= SPARSE_MAX_DENSITY
    }

    /// Factorize `J` into `self`, reusing its storage when it holds a window factorization
    /// and `J` is to be factorized by windows again.
    pub fn refactor(&mut self, j: &BlockJacobian) -> Result<(), Singular> {
        let sparse = Self::wants_sparse_rows(j);
        match self {
            Factorization::Windows(f) if !sparse => f.factor(j),
            _ if sparse => {
                *self =
                    Factorization::Sparse(crate::sparse_elimination::SparseFactorization::new(j)?);
                Ok(())
            }
            _ => {
                *self =
                    Factorization::Windows(crate::window_elimination::WindowFactorization::new(j)?);
                Ok(())
            }
        }
    }

    /// Solve `J z = rhs`, with `rhs` ordered as the rows of `J` (collocation rows, then the
    /// boundary rows) and `z` as its unknowns (`y_0, …, y_{m-1}, p`).
    pub fn solve(&self, rhs: &[f64]) -> Vec<f64> {
        match self {
            Factorization::Windows(f) => f.solve(rhs),
            Factorization::Sparse(f) => f.solve(rhs),
        }
    }

    /// [`Factorization::solve`] into `z` (length `mn + k`), with a work array kept by the
    /// caller so that repeated solves allocate nothing.
    pub fn solve_into(&self, rhs: &[f64], z: &mut [f64], work: &mut Vec<f64>) {
        match self {
            Factorization::Windows(f) => f.solve_into(rhs, z, work),
            Factorization::Sparse(f) => f.solve_into(rhs, z, work),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic pseudo-random generator (no dependency needed).
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        }
    }

    fn random_jacobian(n: usize, k: usize, m: usize, seed: u64) -> BlockJacobian {
        let mut g = Lcg(seed);
        let mut j = BlockJacobian::zeros(n, k, m);
        for v in j.a.iter_mut().chain(j.c.iter_mut()).chain(j.p.iter_mut()) {
            *v = g.next();
        }
        for v in
            j.ba.iter_mut()
                .chain(j.bb.iter_mut())
                .chain(j.bp.iter_mut())
        {
            *v = g.next();
        }
        j
    }

    fn dense_matvec(d: &[Vec<f64>], z: &[f64]) -> Vec<f64> {
        d.iter()
            .map(|row| row.iter().zip(z).map(|(a, b)| a * b).sum())
            .collect()
    }

    #[test]
    fn solves_random_bordered_systems() {
        for &(n, k, m) in &[(1, 0, 2), (2, 1, 5), (3, 2, 7), (4, 0, 3), (2, 3, 9)] {
            let j = random_jacobian(n, k, m, (n * 100 + k * 10 + m) as u64);
            let d = j.to_dense();
            let mut g = Lcg(7);
            let z_true: Vec<f64> = (0..m * n + k).map(|_| g.next()).collect();
            let rhs = dense_matvec(&d, &z_true);
            let f = Factorization::new(&j).expect("random matrices are regular");
            let z = f.solve(&rhs);
            for (a, b) in z.iter().zip(&z_true) {
                assert!((a - b).abs() < 1e-9, "n={n} k={k} m={m}: {a} vs {b}");
            }
        }
    }

    #[test]
    fn pivoting_handles_a_zero_leading_block() {
        // A_0 = 0 forces the pivots of y_0 to come from the boundary rows.
        let (n, k, m) = (2, 0, 4);
        let mut j = random_jacobian(n, k, m, 3);
        for v in &mut j.a[..n * n] {
            *v = 0.0;
        }
        let d = j.to_dense();
        let z_true: Vec<f64> = (0..m * n + k).map(|i| i as f64 - 2.5).collect();
        let rhs = dense_matvec(&d, &z_true);
        let z = Factorization::new(&j).expect("regular").solve(&rhs);
        for (a, b) in z.iter().zip(&z_true) {
            assert!((a - b).abs() < 1e-10);
        }
    }

    /// Random blocks with most entries zeroed, as in systems of weakly coupled components:
    /// the sparse-row elimination, the dense windows and the true solution agree.
    #[test]
    fn sparse_rows_and_windows_agree_on_sparse_systems() {
        use crate::sparse_elimination::SparseFactorization;
        for &(n, k, m, keep) in &[
            (8, 0, 5, 0.15),
            (12, 2, 6, 0.1),
            (20, 1, 4, 0.05),
            (3, 1, 7, 0.5),
        ] {
            let mut j = random_jacobian(n, k, m, (n * 31 + m) as u64);
            let mut g = Lcg(11);
            for v in j.a.iter_mut().chain(j.c.iter_mut()).chain(j.p.iter_mut()) {
                if g.next().abs() > keep {
                    *v = 0.0;
                }
            }
            // Keep the collocation rows regular: a strong diagonal in C_i.
            for i in 0..m - 1 {
                for r in 0..n {
                    j.c[(i * n + r) * n + r] = 2.0;
                    j.a[(i * n + r) * n + r] = -1.0;
                }
            }
            let d = j.to_dense();
            let z_true: Vec<f64> = (0..m * n + k).map(|_| g.next()).collect();
            let rhs = dense_matvec(&d, &z_true);
            let sparse = SparseFactorization::new(&j).expect("regular").solve(&rhs);
            let windows = crate::window_elimination::WindowFactorization::new(&j)
                .expect("regular")
                .solve(&rhs);
            for ((a, b), t) in sparse.iter().zip(&windows).zip(&z_true) {
                assert!((a - t).abs() < 1e-9, "n={n} k={k} m={m}: sparse {a} vs {t}");
                assert!(
                    (b - t).abs() < 1e-9,
                    "n={n} k={k} m={m}: windows {b} vs {t}"
                );
            }
        }
    }

    #[test]
    fn sparse_rows_detect_a_singular_matrix() {
        use crate::sparse_elimination::SparseFactorization;
        // Two uncoupled copies of y' = 0 with periodic conditions: constants are a null space.
        let (n, k, m) = (2, 0, 4);
        let mut j = BlockJacobian::zeros(n, k, m);
        for i in 0..m - 1 {
            for r in 0..n {
                j.a[(i * n + r) * n + r] = -1.0;
                j.c[(i * n + r) * n + r] = 1.0;
            }
        }
        for r in 0..n {
            j.ba[r * n + r] = 1.0;
            j.bb[r * n + r] = -1.0;
        }
        assert_eq!(SparseFactorization::new(&j).err(), Some(Singular));
    }

    #[test]
    fn detects_singular_matrix() {
        let (n, k, m) = (1, 0, 3);
        let mut j = BlockJacobian::zeros(n, k, m);
        // y' = 0 with the single condition y(a) - y(b) = 0: constants are a null space.
        for i in 0..m - 1 {
            j.a[i] = -1.0;
            j.c[i] = 1.0;
        }
        j.ba[0] = 1.0;
        j.bb[0] = -1.0;
        assert_eq!(Factorization::new(&j).err(), Some(Singular));
    }
}
