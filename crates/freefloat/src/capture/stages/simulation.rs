//! The forward simulation of the full dynamics under the torques written to the plan's
//! trajectory ([`crate::trajectory::plan_simulation`], open loop unless `simulation.kp/kd` are
//! set): what executing the plan achieves. It stops the capture (`tolerance_not_reached`) when
//! the simulated end effector ends outside `grasp.tolerance_m`, or when the simulation itself
//! breaks down numerically (a runaway state whose mass matrix is no longer positive definite).

use crate::capture::candidate::Candidate;
use crate::capture::context::Context;
use crate::capture::options::CaptureOptions;
use crate::capture::outcome::Outcome;
use crate::capture::result::{CapturePlan, CaptureStatus, Timings};
use crate::error::{Error, Result};
use crate::layers::trajectory_check::check_configurations;
use crate::math::{Point2, Real};
use crate::trajectory::plan_simulation::simulate_plan;
use std::time::Instant;

/// Simulates `best`, whose trajectory the final check put into `plan`, and records it.
pub(crate) fn simulate(
    ctx: &Context,
    options: &CaptureOptions,
    best: &Candidate<'_>,
    attempt: usize,
    plan: &mut CapturePlan,
    timings: &mut Timings,
) -> Result<Outcome<()>> {
    let layer = &ctx.prep.layer;
    let g = &ctx.problem.grasp;
    let t_sim = Instant::now();
    let sim = match simulate_plan(&best.timed.reference, &plan.trajectory, &options.simulation) {
        Ok(sim) => sim,
        // A diverging integration is an outcome of this plan's torques, not bad input.
        Err(e @ (Error::NotPositiveDefinite { .. } | Error::NonFinite { .. })) => {
            timings.simulation += t_sim.elapsed().as_secs_f64();
            return Ok(Outcome::stop(
                CaptureStatus::ToleranceNotReached,
                format!(
                    "the forward simulation of the planned torques broke down ({e}) with \
                     simulation.kp = {} N m/rad, simulation.kd = {} N m s/rad and \
                     simulation.dt_s = {} s: RK4 at that step cannot follow the feedback or \
                     the motion (lower the gains or simulation.dt_s; attempt {})",
                    options.simulation.kp,
                    options.simulation.kd,
                    options.simulation.dt_s,
                    attempt + 1
                ),
            ));
        }
        Err(e) => return Err(e),
    };
    let sim_check = check_configurations(
        &layer.arm,
        &layer.obstacles,
        &sim.q,
        options.clearance.d_safe_m,
    );
    plan.simulation_min_clearance = sim_check.min_clearance;
    let ns = sim.t.len();
    let sim_ee = Point2::new(sim.ee[2 * (ns - 1)], sim.ee[2 * (ns - 1) + 1]);
    let s = &mut plan.summary;
    s.sim_goal_error_m = (sim_ee - g.point).norm();
    s.max_sim_ee_error_m = sim.ee_error.iter().copied().fold(0.0, Real::max);
    s.angular_momentum_drift = sim.angular_momentum_drift;
    s.linear_momentum_drift = sim.linear_momentum_drift;
    plan.simulation = sim;
    timings.simulation += t_sim.elapsed().as_secs_f64();
    if !(plan.summary.sim_goal_error_m <= g.tolerance_m) {
        return Ok(Outcome::stop(
            CaptureStatus::ToleranceNotReached,
            format!(
                "the forward simulation of the planned torques ends {:.3e} m from the grasp \
                 point (the trajectory {:.3e} m); grasp.tolerance_m = {} m (attempt {}){}",
                plan.summary.sim_goal_error_m,
                plan.summary.goal_error_m,
                g.tolerance_m,
                attempt + 1,
                best.timed.note
            ),
        ));
    }
    Ok(Outcome::Done(()))
}
