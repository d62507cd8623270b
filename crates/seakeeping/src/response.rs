//! The built-in ship response: one linear oscillator each for roll, pitch and heave, driven
//! by the wave's Froude–Krylov (wave-slope and mean-elevation) excitation.
//!
//! For each degree of freedom `x`:
//!
//! ```text
//!   ẍ + 2ζω_n·ẋ + q·ẋ|ẋ| + ω_n²·x = ω_n²·x_eq(t)
//! ```
//!
//! where `x_eq` is the attitude the wave surface would impose on a small, massless raft: the
//! wave slope for roll and pitch, the elevation for heave, each averaged over the ship's
//! breadth, length and draught (see [`ShipResponseModel::excitation`]). The linear transfer
//! function is `H(ω) = ω_n² / (ω_n² − ω² + 2iζω_nω)`.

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
}

impl Oscillator {
    /// Undamped natural frequency ω_n, from the damped period: `ω_d = ω_n·√(1 − ζ²)`.
    pub fn omega_n(&self) -> f64 {
        std::f64::consts::TAU / self.period / (1.0 - self.damping_ratio * self.damping_ratio).sqrt()
    }
    /// Linear transfer function from the equilibrium excitation to the response.
    pub fn transfer(&self, omega: f64) -> Complex<f64> {
        let wn = self.omega_n();
        Complex::new(wn * wn, 0.0) / Complex::new(wn * wn - omega * omega, 2.0 * self.damping_ratio * wn * omega)
    }
    /// `ẍ` for state `(x, ẋ)` and excitation `x_eq`.
    #[inline]
    pub fn acceleration(&self, x: f64, v: f64, x_eq: f64) -> f64 {
        let wn = self.omega_n();
        -2.0 * self.damping_ratio * wn * v - self.quadratic * v * v.abs() + wn * wn * (x_eq - x)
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

/// Per wave component, the amplitude of each equilibrium excitation: heave (m) in phase with
/// the elevation at the reference point, roll and pitch (rad) in quadrature.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Excitation {
    /// `heave_eq = heave·cos ψ`, m.
    pub heave: f64,
    /// `roll_eq = roll·sin ψ`, rad.
    pub roll: f64,
    /// `pitch_eq = pitch·sin ψ`, rad.
    pub pitch: f64,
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
    /// Equilibrium excitation of one component at heading μ. With the elevation at the
    /// reference point `a·cos ψ` and the waves travelling along `(cos μ, −sin μ)`:
    /// - roll: `φ_eq = ∂ζ/∂y = −a·k·sin μ·F_B·F_T·sin ψ` (positive roll lowers starboard);
    /// - pitch: `θ_eq = −∂ζ/∂x = −a·k·cos μ·F_L·F_T·sin ψ` (positive pitch lowers the bow);
    /// - heave: `z_eq = a·G_L·F_T·cos ψ`;
    ///
    /// with `F_B`, `F_L` the slope averaged over the breadth and the length
    /// (`3(sin b − b cos b)/b³`, `b = k_y·B/2` or `k_x·L/2`), `G_L = sin b/b` the elevation
    /// averaged over the length, and `F_T = exp(−k·T/2)` the decay of the wave pressure down
    /// to half the draught (the Smith effect).
    pub fn excitation(&self, c: &WaveComponent, heading: f64, g: f64) -> Excitation {
        let k = wave_number(c.omega, g);
        let (kx, ky) = (k * heading.cos(), -k * heading.sin());
        let depth = (-k * self.draught / 2.0).exp();
        let fb = slope_average(ky * self.breadth / 2.0);
        let fl = slope_average(kx * self.length / 2.0);
        let gl = mean_average(kx * self.length / 2.0);
        Excitation {
            heave: c.amplitude * gl * depth,
            roll: c.amplitude * ky * fb * depth,
            pitch: -c.amplitude * kx * fl * depth,
        }
    }
}
