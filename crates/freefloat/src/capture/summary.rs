//! Summary numbers of the motion computed from the sampled trajectory (used to compare the
//! optimization variants): time-RMS values and the torque-squared integral, trapezoid rule on
//! the (almost uniform: the last interval may be shorter) output samples.

use super::result::CaptureSummary;
use crate::math::Real;
use crate::trajectory::plan_simulation::Trajectory;

/// `∫ f(t) dt` by the trapezoid rule over the samples `t` of a per-sample value.
pub(crate) fn trapezoid(t: &[Real], f: impl Fn(usize) -> Real) -> Real {
    t.windows(2)
        .enumerate()
        .map(|(i, w)| 0.5 * (w[1] - w[0]) * (f(i) + f(i + 1)))
        .sum()
}

/// `sqrt(∫ x² dt / T)` of column `col` of rows of `width`.
fn rms(t: &[Real], rows: &[Real], width: usize, col: usize) -> Real {
    let duration = t.last().copied().unwrap_or(0.0) - t.first().copied().unwrap_or(0.0);
    if duration <= 0.0 {
        return 0.0;
    }
    (trapezoid(t, |i| rows[i * width + col].powi(2)) / duration).sqrt()
}

/// Fills the motion metrics of `summary` from `traj` (rows of nv for `v` and `a`: joints after
/// the three base coordinates).
pub(crate) fn motion_metrics(summary: &mut CaptureSummary, traj: &Trajectory, nv: usize) {
    let t = &traj.t;
    // Joints after the three base coordinates.
    let n_joints = nv - 3;
    let joint = |k: usize| nv - n_joints + k;
    summary.rms_joint_rate_rad_s = (0..n_joints)
        .map(|k| rms(t, &traj.v, nv, joint(k)))
        .collect();
    summary.peak_joint_acc_rad_s2 = (0..n_joints)
        .map(|k| {
            traj.a
                .chunks_exact(nv)
                .map(|r| r[joint(k)].abs())
                .fold(0.0, Real::max)
        })
        .collect();
    summary.rms_joint_acc_rad_s2 = (0..n_joints)
        .map(|k| rms(t, &traj.a, nv, joint(k)))
        .collect();
    summary.rms_tau_nm = (0..n_joints)
        .map(|k| rms(t, &traj.tau, n_joints, k))
        .collect();
    summary.torque_squared_integral_n2m2s = trapezoid(t, |i| {
        traj.tau[i * n_joints..(i + 1) * n_joints]
            .iter()
            .map(|x| x * x)
            .sum()
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metrics_of_a_known_signal() {
        // τ1 = t on [0, 2] s, τ2 = 1, τ3 = 0; q̇1 = t, q̈1 = −t. Fine samples: the trapezoid rule
        // is exact only for linear integrands (error ~ h² here).
        let n = 2001;
        let mut traj = Trajectory::default();
        for i in 0..n {
            let t = 2.0 * i as Real / (n - 1) as Real;
            traj.t.push(t);
            traj.tau.extend_from_slice(&[t, 1.0, 0.0]);
            traj.v.extend_from_slice(&[0.0, 0.0, 0.0, t, 0.0, 0.0]);
            traj.a.extend_from_slice(&[0.0, 0.0, 0.0, -t, 0.0, 0.0]);
        }
        let mut s = CaptureSummary::default();
        motion_metrics(&mut s, &traj, 6);
        // ∫ (t² + 1) dt over [0, 2] = 8/3 + 2; RMS of t over [0, 2] = sqrt(4/3).
        assert!((s.torque_squared_integral_n2m2s - (8.0 / 3.0 + 2.0)).abs() < 1e-5);
        assert!((s.rms_tau_nm[0] - (4.0 / 3.0 as Real).sqrt()).abs() < 1e-5);
        assert!((s.rms_tau_nm[1] - 1.0).abs() < 1e-12 && s.rms_tau_nm[2] == 0.0);
        assert!((s.rms_joint_rate_rad_s[0] - (4.0 / 3.0 as Real).sqrt()).abs() < 1e-5);
        assert!((s.peak_joint_acc_rad_s2[0] - 2.0).abs() < 1e-12);
        assert!((s.rms_joint_acc_rad_s2[0] - (4.0 / 3.0 as Real).sqrt()).abs() < 1e-5);
    }
}

/// The summary numbers of a sampled trajectory ending at `grasp` (m): goal error, clearance
/// (`min_clearance` per sample), peaks, limits, base motion from `q0`, motion metrics.
pub(crate) fn trajectory_summary(
    s: &mut CaptureSummary,
    traj: &Trajectory,
    robot: &crate::model::Robot,
    q0: &[Real],
    grasp: crate::math::Point2,
    min_clearance: &[Real],
    clearance: &crate::layers::ClearanceOptions,
) {
    use super::timed::peak;
    let (nq, nv) = (robot.nq(), robot.nv());
    let n_samples = traj.t.len();
    let last_q = &traj.q[(n_samples - 1) * nq..];
    let final_ee = crate::math::Point2::new(
        traj.ee[2 * (n_samples - 1)],
        traj.ee[2 * (n_samples - 1) + 1],
    );
    s.goal_error_m = (final_ee - grasp).norm();
    s.min_clearance_m = min_clearance.iter().copied().fold(Real::INFINITY, Real::min);
    s.peak_repulsion_n = clearance.repulsion(s.min_clearance_m);
    let n_joints = robot.n_joints();
    s.peak_joint_rate_rad_s = (0..n_joints).map(|k| peak(&traj.v, nv, 3 + k)).collect();
    s.peak_tau_nm = (0..n_joints)
        .map(|k| peak(&traj.tau, n_joints, k))
        .collect();
    s.peak_base_omega_rad_s = peak(&traj.v, nv, 2);
    s.peak_base_speed_m_s = traj
        .v
        .chunks_exact(nv)
        .map(|r| (r[0] * r[0] + r[1] * r[1]).sqrt())
        .fold(0.0, Real::max);
    s.base_attitude_change_rad = last_q[2] - q0[2];
    s.base_displacement_m = ((last_q[0] - q0[0]).powi(2) + (last_q[1] - q0[1]).powi(2)).sqrt();
    s.joint_rate_limits_ok = (0..n_joints).all(|k| {
        s.peak_joint_rate_rad_s[k] <= robot.joint_body(k).velocity_limit * (1.0 + 1e-9)
    });
    s.torque_limits_ok = (0..n_joints)
        .all(|k| s.peak_tau_nm[k] <= robot.joint_body(k).torque_limit * (1.0 + 1e-9));
    motion_metrics(s, traj, nv);
}
