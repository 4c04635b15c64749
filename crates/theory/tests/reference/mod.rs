//! The independent reference values, read from the committed files of `bench/` (scipy
//! `solve_bvp` computations in their own formulations, described in `bench/REFERENCE.md`):
//! no test pastes a reference number.

#![allow(dead_code)] // each test file uses a part

use serde_json::Value;

fn read(name: &str) -> String {
    let path = format!("{}/../../bench/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// `bench/ref_axisym_default.json`: the axisymmetric membrane shell (`bench/ref_axisym.py`,
/// tol 1e-8; REFERENCE.md section B, trusted to ~1e-10).
pub fn axisym() -> Value {
    serde_json::from_str(&read("ref_axisym_default.json")).expect("valid JSON")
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

/// A pair `[a, b]` of a reference record.
pub fn pair(v: &Value, key: &str) -> (f64, f64) {
    let a = &v[key];
    match (a[0].as_f64(), a[1].as_f64()) {
        (Some(x), Some(y)) => (x, y),
        _ => panic!("reference field {key:?} is not a pair of numbers"),
    }
}
