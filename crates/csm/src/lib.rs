//! The prescriptive Cargo Securing Manual check: IMO CSS Code Annex 13 ("Methods to assess
//! the efficiency of securing arrangements for non-standardized cargo"), as the paper's
//! section 2 and appendix describe it.
//!
//! A [`CargoUnit`] (ship, stowage, cargo, lashings) is checked by one [`Method`]:
//! - [`Method::Advanced`], Annex 13 §7.2, the default;
//! - [`Method::Alternative`], Annex 13 §7.3;
//! - [`Method::Paper`], the simplified convention that reproduces the paper's Tables 2–4.
//!
//! [`check`] returns a [`Report`] that explains every number: the table look-ups and their
//! interpolations, the forces, and for each balance the demand, the friction term, each
//! lashing's contribution, the capacity, the margin and the verdict. It also gives the
//! rule-of-thumb check (Annex 13 §5).
#![warn(missing_docs)]

pub mod factors;
mod input;
pub mod tables;

/// A number for an error message: plain, or in exponent form when it is huge or tiny (a
/// 1e300 typed by mistake is not 300 digits long).
fn short(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e9).contains(&x.abs()) { format!("{x:e}") } else { format!("{x}") }
}

use serde::{Deserialize, Serialize};

pub use factors::Tables;
pub use input::{CargoFile, parse_cargo_unit};
pub use tables::{Interpolation, Level};

/// Gravitational acceleration used by the Code, m/s².
pub const G: f64 = 9.81;
/// Wind pressure on cargo on deck, kN/m² (Annex 13 §7.1, the external forces).
pub const WIND_PRESSURE_KN_M2: f64 = 1.0;
/// Sea-sloshing pressure on cargo on deck, kN/m², over the area up to 2 m above the deck.
pub const SLOSHING_PRESSURE_KN_M2: f64 = 1.0;
/// Height above the deck up to which sloshing acts, m.
pub const SLOSHING_HEIGHT_M: f64 = 2.0;
/// The paper's factor on a_x (Table 4), on both decks.
pub const PAPER_A_X_FACTOR: f64 = 1.24;

/// Which calculation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Annex 13 §7.2: CS = MSL/1.5, f = μ·sin α + cos α.
    Advanced,
    /// Annex 13 §7.3: CS = MSL/1.35, f_y and f_x from α and β, 0.9 on the lashings' tipping moment.
    Alternative,
    /// The paper's simplified use (Tables 2–4).
    Paper,
}

impl Method {
    /// Every method, in the order the CLI lists them.
    pub const ALL: [Method; 3] = [Method::Advanced, Method::Alternative, Method::Paper];

    /// Name as on the command line, in scenario and sweep files and in reports.
    pub fn name(self) -> &'static str {
        self.rules().name
    }

    /// The rules this method applies: [`check`] reads them, and nothing else tells the
    /// methods apart.
    pub const fn rules(self) -> &'static Rules {
        match self {
            Method::Advanced => &ADVANCED,
            Method::Alternative => &ALTERNATIVE,
            Method::Paper => &PAPER,
        }
    }
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Method::ALL
            .into_iter()
            .find(|m| m.name() == s)
            .ok_or_else(|| format!("`{s}` is not a method: use {}", Method::ALL.map(Method::name).join(", ")))
    }
}

/// Where a method's external accelerations come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Accelerations {
    /// The Code's Table 6 basic accelerations with the length–speed factor (Table 7) and
    /// the B/GM factor (Table 8), Annex 13 §7.1.
    Code,
    /// The paper's eq (1): a_y and a_z × the B/GM factor rounded to 0.01, a_x × the paper's
    /// factor [`PAPER_A_X_FACTOR`], no length–speed factor.
    Paper,
}

/// How a method credits a lashing in a sliding balance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SlidingFactor {
    /// Annex 13 §7.2: `f = μ·sin α + cos α` both ways; a lashing steeper than 60° is not
    /// counted.
    Advanced,
    /// Annex 13 §7.3: `f_y = μ·sin α + cos α·cos β`, `f_x = μ·sin α + cos α·sin β`.
    Resolved,
    /// The paper's Tables 2 and 4: `f = (μ·sin α + cos α)·cos β`.
    Paper,
}

/// A method as one value: every rule that [`check`] applies.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rules {
    /// Its name.
    pub name: &'static str,
    /// What it is, in words, for a report's title.
    pub title: &'static str,
    /// Where its accelerations come from.
    pub accelerations: Accelerations,
    /// Whether it adds wind and sea sloshing on a weather-exposed unit (Annex 13 §7.1).
    pub weather: bool,
    /// CS = MSL / this, for a lashing without its own CS.
    pub cs_divisor: f64,
    /// Whether each column is rounded to 0.1 before the total, as the paper's tables add.
    pub round_columns: bool,
    /// How a lashing counts in a sliding balance.
    pub sliding: SlidingFactor,
    /// Whether the tipping lever of a lashing with a securing distance d is
    /// `d·cos α·cos β` (the paper's Table 3) rather than the unit's own lever.
    pub paper_lever: bool,
    /// Factor on the lashings' tipping moment (0.9 in §7.3).
    pub tipping_scale: f64,
    /// Whether a unit built from a scenario takes the lashing angles the paper prints
    /// (`csm.paper_angles_deg`) instead of those of the scenario's geometry.
    pub paper_angles: bool,
    /// The clauses of the transverse sliding, transverse tipping and longitudinal sliding
    /// balances.
    pub clauses: [&'static str; 3],
    /// The largest deviation of a lashing from the transverse direction inside the method's
    /// scope, degrees; `None` if it resolves every angle.
    pub max_horizontal_angle_deg: Option<f64>,
}

/// Annex 13 §7.2, the advanced calculation method.
pub const ADVANCED: Rules = Rules {
    name: "advanced",
    title: "advanced method, IMO CSS Code Annex 13 §7.2",
    accelerations: Accelerations::Code,
    weather: true,
    cs_divisor: 1.5,
    round_columns: false,
    sliding: SlidingFactor::Advanced,
    paper_lever: false,
    tipping_scale: 1.0,
    paper_angles: false,
    clauses: [
        "Annex 13 §7.2 (advanced): F_y ≤ μ·m·g + Σ CS·f",
        "Annex 13 §7.2 (advanced): F_y·a ≤ b·m·g + Σ CS·c",
        "Annex 13 §7.2 (advanced): F_x ≤ μ·(m·g − F_z) + Σ CS·f",
    ],
    max_horizontal_angle_deg: Some(ADVANCED_MAX_HORIZONTAL_ANGLE_DEG),
};

/// Annex 13 §7.3, the alternative method.
pub const ALTERNATIVE: Rules = Rules {
    name: "alternative",
    title: "alternative method, IMO CSS Code Annex 13 §7.3",
    accelerations: Accelerations::Code,
    weather: true,
    cs_divisor: 1.35,
    round_columns: false,
    sliding: SlidingFactor::Resolved,
    paper_lever: false,
    tipping_scale: 0.9,
    paper_angles: false,
    clauses: [
        "Annex 13 §7.3 (alternative): F_y ≤ μ·m·g + Σ CS·f_y",
        "Annex 13 §7.3 (alternative): F_y·a ≤ b·m·g + 0.9·Σ CS·c",
        "Annex 13 §7.3 (alternative): F_x ≤ μ·(m·g − F_z) + Σ CS·f_x",
    ],
    max_horizontal_angle_deg: None,
};

/// The paper's simplified use of the Code (its Tables 2–4).
pub const PAPER: Rules = Rules {
    name: "paper",
    title: "the paper's convention (its Tables 2–4)",
    accelerations: Accelerations::Paper,
    weather: false,
    cs_divisor: 1.5,
    round_columns: true,
    sliding: SlidingFactor::Paper,
    paper_lever: true,
    tipping_scale: 1.0,
    paper_angles: true,
    clauses: ["paper eq (2), Table 2", "paper eq (3), Table 3", "paper eq (4), Table 4"],
    max_horizontal_angle_deg: None,
};

/// Side of the cargo unit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Side {
    /// Port.
    Port,
    /// Starboard.
    Starboard,
}

impl Side {
    /// "port" or "starboard".
    pub fn name(self) -> &'static str {
        match self {
            Side::Port => "port",
            Side::Starboard => "starboard",
        }
    }
}

/// Which way a lashing pulls the cargo along the ship.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Direction {
    /// Its deck point is forward of its cargo point: it holds the cargo against sliding aft.
    Forward,
    /// Its deck point is aft: it holds the cargo against sliding forward.
    Aft,
    /// Purely transverse.
    None,
}

/// The ship's particulars the Code needs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Ship {
    /// Length between perpendiculars, m.
    pub length_m: f64,
    /// Moulded breadth, m.
    pub breadth_m: f64,
    /// Metacentric height, m.
    pub gm_m: f64,
    /// Service speed, kn.
    pub speed_kn: f64,
}

/// Where the cargo is stowed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Stowage {
    /// Stowage level (Table 6's rows).
    pub level: Level,
    /// Longitudinal position of the cargo's centre, fraction of L from the aft perpendicular.
    pub x_over_l: f64,
    /// Whether wind and sea sloshing act (cargo on an open deck).
    pub weather_exposed: bool,
}

/// The cargo unit itself.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Cargo {
    /// Mass, t.
    pub mass_t: f64,
    /// Friction coefficient between cargo and deck.
    pub friction: f64,
    /// Lever arm of tipping a: height of the centre of gravity above the tipping axis, m.
    pub cg_height_m: f64,
    /// Lever arm of stableness b: horizontal distance from the centre of gravity to the
    /// tipping axis, m.
    pub tipping_lever_m: f64,
    /// Exposed areas, m²: wind on the side (acts transversely) and front (longitudinally),
    /// and sloshing on the side and front up to 2 m above the deck.
    pub areas: Areas,
}

/// Areas exposed to wind and sea sloshing, m².
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Areas {
    /// Side area for transverse wind.
    pub wind_side_m2: f64,
    /// Front area for longitudinal wind.
    pub wind_front_m2: f64,
    /// Side area up to 2 m above the deck, for transverse sloshing.
    pub sloshing_side_m2: f64,
    /// Front area up to 2 m above the deck, for longitudinal sloshing.
    pub sloshing_front_m2: f64,
}

impl Areas {
    /// Areas of a box of the given length, breadth and height standing on the deck.
    pub fn of_box(length_m: f64, breadth_m: f64, height_m: f64) -> Self {
        let wet = height_m.min(SLOSHING_HEIGHT_M);
        Self {
            wind_side_m2: length_m * height_m,
            wind_front_m2: breadth_m * height_m,
            sloshing_side_m2: length_m * wet,
            sloshing_front_m2: breadth_m * wet,
        }
    }
}

/// One securing device as the Code sees it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Lashing {
    /// Identifier.
    pub id: String,
    /// The side it pulls the cargo towards: a port lashing holds the cargo against sliding
    /// and tipping to starboard.
    pub side: Side,
    /// Which way it pulls along the ship.
    pub direction: Direction,
    /// Maximum securing load, kN.
    pub msl_kn: f64,
    /// Calculated strength, kN, if given instead of MSL divided by the method's factor.
    pub cs_kn: Option<f64>,
    /// Vertical securing angle α (from the deck), degrees.
    pub vertical_angle_deg: f64,
    /// Horizontal securing angle β, degrees, measured from the ship's transverse axis.
    pub horizontal_angle_deg: f64,
    /// Lever arm c of its force about the tipping axis, m per kN of tension.
    pub tipping_lever_m: f64,
    /// Horizontal distance d of its deck point from the tipping axis, m (the paper's
    /// `c = d·cos α·cos β`); the paper method uses `tipping_lever_m` where absent.
    pub securing_distance_m: Option<f64>,
}

/// Everything a check needs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CargoUnit {
    /// Name for reports.
    pub name: String,
    /// The ship.
    pub ship: Ship,
    /// Where it is stowed.
    pub stowage: Stowage,
    /// The cargo.
    pub cargo: Cargo,
    /// Its lashings.
    pub lashings: Vec<Lashing>,
    /// Allow linear extrapolation beyond Tables 7 and 8.
    pub extrapolate: bool,
    /// How the lashings' sliding factors are taken: the exact formulae (the default) or the
    /// Code's printed table ([`factors`]).
    #[serde(default)]
    pub tables: Tables,
}

/// A refused input or an argument outside a table.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CsmError {
    /// A field is missing, out of range or inconsistent.
    #[error("`{field}`: {reason}")]
    Field {
        /// Dotted path of the field.
        field: String,
        /// Why it was refused.
        reason: String,
    },
    /// An argument outside a table's range, without extrapolation asked for.
    #[error("`{field}`: {} is outside {table}, which covers {} to {}; set `extrapolate = true` to extrapolate linearly", short(*value), range.0, range.1)]
    OutOfTable {
        /// The input field that led there.
        field: String,
        /// The table.
        table: String,
        /// The argument.
        value: f64,
        /// The table's range.
        range: (f64, f64),
    },
}

fn field(field: impl Into<String>, reason: impl Into<String>) -> CsmError {
    CsmError::Field { field: field.into(), reason: reason.into() }
}

/// One lashing's share in a balance.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LashingTerm {
    /// Lashing id.
    pub id: String,
    /// Calculated strength, kN.
    pub cs_kn: f64,
    /// Name of the factor: "f", "f_y", "f_x" (sliding) or "c" (tipping, m).
    pub factor_name: &'static str,
    /// The factor.
    pub factor: f64,
    /// `CS × factor`, kN or kN·m (0 when not counted).
    pub term: f64,
    /// Whether it counts in this balance.
    pub counted: bool,
    /// Why not, when it does not.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub excluded_because: Option<String>,
    /// The table entry the factor was read from, when the check reads the Code's table
    /// ([`Tables::Printed`], [`Tables::Interpolated`]).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub table: Option<String>,
}

/// One balance of forces or moments.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Check {
    /// "transverse sliding", "transverse tipping", "longitudinal sliding" or "rule of thumb".
    pub check: String,
    /// For transverse checks the side whose lashings hold (the cargo is pushed towards the
    /// other side); for longitudinal checks the direction the cargo is pushed.
    pub side: String,
    /// The external force or moment.
    pub demand: f64,
    /// The friction term (sliding) or the weight's stabilising moment (tipping).
    pub friction: f64,
    /// Each lashing's contribution.
    pub lashings: Vec<LashingTerm>,
    /// Sum of the lashings' terms (after the method's factor).
    pub lashing_total: f64,
    /// friction + lashing_total.
    pub capacity: f64,
    /// capacity − demand.
    pub margin: f64,
    /// "kN" or "kN·m".
    pub unit: &'static str,
    /// capacity ≥ demand.
    pub ok: bool,
    /// Where the formula comes from.
    pub clause: &'static str,
}

/// The forces on the unit, kN.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Forces {
    /// Longitudinal.
    pub x: f64,
    /// Transverse.
    pub y: f64,
    /// Vertical (dynamic only, without the weight).
    pub z: f64,
}

/// How the forces were made up.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Loads {
    /// Basic accelerations from Table 6 (a_x, a_y, a_z), m/s².
    pub basic: [f64; 3],
    /// Length–speed factor (Table 7), when used.
    pub length_speed_factor: Option<f64>,
    /// B/GM factor (Table 8), as used (the paper method rounds it).
    pub b_gm_factor: f64,
    /// B/GM.
    pub b_over_gm: f64,
    /// Corrected accelerations (a_x, a_y, a_z), m/s².
    pub corrected: [f64; 3],
    /// Inertia forces m·a (x, y, z), kN.
    pub inertia_kn: [f64; 3],
    /// Wind forces (x, y), kN.
    pub wind_kn: [f64; 2],
    /// Sea-sloshing forces (x, y), kN.
    pub sloshing_kn: [f64; 2],
}

/// The result of one check of one cargo unit.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    /// Cargo unit name.
    pub unit: String,
    /// Method used.
    pub method: Method,
    /// How the lashings' sliding factors were taken.
    pub tables: Tables,
    /// F_x, F_y, F_z.
    pub forces_kn: Forces,
    /// Their make-up.
    pub loads: Loads,
    /// Every table look-up, in order.
    pub interpolations: Vec<Interpolation>,
    /// The balances: transverse sliding and tipping for each side, longitudinal sliding
    /// forward and aft.
    pub checks: Vec<Check>,
    /// The rule-of-thumb check for each side (Annex 13 §5).
    pub rule_of_thumb: Vec<Check>,
    /// Remarks on the method.
    pub notes: Vec<String>,
    /// Where the arrangement lies outside what the method assumes, each with the clause:
    /// the verdict above does not cover it (see [`scope_warnings`]).
    pub warnings: Vec<String>,
}

/// The largest horizontal securing angle, degrees from the transverse direction, for which the
/// advanced method's transverse credit is taken as the Code takes it (Annex 13 §7.2, the
/// remarks to the balance of forces: a larger deviation from the transverse direction calls
/// for considering the lashing's exclusion from the transverse sliding balance).
pub const ADVANCED_MAX_HORIZONTAL_ANGLE_DEG: f64 = 30.0;

/// The arrangement's departures from what a method assumes. The advanced method (§7.2)
/// credits each lashing with `f = μ·sin α + cos α` in the transverse and in the longitudinal
/// balance alike, which holds for lashings close to transverse: a lashing more than 30° off
/// the transverse direction is outside it, and its longitudinal component is counted twice
/// over. The alternative method (§7.3) resolves each lashing's horizontal angle β
/// (`f_y = μ·sin α + cos α·cos β`, `f_x = μ·sin α + cos α·sin β`) and has no such limit.
pub fn scope_warnings(u: &CargoUnit, method: Method) -> Vec<String> {
    let Some(limit) = method.rules().max_horizontal_angle_deg else {
        return Vec::new();
    };
    let wide: Vec<String> = u
        .lashings
        .iter()
        .filter(|l| l.horizontal_angle_deg.abs() > limit)
        .map(|l| format!("{} {:.1}°", l.id, l.horizontal_angle_deg.abs()))
        .collect();
    if wide.is_empty() {
        return Vec::new();
    }
    vec![format!(
        "outside the advanced method's scope (Annex 13 §7.2, remarks on the balance of forces): {} of {} lashings deviate \
         more than {limit}° from the transverse direction ({}); the Code would consider \
         excluding them from transverse sliding, and the method credits each of them in full both transversely and \
         longitudinally. The alternative method (--method alternative) \"allows a more precise consideration of \
         horizontal securing angles\" (§7.3.1) and resolves every lashing's: check this arrangement with it",
        wide.len(),
        u.lashings.len(),
        wide.join(", ")
    )]
}

impl Report {
    /// Whether every balance holds.
    pub fn all_ok(&self) -> bool {
        self.checks.iter().all(|c| c.ok)
    }
}

/// Validate a cargo unit: every field, with its name and the reason.
pub fn validate(u: &CargoUnit) -> Result<(), CsmError> {
    let pos = |f: &str, x: f64| -> Result<(), CsmError> {
        if x.is_finite() && x > 0.0 { Ok(()) } else { Err(field(f, format!("must be positive and finite, got {x}"))) }
    };
    let nonneg = |f: &str, x: f64| -> Result<(), CsmError> {
        if x.is_finite() && x >= 0.0 {
            Ok(())
        } else {
            Err(field(f, format!("must be zero or positive and finite, got {x}")))
        }
    };
    // The ship's dimensions within what a ship can have: the ranges the scenario file holds
    // a ship to (crates/scenario/src/validate.rs), so that `breadth_m = 1e308` is refused
    // here as it is there, instead of giving a B/GM no table has.
    for (f, x, lo, hi) in [
        ("ship.length_bp_m", u.ship.length_m, 10.0, 500.0),
        ("ship.breadth_m", u.ship.breadth_m, 2.0, 80.0),
        ("ship.gm_m", u.ship.gm_m, 0.01, 30.0),
        ("ship.speed_kn", u.ship.speed_kn, 0.0, 50.0),
    ] {
        if !(x.is_finite() && (lo..=hi).contains(&x)) {
            return Err(field(f, format!("must be within {} to {}, got {}", short(lo), short(hi), short(x))));
        }
    }
    if !(u.stowage.x_over_l.is_finite() && (0.0..=1.0).contains(&u.stowage.x_over_l)) {
        return Err(field(
            "stowage.x_over_l",
            format!("must be within 0..1 (a fraction of L from the AP), got {}", u.stowage.x_over_l),
        ));
    }
    pos("cargo.mass_t", u.cargo.mass_t)?;
    nonneg("cargo.friction_coefficient", u.cargo.friction)?;
    if u.cargo.friction > 1.0 {
        return Err(field(
            "cargo.friction_coefficient",
            format!("{} is not a plausible friction coefficient (0..1)", u.cargo.friction),
        ));
    }
    pos("cargo.cg_height_m", u.cargo.cg_height_m)?;
    nonneg("cargo.tipping_lever_m", u.cargo.tipping_lever_m)?;
    for (f, x) in [
        ("wind_side_m2", u.cargo.areas.wind_side_m2),
        ("wind_front_m2", u.cargo.areas.wind_front_m2),
        ("sloshing_side_m2", u.cargo.areas.sloshing_side_m2),
        ("sloshing_front_m2", u.cargo.areas.sloshing_front_m2),
    ] {
        nonneg(&format!("cargo.{f}"), x)?;
    }
    if u.lashings.is_empty() {
        return Err(field("lashings", "list at least one lashing"));
    }
    // One lashing, one id: a block given twice would otherwise be credited twice (a
    // `[[lashings]]` block pasted three times made a failing check hold).
    for (j, l) in u.lashings.iter().enumerate() {
        if let Some(i) = u.lashings[..j].iter().position(|k| k.id == l.id) {
            return Err(field(
                format!("lashings[{j}].id"),
                format!(
                    "\"{}\" is the id of lashings[{i}] too: each lashing is counted once, so each needs an id of its own",
                    l.id
                ),
            ));
        }
    }
    for (i, l) in u.lashings.iter().enumerate() {
        let f = |n: &str| format!("lashings[{i}].{n}");
        pos(&f("msl_kn"), l.msl_kn)?;
        if let Some(cs) = l.cs_kn {
            pos(&f("cs_kn"), cs)?;
        }
        let a = l.vertical_angle_deg;
        if !(a.is_finite() && a > -90.0 && a < 90.0) {
            return Err(field(f("vertical_angle_deg"), format!("must be within −90..90°, got {a}")));
        }
        let b = l.horizontal_angle_deg;
        if !(b.is_finite() && (-90.0..=90.0).contains(&b)) {
            return Err(field(
                f("horizontal_angle_deg"),
                format!("must be within −90..90° from the transverse axis, got {b}"),
            ));
        }
        nonneg(&f("tipping_lever_m"), l.tipping_lever_m)?;
        if let Some(d) = l.securing_distance_m {
            nonneg(&f("securing_distance_m"), d)?;
        }
        if u.tables != Tables::Exact && factors::below_table(a) {
            return Err(field(
                f("vertical_angle_deg"),
                format!(
                    "{a}° is below the Code's table, which starts at {}° (tables = \"{}\"): take the exact formulae (tables = \"exact\", --tables exact)",
                    factors::TABLE_ALPHA_DEG[0],
                    u.tables
                ),
            ));
        }
    }
    if u.tables != Tables::Exact && factors::tabulated_mu(u.cargo.friction).is_none() {
        return Err(field(
            "cargo.friction_coefficient",
            format!(
                "the Code's tables have a set of figures for μ = 0.4, 0.3, 0.2, 0.1 and 0 only (Annex 13 §7.3.4), not for {} \
                 (tables = \"{}\"): take the exact formulae (tables = \"exact\", --tables exact)",
                short(u.cargo.friction),
                u.tables
            ),
        ));
    }
    for side in [Side::Port, Side::Starboard] {
        if !u.lashings.iter().any(|l| l.side == side) {
            return Err(field(
                "lashings",
                format!("no lashing on the {} side: every side must be secured", side.name()),
            ));
        }
    }
    Ok(())
}

fn round1(x: f64) -> f64 {
    (x * 10.0).round() / 10.0
}

/// Check a cargo unit by one method.
pub fn check(u: &CargoUnit, method: Method) -> Result<Report, CsmError> {
    let rules = method.rules();
    validate(u)?;
    let mut interpolations = Vec::new();
    let mut notes = Vec::new();
    let ((ax, ay, az), steps) = tables::basic_accelerations(u.stowage.level, u.stowage.x_over_l)?;
    interpolations.extend(steps);
    let b_over_gm = u.ship.breadth_m / u.ship.gm_m;
    let (f_bgm_table, steps) = tables::b_gm_factor(u.stowage.level, b_over_gm, u.extrapolate)?;
    interpolations.extend(steps);
    if u.stowage.level == Level::TweenDeck && b_over_gm > 11.0 && b_over_gm < 13.0 {
        notes.push(format!(
            "B/GM {b_over_gm:.2} reads Table 8's 'tween-deck entry at 12, which is the paper's printed 1.00; the row's own \
             trend (1.26, 1.19, 1.14, 1.09, 1.06, then 1.00 at 12 and 13, where every other row falls smoothly) suggests a \
             misprint of about 1.03, not checked against the Code's text: a factor of 1.03 would raise F_y by up to 3 %"
        ));
    }
    let m = u.cargo.mass_t;
    let mu = u.cargo.friction;
    let weight = m * G;

    // Accelerations and external forces: Annex 13 §7.1 (its Tables 6–8) and eq (1) of the paper.
    let (f_ls, f_bgm, corrected) = match rules.accelerations {
        Accelerations::Code => {
            let (f_ls, steps) = tables::length_speed_factor(u.ship.length_m, u.ship.speed_kn, u.extrapolate)?;
            interpolations.extend(steps);
            (Some(f_ls), f_bgm_table, [ax * f_ls, ay * f_ls * f_bgm_table, az * f_ls])
        }
        Accelerations::Paper => {
            let f = (f_bgm_table * 100.0).round() / 100.0;
            notes.push(format!(
                "paper convention: a_y and a_z × the B/GM factor rounded to {f:.2}; a_x × {PAPER_A_X_FACTOR} (the paper's factor, which \
                 matches neither Table 7 nor Table 8); no length–speed factor, wind or sloshing; f = (μ sin α + cos α)·cos β, \
                 c = d·cos α·cos β; each column rounded to 0.1 before the total, as the paper's tables add"
            ));
            (None, f, [ax * PAPER_A_X_FACTOR, ay * f, az * f])
        }
    };
    let exposed = u.stowage.weather_exposed && rules.weather;
    let a = &u.cargo.areas;
    let wind =
        if exposed { [WIND_PRESSURE_KN_M2 * a.wind_front_m2, WIND_PRESSURE_KN_M2 * a.wind_side_m2] } else { [0.0; 2] };
    let slosh = if exposed {
        [SLOSHING_PRESSURE_KN_M2 * a.sloshing_front_m2, SLOSHING_PRESSURE_KN_M2 * a.sloshing_side_m2]
    } else {
        [0.0; 2]
    };
    let inertia = [m * corrected[0], m * corrected[1], m * corrected[2]];
    let forces = Forces { x: inertia[0] + wind[0] + slosh[0], y: inertia[1] + wind[1] + slosh[1], z: inertia[2] };
    if u.stowage.weather_exposed && !rules.weather {
        notes.push("the paper's tables leave out wind and sea sloshing".into());
    }

    let cs = |l: &Lashing| l.cs_kn.unwrap_or(l.msl_kn / rules.cs_divisor);
    let rnd = |x: f64| if rules.round_columns { round1(x) } else { x };
    let [clause_slide, clause_tip, clause_long] = rules.clauses;

    if u.tables != Tables::Exact && rules.sliding == SlidingFactor::Paper {
        return Err(field(
            "tables",
            format!(
                "tables = \"{}\" reads the Code's tables of f, f_y and f_x, which the paper's convention does not use (it \
                 computes f = (μ sin α + cos α)·cos β at its stated angles); use the advanced or alternative method",
                u.tables
            ),
        ));
    }
    // A lashing's factor in a sliding balance, the table entry it came from, and why it is
    // not counted, if it is not.
    let sliding_factor = |l: &Lashing, transverse: bool| -> (&'static str, f64, Option<String>, Option<String>) {
        let (a_deg, b_deg) = (l.vertical_angle_deg, l.horizontal_angle_deg);
        let from_table = |f: factors::Factor| {
            // validate() has refused what the tables cannot give.
            let t = factors::take(u.tables, f, mu, a_deg, b_deg)
                .unwrap_or_else(|_| factors::Taken { value: f.exact(mu, a_deg, b_deg), entry: None });
            (f.name(), t.value, t.entry)
        };
        match rules.sliding {
            SlidingFactor::Advanced => {
                let (n, f, entry) = from_table(factors::Factor::F);
                let why = (a_deg.abs() > 60.0)
                    .then(|| format!("vertical angle {a_deg:.1}° is steeper than 60° (Annex 13 §7.2)"));
                (n, f, entry, why)
            }
            SlidingFactor::Resolved => {
                let (n, f, entry) = from_table(if transverse { factors::Factor::Fy } else { factors::Factor::Fx });
                (n, f, entry, None)
            }
            SlidingFactor::Paper => {
                let (al, be) = (a_deg.to_radians(), b_deg.to_radians());
                ("f", (mu * al.sin() + al.cos()) * be.cos(), None, None)
            }
        }
    };
    let term = |l: &Lashing, name: &'static str, factor: f64, table: Option<String>, why: Option<String>| {
        let counted = why.is_none();
        LashingTerm {
            id: l.id.clone(),
            cs_kn: cs(l),
            factor_name: name,
            factor,
            term: if counted { cs(l) * factor } else { 0.0 },
            counted,
            excluded_because: why,
            table,
        }
    };
    let balance = |check: &str,
                   side: String,
                   demand: f64,
                   friction: f64,
                   lashings: Vec<LashingTerm>,
                   scale: f64,
                   unit,
                   clause| {
        let lashing_total = rnd(scale * lashings.iter().map(|t| t.term).sum::<f64>());
        let (demand, friction) = (rnd(demand), rnd(friction));
        let capacity = friction + lashing_total;
        Check {
            check: check.to_string(),
            side,
            demand,
            friction,
            lashings,
            lashing_total,
            capacity,
            margin: capacity - demand,
            unit,
            ok: capacity >= demand,
            clause,
        }
    };

    let mut checks = Vec::new();
    for side in [Side::Port, Side::Starboard] {
        let holding: Vec<&Lashing> = u.lashings.iter().filter(|l| l.side == side).collect();
        let terms = holding.iter().map(|l| {
            let (n, f, table, why) = sliding_factor(l, true);
            term(l, n, f, table, why)
        });
        checks.push(balance(
            "transverse sliding",
            side.name().to_string(),
            forces.y,
            mu * weight,
            terms.collect(),
            1.0,
            "kN",
            clause_slide,
        ));
    }
    for side in [Side::Port, Side::Starboard] {
        let holding: Vec<&Lashing> = u.lashings.iter().filter(|l| l.side == side).collect();
        let terms = holding.iter().map(|l| {
            let c = match (rules.paper_lever, l.securing_distance_m) {
                (true, Some(d)) => {
                    d * l.vertical_angle_deg.to_radians().cos() * l.horizontal_angle_deg.to_radians().cos()
                }
                _ => l.tipping_lever_m,
            };
            term(l, "c", c, None, None)
        });
        let scale = rules.tipping_scale;
        checks.push(balance(
            "transverse tipping",
            side.name().to_string(),
            forces.y * u.cargo.cg_height_m,
            u.cargo.tipping_lever_m * weight,
            terms.collect(),
            scale,
            "kN·m",
            clause_tip,
        ));
    }
    for (pushed, holds) in [("forward", Direction::Aft), ("aft", Direction::Forward)] {
        let terms = u.lashings.iter().filter(|l| l.direction == holds).map(|l| {
            let (n, f, table, why) = sliding_factor(l, false);
            term(l, n, f, table, why)
        });
        checks.push(balance(
            "longitudinal sliding",
            pushed.to_string(),
            forces.x,
            mu * (weight - forces.z),
            terms.collect(),
            1.0,
            "kN",
            clause_long,
        ));
    }
    if weight - forces.z < 0.0 {
        notes.push(format!(
            "F_z = {:.1} kN exceeds the weight m·g = {:.1} kN, so the friction term μ(m·g − F_z) of the longitudinal balance is \
             negative, as the Code's formula gives it",
            forces.z, weight
        ));
    }

    // Rule of thumb, Annex 13 §5: the MSL on each side at least the unit's weight; lashings
    // steeper than 60° do not count.
    let rule_of_thumb = [Side::Port, Side::Starboard]
        .into_iter()
        .map(|side| {
            let terms: Vec<LashingTerm> = u
                .lashings
                .iter()
                .filter(|l| l.side == side)
                .map(|l| {
                    let why =
                        (l.vertical_angle_deg.abs() > 60.0).then(|| "steeper than 60° (Annex 13 §5.3)".to_string());
                    let counted = why.is_none();
                    LashingTerm {
                        id: l.id.clone(),
                        cs_kn: l.msl_kn,
                        factor_name: "MSL",
                        factor: 1.0,
                        term: if counted { l.msl_kn } else { 0.0 },
                        counted,
                        excluded_because: why,
                        table: None,
                    }
                })
                .collect();
            let total: f64 = terms.iter().map(|t| t.term).sum();
            Check {
                check: "rule of thumb".into(),
                side: side.name().into(),
                demand: weight,
                friction: 0.0,
                lashings: terms,
                lashing_total: total,
                capacity: total,
                margin: total - weight,
                unit: "kN",
                ok: total >= weight,
                clause: "Annex 13 §5.1",
            }
        })
        .collect();

    Ok(Report {
        unit: u.name.clone(),
        method,
        tables: u.tables,
        forces_kn: forces,
        loads: Loads {
            basic: [ax, ay, az],
            length_speed_factor: f_ls,
            b_gm_factor: f_bgm,
            b_over_gm,
            corrected,
            inertia_kn: inertia,
            wind_kn: wind,
            sloshing_kn: slosh,
        },
        interpolations,
        checks,
        rule_of_thumb,
        notes,
        warnings: scope_warnings(u, method),
    })
}

#[cfg(test)]
mod method_tests {
    use super::*;

    /// One name per method, the same on the command line, in files and in reports, and an
    /// unknown one is refused naming every method.
    #[test]
    fn a_method_is_named_one_way() {
        for m in Method::ALL {
            assert_eq!(m.name().parse::<Method>(), Ok(m));
            assert_eq!(m.to_string(), m.name());
            assert_eq!(serde_json::to_string(&m).unwrap(), format!("\"{}\"", m.name()));
        }
        let e = "bogus".parse::<Method>().unwrap_err();
        assert!(e.contains("advanced, alternative, paper"), "{e}");
    }
}
