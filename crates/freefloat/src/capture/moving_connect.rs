//! Connecting a tree that missed the pre-grasp point to it (issue 14).
//!
//! Near a target the whole arm has few clear orientations, so the checker prunes most points
//! around the pre-grasp point for low flexibility (the goal itself is exempt): the tree grows up
//! to that zone and its goal-directed steps, one step long, rarely start close enough to enter
//! it. A longer straight edge from a node outside the zone often is valid. After a tree without
//! a path, the nodes within [`CONNECT_RADIUS_M`] of the goal are tried nearest first (at most
//! [`CONNECT_CANDIDATES`]) with the checker's own motion test — the whole-arm test of every
//! edge, with the goal's approach orientations — and the path is the tree's branch to the first
//! node that connects, shortcut with the same test.

use crate::layers::ArmChecker;
use crate::math::{Point2, Real};
use crate::planning::{StateValidityChecker, TreeSnapshot};

/// Largest distance from a node to the goal it is connected to (m): about the reach of the
/// last link and a half, beyond which the straight edge crosses too much of the workspace.
pub const CONNECT_RADIUS_M: Real = 0.6;

/// Most nodes tried (each one whole-arm edge test).
pub const CONNECT_CANDIDATES: usize = 40;

/// The path from the tree's root to `goal` through the nearest node of `tree` that connects
/// to it, shortcut; `None` when none within [`CONNECT_RADIUS_M`] does.
pub(crate) fn connect_to_goal(checker: &ArmChecker, tree: &TreeSnapshot, goal: Point2) -> Option<Vec<Point2>> {
    let dist = |i: usize| (tree.points[i] - goal).norm();
    let mut near: Vec<usize> = (0..tree.points.len())
        .filter(|&i| tree.tree_ids.get(i).is_none_or(|&id| id == 0) && dist(i) <= CONNECT_RADIUS_M)
        .collect();
    near.sort_by(|&a, &b| dist(a).total_cmp(&dist(b)));
    let node = near
        .into_iter()
        .take(CONNECT_CANDIDATES)
        .find(|&i| checker.is_motion_valid(&tree.points[i], &goal))?;
    let mut path = branch(tree, node);
    path.push(goal);
    Some(shortcut(checker, path))
}

/// The points from the root of `tree` to node `i`.
fn branch(tree: &TreeSnapshot, mut i: usize) -> Vec<Point2> {
    let mut out = vec![tree.points[i]];
    // A tree has no cycles; the bound only guards a malformed snapshot.
    for _ in 0..tree.points.len() {
        match tree.parents[i] {
            Some(p) => {
                out.push(tree.points[p]);
                i = p;
            }
            None => break,
        }
    }
    out.reverse();
    out
}

/// The planner's greedy shortcut, then the edge into the goal tested again so the checker's
/// recorded goal configuration is the one of the vertex before the goal (which
/// `ArmChecker::path_orientations` reads).
fn shortcut(checker: &ArmChecker, path: Vec<Point2>) -> Vec<Point2> {
    let (out, _) = crate::planning::shortcut(checker, &path);
    if let [.., a, b] = out.as_slice() {
        checker.is_motion_valid(a, b);
    }
    out
}
