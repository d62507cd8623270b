//! One verdict for a run, the same in every command: do the lashings hold, and does the cargo
//! stay where it is? `docs/verdict.md` explains the criteria and why the dynamic verdict and
//! the prescriptive one can disagree.

use std::io::Write;

pub use lashsim_scenario::summary::{CS_DIVISOR, EventLine, LashingVerdict, Verdict};

/// The prescriptive verdict beside the dynamic one, with why the two can differ.
pub fn write_prescriptive(o: &mut impl Write, report: &lashsim_csm::Report) -> std::io::Result<()> {
    let failing: Vec<String> =
        report.checks.iter().filter(|c| !c.ok).map(|c| format!("{} ({})", c.check, c.side)).collect();
    let mut method = report.method.rules().title.to_string();
    if report.tables != lashsim_csm::Tables::Exact {
        method = format!("{method}, factors from {}", report.tables.describe());
    }
    if failing.is_empty() {
        writeln!(o, "prescriptive check ({method}): every balance holds")?;
    } else {
        writeln!(o, "prescriptive check ({method}): FAILS: {}", failing.join(", "))?;
    }
    writeln!(
        o,
        "  the Code checks fixed design accelerations against lashing strengths divided by 1.5, the \
         simulation this sea state's loads: the two can differ (docs/verdict.md, \"Why they differ\")"
    )
}

/// The verdict of a recorded run of `built`: the peaks and first exceedances from the
/// recorded lashings and reactions by the [`lashsim_run::SummaryBuilder`] the run used, the
/// outcome figures by the same [`lashsim_model::Watch`], over the recorded states and reactions,
/// and the events as recorded. For a decimated recording the figures are those of the recorded
/// steps.
pub fn from_recording(
    rec: &lashsim_recording::read::Recording,
    built: &lashsim_scenario::Built,
) -> anyhow::Result<Verdict> {
    use lashsim_messages::{AnyMsg, LashingsMsg, Message as _, TrailerEventMsg};
    use lashsim_model::{Event, EventKind, State, Watch};
    let mut summary = lashsim_run::SummaryBuilder::new(built);
    let mut watch = Watch::new(&built.model, built.limits);
    let mut state: Option<State> = None;
    let mut lashings: Option<LashingsMsg> = None;
    let mut events: Vec<Event> = Vec::new();
    let mut parted: Vec<(usize, f64, f64)> = Vec::new();
    rec.for_each(0, u64::MAX, |m| {
        if lashsim_recording::read::is_events(&m.topic) {
            if let Some(e) = TrailerEventMsg::read_cdr(&m.data).ok().and_then(|e| e.event()) {
                if e.kind == EventKind::LashingParted {
                    parted.push((e.index, e.t, e.value));
                }
                events.push(e);
            }
            return Ok(std::ops::ControlFlow::Continue(()));
        }
        let Some(Ok(d)) = m.decode() else { return Ok(std::ops::ControlFlow::Continue(())) };
        match d {
            AnyMsg::State(s) => {
                let n_dof = s.n_dof as usize;
                state = Some(State {
                    t: s.t,
                    q: s.q[..n_dof].to_vec(),
                    v: s.v[..n_dof].to_vec(),
                    anchors: s.anchors[..s.n_anchors as usize].iter().map(|a| [a.x, a.y]).collect(),
                });
            }
            AnyMsg::Lashings(l) => lashings = Some(l),
            // Supports come last in a step: the step is whole.
            AnyMsg::Supports(s) => {
                if let Some(l) = &lashings {
                    let reactions = s.used().iter().map(|x| x.port_normal + x.starboard_normal);
                    summary.push_step(s.t, l.used().iter().map(|x| x.tension), reactions);
                }
                if let Some(st) = &state {
                    let normals = s.used().iter().flat_map(|x| [x.port_normal, x.starboard_normal]);
                    let _ = watch.observe_state(&built.model, st, normals, &parted);
                }
            }
            AnyMsg::Ship(_) => {}
        }
        Ok(std::ops::ControlFlow::Continue(()))
    })?;
    let mut outcome = watch.outcome().clone();
    // The events as the run recorded them; the watch's own (the same, on an undecimated
    // recording) only for what the events do not carry.
    outcome.events = events;
    outcome.lost = outcome.events.iter().copied().find(|e| e.kind == EventKind::CargoLost);
    Ok(summary.verdict(built, &outcome))
}
