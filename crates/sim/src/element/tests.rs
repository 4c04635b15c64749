use super::*;
use crate::mesh::{Mesh, Sizing};
use crate::shell::tests::stencil_x;
use crate::shell::{face_elastic_energy, face_ref, reference_edge_angle, Topology};

#[allow(clippy::type_complexity)]
fn perturbed_stencil(face: usize) -> ([[f64; 3]; 6], [[f64; 3]; 6], [bool; 3], [f64; 3]) {
    let m = Mesh::cap(1.0, 1.0, &Sizing::uniform(0.3), 0);
    let topo = Topology::new(&m.tris);
    let st = topo.stencils[face];
    let (x0, has) = stencil_x(&m.nodes, &st);
    let mut x = x0;
    for (k, p) in x.iter_mut().enumerate() {
        for c in 0..3 {
            p[c] += 0.03 * (((k * 3 + c) as f64 * 1.7).sin());
        }
    }
    (x0, x, has, topo.face_edge_sign[face])
}

/// Central finite differences of the energy and of the gradient over all 21 DOFs, on an
/// interior face and on a boundary face; the error falls as ε².
#[test]
fn element_gradient_and_hessian_match_finite_differences() {
    let m = Mesh::cap(1.0, 1.0, &Sizing::uniform(0.3), 0);
    let nf = m.tris.len();
    for face in [20usize, nf - 1] {
        let (x0, x, has, sign) = perturbed_stencil(face);
        let mat = Material {
            young: 1.0,
            poisson: 0.3,
            thickness: 0.1,
        };
        let th0: [f64; 3] = std::array::from_fn(|i| reference_edge_angle(&x0, has, i));
        let fr = face_ref(&x0, has, th0);
        // unsigned DOFs u_i = s_i·theta_i
        let u0: [f64; 3] = std::array::from_fn(|i| sign[i] * (th0[i] + 0.05 * (i as f64 + 1.0)));
        let pack = |x: &[[f64; 3]; 6], u: &[f64; 3]| -> [f64; NDOF] {
            std::array::from_fn(|k| if k < 18 { x[k / 3][k % 3] } else { u[k - 18] })
        };
        let unpack = |y: &[f64; NDOF]| -> ([[f64; 3]; 6], [f64; 3]) {
            (
                std::array::from_fn(|a| std::array::from_fn(|c| y[3 * a + c])),
                std::array::from_fn(|i| y[18 + i] * sign[i]),
            )
        };
        let y0 = pack(&x, &u0);
        let derivs = |y: &[f64; NDOF]| {
            let (xx, th) = unpack(y);
            face_elastic_derivs(&xx, has, th, sign, &fr, &mat)
        };
        let energy = |y: &[f64; NDOF]| {
            let (xx, th) = unpack(y);
            let (a, b) = face_elastic_energy(&xx, has, th, &fr, &mat);
            a + b
        };
        let d = derivs(&y0);
        assert!((d.e - energy(&y0)).abs() < 1e-13 * d.e.abs());
        let mut errs_g = vec![];
        let mut errs_h = vec![];
        for eps in [4e-4, 2e-4] {
            let (mut eg, mut eh): (f64, f64) = (0.0, 0.0);
            for k in 0..NDOF {
                if (9..18).contains(&k) && !has[(k - 9) / 3] {
                    continue;
                }
                let mut yp = y0;
                let mut ym = y0;
                yp[k] += eps;
                ym[k] -= eps;
                let fdg = (energy(&yp) - energy(&ym)) / (2.0 * eps);
                eg = eg.max((fdg - d.g[k]).abs());
                let (gp, gm) = (derivs(&yp).g, derivs(&ym).g);
                for l in 0..NDOF {
                    eh = eh.max(((gp[l] - gm[l]) / (2.0 * eps) - d.h[l][k]).abs());
                }
            }
            errs_g.push(eg);
            errs_h.push(eh);
        }
        let gscale = d.g.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        let hscale = d.h.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
        assert!(
            errs_g[0] < 1e-4 * gscale && errs_h[0] < 1e-4 * hscale,
            "face {face}: {errs_g:?} {errs_h:?} scales {gscale} {hscale}"
        );
        let rg = errs_g[0] / errs_g[1];
        let rh = errs_h[0] / errs_h[1];
        assert!(rg > 3.0 && rg < 5.0, "gradient FD ratio {rg}");
        assert!(rh > 3.0 && rh < 5.0, "Hessian FD ratio {rh}");
        for a in 0..NDOF {
            for b in 0..NDOF {
                assert!((d.h[a][b] - d.h[b][a]).abs() <= 1e-12 * hscale);
            }
        }
    }
}

#[test]
fn rest_state_has_zero_energy_and_gradient() {
    let (x0, _, has, sign) = perturbed_stencil(20);
    let mat = Material {
        young: 1.0,
        poisson: 0.3,
        thickness: 0.1,
    };
    let th0: [f64; 3] = std::array::from_fn(|i| reference_edge_angle(&x0, has, i));
    let fr = face_ref(&x0, has, th0);
    let d = face_elastic_derivs(&x0, has, th0, sign, &fr, &mat);
    assert!(d.e.abs() < 1e-20);
    assert!(d.g.iter().all(|g| g.abs() < 1e-12));
}

#[test]
fn volume_derivatives_match_finite_differences() {
    let x = [[1.0, 0.2, 0.1], [0.1, 1.1, 0.3], [0.2, 0.1, 0.9]];
    let j = face_volume_derivs(&x);
    let eps = 1e-5;
    for k in 0..9 {
        let mut xp = x;
        let mut xm = x;
        xp[k / 3][k % 3] += eps;
        xm[k / 3][k % 3] -= eps;
        let fd =
            (face_volume(xp[0], xp[1], xp[2]) - face_volume(xm[0], xm[1], xm[2])) / (2.0 * eps);
        assert!((fd - j.g[k]).abs() < 1e-9);
        let gp = face_volume_derivs(&xp).g;
        let gm = face_volume_derivs(&xm).g;
        for l in 0..9 {
            assert!(((gp[l] - gm[l]) / (2.0 * eps) - j.h[l][k]).abs() < 1e-8);
        }
    }
}

/// The closed-form derivatives ([`face_elastic_derivs`], and the gradient alone,
/// [`face_elastic_gradient`]) against the nested jets of the
/// energy as written ([`face_elastic_derivs_jet`]): energy, gradient and Hessian agree to
/// 1e-12 of their largest entry, on every face of a small cap (interior and boundary
/// faces) at a perturbed state, and on a cap of the paper's shell (R = 1 m, t = 0.3 mm,
/// h = 3 mm) indented by a smooth dimple.
#[test]
fn closed_form_derivatives_match_the_jets() {
    let cases = [
        (
            Mesh::cap(1.0, 1.0, &Sizing::uniform(0.3), 0),
            Material {
                young: 1.0,
                poisson: 0.3,
                thickness: 0.1,
            },
            0.03,
        ),
        (
            Mesh::cap(1.0, 0.02, &Sizing::uniform(3e-3), 0),
            Material {
                young: 7e10,
                poisson: 0.3,
                thickness: 3e-4,
            },
            1e-4,
        ),
    ];
    let mut worst: f64 = 0.0;
    for (m, mat, amp) in cases {
        let topo = Topology::new(&m.tris);
        let mut n_boundary = 0;
        for (f, st) in topo.stencils.iter().enumerate() {
            let (x0, has) = stencil_x(&m.nodes, st);
            n_boundary += usize::from(has.iter().any(|h| !h));
            let th0: [f64; 3] = std::array::from_fn(|i| reference_edge_angle(&x0, has, i));
            let fr = face_ref(&x0, has, th0);
            let mut x = x0;
            for (k, p) in x.iter_mut().enumerate() {
                let node = if st[k] == usize::MAX { 0 } else { st[k] };
                let r2 = m.nodes[node][0].powi(2) + m.nodes[node][1].powi(2);
                for c in 0..3 {
                    p[c] += amp * ((node * 3 + c) as f64 * 1.7).sin()
                        - 0.5 * amp * (-r2 / (0.1 * amp)).exp() * f64::from(u8::from(c == 2));
                }
            }
            let th: [f64; 3] = std::array::from_fn(|i| th0[i] + 0.3 * amp * (f + i) as f64);
            let sign = topo.face_edge_sign[f];
            let d = face_elastic_derivs(&x, has, th, sign, &fr, &mat);
            let j = face_elastic_derivs_jet(&x, has, th, sign, &fr, &mat);
            let (eg_only, g_only) = face_elastic_gradient(&x, has, th, sign, &fr, &mat);
            assert!((eg_only - j.e).abs() <= 1e-12 * j.e.abs());
            let gs = j.g.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            let hs = j.h.iter().flatten().fold(0.0f64, |a, b| a.max(b.abs()));
            let ee = (d.e - j.e).abs() / j.e.abs();
            let eg = (0..NDOF).fold(0.0f64, |a, k| {
                a.max((d.g[k] - j.g[k]).abs())
                    .max((g_only[k] - j.g[k]).abs())
            }) / gs;
            let eh = (0..NDOF * NDOF).fold(0.0f64, |a, k| {
                a.max((d.h[k / NDOF][k % NDOF] - j.h[k / NDOF][k % NDOF]).abs())
            }) / hs;
            worst = worst.max(ee).max(eg).max(eh);
            assert!(
                ee < 1e-12 && eg < 1e-12 && eh < 1e-12,
                "face {f}: energy {ee:e}, gradient {eg:e}, Hessian {eh:e}"
            );
        }
        assert!(n_boundary > 0);
    }
    eprintln!("closed form vs jets: worst relative difference {worst:e}");
}

#[test]
fn closed_form_volume_derivatives_match_the_jet() {
    let x = [[1.0, 0.2, 0.1], [0.1, 1.1, 0.3], [0.2, 0.1, 0.9]];
    let (a, b) = (face_volume_derivs(&x), face_volume_derivs_jet(&x));
    assert!((a.v - b.v).abs() < 1e-15);
    for k in 0..9 {
        assert!((a.g[k] - b.g[k]).abs() < 1e-15);
        for l in 0..9 {
            assert!((a.h[k][l] - b.h[k][l]).abs() < 1e-15, "{k} {l}");
        }
    }
}
