//! Every message flattened to named columns with SI units: the CSV export's headers and the
//! `echo` command's lines come from here, so that both name each field the same way.

use lashsim_messages::AnyMsg;
use lashsim_model::TrailerModel;

/// Names for the rows of the variable-length parts of the messages, from the recording's
/// scenario when it can be read, else generic.
#[derive(Debug, Clone, Default)]
pub struct Labels {
    /// Lashing ids.
    pub lashings: Vec<String>,
    /// Their sides (`port`, `starboard`), when the scenario is known.
    pub lashing_sides: Vec<String>,
    /// Their MSLs, N, when the scenario is known.
    pub lashing_msl_n: Vec<f64>,
    /// Support names.
    pub supports: Vec<String>,
    /// Coordinate names with their units, e.g. `chassis_x_m`.
    pub dofs: Vec<String>,
}

fn slug(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c);
        } else if !out.ends_with('_') {
            out.push('_');
        }
    }
    out.trim_matches('_').to_string()
}

impl Labels {
    /// From the scenario a recording ran (see [`crate::read::Recording::scenario`]), falling
    /// back to `lashing_ids` and generic names.
    pub fn new(scenario: Option<&lashsim_scenario::Scenario>, lashing_ids: Vec<String>) -> Self {
        let mut labels = Self { lashings: lashing_ids, ..Self::default() };
        let Some(scenario) = scenario else { return labels };
        let params = scenario.trailer_params();
        if labels.lashings.is_empty() {
            labels.lashings = params.lashings.iter().map(|l| l.id.clone()).collect();
        }
        labels.lashing_sides = params.lashings.iter().map(|l| l.side.name().to_string()).collect();
        labels.lashing_msl_n = params.lashings.iter().map(|l| l.msl).collect();
        labels.supports = params.supports.iter().map(|s| slug(&s.name)).collect();
        if let Ok(model) = TrailerModel::new(params) {
            labels.dofs = (0..model.ndof())
                .map(|i| format!("{}_{}", slug(&model.dof_name(i)), if model.dof_is_angle(i) { "rad" } else { "m" }))
                .collect();
        }
        labels
    }

    fn lashing(&self, i: usize) -> String {
        self.lashings.get(i).cloned().unwrap_or_else(|| format!("lashing{i}"))
    }
    fn support(&self, i: usize) -> String {
        self.supports.get(i).cloned().unwrap_or_else(|| format!("support{i}"))
    }
    fn dof(&self, i: usize) -> String {
        self.dofs.get(i).cloned().unwrap_or_else(|| format!("q{i}"))
    }
}

const XYZ: [&str; 3] = ["x", "y", "z"];

/// A number as every CSV and `echo` line writes it: the shortest text that parses back to the
/// same `f64`, in plain decimals from 1e-4 to 1e15 and in exponent form outside (5.69e-12,
/// not 0.00000000000569…).
pub fn number(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e15).contains(&x.abs()) { format!("{x}") } else { format!("{x:e}") }
}

/// The ship-motion CSV dialect, one for `lashsim export` and `lashsim motion --csv` alike and
/// the one `[motion.csv]` replays: `step, time_s`, then per degree of freedom its displacement
/// (`surge_m` … `roll_rad` …), rate (`…_rate_<unit>_per_s`) and acceleration
/// (`…_accel_<unit>_per_s2`), then `wave_elevation_m`, every value in SI units.
pub fn ship_motion_header() -> Vec<String> {
    let mut h = vec!["step".to_string(), "time_s".to_string()];
    for (kind, suffix) in [("", ""), ("_rate", "_per_s"), ("_accel", "_per_s2")] {
        for (n, u) in SHIP {
            h.push(format!("{n}{kind}_{u}{suffix}"));
        }
    }
    h.push("wave_elevation_m".into());
    h
}
const SHIP: [(&str, &str); 6] =
    [("surge", "m"), ("sway", "m"), ("heave", "m"), ("roll", "rad"), ("pitch", "rad"), ("yaw", "rad")];

/// Column names, with units, of a message (its variable-length parts sized as in `m`).
pub fn header(m: &AnyMsg, labels: &Labels) -> Vec<String> {
    let mut h = vec!["step".to_string(), "time_s".to_string()];
    match m {
        AnyMsg::Ship(_) => return ship_motion_header(),
        AnyMsg::State(s) => {
            for i in 0..s.n_dof as usize {
                h.push(labels.dof(i));
            }
            for i in 0..s.n_dof as usize {
                h.push(format!("{}_per_s", labels.dof(i)));
            }
            for i in 0..s.n_anchors as usize {
                let side = if i % 2 == 0 { "port" } else { "starboard" };
                let name = labels.support(i / 2);
                h.push(format!("{name}_{side}_anchor_x_m"));
                h.push(format!("{name}_{side}_anchor_y_m"));
            }
        }
        AnyMsg::Lashings(l) => {
            for i in 0..l.count as usize {
                let id = labels.lashing(i);
                h.push(format!("{id}_tension_N"));
                for a in XYZ {
                    h.push(format!("{id}_force_{a}_N"));
                }
                h.push(format!("{id}_length_m"));
                h.push(format!("{id}_elongation_m"));
                h.push(format!("{id}_utilisation_1"));
                h.push(format!("{id}_slack_bool"));
                for a in XYZ {
                    h.push(format!("{id}_moment_{a}_Nm"));
                }
            }
        }
        AnyMsg::Supports(s) => {
            for i in 0..s.count as usize {
                let n = labels.support(i);
                h.push(format!("{n}_port_normal_N"));
                h.push(format!("{n}_port_friction_x_N"));
                h.push(format!("{n}_port_friction_y_N"));
                h.push(format!("{n}_starboard_normal_N"));
                h.push(format!("{n}_starboard_friction_x_N"));
                h.push(format!("{n}_starboard_friction_y_N"));
                for a in XYZ {
                    h.push(format!("{n}_force_{a}_N"));
                }
                for a in XYZ {
                    h.push(format!("{n}_moment_{a}_Nm"));
                }
            }
        }
    }
    h
}

/// The values after `step`, in [`header`]'s order.
pub fn values(m: &AnyMsg, out: &mut Vec<f64>) {
    out.clear();
    match m {
        AnyMsg::Ship(s) => {
            out.push(s.t);
            out.extend_from_slice(&s.disp);
            out.extend_from_slice(&s.vel);
            out.extend_from_slice(&s.acc);
            out.push(s.wave_elevation);
        }
        AnyMsg::State(s) => {
            out.push(s.t);
            let n = s.n_dof as usize;
            out.extend_from_slice(&s.q[..n]);
            out.extend_from_slice(&s.v[..n]);
            for a in &s.anchors[..s.n_anchors as usize] {
                out.extend_from_slice(a);
            }
        }
        AnyMsg::Lashings(l) => {
            out.push(l.t);
            for x in l.used() {
                out.push(x.tension);
                out.extend_from_slice(&x.force);
                out.push(x.length);
                out.push(x.elongation);
                out.push(x.utilisation);
                out.push(x.slack as f64);
                out.extend_from_slice(&x.moment);
            }
        }
        AnyMsg::Supports(s) => {
            out.push(s.t);
            for x in s.used() {
                out.push(x.port_normal);
                out.extend_from_slice(&x.port_friction);
                out.push(x.starboard_normal);
                out.extend_from_slice(&x.starboard_friction);
                out.extend_from_slice(&x.force);
                out.extend_from_slice(&x.moment);
            }
        }
    }
}
