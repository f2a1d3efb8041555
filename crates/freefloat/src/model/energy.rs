//! Kinetic energy of the system, paper eq. 13: `T = Σ ½ m_i v_iᵀ v_i + ½ ω_iᵀ I_i ω_i` over the base
//! and the links, with v_i the velocity of each centre of mass and I_i the inertia about it. It
//! is computed body by body (not from H), so `T = ½ vᵀ H v` is a real check of H.

use super::data::Data;
use super::kinematics::{forward_kinematics_unchecked, velocities_unchecked};
use super::robot::Robot;
use crate::error::Result;
use crate::math::Real;

/// Kinetic energy, J.
pub fn kinetic_energy(robot: &Robot, data: &mut Data, q: &[Real], v: &[Real]) -> Result<Real> {
    robot.check_data(data)?;
    robot.check_q("q", q)?;
    robot.check_v("v", v)?;
    forward_kinematics_unchecked(robot, data, q);
    velocities_unchecked(robot, data, v);
    Ok(kinetic_energy_after_velocities(robot, data))
}

pub(crate) fn kinetic_energy_after_velocities(robot: &Robot, data: &Data) -> Real {
    let mut t = 0.0;
    for (k, b) in robot.bodies.iter().enumerate() {
        let vel = &data.vel[k];
        let v_c = vel.point_velocity(&data.com_local[k]);
        t += 0.5 * b.mass * v_c.norm_squared() + 0.5 * vel.ang.dot(&(data.inertia_c[k] * vel.ang));
    }
    t
}
