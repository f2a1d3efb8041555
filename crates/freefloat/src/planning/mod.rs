//! The planner interface, problems, validity checkers, termination, statuses and statistics, and the planners.
//!
//! Planning happens in the plane of the world (m, world frame): states are points (the end
//! effector's position in the paper's §3.2). A [`StateValidityChecker`] decides which points and
//! straight motions are allowed; [`World`](crate::geometry::World) is the point-robot checker and
//! a whole-arm checker plugs into the same planners later.

mod context;
mod corner_rounding;
mod nearest;
mod options;
mod path;
mod planner;
pub mod planners;
mod problem;
mod shortest_path;
mod stats;
mod status;
mod termination;
mod tree;
mod validity;

pub use context::RunContext;
pub use corner_rounding::round_corners;
pub use nearest::NearestNeighbors;
pub use options::OptionValue;
pub use path::{path_length, path_min_clearance, shortcut, validate_path, PathDefect};
pub use planner::{planner_names, Planner, PlannerConfig, PLANNER_NAMES};
pub use problem::Problem;
pub use shortest_path::{shortest_path, ShortestPath, ShortestPathOptions};
pub use stats::{Solution, Stats, TreeSnapshot};
pub use status::Status;
pub use termination::Termination;
pub use tree::{Tree, NO_PARENT};
pub use validity::StateValidityChecker;
