//! `lashsim replay`: a recording republished onto the run's iceoryx2 services, paced as it
//! was recorded; or, with `--resimulate`, its ship motion fed to a fresh trailer-dynamics
//! node and recorder.

use std::ops::ControlFlow;
use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{Result, anyhow, bail};
use iceoryx2::prelude::*;
use lashsim_bus::node::ResolvedRun;
use lashsim_bus::{AnyOutlet, Outlet};
use lashsim_messages::{AnyMsg, CHANNELS, Channel, ForChannel, TOPICS, with_channel};
use lashsim_recording::read::Recording;

/// `--resimulate` without a scenario: the recorded one.
const RECORDED: &str = "(the recorded scenario)";

/// Arguments of `lashsim replay`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The recording.
    pub file: PathBuf,
    /// Run id to publish under (default: the recorded run's).
    #[arg(long)]
    pub run: Option<String>,
    /// Speed relative to the recorded pacing (2 = twice as fast).
    #[arg(long, default_value_t = 1.0, conflicts_with = "max_speed")]
    pub speed: f64,
    /// Publish as fast as the subscribers take it.
    #[arg(long)]
    pub max_speed: bool,
    /// Only these topics (e.g. `ship/motion,trailer/lashings`).
    #[arg(long, value_delimiter = ',', value_name = "TOPIC")]
    pub topics: Vec<String>,
    /// Start at this simulated time, s.
    #[arg(long, value_name = "T")]
    pub from: Option<f64>,
    /// End at this simulated time, s.
    #[arg(long, value_name = "T")]
    pub to: Option<f64>,
    /// Start again from the beginning at the end, until interrupted.
    #[arg(long = "loop")]
    pub repeat: bool,
    /// Wait for this many reliable subscribers on each per-step topic before the first message
    /// (they then receive every message: backpressure, as in a live run). The run's events
    /// (`trailer/events`) are republished too, to whoever subscribes, without waiting.
    #[arg(long, default_value_t = 0)]
    pub subscribers: usize,
    /// Serve the replay live to Foxglove, over its WebSocket protocol, on ADDR (default
    /// 127.0.0.1:8765), with the 3D scene of the recorded scenario.
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = "127.0.0.1:8765", conflicts_with = "resimulate")]
    pub foxglove: Option<String>,
    /// Feed the recorded ship motion to a fresh trailer-dynamics node and recorder, with this
    /// scenario (default: the recorded one), and record to `--out`.
    #[arg(long, value_name = "SCENARIO", num_args = 0..=1, default_missing_value = RECORDED)]
    pub resimulate: Option<PathBuf>,
    /// The new recording (with `--resimulate`).
    #[arg(long, value_name = "NEW.mcap", requires = "resimulate")]
    pub out: Option<PathBuf>,
    /// Replace the new recording if it exists (with `--resimulate`).
    #[arg(long, requires = "resimulate")]
    pub overwrite: bool,
    /// Override a field of the scenario (with `--resimulate`).
    #[arg(long = "set", value_name = "FIELD=VALUE", requires = "resimulate")]
    pub set: Vec<String>,
    /// With `--resimulate`: make the new run's verdict the exit status (0 holds, 1 fails, 2 bad
    /// input or a run not made). Without it the exit status is 0 for any run that completes.
    #[arg(long, requires = "resimulate")]
    pub check: bool,
}

/// Run.
pub fn run(args: Args) -> Result<()> {
    if args.resimulate.is_some() {
        return resimulate(args);
    }
    if !SPEED_RANGE.contains(&args.speed) {
        bail!(
            "--speed takes a factor from {} to {} (times the recorded pacing), got {}",
            SPEED_RANGE.start(),
            SPEED_RANGE.end(),
            lashsim_scenario::num(args.speed)
        );
    }
    let rec = Recording::open(&args.file)?;
    for w in &rec.warnings {
        lashsim_bus::writeln_err(&format!("warning: {}: {w}", args.file.display()));
    }
    let run = args.run.clone().or_else(|| rec.run_id().map(String::from)).unwrap_or_else(|| "replay".into());
    lashsim_bus::check_run_id(&run)?;
    let mut selected = [true; 4];
    let mut events_selected = true;
    if !args.topics.is_empty() {
        selected = [false; 4];
        events_selected = false;
        let events = lashsim_messages::EVENTS_TOPIC;
        for t in &args.topics {
            let t = t.trim_start_matches('/');
            if t == events || t.ends_with(&format!("/{events}")) {
                events_selected = true;
                continue;
            }
            let i = TOPICS
                .iter()
                .position(|x| t == *x || t.ends_with(&format!("/{x}")))
                .ok_or_else(|| anyhow!("--topics: `{t}` is not one of {}, {events}", TOPICS.join(", ")))?;
            selected[i] = true;
        }
    }
    let to_ns = |t: f64, what: &str| -> Result<u64> {
        if !(t.is_finite() && (0.0..=1e9).contains(&t)) {
            bail!("{what} takes a time in seconds, 0 to 10⁹; got {}", lashsim_scenario::num(t));
        }
        Ok((t * 1e9).round() as u64)
    };
    let from = args.from.map(|t| to_ns(t, "--from")).transpose()?.unwrap_or(0);
    let to = args.to.map(|t| to_ns(t, "--to")).transpose()?.unwrap_or(u64::MAX);
    if from > to {
        bail!("--from is after --to");
    }
    let foxglove = super::foxglove::flag_addr(&args.foxglove)?;

    lashsim_bus::install_stop_handler();
    let node = lashsim_bus::make_node::<ipc::Service>("lashsim-replay")?;
    // A replay publishes as a run would: one process per run id.
    let _lock = lashsim_bus::RunLock::acquire(&run).map_err(|e| anyhow!("{e}; replay under another id with --run"))?;
    lashsim_bus::clean_dead_nodes();
    if lashsim_bus::run_is_live(&run)? {
        bail!("a run with id `{run}` is live: replay under another id with --run");
    }
    // Name the lashings on the bus as the run did, from the recorded scenario (with its
    // recorded overrides); a recording without one is replayed without a description.
    let trailer = recorded_trailer(&rec);
    let description = match description(trailer.as_ref(), &run) {
        Some(d) => Some(lashsim_bus::Description::publish(&node, &run, &d)?),
        None => {
            lashsim_bus::writeln_err(&format!(
                "warning: {}: no readable scenario: replaying without a run description",
                args.file.display()
            ));
            None
        }
    };
    // The recorded scenario, as run, for monitors that draw the trailer, and for the live view.
    let resolved = recorded_run(&rec, &run, &args.file);
    let scenario = resolved.as_ref().map(|r| lashsim_bus::ScenarioText::publish(&node, &run, r)).transpose()?;
    let server = match foxglove {
        Some(addr) => {
            // The trailer the description was made of: the scene needs its kinematics only.
            let scene = match &trailer {
                Some((scenario, model)) => scenario.output.scene.then(|| super::foxglove::SceneSource {
                    model: model.clone(),
                    rate_hz: scenario.output.scene_rate_hz,
                }),
                None => {
                    lashsim_bus::writeln_err(&format!(
                        "warning: {}: no readable scenario: serving without the 3D scene",
                        args.file.display()
                    ));
                    None
                }
            };
            let s = super::foxglove::Server::start(&run, scene, addr, false)?;
            lashsim_bus::writeln_err(&format!(
                "replay: serving lashsim/{run}/ to Foxglove on ws://{} (in Foxglove: Open connection)",
                s.addr
            ));
            Some(s)
        }
        None => None,
    };
    let mut outlets = Outlets::new(&node, &run, selected, args.subscribers)?;
    outlets.wait(&node, args.subscribers)?;
    lashsim_bus::writeln_err(&format!("replay: publishing {} under lashsim/{run}/", args.file.display()));

    let mut sent = 0u64;
    // A recording lashsim made holds finite values and each channel's steps once, in order; a
    // file altered since may not. Such samples are not published (a monitor would show them as
    // the run's), and are counted: [non-finite, repeated or going back].
    let mut skipped = [0u64; 2];
    let mut row = Vec::new();
    loop {
        let started = Instant::now();
        let mut t0: Option<u64> = None;
        let mut last_step: [Option<u64>; 4] = [None; 4];
        let warnings = rec.for_each(from, to, |m| {
            if m.index.is_none() && lashsim_recording::read::is_events(&m.topic) {
                if !events_selected {
                    return Ok(ControlFlow::Continue(()));
                }
                // The run's events, republished in their place among the steps.
                use lashsim_messages::Message as _;
                match lashsim_messages::TrailerEventMsg::read_cdr(&m.data) {
                    Ok(e) => {
                        outlets.1.send(&e)?;
                        sent += 1;
                    }
                    Err(e) => lashsim_bus::writeln_err(&format!(
                        "warning: {}: {}: {e}: event skipped",
                        args.file.display(),
                        m.topic
                    )),
                }
                return Ok(ControlFlow::Continue(()));
            }
            let Some(i) = m.index else { return Ok(ControlFlow::Continue(())) };
            if !selected[i] {
                return Ok(ControlFlow::Continue(()));
            }
            if !args.max_speed {
                let base = *t0.get_or_insert(m.log_time);
                // A recorded gap of any length, at any speed, is waited out in slices that
                // look at the stop flag: Ctrl-C ends it at once.
                let due = (m.log_time.saturating_sub(base)) as f64 * 1e-9 / args.speed;
                if !wait_until(started, due) {
                    return Ok(ControlFlow::Break(()));
                }
            }
            let d = m.decode().expect("a lashsim topic")?;
            row.clear();
            d.values(&mut row);
            let step = d.step();
            let fault = if row.iter().any(|v| !v.is_finite()) {
                Some((0, "holds a value that is not finite (NaN or ±inf)".to_string()))
            } else {
                last_step[i]
                    .filter(|l| step <= *l)
                    .map(|last| (1, format!("comes after step {last} of its channel (repeated, or going back)")))
            };
            if let Some((kind, why)) = fault {
                if skipped[kind] == 0 {
                    lashsim_bus::writeln_err(&format!(
                        "warning: {}: {} step {step} {why}: not published, nor any other such (the file was \
                         altered since it was recorded?)",
                        args.file.display(),
                        m.topic
                    ));
                }
                skipped[kind] += 1;
                return Ok(ControlFlow::Continue(()));
            }
            last_step[i] = Some(step);
            outlets.send(&d)?;
            sent += 1;
            if sent.is_multiple_of(256) {
                if let Some(d) = &description {
                    d.serve();
                }
                if let Some(s) = &scenario {
                    s.serve();
                }
            }
            Ok(if lashsim_bus::stopped() { ControlFlow::Break(()) } else { ControlFlow::Continue(()) })
        })?;
        for w in &warnings {
            lashsim_bus::writeln_err(&format!("warning: {}: {w}", args.file.display()));
        }
        if !args.repeat || lashsim_bus::stopped() {
            break;
        }
    }
    outlets.drain(&node);
    lashsim_bus::writeln_err(&format!("replay: {sent} messages published"));
    if skipped.iter().any(|n| *n > 0) {
        lashsim_bus::writeln_err(&format!(
            "warning: {}: {} message(s) with a value that is not finite and {} repeating or going back on an \
             earlier step were not published",
            args.file.display(),
            skipped[0],
            skipped[1]
        ));
    }
    if let Some(s) = server {
        // What the live copies still hold is the last of it.
        std::thread::sleep(Duration::from_millis(100));
        let x = s.stop()?;
        lashsim_bus::writeln_err(&format!("replay: Foxglove: {x}"));
    }
    if lashsim_bus::stopped() {
        bail!("interrupted after {sent} messages");
    }
    Ok(())
}

/// The run a recording was made of, resolved as its nodes resolved it: the recorded scenario
/// text and overrides, its relative file names against the recording's directory.
fn recorded_run(rec: &Recording, run: &str, file: &std::path::Path) -> Option<ResolvedRun> {
    Some(ResolvedRun {
        run: run.to_string(),
        label: format!("{} (recorded scenario)", file.display()),
        file: None,
        text: rec.scenario_text()?.to_string(),
        overrides: rec.overrides(),
        base_dir: file.parent().map(std::path::Path::to_path_buf),
    })
}

/// The scenario a recording's run ran (with its recorded overrides) and its trailer model.
fn recorded_trailer(rec: &Recording) -> Option<(lashsim_scenario::Scenario, lashsim_model::TrailerModel)> {
    let scenario = rec.scenario()?;
    let model = lashsim_model::TrailerModel::new(scenario.trailer_params()).ok()?;
    Some((scenario, model))
}

/// The run description a recording's run published: from its scenario, as run.
fn description(
    trailer: Option<&(lashsim_scenario::Scenario, lashsim_model::TrailerModel)>,
    run: &str,
) -> Option<lashsim_messages::RunDescriptionMsg> {
    let (scenario, model) = trailer?;
    let step = scenario.solver.step_s;
    Some(lashsim_messages::RunDescriptionMsg::new(run, &scenario.name, env!("CARGO_PKG_VERSION"), step, model))
}

/// The range of `--speed` factors: from a millionth of the recorded pacing to a million
/// times it (`--max-speed` goes as fast as the subscribers take it).
const SPEED_RANGE: std::ops::RangeInclusive<f64> = 1e-6..=1e6;

/// Sleep until `due` seconds after `started`, in slices of at most 50 ms that look at the
/// stop flag, the last fraction of a millisecond by spinning (the pacing is then within tens
/// of microseconds). False if a stop was requested.
fn wait_until(started: Instant, due: f64) -> bool {
    const SLICE: Duration = Duration::from_millis(50);
    loop {
        if lashsim_bus::stopped() {
            return false;
        }
        let left = due - started.elapsed().as_secs_f64();
        if left <= 0.0 {
            return true;
        }
        if left > 300e-6 {
            std::thread::sleep(if left - 200e-6 >= SLICE.as_secs_f64() {
                SLICE
            } else {
                Duration::from_secs_f64(left - 200e-6)
            });
        } else {
            std::hint::spin_loop();
        }
    }
}

/// A publisher per selected channel, in channel order, and one for the run's events.
struct Outlets(Vec<Option<Box<dyn AnyOutlet<ipc::Service>>>>, Outlet<ipc::Service, lashsim_messages::TrailerEventMsg>);

impl Outlets {
    fn new(node: &Node<ipc::Service>, run: &str, selected: [bool; CHANNELS.len()], subscribers: usize) -> Result<Self> {
        struct Make<'a>(&'a Node<ipc::Service>, &'a str, usize);
        impl ForChannel for Make<'_> {
            type Output = Result<Box<dyn AnyOutlet<ipc::Service>>>;
            fn run<T: Channel>(&mut self) -> Self::Output {
                Ok(Box::new(Outlet::<ipc::Service, T>::new(self.0, self.1, self.2)?))
            }
        }
        let mut make = Make(node, run, subscribers);
        let outlets = (0..CHANNELS.len())
            .map(|i| selected[i].then(|| with_channel(i, &mut make).expect("a channel index")).transpose())
            .collect::<Result<_>>()?;
        Ok(Self(outlets, Outlet::new(node, run, subscribers)?))
    }
    fn wait(&mut self, node: &Node<ipc::Service>, n: usize) -> Result<()> {
        if n == 0 {
            return Ok(());
        }
        for o in self.0.iter_mut().flatten() {
            o.wait_for_subscribers_quietly(node, n, "the subscribers (--subscribers)")?;
        }
        // The events are not waited for: `--subscribers` counts the per-step channels' readers,
        // and a run's events go to whoever subscribes to them (a monitor, `echo`).
        std::thread::sleep(Duration::from_millis(20));
        Ok(())
    }
    fn send(&self, m: &AnyMsg) -> Result<()> {
        self.0[m.index()].as_ref().map_or(Ok(()), |o| o.send_any(m))
    }
    fn drain(&self, node: &Node<ipc::Service>) {
        for o in self.0.iter().flatten() {
            o.wait_until_drained(node);
        }
        self.1.wait_until_drained(node);
    }
}

/// `--resimulate`: `launch`, with the ship-motion node publishing the recorded motion.
fn resimulate(args: Args) -> Result<()> {
    // The recording is read here once for its scenario and its ship motion's checks; the
    // ship-motion node reads the motion in its own process.
    let rec = Recording::open(&args.file)?;
    for w in &rec.warnings {
        lashsim_bus::writeln_err(&format!("warning: {}: {w}", args.file.display()));
    }
    let Some(out) = args.out.clone() else { bail!("--resimulate needs --out NEW.mcap") };
    let given = args.resimulate.clone().filter(|p| p.as_os_str() != RECORDED);
    // The run, resolved directly from the recording: its scenario text with the recorded
    // overrides, then the user's, its relative file names against the recording's directory
    // (or a scenario file named after --resimulate, with the user's overrides).
    let run = args.run.clone().unwrap_or_else(|| format!("resim-{}", std::process::id()));
    let resolved = match &given {
        Some(p) => ResolvedRun::from_file(&run, Some(p), &args.set)?,
        None => {
            let mut r = recorded_run(&rec, &run, &args.file)
                .ok_or_else(|| anyhow!("{}: no scenario recorded: name one after --resimulate", args.file.display()))?;
            r.overrides.extend(args.set.iter().cloned());
            r
        }
    };
    let loaded = resolved.load()?;
    lashsim_ship_motion::check_recorded_ship_motion_in(&rec, &loaded.built)?;
    super::launch::run(super::launch::Args {
        run: Some(run),
        out: Some(out),
        realtime: None,
        overwrite: args.overwrite,
        nodes_dir: None,
        ship_from: Some(args.file.clone()),
        resolved: Some(resolved),
        check: args.check,
        ..Default::default()
    })
}
