//! The fixed sparse pattern of the Hessian and the fill-reducing ordering of its Cholesky
//! factorization.
//!
//! # Sparse pattern
//! Upper triangle, compressed sparse columns, built once from the element stencils over
//! *entities* (nodes, then edges: entity order equals DOF order). Column `d` of entity `J`
//! holds the DOFs of the entities `I < J` that share an element with `J`, in increasing
//! order, followed by the DOFs of `J` itself up to `d`. An element's entry is located by a
//! binary search of `I` in `J`'s neighbour list, so no per-element index map is stored.
//!
//! # Ordering
//! [`nested_dissection`]: geometric nested dissection of the entity graph;
//! [`metis_nested_dissection`]: METIS's multilevel nested dissection (`METIS_NodeND`,
//! Karypis & Kumar, SIAM J. Sci. Comput. 20, 1998) of the same graph, from the C source
//! that the `metis-sys` crate vendors (no system library).

use crate::element::ElementDerivs;
use crate::shell::NONE;

/// Sparse symmetric matrix pattern (upper triangle, CSC) over all DOFs.
#[derive(Clone, Debug)]
pub struct Pattern {
    /// number of DOFs
    pub n: usize,
    /// column pointers
    pub col_ptr: Vec<usize>,
    /// row indices
    pub row_idx: Vec<usize>,
    /// per entity: sorted lower neighbour entities
    nbr: Vec<Vec<u32>>,
    /// per entity: DOF offset of each lower neighbour inside the column
    nbr_off: Vec<Vec<u32>>,
}

/// First DOF and number of DOFs of entity `e` (nodes have 3, edges 1).
pub(crate) fn entity_dofs(e: usize, n_nodes: usize) -> (usize, usize) {
    if e < n_nodes {
        (3 * e, 3)
    } else {
        (3 * n_nodes + (e - n_nodes), 1)
    }
}

impl Pattern {
    /// Adds one element's gradient and the upper triangle of its Hessian into the global
    /// gradient `grad` and the Hessian values `hval` (this pattern's order). `ent` names the
    /// element's nine entities (six stencil nodes, three edges; `NONE` where absent), `d`
    /// holds their derivatives in the local DOF order of the module doc of `shell`; rows and
    /// columns of `fixed` DOFs are skipped. Shared by the whole shell's assembly and the
    /// cyclic sector's, which differ only in the entity numbering (`n_nodes`) and the mask.
    pub(crate) fn scatter_element(
        &self,
        fixed: &[bool],
        n_nodes: usize,
        d: &ElementDerivs,
        ent: &[usize; 9],
        grad: &mut [f64],
        hval: &mut [f64],
    ) {
        // local DOF of component c of stencil slot s
        let loc = |s: usize, c: usize| if s < 6 { 3 * s + c } else { 18 + (s - 6) };
        for sa in 0..9 {
            let ea = ent[sa];
            if ea == NONE {
                continue;
            }
            let (da, ka) = entity_dofs(ea, n_nodes);
            for ca in 0..ka {
                grad[da + ca] += d.g[loc(sa, ca)];
            }
            for sb in 0..9 {
                let eb = ent[sb];
                if eb == NONE || eb < ea {
                    continue;
                }
                let (db, kb) = entity_dofs(eb, n_nodes);
                // rows of ea inside the columns of eb; the own block keeps its upper triangle
                let off = (eb != ea).then(|| self.block_offset(ea, eb));
                for cb in 0..kb {
                    if fixed[db + cb] {
                        continue;
                    }
                    let lb = loc(sb, cb);
                    let (base, top) = match off {
                        Some(o) => (self.col_ptr[db + cb] + o, ka),
                        None => (self.col_ptr[db + cb + 1] - (cb + 1), cb + 1),
                    };
                    for ca in 0..top {
                        if !fixed[da + ca] {
                            hval[base + ca] += d.h[loc(sa, ca)][lb];
                        }
                    }
                }
            }
        }
    }

    pub(crate) fn new(n_nodes: usize, n_edges: usize, elements: &[[usize; 9]]) -> Self {
        let ne = n_nodes + n_edges;
        let mut nbr: Vec<Vec<u32>> = vec![Vec::new(); ne];
        for el in elements {
            for &a in el {
                if a == NONE {
                    continue;
                }
                for &b in el {
                    if b != NONE && b < a {
                        nbr[a].push(b as u32);
                    }
                }
            }
        }
        let mut nbr_off = Vec::with_capacity(ne);
        for l in nbr.iter_mut() {
            l.sort_unstable();
            l.dedup();
            let mut off = Vec::with_capacity(l.len());
            let mut acc = 0u32;
            for &i in l.iter() {
                off.push(acc);
                acc += entity_dofs(i as usize, n_nodes).1 as u32;
            }
            nbr_off.push(off);
        }
        let n = 3 * n_nodes + n_edges;
        let mut col_ptr = vec![0usize; n + 1];
        let mut row_idx = Vec::new();
        for j in 0..ne {
            let (d0, k) = entity_dofs(j, n_nodes);
            for c in 0..k {
                for &i in &nbr[j] {
                    let (r0, ki) = entity_dofs(i as usize, n_nodes);
                    row_idx.extend(r0..r0 + ki);
                }
                row_idx.extend(d0..=d0 + c);
                col_ptr[d0 + c + 1] = row_idx.len();
            }
        }
        Pattern {
            n,
            col_ptr,
            row_idx,
            nbr,
            nbr_off,
        }
    }

    /// Position in the value array of entry (row dof `r` of entity `i` comp `ri`, column of
    /// entity `j` comp `cj`), requiring `i <= j` (and `ri <= cj` when `i == j`).
    #[inline]
    pub(crate) fn pos(&self, n_nodes: usize, i: usize, ri: usize, j: usize, cj: usize) -> usize {
        let (d0, _) = entity_dofs(j, n_nodes);
        let base = self.col_ptr[d0 + cj];
        if i == j {
            let own = self.col_ptr[d0 + cj + 1] - base - (cj + 1);
            base + own + ri
        } else {
            let l = &self.nbr[j];
            let k = l.binary_search(&(i as u32)).unwrap_or(0);
            base + self.nbr_off[j][k] as usize + ri
        }
    }

    /// Offset inside every column of entity `j` of the rows of entity `i < j` (one binary
    /// search per entity pair: the entry (row `ri` of `i`, column `cj` of `j`) is at
    /// `col_ptr[dof(j) + cj] + block_offset(i, j) + ri`).
    #[inline]
    pub(crate) fn block_offset(&self, i: usize, j: usize) -> usize {
        let k = self.nbr[j].binary_search(&(i as u32)).unwrap_or(0);
        self.nbr_off[j][k] as usize
    }

    /// `y = A x` for the symmetric matrix whose upper triangle has the values `hval`.
    pub fn sym_matvec(&self, hval: &[f64], x: &[f64], y: &mut [f64]) {
        y.iter_mut().for_each(|v| *v = 0.0);
        for j in 0..self.n {
            let mut acc = 0.0;
            for p in self.col_ptr[j]..self.col_ptr[j + 1] {
                let i = self.row_idx[p];
                acc += hval[p] * x[i];
                if i != j {
                    y[i] += hval[p] * x[j];
                }
            }
            y[j] += acc;
        }
    }

    /// Puts the mean |diagonal| of the free DOFs on the diagonal of every `fixed` DOF (its
    /// row and column stay empty), so that the factorization sees a well-scaled identity
    /// block there; returns that mean (1 when no DOF is free).
    pub(crate) fn fill_fixed_diagonal(&self, fixed: &[bool], hval: &mut [f64]) -> f64 {
        let (mut s, mut k) = (0.0, 0usize);
        for d in (0..self.n).filter(|&d| !fixed[d]) {
            s += hval[self.diag(d)].abs();
            k += 1;
        }
        let mean = if k > 0 { s / k as f64 } else { 1.0 };
        for d in (0..self.n).filter(|&d| fixed[d]) {
            hval[self.diag(d)] = mean;
        }
        mean
    }

    /// Position of the diagonal entry of DOF `d`.
    #[inline]
    pub fn diag(&self, d: usize) -> usize {
        self.col_ptr[d + 1] - 1
    }

    /// Number of stored entries.
    pub fn nnz(&self) -> usize {
        self.row_idx.len()
    }

    /// Symmetric adjacency of the entities (nodes, then edges).
    pub fn entity_adjacency(&self) -> Vec<Vec<u32>> {
        let mut adj: Vec<Vec<u32>> = self.nbr.clone();
        for (j, l) in self.nbr.iter().enumerate() {
            for &i in l {
                adj[i as usize].push(j as u32);
            }
        }
        adj
    }
}

/// Fill-reducing DOF ordering by geometric nested dissection of the entity graph
/// (George 1973, *Nested dissection of a regular finite element mesh*): recursively
/// split the entities at the median of the longest coordinate extent; the entities of
/// the lower half adjacent to the upper half form the separator, numbered last.
/// `coords` are the
/// entities' positions, `adj` their symmetric adjacency. Returns `fwd` with `fwd[new] = old` DOF index.
pub fn nested_dissection(coords: &[[f64; 3]], adj: &[Vec<u32>], n_nodes: usize) -> Vec<usize> {
    let ne = coords.len();
    let mut side = vec![0u32; ne];
    let mut stamp = 0u32;
    let mut order: Vec<u32> = Vec::with_capacity(ne);
    let mut stack: Vec<(Vec<u32>, bool)> = vec![((0..ne as u32).collect(), false)];
    // iterative post-order: (set, expanded?) — a separator is pushed as already expanded
    while let Some((set, done)) = stack.pop() {
        if done || set.len() <= 128 {
            order.extend_from_slice(&set);
            continue;
        }
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for &e in &set {
            for k in 0..3 {
                lo[k] = lo[k].min(coords[e as usize][k]);
                hi[k] = hi[k].max(coords[e as usize][k]);
            }
        }
        let axis = (0..3).fold(0, |b, k| if hi[k] - lo[k] > hi[b] - lo[b] { k } else { b });
        let mut set = set;
        let mid = set.len() / 2;
        set.select_nth_unstable_by(mid, |a, b| {
            coords[*a as usize][axis].total_cmp(&coords[*b as usize][axis])
        });
        let right: Vec<u32> = set[mid..].to_vec();
        stamp += 1;
        for &e in &right {
            side[e as usize] = stamp;
        }
        let (mut left, mut sep) = (Vec::new(), Vec::new());
        for &e in &set[..mid] {
            if adj[e as usize].iter().any(|&n| side[n as usize] == stamp) {
                sep.push(e);
            } else {
                left.push(e);
            }
        }
        // post-order: left, right, then separator
        stack.push((sep, true));
        stack.push((right, false));
        stack.push((left, false));
    }
    entity_order_to_dofs(&postorder_by_elimination_tree(adj, &order), n_nodes)
}

/// Expands an entity order (`order[new] = old` entity) to the DOF order `fwd[new] = old` DOF,
/// each entity's DOFs kept together in their own order.
pub fn entity_order_to_dofs(order: &[u32], n_nodes: usize) -> Vec<usize> {
    let mut fwd = Vec::with_capacity(3 * order.len());
    for &e in order {
        let (d0, k) = entity_dofs(e as usize, n_nodes);
        fwd.extend(d0..d0 + k);
    }
    fwd
}

/// The same fill as `order` (`order[new] = old` entity), renumbered in a postorder of its
/// elimination tree: every subtree gets consecutive numbers and a parent follows its last
/// child (Liu 1990, *The role of elimination trees in sparse factorization*, SIAM J. Matrix
/// Anal. Appl. 11, §3.2: an equivalent reordering, same factor entries and flops).
///
/// Why: a supernode is a run of consecutive columns, each the only child of the next with the
/// same structure below; and faer amalgamates a supernode with its parent only when it is
/// numbered right before it (`SymbolicSupernodalParams::relax`), while it takes a custom
/// ordering as given. METIS numbers each separator's vertices in an order unrelated to the
/// elimination tree, so without this the supernodes come in fragments (CHOLMOD postorders
/// every ordering in `cholmod_analyze`, so it never sees this).
///
/// The elimination tree is computed on the entity graph (`adj`, symmetric) by Liu's algorithm
/// with path compression (as `cs_etree` of Davis, *Direct Methods for Sparse Linear Systems*,
/// §4.1). An entity's DOFs form a dense diagonal block, so the DOF-level tree is this tree
/// with each entity expanded to a chain, and the expansion by [`entity_order_to_dofs`] is a
/// postorder of it. Children are visited in increasing order of their subtree's size, so
/// the largest subtree (of a nested-dissection separator: the next separator chain) is
/// numbered right before its parent, where amalgamation can merge it.
pub fn postorder_by_elimination_tree(adj: &[Vec<u32>], order: &[u32]) -> Vec<u32> {
    const NIL: u32 = u32::MAX;
    let n = order.len();
    let mut inv = vec![NIL; adj.len()];
    for (k, &e) in order.iter().enumerate() {
        inv[e as usize] = k as u32;
    }
    // elimination tree in the new numbering
    let mut parent = vec![NIL; n];
    let mut ancestor = vec![NIL; n];
    for (k, &e) in order.iter().enumerate() {
        let k = k as u32;
        for &nb in &adj[e as usize] {
            let mut i = inv[nb as usize];
            while i != NIL && i < k {
                let next = ancestor[i as usize];
                ancestor[i as usize] = k;
                if next == NIL {
                    parent[i as usize] = k;
                }
                i = next;
            }
        }
    }
    // subtree sizes (a child is numbered before its parent)
    let mut size = vec![1u32; n];
    for j in 0..n {
        if parent[j] != NIL {
            size[parent[j] as usize] += size[j];
        }
    }
    // children lists sorted by decreasing size: a depth-first search that pops from the
    // end of each list visits the smallest subtree first and the largest last
    let mut first = vec![0u32; n + 1];
    for &p in &parent {
        if p != NIL {
            first[p as usize + 1] += 1;
        }
    }
    for j in 0..n {
        first[j + 1] += first[j];
    }
    let mut fill = first.clone();
    let mut child = vec![0u32; first[n] as usize];
    let mut roots = Vec::new();
    for (j, &p) in parent.iter().enumerate() {
        if p == NIL {
            roots.push(j as u32);
        } else {
            child[fill[p as usize] as usize] = j as u32;
            fill[p as usize] += 1;
        }
    }
    for j in 0..n {
        child[first[j] as usize..first[j + 1] as usize]
            .sort_unstable_by_key(|&c| std::cmp::Reverse(size[c as usize]));
    }
    roots.sort_unstable_by_key(|&c| std::cmp::Reverse(size[c as usize]));
    let mut post = Vec::with_capacity(n);
    // (node, next child position to visit)
    let mut stack: Vec<(u32, u32)> = Vec::new();
    while let Some(r) = roots.pop() {
        stack.push((r, first[r as usize + 1]));
        while let Some(top) = stack.last_mut() {
            let (j, next) = *top;
            if next > first[j as usize] {
                top.1 = next - 1;
                let c = child[(next - 1) as usize];
                stack.push((c, first[c as usize + 1]));
            } else {
                post.push(order[j as usize]);
                stack.pop();
            }
        }
    }
    post
}

/// Fill-reducing DOF ordering by METIS's multilevel nested dissection (`METIS_NodeND`) of
/// the entity graph `adj` (symmetric, no self loops needed), each entity weighted by its
/// number of DOFs (3 for a node, 1 for an edge), postordered by its elimination tree
/// ([`postorder_by_elimination_tree`]) and expanded to its DOFs in place. Returns
/// `fwd` with `fwd[new] = old` DOF index, or METIS's error code.
pub fn metis_nested_dissection(adj: &[Vec<u32>], n_nodes: usize) -> Result<Vec<usize>, String> {
    let order = metis_entity_order(adj, n_nodes)?;
    Ok(entity_order_to_dofs(
        &postorder_by_elimination_tree(adj, &order),
        n_nodes,
    ))
}

/// METIS's nested-dissection order of the entities as METIS returns it (`order[new] = old`
/// entity), not postordered: [`metis_nested_dissection`] without its last two steps.
#[allow(unsafe_code)] // the FFI call to METIS_NodeND
pub fn metis_entity_order(adj: &[Vec<u32>], n_nodes: usize) -> Result<Vec<u32>, String> {
    let ne = adj.len();
    if ne == 0 {
        return Ok(Vec::new());
    }
    let mut xadj: Vec<metis_sys::idx_t> = Vec::with_capacity(ne + 1);
    let mut adjncy: Vec<metis_sys::idx_t> = Vec::new();
    xadj.push(0);
    for (e, l) in adj.iter().enumerate() {
        let mut l: Vec<u32> = l.iter().copied().filter(|&n| n as usize != e).collect();
        l.sort_unstable();
        l.dedup();
        adjncy.extend(l.iter().map(|&n| n as metis_sys::idx_t));
        xadj.push(adjncy.len() as metis_sys::idx_t);
    }
    let mut vwgt: Vec<metis_sys::idx_t> = (0..ne)
        .map(|e| entity_dofs(e, n_nodes).1 as metis_sys::idx_t)
        .collect();
    let mut nvtxs = ne as metis_sys::idx_t;
    let mut perm = vec![0 as metis_sys::idx_t; ne];
    let mut iperm = vec![0 as metis_sys::idx_t; ne];
    // SAFETY: the arrays have the sizes METIS_NodeND requires (xadj ne+1, adjncy xadj[ne],
    // vwgt/perm/iperm ne); a null options pointer selects METIS's defaults.
    let rc = unsafe {
        metis_sys::METIS_NodeND(
            &mut nvtxs,
            xadj.as_mut_ptr(),
            adjncy.as_mut_ptr(),
            vwgt.as_mut_ptr(),
            std::ptr::null_mut(),
            perm.as_mut_ptr(),
            iperm.as_mut_ptr(),
        )
    };
    if rc != metis_sys::rstatus_et_METIS_OK {
        return Err(format!("METIS_NodeND failed with status {rc}"));
    }
    Ok(perm.iter().map(|&e| e as u32).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeSet;

    /// The 4-neighbour grid graph of `nx × ny` vertices.
    fn grid(nx: usize, ny: usize) -> Vec<Vec<u32>> {
        let mut adj = vec![Vec::new(); nx * ny];
        for y in 0..ny {
            for x in 0..nx {
                let v = y * nx + x;
                if x + 1 < nx {
                    adj[v].push((v + 1) as u32);
                    adj[v + 1].push(v as u32);
                }
                if y + 1 < ny {
                    adj[v].push((v + nx) as u32);
                    adj[v + nx].push(v as u32);
                }
            }
        }
        adj
    }

    /// Elimination by brute force on sets (no elimination-tree algorithm): the number of
    /// entries of L below the diagonal and the parent of each position (its first
    /// off-diagonal row in L), positions in the order `order[new] = old`.
    fn eliminate(adj: &[Vec<u32>], order: &[u32]) -> (usize, Vec<Option<usize>>) {
        let n = order.len();
        let mut inv = vec![0usize; n];
        for (k, &e) in order.iter().enumerate() {
            inv[e as usize] = k;
        }
        let mut g: Vec<BTreeSet<usize>> = vec![BTreeSet::new(); n];
        for (e, l) in adj.iter().enumerate() {
            for &f in l {
                g[inv[e]].insert(inv[f as usize]);
            }
        }
        let (mut fill, mut parent) = (0, vec![None; n]);
        for k in 0..n {
            let higher: Vec<usize> = g[k].iter().copied().filter(|&i| i > k).collect();
            fill += higher.len();
            parent[k] = higher.first().copied();
            for &a in &higher {
                for &b in &higher {
                    if a != b {
                        g[a].insert(b);
                    }
                }
            }
        }
        (fill, parent)
    }

    /// A scrambled order: a fixed pseudo-random permutation (linear congruential).
    fn scrambled(n: usize) -> Vec<u32> {
        let mut v: Vec<u32> = (0..n as u32).collect();
        let mut s = 12345u64;
        for i in (1..n).rev() {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            v.swap(i, (s >> 33) as usize % (i + 1));
        }
        v
    }

    /// The postorder is an equivalent reordering (Liu 1990): the same number of entries in L;
    /// every parent follows its children and every subtree is numbered consecutively, ending
    /// at its root (checked on the factor's structure found by brute-force elimination).
    #[test]
    fn postorder_keeps_the_fill_and_numbers_each_subtree_consecutively() {
        let adj = grid(13, 11);
        let metis = metis_entity_order(&adj, adj.len()).expect("metis");
        for order in [metis, scrambled(adj.len())] {
            let post = postorder_by_elimination_tree(&adj, &order);
            let mut sorted = post.clone();
            sorted.sort_unstable();
            assert!(sorted.iter().enumerate().all(|(i, &v)| i as u32 == v));
            let (fill0, _) = eliminate(&adj, &order);
            let (fill1, parent) = eliminate(&adj, &post);
            assert_eq!(fill0, fill1);
            let n = post.len();
            let (mut size, mut first) = (vec![1usize; n], (0..n).collect::<Vec<_>>());
            for j in 0..n {
                if let Some(p) = parent[j] {
                    assert!(p > j);
                    size[p] += size[j];
                    first[p] = first[p].min(first[j]);
                }
            }
            for j in 0..n {
                assert_eq!(first[j], j + 1 - size[j], "subtree of {j} not consecutive");
            }
        }
    }

    /// A scrambled order is far from a postorder: the check above can fail.
    #[test]
    fn a_scrambled_order_is_not_a_postorder() {
        let adj = grid(13, 11);
        let (_, parent) = eliminate(&adj, &scrambled(adj.len()));
        let n = parent.len();
        let (mut size, mut first) = (vec![1usize; n], (0..n).collect::<Vec<_>>());
        for j in 0..n {
            if let Some(p) = parent[j] {
                size[p] += size[j];
                first[p] = first[p].min(first[j]);
            }
        }
        assert!((0..n).any(|j| first[j] != j + 1 - size[j]));
    }
}
