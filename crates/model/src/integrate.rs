//! Fixed-step integration with the ship's motion interpolated linearly between exchanged
//! samples: classical fourth-order Runge–Kutta, and for a modal flexible chassis the same
//! scheme, in the same function, with the kept spine modes' own linear dynamics taken exactly (the exponential
//! Runge–Kutta method ETDRK4 of Cox & Matthews 2002, which is classical RK4 on every other
//! coordinate).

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
    /// The exponential integrator's coefficients for the last two step lengths used.
    coeffs: [Option<ExpCoeffs>; 2],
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
pub(crate) struct Rk4Scratch {
    k: [Vec<f64>; 4],
    kv: [Vec<f64>; 4],
    q: Vec<f64>,
    v: Vec<f64>,
    /// The kept modes' coordinates and rates at the first stage, for the third.
    qa: Vec<f64>,
    va: Vec<f64>,
}

impl Rk4Scratch {
    pub(crate) fn new(n: usize) -> Self {
        let z = || vec![0.0; n];
        Self { k: [z(), z(), z(), z()], kv: [z(), z(), z(), z()], q: z(), v: z(), qa: z(), va: z() }
    }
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
        let ws = model.workspace();
        Self {
            scratch: Rk4Scratch::new(n),
            coeffs: [None, None],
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
        let Self { model, state, ws, scratch, coeffs, start: saved, ratios, parted } = &mut *self;
        let load_at = |model: &TrailerModel, frac: f64| model.frame_load_of(&ShipMotion::lerp(a, b, frac));
        let mut start = load_at(model, 0.0);
        for i in 0..substeps {
            let f0 = i as f64 / substeps as f64;
            let f1 = (i + 1) as f64 / substeps as f64;
            let mid = load_at(model, 0.5 * (f0 + f1));
            let end = load_at(model, f1);
            saved.clone_from(state);
            ws.break_ratio = 0.0;
            step(model, state, ws, scratch, coeffs, h, [&start, &mid, &end]);
            state.t = if i + 1 == substeps { b.t } else { a.t + span * f1 };
            if ws.break_ratio >= PARTING_WATCH {
                let work = Work { ws: &mut *ws, scratch: &mut *scratch, coeffs: &mut *coeffs };
                part_within(model, state, saved, work, ratios, parted, &load_at, [a.t, span], [f0, f1]);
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

/// One step of `h`: classical RK4, or with kept spine modes the exponential RK4 step.
fn step(
    model: &TrailerModel,
    state: &mut State,
    ws: &mut Workspace,
    scratch: &mut Rk4Scratch,
    coeffs: &mut [Option<ExpCoeffs>; 2],
    h: f64,
    loads: [&FrameLoad; 3],
) {
    if model.mode_coordinates().is_empty() {
        // No kept mode: ETDRK4 is classical RK4, and needs no coefficients.
        return exp_rk4_step(model, state, ws, scratch, &[], h, loads);
    }
    // The substep is the span between two samples' times over the substeps, which varies in
    // its last bits from one exchange step to the next: a step within 10⁻⁹ of a cached one
    // uses its coefficients (their error, of order 10⁻⁹·hω relative, is far below the
    // method's truncation error), so the run's substep is computed once.
    let c = match coeffs.iter().position(|c| c.as_ref().is_some_and(|c| (c.h - h).abs() <= 1e-9 * h)) {
        Some(i) => coeffs[i].as_ref().expect("found"),
        None => {
            // Keep the first length (the run's substep) and replace the other.
            let slot = if coeffs[0].is_none() { 0 } else { 1 };
            coeffs[slot].insert(ExpCoeffs::new(model, h))
        }
    };
    exp_rk4_step(model, state, ws, scratch, &c.modes, h, loads);
}

/// The exact linear flow of one kept mode, `ü + 2ζω·u̇ + ω²·u = a(t)`, over one step `h`,
/// as the ETDRK4 method uses it. With `L = [[0, 1], [−ω², −2ζω]]` on `(u, u̇)` and `φ_k` the
/// functions `φ_0(z) = e^z`, `φ_{k+1}(z) = (φ_k(z) − 1/k!)/z`:
/// - `half`, `full`: `e^{hL/2}` and `e^{hL}`, row-major;
/// - `kick`: `(h/2)·φ_1(hL/2)·(0, 1)ᵀ`, what a constant unit acceleration adds in half a step;
/// - `b1`, `b23`, `b4`: the final stage's weights on the four stages' accelerations,
///   `h·(φ_1 − 3φ_2 + 4φ_3)`, `h·(2φ_2 − 4φ_3)` and `h·(4φ_3 − φ_2)` at `hL`, times `(0, 1)ᵀ`.
///
/// As `h·ω → 0` these are RK4's weights. The φ's come from one matrix exponential of the
/// block matrix `[[hL, I, 0, 0], [0, 0, I, 0], [0, 0, 0, I], [0, 0, 0, 0]]`, whose first block
/// row is `[e^{hL}, φ_1, φ_2, φ_3]` (Al-Mohy & Higham 2011): no cancellation for small `hω`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ModeStep {
    half: [f64; 4],
    full: [f64; 4],
    kick: [f64; 2],
    b1: [f64; 2],
    b23: [f64; 2],
    b4: [f64; 2],
}

impl ModeStep {
    /// The coefficients of one mode of natural frequency `omega` (rad/s) and damping ratio
    /// `zeta` for a step of `h`.
    fn new(omega: f64, zeta: f64, h: f64) -> Self {
        let l = nalgebra::Matrix2::new(0.0, 1.0, -omega * omega, -2.0 * zeta * omega);
        let phis = |a: nalgebra::Matrix2<f64>, p: usize| {
            let n = 2 * (p + 1);
            let mut b = nalgebra::DMatrix::<f64>::zeros(n, n);
            b.view_mut((0, 0), (2, 2)).copy_from(&a);
            for k in 0..p {
                b.view_mut((2 * k, 2 * k + 2), (2, 2)).fill_with_identity();
            }
            let e = b.exp();
            (0..=p).map(|k| e.fixed_view::<2, 2>(0, 2 * k).into_owned()).collect::<Vec<nalgebra::Matrix2<f64>>>()
        };
        let flat = |m: &nalgebra::Matrix2<f64>| [m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]];
        let col = |m: nalgebra::Matrix2<f64>| [m[(0, 1)], m[(1, 1)]];
        let half = phis(l * (0.5 * h), 1);
        let full = phis(l * h, 3);
        ModeStep {
            half: flat(&half[0]),
            full: flat(&full[0]),
            kick: col(half[1] * (0.5 * h)),
            b1: col((full[1] - full[2] * 3.0 + full[3] * 4.0) * h),
            b23: col((full[2] * 2.0 - full[3] * 4.0) * h),
            b4: col((full[3] * 4.0 - full[2]) * h),
        }
    }
}

/// `ModeStep`s for every kept mode at one step length.
#[derive(Clone, Debug)]
pub(crate) struct ExpCoeffs {
    /// The step length, s.
    h: f64,
    pub(crate) modes: Vec<ModeStep>,
}

impl ExpCoeffs {
    pub(crate) fn new(model: &TrailerModel, h: f64) -> Self {
        let zeta = model.params().spine.damping_ratio;
        let modes = model.modes.iter().map(|m| ModeStep::new(m.omega, zeta, h)).collect();
        Self { h, modes }
    }
}

/// `m·(u, u̇) + kick·a`, for a row-major 2×2 `m`.
#[inline]
fn flow(m: &[f64; 4], u: f64, du: f64, kick: [f64; 2], a: f64) -> (f64, f64) {
    (m[0] * u + m[1] * du + kick[0] * a, m[2] * u + m[3] * du + kick[1] * a)
}

/// One ETDRK4 step (Cox & Matthews 2002) of `h`, with the ship's loading at the step's start,
/// middle and end and the friction anchors held: classical RK4 on the rigid coordinates (on
/// every coordinate, for a chassis without kept modes: `modes` empty), and on each kept mode
/// its own stiffness and damping taken exactly and every other force (the lashings, supports,
/// inertia and torsion acting on it) by the same four stages. The modes' stiffness then sets
/// no limit on `h`: only the other forces' does (`TrailerModel::stability`).
fn exp_rk4_step(
    model: &TrailerModel,
    state: &mut State,
    ws: &mut Workspace,
    scratch: &mut Rk4Scratch,
    modes: &[ModeStep],
    h: f64,
    loads: [&FrameLoad; 3],
) {
    let anchors = &state.anchors;
    let stage_load = [loads[0], loads[1], loads[1], loads[2]];
    exp_rk4(model.mode_coordinates(), modes, h, &mut state.q, &mut state.v, scratch, |stage, q, v, acc| {
        model.explicit_accelerations(q, v, anchors, stage_load[stage], ws, acc)
    });
}

/// The ETDRK4 step on `(q, v)` with the explicit accelerations `accel(stage, q, v, acc)` of
/// stages 0 to 3 (at the step's start, middle, middle and end): what the simulator takes, and
/// what the step check takes on the linearised model to find its amplification matrix.
pub(crate) fn exp_rk4(
    modal: std::ops::Range<usize>,
    modes: &[ModeStep],
    h: f64,
    state_q: &mut [f64],
    state_v: &mut [f64],
    scratch: &mut Rk4Scratch,
    mut accel: impl FnMut(usize, &[f64], &[f64], &mut [f64]),
) {
    let nr = modal.start;
    let Rk4Scratch { k, kv, q, v, qa, va } = scratch;
    k[0].copy_from_slice(state_v);
    accel(0, state_q, state_v, &mut kv[0]);
    for stage in 0..3 {
        let frac = [0.5, 0.5, 1.0][stage];
        for i in 0..nr {
            q[i] = state_q[i] + frac * h * k[stage][i];
            v[i] = state_v[i] + frac * h * kv[stage][i];
        }
        for (m, i) in modes.iter().zip(modal.clone()) {
            (q[i], v[i]) = match stage {
                0 => {
                    let (u, du) = flow(&m.half, state_q[i], state_v[i], m.kick, kv[0][i]);
                    (qa[i], va[i]) = (u, du);
                    (u, du)
                }
                1 => flow(&m.half, state_q[i], state_v[i], m.kick, kv[1][i]),
                _ => flow(&m.half, qa[i], va[i], m.kick, 2.0 * kv[2][i] - kv[0][i]),
            };
        }
        k[stage + 1].copy_from_slice(v);
        accel(stage + 1, q, v, &mut kv[stage + 1]);
    }
    for i in 0..nr {
        state_q[i] += h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
        state_v[i] += h / 6.0 * (kv[0][i] + 2.0 * kv[1][i] + 2.0 * kv[2][i] + kv[3][i]);
    }
    for (m, i) in modes.iter().zip(modal) {
        let (u, du) = flow(&m.full, state_q[i], state_v[i], [0.0; 2], 0.0);
        let a = [kv[0][i], kv[1][i] + kv[2][i], kv[3][i]];
        state_q[i] = u + m.b1[0] * a[0] + m.b23[0] * a[1] + m.b4[0] * a[2];
        state_v[i] = du + m.b1[1] * a[0] + m.b23[1] * a[1] + m.b4[1] * a[2];
    }
}

/// The integrator's scratch, borrowed together.
struct Work<'a> {
    ws: &'a mut Workspace,
    scratch: &'a mut Rk4Scratch,
    coeffs: &'a mut [Option<ExpCoeffs>; 2],
}

/// One step from `from` to `to` over fractions `[fa, fb]` of the exchange step `span`
/// long that starts at `t0`, with the ship's loading interpolated within it.
fn step_between(
    model: &TrailerModel,
    from: &State,
    to: &mut State,
    w: &mut Work,
    load_at: &dyn Fn(&TrailerModel, f64) -> FrameLoad,
    [t0, span]: [f64; 2],
    [fa, fb]: [f64; 2],
) {
    to.clone_from(from);
    let loads = [load_at(model, fa), load_at(model, 0.5 * (fa + fb)), load_at(model, fb)];
    step(model, to, w.ws, w.scratch, w.coeffs, span * (fb - fa), [&loads[0], &loads[1], &loads[2]]);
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
    mut w: Work,
    ratios: &mut [f64],
    parted: &mut Vec<(usize, f64, f64)>,
    load_at: &dyn Fn(&TrailerModel, f64) -> FrameLoad,
    step: [f64; 2],
    [mut f0, f1]: [f64; 2],
) {
    let t_end = state.t;
    let mut trial = saved.clone();
    loop {
        model.break_ratios(state, w.ws, ratios);
        if ratios.iter().all(|&r| r < 1.0) {
            return;
        }
        // Bisect on the fraction of what is left of the substep: below `lo` no lashing has
        // reached its breaking load, at `hi` one has.
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for _ in 0..PARTING_BISECTIONS {
            let theta = 0.5 * (lo + hi);
            step_between(model, saved, &mut trial, &mut w, load_at, step, [f0, f0 + theta * (f1 - f0)]);
            model.break_ratios(&trial, w.ws, ratios);
            if ratios.iter().any(|&r| r >= 1.0) {
                hi = theta;
            } else {
                lo = theta;
            }
        }
        let f_part = f0 + hi * (f1 - f0);
        step_between(model, saved, state, &mut w, load_at, step, [f0, f_part]);
        model.break_ratios(state, w.ws, ratios);
        for (i, &r) in ratios.iter().enumerate() {
            if r >= 1.0 {
                parted.push((i, state.t, r * model.lashings[i].breaking_load));
                model.part(i);
            }
        }
        // The rest of the substep, from the parting instant, without the parted lashings.
        saved.clone_from(state);
        step_between(model, saved, state, &mut w, load_at, step, [f_part, f1]);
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

#[cfg(test)]
mod tests {
    use super::*;

    /// One ETDRK4 step on a lone undamped mode `q̈ + ω²·q = f(t)` from `(q0, v0)`, with the
    /// forcing a function of time alone (stages at 0, h/2, h/2, h).
    fn one_step(omega: f64, zeta: f64, h: f64, (q0, v0): (f64, f64), f: impl Fn(f64) -> f64) -> (f64, f64) {
        let modes = [ModeStep::new(omega, zeta, h)];
        let (mut q, mut v) = (vec![q0], vec![v0]);
        let mut scratch = Rk4Scratch::new(1);
        let at = [0.0, 0.5 * h, 0.5 * h, h];
        exp_rk4(0..1, &modes, h, &mut q, &mut v, &mut scratch, |stage, _, _, acc| acc[0] = f(at[stage]));
        (q[0], v[0])
    }

    /// The exact flow: `e^{hL}` of an undamped mode is the rotation
    /// `[[cos ωh, sin ωh/ω], [−ω·sin ωh, cos ωh]]`, at a small and at a very large `ωh`.
    #[test]
    fn the_free_flow_is_the_closed_form_rotation() {
        for (omega, h) in [(30.0, 1e-3), (2834.0, 0.01)] {
            let m = ModeStep::new(omega, 0.0, h);
            let (s, c) = (omega * h).sin_cos();
            let want = [c, s / omega, -omega * s, c];
            for (got, want) in m.full.iter().zip(want) {
                assert!((got - want).abs() < 1e-12 * want.abs().max(1.0), "{:?} against {want:?}", m.full);
            }
        }
    }

    /// ETDRK4 is exact for a forcing quadratic in time when the mode's own stiffness is all
    /// its state dependence: from rest, `q̈ + ω²·q = c0 + c1·t + c2·t²` has the closed form
    /// `q = c0/ω² + c1·t/ω² + c2·(t²/ω² − 2/ω⁴) − A·cos ωt − B·sin ωt` with A and B from
    /// q(0) = q̇(0) = 0; one step of 10 ms lands on it, at ωh = 0.3 and at ωh = 28.
    #[test]
    fn a_quadratic_forcing_is_integrated_exactly() {
        let (c0, c1, c2) = (3.0, -20.0, 400.0);
        let h = 0.01;
        for omega in [30.0f64, 2834.0] {
            let w2 = omega * omega;
            let (a, b) = (c0 / w2 - 2.0 * c2 / (w2 * w2), c1 / (w2 * omega));
            let q = c0 / w2 + c1 * h / w2 + c2 * (h * h / w2 - 2.0 / (w2 * w2))
                - a * (omega * h).cos()
                - b * (omega * h).sin();
            let v = c1 / w2 + 2.0 * c2 * h / w2 + a * omega * (omega * h).sin() - b * omega * (omega * h).cos();
            let (gq, gv) = one_step(omega, 0.0, h, (0.0, 0.0), |t| c0 + c1 * t + c2 * t * t);
            assert!((gq - q).abs() < 1e-9 * q.abs().max(1e-12) + 1e-18, "ω {omega}: q {gq} against {q}");
            assert!((gv - v).abs() < 1e-9 * v.abs().max(1e-12) + 1e-15, "ω {omega}: v {gv} against {v}");
        }
    }

    /// With damping, a constant forcing from rest gives the damped step response
    /// `q = a/ω²·(1 − e^{−ζωt}·(cos ω_d t + ζω/ω_d·sin ω_d t))`, `ω_d = ω·√(1 − ζ²)`.
    #[test]
    fn a_damped_mode_takes_a_constant_load_exactly() {
        let (omega, zeta, h, acc) = (300.0f64, 0.2f64, 0.01f64, 5.0f64);
        let wd = omega * (1.0 - zeta * zeta).sqrt();
        let decay = (-zeta * omega * h).exp();
        let q = acc / (omega * omega) * (1.0 - decay * ((wd * h).cos() + zeta * omega / wd * (wd * h).sin()));
        let (gq, _) = one_step(omega, zeta, h, (0.0, 0.0), |_| acc);
        assert!((gq - q).abs() < 1e-12 * q.abs(), "{gq} against {q}");
    }
}
