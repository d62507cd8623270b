//! Issue 16: a new lashing type is one element and its scenario entry. The web lashing of the
//! worked example in `docs/model.md` ("Adding a lashing type") is read from that page, put in
//! every lashing of the paper's case, and checked against references independent of the
//! element: a conservation law, a second formulation (the linear lashing), and the curve's own
//! points.

mod common;

use common::run_collect;
use lashsim_model::Simulator;
use lashsim_scenario::{Built, Lashing, LoadElongation, PAPER_SCENARIO, Scenario};
use lashsim_seakeeping::ShipMotion;

/// The web lashing's fields, as `docs/model.md` gives them: read alone, its
/// `[lashings.load_elongation]` table is `lashings.load_elongation`.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Block {
    msl_kn: f64,
    pretension_kn: f64,
    lashings: Curve,
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Curve {
    load_elongation: LoadElongation,
}

struct WebLashing {
    msl_kn: f64,
    pretension_kn: f64,
    load_elongation: LoadElongation,
}

fn worked_example() -> WebLashing {
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/model.md")).unwrap();
    let section = &doc[doc.find("### Adding a lashing type").expect("the worked example in docs/model.md")..];
    let start = section.find("```toml\n").expect("its TOML block") + 8;
    let block = &section[start..start + section[start..].find("```").unwrap()];
    let b: Block =
        toml::from_str(block).unwrap_or_else(|e| panic!("the worked example's TOML does not parse: {e}\n{block}"));
    WebLashing { msl_kn: b.msl_kn, pretension_kn: b.pretension_kn, load_elongation: b.lashings.load_elongation }
}

/// The paper's case with every lashing's law replaced by `law(i, lashing)`, written out as a
/// scenario file and parsed again, so that it goes through the whole validation.
fn with_lashings(overrides: &[&str], law: impl Fn(usize, &mut Lashing)) -> Built {
    common::paper_edited(overrides, |s| {
        for (i, l) in s.lashings.iter_mut().enumerate() {
            law(i, l);
        }
    })
}

fn web(overrides: &[&str]) -> Built {
    let w = worked_example();
    with_lashings(overrides, |_, l| {
        l.stiffness_mn_per_m = None;
        l.load_elongation = Some(w.load_elongation.clone());
        l.msl_kn = w.msl_kn;
        l.pretension_kn = w.pretension_kn;
    })
}

/// Every tension of a run of the paper's case with web lashings lies on the curve: never
/// negative, zero while slack, and between the forces of the two points that bracket its
/// strain (the curve increases, so that bracket holds whatever the interpolation).
#[test]
fn web_lashings_pull_along_their_curve() {
    let w = worked_example();
    let built = web(&["solver.duration_s=60"]);
    let rest = built.model.rest_lengths();
    let (_, outs) = run_collect(&built, &built.motion, built.steps);
    // Set up on the settled geometry at its pretension.
    for l in &outs[0].lashings {
        assert!((l.tension - w.pretension_kn * 1e3).abs() < 1e-6, "starts at its pretension: {} N", l.tension);
    }
    let (strain, force): (Vec<f64>, Vec<f64>) = (
        w.load_elongation.elongation_percent.iter().map(|e| e / 100.0).collect(),
        w.load_elongation.force_kn.iter().map(|f| f * 1e3).collect(),
    );
    let mut peak = vec![0.0f64; rest.len()];
    for o in &outs {
        for (i, l) in o.lashings.iter().enumerate() {
            assert!(l.tension >= 0.0);
            let e = l.elongation / rest[i];
            if e <= 0.0 {
                assert_eq!(l.tension, 0.0, "slack carries nothing");
                continue;
            }
            peak[i] = peak[i].max(l.tension);
            let k = strain.partition_point(|&s| s <= e).clamp(1, strain.len() - 1);
            // Damping is 0 in the paper's case, so the tension is the curve's force alone.
            assert!(
                force[k - 1] - 1e-6 <= l.tension && (e > strain[strain.len() - 1] || l.tension <= force[k] + 1e-6),
                "lashing {i} at strain {e}: {} N outside [{}, {}] N",
                l.tension,
                force[k - 1],
                force[k]
            );
        }
    }
    eprintln!("web-lashing peaks, kN: {:?}", peak.iter().map(|p| (p / 1e2).round() / 10.0).collect::<Vec<_>>());
    assert!(peak.iter().any(|&p| p > 2.0 * w.pretension_kn * 1e3), "the sea loads the lashings: {peak:?}");
}

/// A second formulation: a curve that is the straight line `F = K·L₀·ε` is the linear
/// lashing of stiffness K. Both are set up at the same pretension, so that L₀ agrees too
/// (`L/(1 + P/(K·L₀)) = L − P/K` when `L₀ = L − P/K`), and the runs agree to round-off.
#[test]
fn a_straight_line_curve_is_the_linear_lashing() {
    let o = ["solver.duration_s=40", "lashings[0].pretension_kn=5", "lashings[5].pretension_kn=12"];
    let chain = with_lashings(&o, |_, _| {});
    let k: Vec<f64> = Scenario::parse(PAPER_SCENARIO, "paper", &[])
        .unwrap()
        .lashings
        .iter()
        .map(|l| l.stiffness_mn_per_m.unwrap())
        .collect();
    let rest = chain.model.rest_lengths();
    let line = with_lashings(&o, |i, l| {
        // A point at 10 % strain: K·L₀·0.1, in kN.
        l.stiffness_mn_per_m = None;
        l.load_elongation = Some(LoadElongation {
            elongation_percent: vec![0.0, 10.0],
            force_kn: vec![0.0, k[i] * 1e3 * rest[i] * 0.1],
        });
    });
    for (a, b) in chain.model.rest_lengths().iter().zip(line.model.rest_lengths()) {
        assert!((a - b).abs() < 1e-12, "rest lengths {a} and {b} m");
    }
    let (_, a) = run_collect(&chain, &chain.motion, chain.steps);
    let (_, b) = run_collect(&line, &line.motion, line.steps);
    let mut worst = 0.0f64;
    for (x, y) in a.iter().zip(&b) {
        for (p, q) in x.lashings.iter().zip(&y.lashings) {
            worst = worst.max((p.tension - q.tension).abs());
        }
    }
    let peak = a.iter().flat_map(|o| o.lashings.iter().map(|l| l.tension)).fold(0.0, f64::max);
    eprintln!("largest tension difference {worst:.3e} N on a peak of {peak:.0} N");
    assert!(peak > 10e3, "the run loads the lashings: {peak} N");
    assert!(worst < 1e-6 * peak, "the straight-line curve differs from the linear lashing by {worst} N");
}

/// A conservation law: with damping and friction off and the lashings pretensioned so they
/// stay taut, the total mechanical energy of a kicked trailer on a still ship is constant up
/// to the integrator's error, and that error falls as the step is refined. A kink of the
/// curve, crossed within a step, costs RK4 its order there, so the test asks only for second
/// order (a factor 4 per halving), not for the fifth of a smooth system (`crates/model/tests/dynamics.rs`).
/// Measured: 2.7e-4, 8.4e-6, 2.6e-7 of the kick's 177 J at 4, 8 and 16 substeps, a factor 32
/// per halving: the kicked lashings cross few kinks.
#[test]
fn web_lashings_conserve_energy() {
    let run = |substeps: usize| {
        // The lashings' pretension is set below, on the curve.
        let o = common::conservative("rigid", substeps, 30.0);
        let refs: Vec<&str> = o.iter().map(String::as_str).collect();
        let w = worked_example();
        let built = with_lashings(&refs, |_, l| {
            l.stiffness_mn_per_m = None;
            l.load_elongation = Some(w.load_elongation.clone());
            l.msl_kn = w.msl_kn;
            // Well up the curve, so that the kick moves each lashing across a kink or two.
            l.pretension_kn = 12.0;
            l.damping_kn_s_per_m = 0.0;
        });
        let mut sim = Simulator::new(built.model.clone());
        common::kicked(&mut sim, 0.02);
        let still = ShipMotion::still(0.0);
        let e0 = built.model.energy(sim.state(), &still);
        let kick = e0 - built.model.energy(&built.model.initial_state(), &still);
        let mut worst = 0.0f64;
        for k in 0..400u64 {
            let (a, b) = (ShipMotion::still(k as f64 * built.step), ShipMotion::still((k + 1) as f64 * built.step));
            sim.advance(&a, &b, built.substeps).unwrap();
            worst = worst.max((built.model.energy(sim.state(), &still) - e0).abs());
        }
        (worst / kick, kick)
    };
    let errors: Vec<(f64, f64)> = [4usize, 8, 16].into_iter().map(run).collect();
    eprintln!("relative energy errors (error, kick J): {errors:?}");
    assert!(errors[0].1 > 10.0, "the kick must inject energy: {} J", errors[0].1);
    assert!(errors[0].0 < 1e-3, "energy error {} of the kick's", errors[0].0);
    for w in errors.windows(2) {
        assert!(w[1].0 < 0.25 * w[0].0, "the energy error must fall with the step: {errors:?}");
    }
}
