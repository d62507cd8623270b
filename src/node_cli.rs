//! The arguments every node binary takes, and loading its scenario the same way in each.

use std::path::PathBuf;

use anyhow::Result;
use lashsim_scenario::{Built, Scenario};

/// Common node arguments.
#[derive(Debug, Clone, clap::Args)]
pub struct NodeArgs {
    /// Scenario file (TOML); the embedded paper scenario if omitted.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Override a scenario field, as for `lashsim simulate`.
    #[arg(long = "set", value_name = "FIELD=VALUE")]
    pub set: Vec<String>,
    /// Run id: the services live under `lashsim/<run>/`.
    #[arg(long)]
    pub run: String,
}

/// A node's loaded scenario.
#[derive(Debug)]
pub struct Loaded {
    /// The scenario.
    pub scenario: Scenario,
    /// Its name in messages.
    pub file: String,
    /// Its text.
    pub text: String,
    /// Built and checked.
    pub built: Built,
}

impl NodeArgs {
    /// Load and build the scenario.
    pub fn load(&self) -> Result<Loaded> {
        crate::cosim::check_run_id(&self.run)?;
        let (scenario, file, text) = load_scenario(self.scenario.as_deref(), &self.set)?;
        let built = scenario.build(&file)?;
        crate::record::check_capacity(&built).map_err(|e| anyhow::anyhow!("{file}: {e}"))?;
        Ok(Loaded { scenario, file, text, built })
    }
}

/// Load the scenario at `path` (file paths in it resolve against its directory), or the
/// embedded paper scenario; returns it with its name for messages and its text. The CLI and
/// every node load scenarios through this one function, so that they build the same model.
pub fn load_scenario(path: Option<&std::path::Path>, overrides: &[String]) -> Result<(Scenario, String, String)> {
    match path {
        Some(p) => {
            let text = std::fs::read_to_string(p)
                .map_err(|e| anyhow::anyhow!("{}: cannot read the scenario: {e}", p.display()))?;
            let name = p.display().to_string();
            let mut scenario = Scenario::parse(&text, &name, overrides)?;
            scenario.base_dir = p.parent().map(|d| d.to_path_buf());
            Ok((scenario, name, text))
        }
        None => Ok((
            Scenario::parse(lashsim_scenario::PAPER_SCENARIO, lashsim_scenario::PAPER_SCENARIO_NAME, overrides)?,
            lashsim_scenario::PAPER_SCENARIO_NAME.to_string(),
            lashsim_scenario::PAPER_SCENARIO.to_string(),
        )),
    }
}

/// An error and its causes on one line, `a: b: c`, each said once: libraries that wrap an
/// error in one that prints the same text (zstd's inside mcap's) would otherwise repeat it.
pub fn chain(e: &anyhow::Error) -> String {
    let mut parts: Vec<String> = Vec::new();
    for c in e.chain() {
        let t = c.to_string();
        // A context that already ends with its cause's text (`{0}` wrappers) says it twice.
        if let Some(last) = parts.last_mut()
            && let Some(head) = last.strip_suffix(&t)
        {
            *last = head.trim_end_matches([':', ' ']).to_string();
        }
        if !parts.contains(&t) {
            parts.push(t);
        }
    }
    parts.retain(|p| !p.is_empty());
    parts.join(": ")
}

/// Run a node's main, printing the error chain and exiting non-zero on failure.
pub fn main(label: &str, f: impl FnOnce() -> Result<()>) -> std::process::ExitCode {
    match f() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            // A closed stderr (the launcher has gone) must not turn an error into a panic.
            crate::cosim::writeln_err(&format!("{label}: error: {}", chain(&e)));
            std::process::ExitCode::FAILURE
        }
    }
}
