//! Shared set-ups of the verification problems (closed-form references in the doc comments).

use shellindent_sim::config::{EdgeCondition, SimConfig};
use shellindent_sim::mesh::{Mesh, Sizing};
use shellindent_sim::model::ShellModel;
use shellindent_sim::run::{run, RunResult};
use shellindent_sim::shell::Material;
use shellindent_sim::solver::{Newton, NewtonOptions};

pub fn quiet(cfg: &SimConfig) -> RunResult {
    run(cfg, None, &mut |_| {}).expect("run succeeds")
}

/// Bending length ℓ_b = (B R² / Y)^{1/4} = √(Rt) / (12(1−ν²))^{1/4}.
pub fn bending_length(r: f64, t: f64, nu: f64) -> f64 {
    (r * t).sqrt() / (12.0 * (1.0 - nu * nu)).powf(0.25)
}

/// Reissner stiffness ratio k_num/k_R and node count for a clamped cap of radius
/// `cap_lb` ℓ_b, h_min = ℓ_b/`fine`, h_max = `hmax_lb` ℓ_b.
pub fn reissner_k(cap_lb: f64, fine: f64, hmax_lb: f64) -> (f64, usize) {
    let (r, t, nu) = (1.0, 3e-4, 0.3);
    let lb = bending_length(r, t, nu);
    let mut cfg = SimConfig::default();
    cfg.shell.pressure = 0.0;
    cfg.shell.thickness = t;
    cfg.mesh.cap_angle = cap_lb * lb / r;
    cfg.mesh.h_min = lb / fine;
    cfg.mesh.r_fine = lb;
    cfg.mesh.h_max = lb * hmax_lb;
    cfg.mesh.edge = EdgeCondition::Clamped;
    cfg.indent.depth = 1e-2 * t;
    cfg.indent.steps = 1;
    cfg.solver.rtol = 1e-13;
    cfg.solver.stagnation_rtol = 1e-10;
    let res = quiet(&cfg);
    let q = res.model.mesh.quality();
    assert!(q.min_angle_deg >= 25.0, "graded cap quality {q:?}");
    let last = res.steps.last().expect("steps");
    // converged, or stagnated at round-off at a minimum (rtol 1e-13 is at the floor)
    assert!(last.stats.at_stable_equilibrium(), "{:?}", last.stats);
    let e = cfg.shell.young;
    let k_reissner = 4.0 * e * t * t / (r * (3.0 * (1.0 - nu * nu)).sqrt());
    (last.force / last.depth / k_reissner, res.model.n_nodes())
}

/// Pressurized linear stiffness k = π p R √(1−16/τ²) / artanh √(1−16/τ²)
/// (Vella, Ajdari, Vaziri & Boudaoud, PRL 109, 144302, 2012), τ = pR²/√(YB).
pub fn pressurized_k(tau: f64, fine: f64, cap_slow: f64, hmax_slow: f64) -> (f64, usize, f64) {
    pressurized_k_at(tau, fine, cap_slow, hmax_slow, 1e-3)
}

/// As [`pressurized_k`] at depth `depth_t` times the thickness.
pub fn pressurized_k_at(
    tau: f64,
    fine: f64,
    cap_slow: f64,
    hmax_slow: f64,
    depth_t: f64,
) -> (f64, usize, f64) {
    let mut cfg = SimConfig::default();
    let mat = Material {
        young: cfg.shell.young,
        poisson: cfg.shell.poisson,
        thickness: cfg.shell.thickness,
    };
    let (y, b, r) = (mat.stretching(), mat.bending(), cfg.shell.radius);
    let p = tau * (y * b).sqrt() / (r * r);
    cfg.shell.pressure = p;
    let sig = p * r / 2.0;
    let disc = (1.0 - 16.0 / (tau * tau)).sqrt();
    // decay lengths of the linearized pressurized shallow shell
    let l_fast = (2.0 * b / (sig * (1.0 + disc))).sqrt();
    let l_slow = (2.0 * b / (sig * (1.0 - disc))).sqrt();
    cfg.mesh.cap_angle = cap_slow * l_slow / r;
    cfg.mesh.h_min = l_fast / fine;
    cfg.mesh.r_fine = 3.0 * l_fast;
    cfg.mesh.h_max = l_slow * hmax_slow;
    cfg.mesh.edge = EdgeCondition::Clamped;
    cfg.mesh.edge_follows_inflation = true;
    cfg.indent.depth = depth_t * mat.thickness;
    cfg.indent.steps = 1;
    cfg.solver.rtol = 1e-13;
    cfg.solver.stagnation_rtol = 1e-10;
    let res = quiet(&cfg);
    let q = res.model.mesh.quality();
    assert!(q.min_angle_deg >= 25.0, "graded cap quality {q:?}");
    let last = res.steps.last().expect("steps");
    // converged, or stagnated at round-off at a minimum (rtol 1e-13 is at the floor)
    assert!(last.stats.at_stable_equilibrium(), "{:?}", last.stats);
    let k = std::f64::consts::PI * p * r * disc / disc.atanh();
    // inflation of the cap is uniform: pole moved by ΔR
    let pole = res.model.mesh.rings[0][0];
    let dz = res.checkpoint.z_inflated - r;
    let dr = p * r * r * (1.0 - mat.poisson) / (2.0 * y);
    (
        last.force / last.depth / k,
        res.model.n_nodes(),
        dz / dr - 1.0 + 0.0 * pole as f64,
    )
}

/// Pinched hemisphere with an 18° hole (MacNeal & Harder, Finite Elem. Anal. Des. 1, 1985):
/// R = 10, t = 0.04, E = 6.825e7, ν = 0.3, four alternating radial loads of 2 on the
/// equator, all edges free; reference radial displacement under the load 0.094
/// (MacNeal & Harder's value; 0.0924 is also quoted, e.g. by Belytschko et al. 1985).
/// Solved in the linear regime (loads scaled by 1e-3, displacement scaled back).
pub fn pinched_hemisphere(h: f64) -> (f64, usize) {
    let r = 10.0;
    let mesh = Mesh::zone(
        r,
        18f64.to_radians(),
        90f64.to_radians(),
        &Sizing::uniform(h),
    );
    let mat = Material {
        young: 6.825e7,
        poisson: 0.3,
        thickness: 0.04,
    };
    let mut m = ShellModel::new(mesh, mat, 0.0);
    let eq = m.mesh.rings.last().expect("rings").clone();
    let nq = eq.len() / 4;
    let (a, b, c, d) = (eq[0], eq[nq], eq[2 * nq], eq[3 * nq]);
    let scale = 1e-3;
    let f = 2.0 * scale;
    m.point_loads = vec![
        (a, [f, 0.0, 0.0]),
        (c, [-f, 0.0, 0.0]),
        (b, [0.0, -f, 0.0]),
        (d, [0.0, f, 0.0]),
    ];
    // 3-2-1 support on the free top edge (statically determinate: zero reactions)
    let top = m.mesh.rings[0].clone();
    let tq = top.len() / 4;
    let (p1, p3, p2) = (top[0], top[tq], top[2 * tq]);
    for dof in [
        3 * p1,
        3 * p1 + 1,
        3 * p1 + 2,
        3 * p2 + 1,
        3 * p2 + 2,
        3 * p3 + 2,
    ] {
        m.fixed[dof] = true;
    }
    let mut x = m.x_ref.clone();
    let mut nt = Newton::new(&m).expect("factorizer");
    let st = nt.solve(&m, &mut x, &NewtonOptions::new(f, 1e-9, h));
    // this linear problem stops at its round-off floor (measured: Stagnated at 4.0e-6 of the
    // applied force after 5 iterations, 11280 nodes): accepted here as such, with the state
    // stable; the run protocol never accepts a stagnated step
    let floor = st.status == shellindent_sim::solver::NewtonStatus::Stagnated && st.residual < 1e-5;
    assert!((st.status.is_success() || floor) && st.stable, "{st:?}");
    let u = 0.5 * ((x[3 * a] - x[3 * c]) - (m.x_ref[3 * a] - m.x_ref[3 * c])) / scale;
    (u, m.n_nodes())
}
