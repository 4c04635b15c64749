//! Gaussian elimination with partial pivoting on the collocation Jacobian held as sparse
//! rows, for systems whose blocks are mostly zeros (many weakly coupled components).
//!
//! The unknowns keep the order of [`crate::almost_block_diagonal`]
//! (`y_0, y_1, …, y_{m-1}, p`) and are eliminated in that order. Every row is a list of its
//! non-zeros sorted by column; because the columns are eliminated in increasing order, a row
//! that is still active has its *leading* entry in a column not yet eliminated, and the rows
//! with a non-zero in column `j` when `j` is eliminated are exactly those whose leading entry
//! is in `j`. Rows are therefore kept in buckets by leading column: eliminating `j` takes
//! bucket `j`, picks the entry of largest magnitude as the pivot (row partial pivoting, the
//! same choice as dense elimination, since every other row has a zero there), subtracts
//! multiples of the pivot row from the others (a merge of sorted lists) and files each
//! result under its new leading column. The work is proportional to the non-zeros and their
//! fill (which the block structure confines to the next block and the border columns of
//! `y_{m-1}` and `p`), not to `(2n + k)(3n + k)` per window.

use crate::almost_block_diagonal::{BlockJacobian, Singular, PIVOT_TOL};

/// A sparse row: `(column, value)` sorted by column, without zeros.
type Row = Vec<(u32, f64)>;

/// The factors of a [`BlockJacobian`] by sparse row elimination.
#[derive(Debug, Clone)]
pub struct SparseFactorization {
    size: usize,
    /// The row (in the numbering of the right-hand side) chosen as pivot of column `j`.
    pivot_row: Vec<u32>,
    /// Elimination of column `j`: `ops[op_start[j]..op_start[j+1]]`, each `(row, multiplier)`
    /// meaning `row ← row − multiplier · pivot row`.
    op_start: Vec<usize>,
    ops: Vec<(u32, f64)>,
    /// The pivot rows of U: row `j` is `upper[upper_start[j]..upper_start[j+1]]`, its first
    /// entry the pivot `(j, u_jj)`.
    upper_start: Vec<usize>,
    upper: Vec<(u32, f64)>,
}

/// The rows of `J` (collocation rows, then the boundary rows), sparse.
fn sparse_rows(j: &BlockJacobian) -> Vec<Row> {
    let (n, k, m) = (j.n, j.k, j.m);
    let border = (m * n) as u32;
    let mut rows = Vec::with_capacity((m - 1) * n + n + k);
    for i in 0..m - 1 {
        for r in 0..n {
            let src = (i * n + r) * n;
            let mut row = Row::new();
            for c in 0..n {
                let v = j.a[src + c];
                if v != 0.0 {
                    row.push(((i * n + c) as u32, v));
                }
            }
            for c in 0..n {
                let v = j.c[src + c];
                if v != 0.0 {
                    row.push((((i + 1) * n + c) as u32, v));
                }
            }
            for c in 0..k {
                let v = j.p[(i * n + r) * k + c];
                if v != 0.0 {
                    row.push((border + c as u32, v));
                }
            }
            rows.push(row);
        }
    }
    for r in 0..n + k {
        let mut row = Row::new();
        for c in 0..n {
            let v = j.ba[r * n + c];
            if v != 0.0 {
                row.push((c as u32, v));
            }
        }
        for c in 0..n {
            let v = j.bb[r * n + c];
            if v != 0.0 {
                row.push((((m - 1) * n + c) as u32, v));
            }
        }
        for c in 0..k {
            let v = j.bp[r * k + c];
            if v != 0.0 {
                row.push((border + c as u32, v));
            }
        }
        rows.push(row);
    }
    rows
}

/// `out = a − l b` for sorted sparse rows, dropping exact zeros.
fn axpy_merge(a: &[(u32, f64)], l: f64, b: &[(u32, f64)], out: &mut Row) {
    out.clear();
    let (mut i, mut q) = (0, 0);
    while i < a.len() && q < b.len() {
        let (ca, va) = a[i];
        let (cb, vb) = b[q];
        if ca < cb {
            out.push((ca, va));
            i += 1;
        } else if cb < ca {
            out.push((cb, -l * vb));
            q += 1;
        } else {
            let v = va - l * vb;
            if v != 0.0 {
                out.push((ca, v));
            }
            i += 1;
            q += 1;
        }
    }
    out.extend_from_slice(&a[i..]);
    out.extend(b[q..].iter().map(|&(c, v)| (c, -l * v)));
}

impl SparseFactorization {
    /// The number of non-zeros of `J`'s collocation blocks as a fraction of their size: the
    /// sparse path pays off when it is small.
    pub fn block_density(j: &BlockJacobian) -> f64 {
        let nnz = j.a.iter().chain(&j.c).filter(|v| **v != 0.0).count();
        nnz as f64 / (j.a.len() + j.c.len()).max(1) as f64
    }

    pub fn new(j: &BlockJacobian) -> Result<Self, Singular> {
        let size = j.m * j.n + j.k;
        let mut rows = sparse_rows(j);
        // Each column's scale in the original matrix: a pivot below PIVOT_TOL times it is
        // roundoff.
        let mut col_scale = vec![0.0f64; size];
        let mut buckets: Vec<Vec<u32>> = vec![Vec::new(); size];
        for (r, row) in rows.iter().enumerate() {
            for &(c, v) in row {
                let s = &mut col_scale[c as usize];
                *s = s.max(v.abs());
            }
            match row.first() {
                Some(&(c, _)) => buckets[c as usize].push(r as u32),
                None => return Err(Singular),
            }
        }
        let mut f = SparseFactorization {
            size,
            pivot_row: Vec::with_capacity(size),
            op_start: Vec::with_capacity(size + 1),
            ops: Vec::new(),
            upper_start: Vec::with_capacity(size + 1),
            upper: Vec::new(),
        };
        let mut scratch = Row::new();
        let mut candidates: Vec<u32> = Vec::new();
        for col in 0..size {
            std::mem::swap(&mut candidates, &mut buckets[col]);
            let best = candidates
                .iter()
                .copied()
                .max_by(|&a, &b| {
                    rows[a as usize][0]
                        .1
                        .abs()
                        .total_cmp(&rows[b as usize][0].1.abs())
                })
                .ok_or(Singular)?;
            let piv = rows[best as usize][0].1;
            if !(piv.abs() > PIVOT_TOL * col_scale[col]) || !piv.is_finite() {
                return Err(Singular);
            }
            let pivot = std::mem::take(&mut rows[best as usize]);
            f.op_start.push(f.ops.len());
            for &r in candidates.iter().filter(|&&r| r != best) {
                let row = &mut rows[r as usize];
                let l = row[0].1 / piv;
                f.ops.push((r, l));
                axpy_merge(&row[1..], l, &pivot[1..], &mut scratch);
                std::mem::swap(row, &mut scratch);
                if let Some(&(c, _)) = row.first() {
                    buckets[c as usize].push(r);
                }
            }
            candidates.clear();
            f.pivot_row.push(best);
            f.upper_start.push(f.upper.len());
            f.upper.extend_from_slice(&pivot);
        }
        f.op_start.push(f.ops.len());
        f.upper_start.push(f.upper.len());
        Ok(f)
    }

    /// Solve `J z = rhs` (rows and unknowns ordered as in [`BlockJacobian`]).
    pub fn solve(&self, rhs: &[f64]) -> Vec<f64> {
        let mut b = rhs.to_vec();
        for col in 0..self.size {
            let v = b[self.pivot_row[col] as usize];
            if v != 0.0 {
                for &(r, l) in &self.ops[self.op_start[col]..self.op_start[col + 1]] {
                    b[r as usize] -= l * v;
                }
            }
        }
        let mut z = vec![0.0; self.size];
        for col in (0..self.size).rev() {
            let row = &self.upper[self.upper_start[col]..self.upper_start[col + 1]];
            let mut s = b[self.pivot_row[col] as usize];
            for &(c, u) in &row[1..] {
                s -= u * z[c as usize];
            }
            z[col] = s / row[0].1;
        }
        z
    }
}
