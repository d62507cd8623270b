//! Helpers shared by the end-to-end tests.
#![allow(dead_code)]

use lashsim_scenario::{Built, PAPER_SCENARIO, Scenario};

/// The paper scenario with `--set`-style overrides, built.
pub fn paper(overrides: &[&str]) -> Built {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Scenario::parse(PAPER_SCENARIO, "paper", &o).expect("valid scenario").build("paper").expect("builds")
}

/// How long any wait of a test may last before it is a hang: generous, since it only catches
/// a run that never gets there (a loaded 2-core host makes a run take several times its
/// quiet-host duration). No test asserts how long something took: that is a benchmark's job.
pub const DEADLINE: std::time::Duration = std::time::Duration::from_secs(120);

/// Poll `cond` until it holds; a panic naming `what` if it has not after [`DEADLINE`]. The
/// one hang-catcher of the tests: a wait on an observable condition, never a fixed sleep.
pub fn within_deadline(what: impl std::fmt::Display, mut cond: impl FnMut() -> bool) {
    let start = std::time::Instant::now();
    while !cond() {
        assert!(start.elapsed() < DEADLINE, "{what}: not within {DEADLINE:?}");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
}

/// Wait for `child` to exit, killing it and panicking naming `what` if it has not after
/// [`DEADLINE`]; its output (its piped stdout and stderr read as they come, so that a child
/// that writes much never blocks on a full pipe).
pub fn output_within_deadline(what: impl std::fmt::Display, mut child: std::process::Child) -> std::process::Output {
    fn drain(r: Option<impl std::io::Read + Send + 'static>) -> std::thread::JoinHandle<Vec<u8>> {
        std::thread::spawn(move || {
            let mut v = Vec::new();
            if let Some(mut r) = r {
                let _ = r.read_to_end(&mut v);
            }
            v
        })
    }
    let (out, err) = (drain(child.stdout.take()), drain(child.stderr.take()));
    let start = std::time::Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > DEADLINE {
            let _ = child.kill();
            panic!("{what}: still running after {DEADLINE:?}");
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    };
    std::process::Output { status, stdout: out.join().unwrap(), stderr: err.join().unwrap() }
}

/// Run `cmd` to its end, stdout and stderr captured, under [`DEADLINE`] (the hang-catcher of
/// a command that must end by itself).
pub fn run_within_deadline(cmd: &mut std::process::Command) -> std::process::Output {
    let what = format!("{cmd:?}");
    let child = cmd.stdout(std::process::Stdio::piped()).stderr(std::process::Stdio::piped()).spawn().unwrap();
    output_within_deadline(what, child)
}

/// Run `lashsim ARGS` to its end, as [`run_within_deadline`], and its peak resident memory in
/// bytes: the largest of the process and of every descendant it waited for, measured by
/// `tests/python/peak_rss.py` (which says why it is measured from a small process).
pub fn run_measuring_memory(args: &[&str]) -> (std::process::Output, u64) {
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = N.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let file = tmp_in("rss", &format!("peak-{n}"));
    let _ = std::fs::remove_file(&file);
    let o = run_within_deadline(
        std::process::Command::new(python())
            .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/python/peak_rss.py"))
            .arg(&file)
            .arg(env!("CARGO_BIN_EXE_lashsim"))
            .args(args),
    );
    let peak = std::fs::read_to_string(&file).unwrap_or_default();
    let peak = peak.trim().parse().unwrap_or_else(|_| panic!("peak_rss.py wrote `{peak}`: {o:?}"));
    (o, peak)
}

static BUS: std::sync::RwLock<()> = std::sync::RwLock::new(());

/// The bus to this test alone: for the few tests that look at the whole machine's bus (every
/// dead node on it, every run `list` shows), which any other run's start-up cleanup or
/// SIGKILL would change under them. They wait for the tests holding [`shared`] to end.
pub fn serial() -> std::sync::RwLockWriteGuard<'static, ()> {
    BUS.write().unwrap_or_else(|e| e.into_inner())
}

/// The bus shared with other tests: every test that starts processes on the bus holds this,
/// so that they run side by side (each on its own run id) but never beside a [`serial`] one.
pub fn shared() -> std::sync::RwLockReadGuard<'static, ()> {
    BUS.read().unwrap_or_else(|e| e.into_inner())
}

/// The `lashsim` binary under test.
pub fn lashsim() -> std::process::Command {
    std::process::Command::new(env!("CARGO_BIN_EXE_lashsim"))
}

/// A path in this test process's own temporary directory for `group`.
pub fn tmp_in(group: &str, name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("lashsim-{group}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// The first pid whose command line matches `pattern` (pgrep -f).
pub fn pid_of(pattern: &str) -> Option<u32> {
    let out = std::process::Command::new("pgrep").args(["-f", pattern]).output().ok()?;
    String::from_utf8_lossy(&out.stdout).lines().next()?.trim().parse().ok()
}

/// Wait until no process's command line matches `pattern` (the processes of a run take a
/// moment to exit after `launch` has reported); a panic if one is left after [`DEADLINE`].
pub fn none_left(pattern: &str) {
    within_deadline(format!("processes matching `{pattern}` are still running"), || pid_of(pattern).is_none());
}

/// Wait for the first process whose command line matches `pattern`; its pid.
pub fn wait_for_pid(pattern: &str) -> u32 {
    let mut pid = None;
    within_deadline(format!("no process matching `{pattern}`"), || {
        pid = pid_of(pattern);
        pid.is_some()
    });
    pid.unwrap()
}

/// Wait until run `run` is live as `launch` sees it: its ship-motion publisher exists.
pub fn wait_until_live(run: &str) {
    within_deadline(format!("run {run} never went live"), || lashsim_bus::run_is_live(run).unwrap());
}

/// Start `lashsim launch` in the background at a real-time factor, for a test to act on
/// mid-run: stdout dropped, stderr piped for the test to read; `extra` arguments appended.
pub fn spawn_launch(
    run: &str,
    realtime: &str,
    duration_s: &str,
    out: &std::path::Path,
    extra: &[&str],
) -> std::process::Child {
    lashsim()
        .args(["launch", "--run", run, "--realtime", realtime, "--set", &format!("solver.duration_s={duration_s}")])
        .args(extra)
        .arg("--out")
        .arg(out)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap()
}

/// A `lashsim launch` running in the background, its standard error read line by line as it
/// comes, so that a test can wait for what the run announces (`held at step N`) and still
/// see the whole of it at the end.
#[derive(Debug)]
pub struct Launch {
    /// The launcher.
    pub child: std::process::Child,
    lines: std::sync::mpsc::Receiver<String>,
    seen: Vec<String>,
    reader: Option<std::thread::JoinHandle<()>>,
}

impl Launch {
    /// Start `lashsim launch --run RUN --set solver.duration_s=DURATION_S --out OUT EXTRA...`,
    /// stdout dropped.
    pub fn start(run: &str, duration_s: &str, out: &std::path::Path, extra: &[&str]) -> Self {
        let mut cmd = lashsim();
        cmd.args(["launch", "--run", run, "--set", &format!("solver.duration_s={duration_s}")])
            .args(extra)
            .arg("--out")
            .arg(out);
        Launch::spawn(cmd)
    }

    /// Start `cmd` (a `lashsim` command), stdout dropped, stderr read line by line.
    pub fn spawn(mut cmd: std::process::Command) -> Self {
        let mut child = cmd.stdout(std::process::Stdio::null()).stderr(std::process::Stdio::piped()).spawn().unwrap();
        let stderr = child.stderr.take().unwrap();
        let (tx, lines) = std::sync::mpsc::channel();
        let reader = std::thread::spawn(move || {
            use std::io::BufRead as _;
            for l in std::io::BufReader::new(stderr).lines().map_while(Result::ok) {
                if tx.send(l).is_err() {
                    break;
                }
            }
        });
        Launch { child, lines, seen: Vec::new(), reader: Some(reader) }
    }

    /// Start a launch whose ship-motion node holds once it has published step `k` (the hidden
    /// `--hold-at-step`), and wait until it says so: the run is then at step `k` for as long as
    /// the test likes. With `release`, the run goes on once that file exists ([`release`]).
    pub fn held(
        run: &str,
        duration_s: &str,
        out: &std::path::Path,
        k: u64,
        release: Option<&std::path::Path>,
        extra: &[&str],
    ) -> Self {
        let ks = k.to_string();
        let mut args = vec!["--hold-at-step", ks.as_str()];
        let r = release.map(|p| p.display().to_string());
        if let Some(r) = &r {
            let _ = std::fs::remove_file(r);
            args.extend(["--release-file", r.as_str()]);
        }
        args.extend(extra);
        let mut l = Launch::start(run, duration_s, out, &args);
        l.wait_for_line(&format!("held at step {k}"));
        l
    }

    /// Wait until the command's standard error has a line containing `needle`; that line.
    pub fn wait_for_line(&mut self, needle: &str) -> String {
        let start = std::time::Instant::now();
        loop {
            if let Some(l) = self.seen.iter().find(|l| l.contains(needle)) {
                return l.clone();
            }
            let left = DEADLINE.checked_sub(start.elapsed()).unwrap_or_default();
            match self.lines.recv_timeout(left) {
                Ok(l) => self.seen.push(l),
                Err(e) => panic!("launch never said `{needle}` ({e:?}); it said:\n{}", self.seen.join("\n")),
            }
        }
    }

    /// Wait for the launcher to exit (a panic after [`DEADLINE`]); its exit status and its
    /// whole standard error.
    pub fn finish(mut self) -> (std::process::ExitStatus, String) {
        let start = std::time::Instant::now();
        let status = loop {
            if let Some(s) = self.child.try_wait().unwrap() {
                break s;
            }
            if start.elapsed() > DEADLINE {
                let _ = self.child.kill();
                panic!("launch still running after {DEADLINE:?}");
            }
            std::thread::sleep(std::time::Duration::from_millis(5));
        };
        self.reader.take().unwrap().join().unwrap();
        self.seen.extend(self.lines.try_iter());
        (status, self.seen.join("\n"))
    }
}

/// A launch still running when its test ends (a test that failed half-way) is killed.
impl Drop for Launch {
    fn drop(&mut self) {
        if let Ok(None) = self.child.try_wait() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
    }
}

/// Release a run held with a release file.
pub fn release(file: &std::path::Path) {
    std::fs::write(file, b"").unwrap();
}

/// Send signal `sig` (`-KILL`, `-TERM`, ...) to `pid`.
pub fn kill(pid: u32, sig: &str) {
    std::process::Command::new("kill").args([sig, &pid.to_string()]).status().unwrap();
}

/// The Python with the third-party readers the interoperability tests use (`mcap`,
/// `mcap-ros2-support`, `iceoryx2`): `LASHSIM_PYTHON`, else the `.venv` that
/// `scripts/test.sh` makes. Without either, the test fails saying exactly what to run.
pub fn python() -> String {
    if let Ok(p) = std::env::var("LASHSIM_PYTHON") {
        return p;
    }
    let venv = concat!(env!("CARGO_MANIFEST_DIR"), "/.venv/bin/python");
    assert!(std::path::Path::new(venv).exists(), "{}", PYTHON_MISSING);
    venv.to_string()
}

/// What to run when the tests' Python is missing.
pub const PYTHON_MISSING: &str = "this test needs Python with the third-party readers, and there is none: run \
    `bash scripts/test.sh` (it makes .venv and sets LASHSIM_PYTHON), or make it yourself with \
    `python3 -m venv .venv && .venv/bin/pip install 'mcap>=1.2,<2' 'mcap-ros2-support>=0.5,<1' 'mcap-protobuf-support>=0.5,<1' 'iceoryx2==0.10.*' 'eclipse-zenoh==1.10.*'` \
    and run cargo test again";

/// Decode a whole recording with the third-party `mcap` and `mcap-ros2-support` readers
/// (tests/python/decode_recording.py); panics if they cannot.
pub fn decode_with_python(path: &std::path::Path) -> serde_json::Value {
    decode_topics_with_python(path, &[])
}

/// As [`decode_with_python`], decoding only the channels whose topics end with one of
/// `suffixes` (all of them if it is empty); the metadata, attachments and statistics whole.
pub fn decode_topics_with_python(path: &std::path::Path, suffixes: &[&str]) -> serde_json::Value {
    let out = std::process::Command::new(python())
        .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/python/decode_recording.py"))
        .arg(path)
        .args(suffixes)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}: {}", path.display(), String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// How many messages of `topic` (a channel suffix, after `lashsim/<run>/`) the recording at
/// `path` holds so far: read with the mcap crate up to the last whole record of a file that is
/// still being written (0 for one not yet begun).
pub fn recorded(path: &std::path::Path, topic: &str) -> usize {
    let Ok(bytes) = std::fs::read(path) else { return 0 };
    let Ok(stream) = mcap::MessageStream::new(&bytes) else { return 0 };
    stream.map_while(Result::ok).filter(|m| m.channel.topic.splitn(3, '/').nth(2) == Some(topic)).count()
}

/// Wait until the recording being written at `path` holds at least `n` messages of `topic`
/// (in the chunks its recorder has flushed so far).
pub fn wait_for_recorded(path: &std::path::Path, topic: &str, n: usize) {
    within_deadline(format!("{}: {n} messages of {topic} never recorded", path.display()), || {
        recorded(path, topic) >= n
    });
}

/// Every message payload of a recording, per channel suffix (after `lashsim/<run>/`), read
/// with the mcap crate's own reader.
pub fn payloads(path: &std::path::Path) -> std::collections::BTreeMap<String, Vec<Vec<u8>>> {
    let bytes = std::fs::read(path).unwrap();
    let mut out: std::collections::BTreeMap<String, Vec<Vec<u8>>> = Default::default();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let Ok(m) = m else { break };
        let topic = m.channel.topic.splitn(3, '/').nth(2).unwrap().to_string();
        out.entry(topic).or_default().push(m.data.to_vec());
    }
    out
}

/// Wait (up to 30 s) until run `run` has published step `k` or a later one, as a lossy
/// monitor on its live lashings sees it: the observable condition a test acts on, instead of
/// a fixed sleep that a loaded machine can outrun.
pub fn wait_for_step(run: &str, k: u64) {
    use iceoryx2::prelude::*;
    let node = lashsim_bus::make_node::<ipc::Service>("test-wait-step").unwrap();
    // As a monitor opens it: once the run has made it.
    let mut service = None;
    within_deadline(format!("run {run} never made its live lashings"), || {
        service = lashsim_bus::open_live::<ipc::Service, lashsim_messages::LashingsMsg>(&node, run).ok();
        service.is_some()
    });
    let sub = service.unwrap().subscriber_builder().create().unwrap();
    within_deadline(format!("run {run} never reached step {k}"), || {
        let mut reached = false;
        while let Some(s) = sub.receive().unwrap() {
            reached |= s.step >= k;
        }
        reached
    });
}

/// The `lashsim.summary` metadata record of a recording.
pub fn summary(path: &std::path::Path) -> std::collections::BTreeMap<String, String> {
    let bytes = std::fs::read(path).unwrap();
    let s = mcap::Summary::read(&bytes).unwrap().expect("a summary section");
    for idx in &s.metadata_indexes {
        let m = mcap::read::metadata(&bytes, idx).unwrap();
        if m.name == "lashsim.summary" {
            return m.metadata;
        }
    }
    panic!("no lashsim.summary record");
}

/// A copy of the recording `src` at `dst`, written with the mcap crate (not lashsim's writer):
/// its metadata, then each message as `f` leaves it, written once or, when `f` says so, twice.
/// For tests of what lashsim does with a file someone has altered.
pub fn altered_recording(
    src: &std::path::Path,
    dst: &std::path::Path,
    mut f: impl FnMut(&mut mcap::Message<'static>) -> bool,
) {
    let bytes = std::fs::read(src).unwrap();
    let mut w = mcap::Writer::new(std::io::BufWriter::new(std::fs::File::create(dst).unwrap())).unwrap();
    let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
    for i in &summary.metadata_indexes {
        w.write_metadata(&mcap::read::metadata(&bytes, i).unwrap()).unwrap();
    }
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let mut m = mcap::Message {
            channel: m.channel,
            sequence: m.sequence,
            log_time: m.log_time,
            publish_time: m.publish_time,
            data: std::borrow::Cow::Owned(m.data.into_owned()),
        };
        let twice = f(&mut m);
        w.write(&m).unwrap();
        if twice {
            w.write(&m).unwrap();
        }
    }
    w.finish().unwrap();
}
