//! Acceptance tests of the trailer dynamics (issue 2). Each compares the simulation with
//! something independent of it: a hand calculation, a conservation law, an analytic
//! solution or a second formulation.

mod common;

use common::{advance, conservative, kicked, paper, run_collect};
use lashsim_model::{Outputs, Simulator};
use lashsim_seakeeping::{Harmonic, HarmonicDof, MotionSource, Ramp, ShipKinematics, ShipMotion, StaticAttitude, dof};
use nalgebra::Vector3;

const G: f64 = 9.81;

/// Every chassis model with the substeps its step check needs: the rigid chassis; the
/// flexible one with its spine's modes (ETDRK4), the default; and the flexible one on the
/// paper's 30 coordinates (classical RK4, the stiff spine needing many substeps).
fn every_chassis() -> Vec<(&'static str, Vec<String>)> {
    [("rigid", 2usize), ("flexible", 2), ("nodal", 60)]
        .into_iter()
        .map(|(c, substeps)| {
            let mut o = common::chassis_overrides(c);
            o.push(format!("solver.substeps={substeps}"));
            (c, o)
        })
        .collect()
}

/// Acceptance 1: on a level still deck the trailer settles to the lever-rule reactions.
#[test]
fn settles_to_the_lever_rule_on_a_level_deck() {
    // Hand calculation from Table 5: masses (t) at stations (m) from the trestle.
    let masses = [(10.0, 0.0), (2.5, 1.0), (2.5, 3.0), (2.5, 7.5), (2.5, 9.5), (10.0, 10.5)];
    let total: f64 = masses.iter().map(|m| m.0).sum();
    let moment: f64 = masses.iter().map(|m| m.0 * m.1).sum();
    let suspension_kn = moment / 10.5 * G; // moments about the trestle
    let trestle_kn = total * G - suspension_kn; // both 157.5 t·m / 10.5 m × g = 147.15 kN

    for (chassis, base) in every_chassis() {
        for pretension in [0.0, 15.0] {
            let mut o: Vec<&str> = base.iter().map(String::as_str).collect();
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
    for (chassis, base) in every_chassis() {
        let built = built_from(&base);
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

fn built_from(o: &[String]) -> lashsim_scenario::Built {
    let refs: Vec<&str> = o.iter().map(|s| s.as_str()).collect();
    paper(&refs)
}

/// Energy at every step of a still-ship run from a kicked state.
fn energy_history(built: &lashsim_scenario::Built, steps: u64, kick: f64) -> Vec<f64> {
    let mut sim = Simulator::new(built.model.clone());
    kicked(&mut sim, kick);
    let still = ShipMotion::still(0.0);
    let mut e = vec![built.model.energy(sim.state(), &still)];
    for k in 0..steps {
        let (a, b) = (ShipMotion::still(k as f64 * built.step), ShipMotion::still((k + 1) as f64 * built.step));
        sim.advance(&a, &b, built.substeps).unwrap();
        e.push(built.model.energy(sim.state(), &still));
    }
    e
}

/// Acceptance 3a: with damping on, the mechanical energy never increases after a kick.
#[test]
fn energy_never_increases_with_damping() {
    for (chassis, base) in every_chassis() {
        // Pretension keeps the lashings taut; friction stays on: the stick springs store
        // energy and sliding dissipates it.
        let pre: Vec<String> = (0..8).map(|i| format!("lashings[{i}].pretension_kn=20")).collect();
        let mut o: Vec<&str> = base.iter().map(String::as_str).collect();
        o.extend(pre.iter().map(|s| s.as_str()));
        let built = paper(&o);
        let e = energy_history(&built, 1000, 0.05);
        let e0 = e[0];
        let kinetic0 = e0 - built.model.energy(&built.model.initial_state(), &ShipMotion::still(0.0));
        assert!(kinetic0 > 10.0, "the kick must inject energy: {kinetic0} J");
        let mut worst = 0.0f64;
        for w in e.windows(2) {
            worst = worst.max(w[1] - w[0]);
        }
        // Round-off on a total of ~1e6 J (gravity is measured from the deck) is ~1e-9 J.
        assert!(worst <= 1e-7 * kinetic0, "{chassis}: energy rose by {worst} J in a step (kick {kinetic0} J)");
        let last = *e.last().unwrap() - (e0 - kinetic0);
        assert!(last < 0.5 * kinetic0, "{chassis}: the kick's energy should decay, {last} J of {kinetic0} J left");
    }
}

/// Acceptance 3b: without damping and friction, energy is conserved to the integrator's
/// error, and that error falls with the step at the method's order: classical RK4 for the
/// rigid and the nodal chassis, ETDRK4 (fourth order, Cox & Matthews 2002) for the modal one.
///
/// RK4 is fourth order in the state. Its energy error on a linear(ised) undamped system is
/// one order higher: the amplification factor on an oscillator of frequency ω satisfies
/// `|R(iωh)|² = 1 − (ωh)⁶/72 + O(h⁸)`, so over a fixed time the energy drifts by O(h⁵).
/// The test measures both orders.
#[test]
fn energy_and_state_errors_fall_at_rk4_order() {
    // Steps chosen so that ω_max·h is at most about 0.25 at the coarsest step: the asymptotic
    // regime for every mode RK4 integrates, including the nodal spine's stiffest (ω ≈ 2800
    // rad/s at the frame's stiffness). The modal chassis's ETDRK4 takes each spine mode's own
    // stiffness exactly and RK4's stages for the rest; undamped, its stability limit (the
    // step check, `TrailerModel::step_growth`) is 0.37 ms, so 32 substeps.
    for (chassis, base, steps) in [("rigid", 4usize, 200u64), ("flexible", 32, 200), ("nodal", 120, 30)] {
        let run = |m: usize| {
            let built = built_from(&conservative(chassis, base * m, 30.0));
            let e = energy_history(&built, steps, 0.02);
            let kick = e[0] - built.model.energy(&built.model.initial_state(), &ShipMotion::still(0.0));
            // Largest energy error relative to the energy the kick put in.
            let err = e.iter().map(|x| (x - e[0]).abs()).fold(0.0, f64::max) / kick;
            let mut sim = Simulator::new(built.model.clone());
            kicked(&mut sim, 0.02);
            advance(&mut sim, &MotionSource::Still, built.step, built.substeps, steps);
            (err, sim.state().q.clone())
        };
        let (_, reference) = run(16);
        let mut energy = Vec::new();
        let mut state = Vec::new();
        for m in [1usize, 2, 4] {
            let (e, q) = run(m);
            energy.push(e);
            state.push(q.iter().zip(&reference).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max));
        }
        let order = |v: &[f64]| v.windows(2).map(|w| (w[0] / w[1]).log2()).collect::<Vec<_>>();
        let (oe, os) = (order(&energy), order(&state));
        eprintln!(
            "{chassis}: relative energy errors {energy:?}, orders {oe:.3?}; state errors {state:?} m, orders {os:.3?}"
        );
        assert!(energy[0] < 1e-2, "{chassis}: energy error {} of the kick's energy", energy[0]);
        for o in &os {
            assert!((o - 4.0).abs() < 0.3, "{chassis}: state error order {o} ({state:?})");
        }
        for o in &oe {
            // RK4's energy error is one order above its state error (above). ETDRK4's is not
            // bound to be: its exact modal flow and explicit stages do not make up RK4's
            // amplification factor, so only the method's order is asserted (4.8 measured).
            let ok = if chassis == "flexible" { *o > 3.7 } else { (o - 5.0).abs() < 0.3 };
            assert!(ok, "{chassis}: energy error order {o} ({energy:?})");
        }
    }
}

/// Acceptance 4: a lashing never pushes; the roll slackens lashing L1, and it carries
/// nothing while slack.
#[test]
fn lashings_never_push() {
    let built = paper(&["solver.duration_s=40"]);
    let (_, outs) = run_collect(&built, &built.motion, built.steps);
    let (mut slack_steps, mut taut_steps) = (0, 0);
    for o in &outs {
        for l in &o.lashings {
            assert!(l.tension >= 0.0);
            if l.elongation <= 0.0 {
                assert_eq!(l.tension, 0.0);
                assert!(l.slack);
            }
            assert!(l.force.iter().all(|f| f.is_finite()));
        }
        let l1 = &o.lashings[0];
        if l1.elongation < 0.0 {
            slack_steps += 1;
            assert_eq!(l1.force, [0.0, 0.0, 0.0]);
        } else if l1.tension > 1e3 {
            taut_steps += 1;
        }
    }
    assert!(slack_steps > 100 && taut_steps > 100, "L1 slack {slack_steps}, taut {taut_steps} steps");
}

fn harmonic_roll(amplitude_deg: f64, period: f64) -> MotionSource {
    let mut dofs = [None; 6];
    dofs[dof::ROLL] = Some(HarmonicDof { amplitude: amplitude_deg.to_radians(), period, phase: 0.0 });
    MotionSource::Harmonic(Harmonic { dofs, ramp: Ramp { duration: period } })
}

/// Acceptance 5a: with every lashing taut, the response scales linearly with the excitation.
#[test]
fn small_roll_response_is_linear() {
    let pre: Vec<String> = (0..8).map(|i| format!("lashings[{i}].pretension_kn=30")).collect();
    let refs: Vec<&str> = pre.iter().map(|s| s.as_str()).collect();
    let built = paper(&refs);
    let period = 9.25;
    let steps = (8.0 * period / built.step) as u64;
    let tail = (2.0 * period / built.step) as usize;
    let amplitude = |deg: f64| {
        let (_, outs) = run_collect(&built, &harmonic_roll(deg, period), steps);
        let t: Vec<f64> = outs[outs.len() - tail..].iter().map(|o| o.lashings[0].tension).collect();
        let (lo, hi) = t.iter().fold((f64::MAX, f64::MIN), |(a, b), &x| (a.min(x), b.max(x)));
        assert!(lo > 0.0, "L1 must stay taut");
        (hi - lo) / 2.0
    };
    let (a1, a2) = (amplitude(0.5), amplitude(1.0));
    eprintln!("L1 tension amplitude: {a1:.2} N at 0.5°, {a2:.2} N at 1°, ratio {:.5}", a2 / a1);
    assert!(a1 > 100.0, "response {a1} N");
    assert!((a2 / a1 / 2.0 - 1.0).abs() < 0.01, "doubling the roll changed L1's tension amplitude by {}", a2 / a1);
}

/// Acceptance 5b: free-vibration frequencies in the simulation match the eigenvalues of the
/// linearised model.
///
/// What this is independent of, and what not (issue 16): the linearisation is a central
/// finite difference of the same generalised forces the simulation integrates, so the test
/// does not check the force laws themselves. It checks the integrator (RK4 and its
/// substepping), the mass matrix, and the mode extraction (a symmetric eigenproblem) against
/// each other: free vibration measured in the time domain must agree with modes computed
/// with no time stepping at all. The force laws are checked against independent references
/// elsewhere: energy conservation, the paper's scalar equations below, and the static
/// equilibria's hand calculations.
#[test]
fn free_vibration_matches_linearised_eigenvalues() {
    // Undamped, the modal chassis's ETDRK4 is stable below 0.37 ms (the step check) and the
    // nodal chassis's RK4 below 0.9 ms.
    for (chassis, substeps) in [("rigid", 10usize), ("flexible", 40), ("nodal", 80)] {
        let built = built_from(&conservative(chassis, substeps, 30.0));
        let model = &built.model;
        let eq = model.initial_state();
        let lin = model.linearise(&eq);
        let (freqs, shapes) = lin.modes().unwrap();
        let m = &lin.mass;
        for k in [0usize, 1, 2, 3, 5] {
            let omega = freqs[k];
            let phi = shapes.column(k).into_owned();
            let mut st = eq.clone();
            let scale = 1e-4 / phi.amax();
            for (q, p) in st.q.iter_mut().zip(phi.iter()) {
                *q += scale * p;
            }
            let mut sim = Simulator::with_state(model.clone(), st);
            // Modal coordinate η = φᵀ·M·(q − q_eq), sampled every step for 12 periods.
            let periods = 12.0;
            let steps = (periods * std::f64::consts::TAU / omega / built.step).ceil() as u64;
            let mut crossings = Vec::new();
            let mut prev = (0.0, scale);
            for s in 1..=steps {
                advance(&mut sim, &MotionSource::Still, built.step, built.substeps, 1);
                let dq =
                    nalgebra::DVector::from_iterator(eq.q.len(), sim.state().q.iter().zip(&eq.q).map(|(a, b)| a - b));
                let eta = (phi.transpose() * m * dq)[0];
                let t = s as f64 * built.step;
                if prev.1 > 0.0 && eta <= 0.0 || prev.1 < 0.0 && eta >= 0.0 {
                    crossings.push(prev.0 + (t - prev.0) * prev.1 / (prev.1 - eta));
                }
                prev = (t, eta);
            }
            let n = crossings.len();
            assert!(n >= 10, "{chassis} mode {k}: {n} crossings");
            let half_period = (crossings[n - 1] - crossings[0]) / (n - 1) as f64;
            let omega_sim = std::f64::consts::PI / half_period;
            eprintln!("{chassis} mode {k}: linearised {omega:.3} rad/s, simulated {omega_sim:.3} rad/s");
            assert!((omega_sim / omega - 1.0).abs() < 0.01, "{chassis} mode {k}: {omega_sim} vs {omega} rad/s");
        }
    }
}

/// Acceptance 6: as the spine stiffens, the flexible model's lashing forces converge to the
/// rigid chassis'; at the paper's assumed stiffness (EI = EA = 20 000) they agree within 1 %.
#[test]
fn flexible_chassis_converges_to_rigid() {
    // Harmonic roll 12° and pitch 3° at the paper's encounter period, the loading the table
    // in docs/model.md was made with.
    const MOTION: &str = "motion={ harmonic = { ramp_s = 9.25, roll = { amplitude_deg = 12.0, period_s = 9.25 }, \
                          pitch = { amplitude_deg = 3.0, period_s = 9.25, phase_deg = 90.0 } } }";
    let peaks = |o: &[&str]| {
        let mut o = o.to_vec();
        o.push(MOTION);
        let built = paper(&o);
        let mut p = vec![0.0f64; 8];
        lashsim_run::run(&built, 2000, |_, _, _, out| {
            for (x, l) in p.iter_mut().zip(&out.lashings) {
                *x = x.max(l.tension);
            }
        })
        .unwrap();
        p
    };
    let rigid = peaks(&["trailer.chassis=rigid", "solver.substeps=2"]);
    let mut devs = Vec::new();
    // Every elastic mode is kept and taken exactly, so one step length serves every stiffness.
    for ei in [200.0, 2000.0, 20000.0, 200000.0] {
        let (a, b, c) = (
            format!("trailer.spine.bending_stiffness_mn_m2={ei}"),
            format!("trailer.spine.lateral_bending_stiffness_mn_m2={ei}"),
            format!("trailer.spine.axial_stiffness_mn={ei}"),
        );
        let flex = peaks(&["trailer.chassis=flexible", &a, &b, &c, "solver.substeps=2"]);
        let dev = flex.iter().zip(&rigid).map(|(f, r)| ((f - r) / r).abs()).fold(0.0, f64::max);
        eprintln!("EI = EA = {ei:>8} MN(m²): largest difference in peak lashing tension {:.2} %", 100.0 * dev);
        devs.push((ei, dev));
    }
    for w in devs.windows(2) {
        assert!(w[1].1 < w[0].1, "no convergence: {devs:?}");
    }
    let default = devs.iter().find(|d| d.0 == 20000.0).unwrap().1;
    assert!(default < 0.01, "default spine differs by {default}");
}

/// Acceptance 7: two runs of one scenario are bit-identical.
#[test]
fn runs_are_bit_identical() {
    let built = paper(&["solver.duration_s=20"]);
    let collect = || {
        let mut bits = Vec::new();
        lashsim_run::run(&built, built.steps, |_, _, sim, out| {
            bits.extend(sim.state().q.iter().chain(&sim.state().v).map(|x| x.to_bits()));
            for l in &out.lashings {
                bits.extend([l.tension, l.length, l.force[0], l.force[1], l.force[2]].map(f64::to_bits));
            }
            for c in &out.contacts {
                bits.extend([c.normal, c.friction[0], c.friction[1]].map(f64::to_bits));
            }
        })
        .unwrap();
        bits
    };
    let (a, b) = (collect(), collect());
    assert_eq!(a.len(), b.len());
    assert!(a == b, "the two runs differ");
}

/// Acceptance 8: for roll (or pitch) alone the load on a mass is the paper's eqs 25–30
/// (31–36), corrected as docs/model.md derives them.
///
/// What this is independent of, and what not (issue 16): the model computes the load in
/// vector form, from the ship's kinematics (`−ω̇×r`, `−ω×(ω×r)`, gravity rotated into the deck
/// frame); the test writes out the paper's scalar equations per component (T = m·r₁·φ̈,
/// C = m·r₁·φ̇², with their angles β), so it is a second formulation of the same physics.
/// It is not independent of the corrections in docs/model.md's Departures table (eq 28's
/// φ̈, the signs of T and C): those are taken as derived there, not from the printed text.
#[test]
fn roll_and_pitch_loads_match_the_papers_equations() {
    let built = paper(&[]);
    let model = &built.model;
    let zero = Vector3::zeros();
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs().max(1.0);
    for (phi, dphi, ddphi) in [(0.2, 0.1, -0.3), (-0.35, -0.2, 0.15), (0.05, 0.4, 0.6)] {
        let mut m = ShipMotion::still(0.0);
        (m.disp[dof::ROLL], m.vel[dof::ROLL], m.acc[dof::ROLL]) = (phi, dphi, ddphi);
        let load = model.frame_load_of(&m);
        for j in 0..model.n_sections() {
            let p = model.cg_nominal(j);
            let r = model.origin_in_trailer() + p; // from the centre of roll, ship axes
            let f = load.specific_force(&p, &zero);
            let mass = model.params().sections[j].mass;
            // Eqs 25–30 with r₁ = |(r_y, r_z)|, r_y = r₁ cos β, r_z = r₁ sin β, ξ = 0.
            let r1 = (r.y * r.y + r.z * r.z).sqrt();
            let beta = r.z.atan2(r.y);
            let t_ry = mass * r1 * ddphi * beta.sin();
            let c_ry = mass * r1 * dphi * dphi * beta.cos();
            let t_rz = mass * r1 * ddphi * beta.cos();
            let c_rz = mass * r1 * dphi * dphi * beta.sin();
            let r_ry = -mass * G * phi.sin() + t_ry + c_ry;
            let r_rz = mass * G * phi.cos() + t_rz - c_rz; // positive down on the deck
            assert!(rel(mass * f.y, r_ry) < 1e-9, "R_Ry {} vs {r_ry}", mass * f.y);
            assert!(rel(-mass * f.z, r_rz) < 1e-9, "R_Rz {} vs {r_rz}", -mass * f.z);
            assert!(f.x.abs() < 1e-12);
        }
    }
    for (xi, dxi, ddxi) in [(0.05, 0.08, -0.1), (-0.03, -0.05, 0.2)] {
        let mut m = ShipMotion::still(0.0);
        (m.disp[dof::PITCH], m.vel[dof::PITCH], m.acc[dof::PITCH]) = (xi, dxi, ddxi);
        let load = model.frame_load_of(&m);
        for j in 0..model.n_sections() {
            let p = model.cg_nominal(j);
            let r = model.origin_in_trailer() + p;
            let f = load.specific_force(&p, &zero);
            let mass = model.params().sections[j].mass;
            // Eqs 31–36 with r₂ = |(r_x, r_z)|, r_x = r₂ cos δ, r_z = r₂ sin δ, φ = 0.
            let r2 = (r.x * r.x + r.z * r.z).sqrt();
            let delta = r.z.atan2(r.x);
            let t_pz = mass * r2 * ddxi * delta.cos();
            let t_px = mass * r2 * ddxi * delta.sin();
            let c_px = mass * r2 * dxi * dxi * delta.cos();
            let c_pz = mass * r2 * dxi * dxi * delta.sin();
            let r_pz = mass * G * xi.cos() - t_pz - c_pz; // positive down on the deck
            let r_px = mass * G * xi.sin() - t_px + c_px; // eq 32 with g·sin ξ
            assert!(rel(-mass * f.z, r_pz) < 1e-9, "R_Pz {} vs {r_pz}", -mass * f.z);
            assert!(rel(mass * f.x, r_px) < 1e-9, "R_Px {} vs {r_px}", mass * f.x);
            assert!(f.y.abs() < 1e-12);
        }
    }
    // The vector field itself against the seakeeping crate's independent evaluation.
    let mut m = ShipMotion::still(0.0);
    m.disp[3..6].copy_from_slice(&[0.1, -0.05, 0.02]);
    m.vel[3..6].copy_from_slice(&[0.05, 0.02, -0.01]);
    m.acc[3..6].copy_from_slice(&[-0.2, 0.1, 0.03]);
    let kin = ShipKinematics::from_motion(&m, G);
    let load = model.frame_load_of(&m);
    let p = model.cg_nominal(2);
    let a = load.specific_force(&p, &zero);
    let b = kin.specific_force_at(&(model.origin_in_trailer() + p));
    assert!((a - b).norm() < 1e-9 * b.norm());
}

/// Issue 14: `ship.drive` chooses which of the ship's motions drive the trailer. Checked
/// against a second formulation of the same run: the ship heaving, rolling and pitching with
/// heave (and surge, sway, yaw) not driving the trailer must give, bit for bit, the run of a
/// ship that only rolls and pitches. And heave, driving, must change the loads.
#[test]
fn motions_that_do_not_drive_the_trailer_are_as_if_the_ship_did_not_make_them() {
    let roll_pitch = "roll = { amplitude_deg = 8.0, period_s = 10.0 }, pitch = { amplitude_deg = 2.0, period_s = 8.5 }";
    let heave = "heave = { amplitude_m = 1.5, period_s = 9.0 }, sway = { amplitude_m = 0.8, period_s = 11.0 }";
    let with_heave = format!("motion={{ harmonic = {{ ramp_s = 5.0, {roll_pitch}, {heave} }} }}");
    let without = format!("motion={{ harmonic = {{ ramp_s = 5.0, {roll_pitch} }} }}");
    let run = |overrides: &[&str]| {
        let built = common::paper(overrides);
        let (_, outs) = common::run_collect(&built, &built.motion, 3000);
        outs.iter().map(|o| o.lashings.iter().map(|l| l.tension.to_bits()).collect::<Vec<_>>()).collect::<Vec<_>>()
    };
    let masked = run(&[&with_heave, "ship.drive=[\"roll\", \"pitch\"]"]);
    let plain = run(&[&without]);
    assert!(masked == plain, "the masked run differs from the run without heave and sway");
    let driven = run(&[&with_heave]);
    assert!(driven != plain, "heave and sway, driving, changed nothing");
    // A motion listed twice is refused, naming it.
    let e = lashsim_scenario::Scenario::parse(
        lashsim_scenario::PAPER_SCENARIO,
        "p",
        &["ship.drive=[\"roll\", \"roll\"]".into()],
    )
    .unwrap_err();
    assert_eq!(e.field.as_deref(), Some("ship.drive[1]"), "{e}");
}
