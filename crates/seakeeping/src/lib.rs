//! Ship motion for lashsim.
//!
//! A [`ShipMotion`] sample is the ship's six-degree-of-freedom motion at its motion
//! reference point: displacements and Euler angles, their rates and accelerations.
//! [`ShipKinematics`] turns a sample into what a body riding on the deck feels: gravity,
//! the reference point's acceleration, and the angular velocity and acceleration, all in
//! ship axes. [`DeckPoint`] gives the earth-frame position, velocity and acceleration of
//! any point fixed to the ship.
//!
//! # Conventions
//! - Ship axes: x forward, y to port, z up, origin at the motion reference point.
//! - Earth axes: the same at rest, translating with the ship's mean forward speed.
//! - Surge, sway and heave are displacements of the reference point in earth axes.
//! - Roll φ, pitch θ and yaw ψ are Z-Y-X (yaw, then pitch, then roll) Euler angles, so the
//!   rotation from ship to earth axes is `Rz(ψ)·Ry(θ)·Rx(φ)`. Positive roll lowers the
//!   starboard side; positive pitch lowers the bow.
#![warn(missing_docs)]

/// A number for a message: the shortest text that reads back as the same `f64`, in
/// scientific notation when it is very large or very small (`1e300`, not 301 digits). Every
/// crate above this one prints numbers with it (`lashsim_scenario::num` is this).
pub fn num(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e15).contains(&x.abs()) { format!("{x:e}") } else { format!("{x}") }
}

mod generator;
mod kinematics;
pub mod rao;
pub mod replay;
pub mod response;
mod sources;
pub mod waves;

pub use generator::{MotionError, MotionGenerator, follow_factor};
pub use kinematics::{DeckPoint, ShipKinematics};
pub use rao::{RaoError, RaoTable};
pub use replay::{Replay, ReplayError};
pub use response::{Oscillator, ShipResponseModel};
pub use sources::{Decay, Harmonic, HarmonicDof, MotionSource, Ramp, Response, StaticAttitude, WaveMotion};
pub use waves::{KNOT, Spectrum, WaveComponent, encounter_frequency, wave_number};

/// Index of each degree of freedom in the six-element arrays of a [`ShipMotion`].
pub mod dof {
    /// Surge, m (earth x).
    pub const SURGE: usize = 0;
    /// Sway, m (earth y).
    pub const SWAY: usize = 1;
    /// Heave, m (earth z).
    pub const HEAVE: usize = 2;
    /// Roll φ, rad.
    pub const ROLL: usize = 3;
    /// Pitch θ, rad.
    pub const PITCH: usize = 4;
    /// Yaw ψ, rad.
    pub const YAW: usize = 5;
    /// Names in index order, for messages and CSV headers.
    pub const NAMES: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];
}

/// One sample of the ship's motion at its reference point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ShipMotion {
    /// Simulated time, s.
    pub t: f64,
    /// Surge, sway, heave (m) and roll, pitch, yaw (rad); see [`dof`].
    pub disp: [f64; 6],
    /// Time derivatives of `disp` (m/s, rad/s).
    pub vel: [f64; 6],
    /// Second time derivatives of `disp` (m/s², rad/s²).
    pub acc: [f64; 6],
    /// Wave elevation at the reference point, m (0 where the source has no waves).
    pub wave_elevation: f64,
}

impl ShipMotion {
    /// A ship at rest at time `t`.
    pub fn still(t: f64) -> Self {
        Self { t, ..Self::default() }
    }

    /// Linear interpolation of every component between two samples, `s` in 0..=1.
    ///
    /// This is the one way lashsim fills in ship motion between two exchanged samples,
    /// in process and across processes alike.
    pub fn lerp(a: &Self, b: &Self, s: f64) -> Self {
        let mix = |x: f64, y: f64| x + (y - x) * s;
        let mut out =
            Self { t: mix(a.t, b.t), wave_elevation: mix(a.wave_elevation, b.wave_elevation), ..Self::default() };
        for i in 0..6 {
            out.disp[i] = mix(a.disp[i], b.disp[i]);
            out.vel[i] = mix(a.vel[i], b.vel[i]);
            out.acc[i] = mix(a.acc[i], b.acc[i]);
        }
        out
    }

    /// The first non-finite component, by name, if any.
    pub fn first_non_finite(&self) -> Option<String> {
        if !self.t.is_finite() {
            return Some("t".into());
        }
        for (kind, arr) in [("", &self.disp), ("rate of ", &self.vel), ("acceleration of ", &self.acc)] {
            if let Some(i) = arr.iter().position(|x| !x.is_finite()) {
                return Some(format!("{kind}{}", dof::NAMES[i]));
            }
        }
        None
    }
}
