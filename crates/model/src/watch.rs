//! What happens to the cargo over a run, step by step: lashings that part, supports that lift
//! off and land, supports that slide, how far the trailer moves and tilts on the deck, and
//! whether the cargo is lost. The integrator parts lashings ([`Simulator::parted`]); the rest
//! is read from each exchange step's state and outputs, so that a recording or a subscriber
//! sees the same ([`Watch::observe_state`]): slip is the path of the friction anchors from one
//! exchange step to the next.

use std::ops::ControlFlow;

use crate::{Outputs, Simulator, TrailerModel};

/// What happened.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventKind {
    /// A lashing's tension reached its breaking load: it parted (`index` is the lashing,
    /// `value` its tension, N).
    LashingParted,
    /// A support side's reaction fell to zero (`index` is the side: support `i` has sides
    /// `2i` port and `2i + 1` starboard).
    LiftedOff,
    /// A support side that had lifted off bears again.
    Landed,
    /// A support started to slide over the deck (`index` is the support).
    SlidingStarted,
    /// A support that was sliding sticks again (`value`: how far it slid meanwhile, m).
    SlidingStopped,
    /// The trailer moved or tilted past the limits: the cargo is lost, and the model no
    /// longer holds (`index` 0 for the displacement, `value` m; 1 for the tilt, `value` rad).
    CargoLost,
}

impl EventKind {
    /// Its name in messages and summaries.
    pub fn name(self) -> &'static str {
        match self {
            EventKind::LashingParted => "lashing-parted",
            EventKind::LiftedOff => "lifted-off",
            EventKind::Landed => "landed",
            EventKind::SlidingStarted => "sliding-started",
            EventKind::SlidingStopped => "sliding-stopped",
            EventKind::CargoLost => "cargo-lost",
        }
    }
    /// Every kind, in the order of their codes on the bus.
    pub const ALL: [EventKind; 6] = [
        EventKind::LashingParted,
        EventKind::LiftedOff,
        EventKind::Landed,
        EventKind::SlidingStarted,
        EventKind::SlidingStopped,
        EventKind::CargoLost,
    ];
}

/// One event.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Event {
    /// When, s.
    pub t: f64,
    /// What.
    pub kind: EventKind,
    /// Of which lashing, support side or support (see [`EventKind`]).
    pub index: usize,
    /// A figure that goes with it (see [`EventKind`]).
    pub value: f64,
}

impl Event {
    /// What it happened to, by name: a lashing's id, a support side (`trestle port`), a
    /// support, or `displacement` / `tilt` for a lost cargo.
    pub fn subject(&self, p: &crate::TrailerParams) -> String {
        let unknown = || "?".to_string();
        match self.kind {
            EventKind::LashingParted => p.lashings.get(self.index).map_or_else(unknown, |l| l.id.clone()),
            EventKind::LiftedOff | EventKind::Landed => p.contact_name(self.index),
            EventKind::SlidingStarted | EventKind::SlidingStopped => {
                p.supports.get(self.index).map_or_else(unknown, |s| s.name.clone())
            }
            EventKind::CargoLost => if self.index == 0 { "displacement" } else { "tilt" }.into(),
        }
    }
}

/// When the cargo counts as lost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Largest horizontal displacement of the trailer's footprint (any support contact) over
    /// the deck from where it settled, m.
    pub displacement: f64,
    /// Largest roll of any section relative to the deck from where it settled, rad.
    pub tilt: f64,
}

/// A slide shorter than this in one exchange step is round-off, not sliding, m.
const SLIDING_MIN: f64 = 1e-6;

/// A slide episode (steps in a row in which a support slides) shorter than this is the
/// stick–slip model's micro-slip, not the cargo sliding, m: a trestle foot or a tyre under a
/// rolling trailer creeps by some hundredths of a millimetre a roll cycle in the paper's case
/// (0.01 to 0.35 mm). It still counts in the accumulated slip; it is reported as an event only
/// once the episode has slid this far, with the time the episode began.
pub const SLIDE_REPORTED: f64 = 1e-3;

/// Everything [`Watch`] has seen so far.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Outcome {
    /// Every event, in order.
    pub events: Vec<Event>,
    /// Per support, how far it slid over the deck: the larger of its two sides, m.
    pub slip: Vec<f64>,
    /// Per support side, how long it was lifted off, s.
    pub lifted_for: Vec<f64>,
    /// Per support side, its lowest vertical reaction, N (0 when it lifted off).
    pub lowest_reaction: Vec<f64>,
    /// Largest horizontal displacement of the trailer's footprint (any support contact) over
    /// the deck from where it settled, m.
    pub max_displacement: f64,
    /// Largest roll of any section relative to the deck, rad.
    pub max_tilt: f64,
    /// The event that ended the run, if the cargo was lost.
    pub lost: Option<Event>,
}

/// Watches a run step by step and records its [`Outcome`].
#[derive(Clone, Debug)]
pub struct Watch {
    limits: Limits,
    outcome: Outcome,
    parted_seen: usize,
    lifted: Vec<bool>,
    /// Per support, the episode it is sliding in: its start time, the slip at its start, and
    /// whether it has been reported.
    sliding: Vec<Option<(f64, f64, bool)>>,
    t_before: f64,
    ws: crate::Workspace,
    /// Per support side, the slip: the path its friction anchor travelled, m.
    contact_slip: Vec<f64>,
    /// Per support side, how far its anchor moved in the last step, m (scratch).
    moved: Vec<f64>,
    anchors_before: Vec<[f64; 2]>,
    feet: Vec<[f64; 2]>,
    settled_feet: Vec<[f64; 2]>,
    roll: Vec<f64>,
    settled_roll: Vec<f64>,
}

impl Watch {
    /// A watch for runs of `model`, which loses its cargo past `limits`.
    pub fn new(model: &TrailerModel, limits: Limits) -> Self {
        let settled = model.initial_state();
        let contacts = model.n_contacts();
        let supports = model.params().supports.len();
        let mut ws = model.workspace();
        let mut settled_feet = vec![[0.0; 2]; contacts];
        let mut settled_roll = vec![0.0; model.n_sections()];
        model.footprint(&settled, &mut ws, &mut settled_feet, &mut settled_roll);
        Self {
            limits,
            outcome: Outcome {
                slip: vec![0.0; supports],
                lifted_for: vec![0.0; contacts],
                lowest_reaction: vec![f64::INFINITY; contacts],
                ..Outcome::default()
            },
            parted_seen: 0,
            lifted: vec![false; contacts],
            sliding: vec![None; supports],
            t_before: 0.0,
            ws,
            contact_slip: vec![0.0; contacts],
            moved: vec![0.0; contacts],
            anchors_before: settled.anchors.clone(),
            feet: settled_feet.clone(),
            settled_feet,
            roll: settled_roll.clone(),
            settled_roll,
        }
    }

    /// What has been seen so far.
    pub fn outcome(&self) -> &Outcome {
        &self.outcome
    }

    /// Look at the step that `sim` has just taken, with its `out`puts. Breaks when the cargo
    /// is lost: the run should stop there, because the model does not hold past that point.
    pub fn observe(&mut self, sim: &Simulator, out: &Outputs) -> ControlFlow<()> {
        self.observe_state(sim.model(), sim.state(), out.contacts.iter().map(|c| c.normal), sim.parted())
    }

    /// [`Watch::observe`] from what a recording or a subscriber has: the state at the end of
    /// the step, each support side's vertical reaction (N), and the lashings parted so far
    /// (lashing, time s, tension N), in order.
    pub fn observe_state(
        &mut self,
        model: &TrailerModel,
        state: &crate::State,
        normals: impl IntoIterator<Item = f64>,
        parted: &[(usize, f64, f64)],
    ) -> ControlFlow<()> {
        let t = state.t;
        let t_before = std::mem::replace(&mut self.t_before, t);
        let dt = t - t_before;
        let o = &mut self.outcome;
        for &(i, tp, tension) in parted.get(self.parted_seen..).unwrap_or_default() {
            o.events.push(Event { t: tp, kind: EventKind::LashingParted, index: i, value: tension });
        }
        self.parted_seen = self.parted_seen.max(parted.len());
        for (i, n) in normals.into_iter().enumerate().take(self.lifted.len()) {
            o.lowest_reaction[i] = o.lowest_reaction[i].min(n);
            let off = n == 0.0;
            if off {
                o.lifted_for[i] += dt;
            }
            if off != self.lifted[i] {
                let kind = if off { EventKind::LiftedOff } else { EventKind::Landed };
                o.events.push(Event { t, kind, index: i, value: n });
                self.lifted[i] = off;
            }
        }
        // Each side's slip: how far its friction anchor moved in the step.
        for (((s, m), a), b) in
            self.contact_slip.iter_mut().zip(&mut self.moved).zip(&state.anchors).zip(&self.anchors_before)
        {
            *m = (a[0] - b[0]).hypot(a[1] - b[1]);
            *s += *m;
        }
        self.anchors_before.clone_from(&state.anchors);
        for s in 0..o.slip.len() {
            let moved = self.moved[2 * s].max(self.moved[2 * s + 1]);
            o.slip[s] = self.contact_slip[2 * s].max(self.contact_slip[2 * s + 1]);
            match (self.sliding[s], moved > SLIDING_MIN) {
                (None, true) => self.sliding[s] = Some((t_before, o.slip[s] - moved, false)),
                (Some((t0, from, reported)), true) => {
                    if !reported && o.slip[s] - from >= SLIDE_REPORTED {
                        o.events.push(Event { t: t0, kind: EventKind::SlidingStarted, index: s, value: 0.0 });
                        self.sliding[s] = Some((t0, from, true));
                    }
                }
                (Some((_, from, reported)), false) => {
                    if reported {
                        o.events.push(Event { t, kind: EventKind::SlidingStopped, index: s, value: o.slip[s] - from });
                    }
                    self.sliding[s] = None;
                }
                (None, false) => {}
            }
        }
        model.footprint(state, &mut self.ws, &mut self.feet, &mut self.roll);
        let disp =
            self.feet.iter().zip(&self.settled_feet).map(|(a, b)| (a[0] - b[0]).hypot(a[1] - b[1])).fold(0.0, f64::max);
        let tilt = self.roll.iter().zip(&self.settled_roll).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        o.max_displacement = o.max_displacement.max(disp);
        o.max_tilt = o.max_tilt.max(tilt);
        let lost = if disp > self.limits.displacement {
            Some((0, disp))
        } else if tilt > self.limits.tilt {
            Some((1, tilt))
        } else {
            None
        };
        if let Some((index, value)) = lost {
            let e = Event { t, kind: EventKind::CargoLost, index, value };
            o.events.push(e);
            o.lost = Some(e);
            return ControlFlow::Break(());
        }
        ControlFlow::Continue(())
    }
}
