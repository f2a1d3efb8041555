//! The torque layer as a dynamic stage (eqs. 15–16, [`crate::layers::torque`]) on the tracked
//! waypoints, in trust-region rounds: it predicts the base attitude (and so each candidate's
//! configuration) from the tracking it starts from, and its choice turns the base differently:
//! the further its orientations move, the less its model holds. Each round starts from the last
//! kept tracking; a round that does not lower the executed objective halves the window.

use crate::capture::candidate::Candidate;
use crate::capture::options::OptimizationPolicy;
use crate::capture::refine::{candidate_of, Refine, StageInputs, StageReport};
use crate::capture::result::{CaptureSummary, Timings};
use crate::error::Result;
use crate::layers::torque::{
    torque_layer_with, Selection, TorqueLayerOutput, TorqueOptions, TorqueWaypoints,
};
use crate::math::{Point2, Real};
use crate::trajectory::time_law::{TimeLaw, TimeLawOptions};
use crate::layers::tracking::Tracked;
use std::time::Instant;

/// Rounds of the torque layer at most (each from the last kept tracking).
const TORQUE_ROUNDS: usize = 8;

/// The torque layer's trust-region state.
pub(crate) struct TorqueLayer {
    window: usize,
    rounds: usize,
    kept_rounds: usize,
    /// The first round's (unchanged, chosen) lattice objectives.
    model: Option<(Real, Real)>,
}

impl TorqueLayer {
    /// Starts with the window `orientation_steps` of the options.
    pub fn new(orientation_steps: usize) -> Self {
        TorqueLayer {
            window: orientation_steps,
            rounds: 0,
            kept_rounds: 0,
            model: None,
        }
    }
}

impl<'l> Refine<'l> for TorqueLayer {
    fn name(&self) -> &'static str {
        "torque_layer"
    }

    fn propose(
        &mut self,
        inp: &StageInputs<'_, 'l>,
        current: &Candidate<'l>,
        _earlier: &[StageReport],
        summary: &mut CaptureSummary,
        timings: &mut Timings,
    ) -> Result<Option<Candidate<'l>>> {
        let selection = if inp.options.optimization.policy == OptimizationPolicy::Dp {
            Selection::Dp
        } else {
            Selection::Greedy
        };
        let (cand, model) = torque_round(inp, current, self.window, selection, summary, timings)?;
        self.model.get_or_insert(model);
        Ok(cand)
    }

    fn model(&self) -> (Real, Real) {
        self.model.unwrap_or((Real::NAN, Real::NAN))
    }

    fn again(&mut self, kept: bool) -> bool {
        self.rounds += 1;
        if kept {
            self.kept_rounds += 1;
        } else if self.window <= 1 {
            return false;
        } else {
            self.window /= 2;
        }
        self.rounds < TORQUE_ROUNDS
    }

    fn detail(&self) -> String {
        format!("{} round(s) kept", self.kept_rounds)
    }
}

/// One round of the torque layer on the tracking of `best`: its orientations tracked and scored
/// (`None` when it found no sequence or they could not be tracked), with the lattice objectives
/// of the unchanged profile and of the choice (its own model).
pub(crate) fn torque_round<'l>(
    inp: &StageInputs<'_, 'l>,
    best: &Candidate<'l>,
    window: usize,
    selection: Selection,
    summary: &mut CaptureSummary,
    timings: &mut Timings,
) -> Result<(Option<Candidate<'l>>, (Real, Real))> {
    let t = Instant::now();
    // A moving target's plan keeps its own law (rest, moving end): the waypoints' times are its.
    let law = inp.time.map(|_| best.timed.reference.law);
    let chosen = torque_stage(inp, &best.tracked, law, window, selection)?;
    let model = (chosen.unchanged_objective, chosen.objective);
    timings.torque += t.elapsed().as_secs_f64();
    if summary.torque_objective.is_nan() && !matches!(selection, Selection::Paper { .. }) {
        summary.torque_objective = chosen.objective;
        if inp.options.optimization.policy == OptimizationPolicy::Dp {
            summary.greedy_objective = chosen.greedy_objective;
        }
    }
    if !chosen.objective.is_finite() {
        return Ok((None, model));
    }
    // The paper greedy's convergence rule left the profile unchanged: nothing to propose.
    if matches!(selection, Selection::Paper { .. }) && chosen.phis == best.tracked.phi {
        return Ok((None, model));
    }
    let (path, phis) = with_waypoint_orientations(
        &best.path,
        &best.tracked.s,
        &best.tracked.targets,
        &chosen.phis,
    );
    // The candidate's path is the merged one, so its vertex orientations are what it tracked
    // (same geometry as the path before; the waypoints are vertices of it now).
    Ok((candidate_of(inp, path, phis, timings)?, model))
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

/// The torque layer on the waypoints of `tracked`, timed by `law` or else by the time law of the
/// tracked length (before any stretching for the joint rate limits).
fn torque_stage(
    inp: &StageInputs<'_, '_>,
    tracked: &Tracked,
    law: Option<TimeLaw>,
    window: usize,
    selection: Selection,
) -> Result<TorqueLayerOutput> {
    let time_law: &TimeLawOptions = &inp.options.time_law;
    let length = *tracked.s.last().unwrap_or(&0.0);
    let law = match law {
        Some(law) => law,
        None => TimeLaw::new(length, time_law)?,
    };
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
    torque_layer_with(inp.layer, &w, &options, selection)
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
