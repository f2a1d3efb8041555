//! The kinematic layer, time laws and tracking against hand calculations and the model.
#![allow(clippy::unwrap_used)]

use crate::capture_support;

use freefloat::layers::tracking::{track, TrackingMethod, TrackingOptions};
use freefloat::layers::{ArmObstacles, KinematicLayer, KinematicOptions, PlanarArm};
use freefloat::math::{Point2, Real};
use freefloat::model::{forward_kinematics, Data, Robot, RobotSpec};
use freefloat::trajectory::time_law::{TimeLaw, TimeLawKind, TimeLawOptions, TimeLawTiming};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

fn paper() -> Robot {
    let spec: RobotSpec = serde_json::from_value(capture_support::paper_robot()).unwrap();
    Robot::from_spec(&spec).unwrap()
}

/// The paper robot on a base so heavy (1e9 kg, 1e9 kg m²) that it does not move: the generalized
/// Jacobian becomes the fixed-base Jacobian, computable by hand.
fn heavy() -> Robot {
    let mut v = capture_support::paper_robot();
    v["base"]["mass_kg"] = serde_json::json!(1e9);
    v["base"]["inertia_kg_m2"] =
        serde_json::json!([[1e9, 0.0, 0.0], [0.0, 1e9, 0.0], [0.0, 0.0, 1e9]]);
    let spec: RobotSpec = serde_json::from_value(v).unwrap();
    Robot::from_spec(&spec).unwrap()
}

fn layer(robot: Robot, samples: usize, com: Point2) -> KinematicLayer {
    KinematicLayer::new(
        robot,
        ArmObstacles::new(vec![], vec![]).unwrap(),
        KinematicOptions {
            orientation_samples: samples,
            min_flexibility: 0.0,
            manipulability_threshold: 0.0,
            flexibility_saturation: 0.0,
            manipulability_window_rad: 0.0,
        },
        com,
    )
    .unwrap()
}

fn wrap(x: Real) -> Real {
    (x + PI).rem_euclid(2.0 * PI) - PI
}

#[test]
fn analytic_ik_round_trips_through_the_model_forward_kinematics() {
    let robot = paper();
    let arm = PlanarArm::from_robot(&robot).unwrap();
    let mut data = Data::new(&robot);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut checked = 0;
    for _ in 0..500 {
        let q: Vec<Real> = vec![
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-PI..PI),
            rng.random_range(-PI..PI),
            rng.random_range(-PI..PI),
            rng.random_range(-PI..PI),
        ];
        forward_kinematics(&robot, &mut data, &q).unwrap();
        let ee = Point2::new(data.ee.pos.x, data.ee.pos.y);
        // EE orientation: the direction of the last link (its frame's x axis, a_3 along x).
        let phi = data.body[3].rot[(1, 0)].atan2(data.body[3].rot[(0, 0)]);
        let com = Point2::new(data.com_system.x, data.com_system.y);
        let joints = [q[3], q[4], q[5]];
        let branch = if wrap(q[4]) >= 0.0 { 1.0 } else { -1.0 };
        if wrap(q[4]).abs() < 1e-3 {
            continue; // stretched elbow: both branches coincide
        }
        let sol = arm
            .ik(&ee, phi, branch, q[2], &com)
            .expect("reachable by construction");
        for k in 0..3 {
            assert!(
                wrap(sol[k] - joints[k]).abs() < 1e-8,
                "joint {k}: {} vs {}",
                sol[k],
                joints[k]
            );
        }
        // The base position the IK implies is the one of q (the CoM is what fixes it).
        let pose = arm.pose_com(&com, q[2], &sol);
        assert!((pose.base - Point2::new(q[0], q[1])).norm() < 1e-9);
        assert!((pose.ee - ee).norm() < 1e-9);
        checked += 1;
    }
    assert!(checked > 490);
}

#[test]
fn stretched_arm_is_singular_and_a_bent_arm_matches_the_hand_jacobian() {
    let l = layer(heavy(), 36, Point2::origin());
    // Fully stretched along x: the position rows of J* have rank 1.
    let w = l
        .manipulability(&mut l.data(), &[0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
        .unwrap();
    assert!(w.abs() < 1e-6, "stretched manipulability {w}");
    // q = (0, π/2, 0): J1 (0.5, 0), J2 (1, 0), J3 (1, 0.5), EE (1, 1). Columns z × (EE − J_i):
    // (−1, 0.5), (−1, 0), (−0.5, 0); J Jᵀ = [[2.25, −0.5], [−0.5, 0.25]], det 0.3125.
    let w = l
        .manipulability(&mut l.data(), &[0.0, 0.0, 0.0, 0.0, PI / 2.0, 0.0])
        .unwrap();
    assert!((w - 0.3125f64.sqrt()).abs() < 1e-6, "manipulability {w}");
    // The real (light) base lowers it: the base recoils and absorbs part of the joint motion.
    let real = layer(paper(), 36, Point2::origin());
    let wr = real
        .manipulability(&mut real.data(), &[0.0, 0.0, 0.0, 0.0, PI / 2.0, 0.0])
        .unwrap();
    assert!(wr < w && wr > 0.0, "free-floating manipulability {wr}");
}

#[test]
fn flexibility_matches_the_reachable_orientation_arc() {
    // Heavy base at the origin: J1 = (0.5, 0). EE at distance ρ from J1 needs the wrist
    // p − 0.5 u(φ) within 1 m of J1: ρ² − ρ cos Δ + 0.25 ≤ 1, i.e. cos Δ ≥ (ρ² − 0.75)/ρ, so the
    // feasible fraction is acos((ρ² − 0.75)/ρ) / π.
    let n = 3600;
    let l = layer(heavy(), n, Point2::new(0.0, 0.0));
    for rho in [1.25, 1.4] {
        let p = Point2::new(0.5 + rho, 0.0);
        let f = l.flexibility(&p, 0.0, None, &[0.0; 3], usize::MAX);
        let expected = ((rho * rho - 0.75) / rho).acos() / PI;
        assert!(
            (f - expected).abs() <= 2.0 / n as f64,
            "ρ = {rho}: {f} vs {expected}"
        );
    }
    // Within 0.5 m of J1 every orientation works; beyond 1.5 m none.
    assert_eq!(
        l.flexibility(&Point2::new(0.9, 0.0), 0.0, None, &[0.0; 3], usize::MAX),
        1.0
    );
    assert_eq!(
        l.flexibility(&Point2::new(2.05, 0.0), 0.0, None, &[0.0; 3], usize::MAX),
        0.0
    );
    // An obstacle disc at the elbow region removes orientations.
    let obstacles = ArmObstacles::new(
        vec![freefloat::geometry::Obstacle::Circle {
            center: Point2::new(1.0, 0.45),
            radius: 0.2,
        }],
        vec![],
    )
    .unwrap();
    let lo = KinematicLayer::new(
        heavy(),
        obstacles,
        KinematicOptions {
            orientation_samples: 360,
            ..Default::default()
        },
        Point2::origin(),
    )
    .unwrap();
    let free = l.flexibility(&Point2::new(1.5, 0.0), 0.0, None, &[0.0; 3], usize::MAX);
    let blocked = lo.flexibility(
        &Point2::new(1.5, 0.0),
        0.0,
        Some(0.05),
        &[0.0; 3],
        usize::MAX,
    );
    assert!(blocked < free && blocked > 0.0, "{blocked} vs {free}");
}

#[test]
fn time_laws_start_and_end_at_rest_and_cover_the_length() {
    let l = 2.0;
    for kind in [TimeLawKind::MinJerk, TimeLawKind::Trapezoidal] {
        let law = TimeLaw::new(
            l,
            &TimeLawOptions {
                kind,
                timing: TimeLawTiming::Duration(8.0),
            },
        )
        .unwrap();
        assert_eq!(law.eval(0.0), (0.0, 0.0, 0.0));
        let (s, v, _) = law.eval(8.0);
        assert!((s - l).abs() < 1e-12 && v == 0.0);
        let (s_half, v_half, _) = law.eval(4.0);
        assert!((s_half - l / 2.0).abs() < 1e-12);
        match kind {
            // Minimum jerk: peak speed 15/8 L/T at mid-time, zero acceleration at the ends.
            TimeLawKind::MinJerk => {
                assert!((v_half - 1.875 * l / 8.0).abs() < 1e-12);
                assert!(law.eval(1e-9).2.abs() < 1e-6 && law.eval(8.0 - 1e-9).2.abs() < 1e-6);
            }
            // Trapezoid: accelerate over T/4 to v = L / (0.75 T), a = v / (T/4).
            TimeLawKind::Trapezoidal => {
                let v = l / 6.0;
                assert!((v_half - v).abs() < 1e-12);
                assert!((law.eval(1.0).2 - v / 2.0).abs() < 1e-12);
                assert!((law.eval(2.0).0 - 0.5 * (v / 2.0) * 4.0).abs() < 1e-12);
            }
        }
        // Speed never negative: s is monotone.
        let mut prev = 0.0;
        for i in 0..=800 {
            let (s, v, _) = law.eval(i as f64 * 0.01);
            assert!(v >= 0.0 && s >= prev - 1e-15);
            prev = s;
        }
    }
    // Peak-speed timing: T = 1.875 L / v_max for minimum jerk.
    let law = TimeLaw::new(
        l,
        &TimeLawOptions {
            kind: TimeLawKind::MinJerk,
            timing: TimeLawTiming::MaxEeSpeed(0.1),
        },
    )
    .unwrap();
    assert!((law.duration - 37.5).abs() < 1e-12);
}

#[test]
fn both_tracking_methods_reach_every_waypoint_while_the_base_moves() {
    let robot = paper();
    let q0 = [
        0.0,
        0.0,
        0.0,
        capture_support::Q_START[0],
        capture_support::Q_START[1],
        capture_support::Q_START[2],
    ];
    let arm = PlanarArm::from_robot(&robot).unwrap();
    let com = Point2::new(0.0, 0.0) + arm.com_offset(0.0, &[q0[3], q0[4], q0[5]]);
    let l = layer(robot.clone(), 36, com);
    let start = arm.pose(Point2::new(0.0, 0.0), 0.0, &[q0[3], q0[4], q0[5]]);
    let path = [start.ee, Point2::new(1.3, -0.2), Point2::new(1.6, 0.3)];
    let phis = [start.phi, start.phi + 0.4, start.phi + 0.8];
    let mut data = Data::new(&robot);
    for method in [TrackingMethod::Momentum, TrackingMethod::ResolvedRate] {
        let options = TrackingOptions {
            method,
            ..Default::default()
        };
        let t = track(
            &l,
            &path,
            &phis,
            arm.branch_of(&[q0[3], q0[4], q0[5]]),
            &[q0[3], q0[4], q0[5]],
            0.0,
            None,
            None,
            &options,
        )
        .unwrap()
        .expect("reachable path");
        // Both methods reach every waypoint within 0.1 mm once the base is integrated along
        // the joint spline (the resolved-rate steps integrate the attitude by Simpson's rule
        // along each step; with Euler steps it missed by 0.3–1 mm, with the trapezoid rule and
        // the pose task by 0.13 mm on this path).
        assert!(t.converged, "{method:?} tracking converged");
        assert!(t.ee_error.iter().all(|e| *e <= 1e-4), "{method:?}");
        // Independent check with the model: EE of the waypoint configurations.
        for j in 0..t.s.len() {
            let qf = t.q_full(&l, j);
            forward_kinematics(&robot, &mut data, &qf).unwrap();
            let e = (Point2::new(data.ee.pos.x, data.ee.pos.y) - t.targets[j]).norm();
            assert!((e - t.ee_error[j]).abs() < 1e-9);
            // System CoM fixed.
            assert!(
                (data.com_system.x - com.x).abs() < 1e-9
                    && (data.com_system.y - com.y).abs() < 1e-9
            );
        }
        let turn = t.theta0[t.theta0.len() - 1] - t.theta0[0];
        assert!(turn.abs() > 0.01, "base attitude change {turn}");
    }
}

fn planar(n: usize, a: Real) -> Robot {
    let spec: RobotSpec = serde_json::from_value(capture_support::planar_robot(n, a)).unwrap();
    Robot::from_spec(&spec).unwrap()
}

/// End effector, its orientation (the last link frame's x axis: DH rows along x) and the system
/// centre of mass of `q` by the model's forward kinematics (the oracle of the IK tests).
fn model_pose(robot: &Robot, q: &[Real]) -> (Point2, Real, Point2) {
    let mut data = Data::new(robot);
    forward_kinematics(robot, &mut data, q).unwrap();
    let n = robot.n_joints();
    let rot = &data.body[n].rot;
    (
        Point2::new(data.ee.pos.x, data.ee.pos.y),
        rot[(1, 0)].atan2(rot[(0, 0)]),
        Point2::new(data.com_system.x, data.com_system.y),
    )
}

#[test]
fn two_joint_closed_form_round_trips_through_the_model_forward_kinematics() {
    let robot = planar(2, 0.75);
    let arm = PlanarArm::from_robot(&robot).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut checked = 0;
    for _ in 0..300 {
        let q: Vec<Real> = (0..5)
            .map(|k| rng.random_range(if k < 2 { -1.0..1.0 } else { -PI..PI }))
            .collect();
        if wrap(q[4]).abs() < 1e-3 {
            continue; // stretched elbow: both branches coincide
        }
        let (ee, phi, com) = model_pose(&robot, &q);
        let branch = arm.branch_of(&q[3..]);
        // The orientation is not an input of a 2-joint arm: any value gives the same solution.
        let sol = arm
            .ik(&ee, phi + 1.0, branch, q[2], &com)
            .expect("reachable by construction");
        for k in 0..2 {
            assert!(
                wrap(sol[k] - q[3 + k]).abs() < 1e-8,
                "joint {k}: {} vs {}",
                sol[k],
                q[3 + k]
            );
        }
        checked += 1;
    }
    assert!(checked > 290);
}

#[test]
fn numerical_ik_reaches_model_poses_and_follows_the_reference() {
    for (n, a) in [(4, 0.4), (7, 0.25)] {
        let robot = planar(n, a);
        let mut rng = ChaCha8Rng::seed_from_u64(n as u64);
        for _ in 0..200 {
            let mut q = vec![rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)];
            q.extend((0..=n).map(|_| rng.random_range(-PI..PI)));
            let (ee, phi, com) = model_pose(&robot, &q);
            let layer = layer(robot.clone(), 36, com);
            // From a reference near the pose's joints: the solution reaches the pose and stays
            // near the reference (the self-motion followed, not jumped).
            let reference: Vec<Real> = q[3..]
                .iter()
                .map(|x| x + rng.random_range(-0.05..0.05))
                .collect();
            let c = layer
                .configuration(&ee, phi, 1.0, q[2], &reference)
                .expect("a pose of the arm is reachable from a nearby reference");
            let mut full = vec![c.pose.base.x, c.pose.base.y, q[2]];
            full.extend_from_slice(&c.q);
            let (got, got_phi, got_com) = model_pose(&robot, &full);
            assert!(
                (got - ee).norm() < 1e-9 && wrap(got_phi - phi).abs() < 1e-9,
                "{n} joints: {got} vs {ee}"
            );
            assert!(
                (got_com - com).norm() < 1e-9,
                "the base follows the fixed centre of mass"
            );
            let moved = (0..n)
                .map(|k| wrap(c.q[k] - reference[k]).abs())
                .fold(0.0, Real::max);
            assert!(
                moved < 0.2,
                "{n} joints: moved {moved} rad from the reference"
            );
        }
    }
}
