//! The built-in ship response: one linear oscillator each for roll, pitch and heave, and a
//! raft-like surge, sway and yaw, all driven by the wave averaged over the ship's waterplane.
//!
//! For roll, pitch and heave `x`:
//!
//! ```text
//!   ẍ + 2ζω_n·ẋ + q·ẋ|ẋ| + ω_n²·x = ω_n²·x_eq(t)
//! ```
//!
//! (plus `μ·ẍ_eq` with an added-mass fraction μ, see [`Oscillator::added_mass_fraction`])
//! where `x_eq` is the attitude the wave would impose on a small, massless raft the size of
//! the waterplane (L × B), the wave's pressure taken at half the draught. Every mode uses the
//! same waterplane average (see [`ShipResponseModel::excitation`]): the elevation averaged over
//! the length and the breadth, its slope (lever-weighted) across the breadth for roll and
//! along the length for pitch. The linear transfer function is
//! `H(ω) = (ω_n² − μω²) / (ω_n² − ω² + 2iζω_nω)` ([`Oscillator::transfer`]).
//!
//! Surge, sway and yaw have no hydrostatic restoring force: in waves long against the ship a
//! floating body moves with the water around it, so the built-in model moves the ship with
//! the horizontal water-particle displacement averaged over the same waterplane (transfer
//! function 1 at zero speed, see `follow_factor` at speed), and yaws it with that
//! displacement's lever-weighted slope along the length.
//! `docs/ship-motion.md` compares all six with the panel code Capytaine.

use nalgebra::Complex;
use serde::{Deserialize, Serialize};

use crate::waves::{WaveComponent, wave_number};

/// A damped oscillator for one degree of freedom.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Oscillator {
    /// Natural period as a free-decay test measures it (the damped period), s.
    pub period: f64,
    /// Linear damping ratio ζ.
    pub damping_ratio: f64,
    /// Quadratic damping coefficient q (1/rad for angles, 1/m for heave).
    pub quadratic: f64,
    /// Added mass over total mass, `μ = A/(M + A)`, 0..1 (0: none, the paper's excitation).
    #[serde(default)]
    pub added_mass_fraction: f64,
}

impl Oscillator {
    /// Undamped natural frequency ω_n, from the damped period: `ω_d = ω_n·√(1 − ζ²)`.
    pub fn omega_n(&self) -> f64 {
        std::f64::consts::TAU / self.period / (1.0 - self.damping_ratio * self.damping_ratio).sqrt()
    }
    /// Linear transfer function from the equilibrium excitation to the response,
    /// `(ω_n² − μω²) / (ω_n² − ω² + 2iζω_nω)`.
    pub fn transfer(&self, omega: f64) -> Complex<f64> {
        let wn = self.omega_n();
        Complex::new(wn * wn - self.added_mass_fraction * omega * omega, 0.0)
            / Complex::new(wn * wn - omega * omega, 2.0 * self.damping_ratio * wn * omega)
    }
    /// `ẍ` for state `(x, ẋ)`, excitation `x_eq` and its second derivative `a_eq`:
    /// `(M + A)·ẍ + B·ẋ + C·x = C·x_eq + A·ẍ_eq` divided by `M + A`.
    #[inline]
    pub fn acceleration(&self, x: f64, v: f64, x_eq: f64, a_eq: f64) -> f64 {
        let wn = self.omega_n();
        -2.0 * self.damping_ratio * wn * v - self.quadratic * v * v.abs()
            + wn * wn * (x_eq - x)
            + self.added_mass_fraction * a_eq
    }
}

/// The built-in response model of a ship.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShipResponseModel {
    /// Roll.
    pub roll: Oscillator,
    /// Pitch.
    pub pitch: Oscillator,
    /// Heave.
    pub heave: Oscillator,
    /// Length between perpendiculars, m.
    pub length: f64,
    /// Breadth, m.
    pub breadth: f64,
    /// Draught, m.
    pub draught: f64,
}

/// Per wave component, the amplitude of each equilibrium excitation: heave (m) and yaw (rad)
/// in phase with the elevation at the reference point, the others in quadrature.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Excitation {
    /// `surge = surge·sin ψ`, m (the ship follows it: no oscillator).
    pub surge: f64,
    /// `sway = sway·sin ψ`, m (followed).
    pub sway: f64,
    /// `heave_eq = heave·cos ψ`, m.
    pub heave: f64,
    /// `roll_eq = roll·sin ψ`, rad.
    pub roll: f64,
    /// `pitch_eq = pitch·sin ψ`, rad.
    pub pitch: f64,
    /// `yaw = yaw·cos ψ`, rad (followed).
    pub yaw: f64,
}

/// `3·(sin b − b·cos b)/b³`: the slope of a sinusoid averaged (with the lever-arm weight x)
/// over a span, relative to its slope at the centre; 1 for a short span.
fn slope_average(b: f64) -> f64 {
    if b.abs() < 1e-3 { 1.0 - b * b / 10.0 } else { 3.0 * (b.sin() - b * b.cos()) / b.powi(3) }
}

/// `sin b / b`: a sinusoid averaged over a span, relative to its centre value.
fn mean_average(b: f64) -> f64 {
    if b.abs() < 1e-4 { 1.0 - b * b / 6.0 } else { b.sin() / b }
}

impl ShipResponseModel {
    /// Equilibrium excitation of one component at heading μ. With the elevation
    /// `ζ = a·cos(ψ − k·r)`, `ψ = ω_e·t − ε` the phase at the reference point, and the waves
    /// travelling along `(cos μ, −sin μ)` (so `k_x = k·cos μ`, `k_y = −k·sin μ`), averaged over
    /// the waterplane `|x| ≤ L/2, |y| ≤ B/2` at the depth `T/2`:
    /// - heave: `z_eq = a·G_L·G_B·F_T·cos ψ` (the mean elevation);
    /// - roll: `φ_eq = ∂ζ/∂y = a·k_y·F_B·G_L·F_T·sin ψ` (the slope across the breadth, `∫y·ζ/∫y²`;
    ///   positive roll lowers starboard);
    /// - pitch: `θ_eq = −∂ζ/∂x = −a·k_x·F_L·G_B·F_T·sin ψ` (positive pitch lowers the bow);
    /// - surge, sway: the horizontal particle displacement `ξ = a·F_T·sin ψ` along the wave's
    ///   direction, averaged: `a·cos μ·G_L·G_B·F_T·sin ψ` and `−a·sin μ·G_L·G_B·F_T·sin ψ`;
    /// - yaw: the lever-weighted slope of the sway displacement along the length,
    ///   `∫x·ξ_y/∫x² = a·sin μ·k_x·F_L·G_B·F_T·cos ψ`;
    ///
    /// with `G = sin b/b` a sinusoid averaged over a span, `F = 3(sin b − b cos b)/b³` its
    /// lever-weighted slope relative to the slope at the centre (`b = k_x·L/2` for the length,
    /// `k_y·B/2` for the breadth), and `F_T = exp(−k·T/2)` the decay of the wave's pressure and
    /// orbits down to half the draught (the Smith effect).
    pub fn excitation(&self, c: &WaveComponent, heading: f64, g: f64) -> Excitation {
        let k = wave_number(c.omega, g);
        let (kx, ky) = (k * heading.cos(), -k * heading.sin());
        let depth = (-k * self.draught / 2.0).exp();
        let (bl, bb) = (kx * self.length / 2.0, ky * self.breadth / 2.0);
        let (fl, fb) = (slope_average(bl), slope_average(bb));
        let (gl, gb) = (mean_average(bl), mean_average(bb));
        let a = c.amplitude * depth;
        Excitation {
            surge: a * heading.cos() * gl * gb,
            sway: -a * heading.sin() * gl * gb,
            heave: a * gl * gb,
            roll: a * ky * fb * gl,
            pitch: -a * kx * fl * gb,
            yaw: a * heading.sin() * kx * fl * gb,
        }
    }
}
