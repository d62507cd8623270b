//! `lashsim-recorder`: records every `lashsim/<run>/...` service to MCAP.

use std::io::Write;
use std::path::PathBuf;

use clap::Parser;
use iceoryx2::prelude::*;
use lashsim::node_cli::NodeArgs;

/// Record one run to MCAP.
#[derive(Debug, Parser)]
#[command(name = "lashsim-recorder", version)]
struct Args {
    #[command(flatten)]
    common: NodeArgs,
    /// The recording.
    #[arg(long, value_name = "FILE.mcap")]
    out: PathBuf,
}

fn main() -> std::process::ExitCode {
    lashsim::node_cli::main("recorder", || {
        let a = Args::parse();
        lashsim::cosim::install_stop_handler();
        let loaded = a.common.load()?;
        let w = lashsim::record::create(&a.out)?;
        let info =
            lashsim::record::run_info(&loaded.built, &a.common.run, &loaded.scenario.name, &loaded.text, &a.common.set);
        let mut rec = lashsim::record::BackgroundRecorder::spawn(lashsim_recording::Recorder::new(w, &info)?)?;
        let node = lashsim::cosim::make_node::<ipc::Service>("lashsim-recorder")?;
        let decimation = loaded.scenario.output.decimation as u64;
        let steps = loaded.built.steps;
        let result = lashsim::cosim::recorder_node(
            &node,
            &a.common.run,
            steps,
            |k, ship, state, lashings, supports| {
                if k % decimation == 0 {
                    rec.push_messages(ship, state, lashings, supports)?;
                }
                Ok(())
            },
            // Progress for `lashsim launch`, on stdout: "progress <step> <steps>".
            |k| {
                println!("progress {k} {steps}");
                let _ = std::io::stdout().flush();
            },
        );
        // Whatever happened, finish the file so that everything recorded stays readable.
        let completed = matches!(result, Ok((_, true)));
        rec.finish(completed)?;
        let (last, _) = result?;
        println!("progress {} {steps}", last.unwrap_or(0));
        if !completed {
            anyhow::bail!(
                "stopped before the end of the run; the recording holds steps up to {}",
                last.map_or("none".into(), |k| k.to_string())
            );
        }
        Ok(())
    })
}
