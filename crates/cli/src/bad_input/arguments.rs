//! Generated argument vectors through the program's parser (clap and the value parsers
//! of `ranges`), and generated depth lists and ranges through `Values` directly.

use std::cell::Cell;

use clap::error::{ContextKind, ContextValue, ErrorKind};
use clap::Parser;
use proptest::prelude::*;

use super::runner;
use crate::ranges::Values;
use crate::{one_line, Cli, Command};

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
    let mut runner = runner();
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
    let mut runner = runner();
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
