//! The force laws of the paper's restraints, one function each.

/// Lashing tension, eqs (11), (16) and (18): a linear spring `K·(L − L₀)` with a damper
/// `c·L̇`, that can only pull. Zero whenever the lashing is not longer than `L₀`, and never
/// negative (a fast-shortening taut lashing goes slack rather than push).
#[inline]
pub fn lashing_tension(stiffness: f64, damping: f64, rest_length: f64, length: f64, length_rate: f64) -> f64 {
    let stretch = length - rest_length;
    if stretch <= 0.0 {
        return 0.0;
    }
    (stiffness * stretch + damping * length_rate).max(0.0)
}

/// Vertical reaction of one side of a support on the trailer, eqs (5) and (8)–(9):
/// `K·δ + λ·δ̇` for compression δ of the spring, compression only. The paper writes a
/// bilateral spring; a trestle or a tyre cannot hold the trailer down, so the reaction is
/// clamped at zero (lift-off).
#[inline]
pub fn support_reaction(stiffness: f64, damping: f64, compression: f64, compression_rate: f64) -> f64 {
    if compression <= 0.0 {
        return 0.0;
    }
    (stiffness * compression + damping * compression_rate).max(0.0)
}

/// Tangential contact force (x, y), the stick–slip treatment of eqs (38), (41)–(42).
///
/// Elastic–plastic (reset-integrator) friction: while sticking, the contact is a spring
/// `−k·(Δ − s)` with a damper `−c·Δ̇`, where Δ is the tangential displacement of the contact
/// point and s the anchor, the point where the contact last stuck. The force is limited to
/// the Coulomb circle `|F| ≤ μ·N`; beyond it the contact slides and the anchor is dragged
/// along (see [`slide_anchor`]). Unlike `μ·N·sign(v)` this is continuous, holds a static load
/// without creep, and costs no event detection in a fixed-step integrator.
#[inline]
pub fn friction_force(
    stiffness: f64,
    damping: f64,
    mu: f64,
    normal: f64,
    stretch: [f64; 2],
    velocity: [f64; 2],
) -> [f64; 2] {
    let limit = mu * normal;
    if limit <= 0.0 {
        return [0.0, 0.0];
    }
    let fx = -stiffness * stretch[0] - damping * velocity[0];
    let fy = -stiffness * stretch[1] - damping * velocity[1];
    let mag2 = fx * fx + fy * fy;
    if mag2 <= limit * limit {
        [fx, fy]
    } else {
        let s = limit / mag2.sqrt();
        [fx * s, fy * s]
    }
}

/// Return mapping of the friction anchor after a step: if the spring part of the contact
/// force exceeds the Coulomb limit, move the anchor so that it sits on the limit.
#[inline]
pub fn slide_anchor(stiffness: f64, mu: f64, normal: f64, displacement: [f64; 2], anchor: [f64; 2]) -> [f64; 2] {
    let e = [displacement[0] - anchor[0], displacement[1] - anchor[1]];
    let limit = (mu * normal).max(0.0);
    let spring = stiffness * (e[0] * e[0] + e[1] * e[1]).sqrt();
    if spring <= limit || spring == 0.0 {
        return anchor;
    }
    let keep = limit / spring;
    [displacement[0] - e[0] * keep, displacement[1] - e[1] * keep]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lashing_never_pushes() {
        assert_eq!(lashing_tension(8e6, 1e4, 1.154, 1.150, 0.0), 0.0);
        assert_eq!(lashing_tension(8e6, 1e4, 1.154, 1.155, -10.0), 0.0);
        assert!((lashing_tension(8e6, 0.0, 1.154, 1.155, 0.0) - 8e3).abs() < 1e-6);
    }

    #[test]
    fn friction_is_limited_to_the_coulomb_circle() {
        let f = friction_force(1e6, 0.0, 0.5, 1000.0, [0.003, 0.004], [0.0, 0.0]);
        let mag = (f[0] * f[0] + f[1] * f[1]).sqrt();
        assert!((mag - 500.0).abs() < 1e-9);
        assert!((f[0] / f[1] - 0.75).abs() < 1e-12);
        let a = slide_anchor(1e6, 0.5, 1000.0, [0.003, 0.004], [0.0, 0.0]);
        // After sliding the spring sits exactly on the limit: |Δ − s| = μN/k = 0.5 mm.
        let e = ((0.003 - a[0]).powi(2) + (0.004 - a[1]).powi(2)).sqrt();
        assert!((e - 5e-4).abs() < 1e-15);
    }
}
