//! The 2-joint arm's elbow-branch switch: an excursion through the stretched arm.
//!
//! A 2-joint arm has no free orientation: at a point its configurations are the two elbow
//! branches, which meet only with the arm stretched (γ = 0, the end effector on the outer
//! boundary of the workspace) or folded. In the chart `(ψ, γ)` — ψ the direction from the
//! shoulder's virtual point to the end effector in the base frame, γ the signed angle from
//! virtual link 1 to virtual link 2 ([`super::PlanarArm::virt`]) — the end effector is at the
//! shoulder + `r(γ) (cos(θ0 + ψ), sin(θ0 + ψ))` with `r(γ) = |L1 + L2 e^{iγ}|`, and both
//! coordinates are smooth functions of the joints through γ = 0. A branch switch is therefore a
//! motion in this chart, not a Cartesian segment: from a configuration at point `p` on one branch
//! to the configuration at the same `p` on the other, ψ and γ linear in the motion's parameter,
//! γ through 0 (the end effector runs out to the boundary and back, docs/decisions.md,
//! "The 2-joint branch switch"). The chart is taken relative to the base, so the joint path of an
//! excursion depends on its two end configurations only; the base attitude it produces moves the
//! shoulder, and the end configuration is solved at the attitude the base has when the excursion
//! ends (predicted by the checker, integrated by tracking).
//!
//! Only for arms of exactly 2 joints ([`has_excursion`]); the 3-joint arm switches in its elbow
//! chart along a segment ([`super::elbow_chart`]).

use super::joint_vec::Joints;
use super::kinematic::{Candidate, KinematicLayer};
use super::planar_arm::{wrap, PlanarArm};
use crate::math::Real;

/// True when the arm switches branch by an excursion (2 joints, closed-form IK).
pub fn has_excursion(arm: &PlanarArm) -> bool {
    arm.n_joints() == 2 && arm.has_analytic_ik()
}

fn angle(v: &crate::math::Vector2) -> Real {
    v.y.atan2(v.x)
}

/// The angle (rad) from virtual link 1 to the span of the first two virtual links for elbow
/// angle γ: `atan2(L2 sin γ, L1 + L2 cos γ)`.
fn span_offset(arm: &PlanarArm, gamma: Real) -> Real {
    let (l1, l2) = (arm.virt[1].norm(), arm.virt[2].norm());
    (l2 * gamma.sin()).atan2(l1 + l2 * gamma.cos())
}

/// The chart coordinates `(ψ, γ)` (rad) of 2-joint angles q: ψ the base-frame direction of the
/// span of the two virtual links, γ the elbow angle in (−π, π] (its sign is the branch).
pub fn chart_of(arm: &PlanarArm, q: &[Real]) -> (Real, Real) {
    let alpha = arm.body_angles(0.0, q);
    let psi1 = alpha[0] + angle(&arm.virt[1]);
    let gamma = wrap(alpha[1] + angle(&arm.virt[2]) - psi1);
    (wrap(psi1 + span_offset(arm, gamma)), gamma)
}

/// The joint angles (wrapped into (−π, π]) of chart coordinates `(ψ, γ)` (rad).
pub fn joints_of(arm: &PlanarArm, psi: Real, gamma: Real) -> Joints {
    let psi1 = psi - span_offset(arm, gamma);
    let alpha = [
        psi1 - angle(&arm.virt[1]),
        psi1 + gamma - angle(&arm.virt[2]),
    ];
    arm.joints_from_angles(0.0, &alpha)
}

/// Largest change (rad) of ψ or γ between consecutive configurations of an excursion.
pub const MAX_CHART_STEP: Real = super::arm_checker::MAX_ELBOW_STEP;

/// The chart motion between two configurations on different branches: `(ψ, γ)` linear from
/// `a`'s to `b`'s, ψ the short way round, γ through 0 (the stretched arm).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Excursion {
    psi: Real,
    gamma: Real,
    dpsi: Real,
    dgamma: Real,
}

impl Excursion {
    /// The excursion from joints `qa` to joints `qb`; `None` unless the arm has excursions and
    /// the two are on different branches (γ of opposite signs).
    pub fn between(arm: &PlanarArm, qa: &[Real], qb: &[Real]) -> Option<Excursion> {
        if !has_excursion(arm) {
            return None;
        }
        let (pa, ga) = chart_of(arm, qa);
        let (pb, gb) = chart_of(arm, qb);
        (ga * gb < 0.0).then(|| Excursion {
            psi: pa,
            gamma: ga,
            dpsi: wrap(pb - pa),
            dgamma: gb - ga,
        })
    }

    /// The joint angles at parameter `u` ∈ [0, 1] (wrapped; the caller picks representatives).
    pub fn at(&self, arm: &PlanarArm, u: Real) -> Joints {
        joints_of(arm, self.psi + u * self.dpsi, self.gamma + u * self.dgamma)
    }

    /// Pieces so that ψ and γ move at most [`MAX_CHART_STEP`] between two configurations.
    pub fn pieces(&self) -> usize {
        ((self.dgamma.abs().max(self.dpsi.abs()) / MAX_CHART_STEP).ceil() as usize).max(1)
    }

    /// The length (m) the excursion counts for on the path parameter of tracking and the time
    /// law: `L2 |Δγ| + (L1 + L2) |Δψ|`, a bound of the end effector's path length in the base
    /// frame (its speed there is at most `L2 |γ̇| + r |ψ̇|`, `r ≤ L1 + L2`). Its true path length
    /// cannot serve: the end effector stops at the stretch while the joints keep moving.
    pub fn length(&self, arm: &PlanarArm) -> Real {
        let (l1, l2) = (arm.virt[1].norm(), arm.virt[2].norm());
        l2 * self.dgamma.abs() + (l1 + l2) * self.dpsi.abs()
    }
}

/// The configurations of the excursion from `ca` to `cb` (same end-effector point, different
/// branches): [`Excursion::pieces`] + 1 of them, the base attitude linear from `ca`'s to `cb`'s,
/// each representative nearest the previous configuration's; `None` when a configuration leaves
/// the joint limits or a joint would jump more than `max_joint_step` (rad) between two. The
/// first is `ca` and the last `cb`.
pub fn configurations(
    layer: &KinematicLayer,
    ca: &Candidate,
    cb: &Candidate,
    max_joint_step: Real,
) -> Option<Vec<Candidate>> {
    let arm = &layer.arm;
    let e = Excursion::between(arm, &ca.q, &cb.q)?;
    let pieces = e.pieces();
    let (ta, tb) = (ca.pose.theta0, cb.pose.theta0);
    let n = arm.n_joints();
    let mut out = Vec::with_capacity(pieces + 1);
    out.push(*ca);
    for i in 1..=pieces {
        let u = i as Real / pieces as Real;
        let prev = out[out.len() - 1].q;
        let q = arm.within_limits(&e.at(arm, u), &prev)?;
        if (0..n).any(|k| (q[k] - prev[k]).abs() > max_joint_step) {
            return None;
        }
        if i == pieces {
            // The chart's end is `cb` itself (up to rounding): keep its representatives.
            if (0..n).any(|k| (q[k] - cb.q[k]).abs() > 1e-9) {
                return None;
            }
            out.push(*cb);
        } else {
            let pose = arm.pose_com(&layer.com, ta + u * (tb - ta), &q);
            out.push(Candidate {
                q,
                phi: pose.phi,
                branch: arm.branch_of(&q),
                pose,
            });
        }
    }
    Some(out)
}
