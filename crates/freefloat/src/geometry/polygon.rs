//! Convex polygons in the world frame with exact half-plane predicates.
//!
//! Used by the visibility graph of the exact shortest path (which needs the *open* interior: a
//! shortest path may graze a vertex or slide along an edge) and by the tests as an independent
//! oracle for parry's closed-set segment test.

use crate::math::{Point2, Real, Vector2};

/// A convex polygon, vertices counter-clockwise, no three consecutive collinear (m, world frame).
#[derive(Debug, Clone, PartialEq)]
pub struct ConvexPolygon2 {
    vertices: Vec<Point2>,
}

/// Twice the signed area of the triangle `a b c` (> 0 when counter-clockwise).
#[inline]
pub(crate) fn cross(a: &Point2, b: &Point2, c: &Point2) -> Real {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

impl ConvexPolygon2 {
    /// Builds from vertices in either orientation. Returns `None` when the vertices are not a
    /// strictly convex polygon of positive area (the caller turns that into an error naming the
    /// obstacle).
    pub fn new(mut vertices: Vec<Point2>) -> Option<Self> {
        if vertices.len() < 3 {
            return None;
        }
        let signed_area2: Real = (0..vertices.len())
            .map(|i| {
                let a = vertices[i];
                let b = vertices[(i + 1) % vertices.len()];
                a.x * b.y - b.x * a.y
            })
            .sum();
        if signed_area2 == 0.0 || !signed_area2.is_finite() {
            return None;
        }
        if signed_area2 < 0.0 {
            vertices.reverse();
        }
        let n = vertices.len();
        // Strict convexity: every turn is a left turn. Collinear or reflex vertices are rejected
        // rather than silently dropped so that a typo in a scenario file is reported.
        let all_left = (0..n)
            .all(|i| cross(&vertices[i], &vertices[(i + 1) % n], &vertices[(i + 2) % n]) > 0.0);
        // A star-shaped self-intersecting polygon can have only left turns; its winding sum is 4π.
        let mut winding = 0.0;
        for i in 0..n {
            let e1 = vertices[(i + 1) % n] - vertices[i];
            let e2 = vertices[(i + 2) % n] - vertices[(i + 1) % n];
            winding += e1.perp(&e2).atan2(e1.dot(&e2));
        }
        if !all_left || (winding - std::f64::consts::TAU).abs() > 1e-6 {
            return None;
        }
        Some(ConvexPolygon2 { vertices })
    }

    /// The vertices, counter-clockwise (m).
    pub fn vertices(&self) -> &[Point2] {
        &self.vertices
    }

    /// Area (m²).
    pub fn area(&self) -> Real {
        let n = self.vertices.len();
        0.5 * (0..n)
            .map(|i| {
                let a = self.vertices[i];
                let b = self.vertices[(i + 1) % n];
                a.x * b.y - b.x * a.y
            })
            .sum::<Real>()
    }

    /// True when `p` is strictly inside (not on the boundary), with tolerance `eps` (m).
    pub fn strictly_contains(&self, p: &Point2, eps: Real) -> bool {
        let n = self.vertices.len();
        (0..n).all(|i| {
            let a = self.vertices[i];
            let b = self.vertices[(i + 1) % n];
            // Signed distance of p to the left of edge a->b.
            cross(&a, &b, p) / (b - a).norm() > eps
        })
    }

    /// True when `p` is in the closed polygon.
    pub fn contains(&self, p: &Point2) -> bool {
        let n = self.vertices.len();
        (0..n).all(|i| cross(&self.vertices[i], &self.vertices[(i + 1) % n], p) >= 0.0)
    }

    /// The polygon grown outwards by `delta` (m): every edge moves out by `delta` and vertices
    /// move along their miters, so the result contains every point within `delta` of `self`.
    pub fn grown(&self, delta: Real) -> Option<ConvexPolygon2> {
        let v = &self.vertices;
        let n = v.len();
        let normal = |a: &Point2, b: &Point2| -> Vector2 {
            let e = (b - a).normalize();
            Vector2::new(e.y, -e.x) // outward for counter-clockwise order
        };
        let out = (0..n)
            .map(|i| {
                let n1 = normal(&v[(i + n - 1) % n], &v[i]);
                let n2 = normal(&v[i], &v[(i + 1) % n]);
                v[i] + (n1 + n2) * (delta / (1.0 + n1.dot(&n2)))
            })
            .collect();
        ConvexPolygon2::new(out)
    }

    /// The polygon clipped to the half-plane `{p : n·p <= c}` (Sutherland–Hodgman, one plane).
    /// Returns `None` when nothing of positive area is left.
    pub fn clip(&self, normal: Vector2, offset: Real) -> Option<ConvexPolygon2> {
        let n = self.vertices.len();
        let mut out = Vec::with_capacity(n + 1);
        for i in 0..n {
            let a = self.vertices[i];
            let b = self.vertices[(i + 1) % n];
            let da = normal.dot(&a.coords) - offset;
            let db = normal.dot(&b.coords) - offset;
            if da <= 0.0 {
                out.push(a);
            }
            if (da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0) {
                let t = da / (da - db);
                out.push(a + (b - a) * t);
            }
        }
        // Drop repeated and collinear vertices produced by clipping exactly through a vertex.
        let mut cleaned: Vec<Point2> = Vec::with_capacity(out.len());
        for p in out {
            if cleaned
                .last()
                .is_none_or(|q: &Point2| (q - p).norm() > 1e-12)
            {
                cleaned.push(p);
            }
        }
        while cleaned.len() > 1 && (cleaned[0] - cleaned[cleaned.len() - 1]).norm() <= 1e-12 {
            cleaned.pop();
        }
        let mut k = 0;
        while cleaned.len() >= 3 && k < cleaned.len() {
            let m = cleaned.len();
            if cross(
                &cleaned[(k + m - 1) % m],
                &cleaned[k],
                &cleaned[(k + 1) % m],
            )
            .abs()
                <= 1e-12
            {
                cleaned.remove(k);
                k = 0;
            } else {
                k += 1;
            }
        }
        ConvexPolygon2::new(cleaned)
    }
}

/// True when the segment `a b` passes through the open interior of `poly` over a length longer
/// than `eps` (m). Grazing a vertex or sliding along an edge does not count.
///
/// Cyrus–Beck clipping: the open interior is the intersection of the open half-planes to the
/// left of each edge; the part of the segment inside all of them is an interval of its parameter.
pub fn segment_enters_interior(poly: &ConvexPolygon2, a: &Point2, b: &Point2, eps: Real) -> bool {
    let d = b - a;
    let len = d.norm();
    let (mut t0, mut t1) = (0.0, 1.0);
    let verts = poly.vertices();
    let n = verts.len();
    for i in 0..n {
        let p = verts[i];
        let q = verts[(i + 1) % n];
        let edge = q - p;
        let elen = edge.norm();
        // Signed distance of the segment's points to the left of the edge, shrunk by eps:
        // inside means s(t) = s0 + t * ds > eps.
        let s0 = edge.perp(&(a - p)) / elen - eps;
        let ds = edge.perp(&d) / elen;
        if ds == 0.0 {
            if s0 <= 0.0 {
                return false;
            }
            continue;
        }
        let t = -s0 / ds;
        if ds > 0.0 {
            t0 = Real::max(t0, t);
        } else {
            t1 = Real::min(t1, t);
        }
        if t1 <= t0 {
            return false;
        }
    }
    (t1 - t0) * len > eps || (len == 0.0 && poly.strictly_contains(a, eps))
}
