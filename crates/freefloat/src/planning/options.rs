//! Planner options set by name (from TOML files, Python keywords and CLI flags), with errors
//! that name the key, the value and what is allowed.

use crate::error::{Error, Result};
use crate::math::Real;

/// A value for a named option (in files: a bool, a number or a string).
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
#[serde(untagged)]
pub enum OptionValue {
    /// A flag.
    Bool(bool),
    /// A number (integers included).
    Number(Real),
    /// A name (e.g. `neighborhood = "radius"`).
    Text(String),
}

impl std::fmt::Display for OptionValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OptionValue::Bool(b) => write!(f, "{b}"),
            OptionValue::Number(x) => write!(f, "{x}"),
            OptionValue::Text(s) => write!(f, "{s:?}"),
        }
    }
}

impl OptionValue {
    /// The value as a flag.
    pub fn as_bool(&self, key: &str) -> Result<bool> {
        match self {
            OptionValue::Bool(b) => Ok(*b),
            other => Err(Error::OptionType {
                key: key.into(),
                expected: "true or false".into(),
                value: other.to_string(),
            }),
        }
    }

    /// The value as a finite number in `[lo, hi]` (`lo_open` excludes `lo`).
    pub fn as_number(&self, key: &str, lo: Real, hi: Real, lo_open: bool) -> Result<Real> {
        let x = match self {
            OptionValue::Number(x) => *x,
            other => {
                return Err(Error::OptionType {
                    key: key.into(),
                    expected: "a number".into(),
                    value: other.to_string(),
                })
            }
        };
        let above = if lo_open { x > lo } else { x >= lo };
        if !(x.is_finite() && above && x <= hi) {
            let lo_s = if lo_open {
                format!("> {lo}")
            } else {
                format!("≥ {lo}")
            };
            let allowed = if hi.is_finite() {
                format!("a finite number {lo_s} and ≤ {hi}")
            } else {
                format!("a finite number {lo_s}")
            };
            return Err(Error::invalid(key, x, allowed));
        }
        Ok(x)
    }

    /// The value as a whole number in `[lo, hi]`.
    pub fn as_count(&self, key: &str, lo: usize, hi: usize) -> Result<usize> {
        let x = match self {
            OptionValue::Number(x) => *x,
            other => {
                return Err(Error::OptionType {
                    key: key.into(),
                    expected: "an integer".into(),
                    value: other.to_string(),
                })
            }
        };
        if !(x.is_finite() && x.fract() == 0.0 && x >= lo as Real && x <= hi as Real) {
            return Err(Error::invalid(
                key,
                x,
                format!("an integer ≥ {lo} and ≤ {hi}"),
            ));
        }
        Ok(x as usize)
    }

    /// The value as one of `choices`.
    pub fn as_choice(&self, key: &str, choices: &[&'static str]) -> Result<&'static str> {
        let name = match self {
            OptionValue::Text(s) => s.as_str(),
            other => {
                return Err(Error::OptionType {
                    key: key.into(),
                    expected: format!("one of {}", choices.join(", ")),
                    value: other.to_string(),
                })
            }
        };
        choices.iter().copied().find(|c| *c == name).ok_or_else(|| {
            Error::invalid(
                key,
                format!("{name:?}"),
                format!("one of {}", choices.join(", ")),
            )
        })
    }
}

/// The error for an unknown key.
pub(crate) fn unknown(planner: &str, key: &str, known: &[&str]) -> Error {
    Error::UnknownOption {
        planner: planner.into(),
        key: key.into(),
        known: known.join(", "),
    }
}
