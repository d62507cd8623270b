//! The Code's tables of basic accelerations, length–speed correction and B/GM correction,
//! as the paper prints them (its Tables 6–8), with their interpolation and range checks.
//! Table 8's 'tween-deck value at B/GM 12 is the paper's 1.00.

use serde::{Deserialize, Serialize};

use crate::CsmError;

/// Stowage level, the rows of Tables 6 and 8.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Level {
    /// On deck, high (the paper's "upper deck").
    OnDeckHigh,
    /// On deck, low (the paper's "main deck").
    OnDeckLow,
    /// 'Tween deck (the paper's "lower deck"; Table 8's "twin deck").
    TweenDeck,
    /// Lower hold (the paper's "tank top").
    LowerHold,
}

impl Level {
    /// Whether this stowage level is on deck (Table 6's on-deck rows). Whether wind and sea
    /// sloshing act (Annex 13 §7.1) is a fact of the deck, not of the level: a scenario's deck
    /// states it (`weather_exposed`); a cargo-unit file without it falls back to this.
    pub fn on_deck(self) -> bool {
        matches!(self, Level::OnDeckHigh | Level::OnDeckLow)
    }
    fn row(self) -> usize {
        match self {
            Level::OnDeckHigh => 0,
            Level::OnDeckLow => 1,
            Level::TweenDeck => 2,
            Level::LowerHold => 3,
        }
    }
    /// Name as in the file format.
    pub fn name(self) -> &'static str {
        match self {
            Level::OnDeckHigh => "on-deck-high",
            Level::OnDeckLow => "on-deck-low",
            Level::TweenDeck => "tween-deck",
            Level::LowerHold => "lower-hold",
        }
    }
}

/// Positions x/L of Table 6's columns, from the aft perpendicular.
pub const POSITIONS: [f64; 11] = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0];

/// Table 6: basic transverse acceleration a_y (m/s²) by level and x/L.
pub const A_Y: [[f64; 11]; 4] = [
    [7.1, 7.1, 6.9, 6.8, 6.7, 6.7, 6.8, 6.9, 7.1, 7.4, 7.4],
    [6.5, 6.5, 6.3, 6.1, 6.1, 6.1, 6.1, 6.3, 6.5, 6.7, 6.7],
    [5.9, 5.9, 5.6, 5.5, 5.4, 5.4, 5.5, 5.6, 5.9, 6.2, 6.2],
    [5.5, 5.5, 5.3, 5.1, 5.0, 5.0, 5.1, 5.3, 5.5, 5.9, 5.9],
];
/// Table 6: basic longitudinal acceleration a_x (m/s²) by level.
pub const A_X: [f64; 4] = [3.8, 2.9, 2.0, 1.5];
/// Table 6: basic vertical acceleration a_z (m/s²) by x/L, every level.
pub const A_Z: [f64; 11] = [7.6, 7.6, 6.2, 5.0, 4.3, 4.3, 5.0, 6.2, 7.6, 9.2, 9.2];

/// Table 7's rows: service speed, kn (9 to 30 kn, as the paper prints the table; before issue
/// 14 lashsim stopped at 24 kn and refused 27 and 30).
pub const SPEEDS_KN: [f64; 8] = [9.0, 12.0, 15.0, 18.0, 21.0, 24.0, 27.0, 30.0];
/// Table 7's columns: length between perpendiculars, m.
pub const LENGTHS_M: [f64; 11] = [50.0, 60.0, 70.0, 80.0, 90.0, 100.0, 120.0, 140.0, 160.0, 180.0, 200.0];
/// Table 7: correction factor for length and speed. Rows are speeds and columns lengths
/// (the paper's labels are swapped).
pub const LENGTH_SPEED: [[f64; 11]; 8] = [
    [1.20, 1.09, 1.00, 0.92, 0.85, 0.79, 0.70, 0.63, 0.57, 0.53, 0.49],
    [1.34, 1.22, 1.12, 1.03, 0.95, 0.90, 0.79, 0.72, 0.65, 0.60, 0.56],
    [1.49, 1.36, 1.24, 1.15, 1.07, 1.00, 0.89, 0.80, 0.73, 0.68, 0.63],
    [1.64, 1.49, 1.37, 1.27, 1.18, 1.10, 0.98, 0.89, 0.82, 0.76, 0.71],
    [1.78, 1.62, 1.49, 1.38, 1.29, 1.21, 1.08, 0.98, 0.90, 0.83, 0.78],
    [1.93, 1.76, 1.62, 1.50, 1.40, 1.31, 1.17, 1.07, 0.98, 0.91, 0.85],
    [2.08, 1.90, 1.75, 1.62, 1.51, 1.41, 1.27, 1.16, 1.06, 0.99, 0.92],
    [2.23, 2.04, 1.88, 1.74, 1.62, 1.51, 1.37, 1.25, 1.14, 1.07, 0.99],
];

/// Table 8's columns: B/GM (13 stands for "13 or above").
pub const B_GM: [f64; 7] = [7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0];
/// Table 8: correction factor for B/GM < 13, by level.
pub const B_GM_FACTOR: [[f64; 7]; 4] = [
    [1.56, 1.40, 1.27, 1.19, 1.11, 1.05, 1.00],
    [1.42, 1.30, 1.21, 1.14, 1.09, 1.04, 1.00],
    [1.26, 1.19, 1.14, 1.09, 1.06, 1.00, 1.00],
    [1.15, 1.12, 1.09, 1.06, 1.04, 1.02, 1.00],
];

/// One linear interpolation, kept so that a report can show it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Interpolation {
    /// What was looked up, e.g. "Table 6 a_y, on-deck-low".
    pub what: String,
    /// The argument.
    pub at: f64,
    /// The bracketing table points `(x0, y0)` and `(x1, y1)`.
    pub between: [(f64, f64); 2],
    /// The result.
    pub value: f64,
}

/// Linear interpolation in a table with increasing `xs`. Outside the range it is an error
/// naming the table and the range, unless `extrapolate`.
pub(crate) fn interp(
    what: &str,
    field: &str,
    xs: &[f64],
    ys: &[f64],
    x: f64,
    extrapolate: bool,
) -> Result<Interpolation, CsmError> {
    let (lo, hi) = (xs[0], xs[xs.len() - 1]);
    if !(lo..=hi).contains(&x) && !extrapolate {
        return Err(CsmError::OutOfTable {
            field: field.to_string(),
            table: what.to_string(),
            value: x,
            range: (lo, hi),
        });
    }
    let i = xs.windows(2).position(|w| x <= w[1]).unwrap_or(xs.len() - 2).min(xs.len() - 2);
    let (x0, x1, y0, y1) = (xs[i], xs[i + 1], ys[i], ys[i + 1]);
    let value = y0 + (y1 - y0) * (x - x0) / (x1 - x0);
    Ok(Interpolation { what: what.to_string(), at: x, between: [(x0, y0), (x1, y1)], value })
}

/// Accelerations `(a_x, a_y, a_z)`, m/s².
pub type Accelerations = (f64, f64, f64);

/// Basic accelerations at a level and position: `(a_x, a_y, a_z)` and the steps.
pub fn basic_accelerations(level: Level, x_over_l: f64) -> Result<(Accelerations, Vec<Interpolation>), CsmError> {
    let ay =
        interp(&format!("Table 6 a_y, {}", level.name()), "x_over_l", &POSITIONS, &A_Y[level.row()], x_over_l, false)?;
    let az = interp("Table 6 a_z", "x_over_l", &POSITIONS, &A_Z, x_over_l, false)?;
    Ok(((A_X[level.row()], ay.value, az.value), vec![ay, az]))
}

/// Table 7 by bilinear interpolation: first along the length in the two bracketing speed
/// rows, then between them along the speed.
pub fn length_speed_factor(
    length_m: f64,
    speed_kn: f64,
    extrapolate: bool,
) -> Result<(f64, Vec<Interpolation>), CsmError> {
    // Range checks first, so that the error names the right argument.
    interp("Table 7 (ship length, m)", "ship.length_bp_m", &LENGTHS_M, &LENGTHS_M, length_m, extrapolate)?;
    let speed = interp("Table 7 (speed, kn)", "ship.speed_kn", &SPEEDS_KN, &SPEEDS_KN, speed_kn, extrapolate)?;
    let j = SPEEDS_KN.iter().position(|&s| s == speed.between[0].0).expect("table speed");
    let lower = interp(
        &format!("Table 7 at {} kn", SPEEDS_KN[j]),
        "ship.length_bp_m",
        &LENGTHS_M,
        &LENGTH_SPEED[j],
        length_m,
        true,
    )?;
    let upper = interp(
        &format!("Table 7 at {} kn", SPEEDS_KN[j + 1]),
        "ship.length_bp_m",
        &LENGTHS_M,
        &LENGTH_SPEED[j + 1],
        length_m,
        true,
    )?;
    let both = interp(
        "Table 7 between speeds",
        "ship.speed_kn",
        &[SPEEDS_KN[j], SPEEDS_KN[j + 1]],
        &[lower.value, upper.value],
        speed_kn,
        true,
    )?;
    let value = both.value;
    Ok((value, vec![lower, upper, both]))
}

/// Table 8 by linear interpolation in B/GM; 1.0 at 13 and above.
pub fn b_gm_factor(level: Level, b_over_gm: f64, extrapolate: bool) -> Result<(f64, Vec<Interpolation>), CsmError> {
    if b_over_gm >= 13.0 {
        let i = Interpolation {
            what: "Table 8 (13 or above)".into(),
            at: b_over_gm,
            between: [(13.0, 1.0), (13.0, 1.0)],
            value: 1.0,
        };
        return Ok((1.0, vec![i]));
    }
    let i = interp(
        &format!("Table 8 (B/GM), {}", level.name()),
        "ship.gm_m",
        &B_GM,
        &B_GM_FACTOR[level.row()],
        b_over_gm,
        extrapolate,
    )?;
    Ok((i.value, vec![i]))
}
