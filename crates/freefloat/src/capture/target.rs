//! The target body of a capture (issue 14): the debris the arm grasps, a rigid body moving in the
//! plane with a constant velocity of its centre and a constant spin about z, carrying the grasp
//! point, the grasp direction and its own obstacles (panels, booms) that turn with it.
//!
//! Constant spin is also the torque-free motion: in planar motion the rotation axis is z, the
//! Euler equation about it is `I_z ω̇ = 0` whatever the inertia, so no inertia is asked for.
//! Frames: `center_m`, `velocity_m_s` inertial; `grasp_point_m`, `grasp_direction_rad` and the
//! obstacles in the target's body frame (origin at its centre, axes turning with it).

use crate::error::{ensure_finite, Error, Result};
use crate::geometry::Obstacle;
use crate::layers::ArmObstacles;
use crate::math::{Point2, Real, Vector2};
use serde::Deserialize;

/// Most candidate capture times of a window (`capture_window_s` / `capture_step_s`), bounded
/// before any is evaluated.
pub const MAX_CAPTURE_TIMES: Real = 10_000.0;

/// `[target]` as the file says it.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetSection {
    /// Centre at t = 0 (m, inertial).
    pub center_m: [Real; 2],
    /// Attitude at t = 0 (rad, inertial).
    #[serde(default)]
    pub angle_rad: Real,
    /// Velocity of the centre (m/s, inertial, constant).
    #[serde(default)]
    pub velocity_m_s: [Real; 2],
    /// Spin about +z (rad/s, constant).
    #[serde(default)]
    pub spin_rad_s: Real,
    /// Grasp point (m, target body frame).
    pub grasp_point_m: [Real; 2],
    /// The end-effector orientation at capture (rad, body frame): the direction the last link
    /// points when it grasps (into the target).
    pub grasp_direction_rad: Real,
    /// Largest |φ − grasp direction| at capture (rad).
    #[serde(default = "default_approach_tolerance")]
    pub approach_tolerance_rad: Real,
    /// Times the capture may happen at (s, from the start of the motion).
    #[serde(default = "default_window")]
    pub capture_window_s: [Real; 2],
    /// Spacing of the candidate capture times over the window (s).
    #[serde(default = "default_step")]
    pub capture_step_s: Real,
    /// Length of the straight final segment along the grasp point's velocity (m).
    #[serde(default = "default_approach_length")]
    pub approach_length_m: Real,
    /// Largest |v_ee − v_grasp| at capture (m/s).
    #[serde(default = "default_velocity_tolerance")]
    pub velocity_tolerance_m_s: Real,
    /// Obstacles fixed to the target (m, body frame).
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
}

/// Default `approach_tolerance_rad`: ±0.5 rad (about 29°).
pub const APPROACH_TOLERANCE_RAD: Real = 0.5;
/// Default `capture_window_s`.
pub const CAPTURE_WINDOW_S: [Real; 2] = [0.0, 120.0];
/// Default `capture_step_s`.
pub const CAPTURE_STEP_S: Real = 0.5;
/// Default `approach_length_m`.
pub const APPROACH_LENGTH_M: Real = 0.08;
/// Default `velocity_tolerance_m_s` (1 mm/s).
pub const VELOCITY_TOLERANCE_M_S: Real = 1e-3;

fn default_approach_tolerance() -> Real {
    APPROACH_TOLERANCE_RAD
}
fn default_window() -> [Real; 2] {
    CAPTURE_WINDOW_S
}
fn default_step() -> Real {
    CAPTURE_STEP_S
}
fn default_approach_length() -> Real {
    APPROACH_LENGTH_M
}
fn default_velocity_tolerance() -> Real {
    VELOCITY_TOLERANCE_M_S
}

/// The validated target (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// Centre at t = 0 (m, inertial).
    pub center: Point2,
    /// Attitude at t = 0 (rad).
    pub angle: Real,
    /// Centre velocity (m/s, inertial).
    pub velocity: Vector2,
    /// Spin (rad/s).
    pub spin: Real,
    /// Grasp point (m, body frame).
    pub grasp_point: Point2,
    /// Grasp direction (rad, body frame).
    pub grasp_direction: Real,
    /// Approach tolerance (rad).
    pub approach_tolerance: Real,
    /// Capture window `[min, max]` (s).
    pub window: [Real; 2],
    /// Candidate spacing (s).
    pub step: Real,
    /// Final straight segment (m).
    pub approach_length: Real,
    /// Velocity tolerance at capture (m/s).
    pub velocity_tolerance: Real,
    /// Obstacles (body frame).
    pub obstacles: Vec<Obstacle>,
}

/// The target's state at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TargetState {
    /// Centre (m, inertial).
    pub center: Point2,
    /// Attitude (rad).
    pub angle: Real,
    /// Grasp point (m, inertial).
    pub grasp: Point2,
    /// Grasp point velocity (m/s, inertial).
    pub grasp_velocity: Vector2,
    /// Grasp direction (rad, inertial).
    pub grasp_direction: Real,
}

fn rot(a: Real, v: &Vector2) -> Vector2 {
    let (s, c) = a.sin_cos();
    Vector2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

impl TargetSection {
    /// The target, every value checked; errors name `target.<key>`.
    pub fn into_target(self) -> Result<Target> {
        ensure_finite("target.center_m", &self.center_m)?;
        ensure_finite("target.angle_rad", &[self.angle_rad])?;
        ensure_finite("target.velocity_m_s", &self.velocity_m_s)?;
        ensure_finite("target.spin_rad_s", &[self.spin_rad_s])?;
        ensure_finite("target.grasp_point_m", &self.grasp_point_m)?;
        ensure_finite("target.grasp_direction_rad", &[self.grasp_direction_rad])?;
        let t = &self;
        if !(t.approach_tolerance_rad >= 0.0 && t.approach_tolerance_rad <= std::f64::consts::PI)
        {
            return Err(Error::invalid(
                "target.approach_tolerance_rad",
                t.approach_tolerance_rad,
                "an angle in [0, π] rad",
            ));
        }
        let [lo, hi] = t.capture_window_s;
        if !(lo.is_finite() && hi.is_finite() && lo >= 0.0 && lo < hi) {
            return Err(Error::invalid(
                "target.capture_window_s",
                format!("[{lo}, {hi}]"),
                "[min, max] s with 0 <= min < max, finite",
            ));
        }
        if !(t.capture_step_s.is_finite() && t.capture_step_s > 0.0) {
            return Err(Error::invalid(
                "target.capture_step_s",
                t.capture_step_s,
                "a finite step > 0 s",
            ));
        }
        let count = (hi - lo) / t.capture_step_s;
        if !(count <= MAX_CAPTURE_TIMES) {
            return Err(Error::invalid(
                "target.capture_step_s",
                t.capture_step_s,
                format!(
                    "a step giving at most {MAX_CAPTURE_TIMES:.0} candidate times over the \
                     {:.3} s window ({count:.0} asked); raise the step or shorten the window",
                    hi - lo
                ),
            ));
        }
        if !(t.approach_length_m > 0.0 && t.approach_length_m <= 1.0) {
            return Err(Error::invalid(
                "target.approach_length_m",
                t.approach_length_m,
                "a length in (0, 1] m",
            ));
        }
        if !(t.velocity_tolerance_m_s > 0.0 && t.velocity_tolerance_m_s <= 1.0) {
            return Err(Error::invalid(
                "target.velocity_tolerance_m_s",
                t.velocity_tolerance_m_s,
                "a speed in (0, 1] m/s",
            ));
        }
        let pt = |p: [Real; 2]| Point2::new(p[0], p[1]);
        let target = Target {
            center: pt(self.center_m),
            angle: self.angle_rad,
            velocity: Vector2::new(self.velocity_m_s[0], self.velocity_m_s[1]),
            spin: self.spin_rad_s,
            grasp_point: pt(self.grasp_point_m),
            grasp_direction: self.grasp_direction_rad,
            approach_tolerance: self.approach_tolerance_rad,
            window: self.capture_window_s,
            step: self.capture_step_s,
            approach_length: self.approach_length_m,
            velocity_tolerance: self.velocity_tolerance_m_s,
            obstacles: self.obstacles,
        };
        // Compiling checks every obstacle's own ranges, under the file's name.
        ArmObstacles::new(target.obstacles.clone(), Vec::new())
            .map_err(|e| e.map_field(|f| f.replacen("obstacles_inertial", "target.obstacles", 1)))?;
        Ok(target)
    }
}

impl Target {
    /// True when the target neither moves nor turns: the capture is today's fixed-grasp one.
    pub fn is_static(&self) -> bool {
        self.spin == 0.0 && self.velocity == Vector2::zeros()
    }

    /// Centre (m) and attitude (rad) at time `t` (s).
    pub fn pose_at(&self, t: Real) -> (Point2, Real) {
        (self.center + self.velocity * t, self.angle + self.spin * t)
    }

    /// Everything about the target at time `t` (s).
    pub fn state_at(&self, t: Real) -> TargetState {
        let (c, a) = self.pose_at(t);
        let r = rot(a, &self.grasp_point.coords);
        TargetState {
            center: c,
            angle: a,
            grasp: c + r,
            // v = v_c + ω × r (planar: ω ẑ × r = ω (−r_y, r_x)).
            grasp_velocity: self.velocity + self.spin * Vector2::new(-r.y, r.x),
            grasp_direction: a + self.grasp_direction,
        }
    }

    /// The allowed end-effector orientations at capture at time `t` (rad, inertial).
    pub fn approach_at(&self, t: Real) -> [Real; 2] {
        let d = self.state_at(t).grasp_direction;
        [d - self.approach_tolerance, d + self.approach_tolerance]
    }

    /// The target's obstacles placed at time `t` (s), inertial.
    pub fn obstacles_at(&self, t: Real) -> Vec<Obstacle> {
        let (c, a) = self.pose_at(t);
        let place = |p: &Point2| c + rot(a, &p.coords);
        self.obstacles
            .iter()
            .map(|o| match o {
                Obstacle::Circle { center, radius } => Obstacle::Circle {
                    center: place(center),
                    radius: *radius,
                },
                Obstacle::Rect { min, max } => Obstacle::RotatedRect {
                    center: place(&Point2::from((min.coords + max.coords) / 2.0)),
                    half_extents: (max - min) / 2.0,
                    angle: a,
                },
                Obstacle::RotatedRect {
                    center,
                    half_extents,
                    angle,
                } => Obstacle::RotatedRect {
                    center: place(center),
                    half_extents: *half_extents,
                    angle: angle + a,
                },
                Obstacle::Polygon { vertices } => Obstacle::Polygon {
                    vertices: vertices.iter().map(place).collect(),
                },
            })
            .collect()
    }

    /// The obstacles at time `t`, compiled for the arm queries.
    pub fn arm_obstacles_at(&self, t: Real) -> Result<ArmObstacles> {
        ArmObstacles::new(self.obstacles_at(t), Vec::new())
    }

    /// Per obstacle, the largest distance of its points from the target's centre (m): over a
    /// time `dt` no point of it moves farther than `|v| dt + |ω| dt R`.
    pub fn obstacle_radii(&self) -> Vec<Real> {
        self.obstacles
            .iter()
            .map(|o| match o {
                Obstacle::Circle { center, radius } => center.coords.norm() + radius,
                Obstacle::Rect { min, max } => [
                    Vector2::new(min.x, min.y),
                    Vector2::new(min.x, max.y),
                    Vector2::new(max.x, min.y),
                    Vector2::new(max.x, max.y),
                ]
                .iter()
                .map(|v| v.norm())
                .fold(0.0, Real::max),
                Obstacle::RotatedRect {
                    center,
                    half_extents,
                    ..
                } => center.coords.norm() + half_extents.norm(),
                Obstacle::Polygon { vertices } => vertices
                    .iter()
                    .map(|v| v.coords.norm())
                    .fold(0.0, Real::max),
            })
            .collect()
    }

    /// The farthest any point of obstacle `j` moves over `dt` (s) ≥ 0 (m).
    pub fn obstacle_motion_bound(&self, radius: Real, dt: Real) -> Real {
        (self.velocity.norm() + self.spin.abs() * radius) * dt.abs()
    }

    /// The candidate capture times, ascending: `window[0] + k step` up to `window[1]`.
    pub fn capture_times(&self) -> Vec<Real> {
        let [lo, hi] = self.window;
        let n = ((hi - lo) / self.step + 1e-9).floor() as usize;
        (0..=n).map(|k| lo + k as Real * self.step).collect()
    }
}

/// The target's trace at the trajectory's rows (outputs: trajectory.csv, figures).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct TargetTrace {
    /// Rows of `[x, y, θ]`: centre (m, inertial) and attitude (rad).
    pub pose: Vec<Real>,
    /// Rows of `[x, y]`: grasp point (m, inertial).
    pub grasp: Vec<Real>,
    /// Rows of `[vx, vy]`: grasp point velocity (m/s, inertial).
    pub grasp_velocity: Vec<Real>,
}

impl TargetTrace {
    /// The target at times `t` (s).
    pub fn at_times(target: &Target, t: &[Real]) -> TargetTrace {
        let mut out = TargetTrace::default();
        for &ti in t {
            let s = target.state_at(ti);
            out.pose.extend([s.center.x, s.center.y, s.angle]);
            out.grasp.extend([s.grasp.x, s.grasp.y]);
            out.grasp_velocity
                .extend([s.grasp_velocity.x, s.grasp_velocity.y]);
        }
        out
    }
}

/// The grasp point and approach orientations of the problem (at t = 0 for a target), and the
/// rules that tie `[grasp]`, `[target]` and `[time_law]` together.
pub(crate) fn grasp_of(
    point_m: Option<[Real; 2]>,
    approach_rad: Option<[Real; 2]>,
    target: Option<&Target>,
    options: &super::options::CaptureOptions,
) -> Result<(Point2, Option<[Real; 2]>)> {
    use crate::trajectory::time_law::{TimeLawKind, TimeLawTiming};
    let Some(target) = target else {
        let Some(p) = point_m else {
            return Err(Error::invalid(
                "grasp.point_m",
                "absent",
                "a grasp point [x, y] (m, inertial), or a [target] carrying one",
            ));
        };
        return Ok((Point2::new(p[0], p[1]), approach_rad));
    };
    if let Some(p) = point_m {
        return Err(Error::invalid(
            "grasp.point_m",
            format!("[{}, {}]", p[0], p[1]),
            "absent with a [target]: the grasp point is target.grasp_point_m (body frame)",
        ));
    }
    if let Some([lo, hi]) = approach_rad {
        return Err(Error::invalid(
            "grasp.approach_rad",
            format!("[{lo}, {hi}]"),
            "absent with a [target]: the approach is target.grasp_direction_rad ± \
             target.approach_tolerance_rad (body frame)",
        ));
    }
    if !target.is_static() {
        if options.time_law.kind != TimeLawKind::MinJerk {
            return Err(Error::invalid(
                "time_law.kind",
                "trapezoidal",
                "min_jerk with a moving target (the trapezoidal law is at rest at both ends; a \
                 matched-velocity capture ends moving)",
            ));
        }
        if let TimeLawTiming::Duration(d) = options.time_law.timing {
            return Err(Error::invalid(
                "time_law.duration_s",
                d,
                "absent with a moving target: the capture time is chosen in \
                 target.capture_window_s (time_law.max_ee_speed_m_s bounds the speed)",
            ));
        }
    }
    Ok((target.state_at(0.0).grasp, Some(target.approach_at(0.0))))
}
