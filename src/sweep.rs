//! Parameter sweeps: a base scenario, axes over any of its fields, one in-process run per case.
//!
//! A sweep file (`sweeps/*.toml`):
//!
//! ```toml
//! name = "beam-period"
//! base = "paper"                 # the embedded scenario, or a scenario file relative to this one
//! set = ["motion.regular-wave.heading_deg=90", "solver.duration_s=300"]   # for every case
//! record = false                 # also write each case's MCAP
//! csm_method = "advanced"        # the prescriptive check run on each case
//!
//! [[axis]]                       # values of one field ...
//! field = "motion.regular-wave.period_s"
//! range = { from = 6.0, to = 16.0, step = 0.5 }   # or: values = [6.0, 6.5, ...]
//!
//! [[axis]]                       # ... or named cases that set several fields together
//! name = "position"
//! cases = [ { label = "1", set = { "placement.x_over_l" = 0.5 } }, ... ]
//! ```
//!
//! Cases are the Cartesian product of the axes, in order (the last axis varies fastest). One
//! field is the sweep's own: `lashings_per_side = N` keeps the first N lashings of each side,
//! to vary their number.

use std::collections::BTreeMap;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};
use lashsim_scenario::{PAPER_SCENARIO, PAPER_SCENARIO_NAME, Scenario, bounded};
use serde::{Deserialize, Serialize};

/// A field of a sweep (not of the scenario): keep the first N lashings of each side, in
/// scenario order, to vary the number of lashings.
pub const LASHINGS_PER_SIDE: &str = "lashings_per_side";

/// The most cases one sweep file may make. A sweep beyond this is a campaign for a cluster,
/// split over several files; the bound keeps a typo (a step of 1e-300) from exhausting memory.
pub const MAX_CASES: usize = 100_000;

/// The sweep file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// Name (default: the file's stem).
    pub name: Option<String>,
    /// `paper`, or a scenario file relative to the sweep file.
    #[serde(default = "paper")]
    pub base: String,
    /// Overrides applied to every case, before the axes'.
    #[serde(default)]
    pub set: Vec<String>,
    /// Write each case's recording too.
    #[serde(default)]
    pub record: bool,
    /// The prescriptive check's method for each case: advanced, alternative or paper.
    #[serde(default = "advanced")]
    pub csm_method: String,
    /// The axes.
    #[serde(default)]
    pub axis: Vec<Axis>,
}

fn paper() -> String {
    "paper".into()
}
fn advanced() -> String {
    "advanced".into()
}

/// One axis.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// The scenario field (dotted path, as for `--set`).
    pub field: Option<String>,
    /// Its values.
    pub values: Option<Vec<toml::Value>>,
    /// Or a range of values.
    pub range: Option<Range>,
    /// Name of an axis of cases.
    pub name: Option<String>,
    /// Cases that set several fields together.
    pub cases: Option<Vec<NamedCase>>,
}

/// `from`, `to` (inclusive) and `step`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Range {
    /// First value.
    pub from: f64,
    /// Last value (included when the steps land on it).
    pub to: f64,
    /// Step.
    pub step: f64,
}

/// One named case of an axis.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NamedCase {
    /// Label.
    pub label: String,
    /// Fields it sets.
    pub set: BTreeMap<String, toml::Value>,
}

/// One value along an axis: its label and the overrides it makes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AxisValue {
    /// The axis name (its field, for a field axis).
    pub axis: String,
    /// The value as text.
    pub label: String,
    /// The value as a number, when it is one.
    pub number: Option<f64>,
    /// Overrides.
    pub set: Vec<String>,
}

/// One case of a sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Case {
    /// Position in the sweep, from 0.
    pub index: usize,
    /// Stable id: index and a hash of the overrides.
    pub id: String,
    /// Its value on each axis.
    pub axes: Vec<AxisValue>,
    /// Every override, the sweep's then the axes'.
    pub overrides: Vec<String>,
}

/// A sweep ready to run.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// Name.
    pub name: String,
    /// The file it came from.
    pub file: PathBuf,
    /// Base scenario text and its name for messages.
    pub base_text: String,
    /// Name of the base for messages.
    pub base_name: String,
    /// Directory of the base (for files it names).
    pub base_dir: Option<PathBuf>,
    /// Write recordings.
    pub record: bool,
    /// The check's method.
    pub csm_method: lashsim_csm::Method,
    /// The axes' names.
    pub axis_names: Vec<String>,
    /// Every case.
    pub cases: Vec<Case>,
    /// Each case's expected cost, in the units of [`expected_cost`] (0 for a case `parse`
    /// was not asked to check).
    pub costs: Vec<f64>,
    /// What identifies the sweep's cases: a hash of the sweep file's text and of its base
    /// scenario's ([`Sweep::fingerprint`]).
    pub fingerprint: String,
}

/// The expected cost of running one case: steps × substeps × (coordinates + 10).
///
/// One evaluation of the equations of motion costs 345–359 ns on the rigid chassis's 11
/// coordinates and 654–687 ns on the modal flexible chassis's 30 (docs/performance.md): about
/// `coordinates + 10` in units of 17 ns. ETDRK4 and RK4 evaluate four times a substep either
/// way. The nodal reference chassis (30 coordinates, 899–1067 ns) comes out 1.5 times cheaper
/// than it is; the shards stay balanced to that factor on a sweep of nodal cases only.
pub fn expected_cost(built: &lashsim_scenario::Built) -> f64 {
    built.steps as f64 * built.substeps as f64 * (built.model.ndof() as f64 + 10.0)
}

/// The shard (0-based) each case of `costs` falls in, of `n`: the longest-processing-time
/// rule. Cases are taken by expected cost, the largest first (ties by index), each to the
/// shard with the least cost so far (ties to the lowest shard). Deterministic: the same sweep
/// gives the same shards on every machine.
pub fn shard_of_cases(costs: &[f64], n: usize) -> Vec<usize> {
    let mut order: Vec<usize> = (0..costs.len()).collect();
    order.sort_by(|&a, &b| costs[b].total_cmp(&costs[a]).then(a.cmp(&b)));
    // More shards than cases leaves the rest empty: each case has a shard of its own, the
    // lowest first, as the rule gives.
    let mut load = vec![0.0f64; n.min(costs.len()).max(1)];
    let mut shard = vec![0usize; costs.len()];
    for i in order {
        let k = (0..load.len()).min_by(|&a, &b| load[a].total_cmp(&load[b]).then(a.cmp(&b))).unwrap_or(0);
        shard[i] = k;
        load[k] += costs[i];
    }
    shard
}

fn toml_text(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => format!("{s:?}"),
        other => other.to_string(),
    }
}

fn label(v: &toml::Value) -> (String, Option<f64>) {
    match v {
        toml::Value::String(s) => (s.clone(), None),
        toml::Value::Integer(i) => (i.to_string(), Some(*i as f64)),
        // As a person reads it: 1e308, not 309 digits.
        toml::Value::Float(f) => (lashsim_scenario::num(*f), Some(*f)),
        other => (other.to_string(), None),
    }
}

/// FNV-1a, 64 bits, of `parts`, each ended by a zero byte.
fn fnv64(parts: &[String]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in parts {
        for b in p.bytes().chain([0u8]) {
            h ^= b as u64;
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    h
}

/// A stable short hash of a case's overrides (for resuming).
fn hash(parts: &[String]) -> String {
    format!("{:012x}", fnv64(parts) & 0xffff_ffff_ffff)
}

impl Sweep {
    /// Read a sweep file and check every case's scenario before anything runs.
    pub fn load(path: &Path) -> Result<Self> {
        let text = bounded::read_text(path, "a sweep file", bounded::CONFIG_LIMIT).map_err(|e| anyhow!("{e}"))?;
        Self::parse(&text, path, usize::MAX)
    }

    /// Parse the text of the sweep file at `path` (its base scenario is read relative to
    /// it), and check the scenarios of its first `check` cases (all of them for `load`).
    pub fn parse(text: &str, path: &Path, check: usize) -> Result<Self> {
        let f = path.display().to_string();
        let file: SweepFile = toml::from_str(text).map_err(|e| {
            let at = e.span().map(|s| {
                let line = text[..s.start].matches('\n').count() + 1;
                format!(":{line}")
            });
            anyhow!("{f}{}: {}", at.unwrap_or_default(), e.message().trim())
        })?;
        let name = file.name.clone().unwrap_or_else(|| {
            path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "sweep".into())
        });
        // The name becomes the results directory's: it must not lead out of it.
        lashsim_scenario::check_file_name("name", &name).map_err(|e| anyhow!("{f}: {e}"))?;
        let (base_text, base_name, base_dir) = if file.base == "paper" {
            (PAPER_SCENARIO.to_string(), PAPER_SCENARIO_NAME.to_string(), None)
        } else {
            let p = path.parent().unwrap_or(Path::new(".")).join(&file.base);
            let t = bounded::read_text(&p, "the base scenario", bounded::CONFIG_LIMIT)
                .map_err(|e| anyhow!("{f}: base: {e}"))?;
            (t, p.display().to_string(), p.parent().map(Path::to_path_buf))
        };
        let csm_method: lashsim_csm::Method =
            file.csm_method.parse().map_err(|e: String| anyhow!("{f}: csm_method: {e}"))?;
        let mut axes: Vec<Vec<AxisValue>> = Vec::new();
        let mut axis_names = Vec::new();
        for (i, a) in file.axis.iter().enumerate() {
            let here = format!("{f}: axis[{i}]");
            let values: Vec<AxisValue> = match (&a.field, &a.values, &a.range, &a.name, &a.cases) {
                (Some(field), Some(vs), None, None, None) => vs
                    .iter()
                    .map(|v| {
                        let (l, n) = label(v);
                        AxisValue {
                            axis: field.clone(),
                            label: l,
                            number: n,
                            set: vec![format!("{field}={}", toml_text(v))],
                        }
                    })
                    .collect(),
                (Some(field), None, Some(r), None, None) => {
                    if !(r.step > 0.0 && r.step.is_finite() && r.from.is_finite() && r.to.is_finite()) {
                        bail!("{here}.range: step must be positive and the ends finite");
                    }
                    let n = ((r.to - r.from) / r.step + 1e-9).floor();
                    if n < 0.0 {
                        bail!("{here}.range: `to` ({}) is below `from` ({}): the axis is empty", r.to, r.from);
                    }
                    // Counted before anything is allocated: a tiny step must not exhaust memory.
                    if n.is_nan() || n >= MAX_CASES as f64 {
                        bail!(
                            "{here}.range: from {} to {} in steps of {} makes {:.3e} values; a sweep has at most {MAX_CASES} cases",
                            r.from,
                            r.to,
                            r.step,
                            n + 1.0
                        );
                    }
                    (0..=n as usize)
                        .map(|k| {
                            // Rounded to 1e-9 so that 6 + 0.5·k prints as 6.5, not 6.499999.
                            let v = ((r.from + k as f64 * r.step) * 1e9).round() / 1e9;
                            AxisValue {
                                axis: field.clone(),
                                label: lashsim_scenario::num(v),
                                number: Some(v),
                                set: vec![format!("{field}={v:?}")],
                            }
                        })
                        .collect()
                }
                (None, None, None, Some(name), Some(cases)) => cases
                    .iter()
                    .map(|c| AxisValue {
                        axis: name.clone(),
                        label: c.label.clone(),
                        number: c.label.parse().ok(),
                        set: c.set.iter().map(|(k, v)| format!("{k}={}", toml_text(v))).collect(),
                    })
                    .collect(),
                _ => bail!("{here}: give `field` with `values` or `range`, or `name` with `cases`"),
            };
            if values.is_empty() {
                bail!(
                    "{here} ({}): the axis is empty",
                    a.field.as_ref().or(a.name.as_ref()).map_or("?", |s| s.as_str())
                );
            }
            axis_names.push(values[0].axis.clone());
            axes.push(values);
        }
        // The Cartesian product, last axis fastest; its size is checked before it is made.
        let total = axes.iter().try_fold(1usize, |acc, v| acc.checked_mul(v.len()).filter(|&n| n <= MAX_CASES));
        if total.is_none() {
            let sizes: Vec<String> = axes.iter().map(|v| v.len().to_string()).collect();
            bail!(
                "{f}: the axes ({} values) make more than {MAX_CASES} cases; split the sweep into several files",
                sizes.join(" × ")
            );
        }
        let mut combos: Vec<Vec<AxisValue>> = vec![Vec::new()];
        for values in &axes {
            combos = combos
                .into_iter()
                .flat_map(|c| {
                    values.iter().map(move |v| {
                        let mut c = c.clone();
                        c.push(v.clone());
                        c
                    })
                })
                .collect();
        }
        let mut cases = Vec::with_capacity(combos.len());
        for (index, axes) in combos.into_iter().enumerate() {
            let mut overrides = file.set.clone();
            overrides.extend(axes.iter().flat_map(|a| a.set.iter().cloned()));
            let id = format!("{index:04}-{}", hash(&overrides));
            cases.push(Case { index, id, axes, overrides });
        }
        let fingerprint = {
            let h = fnv64(&[text.to_string(), base_text.clone()]);
            format!("{h:016x}")
        };
        let costs = vec![0.0; cases.len()];
        let mut sweep = Self {
            fingerprint,
            costs,
            name,
            file: path.to_path_buf(),
            base_text,
            base_name,
            base_dir,
            record: file.record,
            csm_method,
            axis_names,
            cases,
        };
        // A value the scenario refuses, a model it cannot build, a unit the prescriptive check
        // refuses, or (when recording) a model the messages cannot carry, is an error now, not
        // in the middle of the sweep after other cases have run.
        for i in 0..sweep.cases.len().min(check) {
            let c = &sweep.cases[i];
            let cost = sweep
                .scenario(c)
                .and_then(|s| csm(&s, &sweep.base_name, sweep.csm_method).map(|_| s))
                .and_then(|s| Ok(s.build(&sweep.base_name)?))
                .and_then(|b| match sweep.record {
                    true => {
                        lashsim_bus::node::check_capacity(&b).map_err(|e| anyhow!("record = true: {e}")).map(|()| b)
                    }
                    false => Ok(b),
                })
                .map(|b| expected_cost(&b))
                .map_err(|e| anyhow!("{f}: case {} ({}): {e:#}", c.index, c.describe()))?;
            sweep.costs[i] = cost;
        }
        Ok(sweep)
    }

    /// A case's scenario, parsed and validated (not built).
    pub fn scenario(&self, case: &Case) -> Result<Scenario> {
        let (per_side, overrides): (Vec<&String>, Vec<&String>) =
            case.overrides.iter().partition(|o| o.trim_start().starts_with(&format!("{LASHINGS_PER_SIDE}=")));
        let overrides: Vec<String> = overrides.into_iter().cloned().collect();
        let mut s = Scenario::parse(&self.base_text, &self.base_name, &overrides)?;
        if let Some(o) = per_side.last() {
            let raw = o.split_once('=').map_or("", |(_, v)| v.trim());
            let n: usize =
                raw.parse().map_err(|_| anyhow!("{LASHINGS_PER_SIDE}: `{raw}` is not a whole number of lashings"))?;
            let mut per: BTreeMap<&str, usize> = BTreeMap::new();
            for l in &s.lashings {
                *per.entry(l.side.name()).or_default() += 1;
            }
            let most = per.values().copied().max().unwrap_or(0);
            if !(1..=most).contains(&n) {
                bail!(
                    "{LASHINGS_PER_SIDE}: {n}: keep 1 to {most} (the base scenario {} has {most} a side at most)",
                    self.base_name
                );
            }
            let mut kept = BTreeMap::new();
            s.lashings.retain(|l| {
                let k = kept.entry(l.side.name()).or_insert(0usize);
                *k += 1;
                *k <= n
            });
        }
        s.base_dir = self.base_dir.clone();
        Ok(s)
    }
}

impl Case {
    /// `axis=value, ...`.
    pub fn describe(&self) -> String {
        self.axes.iter().map(|a| format!("{}={}", a.axis, a.label)).collect::<Vec<_>>().join(", ")
    }
}

/// Per lashing, in a case's results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LashingResult {
    /// Id.
    pub id: String,
    /// Side.
    pub side: String,
    /// Peak tension in the statistics window, kN.
    pub peak_kn: f64,
    /// Mean tension in the statistics window, kN.
    pub mean_kn: f64,
    /// Peak / MSL.
    pub utilisation: f64,
    /// Largest tension over the whole run, start-up included, kN.
    #[serde(default)]
    pub run_max_kn: f64,
    /// MSL, kN.
    pub msl_kn: f64,
    /// The peaks in the statistics window: the largest tension between successive
    /// up-crossings of the mean, kN.
    pub peaks_kn: Vec<f64>,
}

/// The prescriptive check's result for a case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CsmResult {
    /// Method.
    pub method: String,
    /// Every balance holds.
    pub pass: bool,
    /// The balance with the smallest margin relative to its demand.
    pub worst: String,
    /// Its margin, in its unit.
    pub worst_margin: f64,
    /// kN or kN·m.
    pub worst_unit: String,
    /// Where the arrangement lies outside the method's assumptions (`lashsim csm` prints them).
    #[serde(default)]
    pub warnings: Vec<String>,
}

/// What made a case's result: the sweep (its file's and base scenario's text) and the build.
/// A sweep that resumes takes a finished case only if the same sweep and build made it: the
/// case's overrides alone do not say whether its base scenario or the physics changed since.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Provenance {
    /// [`Sweep::fingerprint`].
    pub fingerprint: String,
    /// lashsim's version.
    pub version: String,
    /// Its git revision.
    pub revision: String,
}

impl Provenance {
    /// This build running `sweep`.
    pub fn of(sweep: &Sweep) -> Self {
        let (version, revision) = lashsim_recording::version();
        Provenance { fingerprint: sweep.fingerprint.clone(), version, revision }
    }
}

impl std::fmt::Display for Provenance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.version.is_empty() {
            return f.write_str("an unknown build (a result file written before lashsim kept its provenance)");
        }
        write!(f, "lashsim {} (revision {}) from sweep fingerprint {}", self.version, self.revision, self.fingerprint)
    }
}

/// One case's results.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseResult {
    /// The case.
    pub case: Case,
    /// What made it (empty in result files from before it was kept).
    #[serde(default)]
    pub provenance: Provenance,
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Start of the statistics window, s: peaks, means and utilisation are taken from here
    /// to the end.
    #[serde(default)]
    pub statistics_from_s: f64,
    /// Why the window starts there.
    #[serde(default)]
    pub statistics_window: String,
    /// Per lashing.
    pub lashings: Vec<LashingResult>,
    /// Peak vertical reaction of the trestle (both sides together) in the window, kN.
    pub trestle_peak_kn: f64,
    /// Peak vertical reaction of the suspension, kN.
    pub suspension_peak_kn: f64,
    /// The prescriptive check.
    pub csm: CsmResult,
    /// The run's dynamic verdict.
    #[serde(default)]
    pub verdict: CaseVerdict,
}

/// A case's dynamic verdict, as `simulate` prints it (`docs/verdict.md`).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct CaseVerdict {
    /// The lashings hold and the cargo stays.
    pub holds: bool,
    /// `lashings hold` or `FAILS: ...`.
    pub line: String,
    /// What the peaks were judged against.
    pub criterion: String,
    /// Events in the run.
    pub events: usize,
    /// When the first failure happened, s.
    pub first_failure_s: Option<f64>,
    /// `holds`, `over-criterion`, `lashing-parted` or `cargo-lost`: the worst outcome.
    pub outcome: String,
    /// A lashing parted.
    pub parted: bool,
    /// The cargo was lost.
    pub lost: bool,
}

impl CaseVerdict {
    fn of(v: &crate::verdict::Verdict) -> Self {
        let parted = v.lashings.iter().any(|l| l.parted_s.is_some());
        let cargo_lost = lashsim_model::EventKind::CargoLost.name();
        let lost = v.events.iter().any(|e| e.kind == cargo_lost);
        let first_failure_s = v
            .lashings
            .iter()
            .flat_map(|l| [l.parted_s, l.first_over_s])
            .flatten()
            .chain(v.events.iter().filter(|e| e.kind == cargo_lost).map(|e| e.t))
            .fold(None, |a: Option<f64>, t| Some(a.map_or(t, |a| a.min(t))));
        let outcome = if lost {
            "cargo-lost"
        } else if parted {
            "lashing-parted"
        } else if !v.holds {
            "over-criterion"
        } else {
            "holds"
        };
        Self {
            holds: v.holds,
            line: v.line.clone(),
            criterion: v.criterion.to_string(),
            events: v.events.len(),
            first_failure_s,
            outcome: outcome.into(),
            parted,
            lost,
        }
    }
}

/// Peaks of a series: the maximum between successive up-crossings of `mean` (the
/// zero-up-crossing convention of wave statistics, on the tension less its mean).
pub fn peaks(series: &[f64], mean: f64) -> Vec<f64> {
    let mut out = Vec::new();
    let mut current: Option<f64> = None;
    for w in series.windows(2) {
        if w[0] < mean && w[1] >= mean {
            if let Some(p) = current.take() {
                out.push(p);
            }
            current = Some(w[1]);
        } else if let Some(p) = current.as_mut() {
            *p = p.max(w[1]);
        }
    }
    out
}

/// The mean of the highest `1/n` of `values` (at least one value).
pub fn mean_of_highest(values: &[f64], n: usize) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_by(|a, b| b.total_cmp(a));
    let k = (v.len() / n).max(1);
    Some(v[..k].iter().sum::<f64>() / k as f64)
}

/// The prescriptive check of a case's scenario, as `lashsim csm` computes it.
pub fn csm(scenario: &Scenario, name: &str, method: lashsim_csm::Method) -> Result<CsmResult> {
    let unit = scenario.cargo_unit(name, None, method)?;
    let report = lashsim_csm::check(&unit, method).map_err(|e| anyhow!("{name}: {e}"))?;
    let balances: Vec<&lashsim_csm::Check> = report.checks.iter().filter(|c| c.check != "rule of thumb").collect();
    let worst = balances
        .iter()
        .min_by(|a, b| (a.margin / a.demand.abs().max(1e-9)).total_cmp(&(b.margin / b.demand.abs().max(1e-9))))
        .ok_or_else(|| anyhow!("{name}: the check made no balances"))?;
    let method = match unit.tables {
        lashsim_csm::Tables::Exact => method.name().to_string(),
        t => format!("{} ({t} tables)", method.name()),
    };
    Ok(CsmResult {
        method,
        pass: balances.iter().all(|c| c.ok),
        worst: format!("{} ({})", worst.check, worst.side),
        worst_margin: worst.margin,
        worst_unit: worst.unit.to_string(),
        warnings: report.warnings.clone(),
    })
}

/// Run one case in process; `record` names its MCAP file. Returns the case's scenario too.
pub fn run_case(sweep: &Sweep, case: &Case, record: Option<&Path>) -> Result<(CaseResult, Scenario)> {
    let scenario = sweep.scenario(case)?;
    let built = scenario.build(&sweep.base_name)?;
    let p = built.model.params().clone();
    let n = p.lashings.len();
    let mut series: Vec<Vec<f64>> = vec![Vec::with_capacity(built.steps as usize + 1); n];
    let mut supports = vec![0.0f64; p.supports.len()];
    let mut recorder = match record {
        Some(path) => {
            lashsim_bus::node::check_capacity(&built).map_err(|e| anyhow!("case {}: {e}", case.id))?;
            // The case's own scenario: its overrides (one of them the sweep's own
            // `lashings_per_side`) are already applied.
            let info = lashsim_recording::run_info(&built, &case.id, &scenario.name, &scenario.to_toml(), &[]);
            // The case file is the sweep's own state: a case run again (`--fresh`, or one that
            // did not finish) replaces its own earlier recording.
            Some(lashsim_recording::start(path, true, &[sweep.file.as_path()], &info)?)
        }
        None => None,
    };
    let mut failed = None;
    let mut maxima = vec![0.0f64; p.lashings.len()];
    let mut summary = lashsim_run::SummaryBuilder::new(&built);
    let result = lashsim_run::run_until(&built, built.steps, |step| {
        let (k, ship, sim, out) = (step.k, step.ship, step.sim, step.out);
        summary.push(out);
        let inside = built.statistics.holds(out.t);
        for ((s, m), l) in series.iter_mut().zip(&mut maxima).zip(&out.lashings) {
            *m = m.max(l.tension);
            if inside {
                s.push(l.tension);
            }
        }
        for (i, s) in supports.iter_mut().enumerate() {
            if inside {
                *s = s.max(out.support_reaction(i));
            }
        }
        if let Some(r) = recorder.as_mut()
            && let Err(e) = r.push(1, k, ship, sim, out, step.events)
        {
            failed = Some(e);
            return ControlFlow::Break(());
        }
        ControlFlow::Continue(())
    });
    if let Some(e) = failed {
        return Err(e);
    }
    let completed = matches!(&result, Ok(f) if f.completed(built.steps));
    if let Some(r) = recorder {
        r.finish(completed)?;
    }
    let finished = result.with_context(|| format!("case {} ({})", case.index, case.describe()))?;
    let verdict = CaseVerdict::of(&summary.verdict(&built, &finished.outcome));
    let lashings = p
        .lashings
        .iter()
        .zip(&series)
        .zip(&maxima)
        .map(|((l, s), run_max)| {
            let mean = s.iter().sum::<f64>() / s.len().max(1) as f64;
            let peak = s.iter().copied().fold(0.0, f64::max);
            LashingResult {
                id: l.id.clone(),
                side: l.side.name().to_string(),
                peak_kn: peak / 1e3,
                mean_kn: mean / 1e3,
                utilisation: peak / l.msl,
                run_max_kn: run_max / 1e3,
                msl_kn: l.msl / 1e3,
                peaks_kn: peaks(s, mean).into_iter().map(|x| x / 1e3).collect(),
            }
        })
        .collect();
    let peak_of = |kind: lashsim_model::SupportKind| {
        p.supports.iter().zip(&supports).filter(|(s, _)| s.kind == kind).map(|(_, v)| *v / 1e3).fold(0.0, f64::max)
    };
    let csm = csm(&scenario, &sweep.base_name, sweep.csm_method)?;
    let result = CaseResult {
        case: case.clone(),
        provenance: Provenance::of(sweep),
        duration_s: built.steps as f64 * built.step,
        statistics_from_s: built.statistics.from_s,
        statistics_window: built.statistics.reason.clone(),
        lashings,
        trestle_peak_kn: peak_of(lashsim_model::SupportKind::Trestle),
        suspension_peak_kn: peak_of(lashsim_model::SupportKind::Suspension),
        csm,
        verdict,
    };
    Ok((result, scenario))
}

/// Statistics over cases that differ only in their seed (irregular seas): per lashing, the
/// maximum, the means of the highest third and thousandth of all their peaks, and the
/// probability of exceeding MSL within one case's duration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeaStateStats {
    /// The other axes' values.
    pub group: String,
    /// Seeds pooled.
    pub seeds: usize,
    /// Duration of each, s.
    pub duration_s: f64,
    /// Per lashing.
    pub lashings: Vec<LashingStats>,
    /// The probability per simulated hour that a lashing parts and that the cargo is lost.
    pub risk: GroupRisk,
}

/// One lashing's statistics over seeds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LashingStats {
    /// Id.
    pub id: String,
    /// Peaks counted over all seeds.
    pub peaks: usize,
    /// Largest tension of any seed, kN.
    pub max_kn: f64,
    /// Mean of the highest third of the peaks, kN.
    pub mean_highest_third_kn: f64,
    /// Mean of the highest thousandth of the peaks (at least one), kN.
    pub mean_highest_thousandth_kn: f64,
    /// MSL, kN.
    pub msl_kn: f64,
    /// Fraction of the seeds whose run exceeded MSL.
    pub p_exceed_observed: f64,
    /// Probability of exceeding MSL in the duration, from Rayleigh-distributed peak
    /// amplitudes above the mean fitted to the observed ones.
    pub p_exceed_rayleigh: f64,
}

/// The probability per simulated hour that something happens, from `k` of `n` seeds of
/// `duration_s` each in which it happened, with a 95 % interval.
///
/// Method: the fraction k/n of seeds estimates the probability within one run; its exact
/// binomial (Clopper–Pearson) 95 % interval bounds it; each is turned into a probability per
/// hour assuming the event comes at a constant rate (a Poisson process: `P_T = 1 − e^{−λT}`,
/// so `P_hour = 1 − (1 − P_T)^{3600/T}`). The runs' start-up transients count as exposure.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PerHour {
    /// Seeds in which it happened.
    pub k: usize,
    /// Seeds.
    pub n: usize,
    /// Probability per simulated hour.
    pub p: f64,
    /// 95 % interval, lower bound.
    pub low: f64,
    /// 95 % interval, upper bound.
    pub high: f64,
}

/// `P(X ≤ k)` for X binomial(n, p).
fn binomial_cdf(k: usize, n: usize, p: f64) -> f64 {
    if p <= 0.0 {
        return 1.0;
    }
    if p >= 1.0 {
        return if k >= n { 1.0 } else { 0.0 };
    }
    let (lp, lq) = (p.ln(), (-p).ln_1p());
    let mut log_c = 0.0f64; // ln C(n, 0)
    let mut sum = 0.0;
    for i in 0..=k.min(n) {
        if i > 0 {
            log_c += ((n - i + 1) as f64).ln() - (i as f64).ln();
        }
        sum += (log_c + i as f64 * lp + (n - i) as f64 * lq).exp();
    }
    sum.min(1.0)
}

/// The Clopper–Pearson interval of a binomial proportion, k of n, at confidence 1 − alpha:
/// each bound by bisection on the binomial distribution (exact, no tables).
pub fn clopper_pearson(k: usize, n: usize, alpha: f64) -> (f64, f64) {
    let solve = |f: &dyn Fn(f64) -> f64| {
        // f increases in p from negative to positive.
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if f(mid) < 0.0 { lo = mid } else { hi = mid }
        }
        0.5 * (lo + hi)
    };
    let low = if k == 0 { 0.0 } else { solve(&|p| (1.0 - binomial_cdf(k - 1, n, p)) - alpha / 2.0) };
    let high = if k == n { 1.0 } else { solve(&|p| alpha / 2.0 - binomial_cdf(k, n, p)) };
    (low, high)
}

impl PerHour {
    /// From `k` of `n` runs of `duration_s` each.
    pub fn new(k: usize, n: usize, duration_s: f64) -> Self {
        let per_hour = |p_run: f64| {
            if p_run >= 1.0 { 1.0 } else { -(3600.0 / duration_s * (-p_run).ln_1p()).exp_m1() }
        };
        let (low, high) = clopper_pearson(k, n, 0.05);
        Self { k, n, p: per_hour(k as f64 / n as f64), low: per_hour(low), high: per_hour(high) }
    }
}

/// The probabilities per simulated hour for a group of seeds: a lashing parts, the cargo is lost.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GroupRisk {
    /// Any lashing parts.
    pub lashing_parts: PerHour,
    /// The cargo is lost.
    pub cargo_lost: PerHour,
}

/// The probability that the largest of `n` peaks exceeds `threshold`, for peak amplitudes
/// a above `mean` that are Rayleigh distributed, P(a > x) = exp(−x²/(2σ²)) (the narrow-band
/// result for the maxima of a Gaussian process). σ is fitted to the upper tail, through the
/// Rayleigh relation a₁/₃ = 2σ for the mean of the highest third: the many small peaks of
/// the trailer's own higher-frequency oscillation would otherwise pull it down.
pub fn rayleigh_exceedance(peaks: &[f64], mean: f64, threshold: f64, n: f64) -> f64 {
    let amplitudes: Vec<f64> = peaks.iter().map(|p| (p - mean).max(0.0)).collect();
    let Some(a_third) = mean_of_highest(&amplitudes, 3) else { return 0.0 };
    let two_sigma2 = a_third * a_third / 2.0;
    if two_sigma2 <= 0.0 {
        return if threshold <= mean { 1.0 } else { 0.0 };
    }
    let x = (threshold - mean).max(0.0);
    let p_one = (-x * x / two_sigma2).exp();
    // 1 − (1 − p)ⁿ, without losing a small p to rounding.
    -(n * (-p_one).ln_1p()).exp_m1()
}

/// Pool cases by every axis but `seed_axis`.
pub fn sea_state_stats(results: &[CaseResult], seed_axis: &str) -> Vec<SeaStateStats> {
    let mut groups: BTreeMap<String, Vec<&CaseResult>> = BTreeMap::new();
    for r in results {
        let key: Vec<String> =
            r.case.axes.iter().filter(|a| a.axis != seed_axis).map(|a| format!("{}={}", a.axis, a.label)).collect();
        groups.entry(key.join(", ")).or_default().push(r);
    }
    groups
        .into_iter()
        .map(|(group, rs)| {
            let n_lash = rs[0].lashings.len();
            let lashings = (0..n_lash)
                .map(|i| {
                    let all: Vec<f64> = rs.iter().flat_map(|r| r.lashings[i].peaks_kn.iter().copied()).collect();
                    let msl = rs[0].lashings[i].msl_kn;
                    let mean = rs.iter().map(|r| r.lashings[i].mean_kn).sum::<f64>() / rs.len() as f64;
                    let per_case = all.len() as f64 / rs.len() as f64;
                    LashingStats {
                        id: rs[0].lashings[i].id.clone(),
                        peaks: all.len(),
                        max_kn: rs.iter().map(|r| r.lashings[i].peak_kn).fold(0.0, f64::max),
                        mean_highest_third_kn: mean_of_highest(&all, 3).unwrap_or(0.0),
                        mean_highest_thousandth_kn: mean_of_highest(&all, 1000).unwrap_or(0.0),
                        msl_kn: msl,
                        p_exceed_observed: rs.iter().filter(|r| r.lashings[i].peak_kn >= msl).count() as f64
                            / rs.len() as f64,
                        p_exceed_rayleigh: rayleigh_exceedance(&all, mean, msl, per_case),
                    }
                })
                .collect();
            let duration = rs[0].duration_s;
            let risk = GroupRisk {
                lashing_parts: PerHour::new(rs.iter().filter(|r| r.verdict.parted).count(), rs.len(), duration),
                cargo_lost: PerHour::new(rs.iter().filter(|r| r.verdict.lost).count(), rs.len(), duration),
            };
            SeaStateStats { group, seeds: rs.len(), duration_s: duration, lashings, risk }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 31, N17: `lashings_per_side = 0` was refused by the prescriptive check of its
    /// case, after the cases before it had run; 100 (of 4) kept all four without a word. Both
    /// are refused now by the check of every case that comes before any runs.
    #[test]
    fn every_case_is_checked_before_any_runs() {
        for (v, want) in [("0", "lashings_per_side: 0: keep 1 to 4"), ("100", "lashings_per_side: 100: keep 1 to 4")] {
            let text = format!("name = \"n17\"\n[[axis]]\nfield = \"lashings_per_side\"\nvalues = [2, {v}]\n");
            let e = format!("{:#}", Sweep::parse(&text, Path::new("n17.toml"), usize::MAX).unwrap_err());
            assert!(e.contains(&format!("case 1 (lashings_per_side={v})")) && e.contains(want), "{e}");
        }
    }

    /// Issue 31, N18: a case was named with its value in 309 digits.
    #[test]
    fn a_case_is_named_with_its_value_as_given() {
        let text = "name = \"n18\"\n[[axis]]\nfield = \"csm.breadth_m\"\nvalues = [2.5, 1e308]\n";
        let e = format!("{:#}", Sweep::parse(text, Path::new("n18.toml"), usize::MAX).unwrap_err());
        assert!(e.contains("case 1 (csm.breadth_m=1e308)"), "{e}");
        let text = "name = \"n18\"\n[[axis]]\nfield = \"placement.x_over_l\"\nvalues = [0.00005, 0.5]\n";
        let s = Sweep::parse(text, Path::new("n18.toml"), 0).unwrap();
        assert_eq!(s.cases[0].describe(), "placement.x_over_l=5e-5");
        assert_eq!(s.cases[1].describe(), "placement.x_over_l=0.5");
    }

    #[test]
    fn peaks_of_a_sine_are_its_crests() {
        let s: Vec<f64> = (0..10_000).map(|i| 5.0 + 2.0 * (i as f64 * 0.01).sin()).collect();
        let p = peaks(&s, 5.0);
        // 100 s of a 2π s period: up-crossings at 2π, 4π, ... 30π, so 14 whole cycles
        // between them (the part before the first and after the last is not a cycle).
        assert_eq!(p.len(), 14);
        assert!(p.iter().all(|x| (x - 7.0).abs() < 1e-3), "{p:?}");
    }

    #[test]
    fn rayleigh_exceedance_recovers_a_known_distribution() {
        // 10 000 peaks at the quantiles of a Rayleigh distribution with σ = 1 about 2.0.
        let n = 10_000;
        let peaks: Vec<f64> = (0..n).map(|i| 2.0 + (-2.0 * (1.0 - (i as f64 + 0.5) / n as f64).ln()).sqrt()).collect();
        // P(a > 4.5) = exp(−4.5²/2) for one peak; of 1000 peaks, 1 − (1 − p)¹⁰⁰⁰.
        let p = (-4.5f64 * 4.5 / 2.0).exp();
        let want = 1.0 - (1.0 - p).powi(1000);
        let got = rayleigh_exceedance(&peaks, 2.0, 6.5, 1000.0);
        // (a₁/₃ is 2.0025σ for a Rayleigh distribution, not quite 2σ.)
        assert!((got / want - 1.0).abs() < 0.05, "{got} against {want}");
        assert_eq!(rayleigh_exceedance(&peaks, 2.0, 2.0, 10.0), 1.0);
        // Far out it stays positive rather than rounding to zero.
        assert!(rayleigh_exceedance(&peaks, 2.0, 14.0, 1000.0) > 0.0);
    }

    /// Against published values of the exact (Clopper–Pearson) interval: 0 of 10 gives
    /// [0, 0.3085], 5 of 10 gives [0.1871, 0.8129], 10 of 10 gives [0.6915, 1]
    /// (Clopper and Pearson 1934; the same figures as R's `binom.test`).
    #[test]
    fn clopper_pearson_matches_its_published_values() {
        let close = |a: f64, b: f64| (a - b).abs() < 5e-5;
        let (l, h) = clopper_pearson(0, 10, 0.05);
        assert!(l == 0.0 && close(h, 0.3085), "{l} {h}");
        let (l, h) = clopper_pearson(5, 10, 0.05);
        assert!(close(l, 0.1871) && close(h, 0.8129), "{l} {h}");
        let (l, h) = clopper_pearson(10, 10, 0.05);
        assert!(close(l, 0.6915) && h == 1.0, "{l} {h}");
        // Per hour from runs of an hour is the fraction itself; from half-hour runs, 1 − (1 − p)².
        assert!((PerHour::new(5, 10, 3600.0).p - 0.5).abs() < 1e-12);
        assert!((PerHour::new(5, 10, 1800.0).p - 0.75).abs() < 1e-12);
    }

    #[test]
    fn means_of_the_highest() {
        let v: Vec<f64> = (1..=9).map(f64::from).collect();
        assert_eq!(mean_of_highest(&v, 3), Some(8.0));
        assert_eq!(mean_of_highest(&v, 1000), Some(9.0));
        assert_eq!(mean_of_highest(&[], 3), None);
    }
}
