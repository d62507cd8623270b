//! `lashsim info`, `lashsim export` and `lashsim plot`: a recording read back.

use std::collections::BTreeMap;
use std::io::Write;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use lashsim::fields::{Labels, header, values};
use lashsim_messages::{AnyMsg, TOPICS};
use lashsim_recording::read::Recording;

/// Arguments of `lashsim info`.
#[derive(Debug, clap::Args)]
pub struct InfoArgs {
    /// The recording.
    pub file: PathBuf,
    /// Also print the recorded scenario.
    #[arg(long)]
    pub scenario: bool,
}

/// Arguments of `lashsim export`.
#[derive(Debug, clap::Args)]
pub struct ExportArgs {
    /// The recording.
    pub file: PathBuf,
    /// Directory for one CSV file per channel.
    #[arg(long, value_name = "DIR")]
    pub csv: PathBuf,
}

/// Arguments of `lashsim plot`.
#[derive(Debug, clap::Args)]
pub struct PlotArgs {
    /// The recording.
    pub file: PathBuf,
    /// Directory for the figures (PNG and SVG).
    #[arg(long, value_name = "DIR")]
    pub out: PathBuf,
}

fn open(path: &Path) -> Result<Recording> {
    let r = Recording::open(path)?;
    for w in &r.warnings {
        lashsim_bus::writeln_err(&format!("warning: {}: {w}", path.display()));
    }
    Ok(r)
}

fn warn(path: &Path, warnings: &[String]) {
    for w in warnings {
        lashsim_bus::writeln_err(&format!("warning: {}: {w}", path.display()));
    }
}

/// What a pass over the messages finds.
#[derive(Debug, Default)]
struct Scan {
    counts: BTreeMap<String, (u64, f64, f64)>,
    /// The lashings' peaks, in the statistics window and over what was read.
    peaks: lashsim_recording::Peaks,
    /// MSL implied by tension / utilisation, for a recording without a readable scenario.
    msl_seen: Vec<Option<f64>>,
}

fn scan(rec: &Recording, statistics_from: f64) -> Result<(Scan, Vec<String>)> {
    let mut s = Scan::default();
    let warnings = rec.for_each(0, u64::MAX, |m| {
        let t = m.log_time as f64 * 1e-9;
        let e = s.counts.entry(m.topic.clone()).or_insert((0, t, t));
        e.0 += 1;
        e.1 = e.1.min(t);
        e.2 = e.2.max(t);
        if let Some(Ok(AnyMsg::Lashings(l))) = m.decode() {
            s.peaks.note(t, statistics_from, l.used().iter().map(|x| x.tension));
            s.msl_seen.resize(l.count as usize, None);
            for (i, x) in l.used().iter().enumerate() {
                if x.utilisation > 0.0 && s.msl_seen[i].is_none() {
                    s.msl_seen[i] = Some(x.tension / x.utilisation);
                }
            }
        }
        Ok(ControlFlow::Continue(()))
    })?;
    Ok((s, warnings))
}

/// `lashsim info`.
pub fn info(args: InfoArgs) -> Result<()> {
    let rec = open(&args.file)?;
    let mut o = std::io::stdout().lock();
    let size = rec.size();
    writeln!(o, "file      {} ({:.1} MB)", args.file.display(), size as f64 / 1e6)?;
    writeln!(
        o,
        "run       {}, recorded by lashsim {} (revision {})",
        rec.run_id().unwrap_or("?"),
        rec.meta.get("lashsim_version").map_or("?", String::as_str),
        rec.meta.get("git_revision").map_or("?", String::as_str)
    )?;
    writeln!(o, "scenario  {}", rec.meta.get("scenario_name").map_or("? (no lashsim metadata)", String::as_str))?;
    let completed = rec.end_meta.as_ref().and_then(|m| m.get("completed")).map(String::as_str);
    writeln!(
        o,
        "complete  {}",
        match completed {
            Some("true") => "yes: the run finished",
            Some(_) => "no: the run was stopped before its end (the summary record says so)",
            None => "unknown: no lashsim.summary record",
        }
    )?;
    // Recordings made before the statistics window (issue 14) have neither key: their
    // peaks are of the whole run.
    let statistics_from: f64 = rec.meta.get("statistics_from_s").and_then(|v| v.parse().ok()).unwrap_or(0.0);
    // Whole files are described from their summary; others by reading what is there.
    let (channels, span, peaks, maxima, implied_msl) = match (rec.indexed_channels(), rec.indexed_span(), &rec.end_meta)
    {
        (Some(ch), Some(span), Some(end)) => {
            let read = |key: &str| -> Vec<f64> {
                rec.lashing_ids()
                    .iter()
                    .map(|id| end.get(&format!("{key}.{id}")).and_then(|v| v.parse().ok()).unwrap_or(f64::NAN))
                    .collect()
            };
            let peaks = read("peak_tension_n");
            let maxima = if end.keys().any(|k| k.starts_with("run_max_tension_n.")) {
                read("run_max_tension_n")
            } else {
                peaks.clone()
            };
            let ch: Vec<(String, String, String, u64)> =
                ch.into_iter().map(|c| (c.topic, c.schema, c.encoding, c.count)).collect();
            (ch, Some((span.0 as f64 * 1e-9, span.1 as f64 * 1e-9)), peaks, maxima, Vec::new())
        }
        _ => {
            let (s, warnings) = scan(&rec, statistics_from)?;
            warn(&args.file, &warnings);
            let span = s.counts.values().fold(None, |acc: Option<(f64, f64)>, c| {
                Some(acc.map_or((c.1, c.2), |a| (a.0.min(c.1), a.1.max(c.2))))
            });
            let schemas: BTreeMap<String, String> =
                rec.indexed_channels().unwrap_or_default().into_iter().map(|c| (c.topic, c.schema)).collect();
            let ch = s
                .counts
                .iter()
                .map(|(t, c)| {
                    let schema = schemas.get(t).cloned().unwrap_or_else(|| {
                        lashsim_recording::read::topic_index(t)
                            .map(|i| lashsim_messages::CHANNELS[i].schema_name.to_string())
                            .unwrap_or_default()
                    });
                    (t.clone(), schema, "cdr".to_string(), c.0)
                })
                .collect();
            (ch, span, s.peaks.window, s.peaks.run, s.msl_seen)
        }
    };
    match span {
        Some((a, b)) => writeln!(o, "span      {a:.3} s to {b:.3} s ({:.3} s)", b - a)?,
        None => writeln!(o, "span      no messages")?,
    }
    let mut channels = channels;
    channels.sort_by_key(|c| (lashsim_recording::read::topic_index(&c.0).unwrap_or(usize::MAX), c.0.clone()));
    writeln!(o, "\n{:<40} {:<44} {:>10}", "channel", "schema / encoding", "messages")?;
    for (topic, schema, encoding, count) in &channels {
        writeln!(o, "{topic:<40} {:<44} {count:>10}", format!("{schema} / {encoding}"))?;
    }
    let labels = Labels::new(rec.scenario().as_ref(), rec.lashing_ids());
    writeln!(o)?;
    match rec.meta.get("statistics_window") {
        Some(why) => writeln!(o, "window    statistics from {statistics_from:.1} s ({why})")?,
        None => writeln!(o, "window    whole run (a recording made before lashsim kept a statistics window)")?,
    }
    writeln!(
        o,
        "{:<8} {:<10} {:>10} {:>11} {:>8} {:>7}",
        "lashing", "side", "peak kN", "run max kN", "MSL kN", "util"
    )?;
    // A file cut short before the window starts has no peak in it: say so, not 0 kN.
    let window_read = span.is_some_and(|(_, end)| end >= statistics_from - 1e-9);
    if !window_read {
        writeln!(o, "          (what could be read ends before the window starts: no peak in it)")?;
    }
    for (i, peak) in peaks.iter().enumerate() {
        let msl = labels.lashing_msl_n.get(i).copied().or_else(|| implied_msl.get(i).copied().flatten());
        let util = msl.filter(|_| window_read).map(|m| peak / m);
        writeln!(
            o,
            "{:<8} {:<10} {:>10} {:>11.2} {:>8} {:>7}{}",
            labels.lashings.get(i).cloned().unwrap_or_else(|| format!("#{i}")),
            labels.lashing_sides.get(i).map_or("?", String::as_str),
            if window_read { format!("{:.2}", peak / 1e3) } else { "-".into() },
            maxima.get(i).copied().unwrap_or(f64::NAN) / 1e3,
            msl.map_or("?".into(), |m| format!("{:.1}", m / 1e3)),
            util.map_or("?".into(), |u| format!("{:.0}%", 100.0 * u)),
            if util.is_some_and(|u| u > 1.0) { "  over MSL" } else { "" }
        )?;
    }
    // The recording's verdict, as the run printed it, when its scenario builds here; else its
    // events alone.
    let built = rec.scenario().map(|sc| (sc.build("recorded scenario"), sc));
    writeln!(o)?;
    match built {
        Some((Ok(built), scenario)) => {
            let verdict = lashsim::verdict::from_recording(&rec, &built)?;
            verdict.write(&mut o)?;
            super::write_prescriptive_for(&mut o, &scenario, "recorded scenario")?;
        }
        other => {
            if let Some((Err(e), _)) = other {
                writeln!(o, "verdict   not made: the recorded scenario does not build here: {e}")?;
            }
            let (events, bad) = rec.events()?;
            if events.is_empty() {
                writeln!(o, "events    none")?;
            } else {
                writeln!(o, "events    {}", events.len())?;
                for e in &events {
                    writeln!(o, "  {:>10.4} s  {:<16} {} ({})", e.t, e.kind_name(), e.subject(), e.value)?;
                }
            }
            for b in bad.iter().filter(|b| b.contains("event")) {
                writeln!(o, "warning: {b}")?;
            }
        }
    }
    if !rec.warnings.is_empty() {
        writeln!(o, "\nwarning: the file is not whole; the figures above are of what could be read")?;
    }
    if args.scenario {
        writeln!(o, "\n{}", rec.scenario_text().unwrap_or("(no scenario recorded)"))?;
    }
    Ok(())
}

/// `lashsim export --csv`.
pub fn export(args: ExportArgs) -> Result<()> {
    let rec = open(&args.file)?;
    let csv_path = |i: usize| args.csv.join(format!("{}.csv", TOPICS[i].replace('/', "_")));
    // Checked before the directory or any file is made: no CSV may replace the recording.
    for i in 0..TOPICS.len() {
        lashsim_recording::output::check(&csv_path(i), "CSV", true, &[&args.file])?;
    }
    std::fs::create_dir_all(&args.csv)
        .with_context(|| format!("{}: cannot create the directory", args.csv.display()))?;
    let labels = Labels::new(rec.scenario().as_ref(), rec.lashing_ids());
    let mut files: [Option<(PathBuf, std::io::BufWriter<std::fs::File>)>; 4] = Default::default();
    let mut counts = [0u64; 4];
    let mut foreign: std::collections::BTreeMap<String, u64> = Default::default();
    let mut row = Vec::new();
    let mut line = String::new();
    let warnings = rec.for_each(0, u64::MAX, |m| {
        let Some(decoded) = m.decode() else {
            // The run's description names the columns (its scenario does too), and the 3D
            // scene is Foxglove's picture of the same data; the rest is some other program's.
            if !lashsim_recording::read::is_description(&m.topic)
                && !lashsim_recording::read::is_events(&m.topic)
                && !lashsim_recording::read::is_scene(&m.topic)
            {
                *foreign.entry(m.topic.clone()).or_default() += 1;
            }
            return Ok(ControlFlow::Continue(()));
        };
        let d = match decoded {
            Ok(d) => d,
            Err(e) => {
                lashsim_bus::writeln_err(&format!("warning: {}: {e:#}: message skipped", args.file.display()));
                return Ok(ControlFlow::Continue(()));
            }
        };
        let i = d.index();
        if files[i].is_none() {
            let path = csv_path(i);
            let f = std::fs::File::create(&path).with_context(|| format!("{}: cannot write", path.display()))?;
            let mut w = std::io::BufWriter::new(f);
            writeln!(w, "{}", header(&d, &labels).join(","))?;
            files[i] = Some((path, w));
        }
        let (path, w) = files[i].as_mut().expect("opened above");
        values(&d, &mut row);
        lashsim::fields::csv_row(&row, &mut line);
        writeln!(w, "{line}").with_context(|| format!("{}: cannot write", path.display()))?;
        counts[i] += 1;
        Ok(ControlFlow::Continue(()))
    })?;
    warn(&args.file, &warnings);
    for (topic, n) in &foreign {
        lashsim_bus::writeln_err(&format!(
            "warning: {}: {n} message(s) on channel `{topic}`, which is not one of lashsim's ({}), were not exported",
            args.file.display(),
            TOPICS.join(", ")
        ));
    }
    for (i, f) in files.iter_mut().enumerate() {
        if let Some((path, w)) = f {
            w.flush().with_context(|| format!("{}: cannot write", path.display()))?;
            writeln!(std::io::stdout(), "{:>10} rows  {}", counts[i], path.display())?;
        }
    }
    Ok(())
}

/// `lashsim plot`.
pub fn plot(args: PlotArgs) -> Result<()> {
    use lashsim::plot::{Envelope, Panel, Series};
    let rec = open(&args.file)?;
    for name in ["ship-motion", "lashing-tensions", "support-forces", "peak-utilisation"] {
        for ext in ["png", "svg"] {
            lashsim_recording::output::check(&args.out.join(format!("{name}.{ext}")), "figure", true, &[&args.file])?;
        }
    }
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("{}: cannot create the directory", args.out.display()))?;
    let labels = Labels::new(rec.scenario().as_ref(), rec.lashing_ids());
    let (events, _) = rec.events()?;
    // Each series is thinned as it is read (its buckets' extremes kept), so a figure of a long
    // run takes the memory of a short one.
    const BUCKETS: usize = 1500;
    let mut roll = Envelope::new(BUCKETS);
    let mut pitch = Envelope::new(BUCKETS);
    let mut tension: Vec<Envelope> = Vec::new();
    let mut util_peak: Vec<f64> = Vec::new();
    let mut supports: Vec<[Envelope; 2]> = Vec::new();
    let warnings = rec.for_each(0, u64::MAX, |m| {
        match m.decode() {
            Some(Ok(AnyMsg::Ship(s))) => {
                roll.push((s.t, s.disp[3].to_degrees()));
                pitch.push((s.t, s.disp[4].to_degrees()));
            }
            Some(Ok(AnyMsg::Lashings(l))) => {
                tension.resize(l.count as usize, Envelope::new(BUCKETS));
                util_peak.resize(l.count as usize, 0.0);
                for (i, x) in l.used().iter().enumerate() {
                    tension[i].push((l.t, x.tension / 1e3));
                    util_peak[i] = util_peak[i].max(x.utilisation);
                }
            }
            Some(Ok(AnyMsg::Supports(s))) => {
                supports.resize(s.count as usize, [Envelope::new(BUCKETS), Envelope::new(BUCKETS)]);
                for (i, x) in s.used().iter().enumerate() {
                    supports[i][0].push((s.t, x.port_normal / 1e3));
                    supports[i][1].push((s.t, x.starboard_normal / 1e3));
                }
            }
            _ => {}
        }
        Ok(ControlFlow::Continue(()))
    })?;
    warn(&args.file, &warnings);
    let mut written = Vec::new();
    let mut emit = |name: &str, draw: &dyn Fn(&Path) -> Result<()>| -> Result<()> {
        if roll.is_empty() && name == "ship-motion"
            || tension.is_empty() && (name == "lashing-tensions" || name == "peak-utilisation")
            || supports.is_empty() && name == "support-forces"
        {
            lashsim_bus::writeln_err(&format!("warning: {}: no data for the {name} figure", args.file.display()));
            return Ok(());
        }
        for ext in ["png", "svg"] {
            let p = args.out.join(format!("{name}.{ext}"));
            draw(&p)?;
            written.push(p);
        }
        Ok(())
    };
    let (roll, pitch) = (roll.points(), pitch.points());
    emit("ship-motion", &|p| {
        lashsim::plot::line_panels(
            p,
            &[
                Panel {
                    title: "Roll".into(),
                    x_label: "time (s)".into(),
                    y_label: "roll (deg)".into(),
                    series: vec![Series { label: "roll".into(), points: &roll }],
                    hlines: vec![],
                    vlines: vec![],
                },
                Panel {
                    title: "Pitch".into(),
                    x_label: "time (s)".into(),
                    y_label: "pitch (deg)".into(),
                    series: vec![Series { label: "pitch".into(), points: &pitch }],
                    hlines: vec![],
                    vlines: vec![],
                },
            ],
        )
    })?;
    let tension: Vec<Vec<(f64, f64)>> = tension.iter().map(Envelope::points).collect();
    let name = |i: usize| labels.lashings.get(i).cloned().unwrap_or_else(|| format!("lashing {i}"));
    emit("lashing-tensions", &|p| {
        let panels: Vec<Panel<'_>> = tension
            .iter()
            .enumerate()
            .map(|(i, t)| Panel {
                title: format!("Lashing {} ({})", name(i), labels.lashing_sides.get(i).map_or("?", String::as_str)),
                x_label: "time (s)".into(),
                y_label: "tension (kN)".into(),
                series: vec![Series { label: "tension".into(), points: t }],
                hlines: labels
                    .lashing_msl_n
                    .get(i)
                    .map(|m| vec![(m / 1e3, format!("MSL {:.1} kN", m / 1e3))])
                    .unwrap_or_default(),
                // The run's events that concern this lashing (it parted) or the whole trailer
                // (its cargo was lost).
                vlines: events
                    .iter()
                    .filter(|e| {
                        e.is_cargo_lost()
                            || (e.kind() == Some(lashsim_model::EventKind::LashingParted) && e.index as usize == i)
                    })
                    .map(|e| (e.t, format!("{} at {:.2} s", e.kind_name(), e.t)))
                    .collect(),
            })
            .collect();
        lashsim::plot::line_panels(p, &panels)
    })?;
    let supports: Vec<[Vec<(f64, f64)>; 2]> = supports.iter().map(|[a, b]| [a.points(), b.points()]).collect();
    emit("support-forces", &|p| {
        let panels: Vec<Panel<'_>> = supports
            .iter()
            .enumerate()
            .map(|(i, [a, b])| Panel {
                title: format!("Support {}", labels.supports.get(i).cloned().unwrap_or_else(|| i.to_string())),
                x_label: "time (s)".into(),
                y_label: "vertical reaction (kN)".into(),
                series: vec![
                    Series { label: "port".into(), points: a },
                    Series { label: "starboard".into(), points: b },
                ],
                hlines: vec![],
                vlines: vec![],
            })
            .collect();
        lashsim::plot::line_panels(p, &panels)
    })?;
    let bars: Vec<(String, f64)> = util_peak.iter().enumerate().map(|(i, u)| (name(i), *u)).collect();
    emit("peak-utilisation", &|p| {
        lashsim::plot::bars(p, "Peak utilisation per lashing", "peak tension / MSL", &bars, &[(1.0, "MSL".into())])
    })?;
    let mut o = std::io::stdout().lock();
    for p in &written {
        writeln!(o, "{}", p.display())?;
    }
    Ok(())
}
