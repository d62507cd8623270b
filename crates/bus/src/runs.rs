//! Runs on the machine's bus: run ids, the lock that makes one process per run id, the
//! shared memory of dead nodes, and iceoryx2 nodes.

use anyhow::{Context, Result, anyhow, bail};
use iceoryx2::prelude::*;

use lashsim_messages::{ShipMotionMsg, Topic};

use crate::{name, service_name};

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
    let root = std::path::Path::new(crate::error::BUS_ROOT);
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
        .map_err(|e| anyhow!("looking up {n}: {}", crate::error::describe(&e)))?;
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
        // One lock per run id and shared-memory domain ([`DOMAIN_ENV`]): two domains on one
        // machine are two hosts, and each side of a linked run takes its own.
        let domain = std::env::var(DOMAIN_ENV).ok().map(|_| {
            let g = &Config::global_config().global;
            let tag = format!("{}{}", g.root_path(), g.prefix);
            let h = tag.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| (h ^ b as u64).wrapping_mul(0x0100_0000_01b3));
            format!("@{h:016x}")
        });
        let path = dir.join(format!("{run}{}.lock", domain.unwrap_or_default()));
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
            .map_err(|e| anyhow!("looking up {n}: {}", crate::error::describe(&e)))?;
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
    let n: NodeName = label.try_into().map_err(|e| anyhow!("node name `{label}`: {}", crate::error::describe(&e)))?;
    NodeBuilder::new()
        .name(&n)
        .signal_handling_mode(SignalHandlingMode::Disabled)
        .create::<S>()
        .map_err(|e| anyhow!("creating the iceoryx2 node: {}", crate::error::describe(&e)))
}

/// The environment variable that names an iceoryx2 configuration file for every lashsim
/// process: its shared-memory domain. Two configurations with different `global.root-path`
/// (or `global.prefix`) are two domains that share no service, as two hosts are; `lashsim
/// link` joins them. Unset: iceoryx2's own search (`config/iceoryx2.toml`, the user's, the
/// system's), else its defaults.
pub const DOMAIN_ENV: &str = "LASHSIM_ICEORYX2_CONFIG";

/// Load the configuration [`DOMAIN_ENV`] names, before anything uses iceoryx2; a file that
/// does not read is an error that names it.
pub fn init_domain() -> Result<()> {
    let Some(p) = std::env::var_os(DOMAIN_ENV) else { return Ok(()) };
    let s = p.to_string_lossy().into_owned();
    if !std::path::Path::new(&s).is_file() {
        bail!("{DOMAIN_ENV}={s}: no such iceoryx2 configuration file");
    }
    let fp = iceoryx2::prelude::FilePath::new(s.as_bytes()).map_err(|e| anyhow!("{DOMAIN_ENV}={s}: {e:?}"))?;
    let loaded =
        Config::from_file(&fp).map_err(|e| anyhow!("{DOMAIN_ENV}={s}: not an iceoryx2 configuration: {e:?}"))?;
    if Config::setup_global_config_from_file(&fp).map(|c| *c != loaded).unwrap_or(true) {
        bail!("{DOMAIN_ENV}={s}: iceoryx2 was configured before lashsim could load it");
    }
    Ok(())
}
