//! Physical scales of a pressurized spherical shell, and every conversion between SI units
//! and the dimensionless variables of the paper's supplementary information (SI eq.
//! ndim:p>0).
//!
//! | quantity | dimensionless | SI |
//! |---|---|---|
//! | radial position | `ρ = r/ℓ_p` | m |
//! | normal deflection | `Z = R ζ/ℓ_p²` | m |
//! | depth | `Δ = δ R/ℓ_p² = E t δ/(p R²)` | m |
//! | Airy potential | `Ψ = ψ/(p R ℓ_p)` | N |
//! | stress (force per length) | `σ/(p R)` | N/m |
//! | force | `F = f/(p ℓ_p²)` | N |
//! | stiffness | `k = f/(p R δ) = F/Δ` | N/m |
//! | radial displacement | `U_r = u_r Y/(p R ℓ_p)` | m |
//! | energy | `U/(p ℓ_p⁴/R)` | J |
//!
//! with `Y = E t`, `B = E t³/[12(1−ν²)]`, `ℓ_p = (p R³/Y)^{1/2}` and `τ = p R²/(Y B)^{1/2}`.

use crate::TheoryError;

/// A thin spherical shell under internal pressure, in SI units.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Shell {
    /// Young's modulus E (Pa).
    pub young: f64,
    /// Thickness t (m).
    pub thickness: f64,
    /// Radius R (m).
    pub radius: f64,
    /// Poisson's ratio ν.
    pub poisson: f64,
    /// Internal pressure p (Pa).
    pub pressure: f64,
}

impl Shell {
    /// The paper's aluminium sphere: E = 70 GPa, ν = 0.3, R = 1 m, t = 0.3 mm, p = 0.1 MPa
    /// (τ ≈ 52.5).
    pub const PAPER: Shell = Shell {
        young: 70e9,
        thickness: 0.3e-3,
        radius: 1.0,
        poisson: 0.3,
        pressure: 0.1e6,
    };
}

/// The scales of a shell; the only place where SI and dimensionless quantities meet.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Scales {
    pub shell: Shell,
    /// Stretching stiffness Y = E t (N/m).
    pub stretching: f64,
    /// Bending stiffness B = E t³/[12(1 − ν²)] (N m).
    pub bending: f64,
    /// The pressure length ℓ_p = (p R³/Y)^{1/2} (m).
    pub l_p: f64,
    /// The dimensionless pressure τ = p R²/(Y B)^{1/2}.
    pub tau: f64,
}

fn check(name: &'static str, value: f64, ok: bool, range: &'static str) -> Result<(), TheoryError> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(TheoryError::OutOfRange { name, value, range })
    }
}

impl Scales {
    /// The scales of `shell`; non-physical input is an error naming the value.
    pub fn new(shell: Shell) -> Result<Self, TheoryError> {
        let Shell {
            young,
            thickness,
            radius,
            poisson,
            pressure,
        } = shell;
        check("Young's modulus E (Pa)", young, young > 0.0, "> 0")?;
        check("thickness t (m)", thickness, thickness > 0.0, "> 0")?;
        check("radius R (m)", radius, radius > 0.0, "> 0")?;
        check("pressure p (Pa)", pressure, pressure > 0.0, "> 0")?;
        check(
            "Poisson's ratio ν",
            poisson,
            poisson > -1.0 && poisson < 0.5,
            "(-1, 0.5)",
        )?;
        check(
            "thickness t (m)",
            thickness,
            thickness < radius,
            "< the radius R (a thin shell)",
        )?;
        let stretching = young * thickness;
        let bending = young * thickness.powi(3) / (12.0 * (1.0 - poisson * poisson));
        let l_p = (pressure * radius.powi(3) / stretching).sqrt();
        let tau = pressure * radius * radius / (stretching * bending).sqrt();
        Ok(Scales {
            shell,
            stretching,
            bending,
            l_p,
            tau,
        })
    }

    /// `Δ = δ R/ℓ_p²` from a depth δ (m).
    pub fn depth_to_dimensionless(&self, delta: f64) -> f64 {
        delta * self.shell.radius / (self.l_p * self.l_p)
    }
    /// δ (m) from `Δ`.
    pub fn depth_to_si(&self, delta: f64) -> f64 {
        delta * self.l_p * self.l_p / self.shell.radius
    }
    /// `ρ = r/ℓ_p` from a radius r (m).
    pub fn radius_to_dimensionless(&self, r: f64) -> f64 {
        r / self.l_p
    }
    /// r (m) from `ρ`.
    pub fn radius_to_si(&self, rho: f64) -> f64 {
        rho * self.l_p
    }
    /// ζ (m) from `Z = R ζ/ℓ_p²`.
    pub fn deflection_to_si(&self, z: f64) -> f64 {
        z * self.l_p * self.l_p / self.shell.radius
    }
    /// f (N) from `F = f/(p ℓ_p²)`.
    pub fn force_to_si(&self, force: f64) -> f64 {
        force * self.shell.pressure * self.l_p * self.l_p
    }
    /// `F` from a force f (N).
    pub fn force_to_dimensionless(&self, f: f64) -> f64 {
        f / (self.shell.pressure * self.l_p * self.l_p)
    }
    /// A stress resultant (N/m) from its value in units of p R.
    pub fn stress_to_si(&self, sigma: f64) -> f64 {
        sigma * self.shell.pressure * self.shell.radius
    }
    /// The Airy potential ψ (N) from `Ψ = ψ/(p R ℓ_p)`.
    pub fn airy_to_si(&self, psi: f64) -> f64 {
        psi * self.shell.pressure * self.shell.radius * self.l_p
    }
    /// A stiffness f/δ (N/m) from `k = F/Δ` (units of p R).
    pub fn stiffness_to_si(&self, k: f64) -> f64 {
        k * self.shell.pressure * self.shell.radius
    }
    /// u_r (m) from `U_r = u_r Y/(p R ℓ_p)`.
    pub fn displacement_to_si(&self, u: f64) -> f64 {
        u * self.shell.pressure * self.shell.radius * self.l_p / self.stretching
    }
    /// An energy (J) from its value in units of p ℓ_p⁴/R (= p R δ² at Δ = 1).
    pub fn energy_to_si(&self, e: f64) -> f64 {
        e * self.shell.pressure * self.l_p.powi(4) / self.shell.radius
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_shell_has_tau_52_5() {
        // The paper: t/R = 3e-4, p = 0.1 MPa gives τ ≈ 52.5 (fig. 3 caption).
        let s = Scales::new(Shell::PAPER).expect("physical");
        assert!((s.tau - 52.5).abs() < 0.1, "τ = {}", s.tau);
        let half = Scales::new(Shell {
            pressure: 0.05e6,
            ..Shell::PAPER
        })
        .expect("physical");
        assert!((half.tau - 26.2).abs() < 0.1, "τ = {}", half.tau);
    }

    #[test]
    fn conversions_invert_and_match_the_definitions() {
        let s = Scales::new(Shell::PAPER).expect("physical");
        let d = 0.0123;
        assert!((s.depth_to_si(s.depth_to_dimensionless(d)) - d).abs() < 1e-15);
        // Δ = E t δ/(p R²) (main text eq. (3) [woNDdefn]).
        let sh = s.shell;
        let direct = sh.young * sh.thickness * d / (sh.pressure * sh.radius * sh.radius);
        assert!((s.depth_to_dimensionless(d) - direct).abs() < 1e-12 * direct);
        // k = F/Δ in units of p R: f/δ = k p R.
        let (f_dimless, delta_dimless) = (3.0, 2.0);
        let k_si = s.force_to_si(f_dimless) / s.depth_to_si(delta_dimless);
        assert!((k_si - s.stiffness_to_si(1.5)).abs() < 1e-9 * k_si);
        assert!((s.force_to_dimensionless(s.force_to_si(2.5)) - 2.5).abs() < 1e-13);
    }

    #[test]
    fn non_physical_shells_are_rejected_with_the_value() {
        let bad = [
            Shell {
                young: -1.0,
                ..Shell::PAPER
            },
            Shell {
                thickness: 0.0,
                ..Shell::PAPER
            },
            Shell {
                radius: f64::NAN,
                ..Shell::PAPER
            },
            Shell {
                pressure: 0.0,
                ..Shell::PAPER
            },
            Shell {
                poisson: 0.5,
                ..Shell::PAPER
            },
            Shell {
                poisson: -1.0,
                ..Shell::PAPER
            },
            Shell {
                thickness: 2.0,
                ..Shell::PAPER
            },
        ];
        for shell in bad {
            let e = Scales::new(shell).expect_err("non-physical");
            assert!(e.to_string().contains("accepted"), "{e}");
        }
    }
}
