//! `lashsim scenario`: print the embedded default scenario, to start a new one from.

use anyhow::Result;

/// Arguments of `lashsim scenario`.
#[derive(Debug, clap::Args)]
pub struct Args {}

/// Print the embedded scenario exactly as shipped (with its comments).
pub fn run(_: Args) -> Result<()> {
    use std::io::Write;
    std::io::stdout().write_all(lashsim_scenario::PAPER_SCENARIO.as_bytes())?;
    Ok(())
}
