//! The capture pipeline end to end on `paper_capture` (docs/capture-pipeline.md): the plan is
//! exact and every body keeps d_safe at every sample (distances recomputed here by hand through
//! the geometry API), the whole-arm ablation collides (Fig. 23b), and the bad-input statuses.
#![allow(clippy::unwrap_used)]

use crate::capture_support::{paper_capture, Q_START};
use freefloat::capture::{read_capture, plan_capture, CapturePlan, CaptureStatus};
use freefloat::geometry::{Bounds, Obstacle, World};
use freefloat::math::Point2;
use serde_json::{json, Value};
use std::f64::consts::PI;

const D_SAFE: f64 = 0.05;
const RADIUS: f64 = 0.03;
const TOTAL_MASS: f64 = 224.0;

fn run(spec: &Value) -> CapturePlan {
    let (problem, options) = read_capture(&spec.to_string()).expect("valid spec");
    plan_capture(&problem, &options).expect("no input error")
}

/// The obstacles of paper_capture as a World (the geometry API, independent of the layers).
fn world(spec: &Value) -> World {
    let obstacles = spec["obstacles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|o| match o["kind"].as_str().unwrap() {
            "circle" => Obstacle::Circle {
                center: Point2::new(
                    o["center"][0].as_f64().unwrap(),
                    o["center"][1].as_f64().unwrap(),
                ),
                radius: o["radius"].as_f64().unwrap(),
            },
            _ => Obstacle::Rect {
                min: Point2::new(o["min"][0].as_f64().unwrap(), o["min"][1].as_f64().unwrap()),
                max: Point2::new(o["max"][0].as_f64().unwrap(), o["max"][1].as_f64().unwrap()),
            },
        })
        .collect();
    World::new(
        Bounds::new(Point2::new(-10.0, -10.0), Point2::new(10.0, 10.0)).unwrap(),
        obstacles,
    )
    .unwrap()
}

/// Joint points J1, J2, J3, EE of configuration q = [x0, y0, θ0, q1, q2, q3], by hand from the
/// DH table of the paper robot (mount at +0.5 m on the base x face, links 0.5 m).
fn chain(q: &[f64]) -> [Point2; 4] {
    let (x0, y0, t0) = (q[0], q[1], q[2]);
    let mut p = Point2::new(x0 + 0.5 * t0.cos(), y0 + 0.5 * t0.sin());
    let mut out = [p; 4];
    let mut a = t0;
    for k in 0..3 {
        a += q[3 + k];
        p = Point2::new(p.x + 0.5 * a.cos(), p.y + 0.5 * a.sin());
        out[k + 1] = p;
    }
    out
}

/// Smallest distance of the links (capsules: axis distance minus radius) and of the base box
/// (its four edges; no obstacle fits inside it) to the obstacles.
fn clearance(w: &World, q: &[f64]) -> f64 {
    let c = chain(q);
    let mut best = f64::INFINITY;
    for k in 0..3 {
        best = best.min(w.segment_clearance(&c[k], &c[k + 1]) - RADIUS);
    }
    let (s, co) = q[2].sin_cos();
    let corner = |u: f64, v: f64| Point2::new(q[0] + co * u - s * v, q[1] + s * u + co * v);
    let k = [
        corner(-0.5, -0.5),
        corner(0.5, -0.5),
        corner(0.5, 0.5),
        corner(-0.5, 0.5),
    ];
    for i in 0..4 {
        best = best.min(w.segment_clearance(&k[i], &k[(i + 1) % 4]));
    }
    best
}

/// System centre of mass by hand: base 200 kg at x0, links 8 kg at their mid-points.
fn com(q: &[f64]) -> Point2 {
    let c = chain(q);
    let mut x = 200.0 * q[0];
    let mut y = 200.0 * q[1];
    for k in 0..3 {
        x += 8.0 * 0.5 * (c[k].x + c[k + 1].x);
        y += 8.0 * 0.5 * (c[k].y + c[k + 1].y);
    }
    Point2::new(x / TOTAL_MASS, y / TOTAL_MASS)
}

#[test]
fn paper_capture_is_exact_collision_free_and_the_base_drifts() {
    let spec = paper_capture();
    let plan = run(&spec);
    assert_eq!(plan.status, CaptureStatus::Exact, "{}", plan.message);
    assert!(plan.collisions.is_empty());
    let w = world(&spec);
    let q = &plan.trajectory.q;
    let n = plan.trajectory.t.len();
    assert!(n > 100, "{n} samples");
    let com0 = com(&q[..6]);
    for i in 0..n {
        let row = &q[i * 6..(i + 1) * 6];
        let c = clearance(&w, row);
        assert!(c >= D_SAFE, "sample {i}: clearance {c} < d_safe");
        // The layers' own number agrees with the hand computation (the box edges bound the
        // base distance from above, so compare the minimum only where a link is closest).
        assert!(plan.trajectory_min_clearance[i] <= c + 1e-9);
        for k in 0..3 {
            assert!(
                row[3 + k].abs() <= PI,
                "joint {k} out of limits at sample {i}"
            );
        }
        // Zero momentum: the system centre of mass never moves.
        assert!((com(row) - com0).norm() < 1e-9, "CoM moved at sample {i}");
    }
    let last = &q[(n - 1) * 6..];
    let ee = chain(last)[3];
    let grasp = Point2::new(1.75, 0.2);
    assert!((ee - grasp).norm() <= 1e-3, "final EE {ee:?}");
    // The base was not held: it rotated and translated.
    assert!(
        (last[2] - q[2]).abs() > 0.05,
        "attitude change {}",
        last[2] - q[2]
    );
    assert!(((last[0] - q[0]).powi(2) + (last[1] - q[1]).powi(2)).sqrt() > 1e-3);
    // Simulation of the full dynamics with the planned torques ends at the grasp too.
    let s = &plan.simulation;
    let ns = s.t.len();
    let sim_ee = Point2::new(s.ee[2 * (ns - 1)], s.ee[2 * (ns - 1) + 1]);
    assert!((sim_ee - grasp).norm() <= 1e-3, "simulated EE {sim_ee:?}");
    for i in 0..ns {
        assert!(
            clearance(&w, &s.q[i * 6..(i + 1) * 6]) >= D_SAFE,
            "simulation sample {i}"
        );
    }
    assert!(plan.summary.torque_limits_ok && plan.summary.joint_rate_limits_ok);
    // Every waypoint within the tracking tolerance.
    assert!(plan.waypoints_ee_error.iter().all(|e| *e <= 1e-4));
}

#[test]
fn without_whole_arm_checking_the_links_cut_through_an_obstacle() {
    let mut spec = paper_capture();
    spec["whole_arm_checking"] = json!(false);
    let plan = run(&spec);
    assert_eq!(plan.status, CaptureStatus::InCollision, "{}", plan.message);
    assert!(!plan.collisions.is_empty());
    // Independently: some trajectory sample has a body closer than d_safe.
    let w = world(&spec);
    let q = &plan.trajectory.q;
    let worst = (0..plan.trajectory.t.len())
        .map(|i| clearance(&w, &q[i * 6..(i + 1) * 6]))
        .fold(f64::INFINITY, f64::min);
    assert!(worst < D_SAFE, "worst clearance {worst}");
    // The end effector itself stays clear (only the links cut through): its path is the
    // planned straight segment, clear of the obstacles by more than d_safe.
    let path = &plan.ee_path;
    for seg in path.windows(2) {
        assert!(w.segment_clearance(&seg[0], &seg[1]) >= D_SAFE);
    }
}

#[test]
fn unreachable_grasp_is_reported_before_any_search() {
    let mut spec = paper_capture();
    spec["grasp"]["point_m"] = json!([3.5, 0.0]);
    spec["bounds"] = json!({"min_m": [0.0, -2.0], "max_m": [4.0, 2.0]});
    let plan = run(&spec);
    assert_eq!(
        plan.status,
        CaptureStatus::UnreachableGoal,
        "{}",
        plan.message
    );
    assert!(plan.tree.nodes.is_empty(), "no tree grown");
    assert!(plan.message.contains("reach"));
}

#[test]
fn start_in_collision_names_the_link_and_the_obstacle() {
    let mut spec = paper_capture();
    // A disc on the middle of link 2 at the start configuration.
    let c = chain(&[0.0, 0.0, 0.0, Q_START[0], Q_START[1], Q_START[2]]);
    let mid = [(c[1].x + c[2].x) / 2.0, (c[1].y + c[2].y) / 2.0];
    spec["obstacles"]
        .as_array_mut()
        .unwrap()
        .push(json!({"kind": "circle", "center": mid, "radius": 0.02}));
    let plan = run(&spec);
    assert_eq!(plan.status, CaptureStatus::InvalidStart, "{}", plan.message);
    assert!(plan.message.contains("`j2`"), "{}", plan.message);
    assert!(
        plan.message.contains("obstacles_inertial[3]"),
        "{}",
        plan.message
    );
}

#[test]
fn bad_values_name_the_key_path() {
    let mut spec = paper_capture();
    spec["clearance"] = json!({"d_safe_m": -0.1});
    let err = read_capture(&spec.to_string()).unwrap_err().to_string();
    assert!(
        err.contains("clearance.d_safe_m") && err.contains("-0.1"),
        "{err}"
    );
    let mut spec = paper_capture();
    spec["tracking"] = json!({"methd": "momentum"});
    let err = read_capture(&spec.to_string()).unwrap_err().to_string();
    assert!(err.contains("tracking.methd"), "{err}");
    let mut spec = paper_capture();
    spec["obstacles"][1]["radius"] = json!(-1.0);
    let err = read_capture(&spec.to_string()).unwrap_err().to_string();
    assert!(err.contains("obstacles[1].radius"), "{err}");
    let mut spec = paper_capture();
    spec["start"]["joints_rad"] = json!([4.0, 0.0, 0.0]);
    let err = read_capture(&spec.to_string()).unwrap_err().to_string();
    assert!(err.contains("j1") && err.contains("limits"), "{err}");
}

#[test]
fn same_seed_same_plan() {
    let spec = paper_capture();
    let (a, b) = (run(&spec), run(&spec));
    assert_eq!(a.status, b.status);
    assert_eq!(a.ee_path, b.ee_path);
    assert_eq!(a.trajectory.q, b.trajectory.q);
    assert_eq!(a.trajectory.tau, b.trajectory.tau);
}

#[test]
fn approach_range_keep_out_and_base_frame_obstacles_are_respected() {
    let mut spec = paper_capture();
    // Approach from below-left only: the last link points between 0 and 0.5 rad at the grasp.
    spec["grasp"]["approach_rad"] = json!([0.0, 0.5]);
    // A keep-out disc the straight start–grasp line would cross.
    spec["keep_out"] = json!([{"kind": "circle", "center": [1.5, -0.2], "radius": 0.1}]);
    // A solar-array panel fixed on the base, above it (base frame).
    spec["base_obstacles"] = json!([{"kind": "rect", "min": [-0.5, 0.6], "max": [0.5, 0.7]}]);
    let plan = run(&spec);
    assert_eq!(plan.status, CaptureStatus::Exact, "{}", plan.message);
    let q = &plan.trajectory.q;
    let n = plan.trajectory.t.len();
    let last = &q[(n - 1) * 6..];
    let phi = last[2] + last[3] + last[4] + last[5];
    let phi = (phi + PI).rem_euclid(2.0 * PI) - PI;
    assert!(
        (-1e-3..=0.5 + 1e-3).contains(&phi),
        "approach orientation {phi}"
    );
    // The EE path never enters the keep-out disc (segment distance to its centre ≥ radius).
    let ko = World::new(
        Bounds::new(Point2::new(-10.0, -10.0), Point2::new(10.0, 10.0)).unwrap(),
        vec![Obstacle::Circle {
            center: Point2::new(1.5, -0.2),
            radius: 0.1,
        }],
    )
    .unwrap();
    for seg in plan.ee_path.windows(2) {
        assert!(ko.segment_clearance(&seg[0], &seg[1]) > 0.0);
    }
    // The panel moves with the base: at every sample, by hand, its corners in the inertial
    // frame form the obstacle the links must keep d_safe from.
    for i in 0..n {
        let row = &q[i * 6..(i + 1) * 6];
        let (s, c) = row[2].sin_cos();
        let at = |u: f64, v: f64| Point2::new(row[0] + c * u - s * v, row[1] + s * u + c * v);
        let panel = World::new(
            Bounds::new(Point2::new(-10.0, -10.0), Point2::new(10.0, 10.0)).unwrap(),
            vec![Obstacle::Polygon {
                vertices: vec![at(-0.5, 0.6), at(0.5, 0.6), at(0.5, 0.7), at(-0.5, 0.7)],
            }],
        )
        .unwrap();
        let ch = chain(row);
        for k in 0..3 {
            assert!(
                panel.segment_clearance(&ch[k], &ch[k + 1]) - RADIUS >= D_SAFE,
                "sample {i} link {k}"
            );
        }
    }
}

#[test]
fn kinematic_maps_and_trajectory_check_agree_with_the_plan() {
    use freefloat::capture::{check_trajectory, kinematic_maps};
    let spec = paper_capture();
    let (problem, options) = read_capture(&spec.to_string()).unwrap();
    let xs = [0.8, 1.2, 1.6, 2.05, 3.0];
    let ys = [-0.4, 0.0, 0.3];
    let maps = kinematic_maps(&problem, &options, &xs, &ys).unwrap();
    let no = maps.orientations_rad.len();
    assert_eq!(no, 36);
    assert_eq!(maps.flexibility.len(), xs.len() * ys.len());
    for (i, f) in maps.flexibility.iter().enumerate() {
        assert!((0.0..=1.0).contains(f));
        // Flexibility is the fraction of orientations with a feasible (finite) manipulability.
        let finite = maps.manipulability[i * no..(i + 1) * no]
            .iter()
            .filter(|m| m.is_finite())
            .count();
        assert!((f - finite as f64 / no as f64).abs() < 1e-12);
    }
    // 3.0 m is 2.5 m from joint 1: out of reach, flexibility 0.
    assert_eq!(maps.flexibility[4], 0.0);
    // The planned trajectory passes the check; shifting it onto an obstacle does not.
    let plan = run(&spec);
    let check = check_trajectory(&problem, &options, &plan.trajectory.q).unwrap();
    assert!(check.collisions.is_empty() && check.joint_limits_ok);
    assert_eq!(check.body_names, vec!["base", "j1", "j2", "j3"]);
    let mut moved = plan.trajectory.q.clone();
    // Translate sample 0 so that the middle of link 2 sits on the centre of obstacle 0.
    let ch = chain(&moved[..6]);
    moved[0] += 1.3 - 0.5 * (ch[1].x + ch[2].x);
    moved[1] += -0.3 - 0.5 * (ch[1].y + ch[2].y);
    let check = check_trajectory(&problem, &options, &moved[..6]).unwrap();
    // Distances are signed (issue 12): the link's axis passes through the disc's centre, so the
    // overlap is the disc radius plus the capsule radius, reported as minus that depth.
    let r0 = spec["obstacles"][0]["radius"].as_f64().unwrap();
    let depth = r0 + RADIUS;
    assert!(
        check
            .collisions
            .iter()
            .any(|c| c.body == "j2" && (c.distance_m + depth).abs() < 1e-9),
        "{:?} (expected j2 at -{depth} m)",
        check.collisions
    );
    assert_eq!(clearance(&world(&spec), &moved[..6]), -RADIUS);
}

#[test]
fn paper_capture_succeeds_on_most_seeds_and_every_success_is_collision_free() {
    let w = world(&paper_capture());
    let mut exact = 0;
    for seed in 100..110 {
        let mut spec = paper_capture();
        spec["planner"]["seed"] = json!(seed);
        let plan = run(&spec);
        if plan.status != CaptureStatus::Exact {
            continue;
        }
        exact += 1;
        let q = &plan.trajectory.q;
        for i in 0..plan.trajectory.t.len() {
            assert!(
                clearance(&w, &q[i * 6..(i + 1) * 6]) >= D_SAFE,
                "seed {seed} sample {i}"
            );
        }
        let n = plan.trajectory.t.len();
        assert!((chain(&q[(n - 1) * 6..])[3] - Point2::new(1.75, 0.2)).norm() <= 1e-3);
    }
    assert!(exact >= 9, "{exact}/10 seeds exact");
}

#[test]
fn timeout_and_infeasible_grasp_are_statuses() {
    let mut spec = paper_capture();
    spec["planner"] = json!({"time_limit_s": 1e-9, "max_iterations": null});
    let plan = run(&spec);
    assert_eq!(plan.status, CaptureStatus::Timeout, "{}", plan.message);
    // A grasp point 0.02 m from the debris body: closer than d_safe for the end effector.
    let mut spec = paper_capture();
    spec["grasp"]["point_m"] = json!([1.86, 0.2]);
    let plan = run(&spec);
    assert_eq!(plan.status, CaptureStatus::NoSolution, "{}", plan.message);
    assert!(plan.message.contains("clearance"), "{}", plan.message);
    assert!(plan.trajectory.t.is_empty() && plan.summary.goal_error_m.is_nan());
}

#[test]
fn with_the_naive_attitude_prediction_no_violation_is_ever_returned_as_exact() {
    // The start attitude everywhere mispredicts the postures near the grasp (the base turns by
    // about −0.23 rad); whatever the planner does, the final check decides.
    let w = world(&paper_capture());
    for seed in 0..6 {
        let mut spec = paper_capture();
        spec["planner"]["seed"] = json!(seed);
        spec["checker"] = json!({"attitude_prediction": "start"});
        let plan = run(&spec);
        let q = &plan.trajectory.q;
        let worst = (0..plan.trajectory.t.len())
            .map(|i| clearance(&w, &q[i * 6..(i + 1) * 6]))
            .fold(f64::INFINITY, f64::min);
        match plan.status {
            CaptureStatus::Exact => assert!(worst >= D_SAFE, "seed {seed}: exact with {worst}"),
            CaptureStatus::InCollision => assert!(!plan.collisions.is_empty()),
            _ => {}
        }
    }
}
