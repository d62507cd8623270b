//! A run's summary and its verdict, built step by step from its outputs: the same code for a
//! run in process (`lashsim simulate`), for the trailer-dynamics node of a co-simulation, which
//! hands the verdict to `lashsim launch`, and for a recording read back. `docs/verdict.md`
//! explains the criteria.

use std::io::Write;

use lashsim_model::{EventKind, Outcome, Outputs, TrailerParams};
use serde::{Deserialize, Serialize};

use crate::{Built, Criterion};

/// How the trailer-dynamics node hands `lashsim launch` the run's verdict: one line on its
/// stdout, this and the verdict's JSON.
pub const VERDICT_LINE: &str = "verdict ";

/// The CSS Code's calculated strength divides the MSL by this (Annex 13 §5.2 and §7.2:
/// CS = MSL/1.5), as the Code's advanced method applies it.
pub const CS_DIVISOR: f64 = lashsim_csm::Method::Advanced.rules().cs_divisor;

/// One lashing's peak against the three loads it can be judged by.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EventLine {
    /// When, s.
    pub t: f64,
    /// `lashing-parted`, `lifted-off`, `landed`, `sliding-started`, `sliding-stopped` or
    /// `cargo-lost`.
    pub kind: String,
    /// Of what: a lashing id, a support side (`trestle port`), a support, or what was exceeded.
    pub subject: String,
    /// The figure with it: a tension (kN), a slide (m), a displacement (m) or tilt (°).
    pub value: f64,
}

/// The verdict of one run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Verdict {
    /// What the lashings' peaks are judged against: `msl`, `cs` or `breaking-load`.
    pub criterion: String,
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
                EventLine { t: e.t, kind: e.kind.name().to_string(), subject: e.subject(p), value }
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
            criterion: criterion.name().to_string(),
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

/// Running peak, mean and last value of a signal.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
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
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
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
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Exchange steps taken.
    pub steps: u64,
    /// The part of the run the statistics are taken over.
    pub statistics: crate::StatisticsWindow,
    /// Per lashing.
    pub lashings: Vec<LashingSummary>,
    /// Per support.
    pub supports: Vec<SupportSummary>,
    /// The run's verdict.
    pub verdict: Verdict,
}

/// Statistics gathered step by step.
#[derive(Debug)]
pub struct SummaryBuilder {
    lashing: Vec<Stat>,
    support: Vec<Stat>,
    lashing_max: Vec<f64>,
    support_max: Vec<f64>,
    window: crate::StatisticsWindow,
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
            limit: p.lashings.iter().map(|l| Verdict::limit(built.criterion, l.msl, l.breaking_load)).collect(),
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
    pub fn verdict(&self, built: &Built, outcome: &Outcome) -> Verdict {
        let peaks: Vec<f64> = self.lashing.iter().map(|s| s.peak).collect();
        Verdict::new(built.model.params(), built.criterion, &peaks, &self.first_over, outcome)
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
