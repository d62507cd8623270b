//! Building a model: the geometry resolved from the parameters, the chassis's mass and spine
//! matrices, the trailer settled on a level still deck, and the lashings set up on the
//! settled geometry. It uses the model's evaluation (`model.rs`) and the static solver
//! (`equilibrium.rs`); neither of those uses it, so the three modules form no circle.

use lashsim_seakeeping::ShipMotion;
use nalgebra::{DMatrix, Rotation3, Vector3};

use crate::elements::{SpineCoupling, SupportContact};
use crate::model::*;
use crate::params::{Chassis, Side, TrailerParams};
use crate::{ModelError, State};

impl TrailerModel {
    /// Resolve the geometry, build the chassis model, settle the trailer on a level still
    /// deck and set the lashings up on the settled geometry with their pretension.
    pub fn new(params: TrailerParams) -> Result<Self, ModelError> {
        crate::validate::check(&params)?;
        let n_sec = params.sections.len();
        let ndof = match params.chassis {
            Chassis::Flexible => SECTION_DOF * n_sec,
            Chassis::Rigid => 5 + n_sec,
        };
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
        let sec_mass: Vec<f64> =
            params.sections.iter().flat_map(|s| [s.mass, s.mass, s.mass, s.roll_inertia, s.pitch_inertia]).collect();
        let trailer_from_ship = Rotation3::from_axis_angle(&Vector3::z_axis(), -params.placement.yaw);
        let origin_in_trailer = trailer_from_ship * Vector3::from(params.placement.origin_in_ship);
        let mut model = Self {
            x_ref: params.cg_station(),
            n_sec,
            ndof,
            cg_nominal,
            lashings,
            contacts,
            sec_mass,
            rigid_mass_inv: Vec::new(),
            yaw_map: Vec::new(),
            spine: Vec::new(),
            trailer_from_ship,
            origin_in_trailer,
            equilibrium: State { t: 0.0, q: vec![0.0; ndof], v: vec![0.0; ndof], anchors: Vec::new() },
            params,
        };
        model.equilibrium.anchors = vec![[0.0; 2]; model.contacts.len()];
        model.yaw_map = model.build_yaw_map();
        model.build_mass_and_spine()?;
        model.set_up_lashings()?;
        Ok(model)
    }

    fn build_yaw_map(&self) -> Vec<Vec<(usize, f64)>> {
        match self.params.chassis {
            Chassis::Rigid => vec![vec![(4, 1.0)]; self.n_sec],
            Chassis::Flexible => {
                let x: Vec<f64> = self.params.sections.iter().map(|s| s.station).collect();
                let zg = self.params.cg_above_spine;
                let n = self.n_sec;
                // Slope of the spine's lateral line at each node, node y = y + zg·θ: the
                // derivative of the parabola through the node and its neighbours, one-sided
                // at the ends. Each set of weights sums to 0 and is exact for a straight line.
                (0..n)
                    .map(|j| {
                        let w: Vec<(usize, f64)> = if j == 0 || j == n - 1 {
                            let (a, b) = if j == 0 { (0, 1) } else { (n - 2, n - 1) };
                            let d = x[b] - x[a];
                            vec![(a, -1.0 / d), (b, 1.0 / d)]
                        } else {
                            let (h1, h2) = (x[j] - x[j - 1], x[j + 1] - x[j]);
                            vec![
                                (j - 1, -h2 / (h1 * (h1 + h2))),
                                (j, (h2 - h1) / (h1 * h2)),
                                (j + 1, h1 / (h2 * (h1 + h2))),
                            ]
                        };
                        w.into_iter()
                            .flat_map(|(k, c)| [(SECTION_DOF * k + 1, c), (SECTION_DOF * k + 3, c * zg)])
                            .collect()
                    })
                    .collect()
            }
        }
    }

    fn build_mass_and_spine(&mut self) -> Result<(), ModelError> {
        let n = SECTION_DOF * self.n_sec;
        let zg = self.params.cg_above_spine;
        let sp = &self.params.spine;
        let mut k = DMatrix::<f64>::zeros(n, n);
        let idx = |j: usize, d: usize| SECTION_DOF * j + d;
        let add_outer = |k: &mut DMatrix<f64>, g: &[(usize, f64)], stiff: f64| {
            for &(a, ga) in g {
                for &(b, gb) in g {
                    k[(a, b)] += stiff * ga * gb;
                }
            }
        };
        for j in 0..self.n_sec.saturating_sub(1) {
            // Torsion S_K between adjacent sections (eqs 40, 44, 48).
            add_outer(&mut k, &[(idx(j, 3), 1.0), (idx(j + 1, 3), -1.0)], sp.torsional_stiffness);
        }
        // Torsion and bending are damped separately, each in proportion to its own stiffness,
        // so that torsion is damped alike in the flexible and the rigid chassis.
        let k_torsion = k.clone();
        if self.params.chassis == Chassis::Flexible {
            let x: Vec<f64> = self.params.sections.iter().map(|s| s.station).collect();
            for j in 0..self.n_sec - 1 {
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
            // Lateral bending: sections have no yaw coordinate, so a three-node curvature
            // spring on the spine nodes' y = y + zg·θ, stiff as a simply supported beam over
            // the two spans, holds the nodes on a straight line.
            for j in 1..self.n_sec - 1 {
                let (la, lb) = (x[j] - x[j - 1], x[j + 1] - x[j]);
                let span = la + lb;
                let (wa, wb) = (lb / span, la / span);
                let stiff = 48.0 * sp.bending_stiffness / span.powi(3);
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
        }
        // Spine damping: β·K, with β set so that the stiffest mode of the part has the given
        // damping ratio.
        let t = self.transform();
        let m = self.mass_matrix();
        let to_gen = |k: &DMatrix<f64>| t.transpose() * k * &t;
        let (kt, kb) = (to_gen(&k_torsion), to_gen(&(&k - &k_torsion)));
        let beta = |k: &DMatrix<f64>| match max_frequency(&m, k) {
            Some(w) if w > 0.0 => 2.0 * sp.damping_ratio / w,
            _ => 0.0,
        };
        // The torsion's β from the chain of section rolls about the spine (inertia I + m·Z_G²),
        // the same for both chassis models.
        let ns = self.n_sec;
        let m_roll = DMatrix::from_fn(ns, ns, |a, b| {
            if a == b { self.params.sections[a].roll_inertia + self.params.sections[a].mass * zg * zg } else { 0.0 }
        });
        let k_roll = DMatrix::from_fn(ns, ns, |a, b| k_torsion[(SECTION_DOF * a + 3, SECTION_DOF * b + 3)]);
        let beta_t = match max_frequency(&m_roll, &k_roll) {
            Some(w) if w > 0.0 => 2.0 * sp.damping_ratio / w,
            _ => 0.0,
        };
        let beta_b = beta(&(&kt + &kb));
        let scale = (&kt + &kb).amax();
        let nd = self.ndof;
        self.spine = (0..nd)
            .flat_map(|r| (0..nd).map(move |c| (r, c)))
            .filter_map(|(r, c)| {
                let (vt, vb) = (kt[(r, c)], kb[(r, c)]);
                (vt.abs() + vb.abs() > 1e-13 * scale).then_some(SpineCoupling {
                    row: r,
                    col: c,
                    stiffness: vt + vb,
                    damping: beta_t * vt + beta_b * vb,
                })
            })
            .collect();
        if self.params.chassis == Chassis::Rigid {
            let inv = m.clone().cholesky().ok_or(ModelError::SingularMass)?.inverse();
            self.rigid_mass_inv = inv.transpose().as_slice().to_vec();
        }
        Ok(())
    }

    /// Settle on a level still deck with each lashing pulling its pretension, then set each
    /// lashing's rest length so that the spring gives exactly that tension there.
    fn set_up_lashings(&mut self) -> Result<(), ModelError> {
        let still = self.frame_load_of(&ShipMotion::still(0.0));
        // Start with every support compressed, so that Newton sees the loaded stiffness.
        let k_total: f64 = self.contacts.iter().map(|c| c.element.stiffness).sum();
        let mut q = vec![0.0; self.ndof];
        let drop = -self.params.total_mass() * self.params.gravity / k_total;
        match self.params.chassis {
            Chassis::Rigid => q[2] = drop,
            Chassis::Flexible => (0..self.n_sec).for_each(|j| q[SECTION_DOF * j + 2] = drop),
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
