//! Simulation configuration (`SimConfig`), read from TOML, in SI units, with validation
//! that names the offending key and value. Defaults are the paper's shell
//! (Vella et al. 2015, "Numerical experiments": E = 70 GPa, ν = 0.3, R = 1 m, t = 0.3 mm,
//! p = 0.1 MPa, i.e. τ ≈ 52.5).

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
    /// a solve whose residual stops decreasing (round-off floor) is accepted if the residual
    /// is below this value (relative to the same force scale as `rtol`)
    pub stagnation_rtol: f64,
}

impl Default for SolverConfig {
    fn default() -> Self {
        SolverConfig {
            rtol: 1e-9,
            max_iter: 50,
            max_halvings: 6,
            stagnation_rtol: 1e-6,
        }
    }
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

impl SimConfig {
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
        if self.solver.max_iter == 0 {
            return Err(bad("solver.max_iter", 0, "an integer >= 1"));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_paper_shell_and_valid() {
        let c = SimConfig::default();
        c.validate().expect("valid");
        let y = c.shell.young * c.shell.thickness;
        let b = c.shell.young * c.shell.thickness.powi(3) / (12.0 * (1.0 - 0.09));
        let tau = c.shell.pressure * c.shell.radius.powi(2) / (y * b).sqrt();
        assert!((tau - 52.5).abs() < 0.1, "tau {tau}");
        assert_eq!(SimConfig::from_toml_str("").expect("empty is default"), c);
    }

    #[test]
    fn errors_name_key_and_value() {
        let e =
            SimConfig::from_toml_str("[mesh]\nh_min = 0.1\nh_max = 0.01\n").expect_err("invalid");
        assert!(
            matches!(&e, ConfigError::Invalid { key, value, .. } if key == "mesh.h_min" && value == "0.1"),
            "{e}"
        );
        let e = SimConfig::from_toml_str("[mesh]\ncap_angle = 4.0\n").expect_err("invalid");
        assert!(
            matches!(&e, ConfigError::Invalid { key, .. } if key == "mesh.cap_angle"),
            "{e}"
        );
        let e = SimConfig::from_toml_str("[shell]\npoisson = 0.7\n").expect_err("invalid");
        assert!(
            e.to_string().contains("shell.poisson") && e.to_string().contains("0.7"),
            "{e}"
        );
        let e = SimConfig::from_toml_str("[shell]\nyoung = -1.0\n").expect_err("invalid");
        assert!(e.to_string().contains("shell.young"), "{e}");
        let e = SimConfig::from_toml_str("[shell]\nyoungs = 1.0\n").expect_err("invalid");
        assert!(matches!(e, ConfigError::Parse(_)), "{e}");
    }
}
