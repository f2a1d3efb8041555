//! How a planner run ended (OMPL's `PlannerStatus`): outcomes, not errors.

/// The outcome of a planner run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Status {
    /// A path from the start into the goal region was found.
    Exact,
    /// No path reaches the goal region; the path returned ends at the tree node closest to it.
    Approximate,
    /// The termination condition was met with no path at all (the tree never left the start).
    Timeout,
    /// The start is outside the bounds or in collision; no planning was done.
    InvalidStart,
    /// The goal is outside the bounds or in collision; no planning was done.
    InvalidGoal,
}

impl Status {
    /// The name used in JSON, CSV and Python (`"exact"`, `"approximate"`, ...).
    pub fn as_str(&self) -> &'static str {
        match self {
            Status::Exact => "exact",
            Status::Approximate => "approximate",
            Status::Timeout => "timeout",
            Status::InvalidStart => "invalid_start",
            Status::InvalidGoal => "invalid_goal",
        }
    }

    /// True for [`Status::Exact`].
    pub fn is_exact(&self) -> bool {
        matches!(self, Status::Exact)
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}
