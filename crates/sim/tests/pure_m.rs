//! Pure-m states on the sector (`pure_m`): bad input, and the loaded state of a small
//! wrinkling shell.

#![allow(clippy::field_reassign_with_default)]

use shellindent_sim::config::{Geometry, SimConfig};
use shellindent_sim::pure_m::{load_pure_m, sector_model, PureMOptions};

fn small() -> SimConfig {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/small_wrinkling.toml"
    ))
    .expect("examples/small_wrinkling.toml");
    SimConfig::from_toml_str(&text).expect("config")
}

/// One-line errors naming the key, before any solve.
#[test]
fn bad_input_is_refused_in_one_line() {
    let cfg = small();
    let one_line = |e: String, key: &str| {
        assert!(e.contains(key) && !e.contains('\n'), "{e}");
    };
    one_line(sector_model(&cfg, 1).expect_err("m = 1"), "sectors = 1");
    let mut c = cfg.clone();
    c.mesh.geometry = Geometry::Sphere;
    one_line(sector_model(&c, 5).expect_err("refused"), "whole sphere");
    let mut c = cfg.clone();
    c.indent.tip_radius = 1e-3;
    let opts_tip = PureMOptions {
        seed_amplitude_t: 0.5,
        full_check: false,
        full_eigen: false,
    };
    one_line(
        load_pure_m(&c, 5, &[1.0], opts_tip, &mut |_| {}).expect_err("refused"),
        "indent.tip_radius",
    );
    let mut c = cfg.clone();
    c.imperfection.amplitude = 1e-5;
    c.imperfection.m = 10;
    one_line(
        sector_model(&c, 5).expect_err("refused"),
        "imperfection.amplitude",
    );
    let opts = PureMOptions {
        seed_amplitude_t: 0.5,
        full_check: false,
        full_eigen: false,
    };
    let e = load_pure_m(&cfg, 10, &[9.0], opts, &mut |_| {}).expect_err("refused");
    one_line(e, "record depth");
}

/// The loaded sector state at Δ = 4.39 (past the onset, Δ_c ≈ 3.3 on this 0.15 rad cap):
/// wrinkled with the imposed number (the dominant m of the whole mesh's spectrum), of lower
/// energy than the axisymmetric saddle of the same mesh and depth, stable on the whole shell;
/// its energies add up to the total.
#[test]
fn loaded_sector_state_is_a_stable_pure_m_state() {
    let cfg = small();
    let opts = PureMOptions {
        seed_amplitude_t: 0.5,
        full_check: true,
        full_eigen: false,
    };
    let states = load_pure_m(&cfg, 11, &[4.39], opts, &mut |_| {}).expect("load");
    assert_eq!(states.len(), 1);
    let s = &states[0];
    assert_eq!(s.measures.m, Some(11), "{:?}", s.measures);
    assert!(s.measures.amplitude > 0.5 * cfg.shell.thickness);
    let (w, b, g) = s.energies;
    assert!((w + b + g - s.total).abs() < 1e-9 * s.total.abs());
    assert!(s.axisymmetric_total.is_finite() && s.total < s.axisymmetric_total);
    let (ra, rb, rg) = s.axisymmetric_energies;
    assert!((ra + rb + rg - s.axisymmetric_total).abs() < 1e-9 * s.axisymmetric_total.abs());
    assert_eq!(s.full.map(|f| f.stable), Some(true));
    assert!(s.nodes.0 * 10 < s.nodes.1);
}
