//! The trailer-dynamics node: integrates the lashed trailer between consecutive ship-motion
//! samples (`lashsim/<run>/ship/motion`) and publishes its state, lashings and supports every
//! step, with the run's description (`lashsim/<run>/run/description`).

use anyhow::{Result, anyhow, bail};
use iceoryx2::prelude::*;
use lashsim_bus::{
    Arrivals, BUFFER, Description, Outlet, SHIP_PACED, SHIP_SUBSCRIBERS, SUBSCRIBER_GRACE, Timing, check_peers,
    connect, make_node, reliable, ship_event, stopped,
};
use lashsim_messages::{
    LashingsMsg, RunDescriptionMsg, ShipMotionMsg, SupportsMsg, Topic, TrailerEventMsg, TrailerStateMsg,
};
use lashsim_model::{Outputs, Simulator, Watch};
use lashsim_scenario::Built;

/// Check a ship-motion sample before the trailer integrates it: the step it is due at, the
/// time that step has, and finite values throughout.
pub fn check_ship_sample(m: &ShipMotionMsg, k: u64, step: f64) -> Result<()> {
    if m.step != k {
        bail!("ship-motion sample {} arrived where {k} was due", m.step);
    }
    let due = k as f64 * step;
    let off = (m.t - due).abs();
    if off.is_nan() || off > 1e-9 * due.abs().max(1.0) {
        bail!("ship-motion sample {k} has time {} s where {} s was due", m.t, due);
    }
    let values = m.disp.iter().chain(&m.vel).chain(&m.acc).chain(std::iter::once(&m.wave_elevation));
    if let Some((i, v)) = values.enumerate().find(|(_, v)| !v.is_finite()) {
        bail!("ship-motion sample {k} has a non-finite value ({v}) in field {i} of its motion");
    }
    Ok(())
}

/// One step's outputs of the trailer node.
type TrailerStep = (TrailerStateMsg, LashingsMsg, SupportsMsg);

/// Steps the trailer node hands to its publishing thread at most at a time.
const PUBLISH_BATCH: usize = 64;

/// Steps on their way to the publishing thread: `items[..len]`, set in place (the slots are
/// reused, batch after batch, so that a step costs one write of each message).
#[derive(Debug)]
struct StepBatch {
    items: Vec<TrailerStep>,
    len: usize,
    /// Events, each after the step it was seen in: (index of that step in `items`, event).
    events: Vec<(usize, TrailerEventMsg)>,
}

/// The trailer node's publishers, on a thread of their own: iceoryx2's per-sample work
/// (loaning, delivering, reclaiming returned samples) costs a third as much as the dynamics,
/// and here it runs beside them instead of after each step. Batches go over a bounded
/// channel, so a full buffer downstream stops the dynamics: backpressure, never loss.
///
/// A batch goes when it is full, or at once when the dynamics would wait for the ship (in
/// real-time mode, every step), so that subscribers see each step as soon as it is computed.
struct Publishing {
    batch: Option<StepBatch>,
    thread: lashsim_bus::handoff::Handoff<StepBatch, ()>,
}

impl Publishing {
    /// Start the thread: it makes its own iceoryx2 node (`<node>-publish`) and the three
    /// outlets (this returns once they exist), then waits for `subscribers` reliable
    /// subscribers on each before it sends.
    fn start<S: Service>(node: &Node<S>, run: &str, subscribers: usize, first: &TrailerStep) -> Result<Self> {
        let label = format!("{}-publish", node.name().as_str());
        let run = run.to_string();
        let (ready_tx, ready) = std::sync::mpsc::sync_channel::<()>(1);
        let thread = lashsim_bus::handoff::Handoff::<StepBatch, ()>::spawn("publish", 4, move |batches, give_back| {
            let node = make_node::<S>(&label)?;
            let mut state = Outlet::<S, TrailerStateMsg>::new(&node, &run, subscribers)?;
            let mut lashings = Outlet::<S, LashingsMsg>::new(&node, &run, subscribers)?;
            let mut supports = Outlet::<S, SupportsMsg>::new(&node, &run, subscribers)?;
            let mut events = Outlet::<S, TrailerEventMsg>::new(&node, &run, subscribers)?;
            // The publishers exist (a run with this id is not live): the dynamics can
            // subscribe to the ship while this waits for the recorder. Their first steps wait
            // in the channel.
            let _ = ready_tx.send(());
            state.wait_for_subscribers_quietly(&node, subscribers, "the recorder")?;
            lashings.wait_for_subscribers_quietly(&node, subscribers, "the recorder")?;
            supports.wait_for_subscribers_quietly(&node, subscribers, "the recorder")?;
            events.wait_for_subscribers_quietly(&node, subscribers, "the recorder")?;
            check_peers(&state.service, TrailerStateMsg::TOPIC)?;
            check_peers(&lashings.service, LashingsMsg::TOPIC)?;
            check_peers(&supports.service, SupportsMsg::TOPIC)?;
            check_peers(&events.service, TrailerEventMsg::TOPIC)?;
            std::thread::sleep(SUBSCRIBER_GRACE);
            for b in batches {
                let mut pending = b.events.iter().peekable();
                for (i, (st, la, su)) in b.items[..b.len].iter().enumerate() {
                    // A step's events go before its state, so that a subscriber that has
                    // the state of step k has every event up to step k.
                    while let Some((_, e)) = pending.next_if(|(at, _)| *at == i) {
                        events.send(e)?;
                    }
                    state.send(st)?;
                    lashings.send(la)?;
                    supports.send(su)?;
                }
                let _ = give_back.try_send(b);
            }
            state.wait_until_drained(&node);
            lashings.wait_until_drained(&node);
            supports.wait_until_drained(&node);
            events.wait_until_drained(&node);
            Ok(())
        })?;
        if ready.recv().is_err() {
            // The thread ended before its publishers existed: its error says why.
            thread.finish()?;
            bail!("the publishing thread stopped before its publishers existed");
        }
        Ok(Self { batch: Some(StepBatch { items: vec![*first; PUBLISH_BATCH], len: 0, events: Vec::new() }), thread })
    }

    /// The next step's slot.
    fn slot(&mut self) -> &mut TrailerStep {
        let b = self.batch.as_mut().expect("a batch between sends");
        &mut b.items[b.len]
    }

    /// Queue an event seen in the step whose slot is next (before [`Publishing::commit`]).
    fn event(&mut self, e: TrailerEventMsg) {
        let b = self.batch.as_mut().expect("a batch between sends");
        b.events.push((b.len, e));
    }

    /// The slot from [`Publishing::slot`] is set: queue it, and send the batch if it is full.
    fn commit(&mut self) -> Result<()> {
        let b = self.batch.as_mut().expect("a batch between sends");
        b.len += 1;
        if b.len == PUBLISH_BATCH { self.flush() } else { Ok(()) }
    }

    /// Send what is queued.
    fn flush(&mut self) -> Result<()> {
        if self.batch.as_ref().is_none_or(|b| b.len == 0) {
            return Ok(());
        }
        let b = self.batch.take().expect("a batch between sends");
        let next = match self.thread.recycled() {
            Some(mut e) => {
                e.len = 0;
                e.events.clear();
                e
            }
            None => StepBatch { items: b.items.clone(), len: 0, events: Vec::new() },
        };
        self.batch = Some(next);
        self.thread.send(b)
    }

    /// Send what is queued, and wait until the subscribers have taken everything.
    fn finish(mut self) -> Result<()> {
        self.flush()?;
        self.thread.finish()
    }
}

/// The trailer-dynamics node: integrate the trailer between consecutive ship samples and
/// publish its state, lashings and supports every step (see [`Publishing`]).
pub fn trailer_node<S: Service>(
    node: &Node<S>,
    run: &str,
    scenario_name: &str,
    built: &Built,
    subscribers: usize,
    resolved: Option<&lashsim_bus::node::ResolvedRun>,
) -> Result<()> {
    let description = Description::publish(
        node,
        run,
        &RunDescriptionMsg::new(run, scenario_name, env!("CARGO_PKG_VERSION"), built.step, &built.model),
    )?;
    // The scenario as resolved, for monitors that draw the trailer (`lashsim foxglove`).
    let scenario = resolved.map(|r| lashsim_bus::ScenarioText::publish(node, run, r)).transpose()?;
    let serve = || {
        description.serve();
        if let Some(s) = &scenario {
            s.serve();
        }
    };
    let mut sim = Simulator::new(built.model.clone());
    let mut out = Outputs::new(&built.model);
    let first = (TrailerStateMsg::new(0, sim.state()), LashingsMsg::new(0, &out), SupportsMsg::new(0, &out));
    let mut publishing = Publishing::start(node, run, subscribers, &first)?;
    // Subscribe to the ship's motion only now, and poll at once: the ship-motion node waits
    // for this subscription, so nothing queues for a subscriber that is not yet connected.
    let ship = reliable::<S, ShipMotionMsg>(node, run, SHIP_SUBSCRIBERS)?;
    let sub = ship
        .subscriber_builder()
        .buffer_size(BUFFER)
        .create()
        .map_err(|e| anyhow!("subscribing to ship motion: {}", lashsim_bus::error::describe(&e)))?;
    connect(&sub);
    let event = ship_event(node, run)?;
    let mut arrivals = Arrivals {
        listener: event
            .listener_builder()
            .create()
            .map_err(|e| anyhow!("listener on {SHIP_PACED}: {}", lashsim_bus::error::describe(&e)))?,
        paced: false,
    };
    let mut prev: Option<ShipMotionMsg> = None;
    let mut timing = Timing::new("TRAILER");
    let mut watch = Watch::new(&built.model, built.limits);
    // The run's statistics and verdict, step by step as `lashsim simulate` makes them: handed
    // to `lashsim launch` at the end (`summary::VERDICT_LINE`), which then need not read the recording back.
    let mut summary = lashsim_scenario::summary::SummaryBuilder::new(built);
    let params = built.model.params();
    // Once the cargo is lost the model no longer holds: the node stops integrating and
    // publishing, and only takes the ship's samples to the end of the run, so that the ship
    // node is not held up. The recorder ends its recording at the cargo-lost event.
    let mut lost = false;
    for k in 0..=built.steps {
        let m = match sub.receive().map_err(|e| anyhow!("receiving: {}", lashsim_bus::error::describe(&e)))? {
            Some(m) => m,
            None => {
                // About to wait for the ship: let the subscribers have what is computed.
                publishing.flush()?;
                let Some(m) = arrivals.receive(&sub)? else { bail!("interrupted at step {k}") };
                m
            }
        };
        timing.mark(k);
        if k == 0 {
            // Before any sample is used: the one publisher must be this run's ship node.
            check_peers(&ship, ShipMotionMsg::TOPIC)?;
        }
        check_ship_sample(&m, k, built.step)?;
        let m = *m;
        if lost {
            if k % DESCRIPTION_EVERY_STEPS == 0 {
                serve();
            }
            if stopped() {
                bail!("interrupted at step {k}");
            }
            continue;
        }
        let next = m.motion();
        if let Some(p) = prev {
            sim.advance(&p.motion(), &next, built.substeps)?;
        }
        sim.outputs(&next, &mut out);
        summary.push(&out);
        let seen = watch.outcome().events.len();
        lost = watch.observe(&sim, &out).is_break();
        for e in &watch.outcome().events[seen..] {
            publishing.event(TrailerEventMsg::new(k, e, params));
        }
        let slot = publishing.slot();
        slot.0.set(k, sim.state());
        slot.1.set(k, &out);
        slot.2.set(k, &out);
        publishing.commit()?;
        if k % DESCRIPTION_EVERY_STEPS == 0 {
            serve();
        }
        prev = Some(m);
        if stopped() {
            bail!("interrupted at step {k}");
        }
    }
    drop(sub);
    publishing.finish()?;
    // The verdict, on stdout, for the launcher: one line, "verdict " and its JSON. Nobody
    // reading it (the node run by hand, a closed pipe) costs nothing: the launcher falls back
    // to reading the recording.
    if let Ok(json) = serde_json::to_string(&summary.verdict(built, watch.outcome())) {
        use std::io::Write as _;
        let mut o = std::io::stdout().lock();
        let _ = writeln!(o, "{}{json}", lashsim_scenario::summary::VERDICT_LINE).and_then(|()| o.flush());
    }
    Ok(())
}

/// Steps between two looks for new subscribers of the run description, which then get it.
const DESCRIPTION_EVERY_STEPS: u64 = 64;
