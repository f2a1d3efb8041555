//! Bindings of the 2D worlds, the planners and the exact shortest path. Conversions only: the
//! algorithms are in the core crate. Planning releases the GIL.

use crate::error::to_py;
use freefloat::geometry::{Bounds, Obstacle, World};
use freefloat::math::Point2;
use freefloat::planning::{
    self, OptionValue, PlannerConfig, Problem, Solution, Termination, TreeSnapshot,
};
use freefloat::Error;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyString};

fn point(field: &str, xy: (f64, f64)) -> PyResult<Point2> {
    freefloat::error::ensure_finite(field, &[xy.0, xy.1]).map_err(to_py)?;
    Ok(Point2::new(xy.0, xy.1))
}

/// The obstacles of a world, read by the core's serde format of the scenario files' obstacle
/// tables (`kind` = circle, rect, rotated_rect, polygon; docs/scenario-format.md), as the capture
/// file is: an error names the key path (`obstacles[1].radius`), the value and what is allowed.
fn read_obstacles(list: &Bound<'_, PyAny>) -> PyResult<Vec<Obstacle>> {
    let mut de = pythonize::Depythonizer::from_object(list);
    serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        to_py(Error::invalid(
            if path == "." {
                "obstacles".to_string()
            } else {
                format!("obstacles{path}")
            },
            e.inner().to_string(),
            "a list of obstacle tables: kind = circle (center, radius), rect (min, max), \
             rotated_rect (center, half_extents, angle_rad) or polygon (vertices); see \
             docs/scenario-format.md",
        ))
    })
}

/// A 2D world: closed bounds and closed obstacles (m, world frame).
#[pyclass(name = "World", module = "freefloat._core", frozen)]
pub struct PyWorld {
    inner: World,
}

#[pymethods]
impl PyWorld {
    /// `World(bounds_min, bounds_max, obstacles)`; obstacles are dicts with a `kind` key
    /// (`circle`, `rect`, `rotated_rect`, `polygon`) and the fields of docs/scenario-format.md.
    #[new]
    fn new(
        bounds_min: (f64, f64),
        bounds_max: (f64, f64),
        obstacles: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let bounds = Bounds::new(
            point("bounds.min", bounds_min)?,
            point("bounds.max", bounds_max)?,
        )
        .map_err(to_py)?;
        let obs = read_obstacles(obstacles)?;
        Ok(PyWorld {
            inner: World::new(bounds, obs).map_err(to_py)?,
        })
    }

    /// True when the point is in the bounds and touches no obstacle. NaN/inf raise
    /// `NonFiniteError` (as in every query below): a non-finite point has no answer.
    fn is_point_valid(&self, x: f64, y: f64) -> PyResult<bool> {
        Ok(self.inner.is_point_valid(&point("point", (x, y))?))
    }

    /// True when the whole closed segment is in the bounds and touches no obstacle (exact).
    fn is_segment_valid(&self, a: (f64, f64), b: (f64, f64)) -> PyResult<bool> {
        Ok(self
            .inner
            .is_segment_valid(&point("a", a)?, &point("b", b)?))
    }

    /// Signed distance to the nearest obstacle (m), negative inside, inf without obstacles.
    fn clearance(&self, x: f64, y: f64) -> PyResult<f64> {
        Ok(self.inner.clearance(&point("point", (x, y))?))
    }

    /// Distance from a segment to the nearest obstacle (m), 0 when touching.
    fn segment_clearance(&self, a: (f64, f64), b: (f64, f64)) -> PyResult<f64> {
        Ok(self
            .inner
            .segment_clearance(&point("a", a)?, &point("b", b)?))
    }

    /// Why a point is invalid, or None.
    fn invalid_reason(&self, x: f64, y: f64) -> PyResult<Option<String>> {
        Ok(planning::StateValidityChecker::invalid_reason(
            &self.inner,
            &point("point", (x, y))?,
        ))
    }
}

pub(crate) fn option_value(key: &str, v: &Bound<'_, PyAny>) -> PyResult<OptionValue> {
    if v.is_instance_of::<PyBool>() {
        Ok(OptionValue::Bool(v.extract()?))
    } else if v.is_instance_of::<PyInt>() || v.is_instance_of::<PyFloat>() {
        Ok(OptionValue::Number(v.extract()?))
    } else if v.is_instance_of::<PyString>() {
        Ok(OptionValue::Text(v.extract()?))
    } else {
        Err(to_py(Error::OptionType {
            key: key.into(),
            expected: "a bool, number or string".into(),
            value: v.to_string(),
        }))
    }
}

fn points<'py>(py: Python<'py>, pts: &[Point2]) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<f64> = pts.iter().flat_map(|p| [p.x, p.y]).collect();
    Ok(PyArray1::from_vec(py, flat)
        .reshape([pts.len(), 2])?
        .into_any())
}

/// The planner's graph, kept on the Rust side until Python asks for it: converting a large tree
/// into arrays on every call cost more than a fast plan itself (issue 16).
#[pyclass(name = "PlanTree", module = "freefloat._core", frozen)]
pub struct PyPlanTree {
    inner: TreeSnapshot,
}

#[pymethods]
impl PyPlanTree {
    /// Number of states.
    fn __len__(&self) -> usize {
        self.inner.points.len()
    }

    /// `{"points": (n, 2), "parents": (n,) int64 (-1 for roots), "tree_ids": (n,) uint8,
    /// "costs": (n,)}` as new arrays.
    fn arrays<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let t = &self.inner;
        let tree = PyDict::new(py);
        tree.set_item("points", points(py, &t.points)?)?;
        let parents: Vec<i64> = t
            .parents
            .iter()
            .map(|p| p.map_or(-1, |q| q as i64))
            .collect();
        tree.set_item("parents", PyArray1::from_vec(py, parents))?;
        tree.set_item("tree_ids", PyArray1::from_slice(py, &t.tree_ids))?;
        tree.set_item("costs", PyArray1::from_slice(py, &t.costs))?;
        Ok(tree)
    }
}

fn solution_dict<'py>(py: Python<'py>, s: Solution) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("planner", s.planner)?;
    d.set_item("status", s.status.as_str())?;
    d.set_item("message", s.message.clone())?;
    d.set_item("path", points(py, &s.path)?)?;
    d.set_item("simplified_path", points(py, &s.simplified_path)?)?;
    let st = &s.stats;
    let stats = PyDict::new(py);
    stats.set_item("status", st.status.as_str())?;
    stats.set_item("seed", st.seed)?;
    stats.set_item("time", st.time)?;
    stats.set_item("time_first_solution", st.time_first_solution)?;
    stats.set_item("first_solution_length", st.first_solution_length)?;
    stats.set_item("iterations", st.iterations)?;
    stats.set_item("iterations_first_solution", st.iterations_first_solution)?;
    stats.set_item("graph_states", st.graph_states)?;
    stats.set_item("graph_motions", st.graph_motions)?;
    stats.set_item("path_states", st.path_states)?;
    stats.set_item("solution_length", st.solution_length)?;
    stats.set_item("simplified_solution_length", st.simplified_solution_length)?;
    stats.set_item("solution_clearance", st.solution_clearance)?;
    stats.set_item("simplification_time", st.simplification_time)?;
    stats.set_item("motion_validity_checks", st.motion_validity_checks)?;
    stats.set_item("nearest_neighbor_queries", st.nearest_neighbor_queries)?;
    d.set_item("stats", stats)?;
    let trace: Vec<f64> = st
        .best_cost_trace
        .iter()
        .flat_map(|(t, i, c)| [*t, *i as f64, *c])
        .collect();
    d.set_item(
        "best_cost_trace",
        PyArray1::from_vec(py, trace).reshape([st.best_cost_trace.len(), 3])?,
    )?;
    d.set_item("tree", Py::new(py, PyPlanTree { inner: s.tree })?)?;
    Ok(d)
}

/// Runs `f`; a panic (a freefloat bug) becomes `Error::PlannerBug` with the panic message, so
/// that no panic ever crosses into Python.
pub(crate) fn no_panic<T>(
    what: &str,
    f: impl FnOnce() -> freefloat::Result<T>,
) -> freefloat::Result<T> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).unwrap_or_else(|panic| {
        let detail = panic
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_else(|| "panic".into());
        Err(Error::PlannerBug {
            planner: what.into(),
            detail,
        })
    })
}

/// Runs one planner; returns a dict (see python/freefloat/planning.py for the field list).
#[pyfunction]
#[pyo3(signature = (world, start, goal, goal_tolerance, planner, seed, options, time_limit_s, max_iterations, first_solution, cost_threshold))]
#[allow(clippy::too_many_arguments)]
fn plan<'py>(
    py: Python<'py>,
    world: &PyWorld,
    start: (f64, f64),
    goal: (f64, f64),
    goal_tolerance: f64,
    planner: &str,
    seed: u64,
    options: &Bound<'py, PyDict>,
    time_limit_s: Option<f64>,
    max_iterations: Option<u64>,
    first_solution: bool,
    cost_threshold: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let problem = Problem::new(point("start", start)?, point("goal", goal)?, goal_tolerance)
        .map_err(to_py)?;
    let mut config = PlannerConfig::from_name(planner).map_err(to_py)?;
    for (k, v) in options.iter() {
        let key: String = k.extract()?;
        config
            .set_option(&key, &option_value(&key, &v)?)
            .map_err(to_py)?;
    }
    let termination = Termination {
        time_limit_s,
        max_iterations,
        first_solution,
        cost_threshold,
    };
    let w = &world.inner;
    let solution = py
        .allow_threads(|| no_panic(planner, || config.solve(&problem, w, &termination, seed)))
        .map_err(to_py)?;
    solution_dict(py, solution)
}

/// Applies `options` to `planner`'s defaults through the core's option setter, then checks the
/// result for a run in the box `bounds_min`..`bounds_max` (the step's minimum depends on it).
/// Raises the core's error (naming the key, the value and what is allowed); returns nothing.
/// Used by `load_scenario` so that bad option values are reported against the file.
#[pyfunction]
fn check_planner_options(
    planner: &str,
    options: &Bound<'_, PyDict>,
    bounds_min: (f64, f64),
    bounds_max: (f64, f64),
) -> PyResult<()> {
    let mut config = PlannerConfig::from_name(planner).map_err(to_py)?;
    for (k, v) in options.iter() {
        let key: String = k.extract()?;
        config
            .set_option(&key, &option_value(&key, &v)?)
            .map_err(to_py)?;
    }
    let bounds = Bounds::new(
        point("bounds.min", bounds_min)?,
        point("bounds.max", bounds_max)?,
    )
    .map_err(to_py)?;
    config.planner().validate(&bounds).map_err(to_py)
}

/// The exact shortest path: `(path (n, 2) array, length)` or None when unreachable.
#[pyfunction]
#[pyo3(signature = (world, start, goal, circle_segments=128))]
fn shortest_path<'py>(
    py: Python<'py>,
    world: &PyWorld,
    start: (f64, f64),
    goal: (f64, f64),
    circle_segments: usize,
) -> PyResult<Option<(Bound<'py, PyAny>, f64)>> {
    let (s, g) = (point("start", start)?, point("goal", goal)?);
    let w = &world.inner;
    let sp = py
        .allow_threads(|| {
            no_panic("shortest_path", || {
                planning::shortest_path(w, s, g, planning::ShortestPathOptions { circle_segments })
            })
        })
        .map_err(to_py)?;
    match sp {
        None => Ok(None),
        Some(sp) => Ok(Some((points(py, &sp.path)?, sp.length))),
    }
}

/// The planner names.
#[pyfunction]
fn planner_names() -> Vec<&'static str> {
    planning::PLANNER_NAMES.to_vec()
}

/// The option keys of a planner.
#[pyfunction]
fn planner_option_keys(name: &str) -> PyResult<Vec<&'static str>> {
    Ok(PlannerConfig::from_name(name)
        .map_err(to_py)?
        .option_keys()
        .to_vec())
}

/// A planner's default options as JSON `{key: value}` (the keys of `planner_option_keys`).
#[pyfunction]
fn planner_option_defaults(name: &str) -> PyResult<String> {
    Ok(PlannerConfig::from_name(name)
        .map_err(to_py)?
        .options_json()
        .to_string())
}

/// Registers the planning bindings on the native module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyWorld>()?;
    m.add_class::<PyPlanTree>()?;
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(shortest_path, m)?)?;
    m.add_function(wrap_pyfunction!(planner_names, m)?)?;
    m.add_function(wrap_pyfunction!(planner_option_keys, m)?)?;
    m.add_function(wrap_pyfunction!(planner_option_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(check_planner_options, m)?)?;
    Ok(())
}
