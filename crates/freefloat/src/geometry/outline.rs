//! The closed collision test of [`crate::geometry::World`]: a disc or a convex polygon against a
//! closed segment (a point is a segment of length 0), by separating axes with closed
//! comparisons.
//!
//! parry's `intersection_test` (GJK) answers "intersecting" for a 10 m segment running 1e-7 m
//! outside a rotated rectangle's edge (its tolerance scales with the shapes), so the shortest
//! path, which runs δ = 1e-7 m outside the obstacles of a 100 m world, failed the check. Here
//! the only error is the rounding of a few products (1e-16 of the coordinates), far below the
//! contact tolerance the outlines are grown by.

use crate::math::{Point2, Real, Vector2};

/// An obstacle outline (already grown by the contact tolerance), world frame, m.
#[derive(Debug, Clone)]
pub(crate) enum Outline {
    /// A closed disc.
    Disc {
        /// Centre (m).
        center: Point2,
        /// Radius (m).
        radius: Real,
    },
    /// A closed convex polygon; vertices in either orientation (m).
    Convex(Vec<Point2>),
}

impl Outline {
    /// True when the closed segment `a b` meets the closed outline.
    pub(crate) fn touches_segment(&self, a: &Point2, b: &Point2) -> bool {
        match self {
            Outline::Disc { center, radius } => {
                let d = b - a;
                let len2 = d.norm_squared();
                let t = if len2 > 0.0 {
                    ((center - a).dot(&d) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                (a + d * t - center).norm_squared() <= radius * radius
            }
            Outline::Convex(vertices) => {
                // Separated iff some axis (an edge normal or the segment's normal) has the two
                // projections strictly apart.
                let n = vertices.len();
                let separated_along = |axis: Vector2| -> bool {
                    let (mut lo, mut hi) = (Real::INFINITY, Real::NEG_INFINITY);
                    for v in vertices {
                        let x = axis.dot(&v.coords);
                        lo = lo.min(x);
                        hi = hi.max(x);
                    }
                    let (sa, sb) = (axis.dot(&a.coords), axis.dot(&b.coords));
                    sa.max(sb) < lo || sa.min(sb) > hi
                };
                let d = b - a;
                if d != Vector2::zeros() && separated_along(Vector2::new(-d.y, d.x)) {
                    return false;
                }
                !(0..n).any(|i| {
                    let e = vertices[(i + 1) % n] - vertices[i];
                    separated_along(Vector2::new(-e.y, e.x))
                }) && !separated_along(Vector2::x())
                    && !separated_along(Vector2::y())
            }
        }
    }
}
