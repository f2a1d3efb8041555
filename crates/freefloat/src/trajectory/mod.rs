//! Time laws, splines, the reference motion of a joint path and simulation of the full
//! dynamics. Nothing here knows of capture planning: the arm a reference moves is the
//! [`plan_simulation::ArmPlacement`] its caller implements.

// Joint-indexed formulas (joint k, body k + 1) read best as index loops; keep them.
#![allow(clippy::needless_range_loop)]

pub mod interpolation;
pub mod plan_simulation;
pub mod simulation;
pub mod time_law;
pub mod time_warp;
pub mod torque_profile;
