//! The axis-aligned box a planning problem lives in.

use crate::error::{ensure_finite, Error, Result};
use crate::math::{Point2, Real};

/// A closed axis-aligned box `[min.x, max.x] × [min.y, max.y]` in the world frame (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Lower-left corner (m).
    pub min: Point2,
    /// Upper-right corner (m).
    pub max: Point2,
}

impl Bounds {
    /// Checks finiteness and `min < max` on both axes.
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
