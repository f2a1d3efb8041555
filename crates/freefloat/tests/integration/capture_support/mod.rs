//! Shared by the capture tests: the paper robot as JSON (the numbers of robots/paper_3link.toml)
//! and the `paper_capture` problem of docs/capture-pipeline.md.
#![allow(dead_code)]

use serde_json::{json, Value};

/// robots/paper_3link.toml as the JSON object `freefloat.Robot` passes to the core.
pub fn paper_robot() -> Value {
    let link = json!({
        "mass_kg": 8.0,
        "com_m": [0.25, 0.0, 0.0],
        "inertia_kg_m2": [[0.0048, 0.0, 0.0], [0.0, 0.16906666666666667, 0.0], [0.0, 0.0, 0.16906666666666667]],
        "shape": {"kind": "capsule", "radius_m": 0.03, "length_m": 0.5, "xyz_m": [0.25, 0.0, 0.0]}
    });
    let row = |name: &str| {
        json!({
            "name": name, "a_m": 0.5, "alpha_rad": 0.0, "d_m": 0.0, "theta_rad": 0.0,
            "position_limits": [-std::f64::consts::PI, std::f64::consts::PI],
            "velocity_limit": 1.0, "torque_limit": 20.0, "link": link.clone()
        })
    };
    json!({
        "name": "paper_3link",
        "kind": "planar",
        "base": {
            "mass_kg": 200.0,
            "inertia_kg_m2": [[33.333333333333336, 0.0, 0.0], [0.0, 33.333333333333336, 0.0], [0.0, 0.0, 33.333333333333336]],
            "shape": {"kind": "box", "size_m": [1.0, 1.0, 1.0]}
        },
        "dh": {"mount_xyz_m": [0.5, 0.0, 0.0], "rows": [row("j1"), row("j2"), row("j3")]}
    })
}

/// Start joints of paper_capture (rad): end effector near (1.6, −0.8) m, arm below the x axis.
pub const Q_START: [f64; 3] = [-0.713, -0.3968, 1.0597];

/// The `paper_capture` problem as its file says it (the robot inline as a spec object).
pub fn paper_capture() -> Value {
    json!({
        "robot": paper_robot(),
        "bounds": {"min_m": [0.4, -1.2], "max_m": [2.3, 1.0]},
        "obstacles": [
            {"kind": "circle", "center": [1.3, -0.3], "radius": 0.08},
            {"kind": "circle", "center": [1.95, -0.35], "radius": 0.08},
            {"kind": "rect", "min": [1.88, 0.05], "max": [2.2, 0.45]}
        ],
        "start": {"base_xy_m": [0.0, 0.0], "base_theta_rad": 0.0, "joints_rad": Q_START},
        "grasp": {"point_m": [1.75, 0.2], "tolerance_m": 0.001, "approach_rad": null},
        "planner": {"max_iterations": 1500, "seed": 1}
    })
}

/// Exact distance (m) from a capsule (segment `a b`, radius r) to a disc (centre c, radius R),
/// by hand: point-segment distance minus both radii (negative = penetration depth).
pub fn capsule_disc(a: [f64; 2], b: [f64; 2], r: f64, c: [f64; 2], rr: f64) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = (((c[0] - a[0]) * dx + (c[1] - a[1]) * dy) / len2).clamp(0.0, 1.0);
    let (px, py) = (a[0] + t * dx - c[0], a[1] + t * dy - c[1]);
    // Signed: a capsule and a disc are a segment and a point grown by their radii, so the
    // distance minus both radii is also minus the penetration depth when they overlap.
    (px * px + py * py).sqrt() - r - rr
}

/// A planar arm of `n` links of `a` m on the paper robot's base, built like
/// robots/planar_{2,4,7}link.toml (16 kg/m links, capsules of radius 3 cm, limits ±π).
pub fn planar_robot(n: usize, a: f64) -> Value {
    let m = 16.0 * a;
    let (ixx, izz) = (
        m * (0.06f64.powi(2) * 2.0) / 12.0,
        m * (a * a + 0.06f64.powi(2)) / 12.0,
    );
    let rows: Vec<Value> = (1..=n)
        .map(|k| {
            json!({
                "name": format!("j{k}"), "a_m": a, "alpha_rad": 0.0, "d_m": 0.0, "theta_rad": 0.0,
                "position_limits": [-std::f64::consts::PI, std::f64::consts::PI],
                "velocity_limit": 1.0, "torque_limit": 20.0,
                "link": {
                    "mass_kg": m, "com_m": [a / 2.0, 0.0, 0.0],
                    "inertia_kg_m2": [[ixx, 0.0, 0.0], [0.0, izz, 0.0], [0.0, 0.0, izz]],
                    "shape": {"kind": "capsule", "radius_m": 0.03, "length_m": a, "xyz_m": [a / 2.0, 0.0, 0.0]}
                }
            })
        })
        .collect();
    let mut robot = paper_robot();
    robot["name"] = json!(format!("planar_{n}link"));
    robot["dh"]["rows"] = json!(rows);
    robot
}
