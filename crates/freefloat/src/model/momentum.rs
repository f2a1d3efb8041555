//! Linear and angular momentum of the whole system, and the system centre of mass.

use super::data::Data;
use super::kinematics::{forward_kinematics_unchecked, velocities_unchecked};
use super::robot::Robot;
use crate::error::Result;
use crate::math::{Real, Vector3};

/// Momentum of the system, inertial frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Momentum {
    /// Linear momentum, kg m/s.
    pub linear: Vector3,
    /// Angular momentum about the inertial origin, kg m²/s.
    pub angular_origin: Vector3,
    /// Angular momentum about the system centre of mass, kg m²/s.
    pub angular_com: Vector3,
    /// System centre of mass, inertial frame, m.
    pub com: Vector3,
    /// Velocity of the system centre of mass, inertial frame, m/s.
    pub com_velocity: Vector3,
}

/// Sums `I_k V_k` over every body (each body's momentum about the base, then moved to O and the CoM).
pub fn momentum(robot: &Robot, data: &mut Data, q: &[Real], v: &[Real]) -> Result<Momentum> {
    robot.check_data(data)?;
    robot.check_q("q", q)?;
    robot.check_v("v", v)?;
    forward_kinematics_unchecked(robot, data, q);
    velocities_unchecked(robot, data, v);
    Ok(momentum_after_velocities(robot, data))
}

pub(crate) fn momentum_after_velocities(robot: &Robot, data: &Data) -> Momentum {
    let mut linear = Vector3::zeros();
    let mut angular = Vector3::zeros();
    for k in 0..robot.bodies.len() {
        let h = data.inertia_o[k].mul(&data.vel[k]);
        linear += h.lin;
        angular += h.ang;
    }
    // `angular` is about the reference point `data.origin`; move it to O and to the CoM.
    let com = data.com_system;
    Momentum {
        linear,
        angular_origin: angular + data.origin.cross(&linear),
        angular_com: angular - data.com_system_local.cross(&linear),
        com,
        com_velocity: linear / robot.total_mass,
    }
}
