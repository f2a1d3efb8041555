//! What a stage of the capture pipeline ends with: its output, or a stop with the capture status
//! and the reason (an outcome of planning, not an error: errors are bad input or bugs).

use super::result::CaptureStatus;

/// A stage's output, or why the attempt stops there.
#[derive(Debug)]
pub enum Outcome<T> {
    /// The stage produced its output; the next stage may run.
    Done(T),
    /// The attempt ends here.
    Stop(Stop),
}

/// An attempt that ends before a plan: the status it gives the capture, why, and whether another
/// attempt (the next seed, and for `in_collision` a doubled margin) may do better.
#[derive(Debug, Clone, PartialEq)]
pub struct Stop {
    /// The capture status this stop maps to.
    pub status: CaptureStatus,
    /// Why, in words (the plan's message).
    pub message: String,
    /// Another attempt may succeed (the retry policy of [`super::plan_capture`] decides).
    pub retry: bool,
}

impl Stop {
    /// A stop that ends the capture.
    pub fn last(status: CaptureStatus, message: String) -> Self {
        Stop {
            status,
            message,
            retry: false,
        }
    }

    /// A stop after which another attempt may succeed.
    pub fn retry(status: CaptureStatus, message: String) -> Self {
        Stop {
            status,
            message,
            retry: true,
        }
    }
}

impl<T> Outcome<T> {
    /// A stop that ends the capture.
    pub fn stop(status: CaptureStatus, message: String) -> Self {
        Outcome::Stop(Stop::last(status, message))
    }
}
