//! Acceptance tests of the trailer dynamics (issue 2). Each compares the simulation with
//! something independent of it: a hand calculation, a conservation law, an analytic
//! solution or a second formulation.

mod common;

use common::{advance, paper, run_collect};
use lashsim_model::{Chassis, Outputs, Simulator};
use lashsim_seakeeping::{Harmonic, HarmonicDof, MotionSource, Ramp, ShipKinematics, ShipMotion, StaticAttitude, dof};
use nalgebra::Vector3;

const G: f64 = 9.81;

fn both_chassis() -> [(&'static str, &'static str); 2] {
    [("rigid", "solver.substeps=2"), ("flexible", "solver.substeps=60")]
}

/// Acceptance 1: on a level still deck the trailer settles to the lever-rule reactions.
#[test]
fn settles_to_the_lever_rule_on_a_level_deck() {
    // Hand calculation from Table 5: masses (t) at stations (m) from the trestle.
    let masses = [(10.0, 0.0), (2.5, 1.0), (2.5, 3.0), (2.5, 7.5), (2.5, 9.5), (10.0, 10.5)];
    let total: f64 = masses.iter().map(|m| m.0).sum();
    let moment: f64 = masses.iter().map(|m| m.0 * m.1).sum();
    let suspension_kn = moment / 10.5 * G; // moments about the trestle
    let trestle_kn = total * G - suspension_kn;
    assert!((suspension_kn - 147.15).abs() < 1e-9 && (trestle_kn - 147.15).abs() < 1e-9);

    for (chassis, substeps) in both_chassis() {
        for pretension in [0.0, 15.0] {
            let set_chassis = format!("trailer.chassis={chassis}");
            let mut o = vec![set_chassis.as_str(), substeps];
            let pre: Vec<String> = (0..8).map(|i| format!("lashings[{i}].pretension_kn={pretension}")).collect();
            o.extend(pre.iter().map(|s| s.as_str()));
            let built = paper(&o);
            let (_, outs) = run_collect(&built, &MotionSource::Still, 1000);
            let end = outs.last().unwrap();
            for l in &end.lashings {
                assert!(
                    (l.tension - pretension * 1e3).abs() < 1e-6 * 1e3 + 1e-9,
                    "{chassis}: tension {} vs {pretension} kN",
                    l.tension
                );
            }
            if pretension == 0.0 {
                let (rt, rs) = (end.support_reaction(0) / 1e3, end.support_reaction(1) / 1e3);
                assert!((rt / trestle_kn - 1.0).abs() < 0.005, "{chassis}: trestle {rt} kN vs {trestle_kn}");
                assert!((rs / suspension_kn - 1.0).abs() < 0.005, "{chassis}: suspension {rs} kN vs {suspension_kn}");
            } else {
                // With pretension the reactions carry the weight and the lashings' downward pull.
                let pull: f64 = end.lashings.iter().map(|l| -l.force[2]).sum();
                let reactions = end.support_reaction(0) + end.support_reaction(1);
                assert!(pull > 8.0 * 0.5 * pretension * 1e3, "{chassis}: lashings pull down {pull} N");
                assert!(
                    (reactions - pull - total * 1e3 * G).abs() < 1e-3 * total * 1e3 * G,
                    "{chassis}: {reactions} N"
                );
            }
        }
    }
}

/// Weight of every section in deck axes from the analytic gravity vector, and the balance
/// of forces and moments (about the trailer's nominal centre of mass) at a state.
fn balance(sim: &Simulator, out: &Outputs, heel: f64, trim: f64) -> (Vector3<f64>, Vector3<f64>, f64) {
    let model = sim.model();
    let p = model.params();
    let g_ship = Vector3::new(G * trim.sin(), -G * trim.cos() * heel.sin(), -G * trim.cos() * heel.cos());
    let centre = Vector3::new(p.cg_station(), 0.0, p.spine_height + p.cg_above_spine);
    let w = out.total_wrench();
    let mut force = Vector3::from(w.force);
    let mut moment = Vector3::from(w.moment);
    for (j, s) in p.sections.iter().enumerate() {
        let weight = g_ship * s.mass;
        let at = model.cg_in_trailer(sim.state(), j);
        force += weight;
        moment += (at - centre).cross(&weight);
    }
    (force, moment, p.total_mass() * G)
}

/// Acceptance 2: at a static heel and trim the restraint forces balance the weight.
#[test]
fn static_heel_and_trim_balance_the_weight() {
    for (chassis, substeps) in both_chassis() {
        let set_chassis = format!("trailer.chassis={chassis}");
        let built = paper(&[set_chassis.as_str(), substeps]);
        for (heel_deg, trim_deg) in [(5.0, 0.0), (10.0, 0.0), (20.0, 0.0), (0.0, 3.0), (10.0, 2.0)] {
            let (heel, trim) = (f64::to_radians(heel_deg), f64::to_radians(trim_deg));
            let src = MotionSource::Static(StaticAttitude { heel, trim, ramp: Ramp { duration: 5.0 } });
            let (sim, outs) = run_collect(&built, &src, 3000);
            let (f, m, weight) = balance(&sim, outs.last().unwrap(), heel, trim);
            for i in 0..3 {
                assert!(
                    f[i].abs() < 1e-3 * weight,
                    "{chassis} heel {heel_deg} trim {trim_deg}: force[{i}] imbalance {} N",
                    f[i]
                );
                // Moments relative to weight times the trailer's half length.
                assert!(
                    m[i].abs() < 1e-3 * weight * 5.25,
                    "{chassis} heel {heel_deg} trim {trim_deg}: moment[{i}] imbalance {} N·m",
                    m[i]
                );
            }
            if heel_deg == 20.0 {
                let starboard: f64 = outs.last().unwrap().lashings[4..].iter().map(|l| l.tension).sum();
                let port: f64 = outs.last().unwrap().lashings[..4].iter().map(|l| l.tension).sum();
                // Heel to starboard: the port lashings hold the trailer back.
                assert!(port > starboard, "{chassis}: port {port} N, starboard {starboard} N");
            }
        }
    }
}
