//! Time laws, free-floating tracking, simulation of the full dynamics, and trajectory metrics.

// Joint-indexed formulas (joint k, body k + 1) read best as index loops; keep them.
#![allow(clippy::needless_range_loop)]

pub mod interpolation;
pub mod metrics;
pub mod plan_simulation;
pub mod simulation;
pub mod time_law;
pub mod torque_profile;
pub mod tracking;
