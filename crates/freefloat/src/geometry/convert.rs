//! The geometry boundary: freefloat speaks nalgebra (`math.rs`), parry 0.31 speaks glam.
//! Conversions happen here and nowhere else.

use crate::math::{Point2, Real};
use parry2d_f64::math::{Pose, Vector};

/// nalgebra point -> glam vector (parry's point type).
#[inline]
pub(crate) fn to_parry(p: &Point2) -> Vector {
    Vector::new(p.x, p.y)
}

/// glam vector -> nalgebra point.
#[inline]
pub(crate) fn from_parry(v: Vector) -> Point2 {
    Point2::new(v.x, v.y)
}

/// A parry pose from a translation (m) and a rotation angle (rad, counter-clockwise).
#[inline]
pub(crate) fn pose(x: Real, y: Real, angle: Real) -> Pose {
    Pose::new(Vector::new(x, y), angle)
}
