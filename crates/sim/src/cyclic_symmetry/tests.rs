use super::*;
use crate::mesh::{Mesh, Sizing};
use crate::shell::Material;
use crate::shell::Topology;
use crate::solver::{Newton, NewtonOptions};

fn graded() -> Sizing {
    Sizing {
        h_min: 0.03,
        h_max: 0.12,
        r_fine: 0.15,
        growth: 0.2,
    }
}

/// Smallest angle of the faces whose nodes all lie on rings of at least `n_min` nodes, and
/// of the faces that touch the pole [deg].
fn angles(mesh: &Mesh, n_min: usize) -> (f64, f64) {
    let pole = mesh.rings[0][0];
    let mut count = vec![0; mesh.nodes.len()];
    for r in &mesh.rings {
        r.iter().for_each(|&i| count[i] = r.len());
    }
    let (mut away, mut fan) = (f64::INFINITY, f64::INFINITY);
    for t in &mesh.tris {
        let p = t.map(|i| mesh.nodes[i]);
        for i in 0..3 {
            let a: [f64; 3] = std::array::from_fn(|c| p[(i + 1) % 3][c] - p[i][c]);
            let b: [f64; 3] = std::array::from_fn(|c| p[(i + 2) % 3][c] - p[i][c]);
            let na = a.iter().map(|v| v * v).sum::<f64>().sqrt();
            let nb = b.iter().map(|v| v * v).sum::<f64>().sqrt();
            let d: f64 = (0..3).map(|c| a[c] * b[c]).sum();
            let ang = (d / (na * nb)).clamp(-1.0, 1.0).acos().to_degrees();
            if t.contains(&pole) {
                fan = fan.min(ang);
            } else if t.iter().all(|&v| count[v] >= n_min) {
                away = away.min(ang);
            }
        }
    }
    (away, fan)
}

/// The rotation by 2π/m maps nodes, faces and edges onto themselves by index, has order m
/// (m applications give the identity and no fewer, off the axis), and the mesh keeps the
/// ring mesh's angle bound (25°) on the rings of at least 2m nodes; nearer the pole the
/// rounding up to m nodes squeezes the triangles (the pole fan has 360°/n_1 at the pole).
#[test]
fn rotation_maps_the_mesh_onto_itself() {
    for m in [3usize, 7, 12, 19] {
        let mesh = Mesh::cap_cyclic(1.0, 0.8, &graded(), 2, m);
        let topo = Topology::new(&mesh.tris);
        let sym = CyclicSymmetry::new(&mesh, &topo, m).expect("symmetric");
        for (k, ring) in mesh.rings.iter().enumerate() {
            assert!(ring.len() == 1 || ring.len() % m == 0, "ring {k}");
        }
        let perm = |img: &[usize]| {
            let mut seen = vec![false; img.len()];
            img.iter().for_each(|&i| seen[i] = true);
            seen.iter().all(|&s| s)
        };
        assert!(perm(&sym.node_image) && perm(&sym.face_image) && perm(&sym.edge_image));
        // order m
        let pow = |img: &[usize], i: usize, k: usize| (0..k).fold(i, |j, _| img[j]);
        for i in 0..mesh.nodes.len() {
            assert_eq!(pow(&sym.node_image, i, m), i);
            if mesh.nodes[i][0].abs() + mesh.nodes[i][1].abs() > 1e-12 {
                assert!((1..m).all(|k| pow(&sym.node_image, i, k) != i));
            }
        }
        for f in 0..mesh.tris.len() {
            assert_eq!(pow(&sym.face_image, f, m), f);
            assert!((1..m).all(|k| pow(&sym.face_image, f, k) != f));
            // the image face is the rotated face
            let img = mesh.tris[f].map(|v| sym.node_image[v]);
            let g = mesh.tris[sym.face_image[f]];
            assert!((0..3).any(|s| (0..3).all(|i| g[(i + s) % 3] == img[i])));
        }
        for e in 0..topo.edges.len() {
            assert_eq!(pow(&sym.edge_image, e, m), e);
            let ed = topo.edges[e];
            let (a, b) = (sym.node_image[ed[0]], sym.node_image[ed[1]]);
            assert_eq!(topo.edges[sym.edge_image[e]], [a.min(b), a.max(b)]);
            assert_eq!(sym.edge_sign[e], if a < b { 1.0 } else { -1.0 });
        }
        let (away, fan) = angles(&mesh, 2 * m);
        let (inner, _) = angles(&mesh, 0);
        assert!(away >= 25.0, "m = {m}: {away}° away from the pole");
        let n1 = mesh.rings[1].len() as f64;
        assert!(
            (fan - (360.0 / n1).min(90.0 - 180.0 / n1)).abs() < 0.1,
            "m = {m}: pole fan {fan}°"
        );
        eprintln!(
            "m = {m}: {} nodes, {away:.1}° on rings of >= 2m nodes, {inner:.1}° inside, fan {fan:.1}°",
            mesh.nodes.len()
        );
        // the same rings as the unsymmetric mesh: only the counts are rounded
        let plain = Mesh::cap(1.0, 0.8, &graded(), 2);
        assert_eq!(plain.ring_s, mesh.ring_s);
        for (a, b) in plain.rings.iter().zip(&mesh.rings).skip(1) {
            let n = a.len() as f64 / m as f64;
            assert_eq!(b.len(), (n.round().max(1.0) as usize) * m);
        }
    }
}

/// One-line errors: m < 2, and a mesh whose rings cannot carry m sectors.
#[test]
fn unsymmetric_meshes_are_refused() {
    let mesh = Mesh::cap_cyclic(1.0, 0.8, &graded(), 2, 6);
    let topo = Topology::new(&mesh.tris);
    let e = CyclicSymmetry::new(&mesh, &topo, 1).expect_err("m = 1");
    assert!(e.contains("m >= 2") && !e.contains('\n'), "{e}");
    let e = CyclicSymmetry::new(&mesh, &topo, 4).expect_err("m = 4 on a 6-fold mesh");
    assert!(e.contains("not a multiple of 4"), "{e}");
    let plain = Mesh::cap(1.0, 0.8, &graded(), 2);
    let topo = Topology::new(&plain.tris);
    assert!(CyclicSymmetry::new(&plain, &topo, 5).is_err());
}

/// A pressurized cap clamped at its edge, indented at the pole by a point (pole fixed).
fn shell(m: usize, h: f64) -> ShellModel {
    let mesh = Mesh::cap_cyclic(1.0, 0.6, &Sizing::uniform(h), 2, m);
    let mat = Material {
        young: 1.0,
        poisson: 0.3,
        thickness: 0.01,
    };
    let mut model = ShellModel::new(mesh, mat, 2e-4);
    let e = model.mesh.edge_ring();
    model.clamp_ring(e);
    for g in e + 1..model.mesh.rings.len() {
        model.clamp_ring(g);
    }
    model.fixed[0] = true;
    model.fixed[1] = true;
    model
}

/// A symmetric state: the master DOFs perturbed by a deterministic pseudo-random field.
fn symmetric_state(c: &CyclicModel, amp: f64) -> Vec<f64> {
    let mut q = c.x_ref.clone();
    for (d, v) in q.iter_mut().enumerate() {
        if !c.fixed[d] {
            *v += amp * ((d as f64 * 0.754_877_666).fract() - 0.5 + (d as f64 * 1.7).sin());
        }
    }
    q
}

/// (a) The reduced gradient and Hessian against central differences of the reduced energy
/// (error falling as ε²), and (b) the reduced energy against the whole shell's energy at the
/// expanded state, the reduced gradient against the whole shell's summed over each orbit.
#[test]
fn reduced_derivatives_and_energy_match() {
    let m = 5;
    let c = CyclicModel::new(shell(m, 0.12), m).expect("reduction");
    let q = symmetric_state(&c, 3e-3);
    let n = c.ndof();
    let mut g = vec![0.0; n];
    let mut h = vec![0.0; c.pattern.nnz()];
    let (e, _) = c.assemble(&q, &mut g, &mut h);
    let (e2, _) = c.energy(&q);
    let x = c.expand(&q);
    let (ef, _) = c.full.energy(&x);
    assert!((e - ef).abs() < 1e-12 * ef.abs(), "{e} vs full {ef}");
    assert!((e2 - ef).abs() < 1e-12 * ef.abs(), "{e2} vs full {ef}");
    let mut gf = vec![0.0; c.full.ndof()];
    let mut hf = vec![0.0; c.full.pattern.nnz()];
    c.full.assemble(&x, &mut gf, &mut hf);
    let gs = g.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let nr = c.master_nodes.len();
    let nn = c.full.n_nodes();
    for (r, &i) in c.master_nodes.iter().enumerate() {
        for k in (0..3).filter(|&k| !c.fixed[3 * r + k]) {
            let want = c.orbit[r] * gf[3 * i + k];
            assert!((g[3 * r + k] - want).abs() < 1e-10 * gs, "node {i}");
        }
    }
    for (r, &ed) in c.master_edges.iter().enumerate() {
        if c.fixed[3 * nr + r] {
            continue;
        }
        let want = m as f64 * gf[3 * nn + ed];
        assert!((g[3 * nr + r] - want).abs() < 1e-10 * gs, "edge {ed}");
    }
    // dense reduced Hessian
    let mut hd = vec![vec![0.0; n]; n];
    for j in 0..n {
        for p in c.pattern.col_ptr[j]..c.pattern.col_ptr[j + 1] {
            let i = c.pattern.row_idx[p];
            hd[i][j] = h[p];
            hd[j][i] = h[p];
        }
    }
    let free: Vec<usize> = (0..n).filter(|&d| !c.fixed[d]).step_by(3).collect();
    let mut errs = vec![];
    for eps in [2e-5, 1e-5] {
        let (mut eg, mut eh): (f64, f64) = (0.0, 0.0);
        for &k in &free {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[k] += eps;
            qm[k] -= eps;
            let fd = (c.energy(&qp).0 - c.energy(&qm).0) / (2.0 * eps);
            eg = eg.max((fd - g[k]).abs());
            let (mut gp, mut gm) = (vec![0.0; n], vec![0.0; n]);
            let mut hh = vec![0.0; c.pattern.nnz()];
            c.assemble(&qp, &mut gp, &mut hh);
            c.assemble(&qm, &mut gm, &mut hh);
            for l in 0..n {
                if !c.fixed[l] {
                    eh = eh.max(((gp[l] - gm[l]) / (2.0 * eps) - hd[l][k]).abs());
                }
            }
        }
        errs.push((eg, eh));
    }
    let hs = (0..n).map(|d| hd[d][d].abs()).fold(0.0, f64::max);
    assert!(
        errs[0].0 < 1e-6 * gs && errs[0].1 < 1e-6 * hs,
        "{errs:?} {gs} {hs}"
    );
    let (rg, rh) = (errs[0].0 / errs[1].0, errs[0].1 / errs[1].1);
    assert!(rg > 3.0 && rg < 5.0 && rh > 3.0 && rh < 5.0, "{errs:?}");
}

fn indent(model: &mut dyn FnMut(f64) -> f64, depths: &[f64]) -> Vec<f64> {
    depths.iter().map(|&d| model(d)).collect()
}

/// (c) Below the onset the sector reproduces the whole symmetric mesh's force–depth curve
/// (axisymmetric states are m-symmetric) to 1e-8 relative, at a fraction of the unknowns.
#[test]
fn sector_force_equals_the_whole_shell_below_the_onset() {
    let m = 6;
    let depths = [0.0, 0.004, 0.008, 0.012];
    let opt = NewtonOptions::new(2e-4, 1e-12, 0.05);
    let full = shell(m, 0.05);
    let pole = full.mesh.rings[0][0];
    let mut c = CyclicModel::new(full.clone(), m).expect("reduction");
    // whole shell
    let mut fm = full.clone();
    fm.fixed[3 * pole + 2] = true;
    let mut newton = Newton::new(&fm).expect("symbolic");
    let mut x = fm.x_ref.clone();
    let z0 = x[3 * pole + 2];
    let f_full = indent(
        &mut |d| {
            x[3 * pole + 2] = z0 - d;
            let st = newton.solve(&fm, &mut x, &opt);
            assert!(st.at_stable_equilibrium(), "{st:?}");
            -newton.gradient()[3 * pole + 2]
        },
        &depths,
    );
    // sector
    c.full.fixed[3 * pole + 2] = true;
    c.refresh_constraints();
    let mut newton = Newton::new(&c).expect("symbolic");
    let mut q = c.x_ref.clone();
    let rp = c.reduced_node(pole);
    let f_sector = indent(
        &mut |d| {
            q[3 * rp + 2] = z0 - d;
            let st = newton.solve(&c, &mut q, &opt);
            assert!(st.at_stable_equilibrium(), "{st:?}");
            c.axial_force(newton.gradient(), pole)
        },
        &depths,
    );
    assert!(
        c.ndof() * (m - 1) < fm.ndof(),
        "{} vs {}",
        c.ndof(),
        fm.ndof()
    );
    let scale = f_full.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    assert!(scale > 0.0);
    for (a, b) in f_full.iter().zip(&f_sector).skip(1) {
        assert!(
            (a - b).abs() <= 1e-8 * a.abs(),
            "{f_full:?} vs {f_sector:?}"
        );
    }
}

/// (d) The reduced Hessian's lowest eigenpair (metric: the lumped metric summed over each
/// orbit) is an eigenpair of the whole shell's Hessian whose mode lives in the symmetric
/// subspace: expanded, `H v = λ M v` on the whole mesh, and its azimuthal number is a
/// multiple of m. So the reduced onset is the full model's crossing of that mode.
#[test]
fn reduced_eigenpair_is_a_whole_shell_eigenpair() {
    let m = 4;
    let full = shell(m, 0.06);
    let mut c = CyclicModel::new(full, m).expect("reduction");
    let q = symmetric_state(&c, 2e-3);
    let n = c.ndof();
    let mut g = vec![0.0; n];
    let mut h = vec![0.0; c.pattern.nnz()];
    c.assemble(&q, &mut g, &mut h);
    let mf = crate::modes::lumped_metric(&c.full);
    let metric = c.lumped_metric();
    let mut fact = crate::solver::Factorizer::new(&c).expect("symbolic");
    let opts = crate::modes::EigenOptions {
        count: 2,
        ..Default::default()
    };
    let ep = crate::modes::lowest_eigenpairs(&c, &mut fact, &h, &metric, &opts).expect("eig");
    let lam = ep.values[0];
    // the whole shell's Hessian at the expanded state
    c.refresh_constraints();
    let x = c.expand(&q);
    let mut gf = vec![0.0; c.full.ndof()];
    let mut hf = vec![0.0; c.full.pattern.nnz()];
    c.full.assemble(&x, &mut gf, &mut hf);
    let mut v = c.expand(&ep.vectors[0]);
    // positions of the expansion include no reference: the mode is linear, expand rotates
    for d in 0..v.len() {
        if c.full.fixed[d] {
            v[d] = 0.0;
        }
    }
    let mut hv = vec![0.0; v.len()];
    c.full.pattern.sym_matvec(&hf, &v, &mut hv);
    let (mut r, mut s) = (0.0f64, 0.0f64);
    for d in 0..v.len() {
        if !c.full.fixed[d] {
            r = r.max((hv[d] - lam * mf[d] * v[d]).abs());
            s = s.max((lam * mf[d] * v[d]).abs());
        }
    }
    assert!(r < 1e-6 * s, "residual {r} against {s}, λ = {lam}");
    let (mode, _) = crate::stability::azimuthal_number(&c.full, &v).expect("mode");
    assert!(mode % m == 0, "mode m = {mode}");
    // and it is among the whole shell's lowest eigenvalues
    let mut ff = crate::solver::Factorizer::new(&c.full).expect("symbolic");
    let all = crate::modes::lowest_eigenpairs(
        &c.full,
        &mut ff,
        &hf,
        &mf,
        &crate::modes::EigenOptions {
            count: 12,
            ..Default::default()
        },
    )
    .expect("full eig");
    let near = all
        .values
        .iter()
        .map(|l| (l - lam).abs())
        .fold(f64::INFINITY, f64::min);
    assert!(near < 1e-6 * lam.abs(), "λ = {lam}, full {:?}", all.values);
}
