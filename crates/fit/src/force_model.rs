//! The force curve of the pressurized shell, regime by regime, as a fast interpolant.
//!
//! In the dimensionless variables of the SI (eq. ndim:p>0) the force is `F(Δ; τ)`, so in SI
//! units, with `Δ = (δ − δ₀) Y/(p R²)` and the dimensionless stiffness `K = F/Δ`,
//!
//! ```text
//!   f = p ℓ_p² F = p R (δ − δ₀) K(Δ; τ),     τ = p R² √(12(1 − ν²))/(Y t).
//! ```
//!
//! `K` is tabulated once (never a boundary-value solve per residual evaluation), as
//! `y = ln K` on a uniform grid in `u = ln Δ` ([`crate::tabulation`]):
//!
//! - **with bending** (t known, finite τ): the axisymmetric shell with bending (SI eqs.
//!   fvk1:p>0, fvk2:p>0) for `Δ ≤ Δ_j`, one table per `v = ln τ` on the grid `v = j/4`,
//!   computed when first needed and combined across τ by four-point Lagrange interpolation;
//!   below the first node, `K → k(τ)` (the linear stiffness `π s/artanh s`) linearly in Δ;
//! - **membrane limit** (t not given, τ = ∞): the axisymmetric membrane (SI, τ → ∞ of the same
//!   equations) for `Δ ≤ Δ_j`;
//! - **wrinkled** (`Δ > Δ_j`): the tension-field model (SI section "far from threshold"),
//!   τ-free, one table.
//!
//! # The join
//!
//! `Δ_j = Δ_c = 2.5196…`, the membrane onset of hoop compression. The hoop stress of the
//! shell *with bending* turns compressive a little earlier (Δ = 2.398 at τ = 10, 2.481 at
//! τ = 52.5, 2.513 at τ = 300: `bending::compression_onset`), but a shell with bending stays
//! axisymmetric past that (it needs compression before a wrinkle pays for its bending), so the
//! axisymmetric model with bending is used up to Δ_c, as `shellindent curve` does. (When the
//! linear-stability onset Δ_c(τ) of issue 12 lands, Δ_j becomes max(that, 2.5196).)
//! Above Δ_j the tension-field force is τ = ∞; at finite τ it differs from the bending
//! model's force at Δ_j by `J(τ) = F_b(Δ_j; τ) − F_TF(Δ_j)`.
//! [`Join::Continuous`] (the default) adds that constant to the tension-field force, so F is
//! continuous (the slope jumps); its relative weight J/F falls like 1/Δ with depth.
//! [`Join::Switch`] omits it (the jump that `shellindent curve` draws).
//!
//! # Interpolation error
//!
//! Each table carries its skip-one error estimate (an overestimate by ≈ 16, see
//! [`crate::tabulation`]); [`ForceModel::interpolation_error`] reports the largest over the
//! tables used, in `ln K`, i.e. relative in F.

use crate::shell_theory::{self, TheoryFailure};
use crate::tabulation::{lagrange4, Table};
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::RwLock;

/// How the tension-field branch is joined to the axisymmetric one at Δ_j (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Join {
    Continuous,
    Switch,
}

/// Which model holds at a depth.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Regime {
    /// F within 1 % of the linear stiffness k(τ) Δ.
    Linear,
    /// Below the onset, not linear.
    Axisymmetric,
    /// Above the onset (tension field).
    Wrinkled,
    /// Wrinkled and F within 1 % of 1.99 Δ.
    Isometry,
}

impl Regime {
    pub fn name(self) -> &'static str {
        match self {
            Regime::Linear => "linear",
            Regime::Axisymmetric => "axisymmetric",
            Regime::Wrinkled => "wrinkled",
            Regime::Isometry => "isometry",
        }
    }
}

/// Bending tables: Δ from 1e-3 to 4, 0.2 in ln Δ.
const BEND_U0: f64 = -6.907755278982137; // ln 1e-3
const BEND_H: f64 = 0.2;
const BEND_N: usize = 43; // up to ln Δ = 1.49, Δ = 4.4 > 4
/// Spacing of the bending tables in ln τ.
const TAU_H: f64 = 0.25;
/// The τ range of the bending model tables.
pub const TAU_MIN: f64 = 4.5;
pub const TAU_MAX: f64 = 1000.0;
/// Membrane table: Δ from 0.05 to Δ_c, 0.1 in ln Δ (the last node at Δ_c).
const MEMB_DMIN: f64 = 0.05;
const MEMB_H: f64 = 0.1;
/// Tension-field table: Δ from Δ_c + 1e-4 to ≈ 1000, 0.15 in ln Δ.
const TF_H: f64 = 0.15;
pub const TF_DMAX: f64 = 1000.0;

/// The tabulated force curve, with its tables cached in memory and optionally on disk.
#[derive(Debug)]
pub struct ForceModel {
    pub join: Join,
    delta_j: f64,
    tension_field: Table,
    membrane: Option<Table>,
    bending: RwLock<HashMap<i64, Table>>,
    cache_dir: Option<PathBuf>,
}

/// The value and the derivatives of `y = ln K` at (u, v) = (ln Δ, ln τ).
#[derive(Debug, Clone, Copy)]
pub struct Stiffness {
    pub y: f64,
    pub y_u: f64,
    pub y_v: f64,
    pub regime: Regime,
}

fn geometric(d0: f64, h: f64, n: usize) -> Vec<f64> {
    (0..n).map(|k| d0 * (k as f64 * h).exp()).collect()
}

fn ln_stiffness(deltas: &[f64], forces: &[f64]) -> Vec<f64> {
    deltas
        .iter()
        .zip(forces)
        .map(|(d, f)| (f / d).ln())
        .collect()
}

impl ForceModel {
    /// Build (or read from `cache_dir`) the τ-free tables (the membrane one is also the
    /// start of every fit).
    pub fn new(join: Join, cache_dir: Option<PathBuf>) -> Result<Self, TheoryFailure> {
        let dc = shell_theory::membrane_onset()?;
        let cache = |name: &str, build: &dyn Fn() -> Result<Table, TheoryFailure>| {
            cached(cache_dir.as_ref(), name, build)
        };
        let tf = cache("tension_field", &|| {
            let d0 = dc + 1e-4;
            let n = ((TF_DMAX / d0).ln() / TF_H).ceil() as usize + 1;
            let d = geometric(d0, TF_H, n);
            let f = shell_theory::tension_field_forces(&d)?;
            Ok(Table::new(d0.ln(), TF_H, ln_stiffness(&d, &f)))
        })?;
        let mem = {
            Some(cache("membrane", &|| {
                let n = ((dc / MEMB_DMIN).ln() / MEMB_H).ceil() as usize + 1;
                let h = (dc / MEMB_DMIN).ln() / (n - 1) as f64;
                let d = geometric(MEMB_DMIN, h, n);
                let f = shell_theory::membrane_forces(&d)?;
                Ok(Table::new(MEMB_DMIN.ln(), h, ln_stiffness(&d, &f)))
            })?)
        };
        Ok(ForceModel {
            join,
            delta_j: dc,
            tension_field: tf,
            membrane: mem,
            bending: RwLock::new(HashMap::new()),
            cache_dir,
        })
    }

    /// Move the join to Δ_j (≥ the membrane onset 2.5196, ≤ 4.4, the end of the bending
    /// tables): for a shell whose axisymmetric state is known to persist past Δ_c, e.g. to the
    /// linear-stability onset of issue 12.
    pub fn with_join_depth(mut self, delta_j: f64) -> Result<Self, TheoryFailure> {
        let top = (BEND_U0 + (BEND_N - 1) as f64 * BEND_H).exp();
        if !(delta_j >= self.delta_j && delta_j <= top) {
            return Err(TheoryFailure(format!(
                "the onset Δ_j = {delta_j} must lie in [{:.4}, {top:.2}] (the membrane onset to the end of the tables with bending)",
                self.delta_j
            )));
        }
        self.delta_j = delta_j;
        Ok(self)
    }

    /// The join depth Δ_j.
    pub fn delta_j(&self) -> f64 {
        self.delta_j
    }

    /// The deepest tabulated depth.
    pub fn delta_max(&self) -> f64 {
        self.tension_field.x_end().exp()
    }

    /// The shallowest depth the membrane model is tabulated for.
    pub fn membrane_delta_min(&self) -> f64 {
        MEMB_DMIN
    }

    fn column(&self, j: i64) -> Result<(), TheoryFailure> {
        if self
            .bending
            .read()
            .map(|m| m.contains_key(&j))
            .unwrap_or(false)
        {
            return Ok(());
        }
        let tau = (j as f64 * TAU_H).exp();
        let t = cached(self.cache_dir.as_ref(), &format!("bending_{j}"), &|| {
            let d = geometric(BEND_U0.exp(), BEND_H, BEND_N);
            let f = shell_theory::bending_forces(tau, &d)?;
            Ok(Table::new(BEND_U0, BEND_H, ln_stiffness(&d, &f)))
        })?;
        if let Ok(mut m) = self.bending.write() {
            m.insert(j, t);
        }
        Ok(())
    }

    /// Make sure the bending tables for τ in [lo, hi] exist (computing them if needed).
    pub fn prepare(&self, lo: f64, hi: f64) -> Result<(), TheoryFailure> {
        let (lo, hi) = (lo.max(TAU_MIN), hi.min(TAU_MAX));
        if lo.is_nan() || hi.is_nan() || lo > hi {
            return Ok(());
        }
        let (a, b) = (stencil_start(lo.ln()), stencil_start(hi.ln()) + 3);
        for j in a..=b {
            self.column(j)?;
        }
        Ok(())
    }

    /// ln K of the bending model and its derivatives, at (u, v).
    fn bending_at(&self, u: f64, v: f64) -> Result<(f64, f64, f64), TheoryFailure> {
        check_tau(v.exp())?;
        let j0 = stencil_start(v);
        for j in j0..j0 + 4 {
            self.column(j)?;
        }
        let t = v / TAU_H - (j0 + 1) as f64;
        let (w, dw) = lagrange4(t);
        let map = self
            .bending
            .read()
            .map_err(|_| TheoryFailure("the table cache is poisoned".into()))?;
        let (mut y, mut yu, mut yv) = (0.0, 0.0, 0.0);
        for i in 0..4 {
            let tab = &map[&(j0 + i as i64)];
            let (a, da) = if u < BEND_U0 {
                // K → k(τ) linearly in Δ below the first node.
                let tau = ((j0 + i as i64) as f64 * TAU_H).exp();
                let lk = shell_theory::linear_stiffness(tau).ln();
                let (y0, _) = tab.eval(BEND_U0);
                let r = (u - BEND_U0).exp();
                (lk + (y0 - lk) * r, (y0 - lk) * r)
            } else {
                tab.eval(u)
            };
            y += w[i] * a;
            yu += w[i] * da;
            yv += dw[i] * a / TAU_H;
        }
        Ok((y, yu, yv))
    }

    /// `ln K` and its derivatives at Δ = e^u and τ = e^v (`v = ∞`: the membrane limit).
    pub fn stiffness(&self, u: f64, v: Option<f64>) -> Result<Stiffness, TheoryFailure> {
        let uj = self.delta_j.ln();
        let (y, y_u, y_v, wrinkled) = if u <= uj {
            match v {
                Some(v) => {
                    let (y, yu, yv) = self.bending_at(u, v)?;
                    (y, yu, yv, false)
                }
                None => {
                    let m = self
                        .membrane
                        .as_ref()
                        .ok_or_else(|| TheoryFailure("the membrane table was not built".into()))?;
                    let (y, yu) = m.eval(u);
                    (y, yu, 0.0, false)
                }
            }
        } else {
            let (yt, ytu) = self.tension_field.eval(u);
            match (v, self.join) {
                (Some(v), Join::Continuous) => {
                    // K = K_TF + J e^{−u}, J = Δ_j (K_b(Δ_j) − K_TF(Δ_j)).
                    let (yb, _, ybv) = self.bending_at(uj, v)?;
                    let (ytj, _) = self.tension_field.eval(uj);
                    let dj = self.delta_j;
                    let jump = dj * (yb.exp() - ytj.exp());
                    let jump_v = dj * yb.exp() * ybv;
                    let kt = yt.exp();
                    let k = kt + jump * (-u).exp();
                    (
                        k.ln(),
                        (kt * ytu - jump * (-u).exp()) / k,
                        jump_v * (-u).exp() / k,
                        true,
                    )
                }
                _ => (yt, ytu, 0.0, true),
            }
        };
        let regime = if wrinkled {
            if (y.exp() / shell_theory::isometry_stiffness() - 1.0).abs() < 0.01 {
                Regime::Isometry
            } else {
                Regime::Wrinkled
            }
        } else {
            match v {
                Some(v)
                    if (y.exp() / shell_theory::linear_stiffness(v.exp()) - 1.0).abs() < 0.01 =>
                {
                    Regime::Linear
                }
                _ => Regime::Axisymmetric,
            }
        };
        Ok(Stiffness {
            y,
            y_u,
            y_v,
            regime,
        })
    }

    /// The largest skip-one error estimate (in ln K) of the tables built so far.
    pub fn interpolation_error(&self) -> f64 {
        let mut e = self.tension_field.error_estimate;
        if let Some(m) = &self.membrane {
            e = e.max(m.error_estimate);
        }
        if let Ok(map) = self.bending.read() {
            for t in map.values() {
                e = e.max(t.error_estimate);
            }
        }
        e
    }
}

fn check_tau(tau: f64) -> Result<(), TheoryFailure> {
    if tau.is_finite() && (TAU_MIN..=TAU_MAX).contains(&tau) {
        Ok(())
    } else {
        Err(TheoryFailure(format!(
            "τ = {tau:.4} is outside the tabulated range [{TAU_MIN}, {TAU_MAX}] of the model with bending (omit --thickness for the membrane limit τ = ∞)"
        )))
    }
}

/// The first of the four tables around v = ln τ.
fn stencil_start(v: f64) -> i64 {
    (v / TAU_H).floor() as i64 - 1
}

/// The folder the program and the Python package cache the tables in when none is given:
/// `$SHELLINDENT_CACHE`, else `$XDG_CACHE_HOME/shellindent`, else `~/.cache/shellindent`
/// (each with `fit/` appended); None when none of them is set.
pub fn default_cache_dir() -> Option<PathBuf> {
    let env = |k: &str| {
        std::env::var_os(k)
            .filter(|v| !v.is_empty())
            .map(PathBuf::from)
    };
    env("SHELLINDENT_CACHE")
        .or_else(|| env("XDG_CACHE_HOME").map(|d| d.join("shellindent")))
        .or_else(|| env("HOME").map(|d| d.join(".cache").join("shellindent")))
        .map(|d| d.join("fit"))
}

/// A table from `dir/NAME.json` if it is there and was built by this version, else built and
/// written there (atomically, [`shellindent_files::write_atomic`]).
fn cached(
    dir: Option<&PathBuf>,
    name: &str,
    build: &dyn Fn() -> Result<Table, TheoryFailure>,
) -> Result<Table, TheoryFailure> {
    let Some(dir) = dir else { return build() };
    let path = dir.join(format!("{name}-v{}.json", CACHE_VERSION));
    if let Ok(text) = std::fs::read_to_string(&path) {
        if let Ok(t) = serde_json::from_str::<Table>(&text) {
            return Ok(t);
        }
    }
    let t = build()?;
    // A cache that cannot be written costs only the next run's tabulation.
    if std::fs::create_dir_all(dir).is_ok() {
        if let Ok(text) = serde_json::to_string(&t) {
            let _ = shellindent_files::write_atomic(&path, text.as_bytes());
        }
    }
    Ok(t)
}

/// Bumped whenever a table's grid, solver tolerance or model changes.
const CACHE_VERSION: u32 = 2;
