//! The one planner interface, the configuration enum that names every planner, and the shared
//! run pipeline: input checks, start/goal statuses, growing, exact path verification,
//! shortcutting and statistics.

use super::context::RunContext;
use super::options::OptionValue;
use super::path::{path_length, path_min_clearance, shortcut, validate_path};
use super::planners::{
    ImprovedRrtStar, ImprovedRrtStarOptions, LazyRrt, LazyRrtOptions, Rrt, RrtConnect,
    RrtConnectOptions, RrtOptions, RrtStar, RrtStarOptions,
};
use super::problem::Problem;
use super::stats::{Solution, Stats, TreeSnapshot};
use super::status::Status;
use super::termination::Termination;
use super::validity::StateValidityChecker;
use crate::error::{Error, Result};
use crate::geometry::Bounds;
use crate::math::Point2;
use std::time::Instant;

/// What a planner's growth phase hands back to the shared pipeline.
#[derive(Debug, Default)]
pub struct Growth {
    /// The best exact path (start to goal region), if one was found.
    pub exact: Option<Vec<Point2>>,
    /// A path to the state closest to the goal, when no exact path exists.
    pub approximate: Option<Vec<Point2>>,
    /// The final graph.
    pub tree: TreeSnapshot,
    /// Live states in the graph.
    pub graph_states: usize,
    /// Edges in the graph.
    pub graph_motions: usize,
    /// Nearest-neighbour queries made.
    pub nn_queries: u64,
}

/// A sampling-based planner. Implementations grow their graph inside
/// [`grow`](Planner::grow); [`solve`](Planner::solve) wraps that in the checks and statistics
/// common to every planner.
pub trait Planner {
    /// The planner's name ("rrt", "rrt_star", "lazy_rrt", "rrt_connect", "improved_rrt_star").
    fn name(&self) -> &'static str;
    /// Checks the options (step ≥ 1e-4 × the bounds diagonal, probabilities in [0, 1], ...)
    /// for a run in `bounds`.
    fn validate(&self, bounds: &Bounds) -> Result<()>;
    /// Grows the graph until `ctx.next_iteration()` says stop. Start and goal are valid.
    fn grow(&self, ctx: &mut RunContext<'_>) -> Growth;

    /// Solves `problem` on `checker` until `termination`, with all randomness from `seed`.
    /// `Err` only for bad input; outcomes are the solution's [`Status`].
    fn solve(
        &self,
        problem: &Problem,
        checker: &dyn StateValidityChecker,
        termination: &Termination,
        seed: u64,
    ) -> Result<Solution> {
        solve_with(self, problem, checker, termination, seed)
    }
}

fn empty_stats(status: Status, seed: u64) -> Stats {
    Stats {
        time: 0.0,
        time_first_solution: None,
        first_solution_length: None,
        iterations: 0,
        iterations_first_solution: None,
        graph_states: 0,
        graph_motions: 0,
        path_states: 0,
        solution_length: None,
        simplified_solution_length: None,
        solution_clearance: None,
        simplification_time: 0.0,
        motion_validity_checks: 0,
        nearest_neighbor_queries: 0,
        status,
        seed,
        best_cost_trace: Vec::new(),
    }
}

fn solve_with<P: Planner + ?Sized>(
    planner: &P,
    problem: &Problem,
    checker: &dyn StateValidityChecker,
    termination: &Termination,
    seed: u64,
) -> Result<Solution> {
    // Re-validate: the fields are public, so a caller may have built the struct directly.
    let problem = Problem::new(problem.start, problem.goal, problem.goal_tolerance)?;
    termination.validate()?;
    planner.validate(&checker.bounds())?;
    let rejected = |status: Status, which: &str, reason: String| Solution {
        planner: planner.name(),
        status,
        message: Some(format!("{which} {reason}")),
        path: Vec::new(),
        simplified_path: Vec::new(),
        stats: empty_stats(status, seed),
        tree: TreeSnapshot::default(),
    };
    if let Some(reason) = checker.invalid_reason(&problem.start) {
        return Ok(rejected(Status::InvalidStart, "start", reason));
    }
    if let Some(reason) = checker.invalid_reason(&problem.goal) {
        return Ok(rejected(Status::InvalidGoal, "goal", reason));
    }

    let mut ctx = RunContext::new(problem, checker, *termination, seed);
    let growth = planner.grow(&mut ctx);
    let time = ctx.elapsed();

    let (status, path) = match (growth.exact, growth.approximate) {
        (Some(p), _) => (Status::Exact, p),
        (None, Some(p)) if p.len() > 1 => (Status::Approximate, p),
        _ => (Status::Timeout, Vec::new()),
    };
    // Every returned path passes the exact segment test; a failure here is a planner bug and
    // the path is withheld.
    if !path.is_empty() {
        let tolerance = if status == Status::Exact {
            problem.goal_tolerance
        } else {
            f64::INFINITY
        };
        if let Err(defect) = validate_path(checker, &path, &problem.start, &problem.goal, tolerance)
        {
            return Err(Error::PlannerBug {
                planner: planner.name().into(),
                detail: format!("returned path is invalid: {defect:?}"),
            });
        }
    }
    let t_simplify = Instant::now();
    let (simplified_path, _) = shortcut(checker, &path);
    let simplification_time = t_simplify.elapsed().as_secs_f64();

    let motion_checks = ctx.motion_checks();
    let first = ctx.first_solution();
    let has_path = !path.is_empty();
    let stats = Stats {
        time,
        time_first_solution: first.map(|f| f.0),
        first_solution_length: first.map(|f| f.2),
        iterations: ctx.iterations,
        iterations_first_solution: first.map(|f| f.1),
        graph_states: growth.graph_states,
        graph_motions: growth.graph_motions,
        path_states: path.len(),
        solution_length: has_path.then(|| path_length(&path)),
        simplified_solution_length: has_path.then(|| path_length(&simplified_path)),
        solution_clearance: has_path.then(|| path_min_clearance(checker, &path)),
        simplification_time,
        motion_validity_checks: motion_checks,
        nearest_neighbor_queries: growth.nn_queries,
        status,
        seed,
        best_cost_trace: ctx.take_trace(),
    };
    Ok(Solution {
        planner: planner.name(),
        status,
        message: None,
        path,
        simplified_path,
        stats,
        tree: growth.tree,
    })
}

/// The planner names, in the order the benchmark reports them.
pub const PLANNER_NAMES: [&str; 5] = [
    "rrt",
    "rrt_star",
    "lazy_rrt",
    "rrt_connect",
    "improved_rrt_star",
];

/// The planner names joined for messages.
pub fn planner_names() -> String {
    PLANNER_NAMES.join(", ")
}

/// Any planner with its options, chosen by name.
#[derive(Debug, Clone, PartialEq)]
pub enum PlannerConfig {
    /// RRT (LaValle 1998).
    Rrt(RrtOptions),
    /// RRT* (Karaman & Frazzoli 2011).
    RrtStar(RrtStarOptions),
    /// Lazy RRT.
    LazyRrt(LazyRrtOptions),
    /// RRT-Connect (Kuffner & LaValle 2000).
    RrtConnect(RrtConnectOptions),
    /// The paper's improved RRT* (Liu, Guo, Gill 2025, §3.1).
    ImprovedRrtStar(ImprovedRrtStarOptions),
}

impl PlannerConfig {
    /// The planner called `name` with default options; the error lists the known names.
    pub fn from_name(name: &str) -> Result<Self> {
        Ok(match name {
            "rrt" => PlannerConfig::Rrt(RrtOptions::default()),
            "rrt_star" => PlannerConfig::RrtStar(RrtStarOptions::default()),
            "lazy_rrt" => PlannerConfig::LazyRrt(LazyRrtOptions::default()),
            "rrt_connect" => PlannerConfig::RrtConnect(RrtConnectOptions::default()),
            "improved_rrt_star" => {
                PlannerConfig::ImprovedRrtStar(ImprovedRrtStarOptions::default())
            }
            other => {
                return Err(Error::UnknownPlanner {
                    name: other.into(),
                    known: planner_names(),
                })
            }
        })
    }

    /// The planner's name.
    pub fn name(&self) -> &'static str {
        self.planner().name()
    }

    /// Sets one option by key; the error names the key, the value and what is allowed, or
    /// lists the planner's keys when the key is unknown.
    pub fn set_option(&mut self, key: &str, value: &OptionValue) -> Result<()> {
        match self {
            PlannerConfig::Rrt(o) => o.set("rrt", key, value),
            PlannerConfig::RrtStar(o) => o.set(key, value),
            PlannerConfig::LazyRrt(o) => o.set("lazy_rrt", key, value),
            PlannerConfig::RrtConnect(o) => o.set(key, value),
            PlannerConfig::ImprovedRrtStar(o) => o.set(key, value),
        }
    }

    /// The option keys of this planner.
    pub fn option_keys(&self) -> &'static [&'static str] {
        match self {
            PlannerConfig::Rrt(_) => RrtOptions::KEYS,
            PlannerConfig::RrtStar(_) => RrtStarOptions::KEYS,
            PlannerConfig::LazyRrt(_) => LazyRrtOptions::KEYS,
            PlannerConfig::RrtConnect(_) => RrtConnectOptions::KEYS,
            PlannerConfig::ImprovedRrtStar(_) => ImprovedRrtStarOptions::KEYS,
        }
    }

    /// The options as `{key: value}`, keyed as [`Self::set_option`] takes them (for
    /// `PlannerConfig::from_name`: the defaults, which the docs' tables are tested against).
    pub fn options_json(&self) -> serde_json::Value {
        let value = match self {
            PlannerConfig::Rrt(o) | PlannerConfig::LazyRrt(o) => serde_json::to_value(o),
            PlannerConfig::RrtStar(o) => serde_json::to_value(o),
            PlannerConfig::RrtConnect(o) => serde_json::to_value(o),
            PlannerConfig::ImprovedRrtStar(o) => serde_json::to_value(o),
        };
        // Plain structs of numbers, booleans and unit enums always serialize.
        value.expect("planner options serialize")
    }

    /// The planner as a trait object.
    pub fn planner(&self) -> Box<dyn Planner + Send + Sync> {
        match self {
            PlannerConfig::Rrt(o) => Box::new(Rrt::new(o.clone())),
            PlannerConfig::RrtStar(o) => Box::new(RrtStar::new(o.clone())),
            PlannerConfig::LazyRrt(o) => Box::new(LazyRrt::new(o.clone())),
            PlannerConfig::RrtConnect(o) => Box::new(RrtConnect::new(o.clone())),
            PlannerConfig::ImprovedRrtStar(o) => Box::new(ImprovedRrtStar::new(o.clone())),
        }
    }

    /// Solves with this planner (see [`Planner::solve`]).
    pub fn solve(
        &self,
        problem: &Problem,
        checker: &dyn StateValidityChecker,
        termination: &Termination,
        seed: u64,
    ) -> Result<Solution> {
        self.planner().solve(problem, checker, termination, seed)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `options_json` is what the docs' defaults are tested against, so its keys must be
    /// exactly the keys `set_option` takes, and setting each value back must be accepted.
    #[test]
    fn options_json_has_every_option_key_and_round_trips() {
        for name in PLANNER_NAMES {
            let mut config = PlannerConfig::from_name(name).unwrap();
            let json = config.options_json();
            let map = json.as_object().unwrap();
            let mut keys: Vec<&str> = map.keys().map(String::as_str).collect();
            let mut expected = config.option_keys().to_vec();
            keys.sort_unstable();
            expected.sort_unstable();
            assert_eq!(keys, expected, "{name}");
            for (key, value) in map {
                let option = match value {
                    serde_json::Value::Bool(b) => OptionValue::Bool(*b),
                    serde_json::Value::Number(n) => OptionValue::Number(n.as_f64().unwrap()),
                    serde_json::Value::String(s) => OptionValue::Text(s.clone()),
                    other => panic!("{name}.{key}: {other}"),
                };
                config.set_option(key, &option).unwrap();
            }
            assert_eq!(config, PlannerConfig::from_name(name).unwrap(), "{name}");
        }
    }
}
