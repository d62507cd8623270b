//! `lashsim foxglove`, `launch --foxglove` and `replay --foxglove`: a run's channels served
//! live over the Foxglove WebSocket protocol, with the Foxglove SDK's server.
//!
//! The server is a lossy monitor. It reads the run's live copies (`lashsim/<run>/live/...`),
//! which drop samples rather than wait, so it can never slow or stop a run. It forwards the
//! samples it gets of the `ros2msg` channels (CDR, as recorded), at most [`MAX_FORWARD_PER_S`]
//! a second each (every sample in real time; the run's events all), and draws the 3D scene
//! ([`lashsim_recording::scene`]) at the scenario's `output.scene_rate_hz` of simulated time,
//! at most [`MAX_SCENES_PER_S`] a second of wall time. Clients connect and disconnect at any
//! time.
//!
//! The SDK's server listens on the loopback interface at a port of its own, behind lashsim's
//! own listener on the address asked for ([`super::foxglove_door`], which says why): at most
//! [`super::foxglove_door::MAX_CLIENTS`] connections, the next answered 503, and at most
//! [`super::foxglove_door::CLIENT_BACKLOG_BYTES`] waiting for each client, its oldest samples
//! dropped past them. A slow, stalled or vanished client costs the run nothing, and the serving
//! process a bounded amount of memory. An address off the loopback interface is served with a
//! warning: the protocol has no authentication.
//!
//! Its threads run at a lower priority than the run's (nice 10), so that on a machine with
//! fewer free cores than busy threads the run goes first.

use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use anyhow::{Context as _, Result, anyhow, bail};
use foxglove::schemas::{FrameTransforms, SceneUpdate};
use iceoryx2::prelude::*;
use lashsim_messages::{
    BusName, CdrWriter, LashingsMsg, ShipMotionMsg, SupportsMsg, Topic, TrailerEventMsg, TrailerStateMsg,
};
use lashsim_model::TrailerModel;
use lashsim_recording::scene::{self, Scene};

/// Foxglove's usual port.
pub const DEFAULT_PORT: u16 = 8765;
/// The default address: the loopback interface on Foxglove's usual port.
pub const DEFAULT_ADDR: SocketAddr = SocketAddr::new(IpAddr::V4(Ipv4Addr::LOCALHOST), DEFAULT_PORT);
/// Messages the SDK queues per client before it drops the oldest. The door in front of it reads
/// each client's messages as they come (and holds the client's own backlog, in bytes), so this
/// queue only covers the moments the door's task waits for the thread they share: 256 is half
/// a second of the most the server sends (about 540 messages a second: four channels at
/// [`MAX_FORWARD_PER_S`], the scene's two at [`MAX_SCENES_PER_S`]).
pub const BACKLOG: usize = 256;
/// The live scene is drawn at most this often per second of wall time (a run at full speed
/// would otherwise ask for thousands).
pub const MAX_SCENES_PER_S: f64 = 30.0;
/// Messages a second of wall time the server forwards on each per-step channel, at most: every
/// sample of a run in real time (100 steps a second at the default 0.01 s step, with a fifth to
/// spare), and a view that a client can follow of a faster run (at full speed, thousands of
/// steps a second, which a client on the same machine would spend a core decoding, a core the
/// run then lacks: `cargo bench --bench foxglove`). A run's events are never thinned.
pub const MAX_FORWARD_PER_S: f64 = 120.0;
/// How many messages a channel may forward at once above that rate (a burst the server took
/// from the live copy in one look).
const BURST: f64 = 32.0;
/// How long the server sleeps when no sample is waiting and a client watches; and when none
/// does (it then only listens for the run's events).
const IDLE: Duration = Duration::from_millis(2);
const IDLE_ALONE: Duration = Duration::from_millis(20);

/// Arguments of `lashsim foxglove`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Address to serve on: `HOST:PORT`, or a port on the loopback interface.
    #[arg(value_name = "ADDR", default_value = "127.0.0.1:8765")]
    pub addr: String,
    /// Run id (default: the one live run).
    #[arg(long)]
    pub run: Option<String>,
    /// How long to wait for the run to appear, s.
    #[arg(long, default_value_t = 10.0, value_name = "SECONDS")]
    pub wait: f64,
}

/// `--foxglove [ADDR]` of `launch` and `replay`: `None` without it, the default address with
/// it alone.
pub fn flag_addr(value: &Option<String>) -> Result<Option<SocketAddr>> {
    value.as_deref().map(parse_addr).transpose()
}

/// An address to serve on: `HOST:PORT`, `[V6]:PORT`, or a bare port on the loopback interface.
pub fn parse_addr(s: &str) -> Result<SocketAddr> {
    let s = s.trim();
    if s.is_empty() {
        return Ok(DEFAULT_ADDR);
    }
    if let Ok(port) = s.parse::<u16>() {
        return Ok(SocketAddr::new(IpAddr::V4(Ipv4Addr::LOCALHOST), port));
    }
    s.parse::<SocketAddr>().map_err(|_| {
        anyhow!("--foxglove: `{s}` is not an address to serve on: give HOST:PORT (127.0.0.1:8765) or a port (8765)")
    })
}

/// What a server did, for its closing line.
#[derive(Debug, Default, Clone, Copy)]
pub struct Served {
    /// Samples forwarded to connected clients.
    pub forwarded: u64,
    /// Scenes drawn.
    pub scenes: u64,
    /// The most clients connected at once.
    pub clients: usize,
    /// Connections refused past the limit.
    pub refused: u64,
    /// Messages dropped for clients that fell behind.
    pub dropped: u64,
    /// Clients disconnected by a limit.
    pub cut: u64,
}

impl std::fmt::Display for Served {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} messages and {} scenes served to at most {} client(s)",
            self.forwarded, self.scenes, self.clients
        )?;
        if self.dropped > 0 {
            write!(f, "; {} messages dropped for clients that fell behind", self.dropped)?;
        }
        if self.cut > 0 {
            write!(f, "; {} client(s) disconnected by a limit", self.cut)?;
        }
        if self.refused > 0 {
            write!(
                f,
                "; {} connection(s) refused past the limit of {}",
                self.refused,
                super::foxglove_door::MAX_CLIENTS
            )?;
        }
        Ok(())
    }
}

/// The warning for an address off the loopback interface (`addr` as bound), if it is one.
pub fn exposure_warning(addr: SocketAddr) -> Option<String> {
    let port = addr.port();
    (!addr.ip().to_canonical().is_loopback()).then(|| {
        format!(
            "warning: --foxglove: serving on {addr}, which is not the loopback interface: the Foxglove protocol has no \
             authentication, so anyone who can reach this host on port {port} can watch the run; to keep it on this \
             machine, serve on 127.0.0.1 (the default), and watch from another through an SSH tunnel \
             (ssh -L {port}:127.0.0.1:{port} THIS-HOST, then ws://127.0.0.1:{port} there)"
        )
    })
}

/// A live server on its own threads.
#[derive(Debug)]
pub struct Server {
    stop: Arc<AtomicBool>,
    thread: Option<std::thread::JoinHandle<Result<Served>>>,
    /// The address it listens on (the port chosen, for port 0).
    pub addr: SocketAddr,
}

/// What the server draws the scene of, and how often.
#[derive(Debug, Clone)]
pub struct SceneSource {
    /// The run's trailer model.
    pub model: TrailerModel,
    /// Scenes per second of simulated time.
    pub rate_hz: f64,
}

impl Server {
    /// Bind `addr` and serve run `run`'s live channels (and its scene, if `scene` is given) until
    /// [`Server::stop`]; with `until_run_ends`, also stop once the run's publishers have gone.
    /// A failure to bind is returned here, before anything is served.
    pub fn start(run: &str, scene: Option<SceneSource>, addr: SocketAddr, until_run_ends: bool) -> Result<Self> {
        let stop = Arc::new(AtomicBool::new(false));
        let (tx, rx) = std::sync::mpsc::sync_channel::<Result<SocketAddr>>(1);
        let (run, flag) = (run.to_string(), stop.clone());
        let thread = std::thread::Builder::new()
            .name("foxglove".into())
            .spawn(move || serve(&run, scene, addr, until_run_ends, &flag, tx))
            .context("starting the Foxglove server's thread")?;
        match rx.recv() {
            Ok(Ok(addr)) => {
                if let Some(w) = exposure_warning(addr) {
                    lashsim_bus::writeln_err(&w.to_string());
                }
                Ok(Self { stop, thread: Some(thread), addr })
            }
            Ok(Err(e)) => {
                let _ = thread.join();
                Err(e)
            }
            Err(_) => match thread.join() {
                Ok(Err(e)) => Err(e),
                _ => bail!("the Foxglove server's thread ended before it listened"),
            },
        }
    }

    /// Stop serving and close every connection.
    pub fn stop(mut self) -> Result<Served> {
        self.stop.store(true, Ordering::Relaxed);
        self.join()
    }

    /// Wait until it stops by itself (the run has ended).
    pub fn join(&mut self) -> Result<Served> {
        match self.thread.take().map(|t| t.join()) {
            Some(Ok(r)) => r,
            Some(Err(_)) => bail!("the Foxglove server's thread panicked"),
            None => Ok(Served::default()),
        }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// Let the run's threads go first.
fn lower_priority() {
    #[allow(unsafe_code)]
    // SAFETY: gettid and setpriority take plain integers and touch no memory of ours.
    unsafe {
        let tid = libc::gettid();
        let _ = libc::setpriority(libc::PRIO_PROCESS, tid as libc::id_t, 10);
    }
}

/// One live copy and the channel it is served on.
struct Forward<T: std::fmt::Debug + ZeroCopySend + Topic + Copy + 'static> {
    service: iceoryx2::service::port_factory::publish_subscribe::PortFactory<ipc::Service, T, ()>,
    /// Subscribed only while a client wants the channel (or the scene drawn from it): a live
    /// copy with no subscriber is not sent at all (`lashsim_bus::Outlet::send`), so that a server
    /// with no client costs the run nothing.
    sub: Option<iceoryx2::port::subscriber::Subscriber<ipc::Service, T, ()>>,
    out: Arc<foxglove::RawChannel>,
    /// Messages it may forward now (a token bucket: [`MAX_FORWARD_PER_S`], [`BURST`]), and when
    /// it was last filled; `None`: never thinned.
    budget: Option<(f64, Instant)>,
}

impl<T: std::fmt::Debug + Topic + Copy> Forward<T> {
    fn new(node: &Node<ipc::Service>, ctx: &Arc<foxglove::Context>, run: &str) -> Result<Self> {
        let service = lashsim_bus::open_live_waiting::<ipc::Service, T>(node, run, std::time::Duration::from_secs(10))?;
        let out = foxglove::ChannelBuilder::new(BusName::reliable(run, T::TOPIC).to_string())
            .context(ctx)
            .message_encoding("cdr")
            .schema(foxglove::Schema::new(T::SCHEMA_NAME, "ros2msg", T::schema().as_bytes()))
            .build_raw()
            .map_err(|e| anyhow!("the Foxglove channel of {}: {e}", T::TOPIC))?;
        Ok(Self { service, sub: None, out, budget: Some((BURST, Instant::now())) })
    }

    /// Subscribe to the live copy while `on` (a subscriber that joins gets its latest sample).
    fn want(&mut self, on: bool) -> Result<()> {
        match (on, self.sub.is_some()) {
            (true, false) => {
                let sub = self
                    .service
                    .subscriber_builder()
                    .create()
                    .map_err(|e| anyhow!("subscribing to {}: {}", T::TOPIC, lashsim_bus::error::describe(&e)))?;
                self.sub = Some(sub);
            }
            (false, true) => self.sub = None,
            _ => {}
        }
        Ok(())
    }

    /// Whether a client subscribes to its channel.
    fn watched(&self) -> bool {
        self.out.has_sinks()
    }

    /// Forward every sample it gets (the run's events).
    fn unthinned(mut self) -> Self {
        self.budget = None;
        self
    }

    /// Whether the next sample may go out, by the channel's budget.
    fn take(budget: &mut Option<(f64, Instant)>) -> bool {
        let Some((tokens, at)) = budget else { return true };
        let now = Instant::now();
        *tokens = (*tokens + now.duration_since(*at).as_secs_f64() * MAX_FORWARD_PER_S).min(BURST);
        *at = now;
        if *tokens >= 1.0 {
            *tokens -= 1.0;
            true
        } else {
            false
        }
    }

    /// Forward every sample waiting (encoded only if a client subscribes), each to `f` too.
    fn drain(&mut self, cdr: &mut CdrWriter, served: &mut Served, mut f: impl FnMut(&T)) -> Result<usize> {
        let mut n = 0;
        let Some(sub) = &self.sub else { return Ok(0) };
        while let Some(s) =
            sub.receive().map_err(|e| anyhow!("receiving {}: {}", T::TOPIC, lashsim_bus::error::describe(&e)))?
        {
            if self.out.has_sinks() && Self::take(&mut self.budget) {
                cdr.clear();
                s.write_cdr(cdr);
                let log_time = Some(lashsim_recording::log_time(s.time()));
                self.out.log_with_meta(cdr.as_bytes(), foxglove::PartialMetadata { log_time });
                served.forwarded += 1;
            }
            f(&s);
            n += 1;
        }
        Ok(n)
    }

    fn publishers(&self) -> usize {
        self.service.dynamic_config().number_of_publishers()
    }
}

fn serve(
    run: &str,
    source: Option<SceneSource>,
    addr: SocketAddr,
    until_run_ends: bool,
    stop: &AtomicBool,
    ready: std::sync::mpsc::SyncSender<Result<SocketAddr>>,
) -> Result<Served> {
    lower_priority();
    let started = (|| -> Result<_> {
        let runtime = tokio::runtime::Builder::new_multi_thread()
            .worker_threads(1)
            .thread_name("foxglove-io")
            .on_thread_start(lower_priority)
            .enable_all()
            .build()
            .context("starting the Foxglove server's runtime")?;
        // The address asked for is lashsim's (the door); the SDK's server is behind it.
        let listener = std::net::TcpListener::bind(addr)
            .and_then(|l| l.set_nonblocking(true).map(|()| l))
            .map_err(|e| anyhow!("--foxglove: cannot serve on {addr}: {e}"))?;
        let bound = listener.local_addr().map_err(|e| anyhow!("--foxglove: cannot serve on {addr}: {e}"))?;
        let listener = {
            let _in = runtime.enter();
            tokio::net::TcpListener::from_std(listener)
                .map_err(|e| anyhow!("--foxglove: cannot serve on {addr}: {e}"))?
        };
        let ctx = foxglove::Context::new();
        let handle = runtime
            .block_on(
                foxglove::WebSocketServer::new()
                    .name(format!("lashsim {run}"))
                    .bind(Ipv4Addr::LOCALHOST.to_string(), 0)
                    .message_backlog_size(BACKLOG)
                    .context(&ctx)
                    .start(),
            )
            .map_err(|e| anyhow!("--foxglove: cannot start the Foxglove server on the loopback interface: {e}"))?;
        let sdk = SocketAddr::new(IpAddr::V4(Ipv4Addr::LOCALHOST), handle.port());
        let stats = Arc::new(super::foxglove_door::Stats::default());
        let door = runtime.spawn(super::foxglove_door::accept(listener, sdk, stats.clone()));
        Ok((runtime, ctx, handle, bound, door, stats))
    })();
    let (runtime, ctx, handle, bound, door, stats) = match started {
        Ok(x) => x,
        Err(e) => {
            let _ = ready.send(Err(anyhow!("{e:#}")));
            return Err(e);
        }
    };
    let r = forward(run, source, &ctx, &handle, until_run_ends, stop, || {
        let _ = ready.send(Ok(bound));
    });
    // Take no more connections, and close every one: the SDK's close frames pass through the
    // door, which gives each client a moment to take what waits for it; a client that does not
    // read (stopped, gone) is not waited for.
    door.abort();
    runtime.block_on(async {
        let _ = tokio::time::timeout(Duration::from_secs(1), handle.stop().wait()).await;
        let by = tokio::time::Instant::now() + Duration::from_secs(1);
        while stats.open.load(Ordering::Relaxed) > 0 && tokio::time::Instant::now() < by {
            tokio::time::sleep(Duration::from_millis(10)).await;
        }
    });
    runtime.shutdown_background();
    r.map(|served| Served {
        refused: stats.refused.load(Ordering::Relaxed),
        dropped: stats.dropped.load(Ordering::Relaxed),
        cut: stats.cut.load(Ordering::Relaxed),
        ..served
    })
}

/// Keep `m` as the latest of its channel, in the box already there (a state is kilobytes, and a
/// client watching a run at full speed sees thousands a second).
fn keep<T: Copy>(slot: &mut Option<Box<T>>, m: &T) {
    match slot {
        Some(b) => **b = *m,
        None => *slot = Some(Box::new(*m)),
    }
}

#[allow(clippy::too_many_arguments)]
fn forward(
    run: &str,
    source: Option<SceneSource>,
    ctx: &Arc<foxglove::Context>,
    handle: &foxglove::WebSocketServerHandle,
    until_run_ends: bool,
    stop: &AtomicBool,
    ready: impl FnOnce(),
) -> Result<Served> {
    let node = lashsim_bus::make_node::<ipc::Service>("lashsim-foxglove")?;
    let mut ship = Forward::<ShipMotionMsg>::new(&node, ctx, run)?;
    let mut state = Forward::<TrailerStateMsg>::new(&node, ctx, run)?;
    let mut lashings = Forward::<LashingsMsg>::new(&node, ctx, run)?;
    let mut supports = Forward::<SupportsMsg>::new(&node, ctx, run)?;
    let mut events = Forward::<TrailerEventMsg>::new(&node, ctx, run)?.unthinned();
    // The events always: a parting before a client came is drawn all the same (the trailer node
    // sends a live copy only when something happens).
    events.want(true)?;
    let transforms = foxglove::ChannelBuilder::new(BusName::reliable(run, scene::TRANSFORMS_TOPIC).to_string())
        .context(ctx)
        .build::<FrameTransforms>();
    let entities = foxglove::ChannelBuilder::new(BusName::reliable(run, scene::ENTITIES_TOPIC).to_string())
        .context(ctx)
        .build::<SceneUpdate>();
    ready();

    let mut drawer = source.as_ref().map(|s| (Scene::new(&s.model), 1.0 / s.rate_hz));
    let mut served = Served::default();
    let mut cdr = CdrWriter::new();
    // Recent ship samples by step: the trailer's outputs of a step come after its ship sample.
    let mut ships: std::collections::VecDeque<ShipMotionMsg> = std::collections::VecDeque::with_capacity(256);
    let (mut last_state, mut last_lashings, mut last_supports) = (None, None, None);
    let mut last_scene: Option<(f64, Instant)> = None;
    let mut seen_publishers = false;
    let mut quiet_since: Option<Instant> = None;
    let min_wall = Duration::from_secs_f64(1.0 / MAX_SCENES_PER_S);
    while !stop.load(Ordering::Relaxed) && !lashsim_bus::stopped() {
        let scene_wanted = drawer.is_some() && (transforms.has_sinks() || entities.has_sinks());
        ship.want(scene_wanted || ship.watched())?;
        state.want(scene_wanted || state.watched())?;
        lashings.want(scene_wanted || lashings.watched())?;
        supports.want(scene_wanted || supports.watched())?;
        let mut n = ship.drain(&mut cdr, &mut served, |m| {
            if ships.len() == ships.capacity() {
                ships.pop_front();
            }
            ships.push_back(*m);
        })?;
        n += events.drain(&mut cdr, &mut served, |e| {
            if let Some((s, _)) = &mut drawer {
                s.note_event(e);
            }
        })?;
        n += state.drain(&mut cdr, &mut served, |m| keep(&mut last_state, m))?;
        n += lashings.drain(&mut cdr, &mut served, |m| keep(&mut last_lashings, m))?;
        n += supports.drain(&mut cdr, &mut served, |m| keep(&mut last_supports, m))?;
        served.clients = served.clients.max(handle.client_count());

        if let (Some((drawer, period)), Some(st), Some(l), Some(s)) =
            (&mut drawer, &last_state, &last_lashings, &last_supports)
            && st.step == l.step
            && st.step == s.step
            && (transforms.has_sinks() || entities.has_sinks())
            && last_scene.is_none_or(|(t, wall)| (st.t - t >= *period - 1e-9 || st.t < t) && wall.elapsed() >= min_wall)
            && let Some(sh) = ships.iter().rev().find(|m| m.step == st.step)
            && let Some(tf) = drawer.transforms(sh, st)
        {
            let meta = || foxglove::PartialMetadata { log_time: Some(lashsim_recording::log_time(st.t)) };
            transforms.log_with_meta(&tf, meta());
            entities.log_with_meta(&drawer.entities(l, s), meta());
            last_scene = Some((st.t, Instant::now()));
            served.scenes += 1;
        }

        let publishers = ship.publishers() + state.publishers();
        seen_publishers |= publishers > 0;
        if until_run_ends && seen_publishers && publishers == 0 && n == 0 {
            // The run has gone: what its live copies still held has been served.
            if quiet_since.get_or_insert_with(Instant::now).elapsed() > Duration::from_millis(200) {
                break;
            }
        } else {
            quiet_since = None;
        }
        let watching = scene_wanted || ship.watched() || state.watched() || lashings.watched() || supports.watched();
        if !watching {
            std::thread::sleep(IDLE_ALONE);
        } else if n == 0 {
            std::thread::sleep(IDLE);
        }
    }
    Ok(served)
}

/// The scene of a run resolved by `lashsim launch`, `replay` or a node, at its scenario's rate
/// (`None` with `output.scene = false`).
pub fn scene_source(built: &lashsim_scenario::Built) -> Option<SceneSource> {
    built.scene_rate_hz.map(|rate_hz| SceneSource { model: built.model.clone(), rate_hz })
}

/// `lashsim foxglove`: serve a live run until it ends or Ctrl-C.
pub fn run(args: Args) -> Result<()> {
    let addr = parse_addr(&args.addr)?;
    lashsim_bus::install_stop_handler();
    let node = lashsim_bus::make_node::<ipc::Service>("lashsim-foxglove-attach")?;
    let run = super::monitor::choose_run(&node, args.run.clone(), args.wait)?;
    // The scene needs the run's trailer: from its scenario, as the run resolved it.
    let source = match lashsim_bus::read_scenario(&node, &run, Duration::from_secs(2)) {
        Some(resolved) => match resolved.load() {
            Ok(loaded) => scene_source(&loaded.built),
            Err(e) => {
                lashsim_bus::writeln_err(&format!(
                    "warning: run {run}: its scenario does not load here ({e:#}): serving without the 3D scene"
                ));
                None
            }
        },
        None => {
            lashsim_bus::writeln_err(&format!(
                "warning: run {run} publishes no scenario: serving without the 3D scene"
            ));
            None
        }
    };
    drop(node);
    let mut server = Server::start(&run, source, addr, true)?;
    lashsim_bus::writeln_err(&format!(
        "foxglove: serving lashsim/{run}/ on ws://{} (in Foxglove: Open connection)",
        server.addr
    ));
    lashsim_bus::writeln_err(&format!("foxglove: {}", server.join()?));
    if lashsim_bus::stopped() {
        bail!("interrupted");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_addresses_off_the_loopback_interface_are_warned_of() {
        for quiet in ["127.0.0.1:8765", "127.8.9.10:1", "[::1]:8765", "[::ffff:127.0.0.1]:8765"] {
            assert_eq!(exposure_warning(quiet.parse().unwrap()), None, "{quiet}");
        }
        for loud in ["0.0.0.0:8765", "[::]:8765", "192.168.1.20:8765", "[fe80::1]:8765"] {
            let w = exposure_warning(loud.parse().unwrap()).unwrap_or_else(|| panic!("{loud}: no warning"));
            assert!(w.contains("no authentication") && w.contains("ssh -L 8765:127.0.0.1:8765"), "{w}");
        }
    }
}
