//! Maps every variant of `freefloat::Error` to a Python exception class of `freefloat.errors`.
//! The classes are defined in Python so that bad-argument errors can subclass both
//! `freefloat.FreefloatError` and `ValueError`; this file only picks the class by name.

use freefloat::Error;
use pyo3::prelude::*;
use pyo3::types::PyType;

/// The name of the `freefloat.errors` class raised for `err`.
fn class_name(err: &Error) -> &'static str {
    match err {
        Error::InvalidParameter { .. } => "InvalidParameterError",
        Error::NonFinite { .. } => "NonFiniteError",
        Error::DimensionMismatch { .. } => "DimensionMismatchError",
        Error::InvalidMass { .. } => "InvalidMassError",
        Error::InvalidInertia { .. } => "InvalidInertiaError",
        Error::UnknownJointKind { .. } => "UnknownJointKindError",
        Error::UnknownParent { .. } => "UnknownParentError",
        Error::JointOutOfLimits { .. } => "JointOutOfLimitsError",
        Error::NotPositiveDefinite { .. } => "NotPositiveDefiniteError",
        Error::UnknownPlanner { .. } => "UnknownPlannerError",
        Error::UnknownOption { .. } => "UnknownOptionError",
        Error::OptionType { .. } => "OptionTypeError",
        Error::PlannerBug { .. } => "PlannerBugError",
    }
}

/// Converts a core error into the matching Python exception (message = the core's message).
/// An `InvalidParameter` also carries `field`, `value` and `allowed` as attributes, so the
/// Python package can name the file and key path without parsing the message.
pub fn to_py(err: Error) -> PyErr {
    let message = err.to_string();
    Python::with_gil(|py| {
        let class = py
            .import("freefloat.errors")
            .and_then(|module| module.getattr(class_name(&err)))
            .and_then(|class| Ok(class.downcast_into::<PyType>()?));
        let class = match class {
            Ok(class) => class,
            // The Python package is missing or broken: report that rather than hide the error.
            Err(lookup_error) => return lookup_error,
        };
        let made = PyErr::from_type(class, message);
        if let Error::InvalidParameter {
            field,
            value,
            allowed,
        } = &err
        {
            let exc = made.value(py);
            let set = [("field", field), ("value", value), ("allowed", allowed)]
                .into_iter()
                .try_for_each(|(k, v)| exc.setattr(k, v));
            if let Err(e) = set {
                return e;
            }
        }
        made
    })
}
