//! One module per subcommand.

pub mod csm;
pub mod foxglove;
pub mod foxglove_door;
pub mod inspect;
pub mod launch;
pub mod layout;
pub mod link;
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
            // Short (1e308, not 309 digits), and as before for every plausible duration: the
            // override is recorded, and the sample recording is remade byte for byte.
            overrides.push(format!("solver.duration_s={}", lashsim_scenario::num(d)));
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

/// The error a command returns under `--check` when its verdict fails: `main` makes it exit
/// status 1, where every other error under `--check` is 2 (bad input, a run not made).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct Fails(pub String);

/// Under `--check`, a failing verdict is the error [`Fails`].
pub fn check_verdict(check: bool, verdict: &lashsim::verdict::Verdict) -> anyhow::Result<()> {
    if check && !verdict.holds { Err(Fails(verdict.line.clone()).into()) } else { Ok(()) }
}

/// The prescriptive verdict for the scenario's trailer (the Code's advanced method), or why
/// there is none.
pub fn write_prescriptive_for(
    o: &mut impl std::io::Write,
    scenario: &lashsim_scenario::Scenario,
    file: &str,
) -> std::io::Result<()> {
    let method = lashsim_csm::Method::Advanced;
    match scenario
        .cargo_unit(file, None, method)
        .map_err(|e| e.to_string())
        .and_then(|u| lashsim_csm::check(&u, method).map_err(|e| e.to_string()))
    {
        Ok(report) => lashsim::verdict::write_prescriptive(o, &report),
        Err(e) => writeln!(o, "prescriptive check: not made: {e}"),
    }
}
