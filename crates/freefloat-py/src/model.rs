//! Bindings of the robot model (`freefloat._core.Robot`): numpy in, numpy out. Conversions only;
//! every algorithm lives in `freefloat::model` / `freefloat::trajectory::simulation`. The Python
//! wrapper (`freefloat.Robot`) makes inputs contiguous float64 and documents units/frames.

use std::sync::{Arc, Mutex, MutexGuard};

use freefloat::math::Real;
use freefloat::model::{self, batch::for_each_row, Data, JointKind, Robot, RobotSpec};
use freefloat::trajectory::simulation::{self, Integrator, SimulationOptions};
use freefloat::Error;
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::error::to_py;

type Arr<'py> = Bound<'py, PyAny>;

fn core<T>(r: freefloat::Result<T>) -> PyResult<T> {
    r.map_err(to_py)
}

fn vec1<'py>(py: Python<'py>, x: &[Real]) -> Arr<'py> {
    PyArray1::from_slice(py, x).into_any()
}

fn arr<'py>(py: Python<'py>, x: Vec<Real>, shape: &[usize]) -> PyResult<Arr<'py>> {
    Ok(PyArray1::from_vec(py, x)
        .reshape(shape.to_vec())?
        .into_any())
}

fn mat_to_vec(m: &freefloat::math::DMatrix) -> Vec<Real> {
    let mut out = vec![0.0; m.len()];
    row_major_into(m, &mut out);
    out
}

/// A 2-D batch input as (rows, cols, contiguous slice).
fn rows2<'a>(
    name: &str,
    a: &'a PyReadonlyArray2<'_, Real>,
    cols: usize,
) -> PyResult<(usize, &'a [Real])> {
    let shape = a.shape();
    if shape[1] != cols {
        return Err(to_py(Error::DimensionMismatch {
            field: format!("{name} columns"),
            expected: cols,
            got: shape[1],
        }));
    }
    Ok((shape[0], a.as_slice()?))
}

fn same_rows(name: &str, expected: usize, got: usize) -> PyResult<()> {
    core(freefloat::error::ensure_len(
        &format!("{name} rows"),
        expected,
        got,
    ))
}

fn wrench(w: Option<PyReadonlyArray1<'_, Real>>) -> PyResult<Option<[Real; 6]>> {
    match w {
        None => Ok(None),
        Some(w) => {
            let s = w.as_slice()?;
            core(freefloat::error::ensure_len("ee_wrench", 6, s.len()))?;
            let mut out = [0.0; 6];
            out.copy_from_slice(s);
            Ok(Some(out))
        }
    }
}

/// The native robot model: an immutable `Robot` and its workspace.
// `frozen`: every method takes `&self`, so a Robot shared by threads never raises pyo3's
// "Already borrowed" (a batch call releases the GIL while it runs). The workspace sits behind a
// mutex; a call that finds it in use (another thread) works on a fresh workspace instead of
// waiting, so no thread ever blocks while holding the GIL.
#[pyclass(name = "Robot", module = "freefloat._core", frozen)]
pub struct PyRobot {
    robot: Arc<Robot>,
    data: Mutex<Data>,
}

/// The workspace of one call: the robot's own, or a fresh one when another thread holds it.
enum Workspace<'a> {
    Shared(MutexGuard<'a, Data>),
    Own(Box<Data>),
}

impl std::ops::Deref for Workspace<'_> {
    type Target = Data;
    fn deref(&self) -> &Data {
        match self {
            Workspace::Shared(g) => g,
            Workspace::Own(d) => d,
        }
    }
}

impl std::ops::DerefMut for Workspace<'_> {
    fn deref_mut(&mut self) -> &mut Data {
        match self {
            Workspace::Shared(g) => &mut *g,
            Workspace::Own(d) => &mut *d,
        }
    }
}

impl PyRobot {
    fn workspace(&self) -> Workspace<'_> {
        match self.data.try_lock() {
            Ok(guard) => Workspace::Shared(guard),
            // A poisoned lock only means a panic elsewhere; the workspace is overwritten by
            // every algorithm, so a fresh one is as good.
            Err(_) => Workspace::Own(Box::new(Data::new(&self.robot))),
        }
    }

    /// Runs `f(robot, data, rows_of_inputs, out_row)` on every row of the (N, cols) `inputs` in
    /// parallel with the GIL released; each row writes `width` outputs. Checks the column counts
    /// and that every input has as many rows as the first. Returns (N, outputs row-major).
    fn batch<const K: usize, F>(
        &self,
        py: Python<'_>,
        inputs: [(&str, &PyReadonlyArray2<'_, Real>, usize); K],
        width: usize,
        f: F,
    ) -> PyResult<(usize, Vec<Real>)>
    where
        F: Fn(&Robot, &mut Data, [&[Real]; K], &mut [Real]) -> freefloat::Result<()> + Sync,
    {
        let mut rows = 0;
        let mut flat: [(&[Real], usize); K] = [(&[], 0); K];
        for (k, (name, array, cols)) in inputs.into_iter().enumerate() {
            let (n, values) = rows2(name, array, cols)?;
            if k == 0 {
                rows = n;
            } else {
                same_rows(name, rows, n)?;
            }
            flat[k] = (values, cols);
        }
        let robot = self.robot.clone();
        let mut out = vec![0.0; rows * width];
        py.allow_threads(|| {
            for_each_row(&robot, rows, &mut out, width, |data, r, o| {
                let row = flat.map(|(values, cols)| &values[r * cols..(r + 1) * cols]);
                f(&robot, data, row, o)
            })
        })
        .map_err(to_py)?;
        Ok((rows, out))
    }
}

/// Writes `m` into `out` row-major (nalgebra stores column-major), without allocating.
fn row_major_into(m: &freefloat::math::DMatrix, out: &mut [Real]) {
    let cols = m.ncols();
    for r in 0..m.nrows() {
        for c in 0..cols {
            out[r * cols + c] = m[(r, c)];
        }
    }
}

/// Splits rows of `stride` values into K column blocks of the given widths (summing to `stride`).
fn split_columns<const K: usize>(
    out: &[Real],
    stride: usize,
    widths: [usize; K],
) -> [Vec<Real>; K] {
    let rows = out.len() / stride.max(1);
    let mut blocks: [Vec<Real>; K] = std::array::from_fn(|k| Vec::with_capacity(rows * widths[k]));
    for row in out.chunks(stride) {
        let mut at = 0;
        for (block, width) in blocks.iter_mut().zip(widths) {
            block.extend_from_slice(&row[at..at + width]);
            at += width;
        }
    }
    blocks
}

#[pymethods]
impl PyRobot {
    /// Builds and validates a robot from the JSON text of a robot description (docs/robot-format.md).
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Self> {
        let spec: RobotSpec = serde_json::from_str(text).map_err(|e| {
            to_py(Error::invalid(
                "robot description",
                e.to_string(),
                "a robot description (docs/robot-format.md)",
            ))
        })?;
        let robot = core(Robot::from_spec(&spec))?;
        let data = Data::new(&robot);
        Ok(PyRobot {
            robot: Arc::new(robot),
            data: Mutex::new(data),
        })
    }

    #[getter]
    fn name(&self) -> String {
        self.robot.name.clone()
    }
    #[getter]
    fn kind(&self) -> &'static str {
        match self.robot.base_kind {
            model::BaseKind::Planar => "planar",
            model::BaseKind::Spatial => "spatial",
        }
    }
    #[getter]
    fn nq(&self) -> usize {
        self.robot.nq()
    }
    #[getter]
    fn nv(&self) -> usize {
        self.robot.nv()
    }
    #[getter]
    fn nq_base(&self) -> usize {
        self.robot.nq_base()
    }
    #[getter]
    fn nv_base(&self) -> usize {
        self.robot.nv_base()
    }
    #[getter]
    fn n_joints(&self) -> usize {
        self.robot.n_joints()
    }
    /// Why capture planning cannot use this robot's arm (the capture layers' own check), or
    /// `None` when it can: a planar serial arm of 2–7 revolute joints, the EE on the last link.
    #[getter]
    fn capture_arm_problem(&self) -> Option<String> {
        freefloat::layers::PlanarArm::from_robot(&self.robot)
            .err()
            .map(|e| e.to_string())
    }
    #[getter]
    fn task_dim(&self) -> usize {
        self.robot.task_dim()
    }
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.robot.joint_names()
    }
    #[getter]
    fn total_mass(&self) -> Real {
        self.robot.total_mass
    }

    /// One dict per body (base first): name, parent, joint kind, mass, com, inertia, limits.
    fn bodies<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let mut out = Vec::new();
        for b in &self.robot.bodies {
            let d = PyDict::new(py);
            d.set_item("name", &b.name)?;
            let parent = if b.parent == usize::MAX {
                None
            } else {
                Some(self.robot.bodies[b.parent].name.clone())
            };
            d.set_item("parent", parent)?;
            let kind = match (b.parent, b.kind) {
                (usize::MAX, _) => "base",
                (_, JointKind::Revolute) => "revolute",
                (_, JointKind::Prismatic) => "prismatic",
                (_, JointKind::Fixed) => "fixed",
            };
            d.set_item("kind", kind)?;
            d.set_item("mass_kg", b.mass)?;
            d.set_item("com_m", b.com.as_slice().to_vec())?;
            let i = &b.inertia;
            d.set_item(
                "inertia_kg_m2",
                (0..3)
                    .map(|r| (0..3).map(|c| i[(r, c)]).collect::<Vec<_>>())
                    .collect::<Vec<_>>(),
            )?;
            d.set_item("axis", b.axis.as_slice().to_vec())?;
            d.set_item("position_limits", b.position_limits.to_vec())?;
            d.set_item("velocity_limit", b.velocity_limit)?;
            d.set_item("torque_limit", b.torque_limit)?;
            let shape = PyDict::new(py);
            match &b.shape {
                None => {}
                Some(model::Shape::Box { size, center }) => {
                    shape.set_item("kind", "box")?;
                    shape.set_item("size_m", size.as_slice().to_vec())?;
                    shape.set_item("xyz_m", center.as_slice().to_vec())?;
                }
                Some(model::Shape::Capsule {
                    radius,
                    length,
                    center,
                }) => {
                    shape.set_item("kind", "capsule")?;
                    shape.set_item("radius_m", *radius)?;
                    shape.set_item("length_m", *length)?;
                    shape.set_item("xyz_m", center.as_slice().to_vec())?;
                }
            }
            d.set_item("shape", if b.shape.is_some() { Some(shape) } else { None })?;
            out.push(d);
        }
        Ok(out)
    }

    fn check_limits(&self, q: PyReadonlyArray1<'_, Real>) -> PyResult<()> {
        let q = q.as_slice()?;
        core(self.robot.check_q("q", q))?;
        core(self.robot.check_limits(q))
    }

    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray1<'_, Real>,
    ) -> PyResult<Arr<'py>> {
        let mut ws = self.workspace();
        core(model::crba(&self.robot, &mut ws, q.as_slice()?))?;
        let nv = self.robot.nv();
        arr(py, mat_to_vec(&ws.h), &[nv, nv])
    }

    fn nonlinear_effects<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray1<'_, Real>,
        v: PyReadonlyArray1<'_, Real>,
    ) -> PyResult<Arr<'py>> {
        let mut ws = self.workspace();
        core(model::nonlinear_effects(
            &self.robot,
            &mut ws,
            q.as_slice()?,
            v.as_slice()?,
        ))?;
        Ok(vec1(py, ws.nle.as_slice()))
    }

    fn rnea<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray1<'_, Real>,
        v: PyReadonlyArray1<'_, Real>,
        a: PyReadonlyArray1<'_, Real>,
    ) -> PyResult<Arr<'py>> {
        let mut ws = self.workspace();
        core(model::rnea(
            &self.robot,
            &mut ws,
            q.as_slice()?,
            v.as_slice()?,
            a.as_slice()?,
        ))?;
        Ok(vec1(py, ws.tau.as_slice()))
    }

    fn momentum<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray1<'_, Real>,
        v: PyReadonlyArray1<'_, Real>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let mut ws = self.workspace();
        let m = core(model::momentum(
            &self.robot,
            &mut ws,
            q.as_slice()?,
            v.as_slice()?,
        ))?;
        let d = PyDict::new(py);
        d.set_item("linear", vec1(py, m.linear.as_slice()))?;
        d.set_item("angular_origin", vec1(py, m.angular_origin.as_slice()))?;
        d.set_item("angular_com", vec1(py, m.angular_com.as_slice()))?;
        d.set_item("com", vec1(py, m.com.as_slice()))?;
        d.set_item("com_velocity", vec1(py, m.com_velocity.as_slice()))?;
        Ok(d)
    }

    fn kinetic_energy(
        &self,
        q: PyReadonlyArray1<'_, Real>,
        v: PyReadonlyArray1<'_, Real>,
    ) -> PyResult<Real> {
        let mut ws = self.workspace();
        core(model::kinetic_energy(
            &self.robot,
            &mut ws,
            q.as_slice()?,
            v.as_slice()?,
        ))
    }

    fn ee_jacobian<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray1<'_, Real>,
    ) -> PyResult<Arr<'py>> {
        let mut ws = self.workspace();
        core(model::ee_jacobian(&self.robot, &mut ws, q.as_slice()?))?;
        arr(py, mat_to_vec(&ws.jac), &[6, self.robot.nv()])
    }

    fn ee_jacobian_dot<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray1<'_, Real>,
        v: PyReadonlyArray1<'_, Real>,
    ) -> PyResult<Arr<'py>> {
        let mut ws = self.workspace();
        core(model::ee_jacobian_time_derivative(
            &self.robot,
            &mut ws,
            q.as_slice()?,
            v.as_slice()?,
        ))?;
        arr(py, mat_to_vec(&ws.jac_dot), &[6, self.robot.nv()])
    }

    fn generalized_jacobian<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray1<'_, Real>,
    ) -> PyResult<Arr<'py>> {
        let mut ws = self.workspace();
        core(model::generalized_jacobian(
            &self.robot,
            &mut ws,
            q.as_slice()?,
        ))?;
        arr(
            py,
            mat_to_vec(&ws.jstar),
            &[self.robot.task_dim(), self.robot.n_joints()],
        )
    }

    fn generalized_inertia<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray1<'_, Real>,
    ) -> PyResult<Arr<'py>> {
        let mut ws = self.workspace();
        core(model::generalized_inertia(
            &self.robot,
            &mut ws,
            q.as_slice()?,
        ))?;
        let n = self.robot.n_joints();
        arr(py, mat_to_vec(&ws.hstar), &[n, n])
    }

    fn base_reaction_map<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray1<'_, Real>,
    ) -> PyResult<Arr<'py>> {
        let mut ws = self.workspace();
        core(model::base_reaction_map(
            &self.robot,
            &mut ws,
            q.as_slice()?,
        ))?;
        let m: Vec<Real> = mat_to_vec(&ws.base_map).into_iter().map(|x| -x).collect();
        arr(py, m, &[self.robot.nv_base(), self.robot.n_joints()])
    }

    fn forward_kinematics<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray1<'_, Real>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let mut ws = self.workspace();
        core(model::forward_kinematics(
            &self.robot,
            &mut ws,
            q.as_slice()?,
        ))?;
        let nb = self.robot.bodies.len();
        let mut pos = Vec::with_capacity(nb * 3);
        let mut rot = Vec::with_capacity(nb * 9);
        let mut com = Vec::with_capacity(nb * 3);
        for k in 0..nb {
            let b = &ws.body[k];
            pos.extend_from_slice(b.pos.as_slice());
            for r in 0..3 {
                for c in 0..3 {
                    rot.push(b.rot[(r, c)]);
                }
            }
            com.extend_from_slice(ws.com[k].as_slice());
        }
        let d = PyDict::new(py);
        d.set_item(
            "body_names",
            self.robot
                .bodies
                .iter()
                .map(|b| b.name.clone())
                .collect::<Vec<_>>(),
        )?;
        d.set_item("body_positions", arr(py, pos, &[nb, 3])?)?;
        d.set_item("body_rotations", arr(py, rot, &[nb, 3, 3])?)?;
        d.set_item("link_coms", arr(py, com, &[nb, 3])?)?;
        d.set_item("ee_position", vec1(py, ws.ee.pos.as_slice()))?;
        let e = &ws.ee.rot;
        d.set_item(
            "ee_rotation",
            arr(py, (0..9).map(|i| e[(i / 3, i % 3)]).collect(), &[3, 3])?,
        )?;
        d.set_item("com", vec1(py, ws.com_system.as_slice()))?;
        Ok(d)
    }

    #[pyo3(signature = (q, v, tau, ee_wrench=None))]
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray1<'_, Real>,
        v: PyReadonlyArray1<'_, Real>,
        tau: PyReadonlyArray1<'_, Real>,
        ee_wrench: Option<PyReadonlyArray1<'_, Real>>,
    ) -> PyResult<Arr<'py>> {
        let mut ws = self.workspace();
        let w = wrench(ee_wrench)?;
        core(model::forward_dynamics(
            &self.robot,
            &mut ws,
            q.as_slice()?,
            v.as_slice()?,
            tau.as_slice()?,
            w.as_ref(),
        ))?;
        Ok(vec1(py, ws.a.as_slice()))
    }

    #[pyo3(signature = (q, v, a_joints, ee_wrench=None))]
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: PyReadonlyArray1<'_, Real>,
        v: PyReadonlyArray1<'_, Real>,
        a_joints: PyReadonlyArray1<'_, Real>,
        ee_wrench: Option<PyReadonlyArray1<'_, Real>>,
    ) -> PyResult<(Arr<'py>, Arr<'py>)> {
        let mut ws = self.workspace();
        let w = wrench(ee_wrench)?;
        core(model::inverse_dynamics(
            &self.robot,
            &mut ws,
            q.as_slice()?,
            v.as_slice()?,
            a_joints.as_slice()?,
            w.as_ref(),
        ))?;
        Ok((
            vec1(py, ws.tau_joints.as_slice()),
            vec1(py, ws.a.as_slice()),
        ))
    }

    // ---- batches: (N, ·) arrays, looped in Rust (rayon), GIL released ----

    fn mass_matrix_batch<'py>(
        &self,
        py: Python<'py>,
        qs: PyReadonlyArray2<'_, Real>,
    ) -> PyResult<Arr<'py>> {
        let nv = self.robot.nv();
        let (rows, out) = self.batch(
            py,
            [("qs", &qs, self.robot.nq())],
            nv * nv,
            |robot, data, [q], o| {
                model::crba(robot, data, q)?;
                row_major_into(&data.h, o);
                Ok(())
            },
        )?;
        arr(py, out, &[rows, nv, nv])
    }

    fn nonlinear_effects_batch<'py>(
        &self,
        py: Python<'py>,
        qs: PyReadonlyArray2<'_, Real>,
        vs: PyReadonlyArray2<'_, Real>,
    ) -> PyResult<Arr<'py>> {
        let (nq, nv) = (self.robot.nq(), self.robot.nv());
        let (rows, out) = self.batch(
            py,
            [("qs", &qs, nq), ("vs", &vs, nv)],
            nv,
            |robot, data, [q, v], o| {
                model::nonlinear_effects(robot, data, q, v)?;
                o.copy_from_slice(data.nle.as_slice());
                Ok(())
            },
        )?;
        arr(py, out, &[rows, nv])
    }

    fn kinetic_energy_batch<'py>(
        &self,
        py: Python<'py>,
        qs: PyReadonlyArray2<'_, Real>,
        vs: PyReadonlyArray2<'_, Real>,
    ) -> PyResult<Arr<'py>> {
        let (nq, nv) = (self.robot.nq(), self.robot.nv());
        let (rows, out) = self.batch(
            py,
            [("qs", &qs, nq), ("vs", &vs, nv)],
            1,
            |robot, data, [q, v], o| {
                o[0] = model::kinetic_energy(robot, data, q, v)?;
                Ok(())
            },
        )?;
        arr(py, out, &[rows])
    }

    fn momentum_batch<'py>(
        &self,
        py: Python<'py>,
        qs: PyReadonlyArray2<'_, Real>,
        vs: PyReadonlyArray2<'_, Real>,
    ) -> PyResult<Arr<'py>> {
        let (nq, nv) = (self.robot.nq(), self.robot.nv());
        let (rows, out) = self.batch(
            py,
            [("qs", &qs, nq), ("vs", &vs, nv)],
            6,
            |robot, data, [q, v], o| {
                let m = model::momentum(robot, data, q, v)?;
                o[..3].copy_from_slice(m.linear.as_slice());
                o[3..].copy_from_slice(m.angular_origin.as_slice());
                Ok(())
            },
        )?;
        arr(py, out, &[rows, 6])
    }

    fn generalized_jacobian_batch<'py>(
        &self,
        py: Python<'py>,
        qs: PyReadonlyArray2<'_, Real>,
    ) -> PyResult<Arr<'py>> {
        let (td, n) = (self.robot.task_dim(), self.robot.n_joints());
        let (rows, out) = self.batch(
            py,
            [("qs", &qs, self.robot.nq())],
            td * n,
            |robot, data, [q], o| {
                model::generalized_jacobian(robot, data, q)?;
                row_major_into(&data.jstar, o);
                Ok(())
            },
        )?;
        arr(py, out, &[rows, td, n])
    }

    fn ee_position_batch<'py>(
        &self,
        py: Python<'py>,
        qs: PyReadonlyArray2<'_, Real>,
    ) -> PyResult<Arr<'py>> {
        let (rows, out) = self.batch(
            py,
            [("qs", &qs, self.robot.nq())],
            3,
            |robot, data, [q], o| {
                model::forward_kinematics(robot, data, q)?;
                o.copy_from_slice(data.ee.pos.as_slice());
                Ok(())
            },
        )?;
        arr(py, out, &[rows, 3])
    }

    /// Per row: body origins (nb × 3), body rotations (nb × 9), EE position (3), EE rotation (9),
    /// system CoM (3), all inertial.
    fn forward_kinematics_batch<'py>(
        &self,
        py: Python<'py>,
        qs: PyReadonlyArray2<'_, Real>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let nb = self.robot.bodies.len();
        let stride = nb * 12 + 15;
        let (rows, out) = self.batch(
            py,
            [("qs", &qs, self.robot.nq())],
            stride,
            |robot, data, [q], o| {
                model::forward_kinematics(robot, data, q)?;
                for k in 0..nb {
                    let b = &data.body[k];
                    o[k * 3..k * 3 + 3].copy_from_slice(b.pos.as_slice());
                    for i in 0..9 {
                        o[nb * 3 + k * 9 + i] = b.rot[(i / 3, i % 3)];
                    }
                }
                let e = nb * 12;
                o[e..e + 3].copy_from_slice(data.ee.pos.as_slice());
                for i in 0..9 {
                    o[e + 3 + i] = data.ee.rot[(i / 3, i % 3)];
                }
                o[e + 12..e + 15].copy_from_slice(data.com_system.as_slice());
                Ok(())
            },
        )?;
        let [pos, rot, ee, ee_rot, com] = split_columns(&out, stride, [nb * 3, nb * 9, 3, 9, 3]);
        let d = PyDict::new(py);
        d.set_item(
            "body_names",
            self.robot
                .bodies
                .iter()
                .map(|b| b.name.clone())
                .collect::<Vec<_>>(),
        )?;
        d.set_item("body_positions", arr(py, pos, &[rows, nb, 3])?)?;
        d.set_item("body_rotations", arr(py, rot, &[rows, nb, 3, 3])?)?;
        d.set_item("ee_position", arr(py, ee, &[rows, 3])?)?;
        d.set_item("ee_rotation", arr(py, ee_rot, &[rows, 3, 3])?)?;
        d.set_item("com", arr(py, com, &[rows, 3])?)?;
        Ok(d)
    }

    fn forward_dynamics_batch<'py>(
        &self,
        py: Python<'py>,
        qs: PyReadonlyArray2<'_, Real>,
        vs: PyReadonlyArray2<'_, Real>,
        taus: PyReadonlyArray2<'_, Real>,
    ) -> PyResult<Arr<'py>> {
        let (nq, nv, n) = (self.robot.nq(), self.robot.nv(), self.robot.n_joints());
        let inputs = [("qs", &qs, nq), ("vs", &vs, nv), ("taus", &taus, n)];
        let (rows, out) = self.batch(py, inputs, nv, |robot, data, [q, v, tau], o| {
            model::forward_dynamics(robot, data, q, v, tau, None)?;
            o.copy_from_slice(data.a.as_slice());
            Ok(())
        })?;
        arr(py, out, &[rows, nv])
    }

    fn inverse_dynamics_batch<'py>(
        &self,
        py: Python<'py>,
        qs: PyReadonlyArray2<'_, Real>,
        vs: PyReadonlyArray2<'_, Real>,
        a_joints: PyReadonlyArray2<'_, Real>,
    ) -> PyResult<(Arr<'py>, Arr<'py>)> {
        let (nq, nv, n) = (self.robot.nq(), self.robot.nv(), self.robot.n_joints());
        let inputs = [("qs", &qs, nq), ("vs", &vs, nv), ("a_joints", &a_joints, n)];
        let (rows, out) = self.batch(py, inputs, n + nv, |robot, data, [q, v, a], o| {
            model::inverse_dynamics(robot, data, q, v, a, None)?;
            o[..n].copy_from_slice(data.tau_joints.as_slice());
            o[n..].copy_from_slice(data.a.as_slice());
            Ok(())
        })?;
        let [taus, accs] = split_columns(&out, n + nv, [n, nv]);
        Ok((arr(py, taus, &[rows, n])?, arr(py, accs, &[rows, nv])?))
    }

    // ---- simulation ----

    /// Full dynamics under joint torques `tau`: shape (n,) constant, or (steps, n) held over step i.
    #[pyo3(signature = (q0, v0, tau, dt_s, duration_s, integrator="rk4", record_every=1))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        q0: PyReadonlyArray1<'_, Real>,
        v0: PyReadonlyArray1<'_, Real>,
        tau: PyReadonlyArray2<'_, Real>,
        dt_s: Real,
        duration_s: Real,
        integrator: &str,
        record_every: usize,
    ) -> PyResult<Bound<'py, PyDict>> {
        let n = self.robot.n_joints();
        let (rows, tau) = rows2("tau", &tau, n)?;
        let integrator: Integrator = core(integrator.parse())?;
        let options = SimulationOptions {
            dt_s,
            duration_s,
            integrator,
            record_every,
        };
        let (q0, v0) = (q0.as_slice()?.to_vec(), v0.as_slice()?.to_vec());
        if rows == 0 {
            return Err(to_py(Error::invalid(
                "tau",
                "0 rows",
                "(n_joints,) or (steps, n_joints)",
            )));
        }
        let table = tau.to_vec();
        let robot = self.robot.clone();
        let result = py.allow_threads(move || {
            // Zero-order hold: row k over step k (the last row beyond the table).
            let mut law = |step: usize, _t: Real, _q: &[Real], _v: &[Real], out: &mut [Real]| {
                let row = step.min(rows - 1);
                out.copy_from_slice(&table[row * n..(row + 1) * n]);
            };
            simulation::simulate(&robot, &q0, &v0, &mut law, &options)
        });
        let r = core(result)?;
        let samples = r.t.len();
        let d = PyDict::new(py);
        d.set_item("t", arr(py, r.t, &[samples])?)?;
        d.set_item("q", arr(py, r.q, &[samples, self.robot.nq()])?)?;
        d.set_item("v", arr(py, r.v, &[samples, self.robot.nv()])?)?;
        d.set_item("ee", arr(py, r.ee, &[samples, 3])?)?;
        d.set_item("com", arr(py, r.com, &[samples, 3])?)?;
        d.set_item(
            "linear_momentum",
            arr(py, r.linear_momentum, &[samples, 3])?,
        )?;
        d.set_item(
            "angular_momentum",
            arr(py, r.angular_momentum, &[samples, 3])?,
        )?;
        d.set_item("energy", arr(py, r.energy, &[samples])?)?;
        d.set_item("work", arr(py, r.work, &[samples])?)?;
        d.set_item("drift", drift_dict(py, &r.drift)?)?;
        Ok(d)
    }

    /// Zero-momentum reduced kinematics from joint samples (rows of n at t = 0, dt, 2 dt, ...).
    fn reduced_kinematics<'py>(
        &self,
        py: Python<'py>,
        q0: PyReadonlyArray1<'_, Real>,
        joint_q: PyReadonlyArray2<'_, Real>,
        joint_v: PyReadonlyArray2<'_, Real>,
        dt_s: Real,
    ) -> PyResult<Bound<'py, PyDict>> {
        let n = self.robot.n_joints();
        let (rows, jq) = rows2("joint_q", &joint_q, n)?;
        let (rows_v, jv) = rows2("joint_v", &joint_v, n)?;
        same_rows("joint_v", rows, rows_v)?;
        let q0 = q0.as_slice()?;
        let r = core(simulation::reduced_kinematics(
            &self.robot,
            q0,
            jq,
            jv,
            dt_s,
        ))?;
        let samples = r.t.len();
        let d = PyDict::new(py);
        d.set_item("t", arr(py, r.t, &[samples])?)?;
        d.set_item("q", arr(py, r.q, &[samples, self.robot.nq()])?)?;
        d.set_item("v", arr(py, r.v, &[samples, self.robot.nv()])?)?;
        d.set_item("ee", arr(py, r.ee, &[samples, 3])?)?;
        d.set_item("drift", drift_dict(py, &r.drift)?)?;
        Ok(d)
    }
}

fn drift_dict<'py>(py: Python<'py>, d: &simulation::Drift) -> PyResult<Bound<'py, PyDict>> {
    let out = PyDict::new(py);
    out.set_item("linear_momentum", d.linear_momentum)?;
    out.set_item("angular_momentum", d.angular_momentum)?;
    out.set_item("energy", d.energy)?;
    out.set_item("energy_relative", d.energy_relative)?;
    out.set_item("com", d.com)?;
    Ok(out)
}

/// Adds the model classes to `freefloat._core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyRobot>()
}
