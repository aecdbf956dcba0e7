//! `tiresweep._tiresweep`: the compiled half of the Python package.
//!
//! Every number comes from the library crate (`tiresweep`): this module
//! converts arguments (numpy arrays, dicts, parameter files) into the
//! library's types, calls it and converts the results back. It computes
//! nothing of its own. The Python package around it (`tiresweep/`) holds the
//! documented classes, the result containers and the type stubs.
//!
//! Long calls release the GIL and run on the calling thread (the library's
//! rayon pool does the parallel work). The binding cuts frequency grids
//! into pieces of about [`PIECE_PAIRS`] mode-bin pairs and, between pieces,
//! takes the GIL back to check for signals: Ctrl-C stops the work at the
//! next piece and raises `KeyboardInterrupt`. (Work on a thread of its own
//! would cost more than it saves: a fresh thread's allocations fault in
//! their pages anew on every call.)

use num_complex::Complex64;
use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::create_exception;
use pyo3::exceptions::{PyFileNotFoundError, PyMemoryError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyTuple};
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::Instant;
use tiresweep::error::{self, Error};
use tiresweep::map::{self, LineModel, LineSynth};
use tiresweep::modal::ModalSet;
use tiresweep::model::plate::Basis;
use tiresweep::model::ring::PressureForm;
use tiresweep::model::{freq_and_loss, plate, ring};
use tiresweep::params::Config;
use tiresweep::problem::{self, Model, Order, Problem};
use tiresweep::sweep::cpu::{self, CpuBackend};
use tiresweep::sweep::gpu::{
    AdapterRequest, GpuBackend, GpuError as LibGpuError, Options, Precision,
};
use tiresweep::sweep::Backend;
use tiresweep::truncation::{self, Grid, OCTAVES_HZ};

type C = Complex64;

create_exception!(
    _tiresweep,
    GpuError,
    PyRuntimeError,
    "The GPU backend is missing or failed (no adapter, no SHADER_F64, device or pipeline errors)."
);

/// Mode-bin pairs per piece of a long evaluation: about 0.2 s on two CPU
/// cores, so that Ctrl-C is felt at once while pieces stay large enough
/// that their boundaries (a pass of rayon each) cost nothing measurable.
const PIECE_PAIRS: usize = 500_000_000;

// ---------------------------------------------------------------------------
// Errors

/// Why a call failed, on the worker side (no Python object there).
enum Fail {
    /// The library's error.
    Lib(Error),
    /// Ctrl-C (or another signal handler raising) while the work ran.
    Interrupted(PyErr),
}

impl From<Error> for Fail {
    fn from(e: Error) -> Self {
        Fail::Lib(e)
    }
}

/// The Python exception of a library error: `ValueError` for bad
/// parameters and inputs, `MemoryError` for problems too large for this
/// machine, `GpuError` (a `RuntimeError`) for the GPU. The message is the
/// library's.
fn lib_err(e: Error) -> PyErr {
    let msg = e.to_string();
    match e {
        Error::InvalidParameter { .. } | Error::File { .. } => PyValueError::new_err(msg),
        Error::TooLarge { .. } => PyMemoryError::new_err(msg),
        Error::Gpu(LibGpuError::F32Only { .. }) => PyValueError::new_err(msg),
        Error::Gpu(_) => GpuError::new_err(msg),
    }
}

fn fail_err(f: Fail) -> PyErr {
    match f {
        Fail::Lib(e) => lib_err(e),
        Fail::Interrupted(e) => e,
    }
}

fn invalid(name: &str, value: impl std::fmt::Display, reason: &str) -> PyErr {
    lib_err(error::invalid(name, value, reason))
}

// ---------------------------------------------------------------------------
// Running with the GIL released, interruptibly

/// The signal check between pieces of work.
struct Cancel;

impl Cancel {
    /// Takes the GIL back for a moment and runs Python's signal handlers
    /// (only the main thread runs them; elsewhere this is a no-op): Ctrl-C
    /// raises `KeyboardInterrupt` here, and the work stops.
    fn check(&self) -> Result<(), Fail> {
        Python::attach(|py| py.check_signals()).map_err(Fail::Interrupted)
    }
}

/// Runs `work` on the calling thread with the GIL released. The work calls
/// [`Cancel::check`] between its pieces, which takes the GIL back to check
/// for signals; a panic becomes a `RuntimeError`.
fn run_detached<T, F>(py: Python<'_>, work: F) -> PyResult<T>
where
    T: Send,
    F: FnOnce(&Cancel) -> Result<T, Fail> + Send,
{
    let out =
        py.detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| work(&Cancel))));
    match out {
        Ok(r) => r.map_err(fail_err),
        Err(p) => {
            let what = p
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            Err(PyRuntimeError::new_err(format!(
                "internal error in tiresweep: {what}"
            )))
        }
    }
}

/// Bins per piece for a set of `n_modes` terms.
fn piece_bins(n_modes: usize) -> usize {
    (PIECE_PAIRS / n_modes.max(1))
        .clamp(64, 1 << 20)
        .next_multiple_of(32)
}

// ---------------------------------------------------------------------------
// Backends

/// `backend=`: where the modal sums run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Choice {
    /// A hardware GPU adapter when there is one, else the CPU.
    Auto,
    /// The f64 CPU reference.
    Cpu,
    /// Any GPU adapter (software ones included); an error without one.
    Gpu,
}

#[derive(Debug, Clone, Copy)]
struct Engine {
    choice: Choice,
    precision: Precision,
}

fn parse_engine(backend: &str, precision: &str) -> PyResult<Engine> {
    let choice = match backend {
        "auto" => Choice::Auto,
        "cpu" => Choice::Cpu,
        "gpu" => Choice::Gpu,
        _ => {
            return Err(invalid(
                "backend",
                format!("{backend:?}"),
                "must be \"auto\", \"cpu\" or \"gpu\"",
            ))
        }
    };
    let precision = match precision {
        "f32" => Precision::F32,
        "f64" => Precision::F64,
        _ => {
            return Err(invalid(
                "precision",
                format!("{precision:?}"),
                "must be \"f32\" or \"f64\"",
            ))
        }
    };
    Ok(Engine { choice, precision })
}

/// Opened GPU backends, kept for the life of the process (opening a device
/// and compiling the kernels takes a while): one per (hardware only,
/// precision) request, or the reason there is none.
type Slot = Mutex<Option<Result<GpuBackend, LibGpuError>>>;
static GPU_SLOTS: [Slot; 4] = [
    Mutex::new(None),
    Mutex::new(None),
    Mutex::new(None),
    Mutex::new(None),
];

fn open_gpu(hardware_only: bool, precision: Precision) -> Result<GpuBackend, LibGpuError> {
    let opts = Options {
        precision,
        host_budget_bytes: Some(tiresweep::budget::memory_limit_bytes()),
        ..Options::default()
    };
    match GpuBackend::open(
        AdapterRequest {
            hardware_only,
            precision,
        },
        opts,
    ) {
        Ok(b) => Ok(b),
        Err(Error::Gpu(g)) => Err(g),
        Err(other) => Err(LibGpuError::RequestDevice {
            adapter: "(none)".into(),
            reason: other.to_string(),
        }),
    }
}

/// Runs `f` on the backend `engine` names: the CPU, or a cached GPU
/// backend (locked for the call). `auto` takes a hardware adapter when one
/// runs the precision, else the CPU; a misspelt `WGPU_BACKEND` is an error
/// there too, as on the command line.
fn with_backend<T>(
    engine: Engine,
    f: impl FnOnce(&mut dyn Backend) -> Result<T, Fail>,
) -> Result<T, Fail> {
    if engine.choice == Choice::Cpu {
        return f(&mut CpuBackend);
    }
    let hardware_only = engine.choice == Choice::Auto;
    let idx = 2 * usize::from(hardware_only) + usize::from(engine.precision == Precision::F64);
    let mut slot = GPU_SLOTS[idx].lock().unwrap_or_else(|p| p.into_inner());
    if slot.is_none() {
        *slot = Some(open_gpu(hardware_only, engine.precision));
    }
    match slot.as_mut().expect("filled above") {
        Ok(gpu) => f(gpu),
        Err(e @ LibGpuError::UnknownBackend { .. }) => Err(Error::Gpu(e.clone()).into()),
        Err(_) if engine.choice == Choice::Auto => f(&mut CpuBackend),
        Err(e) => Err(Error::Gpu(e.clone()).into()),
    }
}

/// The description of the backend `backend`/`precision` would run on
/// (`cpu-f64 (...)` or `gpu-f32 on <adapter>`), opening it if needed.
#[pyfunction]
#[pyo3(signature = (backend = "auto", precision = "f32"))]
fn backend_info(py: Python<'_>, backend: &str, precision: &str) -> PyResult<String> {
    let engine = parse_engine(backend, precision)?;
    run_detached(py, |_| with_backend(engine, |b| Ok(b.describe())))
}

/// True when a GPU adapter (any kind) runs `precision`; never raises for a
/// missing adapter.
#[pyfunction]
#[pyo3(signature = (precision = "f32"))]
fn gpu_available(py: Python<'_>, precision: &str) -> PyResult<bool> {
    let engine = parse_engine("gpu", precision)?;
    let r = run_detached(py, |_| with_backend(engine, |_| Ok(())));
    match r {
        Ok(()) => Ok(true),
        Err(e) if e.is_instance_of::<GpuError>(py) => Ok(false),
        Err(e) => Err(e),
    }
}

// ---------------------------------------------------------------------------
// Inputs

fn f64s(a: &PyReadonlyArray1<'_, f64>) -> Vec<f64> {
    match a.as_slice() {
        Ok(s) => s.to_vec(),
        Err(_) => a.as_array().iter().copied().collect(),
    }
}

fn c64s(a: &PyReadonlyArray1<'_, C>) -> Vec<C> {
    match a.as_slice() {
        Ok(s) => s.to_vec(),
        Err(_) => a.as_array().iter().copied().collect(),
    }
}

/// Frequencies in Hz: at least one, each finite, `>= 0` and at most
/// [`tiresweep::grid::MAX_FREQ_HZ`], within the memory budget per bin.
fn check_freqs(name: &str, freqs: &[f64]) -> PyResult<()> {
    if freqs.is_empty() {
        return Err(invalid(name, "[]", "needs at least one frequency"));
    }
    for &f in freqs {
        error::non_negative(name, f).map_err(lib_err)?;
        if f > tiresweep::grid::MAX_FREQ_HZ {
            return Err(invalid(
                name,
                error::num(f),
                &format!("must be at most {:e} Hz", tiresweep::grid::MAX_FREQ_HZ),
            ));
        }
    }
    check_bytes(
        &format!("a grid of {} frequency bins and its results", freqs.len()),
        (freqs.len() as u128).checked_mul(tiresweep::grid::BYTES_PER_BIN),
        &format!("the length of {name}"),
    )
}

fn check_bytes(what: &str, needed: Option<u128>, hint: &str) -> PyResult<()> {
    tiresweep::budget::check(what, needed, hint).map_err(lib_err)
}

fn omegas_of(freqs: &[f64]) -> Vec<f64> {
    freqs
        .iter()
        .map(|f| 2.0 * std::f64::consts::PI * f)
        .collect()
}

/// A Python number as a TOML value (bool, int or float: every model
/// parameter is a number).
fn toml_scalar(key: &str, v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Err(invalid(key, v.repr()?, "must be a number"));
    }
    if v.is_instance_of::<PyInt>() {
        return Ok(toml::Value::Integer(v.extract()?));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    // numpy scalars and anything else with __float__.
    if let Ok(x) = v.extract::<f64>() {
        return Ok(toml::Value::Float(x));
    }
    Err(invalid(
        key,
        v.repr().map(|r| r.to_string()).unwrap_or_default(),
        "must be a number",
    ))
}

/// A TOML value as a Python object.
fn toml_to_py<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => s.into_pyobject(py)?.into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(x) => x.into_pyobject(py)?.into_any(),
        toml::Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any(),
        toml::Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        toml::Value::Array(a) => {
            let l = PyList::empty(py);
            for x in a {
                l.append(toml_to_py(py, x)?)?;
            }
            l.into_any()
        }
        toml::Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, x) in t {
                d.set_item(k, toml_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// `m_max` / `n_max` as an [`Order`]: a whole number, `math.inf` or
/// `"inf"`.
fn order_arg(name: &str, v: &Bound<'_, PyAny>) -> PyResult<Order> {
    if v.is_instance_of::<PyBool>() {
        return Err(invalid(
            name,
            v.repr()?,
            "must be a whole number >= 0 or inf",
        ));
    }
    if let Ok(s) = v.extract::<String>() {
        return Order::parse(&s).map_err(|why| invalid(name, format!("{s:?}"), &why));
    }
    if let Ok(n) = v.extract::<i64>() {
        return usize::try_from(n)
            .map(Order::Finite)
            .map_err(|_| invalid(name, n, "must be a whole number >= 0 or inf"));
    }
    if let Ok(x) = v.extract::<f64>() {
        if x == f64::INFINITY {
            return Ok(Order::Exact);
        }
        if x.is_finite() && x >= 0.0 && x.fract() == 0.0 && x < 2f64.powi(53) {
            return Ok(Order::Finite(x as usize));
        }
        return Err(invalid(
            name,
            error::num(x),
            "must be a whole number >= 0 or inf",
        ));
    }
    Err(invalid(
        name,
        v.repr()?,
        "must be a whole number >= 0 or inf",
    ))
}

fn count_arg(name: &str, v: &Bound<'_, PyAny>) -> PyResult<usize> {
    match order_arg(name, v)? {
        Order::Finite(n) => Ok(n),
        Order::Exact => Err(invalid(
            name,
            "inf",
            "must be a whole number (no closed form in this order)",
        )),
    }
}

fn point_arg(name: &str, v: &Bound<'_, PyAny>) -> PyResult<(f64, f64)> {
    v.extract::<(f64, f64)>().map_err(|_| {
        invalid(
            name,
            v.repr().map(|r| r.to_string()).unwrap_or_default(),
            "must be a pair (x_m, y_m)",
        )
    })
}

fn float_arg(name: &str, v: &Bound<'_, PyAny>) -> PyResult<f64> {
    if v.is_instance_of::<PyBool>() {
        return Err(invalid(name, v.repr()?, "must be a number"));
    }
    v.extract::<f64>().map_err(|_| {
        invalid(
            name,
            v.repr().map(|r| r.to_string()).unwrap_or_default(),
            "must be a number",
        )
    })
}

/// An enum of the parameter file from its name, with serde's message.
fn named<T: serde::de::DeserializeOwned>(name: &str, v: &Bound<'_, PyAny>) -> PyResult<T> {
    let s: String = v.extract().map_err(|_| {
        invalid(
            name,
            v.repr().map(|r| r.to_string()).unwrap_or_default(),
            "must be a string",
        )
    })?;
    toml::Value::String(s.clone())
        .try_into::<T>()
        .map_err(|e| invalid(name, format!("{s:?}"), &e.to_string()))
}

/// Which model a call is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Ring,
    Plate,
}

fn kind_arg(model: &str) -> PyResult<Kind> {
    match model {
        "ring" => Ok(Kind::Ring),
        "plate" => Ok(Kind::Plate),
        _ => Err(invalid(
            "model",
            format!("{model:?}"),
            "must be \"ring\" or \"plate\"",
        )),
    }
}

// ---------------------------------------------------------------------------
// The configuration

/// A validated parameter set: the whole parameter file of the library
/// (`tiresweep::params::Config`), of which a `Ring` uses `[ring]`, the ring
/// truncation and the ring points, and a `Plate` the plate's.
#[pyclass(name = "_Config", module = "tiresweep._tiresweep", frozen)]
#[derive(Clone)]
struct PyConfig {
    config: Config,
    source: String,
}

impl PyConfig {
    /// A copy with the call's options (`opts`, a dict) applied and the
    /// result validated as the command line validates its plan.
    fn with(&self, kind: Kind, opts: Option<&Bound<'_, PyDict>>) -> PyResult<Config> {
        let mut c = self.config.clone();
        if let Some(opts) = opts {
            for (k, v) in opts.iter() {
                let key: String = k.extract()?;
                if v.is_none() {
                    continue;
                }
                match (kind, key.as_str()) {
                    (Kind::Plate, "m_max") => c.truncation.plate_m_max = order_arg("m_max", &v)?,
                    (Kind::Plate, "n_max") => {
                        c.truncation.plate_n_max = count_arg("n_max", &v)?;
                    }
                    (Kind::Plate, "basis") => c.truncation.basis = named::<Basis>("basis", &v)?,
                    (Kind::Plate, "drive") => {
                        let (x, y) = point_arg("drive", &v)?;
                        c.points.plate_drive_x_m = x;
                        c.points.plate_drive_y_m = Some(y);
                    }
                    (Kind::Plate, "resp") => {
                        let (x, y) = point_arg("resp", &v)?;
                        c.points.plate_resp_x_m = Some(x);
                        c.points.plate_resp_y_m = Some(y);
                    }
                    (Kind::Ring, "n_max") => c.truncation.ring_n_max = order_arg("n_max", &v)?,
                    (Kind::Ring, "pressure") => {
                        c.truncation.pressure = named::<PressureForm>("pressure", &v)?;
                    }
                    (Kind::Ring, "drive_deg") => {
                        c.points.ring_drive_deg = float_arg("drive_deg", &v)?;
                    }
                    (Kind::Ring, "resp_deg") => {
                        c.points.ring_resp_deg = Some(float_arg("resp_deg", &v)?);
                    }
                    _ => {
                        return Err(invalid(
                            &key,
                            v.repr()?,
                            &format!(
                                "is not an option of the {}",
                                if kind == Kind::Ring { "ring" } else { "plate" }
                            ),
                        ))
                    }
                }
            }
        }
        validate(&c)?;
        Ok(c)
    }
}

/// The checks of the command line's plan that concern the parameters: every
/// value, and the stability of the ring.
fn validate(c: &Config) -> PyResult<()> {
    c.validate().map_err(lib_err)?;
    ring::check_stability(
        &c.ring,
        c.truncation.pressure,
        c.truncation
            .ring_n_max
            .finite_or(usize::MAX)
            .min(ring::STABILITY_ORDERS),
    )
    .map_err(lib_err)
}

fn model_of(c: &Config, kind: Kind) -> Model {
    match kind {
        Kind::Ring => c.ring_model(),
        Kind::Plate => c.plate_model(),
    }
}

/// A parameter of the library as its keyword (see
/// [`tiresweep::error::Spell`]).
fn spell(param: &str) -> String {
    match param {
        "plate_m_max" => "m_max".into(),
        "plate_n_max" | "ring_n_max" => "n_max".into(),
        "y" => "y_m".into(),
        other => other.into(),
    }
}

/// The exact sums run on the CPU in f64 only: `backend="gpu"` with one is
/// refused rather than ignored.
fn refuse_gpu_for_exact(model: &Model, engine: Engine) -> PyResult<()> {
    model
        .check_backend(engine.choice == Choice::Gpu, &spell)
        .map_err(lib_err)
}

/// `Y(ω)` of a problem, piece by piece (a cancellation point between
/// pieces), with the checks of [`Problem::evaluate`].
fn evaluate_problem(
    problem: &Problem,
    backend: &mut dyn Backend,
    omegas: &[f64],
    cancel: &Cancel,
) -> Result<Vec<C>, Fail> {
    // Work per bin in mode-bin pairs: the set's size, or for a closed form
    // about what a bin costs against a pair (the plate: ~0.1 µs per
    // transverse order, the ring: ~0.5 µs).
    let n = match (&problem.set, &problem.model) {
        (Some(s), _) => s.len(),
        (None, Model::Plate(p)) => 512 * p.n_max,
        (None, Model::Ring(_)) => 2048,
    };
    let mut y = Vec::with_capacity(omegas.len());
    for w in omegas.chunks(piece_bins(n)) {
        cancel.check()?;
        y.extend(
            problem
                .evaluate(backend, w, &|_| {})
                .map_err(|e| rebase_bin(e, omegas, w))?,
        );
    }
    Ok(y)
}

/// A non-finite-bin error of a piece, renamed with the bin's index in the
/// whole grid.
fn rebase_bin(e: Error, all: &[f64], piece: &[f64]) -> Error {
    let offset = (piece.as_ptr() as usize - all.as_ptr() as usize) / std::mem::size_of::<f64>();
    match e {
        Error::InvalidParameter {
            name,
            value,
            reason,
        } if offset > 0 && reason.starts_with("is not finite at bin ") => {
            let rest = &reason["is not finite at bin ".len()..];
            let (idx, tail) = rest.split_once(' ').unwrap_or((rest, ""));
            let reason = match idx.parse::<usize>() {
                Ok(i) => format!("is not finite at bin {} {tail}", i + offset),
                Err(_) => reason,
            };
            Error::InvalidParameter {
                name,
                value,
                reason,
            }
        }
        e => e,
    }
}

/// `(poles, residues)` as numpy arrays.
type ComplexPair<'py> = (Bound<'py, PyArray1<C>>, Bound<'py, PyArray1<C>>);

fn c_array<'py>(py: Python<'py>, v: Vec<C>) -> Bound<'py, PyArray1<C>> {
    PyArray1::from_vec(py, v)
}

#[pymethods]
impl PyConfig {
    /// The reference tire (docs/model.md §4).
    #[staticmethod]
    fn reference() -> Self {
        Self {
            config: Config::default(),
            source: "built-in reference tire".into(),
        }
    }

    /// A parameter file (TOML), read through the library's 1 MiB limit;
    /// messages name the file, line, column and key.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        if !path.exists() {
            return Err(PyFileNotFoundError::new_err(format!(
                "parameter file {} does not exist",
                path.display()
            )));
        }
        let config = tiresweep::io::load_config(&path).map_err(lib_err)?;
        validate(&config)?;
        Ok(Self {
            config,
            source: path.display().to_string(),
        })
    }

    /// The reference tire with the keys of `params` (one model's table of
    /// the parameter file: `{"rho_h_kg_m2": 12.0}`) replaced.
    #[staticmethod]
    fn from_params(model: &str, params: &Bound<'_, PyDict>) -> PyResult<Self> {
        kind_arg(model)?;
        let mut table = toml::map::Map::new();
        for (k, v) in params.iter() {
            let key: String = k.extract().map_err(|_| {
                invalid(
                    model,
                    k.repr().map(|r| r.to_string()).unwrap_or_default(),
                    "parameter names must be strings",
                )
            })?;
            let value = toml_scalar(&format!("{model}.{key}"), &v)?;
            table.insert(key, value);
        }
        let mut root = match toml::Value::try_from(Config::default()) {
            Ok(toml::Value::Table(t)) => t,
            _ => unreachable!("a Config serialises to a table"),
        };
        let section = root
            .get_mut(model)
            .and_then(|v| v.as_table_mut())
            .expect("the config has the model's table");
        // Unknown keys must reach serde (deny_unknown_fields): insert them
        // all, then deserialise the whole file.
        for (k, v) in table {
            section.insert(k, v);
        }
        let config: Config =
            toml::Value::Table(root)
                .try_into()
                .map_err(|e: toml::de::Error| {
                    PyValueError::new_err(format!("{model}: {}", e.message().trim_end()))
                })?;
        validate(&config)?;
        Ok(Self {
            config,
            source: "Python dict over the built-in reference tire".into(),
        })
    }

    /// Where the parameters came from.
    #[getter]
    fn source(&self) -> String {
        self.source.clone()
    }

    /// One model's parameters, or the whole file (`model=None`), as a dict.
    #[pyo3(signature = (model = None))]
    fn params<'py>(&self, py: Python<'py>, model: Option<&str>) -> PyResult<Bound<'py, PyAny>> {
        let v = match model {
            None => toml::Value::try_from(&self.config),
            Some(m) => match kind_arg(m)? {
                Kind::Ring => toml::Value::try_from(self.config.ring),
                Kind::Plate => toml::Value::try_from(self.config.plate),
            },
        }
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        toml_to_py(py, &v)
    }

    /// The whole parameter set as parameter-file text.
    fn to_toml(&self) -> PyResult<String> {
        toml::to_string(&self.config).map_err(|e| PyRuntimeError::new_err(e.to_string()))
    }

    /// Metadata of the problem a call with `opts` would build: model,
    /// truncation, drive, response, parameters (the CSV `#` lines).
    #[pyo3(signature = (model, opts = None))]
    fn describe(
        &self,
        model: &str,
        opts: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Vec<(String, String)>> {
        let kind = kind_arg(model)?;
        Ok(model_of(&self.with(kind, opts)?, kind).describe())
    }

    /// The mobility `Y(2πf)` in m/(N s) at `freq_hz` (float64, 1-D),
    /// complex128.
    #[pyo3(signature = (model, freq_hz, opts = None, backend = "auto", precision = "f32"))]
    fn mobility<'py>(
        &self,
        py: Python<'py>,
        model: &str,
        freq_hz: PyReadonlyArray1<'py, f64>,
        opts: Option<&Bound<'py, PyDict>>,
        backend: &str,
        precision: &str,
    ) -> PyResult<Bound<'py, PyArray1<C>>> {
        let kind = kind_arg(model)?;
        let engine = parse_engine(backend, precision)?;
        let c = self.with(kind, opts)?;
        let freqs = f64s(&freq_hz);
        check_freqs("freq_hz", &freqs)?;
        let m = model_of(&c, kind);
        refuse_gpu_for_exact(&m, engine)?;
        let omegas = omegas_of(&freqs);
        let y = run_detached(py, |cancel| {
            let problem = Problem::new(m, tiresweep::budget::memory_limit_bytes())?;
            if problem.set.is_none() {
                return evaluate_problem(&problem, &mut CpuBackend, &omegas, cancel);
            }
            with_backend(engine, |b| evaluate_problem(&problem, b, &omegas, cancel))
        })?;
        Ok(c_array(py, y))
    }

    /// `(poles, residues)` of a finite truncation, complex128: `Λ_r` in
    /// rad²/s², `R_r` in 1/kg.
    #[pyo3(signature = (model, opts = None))]
    fn modal_set<'py>(
        &self,
        py: Python<'py>,
        model: &str,
        opts: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<ComplexPair<'py>> {
        let kind = kind_arg(model)?;
        let c = self.with(kind, opts)?;
        let m = model_of(&c, kind);
        if m.is_exact() {
            let arg = if kind == Kind::Plate {
                "m_max"
            } else {
                "n_max"
            };
            return Err(invalid(
                arg,
                "inf",
                "a modal set is a finite truncation; give a whole number",
            ));
        }
        let problem = run_detached(py, |_| {
            Ok(Problem::new(m, tiresweep::budget::memory_limit_bytes())?)
        })?;
        let set = problem.set.expect("finite truncation");
        let poles: Vec<C> = (0..set.len()).map(|r| set.pole(r)).collect();
        let residues: Vec<C> = (0..set.len()).map(|r| set.residue(r)).collect();
        Ok((c_array(py, poles), c_array(py, residues)))
    }

    /// Natural frequencies (Hz) and loss factors below `fmax_hz`, as the
    /// `modes` command lists them: a dict of arrays `circ_order`,
    /// `trans_order`, `branch`, `freq_hz`, `loss_factor`.
    #[pyo3(signature = (model, fmax_hz = None, opts = None))]
    fn modes<'py>(
        &self,
        py: Python<'py>,
        model: &str,
        fmax_hz: Option<f64>,
        opts: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let kind = kind_arg(model)?;
        let c = self.with(kind, opts)?;
        let fmax = fmax_hz.unwrap_or(c.sweep.fmax_hz);
        error::non_negative("fmax_hz", fmax).map_err(lib_err)?;
        let rows: Vec<(usize, usize, &'static str, f64, f64)> = run_detached(py, |_| {
            Ok(match kind {
                Kind::Ring => ring_rows(&c, fmax),
                Kind::Plate => {
                    plate::modes_below(&c.plate, c.plate_truncation_or(usize::MAX - 1), fmax)
                        .into_iter()
                        .map(|m| {
                            let (f, eta) = freq_and_loss(m.eigenvalue);
                            (m.m, m.n, "-", f, eta)
                        })
                        .collect()
                }
            })
        })?;
        let d = PyDict::new(py);
        d.set_item(
            "circ_order",
            PyArray1::from_vec(py, rows.iter().map(|r| r.0 as i64).collect()),
        )?;
        d.set_item(
            "trans_order",
            PyArray1::from_vec(py, rows.iter().map(|r| r.1 as i64).collect()),
        )?;
        d.set_item("branch", rows.iter().map(|r| r.2).collect::<Vec<_>>())?;
        d.set_item(
            "freq_hz",
            PyArray1::from_vec(py, rows.iter().map(|r| r.3).collect()),
        )?;
        d.set_item(
            "loss_factor",
            PyArray1::from_vec(py, rows.iter().map(|r| r.4).collect()),
        )?;
        Ok(d)
    }

    /// A line map: the mobility along the circumference (plate: at
    /// transverse position `y_m`) for every bin, and its wavenumber
    /// transform, as `map line` computes them.
    #[pyo3(signature = (model, freq_hz, y_m = None, nx = 1024, opts = None, backend = "auto", precision = "f32"))]
    #[allow(clippy::too_many_arguments)]
    fn line_map<'py>(
        &self,
        py: Python<'py>,
        model: &str,
        freq_hz: PyReadonlyArray1<'py, f64>,
        y_m: Option<f64>,
        nx: usize,
        opts: Option<&Bound<'py, PyDict>>,
        backend: &str,
        precision: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let kind = kind_arg(model)?;
        let engine = parse_engine(backend, precision)?;
        let c = self.with(kind, opts)?;
        let freqs = f64s(&freq_hz);
        check_freqs("freq_hz", &freqs)?;
        check_bytes(
            "the FFT plans and one line",
            LineSynth::plan_bytes(nx),
            "nx",
        )?;
        let synth = LineSynth::new(nx).map_err(lib_err)?;
        check_bytes(
            "the line map",
            (freqs.len() as u128).checked_mul(nx as u128 * 32),
            "the length of freq_hz or nx",
        )?;
        let line_kind = match kind {
            Kind::Plate => map::LineKind::Plate,
            Kind::Ring => map::LineKind::Ring,
        };
        let line_model = map::line_model(
            &c,
            line_kind,
            y_m,
            engine.choice == Choice::Gpu,
            true,
            &spell,
        )
        .map_err(lib_err)?
        .expect("built");
        let omegas = omegas_of(&freqs);
        let name = if kind == Kind::Plate { "plate" } else { "ring" };
        let (lines, ks) = run_detached(py, |cancel| {
            let run = |b: &mut dyn Backend| -> Result<(Vec<C>, Vec<C>), Fail> {
                let per_bin = nx * 2 + line_model.orders();
                let chunk = piece_bins(match &line_model {
                    LineModel::Series(s) => s.set.len().max(per_bin),
                    LineModel::ExactPlate { n_max, .. } => n_max * nx * 64,
                    LineModel::ExactRing { .. } => nx * 256,
                });
                let mut ys = Vec::with_capacity(freqs.len() * nx);
                let mut ks = Vec::with_capacity(freqs.len() * nx);
                for (ci, w) in omegas.chunks(chunk).enumerate() {
                    cancel.check()?;
                    for (i, line) in line_model.lines(b, &synth, w)?.into_iter().enumerate() {
                        problem::check_finite(name, &w[i..=i], &line).map_err(|e| {
                            error::invalid(
                                &format!("{name} line map"),
                                format!("bin {}", ci * chunk + i),
                                &e.to_string(),
                            )
                        })?;
                        ks.extend(synth.transform(&line));
                        ys.extend(line);
                    }
                }
                Ok((ys, ks))
            };
            match line_model {
                LineModel::Series(_) => with_backend(engine, run),
                _ => run(&mut CpuBackend),
            }
        })?;
        let bins = freqs.len();
        let period = line_model.period();
        let d = PyDict::new(py);
        d.set_item(
            "y",
            Array2::from_shape_vec((bins, nx), lines)
                .expect("shape")
                .into_pyarray(py),
        )?;
        d.set_item(
            "k",
            Array2::from_shape_vec((bins, nx), ks)
                .expect("shape")
                .into_pyarray(py),
        )?;
        d.set_item("freq_hz", PyArray1::from_vec(py, freqs))?;
        d.set_item("position", PyArray1::from_vec(py, synth.positions(period)))?;
        d.set_item(
            "wavenumber",
            PyArray1::from_vec(py, synth.wavenumbers(period)),
        )?;
        d.set_item("truncation", line_model.describe())?;
        Ok(d)
    }

    /// The plate over the tread: `[freqs, ny, nx]` mobilities at the grid
    /// `x_j = j l_x / nx`, `y_l = l l_y / (ny − 1)`, as `map surface`.
    #[pyo3(signature = (freq_hz, nx = 256, ny = 48, opts = None, backend = "auto", precision = "f32"))]
    #[allow(clippy::too_many_arguments)]
    fn surface_map<'py>(
        &self,
        py: Python<'py>,
        freq_hz: PyReadonlyArray1<'py, f64>,
        nx: usize,
        ny: usize,
        opts: Option<&Bound<'py, PyDict>>,
        backend: &str,
        precision: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let engine = parse_engine(backend, precision)?;
        let c = self.with(Kind::Plate, opts)?;
        let freqs = f64s(&freq_hz);
        check_freqs("freq_hz", &freqs)?;
        let mut sorted = freqs.clone();
        sorted.sort_by(f64::total_cmp);
        if let Some(w) = sorted.windows(2).find(|w| w[0] == w[1]) {
            return Err(invalid(
                "freq_hz",
                w[0],
                "is given twice; each frequency once",
            ));
        }
        if ny < 2 {
            return Err(invalid(
                "ny",
                ny,
                "must be at least 2 points across the tread",
            ));
        }
        check_bytes(
            "the FFT plans and one line",
            LineSynth::plan_bytes(nx),
            "nx",
        )?;
        let synth = LineSynth::new(nx).map_err(lib_err)?;
        let m = model_of(&c, Kind::Plate);
        refuse_gpu_for_exact(&m, engine)?;
        m.check_budget(tiresweep::budget::memory_limit_bytes())
            .map_err(lib_err)?;
        let t = c.plate_truncation_or(0);
        check_bytes(
            "the surfaces of every frequency",
            (freqs.len() as u128).checked_mul((nx as u128) * (ny + t.n_max) as u128 * 16),
            "the length of freq_hz, nx, ny or n_max",
        )?;
        let exact = m.is_exact();
        let (drive, _) = c.plate_points();
        let ys: Vec<f64> = (0..ny)
            .map(|l| c.plate.ly_m * l as f64 / (ny - 1) as f64)
            .collect();
        let xs = synth.positions(c.plate.lx_m);
        let omegas = omegas_of(&freqs);
        let basis = c.truncation.basis;
        let grids = run_detached(py, |cancel| {
            let per_freq = |b: &mut dyn Backend| -> Result<Vec<C>, Fail> {
                let mut out = Vec::with_capacity(freqs.len() * nx * ny);
                if exact || b.is_cpu() {
                    // The separable evaluation, frequency by frequency.
                    for &w in &omegas {
                        cancel.check()?;
                        let g = if exact {
                            map::surface_exact(&c.plate, t.n_max, basis, drive, &xs, &ys, w)?
                        } else {
                            map::surface(&c.plate, t, basis, drive, &synth, &ys, w)
                        };
                        problem::check_finite("plate surface", &vec![w; g.len()], &g)?;
                        out.extend(g);
                    }
                } else {
                    // On the GPU: one line per row through the grouped sums,
                    // each row's modal set uploaded once for every frequency.
                    let mut per: Vec<Vec<C>> = vec![Vec::with_capacity(nx * ny); omegas.len()];
                    for &y in &ys {
                        cancel.check()?;
                        let row = map::plate_series(&c.plate, t, basis, drive, y);
                        let g = row.orders();
                        let sums = b.group_sums(&row.set, &row.offsets, &omegas, &|_| {})?;
                        for (k, &w) in omegas.iter().enumerate() {
                            per[k].extend(synth.line(&row, &sums[k * g..(k + 1) * g], w));
                        }
                    }
                    for (g, &w) in per.iter().zip(&omegas) {
                        problem::check_finite("plate surface", &vec![w; g.len()], g)?;
                    }
                    out.extend(per.into_iter().flatten());
                }
                Ok(out)
            };
            if exact {
                per_freq(&mut CpuBackend)
            } else {
                with_backend(engine, per_freq)
            }
        })?;
        let d = PyDict::new(py);
        d.set_item(
            "y",
            Array3::from_shape_vec((freqs.len(), ny, nx), grids)
                .expect("shape")
                .into_pyarray(py),
        )?;
        d.set_item("freq_hz", PyArray1::from_vec(py, freqs))?;
        d.set_item("x_m", PyArray1::from_vec(py, xs))?;
        d.set_item("y_m", PyArray1::from_vec(py, ys))?;
        Ok(d)
    }

    /// A truncation study of the plate: the mobility of every (M_i, N_j)
    /// of the grid from one pass over the largest truncation's modes, its
    /// level errors against the exact answer (every m, transverse orders
    /// doubled until the reference's own estimated error is below 1 % of the
    /// smallest error in the table), as `truncation` computes them.
    #[pyo3(signature = (freq_hz, ms, ns, opts = None, backend = "auto", precision = "f32"))]
    #[allow(clippy::too_many_arguments)]
    fn truncation<'py>(
        &self,
        py: Python<'py>,
        freq_hz: PyReadonlyArray1<'py, f64>,
        ms: Vec<usize>,
        ns: Vec<usize>,
        opts: Option<&Bound<'py, PyDict>>,
        backend: &str,
        precision: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let engine = parse_engine(backend, precision)?;
        if let Some(o) = opts {
            for k in ["m_max", "n_max"] {
                if o.contains(k)? {
                    return Err(invalid(
                        k,
                        "given",
                        "a truncation study takes its truncations from m and n",
                    ));
                }
            }
        }
        let c = self.with(Kind::Plate, opts)?;
        let freqs = f64s(&freq_hz);
        check_freqs("freq_hz", &freqs)?;
        let grid = Grid::new(ms, ns).map_err(lib_err)?;
        let big = grid.largest();
        let (ni, nj) = (grid.ms.len(), grid.ns.len());
        truncation::check_budget(&grid, freqs.len(), "m or n", "the length of freq_hz")
            .map_err(lib_err)?;
        let omegas = omegas_of(&freqs);
        let (drive, resp) = c.plate_points();
        let basis = c.truncation.basis;
        let bins = freqs.len();
        let (study, exact, target) = run_detached(py, |cancel| {
            let (y, statics) = with_backend(engine, |b| {
                let chunk = piece_bins(big.n_pairs().unwrap_or(1));
                let mut y = vec![C::new(0.0, 0.0); ni * nj * bins];
                let mut statics = Vec::new();
                for (ci, w) in omegas.chunks(chunk).enumerate() {
                    cancel.check()?;
                    let s = truncation::study(b, &c.plate, &grid, basis, drive, resp, w, &|_| {})?;
                    for i in 0..ni {
                        for j in 0..nj {
                            let k = i * nj + j;
                            y[k * bins + ci * chunk..k * bins + ci * chunk + w.len()]
                                .copy_from_slice(s.get(i, j));
                        }
                    }
                    statics = s.statics;
                }
                Ok((y, statics))
            })?;
            cancel.check()?;
            let study = truncation::Study {
                grid: grid.clone(),
                bins,
                y,
                statics,
            };
            let (exact, target) = study.reference(&c.plate, basis, drive, resp, &freqs, &omegas)?;
            Ok((study, exact, target))
        })?;
        let n_oct = OCTAVES_HZ.len();
        let errors = study.errors(&exact, &freqs, &omegas);
        let column =
            |f: &dyn Fn(&truncation::CellError) -> f64| errors.iter().map(f).collect::<Vec<f64>>();
        let octave: Vec<f64> = errors
            .iter()
            .flat_map(|e| e.plain.octave_rms_db.iter().copied())
            .collect();
        let (max_db, rms_db) = (column(&|e| e.plain.max_db), column(&|e| e.plain.rms_db));
        let (max_res, rms_res) = (
            column(&|e| e.residual.max_db),
            column(&|e| e.residual.rms_db),
        );
        let truncation::Study { y, statics, .. } = study;
        let d = PyDict::new(py);
        let a2 = |v: Vec<f64>| Array2::from_shape_vec((ni, nj), v).expect("shape");
        d.set_item(
            "m",
            PyArray1::from_vec(py, grid.ms.iter().map(|&m| m as i64).collect()),
        )?;
        d.set_item(
            "n",
            PyArray1::from_vec(py, grid.ns.iter().map(|&n| n as i64).collect()),
        )?;
        d.set_item("freq_hz", PyArray1::from_vec(py, freqs.clone()))?;
        d.set_item(
            "y",
            Array3::from_shape_vec((ni, nj, bins), y)
                .expect("shape")
                .into_pyarray(py),
        )?;
        d.set_item(
            "statics",
            Array2::from_shape_vec((ni, nj), statics)
                .expect("shape")
                .into_pyarray(py),
        )?;
        d.set_item("reference", PyArray1::from_vec(py, exact.y.clone()))?;
        d.set_item("reference_n_max", exact.n_max)?;
        d.set_item("reference_statics", exact.statics)?;
        d.set_item("reference_est_rms_db", exact.est_rms_db)?;
        d.set_item("target_db", target)?;
        d.set_item("max_db", a2(max_db).into_pyarray(py))?;
        d.set_item("rms_db", a2(rms_db).into_pyarray(py))?;
        d.set_item(
            "octave_rms_db",
            Array3::from_shape_vec((ni, nj, n_oct), octave)
                .expect("shape")
                .into_pyarray(py),
        )?;
        d.set_item("octaves_hz", PyArray1::from_vec(py, OCTAVES_HZ.to_vec()))?;
        d.set_item("max_db_residual", a2(max_res).into_pyarray(py))?;
        d.set_item("rms_db_residual", a2(rms_res).into_pyarray(py))?;
        Ok(d)
    }

    /// The infinite plate's point mobility (docs/model.md §2.1) at
    /// `freq_hz`: undamped (NaN below the foundation's cut-on, where it is
    /// not defined) or with the loss factors (`damped`).
    #[pyo3(signature = (freq_hz, damped = false))]
    fn infinite_plate<'py>(
        &self,
        py: Python<'py>,
        freq_hz: PyReadonlyArray1<'py, f64>,
        damped: bool,
    ) -> PyResult<Bound<'py, PyArray1<C>>> {
        let freqs = f64s(&freq_hz);
        check_freqs("freq_hz", &freqs)?;
        let p = self.config.plate;
        let nan = C::new(f64::NAN, f64::NAN);
        let y = omegas_of(&freqs)
            .into_iter()
            .map(|w| {
                if damped {
                    tiresweep::model::infinite::mobility_damped(&p, w)
                } else {
                    tiresweep::model::infinite::mobility_undamped(&p, w).unwrap_or(nan)
                }
            })
            .collect();
        Ok(c_array(py, y))
    }

    /// The level of the infinite plate in pure bending (no tension, no
    /// foundation), m/(N s): frequency independent (docs/model.md §2.1).
    fn infinite_bending(&self) -> f64 {
        tiresweep::model::infinite::bending_closed_form(&self.config.plate)
    }

    /// Model updating (`tiresweep fit`, docs/model.md §8): the model's
    /// parameters fitted to a measured modal table (`measured_modes`, a CSV
    /// path), a measured FRF (`measured_frf`, a path as `--measured-frf`
    /// takes it) or both, by the library's `fit::fit`, from this model's
    /// values with the bounds of its `[fit.bounds]`. `profile`: profile-
    /// likelihood intervals (`None`: on for a modal table alone). A dict:
    /// `params`, `start`, `se`, `rel_se`, `ci95` (Wald), `profile_ci95`,
    /// `profile_limits`, `profile_points`, `verdict`, `reason`,
    /// `identified`, `flags` (by key), `rule`,
    /// `warnings`, `combinations`, per-mode arrays under `modes`, the FRF
    /// under `frf`, `cost`, `start_cost`, `residuals`, `dof`,
    /// `noise_factor`, `runs`, `seconds`, and `config` (a `_Config` with the
    /// fitted parameters).
    #[pyo3(signature = (model, measured_modes = None, measured_frf = None, free = None, fmin = None, fmax = None, starts = None, noise = false, profile = None, opts = None))]
    #[allow(clippy::too_many_arguments)]
    fn fit<'py>(
        &self,
        py: Python<'py>,
        model: &str,
        measured_modes: Option<PathBuf>,
        measured_frf: Option<String>,
        free: Option<Vec<String>>,
        fmin: Option<f64>,
        fmax: Option<f64>,
        starts: Option<usize>,
        noise: bool,
        profile: Option<bool>,
        opts: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        use tiresweep::fit::{self, FitSpec, FrfTarget, ModalTarget, Noise};
        use tiresweep::io::measured;
        let kind = kind_arg(model)?;
        let c = self.with(kind, opts)?;
        if measured_modes.is_none() && measured_frf.is_none() {
            return Err(invalid(
                "measured_modes",
                "None",
                "fit needs a target: measured_modes, measured_frf, or both",
            ));
        }
        if measured_frf.is_none() {
            for (name, v) in [("fmin", fmin), ("fmax", fmax)] {
                if let Some(v) = v {
                    return Err(invalid(
                        name,
                        error::num(v),
                        "sets the FRF band and needs measured_frf",
                    ));
                }
            }
        }
        let modal = measured_modes
            .map(|path| -> PyResult<ModalTarget> {
                let modes = measured::load_modal_table(&path).map_err(lib_err)?;
                Ok(ModalTarget {
                    modes,
                    source: path.display().to_string(),
                })
            })
            .transpose()?;
        let frf = measured_frf
            .map(|arg| -> PyResult<FrfTarget> {
                let (path, selection) = tiresweep::io::uff::parse_source(&arg).map_err(lib_err)?;
                let frf = measured::load_frf(
                    std::path::Path::new(&path),
                    selection,
                    tiresweep::io::uff::Convert { conjugate: false },
                )
                .map_err(lib_err)?;
                if frf.freqs_hz.is_empty() {
                    return Err(invalid(
                        "measured_frf",
                        format!("{path:?}"),
                        "holds no frequency bin",
                    ));
                }
                Ok(FrfTarget::new(
                    frf.freqs_hz,
                    frf.mobility,
                    None,
                    fmin,
                    fmax,
                    format!("{path} ({})", frf.source),
                ))
            })
            .transpose()?;
        let mut spec = FitSpec::new(model_of(&c, kind), modal, frf);
        spec.free = free.map(|keys| {
            keys.iter()
                .map(|k| k.trim().to_string())
                .filter(|k| !k.is_empty())
                .collect()
        });
        spec.bounds = c.fit.bounds.clone();
        spec.noise = Noise {
            known: noise,
            ..Noise::default()
        };
        spec.starts = starts;
        spec.profile = profile;
        let r = run_detached(py, |cancel| {
            // Every check of the targets, the free set and the bounds first.
            fit::objective(&spec)?;
            cancel.check()?;
            Ok(fit::fit(&spec, &|_| {})?)
        })?;
        let mut fitted = c.clone();
        match r.fitted {
            Model::Ring(p) => fitted.ring = p.params,
            Model::Plate(p) => fitted.plate = p.params,
        }
        let by_key = |f: &dyn Fn(&fit::ParamFit) -> PyResult<Bound<'py, PyAny>>| {
            let d = PyDict::new(py);
            for p in &r.params {
                d.set_item(p.info.key, f(p)?)?;
            }
            PyResult::Ok(d)
        };
        let d = PyDict::new(py);
        d.set_item("model", model)?;
        d.set_item(
            "free",
            r.params.iter().map(|p| p.info.key).collect::<Vec<_>>(),
        )?;
        d.set_item(
            "params",
            by_key(&|p| Ok(p.value.into_pyobject(py)?.into_any()))?,
        )?;
        d.set_item(
            "start",
            by_key(&|p| Ok(p.start.into_pyobject(py)?.into_any()))?,
        )?;
        d.set_item("se", by_key(&|p| Ok(p.se.into_pyobject(py)?.into_any()))?)?;
        d.set_item(
            "rel_se",
            by_key(&|p| Ok(p.rel_se.into_pyobject(py)?.into_any()))?,
        )?;
        d.set_item(
            "ci95",
            by_key(&|p| Ok((p.ci95[0], p.ci95[1]).into_pyobject(py)?.into_any()))?,
        )?;
        d.set_item(
            "bounds",
            by_key(&|p| Ok((p.bounds[0], p.bounds[1]).into_pyobject(py)?.into_any()))?,
        )?;
        d.set_item(
            "units",
            by_key(&|p| Ok(p.info.unit.into_pyobject(py)?.into_any()))?,
        )?;
        d.set_item(
            "identified",
            by_key(&|p| Ok(PyBool::new(py, p.identified()).to_owned().into_any()))?,
        )?;
        d.set_item(
            "flags",
            by_key(&|p| Ok(p.flags.clone().into_pyobject(py)?.into_any()))?,
        )?;
        d.set_item(
            "verdict",
            by_key(&|p| Ok(p.verdict.words().into_pyobject(py)?.into_any()))?,
        )?;
        d.set_item(
            "reason",
            by_key(&|p| Ok(p.reason.clone().into_pyobject(py)?.into_any()))?,
        )?;
        d.set_item(
            "profile_ci95",
            by_key(&|p| match &p.profile {
                Some(pr) => Ok((pr.lower.value(), pr.upper.value())
                    .into_pyobject(py)?
                    .into_any()),
                None => Ok(py.None().into_bound(py)),
            })?,
        )?;
        let limit = |l: fit::Limit| if l.by_data() { "data" } else { "bound" };
        d.set_item(
            "profile_limits",
            by_key(&|p| match &p.profile {
                Some(pr) => Ok((limit(pr.lower), limit(pr.upper))
                    .into_pyobject(py)?
                    .into_any()),
                None => Ok(py.None().into_bound(py)),
            })?,
        )?;
        d.set_item(
            "profile_points",
            by_key(&|p| match &p.profile {
                Some(pr) => {
                    let flat: Vec<f64> = pr.points.iter().flat_map(|q| [q.0, q.1]).collect();
                    Ok(Array2::from_shape_vec((pr.points.len(), 2), flat)
                        .expect("shape")
                        .into_pyarray(py)
                        .into_any())
                }
                None => Ok(py.None().into_bound(py)),
            })?,
        )?;
        d.set_item(
            "profile_threshold",
            by_key(&|p| match &p.profile {
                Some(pr) => Ok(pr.threshold.into_pyobject(py)?.into_any()),
                None => Ok(py.None().into_bound(py)),
            })?,
        )?;
        d.set_item(
            "rule",
            r.rule.words(if r.profiled { "profile" } else { "Wald" }),
        )?;
        d.set_item("profiled", r.profiled)?;
        d.set_item("warnings", r.warnings.clone())?;
        d.set_item(
            "combinations",
            r.combinations
                .iter()
                .map(|k| (k.text.clone(), k.value, k.rel_se))
                .collect::<Vec<_>>(),
        )?;
        let modes = PyDict::new(py);
        let col = |f: &dyn Fn(&fit::ModeFit) -> f64| {
            PyArray1::from_vec(py, r.modes.iter().map(f).collect::<Vec<f64>>())
        };
        modes.set_item(
            "circ_order",
            PyArray1::from_vec(
                py,
                r.modes
                    .iter()
                    .map(|m| m.measured.circ_order as i64)
                    .collect(),
            ),
        )?;
        modes.set_item(
            "trans_order",
            PyArray1::from_vec(
                py,
                r.modes
                    .iter()
                    .map(|m| m.measured.trans_order as i64)
                    .collect(),
            ),
        )?;
        modes.set_item("measured_freq_hz", col(&|m| m.measured.freq_hz))?;
        modes.set_item("measured_loss_factor", col(&|m| m.measured.loss_factor))?;
        modes.set_item("start_freq_hz", col(&|m| m.start.0))?;
        modes.set_item("start_loss_factor", col(&|m| m.start.1))?;
        modes.set_item("freq_hz", col(&|m| m.fitted.0))?;
        modes.set_item("loss_factor", col(&|m| m.fitted.1))?;
        modes.set_item("df_hz", col(&|m| m.df_hz()))?;
        modes.set_item("df_pct", col(&|m| m.df_pct()))?;
        modes.set_item("deta_pts", col(&|m| m.deta_pts()))?;
        d.set_item("modes", modes)?;
        let (rf, mf, re, me) = r.mode_errors();
        d.set_item("mode_errors", (rf, mf, re, me))?;
        match &r.frf {
            None => d.set_item("frf", py.None())?,
            Some(f) => {
                let e = PyDict::new(py);
                e.set_item("freq_hz", PyArray1::from_vec(py, f.freqs_hz.clone()))?;
                e.set_item("measured", c_array(py, f.measured.clone()))?;
                e.set_item("start", c_array(py, f.start.clone()))?;
                e.set_item("fitted", c_array(py, f.fitted.clone()))?;
                e.set_item("weights", PyArray1::from_vec(py, f.weights.clone()))?;
                let errs = f.errors();
                e.set_item(
                    "level_error_db",
                    PyArray1::from_vec(py, errs.iter().map(|x| x.0).collect()),
                )?;
                e.set_item(
                    "phase_error_deg",
                    PyArray1::from_vec(py, errs.iter().map(|x| x.1).collect()),
                )?;
                d.set_item("frf", e)?;
            }
        }
        d.set_item("cost", r.cost)?;
        d.set_item("start_cost", r.start_cost)?;
        d.set_item("residuals", r.residuals)?;
        d.set_item("dof", r.dof)?;
        d.set_item("noise_factor", r.noise_factor)?;
        d.set_item("noise_estimated", r.noise_estimated)?;
        d.set_item("t95", r.t95)?;
        d.set_item("runs", r.runs.len())?;
        d.set_item("seconds", r.seconds)?;
        let (ni, nj) = (r.corr.nrows(), r.corr.ncols());
        let corr: Vec<f64> = (0..ni)
            .flat_map(|i| (0..nj).map(move |j| (i, j)))
            .map(|(i, j)| r.corr[(i, j)])
            .collect();
        d.set_item(
            "corr",
            Array2::from_shape_vec((ni, nj), corr)
                .expect("shape")
                .into_pyarray(py),
        )?;
        d.set_item(
            "config",
            Self {
                config: fitted,
                source: format!("fitted by tiresweep fit from {}", self.source),
            },
        )?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!("_Config(source={:?})", self.source)
    }
}

/// The ring's rows of the `modes` table below `fmax`: every branch of
/// n = 0..n_max (with `inf`, until the flexural branch has passed `fmax`),
/// sorted by frequency.
fn ring_rows(c: &Config, fmax: f64) -> Vec<(usize, usize, &'static str, f64, f64)> {
    let form = c.truncation.pressure;
    let n_last = match c.truncation.ring_n_max {
        Order::Finite(n) => n,
        Order::Exact => (1..1_000_000)
            .find(|&n| freq_and_loss(ring::eigenpairs(&c.ring, form, n)[0].eigenvalue).0 > fmax)
            .unwrap_or(1_000_000),
    };
    let mut rows = Vec::new();
    for n in 0..=n_last {
        for mode in ring::eigenpairs(&c.ring, form, n) {
            let (f, eta) = freq_and_loss(mode.eigenvalue);
            if f <= fmax {
                rows.push((n, 0, mode.branch.name(), f, eta));
            }
        }
    }
    rows.sort_by(|a, b| a.3.total_cmp(&b.3));
    rows
}

// ---------------------------------------------------------------------------
// User modal sets

/// A user's modal set, checked as the engine checks the models' sets: same
/// length, at least one term, every term finite (named by index).
fn user_set(
    poles: &PyReadonlyArray1<'_, C>,
    residues: &PyReadonlyArray1<'_, C>,
) -> PyResult<ModalSet> {
    // Straight from numpy's memory where it is contiguous (the Python layer
    // makes it so), one pass per array of the structure.
    let (pv, rv);
    let poles: &[C] = match poles.as_slice() {
        Ok(s) => s,
        Err(_) => {
            pv = c64s(poles);
            &pv
        }
    };
    let residues: &[C] = match residues.as_slice() {
        Ok(s) => s,
        Err(_) => {
            rv = c64s(residues);
            &rv
        }
    };
    if poles.len() != residues.len() {
        return Err(invalid(
            "residues",
            format!("{} terms", residues.len()),
            &format!("must have as many terms as poles ({})", poles.len()),
        ));
    }
    if poles.is_empty() {
        return Err(invalid("poles", "[]", "needs at least one term"));
    }
    let finite = |c: &C| c.re.is_finite() && c.im.is_finite();
    if let Some(r) = (0..poles.len()).find(|&r| !(finite(&poles[r]) && finite(&residues[r]))) {
        return Err(invalid(
            &format!("term {r}"),
            format!("Lambda = {}, R = {}", poles[r], residues[r]),
            "is not finite",
        ));
    }
    Ok(ModalSet {
        pole_re: poles.iter().map(|c| c.re).collect(),
        pole_im: poles.iter().map(|c| c.im).collect(),
        res_re: residues.iter().map(|c| c.re).collect(),
        res_im: residues.iter().map(|c| c.im).collect(),
    })
}

/// `Σ_r R_r / (Λ_r − ω²)` (`times_i_omega=False`) or
/// `iω Σ_r R_r / (Λ_r − ω²)` (`True`) at the angular frequencies `omega`
/// (rad/s), on `backend`, by the engine's own `evaluate`.
#[pyfunction]
#[pyo3(signature = (poles, residues, omega, backend = "auto", precision = "f32", times_i_omega = false))]
fn modal_sum<'py>(
    py: Python<'py>,
    poles: PyReadonlyArray1<'py, C>,
    residues: PyReadonlyArray1<'py, C>,
    omega: PyReadonlyArray1<'py, f64>,
    backend: &str,
    precision: &str,
    times_i_omega: bool,
) -> PyResult<Bound<'py, PyArray1<C>>> {
    let engine = parse_engine(backend, precision)?;
    let set = user_set(&poles, &residues)?;
    let omegas = f64s(&omega);
    if omegas.is_empty() {
        return Err(invalid("omega", "[]", "needs at least one frequency"));
    }
    let w_max = 2.0 * std::f64::consts::PI * tiresweep::grid::MAX_FREQ_HZ;
    for &w in &omegas {
        error::non_negative("omega", w).map_err(lib_err)?;
        if w > w_max {
            return Err(invalid(
                "omega",
                error::num(w),
                &format!("must be at most {w_max:e} rad/s"),
            ));
        }
    }
    check_bytes(
        &format!("{} bins and their results", omegas.len()),
        (omegas.len() as u128).checked_mul(tiresweep::grid::BYTES_PER_BIN),
        "the length of omega",
    )?;
    if omegas.contains(&0.0) {
        if let Some(r) = (0..set.len()).find(|&r| set.pole(r) == C::new(0.0, 0.0)) {
            return Err(invalid(
                &format!("term {r}"),
                "Lambda = 0",
                "is a rigid-body mode: the sum at omega = 0 is infinite; leave omega = 0 out",
            ));
        }
    }
    let y = run_detached(py, |cancel| {
        let y = with_backend(engine, |b| {
            let mut y = Vec::with_capacity(omegas.len());
            for w in omegas.chunks(piece_bins(set.len())) {
                cancel.check()?;
                y.extend(b.evaluate(&set, w, &|_| {})?);
            }
            Ok(y)
        })?;
        problem::check_finite("modal sum", &omegas, &y)?;
        if times_i_omega {
            return Ok(y);
        }
        // Undo the engine's factor iω; at ω = 0, the static sum Σ R/Λ
        // (f64, CPU).
        let statics = if omegas.contains(&0.0) {
            cpu::group_sums(&set, &[0, set.len()], &[0.0], &|_| {})[0]
        } else {
            C::new(0.0, 0.0)
        };
        Ok(y.iter()
            .zip(&omegas)
            .map(|(v, &w)| {
                if w == 0.0 {
                    statics
                } else {
                    v / C::new(0.0, w)
                }
            })
            .collect())
    })?;
    Ok(c_array(py, y))
}

// ---------------------------------------------------------------------------
// Odds and ends

/// The default parameter file, the reference tire, units in comments.
#[pyfunction]
fn default_toml() -> String {
    tiresweep::params::default_toml()
}

/// Times the library alone, in Rust with no Python between the
/// repetitions, on the plate's modal set of `n_modes` terms (n = 1..40,
/// m = 0..n_modes/40 − 1) over `n_bins` bins from 0 to 2000 Hz on the CPU
/// backend; returns the seconds of each of `reps` repetitions. `what`:
/// `"problem"` times `Problem::new` + `Problem::evaluate` (what
/// `Plate().mobility(...)` runs), `"set"` times `Backend::evaluate` of the
/// built set (what `modal_mobility(poles, residues, omega)` runs). The
/// overhead benchmark (`python/bench/overhead.py`) alternates these with
/// the Python calls.
#[pyfunction]
#[pyo3(signature = (n_modes, n_bins, reps, what = "problem"))]
fn _bench_native(
    py: Python<'_>,
    n_modes: usize,
    n_bins: usize,
    reps: usize,
    what: &str,
) -> PyResult<Vec<f64>> {
    let n_max = 40;
    if n_modes < n_max || !n_modes.is_multiple_of(n_max) {
        return Err(invalid("n_modes", n_modes, "must be a multiple of 40"));
    }
    if what != "problem" && what != "set" {
        return Err(invalid(
            "what",
            format!("{what:?}"),
            "must be \"problem\" or \"set\"",
        ));
    }
    let mut c = Config::default();
    c.truncation.plate_m_max = Order::Finite(n_modes / n_max - 1);
    c.truncation.plate_n_max = n_max;
    let model = c.plate_model();
    let freqs: Vec<f64> = (0..n_bins)
        .map(|i| 2000.0 * i as f64 / (n_bins.max(2) - 1) as f64)
        .collect();
    let omegas = omegas_of(&freqs);
    let budget = tiresweep::budget::memory_limit_bytes();
    py.detach(|| {
        let built = Problem::new(model, budget)?;
        (0..reps)
            .map(|_| {
                let t0 = Instant::now();
                let y = if what == "problem" {
                    let p = Problem::new(model, budget)?;
                    p.evaluate(&mut CpuBackend, &omegas, &|_| {})?
                } else {
                    let set = built.set.as_ref().expect("finite");
                    CpuBackend.evaluate(set, &omegas, &|_| {})?
                };
                std::hint::black_box(y);
                Ok(t0.elapsed().as_secs_f64())
            })
            .collect::<Result<Vec<f64>, Error>>()
    })
    .map_err(lib_err)
}

#[pymodule]
fn _tiresweep(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyConfig>()?;
    m.add_function(wrap_pyfunction!(modal_sum, m)?)?;
    m.add_function(wrap_pyfunction!(default_toml, m)?)?;
    m.add_function(wrap_pyfunction!(backend_info, m)?)?;
    m.add_function(wrap_pyfunction!(gpu_available, m)?)?;
    m.add_function(wrap_pyfunction!(_bench_native, m)?)?;
    m.add("GpuError", m.py().get_type::<GpuError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add(
        "OCTAVES_HZ",
        PyTuple::new(m.py(), OCTAVES_HZ.iter().copied())?,
    )?;
    Ok(())
}
