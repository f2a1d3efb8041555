//! The paper's greedy policy of eqs. 15–16 on the velocity and acceleration at each waypoint
//! ([`crate::layers::greedy_timing`]), as a dynamic stage: the current plan's path and
//! duration stay, its speed along the path is redistributed by a time warp of its time law.
//! It runs last (a later stage that re-times the path would drop the warp).

use crate::capture::candidate::Candidate;
use crate::capture::refine::{Refine, StageInputs, StageReport};
use crate::capture::result::{CaptureSummary, Timings};
use crate::capture::timed::{executed_objective, Timed};
use crate::error::Result;
use crate::layers::greedy_timing::{TimingChoice, TimingModel};
use crate::math::Real;
use crate::trajectory::plan_simulation::{sample_trajectory, Reference};
use std::time::Instant;

/// The stage's state: the policy's choice once it ran.
#[derive(Default)]
pub(crate) struct GreedyTiming {
    choice: Option<TimingChoice>,
    skipped: Option<&'static str>,
}

impl<'l> Refine<'l> for GreedyTiming {
    fn name(&self) -> &'static str {
        "greedy_timing"
    }

    fn propose(
        &mut self,
        inp: &StageInputs<'_, 'l>,
        current: &Candidate<'l>,
        _earlier: &[StageReport],
        _summary: &mut CaptureSummary,
        timings: &mut Timings,
    ) -> Result<Option<Candidate<'l>>> {
        let t = Instant::now();
        let reference = &current.timed.reference;
        if reference.warp.is_some() {
            self.skipped = Some("the plan is already warped");
            return Ok(None);
        }
        if reference.law.end_speed != 0.0 || reference.law.start != 0.0 || reference.s.len() < 3 {
            self.skipped = Some("a moving-end law or fewer than 3 waypoints");
            return Ok(None);
        }
        let o = &inp.options.optimization.torque;
        let model = TimingModel::new(reference, o.weight_energy, o.weight_torque)?;
        let choice = model.choose();
        let warp = choice.warp.clone();
        self.choice = Some(choice);
        let Some(warp) = warp else {
            timings.torque += t.elapsed().as_secs_f64();
            return Ok(None);
        };
        let warped = Reference {
            arm: reference.arm,
            spline: reference.spline.clone(),
            s: reference.s.clone(),
            theta0: reference.theta0.clone(),
            dtheta0_ds: reference.dtheta0_ds.clone(),
            law: reference.law,
            warp: Some(warp),
        };
        let traj = sample_trajectory(&warped, inp.options.simulation.sample_dt_s)?;
        // The model holds the limits on its grid; the samples between its points must too.
        if !within_limits(&inp.layer.robot, &traj) {
            self.skipped = Some("its executed samples exceed a joint velocity or torque limit");
            timings.torque += t.elapsed().as_secs_f64();
            return Ok(None);
        }
        let objective =
            executed_objective(&inp.layer.robot, &traj, o.weight_energy, o.weight_torque)?;
        timings.torque += t.elapsed().as_secs_f64();
        Ok(Some(Candidate {
            path: current.path.clone(),
            phis: current.phis.clone(),
            tracked: current.tracked.clone(),
            timed: Timed {
                reference: warped,
                traj,
                note: current.timed.note.clone(),
            },
            objective,
        }))
    }

    fn detail(&self) -> String {
        match (&self.choice, self.skipped) {
            (_, Some(why)) => format!("no proposal: {why}"),
            (Some(c), _) if c.warp.is_none() => format!(
                "no change: {} pass(es) did not lower peak |τ|, ∫‖τ‖² dt and peak |ω0| together on its model (convergence rule)",
                c.passes
            ),
            (Some(c), _) => format!(
                "speed redistributed in {} pass(es); model peak |τ| {:.4} -> {:.4} N m, ∫‖τ‖² dt {:.4} -> {:.4}, peak |ω0| {:.5} -> {:.5} rad/s",
                c.passes,
                c.before.peak_tau,
                c.after.peak_tau,
                c.before.tau_squared,
                c.after.tau_squared,
                c.before.peak_omega,
                c.after.peak_omega
            ),
            (None, None) => "did not run".into(),
        }
    }

    fn model(&self) -> (Real, Real) {
        self.choice.as_ref().map_or((Real::NAN, Real::NAN), |c| {
            (c.before.objective, c.after.objective)
        })
    }
}

/// Every sampled joint rate and torque within the robot's limits.
fn within_limits(
    robot: &crate::model::Robot,
    traj: &crate::trajectory::plan_simulation::Trajectory,
) -> bool {
    let (n, nv) = (robot.n_joints(), robot.nv());
    (0..n).all(|k| {
        let body = robot.joint_body(k);
        traj.v
            .chunks_exact(nv)
            .all(|v| v[3 + k].abs() <= body.velocity_limit)
            && traj
                .tau
                .chunks_exact(n)
                .all(|t| t[k].abs() <= body.torque_limit)
    })
}
