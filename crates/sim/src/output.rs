//! ParaView output: ASCII VTU (unstructured grid, VTK XML format) per state and a PVD
//! collection indexed by indentation depth.
//!
//! Point data: `displacement` \[m\]. Cell data: `sigma_rr`, `sigma_tt` — meridional and hoop
//! membrane stress resultants \[N/m\] (second Piola–Kirchhoff resultant
//! `S = t (λ tr(ε) ā⁻¹ + 2μ ā⁻¹εā⁻¹)` of the Green strain `ε = (a − ā)/2`, projected on the
//! reference meridian and parallel through the face centroid), `membrane_energy_density` and
//! `bending_energy_density` \[J/m²\] per reference area.

use crate::model::ShellModel;
use std::fmt::Write as _;
use std::path::Path;

/// Per-face membrane stresses (σ_rr, σ_θθ) \[N/m\] of state `x`.
pub fn face_stresses(model: &ShellModel, x: &[f64], f: usize) -> (f64, f64) {
    let t = model.mesh.tris[f];
    let p = |i: usize| [x[3 * i], x[3 * i + 1], x[3 * i + 2]];
    let q = |i: usize| model.mesh.nodes[i];
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let (d1, d2) = (sub(p(t[1]), p(t[0])), sub(p(t[2]), p(t[0])));
    let (r1, r2) = (sub(q(t[1]), q(t[0])), sub(q(t[2]), q(t[0])));
    let r = &model.refs[f];
    let eps = [
        0.5 * (dot(d1, d1) - r.abar[0]),
        0.5 * (dot(d1, d2) - r.abar[1]),
        0.5 * (dot(d2, d2) - r.abar[2]),
    ];
    let ai = r.abar_inv;
    let e = [[eps[0], eps[1]], [eps[1], eps[2]]];
    let mut tr = 0.0;
    for a in 0..2 {
        for b in 0..2 {
            tr += ai[a][b] * e[b][a];
        }
    }
    let (lam, mu) = model.material.lame();
    let th = model.material.thickness;
    let mut s = [[0.0; 2]; 2];
    for a in 0..2 {
        for b in 0..2 {
            let mut aea = 0.0;
            for c in 0..2 {
                for d in 0..2 {
                    aea += ai[a][c] * e[c][d] * ai[d][b];
                }
            }
            s[a][b] = th * (lam * tr * ai[a][b] + 2.0 * mu * aea);
        }
    }
    let c = {
        let (a, b, cc) = (q(t[0]), q(t[1]), q(t[2]));
        [
            (a[0] + b[0] + cc[0]) / 3.0,
            (a[1] + b[1] + cc[1]) / 3.0,
            (a[2] + b[2] + cc[2]) / 3.0,
        ]
    };
    let rho = (c[0] * c[0] + c[1] * c[1]).sqrt();
    let theta = rho.atan2(c[2]);
    let phi = c[1].atan2(c[0]);
    let er = [
        theta.cos() * phi.cos(),
        theta.cos() * phi.sin(),
        -theta.sin(),
    ];
    let et = [-phi.sin(), phi.cos(), 0.0];
    let nr = [
        r1[1] * r2[2] - r1[2] * r2[1],
        r1[2] * r2[0] - r1[0] * r2[2],
        r1[0] * r2[1] - r1[1] * r2[0],
    ];
    let nn = dot(nr, nr).sqrt();
    let nr = [nr[0] / nn, nr[1] / nn, nr[2] / nn];
    let comp = |u: [f64; 3]| {
        // unit tangent of the flat reference face closest to u
        let un = dot(u, nr);
        let u = [u[0] - un * nr[0], u[1] - un * nr[1], u[2] - un * nr[2]];
        let ul = dot(u, u).sqrt();
        let u = [u[0] / ul, u[1] / ul, u[2] / ul];
        let ua = [dot(r1, u), dot(r2, u)];
        let mut v = 0.0;
        for a in 0..2 {
            for b in 0..2 {
                v += ua[a] * s[a][b] * ua[b];
            }
        }
        v
    };
    (comp(er), comp(et))
}

/// Writes the state `x` of `model` as an ASCII VTU file (atomically: a reader never sees half of it).
pub fn write_vtu(path: &Path, model: &ShellModel, x: &[f64]) -> std::io::Result<()> {
    let n = model.n_nodes();
    let nt = model.mesh.tris.len();
    let mut s = String::with_capacity(200 * n);
    let _ = writeln!(s, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        s,
        "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">"
    );
    let _ = writeln!(
        s,
        "<UnstructuredGrid><Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{nt}\">"
    );
    let _ = writeln!(
        s,
        "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">"
    );
    for i in 0..n {
        let _ = writeln!(
            s,
            "{:.12e} {:.12e} {:.12e}",
            x[3 * i],
            x[3 * i + 1],
            x[3 * i + 2]
        );
    }
    let _ = writeln!(s, "</DataArray></Points>");
    let _ = writeln!(
        s,
        "<Cells><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">"
    );
    for t in &model.mesh.tris {
        let _ = writeln!(s, "{} {} {}", t[0], t[1], t[2]);
    }
    let _ = writeln!(
        s,
        "</DataArray><DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">"
    );
    for k in 0..nt {
        let _ = writeln!(s, "{}", 3 * (k + 1));
    }
    let _ = writeln!(
        s,
        "</DataArray><DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">"
    );
    for _ in 0..nt {
        let _ = writeln!(s, "5");
    }
    let _ = writeln!(s, "</DataArray></Cells>");
    let _ = writeln!(s, "<PointData Vectors=\"displacement\"><DataArray type=\"Float64\" Name=\"displacement\" NumberOfComponents=\"3\" format=\"ascii\">");
    for i in 0..n {
        let p = model.mesh.nodes[i];
        let _ = writeln!(
            s,
            "{:.12e} {:.12e} {:.12e}",
            x[3 * i] - p[0],
            x[3 * i + 1] - p[1],
            x[3 * i + 2] - p[2]
        );
    }
    let _ = writeln!(s, "</DataArray></PointData>");
    let _ = writeln!(s, "<CellData>");
    let mut cols: [Vec<f64>; 4] = Default::default();
    for f in 0..nt {
        let (srr, stt) = face_stresses(model, x, f);
        let (wm, wb, _) = model.face_terms(x, f);
        let a = model.refs[f].area;
        cols[0].push(srr);
        cols[1].push(stt);
        cols[2].push(wm / a);
        cols[3].push(wb / a);
    }
    for (name, col) in [
        "sigma_rr",
        "sigma_tt",
        "membrane_energy_density",
        "bending_energy_density",
    ]
    .iter()
    .zip(&cols)
    {
        let _ = writeln!(
            s,
            "<DataArray type=\"Float64\" Name=\"{name}\" format=\"ascii\">"
        );
        for v in col {
            let _ = writeln!(s, "{v:.9e}");
        }
        let _ = writeln!(s, "</DataArray>");
    }
    let _ = writeln!(s, "</CellData></Piece></UnstructuredGrid></VTKFile>");
    shellindent_files::write_atomic(path, s.as_bytes())
}

/// Writes a PVD collection: `(time, file name relative to the PVD)` entries (atomically).
pub fn write_pvd(path: &Path, entries: &[(f64, String)]) -> std::io::Result<()> {
    let mut s = String::new();
    let _ = writeln!(s, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        s,
        "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\"><Collection>"
    );
    for (t, f) in entries {
        let _ = writeln!(
            s,
            "<DataSet timestep=\"{t:.9e}\" group=\"\" part=\"0\" file=\"{f}\"/>"
        );
    }
    let _ = writeln!(s, "</Collection></VTKFile>");
    shellindent_files::write_atomic(path, s.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{Mesh, Sizing};
    use crate::shell::Material;

    /// Uniform expansion by (1+ε): σ_rr = σ_θθ = Y(ε+ε²/2)/(1−ν) (equibiaxial plane stress).
    #[test]
    fn stresses_of_uniform_expansion_and_vtu_is_written() {
        let mesh = Mesh::cap(1.0, 0.5, &Sizing::uniform(0.1), 0);
        let mat = Material {
            young: 2.0,
            poisson: 0.3,
            thickness: 0.01,
        };
        let m = ShellModel::new(mesh, mat, 0.0);
        let eps = 1e-3;
        let mut x = m.x_ref.clone();
        for v in x.iter_mut().take(3 * m.n_nodes()) {
            *v *= 1.0 + eps;
        }
        let exact = mat.stretching() * (eps + 0.5 * eps * eps) / (1.0 - mat.poisson);
        for f in 0..m.mesh.tris.len() {
            let (a, b) = face_stresses(&m, &x, f);
            assert!(
                (a / exact - 1.0).abs() < 1e-9 && (b / exact - 1.0).abs() < 1e-9,
                "{a} {b} {exact}"
            );
        }
        let dir = std::env::temp_dir().join(format!("shellindent-vtu-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("tmp dir");
        write_vtu(&dir.join("s.vtu"), &m, &x).expect("vtu");
        write_pvd(&dir.join("s.pvd"), &[(0.0, "s.vtu".into())]).expect("pvd");
        let text = std::fs::read_to_string(dir.join("s.vtu")).expect("read");
        assert!(
            text.contains("NumberOfCells")
                && text.contains("sigma_tt")
                && text.trim_end().ends_with("</VTKFile>")
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}
