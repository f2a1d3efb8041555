//! Numerical inverse kinematics of a free-floating planar arm of four joints or more (no
//! closed form): the joint angles that put the end effector at a point with a given orientation
//! at base attitude θ0, the system centre of mass fixed (zero momentum).
//!
//! The task is written on the virtual manipulator ([`PlanarArm::virt`]):
//! `ee − c = R(θ0) v_0 + Σ_k R(α_k) v_{k+1}`, `φ = α_n + β_n`, `α_k = θ0 + c_k + Σ_{i≤k} s_i q_i`,
//! so its Jacobian is closed form: `∂ee/∂q_i = s_i ⊥(Σ_{k≥i} R(α_k) v_{k+1})`, `∂φ/∂q_i = s_i`.
//! Each iteration is a damped least-squares step from the current `q`: `Δq = J⁺ e` with
//! `J⁺ = Jᵀ (J Jᵀ + λ² I)⁻¹` (the orientation row weighted by the last link's length so both
//! rows are metres), the minimum-norm joint motion that removes the linearized error, so the
//! solution found lies near the seed. Started from the caller's reference configuration it
//! follows the self-motion continuously; started from the fixed seeds of [`self_motion_seeds`]
//! it samples other points of the `(n − 3)`-dimensional self-motion manifold. (A projection onto
//! the solution nearest the seed, `x = q_s + J⁺(e + J (q − q_s))`, was tried first: from seeds
//! a radian or more away it oscillated instead of converging.)

use super::joint_vec::Joints;
use super::planar_arm::{wrap, PlanarArm};
use crate::math::{Matrix3, Point2, Real, Vector2, Vector3};
use std::f64::consts::PI;

/// Largest number of iterations per seed.
const MAX_ITERATIONS: usize = 60;
/// Convergence: end-effector position error (m) and orientation error (rad).
const TOLERANCE: Real = 1e-11;
/// Damping λ² (m²) of the least-squares step; small, the reach test below excludes targets
/// out of reach, where damping would matter.
const DAMPING: Real = 1e-8;
/// Largest joint change of one step (rad): keeps the linearization valid far from the solution.
const MAX_STEP_RAD: Real = 0.5;
/// Number of fixed seeds that sample the self-motion ([`self_motion_seeds`]).
pub const SELF_MOTION_SEEDS: usize = 6;

fn rot(a: Real, v: &Vector2) -> Vector2 {
    let (s, c) = a.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// True when the point `w` (m, relative to the first free virtual link's joint) can be spanned
/// by vectors of the given lengths with free directions: `|w|` in
/// `[max(0, 2 max ℓ − Σ ℓ), Σ ℓ]`.
fn spans(w: &Vector2, lengths: impl Iterator<Item = Real>) -> bool {
    let (mut total, mut longest) = (0.0, 0.0);
    for l in lengths {
        total += l;
        longest = Real::max(longest, l);
    }
    let r = w.norm();
    r <= total + 1e-12 && r + 1e-12 >= 2.0 * longest - total
}

/// Residual `[e_x, e_y, w e_φ]` (m) and Jacobian rows of the weighted task at joints `q`.
fn residual_and_jacobian(
    arm: &PlanarArm,
    target: &Vector2,
    phi: Real,
    theta0: Real,
    weight: Real,
    q: &[Real],
    jac: &mut [[Real; 3]],
) -> Vector3 {
    let n = arm.n_joints();
    let alpha = arm.body_angles(theta0, q);
    let mut terms = [Vector2::zeros(); super::joint_vec::MAX_JOINTS];
    for k in 0..n {
        terms[k] = rot(alpha[k], &arm.virt[k + 1]);
    }
    // Suffix sums Σ_{k≥i} R(α_k) v_{k+1}, accumulated from the tip.
    let mut suffix = Vector2::zeros();
    for i in (0..n).rev() {
        suffix += terms[i];
        jac[i] = [
            -arm.sign[i] * suffix.y,
            arm.sign[i] * suffix.x,
            arm.sign[i] * weight,
        ];
    }
    let ee = rot(theta0, &arm.virt[0]) + suffix;
    let e = target - ee;
    let e_phi = wrap(phi - (alpha[n - 1] + arm.beta[n - 1]));
    Vector3::new(e.x, e.y, weight * e_phi)
}

/// The joint angles (rad, each wrapped into (−π, π]) reached from `seed` that put the
/// end effector at `p` (m) with orientation φ (rad) at base attitude θ0 (rad), the system centre
/// of mass at `com` (m); `None` when out of reach or when the iteration does not converge
/// from this seed. Joint limits are the caller's ([`PlanarArm::within_limits`]).
pub fn solve(
    arm: &PlanarArm,
    p: &Point2,
    phi: Real,
    theta0: Real,
    com: &Point2,
    seed: &[Real],
) -> Option<Joints> {
    let n = arm.n_joints();
    let target = p - com;
    // Exact reach test with φ fixed: the last virtual link's direction is known, the others
    // are free (joint limits aside), so the rest must span what remains.
    let alpha_last = phi - arm.beta[n - 1];
    let rest = target - rot(theta0, &arm.virt[0]) - rot(alpha_last, &arm.virt[n]);
    if !spans(&rest, (1..n).map(|k| arm.virt[k].norm())) {
        return None;
    }
    let weight = arm.len[n - 1];
    let mut q = Joints::from_slice(seed);
    let mut jac = [[0.0; 3]; super::joint_vec::MAX_JOINTS];
    for _ in 0..MAX_ITERATIONS {
        let e = residual_and_jacobian(arm, &target, phi, theta0, weight, &q, &mut jac[..n]);
        if e.x.abs().max(e.y.abs()) < TOLERANCE && e.z.abs() < TOLERANCE * weight {
            return Some(q.map(wrap));
        }
        // Δq = Jᵀ (J Jᵀ + λ² I)⁻¹ e.
        let mut jjt = Matrix3::from_diagonal_element(DAMPING);
        for i in 0..n {
            let ji = Vector3::new(jac[i][0], jac[i][1], jac[i][2]);
            jjt += ji * ji.transpose();
        }
        let y = jjt.cholesky()?.solve(&e);
        let mut step = Joints::from_fn(n, |i| jac[i][0] * y.x + jac[i][1] * y.y + jac[i][2] * y.z);
        let largest = step.iter().fold(0.0, |m: Real, x| m.max(x.abs()));
        if !largest.is_finite() {
            return None;
        }
        if largest > MAX_STEP_RAD {
            step = step.map(|x| x * MAX_STEP_RAD / largest);
        }
        for i in 0..n {
            q[i] += step[i];
        }
    }
    None
}

/// The fixed seeds that sample the self-motion: `count` points of the Halton sequence (bases
/// 2, 3, 5, 7, 11, 13, 17, one per joint) over each joint's range, the range clipped to
/// [−π, π]. Deterministic, the same for every problem (no random state), and spread over the
/// joint space so that different seeds converge to different points of the self-motion.
pub fn self_motion_seeds(arm: &PlanarArm, count: usize) -> Vec<Joints> {
    const BASES: [u32; 7] = [2, 3, 5, 7, 11, 13, 17];
    let halton = |mut i: u32, b: u32| -> Real {
        let (mut f, mut r) = (1.0, 0.0);
        while i > 0 {
            f /= b as Real;
            r += f * (i % b) as Real;
            i /= b;
        }
        r
    };
    (1..=count as u32)
        .map(|i| {
            Joints::from_fn(arm.n_joints(), |k| {
                let [lo, hi] = arm.limits[k];
                let (lo, hi) = (lo.max(-PI), hi.min(PI));
                lo + (hi - lo) * halton(i, BASES[k % BASES.len()])
            })
        })
        .collect()
}
