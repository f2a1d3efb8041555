//! The dynamic layers (issue 5): the energy of eq. 13 through H*, the minimum-energy joint rate,
//! the energy layer's guarantees, and the optimization policies in the pipeline.
#![allow(clippy::unwrap_used)]

use crate::capture_support;

use crate::capture_support::{paper_capture, Q_START};
use freefloat::capture::{plan_capture, read_capture, CapturePlan, CaptureStatus};
use freefloat::geometry::{Bounds, Obstacle};
use freefloat::layers::arm_checker::ArmCheckerSettings;
use freefloat::layers::energy::{min_energy_rate, system_energy, PathFrame};
use freefloat::layers::energy_layer::{energy_layer, EnergyInput, EnergyOptions};
use freefloat::layers::path_energy::{model_vertices, PathModel, VertexStates};
use freefloat::layers::planar_arm::wrap;
use freefloat::layers::tracking::{track, Tracked, TrackingOptions};
use freefloat::layers::{
    ArmChecker, ArmObstacles, ClearanceOptions, Joints, KinematicLayer, KinematicOptions, PlanarArm,
};
use freefloat::math::{Point2, Real, Vector2, Vector3};
use freefloat::model::{generalized_jacobian, kinetic_energy, Data, Robot, RobotSpec};
use freefloat::planning::StateValidityChecker;
use freefloat::trajectory::plan_simulation::{
    sample_trajectory, zero_momentum_velocity, Reference,
};
use freefloat::trajectory::time_law::{TimeLaw, TimeLawOptions};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{json, Value};

fn paper() -> Robot {
    let spec: RobotSpec = serde_json::from_value(capture_support::paper_robot()).unwrap();
    Robot::from_spec(&spec).unwrap()
}

fn random_state(rng: &mut ChaCha8Rng) -> (Vec<Real>, [Real; 3]) {
    let q: Vec<Real> = vec![
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-3.0..3.0),
        rng.random_range(-3.0..3.0),
        rng.random_range(-3.0..3.0),
        rng.random_range(-3.0..3.0),
    ];
    let qd = std::array::from_fn(|_| rng.random_range(-1.0..1.0));
    (q, qd)
}

#[test]
fn energy_through_the_generalized_inertia_equals_the_body_sum_of_eq_13() {
    let robot = paper();
    let mut data = Data::new(&robot);
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..100 {
        let (q, qd) = random_state(&mut rng);
        let t = system_energy(&robot, &mut data, &q, &qd).unwrap();
        // Eq. 13 body by body (validated against Pinocchio) with the zero-momentum base twist.
        let v = zero_momentum_velocity(&robot, &mut data, &q, &qd).unwrap();
        let sum = kinetic_energy(&robot, &mut data, &q, &v).unwrap();
        assert!((t - sum).abs() <= 1e-10 * sum.max(1e-6), "{t} vs {sum}");
        assert!(t > 0.0);
    }
}

#[test]
fn minimum_energy_rate_produces_the_velocity_and_beats_every_other_rate_that_does() {
    let robot = paper();
    let mut data = Data::new(&robot);
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let mut checked = 0;
    while checked < 100 {
        let (q, _) = random_state(&mut rng);
        let v = Vector2::new(rng.random_range(-0.2..0.2), rng.random_range(-0.2..0.2));
        let Some(m) = min_energy_rate(&robot, &mut data, &q, &v).unwrap() else {
            continue;
        };
        generalized_jacobian(&robot, &mut data, &q).unwrap();
        let rows: [Vector3; 2] = std::array::from_fn(|r| {
            Vector3::new(data.jstar[(r, 0)], data.jstar[(r, 1)], data.jstar[(r, 2)])
        });
        if rows[0].cross(&rows[1]).norm() < 1e-3 {
            continue; // near-singular: the null space is ill-defined numerically
        }
        let rate = Vector3::new(m.rate[0], m.rate[1], m.rate[2]);
        // It produces v (the end-effector point velocity of the generalized Jacobian) ...
        assert!(
            (rows[0].dot(&rate) - v.x).abs() < 1e-10 && (rows[1].dot(&rate) - v.y).abs() < 1e-10
        );
        // ... its energy is ½ q̇ᵀ H* q̇ ...
        let e = system_energy(&robot, &mut data, &q, &m.rate).unwrap();
        assert!((e - m.energy).abs() <= 1e-10 * e.max(1e-9));
        // ... and every other rate with the same end-effector velocity costs more.
        let null = rows[0].cross(&rows[1]).normalize();
        for _ in 0..10 {
            let alpha = rng.random_range(-0.5..0.5);
            let other = rate + null * alpha;
            assert!((rows[0].dot(&other) - v.x).abs() < 1e-9);
            let eo = system_energy(&robot, &mut data, &q, &[other.x, other.y, other.z]).unwrap();
            assert!(eo >= m.energy - 1e-12, "{eo} < {}", m.energy);
        }
        checked += 1;
    }
}

fn run(spec: &Value) -> CapturePlan {
    let (problem, options) = read_capture(&spec.to_string()).expect("valid spec");
    plan_capture(&problem, &options).expect("no input error")
}

/// The kinematic layer of paper_capture (the spec of [`paper_capture`]).
fn paper_layer() -> KinematicLayer {
    let robot = paper();
    let arm = PlanarArm::from_robot(&robot).unwrap();
    let obstacles = vec![
        Obstacle::Circle {
            center: Point2::new(1.3, -0.3),
            radius: 0.08,
        },
        Obstacle::Circle {
            center: Point2::new(1.95, -0.35),
            radius: 0.08,
        },
        Obstacle::Rect {
            min: Point2::new(1.88, 0.05),
            max: Point2::new(2.2, 0.45),
        },
    ];
    let com = Point2::origin() + arm.com_offset(0.0, &Q_START);
    KinematicLayer::new(
        robot,
        ArmObstacles::new(obstacles, vec![]).unwrap(),
        KinematicOptions::default(),
        com,
    )
    .unwrap()
}

/// The checker of the pipeline's first attempt on paper_capture (docs/capture-pipeline.md
/// defaults).
fn paper_checker(layer: &KinematicLayer) -> ArmChecker<'_> {
    let arm = &layer.arm;
    let start = arm.pose(Point2::origin(), 0.0, &Q_START);
    ArmChecker::new(
        layer,
        ArmCheckerSettings {
            bounds: Bounds::new(Point2::new(0.4, -1.2), Point2::new(2.3, 1.0)).unwrap(),
            keep_out: vec![],
            clearance: ClearanceOptions::default(),
            theta_pred: 0.0,
            predict_attitude: true,
            margin_m: 0.01,
            delta_m: 0.01,
            ee_step_m: 0.02,
            whole_arm: true,
            start: start.ee,
            q_start: Joints::from_slice(&Q_START),
            phi_start: start.phi,
            branch: arm.branch_of(&Q_START),
            grasp: Point2::new(1.75, 0.2),
            grasp_tolerance_m: 0.001,
            approach_rad: None,
            tree_energy: freefloat::layers::tree_energy::TreeEnergyOptions::default(),
            branch_switch: false,
        },
    )
    .unwrap()
}

/// Distance the tracking keeps at its waypoints on paper_capture (d_safe + δ).
fn tracking_threshold() -> Real {
    ClearanceOptions::default().d_safe_m + 0.01
}

/// The pipeline's tracking of `path` with the checker's canonical vertex orientations, and what
/// it executed at the vertices.
fn tracked_start(checker: &ArmChecker<'_>, path: &[Point2]) -> (Tracked, VertexStates) {
    let layer = checker.layer();
    let start_phi = checker.settings().phi_start;
    let phis: Vec<Real> = path
        .iter()
        .map(|p| checker.node(p).map(|c| c.phi).unwrap_or(start_phi))
        .collect();
    let tracked = track(
        layer,
        path,
        &phis,
        checker.settings().branch,
        &Q_START,
        0.0,
        Some(tracking_threshold()),
        None,
        &TrackingOptions::default(),
    )
    .unwrap()
    .unwrap();
    assert!(tracked.converged);
    let states = VertexStates::from_tracking(path, &tracked);
    (tracked, states)
}

#[test]
#[allow(clippy::needless_range_loop)] // i indexes the path and both energy tables
fn the_energy_layer_never_raises_a_vertex_energy_and_keeps_the_path_valid() {
    // A vertex's energy is the modelled ∫ T dt of the whole path (a move changes both segments
    // at the vertex and the path's length, so the whole path is what it is judged by).
    let plan = run(&paper_capture());
    assert_eq!(plan.status, CaptureStatus::Exact);
    let path = plan.ee_path_kinematic.clone();
    assert!(path.len() >= 3, "{path:?}");
    let layer = paper_layer();
    let checker = paper_checker(&layer);
    let (_, states) = tracked_start(&checker, &path);
    let input = EnergyInput {
        path: &path,
        states: &states,
        threshold: tracking_threshold(),
        time_law: TimeLawOptions::default(),
    };
    let mut model = PathModel::new(
        &layer,
        checker.settings().branch,
        tracking_threshold(),
        TimeLawOptions::default(),
    );
    let initial = model
        .path_energy(&model_vertices(&path, &states).unwrap())
        .unwrap();
    let mut lowered = false;
    for seed in 0..4 {
        let out = energy_layer(&checker, &input, &EnergyOptions::default(), seed).unwrap();
        let n = path.len();
        assert_eq!(out.path[0], path[0]);
        assert_eq!(out.path[n - 1], path[n - 1]);
        assert_eq!(out.energy_before[1], initial);
        for i in 1..n - 1 {
            let (b, a) = (out.energy_before[i], out.energy_after[i]);
            assert!(
                b.is_finite() && a.is_finite() && a <= b,
                "vertex {i}: {b} -> {a}"
            );
            // Each vertex starts from the path the previous one left.
            if i + 1 < n - 1 {
                assert!((out.energy_before[i + 1] - a).abs() <= 1e-12 * a, "{i}");
            }
            // Each accepted move stays in the 5 cm disc around the current vertex.
            assert!((out.path[i] - path[i]).norm() <= 0.05 * out.moves as Real + 1e-12);
            if out.path[i] != path[i] || wrap(out.phis[i] - states.phis[i]).abs() > 1e-12 {
                assert!(a < b);
            }
        }
        // The layer's bookkeeping is the model of the path it returns.
        let returned = VertexStates {
            phis: out.phis.clone(),
            ..states.clone()
        };
        let last = out.energy_after[n - 2];
        let again = model
            .path_energy(&model_vertices(&out.path, &returned).unwrap())
            .unwrap();
        assert!((again - last).abs() <= 1e-9 * last, "{again} vs {last}");
        lowered |= last < initial * (1.0 - 1e-3);
        for p in &out.path {
            assert!(checker.is_valid(p));
        }
        for w in out.path.windows(2) {
            assert!(checker.is_motion_valid(&w[0], &w[1]), "{:?}", w);
        }
        // Deterministic for a seed.
        let again = energy_layer(&checker, &input, &EnergyOptions::default(), seed).unwrap();
        assert_eq!(
            (&again.path, &again.phis, again.moves),
            (&out.path, &out.phis, out.moves)
        );
        let bits = |v: &[Real]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&again.energy_after), bits(&out.energy_after));
    }
    assert!(
        lowered,
        "the energy layer never lowered the modelled energy"
    );
}

#[test]
fn the_path_rate_and_energy_equal_finite_differences_of_the_ik_along_the_path() {
    // Independently of J*: configurations by the analytic IK at points and orientations along a
    // straight end-effector motion, the base attitude by integrating the zero-momentum reaction
    // along the joint motion (fixed point), the energy as eq. 13's body sum.
    let layer = paper_layer();
    let arm = &layer.arm;
    let branch = arm.branch_of(&Q_START);
    let mut data = Data::new(&layer.robot);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut checked = 0;
    while checked < 20 {
        let q0 = [
            rng.random_range(-1.5..1.5),
            rng.random_range(0.4..2.2) * branch,
            rng.random_range(-1.5..1.5),
        ];
        let theta0 = rng.random_range(-0.5..0.5);
        let pose = arm.pose_com(&layer.com, theta0, &q0);
        let ang: Real = rng.random_range(0.0..std::f64::consts::TAU);
        let dir = Vector2::new(ang.cos(), ang.sin());
        let turn = rng.random_range(-2.0..2.0);
        let full = freefloat::layers::kinematic::full_q(&pose, &q0);
        let Some(frame) = PathFrame::at(&layer.robot, &mut data, &full).unwrap() else {
            continue;
        };
        if frame.manipulability < 0.05 {
            continue;
        }
        const H: Real = 1e-5;
        let mut scratch = layer.data();
        let mut at = |sign: Real| -> Option<Joints> {
            let p = pose.ee + dir * (sign * H);
            let phi = pose.phi + sign * H * turn;
            let mut theta = theta0;
            let mut q = Joints::from_slice(&q0);
            for _ in 0..20 {
                q = arm.ik(&p, phi, branch, theta, &layer.com)?;
                q = arm.within_limits(&q, &q0).unwrap_or(q);
                theta = theta0 + layer.attitude_change(&mut scratch, &q0, &q);
            }
            Some(q)
        };
        let (Some(qp), Some(qm)) = (at(1.0), at(-1.0)) else {
            continue;
        };
        let fd: [Real; 3] = std::array::from_fn(|k| (qp[k] - qm[k]) / (2.0 * H));
        let rate = frame.joint_rate(&dir, turn);
        let scale = fd.iter().map(|x| x.abs()).fold(1.0, Real::max);
        for k in 0..3 {
            assert!(
                (rate[k] - fd[k]).abs() <= 1e-5 * scale,
                "{rate:?} vs {fd:?}"
            );
        }
        let v = zero_momentum_velocity(&layer.robot, &mut data, &full, &fd).unwrap();
        let body_sum = kinetic_energy(&layer.robot, &mut data, &full, &v).unwrap();
        let e = frame.energy(&dir, turn);
        assert!((e - body_sum).abs() <= 1e-5 * body_sum, "{e} vs {body_sum}");
        checked += 1;
    }
}

#[test]
fn the_modelled_energy_of_a_tracked_path_is_its_executed_kinetic_energy_integral() {
    // The energy layer's model against what tracking, the time law and sampling execute: the
    // trapezoid of the kinetic energy (eq. 13, body sum) along the sampled trajectory.
    let plan = run(&paper_capture());
    let path = plan.ee_path_kinematic.clone();
    let layer = paper_layer();
    let checker = paper_checker(&layer);
    let (tracked, states) = tracked_start(&checker, &path);
    let law_options = TimeLawOptions::default();
    let reference = Reference {
        arm: &layer,
        spline: tracked.spline.clone(),
        s: tracked.s.clone(),
        theta0: tracked.theta0.clone(),
        dtheta0_ds: tracked.dtheta0_ds.clone(),
        law: TimeLaw::new(*tracked.s.last().unwrap(), &law_options).unwrap(),
        warp: None,
    };
    let traj = sample_trajectory(&reference, 0.005).unwrap();
    let robot = &layer.robot;
    let (nq, nv) = (robot.nq(), robot.nv());
    let mut data = Data::new(robot);
    let energy: Vec<Real> = (0..traj.t.len())
        .map(|i| {
            let q = &traj.q[i * nq..(i + 1) * nq];
            kinetic_energy(robot, &mut data, q, &traj.v[i * nv..(i + 1) * nv]).unwrap()
        })
        .collect();
    let executed: Real = (1..traj.t.len())
        .map(|i| 0.5 * (traj.t[i] - traj.t[i - 1]) * (energy[i] + energy[i - 1]))
        .sum();
    let mut model = PathModel::new(
        &layer,
        checker.settings().branch,
        tracking_threshold(),
        law_options,
    );
    let modelled = model
        .path_energy(&model_vertices(&path, &states).unwrap())
        .unwrap();
    assert!(executed > 0.1, "{executed}");
    // Measured 0.3 %: the spline's smoothing of the rate jumps at the vertices is not modelled.
    assert!(
        (modelled - executed).abs() <= 0.02 * executed,
        "model {modelled} vs executed {executed}"
    );
}

#[test]
fn policy_none_is_the_default_pipeline_and_reports_no_optimization() {
    let default = run(&paper_capture());
    let mut spec = paper_capture();
    spec["optimization"] = json!({"policy": "none", "radius_m": 0.2});
    let none = run(&spec);
    assert_eq!(none.status, CaptureStatus::Exact);
    assert_eq!(none.trajectory, default.trajectory);
    assert_eq!(none.ee_path, default.ee_path);
    assert_eq!(none.ee_path_kinematic, none.ee_path);
    assert_eq!(none.summary.peak_tau_nm, default.summary.peak_tau_nm);
    assert!(none.summary.torque_objective.is_nan() && none.summary.greedy_objective.is_nan());
    assert_eq!(none.summary.energy_layer_moves, 0);
    assert_eq!(none.timings.energy, 0.0);
    assert_eq!(none.timings.torque, 0.0);
}

#[test]
fn greedy_and_dp_plans_are_exact_and_dp_reaches_at_most_the_greedy_objective() {
    for policy in ["greedy", "dp"] {
        let mut spec = paper_capture();
        spec["optimization"] = json!({ "policy": policy });
        let plan = run(&spec);
        assert_eq!(
            plan.status,
            CaptureStatus::Exact,
            "{policy}: {}",
            plan.message
        );
        assert!(plan.collisions.is_empty());
        assert!(plan.summary.goal_error_m <= 1e-3);
        let s = &plan.summary;
        assert!(s.torque_objective.is_finite() && s.torque_objective > 0.0);
        // The torque layer's lattice holds the profile it starts from (offset 0 at every
        // waypoint, the tracked configurations, even where tracking kept less than the
        // checker's threshold), so its model of that plan is finite, and the exact DP over the
        // lattice cannot choose worse than keeping it.
        let torque = plan.stages.iter().find(|r| r.name == "torque_layer").unwrap();
        assert!(torque.model_before.is_finite(), "{policy}: {torque:?}");
        if policy == "dp" {
            assert!(s.torque_objective <= s.greedy_objective + 1e-12 * s.greedy_objective);
            assert!(torque.model_after <= torque.model_before, "{torque:?}");
        } else {
            assert!(s.greedy_objective.is_nan());
        }
        assert!(plan.timings.energy > 0.0 && plan.timings.torque > 0.0);
        // The same seed gives the same plan.
        assert_eq!(run(&spec).trajectory, plan.trajectory);
    }
}

#[test]
fn bad_optimization_values_name_the_key_path() {
    for (key, value, field) in [
        ("policy", json!("fastest"), "optimization.policy"),
        ("radius_m", json!(-1.0), "optimization.radius_m"),
        ("samples", json!(0), "optimization.samples"),
        (
            "pickup_probability",
            json!(1.5),
            "optimization.pickup_probability",
        ),
        (
            "orientation_steps",
            json!(99),
            "optimization.orientation_steps",
        ),
        ("weight_torque", json!(-2.0), "optimization.weight_torque"),
        ("typo", json!(1), "optimization.typo"),
    ] {
        let mut spec = paper_capture();
        spec["optimization"] = json!({ key: value });
        let err = read_capture(&spec.to_string()).unwrap_err().to_string();
        assert!(err.contains(field), "{key}: {err}");
    }
}

#[test]
fn the_greedy_timing_model_is_the_executed_motion_and_its_choice_lowers_all_three() {
    // The greedy timing (eqs. 15-16 on the speed at each waypoint) against what the time warp
    // executes: its model τ = A s̈ + B ṡ² at the unchanged profile against the free-floating
    // inverse dynamics of the sampled trajectory (the oracle), and its choice, executed, against
    // the unwarped motion on the same path and duration.
    use freefloat::layers::greedy_timing::TimingModel;
    let plan = run(&paper_capture());
    let layer = paper_layer();
    let checker = paper_checker(&layer);
    let (tracked, _) = tracked_start(&checker, &plan.ee_path_kinematic);
    let make = |warp| Reference {
        arm: &layer,
        spline: tracked.spline.clone(),
        s: tracked.s.clone(),
        theta0: tracked.theta0.clone(),
        dtheta0_ds: tracked.dtheta0_ds.clone(),
        law: TimeLaw::new(*tracked.s.last().unwrap(), &TimeLawOptions::default()).unwrap(),
        warp,
    };
    let metrics = |r: &Reference<'_>| {
        let traj = sample_trajectory(r, 0.005).unwrap();
        let n = layer.robot.n_joints();
        let nv = layer.robot.nv();
        let peak = traj.tau.iter().fold(0.0, |m: Real, x| m.max(x.abs()));
        let sq: Vec<Real> = traj.tau.chunks(n).map(|t| t.iter().map(|x| x * x).sum()).collect();
        let integral: Real = (1..traj.t.len())
            .map(|i| 0.5 * (traj.t[i] - traj.t[i - 1]) * (sq[i] + sq[i - 1]))
            .sum();
        let omega = traj.v.chunks(nv).fold(0.0, |m: Real, v| m.max(v[2].abs()));
        (peak, integral, omega, *traj.t.last().unwrap(), traj.s.clone())
    };
    let plain = make(None);
    let model = TimingModel::new(&plain, 1.0, 1.0).unwrap();
    let unchanged = model.metrics(&vec![1.0; model.knots().len()]).unwrap();
    let (peak, integral, omega, duration, _) = metrics(&plain);
    for (m, x) in [(unchanged.peak_tau, peak), (unchanged.tau_squared, integral), (unchanged.peak_omega, omega)] {
        // The model's grid (4 points between waypoints) against 5 ms samples.
        assert!((m - x).abs() <= 0.03 * x, "model {m} vs executed {x}");
    }
    let choice = model.choose();
    // Its own objective: never above the unchanged profile's, and all three lower when it moves.
    assert!(choice.score <= 1.0 + 1e-12, "{}", choice.score);
    let warp = choice.warp.clone().expect("paper_capture's path has speed to redistribute");
    assert!(choice.after.peak_tau < choice.before.peak_tau);
    assert!(choice.after.tau_squared < choice.before.tau_squared);
    assert!(choice.after.peak_omega < choice.before.peak_omega);
    let (p2, i2, o2, d2, s2) = metrics(&make(Some(warp)));
    assert!((d2 - duration).abs() < 1e-9, "the warp keeps the duration: {d2} vs {duration}");
    assert!(s2.windows(2).all(|w| w[1] >= w[0]) && (s2.last().unwrap() - tracked.s.last().unwrap()).abs() < 1e-9);
    assert!(p2 < peak && i2 < integral && o2 < omega, "executed {p2} {i2} {o2} vs {peak} {integral} {omega}");
}

#[test]
fn the_manipulability_preference_keeps_the_nearest_orientation_away_from_singularities() {
    // With the preference on, a node whose nearest feasible orientation is comfortably regular
    // (manipulability ≥ 5× the threshold) keeps it; only near a singularity does the node move
    // to the best orientation of the window.
    use freefloat::layers::kinematic::PREFERENCE_NEAR_SINGULAR;
    let plain = paper_layer();
    let mut preferring = paper_layer();
    preferring.options.manipulability_window_rad = 0.35;
    let (a, b) = (paper_checker(&plain), paper_checker(&preferring));
    let mut data = plain.data();
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let limit = PREFERENCE_NEAR_SINGULAR * plain.options.manipulability_threshold;
    let (mut kept, mut near, mut moved) = (0, 0, 0);
    // Points in the bounds, half of them near the arm's full reach (where it is near stretched).
    let base = plain.arm.pose(Point2::origin(), 0.0, &Q_START).base;
    let (_, reach) = plain.arm.reach_annulus();
    for i in 0..600 {
        let p = if i % 2 == 0 {
            Point2::new(rng.random_range(0.4..2.3), rng.random_range(-1.2..1.0))
        } else {
            let (r, a): (Real, Real) = (rng.random_range(0.85..1.0) * reach, rng.random_range(-1.0..1.0));
            base + Vector2::new(r * a.cos(), r * a.sin())
        };
        let (Ok(ca), Ok(cb)) = (a.node(&p), b.node(&p)) else {
            continue;
        };
        let m = plain.candidate_manipulability(&mut data, &ca);
        if m >= limit {
            assert_eq!(ca.phi, cb.phi, "a regular node keeps its orientation at {p:?}");
            kept += 1;
        } else {
            near += 1;
            if ca.phi != cb.phi {
                moved += 1;
            }
        }
    }
    assert!(kept > 100, "{kept} regular nodes");
    // Near-singular nearest orientations are rare here (measured: 1 in 325 feasible nodes, none
    // away from full reach): the preference seldom acts; where it does, it may move the node.
    assert!(near < kept / 20, "{near} near-singular of {kept}; moved {moved}");
}
