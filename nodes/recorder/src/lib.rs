//! The recorder node: receives every channel of a run reliably, step by step in order, and
//! writes them to MCAP (`lashsim_recording`).

use anyhow::{Result, anyhow, bail};
use iceoryx2::prelude::*;
use lashsim_bus::{BUFFER, PAUSE_LONG, SHIP_SUBSCRIBERS, TRAILER_SUBSCRIBERS, check_peers, connect, receive, reliable};
use lashsim_messages::{LashingsMsg, ShipMotionMsg, SupportsMsg, Topic, TrailerStateMsg};

/// The recorder node's loop: receive every channel's sample of each step in order and hand
/// them to `write`; `progress` hears every 1000th step. Returns the last step recorded and
/// whether the run completed.
pub fn recorder_node<S: Service>(
    node: &Node<S>,
    run: &str,
    steps: u64,
    mut write: impl FnMut(u64, &ShipMotionMsg, &TrailerStateMsg, &LashingsMsg, &SupportsMsg) -> Result<()>,
    mut progress: impl FnMut(u64),
) -> Result<(Option<u64>, bool)> {
    let s0 = reliable::<S, ShipMotionMsg>(node, run, SHIP_SUBSCRIBERS)?;
    let s1 = reliable::<S, TrailerStateMsg>(node, run, TRAILER_SUBSCRIBERS)?;
    let s2 = reliable::<S, LashingsMsg>(node, run, TRAILER_SUBSCRIBERS)?;
    let s3 = reliable::<S, SupportsMsg>(node, run, TRAILER_SUBSCRIBERS)?;
    let err = |e| anyhow!("subscribing: {}", lashsim_bus::error::describe(&e));
    let r0 = s0.subscriber_builder().buffer_size(BUFFER).create().map_err(err)?;
    let r1 = s1.subscriber_builder().buffer_size(BUFFER).create().map_err(err)?;
    let r2 = s2.subscriber_builder().buffer_size(BUFFER).create().map_err(err)?;
    let r3 = s3.subscriber_builder().buffer_size(BUFFER).create().map_err(err)?;
    connect(&r0);
    connect(&r1);
    connect(&r2);
    connect(&r3);
    let mut last = None;
    for k in 0..=steps {
        let keep = || {
            connect(&r0);
            connect(&r1);
            connect(&r2);
            connect(&r3);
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
        write(k, &a, &b, &c, &d)?;
        last = Some(k);
        if k % 1000 == 0 {
            progress(k);
        }
    }
    Ok((last, true))
}
