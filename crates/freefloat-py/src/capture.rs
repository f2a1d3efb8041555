//! Bindings of capture planning (docs/capture-pipeline.md, "Binding contract"): the capture file
//! as JSON goes to the core's serde reader, results come back through serde (`pythonize`) as
//! plain dicts and lists, which the Python package turns into named numpy fields.
//! Conversions only; the GIL is released while the core works; no panic crosses into Python.

use crate::error::to_py;
use crate::planning::no_panic;
use freefloat::capture;
use freefloat::layers::trajectory_check::Collision;
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

fn arr<'py>(py: Python<'py>, flat: Vec<f64>, shape: &[usize]) -> PyResult<Bound<'py, PyAny>> {
    Ok(PyArray1::from_vec(py, flat)
        .reshape(shape.to_vec())?
        .into_any())
}

/// Any serde-serializable result as Python dicts, lists, floats and strings.
pub(crate) fn to_python<'py, T: serde::Serialize>(
    py: Python<'py>,
    value: &T,
) -> PyResult<Bound<'py, PyAny>> {
    pythonize::pythonize(py, value).map_err(|e| {
        pyo3::exceptions::PyRuntimeError::new_err(format!("freefloat: result conversion: {e}"))
    })
}

fn collisions<'py>(py: Python<'py>, list: &[Collision]) -> PyResult<Bound<'py, PyList>> {
    Ok(to_python(py, &list)?.downcast_into::<PyList>()?)
}

/// Every optional key of the capture file at its default, as JSON (docs are tested against it).
#[pyfunction]
fn capture_defaults() -> String {
    capture::default_spec().to_string()
}

/// `plan_capture(capture_json) -> dict`: the serialized `CapturePlan` (docs/capture-pipeline.md).
#[pyfunction]
fn plan_capture<'py>(py: Python<'py>, spec_json: &str) -> PyResult<Bound<'py, PyAny>> {
    let text = spec_json.to_string();
    let plan = py
        .allow_threads(|| {
            no_panic("plan_capture", || {
                let (problem, options) = capture::read_capture(&text)?;
                capture::plan_capture(&problem, &options)
            })
        })
        .map_err(to_py)?;
    to_python(py, &plan)
}

/// `validate_capture(capture_json)`: reads and validates the capture file (every range check
/// of the problem and the options); raises on the first bad value, naming its key path.
#[pyfunction]
fn validate_capture(py: Python<'_>, spec_json: &str) -> PyResult<()> {
    let text = spec_json.to_string();
    py.allow_threads(|| {
        no_panic("validate_capture", || {
            capture::read_capture(&text).map(|_| ())
        })
    })
    .map_err(to_py)
}

/// `kinematic_maps(spec_json, xs, ys) -> dict` at the start base pose.
#[pyfunction]
fn kinematic_maps<'py>(
    py: Python<'py>,
    spec_json: &str,
    xs: PyReadonlyArray1<'py, f64>,
    ys: PyReadonlyArray1<'py, f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let text = spec_json.to_string();
    let xs = xs.as_slice()?.to_vec();
    let ys = ys.as_slice()?.to_vec();
    let (nx, ny) = (xs.len(), ys.len());
    let maps = py
        .allow_threads(|| {
            no_panic("kinematic_maps", || {
                let (problem, options) = capture::read_capture(&text)?;
                capture::kinematic_maps(&problem, &options, &xs, &ys)
            })
        })
        .map_err(to_py)?;
    let no = maps.orientations_rad.len();
    let d = PyDict::new(py);
    d.set_item("flexibility", arr(py, maps.flexibility, &[ny, nx])?)?;
    d.set_item(
        "manipulability",
        arr(py, maps.manipulability, &[ny, nx, no])?,
    )?;
    d.set_item(
        "orientations_rad",
        PyArray1::from_vec(py, maps.orientations_rad),
    )?;
    Ok(d)
}

/// `energy_map(spec_json, xs, ys, direction_rad) -> dict` at the start base pose (Fig. 16).
#[pyfunction]
fn energy_map<'py>(
    py: Python<'py>,
    spec_json: &str,
    xs: PyReadonlyArray1<'py, f64>,
    ys: PyReadonlyArray1<'py, f64>,
    direction_rad: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let text = spec_json.to_string();
    let xs = xs.as_slice()?.to_vec();
    let ys = ys.as_slice()?.to_vec();
    let (nx, ny) = (xs.len(), ys.len());
    let map = py
        .allow_threads(|| {
            no_panic("energy_map", || {
                let (problem, options) = capture::read_capture(&text)?;
                capture::energy_map(&problem, &options, &xs, &ys, direction_rad)
            })
        })
        .map_err(to_py)?;
    let d = PyDict::new(py);
    d.set_item("energy", arr(py, map.energy, &[ny, nx])?)?;
    d.set_item("orientation_rad", arr(py, map.orientation_rad, &[ny, nx])?)?;
    Ok(d)
}

/// `check_trajectory(spec_json, q (N, nq)) -> dict`: exact whole-arm check.
#[pyfunction]
fn check_trajectory<'py>(
    py: Python<'py>,
    spec_json: &str,
    q: PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let text = spec_json.to_string();
    let view = q.as_array();
    let (n, cols) = (view.nrows(), view.ncols());
    let flat: Vec<f64> = view.iter().copied().collect();
    let check = py
        .allow_threads(|| {
            no_panic("check_trajectory", || {
                let (problem, options) = capture::read_capture(&text)?;
                let nq = problem.robot.nq();
                if cols != nq {
                    return Err(freefloat::Error::DimensionMismatch {
                        field: "q (columns)".into(),
                        expected: nq,
                        got: cols,
                    });
                }
                capture::check_trajectory(&problem, &options, &flat)
            })
        })
        .map_err(to_py)?;
    let nb = check.body_names.len();
    let d = PyDict::new(py);
    d.set_item("min_clearance", PyArray1::from_vec(py, check.min_clearance))?;
    d.set_item("body_clearance", arr(py, check.body_clearance, &[n, nb])?)?;
    d.set_item("body_names", check.body_names)?;
    d.set_item("collisions", collisions(py, &check.collisions)?)?;
    d.set_item("joint_limits_ok", check.joint_limits_ok)?;
    Ok(d)
}

/// `goal_reachability(spec_json, point, threshold_m) -> dict`: grid orientations with a clear,
/// non-singular configuration at the start attitude, at the predicted attitude and at any
/// attitude (capture/reachability.rs).
#[pyfunction]
fn goal_reachability<'py>(
    py: Python<'py>,
    spec_json: &str,
    point: (f64, f64),
    threshold_m: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let text = spec_json.to_string();
    let reach = py
        .allow_threads(|| {
            no_panic("goal_reachability", || {
                let (problem, options) = capture::read_capture(&text)?;
                let p = freefloat::math::Point2::new(point.0, point.1);
                capture::goal_reachability(&problem, &options, p, threshold_m)
            })
        })
        .map_err(to_py)?;
    let d = PyDict::new(py);
    d.set_item("orientation_samples", reach.orientation_samples)?;
    d.set_item("at_start", reach.at_start)?;
    d.set_item("at_predicted", reach.at_predicted)?;
    d.set_item("at_any", reach.at_any)?;
    d.set_item("at_predicted_start_branch", reach.at_predicted_start_branch)?;
    d.set_item("ee_clearance_m", reach.ee_clearance_m)?;
    d.set_item("in_annulus", reach.in_annulus)?;
    d.set_item("example_predicted", reach.example_predicted)?;
    d.set_item("example_any", reach.example_any)?;
    Ok(d)
}

/// Registers the capture bindings on the native module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(plan_capture, m)?)?;
    m.add_function(wrap_pyfunction!(capture_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(validate_capture, m)?)?;
    m.add_function(wrap_pyfunction!(kinematic_maps, m)?)?;
    m.add_function(wrap_pyfunction!(energy_map, m)?)?;
    m.add_function(wrap_pyfunction!(check_trajectory, m)?)?;
    m.add_function(wrap_pyfunction!(goal_reachability, m)?)?;
    Ok(())
}
