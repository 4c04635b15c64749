use super::*;
use crate::solver::NewtonOptions;

fn small() -> SimConfig {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/small_wrinkling.toml"
    ))
    .expect("examples/small_wrinkling.toml");
    SimConfig::from_toml_str(&text).expect("config")
}

/// The sector of the small shell inflated (pole free), its restriction and the projected
/// inflated state.
fn inflated(m: usize) -> (RingConstrained, Vec<f64>) {
    let cfg = small();
    let (c, _pole, mut q) = sector_model(&cfg, m).expect("sector");
    let mut newton = Newton::new(&c).expect("newton");
    let st = newton.solve(&c, &mut q, &newton_options(&cfg));
    assert!(st.at_stable_equilibrium(), "{st:?}");
    let rc = RingConstrained::new(c).expect("rings");
    let y = rc.project(&q);
    (rc, y)
}

/// `P` maps ring motions to sector motions that are the same cylindrical displacement at
/// every node of a ring, and `project` inverts it.
#[test]
fn ring_motions_are_axisymmetric_and_projected_back() {
    let (rc, _) = inflated(5);
    let n = rc.ndof();
    let y: Vec<f64> = (0..n)
        .map(|d| {
            if rc.fixed[d] {
                0.0
            } else {
                1e-3 * ((d as f64) * 0.731).sin()
            }
        })
        .collect();
    let q = rc.sector_state(&y);
    let back = rc.project(&q);
    let err = back
        .iter()
        .zip(&y)
        .fold(0.0f64, |a, (u, v)| a.max((u - v).abs()));
    assert!(err < 1e-15, "{err}");
    // on the whole shell, every ring's nodes have the same (r, z) distance change
    let x = rc.sector.expand(&q);
    let xr = &rc.sector.full.x_ref;
    for ring in &rc.sector.full.mesh.rings {
        let cyl = |i: usize, x: &[f64]| (x[3 * i].hypot(x[3 * i + 1]), x[3 * i + 2]);
        let d0 = {
            let (a, b) = (cyl(ring[0], &x), cyl(ring[0], xr));
            (a.0 - b.0, a.1 - b.1)
        };
        for &i in ring {
            let (a, b) = (cyl(i, &x), cyl(i, xr));
            assert!((a.0 - b.0 - d0.0).abs() < 1e-12 && (a.1 - b.1 - d0.1).abs() < 1e-15);
        }
    }
}

/// Gradient and Hessian of the restricted energy against central differences of the
/// energy and of the gradient (second-order: the error ratio between ε and ε/2 near 4).
#[test]
fn restricted_derivatives_match_finite_differences() {
    let (rc, y0) = inflated(5);
    let n = rc.ndof();
    let y: Vec<f64> = (0..n)
        .map(|d| {
            if rc.fixed[d] {
                y0[d]
            } else {
                y0[d] + 2e-4 * ((d as f64) * 1.37).cos()
            }
        })
        .collect();
    let mut g = vec![0.0; n];
    let mut h = vec![0.0; rc.pattern.nnz()];
    rc.assemble(&y, &mut g, &mut h);
    let free: Vec<usize> = (0..n).filter(|&d| !rc.fixed[d]).collect();
    // a few ring DOFs (all three components) and a few angles
    let probe: Vec<usize> = free
        .iter()
        .copied()
        .filter(|&d| d < 3 * rc.n_rings)
        .step_by(7)
        .take(6)
        .chain(
            free.iter()
                .copied()
                .filter(|&d| d >= 3 * rc.n_rings)
                .step_by(97)
                .take(3),
        )
        .collect();
    let gnorm = g.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    for &d in &probe {
        let scale = if rc.is_angle(d) { 1e-3 } else { 1e-5 };
        let fd = |eps: f64| {
            let mut a = y.clone();
            a[d] += eps;
            let mut b = y.clone();
            b[d] -= eps;
            let (ea, _) = rc.energy(&a);
            let (eb, _) = rc.energy(&b);
            (ea - eb) / (2.0 * eps)
        };
        let (e1, e2) = ((fd(scale) - g[d]).abs(), (fd(0.5 * scale) - g[d]).abs());
        assert!(
            e2 < 1e-6 * gnorm.max(1.0) || e1 / e2 > 3.0,
            "gradient dof {d}: {e1:e} {e2:e} of {:e}",
            g[d]
        );
        // Hessian column d by central differences of the gradient
        let col = |eps: f64| {
            let (mut ga, mut gb) = (vec![0.0; n], vec![0.0; n]);
            let mut hh = vec![0.0; rc.pattern.nnz()];
            let mut a = y.clone();
            a[d] += eps;
            rc.assemble(&a, &mut ga, &mut hh);
            let mut b = y.clone();
            b[d] -= eps;
            rc.assemble(&b, &mut gb, &mut hh);
            (0..n)
                .map(|k| (ga[k] - gb[k]) / (2.0 * eps))
                .collect::<Vec<_>>()
        };
        let mut e = vec![0.0; n];
        e[d] = 1.0;
        let mut hd = vec![0.0; n];
        rc.pattern.sym_matvec(&h, &e, &mut hd);
        let (c1, c2) = (col(scale), col(0.5 * scale));
        let top = hd.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let err = |c: &[f64]| {
            free.iter()
                .fold(0.0f64, |a, &k| a.max((c[k] - hd[k]).abs()))
        };
        let (h1, h2) = (err(&c1), err(&c2));
        assert!(top > 0.0);
        assert!(
            h2 < 1e-7 * top || (h1 / h2 > 3.0 && h2 < 1e-3 * top),
            "Hessian column {d}: {h1:e} {h2:e} of {top:e}"
        );
    }
}

/// The ring-constrained minimum and the unconstrained sector state of `cfg` at Δ = 2 (below
/// the onset): (E_ref, E_sector, W_ref, F_ref, F_sector).
fn both_at_two(cfg: &SimConfig, m: usize) -> (f64, f64, f64, f64, f64) {
    let mut cfg = cfg.clone();
    let sc = cfg.shell.scales().expect("scales");
    cfg.indent.depth = sc.depth_to_si(2.0);
    cfg.indent.steps = 2;
    let refs = axisymmetric_reference(&cfg, m, &[2.0], &mut |_| {}).expect("reference");
    assert_eq!(refs.len(), 1);
    let r = &refs[0];
    let (mut c, pole, mut q) = sector_model(&cfg, m).expect("sector");
    let opt: NewtonOptions = newton_options(&cfg);
    let mut newton = Newton::new(&c).expect("newton");
    assert!(newton.solve(&c, &mut q, &opt).at_stable_equilibrium());
    let rp = c.reduced_node(pole);
    let z0 = q[3 * rp + 2];
    c.full.fixed[3 * pole + 2] = true;
    c.refresh_constraints();
    let mut newton = Newton::new(&c).expect("newton");
    for k in 1..=2 {
        q[3 * rp + 2] = z0 - cfg.indent.depth * k as f64 / 2.0;
        assert!(newton.solve(&c, &mut q, &opt).at_stable_equilibrium());
    }
    let mut g = vec![0.0; c.ndof()];
    let mut h = vec![0.0; c.pattern.nnz()];
    let (e, _) = c.assemble(&q, &mut g, &mut h);
    let f = c.axial_force(&g, pole);
    (r.total, e, r.energies.0 + r.energies.1, r.force, f)
}

/// Below the onset (Δ = 2 on the small cap, Δ_c ≈ 3.3) the loaded sector state is
/// axisymmetric up to the mesh: the ring-constrained minimum lies above it (a minimum over
/// a subspace) by what the rings' uniform motion forbids the discretization (the zipper
/// triangles between rings of different counts), a gap that vanishes under refinement.
#[test]
fn below_the_onset_the_reference_is_the_loaded_state() {
    let cfg = small();
    let mut fine = cfg.clone();
    fine.mesh.h_min *= 0.5;
    fine.mesh.h_max *= 0.5;
    let mut gaps = Vec::new();
    for c in [&cfg, &fine] {
        let (er, e, w, fr, f) = both_at_two(c, 10);
        // measured: gap 5.2e-4 J (h = 5 mm), 1.76e-4 J (2.5 mm) of W = 4.7 J; force 4.5e-5, 2.0e-5
        assert!(er >= e - 1e-12 * e.abs(), "{er} < {e}");
        assert!((fr - f).abs() < 1e-4 * f.abs(), "{fr} vs {f}");
        assert!(er - e < 1e-3 * w, "gap {:e} of W {w:e}", er - e);
        gaps.push(er - e);
    }
    assert!(gaps[1] < 0.5 * gaps[0], "{gaps:?}");
}
