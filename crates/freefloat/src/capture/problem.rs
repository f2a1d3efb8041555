//! A capture problem: robot, obstacles in both frames, keep-out zones, start configuration and
//! grasp point.

use super::options::CaptureOptions;
use crate::error::{Error, Result};
use crate::geometry::{Bounds, Obstacle};
use crate::layers::ArmObstacles;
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
#[derive(Debug, Clone, PartialEq)]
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
    /// The grasp (with a target: its grasp point at t = 0, the moving pipeline re-poses it).
    pub grasp: Grasp,
    /// The target body carrying the grasp point (issue 14); `None`: the grasp point is fixed and
    /// every obstacle is in `obstacles_inertial` / `obstacles_base`.
    pub target: Option<super::target::Target>,
}

impl CaptureProblem {
    /// Checks every value of the problem; errors name the key path of the capture file
    /// (`start.joints_rad`, `grasp.tolerance_m`, `obstacles[2].radius`).
    pub fn validate(&self, options: &CaptureOptions) -> Result<()> {
        let robot = &self.robot;
        robot.check_q("q0", &self.q0)?;
        robot.check_limits(&self.q0)?;
        let g = &self.grasp;
        crate::error::ensure_finite("grasp.point_m", &[g.point.x, g.point.y])?;
        // The tracking puts the end effector on the last waypoint only within its own
        // tolerance, so a tighter grasp tolerance could never be met.
        let floor = options.tracking.tolerance_m;
        if !(g.tolerance_m.is_finite() && g.tolerance_m >= floor && g.tolerance_m <= 1.0) {
            return Err(Error::invalid(
                "grasp.tolerance_m",
                g.tolerance_m,
                format!(
                    "a distance in [tracking.tolerance_m = {floor} m, 1 m] (the tracking reaches \
                     the last waypoint only within tracking.tolerance_m)"
                ),
            ));
        }
        if let Some([lo, hi]) = g.approach_rad {
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(Error::invalid(
                    "grasp.approach_rad",
                    format!("[{lo}, {hi}]"),
                    "[min, max] finite with min <= max (rad)",
                ));
            }
        }
        self.arm_obstacles()?;
        ArmObstacles::new(self.keep_out.clone(), Vec::new())
            .map_err(|e| e.map_field(|f| f.replacen("obstacles_inertial", "keep_out", 1)))?;
        Ok(())
    }

    /// The obstacles of both frames, compiled; errors name `obstacles[i]` / `base_obstacles[i]`
    /// as the file does.
    pub(crate) fn arm_obstacles(&self) -> Result<ArmObstacles> {
        // A static target's obstacles are fixed in the inertial frame like the others (its
        // moving counterpart is checked at the time each body is there, capture/moving_check.rs).
        let mut inertial = self.obstacles_inertial.clone();
        if let Some(t) = self.target.as_ref().filter(|t| t.is_static()) {
            inertial.extend(t.obstacles_at(0.0));
        }
        ArmObstacles::new(inertial, self.obstacles_base.clone()).map_err(
            |e| {
                e.map_field(|f| {
                    f.replacen("obstacles_inertial", "obstacles", 1)
                        .replacen("obstacles_base", "base_obstacles", 1)
                })
            },
        )
    }
}
