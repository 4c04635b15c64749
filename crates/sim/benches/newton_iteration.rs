//! Times one Newton iteration (assembly, numeric sparse Cholesky, solve) on caps of
//! ~10k, 40k and 160k nodes and prints the growth exponents d log(time) / d log(nodes).
//! The symbolic analysis (METIS nested-dissection ordering postordered by its elimination tree,
//! symbolic factorization, the plan of the tree-parallel numeric LLᵀ), done once per mesh, is
//! timed separately. The numeric factorization is the solver's default, the tree-parallel
//! supernodal LLᵀ (`solver/supernodal.rs`); `SHELLINDENT_BENCH_FAER_KERNEL=1` times faer's
//! own numeric LLᵀ on the same symbolic structure instead.
//!
//! `cargo bench -p shellindent-sim --bench newton_iteration` (sizes can be overridden:
//! `SHELLINDENT_BENCH_NODES=10000,40000`).
//!
//! `SHELLINDENT_BENCH_EXPORT=DIR` also writes, per size (after its timings, outside them),
//! `DIR/hessian_<nodes>.mtx` (the factorized SPD Hessian, Matrix Market coordinate real
//! symmetric, lower triangle, 1-based, with the explicit zeros of the pattern kept, so the
//! structure is exactly the one faer analyses), `DIR/perm_<nodes>.txt` (the METIS
//! nested-dissection ordering faer used, one 0-based index a line, `perm[new] = old`) and `DIR/faer_<nodes>.json`
//! (faer's factorization time and factor entries). Each file is written to a temporary name
//! and renamed. `bench/cholmod.sh` factorizes the same matrices with SuiteSparse CHOLMOD.

use shellindent_sim::mesh::{Mesh, Sizing};
use shellindent_sim::model::ShellModel;
use shellindent_sim::shell::Material;
use shellindent_sim::solver::{Factorizer, Ordering};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

fn main() {
    let sizes: Vec<usize> = std::env::var("SHELLINDENT_BENCH_NODES")
        .ok()
        .map(|s| s.split(',').filter_map(|v| v.trim().parse().ok()).collect())
        .unwrap_or_else(|| vec![10_000, 40_000, 160_000]);
    let theta: f64 = 0.5;
    let area = 2.0 * std::f64::consts::PI * (1.0 - theta.cos());
    let export: Option<PathBuf> = std::env::var_os("SHELLINDENT_BENCH_EXPORT").map(PathBuf::from);
    if let Some(dir) = &export {
        if let Err(e) = std::fs::create_dir_all(dir) {
            println!("cannot create {}: {e}", dir.display());
            return;
        }
    }
    println!("threads: {}", rayon::current_num_threads());
    println!(
        "{:>8} {:>9} {:>11} {:>10} {:>10} {:>10} {:>10} {:>10}",
        "nodes", "dofs", "L nnz", "symb [s]", "asm [s]", "fact [s]", "solve [s]", "iter [s]"
    );
    let mut rows: Vec<(f64, [f64; 4])> = Vec::new();
    for &n in &sizes {
        let h = (area / (0.866 * n as f64)).sqrt();
        let mesh = Mesh::cap(1.0, theta, &Sizing::uniform(h), 0);
        let mat = Material {
            young: 70e9,
            poisson: 0.3,
            thickness: 3e-4,
        };
        let mut m = ShellModel::new(mesh, mat, 1e5);
        let e = m.mesh.edge_ring();
        m.clamp_ring(e);
        // the stress-free sphere under pressure: a stable state, SPD Hessian
        let x = m.x_ref.clone();
        let t0 = Instant::now();
        if std::env::var_os("SHELLINDENT_BENCH_AMD").is_some() {
            let t = Instant::now();
            if let Ok(f) = Factorizer::with_ordering(&m, Ordering::Amd) {
                println!(
                    "(AMD on DOFs: L nnz {} symbolic {:.3} s)",
                    f.factor_nnz(),
                    t.elapsed().as_secs_f64()
                );
            }
        }
        let mut fact = match Factorizer::new(&m) {
            Ok(f) => f,
            Err(e) => {
                println!("symbolic factorization failed: {e}");
                return;
            }
        };
        let t_symb = t0.elapsed().as_secs_f64();
        let faer_kernel = std::env::var_os("SHELLINDENT_BENCH_FAER_KERNEL").is_some();
        fact.set_tree_parallel(!faer_kernel);
        let mut g = vec![0.0; m.ndof()];
        let mut hv = vec![0.0; m.pattern.nnz()];
        let reps = if n <= 20_000 { 3 } else { 1 };
        let (mut ta, mut tf, mut ts) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
        let mut tf_all = Vec::with_capacity(reps);
        let mut spd = true;
        for _ in 0..reps {
            let t = Instant::now();
            m.assemble(&x, &mut g, &mut hv);
            ta = ta.min(t.elapsed().as_secs_f64());
            let t = Instant::now();
            let ok = fact.factorize(&m, &hv);
            let dt = t.elapsed().as_secs_f64();
            tf = tf.min(dt);
            tf_all.push(dt);
            spd &= ok;
            let mut rhs = g.clone();
            let t = Instant::now();
            if !ok {
                println!("(Hessian not positive definite at {n} nodes)");
            }
            fact.solve(&mut rhs);
            ts = ts.min(t.elapsed().as_secs_f64());
        }
        let nn = m.n_nodes();
        println!(
            "{:>8} {:>9} {:>11} {:>10.3} {:>10.3} {:>10.3} {:>10.3} {:>10.3}",
            nn,
            m.ndof(),
            fact.factor_nnz(),
            t_symb,
            ta,
            tf,
            ts,
            ta + tf + ts
        );
        rows.push((nn as f64, [ta, tf, ts, ta + tf + ts]));
        if let Some(dir) = &export {
            let info = serde_json::json!({
                "requested_nodes": n,
                "nodes": nn,
                "dofs": m.ndof(),
                "a_nnz_upper": m.pattern.nnz(),
                "a_explicit_zeros": hv.iter().filter(|v| **v == 0.0).count(),
                "ordering": "METIS nested dissection of the entity graph, postordered by its elimination tree (the solver's default, pattern::metis_nested_dissection)",
                "numeric": if faer_kernel { "faer's supernodal LLT" } else { "tree-parallel supernodal LLT (solver/supernodal.rs)" },
                "tree_cut": fact.tree_cut(),
                "threads": rayon::current_num_threads(),
                "reps": reps,
                "faer_symbolic_s": t_symb,
                "faer_factor_s": tf,
                "faer_factor_s_all": tf_all,
                "faer_factor_nnz": fact.factor_nnz(),
                "faer_supernodal": fact.is_supernodal(),
                "spd": spd,
                "matrix": format!("hessian_{nn}.mtx"),
                "perm": format!("perm_{nn}.txt"),
            });
            let t = Instant::now();
            match export_size(dir, &m, &hv, &info) {
                Ok(()) => println!(
                    "(exported {nn} nodes to {} in {:.1} s)",
                    dir.display(),
                    t.elapsed().as_secs_f64()
                ),
                Err(e) => println!("(export of {nn} nodes to {} failed: {e})", dir.display()),
            }
        }
    }
    for w in rows.windows(2) {
        let r = (w[1].0 / w[0].0).ln();
        let ex: Vec<String> = (0..4)
            .map(|k| format!("{:.2}", (w[1].1[k] / w[0].1[k]).ln() / r))
            .collect();
        println!("growth exponent {:.0} -> {:.0} nodes: assembly {}, factorization {}, solve {}, iteration {}", w[0].0, w[1].0, ex[0], ex[1], ex[2], ex[3]);
    }
    // Least-squares slope of log(time) against log(nodes) over all sizes.
    if rows.len() >= 2 {
        let fit = |k: usize| {
            let xs: Vec<f64> = rows.iter().map(|r| r.0.ln()).collect();
            let ys: Vec<f64> = rows.iter().map(|r| r.1[k].ln()).collect();
            let (mx, my) = (
                xs.iter().sum::<f64>() / xs.len() as f64,
                ys.iter().sum::<f64>() / ys.len() as f64,
            );
            let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
            let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
            sxy / sxx
        };
        println!(
            "growth exponent, least-squares over all sizes: assembly {:.2}, factorization {:.2}, solve {:.2}, iteration {:.2}",
            fit(0),
            fit(1),
            fit(2),
            fit(3)
        );
    }
}

/// Writes `path` through a temporary file in the same folder and a rename.
fn write_atomic(
    path: &Path,
    body: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<()>,
) -> std::io::Result<()> {
    let name = path
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{name}.tmp"));
    let mut w = BufWriter::with_capacity(1 << 20, File::create(&tmp)?);
    body(&mut w)?;
    let f = w.into_inner().map_err(|e| e.into_error())?;
    f.sync_all()?;
    drop(f);
    std::fs::rename(&tmp, path)
}

/// The Hessian (Matrix Market), the ordering and `info` (JSON) of one size; see the header.
fn export_size(
    dir: &Path,
    m: &ShellModel,
    hv: &[f64],
    info: &serde_json::Value,
) -> std::io::Result<()> {
    let nn = m.n_nodes();
    let p = &m.pattern;
    write_atomic(&dir.join(format!("hessian_{nn}.mtx")), |w| {
        writeln!(w, "%%MatrixMarket matrix coordinate real symmetric")?;
        writeln!(
            w,
            "% shellindent-sim newton_iteration bench: Hessian of the clamped cap at the \
             stress-free sphere under pressure, {nn} nodes; lower triangle, explicit zeros kept"
        )?;
        writeln!(w, "{} {} {}", p.n, p.n, p.nnz())?;
        // column j of the upper triangle is row j of the lower one
        for j in 0..p.n {
            let (a, b) = (p.col_ptr[j], p.col_ptr[j + 1]);
            for (i, v) in p.row_idx[a..b].iter().zip(&hv[a..b]) {
                writeln!(w, "{} {} {v:e}", j + 1, i + 1)?;
            }
        }
        Ok(())
    })?;
    // the ordering faer used: the solver's default, METIS on the entity graph
    let perm = shellindent_sim::pattern::metis_nested_dissection(
        &m.pattern.entity_adjacency(),
        m.n_nodes(),
    )
    .map_err(std::io::Error::other)?;
    write_atomic(&dir.join(format!("perm_{nn}.txt")), |w| {
        for v in &perm {
            writeln!(w, "{v}")?;
        }
        Ok(())
    })?;
    write_atomic(&dir.join(format!("faer_{nn}.json")), |w| {
        serde_json::to_writer_pretty(&mut *w, info).map_err(std::io::Error::other)?;
        writeln!(w)
    })
}
