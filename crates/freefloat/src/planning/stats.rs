//! What a planner run returns: the solution path, the statistics of the run, and the tree.
//! Statistic names follow OMPL's benchmark properties where one exists (`time`, `iterations`,
//! `graph states`, `solution length`, `simplified solution length`, `solution clearance`,
//! `status`, `seed`), in snake_case; see docs/plan-json.md for the full list with units.

use super::status::Status;
use crate::math::{Point2, Real};

/// Statistics of one run. Times in s, lengths in m.
#[derive(Debug, Clone, PartialEq)]
pub struct Stats {
    /// Planning wall time (s), excluding path simplification.
    pub time: Real,
    /// Time (s) at which the first exact solution was found.
    pub time_first_solution: Option<Real>,
    /// Length (m) of the first exact solution.
    pub first_solution_length: Option<Real>,
    /// Iterations (samples drawn, including goal samples and steer retries).
    pub iterations: u64,
    /// Iteration at which the first exact solution was found.
    pub iterations_first_solution: Option<u64>,
    /// States in the final graph (both trees for RRT-Connect).
    pub graph_states: usize,
    /// Edges in the final graph.
    pub graph_motions: usize,
    /// States on the returned path (its vertices, start and end included).
    pub path_states: usize,
    /// Length (m) of the returned path.
    pub solution_length: Option<Real>,
    /// Length (m) of the path after shortcutting (see [`shortcut`](super::shortcut)).
    pub simplified_solution_length: Option<Real>,
    /// Smallest distance (m) from the returned path's segments to an obstacle.
    pub solution_clearance: Option<Real>,
    /// Time (s) spent shortcutting the path.
    pub simplification_time: Real,
    /// Calls to the checker's motion (segment) test.
    pub motion_validity_checks: u64,
    /// Nearest-neighbour queries (nearest, k-nearest and radius queries each count one).
    pub nearest_neighbor_queries: u64,
    /// How the run ended.
    pub status: Status,
    /// The seed of the run's random number generator.
    pub seed: u64,
    /// Cost of the best exact solution over time: `(time s, iteration, length m)`, one entry per
    /// improvement, for the anytime planners' convergence plots.
    pub best_cost_trace: Vec<(Real, u64, Real)>,
}

/// The planner's graph at the end of a run, for plots (live states only).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TreeSnapshot {
    /// States (m).
    pub points: Vec<Point2>,
    /// Parent index of each state in `points`, `None` for a root.
    pub parents: Vec<Option<usize>>,
    /// Which tree a state belongs to (0 = grown from the start, 1 = from the goal).
    pub tree_ids: Vec<u8>,
    /// Path length (m) from the state's root as the planner stored it.
    pub costs: Vec<Real>,
}

/// The result of a planner run. `path` is empty unless the status is exact or approximate;
/// every returned path has been checked segment by segment with the exact motion test.
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// The planner's name ("rrt", "rrt_star", ...).
    pub planner: &'static str,
    /// How the run ended.
    pub status: Status,
    /// Why the start or goal was rejected, for the invalid statuses.
    pub message: Option<String>,
    /// Path vertices from the start (m).
    pub path: Vec<Point2>,
    /// The shortcut path (m).
    pub simplified_path: Vec<Point2>,
    /// Statistics.
    pub stats: Stats,
    /// The final tree(s).
    pub tree: TreeSnapshot,
}
