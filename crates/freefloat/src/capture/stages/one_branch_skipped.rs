//! A dynamic stage that does not run on a path switching elbow branch: the energy layer's path
//! model, the torque layer's orientation lattice and the greedy policy all hold the start's
//! branch for the whole path, so on a switching path their configurations are not the tracked
//! ones (with paper_capture's tree switching branch, the greedy and DP torque objectives were
//! NaN). The stage reports that it was skipped and proposes nothing; the plan stays the
//! tracked, timed one. Corner rounding and the greedy timing (a time warp of the tracked joint
//! spline) hold no branch and run on such paths.

use crate::capture::candidate::Candidate;
use crate::capture::refine::{Refine, StageInputs, StageReport};
use crate::capture::result::{CaptureSummary, Timings};
use crate::error::Result;

/// The stage `name`, skipped on a switching path.
pub(crate) struct OneBranchSkipped {
    pub name: &'static str,
}

impl<'l> Refine<'l> for OneBranchSkipped {
    fn name(&self) -> &'static str {
        self.name
    }

    fn propose(
        &mut self,
        _inp: &StageInputs<'_, 'l>,
        _current: &Candidate<'l>,
        _earlier: &[StageReport],
        _summary: &mut CaptureSummary,
        _timings: &mut Timings,
    ) -> Result<Option<Candidate<'l>>> {
        Ok(None)
    }

    fn detail(&self) -> String {
        "skipped: the path switches elbow branch and this stage models one branch".into()
    }
}
