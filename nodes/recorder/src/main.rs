//! `lashsim-recorder`: records every `lashsim/<run>/...` service to MCAP.

use std::io::Write;
use std::path::PathBuf;

use anyhow::Context as _;
use clap::Parser;
use iceoryx2::prelude::*;
use lashsim_bus::node::NodeArgs;

/// Record one run to MCAP.
#[derive(Debug, Parser)]
#[command(name = "lashsim-recorder", version)]
struct Args {
    #[command(flatten)]
    common: NodeArgs,
    /// The recording.
    #[arg(long, value_name = "FILE.mcap")]
    out: PathBuf,
    /// Replace the recording if it exists.
    #[arg(long)]
    overwrite: bool,
    /// An input of the run (a recording it replays), which the recording must not replace.
    #[arg(long, value_name = "FILE")]
    input: Vec<PathBuf>,
}

fn main() -> std::process::ExitCode {
    lashsim_bus::node::main("recorder", || {
        let a = Args::parse();
        lashsim_bus::install_stop_handler();
        let loaded = a.common.load()?;
        // The run's inputs, the scenario's own files included: the recording replaces none.
        let read: Vec<PathBuf> = loaded
            .resolved
            .file
            .iter()
            .cloned()
            .chain(loaded.scenario.input_files())
            .chain(a.input.iter().cloned())
            .collect();
        let inputs: Vec<&std::path::Path> = read.iter().map(PathBuf::as_path).collect();
        let info = lashsim_recording::run_info(
            &loaded.built,
            &a.common.run,
            &loaded.scenario.name,
            &loaded.text,
            &loaded.resolved.overrides,
        );
        let mut rec = lashsim_recording::start(&a.out, a.overwrite, &inputs, &info)?;
        let node = lashsim_bus::make_node::<ipc::Service>("lashsim-recorder")?;
        let decimation = loaded.scenario.output.decimation as u64;
        let steps = loaded.built.steps;
        let result = lashsim_recorder::recorder_node(
            &node,
            &a.common.run,
            steps,
            |_, (ship, state, lashings, supports, events)| {
                rec.push_messages(decimation, ship, state, lashings, supports, events)
            },
            // Progress for `lashsim launch`, on stdout: "progress <step> <steps>". A launcher
            // that has gone (a closed pipe) is no reason to stop recording: the parent-death
            // signal stops the run, and the file is then finished.
            |k| {
                let mut o = std::io::stdout();
                let _ = writeln!(o, "progress {k} {steps}").and_then(|()| o.flush());
            },
        );
        // Whatever happened, finish the file so that everything recorded stays readable. The
        // run's own error, if it had one, is the one to report: it says why the file ends.
        let completed = matches!(result, Ok((_, true)));
        let finished = rec.finish(completed);
        let (last, _) = result?;
        finished.with_context(|| format!("{}: finishing the recording", a.out.display()))?;
        let _ = writeln!(std::io::stdout(), "progress {} {steps}", last.unwrap_or(0));
        if !completed {
            anyhow::bail!(
                "stopped before the end of the run; the recording holds steps up to {}",
                last.map_or("none".into(), |k| k.to_string())
            );
        }
        Ok(())
    })
}
