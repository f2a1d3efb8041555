//! A capture problem: robot, obstacles in both frames, keep-out zones, start configuration and
//! grasp point.

use crate::geometry::{Bounds, Obstacle};
use crate::math::{Point2, Real};
use crate::model::Robot;

/// The grasp: where the end effector must end (m, inertial), within what distance, and with
/// which end-effector orientations.
#[derive(Debug, Clone, PartialEq)]
pub struct Grasp {
    /// Grasp point (m, inertial).
    pub point: Point2,
    /// Largest final distance from the grasp point (m).
    pub tolerance_m: Real,
    /// Allowed end-effector orientations `[min, max]` at the grasp (rad, inertial, `min ≤ max`,
    /// taken modulo 2π from `min`), `None` = any.
    pub approach_rad: Option<[Real; 2]>,
}

/// A capture problem. The base starts at rest with zero momentum.
#[derive(Debug, Clone)]
pub struct CaptureProblem {
    /// The robot (planar, three revolute joints).
    pub robot: Robot,
    /// End-effector sampling region (m, inertial); `None` = a square around the system centre of
    /// mass with half side `max reach + 0.1 m`.
    pub bounds: Option<Bounds>,
    /// Obstacles fixed in the inertial frame (m).
    pub obstacles_inertial: Vec<Obstacle>,
    /// Obstacles fixed in the base frame (m, base body frame: origin at the base centre of mass).
    pub obstacles_base: Vec<Obstacle>,
    /// End-effector keep-out zones (m, inertial).
    pub keep_out: Vec<Obstacle>,
    /// Start configuration `[x0, y0, θ0, q1, q2, q3]` (m, rad).
    pub q0: Vec<Real>,
    /// The grasp.
    pub grasp: Grasp,
}
