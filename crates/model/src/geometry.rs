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
        // Each section's pose, and its rotation once: a point on it is `cg + R·body`, as
        // `point_motion` places it for the forces.
        g.sections.clear();
        let mut rotations = Vec::with_capacity(self.n_sections());
        for j in 0..self.n_sections() {
            let s = &ws.sec_q[SEC * j..SEC * (j + 1)];
            let cg = self.cg_nominal(j) + Vector3::new(s[0], s[1], s[2]);
            g.sections.push(SectionPose { cg: cg.into(), angles: [s[3], s[4], s[5]] });
            rotations.push(SectionRotation::new(s[3], s[4], s[5]));
        }
        let at = |section: usize, body: &Vector3<f64>| -> [f64; 3] {
            (Vector3::from(g.sections[section].cg) + rotations[section].apply(body)).into()
        };
        g.lashings.clear();
        g.lashings.extend(self.lashings.iter().map(|l| [l.deck.into(), at(l.section, &l.body)]));
        g.contacts.clear();
        g.contacts.extend(self.contacts.iter().map(|c| [at(c.section, &c.body), c.nominal.into()]));
    }
}
