//! Numeric supernodal LLᵀ on faer's symbolic structure, parallel over the elimination tree.
//!
//! faer's own numeric factorization (`factorize_supernodal_numeric_llt`) walks the supernodes
//! one after the other and parallelizes only inside the dense kernels, which it does above
//! 32³ multiply-adds: on the benchmark's METIS orderings most updates are small, and with two
//! threads it used more CPU than one thread and barely less wall time (bench/CHOLMOD.md,
//! session 7). Independent subtrees of the elimination tree need no synchronization at all
//! (Liu 1990, *The role of elimination trees in sparse factorization*, §6; the
//! subtree-to-processor mapping of George, Liu & Ng 1989): here the tree is cut into
//! subtrees of about equal work, each factorized on one thread with sequential kernels, and
//! the supernodes above the cut (the top separators, large and dense) follow with faer's
//! parallel dense kernels.
//!
//! The algorithm per supernode `s` is faer's left-looking one: assemble the entries of A,
//! subtract the update `L_d L_dᵀ` of every descendant `d` whose rows meet the columns of `s`
//! (dense product into a buffer, then scattered by relative indices, as CHOLMOD does), dense
//! Cholesky of the diagonal block and a triangular solve of the rows below. The values are
//! written in faer's layout (per supernode a column-major block of `ncols + pattern` rows),
//! so faer's triangular solves use them unchanged.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt::factor::{cholesky_in_place, cholesky_in_place_scratch};
use faer::linalg::matmul::triangular::BlockStructure;
use faer::prelude::{Reborrow, ReborrowMut};
use faer::sparse::linalg::cholesky::supernodal::SymbolicSupernodalCholesky;
use faer::{Accum, MatMut, MatRef, Par};
use rayon::prelude::*;

/// The plan of the numeric factorization for one symbolic structure: where each entry of A
/// goes, which descendants update each supernode, and the cut of the tree into subtrees.
pub(crate) struct TreePlan {
    begin: Vec<usize>,
    row_ptr: Vec<usize>,
    rows: Vec<usize>,
    val_ptr: Vec<usize>,
    /// per supernode `s`: entries `a_ptr[s]..a_ptr[s+1]` of `a_src` (index into A's values)
    /// and `a_dst` (offset inside the block of `s`)
    a_ptr: Vec<usize>,
    a_src: Vec<u32>,
    a_dst: Vec<u32>,
    /// per supernode `s`: descendants `(d, first row of d's pattern inside s)`
    desc_ptr: Vec<usize>,
    desc: Vec<(u32, u32)>,
    /// supernodes of each subtree below the cut, ascending (children before parents)
    subtrees: Vec<Vec<u32>>,
    /// supernodes above the cut, ascending
    top: Vec<u32>,
    max_ncols: usize,
}

/// The values of the factor, shared by the threads; each supernode's block is written by
/// exactly one task and read only by the tasks of its ancestors, which start after it ends.
#[derive(Clone, Copy)]
struct Values(*mut f64, usize);
// SAFETY: the pointer is only dereferenced under the access discipline documented on
// `Values` (disjoint writes, reads after the writer's task has been joined).
#[allow(unsafe_code)]
unsafe impl Send for Values {}
#[allow(unsafe_code)]
unsafe impl Sync for Values {}

impl Values {
    /// The block `a..b`, for writing.
    /// SAFETY: no other reference to any part of `a..b` exists while the result lives.
    #[allow(unsafe_code, clippy::mut_from_ref)]
    unsafe fn block_mut(&self, a: usize, b: usize) -> &mut [f64] {
        debug_assert!(a <= b && b <= self.1);
        unsafe { std::slice::from_raw_parts_mut(self.0.add(a), b - a) }
    }
    /// The block `a..b`, for reading.
    /// SAFETY: nobody writes to `a..b` while the result lives.
    #[allow(unsafe_code)]
    unsafe fn block(&self, a: usize, b: usize) -> &[f64] {
        debug_assert!(a <= b && b <= self.1);
        unsafe { std::slice::from_raw_parts(self.0.add(a), b - a) }
    }
}

/// Multiply-adds of the dense work of supernode `s` (the weight of the tree cut).
fn work(w: f64, r: f64) -> f64 {
    w * w * w / 3.0 + w * w * r + w * r * r
}

impl TreePlan {
    /// The plan for the symbolic structure `sn` of the matrix whose upper triangle has the
    /// pattern (`col_ptr`, `row_idx`) in the original numbering; `inv[old] = new` is the
    /// fill-reducing permutation. `threads` sets how finely the tree is cut.
    pub(crate) fn new(
        sn: &SymbolicSupernodalCholesky<usize>,
        col_ptr: &[usize],
        row_idx: &[usize],
        inv: &[usize],
        threads: usize,
    ) -> Self {
        let ns = sn.n_supernodes();
        let n = sn.nrows();
        let begin: Vec<usize> = sn.supernode_begin().to_vec();
        let mut begin_all = begin.clone();
        begin_all.push(n);
        let row_ptr = sn.col_ptr_for_row_idx().to_vec();
        let rows = sn.row_idx().to_vec();
        let val_ptr = sn.col_ptr_for_val().to_vec();
        let mut col_super = vec![0u32; n];
        for s in 0..ns {
            col_super[begin_all[s]..begin_all[s + 1]].fill(s as u32);
        }
        let ncols = |s: usize| begin_all[s + 1] - begin_all[s];
        // entries of A (lower triangle of the permuted matrix) to their place in L, bucketed
        // by supernode in two passes (count, then fill)
        let target = |r: usize, c: usize| {
            let (a, b) = (inv[r], inv[c]);
            let (i, j) = if a >= b { (a, b) } else { (b, a) };
            (i, j, col_super[j] as usize)
        };
        let mut a_ptr = vec![0usize; ns + 1];
        for c in 0..col_ptr.len() - 1 {
            for &r in &row_idx[col_ptr[c]..col_ptr[c + 1]] {
                a_ptr[target(r, c).2 + 1] += 1;
            }
        }
        for s in 0..ns {
            a_ptr[s + 1] += a_ptr[s];
        }
        let mut fill = a_ptr.clone();
        let (mut a_src, mut a_dst) = (vec![0u32; row_idx.len()], vec![0u32; row_idx.len()]);
        for c in 0..col_ptr.len() - 1 {
            for p in col_ptr[c]..col_ptr[c + 1] {
                let (i, j, s) = target(row_idx[p], c);
                let nrows = ncols(s) + (row_ptr[s + 1] - row_ptr[s]);
                let li = if i < begin_all[s + 1] {
                    i - begin_all[s]
                } else {
                    let pat = &rows[row_ptr[s]..row_ptr[s + 1]];
                    ncols(s) + pat.partition_point(|&x| x < i)
                };
                let k = fill[s];
                a_src[k] = p as u32;
                a_dst[k] = ((j - begin_all[s]) * nrows + li) as u32;
                fill[s] += 1;
            }
        }
        // descendants: d updates every supernode its pattern meets (two passes again); the
        // first one met is d's parent in the supernodal elimination tree
        let mut parent = vec![u32::MAX; ns];
        let meets = |d: usize, f: &mut dyn FnMut(usize, usize)| {
            let pat = &rows[row_ptr[d]..row_ptr[d + 1]];
            let mut k = 0;
            while k < pat.len() {
                let s = col_super[pat[k]] as usize;
                f(s, k);
                let end = begin_all[s + 1];
                k += pat[k..].partition_point(|&x| x < end);
            }
        };
        let mut desc_ptr = vec![0usize; ns + 1];
        for d in 0..ns {
            meets(d, &mut |s, k| {
                if k == 0 {
                    parent[d] = s as u32;
                }
                desc_ptr[s + 1] += 1;
            });
        }
        for s in 0..ns {
            desc_ptr[s + 1] += desc_ptr[s];
        }
        let mut fill = desc_ptr.clone();
        let mut desc = vec![(0u32, 0u32); desc_ptr[ns]];
        for d in 0..ns {
            meets(d, &mut |s, k| {
                desc[fill[s]] = (d as u32, k as u32);
                fill[s] += 1;
            });
        }
        // subtree work, children lists (a child has a smaller index than its parent)
        let mut sub = vec![0.0f64; ns];
        for s in 0..ns {
            sub[s] += work(ncols(s) as f64, (row_ptr[s + 1] - row_ptr[s]) as f64);
            if parent[s] != u32::MAX {
                sub[parent[s] as usize] += sub[s];
            }
        }
        let mut children: Vec<Vec<u32>> = vec![Vec::new(); ns];
        let mut pool: Vec<u32> = Vec::new();
        for s in 0..ns {
            if parent[s] == u32::MAX {
                pool.push(s as u32);
            } else {
                children[parent[s] as usize].push(s as u32);
            }
        }
        // cut: move the heaviest subtree's root above the cut until the heaviest subtree
        // holds at most a quarter of the pool's work per thread share (or is a leaf)
        let mut top = Vec::new();
        if threads > 1 {
            loop {
                let total: f64 = pool.iter().map(|&s| sub[s as usize]).sum();
                let Some((k, &h)) = pool
                    .iter()
                    .enumerate()
                    .max_by(|a, b| sub[*a.1 as usize].total_cmp(&sub[*b.1 as usize]))
                else {
                    break;
                };
                if sub[h as usize] <= total / (4.0 * threads as f64)
                    || children[h as usize].is_empty()
                    || pool.len() > 64 * threads
                {
                    break;
                }
                pool.swap_remove(k);
                top.push(h);
                pool.extend_from_slice(&children[h as usize]);
            }
        }
        top.sort_unstable();
        pool.sort_unstable_by(|a, b| sub[*b as usize].total_cmp(&sub[*a as usize]));
        let subtrees: Vec<Vec<u32>> = pool
            .iter()
            .map(|&r| {
                let mut members = vec![r];
                let mut k = 0;
                while k < members.len() {
                    members.extend_from_slice(&children[members[k] as usize]);
                    k += 1;
                }
                members.sort_unstable();
                members
            })
            .collect();
        let max_ncols = (0..ns).map(ncols).max().unwrap_or(0);
        TreePlan {
            begin: begin_all,
            row_ptr,
            rows,
            val_ptr,
            a_ptr,
            a_src,
            a_dst,
            desc_ptr,
            desc,
            subtrees,
            top,
            max_ncols,
        }
    }

    /// Number of subtrees below the cut and of supernodes above it.
    pub(crate) fn cut(&self) -> (usize, usize) {
        (self.subtrees.len(), self.top.len())
    }

    /// Numeric LLᵀ of the matrix with upper-triangle values `a_val` into `l_values`;
    /// false on a non-positive pivot. `par` is used for the supernodes above the cut.
    pub(crate) fn factorize(&self, a_val: &[f64], l_values: &mut [f64], par: Par) -> bool {
        let n = self.begin.last().copied().unwrap_or(0);
        let vals = Values(l_values.as_mut_ptr(), l_values.len());
        let ok = self
            .subtrees
            .par_iter()
            .map_init(
                || Scratch::new(n, self.max_ncols, Par::Seq),
                |scr, members| {
                    members
                        .iter()
                        .all(|&s| self.supernode(s as usize, a_val, vals, scr, Par::Seq))
                },
            )
            .reduce(|| true, |a, b| a && b);
        if !ok {
            return false;
        }
        let mut scr = Scratch::new(n, self.max_ncols, par);
        self.top
            .iter()
            .all(|&s| self.supernode(s as usize, a_val, vals, &mut scr, par))
    }

    /// Assembles, updates and factorizes supernode `s`.
    fn supernode(
        &self,
        s: usize,
        a_val: &[f64],
        vals: Values,
        scr: &mut Scratch,
        par: Par,
    ) -> bool {
        let (b0, b1) = (self.begin[s], self.begin[s + 1]);
        let ncols = b1 - b0;
        let pat = &self.rows[self.row_ptr[s]..self.row_ptr[s + 1]];
        let nrows = ncols + pat.len();
        // SAFETY: block s is written only here, by the one task that owns s (see `Values`)
        #[allow(unsafe_code)]
        let ls = unsafe { vals.block_mut(self.val_ptr[s], self.val_ptr[s + 1]) };
        ls.fill(0.0);
        for k in self.a_ptr[s]..self.a_ptr[s + 1] {
            ls[self.a_dst[k] as usize] += a_val[self.a_src[k] as usize];
        }
        for (i, &r) in pat.iter().enumerate() {
            scr.g2l[r] = ncols + i;
        }
        for &(d, start) in &self.desc[self.desc_ptr[s]..self.desc_ptr[s + 1]] {
            let d = d as usize;
            let start = start as usize;
            let dcols = self.begin[d + 1] - self.begin[d];
            let dpat = &self.rows[self.row_ptr[d]..self.row_ptr[d + 1]];
            let drows = dcols + dpat.len();
            // SAFETY: d is a descendant of s, finished before s started (see `Values`)
            #[allow(unsafe_code)]
            let ld = unsafe { vals.block(self.val_ptr[d], self.val_ptr[d + 1]) };
            let ld = MatRef::from_column_major_slice(ld, drows, dcols);
            let sub = &dpat[start..];
            let m = sub.len();
            let k = sub.partition_point(|&x| x < b1);
            let l_bot = ld.subrows(dcols + start, m);
            let l_mid = ld.subrows(dcols + start, k);
            if scr.w.len() < m * k {
                scr.w.resize(m * k, 0.0);
            }
            // faer's kernels go parallel above 32³ multiply-adds, where the threads' start
            // costs about what they gain: only large updates get `par`
            let upd_par = if m * k * dcols >= 1 << 21 {
                par
            } else {
                Par::Seq
            };
            let mut w = MatMut::from_column_major_slice_mut(&mut scr.w[..m * k], m, k);
            let (w_top, w_rest) = w.rb_mut().split_at_row_mut(k);
            faer::linalg::matmul::triangular::matmul(
                w_top,
                BlockStructure::TriangularLower,
                Accum::Replace,
                l_mid,
                BlockStructure::Rectangular,
                l_mid.transpose(),
                BlockStructure::Rectangular,
                1.0,
                upd_par,
            );
            faer::linalg::matmul::matmul(
                w_rest,
                Accum::Replace,
                l_bot.subrows(k, m - k),
                l_mid.transpose(),
                1.0,
                upd_par,
            );
            let w = &scr.w[..m * k];
            for jj in 0..k {
                let col = &mut ls[(sub[jj] - b0) * nrows..][..nrows];
                let wc = &w[jj * m..][..m];
                for ii in jj..m {
                    let r = sub[ii];
                    let lr = if r < b1 { r - b0 } else { scr.g2l[r] };
                    col[lr] -= wc[ii];
                }
            }
        }
        let mut l = MatMut::from_column_major_slice_mut(ls, nrows, ncols);
        let (mut top, bot) = l.rb_mut().split_at_row_mut(ncols);
        let stack = MemStack::new(&mut scr.mem);
        if cholesky_in_place(
            top.rb_mut(),
            Default::default(),
            par,
            stack,
            Default::default(),
        )
        .is_err()
        {
            return false;
        }
        faer::linalg::triangular_solve::solve_lower_triangular_in_place(
            top.rb(),
            bot.transpose_mut(),
            par,
        );
        true
    }
}

/// Per-thread work space: the global-to-local row map, the update buffer, the dense
/// Cholesky's stack.
struct Scratch {
    g2l: Vec<usize>,
    w: Vec<f64>,
    mem: MemBuffer,
}

impl Scratch {
    fn new(n: usize, max_ncols: usize, par: Par) -> Self {
        Scratch {
            g2l: vec![0; n],
            w: Vec::new(),
            mem: MemBuffer::new(cholesky_in_place_scratch::<f64>(
                max_ncols,
                par,
                Default::default(),
            )),
        }
    }
}
