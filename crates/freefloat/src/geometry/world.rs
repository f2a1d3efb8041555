//! A 2D world: closed bounds and closed obstacles, with exact point, segment and clearance queries.

use super::bounds::Bounds;
use super::convert::{from_parry, to_parry};
use super::obstacle::{compile, guard_outline, Compiled, Obstacle};
use super::outline::Outline;
use crate::error::Result;
use crate::math::{Point2, Real};
use parry2d_f64::math::Pose;
use parry2d_f64::query;
use parry2d_f64::shape::Segment;

/// Bounds plus obstacles, in the world frame (m). Immutable once built; `Sync`, so one world is
/// shared by parallel benchmark runs.
#[derive(Clone)]
pub struct World {
    bounds: Bounds,
    obstacles: Vec<Obstacle>,
    /// The exact shapes, for distances (clearance).
    compiled: Vec<Compiled>,
    /// The outlines grown by `tolerance`, for the closed collision tests.
    guards: Vec<Outline>,
    /// Bounding boxes of `guards` (m), to skip far-away obstacles.
    guard_boxes: Vec<(Point2, Point2)>,
    tolerance: Real,
}

/// The contact tolerance relative to the size of the world (see [`World::tolerance`]).
pub const CONTACT_TOLERANCE_REL: Real = 1e-11;

impl std::fmt::Debug for World {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("World")
            .field("bounds", &self.bounds)
            .field("obstacles", &self.obstacles)
            .finish()
    }
}

impl World {
    /// Validates every obstacle (errors name `obstacles[i].field`) and builds the world.
    /// An empty obstacle list is a valid world.
    pub fn new(bounds: Bounds, obstacles: Vec<Obstacle>) -> Result<Self> {
        let compiled = obstacles
            .iter()
            .enumerate()
            .map(|(i, o)| compile(i, o))
            .collect::<Result<Vec<_>>>()?;
        let b = &bounds;
        let scale = [b.min.x, b.min.y, b.max.x, b.max.y]
            .iter()
            .fold(0.0, |m: Real, v| m.max(v.abs()));
        let (w, h) = b.extents();
        let tolerance = CONTACT_TOLERANCE_REL * scale.max(w).max(h);
        let guards = obstacles
            .iter()
            .enumerate()
            .map(|(i, o)| guard_outline(i, o, tolerance))
            .collect::<Result<Vec<_>>>()?;
        let guard_boxes = compiled
            .iter()
            .map(|c| {
                let e = crate::math::Vector2::new(2.0 * tolerance, 2.0 * tolerance);
                (c.aabb_min - e, c.aabb_max + e)
            })
            .collect();
        Ok(World {
            bounds,
            obstacles,
            compiled,
            guards,
            guard_boxes,
            tolerance,
        })
    }

    /// The contact tolerance (m): a point or segment closer than this to an obstacle is in
    /// collision (exactly: it meets the obstacle grown by the tolerance, see docs/decisions.md
    /// "Closed obstacles: one contact tolerance"). It is `1e-11 ×` the largest of the bounds'
    /// extents and coordinates, far above the rounding of coordinates (~1e-16 of them), so a
    /// point on a boundary is in collision whatever its coordinates; the planners, the validity
    /// checks and [`crate::planning::shortest_path`] all use it.
    pub fn tolerance(&self) -> Real {
        self.tolerance
    }

    /// The bounds (m).
    pub fn bounds(&self) -> &Bounds {
        &self.bounds
    }

    /// The obstacles as given (m).
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Index of the first obstacle that contains `p` (closed: the boundary and everything within
    /// [`World::tolerance`] counts), if any.
    pub fn obstacle_containing(&self, p: &Point2) -> Option<usize> {
        self.first_obstacle_hit(p, p)
    }

    /// True when `p` is inside the bounds and outside every obstacle.
    pub fn is_point_valid(&self, p: &Point2) -> bool {
        self.bounds.contains(p) && self.obstacle_containing(p).is_none()
    }

    /// True when the whole closed segment `a b` is inside the bounds and touches no obstacle.
    /// This is an exact test of the segment, not of samples along it.
    pub fn is_segment_valid(&self, a: &Point2, b: &Point2) -> bool {
        // The bounds are convex, so the segment is inside iff both ends are.
        if !self.bounds.contains(a) || !self.bounds.contains(b) {
            return false;
        }
        self.first_obstacle_hit(a, b).is_none()
    }

    /// Index of the first obstacle the closed segment `a b` touches (comes within
    /// [`World::tolerance`] of), if any.
    pub fn first_obstacle_hit(&self, a: &Point2, b: &Point2) -> Option<usize> {
        let (lo_x, hi_x) = if a.x < b.x { (a.x, b.x) } else { (b.x, a.x) };
        let (lo_y, hi_y) = if a.y < b.y { (a.y, b.y) } else { (b.y, a.y) };
        self.guards
            .iter()
            .zip(&self.guard_boxes)
            .position(|(g, (lo, hi))| {
                // Broad phase: boxes that do not overlap cannot touch (closed comparisons).
                !(hi_x < lo.x || lo_x > hi.x || hi_y < lo.y || lo_y > hi.y)
                    && g.touches_segment(a, b)
            })
    }

    /// Signed distance (m) from `p` to the nearest obstacle: positive outside, negative inside
    /// (minus the penetration depth), zero on a boundary; `+∞` in a world without obstacles.
    /// The bounds are not an obstacle and do not count.
    pub fn clearance(&self, p: &Point2) -> Real {
        let v = to_parry(p);
        let mut best = Real::INFINITY;
        for c in &self.compiled {
            let proj = c.shape.as_shape().project_point(&c.pose, v, false);
            let d = (from_parry(proj.point) - p).norm();
            let signed = if proj.is_inside { -d } else { d };
            best = best.min(signed);
        }
        best
    }

    /// Distance (m) from the segment `a b` to the nearest obstacle, 0 when it touches one;
    /// `+∞` without obstacles. Used for the path statistic `solution_clearance`.
    pub fn segment_clearance(&self, a: &Point2, b: &Point2) -> Real {
        let segment = Segment::new(to_parry(a), to_parry(b));
        let identity = Pose::identity();
        let mut best = Real::INFINITY;
        for c in &self.compiled {
            let d = query::distance(&c.pose, c.shape.as_shape(), &identity, &segment)
                .map_or(0.0, |r| r.distance);
            best = best.min(d);
        }
        best
    }

    /// Free area (m²) estimated as the bounds' area minus the obstacles' areas (overlaps and
    /// parts outside the bounds are counted once per obstacle, so this under-estimates the free
    /// area; floored at 10 % of the bounds). Used only by RRT*'s neighbourhood constant γ.
    pub fn free_area_estimate(&self) -> Real {
        let total = self.bounds.area();
        let occupied: Real = self.obstacles.iter().map(|o| o.area()).sum();
        (total - occupied).max(0.1 * total)
    }
}
