//! Rounding the corners of a planned polyline, checked exactly.
//!
//! A sampling planner returns a polyline; followed at speed, each corner asks for an infinite
//! acceleration, which a time law along the arc length cannot remove (the velocity direction
//! jumps). For an arm this is a torque spike at every corner, and an open-loop replay of sampled
//! torques misses the spike's impulse. Each interior corner is therefore replaced by a circular
//! arc tangent to both segments (radius `radius`, shrunk so that an arc takes at most half of
//! each adjacent segment), drawn as chords turning at most [`MAX_CHORD_TURN`] each.
//!
//! Nothing unchecked is returned: a rounding is kept only when every new point passes
//! `is_valid` and every new piece of the path (from the previous output point to the arc, the
//! chords, and from the arc to the next original vertex) passes `is_motion_valid`; otherwise
//! the radius is halved (at most [`MAX_HALVINGS`] times) and, failing that, the corner is kept.
//! Since each kept rounding has also checked its way out to the next original vertex, the path
//! stays valid whatever is decided at the next corner.

use super::validity::StateValidityChecker;
use crate::math::{Point2, Real, Vector2};

/// Largest turn (rad) between consecutive chords of an arc (5°).
pub const MAX_CHORD_TURN: Real = 5.0 * std::f64::consts::PI / 180.0;

/// How often the radius is halved before a corner is kept as it is.
pub const MAX_HALVINGS: usize = 3;

/// Corners turning less than this (rad) are kept (already smooth).
const MIN_TURN: Real = 1e-6;

/// The path with its interior corners rounded (see the module documentation). `radius <= 0`
/// returns the path unchanged.
pub fn round_corners(
    path: &[Point2],
    checker: &dyn StateValidityChecker,
    radius: Real,
) -> Vec<Point2> {
    if radius <= 0.0 || path.len() < 3 {
        return path.to_vec();
    }
    let mut out = vec![path[0]];
    for i in 1..path.len() - 1 {
        let last = out[out.len() - 1];
        let arc = (0..=MAX_HALVINGS).find_map(|h| {
            let r = radius / (1u32 << h) as Real;
            let arc = corner_arc(path[i - 1], path[i], path[i + 1], r)?;
            pieces_valid(checker, last, &arc, path[i + 1]).then_some(arc)
        });
        match arc {
            Some(points) => out.extend(points),
            None => out.push(path[i]),
        }
    }
    out.push(path[path.len() - 1]);
    out
}

/// True when every point of `arc` is valid and the chain `last → arc… → next` is valid.
fn pieces_valid(
    checker: &dyn StateValidityChecker,
    last: Point2,
    arc: &[Point2],
    next: Point2,
) -> bool {
    arc.iter().all(|p| checker.is_valid(p))
        && std::iter::once(&last)
            .chain(arc)
            .chain(std::iter::once(&next))
            .collect::<Vec<_>>()
            .windows(2)
            .all(|w| checker.is_motion_valid(w[0], w[1]))
}

/// The arc points (from the tangent point on `a v` to the one on `v b`) rounding the corner at
/// `v` with radius at most `radius`, or `None` when the corner is straight or degenerate.
fn corner_arc(a: Point2, v: Point2, b: Point2, radius: Real) -> Option<Vec<Point2>> {
    let (din, dout) = (v - a, b - v);
    let (lin, lout) = (din.norm(), dout.norm());
    if lin <= 0.0 || lout <= 0.0 {
        return None;
    }
    let (uin, uout) = (din / lin, dout / lout);
    let cross = uin.x * uout.y - uin.y * uout.x;
    let turn = cross.atan2(uin.dot(&uout)).abs();
    if !(MIN_TURN..std::f64::consts::PI - MIN_TURN).contains(&turn) {
        return None;
    }
    // Tangent length d = R tan(turn / 2), at most half of either segment.
    let half_tan = (turn / 2.0).tan();
    let d = (radius * half_tan).min(0.5 * lin.min(lout));
    let r = d / half_tan;
    let start = v - uin * d;
    // The centre is on the inner side of the turn, at distance r from the tangent point.
    let side = if cross > 0.0 { 1.0 } else { -1.0 };
    let normal = Vector2::new(-uin.y, uin.x) * side;
    let centre = start + normal * r;
    let chords = ((turn / MAX_CHORD_TURN).ceil() as usize).max(1);
    let a0 = (start - centre).y.atan2((start - centre).x);
    Some(
        (0..=chords)
            .map(|k| {
                let ang = a0 + side * turn * k as Real / chords as Real;
                centre + Vector2::new(ang.cos(), ang.sin()) * r
            })
            .collect(),
    )
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::geometry::{Bounds, Obstacle, World};

    fn world(obstacles: Vec<Obstacle>) -> World {
        World::new(
            Bounds::new(Point2::new(-2.0, -2.0), Point2::new(2.0, 2.0)).unwrap(),
            obstacles,
        )
        .unwrap()
    }

    #[test]
    fn a_right_angle_becomes_a_quarter_circle_tangent_to_both_segments() {
        let w = world(vec![]);
        let path = [
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 0.0),
            Point2::new(1.0, 1.0),
        ];
        let out = round_corners(&path, &w, 0.2);
        // 90° in 5° chords: 18 chords, 19 arc points, plus both ends.
        assert_eq!(out.len(), 21);
        let centre = Point2::new(0.8, 0.2);
        for p in &out[1..out.len() - 1] {
            assert!(((p - centre).norm() - 0.2).abs() < 1e-12);
        }
        assert!((out[1] - Point2::new(0.8, 0.0)).norm() < 1e-12);
        assert!((out[out.len() - 2] - Point2::new(1.0, 0.2)).norm() < 1e-12);
    }

    #[test]
    fn the_arc_takes_at_most_half_of_a_short_segment() {
        let w = world(vec![]);
        let path = [
            Point2::new(0.0, 0.0),
            Point2::new(0.1, 0.0),
            Point2::new(0.1, 1.0),
        ];
        let out = round_corners(&path, &w, 1.0);
        // Tangent length limited to 0.05 m: the arc starts half way along the first segment.
        assert!((out[1] - Point2::new(0.05, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn a_corner_whose_arcs_would_all_enter_an_obstacle_is_kept() {
        // A thin bar on the corner's inner diagonal, from 0.018 m to 0.168 m from the corner:
        // the arcs of radius 0.4, 0.2, 0.1 and 0.05 m cross the diagonal at r (√2 − 1) from the
        // corner (0.166 … 0.021 m), so each cuts the bar, while the two segments clear it.
        let bar = Obstacle::RotatedRect {
            center: Point2::new(1.0 - 0.093 / 2f64.sqrt(), 0.093 / 2f64.sqrt()),
            half_extents: Vector2::new(0.075, 0.004),
            angle: -std::f64::consts::FRAC_PI_4,
        };
        let w = world(vec![bar]);
        let path = [
            Point2::new(0.0, 0.0),
            Point2::new(1.0, 0.0),
            Point2::new(1.0, 1.0),
        ];
        assert!(path.windows(2).all(|s| w.is_segment_valid(&s[0], &s[1])));
        assert_eq!(round_corners(&path, &w, 0.4), path.to_vec());
        // A smaller start radius fits between the bar and the corner.
        let out = round_corners(&path, &w, 0.04);
        assert!(out.len() > path.len());
        assert!(out.windows(2).all(|s| w.is_segment_valid(&s[0], &s[1])));
    }

    #[test]
    fn straight_paths_and_zero_radius_are_unchanged() {
        let w = world(vec![]);
        let path = [
            Point2::new(0.0, 0.0),
            Point2::new(0.5, 0.0),
            Point2::new(1.0, 0.0),
        ];
        assert_eq!(round_corners(&path, &w, 0.3), path.to_vec());
        let bent = [path[0], Point2::new(0.5, 0.5), path[2]];
        assert_eq!(round_corners(&bent, &w, 0.0), bent.to_vec());
    }
}
