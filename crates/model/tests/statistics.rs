//! The statistics window (issue 14): every summary takes its peaks, means and utilisation from
//! when the motion has settled, says where that is, and keeps the whole-run maximum beside.

mod common;

use common::paper;

/// Hand calculation of the default start for the paper's case, from the scenario's numbers:
/// roll T_d = 10 s, ζ = 0.05, so ω_n = 2π/10/√(1 − 0.05²) = 0.629105 rad/s; the free roll
/// decays as e^{−ζω_n·t}, τ = 1/(ζω_n) = 31.7914 s; three of them bring a transient to
/// e^{−3} ≈ 5 %; with the 20 s ramp the window starts at 20 + 95.374 = 115.374 s.
const PAPER_FROM_S: f64 = 115.374;

#[test]
fn the_default_window_starts_when_the_roll_has_settled() {
    let built = paper(&[]);
    assert!((built.statistics.from_s - PAPER_FROM_S).abs() < 1e-3, "{:?}", built.statistics);
    assert!(!built.statistics.includes_start_up);
}

/// Once the window starts, the roll is the steady-state response of a linear oscillator:
/// with the quadratic damping off, its amplitude is |H(ω_e)|·φ_eq with
/// `H = ω_n²/(ω_n² − ω_e² + 2iζω_nω_e)` written out here (the closed-form steady solution),
/// within the 5 % the three decay times leave of the transient; before it, the roll differs.
#[test]
fn inside_the_window_the_roll_is_the_closed_form_steady_response() {
    let built = paper(&["ship.motions.roll.quadratic_damping=0"]);
    let lashsim_seakeeping::MotionSource::Waves(w) = &built.motion else { panic!("waves") };
    let lashsim_seakeeping::Response::Model(m) = &w.response else { panic!("model") };
    let c = &w.components[0];
    let phi_eq = m.excitation(c, w.heading, w.gravity).roll.abs();
    let we = lashsim_seakeeping::encounter_frequency(c.omega, w.speed, w.heading, w.gravity).abs();
    let (zeta, td) = (0.05f64, 10.0f64);
    let wn = std::f64::consts::TAU / td / (1.0 - zeta * zeta).sqrt();
    let h = wn * wn / ((wn * wn - we * we).powi(2) + (2.0 * zeta * wn * we).powi(2)).sqrt();
    let steady = h * phi_eq;
    let mut g = built.motion.generator(built.step).unwrap();
    let (mut before, mut inside) = (0.0f64, 0.0f64);
    for k in 0..=built.steps {
        let s = g.sample(k).unwrap();
        let roll = s.disp[lashsim_seakeeping::dof::ROLL].abs();
        if s.t >= built.statistics.from_s { inside = inside.max(roll) } else { before = before.max(roll) }
    }
    assert!((inside / steady - 1.0).abs() < 0.05, "window {inside} rad, closed form {steady} rad");
    assert!((before / steady - 1.0).abs() > 0.05, "start-up {before} rad, closed form {steady} rad");
}
