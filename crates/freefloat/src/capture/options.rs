//! Options of the capture pipeline: one struct per layer, each with `Default`.

use crate::error::{Error, Result};
use crate::geometry::Bounds;
use crate::layers::energy_layer::EnergyOptions;
use crate::layers::torque::TorqueOptions;
use crate::layers::tracking::TrackingOptions;
use crate::layers::tree_energy::TreeEnergyOptions;
use crate::layers::{ClearanceOptions, KinematicOptions};
use crate::math::Real;
use crate::planning::planners::ImprovedRrtStarOptions;
use crate::planning::{PlannerConfig, Termination};
use crate::trajectory::plan_simulation::PlanSimulationOptions;
use crate::trajectory::time_law::TimeLawOptions;

/// Most checked configurations along one planned motion (`checker.ee_step_m`, `checker.delta_m`
/// against the diagonal of the bounds; the defaults make about 1e2 on the shipped scenarios).
pub const MAX_CHECKS_PER_MOTION: Real = 1e5;

/// Options of the whole-arm checker and of the retries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckerOptions {
    /// Extra clearance (m) kept while planning for the base-attitude prediction error; doubled
    /// after each attempt whose final trajectory violated `d_safe`.
    pub margin_m: Real,
    /// Largest body displacement (m) between checked configurations (planning and final check).
    pub delta_m: Real,
    /// Largest end-effector step (m) between IK configurations of a planned motion.
    pub ee_step_m: Real,
    /// Planning attempts before reporting `in_collision` (≥ 1).
    pub max_attempts: usize,
    /// Base-attitude prediction while planning: `straight_line` (true) or `start` (false).
    pub predict_attitude: bool,
}

impl Default for CheckerOptions {
    /// Margin 1 cm, δ = 1 cm, end-effector step 2 cm, 5 attempts (iteration budgets 1, 2, 4, 8,
    /// 16 × `planner.max_iterations`: the 4th and 5th turned 7 of the 20 failures of the
    /// 200-problem 3-joint set into exact plans and cost nothing where 3 sufficed; decisions.md),
    /// straight-line attitude prediction.
    fn default() -> Self {
        CheckerOptions {
            margin_m: 0.01,
            delta_m: 0.01,
            ee_step_m: 0.02,
            max_attempts: 5,
            predict_attitude: true,
        }
    }
}

/// Which multi-layer optimization runs after the tree (docs/decisions.md, "Multi-layer
/// optimization").
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OptimizationPolicy {
    /// None: the first feasible (canonical) configuration per node, as before issue 5.
    None,
    /// Energy layer, then the torque layer with the paper's greedy policy.
    Greedy,
    /// Energy layer, then the torque layer with the exact DP selection.
    Dp,
}

impl OptimizationPolicy {
    /// The name used in the spec and the files.
    pub fn as_str(&self) -> &'static str {
        match self {
            OptimizationPolicy::None => "none",
            OptimizationPolicy::Greedy => "greedy",
            OptimizationPolicy::Dp => "dp",
        }
    }
}

/// Corner radius (m) of the end-effector path when the dynamic layers run (policy `greedy` or
/// `dp`) and `tracking.corner_radius_m` is not given: at a corner the path's velocity direction
/// jumps, which no choice of arm configuration can follow without a torque spike
/// (docs/decisions.md, "Multi-layer optimization").
pub const DYNAMIC_CORNER_RADIUS_M: Real = 0.1;

/// A dynamic stage of the pipeline (`optimization.stages`), in pipeline order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StageKind {
    /// Corner arcs of the end-effector path.
    CornerRounding,
    /// The post-hoc energy layer on the path's vertices.
    EnergyLayer,
    /// The torque layer in trust-region rounds (greedy or DP by the policy).
    TorqueLayer,
    /// The paper's greedy policy of eqs. 15–16 as written, one pass.
    GreedyPolicy,
    /// The paper's greedy policy on the speed at each waypoint (a time warp at the same
    /// duration, [`crate::layers::greedy_timing`]).
    GreedyTiming,
}

impl StageKind {
    /// Every stage, in pipeline order.
    pub const ALL: [StageKind; 5] = [
        StageKind::CornerRounding,
        StageKind::EnergyLayer,
        StageKind::TorqueLayer,
        StageKind::GreedyPolicy,
        StageKind::GreedyTiming,
    ];
}

/// Which dynamic stages run (they run in [`StageKind::ALL`]'s order).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StageSet(u8);

impl StageSet {
    /// The set of `kinds`.
    pub fn of(kinds: &[StageKind]) -> Self {
        StageSet(kinds.iter().fold(0, |m, k| m | 1 << (*k as u8)))
    }
    /// True when `kind` runs.
    pub fn contains(&self, kind: StageKind) -> bool {
        self.0 & (1 << (kind as u8)) != 0
    }
    /// The stages that run, in pipeline order.
    pub fn kinds(&self) -> Vec<StageKind> {
        StageKind::ALL.into_iter().filter(|k| self.contains(*k)).collect()
    }
}

/// Options of the dynamic layers (spec section `optimization`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OptimizationOptions {
    /// Which optimization runs.
    pub policy: OptimizationPolicy,
    /// Energy layer.
    pub energy: EnergyOptions,
    /// Torque layer.
    pub torque: TorqueOptions,
    /// The dynamic stages when the policy is not `none` (`None`: corner rounding, energy layer,
    /// torque layer).
    pub stages: Option<StageSet>,
    /// Keep a stage's plan only when it lowers the executed objective (false: the paper's
    /// order, every stage's plan replaces the current one when it is trackable).
    pub keep_if_better: bool,
    /// The paper's energy layer as a hook of tree growth.
    pub tree_energy: TreeEnergyOptions,
    /// Eq. 15's band (relative) of the greedy policy stage before eq. 16 chooses.
    pub greedy_energy_band: Real,
    /// The greedy policy stage scores each step with its brake-and-hold continuation.
    pub greedy_lookahead: bool,
}

/// Default of `optimization.greedy_energy_band`: within 5 % of the lowest energy step the
/// torque decides (docs/decisions.md).
pub const GREEDY_ENERGY_BAND: Real = 0.05;

impl Default for OptimizationOptions {
    /// Policy `none`; each layer's defaults; the three post-hoc stages with the keep-if-better
    /// gate; no tree hook; greedy policy band 5 % with lookahead.
    fn default() -> Self {
        OptimizationOptions {
            policy: OptimizationPolicy::None,
            energy: EnergyOptions::default(),
            torque: TorqueOptions::default(),
            stages: None,
            keep_if_better: true,
            tree_energy: TreeEnergyOptions::default(),
            greedy_energy_band: GREEDY_ENERGY_BAND,
            greedy_lookahead: true,
        }
    }
}

impl OptimizationOptions {
    /// The stages that run, in pipeline order (none for policy `none`).
    pub fn stage_kinds(&self) -> Vec<StageKind> {
        if self.policy == OptimizationPolicy::None {
            return Vec::new();
        }
        self.stages
            .unwrap_or(StageSet::of(&[
                StageKind::CornerRounding,
                StageKind::EnergyLayer,
                StageKind::TorqueLayer,
            ]))
            .kinds()
    }

    /// Checks the options of the paper's stages; errors name the key.
    fn validate_paper(&self) -> Result<()> {
        if self.tree_energy.enabled {
            self.tree_energy.validate()?;
        }
        if !(self.greedy_energy_band.is_finite() && self.greedy_energy_band >= 0.0) {
            return Err(Error::invalid(
                "optimization.greedy_energy_band",
                self.greedy_energy_band,
                "a finite fraction >= 0",
            ));
        }
        Ok(())
    }
}

/// Every option of [`plan_capture`](super::plan_capture).
#[derive(Debug, Clone, PartialEq)]
pub struct CaptureOptions {
    /// Obstacle-clearance layer.
    pub clearance: ClearanceOptions,
    /// Kinematic layer.
    pub kinematic: KinematicOptions,
    /// The tree-expanding planner.
    pub planner: PlannerConfig,
    /// When the planner stops.
    pub termination: Termination,
    /// Time law.
    pub time_law: TimeLawOptions,
    /// Free-floating tracking.
    pub tracking: TrackingOptions,
    /// Simulation.
    pub simulation: PlanSimulationOptions,
    /// Whole-arm checker and retries.
    pub checker: CheckerOptions,
    /// Energy and torque layers.
    pub optimization: OptimizationOptions,
    /// Check links and base while planning (false = the Fig. 23b ablation).
    pub whole_arm_checking: bool,
    /// Seed of every random choice.
    pub seed: u64,
    /// Wall-time limit of the whole capture (s; `None` = none): a stage that starts past it
    /// stops the capture with `timeout`.
    pub time_limit_s: Option<Real>,
}

impl CaptureOptions {
    /// The default planner: the paper's improved RRT* ([`ImprovedRrtStarOptions::paper`],
    /// without the adaptive goal bias, informed sampling and pruning, which were tuned on 2D
    /// worlds and not yet measured on captures) with a 0.1 m step (exploring nodes at 0.1, 0.2,
    /// 0.3 m; detailed step 2.5 cm). Scenario options may switch them on.
    pub fn default_planner() -> PlannerConfig {
        PlannerConfig::ImprovedRrtStar(ImprovedRrtStarOptions {
            step: 0.1,
            ..ImprovedRrtStarOptions::paper()
        })
    }
}

impl Default for CaptureOptions {
    /// Each layer's default; planner: [`CaptureOptions::default_planner`], 450 iterations and no
    /// wall-time limit (a time limit would make the tree, and so the plan, depend on the
    /// machine's load: same seed, same plan; `time_limit_s` bounds the whole capture instead);
    /// whole-arm checking on; seed 0.
    fn default() -> Self {
        CaptureOptions {
            clearance: ClearanceOptions::default(),
            kinematic: KinematicOptions::default(),
            planner: Self::default_planner(),
            termination: Termination {
                time_limit_s: None,
                max_iterations: Some(450),
                first_solution: false,
                cost_threshold: None,
            },
            time_law: TimeLawOptions::default(),
            tracking: TrackingOptions::default(),
            simulation: PlanSimulationOptions::default(),
            checker: CheckerOptions::default(),
            optimization: OptimizationOptions::default(),
            whole_arm_checking: true,
            seed: 0,
            time_limit_s: None,
        }
    }
}

impl CaptureOptions {
    /// Checks every option; errors name the key path. `bounds` is the EE sampling region the
    /// planner's options are checked against (a step must be ≥ 1e-4 × its diagonal); when it is
    /// not known yet (derived from the reach later), that check waits for the second call.
    pub fn validate(&self, bounds: Option<&Bounds>) -> Result<()> {
        self.clearance.validate()?;
        self.kinematic.validate()?;
        self.time_law.validate()?;
        self.tracking.validate()?;
        self.simulation.validate()?;
        self.optimization.energy.validate()?;
        self.optimization.torque.validate()?;
        self.optimization.validate_paper()?;
        self.termination
            .validate()
            .map_err(|e| e.map_field(|f| format!("planner.{f}")))?;
        if let Some(bounds) = bounds {
            // Checks per planned motion: an edge can be as long as the bounds' diagonal.
            let diag = (bounds.max - bounds.min).norm();
            for (key, step) in [
                ("checker.ee_step_m", self.checker.ee_step_m),
                ("checker.delta_m", self.checker.delta_m),
            ] {
                let count = diag / step;
                if step > 0.0 && !(count <= MAX_CHECKS_PER_MOTION) {
                    return Err(Error::invalid(
                        key,
                        step,
                        format!(
                            "a step of at least {:.3e} m: a motion across the {diag:.3} m bounds \
                             would take {count:.1e} checks; the limit is {MAX_CHECKS_PER_MOTION:.0e}",
                            diag / MAX_CHECKS_PER_MOTION
                        ),
                    ));
                }
            }
            self.planner
                .planner()
                .validate(bounds)
                .map_err(|e| e.map_field(|f| format!("planner.options.{f}")))?;
        }
        let c = &self.checker;
        for (k, v) in [
            ("checker.margin_m", c.margin_m),
            ("checker.delta_m", c.delta_m),
            ("checker.ee_step_m", c.ee_step_m),
        ] {
            let ok = v.is_finite()
                && if k == "checker.margin_m" {
                    v >= 0.0
                } else {
                    v > 0.0
                };
            if !ok {
                return Err(Error::invalid(
                    k,
                    v,
                    "a finite distance (> 0 m; margin >= 0 m)",
                ));
            }
        }
        if let Some(t) = self.time_limit_s.filter(|t| !(t.is_finite() && *t > 0.0)) {
            return Err(Error::invalid("time_limit_s", t, "a finite time > 0 s"));
        }
        if c.max_attempts == 0 || c.max_attempts > 100 {
            return Err(Error::invalid(
                "checker.max_attempts",
                c.max_attempts,
                "an integer in [1, 100]",
            ));
        }
        Ok(())
    }
}
