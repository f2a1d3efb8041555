//! Kinetic energy of the free-floating system at zero momentum (paper eq. 13) and the
//! minimum-energy joint rate for a required end-effector velocity.
//!
//! With zero momentum the base twist follows the joints, and eq. 13's sum over the base and the
//! links is `T = ½ q̇ᵀ H*(q) q̇` with the generalized inertia `H*` ([`generalized_inertia`]).
//! The arm is redundant, so an end-effector point velocity `v` (m/s, inertial) is produced by a
//! whole line of joint rates `J* q̇ = v` (`J*` = position rows of the generalized Jacobian). The one
//! of least kinetic energy is the `H*`-weighted pseudo-inverse solution
//! `q̇ = H*⁻¹ J*ᵀ (J* H*⁻¹ J*ᵀ)⁻¹ v`, with energy `T_min = ½ vᵀ (J* H*⁻¹ J*ᵀ)⁻¹ v` (Lagrange
//! multipliers of `min ½ q̇ᵀ H* q̇` s.t. `J* q̇ = v`).

use super::planar_arm::N_JOINTS;
use crate::error::{Error, Result};
use crate::math::{Matrix3, Real, Vector2, Vector3};
use crate::model::{generalized_inertia, generalized_jacobian_and_inertia, Data, Robot};

/// `T = ½ q̇ᵀ H*(q) q̇` (J) at full configuration `q_full` for joint rates `qd` (rad/s).
pub fn system_energy(robot: &Robot, data: &mut Data, q_full: &[Real], qd: &[Real]) -> Result<Real> {
    generalized_inertia(robot, data, q_full)?;
    let n = robot.n_joints();
    if qd.len() != n {
        return Err(Error::invalid(
            "qd",
            format!("{} values", qd.len()),
            format!("one rate per joint ({n})"),
        ));
    }
    let mut t = 0.0;
    for i in 0..n {
        for j in 0..n {
            t += qd[i] * data.hstar[(i, j)] * qd[j];
        }
    }
    Ok(0.5 * t)
}

/// The minimum-energy joint rate for an end-effector velocity, and what it costs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MinEnergyRate {
    /// `T_min` (J).
    pub energy: Real,
    /// The joint rates producing the velocity with that energy (rad/s).
    pub rate: [Real; N_JOINTS],
    /// Manipulability `sqrt(det(J* J*ᵀ))` at the configuration (m²), computed on the way.
    pub manipulability: Real,
}

/// [`MinEnergyRate`] at `q_full` (`[x0, y0, θ0, q1, q2, q3]`) for the end-effector velocity `v`
/// (m/s, inertial). `Ok(None)` at a singular configuration (`J* H*⁻¹ J*ᵀ` not invertible).
pub fn min_energy_rate(
    robot: &Robot,
    data: &mut Data,
    q_full: &[Real],
    v: &Vector2,
) -> Result<Option<MinEnergyRate>> {
    if robot.n_joints() != N_JOINTS {
        return Err(Error::invalid(
            "robot",
            format!("{} joints", robot.n_joints()),
            "a planar arm with 3 joints",
        ));
    }
    generalized_jacobian_and_inertia(robot, data, q_full)?;
    let j: [Vector3; 2] = [
        Vector3::new(data.jstar[(0, 0)], data.jstar[(0, 1)], data.jstar[(0, 2)]),
        Vector3::new(data.jstar[(1, 0)], data.jstar[(1, 1)], data.jstar[(1, 2)]),
    ];
    let manipulability = (j[0].norm_squared() * j[1].norm_squared() - j[0].dot(&j[1]).powi(2))
        .max(0.0)
        .sqrt();
    let h = Matrix3::from_fn(|r, c| data.hstar[(r, c)]);
    let Some(chol) = h.cholesky() else {
        return Ok(None);
    };
    // A = H*⁻¹ J*ᵀ (3 × 2, by columns), G = J* A (2 × 2, symmetric positive semi-definite).
    let a = [chol.solve(&j[0]), chol.solve(&j[1])];
    let g = [
        [j[0].dot(&a[0]), j[0].dot(&a[1])],
        [j[1].dot(&a[0]), j[1].dot(&a[1])],
    ];
    let det = g[0][0] * g[1][1] - g[0][1] * g[1][0];
    let scale = g[0][0] * g[1][1];
    if det.is_nan() || det <= 1e-12 * scale.max(Real::MIN_POSITIVE) {
        return Ok(None);
    }
    // y = G⁻¹ v; q̇ = A y; T = ½ vᵀ y.
    let y = [
        (g[1][1] * v.x - g[0][1] * v.y) / det,
        (g[0][0] * v.y - g[1][0] * v.x) / det,
    ];
    let rate_v = a[0] * y[0] + a[1] * y[1];
    Ok(Some(MinEnergyRate {
        energy: 0.5 * (v.x * y[0] + v.y * y[1]),
        rate: [rate_v.x, rate_v.y, rate_v.z],
        manipulability,
    }))
}
