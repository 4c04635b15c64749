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

/// A factorized collocation Jacobian.
///
/// Window `i` (of `m - 1`) has `rows = 2n + k` rows and `width_i = n + n + (n + k)` columns
/// (`cur | next | border`; the last window has no `next`). Its record is stored flat: the
/// row swapped into pivot position `j` (`swaps[i n + j]`, window numbering), the multipliers
/// of elimination step `j` for the row then at position `r > j` (`lower[j rows + r]`,
/// column-major per window, not permuted by later swaps: solves replay swap and elimination
/// step by step),
/// and the `n` pivot rows (`upper`, `n × width_i` per window, from `upper_offset[i]`).
#[derive(Debug, Clone)]
pub struct WindowFactorization {
    n: usize,
    k: usize,
    m: usize,
    swaps: Vec<usize>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    upper_offset: Vec<usize>,
    /// LU of the final border system, `(n+k) × (n+k)`, with its row permutation.
    border_lu: Vec<f64>,
    border_perm: Vec<usize>,
}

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

impl Drop for WindowFactorization {
    fn drop(&mut self) {
        crate::scratch::give(std::mem::take(&mut self.lower));
        crate::scratch::give(std::mem::take(&mut self.upper));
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
    Windows(WindowFactorization),
    Sparse(crate::sparse_elimination::SparseFactorization),
}

/// Block size from which sparse rows are considered, and the largest fraction of non-zeros
/// in the collocation blocks for which they are used.
const SPARSE_MIN_N: usize = 8;
const SPARSE_MAX_DENSITY: f64 = 0.2;

impl Factorization {
    /// Factorize `J` by Gaussian elimination with partial pivoting, choosing the storage.
    pub fn new(j: &BlockJacobian) -> Result<Self, Singular> {
        use crate::sparse_elimination::SparseFactorization;
        if j.n >= SPARSE_MIN_N && SparseFactorization::block_density(j) <= SPARSE_MAX_DENSITY {
            SparseFactorization::new(j).map(Factorization::Sparse)
        } else {
            WindowFactorization::new(j).map(Factorization::Windows)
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
}

impl WindowFactorization {
    /// Factorize `J` by windowed Gaussian elimination with partial pivoting.
    pub fn new(j: &BlockJacobian) -> Result<Self, Singular> {
        let (n, k, m) = (j.n, j.k, j.m);
        let nb = n + k; // border width = rows carried from window to window
        let rows = nb + n;
        let full_width = 3 * n + k;
        let mut swaps = vec![0usize; (m - 1) * n];
        let mut lower = crate::scratch::take((m - 1) * rows * n);
        let mut upper = crate::scratch::take((m - 1) * n * full_width);
        upper.clear();
        let mut upper_offset = Vec::with_capacity(m - 1);
        // Carried rows over (cur | border): start with the boundary rows.
        let mut carried_cur = j.ba.clone(); // nb × n
        let mut carried_border = vec![0.0; nb * nb];
        for r in 0..nb {
            carried_border[r * nb..r * nb + n].copy_from_slice(&j.bb[r * n..(r + 1) * n]);
            carried_border[r * nb + n..(r + 1) * nb].copy_from_slice(&j.bp[r * k..(r + 1) * k]);
        }
        // The window, column-major (`w[c * rows + r]`): pivot search, multipliers and the
        // rank-one updates then run down contiguous columns, and columns whose pivot-row
        // entry is zero are skipped, which keeps sparse Jacobians cheap.
        let mut w_store = crate::scratch::take(rows * full_width);
        let w_all = &mut w_store;
        let mut col_scale = vec![0.0; n];
        let mut nz_rows: Vec<usize> = Vec::with_capacity(rows);
        let mut nz_vals: Vec<f64> = Vec::with_capacity(rows);
        for i in 0..m - 1 {
            let has_next = i + 1 < m - 1;
            let width = n + if has_next { n } else { 0 } + nb;
            let off_border = n + if has_next { n } else { 0 };
            let w = &mut w_all[..rows * width];
            w.iter_mut().for_each(|v| *v = 0.0);
            for r in 0..nb {
                for c in 0..n {
                    w[c * rows + r] = carried_cur[r * n + c];
                }
                for c in 0..nb {
                    w[(off_border + c) * rows + r] = carried_border[r * nb + c];
                }
            }
            for r in 0..n {
                let wr = nb + r;
                let src = (i * n + r) * n;
                for c in 0..n {
                    w[c * rows + wr] = j.a[src + c];
                    let cc = if has_next { n + c } else { off_border + c };
                    w[cc * rows + wr] = j.c[src + c];
                }
                let psrc = (i * n + r) * k;
                for c in 0..k {
                    w[(off_border + n + c) * rows + wr] = j.p[psrc + c];
                }
            }
            // Each column's scale before elimination: a pivot that has shrunk below
            // PIVOT_TOL times it is roundoff, and the matrix singular to working precision.
            for (c, sc) in col_scale.iter_mut().enumerate() {
                *sc = w[c * rows..(c + 1) * rows]
                    .iter()
                    .fold(0.0f64, |acc, v| acc.max(v.abs()));
            }
            let lower = &mut lower[i * rows * n..(i + 1) * rows * n];
            for col in 0..n {
                let column = &w[col * rows..(col + 1) * rows];
                let (mut best, mut best_val) = (col, column[col].abs());
                for (r, v) in column.iter().enumerate().skip(col + 1) {
                    if v.abs() > best_val {
                        best_val = v.abs();
                        best = r;
                    }
                }
                if !(best_val > PIVOT_TOL * col_scale[col]) || !best_val.is_finite() {
                    return Err(Singular);
                }
                swaps[i * n + col] = best;
                if best != col {
                    for c in col..width {
                        w.swap(c * rows + col, c * rows + best);
                    }
                }
                let piv = w[col * rows + col];
                // Multipliers, stored in `lower`; the rank-one update then touches only the
                // rows with a non-zero multiplier and the columns with a non-zero pivot-row
                // entry, so sparse blocks cost their non-zeros, not the window's size.
                nz_rows.clear();
                nz_vals.clear();
                for r in col + 1..rows {
                    let v = w[col * rows + r];
                    if v == 0.0 {
                        lower[col * rows + r] = 0.0;
                    } else {
                        let l = v / piv;
                        lower[col * rows + r] = l;
                        w[col * rows + r] = 0.0;
                        nz_rows.push(r);
                        nz_vals.push(l);
                    }
                }
                if !nz_rows.is_empty() {
                    for c in col + 1..width {
                        let u = w[c * rows + col];
                        if u == 0.0 {
                            continue;
                        }
                        let column = &mut w[c * rows..(c + 1) * rows];
                        for (&r, &l) in nz_rows.iter().zip(&nz_vals) {
                            column[r] -= l * u;
                        }
                    }
                }
            }
            // Carry the leftover rows to the next window.
            for r in 0..nb {
                let src = n + r;
                if has_next {
                    for c in 0..n {
                        carried_cur[r * n + c] = w[(n + c) * rows + src];
                    }
                }
                for c in 0..nb {
                    carried_border[r * nb + c] = w[(off_border + c) * rows + src];
                }
            }
            upper_offset.push(upper.len());
            for r in 0..n {
                for c in 0..width {
                    upper.push(w[c * rows + r]);
                }
            }
        }
        crate::scratch::give(w_store);
        // The border system.
        let mut lu = carried_border;
        let mut perm: Vec<usize> = (0..nb).collect();
        // Scales of the border columns in the original matrix.
        let col_scale: Vec<f64> = (0..nb)
            .map(|c| {
                if c < n {
                    let last = (m - 2) * n * n;
                    (0..nb)
                        .map(|r| j.bb[r * n + c].abs())
                        .chain((0..n).map(|r| j.c[last + r * n + c].abs()))
                        .fold(0.0, f64::max)
                } else {
                    let q = c - n;
                    (0..nb)
                        .map(|r| j.bp[r * k + q].abs())
                        .chain((0..(m - 1) * n).map(|r| j.p[r * k + q].abs()))
                        .fold(0.0, f64::max)
                }
            })
            .collect();
        for col in 0..nb {
            let mut best = col;
            let mut best_val = lu[col * nb + col].abs();
            for r in col + 1..nb {
                let v = lu[r * nb + col].abs();
                if v > best_val {
                    best_val = v;
                    best = r;
                }
            }
            if !(best_val > PIVOT_TOL * col_scale[col]) || !best_val.is_finite() {
                return Err(Singular);
            }
            if best != col {
                for c in 0..nb {
                    lu.swap(col * nb + c, best * nb + c);
                }
                perm.swap(col, best);
            }
            let piv = lu[col * nb + col];
            let (top, bottom) = lu.split_at_mut((col + 1) * nb);
            let prow = &top[col * nb + col + 1..(col + 1) * nb];
            for row in bottom.chunks_exact_mut(nb) {
                if row[col] == 0.0 {
                    continue;
                }
                let factor = row[col] / piv;
                row[col] = factor;
                for (v, pv) in row[col + 1..].iter_mut().zip(prow) {
                    *v -= factor * pv;
                }
            }
        }
        Ok(WindowFactorization {
            n,
            k,
            m,
            swaps,
            lower,
            upper,
            upper_offset,
            border_lu: lu,
            border_perm: perm,
        })
    }

    /// Solve `J z = rhs`, with `rhs` ordered as the rows of `J` (collocation rows, then the
    /// boundary rows) and `z` as its unknowns (`y_0, …, y_{m-1}, p`).
    pub fn solve(&self, rhs: &[f64]) -> Vec<f64> {
        let (n, k, m) = (self.n, self.k, self.m);
        let nb = n + k;
        let rows = nb + n;
        // Forward elimination, window by window; the rows carried from one window to the
        // next stay at the head of the window buffer.
        let mut pivot_rhs = vec![0.0; (m - 1) * n];
        let mut wr = vec![0.0; rows];
        wr[..nb].copy_from_slice(&rhs[(m - 1) * n..]);
        for i in 0..m - 1 {
            if i > 0 {
                wr.copy_within(n..rows, 0);
            }
            wr[nb..].copy_from_slice(&rhs[i * n..(i + 1) * n]);
            let lower = &self.lower[i * rows * n..(i + 1) * rows * n];
            let swaps = &self.swaps[i * n..(i + 1) * n];
            for col in 0..n {
                wr.swap(col, swaps[col]);
                let v = wr[col];
                if v != 0.0 {
                    let l = &lower[col * rows + col + 1..(col + 1) * rows];
                    for (x, lv) in wr[col + 1..].iter_mut().zip(l) {
                        *x -= lv * v;
                    }
                }
            }
            pivot_rhs[i * n..(i + 1) * n].copy_from_slice(&wr[..n]);
        }
        let carried = &wr[n..];
        // Border system.
        let lu = &self.border_lu;
        let mut w: Vec<f64> = self.border_perm.iter().map(|&r| carried[r]).collect();
        for r in 0..nb {
            let mut s = w[r];
            for c in 0..r {
                s -= lu[r * nb + c] * w[c];
            }
            w[r] = s;
        }
        for r in (0..nb).rev() {
            let mut s = w[r];
            for c in r + 1..nb {
                s -= lu[r * nb + c] * w[c];
            }
            w[r] = s / lu[r * nb + r];
        }
        let mut z = vec![0.0; m * n + k];
        z[(m - 1) * n..].copy_from_slice(&w);
        // Back substitution.
        let dot = |a: &[f64], b: &[f64]| -> f64 { a.iter().zip(b).map(|(x, y)| x * y).sum() };
        for i in (0..m - 1).rev() {
            let has_next = i + 1 < m - 1;
            let width = n + if has_next { n } else { 0 } + nb;
            let off_border = width - nb;
            let upper = &self.upper[self.upper_offset[i]..self.upper_offset[i] + n * width];
            let (head, tail) = z.split_at_mut((i + 1) * n);
            let zi = &mut head[i * n..];
            for r in (0..n).rev() {
                let row = &upper[r * width..(r + 1) * width];
                let mut s = pivot_rhs[i * n + r] - dot(&row[r + 1..n], &zi[r + 1..n]);
                if has_next {
                    s -= dot(&row[n..2 * n], &tail[..n]);
                }
                s -= dot(&row[off_border..], &w);
                zi[r] = s / row[r];
            }
        }
        z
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
            let windows = WindowFactorization::new(&j).expect("regular").solve(&rhs);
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
