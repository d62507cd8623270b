//! A run's services: their names, their quality of service (reliable, live and lossy,
//! latched), the publishers that feed both copies of a channel ([`Outlet`]), and how a
//! subscriber waits for samples ([`receive`], [`Arrivals`]).

use std::time::{Duration, Instant};

use anyhow::{Result, anyhow, bail};
use iceoryx2::port::update_connections::UpdateConnections as _;
use iceoryx2::prelude::*;
use iceoryx2::service::port_factory::PortFactory as _;
use iceoryx2::service::port_factory::publish_subscribe::PortFactory;
use lashsim_messages::{AnyMsg, BusName, Channel, DESCRIPTION_TOPIC, ForChannel, RunDescriptionMsg, Topic};

use crate::{pause, request_stop, stopped, writeln_err};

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
        .map_err(|e| anyhow!("service {n}: {}", crate::error::describe(&e)))
}

/// Live (lossy) copy of a topic ([`BusName::live`]).
pub fn live_name(run: &str, topic: &str) -> String {
    BusName::live(run, topic).to_string()
}

pub(crate) fn name(s: &str) -> Result<ServiceName> {
    s.try_into().map_err(|e| anyhow!("service name `{s}`: {}", crate::error::describe(&e)))
}

/// What a service of run `run` must carry to be the run's: its nonce ([`crate::run_nonce`]) as
/// the attribute [`crate::NONCE_ATTRIBUTE`]. A service made with it carries it; one opened
/// without it (made by a process that did not know the run's nonce) is refused. Nothing is
/// required where no run with this id has taken its lock here (no nonce).
pub fn run_attributes(run: &str) -> Result<iceoryx2::service::attribute::AttributeVerifier> {
    use iceoryx2::service::attribute::{AttributeKey, AttributeValue, AttributeVerifier};
    let v = AttributeVerifier::new();
    let Some(nonce) = crate::run_nonce(run) else { return Ok(v) };
    let key = AttributeKey::new(crate::NONCE_ATTRIBUTE.as_bytes()).map_err(|e| anyhow!("attribute key: {e:?}"))?;
    let value = AttributeValue::new(nonce.as_bytes()).map_err(|e| anyhow!("attribute value: {e:?}"))?;
    v.require(&key, &value).map_err(|e| anyhow!("attribute: {e:?}"))
}

/// `service`, if it admits one publisher as every service of a run does: a service that admits
/// more was made by a process this run did not start.
fn one_publisher<S: Service, T: std::fmt::Debug + IceoryxSend + ?Sized>(
    n: &str,
    service: PortFactory<S, T, ()>,
) -> Result<PortFactory<S, T, ()>> {
    let p = service.static_config().max_publishers();
    if p != 1 {
        bail!(
            "service {n} admits {p} publishers, where the run's admit one: it was made by a process this run did not \
             start; stop that process or choose another --run"
        );
    }
    Ok(service)
}

/// Reliable subscribers of `ship/motion` in a run: the trailer-dynamics node and the recorder.
pub const SHIP_SUBSCRIBERS: usize = 2;
/// Reliable subscribers of each trailer output in a run: the recorder.
pub const TRAILER_SUBSCRIBERS: usize = 1;

/// Open (or create) a reliable service that admits exactly one publisher and `subscribers`
/// subscribers: a run's reliable ports are its own nodes' only, so a process the run did not
/// start cannot add a publisher (and feed the trailer foreign samples) or a subscriber that
/// never reads (and stall the run). Monitors use the live copies ([`live`]).
pub fn reliable<S: Service, T: std::fmt::Debug + ZeroCopySend + Topic + 'static>(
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
        // No nonce here: a reliable service's one publisher is the run's node (a foreign one
        // that took it first stops the run, naming the service), and its subscribers are the
        // run's (or, for a replay, consumers the user starts: `replay --subscribers`).
        .open_or_create()
        .map_err(|e| anyhow!("service {n}: {}", crate::error::describe(&e)))
        .and_then(|s| one_publisher(&n, s))
}

/// Publishers on the live copies of run `run`'s services (0 if none exists): whether
/// anything, a run or a replay, is publishing under that id. Opens the services that exist,
/// and creates none.
pub fn live_publishers<S: Service>(node: &Node<S>, run: &str) -> usize {
    struct One<'a, S: Service>(&'a Node<S>, &'a str);
    impl<S: Service> ForChannel for One<'_, S> {
        type Output = usize;
        fn run<T: Channel>(&mut self) -> usize {
            let full = live_name(self.1, T::TOPIC);
            let Ok(n) = name(&full) else { return 0 };
            let Ok(attributes) = run_attributes(self.1) else { return 0 };
            // Asking for one subscriber opens the service whatever its count; `live` makes it.
            // Only the run's own (its nonce, one publisher) count.
            live_settings(self.0.service_builder(&n).publish_subscribe::<T>())
                .max_subscribers(1)
                .open_with_attributes(&attributes)
                .ok()
                .and_then(|s| one_publisher(&full, s).ok())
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
pub fn live<S: Service, T: std::fmt::Debug + ZeroCopySend + Topic + 'static>(
    node: &Node<S>,
    run: &str,
) -> Result<PortFactory<S, T, ()>> {
    let n = live_name(run, T::TOPIC);
    live_settings(node.service_builder(&name(&n)?).publish_subscribe::<T>())
        .max_subscribers(32)
        .open_or_create_with_attributes(&run_attributes(run)?)
        .map_err(|e| anyhow!("service {n}: {}", crate::error::describe(&e)))
        .and_then(|s| one_publisher(&n, s))
}

/// [`open_live`], waiting up to `wait` for the run to make the service (a channel the run makes
/// later than the one a monitor found it by, or one a link brings from another host), and
/// giving the last refusal if it never does.
pub fn open_live_waiting<S: Service, T: std::fmt::Debug + ZeroCopySend + Topic + 'static>(
    node: &Node<S>,
    run: &str,
    wait: Duration,
) -> Result<PortFactory<S, T, ()>> {
    let until = Instant::now() + wait;
    loop {
        match open_live(node, run) {
            Ok(s) => return Ok(s),
            Err(e) if Instant::now() >= until || stopped() => return Err(e),
            Err(_) => std::thread::sleep(Duration::from_millis(20)),
        }
    }
}

/// Open a live copy a run has made, for a monitor: never creates one, and refuses one that is
/// not the run's (no nonce of a run that has started here, or another nonce, or more than one
/// publisher). In the process that holds the run's lock (a launch's or a replay's own
/// Foxglove server) it is [`live`].
pub fn open_live<S: Service, T: std::fmt::Debug + ZeroCopySend + Topic + 'static>(
    node: &Node<S>,
    run: &str,
) -> Result<PortFactory<S, T, ()>> {
    if crate::holds_own_lock(run) {
        return live(node, run);
    }
    let n = live_name(run, T::TOPIC);
    if crate::run_nonce(run).is_none() || !crate::run_holds_lock(run) {
        bail!("service {n}: no run `{run}` is live in this domain (no process holds its run lock): not the run's");
    }
    live_settings(node.service_builder(&name(&n)?).publish_subscribe::<T>())
        .max_subscribers(1)
        .open_with_attributes(&run_attributes(run)?)
        .map_err(|e| anyhow!("service {n}: {} (not this run's, or gone)", crate::error::describe(&e)))
        .and_then(|s| one_publisher(&n, s))
}

/// What a reliable publisher does while a subscriber's buffer is full: sleep for
/// [`PAUSE_LONG`] at once, which lets the subscriber take a good part of its [`BUFFER`]
/// (iceoryx2's own wait would yield in a loop and take a core from the very process it waits
/// for); on a stop request, give up so that the node can end.
///
/// A subscriber that takes nothing for [`stall_timeout`] has stalled (its process is stopped,
/// or it is a program that subscribed and never reads): the publisher then gives up, naming
/// the service, instead of waiting silently for ever.
fn backoff(service: &str, info: &iceoryx2::port::BackpressureInfo) -> iceoryx2::port::BackpressureAction {
    if stopped() {
        return iceoryx2::port::BackpressureAction::DiscardDataAndFail;
    }
    // `elapsed_time` runs from the first retry of this one delivery: a slow subscriber that
    // takes samples restarts it with every sample; one that takes none lets it grow.
    let timeout = stall_timeout();
    if info.elapsed_time > timeout {
        writeln_err(&format!(
            "{service}: a reliable subscriber has taken nothing for {} s (its process is stopped, or it is a \
             program this run did not start that subscribed and never reads): stopping the run",
            timeout.as_secs_f64()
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

/// The stall timeout in force: [`STALL_TIMEOUT`], or for tests the seconds in
/// `LASHSIM_STALL_TIMEOUT_S` (0.1 to 3600; the nodes of a run inherit it from `launch`), so
/// that the test of a stalled subscriber lasts as long as its action rather than 10 s. A value
/// outside that range, or not a number, is ignored with a warning.
pub fn stall_timeout() -> Duration {
    static IN_FORCE: std::sync::OnceLock<Duration> = std::sync::OnceLock::new();
    *IN_FORCE.get_or_init(|| {
        let Ok(v) = std::env::var("LASHSIM_STALL_TIMEOUT_S") else { return STALL_TIMEOUT };
        match v.parse::<f64>() {
            Ok(s) if (0.1..=3600.0).contains(&s) => Duration::from_secs_f64(s),
            _ => {
                writeln_err(&format!(
                    "LASHSIM_STALL_TIMEOUT_S={v:?} is not a number of seconds from 0.1 to 3600: the stall timeout stays {} s",
                    STALL_TIMEOUT.as_secs()
                ));
                STALL_TIMEOUT
            }
        }
    })
}

/// How long a publisher leaves its connected subscribers to look for samples once (see
/// [`Outlet::wait_for_subscribers`]).
pub const SUBSCRIBER_GRACE: Duration = Duration::from_millis(20);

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
pub struct Outlet<S: Service, T: std::fmt::Debug + ZeroCopySend + Topic + Copy + 'static> {
    /// The reliable service.
    pub service: PortFactory<S, T, ()>,
    reliable: iceoryx2::port::publisher::Publisher<S, T, ()>,
    live: iceoryx2::port::publisher::Publisher<S, T, ()>,
    live_service: PortFactory<S, T, ()>,
    expected: usize,
}

impl<S: Service, T: std::fmt::Debug + ZeroCopySend + Topic + Copy + 'static> Outlet<S, T> {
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
                    crate::error::describe(&e)
                )
            })?;
        let live_service = live::<S, T>(node, run)?;
        let live = live_service
            .publisher_builder()
            .create()
            .map_err(|e| anyhow!("live publisher: {}", crate::error::describe(&e)))?;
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
            .map_err(|e| anyhow!("sending {}: {}", T::TOPIC, crate::error::describe(&e)))?;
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
        if let Some(s) = sub.receive().map_err(|e| anyhow!("receiving: {}", crate::error::describe(&e)))? {
            return Ok(Some(s));
        }
        keep();
        if !pause(node, idle) {
            return Ok(None);
        }
    }
}

/// How the trailer node waits for the ship's next sample.
#[allow(missing_debug_implementations)] // iceoryx2's listener has no Debug.
pub struct Arrivals<S: Service> {
    /// Hears the ship-motion node's [`SHIP_PACED`] signals.
    pub listener: iceoryx2::port::listener::Listener<S>,
    /// Whether the ship has signalled a sample yet: then it signals every one.
    pub paced: bool,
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
    pub fn receive<T: std::fmt::Debug + ZeroCopySend + 'static>(
        &mut self,
        sub: &iceoryx2::port::subscriber::Subscriber<S, T, ()>,
    ) -> Result<Option<iceoryx2::sample::Sample<S, T, ()>>> {
        let mut spins = 0u32;
        loop {
            if let Some(s) = sub.receive().map_err(|e| anyhow!("receiving: {}", crate::error::describe(&e)))? {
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

/// The settings of a latched service (the run description, the run's scenario): one sample,
/// kept as history for each subscriber that joins, one publisher.
fn latched_settings<S: Service, T: std::fmt::Debug + IceoryxSend + ?Sized>(
    b: iceoryx2::service::builder::publish_subscribe::Builder<T, (), S>,
) -> iceoryx2::service::builder::publish_subscribe::Builder<T, (), S> {
    b.enable_safe_overflow(true).subscriber_max_buffer_size(1).history_size(1).max_publishers(1).max_subscribers(32)
}

/// `take()` until it gives a value, looking every 5 ms for up to `wait` (less if a stop is
/// requested): how a reader waits for a latched sample.
fn wait_for<R>(wait: Duration, mut take: impl FnMut() -> Option<R>) -> Option<R> {
    let until = Instant::now() + wait;
    loop {
        if let Some(r) = take() {
            return Some(r);
        }
        if Instant::now() >= until || stopped() {
            return None;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

impl<S: Service> Description<S> {
    /// Create the service and publish `d` on it.
    pub fn publish(node: &Node<S>, run: &str, d: &RunDescriptionMsg) -> Result<Self> {
        let n = service_name(run, DESCRIPTION_TOPIC);
        let service = latched_settings(node.service_builder(&name(&n)?).publish_subscribe::<RunDescriptionMsg>())
            .open_or_create_with_attributes(&run_attributes(run)?)
            .map_err(|e| anyhow!("service {n}: {}", crate::error::describe(&e)))
            .and_then(|s| one_publisher(&n, s))?;
        let publisher = service
            .publisher_builder()
            .create()
            .map_err(|e| anyhow!("publisher on {n}: {}", crate::error::describe(&e)))?;
        publisher.send_copy(*d).map_err(|e| anyhow!("sending {n}: {}", crate::error::describe(&e)))?;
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
    let until = Instant::now() + wait;
    // The service may not be there yet: a run starting, or one whose description a link is
    // bringing from another host.
    let service = wait_for(wait, || {
        let attributes = run_attributes(run).ok()?;
        latched_settings(node.service_builder(&n).publish_subscribe::<RunDescriptionMsg>())
            .open_with_attributes(&attributes)
            .ok()
            .and_then(|s| one_publisher(n.as_str(), s).ok())
    })?;
    let sub = service.subscriber_builder().create().ok()?;
    wait_for(until.saturating_duration_since(Instant::now()), || sub.receive().ok().flatten().map(|s| *s))
}

/// The topic of the run's scenario, as resolved, under the run.
pub const SCENARIO_TOPIC: &str = "run/scenario";

/// The latched scenario `lashsim/<run>/run/scenario`: the run as its nodes resolved it
/// ([`crate::node::ResolvedRun`], JSON, UTF-8), so that a monitor can build the run's trailer
/// model (the Foxglove server draws its scene with it) without the scenario file. Served like
/// [`Description`].
pub struct ScenarioText<S: Service> {
    publisher: iceoryx2::port::publisher::Publisher<S, [u8], ()>,
    _service: PortFactory<S, [u8], ()>,
}

impl<S: Service> std::fmt::Debug for ScenarioText<S> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ScenarioText").finish_non_exhaustive()
    }
}

impl<S: Service> ScenarioText<S> {
    /// Create the service and publish `resolved` on it.
    pub fn publish(node: &Node<S>, run: &str, resolved: &crate::node::ResolvedRun) -> Result<Self> {
        let n = service_name(run, SCENARIO_TOPIC);
        let service = latched_settings(node.service_builder(&name(&n)?).publish_subscribe::<[u8]>())
            .open_or_create_with_attributes(&run_attributes(run)?)
            .map_err(|e| anyhow!("service {n}: {}", crate::error::describe(&e)))
            .and_then(|s| one_publisher(&n, s))?;
        let json = resolved.to_json();
        let publisher = service
            .publisher_builder()
            .initial_max_slice_len(json.len().max(1))
            .create()
            .map_err(|e| anyhow!("publisher on {n}: {}", crate::error::describe(&e)))?;
        let sample = publisher
            .loan_slice_uninit(json.len())
            .map_err(|e| anyhow!("sending {n}: {}", crate::error::describe(&e)))?;
        sample
            .write_from_slice(json.as_bytes())
            .send()
            .map_err(|e| anyhow!("sending {n}: {}", crate::error::describe(&e)))?;
        Ok(Self { publisher, _service: service })
    }
    /// Hand the scenario to subscribers that have joined since the last look.
    pub fn serve(&self) {
        let _ = self.publisher.update_connections();
    }
}

/// The scenario of live run `run`, as its nodes resolved it, waiting up to `wait` for it
/// (`None` if none is published, or it does not parse).
pub fn read_scenario<S: Service>(node: &Node<S>, run: &str, wait: Duration) -> Option<crate::node::ResolvedRun> {
    let n = name(&service_name(run, SCENARIO_TOPIC)).ok()?;
    let until = Instant::now() + wait;
    let service = wait_for(wait, || {
        let attributes = run_attributes(run).ok()?;
        latched_settings(node.service_builder(&n).publish_subscribe::<[u8]>())
            .open_with_attributes(&attributes)
            .ok()
            .and_then(|s| one_publisher(n.as_str(), s).ok())
    })?;
    let sub = service.subscriber_builder().create().ok()?;
    let sample = wait_for(until.saturating_duration_since(Instant::now()), || sub.receive().ok().flatten())?;
    serde_json::from_slice(sample.payload()).ok()
}
