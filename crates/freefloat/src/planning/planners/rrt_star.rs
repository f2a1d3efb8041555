//! RRT* (Karaman & Frazzoli 2011): RRT whose new states take the cheapest valid parent among
//! their neighbours and then rewire those neighbours through themselves when that is cheaper.
//! Anytime: it keeps improving the best path until the termination condition.

use super::common::{check_probability, check_step, extension, growth_of, sample, Closest};
use super::rewire::{check_rewire_factor, GoalNodes, Neighborhood, Rewirer, MAX_REWIRE_FACTOR};
use crate::error::Result;
use crate::geometry::Bounds;
use crate::math::Real;
use crate::planning::context::RunContext;
use crate::planning::options::{unknown, OptionValue};
use crate::planning::planner::{Growth, Planner};
use crate::planning::tree::Tree;

/// Options of [`RrtStar`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RrtStarOptions {
    /// Longest edge (m).
    pub step: Real,
    /// Probability of sampling the goal.
    pub goal_bias: Real,
    /// k-nearest or radius neighbourhoods.
    pub neighborhood: Neighborhood,
    /// Factor (≥ 1) on the neighbourhood constants.
    pub rewire_factor: Real,
}

impl Default for RrtStarOptions {
    /// Step 2 m, goal bias 0.05, k-nearest, rewire factor 1.1 (OMPL's defaults apart from step).
    fn default() -> Self {
        RrtStarOptions {
            step: 2.0,
            goal_bias: 0.05,
            neighborhood: Neighborhood::KNearest,
            rewire_factor: 1.1,
        }
    }
}

impl RrtStarOptions {
    /// Option keys.
    pub const KEYS: &'static [&'static str] =
        &["step", "goal_bias", "neighborhood", "rewire_factor"];

    /// Sets one option by key.
    pub fn set(&mut self, key: &str, value: &OptionValue) -> Result<()> {
        match key {
            "step" => self.step = value.as_number(key, 0.0, Real::INFINITY, true)?,
            "goal_bias" => self.goal_bias = value.as_number(key, 0.0, 1.0, false)?,
            "neighborhood" => self.neighborhood = Neighborhood::parse(key, value)?,
            "rewire_factor" => {
                self.rewire_factor = value.as_number(key, 1.0, MAX_REWIRE_FACTOR, false)?
            }
            _ => return Err(unknown("rrt_star", key, Self::KEYS)),
        }
        Ok(())
    }
}

/// RRT*.
#[derive(Debug, Clone)]
pub struct RrtStar {
    options: RrtStarOptions,
}

impl RrtStar {
    /// RRT* with `options`.
    pub fn new(options: RrtStarOptions) -> Self {
        RrtStar { options }
    }
}

impl Planner for RrtStar {
    fn name(&self) -> &'static str {
        "rrt_star"
    }

    fn validate(&self, bounds: &Bounds) -> Result<()> {
        check_step(self.options.step, bounds)?;
        check_probability("goal_bias", self.options.goal_bias)?;
        check_rewire_factor(self.options.rewire_factor)
    }

    fn grow(&self, ctx: &mut RunContext<'_>) -> Growth {
        let o = &self.options;
        let goal = ctx.problem.goal;
        let mut tree = Tree::new(ctx.problem.start, 4096);
        let mut rewirer = Rewirer::new(o.neighborhood, o.rewire_factor, ctx.free_area());
        let mut goals = GoalNodes::new();
        let mut closest = Closest::new((ctx.problem.start - goal).norm());
        if ctx.problem.in_goal(&ctx.problem.start) {
            goals.push(0);
            ctx.report_solution(0.0);
        }
        while ctx.next_iteration() {
            let target = sample(ctx, o.goal_bias);
            let Some((near, from, new)) = extension(&mut tree, &target, o.step) else {
                continue; // the sample is already a state
            };
            if !ctx.is_motion_valid(&from, &new) {
                continue;
            }
            let Some(id) = rewirer.insert(&mut tree, ctx, new, near) else {
                continue;
            };
            rewirer.rewire(&mut tree, ctx, id);
            closest.offer(id, &new, &goal);
            if ctx.problem.in_goal(&new) {
                goals.push(id);
            }
            if let Some(best) = goals.best(&tree) {
                ctx.report_solution(tree.cost(best));
            }
        }
        let best = goals.best(&tree);
        let exact = best.map(|b| tree.path_to(b));
        let approximate = exact.is_none().then(|| tree.path_to(closest.node));
        growth_of(&[&tree], exact, approximate)
    }
}
