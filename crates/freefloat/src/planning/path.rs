//! Path utilities: length, exact validation, shortcutting and clearance.

use super::validity::StateValidityChecker;
use crate::math::{Point2, Real};

/// Sum of segment lengths (m); `0.0` (not `-0.0`, the empty sum of `Iterator::sum` for floats)
/// for a single point.
pub fn path_length(path: &[Point2]) -> Real {
    path.windows(2)
        .map(|w| (w[1] - w[0]).norm())
        .fold(0.0, |a, b| a + b)
}

/// Why a path is not a valid solution.
#[derive(Debug, Clone, PartialEq)]
pub enum PathDefect {
    /// The path has no states.
    Empty,
    /// The first state is not the start.
    WrongStart,
    /// The last state is farther than the tolerance from the goal.
    MissesGoal,
    /// Segment `i` (from state `i` to `i + 1`) fails the exact motion test.
    InvalidSegment(usize),
}

/// Checks that `path` starts at `start`, ends within `tolerance` (m) of `goal`, and that every
/// segment passes the exact motion test (whole segments, not samples).
pub fn validate_path(
    checker: &dyn StateValidityChecker,
    path: &[Point2],
    start: &Point2,
    goal: &Point2,
    tolerance: Real,
) -> Result<(), PathDefect> {
    let (Some(first), Some(last)) = (path.first(), path.last()) else {
        return Err(PathDefect::Empty);
    };
    if first != start {
        return Err(PathDefect::WrongStart);
    }
    if (last - goal).norm() > tolerance {
        return Err(PathDefect::MissesGoal);
    }
    if path.len() == 1 && !checker.is_valid(first) {
        return Err(PathDefect::InvalidSegment(0));
    }
    match path
        .windows(2)
        .position(|w| !checker.is_motion_valid(&w[0], &w[1]))
    {
        Some(i) => Err(PathDefect::InvalidSegment(i)),
        None => Ok(()),
    }
}

/// Greedy shortcutting: from each kept state, jump to the farthest later state that is reachable
/// by a valid straight motion. Deterministic, never longer than the input (triangle inequality),
/// and every new segment passes the exact motion test. Returns the path and the number of
/// motion checks made. With a checker whose edge costs are not lengths
/// ([`StateValidityChecker::has_edge_cost`]) a jump is taken only when it costs no more than the
/// states it skips, so a detour the cost prefers (eq. 12's clearance) is kept.
pub fn shortcut(checker: &dyn StateValidityChecker, path: &[Point2]) -> (Vec<Point2>, u64) {
    let mut checks = 0;
    if path.len() <= 2 {
        return (path.to_vec(), 0);
    }
    let mut out = vec![path[0]];
    let mut i = 0;
    while i + 1 < path.len() {
        let mut j = path.len() - 1;
        while j > i + 1 {
            let cheaper = !checker.has_edge_cost() || {
                let along: Real = (i..j)
                    .map(|k| checker.edge_cost(&path[k], &path[k + 1]))
                    .sum();
                checker.edge_cost(&path[i], &path[j]) <= along * (1.0 + 1e-12)
            };
            if cheaper {
                checks += 1;
                if checker.is_motion_valid(&path[i], &path[j]) {
                    break;
                }
            }
            j -= 1;
        }
        out.push(path[j]);
        i = j;
    }
    (out, checks)
}

/// Smallest distance (m) from the path's segments to an obstacle (∞ without obstacles).
pub fn path_min_clearance(checker: &dyn StateValidityChecker, path: &[Point2]) -> Real {
    if path.len() == 1 {
        return checker.clearance(&path[0]);
    }
    path.windows(2)
        .map(|w| checker.motion_clearance(&w[0], &w[1]))
        .fold(Real::INFINITY, Real::min)
}
