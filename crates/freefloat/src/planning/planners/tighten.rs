//! Path tightening: shortens a valid path towards the locally shortest path of its homotopy
//! class (the "taut string" that touches obstacle corners), with counted exact motion checks.
//!
//! One pass: (1) densify, so every segment is at most `spacing` long; (2) forward shortcut: from
//! each kept vertex, the farthest later vertex reached by a run of valid straight motions;
//! (3) slide: each interior vertex moves towards the chord of its neighbours as far as both of
//! its motions stay valid (bisection), which pulls vertices onto obstacle corners; (4) random
//! shortcuts between two points anywhere on the path (Geraerts & Overmars' partial shortcuts,
//! drawn from the run's seeded generator), which remove the bulges that (2) and (3) leave: a
//! greedy shortcut stops at the first blocked point, and sliding a chain of free vertices
//! relaxes it only diffusively. Passes repeat
//! until a pass gains less than [`MIN_GAIN`] or [`MAX_PASSES`] have run; [`Taut`] runs them one
//! at a time so a planner can spread them over its iterations. Every segment of the
//! result has passed the exact motion test itself (a piece of a valid segment is re-checked: a
//! densified point is only within rounding of the segment it came from).

use crate::math::{Point2, Real};
use crate::planning::context::RunContext;
use crate::planning::path::path_length;

/// Relative length gain below which passes stop.
pub(crate) const MIN_GAIN: Real = 1e-5;
/// Passes at most.
pub(crate) const MAX_PASSES: usize = 40;
/// Bisection steps of the slide per vertex: the last accepted move is within 2⁻⁶ of the
/// longest valid one along the way to the chord.
const SLIDE_STEPS: usize = 6;
/// Points a densified path may hold: a bound so that a tiny spacing on a long path cannot ask
/// for a huge allocation (the spacing grows instead).
const MAX_DENSE_POINTS: usize = 4096;

/// `path` with points inserted so no segment is longer than `spacing` (m); at most
/// [`MAX_DENSE_POINTS`] points (the spacing grows to fit).
pub(crate) fn densify(path: &[Point2], spacing: Real) -> Vec<Point2> {
    let total = path_length(path);
    let spacing = spacing.max(total / MAX_DENSE_POINTS as Real);
    let mut out = Vec::with_capacity(path.len() + (total / spacing) as usize + 1);
    if let Some(first) = path.first() {
        out.push(*first);
    }
    for w in path.windows(2) {
        let d = w[1] - w[0];
        let pieces = ((d.norm() / spacing).ceil() as usize).max(1);
        for k in 1..pieces {
            out.push(w[0] + d * (k as Real / pieces as Real));
        }
        out.push(w[1]);
    }
    out
}

/// Forward greedy shortcut of a path whose points lie on valid segments: from each kept vertex
/// the farthest later point reached before the first invalid straight motion. `None` when a
/// kept piece fails its own check (rounding put a densified point into an obstacle): the caller
/// keeps its input.
fn forward_shortcut(ctx: &mut RunContext<'_>, pts: &[Point2]) -> Option<Vec<Point2>> {
    let n = pts.len();
    if n <= 2 {
        return Some(pts.to_vec());
    }
    let mut out = vec![pts[0]];
    let mut i = 0;
    while i + 1 < n {
        let mut j = i + 1;
        while j + 1 < n && ctx.is_motion_valid(&pts[i], &pts[j + 1]) {
            j += 1;
        }
        if j == i + 1 && !ctx.is_motion_valid(&pts[i], &pts[j]) {
            return None;
        }
        out.push(pts[j]);
        i = j;
    }
    Some(out)
}

/// Moves each interior vertex towards the midpoint of its neighbours' chord as far as both of
/// its motions stay valid, found by bisection to 2⁻⁶ of the way (Gauss–Seidel: each vertex sees
/// its neighbours' new positions). A vertex that cannot move at all (it sits on the line through
/// an obstacle corner and its neighbour) has its corner cut instead: it is replaced by the two
/// points at the same fraction `t` of the way to each neighbour, the largest `t ≤ 1/2` found by
/// bisection whose cut is valid.
fn slide(ctx: &mut RunContext<'_>, pts: &mut Vec<Point2>) {
    if pts.len() < 3 {
        return;
    }
    let mut out = Vec::with_capacity(pts.len() + 8);
    out.push(pts[0]);
    for k in 1..pts.len() - 1 {
        let (a, v, c) = (*out.last().unwrap_or(&pts[0]), pts[k], pts[k + 1]);
        let target = Point2::from((a.coords + c.coords) / 2.0);
        let mut ok = |q: &Point2| ctx.is_motion_valid(&a, q) && ctx.is_motion_valid(q, &c);
        if target != v && ok(&target) {
            out.push(target);
            continue;
        }
        // v (t = 0) is valid, the target (t = 1) is not.
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..SLIDE_STEPS {
            let mid = (lo + hi) / 2.0;
            if ok(&(v + (target - v) * mid)) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let q = v + (target - v) * lo;
        if lo > 0.0 && q != v {
            out.push(q);
            continue;
        }
        // The corner cut: a → p and q → c lie on the old segments (checked for rounding).
        let cut = |ctx: &mut RunContext<'_>, t: Real| {
            let (p, q) = (v + (a - v) * t, v + (c - v) * t);
            (p != v
                && q != v
                && ctx.is_motion_valid(&p, &q)
                && ctx.is_motion_valid(&a, &p)
                && ctx.is_motion_valid(&q, &c))
            .then_some((p, q))
        };
        let mut t = 0.5;
        let mut found = None;
        for _ in 0..SLIDE_STEPS {
            if let Some(pq) = cut(ctx, t) {
                found = Some(pq);
                break;
            }
            t /= 2.0;
        }
        match found {
            Some((p, q)) => {
                out.push(p);
                out.push(q);
            }
            None => out.push(v),
        }
    }
    out.push(pts[pts.len() - 1]);
    *pts = out;
}

/// Random shortcuts per pass: this many per vertex, plus [`SHORTCUTS_MIN`].
const SHORTCUTS_PER_VERTEX: usize = 2;
const SHORTCUTS_MIN: usize = 8;
/// Length of the local shortcuts' window, in densification steps.
const LOCAL_WINDOW_STEPS: Real = 8.0;

/// The point at arc length `s` (m) along `pts`, and the index of the segment it lies on.
fn point_at(pts: &[Point2], s: Real) -> (usize, Point2) {
    let mut acc = 0.0;
    for k in 0..pts.len() - 1 {
        let l = (pts[k + 1] - pts[k]).norm();
        if acc + l >= s && l > 0.0 {
            return (
                k,
                pts[k] + (pts[k + 1] - pts[k]) * ((s - acc) / l).clamp(0.0, 1.0),
            );
        }
        acc += l;
    }
    (pts.len() - 2, pts[pts.len() - 1])
}

/// Tries `tries` shortcuts between two random points of the path: when the straight motion
/// between them is valid (and the two pieces that join them to the path's vertices pass their
/// own check), the part in between is replaced by it. Every other pair is local (the second
/// point at most `window` m after the first): on a long path two uniform points are mostly
/// separated by obstacles, while the slack left near a corner is removed by a short cut.
fn random_shortcuts(ctx: &mut RunContext<'_>, pts: &mut Vec<Point2>, tries: usize, window: Real) {
    for k in 0..tries {
        if pts.len() < 3 {
            return;
        }
        let total = path_length(pts);
        let s1 = ctx.uniform() * total;
        let s2 = if k % 2 == 0 {
            ctx.uniform() * total
        } else {
            (s1 + ctx.uniform() * window).min(total)
        };
        let (s1, s2) = if s1 <= s2 { (s1, s2) } else { (s2, s1) };
        let (i, p) = point_at(pts, s1);
        let (j, q) = point_at(pts, s2);
        if j <= i {
            continue; // same segment: nothing to cut
        }
        if !ctx.is_motion_valid(&p, &q) {
            continue;
        }
        // The pieces from vertex i to p and from q to vertex j + 1 lie on valid segments up to
        // rounding: checked too, so every segment of the result has passed its own test.
        if !(ctx.is_motion_valid(&pts[i], &p) && ctx.is_motion_valid(&q, &pts[j + 1])) {
            continue;
        }
        let mut next = Vec::with_capacity(pts.len());
        next.extend_from_slice(&pts[..=i]);
        for x in [p, q] {
            if next.last() != Some(&x) {
                next.push(x);
            }
        }
        for &x in &pts[j + 1..] {
            if next.last() != Some(&x) {
                next.push(x);
            }
        }
        if path_length(&next) < total {
            *pts = next;
        }
    }
}

/// A path being tightened pass by pass: never longer than the path it started from, same
/// first and last point, every segment checked.
pub(crate) struct Taut {
    path: Vec<Point2>,
    len: Real,
    passes: usize,
    done: bool,
}

impl Taut {
    /// Starts from a valid path.
    pub(crate) fn new(path: Vec<Point2>) -> Self {
        let len = path_length(&path);
        Taut {
            path,
            len,
            passes: 0,
            done: false,
        }
    }

    /// True once a pass gained less than [`MIN_GAIN`], or failed, or [`MAX_PASSES`] ran.
    pub(crate) fn done(&self) -> bool {
        self.done
    }

    /// The current path.
    pub(crate) fn path(&self) -> &[Point2] {
        &self.path
    }

    /// Length of the current path (m).
    pub(crate) fn length(&self) -> Real {
        self.len
    }

    /// A cheap first step before the passes: the forward shortcut over the path's own vertices
    /// (not densified). A connect path's vertices are up to 3 steps apart, so this makes about
    /// as many motion checks as the path has vertices, where a pass on the densified path makes
    /// several per step of length; the passes afterwards start from its result. Does not count
    /// as a pass and never ends the tightening.
    pub(crate) fn shortcut_vertices(&mut self, ctx: &mut RunContext<'_>) {
        if let Some(next) = forward_shortcut(ctx, &self.path) {
            self.keep_if_shorter(next);
        }
    }

    /// One slide of the current vertices (see [`slide`]), not counted as a pass either.
    pub(crate) fn slide_vertices(&mut self, ctx: &mut RunContext<'_>) {
        let mut next = self.path.clone();
        slide(ctx, &mut next);
        self.keep_if_shorter(next);
    }

    fn keep_if_shorter(&mut self, next: Vec<Point2>) {
        let l = path_length(&next);
        if l < self.len {
            self.path = next;
            self.len = l;
        }
    }

    /// One pass with densification step `spacing` (m); true when the path got shorter.
    pub(crate) fn pass(&mut self, ctx: &mut RunContext<'_>, spacing: Real) -> bool {
        if self.done {
            return false;
        }
        self.passes += 1;
        let Some(mut next) = forward_shortcut(ctx, &densify(&self.path, spacing)) else {
            self.done = true;
            return false;
        };
        slide(ctx, &mut next);
        let tries = SHORTCUTS_MIN + SHORTCUTS_PER_VERTEX * next.len();
        random_shortcuts(ctx, &mut next, tries, LOCAL_WINDOW_STEPS * spacing);
        let l = path_length(&next);
        if l >= self.len {
            self.done = true;
            return false;
        }
        let gain = (self.len - l) / self.len;
        self.path = next;
        self.len = l;
        self.done = gain < MIN_GAIN || self.passes >= MAX_PASSES;
        true
    }
}

/// The path tightened until [`Taut::done`] (see the module comment); the tests' shorthand.
#[cfg(test)]
pub(crate) fn tighten(ctx: &mut RunContext<'_>, path: &[Point2], spacing: Real) -> Vec<Point2> {
    let mut t = Taut::new(path.to_vec());
    while !t.done() {
        t.pass(ctx, spacing);
    }
    t.path
}

/// Cuts `path` where it first enters the closed disc of radius `tol` (m) about `goal`: the
/// entry point, pulled 1e-9 × `tol` inside, replaces the rest. A path that ends at the goal's
/// centre gets shorter by about `tol`. The new last segment is checked; on failure (rounding)
/// or when the path never enters the disc, the path is returned unchanged.
pub(crate) fn end_at_goal_disc(
    ctx: &mut RunContext<'_>,
    path: &[Point2],
    goal: &Point2,
    tol: Real,
) -> Vec<Point2> {
    let r = tol * (1.0 - 1e-9);
    if path.is_empty() || r <= 0.0 {
        return path.to_vec();
    }
    if (path[0] - goal).norm() <= r {
        return vec![path[0]];
    }
    for k in 1..path.len() {
        let (a, b) = (path[k - 1], path[k]);
        if (b - goal).norm() > r {
            continue;
        }
        // |a + t (b − a) − g|² = r², smallest root in [0, 1] (a is outside, b inside).
        let d = b - a;
        let f = a - goal;
        let (qa, qb, qc) = (d.norm_squared(), 2.0 * f.dot(&d), f.norm_squared() - r * r);
        let disc = (qb * qb - 4.0 * qa * qc).max(0.0);
        let t = ((-qb - disc.sqrt()) / (2.0 * qa)).clamp(0.0, 1.0);
        let e = a + d * t;
        let mut out = path[..k].to_vec();
        if (e - goal).norm() <= tol && e != a && ctx.is_motion_valid(&a, &e) {
            out.push(e);
        } else {
            out.push(b);
        }
        return out;
    }
    path.to_vec()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Bounds, Obstacle, World};
    use crate::planning::{shortest_path, Problem, ShortestPathOptions, Termination};

    fn world_with_box() -> World {
        let b = Bounds::new(Point2::new(0.0, 0.0), Point2::new(100.0, 100.0)).expect("bounds");
        let wall = Obstacle::Rect {
            min: Point2::new(40.0, 20.0),
            max: Point2::new(60.0, 80.0),
        };
        World::new(b, vec![wall]).expect("world")
    }

    #[test]
    fn a_detour_is_pulled_onto_the_corners_of_the_exact_shortest_path() {
        // Start (10, 50), goal (90, 50), a 20 × 60 m box in between: the shortest path goes over
        // the corners (40, 80) and (60, 80). A wide detour over y = 95 is tightened to within
        // 0.2 % of the visibility-graph length.
        let w = world_with_box();
        let (s, g) = (Point2::new(10.0, 50.0), Point2::new(90.0, 50.0));
        let problem = Problem::new(s, g, 0.0).expect("problem");
        let mut ctx = RunContext::new(problem, &w, Termination::iterations(1), 1);
        let detour = [s, Point2::new(10.0, 95.0), Point2::new(90.0, 95.0), g];
        let tight = tighten(&mut ctx, &detour, 2.0);
        let exact = shortest_path(&w, s, g, ShortestPathOptions::default())
            .expect("query")
            .expect("reachable");
        let ratio = path_length(&tight) / exact.length;
        assert!((1.0 - 1e-9..1.002).contains(&ratio), "ratio {ratio}");
        assert_eq!((tight[0], *tight.last().expect("end")), (s, g));
        assert!(tight.windows(2).all(|p| w.is_segment_valid(&p[0], &p[1])));
    }

    #[test]
    fn the_path_is_cut_where_it_enters_the_goal_disc() {
        let w = world_with_box();
        let (s, g) = (Point2::new(10.0, 10.0), Point2::new(30.0, 10.0));
        let problem = Problem::new(s, g, 0.5).expect("problem");
        let mut ctx = RunContext::new(problem, &w, Termination::iterations(1), 1);
        let cut = end_at_goal_disc(&mut ctx, &[s, g], &g, 0.5);
        assert_eq!(cut.len(), 2);
        assert!((path_length(&cut) - 19.5).abs() < 1e-6, "{cut:?}");
        assert!(problem.in_goal(&cut[1]));
    }
}
