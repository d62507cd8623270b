//! Force elements: each restraint's law, its potential energy, its linear stiffness and its
//! set-up on the settled geometry, in one place, so that every part of the model that needs
//! one of them (the force evaluation, the linearisation, the energy, the construction) asks
//! the element instead of writing the law again.

use crate::laws::lashing_tension;

/// A lashing with a linear load–elongation law that can only pull: eqs (11), (16) and (18),
/// with a damper while taut ([`lashing_tension`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearLashing {
    /// Axial stiffness K, N/m.
    pub stiffness: f64,
    /// Axial damping c while taut, N·s/m.
    pub damping: f64,
    /// Rest length L₀, m (NaN until [`LinearLashing::set_up`]).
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
