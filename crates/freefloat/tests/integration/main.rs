//! Every integration test of the crate in one test binary: one compile and one link of the
//! generic code (nalgebra, parry) instead of one per file, which keeps `make test`'s first build
//! inside CI's budget. Each file is a module (`cargo test --release -p freefloat --test
//! integration capture_pipeline::` runs one); `common` and `capture_support` are shared fixtures.
#![allow(clippy::unwrap_used)]

mod capture_support;
mod common;

mod capture_branch_excursion;
mod capture_clearance_decisions;
mod capture_collision;
mod capture_kinematics;
mod capture_layering;
mod capture_momentum_maps;
mod capture_multilayer;
mod capture_pipeline;
mod capture_self_collision;
mod capture_tumbling;
mod geometry_queries;
mod model_consistency;
mod model_input;
mod model_physics;
mod planning_custom_checker;
mod planning_degenerate_input;
mod planning_improved_rrt_star;
mod planning_planners;
mod planning_shortest_path;
mod planning_weighted_sampling;
mod worlds_generators;
