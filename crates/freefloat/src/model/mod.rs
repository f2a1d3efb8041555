//! The free-floating robot model (`Robot`, immutable) and its workspace (`Data`), with kinematics, Jacobians and dynamics.
