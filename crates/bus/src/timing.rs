//! Clocks for the benchmarks: wall-clock instants of each step, CPU seconds.

/// Wall-clock (CLOCK_MONOTONIC, shared by every process of the machine) instants of each
/// step, written to the file named by `LASHSIM_TIMING_<NODE>` when the node ends: the latency
/// benchmark joins the ship-motion node's publish times with the trailer node's receive
/// times. Off unless the variable is set; it never touches the payloads.
#[derive(Debug)]
pub struct Timing {
    path: Option<std::path::PathBuf>,
    marks: Vec<(u64, u64)>,
}

impl Timing {
    /// Timing for node `node` (`SHIP`, `TRAILER`).
    pub fn new(node: &str) -> Self {
        let path = std::env::var_os(format!("LASHSIM_TIMING_{node}")).map(std::path::PathBuf::from);
        Self { marks: Vec::with_capacity(if path.is_some() { 1 << 16 } else { 0 }), path }
    }
    /// The wall-clock instant of step `step`.
    pub fn mark(&mut self, step: u64) {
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
