//! The flexible chassis as fast as the rigid one (issue 18): the modal chassis (the rigid
//! chassis's coordinates and the spine's elastic modes, integrated by ETDRK4 with each mode's
//! own stiffness exact) checked against a second formulation, the nodal chassis (the paper's
//! 30 coordinates, classical RK4), and its step check against what a run does.

mod common;

use common::{kicked, paper};
use lashsim_model::Simulator;
use lashsim_seakeeping::ShipMotion;

/// Steady-state peak tension of every lashing over the default scenario's statistics window
/// (the paper's case, 300 s), N.
fn steady_peaks(overrides: &[&str]) -> Vec<f64> {
    let built = paper(overrides);
    let from = built.statistics.from_s;
    let mut peaks = vec![0.0f64; 8];
    lashsim_run::run(&built, built.steps, |_, _, _, out| {
        if out.t >= from {
            for (p, l) in peaks.iter_mut().zip(&out.lashings) {
                *p = p.max(l.tension);
            }
        }
    })
    .unwrap();
    peaks
}

/// The acceptance: in the paper's case, the default chassis (the real frame, modal,
/// ETDRK4 at the default one step per exchange step, 10 ms) carries every lashing's peak
/// within 1 % of a reference run of the explicit integrator on the nodal chassis with a step
/// ten times smaller than that integrator needs (120 substeps, 83 µs, where its step check
/// asks for 12).
#[test]
fn the_modal_chassis_matches_the_nodal_reference_within_one_percent() {
    let modal = steady_peaks(&[]);
    let nodal = steady_peaks(&["trailer.spine.coordinates=nodal", "solver.substeps=120"]);
    let rigid = steady_peaks(&["trailer.chassis=rigid"]);
    let dev: Vec<f64> = modal.iter().zip(&nodal).map(|(m, n)| (m - n).abs() / n).collect();
    let worst = dev.iter().copied().fold(0.0, f64::max);
    for (i, id) in ["L1", "L2", "L3", "L4", "R1", "R2", "R3", "R4"].iter().enumerate() {
        eprintln!(
            "{id}: modal {:7.3} kN, nodal reference {:7.3} kN ({:+.3} %), rigid {:7.3} kN",
            modal[i] / 1e3,
            nodal[i] / 1e3,
            100.0 * (modal[i] - nodal[i]) / nodal[i],
            rigid[i] / 1e3
        );
    }
    assert!(worst < 0.01, "the modal chassis differs from the nodal reference by {:.3} %", 100.0 * worst);
    // And the flexibility matters: the rigid chassis is not within 1 % of either.
    let rigid_dev = rigid.iter().zip(&nodal).map(|(r, n)| (r - n).abs() / n).fold(0.0, f64::max);
    assert!(rigid_dev > 0.1, "the rigid chassis is within {rigid_dev} of the flexible one");
}

/// The modal chassis keeping every elastic mode spans the same motions as the nodal one, so
/// their linearised natural frequencies are the same (a second formulation: a different set
/// of coordinates, mass matrix and spine matrices). Keeping only the modes below a cutoff is
/// a Rayleigh–Ritz reduction: each of its frequencies is at or above the nodal one of the
/// same rank, and the low ones, which the lashings feel, stay close.
#[test]
fn the_modal_and_nodal_spectra_agree() {
    let freqs = |o: &[&str]| {
        let built = paper(o);
        let model = &built.model;
        model.linearise(&model.initial_state()).modes().expect("modes").0
    };
    let nodal = freqs(&["trailer.spine.coordinates=nodal", "solver.substeps=12"]);
    let modal = freqs(&[]);
    assert_eq!(modal.len(), 30);
    for (k, (m, n)) in modal.iter().zip(&nodal).enumerate() {
        assert!((m - n).abs() <= 1e-6 * n.max(1.0), "mode {k}: modal {m} rad/s, nodal {n} rad/s");
    }
    let reduced = freqs(&["trailer.spine.modes_below_hz=60"]);
    eprintln!("kept below 60 Hz: {} coordinates", reduced.len());
    assert!(reduced.len() < 30);
    for (k, (r, n)) in reduced.iter().zip(&nodal).enumerate() {
        assert!(*r >= n * (1.0 - 1e-6), "mode {k}: reduced {r} below nodal {n} rad/s");
        if k < 10 {
            assert!(r / n - 1.0 < 0.02, "mode {k}: reduced {r} rad/s, nodal {n} rad/s");
        }
    }
}

/// The rigid chassis is the modal chassis that keeps no mode: the same coordinates, mass
/// and spine, so the same run bit for bit.
#[test]
fn a_modal_chassis_that_keeps_no_mode_is_the_rigid_chassis() {
    let run = |o: &[&str]| {
        let mut o = o.to_vec();
        o.push("solver.duration_s=30");
        let built = paper(&o);
        let mut bits = Vec::new();
        lashsim_run::run(&built, built.steps, |_, _, sim, out| {
            bits.extend(sim.state().q.iter().map(|x| x.to_bits()));
            bits.extend(out.lashings.iter().map(|l| l.tension.to_bits()));
        })
        .unwrap();
        (built.model.ndof(), bits)
    };
    let (n_rigid, rigid) = run(&["trailer.chassis=rigid"]);
    let (n_none, none) = run(&["trailer.spine.modes_below_hz=0.1"]);
    assert_eq!((n_rigid, n_none), (11, 11));
    assert!(rigid == none, "the runs differ");
}

/// The step check finds the step at which a run of the modal chassis goes unstable. It
/// computes the spectral radius of one ETDRK4 step on the linearised model; this test takes
/// actual steps of the nonlinear model, kicked, on a still ship, just below and just above the
/// largest stable step it reports, and finds the disturbance decaying below and growing above.
#[test]
fn the_step_check_finds_where_the_modal_integrator_goes_unstable() {
    let built = paper(&[]);
    let h_max = built.stability.max_step;
    eprintln!(
        "largest stable step {:.2} ms (stiffest {}, ω {:.0} rad/s)",
        h_max * 1e3,
        built.stability.stiffest,
        built.stability.omega_max
    );
    assert!(h_max > 0.0105, "the default 10 ms step within the limit: {h_max}");
    let growth = |h: f64| built.model.step_growth(h).expect("a modal chassis");
    assert!(growth(0.9 * h_max) < 1.0 && growth(1.1 * h_max) > 1.0);
    let excursion = |h: f64, steps: u64| {
        let mut sim = Simulator::new(built.model.clone());
        kicked(&mut sim, 1e-4);
        let eq = built.model.initial_state();
        let dist = |sim: &Simulator| sim.state().q.iter().zip(&eq.q).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        let mut worst_late = 0.0f64;
        for k in 0..steps {
            let (a, b) = (ShipMotion::still(k as f64 * h), ShipMotion::still((k + 1) as f64 * h));
            if sim.advance(&a, &b, 1).is_err() {
                return f64::INFINITY;
            }
            if k > steps / 2 {
                worst_late = worst_late.max(dist(&sim));
            }
        }
        worst_late
    };
    // 800 steps: the slowest decay below the limit (growth − 1 ≈ −0.005 per step) takes a kick
    // of 1e-4 m/s well down; above it, even a growth of 1 % a step multiplies it by 400.
    let below = excursion(0.95 * h_max, 800);
    let above = excursion(1.2 * h_max, 800);
    eprintln!("late excursion after a kick: {below:.3e} below the limit, {above:.3e} above");
    assert!(below < 1e-5, "a run below the limit does not settle: {below}");
    assert!(above > 1e-3, "a run above the limit does not grow: {above}");
}
