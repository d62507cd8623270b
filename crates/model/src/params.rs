//! The trailer's physical description, in SI units.
//!
//! Frames: the *trailer frame* is fixed to the deck. Its origin is on the deck below the
//! spine at station 0 (the trestle in the paper's layout); x runs along the spine towards
//! the suspension, y to the trailer's left, z up from the deck. With `placement.yaw = 0`
//! the trailer frame is parallel to ship axes (x forward, y port).

use serde::{Deserialize, Serialize};

/// Which chassis model to integrate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Chassis {
    /// The paper's lumped masses on a spine of finite bending and axial stiffness: the
    /// rigid chassis's coordinates plus the spine's elastic modes up to `Spine::mode_cutoff`
    /// (with an infinite cutoff, the nodal model: x, y, z, roll and pitch per section).
    Flexible,
    /// The stiff limit: one chassis body in x, y, z, pitch and yaw, plus a roll per section.
    Rigid,
}

/// How the flexible chassis describes its spine.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpineCoordinates {
    /// The rigid chassis's coordinates plus the spine's elastic modes up to
    /// `Spine::mode_cutoff`, integrated by ETDRK4 with each mode's own stiffness taken exactly.
    #[default]
    Modal,
    /// The paper's 30 coordinates, x, y, z, roll and pitch per section, integrated by classical
    /// RK4: its stiff spine needs a small step. The reference the modal chassis is checked on.
    Nodal,
}

/// Left or right side of the trailer (port or starboard with `yaw = 0`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Side {
    /// +y, port with the trailer frame parallel to ship axes.
    Port,
    /// −y, starboard.
    Starboard,
}

impl Side {
    /// +1 for port, −1 for starboard.
    pub fn sign(self) -> f64 {
        match self {
            Side::Port => 1.0,
            Side::Starboard => -1.0,
        }
    }
    /// Both sides, port first.
    pub const BOTH: [Side; 2] = [Side::Port, Side::Starboard];
    /// "port" or "starboard".
    pub fn name(self) -> &'static str {
        match self {
            Side::Port => "port",
            Side::Starboard => "starboard",
        }
    }
}

/// One lumped mass: a rigid slice of the trailer at a station along the spine.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Section {
    /// Name used in messages and outputs.
    pub name: String,
    /// Station along the spine from the trailer origin, m.
    pub station: f64,
    /// Mass, kg.
    pub mass: f64,
    /// Roll moment of inertia about the section's centre of mass, kg·m².
    pub roll_inertia: f64,
    /// Pitch moment of inertia about the section's centre of mass, kg·m².
    pub pitch_inertia: f64,
}

/// What a support stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SupportKind {
    /// The trestle under the front of an unhitched semi-trailer (eqs 5–7).
    Trestle,
    /// The suspension over the wheels, with tyre–deck friction (eqs 8–10).
    Suspension,
}

/// A pair of deck supports (left and right) under one section: compression-only vertical
/// springs with dampers, and tangential stick springs limited by Coulomb friction.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Support {
    /// Name used in messages and outputs.
    pub name: String,
    /// Trestle or suspension.
    pub kind: SupportKind,
    /// Index of the section it carries.
    pub section: usize,
    /// Half the distance between the left and right contact points (B_T, B_S), m.
    pub half_width: f64,
    /// Height of the spine above the contact points (Z_TS, Z_SS), m.
    pub below_spine: f64,
    /// Vertical stiffness per side (K_T1, K_S), N/m.
    pub stiffness: f64,
    /// Vertical damping per side (λ), N·s/m.
    pub damping: f64,
    /// Tangential (x and y) stiffness per side while sticking, N/m. For the trestle this is
    /// the paper's K_T2 in x.
    pub tangential_stiffness: f64,
    /// Tangential damping per side while sticking, N·s/m.
    pub tangential_damping: f64,
    /// Coulomb friction coefficient (μ_T, μ_S); 0 turns friction and the tangential spring off.
    pub friction: f64,
}

/// One lashing: a tension-only element from a spar end on the trailer to a deck point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Lashing {
    /// Identifier used in messages and outputs, e.g. "L1".
    pub id: String,
    /// Index of the section whose spar it is attached to.
    pub section: usize,
    /// Side of the trailer.
    pub side: Side,
    /// Lateral distance of the spar end from the spine (B_L, B_R), m.
    pub spar_half_width: f64,
    /// Depth of the spar end below the spine (Z_L, Z_R), m.
    pub spar_below_spine: f64,
    /// Deck point in the trailer frame, m.
    pub deck_point: [f64; 3],
    /// Its load–elongation law and damping: linear (K_L, the paper's) or tabulated.
    pub law: crate::elements::LashingElement,
    /// Maximum securing load, N.
    pub msl: f64,
    /// Breaking load, N: at this tension the lashing parts, and carries nothing for the rest
    /// of the run. `f64::INFINITY` for a lashing that never parts.
    pub breaking_load: f64,
    /// Tension set after the trailer has settled, N.
    pub pretension: f64,
}

/// The spine joining the sections.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Spine {
    /// Torsional stiffness between adjacent sections (S_K), N·m/rad.
    pub torsional_stiffness: f64,
    /// Vertical bending stiffness EI, N·m² (flexible chassis only).
    pub bending_stiffness: f64,
    /// Lateral (horizontal-plane) bending stiffness EI, N·m² (flexible chassis only).
    pub lateral_bending_stiffness: f64,
    /// Axial stiffness EA, N (flexible chassis only).
    pub axial_stiffness: f64,
    /// Damping ratio of every elastic mode of the spine's bending and axial stiffness (modal
    /// damping), and of the stiffest torsion mode (stiffness-proportional).
    pub damping_ratio: f64,
    /// How the flexible chassis describes the spine.
    pub coordinates: SpineCoordinates,
    /// The modal flexible chassis keeps the spine's elastic modes up to this natural frequency,
    /// rad/s, and holds the stiffer ones rigid; infinite keeps them all.
    pub mode_cutoff: f64,
}

/// Where the trailer stands on the ship.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Placement {
    /// The trailer-frame origin in ship axes, relative to the ship's motion reference point, m.
    pub origin_in_ship: [f64; 3],
    /// Rotation of the trailer frame about the deck normal from ship axes, rad.
    pub yaw: f64,
}

/// Everything the model needs to know about the trailer and its securing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrailerParams {
    /// Flexible (modal or nodal, `Spine::coordinates`) or rigid chassis.
    pub chassis: Chassis,
    /// Height of the spine above the deck (Z_T), m.
    pub spine_height: f64,
    /// Height of the lumped masses above the spine (Z_G), m.
    pub cg_above_spine: f64,
    /// The lumped masses, by increasing station.
    pub sections: Vec<Section>,
    /// The spine.
    pub spine: Spine,
    /// The trestle and suspension.
    pub supports: Vec<Support>,
    /// The lashings.
    pub lashings: Vec<Lashing>,
    /// Position on the ship.
    pub placement: Placement,
    /// Gravitational acceleration, m/s².
    pub gravity: f64,
    /// A displacement (m) or rotation (rad) beyond which the run is stopped as a runaway.
    pub runaway_displacement: f64,
    /// Which of the ship's six motions (surge, sway, heave, roll, pitch, yaw, in that order)
    /// drive the trailer. A motion that does not drive it is taken as zero, with its rate and
    /// acceleration, where the ship's motion enters the model; the recorded ship motion is
    /// the ship's whole motion all the same.
    #[serde(default = "all_six")]
    pub drive: [bool; 6],
}

fn all_six() -> [bool; 6] {
    [true; 6]
}

impl TrailerParams {
    /// The name of support side `c` (support `c / 2`, port for even `c`): `trestle port`.
    pub fn contact_name(&self, c: usize) -> String {
        let support = self.supports.get(c / 2).map_or("?", |s| s.name.as_str());
        format!("{support} {}", crate::Outputs::contact_side(c).name())
    }
    /// Total mass, kg.
    pub fn total_mass(&self) -> f64 {
        self.sections.iter().map(|s| s.mass).sum()
    }
    /// Station of the centre of mass, m.
    pub fn cg_station(&self) -> f64 {
        self.sections.iter().map(|s| s.mass * s.station).sum::<f64>() / self.total_mass()
    }
}
