//! One planning attempt (one seed and margin): the stages in order, each run once, each ending
//! in its output or a [`Stop`]. [`super::plan::CaptureRun`] starts attempts and applies the retry
//! policy; this file only runs one attempt's stages and keeps their outputs.

use super::candidate::Candidate;
use super::context::Context;
use super::options::{CaptureOptions, StageKind};
use super::outcome::{Outcome, Stop};
use super::refine::{run_stage, stage_thresholds, Refine, StageInputs};
use super::result::{CapturePlan, CaptureStatus, Timings};
use super::stages::corner_rounding::CornerRounding;
use super::stages::energy_layer::EnergyLayer;
use super::stages::final_check::final_check;
use super::stages::greedy_policy::GreedyPolicy;
use super::stages::greedy_timing::GreedyTiming;
use super::stages::one_branch_skipped::OneBranchSkipped;
use super::stages::simulation::simulate;
use super::stages::time_law::time;
use super::stages::torque_layer::TorqueLayer;
use super::stages::tracking::{track_path, tracker, TrackedPath};
use super::stages::tree_growth::{grow, AttemptSettings, Grown, TreeCache};
use crate::error::{Error, Result};
use crate::layers::tracking::VertexChart;
use crate::math::Real;

/// The stages of an attempt, in order (the dynamic ones are [`Stage::Refine`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Stage {
    /// Tree growth with the clearance and kinematic layers.
    Grow,
    /// Free-floating tracking.
    Track,
    /// Time law, sampling, torques, executed objective.
    Time,
    /// The dynamic stages of `optimization.policy`, in order.
    Refine,
    /// Final exact check and forward simulation.
    Finish,
}

impl Stage {
    /// The stage's name (the Python method's).
    pub fn as_str(&self) -> &'static str {
        match self {
            Stage::Grow => "grow",
            Stage::Track => "track",
            Stage::Time => "time",
            Stage::Refine => "refine",
            Stage::Finish => "finish",
        }
    }
}

/// The dynamic stages `options` runs, in order (empty for policy `none`; `optimization.stages`
/// chooses them, corner rounding, energy layer and torque layer by default).
pub fn dynamic_stages(options: &CaptureOptions) -> Vec<&'static str> {
    options
        .optimization
        .stage_kinds()
        .iter()
        .map(|k| stage_name(*k))
        .collect()
}

/// The report name of a dynamic stage.
fn stage_name(k: StageKind) -> &'static str {
    match k {
        StageKind::CornerRounding => "corner_rounding",
        StageKind::EnergyLayer => "energy_layer",
        StageKind::TorqueLayer => "torque_layer",
        StageKind::GreedyPolicy => "greedy_policy",
        StageKind::GreedyTiming => "greedy_timing",
    }
}

/// One attempt's state: what its stages produced so far.
pub(crate) struct Attempt<'c> {
    pub settings: AttemptSettings,
    /// The attempt's record (tree, path, waypoints, trajectory, ... as far as it got).
    pub plan: CapturePlan,
    /// The last stage that ran.
    pub reached: Option<Stage>,
    /// Why the attempt ended early (`None` while it runs and when it ends `exact`).
    pub stop: Option<Stop>,
    pub grown: Option<Grown<'c>>,
    pub tracked: Option<TrackedPath>,
    pub best: Option<Candidate<'c>>,
    refiners: Vec<Box<dyn Refine<'c> + Send + Sync>>,
    /// Dynamic stages run so far.
    pub refined: usize,
    /// The retry policy has read how the attempt ended.
    pub recorded: bool,
}

impl<'c> Attempt<'c> {
    pub fn new(settings: AttemptSettings) -> Self {
        Attempt {
            settings,
            plan: CapturePlan::outcome(CaptureStatus::NoSolution, String::new()),
            reached: None,
            stop: None,
            grown: None,
            tracked: None,
            best: None,
            refiners: Vec::new(),
            refined: 0,
            recorded: false,
        }
    }

    /// Ended: stopped, or finished.
    pub fn ended(&self) -> bool {
        self.stop.is_some() || self.reached == Some(Stage::Finish)
    }

    fn record<T>(&mut self, stage: Stage, outcome: Outcome<T>) -> Option<T> {
        self.reached = Some(stage);
        match outcome {
            Outcome::Done(x) => Some(x),
            Outcome::Stop(s) => {
                self.stop = Some(s);
                None
            }
        }
    }

    /// Runs the stages before `stage` that have not run; false when the attempt ended on the
    /// way. `Err` when `stage` already ran (a stage runs once per attempt).
    pub fn run_until(
        &mut self,
        stage: Stage,
        ctx: &'c Context,
        options: &CaptureOptions,
        trees: Option<&TreeCache<'c>>,
        timings: &mut Timings,
    ) -> Result<bool> {
        // The dynamic stages left are run by `Finish` itself.
        for s in [Stage::Grow, Stage::Track, Stage::Time] {
            if s >= stage || self.ended() {
                break;
            }
            if self.reached.is_none_or(|r| r < s) {
                self.run(s, ctx, options, trees, timings)?;
            }
        }
        Ok(!self.ended())
    }

    /// Runs `stage` (for [`Stage::Refine`]: the next dynamic stage; for [`Stage::Finish`]: the
    /// remaining dynamic stages, the final check and the simulation).
    pub fn run(
        &mut self,
        stage: Stage,
        ctx: &'c Context,
        options: &CaptureOptions,
        trees: Option<&TreeCache<'c>>,
        timings: &mut Timings,
    ) -> Result<()> {
        let done_before = self.reached.is_some_and(|r| r > stage || (r == stage && stage != Stage::Refine));
        if self.ended() || done_before {
            return Err(Error::invalid(
                "stage",
                stage.as_str(),
                format!(
                    "a stage not yet run in attempt {} (it reached `{}`{})",
                    self.settings.index + 1,
                    self.reached.map_or("nothing", |r| r.as_str()),
                    self.stop
                        .as_ref()
                        .map_or(String::new(), |s| format!(" and stopped: {}", s.status.as_str()))
                ),
            ));
        }
        let index = self.settings.index;
        match stage {
            Stage::Grow => {
                let o = grow(ctx, options, &self.settings, trees, &mut self.plan, timings)?;
                self.grown = self.record(Stage::Grow, o);
            }
            Stage::Track => {
                let grown = self.grown.as_ref().ok_or_else(|| order_error(stage))?;
                let o = track_path(ctx, options, grown, index, &mut self.plan, timings)?;
                self.tracked = self.record(Stage::Track, o);
            }
            Stage::Time => {
                let tracked = self.tracked.take().ok_or_else(|| order_error(stage))?;
                let o = time(ctx, options, tracked, index, &mut self.plan, timings)?;
                self.best = self.record(Stage::Time, o);
                if let Some(best) = &self.best {
                    let switches = self.grown.as_ref().is_some_and(|g| switches_branch(&g.charts));
                    self.refiners = refiners(options, best, switches);
                    if !self.refiners.is_empty() {
                        self.plan.summary.corner_radius_m = if options.optimization.stage_kinds().contains(&StageKind::CornerRounding) {
                            corner_radius(options)
                        } else {
                            0.0
                        };
                    }
                }
            }
            Stage::Refine => {
                if self.refined >= self.refiners.len() {
                    return Err(Error::invalid(
                        "stage",
                        "refine",
                        format!(
                            "a dynamic stage left to run: optimization.policy = {} runs {} \
                             ({} ran)",
                            options.optimization.policy.as_str(),
                            match dynamic_stages(options).as_slice() {
                                [] => "none".to_string(),
                                names => names.join(", "),
                            },
                            self.refined
                        ),
                    ));
                }
                self.refine_next(ctx, options, timings)?;
                self.reached = Some(Stage::Refine);
            }
            Stage::Finish => {
                while self.refined < self.refiners.len() {
                    self.refine_next(ctx, options, timings)?;
                }
                let best = self.best.as_ref().ok_or_else(|| order_error(stage))?;
                let check = final_check(ctx, options, best, index, &mut self.plan, timings);
                // The simulation runs on a trajectory that failed the check too: it records what
                // an open-loop execution of it does.
                let sim = simulate(ctx, options, best, index, &mut self.plan, timings)?;
                let o = match check {
                    Outcome::Stop(s) => Outcome::Stop(s),
                    Outcome::Done(()) => sim,
                };
                self.record(Stage::Finish, o);
            }
        }
        Ok(())
    }

    /// Runs the next dynamic stage on the best candidate.
    fn refine_next(
        &mut self,
        ctx: &'c Context,
        options: &CaptureOptions,
        timings: &mut Timings,
    ) -> Result<()> {
        let grown = self.grown.as_ref().ok_or_else(|| order_error(Stage::Refine))?;
        let best = self.best.as_mut().ok_or_else(|| order_error(Stage::Refine))?;
        let track_fn = tracker(ctx, options, grown);
        let (threshold, tracking_threshold) = stage_thresholds(options, &grown.checker);
        let inputs = StageInputs {
            checker: &grown.checker,
            layer: &ctx.prep.layer,
            track: &track_fn,
            options,
            branch: ctx.branch,
            threshold,
            tracking_threshold,
            approach_rad: ctx.problem.grasp.approach_rad,
            seed: self.settings.seed,
            time: None,
        };
        let stage = self.refiners[self.refined].as_mut();
        run_stage(
            stage,
            &inputs,
            best,
            &mut self.plan.stages,
            &mut self.plan.summary,
            timings,
        )?;
        self.refined += 1;
        Ok(())
    }
}

/// The corner radius of the dynamic stages (m).
pub(crate) fn corner_radius(options: &CaptureOptions) -> Real {
    options
        .tracking
        .corner_radius_m
        .unwrap_or(super::DYNAMIC_CORNER_RADIUS_M)
}

/// True when the vertices of a grown path are not all on one elbow branch.
fn switches_branch(charts: &[VertexChart]) -> bool {
    charts.windows(2).any(|w| w[0].branch != w[1].branch)
}

/// The dynamic stages of `options` (the names [`dynamic_stages`] lists), built from the first
/// candidate (the energy layer starts from its vertices and tracked states). On a path that
/// switches elbow branch (`switches`) the energy, torque and greedy-policy stages are
/// [`OneBranchSkipped`]: their models hold one branch for the whole path.
pub(crate) fn refiners<'c>(
    options: &CaptureOptions,
    first: &Candidate<'c>,
    switches: bool,
) -> Vec<Box<dyn Refine<'c> + Send + Sync>> {
    let radius = corner_radius(options);
    options
        .optimization
        .stage_kinds()
        .iter()
        .map(|k| -> Box<dyn Refine<'c> + Send + Sync> {
            // Corner rounding re-tracks the rounded path in the charts of its vertices, and the
            // greedy timing re-times the joint spline that was tracked: neither models a branch.
            let branch_free = matches!(k, StageKind::CornerRounding | StageKind::GreedyTiming);
            if switches && !branch_free {
                return Box::new(OneBranchSkipped { name: stage_name(*k) });
            }
            match k {
                StageKind::CornerRounding => Box::new(CornerRounding { radius }),
                StageKind::EnergyLayer => Box::new(EnergyLayer::new(first, radius)),
                StageKind::TorqueLayer => Box::new(TorqueLayer::new(options.optimization.torque.orientation_steps)),
                StageKind::GreedyPolicy => Box::<GreedyPolicy>::default(),
                StageKind::GreedyTiming => Box::<GreedyTiming>::default(),
            }
        })
        .collect()
}

fn order_error(stage: Stage) -> Error {
    Error::PlannerBug {
        planner: "capture".into(),
        detail: format!("stage `{}` ran before its input existed", stage.as_str()),
    }
}
