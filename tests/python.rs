//! The Python package (`python/`): builds and installs it into the test
//! virtual environment, then runs its pytest suite (`python/tests/`), so
//! that `cargo test --release` runs the Rust and the Python tests alike.
//!
//! Where `target/venv` is missing, it is made first from
//! `tests/requirements.txt`, as `.ci/run` makes it, so that the README's
//! test command does the set-up on a fresh machine.
//!
//! The build is the README's install line, `pip install ./python`, with the
//! venv's pinned maturin (`--no-build-isolation`, so nothing is fetched).
//! pytest gets the command line's binary in `TIRESWEEP_BIN` (the tests
//! compare the package's arrays with its CSV and `.npy` files). Without the
//! venv the test prints `SKIPPED` and passes; with
//! `TIRESWEEP_REQUIRE_PYTHON=1` (CI) it fails instead, and so does every
//! Python test that would skip for want of something CI installs
//! (`python/tests/conftest.py`; GPU tests follow `TIRESWEEP_REQUIRE_GPU`).

use crate::common::python;
use std::io::Write;
use std::path::Path;
use std::process::Command;

/// The fewest Python tests that must run (pass or skip visibly): a suite
/// that collects fewer has lost a file.
const MIN_TESTS: usize = 70;

/// `(passed, failed, skipped, errors)` from pytest's closing line
/// (`== 61 passed, 3 skipped in 12.3s ==`).
fn summary(out: &str) -> (usize, usize, usize, usize) {
    let last = out
        .lines()
        .rev()
        .find(|l| {
            l.contains(" in ")
                && (l.contains("passed")
                    || l.contains("failed")
                    || l.contains("error")
                    || l.contains("no tests ran"))
        })
        .unwrap_or("");
    let count = |word: &str| {
        last.split(',')
            .filter_map(|part| {
                let mut it = part.trim().trim_matches('=').split_whitespace();
                let n = it.next()?.parse::<usize>().ok()?;
                it.next().filter(|w| w.starts_with(word)).map(|_| n)
            })
            .sum::<usize>()
    };
    (
        count("passed"),
        count("failed"),
        count("skipped"),
        count("error"),
    )
}

#[test]
fn summary_reads_pytest_closing_lines() {
    assert_eq!(
        summary("x\n========= 61 passed, 3 skipped, 1 warning in 12.30s =========\n"),
        (61, 0, 3, 0)
    );
    assert_eq!(
        summary("== 2 failed, 5 passed, 1 error in 1.0s ==\n"),
        (5, 2, 0, 1)
    );
    assert_eq!(summary("== no tests ran in 0.01s ==\n"), (0, 0, 0, 0));
}

/// The set-up `.ci/run` does, for a machine where the README's test
/// command runs first: `target/venv` from `tests/requirements.txt`, made
/// when there is none (and no `TIRESWEEP_PYTHON` names another). A failure
/// here leaves the skip (or, in CI, the failure) to [`python::python`].
fn ensure_venv(root: &Path) {
    let venv = root.join("target/venv");
    if std::env::var_os("TIRESWEEP_PYTHON").is_some() || venv.join("bin/python").exists() {
        return;
    }
    let _ = writeln!(
        std::io::stderr(),
        "python::python_package_pytest: creating target/venv from tests/requirements.txt (once)"
    );
    let ok = Command::new("python3")
        .args(["-m", "venv"])
        .arg(&venv)
        .status()
        .is_ok_and(|s| s.success())
        && Command::new(venv.join("bin/pip"))
            .args(["install", "--quiet", "--disable-pip-version-check", "-r"])
            .arg(root.join("tests/requirements.txt"))
            .status()
            .is_ok_and(|s| s.success());
    if !ok {
        // A half-made venv would read as a broken one next time.
        let _ = std::fs::remove_dir_all(&venv);
    }
}

#[test]
fn python_package_pytest() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    ensure_venv(root);
    let Some(py) = python::python("python::python_package_pytest") else {
        return;
    };
    let required = std::env::var("TIRESWEEP_REQUIRE_PYTHON").as_deref() == Ok("1");
    let check = Command::new(&py)
        .args(["-c", "import maturin, pytest"])
        .output()
        .expect("run the venv's python");
    if !check.status.success() {
        let why = String::from_utf8_lossy(&check.stderr).trim().to_string();
        assert!(
            !required,
            "the venv lacks maturin or pytest: {why} (TIRESWEEP_REQUIRE_PYTHON=1)"
        );
        let _ = writeln!(
            std::io::stderr(),
            "SKIPPED python::python_package_pytest (the venv lacks maturin or pytest: pip install -r tests/requirements.txt; {why})"
        );
        return;
    }
    // maturin's build backend runs `maturin` from PATH: the venv's first.
    let bin = py.parent().expect("venv bin directory");
    let path = std::env::join_paths(std::iter::once(bin.to_path_buf()).chain(
        std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default()),
    ))
    .expect("PATH");
    let t0 = std::time::Instant::now();
    let install = Command::new(&py)
        .args([
            "-m",
            "pip",
            "install",
            "--quiet",
            "--disable-pip-version-check",
            "--no-build-isolation",
            "--no-deps",
            "--force-reinstall",
            "./python",
        ])
        .current_dir(root)
        .env("PATH", &path)
        .output()
        .expect("run pip");
    assert!(
        install.status.success(),
        "pip install ./python failed:\n{}\n{}",
        String::from_utf8_lossy(&install.stdout),
        String::from_utf8_lossy(&install.stderr)
    );
    let built_s = t0.elapsed().as_secs_f64();
    let run = Command::new(&py)
        .args([
            "-m",
            "pytest",
            "python/tests",
            "-q",
            "-rs",
            "-p",
            "no:cacheprovider",
        ])
        .current_dir(root)
        .env("PATH", &path)
        .env("TIRESWEEP_BIN", env!("CARGO_BIN_EXE_tiresweep"))
        .output()
        .expect("run pytest");
    let out = format!(
        "{}{}",
        String::from_utf8_lossy(&run.stdout),
        String::from_utf8_lossy(&run.stderr)
    );
    let (passed, failed, skipped, errors) = summary(&out);
    // The skips and the counts, past the harness's capture, in every run.
    let skips: Vec<&str> = out.lines().filter(|l| l.starts_with("SKIPPED")).collect();
    let _ = writeln!(
        std::io::stderr(),
        "python::python_package_pytest: built in {built_s:.0} s; pytest {passed} passed, {failed} failed, {skipped} skipped, {errors} errors{}{}",
        if skips.is_empty() { "" } else { "\n  " },
        skips.join("\n  ")
    );
    // Exit status 5 is pytest's "no tests collected": a failure here.
    assert!(
        run.status.success(),
        "pytest failed (exit status {:?}):\n{out}",
        run.status.code()
    );
    assert!(
        passed + skipped >= MIN_TESTS,
        "pytest ran {passed} tests and skipped {skipped}, fewer than the {MIN_TESTS} expected:\n{out}"
    );
}
