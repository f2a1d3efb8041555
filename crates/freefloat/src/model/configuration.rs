//! Configuration-space operations: `q̇` from `v` (the quaternion rate for spatial bases) and the
//! exact integration `q ⊕ v dt` used by the integrators.

use super::robot::{BaseKind, Robot};
use crate::error::{ensure_len, Result};
use crate::math::Real;

fn check(robot: &Robot, q: &[Real], v: &[Real], out: &[Real]) -> Result<()> {
    robot.check_q("q", q)?;
    robot.check_v("v", v)?;
    ensure_len("out", robot.nq(), out.len())
}

/// Writes `q̇` (length nq) for velocity `v` at `q`. Spatial base: `ṗ = v0` and, with ω0 in the
/// inertial frame, `q̇_quat = ½ [0, ω0] ⊗ q` (Hamilton product, `[qx, qy, qz, qw]` storage).
/// Errors if the lengths are wrong or a value is not finite.
pub fn q_dot(robot: &Robot, q: &[Real], v: &[Real], out: &mut [Real]) -> Result<()> {
    check(robot, q, v, out)?;
    q_dot_unchecked(robot, q, v, out);
    Ok(())
}

/// [`q_dot`] for inputs already checked (the integrators' stages, where the quaternion is not
/// exactly unit between normalizations).
pub(crate) fn q_dot_unchecked(robot: &Robot, q: &[Real], v: &[Real], out: &mut [Real]) {
    let nqb = robot.nq_base();
    let nvb = robot.nv_base();
    match robot.base_kind {
        BaseKind::Planar => out[..3].copy_from_slice(&v[..3]),
        BaseKind::Spatial => {
            out[..3].copy_from_slice(&v[..3]);
            let (x, y, z, w) = (q[3], q[4], q[5], q[6]);
            let (wx, wy, wz) = (v[3], v[4], v[5]);
            // [0, ω] ⊗ [w, u] = [−ω·u, w ω + ω × u]
            out[3] = 0.5 * (w * wx + (wy * z - wz * y));
            out[4] = 0.5 * (w * wy + (wz * x - wx * z));
            out[5] = 0.5 * (w * wz + (wx * y - wy * x));
            out[6] = -0.5 * (wx * x + wy * y + wz * z);
        }
    }
    out[nqb..].copy_from_slice(&v[nvb..]);
}

/// `out = q ⊕ v dt`: joints and positions move linearly; the base quaternion is rotated by the
/// exact exponential of `ω0 dt` (inertial ω, so the increment multiplies from the left) and
/// renormalized.
/// Errors if the lengths are wrong or a value is not finite.
pub fn integrate(robot: &Robot, q: &[Real], v: &[Real], dt: Real, out: &mut [Real]) -> Result<()> {
    check(robot, q, v, out)?;
    crate::error::ensure_finite("dt", &[dt])?;
    integrate_unchecked(robot, q, v, dt, out);
    Ok(())
}

/// [`integrate`] for checked inputs.
pub(crate) fn integrate_unchecked(
    robot: &Robot,
    q: &[Real],
    v: &[Real],
    dt: Real,
    out: &mut [Real],
) {
    let nqb = robot.nq_base();
    let nvb = robot.nv_base();
    match robot.base_kind {
        BaseKind::Planar => {
            for i in 0..3 {
                out[i] = q[i] + v[i] * dt;
            }
        }
        BaseKind::Spatial => {
            for i in 0..3 {
                out[i] = q[i] + v[i] * dt;
            }
            let (wx, wy, wz) = (v[3] * dt, v[4] * dt, v[5] * dt);
            let angle = (wx * wx + wy * wy + wz * wz).sqrt();
            // dq = [sin(θ/2) ω̂, cos(θ/2)]; sin(θ/2)/θ → 1/2 as θ → 0.
            let (s, c) = if angle < 1e-12 {
                (0.5, 1.0)
            } else {
                ((0.5 * angle).sin() / angle, (0.5 * angle).cos())
            };
            let (dx, dy, dz, dw) = (wx * s, wy * s, wz * s, c);
            let (x, y, z, w) = (q[3], q[4], q[5], q[6]);
            let mut r = [
                dw * x + dx * w + dy * z - dz * y,
                dw * y - dx * z + dy * w + dz * x,
                dw * z + dx * y - dy * x + dz * w,
                dw * w - dx * x - dy * y - dz * z,
            ];
            let n = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]).sqrt();
            for e in r.iter_mut() {
                *e /= n;
            }
            out[3..7].copy_from_slice(&r);
        }
    }
    for i in 0..robot.n_joints() {
        out[nqb + i] = q[nqb + i] + v[nvb + i] * dt;
    }
}
