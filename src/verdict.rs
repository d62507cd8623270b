//! One verdict for a run, the same in every command: do the lashings hold, and does the cargo
//! stay where it is? `docs/verdict.md` explains the criteria and why the dynamic verdict and
//! the prescriptive one can disagree.

use std::io::Write;

use lashsim_model::{EventKind, Outcome, TrailerParams};
use lashsim_scenario::Criterion;
use serde::Serialize;

/// The CSS Code's calculated strength divides the MSL by this (Annex 13 §5.2 and §7.2:
/// CS = MSL/1.5), as the Code's advanced method applies it.
pub const CS_DIVISOR: f64 = lashsim_csm::Method::Advanced.rules().cs_divisor;

/// One lashing's peak against the three loads it can be judged by.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LashingVerdict {
    /// Identifier.
    pub id: String,
    /// Peak tension in the statistics window, kN.
    pub peak_kn: f64,
    /// Maximum securing load, kN.
    pub msl_kn: f64,
    /// Calculated strength, MSL/1.5, kN.
    pub cs_kn: f64,
    /// Breaking load, kN.
    pub breaking_load_kn: f64,
    /// When it first exceeded the criterion's load in the window, s.
    pub first_over_s: Option<f64>,
    /// When it parted, s.
    pub parted_s: Option<f64>,
}

/// One event, named for people.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EventLine {
    /// When, s.
    pub t: f64,
    /// `lashing-parted`, `lifted-off`, `landed`, `sliding-started`, `sliding-stopped` or
    /// `cargo-lost`.
    pub kind: &'static str,
    /// Of what: a lashing id, a support side (`trestle port`), a support, or what was exceeded.
    pub subject: String,
    /// The figure with it: a tension (kN), a slide (m), a displacement (m) or tilt (°).
    pub value: f64,
}

/// The verdict of one run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Verdict {
    /// What the lashings' peaks are judged against: `msl`, `cs` or `breaking-load`.
    pub criterion: &'static str,
    /// Per lashing.
    pub lashings: Vec<LashingVerdict>,
    /// Per support side, its lowest vertical reaction over the run, kN (0: it lifted off).
    pub lowest_reaction_kn: Vec<(String, f64)>,
    /// Per support side that lifted off, how long it was off in all, s.
    pub lifted_s: Vec<(String, f64)>,
    /// Per support, how far it slid over the deck, m.
    pub slip_m: Vec<(String, f64)>,
    /// Largest horizontal displacement of the trailer's footprint over the deck, m.
    pub max_displacement_m: f64,
    /// Largest roll of the trailer relative to the deck, degrees.
    pub max_tilt_deg: f64,
    /// Every event, in order.
    pub events: Vec<EventLine>,
    /// Whether the lashings hold and the cargo stays.
    pub holds: bool,
    /// `lashings hold`, or `FAILS: <criterion>, <what>, at <t> s`.
    pub line: String,
}

impl Verdict {
    /// The load a lashing is judged against under `criterion`, N.
    pub fn limit(criterion: Criterion, msl: f64, breaking_load: f64) -> f64 {
        match criterion {
            Criterion::Msl => msl,
            Criterion::Cs => msl / CS_DIVISOR,
            Criterion::BreakingLoad => breaking_load,
        }
    }

    /// The verdict from a run's peaks (window, N), first exceedances and outcome.
    pub fn new(
        p: &TrailerParams,
        criterion: Criterion,
        peaks: &[f64],
        first_over: &[Option<f64>],
        outcome: &Outcome,
    ) -> Self {
        let side = |c: usize| p.contact_name(c);
        let events: Vec<EventLine> = outcome
            .events
            .iter()
            .map(|e| {
                let value = match e.kind {
                    EventKind::LashingParted | EventKind::LiftedOff | EventKind::Landed => e.value * 1e-3,
                    EventKind::CargoLost if e.index == 1 => e.value.to_degrees(),
                    _ => e.value,
                };
                EventLine { t: e.t, kind: e.kind.name(), subject: e.subject(p), value }
            })
            .collect();
        let lashings: Vec<LashingVerdict> = p
            .lashings
            .iter()
            .enumerate()
            .map(|(i, l)| LashingVerdict {
                id: l.id.clone(),
                peak_kn: peaks[i] * 1e-3,
                msl_kn: l.msl * 1e-3,
                cs_kn: l.msl / CS_DIVISOR * 1e-3,
                breaking_load_kn: l.breaking_load * 1e-3,
                first_over_s: first_over[i],
                parted_s: outcome
                    .events
                    .iter()
                    .find(|e| e.kind == EventKind::LashingParted && e.index == i)
                    .map(|e| e.t),
            })
            .collect();
        // The first failure in time: a lashing parted, the cargo lost, or a peak over the
        // criterion's load.
        let mut failures: Vec<(f64, String)> = Vec::new();
        for l in &lashings {
            if let Some(t) = l.parted_s {
                failures.push((t, format!("lashing {} parted (breaking load {:.1} kN)", l.id, l.breaking_load_kn)));
            }
            if let Some(t) = l.first_over_s {
                let (name, load) = match criterion {
                    Criterion::Msl => ("MSL", l.msl_kn),
                    Criterion::Cs => ("CS = MSL/1.5", l.cs_kn),
                    Criterion::BreakingLoad => ("breaking load", l.breaking_load_kn),
                };
                failures
                    .push((t, format!("lashing {} over its {name} of {load:.1} kN (peak {:.1} kN)", l.id, l.peak_kn)));
            }
        }
        if let Some(e) = outcome.lost {
            let what = if e.index == 0 {
                format!("cargo lost: it moved {:.3} m over the deck", e.value)
            } else {
                format!("cargo lost: it tilted {:.1}° on the deck", e.value.to_degrees())
            };
            failures.push((e.t, what));
        }
        failures.sort_by(|a, b| a.0.total_cmp(&b.0));
        let holds = failures.is_empty();
        let line = match failures.first() {
            None => "lashings hold".to_string(),
            Some((t, what)) => format!("FAILS: {} criterion, {what}, at {t:.3} s", criterion.name()),
        };
        Self {
            criterion: criterion.name(),
            lashings,
            lowest_reaction_kn: outcome.lowest_reaction.iter().enumerate().map(|(c, r)| (side(c), r * 1e-3)).collect(),
            lifted_s: outcome
                .lifted_for
                .iter()
                .enumerate()
                .filter(|(_, t)| **t > 0.0)
                .map(|(c, t)| (side(c), *t))
                .collect(),
            slip_m: p.supports.iter().zip(&outcome.slip).map(|(s, x)| (s.name.clone(), *x)).collect(),
            max_displacement_m: outcome.max_displacement,
            max_tilt_deg: outcome.max_tilt.to_degrees(),
            events,
            holds,
            line,
        }
    }

    /// The verdict block every command ends with.
    pub fn write(&self, o: &mut impl Write) -> std::io::Result<()> {
        if let Some(e) = self.events.iter().find(|e| e.kind == EventKind::CargoLost.name()) {
            writeln!(
                o,
                "stopped   the cargo was lost at {:.3} s: the run stops there, since the model no longer holds",
                e.t
            )?;
        }
        writeln!(o, "verdict   criterion: {} (scenario field verdict.criterion; docs/verdict.md)", self.criterion)?;
        writeln!(
            o,
            "{:<8} {:>9} {:>8} {:>6} {:>8} {:>6} {:>9} {:>6}  events",
            "lashing", "peak kN", "MSL kN", "/MSL", "CS kN", "/CS", "break kN", "/break"
        )?;
        for l in &self.lashings {
            let note = match l.parted_s {
                Some(t) => format!("parted at {t:.3} s"),
                None => String::new(),
            };
            writeln!(
                o,
                "{:<8} {:>9.2} {:>8.1} {:>5.0}% {:>8.1} {:>5.0}% {:>9.1} {:>5.0}%  {note}",
                l.id,
                l.peak_kn,
                l.msl_kn,
                100.0 * l.peak_kn / l.msl_kn,
                l.cs_kn,
                100.0 * l.peak_kn / l.cs_kn,
                l.breaking_load_kn,
                100.0 * l.peak_kn / l.breaking_load_kn,
            )?;
        }
        let list = |v: &[(String, f64)], unit: &str, digits: usize| {
            v.iter().map(|(n, x)| format!("{n} {x:.digits$} {unit}")).collect::<Vec<_>>().join(", ")
        };
        writeln!(o, "lowest support reaction: {}", list(&self.lowest_reaction_kn, "kN", 1))?;
        if !self.lifted_s.is_empty() {
            writeln!(o, "lifted off: {}", list(&self.lifted_s, "s", 2))?;
        }
        writeln!(o, "slip over the deck: {}", list(&self.slip_m, "m", 4))?;
        writeln!(
            o,
            "largest displacement of its footprint over the deck {:.4} m, largest tilt on the deck {:.2}°",
            self.max_displacement_m, self.max_tilt_deg
        )?;
        if self.events.is_empty() {
            writeln!(o, "events: none")?;
        } else {
            writeln!(o, "events: {}", self.events.len())?;
            for e in self.events.iter().take(20) {
                writeln!(o, "  {:>10.4} s  {:<16} {} ({})", e.t, e.kind, e.subject, e.value)?;
            }
            if self.events.len() > 20 {
                writeln!(o, "  ... and {} more (in the recording's trailer/events channel)", self.events.len() - 20)?;
            }
        }
        writeln!(o, "{}", self.line)
    }
}

/// The prescriptive verdict beside the dynamic one, with why the two can differ.
pub fn write_prescriptive(o: &mut impl Write, report: &lashsim_csm::Report) -> std::io::Result<()> {
    let failing: Vec<String> =
        report.checks.iter().filter(|c| !c.ok).map(|c| format!("{} ({})", c.check, c.side)).collect();
    let method = report.method.rules().title;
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
/// recorded lashings and reactions by the [`crate::run::SummaryBuilder`] the run used, the
/// outcome figures by the same [`lashsim_model::Watch`], over the recorded states and reactions,
/// and the events as recorded. For a decimated recording the figures are those of the recorded
/// steps.
pub fn from_recording(
    rec: &lashsim_recording::read::Recording,
    built: &lashsim_scenario::Built,
) -> anyhow::Result<Verdict> {
    use lashsim_messages::{AnyMsg, LashingsMsg, Message as _, TrailerEventMsg};
    use lashsim_model::{Event, EventKind, State, Watch};
    let mut summary = crate::run::SummaryBuilder::new(built);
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
