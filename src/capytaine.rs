//! The built-in ship response beside a panel code: Capytaine's solution for a box with the
//! paper's ship's length, breadth and displacement, committed in `assets/capytaine/` (WAMIT
//! formats, written by `tools/capytaine_box.py`). [`compare`] puts the force or moment the
//! built-in model implies beside Capytaine's for heave, pitch, sway, roll and the sway RAO;
//! `src/capytaine.rs` holds them to the tolerances `docs/ship-motion.md` argues, and
//! `cargo run --release --example capytaine_figure` draws them.
//!
//! What is compared, per unit wave amplitude, at zero speed, WAMIT β = −μ:
//! - heave and pitch: `(C − ω²·A)·x_eq` (the oscillator `(M + A)ẍ + … + C·x = C·x_eq + A·ẍ_eq`
//!   at frequency ω, with the box's hydrostatic C by hand and Capytaine's added mass A), against
//!   Capytaine's Froude–Krylov + diffraction excitation;
//! - sway: the force that moves the box and its added mass with the averaged water,
//!   `(M + A₂₂)·ω²·ξ_eq`;
//! - roll: about the centre of gravity, with sway eliminated from Capytaine's coupled sway–roll
//!   equations (no mass coupling about G): the effective moment `F₄ − A₂₄·F₂/(M + A₂₂)` and
//!   added inertia `A₄₄ − A₂₄²/(M + A₂₂)`, against `(C₄₄ − ω²·A₄₄,eff)·φ_eq`;
//! - the undamped sway transfer function (1: the ship moves with the water) against
//!   Capytaine's sway RAO.

use std::collections::HashMap;
use std::f64::consts::TAU;

use lashsim_seakeeping::{Oscillator, ShipResponseModel, WaveComponent};

/// Where the committed Capytaine files are.
pub const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/capytaine");

/// The first three numbers of each line (`PER BETA I` in `.3` and `.4`, `PER I J` in `.1`),
/// as bits, → the numbers after them.
pub fn table(file: &str) -> HashMap<(u64, u64, u64), Vec<f64>> {
    let text = std::fs::read_to_string(format!("{DIR}/{file}")).unwrap();
    let mut out = HashMap::new();
    for line in text.lines().filter(|l| !l.starts_with('#') && !l.trim().is_empty()) {
        let v: Vec<f64> = line.split_whitespace().map(|x| x.parse().unwrap()).collect();
        out.insert((v[0].to_bits(), v[1].to_bits(), v[2].to_bits()), v[3..].to_vec());
    }
    out
}

/// The box Capytaine solved, from `box.json`.
#[derive(Debug, Clone)]
pub struct Hull {
    /// Length, m.
    pub l: f64,
    /// Breadth, m.
    pub b: f64,
    /// Draught, m.
    pub t: f64,
    /// Centre of gravity (the rotation centre) above the waterline, m.
    pub z_g: f64,
    /// The wavelengths solved, over the length.
    pub lambda_over_l: Vec<f64>,
    /// The WAMIT headings solved, degrees.
    pub betas: Vec<f64>,
}

/// The box of `box.json`.
pub fn the_box() -> Hull {
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(format!("{DIR}/box.json")).unwrap()).unwrap();
    let f = |k: &str| v[k].as_f64().unwrap();
    let list = |k: &str| v[k].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
    Hull {
        l: f("length_m"),
        b: f("breadth_m"),
        t: f("draught_m"),
        z_g: f("rotation_centre_above_waterline_m"),
        lambda_over_l: list("lambda_over_l"),
        betas: list("wamit_beta_deg"),
    }
}

/// One comparison: the built-in figure and Capytaine's, in the same unit.
#[derive(Debug, Clone)]
pub struct Row {
    /// heave, pitch, sway, roll or sway RAO.
    pub mode: &'static str,
    /// WAMIT heading, degrees.
    pub beta: f64,
    /// Wavelength over ship length.
    pub lambda_over_l: f64,
    /// The built-in model's figure.
    pub builtin: f64,
    /// Capytaine's.
    pub capytaine: f64,
}

/// Every comparison, by wavelength, heading and mode.
pub fn compare() -> Vec<Row> {
    const G: f64 = 9.81;
    let bx = the_box();
    let (x3, a1, r4) = (table("box.3"), table("box.1"), table("box.4"));
    // Hydrostatics of the box about G, by hand, per ρg: C₃₃ = L·B, C₄₄ = L·B³/12 + V·(z_B − z_G),
    // C₅₅ = B·L³/12 + V·(z_B − z_G), z_B = −T/2.
    let vol = bx.l * bx.b * bx.t;
    let c33 = bx.l * bx.b;
    let c44 = bx.l * bx.b.powi(3) / 12.0 + vol * (-bx.t / 2.0 - bx.z_g);
    let c55 = bx.b * bx.l.powi(3) / 12.0 + vol * (-bx.t / 2.0 - bx.z_g);
    let idle = Oscillator { period: 10.0, damping_ratio: 0.05, quadratic: 0.0, added_mass_fraction: 0.0 };
    let model = ShipResponseModel { roll: idle, pitch: idle, heave: idle, length: bx.l, breadth: bx.b, draught: bx.t };
    let mut out = Vec::new();
    for &r in &bx.lambda_over_l {
        let omega = (TAU * G / (r * bx.l)).sqrt();
        let per: f64 = format!("{:.6}", TAU / omega).parse().unwrap();
        // Per ρ: added masses as written (A/ρ); k = ω²/g turns ω²·A/ρ into the per-ρg unit.
        let k = omega * omega / G;
        let a = |i: u64, j: u64| a1[&(per.to_bits(), (i as f64).to_bits(), (j as f64).to_bits())][0];
        for &beta in &bx.betas {
            let x = |mode: u64| {
                let v = &x3[&(per.to_bits(), beta.to_bits(), (mode as f64).to_bits())];
                nalgebra::Complex::new(v[2], v[3])
            };
            let e = model.excitation(&WaveComponent { amplitude: 1.0, omega, phase: 0.0 }, (-beta).to_radians(), G);
            let m4_eff = x(4) - x(2) * (a(2, 4) / (vol + a(2, 2)));
            let a44_eff = a(4, 4) - a(2, 4).powi(2) / (vol + a(2, 2));
            let sway_rao = r4[&(per.to_bits(), beta.to_bits(), 2f64.to_bits())][0];
            for (mode, builtin, capytaine) in [
                ("heave", (c33 - k * a(3, 3)).abs() * e.heave.abs(), x(3).norm()),
                ("pitch", (c55 - k * a(5, 5)).abs() * e.pitch.abs(), x(5).norm()),
                ("sway", (vol + a(2, 2)) * k * e.sway.abs(), x(2).norm()),
                ("roll", (c44 - k * a44_eff).abs() * e.roll.abs(), m4_eff.norm()),
                ("sway RAO", e.sway.abs(), sway_rao),
            ] {
                out.push(Row { mode, beta, lambda_over_l: r, builtin, capytaine });
            }
        }
    }
    out
}

/// The built-in ship response against a panel code (issue 14): Capytaine's radiation and
/// diffraction solution for a box with the paper's ship's length, breadth and displacement,
/// committed in `assets/capytaine/` (WAMIT formats; `tools/capytaine_box.py` regenerates
/// them). This test needs only those files.
///
/// What is compared, per unit wave amplitude, at zero speed over λ/L = 0.5 to 3 and the
/// headings 0, 45, 90, 135, 180° (WAMIT β = −μ):
/// - heave and pitch: the force and moment the built-in oscillator implies,
///   `(C − ω²·A)·x_eq` (its equation `(M + A)ẍ + … + C·x = C·x_eq + A·ẍ_eq` at frequency ω,
///   with the box's hydrostatic C by hand and Capytaine's added mass A), against Capytaine's
///   Froude–Krylov + diffraction excitation;
/// - sway: the force that moves the box and its added mass with the averaged water,
///   `(M + A₂₂)·ω²·ξ_eq`, against Capytaine's;
/// - roll: about the centre of gravity, with sway eliminated from Capytaine's coupled
///   sway–roll equations (no mass coupling about G): the effective moment
///   `F₄ − A₂₄·F₂/(M + A₂₂)` and added inertia `A₄₄ − A₂₄²/(M + A₂₂)`, against
///   `(C₄₄ − ω²·A₄₄,eff)·φ_eq`;
/// - the undamped sway transfer function (1: the ship moves with the water) against
///   Capytaine's sway RAO.
///
/// Tolerances (docs/ship-motion.md argues them): in waves at least 1.5 ship lengths long, the
/// built-in figure is within 8 % of Capytaine's for heave and pitch and 10 % for the sway force,
/// and above it by at most 36 % for roll (beam seas 13 %, oblique seas more) and 17 % for the
/// sway RAO (sway coupled with roll in Capytaine). The built-in model is a raft, exact in long
/// waves; these bounds are the largest differences Capytaine shows there, rounded up. In shorter waves the raft's averages and Capytaine's diffraction part
/// ways: there the two agree within a factor of 4 wherever Capytaine's value is at least a
/// quarter of its largest for that mode and heading (the excitation's zeros, where the waves
/// along the hull cancel, fall at different wavelengths in the two).
#[cfg(test)]
mod tests {
    use std::collections::HashMap;
    use std::f64::consts::TAU;

    use super::{compare as rows, table, the_box};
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
                assert!(
                    r.builtin < 1e-6 * (1.0 + r.capytaine.abs()) + 1e-9,
                    "{} at β {}: {}",
                    r.mode,
                    r.beta,
                    r.builtin
                );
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
                assert!(
                    ratio >= lo && ratio <= hi,
                    "{} at β {}, λ/L {}: ratio {ratio}",
                    r.mode,
                    r.beta,
                    r.lambda_over_l
                );
                compared += 1;
            } else if r.capytaine >= 0.25 * top {
                assert!(
                    ratio > 0.25 && ratio < 4.0,
                    "{} at β {}, λ/L {}: ratio {ratio}",
                    r.mode,
                    r.beta,
                    r.lambda_over_l
                );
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
        let model =
            ShipResponseModel { roll: idle, pitch: idle, heave: idle, length: bx.l, breadth: bx.b, draught: bx.t };
        let omega = (TAU * G / (3.0 * bx.l)).sqrt();
        let per: f64 = format!("{:.6}", TAU / omega).parse().unwrap();
        let e = model.excitation(&WaveComponent { amplitude: 1.0, omega, phase: 0.0 }, (-90f64).to_radians(), G);
        let heave = x3[&(per.to_bits(), 90f64.to_bits(), 3f64.to_bits())][0];
        let ratio = bx.l * bx.b * e.heave / heave;
        println!("heave, beam seas, λ = 3 L: C₃₃·z_eq / Capytaine = {ratio:.3}");
        assert!(ratio > 1.25 && ratio < 1.5, "{ratio}");
    }
}
