//! The supernodes of faer's sparse Cholesky under each fill-reducing ordering, and what they
//! cost: on the Newton-iteration benchmark's cap (the clamped 0.5 rad cap, uniform mesh, at
//! the stress-free sphere under pressure), for METIS's nested dissection as METIS returns it,
//! the same ordering postordered by its elimination tree (the solver's default), and the
//! geometric nested dissection (postordered), prints the symbolic analysis's time, the
//! factor's entries and flops ([`Factorizer::flops`]), the number of supernodes and their
//! widths, and the numeric LLᵀ's wall and CPU time (process user + system, from
//! /proc/self/stat, all threads together), the flop rate, and the relative residual
//! |A x − b| / |b| of one solve with b = A·1 (and max |x − 1|).
//!
//! `cargo run -p shellindent-sim --release --example factor_supernodes -- [NODES] [REPEATS]`
//! (defaults 10000 nodes, 3 repeats; the minimum over the repeats is printed), or with a
//! simulation config instead of NODES (`examples/tau52_d15_66k.toml`): its mesh and model at
//! the initial state. For each ordering, faer's numeric LLᵀ and the tree-parallel one. A third
//! argument `metis` leaves out the geometric nested dissection.
//! One untimed factorization per ordering comes first (it maps the factor's pages).
//! `RAYON_NUM_THREADS=1` makes the factorization sequential (`Par::Seq`): on a loaded machine
//! its CPU time is the meaningful number.

use shellindent_sim::config::SimConfig;
use shellindent_sim::mesh::{Mesh, Sizing};
use shellindent_sim::model::ShellModel;
use shellindent_sim::pattern::{entity_order_to_dofs, metis_entity_order};
use shellindent_sim::run::build_model;
use shellindent_sim::shell::Material;
use shellindent_sim::solver::Factorizer;
use std::time::Instant;

/// User + system CPU seconds of this process (all threads), from /proc/self/stat.
fn cpu_seconds() -> f64 {
    let Ok(s) = std::fs::read_to_string("/proc/self/stat") else {
        return f64::NAN;
    };
    // the fields after the command name (which is in parentheses and may hold spaces)
    let rest = s.rsplit_once(')').map(|(_, r)| r).unwrap_or("");
    let f: Vec<&str> = rest.split_whitespace().collect();
    // utime and stime are fields 14 and 15 of the line, 12 and 13 after the name
    let tick = |i: usize| {
        f.get(i)
            .and_then(|v| v.parse::<f64>().ok())
            .unwrap_or(f64::NAN)
    };
    (tick(11) + tick(12)) / 100.0
}

fn histogram(widths: &[usize]) -> String {
    let edges = [1usize, 2, 4, 8, 16, 32, 64, 128, usize::MAX];
    let mut out = Vec::new();
    for w in edges.windows(2) {
        let c = widths.iter().filter(|&&x| x >= w[0] && x < w[1]).count();
        let cols: usize = widths.iter().filter(|&&x| x >= w[0] && x < w[1]).sum();
        let label = if w[1] == usize::MAX {
            format!("{}+", w[0])
        } else {
            format!("{}-{}", w[0], w[1] - 1)
        };
        out.push(format!("{label}: {c} ({cols} cols)"));
    }
    out.join(", ")
}

/// The Newton-iteration benchmark's cap of about `nodes` nodes at its reference state.
fn bench_cap(nodes: usize) -> (ShellModel, Vec<f64>) {
    let theta: f64 = 0.5;
    let area = 2.0 * std::f64::consts::PI * (1.0 - theta.cos());
    let h = (area / (0.866 * nodes as f64)).sqrt();
    let mesh = Mesh::cap(1.0, theta, &Sizing::uniform(h), 0);
    let mat = Material {
        young: 70e9,
        poisson: 0.3,
        thickness: 3e-4,
    };
    let mut m = ShellModel::new(mesh, mat, 1e5);
    let e = m.mesh.edge_ring();
    m.clamp_ring(e);
    let x = m.x_ref.clone();
    (m, x)
}

/// The model of a simulation config at its initial state (the Hessian's pattern is that of
/// every Newton iteration of the run).
fn from_config(path: &str) -> (ShellModel, Vec<f64>) {
    let cfg = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read {path}: {e}"))
        .and_then(|t| SimConfig::from_toml_str(&t).map_err(|e| e.to_string()))
        .and_then(|c| build_model(&c).map_err(|e| e.to_string()));
    match cfg {
        Ok((m, _pole, x)) => (m, x),
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let reps: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(3).max(1);
    let (m, x) = match args.get(1) {
        Some(path) if path.ends_with(".toml") => from_config(path),
        arg => {
            let nodes: usize = arg.and_then(|s| s.parse().ok()).unwrap_or(10_000);
            if nodes < 100 {
                eprintln!("NODES must be at least 100 (got {nodes})");
                std::process::exit(2);
            }
            bench_cap(nodes)
        }
    };
    let mut g = vec![0.0; m.ndof()];
    let mut hv = vec![0.0; m.pattern.nnz()];
    let t = Instant::now();
    m.assemble(&x, &mut g, &mut hv);
    println!("assembly {:.3} s", t.elapsed().as_secs_f64());
    println!(
        "{} nodes, {} DOFs, rayon threads {}, {} repeats",
        m.n_nodes(),
        m.ndof(),
        rayon::current_num_threads(),
        reps
    );
    let adj = m.pattern.entity_adjacency();
    let ones = vec![1.0; m.ndof()];
    let mut b = vec![0.0; m.ndof()];
    m.pattern.sym_matvec(&hv, &ones, &mut b);
    let bnorm = b.iter().map(|v| v * v).sum::<f64>().sqrt();

    let t = Instant::now();
    let raw = match metis_entity_order(&adj, m.n_nodes()) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    let t_metis = t.elapsed().as_secs_f64();
    let t = Instant::now();
    let post = shellindent_sim::pattern::postorder_by_elimination_tree(&adj, &raw);
    let t_post = t.elapsed().as_secs_f64();
    println!("METIS_NodeND {t_metis:.3} s, elimination-tree postorder {t_post:.3} s");
    let cases: Vec<(&str, Vec<usize>)> = vec![
        ("METIS as returned", entity_order_to_dofs(&raw, m.n_nodes())),
        (
            "METIS postordered",
            entity_order_to_dofs(&post, m.n_nodes()),
        ),
        ("geometric ND postordered", m.nested_dissection_order()),
    ];
    // a third argument `metis` skips the geometric dissection (2× the flops of METIS)
    let n_cases = if args.get(3).map(String::as_str) == Some("metis") {
        2
    } else {
        3
    };
    for (name, fwd) in cases.into_iter().take(n_cases) {
        let t = Instant::now();
        let mut f = match Factorizer::with_dof_permutation(&m, &fwd) {
            Ok(f) => f,
            Err(e) => {
                eprintln!("{name}: {e}");
                continue;
            }
        };
        let t_sym = t.elapsed().as_secs_f64();
        let widths = f.supernode_widths();
        let (flops, _) = f.flops();
        println!("== {name}");
        println!(
            "   symbolic {t_sym:.3} s, L entries {}, {:.2} GFlop, {} supernodes (mean width {:.2}), \
             tree cut {:?} (subtrees, supernodes above)",
            f.factor_nnz(),
            flops / 1e9,
            widths.len(),
            m.ndof() as f64 / widths.len().max(1) as f64,
            f.tree_cut()
        );
        println!("   widths: {}", histogram(&widths));
        // one untimed factorization first: the factor's pages are mapped on their first
        // write, which would otherwise be charged to whichever kernel runs first
        f.factorize(&m, &hv);
        for (kernel, tree) in [("faer's numeric LLt", false), ("tree-parallel LLt", true)] {
            if tree && f.tree_cut().is_none() {
                continue;
            }
            f.set_tree_parallel(tree);
            let (mut wall, mut cpu) = (f64::INFINITY, f64::INFINITY);
            let mut ok = true;
            for _ in 0..reps {
                let (t, c) = (Instant::now(), cpu_seconds());
                ok &= f.factorize(&m, &hv);
                wall = wall.min(t.elapsed().as_secs_f64());
                cpu = cpu.min(cpu_seconds() - c);
            }
            let mut xs = b.clone();
            f.solve(&mut xs);
            let mut ax = vec![0.0; m.ndof()];
            m.pattern.sym_matvec(&hv, &xs, &mut ax);
            let res = ax
                .iter()
                .zip(&b)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt()
                / bnorm;
            let err = xs.iter().map(|v| (v - 1.0).abs()).fold(0.0, f64::max);
            println!(
                "   {kernel}: wall {wall:.3} s, CPU {cpu:.2} s, {:.1} GFlop/s (wall), SPD {ok}; \
                 solve |Ax-b|/|b| {res:.1e}, max|x-1| {err:.1e}",
                flops / wall / 1e9
            );
        }
    }
}
