//! Helpers shared by the physics tests: the paper's case built with overrides, and runs
//! collected step by step.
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
