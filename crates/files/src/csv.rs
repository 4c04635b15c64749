//! CSV tables whose numbers read back exactly.

use std::io;
use std::path::Path;

use crate::write_atomic;

/// Writes a CSV table to `path` atomically: a header line, then one line per row.
///
/// Each `header` entry should name the column with its unit, `"delta (m)"`, `"F (N)"` or
/// `"Delta (1)"` for a dimensionless one. Fields containing a comma, a quote or a line
/// break are quoted. Numbers are written by [`csv_number`]. A row whose length differs
/// from the header's is an error naming the row; nothing is written then.
pub fn write_csv<R: AsRef<[f64]>>(
    path: impl AsRef<Path>,
    header: &[&str],
    rows: impl IntoIterator<Item = R>,
) -> io::Result<()> {
    let path = path.as_ref();
    let invalid = |msg: String| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("cannot write {}: {msg}", path.display()),
        )
    };
    if header.is_empty() {
        return Err(invalid("a CSV table needs at least one column".into()));
    }
    let mut out = String::new();
    let names: Vec<String> = header.iter().map(|h| csv_field(h)).collect();
    out.push_str(&names.join(","));
    out.push('\n');
    for (i, row) in rows.into_iter().enumerate() {
        let row = row.as_ref();
        if row.len() != header.len() {
            return Err(invalid(format!(
                "row {i} has {} values but the header has {} columns",
                row.len(),
                header.len()
            )));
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

/// A number in a form that parses back to the same `f64`: the shortest round-trip form,
/// in exponent notation outside 1e-4 <= |x| < 1e15, and `NaN`, `inf`, `-inf` for the
/// non-finite values.
pub fn csv_number(v: f64) -> String {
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
