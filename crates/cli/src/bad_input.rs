//! Property-based tests of bad input (issue 9, item 8): generated argument vectors thrown at
//! the program's argument parser (clap, with the value parsers of `ranges`), and generated
//! TOML configurations thrown at `simulate`'s configuration parser and validator
//! (`SimConfig::from_toml_str`), in-process. Values mix the ordinary with NaN, ±inf, huge,
//! tiny, negative, empty, malformed, wrong types and unknown keys.
//!
//! The properties: nothing panics; what is accepted is usable (depths finite and > 0,
//! configuration values finite); every rejection is one line that names the offending
//! value (or, for a missing or conflicting argument, the argument).
//!
//! `PROPTEST_CASES` overrides the number of cases (default 10 000 per test).

use std::cell::Cell;

use clap::error::{ContextKind, ContextValue, ErrorKind};
use clap::Parser;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use shellindent_sim::config::{ConfigError, SimConfig};

use crate::commands::simulate::config_error_line;
use crate::ranges::Values;
use crate::{one_line, Cli, Command};

/// Cases per property (10 000 unless `PROPTEST_CASES` says otherwise).
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10_000)
}

const SPECIAL_VALUES: &[&str] = &[
    "nan",
    "NaN",
    "inf",
    "-inf",
    "+inf",
    "infinity",
    "1e400",
    "-1e400",
    "1e-400",
    "0",
    "-0",
    "-1",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "5e-324",
    "",
    " ",
    "abc",
    "0x10",
    "1,,2",
    ",",
    "1:2",
    "5:1:3",
    "1:2:0",
    "1:2:1",
    "1:2:1e9",
    "1:2:3:4",
    "1:inf:3",
    "nan:1:3",
    "1,nan",
    "2.5e-3",
    "4",
    "10,20",
    "3:30:4",
    "1e-300:1e300:3",
    "\u{663}",
    "1_000",
    "--json",
    "-",
    "1e",
    "1.2.3",
    "0.3",
    "0.5",
    "-1.5",
    "52.5",
    "0.01",
    "0.01,0.02",
    "0.001:0.1:50",
    "1:2:100001",
    "1:2:-3",
    "1:2:18446744073709551616",
    " 4 ",
    "4,",
    ":",
    "::",
    "1::3",
];

/// A value for an option: a special string, a number, a list or a range.
fn value() -> impl Strategy<Value = String> {
    let number = prop_oneof![
        any::<f64>().prop_map(|v| v.to_string()),
        (-1e3..1e3f64).prop_map(|v| v.to_string()),
        any::<i64>().prop_map(|v| v.to_string()),
        (0.0..1.0f64).prop_map(|v| format!("{v:e}")),
    ];
    let number2 = number.clone();
    prop_oneof![
        3 => prop::sample::select(SPECIAL_VALUES).prop_map(str::to_owned),
        2 => number.clone(),
        1 => prop::collection::vec(number2, 1..4).prop_map(|v| v.join(",")),
        1 => (number.clone(), number, any::<i32>())
            .prop_map(|(a, b, n)| format!("{a}:{b}:{n}")),
        1 => "[ -~]{0,12}",
    ]
}

/// The options of each command (`true`: takes a value), and some that do not exist.
fn options(command: &str) -> &'static [(&'static str, bool)] {
    match command {
        "axisym" => &[
            ("--delta", true),
            ("--sweep", true),
            ("--log", false),
            ("--onset", false),
            ("--tau", true),
            ("--nu", true),
            ("--profile", true),
            ("--json", false),
            ("--csv", false),
        ],
        "ft" => &[
            ("--delta", true),
            ("--sweep", true),
            ("--log", false),
            ("--profile", true),
            ("--json", false),
            ("--csv", false),
        ],
        "wrinkles" => &[
            ("--delta", true),
            ("--log", false),
            ("--tau", true),
            ("--nu", true),
            ("--json", false),
            ("--csv", false),
        ],
        "curve" => &[
            ("--young", true),
            ("--thickness", true),
            ("--radius", true),
            ("--poisson", true),
            ("--pressure", true),
            ("--depth", true),
            ("--log", false),
            ("--plot", true),
            ("--json", false),
            ("--csv", false),
        ],
        "paper" => &[("--out", true), ("--sim", true)],
        "simulate" => &[("--out", true), ("--fresh", false), ("", true)],
        _ => &[("--json", false)],
    }
}

const COMMANDS: &[&str] = &[
    "axisym",
    "ft",
    "wrinkles",
    "curve",
    "constants",
    "paper",
    "simulate",
    "frobnicate",
];
const UNKNOWN_OPTIONS: &[&str] = &["--frob", "-x", "--delta-c", "--Delta", "--"];

/// One piece of an argument vector: an option of the command (by index), an unknown
/// option, or a bare value; `inline` writes `--opt=value`.
#[derive(Clone, Debug)]
enum Piece {
    Known {
        index: usize,
        value: String,
        inline: bool,
    },
    Unknown(String),
    Bare(String),
}

fn argv() -> impl Strategy<Value = Vec<String>> {
    let piece = prop_oneof![
        8 => (any::<usize>(), value(), prop::bool::weighted(0.2))
            .prop_map(|(index, value, inline)| Piece::Known { index, value, inline }),
        1 => prop::sample::select(UNKNOWN_OPTIONS).prop_map(|s| Piece::Unknown(s.to_owned())),
        1 => value().prop_map(Piece::Bare),
    ];
    (
        prop::sample::select(COMMANDS),
        prop::collection::vec(piece, 0..5),
        prop::bool::weighted(0.1),
    )
        .prop_map(|(command, pieces, cut)| {
            let opts = options(command);
            let mut v = vec!["shellindent".to_owned(), command.to_owned()];
            for p in pieces {
                match p {
                    Piece::Known {
                        index,
                        value,
                        inline,
                    } => {
                        let (name, takes) = opts[index % opts.len()];
                        match (name, takes, inline) {
                            ("", _, _) => v.push(value),
                            (n, false, _) => v.push(n.to_owned()),
                            (n, true, true) => v.push(format!("{n}={value}")),
                            (n, true, false) => {
                                v.push(n.to_owned());
                                v.push(value);
                            }
                        }
                    }
                    Piece::Unknown(s) | Piece::Bare(s) => v.push(s),
                }
            }
            // Sometimes leave the last option without its value.
            if cut && v.len() > 2 {
                v.pop();
            }
            v
        })
}

/// A finite number > 0 (what every accepted depth, τ and material constant must be).
fn usable(v: f64) -> bool {
    v.is_finite() && v > 0.0
}

fn check_values(v: &Values) -> Result<(), TestCaseError> {
    for geometric in [false, true] {
        let xs = v.values(geometric);
        prop_assert!(!xs.is_empty());
        prop_assert!(xs.iter().all(|&x| usable(x)), "{v:?} gives {xs:?}");
    }
    Ok(())
}

/// What an accepted argument vector gives is usable.
fn check_accepted(cli: &Cli) -> Result<(), TestCaseError> {
    match &cli.command {
        Command::Axisym(a) => {
            for v in a.depths.delta.iter().chain(&a.depths.sweep) {
                check_values(v)?;
            }
            prop_assert!(a.tau.is_none_or(usable));
            prop_assert!(a.nu > -1.0 && a.nu < 0.5);
        }
        Command::Ft(a) => {
            for v in a.depths.delta.iter().chain(&a.depths.sweep) {
                check_values(v)?;
            }
        }
        Command::Wrinkles(a) => {
            check_values(&a.delta)?;
            prop_assert!(usable(a.tau) && a.nu > -1.0 && a.nu < 0.5);
        }
        Command::Curve(a) => {
            check_values(&a.depth)?;
            for v in [a.young, a.thickness, a.radius, a.pressure] {
                prop_assert!(usable(v));
            }
            prop_assert!(a.poisson > -1.0 && a.poisson < 0.5);
        }
        Command::Constants(_) | Command::Paper(_) | Command::Simulate(_) => {}
    }
    Ok(())
}

/// A rejection is one line, starts with `error: ` and names the offending value (clap
/// quotes it) or argument (`--name`, or `<NAME>` for a positional one).
fn check_rejected(argv: &[String], e: &clap::Error) -> Result<(), TestCaseError> {
    let line = one_line(e);
    prop_assert!(!line.contains('\n'), "{argv:?}: {line:?}");
    prop_assert!(
        line.starts_with("error: ") && line.len() > 10,
        "{argv:?}: {line:?}"
    );
    if let Some(ContextValue::String(v)) = e.get(ContextKind::InvalidValue) {
        // (Empty for a missing value, which the message says.)
        prop_assert!(
            line.contains(&format!("'{v}'"))
                || (v.is_empty() && line.contains("none was supplied")),
            "{argv:?}: {line:?}"
        );
    }
    if let Some(ContextValue::String(arg)) = e.get(ContextKind::InvalidArg) {
        prop_assert!(line.contains(arg.as_str()), "{argv:?}: {line:?}");
    }
    let tokens: Vec<&str> = argv[1..]
        .iter()
        .map(|a| a.split('=').next().unwrap_or(a).trim())
        .filter(|a| !a.is_empty())
        .collect();
    // What clap quotes ('-0' of a value taken for short flags, or '' for an empty
    // argument) is part of an argument.
    let quoted = line
        .split('\'')
        .skip(1)
        .step_by(2)
        .any(|q| argv[1..].iter().any(|t| t.contains(q)));
    let names_something = quoted
        || tokens.iter().any(|a| line.contains(a))
        || line.contains("--")
        || line.contains('<');
    prop_assert!(names_something, "{argv:?}: {line:?}");
    Ok(())
}

#[test]
fn generated_argument_vectors_are_accepted_usable_or_refused_in_one_line() {
    let mut runner = TestRunner::new(Config {
        cases: cases(),
        failure_persistence: None,
        ..Config::default()
    });
    let (accepted, refused) = (Cell::new(0usize), Cell::new(0usize));
    let result = runner.run(&argv(), |argv| {
        match Cli::try_parse_from(&argv) {
            Ok(cli) => {
                accepted.set(accepted.get() + 1);
                check_accepted(&cli)?;
            }
            Err(e) if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) => {}
            Err(e) => {
                refused.set(refused.get() + 1);
                check_rejected(&argv, &e)?;
            }
        }
        Ok(())
    });
    let (accepted, refused) = (accepted.get(), refused.get());
    eprintln!("argument vectors: {accepted} accepted, {refused} refused");
    if let Err(e) = result {
        panic!("{e}");
    }
    // The generator reaches both sides.
    assert!(accepted > 100 && refused > 100, "{accepted} {refused}");
}

/// A number over the whole range of `f64` magnitudes (log-uniform), of either sign, or a
/// special value.
fn extreme_number() -> impl Strategy<Value = String> {
    prop_oneof![
        4 => (-330.0..309.0f64, any::<bool>()).prop_map(|(e, neg)| {
            let v = 10f64.powf(e);
            format!("{}{v:e}", if neg { "-" } else { "" })
        }),
        1 => prop::sample::select(&["nan", "inf", "-inf", "0", "-0", "", "x"][..])
            .prop_map(str::to_owned),
    ]
}

/// The values of a depth argument, directly: what parses gives finite values > 0 under
/// both spacings, and what does not is one line.
#[test]
fn generated_lists_and_ranges_give_usable_values_or_one_line() {
    let mut runner = TestRunner::new(Config {
        cases: cases(),
        failure_persistence: None,
        ..Config::default()
    });
    let text = prop_oneof![
        1 => extreme_number(),
        1 => prop::collection::vec(extreme_number(), 1..5).prop_map(|v| v.join(",")),
        2 => (extreme_number(), extreme_number(), 0usize..200)
            .prop_map(|(a, b, n)| format!("{a}:{b}:{n}")),
    ];
    let accepted = Cell::new(0usize);
    let result = runner.run(&text, |s| {
        match s.parse::<Values>() {
            Ok(v) => {
                accepted.set(accepted.get() + 1);
                check_values(&v)?;
            }
            Err(e) => prop_assert!(!e.contains('\n') && !e.is_empty(), "{s:?}: {e:?}"),
        }
        Ok(())
    });
    eprintln!("depth values: {} accepted", accepted.get());
    if let Err(e) = result {
        panic!("{e}");
    }
}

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
        &["rtol", "max_iter", "max_halvings", "stagnation_rtol"],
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
    let mut runner = TestRunner::new(Config {
        cases: cases(),
        failure_persistence: None,
        ..Config::default()
    });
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
