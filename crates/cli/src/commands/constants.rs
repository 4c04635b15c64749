//! `shellindent constants`: the large-indentation constants of the wrinkly isometry.

use super::{num, record};
use crate::output;
use anyhow::Result;
use clap::Args;
use serde_json::json;
use shellindent_theory::asymptotics::Constants;

/// The constants of the large-indentation limit, each computed from its defining equation
/// (SI "Analytical results in the limit of large indentations").
#[derive(Args, Debug)]
pub struct ConstantsArgs {
    #[command(flatten)]
    pub output: crate::output::FormatArgs,
}

pub fn run(a: ConstantsArgs) -> Result<()> {
    let c = Constants::compute();
    let rec = record(vec![
        ("lambda_outer", num(c.lambda_outer)),
        ("mu", num(c.mu)),
        ("stiffness", num(c.stiffness)),
        ("core_a", num(c.core_a)),
        ("core_f", num(c.core_f)),
        ("lambda_inner", num(c.lambda_inner)),
        ("gas_work", num(c.gas_work)),
        ("gas_work_mirror", num(c.gas_work_mirror)),
        ("shape_sqrt", json!(c.shape_sqrt)),
        ("shape_outer", json!(c.shape_outer)),
    ]);
    output::print(
        &[rec],
        a.output.format(),
        &[],
        Some("L_O = λ_O (δR)^{1/2}, C = μ p δ^{1/2} R^{3/2}, F = stiffness·pRδ, L_I/ℓ_p = λ_I (ℓ_p²/δR)^{1/2}, U_gas = gas_work·pRδ²"),
    )
}
