//! Parsing of depth lists (`1,2,4`) and ranges (`start:stop:count`).

use anyhow::{bail, Context, Result};

/// Comma-separated finite positive numbers.
pub fn list(s: &str, what: &str) -> Result<Vec<f64>> {
    let mut out = vec![];
    for part in s.split(',') {
        let v: f64 = part
            .trim()
            .parse()
            .with_context(|| format!("{what} {part:?} is not a number (expected e.g. 1,2,4)"))?;
        positive(v, what)?;
        out.push(v);
    }
    Ok(out)
}

/// `v` must be finite and > 0.
pub fn positive(v: f64, what: &str) -> Result<f64> {
    if !(v.is_finite() && v > 0.0) {
        bail!("{what} = {v} is out of range: it must be a finite number > 0");
    }
    Ok(v)
}

/// `start:stop:count`, `0 < start < stop`, `count ≥ 2`; points spaced linearly, or
/// geometrically with `geometric`.
pub fn range(s: &str, what: &str, geometric: bool) -> Result<Vec<f64>> {
    let parts: Vec<&str> = s.split(':').collect();
    if parts.len() != 3 {
        bail!("{what} {s:?} is malformed: expected start:stop:count, e.g. 0.05:50:200");
    }
    let num = |p: &str, name: &str| -> Result<f64> {
        p.trim()
            .parse::<f64>()
            .with_context(|| format!("{what} {s:?}: {name} {p:?} is not a number"))
    };
    let a = positive(num(parts[0], "start")?, &format!("{what} start"))?;
    let b = positive(num(parts[1], "stop")?, &format!("{what} stop"))?;
    let n: usize = parts[2]
        .trim()
        .parse()
        .with_context(|| format!("{what} {s:?}: count {:?} is not a whole number", parts[2]))?;
    if !(a < b) {
        bail!("{what} {s:?}: start {a} must be less than stop {b}");
    }
    if !(2..=100_000).contains(&n) {
        bail!("{what} {s:?}: count {n} is out of range [2, 100000]");
    }
    Ok((0..n)
        .map(|i| {
            let u = i as f64 / (n - 1) as f64;
            if geometric {
                a * (b / a).powf(u)
            } else {
                a + (b - a) * u
            }
        })
        .collect())
}

/// The depth arguments shared by `axisym` and `ft`: `--delta LIST` or `--sweep A:B:N [--log]`.
#[derive(clap::Args, Debug)]
pub struct DepthArgs {
    /// Depth(s) Δ = δR/ℓ_p², comma-separated (several are solved by continuation).
    #[arg(long, value_name = "Δ[,Δ...]", allow_hyphen_values = true)]
    pub delta: Option<String>,
    /// A sweep of depths start:stop:count (linear spacing; see --log).
    #[arg(long, value_name = "START:STOP:COUNT", allow_hyphen_values = true)]
    pub sweep: Option<String>,
    /// Space the sweep geometrically.
    #[arg(long)]
    pub log: bool,
}

impl DepthArgs {
    /// The depths asked for, or `None` when neither `--delta` nor `--sweep` was given.
    pub fn depths(&self) -> Result<Option<Vec<f64>>> {
        match (&self.delta, &self.sweep) {
            (Some(_), Some(_)) => bail!("give --delta or --sweep, not both"),
            (Some(d), None) => Ok(Some(list(d, "--delta")?)),
            (None, Some(s)) => Ok(Some(range(s, "--sweep", self.log)?)),
            (None, None) => Ok(None),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_and_lists() {
        let r = range("1:3:3", "--sweep", false).expect("valid");
        assert_eq!(r, vec![1.0, 2.0, 3.0]);
        let g = range("1:100:3", "--sweep", true).expect("valid");
        assert!((g[1] - 10.0).abs() < 1e-12);
        for bad in [
            "1:2", "a:2:3", "2:1:5", "0:1:5", "1:2:1", "1:2:x", "1:inf:3",
        ] {
            assert!(range(bad, "--sweep", false).is_err(), "{bad}");
        }
        assert_eq!(
            list("1, 2,4", "--delta").expect("valid"),
            vec![1.0, 2.0, 4.0]
        );
        for bad in ["1,,2", "-1", "nan", "0"] {
            assert!(list(bad, "--delta").is_err(), "{bad}");
        }
    }
}
