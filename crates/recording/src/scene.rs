//! The 3D scene of a run, in the channels Foxglove renders natively: `foxglove.FrameTransforms`
//! for the frames and `foxglove.SceneUpdate` for the deck, the trailer and its lashings, built
//! from a step's messages and encoded with the Foxglove SDK's generated protobuf schemas. The
//! recordings (`output.scene`) and the live view (`lashsim foxglove`) draw it with this one
//! builder.
//!
//! # Frames
//! - `world`: earth axes moving with the ship's mean speed (x forward, y to port, z up), the
//!   origin at the ship's motion reference point at rest;
//! - `ship`: the ship, at its motion reference point: translated by surge, sway and heave and
//!   rotated by `Rz(yaw)·Ry(pitch)·Rx(roll)` (ship axes of [`ShipMotionMsg`]);
//! - `deck`: the trailer frame fixed to the deck (the model's frame: its origin on the deck
//!   below the spine at station 0, x along the spine, z up), placed by the scenario;
//! - `trailer/<section>`: each section's centre of mass, rotated by its roll, pitch and yaw.
//!
//! # Legend
//! Each lashing is a line from its deck point to its spar end, coloured by its utilisation
//! `u = T / MSL` ([`utilisation_colour`]): green at 0, yellow at 0.5, red at 1 (the MSL),
//! magenta above it; grey while slack. A parted lashing shows as two grey stubs at its ends,
//! labelled `parted`. Each is labelled with its id, tension (kN) and utilisation (%). A support
//! side is a column from the deck to its contact point, blue while it bears, red and labelled
//! `lifted off` while its reaction is zero. The boxes show where each section's mass is
//! centred (the scenario gives no outline of the trailer): their length is the section's
//! share of the spine, their height twice the centre of mass's height above the spine.

use foxglove::schemas::{
    Color, CubePrimitive, FrameTransform, FrameTransforms, LinePrimitive, Point3, Pose, Quaternion, SceneEntity,
    SceneUpdate, TextPrimitive, Timestamp, Vector3,
};
use lashsim_messages::{LashingsMsg, ShipMotionMsg, SupportsMsg, TrailerEventMsg, TrailerStateMsg};
use lashsim_model::geometry::Geometry;
use lashsim_model::{TrailerModel, Workspace};

/// The scene's topics, under the run (`lashsim/<run>/scene/transforms`).
pub const TRANSFORMS_TOPIC: &str = "scene/transforms";
/// The scene's entities' topic, under the run.
pub const ENTITIES_TOPIC: &str = "scene/entities";

/// The root frame.
pub const WORLD: &str = "world";
/// The ship's frame.
pub const SHIP: &str = "ship";
/// The deck's (the trailer frame's).
pub const DECK: &str = "deck";

/// How often a recording's scene is drawn, and of which trailer.
#[derive(Clone, Debug)]
pub struct SceneSpec {
    /// The run's trailer model (its geometry and kinematics).
    pub model: TrailerModel,
    /// A scene every this many steps (and at each step with an event).
    pub every: u64,
}

impl SceneSpec {
    /// A scene at `rate_hz` of a run with exchange step `step_s` that records every
    /// `decimation`-th step: every `n` steps, `n` the multiple of `decimation` nearest to
    /// `1 / (rate_hz · step_s)` and at least `decimation`, so that each scene falls on a
    /// recorded step.
    pub fn new(model: &TrailerModel, step_s: f64, rate_hz: f64, decimation: u64) -> Self {
        let d = decimation.max(1);
        let steps = 1.0 / (rate_hz * step_s);
        let every = ((steps / d as f64).round().max(1.0) as u64).saturating_mul(d);
        Self { model: model.clone(), every }
    }
}

/// The colour of a lashing at utilisation `u` (the legend in the module documentation):
/// green → yellow → red from 0 to 1, linear in each half; magenta above 1.
pub fn utilisation_colour(u: f64) -> Color {
    let (green, yellow, red) = ([0.1, 0.75, 0.2], [1.0, 0.85, 0.0], [0.9, 0.1, 0.1]);
    let mix = |a: [f64; 3], b: [f64; 3], s: f64| [0, 1, 2].map(|i| a[i] + (b[i] - a[i]) * s);
    let c = if u.is_nan() || u > 1.0 {
        [0.85, 0.0, 0.85]
    } else if u <= 0.5 {
        mix(green, yellow, (u / 0.5).max(0.0))
    } else {
        mix(yellow, red, (u - 0.5) / 0.5)
    };
    Color { r: c[0], g: c[1], b: c[2], a: 1.0 }
}

const SLACK: Color = Color { r: 0.6, g: 0.6, b: 0.6, a: 1.0 };
const BEARING: Color = Color { r: 0.25, g: 0.45, b: 0.8, a: 1.0 };
const LIFTED: Color = Color { r: 0.9, g: 0.1, b: 0.1, a: 1.0 };
const BODY: Color = Color { r: 0.85, g: 0.55, b: 0.2, a: 0.55 };
const DECK_COLOUR: Color = Color { r: 0.5, g: 0.52, b: 0.55, a: 1.0 };
const LABEL: Color = Color { r: 1.0, g: 1.0, b: 1.0, a: 1.0 };

/// Builds a run's scene from its messages, step by step.
#[derive(Debug)]
pub struct Scene {
    model: TrailerModel,
    ws: Workspace,
    geometry: Geometry,
    parted: Vec<bool>,
    /// Per section: its box's length along the spine, m.
    lengths: Vec<f64>,
    /// The boxes' width and height, m.
    width: f64,
    height: f64,
    /// The deck patch: its centre and size in the deck frame, m.
    deck: ([f64; 3], [f64; 3]),
    names: Vec<String>,
    ids: Vec<String>,
    contacts: Vec<String>,
}

fn point(p: [f64; 3]) -> Point3 {
    Point3 { x: p[0], y: p[1], z: p[2] }
}
fn vector(p: [f64; 3]) -> Vector3 {
    Vector3 { x: p[0], y: p[1], z: p[2] }
}
/// The quaternion of `Rz(ψ)·Ry(α)·Rx(θ)`.
fn quaternion([roll, pitch, yaw]: [f64; 3]) -> Quaternion {
    let q = nalgebra::UnitQuaternion::from_euler_angles(roll, pitch, yaw);
    Quaternion { x: q.i, y: q.j, z: q.k, w: q.w }
}
fn pose(at: [f64; 3], angles: [f64; 3]) -> Option<Pose> {
    Some(Pose { position: Some(vector(at)), orientation: Some(quaternion(angles)) })
}
/// A simulated time as a timestamp (the time from the start of the run).
pub fn timestamp(t: f64) -> Timestamp {
    let ns = crate::log_time(t).min(u32::MAX as u64 * 1_000_000_000);
    Timestamp::new((ns / 1_000_000_000) as u32, (ns % 1_000_000_000) as u32)
}

impl Scene {
    /// The scene of a trailer model, all lashings intact.
    pub fn new(model: &TrailerModel) -> Self {
        let p = model.params();
        let stations: Vec<f64> = p.sections.iter().map(|s| s.station).collect();
        let n = stations.len();
        // Each section's share of the spine: halfway to its neighbours, the ends as far out as
        // their neighbour's half-gap.
        let lengths = (0..n)
            .map(|j| {
                let before = if j > 0 { stations[j] - stations[j - 1] } else { f64::NAN };
                let after = if j + 1 < n { stations[j + 1] - stations[j] } else { f64::NAN };
                match (before.is_nan(), after.is_nan()) {
                    (true, true) => 1.0,
                    (true, false) => after,
                    (false, true) => before,
                    (false, false) => 0.5 * (before + after),
                }
            })
            .collect();
        let half = p
            .lashings
            .iter()
            .map(|l| l.spar_half_width)
            .chain(p.supports.iter().map(|s| s.half_width))
            .fold(0.5, f64::max);
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        let mut take = |x: f64, y: f64| {
            lo = [lo[0].min(x), lo[1].min(y)];
            hi = [hi[0].max(x), hi[1].max(y)];
        };
        for s in &stations {
            take(*s, half);
            take(*s, -half);
        }
        for l in &p.lashings {
            take(l.deck_point[0], l.deck_point[1]);
        }
        let margin = 2.0;
        let deck = (
            [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), -0.05],
            [hi[0] - lo[0] + 2.0 * margin, hi[1] - lo[1] + 2.0 * margin, 0.1],
        );
        let contacts = (0..model.n_contacts()).map(|c| p.contact_name(c)).collect();
        Self {
            ws: model.workspace(),
            geometry: Geometry::default(),
            parted: vec![false; p.lashings.len()],
            lengths,
            width: 2.0 * half,
            height: (2.0 * p.cg_above_spine).max(0.2),
            deck,
            names: p.sections.iter().map(|s| format!("trailer/{}", s.name)).collect(),
            ids: p.lashings.iter().map(|l| l.id.clone()).collect(),
            contacts,
            model: model.clone(),
        }
    }

    /// The number of coordinates of its model.
    pub fn ndof(&self) -> usize {
        self.model.ndof()
    }

    /// Take in a step's events: a lashing that parted shows as parted from then on.
    pub fn note_event(&mut self, e: &TrailerEventMsg) {
        if e.kind() == Some(lashsim_model::EventKind::LashingParted)
            && let Some(p) = self.parted.get_mut(e.index as usize)
        {
            *p = true;
        }
    }

    /// The frames at a step: the ship in the world, the deck on the ship, each section on the
    /// deck. `None` for a state of another model (its coordinates do not match this one's).
    pub fn transforms(&mut self, ship: &ShipMotionMsg, state: &TrailerStateMsg) -> Option<FrameTransforms> {
        let q = state.q.get(..state.n_dof as usize).filter(|q| q.len() == self.model.ndof())?;
        let stamp = Some(timestamp(ship.t));
        let tf = |parent: &str, child: &str, at: [f64; 3], angles: [f64; 3]| FrameTransform {
            timestamp: stamp,
            parent_frame_id: parent.into(),
            child_frame_id: child.into(),
            translation: Some(vector(at)),
            rotation: Some(quaternion(angles)),
        };
        let d = ship.disp;
        let placement = &self.model.params().placement;
        let mut transforms = vec![
            tf(WORLD, SHIP, [d[0], d[1], d[2]], [d[3], d[4], d[5]]),
            tf(SHIP, DECK, placement.origin_in_ship, [0.0, 0.0, placement.yaw]),
        ];
        self.model.geometry(q, &mut self.ws, &mut self.geometry);
        for (name, s) in self.names.iter().zip(&self.geometry.sections) {
            transforms.push(tf(DECK, name, s.cg, s.angles));
        }
        Some(FrameTransforms { transforms })
    }

    /// The entities at a step: the deck, the sections, the supports and the lashings, as
    /// [`Scene::transforms`] of the same step placed them (call that first).
    pub fn entities(&mut self, lashings: &LashingsMsg, supports: &SupportsMsg) -> SceneUpdate {
        let stamp = Some(timestamp(lashings.t));
        let entity = |frame: &str, id: String| SceneEntity {
            timestamp: stamp,
            frame_id: frame.into(),
            id,
            frame_locked: true,
            ..SceneEntity::default()
        };
        let label = |at: [f64; 3], text: String| TextPrimitive {
            pose: pose(at, [0.0; 3]),
            billboard: true,
            font_size: 14.0,
            scale_invariant: true,
            color: Some(LABEL),
            text,
        };
        let mut entities = Vec::with_capacity(2 + self.names.len() + self.ids.len() + self.contacts.len());
        let mut deck = entity(DECK, "deck".into());
        deck.cubes.push(CubePrimitive {
            pose: pose(self.deck.0, [0.0; 3]),
            size: Some(vector(self.deck.1)),
            color: Some(DECK_COLOUR),
        });
        entities.push(deck);
        for (j, name) in self.names.iter().enumerate() {
            let mut e = entity(name, name.clone());
            e.cubes.push(CubePrimitive {
                pose: pose([0.0; 3], [0.0; 3]),
                size: Some(vector([self.lengths[j], self.width, self.height])),
                color: Some(BODY),
            });
            entities.push(e);
        }
        let g = &self.geometry;
        for (c, name) in self.contacts.iter().enumerate() {
            let s = supports.used().get(c / 2);
            let normal = s.map_or(0.0, |s| if c % 2 == 0 { s.port_normal } else { s.starboard_normal });
            let [at, _] = g.contacts[c];
            let mut e = entity(DECK, format!("support/{name}"));
            let h = at[2].max(0.05);
            e.cubes.push(CubePrimitive {
                pose: pose([at[0], at[1], 0.5 * h], [0.0; 3]),
                size: Some(vector([0.25, 0.25, h])),
                color: Some(if normal > 0.0 { BEARING } else { LIFTED }),
            });
            if normal <= 0.0 {
                e.texts.push(label([at[0], at[1], h + 0.3], format!("{name} lifted off")));
            }
            entities.push(e);
        }
        for (i, id) in self.ids.iter().enumerate() {
            let [deck_point, spar] = g.lashings[i];
            let l = lashings.used().get(i).copied().unwrap_or(lashsim_messages::Wire::ZERO);
            let mid = [0, 1, 2].map(|k| 0.5 * (deck_point[k] + spar[k]));
            let mut e = entity(DECK, format!("lashing/{id}"));
            let (points, colour, text) = if self.parted[i] {
                let along = |a: [f64; 3], b: [f64; 3]| [0, 1, 2].map(|k| a[k] + 0.25 * (b[k] - a[k]));
                let stubs = vec![deck_point, along(deck_point, spar), spar, along(spar, deck_point)];
                (stubs, SLACK, format!("{id} parted"))
            } else if l.slack != 0 {
                (vec![deck_point, spar], SLACK, format!("{id} slack"))
            } else {
                let text = format!("{id} {:.1} kN ({:.0} %)", l.tension / 1e3, 100.0 * l.utilisation);
                (vec![deck_point, spar], utilisation_colour(l.utilisation), text)
            };
            e.lines.push(LinePrimitive {
                r#type: foxglove::schemas::line_primitive::Type::LineList as i32,
                pose: pose([0.0; 3], [0.0; 3]),
                thickness: 0.04,
                scale_invariant: false,
                points: points.into_iter().map(point).collect(),
                color: Some(colour),
                ..LinePrimitive::default()
            });
            e.texts.push(label(mid, text));
            entities.push(e);
        }
        SceneUpdate { deletions: Vec::new(), entities }
    }
}

/// The protobuf schema of a Foxglove message: its name and the encoded `FileDescriptorSet`.
pub fn schema<T: foxglove::Encode>() -> (String, Vec<u8>) {
    let s = T::get_schema().expect("the SDK's schemas describe themselves");
    (s.name, s.data.into_owned())
}

/// Encode a Foxglove message as protobuf into `buf` (cleared first).
pub fn encode<T: foxglove::Encode>(m: &T, buf: &mut Vec<u8>) {
    buf.clear();
    m.encode(buf).expect("a Vec grows to any message");
}
