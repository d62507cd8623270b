//! Helpers shared by the integration tests.
#![allow(dead_code)]

use lashsim_model::{Outputs, Simulator};
use lashsim_scenario::{Built, PAPER_SCENARIO, Scenario};
use lashsim_seakeeping::{MotionSource, ShipMotion};

/// The paper scenario with `--set`-style overrides, built.
pub fn paper(overrides: &[&str]) -> Built {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Scenario::parse(PAPER_SCENARIO, "paper", &o).expect("valid scenario").build("paper").expect("builds")
}

/// The paper's case with `overrides`, changed by `edit` on the parsed scenario, written out and
/// parsed again (so that it goes through the whole validation), and built.
#[allow(dead_code)] // not every test binary edits the scenario
pub fn paper_edited(overrides: &[&str], edit: impl FnOnce(&mut Scenario)) -> Built {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let mut s = Scenario::parse(PAPER_SCENARIO, "paper", &o).expect("valid scenario");
    edit(&mut s);
    Scenario::parse(&s.to_toml(), "case.toml", &[]).unwrap_or_else(|e| panic!("{e}")).build("case").expect("builds")
}

/// Overrides that turn every damper and friction off, with the lashings pretensioned so that
/// they stay taut: a smooth conservative system.
#[allow(dead_code)] // not every test binary needs it
pub fn conservative(chassis: &str, substeps: usize, pretension_kn: f64) -> Vec<String> {
    let mut o = chassis_overrides(chassis);
    o.push(format!("solver.substeps={substeps}"));
    o.push("trailer.spine.damping_ratio=0".into());
    for i in 0..2 {
        for f in ["damping_kn_s_per_m", "tangential_damping_kn_s_per_m", "friction_coefficient"] {
            o.push(format!("trailer.supports[{i}].{f}=0"));
        }
    }
    for i in 0..8 {
        o.push(format!("lashings[{i}].damping_kn_s_per_m=0"));
        o.push(format!("lashings[{i}].pretension_kn={pretension_kn}"));
    }
    o
}

/// The overrides that pick a chassis model: `rigid`, `flexible` (the modal chassis, every
/// elastic mode of the spine kept, ETDRK4) or `nodal` (the flexible chassis on the paper's 30
/// coordinates, classical RK4).
#[allow(dead_code)] // not every test binary needs it
pub fn chassis_overrides(chassis: &str) -> Vec<String> {
    match chassis {
        "nodal" => vec!["trailer.chassis=flexible".into(), "trailer.spine.coordinates=nodal".into()],
        c => vec![format!("trailer.chassis={c}")],
    }
}

/// A kick: every coordinate gets a small velocity.
#[allow(dead_code)] // not every test binary needs it
pub fn kicked(sim: &mut lashsim_model::Simulator, scale: f64) {
    let mut st = sim.state().clone();
    for (i, v) in st.v.iter_mut().enumerate() {
        *v = scale * (0.5 + 0.1 * i as f64) * if i % 2 == 0 { 1.0 } else { -1.0 };
    }
    sim.set_state(st);
}

/// Run a built scenario with a given source for `steps`, collecting the outputs of every step.
pub fn run_collect(built: &Built, source: &MotionSource, steps: u64) -> (Simulator, Vec<Outputs>) {
    let mut motion = source.generator(built.step).unwrap();
    let mut sim = Simulator::new(built.model.clone());
    let mut out = Outputs::new(&built.model);
    let mut prev = motion.sample(0).unwrap();
    sim.outputs(&prev, &mut out);
    let mut all = vec![out.clone()];
    for k in 1..=steps {
        let next = motion.sample(k).unwrap();
        sim.advance(&prev, &next, built.substeps).expect("integrates");
        sim.outputs(&next, &mut out);
        all.push(out.clone());
        prev = next;
    }
    (sim, all)
}

/// Advance a simulator through `steps` steps of `source`, starting at its current time.
pub fn advance(sim: &mut Simulator, source: &MotionSource, step: f64, substeps: usize, steps: u64) -> ShipMotion {
    let k0 = (sim.state().t / step).round() as u64;
    let mut prev = source.sample(k0 as f64 * step);
    for k in k0 + 1..=k0 + steps {
        let next = source.sample(k as f64 * step);
        sim.advance(&prev, &next, substeps).expect("integrates");
        prev = next;
    }
    prev
}

static SERIAL: std::sync::Mutex<()> = std::sync::Mutex::new(());

/// One end-to-end test of a test binary at a time: they time runs, kill processes and share a
/// 2-core machine, where parallel launches would make their figures noise.
pub fn serial() -> std::sync::MutexGuard<'static, ()> {
    SERIAL.lock().unwrap_or_else(|e| e.into_inner())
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

/// Wait (up to `within`) until no process's command line matches `pattern`; false if one is
/// still there then.
pub fn gone_within(pattern: &str, within: std::time::Duration) -> bool {
    let start = std::time::Instant::now();
    while pid_of(pattern).is_some() {
        if start.elapsed() > within {
            return false;
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    true
}

/// Wait until run `run` is live as `launch` sees it: its ship-motion publisher exists.
pub fn wait_until_live(run: &str) {
    let start = std::time::Instant::now();
    while !lashsim_bus::run_is_live(run).unwrap() {
        assert!(start.elapsed() < std::time::Duration::from_secs(10), "run {run} never went live");
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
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
    let out = std::process::Command::new(python())
        .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/python/decode_recording.py"))
        .arg(path)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}: {}", path.display(), String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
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
    let service = lashsim_bus::live::<ipc::Service, lashsim_messages::LashingsMsg>(&node, run).unwrap();
    let sub = service.subscriber_builder().create().unwrap();
    let start = std::time::Instant::now();
    loop {
        while let Some(s) = sub.receive().unwrap() {
            if s.step >= k {
                return;
            }
        }
        assert!(start.elapsed() < std::time::Duration::from_secs(30), "run {run} never reached step {k}");
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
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
