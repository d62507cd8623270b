//! `lashsim-ship-motion`: publishes the scenario's ship motion on `lashsim/<run>/ship/motion`.

use clap::Parser;
use iceoryx2::prelude::*;
use lashsim_bus::node::NodeArgs;

/// Publish the ship's motion for one run.
#[derive(Debug, Parser)]
#[command(name = "lashsim-ship-motion", version)]
struct Args {
    #[command(flatten)]
    common: NodeArgs,
    /// Pace by the wall clock, FACTOR times real time.
    #[arg(long, value_name = "FACTOR")]
    realtime: Option<f64>,
    /// Reliable subscribers to wait for before the first sample (trailer node and recorder).
    #[arg(long, default_value_t = 2)]
    subscribers: usize,
    /// Publish the ship motion recorded in this file instead of the scenario's
    /// (`lashsim replay --resimulate`).
    #[arg(long, value_name = "FILE.mcap")]
    replay: Option<std::path::PathBuf>,
    /// Tests only: after publishing step N, say `held at step N` and wait (see `Hold`).
    #[arg(long, hide = true, value_name = "N")]
    hold_at_step: Option<u64>,
    /// Tests only: the held node goes on once this file exists.
    #[arg(long, hide = true, value_name = "FILE", requires = "hold_at_step")]
    release_file: Option<std::path::PathBuf>,
}

fn main() -> std::process::ExitCode {
    lashsim_bus::node::main("ship-motion", || {
        let a = Args::parse();
        lashsim_bus::install_stop_handler();
        if let Some(f) = a.realtime {
            lashsim_bus::check_realtime(f)?;
        }
        let loaded = a.common.load()?;
        if let Some(k) = a.hold_at_step.filter(|&k| k > loaded.built.steps) {
            anyhow::bail!("--hold-at-step {k} is past the run's last step, {}", loaded.built.steps);
        }
        if let Some(f) = &a.release_file {
            let dir = f.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
            if !dir.is_dir() {
                anyhow::bail!("--release-file {}: its directory does not exist", f.display());
            }
        }
        let node = lashsim_bus::make_node::<ipc::Service>("lashsim-ship-motion")?;
        let source = match &a.replay {
            Some(path) => lashsim_ship_motion::ShipSource::Recorded(lashsim_ship_motion::recorded_ship_motion(
                path,
                &loaded.built,
            )?),
            None => lashsim_ship_motion::ShipSource::Scenario,
        };
        let hold = a.hold_at_step.map(|step| lashsim_ship_motion::Hold { step, release: a.release_file.clone() });
        lashsim_ship_motion::ship_motion_node(
            &node,
            &a.common.run,
            &loaded.built,
            a.realtime,
            a.subscribers,
            source,
            hold.as_ref(),
        )
    })
}
