use shellindent_sim::mesh::{Mesh, Sizing};
use shellindent_sim::model::ShellModel;
use shellindent_sim::shell::Material;
use shellindent_sim::solver::{Newton, NewtonOptions};

#[test]
fn explore_pressurized() {
    let (r, t, nu, e): (f64, f64, f64, f64) = (1.0, 3e-4, 0.3, 70e9);
    let mat = Material { young: e, poisson: nu, thickness: t };
    let (y, b) = (mat.stretching(), mat.bending());
    let cfgs: Vec<Vec<f64>> = std::env::var("CFGS").unwrap().split(';').map(|c| c.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    for c in cfgs {
        let (tau, fine, rfine, cap, hmax) = (c[0], c[1], c[2], c[3], c[4]);
        let p = tau * (y * b).sqrt() / (r * r);
        let sig = p * r / 2.0;
        let disc = (1.0 - 16.0 / (tau * tau)).sqrt();
        let l_fast = (2.0 * b / (sig * (1.0 + disc))).sqrt();
        let l_slow = (2.0 * b / (sig * (1.0 - disc))).sqrt();
        let s = Sizing { h_min: l_fast / fine, h_max: l_slow / hmax, r_fine: rfine * l_fast, growth: 0.2 };
        let mesh = Mesh::cap(r, cap * l_slow / r, &s, 0);
        let mut m = ShellModel::new(mesh, mat, p);
        let edge = m.mesh.edge_ring();
        m.clamp_ring(edge);
        let pole = m.mesh.rings[0][0];
        let mut x = m.x_ref.clone();
        let mut nt = Newton::new(&m).unwrap();
        let t0 = std::time::Instant::now();
        let opts = NewtonOptions::new(p * r * r, 1e-12, s.h_min);
        let st0 = nt.solve(&m, &mut x, &opts);
        let z0 = x[3 * pole + 2];
        let f0 = -nt.gradient()[3 * pole + 2];
        let delta = 1e-3 * t;
        for c in 0..3 { m.fixed[3 * pole + c] = true; }
        x[3 * pole + 2] = z0 - delta;
        let kth = std::f64::consts::PI * p * r * disc / disc.atanh();
        let opts = NewtonOptions::new(kth * delta, 1e-7, s.h_min);
        let st = nt.solve(&m, &mut x, &opts);
        let f = -nt.gradient()[3 * pole + 2];
        println!("tau {tau} fine {fine} rfine {rfine} cap {cap} hmax {hmax}: infl {:?} {} {:.2e}, {:?} it {} {:?} nodes {} k/kth = {:.5}  (l_fast {l_fast:.3e} l_slow {l_slow:.3e} f0 {f0:.2e} dz0 {:.3e})",
            st0.status, st0.iterations, st0.residual, st.status, st.iterations, t0.elapsed(), m.n_nodes(), f / delta / kth, z0 - r);
    }
}
