//! The fit of a measured force–depth curve (`shellindent-fit`, as `shellindent fit`): the
//! pressure p, the stretching stiffness Et and a contact offset δ₀ of a pressurized shell,
//! with 95 % intervals (profile likelihood and covariance) and the residuals, in SI units.
//!
//! The checks of the program's arguments are repeated here with the keywords' names in
//! place of the options' (`radius = -1 must be a finite number > 0`); the curve itself goes
//! through the crate's own reader (`measured_curve::read`, one line per point, no header,
//! metres and newtons), so that a bad point is refused with the program's message, the
//! point named by its 1-based number (`data:3: the depth … (depths must increase)`).
//!
//! The model tables are cached on disk where the program caches them (unless told
//! otherwise) and read from there by every fit, or, in memory only, built once per process
//! ([`model`]).

use super::Failure;
use shellindent_fit::estimator::{check_input, fit as fit_curve, Fit, FitError, Setup};
use shellindent_fit::force_model::{ForceModel, Join};
use shellindent_fit::measured_curve::{read, Column, DepthUnit, ForceUnit, Layout};
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::PathBuf;
use std::sync::{Arc, Mutex, OnceLock};

/// Where the model tables are cached on disk.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Cache {
    /// The program's folder: $SHELLINDENT_CACHE, else $XDG_CACHE_HOME/shellindent, else
    /// ~/.cache/shellindent (each with `fit/` below it).
    Default,
    Dir(PathBuf),
    /// In memory only.
    Memory,
}

/// A fit: the curve (SI) and what is known.
#[derive(Debug, Clone)]
pub struct Request {
    pub depth: Vec<f64>,
    pub force: Vec<f64>,
    pub sigma: Option<Vec<f64>>,
    pub radius: f64,
    pub poisson: f64,
    pub thickness: Option<f64>,
    /// The unknowns among `p`, `Et` (or `E`), `offset`.
    pub unknowns: Vec<String>,
    pub pressure: Option<f64>,
    pub stretching: Option<f64>,
    pub young: Option<f64>,
    pub offset: f64,
    /// `continuous` or `switch`.
    pub join: String,
    pub onset_delta: Option<f64>,
    pub cache: Cache,
}

fn bad(m: impl Into<String>) -> Failure {
    Failure::BadInput(m.into())
}

fn positive(name: &str, v: f64) -> Result<f64, Failure> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(bad(format!("{name} = {v} must be a finite number > 0")))
    }
}

/// A failure of the crate: bad input and curves that cannot fix the unknowns are
/// `BadInput`, as is a τ outside the tables of the model with bending (the crate reports it
/// as a theory failure beginning `τ = `); the rest did not converge.
fn failure(e: FitError) -> Failure {
    let message = e.to_string();
    match e {
        FitError::Input(_) | FitError::NotIdentifiable(_) => Failure::BadInput(message),
        FitError::Theory(t) if t.0.starts_with("τ = ") && t.0.contains("tabulated range") => {
            Failure::BadInput(message)
        }
        FitError::Theory(_) | FitError::NotConverged(_) => Failure::NotConverged {
            message,
            depth: None,
            stats: None,
        },
    }
}

fn theory_failure(e: shellindent_fit::shell_theory::TheoryFailure) -> Failure {
    Failure::NotConverged {
        message: e.0,
        depth: None,
        stats: None,
    }
}

/// The model of a join, onset depth and cache. With a cache folder, a fresh model on the
/// tables there, as the program builds one per run (so that a fit gives the program's
/// numbers to the last bit, its `interpolation_error` covering the tables it used: a table
/// read back from the cache can differ from the freshly computed one in the last bit).
/// Without one, the model is built on first use and kept for the process (its
/// `interpolation_error` then covers every table built so far).
fn model(join: Join, onset_delta: Option<f64>, cache: &Cache) -> Result<Arc<ForceModel>, Failure> {
    let dir = match cache {
        Cache::Default => shellindent_fit::force_model::default_cache_dir(),
        Cache::Dir(d) => Some(d.clone()),
        Cache::Memory => None,
    };
    let build = |dir: Option<PathBuf>| -> Result<Arc<ForceModel>, Failure> {
        let mut m = ForceModel::new(join, dir).map_err(theory_failure)?;
        if let Some(d) = onset_delta {
            m = m.with_join_depth(d).map_err(|e| Failure::BadInput(e.0))?;
        }
        Ok(Arc::new(m))
    };
    if dir.is_some() {
        return build(dir);
    }
    type Key = (bool, Option<u64>);
    static MODELS: OnceLock<Mutex<HashMap<Key, Arc<ForceModel>>>> = OnceLock::new();
    let key: Key = (join == Join::Switch, onset_delta.map(f64::to_bits));
    let models = MODELS.get_or_init(|| Mutex::new(HashMap::new()));
    // Held while a model is tabulated: a second thread asking for the same model waits for
    // it instead of tabulating it again.
    let mut map = models
        .lock()
        .map_err(|_| bad("internal: the model cache is poisoned"))?;
    if let Some(m) = map.get(&key) {
        return Ok(m.clone());
    }
    let m = build(None)?;
    map.insert(key, m.clone());
    Ok(m)
}

/// The checks of `shellindent fit`'s arguments (crates/cli/src/commands/fit.rs), in the
/// same order and words, the keywords named as in Python.
fn setup(r: &Request) -> Result<(Setup, Join), Failure> {
    let radius = positive("radius", r.radius)?;
    if !(r.poisson > -1.0 && r.poisson < 0.5) {
        return Err(bad(format!(
            "poisson = {} must lie in (-1, 0.5)",
            r.poisson
        )));
    }
    let thickness = r.thickness.map(|t| positive("thickness", t)).transpose()?;
    if let Some(t) = thickness {
        if t >= radius {
            return Err(bad(format!(
                "thickness = {t} m must be < the radius R = {radius} m (a thin shell)"
            )));
        }
    }
    if !r.offset.is_finite() {
        return Err(bad(format!(
            "offset = {} must be a finite number",
            r.offset
        )));
    }
    let (mut fp, mut fy, mut fo) = (false, false, false);
    for item in r.unknowns.iter().map(|s| s.trim()) {
        match item {
            "p" => fp = true,
            "Et" | "E" => fy = true,
            "offset" => fo = true,
            _ => {
                return Err(bad(format!(
                    "unknowns: `{item}` is not one of p, Et, offset"
                )))
            }
        }
    }
    let pressure = r.pressure.map(|p| positive("pressure", p)).transpose()?;
    let stretching = match (r.stretching, r.young) {
        (Some(_), Some(_)) => {
            return Err(bad(
                "give stretching = Et or young = E (with thickness), not both",
            ))
        }
        (Some(y), None) => Some(positive("stretching", y)?),
        (None, Some(e)) => {
            let e = positive("young", e)?;
            let t = thickness.ok_or_else(|| bad("young needs thickness (Et = E t)"))?;
            Some(e * t)
        }
        (None, None) => None,
    };
    if !fp && pressure.is_none() {
        return Err(bad("p is not fitted: give its value with pressure="));
    }
    if !fy && stretching.is_none() {
        return Err(bad(
            "Et is not fitted: give its value with stretching= (or young= with thickness=)",
        ));
    }
    let join = match r.join.as_str() {
        "continuous" => Join::Continuous,
        "switch" => Join::Switch,
        other => {
            return Err(bad(format!(
                "join = `{other}` is not one of continuous, switch"
            )))
        }
    };
    if r.onset_delta.is_some() && thickness.is_none() {
        return Err(bad(
            "onset_delta needs thickness (the model with bending persists past the membrane onset)",
        ));
    }
    Ok((
        Setup {
            radius,
            poisson: r.poisson,
            thickness,
            fit_pressure: fp,
            fit_stretching: fy,
            fit_offset: fo,
            pressure,
            stretching,
            offset: r.offset,
        },
        join,
    ))
}

/// The curve as the crate's reader sees a file of it: one point a line, depth (m), force
/// (N) and the uncertainty (N), each printed so that it reads back to the same bits.
fn curve_text(r: &Request) -> String {
    let mut text = String::new();
    for i in 0..r.depth.len() {
        let _ = write!(text, "{:?},{:?}", r.depth[i], r.force[i]);
        if let Some(s) = &r.sigma {
            let _ = write!(text, ",{:?}", s[i]);
        }
        text.push('\n');
    }
    text
}

/// Fit the curve of `r`.
pub fn fit(r: &Request) -> Result<Fit, Failure> {
    if r.force.len() != r.depth.len() {
        return Err(bad(format!(
            "force has {} points and depth {}: one force per depth",
            r.force.len(),
            r.depth.len()
        )));
    }
    if let Some(s) = &r.sigma {
        if s.len() != r.depth.len() {
            return Err(bad(format!(
                "sigma has {} points and depth {}: one uncertainty per depth",
                s.len(),
                r.depth.len()
            )));
        }
    }
    let (setup, join) = setup(r)?;
    let layout = Layout {
        depth: Column::parse("1"),
        force: Column::parse("2"),
        sigma: r.sigma.as_ref().map(|_| Column::parse("3")),
        depth_unit: DepthUnit::parse("m").map_err(bad)?,
        force_unit: ForceUnit::parse("N").map_err(bad)?,
    };
    let curve = read(&curve_text(r), &layout, "data").map_err(bad)?;
    check_input(&curve, &setup).map_err(failure)?;
    let model = model(join, r.onset_delta, &r.cache)?;
    fit_curve(&curve, &setup, &model).map_err(failure)
}
