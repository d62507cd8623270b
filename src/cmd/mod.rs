//! One module per subcommand.

pub mod csm;
pub mod inspect;
pub mod launch;
pub mod list;
pub mod monitor;
pub mod motion;
pub mod replay;
pub mod scenario;
pub mod simulate;
pub mod sweep;

use std::path::Path;

use anyhow::Result;
use lashsim_scenario::Scenario;

/// The scenario a command runs: a file or the embedded one, its duration and `--set` overrides.
#[derive(Debug, Default, Clone, clap::Args)]
pub struct ScenarioArgs {
    /// Scenario file (TOML); the embedded paper scenario if omitted.
    pub scenario: Option<std::path::PathBuf>,
    /// Simulated duration, s (overrides solver.duration_s).
    #[arg(long)]
    pub duration: Option<f64>,
    /// Override a scenario field by its dotted path, e.g. `--set lashings[0].pretension_kn=10`.
    #[arg(long = "set", value_name = "FIELD=VALUE")]
    pub set: Vec<String>,
}

impl ScenarioArgs {
    /// Load it: (scenario, name for messages, text).
    pub fn load(&self) -> Result<(Scenario, String, String)> {
        if let Some(d) = self.duration
            && !(d.is_finite() && d > 0.0)
        {
            anyhow::bail!("--duration takes a positive number of seconds, got {}", lashsim_scenario::num(d));
        }
        load_scenario(self.scenario.as_deref(), &self.overrides())
    }
    /// The overrides, `--duration` included.
    pub fn overrides(&self) -> Vec<String> {
        let mut overrides = self.set.clone();
        if let Some(d) = self.duration {
            overrides.push(format!("solver.duration_s={d}"));
        }
        overrides
    }
}

/// The files a command reads for a scenario, which none of its outputs may replace: the
/// scenario file (when there is one) and the files it names (a motion CSV, a WAMIT table).
pub fn inputs_of(path: Option<&Path>, scenario: &Scenario) -> Vec<std::path::PathBuf> {
    path.map(Path::to_path_buf).into_iter().chain(scenario.input_files()).collect()
}

/// Load the scenario at `path`, or the embedded paper scenario; returns it with its name
/// for messages and its text.
pub fn load_scenario(path: Option<&Path>, overrides: &[String]) -> Result<(Scenario, String, String)> {
    lashsim_bus::node::load_scenario(path, overrides)
}
