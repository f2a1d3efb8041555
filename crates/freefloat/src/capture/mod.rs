//! Capture planning (paper §4–5, Figs. 8, 11–15, 23): a collision-free motion that brings the end
//! effector of the free-floating arm to the grasp point, through the layers of the paper —
//! tree expanding (improved RRT* on the end-effector point, [`crate::planning`]), obstacle
//! clearance and kinematic layers ([`crate::layers`]), then free-floating tracking, time law,
//! inverse dynamics, simulation and the exact final check ([`crate::trajectory`]).
//!
//! See docs/capture-pipeline.md for the pipeline, the options and their defaults, and the
//! handling of the base drift.

mod attempt;
mod candidate;
mod context;
mod defaults;
mod input;
mod maps;
mod moving_check;
mod moving_connect;
mod moving_plan;
mod moving_stages;
mod moving_wait;
mod options;
mod outcome;
mod plan;
mod problem;
mod reachability;
mod refine;
mod result;
mod stages;
mod summary;
mod target;
mod timed;
mod view;

pub use defaults::default_spec;
pub use maps::{
    check_trajectory, energy_map, kinematic_maps, EnergyMap, KinematicMaps, TrajectoryCheck,
};
pub use options::{
    CaptureOptions, CheckerOptions, OptimizationOptions, OptimizationPolicy,
    DYNAMIC_CORNER_RADIUS_M,
};
pub use attempt::{dynamic_stages, Stage};
pub use context::Context;
pub use outcome::{Outcome, Stop};
pub use plan::{check_staged, plan_capture, plan_variants, CaptureRun};
pub use stages::tree_growth::TreeCache;
pub use view::StageView;
pub use problem::{CaptureProblem, Grasp};
pub use target::{Target, TargetSection, TargetState, TargetTrace};
pub use moving_check::{check_moving_between, check_moving_samples, MovingCheck};
pub use reachability::{goal_reachability, GoalReach, ATTITUDE_SCAN};
pub(crate) use reachability::at_predicted_attitude as reachability_at_predicted;
pub use refine::{StageReport, MIN_RELATIVE_GAIN};
pub use result::{CapturePlan, CaptureStatus, CaptureSummary, Timings, TreeOutput};
pub use input::{read_capture, CaptureInput};
