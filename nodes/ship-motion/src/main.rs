//! `lashsim-ship-motion`: publishes the scenario's ship motion on `lashsim/<run>/ship/motion`.

use clap::Parser;
use iceoryx2::prelude::*;
use lashsim::node_cli::NodeArgs;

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
}

fn main() -> std::process::ExitCode {
    lashsim::node_cli::main("ship-motion", || {
        let a = Args::parse();
        lashsim::cosim::install_stop_handler();
        if let Some(f) = a.realtime {
            lashsim::cosim::check_realtime(f)?;
        }
        let loaded = a.common.load()?;
        let node = lashsim::cosim::make_node::<ipc::Service>("lashsim-ship-motion")?;
        let source = match &a.replay {
            Some(path) => {
                lashsim::cosim::ShipSource::Recorded(lashsim::cosim::recorded_ship_motion(path, &loaded.built)?)
            }
            None => lashsim::cosim::ShipSource::Scenario,
        };
        lashsim::cosim::ship_motion_node(&node, &a.common.run, &loaded.built, a.realtime, a.subscribers, source)
    })
}
