//! The co-simulation's node loops, generic over the iceoryx2 service type so that tests can
//! run them in one process (`local::Service`) as well as across processes (`ipc::Service`).
//!
//! # Services
//! Under a run id: `lashsim/<run>/ship/motion`, `.../trailer/state`, `.../trailer/lashings`,
//! `.../trailer/supports`. These are **reliable**: no overflow, and publishers retry until
//! delivered, so the trailer node and the recorder never lose a sample and a slow recorder
//! slows the run. Each also has a **live** copy, `lashsim/<run>/live/...`, with safe overflow:
//! monitors subscribe there, lossy, and can neither slow the run nor take samples from the
//! recorder.
//!
//! # Start and end
//! A publisher waits until its expected subscribers are connected before its first sample,
//! and after its last sample until they have gone, so that nothing is sent to nobody and
//! nothing queued is dropped. Every node stops cleanly on SIGINT, SIGTERM or SIGHUP; the
//! recorder then finishes its file with `completed = false`.

use std::time::{Duration, Instant};

use anyhow::{Context, Result, anyhow, bail};
use iceoryx2::port::update_connections::UpdateConnections as _;
use iceoryx2::prelude::*;
use iceoryx2::service::port_factory::PortFactory as _;
use iceoryx2::service::port_factory::publish_subscribe::PortFactory;
use lashsim_messages::{
    AnyMsg, BusName, Channel, DESCRIPTION_TOPIC, ForChannel, LashingsMsg, Message, RunDescriptionMsg, ShipMotionMsg,
    SupportsMsg, TrailerStateMsg,
};
use lashsim_model::{Outputs, Simulator};
use lashsim_scenario::Built;

static STOP: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Stop every node loop of this process on SIGINT, SIGTERM or SIGHUP. (iceoryx2's own signal
/// handling is off: it notices SIGINT only while sleeping.)
///
/// A node started by `lashsim launch` (which sets [`PARENT_ENV`]) also asks the kernel for
/// SIGTERM when the launcher dies, however it dies (SIGKILL included), so that no node is
/// left behind and the recorder finishes its file; if the launcher is already gone, it stops
/// at once.
pub fn install_stop_handler() {
    let _ = ctrlc::set_handler(|| STOP.store(true, std::sync::atomic::Ordering::SeqCst));
    if let Some(parent) = launcher_pid() {
        #[allow(unsafe_code)]
        // SAFETY: prctl(PR_SET_PDEATHSIG) and getppid take and return plain integers.
        let now = unsafe {
            libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGTERM as libc::c_ulong, 0, 0, 0);
            libc::getppid()
        };
        if now != parent {
            request_stop();
        }
    }
}

/// The environment variable through which `lashsim launch` gives its nodes its pid: they
/// stop when it dies, and they check that their peers on the run's reliable services are
/// its children too.
pub const PARENT_ENV: &str = "LASHSIM_PARENT_PID";

/// The pid of the `lashsim launch` that started this node ([`PARENT_ENV`]), if one did.
fn launcher_pid() -> Option<i32> {
    std::env::var(PARENT_ENV).ok()?.parse().ok()
}

/// The parent pid of process `pid`, from /proc.
fn parent_of(pid: i32) -> Option<i32> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // pid (comm) state ppid ...: comm may hold spaces and parentheses; the last ')' ends it.
    let rest = &stat[stat.rfind(')')? + 1..];
    rest.split_whitespace().nth(1)?.parse().ok()
}

/// Under `lashsim launch`, every publisher and subscriber on a reliable `service` must
/// belong to this process or to another child of the same launcher: a port of any other
/// process is foreign, and the run stops naming it before it uses a sample.
pub fn check_peers<S: Service, T: std::fmt::Debug + ZeroCopySend + 'static>(
    service: &PortFactory<S, T, ()>,
    topic: &str,
) -> Result<()> {
    let Some(parent) = launcher_pid() else { return Ok(()) };
    let me = std::process::id() as i32;
    let mut foreign: Vec<String> = Vec::new();
    let mut look = |kind: &str, id: &iceoryx2::identifiers::UniqueNodeId| {
        let pid = id.pid::<S>().map(|p| p.value()).unwrap_or(-1);
        if pid != me && parent_of(pid) != Some(parent) {
            foreign.push(format!("a {kind} of process {pid}"));
        }
    };
    service.dynamic_config().list_publishers(|d| {
        look("publisher", &d.node_id);
        CallbackProgression::Continue
    });
    service.dynamic_config().list_subscribers(|d| {
        look("subscriber", &d.node_id);
        CallbackProgression::Continue
    });
    if !foreign.is_empty() {
        bail!(
            "{topic}: {} is on this run's reliable service, and that process was not started by this run's launcher \
             (pid {parent}): refusing its samples and stopping the run",
            foreign.join(", ")
        );
    }
    Ok(())
}

/// Check a ship-motion sample before the trailer integrates it: the step it is due at, the
/// time that step has, and finite values throughout.
pub fn check_ship_sample(m: &ShipMotionMsg, k: u64, step: f64) -> Result<()> {
    if m.step != k {
        bail!("ship-motion sample {} arrived where {k} was due", m.step);
    }
    let due = k as f64 * step;
    let off = (m.t - due).abs();
    if off.is_nan() || off > 1e-9 * due.abs().max(1.0) {
        bail!("ship-motion sample {k} has time {} s where {} s was due", m.t, due);
    }
    let values = m.disp.iter().chain(&m.vel).chain(&m.acc).chain(std::iter::once(&m.wave_elevation));
    if let Some((i, v)) = values.enumerate().find(|(_, v)| !v.is_finite()) {
        bail!("ship-motion sample {k} has a non-finite value ({v}) in field {i} of its motion");
    }
    Ok(())
}

/// Ask every node loop of this process to stop, as a signal would.
pub fn request_stop() {
    STOP.store(true, std::sync::atomic::Ordering::SeqCst);
}

/// Whether a stop was requested.
pub fn stopped() -> bool {
    STOP.load(std::sync::atomic::Ordering::SeqCst)
}

/// Sleep briefly; false if a stop was requested.
fn pause(node: &Node<impl Service>, d: Duration) -> bool {
    let _ = node.wait(d);
    !stopped()
}

/// Samples a reliable subscriber can hold: the slack between publisher and subscriber.
///
/// About 25 ms of the trailer node's output at full speed on the current host (a step takes
/// about 12 µs at 830× real time; `docs/performance.md`). With that much slack a publisher
/// whose buffer is full and a subscriber that finds it empty can both sleep for
/// [`PAUSE_LONG`] instead of spinning and yielding: on a machine with fewer cores than busy
/// threads, every yield hands the core to one of the other nodes and every spin takes it
/// from them. (It costs shared memory: about 50 MB per run, most of it never touched.)
pub const BUFFER: usize = 2048;
/// How long a publisher waits for its subscribers to connect.
pub const CONNECT_TIMEOUT: Duration = Duration::from_secs(30);

/// Full service name of a topic under a run id ([`BusName::reliable`]).
pub fn service_name(run: &str, topic: &str) -> String {
    BusName::reliable(run, topic).to_string()
}

/// The event the ship-motion node signals after each sample in real-time mode.
pub const SHIP_PACED: &str = "ship/motion/sent";

/// The event service on which a paced ship-motion node signals each sample it has sent
/// ([`SHIP_PACED`]), so that the trailer node can sleep until the sample is there instead of
/// polling: in real-time mode it waits about a step for each sample.
pub fn ship_event<S: Service>(
    node: &Node<S>,
    run: &str,
) -> Result<iceoryx2::service::port_factory::event::PortFactory<S>> {
    let n = service_name(run, SHIP_PACED);
    node.service_builder(&name(&n)?)
        .event()
        .open_or_create()
        .map_err(|e| anyhow!("service {n}: {}", crate::bus_error::describe(&e)))
}

/// Live (lossy) copy of a topic ([`BusName::live`]).
pub fn live_name(run: &str, topic: &str) -> String {
    BusName::live(run, topic).to_string()
}

fn name(s: &str) -> Result<ServiceName> {
    s.try_into().map_err(|e| anyhow!("service name `{s}`: {}", crate::bus_error::describe(&e)))
}

/// Reliable subscribers of `ship/motion` in a run: the trailer-dynamics node and the recorder.
pub const SHIP_SUBSCRIBERS: usize = 2;
/// Reliable subscribers of each trailer output in a run: the recorder.
pub const TRAILER_SUBSCRIBERS: usize = 1;

/// Open (or create) a reliable service that admits exactly one publisher and `subscribers`
/// subscribers: a run's reliable ports are its own nodes' only, so a process the run did not
/// start cannot add a publisher (and feed the trailer foreign samples) or a subscriber that
/// never reads (and stall the run). Monitors use the live copies ([`live`]).
pub fn reliable<S: Service, T: std::fmt::Debug + ZeroCopySend + Channel + 'static>(
    node: &Node<S>,
    run: &str,
    subscribers: usize,
) -> Result<PortFactory<S, T, ()>> {
    let n = service_name(run, T::TOPIC);
    node.service_builder(&name(&n)?)
        .publish_subscribe::<T>()
        .enable_safe_overflow(false)
        .subscriber_max_buffer_size(BUFFER)
        .history_size(0)
        .max_publishers(1)
        .max_subscribers(subscribers.max(1))
        .open_or_create()
        .map_err(|e| anyhow!("service {n}: {}", crate::bus_error::describe(&e)))
}

/// Publishers on the live copies of run `run`'s services (0 if none exists): whether
/// anything, a run or a replay, is publishing under that id. Opens the services that exist,
/// and creates none.
pub fn live_publishers<S: Service>(node: &Node<S>, run: &str) -> usize {
    struct One<'a, S: Service>(&'a Node<S>, &'a str);
    impl<S: Service> ForChannel for One<'_, S> {
        type Output = usize;
        fn run<T: Channel>(&mut self) -> usize {
            let Ok(n) = name(&live_name(self.1, T::TOPIC)) else { return 0 };
            // Asking for one subscriber opens the service whatever its count; `live` makes it.
            live_settings(self.0.service_builder(&n).publish_subscribe::<T>())
                .max_subscribers(1)
                .open()
                .map_or(0, |s| s.dynamic_config().number_of_publishers())
        }
    }
    lashsim_messages::each_channel(&mut One(node, run)).into_iter().sum()
}

/// The settings of every live, lossy service, but its subscriber count: safe overflow, a
/// short buffer, the latest sample for a monitor that joins, and the run's one publisher.
fn live_settings<S: Service, T: std::fmt::Debug + ZeroCopySend + 'static>(
    b: iceoryx2::service::builder::publish_subscribe::Builder<T, (), S>,
) -> iceoryx2::service::builder::publish_subscribe::Builder<T, (), S> {
    b.enable_safe_overflow(true).subscriber_max_buffer_size(16).history_size(1).max_publishers(1)
}

/// Open (or create) a live, lossy service.
pub fn live<S: Service, T: std::fmt::Debug + ZeroCopySend + Channel + 'static>(
    node: &Node<S>,
    run: &str,
) -> Result<PortFactory<S, T, ()>> {
    let n = live_name(run, T::TOPIC);
    live_settings(node.service_builder(&name(&n)?).publish_subscribe::<T>())
        .max_subscribers(32)
        .open_or_create()
        .map_err(|e| anyhow!("service {n}: {}", crate::bus_error::describe(&e)))
}

/// What a reliable publisher does while a subscriber's buffer is full: sleep for
/// [`PAUSE_LONG`] at once, which lets the subscriber take a good part of its [`BUFFER`]
/// (iceoryx2's own wait would yield in a loop and take a core from the very process it waits
/// for); on a stop request, give up so that the node can end.
///
/// A subscriber that takes nothing for [`STALL_TIMEOUT`] has stalled (its process is stopped,
/// or it is a program that subscribed and never reads): the publisher then gives up, naming
/// the service, instead of waiting silently for ever.
fn backoff(service: &str, info: &iceoryx2::port::BackpressureInfo) -> iceoryx2::port::BackpressureAction {
    if stopped() {
        return iceoryx2::port::BackpressureAction::DiscardDataAndFail;
    }
    // `elapsed_time` runs from the first retry of this one delivery: a slow subscriber that
    // takes samples restarts it with every sample; one that takes none lets it grow.
    if info.elapsed_time > STALL_TIMEOUT {
        writeln_err(&format!(
            "{service}: a reliable subscriber has taken nothing for {} s (its process is stopped, or it is a \
             program this run did not start that subscribed and never reads): stopping the run",
            STALL_TIMEOUT.as_secs()
        ));
        request_stop();
        return iceoryx2::port::BackpressureAction::DiscardDataAndFail;
    }
    std::thread::sleep(PAUSE_LONG);
    iceoryx2::port::BackpressureAction::Retry
}

/// How long a reliable publisher waits for a subscriber that takes nothing before it names
/// the stalled service and stops the run. A recorder on a healthy disk takes a buffer's worth
/// ([`BUFFER`] samples) in milliseconds; 10 s is many thousand times that.
pub const STALL_TIMEOUT: Duration = Duration::from_secs(10);

/// A line on stderr. A closed or full stderr (a launcher that has gone) is no reason to
/// stop, and nothing is left to tell then: the line is dropped, never a panic.
pub fn writeln_err(line: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr(), "{line}");
}

/// How long a publisher leaves its connected subscribers to look for samples once (see
/// [`Outlet::wait_for_subscribers`]).
const SUBSCRIBER_GRACE: Duration = Duration::from_millis(20);

/// An [`Outlet`] of any channel, for code that handles every channel alike (replay).
pub trait AnyOutlet<S: Service> {
    /// Publish `m` if it is this outlet's channel's message (else nothing).
    fn send_any(&self, m: &AnyMsg) -> Result<()>;
    /// [`Outlet::wait_for_subscribers_quietly`].
    fn wait_for_subscribers_quietly(&mut self, node: &Node<S>, n: usize, who: &str) -> Result<()>;
    /// [`Outlet::wait_until_drained`].
    fn wait_until_drained(&self, node: &Node<S>);
}

impl<S: Service, T: std::fmt::Debug + ZeroCopySend + Channel + Copy + 'static> AnyOutlet<S> for Outlet<S, T> {
    fn send_any(&self, m: &AnyMsg) -> Result<()> {
        T::from_any(m).map_or(Ok(()), |x| self.send(x))
    }
    fn wait_for_subscribers_quietly(&mut self, node: &Node<S>, n: usize, who: &str) -> Result<()> {
        Outlet::wait_for_subscribers_quietly(self, node, n, who)
    }
    fn wait_until_drained(&self, node: &Node<S>) {
        Outlet::wait_until_drained(self, node)
    }
}

/// A reliable publisher and its live copy.
#[allow(missing_debug_implementations)]
pub struct Outlet<S: Service, T: std::fmt::Debug + ZeroCopySend + Channel + Copy + 'static> {
    service: PortFactory<S, T, ()>,
    reliable: iceoryx2::port::publisher::Publisher<S, T, ()>,
    live: iceoryx2::port::publisher::Publisher<S, T, ()>,
    live_service: PortFactory<S, T, ()>,
    expected: usize,
}

impl<S: Service, T: std::fmt::Debug + ZeroCopySend + Channel + Copy + 'static> Outlet<S, T> {
    /// Create both publishers.
    pub fn new(node: &Node<S>, run: &str, subscribers: usize) -> Result<Self> {
        let service = reliable::<S, T>(node, run, subscribers)?;
        let topic = service_name(run, T::TOPIC);
        let reliable = service
            .publisher_builder()
            .backpressure_strategy(BackpressureStrategy::RetryUntilDelivered)
            .set_backpressure_handler(move |info| backoff(&topic, info))
            .create()
            .map_err(|e| {
                anyhow!(
                    "publisher on {}: {} (another process already publishes there: a run with this id, or a program it did not start)",
                    service_name(run, T::TOPIC),
                    crate::bus_error::describe(&e)
                )
            })?;
        let live_service = live::<S, T>(node, run)?;
        let live = live_service
            .publisher_builder()
            .create()
            .map_err(|e| anyhow!("live publisher: {}", crate::bus_error::describe(&e)))?;
        Ok(Self { service, reliable, live, live_service, expected: 0 })
    }
    /// Wait until `n` reliable subscribers are connected.
    ///
    /// A subscriber's end of a connection exists once it has looked for samples; until then a
    /// full buffer would make iceoryx2 drop a sample rather than block. Subscribers therefore
    /// look at once after they are created ([`connect`]), and the publisher leaves them a
    /// moment to do so; [`Outlet::send`] then checks that every sample reached all of them.
    pub fn wait_for_subscribers(&mut self, node: &Node<S>, n: usize, who: &str) -> Result<()> {
        self.wait_for_subscribers_quietly(node, n, who)?;
        std::thread::sleep(SUBSCRIBER_GRACE);
        Ok(())
    }
    /// [`Outlet::wait_for_subscribers`] without the grace period, for a node that waits on
    /// several outlets and then leaves one grace period for all.
    pub fn wait_for_subscribers_quietly(&mut self, node: &Node<S>, n: usize, who: &str) -> Result<()> {
        let start = Instant::now();
        while self.service.dynamic_config().number_of_subscribers() < n {
            if start.elapsed() > CONNECT_TIMEOUT {
                bail!("{} did not connect to {} within {:?}", who, T::TOPIC, CONNECT_TIMEOUT);
            }
            if !pause(node, Duration::from_millis(1)) {
                bail!("interrupted while waiting for {who}");
            }
        }
        let _ = self.reliable.update_connections();
        self.expected = n;
        Ok(())
    }
    /// Wait until every reliable subscriber has gone (it has read everything it wanted).
    pub fn wait_until_drained(&self, node: &Node<S>) {
        while self.service.dynamic_config().number_of_subscribers() > 0 {
            if !pause(node, Duration::from_millis(1)) {
                return;
            }
        }
    }
    /// Send to both; a sample that does not reach every expected reliable subscriber is an
    /// error, never a silent loss.
    pub fn send(&self, value: &T) -> Result<()> {
        let delivered = self
            .reliable
            .send_copy(*value)
            .map_err(|e| anyhow!("sending {}: {}", T::TOPIC, crate::bus_error::describe(&e)))?;
        if delivered < self.expected {
            bail!(
                "{} step {} reached {delivered} of its {} subscribers: a subscriber has gone",
                T::TOPIC,
                value.step(),
                self.expected
            );
        }
        // A live copy nobody watches is not worth its copy.
        if self.live_service.dynamic_config().number_of_subscribers() > 0 {
            let _ = self.live.send_copy(*value);
        }
        Ok(())
    }
}

/// Establish the subscriber's end of its connections now, so that a publisher that fills its
/// buffer blocks instead of dropping.
pub fn connect<S: Service, T: std::fmt::Debug + ZeroCopySend + 'static>(
    sub: &iceoryx2::port::subscriber::Subscriber<S, T, ()>,
) {
    let _ = sub.has_samples();
}

/// How long the trailer node sleeps between looks for an unpaced ship's next sample, after
/// spinning and yielding a while ([`Arrivals`]). A paced ship signals each sample instead.
pub const PAUSE_SHORT: Duration = Duration::from_micros(50);
/// How long the recorder sleeps between looks, at once: a run's speed is set by the trailer
/// node, which has [`BUFFER`] samples of slack, and a recorder that spins or yields only
/// takes a core from it. Also how long a reliable publisher sleeps while a buffer is full.
pub const PAUSE_LONG: Duration = Duration::from_millis(1);

/// Receive the next sample, waiting (with a termination check) until one arrives, sleeping
/// `idle` between looks. While it waits it calls `keep` so that the caller can keep its other
/// subscribers connected.
pub fn receive<S: Service, T: std::fmt::Debug + ZeroCopySend + 'static>(
    node: &Node<S>,
    sub: &iceoryx2::port::subscriber::Subscriber<S, T, ()>,
    idle: Duration,
    keep: &dyn Fn(),
) -> Result<Option<iceoryx2::sample::Sample<S, T, ()>>> {
    loop {
        if let Some(s) = sub.receive().map_err(|e| anyhow!("receiving: {}", crate::bus_error::describe(&e)))? {
            return Ok(Some(s));
        }
        keep();
        if !pause(node, idle) {
            return Ok(None);
        }
    }
}

/// How the trailer node waits for the ship's next sample.
struct Arrivals<S: Service> {
    /// Hears the ship-motion node's [`SHIP_PACED`] signals.
    listener: iceoryx2::port::listener::Listener<S>,
    /// Whether the ship has signalled a sample yet: then it signals every one.
    paced: bool,
}

impl<S: Service> Arrivals<S> {
    /// The longest a paced wait blocks before it looks at the termination flag again.
    const PACED_WAIT: Duration = Duration::from_millis(20);
    /// Unpaced, looks that spin before the first yield, and looks in all before the first
    /// sleep.
    const SPINS: u32 = 64;
    const LOOKS_BEFORE_SLEEP: u32 = 256;
    /// Unpaced, the yields between two sleeps.
    const YIELDS_BETWEEN_SLEEPS: u32 = 56;

    /// Receive the next sample. A paced ship signals each one, so that the wait blocks until
    /// the signal (a stale one from a sample taken without waiting only costs one more look).
    /// Otherwise spin, yield, then sleep [`PAUSE_SHORT`] at a time on the listener, so that
    /// the first signal ends the sleep and the polling.
    fn receive<T: std::fmt::Debug + ZeroCopySend + 'static>(
        &mut self,
        sub: &iceoryx2::port::subscriber::Subscriber<S, T, ()>,
    ) -> Result<Option<iceoryx2::sample::Sample<S, T, ()>>> {
        let mut spins = 0u32;
        loop {
            if let Some(s) = sub.receive().map_err(|e| anyhow!("receiving: {}", crate::bus_error::describe(&e)))? {
                return Ok(Some(s));
            }
            if stopped() {
                return Ok(None);
            }
            spins += 1;
            if !self.paced && spins < Self::SPINS {
                std::hint::spin_loop();
            } else if !self.paced && spins < Self::LOOKS_BEFORE_SLEEP {
                std::thread::yield_now();
            } else {
                let wait = if self.paced { Self::PACED_WAIT } else { PAUSE_SHORT };
                // An interrupted wait is a wait that ended: the loop looks again.
                if let Ok(n) = self.listener.timed_wait(|_| (), wait) {
                    self.paced |= n > 0;
                }
                if !self.paced {
                    spins = Self::LOOKS_BEFORE_SLEEP - Self::YIELDS_BETWEEN_SLEEPS;
                }
            }
        }
    }
}

/// Wall-clock (CLOCK_MONOTONIC, shared by every process of the machine) instants of each
/// step, written to the file named by `LASHSIM_TIMING_<NODE>` when the node ends: the latency
/// benchmark joins the ship-motion node's publish times with the trailer node's receive
/// times. Off unless the variable is set; it never touches the payloads.
struct Timing {
    path: Option<std::path::PathBuf>,
    marks: Vec<(u64, u64)>,
}

impl Timing {
    fn new(node: &str) -> Self {
        let path = std::env::var_os(format!("LASHSIM_TIMING_{node}")).map(std::path::PathBuf::from);
        Self { marks: Vec::with_capacity(if path.is_some() { 1 << 16 } else { 0 }), path }
    }
    fn mark(&mut self, step: u64) {
        if self.path.is_some() {
            self.marks.push((step, monotonic_ns()));
        }
    }
}

impl Drop for Timing {
    fn drop(&mut self) {
        if let Some(p) = &self.path {
            let text: String = self.marks.iter().map(|(k, t)| format!("{k} {t}\n")).collect();
            let _ = std::fs::write(p, text);
        }
    }
}

/// CPU seconds (user + system) from getrusage: `libc::RUSAGE_THREAD` for the calling thread,
/// `libc::RUSAGE_CHILDREN` for the ended children that were waited for (and theirs). For the
/// benchmarks.
pub fn cpu_seconds(who: libc::c_int) -> f64 {
    #[allow(unsafe_code)]
    // SAFETY: getrusage writes the struct it is given and nothing else.
    let u = unsafe {
        let mut u: libc::rusage = std::mem::zeroed();
        libc::getrusage(who, &mut u);
        u
    };
    let s = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    s(u.ru_utime) + s(u.ru_stime)
}

/// CLOCK_MONOTONIC in ns: one clock for every process on the machine.
pub fn monotonic_ns() -> u64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    #[allow(unsafe_code)]
    // SAFETY: clock_gettime writes the timespec it is given and nothing else.
    unsafe {
        libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts);
    }
    ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64
}

/// Where the ship-motion node's samples come from.
#[derive(Debug)]
pub enum ShipSource {
    /// The scenario's motion, generated step by step.
    Scenario,
    /// Samples recorded earlier (`lashsim replay --resimulate`), one per step from step 0.
    Recorded(Vec<ShipMotionMsg>),
}

/// The ship-motion messages of a recording, checked against the run they are to drive:
/// one per step from step 0, `step` apart.
pub fn recorded_ship_motion(path: &std::path::Path, built: &Built) -> Result<Vec<ShipMotionMsg>> {
    let rec = crate::read::Recording::open(path)?;
    let msgs = ship_samples(&rec, usize::MAX)?;
    for w in &rec.warnings {
        writeln_err(&format!("warning: {}: {w}", path.display()));
    }
    check_ship_samples(path, built, &msgs, msgs.len() as u64)?;
    Ok(msgs)
}

/// [`recorded_ship_motion`]'s checks, before any process starts, without reading the whole
/// file when it has a summary: the count from its statistics, the spacing from its first two
/// samples. (The ship-motion node then reads it whole and checks every sample.)
pub fn check_recorded_ship_motion(path: &std::path::Path, built: &Built) -> Result<()> {
    let rec = crate::read::Recording::open(path)?;
    let count = rec
        .indexed_channels()
        .and_then(|ch| ch.into_iter().find(|c| crate::read::topic_index(&c.topic) == Some(0)).map(|c| c.count));
    match count {
        Some(n) => check_ship_samples(path, built, &ship_samples(&rec, 2)?, n),
        None => recorded_ship_motion(path, built).map(drop),
    }
}

/// Up to `most` of a recording's ship-motion samples, in order.
fn ship_samples(rec: &crate::read::Recording, most: usize) -> Result<Vec<ShipMotionMsg>> {
    let mut msgs = Vec::new();
    let warnings = rec.for_each(0, u64::MAX, |m| {
        if m.index == Some(0) {
            let msg =
                ShipMotionMsg::read_cdr(&m.data).with_context(|| format!("{}: ship motion", rec.path.display()))?;
            msgs.push(msg);
        }
        Ok(if msgs.len() >= most { std::ops::ControlFlow::Break(()) } else { std::ops::ControlFlow::Continue(()) })
    })?;
    for w in &warnings {
        writeln_err(&format!("warning: {}: {w}", rec.path.display()));
    }
    Ok(msgs)
}

/// Samples `msgs` (the first of `count`) can drive `built`: one per step from step 0, the
/// scenario's step apart, at least as many as its run needs.
fn check_ship_samples(path: &std::path::Path, built: &Built, msgs: &[ShipMotionMsg], count: u64) -> Result<()> {
    for (k, m) in msgs.iter().enumerate() {
        if m.step != k as u64 {
            bail!(
                "{}: ship-motion sample {k} has step {}: the recording's samples are not contiguous",
                path.display(),
                m.step
            );
        }
    }
    if let [a, b, ..] = msgs {
        let dt = b.t - a.t;
        if (dt - built.step).abs() > 1e-9 * built.step.max(1.0) {
            bail!(
                "{}: the recorded motion is sampled every {dt} s, but the scenario's solver.step_s is {} s",
                path.display(),
                built.step
            );
        }
    }
    if count < built.steps + 1 {
        bail!(
            "{}: the recording holds {count} ship-motion samples; the scenario's run needs {} (set solver.duration_s to at most {} s)",
            path.display(),
            built.steps + 1,
            count.saturating_sub(1) as f64 * built.step
        );
    }
    Ok(())
}

/// The ship-motion node: publish every sample of the scenario's motion (or the recorded
/// one), paced by the wall clock when `realtime` is given (a factor: 2 runs twice as fast
/// as real time).
pub fn ship_motion_node<S: Service>(
    node: &Node<S>,
    run: &str,
    built: &Built,
    realtime: Option<f64>,
    subscribers: usize,
    source: ShipSource,
) -> Result<()> {
    let mut out = Outlet::<S, ShipMotionMsg>::new(node, run, subscribers)?;
    // Paced, the trailer node waits about a step for each sample: tell it when one is there.
    // (At full speed the trailer seldom waits, and a signal per sample would cost a syscall.)
    let paced = match realtime {
        Some(_) => {
            let event = ship_event(node, run)?;
            Some(
                event
                    .notifier_builder()
                    .create()
                    .map_err(|e| anyhow!("notifier on {SHIP_PACED}: {}", crate::bus_error::describe(&e)))?,
            )
        }
        None => None,
    };
    out.wait_for_subscribers(node, subscribers, "the trailer-dynamics node and the recorder")?;
    check_peers(&out.service, ShipMotionMsg::TOPIC)?;
    let mut motion = match source {
        ShipSource::Scenario => Some(built.motion.generator(built.step)?),
        ShipSource::Recorded(_) => None,
    };
    let recorded = match source {
        ShipSource::Recorded(r) => r,
        ShipSource::Scenario => Vec::new(),
    };
    let mut timing = Timing::new("SHIP");
    let start = Instant::now();
    for k in 0..=built.steps {
        if let Some(f) = realtime {
            let due = Duration::from_secs_f64(k as f64 * built.step / f);
            if let Some(wait) = due.checked_sub(start.elapsed()) {
                std::thread::sleep(wait);
            }
        }
        let msg = match motion.as_mut() {
            Some(g) => ShipMotionMsg::new(k, &g.sample(k)?),
            None => recorded[k as usize],
        };
        timing.mark(k);
        out.send(&msg)?;
        if let Some(n) = &paced {
            n.notify().map_err(|e| anyhow!("signalling {SHIP_PACED}: {}", crate::bus_error::describe(&e)))?;
        }
        if stopped() {
            bail!("interrupted at step {k}");
        }
    }
    out.wait_until_drained(node);
    Ok(())
}

/// One step's outputs of the trailer node.
type TrailerStep = (TrailerStateMsg, LashingsMsg, SupportsMsg);

/// Steps the trailer node hands to its publishing thread at most at a time.
const PUBLISH_BATCH: usize = 64;

/// Steps on their way to the publishing thread: `items[..len]`, set in place (the slots are
/// reused, batch after batch, so that a step costs one write of each message).
#[derive(Debug)]
struct StepBatch {
    items: Vec<TrailerStep>,
    len: usize,
}

/// The trailer node's publishers, on a thread of their own: iceoryx2's per-sample work
/// (loaning, delivering, reclaiming returned samples) costs a third as much as the dynamics,
/// and here it runs beside them instead of after each step. Batches go over a bounded
/// channel, so a full buffer downstream stops the dynamics: backpressure, never loss.
///
/// A batch goes when it is full, or at once when the dynamics would wait for the ship (in
/// real-time mode, every step), so that subscribers see each step as soon as it is computed.
struct Publishing {
    batch: Option<StepBatch>,
    thread: crate::handoff::Handoff<StepBatch, ()>,
}

impl Publishing {
    /// Start the thread: it makes its own iceoryx2 node (`<node>-publish`) and the three
    /// outlets (this returns once they exist), then waits for `subscribers` reliable
    /// subscribers on each before it sends.
    fn start<S: Service>(node: &Node<S>, run: &str, subscribers: usize, first: &TrailerStep) -> Result<Self> {
        let label = format!("{}-publish", node.name().as_str());
        let run = run.to_string();
        let (ready_tx, ready) = std::sync::mpsc::sync_channel::<()>(1);
        let thread = crate::handoff::Handoff::<StepBatch, ()>::spawn("publish", 4, move |batches, give_back| {
            let node = make_node::<S>(&label)?;
            let mut state = Outlet::<S, TrailerStateMsg>::new(&node, &run, subscribers)?;
            let mut lashings = Outlet::<S, LashingsMsg>::new(&node, &run, subscribers)?;
            let mut supports = Outlet::<S, SupportsMsg>::new(&node, &run, subscribers)?;
            // The publishers exist (a run with this id is not live): the dynamics can
            // subscribe to the ship while this waits for the recorder. Their first steps wait
            // in the channel.
            let _ = ready_tx.send(());
            state.wait_for_subscribers_quietly(&node, subscribers, "the recorder")?;
            lashings.wait_for_subscribers_quietly(&node, subscribers, "the recorder")?;
            supports.wait_for_subscribers_quietly(&node, subscribers, "the recorder")?;
            check_peers(&state.service, TrailerStateMsg::TOPIC)?;
            check_peers(&lashings.service, LashingsMsg::TOPIC)?;
            check_peers(&supports.service, SupportsMsg::TOPIC)?;
            std::thread::sleep(SUBSCRIBER_GRACE);
            for b in batches {
                for (st, la, su) in &b.items[..b.len] {
                    state.send(st)?;
                    lashings.send(la)?;
                    supports.send(su)?;
                }
                let _ = give_back.try_send(b);
            }
            state.wait_until_drained(&node);
            lashings.wait_until_drained(&node);
            supports.wait_until_drained(&node);
            Ok(())
        })?;
        if ready.recv().is_err() {
            // The thread ended before its publishers existed: its error says why.
            thread.finish()?;
            bail!("the publishing thread stopped before its publishers existed");
        }
        Ok(Self { batch: Some(StepBatch { items: vec![*first; PUBLISH_BATCH], len: 0 }), thread })
    }

    /// The next step's slot.
    fn slot(&mut self) -> &mut TrailerStep {
        let b = self.batch.as_mut().expect("a batch between sends");
        &mut b.items[b.len]
    }

    /// The slot from [`Publishing::slot`] is set: queue it, and send the batch if it is full.
    fn commit(&mut self) -> Result<()> {
        let b = self.batch.as_mut().expect("a batch between sends");
        b.len += 1;
        if b.len == PUBLISH_BATCH { self.flush() } else { Ok(()) }
    }

    /// Send what is queued.
    fn flush(&mut self) -> Result<()> {
        if self.batch.as_ref().is_none_or(|b| b.len == 0) {
            return Ok(());
        }
        let b = self.batch.take().expect("a batch between sends");
        let next = match self.thread.recycled() {
            Some(mut e) => {
                e.len = 0;
                e
            }
            None => StepBatch { items: b.items.clone(), len: 0 },
        };
        self.batch = Some(next);
        self.thread.send(b)
    }

    /// Send what is queued, and wait until the subscribers have taken everything.
    fn finish(mut self) -> Result<()> {
        self.flush()?;
        self.thread.finish()
    }
}

/// The trailer-dynamics node: integrate the trailer between consecutive ship samples and
/// publish its state, lashings and supports every step (see [`Publishing`]).
pub fn trailer_node<S: Service>(
    node: &Node<S>,
    run: &str,
    scenario_name: &str,
    built: &Built,
    subscribers: usize,
) -> Result<()> {
    let description = Description::publish(
        node,
        run,
        &RunDescriptionMsg::new(run, scenario_name, env!("CARGO_PKG_VERSION"), built.step, &built.model),
    )?;
    let mut sim = Simulator::new(built.model.clone());
    let mut out = Outputs::new(&built.model);
    let first = (TrailerStateMsg::new(0, sim.state()), LashingsMsg::new(0, &out), SupportsMsg::new(0, &out));
    let mut publishing = Publishing::start(node, run, subscribers, &first)?;
    // Subscribe to the ship's motion only now, and poll at once: the ship-motion node waits
    // for this subscription, so nothing queues for a subscriber that is not yet connected.
    let ship = reliable::<S, ShipMotionMsg>(node, run, SHIP_SUBSCRIBERS)?;
    let sub = ship
        .subscriber_builder()
        .buffer_size(BUFFER)
        .create()
        .map_err(|e| anyhow!("subscribing to ship motion: {}", crate::bus_error::describe(&e)))?;
    connect(&sub);
    let event = ship_event(node, run)?;
    let mut arrivals = Arrivals {
        listener: event
            .listener_builder()
            .create()
            .map_err(|e| anyhow!("listener on {SHIP_PACED}: {}", crate::bus_error::describe(&e)))?,
        paced: false,
    };
    let mut prev: Option<ShipMotionMsg> = None;
    let mut timing = Timing::new("TRAILER");
    for k in 0..=built.steps {
        let m = match sub.receive().map_err(|e| anyhow!("receiving: {}", crate::bus_error::describe(&e)))? {
            Some(m) => m,
            None => {
                // About to wait for the ship: let the subscribers have what is computed.
                publishing.flush()?;
                let Some(m) = arrivals.receive(&sub)? else { bail!("interrupted at step {k}") };
                m
            }
        };
        timing.mark(k);
        if k == 0 {
            // Before any sample is used: the one publisher must be this run's ship node.
            check_peers(&ship, ShipMotionMsg::TOPIC)?;
        }
        check_ship_sample(&m, k, built.step)?;
        let m = *m;
        let next = m.motion();
        if let Some(p) = prev {
            sim.advance(&p.motion(), &next, built.substeps)?;
        }
        sim.outputs(&next, &mut out);
        let slot = publishing.slot();
        slot.0.set(k, sim.state());
        slot.1.set(k, &out);
        slot.2.set(k, &out);
        publishing.commit()?;
        if k % DESCRIPTION_EVERY_STEPS == 0 {
            description.serve();
        }
        prev = Some(m);
        if stopped() {
            bail!("interrupted at step {k}");
        }
    }
    drop(sub);
    publishing.finish()
}

/// Steps between two looks for new subscribers of the run description, which then get it.
const DESCRIPTION_EVERY_STEPS: u64 = 64;

/// The latched run description `lashsim/<run>/run/description` ([`RunDescriptionMsg`]): one
/// sample, kept as history, which iceoryx2 hands to each subscriber when the publisher next
/// looks at its connections ([`Description::serve`]).
pub struct Description<S: Service> {
    publisher: iceoryx2::port::publisher::Publisher<S, RunDescriptionMsg, ()>,
    _service: PortFactory<S, RunDescriptionMsg, ()>,
}

impl<S: Service> std::fmt::Debug for Description<S> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Description").finish_non_exhaustive()
    }
}

fn description_settings<S: Service>(
    b: iceoryx2::service::builder::publish_subscribe::Builder<RunDescriptionMsg, (), S>,
) -> iceoryx2::service::builder::publish_subscribe::Builder<RunDescriptionMsg, (), S> {
    b.enable_safe_overflow(true).subscriber_max_buffer_size(1).history_size(1).max_publishers(1).max_subscribers(32)
}

impl<S: Service> Description<S> {
    /// Create the service and publish `d` on it.
    pub fn publish(node: &Node<S>, run: &str, d: &RunDescriptionMsg) -> Result<Self> {
        let n = service_name(run, DESCRIPTION_TOPIC);
        let service = description_settings(node.service_builder(&name(&n)?).publish_subscribe::<RunDescriptionMsg>())
            .open_or_create()
            .map_err(|e| anyhow!("service {n}: {}", crate::bus_error::describe(&e)))?;
        let publisher = service
            .publisher_builder()
            .create()
            .map_err(|e| anyhow!("publisher on {n}: {}", crate::bus_error::describe(&e)))?;
        publisher.send_copy(*d).map_err(|e| anyhow!("sending {n}: {}", crate::bus_error::describe(&e)))?;
        Ok(Self { publisher, _service: service })
    }
    /// Hand the description to subscribers that have joined since the last look.
    pub fn serve(&self) {
        let _ = self.publisher.update_connections();
    }
}

/// The description of live run `run`, waiting up to `wait` for it (`None` if none is
/// published: a run of an older lashsim, or a replay of a recording without a scenario).
pub fn read_description<S: Service>(node: &Node<S>, run: &str, wait: Duration) -> Option<RunDescriptionMsg> {
    let n = name(&service_name(run, DESCRIPTION_TOPIC)).ok()?;
    let service =
        description_settings(node.service_builder(&n).publish_subscribe::<RunDescriptionMsg>()).open().ok()?;
    let sub = service.subscriber_builder().create().ok()?;
    let until = Instant::now() + wait;
    loop {
        if let Ok(Some(s)) = sub.receive() {
            return Some(*s);
        }
        if Instant::now() >= until || stopped() {
            return None;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// The recorder node's loop: receive every channel's sample of each step in order and hand
/// them to `write`; `progress` hears every 1000th step. Returns the last step recorded and
/// whether the run completed.
pub fn recorder_node<S: Service>(
    node: &Node<S>,
    run: &str,
    steps: u64,
    mut write: impl FnMut(u64, &ShipMotionMsg, &TrailerStateMsg, &LashingsMsg, &SupportsMsg) -> Result<()>,
    mut progress: impl FnMut(u64),
) -> Result<(Option<u64>, bool)> {
    let s0 = reliable::<S, ShipMotionMsg>(node, run, SHIP_SUBSCRIBERS)?;
    let s1 = reliable::<S, TrailerStateMsg>(node, run, TRAILER_SUBSCRIBERS)?;
    let s2 = reliable::<S, LashingsMsg>(node, run, TRAILER_SUBSCRIBERS)?;
    let s3 = reliable::<S, SupportsMsg>(node, run, TRAILER_SUBSCRIBERS)?;
    let err = |e| anyhow!("subscribing: {}", crate::bus_error::describe(&e));
    let r0 = s0.subscriber_builder().buffer_size(BUFFER).create().map_err(err)?;
    let r1 = s1.subscriber_builder().buffer_size(BUFFER).create().map_err(err)?;
    let r2 = s2.subscriber_builder().buffer_size(BUFFER).create().map_err(err)?;
    let r3 = s3.subscriber_builder().buffer_size(BUFFER).create().map_err(err)?;
    connect(&r0);
    connect(&r1);
    connect(&r2);
    connect(&r3);
    let mut last = None;
    for k in 0..=steps {
        let keep = || {
            connect(&r0);
            connect(&r1);
            connect(&r2);
            connect(&r3);
        };
        let (Some(a), Some(b), Some(c), Some(d)) = (
            receive(node, &r0, PAUSE_LONG, &keep)?,
            receive(node, &r1, PAUSE_LONG, &keep)?,
            receive(node, &r2, PAUSE_LONG, &keep)?,
            receive(node, &r3, PAUSE_LONG, &keep)?,
        ) else {
            return Ok((last, false));
        };
        if k == 0 {
            // Before anything is written: every publisher must be one of this run's nodes.
            check_peers(&s0, ShipMotionMsg::TOPIC)?;
            check_peers(&s1, TrailerStateMsg::TOPIC)?;
            check_peers(&s2, LashingsMsg::TOPIC)?;
            check_peers(&s3, SupportsMsg::TOPIC)?;
        }
        for (name, step) in [
            ("ship/motion", a.step),
            ("trailer/state", b.step),
            ("trailer/lashings", c.step),
            ("trailer/supports", d.step),
        ] {
            if step != k {
                bail!("{name} sample {step} arrived where {k} was due");
            }
        }
        write(k, &a, &b, &c, &d)?;
        last = Some(k);
        if k % 1000 == 0 {
            progress(k);
        }
    }
    Ok((last, true))
}

/// Remove the shared-memory resources of nodes that died without cleaning up (SIGKILL).
/// Returns how many dead nodes were cleaned.
///
/// A process killed while it was dropping its own node leaves a remnant that iceoryx2 0.10
/// cannot clean: the node's details are gone, but the tag of a service that no longer exists
/// is still in the node's directory, so the directory cannot be removed. For such a node
/// (dead, no details) the tags of services that no longer exist are removed, and iceoryx2's
/// cleanup is tried again.
pub fn clean_dead_nodes() -> usize {
    use iceoryx2::node::NodeView as _;
    let mut cleaned = 0;
    let mut remnants = Vec::new();
    let _ = Node::<ipc::Service>::list(Config::global_config(), |state| {
        if let NodeState::<ipc::Service>::Dead(view) = state {
            let id = view.id().value();
            let detailed = view.details().is_some();
            match view.try_remove_stale_resources() {
                Ok(()) => cleaned += 1,
                Err(_) if !detailed => remnants.push(id),
                Err(_) => {}
            }
        }
        CallbackProgression::Continue
    });
    if remnants.is_empty() {
        return cleaned;
    }
    let root = std::path::Path::new(crate::bus_error::BUS_ROOT);
    for id in &remnants {
        let dir = root.join("nodes").join(id.to_string());
        let Ok(entries) = std::fs::read_dir(&dir) else { continue };
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if let Some(hash) = name.strip_suffix(".service_tag")
                && !root.join("services").join(format!("{hash}.service")).exists()
            {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }
    let _ = Node::<ipc::Service>::list(Config::global_config(), |state| {
        if let NodeState::<ipc::Service>::Dead(view) = state
            && remnants.contains(&view.id().value())
            && view.try_remove_stale_resources().is_ok()
        {
            cleaned += 1;
        }
        CallbackProgression::Continue
    });
    cleaned
}

/// Whether a run with this id is live: its ship-motion service has a publisher. (Subscribers
/// waiting for a run, as a replay's are, do not make it live.)
pub fn run_is_live(run: &str) -> Result<bool> {
    let n = service_name(run, ShipMotionMsg::TOPIC);
    let exists = ipc::Service::does_exist(&name(&n)?, Config::global_config(), MessagingPattern::PublishSubscribe)
        .map_err(|e| anyhow!("looking up {n}: {}", crate::bus_error::describe(&e)))?;
    if !exists {
        return Ok(false);
    }
    let node = make_node::<ipc::Service>("lashsim-probe")?;
    Ok(match node.service_builder(&name(&n)?).publish_subscribe::<ShipMotionMsg>().open() {
        Ok(s) => s.dynamic_config().number_of_publishers() > 0,
        // Being created or torn down this moment: count it as live.
        Err(_) => true,
    })
}

/// A run id names services and files: letters, digits, `-` and `_`, at most 64 characters.
/// `launch`, `replay` and the monitors take the same ids.
pub fn check_run_id(run: &str) -> Result<()> {
    if run.is_empty() || run.len() > 64 || !run.chars().all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_') {
        bail!("--run `{run}`: a run id is 1 to 64 letters, digits, '-' and '_'");
    }
    Ok(())
}

/// The range of real-time factors `--realtime` takes: from a thousandth of real time (a step
/// of 0.01 s every 10 s) to ten thousand times it, beyond which pacing means nothing.
pub const REALTIME_RANGE: std::ops::RangeInclusive<f64> = 1e-3..=1e4;

/// Check a `--realtime` factor.
pub fn check_realtime(f: f64) -> Result<()> {
    if !REALTIME_RANGE.contains(&f) {
        bail!(
            "--realtime takes a factor from {} to {} (times real time), got {}",
            REALTIME_RANGE.start(),
            REALTIME_RANGE.end(),
            lashsim_scenario::num(f)
        );
    }
    Ok(())
}

/// The one process that may start a run with a given id: an exclusive lock on
/// `$TMPDIR/lashsim-<uid>/runs/<run>.lock`, taken atomically and held until the process ends
/// (the kernel releases it when the process dies, SIGKILL included), so that of two launches
/// with one id exactly one goes on and the other is refused before it touches anything.
#[derive(Debug)]
pub struct RunLock {
    _file: std::fs::File,
}

impl RunLock {
    /// Take the lock of `run`, or say that the run is live.
    pub fn acquire(run: &str) -> Result<Self> {
        #[allow(unsafe_code)]
        // SAFETY: getuid has no arguments and cannot fail.
        let uid = unsafe { libc::getuid() };
        let dir = std::env::temp_dir().join(format!("lashsim-{uid}")).join("runs");
        // Private to the user, as the user's runs are (0700).
        std::os::unix::fs::DirBuilderExt::mode(std::fs::DirBuilder::new().recursive(true), 0o700)
            .create(&dir)
            .with_context(|| format!("{}: cannot create the run-lock directory", dir.display()))?;
        let path = dir.join(format!("{run}.lock"));
        let file = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .write(true)
            .open(&path)
            .with_context(|| format!("{}: cannot open the run lock", path.display()))?;
        match file.try_lock() {
            Ok(()) => Ok(Self { _file: file }),
            Err(std::fs::TryLockError::WouldBlock) => bail!(
                "a run with id `{run}` is live (another lashsim process holds {}): choose another --run, or stop that run first",
                path.display()
            ),
            Err(std::fs::TryLockError::Error(e)) => bail!("{}: cannot lock: {e}", path.display()),
        }
    }
}

/// Refuse to start run `run` while any of its reliable services exists: once the dead nodes
/// are cleaned and no run with this id is live, a service that exists was made or is held by
/// another process, with settings and ports that are not the run's.
pub fn refuse_foreign_services(run: &str) -> Result<()> {
    for topic in lashsim_messages::TOPICS {
        let n = service_name(run, topic);
        let exists = ipc::Service::does_exist(&name(&n)?, Config::global_config(), MessagingPattern::PublishSubscribe)
            .map_err(|e| anyhow!("looking up {n}: {}", crate::bus_error::describe(&e)))?;
        if exists {
            bail!(
                "service {n} already exists, made or held by a process this launch did not start; \
                 stop that process or choose another --run"
            );
        }
    }
    Ok(())
}

/// Create an iceoryx2 node with a name.
pub fn make_node<S: Service>(label: &str) -> Result<Node<S>> {
    // iceoryx2 warns that it runs on its default configuration; lashsim means to.
    set_log_level_from_env_or(LogLevel::Error);
    let n: NodeName =
        label.try_into().map_err(|e| anyhow!("node name `{label}`: {}", crate::bus_error::describe(&e)))?;
    NodeBuilder::new()
        .name(&n)
        .signal_handling_mode(SignalHandlingMode::Disabled)
        .create::<S>()
        .map_err(|e| anyhow!("creating the iceoryx2 node: {}", crate::bus_error::describe(&e)))
}
