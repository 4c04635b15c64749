//! `shellindent`: the command-line program.
use clap::{Parser, Subcommand};

mod commands;
mod output;
mod ranges;

#[cfg(test)]
mod bad_input;

/// Indentation and wrinkling of thin, pressurized, elastic shells
/// (Vella, Ebrahimi, Vaziri & Davidovitch, EPL 2015).
#[derive(Parser)]
#[command(name = "shellindent", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The axisymmetric (unwrinkled) shell: force, hoop stress and the compressive zone.
    ///
    /// All quantities are dimensionless as in the paper's SI: depth Δ = δR/ℓ_p², force
    /// F = f/(pℓ_p²), radii ρ = r/ℓ_p, stresses in units of pR, with ℓ_p = (pR³/Et)^{1/2} and
    /// τ = pR²/(Et·B)^{1/2}. Without --tau the membrane model (τ = ∞) is solved, in which the
    /// hoop stress may turn compressive (the "perfectly axisymmetric" shell).
    Axisym(commands::axisym::AxisymArgs),
    /// The wrinkled shell (tension-field theory, τ = ∞): the wrinkled annulus L_I < ρ < L_O,
    /// the force and C (Ψ = C in the annulus, σ_rr = C/ρ).
    ///
    /// Dimensionless as in the paper's SI: Δ = δR/ℓ_p², F = f/(pℓ_p²), L_I, L_O in ℓ_p, C in
    /// pRℓ_p. Only depths above the onset of wrinkling Δ_c ≈ 2.52 are wrinkled.
    Ft(commands::tension_field::FtArgs),
    /// The constants of the large-indentation limit, each computed from its defining equation
    /// (SI "Analytical results in the limit of large indentations").
    Constants(commands::constants::ConstantsArgs),
    /// Energies of the wrinkled shell at depth Δ and the wrinkle number m* that minimises the
    /// sub-dominant (stretching + bending) energy of the wrinkles (main text eq. (17), the scaling of m).
    ///
    /// Energies in units of pℓ_p⁴/R (= pRδ² at Δ = 1).
    Wrinkles(commands::wrinkles::WrinklesArgs),
    /// Reproduce the paper's figures 2, 3 and 4 (SVG, PNG and the CSV of every curve) and its
    /// table of constants (Markdown and JSON) from the theory.
    ///
    /// fig2: L_I/ℓ_p and L_O/ℓ_p against Δ = δR/ℓ_p²; fig3: F/(pℓ_p²) against Δ with the stiffness
    /// k = F/(pRδ) in an inset; fig4: cross-sections ζ/δ against r/(δR)^{1/2} at Δ = 6.1, 15 and
    /// 90.3. Simulation points, where the paper shows them, come from --sim.
    Paper(commands::paper::PaperArgs),
    /// The force on a point indenter against depth for a physical shell (SI units in and out),
    /// with the regime at each depth, the onset of wrinkling, the wrinkled zone and the
    /// predicted number of wrinkles.
    ///
    /// Regimes: "linear" (F within 1% of the linear pressurized stiffness with bending),
    /// "axisymmetric" (below the onset of wrinkling, the model with bending), "wrinkled"
    /// (tension-field theory), "isometry" (wrinkled, F within 1% of 1.99 pRδ). Defaults: the
    /// paper's aluminium sphere.
    Curve(commands::curve::CurveArgs),
    /// Simulate the inflation and point indentation of a thin elastic shell (geometrically
    /// nonlinear Kirchhoff–Love shell on a triangle mesh), from a TOML configuration in SI
    /// units (unknown keys are rejected; missing ones take the paper's shell: E = 70 GPa,
    /// ν = 0.3, R = 1 m, t = 0.3 mm, p = 0.1 MPa).
    ///
    /// Writes into the output folder: force.csv (F(δ) per load step, N and m), summary.json
    /// (resolved configuration, version, solver statistics), step_NNNN.vtu with a
    /// simulation.pvd index for ParaView, and checkpoint.json, from which an interrupted run
    /// resumes at its last converged load step.
    Simulate(commands::simulate::SimulateArgs),
    /// Linear stability of the indented shell with bending: the neutral curve Δ_n(m; τ),
    /// the onset of wrinkling Δ_c(τ) and the wrinkle number m_c(τ) (ours, beyond the paper).
    Stability(commands::stability::StabilityArgs),
}

/// A clap error as one line: its first paragraph (the message and, where clap lists them
/// on the lines below, the arguments it is about), without the usage and the tips.
fn one_line(e: &clap::Error) -> String {
    let text = e.render().to_string();
    let parts: Vec<&str> = text
        .lines()
        .take_while(|l| !l.trim().is_empty())
        .map(str::trim)
        .collect();
    if parts.is_empty() {
        "error: invalid arguments".to_owned()
    } else {
        parts.join(" ")
    }
}

fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Axisym(a) => commands::axisym::run(a),
        Command::Ft(a) => commands::tension_field::run(a),
        Command::Constants(a) => commands::constants::run(a),
        Command::Wrinkles(a) => commands::wrinkles::run(a),
        Command::Paper(a) => commands::paper::run(a),
        Command::Curve(a) => commands::curve::run(a),
        Command::Simulate(a) => commands::simulate::run(a),
        Command::Stability(a) => commands::stability::run(a),
    }
}

fn main() -> std::process::ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                let _ = e.print();
                return if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand {
                    std::process::ExitCode::from(2)
                } else {
                    std::process::ExitCode::SUCCESS
                };
            }
            eprintln!("{}", one_line(&e));
            return std::process::ExitCode::from(2);
        }
    };
    match run(cli) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e)
            if e.chain().any(|c| {
                c.downcast_ref::<std::io::Error>()
                    .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
            }) =>
        {
            // The reader of our output went away (e.g. `| head`): not an error.
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            // One line: the error and its causes, joined.
            let msg = e
                .chain()
                .map(|c| c.to_string())
                .collect::<Vec<_>>()
                .join(": ");
            eprintln!("error: {}", msg.replace('\n', " "));
            std::process::ExitCode::from(1)
        }
    }
}
