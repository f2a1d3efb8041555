//! The dynamic layers as stages of the capture pipeline (policy ≠ `none`): the energy layer on
//! the simplified path of the tree, and the torque layer on the tracked waypoints, whose chosen
//! orientations the pipeline then tracks again (docs/decisions.md, "Multi-layer optimization").

use super::options::{OptimizationOptions, OptimizationPolicy};
use crate::error::Result;
use crate::layers::energy_layer::{energy_layer, EnergyLayerOutput, EnergyOptions};
use crate::layers::torque::{torque_layer, TorqueLayerOutput, TorqueWaypoints};
use crate::layers::{ArmChecker, KinematicLayer};
use crate::math::{Point2, Real};
use crate::trajectory::time_law::{TimeLaw, TimeLawOptions};
use crate::trajectory::tracking::Tracked;

/// Mixed into the attempt seed so the energy layer's stream differs from the planner's.
const ENERGY_STREAM: u64 = 0x656e_6572_6779;

/// The energy layer on `path` with the canonical vertex orientations `phis`.
pub(crate) fn energy_stage(
    checker: &ArmChecker<'_>,
    path: &[Point2],
    phis: &[Real],
    options: &OptimizationOptions,
    seed: u64,
) -> Result<EnergyLayerOutput> {
    // The energy layer searches the orientations of the torque layer's window.
    let energy = EnergyOptions {
        orientation_step_rad: options.torque.orientation_step_rad,
        orientation_steps: options.torque.orientation_steps,
        ..options.energy
    };
    energy_layer(checker, path, phis, &energy, seed ^ ENERGY_STREAM)
}

/// The torque layer on the waypoints of `tracked`, timed by the time law of the tracked length
/// (before any stretching for the joint rate limits); bodies keep `threshold` (m).
pub(crate) fn torque_stage(
    layer: &KinematicLayer,
    tracked: &Tracked,
    time_law: &TimeLawOptions,
    branch: Real,
    threshold: Real,
    approach_rad: Option<[Real; 2]>,
    options: &OptimizationOptions,
) -> Result<TorqueLayerOutput> {
    let length = *tracked.s.last().unwrap_or(&0.0);
    let law = TimeLaw::new(length, time_law)?;
    let times: Vec<Real> = tracked.s.iter().map(|&s| law.time_at(s)).collect();
    let w = TorqueWaypoints {
        targets: &tracked.targets,
        times: &times,
        theta0: &tracked.theta0,
        phi: &tracked.phi,
        joints: &tracked.joints,
        branch,
        threshold,
        approach_rad,
    };
    torque_layer(
        layer,
        &w,
        &options.torque,
        options.policy == OptimizationPolicy::Dp,
    )
}
