//! The multi-layer optimizer of the paper (§4.1): obstacle clearance, kinematic, energy and torque layers.
