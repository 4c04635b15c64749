//! The transfer against closed forms: a mesh carried onto itself, a linear displacement
//! (exact), a smooth one and the normals of a rotated sphere (second order in the old mesh
//! size).

use super::*;
use crate::mesh::{Mesh, Sizing};
use crate::shell::Material;

const CAP: f64 = 0.2;

fn cap(h: f64) -> ShellModel {
    let mat = Material {
        young: 70e9,
        poisson: 0.3,
        thickness: 3e-4,
    };
    ShellModel::new(Mesh::cap(1.0, CAP, &Sizing::uniform(h), 0), mat, 0.0)
}

/// The state of `m` with displacement `u(X)` and edge angles `θ̄ + dtheta(midpoint)`.
fn state(
    m: &ShellModel,
    u: impl Fn([f64; 3]) -> [f64; 3],
    dtheta: impl Fn([f64; 3]) -> f64,
) -> Vec<f64> {
    let mut x = m.x_ref.clone();
    for (i, p) in m.mesh.nodes.iter().enumerate() {
        let d = u(*p);
        for c in 0..3 {
            x[3 * i + c] += d[c];
        }
    }
    for (e, ed) in m.topo.edges.iter().enumerate() {
        let mid = v3::add(m.mesh.nodes[ed[0]], m.mesh.nodes[ed[1]]);
        x[m.edge_dof(e)] += dtheta(mid);
    }
    x
}

/// The largest difference of the positions (first) and of the angles (second).
fn max_diff(m: &ShellModel, a: &[f64], b: &[f64]) -> (f64, f64) {
    let nx = 3 * m.n_nodes();
    let d = |r: std::ops::Range<usize>| r.map(|k| (a[k] - b[k]).abs()).fold(0.0, f64::max);
    (d(0..nx), d(nx..a.len()))
}

fn smooth(p: [f64; 3]) -> [f64; 3] {
    let k = 12.0;
    [
        1e-3 * (k * p[0]).sin() * (k * p[1]).cos(),
        2e-3 * (k * p[1]).sin(),
        -1e-3 * (k * (p[0] + p[1])).cos(),
    ]
}

/// A rotation by `a` about the axis (1, 2, 3)/√14, as `u = (Q − I) X`.
fn rotation(a: f64) -> impl Fn([f64; 3]) -> [f64; 3] {
    let n = v3::normalize([1.0, 2.0, 3.0]);
    move |p: [f64; 3]| {
        let (s, c) = a.sin_cos();
        let k = v3::cross(n, p);
        let d = v3::dot(n, p);
        std::array::from_fn(|i| p[i] * c + k[i] * s + n[i] * d * (1.0 - c) - p[i])
    }
}

#[test]
fn a_mesh_carried_onto_itself_keeps_its_state() {
    let m = cap(0.02);
    let x = state(&m, smooth, |p| 0.05 * (20.0 * p[0]).sin());
    let mut y = m.x_ref.clone();
    let rep = carry_state(&m, &x, &m, &mut y);
    let (dx, dt) = max_diff(&m, &x, &y);
    assert!(dx <= 1e-15 && dt <= 1e-12, "{dx:e} {dt:e}");
    assert!(rep.worst_coordinate > -1e-12, "{rep:?}");
}

#[test]
fn a_linear_displacement_is_carried_exactly() {
    let (coarse, fine) = (cap(0.03), cap(0.011));
    let g = [
        [3e-3, -1e-2, 4e-3],
        [2e-2, -5e-3, 1e-3],
        [-7e-3, 6e-3, 8e-3],
    ];
    let lin = |p: [f64; 3]| std::array::from_fn(|i| v3::dot(g[i], p));
    let x = state(&coarse, lin, |_| 0.0);
    let mut y = fine.x_ref.clone();
    carry_state(&coarse, &x, &fine, &mut y);
    let exact = state(&fine, lin, |_| 0.0);
    let (dx, _) = max_diff(&fine, &y, &exact);
    assert!(dx <= 1e-15, "{dx:e}");
}

/// Errors of the carried positions (smooth field) and angles (a rotated reference state,
/// whose angles are the reference angles of the new mesh) against the exact values on the
/// new mesh, for old meshes of size h, h/2, h/4: both fall at second order.
#[test]
fn a_smooth_state_is_carried_at_second_order() {
    let fine = cap(0.005);
    let rot = rotation(0.3);
    let mut errs = vec![];
    for h in [0.04, 0.02, 0.01] {
        let coarse = cap(h);
        let x = state(&coarse, smooth, |_| 0.0);
        let mut y = fine.x_ref.clone();
        carry_state(&coarse, &x, &fine, &mut y);
        let (dx, _) = max_diff(&fine, &y, &state(&fine, smooth, |_| 0.0));
        let x = state(&coarse, &rot, |_| 0.0);
        let mut y = fine.x_ref.clone();
        carry_state(&coarse, &x, &fine, &mut y);
        let (rx, dt) = max_diff(&fine, &y, &state(&fine, &rot, |_| 0.0));
        // |u| ≤ 0.3 m: round-off of the 3×3 solve
        assert!(rx <= 1e-13, "a rotation is linear: {rx:e}");
        errs.push((dx, dt));
    }
    println!("errors (positions m, angles rad) at h = 0.04, 0.02, 0.01: {errs:?}");
    for w in errs.windows(2) {
        let (px, pt) = (w[0].0 / w[1].0, w[0].1 / w[1].1);
        assert!(px > 3.0 && pt > 3.0, "ratios {px} {pt}: {errs:?}");
    }
}
