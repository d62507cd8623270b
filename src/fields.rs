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
    /// Coordinate names, e.g. `chassis_x`.
    pub dofs: Vec<String>,
    /// Their units, `m` or `rad`.
    pub dof_units: Vec<String>,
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
    /// From a live run's description ([`lashsim_messages::RunDescriptionMsg`]).
    pub fn from_description(d: &lashsim_messages::RunDescriptionMsg) -> Self {
        use lashsim_messages::def::text;
        let lashings = &d.lashings[..d.n_lashings as usize];
        let dofs = &d.dofs[..d.n_dof as usize];
        Self {
            lashings: d.lashing_ids(),
            lashing_sides: lashings
                .iter()
                .map(|l| if l.side == 1 { "starboard" } else { "port" }.to_string())
                .collect(),
            lashing_msl_n: lashings.iter().map(|l| l.msl).collect(),
            supports: d.support_names().iter().map(|s| slug(s)).collect(),
            dofs: dofs.iter().map(|x| slug(text(&x.name))).collect(),
            dof_units: dofs.iter().map(|x| if x.angle == 1 { "rad" } else { "m" }.to_string()).collect(),
        }
    }

    /// From the scenario a recording ran (see [`lashsim_recording::read::Recording::scenario`]), falling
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
            labels.dofs = (0..model.ndof()).map(|i| slug(&model.dof_name(i))).collect();
            labels.dof_units =
                (0..model.ndof()).map(|i| if model.dof_is_angle(i) { "rad" } else { "m" }.to_string()).collect();
        }
        labels
    }
}

/// Names every sequence entry as the run does: a lashing by its id (`L1`), a support by its
/// name, a coordinate by its name with its unit, a friction anchor by its support and side;
/// generic names where the scenario is not known.
impl lashsim_messages::Labels for Labels {
    fn entry(&self, seq: &str, i: usize) -> (String, Option<String>) {
        let unit = |i: usize| self.dof_units.get(i).cloned();
        match seq {
            "lashings" => (self.lashings.get(i).cloned().unwrap_or_else(|| format!("lashing{i}")), None),
            "supports" => (self.support(i), None),
            "q" => (self.dof(i), unit(i)),
            "v" => (self.dof(i), unit(i).map(|u| format!("{u}/s"))),
            "anchors" => (format!("{}_{}_anchor", self.support(i / 2), ["port", "starboard"][i % 2]), None),
            _ => (format!("{seq}{i}"), None),
        }
    }
}

impl Labels {
    fn support(&self, i: usize) -> String {
        self.supports.get(i).cloned().unwrap_or_else(|| format!("support{i}"))
    }
    fn dof(&self, i: usize) -> String {
        self.dofs.get(i).cloned().unwrap_or_else(|| format!("q{i}"))
    }
}

/// A number as every CSV and `echo` line writes it: the shortest text that parses back to the
/// same `f64`, in plain decimals from 1e-4 to 1e15 and in exponent form outside (5.69e-12,
/// not 0.00000000000569…).
pub fn number(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e15).contains(&x.abs()) { format!("{x}") } else { format!("{x:e}") }
}

/// The ship-motion CSV dialect, one for `lashsim export` and `lashsim motion --csv` alike and
/// the one `[motion.csv]` replays: `step, time_s`, then per degree of freedom its displacement
/// (`surge_m` … `roll_rad` …), rate (`…_rate_<unit>_per_s`) and acceleration
/// (`…_accel_<unit>_per_s2`), then `wave_elevation_m`, every value in SI units: the column
/// names of [`lashsim_messages::ShipMotionMsg`]'s definition.
pub fn ship_motion_header() -> Vec<String> {
    use lashsim_messages::{Message, Wire};
    lashsim_messages::ShipMotionMsg::ZERO.column_names(&lashsim_messages::def::Generic)
}

/// Column names, with units, of a message (its variable-length parts sized as in `m`): the
/// message definition's field walk, with the run's names for lashings, supports and
/// coordinates.
pub fn header(m: &AnyMsg, labels: &Labels) -> Vec<String> {
    m.column_names(labels)
}

/// The values in [`header`]'s order (the step first, as a number).
pub fn values(m: &AnyMsg, out: &mut Vec<f64>) {
    m.values(out);
}

/// One `echo` line: `name=value` for every column, the step (the first) as an integer.
pub fn echo_line(names: &[String], values: &[f64]) -> String {
    let mut line = String::new();
    for (i, (n, v)) in names.iter().zip(values).enumerate() {
        if i > 0 {
            line.push(' ');
        }
        line.push_str(n);
        line.push('=');
        line.push_str(&if i == 0 { (*v as u64).to_string() } else { number(*v) });
    }
    line
}

/// One CSV row in [`header`]'s order, the step (the first) as an integer, into `line`.
pub fn csv_row(values: &[f64], line: &mut String) {
    line.clear();
    for (i, v) in values.iter().enumerate() {
        if i > 0 {
            line.push(',');
        }
        line.push_str(&if i == 0 { (*v as u64).to_string() } else { number(*v) });
    }
}
