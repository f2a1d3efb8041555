//! Steps shared by the tree planners: steering, goal-biased sampling, option checks, and the
//! bookkeeping of the state closest to the goal.

use crate::error::{Error, Result};
use crate::geometry::Bounds;
use crate::math::{Point2, Real};
use crate::planning::context::RunContext;
use crate::planning::planner::Growth;
use crate::planning::tree::Tree;

/// The point at most `step` (m) from `from` towards `to`; `to` itself when it is closer.
#[inline]
pub(crate) fn steer(from: &Point2, to: &Point2, step: Real) -> Point2 {
    let d = to - from;
    let n = d.norm();
    if n <= step {
        *to
    } else {
        from + d * (step / n)
    }
}

/// The goal with probability `goal_bias`, else a uniform sample of the bounds.
#[inline]
pub(crate) fn sample(ctx: &mut RunContext<'_>, goal_bias: Real) -> Point2 {
    if goal_bias > 0.0 && ctx.uniform() < goal_bias {
        ctx.problem.goal
    } else {
        ctx.sample_uniform()
    }
}

/// The smallest step, as a fraction of the bounds diagonal. Two reasons: far below it
/// `from + step · u` rounds back to `from` (f64 has ~16 digits) and the tree stops growing; and
/// RRT-Connect's connect inserts one straight, sorted chain of up to diagonal / step states into
/// the kd-tree, whose depth grows with such chains: at 1e-9 one connect added ~10⁵ states and
/// overflowed the stack of kiddo's recursive search. At 1e-4 a chain has at most 10⁴ states, and
/// a step of 0.01 % of the world is far finer than any planning problem needs.
pub(crate) const MIN_STEP_FRACTION: Real = 1e-4;

/// The shortest step a planner accepts in `bounds` (m): [`MIN_STEP_FRACTION`] × the bounds
/// diagonal.
pub(crate) fn min_step(bounds: &Bounds) -> Real {
    let (w, h) = bounds.extents();
    // Scaled before squaring: the extents may be as large as 1e150.
    (MIN_STEP_FRACTION * w).hypot(MIN_STEP_FRACTION * h)
}

/// Checks a step length (m) called `field` against the bounds it is used in.
pub(crate) fn check_step_named(field: &str, step: Real, bounds: &Bounds) -> Result<()> {
    let lo = min_step(bounds);
    if step.is_finite() && step >= lo {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            format!("{step:?}"),
            format!("a finite distance ≥ {lo:?} m ({MIN_STEP_FRACTION:e} × the bounds diagonal)"),
        ))
    }
}

/// Checks the option `step` (m) against the bounds it is used in.
pub(crate) fn check_step(step: Real, bounds: &Bounds) -> Result<()> {
    check_step_named("step", step, bounds)
}

/// Checks a probability.
pub(crate) fn check_probability(key: &str, p: Real) -> Result<()> {
    if (0.0..=1.0).contains(&p) {
        Ok(())
    } else {
        Err(Error::invalid(key, p, "a probability in [0, 1]"))
    }
}

/// The live node closest to the goal, maintained as nodes are added.
pub(crate) struct Closest {
    pub(crate) node: u32,
    pub(crate) distance: Real,
}

impl Closest {
    pub(crate) fn new(root_distance: Real) -> Self {
        Closest {
            node: 0,
            distance: root_distance,
        }
    }

    pub(crate) fn offer(&mut self, node: u32, p: &Point2, goal: &Point2) {
        let d = (p - goal).norm();
        if d < self.distance {
            self.distance = d;
            self.node = node;
        }
    }
}

/// Number of edges in a tree (live nodes minus the root).
fn motions(tree: &Tree) -> usize {
    tree.live().saturating_sub(1)
}

/// What a tree planner returns: its answers, the size of its trees (states, motions, nearest
/// queries, summed) and their snapshot (tree `i` tagged `i`).
pub(crate) fn growth_of(
    trees: &[&Tree],
    exact: Option<Vec<Point2>>,
    approximate: Option<Vec<Point2>>,
) -> Growth {
    let mut growth = Growth {
        exact,
        approximate,
        graph_states: trees.iter().map(|t| t.live()).sum(),
        graph_motions: trees.iter().map(|t| motions(t)).sum(),
        nn_queries: trees.iter().map(|t| t.nn.queries).sum(),
        ..Default::default()
    };
    for (i, t) in trees.iter().enumerate() {
        t.append_snapshot(&mut growth.tree, i as u8);
    }
    growth
}

/// The RRT family's extension towards a sample: the nearest tree state and the state one `step`
/// from it towards `target`; `None` when the sample already is a tree state (nothing to extend
/// towards; the tree always holds its root, so a nearest state exists).
pub(crate) fn extension(
    tree: &mut Tree,
    target: &Point2,
    step: Real,
) -> Option<(u32, Point2, Point2)> {
    let (near, d) = tree.nn.nearest(target)?;
    if d == 0.0 {
        return None;
    }
    let from = tree.point(near);
    Some((near, from, steer(&from, target, step)))
}
