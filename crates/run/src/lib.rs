//! The in-process run loop: ship-motion samples in, trailer outputs out, statistics kept. `simulate`,
//! the sweeps and the physics tests run a built scenario through it, below the command line.

use lashsim_model::{DynamicsError, Outcome, Outputs, Simulator, Watch};
use lashsim_scenario::Built;
use lashsim_seakeeping::{MotionError, ShipMotion};
use std::ops::ControlFlow;

pub use lashsim_scenario::summary::{LashingSummary, Stat, Summary, SummaryBuilder, SupportSummary};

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
