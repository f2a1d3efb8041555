//! What [`plan_capture`](super::plan_capture) returns.

use crate::layers::trajectory_check::Collision;
use crate::layers::PruneReason;
use crate::math::{Point2, Real};
use crate::trajectory::plan_simulation::{PlanSimulation, Trajectory};

/// How a capture planning run ended (outcomes, not errors).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CaptureStatus {
    /// A trajectory that ends at the grasp and passed the exact whole-arm check.
    Exact,
    /// The grasp point is outside the reachable workspace (found before any search).
    UnreachableGoal,
    /// The start configuration is closer than `d_safe` to an obstacle.
    InvalidStart,
    /// The planner ended without reaching the grasp (or the grasp has no feasible configuration).
    NoSolution,
    /// The planner hit its time limit without reaching the grasp.
    Timeout,
    /// The tracking layer could not put the end effector on the waypoints within the tolerance.
    TrackingFailed,
    /// The final trajectory violates `d_safe` or the joint limits (see `collisions`).
    InCollision,
    /// The final trajectory is clear but breaks a joint rate or torque limit.
    LimitsViolated,
    /// The trajectory, or the forward simulation of its torques, ends farther from the grasp
    /// point than `grasp.tolerance_m`.
    ToleranceNotReached,
    /// The end effector starts within `grasp.tolerance_m` of the grasp point: nothing to plan.
    AlreadyAtGoal,
}

impl CaptureStatus {
    /// The name used in the bindings and files.
    pub fn as_str(&self) -> &'static str {
        match self {
            CaptureStatus::Exact => "exact",
            CaptureStatus::UnreachableGoal => "unreachable_goal",
            CaptureStatus::InvalidStart => "invalid_start",
            CaptureStatus::NoSolution => "no_solution",
            CaptureStatus::Timeout => "timeout",
            CaptureStatus::TrackingFailed => "tracking_failed",
            CaptureStatus::InCollision => "in_collision",
            CaptureStatus::LimitsViolated => "limits_violated",
            CaptureStatus::ToleranceNotReached => "tolerance_not_reached",
            CaptureStatus::AlreadyAtGoal => "already_at_goal",
        }
    }
}

/// Wall time (s) of each layer.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Timings {
    /// Tree growth (planner time minus the clearance and kinematic checks inside it).
    pub tree: Real,
    /// Obstacle-clearance layer: end-effector and whole-arm distance checks while planning.
    pub clearance: Real,
    /// Kinematic layer: inverse kinematics, flexibility, manipulability while planning.
    pub kinematic: Real,
    /// Energy layer (local search on the path vertices; eqs. 13–14).
    pub energy: Real,
    /// Torque layer (candidate tables and greedy/DP selection; eqs. 15–16), without the
    /// re-tracking it asks for (counted in `tracking`).
    pub torque: Real,
    /// Free-floating tracking.
    pub tracking: Real,
    /// Time law and sampling of the trajectory (including the final exact check).
    pub time_law: Real,
    /// Inverse dynamics (torques).
    pub dynamics: Real,
    /// Forward simulation.
    pub simulation: Real,
    /// Everything.
    pub total: Real,
}

/// The planner's tree.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct TreeOutput {
    /// Node positions (m, inertial).
    pub nodes: Vec<Point2>,
    /// Parent of each node (−1 for the root).
    pub parents: Vec<i64>,
    /// Order in which nodes were added (0 = root); see docs/capture-pipeline.md.
    pub iteration: Vec<i64>,
}

/// Summary numbers. Quantities of stages that did not run are NaN (counts 0, flags false).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CaptureSummary {
    /// Final end effector (trajectory) to grasp point (m).
    pub goal_error_m: Real,
    /// Final simulated end effector to grasp point (m).
    pub sim_goal_error_m: Real,
    /// Smallest body–obstacle distance over the trajectory samples (m).
    pub min_clearance_m: Real,
    /// Largest eq. 12 repulsion on any body over the trajectory samples (N), `F(min_clearance_m)`.
    pub peak_repulsion_n: Real,
    /// Peak |q̇| per joint (rad/s).
    pub peak_joint_rate_rad_s: Vec<Real>,
    /// Peak |τ| per joint (N m).
    pub peak_tau_nm: Vec<Real>,
    /// Peak |θ̇0| (rad/s).
    pub peak_base_omega_rad_s: Real,
    /// Peak base centre-of-mass speed (m/s).
    pub peak_base_speed_m_s: Real,
    /// θ0(T) − θ0(0) (rad).
    pub base_attitude_change_rad: Real,
    /// |x0(T) − x0(0)| (m).
    pub base_displacement_m: Real,
    /// Planner iterations (last attempt).
    pub iterations: u64,
    /// Planning attempts made.
    pub attempts: usize,
    /// Margin (m) used by the last attempt.
    pub margin_m: Real,
    /// Planned end-effector path length (m).
    pub path_length_m: Real,
    /// Trajectory duration (s).
    pub duration_s: Real,
    /// Tracking passes (momentum) or steps (resolved rate).
    pub tracking_iterations: usize,
    /// Largest waypoint end-effector error (m).
    pub max_waypoint_error_m: Real,
    /// Largest simulated-vs-reference end-effector distance (m).
    pub max_sim_ee_error_m: Real,
    /// Smallest manipulability at the waypoints (m²).
    pub min_manipulability_m2: Real,
    /// Every peak joint rate within its limit.
    pub joint_rate_limits_ok: bool,
    /// Every peak torque within its limit.
    pub torque_limits_ok: bool,
    /// Largest |L(t) − L(0)| in the simulation (kg m²/s).
    pub angular_momentum_drift: Real,
    /// Largest |P(t) − P(0)| in the simulation (kg m/s).
    pub linear_momentum_drift: Real,
    /// Per joint, time-RMS of q̇ over the trajectory samples (rad/s).
    pub rms_joint_rate_rad_s: Vec<Real>,
    /// Per joint, peak |q̈| (rad/s²).
    pub peak_joint_acc_rad_s2: Vec<Real>,
    /// Per joint, time-RMS of q̈ (rad/s²).
    pub rms_joint_acc_rad_s2: Vec<Real>,
    /// Per joint, time-RMS of τ (N m).
    pub rms_tau_nm: Vec<Real>,
    /// `∫ ‖τ‖² dt` over the trajectory, trapezoid rule on the samples (N² m² s).
    pub torque_squared_integral_n2m2s: Real,
    /// The torque layer's own objective of its choice in the first round that found a sequence
    /// (finite differences on the waypoints; NaN for policy `none` or when no round found one).
    pub torque_objective: Real,
    /// For policy `dp`: the objective the greedy policy reaches on the same candidate sets
    /// (NaN otherwise).
    pub greedy_objective: Real,
    /// Changes the energy layer accepted (a vertex moved or re-oriented; 0 for policy `none`).
    pub energy_layer_moves: usize,
    /// `∫ (w_E T + w_τ ‖τ‖²) dt` of the returned trajectory (the dynamic layers' objective on
    /// the executed motion, weights of `optimization`; any policy).
    pub executed_objective: Real,
    /// Radius of the corner arcs tried or applied (m; 0 = none).
    pub corner_radius_m: Real,
    /// Moving target (issue 14; NaN / empty otherwise): the capture time (s).
    pub capture_time_s: Real,
    /// End effector minus grasp point at capture (m, inertial, `[x, y]`).
    pub capture_relative_position_m: Vec<Real>,
    /// End-effector velocity minus grasp-point velocity at capture (m/s, inertial, `[x, y]`).
    pub capture_relative_velocity_m_s: Vec<Real>,
    /// |capture_relative_velocity_m_s| (m/s).
    pub capture_relative_speed_m_s: Real,
    /// The same for the forward simulation of the torques (m/s).
    pub sim_capture_relative_speed_m_s: Real,
    /// Speed of the grasp point at capture (m/s).
    pub grasp_speed_m_s: Real,
    /// End-effector orientation at capture minus the grasp direction (rad, wrapped).
    pub capture_approach_error_rad: Real,
    /// Smallest body distance to the target's (moving) obstacles over the samples (m).
    pub min_clearance_moving_m: Real,
    /// The motion rests until this time, then moves until the capture (s).
    pub motion_start_s: Real,
}

impl Default for CaptureSummary {
    fn default() -> Self {
        let nan = Real::NAN;
        CaptureSummary {
            goal_error_m: nan,
            sim_goal_error_m: nan,
            min_clearance_m: nan,
            peak_repulsion_n: nan,
            peak_joint_rate_rad_s: Vec::new(),
            peak_tau_nm: Vec::new(),
            peak_base_omega_rad_s: nan,
            peak_base_speed_m_s: nan,
            base_attitude_change_rad: nan,
            base_displacement_m: nan,
            iterations: 0,
            attempts: 0,
            margin_m: nan,
            path_length_m: nan,
            duration_s: nan,
            tracking_iterations: 0,
            max_waypoint_error_m: nan,
            max_sim_ee_error_m: nan,
            min_manipulability_m2: nan,
            joint_rate_limits_ok: false,
            torque_limits_ok: false,
            angular_momentum_drift: nan,
            linear_momentum_drift: nan,
            rms_joint_rate_rad_s: Vec::new(),
            peak_joint_acc_rad_s2: Vec::new(),
            rms_joint_acc_rad_s2: Vec::new(),
            rms_tau_nm: Vec::new(),
            torque_squared_integral_n2m2s: nan,
            torque_objective: nan,
            greedy_objective: nan,
            energy_layer_moves: 0,
            executed_objective: nan,
            corner_radius_m: 0.0,
            capture_time_s: nan,
            capture_relative_position_m: Vec::new(),
            capture_relative_velocity_m_s: Vec::new(),
            capture_relative_speed_m_s: nan,
            sim_capture_relative_speed_m_s: nan,
            grasp_speed_m_s: nan,
            capture_approach_error_rad: nan,
            min_clearance_moving_m: nan,
            motion_start_s: nan,
        }
    }
}

/// The result of a capture planning run. Arrays are empty where a stage did not run.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CapturePlan {
    /// Outcome.
    pub status: CaptureStatus,
    /// Human-readable explanation.
    pub message: String,
    /// Per-layer wall times (s).
    pub timings: Timings,
    /// The planner's tree (last attempt).
    pub tree: TreeOutput,
    /// Rejected points with the reason (last attempt).
    pub pruned: Vec<(Point2, PruneReason)>,
    /// Planned end-effector path vertices (m, inertial), after the energy layer when it ran.
    pub ee_path: Vec<Point2>,
    /// The path of the tree and kinematic layers before the energy layer (m, inertial); the same
    /// as `ee_path` for policy `none` (Fig. 17).
    pub ee_path_kinematic: Vec<Point2>,
    /// Joint waypoints `[x0, y0, θ0, q]` (rows of nq).
    pub waypoints_q: Vec<Real>,
    /// End-effector error at each waypoint (m).
    pub waypoints_ee_error: Vec<Real>,
    /// The timed trajectory at the output sample rate.
    pub trajectory: Trajectory,
    /// Smallest body–obstacle distance at each trajectory sample (m).
    pub trajectory_min_clearance: Vec<Real>,
    /// The simulation of the full dynamics.
    pub simulation: PlanSimulation,
    /// Smallest body–obstacle distance at each simulation sample (m).
    pub simulation_min_clearance: Vec<Real>,
    /// Violations of `d_safe` (empty on success).
    pub collisions: Vec<Collision>,
    /// Summary.
    pub summary: CaptureSummary,
    /// What each dynamic stage did, in order (empty for policy `none`).
    pub stages: Vec<StageReport>,
    /// The target at each trajectory row (`None` without a `[target]`).
    pub target: Option<super::target::TargetTrace>,
}

impl CapturePlan {
    /// A plan with only a status and a message.
    pub fn outcome(status: CaptureStatus, message: String) -> CapturePlan {
        CapturePlan {
            status,
            message,
            timings: Timings::default(),
            tree: TreeOutput::default(),
            pruned: Vec::new(),
            ee_path: Vec::new(),
            ee_path_kinematic: Vec::new(),
            waypoints_q: Vec::new(),
            waypoints_ee_error: Vec::new(),
            trajectory: Trajectory::default(),
            trajectory_min_clearance: Vec::new(),
            simulation: PlanSimulation::default(),
            simulation_min_clearance: Vec::new(),
            collisions: Vec::new(),
            summary: CaptureSummary::default(),
            stages: Vec::new(),
            target: None,
        }
    }
}

/// What one stage of the pipeline did: the one record summaries, the compare table and the
/// report read.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StageReport {
    /// `corner_rounding`, `energy_layer`, `torque_layer`.
    pub name: String,
    /// Executed objective of the plan the stage started from.
    pub objective_before: Real,
    /// Executed objective of the stage's plan: its kept proposal's, or its first proposal's
    /// when none was kept (NaN when it proposed nothing trackable).
    pub objective_after: Real,
    /// The stage's plan replaced the current one.
    pub kept: bool,
    /// What it did, in words ("arcs of 0.1 m", "3 vertex move(s)", "2 round(s) kept").
    pub detail: String,
    /// Wall time of the stage (s), re-tracking and scoring included.
    pub time_s: Real,
    /// The stage's own model's objective of the plan it started from (NaN: the stage has no
    /// model, e.g. corner rounding).
    pub model_before: Real,
    /// Its own model's objective of its (first) proposal (NaN: no model or no proposal).
    pub model_after: Real,
    /// Executed metrics of the plan before the stage.
    pub metrics_before: StageMetrics,
    /// Executed metrics of the plan after it (equal to `metrics_before` when nothing was kept).
    pub metrics_after: StageMetrics,
    /// Executed metrics of its first proposal (NaN when it proposed nothing trackable).
    pub metrics_proposed: StageMetrics,
}

/// The executed metrics a stage changes, from a candidate's sampled trajectory (the same
/// numbers the final summary reports for the plan that is kept).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StageMetrics {
    /// Executed objective `∫ (w_E T + w_τ ‖τ‖²) dt`.
    pub objective: Real,
    /// Largest |τ| over the joints (N m).
    pub peak_tau_nm: Real,
    /// `∫ ‖τ‖² dt` (N² m² s).
    pub torque_squared_integral_n2m2s: Real,
    /// Largest |ω0| of the base (rad/s).
    pub peak_base_omega_rad_s: Real,
}
