//! The values of a depth (or force) argument: one value (`0.01`), a list (`0.01,0.02`) or
//! a range (`start:stop:count`), parsed by [`Values`]'s `FromStr` as clap's value parser.

use anyhow::{bail, Result};
use std::str::FromStr;

/// Most values one argument may ask for (a list or a range).
pub const MAX_COUNT: usize = 100_000;

/// One value, a list or a range, every value finite and > 0.
#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    /// `v` or `v1,v2,...`, in the order given.
    List(Vec<f64>),
    /// `start:stop:count`, `0 < start < stop`, `2 <= count <= MAX_COUNT`.
    Range { start: f64, stop: f64, count: usize },
}

/// What the argument accepts, for the error messages.
const FORMS: &str = "one value, a list v1,v2,... or a range start:stop:count";

impl FromStr for Values {
    type Err = String;

    /// The error is one line that quotes the offending part; clap prefixes it with the
    /// whole value and the option's name.
    fn from_str(s: &str) -> Result<Self, String> {
        let s = s.trim();
        if s.is_empty() {
            return Err(format!("empty: give {FORMS}"));
        }
        if s.contains(':') {
            return parse_range(s);
        }
        let mut out = vec![];
        for part in s.split(',') {
            out.push(number(part)?);
        }
        if out.len() > MAX_COUNT {
            return Err(format!(
                "{} values are more than the {MAX_COUNT} accepted",
                out.len()
            ));
        }
        Ok(Values::List(out))
    }
}

/// A finite number > 0.
fn number(part: &str) -> Result<f64, String> {
    let p = part.trim();
    if p.is_empty() {
        return Err(format!("an empty entry: give {FORMS}, e.g. 1,2,4"));
    }
    let v: f64 = p
        .parse()
        .map_err(|_| format!("{p:?} is not a number (give {FORMS})"))?;
    if !(v.is_finite() && v > 0.0) {
        return Err(format!(
            "{v} is out of range: it must be a finite number > 0"
        ));
    }
    Ok(v)
}

fn parse_range(s: &str) -> Result<Values, String> {
    let parts: Vec<&str> = s.split(':').collect();
    if parts.len() != 3 {
        return Err(format!(
            "{s:?} is malformed: a range is start:stop:count, e.g. 0.05:50:200"
        ));
    }
    let start = number(parts[0]).map_err(|e| format!("start: {e}"))?;
    let stop = number(parts[1]).map_err(|e| format!("stop: {e}"))?;
    let c = parts[2].trim();
    let count: usize = c
        .parse()
        .map_err(|_| format!("count {c:?} is not a whole number"))?;
    if start >= stop {
        return Err(format!("start {start} must be less than stop {stop}"));
    }
    if !(2..=MAX_COUNT).contains(&count) {
        return Err(format!("count {count} is out of range [2, {MAX_COUNT}]"));
    }
    Ok(Values::Range { start, stop, count })
}

impl Values {
    /// The values: a list as given; a range spaced linearly, or geometrically with
    /// `geometric` (its start exact). The ratio stop/start overflows for ranges such as
    /// 1e-300:1e300:3; those are spaced in the logarithm instead.
    pub fn values(&self, geometric: bool) -> Vec<f64> {
        match *self {
            Values::List(ref v) => v.clone(),
            Values::Range { start, stop, count } => {
                let ratio = stop / start;
                (0..count)
                    .map(|i| {
                        let u = i as f64 / (count - 1) as f64;
                        if !geometric {
                            start + (stop - start) * u
                        } else if ratio.is_finite() {
                            start * ratio.powf(u)
                        } else if i == 0 {
                            start
                        } else {
                            (start.ln() + u * (stop.ln() - start.ln())).exp()
                        }
                    })
                    .collect()
            }
        }
    }

    /// [`Values::values`], refusing `geometric` for a list (where it would do nothing);
    /// `name` is the option, for the message.
    pub fn spaced(&self, geometric: bool, name: &str) -> Result<Vec<f64>> {
        if geometric && matches!(self, Values::List(_)) {
            bail!("--log spaces a range start:stop:count; {name} is a list of values here");
        }
        Ok(self.values(geometric))
    }
}

/// clap's value parser for a number that must be finite and > 0.
pub fn positive_number(s: &str) -> Result<f64, String> {
    let p = s.trim();
    let v: f64 = p.parse().map_err(|_| format!("{p:?} is not a number"))?;
    if !(v.is_finite() && v > 0.0) {
        return Err(format!(
            "{v} is out of range: it must be a finite number > 0"
        ));
    }
    Ok(v)
}

/// clap's value parser for Poisson's ratio ν, in (-1, 0.5).
pub fn poisson_ratio(s: &str) -> Result<f64, String> {
    let p = s.trim();
    let v: f64 = p.parse().map_err(|_| format!("{p:?} is not a number"))?;
    if !(v > -1.0 && v < 0.5) {
        return Err(format!(
            "{v} is out of range: Poisson's ratio must lie in (-1, 0.5)"
        ));
    }
    Ok(v)
}

/// `v` must be finite and > 0; `what` names it in the message.
pub fn positive(v: f64, what: &str) -> Result<f64> {
    if !(v.is_finite() && v > 0.0) {
        bail!("{what} = {v} is out of range: it must be a finite number > 0");
    }
    Ok(v)
}

/// The depth arguments shared by `axisym` and `ft`: `--delta` (one value, a list or a
/// range) or its older spelling `--sweep`, and `--log`. `--delta` and `--sweep` form an
/// argument group: at most one is given.
#[derive(clap::Args, Debug)]
pub struct DepthArgs {
    /// Depth(s) Δ = δR/ℓ_p² (dimensionless): one value 4, a list 1,2,4 or a range
    /// start:stop:count (several are solved by continuation, in the order given).
    #[arg(
        long,
        group = "depths",
        value_name = "Δ|Δ,Δ,...|START:STOP:COUNT",
        allow_hyphen_values = true
    )]
    pub delta: Option<Values>,
    /// The same as --delta (kept for scripts that sweep a range).
    #[arg(
        long,
        group = "depths",
        value_name = "START:STOP:COUNT",
        allow_hyphen_values = true
    )]
    pub sweep: Option<Values>,
    /// Space a range geometrically instead of linearly.
    #[arg(long)]
    pub log: bool,
}

impl DepthArgs {
    /// The depths asked for, or `None` when neither `--delta` nor `--sweep` was given.
    pub fn depths(&self) -> Result<Option<Vec<f64>>> {
        match (&self.delta, &self.sweep) {
            (Some(d), _) => Ok(Some(d.spaced(self.log, "--delta")?)),
            (None, Some(s)) => Ok(Some(s.spaced(self.log, "--sweep")?)),
            (None, None) => Ok(None),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(s: &str) -> Result<Vec<f64>, String> {
        s.parse::<Values>().map(|v| v.values(false))
    }

    #[test]
    fn ranges_lists_and_single_values() {
        assert_eq!(parse("1:3:3"), Ok(vec![1.0, 2.0, 3.0]));
        let g = "1:100:3".parse::<Values>().expect("valid").values(true);
        assert_eq!(g.len(), 3);
        assert!((g[1] - 10.0).abs() < 1e-12 && g[0] == 1.0 && (g[2] - 100.0).abs() < 1e-12);
        assert_eq!(parse("1, 2,4"), Ok(vec![1.0, 2.0, 4.0]));
        assert_eq!(parse("0.01"), Ok(vec![0.01]));
        assert_eq!(parse(" 2e-3 "), Ok(vec![2e-3]));
        for bad in [
            "1:2", "a:2:3", "2:1:5", "0:1:5", "1:2:1", "1:2:x", "1:inf:3", "1:1:3", "1,,2", "-1",
            "nan", "0", "", ",", "1:2:3:4", "inf", "-inf", "1e400", "1:2:-3", "1:2:1e9",
        ] {
            let e = parse(bad).expect_err(bad);
            assert_eq!(e.lines().count(), 1, "{bad}: {e}");
        }
    }

    #[test]
    fn messages_name_the_offending_part() {
        let e = parse("1:2:x").expect_err("count");
        assert!(e.contains("\"x\""), "{e}");
        let e = parse("nan").expect_err("nan");
        assert!(e.contains("NaN"), "{e}");
        let e = parse("5:1:10").expect_err("order");
        assert!(e.contains("start 5") && e.contains("stop 1"), "{e}");
        let e = parse("1,abc").expect_err("word");
        assert!(e.contains("\"abc\""), "{e}");
    }

    /// Found by the property test (`bad_input`): the ratio of 1e-300:1e300 overflowed, and
    /// geometric spacing gave inf.
    #[test]
    fn geometric_spacing_of_a_range_over_600_decades_stays_finite() {
        let v: Values = "1e-300:1e300:3".parse().expect("valid");
        let xs = v.values(true);
        assert_eq!(xs[0], 1e-300);
        assert!(
            (xs[1] - 1.0).abs() < 1e-9 && (xs[2] / 1e300 - 1.0).abs() < 1e-9,
            "{xs:?}"
        );
    }

    #[test]
    fn log_spacing_is_for_ranges() {
        let list: Values = "1,2".parse().expect("valid");
        assert!(list.spaced(true, "--delta").is_err());
        assert_eq!(
            list.spaced(false, "--delta").expect("valid"),
            vec![1.0, 2.0]
        );
    }
}
