//! The in-process run loop: ship-motion samples in, trailer outputs out, statistics kept.

use lashsim_model::{DynamicsError, Outputs, Simulator};
use lashsim_scenario::Built;
use lashsim_seakeeping::{MotionError, ShipMotion};
use serde::Serialize;
use std::ops::ControlFlow;

/// Running peak, mean and last value of a signal.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Stat {
    /// Largest value seen.
    pub peak: f64,
    /// Mean over the samples.
    pub mean: f64,
    /// Last value.
    #[serde(rename = "final")]
    pub last: f64,
    #[serde(skip)]
    sum: f64,
    #[serde(skip)]
    n: u64,
}

impl Stat {
    /// Add a sample.
    pub fn push(&mut self, x: f64) {
        if self.n == 0 || x > self.peak {
            self.peak = x;
        }
        self.sum += x;
        self.n += 1;
        self.mean = self.sum / self.n as f64;
        self.last = x;
    }
    /// Scale every figure (for unit conversion).
    pub fn scaled(&self, k: f64) -> Self {
        Self { peak: self.peak * k, mean: self.mean * k, last: self.last * k, ..*self }
    }
}

/// Summary of one lashing over a run, kN.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LashingSummary {
    /// Identifier.
    pub id: String,
    /// "port" or "starboard".
    pub side: String,
    /// Tension statistics, kN.
    pub tension_kn: Stat,
    /// Maximum securing load, kN.
    pub msl_kn: f64,
    /// Peak tension over MSL.
    pub peak_utilisation: f64,
}

/// Summary of one support's vertical reaction (both sides), kN.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SupportSummary {
    /// Name.
    pub name: String,
    /// "trestle" or "suspension".
    pub kind: String,
    /// Vertical reaction statistics, kN.
    pub reaction_kn: Stat,
}

/// What `lashsim simulate --summary-json` writes.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Exchange steps taken.
    pub steps: u64,
    /// Per lashing.
    pub lashings: Vec<LashingSummary>,
    /// Per support.
    pub supports: Vec<SupportSummary>,
}

/// Statistics gathered step by step.
#[derive(Debug)]
pub struct SummaryBuilder {
    lashing: Vec<Stat>,
    support: Vec<Stat>,
    steps: u64,
    t: f64,
}

impl SummaryBuilder {
    /// Empty statistics for a model.
    pub fn new(built: &Built) -> Self {
        let p = built.model.params();
        Self {
            lashing: vec![Stat::default(); p.lashings.len()],
            support: vec![Stat::default(); p.supports.len()],
            steps: 0,
            t: 0.0,
        }
    }
    /// Add one step's outputs.
    pub fn push(&mut self, out: &Outputs) {
        for (s, l) in self.lashing.iter_mut().zip(&out.lashings) {
            s.push(l.tension);
        }
        for (i, s) in self.support.iter_mut().enumerate() {
            s.push(out.support_reaction(i));
        }
        self.steps += 1;
        self.t = out.t;
    }
    /// The summary, in kN.
    pub fn finish(&self, name: &str, built: &Built) -> Summary {
        let p = built.model.params();
        Summary {
            scenario: name.to_string(),
            duration_s: self.t,
            // The first sample is the settled start, not a step.
            steps: self.steps.saturating_sub(1),
            lashings: p
                .lashings
                .iter()
                .zip(&self.lashing)
                .map(|(l, s)| LashingSummary {
                    id: l.id.clone(),
                    side: l.side.name().to_string(),
                    tension_kn: s.scaled(1e-3),
                    msl_kn: l.msl * 1e-3,
                    peak_utilisation: s.peak / l.msl,
                })
                .collect(),
            supports: p
                .supports
                .iter()
                .zip(&self.support)
                .map(|(sp, s)| SupportSummary {
                    name: sp.name.clone(),
                    kind: format!("{:?}", sp.kind).to_lowercase(),
                    reaction_kn: s.scaled(1e-3),
                })
                .collect(),
        }
    }
}

/// Why a run stopped.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The ship-motion source failed.
    #[error("ship motion: {0}")]
    Motion(#[from] MotionError),
    /// The trailer dynamics stopped.
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
}

/// Run `steps` exchange steps in process, calling `on_step` with each step's index, ship
/// sample and outputs (step 0 is the settled start). Ship motion is sampled at `k·step`,
/// never by accumulating time, so that every process computes the same instants.
pub fn run(
    built: &Built,
    steps: u64,
    mut on_step: impl FnMut(u64, &ShipMotion, &Simulator, &Outputs),
) -> Result<Simulator, RunError> {
    run_until(built, steps, |k, m, s, o| {
        on_step(k, m, s, o);
        ControlFlow::Continue(())
    })
    .map(|(sim, _)| sim)
}

/// As [`run`], but `on_step` may stop the run early; returns the simulator and the last step.
pub fn run_until(
    built: &Built,
    steps: u64,
    mut on_step: impl FnMut(u64, &ShipMotion, &Simulator, &Outputs) -> ControlFlow<()>,
) -> Result<(Simulator, u64), RunError> {
    let mut motion = built.motion.generator(built.step)?;
    let mut sim = Simulator::new(built.model.clone());
    let mut out = Outputs::new(&built.model);
    let mut prev = motion.sample(0)?;
    sim.outputs(&prev, &mut out);
    if on_step(0, &prev, &sim, &out).is_break() {
        return Ok((sim, 0));
    }
    for k in 1..=steps {
        let next = motion.sample(k)?;
        sim.advance(&prev, &next, built.substeps)?;
        sim.outputs(&next, &mut out);
        if on_step(k, &next, &sim, &out).is_break() {
            return Ok((sim, k));
        }
        prev = next;
    }
    Ok((sim, steps))
}
