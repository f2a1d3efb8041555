//! End-effector Jacobians (paper eq. 4): `[v_e; ω_e] = J_b v_b + J_m q̇_m`, where v_e is the
//! velocity of the end-effector point and ω_e the end-effector angular velocity, both in the
//! inertial frame. `data.jac = [J_b J_m]` (6 × nv); the time derivative `data.jac_dot` too.

use super::data::Data;
use super::kinematics::{forward_kinematics_unchecked, velocities_unchecked};
use super::robot::{BaseKind, Robot};
use super::spatial::Motion;
use crate::error::Result;
use crate::math::{Real, Vector3};

/// Computes `data.jac` (6 × nv, rows `[v_e; ω_e]`, inertial frame). Runs kinematics.
pub fn ee_jacobian(robot: &Robot, data: &mut Data, q: &[Real]) -> Result<()> {
    robot.check_data(data)?;
    robot.check_q("q", q)?;
    forward_kinematics_unchecked(robot, data, q);
    ee_jacobian_after_kinematics(robot, data);
    Ok(())
}

/// Writes one column from the motion subspace `s` (at `data.origin`): point velocity at the EE
/// (`p_ee` relative to `data.origin`) and ω.
fn set_column(data: &mut Data, col: usize, s: &Motion, p_ee: &Vector3) {
    let lin = s.point_velocity(p_ee);
    for r in 0..3 {
        data.jac[(r, col)] = lin[r];
        data.jac[(3 + r, col)] = s.ang[r];
    }
}

/// EE Jacobian on the current kinematics.
pub(crate) fn ee_jacobian_after_kinematics(robot: &Robot, data: &mut Data) {
    let nvb = robot.nv_base();
    let p_ee = data.ee_local;
    data.jac.fill(0.0);
    for i in 0..nvb {
        let s = data.s[i];
        set_column(data, i, &s, &p_ee);
    }
    for &d in &robot.support[robot.ee_body] {
        let s = data.s[nvb + d];
        set_column(data, nvb + d, &s, &p_ee);
    }
}

/// Computes `data.jac` and its time derivative `data.jac_dot` at (q, v). Runs kinematics.
pub fn ee_jacobian_time_derivative(
    robot: &Robot,
    data: &mut Data,
    q: &[Real],
    v: &[Real],
) -> Result<()> {
    robot.check_data(data)?;
    robot.check_q("q", q)?;
    robot.check_v("v", v)?;
    forward_kinematics_unchecked(robot, data, q);
    ee_jacobian_after_kinematics(robot, data);
    velocities_unchecked(robot, data, v);
    let nvb = robot.nv_base();
    let p_ee = data.ee_local;
    let p_ee_dot = data.vel[robot.ee_body].point_velocity(&p_ee);
    data.jac_dot.fill(0.0);
    // Base columns: translations are constant; rotation axes (inertial) are constant but pass
    // through the moving base centre of mass: d/dt (e × (p_ee − c0)) = e × (ṗ_ee − ċ0).
    let c0_dot = match robot.base_kind {
        BaseKind::Planar => Vector3::new(v[0], v[1], 0.0),
        BaseKind::Spatial => Vector3::new(v[0], v[1], v[2]),
    };
    let first_rot = match robot.base_kind {
        BaseKind::Planar => 2,
        BaseKind::Spatial => 3,
    };
    for i in first_rot..nvb {
        let lin = data.s[i].ang.cross(&(p_ee_dot - c0_dot));
        for r in 0..3 {
            data.jac_dot[(r, i)] = lin[r];
        }
    }
    // Joint columns: the subspace S moves with the parent body, Ṡ = V_parent ×ₘ S, and the EE point
    // moves with ṗ_ee: d/dt (S.lin + S.ang × p) = Ṡ.lin + Ṡ.ang × p + S.ang × ṗ.
    for &d in &robot.support[robot.ee_body] {
        let body = robot.dof_body[d];
        let parent = robot.bodies[body].parent;
        let s = data.s[nvb + d];
        let s_dot = data.vel[parent].cross_motion(&s);
        let lin = s_dot.point_velocity(&p_ee) + s.ang.cross(&p_ee_dot);
        for r in 0..3 {
            data.jac_dot[(r, nvb + d)] = lin[r];
            data.jac_dot[(3 + r, nvb + d)] = s_dot.ang[r];
        }
    }
    Ok(())
}
