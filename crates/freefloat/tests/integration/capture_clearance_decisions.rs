//! The closed-form distances of the whole-arm clearance test (geometry/rounded_distance.rs)
//! against hand formulas, and `ArmObstacles::all_clear` (closed form where clear-cut, parry
//! near the threshold) against the minimum of parry's exact distances (`body_distances`) on
//! random arms among random obstacles of every kind, in both frames, with thresholds (≥ 0)
//! 5e-7 m, 3e-6 m and 1 cm either side of that minimum.
#![allow(clippy::unwrap_used)]

use crate::capture_support::{self, capsule_disc};
use freefloat::geometry::{Obstacle, RoundedConvex};
use freefloat::layers::{ArmObstacles, PlanarArm};
use freefloat::math::{Point2, Real, Vector2};
use freefloat::model::{Robot, RobotSpec};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

fn robot(v: serde_json::Value) -> Robot {
    let spec: RobotSpec = serde_json::from_value(v).unwrap();
    Robot::from_spec(&spec).unwrap()
}

/// Distance (m) between segments `a b` and `c d` by hand: 0 when they cross, else the
/// smallest of the four endpoint-to-segment distances.
fn segment_segment(a: Point2, b: Point2, c: Point2, d: Point2) -> Real {
    let cross = |o: Point2, p: Point2, q: Point2| (p - o).perp(&(q - o));
    let crosses = cross(a, b, c) * cross(a, b, d) < 0.0 && cross(c, d, a) * cross(c, d, b) < 0.0;
    if crosses {
        return 0.0;
    }
    let ps = |p: Point2, s: Point2, e: Point2| {
        let t = ((p - s).dot(&(e - s)) / (e - s).norm_squared()).clamp(0.0, 1.0);
        (p - (s + (e - s) * t)).norm()
    };
    ps(a, c, d)
        .min(ps(b, c, d))
        .min(ps(c, a, b))
        .min(ps(d, a, b))
}

#[test]
fn rounded_convex_distances_match_hand_formulas() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut p = || Point2::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
    let (mut apart, mut overlapping) = (0, 0);
    for _ in 0..2000 {
        let (a, b, c, d) = (p(), p(), p(), p());
        // Capsule against disc.
        let got = RoundedConvex::capsule(a, b, 0.03).distance(&RoundedConvex::disc(c, 0.1));
        let hand = capsule_disc([a.x, a.y], [b.x, b.y], 0.03, [c.x, c.y], 0.1);
        let core = hand + 0.13;
        match got {
            Some(g) => assert!((g - hand).abs() < 1e-12, "capsule-disc {g} vs {hand}"),
            None => assert!(
                core.abs() < 1e-12,
                "capsule-disc overlap reported at core distance {core}"
            ),
        }
        // Capsule against capsule.
        let hand = segment_segment(a, b, c, d);
        match RoundedConvex::capsule(a, b, 0.02).distance(&RoundedConvex::capsule(c, d, 0.05)) {
            Some(g) => {
                apart += 1;
                assert!(
                    (g - (hand - 0.07)).abs() < 1e-12,
                    "capsule-capsule {g} vs {}",
                    hand - 0.07
                );
            }
            None => {
                overlapping += 1;
                assert!(hand < 1e-12, "segments {hand} apart reported overlapping");
            }
        }
        // Segment against the unit box [0, 0.5]²: inside or crossing is an overlap, outside the
        // distance to the nearest of its four edges.
        let corners = [
            Point2::new(0.0, 0.0),
            Point2::new(0.5, 0.0),
            Point2::new(0.5, 0.5),
            Point2::new(0.0, 0.5),
        ];
        let square = RoundedConvex::from_array(corners, 0.0);
        let inside = |q: Point2| (0.0..=0.5).contains(&q.x) && (0.0..=0.5).contains(&q.y);
        let edge = (0..4)
            .map(|i| segment_segment(a, b, corners[i], corners[(i + 1) % 4]))
            .fold(Real::INFINITY, Real::min);
        match RoundedConvex::capsule(a, b, 0.0).distance(&square) {
            Some(g) => assert!(
                !inside(a) && !inside(b) && (g - edge).abs() < 1e-12,
                "segment-box {g} vs {edge}"
            ),
            None => assert!(
                inside(a) || inside(b) || edge < 1e-12,
                "segment {edge} from the box reported overlapping"
            ),
        }
    }
    assert!(
        apart > 100 && overlapping > 100,
        "both cases drawn: {apart} apart, {overlapping} overlapping"
    );
}

fn random_obstacle(rng: &mut ChaCha8Rng) -> Obstacle {
    let c = Point2::new(rng.random_range(0.4..2.0), rng.random_range(-1.2..1.2));
    match rng.random_range(0..4) {
        0 => Obstacle::Circle {
            center: c,
            radius: rng.random_range(0.03..0.3),
        },
        1 => {
            let h = Vector2::new(rng.random_range(0.03..0.3), rng.random_range(0.03..0.3));
            Obstacle::Rect {
                min: c - h,
                max: c + h,
            }
        }
        2 => Obstacle::RotatedRect {
            center: c,
            half_extents: Vector2::new(rng.random_range(0.03..0.3), rng.random_range(0.03..0.3)),
            angle: rng.random_range(-PI..PI),
        },
        _ => {
            let n = rng.random_range(3..7);
            let r = rng.random_range(0.05..0.3);
            let start = rng.random_range(0.0..1.0);
            let vertices = (0..n)
                .map(|i| {
                    let a = (i as Real + start) * 2.0 * PI / n as Real;
                    c + Vector2::new(r * a.cos(), r * a.sin())
                })
                .collect();
            Obstacle::Polygon { vertices }
        }
    }
}

#[test]
fn all_clear_decides_as_the_exact_distances_do() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let arms = [
        capture_support::paper_robot(),
        capture_support::planar_robot(4, 0.4),
    ];
    let mut near = 0;
    for spec in arms {
        let arm = PlanarArm::from_robot(&robot(spec)).unwrap();
        let n = arm.n_joints();
        for _ in 0..600 {
            let inertial = (0..rng.random_range(1..5))
                .map(|_| random_obstacle(&mut rng))
                .collect();
            // Base-frame panels beside the base (the generator's solar arrays), sometimes none.
            let base = (0..rng.random_range(0..3))
                .map(|_| {
                    let y = if rng.random_bool(0.5) { 0.8 } else { -0.8 };
                    let h = Vector2::new(rng.random_range(0.1..0.4), rng.random_range(0.05..0.3));
                    let c = Point2::new(rng.random_range(-0.3..0.6), y);
                    Obstacle::Rect {
                        min: c - h,
                        max: c + h,
                    }
                })
                .collect();
            let obstacles = ArmObstacles::new(inertial, base).unwrap();
            let q: Vec<Real> = (0..n).map(|_| rng.random_range(-PI..PI)).collect();
            let pose = arm.pose(
                Point2::new(rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2)),
                rng.random_range(-0.6..0.6),
                &q,
            );
            let mut d = Vec::new();
            obstacles.body_distances(&arm, &pose, &mut d);
            let min = d.iter().copied().fold(Real::INFINITY, Real::min);
            for t in [
                0.0,
                0.01,
                0.07,
                0.2,
                min - 5e-7,
                min + 5e-7,
                min - 3e-6,
                min + 3e-6,
                min - 0.01,
                min + 0.01,
            ] {
                // all_clear's thresholds are d_safe + margin + δ ≥ 0: its bounding-box skips are
                // lower bounds of the distance only then. Within 5e-7 m all_clear asks parry
                // (layers/arm_collision.rs, DECISION_MARGIN_M), 3e-6 m away it decides in closed
                // form; not closer than parry's own error (up to 1e-7 m) to the minimum.
                if t.is_finite() && t >= 0.0 {
                    near += usize::from((t - min).abs() < 1e-5);
                    assert_eq!(
                        obstacles.all_clear(&arm, &pose, t),
                        min >= t,
                        "threshold {t}, exact minimum {min}, q {q:?}"
                    );
                }
            }
        }
    }
    assert!(near > 500, "thresholds near the minimum tested: {near}");
}
