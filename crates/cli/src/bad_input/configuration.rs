//! Generated TOML configurations through `simulate`'s parser and validator
//! (`SimConfig::from_toml_str`), and its one-line error (`config_error_line`).

use std::cell::Cell;

use proptest::prelude::*;
use shellindent_sim::config::{ConfigError, SimConfig};

use super::runner;
use crate::commands::simulate::config_error_line;

/// The keys of the configuration, by section.
const KEYS: &[(&str, &[&str])] = &[
    (
        "shell",
        &["young", "poisson", "thickness", "radius", "pressure"],
    ),
    (
        "mesh",
        &[
            "geometry",
            "cap_angle",
            "edge",
            "edge_follows_inflation",
            "h_min",
            "h_max",
            "r_fine",
            "growth",
        ],
    ),
    ("indent", &["depth", "steps", "tip_radius", "tip_penalty"]),
    (
        "solver",
        &[
            "rtol",
            "max_iter",
            "max_halvings",
            "max_continuations",
            "stagnation_rtol",
            "cg_iterations",
        ],
    ),
];

const TOML_VALUES: &[&str] = &[
    "nan",
    "+nan",
    "-nan",
    "inf",
    "+inf",
    "-inf",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "5e-324",
    "1e-320",
    "0.0",
    "-0.0",
    "0",
    "-1",
    "1",
    "2",
    "-1.5",
    "0.25",
    "0.3",
    "0.5",
    "3.2",
    "9223372036854775807",
    "-9223372036854775808",
    "18446744073709551616",
    "\"x\"",
    "\"\"",
    "\"cap\"",
    "\"sphere\"",
    "\"clamped\"",
    "\"pinned\"",
    "\"free\"",
    "true",
    "false",
    "[]",
    "[1, 2]",
    "{}",
    "{ a = 1 }",
    "1979-05-27",
    "",
    "1e-3",
    "0.01",
    "1e5",
    "70e9",
    "3e-4",
    "0x10",
    "1_000",
    "'lit'",
];

fn toml_value() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => prop::sample::select(TOML_VALUES).prop_map(str::to_owned),
        1 => any::<f64>().prop_map(|v| {
            if v.is_nan() {
                "nan".to_owned()
            } else if v.is_infinite() {
                if v > 0.0 { "inf" } else { "-inf" }.to_owned()
            } else {
                format!("{v:?}")
            }
        }),
        1 => (-1e3..1e3f64).prop_map(|v| format!("{v:?}")),
        1 => any::<i64>().prop_map(|v| v.to_string()),
    ]
}

/// One `key = value` line: a known key of `section`, or an unknown one.
#[derive(Clone, Debug)]
struct Entry {
    section: usize,
    key: usize,
    unknown: bool,
    value: String,
}

fn entry() -> impl Strategy<Value = Entry> {
    (
        0..KEYS.len(),
        any::<usize>(),
        prop::bool::weighted(0.1),
        toml_value(),
    )
        .prop_map(|(section, key, unknown, value)| Entry {
            section,
            key,
            unknown,
            value,
        })
}

impl Entry {
    fn names(&self) -> (&'static str, String) {
        let (section, keys) = KEYS[self.section];
        if self.unknown {
            (section, format!("{}x", keys[self.key % keys.len()]))
        } else {
            (section, keys[self.key % keys.len()].to_owned())
        }
    }
}

/// A TOML document of `entries` grouped by section, plus maybe an unknown section or a
/// line that is not TOML.
fn document(entries: &[Entry], extra: Option<&str>) -> String {
    let mut out = String::new();
    for (s, (section, _)) in KEYS.iter().enumerate() {
        let lines: Vec<String> = entries
            .iter()
            .filter(|e| e.section == s)
            .map(|e| format!("{} = {}\n", e.names().1, e.value))
            .collect();
        if !lines.is_empty() {
            out.push_str(&format!("[{section}]\n"));
            for l in lines {
                out.push_str(&l);
            }
        }
    }
    if let Some(x) = extra {
        out.push_str(x);
        out.push('\n');
    }
    out
}

const EXTRA_LINES: &[&str] = &[
    "[shel]",
    "[mesh.extra]\na = 1",
    "colour = 3",
    "= 1",
    "[shell",
    "young = ",
    "[solver]\nrtol = 1e-9\nrtol = 1e-8",
    "\u{0}",
];

/// The fields of an accepted configuration are finite.
fn finite_fields(c: &SimConfig) -> bool {
    [
        c.shell.young,
        c.shell.poisson,
        c.shell.thickness,
        c.shell.radius,
        c.shell.pressure,
        c.mesh.cap_angle,
        c.mesh.h_min,
        c.mesh.h_max,
        c.mesh.r_fine,
        c.mesh.growth,
        c.indent.depth,
        c.indent.tip_radius,
        c.indent.tip_penalty,
        c.solver.rtol,
        c.solver.stagnation_rtol,
    ]
    .iter()
    .all(|v| v.is_finite())
}

#[test]
fn generated_configurations_are_accepted_usable_or_refused_in_one_line() {
    let mut runner = runner();
    let (accepted, invalid, unparsed) = (Cell::new(0usize), Cell::new(0usize), Cell::new(0usize));
    let strategy = (
        prop::collection::vec(entry(), 1..5),
        prop::option::weighted(0.1, prop::sample::select(EXTRA_LINES)),
    );
    let result = runner.run(&strategy, |(entries, extra)| {
        let doc = document(&entries, extra);
        match SimConfig::from_toml_str(&doc) {
            Ok(c) => {
                accepted.set(accepted.get() + 1);
                prop_assert!(finite_fields(&c), "{doc:?} accepted as {c:?}");
            }
            Err(e) => {
                let line = config_error_line(&e);
                prop_assert!(
                    !line.contains('\n') && !line.is_empty(),
                    "{doc:?}: {line:?}"
                );
                match &e {
                    ConfigError::Invalid { key, value, .. } => {
                        invalid.set(invalid.get() + 1);
                        prop_assert!(
                            line.contains(key.as_str()) && line.contains(value.as_str()),
                            "{doc:?}: {line:?}"
                        );
                        // The key named is one the document sets, or one a key it sets
                        // is checked against (defaults are valid on their own).
                        let leafs: Vec<String> = entries.iter().map(|e| e.names().1).collect();
                        let leaf = key.rsplit('.').next().unwrap_or(key);
                        prop_assert!(
                            leafs.iter().any(|l| l == leaf || line.contains(l.as_str())),
                            "{doc:?}: {line:?}"
                        );
                    }
                    ConfigError::Parse(_) => {
                        unparsed.set(unparsed.get() + 1);
                        prop_assert!(line.contains("line "), "{doc:?}: {line:?}");
                    }
                }
            }
        }
        Ok(())
    });
    let (accepted, invalid, unparsed) = (accepted.get(), invalid.get(), unparsed.get());
    eprintln!("configurations: {accepted} accepted, {invalid} invalid, {unparsed} not parsed");
    if let Err(e) = result {
        panic!("{e}");
    }
    assert!(accepted > 100 && invalid > 100 && unparsed > 100);
}
