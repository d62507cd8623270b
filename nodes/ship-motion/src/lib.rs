//! The ship-motion node: publishes the ship's motion at the motion reference point every
//! step on `lashsim/<run>/ship/motion`, generated from the scenario's motion source or read
//! from a recording (`lashsim replay --resimulate`), paced by the wall clock on request.

use std::time::{Duration, Instant};

use anyhow::{Context, Result, anyhow, bail};
use iceoryx2::prelude::*;
use lashsim_bus::{Outlet, SHIP_PACED, Timing, check_peers, ship_event, stopped, writeln_err};
use lashsim_messages::{LashingsMsg, Message, ShipMotionMsg, Topic};
use lashsim_scenario::Built;

/// Where the ship-motion node's samples come from.
#[derive(Debug)]
pub enum ShipSource {
    /// The scenario's motion, generated step by step.
    Scenario,
    /// Samples recorded earlier (`lashsim replay --resimulate`), one per step from step 0.
    Recorded(Vec<ShipMotionMsg>),
}

/// The ship-motion messages of a recording, checked against the run they are to drive:
/// one per step from step 0, `step` apart.
pub fn recorded_ship_motion(path: &std::path::Path, built: &Built) -> Result<Vec<ShipMotionMsg>> {
    let rec = lashsim_recording::read::Recording::open(path)?;
    let msgs = ship_samples(&rec, usize::MAX)?;
    for w in &rec.warnings {
        writeln_err(&format!("warning: {}: {w}", path.display()));
    }
    check_ship_samples(path, built, &msgs, msgs.len() as u64)?;
    Ok(msgs)
}

/// [`recorded_ship_motion`]'s checks, before any process starts, without reading the whole
/// file when it has a summary: the count from its statistics, the spacing from its first two
/// samples. (The ship-motion node then reads it whole and checks every sample.)
pub fn check_recorded_ship_motion(path: &std::path::Path, built: &Built) -> Result<()> {
    check_recorded_ship_motion_in(&lashsim_recording::read::Recording::open(path)?, built)
}

/// [`check_recorded_ship_motion`] on a recording already open.
pub fn check_recorded_ship_motion_in(rec: &lashsim_recording::read::Recording, built: &Built) -> Result<()> {
    let path = rec.path.as_path();
    let count = rec.indexed_channels().and_then(|ch| {
        ch.into_iter().find(|c| lashsim_recording::read::topic_index(&c.topic) == Some(0)).map(|c| c.count)
    });
    match count {
        Some(n) => check_ship_samples(path, built, &ship_samples(rec, 2)?, n),
        None => recorded_ship_motion(path, built).map(drop),
    }
}

/// Up to `most` of a recording's ship-motion samples, in order.
fn ship_samples(rec: &lashsim_recording::read::Recording, most: usize) -> Result<Vec<ShipMotionMsg>> {
    let mut msgs = Vec::new();
    let warnings = rec.for_each(0, u64::MAX, |m| {
        if m.index == Some(0) {
            let msg =
                ShipMotionMsg::read_cdr(&m.data).with_context(|| format!("{}: ship motion", rec.path.display()))?;
            msgs.push(msg);
        }
        Ok(if msgs.len() >= most { std::ops::ControlFlow::Break(()) } else { std::ops::ControlFlow::Continue(()) })
    })?;
    for w in &warnings {
        writeln_err(&format!("warning: {}: {w}", rec.path.display()));
    }
    Ok(msgs)
}

/// Samples `msgs` (the first of `count`) can drive `built`: one per step from step 0, the
/// scenario's step apart, at least as many as its run needs.
fn check_ship_samples(path: &std::path::Path, built: &Built, msgs: &[ShipMotionMsg], count: u64) -> Result<()> {
    for (k, m) in msgs.iter().enumerate() {
        if m.step != k as u64 {
            bail!(
                "{}: ship-motion sample {k} has step {}: the recording's samples are not contiguous",
                path.display(),
                m.step
            );
        }
    }
    if let [a, b, ..] = msgs {
        let dt = b.t - a.t;
        if (dt - built.step).abs() > 1e-9 * built.step.max(1.0) {
            bail!(
                "{}: the recorded motion is sampled every {dt} s, but the scenario's solver.step_s is {} s",
                path.display(),
                built.step
            );
        }
    }
    if count < built.steps + 1 {
        bail!(
            "{}: the recording holds {count} ship-motion samples; the scenario's run needs {} (set solver.duration_s to at most {} s)",
            path.display(),
            built.steps + 1,
            count.saturating_sub(1) as f64 * built.step
        );
    }
    Ok(())
}

/// A test's gate on a run (the hidden `--hold-at-step` of `launch` and of this node): once
/// step `step` is published the node says so on its standard error, `held at step N`, and
/// publishes nothing more until the file `release` exists (without one, until it is
/// stopped). A test acts on a run at a step it chose, without pacing the run by the wall
/// clock to have time to act. With `--realtime`, the steps up to the hold go at full speed
/// and the pacing starts from the held step when it is released.
#[derive(Debug, Clone, Default)]
pub struct Hold {
    /// The last step published before the hold.
    pub step: u64,
    /// The file whose existence releases the hold.
    pub release: Option<std::path::PathBuf>,
}

/// How long a held ship-motion node waits to see the trailer reach the held step before it
/// announces the hold all the same (the trailer may be in another domain, across a link).
const HOLD_WATCH: Duration = Duration::from_secs(10);

impl Hold {
    /// Announce the hold once the trailer node has published the held step on its live
    /// lashings (`trailer`, watched from the start: so the test that acts on the held run acts
    /// on a trailer that has reached the step), or after [`HOLD_WATCH`] without it; then wait
    /// for the release. An error if the node is stopped first.
    fn wait<S: Service>(&self, trailer: &iceoryx2::port::subscriber::Subscriber<S, LashingsMsg, ()>) -> Result<()> {
        let start = Instant::now();
        let mut seen = false;
        while !seen && start.elapsed() < HOLD_WATCH && !stopped() {
            while let Ok(Some(m)) = trailer.receive() {
                seen |= m.payload().step >= self.step;
            }
            std::thread::sleep(Duration::from_millis(1));
        }
        if seen {
            lashsim_bus::writeln_err(&format!("held at step {}", self.step));
        } else {
            lashsim_bus::writeln_err(&format!(
                "held at step {} (the trailer's step {} not seen here)",
                self.step, self.step
            ));
        }
        loop {
            if stopped() {
                bail!("interrupted at step {} (held)", self.step);
            }
            if self.release.as_ref().is_some_and(|f| f.exists()) {
                return Ok(());
            }
            std::thread::sleep(Duration::from_millis(2));
        }
    }
}

/// The ship-motion node: publish every sample of the scenario's motion (or the recorded
/// one), paced by the wall clock when `realtime` is given (a factor: 2 runs twice as fast
/// as real time), held at a step when `hold` says so.
pub fn ship_motion_node<S: Service>(
    node: &Node<S>,
    run: &str,
    built: &Built,
    realtime: Option<f64>,
    subscribers: usize,
    source: ShipSource,
    hold: Option<&Hold>,
) -> Result<()> {
    let mut out = Outlet::<S, ShipMotionMsg>::new(node, run, subscribers)?;
    // Paced, the trailer node waits about a step for each sample: tell it when one is there.
    // (At full speed the trailer seldom waits, and a signal per sample would cost a syscall.)
    let paced = match realtime {
        Some(_) => {
            let event = ship_event(node, run)?;
            Some(
                event
                    .notifier_builder()
                    .create()
                    .map_err(|e| anyhow!("notifier on {SHIP_PACED}: {}", lashsim_bus::error::describe(&e)))?,
            )
        }
        None => None,
    };
    out.wait_for_subscribers(node, subscribers, "the trailer-dynamics node and the recorder")?;
    check_peers(&out.service, ShipMotionMsg::TOPIC)?;
    let mut motion = match source {
        ShipSource::Scenario => Some(built.motion.generator(built.step)?),
        ShipSource::Recorded(_) => None,
    };
    let recorded = match source {
        ShipSource::Recorded(r) => r,
        ShipSource::Scenario => Vec::new(),
    };
    // A held run watches the trailer's live lashings, to announce its hold once the trailer
    // has reached the held step.
    let trailer_live = match hold {
        Some(_) => Some(
            lashsim_bus::live::<S, LashingsMsg>(node, run)?
                .subscriber_builder()
                .create()
                .map_err(|e| anyhow!("watching the trailer's lashings: {}", lashsim_bus::error::describe(&e)))?,
        ),
        None => None,
    };
    let mut timing = Timing::new("SHIP");
    // The pacing's origin: step 0 at the start, or the held step once a hold is released (the
    // steps up to a hold go at full speed, so that a test reaches its step at once).
    let mut origin = (Instant::now(), 0u64);
    for k in 0..=built.steps {
        if let Some(f) = realtime.filter(|_| hold.is_none_or(|h| k > h.step)) {
            let due = Duration::from_secs_f64((k - origin.1) as f64 * built.step / f);
            if let Some(wait) = due.checked_sub(origin.0.elapsed()) {
                std::thread::sleep(wait);
            }
        }
        let msg = match motion.as_mut() {
            Some(g) => ShipMotionMsg::new(k, &g.sample(k)?),
            None => recorded[k as usize],
        };
        timing.mark(k);
        out.send(&msg)?;
        if let Some(n) = &paced {
            n.notify().map_err(|e| anyhow!("signalling {SHIP_PACED}: {}", lashsim_bus::error::describe(&e)))?;
        }
        if stopped() {
            bail!("interrupted at step {k}");
        }
        if let (Some(h), Some(t)) = (hold.filter(|h| h.step == k), &trailer_live) {
            h.wait(t)?;
            origin = (Instant::now(), k);
        }
    }
    out.wait_until_drained(node);
    Ok(())
}
