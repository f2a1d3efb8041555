//! Capture of a tumbling target (issue 14), checked with this file's own geometry and
//! kinematics: the target's motion (rigid body, constant velocity and spin), the arm's forward
//! kinematics and its end-effector velocity, segment–box and box–box distances.

use crate::capture_support;
use freefloat::capture::{plan_capture, read_capture, CapturePlan, CaptureStatus};
use serde_json::{json, Value};
use std::sync::OnceLock;

const D_SAFE: f64 = 0.05;
/// The handle on the debris (body frame) and the debris' motion: scenarios/tumbling_debris.toml.
const GRASP_BODY: [f64; 2] = [-0.3, 0.0];
const CENTER: [f64; 2] = [1.95, 0.25];
const ANGLE0: f64 = -1.6;
const SPIN: f64 = 0.0524;
/// Body-frame boxes of the debris: its body, the boom and the panel.
const BOXES: [[f64; 4]; 3] = [[-0.17, -0.15, 0.17, 0.15], [0.17, -0.03, 0.45, 0.03], [0.45, -0.3, 0.5, 0.3]];
/// The fixed fragment (inertial): centre and radius.
const FRAGMENT: ([f64; 2], f64) = ([1.0, -1.0], 0.08);

/// scenarios/tumbling_debris.toml as the core reads it, with `spin` and `velocity`.
fn tumbling(spin: f64, velocity: [f64; 2]) -> Value {
    let boxes: Vec<Value> = BOXES
        .iter()
        .map(|b| json!({"kind": "rect", "min": [b[0], b[1]], "max": [b[2], b[3]]}))
        .collect();
    json!({
        "robot": capture_support::paper_robot(),
        "start": {"joints_rad": capture_support::Q_START},
        "grasp": {"tolerance_m": 0.001},
        "bounds": {"min_m": [0.4, -1.2], "max_m": [2.3, 1.2]},
        "obstacles": [{"kind": "circle", "center": FRAGMENT.0, "radius": FRAGMENT.1}],
        "target": {
            "center_m": CENTER, "angle_rad": ANGLE0, "spin_rad_s": spin, "velocity_m_s": velocity,
            "grasp_point_m": GRASP_BODY, "grasp_direction_rad": 0.0, "approach_tolerance_rad": 0.5,
            "capture_window_s": [0.0, 120.0], "obstacles": boxes
        },
        "planner": {"max_iterations": 1500, "seed": 1},
        "simulation": {"dt_s": 0.005, "sample_dt_s": 0.005}
    })
}

fn plan(spec: &Value) -> CapturePlan {
    let (p, o) = read_capture(&spec.to_string()).unwrap();
    plan_capture(&p, &o).unwrap()
}

/// The tumbling_debris plan, planned once for every test that looks at it.
fn debris() -> &'static CapturePlan {
    static PLAN: OnceLock<CapturePlan> = OnceLock::new();
    PLAN.get_or_init(|| plan(&tumbling(SPIN, [0.0, 0.0])))
}

fn rot(a: f64, v: [f64; 2]) -> [f64; 2] {
    let (s, c) = a.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

/// The target's pose at t: rigid body with constant spin about a centre at rest.
fn target_pose(t: f64, spin: f64) -> ([f64; 2], f64) {
    (CENTER, ANGLE0 + spin * t)
}

/// Grasp point and its velocity (ω ẑ × r) at t.
fn grasp(t: f64, spin: f64) -> ([f64; 2], [f64; 2]) {
    let (c, a) = target_pose(t, spin);
    let r = rot(a, GRASP_BODY);
    ([c[0] + r[0], c[1] + r[1]], [-spin * r[1], spin * r[0]])
}

/// The paper robot's joints and end effector for `[x0, y0, θ0, q1, q2, q3]`: mount (0.5, 0) on
/// the base, three 0.5 m links; and the end-effector velocity for `v`, differentiated by hand.
fn arm(q: &[f64], v: &[f64]) -> (Vec<[f64; 2]>, [f64; 2]) {
    let mut p = [q[0], q[1]];
    let mut vel = [v[0], v[1]];
    let mut angle = q[2];
    let mut rate = v[2];
    let mut points = Vec::new();
    for (k, len) in [0.5, 0.5, 0.5, 0.5].iter().enumerate() {
        if k > 0 {
            angle += q[2 + k];
            rate += v[2 + k];
        }
        let r = rot(angle, [*len, 0.0]);
        p = [p[0] + r[0], p[1] + r[1]];
        vel = [vel[0] - rate * r[1], vel[1] + rate * r[0]];
        points.push(p);
    }
    (points, vel)
}

fn seg_point(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let t = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
    ((a[0] + t * dx - p[0]).powi(2) + (a[1] + t * dy - p[1]).powi(2)).sqrt()
}

fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

fn segments_cross(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> bool {
    cross(a, b, c) * cross(a, b, d) <= 0.0 && cross(c, d, a) * cross(c, d, b) <= 0.0
}

fn inside(p: [f64; 2], poly: &[[f64; 2]]) -> bool {
    (0..poly.len()).all(|i| cross(poly[i], poly[(i + 1) % poly.len()], p) >= 0.0)
}

/// Distance between two convex polygons given counter-clockwise (0 when they overlap): apart,
/// it is reached at a vertex of one and an edge of the other.
fn poly_poly(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    let edges = |p: &[[f64; 2]]| (0..p.len()).map(|i| (p[i], p[(i + 1) % p.len()])).collect::<Vec<_>>();
    let (ea, eb) = (edges(a), edges(b));
    if a.iter().any(|p| inside(*p, b)) || b.iter().any(|p| inside(*p, a)) {
        return 0.0;
    }
    if ea.iter().any(|x| eb.iter().any(|y| segments_cross(x.0, x.1, y.0, y.1))) {
        return 0.0;
    }
    let mut d = f64::INFINITY;
    for p in a {
        for e in &eb {
            d = d.min(seg_point(e.0, e.1, *p));
        }
    }
    for p in b {
        for e in &ea {
            d = d.min(seg_point(e.0, e.1, *p));
        }
    }
    d
}

/// The box `[x0, y0, x1, y1]` of the target's body frame at pose (c, a), counter-clockwise.
fn placed_box(b: &[f64; 4], c: [f64; 2], a: f64) -> Vec<[f64; 2]> {
    [[b[0], b[1]], [b[2], b[1]], [b[2], b[3]], [b[0], b[3]]]
        .iter()
        .map(|v| {
            let r = rot(a, *v);
            [c[0] + r[0], c[1] + r[1]]
        })
        .collect()
}

/// Smallest distance of every body (base box 1 × 1 m, link capsules of radius 0.03 m) of `q` to
/// the target's boxes at pose (c, a) and to the fixed fragment.
fn clearance(q: &[f64], c: [f64; 2], a: f64) -> f64 {
    let (pts, _) = arm(q, &[0.0; 6]);
    let mut d = clearance_to(q, &BOXES, c, a);
    for k in 0..3 {
        d = d.min(capture_support::capsule_disc(pts[k], pts[k + 1], 0.03, FRAGMENT.0, FRAGMENT.1));
    }
    d
}

/// Smallest distance of every body of `q` to the body-frame `boxes` at pose (c, a).
fn clearance_to(q: &[f64], boxes: &[[f64; 4]], c: [f64; 2], a: f64) -> f64 {
    let (pts, _) = arm(q, &[0.0; 6]);
    let base = placed_box(&[-0.5, -0.5, 0.5, 0.5], [q[0], q[1]], q[2]);
    let mut d = f64::INFINITY;
    for b in boxes {
        let poly = placed_box(b, c, a);
        d = d.min(poly_poly(&base, &poly));
        for k in 0..3 {
            // A capsule is its segment grown by the radius: segment–polygon distance minus it.
            let seg = [pts[k], pts[k + 1]];
            let apart = poly_poly(&[seg[0], seg[1], seg[1]], &poly);
            let sd = if inside(seg[0], &poly) || inside(seg[1], &poly) {
                0.0
            } else if (0..4).any(|i| segments_cross(seg[0], seg[1], poly[i], poly[(i + 1) % 4])) {
                0.0
            } else {
                apart
            };
            d = d.min(sd - 0.03);
        }
    }
    d
}

fn row(flat: &[f64], width: usize, i: usize) -> &[f64] {
    &flat[i * width..(i + 1) * width]
}

#[test]
fn tumbling_debris_is_captured_at_the_moving_grasp_point_with_its_velocity() {
    let p = debris();
    assert_eq!(p.status, CaptureStatus::Exact, "{}", p.message);
    let tr = &p.trajectory;
    let n = tr.t.len();
    let t_cap = *tr.t.last().unwrap();
    assert!((t_cap - p.summary.capture_time_s).abs() < 1e-9);
    let (g, vg) = grasp(t_cap, SPIN);
    let (pts, v_ee) = arm(row(&tr.q, 6, n - 1), row(&tr.v, 6, n - 1));
    let ee = pts[3];
    let pos_err = ((ee[0] - g[0]).powi(2) + (ee[1] - g[1]).powi(2)).sqrt();
    let vel_err = ((v_ee[0] - vg[0]).powi(2) + (v_ee[1] - vg[1]).powi(2)).sqrt();
    assert!(pos_err <= 1e-3, "end effector {pos_err} m from the grasp point");
    assert!(vel_err <= 1e-3, "end effector {vel_err} m/s relative to the grasp point");
    // The grasp point really moves (1.6 cm/s): matching it is not matching rest.
    let speed = (vg[0].powi(2) + vg[1].powi(2)).sqrt();
    assert!((speed - SPIN * 0.3).abs() < 1e-12 && speed > 0.015);
    // The simulation of the written torques ends there too.
    let ns = p.simulation.t.len();
    let (sim_pts, sim_v) = arm(row(&p.simulation.q, 6, ns - 1), row(&p.simulation.v, 6, ns - 1));
    assert!(((sim_pts[3][0] - g[0]).powi(2) + (sim_pts[3][1] - g[1]).powi(2)).sqrt() <= 1e-3);
    assert!(((sim_v[0] - vg[0]).powi(2) + (sim_v[1] - vg[1]).powi(2)).sqrt() <= 1e-3);
    // The trace of the target in the plan is where this file's kinematics put it.
    let trace = p.target.as_ref().unwrap();
    assert_eq!(trace.pose.len(), 3 * n);
    assert!((trace.grasp[2 * (n - 1)] - g[0]).abs() < 1e-12 && (trace.grasp_velocity[2 * (n - 1) + 1] - vg[1]).abs() < 1e-12);
}

#[test]
fn tumbling_debris_keeps_d_safe_from_the_turning_debris_at_and_between_samples() {
    let p = debris();
    assert_eq!(p.status, CaptureStatus::Exact, "{}", p.message);
    let tr = &p.trajectory;
    let mut worst = f64::INFINITY;
    for i in 0..tr.t.len() {
        let (c, a) = target_pose(tr.t[i], SPIN);
        worst = worst.min(clearance(row(&tr.q, 6, i), c, a));
        if i + 1 < tr.t.len() {
            // Between samples (5 ms apart): three interpolated states, target at their time.
            for f in [0.25, 0.5, 0.75] {
                let t = tr.t[i] + f * (tr.t[i + 1] - tr.t[i]);
                let q: Vec<f64> = (0..6)
                    .map(|k| tr.q[i * 6 + k] + f * (tr.q[(i + 1) * 6 + k] - tr.q[i * 6 + k]))
                    .collect();
                let (c, a) = target_pose(t, SPIN);
                // Linear interpolation is within ~1e-6 m of the executed spline over 5 ms.
                worst = worst.min(clearance(&q, c, a) + 1e-5);
            }
        }
    }
    assert!(worst >= D_SAFE, "closest approach {worst} m < d_safe");
    assert!((p.summary.min_clearance_moving_m - worst).abs() < 0.02 || p.summary.min_clearance_moving_m >= D_SAFE);
}

#[test]
fn the_same_plan_against_the_target_frozen_at_the_start_misses_or_collides() {
    let p = debris();
    assert_eq!(p.status, CaptureStatus::Exact, "{}", p.message);
    let tr = &p.trajectory;
    let n = tr.t.len();
    // Frozen at t = 0: the grasp point never moves and the debris never turns.
    let (g0, _) = grasp(0.0, SPIN);
    let (pts, _) = arm(row(&tr.q, 6, n - 1), row(&tr.v, 6, n - 1));
    let miss = ((pts[3][0] - g0[0]).powi(2) + (pts[3][1] - g0[1]).powi(2)).sqrt();
    let (c, a) = target_pose(0.0, SPIN);
    let frozen_clearance = (0..n).map(|i| clearance(row(&tr.q, 6, i), c, a)).fold(f64::INFINITY, f64::min);
    assert!(miss > 1e-3 || frozen_clearance < D_SAFE, "miss {miss} m, clearance {frozen_clearance} m");
    // In fact it misses by the distance the handle travelled (≈ 0.3 m chord over ~100°).
    assert!(miss > 0.1, "miss {miss} m");
}

#[test]
fn a_grasp_point_that_never_enters_the_workspace_is_unreachable_with_the_reason() {
    let mut spec = tumbling(SPIN, [0.0, 0.0]);
    spec["target"]["center_m"] = json!([3.6, 0.25]);
    let p = plan(&spec);
    assert_eq!(p.status, CaptureStatus::UnreachableGoal, "{}", p.message);
    assert!(p.message.contains("never in the reachable, clear workspace") && p.message.contains("241 outside the reach annulus"), "{}", p.message);
}

#[test]
fn a_spin_too_fast_for_the_end_effector_speed_is_named() {
    // 2 rad/s: the handle moves at 0.6 m/s, six times time_law.max_ee_speed_m_s.
    let p = plan(&tumbling(2.0, [0.0, 0.0]));
    assert_eq!(p.status, CaptureStatus::LimitsViolated, "{}", p.message);
    assert!(p.message.contains("moving faster than time_law.max_ee_speed_m_s"), "{}", p.message);
}

#[test]
fn a_spin_too_fast_for_the_joint_rate_limits_is_named() {
    // The end effector may move at 0.5 m/s, but the joints only at 0.02 rad/s: following the
    // handle at 0.15 m/s (0.5 rad/s spin) needs more than the three joints can give
    // (|v_ee| <= Σ reach_k |q̇_k| < 3 × 1.5 m × 0.02 rad/s = 0.09 m/s).
    let mut spec = tumbling(0.5, [0.0, 0.0]);
    for k in 0..3 {
        spec["robot"]["dh"]["rows"][k]["velocity_limit"] = json!(0.02);
    }
    spec["time_law"] = json!({"max_ee_speed_m_s": 0.5});
    let p = plan(&spec);
    assert_eq!(p.status, CaptureStatus::LimitsViolated, "{}", p.message);
    assert!(p.message.contains("not possible within the joint rate limits") && p.message.contains("too fast for this arm"), "{}", p.message);
}

#[test]
fn moving_target_input_errors_name_the_key() {
    let err = |f: &dyn Fn(&mut Value)| {
        let mut spec = tumbling(SPIN, [0.0, 0.0]);
        f(&mut spec);
        read_capture(&spec.to_string()).unwrap_err().to_string()
    };
    let e = err(&|s| s["target"]["capture_step_s"] = json!(1e-6));
    assert!(e.contains("target.capture_step_s") && e.contains("10000"), "{e}");
    let e = err(&|s| s["grasp"]["point_m"] = json!([1.0, 0.0]));
    assert!(e.contains("grasp.point_m") && e.contains("target.grasp_point_m"), "{e}");
    let e = err(&|s| s["time_law"] = json!({"duration_s": 30.0}));
    assert!(e.contains("time_law.duration_s"), "{e}");
    let e = err(&|s| s["target"]["capture_window_s"] = json!([5.0, 1.0]));
    assert!(e.contains("target.capture_window_s"), "{e}");
    let e = err(&|s| s["target"]["obstacles"][1]["max"] = json!([0.1, 0.03]));
    assert!(e.contains("target.obstacles[1]"), "{e}");
    let e = err(&|s| s["target"]["spin"] = json!(1.0));
    assert!(e.contains("target") && e.contains("spin"), "{e}");
}

#[test]
fn the_multi_layer_stages_refine_the_moving_capture_and_it_stays_exact() {
    // optimization.policy = greedy: corner rounding, energy layer and torque layer, each proposal
    // timed by the moving-end law and kept only when exact and of lower executed objective.
    let mut spec = tumbling(SPIN, [0.0, 0.0]);
    spec["optimization"] = json!({"policy": "greedy"});
    let p = plan(&spec);
    let base = debris();
    assert_eq!(p.status, CaptureStatus::Exact, "{}", p.message);
    let names: Vec<&str> = p.stages.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["corner_rounding", "energy_layer", "torque_layer"]);
    // The same tree and capture time as the unoptimized plan (the stages run after the
    // timing), so the gate can only lower its executed objective.
    assert_eq!(p.summary.capture_time_s, base.summary.capture_time_s);
    assert!(p.summary.executed_objective <= base.summary.executed_objective * (1.0 + 1e-9), "{} vs {}", p.summary.executed_objective, base.summary.executed_objective);
    // At the capture and at every sample, by this file's geometry and kinematics.
    let tr = &p.trajectory;
    let n = tr.t.len();
    let (g, vg) = grasp(*tr.t.last().unwrap(), SPIN);
    let (pts, v_ee) = arm(row(&tr.q, 6, n - 1), row(&tr.v, 6, n - 1));
    assert!(((pts[3][0] - g[0]).powi(2) + (pts[3][1] - g[1]).powi(2)).sqrt() <= 1e-3);
    assert!(((v_ee[0] - vg[0]).powi(2) + (v_ee[1] - vg[1]).powi(2)).sqrt() <= 1e-3);
    let worst = (0..n).map(|i| {
        let (c, a) = target_pose(tr.t[i], SPIN);
        clearance(row(&tr.q, 6, i), c, a)
    }).fold(f64::INFINITY, f64::min);
    assert!(worst >= D_SAFE, "closest approach {worst} m < d_safe");
}

#[test]
fn a_static_target_plans_exactly_like_the_same_fixed_grasp_file() {
    // Spin 0, velocity 0: the grasp point and the debris' boxes as inertial obstacles.
    let mut with_target = capture_support::paper_capture();
    with_target["grasp"] = json!({"tolerance_m": 0.001});
    let obstacles = with_target["obstacles"].as_array().unwrap().clone();
    with_target["obstacles"] = json!([obstacles[0], obstacles[1]]);
    with_target["target"] = json!({
        "center_m": [2.04, 0.25], "grasp_point_m": [-0.29, -0.05], "grasp_direction_rad": 0.0,
        "approach_tolerance_rad": 3.14159,
        "obstacles": [{"kind": "rect", "min": [-0.16, -0.2], "max": [0.16, 0.2]}]
    });
    let mut fixed = capture_support::paper_capture();
    fixed["grasp"]["approach_rad"] = json!([-3.14159, 3.14159]);
    fixed["obstacles"][2] = json!({"kind": "rotated_rect", "center": [2.04, 0.25], "half_extents": [0.16, 0.2], "angle_rad": 0.0});
    let (a, b) = (plan(&with_target), plan(&fixed));
    assert_eq!(a.status, b.status, "{} | {}", a.message, b.message);
    assert_eq!(a.trajectory, b.trajectory);
    assert!(a.target.is_some() && b.target.is_none());
}

#[test]
fn a_target_drifting_against_its_grasp_direction_is_captured_on_a_shortened_final_segment() {
    // No spin, attitude 0.2 rad: the handle 0.3 m from the centre faces the arm and the grasp
    // direction points into the debris' face 0.13 m behind the handle. The debris drifts at
    // 2 mm/s against the grasp direction, so the end effector must arrive moving out of the
    // face: the full 8 cm segment upstream of the handle would end 5 cm from the face, closer
    // than d_safe + the checker's 1 cm margin for the last link there.
    let a = 0.2_f64;
    let v = [-0.002 * a.cos(), -0.002 * a.sin()];
    let mut spec = tumbling(0.0, v);
    spec["target"]["angle_rad"] = json!(a);
    let p = plan(&spec);
    assert_eq!(p.status, CaptureStatus::Exact, "{}", p.message);
    let full = 0.08;
    assert!(0.13 - full < D_SAFE + 0.01, "the layout this test is about");
    let n = p.ee_path.len();
    let seg = p.ee_path[n - 1] - p.ee_path[n - 2];
    assert!(seg.norm() > 0.0 && seg.norm() <= 0.5 * full + 1e-9, "final segment {} m", seg.norm());
    // Along the grasp point's velocity, ending at the handle where it is at the capture.
    let cross = seg.x * v[1] - seg.y * v[0];
    assert!(cross.abs() <= 1e-9 * seg.norm() && seg.x * v[0] + seg.y * v[1] > 0.0, "{seg:?}");
    let t = p.summary.capture_time_s;
    let r = rot(a, GRASP_BODY);
    let handle = [CENTER[0] + v[0] * t + r[0], CENTER[1] + v[1] * t + r[1]];
    let end = p.ee_path[n - 1];
    assert!((end.x - handle[0]).abs() < 1e-9 && (end.y - handle[1]).abs() < 1e-9, "{end:?} vs {handle:?}");
    assert!(p.summary.capture_relative_speed_m_s <= 1e-3, "{}", p.summary.capture_relative_speed_m_s);
}

/// Generated problem 72 of seed 0 (`freefloat bench capture --moving 5`): a box debris spinning at
/// −4.9°/s whose panel sweeps through the arm's start posture twice before the handle faces the arm.
const SWEEP_BOXES: [[f64; 4]; 3] = [[-0.1549, -0.1017, 0.1549, 0.1017], [0.1549, -0.03, 0.414, 0.03], [0.414, -0.1983, 0.464, 0.1983]];
const SWEEP_CENTER: [f64; 2] = [1.9612, 0.5005];
const SWEEP_ANGLE0: f64 = 3.931331;
const SWEEP_SPIN: f64 = -0.085512;

#[test]
fn a_panel_sweeping_the_resting_start_posture_is_avoided_by_waiting_away() {
    let boxes: Vec<Value> = SWEEP_BOXES.iter().map(|b| json!({"kind": "rect", "min": [b[0], b[1]], "max": [b[2], b[3]]})).collect();
    let spec = json!({
        "robot": capture_support::paper_robot(),
        "start": {"base_xy_m": [0.0, 0.0], "base_theta_rad": 0.0, "joints_rad": [0.842564, -0.172958, -0.074478]},
        "target": {"center_m": SWEEP_CENTER, "angle_rad": SWEEP_ANGLE0, "spin_rad_s": SWEEP_SPIN,
                   "grasp_point_m": [-0.2955, 0.0], "grasp_direction_rad": 0.0, "obstacles": boxes}
    });
    let p = plan(&spec);
    assert_eq!(p.status, CaptureStatus::Exact, "{}", p.message);
    assert!(p.message.contains("waiting at") && p.summary.motion_start_s == 0.0, "{}", p.message);
    let tr = &p.trajectory;
    let pose = |t: f64| (SWEEP_CENTER, SWEEP_ANGLE0 + SWEEP_SPIN * t);
    // Resting at the start posture until the capture would have been hit (this file's geometry).
    let start = row(&tr.q, 6, 0);
    let t_cap = *tr.t.last().unwrap();
    let rest = (0..=(t_cap * 10.0) as usize).map(|i| {
        let (c, a) = pose(i as f64 * 0.1);
        clearance_to(start, &SWEEP_BOXES, c, a)
    }).fold(f64::INFINITY, f64::min);
    assert!(rest < D_SAFE, "the start posture keeps {rest} m: no sweep to avoid");
    // The plan keeps d_safe at every sample, the target where it is then.
    let worst = (0..tr.t.len()).map(|i| {
        let (c, a) = pose(tr.t[i]);
        clearance_to(row(&tr.q, 6, i), &SWEEP_BOXES, c, a)
    }).fold(f64::INFINITY, f64::min);
    assert!(worst >= D_SAFE, "closest approach {worst} m < d_safe");
}

