//! The energy layer as a dynamic stage (eqs. 13–14, [`crate::layers::energy_layer`]): every
//! interior vertex of the tree's simplified path is moved to lower the kinetic energy the
//! tracked motion will spend. It starts from the plan before corner rounding and what its
//! tracking executed at the vertices (its model holds them); its plan is judged with the corners
//! rounded when rounding was kept (its moves make new corners; measured: unrounded, the energy
//! layer's plan never won; on paper_capture its executed objective is 5.69 unrounded, 1.99
//! rounded).

use super::corner_rounding::round_path_corners;
use crate::capture::candidate::Candidate;
use crate::capture::options::OptimizationOptions;
use crate::capture::refine::{candidate_of, Refine, StageInputs, StageReport};
use crate::capture::result::{CaptureSummary, Timings};
use crate::error::Result;
use crate::layers::energy_layer::{energy_layer, EnergyInput, EnergyLayerOutput, EnergyOptions};
use crate::layers::path_energy::VertexStates;
use crate::layers::ArmChecker;
use crate::math::{Point2, Real};
use std::time::Instant;

/// Mixed into the attempt seed so the energy layer's stream differs from the planner's.
const ENERGY_STREAM: u64 = 0x656e_6572_6779;

/// The energy layer from the unoptimized plan's vertices and tracked states.
pub(crate) struct EnergyLayer {
    vertices: Vec<Point2>,
    states: VertexStates,
    /// Radius of the corner arcs its plan gets when corner rounding was kept (m).
    pub corner_radius: Real,
    moves: usize,
}

impl EnergyLayer {
    /// Captures the vertices and what the tracking of `start` executed at them.
    pub fn new(start: &Candidate<'_>, corner_radius: Real) -> Self {
        let vertices = start.path.clone();
        let states = VertexStates::from_tracking(&vertices, &start.tracked);
        EnergyLayer {
            vertices,
            states,
            corner_radius,
            moves: 0,
        }
    }
}

impl<'l> Refine<'l> for EnergyLayer {
    fn name(&self) -> &'static str {
        "energy_layer"
    }

    fn propose(
        &mut self,
        inp: &StageInputs<'_, 'l>,
        _current: &Candidate<'l>,
        earlier: &[StageReport],
        summary: &mut CaptureSummary,
        timings: &mut Timings,
    ) -> Result<Option<Candidate<'l>>> {
        if self.vertices.len() < 3 {
            return Ok(None);
        }
        let t = Instant::now();
        let input = EnergyInput {
            path: &self.vertices,
            states: &self.states,
            threshold: inp.tracking_threshold,
            time_law: inp.options.time_law,
        };
        let e = energy_stage(inp.checker, &input, &inp.options.optimization, inp.seed)?;
        timings.energy += t.elapsed().as_secs_f64();
        self.moves = e.moves;
        summary.energy_layer_moves = e.moves;
        if e.moves == 0 {
            return Ok(None);
        }
        let rounded = earlier
            .iter()
            .any(|r| r.name == "corner_rounding" && r.kept);
        let (path, phis) = if rounded {
            round_path_corners(inp.checker, e.path, e.phis, self.corner_radius)
        } else {
            (e.path, e.phis)
        };
        candidate_of(inp, path, phis, timings)
    }

    fn detail(&self) -> String {
        format!("{} vertex move(s)", self.moves)
    }
}

/// The energy layer on `input`.
fn energy_stage(
    checker: &ArmChecker<'_>,
    input: &EnergyInput<'_>,
    options: &OptimizationOptions,
    seed: u64,
) -> Result<EnergyLayerOutput> {
    // The energy layer searches the orientations of the torque layer's window.
    let energy = EnergyOptions {
        orientation_step_rad: options.torque.orientation_step_rad,
        orientation_steps: options.torque.orientation_steps,
        ..options.energy
    };
    energy_layer(checker, input, &energy, seed ^ ENERGY_STREAM)
}

