//! Corner rounding as a dynamic stage: checked tangent arcs at the path's corners
//! ([`crate::planning::round_corners`]), the orientation profile kept. At a corner the path's
//! velocity direction jumps, which no arm configuration can follow without a torque spike.

use crate::capture::candidate::Candidate;
use crate::capture::refine::{candidate_of, Refine, StageInputs, StageReport};
use crate::capture::result::{CaptureSummary, Timings};
use crate::error::Result;
use crate::layers::ArmChecker;
use crate::math::{Point2, Real};

/// The path with its corners rounded ([`crate::planning::round_corners`], checked by the
/// whole-arm checker). Each new point takes the orientation the unrounded path has at the point's
/// projection on it (linear between the vertices, as tracking interpolates), so rounding leaves
/// the orientation profile along the path as it was.
pub(crate) fn round_path_corners(
    checker: &ArmChecker<'_>,
    path: Vec<Point2>,
    phis: Vec<Real>,
    radius: Real,
) -> (Vec<Point2>, Vec<Real>) {
    let rounded = crate::planning::round_corners(&path, checker, radius);
    if rounded.len() == path.len() {
        return (path, phis);
    }
    let unwrapped = crate::layers::planar_arm::unwrap_angles(&phis);
    let orientation = |p: &Point2| -> Real {
        let mut best = (Real::INFINITY, unwrapped[0]);
        for (i, w) in path.windows(2).enumerate() {
            let d = w[1] - w[0];
            let len2 = d.norm_squared();
            let u = if len2 > 0.0 {
                ((p - w[0]).dot(&d) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let dist = (w[0] + d * u - p).norm();
            if dist < best.0 {
                best = (dist, unwrapped[i] + u * (unwrapped[i + 1] - unwrapped[i]));
            }
        }
        best.1
    };
    let phis = rounded.iter().map(orientation).collect();
    (rounded, phis)
}

/// Rounds the corners of the current plan with arcs of `radius` (m; 0 proposes nothing).
pub(crate) struct CornerRounding {
    pub radius: Real,
}

impl<'l> Refine<'l> for CornerRounding {
    fn name(&self) -> &'static str {
        "corner_rounding"
    }

    fn propose(
        &mut self,
        inp: &StageInputs<'_, 'l>,
        current: &Candidate<'l>,
        _earlier: &[StageReport],
        _summary: &mut CaptureSummary,
        timings: &mut Timings,
    ) -> Result<Option<Candidate<'l>>> {
        if self.radius <= 0.0 {
            return Ok(None);
        }
        let (path, phis) =
            round_path_corners(inp.checker, current.path.clone(), current.phis.clone(), self.radius);
        if path.len() == current.path.len() {
            return Ok(None);
        }
        candidate_of(inp, path, phis, timings)
    }

    fn detail(&self) -> String {
        format!("arcs of {} m", self.radius)
    }
}
