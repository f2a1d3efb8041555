//! The elbow chart of the 3-joint arm: configurations named by the signed angle γ between the
//! first two virtual links and the side of the wrist, instead of by the end-effector orientation
//! φ and the elbow branch. It is the chart in which the arm changes elbow branch smoothly.
//!
//! At a fixed end-effector point the closed-form IK ([`PlanarArm::ik`]) gives, for each φ, one
//! configuration per branch; both branches meet where the first two virtual links are stretched
//! (γ = 0), and the (φ, branch) chart is singular there (q moves like √ of the distance to the
//! stretch). In (γ, side) the same configurations are a smooth function of the point: fixing γ
//! fixes the span `ρ(γ) = |L1 + L2 e^{iγ}|` of the first two virtual links, so the wrist lies on
//! the circle of radius ρ about the shoulder's virtual point and on the circle of radius L3 about
//! the end effector; `side` picks one of the two intersections. Interpolating γ linearly from a
//! configuration on one branch to one on the other therefore passes the stretch with continuous
//! joint rates, which is how a path switches branch (docs/decisions.md, "Elbow-branch switch").
//!
//! Only for arms of exactly 3 joints (the orientation free, the closed form available).

use super::joint_vec::Joints;
use super::planar_arm::{wrap, PlanarArm};
use crate::math::{Point2, Real, Vector2};

fn rot(a: Real, v: &Vector2) -> Vector2 {
    let (s, c) = a.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

fn angle(v: &Vector2) -> Real {
    v.y.atan2(v.x)
}

/// True when the arm has the elbow chart (3 joints, closed-form IK).
pub fn has_elbow_chart(arm: &PlanarArm) -> bool {
    arm.n_joints() == 3 && arm.has_analytic_ik()
}

/// The elbow coordinates `(γ, side)` of joints `q` (rad, side ±1): γ the angle from virtual link
/// 1 to virtual link 2 in (−π, π] (its sign is [`PlanarArm::branch_of`]), side the sign of the
/// turn from the shoulder→end-effector span to the shoulder→wrist span. Independent of θ0.
/// `None` for arms without the chart.
pub fn elbow_of(arm: &PlanarArm, q: &[Real]) -> Option<(Real, Real)> {
    if !has_elbow_chart(arm) {
        return None;
    }
    let alpha = arm.body_angles(0.0, q);
    let v = &arm.virt;
    let psi: [Real; 3] = std::array::from_fn(|k| alpha[k] + angle(&v[k + 1]));
    let gamma = wrap(psi[1] - psi[0]);
    let w = rot(psi[0], &Vector2::new(v[1].norm(), 0.0)) + rot(psi[1], &Vector2::new(v[2].norm(), 0.0));
    let d = w + rot(psi[2], &Vector2::new(v[3].norm(), 0.0));
    let cross = d.x * w.y - d.y * w.x;
    Some((gamma, if cross >= 0.0 { 1.0 } else { -1.0 }))
}

/// Joint angles (wrapped into (−π, π]) putting the end effector at `p` (m) with elbow angle γ
/// (rad) and wrist `side` (±1), base attitude θ0 (rad), system centre of mass at `com` (m);
/// `None` out of reach or for arms without the chart. The base position follows from q.
pub fn ik_elbow(
    arm: &PlanarArm,
    p: &Point2,
    gamma: Real,
    side: Real,
    theta0: Real,
    com: &Point2,
) -> Option<Joints> {
    if !has_elbow_chart(arm) {
        return None;
    }
    let v = &arm.virt;
    let (l1, l2, l3) = (v[1].norm(), v[2].norm(), v[3].norm());
    // The end effector relative to the shoulder's virtual point.
    let d = (p - com) - rot(theta0, &v[0]);
    let dn = d.norm();
    let rho2 = l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * gamma.cos();
    let rho = rho2.max(0.0).sqrt();
    if dn <= 0.0 || rho <= 0.0 {
        return None;
    }
    let cb = (dn * dn + rho2 - l3 * l3) / (2.0 * dn * rho);
    if !(-1.0..=1.0).contains(&cb) {
        return None;
    }
    let aw = angle(&d) + side.signum() * cb.acos();
    let w = rho * Vector2::new(aw.cos(), aw.sin());
    let psi1 = aw - (l2 * gamma.sin()).atan2(l1 + l2 * gamma.cos());
    let psi2 = psi1 + gamma;
    let psi3 = angle(&(d - w));
    let alpha = [
        psi1 - angle(&v[1]),
        psi2 - angle(&v[2]),
        psi3 - angle(&v[3]),
    ];
    Some(arm.joints_from_angles(theta0, &alpha))
}
