//! Zero-momentum quantities of the free-floating robot: the base reaction map
//! `v_b = −H_b⁻¹ H_bm q̇_m`, the generalized Jacobian `J* = J_m − J_b H_b⁻¹ H_bm` (EE point velocity
//! and angular velocity in the inertial frame as a function of the joint rates alone) and the
//! generalized inertia `H* = H_m − H_bmᵀ H_b⁻¹ H_bm` (so that `T = ½ q̇_mᵀ H* q̇_m` at zero momentum).

use super::cholesky::{factor_in_place, solve_matrix_in_place};
use super::crba::crba_after_kinematics;
use super::data::{task_rows, Data};
use super::jacobians::ee_jacobian_after_kinematics;
use super::kinematics::forward_kinematics_unchecked;
use super::robot::Robot;
use crate::error::Result;
use crate::math::Real;

/// Kinematics + CRBA + `data.base_map = H_b⁻¹ H_bm` (the base reaction map is `−base_map`).
pub fn base_reaction_map(robot: &Robot, data: &mut Data, q: &[Real]) -> Result<()> {
    robot.check_data(data)?;
    robot.check_q("q", q)?;
    forward_kinematics_unchecked(robot, data, q);
    crba_after_kinematics(robot, data);
    base_map_after_crba(robot, data)
}

/// `data.base_map = H_b⁻¹ H_bm` from `data.h`.
pub(crate) fn base_map_after_crba(robot: &Robot, data: &mut Data) -> Result<()> {
    let nvb = robot.nv_base();
    let n = robot.n_joints();
    for i in 0..nvb {
        for j in 0..nvb {
            data.hb_factor[(i, j)] = data.h[(i, j)];
        }
        for j in 0..n {
            data.base_map[(i, j)] = data.h[(i, nvb + j)];
        }
    }
    factor_in_place(&mut data.hb_factor, nvb, "H_b")?;
    solve_matrix_in_place(&data.hb_factor, nvb, &mut data.base_map);
    Ok(())
}

/// Computes `data.jstar` (task_dim × n_joints: planar rows `[vx, vy, ωz]`, spatial `[v; ω]`,
/// inertial frame), with everything it needs: kinematics, H, the H_b solve, the EE Jacobian.
pub fn generalized_jacobian(robot: &Robot, data: &mut Data, q: &[Real]) -> Result<()> {
    base_reaction_map(robot, data, q)?;
    ee_jacobian_after_kinematics(robot, data);
    jstar_after_base_map(robot, data);
    Ok(())
}

/// J* from `data.jac` and `data.base_map`.
pub(crate) fn jstar_after_base_map(robot: &Robot, data: &mut Data) {
    let nvb = robot.nv_base();
    let n = robot.n_joints();
    for (r, &row) in task_rows(robot).iter().enumerate() {
        for j in 0..n {
            let mut s = data.jac[(row, nvb + j)];
            for b in 0..nvb {
                s -= data.jac[(row, b)] * data.base_map[(b, j)];
            }
            data.jstar[(r, j)] = s;
        }
    }
}

/// Computes `data.hstar = H_m − H_bmᵀ H_b⁻¹ H_bm` (n_joints × n_joints). Runs kinematics and CRBA.
pub fn generalized_inertia(robot: &Robot, data: &mut Data, q: &[Real]) -> Result<()> {
    base_reaction_map(robot, data, q)?;
    hstar_after_base_map(robot, data);
    Ok(())
}

/// [`generalized_jacobian()`] and [`generalized_inertia()`] together: `data.jstar` and
/// `data.hstar` from one kinematics, CRBA and base-reaction pass.
pub fn generalized_jacobian_and_inertia(robot: &Robot, data: &mut Data, q: &[Real]) -> Result<()> {
    generalized_jacobian(robot, data, q)?;
    hstar_after_base_map(robot, data);
    Ok(())
}

fn hstar_after_base_map(robot: &Robot, data: &mut Data) {
    let nvb = robot.nv_base();
    let n = robot.n_joints();
    for i in 0..n {
        for j in 0..n {
            let mut s = data.h[(nvb + i, nvb + j)];
            for b in 0..nvb {
                s -= data.h[(b, nvb + i)] * data.base_map[(b, j)];
            }
            data.hstar[(i, j)] = s;
        }
    }
}
