//! RRT-Connect (Kuffner & LaValle 2000): two trees, one from the start and one from the goal.
//! Each iteration extends one tree by a step towards a uniform sample, then greedily extends the
//! other tree towards the new state until it connects or is blocked; then the trees swap roles.

use super::common::{check_step, growth_of, steer, Closest};
use crate::error::Result;
use crate::geometry::Bounds;
use crate::math::{Point2, Real};
use crate::planning::context::RunContext;
use crate::planning::options::{unknown, OptionValue};
use crate::planning::planner::{Growth, Planner};
use crate::planning::tree::Tree;

/// Options of [`RrtConnect`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RrtConnectOptions {
    /// Longest edge (m).
    pub step: Real,
}

impl Default for RrtConnectOptions {
    /// Step 2 m.
    fn default() -> Self {
        RrtConnectOptions { step: 2.0 }
    }
}

impl RrtConnectOptions {
    /// Option keys.
    pub const KEYS: &'static [&'static str] = &["step"];

    /// Sets one option by key.
    pub fn set(&mut self, key: &str, value: &OptionValue) -> Result<()> {
        match key {
            "step" => self.step = value.as_number(key, 0.0, Real::INFINITY, true)?,
            _ => return Err(unknown("rrt_connect", key, Self::KEYS)),
        }
        Ok(())
    }
}

/// RRT-Connect.
#[derive(Debug, Clone)]
pub struct RrtConnect {
    options: RrtConnectOptions,
}

impl RrtConnect {
    /// RRT-Connect with `options`.
    pub fn new(options: RrtConnectOptions) -> Self {
        RrtConnect { options }
    }
}

enum Extend {
    Trapped,
    Advanced(u32),
    Reached(u32),
}

fn extend(tree: &mut Tree, ctx: &mut RunContext<'_>, target: &Point2, step: Real) -> Extend {
    let Some((near, d)) = tree.nn.nearest(target) else {
        return Extend::Trapped;
    };
    if d == 0.0 {
        return Extend::Reached(near);
    }
    let from = tree.point(near);
    let new = steer(&from, target, step);
    // No progress (the step rounded away): trapped, or the connect loop would never end.
    if new == from || !ctx.is_motion_valid(&from, &new) {
        return Extend::Trapped;
    }
    let id = tree.add(new, near);
    if new == *target {
        Extend::Reached(id)
    } else {
        Extend::Advanced(id)
    }
}

impl Planner for RrtConnect {
    fn name(&self) -> &'static str {
        "rrt_connect"
    }

    fn validate(&self, bounds: &Bounds) -> Result<()> {
        check_step(self.options.step, bounds)
    }

    fn grow(&self, ctx: &mut RunContext<'_>) -> Growth {
        let step = self.options.step;
        let goal = ctx.problem.goal;
        // trees[0] grows from the start, trees[1] from the goal point itself.
        let mut trees = [Tree::new(ctx.problem.start, 1024), Tree::new(goal, 1024)];
        let mut closest = Closest::new((ctx.problem.start - goal).norm());
        let mut exact = None;
        if ctx.problem.in_goal(&ctx.problem.start) {
            exact = Some(vec![ctx.problem.start]);
            ctx.report_solution(0.0);
        }
        let mut a = 0usize;
        while exact.is_none() && ctx.next_iteration() {
            let target = ctx.sample_uniform();
            let b = 1 - a;
            let new_a = match extend(&mut trees[a], ctx, &target, step) {
                Extend::Trapped => {
                    a = b;
                    continue;
                }
                Extend::Advanced(id) | Extend::Reached(id) => id,
            };
            if a == 0 {
                closest.offer(new_a, &trees[0].point(new_a), &goal);
            }
            let p = trees[a].point(new_a);
            // Connect: extend tree b towards p until it gets there or is blocked.
            while !ctx.out_of_time() {
                match extend(&mut trees[b], ctx, &p, step) {
                    Extend::Trapped => break,
                    Extend::Advanced(id) => {
                        if b == 0 {
                            closest.offer(id, &trees[0].point(id), &goal);
                        }
                    }
                    Extend::Reached(id_b) => {
                        let (start_node, goal_node) =
                            if a == 0 { (new_a, id_b) } else { (id_b, new_a) };
                        let mut path = trees[0].path_to(start_node);
                        let mut back = trees[1].path_to(goal_node);
                        back.reverse();
                        // Both halves end at the same connecting state: keep it once.
                        path.extend(back.into_iter().skip(1));
                        ctx.report_solution(super::super::path_length(&path));
                        exact = Some(path);
                        break;
                    }
                }
            }
            a = b;
        }
        let approximate = exact.is_none().then(|| trees[0].path_to(closest.node));
        growth_of(&[&trees[0], &trees[1]], exact, approximate)
    }
}
