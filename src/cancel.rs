//! Stopping long work from outside: a caller that cannot wait (the Python
//! binding on Ctrl-C) asks every call in flight to stop ([`request`]), and
//! the library's long loops look at the request between their pieces
//! ([`check`]: a block of bins, a model order, a mode), ending with
//! [`Error::Interrupted`].
//!
//! One flag for the process: a request stops every call in flight, and is
//! cleared only when none is ([`Call`] counts them), so that no request is
//! lost to a call that starts while another is stopping. The command line
//! never requests (its Ctrl-C removes the partial files and exits), so
//! nothing here changes what it computes. A leaf: it knows of the error
//! type only.

use crate::error::{Error, Result};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);
static IN_FLIGHT: AtomicUsize = AtomicUsize::new(0);

/// Asks every call in flight to stop at its next check.
pub fn request() {
    REQUESTED.store(true, Ordering::SeqCst);
}

/// [`Error::Interrupted`] once a stop has been requested.
pub fn check() -> Result<()> {
    if REQUESTED.load(Ordering::Relaxed) {
        Err(Error::Interrupted)
    } else {
        Ok(())
    }
}

/// One call in flight, from [`Call::start`] to its drop: the first call of
/// a quiet process clears an old request.
pub struct Call(());

impl Call {
    /// Counts a call in; a request made while none was in flight is
    /// forgotten.
    pub fn start() -> Self {
        if IN_FLIGHT.fetch_add(1, Ordering::SeqCst) == 0 {
            REQUESTED.store(false, Ordering::SeqCst);
        }
        Call(())
    }
}

impl Drop for Call {
    fn drop(&mut self) {
        IN_FLIGHT.fetch_sub(1, Ordering::SeqCst);
    }
}

// No unit test flips the flag: it is the process's, and the tests of this
// binary run side by side. The binding's SIGINT tests
// (python/tests/test_threads.py) stop each long call through it.
