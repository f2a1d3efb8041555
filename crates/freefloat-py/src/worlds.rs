//! Bindings of the seeded world generators: conversions only, the generators are in the core.

use crate::error::to_py;
use crate::planning::option_value;
use freefloat::worlds::{self, Family};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// `generate_world(family, seed, params)`: the generated problem as scenario-file text (TOML).
#[pyfunction]
fn generate_world_toml(family: &str, seed: u64, params: &Bound<'_, PyDict>) -> PyResult<String> {
    let family = Family::from_name(family).map_err(to_py)?;
    let mut given = Vec::with_capacity(params.len());
    for (k, v) in params.iter() {
        let key: String = k.extract()?;
        let value = option_value(&key, &v)?;
        given.push((key, value));
    }
    let g = worlds::generate(family, seed, &given).map_err(to_py)?;
    Ok(g.to_toml())
}

/// The family names.
#[pyfunction]
fn world_families() -> Vec<&'static str> {
    worlds::family_names()
}

/// `(key, default, min, max, is_count, doc)` for each parameter of `family`.
#[pyfunction]
#[allow(clippy::type_complexity)]
fn world_family_params(
    family: &str,
) -> PyResult<Vec<(&'static str, f64, f64, f64, bool, &'static str)>> {
    let family = Family::from_name(family).map_err(to_py)?;
    Ok(family
        .params()
        .iter()
        .map(|s| (s.key, s.default, s.min, s.max, s.count, s.doc))
        .collect())
}

/// Registers the generator bindings on the native module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(generate_world_toml, m)?)?;
    m.add_function(wrap_pyfunction!(world_families, m)?)?;
    m.add_function(wrap_pyfunction!(world_family_params, m)?)?;
    Ok(())
}
