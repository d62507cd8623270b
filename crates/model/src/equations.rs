//! The paper's geometry and loading equations, one small function each, named after their
//! numbers (`docs/model.md` has the table from every equation to its function). The force
//! laws are in [`crate::laws`]; the equations of motion are
//! [`TrailerModel::accelerations`](crate::TrailerModel::accelerations).
//!
//! Each is written in the vector form the model uses, in deck axes: the paper's scalar
//! components are the components of these vectors. All are `#[inline]`: they are the inner
//! loop of every force evaluation.

use nalgebra::Vector3;

use crate::FrameLoad;

/// Eqs (13)–(15): the position `p` and velocity `ṗ` of a point of a section (a spar end, a
/// support contact) in deck axes, from the section's centre of mass `cg`, its velocity, its
/// angular velocity `ω` and the point's offset `r = R(θ, α, ψ)·b` from the centre of mass.
/// The paper's `S, T, C` of a lashing are the components of `d − p` for its deck point `d`
/// ([`eq12_lashing_length`]).
#[inline]
pub fn eq13_15_point(
    cg: &Vector3<f64>,
    cg_vel: &Vector3<f64>,
    omega: &Vector3<f64>,
    r: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    (cg + r, cg_vel + omega.cross(r))
}

/// Eqs (12) and (17): a lashing's span `d − p` from its spar end `p` to its deck point `d`,
/// its length `L = |d − p| = √(S² + T² + C²)` and its rate `L̇ = −(d − p)·ṗ / L`.
#[inline]
pub fn eq12_lashing_length(deck: &Vector3<f64>, p: &Vector3<f64>, p_vel: &Vector3<f64>) -> (Vector3<f64>, f64, f64) {
    let span = deck - p;
    let length = span.norm();
    (span, length, -span.dot(p_vel) / length)
}

/// Eqs (22)–(24): the force of a lashing of tension `F` on its spar end, along its span:
/// `(F_LX, F_LY, F_LZ) = F·(C, S, T)/L`, in deck axes `F·(d − p)/L`.
#[inline]
pub fn eq22_24_lashing_force(span: &Vector3<f64>, length: f64, tension: f64) -> Vector3<f64> {
    span * (tension / length)
}

/// Eqs (25)–(36): the force of gravity and of the ship's motion on a lumped mass `mass` at
/// `cg` moving relative to the deck with `cg_vel`: the mass times the specific force
/// `g − a₀ − ω̇×r − ω×(ω×r) − 2ω×v` ([`FrameLoad::specific_force`]), whose roll-only and
/// pitch-only components are the paper's `R`, `T` and `C` terms.
#[inline]
pub fn eq25_36_inertial_force(load: &FrameLoad, cg: &Vector3<f64>, cg_vel: &Vector3<f64>, mass: f64) -> Vector3<f64> {
    load.specific_force(cg, cg_vel) * mass
}
