//! Statics and linearisation: settling the trailer, stiffness and damping matrices, natural
//! frequencies and the largest stable step.

use nalgebra::{DMatrix, DVector};

use crate::model::{FrameLoad, LashingLaw, Only, TrailerModel, modes};
use crate::{ModelError, State};
use lashsim_seakeeping::ShipMotion;

/// Newton's method on the static generalised forces, with a central-difference Jacobian.
pub(crate) fn solve_static(
    model: &TrailerModel,
    mut q: Vec<f64>,
    anchors: &[[f64; 2]],
    load: &FrameLoad,
    law: LashingLaw,
) -> Result<Vec<f64>, ModelError> {
    let n = model.ndof();
    let mut ws = model.workspace();
    let mut f = vec![0.0; n];
    let weight = model.params().total_mass() * model.params().gravity;
    let tol = 1e-10 * weight;
    let max_iter = 50;
    let mut residual = f64::INFINITY;
    for _ in 0..max_iter {
        model.forces_into(&q, anchors, load, law, Only::All, &mut ws, &mut f);
        residual = f.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        if residual < tol {
            return Ok(q);
        }
        let j = jacobian(model, &q, anchors, load, law, Only::All, &mut ws);
        // A column of zeros: nothing resists that coordinate.
        let scale = j.amax();
        if let Some(k) = (0..n).find(|&k| j.column(k).amax() <= 1e-12 * scale) {
            return Err(ModelError::Unrestrained { dof: model.dof_name(k) });
        }
        let dq = j
            .lu()
            .solve(&DVector::from_column_slice(&f))
            .ok_or(ModelError::NoEquilibrium { iterations: 0, residual })?;
        for (qi, d) in q.iter_mut().zip(dq.iter()) {
            *qi -= d;
        }
    }
    Err(ModelError::NoEquilibrium { iterations: max_iter, residual })
}

/// `∂Q/∂q` by central differences, at zero velocity.
fn jacobian(
    model: &TrailerModel,
    q: &[f64],
    anchors: &[[f64; 2]],
    load: &FrameLoad,
    law: LashingLaw,
    only: Only,
    ws: &mut crate::model::Workspace,
) -> DMatrix<f64> {
    let n = model.ndof();
    let mut j = DMatrix::zeros(n, n);
    let mut qp = q.to_vec();
    let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
    for k in 0..n {
        let h = 1e-7;
        qp[k] = q[k] + h;
        model.forces_into(&qp, anchors, load, law, only, ws, &mut fp);
        qp[k] = q[k] - h;
        model.forces_into(&qp, anchors, load, law, only, ws, &mut fm);
        qp[k] = q[k];
        for i in 0..n {
            j[(i, k)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    j
}

/// The model linearised about a state: `M·δq̈ + C·δq̇ + K·δq = 0`.
#[derive(Clone, Debug)]
pub struct Linearised {
    /// Mass matrix.
    pub mass: DMatrix<f64>,
    /// Stiffness matrix `−∂Q/∂q`.
    pub stiffness: DMatrix<f64>,
    /// Damping matrix `−∂Q/∂q̇`.
    pub damping: DMatrix<f64>,
}

impl Linearised {
    /// Undamped natural frequencies (rad/s, ascending) and mass-normalised mode shapes.
    pub fn modes(&self) -> Option<(Vec<f64>, DMatrix<f64>)> {
        let k = (&self.stiffness + self.stiffness.transpose()) * 0.5;
        modes(&self.mass, &k)
    }
}

/// The stiffest mode and the largest step the integrator can take on it.
#[derive(Clone, Debug, PartialEq)]
pub struct Stability {
    /// Highest undamped natural frequency, rad/s.
    pub omega_max: f64,
    /// The element holding most of that mode's strain energy, e.g. "lashing 'L1'".
    pub stiffest: String,
    /// Largest stable step of classical RK4 on that mode, `2√2/ω`, s.
    pub max_step: f64,
}

/// RK4's stability limit on the imaginary axis, `|λh| ≤ 2√2`.
pub const RK4_IMAGINARY_LIMIT: f64 = 2.0 * std::f64::consts::SQRT_2;

impl TrailerModel {
    /// Linearise about `state` with the ship still (friction anchors as in the state).
    pub fn linearise(&self, state: &State) -> Linearised {
        self.linearise_with(state, LashingLaw::Spring, Only::All)
    }

    fn linearise_with(&self, state: &State, law: LashingLaw, only: Only) -> Linearised {
        let load = self.frame_load_of(&ShipMotion::still(0.0));
        let mut ws = self.workspace();
        let stiffness = -jacobian(self, &state.q, &state.anchors, &load, law, only, &mut ws);
        let n = self.ndof();
        let mut damping = DMatrix::zeros(n, n);
        let mut v = state.v.clone();
        let h = 1e-6;
        for k in 0..n {
            v[k] = state.v[k] + h;
            self.generalised_forces(&state.q, &v, &state.anchors, &load, law, only, &mut ws, None);
            let fp = ws_red(&ws);
            v[k] = state.v[k] - h;
            self.generalised_forces(&state.q, &v, &state.anchors, &load, law, only, &mut ws, None);
            let fm = ws_red(&ws);
            v[k] = state.v[k];
            for i in 0..n {
                damping[(i, k)] = -(fp[i] - fm[i]) / (2.0 * h);
            }
        }
        Linearised { mass: self.mass_matrix(), stiffness, damping }
    }

    /// The stiffest mode at the settled state, which element it belongs to, and the
    /// largest stable RK4 step. Every lashing counts as taut, even one set up without
    /// pretension, since it is taut whenever it carries load.
    pub fn stability(&self) -> Stability {
        let state = self.initial_state();
        // With kept spine modes the integrator takes their own stiffness exactly
        // (`integrate.rs`, ETDRK4): the step is limited by every other force.
        let only = if self.modes.is_empty() { Only::All } else { Only::Explicit };
        let lin = self.linearise_with(&state, LashingLaw::Bilateral, only);
        let Some((freqs, shapes)) = lin.modes() else {
            return Stability { omega_max: f64::INFINITY, stiffest: "the model".into(), max_step: 0.0 };
        };
        let top = freqs.len() - 1;
        let omega_max = freqs[top];
        let mode: Vec<f64> = shapes.column(top).iter().copied().collect();
        // Strain energy of the mode in each element: φᵀ·K_e·φ, with K_e·φ by a directional
        // central difference of that element's forces alone.
        let load = self.frame_load_of(&ShipMotion::still(0.0));
        let mut ws = self.workspace();
        let n = self.ndof();
        let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
        let eps = 1e-7 / mode.iter().fold(0.0f64, |a, x| a.max(x.abs())).max(1e-30);
        let shifted = |s: f64| state.q.iter().zip(&mode).map(|(q, p)| q + s * p).collect::<Vec<_>>();
        let (qp, qm) = (shifted(eps), shifted(-eps));
        let mut best = (f64::NEG_INFINITY, String::from("the model"));
        for (only, name) in self.element_names() {
            self.forces_into(&qp, &state.anchors, &load, LashingLaw::Bilateral, only, &mut ws, &mut fp);
            self.forces_into(&qm, &state.anchors, &load, LashingLaw::Bilateral, only, &mut ws, &mut fm);
            let energy: f64 = (0..n).map(|i| -mode[i] * (fp[i] - fm[i]) / (2.0 * eps)).sum();
            if energy > best.0 {
                best = (energy, name);
            }
        }
        // RK4 on the stiffest mode; with kept modes this is a lower bound for ETDRK4, whose
        // exact limit follows.
        let rk4 = RK4_IMAGINARY_LIMIT / omega_max;
        let max_step = if self.modes.is_empty() { rk4 } else { self.exponential_max_step(&lin, rk4) };
        Stability { omega_max, stiffest: best.1, max_step }
    }

    /// The largest step at which ETDRK4 is stable on the linearised model (every lashing
    /// taut): the largest `h` whose amplification matrix `R(h)`, the map of one step
    /// `(q, v) ↦ (q', v')` built column by column from the very step the simulator takes, has
    /// no eigenvalue outside the unit circle. Searched upwards from `h0` (where the explicit
    /// forces alone are within RK4's limit) in steps of 25 % to the first unstable step, then
    /// bisected to 0.5 %.
    fn exponential_max_step(&self, lin: &Linearised, h0: f64) -> f64 {
        let mut radius = self.amplification(lin);
        let mut stable = |h: f64| radius(h) <= 1.0 + 1e-9;
        let mut lo = h0;
        while !stable(lo) {
            lo *= 0.5;
            if lo < 1e-9 * h0 {
                return 0.0;
            }
        }
        let mut hi = None;
        for _ in 0..20 {
            let h = lo * 1.25;
            if stable(h) {
                lo = h;
            } else {
                hi = Some(h);
                break;
            }
        }
        if let Some(mut hi) = hi {
            while hi / lo > 1.005 {
                let mid = (lo * hi).sqrt();
                if stable(mid) { lo = mid } else { hi = mid }
            }
        }
        lo
    }

    /// The spectral radius of ETDRK4's amplification matrix on the linearised model at the
    /// settled state, every lashing taut, as a function of the step: the largest factor by
    /// which one step can grow a small disturbance.
    fn amplification(&self, lin: &Linearised) -> impl FnMut(f64) -> f64 + '_ {
        let n = self.ndof();
        let minv = lin.mass.clone().try_inverse().unwrap_or_else(|| DMatrix::from_element(n, n, f64::NAN));
        let (ak, ac) = (-&minv * &lin.stiffness, -&minv * &lin.damping);
        let modal = self.mode_coordinates();
        let mut scratch = crate::integrate::Rk4Scratch::new(n);
        move |h: f64| {
            let c = crate::integrate::ExpCoeffs::new(self, h);
            let mut r = DMatrix::<f64>::zeros(2 * n, 2 * n);
            let (mut q, mut v) = (vec![0.0; n], vec![0.0; n]);
            for j in 0..2 * n {
                q.fill(0.0);
                v.fill(0.0);
                if j < n {
                    q[j] = 1.0
                } else {
                    v[j - n] = 1.0
                }
                crate::integrate::exp_rk4(modal.clone(), &c.modes, h, &mut q, &mut v, &mut scratch, |_, q, v, acc| {
                    let a = &ak * DVector::from_column_slice(q) + &ac * DVector::from_column_slice(v);
                    acc.copy_from_slice(a.as_slice());
                });
                for i in 0..n {
                    r[(i, j)] = q[i];
                    r[(n + i, j)] = v[i];
                }
            }
            r.complex_eigenvalues().iter().map(|l| l.norm()).fold(0.0, f64::max)
        }
    }

    /// The spectral radius of one step of `h` on the model linearised at its settled state
    /// (every lashing taut), for a modal chassis (`None` for the others, integrated by RK4,
    /// whose limit is `RK4_IMAGINARY_LIMIT` over the highest frequency).
    pub fn step_growth(&self, h: f64) -> Option<f64> {
        if self.modes.is_empty() {
            return None;
        }
        let lin = self.linearise_with(&self.initial_state(), LashingLaw::Bilateral, Only::Explicit);
        Some(self.amplification(&lin)(h))
    }
}

fn ws_red(ws: &crate::model::Workspace) -> Vec<f64> {
    ws.reduced().to_vec()
}
