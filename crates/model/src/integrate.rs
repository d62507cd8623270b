//! Fixed-step integration: classical fourth-order Runge–Kutta with the ship's motion
//! interpolated linearly between exchanged samples.

use lashsim_seakeeping::ShipMotion;

use crate::model::{FrameLoad, TrailerModel, Workspace};
use crate::{DynamicsError, Outputs, State};

/// Integrates one trailer model forward in time. Deterministic: the same model, start state
/// and ship samples give bit-identical states, in any process.
#[derive(Debug)]
pub struct Simulator {
    model: TrailerModel,
    state: State,
    ws: Workspace,
    scratch: Rk4Scratch,
    /// The state at the start of the substep being taken, to take it again in part.
    start: State,
    /// Per lashing, tension over breaking load (scratch).
    ratios: Vec<f64>,
    /// Lashings parted so far: (lashing, time s, tension N), in order.
    parted: Vec<(usize, f64, f64)>,
}

/// A lashing parts where its tension, tracked from below, first reaches the breaking load;
/// the instant is bisected within the RK4 substep to this fraction of the substep (2⁻⁴⁰: about
/// 5·10⁻¹⁵ s at the default 5 ms substep, the crossing located to round-off).
const PARTING_BISECTIONS: u32 = 40;

/// The integrator looks for a parting only when some evaluation of the step has seen a
/// lashing above this fraction of its breaking load: below it, no lashing can reach the
/// breaking load by the step's end (its tension would have to rise by a twentieth of the
/// breaking load within one substep).
const PARTING_WATCH: f64 = 0.95;

#[derive(Debug, Clone)]
struct Rk4Scratch {
    k: [Vec<f64>; 4],
    kv: [Vec<f64>; 4],
    q: Vec<f64>,
    v: Vec<f64>,
}

impl Simulator {
    /// A simulator starting from the model's settled state at t = 0.
    pub fn new(model: TrailerModel) -> Self {
        let state = model.initial_state();
        Self::with_state(model, state)
    }

    /// A simulator starting from a given state.
    pub fn with_state(model: TrailerModel, state: State) -> Self {
        let n = model.ndof();
        let z = || vec![0.0; n];
        let ws = model.workspace();
        Self {
            scratch: Rk4Scratch { k: [z(), z(), z(), z()], kv: [z(), z(), z(), z()], q: z(), v: z() },
            start: state.clone(),
            ratios: vec![0.0; model.params().lashings.len()],
            parted: Vec::new(),
            model,
            state,
            ws,
        }
    }

    /// The model.
    pub fn model(&self) -> &TrailerModel {
        &self.model
    }
    /// The current state.
    pub fn state(&self) -> &State {
        &self.state
    }
    /// Replace the current state (for perturbation studies).
    pub fn set_state(&mut self, state: State) {
        self.state = state;
    }
    /// The lashings parted so far, in order: (lashing index, time s, tension N at parting).
    pub fn parted(&self) -> &[(usize, f64, f64)] {
        &self.parted
    }

    /// Advance from sample `a` to sample `b` (`a.t` must be the current time) in `substeps`
    /// equal RK4 steps. Between the two samples every component of the ship's motion is
    /// interpolated linearly in time; the friction anchors slide after each substep.
    pub fn advance(&mut self, a: &ShipMotion, b: &ShipMotion, substeps: usize) -> Result<(), DynamicsError> {
        for s in [a, b] {
            if let Some(field) = s.first_non_finite() {
                return Err(DynamicsError::BadShipSample { t: s.t, reason: format!("{field} is not finite") });
            }
        }
        let span = b.t - a.t;
        if span.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
            return Err(DynamicsError::BadShipSample {
                t: b.t,
                reason: format!("time does not increase from {}", a.t),
            });
        }
        let substeps = substeps.max(1);
        let h = span / substeps as f64;
        let Self { model, state, ws, scratch, start: saved, ratios, parted } = &mut *self;
        let load_at = |model: &TrailerModel, frac: f64| model.frame_load_of(&ShipMotion::lerp(a, b, frac));
        let mut start = load_at(model, 0.0);
        for i in 0..substeps {
            let f0 = i as f64 / substeps as f64;
            let f1 = (i + 1) as f64 / substeps as f64;
            let mid = load_at(model, 0.5 * (f0 + f1));
            let end = load_at(model, f1);
            saved.clone_from(state);
            ws.break_ratio = 0.0;
            rk4_step(model, state, ws, scratch, h, [&start, &mid, &end]);
            state.t = if i + 1 == substeps { b.t } else { a.t + span * f1 };
            if ws.break_ratio >= PARTING_WATCH {
                part_within(model, state, saved, ws, scratch, ratios, parted, &load_at, [a.t, span], [f0, f1]);
            }
            model.update_anchors(state, ws);
            check(model, state)?;
            start = end;
        }
        Ok(())
    }

    /// The outputs at the current state for the ship sample at the current time.
    pub fn outputs(&mut self, ship: &ShipMotion, out: &mut Outputs) {
        self.model.outputs(&self.state, ship, &mut self.ws, out);
    }
}

/// One classical RK4 step of `h` on `(q, q̇)`, with the ship's loading at the step's start,
/// middle and end. Friction anchors are held for the step.
fn rk4_step(
    model: &TrailerModel,
    state: &mut State,
    ws: &mut Workspace,
    scratch: &mut Rk4Scratch,
    h: f64,
    loads: [&FrameLoad; 3],
) {
    let n = model.ndof();
    let Rk4Scratch { k, kv, q, v } = scratch;
    k[0].copy_from_slice(&state.v);
    model.accelerations(&state.q, &state.v, &state.anchors, loads[0], ws, &mut kv[0]);
    for (stage, (frac, load)) in [(0.5, loads[1]), (0.5, loads[1]), (1.0, loads[2])].into_iter().enumerate() {
        for i in 0..n {
            q[i] = state.q[i] + frac * h * k[stage][i];
            v[i] = state.v[i] + frac * h * kv[stage][i];
        }
        k[stage + 1].copy_from_slice(v);
        model.accelerations(q, v, &state.anchors, load, ws, &mut kv[stage + 1]);
    }
    for i in 0..n {
        state.q[i] += h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
        state.v[i] += h / 6.0 * (kv[0][i] + 2.0 * kv[1][i] + 2.0 * kv[2][i] + kv[3][i]);
    }
}

/// One RK4 step from `from` to `to` over fractions `[fa, fb]` of the exchange step `span`
/// long that starts at `t0`, with the ship's loading interpolated within it.
#[allow(clippy::too_many_arguments)]
fn step_between(
    model: &TrailerModel,
    from: &State,
    to: &mut State,
    ws: &mut Workspace,
    scratch: &mut Rk4Scratch,
    load_at: &dyn Fn(&TrailerModel, f64) -> FrameLoad,
    [t0, span]: [f64; 2],
    [fa, fb]: [f64; 2],
) {
    to.clone_from(from);
    let loads = [load_at(model, fa), load_at(model, 0.5 * (fa + fb)), load_at(model, fb)];
    rk4_step(model, to, ws, scratch, span * (fb - fa), [&loads[0], &loads[1], &loads[2]]);
    to.t = t0 + span * fb;
}

/// After a substep over fractions `[f0, f1]` of the exchange step (taken from `saved` to
/// `state`) in which a lashing came near its breaking load: if one reached it, find the
/// instant by bisecting the substep, take the substep again to that instant, part every lashing
/// at or above its breaking load there, and take the rest of the substep without them (and
/// again, if another parts in it). Up to the parting instant the run is the run without
/// parting, bit for bit: the substeps before it are not touched.
#[allow(clippy::too_many_arguments)]
fn part_within(
    model: &mut TrailerModel,
    state: &mut State,
    saved: &mut State,
    ws: &mut Workspace,
    scratch: &mut Rk4Scratch,
    ratios: &mut [f64],
    parted: &mut Vec<(usize, f64, f64)>,
    load_at: &dyn Fn(&TrailerModel, f64) -> FrameLoad,
    step: [f64; 2],
    [mut f0, f1]: [f64; 2],
) {
    let t_end = state.t;
    let mut trial = saved.clone();
    loop {
        model.break_ratios(state, ws, ratios);
        if ratios.iter().all(|&r| r < 1.0) {
            return;
        }
        // Bisect on the fraction of what is left of the substep: below `lo` no lashing has
        // reached its breaking load, at `hi` one has.
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for _ in 0..PARTING_BISECTIONS {
            let theta = 0.5 * (lo + hi);
            step_between(model, saved, &mut trial, ws, scratch, load_at, step, [f0, f0 + theta * (f1 - f0)]);
            model.break_ratios(&trial, ws, ratios);
            if ratios.iter().any(|&r| r >= 1.0) {
                hi = theta;
            } else {
                lo = theta;
            }
        }
        let f_part = f0 + hi * (f1 - f0);
        step_between(model, saved, state, ws, scratch, load_at, step, [f0, f_part]);
        model.break_ratios(state, ws, ratios);
        for (i, &r) in ratios.iter().enumerate() {
            if r >= 1.0 {
                parted.push((i, state.t, r * model.lashings[i].breaking_load));
                model.part(i);
            }
        }
        // The rest of the substep, from the parting instant, without the parted lashings.
        saved.clone_from(state);
        step_between(model, saved, state, ws, scratch, load_at, step, [f_part, f1]);
        state.t = t_end;
        f0 = f_part;
    }
}

/// Stop on a non-finite or runaway state, naming the coordinate.
fn check(model: &TrailerModel, st: &State) -> Result<(), DynamicsError> {
    let limit = model.params().runaway_displacement;
    for (i, (&q, &v)) in st.q.iter().zip(&st.v).enumerate() {
        if !q.is_finite() || !v.is_finite() {
            let (what, value) = if q.is_finite() { ("rate of ", v) } else { ("", q) };
            return Err(DynamicsError::NonFinite { t: st.t, dof: format!("{what}{}", model.dof_name(i)), value });
        }
        if q.abs() > limit {
            return Err(DynamicsError::Runaway { t: st.t, dof: model.dof_name(i), value: q, limit });
        }
    }
    Ok(())
}
