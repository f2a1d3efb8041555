//! Steps shared by the tree planners: steering, goal-biased sampling, option checks, and the
//! bookkeeping of the state closest to the goal.

use crate::error::{Error, Result};
use crate::geometry::Bounds;
use crate::math::{Point2, Real};
use crate::planning::context::RunContext;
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

/// The shortest step a planner accepts in `bounds` (m): `1e-9 ×` the bounds diagonal. Below
/// that, `from + step · u` rounds back to `from` for coordinates of the bounds' size (f64 has
/// ~16 digits), so the tree would stop growing.
pub(crate) fn min_step(bounds: &Bounds) -> Real {
    let (w, h) = bounds.extents();
    // Scaled before squaring: the extents may be as large as f64::MAX.
    (1e-9 * w).hypot(1e-9 * h)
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
            format!("a finite distance ≥ {lo:?} m (1e-9 × the bounds diagonal)"),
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
pub(crate) fn motions(tree: &Tree) -> usize {
    tree.live().saturating_sub(1)
}
