//! The JSON capture specification of the bindings (docs/capture-pipeline.md, "Binding
//! contract"): parsed into a [`CaptureProblem`] and [`CaptureOptions`]. Every missing optional key
//! takes its documented default; every bad value is an error naming the key path
//! (`clearance.d_safe_m`), the value and what is allowed. Unknown keys are errors too, so a typo
//! is not silently ignored.

use super::options::{CaptureOptions, OptimizationOptions, OptimizationPolicy};
use super::problem::{CaptureProblem, Grasp};
use crate::error::{Error, Result};
use crate::geometry::{Bounds, Obstacle};
use crate::math::{Point2, Real, Vector2};
use crate::model::{Robot, RobotSpec};
use crate::planning::{OptionValue, PlannerConfig};
use crate::trajectory::time_law::{TimeLawKind, TimeLawTiming};
use crate::trajectory::tracking::{ResolvedRateTask, TrackingMethod};
use serde_json::{Map, Value};

fn bad(path: &str, v: &Value, allowed: &str) -> Error {
    Error::invalid(path, v.to_string(), allowed)
}

fn join(path: &str, key: &str) -> String {
    if path.is_empty() {
        key.to_string()
    } else {
        format!("{path}.{key}")
    }
}

fn object<'v>(v: &'v Value, path: &str, keys: &[&str]) -> Result<&'v Map<String, Value>> {
    let m = v.as_object().ok_or_else(|| bad(path, v, "an object"))?;
    if let Some(k) = m.keys().find(|k| !keys.contains(&k.as_str())) {
        return Err(Error::invalid(
            join(path, k),
            "<unknown key>",
            format!("one of {}", keys.join(", ")),
        ));
    }
    Ok(m)
}

fn number(v: &Value, path: &str) -> Result<Real> {
    v.as_f64()
        .filter(|x| x.is_finite())
        .ok_or_else(|| bad(path, v, "a finite number"))
}

fn opt_number(m: &Map<String, Value>, path: &str, key: &str) -> Result<Option<Real>> {
    match m.get(key) {
        None | Some(Value::Null) => Ok(None),
        Some(v) => number(v, &join(path, key)).map(Some),
    }
}

fn point(v: &Value, path: &str) -> Result<Point2> {
    let a = v
        .as_array()
        .filter(|a| a.len() == 2)
        .ok_or_else(|| bad(path, v, "[x, y] (m)"))?;
    Ok(Point2::new(
        number(&a[0], &format!("{path}[0]"))?,
        number(&a[1], &format!("{path}[1]"))?,
    ))
}

fn required<'v>(m: &'v Map<String, Value>, path: &str, key: &str) -> Result<&'v Value> {
    m.get(key)
        .ok_or_else(|| Error::invalid(join(path, key), "<missing>", "a value (required key)"))
}

fn obstacle(v: &Value, path: &str) -> Result<Obstacle> {
    let m = v
        .as_object()
        .ok_or_else(|| bad(path, v, "an obstacle object with a `kind`"))?;
    let kind = required(m, path, "kind")?;
    let fields: &[&str] = match kind.as_str() {
        Some("circle") => &["kind", "center", "radius"],
        Some("rect") => &["kind", "min", "max"],
        Some("rotated_rect") => &["kind", "center", "half_extents", "angle_rad"],
        Some("polygon") => &["kind", "vertices"],
        _ => {
            return Err(bad(
                &join(path, "kind"),
                kind,
                "one of circle, rect, rotated_rect, polygon",
            ))
        }
    };
    object(v, path, fields)?;
    let p = |k: &str| -> Result<Point2> { point(required(m, path, k)?, &join(path, k)) };
    Ok(match kind.as_str() {
        Some("circle") => Obstacle::Circle {
            center: p("center")?,
            radius: number(required(m, path, "radius")?, &join(path, "radius"))?,
        },
        Some("rect") => Obstacle::Rect {
            min: p("min")?,
            max: p("max")?,
        },
        Some("rotated_rect") => {
            let h = p("half_extents")?;
            Obstacle::RotatedRect {
                center: p("center")?,
                half_extents: Vector2::new(h.x, h.y),
                angle: number(required(m, path, "angle_rad")?, &join(path, "angle_rad"))?,
            }
        }
        _ => {
            let vp = join(path, "vertices");
            let list = required(m, path, "vertices")?;
            let arr = list
                .as_array()
                .ok_or_else(|| bad(&vp, list, "a list of [x, y]"))?;
            Obstacle::Polygon {
                vertices: arr
                    .iter()
                    .enumerate()
                    .map(|(i, v)| point(v, &format!("{vp}[{i}]")))
                    .collect::<Result<_>>()?,
            }
        }
    })
}

fn obstacles(m: &Map<String, Value>, key: &str, required_key: bool) -> Result<Vec<Obstacle>> {
    let v = match m.get(key) {
        None | Some(Value::Null) if !required_key => return Ok(Vec::new()),
        None => {
            return Err(Error::invalid(
                key,
                "<missing>",
                "a list of obstacle objects",
            ))
        }
        Some(v) => v,
    };
    let arr = v
        .as_array()
        .ok_or_else(|| bad(key, v, "a list of obstacle objects"))?;
    arr.iter()
        .enumerate()
        .map(|(i, o)| obstacle(o, &format!("{key}[{i}]")))
        .collect()
}

fn option_value(v: &Value, path: &str) -> Result<OptionValue> {
    match v {
        Value::Bool(b) => Ok(OptionValue::Bool(*b)),
        Value::Number(_) => Ok(OptionValue::Number(number(v, path)?)),
        Value::String(s) => Ok(OptionValue::Text(s.clone())),
        _ => Err(bad(path, v, "a bool, number or string")),
    }
}

/// Parses the JSON specification (see the module documentation).
pub fn parse_spec(text: &str) -> Result<(CaptureProblem, CaptureOptions)> {
    let root: Value = serde_json::from_str(text)
        .map_err(|e| Error::invalid("spec_json", e.to_string(), "a JSON object"))?;
    let m = object(
        &root,
        "",
        &[
            "robot",
            "bounds",
            "obstacles_inertial",
            "obstacles_base",
            "keep_out",
            "q0",
            "grasp",
            "clearance",
            "kinematic",
            "planner",
            "time_law",
            "tracking",
            "simulation",
            "checker",
            "optimization",
            "whole_arm_checking",
            "seed",
        ],
    )?;
    let robot_v = required(m, "", "robot")?;
    let spec: RobotSpec = serde_json::from_value(robot_v.clone()).map_err(|e| {
        Error::invalid(
            "robot",
            e.to_string(),
            "a robot spec (docs/robot-format.md)",
        )
    })?;
    let robot = Robot::from_spec(&spec).map_err(prefix_robot)?;

    let bounds = match m.get("bounds") {
        None | Some(Value::Null) => None,
        Some(v) => {
            let b = object(v, "bounds", &["min", "max"])?;
            Some(Bounds::new(
                point(required(b, "bounds", "min")?, "bounds.min")?,
                point(required(b, "bounds", "max")?, "bounds.max")?,
            )?)
        }
    };
    let q0_v = required(m, "", "q0")?;
    let q0: Vec<Real> = q0_v
        .as_array()
        .ok_or_else(|| bad("q0", q0_v, "a list of numbers [x0, y0, θ0, q1..qn]"))?
        .iter()
        .enumerate()
        .map(|(i, v)| number(v, &format!("q0[{i}]")))
        .collect::<Result<_>>()?;

    let gv = required(m, "", "grasp")?;
    let gm = object(gv, "grasp", &["point", "tolerance_m", "approach_rad"])?;
    let approach_rad = match gm.get("approach_rad") {
        None | Some(Value::Null) => None,
        Some(v) => {
            let p = point(v, "grasp.approach_rad")?;
            Some([p.x, p.y])
        }
    };
    let grasp = Grasp {
        point: point(required(gm, "grasp", "point")?, "grasp.point")?,
        tolerance_m: opt_number(gm, "grasp", "tolerance_m")?
            .unwrap_or(super::defaults::GRASP_TOLERANCE_M),
        approach_rad,
    };

    let mut o = CaptureOptions::default();
    if let Some(v) = m.get("clearance") {
        let c = object(v, "clearance", &["d_safe_m", "k", "a"])?;
        if let Some(x) = opt_number(c, "clearance", "d_safe_m")? {
            o.clearance.d_safe_m = x;
        }
        if let Some(x) = opt_number(c, "clearance", "k")? {
            o.clearance.k = x;
        }
        if let Some(x) = opt_number(c, "clearance", "a")? {
            o.clearance.a = x;
        }
    }
    if let Some(v) = m.get("kinematic") {
        let k = object(
            v,
            "kinematic",
            &[
                "orientation_samples",
                "min_flexibility",
                "manipulability_threshold",
                "flexibility_saturation",
            ],
        )?;
        if let Some(x) = k.get("orientation_samples") {
            o.kinematic.orientation_samples = x
                .as_u64()
                .filter(|n| (4..=100_000).contains(n))
                .ok_or_else(|| {
                    bad(
                        "kinematic.orientation_samples",
                        x,
                        "an integer in [4, 100000]",
                    )
                })? as usize;
        }
        if let Some(x) = opt_number(k, "kinematic", "min_flexibility")? {
            o.kinematic.min_flexibility = x;
        }
        if let Some(x) = opt_number(k, "kinematic", "manipulability_threshold")? {
            o.kinematic.manipulability_threshold = x;
        }
        if let Some(x) = opt_number(k, "kinematic", "flexibility_saturation")? {
            o.kinematic.flexibility_saturation = x;
        }
    }
    if let Some(v) = m.get("planner") {
        let p = object(
            v,
            "planner",
            &["name", "options", "max_iterations", "time_limit_s"],
        )?;
        if let Some(n) = p.get("name") {
            let name = n
                .as_str()
                .ok_or_else(|| bad("planner.name", n, "a planner name"))?;
            o.planner = if name == "improved_rrt_star" {
                CaptureOptions::default_planner()
            } else {
                PlannerConfig::from_name(name)?
            };
        }
        if let Some(opts) = p.get("options") {
            let om = opts
                .as_object()
                .ok_or_else(|| bad("planner.options", opts, "an object of planner options"))?;
            for (k, val) in om {
                let path = format!("planner.options.{k}");
                o.planner
                    .set_option(k, &option_value(val, &path)?)
                    .map_err(|e| e.map_field(|_| path.clone()))?;
            }
        }
        match p.get("max_iterations") {
            None => {}
            Some(Value::Null) => o.termination.max_iterations = None,
            Some(x) => {
                o.termination.max_iterations =
                    Some(x.as_u64().filter(|n| *n > 0).ok_or_else(|| {
                        bad("planner.max_iterations", x, "an integer > 0 or null")
                    })?)
            }
        }
        match p.get("time_limit_s") {
            None => {}
            Some(Value::Null) => o.termination.time_limit_s = None,
            Some(x) => o.termination.time_limit_s = Some(number(x, "planner.time_limit_s")?),
        }
    }
    if let Some(v) = m.get("time_law") {
        let t = object(v, "time_law", &["kind", "duration_s", "max_ee_speed_m_s"])?;
        if let Some(k) = t.get("kind") {
            o.time_law.kind = match k.as_str() {
                Some("min_jerk") => TimeLawKind::MinJerk,
                Some("trapezoidal") => TimeLawKind::Trapezoidal,
                _ => return Err(bad("time_law.kind", k, "min_jerk, trapezoidal")),
            };
        }
        let d = opt_number(t, "time_law", "duration_s")?;
        let s = opt_number(t, "time_law", "max_ee_speed_m_s")?;
        o.time_law.timing = match (d, s) {
            (Some(_), Some(_)) => {
                return Err(Error::invalid(
                    "time_law",
                    "both duration_s and max_ee_speed_m_s",
                    "one of duration_s, max_ee_speed_m_s",
                ))
            }
            (Some(d), None) => TimeLawTiming::Duration(d),
            (None, Some(s)) => TimeLawTiming::MaxEeSpeed(s),
            (None, None) => o.time_law.timing,
        };
    }
    if let Some(v) = m.get("tracking") {
        let t = object(
            v,
            "tracking",
            &[
                "method",
                "tolerance_m",
                "waypoint_spacing_m",
                "max_iterations",
                "corner_radius_m",
                "resolved_rate_task",
            ],
        )?;
        if let Some(k) = t.get("method") {
            o.tracking.method = match k.as_str() {
                Some("momentum") => TrackingMethod::Momentum,
                Some("resolved_rate") => TrackingMethod::ResolvedRate,
                _ => return Err(bad("tracking.method", k, "momentum, resolved_rate")),
            };
        }
        if let Some(k) = t.get("resolved_rate_task") {
            o.tracking.resolved_rate_task = match k.as_str() {
                Some("pose") => ResolvedRateTask::Pose,
                Some("position") => ResolvedRateTask::Position,
                _ => return Err(bad("tracking.resolved_rate_task", k, "pose, position")),
            };
        }
        if let Some(x) = opt_number(t, "tracking", "tolerance_m")? {
            o.tracking.tolerance_m = x;
        }
        if let Some(x) = opt_number(t, "tracking", "waypoint_spacing_m")? {
            o.tracking.waypoint_spacing_m = x;
        }
        if let Some(x) = opt_number(t, "tracking", "corner_radius_m")? {
            o.tracking.corner_radius_m = Some(x);
        }
        if let Some(x) = t.get("max_iterations") {
            o.tracking.max_iterations = x
                .as_u64()
                .filter(|n| (1..=10_000).contains(n))
                .ok_or_else(|| bad("tracking.max_iterations", x, "an integer in [1, 10000]"))?
                as usize;
        }
    }
    if let Some(v) = m.get("simulation") {
        let s = object(v, "simulation", &["dt_s", "sample_dt_s", "kp", "kd"])?;
        if let Some(x) = opt_number(s, "simulation", "dt_s")? {
            o.simulation.dt_s = x;
        }
        if let Some(x) = opt_number(s, "simulation", "sample_dt_s")? {
            o.simulation.sample_dt_s = x;
        }
        if let Some(x) = opt_number(s, "simulation", "kp")? {
            o.simulation.kp = x;
        }
        if let Some(x) = opt_number(s, "simulation", "kd")? {
            o.simulation.kd = x;
        }
    }
    if let Some(v) = m.get("checker") {
        let c = object(
            v,
            "checker",
            &[
                "margin_m",
                "delta_m",
                "ee_step_m",
                "max_attempts",
                "attitude_prediction",
            ],
        )?;
        if let Some(x) = c.get("attitude_prediction") {
            o.checker.predict_attitude = match x.as_str() {
                Some("straight_line") => true,
                Some("start") => false,
                _ => {
                    return Err(bad(
                        "checker.attitude_prediction",
                        x,
                        "straight_line, start",
                    ))
                }
            };
        }
        if let Some(x) = opt_number(c, "checker", "margin_m")? {
            o.checker.margin_m = x;
        }
        if let Some(x) = opt_number(c, "checker", "delta_m")? {
            o.checker.delta_m = x;
        }
        if let Some(x) = opt_number(c, "checker", "ee_step_m")? {
            o.checker.ee_step_m = x;
        }
        if let Some(x) = c.get("max_attempts") {
            o.checker.max_attempts = x
                .as_u64()
                .filter(|n| (1..=100).contains(n))
                .ok_or_else(|| bad("checker.max_attempts", x, "an integer in [1, 100]"))?
                as usize;
        }
    }
    if let Some(v) = m.get("optimization") {
        optimization(v, &mut o.optimization)?;
    }
    if let Some(v) = m.get("whole_arm_checking") {
        o.whole_arm_checking = v
            .as_bool()
            .ok_or_else(|| bad("whole_arm_checking", v, "true or false"))?;
    }
    if let Some(v) = m.get("seed") {
        o.seed = v
            .as_u64()
            .ok_or_else(|| bad("seed", v, "an integer >= 0"))?;
    }
    o.validate(bounds.as_ref())?;
    let problem = CaptureProblem {
        robot,
        bounds,
        obstacles_inertial: obstacles(m, "obstacles_inertial", true)?,
        obstacles_base: obstacles(m, "obstacles_base", false)?,
        keep_out: obstacles(m, "keep_out", false)?,
        q0,
        grasp,
    };
    Ok((problem, o))
}

fn count(v: &Value, path: &str, lo: u64, hi: u64) -> Result<usize> {
    v.as_u64()
        .filter(|n| (lo..=hi).contains(n))
        .map(|n| n as usize)
        .ok_or_else(|| bad(path, v, &format!("an integer in [{lo}, {hi}]")))
}

/// The `optimization` section (docs/capture-pipeline.md, options table).
fn optimization(v: &Value, o: &mut OptimizationOptions) -> Result<()> {
    let p = "optimization";
    let m = object(
        v,
        p,
        &[
            "policy",
            "radius_m",
            "samples",
            "pickup_probability",
            "max_iterations",
            "tolerance",
            "orientation_step_rad",
            "orientation_steps",
            "orientation_rate_steps",
            "weight_energy",
            "weight_torque",
        ],
    )?;
    if let Some(x) = m.get("policy") {
        o.policy = match x.as_str() {
            Some("none") => OptimizationPolicy::None,
            Some("greedy") => OptimizationPolicy::Greedy,
            Some("dp") => OptimizationPolicy::Dp,
            _ => return Err(bad("optimization.policy", x, "none, greedy, dp")),
        };
    }
    if let Some(x) = opt_number(m, p, "radius_m")? {
        o.energy.radius_m = x;
    }
    if let Some(x) = m.get("samples") {
        o.energy.samples = count(x, "optimization.samples", 1, 1000)?;
    }
    if let Some(x) = opt_number(m, p, "pickup_probability")? {
        o.energy.pickup_probability = x;
    }
    if let Some(x) = m.get("max_iterations") {
        o.energy.max_iterations = count(x, "optimization.max_iterations", 1, 10_000)?;
    }
    if let Some(x) = opt_number(m, p, "tolerance")? {
        o.energy.tolerance = x;
    }
    if let Some(x) = opt_number(m, p, "orientation_step_rad")? {
        o.torque.orientation_step_rad = x;
    }
    if let Some(x) = m.get("orientation_steps") {
        o.torque.orientation_steps = count(x, "optimization.orientation_steps", 0, 50)?;
    }
    if let Some(x) = m.get("orientation_rate_steps") {
        o.torque.orientation_rate_steps = count(x, "optimization.orientation_rate_steps", 1, 20)?;
    }
    if let Some(x) = opt_number(m, p, "weight_energy")? {
        o.torque.weight_energy = x;
    }
    if let Some(x) = opt_number(m, p, "weight_torque")? {
        o.torque.weight_torque = x;
    }
    Ok(())
}

/// Robot errors name their field inside the robot object: prefix `robot.`.
fn prefix_robot(e: Error) -> Error {
    e.map_field(|f| format!("robot.{f}"))
}
