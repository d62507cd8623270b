//! The in-process run loop: ship-motion samples in, trailer outputs out, statistics kept.

use lashsim_model::{DynamicsError, Outcome, Outputs, Simulator, Watch};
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
    /// Tension statistics over the statistics window, kN.
    pub tension_kn: Stat,
    /// Largest tension over the whole run, start-up included, kN.
    pub run_max_kn: f64,
    /// Maximum securing load, kN.
    pub msl_kn: f64,
    /// Peak tension (in the window) over MSL.
    pub peak_utilisation: f64,
}

/// Summary of one support's vertical reaction (both sides), kN.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SupportSummary {
    /// Name.
    pub name: String,
    /// "trestle" or "suspension".
    pub kind: String,
    /// Vertical reaction statistics over the statistics window, kN.
    pub reaction_kn: Stat,
    /// Largest vertical reaction over the whole run, kN.
    pub run_max_kn: f64,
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
    /// The part of the run the statistics are taken over.
    pub statistics: lashsim_scenario::StatisticsWindow,
    /// Per lashing.
    pub lashings: Vec<LashingSummary>,
    /// Per support.
    pub supports: Vec<SupportSummary>,
    /// The run's verdict.
    pub verdict: crate::verdict::Verdict,
}

/// Statistics gathered step by step.
#[derive(Debug)]
pub struct SummaryBuilder {
    lashing: Vec<Stat>,
    support: Vec<Stat>,
    lashing_max: Vec<f64>,
    support_max: Vec<f64>,
    window: lashsim_scenario::StatisticsWindow,
    steps: u64,
    t: f64,
    /// Per lashing, the load the verdict's criterion judges it against, N.
    limit: Vec<f64>,
    /// Per lashing, when its tension first exceeded `limit` in the window.
    first_over: Vec<Option<f64>>,
}

impl SummaryBuilder {
    /// Empty statistics for a model.
    pub fn new(built: &Built) -> Self {
        let p = built.model.params();
        Self {
            lashing: vec![Stat::default(); p.lashings.len()],
            support: vec![Stat::default(); p.supports.len()],
            lashing_max: vec![0.0; p.lashings.len()],
            support_max: vec![0.0; p.supports.len()],
            window: built.statistics.clone(),
            steps: 0,
            t: 0.0,
            limit: p
                .lashings
                .iter()
                .map(|l| crate::verdict::Verdict::limit(built.criterion, l.msl, l.breaking_load))
                .collect(),
            first_over: vec![None; p.lashings.len()],
        }
    }
    /// Add one step's outputs.
    pub fn push(&mut self, out: &Outputs) {
        let supports = self.support.len();
        self.push_step(out.t, out.lashings.iter().map(|l| l.tension), (0..supports).map(|i| out.support_reaction(i)));
    }
    /// Add one step from its lashings' tensions and its supports' vertical reactions (both
    /// sides), N, in scenario order: [`SummaryBuilder::push`] from what a recording holds.
    pub fn push_step(
        &mut self,
        t: f64,
        tensions: impl IntoIterator<Item = f64>,
        reactions: impl IntoIterator<Item = f64>,
    ) {
        let inside = self.window.holds(t);
        for (i, ((s, m), x)) in self.lashing.iter_mut().zip(&mut self.lashing_max).zip(tensions).enumerate() {
            *m = m.max(x);
            if inside {
                s.push(x);
                if x > self.limit[i] && self.first_over[i].is_none() {
                    self.first_over[i] = Some(t);
                }
            }
        }
        for ((s, m), r) in self.support.iter_mut().zip(&mut self.support_max).zip(reactions) {
            *m = m.max(r);
            if inside {
                s.push(r);
            }
        }
        self.steps += 1;
        self.t = t;
    }
    /// The verdict on the run's `outcome`, with the peaks seen so far.
    pub fn verdict(&self, built: &Built, outcome: &Outcome) -> crate::verdict::Verdict {
        let peaks: Vec<f64> = self.lashing.iter().map(|s| s.peak).collect();
        crate::verdict::Verdict::new(built.model.params(), built.criterion, &peaks, &self.first_over, outcome)
    }
    /// The summary, in kN, with the verdict on the run's `outcome`.
    pub fn finish(&self, name: &str, built: &Built, outcome: &Outcome) -> Summary {
        let p = built.model.params();
        Summary {
            verdict: self.verdict(built, outcome),
            scenario: name.to_string(),
            duration_s: self.t,
            // The first sample is the settled start, not a step.
            steps: self.steps.saturating_sub(1),
            statistics: self.window.clone(),
            lashings: p
                .lashings
                .iter()
                .zip(&self.lashing)
                .zip(&self.lashing_max)
                .map(|((l, s), m)| LashingSummary {
                    id: l.id.clone(),
                    side: l.side.name().to_string(),
                    tension_kn: s.scaled(1e-3),
                    run_max_kn: m * 1e-3,
                    msl_kn: l.msl * 1e-3,
                    peak_utilisation: s.peak / l.msl,
                })
                .collect(),
            supports: p
                .supports
                .iter()
                .zip(&self.support)
                .zip(&self.support_max)
                .map(|((sp, s), m)| SupportSummary {
                    name: sp.name.clone(),
                    kind: format!("{:?}", sp.kind).to_lowercase(),
                    reaction_kn: s.scaled(1e-3),
                    run_max_kn: m * 1e-3,
                })
                .collect(),
        }
    }
}

/// The line every summary prints about its statistics window: where it starts and why,
/// and a warning when it holds the start-up transient.
pub fn write_window(
    o: &mut impl std::io::Write,
    w: &lashsim_scenario::StatisticsWindow,
    duration_s: f64,
) -> std::io::Result<()> {
    writeln!(o, "window    statistics from {:.1} s to {:.1} s ({})", w.from_s, duration_s, w.reason)?;
    if w.includes_start_up {
        writeln!(o, "warning   the peaks below include the start-up transient: they are not steady-state figures")?;
    }
    Ok(())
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

/// How an in-process run ended.
#[derive(Debug)]
pub struct Finished {
    /// The simulator, at the last step taken.
    pub sim: Simulator,
    /// The last step taken.
    pub last: u64,
    /// What happened to the cargo: events, slip, lift-off, displacement and tilt.
    pub outcome: Outcome,
}

impl Finished {
    /// Whether the run ended as it should: at its last step, or where its cargo was lost
    /// (the model does not hold past that point, so the run stops there).
    pub fn completed(&self, steps: u64) -> bool {
        self.last == steps || self.outcome.lost.is_some()
    }
}

/// Run `steps` exchange steps in process, calling `on_step` with each step's index, ship
/// sample and outputs (step 0 is the settled start). Ship motion is sampled at `k·step`,
/// never by accumulating time, so that every process computes the same instants.
pub fn run(
    built: &Built,
    steps: u64,
    mut on_step: impl FnMut(u64, &ShipMotion, &Simulator, &Outputs),
) -> Result<Simulator, RunError> {
    run_until(built, steps, |s| {
        on_step(s.k, s.ship, s.sim, s.out);
        ControlFlow::Continue(())
    })
    .map(|f| f.sim)
}

/// One step of an in-process run, as [`run_until`] hands it over.
#[derive(Debug)]
pub struct Step<'a> {
    /// Its index (0 is the settled start).
    pub k: u64,
    /// The ship's motion at its end.
    pub ship: &'a ShipMotion,
    /// The simulator at its end.
    pub sim: &'a Simulator,
    /// Its outputs.
    pub out: &'a Outputs,
    /// The events seen in it, in order.
    pub events: &'a [lashsim_model::Event],
}

/// As [`run`], but `on_step` may stop the run early, and the run stops by itself where its
/// cargo is lost (after `on_step` has seen that step).
pub fn run_until(
    built: &Built,
    steps: u64,
    mut on_step: impl FnMut(&Step) -> ControlFlow<()>,
) -> Result<Finished, RunError> {
    let mut motion = built.motion.generator(built.step)?;
    let mut sim = Simulator::new(built.model.clone());
    let mut watch = Watch::new(&built.model, built.limits);
    let mut out = Outputs::new(&built.model);
    let mut prev = motion.sample(0)?;
    sim.outputs(&prev, &mut out);
    let _ = watch.observe(&sim, &out);
    let events = &watch.outcome().events[..];
    if on_step(&Step { k: 0, ship: &prev, sim: &sim, out: &out, events }).is_break() {
        return Ok(Finished { sim, last: 0, outcome: watch.outcome().clone() });
    }
    for k in 1..=steps {
        let next = motion.sample(k)?;
        sim.advance(&prev, &next, built.substeps)?;
        sim.outputs(&next, &mut out);
        let seen = watch.outcome().events.len();
        let lost = watch.observe(&sim, &out).is_break();
        let events = &watch.outcome().events[seen..];
        if on_step(&Step { k, ship: &next, sim: &sim, out: &out, events }).is_break() || lost {
            return Ok(Finished { sim, last: k, outcome: watch.outcome().clone() });
        }
        prev = next;
    }
    Ok(Finished { sim, last: steps, outcome: watch.outcome().clone() })
}
