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
//! Timings are medians of `repeats` (default 3) runs, wall clock and CPU seconds of the
//! process (user + system, /proc/self/stat) side by side: on a loaded machine the wall time
//! depends on the load (report `uptime` beside it), the CPU time much less.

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

/// CPU seconds of this process so far (user + system, from /proc/self/stat; 0 elsewhere).
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    // fields after the command name (in parentheses): utime and stime are the 12th and
    // 13th, in clock ticks of 1/100 s
    let rest = stat.rsplit(')').next().unwrap_or("");
    let f: Vec<&str> = rest.split_whitespace().collect();
    let tick = |i: usize| f.get(i).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
    (tick(11) + tick(12)) / 100.0
}

/// Medians of (wall, CPU) seconds over `repeats` runs of `f`.
fn time(repeats: usize, mut f: impl FnMut()) -> (f64, f64) {
    let runs: Vec<(f64, f64)> = (0..repeats)
        .map(|_| {
            let c = cpu_seconds();
            let t = Instant::now();
            f();
            (t.elapsed().as_secs_f64(), cpu_seconds() - c)
        })
        .collect();
    (
        median(runs.iter().map(|r| r.0).collect()),
        median(runs.iter().map(|r| r.1).collect()),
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
    let c = cpu_seconds();
    let st = newton.solve(&model, &mut x, &opts);
    println!(
        "inflation solve {:.3} s ({:.2} CPU s): {:?} after {} iterations, {} factorizations",
        t.elapsed().as_secs_f64(),
        cpu_seconds() - c,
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
    let per_face = |t: f64| t * 1e6 * rayon::current_num_threads() as f64 / nf as f64;
    println!("phase                       wall [s]    CPU [s]");
    let row = |name: &str, (w, c): (f64, f64), note: String| {
        println!("{name:<27} {w:9.4} {c:10.3}   {note}");
    };
    row(
        "element derivatives, jets",
        t_jets,
        format!("({:.3} µs per face and core)", per_face(t_jets.0)),
    );
    row(
        "element gradient only",
        t_gradient,
        format!(
            "({:.3} µs per face and core, incl. a zeroed Hessian)",
            per_face(t_gradient.0)
        ),
    );
    row(
        "element derivatives (par.)",
        t_derivs,
        format!(
            "({:.3} µs per face and core; {:.2}x faster than the jets)",
            per_face(t_derivs.0),
            t_jets.0 / t_derivs.0
        ),
    );
    row(
        "assembly (derivs + scatter)",
        t_assemble,
        format!("scatter ≈ {:.4} s wall", t_assemble.0 - t_derivs.0),
    );
    row("energy (one line search try)", t_energy, String::new());
    row("numeric factorization", t_fact, String::new());
    row("triangular solve", t_solve, String::new());
    row(
        "stability analysis",
        t_eigen,
        format!("({steps} Lanczos steps)"),
    );
    let sum = |i: usize| {
        let f = |t: (f64, f64)| if i == 0 { t.0 } else { t.1 };
        f(t_assemble) + f(t_fact) + f(t_solve) + f(t_energy)
    };
    println!(
        "Newton iteration (asm + fact + solve + 1 energy) ≈ {:.4} s wall, {:.3} CPU s",
        sum(0),
        sum(1)
    );
    println!("ordering            symbolic [s]  factor nnz   numeric [s, wall / CPU]");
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
        let b = *base.get_or_insert(t_num.0);
        println!(
            "{name:<18} {t_sym:12.3} {:>11} {:12.4} / {:.3}  ({:.2}x the first){}",
            f.factor_nnz(),
            t_num.0,
            t_num.1,
            t_num.0 / b,
            if ok { "" } else { "  NOT POSITIVE DEFINITE" }
        );
    }
}
