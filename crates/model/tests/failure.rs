//! Issue 17: lashings that part, cargo that slides or tips. Each expected value comes from
//! something other than the code under test: the unbroken run's own record, a conservation
//! law, or a hand calculation on the trailer's geometry.

mod common;

use std::ops::ControlFlow;

use common::paper;

use lashsim_run::{Finished, run_until};

use lashsim_model::{EventKind, Simulator};

use lashsim_scenario::{Built, Motion, StaticMotion};

use lashsim_seakeeping::ShipMotion;

/// Every step's lashing tensions and the run's end.
fn tensions(built: &Built) -> (Vec<f64>, Vec<Vec<f64>>, Finished) {
    let (mut t, mut v) = (Vec::new(), Vec::new());
    let f = run_until(built, built.steps, |s| {
        let out = s.out;
        t.push(out.t);
        v.push(out.lashings.iter().map(|l| l.tension).collect());
        ControlFlow::Continue(())
    })
    .unwrap();
    (t, v, f)
}

/// Acceptance 1: a lashing (L3, port) whose breaking load is just below the peak it reaches
/// unbroken parts at the first crossing; up to that instant the run is the unbroken run bit for bit; the
/// parting time agrees with the crossing interpolated in the unbroken run's record; after it the
/// lashing carries nothing and its neighbours carry more.
#[test]
fn a_lashing_parts_at_its_first_crossing_of_the_breaking_load() {
    let base = ["solver.duration_s=140", "lashings[2].msl_kn=10"];
    let (t, unbroken, _) = tensions(&paper(&base));
    let peak = unbroken.iter().map(|v| v[2]).fold(0.0, f64::max);
    let breaking = 0.97 * peak;
    let set = format!("lashings[2].breaking_load_kn={}", breaking / 1e3);
    let mut o = base.to_vec();
    o.push(&set);
    let (t2, broken, f) = tensions(&paper(&o));
    // The crossing, interpolated linearly between the unbroken run's samples.
    let k = unbroken.iter().position(|v| v[2] >= breaking).expect("the unbroken run crosses it");
    let (a, b) = (unbroken[k - 1][2], unbroken[k][2]);
    let crossing = t[k - 1] + (breaking - a) / (b - a) * (t[k] - t[k - 1]);
    let parted: Vec<_> = f.outcome.events.iter().filter(|e| e.kind == EventKind::LashingParted).collect();
    assert_eq!(parted.len(), 1, "{parted:?}");
    let (tp, tension) = (parted[0].t, parted[0].value);
    eprintln!(
        "L3 parts at {tp:.6} s at {tension:.1} N; the unbroken record crosses {breaking:.1} N at {crossing:.6} s"
    );
    assert_eq!(parted[0].index, 2);
    // The step is 0.01 s; the interpolation's own error, near a peak, is a fraction of it.
    assert!((tp - crossing).abs() < 2e-3, "parted at {tp} s, the record crosses at {crossing} s");
    assert!(tension >= breaking && tension < breaking * (1.0 + 1e-9), "{tension} N against {breaking} N");
    assert!(tp > t[k - 1] && tp <= t[k], "in the step where the record crosses");
    for i in 0..k {
        assert_eq!(broken[i], unbroken[i], "step {i} at {} s, before the parting, differs", t2[i]);
    }
    let after = |run: &[Vec<f64>], l: usize| run[k..].iter().map(|v| v[l]).fold(0.0, f64::max);
    assert_eq!(after(&broken, 2), 0.0, "a parted lashing carries nothing");
    // The other port lashings take the load it no longer carries (measured: L1, L2 and L4
    // 1.83, 1.93 and 1.62 times their unbroken peaks after the parting).
    let rise: Vec<f64> = (0..8).map(|l| after(&broken, l) / after(&unbroken, l)).collect();
    eprintln!("peaks after the parting, against the unbroken run: {rise:.3?}");
    assert!([0, 1, 3].iter().all(|&l| rise[l] > 1.2), "{rise:?}");
}

/// Acceptance 2: parting makes no impulse. With damping and friction off, the energy just
/// after the parting equals the energy just before, less what the parted lashing stored:
/// `T²/(2K)` at tension T = its breaking load, for a linear lashing of stiffness K.
#[test]
fn parting_releases_exactly_the_energy_the_lashing_stored() {
    let mut o = common::conservative("rigid", 16, 30.0);
    o.push("solver.duration_s=2".into());
    let probe = |extra: Option<f64>| {
        let mut o = o.clone();
        if let Some(b) = extra {
            o.push("lashings[0].msl_kn=40".into());
            o.push(format!("lashings[0].breaking_load_kn={b}"));
        }
        let refs: Vec<&str> = o.iter().map(String::as_str).collect();
        let built = paper(&refs);
        let mut sim = Simulator::new(built.model.clone());
        common::kicked(&mut sim, 0.05);
        let still = ShipMotion::still(0.0);
        let mut energy = vec![sim.model().energy(sim.state(), &still)];
        let mut peak = 0.0f64;
        let mut out = lashsim_model::Outputs::new(&built.model);
        for k in 0..200u64 {
            let (a, b) = (ShipMotion::still(k as f64 * built.step), ShipMotion::still((k + 1) as f64 * built.step));
            sim.advance(&a, &b, built.substeps).unwrap();
            energy.push(sim.model().energy(sim.state(), &still));
            sim.outputs(&b, &mut out);
            peak = peak.max(out.lashings[0].tension);
        }
        (energy, peak, sim.parted().to_vec())
    };
    let (e_whole, peak, none) = probe(None);
    assert!(none.is_empty());
    let breaking_kn = 0.9 * peak / 1e3;
    let (e, _, parted) = probe(Some(breaking_kn));
    assert_eq!(parted.len(), 1, "{parted:?}");
    let (_, tp, tension) = parted[0];
    let k = (tp / 0.01).ceil() as usize; // the first sample after the parting
    let stored = tension * tension / (2.0 * 8e6); // K = 8 MN/m, the paper's chain
    let drift = e_whole.windows(2).map(|w| (w[1] - w[0]).abs()).fold(0.0, f64::max);
    let jump = e[k - 1] - e[k];
    eprintln!(
        "parted at {tp:.5} s at {tension:.0} N: energy fell {jump:.4} J across it; the lashing stored {stored:.4} J; an unbroken step drifts {drift:.2e} J"
    );
    assert!((jump - stored).abs() < 1e-3 * stored, "energy fell by {jump} J, the lashing stored {stored} J");
    // And before the parting the energy is the unbroken run's.
    assert_eq!(e[..k], e_whole[..k]);
}

/// The paper's trailer with no lashings, standing on a deck that heels slowly from level to
/// `heel_deg` over `ramp_s`, with the supports changed by `supports`. Returns the run's end and
/// the heel (degrees) at each step.
fn heeled(
    heel_deg: f64,
    ramp_s: f64,
    supports: impl Fn(&mut lashsim_scenario::Support),
) -> (Finished, Vec<f64>, Vec<[f64; 4]>, Vec<f64>) {
    let built = common::paper_edited(&[], |s| {
        s.lashings.clear();
        s.motion = Motion::Static(StaticMotion { heel_deg, trim_deg: 0.0, ramp_s });
        s.solver.duration_s = ramp_s;
        // The stiffer supports of the tipping case need a shorter step (the step check).
        s.solver.substeps = 4;
        for sup in &mut s.trailer.supports {
            supports(sup);
        }
    });
    let mut heel = Vec::new();
    let mut normals = Vec::new();
    let mut sideways = Vec::new();
    let y0 = built.model.initial_state().q[1];
    let f = run_until(&built, built.steps, |s| {
        let (ship, sim, out) = (s.ship, s.sim, s.out);
        heel.push(ship.disp[3].abs().to_degrees());
        // The rigid chassis's sideways displacement over the deck.
        sideways.push((sim.state().q[1] - y0).abs());
        let n: Vec<f64> = out.contacts.iter().map(|c| c.normal).collect();
        normals.push([n[0], n[1], n[2], n[3]]);
        ControlFlow::Continue(())
    })
    .unwrap();
    (f, heel, normals, sideways)
}

/// Acceptance 3: with no lashings and one friction coefficient μ at the trestle and the tyres,
/// a slowly heeled trailer starts to slide where the weight's component along the deck equals
/// μ times its component normal to it: `tan(heel) = μ` (hand calculation). With two
/// coefficients the onset lies between the two friction angles.
#[test]
fn an_unlashed_trailer_slides_at_the_friction_angle() {
    let onset = |mu: [f64; 2]| {
        let (f, heel, _, sideways) = heeled(30.0, 1500.0, |s| {
            s.friction_coefficient = if s.name == "trestle" { mu[0] } else { mu[1] };
        });
        let lost = f.outcome.lost.expect("the cargo slides away");
        assert_eq!(lost.index, 0, "lost by sliding, not tipping: {lost:?}");
        // The stiff trestle takes most of the sideways load and slips first, a little at a
        // time, and so does each upper contact as the load moves to the lower side: partial
        // slip. The trailer slides as a whole once the friction of every contact is used up.
        // Before that, the tyres' stick springs hold it within about 11 mm (μ·N over their
        // stiffness); past it, it accelerates away. The onset is taken where it has moved
        // 30 mm: at this ramp (0.02°/s) that is some 0.07° after the onset (x = g·Δφ·t³/6).
        let k = sideways.iter().position(|&y| y > 0.03).expect("it slides");
        (heel[k], f)
    };
    let (h, f) = onset([0.3, 0.3]);
    let expected = 0.3f64.atan().to_degrees();
    let trestle = f.outcome.events.iter().find(|e| e.kind == EventKind::SlidingStarted).map(|e| e.t);
    eprintln!(
        "μ 0.3: sliding starts at {h:.3}° of heel (tan⁻¹ 0.3 = {expected:.3}°); the trestle first slips at {trestle:?} s"
    );
    assert!((h - expected).abs() < 0.2, "slides at {h}°, expected {expected}°");
    let (h2, _) = onset([0.3, 0.5]);
    let (lo, hi) = (0.3f64.atan().to_degrees(), 0.5f64.atan().to_degrees());
    eprintln!("μ 0.3 and 0.5: sliding starts at {h2:.3}°, between {lo:.3}° and {hi:.3}°");
    assert!(h2 > lo && h2 < hi, "{h2}° not between {lo}° and {hi}°");
}

/// Acceptance 4: with no lashings and friction high enough that it cannot slide, a slowly
/// heeled trailer's upper side lifts off where the weight's line of action passes through the
/// lower contacts: `tan(heel) = b/h`, b the half track (0.9 m at both supports) and h the height
/// of the masses above the contacts (Z_G + Z_S = 0.85 + 0.15 m), so 41.99° (lever rule, by hand).
/// The supports are made stiff, so that the trailer's roll on its springs does not move its
/// centre of gravity noticeably.
#[test]
fn an_unlashed_trailer_tips_at_the_lever_rule_angle() {
    let (f, heel, normals, _) = heeled(50.0, 2500.0, |s| {
        s.friction_coefficient = 2.0;
        s.below_spine_m = 0.15;
        s.stiffness_mn_per_m = 400.0;
    });
    let expected = (0.9f64 / (0.85 + 0.15)).atan().to_degrees();
    // Heel starboard down (positive): the port sides (contacts 0 and 2) are the upper ones.
    let k = normals.iter().position(|n| n[0] == 0.0 && n[2] == 0.0).expect("the upper side lifts off");
    eprintln!(
        "the upper side is off at {:.3}° of heel (lever rule {expected:.3}°); outcome {:?}",
        heel[k], f.outcome.lost
    );
    assert!((heel[k] - expected).abs() < 0.2, "lifts off at {}°, the lever rule says {expected}°", heel[k]);
    let lost = f.outcome.lost.expect("the cargo tips over");
    assert_eq!(lost.index, 1, "lost by tipping: {lost:?}");
    assert!(f.outcome.events.iter().any(|e| e.kind == EventKind::LiftedOff));
    // How long each upper side was off: the sum of its intervals between lifting off and
    // landing (the flexible frame may touch down again before it tips), the last one to the
    // end of the run, from the events.
    let (mut off, mut since) = (0.0, None);
    for e in f.outcome.events.iter().filter(|e| e.index == 0) {
        match e.kind {
            EventKind::LiftedOff => since = Some(e.t),
            EventKind::Landed => off += e.t - since.take().expect("landed after lifting off"),
            _ => {}
        }
    }
    off += since.map_or(0.0, |t| lost.t - t);
    assert!((f.outcome.lifted_for[0] - off).abs() < 0.011, "{:?} against {off} s", f.outcome.lifted_for);
}
