//! Sampling a motion source at the exchange step, integrating in time where needed.

use nalgebra::Complex;

use crate::response::{Excitation, Oscillator, ShipResponseModel};
use crate::sources::{MotionSource, Response};
use crate::waves::encounter_frequency;
use crate::{ShipMotion, dof};

/// A source that cannot produce the motion asked for.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MotionError {
    /// The RAO table does not cover a wave component.
    #[error("RAO table: {0}")]
    Rao(String),
    /// The replayed record is shorter than the run.
    #[error("the replayed record ends {end:.3} s after its start; the run asks for t = {t:.3} s")]
    ReplayEnded {
        /// Length of the record, s.
        end: f64,
        /// Requested time, s.
        t: f64,
    },
    /// Samples must be asked for in order.
    #[error("sample {k} asked for after sample {last}: a time-integrated source runs forward only")]
    Backwards {
        /// Requested index.
        k: u64,
        /// Last index produced.
        last: u64,
    },
    /// A bad argument.
    #[error("{0}")]
    Invalid(String),
}

/// Unit phasors `e^{i(ω_e·t − ε)}` of every wave component, advanced in fixed increments by
/// complex rotation and re-set exactly from `sin_cos` every 1024 increments, so that the cost
/// per step is one complex product per component and the rounding error stays at 1e-13.
#[derive(Clone, Debug)]
struct Phasors {
    omega_e: Vec<f64>,
    phase: Vec<f64>,
    z: Vec<Complex<f64>>,
    rot: Vec<Complex<f64>>,
    delta: f64,
    n: u64,
}

impl Phasors {
    fn new(omega_e: Vec<f64>, phase: Vec<f64>, delta: f64) -> Self {
        let rot = omega_e.iter().map(|w| Complex::from_polar(1.0, w * delta)).collect();
        let mut p = Self { z: vec![Complex::new(1.0, 0.0); omega_e.len()], omega_e, phase, rot, delta, n: 0 };
        p.resync();
        p
    }
    fn resync(&mut self) {
        let t = self.n as f64 * self.delta;
        for ((z, w), e) in self.z.iter_mut().zip(&self.omega_e).zip(&self.phase) {
            *z = Complex::from_polar(1.0, w * t - e);
        }
    }
    fn advance(&mut self) {
        self.n += 1;
        if self.n.is_multiple_of(1024) {
            self.resync();
        } else {
            for (z, r) in self.z.iter_mut().zip(&self.rot) {
                *z *= r;
            }
        }
    }
}

/// `A·cos ψ` and its first two time derivatives, for the phasor `z = e^{iψ}` turning at `w`.
#[inline]
fn cos_terms(a: f64, z: &Complex<f64>, w: f64) -> [f64; 3] {
    [a * z.re, -a * w * z.im, -a * w * w * z.re]
}

/// `A·sin ψ` and its first two time derivatives.
#[inline]
fn sin_terms(a: f64, z: &Complex<f64>, w: f64) -> [f64; 3] {
    [a * z.im, a * w * z.re, -a * w * w * z.im]
}

/// Add `b` to `a`, element by element.
#[inline]
fn add(a: &mut [f64; 3], b: [f64; 3]) {
    for (x, y) in a.iter_mut().zip(b) {
        *x += y;
    }
}

/// The excitation at one instant: heave, roll, pitch equilibria and their second derivatives.
struct Forcing {
    x: [f64; 3],
    a: [f64; 3],
    elevation: f64,
}

#[derive(Clone, Debug)]
struct Ode {
    model: ShipResponseModel,
    exc: Vec<Excitation>,
    amplitude: Vec<f64>,
    /// Per component, the factor on the water's displacement for surge, sway and yaw: see
    /// [`follow_factor`].
    follow: Vec<f64>,
    phasors: Phasors,
    /// roll, roll rate, pitch, pitch rate, heave, heave rate.
    x: [f64; 6],
    substeps: usize,
    ramp: crate::Ramp,
}

impl Ode {
    /// Equilibrium excitation (heave, roll, pitch) with its second time derivatives, and the
    /// elevation, at the phasors' current time.
    fn forcing(&self, t: f64) -> Forcing {
        // Per mode: Σ, dΣ/dt, d²Σ/dt² of A·cos ψ (heave) or A·sin ψ (roll, pitch).
        let mut sum = [[0.0f64; 3]; 3];
        let mut e = 0.0;
        for (((z, x), a), &w) in self.phasors.z.iter().zip(&self.exc).zip(&self.amplitude).zip(&self.phasors.omega_e) {
            add(&mut sum[0], cos_terms(x.heave, z, w));
            add(&mut sum[1], sin_terms(x.roll, z, w));
            add(&mut sum[2], sin_terms(x.pitch, z, w));
            e += a * z.re;
        }
        let ramped = sum.map(|m| self.ramp.apply(t, m));
        Forcing { x: ramped.map(|m| m[0]), a: ramped.map(|m| m[2]), elevation: e * self.ramp.eval(t).0 }
    }
    /// Surge, sway and yaw at the phasors' current time `t`, each `[x, ẋ, ẍ]`: the ship moves
    /// with the averaged water (times [`follow_factor`], no oscillator), ramped like the
    /// excitation.
    fn followed(&self, t: f64) -> [[f64; 3]; 3] {
        // Per mode: Σ, dΣ/dt, d²Σ/dt² of A·sin ψ (surge, sway) or A·cos ψ (yaw).
        let mut sum = [[0.0f64; 3]; 3];
        let omegas = &self.phasors.omega_e;
        for (((z, x), &w), f) in self.phasors.z.iter().zip(&self.exc).zip(omegas).zip(&self.follow) {
            add(&mut sum[0], sin_terms(x.surge * f, z, w));
            add(&mut sum[1], sin_terms(x.sway * f, z, w));
            add(&mut sum[2], cos_terms(x.yaw * f, z, w));
        }
        sum.map(|m| self.ramp.apply(t, m))
    }
    fn deriv(&self, x: &[f64; 6], f: &Forcing) -> [f64; 6] {
        let m = &self.model;
        [
            x[1],
            m.roll.acceleration(x[0], x[1], f.x[1], f.a[1]),
            x[3],
            m.pitch.acceleration(x[2], x[3], f.x[2], f.a[2]),
            x[5],
            m.heave.acceleration(x[4], x[5], f.x[0], f.a[0]),
        ]
    }
}

#[derive(Clone, Debug)]
struct RaoSum {
    /// Complex amplitude of each mode per component, m or rad.
    amp: Vec<[Complex<f64>; 6]>,
    omega_e: Vec<f64>,
    wave: Vec<f64>,
    phasors: Phasors,
    ramp: crate::Ramp,
}

#[derive(Clone, Debug)]
enum Kind {
    Pure,
    Ode(Box<Ode>),
    Rao(Box<RaoSum>),
}

/// Produces the samples of a source at `t_k = k·step`. Pure sources can be sampled in any
/// order; time-integrated ones (waves through the built-in model, decay) run forward, and the
/// same source and step always give bit-identical samples.
#[derive(Clone, Debug)]
pub struct MotionGenerator {
    source: MotionSource,
    step: f64,
    kind: Kind,
    next: u64,
}

impl MotionGenerator {
    /// A generator for `source` at exchange step `step` (s).
    pub fn new(source: MotionSource, step: f64) -> Result<Self, MotionError> {
        if !(step.is_finite() && step > 0.0) {
            return Err(MotionError::Invalid(format!("the step must be positive, got {step}")));
        }
        let kind = match &source {
            MotionSource::Waves(w) => {
                let omega_e: Vec<f64> =
                    w.components.iter().map(|c| encounter_frequency(c.omega, w.speed, w.heading, w.gravity)).collect();
                let phase: Vec<f64> = w.components.iter().map(|c| c.phase).collect();
                match &w.response {
                    Response::Model(m) => {
                        let substeps = substeps_for(step, m, &omega_e);
                        let delta = step / substeps as f64 / 2.0;
                        Kind::Ode(Box::new(Ode {
                            model: *m,
                            exc: w.components.iter().map(|c| m.excitation(c, w.heading, w.gravity)).collect(),
                            amplitude: w.components.iter().map(|c| c.amplitude).collect(),
                            follow: w
                                .components
                                .iter()
                                .zip(&omega_e)
                                .map(|(c, we)| follow_factor(c.omega, *we))
                                .collect(),
                            phasors: Phasors::new(omega_e, phase, delta),
                            x: [0.0; 6],
                            substeps,
                            ramp: w.ramp,
                        }))
                    }
                    Response::Rao(table) => {
                        let mut amp = Vec::with_capacity(w.components.len());
                        for (c, we) in w.components.iter().zip(&omega_e) {
                            // A WAMIT table is tabulated by wave frequency at zero speed: read it
                            // at the wave's own frequency (its length, hence its steepness, are
                            // what the table's wave had), and run time at the encounter
                            // frequency. The approximation: the hull's dynamics at speed are
                            // taken as they are at zero speed (docs/ship-motion.md).
                            let rao = table.at(c.omega, w.heading).map_err(MotionError::Rao)?;
                            // A component met from behind (ω_e < 0) turns the other way. Surge,
                            // sway and yaw, which nothing restores, answer the table's force met
                            // at ω_e: their zero-speed RAO times (ω/ω_e)², as in the built-in model.
                            let follow = follow_factor(c.omega, *we);
                            let mut modes =
                                rao.map(|x| if *we < 0.0 { x.conj() * c.amplitude } else { x * c.amplitude });
                            for m in [dof::SURGE, dof::SWAY, dof::YAW] {
                                modes[m] *= follow;
                            }
                            amp.push(modes);
                        }
                        Kind::Rao(Box::new(RaoSum {
                            amp,
                            omega_e: omega_e.clone(),
                            wave: w.components.iter().map(|c| c.amplitude).collect(),
                            phasors: Phasors::new(omega_e, phase, step),
                            ramp: w.ramp,
                        }))
                    }
                }
            }
            MotionSource::Decay(d) => {
                let substeps = substeps_for(step, &d.model, &[]);
                Kind::Ode(Box::new(Ode {
                    model: d.model,
                    exc: Vec::new(),
                    amplitude: Vec::new(),
                    follow: Vec::new(),
                    phasors: Phasors::new(Vec::new(), Vec::new(), step / substeps as f64 / 2.0),
                    x: [d.roll, 0.0, d.pitch, 0.0, d.heave, 0.0],
                    substeps,
                    ramp: crate::Ramp { duration: 0.0 },
                }))
            }
            _ => Kind::Pure,
        };
        Ok(Self { source, step, kind, next: 0 })
    }

    /// The exchange step, s.
    pub fn step(&self) -> f64 {
        self.step
    }

    /// Sample `k`, at `t = k·step`.
    pub fn sample(&mut self, k: u64) -> Result<ShipMotion, MotionError> {
        let t = k as f64 * self.step;
        if let MotionSource::Replay(r) = &self.source {
            let (a, b) = r.span();
            if t > b - a + 1e-9 {
                return Err(MotionError::ReplayEnded { end: b - a, t });
            }
        }
        match &mut self.kind {
            Kind::Pure => Ok(self.source.sample_pure(t).expect("pure source")),
            Kind::Ode(ode) => {
                if k + 1 < self.next {
                    return Err(MotionError::Backwards { k, last: self.next - 1 });
                }
                while self.next <= k {
                    if self.next > 0 {
                        // Integrate from sample next−1 to sample next.
                        let t0 = (self.next - 1) as f64 * self.step;
                        let h = self.step / ode.substeps as f64;
                        for s in 0..ode.substeps {
                            let ts = t0 + s as f64 * h;
                            let f0 = ode.forcing(ts);
                            ode.phasors.advance();
                            let fm = ode.forcing(ts + h / 2.0);
                            ode.phasors.advance();
                            let f1 = ode.forcing(ts + h);
                            let x = ode.x;
                            let k1 = ode.deriv(&x, &f0);
                            let x2 = std::array::from_fn(|i| x[i] + 0.5 * h * k1[i]);
                            let k2 = ode.deriv(&x2, &fm);
                            let x3 = std::array::from_fn(|i| x[i] + 0.5 * h * k2[i]);
                            let k3 = ode.deriv(&x3, &fm);
                            let x4 = std::array::from_fn(|i| x[i] + h * k3[i]);
                            let k4 = ode.deriv(&x4, &f1);
                            ode.x =
                                std::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
                        }
                    }
                    self.next += 1;
                }
                let f = ode.forcing(t);
                let d = ode.deriv(&ode.x, &f);
                let mut m = ShipMotion::still(t);
                m.wave_elevation = f.elevation;
                for (i, (x, v, a)) in [(dof::ROLL, 0), (dof::PITCH, 2), (dof::HEAVE, 4)]
                    .map(|(i, j)| (i, (ode.x[j], ode.x[j + 1], d[j + 1])))
                {
                    m.disp[i] = x;
                    m.vel[i] = v;
                    m.acc[i] = a;
                }
                for (i, r) in [dof::SURGE, dof::SWAY, dof::YAW].into_iter().zip(ode.followed(t)) {
                    [m.disp[i], m.vel[i], m.acc[i]] = r;
                }
                Ok(m)
            }
            Kind::Rao(sum) => {
                if k < sum.phasors.n {
                    return Err(MotionError::Backwards { k, last: sum.phasors.n });
                }
                while sum.phasors.n < k {
                    sum.phasors.advance();
                }
                let mut m = ShipMotion::still(t);
                // Per mode: Σ Re{ξ·a·e^{iψ}} and its first two time derivatives.
                let mut sums = [[0.0f64; 3]; 6];
                let mut elevation = 0.0;
                for (((z, amp), &w), wa) in sum.phasors.z.iter().zip(&sum.amp).zip(&sum.omega_e).zip(&sum.wave) {
                    elevation += wa * z.re;
                    for (s, x) in sums.iter_mut().zip(amp) {
                        add(s, cos_terms(1.0, &(x * z), w));
                    }
                }
                for (i, s) in sums.into_iter().enumerate() {
                    [m.disp[i], m.vel[i], m.acc[i]] = sum.ramp.apply(t, s);
                }
                m.wave_elevation = sum.ramp.eval(t).0 * elevation;
                Ok(m)
            }
        }
    }
}

/// The factor on the water's displacement with which the ship surges, sways and yaws, for a
/// component of wave frequency ω met at ω_e: `(ω/ω_e)²`, at most 25.
///
/// What moves a body with no restoring force is the force of the water's acceleration,
/// `(M + A)·ω²·ξ` (Froude–Krylov and the added mass, in waves long against the body), and the
/// ship meets that force at ω_e: its acceleration is the water's, `ω²·ξ`, and its displacement
/// `ω²·ξ/ω_e²`. At zero speed that is the water's own displacement. Overtaken by following
/// waves (|ω_e| → 0) a body without surge damping would drift without bound; the factor stops
/// at 25 (|ω_e| = ω/5, encounter periods five times the wave's), where the ship's own
/// resistance, which the model leaves out, would long have taken over.
pub fn follow_factor(omega: f64, omega_e: f64) -> f64 {
    let r = omega / omega_e.abs().max(1e-12);
    (r * r).min(25.0)
}

/// RK4 substeps per exchange step: at least 60 per shortest period in play.
fn substeps_for(step: f64, m: &ShipResponseModel, omega_e: &[f64]) -> usize {
    let oscillators: [&Oscillator; 3] = [&m.roll, &m.pitch, &m.heave];
    let mut w_max = oscillators.iter().map(|o| o.omega_n()).fold(0.0, f64::max);
    for w in omega_e {
        w_max = w_max.max(w.abs());
    }
    let t_min = std::f64::consts::TAU / w_max.max(1e-9);
    ((step * 60.0 / t_min).ceil() as usize).max(1)
}
