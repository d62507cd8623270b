//! `lashsim motion`: write the ship's motion for inspection, as CSV or a figure.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result, anyhow};
use lashsim_seakeeping::{MotionSource, ShipMotion, dof, encounter_frequency};

/// Arguments of `lashsim motion`.
#[derive(Debug, Default, clap::Args)]
pub struct Args {
    #[command(flatten)]
    pub scenario: super::ScenarioArgs,
    /// Write every sample to this CSV file (the replay format, with rates and accelerations);
    /// `-` writes it to standard output (and the summary to standard error).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Draw roll and pitch (and heave and the wave elevation) against time into this PNG/SVG.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
}

/// The CSV header: the one ship-motion dialect ([`lashsim::fields::ship_motion_header`]).
pub fn csv_header() -> String {
    lashsim::fields::ship_motion_header().join(",")
}

fn csv_row(k: u64, m: &ShipMotion) -> String {
    let mut r = vec![k.to_string(), lashsim::fields::number(m.t)];
    for arr in [&m.disp, &m.vel, &m.acc] {
        r.extend(arr.iter().map(|v| lashsim::fields::number(*v)));
    }
    r.push(lashsim::fields::number(m.wave_elevation));
    r.join(",")
}

/// Run.
pub fn run(args: Args) -> Result<()> {
    let (scenario, file, _) = args.scenario.load()?;
    if args.csv.is_none() && args.plot.is_none() {
        return Err(anyhow!("say where to write the motion: --csv FILE and/or --plot FILE.png"));
    }
    let source = scenario.motion_source().map_err(|(f, r)| anyhow!("{file}: `{f}`: {r}"))?;
    let step = scenario.solver.step_s;
    let steps = scenario.steps();
    let mut generator = source.generator(step).map_err(|e| anyhow!("{file}: {e}"))?;
    // Neither output may replace an input (the motion CSV the scenario replays, say).
    let read = super::inputs_of(args.scenario.scenario.as_deref(), &scenario);
    let inputs: Vec<&std::path::Path> = read.iter().map(PathBuf::as_path).collect();
    // `--csv -` writes the CSV to standard output, and the summary then goes to standard error.
    let to_stdout = args.csv.as_deref() == Some(std::path::Path::new("-"));
    for (p, what) in [(&args.csv, "CSV"), (&args.plot, "figure")] {
        if let Some(p) = p
            && !(to_stdout && what == "CSV")
        {
            lashsim_recording::output::check(p, what, true, &inputs)?;
        }
    }
    let mut csv: Option<std::io::BufWriter<Box<dyn Write>>> = match &args.csv {
        Some(_) if to_stdout => Some(std::io::BufWriter::new(Box::new(std::io::stdout().lock()))),
        Some(p) => Some(std::io::BufWriter::new(Box::new(
            std::fs::File::create(p).with_context(|| format!("{}: cannot write the CSV", p.display()))?,
        ))),
        None => None,
    };
    if let Some(w) = csv.as_mut() {
        writeln!(w, "{}", csv_header())?;
    }
    let mut series: [Vec<(f64, f64)>; 4] = Default::default();
    let mut peaks = [0.0f64; 6];
    let decimate = (steps / 4000).max(1);
    for k in 0..=steps {
        let m = generator.sample(k).map_err(|e| anyhow!("{file}: {e}"))?;
        for (p, d) in peaks.iter_mut().zip(&m.disp) {
            *p = p.max(d.abs());
        }
        if let Some(w) = csv.as_mut() {
            writeln!(w, "{}", csv_row(k, &m))?;
        }
        if k % decimate == 0 {
            series[0].push((m.t, m.disp[dof::ROLL].to_degrees()));
            series[1].push((m.t, m.disp[dof::PITCH].to_degrees()));
            series[2].push((m.t, m.disp[dof::HEAVE]));
            series[3].push((m.t, m.wave_elevation));
        }
    }
    if let Some(mut w) = csv {
        w.flush()?;
    }
    let mut o: Box<dyn Write> =
        if to_stdout { Box::new(std::io::stderr().lock()) } else { Box::new(std::io::stdout().lock()) };
    writeln!(o, "scenario  {} ({file}), {} samples of {} s", scenario.name, steps + 1, step)?;
    if let MotionSource::Waves(w) = &source {
        if w.components.len() == 1 {
            let c = &w.components[0];
            let we = encounter_frequency(c.omega, w.speed, w.heading, w.gravity);
            writeln!(
                o,
                "waves     regular, period {:.3} s, heading {:.1}°, {:.2} kn: encounter period {:.3} s",
                std::f64::consts::TAU / c.omega,
                w.heading.to_degrees(),
                w.speed / lashsim_seakeeping::KNOT,
                std::f64::consts::TAU / we.abs()
            )?;
        } else {
            writeln!(
                o,
                "waves     irregular, {} components, heading {:.1}°",
                w.components.len(),
                w.heading.to_degrees()
            )?;
        }
    }
    writeln!(
        o,
        "largest   roll {:.2}°, pitch {:.2}°, heave {:.3} m",
        peaks[dof::ROLL].to_degrees(),
        peaks[dof::PITCH].to_degrees(),
        peaks[dof::HEAVE]
    )?;
    if let Some(p) = args.csv.as_ref().filter(|_| !to_stdout) {
        writeln!(o, "csv       {}", p.display())?;
    }
    if let Some(p) = &args.plot {
        use lashsim::plot::{Panel, Series};
        fn panel<'a>(title: &str, y: &str, s: Vec<Series<'a>>) -> Panel<'a> {
            Panel {
                title: title.to_string(),
                x_label: "time (s)".into(),
                y_label: y.to_string(),
                series: s,
                hlines: vec![],
                vlines: vec![],
            }
        }
        lashsim::plot::line_panels(
            p,
            &[
                panel(
                    &format!("{}: roll and pitch", scenario.name),
                    "angle (deg)",
                    vec![
                        Series { label: "roll".into(), points: &series[0] },
                        Series { label: "pitch".into(), points: &series[1] },
                    ],
                ),
                panel(
                    "heave and wave elevation at the motion reference point",
                    "(m)",
                    vec![
                        Series { label: "heave".into(), points: &series[2] },
                        Series { label: "wave elevation".into(), points: &series[3] },
                    ],
                ),
            ],
        )?;
        writeln!(o, "plot      {}", p.display())?;
    }
    Ok(())
}
