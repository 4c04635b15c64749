//! Azimuthal Fourier analysis of a nodal field on the rings of a mesh (circles of latitude
//! about the indented pole).
//!
//! On ring `k` (reference polar angle θ_k, cylindrical radius `r_k = R sin θ_k`) with nodes at
//! azimuths φ_j a field `w(φ) = a_0 + Σ_{m≥1} a_m cos(mφ − φ_m)` has the coefficients
//! `c_m = (1/π) ∮ w e^{−imφ} dφ`, `|c_m| = a_m`, computed by the trapezoidal rule over the
//! sorted azimuths (exact for |m| < n_k/2 on equally spaced nodes; used as is on jittered
//! rings). A ring of `n_k` nodes resolves `m < n_k/2`; higher `m` are left out on that ring.
//! The *envelope* `A_k = (2/(2π) ∮ (w − a_0)² dφ)^{1/2}` is the amplitude of the single
//! cosine with the same non-axisymmetric mean square (`A_k = a_m` for a pure mode).

use crate::mesh::Mesh;
use std::f64::consts::PI;

/// The spectrum of a field on one ring.
#[derive(Clone, Debug, PartialEq)]
pub struct RingSpectrum {
    /// ring index in the mesh
    pub ring: usize,
    /// geodesic distance of the ring from the pole (reference) \[m\]
    pub s: f64,
    /// cylindrical radius of the ring (reference) \[m\]
    pub r: f64,
    /// nodes on the ring
    pub nodes: usize,
    /// azimuthal mean a_0
    pub mean: f64,
    /// `amplitude[m] = a_m` for `m = 1 ..`, resolved modes only (`amplitude[0] = |a_0|`)
    pub amplitude: Vec<f64>,
    /// envelope A (see the module doc)
    pub envelope: f64,
    /// azimuth of the largest value of `w − a_0` on the ring (a crest) \[rad\]
    pub crest_azimuth: f64,
    /// azimuth of the smallest value (a trough) \[rad\]
    pub trough_azimuth: f64,
}

/// Spectra of the nodal `values` on every ring with at least 4 nodes, `m ≤ m_max`.
pub fn ring_spectra(mesh: &Mesh, values: &[f64], m_max: usize) -> Vec<RingSpectrum> {
    let mut out = Vec::new();
    for (k, ring) in mesh.rings.iter().enumerate() {
        let n = ring.len();
        if n < 4 {
            continue;
        }
        let mut pts: Vec<(f64, f64)> = ring
            .iter()
            .map(|&i| {
                let p = mesh.nodes[i];
                (p[1].atan2(p[0]), values[i])
            })
            .collect();
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        // trapezoid weights on the circle
        let w: Vec<f64> = (0..n)
            .map(|j| {
                let prev = if j == 0 {
                    pts[n - 1].0 - 2.0 * PI
                } else {
                    pts[j - 1].0
                };
                let next = if j + 1 == n {
                    pts[0].0 + 2.0 * PI
                } else {
                    pts[j + 1].0
                };
                0.5 * (next - prev)
            })
            .collect();
        let mean = pts.iter().zip(&w).map(|(p, w)| p.1 * w).sum::<f64>() / (2.0 * PI);
        let resolved = m_max.min((n - 1) / 2);
        let mut amplitude = vec![mean.abs()];
        for m in 1..=resolved {
            let (mut re, mut im) = (0.0, 0.0);
            for (p, wj) in pts.iter().zip(&w) {
                let (s, c) = (m as f64 * p.0).sin_cos();
                re += (p.1 - mean) * c * wj;
                im -= (p.1 - mean) * s * wj;
            }
            amplitude.push((re * re + im * im).sqrt() / PI);
        }
        let ms = pts
            .iter()
            .zip(&w)
            .map(|(p, w)| (p.1 - mean).powi(2) * w)
            .sum::<f64>()
            / (2.0 * PI);
        let (mut crest, mut trough) = (0, 0);
        for j in 0..n {
            if pts[j].1 > pts[crest].1 {
                crest = j;
            }
            if pts[j].1 < pts[trough].1 {
                trough = j;
            }
        }
        let p0 = mesh.nodes[ring[0]];
        let s = mesh.ring_s[k];
        out.push(RingSpectrum {
            ring: k,
            s,
            r: (p0[0] * p0[0] + p0[1] * p0[1]).sqrt(),
            nodes: n,
            mean,
            amplitude,
            envelope: (2.0 * ms).sqrt(),
            crest_azimuth: pts[crest].0,
            trough_azimuth: pts[trough].0,
        });
    }
    out
}

/// The dominant azimuthal number: the `m ≥ 1` of largest power `Σ_k w_k a_{k,m}²` over the
/// rings (area weights `w_k = r_k Δs_k`), with the fraction of the non-axisymmetric power it
/// holds; `None` if the field is axisymmetric (power at `m ≥ 1` below 1e-20 of the power at
/// `m = 0`, i.e. round-off).
pub fn dominant_m(spectra: &[RingSpectrum]) -> Option<(usize, f64)> {
    let m_top = spectra.iter().map(|s| s.amplitude.len()).max()?;
    let mut power = vec![0.0; m_top];
    for (i, sp) in spectra.iter().enumerate() {
        let lo = if i > 0 { spectra[i - 1].s } else { sp.s };
        let hi = if i + 1 < spectra.len() {
            spectra[i + 1].s
        } else {
            sp.s
        };
        let w = sp.r * 0.5 * (hi - lo);
        for (m, a) in sp.amplitude.iter().enumerate() {
            power[m] += w * a * a;
        }
    }
    let total: f64 = power.iter().skip(1).sum();
    // round-off of an axisymmetric field is no wrinkle
    if !(total > 1e-20 * power[0]) || !total.is_finite() {
        return None;
    }
    let (m, p) = power
        .iter()
        .enumerate()
        .skip(1)
        .fold((1, 0.0), |b, (m, &p)| if p > b.1 { (m, p) } else { b });
    Some((m, p / total))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Sizing;

    /// A synthetic `g(s) cos(mφ + φ0) + h(s)` field: the analysis returns `m`, the envelope
    /// `g`, the mean `h`, and a crest at `φ = −φ0/m` (mod 2π/m).
    #[test]
    fn synthetic_cosine_field_is_recognized() {
        let mesh = Mesh::cap(1.0, 0.4, &Sizing::uniform(0.01), 0);
        for m in [3usize, 10, 17] {
            let phi0 = 0.3;
            // zero where a ring has too few nodes to carry m (n_k ≤ 2m + 2 for s < 0.08)
            let g = |s: f64| 1e-3 * (s - 0.08).max(0.0) * (0.4 - s);
            let h = |s: f64| -0.02 * s;
            let vals: Vec<f64> = mesh
                .nodes
                .iter()
                .map(|p| {
                    let s = p[2].clamp(-1.0, 1.0).acos();
                    let phi = p[1].atan2(p[0]);
                    g(s) * (m as f64 * phi + phi0).cos() + h(s)
                })
                .collect();
            let sp = ring_spectra(&mesh, &vals, 40);
            let (dm, frac) = dominant_m(&sp).expect("wrinkled");
            assert_eq!(dm, m);
            // exact up to round-off on rings of equally spaced nodes (measured < 1e-15)
            assert!(frac > 1.0 - 1e-12, "power fraction {frac}");
            for r in sp.iter().filter(|r| r.nodes > 2 * m + 2) {
                assert!((r.envelope - g(r.s)).abs() < 1e-12, "{r:?}");
                assert!((r.amplitude[m] - g(r.s)).abs() < 1e-12);
                assert!((r.mean - h(r.s)).abs() < 1e-12);
            }
            assert!(dominant_m(&ring_spectra(&mesh, &vec![1.0; vals.len()], 40)).is_none());
        }
    }
}
