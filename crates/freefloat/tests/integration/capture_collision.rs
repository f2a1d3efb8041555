//! Exact whole-arm distances against hand formulas, and the displacement bound behind the
//! conservative motion test.
#![allow(clippy::unwrap_used)]

use crate::capture_support;

use crate::capture_support::capsule_disc;
use freefloat::geometry::Obstacle;
use freefloat::layers::{ArmObstacles, PlanarArm};
use freefloat::math::{Point2, Real};
use freefloat::model::{Robot, RobotSpec};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

fn paper() -> Robot {
    let spec: RobotSpec = serde_json::from_value(capture_support::paper_robot()).unwrap();
    Robot::from_spec(&spec).unwrap()
}

#[test]
fn link_distances_match_capsule_disc_by_hand_and_base_frame_obstacles_move_with_the_base() {
    let arm = PlanarArm::from_robot(&paper()).unwrap();
    let disc = (Point2::new(1.2, 0.4), 0.1);
    // Same disc once in the inertial frame and once in the base frame at the base-frame point
    // that the pose below maps onto it.
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..200 {
        let base = Point2::new(rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2));
        let theta: Real = rng.random_range(-0.5..0.5);
        let q = [
            rng.random_range(-PI..PI),
            rng.random_range(-PI..PI),
            rng.random_range(-PI..PI),
        ];
        let pose = arm.pose(base, theta, &q);
        let (s, c) = theta.sin_cos();
        let rel = disc.0 - base;
        let local = Point2::new(c * rel.x + s * rel.y, -s * rel.x + c * rel.y);
        let obstacles = ArmObstacles::new(
            vec![Obstacle::Circle {
                center: disc.0,
                radius: disc.1,
            }],
            vec![Obstacle::Circle {
                center: local,
                radius: disc.1,
            }],
        )
        .unwrap();
        let mut d = Vec::new();
        obstacles.body_distances(&arm, &pose, &mut d);
        // Row stride: the two obstacles, then the self-collision columns.
        let cols = obstacles.columns(&arm);
        // Links: capsules of radius 3 cm from joint k to joint k + 1 (the EE for link 3).
        let pts = [pose.joints[0], pose.joints[1], pose.joints[2], pose.ee];
        for k in 0..3 {
            let hand = capsule_disc(
                [pts[k].x, pts[k].y],
                [pts[k + 1].x, pts[k + 1].y],
                0.03,
                [disc.0.x, disc.0.y],
                disc.1,
            );
            for j in 0..2 {
                assert!(
                    (d[(k + 1) * cols + j] - hand).abs() < 1e-9,
                    "link {k} obstacle {j}: {} vs {hand}",
                    d[(k + 1) * cols + j]
                );
            }
        }
        // Base: the 1 m box; distance from the disc centre (in base axes) to the box minus r.
        let ex = (local.x.abs() - 0.5).max(0.0);
        let ey = (local.y.abs() - 0.5).max(0.0);
        let hand = ((ex * ex + ey * ey).sqrt() - disc.1).max(0.0);
        assert!((d[0] - hand).abs() < 1e-9 && (d[1] - hand).abs() < 1e-9);
    }
}

#[test]
fn no_body_point_moves_farther_than_the_motion_bound() {
    let arm = PlanarArm::from_robot(&paper()).unwrap();
    let g = arm.motion_gains();
    let com = Point2::new(0.1, -0.05);
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    // Points carried by each body: the capsule ends pushed out by the radius in 8 directions,
    // and the base box corners.
    let body_points = |pose: &freefloat::layers::ArmPose| -> Vec<Point2> {
        let mut out = Vec::new();
        let (s, c) = pose.theta0.sin_cos();
        for (u, v) in [(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)] {
            out.push(Point2::new(
                pose.base.x + c * u - s * v,
                pose.base.y + s * u + c * v,
            ));
        }
        let pts = [pose.joints[0], pose.joints[1], pose.joints[2], pose.ee];
        for k in 0..3 {
            for e in [pts[k], pts[k + 1]] {
                for i in 0..8 {
                    let a = i as Real * PI / 4.0;
                    out.push(Point2::new(e.x + 0.03 * a.cos(), e.y + 0.03 * a.sin()));
                }
            }
        }
        out
    };
    for _ in 0..300 {
        let qa = [
            rng.random_range(-PI..PI),
            rng.random_range(-PI..PI),
            rng.random_range(-PI..PI),
        ];
        let dq: [Real; 3] = [
            rng.random_range(-0.3..0.3),
            rng.random_range(-0.3..0.3),
            rng.random_range(-0.3..0.3),
        ];
        let (ta, dt): (Real, Real) = (rng.random_range(-1.0..1.0), rng.random_range(-0.2..0.2));
        let bound: Real = (0..3).map(|i| g[i] * dq[i].abs()).sum::<Real>() + g[3] * dt.abs();
        let start = body_points(&arm.pose_com(&com, ta, &qa));
        for step in 1..=50 {
            let u = step as Real / 50.0;
            let q = [qa[0] + u * dq[0], qa[1] + u * dq[1], qa[2] + u * dq[2]];
            let now = body_points(&arm.pose_com(&com, ta + u * dt, &q));
            for (a, b) in start.iter().zip(&now) {
                assert!(
                    (b - a).norm() <= bound + 1e-12,
                    "moved {} > bound {bound}",
                    (b - a).norm()
                );
            }
        }
    }
}
