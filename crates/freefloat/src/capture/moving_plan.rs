//! Capture of a moving target (issue 14): plan to a time-parameterized goal.
//!
//! 1. **Capture times.** The candidate times of `target.capture_window_s` are screened: the grasp
//!    point at `T` must lie in the reach annulus, move no faster than
//!    `time_law.max_ee_speed_m_s`, the target frozen at `T` must keep the arm's start posture
//!    `d_safe + margin + δ` clear (else no tree motion leaves the start), the grasp point must be
//!    `d_safe` clear and have a clear, non-singular configuration with the end-effector
//!    orientation within `approach_tolerance_rad` of the grasp direction (the whole-arm
//!    checker's goal rule at the margin of the coming attempt, target frozen at `T`), and so must
//!    the pre-grasp point of a final segment of `approach_length_m`, or else of one of
//!    [`APPROACH_FRACTIONS`] of it (a grasp point moving against its grasp direction puts the
//!    full segment's pre-grasp point at the target's face).
//! 2. **Path.** For the earliest screened `T` the motion can reach, the tree (unchanged, with the
//!    whole-arm checker) plans the end-effector path to the *pre-grasp* point
//!    `p_pre = g(T) − approach_length v̂_g(T)` in the world where the target's obstacles stand
//!    where they are at `T`; the path then ends with the straight segment `p_pre → g(T)` along the
//!    grasp point's velocity, so the end effector can arrive moving with it.
//! 3. **Time law with a moving end.** Minimum jerk from rest to `ṡ(T) = v_e`, `s̈(T) = 0`
//!    ([`TimeLaw::moving_end`]), after a rest phase when the motion is shorter than `T`; `v_e` is
//!    chosen on the executed joint spline (`v_e = u·v_g / |u|²`, `u = d ee / ds` at the end) so
//!    the end-effector velocity at `T` is the grasp point's up to the tangent's direction error.
//!    If `T` is too early for the path at the allowed speed, the next screened time that fits is
//!    tried (the goal moved, so the path is planned again).
//! 4. **Checks.** Fixed obstacles as always (exact at the samples, conservative between them);
//!    the target's obstacles at the time of each sample and conservatively between samples
//!    ([`super::moving_check`]). `exact` also needs the end effector within `grasp.tolerance_m`
//!    and its velocity within `target.velocity_tolerance_m_s` of the grasp point's at `T`, in the
//!    trajectory and in the forward simulation of the written torques.
//! 5. **Retries.** Each goal is a capture time: a tree that misses the pre-grasp point (and
//!    cannot be connected to it, [`super::moving_connect`]), a tracking failure, a collision
//!    (with a doubled margin) and a relative speed above the tolerance (after which only
//!    full-length final segments are screened) move on to a later time. An attempt (one
//!    iteration budget) tries [`TIMES_PER_ATTEMPT`] times before the next doubles the budget.
//!    A failure's message lists every capture time tried and why it failed.
//!    A collision while the arm still rests at its start posture is retried at the same time
//!    from a wait point away from the target's sweep ([`super::moving_wait`]).
//! 6. **Multi-layer stages** (`optimization.policy`): run on the timed plan, each proposal timed
//!    by the same moving-end law and exactly checked ([`super::moving_stages`]).
//!
//! Why not a space-time tree: docs/decisions.md ("Capture of a moving target").

use super::context::Context;
use super::moving_check::{check_moving_between, check_moving_samples};
use super::moving_connect::connect_to_goal;
use super::moving_wait::{wait_point, WaitPoint};
use super::candidate::Candidate;
use super::moving_stages::refine_moving;
use super::options::OptimizationPolicy;
use super::timed::{executed_objective, Timed};
use super::options::CaptureOptions;
use super::stages::final_check::verdict as final_verdict;
use super::stages::tracking::record_waypoints;
use super::problem::CaptureProblem;
use super::result::{CapturePlan, CaptureStatus, Timings, TreeOutput};
use super::target::{Target, TargetTrace};
use super::timed::{check_counts, peak};
use crate::error::Result;
use crate::layers::arm_checker::ArmCheckerSettings;
use crate::layers::tracking::{track, Tracked};
use crate::layers::trajectory_check::{check_between, check_configurations};
use crate::layers::{ArmChecker, ArmObstacles, KinematicLayer};
use crate::math::{Point2, Real, Vector2};
use crate::model::{ee_jacobian, Data};
use crate::planning::{Problem, Status};
use crate::trajectory::plan_simulation::{sample_trajectory, simulate_plan, Reference, Trajectory};
use crate::trajectory::time_law::{FirstLeg, TimeLaw, TimeLawTiming, MAX_END_SPEED_RATIO};
use std::time::Instant;

/// Re-planning rounds allowed on top of `checker.max_attempts` when a capture time turns out
/// too early for the planned path (each moves to a later time).
pub const RETIME_ROUNDS: usize = 6;

/// How much later the next capture time is after a tree that did not reach the pre-grasp
/// point (s): a goal and a target pose different enough to matter.
pub const RETRY_TIME_STEP_S: Real = 2.0;

/// Capture times one attempt (one iteration budget and margin) tries: a tree that misses the
/// pre-grasp point moves to the next capture time with the same budget, since a goal elsewhere
/// (another pre-grasp point, another target pose) is more often reached than the same goal
/// with a larger tree (docs/decisions.md, "Capture of a moving target").
pub const TIMES_PER_ATTEMPT: u32 = 3;

/// The goal of one capture time.
struct Goal {
    t: Real,
    grasp: Point2,
    velocity: Vector2,
    pre: Point2,
    approach: [Real; 2],
}

/// Fractions of `approach_length_m` the screen tries, longest first: where the full segment's
/// pre-grasp point is blocked or has no clear configuration (a grasp point moving against its
/// grasp direction puts the pre-grasp point towards the target's face), a shorter final segment
/// often is clear; the relative speed at capture (the segment's tangent error times the grasp
/// speed) is checked as always.
pub const APPROACH_FRACTIONS: [Real; 3] = [1.0, 0.5, 0.25];

/// The goal at `t` with a final segment of `length` m.
fn goal_at(target: &Target, t: Real, length: Real) -> Goal {
    let st = target.state_at(t);
    let speed = st.grasp_velocity.norm();
    let pre = if speed > 0.0 {
        st.grasp - st.grasp_velocity * (length / speed)
    } else {
        st.grasp
    };
    Goal {
        t,
        grasp: st.grasp,
        velocity: st.grasp_velocity,
        pre,
        approach: target.approach_at(t),
    }
}

/// The kinematic layer of the world with the target's obstacles where they are at `t`.
fn frozen_layer(problem: &CaptureProblem, options: &CaptureOptions, com: Point2, target: &Target, t: Real) -> Result<KinematicLayer> {
    let mut inertial = problem.obstacles_inertial.clone();
    inertial.extend(target.obstacles_at(t));
    let obstacles = ArmObstacles::new(inertial, problem.obstacles_base.clone())?;
    KinematicLayer::new(problem.robot.clone(), obstacles, options.kinematic, com)
}

/// The whole-arm checker's settings for the tree to `goal`, grown from the start or, after a
/// first leg, from the wait point `from` (moving_wait.rs).
fn checker_settings(ctx: &Context, problem: &CaptureProblem, margin: Real, goal: &Goal, from: Option<&WaitPoint>) -> ArmCheckerSettings {
    let options = &ctx.options;
    let start = ArmCheckerSettings {
        bounds: ctx.prep.bounds,
        keep_out: problem.keep_out.clone(),
        clearance: options.clearance,
        theta_pred: ctx.prep.theta_start,
        predict_attitude: options.checker.predict_attitude,
        margin_m: if options.whole_arm_checking { margin } else { 0.0 },
        delta_m: options.checker.delta_m,
        ee_step_m: options.checker.ee_step_m,
        whole_arm: options.whole_arm_checking,
        start: ctx.start_pose.ee,
        q_start: ctx.prep.q_start,
        phi_start: ctx.start_pose.phi,
        branch: ctx.branch,
        grasp: goal.pre,
        grasp_tolerance_m: problem.grasp.tolerance_m,
        approach_rad: Some(goal.approach),
        tree_energy: options.optimization.tree_energy,
        // The moving-target plan tracks on the start's branch (one chart).
        branch_switch: false,
    };
    match from {
        None => start,
        Some(w) => ArmCheckerSettings {
            start: w.ee,
            q_start: w.config.q,
            phi_start: w.config.phi,
            theta_pred: w.config.pose.theta0,
            ..start
        },
    }
}

/// What the screen says of one candidate capture time.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Verdict {
    Ok,
    OutOfReach,
    TooFast,
    EeBlocked,
    NoConfiguration,
    StartBlocked,
}

/// The screen of the candidate capture times (module documentation, step 1), evaluated lazily
/// in time order and cached: a plan usually needs only the first few clear times after its
/// earliest possible one, a failure message all of them.
struct Screener<'a> {
    ctx: &'a Context,
    problem: &'a CaptureProblem,
    target: &'a Target,
    times: Vec<Real>,
    verdicts: Vec<Option<Verdict>>,
    /// The final segment's length of each time that passed (m).
    lengths: Vec<Real>,
    /// How many of [`APPROACH_FRACTIONS`] the screen tries.
    fractions: usize,
    /// The checker margin the verdicts were computed with (m): the screen asks what the tree
    /// of the next attempt will ask, and a doubled margin clears the cache.
    margin: Real,
}

impl<'a> Screener<'a> {
    fn new(ctx: &'a Context, problem: &'a CaptureProblem, target: &'a Target) -> Self {
        let times = target.capture_times();
        let verdicts = vec![None; times.len()];
        let lengths = vec![target.approach_length; times.len()];
        Screener { ctx, problem, target, times, verdicts, lengths, fractions: APPROACH_FRACTIONS.len(), margin: ctx.options.checker.margin_m }
    }

    /// Screens full-length final segments only from now on.
    fn full_length_only(&mut self) {
        if self.fractions > 1 {
            self.fractions = 1;
            self.verdicts.iter_mut().for_each(|v| *v = None);
        }
    }

    /// Screens with checker margin `margin` (m) from now on.
    fn set_margin(&mut self, margin: Real) {
        if margin != self.margin {
            self.margin = margin;
            self.verdicts.iter_mut().for_each(|v| *v = None);
        }
    }

    fn verdict(&mut self, i: usize) -> Result<Verdict> {
        if let Some(v) = self.verdicts[i] {
            return Ok(v);
        }
        let (v, length) = self.evaluate(self.times[i])?;
        self.verdicts[i] = Some(v);
        self.lengths[i] = length;
        Ok(v)
    }

    /// The goal of the screened time `t` (one of the window's times), with its final segment.
    fn goal(&self, t: Real) -> Goal {
        let length = self.times.iter().position(|&x| x == t).map_or(self.target.approach_length, |i| self.lengths[i]);
        goal_at(self.target, t, length)
    }

    /// The verdict at `t` and the final segment's length it holds for (m).
    fn evaluate(&self, t: Real) -> Result<(Verdict, Real)> {
        let (ctx, problem, target) = (self.ctx, self.problem, self.target);
        let options = &ctx.options;
        let layer = &ctx.prep.layer;
        let full = target.approach_length;
        let (r_min, r_max) = layer.arm.reach_annulus();
        let at_grasp = goal_at(target, t, 0.0);
        let r = (at_grasp.grasp - layer.com).norm();
        if r > r_max || r < r_min {
            return Ok((Verdict::OutOfReach, full));
        }
        if at_grasp.velocity.norm() > max_speed(options) {
            return Ok((Verdict::TooFast, full));
        }
        // The tree starts from the start configuration in the world frozen at `t`: a target
        // that stands on the arm's start posture then (it drifts or turns there) blocks every
        // motion out of the start.
        let d_safe = options.clearance.d_safe_m;
        let at_t = target.arm_obstacles_at(t)?;
        let threshold = d_safe + self.margin + options.checker.delta_m;
        if at_t.closest(&layer.arm, &ctx.start_pose).is_some_and(|c| c.distance < threshold && c.obstacle < at_t.len()) {
            return Ok((Verdict::StartBlocked, full));
        }
        let frozen = frozen_layer(problem, options, layer.com, target, t)?;
        let base = layer.arm.base_for(&layer.com, ctx.prep.theta_start, &ctx.prep.q_start);
        let ee_clear = |p: &Point2| frozen.obstacles.point_distance(p, &base, ctx.prep.theta_start) >= d_safe;
        if !ee_clear(&at_grasp.grasp) {
            return Ok((Verdict::EeBlocked, full));
        }
        // The whole-arm checker's goal rule at the grasp point and at the pre-grasp point (the
        // tree's goal), with the approach orientations, on the start's elbow branch (the tree's
        // motions keep it).
        let clear = |g: &Goal| -> Result<bool> {
            let checker = ArmChecker::new(&frozen, checker_settings(ctx, problem, self.margin, g, None))?;
            Ok(checker.goal_configurations(&g.pre).iter().any(|c| c.branch == ctx.branch))
        };
        if !clear(&at_grasp)? {
            return Ok((Verdict::NoConfiguration, full));
        }
        let mut verdict = Verdict::EeBlocked;
        for &fraction in &APPROACH_FRACTIONS[..self.fractions] {
            let goal = goal_at(target, t, fraction * full);
            if (goal.pre - layer.com).norm() > r_max || !ee_clear(&goal.pre) {
                continue;
            }
            if clear(&goal)? {
                return Ok((Verdict::Ok, fraction * full));
            }
            verdict = Verdict::NoConfiguration;
        }
        Ok((verdict, full))
    }

    /// The first clear time `≥ from` that also satisfies `admissible` (checked before the
    /// screen, cheap), if any.
    fn next_ok(&mut self, from: Real, admissible: &dyn Fn(Real) -> bool) -> Result<Option<Real>> {
        for i in 0..self.times.len() {
            let t = self.times[i];
            if t < from || !admissible(t) {
                continue;
            }
            if self.verdict(i)? == Verdict::Ok {
                return Ok(Some(t));
            }
        }
        Ok(None)
    }

    /// Counts of every verdict over the whole window (screens what is left).
    fn counts(&mut self) -> Result<[usize; 6]> {
        let mut c = [0usize; 6];
        for i in 0..self.times.len() {
            c[self.verdict(i)? as usize] += 1;
        }
        Ok(c)
    }
}

fn max_speed(options: &CaptureOptions) -> Real {
    match options.time_law.timing {
        TimeLawTiming::MaxEeSpeed(v) => v,
        // Rejected while reading (target.rs `grasp_of`); the default speed keeps this total.
        TimeLawTiming::Duration(_) => 0.1,
    }
}

/// Peak path speed of the moving-end law over `d` s for `length` m ending at `ve` m/s.
fn law_peak_speed(length: Real, d: Real, ve: Real) -> Real {
    (0..=400)
        .map(|i| {
            let u = i as Real / 400.0;
            let (u2, u3) = (u * u, u * u * u);
            length / d * (30.0 * u2 - 60.0 * u3 + 30.0 * u2 * u2) + ve * (-12.0 * u2 + 28.0 * u3 - 15.0 * u2 * u2)
        })
        .fold(0.0, Real::max)
}

/// The motion's duration for a path of `length` m ending at `ve` m/s: the rest-to-rest law's
/// duration at `v_max` (`1.875 L / v_max`), lengthened until its peak speed is at most `v_max`,
/// and never so long that s(t) would not be monotone. `None`: no such duration (`ve > v_max`).
fn motion_duration(length: Real, ve: Real, v_max: Real) -> Option<Real> {
    if ve > v_max {
        return None;
    }
    let longest = if ve > 0.0 { MAX_END_SPEED_RATIO * length / ve * 0.999 } else { Real::INFINITY };
    let mut d = 1.875 * length / v_max;
    while law_peak_speed(length, d, ve) > v_max {
        d *= 1.02;
        if d > longest {
            return None;
        }
    }
    (d <= longest).then_some(d)
}

/// d ee / ds at the end of `reference` (m/m, inertial): a one-sided difference over 1e-6 m on
/// the executed joint spline with its base placement.
fn end_tangent(reference: &Reference<'_>) -> Vector2 {
    let l = reference.law.length;
    let h = 1e-6 * l.max(1e-3);
    let ee = |s: Real| {
        let (q, _) = reference.config_at(s);
        reference.arm.placement(reference.theta_at(s), &q).1
    };
    (ee(l) - ee(l - h)) / h
}

/// End-effector velocity (m/s, inertial) of the state `q`, `v` (the model's EE Jacobian).
fn ee_velocity(robot: &crate::model::Robot, data: &mut Data, q: &[Real], v: &[Real]) -> Result<Vector2> {
    ee_jacobian(robot, data, q)?;
    let row = |r: usize| (0..v.len()).map(|k| data.jac[(r, k)] * v[k]).sum::<Real>();
    Ok(Vector2::new(row(0), row(1)))
}

/// The timed trajectory for `tracked` captured at `goal.t`: the moving-end law over
/// `[T − D, T]`, `D` = [`motion_duration`] stretched by `stretch`; with a first leg of
/// `first_leg` m (a wait point, moving_wait.rs) that leg rest-to-rest from t = 0 at
/// `time_law.max_ee_speed_m_s` (stretched alike), a rest, and the moving-end law over the rest of
/// the path. `Err(Some(t))`: the capture needs a time of at least `t`; `Err(None)`: no law ends
/// at the grasp speed (faster than `v_max`).
fn time_moving<'l>(
    layer: &'l KinematicLayer,
    tracked: &Tracked,
    goal: &Goal,
    options: &CaptureOptions,
    stretch: Real,
    first_leg: Option<Real>,
) -> Result<std::result::Result<(Reference<'l>, Trajectory, Real), Option<Real>>> {
    let total = *tracked.s.last().unwrap_or(&0.0);
    let leg = first_leg.filter(|&l| l > 0.0 && l < total);
    let length = total - leg.unwrap_or(0.0);
    let v_max = max_speed(options);
    let mut reference = Reference {
        arm: layer,
        spline: tracked.spline.clone(),
        s: tracked.s.clone(),
        theta0: tracked.theta0.clone(),
        dtheta0_ds: tracked.dtheta0_ds.clone(),
        law: TimeLaw::moving_end(total, 0.0, goal.t.max(1e-9), 0.0)?,
        warp: None,
    };
    // End speed on the executed spline (module documentation, step 3).
    let u = end_tangent(&reference);
    let ve = if goal.velocity.norm() > 0.0 { (u.dot(&goal.velocity) / u.norm_squared()).max(0.0) } else { 0.0 };
    let Some(d) = motion_duration(length, ve, v_max) else {
        return Ok(Err(None));
    };
    let d = d * stretch;
    if ve > 0.0 && ve * d > MAX_END_SPEED_RATIO * length * 0.999 {
        return Ok(Err(None));
    }
    let d1 = leg.map_or(0.0, |l| 1.875 * l / v_max * stretch);
    if d + d1 > goal.t {
        return Ok(Err(Some(d + d1)));
    }
    check_counts(goal.t, options)?;
    reference.law = match leg {
        None => TimeLaw::moving_end(length, goal.t - d, goal.t, ve)?,
        Some(l) => TimeLaw::moving_end_after_leg(total, FirstLeg { length: l, duration: d1 }, goal.t - d, goal.t, ve)?,
    };
    let traj = sample_trajectory(&reference, options.simulation.sample_dt_s)?;
    Ok(Ok((reference, traj, ve)))
}

/// The moving-end timing of `tracked` ([`time_moving`]) when it keeps the joint rate and torque
/// limits, ends within `tolerance` m and `target.velocity_tolerance_m_s` of the grasp point and
/// passes the exact checks against the fixed and the target's obstacles; `None` otherwise (a
/// dynamic stage's proposal that is not a valid plan, moving_stages.rs).
#[allow(clippy::too_many_arguments)]
fn timed_checked<'l>(
    layer: &'l KinematicLayer,
    target: &Target,
    tracked: &Tracked,
    goal: &Goal,
    options: &CaptureOptions,
    stretch: Real,
    first_leg: Option<Real>,
    tolerance: Real,
) -> Result<Option<Timed<'l>>> {
    let Ok((reference, traj, _)) = time_moving(layer, tracked, goal, options, stretch, first_leg)? else {
        return Ok(None);
    };
    let robot = &layer.robot;
    let (n, nq, nv) = (robot.n_joints(), robot.nq(), robot.nv());
    let within = (0..n).all(|k| {
        let body = robot.joint_body(k);
        peak(&traj.v, nv, 3 + k) <= body.velocity_limit && peak(&traj.tau, n, k) <= body.torque_limit
    });
    let rows = traj.t.len();
    if !within || rows == 0 {
        return Ok(None);
    }
    let mut data = Data::new(robot);
    let v_ee = ee_velocity(robot, &mut data, &traj.q[(rows - 1) * nq..], &traj.v[(rows - 1) * nv..])?;
    let ee = Point2::new(traj.ee[2 * (rows - 1)], traj.ee[2 * (rows - 1) + 1]);
    if !((ee - goal.grasp).norm() <= tolerance && (v_ee - goal.velocity).norm() <= target.velocity_tolerance) {
        return Ok(None);
    }
    let (d_safe, delta) = (options.clearance.d_safe_m, options.checker.delta_m);
    let fixed = check_configurations(&layer.arm, &layer.obstacles, &traj.q, d_safe);
    if !(fixed.collisions.is_empty() && fixed.joint_limits_ok) {
        return Ok(None);
    }
    let (between, limits_ok) = check_between(layer, &reference, &layer.obstacles, &traj.s, d_safe, delta);
    if !(between.is_empty() && limits_ok) {
        return Ok(None);
    }
    if !check_moving_samples(&layer.arm, target, &traj.t, &traj.q, d_safe)?.collisions.is_empty()
        || !check_moving_between(layer, &reference, target, &traj.t, d_safe, delta)?.is_empty()
    {
        return Ok(None);
    }
    Ok(Some(Timed { reference, traj, note: String::new() }))
}

/// Plans the capture of the moving `target` (module documentation). `Err` only for bad input.
pub(crate) fn plan_moving_capture(problem: &CaptureProblem, options: &CaptureOptions, target: &Target) -> Result<CapturePlan> {
    let t_total = Instant::now();
    let ctx = Context::new(problem.clone(), options.clone())?;
    // The overall wall-time limit (`time_limit_s`): past it, no further attempt starts.
    let over_time = || {
        let t = t_total.elapsed().as_secs_f64();
        options.time_limit_s.filter(|&limit| t > limit).map(|_| t)
    };
    let prep = &ctx.prep;
    let layer = &prep.layer;
    let arm = &layer.arm;
    let robot = &layer.robot;
    let d_safe = options.clearance.d_safe_m;
    let delta = options.checker.delta_m;
    let mut timings = Timings::default();
    let finish = |mut plan: CapturePlan, mut timings: Timings| {
        timings.total = t_total.elapsed().as_secs_f64();
        plan.timings = timings;
        plan.target = Some(TargetTrace::at_times(target, &plan.trajectory.t));
        Ok(plan)
    };
    let outcome = |status, msg: String| CapturePlan::outcome(status, msg);

    // Start: every body d_safe from the fixed obstacles and from the target as it is at t = 0.
    let start_pose = &ctx.start_pose;
    let at0 = target.arm_obstacles_at(0.0)?;
    for (obstacles, moving) in [(&layer.obstacles, false), (&at0, true)] {
        if let Some(c) = obstacles.closest(arm, start_pose).filter(|c| c.distance < d_safe && (!moving || c.obstacle < obstacles.len())) {
            let name = obstacles.column_name(arm, c.obstacle);
            let name = if moving { name.replacen("obstacles_inertial", "target.obstacles", 1) } else { name };
            let msg = format!(
                "start configuration: `{}` is {:.4} m from {} at t = 0 (clearance.d_safe_m = {} m)",
                arm.names[c.body], c.distance, name, d_safe
            );
            return finish(outcome(CaptureStatus::InvalidStart, msg), timings);
        }
    }

    let [lo, hi] = target.window;
    let v_max = max_speed(options);
    let mut screener = Screener::new(&ctx, problem, target);
    let n_times = screener.times.len();
    // Earliest time the end effector could get there at the allowed speed (the rest-to-rest
    // duration of the straight line): a first guess, corrected once the path is known.
    let straight = |t: Real| 1.875 * (target.state_at(t).grasp - start_pose.ee).norm() / v_max <= t;
    let t_screen = Instant::now();
    let first = screener.next_ok(0.0, &straight)?;
    timings.kinematic += t_screen.elapsed().as_secs_f64();
    if first.is_none() {
        let t_screen = Instant::now();
        let [ok, out_of_reach, too_fast, ee_blocked, no_configuration, start_blocked] = screener.counts()?;
        timings.kinematic += t_screen.elapsed().as_secs_f64();
        if ok == 0 {
            let msg = format!(
                "the grasp point is never in the reachable, clear workspace over \
                 target.capture_window_s = [{lo}, {hi}] s ({n_times} times every {} s): {out_of_reach} \
                 outside the reach annulus, {too_fast} moving faster than \
                 time_law.max_ee_speed_m_s = {v_max} m/s, {ee_blocked} with the end effector or \
                 its pre-grasp point closer than d_safe to an obstacle, {no_configuration} without a \
                 clear configuration within target.approach_tolerance_rad of the grasp direction, \
                 {start_blocked} with the target then closer to the arm's start posture than \
                 d_safe + checker margin + delta",
                target.step
            );
            // Too fast wherever it is in reach: the spin (or drift) is the reason.
            let status = if too_fast > 0 && ee_blocked + no_configuration + start_blocked == 0 {
                CaptureStatus::LimitsViolated
            } else {
                CaptureStatus::UnreachableGoal
            };
            return finish(outcome(status, msg), timings);
        }
        let msg = format!(
            "the grasp point is in the reachable, clear workspace at {ok} of {n_times} times of \
             target.capture_window_s = [{lo}, {hi}] s, but at none of them after the \
             {:.1} s the end effector needs to get there at time_law.max_ee_speed_m_s = {v_max} m/s",
            1.875 * (target.state_at(hi).grasp - start_pose.ee).norm() / v_max
        );
        return finish(outcome(CaptureStatus::UnreachableGoal, msg), timings);
    }
    let mut next = first;
    let mut margin = options.checker.margin_m;
    let mut last: Option<CapturePlan> = None;
    let mut attempt = 0usize;
    let mut rounds = 0usize;
    let mut stretch = 1.0;
    let mut tree_failures: u32 = 0;
    // Trees grown (each its own seed) and misses in the current attempt.
    let mut trees: u64 = 0;
    let mut misses: u32 = 0;
    // (capture time, why it failed) of every round, for the final message.
    let mut tried: Vec<(Real, &str)> = Vec::new();
    // After a collision with the target while the arm rested at its start posture, the arm
    // waits away from it (moving_wait.rs).
    let mut wait_mode = false;
    // Wait points whose trees missed (the next tree starts from another).
    let mut wait_skip = 0usize;
    while attempt < options.checker.max_attempts && rounds <= RETIME_ROUNDS {
        let Some(t_cap) = next else { break };
        if let Some(t) = over_time() {
            let mut plan = last.take().unwrap_or_else(|| outcome(CaptureStatus::Timeout, String::new()));
            plan.status = CaptureStatus::Timeout;
            plan.message = format!("the capture ran {t:.3} s, past time_limit_s = {} s", options.time_limit_s.unwrap_or(Real::INFINITY));
            return finish(plan, timings);
        }
        let goal = screener.goal(t_cap);
        let frozen = frozen_layer(problem, options, layer.com, target, t_cap)?;
        let t_wait = Instant::now();
        let wait = if wait_mode {
            wait_point(&ctx, target, &checker_settings(&ctx, problem, margin, &goal, None), &frozen, options, t_cap, v_max, wait_skip)?
        } else {
            None
        };
        timings.kinematic += t_wait.elapsed().as_secs_f64();
        let checker = ArmChecker::new(&frozen, checker_settings(&ctx, problem, margin, &goal, wait.as_ref()))?;
        let seed = options.seed.wrapping_add(trees);
        trees += 1;
        let tree_start = wait.map_or(start_pose.ee, |w| w.ee);
        let query = Problem::new(tree_start, goal.pre, problem.grasp.tolerance_m)?;
        let t_plan = Instant::now();
        // Each attempt whose trees all missed doubles the next one's iteration budget (as
        // plan.rs does after a miss).
        let mut termination = options.termination;
        if let Some(n) = termination.max_iterations.filter(|_| tree_failures > 0) {
            termination.max_iterations = Some(n.saturating_mul(1 << tree_failures.min(6)));
        }
        let solution = options.planner.solve(&query, &checker, &termination, seed)?;
        let plan_time = t_plan.elapsed().as_secs_f64();
        let (cl, kin) = checker.layer_times();
        timings.clearance += cl;
        timings.kinematic += kin;
        timings.tree += (plan_time - cl - kin).max(0.0);
        let mut plan = outcome(CaptureStatus::NoSolution, String::new());
        let snap = &solution.tree;
        plan.tree = TreeOutput {
            nodes: snap.points.clone(),
            parents: snap.parents.iter().map(|p| p.map_or(-1, |v| v as i64)).collect(),
            iteration: (0..snap.points.len() as i64).collect(),
        };
        plan.pruned = checker.pruned();
        plan.summary.iterations = solution.stats.iterations;
        plan.summary.attempts = attempt + 1;
        plan.summary.margin_m = margin;
        plan.summary.capture_time_s = t_cap;
        if solution.status == Status::InvalidGoal {
            // The pre-grasp point passed the screen at the start attitude's prediction but not
            // the tree's own test: the next capture time.
            plan.message = format!(
                "capture at t = {t_cap} s: the pre-grasp point ({:.4}, {:.4}): {}",
                goal.pre.x, goal.pre.y, solution.message.clone().unwrap_or_default()
            );
            next = screener.next_ok(t_cap + 1e-9, &straight)?;
            rounds += 1;
            tried.push((t_cap, "pre-grasp point invalid"));
            last = Some(plan);
            continue;
        }
        if solution.status == Status::InvalidStart {
            // The start end effector is not clear of the target frozen at T (it passes there
            // earlier or later): another capture time, not another seed.
            plan.message = format!(
                "capture at t = {t_cap} s: the start end-effector point is not clear of the target as it stands at that time: {}",
                solution.message.clone().unwrap_or_default()
            );
            next = screener.next_ok(t_cap + RETRY_TIME_STEP_S, &straight)?;
            rounds += 1;
            tried.push((t_cap, "start end effector blocked"));
            last = Some(plan);
            continue;
        }
        // A tree that stopped short: its nodes connected to the pre-grasp point directly
        // (moving_connect.rs).
        let connected = if solution.status == Status::Exact {
            None
        } else {
            let t_connect = Instant::now();
            let c = connect_to_goal(&checker, &solution.tree, goal.pre);
            timings.tree += t_connect.elapsed().as_secs_f64();
            c
        };
        if solution.status != Status::Exact && connected.is_none() {
            // A larger tree with the next seed, to a goal RETRY_TIME_STEP_S later (another
            // pre-grasp point and target pose).
            next = screener.next_ok(t_cap + RETRY_TIME_STEP_S, &straight)?.or(Some(t_cap));
            plan.message = format!(
                "capture at t = {t_cap} s: the planner did not reach the pre-grasp point ({:.4}, {:.4}) ({:?}, {} iterations, attempt {})",
                goal.pre.x, goal.pre.y, solution.status, solution.stats.iterations, attempt + 1
            );
            misses += 1;
            if wait.is_some() {
                wait_skip += 1;
            }
            if misses >= TIMES_PER_ATTEMPT {
                misses = 0;
                attempt += 1;
                tree_failures += 1;
            }
            tried.push((t_cap, "tree"));
            last = Some(plan);
            continue;
        }
        let mut path = connected.unwrap_or_else(|| solution.simplified_path.clone());
        let mut phis = checker.path_orientations(&path, wait.map_or(start_pose.phi, |w| w.config.phi));
        if let Some(p) = path.last_mut() {
            *p = goal.pre;
        }
        // With a wait point the path starts with the straight first leg to it.
        if wait.is_some() {
            path.insert(0, start_pose.ee);
            phis.insert(0, start_pose.phi);
        }
        if goal.pre != goal.grasp {
            path.push(goal.grasp);
            phis.push(*phis.last().unwrap_or(&start_pose.phi));
        }
        plan.ee_path_kinematic = path.clone();
        plan.ee_path = path.clone();
        plan.summary.path_length_m = crate::planning::path_length(&path);
        let t_track = Instant::now();
        let tracked = track(
            &frozen,
            &path,
            &phis,
            ctx.branch,
            &prep.q_start,
            prep.theta_start,
            options.whole_arm_checking.then_some(d_safe + delta),
            Some(goal.approach),
            &options.tracking,
        )?;
        timings.tracking += t_track.elapsed().as_secs_f64();
        let Some(tracked) = tracked.filter(|t| t.converged) else {
            plan.status = CaptureStatus::TrackingFailed;
            plan.message = format!("capture at t = {t_cap} s: tracking found no configuration within tracking.tolerance_m at a waypoint (attempt {})", attempt + 1);
            // Tracking fails where the goal is (its configuration), rarely because of the
            // path's shape: the next capture time.
            attempt += 1;
            next = screener.next_ok(t_cap + RETRY_TIME_STEP_S, &straight)?.or(Some(t_cap));
            tried.push((t_cap, "tracking"));
            last = Some(plan);
            continue;
        };
        record_waypoints(&mut plan, &frozen, &tracked);
        let t_law = Instant::now();
        let first_leg = wait.map(|w| (w.ee - start_pose.ee).norm());
        let timed = time_moving(layer, &tracked, &goal, options, stretch, first_leg)?;
        timings.time_law += t_law.elapsed().as_secs_f64();
        let (reference, traj, ve) = match timed {
            Ok(x) => x,
            Err(Some(needed)) => {
                // Too early for this path: the first screened time it fits (the goal moves
                // with it, so the path is planned again).
                rounds += 1;
                next = screener.next_ok(needed, &straight)?;
                plan.message = format!("capture at t = {t_cap} s: the path of {:.3} m needs {needed:.2} s at time_law.max_ee_speed_m_s", plan.summary.path_length_m);
                tried.push((t_cap, "path too long"));
                last = Some(plan);
                continue;
            }
            Err(None) => {
                next = screener.next_ok(t_cap + 1e-9, &straight)?;
                rounds += 1;
                plan.status = CaptureStatus::LimitsViolated;
                plan.message = format!(
                    "capture at t = {t_cap} s: no minimum-jerk motion of the {:.3} m path ends at the grasp point's speed {:.4} m/s within time_law.max_ee_speed_m_s = {v_max} m/s",
                    plan.summary.path_length_m, goal.velocity.norm()
                );
                tried.push((t_cap, "end speed"));
                last = Some(plan);
                continue;
            }
        };
        // Joint rate limits: at capture the rates are what following the grasp point takes (no
        // timing changes them); elsewhere a slower motion (a later capture) lowers them.
        let nv = robot.nv();
        let n = robot.n_joints();
        let rows = traj.t.len();
        let end_rate = |k: usize| traj.v[(rows - 1) * nv + 3 + k].abs() / robot.joint_body(k).velocity_limit;
        let end_ratio = (0..n).map(end_rate).fold(0.0, Real::max);
        if end_ratio > 1.0 {
            let k = (0..n).max_by(|a, b| end_rate(*a).total_cmp(&end_rate(*b))).unwrap_or(0);
            plan.status = CaptureStatus::LimitsViolated;
            plan.message = format!(
                "a matched-velocity capture is not possible within the joint rate limits: following the grasp point at {:.4} m/s at t = {t_cap} s needs joint {} at {:.4} rad/s (limit {} rad/s); the target spins or drifts too fast for this arm",
                goal.velocity.norm(), k + 1, traj.v[(rows - 1) * nv + 3 + k].abs(), robot.joint_body(k).velocity_limit
            );
            plan.trajectory = traj;
            return finish(plan, timings);
        }
        let ratio = (0..n).map(|k| peak(&traj.v, nv, 3 + k) / robot.joint_body(k).velocity_limit).fold(0.0, Real::max);
        if ratio > 1.0 {
            stretch *= ratio * 1.05;
            rounds += 1;
            plan.message = format!("capture at t = {t_cap} s: the motion breaks a joint rate limit by {ratio:.3}; slower motion next");
            tried.push((t_cap, "joint rates"));
            last = Some(plan);
            continue;
        }
        // The multi-layer stages of `optimization.policy` (moving_stages.rs), each proposal timed
        // by this plan's moving-end law and exactly checked.
        let o = &options.optimization.torque;
        let objective = executed_objective(robot, &traj, o.weight_energy, o.weight_torque)?;
        plan.summary.executed_objective = objective;
        let (reference, traj, ve) = if options.optimization.policy == OptimizationPolicy::None {
            (reference, traj, ve)
        } else {
            let whole_arm = options.whole_arm_checking.then_some(d_safe + delta);
            let track_fn = |p: &[Point2], ph: &[Real]| track(&frozen, p, ph, ctx.branch, &prep.q_start, prep.theta_start, whole_arm, Some(goal.approach), &options.tracking);
            let time_fn = |tr: &Tracked| -> Result<Option<Timed<'_>>> { timed_checked(layer, target, tr, &goal, options, stretch, first_leg, problem.grasp.tolerance_m) };
            let first = Candidate { path: path.clone(), phis: phis.clone(), tracked, timed: Timed { reference, traj, note: String::new() }, objective };
            let best = refine_moving(options, &checker, &frozen, ctx.branch, goal.approach, &track_fn, &time_fn, first, seed, &mut plan, &mut timings)?;
            plan.summary.executed_objective = best.objective;
            plan.ee_path = best.path.clone();
            plan.summary.path_length_m = crate::planning::path_length(&best.path);
            record_waypoints(&mut plan, &frozen, &best.tracked);
            let ve = best.timed.reference.law.end_speed;
            (best.timed.reference, best.timed.traj, ve)
        };
        // A kept proposal has its own samples.
        let rows = traj.t.len();

        // Exact checks: fixed obstacles, then the target's at the time of each sample.
        let t_check = Instant::now();
        let fixed = check_configurations(arm, &layer.obstacles, &traj.q, d_safe);
        let (between, between_limits) = check_between(layer, &reference, &layer.obstacles, &traj.s, d_safe, delta);
        let moving = check_moving_samples(arm, target, &traj.t, &traj.q, d_safe)?;
        let moving_between = check_moving_between(layer, &reference, target, &traj.t, d_safe, delta)?;
        timings.time_law += t_check.elapsed().as_secs_f64();
        // The target hit the arm before it left its start posture: no timing of this path
        // avoids that (moving_wait.rs).
        let hit_at_rest = reference.law.first_leg.is_none()
            && moving.collisions.iter().chain(&moving_between).any(|c| traj.t[c.sample] < reference.law.start);
        let per_sample: Vec<Real> = fixed.min_clearance.iter().zip(&moving.min_clearance).map(|(a, b)| a.min(*b)).collect();
        super::summary::trajectory_summary(&mut plan.summary, &traj, robot, &problem.q0, goal.grasp, &per_sample, &options.clearance);
        let s = &mut plan.summary;
        s.duration_s = reference.law.duration;
        s.motion_start_s = if reference.law.first_leg.is_some() { 0.0 } else { reference.law.start };
        s.min_clearance_moving_m = moving.min_clearance.iter().copied().fold(Real::INFINITY, Real::min);
        let mut data = Data::new(robot);
        let nq = robot.nq();
        let last_q = &traj.q[(rows - 1) * nq..];
        let v_ee = ee_velocity(robot, &mut data, last_q, &traj.v[(rows - 1) * nv..])?;
        let ee = Point2::new(traj.ee[2 * (rows - 1)], traj.ee[2 * (rows - 1) + 1]);
        let rel_v = v_ee - goal.velocity;
        s.capture_relative_position_m = vec![ee.x - goal.grasp.x, ee.y - goal.grasp.y];
        s.capture_relative_velocity_m_s = vec![rel_v.x, rel_v.y];
        s.capture_relative_speed_m_s = rel_v.norm();
        s.grasp_speed_m_s = goal.velocity.norm();
        let phi = arm.pose(Point2::new(last_q[0], last_q[1]), last_q[2], &last_q[3..]).phi;
        let dir = target.state_at(t_cap).grasp_direction;
        s.capture_approach_error_rad = (phi - dir + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
        super::summary::motion_metrics(s, &traj, nv);
        plan.trajectory_min_clearance = per_sample;
        let mut collisions = fixed.collisions;
        collisions.extend(between);
        collisions.extend(moving.collisions);
        collisions.extend(moving_between);
        let limits_ok = fixed.joint_limits_ok && between_limits;
        plan.collisions = collisions;
        plan.trajectory = traj;

        let t_sim = Instant::now();
        let sim = match simulate_plan(&reference, &plan.trajectory, &options.simulation) {
            Ok(sim) => sim,
            Err(e) => {
                plan.status = CaptureStatus::ToleranceNotReached;
                plan.message = format!("capture at t = {t_cap} s: the forward simulation of the planned torques broke down ({e}); lower simulation.dt_s");
                return finish(plan, timings);
            }
        };
        let sim_fixed = check_configurations(arm, &layer.obstacles, &sim.q, d_safe);
        let sim_moving = check_moving_samples(arm, target, &sim.t, &sim.q, d_safe)?;
        plan.simulation_min_clearance = sim_fixed.min_clearance.iter().zip(&sim_moving.min_clearance).map(|(a, b)| a.min(*b)).collect();
        let ns = sim.t.len();
        let sim_ee = Point2::new(sim.ee[2 * (ns - 1)], sim.ee[2 * (ns - 1) + 1]);
        let sim_v = ee_velocity(robot, &mut data, &sim.q[(ns - 1) * nq..], &sim.v[(ns - 1) * nv..])?;
        plan.summary.sim_goal_error_m = (sim_ee - goal.grasp).norm();
        plan.summary.sim_capture_relative_speed_m_s = (sim_v - goal.velocity).norm();
        plan.summary.max_sim_ee_error_m = sim.ee_error.iter().copied().fold(0.0, Real::max);
        plan.summary.angular_momentum_drift = sim.angular_momentum_drift;
        plan.summary.linear_momentum_drift = sim.linear_momentum_drift;
        plan.simulation = sim;
        timings.simulation += t_sim.elapsed().as_secs_f64();

        if !(plan.collisions.is_empty() && limits_ok) {
            let c = &plan.collisions.first();
            plan.status = CaptureStatus::InCollision;
            plan.message = format!(
                "capture at t = {t_cap} s: the trajectory violates clearance.d_safe_m or the joint limits: {} violating sample(s), first `{}` at {:.4} m from {} (sample {}, attempt {})",
                crate::layers::trajectory_check::violation_count(&plan.collisions),
                c.map_or("-", |c| c.body.as_str()),
                c.map_or(0.0, |c| c.distance_m),
                c.map_or("-", |c| c.obstacle.as_str()),
                c.map_or(0, |c| c.sample),
                attempt + 1
            );
            if hit_at_rest && !wait_mode {
                // The same capture time, waiting away from the start posture (next seed).
                wait_mode = true;
                attempt += 1;
                next = Some(t_cap);
                tried.push((t_cap, "collision at the start posture"));
                last = Some(plan);
                continue;
            }
            // Another tree (next seed), more margin and the next capture time: the target's
            // obstacles stood still at the capture time while the tree grew.
            margin *= 2.0;
            attempt += 1;
            screener.set_margin(margin);
            next = screener.next_ok(t_cap + RETRY_TIME_STEP_S, &straight)?.or(screener.next_ok(t_cap + 1e-9, &straight)?);
            tried.push((t_cap, "collision"));
            last = Some(plan);
            continue;
        }
        if let Some((status, why)) = final_verdict(&plan, robot, problem.grasp.tolerance_m) {
            plan.status = status;
            plan.message = format!("capture at t = {t_cap} s: {why}");
            return finish(plan, timings);
        }
        let s = &plan.summary;
        if !(s.sim_goal_error_m <= problem.grasp.tolerance_m) {
            plan.status = CaptureStatus::ToleranceNotReached;
            plan.message = format!(
                "capture at t = {t_cap} s: the forward simulation of the planned torques ends {:.3e} m from the grasp point (the trajectory {:.3e} m); grasp.tolerance_m = {} m",
                s.sim_goal_error_m, s.goal_error_m, problem.grasp.tolerance_m
            );
            return finish(plan, timings);
        }
        let tol_v = target.velocity_tolerance;
        if !(s.capture_relative_speed_m_s <= tol_v && s.sim_capture_relative_speed_m_s <= tol_v) {
            plan.status = CaptureStatus::ToleranceNotReached;
            plan.message = format!(
                "capture at t = {t_cap} s: the end effector moves {:.3e} m/s (simulation {:.3e} m/s) relative to the grasp point; target.velocity_tolerance_m_s = {tol_v} m/s",
                s.capture_relative_speed_m_s, s.sim_capture_relative_speed_m_s
            );
            // The executed spline's end tangent misses the grasp point's velocity: on a
            // shortened final segment, only full-length ones from now on; the next time.
            if (goal.pre - goal.grasp).norm() < 0.999 * target.approach_length {
                screener.full_length_only();
            }
            rounds += 1;
            next = screener.next_ok(t_cap + 1e-9, &straight)?;
            tried.push((t_cap, "relative speed"));
            last = Some(plan);
            continue;
        }
        plan.status = CaptureStatus::Exact;
        let waited = match (wait, plan.trajectory.t.is_empty()) {
            (Some(w), false) => format!(", waiting at ({:.4}, {:.4}) m until t = {:.2} s", w.ee.x, w.ee.y, reference.law.start),
            _ => String::new(),
        };
        plan.message = format!(
            "captured the moving grasp point at t = {t_cap} s (motion from t = {:.2} s{waited}) within {:.2e} m and {:.2e} m/s; every body at least {d_safe} m from every fixed and moving obstacle (attempt {}, margin {margin} m, end speed {ve:.4} m/s)",
            s.motion_start_s, s.goal_error_m, s.capture_relative_speed_m_s, attempt + 1
        );
        return finish(plan, timings);
    }
    let mut plan = last.unwrap_or_else(|| {
        outcome(
            CaptureStatus::UnreachableGoal,
            format!(
                "no clear capture time in target.capture_window_s = [{lo}, {hi}] s was left to try \
                 ({n_times} times every {} s)",
                target.step
            ),
        )
    });
    if !tried.is_empty() {
        let list: Vec<String> = tried.iter().map(|(t, why)| format!("{t} s {why}")).collect();
        plan.message = format!("{} (capture times tried: {})", plan.message, list.join(", "));
    }
    finish(plan, timings)
}
