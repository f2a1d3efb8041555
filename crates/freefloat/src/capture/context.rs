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

/// Everything built once per problem.
pub(crate) struct Prepared {
    pub layer: KinematicLayer,
    pub q_start: Joints,
    pub theta_start: Real,
    pub bounds: Bounds,
}

/// A validated capture problem with what is built once: the kinematic layer, the start pose and
/// elbow branch. Owned, so a Python object can keep it while its stages run one by one.
pub struct Context {
    pub(crate) problem: CaptureProblem,
    /// The options the context was validated with (the tree stage's; variants branched from it
    /// may differ after the tree, [`super::CaptureRun::branch`]).
    pub(crate) options: CaptureOptions,
    pub(crate) prep: Prepared,
    /// The start configuration's pose (end effector, orientation, bodies).
    pub(crate) start_pose: ArmPose,
    /// Elbow branch of the start configuration.
    pub(crate) branch: Real,
}

impl Context {
    /// Validates the problem and the options and builds everything once.
    pub fn new(problem: CaptureProblem, options: CaptureOptions) -> Result<Self> {
        let prep = prepare(&problem, &options)?;
        let arm = &prep.layer.arm;
        let start_pose = arm.pose(
            Point2::new(problem.q0[0], problem.q0[1]),
            prep.theta_start,
            &prep.q_start,
        );
        let branch = arm.branch_of(&prep.q_start);
        Ok(Context {
            problem,
            options,
            prep,
            start_pose,
            branch,
        })
    }

    /// The problem.
    pub fn problem(&self) -> &CaptureProblem {
        &self.problem
    }

    /// The options it was validated with.
    pub fn options(&self) -> &CaptureOptions {
        &self.options
    }

    /// The kinematic layer (arm, obstacles, system centre of mass).
    pub fn layer(&self) -> &KinematicLayer {
        &self.prep.layer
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
