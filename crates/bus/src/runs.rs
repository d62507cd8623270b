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
/// `<bus root>/lashsim-<uid>/runs/<prefix><run>.lock`, beside the shared memory it guards (the
/// bus root is iceoryx2's `global.root-path`, `/tmp/iceoryx2/` by default: machine-wide, and
/// one per domain, whatever `$TMPDIR` says). It is taken atomically and held until the process
/// ends (the kernel releases it when the process dies, SIGKILL included), so that of two
/// launches with one id exactly one goes on and the other is refused before it touches
/// anything.
///
/// The file holds the run's nonce: 128 random bits, new for every run, that every service of
/// the run carries as an iceoryx2 attribute ([`NONCE_ATTRIBUTE`]) and that every process
/// opening one requires (docs/reliability.md, "A run's services are its own").
#[derive(Debug)]
pub struct RunLock {
    _file: std::fs::File,
    nonce: String,
}

/// The attribute key under which a run's services carry its nonce.
pub const NONCE_ATTRIBUTE: &str = "lashsim.run-nonce";

/// The lock file of run `run` in this domain.
pub fn lock_path(run: &str) -> Result<std::path::PathBuf> {
    #[allow(unsafe_code)]
    // SAFETY: getuid has no arguments and cannot fail.
    let uid = unsafe { libc::getuid() };
    let g = &Config::global_config().global;
    let root = std::path::PathBuf::from(g.root_path().to_string());
    Ok(root.join(format!("lashsim-{uid}")).join("runs").join(format!("{}{run}.lock", g.prefix)))
}

/// The run whose lock this process holds, and its nonce.
static OWN: std::sync::Mutex<Option<(String, String)>> = std::sync::Mutex::new(None);

/// Whether this process holds run `run`'s lock (it is the run's launch, replay or monitors'
/// link).
pub fn holds_own_lock(run: &str) -> bool {
    OWN.lock().unwrap_or_else(|e| e.into_inner()).as_ref().is_some_and(|(r, _)| r == run)
}

/// The nonce of run `run` in this domain: this process's own if it holds the run's lock, else
/// what the lock file says now (`None` if there is none: no run with this id has started here).
pub fn run_nonce(run: &str) -> Option<String> {
    if let Some((r, v)) = OWN.lock().unwrap_or_else(|e| e.into_inner()).as_ref()
        && r == run
    {
        return Some(v.clone());
    }
    let text = lashsim_scenario::bounded::read_text(&lock_path(run).ok()?, "a run lock", 64).ok()?;
    let v = text.trim();
    (v.len() == 32 && v.bytes().all(|b| b.is_ascii_hexdigit())).then(|| v.to_string())
}

/// Whether a process holds run `run`'s lock in this domain: a run, a replay or a monitors'
/// link of that id is live here. (Looked at with a shared lock taken and let go at once; a
/// launch that tries the lock in that microsecond is told the run is live, and may try again.)
pub fn run_holds_lock(run: &str) -> bool {
    let Ok(path) = lock_path(run) else { return false };
    let Ok(file) = std::fs::File::open(path) else { return false };
    matches!(file.try_lock_shared(), Err(std::fs::TryLockError::WouldBlock))
}

impl RunLock {
    /// Take the lock of `run`, or say that the run is live.
    pub fn acquire(run: &str) -> Result<Self> {
        use std::io::{Read as _, Write as _};
        let path = lock_path(run)?;
        let dir = path.parent().expect("a lock path has a directory");
        // Private to the user, as the user's runs are (0700).
        if let Err(e) =
            std::os::unix::fs::DirBuilderExt::mode(std::fs::DirBuilder::new().recursive(true), 0o700).create(dir)
        {
            if e.kind() == std::io::ErrorKind::PermissionDenied {
                bail!(
                    "{}: cannot create the run-lock directory: {}",
                    dir.display(),
                    crate::error::sentence("PermissionDenied").unwrap_or("permission denied")
                );
            }
            return Err(e).with_context(|| format!("{}: cannot create the run-lock directory", dir.display()));
        }
        let mut file = std::fs::OpenOptions::new()
            .create(true)
            .truncate(false)
            .read(true)
            .write(true)
            .open(&path)
            .with_context(|| format!("{}: cannot open the run lock", path.display()))?;
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => bail!(
                "a run with id `{run}` is live (another lashsim process holds {}): choose another --run, or stop that run first",
                path.display()
            ),
            Err(std::fs::TryLockError::Error(e)) => bail!("{}: cannot lock: {e}", path.display()),
        }
        let mut bytes = [0u8; 16];
        std::fs::File::open("/dev/urandom")
            .and_then(|mut f| f.read_exact(&mut bytes))
            .context("reading /dev/urandom for the run's nonce")?;
        let nonce: String = bytes.iter().map(|b| format!("{b:02x}")).collect();
        file.set_len(0)
            .and_then(|()| file.write_all(format!("{nonce}\n").as_bytes()))
            .and_then(|()| file.sync_data())
            .with_context(|| format!("{}: cannot write the run's nonce", path.display()))?;
        *OWN.lock().unwrap_or_else(|e| e.into_inner()) = Some((run.to_string(), nonce.clone()));
        Ok(Self { _file: file, nonce })
    }

    /// The run's nonce.
    pub fn nonce(&self) -> &str {
        &self.nonce
    }
}

/// Refuse to start run `run` while any of its services exists (reliable, live, latched, or the
/// paced ship's event): once the dead nodes are cleaned and this process holds the run's lock,
/// a service that exists was made or is held by another process, with settings, ports or a
/// nonce that are not the run's.
pub fn refuse_foreign_services(run: &str) -> Result<()> {
    let mut names: Vec<(String, MessagingPattern)> = Vec::new();
    for topic in lashsim_messages::TOPICS {
        names.push((service_name(run, topic), MessagingPattern::PublishSubscribe));
        names.push((crate::live_name(run, topic), MessagingPattern::PublishSubscribe));
    }
    for topic in [lashsim_messages::DESCRIPTION_TOPIC, crate::SCENARIO_TOPIC] {
        names.push((service_name(run, topic), MessagingPattern::PublishSubscribe));
    }
    names.push((service_name(run, crate::SHIP_PACED), MessagingPattern::Event));
    for (n, pattern) in names {
        let exists = ipc::Service::does_exist(&name(&n)?, Config::global_config(), pattern)
            .map_err(|e| anyhow!("looking up {n}: {}", crate::error::describe(&e)))?;
        if exists {
            bail!(
                "service {n} already exists, made or held by a process this run did not start (a program, or a \
                 monitor of an earlier run with this id); stop that process or choose another --run"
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
