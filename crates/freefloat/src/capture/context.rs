//! The context of a capture run, built once per problem: the validated problem and options,
//! the kinematic layer (arm, obstacles, system centre of mass), the start state and the
//! end-effector sampling bounds. Every stage reads it; none changes it.

use super::options::CaptureOptions;
use super::problem::CaptureProblem;
use crate::error::Result;
use crate::geometry::Bounds;
use crate::layers::planar_arm::ArmPose;
use crate::layers::{Joints, KinematicLayer, PlanarArm};
use crate::math::{Point2, Real};
use std::time::Instant;

/// Everything built once per problem.
pub(crate) struct Prepared {
    pub layer: KinematicLayer,
    pub q_start: Joints,
    pub theta_start: Real,
    pub bounds: Bounds,
}

/// A run: its options, what is built once, the start pose and branch, and when
/// the run started (for the overall `time_limit_s`).
pub(crate) struct Context<'a> {
    pub options: &'a CaptureOptions,
    pub prep: Prepared,
    /// The start configuration's pose (end effector, orientation, bodies).
    pub start_pose: ArmPose,
    /// Elbow branch of the start configuration.
    pub branch: Real,
    pub started: Instant,
}

impl<'a> Context<'a> {
    /// Validates and builds everything once.
    pub fn new(problem: &'a CaptureProblem, options: &'a CaptureOptions) -> Result<Self> {
        let started = Instant::now();
        let prep = prepare(problem, options)?;
        let arm = &prep.layer.arm;
        let start_pose = arm.pose(
            Point2::new(problem.q0[0], problem.q0[1]),
            prep.theta_start,
            &prep.q_start,
        );
        let branch = arm.branch_of(&prep.q_start);
        Ok(Context {
            options,
            prep,
            start_pose,
            branch,
            started,
        })
    }

    /// Seconds past the overall `time_limit_s`, if any (the run must stop with `timeout`).
    pub fn over_time(&self) -> Option<Real> {
        let t = self.started.elapsed().as_secs_f64();
        self.options.time_limit_s.filter(|&limit| t > limit).map(|_| t)
    }
}

/// Validates the problem and builds the kinematic layer (system centre of mass from `q0`).
pub(crate) fn prepare(problem: &CaptureProblem, options: &CaptureOptions) -> Result<Prepared> {
    let robot = &problem.robot;
    problem.validate(options)?;
    let arm = PlanarArm::from_robot(robot)?;
    let obstacles = problem.arm_obstacles()?;
    let q = &problem.q0;
    let q_start = Joints::from_slice(&q[3..]);
    let theta_start = q[2];
    let com = Point2::new(q[0], q[1]) + arm.com_offset(theta_start, &q_start);
    let reach: Real = arm.mount.norm() + arm.len.iter().sum::<Real>();
    let bounds = match problem.bounds {
        Some(b) => b,
        None => {
            let h = reach + 0.1;
            Bounds::new(
                Point2::new(com.x - h, com.y - h),
                Point2::new(com.x + h, com.y + h),
            )?
        }
    };
    options.validate(Some(&bounds))?;
    let layer = KinematicLayer::new(robot.clone(), obstacles, options.kinematic, com)?;
    Ok(Prepared {
        layer,
        q_start,
        theta_start,
        bounds,
    })
}

