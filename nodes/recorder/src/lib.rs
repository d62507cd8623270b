//! The recorder node: receives every channel of a run reliably, step by step in order, with
//! the run's events, and writes them to MCAP (`lashsim_recording`).

use anyhow::{Result, anyhow, bail};
use iceoryx2::prelude::*;
use lashsim_bus::{BUFFER, PAUSE_LONG, SHIP_SUBSCRIBERS, TRAILER_SUBSCRIBERS, check_peers, connect, receive, reliable};
use lashsim_messages::{LashingsMsg, ShipMotionMsg, SupportsMsg, Topic, TrailerEventMsg, TrailerStateMsg};

/// One step as the recorder receives it: its four messages and the events seen in it.
pub type ReceivedStep<'a> =
    (&'a ShipMotionMsg, &'a TrailerStateMsg, &'a LashingsMsg, &'a SupportsMsg, &'a [TrailerEventMsg]);

/// The recorder node's loop: receive every channel's sample of each step in order, with the
/// events seen in it, and hand them to `write`; `progress` hears every 1000th step. A run whose
/// cargo is lost ends at that step (the trailer node stops there): the rest of the ship's
/// samples are taken and not recorded. Returns the last step recorded and whether the run
/// completed.
pub fn recorder_node<S: Service>(
    node: &Node<S>,
    run: &str,
    steps: u64,
    mut write: impl FnMut(u64, ReceivedStep) -> Result<()>,
    mut progress: impl FnMut(u64),
) -> Result<(Option<u64>, bool)> {
    let s0 = reliable::<S, ShipMotionMsg>(node, run, SHIP_SUBSCRIBERS)?;
    let s1 = reliable::<S, TrailerStateMsg>(node, run, TRAILER_SUBSCRIBERS)?;
    let s2 = reliable::<S, LashingsMsg>(node, run, TRAILER_SUBSCRIBERS)?;
    let s3 = reliable::<S, SupportsMsg>(node, run, TRAILER_SUBSCRIBERS)?;
    let s4 = reliable::<S, TrailerEventMsg>(node, run, TRAILER_SUBSCRIBERS)?;
    let err = |e| anyhow!("subscribing: {}", lashsim_bus::error::describe(&e));
    let r0 = s0.subscriber_builder().buffer_size(BUFFER).create().map_err(err)?;
    let r1 = s1.subscriber_builder().buffer_size(BUFFER).create().map_err(err)?;
    let r2 = s2.subscriber_builder().buffer_size(BUFFER).create().map_err(err)?;
    let r3 = s3.subscriber_builder().buffer_size(BUFFER).create().map_err(err)?;
    let r4 = s4.subscriber_builder().buffer_size(BUFFER).create().map_err(err)?;
    connect(&r0);
    connect(&r1);
    connect(&r2);
    connect(&r3);
    connect(&r4);
    let mut last = None;
    let mut events = Vec::new();
    let mut pending = std::collections::VecDeque::new();
    let mut peers_checked = false;
    for k in 0..=steps {
        let keep = || {
            connect(&r0);
            connect(&r1);
            connect(&r2);
            connect(&r3);
            connect(&r4);
        };
        let (Some(a), Some(b), Some(c), Some(d)) = (
            receive(node, &r0, PAUSE_LONG, &keep)?,
            receive(node, &r1, PAUSE_LONG, &keep)?,
            receive(node, &r2, PAUSE_LONG, &keep)?,
            receive(node, &r3, PAUSE_LONG, &keep)?,
        ) else {
            return Ok((last, false));
        };
        if k == 0 {
            // Before anything is written: every publisher must be one of this run's nodes.
            check_peers(&s0, ShipMotionMsg::TOPIC)?;
            check_peers(&s1, TrailerStateMsg::TOPIC)?;
            check_peers(&s2, LashingsMsg::TOPIC)?;
            check_peers(&s3, SupportsMsg::TOPIC)?;
        }
        // The trailer node sends a step's events before its state, so they are here, and
        // perhaps later steps' too: those wait.
        while let Some(e) = r4.receive().map_err(|e| anyhow!("receiving: {}", lashsim_bus::error::describe(&e)))? {
            if !peers_checked {
                check_peers(&s4, TrailerEventMsg::TOPIC)?;
                peers_checked = true;
            }
            pending.push_back(*e);
        }
        events.clear();
        while let Some(e) = pending.pop_front_if(|e| e.step <= k) {
            if e.step < k {
                bail!("{} event of step {} arrived after step {}", TrailerEventMsg::TOPIC, e.step, e.step);
            }
            events.push(e);
        }
        for (name, step) in [
            ("ship/motion", a.step),
            ("trailer/state", b.step),
            ("trailer/lashings", c.step),
            ("trailer/supports", d.step),
        ] {
            if step != k {
                bail!("{name} sample {step} arrived where {k} was due");
            }
        }
        write(k, (&a, &b, &c, &d, &events))?;
        last = Some(k);
        if k % 1000 == 0 {
            progress(k);
        }
        if events.iter().any(TrailerEventMsg::is_cargo_lost) {
            // The run ends here: take the ship's remaining samples, so that its node can finish.
            for _ in k + 1..=steps {
                if receive(node, &r0, PAUSE_LONG, &keep)?.is_none() {
                    return Ok((last, false));
                }
            }
            return Ok((last, true));
        }
    }
    Ok((last, true))
}
