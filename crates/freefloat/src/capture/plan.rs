//! The capture pipeline: checks, tree expansion with the whole-arm checker, tracking, time law,
//! the dynamic stages ([`super::refine`]), torques, exact final check (with retries),
//! simulation, summary.

use super::candidate::{score, Candidate};
use super::context::Context;
use super::options::{CaptureOptions, OptimizationPolicy, StageKind};
use super::problem::CaptureProblem;
use super::refine::{run_stage, Refine, StageInputs};
use super::result::{CapturePlan, CaptureStatus, Timings, TreeOutput};
use super::stages::corner_rounding::{round_path_corners, CornerRounding};
use super::stages::energy_layer::EnergyLayer;
use super::stages::greedy_policy::GreedyPolicy;
use super::stages::torque_layer::TorqueLayer;
use super::timed::{peak, Timed};
use crate::error::Result;
use crate::layers::arm_checker::ArmCheckerSettings;
use crate::layers::tracking::{track, Tracked};
use crate::layers::trajectory_check::{check_between, check_configurations};
use crate::layers::{ArmChecker, KinematicLayer};
use crate::math::{Point2, Real};
use crate::planning::{Problem, Status};
use crate::trajectory::plan_simulation::simulate_plan;
use std::time::Instant;

/// The waypoints of `tracked` and what they say about the tracking, into `plan`.
fn record_waypoints(plan: &mut CapturePlan, layer: &KinematicLayer, tracked: &Tracked) {
    plan.waypoints_q.clear();
    for j in 0..tracked.s.len() {
        plan.waypoints_q.extend(tracked.q_full(layer, j));
    }
    plan.waypoints_ee_error = tracked.ee_error.clone();
    let s = &mut plan.summary;
    s.tracking_iterations = tracked.iterations;
    s.max_waypoint_error_m = tracked.ee_error.iter().copied().fold(0.0, Real::max);
    let mut data = layer.data();
    s.min_manipulability_m2 = (0..tracked.s.len())
        .map(|j| {
            layer
                .manipulability(&mut data, &tracked.q_full(layer, j))
                .unwrap_or(0.0)
        })
        .fold(Real::INFINITY, Real::min);
}

/// Plans a capture motion. `Err` only for bad input; outcomes are the plan's status.
pub fn plan_capture(problem: &CaptureProblem, options: &CaptureOptions) -> Result<CapturePlan> {
    let t_total = Instant::now();
    let ctx = Context::new(problem, options)?;
    let prep = &ctx.prep;
    let layer = &prep.layer;
    let arm = &layer.arm;
    let robot = &layer.robot;
    let (nq, nv) = (robot.nq(), robot.nv());
    let d_safe = options.clearance.d_safe_m;
    let mut timings = Timings::default();
    let finish = |mut plan: CapturePlan, mut timings: Timings| {
        timings.total = t_total.elapsed().as_secs_f64();
        plan.timings = timings;
        Ok(plan)
    };

    // Start configuration: every body at least d_safe from every obstacle.
    let start_pose = &ctx.start_pose;
    if let Some(c) = layer.obstacles.closest(arm, start_pose) {
        if c.distance < d_safe {
            let msg = format!(
                "start configuration: `{}` is {:.4} m from {} (clearance.d_safe_m = {} m{})",
                arm.names[c.body],
                c.distance,
                layer.obstacles.column_name(arm, c.obstacle),
                d_safe,
                if c.distance <= 0.0 {
                    "; they touch"
                } else {
                    ""
                }
            );
            return finish(
                CapturePlan::outcome(CaptureStatus::InvalidStart, msg),
                timings,
            );
        }
    }
    // Reachability: the end effector stays in an annulus around the fixed system centre of mass.
    let (r_min, r_max) = arm.reach_annulus();
    let g = &problem.grasp;
    let r = (g.point - layer.com).norm();
    if r > r_max + g.tolerance_m || r + g.tolerance_m < r_min {
        let msg = format!(
            "grasp point ({}, {}) is {:.4} m from the system centre of mass ({:.4}, {:.4}); the \
             end effector can only reach distances in [{:.4}, {:.4}] m (zero momentum keeps the \
             centre of mass fixed)",
            g.point.x, g.point.y, r, layer.com.x, layer.com.y, r_min, r_max
        );
        return finish(
            CapturePlan::outcome(CaptureStatus::UnreachableGoal, msg),
            timings,
        );
    }

    let branch = ctx.branch;
    let mut last: Option<CapturePlan> = None;
    let mut collided: Option<CapturePlan> = None;
    // The margin doubles after a final-check violation only (a planner or tracking failure
    // retries with the next seed and the same margin).
    let mut margin = options.checker.margin_m;
    let mut tree_failures: u32 = 0;
    for attempt in 0..options.checker.max_attempts {
        if attempt > 0
            && last
                .as_ref()
                .is_some_and(|p| p.status == CaptureStatus::InCollision)
        {
            margin *= 2.0;
        }
        if let Some(t) = ctx.over_time() {
            let mut plan = last.take().unwrap_or_else(|| {
                CapturePlan::outcome(CaptureStatus::Timeout, String::new())
            });
            plan.status = CaptureStatus::Timeout;
            plan.message = format!(
                "the capture ran {t:.3} s, past time_limit_s = {} s, before attempt {}",
                options.time_limit_s.unwrap_or(Real::INFINITY),
                attempt + 1
            );
            return finish(plan, timings);
        }
        let seed = options.seed.wrapping_add(attempt as u64);
        let settings = ArmCheckerSettings {
            bounds: prep.bounds,
            keep_out: problem.keep_out.clone(),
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
            start: start_pose.ee,
            q_start: prep.q_start,
            phi_start: start_pose.phi,
            branch,
            grasp: g.point,
            grasp_tolerance_m: g.tolerance_m,
            approach_rad: g.approach_rad,
            tree_energy: options.optimization.tree_energy,
        };
        let checker = ArmChecker::new(layer, settings)?;
        let query = Problem::new(start_pose.ee, g.point, g.tolerance_m)?;
        let t_plan = Instant::now();
        // Adaptive budget: a retry after a tree without a path doubles the iteration budget
        // (a hard problem gets a larger tree; the time limit still bounds each attempt).
        let mut termination = options.termination;
        if let Some(n) = termination.max_iterations.filter(|_| tree_failures > 0) {
            termination.max_iterations = Some(n.saturating_mul(1 << tree_failures.min(6)));
        }
        let solution = options
            .planner
            .solve(&query, &checker, &termination, seed)?;
        let plan_time = t_plan.elapsed().as_secs_f64();
        let (cl, kin) = checker.layer_times();
        timings.clearance += cl;
        timings.kinematic += kin;
        timings.tree += (plan_time - cl - kin).max(0.0);

        let mut plan = CapturePlan::outcome(CaptureStatus::NoSolution, String::new());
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
        plan.summary.attempts = attempt + 1;
        plan.summary.margin_m = margin;
        match solution.status {
            Status::Exact => {}
            Status::InvalidStart => {
                plan.status = CaptureStatus::InvalidStart;
                plan.message = format!(
                    "start end-effector point: {}",
                    solution.message.unwrap_or_default()
                );
                return finish(plan, timings);
            }
            Status::InvalidGoal => {
                plan.status = CaptureStatus::NoSolution;
                plan.message = format!(
                    "grasp point: {}; {}",
                    solution.message.unwrap_or_default(),
                    goal_explanation(problem, options, d_safe)
                );
                return finish(plan, timings);
            }
            Status::Approximate | Status::Timeout => {
                let timed_out = options
                    .termination
                    .time_limit_s
                    .is_some_and(|t| plan_time >= t);
                plan.status = if timed_out {
                    CaptureStatus::Timeout
                } else {
                    CaptureStatus::NoSolution
                };
                plan.message = format!(
                    "the planner did not reach the grasp point in {} iterations ({:.3} s, \
                     attempt {}): closest tree node {:.4} m from it, {} nodes; pruned {}",
                    solution.stats.iterations,
                    plan_time,
                    attempt + 1,
                    closest_approach(&plan.tree.nodes, &g.point),
                    plan.tree.nodes.len(),
                    pruned_counts(&plan.pruned)
                );
                plan.ee_path = solution.path.clone();
                plan.message += &branch_note(problem, options, checker.body_threshold());
                if timed_out {
                    return finish(plan, timings);
                }
                // Another seed grows another (larger) tree: retry while attempts are left.
                tree_failures += 1;
                last = Some(plan);
                continue;
            }
        }
        let path = solution.simplified_path.clone();
        plan.ee_path_kinematic = path.clone();
        let phis = checker.path_orientations(&path, start_pose.phi);
        let optimizing = options.optimization.policy != OptimizationPolicy::None;
        let kinds = options.optimization.stage_kinds();
        // Without the dynamic layers the corners are rounded only when asked for; with them,
        // rounding is one of the greedy stages (optimize.rs).
        let (path, phis) = if optimizing {
            (path, phis)
        } else {
            let radius = options.tracking.corner_radius_m.unwrap_or(0.0);
            plan.summary.corner_radius_m = radius;
            round_path_corners(&checker, path, phis, radius)
        };

        // Tracking (bodies keep d_safe + δ at every waypoint with whole-arm checking).
        let track_path = |path: &[Point2], phis: &[Real]| {
            track(
                layer,
                path,
                phis,
                branch,
                &prep.q_start,
                prep.theta_start,
                options
                    .whole_arm_checking
                    .then_some(d_safe + options.checker.delta_m),
                g.approach_rad,
                &options.tracking,
            )
        };
        let t_track = Instant::now();
        let tracked = if path.len() >= 2 {
            track_path(&path, &phis)?
        } else {
            None
        };
        timings.tracking += t_track.elapsed().as_secs_f64();
        let Some(tracked) = tracked else {
            plan.ee_path = path.clone();
            if path.len() >= 2 {
                plan.status = CaptureStatus::TrackingFailed;
                plan.message = format!(
                    "tracking: a waypoint has no inverse-kinematics solution inside the joint \
                     limits at the base pose the motion produces (attempt {})",
                    attempt + 1
                );
                last = Some(plan);
                continue;
            }
            plan.status = CaptureStatus::AlreadyAtGoal;
            plan.message = format!(
                "the end effector starts {:.3e} m from the grasp point, within grasp.tolerance_m \
                 = {} m: there is no motion to plan",
                (start_pose.ee - g.point).norm(),
                g.tolerance_m
            );
            return finish(plan, timings);
        };
        if !tracked.converged {
            plan.ee_path = path.clone();
            record_waypoints(&mut plan, layer, &tracked);
            plan.status = CaptureStatus::TrackingFailed;
            plan.message = format!(
                "tracking did not bring every waypoint within {} m (worst {:.3e} m after {} \
                 passes, attempt {})",
                options.tracking.tolerance_m,
                plan.summary.max_waypoint_error_m,
                tracked.iterations,
                attempt + 1
            );
            // Another seed gives another path: retry while attempts are left.
            last = Some(plan);
            continue;
        }
        let mut best = score(layer, path, phis, tracked, options, &mut timings)?;
        if optimizing {
            let inputs = StageInputs {
                checker: &checker,
                layer,
                track: &track_path,
                options,
                branch,
                threshold: if options.whole_arm_checking {
                    checker.body_threshold()
                } else {
                    Real::NEG_INFINITY
                },
                tracking_threshold: if options.whole_arm_checking {
                    d_safe + options.checker.delta_m
                } else {
                    Real::NEG_INFINITY
                },
                approach_rad: g.approach_rad,
                seed,
            };
            let radius = options
                .tracking
                .corner_radius_m
                .unwrap_or(super::DYNAMIC_CORNER_RADIUS_M);
            plan.summary.corner_radius_m = if kinds.contains(&StageKind::CornerRounding) {
                radius
            } else {
                0.0
            };
            // Corner rounding first: the energy layer's moves make new corners, and its plan is
            // judged with them rounded the same way when rounding helped.
            let mut stages: Vec<Box<dyn Refine<'_>>> = kinds
                .iter()
                .map(|k| -> Box<dyn Refine<'_>> {
                    match k {
                        StageKind::CornerRounding => Box::new(CornerRounding { radius }),
                        StageKind::EnergyLayer => Box::new(EnergyLayer::new(&best, radius)),
                        StageKind::TorqueLayer => Box::new(TorqueLayer::new(
                            options.optimization.torque.orientation_steps,
                        )),
                        StageKind::GreedyPolicy => Box::<GreedyPolicy>::default(),
                    }
                })
                .collect();
            for stage in stages.iter_mut() {
                run_stage(
                    stage.as_mut(),
                    &inputs,
                    &mut best,
                    &mut plan.stages,
                    &mut plan.summary,
                    &mut timings,
                )?;
            }
        }
        let Candidate {
            path,
            tracked,
            timed,
            objective,
            ..
        } = best;
        plan.ee_path = path;
        plan.summary.path_length_m = crate::planning::path_length(&plan.ee_path);
        plan.summary.executed_objective = objective;
        record_waypoints(&mut plan, layer, &tracked);
        let Timed {
            reference,
            traj,
            note,
        } = timed;
        let law = reference.law;
        let t_law = Instant::now();
        // Exact final check at every output sample and conservatively between samples.
        let check = check_configurations(arm, &layer.obstacles, &traj.q, d_safe);
        let (between, between_limits) = check_between(
            layer,
            &reference,
            &layer.obstacles,
            &traj.s,
            d_safe,
            options.checker.delta_m,
        );
        timings.time_law += t_law.elapsed().as_secs_f64();
        let n_samples = traj.t.len();
        let last_q = &traj.q[(n_samples - 1) * nq..];
        let final_ee = Point2::new(
            traj.ee[2 * (n_samples - 1)],
            traj.ee[2 * (n_samples - 1) + 1],
        );
        let s = &mut plan.summary;
        s.goal_error_m = (final_ee - g.point).norm();
        s.min_clearance_m = check
            .min_clearance
            .iter()
            .copied()
            .fold(Real::INFINITY, Real::min);
        s.peak_repulsion_n = options.clearance.repulsion(s.min_clearance_m);
        let n_joints = arm.n_joints();
        s.peak_joint_rate_rad_s = (0..n_joints).map(|k| peak(&traj.v, nv, 3 + k)).collect();
        s.peak_tau_nm = (0..n_joints)
            .map(|k| peak(&traj.tau, n_joints, k))
            .collect();
        s.peak_base_omega_rad_s = peak(&traj.v, nv, 2);
        s.peak_base_speed_m_s = traj
            .v
            .chunks_exact(nv)
            .map(|r| (r[0] * r[0] + r[1] * r[1]).sqrt())
            .fold(0.0, Real::max);
        s.base_attitude_change_rad = last_q[2] - problem.q0[2];
        s.base_displacement_m =
            ((last_q[0] - problem.q0[0]).powi(2) + (last_q[1] - problem.q0[1]).powi(2)).sqrt();
        s.duration_s = law.duration;
        s.joint_rate_limits_ok = (0..n_joints)
            .all(|k| s.peak_joint_rate_rad_s[k] <= arm_velocity_limit(robot, k) * (1.0 + 1e-9));
        s.torque_limits_ok = (0..n_joints)
            .all(|k| s.peak_tau_nm[k] <= robot.joint_body(k).torque_limit * (1.0 + 1e-9));
        super::summary::motion_metrics(s, &traj, nv);
        plan.trajectory_min_clearance = check.min_clearance.clone();
        let mut collisions = check.collisions;
        collisions.extend(between);
        let limits_ok = check.joint_limits_ok && between_limits;
        plan.collisions = collisions;
        plan.trajectory = traj;

        // Simulation of the full dynamics.
        let t_sim = Instant::now();
        let sim = simulate_plan(&reference, &plan.trajectory, &options.simulation)?;
        let sim_check = check_configurations(arm, &layer.obstacles, &sim.q, d_safe);
        plan.simulation_min_clearance = sim_check.min_clearance;
        let ns = sim.t.len();
        let sim_ee = Point2::new(sim.ee[2 * (ns - 1)], sim.ee[2 * (ns - 1) + 1]);
        plan.summary.sim_goal_error_m = (sim_ee - g.point).norm();
        plan.summary.max_sim_ee_error_m = sim.ee_error.iter().copied().fold(0.0, Real::max);
        plan.summary.angular_momentum_drift = sim.angular_momentum_drift;
        plan.summary.linear_momentum_drift = sim.linear_momentum_drift;
        plan.simulation = sim;
        timings.simulation += t_sim.elapsed().as_secs_f64();

        if plan.collisions.is_empty() && limits_ok {
            // Clear and inside the position limits; `exact` only when it also ends within the
            // tolerance, holds the rate and torque limits and the simulation agrees.
            if let Some((status, why)) = final_verdict(&plan, robot, g.tolerance_m) {
                plan.status = status;
                plan.message = format!("{why} (attempt {}){note}", attempt + 1);
                return finish(plan, timings);
            }
            plan.status = CaptureStatus::Exact;
            plan.message = format!(
                "reached the grasp point within {:.2e} m; every body at least {} m from every \
                 obstacle (attempt {}, margin {} m){note}",
                plan.summary.goal_error_m,
                d_safe,
                attempt + 1,
                margin
            );
            return finish(plan, timings);
        }
        plan.status = CaptureStatus::InCollision;
        plan.message =
            format!(
            "the final trajectory violates {}: {} violating sample(s){}, first: `{}` at {:.4} m from {} \
             (sample {}){note}",
            if limits_ok { "clearance.d_safe_m" } else { "the joint limits or clearance.d_safe_m" },
            crate::layers::trajectory_check::violation_count(&plan.collisions),
            if options.whole_arm_checking {
                format!(" after {} attempt(s)", attempt + 1)
            } else {
                " (whole_arm_checking = false: only the end effector was checked while planning)"
                    .into()
            },
            plan.collisions.first().map_or("-", |c| c.body.as_str()),
            plan.collisions.first().map_or(0.0, |c| c.distance_m),
            plan.collisions.first().map_or("-", |c| c.obstacle.as_str()),
            plan.collisions.first().map_or(0, |c| c.sample),
        );
        let retry = options.whole_arm_checking;
        collided = Some(plan.clone());
        last = Some(plan);
        if !retry {
            break;
        }
    }
    let mut plan = last
        .unwrap_or_else(|| CapturePlan::outcome(CaptureStatus::NoSolution, "no attempt".into()));
    // A trajectory that collides says more than a later attempt without any: report the last
    // in-collision plan, with what the later attempts ended in.
    if let Some(mut c) = collided.filter(|_| plan.status != CaptureStatus::InCollision) {
        c.message = format!(
            "{}; the later attempts ended `{}`: {}",
            c.message,
            plan.status.as_str(),
            plan.message
        );
        c.summary.attempts = plan.summary.attempts;
        plan = c;
    }
    finish(plan, timings)
}

/// Why a clear trajectory inside the position limits is still not `exact` (`None`: it is):
/// it ends outside the tolerance, breaks a rate or torque limit, or the forward simulation
/// ends outside the tolerance.
fn final_verdict(
    plan: &CapturePlan,
    robot: &crate::model::Robot,
    tolerance: Real,
) -> Option<(CaptureStatus, String)> {
    let s = &plan.summary;
    if !(s.goal_error_m <= tolerance) {
        return Some((
            CaptureStatus::ToleranceNotReached,
            format!(
                "the trajectory ends {:.3e} m from the grasp point; grasp.tolerance_m = {} m",
                s.goal_error_m, tolerance
            ),
        ));
    }
    let over = |peaks: &[Real], limit: &dyn Fn(usize) -> Real, unit: &str| -> Vec<String> {
        peaks
            .iter()
            .enumerate()
            .filter(|(k, p)| **p > limit(*k) * (1.0 + 1e-9))
            .map(|(k, p)| format!("joint {} {:.4} {unit} (limit {})", k + 1, p, limit(k)))
            .collect()
    };
    let mut broken = over(
        &s.peak_joint_rate_rad_s,
        &|k| arm_velocity_limit(robot, k),
        "rad/s",
    );
    broken.extend(over(
        &s.peak_tau_nm,
        &|k| robot.joint_body(k).torque_limit,
        "N m",
    ));
    if !broken.is_empty() {
        return Some((
            CaptureStatus::LimitsViolated,
            format!("the trajectory breaks the limits: {}", broken.join(", ")),
        ));
    }
    if !(s.sim_goal_error_m <= tolerance) {
        return Some((
            CaptureStatus::ToleranceNotReached,
            format!(
                "the forward simulation of the planned torques ends {:.3e} m from the grasp \
                 point (the trajectory {:.3e} m); grasp.tolerance_m = {} m",
                s.sim_goal_error_m, s.goal_error_m, tolerance
            ),
        ));
    }
    None
}

/// Distance (m) of the tree node nearest to the grasp point (`inf` without nodes).
fn closest_approach(nodes: &[Point2], grasp: &Point2) -> Real {
    nodes
        .iter()
        .map(|p| (p - grasp).norm())
        .fold(Real::INFINITY, Real::min)
}

/// `reason: count` of the pruned points, in a fixed order.
fn pruned_counts(pruned: &[(Point2, crate::layers::PruneReason)]) -> String {
    use crate::layers::PruneReason as R;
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
fn goal_explanation(problem: &CaptureProblem, options: &CaptureOptions, d_safe: Real) -> String {
    match super::reachability::goal_reachability(problem, options, problem.grasp.point, d_safe) {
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
fn branch_note(problem: &CaptureProblem, options: &CaptureOptions, threshold: Real) -> String {
    match super::reachability::goal_reachability(problem, options, problem.grasp.point, threshold)
    {
        Ok(r) if r.at_predicted > 0 && r.at_predicted_start_branch == 0 => format!(
            "; every configuration of the grasp point that keeps every body {threshold} m clear \
             at its predicted attitude ({} of {} orientations) is on the other elbow branch than \
             the start's, and the planner keeps the start's branch [other_branch]",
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

fn arm_velocity_limit(robot: &crate::model::Robot, k: usize) -> Real {
    robot.joint_body(k).velocity_limit
}
