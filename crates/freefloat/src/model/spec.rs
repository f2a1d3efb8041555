//! The serializable description of a robot (what a robot TOML file holds), before validation.
//!
//! Field names carry their units (`mass_kg`, `xyz_m`) and are the same in the TOML file, the
//! Python dict and this struct. [`crate::model::Robot::from_spec`] validates a spec and builds
//! the immutable model; every error names the field path as the file spells it.

use crate::math::Real;
use serde::{Deserialize, Serialize};

/// A whole robot: a free-floating base and a tree of joints, given explicitly or by DH rows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSpec {
    /// Robot name (informative).
    #[serde(default)]
    pub name: String,
    /// `planar` (base x, y, θ; motion in the inertial x–y plane) or `spatial` (6-DOF base).
    pub kind: String,
    /// The base rigid body.
    pub base: BaseSpec,
    /// Joints given explicitly, parents before children.
    #[serde(default)]
    pub joints: Vec<JointSpec>,
    /// Joints given as a serial chain of standard DH rows (alternative to `joints`).
    #[serde(default)]
    pub dh: Option<DhSpec>,
    /// The end-effector frame; optional with `dh` (default: the distal frame of the last row).
    #[serde(default)]
    pub ee: Option<EeSpec>,
}

/// The base body. Its frame has its origin at the base centre of mass.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaseSpec {
    /// Mass, kg.
    pub mass_kg: Real,
    /// Inertia tensor about the base centre of mass, in base-frame axes, kg m².
    pub inertia_kg_m2: [[Real; 3]; 3],
    /// Collision shape, centred on the base frame.
    #[serde(default)]
    pub shape: Option<ShapeSpec>,
}

/// A collision shape in the frame of the body that carries it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShapeSpec {
    /// `box` or `capsule`.
    pub kind: String,
    /// Box: full edge lengths along the body x, y, z axes, m.
    #[serde(default)]
    pub size_m: Option<[Real; 3]>,
    /// Capsule: radius, m.
    #[serde(default)]
    pub radius_m: Option<Real>,
    /// Capsule: length of the segment between the two sphere centres, m (along body x).
    #[serde(default)]
    pub length_m: Option<Real>,
    /// Offset of the shape centre in the body frame, m.
    #[serde(default)]
    pub xyz_m: [Real; 3],
}

/// Mass properties and shape of the link a joint moves.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkSpec {
    /// Mass, kg.
    pub mass_kg: Real,
    /// Centre of mass in the link frame (the joint frame moved by the joint), m.
    pub com_m: [Real; 3],
    /// Inertia tensor about the link centre of mass, in link-frame axes, kg m².
    pub inertia_kg_m2: [[Real; 3]; 3],
    /// Collision shape in the link frame.
    #[serde(default)]
    pub shape: Option<ShapeSpec>,
}

/// One joint given explicitly.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    /// Unique name.
    pub name: String,
    /// `base` or the name of an earlier joint (whose link carries this joint).
    pub parent: String,
    /// `revolute`, `prismatic` or `fixed`.
    pub kind: String,
    /// Joint frame origin in the parent link frame at q = 0, m.
    #[serde(default)]
    pub xyz_m: [Real; 3],
    /// Joint frame orientation in the parent frame, roll-pitch-yaw (R = Rz(y) Ry(p) Rx(r)), rad.
    #[serde(default)]
    pub rpy_rad: [Real; 3],
    /// Joint axis in the joint frame (normalized on load); ignored for fixed joints.
    #[serde(default = "default_axis")]
    pub axis: [Real; 3],
    /// Position limits [min, max], rad or m.
    #[serde(default = "default_position_limits")]
    pub position_limits: [Real; 2],
    /// Velocity limit (symmetric), rad/s or m/s.
    #[serde(default = "default_infinite")]
    pub velocity_limit: Real,
    /// Torque (or force) limit (symmetric), N m or N.
    #[serde(default = "default_infinite")]
    pub torque_limit: Real,
    /// The link this joint moves.
    pub link: LinkSpec,
}

/// A serial chain given by standard Denavit–Hartenberg rows (Craig's *distal* convention:
/// `T_i = Rz(θ_i + q_i) Tz(d_i) Tx(a_i) Rx(α_i)`), mounted on the base.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DhSpec {
    /// Frame 0 (the axis of joint 1 is its z axis) in the base frame, m.
    #[serde(default)]
    pub mount_xyz_m: [Real; 3],
    /// Orientation of frame 0 in the base frame, roll-pitch-yaw, rad.
    #[serde(default)]
    pub mount_rpy_rad: [Real; 3],
    /// The rows, joint 1 first.
    pub rows: Vec<DhRowSpec>,
}

/// One DH row: a revolute joint about z_{i-1} and the link up to frame i.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DhRowSpec {
    /// Joint name (default `j1`, `j2`, ...).
    #[serde(default)]
    pub name: Option<String>,
    /// Link length a_i along x_i, m.
    pub a_m: Real,
    /// Link twist α_i about x_i, rad.
    #[serde(default)]
    pub alpha_rad: Real,
    /// Link offset d_i along z_{i-1}, m.
    #[serde(default)]
    pub d_m: Real,
    /// Joint angle offset θ_i (the joint reads q_i = θ − θ_i), rad.
    #[serde(default)]
    pub theta_rad: Real,
    /// Position limits [min, max], rad.
    #[serde(default = "default_position_limits")]
    pub position_limits: [Real; 2],
    /// Velocity limit, rad/s.
    #[serde(default = "default_infinite")]
    pub velocity_limit: Real,
    /// Torque limit, N m.
    #[serde(default = "default_infinite")]
    pub torque_limit: Real,
    /// Link mass properties; the link frame is the joint frame rotated by θ_i + q_i about z
    /// (x along the link when α_i = 0 and d_i = 0).
    pub link: LinkSpec,
}

/// The end-effector frame, fixed on a link.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EeSpec {
    /// The joint whose link carries the end effector (or `base`).
    pub parent: String,
    /// Origin in the parent link frame, m.
    #[serde(default)]
    pub xyz_m: [Real; 3],
    /// Orientation in the parent link frame, roll-pitch-yaw, rad.
    #[serde(default)]
    pub rpy_rad: [Real; 3],
}

fn default_axis() -> [Real; 3] {
    [0.0, 0.0, 1.0]
}

fn default_position_limits() -> [Real; 2] {
    [Real::NEG_INFINITY, Real::INFINITY]
}

fn default_infinite() -> Real {
    Real::INFINITY
}
