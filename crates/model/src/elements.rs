//! Force elements: each restraint's law, its potential energy, its linear stiffness and its
//! set-up on the settled geometry, in one place, so that every part of the model that needs
//! one of them (the force evaluation, the linearisation, the energy, the construction, the
//! validation) asks the element instead of writing the law again.
//!
//! - A lashing is a [`LashingElement`]: a [`LinearLashing`] (a chain, the paper's law) or a
//!   [`TabulatedLashing`] (a web lashing, with a measured load–elongation curve). A new kind
//!   of lashing is one new struct here, one variant of the enum, and its scenario entry
//!   (`docs/model.md`, "Adding a lashing type", works one through).
//! - A support side is a [`SupportContact`]: the compression-only reaction of eqs (5)–(10)
//!   and the stick–slip friction of eqs (38), (41)–(42).
//! - A spine coupling is a [`SpineCoupling`]: one entry of the spine's stiffness matrix with
//!   the same entry of its damping matrix.

use serde::{Deserialize, Serialize};

use crate::laws::{friction_force, lashing_tension, slide_anchor, support_reaction};

fn unset() -> f64 {
    f64::NAN
}

/// A lashing with a linear load–elongation law that can only pull: eqs (11), (16) and (18),
/// with a damper while taut ([`lashing_tension`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinearLashing {
    /// Axial stiffness K, N/m.
    pub stiffness: f64,
    /// Axial damping c while taut, N·s/m.
    pub damping: f64,
    /// Rest length L₀, m (NaN until [`LinearLashing::set_up`]).
    #[serde(skip, default = "unset")]
    pub rest_length: f64,
}

impl LinearLashing {
    /// A lashing not yet set up: its rest length is fixed once the trailer has settled.
    pub fn new(stiffness: f64, damping: f64) -> Self {
        Self { stiffness, damping, rest_length: f64::NAN }
    }
    /// Set up on the settled geometry: fitted at `settled_length` with tension `pretension`,
    /// so `L₀ = L − P/K`.
    pub fn set_up(&mut self, settled_length: f64, pretension: f64) {
        self.rest_length = settled_length - pretension / self.stiffness;
    }
    /// Its tension at `length` and `length_rate`: eqs (11), (16), (18).
    #[inline]
    pub fn tension(&self, length: f64, length_rate: f64) -> f64 {
        lashing_tension(self.stiffness, self.damping, self.rest_length, length, length_rate)
    }
    /// The same law without its one-sidedness, `K·(L − L₀) + c·L̇`: the linearisation about
    /// a state with every lashing counted taut (the step-size check and the eigenvalues).
    #[inline]
    pub fn bilateral_tension(&self, length: f64, length_rate: f64) -> f64 {
        self.stiffness * (length - self.rest_length) + self.damping * length_rate
    }
    /// Its elongation `L − L₀` (negative while slack).
    #[inline]
    pub fn elongation(&self, length: f64) -> f64 {
        length - self.rest_length
    }
    /// Its potential energy at `length`: `½·K·(L − L₀)²` while taut, 0 while slack.
    pub fn potential_energy(&self, length: f64) -> f64 {
        let stretch = self.elongation(length);
        if stretch > 0.0 { 0.5 * self.stiffness * stretch * stretch } else { 0.0 }
    }
}

/// A lashing with a tabulated load–elongation curve, such as a polyester web lashing: the
/// force is interpolated linearly between the points `(strain, force)`, where strain is the
/// elongation over the rest length, `(L − L₀)/L₀`. Like every lashing it can only pull, and it
/// has a damper `c·L̇` while taut. Past the last point the last segment's slope continues:
/// the curve should reach the lashing's breaking load.
///
/// A curve measured on one length of webbing holds for any length because it is given in
/// strain: the force at an elongation e is `F(e/L₀)`, so the stiffness is `F′(ε)/L₀`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TabulatedLashing {
    /// Strain at each point, increasing from 0.
    pub strain: Vec<f64>,
    /// Force at each point, N, increasing from 0.
    pub force: Vec<f64>,
    /// Axial damping c while taut, N·s/m.
    pub damping: f64,
    /// Rest length L₀, m (NaN until [`TabulatedLashing::set_up`]).
    #[serde(skip, default = "unset")]
    pub rest_length: f64,
}

impl TabulatedLashing {
    /// A lashing with curve `(strain[i], force[i])`, not yet set up.
    pub fn new(strain: Vec<f64>, force: Vec<f64>, damping: f64) -> Self {
        Self { strain, force, damping, rest_length: f64::NAN }
    }
    /// Index of the segment that holds strain `e` (the last one past the end).
    fn segment(&self, e: f64) -> usize {
        let n = self.strain.len();
        // partition_point: the first point with strain > e; the segment starts one before it.
        self.strain.partition_point(|&s| s <= e).clamp(1, n - 1) - 1
    }
    fn slope(&self, i: usize) -> f64 {
        (self.force[i + 1] - self.force[i]) / (self.strain[i + 1] - self.strain[i])
    }
    /// The curve's force at strain `e ≥ 0`, N.
    pub fn force_at_strain(&self, e: f64) -> f64 {
        let i = self.segment(e);
        self.force[i] + self.slope(i) * (e - self.strain[i])
    }
    /// The strain at which the curve reaches `force ≥ 0` (the curve's inverse).
    pub fn strain_at_force(&self, force: f64) -> f64 {
        let n = self.force.len();
        let i = self.force.partition_point(|&f| f <= force).clamp(1, n - 1) - 1;
        self.strain[i] + (force - self.force[i]) / self.slope(i)
    }
    /// `∫₀^e F(ε) dε`, exactly for the piecewise-linear curve.
    fn work_per_length(&self, e: f64) -> f64 {
        let mut w = 0.0;
        let last = self.segment(e);
        for i in 0..last {
            w += 0.5 * (self.force[i] + self.force[i + 1]) * (self.strain[i + 1] - self.strain[i]);
        }
        let f = self.force_at_strain(e);
        w + 0.5 * (self.force[last] + f) * (e - self.strain[last])
    }
    /// The steepest slope of the curve, `max F′(ε)`, N (per unit strain).
    pub fn stiffest_slope(&self) -> f64 {
        (0..self.strain.len() - 1).map(|i| self.slope(i)).fold(0.0, f64::max)
    }
    /// Set up on the settled geometry: fitted at `settled_length` with tension `pretension`,
    /// so `L = L₀·(1 + ε_P)` with `F(ε_P) = P`.
    pub fn set_up(&mut self, settled_length: f64, pretension: f64) {
        self.rest_length = settled_length / (1.0 + self.strain_at_force(pretension));
    }
    /// Its tension at `length` and `length_rate`: `F((L − L₀)/L₀) + c·L̇` while taut, never
    /// negative.
    #[inline]
    pub fn tension(&self, length: f64, length_rate: f64) -> f64 {
        let stretch = length - self.rest_length;
        if stretch <= 0.0 {
            return 0.0;
        }
        (self.force_at_strain(stretch / self.rest_length) + self.damping * length_rate).max(0.0)
    }
    /// A linear law at the curve's steepest slope, `(max F′/L₀)·(L − L₀) + c·L̇`: the lashing
    /// counted taut and as stiff as it gets, for the step-size check.
    #[inline]
    pub fn bilateral_tension(&self, length: f64, length_rate: f64) -> f64 {
        self.stiffest_slope() / self.rest_length * (length - self.rest_length) + self.damping * length_rate
    }
    /// Its potential energy at `length`: `L₀·∫₀^ε F dε` while taut, 0 while slack.
    pub fn potential_energy(&self, length: f64) -> f64 {
        let stretch = length - self.rest_length;
        if stretch > 0.0 { self.rest_length * self.work_per_length(stretch / self.rest_length) } else { 0.0 }
    }
    /// Why the curve cannot be used, if it cannot.
    fn check(&self) -> Result<(), String> {
        let (s, f) = (&self.strain, &self.force);
        if s.len() != f.len() {
            return Err(format!("has {} strains but {} forces", s.len(), f.len()));
        }
        if s.len() < 2 {
            return Err("needs at least two points".into());
        }
        if !s.iter().chain(f).all(|x| x.is_finite()) {
            return Err("must be finite".into());
        }
        if s[0] != 0.0 || f[0] != 0.0 {
            return Err(format!("must start at zero elongation and zero force, not at ({}, {})", s[0], f[0]));
        }
        for i in 1..s.len() {
            if s[i] <= s[i - 1] || f[i] <= f[i - 1] {
                return Err(format!("must increase in both elongation and force, and point {i} does not"));
            }
        }
        Ok(())
    }
}

/// A lashing element: its law, its energy, its linear stiffness and its set-up.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LashingElement {
    /// A linear law, the paper's (a chain).
    Linear(LinearLashing),
    /// A tabulated load–elongation curve (a web lashing).
    Tabulated(TabulatedLashing),
}

impl LashingElement {
    /// A linear lashing of stiffness K (N/m) and damping c (N·s/m).
    pub fn linear(stiffness: f64, damping: f64) -> Self {
        Self::Linear(LinearLashing::new(stiffness, damping))
    }
    /// Set up on the settled geometry, at `settled_length` with tension `pretension`.
    pub fn set_up(&mut self, settled_length: f64, pretension: f64) {
        match self {
            Self::Linear(l) => l.set_up(settled_length, pretension),
            Self::Tabulated(l) => l.set_up(settled_length, pretension),
        }
    }
    /// Its tension at `length` and `length_rate`, never negative.
    #[inline]
    pub fn tension(&self, length: f64, length_rate: f64) -> f64 {
        match self {
            Self::Linear(l) => l.tension(length, length_rate),
            Self::Tabulated(l) => l.tension(length, length_rate),
        }
    }
    /// A linear law that also pushes, as stiff as the lashing gets while taut: the step-size
    /// check's linearisation.
    #[inline]
    pub fn bilateral_tension(&self, length: f64, length_rate: f64) -> f64 {
        match self {
            Self::Linear(l) => l.bilateral_tension(length, length_rate),
            Self::Tabulated(l) => l.bilateral_tension(length, length_rate),
        }
    }
    /// Rest length L₀, m.
    pub fn rest_length(&self) -> f64 {
        match self {
            Self::Linear(l) => l.rest_length,
            Self::Tabulated(l) => l.rest_length,
        }
    }
    /// Its elongation `L − L₀` (negative while slack).
    #[inline]
    pub fn elongation(&self, length: f64) -> f64 {
        length - self.rest_length()
    }
    /// Its potential energy at `length`, J.
    pub fn potential_energy(&self, length: f64) -> f64 {
        match self {
            Self::Linear(l) => l.potential_energy(length),
            Self::Tabulated(l) => l.potential_energy(length),
        }
    }
    /// How far the pretension stretches a lashing of fitted length `length`, m.
    pub fn pretension_stretch(&self, length: f64, pretension: f64) -> f64 {
        match self {
            Self::Linear(l) => pretension / l.stiffness,
            Self::Tabulated(l) => {
                let e = l.strain_at_force(pretension);
                length * e / (1.0 + e)
            }
        }
    }
    /// Its axial damping, N·s/m.
    pub fn damping(&self) -> f64 {
        match self {
            Self::Linear(l) => l.damping,
            Self::Tabulated(l) => l.damping,
        }
    }
    /// Why its parameters cannot be used, naming the parameter, if they cannot.
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        let damping = self.damping();
        if !(damping.is_finite() && damping >= 0.0) {
            return Err(("damping", format!("must be zero or positive and finite, got {damping}")));
        }
        match self {
            Self::Linear(l) if !(l.stiffness.is_finite() && l.stiffness > 0.0) => {
                Err(("stiffness", format!("must be positive and finite, got {}", l.stiffness)))
            }
            Self::Linear(_) => Ok(()),
            Self::Tabulated(l) => l.check().map_err(|r| ("load-elongation curve", r)),
        }
    }
}

/// One side of a support: a compression-only vertical spring with a damper, eqs (5)–(10),
/// and a tangential stick spring limited by Coulomb friction, eqs (38), (41)–(42).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SupportContact {
    /// Vertical stiffness, N/m.
    pub stiffness: f64,
    /// Vertical damping, N·s/m.
    pub damping: f64,
    /// Tangential stiffness while sticking, N/m.
    pub tangential_stiffness: f64,
    /// Tangential damping while sticking, N·s/m.
    pub tangential_damping: f64,
    /// Coulomb friction coefficient; 0 for none.
    pub friction: f64,
}

impl SupportContact {
    /// Its vertical reaction at `compression` (m, positive into the deck) and its rate.
    #[inline]
    pub fn reaction(&self, compression: f64, compression_rate: f64) -> f64 {
        support_reaction(self.stiffness, self.damping, compression, compression_rate)
    }
    /// Its tangential force (x, y) under `normal`, with stick spring `stretch` from the anchor.
    #[inline]
    pub fn friction_force(&self, normal: f64, stretch: [f64; 2], velocity: [f64; 2]) -> [f64; 2] {
        friction_force(self.tangential_stiffness, self.tangential_damping, self.friction, normal, stretch, velocity)
    }
    /// The anchor after a step that ends at tangential `displacement` (see [`slide_anchor`]).
    #[inline]
    pub fn slide(&self, normal: f64, displacement: [f64; 2], anchor: [f64; 2]) -> [f64; 2] {
        slide_anchor(self.tangential_stiffness, self.friction, normal, displacement, anchor)
    }
    /// Whether it has friction (and so a stick spring) at all.
    pub fn has_friction(&self) -> bool {
        self.friction > 0.0
    }
    /// Its potential energy: the vertical spring while compressed, and the stick spring.
    pub fn potential_energy(&self, compression: f64, stretch: [f64; 2]) -> f64 {
        let mut e = 0.0;
        if compression > 0.0 {
            e += 0.5 * self.stiffness * compression * compression;
        }
        if self.has_friction() {
            e += 0.5 * self.tangential_stiffness * (stretch[0] * stretch[0] + stretch[1] * stretch[1]);
        }
        e
    }
}

/// One entry of the spine's stiffness matrix, `K[row][col]`, with the same entry of its
/// damping matrix (torsion's `β·K`, and the bending's modal damping): torsion between sections
/// (S_K), and for the flexible chassis bending and axial stiffness.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpineCoupling {
    /// Row of the generalised force.
    pub row: usize,
    /// Column of the generalised coordinate.
    pub col: usize,
    /// Stiffness entry.
    pub stiffness: f64,
    /// Damping entry.
    pub damping: f64,
}

impl SpineCoupling {
    /// Its contribution to generalised force `row`.
    #[inline]
    pub fn force(&self, q: &[f64], v: &[f64]) -> f64 {
        -(self.stiffness * q[self.col] + self.damping * v[self.col])
    }
    /// Its share of the spine's strain energy, `½·q[row]·K[row][col]·q[col]`.
    pub fn potential_energy(&self, q: &[f64]) -> f64 {
        0.5 * q[self.row] * self.stiffness * q[self.col]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed-form energy against a midpoint-rule quadrature of the tension over the
    /// elongation (two formulations: the exact piecewise integral and a numerical one).
    #[test]
    fn a_tabulated_lashings_energy_is_the_work_of_its_tension() {
        let mut l = TabulatedLashing::new(vec![0.0, 0.02, 0.05, 0.09], vec![0.0, 4e3, 16e3, 40e3], 0.0);
        l.set_up(2.0, 1e3);
        assert!((l.tension(2.0, 0.0) - 1e3).abs() < 1e-9, "set up at its pretension");
        let (l0, end) = (l.rest_length, 2.0 * 1.12);
        let n = 200_000;
        let h = (end - l0) / n as f64;
        let work: f64 = (0..n).map(|i| l.tension(l0 + (i as f64 + 0.5) * h, 0.0) * h).sum();
        let closed = l.potential_energy(end);
        assert!((work - closed).abs() < 1e-6 * closed, "quadrature {work} J, closed form {closed} J");
        assert_eq!(l.potential_energy(l0 - 0.1), 0.0);
        assert_eq!(l.tension(l0 - 0.1, -5.0), 0.0);
    }

    #[test]
    fn a_curve_is_checked() {
        let bad = |s: Vec<f64>, f: Vec<f64>| LashingElement::Tabulated(TabulatedLashing::new(s, f, 0.0)).check();
        assert!(bad(vec![0.0, 0.1], vec![0.0, 1e3]).is_ok());
        assert!(bad(vec![0.0], vec![0.0]).unwrap_err().1.contains("two points"));
        assert!(bad(vec![0.01, 0.1], vec![0.0, 1e3]).unwrap_err().1.contains("start at zero"));
        assert!(bad(vec![0.0, 0.1, 0.1], vec![0.0, 1e3, 2e3]).unwrap_err().1.contains("point 2"));
        assert!(bad(vec![0.0, 0.1], vec![0.0, 1e3, 2e3]).unwrap_err().1.contains("2 strains but 3 forces"));
    }
}
