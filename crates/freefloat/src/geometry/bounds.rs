//! The axis-aligned box a planning problem lives in.

use crate::error::{ensure_finite, Error, Result};
use crate::math::{Point2, Real};

/// The largest extent (m) a bounds axis may have: squared distances across the box, (√2 · 1e150)²
/// = 2e300, stay below f64's maximum ≈ 1.8e308, so norms and the kd-tree's squared distances are
/// finite.
pub const MAX_EXTENT: Real = 1e150;

/// A closed axis-aligned box `[min.x, max.x] × [min.y, max.y]` in the world frame (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Lower-left corner (m).
    pub min: Point2,
    /// Upper-right corner (m).
    pub max: Point2,
}

impl Bounds {
    /// Checks finiteness, `min < max` and a finite extent `max − min ≤` [`MAX_EXTENT`] on both
    /// axes: sampling draws from the extent and the planners compare squared distances, so
    /// `[-1e308, 1e308]` is rejected even though both ends are finite.
    pub fn new(min: Point2, max: Point2) -> Result<Self> {
        ensure_finite("bounds.min", &[min.x, min.y])?;
        ensure_finite("bounds.max", &[max.x, max.y])?;
        if min.x >= max.x {
            return Err(Error::invalid(
                "bounds",
                format!("x from {} to {}", min.x, max.x),
                "min x < max x",
            ));
        }
        if min.y >= max.y {
            return Err(Error::invalid(
                "bounds",
                format!("y from {} to {}", min.y, max.y),
                "min y < max y",
            ));
        }
        for (axis, lo, hi) in [("x", min.x, max.x), ("y", min.y, max.y)] {
            let extent = hi - lo;
            if !extent.is_finite() || extent > MAX_EXTENT {
                return Err(Error::invalid(
                    "bounds",
                    format!("{axis} from {lo:?} to {hi:?} (extent {extent:?} m)"),
                    format!(
                        "a finite extent max {axis} − min {axis} ≤ {MAX_EXTENT:?} m \
                         (squared distances across the box must stay finite)"
                    ),
                ));
            }
        }
        Ok(Bounds { min, max })
    }

    /// True when `p` lies in the closed box.
    #[inline]
    pub fn contains(&self, p: &Point2) -> bool {
        p.x >= self.min.x && p.x <= self.max.x && p.y >= self.min.y && p.y <= self.max.y
    }

    /// Width and height (m).
    pub fn extents(&self) -> (Real, Real) {
        (self.max.x - self.min.x, self.max.y - self.min.y)
    }

    /// Area (m²).
    pub fn area(&self) -> Real {
        let (w, h) = self.extents();
        w * h
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn extent_must_be_finite_and_at_most_1e150() {
        // 1e308 − (−1e308) = 2e308 > f64::MAX ≈ 1.797e308: infinite extent on x.
        let err = Bounds::new(Point2::new(-1e308, 0.0), Point2::new(1e308, 1.0)).unwrap_err();
        let msg = err.to_string();
        assert!(
            msg.contains("`bounds`") && msg.contains("-1e308 to 1e308"),
            "{msg}"
        );
        assert!(
            msg.contains("extent inf") && msg.contains("max x − min x ≤ 1e150"),
            "{msg}"
        );
        let err = Bounds::new(Point2::new(0.0, -1e308), Point2::new(1.0, 1e308)).unwrap_err();
        assert!(err.to_string().contains("max y − min y"), "{err}");
        // Finite but above the limit: 2e150.
        assert!(Bounds::new(Point2::new(-1e150, 0.0), Point2::new(1e150, 1.0)).is_err());
        assert!(Bounds::new(Point2::new(0.0, 0.0), Point2::new(1e150, 1e150)).is_ok());
    }
}
