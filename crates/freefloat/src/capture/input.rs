//! A capture problem as its file says it (docs/scenario-format.md, "Capture scenarios"), read by
//! serde under the file's own key names: unknown keys are errors, absent keys take their
//! defaults. Reading checks syntax and types only; every range check is in
//! [`CaptureProblem::validate`] and [`CaptureOptions::validate`], so a value is judged in one
//! place whichever way it arrives (file, Python, Rust). The robot is a robot spec object (the
//! Python package resolves a robot file path into one before calling the core).

use super::options::{
    CaptureOptions, CheckerOptions, OptimizationOptions, OptimizationPolicy, StageKind, StageSet,
};
use crate::layers::tree_energy::TreeEnergyOptions;
use super::problem::{CaptureProblem, Grasp};
use crate::error::{Error, Result};
use crate::geometry::{Bounds, Obstacle};
use crate::layers::energy_layer::EnergyOptions;
use crate::layers::torque::TorqueOptions;
use crate::layers::{ClearanceOptions, KinematicOptions};
use crate::math::{Point2, Real};
use crate::model::{Robot, RobotSpec};
use crate::planning::{OptionValue, PlannerConfig};
use crate::trajectory::plan_simulation::PlanSimulationOptions;
use crate::trajectory::time_law::{TimeLawKind, TimeLawOptions, TimeLawTiming};
use crate::layers::tracking::TrackingOptions;
use serde::Deserialize;
use std::collections::BTreeMap;

/// `[start]`: the start configuration; the base starts at rest (zero momentum).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartSection {
    /// Base centre of mass (m, inertial).
    #[serde(default)]
    pub base_xy_m: [Real; 2],
    /// Base attitude (rad, inertial).
    #[serde(default)]
    pub base_theta_rad: Real,
    /// Joint angles (rad).
    pub joints_rad: Vec<Real>,
}

/// `[grasp]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GraspSection {
    /// Grasp point (m, inertial); required without a `[target]`, which otherwise carries it.
    #[serde(default)]
    pub point_m: Option<[Real; 2]>,
    /// Largest final distance from the grasp point (m); absent: 1 mm.
    #[serde(default)]
    pub tolerance_m: Option<Real>,
    /// Allowed end-effector orientations `[min, max]` at the grasp (rad, inertial).
    #[serde(default)]
    pub approach_rad: Option<[Real; 2]>,
}

/// `[bounds]`: the end-effector sampling region (m, inertial).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundsSection {
    /// Lower-left corner (m).
    pub min_m: [Real; 2],
    /// Upper-right corner (m).
    pub max_m: [Real; 2],
}

/// `[planner]`: the tree-expanding planner, its options and limits, and the seed.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlannerSection {
    /// Planner name; absent: the improved RRT* with capture's 0.1 m step.
    pub name: Option<String>,
    /// Seed of every random choice of the capture.
    pub seed: u64,
    /// Iteration limit; absent: 450; `null` (JSON only): none.
    #[serde(deserialize_with = "nullable")]
    pub max_iterations: Option<Option<u64>>,
    /// Planner time limit (s); absent: 5 s; `null` (JSON only): none.
    #[serde(deserialize_with = "nullable")]
    pub time_limit_s: Option<Option<Real>>,
    /// The planner's own options (docs/scenario-format.md).
    pub options: BTreeMap<String, OptionValue>,
}

/// `[time_law]`: the kind and one of duration or peak end-effector speed.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TimeLawSection {
    /// `min_jerk` (absent) or `trapezoidal`.
    pub kind: Option<TimeLawKind>,
    /// Duration (s).
    pub duration_s: Option<Real>,
    /// Peak end-effector speed (m/s); absent with no duration: 0.1 m/s.
    pub max_ee_speed_m_s: Option<Real>,
}

/// `checker.attitude_prediction`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AttitudePrediction {
    /// After a straight joint motion from the start.
    StraightLine,
    /// The start attitude.
    Start,
}

/// `[checker]`.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CheckerSection {
    /// See [`CheckerOptions::margin_m`].
    pub margin_m: Real,
    /// See [`CheckerOptions::delta_m`].
    pub delta_m: Real,
    /// See [`CheckerOptions::ee_step_m`].
    pub ee_step_m: Real,
    /// See [`CheckerOptions::max_attempts`].
    pub max_attempts: usize,
    /// See [`CheckerOptions::predict_attitude`].
    pub attitude_prediction: AttitudePrediction,
}

impl Default for CheckerSection {
    fn default() -> Self {
        let c = CheckerOptions::default();
        CheckerSection {
            margin_m: c.margin_m,
            delta_m: c.delta_m,
            ee_step_m: c.ee_step_m,
            max_attempts: c.max_attempts,
            attitude_prediction: if c.predict_attitude {
                AttitudePrediction::StraightLine
            } else {
                AttitudePrediction::Start
            },
        }
    }
}

/// `[optimization]`: the policy and the energy and torque layers' options in one flat table.
#[derive(Debug, Clone, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct OptimizationSection {
    /// `none`, `greedy` or `dp`.
    pub policy: OptimizationPolicy,
    /// Energy layer: sampling disc radius (m).
    pub radius_m: Real,
    /// Energy layer: samples per iteration.
    pub samples: usize,
    /// Energy layer: pickup probability.
    pub pickup_probability: Real,
    /// Energy layer: iterations per vertex.
    pub max_iterations: usize,
    /// Energy layer: relative convergence tolerance.
    pub tolerance: Real,
    /// Torque layer (and the energy layer's orientations): lattice step h (rad).
    pub orientation_step_rad: Real,
    /// Torque layer: window M steps on each side.
    pub orientation_steps: usize,
    /// Torque layer: largest change R steps per waypoint.
    pub orientation_rate_steps: usize,
    /// Weight of the kinetic energy (1/J).
    pub weight_energy: Real,
    /// Weight of the squared torques (1/(N² m² s)).
    pub weight_torque: Real,
    /// The dynamic stages (any of corner_rounding, energy_layer, torque_layer, greedy_policy,
    /// greedy_timing;
    /// they run in that order); absent: the first three.
    pub stages: Option<Vec<StageKind>>,
    /// Keep a stage's plan only when it lowers the executed objective.
    pub keep_if_better: bool,
    /// The paper's energy layer as a tree-growth hook.
    pub tree_energy: TreeEnergyOptions,
    /// Eq. 15's band of the greedy policy stage (relative).
    pub greedy_energy_band: Real,
    /// The greedy policy stage's brake-and-hold lookahead.
    pub greedy_lookahead: bool,
}

impl Default for OptimizationSection {
    fn default() -> Self {
        let (e, t) = (EnergyOptions::default(), TorqueOptions::default());
        OptimizationSection {
            policy: OptimizationPolicy::None,
            radius_m: e.radius_m,
            samples: e.samples,
            pickup_probability: e.pickup_probability,
            max_iterations: e.max_iterations,
            tolerance: e.tolerance,
            orientation_step_rad: t.orientation_step_rad,
            orientation_steps: t.orientation_steps,
            orientation_rate_steps: t.orientation_rate_steps,
            weight_energy: t.weight_energy,
            weight_torque: t.weight_torque,
            stages: None,
            keep_if_better: true,
            tree_energy: TreeEnergyOptions::default(),
            greedy_energy_band: super::options::GREEDY_ENERGY_BAND,
            greedy_lookahead: true,
        }
    }
}

/// A key that is absent (`None`), `null` (`Some(None)`) or a value.
fn nullable<'de, D, T>(d: D) -> std::result::Result<Option<Option<T>>, D::Error>
where
    D: serde::Deserializer<'de>,
    T: Deserialize<'de>,
{
    Option::<T>::deserialize(d).map(Some)
}

fn yes() -> bool {
    true
}

/// A whole capture file (with the robot as a spec object).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaptureInput {
    /// Scenario name (not used by the planner).
    #[serde(default)]
    pub name: String,
    /// Free text (not used by the planner).
    #[serde(default)]
    pub description: String,
    /// The robot (docs/robot-format.md).
    pub robot: RobotSpec,
    /// `[start]`.
    pub start: StartSection,
    /// `[grasp]` (optional with a `[target]`, which carries the grasp point).
    #[serde(default)]
    pub grasp: GraspSection,
    /// `[target]`: the moving target body (issue 14); absent: the grasp point is fixed.
    #[serde(default)]
    pub target: Option<super::target::TargetSection>,
    /// `[bounds]`; absent: a square around the system centre of mass.
    #[serde(default)]
    pub bounds: Option<BoundsSection>,
    /// `[[obstacles]]`, inertial frame.
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
    /// `[[base_obstacles]]`, base frame.
    #[serde(default)]
    pub base_obstacles: Vec<Obstacle>,
    /// `[[keep_out]]`, end-effector keep-out zones, inertial frame.
    #[serde(default)]
    pub keep_out: Vec<Obstacle>,
    /// `[clearance]`.
    #[serde(default)]
    pub clearance: ClearanceOptions,
    /// `[kinematic]`.
    #[serde(default)]
    pub kinematic: KinematicOptions,
    /// `[planner]`.
    #[serde(default)]
    pub planner: PlannerSection,
    /// `[time_law]`.
    #[serde(default)]
    pub time_law: TimeLawSection,
    /// `[tracking]`.
    #[serde(default)]
    pub tracking: TrackingOptions,
    /// `[simulation]`.
    #[serde(default)]
    pub simulation: PlanSimulationOptions,
    /// `[checker]`.
    #[serde(default)]
    pub checker: CheckerSection,
    /// `[optimization]`.
    #[serde(default)]
    pub optimization: OptimizationSection,
    /// false: only the end effector is checked while planning (the Fig. 23b ablation).
    #[serde(default = "yes")]
    pub whole_arm_checking: bool,
    /// Wall-time limit of the whole capture (s): every stage stops with `timeout` past it.
    #[serde(default)]
    pub time_limit_s: Option<Real>,
}

/// Reads a capture file given as JSON (the robot as a spec object) into a validated problem
/// and options. Errors name the key path (`tracking.max_iterations`), the value and what is
/// allowed.
pub fn read_capture(json: &str) -> Result<(CaptureProblem, CaptureOptions)> {
    let de = &mut serde_json::Deserializer::from_str(json);
    let input: CaptureInput = serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        Error::invalid(
            if path == "." { "capture".into() } else { path },
            e.inner(),
            "the capture file format (docs/scenario-format.md)",
        )
    })?;
    input.into_parts()
}

impl CaptureInput {
    /// The problem and the options, both validated.
    pub fn into_parts(self) -> Result<(CaptureProblem, CaptureOptions)> {
        let options = self.options()?;
        let robot = Robot::from_spec(&self.robot).map_err(|e| e.map_field(|f| format!("robot.{f}")))?;
        let pt = |p: [Real; 2]| Point2::new(p[0], p[1]);
        let bounds = match &self.bounds {
            None => None,
            Some(b) => Some(
                Bounds::new(pt(b.min_m), pt(b.max_m))
                    .map_err(|e| e.map_field(|f| format!("bounds.{f}")))?,
            ),
        };
        let s = &self.start;
        let mut q0 = vec![s.base_xy_m[0], s.base_xy_m[1], s.base_theta_rad];
        q0.extend(&s.joints_rad);
        let target = match self.target {
            Some(t) => Some(t.into_target()?),
            None => None,
        };
        let (point, approach_rad) = super::target::grasp_of(
            self.grasp.point_m,
            self.grasp.approach_rad,
            target.as_ref(),
            &options,
        )?;
        let problem = CaptureProblem {
            robot,
            bounds,
            obstacles_inertial: self.obstacles,
            obstacles_base: self.base_obstacles,
            keep_out: self.keep_out,
            q0,
            grasp: Grasp {
                point,
                tolerance_m: self.grasp.tolerance_m.unwrap_or(super::defaults::GRASP_TOLERANCE_M),
                approach_rad,
            },
            target,
        };
        problem.validate(&options)?;
        options.validate(problem.bounds.as_ref())?;
        Ok((problem, options))
    }

    fn options(&self) -> Result<CaptureOptions> {
        let mut o = CaptureOptions::default();
        let p = &self.planner;
        if let Some(name) = &p.name {
            if name != "improved_rrt_star" {
                o.planner = PlannerConfig::from_name(name)
                    .map_err(|e| e.map_field(|_| "planner.name".into()))?;
            }
        }
        for (k, v) in &p.options {
            let path = format!("planner.options.{k}");
            o.planner
                .set_option(k, v)
                .map_err(|e| e.map_field(|_| path.clone()))?;
        }
        if let Some(n) = p.max_iterations {
            o.termination.max_iterations = n;
        }
        if let Some(t) = p.time_limit_s {
            o.termination.time_limit_s = t;
        }
        o.seed = p.seed;
        let t = &self.time_law;
        o.time_law = TimeLawOptions {
            kind: t.kind.unwrap_or(o.time_law.kind),
            timing: match (t.duration_s, t.max_ee_speed_m_s) {
                (Some(_), Some(_)) => {
                    return Err(Error::invalid(
                        "time_law",
                        "both duration_s and max_ee_speed_m_s",
                        "duration_s or max_ee_speed_m_s, not both",
                    ))
                }
                (Some(d), None) => TimeLawTiming::Duration(d),
                (None, Some(v)) => TimeLawTiming::MaxEeSpeed(v),
                (None, None) => o.time_law.timing,
            },
        };
        o.clearance = self.clearance;
        o.kinematic = self.kinematic;
        o.tracking = self.tracking;
        o.simulation = self.simulation;
        let c = &self.checker;
        o.checker = CheckerOptions {
            margin_m: c.margin_m,
            delta_m: c.delta_m,
            ee_step_m: c.ee_step_m,
            max_attempts: c.max_attempts,
            predict_attitude: c.attitude_prediction == AttitudePrediction::StraightLine,
        };
        let m = &self.optimization;
        o.optimization = OptimizationOptions {
            policy: m.policy,
            energy: EnergyOptions {
                radius_m: m.radius_m,
                samples: m.samples,
                pickup_probability: m.pickup_probability,
                max_iterations: m.max_iterations,
                tolerance: m.tolerance,
                ..EnergyOptions::default()
            },
            torque: TorqueOptions {
                orientation_step_rad: m.orientation_step_rad,
                orientation_steps: m.orientation_steps,
                orientation_rate_steps: m.orientation_rate_steps,
                weight_energy: m.weight_energy,
                weight_torque: m.weight_torque,
            },
            stages: m.stages.as_deref().map(StageSet::of),
            keep_if_better: m.keep_if_better,
            tree_energy: m.tree_energy,
            greedy_energy_band: m.greedy_energy_band,
            greedy_lookahead: m.greedy_lookahead,
        };
        o.whole_arm_checking = self.whole_arm_checking;
        o.time_limit_s = self.time_limit_s;
        Ok(o)
    }
}
