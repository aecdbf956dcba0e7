//! Error statistics of one backend against the f64 reference.
//!
//! Two measures per bin (docs/model.md §5):
//!
//! * the relative error `|Y − Y_ref| / |Y_ref|`, which near an
//!   anti-resonance measures the cancellation of the sum rather than the
//!   arithmetic;
//! * the condition-normalised error
//!   `e(f) = |Y − Y_ref| / (ω Σ_r |R_r| / |Λ_r − ω²|)`, the error against
//!   the sum of absolute terms, which is what a floating-point sum can
//!   promise.

use crate::modal::ModalSet;
use num_complex::Complex64;
use rayon::prelude::*;

/// The f32 engine's tolerances: the largest condition-normalised error at
/// any bin, and the largest rms of the per-bin relative error (`verify`'s
/// defaults; the GPU tests assert the same numbers).
pub const F32_TOL_COND: f64 = 5e-6;
/// See [`F32_TOL_COND`].
pub const F32_TOL_RMS_REL: f64 = 1e-5;
/// The f64 engine's tolerance, for both statistics.
pub const F64_TOL: f64 = 1e-12;

/// Per-bin errors.
#[derive(Debug, Clone, PartialEq)]
pub struct BinErrors {
    /// `|Y − Y_ref| / |Y_ref|` per bin (0 where both are 0).
    pub rel: Vec<f64>,
    /// `|Y − Y_ref| / (ω Σ |R_r| / |Λ_r − ω²|)` per bin (0 where the scale is 0).
    pub cond: Vec<f64>,
}

/// Summary of [`BinErrors`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorStats {
    /// Largest relative error.
    pub max_rel: f64,
    /// Root mean square of the relative error.
    pub rms_rel: f64,
    /// Largest condition-normalised error.
    pub max_cond: f64,
    /// Root mean square of the condition-normalised error.
    pub rms_cond: f64,
}

/// Errors of `y` against `y_ref` for `set` on `omegas_rad_s`.
pub fn bin_errors(
    set: &ModalSet,
    omegas_rad_s: &[f64],
    y: &[Complex64],
    y_ref: &[Complex64],
) -> BinErrors {
    let (rel, cond): (Vec<f64>, Vec<f64>) = omegas_rad_s
        .par_iter()
        .zip(y.par_iter().zip(y_ref.par_iter()))
        .map(|(&w, (a, b))| {
            let d = (a - b).norm();
            let rel = relative(*a, *b);
            let scale = set.abs_term_sum(w);
            let cond = if d == 0.0 { 0.0 } else { d / scale };
            (rel, cond)
        })
        .unzip();
    BinErrors { rel, cond }
}

impl BinErrors {
    /// The summary.
    pub fn stats(&self) -> ErrorStats {
        let (max_rel, rms_rel) = max_rms(&self.rel);
        let (max_cond, rms_cond) = max_rms(&self.cond);
        ErrorStats {
            max_rel,
            rms_rel,
            max_cond,
            rms_cond,
        }
    }
}

/// `|a − b| / |b|`, 0 where `a = b` (both zero at a node included).
pub fn relative(a: Complex64, b: Complex64) -> f64 {
    let d = (a - b).norm();
    if d == 0.0 {
        0.0
    } else {
        d / b.norm()
    }
}

/// Largest value and root mean square of `v`; NaN when any value is NaN
/// (an error that is not a number is never reported as small).
pub fn max_rms(v: &[f64]) -> (f64, f64) {
    if v.iter().any(|x| x.is_nan()) {
        return (f64::NAN, f64::NAN);
    }
    let max = v.iter().copied().fold(0.0, f64::max);
    let rms = (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt();
    (max, rms)
}
