//! RRT (LaValle 1998): grow towards a random sample by one step from the nearest state, keep
//! the step if its motion is valid, stop when a state reaches the goal region.

use super::common::{check_probability, check_step, extension, growth_of, sample, Closest};
use crate::error::Result;
use crate::geometry::Bounds;
use crate::math::Real;
use crate::planning::context::RunContext;
use crate::planning::options::{unknown, OptionValue};
use crate::planning::planner::{Growth, Planner};
use crate::planning::tree::Tree;

/// Options of the single-tree planners without rewiring, [`Rrt`] and
/// [`LazyRrt`](super::LazyRrt): the same keys for both.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TreeOptions {
    /// Longest edge (m).
    pub step: Real,
    /// Probability of sampling the goal instead of a uniform state.
    pub goal_bias: Real,
}

/// Options of [`Rrt`].
pub type RrtOptions = TreeOptions;

impl Default for TreeOptions {
    /// Step 2 m (1/50 of the paper's 100 m world), goal bias 0.05 (OMPL's default).
    fn default() -> Self {
        TreeOptions {
            step: 2.0,
            goal_bias: 0.05,
        }
    }
}

impl TreeOptions {
    /// Option keys.
    pub const KEYS: &'static [&'static str] = &["step", "goal_bias"];

    /// Sets one option by key; `planner` names the planner in the unknown-key error.
    pub fn set(&mut self, planner: &str, key: &str, value: &OptionValue) -> Result<()> {
        match key {
            "step" => self.step = value.as_number(key, 0.0, Real::INFINITY, true)?,
            "goal_bias" => self.goal_bias = value.as_number(key, 0.0, 1.0, false)?,
            _ => return Err(unknown(planner, key, Self::KEYS)),
        }
        Ok(())
    }

    /// Checks the options for a run in `bounds`.
    pub(crate) fn validate(&self, bounds: &Bounds) -> Result<()> {
        check_step(self.step, bounds)?;
        check_probability("goal_bias", self.goal_bias)
    }
}

/// RRT.
#[derive(Debug, Clone)]
pub struct Rrt {
    options: RrtOptions,
}

impl Rrt {
    /// RRT with `options`.
    pub fn new(options: RrtOptions) -> Self {
        Rrt { options }
    }
}

impl Planner for Rrt {
    fn name(&self) -> &'static str {
        "rrt"
    }

    fn validate(&self, bounds: &Bounds) -> Result<()> {
        self.options.validate(bounds)
    }

    fn grow(&self, ctx: &mut RunContext<'_>) -> Growth {
        let goal = ctx.problem.goal;
        let mut tree = Tree::new(ctx.problem.start, 1024);
        let mut closest = Closest::new((ctx.problem.start - goal).norm());
        let mut exact = None;
        if ctx.problem.in_goal(&ctx.problem.start) {
            exact = Some(vec![ctx.problem.start]);
            ctx.report_solution(0.0);
        }
        while exact.is_none() && ctx.next_iteration() {
            let target = sample(ctx, self.options.goal_bias);
            let Some((near, from, new)) = extension(&mut tree, &target, self.options.step) else {
                continue; // the sample is already a state
            };
            // No progress (the step rounded away): a duplicate state would add nothing.
            if new == from || !ctx.is_motion_valid(&from, &new) {
                continue;
            }
            let id = tree.add(new, near);
            closest.offer(id, &new, &goal);
            if ctx.problem.in_goal(&new) {
                ctx.report_solution(tree.cost(id));
                exact = Some(tree.path_to(id));
            }
        }
        let approximate = exact.is_none().then(|| tree.path_to(closest.node));
        growth_of(&[&tree], exact, approximate)
    }
}
