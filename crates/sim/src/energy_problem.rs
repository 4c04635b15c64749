//! The discrete energy as Newton's method sees it ([`EnergyProblem`]).

use crate::model::ShellModel;
use crate::pattern::Pattern;

/// What Newton's method, the factorizer and the eigen-solver need of a discrete energy:
/// its DOFs (coordinates of `n_nodes` nodes, then angles), the fixed-DOF mask, the sparse
/// pattern of its Hessian and the assembly. Implemented by the whole shell
/// ([`ShellModel`]) and by its cyclic reduction to one sector
/// ([`crate::cyclic_symmetry::CyclicModel`]), which so share one solver.
pub trait EnergyProblem: Sync {
    /// number of DOFs
    fn ndof(&self) -> usize;
    /// number of node entities (3 DOFs each; entities after them carry one angle)
    fn n_nodes(&self) -> usize;
    /// fixed-DOF mask
    fn fixed(&self) -> &[bool];
    /// sparse pattern of the Hessian (upper triangle)
    fn pattern(&self) -> &Pattern;
    /// whether DOF `d` is an edge angle
    fn is_angle(&self, d: usize) -> bool {
        d >= 3 * self.n_nodes()
    }
    /// energy and a magnitude for round-off estimates (see [`ShellModel::energy`])
    fn energy(&self, x: &[f64]) -> (f64, f64);
    /// energy, gradient and Hessian values (see [`ShellModel::assemble`])
    fn assemble(&self, x: &[f64], grad: &mut [f64], hval: &mut [f64]) -> (f64, f64);
    /// geometric nested-dissection order (`fwd[new] = old`)
    fn nested_dissection_order(&self) -> Vec<usize>;
    /// reference position of node `i` (for diagnostics)
    fn reference_node(&self, i: usize) -> [f64; 3];
}

impl EnergyProblem for ShellModel {
    fn ndof(&self) -> usize {
        ShellModel::ndof(self)
    }
    fn n_nodes(&self) -> usize {
        ShellModel::n_nodes(self)
    }
    fn fixed(&self) -> &[bool] {
        &self.fixed
    }
    fn pattern(&self) -> &Pattern {
        &self.pattern
    }
    fn energy(&self, x: &[f64]) -> (f64, f64) {
        ShellModel::energy(self, x)
    }
    fn assemble(&self, x: &[f64], grad: &mut [f64], hval: &mut [f64]) -> (f64, f64) {
        ShellModel::assemble(self, x, grad, hval)
    }
    fn nested_dissection_order(&self) -> Vec<usize> {
        ShellModel::nested_dissection_order(self)
    }
    fn reference_node(&self, i: usize) -> [f64; 3] {
        self.mesh.nodes[i]
    }
}
