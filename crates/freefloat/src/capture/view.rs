//! What a [`CaptureRun`] has produced so far, for a caller that runs the stages one by one (the
//! Python `CaptureProblem`): the current attempt's stage outputs, serializable.

use super::plan::CaptureRun;
use super::refine::StageReport;
use super::result::TreeOutput;
use crate::math::{Point2, Real};
use crate::trajectory::plan_simulation::Trajectory;

/// The current attempt of a run as far as it got (fields of stages that did not run are empty).
#[derive(Debug, Clone, serde::Serialize)]
pub struct StageView {
    /// 1-based attempt number (0 before the first attempt).
    pub attempt: usize,
    /// The last stage that ran (`grow`, `track`, `time`, `refine`, `finish`; `""` for none).
    pub reached: &'static str,
    /// `running` while the attempt goes on, else the status it stopped with (`exact` when it
    /// finished without a stop).
    pub status: &'static str,
    /// Why it stopped (empty while it runs).
    pub message: String,
    /// Another attempt may succeed after this stop.
    pub retry: bool,
    /// The attempt's tree.
    pub tree: TreeOutput,
    /// The tree's simplified end-effector path (m, inertial) and its vertex orientations (rad).
    pub path: Vec<Point2>,
    /// Orientation of each path vertex (rad).
    pub orientations: Vec<Real>,
    /// The tracked (or current best) path and its vertex orientations.
    pub tracked_path: Vec<Point2>,
    /// Orientations of the tracked path's vertices (rad).
    pub tracked_orientations: Vec<Real>,
    /// Tracking waypoints: arc length (m), `[x0, y0, θ0, q]` rows (flat, row-major), EE error (m).
    pub waypoints_s: Vec<Real>,
    /// Flat rows of nq.
    pub waypoints_q: Vec<Real>,
    /// End-effector error at each waypoint (m).
    pub waypoints_ee_error: Vec<Real>,
    /// Tracking passes or steps.
    pub tracking_iterations: usize,
    /// The current best candidate's trajectory (after `time`).
    pub trajectory: Option<Trajectory>,
    /// Its executed objective.
    pub objective: Real,
    /// Its duration (s).
    pub duration_s: Real,
    /// Reports of the dynamic stages run so far.
    pub stages: Vec<StageReport>,
    /// Dynamic stages left to run.
    pub stages_left: Vec<&'static str>,
}

impl CaptureRun<'_> {
    /// The current attempt's outputs so far.
    pub fn view(&self) -> StageView {
        let mut v = StageView {
            attempt: 0,
            reached: "",
            status: "running",
            message: String::new(),
            retry: false,
            tree: TreeOutput::default(),
            path: Vec::new(),
            orientations: Vec::new(),
            tracked_path: Vec::new(),
            tracked_orientations: Vec::new(),
            waypoints_s: Vec::new(),
            waypoints_q: Vec::new(),
            waypoints_ee_error: Vec::new(),
            tracking_iterations: 0,
            trajectory: None,
            objective: Real::NAN,
            duration_s: Real::NAN,
            stages: Vec::new(),
            stages_left: Vec::new(),
        };
        let Some(a) = self.attempt() else {
            if let Some(p) = self.result() {
                v.status = p.status.as_str();
                v.message = p.message.clone();
            }
            return v;
        };
        v.attempt = a.settings.index + 1;
        v.reached = a.reached.map_or("", |r| r.as_str());
        if let Some(s) = &a.stop {
            v.status = s.status.as_str();
            v.message = s.message.clone();
            v.retry = s.retry;
        } else if a.ended() {
            v.status = "exact";
        }
        v.tree = a.plan.tree.clone();
        if let Some(g) = &a.grown {
            v.path = g.path.clone();
            v.orientations = g.phis.clone();
        }
        let layer = self.context().layer();
        let tracked = a
            .best
            .as_ref()
            .map(|b| (&b.path, &b.phis, &b.tracked))
            .or(a.tracked.as_ref().map(|t| (&t.path, &t.phis, &t.tracked)));
        if let Some((path, phis, t)) = tracked {
            v.tracked_path = path.clone();
            v.tracked_orientations = phis.clone();
            v.waypoints_s = t.s.clone();
            for j in 0..t.s.len() {
                v.waypoints_q.extend(t.q_full(layer, j));
            }
            v.waypoints_ee_error = t.ee_error.clone();
            v.tracking_iterations = t.iterations;
        }
        if let Some(b) = &a.best {
            v.trajectory = Some(b.timed.traj.clone());
            v.objective = b.objective;
            v.duration_s = b.timed.reference.law.duration;
        }
        v.stages = a.plan.stages.clone();
        v.stages_left = self.dynamic_stages()[a.refined.min(self.dynamic_stages().len())..].to_vec();
        v
    }
}
