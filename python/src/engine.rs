//! Where the modal sums run: the choice of `backend=` and `precision=`,
//! the GPU backends opened once per process, and the module's functions
//! `backend_info` and `gpu_available`.

use crate::errors::{invalid, lib_err, run_detached, Fail, GpuError};
use crate::keywords::spell;
use pyo3::prelude::*;
use std::sync::Mutex;
use tiresweep::error::Error;
use tiresweep::problem::Model;
use tiresweep::sweep::cpu::CpuBackend;
use tiresweep::sweep::gpu::{
    AdapterRequest, GpuBackend, GpuError as LibGpuError, Options, Precision,
};
use tiresweep::sweep::Backend;

/// `backend=`: where the modal sums run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Choice {
    /// A hardware GPU adapter when there is one, else the CPU.
    Auto,
    /// The f64 CPU reference.
    Cpu,
    /// Any GPU adapter (software ones included); an error without one.
    Gpu,
}

/// `backend=` and `precision=` of a call.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Engine {
    pub(crate) choice: Choice,
    pub(crate) precision: Precision,
}

pub(crate) fn parse_engine(backend: &str, precision: &str) -> PyResult<Engine> {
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
pub(crate) fn with_backend<T>(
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
        Err(e) if engine.choice == Choice::Auto && e.auto_falls_back() => f(&mut CpuBackend),
        Err(e) => Err(Error::Gpu(e.clone()).into()),
    }
}

/// The description of the backend `backend`/`precision` would run on
/// (`cpu-f64 (...)` or `gpu-f32 on <adapter>`), opening it if needed.
#[pyfunction]
#[pyo3(signature = (backend = "auto", precision = "f32"))]
pub(crate) fn backend_info(py: Python<'_>, backend: &str, precision: &str) -> PyResult<String> {
    let engine = parse_engine(backend, precision)?;
    run_detached(py, |_| with_backend(engine, |b| Ok(b.describe())))
}

/// True when a GPU adapter (any kind) runs `precision`; never raises for a
/// missing adapter.
#[pyfunction]
#[pyo3(signature = (precision = "f32"))]
pub(crate) fn gpu_available(py: Python<'_>, precision: &str) -> PyResult<bool> {
    let engine = parse_engine("gpu", precision)?;
    let r = run_detached(py, |_| with_backend(engine, |_| Ok(())));
    match r {
        Ok(()) => Ok(true),
        Err(e) if e.is_instance_of::<GpuError>(py) => Ok(false),
        Err(e) => Err(e),
    }
}

/// The backend rule of the free model's strategy
/// ([`tiresweep::model::Strategy::check_backend`]): the closed forms and
/// the rolling sums run on the CPU in f64 only, and `backend="gpu"` with
/// one is refused rather than ignored.
pub(crate) fn check_backend(model: &Model, engine: Engine) -> PyResult<()> {
    model
        .strategy()
        .check_backend(model, engine.choice == Choice::Gpu, &spell)
        .map_err(lib_err)
}
