//! Bindings of capture planning (docs/capture-pipeline.md, "Binding contract"): the JSON
//! specification goes to the core parser, results come back as dicts of numpy arrays.
//! Conversions only; the GIL is released while the core works; no panic crosses into Python.

use crate::error::to_py;
use crate::planning::no_panic;
use freefloat::capture::{self, CapturePlan};
use freefloat::math::Point2;
use freefloat::trajectory::metrics::Collision;
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

fn arr<'py>(py: Python<'py>, flat: Vec<f64>, shape: &[usize]) -> PyResult<Bound<'py, PyAny>> {
    Ok(PyArray1::from_vec(py, flat)
        .reshape(shape.to_vec())?
        .into_any())
}

fn points<'py>(py: Python<'py>, pts: &[Point2]) -> PyResult<Bound<'py, PyAny>> {
    arr(
        py,
        pts.iter().flat_map(|p| [p.x, p.y]).collect(),
        &[pts.len(), 2],
    )
}

fn collisions<'py>(py: Python<'py>, list: &[Collision]) -> PyResult<Bound<'py, PyList>> {
    let out = PyList::empty(py);
    for c in list {
        let d = PyDict::new(py);
        d.set_item("sample", c.sample)?;
        d.set_item("body", &c.body)?;
        d.set_item("obstacle", &c.obstacle)?;
        d.set_item("distance_m", c.distance_m)?;
        out.append(d)?;
    }
    Ok(out)
}

fn plan_dict<'py>(
    py: Python<'py>,
    p: &CapturePlan,
    nq: usize,
    nv: usize,
    nj: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("status", p.status.as_str())?;
    d.set_item("message", &p.message)?;
    let t = &p.timings;
    let tim = PyDict::new(py);
    for (k, v) in [
        ("tree", t.tree),
        ("clearance", t.clearance),
        ("kinematic", t.kinematic),
        ("energy", t.energy),
        ("torque", t.torque),
        ("tracking", t.tracking),
        ("time_law", t.time_law),
        ("dynamics", t.dynamics),
        ("simulation", t.simulation),
        ("total", t.total),
    ] {
        tim.set_item(k, v)?;
    }
    d.set_item("timings_s", tim)?;
    let tree = PyDict::new(py);
    tree.set_item("nodes", points(py, &p.tree.nodes)?)?;
    tree.set_item("parents", PyArray1::from_vec(py, p.tree.parents.clone()))?;
    tree.set_item(
        "iteration",
        PyArray1::from_vec(py, p.tree.iteration.clone()),
    )?;
    d.set_item("tree", tree)?;
    let pruned = PyDict::new(py);
    let pts: Vec<Point2> = p.pruned.iter().map(|(q, _)| *q).collect();
    pruned.set_item("points", points(py, &pts)?)?;
    pruned.set_item(
        "reason",
        p.pruned.iter().map(|(_, r)| r.as_str()).collect::<Vec<_>>(),
    )?;
    d.set_item("pruned", pruned)?;
    d.set_item("ee_path", points(py, &p.ee_path)?)?;
    d.set_item("ee_path_kinematic", points(py, &p.ee_path_kinematic)?)?;
    let k = p.waypoints_ee_error.len();
    let wp = PyDict::new(py);
    wp.set_item("q", arr(py, p.waypoints_q.clone(), &[k, nq])?)?;
    wp.set_item(
        "ee_error_m",
        PyArray1::from_vec(py, p.waypoints_ee_error.clone()),
    )?;
    d.set_item("waypoints", wp)?;
    let tr = &p.trajectory;
    let n = tr.t.len();
    let traj = PyDict::new(py);
    traj.set_item("t", PyArray1::from_vec(py, tr.t.clone()))?;
    traj.set_item("q", arr(py, tr.q.clone(), &[n, nq])?)?;
    traj.set_item("v", arr(py, tr.v.clone(), &[n, nv])?)?;
    traj.set_item("a", arr(py, tr.a.clone(), &[n, nv])?)?;
    traj.set_item("tau", arr(py, tr.tau.clone(), &[n, nj])?)?;
    traj.set_item("ee", arr(py, tr.ee.clone(), &[n, 2])?)?;
    traj.set_item(
        "min_clearance",
        PyArray1::from_vec(py, p.trajectory_min_clearance.clone()),
    )?;
    d.set_item("trajectory", traj)?;
    let s = &p.simulation;
    let ns = s.t.len();
    let sim = PyDict::new(py);
    sim.set_item("t", PyArray1::from_vec(py, s.t.clone()))?;
    sim.set_item("q", arr(py, s.q.clone(), &[ns, nq])?)?;
    sim.set_item("v", arr(py, s.v.clone(), &[ns, nv])?)?;
    sim.set_item("ee", arr(py, s.ee.clone(), &[ns, 2])?)?;
    sim.set_item("ee_error_m", PyArray1::from_vec(py, s.ee_error.clone()))?;
    sim.set_item("momentum_drift", s.angular_momentum_drift)?;
    sim.set_item("linear_momentum_drift", s.linear_momentum_drift)?;
    sim.set_item(
        "min_clearance",
        PyArray1::from_vec(py, p.simulation_min_clearance.clone()),
    )?;
    d.set_item("simulation", sim)?;
    d.set_item("collisions", collisions(py, &p.collisions)?)?;
    let m = &p.summary;
    let sum = PyDict::new(py);
    sum.set_item("goal_error_m", m.goal_error_m)?;
    sum.set_item("sim_goal_error_m", m.sim_goal_error_m)?;
    sum.set_item("min_clearance_m", m.min_clearance_m)?;
    sum.set_item("peak_repulsion_n", m.peak_repulsion_n)?;
    sum.set_item("peak_joint_rate_rad_s", m.peak_joint_rate_rad_s.clone())?;
    sum.set_item("peak_tau_nm", m.peak_tau_nm.clone())?;
    sum.set_item("peak_base_omega_rad_s", m.peak_base_omega_rad_s)?;
    sum.set_item("peak_base_speed_m_s", m.peak_base_speed_m_s)?;
    sum.set_item("base_attitude_change_rad", m.base_attitude_change_rad)?;
    sum.set_item("base_displacement_m", m.base_displacement_m)?;
    sum.set_item("iterations", m.iterations)?;
    sum.set_item("attempts", m.attempts)?;
    sum.set_item("margin_m", m.margin_m)?;
    sum.set_item("path_length_m", m.path_length_m)?;
    sum.set_item("duration_s", m.duration_s)?;
    sum.set_item("tracking_iterations", m.tracking_iterations)?;
    sum.set_item("max_waypoint_error_m", m.max_waypoint_error_m)?;
    sum.set_item("max_sim_ee_error_m", m.max_sim_ee_error_m)?;
    sum.set_item("min_manipulability_m2", m.min_manipulability_m2)?;
    sum.set_item("joint_rate_limits_ok", m.joint_rate_limits_ok)?;
    sum.set_item("torque_limits_ok", m.torque_limits_ok)?;
    sum.set_item("angular_momentum_drift", m.angular_momentum_drift)?;
    sum.set_item("linear_momentum_drift", m.linear_momentum_drift)?;
    sum.set_item("rms_joint_rate_rad_s", m.rms_joint_rate_rad_s.clone())?;
    sum.set_item("peak_joint_acc_rad_s2", m.peak_joint_acc_rad_s2.clone())?;
    sum.set_item("rms_joint_acc_rad_s2", m.rms_joint_acc_rad_s2.clone())?;
    sum.set_item("rms_tau_nm", m.rms_tau_nm.clone())?;
    sum.set_item(
        "torque_squared_integral_n2m2s",
        m.torque_squared_integral_n2m2s,
    )?;
    sum.set_item("torque_objective", m.torque_objective)?;
    sum.set_item("greedy_objective", m.greedy_objective)?;
    sum.set_item("energy_layer_moves", m.energy_layer_moves)?;
    sum.set_item("executed_objective", m.executed_objective)?;
    sum.set_item("objective_before_layers", m.objective_before_layers)?;
    sum.set_item("objective_energy_layer", m.objective_energy_layer)?;
    sum.set_item("objective_corner_rounding", m.objective_corner_rounding)?;
    sum.set_item("objective_torque_layer", m.objective_torque_layer)?;
    sum.set_item("energy_layer_kept", m.energy_layer_kept)?;
    sum.set_item("corner_rounding_kept", m.corner_rounding_kept)?;
    sum.set_item("torque_layer_kept", m.torque_layer_kept)?;
    sum.set_item("torque_layer_rounds", m.torque_layer_rounds)?;
    sum.set_item("corner_radius_m", m.corner_radius_m)?;
    d.set_item("summary", sum)?;
    Ok(d)
}

/// `plan_capture(spec_json) -> dict` (docs/capture-pipeline.md).
/// Every optional key of the capture spec at its default, as JSON (docs are tested against it).
#[pyfunction]
fn capture_defaults() -> String {
    capture::default_spec().to_string()
}

#[pyfunction]
fn plan_capture<'py>(py: Python<'py>, spec_json: &str) -> PyResult<Bound<'py, PyDict>> {
    let text = spec_json.to_string();
    let (plan, nq, nv, nj) = py
        .allow_threads(|| {
            no_panic("plan_capture", || {
                let (problem, options) = capture::parse_spec(&text)?;
                let r = &problem.robot;
                let dims = (r.nq(), r.nv(), r.n_joints());
                Ok((
                    capture::plan_capture(&problem, &options)?,
                    dims.0,
                    dims.1,
                    dims.2,
                ))
            })
        })
        .map_err(to_py)?;
    plan_dict(py, &plan, nq, nv, nj)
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
                let (problem, options) = capture::parse_spec(&text)?;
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
                let (problem, options) = capture::parse_spec(&text)?;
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
                let (problem, options) = capture::parse_spec(&text)?;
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
                let (problem, options) = capture::parse_spec(&text)?;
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
    m.add_function(wrap_pyfunction!(kinematic_maps, m)?)?;
    m.add_function(wrap_pyfunction!(energy_map, m)?)?;
    m.add_function(wrap_pyfunction!(check_trajectory, m)?)?;
    m.add_function(wrap_pyfunction!(goal_reachability, m)?)?;
    Ok(())
}
