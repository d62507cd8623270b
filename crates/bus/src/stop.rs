//! Stopping: every node loop of a process stops on SIGINT, SIGTERM or SIGHUP, and a node
//! started by `lashsim launch` stops when its launcher dies; and checking that the peers on a
//! run's reliable services are the run's own.

use std::time::Duration;

use anyhow::{Result, bail};
use iceoryx2::prelude::*;
use iceoryx2::service::port_factory::PortFactory as _;
use iceoryx2::service::port_factory::publish_subscribe::PortFactory;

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

/// Ask every node loop of this process to stop, as a signal would.
pub fn request_stop() {
    STOP.store(true, std::sync::atomic::Ordering::SeqCst);
}

/// Whether a stop was requested.
pub fn stopped() -> bool {
    STOP.load(std::sync::atomic::Ordering::SeqCst)
}

/// Sleep briefly; false if a stop was requested.
pub(crate) fn pause(node: &Node<impl Service>, d: Duration) -> bool {
    let _ = node.wait(d);
    !stopped()
}

/// A line on stderr. A closed or full stderr (a launcher that has gone) is no reason to
/// stop, and nothing is left to tell then: the line is dropped, never a panic.
pub fn writeln_err(line: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr(), "{line}");
}
