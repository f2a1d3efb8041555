//! Free-floating inverse dynamics: for prescribed joint accelerations, the base accelerations and
//! joint torques consistent with a free base (no base wrench). Partitioning `H a + C v = [0; τ] + Jᵀ w`:
//! `H_b a_b = Jᵀ_b w − (H_bm a_m + c_b)` and `τ = H_bmᵀ a_b + H_m a_m + c_m − Jᵀ_m w`.
//! One RNEA pass with `a_b = 0` gives `H_{·m} a_m + c`; the base solve uses the CRBA block H_b.

use super::cholesky::{factor_in_place, solve_vector_in_place};
use super::crba::crba_after_kinematics;
use super::data::Data;
use super::jacobians::ee_jacobian_after_kinematics;
use super::kinematics::forward_kinematics_unchecked;
use super::rnea::{rnea_after_kinematics, Acceleration};
use super::robot::Robot;
use crate::error::Result;
use crate::math::Real;

/// Computes `data.tau_joints` (n_joints, N m or N) and `data.a` (nv: base accelerations as in
/// [`super::forward_dynamics()`], then `a_joints`) for joint accelerations `a_joints`.
pub fn inverse_dynamics(
    robot: &Robot,
    data: &mut Data,
    q: &[Real],
    v: &[Real],
    a_joints: &[Real],
    ee_wrench: Option<&[Real; 6]>,
) -> Result<()> {
    robot.check_dynamics_inputs(data, q, v, ("a_joints", a_joints), ee_wrench)?;
    let nv = robot.nv();
    let nvb = robot.nv_base();
    let n = robot.n_joints();
    forward_kinematics_unchecked(robot, data, q);
    crba_after_kinematics(robot, data);
    rnea_after_kinematics(robot, data, v, Acceleration::Joints(a_joints));
    // External wrench as generalized force g = Jᵀ w.
    data.scratch.fill(0.0);
    if let Some(w) = ee_wrench {
        ee_jacobian_after_kinematics(robot, data);
        for c in 0..nv {
            let mut s = 0.0;
            for r in 0..6 {
                s += data.jac[(r, c)] * w[r];
            }
            data.scratch[c] = s;
        }
    }
    for i in 0..nvb {
        for j in 0..nvb {
            data.hb_factor[(i, j)] = data.h[(i, j)];
        }
        data.a[i] = data.scratch[i] - data.tau[i];
    }
    factor_in_place(&mut data.hb_factor, nvb, "H_b")?;
    solve_vector_in_place(&data.hb_factor, nvb, &mut data.a);
    for j in 0..n {
        data.a[nvb + j] = a_joints[j];
        let mut t = data.tau[nvb + j] - data.scratch[nvb + j];
        for b in 0..nvb {
            t += data.h[(b, nvb + j)] * data.a[b];
        }
        data.tau_joints[j] = t;
    }
    Ok(())
}
