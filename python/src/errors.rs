//! Errors and the running of long calls: the Python exception of every
//! library error, and work run with the GIL released that Ctrl-C stops
//! between its pieces.

use crate::keywords;
use pyo3::create_exception;
use pyo3::exceptions::{PyMemoryError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use tiresweep::error::{self, Error};
use tiresweep::sweep::gpu::GpuError as LibGpuError;

create_exception!(
    _tiresweep,
    GpuError,
    PyRuntimeError,
    "The GPU backend is missing or failed (no adapter, no SHADER_F64, device or pipeline errors)."
);

/// Why a call failed, on the worker side (no Python object there).
pub(crate) enum Fail {
    /// The library's error.
    Lib(Error),
    /// Ctrl-C (or another signal handler raising) while the work ran.
    Interrupted(PyErr),
    /// The library's error for item `.0` of a batch.
    Batch(usize, Error),
}

impl From<Error> for Fail {
    fn from(e: Error) -> Self {
        Fail::Lib(e)
    }
}

/// The Python exception of a library error: `ValueError` for bad
/// parameters and inputs (data modal identification cannot work on
/// included), `MemoryError` for problems too large for this machine,
/// `GpuError` (a `RuntimeError`) for the GPU. The message is the library's.
pub(crate) fn lib_err(e: Error) -> PyErr {
    let e = match e.respelled(&keywords::spell) {
        // A truncation key of the parameter file (`truncation.plate_n_max`)
        // is a keyword of the call (`n_max`), in the name and the reason.
        Error::InvalidParameter {
            name,
            value,
            reason,
        } => Error::InvalidParameter {
            name: keywords::keyword(&name),
            value,
            reason: keywords::truncation_keys(reason),
        },
        e => e,
    };
    let msg = e.to_string();
    match e {
        Error::InvalidParameter { .. }
        | Error::File { .. }
        | Error::NoSuchMode(_)
        | Error::Identification(_) => PyValueError::new_err(msg),
        Error::TooLarge { .. } => PyMemoryError::new_err(msg),
        Error::Gpu(LibGpuError::F32Only { .. }) => PyValueError::new_err(msg),
        Error::Gpu(_) => GpuError::new_err(msg),
    }
}

fn fail_err(f: Fail) -> PyErr {
    match f {
        Fail::Lib(e) => lib_err(e),
        Fail::Interrupted(e) => e,
        Fail::Batch(i, e) => item_err(lib_err(e), i),
    }
}

/// `e` with its message prefixed by the batch item it concerns, of the
/// same exception type.
pub(crate) fn item_err(e: PyErr, i: usize) -> PyErr {
    Python::attach(|py| {
        let msg = format!("parameter set {i}: {}", e.value(py));
        if e.is_instance_of::<PyMemoryError>(py) {
            PyMemoryError::new_err(msg)
        } else if e.is_instance_of::<GpuError>(py) {
            GpuError::new_err(msg)
        } else {
            PyValueError::new_err(msg)
        }
    })
}

/// The library's invalid-parameter error (`ValueError`) naming `name`.
pub(crate) fn invalid(name: &str, value: impl std::fmt::Display, reason: &str) -> PyErr {
    lib_err(error::invalid(name, value, reason))
}

// ---------------------------------------------------------------------------
// Running with the GIL released, interruptibly

/// The signal check between pieces of work.
pub(crate) struct Cancel;

impl Cancel {
    /// Takes the GIL back for a moment and runs Python's signal handlers
    /// (only the main thread runs them; elsewhere this is a no-op): Ctrl-C
    /// raises `KeyboardInterrupt` here, and the work stops.
    pub(crate) fn check(&self) -> Result<(), Fail> {
        Python::attach(|py| py.check_signals()).map_err(Fail::Interrupted)
    }
}

/// Runs `work` on the calling thread with the GIL released. The work calls
/// [`Cancel::check`] between its pieces, which takes the GIL back to check
/// for signals; a panic becomes a `RuntimeError`.
///
/// (Work on a thread of its own would cost more than it saves: a fresh
/// thread's allocations fault in their pages anew on every call.)
pub(crate) fn run_detached<T, F>(py: Python<'_>, work: F) -> PyResult<T>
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
