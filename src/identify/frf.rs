//! The FRFs identification works on: one frequency grid, responses ×
//! references ([`FrfSet`]), and the one check of a measured curve
//! ([`curve_problem`]).

use super::MAX_FRF;
use crate::error::{invalid, Error, Result};
use num_complex::Complex64;

/// FRFs on one frequency grid: `n_resp` responses × `n_ref` references,
/// mobility in m/(N s).
#[derive(Debug, Clone, PartialEq)]
pub struct FrfSet {
    /// Frequencies, Hz, strictly increasing, ≥ 0.
    pub freqs_hz: Vec<f64>,
    /// Responses.
    pub n_resp: usize,
    /// References (forces).
    pub n_ref: usize,
    /// Values, FRF `(o, i)` at bin k at `(o * n_ref + i) * nf + k`.
    pub data: Vec<Complex64>,
}

impl FrfSet {
    /// Checks the shape and the numbers: a strictly increasing finite grid
    /// from 0 Hz up, finite values, `data.len() = n_resp n_ref nf`.
    pub fn new(
        freqs_hz: Vec<f64>,
        n_resp: usize,
        n_ref: usize,
        data: Vec<Complex64>,
    ) -> Result<Self> {
        let nf = freqs_hz.len();
        if n_resp == 0 || n_ref == 0 || nf == 0 {
            return Err(Error::Identification(format!(
                "no FRFs: {n_resp} responses, {n_ref} references, {nf} frequencies"
            )));
        }
        if data.len() != n_resp * n_ref * nf {
            return Err(Error::Identification(format!(
                "{} values for {n_resp} responses × {n_ref} references × {nf} frequencies",
                data.len()
            )));
        }
        for (k, w) in freqs_hz.windows(2).enumerate() {
            if !(w[1] > w[0]) {
                return Err(invalid(
                    "freq_hz",
                    w[1],
                    &format!("frequency {} is not above the one before ({})", k + 1, w[0]),
                ));
            }
        }
        if !(freqs_hz[0] >= 0.0) || !freqs_hz[nf - 1].is_finite() {
            return Err(invalid(
                "freq_hz",
                freqs_hz[0],
                "frequencies must be finite and ≥ 0",
            ));
        }
        if let Some(f) = freqs_hz.last().filter(|f| **f > crate::grid::MAX_FREQ_HZ) {
            return Err(invalid(
                "freq_hz",
                f,
                &format!(
                    "frequencies must be at most {:e} Hz",
                    crate::grid::MAX_FREQ_HZ
                ),
            ));
        }
        for (c, curve) in data.chunks(nf).enumerate() {
            if let Some(why) = curve_problem(&freqs_hz, curve) {
                return Err(invalid(
                    "frf",
                    format!("FRF {c}"),
                    &format!(
                        "FRF {c} (response {}, reference {}): {why}",
                        c / n_ref,
                        c % n_ref
                    ),
                ));
            }
        }
        Ok(FrfSet {
            freqs_hz,
            n_resp,
            n_ref,
            data,
        })
    }

    /// FRF of response `o`, reference `i`.
    pub fn curve(&self, o: usize, i: usize) -> &[Complex64] {
        let nf = self.freqs_hz.len();
        let s = (o * self.n_ref + i) * nf;
        &self.data[s..s + nf]
    }
}

/// What is wrong with one measured curve on `freqs_hz`, if anything: a
/// value not finite or above [`MAX_FRF`] in magnitude, or zero at every
/// frequency. The one check of a curve, for the library and for the
/// readers of files, which name the file instead of the FRF's index.
pub fn curve_problem(freqs_hz: &[f64], curve: &[Complex64]) -> Option<String> {
    if curve.is_empty() {
        return Some(
            "holds no frequency bin (an accelerance's 0 Hz bin, which has no mobility, is dropped)"
                .into(),
        );
    }
    if let Some(k) = curve.iter().position(|v| !(v.norm() <= MAX_FRF)) {
        return Some(format!(
            "the value at {} Hz is a magnitude of {}, above {MAX_FRF:e} or not a finite number",
            freqs_hz[k],
            crate::error::num(curve[k].norm())
        ));
    }
    if curve.iter().all(|v| *v == Complex64::ZERO) {
        return Some("zero at every frequency: no measurement".into());
    }
    None
}
