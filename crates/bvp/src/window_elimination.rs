//! Gaussian elimination with partial pivoting of the collocation Jacobian by windows of
//! dense rows (see [`crate::almost_block_diagonal`] for the arrangement and why it is exact
//! GEPP), with every array kept between factorizations so that a Newton iteration allocates
//! nothing.

use crate::almost_block_diagonal::{BlockJacobian, Singular, PIVOT_TOL};

/// A factorized collocation Jacobian, by windows.
///
/// Window `i` (of `m - 1`) has `rows = 2n + k` rows and `width_i = n + n + (n + k)` columns
/// (`cur | next | border`; the last window has no `next`). Its record is stored flat: the
/// row swapped into pivot position `j` (`swaps[i n + j]`, window numbering), the multipliers
/// of elimination step `j` for the row then at position `r > j` (`lower[j rows + r]`,
/// column-major per window, not permuted by later swaps: solves replay swap and elimination
/// step by step), and the `n` pivot rows (`upper`, `n × width_i` per window, from
/// `i n full_width`).
#[derive(Debug, Clone, Default)]
pub struct WindowFactorization {
    n: usize,
    k: usize,
    m: usize,
    swaps: Vec<usize>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    /// LU of the final border system, `(n+k) × (n+k)`, with its row permutation.
    border_lu: Vec<f64>,
    border_perm: Vec<usize>,
    // Work arrays of the factorization.
    carried_cur: Vec<f64>,
    window: Vec<f64>,
    col_scale: Vec<f64>,
    nz_rows: Vec<usize>,
    nz_vals: Vec<f64>,
}

impl WindowFactorization {
    /// Factorize `J` by windowed Gaussian elimination with partial pivoting.
    pub fn new(j: &BlockJacobian) -> Result<Self, Singular> {
        let mut f = WindowFactorization::default();
        f.factor(j)?;
        Ok(f)
    }

    /// Factorize `J`, reusing this value's storage.
    pub fn factor(&mut self, j: &BlockJacobian) -> Result<(), Singular> {
        let (n, k, m) = (j.n, j.k, j.m);
        self.n = n;
        self.k = k;
        self.m = m;
        let nb = n + k; // border width = rows carried from window to window
        let rows = nb + n;
        let full_width = 3 * n + k;
        self.swaps.resize((m - 1) * n, 0);
        self.lower.resize((m - 1) * rows * n, 0.0);
        self.upper.resize((m - 1) * n * full_width, 0.0);
        self.window.resize(rows * full_width, 0.0);
        self.col_scale.resize(nb.max(n), 0.0);
        self.carried_cur.clear();
        self.carried_cur.extend_from_slice(&j.ba); // nb × n
                                                   // The border columns of the carried rows live in `border_lu` (nb × nb) until the end.
        self.border_lu.resize(nb * nb, 0.0);
        for r in 0..nb {
            self.border_lu[r * nb..r * nb + n].copy_from_slice(&j.bb[r * n..(r + 1) * n]);
            self.border_lu[r * nb + n..(r + 1) * nb].copy_from_slice(&j.bp[r * k..(r + 1) * k]);
        }
        let WindowFactorization {
            swaps,
            lower,
            upper,
            border_lu: carried_border,
            carried_cur,
            window,
            col_scale,
            nz_rows,
            nz_vals,
            ..
        } = self;
        // The window, column-major (`w[c * rows + r]`): pivot search, multipliers and the
        // rank-one updates run down contiguous columns; the update touches only rows with a
        // non-zero multiplier and columns with a non-zero pivot-row entry.
        for i in 0..m - 1 {
            let has_next = i + 1 < m - 1;
            let off_border = if has_next { 2 * n } else { n };
            let width = off_border + nb;
            let w = &mut window[..rows * width];
            w.fill(0.0);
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
                let next = if has_next { n } else { off_border };
                for c in 0..n {
                    w[c * rows + wr] = j.a[src + c];
                    w[(next + c) * rows + wr] = j.c[src + c];
                }
                let psrc = (i * n + r) * k;
                for c in 0..k {
                    w[(off_border + n + c) * rows + wr] = j.p[psrc + c];
                }
            }
            // Each column's scale before elimination: a pivot that has shrunk below
            // PIVOT_TOL times it is roundoff, and the matrix singular to working precision.
            for (c, sc) in col_scale[..n].iter_mut().enumerate() {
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
                if !best_val.is_finite() || best_val <= PIVOT_TOL * col_scale[col] {
                    return Err(Singular);
                }
                swaps[i * n + col] = best;
                if best != col {
                    for c in col..width {
                        w.swap(c * rows + col, c * rows + best);
                    }
                }
                let piv = w[col * rows + col];
                nz_rows.clear();
                nz_vals.clear();
                let lcol = &mut lower[col * rows..(col + 1) * rows];
                for r in col + 1..rows {
                    let v = w[col * rows + r];
                    if v == 0.0 {
                        lcol[r] = 0.0;
                    } else {
                        let l = v / piv;
                        lcol[r] = l;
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
                        for (&r, &l) in nz_rows.iter().zip(nz_vals.iter()) {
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
            let up = &mut upper[i * n * full_width..i * n * full_width + n * width];
            for r in 0..n {
                for c in 0..width {
                    up[r * width + c] = w[c * rows + r];
                }
            }
        }
        // The border system, in place in `border_lu`.
        let lu = carried_border;
        let perm = &mut self.border_perm;
        perm.clear();
        perm.extend(0..nb);
        // Scales of the border columns in the original matrix.
        let col_scale = &mut self.col_scale[..nb];
        for (c, sc) in col_scale.iter_mut().enumerate() {
            *sc = if c < n {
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
            };
        }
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
            if !best_val.is_finite() || best_val <= PIVOT_TOL * col_scale[col] {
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
        Ok(())
    }

    /// Solve `J z = rhs` into `z` (length `mn + k`), with `work` for the eliminated
    /// right-hand side (resized as needed, so that repeated solves allocate nothing).
    pub fn solve_into(&self, rhs: &[f64], z: &mut [f64], work: &mut Vec<f64>) {
        let (n, k, m) = (self.n, self.k, self.m);
        let nb = n + k;
        let rows = nb + n;
        let full_width = 3 * n + k;
        // Forward elimination, window by window; the rows carried from one window to the
        // next stay at the head of the window buffer `wr`, the pivot rows' values go to
        // `pivot_rhs`.
        work.resize((m - 1) * n + rows + nb, 0.0);
        let (pivot_rhs, rest) = work.split_at_mut((m - 1) * n);
        let (wr, wb) = rest.split_at_mut(rows);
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
        // Border system.
        let lu = &self.border_lu;
        for (v, &r) in wb.iter_mut().zip(&self.border_perm) {
            *v = wr[n + r];
        }
        for r in 0..nb {
            let s = wb[r] - dot(&lu[r * nb..r * nb + r], &wb[..r]);
            wb[r] = s;
        }
        for r in (0..nb).rev() {
            let s = wb[r] - dot(&lu[r * nb + r + 1..(r + 1) * nb], &wb[r + 1..]);
            wb[r] = s / lu[r * nb + r];
        }
        z[(m - 1) * n..].copy_from_slice(wb);
        // Back substitution.
        for i in (0..m - 1).rev() {
            let has_next = i + 1 < m - 1;
            let off_border = if has_next { 2 * n } else { n };
            let width = off_border + nb;
            let upper = &self.upper[i * n * full_width..i * n * full_width + n * width];
            let (head, tail) = z.split_at_mut((i + 1) * n);
            let zi = &mut head[i * n..];
            for r in (0..n).rev() {
                let row = &upper[r * width..(r + 1) * width];
                let mut s = pivot_rhs[i * n + r] - dot(&row[r + 1..n], &zi[r + 1..n]);
                if has_next {
                    s -= dot(&row[n..2 * n], &tail[..n]);
                }
                s -= dot(&row[off_border..], wb);
                zi[r] = s / row[r];
            }
        }
    }

    /// Solve `J z = rhs`, returning `z`.
    pub fn solve(&self, rhs: &[f64]) -> Vec<f64> {
        let mut z = vec![0.0; self.m * self.n + self.k];
        self.solve_into(rhs, &mut z, &mut Vec::new());
        z
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
