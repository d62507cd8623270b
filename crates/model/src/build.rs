//! Building a model: the geometry resolved from the parameters, the chassis's mass and spine
//! matrices, the trailer settled on a level still deck, and the lashings set up on the
//! settled geometry. It uses the model's evaluation (`model.rs`) and the static solver
//! (`equilibrium.rs`); neither of those uses it, so the three modules form no circle.

use lashsim_seakeeping::ShipMotion;
use nalgebra::{DMatrix, Rotation3, Vector3};

use crate::elements::{SpineCoupling, SupportContact};
use crate::model::*;
use crate::params::{Chassis, Side, SpineCoordinates, TrailerParams};
use crate::{ModelError, State};

impl TrailerModel {
    /// Resolve the geometry, build the chassis model, settle the trailer on a level still
    /// deck and set the lashings up on the settled geometry with their pretension.
    pub fn new(params: TrailerParams) -> Result<Self, ModelError> {
        crate::validate::check(&params)?;
        let n_sec = params.sections.len();
        let sec_mass: Vec<f64> =
            params.sections.iter().flat_map(|s| [s.mass, s.mass, s.mass, s.roll_inertia, s.pitch_inertia]).collect();
        let spine = NodalSpine::new(&params, &sec_mass)?;
        let nodal = params.chassis == Chassis::Flexible && params.spine.coordinates == SpineCoordinates::Nodal;
        let kept: Vec<(ElasticMode, Vec<f64>)> = match params.chassis {
            Chassis::Flexible if !nodal => {
                let yaw = nodal_yaw_map(&params);
                let mut kept: Vec<_> = spine
                    .elastic
                    .iter()
                    .filter(|m| m.omega <= params.spine.mode_cutoff)
                    .map(|m| ElasticMode::scaled(m, &sec_mass, &yaw))
                    .collect();
                kept.sort_by_key(|(m, _)| m.plane != Plane::Vertical);
                kept
            }
            _ => Vec::new(),
        };
        let planes = ModalPlane::of(&kept, 5 + n_sec);
        let modes: Vec<ElasticMode> = kept.into_iter().map(|(m, _)| m).collect();
        let ndof = if nodal { SECTION_DOF * n_sec } else { 5 + n_sec + modes.len() };
        let zg = params.cg_above_spine;
        let cg_nominal: Vec<_> =
            params.sections.iter().map(|s| Vector3::new(s.station, 0.0, params.spine_height + zg)).collect();
        let lashings = params
            .lashings
            .iter()
            .map(|l| LashGeom {
                section: l.section,
                body: Vector3::new(0.0, l.side.sign() * l.spar_half_width, -(zg + l.spar_below_spine)),
                deck: Vector3::from(l.deck_point),
                element: l.law.clone(), // set up once the trailer has settled
                breaking_load: l.breaking_load,
                parted: false,
            })
            .collect();
        let mut contacts = Vec::new();
        for (i, s) in params.supports.iter().enumerate() {
            for side in Side::BOTH {
                let body = Vector3::new(0.0, side.sign() * s.half_width, -(zg + s.below_spine));
                contacts.push(ContactGeom {
                    support: i,
                    section: s.section,
                    body,
                    nominal: cg_nominal[s.section] + body,
                    element: SupportContact {
                        stiffness: s.stiffness,
                        damping: s.damping,
                        tangential_stiffness: s.tangential_stiffness,
                        tangential_damping: s.tangential_damping,
                        friction: s.friction,
                    },
                });
            }
        }
        let trailer_from_ship = Rotation3::from_axis_angle(&Vector3::z_axis(), -params.placement.yaw);
        let origin_in_trailer = trailer_from_ship * Vector3::from(params.placement.origin_in_ship);
        let mut model = Self {
            x_ref: params.cg_station(),
            n_sec,
            ndof,
            nodal,
            modes,
            planes,
            cg_nominal,
            lashings,
            contacts,
            sec_mass,
            rigid_mass_inv: Vec::new(),
            yaw_map: Vec::new(),
            spine: Vec::new(),
            mode_springs: Vec::new(),
            spine_sections: Vec::new(),
            trailer_from_ship,
            origin_in_trailer,
            equilibrium: State { t: 0.0, q: vec![0.0; ndof], v: vec![0.0; ndof], anchors: Vec::new() },
            params,
        };
        model.equilibrium.anchors = vec![[0.0; 2]; model.contacts.len()];
        model.yaw_map = model.build_yaw_map();
        model.build_mass_and_spine(&spine)?;
        model.set_up_lashings()?;
        Ok(model)
    }

    fn build_yaw_map(&self) -> Vec<Vec<(usize, f64)>> {
        match self.nodal {
            true => nodal_yaw_map(&self.params),
            // The chassis yaw; the kept modes carry their own (`ElasticMode::sec_shape`).
            false => vec![vec![(4, 1.0)]; self.n_sec],
        }
    }

    /// The spine's stiffness and damping on the model's coordinates: for the modal chassis each
    /// kept mode's own and the torsion on the section rolls, otherwise the nodal matrices
    /// projected (`projected_spine`); and the inverse mass matrix of a rigid or modal chassis.
    fn build_mass_and_spine(&mut self, spine: &NodalSpine) -> Result<(), ModelError> {
        let beta_t = self.torsion_beta(spine);
        let nr = 5 + self.n_sec;
        if !self.nodal && !self.modes.is_empty() {
            // The modal chassis: each kept mode's stiffness and damping are its own (the modes
            // diagonalise the bending and axial stiffness and their modal damping), and the
            // torsion acts on the section rolls, which the modes move too.
            self.mode_springs = self
                .modes
                .iter()
                .enumerate()
                .map(|(k, mode)| SpineCoupling {
                    row: nr + k,
                    col: nr + k,
                    stiffness: mode.mass * mode.omega * mode.omega,
                    damping: 2.0 * self.params.spine.damping_ratio * mode.omega * mode.mass,
                })
                .collect();
            let roll = |j: usize| SEC * j + 3;
            self.spine_sections = (0..self.n_sec)
                .flat_map(|a| (0..self.n_sec).map(move |b| (a, b)))
                .filter_map(|(a, b)| {
                    let k = spine.torsion[(SECTION_DOF * a + 3, SECTION_DOF * b + 3)];
                    (k != 0.0).then_some(SpineCoupling {
                        row: roll(a),
                        col: roll(b),
                        stiffness: k,
                        damping: beta_t * k,
                    })
                })
                .collect();
        } else {
            self.spine = self.projected_spine(spine, beta_t);
        }
        if !self.nodal {
            // The rigid chassis's coordinates, the first `nr` of a rigid or modal chassis: the
            // kept modes are mass-orthogonal to them and to one another (`solve_mass`).
            let m = self.mass_matrix().view((0, 0), (nr, nr)).into_owned();
            let inv = m.cholesky().ok_or(ModelError::SingularMass)?.inverse();
            self.rigid_mass_inv = inv.transpose().as_slice().to_vec();
        }
        Ok(())
    }

    /// The nodal spine's torsion (and, for the nodal chassis, its bending) projected on the
    /// model's coordinates by the constant map T (`K = Tᵀ·K_nodal·T`), one coupling per
    /// non-zero entry.
    fn projected_spine(&self, spine: &NodalSpine, beta_t: f64) -> Vec<SpineCoupling> {
        let t = self.transform();
        let to_gen = |k: &DMatrix<f64>| t.transpose() * k * &t;
        let kt = to_gen(&spine.torsion);
        let nd = self.ndof;
        // The nodal chassis bends; the rigid one (and a modal one that keeps no mode, the same
        // model) does not.
        let (kb, cb) = match self.nodal {
            true => (to_gen(&spine.bending), to_gen(&spine.bending_damping)),
            false => (DMatrix::zeros(nd, nd), DMatrix::zeros(nd, nd)),
        };
        let scale = (&kt + &kb).amax();
        let c_scale = cb.amax();
        (0..nd)
            .flat_map(|r| (0..nd).map(move |c| (r, c)))
            .filter_map(|(r, c)| {
                let (vt, vb, vc) = (kt[(r, c)], kb[(r, c)], cb[(r, c)]);
                let stiff = vt.abs() + vb.abs() > 1e-13 * scale;
                let damped = vc.abs() > 1e-13 * c_scale;
                (stiff || damped).then_some(SpineCoupling {
                    row: r,
                    col: c,
                    stiffness: if stiff { vt + vb } else { 0.0 },
                    damping: beta_t * vt + if damped { vc } else { 0.0 },
                })
            })
            .collect()
    }

    /// Torsion is damped in proportion to its stiffness, β_t·K_torsion, with β_t set so that
    /// the stiffest mode of the chain of section rolls about the spine (inertia I + m·Z_G²)
    /// has the damping ratio: the same for every chassis model.
    fn torsion_beta(&self, spine: &NodalSpine) -> f64 {
        let zg = self.params.cg_above_spine;
        let ns = self.n_sec;
        let m_roll = DMatrix::from_fn(ns, ns, |a, b| {
            if a == b { self.params.sections[a].roll_inertia + self.params.sections[a].mass * zg * zg } else { 0.0 }
        });
        let k_roll = DMatrix::from_fn(ns, ns, |a, b| spine.torsion[(SECTION_DOF * a + 3, SECTION_DOF * b + 3)]);
        match max_frequency(&m_roll, &k_roll) {
            Some(w) if w > 0.0 => 2.0 * self.params.spine.damping_ratio / w,
            _ => 0.0,
        }
    }

    /// Settle on a level still deck with each lashing pulling its pretension, then set each
    /// lashing's rest length so that the spring gives exactly that tension there.
    fn set_up_lashings(&mut self) -> Result<(), ModelError> {
        let still = self.frame_load_of(&ShipMotion::still(0.0));
        // Start with every support compressed, so that Newton sees the loaded stiffness.
        let k_total: f64 = self.contacts.iter().map(|c| c.element.stiffness).sum();
        let mut q = vec![0.0; self.ndof];
        let drop = -self.params.total_mass() * self.params.gravity / k_total;
        match self.nodal {
            false => q[2] = drop,
            true => (0..self.n_sec).for_each(|j| q[SECTION_DOF * j + 2] = drop),
        }
        let anchors = vec![[0.0; 2]; self.contacts.len()];
        let q = crate::equilibrium::solve_static(self, q, &anchors, &still, LashingLaw::Pretension)?;
        let mut ws = self.workspace();
        self.expand(&q, &mut ws.sec_q);
        ws.sec_v.fill(0.0);
        for (i, l) in self.params.lashings.iter().enumerate() {
            let g = &self.lashings[i];
            let (p, _) = self.point_motion(&ws, g.section, &g.body);
            let length = (g.deck - p).norm();
            self.lashings[i].element.set_up(length, l.pretension);
        }
        self.equilibrium = State { t: 0.0, q, v: vec![0.0; self.ndof], anchors };
        Ok(())
    }
}

/// Per section, its yaw as a combination of the nodal coordinates: the slope of the spine's
/// lateral line at the section's node, node y = y + Z_G·θ. The derivative of the parabola
/// through the node and its neighbours, one-sided at the ends: each set of weights sums to 0
/// and is exact for a straight line.
fn nodal_yaw_map(params: &TrailerParams) -> Vec<Vec<(usize, f64)>> {
    let x: Vec<f64> = params.sections.iter().map(|s| s.station).collect();
    let zg = params.cg_above_spine;
    let n = x.len();
    (0..n)
        .map(|j| {
            let w: Vec<(usize, f64)> = if j == 0 || j == n - 1 {
                let (a, b) = if j == 0 { (0, 1) } else { (n - 2, n - 1) };
                let d = x[b] - x[a];
                vec![(a, -1.0 / d), (b, 1.0 / d)]
            } else {
                let (h1, h2) = (x[j] - x[j - 1], x[j + 1] - x[j]);
                vec![(j - 1, -h2 / (h1 * (h1 + h2))), (j, (h2 - h1) / (h1 * h2)), (j + 1, h1 / (h2 * (h1 + h2)))]
            };
            w.into_iter().flat_map(|(k, c)| [(SECTION_DOF * k + 1, c), (SECTION_DOF * k + 3, c * zg)]).collect()
        })
        .collect()
}

/// The spine on the nodal coordinates (five per section), before any reduction: its torsion,
/// its bending and axial stiffness, their modal damping, and their elastic modes.
pub(crate) struct NodalSpine {
    torsion: DMatrix<f64>,
    bending: DMatrix<f64>,
    bending_damping: DMatrix<f64>,
    /// The elastic modes of `M·q̈ + K_bending·q = 0`, ascending, mass-normalised (`φᵀ·M·φ = 1`);
    /// the n + 5 rigid motions (the rigid chassis's coordinates), which bend nothing, left out.
    pub(crate) elastic: Vec<NodalMode>,
}

/// One elastic mode of the nodal spine.
pub(crate) struct NodalMode {
    pub(crate) omega: f64,
    plane: Plane,
    shape: Vec<f64>,
}

impl ElasticMode {
    /// The mode scaled so that its largest nodal component is +1, with its shape laid out as
    /// the section arrays (`SEC` per section), yaw included: the slope of the spine's lateral
    /// line it makes.
    fn scaled(m: &NodalMode, sec_mass: &[f64], yaw: &[Vec<(usize, f64)>]) -> (Self, Vec<f64>) {
        let big = m.shape.iter().copied().fold(0.0f64, |a, x| if x.abs() > a.abs() { x } else { a });
        let shape: Vec<f64> = m.shape.iter().map(|x| x / big).collect();
        let n_sec = shape.len() / SECTION_DOF;
        let mut sec_shape = vec![0.0; SEC * n_sec];
        for (i, &p) in shape.iter().enumerate() {
            sec_shape[SEC * (i / SECTION_DOF) + i % SECTION_DOF] = p;
        }
        for (j, w) in yaw.iter().enumerate() {
            sec_shape[SEC * j + 5] = w.iter().map(|&(i, c)| c * shape[i]).sum();
        }
        let mass = shape.iter().zip(sec_mass).map(|(p, m)| m * p * p).sum();
        (Self { omega: m.omega, plane: m.plane, mass, inv_mass: 1.0 / mass }, sec_shape)
    }
}

impl ModalPlane {
    /// One matrix per plane from the kept modes (vertical first), whose coordinates start at
    /// `first`.
    fn of(kept: &[(ElasticMode, Vec<f64>)], first: usize) -> Vec<Self> {
        let mut planes = Vec::new();
        let mut next = first;
        for plane in [Plane::Vertical, Plane::Lateral] {
            let shapes: Vec<&Vec<f64>> = kept.iter().filter(|(m, _)| m.plane == plane).map(|(_, s)| s).collect();
            if shapes.is_empty() {
                continue;
            }
            let n_sec = shapes[0].len() / SEC;
            let at: Vec<usize> = (0..n_sec).flat_map(|j| plane.comps().map(|d| SEC * j + d)).collect();
            let count = shapes.len();
            let pad = |n: usize| n.div_ceil(BLOCK) * BLOCK;
            let (rows_padded, modes_padded) = (pad(at.len()), pad(count));
            let mut by_row = vec![0.0; at.len() * modes_padded];
            let mut by_col = vec![0.0; count * rows_padded];
            for (r, &i) in at.iter().enumerate() {
                for (k, s) in shapes.iter().enumerate() {
                    by_row[r * modes_padded + k] = s[i];
                    by_col[k * rows_padded + r] = s[i];
                }
            }
            planes.push(Self { at, first: next, count, rows_padded, modes_padded, by_row, by_col });
            next += count;
        }
        planes
    }
}

impl NodalSpine {
    fn new(params: &TrailerParams, sec_mass: &[f64]) -> Result<Self, ModelError> {
        let n_sec = params.sections.len();
        let n = SECTION_DOF * n_sec;
        let zg = params.cg_above_spine;
        let sp = &params.spine;
        let idx = |j: usize, d: usize| SECTION_DOF * j + d;
        let add_outer = |k: &mut DMatrix<f64>, g: &[(usize, f64)], stiff: f64| {
            for &(a, ga) in g {
                for &(b, gb) in g {
                    k[(a, b)] += stiff * ga * gb;
                }
            }
        };
        let mut torsion = DMatrix::<f64>::zeros(n, n);
        for j in 0..n_sec.saturating_sub(1) {
            // Torsion S_K between adjacent sections (eqs 40, 44, 48).
            add_outer(&mut torsion, &[(idx(j, 3), 1.0), (idx(j + 1, 3), -1.0)], sp.torsional_stiffness);
        }
        let mut k = DMatrix::<f64>::zeros(n, n);
        if params.chassis == Chassis::Rigid {
            return Ok(Self { torsion, bending: k.clone(), bending_damping: k, elastic: Vec::new() });
        }
        let x: Vec<f64> = params.sections.iter().map(|s| s.station).collect();
        for j in 0..n_sec - 1 {
            let len = x[j + 1] - x[j];
            // Axial: node x = x − zg·α.
            add_outer(
                &mut k,
                &[(idx(j + 1, 0), 1.0), (idx(j + 1, 4), -zg), (idx(j, 0), -1.0), (idx(j, 4), zg)],
                sp.axial_stiffness / len,
            );
            // Vertical bending: an Euler–Bernoulli beam on (w, φ) = (z, −α) at each end.
            let ei = sp.bending_stiffness / len.powi(3);
            let ke = [
                [12.0, 6.0 * len, -12.0, 6.0 * len],
                [6.0 * len, 4.0 * len * len, -6.0 * len, 2.0 * len * len],
                [-12.0, -6.0 * len, 12.0, -6.0 * len],
                [6.0 * len, 2.0 * len * len, -6.0 * len, 4.0 * len * len],
            ];
            let map = [(idx(j, 2), 1.0), (idx(j, 4), -1.0), (idx(j + 1, 2), 1.0), (idx(j + 1, 4), -1.0)];
            for (a, &(ra, sa)) in map.iter().enumerate() {
                for (b, &(rb, sb)) in map.iter().enumerate() {
                    k[(ra, rb)] += ei * ke[a][b] * sa * sb;
                }
            }
        }
        // Lateral bending: sections have no yaw coordinate, so a three-node curvature spring on
        // the spine nodes' y = y + zg·θ, stiff as a simply supported beam over the two spans,
        // holds the nodes on a straight line.
        for j in 1..n_sec - 1 {
            let (la, lb) = (x[j] - x[j - 1], x[j + 1] - x[j]);
            let span = la + lb;
            let (wa, wb) = (lb / span, la / span);
            let stiff = 48.0 * sp.lateral_bending_stiffness / span.powi(3);
            add_outer(
                &mut k,
                &[
                    (idx(j, 1), 1.0),
                    (idx(j, 3), zg),
                    (idx(j - 1, 1), -wa),
                    (idx(j - 1, 3), -wa * zg),
                    (idx(j + 1, 1), -wb),
                    (idx(j + 1, 3), -wb * zg),
                ],
                stiff,
            );
        }
        // The elastic modes: all but the n + 5 rigid motions, which bend nothing. Bending in the
        // vertical plane (x, z, pitch, with the axial stiffness) and in the deck's plane (y,
        // roll) share no coordinate, so each plane's modes are found on its own, and each mode
        // is exactly zero in the other plane's coordinates. The vertical plane has three rigid
        // motions (x, z, pitch), the deck's n + 2 (y, yaw and each section's roll).
        let mut elastic = Vec::new();
        for (plane, dofs, rigid) in [(Plane::Vertical, vec![0, 2, 4], 3), (Plane::Lateral, vec![1, 3], n_sec + 2)] {
            let at: Vec<usize> = (0..n_sec).flat_map(|j| dofs.iter().map(move |&d| idx(j, d))).collect();
            let m = DMatrix::from_fn(at.len(), at.len(), |a, b| if a == b { sec_mass[at[a]] } else { 0.0 });
            let kg = DMatrix::from_fn(at.len(), at.len(), |a, b| k[(at[a], at[b])]);
            let (freqs, shapes) = modes(&m, &kg).ok_or(ModelError::SingularMass)?;
            for c in rigid..at.len() {
                let mut shape = vec![0.0; n];
                for (r, &i) in at.iter().enumerate() {
                    shape[i] = shapes[(r, c)];
                }
                elastic.push(NodalMode { omega: freqs[c], plane, shape });
            }
        }
        elastic.sort_by(|a, b| a.omega.total_cmp(&b.omega));
        // Modal damping: every elastic mode gets the damping ratio,
        // C = Σ 2ζω_k·(M·φ_k)(M·φ_k)ᵀ, which leaves the rigid motions undamped.
        let mut c = DMatrix::<f64>::zeros(n, n);
        for mode in &elastic {
            let mphi: Vec<f64> = mode.shape.iter().zip(sec_mass).map(|(p, m)| p * m).collect();
            let g: Vec<(usize, f64)> = mphi.into_iter().enumerate().collect();
            add_outer(&mut c, &g, 2.0 * sp.damping_ratio * mode.omega);
        }
        Ok(Self { torsion, bending: k, bending_damping: c, elastic })
    }
}
