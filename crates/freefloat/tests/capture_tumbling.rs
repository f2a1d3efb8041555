//! Capture of a tumbling target (issue 14).
#![allow(clippy::unwrap_used)]

mod capture_support;

use freefloat::capture::{plan_capture, read_capture};
use serde_json::{json, Value};

fn tumbling(spin: f64, angle: f64, velocity: [f64; 2]) -> Value {
    json!({
        "robot": capture_support::paper_robot(),
        "start": {"joints_rad": capture_support::Q_START},
        "grasp": {"tolerance_m": 0.001},
        "bounds": {"min_m": [0.4, -1.2], "max_m": [2.3, 1.2]},
        "obstacles": [{"kind": "circle", "center": [1.0, -1.0], "radius": 0.08}],
        "target": {
            "center_m": [1.95, 0.25], "angle_rad": angle, "spin_rad_s": spin, "velocity_m_s": velocity,
            "grasp_point_m": [-0.3, 0.0], "grasp_direction_rad": 0.0,
            "obstacles": [
                {"kind": "rect", "min": [-0.17, -0.15], "max": [0.17, 0.15]},
                {"kind": "rect", "min": [0.17, -0.03], "max": [0.45, 0.03]},
                {"kind": "rect", "min": [0.45, -0.3], "max": [0.5, 0.3]}
            ]
        },
        "planner": {"max_iterations": 1500, "seed": 1},
        "simulation": {"dt_s": 0.005, "sample_dt_s": 0.005}
    })
}

#[test]
fn explore() {
    for (spin, angle, v) in [(0.0524, -1.6, [0.0, 0.0]), (0.0524, -1.9, [0.0, 0.0]), (-0.0524, 1.6, [0.0, 0.0]), (0.1745, -6.0, [0.0, 0.0]), (0.035, -1.4, [-0.003, 0.0])] {
        let t0 = std::time::Instant::now();
        let (p, o) = read_capture(&tumbling(spin, angle, v).to_string()).unwrap();
        let plan = plan_capture(&p, &o).unwrap();
        let s = &plan.summary;
        println!("{:.2}s spin {spin} angle {angle}:", t0.elapsed().as_secs_f64()); println!(" {:?} {} | T {} start {} rel {:?} relv {:?} sim {} {} moving {} min {}", plan.status, plan.message, s.capture_time_s, s.motion_start_s, s.capture_relative_position_m, s.capture_relative_velocity_m_s, s.sim_goal_error_m, s.sim_capture_relative_speed_m_s, s.min_clearance_moving_m, s.min_clearance_m);
    }
}
