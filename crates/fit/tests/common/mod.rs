//! Shared by the tests: one model with its tables cached under the target folder (so that
//! the tests of a run, and later runs, tabulate once).

use shellindent_fit::force_model::{ForceModel, Join};
use std::sync::OnceLock;

pub fn model() -> &'static ForceModel {
    static M: OnceLock<ForceModel> = OnceLock::new();
    M.get_or_init(|| {
        let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("fit-cache");
        ForceModel::new(Join::Continuous, Some(dir)).expect("the model tables build")
    })
}
