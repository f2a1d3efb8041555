//! What the best anytime planners do once a solution exists (Gammell, Srinivasa & Barfoot
//! 2014, Informed RRT*): sample only where a state can still shorten the path, and drop the
//! states that cannot.
//!
//! With start `s`, goal `g` and a goal region of radius `tol`, a state `x` can lie on a path
//! into the region shorter than `c` only if `|s − x| + |x − g| − tol < c` (the straight-line
//! distances bound any path's pieces from below, and the path may stop `tol` short of `g`):
//! the informed set is the ellipse with foci `s`, `g` and major axis `c + tol`.

use crate::math::{Point2, Real, Vector2};
use crate::planning::context::{RunContext, MAX_SAMPLE_TRIES};
use crate::planning::tree::{Tree, NO_PARENT};
use std::f64::consts::TAU;

/// The informed set of paths shorter than `cost` (m).
#[derive(Debug, Clone, Copy)]
pub(crate) struct InformedSet {
    start: Point2,
    goal: Point2,
    tolerance: Real,
    /// The path length (m) to beat.
    cost: Real,
    /// Major axis `cost + tol` (m).
    major: Real,
}

impl InformedSet {
    pub(crate) fn new(start: Point2, goal: Point2, tolerance: Real, cost: Real) -> Self {
        InformedSet {
            start,
            goal,
            tolerance,
            cost,
            major: cost + tolerance,
        }
    }

    /// The heuristic lower bound (m) on a path into the goal region through `x`.
    pub(crate) fn bound_through(&self, x: &Point2) -> Real {
        (x - self.start).norm() + (self.goal - x).norm() - self.tolerance
    }

    /// A sample uniform in the ellipse ∩ bounds (and kept with the checker's sample weight, as
    /// uniform samples are); after [`MAX_SAMPLE_TRIES`] candidates outside the bounds or
    /// rejected, a uniform sample of the bounds (never a hang).
    pub(crate) fn sample(&self, ctx: &mut RunContext<'_>) -> Point2 {
        let d = self.goal - self.start;
        let focal = d.norm();
        let r1 = self.major / 2.0;
        let r2 = (self.major * self.major - focal * focal).max(0.0).sqrt() / 2.0;
        let (ux, uy) = if focal > 0.0 {
            (d.x / focal, d.y / focal)
        } else {
            (1.0, 0.0)
        };
        let centre = self.start + d / 2.0;
        for _ in 0..MAX_SAMPLE_TRIES {
            // Uniform in the unit disc (√ of a uniform radius), stretched and turned.
            let r = ctx.uniform().sqrt();
            let t = TAU * ctx.uniform();
            let (a, b) = (r1 * r * t.cos(), r2 * r * t.sin());
            let p = centre + Vector2::new(ux * a - uy * b, uy * a + ux * b);
            if ctx.bounds.contains(&p) && ctx.keep_sample(&p) {
                return p;
            }
        }
        ctx.sample_uniform()
    }

    /// Removes every subtree of `tree` whose states all lie outside the informed set (none of
    /// them can be on a shorter path, nor lead to one); keeps any state with a kept descendant,
    /// so the tree stays connected. Returns the number of states removed.
    pub(crate) fn prune(
        &self,
        tree: &mut Tree,
        order: &mut Vec<u32>,
        keep: &mut Vec<bool>,
    ) -> usize {
        let before = tree.live();
        // Pre-order from the root; reversed, children come before their parents.
        order.clear();
        order.push(0);
        let mut i = 0;
        while i < order.len() {
            let n = order[i];
            order.extend(tree.children(n));
            i += 1;
        }
        keep.clear();
        keep.resize(tree.slots(), false);
        for &n in order.iter().rev() {
            // The states of the best path have bounds ≤ its cost; the margin keeps rounding
            // from dropping them.
            if self.bound_through(&tree.point(n)) <= self.cost * (1.0 + 1e-9) + 1e-9 {
                keep[n as usize] = true;
            }
            if keep[n as usize] {
                let p = tree.parent(n);
                if p != NO_PARENT {
                    keep[p as usize] = true;
                }
            }
        }
        keep[0] = true;
        for &n in order.iter() {
            // Topmost removable states only (their subtrees go with them).
            if !keep[n as usize] && tree.is_alive(n) && keep[tree.parent(n) as usize] {
                tree.remove_subtree(n);
            }
        }
        before - tree.live()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Bounds, World};
    use crate::planning::{Problem, Termination};

    fn world() -> World {
        let b = Bounds::new(Point2::new(0.0, 0.0), Point2::new(100.0, 100.0)).expect("bounds");
        World::new(b, vec![]).expect("world")
    }

    #[test]
    fn samples_are_uniform_in_the_ellipse() {
        // Foci (20, 50), (80, 50): focal distance 60; cost 70 with tolerance 0 → semi-axes 35
        // and √(70² − 60²)/2 = 18.03 m, inside the bounds, so no sample is clipped.
        let (s, g) = (Point2::new(20.0, 50.0), Point2::new(80.0, 50.0));
        let w = world();
        let problem = Problem::new(s, g, 0.0).expect("problem");
        let mut ctx = RunContext::new(problem, &w, Termination::iterations(1), 4);
        let set = InformedSet::new(s, g, 0.0, 70.0);
        let n = 20_000;
        let (mut sum, mut inner) = (Vector2::zeros(), 0usize);
        for _ in 0..n {
            let p = set.sample(&mut ctx);
            assert!(set.bound_through(&p) <= 70.0 + 1e-9, "{p:?}");
            sum += p - Point2::new(50.0, 50.0);
            // The ellipse scaled by 1/√2 about its centre holds half its area.
            let q = (p - Point2::new(50.0, 50.0)) * std::f64::consts::SQRT_2;
            let (a, b) = (35.0, (70.0f64 * 70.0 - 60.0 * 60.0).sqrt() / 2.0);
            if (q.x / a).powi(2) + (q.y / b).powi(2) <= 1.0 {
                inner += 1;
            }
        }
        // Mean at the centre within 4 standard errors (σ_x = a/2 = 17.5 m for a uniform disc).
        let mean = sum / n as Real;
        assert!(mean.x.abs() < 4.0 * 17.5 / (n as Real).sqrt(), "{mean:?}");
        let frac = inner as Real / n as Real;
        assert!(
            (frac - 0.5).abs() < 4.0 * (0.25 / n as Real).sqrt(),
            "{frac}"
        );
    }

    #[test]
    fn pruning_keeps_the_useful_states_and_their_ancestors() {
        // Start (0, 50), goal (100, 50), cost 110: a state is useful when its two distances
        // sum to at most 110. Tree: 0 root; 1 at (50, 80) (sum 116.6, useless) with child
        // 2 at (50, 60) (sum 102, useful); 3 at (10, 90) (useless leaf); 4 at (30, 50) useful.
        let mut tree = Tree::new(Point2::new(0.0, 50.0), 8);
        let a = tree.add(Point2::new(50.0, 80.0), 0);
        let b = tree.add(Point2::new(50.0, 60.0), a);
        let c = tree.add(Point2::new(10.0, 90.0), 0);
        let d = tree.add(Point2::new(30.0, 50.0), 0);
        let set = InformedSet::new(Point2::new(0.0, 50.0), Point2::new(100.0, 50.0), 0.0, 110.0);
        let removed = set.prune(&mut tree, &mut Vec::new(), &mut Vec::new());
        assert_eq!(removed, 1);
        assert!(tree.is_alive(a) && tree.is_alive(b) && tree.is_alive(d) && !tree.is_alive(c));
        assert_eq!(tree.nn.len(), 4);
    }
}
