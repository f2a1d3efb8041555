//! The validity-checker interface the planners see. [`World`] implements it for a point robot;
//! a whole-arm checker (every link against every obstacle along the motion) implements the same
//! trait and plugs into the same planners.

use crate::geometry::{Bounds, World};
use crate::math::{Point2, Real};

/// Decides which planar states (m, world frame) and straight motions between them are allowed.
pub trait StateValidityChecker: Sync {
    /// The box samples are drawn from (m).
    fn bounds(&self) -> Bounds;
    /// True when the state is allowed.
    fn is_valid(&self, p: &Point2) -> bool;
    /// True when the whole straight motion from `a` to `b` is allowed (exactly, not sampled).
    fn is_motion_valid(&self, a: &Point2, b: &Point2) -> bool;
    /// Signed distance (m) to the nearest obstacle; negative in collision.
    fn clearance(&self, p: &Point2) -> Real;
    /// Distance (m) from the motion `a b` to the nearest obstacle (0 when it touches one).
    fn motion_clearance(&self, a: &Point2, b: &Point2) -> Real;
    /// Why `p` is not valid ("outside the bounds ...", "inside obstacle 3 (circle ...)"), or
    /// `None` when it is valid.
    fn invalid_reason(&self, p: &Point2) -> Option<String>;
    /// Measure of the free space (m²), for RRT*'s neighbourhood constant.
    fn free_area(&self) -> Real;
    /// Relative sampling density at `p`, in [0, 1]: a uniform sample at `p` is kept with this
    /// probability (rejection sampling, at most 16 candidates per sample, then the last is
    /// taken). The default, 1 everywhere, is uniform sampling; the whole-arm checker weights by
    /// flexibility.
    fn sample_weight(&self, _p: &Point2) -> Real {
        1.0
    }
    /// Cost of the straight motion `a → b` in the tree (m). The default is its length; the
    /// whole-arm checker adds the paper's eq. 12 repulsion when `clearance.repulsion_weight > 0`.
    fn edge_cost(&self, a: &Point2, b: &Point2) -> Real {
        (b - a).norm()
    }
    /// True when [`edge_cost`](Self::edge_cost) is not the length (path shortcutting then keeps a
    /// detour that is cheaper than the straight line).
    fn has_edge_cost(&self) -> bool {
        false
    }
    /// A tree-growth hook (the paper's energy layer, §4.1, Fig. 9): may replace a new state `p`
    /// grown from `parent` by a nearby one; `uniform` draws from the run's generator. The default
    /// keeps `p` and draws nothing, so planners without the hook are unchanged. The planner
    /// checks the motion to the returned state and keeps `p` when it is not valid.
    fn refine_new_state(
        &self,
        _parent: &Point2,
        p: Point2,
        _uniform: &mut dyn FnMut() -> Real,
    ) -> Point2 {
        p
    }
}

impl StateValidityChecker for World {
    fn bounds(&self) -> Bounds {
        *World::bounds(self)
    }
    fn is_valid(&self, p: &Point2) -> bool {
        self.is_point_valid(p)
    }
    fn is_motion_valid(&self, a: &Point2, b: &Point2) -> bool {
        self.is_segment_valid(a, b)
    }
    fn clearance(&self, p: &Point2) -> Real {
        World::clearance(self, p)
    }
    fn motion_clearance(&self, a: &Point2, b: &Point2) -> Real {
        self.segment_clearance(a, b)
    }
    fn invalid_reason(&self, p: &Point2) -> Option<String> {
        let b = World::bounds(self);
        if !b.contains(p) {
            return Some(format!(
                "({}, {}) is outside the bounds [{}, {}] × [{}, {}]",
                p.x, p.y, b.min.x, b.max.x, b.min.y, b.max.y
            ));
        }
        self.obstacle_containing(p).map(|i| {
            format!(
                "({}, {}) is inside obstacle {} ({}); obstacles are closed, touching counts",
                p.x,
                p.y,
                // Numbered from 1, as in the paper, the figures and the capture messages.
                i + 1,
                self.obstacles()[i].describe()
            )
        })
    }
    fn free_area(&self) -> Real {
        self.free_area_estimate()
    }
}
