//! Where the trailer's parts are, for pictures: the 3D scene of a recording and of the live
//! view. Positions come from the same section kinematics as the forces, so that a lashing
//! drawn in the scene runs exactly where the model measures its length.

use nalgebra::Vector3;

use crate::TrailerModel;
use crate::model::{SEC, SectionRotation, Workspace};

/// One section's pose in the trailer frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SectionPose {
    /// Its centre of mass, m.
    pub cg: [f64; 3],
    /// Its roll θ, pitch α and yaw ψ, rad: the rotation `Rz(ψ)·Ry(α)·Rx(θ)` from trailer axes.
    pub angles: [f64; 3],
}

/// The trailer's parts at one state, in the trailer frame (m).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Geometry {
    /// Per section, in scenario order.
    pub sections: Vec<SectionPose>,
    /// Per lashing, in scenario order: its deck point, then its spar end.
    pub lashings: Vec<[[f64; 3]; 2]>,
    /// Per support side (support `i`: `2i` port, `2i + 1` starboard): the contact point on the
    /// trailer, then its point on the deck at rest.
    pub contacts: Vec<[[f64; 3]; 2]>,
}

impl TrailerModel {
    /// The trailer's parts at generalised coordinates `q`, into `g` (resized to the model).
    pub fn geometry(&self, q: &[f64], ws: &mut Workspace, g: &mut Geometry) {
        self.expand(q, &mut ws.sec_q);
        ws.sec_v.fill(0.0);
        g.sections.clear();
        for j in 0..self.n_sections() {
            let s = &ws.sec_q[SEC * j..SEC * (j + 1)];
            let cg = self.cg_nominal(j) + Vector3::new(s[0], s[1], s[2]);
            g.sections.push(SectionPose { cg: cg.into(), angles: [s[3], s[4], s[5]] });
        }
        g.lashings.clear();
        for l in &self.lashings {
            let (p, _) = self.point_motion(ws, l.section, &l.body);
            g.lashings.push([l.deck.into(), p.into()]);
        }
        g.contacts.clear();
        for c in &self.contacts {
            let (p, _) = self.point_motion(ws, c.section, &c.body);
            g.contacts.push([p.into(), c.nominal.into()]);
        }
    }
}

/// The rotation `Rz(ψ)·Ry(α)·Rx(θ)` of a [`SectionPose`] applied to `b`.
pub fn rotate(angles: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    SectionRotation::new(angles[0], angles[1], angles[2]).apply(&Vector3::from(b)).into()
}
