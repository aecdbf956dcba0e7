//! What the picture tests share: where they draw, and how they check a
//! picture.

use num_complex::Complex64;
use std::path::Path;

/// A temporary directory, or `TIRESWEEP_PLOT_TEST_DIR` where set (to
/// look at the pictures).
pub(super) fn out_dir() -> (Option<tempfile::TempDir>, std::path::PathBuf) {
    match std::env::var_os("TIRESWEEP_PLOT_TEST_DIR") {
        Some(d) => {
            std::fs::create_dir_all(&d).unwrap();
            (None, d.into())
        }
        None => {
            let t = tempfile::tempdir().unwrap();
            let p = t.path().to_path_buf();
            (Some(t), p)
        }
    }
}

/// Asserts that `path` holds a PNG.
pub(super) fn png_ok(path: &Path) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(&bytes[1..4], b"PNG", "{}", path.display());
}

/// A one-mode mobility `iω R / (Λ − ω²)`, m/(N s).
pub(super) fn one_mode(f_hz: f64, f0_hz: f64, eta: f64) -> Complex64 {
    let w = 2.0 * std::f64::consts::PI * f_hz;
    let w0 = 2.0 * std::f64::consts::PI * f0_hz;
    let lam = Complex64::new(w0 * w0, w0 * w0 * eta);
    Complex64::new(0.0, w) * 0.1 / (lam - w * w)
}
