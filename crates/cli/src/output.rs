//! Output of results: a readable table on the terminal, JSON or CSV for machines.
//!
//! A result is a list of records, each an ordered JSON object. Tables and CSV show the
//! scalar fields (arrays are flattened to `name[0]`, `name[1]`, ...); JSON prints one
//! object, or an array when there are several records.

use serde_json::{Map, Value};
use std::io::Write;

/// How to print.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    Table,
    Json,
    Csv,
}

impl Format {
    pub fn from_flags(json: bool, csv: bool) -> Self {
        if json {
            Format::Json
        } else if csv {
            Format::Csv
        } else {
            Format::Table
        }
    }
}

/// Flatten a record to `(column, value)` pairs for tables and CSV.
fn flatten(record: &Map<String, Value>) -> Vec<(String, Value)> {
    let mut out = vec![];
    for (k, v) in record {
        match v {
            Value::Array(items) => {
                for (i, item) in items.iter().enumerate() {
                    out.push((format!("{k}[{i}]"), item.clone()));
                }
                if items.is_empty() {
                    out.push((k.clone(), Value::Null));
                }
            }
            Value::Object(_) => {}
            other => out.push((k.clone(), other.clone())),
        }
    }
    out
}

fn cell(v: &Value) -> String {
    match v {
        Value::Null => String::new(),
        Value::Number(n) => match n.as_f64() {
            Some(x) if n.is_f64() => significant(x, 9),
            _ => n.to_string(),
        },
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// `x` to `digits` significant digits: fixed notation between 1e-4 and 1e9, scientific
/// beyond; trailing zeros trimmed. (Tables show what the solvers resolve; JSON keeps every
/// digit.)
pub fn significant(x: f64, digits: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let mag = x.abs().log10().floor() as i32;
    if !(-4..9).contains(&mag) {
        let s = format!("{:.*e}", digits - 1, x);
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = if m.contains('.') {
            m.trim_end_matches('0').trim_end_matches('.')
        } else {
            m
        };
        return format!("{m}e{e}");
    }
    let decimals = (digits as i32 - 1 - mag).max(0) as usize;
    let s = format!("{x:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Print records; `units` lists, for the table and CSV header, the unit of each column
/// name (by prefix before any `[`), and `note` is printed under a table.
pub fn print(
    records: &[Map<String, Value>],
    format: Format,
    units: &[(&str, &str)],
    note: Option<&str>,
) -> anyhow::Result<()> {
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    match format {
        Format::Json => {
            let v = if records.len() == 1 {
                Value::Object(records[0].clone())
            } else {
                Value::Array(records.iter().cloned().map(Value::Object).collect())
            };
            writeln!(out, "{}", serde_json::to_string_pretty(&v)?)?;
        }
        Format::Csv | Format::Table => {
            let rows: Vec<Vec<(String, Value)>> = records.iter().map(flatten).collect();
            let mut columns: Vec<String> = vec![];
            for row in &rows {
                for (k, _) in row {
                    if !columns.contains(k) {
                        columns.push(k.clone());
                    }
                }
            }
            // A field that is an array in some records and null in others shows as its
            // elements only.
            let arrays: Vec<String> = columns
                .iter()
                .filter_map(|c| c.strip_suffix("[0]").map(str::to_string))
                .collect();
            columns.retain(|c| !arrays.contains(c));
            let unit_of = |c: &str| {
                let base = c.split('[').next().unwrap_or(c);
                units.iter().find(|(n, _)| *n == base).map(|(_, u)| *u)
            };
            let header: Vec<String> = columns
                .iter()
                .map(|c| match unit_of(c) {
                    Some(u) if !u.is_empty() => format!("{c} ({u})"),
                    _ => c.clone(),
                })
                .collect();
            let body: Vec<Vec<String>> = rows
                .iter()
                .map(|row| {
                    columns
                        .iter()
                        .map(|c| {
                            row.iter()
                                .find(|(k, _)| k == c)
                                .map(|(_, v)| cell(v))
                                .unwrap_or_default()
                        })
                        .collect()
                })
                .collect();
            if format == Format::Csv {
                writeln!(out, "{}", header.join(","))?;
                for r in body {
                    writeln!(out, "{}", r.join(","))?;
                }
            } else {
                let widths: Vec<usize> = (0..columns.len())
                    .map(|i| {
                        body.iter()
                            .map(|r| r[i].chars().count())
                            .chain([header[i].chars().count()])
                            .max()
                            .unwrap_or(0)
                    })
                    .collect();
                let line = |cells: &[String]| {
                    cells
                        .iter()
                        .zip(&widths)
                        .map(|(c, w)| format!("{c:>w$}"))
                        .collect::<Vec<_>>()
                        .join("  ")
                };
                writeln!(out, "{}", line(&header))?;
                for r in &body {
                    writeln!(out, "{}", line(r))?;
                }
                if let Some(n) = note {
                    writeln!(out, "{n}")?;
                }
            }
        }
    }
    Ok(())
}

/// A progress line on standard error, shown only when it is a terminal.
pub struct Progress {
    total: usize,
    label: &'static str,
    tty: bool,
}

impl Progress {
    pub fn new(label: &'static str, total: usize) -> Self {
        use std::io::IsTerminal;
        Progress {
            total,
            label,
            tty: std::io::stderr().is_terminal() && total > 1,
        }
    }
    pub fn tick(&self, done: usize) {
        if self.tty {
            eprint!("\r{}: {done}/{} ", self.label, self.total);
            if done == self.total {
                eprintln!();
            }
        }
    }
}

/// Create an output folder and check that it is writable, before any work is done.
pub fn prepare_folder(dir: &std::path::Path) -> anyhow::Result<()> {
    use anyhow::Context;
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot create the output folder {}", dir.display()))?;
    let probe = dir.join(".shellindent-write-test");
    shellindent_files::write_atomic(&probe, b"")
        .with_context(|| format!("the output folder {} is not writable", dir.display()))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// The `--json` / `--csv` flags shared by the commands (an argument group: at most one).
#[derive(clap::Args, Debug, Clone, Copy)]
pub struct FormatArgs {
    /// Print JSON.
    #[arg(long, group = "format")]
    pub json: bool,
    /// Print CSV.
    #[arg(long, group = "format")]
    pub csv: bool,
}

impl FormatArgs {
    pub fn format(&self) -> Format {
        Format::from_flags(self.json, self.csv)
    }
}

/// Write profiles (ρ, Z, Z', Ψ, σ_rr, σ_θθ, u_r) as CSV with units in the header.
pub fn write_profiles(
    path: &std::path::Path,
    p: &shellindent_theory::Profiles,
) -> anyhow::Result<()> {
    let rows: Vec<[f64; 7]> = (0..p.rho.len())
        .filter(|&i| {
            [
                p.rho[i],
                p.z[i],
                p.slope[i],
                p.psi[i],
                p.sigma_rr[i],
                p.sigma_tt[i],
                p.u_r[i],
            ]
            .iter()
            .all(|v| v.is_finite())
        })
        .map(|i| {
            [
                p.rho[i],
                p.z[i],
                p.slope[i],
                p.psi[i],
                p.sigma_rr[i],
                p.sigma_tt[i],
                p.u_r[i],
            ]
        })
        .collect();
    shellindent_files::write_csv(
        path,
        &[
            "rho (r/l_p)",
            "Z (R zeta/l_p^2)",
            "dZ/drho",
            "Psi (psi/(p R l_p))",
            "sigma_rr (pR)",
            "sigma_tt (pR)",
            "u_r (u_r Et/(p R l_p))",
        ],
        rows,
    )?;
    Ok(())
}

/// Print one line on standard output, returning the error (a closed pipe included) instead
/// of panicking as `println!` does.
pub fn line(text: impl std::fmt::Display) -> anyhow::Result<()> {
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    writeln!(out, "{text}")?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::significant;

    #[test]
    fn significant_digits() {
        assert_eq!(significant(184430.39672570, 9), "184430.397");
        assert_eq!(significant(0.0265, 9), "0.0265");
        assert_eq!(significant(1.5e-7, 3), "1.5e-7");
        assert_eq!(significant(-2.0, 9), "-2");
        assert_eq!(significant(123456789012.0, 4), "1.235e11");
    }
}
