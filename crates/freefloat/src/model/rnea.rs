//! Recursive Newton–Euler: generalized forces `τ = H(q) a + C(q, v) v` for given (q, v, a), in the
//! inertial frame at the base reference point `data.origin`. With `a = 0` it gives the nonlinear effects C(q, v) v
//! (there is no gravity in orbit for a free-floating system).

use super::data::Data;
use super::kinematics::{base_twist, forward_kinematics_unchecked};
use super::robot::Robot;
use crate::error::Result;
use crate::math::Real;

/// Computes `data.tau = H a + C v` (nv). Runs kinematics.
pub fn rnea(robot: &Robot, data: &mut Data, q: &[Real], v: &[Real], a: &[Real]) -> Result<()> {
    robot.check_data(data)?;
    robot.check_q("q", q)?;
    robot.check_v("v", v)?;
    robot.check_v("a", a)?;
    forward_kinematics_unchecked(robot, data, q);
    rnea_after_kinematics(robot, data, v, Acceleration::Full(a));
    Ok(())
}

/// Computes `data.nle = C(q, v) v` (nv). Runs kinematics.
pub fn nonlinear_effects(robot: &Robot, data: &mut Data, q: &[Real], v: &[Real]) -> Result<()> {
    robot.check_data(data)?;
    robot.check_q("q", q)?;
    robot.check_v("v", v)?;
    forward_kinematics_unchecked(robot, data, q);
    rnea_after_kinematics(robot, data, v, Acceleration::Zero);
    data.nle.copy_from(&data.tau);
    Ok(())
}

/// The acceleration RNEA is evaluated at.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Acceleration<'a> {
    /// a = 0 (gives C(q, v) v).
    Zero,
    /// A full acceleration vector (nv).
    Full(&'a [Real]),
    /// Zero base acceleration, these joint accelerations (n_joints): gives `H_{·m} a_m + C v`.
    Joints(&'a [Real]),
}

impl Acceleration<'_> {
    fn base(&self, i: usize) -> Real {
        match self {
            Acceleration::Full(a) => a[i],
            _ => 0.0,
        }
    }
    fn joint(&self, nvb: usize, j: usize) -> Real {
        match self {
            Acceleration::Zero => 0.0,
            Acceleration::Full(a) => a[nvb + j],
            Acceleration::Joints(a) => a[j],
        }
    }
}

/// RNEA on the current kinematics at acceleration `a`. Result in `data.tau`; body twists in
/// `data.vel`.
pub(crate) fn rnea_after_kinematics(
    robot: &Robot,
    data: &mut Data,
    v: &[Real],
    a: Acceleration<'_>,
) {
    let nvb = robot.nv_base();
    let (v0, s_dot_v) = base_twist(robot, data, v);
    let mut a0 = s_dot_v;
    for i in 0..nvb {
        a0 = a0.add(&data.s[i].scale(a.base(i)));
    }
    data.vel[0] = v0;
    data.acc[0] = a0;
    for k in 0..robot.bodies.len() {
        if k > 0 {
            let b = &robot.bodies[k];
            let (mut vk, mut ak) = (data.vel[b.parent], data.acc[b.parent]);
            if let Some(d) = b.dof {
                let s = data.s[nvb + d];
                let vj = s.scale(v[nvb + d]);
                vk = vk.add(&vj);
                // The joint axis moves with the parent: d/dt(S q̇) = S q̈ + V ×ₘ S q̇.
                ak = ak.add(&vk.cross_motion(&vj));
                ak = ak.add(&s.scale(a.joint(nvb, d)));
            }
            data.vel[k] = vk;
            data.acc[k] = ak;
        }
        let inertia = &data.inertia_o[k];
        let momentum = inertia.mul(&data.vel[k]);
        data.force[k] = inertia
            .mul(&data.acc[k])
            .add(&data.vel[k].cross_force(&momentum));
    }
    for k in (1..robot.bodies.len()).rev() {
        let b = &robot.bodies[k];
        if let Some(d) = b.dof {
            data.tau[nvb + d] = data.s[nvb + d].dot(&data.force[k]);
        }
        let f = data.force[k];
        data.force[b.parent] = data.force[b.parent].add(&f);
    }
    for i in 0..nvb {
        data.tau[i] = data.s[i].dot(&data.force[0]);
    }
}
