//! Lazy RRT: grow like RRT but without checking edges; when a state reaches the goal region,
//! check the edges of its branch from the root, and remove the first invalid edge together with
//! the subtree below it. Edges that passed are remembered and never checked again.

use super::common::{extension, growth_of, sample, Closest};
use super::rrt::TreeOptions;
use crate::error::Result;
use crate::geometry::Bounds;
use crate::planning::context::RunContext;
use crate::planning::planner::{Growth, Planner};
use crate::planning::tree::{Tree, NO_PARENT};

/// Options of [`LazyRrt`]: the same as RRT's.
pub type LazyRrtOptions = TreeOptions;

/// Lazy RRT.
#[derive(Debug, Clone)]
pub struct LazyRrt {
    options: LazyRrtOptions,
}

impl LazyRrt {
    /// Lazy RRT with `options`.
    pub fn new(options: LazyRrtOptions) -> Self {
        LazyRrt { options }
    }
}

/// Checks the branch root → `node`; returns true when every edge is valid, else removes the
/// first invalid edge's subtree and returns false.
fn check_branch(
    tree: &mut Tree,
    ctx: &mut RunContext<'_>,
    node: u32,
    branch: &mut Vec<u32>,
) -> bool {
    tree.branch(node, branch);
    for &n in branch.iter().skip(1) {
        if tree.is_edge_checked(n) {
            continue;
        }
        let a = tree.point(tree.parent(n));
        let b = tree.point(n);
        if ctx.is_motion_valid(&a, &b) {
            tree.mark_edge_checked(n);
        } else {
            tree.remove_subtree(n);
            return false;
        }
    }
    true
}

impl Planner for LazyRrt {
    fn name(&self) -> &'static str {
        "lazy_rrt"
    }

    fn validate(&self, bounds: &Bounds) -> Result<()> {
        self.options.validate(bounds)
    }

    fn grow(&self, ctx: &mut RunContext<'_>) -> Growth {
        let goal = ctx.problem.goal;
        let mut tree = Tree::new(ctx.problem.start, 1024);
        let mut branch = Vec::with_capacity(256);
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
            if new == from {
                continue; // no progress (the step rounded away): a duplicate adds nothing
            }
            let id = tree.add_unchecked(new, near);
            if ctx.problem.in_goal(&new) && check_branch(&mut tree, ctx, id, &mut branch) {
                ctx.report_solution(tree.cost(id));
                exact = Some(tree.path_to(id));
            }
        }
        // Approximate answer: the closest state whose branch checks out (checked lazily too).
        let mut approximate = None;
        if exact.is_none() {
            loop {
                let mut closest = Closest::new((ctx.problem.start - goal).norm());
                for n in 1..tree.slots() as u32 {
                    if tree.is_alive(n) && tree.parent(n) != NO_PARENT {
                        closest.offer(n, &tree.point(n), &goal);
                    }
                }
                if closest.node == 0 || check_branch(&mut tree, ctx, closest.node, &mut branch) {
                    approximate = Some(tree.path_to(closest.node));
                    break;
                }
            }
        }
        growth_of(&[&tree], exact, approximate)
    }
}
