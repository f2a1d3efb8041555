//! The zero-momentum maps of a planar arm in closed form: the base attitude rate and the
//! generalized Jacobian `J*` as functions of the joint angles, without the rigid-body model.
//!
//! The kinematic layer asks for the attitude rate of every IK configuration it predicts an
//! attitude for (a Simpson integral of it along a joint motion) and for `J*` of every candidate
//! it tests for singularity; through the model each is forward kinematics, CRBA and a Cholesky
//! solve of `H_b` (a 3 × 3 block of a (3 + n)² matrix). For a planar arm both reduce to sums over
//! the bodies of the pose [`PlanarArm::pose`] already computes.
//!
//! **Attitude rate.** With zero linear momentum the system centre of mass `c` is fixed, so the
//! base velocity drops out of the angular momentum about `c`:
//! `L = Σ_k I_k ω_k + m_k (p_k − c) × u_k`, where body k (base k = 0, link k on joint k) has
//! mass `m_k`, z-inertia `I_k` about its centre of mass `p_k`, angular rate
//! `ω_k = θ̇0 + Σ_{i≤k} s_i q̇_i`, and `u_k = θ̇0 J (p_k − x0) + Σ_{i≤k} s_i q̇_i J (p_k − P_i)` is
//! its velocity with the base frame origin `x0` held (`J` the quarter turn, `P_i` joint i). The
//! base velocity term is `(Σ m_k (p_k − c)) × v0 = 0`. With `a × J b = a · b`,
//! `L = A_0 θ̇0 + Σ_i A_i q̇_i`, `A_0 = Σ_k I_k + m_k (p_k − c)·(p_k − x0)` (the system's inertia
//! about `x0` seen from `c`), `A_i = s_i Σ_{k≥i} I_k + m_k (p_k − c)·(p_k − P_i)`; `L = 0` gives
//! `θ̇0 = r · q̇`, `r_i = −A_i / A_0`. It depends on q only (rigid rotation of the pose).
//!
//! **Generalized Jacobian.** With `c` fixed the end effector is
//! `c + R(θ0) v_0 + Σ_k R(α_k) v_k` (the virtual manipulator, [`PlanarArm::virt`]), so
//! `ẋ = Σ_k α̇_k J R(α_k) v_k` with `α̇_0 = θ̇0 = r · q̇` and `α̇_k = θ̇0 + Σ_{i≤k} s_i q̇_i`:
//! column i of the position rows is `r_i Σ_{k≥0} W_k + s_i Σ_{k≥i} W_k`, `W_k = J R(α_k) v_k`,
//! and of the turn rate `r_i + s_i`.
//!
//! Both agree with the model's `base_reaction_map` and `generalized_jacobian` to rounding
//! (tests/integration/capture_momentum_maps.rs, on every shipped arm and an arm with offset
//! centres of mass and a −z joint).

use super::joint_vec::{ArmVec, Joints};
use super::planar_arm::PlanarArm;
use crate::math::{Real, Vector2};
use crate::model::Robot;

/// The constants of the closed-form momentum maps of one arm (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarMomentum {
    /// z-inertia of each body about its own centre of mass (base first), kg m².
    izz: ArmVec<Real>,
}

/// The bodies of one configuration with the base frame at the origin: each body's rotation as
/// (sin, cos) of its absolute angle, its centre of mass and (links) its joint, m.
struct Bodies {
    rotation: ArmVec<(Real, Real)>,
    com: ArmVec<Vector2>,
    joint: ArmVec<Vector2>,
}

fn rotate((s, c): (Real, Real), v: &Vector2) -> Vector2 {
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// `J v`, `J` the quarter turn.
fn perp(v: &Vector2) -> Vector2 {
    Vector2::new(-v.y, v.x)
}

impl Bodies {
    /// One sin/cos per body: body k's angle is `θ0 + c_k + Σ_{i≤k} s_i q_i`
    /// ([`PlanarArm::body_angles`]).
    fn new(arm: &PlanarArm, theta0: Real, q: &[Real]) -> Bodies {
        let n = arm.n_joints();
        let mut rotation = ArmVec::filled(n + 1, (0.0, 1.0));
        let mut com = ArmVec::filled(n + 1, Vector2::zeros());
        let mut joint = ArmVec::filled(n + 1, Vector2::zeros());
        rotation[0] = theta0.sin_cos();
        com[0] = rotate(rotation[0], &arm.com[0]);
        let mut p = rotate(rotation[0], &arm.mount);
        let alpha = arm.body_angles(theta0, q);
        for k in 1..=n {
            rotation[k] = alpha[k - 1].sin_cos();
            joint[k] = p;
            com[k] = p + rotate(rotation[k], &arm.com[k]);
            p += rotate(rotation[k], &arm.r[k - 1]);
        }
        Bodies {
            rotation,
            com,
            joint,
        }
    }
}

impl PlanarMomentum {
    /// The constants of `robot`, whose closed form is `arm` (body frames rotate about z only,
    /// checked when the robot is built, so a body's z-inertia is its tensor's zz entry).
    pub fn new(robot: &Robot, arm: &PlanarArm) -> PlanarMomentum {
        let n = arm.n_joints();
        PlanarMomentum {
            izz: ArmVec::from_fn(n + 1, |k| robot.bodies[k].inertia[(2, 2)]),
        }
    }

    /// The attitude row `r(q)` of the zero-momentum base reaction, `θ̇0 = r · q̇` (rad/rad).
    pub fn attitude_rate(&self, arm: &PlanarArm, q: &[Real]) -> Joints {
        // Any base pose gives the same row; θ0 = 0.
        self.attitude_rate_of(arm, &Bodies::new(arm, 0.0, q))
    }

    fn attitude_rate_of(&self, arm: &PlanarArm, b: &Bodies) -> Joints {
        let n = arm.n_joints();
        let c: Vector2 = (0..=n).map(|k| arm.mass[k] * b.com[k]).sum::<Vector2>() / arm.total_mass;
        // term(k, o) = I_k + m_k (p_k − c)·(p_k − o): body k's share of the inertia about o.
        let term = |k: usize, o: &Vector2| -> Real {
            self.izz[k] + arm.mass[k] * (b.com[k] - c).dot(&(b.com[k] - o))
        };
        // The base frame's origin is at 0.
        let a0: Real = (0..=n).map(|k| term(k, &Vector2::zeros())).sum();
        Joints::from_fn(n, |i| {
            let ai: Real = (i + 1..=n).map(|k| term(k, &b.joint[i + 1])).sum();
            -arm.sign[i] * ai / a0
        })
    }

    /// The generalized Jacobian of the planar end-effector twist at base attitude θ0 and joints
    /// q: rows ẋ, ẏ (m/rad, inertial) and the turn rate φ̇ (rad/rad) per joint rate, zero
    /// momentum.
    pub fn twist_jacobian(&self, arm: &PlanarArm, theta0: Real, q: &[Real]) -> [Joints; 3] {
        let n = arm.n_joints();
        let b = Bodies::new(arm, theta0, q);
        let r = self.attitude_rate_of(arm, &b);
        let w = ArmVec::from_fn(n + 1, |k| perp(&rotate(b.rotation[k], &arm.virt[k])));
        // tail[i] = Σ_{k>i} W_k (the links from joint i + 1 outwards), tail[0] over every link.
        let mut tail = ArmVec::filled(n + 1, Vector2::zeros());
        for k in (0..n).rev() {
            tail[k] = tail[k + 1] + w[k + 1];
        }
        let all = w[0] + tail[0];
        let col = |i: usize| r[i] * all + arm.sign[i] * tail[i];
        [
            Joints::from_fn(n, |i| col(i).x),
            Joints::from_fn(n, |i| col(i).y),
            Joints::from_fn(n, |i| r[i] + arm.sign[i]),
        ]
    }

    /// Manipulability `sqrt(det(J* J*ᵀ))` (m²) of the position rows of
    /// [`PlanarMomentum::twist_jacobian`] (independent of θ0).
    pub fn manipulability(&self, arm: &PlanarArm, q: &[Real]) -> Real {
        let [jx, jy, _] = self.twist_jacobian(arm, 0.0, q);
        let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
        for k in 0..arm.n_joints() {
            a += jx[k] * jx[k];
            b += jx[k] * jy[k];
            c += jy[k] * jy[k];
        }
        (a * c - b * b).max(0.0).sqrt()
    }
}
