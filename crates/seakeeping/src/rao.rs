//! Motion RAOs from a WAMIT `.4` file.
//!
//! # Format
//! One line per (period, heading, mode): `PER BETA I |ξ| arg(ξ) Re(ξ) Im(ξ)`, whitespace
//! separated, with the period in seconds, the heading β in degrees and the mode I = 1..6
//! (surge, sway, heave, roll, pitch, yaw). Lines with `PER ≤ 0` (WAMIT's zero and infinite
//! frequency limits) are skipped.
//!
//! # Conventions
//! - **Normalisation** (WAMIT's): translations per unit wave amplitude (m/m), rotations times
//!   the length scale `ULEN` per unit wave amplitude; lashsim divides rotations by `ULEN`
//!   (given with the file) to get rad per metre of wave amplitude.
//! - **Phase**: WAMIT's `e^{iωt}` convention: for the incident wave `Re{A·e^{iωt}}` at the origin,
//!   the motion is `Re{ξ·A·e^{iωt}}`, i.e. the phase is a lead over the wave crest at the
//!   origin. lashsim uses `Re` and `Im` (not `|ξ|` and the phase, which are only checked).
//! - **Heading**: WAMIT's β is the direction in which the waves travel, anticlockwise from +x
//!   seen from above; lashsim's μ has the waves travelling along `(cos μ, −sin μ)`, so
//!   `β = −μ (mod 360°)`. A table that covers only 0..180° is extended to 180..360° by the
//!   ship's port–starboard symmetry (sway, roll and yaw change sign).
//! - **Interpolation**: linear in frequency ω = 2π/PER and in heading, on Re and Im. A
//!   frequency outside the table is an error.
//!
//! # From Capytaine
//! Capytaine's `capytaine.io.wamit.export_to_wamit` writes this file from a dataset that has
//! the RAOs (`rao`); or, from `ds = cpt.assemble_dataset(...)` and `rao = cpt.post_pro.rao(ds)`,
//! write `2π/ω, β(deg), mode, |rao|, angle(rao, deg), rao.real, rao.imag` per line, with the
//! rotations multiplied by your ULEN (and Capytaine's `e^{−iωt}` convention conjugated to
//! WAMIT's `e^{iωt}`). `docs/ship-motion.md` has the script.

use nalgebra::Complex;

/// A refused RAO file.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}{}: {reason}", if *line > 0 { format!(":{line}") } else { String::new() })]
pub struct RaoError {
    /// File name.
    pub file: String,
    /// 1-based line (0 for the file as a whole).
    pub line: usize,
    /// What is wrong.
    pub reason: String,
}

/// A complete table of motion RAOs on a (frequency × heading) grid.
#[derive(Clone, Debug, PartialEq)]
pub struct RaoTable {
    /// Wave frequencies, rad/s, increasing.
    pub omegas: Vec<f64>,
    /// WAMIT headings β, degrees, increasing, in 0..360.
    pub headings: Vec<f64>,
    /// `values[f][h][mode]`: RAO in SI (m/m, rad/m).
    pub values: Vec<Vec<[Complex<f64>; 6]>>,
}

impl RaoTable {
    /// Read a WAMIT `.4` file's text; `ulen` is WAMIT's length scale.
    pub fn parse(text: &str, file: &str, ulen: f64) -> Result<Self, RaoError> {
        let err = |line: usize, reason: String| RaoError { file: file.to_string(), line, reason };
        if !(ulen.is_finite() && ulen > 0.0) {
            return Err(err(0, format!("ULEN must be positive, got {ulen}")));
        }
        // (period bits, heading bits) -> mode -> (value, line)
        type Cell = Option<(Complex<f64>, usize)>;
        let mut cells: std::collections::BTreeMap<(u64, u64), [Cell; 6]> = Default::default();
        let mut periods = Vec::new();
        let mut headings = Vec::new();
        for (n, raw) in text.lines().enumerate() {
            let line = n + 1;
            let t = raw.trim();
            if t.is_empty() || t.starts_with('#') || t.starts_with('%') {
                continue;
            }
            let f: Vec<&str> = t.split_whitespace().collect();
            if f.len() != 7 {
                return Err(err(line, format!("expected 7 fields (PER BETA I MOD PHA RE IM), found {}", f.len())));
            }
            let num = |i: usize, name: &str| -> Result<f64, RaoError> {
                let v: f64 = f[i].parse().map_err(|_| err(line, format!("{name} `{}` is not a number", f[i])))?;
                if v.is_finite() { Ok(v) } else { Err(err(line, format!("{name} is not finite"))) }
            };
            let per = num(0, "PER")?;
            if per <= 0.0 {
                continue;
            }
            // In 0..360, with −0° the same heading as 0° (and a −1e-20° that rem_euclid rounds
            // up to 360° the same as 0° too).
            let beta = num(1, "BETA")?.rem_euclid(360.0) + 0.0;
            let beta = if beta >= 360.0 { 0.0 } else { beta };
            let mode: usize = f[2].parse().map_err(|_| err(line, format!("mode `{}` is not an integer 1..6", f[2])))?;
            if !(1..=6).contains(&mode) {
                return Err(err(line, format!("mode {mode} is not 1..6")));
            }
            let (re, im) = (num(5, "Re")?, num(6, "Im")?);
            let scale = if mode >= 4 { 1.0 / ulen } else { 1.0 };
            let key = (per.to_bits(), beta.to_bits());
            let entry = cells.entry(key).or_insert([None; 6]);
            if entry[mode - 1].is_some() {
                return Err(err(line, format!("mode {mode} at period {per} s and heading {beta}° is given twice")));
            }
            entry[mode - 1] = Some((Complex::new(re * scale, im * scale), line));
            if !periods.contains(&per) {
                periods.push(per);
            }
            if !headings.contains(&beta) {
                headings.push(beta);
            }
        }
        if cells.is_empty() {
            return Err(err(0, "no RAO lines with a positive period".into()));
        }
        periods.sort_by(f64::total_cmp);
        headings.sort_by(f64::total_cmp);
        let mut omegas: Vec<f64> = periods.iter().map(|p| std::f64::consts::TAU / p).collect();
        omegas.reverse();
        let mut values = Vec::with_capacity(omegas.len());
        for &w in &omegas {
            let per =
                periods.iter().copied().find(|p| (std::f64::consts::TAU / p).to_bits() == w.to_bits()).expect("period");
            let mut row = Vec::with_capacity(headings.len());
            for &h in &headings {
                let Some(cell) = cells.get(&(per.to_bits(), h.to_bits())) else {
                    return Err(err(
                        0,
                        format!(
                            "heading {h}° is missing at period {per} s: the table must give every heading at every period"
                        ),
                    ));
                };
                let mut modes = [Complex::new(0.0, 0.0); 6];
                for (m, v) in cell.iter().enumerate() {
                    let Some((c, _)) = v else {
                        let at = cell.iter().flatten().map(|x| x.1).min().unwrap_or(0);
                        return Err(err(
                            at,
                            format!("mode {} is missing at period {per} s, heading {h}°: give all six modes", m + 1),
                        ));
                    };
                    modes[m] = *c;
                }
                row.push(modes);
            }
            values.push(row);
        }
        if omegas.len() < 2 {
            return Err(err(0, "the table needs at least two periods to interpolate".into()));
        }
        Ok(Self { omegas, headings, values })
    }

    /// The RAOs of the six modes at wave frequency ω (rad/s) and lashsim heading μ (rad).
    pub fn at(&self, omega: f64, heading: f64) -> Result<[Complex<f64>; 6], String> {
        let (w0, w1) = (self.omegas[0], self.omegas[self.omegas.len() - 1]);
        if omega < w0 * (1.0 - 1e-12) || omega > w1 * (1.0 + 1e-12) {
            return Err(format!(
                "frequency {omega:.4} rad/s (period {:.3} s) is outside the RAO table's {w0:.4}..{w1:.4} rad/s",
                std::f64::consts::TAU / omega
            ));
        }
        let beta = (-heading.to_degrees()).rem_euclid(360.0);
        let (beta, mirror) = self.heading_in_table(beta)?;
        let (i, fi) = bracket(&self.omegas, omega);
        let (j, fj) = bracket(&self.headings, beta);
        let mut out = [Complex::new(0.0, 0.0); 6];
        for (m, o) in out.iter_mut().enumerate() {
            let v = |a: usize, b: usize| self.values[a][b][m];
            let lo = v(i, j) * (1.0 - fj) + v(i, (j + 1).min(self.headings.len() - 1)) * fj;
            let hi = v(i + 1, j) * (1.0 - fj) + v(i + 1, (j + 1).min(self.headings.len() - 1)) * fj;
            *o = lo * (1.0 - fi) + hi * fi;
            // Port–starboard mirror: sway (2), roll (4) and yaw (6) change sign.
            if mirror && matches!(m, 1 | 3 | 5) {
                *o = -*o;
            }
        }
        Ok(out)
    }

    fn heading_in_table(&self, beta: f64) -> Result<(f64, bool), String> {
        let (h0, h1) = (self.headings[0], self.headings[self.headings.len() - 1]);
        let inside = |b: f64| b >= h0 - 1e-9 && b <= h1 + 1e-9;
        if inside(beta) {
            return Ok((beta.clamp(h0, h1), false));
        }
        let mirrored = (360.0 - beta).rem_euclid(360.0);
        if h0 >= -1e-9 && h1 <= 180.0 + 1e-9 && inside(mirrored) {
            return Ok((mirrored.clamp(h0, h1), true));
        }
        Err(format!("heading β = {beta:.1}° (WAMIT convention) is outside the RAO table's {h0}..{h1}°"))
    }
}

/// Index and fraction of `x` in increasing `xs`.
fn bracket(xs: &[f64], x: f64) -> (usize, f64) {
    if xs.len() == 1 {
        return (0, 0.0);
    }
    let i = xs.windows(2).position(|w| x <= w[1]).unwrap_or(xs.len() - 2);
    let f = ((x - xs[i]) / (xs[i + 1] - xs[i])).clamp(0.0, 1.0);
    (i, f)
}
