//! What the model reports each exchanged step.

use nalgebra::Vector3;

use crate::TrailerModel;
use crate::params::Side;

/// One lashing's state at the end of a step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LashingOutput {
    /// Tension, N (never negative).
    pub tension: f64,
    /// Force of the lashing on the trailer in deck (ship) axes, N.
    pub force: [f64; 3],
    /// Length, m.
    pub length: f64,
    /// Elongation `L − L₀`, m (negative while slack).
    pub elongation: f64,
    /// Whether the lashing is slack (carries no load).
    pub slack: bool,
    /// Whether it has parted (it is then slack too, for the rest of the run).
    pub parted: bool,
    /// Tension divided by the maximum securing load.
    pub utilisation: f64,
}

/// One side of a support at the end of a step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactOutput {
    /// Vertical reaction on the trailer, N (deck-normal, never negative).
    pub normal: f64,
    /// Friction (tangential) force on the trailer in deck axes (x, y), N.
    pub friction: [f64; 2],
}

/// Total force and moment that one restraint exerts on the trailer, in deck axes.
/// Moments are about the trailer's nominal centre of mass.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wrench {
    /// Force, N.
    pub force: [f64; 3],
    /// Moment, N·m.
    pub moment: [f64; 3],
}

impl Wrench {
    fn add(&mut self, f: Vector3<f64>, m: Vector3<f64>) {
        for i in 0..3 {
            self.force[i] += f[i];
            self.moment[i] += m[i];
        }
    }
}

/// Everything the model reports for one step. Reused across steps without allocating.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Outputs {
    /// Simulated time, s.
    pub t: f64,
    /// Per lashing, in scenario order.
    pub lashings: Vec<LashingOutput>,
    /// Per support side: support `i` has contacts `2i` (port) and `2i + 1` (starboard).
    pub contacts: Vec<ContactOutput>,
    /// Per lashing, the wrench it exerts.
    pub lashing_wrenches: Vec<Wrench>,
    /// Per support (both sides together), the wrench it exerts.
    pub support_wrenches: Vec<Wrench>,
    msl: Vec<f64>,
    deck_from_trailer: nalgebra::Rotation3<f64>,
    moment_centre: Vector3<f64>,
}

impl Outputs {
    /// Outputs sized for a model.
    pub fn new(model: &TrailerModel) -> Self {
        let mut o = Self::default();
        o.reset(model);
        o
    }

    pub(crate) fn reset(&mut self, model: &TrailerModel) {
        let p = model.params();
        self.lashings.clear();
        self.lashings.resize(p.lashings.len(), LashingOutput::default());
        self.lashing_wrenches.clear();
        self.lashing_wrenches.resize(p.lashings.len(), Wrench::default());
        self.contacts.clear();
        self.contacts.resize(model.n_contacts(), ContactOutput::default());
        self.support_wrenches.clear();
        self.support_wrenches.resize(p.supports.len(), Wrench::default());
        self.msl.clear();
        self.msl.extend(p.lashings.iter().map(|l| l.msl));
        self.deck_from_trailer = model.trailer_from_ship().inverse();
        self.moment_centre = Vector3::new(p.cg_station(), 0.0, p.spine_height + p.cg_above_spine);
    }

    #[allow(clippy::too_many_arguments)]
    pub(crate) fn set_lashing(
        &mut self,
        i: usize,
        tension: f64,
        force: Vector3<f64>,
        length: f64,
        elongation: f64,
        r: Vector3<f64>,
        cg: Vector3<f64>,
    ) {
        let f = self.deck_from_trailer * force;
        let m = self.deck_from_trailer * (cg + r - self.moment_centre).cross(&force);
        self.lashings[i] = LashingOutput {
            tension,
            force: f.into(),
            length,
            elongation,
            slack: tension == 0.0,
            parted: false,
            utilisation: tension / self.msl[i],
        };
        self.lashing_wrenches[i] = Wrench::default();
        self.lashing_wrenches[i].add(f, m);
    }

    pub(crate) fn set_parted(&mut self, i: usize) {
        self.lashings[i] = LashingOutput { slack: true, parted: true, ..LashingOutput::default() };
        self.lashing_wrenches[i] = Wrench::default();
    }

    pub(crate) fn set_contact(&mut self, i: usize, force: Vector3<f64>, r: Vector3<f64>, cg: Vector3<f64>) {
        let f = self.deck_from_trailer * force;
        let m = self.deck_from_trailer * (cg + r - self.moment_centre).cross(&force);
        self.contacts[i] = ContactOutput { normal: f.z, friction: [f.x, f.y] };
        self.support_wrenches[i / 2].add(f, m);
    }

    /// Side of contact `i`.
    pub fn contact_side(i: usize) -> Side {
        if i.is_multiple_of(2) { Side::Port } else { Side::Starboard }
    }

    /// Vertical reaction of support `i`, both sides, N.
    pub fn support_reaction(&self, i: usize) -> f64 {
        self.contacts[2 * i].normal + self.contacts[2 * i + 1].normal
    }

    /// Sum of every restraint's wrench on the trailer.
    pub fn total_wrench(&self) -> Wrench {
        let mut w = Wrench::default();
        for x in self.lashing_wrenches.iter().chain(&self.support_wrenches) {
            w.add(Vector3::from(x.force), Vector3::from(x.moment));
        }
        w
    }
}
