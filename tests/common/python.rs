//! The Python interpreter of the test virtual environment, with pyuff and
//! numpy (`tests/requirements.txt`), for tests against software nobody
//! here wrote.
//!
//! The interpreter is `$TIRESWEEP_PYTHON`, else `target/venv/bin/python`
//! (made by `.ci/run`). Without it, or without pyuff 2.5.8 in it, a test
//! prints `SKIPPED` and passes; with `TIRESWEEP_REQUIRE_PYTHON=1` (CI) it
//! fails instead.

use std::ffi::OsStr;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// The pyuff version the tests are written against.
const PYUFF: &str = "2.5.8";

fn find() -> Result<PathBuf, String> {
    let py = std::env::var_os("TIRESWEEP_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("target/venv/bin/python"));
    let out = Command::new(&py)
        .args(["-c", "import numpy, pyuff; print(pyuff.__version__)"])
        .output()
        .map_err(|e| format!("cannot run {}: {e}", py.display()))?;
    if !out.status.success() {
        return Err(format!(
            "{} has no pyuff and numpy: {}",
            py.display(),
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    let version = String::from_utf8_lossy(&out.stdout).trim().to_string();
    if version != PYUFF {
        return Err(format!("{} has pyuff {version}, not {PYUFF}", py.display()));
    }
    Ok(py)
}

/// The interpreter, or `None` after printing `SKIPPED` for `test`; panics
/// instead when `TIRESWEEP_REQUIRE_PYTHON=1`.
pub fn python(test: &str) -> Option<PathBuf> {
    static FOUND: OnceLock<Result<PathBuf, String>> = OnceLock::new();
    match FOUND.get_or_init(find) {
        Ok(py) => Some(py.clone()),
        Err(why) if std::env::var("TIRESWEEP_REQUIRE_PYTHON").as_deref() == Ok("1") => {
            panic!("{test}: {why} (TIRESWEEP_REQUIRE_PYTHON=1)")
        }
        Err(why) => {
            // Straight to the stream, past the test harness's capture, so
            // that the skip shows in every run.
            let _ = writeln!(
                std::io::stderr(),
                "SKIPPED {test} (no python venv with pyuff: run .ci/run's venv step; {why})"
            );
            None
        }
    }
}

/// Runs `tests/python/SCRIPT` with `args`; returns its stdout, panics with
/// its stderr when it fails.
pub fn run<S: AsRef<OsStr>>(py: &Path, script: &str, args: &[S]) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/python")
        .join(script);
    let out = Command::new(py)
        .arg(&path)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {}: {e}", path.display()));
    assert!(
        out.status.success(),
        "{script} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}
