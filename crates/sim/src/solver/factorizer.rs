//! The sparse Cholesky factorization of the model's Hessian (faer): symbolic analysis once
//! with a fill-reducing ordering (METIS by default), numeric LLᵀ (positive definite) or
//! LDLᵀ without pivoting (indefinite, with its inertia), triangular solves.

use super::supernodal::TreePlan;
use super::EnergyProblem;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::ldlt::factor::LdltRegularization;
use faer::linalg::cholesky::llt::factor::LltRegularization;
use faer::sparse::linalg::cholesky::{
    factorize_symbolic_cholesky, CholeskySymbolicParams, LdltRef, LltRef, SymbolicCholesky,
    SymmetricOrdering,
};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{Conj, MatMut, Par, Side};

/// Fill-reducing ordering of the sparse Cholesky factorization.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Ordering {
    /// geometric nested dissection of nodes and edges ([`crate::model::ShellModel::nested_dissection_order`])
    NestedDissection,
    /// faer's approximate minimum degree on the DOF graph
    Amd,
    /// METIS's multilevel nested dissection of the entity graph
    /// ([`crate::pattern::metis_nested_dissection`]); the default: on a 20.3k-node graded
    /// cap it gives 0.58 times the factor entries of the geometric dissection and 0.70 times
    /// its numeric factorization time (`step_phases` example)
    #[default]
    Metis,
}

/// Sparse Cholesky with the symbolic analysis done once for the model's pattern.
pub struct Factorizer {
    symbolic: SymbolicCholesky<usize>,
    l_values: Vec<f64>,
    mem: MemBuffer,
    par: Par,
    /// the current factor is LDLᵀ (indefinite) rather than LLᵀ
    ldlt: bool,
    /// the values hold the LLᵀ factor of a positive definite matrix (a usable
    /// preconditioner); false after a failed or an indefinite factorization
    spd: bool,
    /// numeric factorizations made (which factor is held)
    generation: u64,
    /// the plan of the tree-parallel numeric LLᵀ (supernodal factors with a permutation)
    tree: Option<TreePlan>,
    /// whether [`Factorizer::factorize`] uses `tree`
    use_tree: bool,
}

impl Factorizer {
    /// Symbolic analysis of the model's Hessian pattern with the default ordering.
    pub fn new<M: EnergyProblem + ?Sized>(model: &M) -> Result<Self, String> {
        Self::with_ordering(model, Ordering::default())
    }

    /// Symbolic analysis with the given fill-reducing ordering.
    pub fn with_ordering<M: EnergyProblem + ?Sized>(
        model: &M,
        ordering: Ordering,
    ) -> Result<Self, String> {
        match ordering {
            Ordering::Amd => {
                let p = model.pattern();
                let sym =
                    SymbolicSparseColMatRef::new_checked(p.n, p.n, &p.col_ptr, None, &p.row_idx);
                let symbolic = factorize_symbolic_cholesky(
                    sym,
                    Side::Upper,
                    SymmetricOrdering::Amd,
                    CholeskySymbolicParams::default(),
                )
                .map_err(|e| format!("symbolic Cholesky failed: {e:?}"))?;
                Ok(Self::from_symbolic(symbolic, p))
            }
            Ordering::NestedDissection => {
                Self::with_dof_permutation(model, &model.nested_dissection_order())
            }
            Ordering::Metis => {
                let fwd = crate::pattern::metis_nested_dissection(
                    &model.pattern().entity_adjacency(),
                    model.n_nodes(),
                )?;
                Self::with_dof_permutation(model, &fwd)
            }
        }
    }

    /// Symbolic analysis with the DOF ordering `fwd` (`fwd[new] = old`), used as given: faer
    /// neither postorders it nor checks its quality (the orderings of [`Ordering`] come
    /// postordered, [`crate::pattern::postorder_by_elimination_tree`]). An error if `fwd`
    /// is not a permutation of the DOFs.
    pub fn with_dof_permutation<M: EnergyProblem + ?Sized>(
        model: &M,
        fwd: &[usize],
    ) -> Result<Self, String> {
        let p = model.pattern();
        if fwd.len() != p.n {
            return Err(format!(
                "DOF ordering has {} entries, the Hessian {} DOFs",
                fwd.len(),
                p.n
            ));
        }
        let mut inv = vec![usize::MAX; fwd.len()];
        for (new, &old) in fwd.iter().enumerate() {
            if old >= p.n || inv[old] != usize::MAX {
                return Err(format!(
                    "DOF ordering is not a permutation of 0..{} (entry {new} = {old})",
                    p.n
                ));
            }
            inv[old] = new;
        }
        let sym = SymbolicSparseColMatRef::new_checked(p.n, p.n, &p.col_ptr, None, &p.row_idx);
        let perm = faer::perm::PermRef::new_checked(fwd, &inv, fwd.len());
        let symbolic = factorize_symbolic_cholesky(
            sym,
            Side::Upper,
            SymmetricOrdering::Custom(perm),
            CholeskySymbolicParams::default(),
        )
        .map_err(|e| format!("symbolic Cholesky failed: {e:?}"))?;
        Ok(Self::from_symbolic(symbolic, p))
    }

    fn from_symbolic(symbolic: SymbolicCholesky<usize>, p: &crate::pattern::Pattern) -> Self {
        use faer::sparse::linalg::cholesky::SymbolicCholeskyRaw as Raw;
        let tree = match (symbolic.raw(), symbolic.perm()) {
            (Raw::Supernodal(sn), Some(perm)) => Some(TreePlan::new(
                sn,
                &p.col_ptr,
                &p.row_idx,
                perm.arrays().1,
                rayon::current_num_threads(),
            )),
            _ => None,
        };
        let par = if rayon::current_num_threads() > 1 {
            Par::rayon(0)
        } else {
            Par::Seq
        };
        let req = symbolic
            .factorize_numeric_llt_scratch::<f64>(par, Default::default())
            .or(symbolic.factorize_numeric_ldlt_scratch::<f64>(par, Default::default()))
            .or(symbolic.solve_in_place_scratch::<f64>(1, par));
        let l_values = vec![0.0; symbolic.len_val()];
        Factorizer {
            symbolic,
            l_values,
            mem: MemBuffer::new(req),
            par,
            ldlt: false,
            spd: false,
            generation: 0,
            tree,
            use_tree: true,
        }
    }

    /// Chooses the numeric LLᵀ: the tree-parallel one of [`super::supernodal`] (`true`, the
    /// default where the factor is supernodal) or faer's own (`false`); both give the same
    /// factor up to round-off.
    pub fn set_tree_parallel(&mut self, on: bool) {
        self.use_tree = on;
    }

    /// The values of the factor held (faer's supernodal layout), for the tests.
    #[cfg(test)]
    pub(crate) fn values(&self) -> &[f64] {
        &self.l_values
    }

    /// The symbolic structure, for the tests.
    #[cfg(test)]
    pub(crate) fn symbolic(&self) -> &SymbolicCholesky<usize> {
        &self.symbolic
    }

    /// Subtrees factorized in parallel and supernodes above them, if the tree-parallel
    /// LLᵀ is available.
    pub fn tree_cut(&self) -> Option<(usize, usize)> {
        self.tree.as_ref().map(TreePlan::cut)
    }

    /// The number of columns of each supernode (empty for a simplicial factor).
    pub fn supernode_widths(&self) -> Vec<usize> {
        use faer::sparse::linalg::cholesky::SymbolicCholeskyRaw as Raw;
        match self.symbolic.raw() {
            Raw::Supernodal(sn) => (0..sn.n_supernodes())
                .map(|s| sn.supernode_end()[s] - sn.supernode_begin()[s])
                .collect(),
            Raw::Simplicial(_) => Vec::new(),
        }
    }

    /// Entries of the Cholesky factor.
    pub fn factor_nnz(&self) -> usize {
        self.symbolic.len_val()
    }

    /// Floating-point operations of one numeric factorization and of one solve with the
    /// factor (forward and backward substitution), counted from the symbolic structure:
    /// a supernode of `w` columns and `r` rows below its diagonal block costs
    /// `w³/3 + w²r + wr²` multiply-adds (dense Cholesky of the diagonal block, the
    /// triangular solve of the rows below, the update of the ancestors), its solve `2(w² + 2wr)`
    /// flops; a simplicial factor: `Σ c²` multiply-adds over column counts `c`.
    pub fn flops(&self) -> (f64, f64) {
        use faer::sparse::linalg::cholesky::SymbolicCholeskyRaw as Raw;
        let (mut fact, mut solve) = (0.0, 0.0);
        match self.symbolic.raw() {
            Raw::Supernodal(sn) => {
                for s in 0..sn.n_supernodes() {
                    let w = (sn.supernode_end()[s] - sn.supernode_begin()[s]) as f64;
                    let r = sn.supernode(s).pattern().len() as f64;
                    fact += 2.0 * (w * w * w / 3.0 + w * w * r + w * r * r);
                    solve += 2.0 * (w * w + 2.0 * w * r);
                }
            }
            Raw::Simplicial(sp) => {
                let cp = sp.col_ptr();
                for j in 0..cp.len() - 1 {
                    let c = (cp[j + 1] - cp[j]) as f64;
                    fact += 2.0 * c * c;
                    solve += 4.0 * c;
                }
            }
        }
        (fact, solve)
    }

    /// Whether faer chose the supernodal (rather than simplicial) factorization.
    pub fn is_supernodal(&self) -> bool {
        matches!(
            self.symbolic.raw(),
            faer::sparse::linalg::cholesky::SymbolicCholeskyRaw::Supernodal(_)
        )
    }

    /// Numeric LDLᵀ without pivoting of a symmetric (possibly indefinite) matrix; false on a
    /// zero pivot. Used for the pure Newton step towards an unstable equilibrium.
    pub fn factorize_indefinite<M: EnergyProblem + ?Sized>(
        &mut self,
        model: &M,
        hval: &[f64],
    ) -> bool {
        let p = model.pattern();
        let sym = SymbolicSparseColMatRef::new_checked(p.n, p.n, &p.col_ptr, None, &p.row_idx);
        let a = SparseColMatRef::new(sym, hval);
        let stack = MemStack::new(&mut self.mem);
        self.ldlt = true;
        self.spd = false;
        self.generation += 1;
        self.symbolic
            .factorize_numeric_ldlt(
                &mut self.l_values,
                a,
                Side::Upper,
                LdltRegularization::default(),
                self.par,
                stack,
                Default::default(),
            )
            .is_ok()
            && self.l_values.iter().all(|v| v.is_finite())
    }

    /// Numeric LLᵀ of the matrix with values `hval` in the pattern; false if not SPD.
    pub fn factorize<M: EnergyProblem + ?Sized>(&mut self, model: &M, hval: &[f64]) -> bool {
        self.ldlt = false;
        self.generation += 1;
        if let (Some(tree), true) = (&self.tree, self.use_tree) {
            self.spd = tree.factorize(hval, &mut self.l_values, self.par);
            return self.spd;
        }
        let p = model.pattern();
        let sym = SymbolicSparseColMatRef::new_checked(p.n, p.n, &p.col_ptr, None, &p.row_idx);
        let a = SparseColMatRef::new(sym, hval);
        let stack = MemStack::new(&mut self.mem);
        self.spd = self
            .symbolic
            .factorize_numeric_llt(
                &mut self.l_values,
                a,
                Side::Upper,
                LltRegularization::default(),
                self.par,
                stack,
                Default::default(),
            )
            .is_ok();
        self.spd
    }

    /// The number of negative pivots of the LDLᵀ factor held (after a successful
    /// [`Factorizer::factorize_indefinite`]): by Sylvester's law of inertia, the number of
    /// negative eigenvalues of the matrix. D is the diagonal of each supernode's diagonal
    /// block (supernodal) or the first entry of each column (simplicial).
    pub fn negative_pivots(&self) -> Option<usize> {
        use faer::sparse::linalg::cholesky::SymbolicCholeskyRaw;
        if !self.ldlt {
            return None;
        }
        let mut neg = 0;
        match self.symbolic.raw() {
            SymbolicCholeskyRaw::Supernodal(sn) => {
                let vp = sn.col_ptr_for_val();
                let rp = sn.col_ptr_for_row_idx();
                for s in 0..sn.n_supernodes() {
                    let ncols = sn.supernode_end()[s] - sn.supernode_begin()[s];
                    let nrows = ncols + (rp[s + 1] - rp[s]);
                    for k in 0..ncols {
                        if self.l_values[vp[s] + k * nrows + k] < 0.0 {
                            neg += 1;
                        }
                    }
                }
            }
            SymbolicCholeskyRaw::Simplicial(sp) => {
                let cp = sp.col_ptr();
                for j in 0..sp.nrows() {
                    if self.l_values[cp[j]] < 0.0 {
                        neg += 1;
                    }
                }
            }
        }
        Some(neg)
    }

    /// Whether the factor held is the Cholesky factor of a positive definite matrix (the
    /// last [`Factorizer::factorize`] succeeded and no indefinite one followed).
    pub fn holds_spd_factor(&self) -> bool {
        self.spd
    }

    /// Numeric factorizations made so far: says which factor is held.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Solves in place with the last successful factorization.
    pub fn solve(&mut self, rhs: &mut [f64]) {
        let n = rhs.len();
        let stack = MemStack::new(&mut self.mem);
        if self.ldlt {
            let ldlt = LdltRef::new(&self.symbolic, &self.l_values);
            ldlt.solve_in_place_with_conj(
                Conj::No,
                MatMut::from_column_major_slice_mut(rhs, n, 1),
                self.par,
                stack,
            );
            return;
        }
        let llt = LltRef::new(&self.symbolic, &self.l_values);
        llt.solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(rhs, n, 1),
            self.par,
            stack,
        );
    }
}
