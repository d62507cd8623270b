//! Benchmark of the trailer dynamics: prints its figures.
//!
//! `cargo bench --bench dynamics` measures, on one core and in process with no output:
//! - the cost of one evaluation of the equations of motion (rigid and flexible chassis);
//! - simulated seconds per wall-clock second for the default scenario (the paper's regular
//!   wave) and for a 200-component irregular sea, ship motion included, and the wall time one
//!   simulated hour would take; and for the flexible chassis at the paper's assumed spine
//!   stiffness and at a real semi-trailer's (EI 200 MN·m², EA 4000 MN).
//!
//! Each figure is the median of several repetitions; the machine is shared, so compare
//! figures measured side by side in one run.

use std::hint::black_box;
use std::time::Instant;

use lashsim_model::{Outputs, Simulator};
use lashsim_scenario::{PAPER_SCENARIO, Scenario};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn built(overrides: &[&str]) -> lashsim_scenario::Built {
    let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    Scenario::parse(PAPER_SCENARIO, "paper", &o).unwrap().build("paper").unwrap()
}

fn rhs_cost(name: &str, b: &lashsim_scenario::Built) {
    let model = &b.model;
    let mut state = model.initial_state();
    for (i, v) in state.v.iter_mut().enumerate() {
        *v = 1e-3 * i as f64;
    }
    let mut ws = model.workspace();
    let mut acc = vec![0.0; model.ndof()];
    let mut motion = b.motion.generator(b.step).unwrap();
    let load = model.frame_load_of(&motion.sample(300).unwrap());
    let n = 200_000;
    let runs: Vec<f64> = (0..7)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..n {
                model.accelerations(black_box(&state.q), black_box(&state.v), &state.anchors, &load, &mut ws, &mut acc);
                black_box(&acc);
            }
            t.elapsed().as_secs_f64() / n as f64
        })
        .collect();
    println!(
        "rhs/{name:<9} {:>8.1} ns per evaluation of the equations of motion ({} coordinates)",
        median(runs) * 1e9,
        model.ndof()
    );
}

fn realtime(name: &str, b: &lashsim_scenario::Built, simulated: f64) {
    let steps = (simulated / b.step) as u64;
    let runs: Vec<f64> = (0..5)
        .map(|_| {
            let mut sim = Simulator::new(b.model.clone());
            let mut out = Outputs::new(&b.model);
            let t = Instant::now();
            let mut motion = b.motion.generator(b.step).unwrap();
            let mut prev = motion.sample(0).unwrap();
            for k in 1..=steps {
                let next = motion.sample(k).unwrap();
                sim.advance(&prev, &next, b.substeps).unwrap();
                // The per-step outputs are part of every real run (recorder or summary).
                sim.outputs(&next, &mut out);
                black_box(&out);
                prev = next;
            }
            t.elapsed().as_secs_f64()
        })
        .collect();
    let wall = median(runs);
    println!(
        "run/{name:<9} {:>8.0}x real time ({simulated} s simulated in {:.3} s; one hour would take {:.2} s; step {} s x {} substeps)",
        simulated / wall,
        wall,
        wall * 3600.0 / simulated,
        b.step,
        b.substeps
    );
}

fn main() {
    // `cargo bench` passes `--bench`; a filter argument is not supported, all figures run.
    let rigid = built(&[]);
    let flexible = built(&["trailer.chassis=flexible", "solver.substeps=60"]);
    rhs_cost("rigid", &rigid);
    rhs_cost("flexible", &flexible);
    realtime("default", &rigid, 120.0);
    let irregular = built(&[
        "motion={ irregular-sea = { spectrum = \"jonswap\", hs_m = 4.0, tp_s = 10.0, heading_deg = 90.0, components = 200 } }",
    ]);
    realtime("irregular", &irregular, 120.0);
    realtime("flexible", &flexible, 20.0);
    // The flexible chassis at a real semi-trailer's stiffness (two steel main rails: EI of the
    // order of 200 MN·m², EA of 4000 MN; issue 18), the baseline for a stiff-spine integrator.
    let realistic = built(&[
        "trailer.chassis=flexible",
        "trailer.spine.bending_stiffness_mn_m2=200",
        "trailer.spine.axial_stiffness_mn=4000",
        "solver.substeps=12",
    ]);
    realtime("flexible-realistic", &realistic, 20.0);
}
