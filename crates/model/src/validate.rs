//! Guards that keep a library user from building a model that would panic or be meaningless.
//!
//! The rules on the trailer's shape are written once, here, as the `pub fn`s below that return
//! the reason a value is refused: [`check`] applies them to a [`TrailerParams`], and the
//! scenario layer applies the same functions to the file's fields, so that it can name the
//! file, the line and the field. The scenario adds only what a file needs on top: units, the
//! plausible range of each value, and names that must resolve.

use crate::ModelError;
use crate::params::TrailerParams;

fn invalid(what: impl Into<String>, reason: impl Into<String>) -> ModelError {
    ModelError::Invalid { what: what.into(), reason: reason.into() }
}

fn positive(what: String, x: f64) -> Result<(), ModelError> {
    if x.is_finite() && x > 0.0 { Ok(()) } else { Err(invalid(what, format!("must be positive and finite, got {x}"))) }
}

fn non_negative(what: String, x: f64) -> Result<(), ModelError> {
    if x.is_finite() && x >= 0.0 {
        Ok(())
    } else {
        Err(invalid(what, format!("must be zero or positive and finite, got {x}")))
    }
}

/// Shortest lashing, m: a lashing between a deck fitting and a spar end closer than this
/// cannot be built (a shackle and a tensioner alone are longer).
pub const LASHING_MIN_LENGTH_M: f64 = 0.05;

/// The trailer needs two sections: one chassis has a front and a back.
pub fn section_count(n: usize) -> Result<(), String> {
    if n < 2 { Err("the trailer needs at least two sections".into()) } else { Ok(()) }
}

/// Stations increase along the spine (a NaN station is refused too).
pub fn station_follows(previous: f64, station: f64) -> Result<(), String> {
    if station.partial_cmp(&previous) == Some(std::cmp::Ordering::Greater) {
        Ok(())
    } else {
        Err("stations must increase along the spine".into())
    }
}

/// The trailer stands on something.
pub fn support_count(n: usize) -> Result<(), String> {
    if n == 0 { Err("the trailer needs a trestle or suspension to stand on".into()) } else { Ok(()) }
}

/// A support's contact is above the deck.
pub fn contact_above_deck(below_spine: f64, spine_height: f64) -> Result<(), String> {
    if below_spine.is_finite() && below_spine < spine_height {
        Ok(())
    } else {
        Err(format!("puts the contact at or below the deck (the spine is {spine_height} m up)"))
    }
}

/// A lashing's spar end, at height `spar_z` above the deck, is above the deck.
pub fn spar_above_deck(spar_z: f64) -> Result<(), String> {
    if spar_z > 0.0 {
        Ok(())
    } else {
        Err("puts the spar end at or below the deck: the lashing cannot be built".into())
    }
}

/// A lashing `length` m long between its spar end and its deck point can be built.
pub fn lashing_length(length: f64) -> Result<(), String> {
    if length >= LASHING_MIN_LENGTH_M {
        Ok(())
    } else {
        Err(format!(
            "is {length:.3} m from the spar end: the lashing cannot be built (at least {LASHING_MIN_LENGTH_M} m)"
        ))
    }
}

/// The pretension stretches a lashing of `length` m by `stretch` m: at most half its length.
pub fn pretension_stretch(stretch: f64, length: f64) -> Result<(), String> {
    if stretch <= 0.5 * length { Ok(()) } else { Err("would stretch the lashing by more than half its length".into()) }
}

/// A lashing's breaking load lies above its MSL (the Code's MSL is a fraction of the breaking
/// load, CSS Code Annex 13 Table 1) and above its pretension; infinite for one that never parts.
pub fn breaking_load(breaking_load: f64, msl: f64, pretension: f64) -> Result<(), String> {
    if breaking_load.is_nan() || breaking_load < msl {
        Err(format!("must be at least the MSL of {} kN, got {} kN", msl / 1e3, breaking_load / 1e3))
    } else if breaking_load <= pretension {
        Err(format!("must be above the pretension of {} kN", pretension / 1e3))
    } else {
        Ok(())
    }
}

pub(crate) fn check(p: &TrailerParams) -> Result<(), ModelError> {
    section_count(p.sections.len()).map_err(|r| invalid("sections", r))?;
    positive("gravity".into(), p.gravity)?;
    positive("runaway displacement".into(), p.runaway_displacement)?;
    positive("spine height".into(), p.spine_height)?;
    non_negative("height of the masses above the spine".into(), p.cg_above_spine)?;
    for w in p.sections.windows(2) {
        station_follows(w[0].station, w[1].station)
            .map_err(|r| invalid(format!("section '{}' station", w[1].name), r))?;
    }
    for s in &p.sections {
        positive(format!("section '{}' mass", s.name), s.mass)?;
        positive(format!("section '{}' roll inertia", s.name), s.roll_inertia)?;
        positive(format!("section '{}' pitch inertia", s.name), s.pitch_inertia)?;
        if !s.station.is_finite() {
            return Err(invalid(format!("section '{}' station", s.name), "must be finite"));
        }
    }
    positive("spine torsional stiffness".into(), p.spine.torsional_stiffness)?;
    positive("spine bending stiffness".into(), p.spine.bending_stiffness)?;
    positive("spine lateral bending stiffness".into(), p.spine.lateral_bending_stiffness)?;
    positive("spine axial stiffness".into(), p.spine.axial_stiffness)?;
    if p.spine.mode_cutoff.is_nan() || p.spine.mode_cutoff < 0.0 {
        return Err(invalid(
            "spine mode cutoff",
            format!("must be zero or more (infinite keeps every mode), got {}", p.spine.mode_cutoff),
        ));
    }
    non_negative("spine damping ratio".into(), p.spine.damping_ratio)?;
    support_count(p.supports.len()).map_err(|r| invalid("supports", r))?;
    for s in &p.supports {
        let w = |f: &str| format!("support '{}' {f}", s.name);
        if s.section >= p.sections.len() {
            return Err(invalid(w("section"), format!("section index {} does not exist", s.section)));
        }
        positive(w("stiffness"), s.stiffness)?;
        non_negative(w("half width"), s.half_width)?;
        non_negative(w("damping"), s.damping)?;
        non_negative(w("tangential damping"), s.tangential_damping)?;
        non_negative(w("friction coefficient"), s.friction)?;
        if s.friction > 0.0 {
            positive(w("tangential stiffness"), s.tangential_stiffness)?;
        }
        contact_above_deck(s.below_spine, p.spine_height).map_err(|r| invalid(w("depth below the spine"), r))?;
    }
    for l in &p.lashings {
        let w = |f: &str| format!("lashing '{}' {f}", l.id);
        if l.section >= p.sections.len() {
            return Err(invalid(w("section"), format!("section index {} does not exist", l.section)));
        }
        l.law.check().map_err(|(what, reason)| invalid(w(what), reason))?;
        positive(w("MSL"), l.msl)?;
        breaking_load(l.breaking_load, l.msl, l.pretension).map_err(|r| invalid(w("breaking load"), r))?;
        non_negative(w("pretension"), l.pretension)?;
        if !(l.spar_half_width.is_finite()
            && l.spar_below_spine.is_finite()
            && l.deck_point.iter().all(|x| x.is_finite()))
        {
            return Err(invalid(w("geometry"), "spar and deck point must be finite"));
        }
        let spar =
            [p.sections[l.section].station, l.side.sign() * l.spar_half_width, p.spine_height - l.spar_below_spine];
        let d: f64 = (0..3).map(|i| (l.deck_point[i] - spar[i]).powi(2)).sum::<f64>().sqrt();
        spar_above_deck(spar[2]).map_err(|r| invalid(w("spar depth below the spine"), r))?;
        lashing_length(d).map_err(|r| invalid(w("deck point"), r))?;
        pretension_stretch(l.law.pretension_stretch(d, l.pretension), d).map_err(|r| invalid(w("pretension"), r))?;
    }
    if !p.placement.origin_in_ship.iter().all(|x| x.is_finite()) || !p.placement.yaw.is_finite() {
        return Err(invalid("placement", "must be finite"));
    }
    Ok(())
}
