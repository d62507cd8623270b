//! The built-in ship response against a panel code (issue 14): Capytaine's radiation and
//! diffraction solution for a box with the paper's ship's length, breadth and displacement,
//! committed in `assets/capytaine/` (WAMIT formats; `tools/capytaine_box.py` regenerates
//! them). This test needs only those files.
//!
//! What is compared, per unit wave amplitude, at zero speed over λ/L = 0.5 to 3 and the
//! headings 0, 45, 90, 135, 180° (WAMIT β = −μ):
//! - heave and pitch: the force and moment the built-in oscillator implies,
//!   `(C − ω²·A)·x_eq` (its equation `(M + A)ẍ + … + C·x = C·x_eq + A·ẍ_eq` at frequency ω,
//!   with the box's hydrostatic C by hand and Capytaine's added mass A), against Capytaine's
//!   Froude–Krylov + diffraction excitation;
//! - sway: the force that moves the box and its added mass with the averaged water,
//!   `(M + A₂₂)·ω²·ξ_eq`, against Capytaine's;
//! - roll: about the centre of gravity, with sway eliminated from Capytaine's coupled
//!   sway–roll equations (no mass coupling about G): the effective moment
//!   `F₄ − A₂₄·F₂/(M + A₂₂)` and added inertia `A₄₄ − A₂₄²/(M + A₂₂)`, against
//!   `(C₄₄ − ω²·A₄₄,eff)·φ_eq`;
//! - the undamped sway transfer function (1: the ship moves with the water) against
//!   Capytaine's sway RAO.
//!
//! Tolerances (docs/ship-motion.md argues them): in waves at least 1.5 ship lengths long, the
//! built-in figure is within 8 % of Capytaine's for heave and pitch and 10 % for the sway force,
//! and above it by at most 36 % for roll (beam seas 13 %, oblique seas more) and 17 % for the
//! sway RAO (sway coupled with roll in Capytaine). The built-in model is a raft, exact in long
//! waves; these bounds are the largest differences Capytaine shows there, rounded up. In shorter waves the raft's averages and Capytaine's diffraction part
//! ways: there the two agree within a factor of 4 wherever Capytaine's value is at least a
//! quarter of its largest for that mode and heading (the excitation's zeros, where the waves
//! along the hull cancel, fall at different wavelengths in the two).

use std::collections::HashMap;
use std::f64::consts::TAU;

use lashsim::capytaine::{compare as rows, table, the_box};
use lashsim_seakeeping::{Oscillator, ShipResponseModel, WaveComponent};

#[test]
fn the_built_in_excitation_agrees_with_capytaine() {
    let rows = rows();
    let largest = |mode: &str, beta: f64| {
        rows.iter().filter(|r| r.mode == mode && r.beta == beta).map(|r| r.capytaine).fold(0.0, f64::max)
    };
    let mut worst: HashMap<&str, f64> = HashMap::new();
    let mut compared = 0;
    for r in &rows {
        let top = largest(r.mode, r.beta);
        // Modes a heading does not excite (head seas roll, for one): both vanish.
        if top < 1e-6 {
            assert!(r.builtin < 1e-6 * (1.0 + r.capytaine.abs()) + 1e-9, "{} at β {}: {}", r.mode, r.beta, r.builtin);
            continue;
        }
        let ratio = r.builtin / r.capytaine;
        println!(
            "{:<9} β {:5.1}°  λ/L {:4.2}  built-in {:12.4}  Capytaine {:12.4}  ratio {:5.2}",
            r.mode, r.beta, r.lambda_over_l, r.builtin, r.capytaine, ratio
        );
        if r.lambda_over_l >= 1.5 - 1e-9 {
            // Bounds on built-in / Capytaine; roll and the sway RAO are one-sided: the raft
            // over-predicts them (the safe side), by up to 35 % for roll in oblique seas.
            let (lo, hi) = match r.mode {
                "heave" | "pitch" => (0.92, 1.08),
                "sway" => (0.90, 1.10),
                "roll" => (0.95, 1.36),
                _ => (0.95, 1.17),
            };
            let w = worst.entry(r.mode).or_insert(0.0);
            *w = w.max((ratio - 1.0).abs());
            assert!(ratio >= lo && ratio <= hi, "{} at β {}, λ/L {}: ratio {ratio}", r.mode, r.beta, r.lambda_over_l);
            compared += 1;
        } else if r.capytaine >= 0.25 * top {
            assert!(ratio > 0.25 && ratio < 4.0, "{} at β {}, λ/L {}: ratio {ratio}", r.mode, r.beta, r.lambda_over_l);
            compared += 1;
        }
    }
    println!("largest difference at λ/L ≥ 1.5: {worst:?}");
    // Every mode at every exciting heading: 9 wavelengths ≥ 1.5 L; not a vacuous loop.
    assert!(compared > 100, "{compared}");
}

/// Without the added mass (μ = 0, the scenario's default and the paper's excitation) the
/// built-in model over-predicts heave and roll in long waves: this is the figure
/// docs/ship-motion.md gives, kept honest here.
#[test]
fn without_added_mass_the_raft_over_predicts() {
    const G: f64 = 9.81;
    let bx = the_box();
    let x3 = table("box.3");
    let idle = Oscillator { period: 10.0, damping_ratio: 0.05, quadratic: 0.0, added_mass_fraction: 0.0 };
    let model = ShipResponseModel { roll: idle, pitch: idle, heave: idle, length: bx.l, breadth: bx.b, draught: bx.t };
    let omega = (TAU * G / (3.0 * bx.l)).sqrt();
    let per: f64 = format!("{:.6}", TAU / omega).parse().unwrap();
    let e = model.excitation(&WaveComponent { amplitude: 1.0, omega, phase: 0.0 }, (-90f64).to_radians(), G);
    let heave = x3[&(per.to_bits(), 90f64.to_bits(), 3f64.to_bits())][0];
    let ratio = bx.l * bx.b * e.heave / heave;
    println!("heave, beam seas, λ = 3 L: C₃₃·z_eq / Capytaine = {ratio:.3}");
    assert!(ratio > 1.25 && ratio < 1.5, "{ratio}");
}
