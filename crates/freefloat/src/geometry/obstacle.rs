//! Obstacle shapes as the user describes them, and their validated, compiled form.

use super::convert::pose;
use super::outline::Outline;
use super::polygon::ConvexPolygon2;
use crate::error::{ensure_finite, Error, Result};
use crate::math::{Point2, Real, Vector2};
use parry2d_f64::math::{Pose, Vector};
use parry2d_f64::shape::{Ball, ConvexPolygon, Cuboid, Shape};

/// One obstacle in the world frame (m, rad). Obstacles are closed sets. Deserialized from the
/// files' tables (`kind = "circle"`, ...; docs/scenario-format.md); ranges are checked when the
/// obstacle is compiled, not while reading it.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Obstacle {
    /// A disc of `radius` (m) around `center` (m).
    Circle {
        /// Centre (m).
        center: Point2,
        /// Radius (m), > 0.
        radius: Real,
    },
    /// An axis-aligned rectangle `[min.x, max.x] × [min.y, max.y]` (m).
    Rect {
        /// Lower-left corner (m).
        min: Point2,
        /// Upper-right corner (m).
        max: Point2,
    },
    /// A rectangle of `half_extents` (m) rotated by `angle` (rad, counter-clockwise) about `center`.
    RotatedRect {
        /// Centre (m).
        center: Point2,
        /// Half width and half height before rotation (m), both > 0.
        half_extents: Vector2,
        /// Rotation (rad, counter-clockwise).
        #[serde(rename = "angle_rad")]
        angle: Real,
    },
    /// A convex polygon; vertices in either orientation, at least 3, strictly convex (m).
    Polygon {
        /// Vertices (m).
        vertices: Vec<Point2>,
    },
}

impl Obstacle {
    /// The shape's kind as spelled in scenario files.
    pub fn kind(&self) -> &'static str {
        match self {
            Obstacle::Circle { .. } => "circle",
            Obstacle::Rect { .. } => "rect",
            Obstacle::RotatedRect { .. } => "rotated_rect",
            Obstacle::Polygon { .. } => "polygon",
        }
    }

    /// A short human description used in error messages ("circle at (50, 50) r 10").
    pub fn describe(&self) -> String {
        match self {
            Obstacle::Circle { center, radius } => {
                format!("circle at ({}, {}) radius {}", center.x, center.y, radius)
            }
            Obstacle::Rect { min, max } => {
                format!("rect ({}, {})–({}, {})", min.x, min.y, max.x, max.y)
            }
            Obstacle::RotatedRect {
                center,
                half_extents,
                angle,
            } => format!(
                "rotated_rect at ({}, {}) half extents ({}, {}) angle {} rad",
                center.x, center.y, half_extents.x, half_extents.y, angle
            ),
            Obstacle::Polygon { vertices } => format!("polygon with {} vertices", vertices.len()),
        }
    }

    /// Area (m²).
    pub fn area(&self) -> Real {
        match self {
            Obstacle::Circle { radius, .. } => std::f64::consts::PI * radius * radius,
            Obstacle::Rect { min, max } => (max.x - min.x) * (max.y - min.y),
            Obstacle::RotatedRect { half_extents, .. } => 4.0 * half_extents.x * half_extents.y,
            Obstacle::Polygon { vertices } => {
                ConvexPolygon2::new(vertices.clone()).map_or(0.0, |p| p.area())
            }
        }
    }

    /// The obstacle as a convex polygon. Polygons and rectangles are exact; a circle becomes the
    /// regular `circle_segments`-gon *circumscribed* about it (it contains the disc, so paths
    /// that avoid it avoid the disc; its perimeter exceeds the circle's by the factor
    /// `tan(π/n)/(π/n)`, 1.0008 for n = 64).
    pub fn to_polygon(&self, circle_segments: usize) -> Option<ConvexPolygon2> {
        let verts = match self {
            Obstacle::Circle { center, radius } => {
                let n = circle_segments.max(3);
                let r = radius / (std::f64::consts::PI / n as Real).cos();
                (0..n)
                    .map(|i| {
                        let a = std::f64::consts::TAU * (i as Real) / (n as Real);
                        Point2::new(center.x + r * a.cos(), center.y + r * a.sin())
                    })
                    .collect()
            }
            Obstacle::Rect { min, max } => {
                vec![
                    *min,
                    Point2::new(max.x, min.y),
                    *max,
                    Point2::new(min.x, max.y),
                ]
            }
            Obstacle::RotatedRect {
                center,
                half_extents,
                angle,
            } => {
                let (s, c) = angle.sin_cos();
                [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                    .iter()
                    .map(|(sx, sy)| {
                        let lx = sx * half_extents.x;
                        let ly = sy * half_extents.y;
                        Point2::new(center.x + c * lx - s * ly, center.y + s * lx + c * ly)
                    })
                    .collect()
            }
            Obstacle::Polygon { vertices } => vertices.clone(),
        };
        // `None` only for shapes that fail validation (`World::new` rejects those first).
        ConvexPolygon2::new(verts)
    }
}

/// The parry shape of an obstacle, kept concrete so queries dispatch without a `Box`.
#[derive(Clone)]
pub(crate) enum ParryShape {
    Ball(Ball),
    Cuboid(Cuboid),
    Polygon(ConvexPolygon),
}

impl ParryShape {
    pub(crate) fn as_shape(&self) -> &dyn Shape {
        match self {
            ParryShape::Ball(s) => s,
            ParryShape::Cuboid(s) => s,
            ParryShape::Polygon(s) => s,
        }
    }
}

/// A validated obstacle ready for queries: parry shape, pose, and axis-aligned bounding box.
#[derive(Clone)]
pub(crate) struct Compiled {
    pub(crate) shape: ParryShape,
    pub(crate) pose: Pose,
    /// Bounding box (m), used to skip the exact test for far-away segments.
    pub(crate) aabb_min: Point2,
    pub(crate) aabb_max: Point2,
}

/// Validates `obstacle` (the error names `obstacles[index]` and the bad field) and compiles it.
pub(crate) fn compile(index: usize, obstacle: &Obstacle) -> Result<Compiled> {
    let field = |name: &str| format!("obstacles[{index}].{name}");
    match obstacle {
        Obstacle::Circle { center, radius } => {
            ensure_finite(&field("center"), &[center.x, center.y])?;
            ensure_finite(&field("radius"), &[*radius])?;
            if *radius <= 0.0 {
                return Err(Error::invalid(field("radius"), radius, "a radius > 0 m"));
            }
            let r = Vector2::new(*radius, *radius);
            Ok(Compiled {
                shape: ParryShape::Ball(Ball::new(*radius)),
                pose: pose(center.x, center.y, 0.0),
                aabb_min: center - r,
                aabb_max: center + r,
            })
        }
        Obstacle::Rect { min, max } => {
            ensure_finite(&field("min"), &[min.x, min.y])?;
            ensure_finite(&field("max"), &[max.x, max.y])?;
            if !(min.x < max.x && min.y < max.y) {
                return Err(Error::invalid(
                    format!("obstacles[{index}]"),
                    format!("min ({}, {}) max ({}, {})", min.x, min.y, max.x, max.y),
                    "min < max on both axes",
                ));
            }
            let c = nalgebra::center(min, max);
            let h = (max - min) / 2.0;
            Ok(Compiled {
                shape: ParryShape::Cuboid(Cuboid::new(Vector::new(h.x, h.y))),
                pose: pose(c.x, c.y, 0.0),
                aabb_min: *min,
                aabb_max: *max,
            })
        }
        Obstacle::RotatedRect {
            center,
            half_extents,
            angle,
        } => {
            ensure_finite(&field("center"), &[center.x, center.y])?;
            ensure_finite(&field("half_extents"), &[half_extents.x, half_extents.y])?;
            ensure_finite(&field("angle"), &[*angle])?;
            if !(half_extents.x > 0.0 && half_extents.y > 0.0) {
                return Err(Error::invalid(
                    field("half_extents"),
                    format!("({}, {})", half_extents.x, half_extents.y),
                    "both half extents > 0 m",
                ));
            }
            let poly = obstacle.to_polygon(0).ok_or_else(|| {
                Error::invalid(
                    field("half_extents"),
                    format!("({}, {})", half_extents.x, half_extents.y),
                    "a rectangle of positive area",
                )
            })?;
            let (lo, hi) = aabb(poly.vertices());
            Ok(Compiled {
                shape: ParryShape::Cuboid(Cuboid::new(Vector::new(half_extents.x, half_extents.y))),
                pose: pose(center.x, center.y, *angle),
                aabb_min: lo,
                aabb_max: hi,
            })
        }
        Obstacle::Polygon { vertices } => {
            for (i, v) in vertices.iter().enumerate() {
                ensure_finite(&format!("obstacles[{index}].vertices[{i}]"), &[v.x, v.y])?;
            }
            let poly = ConvexPolygon2::new(vertices.clone()).ok_or_else(|| {
                Error::invalid(
                    field("vertices"),
                    format!(
                        "{} vertices {:?}",
                        vertices.len(),
                        vertices.iter().map(|v| (v.x, v.y)).collect::<Vec<_>>()
                    ),
                    "at least 3 vertices forming a strictly convex polygon of positive area",
                )
            })?;
            let pts: Vec<Vector> = poly
                .vertices()
                .iter()
                .map(|p| Vector::new(p.x, p.y))
                .collect();
            let shape = ConvexPolygon::from_convex_polyline_unmodified(pts).ok_or_else(|| {
                Error::invalid(
                    field("vertices"),
                    format!("{} vertices", vertices.len()),
                    "a convex polygon parry accepts",
                )
            })?;
            let (lo, hi) = aabb(poly.vertices());
            Ok(Compiled {
                shape: ParryShape::Polygon(shape),
                pose: Pose::identity(),
                aabb_min: lo,
                aabb_max: hi,
            })
        }
    }
}

fn aabb(points: &[Point2]) -> (Point2, Point2) {
    let mut lo = Point2::new(Real::INFINITY, Real::INFINITY);
    let mut hi = Point2::new(Real::NEG_INFINITY, Real::NEG_INFINITY);
    for p in points {
        lo.x = lo.x.min(p.x);
        lo.y = lo.y.min(p.y);
        hi.x = hi.x.max(p.x);
        hi.y = hi.y.max(p.y);
    }
    (lo, hi)
}

/// The obstacle grown by `eps` (m) for the closed collision tests of [`crate::geometry::World`]:
/// a disc of radius `r + eps`, a rectangle with half extents `h + eps`, a polygon with every edge
/// moved out by `eps` (mitred vertices). The grown shape contains every point within `eps` of the
/// obstacle, so rounding (about 1e-16 of the coordinates, far below `eps`) can no longer make
/// a boundary point look free. `obstacle` must already be validated by [`compile`]. Returns the
/// outline of the grown obstacle, in the world frame.
pub(crate) fn guard_outline(index: usize, obstacle: &Obstacle, eps: Real) -> Result<Outline> {
    let invalid = || {
        Error::invalid(
            format!("obstacles[{index}]"),
            obstacle.describe(),
            "a shape of positive area",
        )
    };
    Ok(match obstacle {
        Obstacle::Circle { center, radius } => Outline::Disc {
            center: *center,
            radius: radius + eps,
        },
        Obstacle::Rect { min, max } => Outline::Convex(vec![
            Point2::new(min.x - eps, min.y - eps),
            Point2::new(max.x + eps, min.y - eps),
            Point2::new(max.x + eps, max.y + eps),
            Point2::new(min.x - eps, max.y + eps),
        ]),
        Obstacle::RotatedRect {
            center,
            half_extents,
            angle,
        } => {
            let grown = Obstacle::RotatedRect {
                center: *center,
                half_extents: Vector2::new(half_extents.x + eps, half_extents.y + eps),
                angle: *angle,
            };
            Outline::Convex(grown.to_polygon(0).ok_or_else(invalid)?.vertices().to_vec())
        }
        Obstacle::Polygon { vertices } => {
            let poly = ConvexPolygon2::new(vertices.clone())
                .and_then(|p| p.grown(eps))
                .ok_or_else(invalid)?;
            Outline::Convex(poly.vertices().to_vec())
        }
    })
}
