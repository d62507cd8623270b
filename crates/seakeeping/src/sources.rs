//! Synthesised ship-motion sources that need no wave model: still, static attitude, harmonic.

use serde::{Deserialize, Serialize};

use crate::{ShipMotion, dof};

/// A smooth start: `s(τ) = 10τ³ − 15τ⁴ + 6τ⁵` for `τ = t/duration` in 0..1, then 1.
///
/// Its first and second derivatives vanish at both ends, so a ramped motion starts from
/// rest without an impulse and joins the steady motion without a jump in acceleration.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Ramp {
    /// Ramp duration, s (0 for none).
    pub duration: f64,
}

impl Ramp {
    /// `(s, ds/dt, d²s/dt²)` at time `t`.
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        if self.duration <= 0.0 || t >= self.duration {
            return (1.0, 0.0, 0.0);
        }
        if t <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        let d = self.duration;
        let x = t / d;
        let s = x * x * x * (10.0 + x * (-15.0 + 6.0 * x));
        let ds = 30.0 * x * x * (1.0 - x) * (1.0 - x) / d;
        let dds = 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x) / (d * d);
        (s, ds, dds)
    }

    /// The ramped signal `s(t)·x(t)` and its first two derivatives, by the product rule,
    /// from the signal's `[x, ẋ, ẍ]` at `t`.
    pub fn apply(&self, t: f64, [x, v, a]: [f64; 3]) -> [f64; 3] {
        let (s, ds, dds) = self.eval(t);
        [s * x, ds * x + s * v, dds * x + 2.0 * ds * v + s * a]
    }
}

/// A ship held at a constant heel and trim, reached through a [`Ramp`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StaticAttitude {
    /// Heel (roll) angle, rad; positive lowers starboard.
    pub heel: f64,
    /// Trim (pitch) angle, rad; positive lowers the bow.
    pub trim: f64,
    /// How the attitude is reached from level.
    pub ramp: Ramp,
}

/// One harmonic degree of freedom, `A·sin(2πt/T + phase)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HarmonicDof {
    /// Amplitude (m for translations, rad for angles).
    pub amplitude: f64,
    /// Period, s.
    pub period: f64,
    /// Phase, rad.
    pub phase: f64,
}

/// Prescribed harmonic motion in each degree of freedom, as Turnbull & Dawson used,
/// multiplied by a start-up [`Ramp`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Harmonic {
    /// Per degree of freedom, in [`dof`] order; `None` holds it at zero.
    pub dofs: [Option<HarmonicDof>; 6],
    /// Start-up ramp.
    pub ramp: Ramp,
}

/// Waves and the ship's response to them: a regular wave is one component, an irregular sea
/// many (see [`crate::Spectrum::discretise`]).
#[derive(Clone, Debug, PartialEq)]
pub struct WaveMotion {
    /// The wave components.
    pub components: Vec<crate::WaveComponent>,
    /// Heading μ, rad (see [`crate::waves`] for the convention).
    pub heading: f64,
    /// Ship speed, m/s.
    pub speed: f64,
    /// How the ship responds.
    pub response: Response,
    /// Start-up ramp on the excitation (model) or the response (RAO).
    pub ramp: Ramp,
    /// Gravitational acceleration, m/s².
    pub gravity: f64,
}

/// The ship's response to waves.
#[derive(Clone, Debug, PartialEq)]
pub enum Response {
    /// The built-in roll, pitch and heave oscillators, integrated in time (quadratic damping
    /// included).
    Model(crate::ShipResponseModel),
    /// Motion RAOs, superposed in the frequency domain (linear).
    Rao(std::sync::Arc<crate::RaoTable>),
}

/// Free decay of the built-in model from an initial attitude: the numerical decay tests of
/// the paper's Figures 12 and 13.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Decay {
    /// The oscillators.
    pub model: crate::ShipResponseModel,
    /// Initial roll, rad.
    pub roll: f64,
    /// Initial pitch, rad.
    pub pitch: f64,
    /// Initial heave, m.
    pub heave: f64,
}

/// Where ship motion comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum MotionSource {
    /// The ship at rest on a level keel.
    Still,
    /// A constant heel and trim.
    Static(StaticAttitude),
    /// Prescribed harmonic motion.
    Harmonic(Harmonic),
    /// Regular or irregular waves.
    Waves(WaveMotion),
    /// Free decay.
    Decay(Decay),
    /// A recorded time series.
    Replay(std::sync::Arc<crate::Replay>),
}

impl MotionSource {
    /// The motion at time `t` of a source that is a pure function of time (still, static,
    /// harmonic, replay); `None` for sources that integrate in time (use
    /// [`MotionSource::generator`]).
    pub fn sample_pure(&self, t: f64) -> Option<ShipMotion> {
        let mut m = ShipMotion::still(t);
        match self {
            MotionSource::Still => {}
            MotionSource::Static(s) => {
                let (r, dr, ddr) = s.ramp.eval(t);
                for (i, angle) in [(dof::ROLL, s.heel), (dof::PITCH, s.trim)] {
                    m.disp[i] = angle * r;
                    m.vel[i] = angle * dr;
                    m.acc[i] = angle * ddr;
                }
            }
            MotionSource::Harmonic(h) => {
                for (i, d) in h.dofs.iter().enumerate() {
                    let Some(d) = d else { continue };
                    let w = std::f64::consts::TAU / d.period;
                    let (s, c) = (w * t + d.phase).sin_cos();
                    let a = d.amplitude;
                    [m.disp[i], m.vel[i], m.acc[i]] = h.ramp.apply(t, [a * s, a * w * c, -a * w * w * s]);
                }
            }
            MotionSource::Replay(r) => return Some(r.sample(t)),
            MotionSource::Waves(_) | MotionSource::Decay(_) => return None,
        }
        Some(m)
    }

    /// The motion at time `t`, for sources that are pure functions of time.
    ///
    /// # Panics
    /// For wave and decay sources, which integrate in time: use [`MotionSource::generator`].
    pub fn sample(&self, t: f64) -> ShipMotion {
        self.sample_pure(t).expect("wave and decay sources are sampled through MotionSource::generator")
    }

    /// How long this source takes to settle into its steady motion, s, and why: the time
    /// before which a peak would be a start-up transient rather than a response to the sea.
    ///
    /// - Waves through the built-in model: the ramp plus three decay times `τ = 1/(ζ·ω_n)` of
    ///   the slowest-decaying oscillator (roll, usually). A free oscillation of a linear
    ///   oscillator decays as `e^{−t/τ}` (its closed-form solution), so after `3τ` what the
    ///   start excited is down to `e^{−3}` ≈ 5 % of its initial amplitude. The quadratic
    ///   damping only shortens the decay, so leaving it out errs on the late side. An
    ///   undamped oscillator never settles: `None`.
    /// - Waves through RAOs, harmonic motion, a static attitude: the ramp (these sources are
    ///   steady once the ramp ends; they integrate nothing that could ring on).
    /// - Still ship, free decay, a replayed record: 0 (a decay is all transient, and a
    ///   record is what it is).
    pub fn start_up(&self) -> Option<(f64, String)> {
        let ramp = |r: &Ramp| r.duration.max(0.0);
        Some(match self {
            MotionSource::Still => (0.0, "a still ship has no start-up".into()),
            MotionSource::Decay(_) => (0.0, "a free decay is all transient: statistics from its start".into()),
            MotionSource::Replay(_) => (0.0, "a replayed record is taken as recorded".into()),
            MotionSource::Static(s) => (ramp(&s.ramp), format!("the {} s ramp to the static attitude", ramp(&s.ramp))),
            MotionSource::Harmonic(h) => {
                (ramp(&h.ramp), format!("the {} s ramp of the harmonic motion", ramp(&h.ramp)))
            }
            MotionSource::Waves(w) => match &w.response {
                Response::Rao(_) => (ramp(&w.ramp), format!("the {} s ramp of the RAO response", ramp(&w.ramp))),
                Response::Model(m) => {
                    let mut slowest = ("roll", 0.0f64);
                    for (name, o) in [("roll", &m.roll), ("pitch", &m.pitch), ("heave", &m.heave)] {
                        let rate = o.damping_ratio * o.omega_n();
                        if !(rate > 0.0 && rate.is_finite()) {
                            return None;
                        }
                        if 1.0 / rate > slowest.1 {
                            slowest = (name, 1.0 / rate);
                        }
                    }
                    let (name, tau) = slowest;
                    (
                        ramp(&w.ramp) + 3.0 * tau,
                        format!(
                            "the {} s ramp + 3 {name} decay times (3 × {tau:.1} s, 1/(ζ·ω_n)): the start-up transient down to 5 %",
                            ramp(&w.ramp)
                        ),
                    )
                }
            },
        })
    }

    /// A generator of samples at `k·step`, k = 0, 1, 2, …
    pub fn generator(&self, step: f64) -> Result<crate::MotionGenerator, crate::MotionError> {
        crate::MotionGenerator::new(self.clone(), step)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn harmonic_roll() -> MotionSource {
        let mut dofs = [None; 6];
        dofs[dof::ROLL] = Some(HarmonicDof { amplitude: 0.2, period: 9.25, phase: 0.3 });
        MotionSource::Harmonic(Harmonic { dofs, ramp: Ramp { duration: 9.25 } })
    }

    /// Rates and accelerations agree with central differences of the displacement,
    /// inside the ramp and after it.
    #[test]
    fn derivatives_match_finite_differences() {
        let src = harmonic_roll();
        let h = 1e-4;
        for &t in &[1.0, 4.6, 8.0, 12.0, 30.0] {
            let (m0, mp, mm) = (src.sample(t), src.sample(t + h), src.sample(t - h));
            let v = (mp.disp[dof::ROLL] - mm.disp[dof::ROLL]) / (2.0 * h);
            let a = (mp.disp[dof::ROLL] - 2.0 * m0.disp[dof::ROLL] + mm.disp[dof::ROLL]) / (h * h);
            assert!((v - m0.vel[dof::ROLL]).abs() < 1e-7, "t={t}: {v} vs {}", m0.vel[dof::ROLL]);
            assert!((a - m0.acc[dof::ROLL]).abs() < 1e-4, "t={t}: {a} vs {}", m0.acc[dof::ROLL]);
        }
    }

    #[test]
    fn ramp_starts_from_rest_and_reaches_one() {
        let r = Ramp { duration: 5.0 };
        assert_eq!(r.eval(0.0), (0.0, 0.0, 0.0));
        assert_eq!(r.eval(5.0), (1.0, 0.0, 0.0));
        let (s, _, _) = r.eval(2.5);
        assert!((s - 0.5).abs() < 1e-15);
    }
}
