//! Rigid-body kinematics of the ship: what a point fixed to the deck feels and how it moves.

use nalgebra::{Matrix3, Rotation3, Vector3};

use crate::{ShipMotion, dof};

/// The ship's motion as felt on board, in ship axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShipKinematics {
    /// Gravity in ship axes, m/s²: `(g sin θ, −g cos θ sin φ, −g cos θ cos φ)`.
    pub gravity_in_ship: Vector3<f64>,
    /// Acceleration of the reference point in ship axes, m/s².
    pub accel_ref_in_ship: Vector3<f64>,
    /// Angular velocity of the ship in ship axes, rad/s.
    pub omega_in_ship: Vector3<f64>,
    /// Angular acceleration of the ship in ship axes, rad/s².
    pub omega_dot_in_ship: Vector3<f64>,
}

impl ShipKinematics {
    /// Kinematics of a sample, with gravity `g` (m/s², positive).
    ///
    /// Angular velocity from the Z-Y-X Euler rates, `ω = E(φ,θ)·(φ̇, θ̇, ψ̇)`, and its
    /// derivative `ω̇ = E·(φ̈, θ̈, ψ̈) + Ė·(φ̇, θ̇, ψ̇)`.
    pub fn from_motion(m: &ShipMotion, g: f64) -> Self {
        let (phi, theta, psi) = (m.disp[dof::ROLL], m.disp[dof::PITCH], m.disp[dof::YAW]);
        let (dphi, dtheta, dpsi) = (m.vel[dof::ROLL], m.vel[dof::PITCH], m.vel[dof::YAW]);
        let (ddphi, ddtheta, ddpsi) = (m.acc[dof::ROLL], m.acc[dof::PITCH], m.acc[dof::YAW]);
        let (sp, cp) = phi.sin_cos();
        let (st, ct) = theta.sin_cos();
        let e = Matrix3::new(1.0, 0.0, -st, 0.0, cp, sp * ct, 0.0, -sp, cp * ct);
        let e_dot = Matrix3::new(
            0.0,
            0.0,
            -ct * dtheta,
            0.0,
            -sp * dphi,
            cp * ct * dphi - sp * st * dtheta,
            0.0,
            -cp * dphi,
            -sp * ct * dphi - cp * st * dtheta,
        );
        let rates = Vector3::new(dphi, dtheta, dpsi);
        let omega = e * rates;
        let omega_dot = e * Vector3::new(ddphi, ddtheta, ddpsi) + e_dot * rates;
        let ship_to_earth = ship_to_earth(phi, theta, psi);
        let a_earth = Vector3::new(m.acc[dof::SURGE], m.acc[dof::SWAY], m.acc[dof::HEAVE]);
        Self {
            gravity_in_ship: Vector3::new(g * st, -g * ct * sp, -g * ct * cp),
            accel_ref_in_ship: ship_to_earth.inverse() * a_earth,
            omega_in_ship: omega,
            omega_dot_in_ship: omega_dot,
        }
    }

    /// Specific force felt by a body at rest on the deck at `r` (ship axes, m from the
    /// reference point), m/s²: `g − a₀ − ω̇×r − ω×(ω×r)`.
    ///
    /// A body of mass m held still at `r` needs restraint forces `−m·f`. For roll and pitch
    /// alone this is the paper's eqs (25)–(36) with their misprints corrected (docs/model.md).
    pub fn specific_force_at(&self, r: &Vector3<f64>) -> Vector3<f64> {
        self.gravity_in_ship
            - self.accel_ref_in_ship
            - self.omega_dot_in_ship.cross(r)
            - self.omega_in_ship.cross(&self.omega_in_ship.cross(r))
    }

    /// The same field as `c + A·r`: returns `(c, A)` with `c = g − a₀` and
    /// `A = −[ω̇]× − [ω]×[ω]×`, so that a caller can evaluate many points cheaply.
    pub fn specific_force_affine(&self) -> (Vector3<f64>, Matrix3<f64>) {
        let w = self.omega_in_ship.cross_matrix();
        let wd = self.omega_dot_in_ship.cross_matrix();
        (self.gravity_in_ship - self.accel_ref_in_ship, -wd - w * w)
    }

    /// Express every vector in a frame rotated from ship axes by `rot` (`v_frame = rot·v_ship`).
    pub fn rotated(&self, rot: &Rotation3<f64>) -> Self {
        Self {
            gravity_in_ship: rot * self.gravity_in_ship,
            accel_ref_in_ship: rot * self.accel_ref_in_ship,
            omega_in_ship: rot * self.omega_in_ship,
            omega_dot_in_ship: rot * self.omega_dot_in_ship,
        }
    }
}

/// Rotation from ship to earth axes, `Rz(ψ)·Ry(θ)·Rx(φ)`.
pub fn ship_to_earth(phi: f64, theta: f64, psi: f64) -> Rotation3<f64> {
    Rotation3::from_euler_angles(phi, theta, psi)
}

/// Position, velocity and acceleration in earth axes of a point fixed to the ship.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DeckPoint {
    /// Position in earth axes, m.
    pub position: Vector3<f64>,
    /// Velocity in earth axes, m/s.
    pub velocity: Vector3<f64>,
    /// Acceleration in earth axes, m/s².
    pub acceleration: Vector3<f64>,
}

impl DeckPoint {
    /// The point at `r` (ship axes, m from the reference point) for motion sample `m`:
    /// `p = O + R·r`, `v = Ȯ + R·(ω×r)`, `a = Ö + R·(ω̇×r + ω×(ω×r))`.
    pub fn at(m: &ShipMotion, r: &Vector3<f64>) -> Self {
        let k = ShipKinematics::from_motion(m, 0.0);
        let rot = ship_to_earth(m.disp[dof::ROLL], m.disp[dof::PITCH], m.disp[dof::YAW]);
        let o = Vector3::new(m.disp[0], m.disp[1], m.disp[2]);
        let od = Vector3::new(m.vel[0], m.vel[1], m.vel[2]);
        let odd = Vector3::new(m.acc[0], m.acc[1], m.acc[2]);
        let w = k.omega_in_ship;
        Self {
            position: o + rot * r,
            velocity: od + rot * w.cross(r),
            acceleration: odd + rot * (k.omega_dot_in_ship.cross(r) + w.cross(&w.cross(r))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_rotation_matches_z_y_x_composition() {
        let (phi, theta, psi) = (0.3, -0.2, 0.7);
        let composed = Rotation3::from_axis_angle(&Vector3::z_axis(), psi)
            * Rotation3::from_axis_angle(&Vector3::y_axis(), theta)
            * Rotation3::from_axis_angle(&Vector3::x_axis(), phi);
        assert!((ship_to_earth(phi, theta, psi).matrix() - composed.matrix()).norm() < 1e-14);
    }

    #[test]
    fn gravity_in_ship_is_earth_gravity_rotated() {
        let mut m = ShipMotion::still(0.0);
        m.disp[dof::ROLL] = 0.25;
        m.disp[dof::PITCH] = -0.1;
        m.disp[dof::YAW] = 1.0;
        let k = ShipKinematics::from_motion(&m, 9.81);
        let rot = ship_to_earth(0.25, -0.1, 1.0);
        let expected = rot.inverse() * Vector3::new(0.0, 0.0, -9.81);
        assert!((k.gravity_in_ship - expected).norm() < 1e-12);
    }

    #[test]
    fn angular_velocity_matches_rotation_derivative() {
        // ω× = Rᵀ·Ṙ, with Ṙ by central differences of the Euler angles.
        let (a, b, c) = (0.2, 0.1, -0.4);
        let (da, db, dc) = (0.3, -0.5, 0.2);
        let mut m = ShipMotion::still(0.0);
        m.disp[3..6].copy_from_slice(&[a, b, c]);
        m.vel[3..6].copy_from_slice(&[da, db, dc]);
        let k = ShipKinematics::from_motion(&m, 9.81);
        let h = 1e-6;
        let rp = ship_to_earth(a + da * h, b + db * h, c + dc * h);
        let rm = ship_to_earth(a - da * h, b - db * h, c - dc * h);
        let rdot = (rp.matrix() - rm.matrix()) / (2.0 * h);
        let wx = ship_to_earth(a, b, c).matrix().transpose() * rdot;
        let w = Vector3::new(wx[(2, 1)], wx[(0, 2)], wx[(1, 0)]);
        assert!((w - k.omega_in_ship).norm() < 1e-8, "{w} vs {}", k.omega_in_ship);
    }
}
