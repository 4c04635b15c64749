//! What the paper measured on its simulations (Vella et al. 2015, "Numerical experiments",
//! figs. 2–4), measured on a state of ours.
//!
//! On every ring `k` of the mesh (a circle about the pole, reference cylindrical radius
//! `r_k`):
//! * the normal deflection `ζ_i = (x_i − X_i^infl)·N_i`, measured from the uniformly inflated
//!   sphere `X^infl` (membrane inflation `(1 + ε)X`, `ε = pR(1−ν)/(2Et)`) along the reference
//!   normal `N_i` (shallow region: `ζ` is the paper's vertical deflection to `O(r²/R²)`);
//! * its azimuthal spectrum, mean `ζ̄(r)` and envelope `A(r)` ([`crate::spectrum`]);
//! * the azimuthal average of the hoop stress resultant `σ̄_θθ(r)` (area-weighted over the
//!   faces whose centroid lies between the ring and the next one).
//!
//! Definitions of the wrinkled zone `L_I < r < L_O` (both reported):
//! * **envelope**: the band about the ring of the largest envelope where `A(r) ≥ 0.1 max A`
//!   (the crossings of that level next to it on either side, linear interpolation between
//!   rings; a far ring above the level that this band does not reach, such as the ~0.1 max A
//!   that coarse rings near a hemisphere's clamped edge carry at τ = 177, is not wrinkle);
//! * **hoop stress**: where `σ̄_θθ(r) < 0` (the first and last zero crossings); the tension
//!   field theory's wrinkled annulus is where the hoop stress has collapsed
//!   (`σ_θθ = 0` to leading order, slightly compressive at finite bendability). The widest
//!   compressive band between the first ring and the last band inside a held edge
//!   ([`hoop_zone`]): the point load's discrete near field is compressive over a few
//!   elements (measured on the 50 µm pole fan of the τ = 26.2 hemisphere at Δ = 21:
//!   σ̄_θθ = −85, −71, −35, −9 pR on the pole band and first three rings, to r = 3 h_min,
//!   then +17 pR), which the first crossing took for L_I = 0.
//!
//! Cross-sections (fig. 4): `ζ(r)/δ` along the meridian through the crest (largest `ζ − ζ̄`)
//! and the trough (smallest) of the ring with the largest envelope, interpolated linearly in
//! the azimuth on every ring. Energies: stretching (membrane) and bending apart, and the gas
//! work `p (V_infl − V)`.

use crate::model::ShellModel;
use crate::output::face_stresses;
use crate::spectrum::{dominant_m, ring_spectra, RingSpectrum};
use crate::stability::M_MAX;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Level of the envelope, relative to its maximum, that bounds the wrinkled zone.
pub const ENVELOPE_LEVEL: f64 = 0.1;

/// Scalar measurements of one state, SI units.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Measures {
    /// dominant azimuthal number of ζ (None: axisymmetric to round-off)
    pub m: Option<usize>,
    /// fraction of the non-axisymmetric power in `m`
    pub m_fraction: f64,
    /// largest envelope A \[m\]
    pub amplitude: f64,
    /// radius of the largest envelope \[m\]
    pub amplitude_radius: f64,
    /// wrinkled zone from the envelope: (L_I, L_O) \[m\]
    pub zone_envelope: Option<(f64, f64)>,
    /// compressive zone of the averaged hoop stress: (L_I, L_O) \[m\]
    pub zone_hoop: Option<(f64, f64)>,
    /// stretching (membrane) energy \[J\]
    pub stretching: f64,
    /// bending energy \[J\]
    pub bending: f64,
    /// gas work p (V_infl − V) \[J\]
    pub gas: f64,
}

/// Per-ring profile of a state.
#[derive(Clone, Debug, PartialEq)]
pub struct RingProfile {
    /// reference cylindrical radius \[m\]
    pub r: f64,
    /// azimuthal mean of ζ \[m\]
    pub mean: f64,
    /// envelope A \[m\]
    pub envelope: f64,
    /// ζ on the crest meridian \[m\]
    pub crest: f64,
    /// ζ on the trough meridian \[m\]
    pub trough: f64,
    /// averaged hoop stress resultant \[N/m\]
    pub hoop: f64,
    /// amplitudes a_m of ζ, m = 0, 1, … (resolved on the ring)
    pub spectrum: Vec<f64>,
}

/// Normal deflection from the uniformly inflated sphere (see the module doc).
pub fn deflection(model: &ShellModel, x: &[f64], inflation_strain: f64, lift: f64) -> Vec<f64> {
    model
        .mesh
        .nodes
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
            let n = [p[0] / r, p[1] / r, p[2] / r];
            let u: [f64; 3] = std::array::from_fn(|c| {
                x[3 * i + c] - (1.0 + inflation_strain) * p[c] - if c == 2 { lift } else { 0.0 }
            });
            u[0] * n[0] + u[1] * n[1] + u[2] * n[2]
        })
        .collect()
}

/// Value of the nodal field `w` on ring `ring` at azimuth `phi` (linear in φ).
fn at_azimuth(model: &ShellModel, ring: &[usize], w: &[f64], phi: f64) -> f64 {
    let mut pts: Vec<(f64, f64)> = ring
        .iter()
        .map(|&i| {
            let p = model.mesh.nodes[i];
            (p[1].atan2(p[0]), w[i])
        })
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let n = pts.len();
    if n == 1 {
        return pts[0].1;
    }
    let wrap = |a: f64| (a + PI).rem_euclid(2.0 * PI) - PI;
    let phi = wrap(phi);
    for j in 0..n {
        let (a, b) = (pts[j], pts[(j + 1) % n]);
        let span = (b.0 - a.0).rem_euclid(2.0 * PI);
        let off = (phi - a.0).rem_euclid(2.0 * PI);
        if off <= span {
            let t = if span > 0.0 { off / span } else { 0.0 };
            return a.1 + t * (b.1 - a.1);
        }
    }
    pts[0].1
}

/// First and last crossing of `f(r) = level` from below-to-above (and back), by linear
/// interpolation on the samples `(r, f)`; `None` if `f` never reaches the level.
fn zone(samples: &[(f64, f64)], inside: impl Fn(f64) -> f64) -> Option<(f64, f64)> {
    // inside(v) > 0 marks the zone
    let g: Vec<(f64, f64)> = samples.iter().map(|&(r, v)| (r, inside(v))).collect();
    let first = g.iter().position(|p| p.1 > 0.0)?;
    let last = g.iter().rposition(|p| p.1 > 0.0)?;
    let cross = |a: (f64, f64), b: (f64, f64)| a.0 + a.1 * (b.0 - a.0) / (a.1 - b.1);
    let lo = if first > 0 {
        cross(g[first - 1], g[first])
    } else {
        g[first].0
    };
    let hi = if last + 1 < g.len() {
        cross(g[last], g[last + 1])
    } else {
        g[last].0
    };
    Some((lo, hi))
}

/// As [`zone`], the run of consecutive samples about `k` (which must be inside) only.
fn zone_about(samples: &[(f64, f64)], inside: impl Fn(f64) -> f64, k: usize) -> Option<(f64, f64)> {
    let ok = |i: usize| inside(samples[i].1) > 0.0;
    if k >= samples.len() || !ok(k) {
        return None;
    }
    let first = (0..=k).rev().take_while(|&i| ok(i)).last().unwrap_or(k);
    let last = (k..samples.len())
        .take_while(|&i| ok(i))
        .last()
        .unwrap_or(k);
    let lo = first.saturating_sub(1);
    let hi = (last + 1).min(samples.len() - 1);
    zone(&samples[lo..=hi], inside)
}

/// The wrinkled zone `(L_I, L_O)` by the envelope (module doc) of the samples `(r, A(r))`
/// ordered by r; None without a positive envelope.
pub fn envelope_zone(env: &[(f64, f64)]) -> Option<(f64, f64)> {
    let (k, top) = env
        .iter()
        .enumerate()
        .fold((0, 0.0), |b, (i, p)| if p.1 > b.1 { (i, p.1) } else { b });
    if top > 0.0 {
        zone_about(env, |v| v - ENVELOPE_LEVEL * top, k)
    } else {
        None
    }
}

/// The compressive zone `(L_I, L_O)` of the averaged hoop stress (module doc) from the
/// profile's samples `(r, σ̄_θθ)` ordered by r, the pole's first and the edge band's last:
/// the widest band of consecutive compressive samples (crossings interpolated), the pole
/// and the edge band left out (the pole fan has no hoop direction, a held edge's band is
/// the clamp's); None where the hoop stress is nowhere compressive.
pub fn hoop_zone(profile: &[(f64, f64)]) -> Option<(f64, f64)> {
    let inner = profile.get(1..profile.len().saturating_sub(1))?;
    // the widest run of compressive samples
    let mut best: Option<(usize, f64)> = None;
    let mut i = 0;
    while i < inner.len() {
        if inner[i].1 >= 0.0 {
            i += 1;
            continue;
        }
        let start = i;
        while i < inner.len() && inner[i].1 < 0.0 {
            i += 1;
        }
        let width = inner[i - 1].0 - inner[start].0;
        if best.is_none_or(|b| width > b.1) {
            best = Some((start, width));
        }
    }
    zone_about(inner, |v| -v, best?.0)
}

/// Measurements and per-ring profile of state `x`; `inflated_volume` is the volume after
/// inflation, `inflation_strain` and `lift` describe the uniformly inflated reference (the
/// lift is the rigid translation of a whole sphere resting on its south pole).
pub fn measure(
    model: &ShellModel,
    x: &[f64],
    inflation_strain: f64,
    lift: f64,
    inflated_volume: f64,
) -> (Measures, Vec<RingProfile>) {
    let w = deflection(model, x, inflation_strain, lift);
    let spectra: Vec<RingSpectrum> = ring_spectra(&model.mesh, &w, M_MAX);
    let (m, frac) = dominant_m(&spectra)
        .map(|(m, f)| (Some(m), f))
        .unwrap_or((None, 0.0));
    // averaged hoop stress per ring band
    let nr = model.mesh.rings.len();
    let ring_s = &model.mesh.ring_s;
    let mut band = vec![(0.0, 0.0); nr];
    let (mut wm, mut wb) = (0.0, 0.0);
    for f in 0..model.mesh.tris.len() {
        let (a, b, _) = model.face_terms(x, f);
        wm += a;
        wb += b;
        let t = model.mesh.tris[f];
        let c: [f64; 3] = std::array::from_fn(|k| {
            (model.mesh.nodes[t[0]][k] + model.mesh.nodes[t[1]][k] + model.mesh.nodes[t[2]][k])
                / 3.0
        });
        let rr = (c[0] * c[0] + c[1] * c[1] + c[2] * c[2]).sqrt();
        let s = model.mesh.radius * (c[2] / rr).clamp(-1.0, 1.0).acos();
        let k = ring_s
            .partition_point(|&v| v <= s)
            .saturating_sub(1)
            .min(nr - 1);
        let area = model.refs[f].area;
        let (_, stt) = face_stresses(model, x, f);
        band[k].0 += area * stt;
        band[k].1 += area;
    }
    let (mut top, mut top_k) = (0.0, None);
    for (i, sp) in spectra.iter().enumerate() {
        if sp.envelope > top {
            top = sp.envelope;
            top_k = Some(i);
        }
    }
    let (crest_phi, trough_phi) = top_k
        .map(|i| (spectra[i].crest_azimuth, spectra[i].trough_azimuth))
        .unwrap_or((0.0, PI));
    let mut profile = Vec::new();
    // the pole
    let pole = model.mesh.rings[0][0];
    profile.push(RingProfile {
        r: 0.0,
        mean: w[pole],
        envelope: 0.0,
        crest: w[pole],
        trough: w[pole],
        hoop: if band[0].1 > 0.0 {
            band[0].0 / band[0].1
        } else {
            0.0
        },
        spectrum: vec![w[pole].abs()],
    });
    for sp in &spectra {
        let ring = &model.mesh.rings[sp.ring];
        let b = band[sp.ring];
        profile.push(RingProfile {
            r: sp.r,
            mean: sp.mean,
            envelope: sp.envelope,
            crest: at_azimuth(model, ring, &w, crest_phi),
            trough: at_azimuth(model, ring, &w, trough_phi),
            hoop: if b.1 > 0.0 { b.0 / b.1 } else { 0.0 },
            spectrum: sp.amplitude.clone(),
        });
    }
    let env: Vec<(f64, f64)> = profile.iter().map(|p| (p.r, p.envelope)).collect();
    let zone_envelope = envelope_zone(&env);
    let hoop: Vec<(f64, f64)> = profile.iter().map(|p| (p.r, p.hoop)).collect();
    let zone_hoop = hoop_zone(&hoop);
    let measures = Measures {
        m,
        m_fraction: frac,
        amplitude: top,
        amplitude_radius: top_k.map(|i| spectra[i].r).unwrap_or(0.0),
        zone_envelope,
        zone_hoop,
        stretching: wm,
        bending: wb,
        gas: model.pressure * (inflated_volume - model.volume(x)),
    };
    (measures, profile)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn zone_ends_are_interpolated_crossings() {
        // f = 1 − (r − 2)²: above 0.75 on (1.5, 2.5)
        let s: Vec<(f64, f64)> = (0..=40)
            .map(|i| {
                let r = i as f64 * 0.1;
                (r, 1.0 - (r - 2.0).powi(2))
            })
            .collect();
        let (a, b) = zone(&s, |v| v - 0.75).expect("zone");
        // exact up to the chord error of the parabola between samples (≤ h²/8 · 2 / slope)
        assert!((a - 1.5).abs() < 5e-3 && (b - 2.5).abs() < 5e-3, "{a} {b}");
        assert!(zone(&s, |v| v - 2.0).is_none());
    }

    /// The pole's and the edge band's samples do not open or close the hoop zone.
    #[test]
    fn hoop_zone_leaves_out_the_pole_and_the_edge() {
        // σ̄ = 2 − r (compressive beyond r = 2, to the edge band) and a compressive pole
        let mut s: Vec<(f64, f64)> = (1..=30)
            .map(|i| (i as f64 * 0.1, 2.0 - i as f64 * 0.1))
            .collect();
        s.insert(0, (0.0, -80.0));
        let (a, b) = hoop_zone(&s).expect("zone");
        assert!((a - 2.0).abs() < 1e-9 && (b - 2.9).abs() < 1e-9, "{a} {b}");
        // a tensile annulus inside compression, the pole sample compressive
        let t: Vec<(f64, f64)> = (0..=20)
            .map(|i| {
                let r = i as f64 * 0.1;
                (r, if i == 0 { -80.0 } else { (r - 0.5) * (r - 1.5) })
            })
            .collect();
        let (a, b) = hoop_zone(&t).expect("zone");
        assert!((a - 0.5).abs() < 1e-3 && (b - 1.5).abs() < 1e-3, "{a} {b}");
        // a narrow compressive near field at the first rings and the wide zone beyond
        let mut u = t.clone();
        u[1].1 = -70.0;
        u[2].1 = -30.0;
        let (a, b) = hoop_zone(&u).expect("zone");
        assert!((a - 0.5).abs() < 1e-3 && (b - 1.5).abs() < 1e-3, "{a} {b}");
        assert_eq!(hoop_zone(&s[..2]), None);
    }

    #[test]
    fn envelope_zone_is_the_band_about_its_maximum() {
        // a band 1 − (r − 2)² on (1, 3) and a far bump of 0.3 at r = 3.5: above 0.25 the band
        // is (1.134, 2.866); the bump, separate from it, belongs to it only in `zone`
        let s: Vec<(f64, f64)> = (0..=40)
            .map(|i| {
                let r = i as f64 * 0.1;
                let band = (1.0 - (r - 2.0).powi(2)).max(0.0);
                (r, band + 0.3 * (-((r - 3.5) / 0.1).powi(2)).exp())
            })
            .collect();
        let lvl = |v: f64| v - 0.25;
        let (a, b) = zone_about(&s, lvl, 20).expect("zone");
        let edge = 0.75f64.sqrt();
        assert!(
            (a - (2.0 - edge)).abs() < 5e-3 && (b - (2.0 + edge)).abs() < 5e-3,
            "{a} {b}"
        );
        assert!(zone(&s, lvl).expect("zone").1 > 3.5);
        // the same on a band that reaches the ends of the samples, and outside it none
        assert_eq!(zone_about(&s[10..30], lvl, 10), zone(&s[10..30], lvl));
        assert!(zone_about(&s, lvl, 0).is_none());
    }
}
