//! Bindings of the capture pipeline's stages (docs/capture-pipeline.md, "Stage by stage"):
//! `CaptureProblem`, a capture run built once and driven stage by stage (`grow`, `track`,
//! `time`, `refine`, `finish`), and `CaptureVariants`, one tree per attempt shared by option sets
//! that differ only after it (`freefloat compare`). Conversions only; the GIL is released while
//! a stage runs.
//!
//! A run borrows its context (the kinematic layer, the checker's view of it), so each class
//! keeps the context and the run that borrows it together (`self_cell`).

use crate::capture::to_python;
use crate::error::to_py;
use crate::planning::no_panic;
use freefloat::capture::{read_capture, CaptureRun, Context, TreeCache};
use pyo3::prelude::*;

self_cell::self_cell!(
    struct Session {
        owner: Context,
        #[not_covariant]
        dependent: CaptureRun,
    }
);

self_cell::self_cell!(
    struct Branches {
        owner: Context,
        #[not_covariant]
        dependent: TreeCache,
    }
);

/// The context of the capture file `spec_json` (read, validated, built once; GIL released).
fn context(py: Python<'_>, what: &str, spec_json: &str) -> PyResult<Context> {
    let text = spec_json.to_string();
    py.allow_threads(|| {
        no_panic(what, || {
            let (problem, options) = read_capture(&text)?;
            freefloat::capture::check_staged(&problem)?;
            Context::new(problem, options)
        })
    })
    .map_err(to_py)
}

/// `CaptureProblem(spec_json)`: the capture file as JSON, validated and built once.
#[pyclass(module = "freefloat._core")]
pub struct CaptureProblem {
    session: Session,
}

/// What a stage method returns: the run's view after the stage, or the final plan.
enum After {
    View(freefloat::capture::StageView),
    Plan(Box<freefloat::capture::CapturePlan>),
}

impl CaptureProblem {
    fn stage(&mut self, py: Python<'_>, what: &'static str, name: Option<String>) -> PyResult<PyObject> {
        let session = &mut self.session;
        let after = py
            .allow_threads(|| {
                no_panic(what, || {
                    session.with_dependent_mut(|_, run| {
                        let stop = match what {
                            "grow" => run.grow().map(|_| ()),
                            "track" => run.track().map(|_| ()),
                            "time" => run.time().map(|_| ()),
                            "refine" => run.refine(name.as_deref().unwrap_or("")).map(|_| ()),
                            _ => return run.finish().map(|p| After::Plan(Box::new(p))),
                        };
                        stop.map(|()| After::View(run.view()))
                    })
                })
            })
            .map_err(to_py)?;
        Ok(match after {
            After::View(v) => to_python(py, &v)?.unbind(),
            After::Plan(p) => to_python(py, &*p)?.unbind(),
        })
    }
}

#[pymethods]
impl CaptureProblem {
    #[new]
    fn new(py: Python<'_>, spec_json: &str) -> PyResult<Self> {
        let ctx = context(py, "CaptureProblem", spec_json)?;
        Ok(CaptureProblem {
            session: Session::new(ctx, |ctx| CaptureRun::new(ctx)),
        })
    }

    /// Grows the tree of the first attempt (or of the next, after a stop with a retry).
    fn grow(&mut self, py: Python<'_>) -> PyResult<PyObject> {
        self.stage(py, "grow", None)
    }

    /// Tracks the current attempt's path.
    fn track(&mut self, py: Python<'_>) -> PyResult<PyObject> {
        self.stage(py, "track", None)
    }

    /// Times the current attempt's tracking.
    fn time(&mut self, py: Python<'_>) -> PyResult<PyObject> {
        self.stage(py, "time", None)
    }

    /// Runs the next dynamic stage, which must be `name`.
    fn refine(&mut self, py: Python<'_>, name: String) -> PyResult<PyObject> {
        self.stage(py, "refine", Some(name))
    }

    /// Every stage left and the retry policy: the plan `plan_capture` returns.
    fn finish(&mut self, py: Python<'_>) -> PyResult<PyObject> {
        self.stage(py, "finish", None)
    }

    /// The current attempt's outputs so far.
    fn view(&self, py: Python<'_>) -> PyResult<PyObject> {
        let v = self.session.with_dependent(|_, run| run.view());
        Ok(to_python(py, &v)?.unbind())
    }

    /// The dynamic stages of the run's `optimization.policy`, in order.
    #[getter]
    fn dynamic_stages(&self) -> Vec<&'static str> {
        self.session
            .with_dependent(|_, run| run.dynamic_stages())
    }
}

/// `CaptureVariants(spec_json)`: a context whose attempts' trees are grown once and shared by
/// every `plan(variant_json)` (same problem, options differing only after the tree).
#[pyclass(module = "freefloat._core")]
pub struct CaptureVariants {
    branches: Branches,
}

#[pymethods]
impl CaptureVariants {
    #[new]
    fn new(py: Python<'_>, spec_json: &str) -> PyResult<Self> {
        let ctx = context(py, "CaptureVariants", spec_json)?;
        Ok(CaptureVariants {
            branches: Branches::new(ctx, |_| TreeCache::default()),
        })
    }

    /// Plans the variant `variant_json` (the same capture file with other `tracking`,
    /// `optimization`, `time_law` or `simulation` sections), reusing the trees grown so far.
    fn plan(&self, py: Python<'_>, variant_json: &str) -> PyResult<PyObject> {
        let text = variant_json.to_string();
        let branches = &self.branches;
        let plan = py
            .allow_threads(|| {
                no_panic("CaptureVariants.plan", || {
                    let (problem, options) = read_capture(&text)?;
                    branches.with_dependent(|ctx, trees| {
                        if problem != *ctx.problem() {
                            return Err(freefloat::Error::invalid(
                                "variant",
                                "another capture problem",
                                "the problem the CaptureVariants was built with (variants differ in options only)",
                            ));
                        }
                        CaptureRun::branch(ctx, options)?.finish_with(trees)
                    })
                })
            })
            .map_err(to_py)?;
        Ok(to_python(py, &plan)?.unbind())
    }
}

/// Registers the stage classes on the native module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<CaptureProblem>()?;
    m.add_class::<CaptureVariants>()?;
    Ok(())
}
