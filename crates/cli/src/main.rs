//! `shellindent`: the command-line program.
use clap::{Parser, Subcommand};

mod commands;
// The figure writer for `paper` and `curve` (parts of its API serve tests only).
#[allow(dead_code)]
mod figure;
mod output;
mod ranges;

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
    /// The axisymmetric shell: force, hoop stress, onset of wrinkling (membrane, or with
    /// bending for --tau).
    Axisym(commands::axisym::AxisymArgs),
    /// The wrinkled shell in tension-field theory: L_I, L_O, F, C.
    Ft(commands::tension_field::FtArgs),
    /// The constants of the large-indentation limit (λ_O, μ, F/Δ, A, f, λ_I, ...).
    Constants(commands::constants::ConstantsArgs),
    /// Energies of the wrinkled shell and the predicted wrinkle number.
    Wrinkles(commands::wrinkles::WrinklesArgs),
    /// Reproduce the paper's figures 2-4 and its table of constants.
    Paper(commands::paper::PaperArgs),
    /// The force curve of a physical shell in SI units (defaults: the paper's sphere).
    Curve(commands::curve::CurveArgs),
    /// Simulate the indented shell (geometrically nonlinear thin-shell finite elements).
    Simulate(commands::simulate::SimulateArgs),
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
            // One line: clap's first line names the argument and the value.
            let text = e.render().to_string();
            eprintln!(
                "{}",
                text.lines().next().unwrap_or("error: invalid arguments")
            );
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
