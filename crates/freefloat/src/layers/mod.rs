//! The multi-layer optimizer of the paper (§4.1) for capture planning: obstacle clearance
//! (eq. 12), exact whole-arm collision distances, the kinematic layer (analytic inverse
//! kinematics over end-effector orientations, flexibility, manipulability) and the whole-arm
//! state-validity checker that lets the improved RRT* grow the end-effector path unchanged;
//! free-floating tracking of the path ([`tracking`]) and the exact whole-arm check of a
//! trajectory ([`trajectory_check`]); the dynamic layers: energy (eqs. 13–14, [`energy`], [`energy_layer`]) and torque (eqs. 15–16,
//! [`torque`], with the greedy and DP selections in [`torque_select`]).
//!
//! The arm is any planar serial arm of 2 to [`MAX_JOINTS`] revolute joints ([`PlanarArm`]);
//! per-joint values are [`Joints`] sized by it.
//!
//! Frames: everything is in the inertial frame (m, rad) unless a doc comment says "base frame".

// Joint-indexed formulas (joint k, body k + 1) read best as index loops; keep them.
#![allow(clippy::needless_range_loop)]

pub mod arm_checker;
pub mod arm_collision;
pub mod branch_excursion;
pub mod clearance;
pub mod elbow_chart;
pub mod energy;
pub mod energy_layer;
pub mod excursion_waypoints;
pub mod greedy_timing;
pub mod joint_vec;
pub mod kinematic;
mod momentum_passes;
pub mod numerical_ik;
pub mod path_energy;
pub mod planar_arm;
pub mod planar_momentum;
pub mod torque;
pub mod torque_select;
pub mod tracking;
pub mod tree_energy;
pub mod trajectory_check;

pub use arm_checker::{ArmChecker, PruneReason};
pub use arm_collision::{ArmObstacles, BodyDistance};
pub use clearance::ClearanceOptions;
pub use joint_vec::{ArmVec, Joints, MAX_JOINTS};
pub use kinematic::{Candidate, KinematicLayer, KinematicOptions};
pub use planar_arm::{ArmPose, PlanarArm};
