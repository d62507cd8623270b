//! The `lashsim` command line.

use clap::{Parser, Subcommand};

mod cmd;

/// Simulate a semi-trailer lashed to the deck of a Ro/Ro ship.
#[derive(Debug, Parser)]
#[command(name = "lashsim", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a scenario in one process and print a summary.
    Simulate(cmd::simulate::Args),
    /// Print the embedded default scenario (the paper's case).
    Scenario(cmd::scenario::Args),
}

fn main() -> std::process::ExitCode {
    let cli = Cli::parse();
    let result = match cli.command.unwrap_or(Command::Simulate(cmd::simulate::Args::default())) {
        Command::Simulate(a) => cmd::simulate::run(a),
        Command::Scenario(a) => cmd::scenario::run(a),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            std::process::ExitCode::FAILURE
        }
    }
}
