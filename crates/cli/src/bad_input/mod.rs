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
//! `PROPTEST_CASES` overrides the number of cases (default 10 000 per test). The seed is
//! fixed: every run throws the same cases.

mod arguments;
mod configuration;

use proptest::test_runner::{Config, TestRng, TestRunner};

/// Cases per property (10 000 unless `PROPTEST_CASES` says otherwise).
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(10_000)
}

/// A test runner of [`cases`] cases that records no failure files, with a fixed seed (the
/// same cases in every run, so that CI is reproducible).
fn runner() -> TestRunner {
    let config = Config {
        cases: cases(),
        failure_persistence: None,
        ..Config::default()
    };
    let rng = TestRng::deterministic_rng(config.rng_algorithm);
    TestRunner::new_with_rng(config, rng)
}
