//! Simulation configuration (`SimConfig`), read from TOML, in SI units, with validation
//! that names the offending key and value. Defaults are the paper's shell
//! (Vella et al. 2015, "Numerical experiments": E = 70 GPa, ν = 0.3, R = 1 m, t = 0.3 mm,
//! p = 0.1 MPa, i.e. τ ≈ 52.5).
//!
//! One file above the usual 600 lines on purpose: every TOML section, its keys' docs and
//! units, their defaults and the accepted ranges in [`SimConfig::validate`] are read together
//! here (the one reference for a configuration's meaning).

use serde::{Deserialize, Serialize};

/// Invalid configuration.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ConfigError {
    /// A value outside its accepted range.
    #[error("invalid value {value} for `{key}`: {expected}")]
    Invalid {
        /// the TOML key, dotted
        key: String,
        /// the value given
        value: String,
        /// the accepted range
        expected: String,
    },
    /// The TOML could not be parsed (unknown key, wrong type, syntax).
    #[error("cannot parse configuration: {0}")]
    Parse(String),
}

/// Shape of the simulated shell.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Geometry {
    /// spherical cap of half-angle `cap_angle` about the indented pole
    Cap,
    /// whole sphere resting on a point support at the south pole (the support carries the
    /// same force as the indenter; the mesh is graded about both poles)
    Sphere,
}

/// Condition on the edge of a cap.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EdgeCondition {
    /// positions and edge rotations held (at the uniformly inflated sphere, see
    /// `edge_follows_inflation`)
    Clamped,
    /// positions held, rotations free
    Pinned,
    /// nothing held
    Free,
}

/// How `mesh.wavelength_elements` sizes the wrinkled zone ([`crate::wrinkle_mesh`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WavelengthSizing {
    /// h = h_min + 2πs/(n m*) in the zone
    Affine,
    /// h = max(h_min, 2πs/(n m*)) in the zone: n elements per wavelength wherever
    /// 2πs/(n m*) ≥ h_min
    Proportional,
}

/// Shell and load.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ShellConfig {
    /// Young's modulus E \[Pa\]
    pub young: f64,
    /// Poisson ratio ν
    pub poisson: f64,
    /// thickness t \[m\]
    pub thickness: f64,
    /// sphere radius R \[m\]
    pub radius: f64,
    /// internal pressure p \[Pa\]
    pub pressure: f64,
}

impl Default for ShellConfig {
    fn default() -> Self {
        ShellConfig {
            young: 70e9,
            poisson: 0.3,
            thickness: 3e-4,
            radius: 1.0,
            pressure: 1e5,
        }
    }
}

/// Geometry and mesh.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MeshConfig {
    /// cap or whole sphere
    pub geometry: Geometry,
    /// cap half-angle θ_max \[rad\], in (0, π]
    pub cap_angle: f64,
    /// edge condition of a cap
    pub edge: EdgeCondition,
    /// hold a clamped/pinned edge at the uniformly inflated radius R + pR²(1−ν)/(2Et) so
    /// that inflation is uniform (as if the cap were part of the whole sphere)
    pub edge_follows_inflation: bool,
    /// element size near the pole \[m\]
    pub h_min: f64,
    /// element size far from the pole \[m\]
    pub h_max: f64,
    /// geodesic radius of the fine disk about the pole \[m\]
    pub r_fine: f64,
    /// size growth dh/ds beyond r_fine
    pub growth: f64,
    /// elements per wrinkle wavelength (0 = off). When set, the mesh is sized for the
    /// wrinkles expected at the final depth ([`crate::wrinkle_mesh`]): h(s) = min(h_min +
    /// 2πs/(n m*), …) with m* the tension-field wrinkle number, up to L_O, then graded by
    /// `growth` to h_max; `r_fine` is ignored.
    pub wavelength_elements: f64,
    /// the law of the wrinkle sizing: affine (default) or proportional
    pub wavelength_sizing: WavelengthSizing,
    /// the wrinkle sizing's zone ends at this multiple of the tension-field L_O, in [1, 3]
    pub wavelength_zone: f64,
    /// ring phases jittered by up to ± half this many node spacings (0 = the regular
    /// half-spacing offset): a differently built mesh of the same shell
    pub ring_jitter: f64,
    /// nodes on the first ring about the pole of a cap (0 = from the element size: 5 for a
    /// uniform size near the pole); another pole-fan symmetry for a differently built mesh
    pub pole_ring_nodes: usize,
}

impl Default for MeshConfig {
    fn default() -> Self {
        MeshConfig {
            geometry: Geometry::Cap,
            cap_angle: 0.35,
            edge: EdgeCondition::Clamped,
            edge_follows_inflation: true,
            h_min: 5e-4,
            h_max: 1e-2,
            r_fine: 1e-2,
            growth: 0.2,
            wavelength_elements: 0.0,
            wavelength_sizing: WavelengthSizing::Affine,
            wavelength_zone: 1.0,
            ring_jitter: 0.0,
            pole_ring_nodes: 0,
        }
    }
}

/// Indentation protocol.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct IndentConfig {
    /// final indentation depth δ \[m\], measured from the inflated state
    pub depth: f64,
    /// number of load steps
    pub steps: usize,
    /// radius a of a rigid spherical tip \[m\]; 0 = point indenter (prescribed pole node)
    pub tip_radius: f64,
    /// penalty stiffness of the tip per node, in units of E t \[-\]
    pub tip_penalty: f64,
}

impl Default for IndentConfig {
    fn default() -> Self {
        IndentConfig {
            depth: 1e-2,
            steps: 20,
            tip_radius: 0.0,
            tip_penalty: 1e3,
        }
    }
}

/// Solver controls.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolverConfig {
    /// tolerance on max |residual force| relative to the force scale p R² (or E t² if p = 0)
    pub rtol: f64,
    /// Newton iterations per load step
    pub max_iter: usize,
    /// how many times a failed load increment may be halved
    pub max_halvings: usize,
    /// how many times per load step a solve cut by `max_iter` is continued from its last
    /// (lowest-energy) iterate at the same depth before the increment is halved
    /// (`run::descent_continuation`; 0: halve at once, the behaviour before it existed)
    pub max_continuations: usize,
    /// from the second cut of a load step on, push the continued start along the last cut
    /// solve's net motion while the energy falls (`run::descent_continuation`)
    pub extrapolate_cuts: bool,
    /// a solve whose residual stops decreasing (round-off floor) is accepted if the residual
    /// is below this value (relative to the same force scale as `rtol`)
    pub stagnation_rtol: f64,
    /// preconditioned CG iterations per Newton direction with the Cholesky factor of an
    /// earlier iterate or load step as the preconditioner, before a new factorization is
    /// made (0: a new factorization every Newton iteration; see `inexact_newton`); raised to
    /// the price of a factorization in PCG iterations where that is more (estimated from
    /// the factor's flops: about 15 on a 9.4k-node wrinkle mesh, 32 on 66.5k nodes)
    pub cg_iterations: usize,
    /// on the wrinkled branch (after the onset, once a state carries a pattern of more than
    /// 0.1 t), hold the pattern's azimuthal phase in every Newton solve
    /// ([`crate::solver::phase_pinning`]): removes the near-zero mode of its rotation
    /// relative to the mesh, along which unpinned Newton steps drift
    pub phase_pinning: bool,
    /// the tolerance of the solves on the wrinkled branch once its pattern exceeds one
    /// thickness (nearer the onset the branch is too soft along the amplitude for it), relative
    /// to the same force scale as `rtol`, where it is looser than `rtol`:
    /// those solves otherwise spend half their Newton iterations below 1e-6, where the energy
    /// line search no longer sees the decrease (66.5k nodes, τ = 52.5: 11 iterations and 7
    /// factorizations at 1e-9 against 6 and 4 at 1e-6, F equal to 8e-10)
    pub wrinkled_rtol: f64,
    /// the first guess of each load step: `tangent` (dx/dδ from the factor of the last
    /// accepted state's Hessian, one more assembly and triangular solve) or `secant` (the
    /// extrapolation of the last two accepted states)
    pub predictor: Predictor,
}

/// The first guess of a load step's Newton solve ([`SolverConfig::predictor`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Predictor {
    /// `x + Δδ · dx/dδ`, the tangent `H⁻¹ ∂g/∂δ` from the held factor of the last state
    Tangent,
    /// `x + Δδ (x − x_prev)/(δ − δ_prev)`
    Secant,
}

impl Default for SolverConfig {
    fn default() -> Self {
        SolverConfig {
            rtol: 1e-9,
            max_iter: 50,
            max_halvings: 6,
            max_continuations: 4,
            extrapolate_cuts: false,
            stagnation_rtol: 1e-6,
            cg_iterations: 20,
            phase_pinning: true,
            wrinkled_rtol: 1e-6,
            predictor: Predictor::Tangent,
        }
    }
}

/// Stability tracking along the loading path (see [`crate::stability`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StabilityConfig {
    /// track the stability along the path: the onset (lowest eigenpairs of the Hessian near
    /// it), the branch switch, and every accepted state's certificate (the unshifted
    /// Hessian's Cholesky factorization exists)
    pub track: bool,
    /// compute the lowest eigenpairs at every converged step; by default (false) only near
    /// the onset predicted by extrapolating λ₁(δ) of the axisymmetric branch, in the onset
    /// bracket, and at unstable states; beyond the onset the Cholesky certificate alone
    pub every_step: bool,
    /// how many eigenpairs
    pub eigenpairs: usize,
    /// at an unstable equilibrium, perturb along the lowest mode and solve again (branch
    /// switching); otherwise the step fails
    pub switch_branch: bool,
    /// largest normal displacement of the perturbation along the critical mode, in units of
    /// the thickness t
    pub switch_amplitude: f64,
    /// narrow the onset bracket by halving the load increment until it is this fraction of
    /// the depth
    pub onset_resolution: f64,
    /// compute the lowest eigenpairs along the axisymmetric branch: before the onset bracket
    /// where the extrapolation of λ₁(δ) predicts the onset near, and at every state of the
    /// bracket's bisection (their λ₁ in `wrinkles.csv`, and the extrapolated onset if the
    /// solver leaves the branch by itself). false: the Cholesky certificate of every solve
    /// alone finds and bisects the bracket, and the eigenpairs are computed at its two ends
    /// once it is narrow (λ₁ for the interpolated Δ_c, the critical mode for the switch):
    /// the same path and onset with fewer eigen-solves. On the 66.5k-node τ = 52.5 mesh the
    /// lowest mode of the stable states is an m = 11 mode at λ₁ = 1.872e6 Pa/m from Δ = 0.5
    /// to 3.75, which predicts nothing, at 85 Lanczos steps a state
    pub predict_onset: bool,
    /// relative residual to which the lowest eigenpair is converged (the others to its
    /// square root), `‖A y − θ y‖_M ≤ tol θ` of the shift-invert Lanczos ([`crate::modes`]);
    /// an eigenvalue is then within about tol² θ/gap (Kato–Temple). Looser than the default
    /// 1e-7, Lanczos may stop before the lower member of a near-degenerate pair appears:
    /// measured on a 2144-node τ = 52.5 cap at 1e-5, λ₁ = 6.6553e7 reported for 6.6525e7
    /// (the cos/sin pair 0.04 % apart), in 15 Lanczos steps instead of 35
    pub eigen_tolerance: f64,
}

impl Default for StabilityConfig {
    fn default() -> Self {
        StabilityConfig {
            track: true,
            every_step: false,
            eigenpairs: 4,
            switch_branch: true,
            switch_amplitude: 0.3,
            onset_resolution: 0.01,
            predict_onset: true,
            eigen_tolerance: crate::stability::EIGEN_TOLERANCE,
        }
    }
}

/// An optional geometric imperfection of the stress-free shape: the reference sphere is
/// displaced along its normal by `amplitude · cos(m φ) · exp(−((s − centre)/width)²)`,
/// `s` the geodesic distance from the pole and φ the azimuth.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ImperfectionConfig {
    /// amplitude \[m\]; 0 = a perfect sphere
    pub amplitude: f64,
    /// azimuthal number m
    pub m: usize,
    /// geodesic distance from the pole of the radial Gaussian's centre \[m\]
    pub centre: f64,
    /// width of the radial Gaussian \[m\]
    pub width: f64,
}

impl Default for ImperfectionConfig {
    fn default() -> Self {
        ImperfectionConfig {
            amplitude: 0.0,
            m: 10,
            centre: 0.06,
            width: 0.03,
        }
    }
}

/// Imposed cyclic symmetry ([`crate::run::sectors`]): the shell is meshed with m-fold
/// symmetry and one sector of it is solved, so that only patterns whose azimuthal numbers
/// are multiples of m exist (m imposed; about 1/m of the cost of the whole shell per
/// Newton iteration).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct SymmetryConfig {
    /// number of sectors m (0 = the whole shell, no symmetry imposed; else 2..=400)
    pub sectors: usize,
}

/// A whole simulation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct SimConfig {
    /// shell and pressure
    pub shell: ShellConfig,
    /// geometry and mesh
    pub mesh: MeshConfig,
    /// indentation
    pub indent: IndentConfig,
    /// solver
    pub solver: SolverConfig,
    /// stability tracking and branch switching
    pub stability: StabilityConfig,
    /// geometric imperfection (none by default)
    pub imperfection: ImperfectionConfig,
    /// imposed cyclic symmetry (none by default)
    pub symmetry: SymmetryConfig,
}

fn bad(key: &str, value: impl std::fmt::Display, expected: &str) -> ConfigError {
    ConfigError::Invalid {
        key: key.into(),
        value: value.to_string(),
        expected: expected.into(),
    }
}

fn positive(key: &str, v: f64) -> Result<(), ConfigError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(bad(key, v, "a finite number > 0"))
    }
}

impl ShellConfig {
    /// The theory's scales (ℓ_p, τ, the force and energy units) of this shell; a
    /// non-physical shell is an error naming the value.
    pub fn scales(&self) -> Result<shellindent_theory::Scales, shellindent_theory::TheoryError> {
        shellindent_theory::Scales::new(shellindent_theory::Shell {
            young: self.young,
            thickness: self.thickness,
            radius: self.radius,
            poisson: self.poisson,
            pressure: self.pressure,
        })
    }
}

impl SimConfig {
    /// Whether a run of `self` can continue one of `earlier`: the same configuration except
    /// the final depth and the number of load steps (a deeper target, or a finer stepping
    /// of what is left) and the `[solver]` controls (iteration limits, tolerances: they
    /// decide how the states are found, not which states the shell has). The run itself
    /// checks that the next target lies beyond the last recorded depth.
    pub fn continues(&self, earlier: &SimConfig) -> bool {
        let mut same = earlier.clone();
        same.indent.depth = self.indent.depth;
        same.indent.steps = self.indent.steps;
        same.solver = self.solver.clone();
        same == *self
    }

    /// Parses TOML and validates.
    pub fn from_toml_str(s: &str) -> Result<Self, ConfigError> {
        let c: SimConfig = toml::from_str(s).map_err(|e| ConfigError::Parse(e.to_string()))?;
        c.validate()?;
        Ok(c)
    }

    /// Checks every value; the error names the first offending key.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let s = &self.shell;
        positive("shell.young", s.young)?;
        if !(s.poisson > -1.0 && s.poisson < 0.5) {
            return Err(bad("shell.poisson", s.poisson, "a number in (-1, 0.5)"));
        }
        positive("shell.thickness", s.thickness)?;
        positive("shell.radius", s.radius)?;
        if s.thickness >= 0.1 * s.radius {
            return Err(bad(
                "shell.thickness",
                s.thickness,
                "thin shell: thickness < 0.1 * radius",
            ));
        }
        if !(s.pressure.is_finite() && s.pressure >= 0.0) {
            return Err(bad("shell.pressure", s.pressure, "a finite number >= 0"));
        }
        let m = &self.mesh;
        if !(m.cap_angle > 0.0 && m.cap_angle <= std::f64::consts::PI) {
            return Err(bad(
                "mesh.cap_angle",
                m.cap_angle,
                "an angle in (0, pi] radians",
            ));
        }
        if m.geometry == Geometry::Cap
            && m.edge == EdgeCondition::Free
            && m.cap_angle < std::f64::consts::PI
        {
            return Err(bad(
                "mesh.edge",
                "free",
                "clamped or pinned for a cap (a free cap has rigid-body modes)",
            ));
        }
        positive("mesh.h_min", m.h_min)?;
        positive("mesh.h_max", m.h_max)?;
        if m.h_min > m.h_max {
            return Err(bad(
                "mesh.h_min",
                m.h_min,
                &format!("<= mesh.h_max = {}", m.h_max),
            ));
        }
        if !(m.r_fine.is_finite() && m.r_fine >= 0.0) {
            return Err(bad("mesh.r_fine", m.r_fine, "a finite number >= 0"));
        }
        let n = m.wavelength_elements;
        if !(n == 0.0 || (n.is_finite() && (4.0..=100.0).contains(&n))) {
            return Err(bad(
                "mesh.wavelength_elements",
                n,
                "0 (off) or a number in [4, 100]",
            ));
        }
        if !(m.wavelength_zone.is_finite() && (1.0..=3.0).contains(&m.wavelength_zone)) {
            return Err(bad(
                "mesh.wavelength_zone",
                m.wavelength_zone,
                "a multiple of L_O in [1, 3]",
            ));
        }
        if !(m.ring_jitter.is_finite() && (0.0..=1.0).contains(&m.ring_jitter)) {
            return Err(bad("mesh.ring_jitter", m.ring_jitter, "a number in [0, 1]"));
        }
        if m.pole_ring_nodes != 0 && !(3..=24).contains(&m.pole_ring_nodes) {
            return Err(bad(
                "mesh.pole_ring_nodes",
                m.pole_ring_nodes,
                "0 (from the element size) or an integer in 3..=24",
            ));
        }
        let sphere = m.geometry == Geometry::Sphere || m.cap_angle >= std::f64::consts::PI - 1e-9;
        if m.pole_ring_nodes != 0 && sphere {
            return Err(bad(
                "mesh.pole_ring_nodes",
                m.pole_ring_nodes,
                "0 on the whole sphere (the pole fan is set on caps only)",
            ));
        }
        if !(m.growth.is_finite() && m.growth > 0.0 && m.growth <= 1.0) {
            return Err(bad("mesh.growth", m.growth, "a number in (0, 1]"));
        }
        let extent = if m.geometry == Geometry::Sphere {
            std::f64::consts::PI
        } else {
            m.cap_angle
        } * s.radius;
        if m.h_max > 0.5 * extent {
            return Err(bad(
                "mesh.h_max",
                m.h_max,
                &format!(
                    "<= half the meridian length (mesh.cap_angle × shell.radius, π × shell.radius for a sphere), {}",
                    0.5 * extent
                ),
            ));
        }
        let est =
            2.0 * std::f64::consts::PI * s.radius * s.radius * (1.0 - (extent / s.radius).cos())
                / (0.433 * m.h_min * m.h_min);
        if m.h_min < 1e-6 * s.radius {
            return Err(bad(
                "mesh.h_min",
                m.h_min,
                &format!(">= 1e-6 shell.radius = {}", 1e-6 * s.radius),
            ));
        }
        if m.h_min == m.h_max && est > 5e7 {
            return Err(bad(
                "mesh.h_min",
                m.h_min,
                &format!(
                    "a size giving fewer than ~5e7 nodes (a uniform mesh of it on shell.radius = {} gives ~{est:.1e})",
                    s.radius
                ),
            ));
        }
        if !(self.indent.depth.is_finite()
            && self.indent.depth >= 0.0
            && self.indent.depth < s.radius)
        {
            return Err(bad(
                "indent.depth",
                self.indent.depth,
                "a depth in [0, radius)",
            ));
        }
        if !(self.indent.tip_radius.is_finite()
            && self.indent.tip_radius >= 0.0
            && self.indent.tip_radius < s.radius)
        {
            return Err(bad(
                "indent.tip_radius",
                self.indent.tip_radius,
                "a radius in [0, shell.radius)",
            ));
        }
        positive("indent.tip_penalty", self.indent.tip_penalty)?;
        if self.indent.steps == 0 {
            return Err(bad("indent.steps", 0, "an integer >= 1"));
        }
        if !(self.solver.rtol > 0.0 && self.solver.rtol < 1.0) {
            return Err(bad("solver.rtol", self.solver.rtol, "a number in (0, 1)"));
        }
        if !(self.solver.stagnation_rtol >= self.solver.rtol && self.solver.stagnation_rtol < 1.0) {
            return Err(bad(
                "solver.stagnation_rtol",
                self.solver.stagnation_rtol,
                "a number in [solver.rtol, 1)",
            ));
        }
        if !(self.solver.wrinkled_rtol > 0.0 && self.solver.wrinkled_rtol < 1.0) {
            return Err(bad(
                "solver.wrinkled_rtol",
                self.solver.wrinkled_rtol,
                "a number in (0, 1)",
            ));
        }
        if self.solver.cg_iterations > 1000 {
            return Err(bad(
                "solver.cg_iterations",
                self.solver.cg_iterations,
                "an integer in [0, 1000]",
            ));
        }
        if self.solver.max_continuations > 1000 {
            return Err(bad(
                "solver.max_continuations",
                self.solver.max_continuations,
                "an integer in [0, 1000]",
            ));
        }
        if self.solver.max_iter == 0 {
            return Err(bad("solver.max_iter", 0, "an integer >= 1"));
        }
        let st = &self.stability;
        if st.track && !(1..=50).contains(&st.eigenpairs) {
            return Err(bad(
                "stability.eigenpairs",
                st.eigenpairs,
                "an integer in [1, 50]",
            ));
        }
        if !(st.switch_amplitude.is_finite()
            && st.switch_amplitude > 0.0
            && st.switch_amplitude <= 100.0)
        {
            return Err(bad(
                "stability.switch_amplitude",
                st.switch_amplitude,
                "a number in (0, 100] (units of the thickness)",
            ));
        }
        if !(st.onset_resolution.is_finite()
            && st.onset_resolution > 0.0
            && st.onset_resolution < 1.0)
        {
            return Err(bad(
                "stability.onset_resolution",
                st.onset_resolution,
                "a number in (0, 1)",
            ));
        }
        if !(st.eigen_tolerance.is_finite()
            && st.eigen_tolerance >= 1e-14
            && st.eigen_tolerance <= 1e-2)
        {
            return Err(bad(
                "stability.eigen_tolerance",
                st.eigen_tolerance,
                "a number in [1e-14, 1e-2]",
            ));
        }
        let im = &self.imperfection;
        if !(im.amplitude.is_finite() && im.amplitude >= 0.0 && im.amplitude <= 10.0 * s.thickness)
        {
            return Err(bad(
                "imperfection.amplitude",
                im.amplitude,
                &format!(
                    "a length in [0, 10 * shell.thickness = {:.6e}] m",
                    10.0 * s.thickness
                ),
            ));
        }
        if im.m > 500 {
            return Err(bad("imperfection.m", im.m, "an integer in [0, 500]"));
        }
        if !(im.centre.is_finite() && im.centre >= 0.0 && im.centre <= extent) {
            return Err(bad(
                "imperfection.centre",
                im.centre,
                &format!("a geodesic distance in [0, {extent}] m"),
            ));
        }
        if !(im.width.is_finite() && im.width > 0.0 && im.width <= extent) {
            return Err(bad(
                "imperfection.width",
                im.width,
                &format!("a length in (0, {extent}] m"),
            ));
        }
        self.validate_symmetry(sphere)
    }

    /// The `[symmetry]` keys: a sector run needs an m-fold symmetric shell and load.
    fn validate_symmetry(&self, sphere: bool) -> Result<(), ConfigError> {
        let k = self.symmetry.sectors;
        if k == 0 {
            return Ok(());
        }
        let why = if !(2..=400).contains(&k) {
            "0 (the whole shell) or an integer in 2..=400"
        } else if sphere {
            "0 on the whole sphere (sectors need a cap, e.g. the hemisphere mesh.cap_angle = 1.5708)"
        } else if self.imperfection.amplitude != 0.0 {
            "0 with an imperfection (a sector run seeds its own m-fold pattern: imperfection.amplitude = 0)"
        } else if self.mesh.ring_jitter != 0.0 || self.mesh.pole_ring_nodes != 0 {
            "0 with mesh.ring_jitter or mesh.pole_ring_nodes (the sector mesh is m-fold symmetric)"
        } else {
            return Ok(());
        };
        Err(bad("symmetry.sectors", k, why))
    }
}

#[cfg(test)]
mod tests;
