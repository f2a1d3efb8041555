//! The capture pipeline's retry policy and status mapping. [`plan_capture`] runs every stage of
//! [`CaptureRun`]; a run can also be driven stage by stage (the Python `CaptureProblem`), and
//! [`plan_variants`] branches several option sets from one tree per attempt (`freefloat
//! compare`). The stages are files of `stages/`; one attempt's order is `attempt.rs`.

use super::attempt::{dynamic_stages, Attempt, Stage};
use super::context::Context;
use super::options::CaptureOptions;
use super::problem::CaptureProblem;
use super::result::{CapturePlan, CaptureStatus, Timings};
use super::stages::start_checks::start_checks;
use super::stages::tree_growth::{AttemptSettings, TreeCache};
use super::outcome::Outcome;
use crate::error::{Error, Result};
use crate::math::Real;
use std::time::Instant;

/// Plans a capture motion. `Err` only for bad input; outcomes are the plan's status.
pub fn plan_capture(problem: &CaptureProblem, options: &CaptureOptions) -> Result<CapturePlan> {
    if let Some(target) = problem.target.as_ref().filter(|t| !t.is_static()) {
        return super::moving_plan::plan_moving_capture(problem, options, target);
    }
    let ctx = Context::new(problem.clone(), options.clone())?;
    let plan = CaptureRun::new(&ctx).finish();
    plan.map(|p| with_static_target(problem, p))
}

/// A static target's trace (constant) for the outputs (issue 14).
fn with_static_target(problem: &CaptureProblem, mut plan: CapturePlan) -> CapturePlan {
    plan.target = problem
        .target
        .as_ref()
        .map(|t| super::target::TargetTrace::at_times(t, &plan.trajectory.t));
    plan
}

/// `Err` for a problem the stage-by-stage runs ([`CaptureRun`], the Python `CaptureProblem`
/// and `CaptureVariants`) cannot plan: a moving target has its own pipeline
/// (`moving_plan.rs`), reached through [`plan_capture`] only.
pub fn check_staged(problem: &CaptureProblem) -> Result<()> {
    if problem.target.as_ref().is_some_and(|t| !t.is_static()) {
        return Err(Error::invalid(
            "target",
            "a moving target",
            "a fixed grasp point or a static target in the stage-by-stage API; plan a moving \
             target with plan_capture (its pipeline is capture/moving_plan.rs)",
        ));
    }
    Ok(())
}

/// Plans `problem` once per option set, growing each attempt's tree once for all of them: the
/// option sets must agree on everything the tree reads (they may differ in `tracking`,
/// `optimization`, `time_law` and `simulation`); each plan equals its own [`plan_capture`].
pub fn plan_variants(problem: &CaptureProblem, variants: &[CaptureOptions]) -> Result<Vec<CapturePlan>> {
    let Some(first) = variants.first() else {
        return Ok(Vec::new());
    };
    if problem.target.as_ref().is_some_and(|t| !t.is_static()) {
        // A moving target's pipeline grows its own trees (one per capture time tried).
        return variants.iter().map(|o| plan_capture(problem, o)).collect();
    }
    let ctx = Context::new(problem.clone(), first.clone())?;
    let trees = TreeCache::default();
    let plans = variants
        .iter()
        .map(|o| CaptureRun::branch(&ctx, o.clone())?.finish_with(&trees).map(|p| with_static_target(problem, p)))
        .collect();
    plans
}

/// One capture run: its options, the retry policy's state and the current attempt.
pub struct CaptureRun<'c> {
    ctx: &'c Context,
    options: CaptureOptions,
    started: Instant,
    timings: Timings,
    /// Checker margin of the next attempt (m): doubled after an `in_collision` attempt.
    margin: Real,
    /// Attempts whose tree missed the grasp (each doubles the next tree's budget).
    tree_failures: u32,
    /// Attempts started.
    started_attempts: usize,
    /// The last attempt that stopped with a retry, and the last in collision.
    last: Option<CapturePlan>,
    collided: Option<CapturePlan>,
    current: Option<Attempt<'c>>,
    result: Option<CapturePlan>,
}

impl<'c> CaptureRun<'c> {
    /// A run with the context's own options.
    pub fn new(ctx: &'c Context) -> Self {
        Self::with(ctx, ctx.options.clone())
    }

    /// A run with `options`, which must agree with the context's on everything the tree reads
    /// ([`CaptureRun::finish_with`] then takes each attempt's tree from a cache).
    pub fn branch(ctx: &'c Context, options: CaptureOptions) -> Result<Self> {
        let mut same = options.clone();
        let base = &ctx.options;
        same.tracking = base.tracking;
        // The paper's energy hook (optimization.tree_energy) shapes the tree: it must agree.
        same.optimization = base.optimization;
        same.optimization.tree_energy = options.optimization.tree_energy;
        same.time_law = base.time_law;
        same.simulation = base.simulation;
        if same != *base {
            return Err(Error::invalid(
                "variants",
                "options that differ before the tracking",
                "variants that differ only in tracking, optimization, time_law and simulation \
                 (the tree is grown once for all of them)",
            ));
        }
        options.validate(Some(&ctx.prep.bounds))?;
        Ok(Self::with(ctx, options))
    }

    fn with(ctx: &'c Context, options: CaptureOptions) -> Self {
        CaptureRun {
            ctx,
            margin: options.checker.margin_m,
            options,
            started: Instant::now(),
            timings: Timings::default(),
            tree_failures: 0,
            started_attempts: 0,
            last: None,
            collided: None,
            current: None,
            result: None,
        }
    }

    /// The context it runs in.
    pub fn context(&self) -> &'c Context {
        self.ctx
    }

    /// The run's options.
    pub fn options(&self) -> &CaptureOptions {
        &self.options
    }

    /// The dynamic stages the run's policy runs, in order.
    pub fn dynamic_stages(&self) -> Vec<&'static str> {
        dynamic_stages(&self.options)
    }

    /// The final plan, once the run has one.
    pub fn result(&self) -> Option<&CapturePlan> {
        self.result.as_ref()
    }

    /// The current attempt's record so far (its tree, path, waypoints, trajectory, stage
    /// reports), or the final plan.
    pub fn plan(&self) -> Option<&CapturePlan> {
        self.result
            .as_ref()
            .or(self.current.as_ref().map(|a| &a.plan))
    }

    pub(crate) fn attempt(&self) -> Option<&Attempt<'c>> {
        self.current.as_ref()
    }

    /// Grows the tree of the first attempt, or of the next one when the current attempt stopped
    /// with a retry. Returns the attempt's stop, if it stopped there.
    pub fn grow(&mut self) -> Result<Option<&super::outcome::Stop>> {
        let restart = self
            .current
            .as_ref()
            .is_none_or(|a| a.stop.as_ref().is_some_and(|s| s.retry));
        if restart && self.result.is_none() {
            self.next_attempt();
        }
        self.stage(Stage::Grow, None)
    }

    /// Tracks the current attempt's path (growing its tree first if needed).
    pub fn track(&mut self) -> Result<Option<&super::outcome::Stop>> {
        self.stage(Stage::Track, None)
    }

    /// Times the current attempt's tracking (running the stages before it if needed).
    pub fn time(&mut self) -> Result<Option<&super::outcome::Stop>> {
        self.stage(Stage::Time, None)
    }

    /// Runs the next dynamic stage, which must be `name` (running the stages before it if
    /// needed).
    pub fn refine(&mut self, name: &str) -> Result<Option<&super::outcome::Stop>> {
        let names = self.dynamic_stages();
        let next = self.current.as_ref().map_or(0, |a| a.refined);
        if names.get(next) != Some(&name) {
            return Err(Error::invalid(
                "stage",
                name,
                format!(
                    "the next dynamic stage of optimization.policy = {} ({})",
                    self.options.optimization.policy.as_str(),
                    names.get(next).map_or("none left".to_string(), |n| format!("`{n}`"))
                ),
            ));
        }
        self.stage(Stage::Refine, None)
    }

    /// Runs `stage` of the current attempt after the stages before it (the tree from `trees`
    /// when it holds the attempt's).
    fn stage(
        &mut self,
        stage: Stage,
        trees: Option<&TreeCache<'c>>,
    ) -> Result<Option<&super::outcome::Stop>> {
        if let Some(plan) = &self.result {
            return Err(Error::invalid(
                "stage",
                stage.as_str(),
                format!("a run that has not ended (it ended `{}`)", plan.status.as_str()),
            ));
        }
        if self.current.is_none() {
            self.next_attempt();
        }
        let (ctx, options) = (self.ctx, &self.options);
        if let Some(a) = self.current.as_mut() {
            if a.run_until(stage, ctx, options, trees, &mut self.timings)? {
                a.run(stage, ctx, options, trees, &mut self.timings)?;
            }
        }
        self.after_stage();
        Ok(self.current.as_ref().and_then(|a| a.stop.as_ref()))
    }

    /// Runs every stage left and the retry policy to the final plan.
    pub fn finish(&mut self) -> Result<CapturePlan> {
        self.run_to_end(None)
    }

    /// [`CaptureRun::finish`], taking each attempt's tree from `trees` when it holds it and
    /// adding the trees this run grows (for runs branched from one context).
    pub fn finish_with(&mut self, trees: &TreeCache<'c>) -> Result<CapturePlan> {
        self.run_to_end(Some(trees))
    }

    fn run_to_end(&mut self, trees: Option<&TreeCache<'c>>) -> Result<CapturePlan> {
        loop {
            if let Some(plan) = &self.result {
                return Ok(plan.clone());
            }
            match &self.current {
                Some(a) if !a.ended() => {
                    self.stage(Stage::Finish, trees)?;
                }
                _ => self.next_attempt(),
            }
        }
    }

    /// The retry policy: starts the next attempt (seed + k, the margin doubled after an
    /// `in_collision` attempt), or ends the run when none is left, the start checks fail or the
    /// capture's time limit has passed.
    fn next_attempt(&mut self) {
        let index = self.started_attempts;
        if index == 0 {
            if let Outcome::Stop(s) = start_checks(self.ctx) {
                self.conclude(CapturePlan::outcome(s.status, s.message));
                return;
            }
        }
        if index >= self.options.checker.max_attempts {
            let mut plan = self.last.take().unwrap_or_else(|| {
                CapturePlan::outcome(CaptureStatus::NoSolution, "no attempt".into())
            });
            // A trajectory that collides says more than a later attempt without any: report
            // the last in-collision plan, with what the later attempts ended in.
            if let Some(mut c) = self
                .collided
                .take()
                .filter(|_| plan.status != CaptureStatus::InCollision)
            {
                c.message = format!(
                    "{}; the later attempts ended `{}`: {}",
                    c.message,
                    plan.status.as_str(),
                    plan.message
                );
                c.summary.attempts = plan.summary.attempts;
                plan = c;
            }
            self.conclude(plan);
            return;
        }
        if index > 0
            && self
                .last
                .as_ref()
                .is_some_and(|p| p.status == CaptureStatus::InCollision)
        {
            self.margin *= 2.0;
        }
        let t = self.started.elapsed().as_secs_f64();
        if let Some(limit) = self.options.time_limit_s.filter(|&l| t > l) {
            let mut plan = self
                .last
                .take()
                .unwrap_or_else(|| CapturePlan::outcome(CaptureStatus::Timeout, String::new()));
            plan.status = CaptureStatus::Timeout;
            plan.message = format!(
                "the capture ran {t:.3} s, past time_limit_s = {limit} s, before attempt {}",
                index + 1
            );
            self.conclude(plan);
            return;
        }
        self.current = Some(Attempt::new(AttemptSettings {
            index,
            seed: self.options.seed.wrapping_add(index as u64),
            margin: self.margin,
            tree_failures: self.tree_failures,
        }));
        self.started_attempts += 1;
    }

    /// The status mapping after a stage: an attempt that finished is `exact`; a stop without a
    /// retry is the capture's status; a stop with one is kept for the retry policy.
    fn after_stage(&mut self) {
        let Some(a) = self.current.as_mut() else {
            return;
        };
        if !a.ended() || a.recorded {
            return;
        }
        a.recorded = true;
        let mut plan = a.plan.clone();
        match a.stop.clone() {
            None => {
                let note = a.best.as_ref().map_or("", |b| b.timed.note.as_str());
                plan.status = CaptureStatus::Exact;
                plan.message = format!(
                    "reached the grasp point within {:.2e} m; every body at least {} m from \
                     every obstacle (attempt {}, margin {} m){note}",
                    plan.summary.goal_error_m,
                    self.options.clearance.d_safe_m,
                    a.settings.index + 1,
                    a.settings.margin
                );
                self.conclude(plan);
            }
            Some(stop) => {
                plan.status = stop.status;
                plan.message = stop.message;
                if !stop.retry {
                    self.conclude(plan);
                    return;
                }
                if a.reached == Some(Stage::Grow) {
                    self.tree_failures += 1;
                }
                if plan.status == CaptureStatus::InCollision {
                    self.collided = Some(plan.clone());
                }
                self.last = Some(plan);
            }
        }
    }

    fn conclude(&mut self, mut plan: CapturePlan) {
        self.timings.total = self.started.elapsed().as_secs_f64();
        plan.timings = self.timings;
        self.result = Some(plan);
    }
}
