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

/// The rows of `J` as sparse rows in one arena: row `r` is `arena[start[r]..end[r]]`, sorted
/// by column, without zeros.
struct Rows {
    arena: Vec<(u32, f64)>,
    start: Vec<usize>,
    end: Vec<usize>,
}

impl Rows {
    /// The rows of `J` (collocation rows, then the boundary rows).
    fn of(j: &BlockJacobian) -> Rows {
        let (n, k, m) = (j.n, j.k, j.m);
        let border = (m * n) as u32;
        let count = (m - 1) * n + n + k;
        let mut rows = Rows {
            arena: Vec::with_capacity(4 * count),
            start: Vec::with_capacity(count),
            end: Vec::with_capacity(count),
        };
        let push = |rows: &mut Rows, col: u32, v: f64| {
            if v != 0.0 {
                rows.arena.push((col, v));
            }
        };
        for i in 0..m - 1 {
            for r in 0..n {
                rows.start.push(rows.arena.len());
                let src = (i * n + r) * n;
                for c in 0..n {
                    push(&mut rows, (i * n + c) as u32, j.a[src + c]);
                }
                for c in 0..n {
                    push(&mut rows, ((i + 1) * n + c) as u32, j.c[src + c]);
                }
                for c in 0..k {
                    push(&mut rows, border + c as u32, j.p[(i * n + r) * k + c]);
                }
                rows.end.push(rows.arena.len());
            }
        }
        for r in 0..n + k {
            rows.start.push(rows.arena.len());
            for c in 0..n {
                push(&mut rows, c as u32, j.ba[r * n + c]);
            }
            for c in 0..n {
                push(&mut rows, ((m - 1) * n + c) as u32, j.bb[r * n + c]);
            }
            for c in 0..k {
                push(&mut rows, border + c as u32, j.bp[r * k + c]);
            }
            rows.end.push(rows.arena.len());
        }
        rows
    }

    fn lead(&self, r: usize) -> Option<(u32, f64)> {
        (self.start[r] < self.end[r]).then(|| self.arena[self.start[r]])
    }

    /// Row `r` ← row `r` − `l` · row `q`, both without their leading entries; the result is
    /// appended to the arena (dropping exact zeros) and becomes row `r`.
    fn axpy(&mut self, r: usize, l: f64, q: usize) {
        let (mut i, ie) = (self.start[r] + 1, self.end[r]);
        let (mut p, pe) = (self.start[q] + 1, self.end[q]);
        let begin = self.arena.len();
        while i < ie && p < pe {
            let (ca, va) = self.arena[i];
            let (cb, vb) = self.arena[p];
            if ca < cb {
                self.arena.push((ca, va));
                i += 1;
            } else if cb < ca {
                self.arena.push((cb, -l * vb));
                p += 1;
            } else {
                let v = va - l * vb;
                if v != 0.0 {
                    self.arena.push((ca, v));
                }
                i += 1;
                p += 1;
            }
        }
        while i < ie {
            let e = self.arena[i];
            self.arena.push(e);
            i += 1;
        }
        while p < pe {
            let (c, v) = self.arena[p];
            self.arena.push((c, -l * v));
            p += 1;
        }
        self.start[r] = begin;
        self.end[r] = self.arena.len();
    }
}

/// No row: the end of a bucket's list.
const NONE: u32 = u32::MAX;

impl SparseFactorization {
    /// The number of non-zeros of `J`'s collocation blocks as a fraction of their size: the
    /// sparse path pays off when it is small.
    pub fn block_density(j: &BlockJacobian) -> f64 {
        let nnz = j.a.iter().chain(&j.c).filter(|v| **v != 0.0).count();
        nnz as f64 / (j.a.len() + j.c.len()).max(1) as f64
    }

    pub fn new(j: &BlockJacobian) -> Result<Self, Singular> {
        let size = j.m * j.n + j.k;
        let mut rows = Rows::of(j);
        // Each column's scale in the original matrix: a pivot below PIVOT_TOL times it is
        // roundoff.
        let mut col_scale = vec![0.0f64; size];
        for &(c, v) in &rows.arena {
            let s = &mut col_scale[c as usize];
            *s = s.max(v.abs());
        }
        // The buckets as intrusive lists: `head[col]` is the first row whose leading entry
        // is in `col`, `next[row]` the following one.
        let mut head = vec![NONE; size];
        let mut next = vec![NONE; size];
        for r in 0..size {
            let (c, _) = rows.lead(r).ok_or(Singular)?;
            next[r] = head[c as usize];
            head[c as usize] = r as u32;
        }
        let mut f = SparseFactorization {
            size,
            pivot_row: Vec::with_capacity(size),
            op_start: Vec::with_capacity(size + 1),
            ops: Vec::new(),
            upper_start: Vec::with_capacity(size + 1),
            upper: Vec::new(),
        };
        for col in 0..size {
            let (mut best, mut best_val) = (NONE, -1.0f64);
            let mut r = head[col];
            while r != NONE {
                let v = rows.arena[rows.start[r as usize]].1.abs();
                if v > best_val || v.is_nan() {
                    best_val = v;
                    best = r;
                }
                r = next[r as usize];
            }
            if best == NONE {
                return Err(Singular);
            }
            let b = best as usize;
            let piv = rows.arena[rows.start[b]].1;
            if !(piv.abs() > PIVOT_TOL * col_scale[col]) || !piv.is_finite() {
                return Err(Singular);
            }
            f.op_start.push(f.ops.len());
            let mut r = head[col];
            while r != NONE {
                let following = next[r as usize];
                if r != best {
                    let ru = r as usize;
                    let l = rows.arena[rows.start[ru]].1 / piv;
                    f.ops.push((r, l));
                    rows.axpy(ru, l, b);
                    if let Some((c, _)) = rows.lead(ru) {
                        next[ru] = head[c as usize];
                        head[c as usize] = r;
                    }
                }
                r = following;
            }
            f.pivot_row.push(best);
            f.upper_start.push(f.upper.len());
            f.upper
                .extend_from_slice(&rows.arena[rows.start[b]..rows.end[b]]);
        }
        f.op_start.push(f.ops.len());
        f.upper_start.push(f.upper.len());
        Ok(f)
    }

    /// Solve `J z = rhs` (rows and unknowns ordered as in [`BlockJacobian`]).
    pub fn solve(&self, rhs: &[f64]) -> Vec<f64> {
        let mut z = vec![0.0; self.size];
        self.solve_into(rhs, &mut z, &mut Vec::new());
        z
    }

    /// [`SparseFactorization::solve`] into `z`, with `work` reused between solves.
    pub fn solve_into(&self, rhs: &[f64], z: &mut [f64], work: &mut Vec<f64>) {
        work.clear();
        work.extend_from_slice(rhs);
        let b = work;
        for col in 0..self.size {
            let v = b[self.pivot_row[col] as usize];
            if v != 0.0 {
                for &(r, l) in &self.ops[self.op_start[col]..self.op_start[col + 1]] {
                    b[r as usize] -= l * v;
                }
            }
        }
        for col in (0..self.size).rev() {
            let row = &self.upper[self.upper_start[col]..self.upper_start[col + 1]];
            let mut s = b[self.pivot_row[col] as usize];
            for &(c, u) in &row[1..] {
                s -= u * z[c as usize];
            }
            z[col] = s / row[0].1;
        }
    }
}
