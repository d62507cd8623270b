//! `lashsim monitor` and `lashsim echo`: live views of a run (or a replay). Both subscribe to
//! the lossy live copies `lashsim/<run>/live/...`, so they can neither slow the run nor take
//! samples from its recorder.

use std::io::Write;
use std::time::{Duration, Instant};

use anyhow::{Result, anyhow, bail};
use iceoryx2::prelude::*;
use lashsim::fields::{Labels, header, values};
use lashsim_messages::{
    BusName, Channel, ForChannel, LashingsMsg, ShipMotionMsg, SupportsMsg, TOPICS, Topic, TrailerStateMsg, with_channel,
};

/// Arguments of `lashsim monitor`.
#[derive(Debug, clap::Args)]
pub struct MonitorArgs {
    /// Run id (default: the one live run).
    #[arg(long)]
    pub run: Option<String>,
    /// Utilisation (tension / MSL) above which a lashing is flagged.
    #[arg(long, default_value_t = 0.8, value_name = "FRACTION")]
    pub alarm: f64,
    /// Lashing names from this scenario file (default: the names the run publishes in its
    /// description, `lashsim/<run>/run/description`).
    #[arg(long, value_name = "SCENARIO")]
    pub scenario: Option<std::path::PathBuf>,
    /// Redraw interval, ms.
    #[arg(long, default_value_t = 250)]
    pub interval_ms: u64,
    /// Stop after this many seconds (default: when the run ends, or on Ctrl-C).
    #[arg(long, value_name = "SECONDS")]
    pub duration: Option<f64>,
    /// Seconds to wait for a run to appear.
    #[arg(long, default_value_t = 10.0, value_name = "SECONDS")]
    pub wait: f64,
}

/// Arguments of `lashsim echo`.
#[derive(Debug, clap::Args)]
pub struct EchoArgs {
    /// The service: `ship/motion`, `trailer/state`, `trailer/lashings`, `trailer/supports`
    /// or `run/description` (or its full name `lashsim/<run>/...`).
    pub service: String,
    /// Run id (default: the one live run, or the one in the full service name).
    #[arg(long)]
    pub run: Option<String>,
    /// Stop after this many messages.
    #[arg(long, short = 'n')]
    pub count: Option<u64>,
    /// Seconds to wait for a run to appear.
    #[arg(long, default_value_t = 10.0, value_name = "SECONDS")]
    pub wait: f64,
}

/// Run ids with live services.
pub fn live_runs() -> Vec<String> {
    let mut runs = Vec::new();
    let _ = ipc::Service::list(Config::global_config(), |s| {
        if let Some(b) = BusName::parse(s.static_details.name().as_str())
            && b.live
            && (b.topic == ShipMotionMsg::TOPIC || b.topic == LashingsMsg::TOPIC)
        {
            runs.push(b.run);
        }
        CallbackProgression::Continue
    });
    runs.sort();
    runs.dedup();
    // A run is live while a process holds its lock: services left by a killed one, or made
    // by a program no run started, are not a run.
    runs.retain(|r| lashsim_bus::run_holds_lock(r));
    runs
}

/// How long a monitor waits for a live run's description before it names lashings by index.
const DESCRIPTION_WAIT: Duration = Duration::from_secs(2);

/// The longest `--wait`, s: a day.
const MAX_WAIT_S: f64 = 86_400.0;

/// The run to watch: the one named (once it has a publisher), or the one live run; waiting up
/// to `wait` seconds for it to appear.
pub(crate) fn choose_run(node: &Node<ipc::Service>, run: Option<String>, wait: f64) -> Result<String> {
    if !(wait.is_finite() && (0.0..=MAX_WAIT_S).contains(&wait)) {
        bail!("--wait takes 0 to {MAX_WAIT_S} seconds, got {}", lashsim_scenario::num(wait));
    }
    if let Some(r) = &run {
        lashsim_bus::check_run_id(r)?;
    }
    let until = Instant::now() + Duration::from_secs_f64(wait);
    loop {
        let runs = live_runs();
        let waiting = Instant::now() < until && !lashsim_bus::stopped();
        match &run {
            // Named: something publishes under it (a run, or a replay of some of its topics).
            Some(r) if lashsim_bus::live_publishers(node, r) > 0 => return Ok(r.clone()),
            Some(_) if waiting => std::thread::sleep(Duration::from_millis(50)),
            Some(r) => bail!(
                "no run `{r}` is live (waited {wait} s){}; start one with `lashsim launch --run {r}`",
                if runs.is_empty() { String::new() } else { format!("; live runs: {}", runs.join(", ")) }
            ),
            None => match runs.len() {
                1 => return Ok(runs[0].clone()),
                0 if waiting => std::thread::sleep(Duration::from_millis(50)),
                0 => bail!(
                    "no live run found (waited {wait} s for lashsim/<run>/live/ services); start one with `lashsim launch`"
                ),
                _ => bail!("several runs are live ({}): choose one with --run", runs.join(", ")),
            },
        }
    }
}

type Sub<T> = iceoryx2::port::subscriber::Subscriber<ipc::Service, T, ()>;

struct Live<T: std::fmt::Debug + ZeroCopySend + Topic + Copy + 'static> {
    service: iceoryx2::service::port_factory::publish_subscribe::PortFactory<ipc::Service, T, ()>,
    sub: Sub<T>,
    latest: Option<T>,
    /// (wall, step) of the latest sample at the previous rate estimate.
    mark: Option<(Instant, u64, f64)>,
    rate: f64,
    speed: f64,
}

impl<T: std::fmt::Debug + ZeroCopySend + Topic + Copy + 'static> Live<T> {
    fn new(node: &Node<ipc::Service>, run: &str) -> Result<Self> {
        // The run found, its channels may come a moment later (a link brings them from the
        // other host once the description has crossed).
        let service = lashsim_bus::open_live_waiting::<ipc::Service, T>(node, run, Duration::from_secs(10))?;
        let sub = service
            .subscriber_builder()
            .create()
            .map_err(|e| anyhow!("subscribing to {}: {}", T::TOPIC, lashsim_bus::error::describe(&e)))?;
        Ok(Self { service, sub, latest: None, mark: None, rate: 0.0, speed: 0.0 })
    }
    /// Take everything waiting, each to `f`.
    fn drain_each(&mut self, mut f: impl FnMut(&T)) -> Result<()> {
        while let Some(s) =
            self.sub.receive().map_err(|e| anyhow!("receiving {}: {}", T::TOPIC, lashsim_bus::error::describe(&e)))?
        {
            f(&s);
            self.latest = Some(*s);
        }
        Ok(())
    }
    /// Take everything waiting; the latest stays.
    fn drain(&mut self) -> Result<u64> {
        let mut n = 0;
        while let Some(s) =
            self.sub.receive().map_err(|e| anyhow!("receiving {}: {}", T::TOPIC, lashsim_bus::error::describe(&e)))?
        {
            self.latest = Some(*s);
            n += 1;
        }
        Ok(n)
    }
    /// Messages per second of wall time and simulated seconds per second, from the steps
    /// (the live copy may skip samples; the steps do not).
    fn estimate(&mut self, now: Instant) {
        let Some(m) = self.latest else { return };
        if let Some((w, k, t)) = self.mark {
            let dt = now.duration_since(w).as_secs_f64();
            if dt >= 0.5 {
                self.rate = m.step().saturating_sub(k) as f64 / dt;
                self.speed = (m.time() - t) / dt;
                self.mark = Some((now, m.step(), m.time()));
            }
        } else {
            self.mark = Some((now, m.step(), m.time()));
        }
    }
    fn publishers(&self) -> usize {
        self.service.dynamic_config().number_of_publishers()
    }
}

/// `lashsim monitor`.
pub fn monitor(args: MonitorArgs) -> Result<()> {
    lashsim_bus::install_stop_handler();
    if let Some(d) = args.duration
        && !(d.is_finite() && d >= 0.0)
    {
        bail!("--duration takes a number of seconds, 0 or more, got {}", lashsim_scenario::num(d));
    }
    let node = lashsim_bus::make_node::<ipc::Service>("lashsim-monitor")?;
    let run = choose_run(&node, args.run.clone(), args.wait)?;
    // The run names its lashings on the bus; a scenario file given by hand overrides that.
    let names: Vec<String> = match &args.scenario {
        Some(p) => lashsim_scenario::Scenario::load(p, &[])?.lashings.iter().map(|l| l.id.clone()).collect(),
        None => {
            lashsim_bus::read_description(&node, &run, DESCRIPTION_WAIT).map(|d| d.lashing_ids()).unwrap_or_default()
        }
    };
    let mut ship = Live::<ShipMotionMsg>::new(&node, &run)?;
    let mut state = Live::<TrailerStateMsg>::new(&node, &run)?;
    let mut lashings = Live::<LashingsMsg>::new(&node, &run)?;
    let mut supports = Live::<SupportsMsg>::new(&node, &run)?;
    // The live copy of the events is lossy like every live copy: a monitor that falls far
    // behind can miss one (the recording has them all).
    let mut events_live = Live::<lashsim_messages::TrailerEventMsg>::new(&node, &run)?;
    let mut events: Vec<lashsim_messages::TrailerEventMsg> = Vec::new();
    let tty = std::io::IsTerminal::is_terminal(&std::io::stdout());
    let started = Instant::now();
    let mut last_draw = Instant::now() - Duration::from_secs(1);
    let mut seen_publisher = false;
    let mut alarms: Vec<u64> = Vec::new();
    loop {
        ship.drain()?;
        state.drain()?;
        lashings.drain()?;
        supports.drain()?;
        events_live.drain_each(|e| events.push(*e))?;
        let now = Instant::now();
        if let Some(l) = &lashings.latest {
            alarms.resize(l.count as usize, 0);
            for (i, x) in l.used().iter().enumerate() {
                if x.utilisation > args.alarm {
                    alarms[i] += 1;
                }
            }
        }
        if now.duration_since(last_draw) >= Duration::from_millis(args.interval_ms) {
            last_draw = now;
            ship.estimate(now);
            state.estimate(now);
            lashings.estimate(now);
            supports.estimate(now);
            let mut o = String::new();
            if tty {
                o.push_str("\x1b[H\x1b[2J");
            }
            o.push_str(&format!("lashsim monitor  run {run}  (alarm above {:.0}% of MSL)\n\n", 100.0 * args.alarm));
            o.push_str(&format!("{:<44} {:>10} {:>12} {:>9}\n", "service", "step", "msgs/s", "speed"));
            let rows: [(String, Option<u64>, f64, f64); 4] = [
                (ShipMotionMsg::TOPIC.into(), ship.latest.map(|m| m.step), ship.rate, ship.speed),
                (TrailerStateMsg::TOPIC.into(), state.latest.map(|m| m.step), state.rate, state.speed),
                (LashingsMsg::TOPIC.into(), lashings.latest.map(|m| m.step), lashings.rate, lashings.speed),
                (SupportsMsg::TOPIC.into(), supports.latest.map(|m| m.step), supports.rate, supports.speed),
            ];
            for (topic, step, rate, speed) in rows {
                o.push_str(&format!(
                    "{:<44} {:>10} {:>12.0} {:>8.1}x\n",
                    lashsim_bus::live_name(&run, &topic),
                    step.map_or("-".into(), |k| k.to_string()),
                    rate,
                    speed
                ));
            }
            if let Some(m) = ship.latest {
                o.push_str(&format!(
                    "\nship  t {:9.2} s   roll {:+7.2} deg   pitch {:+6.2} deg   heave {:+6.2} m   wave {:+6.2} m\n",
                    m.t,
                    m.disp[3].to_degrees(),
                    m.disp[4].to_degrees(),
                    m.disp[2],
                    m.wave_elevation
                ));
            }
            if let Some(l) = lashings.latest {
                o.push_str(&format!(
                    "\n{:<8} {:>9}  {:<30} {:>6}  {}\n",
                    "lashing", "tension", "utilisation", "", "alarms"
                ));
                for (i, x) in l.used().iter().enumerate() {
                    let name = names.get(i).cloned().unwrap_or_else(|| format!("#{}", i + 1));
                    let u = x.utilisation.max(0.0);
                    let filled = ((u.min(1.0)) * 30.0).round() as usize;
                    let bar: String = "█".repeat(filled) + &"·".repeat(30 - filled);
                    let alarm = u > args.alarm;
                    let flag = if alarm { if tty { "\x1b[31mALARM\x1b[0m" } else { "ALARM" } } else { "" };
                    o.push_str(&format!(
                        "{name:<8} {:>6.1} kN  {bar} {:>5.0}%  {:>6} {flag}\n",
                        x.tension / 1e3,
                        100.0 * u,
                        alarms.get(i).copied().unwrap_or(0)
                    ));
                }
            }
            if !events.is_empty() {
                o.push_str(&format!("\nevents ({}; the last 5)\n", events.len()));
                for e in events.iter().rev().take(5).rev() {
                    use lashsim_model::EventKind;
                    let serious = matches!(e.kind(), Some(EventKind::LashingParted | EventKind::CargoLost));
                    let flag = if serious { if tty { "\x1b[31mALARM\x1b[0m" } else { "ALARM" } } else { "" };
                    o.push_str(&format!(
                        "  {:>10.3} s  {:<16} {:<20} {:>12.4}  {flag}\n",
                        e.t,
                        e.kind_name(),
                        e.subject(),
                        e.value
                    ));
                }
            }
            let mut out = std::io::stdout().lock();
            out.write_all(o.as_bytes())?;
            if !tty {
                out.write_all(b"\n")?;
            }
            out.flush()?;
        }
        let publishers = ship.publishers() + lashings.publishers();
        seen_publisher |= publishers > 0;
        if lashsim_bus::stopped()
            || args.duration.is_some_and(|d| started.elapsed().as_secs_f64() >= d)
            || (seen_publisher && publishers == 0)
        {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    Ok(())
}

/// `lashsim echo`.
pub fn echo(args: EchoArgs) -> Result<()> {
    lashsim_bus::install_stop_handler();
    let (run, topic) = match BusName::parse(&args.service) {
        Some(b) => (Some(b.run), b.topic),
        None => (args.run.clone(), args.service.trim_matches('/').to_string()),
    };
    if topic == lashsim_messages::DESCRIPTION_TOPIC {
        let node = lashsim_bus::make_node::<ipc::Service>("lashsim-echo")?;
        let run = choose_run(&node, run.or(args.run.clone()), args.wait)?;
        let d = lashsim_bus::read_description(&node, &run, Duration::from_secs_f64(args.wait.max(0.1)))
            .ok_or_else(|| anyhow!("run `{run}` publishes no description on lashsim/{run}/run/description"))?;
        let mut out = std::io::stdout().lock();
        for line in describe(&d) {
            writeln!(out, "{line}")?;
        }
        return Ok(out.flush()?);
    }
    if topic == lashsim_messages::EVENTS_TOPIC {
        let node = lashsim_bus::make_node::<ipc::Service>("lashsim-echo")?;
        let run = choose_run(&node, run.or(args.run.clone()), args.wait)?;
        return echo_events(&node, &run, args.count);
    }
    let index = lashsim_messages::channel_index(&topic).ok_or_else(|| {
        anyhow!(
            "`{}` is not a lashsim service: use one of {}, {}, {}",
            args.service,
            TOPICS.join(", "),
            lashsim_messages::EVENTS_TOPIC,
            lashsim_messages::DESCRIPTION_TOPIC
        )
    })?;
    let node = lashsim_bus::make_node::<ipc::Service>("lashsim-echo")?;
    let run = choose_run(&node, run.or(args.run.clone()), args.wait)?;
    struct Echo<'a>(&'a Node<ipc::Service>, &'a str, Option<u64>);
    impl ForChannel for Echo<'_> {
        type Output = Result<()>;
        fn run<T: Channel>(&mut self) -> Result<()> {
            echo_loop::<T>(self.0, self.1, self.2)
        }
    }
    with_channel(index, &mut Echo(&node, &run, args.count)).expect("a channel index")
}

/// A run description as `echo` prints it: the run, then one line per lashing, support and
/// coordinate, `field=value` in SI units.
fn describe(d: &lashsim_messages::RunDescriptionMsg) -> Vec<String> {
    // Text as it is, or quoted (JSON string rules) where a space or a quote would split it.
    let text = |b: &[u8]| {
        let t = lashsim_messages::def::text(b);
        if t.is_empty() || t.contains(|c: char| c.is_whitespace() || c == '"' || c == '=') {
            serde_json::to_string(t).unwrap_or_default()
        } else {
            t.to_string()
        }
    };
    let mut lines = vec![format!(
        "run_id={} scenario_name={} version={} step_s={}",
        text(&d.run_id),
        text(&d.scenario_name),
        text(&d.version),
        lashsim::fields::number(d.step_s)
    )];
    for l in &d.lashings[..d.n_lashings as usize] {
        let side = if l.side == 1 { "starboard" } else { "port" };
        lines.push(format!(
            "lashing id={} side={side} msl_N={} breaking_load_N={}",
            text(&l.id),
            lashsim::fields::number(l.msl),
            lashsim::fields::number(l.breaking_load)
        ));
    }
    for s in &d.supports[..d.n_supports as usize] {
        lines.push(format!("support name={}", text(&s.name)));
    }
    for (i, q) in d.dofs[..d.n_dof as usize].iter().enumerate() {
        lines.push(format!(
            "coordinate index={i} name={} unit={}",
            text(&q.name),
            if q.angle == 1 { "rad" } else { "m" }
        ));
    }
    lines
}

/// `echo trailer/events`: one line per event as it arrives, `field=value`.
fn echo_events(node: &Node<ipc::Service>, run: &str, count: Option<u64>) -> Result<()> {
    echo_lines::<lashsim_messages::TrailerEventMsg>(node, run, count, |e| {
        format!(
            "step={} time_s={} kind={} subject={} index={} value={}",
            e.step,
            lashsim::fields::number(e.t),
            e.kind_name(),
            serde_json::to_string(e.subject()).unwrap_or_default(),
            e.index,
            lashsim::fields::number(e.value)
        )
    })
}

fn echo_loop<T: Channel>(node: &Node<ipc::Service>, run: &str, count: Option<u64>) -> Result<()> {
    let labels = lashsim_bus::read_description(node, run, DESCRIPTION_WAIT)
        .map(|d| Labels::from_description(&d))
        .unwrap_or_default();
    let mut names: Option<Vec<String>> = None;
    let mut row = Vec::new();
    echo_lines::<T>(node, run, count, |s| {
        let m = s.any();
        let h = names.get_or_insert_with(|| header(&m, &labels));
        values(&m, &mut row);
        lashsim::fields::echo_line(h, &row)
    })
}

/// Print `line` of each message of `T`'s live copy as it arrives, until `count` are printed,
/// the publisher has gone, or a stop.
fn echo_lines<T: std::fmt::Debug + ZeroCopySend + Topic + Copy + 'static>(
    node: &Node<ipc::Service>,
    run: &str,
    count: Option<u64>,
    mut line: impl FnMut(&T) -> String,
) -> Result<()> {
    let live = Live::<T>::new(node, run)?;
    let mut printed = 0u64;
    let mut seen_publisher = false;
    let mut out = std::io::stdout().lock();
    loop {
        let mut got = false;
        while let Some(s) =
            live.sub.receive().map_err(|e| anyhow!("receiving {}: {}", T::TOPIC, lashsim_bus::error::describe(&e)))?
        {
            got = true;
            writeln!(out, "{}", line(&s))?;
            printed += 1;
            if count.is_some_and(|c| printed >= c) {
                out.flush()?;
                return Ok(());
            }
        }
        out.flush()?;
        let publishers = live.publishers();
        seen_publisher |= publishers > 0;
        if lashsim_bus::stopped() || (seen_publisher && publishers == 0 && !got) {
            return Ok(());
        }
        if !got {
            std::thread::sleep(Duration::from_millis(1));
        }
    }
}
