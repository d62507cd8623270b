//! `lashsim simulate`: run a scenario in one process.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use std::ops::ControlFlow;

use lashsim_run::{SummaryBuilder, run_until};

/// Arguments of `lashsim simulate`.
#[derive(Debug, Default, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub scenario: super::ScenarioArgs,
    /// Write the run's summary as JSON to this file.
    #[arg(long, value_name = "FILE")]
    pub summary_json: Option<PathBuf>,
    /// Record every channel to this MCAP file, as `lashsim launch` does.
    #[arg(long, value_name = "FILE.mcap")]
    pub out: Option<PathBuf>,
    /// Replace the recording if it exists.
    #[arg(long)]
    pub overwrite: bool,
    /// Run id written into the recording's channel names.
    #[arg(long, default_value = "simulate")]
    pub run: String,
    /// Leave the git revision out of the recording, so that the same scenario and lashsim
    /// version make the same file byte for byte (the sample recording is made so).
    #[arg(long)]
    pub reproducible: bool,
    /// Make the verdict the exit status: 0 when the lashings hold and the cargo stays, 1 when
    /// something fails, 2 for bad input or a run that could not be made. Without it the exit
    /// status is 0 for any run that completes.
    #[arg(long)]
    pub check: bool,
}

/// Run and print the summary.
pub fn run(args: Args) -> Result<()> {
    lashsim_bus::check_run_id(&args.run)?;
    let (scenario, file, text) = args.scenario.load()?;
    let built = scenario.build(&file)?;
    // Every check on the outputs before anything is written: neither may replace an input
    // or the other, the recording replaces an existing one only with --overwrite.
    let read = super::inputs_of(args.scenario.scenario.as_deref(), &scenario);
    let inputs: Vec<&std::path::Path> = read.iter().map(PathBuf::as_path).collect();
    if let Some(path) = &args.summary_json {
        lashsim_recording::output::check(path, "summary", true, &inputs)?;
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty() && !d.is_dir()) {
            anyhow::bail!("{}: cannot write the summary: {} is not a directory", path.display(), dir.display());
        }
    }
    if let (Some(out), Some(json)) = (&args.out, &args.summary_json)
        && lashsim_recording::output::same_file(out, json)
    {
        anyhow::bail!("{}: --out and --summary-json name the same file", out.display());
    }
    if let Some(path) = &args.out {
        lashsim_bus::node::check_capacity(&built).map_err(|e| anyhow::anyhow!("{file}: {e}"))?;
        lashsim_recording::output::check(path, "recording", args.overwrite, &inputs)?;
    }
    let mut recorder = match &args.out {
        Some(path) => {
            let mut info =
                lashsim_recording::run_info(&built, &args.run, &scenario.name, &text, &args.scenario.overrides());
            if args.reproducible {
                info.git_revision = "not recorded (--reproducible)".into();
            }
            Some(lashsim_recording::start(path, args.overwrite, &inputs, &info)?)
        }
        None => None,
    };
    // Ctrl-C stops the run and still finishes the recording.
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    if recorder.is_some() {
        let s = stop.clone();
        let _ = ctrlc::set_handler(move || s.store(true, std::sync::atomic::Ordering::SeqCst));
    }
    let decimation = scenario.output.decimation as u64;
    let mut stats = SummaryBuilder::new(&built);
    let mut record_error = None;
    let started = Instant::now();
    let result = run_until(&built, built.steps, |s| {
        stats.push(s.out);
        if let Some(rec) = recorder.as_mut()
            && let Err(e) = rec.push(decimation, s.k, s.ship, s.sim, s.out, s.events)
        {
            record_error = Some(e);
            return ControlFlow::Break(());
        }
        if stop.load(std::sync::atomic::Ordering::SeqCst) { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
    });
    let wall = started.elapsed().as_secs_f64();
    if let Some(e) = record_error {
        // The writer failed (a full disk): finish what can be finished, and say where.
        if let Some(rec) = recorder.take() {
            let _ = rec.finish(false);
        }
        return Err(e);
    }
    let completed = matches!(&result, Ok(f) if f.completed(built.steps));
    if let (Some(rec), Some(path)) = (recorder.take(), &args.out) {
        rec.finish(completed).with_context(|| format!("{}: finishing the recording", path.display()))?;
    }
    let finished = result.with_context(|| format!("{file}: the simulation stopped"))?;
    if !completed {
        anyhow::bail!("interrupted: the recording holds the run up to the interruption");
    }
    let summary = stats.finish(&scenario.name, &built, &finished.outcome);

    let mut o = std::io::stdout().lock();
    writeln!(o, "scenario  {} ({file})", scenario.name)?;
    writeln!(
        o,
        "run       {:.1} s simulated in {} steps of {} s ({} {} substep{} each), {:.2} s wall, {:.0}x real time",
        summary.duration_s,
        summary.steps,
        built.step,
        built.substeps,
        built.model.integrator(),
        if built.substeps == 1 { "" } else { "s" },
        wall,
        summary.duration_s / wall
    )?;
    writeln!(
        o,
        "model     {}; largest stable step {:.1} ms, set by {} (ω {:.0} rad/s)",
        built.model.describe(),
        built.stability.max_step * 1e3,
        built.stability.stiffest,
        built.stability.omega_max
    )?;
    lashsim_run::write_window(&mut o, &summary.statistics, summary.duration_s)?;
    writeln!(o)?;
    writeln!(
        o,
        "{:<8} {:<10} {:>10} {:>10} {:>10} {:>11} {:>8} {:>7}",
        "lashing", "side", "peak kN", "mean kN", "final kN", "run max kN", "MSL kN", "util"
    )?;
    for l in &summary.lashings {
        writeln!(
            o,
            "{:<8} {:<10} {:>10.2} {:>10.2} {:>10.2} {:>11.2} {:>8.1} {:>6.0}%{}",
            l.id,
            l.side,
            l.tension_kn.peak,
            l.tension_kn.mean,
            l.tension_kn.last,
            l.run_max_kn,
            l.msl_kn,
            100.0 * l.peak_utilisation,
            if l.peak_utilisation > 1.0 { "  over MSL" } else { "" }
        )?;
    }
    writeln!(o)?;
    writeln!(
        o,
        "{:<19} {:>10} {:>10} {:>10} {:>11}",
        "support (vertical)", "peak kN", "mean kN", "final kN", "run max kN"
    )?;
    for s in &summary.supports {
        writeln!(
            o,
            "{:<19} {:>10.2} {:>10.2} {:>10.2} {:>11.2}",
            s.name, s.reaction_kn.peak, s.reaction_kn.mean, s.reaction_kn.last, s.run_max_kn
        )?;
    }
    writeln!(o)?;
    if let Some(e) = finished.outcome.lost {
        writeln!(
            o,
            "stopped   the cargo was lost at {:.3} s: the run stops there, since the model no longer holds",
            e.t
        )?;
    }
    summary.verdict.write(&mut o)?;
    super::write_prescriptive_for(&mut o, &scenario, &file)?;
    if let Some(path) = &args.out {
        writeln!(o, "\nrecording written to {}", path.display())?;
    }
    if let Some(path) = &args.summary_json {
        let json = serde_json::to_string_pretty(&summary)?;
        lashsim_recording::output::write_atomic(path, (json + "\n").as_bytes(), &inputs)?;
        writeln!(o, "\nsummary written to {}", path.display())?;
    }
    drop(o);
    super::check_verdict(args.check, &summary.verdict)
}
