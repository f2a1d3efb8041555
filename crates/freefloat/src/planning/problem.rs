//! A planning query: start, goal and goal tolerance.

use crate::error::{ensure_finite, Error, Result};
use crate::math::{Point2, Real};

/// Start and goal points (m, world frame) and the radius of the goal region (m).
/// A path solves the problem when it starts at `start` and ends within `goal_tolerance` of `goal`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Problem {
    /// Start point (m).
    pub start: Point2,
    /// Goal point (m).
    pub goal: Point2,
    /// Goal region radius (m), ≥ 0.
    pub goal_tolerance: Real,
}

impl Problem {
    /// Checks that the coordinates are finite and the tolerance is finite and ≥ 0.
    /// (Whether start and goal are *valid* is the planner's [`Status`](super::Status) to report.)
    pub fn new(start: Point2, goal: Point2, goal_tolerance: Real) -> Result<Self> {
        ensure_finite("start", &[start.x, start.y])?;
        ensure_finite("goal", &[goal.x, goal.y])?;
        ensure_finite("goal_tolerance", &[goal_tolerance])?;
        if goal_tolerance < 0.0 {
            return Err(Error::invalid(
                "goal_tolerance",
                goal_tolerance,
                "a distance ≥ 0 m",
            ));
        }
        Ok(Problem {
            start,
            goal,
            goal_tolerance,
        })
    }

    /// True when `p` is in the goal region (closed disc).
    #[inline]
    pub fn in_goal(&self, p: &Point2) -> bool {
        (p - self.goal).norm() <= self.goal_tolerance
    }
}
