//! `lashsim list`: the runs on this host's bus, with their nodes and services, how fast a live
//! one goes, and what processes killed without cleaning up left behind (`ros2 node list` and
//! `ros2 topic list` in one).

use std::collections::BTreeMap;
use std::io::Write;
use std::time::{Duration, Instant};

use anyhow::{Result, bail};
use iceoryx2::prelude::*;
use lashsim_messages::{BusName, Channel, ForChannel, ShipMotionMsg, Topic, with_channel};
use serde::Serialize;

/// Arguments of `lashsim list`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Seconds over which to measure each live run's rate (0: do not measure).
    #[arg(long, default_value_t = 0.5, value_name = "SECONDS")]
    pub rate_window: f64,
}

/// A node attached to a run's services.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Serialize)]
pub struct NodeRow {
    /// The node's name (`lashsim-ship-motion`, …), or "?" if iceoryx2 cannot read it.
    pub name: String,
    /// Its process.
    pub pid: Option<i64>,
    /// "alive", or "dead" (killed without cleaning up: stale), or "inaccessible".
    pub state: &'static str,
}

/// One service of a run.
#[derive(Debug, Clone, Serialize)]
pub struct ServiceRow {
    /// Full name, `lashsim/<run>/<topic>`.
    pub name: String,
    /// "publish-subscribe" or "event".
    pub pattern: &'static str,
    /// Publishers and subscribers now connected (publish-subscribe services that could be
    /// opened).
    pub publishers: Option<usize>,
    /// Subscribers now connected.
    pub subscribers: Option<usize>,
    /// Nodes attached.
    pub nodes: Vec<NodeRow>,
}

/// One run.
#[derive(Debug, Clone, Serialize)]
pub struct RunRow {
    /// Run id.
    pub run: String,
    /// "live" (a ship-motion publisher and a living node), "stale" (only dead nodes left:
    /// `lashsim launch` cleans them up at its next start), or "idle".
    pub state: &'static str,
    /// Every node attached to any of its services.
    pub nodes: Vec<NodeRow>,
    /// Its services.
    pub services: Vec<ServiceRow>,
    /// The latest step seen on its live ship-motion copy, and its simulated time, s.
    pub step: Option<u64>,
    /// Simulated time, s.
    pub t_s: Option<f64>,
    /// Steps per second of wall time, over `--rate-window`.
    pub steps_per_s: Option<f64>,
    /// Simulated seconds per wall second.
    pub realtime_factor: Option<f64>,
}

fn node_row<S: iceoryx2::service::Service>(state: &NodeState<S>) -> NodeRow {
    let detail = |v: &dyn iceoryx2::node::NodeView| {
        v.details().as_ref().map(|d| (d.name().as_str().to_string(), d.process_id().value() as i64))
    };
    let (details, state) = match state {
        NodeState::Alive(v) => (detail(v), "alive"),
        NodeState::Dead(v) => (detail(v), "dead"),
        NodeState::Inaccessible(_) => (None, "inaccessible"),
        NodeState::Undefined(_) => (None, "undefined"),
    };
    let (name, pid) = details.map_or(("?".to_string(), None), |(n, p)| (n, Some(p)));
    NodeRow { name, pid, state }
}

/// Publishers and subscribers of a publish-subscribe service whose topic lashsim knows.
fn counts(node: &Node<ipc::Service>, name: &str, topic: &str) -> Option<(usize, usize)> {
    fn open<T: std::fmt::Debug + ZeroCopySend + 'static>(
        node: &Node<ipc::Service>,
        name: &str,
    ) -> Option<(usize, usize)> {
        let n: ServiceName = name.try_into().ok()?;
        let s = node.service_builder(&n).publish_subscribe::<T>().open().ok()?;
        Some((s.dynamic_config().number_of_publishers(), s.dynamic_config().number_of_subscribers()))
    }
    struct Open<'a>(&'a Node<ipc::Service>, &'a str);
    impl ForChannel for Open<'_> {
        type Output = Option<(usize, usize)>;
        fn run<T: Channel>(&mut self) -> Self::Output {
            open::<T>(self.0, self.1)
        }
    }
    if topic == lashsim_messages::DESCRIPTION_TOPIC {
        return open::<lashsim_messages::RunDescriptionMsg>(node, name);
    }
    with_channel(lashsim_messages::channel_index(topic)?, &mut Open(node, name))?
}

/// Every run on the bus, from iceoryx2's service and node lists.
pub fn runs(node: &Node<ipc::Service>) -> Vec<RunRow> {
    let mut found: BTreeMap<String, Vec<ServiceRow>> = BTreeMap::new();
    let _ = ipc::Service::list(Config::global_config(), |s| {
        let name = s.static_details.name().to_string();
        let Some(BusName { run, topic, .. }) = BusName::parse(&name) else {
            return CallbackProgression::Continue;
        };
        let pattern = match s.static_details.messaging_pattern() {
            iceoryx2::service::static_config::messaging_pattern::MessagingPattern::PublishSubscribe(_) => {
                "publish-subscribe"
            }
            iceoryx2::service::static_config::messaging_pattern::MessagingPattern::Event(_) => "event",
            _ => "other",
        };
        let mut nodes: Vec<NodeRow> =
            s.dynamic_details.as_ref().map(|d| d.nodes.iter().map(node_row).collect()).unwrap_or_default();
        nodes.sort();
        let (publishers, subscribers) = match pattern {
            "publish-subscribe" => counts(node, &name, &topic).map_or((None, None), |(p, s)| (Some(p), Some(s))),
            _ => (None, None),
        };
        found.entry(run).or_default().push(ServiceRow {
            name: name.clone(),
            pattern,
            publishers,
            subscribers,
            nodes: nodes.into_iter().filter(|n| n.name != "lashsim-list").collect(),
        });
        CallbackProgression::Continue
    });
    found
        .into_iter()
        .map(|(run, mut services)| {
            services.sort_by(|a, b| a.name.cmp(&b.name));
            let mut nodes: Vec<NodeRow> = services.iter().flat_map(|s| s.nodes.iter().cloned()).collect();
            nodes.sort();
            nodes.dedup();
            let ship = BusName::reliable(&run, ShipMotionMsg::TOPIC).to_string();
            let publishing = services.iter().any(|s| s.name == ship && s.publishers.unwrap_or(0) > 0);
            let alive = nodes.iter().any(|n| n.state == "alive");
            let dead = nodes.iter().any(|n| n.state == "dead");
            let state = if publishing && alive {
                "live"
            } else if dead && !alive {
                "stale"
            } else {
                "idle"
            };
            RunRow { run, state, nodes, services, step: None, t_s: None, steps_per_s: None, realtime_factor: None }
        })
        .collect()
}

/// Watch a live run's lossy ship-motion copy for `window`: the latest step and time, and the
/// rate between the first and the last sample seen.
fn measure(node: &Node<ipc::Service>, r: &mut RunRow, window: Duration) -> Result<()> {
    let service = lashsim_bus::open_live::<ipc::Service, ShipMotionMsg>(node, &r.run)?;
    let sub = service
        .subscriber_builder()
        .create()
        .map_err(|e| anyhow::anyhow!("subscribing: {}", lashsim_bus::error::describe(&e)))?;
    let started = Instant::now();
    let mut first: Option<(Instant, u64, f64)> = None;
    let mut last: Option<(Instant, u64, f64)> = None;
    while started.elapsed() < window && !lashsim_bus::stopped() {
        while let Ok(Some(s)) = sub.receive() {
            let m = *s.payload();
            let seen = (Instant::now(), m.step, m.t);
            first.get_or_insert(seen);
            last = Some(seen);
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    if let Some((_, step, t)) = last {
        r.step = Some(step);
        r.t_s = Some(t);
    }
    match (first, last) {
        (Some(a), Some(b)) if b.1 > a.1 && b.0 > a.0 => {
            let wall = b.0.duration_since(a.0).as_secs_f64();
            r.steps_per_s = Some((b.1 - a.1) as f64 / wall);
            r.realtime_factor = Some((b.2 - a.2) / wall);
        }
        // A whole window watched and no new step in it: the run is live but not stepping (held,
        // stalled, or waiting for its consumers), which is a rate of 0, not an unknown one.
        _ if !lashsim_bus::stopped() => {
            r.steps_per_s = Some(0.0);
            r.realtime_factor = Some(0.0);
        }
        _ => {}
    }
    Ok(())
}

/// `lashsim list`.
pub fn run(args: Args) -> Result<()> {
    if !(args.rate_window.is_finite() && (0.0..=60.0).contains(&args.rate_window)) {
        bail!("--rate-window takes 0 to 60 seconds, got {}", lashsim_scenario::num(args.rate_window));
    }
    lashsim_bus::install_stop_handler();
    // A node of its own that leaves dead nodes alone: iceoryx2 cleans them up when a node is
    // created or dropped, and then a stale run would vanish before it could be listed.
    set_log_level_from_env_or(LogLevel::Error);
    let mut config = Config::global_config().clone();
    config.global.node.cleanup_dead_nodes_on_creation = false;
    config.global.node.cleanup_dead_nodes_on_destruction = false;
    let node = NodeBuilder::new()
        .name(&"lashsim-list".try_into().map_err(|e| anyhow::anyhow!("node name: {e:?}"))?)
        .config(&config)
        .signal_handling_mode(SignalHandlingMode::Disabled)
        .create::<ipc::Service>()
        .map_err(|e| anyhow::anyhow!("creating the iceoryx2 node: {}", lashsim_bus::error::describe(&e)))?;
    let mut rows = runs(&node);
    if args.rate_window > 0.0 {
        for r in rows.iter_mut().filter(|r| r.state == "live") {
            measure(&node, r, Duration::from_secs_f64(args.rate_window))?;
        }
    }
    let mut o = std::io::stdout().lock();
    if args.json {
        writeln!(o, "{}", serde_json::to_string_pretty(&rows)?)?;
        return Ok(());
    }
    if rows.is_empty() {
        writeln!(o, "no lashsim runs on this host's bus")?;
        return Ok(());
    }
    for r in &rows {
        let pace = match (r.step, r.steps_per_s, r.realtime_factor) {
            (Some(k), Some(rate), Some(f)) => format!(", step {k}, {rate:.0} steps/s, {f:.2}x real time"),
            (Some(k), _, _) => format!(", step {k}"),
            (None, Some(0.0), _) => ", no step in the rate window".to_string(),
            _ => String::new(),
        };
        writeln!(o, "run {}  {}{pace}", r.run, r.state)?;
        for n in &r.nodes {
            let pid = n.pid.map_or("?".into(), |p| p.to_string());
            writeln!(o, "  node     {:<28} pid {pid:<8} {}", n.name, n.state)?;
        }
        for s in &r.services {
            let ports = match (s.publishers, s.subscribers) {
                (Some(p), Some(q)) => format!("{p} publisher(s), {q} subscriber(s)"),
                _ => s.pattern.to_string(),
            };
            writeln!(o, "  service  {:<44} {ports}", s.name)?;
        }
        if r.state == "stale" {
            writeln!(o, "  (left by processes that died without cleaning up; the next `lashsim launch` removes them)")?;
        }
    }
    Ok(())
}
