//! Semantic checks of a parsed scenario, each naming the field it refuses.

use std::collections::HashSet;

use crate::schema::*;

pub(crate) struct Violation {
    pub path: String,
    pub reason: String,
}

type Check = Result<(), Violation>;

fn fail(path: impl Into<String>, reason: impl Into<String>) -> Check {
    Err(Violation { path: path.into(), reason: reason.into() })
}

fn finite(path: &str, x: f64) -> Check {
    if x.is_finite() { Ok(()) } else { fail(path, format!("must be a finite number, got {x}")) }
}

fn positive(path: &str, x: f64) -> Check {
    finite(path, x)?;
    if x > 0.0 { Ok(()) } else { fail(path, format!("must be positive, got {x}")) }
}

fn non_negative(path: &str, x: f64) -> Check {
    finite(path, x)?;
    if x >= 0.0 { Ok(()) } else { fail(path, format!("must not be negative, got {x}")) }
}

fn name_unique<'a>(seen: &mut HashSet<&'a str>, path: &str, name: &'a str) -> Check {
    if name.trim().is_empty() {
        return fail(path, "must not be empty");
    }
    if !seen.insert(name) {
        return fail(path, format!("`{name}` is used twice"));
    }
    Ok(())
}

pub(crate) fn check(s: &Scenario) -> Check {
    let sh = &s.ship;
    for (f, v) in [
        ("length_bp_m", sh.length_bp_m),
        ("breadth_m", sh.breadth_m),
        ("draught_m", sh.draught_m),
        ("depth_m", sh.depth_m),
        ("gm_m", sh.gm_m),
        ("displacement_t", sh.displacement_t),
        ("gravity_m_per_s2", sh.gravity_m_per_s2),
    ] {
        positive(&format!("ship.{f}"), v)?;
    }
    non_negative("ship.speed_kn", sh.speed_kn)?;
    finite("ship.motion_reference_from_ap_m", sh.motion_reference_from_ap_m)?;
    finite("ship.motion_reference_above_keel_m", sh.motion_reference_above_keel_m)?;
    if sh.decks.is_empty() {
        return fail("ship.decks", "list at least one deck");
    }
    let mut decks = HashSet::new();
    for (i, d) in sh.decks.iter().enumerate() {
        name_unique(&mut decks, &format!("ship.decks[{i}].name"), &d.name)?;
        finite(&format!("ship.decks[{i}].height_above_keel_m"), d.height_above_keel_m)?;
    }

    let p = &s.placement;
    finite("placement.x_over_l", p.x_over_l)?;
    if !(0.0..=1.0).contains(&p.x_over_l) {
        return fail(
            "placement.x_over_l",
            format!("must be within 0..1 (a fraction of L_BP from the AP), got {}", p.x_over_l),
        );
    }
    finite("placement.y_from_centreline_m", p.y_from_centreline_m)?;
    if p.y_from_centreline_m.abs() > 0.5 * sh.breadth_m {
        return fail(
            "placement.y_from_centreline_m",
            format!("puts the trailer outside the ship's breadth of {} m", sh.breadth_m),
        );
    }
    finite("placement.yaw_deg", p.yaw_deg)?;
    if !decks.contains(p.deck.as_str()) {
        let names: Vec<_> = sh.decks.iter().map(|d| d.name.as_str()).collect();
        return fail("placement.deck", format!("no deck named `{}`; the ship has {}", p.deck, names.join(", ")));
    }

    let t = &s.trailer;
    positive("trailer.spine_height_m", t.spine_height_m)?;
    non_negative("trailer.cg_above_spine_m", t.cg_above_spine_m)?;
    if t.sections.len() < 2 {
        return fail("trailer.sections", "the trailer needs at least two sections");
    }
    let mut sections = HashSet::new();
    for (i, sec) in t.sections.iter().enumerate() {
        let f = |n: &str| format!("trailer.sections[{i}].{n}");
        name_unique(&mut sections, &f("name"), &sec.name)?;
        finite(&f("station_m"), sec.station_m)?;
        if i > 0 && sec.station_m <= t.sections[i - 1].station_m {
            return fail(f("station_m"), "stations must increase along the spine");
        }
        positive(&f("mass_t"), sec.mass_t)?;
        positive(&f("roll_inertia_t_m2"), sec.roll_inertia_t_m2)?;
        positive(&f("pitch_inertia_t_m2"), sec.pitch_inertia_t_m2)?;
    }
    positive("trailer.spine.torsional_stiffness_mn_m_per_rad", t.spine.torsional_stiffness_mn_m_per_rad)?;
    positive("trailer.spine.bending_stiffness_mn_m2", t.spine.bending_stiffness_mn_m2)?;
    positive("trailer.spine.axial_stiffness_mn", t.spine.axial_stiffness_mn)?;
    non_negative("trailer.spine.damping_ratio", t.spine.damping_ratio)?;
    if t.supports.is_empty() {
        return fail("trailer.supports", "the trailer needs a trestle or suspension to stand on");
    }
    let mut supports = HashSet::new();
    for (i, sup) in t.supports.iter().enumerate() {
        let f = |n: &str| format!("trailer.supports[{i}].{n}");
        name_unique(&mut supports, &f("name"), &sup.name)?;
        section_ref(&sections, &f("section"), &sup.section)?;
        non_negative(&f("half_width_m"), sup.half_width_m)?;
        finite(&f("below_spine_m"), sup.below_spine_m)?;
        if sup.below_spine_m >= t.spine_height_m {
            return fail(
                f("below_spine_m"),
                format!("puts the contact at or below the deck (the spine is {} m up)", t.spine_height_m),
            );
        }
        positive(&f("stiffness_mn_per_m"), sup.stiffness_mn_per_m)?;
        non_negative(&f("damping_kn_s_per_m"), sup.damping_kn_s_per_m)?;
        non_negative(&f("tangential_damping_kn_s_per_m"), sup.tangential_damping_kn_s_per_m)?;
        non_negative(&f("friction_coefficient"), sup.friction_coefficient)?;
        if sup.friction_coefficient > 0.0 {
            positive(&f("tangential_stiffness_mn_per_m"), sup.tangential_stiffness_mn_per_m)?;
        } else {
            non_negative(&f("tangential_stiffness_mn_per_m"), sup.tangential_stiffness_mn_per_m)?;
        }
    }

    let mut ids = HashSet::new();
    for (i, l) in s.lashings.iter().enumerate() {
        let f = |n: &str| format!("lashings[{i}].{n}");
        name_unique(&mut ids, &f("id"), &l.id)?;
        section_ref(&sections, &f("section"), &l.section)?;
        non_negative(&f("spar_half_width_m"), l.spar_half_width_m)?;
        finite(&f("spar_below_spine_m"), l.spar_below_spine_m)?;
        for (k, x) in l.deck_point_m.iter().enumerate() {
            finite(&format!("lashings[{i}].deck_point_m[{k}]"), *x)?;
        }
        positive(&f("stiffness_mn_per_m"), l.stiffness_mn_per_m)?;
        non_negative(&f("damping_kn_s_per_m"), l.damping_kn_s_per_m)?;
        positive(&f("msl_kn"), l.msl_kn)?;
        non_negative(&f("pretension_kn"), l.pretension_kn)?;
        // Geometry: the spar end must be above the deck and clear of the deck point.
        let sec = t.sections.iter().find(|x| x.name == l.section).expect("checked above");
        let spar = [sec.station_m, l.side.sign() * l.spar_half_width_m, t.spine_height_m - l.spar_below_spine_m];
        if spar[2] <= 0.0 {
            return fail(
                f("spar_below_spine_m"),
                "puts the spar end at or below the deck: the lashing cannot be built",
            );
        }
        let d = (0..3).map(|k| (l.deck_point_m[k] - spar[k]).powi(2)).sum::<f64>().sqrt();
        if d < 0.05 {
            return fail(
                f("deck_point_m"),
                format!("is {d:.3} m from the spar end {spar:?}: the lashing cannot be built (at least 0.05 m)"),
            );
        }
        if l.pretension_kn / (1e3 * l.stiffness_mn_per_m) > 0.5 * d {
            return fail(f("pretension_kn"), "would stretch the lashing by more than half its length");
        }
        if l.pretension_kn > l.msl_kn {
            return fail(f("pretension_kn"), format!("exceeds the lashing's MSL of {} kN", l.msl_kn));
        }
    }

    match &s.motion {
        Motion::Still => {}
        Motion::Static(m) => {
            for (f, v) in [("heel_deg", m.heel_deg), ("trim_deg", m.trim_deg)] {
                finite(&format!("motion.static.{f}"), v)?;
                if v.abs() >= 60.0 {
                    return fail(
                        format!("motion.static.{f}"),
                        format!("{v}° is beyond any plausible attitude (|angle| < 60°)"),
                    );
                }
            }
            non_negative("motion.static.ramp_s", m.ramp_s)?;
        }
        Motion::Harmonic(h) => {
            non_negative("motion.harmonic.ramp_s", h.ramp_s)?;
            for (name, d) in [("surge", h.surge), ("sway", h.sway), ("heave", h.heave)] {
                if let Some(d) = d {
                    let f = |n: &str| format!("motion.harmonic.{name}.{n}");
                    non_negative(&f("amplitude_m"), d.amplitude_m)?;
                    positive(&f("period_s"), d.period_s)?;
                    finite(&f("phase_deg"), d.phase_deg)?;
                }
            }
            for (name, d) in [("roll", h.roll), ("pitch", h.pitch), ("yaw", h.yaw)] {
                if let Some(d) = d {
                    let f = |n: &str| format!("motion.harmonic.{name}.{n}");
                    non_negative(&f("amplitude_deg"), d.amplitude_deg)?;
                    if d.amplitude_deg >= 60.0 {
                        return fail(f("amplitude_deg"), "must be below 60°");
                    }
                    positive(&f("period_s"), d.period_s)?;
                    finite(&f("phase_deg"), d.phase_deg)?;
                }
            }
        }
        _ => {}
    }

    for (name, o) in [("roll", sh.motions.roll), ("pitch", sh.motions.pitch), ("heave", sh.motions.heave)] {
        let f = |n: &str| format!("ship.motions.{name}.{n}");
        positive(&f("period_s"), o.period_s)?;
        non_negative(&f("damping_ratio"), o.damping_ratio)?;
        if o.damping_ratio >= 1.0 {
            return fail(f("damping_ratio"), "must be below 1 (an oscillator, not overdamped)");
        }
        non_negative(&f("quadratic_damping"), o.quadratic_damping)?;
    }
    let rao = |path: &str, r: &Option<RaoFile>| -> Check {
        if let Some(r) = r {
            if r.file.trim().is_empty() {
                return fail(format!("{path}.rao.file"), "must name a file");
            }
            positive(&format!("{path}.rao.ulen_m"), r.ulen_m)?;
        }
        Ok(())
    };
    match &s.motion {
        Motion::RegularWave(w) => {
            let p = "motion.regular-wave";
            positive(&format!("{p}.height_m"), w.height_m)?;
            positive(&format!("{p}.period_s"), w.period_s)?;
            finite(&format!("{p}.heading_deg"), w.heading_deg)?;
            finite(&format!("{p}.phase_deg"), w.phase_deg)?;
            non_negative(&format!("{p}.ramp_s"), w.ramp_s)?;
            if let Some(v) = w.speed_kn {
                non_negative(&format!("{p}.speed_kn"), v)?;
            }
            rao(p, &w.rao)?;
        }
        Motion::IrregularSea(w) => {
            let p = "motion.irregular-sea";
            positive(&format!("{p}.hs_m"), w.hs_m)?;
            positive(&format!("{p}.tp_s"), w.tp_s)?;
            finite(&format!("{p}.gamma"), w.gamma)?;
            if w.gamma < 1.0 {
                return fail(format!("{p}.gamma"), format!("must be at least 1, got {}", w.gamma));
            }
            finite(&format!("{p}.heading_deg"), w.heading_deg)?;
            non_negative(&format!("{p}.ramp_s"), w.ramp_s)?;
            if let Some(v) = w.speed_kn {
                non_negative(&format!("{p}.speed_kn"), v)?;
            }
            if !(1..=100_000).contains(&w.components) {
                return fail(format!("{p}.components"), format!("must be 1..100000, got {}", w.components));
            }
            rao(p, &w.rao)?;
        }
        Motion::Decay(d) => {
            finite("motion.decay.roll_deg", d.roll_deg)?;
            finite("motion.decay.pitch_deg", d.pitch_deg)?;
            finite("motion.decay.heave_m", d.heave_m)?;
        }
        Motion::Csv(c) if c.file.trim().is_empty() => {
            return fail("motion.csv.file", "must name a file");
        }
        _ => {}
    }

    positive("solver.step_s", s.solver.step_s)?;
    if s.solver.substeps == 0 {
        return fail("solver.substeps", "must be at least 1");
    }
    positive("solver.duration_s", s.solver.duration_s)?;
    if s.solver.duration_s < s.solver.step_s {
        return fail("solver.duration_s", "is shorter than one step");
    }
    if s.solver.duration_s / s.solver.step_s > 1e10 {
        return fail("solver.duration_s", "needs more than 10¹⁰ steps");
    }
    positive("solver.runaway_limit", s.solver.runaway_limit)?;
    if s.output.decimation == 0 {
        return fail("output.decimation", "must be at least 1");
    }
    Ok(())
}

fn section_ref(sections: &HashSet<&str>, path: &str, name: &str) -> Check {
    if sections.contains(name) {
        Ok(())
    } else {
        let mut names: Vec<_> = sections.iter().copied().collect();
        names.sort();
        fail(path, format!("no section named `{name}`; the sections are {}", names.join(", ")))
    }
}
