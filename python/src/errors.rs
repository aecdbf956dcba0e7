//! Errors and the running of long calls: the Python exception of every
//! library error, and work run with the GIL released that Ctrl-C stops
//! between its pieces.

use crate::keywords;
use pyo3::create_exception;
use pyo3::exceptions::{PyKeyboardInterrupt, PyMemoryError, PyRuntimeError, PyValueError};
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
    let msg = error::short_numbers(&e.to_string());
    match e {
        Error::InvalidParameter { .. }
        | Error::File { .. }
        | Error::NoSuchMode(_)
        | Error::Identification(_) => PyValueError::new_err(msg),
        Error::TooLarge { .. } => PyMemoryError::new_err(msg),
        Error::Gpu(LibGpuError::F32Only { .. }) => PyValueError::new_err(msg),
        Error::Gpu(_) => GpuError::new_err(msg),
        Error::Interrupted => PyKeyboardInterrupt::new_err(msg),
    }
}

fn fail_err(f: Fail) -> PyErr {
    match f {
        Fail::Lib(e) => lib_err(e),
        Fail::Interrupted(e) => e,
        Fail::Batch(_, Error::Interrupted) => lib_err(Error::Interrupted),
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

/// The check for a stop between pieces of work.
pub(crate) struct Cancel;

impl Cancel {
    /// An error once a stop was requested ([`tiresweep::cancel::request`],
    /// which [`run_watched`] makes on Ctrl-C), or, on the main thread (the
    /// calling thread of [`run_detached`]), once Python's signal handlers
    /// raise (Ctrl-C's `KeyboardInterrupt`): the work stops here.
    pub(crate) fn check(&self) -> Result<(), Fail> {
        tiresweep::cancel::check().map_err(Fail::Lib)?;
        Python::attach(|py| py.check_signals()).map_err(Fail::Interrupted)
    }
}

/// Runs `work` on the calling thread with the GIL released: for work that
/// calls [`Cancel::check`] between short pieces (the binding's frequency
/// pieces), which takes the GIL back to run the signal handlers. A panic
/// becomes a `RuntimeError`. Work without such pieces, whose long loops are
/// the library's, goes through [`run_watched`].
///
/// (The calling thread costs nothing to start; [`run_watched`] hands the
/// work to the pool, some tens of microseconds a call.)
pub(crate) fn run_detached<T, F>(py: Python<'_>, work: F) -> PyResult<T>
where
    T: Send,
    F: FnOnce(&Cancel) -> Result<T, Fail> + Send,
{
    let _call = tiresweep::cancel::Call::start();
    let out =
        py.detach(|| std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| work(&Cancel))));
    finish(Some(out))
}

/// How often the calling thread looks for signals while work runs.
const SIGNAL_POLL: std::time::Duration = std::time::Duration::from_millis(50);

/// Runs `work` with the GIL released on the library's thread pool, while
/// the calling thread waits for it and checks for signals every
/// [`SIGNAL_POLL`] (Python runs its signal handlers on the main thread
/// only). On Ctrl-C it asks the work to stop ([`tiresweep::cancel`]: the
/// library's long loops, and [`Cancel::check`] between the binding's
/// pieces, look at the request), waits for it to stop and raises the
/// `KeyboardInterrupt`. A panic becomes a `RuntimeError`.
///
/// The pool's threads live as long as the process, so their allocations
/// reuse their pages from call to call (a fresh thread per call would
/// fault them in anew).
pub(crate) fn run_watched<T, F>(py: Python<'_>, work: F) -> PyResult<T>
where
    T: Send,
    F: FnOnce(&Cancel) -> Result<T, Fail> + Send,
{
    let _call = tiresweep::cancel::Call::start();
    let (tx, rx) = std::sync::mpsc::channel();
    let (out, interrupt) = py.detach(move || {
        let mut interrupt: Option<PyErr> = None;
        let out = rayon::in_place_scope(|s| {
            s.spawn(move |_| {
                let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| work(&Cancel)));
                let _ = tx.send(r);
            });
            loop {
                match rx.recv_timeout(SIGNAL_POLL) {
                    Ok(r) => return Some(r),
                    Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => return None,
                    Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {}
                }
                if interrupt.is_none() {
                    if let Err(e) = Python::attach(|py| py.check_signals()) {
                        interrupt = Some(e);
                        tiresweep::cancel::request();
                    }
                }
            }
        });
        (out, interrupt)
    });
    if let Some(e) = interrupt {
        return Err(e);
    }
    finish(out)
}

/// The result of work run by [`run_detached`] or [`run_watched`]: its
/// error as the Python exception, a panic as a `RuntimeError` (`None`: the
/// work ended without sending one).
fn finish<T>(out: Option<std::thread::Result<Result<T, Fail>>>) -> PyResult<T> {
    let panicked = |p: Box<dyn std::any::Any + Send>| {
        let what = p
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_default();
        PyRuntimeError::new_err(format!("internal error in tiresweep: {what}"))
    };
    match out {
        Some(Ok(r)) => r.map_err(fail_err),
        Some(Err(p)) => Err(panicked(p)),
        None => Err(PyRuntimeError::new_err(
            "internal error in tiresweep: the work ended without a result",
        )),
    }
}
