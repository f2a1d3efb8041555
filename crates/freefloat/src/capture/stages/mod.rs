//! The stages of the capture pipeline, one file each (docs/capture-pipeline.md).

pub(crate) mod corner_rounding;
pub(crate) mod energy_layer;
pub(crate) mod torque_layer;
pub(crate) mod greedy_policy;
