//! `shellindent`: the command-line program.
use clap::{Parser, Subcommand};

// The figure writer for `paper` and `curve`; unused until those commands land.
#[allow(dead_code, unused_imports)]
mod figure;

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
    /// Print the version and the paper this program implements.
    About,
}

fn main() -> anyhow::Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::About => {
            println!("shellindent {}", env!("CARGO_PKG_VERSION"));
        }
    }
    Ok(())
}
