//! The dynamic layers as stages of the capture pipeline (policy ≠ `none`), applied greedily:
//! corner rounding, the energy layer on the simplified path of the tree, then the torque layer on
//! the tracked waypoints. Each stage's result is tracked, timed and sampled like the final
//! trajectory, and kept only when it lowers the executed objective `∫ (w_E T + w_τ ‖τ‖²) dt`
//! of the current plan (docs/decisions.md, "Multi-layer optimization"): a layer optimizes its
//! own model (the path's kinetic energy, finite differences on waypoints), and that model can
//! disagree with the joint spline the robot executes; a layer's change that makes the executed
//! motion worse on the very objective it is there to lower is not applied, and the summary says
//! so.

use super::options::{CaptureOptions, OptimizationOptions, OptimizationPolicy};
use super::result::{CaptureSummary, Timings};
use super::timed::{executed_objective, time_tracked, Timed};
use crate::error::Result;
use crate::layers::energy_layer::{energy_layer, EnergyInput, EnergyLayerOutput, EnergyOptions};
use crate::layers::path_energy::VertexStates;
use crate::layers::torque::{torque_layer, TorqueLayerOutput, TorqueOptions, TorqueWaypoints};
use crate::layers::tracking::Tracked;
use crate::layers::{ArmChecker, KinematicLayer};
use crate::math::{Point2, Real};
use crate::trajectory::time_law::{TimeLaw, TimeLawOptions};
use std::time::Instant;

/// Mixed into the attempt seed so the energy layer's stream differs from the planner's.
const ENERGY_STREAM: u64 = 0x656e_6572_6779;

/// Rounds of the torque layer at most (each from the last kept tracking).
const TORQUE_ROUNDS: usize = 8;

/// One candidate plan: its path, vertex orientations, tracking, executed trajectory and
/// executed objective.
pub(crate) struct Stage<'l> {
    pub path: Vec<Point2>,
    pub phis: Vec<Real>,
    pub tracked: Tracked,
    pub timed: Timed<'l>,
    pub objective: Real,
}

/// Tracks a path with vertex orientations; `None` when tracking finds no configuration.
pub(crate) type TrackFn<'a> = dyn Fn(&[Point2], &[Real]) -> Result<Option<Tracked>> + 'a;

/// Times, samples and scores a converged tracking (time counted in `timings.dynamics`).
pub(crate) fn stage<'l>(
    layer: &'l KinematicLayer,
    path: Vec<Point2>,
    phis: Vec<Real>,
    tracked: Tracked,
    options: &CaptureOptions,
    timings: &mut Timings,
) -> Result<Stage<'l>> {
    let t = Instant::now();
    let timed = time_tracked(layer, &tracked, options)?;
    let o = &options.optimization.torque;
    let objective =
        executed_objective(&layer.robot, &timed.traj, o.weight_energy, o.weight_torque)?;
    timings.dynamics += t.elapsed().as_secs_f64();
    Ok(Stage {
        path,
        phis,
        tracked,
        timed,
        objective,
    })
}

/// Tracks and scores a candidate path; `None` when its tracking fails or does not converge.
fn candidate<'l>(
    layer: &'l KinematicLayer,
    track: &TrackFn<'_>,
    path: Vec<Point2>,
    phis: Vec<Real>,
    options: &CaptureOptions,
    timings: &mut Timings,
) -> Result<Option<Stage<'l>>> {
    let t = Instant::now();
    let tracked = track(&path, &phis)?;
    timings.tracking += t.elapsed().as_secs_f64();
    match tracked {
        Some(tracked) if tracked.converged => {
            stage(layer, path, phis, tracked, options, timings).map(Some)
        }
        _ => Ok(None),
    }
}

/// Relative decrease of the executed objective a stage must bring to be kept: re-tracking an
/// unchanged profile through the merged path moves J by ~1e-13 relative, which is not a change.
pub const MIN_RELATIVE_GAIN: Real = 1e-9;

/// Keeps `next` when it lowers the objective of `best` by more than [`MIN_RELATIVE_GAIN`];
/// returns (its objective or NaN, kept).
fn keep_better<'l>(best: &mut Stage<'l>, next: Option<Stage<'l>>) -> (Real, bool) {
    match next {
        Some(next) if next.objective < best.objective * (1.0 - MIN_RELATIVE_GAIN) => {
            let o = next.objective;
            *best = next;
            (o, true)
        }
        Some(next) => (next.objective, false),
        None => (Real::NAN, false),
    }
}

/// Everything the dynamic stages need besides the plan.
pub(crate) struct StageInputs<'a, 'l> {
    pub checker: &'a ArmChecker<'l>,
    pub layer: &'l KinematicLayer,
    pub track: &'a TrackFn<'a>,
    pub options: &'a CaptureOptions,
    pub branch: Real,
    /// Distance every body keeps in the torque layer's candidates (m).
    pub threshold: Real,
    /// Distance every body keeps at the tracking's waypoints (m; −∞ without whole-arm checks).
    pub tracking_threshold: Real,
    pub approach_rad: Option<[Real; 2]>,
    pub seed: u64,
}

/// Runs corner rounding (`radius`, m), the energy layer and the torque layer on `start` (the
/// unoptimized plan), each kept only when it lowers the executed objective; records the
/// objectives and decisions in `summary`.
pub(crate) fn optimize<'l>(
    inp: &StageInputs<'_, 'l>,
    start: Stage<'l>,
    radius: Real,
    summary: &mut CaptureSummary,
    timings: &mut Timings,
) -> Result<Stage<'l>> {
    let opt = &inp.options.optimization;
    summary.objective_before_layers = start.objective;
    let mut best = start;

    // Corner rounding first: the energy layer's moves make new corners, and its plan is judged
    // with them rounded the same way when rounding helped (measured: unrounded, the energy
    // layer's plan never won; on paper_capture its executed objective is 5.69 unrounded, 1.99
    // rounded). The energy layer starts from the unrounded path and what its tracking executed
    // at the vertices (orientations as tracked, base attitudes, joints): its model holds them.
    let vertices = best.path.clone();
    let states = VertexStates::from_tracking(&vertices, &best.tracked);
    let round = |path: Vec<Point2>, phis: Vec<Real>| {
        super::plan::round_path_corners(inp.checker, path, phis, radius)
    };
    let mut rounded = false;
    if radius > 0.0 {
        let (path, phis) = round(best.path.clone(), best.phis.clone());
        let next = if path.len() != best.path.len() {
            candidate(inp.layer, inp.track, path, phis, inp.options, timings)?
        } else {
            None
        };
        (
            summary.objective_corner_rounding,
            summary.corner_rounding_kept,
        ) = keep_better(&mut best, next);
        rounded = summary.corner_rounding_kept;
    }

    if vertices.len() >= 3 {
        let t = Instant::now();
        let input = EnergyInput {
            path: &vertices,
            states: &states,
            threshold: inp.tracking_threshold,
            time_law: inp.options.time_law,
        };
        let e = energy_stage(inp.checker, &input, opt, inp.seed)?;
        timings.energy += t.elapsed().as_secs_f64();
        summary.energy_layer_moves = e.moves;
        let next = if e.moves > 0 {
            let (path, phis) = if rounded {
                round(e.path, e.phis)
            } else {
                (e.path, e.phis)
            };
            candidate(inp.layer, inp.track, path, phis, inp.options, timings)?
        } else {
            None
        };
        (summary.objective_energy_layer, summary.energy_layer_kept) = keep_better(&mut best, next);
    }

    // The torque layer predicts the base attitude (and so each candidate's configuration) from
    // the tracking it starts from, and its choice turns the base differently: the further its
    // orientations move, the less its model holds. Trust-region rounds: each starts from the
    // last kept tracking; a round that does not lower the executed objective halves the window.
    let mut window = opt.torque.orientation_steps;
    for round in 0..TORQUE_ROUNDS {
        let next = torque_round(inp, &best, window, summary, timings)?;
        let (objective, kept) = keep_better(&mut best, next);
        if round == 0 {
            summary.objective_torque_layer = objective;
        }
        if kept {
            summary.torque_layer_kept = true;
            summary.objective_torque_layer = objective;
            summary.torque_layer_rounds += 1;
        } else if window <= 1 {
            break;
        } else {
            window /= 2;
        }
    }
    Ok(best)
}

/// One round of the torque layer on the tracking of `best`: its orientations tracked and scored
/// (`None` when it found no sequence or they could not be tracked).
fn torque_round<'l>(
    inp: &StageInputs<'_, 'l>,
    best: &Stage<'l>,
    window: usize,
    summary: &mut CaptureSummary,
    timings: &mut Timings,
) -> Result<Option<Stage<'l>>> {
    let t = Instant::now();
    let chosen = torque_stage(inp, &best.tracked, window)?;
    timings.torque += t.elapsed().as_secs_f64();
    if summary.torque_objective.is_nan() {
        summary.torque_objective = chosen.objective;
        if inp.options.optimization.policy == OptimizationPolicy::Dp {
            summary.greedy_objective = chosen.greedy_objective;
        }
    }
    if !chosen.objective.is_finite() {
        return Ok(None);
    }
    let (path, phis) = with_waypoint_orientations(
        &best.path,
        &best.tracked.s,
        &best.tracked.targets,
        &chosen.phis,
    );
    // The candidate's path is the merged one, so its vertex orientations are what it tracked
    // (same geometry as the path before; the waypoints are vertices of it now).
    candidate(inp.layer, inp.track, path, phis, inp.options, timings)
}

/// `path` with its waypoints (arc lengths `s`, points `targets`, which lie on it) inserted as
/// vertices, each with its orientation from `phis`; the original vertices take the orientation
/// interpolated between the waypoints around them. Tracking this path puts its waypoints where
/// they were (same length, same spacing) and asks exactly `phis` there, without cutting the
/// path's corners as a path through the waypoints alone would.
fn with_waypoint_orientations(
    path: &[Point2],
    s: &[Real],
    targets: &[Point2],
    phis: &[Real],
) -> (Vec<Point2>, Vec<Real>) {
    let along = |sv: Real| -> Real {
        let j = s.partition_point(|&x| x <= sv).clamp(1, s.len() - 1);
        let u = ((sv - s[j - 1]) / (s[j] - s[j - 1])).clamp(0.0, 1.0);
        phis[j - 1] + u * (phis[j] - phis[j - 1])
    };
    let mut points: Vec<(Real, Point2, Real)> =
        (0..s.len()).map(|j| (s[j], targets[j], phis[j])).collect();
    let mut sv = 0.0;
    for (i, p) in path.iter().enumerate() {
        if i > 0 {
            sv += (p - path[i - 1]).norm();
        }
        points.push((sv, *p, along(sv)));
    }
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    // A waypoint on a vertex appears twice: keep one point per place (the waypoint's, first).
    let mut out: Vec<(Real, Point2, Real)> = Vec::with_capacity(points.len());
    for p in points {
        if out.last().is_none_or(|q| (p.1 - q.1).norm() > 1e-9) {
            out.push(p);
        }
    }
    (
        out.iter().map(|p| p.1).collect(),
        out.iter().map(|p| p.2).collect(),
    )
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

/// The torque layer on the waypoints of `tracked`, timed by the time law of the tracked length
/// (before any stretching for the joint rate limits).
fn torque_stage(
    inp: &StageInputs<'_, '_>,
    tracked: &Tracked,
    window: usize,
) -> Result<TorqueLayerOutput> {
    let time_law: &TimeLawOptions = &inp.options.time_law;
    let length = *tracked.s.last().unwrap_or(&0.0);
    let law = TimeLaw::new(length, time_law)?;
    let times: Vec<Real> = tracked.s.iter().map(|&s| law.time_at(s)).collect();
    let w = TorqueWaypoints {
        targets: &tracked.targets,
        times: &times,
        theta0: &tracked.theta0,
        phi: &tracked.phi,
        joints: &tracked.joints,
        branch: inp.branch,
        threshold: inp.threshold,
        approach_rad: inp.approach_rad,
    };
    let opt = &inp.options.optimization;
    let options = TorqueOptions {
        orientation_steps: window,
        ..opt.torque
    };
    torque_layer(
        inp.layer,
        &w,
        &options,
        opt.policy == OptimizationPolicy::Dp,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layers::tracking::waypoints;

    #[test]
    fn waypoint_orientations_keep_the_path_and_the_waypoints() {
        // An L with a corner between waypoints (0.3 m legs, 0.07 m spacing).
        let path = [
            Point2::new(0.0, 0.0),
            Point2::new(0.3, 0.0),
            Point2::new(0.3, 0.3),
        ];
        let (s, targets, _) = waypoints(&path, &[0.0, 0.5, 1.0], 0.07);
        let chosen: Vec<Real> = (0..s.len()).map(|j| (j as Real * 0.37).sin()).collect();
        let (merged, phis) = with_waypoint_orientations(&path, &s, &targets, &chosen);
        assert!(merged.contains(&path[1]), "the corner stays a vertex");
        let (s2, targets2, phis2) = waypoints(&merged, &phis, 0.07);
        assert_eq!(s2.len(), s.len());
        for j in 0..s.len() {
            assert!((s2[j] - s[j]).abs() < 1e-12);
            assert!((targets2[j] - targets[j]).norm() < 1e-12);
            assert!(
                (phis2[j] - chosen[j]).abs() < 1e-12,
                "{j}: {} vs {}",
                phis2[j],
                chosen[j]
            );
        }
    }
}
