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
}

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
        let Self { model, state, ws, scratch } = &mut *self;
        let load_at = |frac: f64| model.frame_load_of(&ShipMotion::lerp(a, b, frac));
        let mut start = load_at(0.0);
        for i in 0..substeps {
            let f0 = i as f64 / substeps as f64;
            let f1 = (i + 1) as f64 / substeps as f64;
            let mid = load_at(0.5 * (f0 + f1));
            let end = load_at(f1);
            rk4_step(model, state, ws, scratch, h, [&start, &mid, &end]);
            state.t = if i + 1 == substeps { b.t } else { a.t + span * f1 };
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
