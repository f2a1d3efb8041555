//! The parameters of a world family: a fixed table per family (key, default, range, count or
//! length), parsed from named values with errors that name the key, the value and the range.

use super::Family;
use crate::error::{Error, Result};
use crate::math::Real;
use crate::planning::OptionValue;

/// One parameter of a family.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamSpec {
    /// Key.
    pub key: &'static str,
    /// Default value.
    pub default: Real,
    /// Smallest allowed value.
    pub min: Real,
    /// Largest allowed value (bounds every count before anything is allocated).
    pub max: Real,
    /// A whole number (a count) rather than a length (m).
    pub count: bool,
    /// What it sets, with its unit.
    pub doc: &'static str,
}

/// The values of a family's parameters, in the family's order.
#[derive(Debug, Clone, PartialEq)]
pub struct FamilyParams {
    specs: &'static [ParamSpec],
    values: Vec<Real>,
}

impl FamilyParams {
    /// Defaults overridden by `given`.
    pub fn parse(family: Family, given: &[(String, OptionValue)]) -> Result<Self> {
        let specs = family.params();
        let mut values: Vec<Real> = specs.iter().map(|s| s.default).collect();
        for (key, value) in given {
            let Some(i) = specs.iter().position(|s| s.key == key) else {
                let known: Vec<&str> = specs.iter().map(|s| s.key).collect();
                return Err(Error::invalid(
                    format!("{}.{key}", family.name()),
                    value.to_string(),
                    format!("a parameter of {}: {}", family.name(), known.join(", ")),
                ));
            };
            let s = specs[i];
            values[i] = if s.count {
                value.as_count(key, s.min as usize, s.max as usize)? as Real
            } else {
                value.as_number(key, s.min, s.max, false)?
            };
        }
        Ok(FamilyParams { specs, values })
    }

    /// The value of `key` (a key of the family's table).
    pub fn get(&self, key: &str) -> Real {
        let i = self
            .specs
            .iter()
            .position(|s| s.key == key)
            .unwrap_or_else(|| panic!("generator asked for unknown parameter {key}"));
        self.values[i]
    }

    /// A count parameter.
    pub fn count(&self, key: &str) -> usize {
        self.get(key) as usize
    }

    /// `(key, value)` pairs in the family's order.
    pub fn pairs(&self) -> impl Iterator<Item = (&'static str, Real)> + '_ {
        self.specs
            .iter()
            .map(|s| s.key)
            .zip(self.values.iter().copied())
    }
}
