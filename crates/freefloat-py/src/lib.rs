//! Python bindings of freefloat: conversions and error mapping only, no algorithms.
//! The Python package `freefloat` wraps this module (`freefloat._core`).

use pyo3::prelude::*;

mod capture;
mod capture_stages;
mod error;
mod model;
mod planning;
mod worlds;

/// The native module `freefloat._core`.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    model::register(m)?;
    planning::register(m)?;
    capture::register(m)?;
    capture_stages::register(m)?;
    worlds::register(m)?;
    Ok(())
}
