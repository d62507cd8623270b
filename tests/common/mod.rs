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
