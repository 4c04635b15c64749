//! Where the time of a load step goes: builds the model of a simulation config, inflates it
//! (one Newton solve), then times each phase of a Newton iteration separately at the
//! inflated state: the element derivatives alone (all faces, in parallel, no scatter; the
//! closed-form route and the nested-jet reference of `element`), the
//! whole assembly (derivatives + serial scatter into the Hessian pattern), an energy
//! evaluation (one line-search trial), the numeric Cholesky factorization, one triangular
//! solve, and the stability analysis (lowest eigenpairs by shift-invert Lanczos). Then the
//! fill-reducing orderings side by side on the same Hessian: symbolic analysis, factor
//! entries and numeric factorization with the geometric nested dissection and with METIS.
//!
//! `cargo run -p shellindent-sim --release --example step_phases -- CONFIG.toml [repeats]`
//!
//! Timings are wall-clock medians of `repeats` (default 3) runs; they depend on the load of
//! the machine (report `uptime` beside them).

use rayon::prelude::*;
use shellindent_sim::config::SimConfig;
use shellindent_sim::element::{
    face_elastic_derivs, face_elastic_derivs_jet, face_elastic_gradient, ElementDerivs,
};
use shellindent_sim::model::stencil_positions;
use shellindent_sim::modes::lumped_metric;
use shellindent_sim::run::build_model;
use shellindent_sim::shell::{FaceRef, Material};
use shellindent_sim::solver::{Factorizer, Newton, NewtonOptions, Ordering};
use shellindent_sim::stability::analyse;
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

fn time(repeats: usize, mut f: impl FnMut()) -> f64 {
    median(
        (0..repeats)
            .map(|_| {
                let t = Instant::now();
                f();
                t.elapsed().as_secs_f64()
            })
            .collect(),
    )
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let Some(path) = args.get(1) else {
        eprintln!("usage: step_phases CONFIG.toml [repeats]");
        std::process::exit(2);
    };
    let repeats: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(3).max(1);
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("cannot read {path}: {e}");
            std::process::exit(1);
        }
    };
    let cfg = match SimConfig::from_toml_str(&text) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    let t = Instant::now();
    let (model, _pole, mut x) = match build_model(&cfg) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    let t_build = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let mut newton = match Newton::new(&model) {
        Ok(n) => n,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    let t_symbolic = t.elapsed().as_secs_f64();
    println!(
        "nodes {}  faces {}  dofs {}  Hessian nnz {}  factor nnz {}  threads {}",
        model.n_nodes(),
        model.topo.stencils.len(),
        model.ndof(),
        model.pattern.nnz(),
        newton.fact.factor_nnz(),
        rayon::current_num_threads()
    );
    println!("mesh+model {t_build:.3} s, symbolic analysis {t_symbolic:.3} s");
    let s = &cfg.shell;
    let opts = NewtonOptions {
        force_scale: s.pressure * s.radius * s.radius,
        rtol: cfg.solver.rtol,
        moment_arm: cfg.mesh.h_min,
        max_iter: cfg.solver.max_iter,
        stagnation_tol: cfg.solver.stagnation_rtol,
        follow_saddle: false,
        cg_iterations: cfg.solver.cg_iterations,
        refactorization: Default::default(),
    };
    let t = Instant::now();
    let st = newton.solve(&model, &mut x, &opts);
    println!(
        "inflation solve {:.3} s: {:?} after {} iterations, {} factorizations",
        t.elapsed().as_secs_f64(),
        st.status,
        st.iterations,
        st.factorizations
    );
    let nf = model.topo.stencils.len();
    let nn = model.n_nodes();
    type Derivs =
        fn(&[[f64; 3]; 6], [bool; 3], [f64; 3], [f64; 3], &FaceRef, &Material) -> ElementDerivs;
    let derivs_time = |derivs: Derivs| {
        time(repeats, || {
            let e: f64 = (0..nf)
                .into_par_iter()
                .with_min_len(64)
                .map(|f| {
                    let st = &model.topo.stencils[f];
                    let (p, has) = stencil_positions(&model.mesh.nodes, st);
                    let mut p = p;
                    for k in 0..6 {
                        if st[k] != usize::MAX {
                            for c in 0..3 {
                                p[k][c] = x[3 * st[k] + c];
                            }
                        }
                    }
                    let sign = model.topo.face_edge_sign[f];
                    let th: [f64; 3] =
                        std::array::from_fn(|i| sign[i] * x[3 * nn + model.topo.face_edges[f][i]]);
                    derivs(&p, has, th, sign, &model.refs[f], &model.material).e
                })
                .sum();
            std::hint::black_box(e);
        })
    };
    fn gradient_only(
        x: &[[f64; 3]; 6],
        has: [bool; 3],
        th: [f64; 3],
        sign: [f64; 3],
        r: &FaceRef,
        mat: &Material,
    ) -> ElementDerivs {
        let (e, g) = face_elastic_gradient(x, has, th, sign, r, mat);
        let mut d = ElementDerivs {
            e,
            g: [0.0; 21],
            h: [[0.0; 21]; 21],
        };
        d.g = g;
        d
    }
    let t_gradient = derivs_time(gradient_only);
    let t_derivs = derivs_time(face_elastic_derivs);
    let t_jets = derivs_time(face_elastic_derivs_jet);
    let mut g = vec![0.0; x.len()];
    let mut h = vec![0.0; model.pattern.nnz()];
    let t_assemble = time(repeats, || {
        model.assemble(&x, &mut g, &mut h);
    });
    let t_energy = time(repeats, || {
        std::hint::black_box(model.energy(&x));
    });
    let t_fact = time(repeats, || {
        newton.fact.factorize(&model, &h);
    });
    let mut rhs = g.clone();
    let t_solve = time(repeats, || {
        rhs.copy_from_slice(&g);
        newton.fact.solve(&mut rhs);
    });
    let metric = lumped_metric(&model);
    let mut steps = 0;
    let t_eigen = time(1, || {
        if let Ok((s, _)) = analyse(
            &model,
            &mut newton.fact,
            &h,
            &metric,
            cfg.stability.eigenpairs,
            false,
        ) {
            steps = s.lanczos_steps;
        }
    });
    println!("phase                         time [s]");
    println!(
        "element derivatives, jets   {t_jets:10.4}   ({:.3} µs per face and core)",
        t_jets * 1e6 * rayon::current_num_threads() as f64 / nf as f64
    );
    println!(
        "element gradient only       {t_gradient:10.4}   ({:.3} µs per face and core, incl. a zeroed Hessian)",
        t_gradient * 1e6 * rayon::current_num_threads() as f64 / nf as f64
    );
    println!(
        "element derivatives (par.)  {t_derivs:10.4}   ({:.3} µs per face and core; {:.2}x faster than the jets)",
        t_derivs * 1e6 * rayon::current_num_threads() as f64 / nf as f64,
        t_jets / t_derivs
    );
    println!(
        "assembly (derivs + scatter) {t_assemble:10.4}   scatter ≈ {:.4}",
        t_assemble - t_derivs
    );
    println!("energy (one line-search try){t_energy:10.4}");
    println!("numeric factorization       {t_fact:10.4}");
    println!("triangular solve            {t_solve:10.4}");
    println!("stability analysis          {t_eigen:10.4}   ({steps} Lanczos steps)");
    println!(
        "Newton iteration (asm + fact + solve + 1 energy) ≈ {:.4} s",
        t_assemble + t_fact + t_solve + t_energy
    );
    println!("ordering            symbolic [s]  factor nnz   numeric [s]");
    let mut base = None;
    for (name, ord) in [
        ("nested dissection", Ordering::NestedDissection),
        ("METIS", Ordering::Metis),
    ] {
        let t = Instant::now();
        let mut f = match Factorizer::with_ordering(&model, ord) {
            Ok(f) => f,
            Err(e) => {
                println!("{name}: {e}");
                continue;
            }
        };
        let t_sym = t.elapsed().as_secs_f64();
        let mut ok = true;
        let t_num = time(repeats, || ok &= f.factorize(&model, &h));
        let b = *base.get_or_insert(t_num);
        println!(
            "{name:<18} {t_sym:12.3} {:>11} {t_num:12.4}  ({:.2}x the first){}",
            f.factor_nnz(),
            t_num / b,
            if ok { "" } else { "  NOT POSITIVE DEFINITE" }
        );
    }
}
