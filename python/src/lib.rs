//! `kane_vbi._core`: the library's calls for Python. Documents cross as the JSON text that the
//! command line prints (`ScenarioRun::to_json`, `LinearVehicle::to_json_document`), so a Python
//! caller reads exactly what `vbi ... --json` writes; the `kane_vbi` package around this module
//! turns them into dicts and numpy arrays. Errors become Python exceptions of the command
//! line's three kinds (its exit codes 2, 3 and 1) carrying its message, causes joined.

#![forbid(unsafe_code)]

use std::path::{Path, PathBuf};

use kane_core::StaticLoads;
use pyo3::create_exception;
use pyo3::exceptions::{PyArithmeticError, PyOSError, PyValueError};
use pyo3::prelude::*;
use serde::de::DeserializeOwned;
use vbi_solver::crossing::coupling::CoupledSystem;
use vbi_solver::crossing::history::{History, Layout, Observer, Sample, Unobserved};
use vbi_solver::crossing::integrate::{
    self, FastStepper, IntegrationError, Newmark, Stepper, check_parameters, default_dt,
};
use vbi_solver::crossing::load_sharing::{LoadSharing, axle_sets};
use vbi_solver::crossing::response::{MidspanProbes, StaticMethod, static_peaks};
use vbi_solver::crossing::scenario::{RunError, Scenario, ScenarioError, ScenarioRun};
use vbi_solver::files::{FileError, MAX_DESCRIPTION_BYTES, read_text};
use vbi_solver::study::Study;
use vbi_solver::study::sweep::{SweepError, SweepOptions, resolve_vehicle, sweep};

create_exception!(
    kane_vbi,
    InputError,
    PyValueError,
    "Bad input: a vehicle, scenario, study, option or input file (exit 2 of `vbi`)."
);
create_exception!(
    kane_vbi,
    NumericalError,
    PyArithmeticError,
    "A numerical failure: an unstable or non-finite integration, a failed case (exit 3 of `vbi`)."
);
create_exception!(
    kane_vbi,
    OutputError,
    PyOSError,
    "An output that cannot be written (exit 1 of `vbi`)."
);

/// The three kinds of failure of the command line, by exit code.
#[derive(Clone, Copy)]
enum Kind {
    Input,
    Numerical,
    Output,
}

/// `e` as the exception of `kind`, its message as `vbi` prints it after `error: `: the error,
/// then each cause on a line of its own after `  caused by: `.
fn raise(kind: Kind, e: &dyn std::error::Error) -> PyErr {
    let mut msg = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        msg += &format!("\n  caused by: {c}");
        cause = c.source();
    }
    match kind {
        Kind::Input => InputError::new_err(msg),
        Kind::Numerical => NumericalError::new_err(msg),
        Kind::Output => OutputError::new_err(msg),
    }
}

fn file_error(e: FileError) -> PyErr {
    let kind = if e.is_input() {
        Kind::Input
    } else {
        Kind::Output
    };
    raise(kind, &e)
}

fn integration_error(e: &IntegrationError) -> PyErr {
    match e {
        IntegrationError::Parameter { .. } => raise(Kind::Input, e),
        _ => raise(Kind::Numerical, e),
    }
}

fn run_error(e: RunError) -> PyErr {
    match &e {
        RunError::Scenario(_) => raise(Kind::Input, &e),
        RunError::Integration(i) => integration_error(i),
        RunError::History(_) => raise(Kind::Output, &e),
    }
}

fn sweep_error(e: SweepError) -> PyErr {
    let kind = match &e {
        SweepError::Case { .. } | SweepError::Failed { .. } => Kind::Numerical,
        SweepError::Io(_) | SweepError::Busy { .. } => Kind::Output,
        SweepError::File(f) if !f.is_input() => Kind::Output,
        _ => Kind::Input,
    };
    raise(kind, &e)
}

/// A document given as JSON text (a Python dict through `json.dumps`), refused as its RON form
/// would be: unknown fields, wrong types, each naming the field, as "scenario: field `spans`:
/// invalid type ...".
fn from_json<T: DeserializeOwned>(text: &str, what: &str) -> PyResult<T> {
    let mut de = serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(&mut de)
        .map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner();
            // The position is in the JSON text the package made, not in anything the caller
            // wrote: the field path says where.
            let inner = inner.to_string();
            let inner = inner
                .rsplit_once(" at line ")
                .map_or(inner.as_str(), |(head, _)| head);
            match path.as_str() {
                "" | "." => format!("{what}: {inner}"),
                _ => format!("{what}: field `{path}`: {inner}"),
            }
        })
        .map_err(InputError::new_err)
}

/// The text of the RON file at `path`, read as the command line reads its inputs.
fn read_ron(path: &str, what: &'static str) -> PyResult<String> {
    read_text(Path::new(path), what, MAX_DESCRIPTION_BYTES).map_err(file_error)
}

/// The scenario of a JSON document (a dict) or of a RON file, validated as `vbi run` does.
fn scenario(json: Option<&str>, path: Option<&str>) -> PyResult<Scenario> {
    let s = match (json, path) {
        (Some(text), None) => from_json::<Scenario>(text, "scenario")?,
        (None, Some(p)) => {
            Scenario::from_ron(&read_ron(p, "scenario")?).map_err(|e| raise(Kind::Input, &e))?
        }
        _ => unreachable!("the Python side passes exactly one"),
    };
    s.validate().map_err(|e| raise(Kind::Input, &e))?;
    Ok(s)
}

fn static_loads(choice: Option<&str>) -> PyResult<Option<StaticLoads>> {
    choice
        .map(|c| {
            c.parse::<StaticLoads>()
                .map_err(|e| InputError::new_err(format!("static_loads: {e}")))
        })
        .transpose()
}

/// `vbi vehicle matrices SPEC --json [--static-loads ...]`: the JSON text.
#[pyfunction]
#[pyo3(signature = (spec, static_loads=None))]
fn vehicle_matrices(py: Python<'_>, spec: &str, static_loads: Option<&str>) -> PyResult<String> {
    let loads = self::static_loads(static_loads)?;
    let lv = py
        .detach(|| vbi_solver::vehicle::linear(spec, loads))
        .map_err(|e| raise(Kind::Input, &e))?;
    serde_json::to_string(&lv.to_json_document()).map_err(|e| OutputError::new_err(e.to_string()))
}

/// Time histories in memory: time, then per span moment, deflection and acceleration, per
/// tyre its force, per vehicle DOF its displacement, the tyre and DOF names, and the columns
/// of the sections and support reactions (`sections_m`) with their names.
type Histories = (
    Vec<f64>,
    Vec<Vec<f64>>,
    Vec<Vec<f64>>,
    Vec<Vec<f64>>,
    Vec<Vec<f64>>,
    Vec<Vec<f64>>,
    Vec<String>,
    Vec<String>,
    Vec<Vec<f64>>,
    Vec<String>,
);

/// The load sharing of the scenario's vehicle's axle groups, as `vbi run --load-sharing`
/// measures it: refused, with its message, when several vehicles run.
fn load_sharing(s: &Scenario) -> PyResult<LoadSharing> {
    if s.traffic_count() > 1 {
        return Err(InputError::new_err(
            "load_sharing measures one vehicle's axle groups; the scenario runs several \
             (`traffic` or `platoon`): run the vehicle alone",
        ));
    }
    let d = vbi_solver::vehicle::description(&s.vehicle)
        .map_err(|e| run_error(RunError::from(ScenarioError::from(e))))?;
    Ok(LoadSharing::new(axle_sets(&d)))
}

/// An observer and, beside it, the load sharing of the vehicle's groups.
struct Sharing<O> {
    inner: O,
    sharing: LoadSharing,
}

impl<O: Observer> Sharing<O> {
    /// Run `s` watched by `self`: the run with the load sharing, and the inner observer.
    fn run(mut self, py: Python<'_>, s: &Scenario) -> (Result<ScenarioRun, RunError>, O)
    where
        O: Send,
    {
        let r = py.detach(|| s.run_observed(&mut self));
        let groups = self.sharing.result();
        (r.map(|r| r.with_load_sharing(groups)), self.inner)
    }
}

impl<O: Observer> Observer for Sharing<O> {
    fn records(&self) -> bool {
        true
    }

    fn begin(&mut self, layout: &Layout) -> std::io::Result<()> {
        self.sharing.begin(layout)?;
        self.inner.begin(layout)
    }

    fn sample(&mut self, s: &Sample<'_>) -> std::io::Result<()> {
        self.sharing.sample(s)?;
        self.inner.sample(s)
    }

    fn progress(&mut self, step: usize, steps: usize) {
        self.inner.progress(step, steps);
    }
}

/// `vbi run --json`: the JSON text of the run, and its time histories when asked. With an
/// `observer` (a Python callable) every event of the crossing is handed to it as a dict
/// ([`PyObserver`]); an exception it raises ends the run and propagates. With
/// `load_sharing`, the document has the `load_sharing` of `vbi run --load-sharing --json`.
#[pyfunction]
#[pyo3(signature = (json=None, path=None, history=false, observer=None, load_sharing=false))]
fn run(
    py: Python<'_>,
    json: Option<&str>,
    path: Option<&str>,
    history: bool,
    observer: Option<Py<PyAny>>,
    load_sharing: bool,
) -> PyResult<(String, Option<Histories>)> {
    let s = scenario(json, path)?;
    let sharing = match load_sharing {
        true => Some(self::load_sharing(&s)?),
        false => None,
    };
    let mut r = match (observer, sharing) {
        (None, None) => py.detach(|| s.run(history)).map_err(run_error)?,
        (None, Some(sharing)) if history => {
            let inner = History::default();
            let (r, h) = Sharing { inner, sharing }.run(py, &s);
            let mut r = r.map_err(run_error)?;
            r.crossing.history = Some(h);
            r
        }
        (None, Some(sharing)) => {
            let inner = Unobserved;
            Sharing { inner, sharing }
                .run(py, &s)
                .0
                .map_err(run_error)?
        }
        (Some(callback), sharing) => {
            let obs = PyObserver {
                callback,
                history: history.then(History::default),
                raised: None,
            };
            let (r, mut obs) = match sharing {
                Some(sharing) => Sharing {
                    inner: obs,
                    sharing,
                }
                .run(py, &s),
                None => {
                    let mut obs = obs;
                    (py.detach(|| s.run_observed(&mut obs)), obs)
                }
            };
            if let Some(e) = obs.raised.take() {
                return Err(e);
            }
            let mut r = r.map_err(run_error)?;
            r.crossing.history = obs.history;
            r
        }
    };
    let h = r.crossing.history.take().map(|h| {
        (
            h.time,
            h.moment,
            h.deflection,
            h.acceleration,
            h.tyre_force,
            h.vehicle,
            h.tyre_names,
            h.vehicle_names,
            h.sections,
            h.section_names,
        )
    });
    Ok((r.to_json().to_string(), h))
}

/// The crossing's [`Observer`] calling back into Python: `{"event": "begin", ...}` when a
/// recorded run starts (again when the step check repeats it at a finer step), `"sample"` for
/// every instant of it, `"progress"` every [`PROGRESS_EVERY`] steps of every run. It always
/// records, so that the first exception of the callback (kept in `raised`) ends the run at the
/// next instant: spans are then not retired early, which changes no result (retirement is
/// exact) but costs time on long viaducts.
///
/// [`PROGRESS_EVERY`]: vbi_solver::crossing::history::PROGRESS_EVERY
struct PyObserver {
    callback: Py<PyAny>,
    /// The in-memory history as well, when `history=True`.
    history: Option<History>,
    raised: Option<PyErr>,
}

impl PyObserver {
    /// Call back with the event `fill` writes; the first exception is kept and ends the run.
    fn call(
        &mut self,
        fill: impl FnOnce(&Bound<'_, pyo3::types::PyDict>) -> PyResult<()>,
    ) -> std::io::Result<()> {
        if self.raised.is_none() {
            let r = Python::attach(|py| {
                let d = pyo3::types::PyDict::new(py);
                fill(&d)?;
                self.callback.call1(py, (d,)).map(drop)
            });
            self.raised = r.err();
        }
        match self.raised {
            Some(_) => Err(std::io::Error::other("the observer raised an exception")),
            None => Ok(()),
        }
    }
}

impl Observer for PyObserver {
    fn records(&self) -> bool {
        true
    }

    fn begin(&mut self, layout: &Layout) -> std::io::Result<()> {
        if let Some(h) = &mut self.history {
            h.begin(layout)?;
        }
        self.call(|d| {
            d.set_item("event", "begin")?;
            d.set_item("spans", layout.spans)?;
            d.set_item("tyres", &layout.tyre_names)?;
            d.set_item("dofs", &layout.vehicle_names)?;
            d.set_item("sections", &layout.sections)
        })
    }

    fn sample(&mut self, s: &Sample<'_>) -> std::io::Result<()> {
        if let Some(h) = &mut self.history {
            h.sample(s)?;
        }
        self.call(|d| {
            d.set_item("event", "sample")?;
            d.set_item("time", s.time)?;
            d.set_item(
                "moment",
                s.midspan.iter().map(|m| m.moment).collect::<Vec<_>>(),
            )?;
            d.set_item(
                "deflection",
                s.midspan.iter().map(|m| m.deflection).collect::<Vec<_>>(),
            )?;
            d.set_item(
                "acceleration",
                s.midspan.iter().map(|m| m.acceleration).collect::<Vec<_>>(),
            )?;
            d.set_item("tyre_forces", s.tyre_forces)?;
            d.set_item("vehicle", s.vehicle)?;
            d.set_item("sections", s.sections)
        })
    }

    fn progress(&mut self, step: usize, steps: usize) {
        // An exception here is kept by `call` and ends the run at its next sample.
        let _ = self.call(|d| {
            d.set_item("event", "progress")?;
            d.set_item("step", step)?;
            d.set_item("steps", steps)
        });
    }
}

/// `vbi sweep`: the study (JSON or RON file) run into the CSV `out` with the library's file
/// rules (resumed, locked, replaced atomically); the report as JSON text.
#[pyfunction]
#[pyo3(signature = (out, json=None, path=None, threads=None, keep_going=false))]
fn run_sweep(
    py: Python<'_>,
    out: PathBuf,
    json: Option<&str>,
    path: Option<&str>,
    threads: Option<usize>,
    keep_going: bool,
) -> PyResult<String> {
    let study = match (json, path) {
        (Some(text), None) => from_json::<Study>(text, "study")?,
        (None, Some(p)) => {
            Study::from_ron(&read_ron(p, "study")?).map_err(|e| raise(Kind::Input, &e))?
        }
        _ => unreachable!("the Python side passes exactly one"),
    };
    study.count().map_err(|e| raise(Kind::Input, &e))?;
    let opts = SweepOptions {
        out: out.clone(),
        threads,
        keep_going,
        ..SweepOptions::default()
    };
    let r = py
        .detach(|| sweep(&study, &opts, &resolve_vehicle))
        .map_err(sweep_error)?;
    if r.failed > 0 {
        return Err(sweep_error(SweepError::Failed {
            failed: r.failed,
            path: out.display().to_string(),
        }));
    }
    Ok(serde_json::json!({
        "cases": r.cases,
        "resumed": r.resumed,
        "computed": r.computed,
        "crossings": r.crossings,
        "steps": r.steps,
        "rejected_rows": r.rejected_rows,
        "complete": r.complete,
        "lifted_cases": r.lifted_cases,
        "step_failed_cases": r.step_failed_cases,
        "warnings": r.warnings.iter().map(|w| w.to_string()).collect::<Vec<_>>(),
    })
    .to_string())
}

self_cell::self_cell!(
    /// A coupled system and the stepper that borrows it, owned together (a Python object
    /// cannot hold a borrow): `self_cell` keeps the system in place for as long as the stepper
    /// lives, without `unsafe` here.
    struct SteppedSystem {
        owner: CoupledSystem,
        #[covariant]
        dependent: FastStepper,
    }
);

/// A scenario's coupled system and a Newmark stepper over it, for a loop of the caller's own:
/// one `step()` at a time, the state read between steps.
#[pyclass(unsendable)]
struct Crossing {
    cell: SteppedSystem,
    probes: MidspanProbes,
    static_method: StaticMethod,
    steps: usize,
}

#[pymethods]
impl Crossing {
    #[new]
    #[pyo3(signature = (json=None, path=None))]
    fn new(json: Option<&str>, path: Option<&str>) -> PyResult<Crossing> {
        let s = scenario(json, path)?;
        let system = s.system().map_err(|e| raise(Kind::Input, &e))?;
        let nm = Newmark {
            beta: s.beta,
            gamma: s.gamma,
        };
        let dt = s.dt_s.unwrap_or_else(|| default_dt(&system));
        check_parameters(&system, &nm, dt).map_err(|e| integration_error(&e))?;
        let probes = MidspanProbes::new(&system, s.static_method);
        let steps = (system.duration() / dt).ceil() as usize;
        let cell = SteppedSystem::try_new(system, |sys| FastStepper::new(sys, nm, dt))
            .map_err(|e| integration_error(&e))?;
        Ok(Crossing {
            cell,
            probes,
            static_method: s.static_method,
            steps,
        })
    }

    /// Time step, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.cell.borrow_dependent().dt()
    }

    /// Steps from the start until the last tyre has left the viaduct.
    #[getter]
    fn steps(&self) -> usize {
        self.steps
    }

    /// Vehicle DOF names (the first entries of `u`, `v`, `a`).
    #[getter]
    fn dofs(&self) -> Vec<String> {
        self.cell.borrow_owner().vehicle.dofs.clone()
    }

    /// Tyre (axle) names, front to rear.
    #[getter]
    fn tyres(&self) -> Vec<String> {
        self.cell
            .borrow_owner()
            .vehicle
            .tyres
            .iter()
            .map(|c| c.axle.clone())
            .collect()
    }

    /// Number of spans.
    #[getter]
    fn spans(&self) -> usize {
        self.cell.borrow_owner().viaduct.len()
    }

    /// Advance one time step.
    fn step(&mut self) -> PyResult<()> {
        self.cell
            .with_dependent_mut(|_, stepper| stepper.step())
            .map_err(|e| integration_error(&e))
    }

    /// The state now: time, step, `u`, `v`, `a` (vehicle DOFs then modal coordinates of every
    /// span), tyre forces and positions, which spans are active, and the midspan moment,
    /// deflection and acceleration of every span (zero on a span not yet reached).
    fn state<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
        let st = self.cell.borrow_dependent().state();
        let ns = self.cell.borrow_owner().viaduct.len();
        let mid: Vec<_> = (0..ns)
            .map(|k| {
                if st.span_active[k] {
                    self.probes.eval(k, &st)
                } else {
                    Default::default()
                }
            })
            .collect();
        let d = pyo3::types::PyDict::new(py);
        d.set_item("time", st.time)?;
        d.set_item("step", st.step)?;
        d.set_item("u", st.u)?;
        d.set_item("v", st.v)?;
        d.set_item("a", st.a)?;
        d.set_item("tyre_forces", st.tyre_forces)?;
        d.set_item("tyre_x", st.tyre_x)?;
        let on: Vec<Option<usize>> = st
            .tyre_span
            .iter()
            .map(|&k| (k != integrate::OFF_BRIDGE).then_some(k))
            .collect();
        d.set_item("tyre_span", on)?;
        d.set_item("span_active", st.span_active)?;
        d.set_item("moment", mid.iter().map(|m| m.moment).collect::<Vec<_>>())?;
        d.set_item(
            "deflection",
            mid.iter().map(|m| m.deflection).collect::<Vec<_>>(),
        )?;
        d.set_item(
            "acceleration",
            mid.iter().map(|m| m.acceleration).collect::<Vec<_>>(),
        )?;
        Ok(d)
    }

    /// The largest static midspan moment (N m) and deflection (m) of every span as the vehicle
    /// crosses it: the denominators of its DAFs.
    fn static_peaks(&self) -> Vec<(f64, f64)> {
        (0..self.cell.borrow_owner().viaduct.len())
            .map(|k| static_peaks(self.cell.borrow_owner(), k, self.static_method))
            .collect()
    }
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("NumericalError", py.get_type::<NumericalError>())?;
    m.add("OutputError", py.get_type::<OutputError>())?;
    m.add_function(wrap_pyfunction!(vehicle_matrices, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(run_sweep, m)?)?;
    m.add_class::<Crossing>()?;
    Ok(())
}
