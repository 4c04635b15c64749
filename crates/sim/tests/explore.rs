use shellindent_sim::mesh::{Mesh, Sizing};
use shellindent_sim::model::ShellModel;
use shellindent_sim::shell::Material;
use shellindent_sim::solver::{Newton, NewtonOptions};

#[test]
fn explore_reissner() {
    let (r, t, nu): (f64, f64, f64) = (1.0, 1e-3, 0.3);
    let lb = (r * t).sqrt() / (12.0f64 * (1.0 - nu * nu)).powf(0.25);
    let cfgs: Vec<(f64, f64, f64, f64)> = std::env::var("CFGS").unwrap().split(';').map(|c| {
        let v: Vec<f64> = c.split(',').map(|x| x.parse().unwrap()).collect(); (v[0], v[1], v[2], v[3]) }).collect();
    for (fine, hmax, cap, rfine) in cfgs {
        let s = Sizing { h_min: lb / fine, h_max: lb / hmax, r_fine: rfine * lb, growth: 0.2 };
        let mesh = Mesh::cap(r, cap * lb, &s, 0);
        let mat = Material { young: 1.0, poisson: nu, thickness: t };
        let mut m = ShellModel::new(mesh, mat, 0.0);
        let edge = m.mesh.edge_ring();
        m.clamp_ring(edge);
        let pole = m.mesh.rings[0][0];
        let delta = 1e-3 * t;
        for c in 0..3 { m.fixed[3 * pole + c] = true; }
        let mut x = m.x_ref.clone();
        x[3 * pole + 2] -= delta;
        let k = 4.0 * t * t / (r * (3.0 * (1.0 - nu * nu)).sqrt());
        let mut nt = Newton::new(&m).unwrap();
        let t0 = std::time::Instant::now();
        let st = nt.solve(&m, &mut x, &NewtonOptions::new(k * delta, 1e-9, lb));
        let f = -nt.gradient()[3 * pole + 2];
        println!("fine {fine} hmax {hmax} cap {cap} rfine {rfine}: {:?} it {} {:?} nodes {} k_num/k = {:.5}", st.status, st.iterations, t0.elapsed(), m.n_nodes(), f / delta / k);
    }
}
