//! The paper's table of constants: each computed constant beside the value the paper
//! prints, with the difference and whether it agrees to the printed precision (Markdown and
//! JSON).

use super::Theory;
use anyhow::Result;
use serde_json::json;
use shellindent_files::write_atomic;
use std::path::{Path, PathBuf};

/// One row of the table of constants.
struct Row {
    name: &'static str,
    symbol: &'static str,
    ours: f64,
    paper: f64,
    /// The paper's printed precision: a unit in its last digit.
    unit: f64,
    printed: &'static str,
    source: &'static str,
}

/// Writes `table.md` and `table.json` into `dir` and returns their paths.
pub fn write(t: &Theory, dir: &Path) -> Result<Vec<PathBuf>> {
    let (consts, onset) = (&t.consts, &t.onset);
    let rows = [
        Row {
            name: "outer radius of the wrinkles",
            symbol: "λ_O = L_O/(δR)^{1/2}",
            ours: consts.lambda_outer,
            paper: 1.19013,
            unit: 1e-5,
            printed: "1.19013",
            source: "eq. FTout",
        },
        Row {
            name: "stress in the annulus",
            symbol: "μ = C/(p δ^{1/2} R^{3/2})",
            ours: consts.mu,
            paper: 0.328944,
            unit: 1e-6,
            printed: "0.328944",
            source: "SI eq. mu",
        },
        Row {
            name: "stiffness",
            symbol: "F/(pRδ)",
            ours: consts.stiffness,
            paper: 1.990001,
            unit: 1e-6,
            printed: "1.990001",
            source: "SI, eq. FTforcelaw",
        },
        Row {
            name: "core constant",
            symbol: "A",
            ours: consts.core_a,
            paper: -0.696529,
            unit: 1e-6,
            printed: "-0.696529",
            source: "SI, inner tensile region",
        },
        Row {
            name: "core force factor",
            symbol: "f",
            ours: consts.core_f,
            paper: 1.81527,
            unit: 1e-5,
            printed: "1.81527",
            source: "SI, inner tensile region",
        },
        Row {
            name: "inner radius of the wrinkles",
            symbol: "λ_I = L_I (δR)^{1/2}/ℓ_p²",
            ours: consts.lambda_inner,
            paper: 1.16923,
            unit: 1e-5,
            printed: "1.16923",
            source: "eq. FTin",
        },
        Row {
            name: "universal shape, r/(δR)^{1/2}",
            symbol: "coefficient of x",
            ours: consts.shape_sqrt[0],
            paper: 0.963,
            unit: 1e-3,
            printed: "0.963",
            source: "eq. UniversalShape",
        },
        Row {
            name: "universal shape, r/(δR)^{1/2}",
            symbol: "coefficient of x²",
            ours: consts.shape_sqrt[1],
            paper: 0.5,
            unit: 0.1,
            printed: "1/2",
            source: "eq. UniversalShape",
        },
        Row {
            name: "universal shape, r/(δR)^{1/2}",
            symbol: "coefficient of −x³",
            ours: consts.shape_sqrt[2],
            paper: 0.507,
            unit: 1e-3,
            printed: "0.507",
            source: "eq. UniversalShape",
        },
        Row {
            name: "universal shape, r/L_O",
            symbol: "coefficient of ξ",
            ours: consts.shape_outer[0],
            paper: 1.146,
            unit: 1e-3,
            printed: "1.146",
            source: "SI eq. MeanShape",
        },
        Row {
            name: "universal shape, r/L_O",
            symbol: "coefficient of ξ²",
            ours: consts.shape_outer[1],
            paper: 0.708,
            unit: 1e-3,
            printed: "0.708",
            source: "SI eq. MeanShape",
        },
        Row {
            name: "universal shape, r/L_O",
            symbol: "coefficient of −ξ³",
            ours: consts.shape_outer[2],
            paper: 0.854,
            unit: 1e-3,
            printed: "0.854",
            source: "SI eq. MeanShape",
        },
        Row {
            name: "gas work, wrinkly isometry",
            symbol: "U_gas/(pRδ²)",
            ours: consts.gas_work,
            paper: 0.995,
            unit: 1e-3,
            printed: "0.995",
            source: "eq. FTUgas",
        },
        Row {
            name: "gas work, mirror buckling",
            symbol: "U_gas/(pRδ²)",
            ours: consts.gas_work_mirror,
            paper: std::f64::consts::FRAC_PI_2,
            unit: 1e-12,
            printed: "π/2",
            source: "Conclusion",
        },
        Row {
            name: "onset of wrinkling",
            symbol: "Δ_c",
            ours: onset.delta_c,
            paper: 2.52,
            unit: 1e-2,
            printed: "2.52",
            source: "main text",
        },
        Row {
            name: "onset radius",
            symbol: "r_c/ℓ_p",
            ours: onset.rho_c,
            paper: 0.58,
            unit: 1e-2,
            printed: "0.58",
            source: "main text",
        },
    ];
    let mut md = String::from(
        "# The paper's constants\n\nComputed by `shellindent paper` from their defining equations (see `shellindent-theory`'s `asymptotics` and `onset`); *agrees* means within half a unit of the last digit the paper prints.\n\n| quantity | symbol | shellindent | paper | difference | agrees | source |\n|---|---|---|---|---|---|---|\n",
    );
    let mut json_rows = vec![];
    for r in &rows {
        let diff = r.ours - r.paper;
        let agrees = diff.abs() <= 0.5 * r.unit + 1e-12;
        md.push_str(&format!(
            "| {} | {} | {:.7} | {} | {:+.2e} | {} | {} |\n",
            r.name,
            r.symbol,
            r.ours,
            r.printed,
            diff,
            if agrees { "yes" } else { "no" },
            r.source
        ));
        json_rows.push(json!({
            "quantity": r.name, "symbol": r.symbol, "shellindent": r.ours, "paper": r.printed,
            "paper_value": r.paper, "difference": diff, "agrees": agrees, "source": r.source,
        }));
    }
    md.push_str(&format!(
        "\nr_c: the paper's 0.58 is not reproduced. The minimum of the hoop stress at the onset sits at ρ_c = {:.7}, and an independent scipy computation with another formulation (bench/REFERENCE.md) gives 0.5724518122; the paper's value presumably comes from the coarser numerics of the earlier work it cites (Vella et al. 2011).\n",
        onset.rho_c
    ));
    let table_md = dir.join("table.md");
    write_atomic(&table_md, md.as_bytes())?;
    let table_json = dir.join("table.json");
    let doc = json!({
        "version": env!("CARGO_PKG_VERSION"),
        "constants": json_rows,
        "onset": {"delta_c": onset.delta_c, "rho_c": onset.rho_c, "force_c": onset.force_c},
    });
    write_atomic(&table_json, serde_json::to_string_pretty(&doc)?.as_bytes())?;
    Ok(vec![table_md, table_json])
}
