//! Semantic checks of a parsed scenario, each naming the field it refuses.

use std::collections::HashSet;

use crate::schema::*;
use crate::{check_file_name, num};
use lashsim_model::validate as rules;

/// Shortest and longest period of a ship's motion, or of a wave that drives it, s: roll
/// periods run from about 4 s (a stiff barge) to about 40 s, waves from about 1 s to 30 s.
const PERIOD_MIN_S: f64 = 0.5;
const PERIOD_MAX_S: f64 = 100.0;

pub(crate) struct Violation {
    pub path: String,
    pub reason: String,
}

type Check = Result<(), Violation>;

fn fail(path: impl Into<String>, reason: impl Into<String>) -> Check {
    Err(Violation { path: path.into(), reason: reason.into() })
}

fn finite(path: &str, x: f64) -> Check {
    if x.is_finite() { Ok(()) } else { fail(path, format!("must be a finite number, got {}", num(x))) }
}

fn positive(path: &str, x: f64) -> Check {
    finite(path, x)?;
    if x > 0.0 { Ok(()) } else { fail(path, format!("must be positive, got {}", num(x))) }
}

fn non_negative(path: &str, x: f64) -> Check {
    finite(path, x)?;
    if x >= 0.0 { Ok(()) } else { fail(path, format!("must not be negative, got {}", num(x))) }
}

/// `x` within `lo..=hi`, the range a real ship, trailer or sea can have (the table in
/// `docs/reliability.md`, "Input", gives them with their reasons). A value outside it is refused:
/// accepted, it would compute effectively forever or mean nothing physical.
fn within(path: &str, x: f64, lo: f64, hi: f64, unit: &str) -> Check {
    finite(path, x)?;
    if (lo..=hi).contains(&x) {
        Ok(())
    } else if x <= 0.0 && lo > 0.0 {
        fail(path, format!("must be positive, got {} (the plausible range is {}..{} {unit})", num(x), num(lo), num(hi)))
    } else {
        fail(path, format!("{} {unit} is outside the plausible range {}..{} {unit}", num(x), num(lo), num(hi)))
    }
}

/// Greatest deck-point height above (or below) the deck, m: a deck fitting (D-ring, cloverleaf
/// socket, Elephant foot) stands at most a few tenths of a metre proud of the deck.
pub const DECK_POINT_MAX_HEIGHT_M: f64 = 0.3;
/// Greatest lashing length, m: a chain or web lashing between a deck fitting and a trailer's
/// lashing point is a few metres long (CSS Code Annex 13 §5: lashings from the deck to the
/// unit); more than this is a typing error, not a lashing.
pub const LASHING_MAX_LENGTH_M: f64 = 15.0;
/// Most points of a lashing's load–elongation curve.
pub const MAX_CURVE_POINTS: usize = 1000;
/// Most RK4 substeps per exchange step.
pub const MAX_SUBSTEPS: usize = 10_000;
/// Most RK4 substeps in a whole run (steps × substeps): about three hours of one core.
pub const MAX_TOTAL_SUBSTEPS: f64 = 1e10;

/// A rule of the model's (`lashsim_model::validate`, written once there) applied to a field.
fn rule(path: &str, verdict: Result<(), String>) -> Check {
    verdict.map_err(|reason| Violation { path: path.into(), reason })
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

/// Longest lashing id or support name, bytes: the run description on the bus carries each
/// whole in a fixed field (`lashsim_messages::MAX_NAME_BYTES`).
pub const MAX_NAME_BYTES: usize = 31;

fn name_length(path: &str, name: &str) -> Check {
    if name.len() > MAX_NAME_BYTES {
        return fail(path, format!("`{name}` is {} bytes long; a name has at most {MAX_NAME_BYTES}", name.len()));
    }
    Ok(())
}

pub(crate) fn check(s: &Scenario) -> Check {
    let sh = &s.ship;
    if let Err(e) = check_file_name("name", &s.name) {
        return fail("name", e.trim_start_matches("name: ").to_string());
    }
    for (f, v, lo, hi, unit) in [
        ("length_bp_m", sh.length_bp_m, 10.0, 500.0, "m"),
        ("breadth_m", sh.breadth_m, 2.0, 80.0, "m"),
        ("draught_m", sh.draught_m, 0.3, 30.0, "m"),
        ("depth_m", sh.depth_m, 0.5, 60.0, "m"),
        ("gm_m", sh.gm_m, 0.01, 30.0, "m"),
        ("displacement_t", sh.displacement_t, 1.0, 1e6, "t"),
        // g over the earth's surface is 9.78 to 9.83 m/s².
        ("gravity_m_per_s2", sh.gravity_m_per_s2, 9.7, 9.9, "m/s²"),
    ] {
        within(&format!("ship.{f}"), v, lo, hi, unit)?;
    }
    within("ship.speed_kn", sh.speed_kn, 0.0, 50.0, "kn")?;
    within(
        "ship.motion_reference_from_ap_m",
        sh.motion_reference_from_ap_m,
        -sh.length_bp_m,
        2.0 * sh.length_bp_m,
        "m",
    )?;
    within("ship.motion_reference_above_keel_m", sh.motion_reference_above_keel_m, -60.0, 100.0, "m")?;
    for (i, d) in sh.drive.iter().enumerate() {
        if sh.drive[..i].contains(d) {
            return fail(format!("ship.drive[{i}]"), format!("{d:?} is listed twice").to_lowercase());
        }
    }
    if sh.decks.is_empty() {
        return fail("ship.decks", "list at least one deck");
    }
    let mut decks = HashSet::new();
    for (i, d) in sh.decks.iter().enumerate() {
        name_unique(&mut decks, &format!("ship.decks[{i}].name"), &d.name)?;
        within(&format!("ship.decks[{i}].height_above_keel_m"), d.height_above_keel_m, 0.0, 100.0, "m")?;
    }

    let p = &s.placement;
    finite("placement.x_over_l", p.x_over_l)?;
    if !(0.0..=1.0).contains(&p.x_over_l) {
        return fail(
            "placement.x_over_l",
            format!("must be within 0..1 (a fraction of L_BP from the AP), got {}", num(p.x_over_l)),
        );
    }
    finite("placement.y_from_centreline_m", p.y_from_centreline_m)?;
    if p.y_from_centreline_m.abs() > 0.5 * sh.breadth_m {
        return fail(
            "placement.y_from_centreline_m",
            format!("puts the trailer outside the ship's breadth of {} m", sh.breadth_m),
        );
    }
    within("placement.yaw_deg", p.yaw_deg, -360.0, 360.0, "°")?;
    if !decks.contains(p.deck.as_str()) {
        let names: Vec<_> = sh.decks.iter().map(|d| d.name.as_str()).collect();
        return fail("placement.deck", format!("no deck named `{}`; the ship has {}", p.deck, names.join(", ")));
    }

    let t = &s.trailer;
    within("trailer.spine_height_m", t.spine_height_m, 0.1, 6.0, "m")?;
    within("trailer.cg_above_spine_m", t.cg_above_spine_m, 0.0, 6.0, "m")?;
    rule("trailer.sections", rules::section_count(t.sections.len()))?;
    let mut sections = HashSet::new();
    for (i, sec) in t.sections.iter().enumerate() {
        let f = |n: &str| format!("trailer.sections[{i}].{n}");
        name_unique(&mut sections, &f("name"), &sec.name)?;
        within(&f("station_m"), sec.station_m, -50.0, 50.0, "m")?;
        if i > 0 {
            rule(&f("station_m"), rules::station_follows(t.sections[i - 1].station_m, sec.station_m))?;
        }
        within(&f("mass_t"), sec.mass_t, 1e-3, 500.0, "t")?;
        within(&f("roll_inertia_t_m2"), sec.roll_inertia_t_m2, 1e-6, 1e5, "t·m²")?;
        within(&f("pitch_inertia_t_m2"), sec.pitch_inertia_t_m2, 1e-6, 1e5, "t·m²")?;
    }
    let sp = &t.spine;
    within(
        "trailer.spine.torsional_stiffness_mn_m_per_rad",
        sp.torsional_stiffness_mn_m_per_rad,
        1e-3,
        1e6,
        "MN·m/rad",
    )?;
    let given = |field: &str, x: Option<f64>| {
        match x {
        Some(x) => Ok(x),
        None => fail(
            format!("trailer.spine.{field}"),
            "is missing: give it, or a preset (trailer.spine.preset = \"ipe450-pair\", two steel main rails, or \"paper-assumed\")",
        )
        .map(|()| 0.0),
    }
    };
    let bending = given("bending_stiffness_mn_m2", sp.bending_stiffness_mn_m2())?;
    within("trailer.spine.bending_stiffness_mn_m2", bending, 1e-2, 1e7, "MN·m²")?;
    let lateral = given("lateral_bending_stiffness_mn_m2", sp.lateral_bending_stiffness_mn_m2())?;
    within("trailer.spine.lateral_bending_stiffness_mn_m2", lateral, 1e-2, 1e7, "MN·m²")?;
    let axial = given("axial_stiffness_mn", sp.axial_stiffness_mn())?;
    within("trailer.spine.axial_stiffness_mn", axial, 1.0, 1e7, "MN")?;
    if let Some(hz) = sp.modes_below_hz {
        // `inf` is allowed: it keeps every mode. Below 0.1 Hz no spine mode is kept, which the
        // rigid chassis says more plainly.
        if hz.is_nan() || hz < 0.1 {
            return fail(
                "trailer.spine.modes_below_hz",
                format!(
                    "must be at least 0.1 Hz (or inf, every mode), got {}; for no spine modes at all use trailer.chassis = \"rigid\"",
                    num(hz)
                ),
            );
        }
    }
    within("trailer.spine.damping_ratio", sp.damping_ratio, 0.0, 1.0, "")?;
    rule("trailer.supports", rules::support_count(t.supports.len()))?;
    let mut supports = HashSet::new();
    for (i, sup) in t.supports.iter().enumerate() {
        let f = |n: &str| format!("trailer.supports[{i}].{n}");
        name_unique(&mut supports, &f("name"), &sup.name)?;
        name_length(&f("name"), &sup.name)?;
        section_ref(&sections, &f("section"), &sup.section)?;
        within(&f("half_width_m"), sup.half_width_m, 0.0, 5.0, "m")?;
        finite(&f("below_spine_m"), sup.below_spine_m)?;
        rule(&f("below_spine_m"), rules::contact_above_deck(sup.below_spine_m, t.spine_height_m))?;
        within(&f("stiffness_mn_per_m"), sup.stiffness_mn_per_m, 1e-3, 1e5, "MN/m")?;
        within(&f("damping_kn_s_per_m"), sup.damping_kn_s_per_m, 0.0, 1e5, "kN·s/m")?;
        within(&f("tangential_damping_kn_s_per_m"), sup.tangential_damping_kn_s_per_m, 0.0, 1e5, "kN·s/m")?;
        // Steel on steel is about 0.1 to 0.3, rubber on steel up to about 1 (CSS Code Annex 13 Table 2).
        within(&f("friction_coefficient"), sup.friction_coefficient, 0.0, 2.0, "")?;
        if sup.friction_coefficient > 0.0 {
            within(&f("tangential_stiffness_mn_per_m"), sup.tangential_stiffness_mn_per_m, 1e-3, 1e5, "MN/m")?;
        } else {
            within(&f("tangential_stiffness_mn_per_m"), sup.tangential_stiffness_mn_per_m, 0.0, 1e5, "MN/m")?;
        }
    }

    let mut ids = HashSet::new();
    for (i, l) in s.lashings.iter().enumerate() {
        let f = |n: &str| format!("lashings[{i}].{n}");
        name_unique(&mut ids, &f("id"), &l.id)?;
        name_length(&f("id"), &l.id)?;
        section_ref(&sections, &f("section"), &l.section)?;
        within(&f("spar_half_width_m"), l.spar_half_width_m, 0.0, 5.0, "m")?;
        finite(&f("spar_below_spine_m"), l.spar_below_spine_m)?;
        for (k, x) in l.deck_point_m.iter().enumerate() {
            finite(&format!("lashings[{i}].deck_point_m[{k}]"), *x)?;
        }
        // The deck point is a fitting on the deck (z = 0 in the trailer frame).
        if l.deck_point_m[2].abs() > DECK_POINT_MAX_HEIGHT_M {
            return fail(
                format!("lashings[{i}].deck_point_m[2]"),
                format!(
                    "puts the deck fitting {} m from the deck; a deck fitting stands within ±{DECK_POINT_MAX_HEIGHT_M} m of it",
                    num(l.deck_point_m[2])
                ),
            );
        }
        match (l.stiffness_mn_per_m, &l.load_elongation) {
            (Some(k), None) => within(&f("stiffness_mn_per_m"), k, 1e-4, 1e4, "MN/m")?,
            (None, Some(c)) => {
                let g = |n: &str| format!("lashings[{i}].load_elongation.{n}");
                // A test certificate gives some tens of points; more is not a measured curve.
                if c.elongation_percent.len() > MAX_CURVE_POINTS {
                    return fail(
                        g("elongation_percent"),
                        format!("has {} points; a curve has at most {MAX_CURVE_POINTS}", c.elongation_percent.len()),
                    );
                }
                for (k, e) in c.elongation_percent.iter().enumerate() {
                    // Webbing stretches a few per cent, fibre rope up to some tens.
                    within(&format!("{}[{k}]", g("elongation_percent")), *e, 0.0, 100.0, "%")?;
                }
                for (k, x) in c.force_kn.iter().enumerate() {
                    within(&format!("{}[{k}]", g("force_kn")), *x, 0.0, 1e4, "kN")?;
                }
                if let Err((_, reason)) = l.element().check() {
                    return fail(format!("lashings[{i}].load_elongation"), reason);
                }
            }
            (None, None) => {
                return fail(
                    f("stiffness_mn_per_m"),
                    "is missing: give `stiffness_mn_per_m` (a linear lashing, such as a chain) or \
                     `[lashings.load_elongation]` (a load–elongation curve, such as a web lashing's)",
                );
            }
            (Some(_), Some(_)) => {
                return fail(
                    f("load_elongation"),
                    "is given beside `stiffness_mn_per_m`: a lashing has one law, give one",
                );
            }
        }
        within(&f("damping_kn_s_per_m"), l.damping_kn_s_per_m, 0.0, 1e4, "kN·s/m")?;
        within(&f("msl_kn"), l.msl_kn, 0.1, 1e4, "kN")?;
        non_negative(&f("pretension_kn"), l.pretension_kn)?;
        // Before the rules that compare the pretension with other loads, so that a pretension
        // out of all proportion is named as itself.
        if l.pretension_kn > l.msl_kn {
            return fail(
                f("pretension_kn"),
                format!("is {} kN: exceeds the lashing's MSL of {} kN", num(l.pretension_kn), num(l.msl_kn)),
            );
        }
        if let Some(b) = l.breaking_load_kn {
            within(&f("breaking_load_kn"), b, 0.1, 1e5, "kN")?;
        }
        rule(
            &f("breaking_load_kn"),
            rules::breaking_load(l.breaking_load_kn() * 1e3, l.msl_kn * 1e3, l.pretension_kn * 1e3),
        )?;
        // Geometry: the spar end must be above the deck and clear of the deck point.
        let sec = t.sections.iter().find(|x| x.name == l.section).expect("checked above");
        let spar = [sec.station_m, l.side.sign() * l.spar_half_width_m, t.spine_height_m - l.spar_below_spine_m];
        rule(&f("spar_below_spine_m"), rules::spar_above_deck(spar[2]))?;
        let d = (0..3).map(|k| (l.deck_point_m[k] - spar[k]).powi(2)).sum::<f64>().sqrt();
        if d > LASHING_MAX_LENGTH_M {
            return fail(
                f("deck_point_m"),
                format!(
                    "is {} m from the spar end {spar:?}: a lashing is at most {LASHING_MAX_LENGTH_M} m long",
                    num(d)
                ),
            );
        }
        rule(&f("deck_point_m"), rules::lashing_length(d))?;
        let stretch = l.element().pretension_stretch(d, l.pretension_kn * 1e3);
        rule(&f("pretension_kn"), rules::pretension_stretch(stretch, d))?;
    }

    // The runaway limit stops a run as an error; the cargo limits must come first.
    within("verdict.max_displacement_m", s.verdict.max_displacement_m, 1e-3, s.solver.runaway_limit.min(10.0), "m")?;
    within("verdict.max_tilt_deg", s.verdict.max_tilt_deg, 0.01, 45.0, "°")?;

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
            within("motion.static.ramp_s", m.ramp_s, 0.0, 3600.0, "s")?;
        }
        Motion::Harmonic(h) => {
            within("motion.harmonic.ramp_s", h.ramp_s, 0.0, 3600.0, "s")?;
            for (name, d) in [("surge", h.surge), ("sway", h.sway), ("heave", h.heave)] {
                if let Some(d) = d {
                    let f = |n: &str| format!("motion.harmonic.{name}.{n}");
                    within(&f("amplitude_m"), d.amplitude_m, 0.0, 30.0, "m")?;
                    within(&f("period_s"), d.period_s, PERIOD_MIN_S, PERIOD_MAX_S, "s")?;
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
                    within(&f("period_s"), d.period_s, PERIOD_MIN_S, PERIOD_MAX_S, "s")?;
                    finite(&f("phase_deg"), d.phase_deg)?;
                }
            }
        }
        _ => {}
    }

    for (name, o) in [("roll", sh.motions.roll), ("pitch", sh.motions.pitch), ("heave", sh.motions.heave)] {
        let f = |n: &str| format!("ship.motions.{name}.{n}");
        within(&f("period_s"), o.period_s, PERIOD_MIN_S, PERIOD_MAX_S, "s")?;
        non_negative(&f("damping_ratio"), o.damping_ratio)?;
        if o.damping_ratio >= 1.0 {
            return fail(f("damping_ratio"), "must be below 1 (an oscillator, not overdamped)");
        }
        non_negative(&f("quadratic_damping"), o.quadratic_damping)?;
        non_negative(&f("added_mass_fraction"), o.added_mass_fraction)?;
        if o.added_mass_fraction >= 1.0 {
            return fail(f("added_mass_fraction"), "must be below 1: A/(M + A) of a body that has mass");
        }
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
            // The highest wave measured is about 30 m; ocean waves have periods of about 1 to 30 s.
            within(&format!("{p}.height_m"), w.height_m, 1e-3, 35.0, "m")?;
            within(&format!("{p}.period_s"), w.period_s, 1.0, 40.0, "s")?;
            within(&format!("{p}.heading_deg"), w.heading_deg, -360.0, 360.0, "°")?;
            finite(&format!("{p}.phase_deg"), w.phase_deg)?;
            within(&format!("{p}.ramp_s"), w.ramp_s, 0.0, 3600.0, "s")?;
            if let Some(v) = w.speed_kn {
                within(&format!("{p}.speed_kn"), v, 0.0, 50.0, "kn")?;
            }
            rao(p, &w.rao)?;
        }
        Motion::IrregularSea(w) => {
            let p = "motion.irregular-sea";
            within(&format!("{p}.hs_m"), w.hs_m, 1e-3, 25.0, "m")?;
            within(&format!("{p}.tp_s"), w.tp_s, 1.0, 40.0, "s")?;
            finite(&format!("{p}.gamma"), w.gamma)?;
            if w.gamma < 1.0 {
                return fail(format!("{p}.gamma"), format!("must be at least 1, got {}", num(w.gamma)));
            }
            within(&format!("{p}.heading_deg"), w.heading_deg, -360.0, 360.0, "°")?;
            within(&format!("{p}.ramp_s"), w.ramp_s, 0.0, 3600.0, "s")?;
            if let Some(v) = w.speed_kn {
                within(&format!("{p}.speed_kn"), v, 0.0, 50.0, "kn")?;
            }
            if !(1..=100_000).contains(&w.components) {
                return fail(format!("{p}.components"), format!("must be 1..100000, got {}", w.components));
            }
            rao(p, &w.rao)?;
        }
        Motion::Decay(d) => {
            within("motion.decay.roll_deg", d.roll_deg, -45.0, 45.0, "°")?;
            within("motion.decay.pitch_deg", d.pitch_deg, -20.0, 20.0, "°")?;
            within("motion.decay.heave_m", d.heave_m, -10.0, 10.0, "m")?;
        }
        Motion::Csv(c) if c.file.trim().is_empty() => {
            return fail("motion.csv.file", "must name a file");
        }
        _ => {}
    }

    // `[csm]`: checked here so that a refusal names the scenario's own fields.
    if let Some(c) = &s.csm {
        if let Some(m) = c.friction_coefficient {
            within("csm.friction_coefficient", m, 0.0, 1.0, "")?;
        }
        if let Some(b) = c.tipping_lever_m {
            within("csm.tipping_lever_m", b, 0.0, 10.0, "m")?;
        }
        for (f, v) in [("length_m", c.length_m), ("breadth_m", c.breadth_m), ("height_m", c.height_m)] {
            if let Some(v) = v {
                within(&format!("csm.{f}"), v, 0.1, 50.0, "m")?;
            }
        }
        if let Some([a, b]) = c.paper_angles_deg {
            within("csm.paper_angles_deg[0]", a, 0.0, 90.0, "°")?;
            within("csm.paper_angles_deg[1]", b, 0.0, 90.0, "°")?;
        }
        if let Some(v) = c.service_speed_kn {
            // Table 7 covers 9 to 30 kn; beyond it only with `extrapolate`, and never past 60 kn.
            let (lo, hi) = if c.extrapolate { (0.0, 60.0) } else { (9.0, 30.0) };
            let why = if c.extrapolate { "" } else { " (Table 7's speeds; `csm.extrapolate = true` goes beyond)" };
            if !(v.is_finite() && (lo..=hi).contains(&v)) {
                return fail(
                    "csm.service_speed_kn",
                    format!("must be {} to {} kn{why}, got {}", num(lo), num(hi), num(v)),
                );
            }
        }
    }
    within("solver.step_s", s.solver.step_s, 1e-5, 1.0, "s")?;
    if !(1..=MAX_SUBSTEPS).contains(&s.solver.substeps) {
        return fail("solver.substeps", format!("must be 1..{MAX_SUBSTEPS}, got {}", s.solver.substeps));
    }
    positive("solver.duration_s", s.solver.duration_s)?;
    if s.solver.duration_s < s.solver.step_s {
        return fail("solver.duration_s", "is shorter than one step");
    }
    let work = s.solver.duration_s / s.solver.step_s * s.solver.substeps as f64;
    // (Written so that a NaN or an infinite count is refused too.)
    if work.is_nan() || work > MAX_TOTAL_SUBSTEPS {
        let longest = MAX_TOTAL_SUBSTEPS * s.solver.step_s / s.solver.substeps as f64;
        return fail(
            "solver.duration_s",
            format!(
                "{} s is too long: at solver.step_s = {} s with {} substep(s) a run may last at most {} s \
                 ({} RK4 substeps, about three hours of one core)",
                num(s.solver.duration_s),
                num(s.solver.step_s),
                s.solver.substeps,
                num(longest),
                num(MAX_TOTAL_SUBSTEPS)
            ),
        );
    }
    within("solver.runaway_limit", s.solver.runaway_limit, 1e-3, 1e3, "")?;
    if !(1..=1_000_000_000).contains(&s.output.decimation) {
        return fail("output.decimation", format!("must be 1..10⁹, got {}", s.output.decimation));
    }
    let most = 1.0 / s.solver.step_s;
    if !(s.output.scene_rate_hz > 0.0 && s.output.scene_rate_hz <= most * (1.0 + 1e-9)) {
        return fail(
            "output.scene_rate_hz",
            format!(
                "must be above 0 and at most one scene per step ({} Hz at solver.step_s = {} s), got {}",
                num(most),
                num(s.solver.step_s),
                num(s.output.scene_rate_hz)
            ),
        );
    }
    if let Some(from) = s.output.statistics_from_s {
        if !(from.is_finite() && from >= 0.0) {
            return fail("output.statistics_from_s", format!("must be 0 s or more, got {}", num(from)));
        }
        if from >= s.solver.duration_s {
            return fail(
                "output.statistics_from_s",
                format!(
                    "{} s leaves no time for statistics in a {} s run (solver.duration_s)",
                    num(from),
                    num(s.solver.duration_s)
                ),
            );
        }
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
