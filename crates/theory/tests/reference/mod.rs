//! The independent reference values, read from the committed files of `bench/` (scipy
//! `solve_bvp` computations in their own formulations, described in `bench/REFERENCE.md`):
//! no test pastes a reference number.

use serde_json::Value;

/// The text of a committed reference file of `bench/`.
pub fn read(name: &str) -> String {
    let path = format!("{}/../../bench/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The lines of a `.jsonl` reference file.
pub fn lines(name: &str) -> Vec<Value> {
    read(name)
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| serde_json::from_str(l).expect("a JSON line"))
        .collect()
}

/// A number of a reference record.
pub fn num(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("reference field {key:?} is not a number"))
}
