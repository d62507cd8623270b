//! Replay of a recorded motion time series from CSV.
//!
//! # Format
//! A header row names each column with its unit: `time_s`, then any of `surge_m`, `sway_m`,
//! `heave_m`, `roll_deg`, `pitch_deg`, `yaw_deg` (angles also in `_rad`), and
//! `wave_elevation_m`. Rates and
//! accelerations may be given too: `roll_rate_deg_per_s`, `roll_accel_deg_per_s2`,
//! `heave_rate_m_per_s`, `heave_accel_m_per_s2`, and so on. Columns may come in any order; a
//! degree of freedom without a column is zero. A `step` column (the exchange step, which
//! `lashsim export` and `lashsim motion --csv` write first) is read over, so their files replay
//! as they are.
//!
//! # Derivatives and resampling
//! Each column is interpolated by a natural cubic spline through its samples, so that the
//! motion is resampled to any step. Where a rate or acceleration column is absent it is the
//! spline's derivative: the rate from the displacement's spline, the acceleration from the
//! rate column's spline if there is one, else the displacement's second derivative. The
//! spline is C², so displacement, rate and acceleration stay consistent; its derivatives are
//! accurate to O(Δt²) away from the first and last few samples (the natural end conditions
//! set the second derivative to zero there).

use crate::{ShipMotion, dof};

/// A refused CSV file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}:{line}: {reason}")]
pub struct ReplayError {
    /// File.
    pub file: String,
    /// 1-based line (1 is the header).
    pub line: usize,
    /// What is wrong.
    pub reason: String,
}

/// A natural cubic spline.
#[derive(Clone, Debug, PartialEq)]
pub struct Spline {
    x: Vec<f64>,
    y: Vec<f64>,
    m: Vec<f64>,
}

impl Spline {
    /// The natural cubic spline through `(x, y)`, x strictly increasing, at least 2 points.
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Self {
        let n = x.len();
        let mut m = vec![0.0; n];
        if n > 2 {
            // Tridiagonal system for the second derivatives (Thomas algorithm).
            let mut c = vec![0.0; n];
            let mut d = vec![0.0; n];
            for i in 1..n - 1 {
                let (h0, h1) = (x[i] - x[i - 1], x[i + 1] - x[i]);
                let a = h0 / 6.0;
                let b = (h0 + h1) / 3.0;
                let cc = h1 / 6.0;
                let r = (y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0;
                let denom = b - a * c[i - 1];
                c[i] = cc / denom;
                d[i] = (r - a * d[i - 1]) / denom;
            }
            for i in (1..n - 1).rev() {
                m[i] = d[i] - c[i] * m[i + 1];
            }
        }
        Self { x, y, m }
    }

    /// Value, first and second derivative at `t` (clamped to the range).
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        let n = self.x.len();
        let t = t.clamp(self.x[0], self.x[n - 1]);
        let i = match self.x.binary_search_by(|v| v.total_cmp(&t)) {
            Ok(i) => i.min(n - 2),
            Err(i) => (i.max(1) - 1).min(n - 2),
        };
        let h = self.x[i + 1] - self.x[i];
        let (a, b) = ((self.x[i + 1] - t) / h, (t - self.x[i]) / h);
        let (m0, m1) = (self.m[i], self.m[i + 1]);
        let y = a * self.y[i] + b * self.y[i + 1] + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
        let dy = (self.y[i + 1] - self.y[i]) / h + ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0;
        let ddy = a * m0 + b * m1;
        (y, dy, ddy)
    }
}

#[derive(Clone, Debug, PartialEq)]
struct DofColumns {
    pos: Option<Spline>,
    vel: Option<Spline>,
    acc: Option<Spline>,
}

/// A recorded motion, ready to be sampled at any time within its span.
#[derive(Clone, Debug, PartialEq)]
pub struct Replay {
    start: f64,
    end: f64,
    dofs: Vec<DofColumns>,
    wave: Option<Spline>,
}

fn unit_scale(dofi: usize, unit: &str) -> Option<f64> {
    let angle = dofi >= 3;
    match (angle, unit) {
        (false, "m") | (false, "m_per_s") | (false, "m_per_s2") => Some(1.0),
        (true, "rad") | (true, "rad_per_s") | (true, "rad_per_s2") => Some(1.0),
        (true, "deg") | (true, "deg_per_s") | (true, "deg_per_s2") => Some(std::f64::consts::PI / 180.0),
        _ => None,
    }
}

/// The largest magnitude a recorded ship motion may have, in SI units (m, rad and their rates),
/// per degree of freedom (surge, sway, heave, roll, pitch, yaw) and kind (displacement, rate,
/// acceleration): far beyond any ship's motion about its mean position, so that a record with
/// more is a mistake of the file (a unit, a column, a corrupted value such as a heave of
/// 10³⁰⁰ m) and not a sea state. Translations: 1 000 m of surge and sway (a slow drift), 50 m
/// of heave, 50 m/s and 100 m/s² (10 g); rotations: 90° of roll and pitch (a capsized ship),
/// 180° of yaw (about the mean heading), 180 °/s and 1 000 °/s².
pub const MOTION_LIMITS: [[f64; 3]; 6] = {
    const DEG: f64 = std::f64::consts::PI / 180.0;
    [
        [1000.0, 50.0, 100.0],
        [1000.0, 50.0, 100.0],
        [50.0, 50.0, 100.0],
        [90.0 * DEG, 180.0 * DEG, 1000.0 * DEG],
        [90.0 * DEG, 180.0 * DEG, 1000.0 * DEG],
        [180.0 * DEG, 180.0 * DEG, 1000.0 * DEG],
    ]
};

/// The largest wave elevation a record may have, m: twice the highest wave ever measured.
pub const WAVE_LIMIT_M: f64 = 60.0;

impl Replay {
    /// Parse CSV text. Refuses, with the line: a header column without a unit or of an
    /// unknown name, a missing `time_s`, a row with a missing or extra field, a value that is
    /// not a finite number or is beyond [`MOTION_LIMITS`] (or [`WAVE_LIMIT_M`]), and time that
    /// does not increase.
    pub fn parse(text: &str, file: &str) -> Result<Self, ReplayError> {
        let err = |line: usize, reason: String| ReplayError { file: file.to_string(), line, reason };
        let mut rdr = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .flexible(true)
            .comment(Some(b'#'))
            .from_reader(text.as_bytes());
        let header = rdr.headers().map_err(|e| err(1, e.to_string()))?.clone();
        // (dof index, kind 0 pos / 1 vel / 2 acc, scale) per column; None for time.
        let mut cols: Vec<Option<(usize, usize, f64)>> = Vec::new();
        let mut time_col = None;
        let mut wave_col = None;
        for (c, name) in header.iter().enumerate() {
            if name == "wave_elevation_m" {
                wave_col = Some(c);
                cols.push(None);
                continue;
            }
            if name == "time_s" {
                time_col = Some(c);
                cols.push(None);
                continue;
            }
            // The exchange step of a file lashsim wrote (`export`, `motion --csv`): read over.
            if name == "step" {
                cols.push(None);
                continue;
            }
            if name == "time" || name.starts_with("time_") {
                return Err(err(1, format!("column `{name}`: time must be `time_s` (seconds)")));
            }
            // A degree of freedom's name is a whole word of the column's: `surge_m`, not `surgeon`.
            let Some((dofi, rest)) = dof::NAMES
                .iter()
                .enumerate()
                .find_map(|(i, d)| name.strip_prefix(d).filter(|r| r.is_empty() || r.starts_with('_')).map(|r| (i, r)))
            else {
                return Err(err(
                    1,
                    format!("column `{name}` is not time_s or one of {}, with a unit", dof::NAMES.join(", ")),
                ));
            };
            let (kind, unit) = if let Some(u) = rest.strip_prefix("_rate_") {
                (1, u)
            } else if let Some(u) = rest.strip_prefix("_accel_") {
                (2, u)
            } else if let Some(u) = rest.strip_prefix('_') {
                (0, u)
            } else {
                return Err(err(
                    1,
                    format!("column `{name}` has no unit: write e.g. `{name}_{}`", if dofi >= 3 { "deg" } else { "m" }),
                ));
            };
            let want = ["", "_per_s", "_per_s2"][kind];
            let scale =
                unit_scale(dofi, unit).filter(|_| unit.ends_with(want) && (kind > 0 || !unit.contains("_per_")));
            let Some(scale) = scale else {
                return Err(err(
                    1,
                    format!(
                        "column `{name}`: unit `{unit}` is not one of {}",
                        if dofi >= 3 { format!("deg{want}, rad{want}") } else { format!("m{want}") }
                    ),
                ));
            };
            if cols.iter().flatten().any(|&(d, k, _)| d == dofi && k == kind) {
                return Err(err(1, format!("column `{name}` repeats another column")));
            }
            cols.push(Some((dofi, kind, scale)));
        }
        let time_col = time_col.ok_or_else(|| err(1, "no `time_s` column".into()))?;
        let ncol = header.len();
        let mut t = Vec::new();
        let mut data: Vec<Vec<f64>> = vec![Vec::new(); ncol];
        for (r, rec) in rdr.records().enumerate() {
            let rec = rec.map_err(|e| err(r + 2, e.to_string()))?;
            let line = rec.position().map_or(r + 2, |p| p.line() as usize);
            if rec.len() != ncol {
                return Err(err(
                    line,
                    format!("{} fields where the header has {ncol}: a column is missing or extra", rec.len()),
                ));
            }
            for (c, field) in rec.iter().enumerate() {
                let v: f64 =
                    field.parse().map_err(|_| err(line, format!("`{}`: `{field}` is not a number", &header[c])))?;
                if !v.is_finite() {
                    return Err(err(line, format!("`{}` is {field}: values must be finite", &header[c])));
                }
                let limit = match cols[c] {
                    Some((d, kind, scale)) => Some(MOTION_LIMITS[d][kind] / scale),
                    None if Some(c) == wave_col => Some(WAVE_LIMIT_M),
                    None => None,
                };
                if let Some(limit) = limit.filter(|l| v.abs() > *l) {
                    return Err(err(
                        line,
                        format!(
                            "`{}` is {}: beyond ±{} (no ship moves so; a wrong unit, column or value?)",
                            &header[c],
                            crate::num(v),
                            crate::num(limit)
                        ),
                    ));
                }
                if c == time_col {
                    if let Some(&last) = t.last()
                        && v <= last
                    {
                        return Err(err(line, format!("time {v} s does not increase (previous {last} s)")));
                    }
                    t.push(v);
                } else {
                    data[c].push(v);
                }
            }
        }
        if t.len() < 4 {
            return Err(err(1, format!("{} rows: a replay needs at least 4 samples", t.len())));
        }
        let mut dofs = vec![DofColumns { pos: None, vel: None, acc: None }; 6];
        for (c, spec) in cols.iter().enumerate() {
            if let Some((d, kind, scale)) = *spec {
                let s = Spline::new(t.clone(), data[c].iter().map(|v| v * scale).collect());
                match kind {
                    0 => dofs[d].pos = Some(s),
                    1 => dofs[d].vel = Some(s),
                    _ => dofs[d].acc = Some(s),
                }
            }
        }
        for (d, cols) in dofs.iter().enumerate() {
            if cols.pos.is_none() && (cols.vel.is_some() || cols.acc.is_some()) {
                return Err(err(
                    1,
                    format!("rates or accelerations of {} without its displacement column", dof::NAMES[d]),
                ));
            }
        }
        let wave = wave_col.map(|c| Spline::new(t.clone(), data[c].clone()));
        Ok(Self { start: t[0], end: t[t.len() - 1], dofs, wave })
    }

    /// First and last time of the record, s.
    pub fn span(&self) -> (f64, f64) {
        (self.start, self.end)
    }

    /// The motion at time `t` after the record's start (t = 0 is its first sample).
    pub fn sample(&self, t: f64) -> ShipMotion {
        let at = self.start + t;
        let mut m = ShipMotion::still(t);
        m.wave_elevation = self.wave.as_ref().map_or(0.0, |s| s.eval(at).0);
        for (d, c) in self.dofs.iter().enumerate() {
            let Some(pos) = &c.pos else { continue };
            let (x, dx, ddx) = pos.eval(at);
            m.disp[d] = x;
            m.vel[d] = c.vel.as_ref().map_or(dx, |s| s.eval(at).0);
            m.acc[d] = match (&c.acc, &c.vel) {
                (Some(s), _) => s.eval(at).0,
                (None, Some(v)) => v.eval(at).1,
                (None, None) => ddx,
            };
        }
        m
    }
}
