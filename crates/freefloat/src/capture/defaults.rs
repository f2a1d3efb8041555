//! The defaults of the capture file as a JSON object (the keys `input::CaptureInput` reads,
//! each at the value a missing key takes), so that the documentation can be tested against the
//! code instead of repeating numbers that drift (docs/capture-pipeline.md, options table).

use super::options::{CaptureOptions, OptimizationPolicy, DYNAMIC_CORNER_RADIUS_M};
use crate::trajectory::time_law::{TimeLawKind, TimeLawTiming};
use crate::layers::tracking::{ResolvedRateTask, TrackingMethod};
use serde_json::{json, Value};

/// The default of `grasp.tolerance_m` (m), also used by `read_capture`.
pub const GRASP_TOLERANCE_M: f64 = 1e-3;

/// Every optional key of the spec at its default. `tracking.corner_radius_m` depends on the
/// policy: `{"none": 0, "greedy"/"dp": DYNAMIC_CORNER_RADIUS_M}` when not given.
pub fn default_spec() -> Value {
    let o = CaptureOptions::default();
    let (duration_s, max_ee_speed_m_s) = match o.time_law.timing {
        TimeLawTiming::Duration(d) => (Some(d), None),
        TimeLawTiming::MaxEeSpeed(s) => (None, Some(s)),
    };
    json!({
        "grasp": {"tolerance_m": GRASP_TOLERANCE_M},
        "clearance": {"d_safe_m": o.clearance.d_safe_m, "k": o.clearance.k, "a": o.clearance.a, "repulsion_weight": o.clearance.repulsion_weight},
        "kinematic": {
            "orientation_samples": o.kinematic.orientation_samples,
            "min_flexibility": o.kinematic.min_flexibility,
            "manipulability_threshold": o.kinematic.manipulability_threshold,
            "flexibility_saturation": o.kinematic.flexibility_saturation,
            "manipulability_window_rad": o.kinematic.manipulability_window_rad,
        },
        "planner": {
            "name": o.planner.name(),
            "max_iterations": o.termination.max_iterations,
            "time_limit_s": o.termination.time_limit_s,
            "seed": o.seed,
        },
        "time_law": {
            "kind": match o.time_law.kind { TimeLawKind::MinJerk => "min_jerk", TimeLawKind::Trapezoidal => "trapezoidal" },
            "duration_s": duration_s,
            "max_ee_speed_m_s": max_ee_speed_m_s,
        },
        "tracking": {
            "method": match o.tracking.method { TrackingMethod::Momentum => "momentum", TrackingMethod::ResolvedRate => "resolved_rate" },
            "resolved_rate_task": match o.tracking.resolved_rate_task { ResolvedRateTask::Pose => "pose", ResolvedRateTask::Position => "position" },
            "tolerance_m": o.tracking.tolerance_m,
            "waypoint_spacing_m": o.tracking.waypoint_spacing_m,
            "corner_radius_m": match o.tracking.corner_radius_m {
                Some(r) => json!(r),
                None => json!({"none": 0.0, "greedy": DYNAMIC_CORNER_RADIUS_M, "dp": DYNAMIC_CORNER_RADIUS_M}),
            },
            "max_iterations": o.tracking.max_iterations,
        },
        "simulation": {"dt_s": o.simulation.dt_s, "sample_dt_s": o.simulation.sample_dt_s, "kp": o.simulation.kp, "kd": o.simulation.kd},
        "checker": {
            "margin_m": o.checker.margin_m,
            "delta_m": o.checker.delta_m,
            "ee_step_m": o.checker.ee_step_m,
            "max_attempts": o.checker.max_attempts,
            "attitude_prediction": if o.checker.predict_attitude { "straight_line" } else { "start" },
        },
        "optimization": {
            "policy": match o.optimization.policy { OptimizationPolicy::None => "none", OptimizationPolicy::Greedy => "greedy", OptimizationPolicy::Dp => "dp" },
            "radius_m": o.optimization.energy.radius_m,
            "samples": o.optimization.energy.samples,
            "pickup_probability": o.optimization.energy.pickup_probability,
            "max_iterations": o.optimization.energy.max_iterations,
            "tolerance": o.optimization.energy.tolerance,
            "orientation_step_rad": o.optimization.torque.orientation_step_rad,
            "orientation_steps": o.optimization.torque.orientation_steps,
            "orientation_rate_steps": o.optimization.torque.orientation_rate_steps,
            "weight_energy": o.optimization.torque.weight_energy,
            "weight_torque": o.optimization.torque.weight_torque,
            "keep_if_better": o.optimization.keep_if_better,
            "greedy_energy_band": o.optimization.greedy_energy_band,
            "greedy_lookahead": o.optimization.greedy_lookahead,
            "tree_energy": o.optimization.tree_energy,
        },
        "whole_arm_checking": o.whole_arm_checking,
        "time_limit_s": o.time_limit_s,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sections_are_objects_and_the_planner_is_the_papers() {
        let d = default_spec();
        for (key, v) in d.as_object().expect("an object") {
            assert!(
                v.is_object() || key == "whole_arm_checking" || key == "time_limit_s",
                "{key}"
            );
        }
        assert_eq!(d["planner"]["name"], "improved_rrt_star");
        assert_eq!(d["grasp"]["tolerance_m"], GRASP_TOLERANCE_M);
    }
}
