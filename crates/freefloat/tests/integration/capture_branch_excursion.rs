//! The 2-joint arm's elbow-branch switch (layers/branch_excursion.rs): the chart against the
//! closed-form IK, and a problem whose grasp is reachable only on the branch the start is not
//! on, planned `exact` through an excursion, its executed arm checked clear with the test's own
//! geometry.
#![allow(clippy::unwrap_used)]

use crate::capture_support::{self, capsule_disc};

use freefloat::capture::{plan_capture, read_capture, CaptureStatus};
use freefloat::layers::branch_excursion::{chart_of, joints_of, Excursion};
use freefloat::layers::planar_arm::wrap;
use freefloat::layers::PlanarArm;
use freefloat::math::{Point2, Real, Vector2};
use freefloat::model::{Robot, RobotSpec};
use serde_json::json;

/// robots/planar_2link.toml: two 0.75 m links of 12 kg on the paper robot's base, 40 N m.
fn two_link_json() -> serde_json::Value {
    let mut robot = capture_support::planar_robot(2, 0.75);
    for row in robot["dh"]["rows"].as_array_mut().unwrap() {
        row["torque_limit"] = json!(40.0);
    }
    robot
}

fn two_link() -> PlanarArm {
    let spec: RobotSpec = serde_json::from_value(two_link_json()).unwrap();
    PlanarArm::from_robot(&Robot::from_spec(&spec).unwrap()).unwrap()
}

fn rot(a: Real, v: Vector2) -> Vector2 {
    let (s, c) = a.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

#[test]
fn the_chart_is_the_closed_form_ik_and_an_excursion_passes_the_stretch() {
    let arm = two_link();
    let (l1, l2) = (arm.virt[1].norm(), arm.virt[2].norm());
    let (theta0, com) = (0.4, Point2::new(1.0, -2.0));
    for &(q1, q2) in &[(0.3, 1.2), (-2.0, -0.4), (1.0, 2.9), (0.0, -3.0)] {
        let q = [q1, q2];
        let (psi, gamma) = chart_of(&arm, &q);
        let back = joints_of(&arm, psi, gamma);
        assert!(
            (back[0] - q1).abs() < 1e-12 && (back[1] - q2).abs() < 1e-12,
            "{back:?}"
        );
        // The end effector is the shoulder's virtual point + r(γ) along θ0 + ψ, r(γ) the span
        // of two virtual links at angle γ (law of cosines).
        let pose = arm.pose_com(&com, theta0, &q);
        let r = (l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * gamma.cos()).sqrt();
        let shoulder = com + rot(theta0, arm.virt[0]);
        let ee = shoulder + rot(theta0 + psi, Vector2::new(r, 0.0));
        assert!((pose.ee - ee).norm() < 1e-12);
        // The branch is the sign of γ; the closed-form IK of that point on it gives q back.
        assert_eq!(arm.branch_of(&q), gamma.signum());
        let ik = arm.ik(&pose.ee, 0.0, gamma.signum(), theta0, &com).unwrap();
        assert!(
            (0..2).all(|k| wrap(ik[k] - q[k]).abs() < 1e-9),
            "{ik:?} vs {q:?}"
        );
    }
    // From a point on one branch to the same point on the other: the span reaches L1 + L2
    // half way (γ = 0), and the motion ends at the other configuration.
    let p = com + Vector2::new(1.1, 0.4);
    let qa = arm.ik(&p, 0.0, 1.0, 0.0, &com).unwrap();
    let qb = arm.ik(&p, 0.0, -1.0, 0.0, &com).unwrap();
    assert!(Excursion::between(&arm, &qa, &qa).is_none());
    let e = Excursion::between(&arm, &qa, &qb).unwrap();
    assert!(chart_of(&arm, &e.at(&arm, 0.5)).1.abs() < 1e-12);
    let end = e.at(&arm, 1.0);
    assert!((0..2).all(|k| wrap(end[k] - qb[k]).abs() < 1e-12));
}

/// Distance (m) from the base's 1 m square (centre `c`, attitude θ) to a disc, by hand.
fn square_disc(c: Point2, theta: Real, centre: Point2, radius: Real) -> Real {
    let d = rot(-theta, centre - c);
    let outside = Vector2::new((d.x.abs() - 0.5).max(0.0), (d.y.abs() - 0.5).max(0.0));
    outside.norm() - radius
}

#[test]
fn a_grasp_only_on_the_other_branch_plans_exact_through_an_excursion() {
    // The start's elbow is below the line shoulder → end effector (q2 > 0); at the grasp a disc
    // sits where that elbow would be, so only the other branch reaches it.
    let (disc, radius) = ([1.05, -0.5], 0.14);
    let spec = json!({
        "robot": two_link_json(),
        "obstacles": [{"kind": "circle", "center": disc, "radius": radius}],
        "start": {"base_xy_m": [0.0, 0.0], "base_theta_rad": 0.0, "joints_rad": [0.3, 1.0]},
        "grasp": {"point_m": [1.6, 0.0], "tolerance_m": 0.001},
        "planner": {"seed": 0}
    });
    let (problem, options) = read_capture(&spec.to_string()).unwrap();
    // Only the other branch: on the start's, the links at the grasp come within d_safe of the
    // disc at every base attitude the motion could plausibly leave (±0.3 rad).
    let arm = two_link();
    let com = Point2::origin() + arm.com_offset(0.0, &[0.3, 1.0]);
    for i in -6..=6 {
        let theta = 0.05 * i as Real;
        let q = arm
            .ik(&Point2::new(1.6, 0.0), 0.0, 1.0, theta, &com)
            .unwrap();
        let pose = arm.pose_com(&com, theta, &q);
        let (a, b, e) = (pose.joints[0], pose.joints[1], pose.ee);
        let d = capsule_disc([a.x, a.y], [b.x, b.y], 0.03, disc, radius).min(capsule_disc(
            [b.x, b.y],
            [e.x, e.y],
            0.03,
            disc,
            radius,
        ));
        assert!(
            d < 0.05,
            "the start's branch clears the disc at θ0 = {theta}: {d} m"
        );
    }
    let plan = plan_capture(&problem, &options).unwrap();
    assert_eq!(plan.status, CaptureStatus::Exact, "{}", plan.message);
    let s = &plan.summary;
    // The first attempt's tree keeps the start's branch and cannot reach the grasp.
    assert!(s.attempts >= 2, "{s:?}");
    assert!(
        s.goal_error_m <= 1e-3 && s.sim_goal_error_m <= 1e-3,
        "{s:?}"
    );
    let q = &plan.trajectory.q;
    let rows: Vec<&[Real]> = q.chunks_exact(5).collect();
    // It switched: the elbow angle changes sign, through the stretched arm.
    let (first, last) = (rows[0][4], rows[rows.len() - 1][4]);
    assert!(first > 0.0 && last < 0.0, "q2 from {first} to {last}");
    let stretched = rows
        .iter()
        .map(|r| r[4].abs())
        .fold(Real::INFINITY, Real::min);
    assert!(stretched < 0.05, "closest to the stretch: q2 = {stretched}");
    // Every body at every sample at least d_safe = 0.05 m from the disc, by the test's own
    // forward kinematics: link k is the capsule of radius 3 cm on its 0.75 m axis.
    let mut closest = Real::INFINITY;
    for r in &rows {
        let (base, theta) = (Point2::new(r[0], r[1]), r[2]);
        let shoulder = base + rot(theta, Vector2::new(0.5, 0.0));
        let elbow = shoulder + rot(theta + r[3], Vector2::new(0.75, 0.0));
        let ee = elbow + rot(theta + r[3] + r[4], Vector2::new(0.75, 0.0));
        let c = Point2::new(disc[0], disc[1]);
        for (a, b) in [(shoulder, elbow), (elbow, ee)] {
            closest = closest.min(capsule_disc([a.x, a.y], [b.x, b.y], 0.03, disc, radius));
        }
        closest = closest.min(square_disc(base, theta, c, radius));
    }
    assert!(closest >= 0.05, "closest approach {closest} m");
}
