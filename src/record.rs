//! Recording an in-process run to MCAP: the same channels and payloads as the co-simulation.

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use anyhow::{Context, Result};
use lashsim_messages::{LashingsMsg, ShipMotionMsg, SupportsMsg, TrailerStateMsg};
use lashsim_model::{Outputs, Simulator};
use lashsim_recording::{Recorder, RunInfo};
use lashsim_scenario::Built;
use lashsim_seakeeping::ShipMotion;

/// lashsim's version and git revision, for recordings.
pub fn version() -> (String, String) {
    (env!("CARGO_PKG_VERSION").to_string(), env!("LASHSIM_GIT_REVISION").to_string())
}

/// What a recording of `built` says about its run.
pub fn run_info(built: &Built, run_id: &str, scenario_name: &str, scenario_text: &str) -> RunInfo {
    let (version, git_revision) = version();
    RunInfo {
        run_id: run_id.to_string(),
        scenario_name: scenario_name.to_string(),
        scenario_text: scenario_text.to_string(),
        lashing_ids: built.model.params().lashings.iter().map(|l| l.id.clone()).collect(),
        version,
        git_revision,
    }
}

/// Create the output file (and its directory), failing early with the path named.
pub fn create(path: &Path) -> Result<BufWriter<File>> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create the directory", dir.display()))?;
    }
    let f = File::create(path).with_context(|| format!("{}: cannot write the recording", path.display()))?;
    Ok(BufWriter::with_capacity(1 << 20, f))
}

/// Write one step's four messages.
pub fn record_step(
    rec: &mut Recorder<BufWriter<File>>,
    k: u64,
    ship: &ShipMotion,
    sim: &Simulator,
    out: &Outputs,
) -> Result<()> {
    rec.step(
        &ShipMotionMsg::new(k, ship),
        &TrailerStateMsg::new(k, sim.state()),
        &LashingsMsg::new(k, out),
        &SupportsMsg::new(k, out),
    )?;
    Ok(())
}
