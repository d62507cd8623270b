//! `lashsim-trailer-dynamics`: integrates the trailer against `lashsim/<run>/ship/motion` and
//! publishes `lashsim/<run>/trailer/{state,lashings,supports}`.

use clap::Parser;
use iceoryx2::prelude::*;
use lashsim_bus::node::NodeArgs;

/// Integrate the lashed trailer for one run.
#[derive(Debug, Parser)]
#[command(name = "lashsim-trailer-dynamics", version)]
struct Args {
    #[command(flatten)]
    common: NodeArgs,
    /// Reliable subscribers of each output to wait for (the recorder).
    #[arg(long, default_value_t = 1)]
    subscribers: usize,
}

fn main() -> std::process::ExitCode {
    lashsim_bus::node::main("trailer-dynamics", || {
        let a = Args::parse();
        lashsim_bus::install_stop_handler();
        let loaded = a.common.load()?;
        let node = lashsim_bus::make_node::<ipc::Service>("lashsim-trailer-dynamics")?;
        lashsim_trailer_dynamics::trailer_node(
            &node,
            &a.common.run,
            &loaded.scenario.name,
            &loaded.built,
            a.subscribers,
            Some(&loaded.resolved),
        )
    })
}
