//! Self-collision of the whole-arm check (the links against the robot's own base and against
//! each other), with the paper robot: base 1 m box centred at the base CoM, joint 1 at (0.5, 0)
//! on its +x face, three 0.5 m links, capsules of radius r = 0.03 m. Every expected number is
//! hand geometry with the base at the origin and θ0 = 0.

#![allow(clippy::unwrap_used)]

use crate::capture_support;

use freefloat::layers::trajectory_check::check_configurations;
use freefloat::layers::{ArmObstacles, PlanarArm};
use freefloat::math::Real;
use freefloat::model::{Robot, RobotSpec};
use std::f64::consts::PI;

const R: Real = 0.03;
const L: Real = 0.5;
const D_SAFE: Real = 0.05;

fn arm() -> PlanarArm {
    let spec: RobotSpec = serde_json::from_value(capture_support::paper_robot()).unwrap();
    PlanarArm::from_robot(&Robot::from_spec(&spec).unwrap()).unwrap()
}

fn check(q: [Real; 3]) -> freefloat::layers::trajectory_check::ConfigurationCheck {
    let obstacles = ArmObstacles::new(vec![], vec![]).unwrap();
    check_configurations(
        &arm(),
        &obstacles,
        &[0.0, 0.0, 0.0, q[0], q[1], q[2]],
        D_SAFE,
    )
}

fn hits(c: &freefloat::layers::trajectory_check::ConfigurationCheck) -> Vec<(String, String)> {
    c.collisions
        .iter()
        .map(|k| (k.body.clone(), k.obstacle.clone()))
        .collect()
}

fn pair(a: &str, b: &str) -> (String, String) {
    (a.to_string(), b.to_string())
}

#[test]
fn link_1_folded_into_the_base_is_a_self_collision() {
    // q1 = 3π/4: link 1's end at (0.5 + 0.5 cos 135°, 0.5 sin 135°) = (0.146, 0.354), inside
    // the box |x|, |y| <= 0.5; link 2 starts there (inside too); link 3 (q2 = q3 = 0) runs
    // from (−0.207, 0.707) to (−0.561, 1.061), above the box's top face y = 0.5 by
    // 0.707 − 0.5 − r = 0.177 m.
    let c = check([0.75 * PI, 0.0, 0.0]);
    assert_eq!(
        hits(&c),
        vec![pair("j1", "self:base"), pair("j2", "self:base")]
    );
    // Signed distances: link 1's end cap (a ball of radius r at (0.146, 0.354)) is inside the
    // box, 0.5 − 0.5 sin 135° from its top face: penetration depth that plus r. Link 2 starts
    // inside the box: negative.
    let depth = 0.5 - 0.5 * (0.75 * PI).sin() + R;
    assert!((c.collisions[0].distance_m + depth).abs() < 1e-9, "{:?}", c.collisions);
    assert!(c.collisions[1].distance_m < 0.0);
    let expect_j3 = 0.5 * (0.75 * PI).sin() + L * (0.75 * PI).sin() - 0.5 - R;
    assert!(
        (c.body_clearance[3] - expect_j3).abs() < 1e-9,
        "{:?}",
        c.body_clearance
    );
}

#[test]
fn link_1_end_cap_closer_than_d_safe_to_the_base_face_is_reported_with_its_distance() {
    // q1 = 1.45: link 1's end at (0.5 + 0.5 cos 1.45, 0.5 sin 1.45) = (0.5602, 0.4964), in
    // front of the +x face (y < 0.5), so its end cap is 0.5 cos 1.45 − r = 0.0302 m from the box
    // (< d_safe = 0.05). Link 2 leaves that point at 45° (q2 = π/4 − 1.45), away from the box:
    // its nearest point is the same end, same distance. Link 3 continues at 45°.
    let q1: Real = 1.45;
    let c = check([q1, 0.25 * PI - q1, 0.0]);
    assert_eq!(
        hits(&c),
        vec![pair("j1", "self:base"), pair("j2", "self:base")]
    );
    let d = L * q1.cos() - R;
    assert!(
        (c.collisions[0].distance_m - d).abs() < 1e-9,
        "{:?}",
        c.collisions
    );
    assert!(
        (c.collisions[1].distance_m - d).abs() < 1e-9,
        "{:?}",
        c.collisions
    );
    // q1 = 1.3: 0.5 cos 1.3 − r = 0.1038 m, clear; nothing reported.
    let c = check([1.3, 0.25 * PI - 1.3, 0.0]);
    assert!(c.collisions.is_empty(), "{:?}", c.collisions);
    assert!((c.body_clearance[1] - (L * 1.3f64.cos() - R)).abs() < 1e-9);
}

#[test]
fn link_3_crossing_link_1_is_a_self_collision() {
    // q1 = 0: link 1 from (0.5, 0) to (1, 0). q2 = 3π/4: link 2 to (1 − 0.354, 0.354).
    // q3 = 3π/4: link 3 at 3π/2 (straight down) from (0.646, 0.354) to (0.646, −0.146), across
    // link 1 at x = 0.646. Link 3 is 0.646 − 0.5 − r = 0.116 m from the base, link 2 as much.
    let c = check([0.0, 0.75 * PI, 0.75 * PI]);
    assert_eq!(hits(&c), vec![pair("j3", "self:j1")]);
    // Crossing capsules: link 3's lower end is L − L sin 135° below link 1's axis, so the
    // smallest separating move is that plus both radii (signed: minus the penetration depth).
    let depth = L - L * (0.75 * PI).sin() + 2.0 * R;
    assert!((c.collisions[0].distance_m + depth).abs() < 1e-9, "{:?}", c.collisions);
    let gap = 0.5 + L + L * (0.75 * PI).cos() - 0.5 - R;
    assert!(
        (c.body_clearance[2] - gap).abs() < 1e-9,
        "{:?}",
        c.body_clearance
    );
}

#[test]
fn link_3_clear_of_link_1_reports_the_segment_distance() {
    // q1 = 0, q2 = π/2: link 2 from (1, 0) to (1, 0.5). q3 = −3π/4: link 3 at −45° from (1, 0.5)
    // to (1.354, 0.146). The nearest point of link 1 is its end (1, 0), at 0.5 sin 45° from the
    // line of link 3 (foot inside the segment), so link 3 – link 1 is 0.5 sin 45° − 2 r; the
    // base is farther (x >= 1).
    let c = check([0.0, 0.5 * PI, -0.75 * PI]);
    assert!(c.collisions.is_empty(), "{:?}", c.collisions);
    let d = L * (0.25 * PI).sin() - 2.0 * R;
    assert!(
        (c.body_clearance[3] - d).abs() < 1e-9,
        "{:?}",
        c.body_clearance
    );
    assert!((c.min_clearance[0] - d).abs() < 1e-9);
}
