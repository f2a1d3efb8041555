//! Forward dynamics of the free-floating robot: `H(q) a = [0; τ] + Jᵀ w − C(q, v) v`, solved by a
//! Cholesky factorization of H. The base is unactuated (no base wrench); `w` is an optional
//! external wrench `[f; n]` at the end-effector point (force N, moment N m, inertial frame).

use super::cholesky::{factor_in_place, solve_vector_in_place};
use super::crba::crba_after_kinematics;
use super::data::Data;
use super::jacobians::ee_jacobian_after_kinematics;
use super::kinematics::forward_kinematics_unchecked;
use super::rnea::{rnea_after_kinematics, Acceleration};
use super::robot::Robot;
use crate::error::Result;
use crate::math::Real;

/// Computes `data.a` (nv): base accelerations (planar `[ẍ0, ÿ0, θ̈0]`; spatial `[a0; ω̇0]`, CoM
/// acceleration and angular acceleration in the inertial frame) then joint accelerations, for
/// joint torques `tau` (n_joints, N m or N) and an optional EE wrench (6: `[f; n]`, inertial).
pub fn forward_dynamics(
    robot: &Robot,
    data: &mut Data,
    q: &[Real],
    v: &[Real],
    tau: &[Real],
    ee_wrench: Option<&[Real; 6]>,
) -> Result<()> {
    robot.check_dynamics_inputs(data, q, v, ("tau", tau), ee_wrench)?;
    forward_kinematics_unchecked(robot, data, q);
    forward_dynamics_after_kinematics(robot, data, v, tau, ee_wrench)
}

pub(crate) fn forward_dynamics_after_kinematics(
    robot: &Robot,
    data: &mut Data,
    v: &[Real],
    tau: &[Real],
    ee_wrench: Option<&[Real; 6]>,
) -> Result<()> {
    let nv = robot.nv();
    let nvb = robot.nv_base();
    crba_after_kinematics(robot, data);
    rnea_after_kinematics(robot, data, v, Acceleration::Zero);
    for i in 0..nv {
        data.a[i] = -data.tau[i];
    }
    for (j, &t) in tau.iter().enumerate() {
        data.a[nvb + j] += t;
    }
    if let Some(w) = ee_wrench {
        ee_jacobian_after_kinematics(robot, data);
        for c in 0..nv {
            let mut s = 0.0;
            for r in 0..6 {
                s += data.jac[(r, c)] * w[r];
            }
            data.a[c] += s;
        }
    }
    data.h_factor.copy_from(&data.h);
    factor_in_place(&mut data.h_factor, nv, "H")?;
    solve_vector_in_place(&data.h_factor, nv, &mut data.a);
    Ok(())
}
