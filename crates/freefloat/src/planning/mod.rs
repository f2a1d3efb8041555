//! The planner interface, problems, validity checkers, termination, statuses and statistics, and the planners.
