//! Bad scenarios are refused with the file, the line or field, and the reason.

use lashsim_scenario::{PAPER_SCENARIO, Scenario, ScenarioError};

/// The paper scenario with the first occurrence of `from` replaced by `to`.
fn edited(from: &str, to: &str) -> String {
    assert!(PAPER_SCENARIO.contains(from), "test edit not found: {from}");
    PAPER_SCENARIO.replacen(from, to, 1)
}

fn refused(text: &str) -> ScenarioError {
    match Scenario::parse(text, "case.toml", &[]) {
        Ok(_) => panic!("accepted a bad scenario"),
        Err(e) => e,
    }
}

fn line_of(text: &str, needle: &str) -> usize {
    text.lines().position(|l| l.contains(needle)).expect("needle in text") + 1
}

#[test]
fn the_embedded_scenario_is_valid_and_builds() {
    let s = Scenario::paper();
    assert_eq!(s.lashings.len(), 8);
    assert_eq!(s.trailer.sections.len(), 6);
    let built = s.build("paper").expect("builds");
    // Table 5: R_L = 1.154 m (nominal, unloaded geometry).
    let total: f64 = s.trailer.sections.iter().map(|x| x.mass_t).sum();
    assert_eq!(total, 30.0);
    assert!(built.steps > 0);
}

#[test]
fn the_shipped_file_equals_the_embedded_scenario() {
    let file = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/paper.toml")).unwrap();
    assert_eq!(file, PAPER_SCENARIO);
}

#[test]
fn a_round_trip_through_toml_keeps_every_field() {
    let s = Scenario::paper();
    let again = Scenario::parse(&s.to_toml(), "again.toml", &[]).unwrap();
    assert_eq!(s, again);
}

#[test]
fn unknown_key_names_line_and_key() {
    let text = edited("mass_t = 10.0", "mas_t = 10.0");
    let e = refused(&text);
    let msg = e.to_string();
    assert!(msg.starts_with("case.toml:"), "{msg}");
    assert!(msg.contains("unknown field `mas_t`"), "{msg}");
    assert_eq!(e.position.unwrap().0, line_of(&text, "mas_t"), "{msg}");
}

#[test]
fn missing_field_is_named() {
    let text = edited("stiffness_mn_per_m = 8.0\n", "");
    let e = refused(&text);
    let msg = e.to_string();
    assert_eq!(e.field.as_deref(), Some("lashings[0].stiffness_mn_per_m"), "{msg}");
    assert!(msg.contains("is missing") && msg.contains("load_elongation"), "{msg}");
    assert!(msg.starts_with("case.toml"), "{msg}");
    // Both laws at once is refused too: a lashing has one.
    let both = edited(
        "pretension_kn = 0.0\n",
        "pretension_kn = 0.0\n[lashings.load_elongation]\nelongation_percent = [0, 5]\nforce_kn = [0, 20]\n",
    );
    let e = refused(&both);
    assert_eq!(e.field.as_deref(), Some("lashings[0].load_elongation"), "{e}");
    // A curve that does not increase names the point.
    let bent = edited(
        "stiffness_mn_per_m = 8.0\ndamping_kn_s_per_m = 0.0\nmsl_kn = 98.1\npretension_kn = 0.0\n",
        "damping_kn_s_per_m = 0.0\nmsl_kn = 98.1\npretension_kn = 0.0\n[lashings.load_elongation]\nelongation_percent = [0, 5, 4]\nforce_kn = [0, 20, 30]\n",
    );
    let e = refused(&bent);
    assert_eq!(e.field.as_deref(), Some("lashings[0].load_elongation"), "{e}");
    assert!(e.reason.contains("point 2"), "{e}");
}

#[test]
fn wrong_type_is_refused() {
    let msg = refused(&edited("mass_t = 10.0", "mass_t = \"ten\"")).to_string();
    assert!(msg.contains("invalid type") || msg.contains("expected"), "{msg}");
}

#[test]
fn non_positive_mass_names_field_and_line() {
    let text = edited("mass_t = 2.5", "mass_t = -2.5");
    let e = refused(&text);
    assert_eq!(e.field.as_deref(), Some("trailer.sections[1].mass_t"));
    assert_eq!(e.position.unwrap().0, line_of(&text, "mass_t = -2.5"));
    assert!(e.reason.contains("must be positive"), "{e}");
    let msg = e.to_string();
    assert!(msg.starts_with(&format!("case.toml:{}:", line_of(&text, "mass_t = -2.5"))), "{msg}");
}

#[test]
fn non_positive_stiffness_is_refused() {
    let e = refused(&edited("stiffness_mn_per_m = 8.0", "stiffness_mn_per_m = 0.0"));
    assert_eq!(e.field.as_deref(), Some("lashings[0].stiffness_mn_per_m"));
    let e = refused(&edited("stiffness_mn_per_m = 40.0", "stiffness_mn_per_m = -1.0"));
    assert_eq!(e.field.as_deref(), Some("trailer.supports[0].stiffness_mn_per_m"));
}

#[test]
fn non_finite_numbers_are_refused() {
    for (from, to, field) in [
        ("gm_m = 2.019", "gm_m = nan", "ship.gm_m"),
        ("msl_kn = 98.1", "msl_kn = inf", "lashings[0].msl_kn"),
        ("deck_point_m = [1.5, 1.5, 0.0]", "deck_point_m = [1.5, nan, 0.0]", "lashings[0].deck_point_m[1]"),
    ] {
        let e = refused(&edited(from, to));
        assert_eq!(e.field.as_deref(), Some(field), "{e}");
        assert!(e.reason.contains("finite"), "{e}");
        assert!(e.position.is_some(), "{e}");
    }
}

#[test]
fn a_lashing_that_cannot_be_built_is_refused() {
    // Deck point on the spar end (a spar end low enough, 0.2 m up, for a deck fitting to
    // reach: a deck point 0.85 m up is no deck point at all, refused below).
    let text = edited("deck_point_m = [1.5, 1.5, 0.0]", "deck_point_m = [1.0, 0.9, 0.2]").replacen(
        "spar_below_spine_m = 0.15",
        "spar_below_spine_m = 0.8",
        1,
    );
    let e = refused(&text);
    assert_eq!(e.field.as_deref(), Some("lashings[0].deck_point_m"));
    assert!(e.reason.contains("cannot be built"), "{e}");
    // A deck point off the deck: the fittings stand within 0.3 m of it (issue 13).
    let e = refused(&edited("deck_point_m = [1.5, 1.5, 0.0]", "deck_point_m = [1.0, 0.9, 0.85]"));
    assert_eq!(e.field.as_deref(), Some("lashings[0].deck_point_m[2]"));
    assert!(e.reason.contains("deck fitting"), "{e}");
    // Spar end below the deck.
    let e = refused(&edited("spar_below_spine_m = 0.15", "spar_below_spine_m = 1.5"));
    assert_eq!(e.field.as_deref(), Some("lashings[0].spar_below_spine_m"));
    // A section that does not exist.
    let e = refused(&edited("section = \"spar-1\"", "section = \"spar-9\""));
    assert_eq!(e.field.as_deref(), Some("lashings[0].section"));
    assert!(e.reason.contains("no section named `spar-9`"), "{e}");
}

#[test]
fn a_step_too_large_for_the_stiffest_spring_names_it_and_the_largest_step() {
    let s = Scenario::parse(PAPER_SCENARIO, "case.toml", &["solver.substeps=1".into(), "solver.step_s=0.05".into()])
        .unwrap();
    let e = s.build("case.toml").unwrap_err();
    assert_eq!(e.field.as_deref(), Some("solver.substeps"));
    let msg = e.to_string();
    assert!(msg.contains("too large for the stiffest spring, support 'trestle'"), "{msg}");
    assert!(msg.contains("the largest stable step is"), "{msg}");
    // The largest step it names is stable: rebuilding with the substeps it asks for works.
    let need: usize = msg.rsplit("set solver.substeps to ").next().unwrap().split(' ').next().unwrap().parse().unwrap();
    let ok =
        Scenario::parse(PAPER_SCENARIO, "case.toml", &["solver.step_s=0.05".into(), format!("solver.substeps={need}")])
            .unwrap();
    ok.build("case.toml").expect("the suggested substeps are accepted");
    // A stiffer lashing becomes the stiffest spring.
    let o: Vec<String> =
        (0..8).map(|i| format!("lashings[{i}].stiffness_mn_per_m=800")).chain(["solver.substeps=1".into()]).collect();
    let e = Scenario::parse(PAPER_SCENARIO, "case.toml", &o).unwrap().build("case.toml").unwrap_err();
    assert!(e.to_string().contains("stiffest spring, lashing '"), "{e}");
}

#[test]
fn overrides_change_fields_and_bad_ones_are_refused() {
    let s = Scenario::parse(
        PAPER_SCENARIO,
        "case.toml",
        &["lashings[2].pretension_kn=12.5".into(), "trailer.chassis=flexible".into()],
    )
    .unwrap();
    assert_eq!(s.lashings[2].pretension_kn, 12.5);
    assert_eq!(s.trailer.chassis, lashsim_scenario::Chassis::Flexible);
    let e = Scenario::parse(PAPER_SCENARIO, "case.toml", &["trailer.sections[0].mass_t=-1".into()]).unwrap_err();
    assert_eq!(e.field.as_deref(), Some("trailer.sections[0].mass_t"));
    assert!(e.reason.contains("set by --set"), "{e}");
    let e = Scenario::parse(PAPER_SCENARIO, "case.toml", &["trailer.sections[9].mass_t=1".into()]).unwrap_err();
    assert!(e.reason.contains("no index 9"), "{e}");
    let e = Scenario::parse(PAPER_SCENARIO, "case.toml", &["trailer.spine.colour=3".into()]).unwrap_err();
    assert!(e.reason.contains("unknown field `colour`"), "{e}");
    let e = Scenario::parse(PAPER_SCENARIO, "case.toml", &["novalue".into()]).unwrap_err();
    assert!(e.reason.contains("FIELD=VALUE"), "{e}");
}

#[test]
fn a_position_outside_the_ship_is_refused() {
    let e = refused(&edited("x_over_l = 0.9", "x_over_l = 1.2"));
    assert_eq!(e.field.as_deref(), Some("placement.x_over_l"));
    let e = refused(&edited("deck = \"main\"", "deck = \"poop\""));
    assert!(e.reason.contains("no deck named `poop`"), "{e}");
}

#[test]
fn a_syntax_error_names_the_line() {
    let text = edited("gm_m = 2.019", "gm_m = = 2.019");
    let e = refused(&text);
    assert_eq!(e.position.unwrap().0, line_of(&text, "gm_m = ="), "{e}");
}

const IRREGULAR: &str = "[motion.irregular-sea]\nspectrum = \"jonswap\"\nhs_m = 4.0\ntp_s = 10.0\nheading_deg = 90.0\n";

fn with_motion(block: &str) -> String {
    let start = PAPER_SCENARIO.find("[motion.regular-wave]").unwrap();
    let end = PAPER_SCENARIO[start..].find("\n\n").unwrap() + start;
    format!("{}{}{}", &PAPER_SCENARIO[..start], block, &PAPER_SCENARIO[end..])
}

#[test]
fn every_motion_source_parses() {
    for block in [
        IRREGULAR.to_string(),
        "[motion.decay]\nroll_deg = 10.0\n".to_string(),
        "[motion.harmonic]\nroll = { amplitude_deg = 5.0, period_s = 9.0 }\n".to_string(),
        "[motion.static]\nheel_deg = 5.0\n".to_string(),
    ] {
        let s = Scenario::parse(&with_motion(&block), "case.toml", &[]).unwrap_or_else(|e| panic!("{block}: {e}"));
        s.build("case.toml").unwrap_or_else(|e| panic!("{block}: {e}"));
    }
    // A unit variant is a bare value: `motion = "still"` before the tables, or by --set.
    let s = Scenario::parse(PAPER_SCENARIO, "case.toml", &["motion=still".into()]).unwrap();
    assert_eq!(s.motion, lashsim_scenario::Motion::Still);
}

#[test]
fn a_spectrum_with_non_positive_hs_or_tp_is_refused() {
    for (from, to, field) in [
        ("hs_m = 4.0", "hs_m = 0.0", "motion.irregular-sea.hs_m"),
        ("tp_s = 10.0", "tp_s = -3.0", "motion.irregular-sea.tp_s"),
    ] {
        let text = with_motion(&IRREGULAR.replace(from, to));
        let e = refused(&text);
        assert_eq!(e.field.as_deref(), Some(field), "{e}");
        assert!(e.reason.contains("must be positive"), "{e}");
        assert_eq!(e.position.unwrap().0, line_of(&text, to), "{e}");
    }
}

#[test]
fn motion_files_that_cannot_be_read_are_named() {
    let text = with_motion("[motion.csv]\nfile = \"no-such-motion.csv\"\n");
    let e = Scenario::parse(&text, "case.toml", &[]).unwrap().build("case.toml").unwrap_err();
    assert_eq!(e.field.as_deref(), Some("motion.csv.file"));
    assert!(e.reason.contains("no-such-motion.csv") && e.reason.contains("cannot read"), "{e}");
    let text = with_motion(&format!("{IRREGULAR}rao = {{ file = \"no-such.4\" }}\n"));
    let e = Scenario::parse(&text, "case.toml", &[]).unwrap().build("case.toml").unwrap_err();
    assert_eq!(e.field.as_deref(), Some("motion.irregular-sea.rao.file"));
}

/// A lashing id or support name longer than the run description can carry whole (31 bytes,
/// `lashsim_messages::MAX_NAME_BYTES`) is refused, naming the field; one of exactly 31 bytes
/// (multi-byte characters counted in bytes) is accepted.
#[test]
fn names_longer_than_the_bus_carries_are_refused() {
    let long = "L".repeat(32);
    let msg = refused(&edited("id = \"L1\"", &format!("id = \"{long}\""))).to_string();
    assert!(msg.contains("lashings[0].id") && msg.contains("32 bytes long") && msg.contains("at most 31"), "{msg}");
    let msg = refused(&edited("name = \"trestle\"\nkind", &format!("name = \"{}\"\nkind", "t".repeat(40)))).to_string();
    assert!(msg.contains("trailer.supports[0].name") && msg.contains("40 bytes"), "{msg}");
    // 'é' is two bytes in UTF-8: 15 of them and one letter make 31 bytes, which fit; two
    // letters make 32 (17 characters), which do not: bytes are counted, not characters.
    let fits = format!("L{}", "é".repeat(15));
    assert!(Scenario::parse(&edited("id = \"L1\"", &format!("id = \"{fits}\"")), "case.toml", &[]).is_ok());
    let over = format!("LL{}", "é".repeat(15));
    let msg = refused(&edited("id = \"L1\"", &format!("id = \"{over}\""))).to_string();
    assert!(msg.contains("32 bytes long"), "{msg}");
}

/// The spine's new fields (issue 18): a preset that does not exist, a cutoff that is not a
/// frequency, coordinates that are not a model, and a stiffness that is missing altogether.
#[test]
fn bad_spine_fields_are_refused_with_the_field_and_the_reason() {
    let set = |o: &[&str]| {
        let o: Vec<String> = o.iter().map(|s| s.to_string()).collect();
        Scenario::parse(PAPER_SCENARIO, "case.toml", &o)
    };
    let e = set(&["trailer.spine.preset=\"ipe-999\""]).unwrap_err();
    assert!(e.reason.contains("ipe450-pair") && e.reason.contains("paper-assumed"), "{e}");
    let e = set(&["trailer.spine.coordinates=\"finite-elements\""]).unwrap_err();
    assert!(e.reason.contains("modal") && e.reason.contains("nodal"), "{e}");
    for bad in ["-5", "0", "nan", "0.05"] {
        let e = set(&[&format!("trailer.spine.modes_below_hz={bad}")]).unwrap_err();
        assert_eq!(e.field.as_deref(), Some("trailer.spine.modes_below_hz"), "{bad}: {e}");
        assert!(e.reason.contains("at least 0.1 Hz"), "{e}");
    }
    set(&["trailer.spine.modes_below_hz=inf"]).expect("inf keeps every mode");
    for field in ["bending_stiffness_mn_m2", "lateral_bending_stiffness_mn_m2", "axial_stiffness_mn"] {
        for bad in ["0", "-1", "nan", "1e12"] {
            let e = set(&[&format!("trailer.spine.{field}={bad}")]).unwrap_err();
            assert_eq!(e.field.as_deref(), Some(format!("trailer.spine.{field}").as_str()), "{field}={bad}: {e}");
        }
    }
    // Without the preset, the stiffness must be given.
    let e = refused(&edited("preset = \"ipe450-pair\"", ""));
    assert_eq!(e.field.as_deref(), Some("trailer.spine.bending_stiffness_mn_m2"), "{e}");
    assert!(e.reason.contains("preset"), "{e}");
    // An explicit field wins over the preset; the lateral stiffness falls back to the vertical.
    let s = set(&["trailer.spine.bending_stiffness_mn_m2=300"]).unwrap();
    assert_eq!(s.trailer.spine.bending_stiffness_mn_m2(), Some(300.0));
    assert_eq!(s.trailer.spine.lateral_bending_stiffness_mn_m2(), Some(1044.4), "the preset's lateral");
    let no_preset = edited("preset = \"ipe450-pair\"", "bending_stiffness_mn_m2 = 300.0\naxial_stiffness_mn = 4000.0");
    let s = Scenario::parse(&no_preset, "case.toml", &[]).unwrap();
    assert_eq!(s.trailer.spine.lateral_bending_stiffness_mn_m2(), Some(300.0), "the vertical");
}

/// Issue 31, N18: messages named the wrong field (a pretension of 10³⁰⁸ kN was "the
/// breaking load must be above the pretension of inf kN"), printed numbers in 309 digits, and
/// said that a run of 10³⁰⁸ s "needs inf RK4 substeps". Each now names the field given, with
/// the number as given.
#[test]
fn absurd_numbers_are_named_as_given_in_their_own_field() {
    let set = |o: &str| Scenario::parse(PAPER_SCENARIO, "case.toml", &[o.to_string()]).unwrap_err();
    let e = set("lashings[0].pretension_kn=1e308");
    assert_eq!(e.field.as_deref(), Some("lashings[0].pretension_kn"), "{e}");
    assert!(e.reason.contains("is 1e308 kN: exceeds the lashing's MSL of 98.1 kN"), "{e}");
    let e = set("placement.x_over_l=1e308");
    assert!(e.reason.contains("got 1e308"), "{e}");
    let e = set("solver.duration_s=1e308");
    assert_eq!(e.field.as_deref(), Some("solver.duration_s"), "{e}");
    // 10¹⁰ substeps at 0.01 s a step, one substep each: 10⁸ s.
    assert!(e.reason.contains("1e308 s is too long") && e.reason.contains("at most 100000000 s"), "{e}");
    assert!(!e.reason.contains("inf"), "{e}");
    for o in [
        "lashings[0].pretension_kn=1e308",
        "placement.x_over_l=1e308",
        "solver.duration_s=1e308",
        "motion.regular-wave.period_s=1e300",
    ] {
        let e = set(o).to_string();
        assert!(!e.chars().collect::<Vec<_>>().windows(20).any(|w| w.iter().all(char::is_ascii_digit)), "{o}: {e}");
    }
}
