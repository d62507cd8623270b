//! One module per subcommand.

pub mod csm;
pub mod launch;
pub mod motion;
pub mod scenario;
pub mod simulate;

use std::path::Path;

use anyhow::Result;
use lashsim_scenario::{PAPER_SCENARIO, PAPER_SCENARIO_NAME, Scenario};

/// Load the scenario at `path`, or the embedded paper scenario; returns it with its name
/// for messages and its text.
pub fn load_scenario(path: Option<&Path>, overrides: &[String]) -> Result<(Scenario, String, String)> {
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
            Scenario::parse(PAPER_SCENARIO, PAPER_SCENARIO_NAME, overrides)?,
            PAPER_SCENARIO_NAME.into(),
            PAPER_SCENARIO.into(),
        )),
    }
}
