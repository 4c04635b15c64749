//! Verification against classical closed-form results (independent truth). Each test is a
//! real simulation sized to run in a few seconds on 2 cores in release mode.
//!
//! Run: `cargo test -p shellindent-sim --release --test verification -- --nocapture`.

#![allow(clippy::field_reassign_with_default, clippy::needless_range_loop)]

mod common;
use common::*;
use shellindent_sim::config::{Geometry, SimConfig};

/// Uniform inflation of the whole sphere: ΔR = pR²(1−ν)/(2Et) (membrane theory; the
/// bending correction is O(t²/R²)).
#[test]
fn inflation_of_whole_sphere() {
    let mut cfg = SimConfig::default();
    cfg.shell = shellindent_sim::config::ShellConfig {
        young: 1e9,
        poisson: 0.3,
        thickness: 0.03,
        radius: 1.0,
        pressure: 1e3,
    };
    cfg.mesh.geometry = Geometry::Sphere;
    cfg.mesh.h_min = 0.08;
    cfg.mesh.h_max = 0.08;
    cfg.indent.depth = 0.0;
    cfg.indent.steps = 1;
    let res = quiet(&cfg);
    let m = &res.model;
    let nn = m.n_nodes();
    // best-fit sphere: centre = mean of nodes (rigid translation allowed by the supports)
    let mut c = [0.0; 3];
    for i in 0..nn {
        for k in 0..3 {
            c[k] += res.x[3 * i + k] / nn as f64;
        }
    }
    let radii: Vec<f64> = (0..nn)
        .map(|i| {
            ((res.x[3 * i] - c[0]).powi(2)
                + (res.x[3 * i + 1] - c[1]).powi(2)
                + (res.x[3 * i + 2] - c[2]).powi(2))
            .sqrt()
        })
        .collect();
    let dr = radii.iter().sum::<f64>() / nn as f64 - 1.0;
    let exact = 1e3 * 0.7 / (2.0 * 1e9 * cfg.shell.thickness);
    let n = m.mesh.rings[0][0];
    let s = m.mesh.rings.last().expect("rings")[0];
    let dr_poles = 0.5 * ((res.x[3 * n + 2] - res.x[3 * s + 2]) - 2.0);
    println!(
        "inflation: nodes {nn} mean dR {dr:.6e} exact {exact:.6e} rel err {:.3e}; pole-to-pole rel err {:.3e}",
        dr / exact - 1.0,
        dr_poles / exact - 1.0
    );
    // measured: mean −0.126 %, pole-to-pole −1.03 % (2250 nodes): tolerances 2.8× and 2.4×
    assert!((dr / exact - 1.0).abs() < 3.5e-3);
    assert!((dr_poles / exact - 1.0).abs() < 2.5e-2);
    assert!(res.steps[0].stats.stable);
}

/// Pressureless point indentation: Reissner's stiffness k = 4Et²/(R√(3(1−ν²)))
/// (Reissner, J. Math. Phys. 25, 1946; Vella et al., PRL 2012). The clamped edge at
/// L = 20 ℓ_b stiffens by ≈ 1.9 (ℓ_b/L)² ≈ 0.5 % (far-field membrane stress decays
/// algebraically; see the ignored convergence study).
#[test]
fn reissner_stiffness_unpressurized() {
    let (ratio, nodes) = reissner_k(20.0, 12.0, 0.5);
    println!("reissner: nodes {nodes} k/k_R = {ratio:.5}");
    // measured: k/k_R = 0.99665 (−0.34 %, 6805 nodes): tolerance 2.9×
    assert!((ratio - 1.0).abs() < 0.01);
}

/// Cap of radius 12 ℓ_slow (ℓ_slow = ℓ_p/√2 asymptotically, the slow decay length), h_min =
/// ℓ_fast/8, h_max = ℓ_slow/2. From the ignored convergence study: the mesh error here is
/// ≈ −0.5 % and the clamped edge adds ≈ +0.5 % (∝ L⁻²), so both are inside the 2 % band.
#[test]
fn pressurized_stiffness_tau_52_5() {
    let (ratio, nodes, infl) = pressurized_k(52.5, 8.0, 12.0, 0.5);
    println!("tau 52.5: nodes {nodes} k/k_th = {ratio:.5}, pole inflation rel err {infl:.2e}");
    // measured: 1.00214 (+0.21 %, 5598 nodes): tolerance 2.9×
    assert!((ratio - 1.0).abs() < 6e-3);
    // pole of the cap after inflation (edge held at the inflated radius): within 2 %
    assert!(infl.abs() < 2e-2);
}

#[test]
fn pressurized_stiffness_tau_10() {
    let (ratio, nodes, infl) = pressurized_k(10.0, 8.0, 12.0, 0.5);
    println!("tau 10: nodes {nodes} k/k_th = {ratio:.5}, pole inflation rel err {infl:.2e}");
    // measured: 1.00101 (+0.10 %, 5337 nodes): tolerance 3×
    assert!((ratio - 1.0).abs() < 3e-3);
    // pole of the cap after inflation (edge held at the inflated radius): within 2 %
    assert!(infl.abs() < 2e-2);
}

#[test]
fn pinched_hemisphere_macneal_harder() {
    let (u, nodes) = pinched_hemisphere(0.25);
    println!(
        "pinched hemisphere: nodes {nodes} u = {u:.5} (0.094: {:+.2}%, 0.0924: {:+.2}%)",
        100.0 * (u / 0.094 - 1.0),
        100.0 * (u / 0.0924 - 1.0)
    );
    // measured: u = 0.09347 (−0.56 % of 0.094, 11280 nodes): tolerance 2.7×
    assert!((u / 0.094 - 1.0).abs() < 0.015);
}
