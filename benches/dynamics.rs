//! Benchmark of the trailer dynamics: prints its figures.
//!
//! `cargo bench --bench dynamics` measures, on one core and in process with no output:
//! - the cost of one evaluation of the equations of motion (rigid chassis; flexible, modal;
//!   flexible, nodal);
//! - simulated seconds per wall-clock second, ship motion included, and the wall time one
//!   simulated hour would take: the default scenario (the paper's regular wave, the flexible
//!   chassis at the real frame's stiffness, modal, ETDRK4), the rigid chassis, a
//!   200-component irregular sea, the flexible chassis at the paper's assumed stiff spine, and
//!   the explicit integrator on the nodal flexible chassis at both stiffnesses.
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
        "rhs/{name:<21} {:>8.1} ns per evaluation of the equations of motion ({} coordinates)",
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
        "run/{name:<21} {:>8.0}x real time ({simulated} s simulated in {:.3} s; one hour would take {:.2} s; step {} s x {} substeps)",
        simulated / wall,
        wall,
        wall * 3600.0 / simulated,
        b.step,
        b.substeps
    );
}

fn main() {
    // `cargo bench` passes `--bench`; a filter argument is not supported, all figures run.
    // The default chassis is the flexible one, modal (the rigid chassis's coordinates and the
    // spine's 19 elastic modes, ETDRK4), at the real frame's stiffness (two IPE 450 rails: EI
    // 142 MN·m², EA 4150 MN); the others beside it, in one run (issue 18).
    let flexible = built(&[]);
    let rigid = built(&["trailer.chassis=rigid"]);
    let nodal = built(&["trailer.spine.coordinates=nodal", "solver.substeps=12"]);
    rhs_cost("rigid", &rigid);
    rhs_cost("flexible", &flexible);
    rhs_cost("nodal", &nodal);
    realtime("default", &flexible, 120.0);
    realtime("rigid", &rigid, 120.0);
    let irregular = built(&[
        "motion={ irregular-sea = { spectrum = \"jonswap\", hs_m = 4.0, tp_s = 10.0, heading_deg = 90.0, components = 200 } }",
    ]);
    realtime("irregular", &irregular, 120.0);
    // The flexible chassis at the paper's assumed stiff spine (EI = EA = 20 000), modal.
    let paper_spine = built(&["trailer.spine.preset=\"paper-assumed\""]);
    realtime("flexible-paper-spine", &paper_spine, 120.0);
    // The explicit integrator on the paper's 30 coordinates, at the frame's stiffness (where its
    // step check asks for 12 substeps) and at the paper's assumed stiffness (55): the figures
    // before issue 18.
    realtime("nodal", &nodal, 20.0);
    let nodal_paper =
        built(&["trailer.spine.coordinates=nodal", "trailer.spine.preset=\"paper-assumed\"", "solver.substeps=55"]);
    realtime("nodal-paper-spine", &nodal_paper, 20.0);
}
