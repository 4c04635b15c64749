//! Tests of the simulation configuration: defaults, validation messages, TOML round trips.

use super::*;

#[test]
fn defaults_are_the_paper_shell_and_valid() {
    let c = SimConfig::default();
    c.validate().expect("valid");
    let y = c.shell.young * c.shell.thickness;
    let b = c.shell.young * c.shell.thickness.powi(3) / (12.0 * (1.0 - 0.09));
    let tau = c.shell.pressure * c.shell.radius.powi(2) / (y * b).sqrt();
    assert!((tau - 52.5).abs() < 0.1, "tau {tau}");
    assert_eq!(SimConfig::from_toml_str("").expect("empty is default"), c);
}

#[test]
fn errors_name_key_and_value() {
    let e = SimConfig::from_toml_str("[mesh]\nh_min = 0.1\nh_max = 0.01\n").expect_err("invalid");
    assert!(
        matches!(&e, ConfigError::Invalid { key, value, .. } if key == "mesh.h_min" && value == "0.1"),
        "{e}"
    );
    let e = SimConfig::from_toml_str("[mesh]\ncap_angle = 4.0\n").expect_err("invalid");
    assert!(
        matches!(&e, ConfigError::Invalid { key, .. } if key == "mesh.cap_angle"),
        "{e}"
    );
    let e = SimConfig::from_toml_str("[shell]\npoisson = 0.7\n").expect_err("invalid");
    assert!(
        e.to_string().contains("shell.poisson") && e.to_string().contains("0.7"),
        "{e}"
    );
    let e = SimConfig::from_toml_str("[shell]\nyoung = -1.0\n").expect_err("invalid");
    assert!(e.to_string().contains("shell.young"), "{e}");
    for (toml, key) in [
        (
            "[imperfection]\namplitude = -1e-4\n",
            "imperfection.amplitude",
        ),
        (
            "[imperfection]\namplitude = 1.0\n",
            "imperfection.amplitude",
        ),
        ("[imperfection]\nm = 1000\n", "imperfection.m"),
        ("[imperfection]\nwidth = 0.0\n", "imperfection.width"),
        ("[imperfection]\ncentre = 2.0\n", "imperfection.centre"),
        ("[stability]\neigenpairs = 0\n", "stability.eigenpairs"),
        ("[mesh]\npole_ring_nodes = 2\n", "mesh.pole_ring_nodes"),
        ("[mesh]\nwavelength_zone = 0.9\n", "mesh.wavelength_zone"),
        ("[mesh]\nwavelength_zone = inf\n", "mesh.wavelength_zone"),
        ("[mesh]\nring_jitter = 1.5\n", "mesh.ring_jitter"),
        (
            "[mesh]\ngeometry = \"sphere\"\npole_ring_nodes = 7\n",
            "mesh.pole_ring_nodes",
        ),
        (
            "[stability]\nswitch_amplitude = nan\n",
            "stability.switch_amplitude",
        ),
        (
            "[solver]\nmax_continuations = 1001\n",
            "solver.max_continuations",
        ),
        (
            "[stability]\neigen_tolerance = 0.5\n",
            "stability.eigen_tolerance",
        ),
        (
            "[stability]\neigen_tolerance = nan\n",
            "stability.eigen_tolerance",
        ),
    ] {
        let e = SimConfig::from_toml_str(toml).expect_err(toml);
        assert!(
            matches!(&e, ConfigError::Invalid { key: k, .. } if k == key),
            "{toml}: {e}"
        );
    }
    let e = SimConfig::from_toml_str("[shell]\nyoungs = 1.0\n").expect_err("invalid");
    assert!(matches!(e, ConfigError::Parse(_)), "{e}");
    // a count below zero is not an integer of the key's type: a parse error naming the key
    let e = SimConfig::from_toml_str("[solver]\nmax_continuations = -1\n").expect_err("invalid");
    assert!(
        matches!(&e, ConfigError::Parse(m) if m.contains("max_continuations")),
        "{e}"
    );
}

#[test]
fn a_resume_may_change_depth_steps_and_solver_controls_only() {
    let earlier = SimConfig::default();
    let mut later = earlier.clone();
    later.indent.depth *= 2.0;
    later.indent.steps += 3;
    later.solver.max_iter = 200;
    later.solver.rtol = 1e-6;
    assert!(later.continues(&earlier));
    let mut other = later.clone();
    other.shell.pressure *= 2.0;
    assert!(!other.continues(&earlier));
    let mut other = later.clone();
    other.mesh.h_min *= 0.5;
    assert!(!other.continues(&earlier));
}
