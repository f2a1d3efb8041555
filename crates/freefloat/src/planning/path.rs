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
            // A jump along the very segment the skipped states lie on is the same motion: its
            // cost is the same integral, whatever a quadrature of the cost says (an estimate
            // that differs by a split kept collinear vertices, each a kink of the orientation
            // profile: issue 13, docs/decisions.md).
            let cheaper = !checker.has_edge_cost() || on_segment(&path[i..=j]) || {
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

/// True when every inner point of `pts` lies on the segment from the first to the last (within
/// 1e-9 m) and in order along it: the polyline is that segment.
fn on_segment(pts: &[Point2]) -> bool {
    let (a, b) = (pts[0], pts[pts.len() - 1]);
    let d = b - a;
    let len = d.norm();
    if len == 0.0 {
        return false;
    }
    let u = d / len;
    let mut last = 0.0;
    pts[1..pts.len() - 1].iter().all(|p| {
        let r = p - a;
        let along = r.dot(&u);
        let ok = (r - u * along).norm() <= 1e-9 && along >= last - 1e-9 && along <= len + 1e-9;
        last = along;
        ok
    })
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

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::geometry::{Bounds, World};

    /// An empty world whose edge cost is a 3-point Simpson estimate of `∫ (1 + 1/(1 + x²)) ds`:
    /// on a straight line the estimate of a long jump and of its halves differ.
    struct Costly(World);

    impl StateValidityChecker for Costly {
        fn bounds(&self) -> Bounds {
            StateValidityChecker::bounds(&self.0)
        }
        fn is_valid(&self, p: &Point2) -> bool {
            self.0.is_valid(p)
        }
        fn is_motion_valid(&self, a: &Point2, b: &Point2) -> bool {
            self.0.is_motion_valid(a, b)
        }
        fn clearance(&self, p: &Point2) -> Real {
            self.0.clearance(p)
        }
        fn motion_clearance(&self, a: &Point2, b: &Point2) -> Real {
            self.0.motion_clearance(a, b)
        }
        fn invalid_reason(&self, p: &Point2) -> Option<String> {
            self.0.invalid_reason(p)
        }
        fn free_area(&self) -> Real {
            self.0.free_area()
        }
        fn edge_cost(&self, a: &Point2, b: &Point2) -> Real {
            let f = |p: Point2| 1.0 + 1.0 / (1.0 + p.x * p.x);
            let m = Point2::from((a.coords + b.coords) * 0.5);
            (b - a).norm() * (f(*a) + 4.0 * f(m) + f(*b)) / 6.0
        }
        fn has_edge_cost(&self) -> bool {
            true
        }
    }

    fn world() -> Costly {
        let bounds = Bounds::new(Point2::new(-5.0, -5.0), Point2::new(5.0, 5.0)).unwrap();
        Costly(World::new(bounds, vec![]).unwrap())
    }

    #[test]
    fn collinear_states_are_shortcut_whatever_the_cost_estimate() {
        let c = world();
        let path = [
            Point2::new(-2.0, 0.0),
            Point2::new(0.0, 0.0),
            Point2::new(2.0, 0.0),
        ];
        // The estimate prefers the split (Simpson of a bell over the whole line is too high).
        let whole = c.edge_cost(&path[0], &path[2]);
        let split = c.edge_cost(&path[0], &path[1]) + c.edge_cost(&path[1], &path[2]);
        assert!(split < whole, "{split} vs {whole}");
        let (out, _) = shortcut(&c, &path);
        assert_eq!(out, vec![path[0], path[2]]);
        // A real detour the cost prefers stays.
        let detour = [
            Point2::new(-2.0, 0.0),
            Point2::new(0.0, 3.0),
            Point2::new(2.0, 0.0),
        ];
        assert!(!on_segment(&detour));
        // A point behind the start is not on the segment either (the polyline doubles back).
        assert!(!on_segment(&[
            Point2::new(0.0, 0.0),
            Point2::new(-1.0, 0.0),
            Point2::new(2.0, 0.0)
        ]));
    }
}
