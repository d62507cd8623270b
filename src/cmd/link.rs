//! `lashsim link`: a run's services across two shared-memory domains (two hosts) over zenoh.
//!
//! # Why not iceoryx2's own link
//! iceoryx2 0.10's `iceoryx2-link` with its zenoh carrier was built and tried first
//! (`tools/upstream-link-probe`, docs/cluster.md). It cannot carry a run's reliable services:
//! - the mirror of a service is created with the importing domain's *default* settings, so
//!   the ship-motion mirror had a buffer of 2 with safe overflow on, and a subscriber asking
//!   for the run's buffer of 2048 without overflow was refused
//!   (`DoesNotSupportRequestedMinBufferSize`);
//! - its zenoh inbox holds 64 frames and drops the rest ("An arrival was dropped, the inbox is
//!   full"): of 20 000 samples sent at full speed, 435 arrived;
//! - its ports count as the run's subscribers and publishers: the publisher's wait for its
//!   subscribers ends at the link's own subscriber, before the remote nodes exist, and a run's
//!   one-publisher services refuse the link's publisher (`OpenError::Ports`).
//!
//! # What this link does
//! One zenoh session, on the endpoints given (no multicast scouting, no gossip). Per channel,
//! the side whose node produces it *exports* and the side whose nodes consume it *imports*:
//! - **Reliable channels** (`ship/motion`, `trailer/*`): the same CDR payloads as the
//!   recording on key `lashsim/<run>/<topic>`, encoding `application/cdr;<schema>`, each with
//!   its sequence number (attachment, 8 bytes little-endian). The importer publishes into its
//!   domain with the run's reliable settings and backpressure, and grants the exporter credit;
//!   the exporter takes no more from its domain than [`WINDOW`] samples ahead of the credit,
//!   so that a slow consumer slows the producer on the other host and no sample is ever
//!   dropped. A gap in the sequence is an error, never a silent loss.
//! - **Start and end**: the importer declares itself ready (a liveliness token) once its
//!   domain's consumers are connected; only then does the exporter subscribe, so that the
//!   producer's wait for its subscribers waits for the remote nodes. When the importer's
//!   consumers have all gone, it says so, and the exporter leaves too: the producer's wait for
//!   delivery ends when the other host has read everything.
//! - **Live copies** (`lashsim/<run>/live/<topic>`), lossy: forwarded only while a zenoh
//!   subscriber matches, and subscribed on the other side only while a monitor watches.
//! - **The run's description and scenario** (latched): served as zenoh queryables, and
//!   published latched in the importing domain.
//! - **Death**: each side holds a liveliness token; the other end's going before its channels
//!   are done is an error that names the channel and the last sequence number.
//! - **Authentication** ([`lashsim::link_auth`]): with `--secret`, zenoh refuses a peer without
//!   the password derived from it, and every message the link acts on carries an HMAC tag
//!   under it; without, the session talks to the loopback interface only.

use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use anyhow::{Context as _, Result, anyhow, bail};
use iceoryx2::prelude::*;
use lashsim_bus::{Outlet, SHIP_PACED, connect, live, reliable, ship_event, stopped, writeln_err};
use lashsim_messages::{BusName, Channel, ForChannel, Message, RunDescriptionMsg, ShipMotionMsg, Topic};
use zenoh::Wait as _;

use lashsim::link_auth::{self, Auth, TAG};

/// Samples an exporter sends ahead of the importer's credit. 1024 samples of ship motion are
/// about 12 ms of a full-speed run; the credit comes back in tens of µs on loopback.
pub const WINDOW: u64 = 1024;
/// The importer grants credit every this many samples (and whenever it has caught up).
const CREDIT_EVERY: u64 = 128;

/// The nodes of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, clap::ValueEnum)]
pub enum NodeKind {
    /// The ship-motion node.
    Ship,
    /// The trailer-dynamics node.
    Trailer,
    /// The recorder.
    Recorder,
}

impl NodeKind {
    /// Every node, in launch order's reverse (producers last).
    pub const ALL: [NodeKind; 3] = [NodeKind::Recorder, NodeKind::Trailer, NodeKind::Ship];
}

/// Arguments of `lashsim link`.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct Args {
    /// The run whose services to link.
    #[arg(long)]
    pub run: String,
    /// The run's nodes in this domain (comma-separated: ship, trailer, recorder); none for a
    /// domain of monitors only. Channels these produce are exported, channels they consume
    /// imported.
    #[arg(long, value_delimiter = ',', value_name = "NODES")]
    pub here: Vec<NodeKind>,
    #[command(flatten)]
    pub zenoh: ZenohArgs,
}

/// Where a link's zenoh session listens and connects.
#[derive(Debug, Clone, Default, clap::Args)]
pub struct ZenohArgs {
    /// A zenoh endpoint to listen on, e.g. `tcp/192.168.1.10:7447` (repeatable).
    #[arg(long = "listen", value_name = "ENDPOINT")]
    pub listen: Vec<String>,
    /// A zenoh endpoint to connect to, e.g. `tcp/192.168.1.10:7447` (repeatable).
    #[arg(long = "connect", value_name = "ENDPOINT")]
    pub connect: Vec<String>,
    /// A zenoh configuration file (JSON5). Without it: peer mode, no multicast scouting, no
    /// gossip, and only the endpoints given, so that nothing goes to any other address.
    #[arg(long, value_name = "FILE")]
    pub zenoh_config: Option<PathBuf>,
    /// The run's secret, shared by both sides: a file readable by its user alone (`lashsim
    /// link-secret FILE` makes one). Peers authenticate with it before any message is read,
    /// and every message the link acts on carries a tag made with it. Without it the link
    /// talks to the loopback interface only.
    #[arg(long, value_name = "FILE")]
    pub secret: Option<PathBuf>,
}

/// A link's zenoh configuration and the key of its messages' tags.
pub struct Linked {
    /// The session's configuration.
    pub config: zenoh::Config,
    /// The key of every tag.
    pub auth: Auth,
    /// zenoh's user/password dictionary, which it reads as the session opens: removed with this.
    _dictionary: Option<Dictionary>,
}

/// A file that is removed when this is dropped.
struct Dictionary(PathBuf);
impl Drop for Dictionary {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

impl ZenohArgs {
    /// Whether any of it was given.
    pub fn given(&self) -> bool {
        !self.listen.is_empty() || !self.connect.is_empty() || self.zenoh_config.is_some()
    }
    /// The arguments, as `lashsim link` takes them.
    pub fn to_args(&self) -> Vec<String> {
        let mut a = Vec::new();
        for l in &self.listen {
            a.extend(["--listen".to_string(), l.clone()]);
        }
        for c in &self.connect {
            a.extend(["--connect".to_string(), c.clone()]);
        }
        if let Some(f) = &self.zenoh_config {
            a.extend(["--zenoh-config".to_string(), f.display().to_string()]);
        }
        if let Some(f) = &self.secret {
            a.extend(["--secret".to_string(), f.display().to_string()]);
        }
        a
    }
    /// The session's configuration: the file's, or lashsim's (peer, no scouting, no gossip,
    /// no listening but where asked), with the endpoints given.
    pub fn config(&self) -> Result<Linked> {
        let endpoint = |flag: &str, e: &str| -> Result<String> {
            let ok = e.split_once('/').is_some_and(|(proto, addr)| !proto.is_empty() && !addr.is_empty());
            if !ok || e.parse::<zenoh::config::EndPoint>().is_err() {
                bail!("{flag} `{e}`: not a zenoh endpoint (PROTOCOL/ADDRESS, for example tcp/127.0.0.1:7447)");
            }
            if !e.starts_with("tcp/") {
                bail!("{flag} `{e}`: this build of lashsim links over TCP only (tcp/HOST:PORT)");
            }
            let addr = e["tcp/".len()..].split(['?', '#']).next().unwrap_or("");
            if !addr.rsplit_once(':').is_some_and(|(host, port)| !host.is_empty() && port.parse::<u16>().is_ok()) {
                bail!("{flag} `{e}`: the address is HOST:PORT with a port from 0 to 65535");
            }
            Ok(serde_json::to_string(e).expect("a string serialises"))
        };
        let listen: Vec<String> = self.listen.iter().map(|e| endpoint("--listen", e)).collect::<Result<_>>()?;
        let connect: Vec<String> = self.connect.iter().map(|e| endpoint("--connect", e)).collect::<Result<_>>()?;
        let z = |e: Box<dyn std::error::Error + Send + Sync>| anyhow!("{e}");
        let auth = match &self.secret {
            Some(p) => Auth::from_file(p)?,
            None => Auth::public(),
        };
        let mut c = match &self.zenoh_config {
            Some(p) => {
                let text = lashsim_scenario::bounded::read_text(
                    p,
                    "a zenoh configuration",
                    lashsim_scenario::bounded::CONFIG_LIMIT,
                )
                .map_err(|e| anyhow!("--zenoh-config {e}"))?;
                let mut c = zenoh::Config::from_json5(&text)
                    .map_err(|e| anyhow!("--zenoh-config {}: not a zenoh configuration: {e}", p.display()))?;
                // The peers a file names are its choice, gossip and scouting included; the
                // link's own behaviour on the wire is lashsim's.
                c.insert_json5("transport/unicast/lowlatency", "true").map_err(z)?;
                c.insert_json5("transport/unicast/qos/enabled", "false").map_err(z)?;
                c
            }
            None => {
                if listen.is_empty() && connect.is_empty() {
                    bail!(
                        "a link needs somewhere to meet the other side: give --listen ENDPOINT, --connect ENDPOINT or --zenoh-config FILE"
                    );
                }
                let mut c = zenoh::Config::default();
                c.insert_json5("mode", "\"peer\"").map_err(z)?;
                c.insert_json5("scouting/multicast/enabled", "false").map_err(z)?;
                c.insert_json5("scouting/gossip/enabled", "false").map_err(z)?;
                // A peer listens on every interface by default: only where asked here.
                c.insert_json5("listen/endpoints", "[]").map_err(z)?;
                // Each message on the wire as it comes, no batching and no priority queues:
                // a run sends one small sample a step, and waits for it at real time.
                c.insert_json5("transport/unicast/lowlatency", "true").map_err(z)?;
                c.insert_json5("transport/unicast/qos/enabled", "false").map_err(z)?;
                c
            }
        };
        if !listen.is_empty() {
            c.insert_json5("listen/endpoints", &format!("[{}]", listen.join(","))).map_err(z)?;
        }
        if !connect.is_empty() {
            c.insert_json5("connect/endpoints", &format!("[{}]", connect.join(","))).map_err(z)?;
        }
        let mut dictionary = None;
        if auth.authenticated {
            // zenoh's user/password authentication: a listener refuses a peer that cannot
            // answer its challenge. The password is derived from the secret; zenoh reads the
            // listener's side from a file, which lives only until the session has opened.
            let password = auth.zenoh_password();
            let file = std::env::temp_dir().join(format!(
                "lashsim-link-{}-{}.usrpwd",
                std::process::id(),
                link_auth::hex(&link_auth::nonce()?)
            ));
            {
                use std::io::Write as _;
                use std::os::unix::fs::OpenOptionsExt as _;
                let mut f = std::fs::OpenOptions::new()
                    .write(true)
                    .create_new(true)
                    .mode(0o600)
                    .open(&file)
                    .with_context(|| format!("{}: cannot write zenoh's password file", file.display()))?;
                f.write_all(format!("lashsim:{password}\n").as_bytes())
                    .with_context(|| format!("{}: cannot write zenoh's password file", file.display()))?;
            }
            let d = Dictionary(file);
            let j = |v: &str| serde_json::to_string(v).expect("a string serialises");
            c.insert_json5("transport/auth/usrpwd/user", &j("lashsim")).map_err(z)?;
            c.insert_json5("transport/auth/usrpwd/password", &j(&password)).map_err(z)?;
            c.insert_json5("transport/auth/usrpwd/dictionary_file", &j(&d.0.display().to_string())).map_err(z)?;
            dictionary = Some(d);
        } else {
            // Without a secret, nothing but this host: every endpoint the session listens on
            // or connects to is a loopback address, and no scouting finds any other.
            let from = match &self.zenoh_config {
                Some(p) => format!(" (from --zenoh-config {})", p.display()),
                None => String::new(),
            };
            for (what, flag) in [("listen/endpoints", "--listen"), ("connect/endpoints", "--connect")] {
                for e in endpoints(&c.get_json(what).map_err(z)?) {
                    if !link_auth::is_loopback(&e) {
                        bail!(
                            "{flag} `{e}`{from}: a link without --secret talks to the loopback interface only \
                             (127.0.0.1, [::1]); to link hosts, give both sides --secret FILE (`lashsim link-secret \
                             FILE` makes one)"
                        );
                    }
                }
            }
            // zenoh turns both on where a configuration leaves them unset.
            for what in ["scouting/multicast/enabled", "scouting/gossip/enabled"] {
                if c.get_json(what).map_err(z)?.trim() != "false" {
                    bail!(
                        "{what} is on{from}: a link without --secret finds no peer but on the loopback interface; \
                         turn it off or give --secret FILE"
                    );
                }
            }
        }
        Ok(Linked { config: c, auth, _dictionary: dictionary })
    }
}

/// Every string in a JSON value: the endpoints of a list, or of a list per mode.
fn endpoints(json: &str) -> Vec<String> {
    fn walk(v: &serde_json::Value, out: &mut Vec<String>) {
        match v {
            serde_json::Value::String(s) => out.push(s.clone()),
            serde_json::Value::Array(a) => a.iter().for_each(|x| walk(x, out)),
            serde_json::Value::Object(o) => o.values().for_each(|x| walk(x, out)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    if let Ok(v) = serde_json::from_str::<serde_json::Value>(json) {
        walk(&v, &mut out);
    }
    out
}

/// The tag of an announcement of `what` (`ready`, `export`) on `topic` by the side whose nonce
/// is `nonce`.
fn announcement_tag(auth: &Auth, run: &str, what: &str, topic: &str, nonce: &[u8; 16]) -> [u8; TAG] {
    auth.tag(&[what.as_bytes(), run.as_bytes(), topic.as_bytes(), nonce])
}

/// The announcement key of `what` (`ready`, `export`) on `topic` by a side whose nonce is
/// `nonce`: `lashsim/<run>/link/<what>/<topic>/<nonce>/<tag>`.
fn announcement(auth: &Auth, run: &str, what: &str, topic: &str, nonce: &[u8; 16]) -> String {
    let tag = announcement_tag(auth, run, what, topic, nonce);
    format!("{}/{}/{}", control(run, what, topic), link_auth::hex(nonce), link_auth::hex(&tag))
}

/// The nonce of announcement `key` of `what` on `topic`, if its tag verifies.
fn announced(auth: &Auth, run: &str, what: &str, topic: &str, key: &str) -> Option<[u8; 16]> {
    let rest = key.strip_prefix(&control(run, what, topic))?.strip_prefix('/')?;
    let (n, t) = rest.split_once('/')?;
    let nonce: [u8; 16] = link_auth::unhex(n)?.try_into().ok()?;
    link_auth::same_tag(&announcement_tag(auth, run, what, topic, &nonce), &link_auth::unhex(t)?).then_some(nonce)
}

/// Say once that a message without a valid tag was dropped, and count it.
fn foreign(dropped: &AtomicU64, topic: &str, what: &str) {
    if dropped.fetch_add(1, Ordering::SeqCst) == 0 {
        writeln_err(&format!(
            "link: {topic}: dropped {what} whose tag does not verify (from a peer without this run's secret?); \
             every such message is dropped, and counted"
        ));
    }
}

/// Who produces and who consumes each reliable channel.
fn producer(topic: &str) -> NodeKind {
    if topic == ShipMotionMsg::TOPIC { NodeKind::Ship } else { NodeKind::Trailer }
}
fn consumers(topic: &str) -> &'static [NodeKind] {
    if topic == ShipMotionMsg::TOPIC { &[NodeKind::Trailer, NodeKind::Recorder] } else { &[NodeKind::Recorder] }
}

/// The reliable subscribers a producer in this domain waits for on `topic`: its consumers in
/// this domain, and the link if any consumer is in the other.
pub fn expected_subscribers(topic: &str, here: &[NodeKind]) -> usize {
    let c = consumers(topic);
    let local = c.iter().filter(|n| here.contains(n)).count();
    local + usize::from(local < c.len())
}

/// The key of a topic under a run: `lashsim/<run>/<topic>`, as its iceoryx2 service.
fn key(run: &str, topic: &str) -> String {
    BusName::reliable(run, topic).to_string()
}
fn control(run: &str, what: &str, topic: &str) -> String {
    format!("lashsim/{run}/link/{what}/{topic}")
}

/// What every channel's thread shares.
struct Shared {
    session: zenoh::Session,
    run: String,
    /// The key of every message's tag.
    auth: Auth,
    /// The run's description is published in this domain (or is this domain's own): only
    /// then do the live copies appear here, so that a monitor that finds the run finds the
    /// names of its lashings too.
    described: AtomicBool,
}

/// The other end of a channel, as its announcement (a liveliness token whose key carries its
/// nonce and tag) tells: whether it has come, with which nonce, and whether it has gone since
/// (its process, its host or the network between). Announcements whose tag does not verify
/// are counted and never believed.
struct OtherEnd {
    /// The nonces of the announcements that verify, first come first.
    nonces: Arc<Mutex<Vec<[u8; 16]>>>,
    went: Arc<AtomicBool>,
    _subscriber: zenoh::pubsub::Subscriber<()>,
}

impl OtherEnd {
    /// Watch the announcements of `what` (`export`, `ready`) on `topic`.
    fn watch(s: &Shared, what: &'static str, topic: &'static str, dropped: Arc<AtomicU64>) -> Result<Self> {
        let nonces = Arc::new(Mutex::new(Vec::new()));
        let went = Arc::new(AtomicBool::new(false));
        let (n, w, auth, run) = (nonces.clone(), went.clone(), s.auth.clone(), s.run.clone());
        let subscriber = s
            .session
            .liveliness()
            .declare_subscriber(format!("{}/*/*", control(&s.run, what, topic)))
            .history(true)
            .callback(move |sample| {
                let Some(nonce) = announced(&auth, &run, what, topic, sample.key_expr().as_str()) else {
                    foreign(&dropped, topic, &format!("an `{what}` announcement"));
                    return;
                };
                let mut n = n.lock().unwrap_or_else(|e| e.into_inner());
                match sample.kind() {
                    zenoh::sample::SampleKind::Put => {
                        if !n.contains(&nonce) {
                            n.push(nonce);
                        }
                    }
                    // The first to come is the other end; its going is the end's.
                    zenoh::sample::SampleKind::Delete => {
                        if n.first() == Some(&nonce) {
                            w.store(true, Ordering::SeqCst);
                        }
                    }
                }
            })
            .wait()
            .map_err(|e| anyhow!("zenoh liveliness: {e}"))?;
        Ok(Self { nonces, went, _subscriber: subscriber })
    }
    /// The other end's nonce, once it has come.
    fn nonce(&self) -> Option<[u8; 16]> {
        self.nonces.lock().unwrap_or_else(|e| e.into_inner()).first().copied()
    }
    /// How many ends have come.
    fn count(&self) -> usize {
        self.nonces.lock().unwrap_or_else(|e| e.into_inner()).len()
    }
    /// The ends that came after the first, which is the other end.
    fn others(&self) -> Vec<[u8; 16]> {
        self.nonces.lock().unwrap_or_else(|e| e.into_inner()).iter().skip(1).copied().collect()
    }
    fn came(&self) -> bool {
        self.count() > 0
    }
    fn went(&self) -> bool {
        self.went.load(Ordering::SeqCst)
    }
}

/// Run.
pub fn run(args: Args) -> Result<()> {
    // iceoryx2's warnings (a default configuration in use) are not the user's business; its
    // errors are, and each is also returned and said in words here.
    iceoryx2::prelude::set_log_level_from_env_or(iceoryx2::prelude::LogLevel::Error);
    lashsim_bus::check_run_id(&args.run)?;
    let linked = args.zenoh.config()?;
    lashsim_bus::install_stop_handler();
    // A domain of monitors only has no launch: the link takes the run's lock here itself, so
    // that the services it makes carry a nonce of this domain's run (docs/reliability.md).
    let _lock = if args.here.is_empty() {
        lashsim_bus::clean_dead_nodes();
        let l = lashsim_bus::RunLock::acquire(&args.run)?;
        lashsim_bus::refuse_foreign_services(&args.run)?;
        Some(l)
    } else {
        None
    };
    let session = zenoh::open(linked.config).wait().map_err(|e| anyhow!("opening the zenoh session: {e}"))?;
    // zenoh has read its password file: it goes now.
    drop(linked._dictionary);
    let zid = session.zid().to_string();
    let run = args.run.clone();
    let auth = linked.auth;
    lashsim_bus::writeln_err(&format!(
        "link: run `{run}`, zenoh peer {zid}; here: {}; {}",
        if args.here.is_empty() {
            "monitors only".to_string()
        } else {
            args.here.iter().map(|n| format!("{n:?}").to_lowercase()).collect::<Vec<_>>().join(", ")
        },
        if auth.authenticated {
            "authenticated by the run's secret"
        } else {
            "unauthenticated (no --secret): loopback only"
        }
    ));
    let shared = Arc::new(Shared { session, run: run.clone(), auth, described: AtomicBool::new(false) });

    let mut threads: Vec<(String, std::thread::JoinHandle<Result<String>>)> = Vec::new();
    struct Spawn<'a> {
        shared: &'a Arc<Shared>,
        here: &'a [NodeKind],
        threads: &'a mut Vec<(String, std::thread::JoinHandle<Result<String>>)>,
    }
    impl ForChannel for Spawn<'_> {
        type Output = ();
        fn run<T: Channel>(&mut self) {
            let topic = T::TOPIC;
            let produced_here = self.here.contains(&producer(topic));
            let consumed_here: Vec<NodeKind> =
                consumers(topic).iter().copied().filter(|n| self.here.contains(n)).collect();
            let s = self.shared.clone();
            let here = self.here.to_vec();
            if produced_here && consumed_here.len() < consumers(topic).len() {
                let s = s.clone();
                self.threads.push((topic.into(), std::thread::spawn(move || export_reliable::<T>(&s, &here))));
            }
            let imports = !produced_here && !consumed_here.is_empty();
            if imports {
                let n = consumed_here.len();
                let s = s.clone();
                self.threads.push((topic.into(), std::thread::spawn(move || import_reliable::<T>(&s, n))));
            }
            // Live copies: from the producer's side to any other. A reliable import publishes
            // the live copy in this domain itself, as a producer's outlet does.
            let s2 = s.clone();
            let name = format!("live/{topic}");
            if produced_here {
                self.threads.push((name, std::thread::spawn(move || export_live::<T>(&s2))));
            } else if !imports {
                self.threads.push((name, std::thread::spawn(move || import_live::<T>(&s2))));
            }
        }
    }
    lashsim_messages::each_channel(&mut Spawn { shared: &shared, here: &args.here, threads: &mut threads });
    let latched = {
        let s = shared.clone();
        let trailer_here = args.here.contains(&NodeKind::Trailer);
        std::thread::spawn(move || if trailer_here { export_latched(&s) } else { import_latched(&s) })
    };
    // The paced ship's signal, from the ship's side to the trailer's: the importer of ship
    // motion signals it itself (`import_reliable`).
    let (reliable, live): (Vec<_>, Vec<_>) = threads.into_iter().partition(|(n, _)| !n.starts_with("live/"));
    let reliable_channels = reliable.len();
    let mut first_error: Option<anyhow::Error> = None;
    for (name, t) in reliable {
        match t.join() {
            Ok(Ok(how)) => lashsim_bus::writeln_err(&format!("link: {name}: {how}")),
            Ok(Err(e)) => {
                writeln_err(&format!("link: {name}: {}", lashsim_bus::node::chain(&e)));
                // One channel's failure stops the others: the run cannot go on.
                lashsim_bus::request_stop();
                first_error.get_or_insert(e.context(name));
            }
            Err(_) => {
                lashsim_bus::request_stop();
                first_error.get_or_insert(anyhow!("{name}: its thread panicked"));
            }
        }
    }
    // The reliable channels are done (or failed): the live ones and the latched ones end with
    // them. A link with no reliable channel (monitors only, or every node here) runs until it
    // is stopped; one of monitors only ends too once the run's exporters have come and gone.
    if reliable_channels == 0 {
        // The run's exporters now, and whether any has come: one subscriber for both.
        let live = Arc::new(Mutex::new((false, std::collections::BTreeSet::<String>::new())));
        let l = live.clone();
        let (auth, r) = (shared.auth.clone(), run.clone());
        let topics = lashsim_messages::TOPICS;
        let _count = shared
            .session
            .liveliness()
            .declare_subscriber(format!("lashsim/{run}/link/export/**"))
            .history(true)
            .callback(move |sample| {
                // Only the run's own exporters count: an announcement's tag verifies.
                let k = sample.key_expr().as_str();
                if !topics.iter().any(|t| announced(&auth, &r, "export", t, k).is_some()) {
                    return;
                }
                let mut l = l.lock().unwrap_or_else(|e| e.into_inner());
                match sample.kind() {
                    zenoh::sample::SampleKind::Put => {
                        l.0 = true;
                        l.1.insert(sample.key_expr().to_string());
                    }
                    zenoh::sample::SampleKind::Delete => {
                        l.1.remove(sample.key_expr().as_str());
                    }
                };
            })
            .wait()
            .map_err(|e| anyhow!("zenoh liveliness: {e}"))?;
        let monitors_only = args.here.is_empty();
        while !stopped() {
            // Read under the lock, then let it go: the zenoh callback must not wait out the sleep.
            let all_gone = {
                let l = live.lock().unwrap_or_else(|e| e.into_inner());
                l.0 && l.1.is_empty()
            };
            if monitors_only && all_gone {
                lashsim_bus::writeln_err("link: the run's exporters have all gone: the run has ended");
                break;
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }
    lashsim_bus::request_stop();
    for (_, t) in live {
        let _ = t.join();
    }
    let _ = latched.join();
    match first_error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// The tag of data sample `seq` on `topic`, for the importer whose nonce is `nonce`.
fn data_tag(auth: &Auth, run: &str, topic: &str, nonce: &[u8; 16], seq: u64, payload: &[u8]) -> [u8; TAG] {
    auth.tag(&[b"data", run.as_bytes(), topic.as_bytes(), nonce, &seq.to_le_bytes(), payload])
}
/// The tag of a control message (`credit` with its count, `done`) to the exporter whose nonce
/// is `nonce`.
fn control_tag(auth: &Auth, run: &str, what: &str, topic: &str, nonce: &[u8; 16], n: u64) -> [u8; TAG] {
    auth.tag(&[what.as_bytes(), run.as_bytes(), topic.as_bytes(), nonce, &n.to_le_bytes()])
}

/// The side with the producer: take samples from this domain, at most [`WINDOW`] ahead of the
/// importer's credit, and put them on zenoh.
fn export_reliable<T: Channel + Copy>(s: &Shared, here: &[NodeKind]) -> Result<String> {
    let topic = T::TOPIC;
    let run = &s.run;
    let node = lashsim_bus::make_node::<ipc::Service>(&format!("lashsim-link-{}", topic.replace('/', "-")))?;
    let nonce = link_auth::nonce()?;
    let credit = Arc::new(AtomicU64::new(0));
    let done = Arc::new(AtomicBool::new(false));
    let dropped = Arc::new(AtomicU64::new(0));
    // Credit and `done` count only with the tag the importer makes for this exporter's nonce:
    // a foreign peer's, or an earlier link's, are dropped.
    let _credit = {
        let (c, d, auth, r) = (credit.clone(), dropped.clone(), s.auth.clone(), run.clone());
        s.session
            .declare_subscriber(control(run, "credit", topic))
            .callback(move |sample| {
                let b = sample.payload().to_bytes();
                match <[u8; 8]>::try_from(b.get(..8).unwrap_or_default()).map(u64::from_le_bytes) {
                    Ok(n) if link_auth::same_tag(&control_tag(&auth, &r, "credit", topic, &nonce, n), &b[8..]) => {
                        c.fetch_max(n, Ordering::SeqCst);
                    }
                    _ => foreign(&d, topic, "a credit message"),
                }
            })
            .wait()
            .map_err(|e| anyhow!("zenoh: {e}"))?
    };
    let _done = {
        let (dn, d, auth, r) = (done.clone(), dropped.clone(), s.auth.clone(), run.clone());
        s.session
            .declare_subscriber(control(run, "done", topic))
            .callback(move |sample| {
                if link_auth::same_tag(&control_tag(&auth, &r, "done", topic, &nonce, 0), &sample.payload().to_bytes())
                {
                    dn.store(true, Ordering::SeqCst);
                } else {
                    foreign(&d, topic, "a `done` message");
                }
            })
            .wait()
            .map_err(|e| anyhow!("zenoh: {e}"))?
    };
    let importer = OtherEnd::watch(s, "ready", topic, dropped.clone())?;
    // The other side's importer watches this: the exporter has come, and not gone.
    let _token = s
        .session
        .liveliness()
        .declare_token(announcement(&s.auth, run, "export", topic, &nonce))
        .wait()
        .map_err(|e| anyhow!("zenoh liveliness: {e}"))?;
    let gone = |what: &str| -> Result<()> {
        if importer.went() && !done.load(Ordering::SeqCst) {
            bail!("{what}: the other end of the link (its importer of {topic}) has gone");
        }
        Ok(())
    };
    let publisher = s
        .session
        .declare_publisher(key(run, topic))
        .encoding(zenoh::bytes::Encoding::APPLICATION_CDR.with_schema(T::SCHEMA_NAME))
        .congestion_control(zenoh::qos::CongestionControl::Block)
        // Each sample at once: a batch waiting to fill would be latency in a paced run.
        .express(true)
        .wait()
        .map_err(|e| anyhow!("zenoh publisher on {}: {e}", key(run, topic)))?;
    // Subscribe in this domain only once the other's consumers are there.
    let started = Instant::now();
    let mut said = false;
    let to = loop {
        if let Some(n) = importer.nonce() {
            break n;
        }
        gone("before the other side was ready")?;
        if stopped() {
            return Ok("stopped before the other side was ready".into());
        }
        if !said && started.elapsed() > Duration::from_secs(2) {
            lashsim_bus::writeln_err(&format!("link: {topic}: waiting for the other side's consumers"));
            said = true;
        }
        std::thread::sleep(Duration::from_millis(2));
    };
    // A run's reliable channel is linked to one other domain: the first importer to announce
    // itself is served, and any other is told, under its own nonce, that it is refused (again
    // every second, in case its subscriber was not yet there), and stops with that word.
    let (mut looked, mut told): (Option<Instant>, Option<Instant>) = (None, None);
    let mut refuse_others = || -> Result<()> {
        if looked.is_some_and(|t| t.elapsed() < Duration::from_millis(200)) {
            return Ok(());
        }
        looked = Some(Instant::now());
        if told.is_some_and(|t| t.elapsed() < Duration::from_secs(1)) {
            return Ok(());
        }
        let others = importer.others();
        if !others.is_empty() {
            told = Some(Instant::now());
            for n in others {
                s.session
                    .put(control(run, "refused", topic), control_tag(&s.auth, run, "refused", topic, &n, 0).to_vec())
                    .wait()
                    .map_err(|e| anyhow!("{topic}: zenoh put: {e}"))?;
            }
        }
        Ok(())
    };
    refuse_others()?;
    let service = reliable::<ipc::Service, T>(&node, run, expected_subscribers(topic, here).max(1))?;
    let sub = service
        .subscriber_builder()
        .buffer_size(lashsim_bus::BUFFER)
        .create()
        .map_err(|e| anyhow!("subscribing to {topic}: {}", lashsim_bus::error::describe(&e)))?;
    connect(&sub);
    // Woken by the paced ship's signal; else it looks every 50 µs.
    let listener = if topic == ShipMotionMsg::TOPIC {
        Some(
            ship_event(&node, run)?
                .listener_builder()
                .create()
                .map_err(|e| anyhow!("listener on {SHIP_PACED}: {e:?}"))?,
        )
    } else {
        None
    };
    let mut sent: u64 = 0;
    // The instant each sample is taken here, for the latency benchmark (off unless asked).
    let mut timing = lashsim_bus::Timing::new(&format!("LINK_OUT_{}", topic.replace('/', "_").to_uppercase()));
    let mut attachment = [0u8; 8 + TAG];
    loop {
        if done.load(Ordering::SeqCst) {
            return Ok(format!("{sent} samples sent; the other side's consumers have all they need"));
        }
        gone(&format!("after {sent} samples"))?;
        if stopped() {
            return Ok(format!("stopped after {sent} samples"));
        }
        refuse_others()?;
        if sent - credit.load(Ordering::SeqCst).min(sent) >= WINDOW {
            std::thread::sleep(Duration::from_micros(20));
            continue;
        }
        match sub.receive().map_err(|e| anyhow!("receiving {topic}: {}", lashsim_bus::error::describe(&e)))? {
            Some(m) => {
                timing.mark(m.step());
                let payload = m.to_cdr();
                attachment[..8].copy_from_slice(&sent.to_le_bytes());
                attachment[8..].copy_from_slice(&data_tag(&s.auth, run, topic, &to, sent, &payload));
                publisher
                    .put(payload)
                    .attachment(attachment.to_vec())
                    .wait()
                    .map_err(|e| anyhow!("{topic}: zenoh put: {e}"))?;
                sent += 1;
            }
            None => match &listener {
                Some(l) => {
                    let _ = l.timed_wait(|_| (), Duration::from_micros(200));
                }
                None => std::thread::sleep(Duration::from_micros(50)),
            },
        }
    }
}

/// The side with the consumers: publish what comes from zenoh into this domain with the run's
/// reliable settings, grant credit as it is delivered, and say when the consumers are done.
fn import_reliable<T: Channel + Copy>(s: &Shared, consumers_here: usize) -> Result<String> {
    let topic = T::TOPIC;
    let run = &s.run;
    let node = lashsim_bus::make_node::<ipc::Service>(&format!("lashsim-link-{}", topic.replace('/', "-")))?;
    let mut out = Outlet::<ipc::Service, T>::new(&node, run, consumers_here)?;
    let paced = if topic == ShipMotionMsg::TOPIC {
        Some(
            ship_event(&node, run)?
                .notifier_builder()
                .create()
                .map_err(|e| anyhow!("notifier on {SHIP_PACED}: {e:?}"))?,
        )
    } else {
        None
    };
    let nonce = link_auth::nonce()?;
    let dropped = Arc::new(AtomicU64::new(0));
    let (tx, rx) = flume::unbounded::<(u64, Vec<u8>)>();
    let _data = {
        let (d, auth, r) = (dropped.clone(), s.auth.clone(), run.clone());
        s.session
            .declare_subscriber(key(run, topic))
            .callback(move |sample| {
                // Only a sample whose tag verifies, for this importer's nonce and its sequence
                // number, reaches this domain.
                let payload = sample.payload().to_bytes();
                let a = sample.attachment().map(|a| a.to_bytes());
                let seq = a.as_deref().filter(|a| a.len() == 8 + TAG).and_then(|a| {
                    let seq = u64::from_le_bytes(a[..8].try_into().ok()?);
                    link_auth::same_tag(&data_tag(&auth, &r, topic, &nonce, seq, &payload), &a[8..]).then_some(seq)
                });
                match seq {
                    Some(seq) => {
                        let _ = tx.send((seq, payload.into_owned()));
                    }
                    None => foreign(&d, topic, "a sample"),
                }
            })
            .wait()
            .map_err(|e| anyhow!("zenoh subscriber on {}: {e}", key(run, topic)))?
    };
    let credit = s
        .session
        .declare_publisher(control(run, "credit", topic))
        .congestion_control(zenoh::qos::CongestionControl::Block)
        .express(true)
        .wait()
        .map_err(|e| anyhow!("zenoh: {e}"))?;
    let who = match topic {
        t if t == ShipMotionMsg::TOPIC => "the trailer-dynamics node and the recorder here",
        _ => "the recorder here",
    };
    let exporter = OtherEnd::watch(s, "export", topic, dropped.clone())?;
    // The exporter's word, under this importer's nonce, that it serves another domain.
    let refused = Arc::new(AtomicBool::new(false));
    let _refused = {
        let (flag, auth, r) = (refused.clone(), s.auth.clone(), run.clone());
        s.session
            .declare_subscriber(control(run, "refused", topic))
            .callback(move |sample| {
                if link_auth::same_tag(
                    &control_tag(&auth, &r, "refused", topic, &nonce, 0),
                    &sample.payload().to_bytes(),
                ) {
                    flag.store(true, Ordering::SeqCst);
                }
            })
            .wait()
            .map_err(|e| anyhow!("zenoh: {e}"))?
    };
    out.wait_for_subscribers(&node, consumers_here, who)?;
    let ready_at = Instant::now();
    let _ready = s
        .session
        .liveliness()
        .declare_token(announcement(&s.auth, run, "ready", topic, &nonce))
        .wait()
        .map_err(|e| anyhow!("zenoh liveliness: {e}"))?;
    let mut delivered: u64 = 0;
    let mut granted: u64 = 0;
    // The instants each sample arrives from zenoh and is published here, for the latency
    // benchmark (off unless asked).
    let tag = topic.replace('/', "_").to_uppercase();
    let (mut arrived, mut published) =
        (lashsim_bus::Timing::new(&format!("LINK_IN_{tag}")), lashsim_bus::Timing::new(&format!("LINK_PUB_{tag}")));
    // Credit for `n` samples, tagged for the exporter (once its announcement has come): false
    // if it has not come yet, and the credit waits.
    let grant = |n: u64| -> Result<bool> {
        let Some(to) = exporter.nonce() else { return Ok(false) };
        let mut b = n.to_le_bytes().to_vec();
        b.extend_from_slice(&control_tag(&s.auth, run, "credit", topic, &to, n));
        credit.put(b).wait().map_err(|e| anyhow!("{topic}: zenoh put: {e}"))?;
        Ok(true)
    };
    let said = |_delivered: u64| {
        let d = dropped.load(Ordering::SeqCst);
        if d == 0 { String::new() } else { format!(" ({d} messages whose tag did not verify dropped by then)") }
    };
    loop {
        match rx.recv_timeout(Duration::from_millis(1)) {
            Ok((seq, bytes)) => {
                if seq != delivered {
                    bail!(
                        "{topic}: sample {delivered} is missing across the link (sample {seq} came in its place): \
                         stopping rather than go on without it"
                    );
                }
                let m = T::read_cdr(&bytes).map_err(|e| anyhow!("{topic}: sample {seq} from the link: {e}"))?;
                arrived.mark(m.step());
                out.send(&m)?;
                published.mark(m.step());
                delivered += 1;
                let caught_up = rx.is_empty();
                // The trailer node first (it may be waiting for this very sample), then the
                // exporter's credit.
                if let Some(n) = &paced
                    && caught_up
                {
                    let _ = n.notify();
                }
                if (delivered - granted >= CREDIT_EVERY || caught_up) && grant(delivered)? {
                    granted = delivered;
                }
            }
            Err(flume::RecvTimeoutError::Timeout) => {
                if granted < delivered && grant(delivered)? {
                    granted = delivered;
                }
                if out.service.dynamic_config().number_of_subscribers() == 0 {
                    if let Some(to) = exporter.nonce() {
                        s.session
                            .put(control(run, "done", topic), control_tag(&s.auth, run, "done", topic, &to, 0).to_vec())
                            .congestion_control(zenoh::qos::CongestionControl::Block)
                            .wait()
                            .map_err(|e| anyhow!("{topic}: zenoh put: {e}"))?;
                    }
                    return Ok(format!(
                        "{delivered} samples delivered; its consumers here have all they need{}",
                        said(delivered)
                    ));
                }
                if exporter.went() {
                    bail!("after {delivered} samples: the other end of the link (its exporter of {topic}) has gone");
                }
                if refused.load(Ordering::SeqCst) {
                    bail!(
                        "refused by the other end: its exporter serves another domain already (a run's \
                         reliable channel is linked to one other domain: is another side of run `{run}` running?)"
                    );
                }
                if !exporter.came() && ready_at.elapsed() > lashsim_bus::CONNECT_TIMEOUT {
                    bail!(
                        "no other end exported {topic} within {:?}: is the other side's launch running, with this run id, \
                         these endpoints and the same --secret?",
                        lashsim_bus::CONNECT_TIMEOUT
                    );
                }
                if stopped() {
                    return Ok(format!("stopped after {delivered} samples{}", said(delivered)));
                }
            }
            Err(flume::RecvTimeoutError::Disconnected) => bail!("{topic}: the zenoh subscriber has gone"),
        }
    }
}

/// The tag of a live copy's sample (lossy and fanned out to any importer: no nonce, no
/// sequence; a holder of the secret could replay one of this run's, and nobody else).
fn live_tag(auth: &Auth, run: &str, topic: &str, payload: &[u8]) -> [u8; TAG] {
    auth.tag(&[b"live", run.as_bytes(), topic.as_bytes(), payload])
}

/// Forward the live copy while anyone on zenoh listens: lossy, never slowing the run.
fn export_live<T: Channel + Copy>(s: &Shared) -> Result<String> {
    let topic = T::TOPIC;
    let node = lashsim_bus::make_node::<ipc::Service>(&format!("lashsim-link-live-{}", topic.replace('/', "-")))?;
    let k = BusName::live(&s.run, topic).to_string();
    let publisher = s
        .session
        .declare_publisher(k.clone())
        .encoding(zenoh::bytes::Encoding::APPLICATION_CDR.with_schema(T::SCHEMA_NAME))
        .congestion_control(zenoh::qos::CongestionControl::Drop)
        .wait()
        .map_err(|e| anyhow!("zenoh publisher on {k}: {e}"))?;
    let mut sub: Option<iceoryx2::port::subscriber::Subscriber<ipc::Service, T, ()>> = None;
    let mut service = None;
    let mut looked = Instant::now() - Duration::from_secs(1);
    let mut sent = 0u64;
    while !stopped() {
        if looked.elapsed() > Duration::from_millis(100) {
            looked = Instant::now();
            let matching = publisher.matching_status().wait().is_ok_and(|m| m.matching());
            if matching && sub.is_none() {
                if service.is_none() {
                    service = live::<ipc::Service, T>(&node, &s.run).ok();
                }
                sub = service.as_ref().and_then(|sv| sv.subscriber_builder().create().ok());
            } else if !matching {
                sub = None;
            }
        }
        if let Some(r) = &sub {
            while let Ok(Some(m)) = r.receive() {
                let payload = m.to_cdr();
                let tag = live_tag(&s.auth, &s.run, topic, &payload);
                let _ = publisher.put(payload).attachment(tag.to_vec()).wait();
                sent += 1;
            }
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    Ok(format!("{sent} live samples"))
}

/// Publish the live copy from zenoh into this domain while a monitor here watches it.
fn import_live<T: Channel + Copy>(s: &Shared) -> Result<String> {
    let topic = T::TOPIC;
    while !s.described.load(Ordering::SeqCst) {
        if stopped() {
            return Ok("stopped before the run's description came".into());
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let node = lashsim_bus::make_node::<ipc::Service>(&format!("lashsim-link-live-{}", topic.replace('/', "-")))?;
    let service = live::<ipc::Service, T>(&node, &s.run)?;
    let publisher = service.publisher_builder().create().map_err(|e| anyhow!("live publisher on {topic}: {e:?}"))?;
    let k = BusName::live(&s.run, topic).to_string();
    let (tx, rx) = flume::bounded::<Vec<u8>>(64);
    let dropped = Arc::new(AtomicU64::new(0));
    let mut zsub = None;
    let mut looked = Instant::now() - Duration::from_secs(1);
    let mut got = 0u64;
    while !stopped() {
        if looked.elapsed() > Duration::from_millis(100) {
            looked = Instant::now();
            let watched = service.dynamic_config().number_of_subscribers() > 0;
            if watched && zsub.is_none() {
                let (tx, d, auth, r) = (tx.clone(), dropped.clone(), s.auth.clone(), s.run.clone());
                zsub = s
                    .session
                    .declare_subscriber(k.clone())
                    .callback(move |sample| {
                        let payload = sample.payload().to_bytes();
                        let tag = sample.attachment().map(|a| a.to_bytes().into_owned()).unwrap_or_default();
                        if link_auth::same_tag(&live_tag(&auth, &r, topic, &payload), &tag) {
                            let _ = tx.try_send(payload.into_owned());
                        } else {
                            foreign(&d, topic, "a live sample");
                        }
                    })
                    .wait()
                    .ok();
            } else if !watched {
                zsub = None;
            }
        }
        while let Ok(b) = rx.try_recv() {
            if let Ok(m) = T::read_cdr(&b) {
                let _ = publisher.send_copy(m);
                got += 1;
            }
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    Ok(format!("{got} live samples"))
}

/// The tag of a reply with the run's description or scenario (`bytes`) to the question whose
/// nonce is `asked`: no earlier reply verifies.
fn latched_tag(auth: &Auth, run: &str, topic: &str, asked: &[u8], bytes: &[u8]) -> [u8; TAG] {
    auth.tag(&[b"latched", run.as_bytes(), topic.as_bytes(), asked, bytes])
}

/// The run's description and scenario, from the trailer's domain: answered on zenoh.
fn export_latched(s: &Shared) -> Result<String> {
    let node = lashsim_bus::make_node::<ipc::Service>("lashsim-link-latched")?;
    let mut description: Option<Vec<u8>> = None;
    let mut scenario: Option<Vec<u8>> = None;
    // One reader each, waiting as long as it takes: the trailer node hands a latched sample to
    // a new reader only when it next serves its readers (every few hundred steps).
    while !stopped() && description.is_none() {
        description = lashsim_bus::read_description(&node, &s.run, Duration::from_secs(3600)).map(|d| d.to_cdr());
    }
    while !stopped() && scenario.is_none() {
        scenario =
            lashsim_bus::read_scenario(&node, &s.run, Duration::from_secs(3600)).map(|r| r.to_json().into_bytes());
    }
    let mut queryables = Vec::new();
    for (topic, bytes) in [(lashsim_messages::DESCRIPTION_TOPIC, description), (lashsim_bus::SCENARIO_TOPIC, scenario)]
    {
        let Some(bytes) = bytes else { continue };
        let k = key(&s.run, topic);
        let reply_key = k.clone();
        let (auth, run) = (s.auth.clone(), s.run.clone());
        queryables.push(
            s.session
                .declare_queryable(k.clone())
                .callback(move |q| {
                    let asked = q.payload().map(|p| p.to_bytes().into_owned()).unwrap_or_default();
                    let tag = latched_tag(&auth, &run, topic, &asked, &bytes);
                    let _ = q.reply(reply_key.clone(), bytes.clone()).attachment(tag.to_vec()).wait();
                })
                .wait()
                .map_err(|e| anyhow!("zenoh queryable on {k}: {e}"))?,
        );
    }
    while !stopped() {
        std::thread::sleep(Duration::from_millis(20));
    }
    Ok("served".into())
}

/// The run's description and scenario, asked of the trailer's domain and published latched here.
fn import_latched(s: &Shared) -> Result<String> {
    let node = lashsim_bus::make_node::<ipc::Service>("lashsim-link-latched")?;
    let dropped = AtomicU64::new(0);
    // The first reply whose tag verifies, over this question's nonce; others are dropped.
    let ask = |topic: &str| -> Option<Vec<u8>> {
        let asked = link_auth::nonce().ok()?;
        let replies = s
            .session
            .get(key(&s.run, topic))
            .payload(asked.to_vec())
            .timeout(Duration::from_millis(500))
            .wait()
            .ok()?;
        while let Ok(r) = replies.recv() {
            let Ok(sample) = r.result() else { continue };
            let bytes = sample.payload().to_bytes().into_owned();
            let tag = sample.attachment().map(|a| a.to_bytes().into_owned()).unwrap_or_default();
            if link_auth::same_tag(&latched_tag(&s.auth, &s.run, topic, &asked, &bytes), &tag) {
                return Some(bytes);
            }
            foreign(&dropped, topic, "a reply");
        }
        None
    };
    let mut description = None;
    let mut scenario = None;
    while !stopped() && (description.is_none() || scenario.is_none()) {
        if description.is_none()
            && let Some(b) = ask(lashsim_messages::DESCRIPTION_TOPIC)
            && let Ok(d) = RunDescriptionMsg::read_cdr(&b)
        {
            description = Some(lashsim_bus::Description::publish(&node, &s.run, &d)?);
            s.described.store(true, Ordering::SeqCst);
        }
        if scenario.is_none()
            && let Some(b) = ask(lashsim_bus::SCENARIO_TOPIC)
            && let Ok(r) = serde_json::from_slice::<lashsim_bus::node::ResolvedRun>(&b)
        {
            scenario = Some(lashsim_bus::ScenarioText::publish(&node, &s.run, &r)?);
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    while !stopped() {
        if let Some(d) = &description {
            d.serve();
        }
        if let Some(t) = &scenario {
            t.serve();
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    Ok("published".into())
}
