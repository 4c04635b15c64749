//! Times the depth sweeps of the axisymmetric membrane model and the tension-field model,
//! with continuation, for the benchmark against scipy (`bench/sweeps.sh`).
//!
//! `cargo run --release -p shellindent-theory --example sweeps -- [--repeat N] [--out FILE]`
//! prints one JSON line per model: `{"model", "points", "median_s", "repeats"}` and, with
//! `--out`, writes the forces of the last run (`{"model": [[Δ, F, L_I, L_O, C], ...]}`).
//!
//! The sweeps are those of issues 3 and 4: Δ = 0.05 … 50 (200 depths, linear) for the
//! membrane model and Δ = 2.6 … 1000 (200 depths, geometric) for the tension field.

use clap::Parser;
use shellindent_theory::membrane::MembraneShell;
use shellindent_theory::tension_field::TensionField;
use shellindent_theory::Model;
use std::time::Instant;

fn linspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
        .collect()
}

fn geomspace(a: f64, b: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| a * (b / a).powf(i as f64 / (n - 1) as f64))
        .collect()
}

/// Times the depth sweeps of the membrane and tension-field models.
#[derive(Parser)]
struct Args {
    /// Sweeps per model (the median time is printed).
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    repeat: u32,
    /// Write the forces of the last run to FILE (JSON).
    #[arg(long, value_name = "FILE")]
    out: Option<String>,
}

fn main() {
    let args = Args::parse();
    let (repeat, out) = (args.repeat as usize, args.out);
    let mut rows = serde_json::Map::new();
    let axi = linspace(0.05, 50.0, 200);
    let mut times = vec![];
    let mut last = vec![];
    for _ in 0..repeat.max(1) {
        let t0 = Instant::now();
        let r = MembraneShell::default()
            .sweep(&axi)
            .into_iter()
            .collect::<Vec<_>>();
        times.push(t0.elapsed().as_secs_f64());
        last = r
            .iter()
            .zip(&axi)
            .map(|(s, d)| match s {
                Ok(s) => serde_json::json!([d, s.force]),
                Err(_) => serde_json::json!([d, null]),
            })
            .collect();
    }
    times.sort_by(f64::total_cmp);
    println!(
        "{{\"model\": \"axisym\", \"points\": {}, \"median_s\": {:e}, \"repeats\": {}}}",
        axi.len(),
        times[times.len() / 2],
        times.len()
    );
    rows.insert("axisym".into(), serde_json::Value::Array(last));
    let ft = geomspace(2.6, 1000.0, 200);
    let mut times = vec![];
    let mut last = vec![];
    for _ in 0..repeat.max(1) {
        let t0 = Instant::now();
        let r = TensionField::default()
            .sweep(&ft)
            .into_iter()
            .collect::<Vec<_>>();
        times.push(t0.elapsed().as_secs_f64());
        last = r
            .iter()
            .zip(&ft)
            .map(|(s, d)| match s {
                Ok(s) => serde_json::json!([d, s.force, s.l_inner, s.l_outer, s.c]),
                Err(_) => serde_json::json!([d, null]),
            })
            .collect();
    }
    times.sort_by(f64::total_cmp);
    println!(
        "{{\"model\": \"tension_field\", \"points\": {}, \"median_s\": {:e}, \"repeats\": {}}}",
        ft.len(),
        times[times.len() / 2],
        times.len()
    );
    rows.insert("tension_field".into(), serde_json::Value::Array(last));
    if let Some(path) = out {
        if let Err(e) = std::fs::write(&path, serde_json::Value::Object(rows).to_string()) {
            eprintln!("sweeps: cannot write {path}: {e}");
            std::process::exit(1);
        }
    }
}
