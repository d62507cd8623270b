//! The prescriptive Cargo Securing Manual check (issue 3).

use lashsim_csm::{CargoUnit, Check, CsmError, Method, Report, check, parse_cargo_unit};
use lashsim_scenario::Scenario;

fn paper(deck: &str) -> Report {
    let unit = Scenario::paper().cargo_unit("paper", Some(deck), Method::Paper).unwrap();
    check(&unit, Method::Paper).unwrap()
}

fn find<'a>(r: &'a Report, name: &str, side: &str) -> &'a Check {
    r.checks.iter().find(|c| c.check == name && c.side == side).unwrap_or_else(|| panic!("no {name} {side}"))
}

/// `x` printed with `decimals` decimals, as the paper prints it.
fn printed(x: f64, decimals: usize) -> String {
    format!("{x:.decimals$}")
}

/// Acceptance 1: every number of the paper's Tables 2, 3 and 4, main and upper deck, at the
/// printed precision.
#[test]
fn paper_method_reproduces_tables_2_to_4() {
    // (deck, Table 2: F_y, μmg, lashings, total, ok; Table 3: F_y·h, bmg, lashings, total, ok;
    //  Table 4: F_x (integer), μ(mg − F_z), lashings (integer), total, ok)
    let rows = [
        (
            "main",
            ["237.2", "88.3", "170.0", "258.3"],
            true,
            ["438.8", "367.9", "359.7", "727.6"],
            true,
            ["108", "-9.4", "170", "160.6"],
            true,
        ),
        (
            "upper",
            ["275.3", "88.3", "170.0", "258.3"],
            false,
            ["509.3", "367.9", "359.7", "727.6"],
            true,
            ["141", "-14.4", "170", "155.6"],
            true,
        ),
    ];
    for (deck, t2, ok2, t3, ok3, t4, ok4) in rows {
        let r = paper(deck);
        // Table 2 prints the lashings' term as 170.1, but its own total 258.3 = 88.3 + 170.0:
        // 4 × (98.1/1.5) × (0.3·sin 45° + cos 45°)·cos 45° = 4 × 65.4 × 0.65 = 170.04.
        let s = find(&r, "transverse sliding", "port");
        assert_eq!(
            [printed(s.demand, 1), printed(s.friction, 1), printed(s.lashing_total, 1), printed(s.capacity, 1)],
            t2,
            "{deck}"
        );
        assert_eq!(s.ok, ok2, "{deck} Table 2 balance");
        let t = find(&r, "transverse tipping", "port");
        assert_eq!(
            [printed(t.demand, 1), printed(t.friction, 1), printed(t.lashing_total, 1), printed(t.capacity, 1)],
            t3,
            "{deck}"
        );
        assert_eq!(t.ok, ok3, "{deck} Table 3 balance");
        for dir in ["forward", "aft"] {
            let l = find(&r, "longitudinal sliding", dir);
            assert_eq!(
                [printed(l.demand, 0), printed(l.friction, 1), printed(l.lashing_total, 0), printed(l.capacity, 1)],
                t4,
                "{deck} {dir}"
            );
            assert_eq!(l.ok, ok4, "{deck} Table 4 balance");
        }
        // The lashing term against the paper's convention written out by hand (45° and 45°,
        // μ = 0.3, CS = MSL/1.5): 4 × (98.1/1.5) × (0.3·sin 45° + cos 45°)·cos 45° = 170.04 kN.
        // Table 2 prints 170.1 here, but its own total, 258.3 = 88.3 + 170.0, agrees with this
        // (checked above, to the printed digit): the 170.1 is the table's misprint.
        let h = std::f64::consts::FRAC_1_SQRT_2;
        // The paper's method rounds each total to the printed decimal, as the paper does.
        let hand: f64 = 4.0 * (98.1 / 1.5) * (0.3 * h + h) * h;
        close(s.lashing_total, (hand * 10.0).round() / 10.0, "Table 2 lashing term");
        // The two sides are symmetric.
        assert_eq!(find(&r, "transverse sliding", "starboard").capacity, s.capacity);
        assert_eq!(find(&r, "transverse tipping", "starboard").capacity, t.capacity);
    }
}

fn unit() -> CargoUnit {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/cargo-unit.toml")).unwrap();
    parse_cargo_unit(&text).unwrap()
}

fn close(a: f64, b: f64, what: &str) {
    assert!((a - b).abs() <= 1e-9 * b.abs().max(1.0), "{what}: {a} vs hand calculation {b}");
}

/// Acceptance 2a: the advanced method against a hand calculation, for the example cargo unit
/// (40 t in the 'tween deck at 0.35 L of a 150 m, 17 kn ship with B/GM 10.5).
#[test]
fn advanced_method_matches_a_hand_calculation() {
    let r = check(&unit(), Method::Advanced).unwrap();
    // Table 6, 'tween deck: a_y at 0.3 L is 5.5 and at 0.4 L 5.4, so at 0.35 L 5.45;
    // a_z 5.0 and 4.3, so 4.65; a_x 2.0.
    let (ax, ay, az) = (2.0, 5.45, 4.65);
    // Table 7, L = 150 m between 140 and 160: at 15 kn (0.80 + 0.73)/2 = 0.765,
    // at 18 kn (0.89 + 0.82)/2 = 0.855; at 17 kn 0.765 + (0.855 − 0.765)·2/3 = 0.825.
    let f_ls = 0.825;
    // Table 8, 'tween deck, B/GM = 21/2 = 10.5 between 10 (1.09) and 11 (1.06): 1.075.
    let f_bgm = 1.075;
    close(r.loads.length_speed_factor.unwrap(), f_ls, "length-speed factor");
    close(r.loads.b_gm_factor, f_bgm, "B/GM factor");
    // §7.2: a_y × both, a_x and a_z × the length–speed factor; no wind or sloshing below deck.
    let m = 40.0;
    let (fx, fy, fz) = (m * ax * f_ls, m * ay * f_ls * f_bgm, m * az * f_ls);
    close(r.forces_kn.x, fx, "F_x");
    close(r.forces_kn.y, fy, "F_y");
    close(r.forces_kn.z, fz, "F_z");
    close(r.forces_kn.y, 193.33875, "F_y by hand"); // 40 × 5.45 × 0.825 × 1.075 = 193.33875 kN
    // CS = MSL/1.5; P1's MSL is 50 % of its 200 kN breaking load (chain).
    let (cs_p, cs_s) = (100.0 / 1.5, 80.0 / 1.5);
    let f = |a: f64| 0.3 * a.to_radians().sin() + a.to_radians().cos();
    let weight = m * 9.81;
    // Transverse sliding to starboard, held by the port lashings: P2 at 65° does not count.
    let s = find(&r, "transverse sliding", "port");
    close(s.friction, 0.3 * weight, "μ·m·g");
    close(s.capacity, 0.3 * weight + cs_p * f(30.0), "port sliding capacity");
    assert!(!s.lashings[1].counted && s.lashings[1].term == 0.0);
    assert!(!s.ok, "117.72 + 67.74 = 185.46 kN < 193.34 kN");
    let s = find(&r, "transverse sliding", "starboard");
    close(s.capacity, 0.3 * weight + cs_s * (f(40.0) + f(35.0)), "starboard sliding capacity");
    assert!(s.ok);
    // Transverse tipping: F_y·a against b·m·g + Σ CS·c (no angle limit).
    let t = find(&r, "transverse tipping", "port");
    close(t.demand, fy * 1.6, "tipping moment");
    close(t.capacity, 1.2 * weight + cs_p * (2.2 + 2.4), "port tipping capacity");
    let t = find(&r, "transverse tipping", "starboard");
    close(t.capacity, 1.2 * weight + cs_s * (2.0 + 2.1), "starboard tipping capacity");
    // Longitudinal sliding: μ(m·g − F_z) + Σ CS·f of the lashings pulling the other way.
    let fw = find(&r, "longitudinal sliding", "forward");
    close(fw.friction, 0.3 * (weight - fz), "μ(mg − F_z)");
    close(fw.capacity, 0.3 * (weight - fz) + cs_s * f(35.0), "forward: P2 too steep, S2 counts");
    let aft = find(&r, "longitudinal sliding", "aft");
    close(aft.capacity, 0.3 * (weight - fz) + cs_p * f(30.0) + cs_s * f(40.0), "aft: P1 and S1");
    // Rule of thumb: port MSL 100 kN (P2 too steep) and starboard 160 kN against 392.4 kN.
    assert!(r.rule_of_thumb.iter().all(|c| !c.ok));
    close(r.rule_of_thumb[0].capacity, 100.0, "port MSL");
}

/// Acceptance 2b: the alternative method against a hand calculation, same unit.
#[test]
fn alternative_method_matches_a_hand_calculation() {
    let r = check(&unit(), Method::Alternative).unwrap();
    let m = 40.0;
    let weight = m * 9.81;
    let fz = m * 4.65 * 0.825;
    // §7.3: CS = MSL/1.35; f_y = μ sin α + cos α cos β, f_x = μ sin α + cos α sin β.
    let (cs_p, cs_s) = (100.0 / 1.35, 80.0 / 1.35);
    let fy = |a: f64, b: f64| 0.3 * a.to_radians().sin() + a.to_radians().cos() * b.to_radians().cos();
    let fx = |a: f64, b: f64| 0.3 * a.to_radians().sin() + a.to_radians().cos() * b.to_radians().sin();
    // By hand: f_y(30°, 20°) = 0.15 + 0.866025 × 0.939693 = 0.963798.
    let s = find(&r, "transverse sliding", "port");
    close(s.capacity, 0.3 * weight + cs_p * (fy(30.0, 20.0) + fy(65.0, 10.0)), "port sliding (P2 counts here)");
    assert!(s.ok);
    let s = find(&r, "transverse sliding", "starboard");
    close(s.capacity, 0.3 * weight + cs_s * (fy(40.0, 30.0) + fy(35.0, 25.0)), "starboard sliding");
    // Tipping: 0.9 × Σ CS·c.
    let t = find(&r, "transverse tipping", "port");
    close(t.capacity, 1.2 * weight + 0.9 * cs_p * (2.2 + 2.4), "port tipping");
    let fw = find(&r, "longitudinal sliding", "forward");
    close(fw.capacity, 0.3 * (weight - fz) + cs_p * fx(65.0, 10.0) + cs_s * fx(35.0, 25.0), "forward sliding");
    let aft = find(&r, "longitudinal sliding", "aft");
    close(aft.capacity, 0.3 * (weight - fz) + cs_p * fx(30.0, 20.0) + cs_s * fx(40.0, 30.0), "aft sliding");
}

/// The advanced method on the paper's case (for the README): its transverse demand is larger
/// than the paper's, since it applies Table 7's length–speed factor (1.227 for 111.8 m at
/// 24 kn) that the paper leaves out. On the enclosed main deck (no wind, no sloshing) both
/// hold transverse sliding; `wind_and_sloshing_follow_the_deck` shows the exposed case.
#[test]
fn advanced_method_on_the_papers_case_is_stricter_than_the_papers() {
    let s = Scenario::paper();
    let adv = check(&s.cargo_unit("paper", Some("main"), Method::Advanced).unwrap(), Method::Advanced).unwrap();
    let pap = paper("main");
    assert!(adv.forces_kn.y > 1.2 * pap.forces_kn.y, "{} vs {}", adv.forces_kn.y, pap.forces_kn.y);
    assert!(find(&adv, "transverse sliding", "port").ok);
    assert!(find(&pap, "transverse sliding", "port").ok);
}

fn edited(from: &str, to: &str) -> Result<CargoUnit, CsmError> {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/cargo-unit.toml")).unwrap();
    assert!(text.contains(from), "{from}");
    parse_cargo_unit(&text.replacen(from, to, 1))
}

fn refused_field(r: Result<CargoUnit, CsmError>) -> String {
    match r {
        Err(CsmError::Field { field, reason }) => format!("{field}: {reason}"),
        Err(CsmError::OutOfTable { .. }) => panic!("unexpected table error"),
        Ok(_) => panic!("accepted bad input"),
    }
}

/// Acceptance 4: bad input is refused with the field and the reason.
#[test]
fn bad_input_is_refused_with_field_and_reason() {
    let e = refused_field(edited("mass_t = 40.0", "mass_t = -40.0"));
    assert!(e.starts_with("cargo.mass_t: must be positive"), "{e}");
    let e = refused_field(edited("vertical_angle_deg = 30.0", "vertical_angle_deg = 95.0"));
    assert!(e.starts_with("lashings[0].vertical_angle_deg: must be within −90..90°"), "{e}");
    let e = refused_field(edited("side = \"port\"\ndirection = \"forward\"", "direction = \"forward\""));
    assert!(e.starts_with("lashings[0].side: missing"), "{e}");
    let e = refused_field(edited("x_over_l = 0.35", "x_over_l = 1.35"));
    assert!(e.starts_with("stowage.x_over_l: must be within 0..1"), "{e}");
    let e = refused_field(edited("mass_t = 40.0", "mas_t = 40.0"));
    assert!(e.contains("unknown field `mas_t`") && e.starts_with("line "), "{e}");
    // Every lashing on one side: the other side is unsecured.
    let e = refused_field(edited("side = \"starboard\"", "side = \"port\"").and_then(|_| {
        let text =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/cargo-unit.toml")).unwrap();
        parse_cargo_unit(&text.replace("side = \"starboard\"", "side = \"port\""))
    }));
    assert!(e.contains("no lashing on the starboard side"), "{e}");
    // Issue 31 (N5): the first lashing's block given again (the same id) is refused, not
    // credited twice; the ship's dimensions are held to what a ship can have.
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/cargo-unit.toml")).unwrap();
    let first = text.find("[[lashings]]").unwrap();
    let second = first + 1 + text[first + 1..].find("[[lashings]]").unwrap();
    let twice = format!("{}{}", text, &text[first..second]);
    let e = refused_field(parse_cargo_unit(&twice));
    assert!(e.starts_with("lashings[") && e.contains("\"P1\" is the id of lashings[0] too"), "{e}");
    let e = refused_field(edited("breadth_m = 21.0", "breadth_m = 1e308"));
    assert!(e.starts_with("ship.breadth_m: must be within 2 to 80, got 1e308"), "{e}");
    let e = refused_field(edited("gm_m = 2.0 ", "gm_m = 0.0 "));
    assert!(e.starts_with("ship.gm_m: must be within 0.01 to 30"), "{e}");
}

#[test]
fn arguments_outside_the_tables_are_errors_unless_extrapolation_is_asked_for() {
    let u = edited("speed_kn = 17.0", "speed_kn = 32.0").unwrap();
    match check(&u, Method::Advanced) {
        Err(CsmError::OutOfTable { field, table, range, .. }) => {
            assert_eq!(field, "ship.speed_kn");
            assert!(table.contains("Table 7"));
            assert_eq!(range, (9.0, 30.0));
        }
        other => panic!("{other:?}"),
    }
    let msg = check(&u, Method::Advanced).unwrap_err().to_string();
    assert!(msg.contains("Table 7") && msg.contains("9 to 30") && msg.contains("extrapolate"), "{msg}");
    let u = edited("length_bp_m = 150.0", "length_bp_m = 240.0").unwrap();
    assert!(check(&u, Method::Advanced).unwrap_err().to_string().contains("ship.length_bp_m"));
    let u = edited("gm_m = 2.0", "gm_m = 4.0").unwrap(); // B/GM 5.25 < 7
    assert!(check(&u, Method::Advanced).unwrap_err().to_string().contains("Table 8"));
    // With extrapolation: Table 7 continued linearly beyond 30 kn.
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/cargo-unit.toml")).unwrap();
    let r = check(
        &parse_cargo_unit(
            &text.replace("extrapolate = false", "extrapolate = true").replace("speed_kn = 17.0", "speed_kn = 33.0"),
        )
        .unwrap(),
        Method::Advanced,
    )
    .unwrap();
    // At 150 m: 30 kn gives (1.25 + 1.14)/2 = 1.195, 27 kn (1.16 + 1.06)/2 = 1.11; at 33 kn
    // 1.195 + (1.195 − 1.11) = 1.28.
    close(r.loads.length_speed_factor.unwrap(), 1.28, "extrapolated Table 7");
}

/// Issue 14: Table 7 as the paper prints it has rows for 27 and 30 kn, which lashsim left out
/// (it refused a 27 kn ship). Read by hand from the paper's Table 7 at 150 m, between the
/// 140 and 160 m columns: 27 kn (1.16 + 1.06)/2 = 1.11, 30 kn (1.25 + 1.14)/2 = 1.195; and
/// 28.5 kn halfway between, 1.1525.
#[test]
fn table_7_has_the_papers_27_and_30_knot_rows() {
    for (speed, want) in [("27.0", 1.11), ("30.0", 1.195), ("28.5", 1.1525)] {
        let u = edited("speed_kn = 17.0", &format!("speed_kn = {speed}")).unwrap();
        let r = check(&u, Method::Advanced).unwrap();
        close(r.loads.length_speed_factor.unwrap(), want, &format!("Table 7 at {speed} kn"));
    }
}

/// Issue 14: wind and sea sloshing follow the deck. The paper's trailer stands on the main
/// deck of a Ro/Ro ferry, an enclosed vehicle deck: no wind, no sloshing, and its transverse
/// sliding holds with 30.8 kN to spare. The same trailer, exposed, carries the Code's two
/// pressures on top (Annex 13 §7.1: wind 1 kN/m² on the side, sea sloshing 1 kN/m² on the side
/// up to 2 m above the deck), by hand on the trailer's 12.5 m × 4 m side:
/// 1 × 12.5 × 4 + 1 × 12.5 × 2 = 50 + 25 = 75 kN more demand.
#[test]
fn wind_and_sloshing_follow_the_deck() {
    let advanced = |overrides: &[&str], deck: &str| {
        let o: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
        let s = Scenario::parse(lashsim_scenario::PAPER_SCENARIO, "paper", &o).unwrap();
        check(&s.cargo_unit("paper", Some(deck), Method::Advanced).unwrap(), Method::Advanced).unwrap()
    };
    let enclosed = advanced(&[], "main");
    let sliding = find(&enclosed, "transverse sliding", "port");
    assert!(sliding.ok, "{sliding:?}");
    assert!((sliding.margin - 30.8).abs() < 0.05, "margin {}", sliding.margin);
    let exposed = advanced(&["csm.weather_exposed=true"], "main");
    let e = find(&exposed, "transverse sliding", "port");
    let hand = 1.0 * 12.5 * 4.0 + 1.0 * 12.5 * 2.0;
    assert!((e.demand - sliding.demand - hand).abs() < 1e-9, "{} − {} vs {hand}", e.demand, sliding.demand);
    assert!(!e.ok);
    // The upper deck is open: the check there adds them without being told.
    // (wind_kn is (x, y): 1 kN/m² on the 12.5 m × 4 m side transversely.)
    let upper = advanced(&[], "upper");
    assert_eq!(upper.loads.wind_kn[1], 1.0 * 12.5 * 4.0);
    assert_eq!(enclosed.loads.wind_kn[1], 0.0);
    // A deck that does not say is refused, naming the field.
    let s =
        Scenario::parse(lashsim_scenario::PAPER_SCENARIO, "paper", &["ship.decks[0].weather_exposed=nothing".into()]);
    assert!(s.is_err());
    let text = lashsim_scenario::PAPER_SCENARIO.replace("weather_exposed = false\n", "");
    let s = Scenario::parse(&text, "paper", &[]).unwrap();
    let err = s.cargo_unit("paper", Some("main"), Method::Advanced).unwrap_err();
    assert_eq!(err.field.as_deref(), Some("ship.decks[0].weather_exposed"), "{err}");
}

/// Issue 14: a study that runs the ship slower through the waves (the heading study at 0 kn)
/// still checks the arrangement at the service speed Table 7 is read at,
/// `csm.service_speed_kn`: the paper's ship at 0 kn with a 24 kn service speed gets exactly the
/// 24 kn check, Table 7's 1.2274 at 111.8 m ((1.31·8.2 + 1.17·11.8)/20, by hand from the row).
/// Without it a 0 kn ship is outside Table 7; a service speed outside the table is refused by
/// name.
#[test]
fn the_check_reads_table_7_at_the_service_speed() {
    let unit = |o: &[&str]| {
        let o: Vec<String> = o.iter().map(|s| s.to_string()).collect();
        Scenario::parse(lashsim_scenario::PAPER_SCENARIO, "paper", &o)
            .and_then(|s| s.cargo_unit("paper", None, Method::Advanced))
    };
    let service = check(&unit(&["ship.speed_kn=0", "csm.service_speed_kn=24"]).unwrap(), Method::Advanced).unwrap();
    let paper = check(&unit(&[]).unwrap(), Method::Advanced).unwrap();
    close(service.loads.length_speed_factor.unwrap(), (1.31 * 8.2 + 1.17 * 11.8) / 20.0, "Table 7 at 24 kn");
    assert_eq!(service.loads.length_speed_factor, paper.loads.length_speed_factor);
    let slow = unit(&["ship.speed_kn=0"]).unwrap();
    assert!(check(&slow, Method::Advanced).unwrap_err().to_string().contains("Table 7"));
    for bad in ["-5", "nan", "1e300", "8"] {
        let e = unit(&[&format!("csm.service_speed_kn={bad}")]).unwrap_err().to_string();
        assert!(e.contains("csm.service_speed_kn") && e.contains("9 to 30 kn"), "{bad}: {e}");
    }
}

/// Issue 14: the advanced method assumes lashings close to the transverse direction (Annex 13
/// §7.2, remarks on the balance of forces: beyond 30° off transverse, excluding the lashing
/// from transverse sliding is to be considered). The paper's chains run from the spar end,
/// 0.9 m out, to a deck point 1.5 m out and 0.5 m along: 0.6 m across and 0.5 m along, so
/// atan(0.5/0.6) = 39.81° off transverse, by hand. Every one of the eight is flagged; a chain
/// moved to 0.1 m along (atan(0.1/0.6) = 9.46°) is not; the alternative method, which resolves
/// each angle, flags none.
#[test]
fn lashings_far_off_transverse_are_outside_the_advanced_method() {
    let unit = |o: &[&str]| {
        let o: Vec<String> = o.iter().map(|s| s.to_string()).collect();
        Scenario::parse(lashsim_scenario::PAPER_SCENARIO, "paper", &o)
            .unwrap()
            .cargo_unit("paper", None, Method::Advanced)
            .unwrap()
    };
    let u = unit(&[]);
    for l in &u.lashings {
        close(l.horizontal_angle_deg.abs(), (0.5f64 / 0.6).atan().to_degrees(), &l.id);
    }
    let w = check(&u, Method::Advanced).unwrap().warnings;
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("8 of 8") && w[0].contains("Annex 13 §7.2") && w[0].contains("--method alternative"),
        "{w:?}"
    );
    assert!(check(&u, Method::Alternative).unwrap().warnings.is_empty());
    let w = check(&unit(&["lashings[0].deck_point_m=[1.1, 1.5, 0.0]"]), Method::Advanced).unwrap().warnings;
    assert!(w[0].contains("7 of 8") && !w[0].contains("L1 "), "{w:?}");
}

fn with_tables(u: &CargoUnit, t: lashsim_csm::Tables) -> CargoUnit {
    let mut u = u.clone();
    u.tables = t;
    u
}

fn factors_of(c: &Check) -> Vec<(String, f64, bool)> {
    c.lashings.iter().map(|t| (t.id.clone(), t.factor, t.counted)).collect()
}

/// Issue 14, printed tables: an approved manual computed by hand reads each lashing's factor
/// from the Code's table, "using the nearest tabular value for α and β" (Annex 13 §7.3.4),
/// to the two decimals printed. The expected entries are worked by hand from the Code's
/// formulae at the tabular angles (sin/cos to six places):
/// - f(μ 0.3, α 30°) = 0.3 × 0.5 + 0.866025 = 1.016025, printed 1.02;
/// - f(0.3, 40°) = 0.3 × 0.642788 + 0.766044 = 0.958880, printed 0.96;
/// - α 35° is half-way between 30° and 40°: the smaller entry, 0.96;
/// - f_y(0.3, 30°, 20°) = 0.15 + 0.866025 × 0.939693 = 0.963798, printed 0.96;
/// - f_y(0.3, 40°, 30°) = 0.192836 + 0.766044 × 0.866025 = 0.192836 + 0.663414 = 0.856250,
///   printed 0.86;
/// - α 65° between 60° and 70°, β 10°: f_y(60°, 10°) = 0.259808 + 0.5 × 0.984808 = 0.752212
///   (0.75) and f_y(70°, 10°) = 0.281908 + 0.342020 × 0.984808 = 0.618725 (0.62): 0.62;
/// - α 35°, β 25° (half-way in both): f_y 0.96 (30°, 20°), 0.90 (30°, 30°: 0.15 + 0.75),
///   0.91 (40°, 20°: 0.192836 + 0.719846 = 0.912682) and 0.86 (40°, 30°): 0.86;
/// - f_x(0.3, 30°, 20°) = 0.15 + 0.866025 × 0.342020 = 0.446198, printed 0.45;
/// - f_x(0.3, 40°, 30°) = 0.192836 + 0.766044 × 0.5 = 0.575858, printed 0.58;
/// - α 65°, β 10°: f_x(60°) = 0.259808 + 0.5 × 0.173648 = 0.346632 (0.35), f_x(70°) =
///   0.281908 + 0.342020 × 0.173648 = 0.341299 (0.34): 0.34;
/// - α 35°, β 25°: f_x 0.45 (30°, 20°), 0.58 (30°, 30°), 0.45 (40°, 20°: 0.192836 + 0.262003),
///   0.58 (40°, 30°): 0.45.
#[test]
fn printed_tables_read_the_codes_entries_at_the_nearest_angles() {
    use lashsim_csm::Tables;
    let u = with_tables(&unit(), Tables::Printed);
    let weight = 40.0 * 9.81;

    let adv = check(&u, Method::Advanced).unwrap();
    assert_eq!(adv.tables, Tables::Printed);
    let s = find(&adv, "transverse sliding", "port");
    assert_eq!(factors_of(s), [("P1".into(), 1.02, true), ("P2".into(), 0.62, false)]);
    close(s.capacity, 0.3 * weight + 100.0 / 1.5 * 1.02, "port sliding, printed");
    let s = find(&adv, "transverse sliding", "starboard");
    assert_eq!(factors_of(s), [("S1".into(), 0.96, true), ("S2".into(), 0.96, true)]);
    close(s.capacity, 0.3 * weight + 80.0 / 1.5 * (0.96 + 0.96), "starboard sliding, printed");
    let entry = s.lashings[1].table.as_deref().unwrap();
    assert!(entry.contains("α 40°") && entry.contains("half-way"), "{entry}");
    assert_eq!(
        factors_of(find(&adv, "longitudinal sliding", "aft")),
        [("P1".into(), 1.02, true), ("S1".into(), 0.96, true)]
    );
    // Tipping levers are not table values: the tipping balances are those of the exact check.
    let exact = check(&unit(), Method::Advanced).unwrap();
    assert_eq!(find(&adv, "transverse tipping", "port"), find(&exact, "transverse tipping", "port"));

    let alt = check(&u, Method::Alternative).unwrap();
    assert_eq!(
        factors_of(find(&alt, "transverse sliding", "port")),
        [("P1".into(), 0.96, true), ("P2".into(), 0.62, true)]
    );
    assert_eq!(
        factors_of(find(&alt, "transverse sliding", "starboard")),
        [("S1".into(), 0.86, true), ("S2".into(), 0.86, true)]
    );
    assert_eq!(
        factors_of(find(&alt, "longitudinal sliding", "forward")),
        [("P2".into(), 0.34, true), ("S2".into(), 0.45, true)]
    );
    assert_eq!(
        factors_of(find(&alt, "longitudinal sliding", "aft")),
        [("P1".into(), 0.45, true), ("S1".into(), 0.58, true)]
    );
    close(
        find(&alt, "transverse sliding", "starboard").capacity,
        0.3 * weight + 80.0 / 1.35 * 1.72,
        "alternative, printed",
    );

    // Interpolated between the printed entries ("may be used", §7.3.4): S2 at α 35° is
    // (1.02 + 0.96)/2 = 0.99 in the advanced method.
    let int = check(&with_tables(&unit(), Tables::Interpolated), Method::Advanced).unwrap();
    let s2 = &find(&int, "transverse sliding", "starboard").lashings[1];
    close(s2.factor, 0.99, "f interpolated at α 35°");
    assert!(s2.table.as_deref().unwrap().contains("interpolated"), "{s2:?}");
}

/// Issue 14, printed tables on the paper's case. The chains' vertical angle comes from the
/// geometry (between 45° and 55°, so the nearest tabular angle is 50°) and each is credited
/// f(0.3, 50°) = 0.3 × 0.766044 + 0.642788 = 0.872601, printed 0.87, where the exact formula
/// gives about 0.898. Each of the four lashings on a side then loses CS × (0.898 − 0.87),
/// about 1.8 kN, so the +30.8 kN margin of transverse sliding falls by about 7 kN. On the
/// tabular grid itself the only difference is the rounding, at most 0.005 × CS per lashing.
#[test]
fn printed_tables_on_the_papers_case() {
    use lashsim_csm::Tables;
    let u = Scenario::paper().cargo_unit("paper", Some("main"), Method::Advanced).unwrap();
    for l in &u.lashings {
        assert!((45.0..55.0).contains(&l.vertical_angle_deg), "{}: α {}", l.id, l.vertical_angle_deg);
    }
    let exact = check(&u, Method::Advanced).unwrap();
    let printed = check(&with_tables(&u, Tables::Printed), Method::Advanced).unwrap();
    let (e, p) = (find(&exact, "transverse sliding", "port"), find(&printed, "transverse sliding", "port"));
    for t in &p.lashings {
        assert_eq!(t.factor, 0.87, "{t:?}");
    }
    let loss: f64 = e.lashings.iter().map(|t| t.cs_kn * (t.factor - 0.87)).sum();
    close(e.margin - p.margin, loss, "margin lost to the tabular angle and the rounding");
    assert!((5.0..10.0).contains(&loss), "{loss}");

    // Every lashing on the grid (α 50°, β 40°): only the two-decimal rounding differs.
    let mut on_grid = u.clone();
    for l in &mut on_grid.lashings {
        l.vertical_angle_deg = 50.0;
        l.horizontal_angle_deg = 40.0f64.copysign(l.horizontal_angle_deg);
    }
    for m in [Method::Advanced, Method::Alternative] {
        let e = check(&on_grid, m).unwrap();
        let p = check(&with_tables(&on_grid, Tables::Printed), m).unwrap();
        for (ce, cp) in e.checks.iter().zip(&p.checks) {
            let bound: f64 = ce.lashings.iter().map(|t| 0.005 * t.cs_kn).sum();
            assert!(
                (ce.capacity - cp.capacity).abs() <= bound + 1e-9,
                "{m} {} {}: {} vs {}",
                ce.check,
                ce.side,
                ce.capacity,
                cp.capacity
            );
        }
    }
}

/// What the printed tables cannot give is refused, naming the field and the reason: a
/// friction coefficient the Code has no set of figures for (§7.3.4 lists 0.4, 0.3, 0.2, 0.1
/// and 0), a vertical angle below the table's −30°, and the paper's convention, which does not
/// read the Code's tables.
#[test]
fn printed_tables_refuse_what_they_do_not_tabulate() {
    use lashsim_csm::{Tables, validate};
    let mut u = unit();
    u.cargo.friction = 0.35;
    let e = refused_field(validate(&with_tables(&u, Tables::Printed)).map(|_| u.clone()));
    assert!(
        e.starts_with("cargo.friction_coefficient") && e.contains("0.4, 0.3, 0.2, 0.1 and 0") && e.contains("0.35"),
        "{e}"
    );
    let mut u = unit();
    u.lashings[1].vertical_angle_deg = -40.0;
    assert!(validate(&u).is_ok(), "the exact formulae take any angle");
    let e = refused_field(validate(&with_tables(&u, Tables::Printed)).map(|_| u.clone()));
    assert!(e.starts_with("lashings[1].vertical_angle_deg") && e.contains("-30"), "{e}");
    let paper = Scenario::paper().cargo_unit("paper", Some("main"), Method::Paper).unwrap();
    let e = check(&with_tables(&paper, Tables::Printed), Method::Paper).unwrap_err().to_string();
    assert!(e.contains("tables") && e.contains("paper"), "{e}");
    // In a file: a known name is taken, another is refused with the names there are.
    assert_eq!(unit().tables, Tables::Exact);
    let printed = edited("tables = \"exact\"", "tables = \"printed\"").unwrap();
    assert_eq!(printed.tables, Tables::Printed);
    let e = edited("tables = \"exact\"", "tables = \"rounded\"").unwrap_err().to_string();
    assert!(e.contains("rounded") && e.contains("printed"), "{e}");
}

/// Issue 14, the 'tween-deck B/GM factor: lashsim keeps the paper's printed 1.00 at B/GM 12
/// (the Code's text was not to be had), and says so wherever that entry is read, B/GM
/// between 11 and 13 on the 'tween deck: the row 1.26, 1.19, 1.14, 1.09, 1.06, 1.00, 1.00
/// drops 0.06 into 12 and nothing into 13, where every other row of Table 8 falls smoothly.
#[test]
fn the_tween_deck_entry_at_b_gm_12_is_flagged_where_it_is_read() {
    let at = |gm: f64| {
        let mut u = unit();
        u.ship.gm_m = gm;
        check(&u, Method::Advanced).unwrap().notes
    };
    let flagged = |n: &[String]| n.iter().any(|n| n.contains("'tween-deck entry at 12") && n.contains("1.03"));
    assert!(!flagged(&at(2.0)), "B/GM 10.5 reads 1.09..1.06");
    assert!(flagged(&at(21.0 / 12.0)), "B/GM 12");
    assert!(flagged(&at(21.0 / 11.5)), "B/GM 11.5 interpolates towards it");
    assert!(!flagged(&at(21.0 / 13.5)), "B/GM 13.5 is 1.00 in every row");
    // Other levels read their own rows.
    let mut u = unit();
    u.ship.gm_m = 21.0 / 12.0;
    u.stowage.level = lashsim_csm::Level::LowerHold;
    assert!(!flagged(&check(&u, Method::Advanced).unwrap().notes));
}
