//! The axisymmetric reference of a pure-m state: the energy of the same m-fold mesh at the
//! same depth, minimized over the *axisymmetric motions* of its rings (issue 10, item 4).
//!
//! The energies of pure-m states on meshes of different m carry a mesh offset (the polygonal
//! rings' volume: ~1 J between the m-meshes at τ = 52.5, more than the differences between
//! m), which `E − E_axi` on the same mesh cancels. The unconstrained axisymmetric saddle of an
//! m-fold mesh is an imperfect branch (the mesh imprints its pattern) that folds near the
//! m-onset and is then lost. Here the reference is instead a *constrained minimum*: every
//! node of ring k moves by the same cylindrical displacement,
//!
//! `x_i = X_i + u_r,k e_r(φ_i) + u_φ,k e_φ(φ_i) + u_z,k e_z`  (φ_i the node's reference angle),
//!
//! the edge angles stay free. This is a linear map `q = X + P y` of the sector's DOFs
//! ([`CyclicModel`]), so the energy restricted to it has the gradient `Pᵀ g` and the Hessian
//! `Pᵀ H P` exactly; it cannot wrinkle, so it is followed from the inflated shell by the
//! ordinary Newton solver at every depth, for every m. Its energy is an upper bound of the
//! minimum of the discrete energy over axisymmetric-in-the-mean states and differs from the
//! unconstrained saddle (where that exists) only by the imprint's relaxation.

use crate::config::SimConfig;
use crate::cyclic_symmetry::CyclicModel;
use crate::pattern::{entity_dofs, Pattern};
use crate::pure_m::sector_model;
use crate::run::newton_options;
use crate::shell::NONE;
use crate::solver::{EnergyProblem, Newton, NewtonStats};

/// The sector energy restricted to axisymmetric ring motions (module doc).
#[derive(Clone, Debug)]
pub struct RingConstrained {
    /// the sector model (its constraints: [`CyclicModel::refresh_constraints`], then
    /// [`RingConstrained::refresh_constraints`])
    pub sector: CyclicModel,
    /// ring of each reduced (master) node
    ring_of: Vec<usize>,
    /// (cos φ, sin φ) of each master node's reference angle
    frame: Vec<(f64, f64)>,
    n_rings: usize,
    /// one reference master node per ring (diagnostics, ordering)
    ring_node: Vec<usize>,
    pattern: Pattern,
    fixed: Vec<bool>,
    /// scatter plan: (sector Hessian entry, reduced entry, weight)
    plan: Vec<(u32, u32, f64)>,
}

/// The reduced DOF and coefficient of sector node coordinate `k` (x, y, z) of a node at
/// (cos φ, sin φ) on ring `ring`: x = c u_r − s u_φ, y = s u_r + c u_φ, z = u_z.
fn node_map(ring: usize, (c, s): (f64, f64), k: usize) -> [(usize, f64); 2] {
    match k {
        0 => [(3 * ring, c), (3 * ring + 1, -s)],
        1 => [(3 * ring, s), (3 * ring + 1, c)],
        _ => [(3 * ring + 2, 1.0), (NONE, 0.0)],
    }
}

impl RingConstrained {
    /// The restriction of `sector` (its mesh's rings from [`crate::mesh::Mesh::cap_cyclic`]).
    pub fn new(sector: CyclicModel) -> Result<Self, String> {
        let nr = sector.master_nodes.len();
        let mut ring_of = vec![NONE; nr];
        let mut ring_node = Vec::new();
        for (k, ring) in sector.full.mesh.rings.iter().enumerate() {
            ring_node.push(sector.reduced_node(ring[0]));
            for &i in ring {
                ring_of[sector.reduced_node(i)] = k;
            }
        }
        if let Some(r) = ring_of.iter().position(|&k| k == NONE) {
            return Err(format!("node {r} of the sector lies on no ring"));
        }
        let n_rings = ring_node.len();
        let xr = &sector.x_ref;
        let frame = (0..nr)
            .map(|r| {
                let (x, y) = (xr[3 * r], xr[3 * r + 1]);
                let h = x.hypot(y);
                if h > 0.0 {
                    (x / h, y / h)
                } else {
                    (1.0, 0.0)
                }
            })
            .collect();
        // the elements of the restricted energy: the master faces with nodes → rings
        let sp = &sector.pattern;
        let n_edges = sector.master_edges.len();
        let mut elements = Vec::new();
        let adj = sp.entity_adjacency();
        // entity-level: every pair (ring, ring), (ring, edge), (edge, edge) that a sector
        // entity pair couples; expressed as 2-entity "elements"
        for (j, nb) in adj.iter().enumerate() {
            let map = |e: usize| if e < nr { ring_of[e] } else { n_rings + e - nr };
            for &i in nb {
                let mut el = [NONE; 9];
                el[0] = map(i as usize);
                el[1] = map(j);
                elements.push(el);
            }
            let mut el = [NONE; 9];
            el[0] = map(j);
            elements.push(el);
        }
        let pattern = Pattern::new(n_rings, n_edges, &elements);
        let mut me = RingConstrained {
            sector,
            ring_of,
            frame,
            n_rings,
            ring_node,
            pattern,
            fixed: Vec::new(),
            plan: Vec::new(),
        };
        me.refresh_constraints();
        me.plan = me.build_plan();
        Ok(me)
    }

    /// The reduced DOFs (with coefficients) of sector DOF `a`.
    fn dof_map(&self, a: usize) -> [(usize, f64); 2] {
        let nr = self.sector.master_nodes.len();
        if a < 3 * nr {
            let r = a / 3;
            node_map(self.ring_of[r], self.frame[r], a % 3)
        } else {
            [(3 * self.n_rings + a - 3 * nr, 1.0), (NONE, 0.0)]
        }
    }

    /// Location of the reduced entry (lo, hi), lo ≤ hi, in the reduced pattern.
    fn entry(&self, lo: usize, hi: usize) -> usize {
        let ent = |d: usize| {
            if d < 3 * self.n_rings {
                (d / 3, d % 3)
            } else {
                (self.n_rings + d - 3 * self.n_rings, 0)
            }
        };
        let ((i, ri), (j, cj)) = (ent(lo), ent(hi));
        debug_assert_eq!(entity_dofs(j, self.n_rings).0 + cj, hi);
        self.pattern.pos(self.n_rings, i, ri, j, cj)
    }

    fn build_plan(&self) -> Vec<(u32, u32, f64)> {
        let sp = &self.sector.pattern;
        let sf = &self.sector.fixed;
        let mut plan = Vec::new();
        for d in 0..sp.n {
            for p in sp.col_ptr[d]..sp.col_ptr[d + 1] {
                let a = sp.row_idx[p];
                if sf[a] || sf[d] {
                    continue;
                }
                for (ra, ca) in self.dof_map(a) {
                    for (rd, cd) in self.dof_map(d) {
                        if ra == NONE || rd == NONE || self.fixed[ra] || self.fixed[rd] {
                            continue;
                        }
                        let w = ca * cd;
                        if w == 0.0 {
                            continue;
                        }
                        let (lo, hi) = (ra.min(rd), ra.max(rd));
                        let w = if a == d {
                            if ra > rd {
                                continue; // the ordered pair (rd, ra) gives this entry
                            }
                            w
                        } else if lo == hi {
                            2.0 * w
                        } else {
                            w
                        };
                        plan.push((p as u32, self.entry(lo, hi) as u32, w));
                    }
                }
            }
        }
        plan
    }

    /// Reduced DOFs fixed where any sector DOF they move is fixed (the pole's in-plane
    /// coordinates, its depth once indented, a clamped edge). Call after
    /// [`CyclicModel::refresh_constraints`].
    pub fn refresh_constraints(&mut self) {
        let nr = self.sector.master_nodes.len();
        let mut fixed = vec![false; self.pattern.n];
        for a in 0..self.sector.ndof() {
            if self.sector.fixed[a] {
                for (ra, ca) in self.dof_map(a) {
                    if ra != NONE && ca != 0.0 {
                        fixed[ra] = true;
                    }
                }
            }
        }
        // an angle maps to itself only: fixed exactly where the sector's is
        for e in 0..self.sector.master_edges.len() {
            fixed[3 * self.n_rings + e] = self.sector.fixed[3 * nr + e];
        }
        self.fixed = fixed;
        self.plan = self.build_plan();
    }

    /// The sector state `q = X + P y`.
    pub fn sector_state(&self, y: &[f64]) -> Vec<f64> {
        let mut q = self.sector.x_ref.clone();
        for (a, v) in q.iter_mut().enumerate() {
            for (ra, ca) in self.dof_map(a) {
                if ra != NONE {
                    *v += ca * y[ra];
                }
            }
        }
        q
    }

    /// The ring means of a sector state: the y whose `P y` is the axisymmetric part of
    /// `q − X` (the cylindrical displacement averaged over each ring's master nodes; the
    /// angles' change).
    pub fn project(&self, q: &[f64]) -> Vec<f64> {
        let nr = self.sector.master_nodes.len();
        let mut y = vec![0.0; self.pattern.n];
        let mut count = vec![0.0; self.n_rings];
        for r in 0..nr {
            let k = self.ring_of[r];
            count[k] += 1.0;
            for c in 0..3 {
                let u = q[3 * r + c] - self.sector.x_ref[3 * r + c];
                for (ra, ca) in node_map(k, self.frame[r], c) {
                    if ra != NONE {
                        y[ra] += ca * u;
                    }
                }
            }
        }
        for k in 0..self.n_rings {
            for c in 0..3 {
                y[3 * k + c] /= count[k];
            }
        }
        for (k, v) in y[3 * self.n_rings..].iter_mut().enumerate() {
            *v = q[3 * nr + k] - self.sector.x_ref[3 * nr + k];
        }
        y
    }

    /// Reduced DOF of ring `k`'s component `c` (0 radial, 1 azimuthal, 2 axial).
    pub fn ring_dof(&self, k: usize, c: usize) -> usize {
        3 * k + c
    }
}

impl EnergyProblem for RingConstrained {
    fn ndof(&self) -> usize {
        self.pattern.n
    }
    fn n_nodes(&self) -> usize {
        self.n_rings
    }
    fn fixed(&self) -> &[bool] {
        &self.fixed
    }
    fn pattern(&self) -> &Pattern {
        &self.pattern
    }
    fn energy(&self, y: &[f64]) -> (f64, f64) {
        self.sector.energy(&self.sector_state(y))
    }
    fn assemble(&self, y: &[f64], grad: &mut [f64], hval: &mut [f64]) -> (f64, f64) {
        let q = self.sector_state(y);
        let mut g = vec![0.0; self.sector.ndof()];
        let mut h = vec![0.0; self.sector.pattern.nnz()];
        let (e, _) = self.sector.assemble(&q, &mut g, &mut h);
        grad.iter_mut().for_each(|v| *v = 0.0);
        hval.iter_mut().for_each(|v| *v = 0.0);
        for (a, ga) in g.iter().enumerate() {
            if self.sector.fixed[a] {
                continue;
            }
            for (ra, ca) in self.dof_map(a) {
                if ra != NONE {
                    grad[ra] += ca * ga;
                }
            }
        }
        for &(p, t, w) in &self.plan {
            hval[t as usize] += w * h[p as usize];
        }
        let mean = self.pattern.fill_fixed_diagonal(&self.fixed, hval);
        (e, mean)
    }
    fn nested_dissection_order(&self) -> Vec<usize> {
        let nr = self.sector.master_nodes.len();
        let coords = self.sector.full.entity_coords();
        let nn = self.sector.full.n_nodes();
        let mut c: Vec<[f64; 3]> = self
            .ring_node
            .iter()
            .map(|&r| coords[self.sector.master_nodes[r]])
            .collect();
        c.extend(self.sector.master_edges.iter().map(|&e| coords[nn + e]));
        debug_assert_eq!(c.len(), self.n_rings + self.sector.ndof() - 3 * nr);
        crate::pattern::nested_dissection(&c, &self.pattern.entity_adjacency(), self.n_rings)
    }
    fn reference_node(&self, i: usize) -> [f64; 3] {
        self.sector.reference_node(self.ring_node[i])
    }
}

/// The axisymmetric reference at one depth.
#[derive(Clone, Debug)]
pub struct AxisymmetricReference {
    /// dimensionless depth Δ
    pub delta: f64,
    /// stretching, bending and gas (−pV) energies of the whole shell \[J\]
    pub energies: (f64, f64, f64),
    /// E = W_s + W_b − pV \[J\]
    pub total: f64,
    /// indenter force \[N\] (the reaction at the pole)
    pub force: f64,
    /// the last solve's statistics
    pub stats: NewtonStats,
}

/// The axisymmetric reference of the m-fold sector mesh of `cfg` at the dimensionless depths
/// `record`: inflated as [`crate::pure_m::load_pure_m`] inflates (the same pole height, so
/// the same δ), then the ring-constrained energy minimized at the configured uniform steps
/// and the recorded depths (a failed step halved up to `solver.max_halvings` times).
pub fn axisymmetric_reference(
    cfg: &SimConfig,
    m: usize,
    record: &[f64],
    progress: &mut dyn FnMut(&str),
) -> Result<Vec<AxisymmetricReference>, String> {
    crate::pure_m::point_indenter_only(cfg, "the axisymmetric reference")?;
    let (mut c, pole, mut q) = sector_model(cfg, m)?;
    let s = &cfg.shell;
    let sc = s.scales().map_err(|e| e.to_string())?;
    let opt = newton_options(cfg);
    let mut newton = Newton::new(&c)?;
    let st = newton.solve(&c, &mut q, &opt);
    if !st.at_stable_equilibrium() {
        return Err(format!("inflation did not converge: {st:?}"));
    }
    let rp = c.reduced_node(pole);
    let z0 = q[3 * rp + 2];
    c.full.fixed[3 * pole + 2] = true;
    c.refresh_constraints();
    let rc = RingConstrained::new(c)?;
    let mut y = rc.project(&q);
    let kz = rc.ring_dof(0, 2);
    if !rc.fixed[kz] {
        return Err("the pole's ring is not the first ring".into());
    }
    let zref = rc.sector.x_ref[3 * rp + 2];
    let mut newton = Newton::new(&rc)?;
    let ends = crate::pure_m::step_ends(cfg, &sc, record);
    let last_needed = record
        .iter()
        .map(|&d| sc.depth_to_si(d))
        .fold(0.0, f64::max);
    let mut out = Vec::new();
    let mut d_done = 0.0;
    for &end in ends.iter().filter(|&&e| e <= last_needed * (1.0 + 1e-12)) {
        let mut halvings = 0;
        let mut last = None;
        while d_done < end * (1.0 - 1e-12) {
            let d_try = d_done + (end - d_done) / f64::powi(2.0, halvings);
            let mut trial = y.clone();
            trial[kz] = z0 - d_try - zref;
            let st = newton.solve(&rc, &mut trial, &opt);
            if st.at_stable_equilibrium() {
                y = trial;
                d_done = d_try;
                last = Some(st);
                halvings = 0;
            } else {
                halvings += 1;
                if halvings as usize > cfg.solver.max_halvings {
                    return Err(format!(
                        "m {m}: the axisymmetric reference found no stable state at Δ = {:.4}: {st:?}",
                        sc.depth_to_dimensionless(d_try)
                    ));
                }
            }
        }
        let delta = sc.depth_to_dimensionless(end);
        progress(&format!("m {m}: axisymmetric reference at Δ {delta:.4}"));
        if let Some(stats) = last.filter(|_| {
            record
                .iter()
                .any(|&r| (sc.depth_to_si(r) - end).abs() < 1e-9 * end)
        }) {
            let qs = rc.sector_state(&y);
            let mut g = vec![0.0; rc.sector.ndof()];
            let mut h = vec![0.0; rc.sector.pattern.nnz()];
            let (total, _) = rc.sector.assemble(&qs, &mut g, &mut h);
            out.push(AxisymmetricReference {
                delta,
                energies: rc.sector.energies(&qs),
                total,
                force: rc.sector.axial_force(&g, pole),
                stats,
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests;
