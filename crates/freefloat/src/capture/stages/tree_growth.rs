//! Tree growth: the tree-expanding layer (the configured planner, improved RRT* by default, on
//! the end-effector point, inertial frame) with the obstacle-clearance and kinematic layers
//! inside the whole-arm checker ([`crate::layers::ArmChecker`]). Its output is the simplified
//! end-effector path, the orientation of every vertex, and the checker, whose accepted edges fix
//! the configurations the later stages use.
//!
//! The tree depends only on the problem and the options it reads (planner, checker, clearance,
//! kinematic layer) and on the attempt's seed, margin and iteration budget: the compare variants
//! differ only after it, so [`TreeCache`] grows it once and every variant branches from a copy.

use crate::capture::context::Context;
use crate::capture::options::CaptureOptions;
use crate::capture::outcome::{Outcome, Stop};
use crate::capture::result::{CapturePlan, CaptureStatus, Timings, TreeOutput};
use crate::error::Result;
use crate::layers::arm_checker::ArmCheckerSettings;
use crate::layers::tracking::VertexChart;
use crate::layers::{ArmChecker, PruneReason};
use crate::math::{Point2, Real};
use crate::planning::{Problem, Solution, Status};
use std::collections::HashMap;
use std::sync::Mutex;
use std::time::Instant;

/// What distinguishes the attempts' trees: the seed, the checker margin, the iteration budget
/// and whether edges may switch elbow branch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) struct TreeKey {
    pub seed: u64,
    pub margin_bits: u64,
    pub max_iterations: Option<u64>,
    pub branch_switch: bool,
}

/// One attempt's inputs to the tree stage.
#[derive(Debug, Clone, Copy)]
pub(crate) struct AttemptSettings {
    /// 0-based attempt number.
    pub index: usize,
    pub seed: u64,
    /// Checker margin (m).
    pub margin: Real,
    /// Attempts before this one whose tree missed the grasp (each doubles the budget; after
    /// one, edges may switch elbow branch: [`AttemptSettings::branch_switch`]).
    pub tree_failures: u32,
}

impl AttemptSettings {
    /// Edges of this attempt's tree may switch elbow branch: only after a tree without a path.
    /// A path on the start's branch needs no chart change in tracking and keeps every dynamic
    /// layer's one-branch model valid, so it is looked for first (docs/decisions.md, "A branch
    /// switch only after a tree without a path").
    pub fn branch_switch(&self) -> bool {
        self.tree_failures > 0
    }
}

/// A grown tree: the planner's solution, the checker after it, and what it cost (s).
#[derive(Clone)]
struct GrownTree<'c> {
    solution: Solution,
    checker: ArmChecker<'c>,
    plan_time: Real,
    clearance: Real,
    kinematic: Real,
}

/// Trees already grown for a context, by [`TreeKey`] (one per seed, margin and budget).
#[derive(Default)]
pub struct TreeCache<'c> {
    trees: Mutex<HashMap<TreeKey, GrownTree<'c>>>,
}

impl<'c> TreeCache<'c> {
    fn get(&self, key: &TreeKey) -> Option<GrownTree<'c>> {
        self.trees
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .get(key)
            .cloned()
    }

    fn insert(&self, key: TreeKey, tree: GrownTree<'c>) {
        self.trees
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .insert(key, tree);
    }
}

/// The tree stage's output: the simplified path, its vertex orientations, and the checker.
pub(crate) struct Grown<'c> {
    pub checker: ArmChecker<'c>,
    pub path: Vec<Point2>,
    pub phis: Vec<Real>,
    /// Each vertex's branch and elbow coordinates: where the tree switched elbow branch,
    /// tracking switches too ([`crate::layers::elbow_chart`]).
    pub charts: Vec<VertexChart>,
}

/// Grows the attempt's tree (or takes a copy of the one `cache` holds for it) into `plan`
/// (tree, pruned points, iterations, attempts, margin).
pub(crate) fn grow<'c>(
    ctx: &'c Context,
    options: &CaptureOptions,
    attempt: &AttemptSettings,
    cache: Option<&TreeCache<'c>>,
    plan: &mut CapturePlan,
    timings: &mut Timings,
) -> Result<Outcome<Grown<'c>>> {
    let problem = &ctx.problem;
    let g = &problem.grasp;
    // Adaptive budget: a retry after a tree without a path doubles the iteration budget (a hard
    // problem gets a larger tree; the time limit still bounds each attempt).
    let mut termination = options.termination;
    if let Some(n) = termination.max_iterations.filter(|_| attempt.tree_failures > 0) {
        termination.max_iterations = Some(n.saturating_mul(1 << attempt.tree_failures.min(6)));
    }
    let key = TreeKey {
        seed: attempt.seed,
        margin_bits: attempt.margin.to_bits(),
        max_iterations: termination.max_iterations,
        branch_switch: attempt.branch_switch(),
    };
    let cached = cache.and_then(|c| c.get(&key));
    // A tree taken from the cache cost this run nothing: its layer times are not added.
    let reused = cached.is_some();
    let grown = match cached {
        Some(t) => t,
        None => {
            let checker = ArmChecker::new(
                &ctx.prep.layer,
                checker_settings(ctx, options, attempt.margin, attempt.branch_switch()),
            )?;
            let query = Problem::new(ctx.start_pose.ee, g.point, g.tolerance_m)?;
            let t_plan = Instant::now();
            let solution = options
                .planner
                .solve(&query, &checker, &termination, attempt.seed)?;
            let plan_time = t_plan.elapsed().as_secs_f64();
            let (clearance, kinematic) = checker.layer_times();
            let t = GrownTree {
                solution,
                checker,
                plan_time,
                clearance,
                kinematic,
            };
            if let Some(c) = cache {
                c.insert(key, t.clone());
            }
            t
        }
    };
    let GrownTree {
        solution,
        checker,
        plan_time,
        clearance,
        kinematic,
    } = grown;
    if !reused {
        timings.clearance += clearance;
        timings.kinematic += kinematic;
        timings.tree += (plan_time - clearance - kinematic).max(0.0);
    }

    let snap = &solution.tree;
    plan.tree = TreeOutput {
        nodes: snap.points.clone(),
        parents: snap
            .parents
            .iter()
            .map(|p| p.map_or(-1, |v| v as i64))
            .collect(),
        iteration: (0..snap.points.len() as i64).collect(),
    };
    plan.pruned = checker.pruned();
    plan.summary.iterations = solution.stats.iterations;
    plan.summary.attempts = attempt.index + 1;
    plan.summary.margin_m = attempt.margin;
    let d_safe = options.clearance.d_safe_m;
    match solution.status {
        Status::Exact => {}
        Status::InvalidStart => {
            return Ok(Outcome::stop(
                CaptureStatus::InvalidStart,
                format!(
                    "start end-effector point: {}",
                    solution.message.unwrap_or_default()
                ),
            ));
        }
        Status::InvalidGoal => {
            return Ok(Outcome::stop(
                CaptureStatus::NoSolution,
                format!(
                    "grasp point: {}; {}",
                    solution.message.unwrap_or_default(),
                    goal_explanation(ctx, options, d_safe)
                ),
            ));
        }
        Status::Approximate | Status::Timeout => {
            let timed_out = options
                .termination
                .time_limit_s
                .is_some_and(|t| plan_time >= t);
            let mut message = format!(
                "the planner did not reach the grasp point in {} iterations ({:.3} s, attempt \
                 {}): closest tree node {:.4} m from it, {} nodes; pruned {}",
                solution.stats.iterations,
                plan_time,
                attempt.index + 1,
                closest_approach(&plan.tree.nodes, &g.point),
                plan.tree.nodes.len(),
                pruned_counts(&plan.pruned)
            );
            plan.ee_path = solution.path.clone();
            let switch = attempt.branch_switch();
            message += &branch_note(ctx, options, checker.body_threshold(), switch);
            // Another seed grows another (larger) tree: retry while attempts are left; a
            // planner time limit that ran out ends the capture.
            return Ok(Outcome::Stop(if timed_out {
                Stop::last(CaptureStatus::Timeout, message)
            } else {
                Stop::retry(CaptureStatus::NoSolution, message)
            }));
        }
    }
    let path = solution.simplified_path;
    plan.ee_path_kinematic = path.clone();
    let phis = checker.path_orientations(&path, ctx.start_pose.phi);
    let charts = checker.path_charts(&path);
    Ok(Outcome::Done(Grown {
        checker,
        path,
        phis,
        charts,
    }))
}

/// The whole-arm checker's settings for an attempt with `margin` (m), edges switching elbow
/// branch when `branch_switch`.
fn checker_settings(
    ctx: &Context,
    options: &CaptureOptions,
    margin: Real,
    branch_switch: bool,
) -> ArmCheckerSettings {
    let prep = &ctx.prep;
    let g = &ctx.problem.grasp;
    ArmCheckerSettings {
        bounds: prep.bounds,
        keep_out: ctx.problem.keep_out.clone(),
        clearance: options.clearance,
        theta_pred: prep.theta_start,
        predict_attitude: options.checker.predict_attitude,
        margin_m: if options.whole_arm_checking {
            margin
        } else {
            0.0
        },
        delta_m: options.checker.delta_m,
        ee_step_m: options.checker.ee_step_m,
        whole_arm: options.whole_arm_checking,
        start: ctx.start_pose.ee,
        q_start: prep.q_start,
        phi_start: ctx.start_pose.phi,
        branch: ctx.branch,
        grasp: g.point,
        grasp_tolerance_m: g.tolerance_m,
        approach_rad: g.approach_rad,
        tree_energy: options.optimization.tree_energy,
        branch_switch,
    }
}

/// Distance (m) of the tree node nearest to the grasp point (`inf` without nodes).
fn closest_approach(nodes: &[Point2], grasp: &Point2) -> Real {
    nodes
        .iter()
        .map(|p| (p - grasp).norm())
        .fold(Real::INFINITY, Real::min)
}

/// `reason: count` of the pruned points, in a fixed order.
fn pruned_counts(pruned: &[(Point2, PruneReason)]) -> String {
    use PruneReason as R;
    let parts: Vec<String> = [R::KeepOut, R::Clearance, R::LowFlexibility, R::NoIk, R::Singular]
        .iter()
        .map(|r| {
            let n = pruned.iter().filter(|(_, x)| x == r).count();
            format!("{} {n}", r.as_str())
        })
        .collect();
    parts.join(", ")
}

/// Why the kinematic layer rejected the grasp point, in the terms of issue 12: how many grid
/// orientations are clear (bodies ≥ d_safe, non-singular) at the predicted attitude and at any
/// base attitude; `no_ik` only when none is clear at any attitude.
fn goal_explanation(ctx: &Context, options: &CaptureOptions, d_safe: Real) -> String {
    let problem = &ctx.problem;
    match crate::capture::reachability::goal_reachability(problem, options, problem.grasp.point, d_safe) {
        Ok(r) if r.at_any == 0 => format!(
            "no_ik: no orientation of the {} on the grid has a configuration inside the joint \
             limits with every body {d_safe} m clear at any base attitude",
            r.orientation_samples
        ),
        Ok(r) => format!(
            "with every body {d_safe} m clear, {} of {} grid orientations have a configuration \
             at the attitude the base is predicted to reach and {} at some base attitude, but \
             none passes the checker's rule (d_safe + margin + delta at the predicted attitude)",
            r.at_predicted, r.orientation_samples, r.at_any
        ),
        Err(e) => format!("reachability not evaluated: {e}"),
    }
}

/// What the grasp point's reachability says about a tree that did not reach it: empty when it
/// has a configuration the checker accepts on the start's elbow branch (the tree could have
/// connected), else why not.
fn branch_note(
    ctx: &Context,
    options: &CaptureOptions,
    threshold: Real,
    branch_switch: bool,
) -> String {
    let arm = &ctx.prep.layer.arm;
    let tree = if !crate::layers::elbow_chart::has_elbow_chart(arm)
        && !crate::layers::branch_excursion::has_excursion(arm)
    {
        "the planner keeps the start's branch (a branch switch needs the 3-joint elbow chart \
         or the 2-joint excursion)"
    } else if branch_switch {
        "no edge of the tree that switches branch reached one"
    } else {
        "this tree kept the start's branch (trees after one without a path may switch branch)"
    };
    let problem = &ctx.problem;
    match crate::capture::reachability::goal_reachability(problem, options, problem.grasp.point, threshold)
    {
        Ok(r) if r.at_predicted > 0 && r.at_predicted_start_branch == 0 => format!(
            "; every configuration of the grasp point that keeps every body {threshold} m clear \
             at its predicted attitude ({} of {} orientations) is on the other elbow branch than \
             the start's, and {tree} [other_branch]",
            r.at_predicted, r.orientation_samples
        ),
        Ok(r) if r.at_predicted == 0 && r.at_any > 0 => format!(
            "; no configuration of the grasp point keeps every body {threshold} m clear at its \
             predicted attitude, {} of {} orientations do at other base attitudes \
             [attitude_prediction]",
            r.at_any, r.orientation_samples
        ),
        _ => String::new(),
    }
}
