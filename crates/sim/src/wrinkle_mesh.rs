//! A mesh sized for the wrinkles expected at the final depth (issue 10, item 2): at least
//! `n` elements per wavelength `2πr/m*` across the wrinkled zone, graded outside it.
//!
//! The expected zone and wrinkle number come from the theory (the simulation uses the
//! theory here only to size its mesh): the tension-field solution at the final Δ gives
//! `L_I, L_O` (`shellindent ft`), its energies give `m*` (`shellindent wrinkles`). The size
//! function of the geodesic distance s is
//! `h(s) = min(h_min + 2πs/(n m*), h_O) ` for `s ≤ L_O` with `h_O = 2π L_O/(n m*)`, then
//! `h_O + growth (s − L_O)` up to `h_max` (the *affine* law, the default). The
//! *proportional* law `h(s) = max(h_min, min(2πs/(n m*), h_O))` gives exactly `n` elements
//! per wavelength `2πs/m*` from `s = n m* h_min/(2π)` out to the zone's end (choose
//! `h_min = 2π L_I/(n m*)` for the whole zone from L_I on) and a uniform disk inside.
//! `mesh.wavelength_zone` moves the zone's end to that multiple of L_O (the simulated
//! zone reaches beyond the tension field's). Below the onset (no wrinkles expected) the
//! configured sizing is used unchanged.
//!
//! Node count: the proportional zone holds about `(n m*)² ln(s_end/s_start)/(√3/2·2π)`
//! nodes (`n m*` per ring): 12 elements per wavelength at m = 1.6 m* ≈ 30 over
//! L_I..1.15 L_O at Δ = 15, τ = 52.5 take ~90k nodes, 10 per m* wavelength 26.4k
//! (`wrinkle_mesh_report`). Rings spread wider than equilateral to save nodes (tried in
//! commit 6175a1c) stiffen the shell: +4.2 % in the axisymmetric force at aspect 3, not
//! falling with h.

use crate::config::SimConfig;
use crate::mesh::SizeFunction;
use shellindent_theory::energies::energies;
use shellindent_theory::tension_field::{onset_depth, TensionField};
use shellindent_theory::Model;

/// What the theory expects at the final depth, SI.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Expected {
    /// final Δ
    pub delta: f64,
    /// L_I, L_O \[m\]
    pub l_inner: f64,
    /// outer edge \[m\]
    pub l_outer: f64,
    /// tension-field wrinkle number m*
    pub m: f64,
}

/// The theory's expectation at the configured final depth; None below the onset or
/// without pressure.
pub fn expected(cfg: &SimConfig) -> Option<Expected> {
    let sc = cfg.shell.scales().ok()?;
    let delta = sc.depth_to_dimensionless(cfg.indent.depth);
    if delta <= onset_depth().ok()? * 1.02 {
        return None;
    }
    let sol = TensionField::default().solve_depth(delta, None).ok()?;
    let e = energies(&sol, sc.tau, cfg.shell.poisson).ok()?;
    Some(Expected {
        delta,
        l_inner: sc.radius_to_si(sol.l_inner),
        l_outer: sc.radius_to_si(sol.l_outer),
        m: e.wrinkle_number,
    })
}

/// The wrinkle sizing of the module doc.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WrinkleSizing {
    /// size at the pole \[m\]
    pub h_min: f64,
    /// dh/ds inside the zone, 2π/(n m*)
    pub slope: f64,
    /// outer edge of the zone L_O \[m\]
    pub s_outer: f64,
    /// growth beyond L_O
    pub growth: f64,
    /// largest size \[m\]
    pub h_max: f64,
    /// the proportional law of the module doc (false: the affine law)
    pub proportional: bool,
}

impl SizeFunction for WrinkleSizing {
    fn h(&self, s: f64) -> f64 {
        let h_o = self.slope * self.s_outer;
        let h = if s <= self.s_outer && self.proportional {
            (self.slope * s).min(h_o).max(self.h_min)
        } else if s <= self.s_outer {
            (self.h_min + self.slope * s).min(h_o.max(self.h_min))
        } else {
            h_o.max(self.h_min) + self.growth * (s - self.s_outer)
        };
        h.min(self.h_max).max(self.h_min.min(self.h_max))
    }
}

/// The wrinkle sizing of a configuration with `mesh.wavelength_elements > 0`, if wrinkles
/// are expected.
pub fn wrinkle_sizing(cfg: &SimConfig) -> Option<(WrinkleSizing, Expected)> {
    let n = cfg.mesh.wavelength_elements;
    if n <= 0.0 {
        return None;
    }
    let e = expected(cfg)?;
    Some((
        WrinkleSizing {
            h_min: cfg.mesh.h_min,
            slope: 2.0 * std::f64::consts::PI / (n * e.m),
            // the zone widens with depth: the final L_O bounds it on the whole path
            s_outer: cfg.mesh.wavelength_zone * e.l_outer,
            growth: cfg.mesh.growth,
            h_max: cfg.mesh.h_max,
            proportional: cfg.mesh.wavelength_sizing
                == crate::config::WavelengthSizing::Proportional,
        },
        e,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The proportional law: n elements per wavelength 2πs/m* across the zone (the ring
    /// node counts of a built mesh, n_k = round(2πR sin(s/R)/h)), a uniform disk inside,
    /// the growth beyond the zone's end at `wavelength_zone · L_O`.
    #[test]
    fn proportional_sizing_holds_n_per_wavelength_across_the_zone() {
        let mut cfg = SimConfig::default();
        cfg.indent.depth = 0.0714295; // Δ = 15 at τ = 52.5
        cfg.mesh.cap_angle = 0.5;
        cfg.mesh.wavelength_elements = 6.0;
        cfg.mesh.wavelength_sizing = crate::config::WavelengthSizing::Proportional;
        cfg.mesh.wavelength_zone = 1.15;
        cfg.mesh.h_min = 1e-3;
        cfg.mesh.h_max = 2e-2;
        cfg.mesh.growth = 0.1;
        let (w, e) = wrinkle_sizing(&cfg).expect("wrinkles expected at Δ = 15");
        // tension field at Δ = 15 (`shellindent ft --delta 15`, `wrinkles --delta 15`):
        // L_O = 3.691 ℓ_p with ℓ_p = 69.0 mm, m* = 18.88
        assert!(
            (e.l_outer - 0.2547).abs() < 2e-3 && (e.m - 18.88).abs() < 0.05,
            "{e:?}"
        );
        let s_in = 6.0 * e.m * 1e-3 / (2.0 * std::f64::consts::PI);
        assert_eq!(w.h(0.5 * s_in), 1e-3);
        let end = 1.15 * e.l_outer;
        for s in [s_in * 1.01, 0.1, 0.2, 0.99 * end] {
            let per = 2.0 * std::f64::consts::PI * s / (e.m * w.h(s));
            assert!((per - 6.0).abs() < 1e-9, "s = {s}: {per} per wavelength");
        }
        let h_end = w.h(end);
        assert!((w.h(end + 0.01) - h_end - 0.1 * 0.01).abs() < 1e-12);
        let mesh = crate::mesh::Mesh::cap_sized(1.0, 0.5, &w, 0, 0.0);
        for (k, ring) in mesh.rings.iter().enumerate() {
            let s = mesh.ring_s[k];
            if s > 1.05 * s_in && s < 0.95 * end {
                let per = ring.len() as f64 / e.m * s / s.sin();
                assert!((per - 6.0).abs() < 0.1, "ring at s = {s}: {per}");
            }
        }
    }
}
