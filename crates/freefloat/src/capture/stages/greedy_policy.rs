//! The paper's greedy policy of eqs. 15–16 as written, as one dynamic stage
//! ([`crate::layers::torque_select::Lattice::paper_greedy`]): one pass over the tracked
//! waypoints on the torque layer's orientation lattice, velocity by the energy step (eq. 15)
//! first, then the acceleration of least torque (eq. 16), each waypoint's choice fixing the next
//! one's incoming velocity. It runs once (the paper has no trust region); in the `paper`
//! variant it runs without the keep-if-better gate, on a plan whose tree the energy hook shaped.

use super::torque_layer::torque_round;
use crate::capture::candidate::Candidate;
use crate::capture::refine::{Refine, StageInputs, StageReport};
use crate::capture::result::{CaptureSummary, Timings};
use crate::error::Result;
use crate::layers::torque::Selection;
use crate::math::Real;

/// The stage's state: its lattice objectives once it ran.
#[derive(Default)]
pub(crate) struct GreedyPolicy {
    model: Option<(Real, Real)>,
}

impl<'l> Refine<'l> for GreedyPolicy {
    fn name(&self) -> &'static str {
        "greedy_policy"
    }

    fn propose(
        &mut self,
        inp: &StageInputs<'_, 'l>,
        current: &Candidate<'l>,
        _earlier: &[StageReport],
        summary: &mut CaptureSummary,
        timings: &mut Timings,
    ) -> Result<Option<Candidate<'l>>> {
        let o = &inp.options.optimization;
        let selection = Selection::Paper {
            energy_band: o.greedy_energy_band,
            lookahead: o.greedy_lookahead,
        };
        let window = o.torque.orientation_steps;
        let (cand, model) = torque_round(inp, current, window, selection, summary, timings)?;
        self.model = Some(model);
        Ok(cand)
    }

    fn detail(&self) -> String {
        match self.model {
            Some((before, after)) if before.is_finite() && after.is_finite() && after >= before => {
                "no change: its pass did not lower its own objective (convergence rule)".into()
            }
            Some((before, after)) => format!("lattice objective {before:.4} -> {after:.4}"),
            None => "did not run".into(),
        }
    }

    fn model(&self) -> (Real, Real) {
        self.model.unwrap_or((Real::NAN, Real::NAN))
    }
}
