//! The one error type of freefloat. `Err` is for bad input and misuse only: planner outcomes
//! (timeout, no solution) are statuses, not errors. Every variant carries the offending values so
//! that the message names the field, the value and what is allowed.

use crate::math::Real;

/// Everything that can go wrong because of the caller's input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// A parameter outside its allowed range (non-positive step, negative time limit, ...).
    #[error("invalid value for `{field}`: {value}; allowed: {allowed}")]
    InvalidParameter {
        /// The parameter name as the user spells it (options field, TOML key, Python keyword).
        field: String,
        /// The value given, formatted.
        value: String,
        /// What would have been accepted.
        allowed: String,
    },
    /// A NaN or infinite number where a finite one is needed.
    #[error("`{field}` must be finite, got {value} at index {index}")]
    NonFinite {
        /// The field holding the bad number.
        field: String,
        /// Index of the bad entry inside the field (0 for scalars).
        index: usize,
        /// The bad value.
        value: Real,
    },
    /// A vector or matrix of the wrong size.
    #[error("`{field}` has length {got}, expected {expected}")]
    DimensionMismatch {
        /// The field with the wrong size.
        field: String,
        /// The size that was expected.
        expected: usize,
        /// The size that was given.
        got: usize,
    },
    /// A mass that is not strictly positive and finite.
    #[error("`{field}` (mass of `{link}`) must be > 0 kg, got {value}")]
    InvalidMass {
        /// The body whose mass is wrong (`base` or the joint name).
        link: String,
        /// The field as the file spells it (`joints[2].link.mass_kg`).
        field: String,
        /// The mass given, in kg.
        value: Real,
    },
    /// An inertia tensor that is not symmetric positive definite or violates the triangle inequality.
    #[error(
        "`{field}` (inertia of `{link}`) is not a physical inertia tensor: {reason}; got {value}"
    )]
    InvalidInertia {
        /// The body whose inertia is wrong.
        link: String,
        /// The field as the file spells it.
        field: String,
        /// Why it is rejected (asymmetric, not positive definite, triangle inequality).
        reason: String,
        /// The tensor given (row-major, kg m^2), formatted.
        value: String,
    },
    /// A joint kind other than `revolute`, `prismatic` or `fixed`.
    #[error("`{field}` of joint `{joint}` is `{kind}`; allowed: revolute, prismatic, fixed")]
    UnknownJointKind {
        /// The joint name.
        joint: String,
        /// The field as the file spells it.
        field: String,
        /// The kind given.
        kind: String,
    },
    /// A joint (or the end effector) whose parent is neither `base` nor an earlier joint.
    #[error("`{field}` of `{joint}` names parent `{parent}`, which is not `base` nor a joint defined before it")]
    UnknownParent {
        /// The joint (or `ee`) name.
        joint: String,
        /// The field as the file spells it.
        field: String,
        /// The parent given.
        parent: String,
    },
    /// A joint position outside its limits.
    #[error("joint `{joint}` at {value} is outside its limits [{min}, {max}]")]
    JointOutOfLimits {
        /// The joint name.
        joint: String,
        /// The position given (rad or m).
        value: Real,
        /// Lower limit.
        min: Real,
        /// Upper limit.
        max: Real,
    },
    /// A mass matrix that is not positive definite (degenerate model, or a numerical breakdown).
    #[error("`{field}` is not positive definite (pivot {pivot} = {value})")]
    NotPositiveDefinite {
        /// The matrix (`H`, `H_b`).
        field: String,
        /// Index of the failing pivot.
        pivot: usize,
        /// The pivot value.
        value: Real,
    },
    /// A planner name that does not exist.
    #[error("unknown planner `{name}`; known planners: {known}")]
    UnknownPlanner {
        /// The name given.
        name: String,
        /// The known names, comma-separated.
        known: String,
    },
    /// An option key a planner does not have.
    #[error("planner `{planner}` has no option `{key}`; its options: {known}")]
    UnknownOption {
        /// The planner's name.
        planner: String,
        /// The key given.
        key: String,
        /// The planner's option keys, comma-separated.
        known: String,
    },
    /// An option given a value of the wrong type (a string for a number, ...).
    #[error("option `{key}` expects {expected}, got {value}")]
    OptionType {
        /// The option key.
        key: String,
        /// The type expected.
        expected: String,
        /// The value given, formatted.
        value: String,
    },
    /// A planner produced a path that fails the exact check. This is a bug in freefloat: the
    /// path is withheld rather than returned.
    #[error("internal error in planner `{planner}`: {detail}; please report this")]
    PlannerBug {
        /// The planner's name.
        planner: String,
        /// What went wrong.
        detail: String,
    },
}

/// `Result` with freefloat's [`Error`].
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// Shorthand for [`Error::InvalidParameter`].
    pub fn invalid(
        field: impl Into<String>,
        value: impl std::fmt::Display,
        allowed: impl Into<String>,
    ) -> Self {
        Error::InvalidParameter {
            field: field.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }

    /// The same error with the field it names rewritten by `f`, for a caller that knows the
    /// field's full key path (`planner.options.step`, `keep_out[2]`, `q[row 3]`); errors that
    /// name no field are unchanged.
    pub fn map_field(self, f: impl FnOnce(String) -> String) -> Error {
        match self {
            Error::InvalidParameter {
                field,
                value,
                allowed,
            } => Error::InvalidParameter {
                field: f(field),
                value,
                allowed,
            },
            Error::NonFinite {
                field,
                index,
                value,
            } => Error::NonFinite {
                field: f(field),
                index,
                value,
            },
            Error::DimensionMismatch {
                field,
                expected,
                got,
            } => Error::DimensionMismatch {
                field: f(field),
                expected,
                got,
            },
            Error::InvalidMass { link, field, value } => Error::InvalidMass {
                link,
                field: f(field),
                value,
            },
            Error::InvalidInertia {
                link,
                field,
                reason,
                value,
            } => Error::InvalidInertia {
                link,
                field: f(field),
                reason,
                value,
            },
            Error::UnknownJointKind { joint, field, kind } => Error::UnknownJointKind {
                joint,
                field: f(field),
                kind,
            },
            Error::UnknownParent {
                joint,
                field,
                parent,
            } => Error::UnknownParent {
                joint,
                field: f(field),
                parent,
            },
            Error::NotPositiveDefinite {
                field,
                pivot,
                value,
            } => Error::NotPositiveDefinite {
                field: f(field),
                pivot,
                value,
            },
            other => other,
        }
    }
}

/// Checks that every entry of `values` is finite; the error names `field` and the first bad index.
pub fn ensure_finite(field: &str, values: &[Real]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(index) => Err(Error::NonFinite {
            field: field.to_string(),
            index,
            value: values[index],
        }),
    }
}

/// Checks that every entry of `values` has a magnitude of at most `limit`; the error names the
/// field, the index, the value and the bound (`what` says why the bound exists).
pub fn ensure_magnitude(field: &str, values: &[Real], limit: Real, what: &str) -> Result<()> {
    match values.iter().position(|v| v.abs() > limit) {
        None => Ok(()),
        Some(index) => Err(Error::invalid(
            format!("{field}[{index}]"),
            values[index],
            format!("a magnitude of at most {limit:e} ({what})"),
        )),
    }
}

/// Checks that a slice has the expected length.
pub fn ensure_len(field: &str, expected: usize, got: usize) -> Result<()> {
    if expected == got {
        Ok(())
    } else {
        Err(Error::DimensionMismatch {
            field: field.to_string(),
            expected,
            got,
        })
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_names_first_bad_index() {
        let err = ensure_finite("start", &[1.0, Real::NAN, Real::INFINITY]).unwrap_err();
        assert!(matches!(err, Error::NonFinite { index: 1, .. }));
        assert_eq!(
            err.to_string(),
            "`start` must be finite, got NaN at index 1"
        );
    }

    #[test]
    fn length_check() {
        assert!(ensure_len("q", 6, 6).is_ok());
        assert_eq!(
            ensure_len("q", 6, 5).unwrap_err().to_string(),
            "`q` has length 5, expected 6"
        );
    }
}
