//! Guards that keep a library user from building a model that would panic or be meaningless.
//! The scenario layer checks the same things first, with file, line and field.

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

pub(crate) fn check(p: &TrailerParams) -> Result<(), ModelError> {
    if p.sections.len() < 2 {
        return Err(invalid("sections", "the trailer needs at least two sections"));
    }
    positive("gravity".into(), p.gravity)?;
    positive("runaway displacement".into(), p.runaway_displacement)?;
    positive("spine height".into(), p.spine_height)?;
    non_negative("height of the masses above the spine".into(), p.cg_above_spine)?;
    for w in p.sections.windows(2) {
        // Not greater, NaN included.
        if w[1].station.partial_cmp(&w[0].station) != Some(std::cmp::Ordering::Greater) {
            return Err(invalid(format!("section '{}' station", w[1].name), "stations must increase along the spine"));
        }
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
    positive("spine axial stiffness".into(), p.spine.axial_stiffness)?;
    non_negative("spine damping ratio".into(), p.spine.damping_ratio)?;
    if p.supports.is_empty() {
        return Err(invalid("supports", "the trailer needs a trestle or suspension to stand on"));
    }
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
        if !s.below_spine.is_finite() || s.below_spine >= p.spine_height {
            return Err(invalid(w("depth below the spine"), "must be finite and leave the contact above the deck"));
        }
    }
    for l in &p.lashings {
        let w = |f: &str| format!("lashing '{}' {f}", l.id);
        if l.section >= p.sections.len() {
            return Err(invalid(w("section"), format!("section index {} does not exist", l.section)));
        }
        positive(w("stiffness"), l.stiffness)?;
        positive(w("MSL"), l.msl)?;
        non_negative(w("damping"), l.damping)?;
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
        if d < 0.05 {
            return Err(invalid(
                w("geometry"),
                format!("the deck point is {d:.3} m from the spar end; a lashing needs at least 0.05 m"),
            ));
        }
        if spar[2] <= 0.0 {
            return Err(invalid(w("geometry"), "the spar end is at or below the deck"));
        }
        if l.pretension / l.stiffness > 0.5 * d {
            return Err(invalid(w("pretension"), "stretches the lashing by more than half its length"));
        }
    }
    if !p.placement.origin_in_ship.iter().all(|x| x.is_finite()) || !p.placement.yaw.is_finite() {
        return Err(invalid("placement", "must be finite"));
    }
    Ok(())
}
