//! Axis ranges, tick positions and tick labels.
//!
//! * Linear axes: "nice" steps of 1, 2, 2.5 or 5 times a power of ten, about five labelled
//!   ticks, four or five minor ticks between them. An automatic range is widened outwards to
//!   the neighbouring ticks, so the frame starts and ends on a labelled tick. When the
//!   labels would need more than four digits (|tick| >= 10^4, or all ticks below 10^-2),
//!   a common power of ten is taken out of them and reported in [`Ticks::factor_exponent`]
//!   for the axis label.
//! * Log10 axes: a major tick at each decade labelled `10^k`, minor ticks at 2..9 times each
//!   decade; over more than 8 decades only every n-th decade is labelled and the minor ticks
//!   are dropped. An automatic range is widened outwards to whole decades. A range shorter
//!   than two decades also labels 2 and 5 (or every integer multiple) of each decade.

use crate::Scale;

/// A tick: its position in data units and its label (markup, see `text`), empty for none.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Tick {
    pub(crate) value: f64,
    pub(crate) label: String,
}

/// The ticks of one axis.
#[derive(Clone, Debug, Default)]
pub(crate) struct Ticks {
    /// Long ticks; the labelled ones carry their label.
    pub(crate) major: Vec<Tick>,
    /// Short, unlabelled ticks.
    pub(crate) minor: Vec<f64>,
    /// For linear axes with large or small numbers: the labels are the values divided by
    /// `10^e`, and the axis label must say so.
    pub(crate) factor_exponent: Option<i32>,
}

/// Relative slack used when deciding whether a tick lies inside the range.
const EPS: f64 = 1e-9;

/// The data range of an axis: the user's range where it is usable, otherwise one computed
/// from `data` (finite values, positive ones only on a log axis).
pub(crate) fn resolve_range(
    scale: Scale,
    user: Option<(f64, f64)>,
    data: impl IntoIterator<Item = f64>,
) -> (f64, f64) {
    if let Some((lo, hi)) = user {
        if usable_range(scale, lo, hi) {
            return (lo, hi);
        }
    }
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for v in data {
        if v.is_finite() && (scale == Scale::Linear || v > 0.0) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    match scale {
        Scale::Linear => auto_linear(lo, hi),
        Scale::Log10 => auto_log(lo, hi),
    }
}

/// Whether (`lo`, `hi`) can be drawn on an axis of `scale`.
pub(crate) fn usable_range(scale: Scale, lo: f64, hi: f64) -> bool {
    let positive = scale == Scale::Linear || lo > 0.0;
    lo.is_finite() && hi.is_finite() && lo < hi && positive && {
        // The span must be representable after the transform.
        let (a, b) = (transform(scale, lo), transform(scale, hi));
        a.is_finite() && b.is_finite() && b - a > 0.0 && (b - a).is_finite()
    }
}

/// The coordinate that is linear on the page: the value itself or its log10.
pub(crate) fn transform(scale: Scale, v: f64) -> f64 {
    match scale {
        Scale::Linear => v,
        Scale::Log10 => v.log10(),
    }
}

fn auto_linear(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    let (lo, hi) = if hi - lo <= f64::EPSILON * hi.abs().max(lo.abs()).max(f64::MIN_POSITIVE) {
        // A single value (or none distinguishable): centre it in a unit-sized window.
        let pad = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        (lo - pad, hi + pad)
    } else {
        (lo, hi)
    };
    if !(hi - lo).is_finite() {
        return (lo, hi); // wider than f64 can measure: no ticks, but finite
    }
    // Pad by 2.5 % of the span, except at an end that lies on a major tick (a profile
    // that starts at r = 0 keeps its frame at 0), then widen to the next minor tick.
    let step = nice_step(hi - lo, 5.0);
    let norm = step / 10f64.powf(step.log10().floor());
    let minor = step / if (norm - 2.0).abs() < 1e-6 { 4.0 } else { 5.0 };
    let on_tick = |v: f64| ((v / step) - (v / step).round()).abs() < 1e-6;
    let pad = 0.025 * (hi - lo);
    let a = if on_tick(lo) {
        lo
    } else {
        ((lo - pad) / minor + EPS).floor() * minor
    };
    let b = if on_tick(hi) {
        hi
    } else {
        ((hi + pad) / minor - EPS).ceil() * minor
    };
    if a.is_finite() && b.is_finite() && a < b {
        (a, b)
    } else {
        (lo, hi)
    }
}

fn auto_log(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite() && lo > 0.0) {
        return (1.0, 10.0);
    }
    let a = (lo.log10() + EPS).floor();
    let mut b = (hi.log10() - EPS).ceil();
    if b <= a {
        b = a + 1.0;
    }
    let (lo, hi) = (10f64.powf(a), 10f64.powf(b));
    if lo > 0.0 && hi.is_finite() {
        (lo, hi)
    } else {
        (f64::MIN_POSITIVE, f64::MAX)
    }
}

/// A step of 1, 2, 2.5 or 5 times a power of ten that cuts `span` into about `target` parts.
fn nice_step(span: f64, target: f64) -> f64 {
    let raw = span / target;
    let mag = 10f64.powf(raw.log10().floor());
    let norm = raw / mag;
    let nice = if norm < 1.5 {
        1.0
    } else if norm < 2.25 {
        2.0
    } else if norm < 3.5 {
        2.5
    } else if norm < 7.5 {
        5.0
    } else {
        10.0
    };
    nice * mag
}

/// Ticks for the range (`lo`, `hi`), which must be usable (see [`usable_range`]).
pub(crate) fn ticks(scale: Scale, lo: f64, hi: f64) -> Ticks {
    match scale {
        Scale::Linear => linear_ticks(lo, hi),
        Scale::Log10 => log_ticks(lo, hi),
    }
}

fn linear_ticks(lo: f64, hi: f64) -> Ticks {
    let step = nice_step(hi - lo, 5.0);
    if !(step.is_finite() && step > 0.0) {
        return Ticks::default();
    }
    let tol = EPS * (hi - lo);
    let first = (lo / step).ceil();
    let last = (hi / step).floor();
    let count = last - first + 1.0;
    if !(count.is_finite() && (1.0..=1000.0).contains(&count)) {
        return Ticks::default();
    }
    let mut values: Vec<f64> = Vec::new();
    let mut k = first - 1.0;
    while k <= last + 1.0 {
        let v = k * step;
        if v >= lo - tol && v <= hi + tol {
            values.push(if v.abs() < 1e-12 * step { 0.0 } else { v });
        }
        k += 1.0;
    }
    // Minor ticks: 5 parts of a step of 1 or 5, 4 parts of a step of 2, 5 of 2.5.
    let norm = step / 10f64.powf(step.log10().floor());
    let parts = if (norm - 2.0).abs() < 1e-6 { 4.0 } else { 5.0 };
    let minor_step = step / parts;
    let mut minor = Vec::new();
    let mut m = (lo / minor_step).ceil();
    let m_last = (hi / minor_step).floor();
    if m_last - m <= 5000.0 {
        while m <= m_last {
            let v = m * minor_step;
            if !values.iter().any(|t| (t - v).abs() < 1e-6 * minor_step) {
                minor.push(v);
            }
            m += 1.0;
        }
    }
    // Common power of ten for large or small numbers.
    let max_abs = values.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    let exponent = if max_abs >= 1e4 || (max_abs > 0.0 && max_abs < 1e-2) {
        Some(max_abs.log10().floor() as i32)
    } else {
        None
    };
    let div = exponent.map_or(1.0, |e| 10f64.powi(e));
    let decimals = decimals_for(step / div);
    let major = values
        .into_iter()
        .map(|v| Tick {
            value: v,
            label: format_fixed(v / div, decimals),
        })
        .collect();
    Ticks {
        major,
        minor,
        factor_exponent: exponent,
    }
}

/// Number of decimals that shows a grid of spacing `step` exactly (for 1, 2, 2.5, 5 × 10^k).
fn decimals_for(step: f64) -> usize {
    let mut d = 0usize;
    while d < 12 {
        let scaled = step * 10f64.powi(d as i32);
        if (scaled - scaled.round()).abs() < 1e-6 * scaled.max(1.0) {
            return d;
        }
        d += 1;
    }
    d
}

/// `v` with `decimals` decimals and a typographic minus sign; never `-0`.
pub(crate) fn format_fixed(v: f64, decimals: usize) -> String {
    let s = format!("{:.*}", decimals, v);
    let is_zero = s
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.');
    if is_zero {
        return s.trim_start_matches('-').to_owned();
    }
    match s.strip_prefix('-') {
        Some(rest) => format!("\u{2212}{rest}"),
        None => s,
    }
}

/// The label `10^{k}` (with a typographic minus).
fn decade_label(k: i32) -> String {
    format!("10^{{{}}}", format_fixed(f64::from(k), 0))
}

fn log_ticks(lo: f64, hi: f64) -> Ticks {
    let (a, b) = (lo.log10(), hi.log10());
    let k_first = (a - EPS).ceil();
    let k_last = (b + EPS).floor();
    let span = b - a;
    let mut out = Ticks::default();
    if !(k_first.is_finite() && k_last.is_finite()) || k_last - k_first > 700.0 {
        return out;
    }
    let decades = (k_last - k_first) as i64 + 1;
    let in_range =
        |v: f64| v.log10() >= a - EPS * span.max(1.0) && v.log10() <= b + EPS * span.max(1.0);

    if span >= 2.0 - 1e-9 || decades >= 3 {
        // Decade ticks; label every `stride`-th decade when there are many.
        let stride = ((decades as f64) / 8.0).ceil().max(1.0) as i64;
        let mut k = k_first as i64;
        while k <= k_last as i64 {
            let v = 10f64.powi(k as i32);
            let label = if k.rem_euclid(stride) == 0 {
                decade_label(k as i32)
            } else {
                String::new()
            };
            out.major.push(Tick { value: v, label });
            k += 1;
        }
        if decades <= 9 {
            for k in (k_first as i64 - 1)..=(k_last as i64) {
                for m in 2..=9 {
                    let v = f64::from(m) * 10f64.powi(k as i32);
                    if in_range(v) {
                        out.minor.push(v);
                    }
                }
            }
        }
        return out;
    }

    // Less than two decades: label the decades and 2 and 5 of each, or every multiple.
    let labelled: &[u32] = if span > 0.6 {
        &[1, 2, 5]
    } else {
        &[1, 2, 3, 4, 5, 6, 7, 8, 9]
    };
    let k0 = (a - EPS).floor() as i32;
    let k1 = (b + EPS).ceil() as i32;
    for k in k0..=k1 {
        for m in 1..=9u32 {
            let v = f64::from(m) * 10f64.powi(k);
            if !in_range(v) {
                continue;
            }
            if labelled.contains(&m) {
                out.major.push(Tick {
                    value: v,
                    label: plain_number(v),
                });
            } else {
                out.minor.push(v);
            }
        }
    }
    if span <= 0.6 && out.major.len() < 2 {
        // Within a single short stretch of a decade: fall back to linear ticks.
        let lin = linear_ticks(lo, hi);
        out.major = lin.major;
        out.minor = lin.minor;
        if let Some(e) = lin.factor_exponent {
            // Keep the labels self-contained on a log axis.
            for t in &mut out.major {
                t.label = format!("{}×10^{{{}}}", t.label, format_fixed(f64::from(e), 0));
            }
        }
    }
    out
}

/// A positive number as a short label: `0.02`, `5`, `200`, or `2×10^{5}` when long.
fn plain_number(v: f64) -> String {
    let e = v.log10().floor() as i32;
    if (-3..=4).contains(&e) {
        let decimals = if e < 0 { (-e) as usize } else { 0 };
        format_fixed(v, decimals)
    } else {
        let m = v / 10f64.powi(e);
        format!(
            "{}×10^{{{}}}",
            format_fixed(m, 0),
            format_fixed(f64::from(e), 0)
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn values(t: &Ticks) -> Vec<f64> {
        t.major.iter().map(|t| t.value).collect()
    }

    #[test]
    fn log_axis_over_four_decades_has_a_labelled_tick_at_each_decade() {
        let t = ticks(Scale::Log10, 1.0, 1e4);
        let v = values(&t);
        assert_eq!(v.len(), 5);
        for (k, x) in v.iter().enumerate() {
            let want = 10f64.powi(k as i32);
            assert!((x / want - 1.0).abs() < 1e-12, "{x} != {want}");
        }
        let labels: Vec<&str> = t.major.iter().map(|t| t.label.as_str()).collect();
        assert_eq!(labels, ["10^{0}", "10^{1}", "10^{2}", "10^{3}", "10^{4}"]);
        // 2..9 in each of the four decades.
        assert_eq!(t.minor.len(), 4 * 8);
    }

    #[test]
    fn log_axis_over_many_decades_thins_its_labels() {
        let t = ticks(Scale::Log10, 1e-10, 1e10);
        assert_eq!(t.major.len(), 21);
        let labelled = t.major.iter().filter(|t| !t.label.is_empty()).count();
        assert!((5..=11).contains(&labelled), "{labelled} labels");
        assert!(t.major.iter().any(|t| t.label == "10^{0}"));
        assert!(t.major.iter().any(|t| t.label == "10^{\u{2212}9}"));
        assert!(t.minor.is_empty());
    }

    #[test]
    fn short_log_axis_labels_intermediate_values() {
        let t = ticks(Scale::Log10, 1.0, 10.0);
        let labels: Vec<&str> = t.major.iter().map(|t| t.label.as_str()).collect();
        assert_eq!(labels, ["1", "2", "5", "10"]);
        let t = ticks(Scale::Log10, 2.0, 3.0);
        assert!(t.major.len() >= 2, "{:?}", t.major);
    }

    #[test]
    fn linear_ticks_are_nice_and_cover_the_range() {
        let t = ticks(Scale::Linear, 0.0, 1.0);
        let labels: Vec<&str> = t.major.iter().map(|t| t.label.as_str()).collect();
        assert_eq!(labels, ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
        let t = ticks(Scale::Linear, -3.0, 3.0);
        assert!(t.major.iter().any(|t| t.label == "0"));
        assert!(t.major.iter().any(|t| t.label == "\u{2212}2"));
        assert!(t.major.iter().all(|t| !t.label.starts_with('-')));
    }

    #[test]
    fn large_linear_values_take_out_a_power_of_ten() {
        let t = ticks(Scale::Linear, 0.0, 3e-6);
        assert_eq!(t.factor_exponent, Some(-6));
        assert!(t.major.iter().any(|t| t.label == "1.0" || t.label == "1"));
        let t = ticks(Scale::Linear, 0.0, 5e4);
        assert_eq!(t.factor_exponent, Some(4));
    }

    #[test]
    fn automatic_ranges_widen_to_ticks_and_decades() {
        // Padded and widened to minor ticks (step 0.5, minor 0.1), kept at a major tick.
        let (lo, hi) = resolve_range(Scale::Linear, None, [0.1, 3.15]);
        assert!(
            (lo - 0.0).abs() < 1e-12 && (hi - 3.3).abs() < 1e-12,
            "({lo}, {hi})"
        );
        let (lo, hi) = resolve_range(Scale::Linear, None, [0.0, 2e-6]);
        assert_eq!((lo, hi), (0.0, 2e-6));
        let (lo, hi) = resolve_range(Scale::Linear, None, [-4.2, 0.2]);
        assert!(
            (lo + 4.4).abs() < 1e-12 && (hi - 0.4).abs() < 1e-12,
            "({lo}, {hi})"
        );
        let (lo, hi) = resolve_range(Scale::Log10, None, [2.0, 150.0, -1.0, f64::NAN]);
        assert!((lo - 1.0).abs() < 1e-12 && (hi - 1000.0).abs() < 1e-9);
        // Nothing usable: a default window, never NaN.
        assert_eq!(resolve_range(Scale::Log10, None, [-1.0, 0.0]), (1.0, 10.0));
        assert_eq!(resolve_range(Scale::Linear, None, [f64::NAN]), (0.0, 1.0));
        let (lo, hi) = resolve_range(Scale::Linear, None, [2.0, 2.0]);
        assert!(lo < 2.0 && hi > 2.0);
        // An unusable user range falls back to the data.
        assert_eq!(
            resolve_range(Scale::Log10, Some((0.0, 10.0)), [1.0, 10.0]),
            (1.0, 10.0)
        );
        assert_eq!(
            resolve_range(Scale::Linear, Some((0.5, 2.0)), [1.0, 10.0]),
            (0.5, 2.0)
        );
    }

    #[test]
    fn extreme_ranges_give_finite_ticks() {
        for (s, lo, hi) in [
            (Scale::Linear, -f64::MAX, f64::MAX),
            (Scale::Linear, 1.0, 1.0 + 1e-12),
            (Scale::Log10, f64::MIN_POSITIVE, f64::MAX),
            (Scale::Log10, 1.0, 1.0 + 1e-12),
        ] {
            let t = ticks(s, lo, hi);
            assert!(t.major.iter().all(|t| t.value.is_finite()));
            assert!(t.minor.iter().all(|v| v.is_finite()));
        }
    }
}
