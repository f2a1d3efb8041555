//! Exact distances between every body of the arm (the base's box, every link's capsule or box)
//! and every obstacle, with obstacles fixed in the inertial frame (debris, target) or in the base
//! frame (the servicer's own solar arrays). Distances come from parry2d's exact shape-shape
//! queries and are signed: a body penetrating an obstacle has minus the penetration depth (the
//! contact query's signed distance), touching is 0.
//!
//! Self-collision (issue: links folding into the robot's own base) is checked as
//! n − 1 extra *self columns* after the obstacles (n joints, [`ArmObstacles::columns`]), so every consumer of
//! [`ArmObstacles::all_clear`], [`ArmObstacles::body_distances`] and
//! [`ArmObstacles::closest`] (kinematic layer, arm checker, exact trajectory check) requires the
//! same clearance of them as of the obstacles:
//!
//! * column `self:base` (the base's shape): links 2..n (not adjacent to the base) by their
//!   whole shape; link 1, which is mounted on the base and touches it at the mount by
//!   construction, by its **distal end cap** only (the ball of the capsule's radius at the end of
//!   its segment away from the joint; for a box link, the centre of its distal face with half
//!   its thickness). With joint 1 on a face of a convex base and the link shorter than the
//!   distance from the mount to the face's edges (the paper robot: mount at the middle of the
//!   1 m face, link 0.5 m), the link's segment then stays in front of the face whenever its end
//!   cap is `c` clear of the box, which is the joint-limit-like rule
//!   `|q1| <= acos((r + c) / l) = π/2 − asin((r + c) / l)` (r capsule radius, c clearance,
//!   l link length) expressed as a distance, so it enters the motion checks like any distance.
//! * column `self:<link k>` (k = 1..n − 2): links k + 2..n vs link k (adjacent links are
//!   joined at a joint and not checked); on the 3-joint arm that is link 3 vs link 1.
//!
//! Pairs a column does not apply to (the base vs itself, link 1 vs link 1, ...) are `+∞`.
//! The conservative motion bounds stay valid for self columns: a distance does not depend on
//! the frame it is computed in, and in the frame of the pair's proximal body (the base, or
//! link k) only joint motions move the distal body, each point by at most
//! `Σ_i reach_i |Δq_i| <= Σ_i g_i |Δq_i|` ([`PlanarArm::motion_gains`] includes each reach).

use super::joint_vec::MAX_BODIES;
use super::planar_arm::{ArmPose, LocalShape, PlanarArm};
use crate::error::{Error, Result};
use crate::geometry::{compile, parry_pose, Compiled, Obstacle, RoundedConvex};
use crate::math::{Point2, Real, Vector2};
use parry2d_f64::math::{Pose, Vector};
use parry2d_f64::query;
use parry2d_f64::shape::{Ball, Capsule, Cuboid, Shape};

/// Which frame an obstacle is fixed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObstacleFrame {
    /// Fixed in the inertial frame.
    Inertial,
    /// Fixed in the base body frame (moves with the base).
    Base,
}

/// The smallest distance of one body, and the obstacle it is reached at.
#[derive(Debug, Clone, PartialEq)]
pub struct BodyDistance {
    /// Body index (0 = base, k = link k).
    pub body: usize,
    /// Column index: obstacle in [`ArmObstacles::names`] order (inertial first, then
    /// base-frame), then the self columns (see [`ArmObstacles::column_name`]).
    pub obstacle: usize,
    /// Signed distance (m): negative = penetration depth.
    pub distance: Real,
}

/// Obstacles of a capture problem, compiled for exact queries.
#[derive(Clone)]
pub struct ArmObstacles {
    obstacles: Vec<(ObstacleFrame, Obstacle)>,
    compiled: Vec<Compiled>,
    /// Each obstacle as a rounded convex polygon in its own frame (inertial or base) for the
    /// closed-form distance of [`ArmObstacles::all_clear`] (`None`: too many vertices).
    outlines: Vec<Option<RoundedConvex>>,
    names: Vec<String>,
}

impl std::fmt::Debug for ArmObstacles {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ArmObstacles")
            .field("names", &self.names)
            .finish()
    }
}

/// A body's shape placed in the inertial frame: the parry shape, its bounding box and the same
/// shape as a rounded convex polygon.
struct Placed {
    kind: PlacedShape,
    lo: Point2,
    hi: Point2,
    outline: RoundedConvex,
}

enum PlacedShape {
    Capsule(Capsule, Pose),
    Box(Cuboid, Pose),
}

impl Placed {
    fn shape(&self) -> (&dyn Shape, &Pose) {
        match &self.kind {
            PlacedShape::Capsule(s, p) => (s, p),
            PlacedShape::Box(s, p) => (s, p),
        }
    }
    fn aabb(&self) -> (Point2, Point2) {
        (self.lo, self.hi)
    }
}

/// Closed-form decisions within this much (m) of the threshold are left to parry's query, so
/// that every decision is the one parry makes: parry's GJK distances differ from the closed form
/// by up to 9e-8 m (measured on 200 000 random capsule–box, capsule–capsule and
/// capsule–polygon pairs; the closed form matches hand formulas to 1e-12 m), ten times less
/// than this margin.
const DECISION_MARGIN_M: Real = 1e-6;

/// Whether two shapes whose exact signed distance parry gives by `exact` are at least
/// `threshold` (m) apart, decided from their rounded convex outlines where the closed form
/// ([`RoundedConvex::distance`]) leaves no doubt: disjoint polygons at a distance not within
/// [`DECISION_MARGIN_M`] of the threshold, or overlapping polygons (signed distance at most
/// minus the sum of the radii) with that well below the threshold.
fn at_least(
    a: &RoundedConvex,
    b: &RoundedConvex,
    threshold: Real,
    exact: impl FnOnce() -> Real,
) -> bool {
    match a.distance(b) {
        Some(d) if (d - threshold).abs() > DECISION_MARGIN_M => d >= threshold,
        None if -(a.radius + b.radius) < threshold - DECISION_MARGIN_M => false,
        _ => exact() >= threshold,
    }
}

/// Exact signed distance (m) of two placed shapes: the distance when apart, minus the
/// penetration depth when they overlap (an unsupported pair would be a bug and counts as
/// touching to stay safe).
fn shape_distance(a: (&dyn Shape, &Pose), b: (&dyn Shape, &Pose)) -> Real {
    signed_distance(a.1, a.0, b.1, b.0)
}

/// [`shape_distance`] of shapes at poses `p1`, `p2`: parry's distance is 0 for overlapping
/// shapes, so an overlap asks the contact query for the (negative) penetration depth.
pub(crate) fn signed_distance(p1: &Pose, s1: &dyn Shape, p2: &Pose, s2: &dyn Shape) -> Real {
    match query::distance(p1, s1, p2, s2) {
        Ok(d) if d.distance > 0.0 => d.distance,
        Ok(_) => query::contact(p1, s1, p2, s2, 0.0)
            .ok()
            .flatten()
            .map_or(0.0, |c| c.dist.min(0.0)),
        Err(_) => 0.0,
    }
}

/// A lower bound (m) of the distance between two sets from their axis-aligned bounding boxes
/// `(min, max)`: the larger per-axis gap (negative when the boxes overlap).
fn aabb_gap(a: (Point2, Point2), b: (Point2, Point2)) -> Real {
    let gap_x = (b.0.x - a.1.x).max(a.0.x - b.1.x);
    let gap_y = (b.0.y - a.1.y).max(a.0.y - b.1.y);
    gap_x.max(gap_y)
}

fn rename(err: Error, prefix: &str) -> Error {
    err.map_field(|f| f.replacen("obstacles[", &format!("{prefix}["), 1))
}

impl ArmObstacles {
    /// Validates and compiles the obstacles; errors name `obstacles_inertial[i].field` or
    /// `obstacles_base[i].field`.
    pub fn new(inertial: Vec<Obstacle>, base: Vec<Obstacle>) -> Result<ArmObstacles> {
        let mut out = ArmObstacles {
            obstacles: Vec::new(),
            compiled: Vec::new(),
            outlines: Vec::new(),
            names: Vec::new(),
        };
        for (frame, list, prefix) in [
            (ObstacleFrame::Inertial, inertial, "obstacles_inertial"),
            (ObstacleFrame::Base, base, "obstacles_base"),
        ] {
            for (i, o) in list.into_iter().enumerate() {
                out.compiled
                    .push(compile(i, &o).map_err(|e| rename(e, prefix))?);
                out.names.push(format!("{prefix}[{i}] ({})", o.describe()));
                out.outlines.push(match &o {
                    Obstacle::Circle { center, radius } => {
                        Some(RoundedConvex::disc(*center, *radius))
                    }
                    _ => o
                        .to_polygon(0)
                        .and_then(|p| RoundedConvex::new(p.vertices(), 0.0)),
                });
                out.obstacles.push((frame, o));
            }
        }
        Ok(out)
    }

    /// Number of obstacles (both frames), without the self columns.
    pub fn len(&self) -> usize {
        self.compiled.len()
    }

    /// Number of self-collision columns of `arm`: one per body that has a non-adjacent distal
    /// body (the base and links 1..n − 2), n − 1 for n joints.
    pub fn self_columns(arm: &PlanarArm) -> usize {
        arm.n_joints() - 1
    }

    /// Number of distance columns: the obstacles and the self columns of `arm`.
    pub fn columns(&self, arm: &PlanarArm) -> usize {
        self.compiled.len() + Self::self_columns(arm)
    }

    /// Name of distance column `j`: the obstacle's name, or `self:base` / `self:<link k name>`.
    pub fn column_name(&self, arm: &PlanarArm, j: usize) -> String {
        match j.checked_sub(self.compiled.len()) {
            None => self.names[j].clone(),
            Some(k) => format!("self:{}", arm.names[k]),
        }
    }

    /// True without obstacles.
    pub fn is_empty(&self) -> bool {
        self.compiled.is_empty()
    }

    /// Obstacle names as messages spell them: `obstacles_inertial[0] (circle at ...)`.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The obstacles with their frames.
    pub fn obstacles(&self) -> &[(ObstacleFrame, Obstacle)] {
        &self.obstacles
    }

    /// World pose of obstacle `j` for a base at `base` (m) with attitude θ0 (rad).
    fn obstacle_pose(&self, j: usize, base: &Point2, theta0: Real) -> Pose {
        let c = &self.compiled[j];
        match self.obstacles[j].0 {
            ObstacleFrame::Inertial => c.pose,
            ObstacleFrame::Base => parry_pose(base.x, base.y, theta0) * c.pose,
        }
    }

    fn place(arm: &PlanarArm, pose: &ArmPose, body: usize) -> Option<Placed> {
        let shape = arm.shapes[body]?;
        let (origin, angle) = if body == 0 {
            (pose.base, pose.theta0)
        } else {
            (pose.joints[body - 1], pose.alpha[body - 1])
        };
        let (s, c) = pose.rotation[body];
        let to_world = |v: &Vector2| origin + Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y);
        Some(match shape {
            LocalShape::Capsule { a, b, radius } => {
                let (wa, wb) = (to_world(&a), to_world(&b));
                Placed {
                    kind: PlacedShape::Capsule(
                        Capsule::new(Vector::new(wa.x, wa.y), Vector::new(wb.x, wb.y), radius),
                        Pose::identity(),
                    ),
                    lo: Point2::new(wa.x.min(wb.x) - radius, wa.y.min(wb.y) - radius),
                    hi: Point2::new(wa.x.max(wb.x) + radius, wa.y.max(wb.y) + radius),
                    outline: RoundedConvex::capsule(wa, wb, radius),
                }
            }
            LocalShape::Box { center, half } => {
                let wc = to_world(&center);
                let ex = Vector2::new(
                    c.abs() * half.x + s.abs() * half.y,
                    s.abs() * half.x + c.abs() * half.y,
                );
                let corner = |sx: Real, sy: Real| {
                    to_world(&(center + Vector2::new(sx * half.x, sy * half.y)))
                };
                let corners = [
                    corner(-1.0, -1.0),
                    corner(1.0, -1.0),
                    corner(1.0, 1.0),
                    corner(-1.0, 1.0),
                ];
                Placed {
                    kind: PlacedShape::Box(
                        Cuboid::new(Vector::new(half.x, half.y)),
                        parry_pose(wc.x, wc.y, angle),
                    ),
                    lo: wc - ex,
                    hi: wc + ex,
                    outline: RoundedConvex::from_array(corners, 0.0),
                }
            }
        })
    }

    fn exact(&self, placed: &Placed, j: usize, pose: &ArmPose) -> Real {
        let (shape, p) = placed.shape();
        let op = self.obstacle_pose(j, &pose.base, pose.theta0);
        // Every pair used here (capsule/cuboid vs ball/cuboid/convex polygon) is supported by
        // parry; an unsupported pair would be a bug and counts as touching to stay safe.
        signed_distance(p, shape, &op, self.compiled[j].shape.as_shape())
    }

    /// The distal end cap of link 1 (see the module documentation), in the inertial frame.
    fn end_cap(arm: &PlanarArm, pose: &ArmPose) -> Option<(Ball, Pose)> {
        Self::end_cap_disc(arm, pose).map(|d| {
            let c = d.vertices()[0];
            (Ball::new(d.radius), parry_pose(c.x, c.y, 0.0))
        })
    }

    /// [`ArmObstacles::end_cap`] as a disc.
    fn end_cap_disc(arm: &PlanarArm, pose: &ArmPose) -> Option<RoundedConvex> {
        let shape = arm.shapes[1]?;
        let (local, radius) = match shape {
            LocalShape::Capsule { a, b, radius } => {
                (if b.norm() >= a.norm() { b } else { a }, radius)
            }
            LocalShape::Box { center, half } => (center + Vector2::new(half.x, 0.0), half.y),
        };
        let (s, c) = pose.rotation[1];
        let o = pose.joints[0];
        let w = o + Vector2::new(c * local.x - s * local.y, s * local.x + c * local.y);
        Some(RoundedConvex::disc(w, radius))
    }

    /// Self distance of `body` in self column `k` (`+∞` where the pair is not checked).
    fn self_distance(arm: &PlanarArm, pose: &ArmPose, body: usize, k: usize) -> Real {
        let dist = shape_distance;
        let other = match (k, body) {
            (0, 1) => {
                let (Some(base), Some((ball, at))) =
                    (Self::place(arm, pose, 0), Self::end_cap(arm, pose))
                else {
                    return Real::INFINITY;
                };
                return dist(base.shape(), (&ball, &at));
            }
            (k, b) if b >= k + 2 => k,
            _ => return Real::INFINITY,
        };
        match (Self::place(arm, pose, body), Self::place(arm, pose, other)) {
            (Some(a), Some(b)) => dist(a.shape(), b.shape()),
            _ => Real::INFINITY,
        }
    }

    /// True when every body with a shape is at least `threshold` (m, ≥ 0) from every obstacle
    /// and every self-collision pair (see the module documentation) is at least `threshold`
    /// apart.
    /// Obstacles whose bounding box (inertial) or circumscribed disc of the bounding box (base
    /// frame, carried by the base pose) is farther than `threshold` from the body's bounding box
    /// are skipped (their exact distance is larger still).
    ///
    /// Each remaining distance is decided in closed form where that is clear-cut (see
    /// [`at_least`]), else by parry's exact query: the same answer, a few times faster.
    pub fn all_clear(&self, arm: &PlanarArm, pose: &ArmPose, threshold: Real) -> bool {
        let mut placed: [Option<Placed>; MAX_BODIES] = Default::default();
        let placed = &mut placed[..=arm.n_joints()];
        for (body, slot) in placed.iter_mut().enumerate() {
            *slot = Self::place(arm, pose, body);
        }
        let base_rotation = pose.rotation[0];
        for p in placed.iter().flatten() {
            let (lo, hi) = p.aabb();
            for j in 0..self.compiled.len() {
                let c = &self.compiled[j];
                match self.obstacles[j].0 {
                    ObstacleFrame::Inertial => {
                        if aabb_gap((lo, hi), (c.aabb_min, c.aabb_max)) > threshold {
                            continue;
                        }
                    }
                    ObstacleFrame::Base => {
                        // The base-frame box's circumscribed disc, carried by the base pose.
                        let centre = c.aabb_min + (c.aabb_max - c.aabb_min) / 2.0;
                        let r = (c.aabb_max - c.aabb_min).norm() / 2.0;
                        let (s, co) = base_rotation;
                        let w = Point2::new(
                            pose.base.x + co * centre.x - s * centre.y,
                            pose.base.y + s * centre.x + co * centre.y,
                        );
                        let dx = (lo.x - w.x).max(w.x - hi.x).max(0.0);
                        let dy = (lo.y - w.y).max(w.y - hi.y).max(0.0);
                        if (dx * dx + dy * dy).sqrt() - r > threshold {
                            continue;
                        }
                    }
                }
                let exact = || self.exact(p, j, pose);
                let clear = match (&self.outlines[j], self.obstacles[j].0) {
                    (Some(o), ObstacleFrame::Inertial) => at_least(&p.outline, o, threshold, exact),
                    (Some(o), ObstacleFrame::Base) => {
                        let o = o.moved(base_rotation, &pose.base);
                        at_least(&p.outline, &o, threshold, exact)
                    }
                    (None, _) => exact() >= threshold,
                };
                if !clear {
                    return false;
                }
            }
        }
        Self::self_pairs_clear(arm, pose, placed, threshold)
    }

    /// The self pairs of the module documentation, each skipped when the bounding boxes are
    /// farther apart than `threshold` (the exact distance is larger still).
    fn self_pairs_clear(
        arm: &PlanarArm,
        pose: &ArmPose,
        placed: &[Option<Placed>],
        threshold: Real,
    ) -> bool {
        let clear = |a: &Placed,
                     b: (&dyn Shape, &Pose),
                     b_outline: &RoundedConvex,
                     b_box: (Point2, Point2)| {
            aabb_gap(a.aabb(), b_box) > threshold
                || at_least(&a.outline, b_outline, threshold, || {
                    shape_distance(a.shape(), b)
                })
        };
        let Some(base) = &placed[0] else {
            return Self::link_pair_clear(placed, threshold);
        };
        for distal in placed[2..].iter().flatten() {
            if !clear(base, distal.shape(), &distal.outline, distal.aabb()) {
                return false;
            }
        }
        if let Some(disc) = Self::end_cap_disc(arm, pose) {
            let c = disc.vertices()[0];
            let r = Vector2::new(disc.radius, disc.radius);
            let (ball, at) = (Ball::new(disc.radius), parry_pose(c.x, c.y, 0.0));
            if !clear(base, (&ball, &at), &disc, (c - r, c + r)) {
                return false;
            }
        }
        Self::link_pair_clear(placed, threshold)
    }

    /// Every link against the links two or more joints further out (the link self pairs).
    fn link_pair_clear(placed: &[Option<Placed>], threshold: Real) -> bool {
        for k in 1..placed.len() {
            for b in k + 2..placed.len() {
                if let (Some(a), Some(b)) = (&placed[k], &placed[b]) {
                    if !(aabb_gap(a.aabb(), b.aabb()) > threshold
                        || at_least(&a.outline, &b.outline, threshold, || {
                            shape_distance(a.shape(), b.shape())
                        }))
                    {
                        return false;
                    }
                }
            }
        }
        true
    }

    /// Exact distance (m) of every body to every column (obstacles, then the self columns):
    /// `out[body * columns() + j]` (`+∞` for a body without a shape or a pair not checked).
    pub fn body_distances(&self, arm: &PlanarArm, pose: &ArmPose, out: &mut Vec<Real>) {
        out.clear();
        let n_self = Self::self_columns(arm);
        for body in 0..=arm.n_joints() {
            let placed = Self::place(arm, pose, body);
            for j in 0..self.compiled.len() {
                out.push(
                    placed
                        .as_ref()
                        .map_or(Real::INFINITY, |p| self.exact(p, j, pose)),
                );
            }
            for k in 0..n_self {
                out.push(Self::self_distance(arm, pose, body, k));
            }
        }
    }

    /// The smallest distance over bodies and columns (obstacles and self pairs), with the body
    /// and column (`None` when every distance is infinite).
    pub fn closest(&self, arm: &PlanarArm, pose: &ArmPose) -> Option<BodyDistance> {
        let mut d = Vec::new();
        self.body_distances(arm, pose, &mut d);
        let n = self.columns(arm);
        d.iter()
            .enumerate()
            .filter(|(_, v)| v.is_finite())
            .min_by(|a, b| a.1.total_cmp(b.1))
            .map(|(i, v)| BodyDistance {
                body: i / n.max(1),
                obstacle: i % n.max(1),
                distance: *v,
            })
    }

    /// Exact distance (m) from the point `p` (the end effector) to the nearest obstacle; `+∞`
    /// without obstacles.
    pub fn point_distance(&self, p: &Point2, base: &Point2, theta0: Real) -> Real {
        let ball = Ball::new(0.0);
        let at = parry_pose(p.x, p.y, 0.0);
        (0..self.compiled.len())
            .map(|j| {
                let op = self.obstacle_pose(j, base, theta0);
                signed_distance(&at, &ball, &op, self.compiled[j].shape.as_shape())
            })
            .fold(Real::INFINITY, Real::min)
    }
}
