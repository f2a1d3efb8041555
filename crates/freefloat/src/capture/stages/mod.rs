//! The stages of the capture pipeline, one file each (docs/capture-pipeline.md): each returns
//! its output or a stop ([`super::Outcome`]); `attempt.rs` runs them in order.

pub(crate) mod start_checks;
pub(crate) mod tree_growth;
pub(crate) mod tracking;
pub(crate) mod time_law;
pub(crate) mod corner_rounding;
pub(crate) mod energy_layer;
pub(crate) mod torque_layer;
pub(crate) mod greedy_policy;
pub(crate) mod greedy_timing;
pub(crate) mod one_branch_skipped;
pub(crate) mod final_check;
pub(crate) mod simulation;
