//! Atomic file output: write a temporary file beside the target, then rename it.
//!
//! The temporary file is `.NAME.PID-N.tmp` in the target's directory (so the rename stays
//! on one file system and is atomic on POSIX); it is flushed to disk before the rename and
//! removed on any error. A reader sees either the old file or the complete new one.

use std::fs::{self, OpenOptions};
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use anyhow::{bail, Context, Result};

/// Writes `contents` to `path` atomically. The error names `path`.
pub fn write_atomic(path: impl AsRef<Path>, contents: &[u8]) -> Result<()> {
    let path = path.as_ref();
    let tmp = temporary_path(path)?;
    let result = (|| -> std::io::Result<()> {
        let mut file = OpenOptions::new().write(true).create_new(true).open(&tmp)?;
        file.write_all(contents)?;
        file.sync_all()?;
        drop(file);
        fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = fs::remove_file(&tmp);
        return Err(e).with_context(|| format!("cannot write {}", path.display()));
    }
    Ok(())
}

fn temporary_path(path: &Path) -> Result<PathBuf> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let Some(name) = path.file_name() else {
        bail!(
            "cannot write {}: the path does not name a file",
            path.display()
        );
    };
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp_name = format!(".{}.{}-{n}.tmp", name.to_string_lossy(), std::process::id());
    Ok(path.with_file_name(tmp_name))
}

/// Writes a CSV table to `path` atomically: a header line, then one line per row.
///
/// Each `header` entry should name the column with its unit, `"delta (m)"`, `"F (N)"` or
/// `"Delta (1)"` for a dimensionless one. Fields containing a comma, a quote or a line
/// break are quoted. Numbers are written so that they read back exactly (shortest
/// round-trip form, exponent notation outside 1e-4 <= |x| < 1e15), with `NaN`, `inf` and
/// `-inf` for non-finite values. A row whose length differs from the header's is an error
/// naming the row; nothing is written then.
pub fn write_csv<R: AsRef<[f64]>>(
    path: impl AsRef<Path>,
    header: &[&str],
    rows: impl IntoIterator<Item = R>,
) -> Result<()> {
    let path = path.as_ref();
    if header.is_empty() {
        bail!(
            "cannot write {}: a CSV table needs at least one column",
            path.display()
        );
    }
    let mut out = String::new();
    let names: Vec<String> = header.iter().map(|h| csv_field(h)).collect();
    out.push_str(&names.join(","));
    out.push('\n');
    for (i, row) in rows.into_iter().enumerate() {
        let row = row.as_ref();
        if row.len() != header.len() {
            bail!(
                "cannot write {}: row {i} has {} values but the header has {} columns",
                path.display(),
                row.len(),
                header.len()
            );
        }
        let fields: Vec<String> = row.iter().map(|&v| csv_number(v)).collect();
        out.push_str(&fields.join(","));
        out.push('\n');
    }
    write_atomic(path, out.as_bytes())
}

fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

/// A number in a form that parses back to the same `f64`.
pub(crate) fn csv_number(v: f64) -> String {
    if v.is_nan() {
        "NaN".to_owned()
    } else if v.is_infinite() {
        if v > 0.0 {
            "inf".to_owned()
        } else {
            "-inf".to_owned()
        }
    } else if v == 0.0 || (1e-4..1e15).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}
