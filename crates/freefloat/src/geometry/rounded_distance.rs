//! Exact distance between two *rounded convex polygons* in closed form: a convex polygon of 1
//! (a point), 2 (a segment) or more vertices, grown by a radius. Capsules (a segment and its
//! radius), discs (a point and its radius), boxes and convex polygons (radius 0) are all of this
//! kind, which covers every body–obstacle and body–body pair of the capture checks.
//!
//! When the two polygons (without their radii) are disjoint, their distance is reached at a
//! vertex of one of them, so it is the smallest point–segment distance between a vertex of one
//! and an edge of the other; the rounded shapes are that distance minus both radii apart.
//! Disjointness is decided by separating axes: the edge normals of both polygons (and, for a
//! segment, its direction too). Overlapping cores are reported as `None` — the caller's exact
//! penetration query handles those.
//!
//! This is what parry's GJK computes iteratively, a few times cheaper for these small shapes
//! (the capture's whole-arm checks call it millions of times per plan).

use crate::math::{Point2, Real};

/// Most vertices a shape may have here (larger polygons use the general query).
pub const MAX_VERTICES: usize = 8;

/// A convex polygon of 1 to [`MAX_VERTICES`] vertices (in order, either orientation) grown by
/// `radius` (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoundedConvex {
    len: usize,
    vertices: [Point2; MAX_VERTICES],
    /// The radius the polygon is grown by (m, ≥ 0).
    pub radius: Real,
}

impl RoundedConvex {
    /// The shape of `vertices` grown by `radius`; `None` without vertices or with more than
    /// [`MAX_VERTICES`].
    pub fn new(vertices: &[Point2], radius: Real) -> Option<RoundedConvex> {
        if vertices.is_empty() || vertices.len() > MAX_VERTICES {
            return None;
        }
        let mut v = [Point2::origin(); MAX_VERTICES];
        v[..vertices.len()].copy_from_slice(vertices);
        Some(RoundedConvex {
            len: vertices.len(),
            vertices: v,
            radius,
        })
    }

    /// The polygon of the `N` vertices (`N` from 1 to [`MAX_VERTICES`], checked at compile
    /// time) grown by `radius`.
    pub fn from_array<const N: usize>(vertices: [Point2; N], radius: Real) -> RoundedConvex {
        const { assert!(N >= 1 && N <= MAX_VERTICES) };
        let mut v = [Point2::origin(); MAX_VERTICES];
        v[..N].copy_from_slice(&vertices);
        RoundedConvex {
            len: N,
            vertices: v,
            radius,
        }
    }

    /// A disc of `radius` about `centre`.
    pub fn disc(centre: Point2, radius: Real) -> RoundedConvex {
        let mut v = [Point2::origin(); MAX_VERTICES];
        v[0] = centre;
        RoundedConvex {
            len: 1,
            vertices: v,
            radius,
        }
    }

    /// A capsule: the segment `a b` grown by `radius`.
    pub fn capsule(a: Point2, b: Point2, radius: Real) -> RoundedConvex {
        let mut v = [Point2::origin(); MAX_VERTICES];
        v[0] = a;
        v[1] = b;
        RoundedConvex {
            len: 2,
            vertices: v,
            radius,
        }
    }

    /// The vertices.
    pub fn vertices(&self) -> &[Point2] {
        &self.vertices[..self.len]
    }

    /// The same shape moved by the rigid motion `p ↦ R(angle given as (sin, cos)) p + t`.
    pub fn moved(&self, (s, c): (Real, Real), t: &Point2) -> RoundedConvex {
        let mut out = *self;
        for v in out.vertices[..self.len].iter_mut() {
            *v = Point2::new(t.x + c * v.x - s * v.y, t.y + s * v.x + c * v.y);
        }
        out
    }

    /// Edge `i` (`(v_i, v_{i+1})`, the last closing the polygon); a segment has one edge, a
    /// point one degenerate edge.
    fn edge(&self, i: usize) -> (Point2, Point2) {
        let v = self.vertices();
        (v[i], v[(i + 1) % v.len()])
    }

    fn edges(&self) -> usize {
        if self.len <= 2 {
            1
        } else {
            self.len
        }
    }

    /// `[min, max]` of the vertices projected on `axis`.
    fn project(&self, axis: (Real, Real)) -> (Real, Real) {
        self.vertices()
            .iter()
            .map(|p| p.x * axis.0 + p.y * axis.1)
            .fold((Real::INFINITY, Real::NEG_INFINITY), |(lo, hi), x| {
                (lo.min(x), hi.max(x))
            })
    }

    /// True when an edge normal of `self` (or a segment's direction) separates the two polygons
    /// strictly.
    fn separated_by_own_axes(&self, other: &RoundedConvex) -> bool {
        let axes = |d: (Real, Real)| {
            let (a, b) = (self.project(d), other.project(d));
            a.1 < b.0 || b.1 < a.0
        };
        if self.len == 1 {
            return false;
        }
        if self.len == 2 {
            let d = self.vertices[1] - self.vertices[0];
            return axes((d.x, d.y)) || axes((-d.y, d.x));
        }
        (0..self.len).any(|i| {
            let (a, b) = self.edge(i);
            let d = b - a;
            axes((-d.y, d.x))
        })
    }

    /// Distance (m) between the two polygons without their radii, `None` when they overlap or
    /// touch (no strictly separating axis).
    pub fn core_distance(&self, other: &RoundedConvex) -> Option<Real> {
        if self.len == 1 && other.len == 1 {
            let d = (self.vertices[0] - other.vertices[0]).norm();
            return (d > 0.0).then_some(d);
        }
        // Squared distances compared, one square root at the end (the same number: the root is
        // monotonic and correctly rounded).
        if !(self.separated_by_own_axes(other) || other.separated_by_own_axes(self)) {
            return None;
        }
        let one_way = |a: &RoundedConvex, b: &RoundedConvex| {
            let mut best = Real::INFINITY;
            for p in a.vertices() {
                for i in 0..b.edges() {
                    let (s, e) = b.edge(i);
                    best = best.min(point_segment_squared(p, &s, &e));
                }
            }
            best
        };
        Some(one_way(self, other).min(one_way(other, self)).sqrt())
    }

    /// Signed distance (m) of the rounded shapes when their polygons are disjoint (negative when
    /// the radii overlap), `None` when the polygons themselves overlap.
    pub fn distance(&self, other: &RoundedConvex) -> Option<Real> {
        self.core_distance(other)
            .map(|d| d - self.radius - other.radius)
    }
}

/// Squared distance (m²) from `p` to the segment `a b` (a point when `a = b`).
fn point_segment_squared(p: &Point2, a: &Point2, b: &Point2) -> Real {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + ab * t)).norm_squared()
}
