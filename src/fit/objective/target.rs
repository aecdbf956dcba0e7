//! The targets (a measured modal table, a measured FRF), the residual
//! scales and weights, and their checks against the model: the rows
//! compared, and the FRF's kept bins with their band weights.

use super::{bad_number, FrfPart};
use crate::error::{self, Result};
use crate::io::measured::MeasuredMode;
use crate::problem::Model;
use num_complex::Complex64 as C;
use std::f64::consts::PI;

/// A measured modal table.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalTarget {
    /// The rows (see [`crate::io::measured::read_modal_table`]).
    pub modes: Vec<MeasuredMode>,
    /// The file, for messages and reports.
    pub source: String,
}

/// A measured frequency response.
#[derive(Debug, Clone, PartialEq)]
pub struct FrfTarget {
    /// Frequencies, Hz, strictly increasing.
    pub freqs_hz: Vec<f64>,
    /// Mobility, m/(N s), `e^{+iωt}`.
    pub mobility: Vec<C>,
    /// Bins to keep (a coherence mask); `None`: all.
    pub keep: Option<Vec<bool>>,
    /// The band fitted, Hz, inclusive; `None`: every bin above 0 Hz.
    pub band_hz: Option<(f64, f64)>,
    /// The file and what was read, for messages and reports.
    pub source: String,
}

impl FrfTarget {
    /// A measured FRF as a target, fitted over `fmin_hz..=fmax_hz`: with
    /// neither given every bin above 0 Hz; with one, the other is the
    /// measurement's first bin above 0 Hz or its last bin.
    pub fn new(
        freqs_hz: Vec<f64>,
        mobility: Vec<C>,
        keep: Option<Vec<bool>>,
        fmin_hz: Option<f64>,
        fmax_hz: Option<f64>,
        source: String,
    ) -> Self {
        let band_hz = match (fmin_hz, fmax_hz) {
            (None, None) => None,
            (lo, hi) => Some((
                lo.unwrap_or_else(|| {
                    freqs_hz
                        .iter()
                        .copied()
                        .find(|f| *f > 0.0)
                        .unwrap_or(f64::MIN_POSITIVE)
                }),
                hi.unwrap_or_else(|| freqs_hz.last().copied().unwrap_or(f64::INFINITY)),
            )),
        };
        FrfTarget {
            freqs_hz,
            mobility,
            keep,
            band_hz,
            source,
        }
    }
}

/// The residual scales, and whether they are the measurement's known noise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Noise {
    /// Natural frequencies: relative scale σ_f (0.01 = 1 %).
    pub freq_rel: f64,
    /// Loss factors: absolute scale σ_η (0.01 = one percentage point).
    pub loss_abs: f64,
    /// FRF: scale σ_Y of `ln|Y|` and of the phase in rad, per bin.
    pub frf_log: f64,
    /// The scales are the measurement's known standard deviations: the
    /// covariance takes them as they are instead of estimating σ from the
    /// residuals.
    pub known: bool,
}

impl Default for Noise {
    fn default() -> Self {
        Self {
            freq_rel: 0.01,
            loss_abs: 0.01,
            frf_log: 0.05,
            known: false,
        }
    }
}

/// The relative weights of the two targets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weights {
    /// Every modal residual's weight.
    pub modes: f64,
    /// The FRF residuals' weight (times the band weights).
    pub frf: f64,
}

impl Default for Weights {
    fn default() -> Self {
        Self {
            modes: 1.0,
            frf: 1.0,
        }
    }
}

/// Checks a modal table against the model: not empty, finite values, only
/// orders the model has.
pub(super) fn check_table(model: &Model, t: &ModalTarget) -> Result<Vec<MeasuredMode>> {
    if t.modes.is_empty() {
        return Err(error::file(
            &t.source,
            None,
            "the modal table holds no mode",
        ));
    }
    for m in &t.modes {
        let at = |why: String| error::file(&t.source, Some(m.line), why);
        if bad_number(m.freq_hz) || m.freq_hz <= 0.0 {
            return Err(at(format!(
                "freq_hz {} is not a finite frequency above 0",
                m.freq_hz
            )));
        }
        if bad_number(m.loss_factor) || m.loss_factor < 0.0 {
            return Err(at(format!(
                "loss factor {} is not a finite number >= 0",
                m.loss_factor
            )));
        }
        match model {
            Model::Ring(_) if m.trans_order != 1 => {
                return Err(at(format!(
                "mode ({}, {}): the ring has transverse order 1 only (no motion across the tread)",
                m.circ_order, m.trans_order
            )))
            }
            Model::Plate(_) if m.trans_order == 0 => {
                return Err(at(format!(
                    "mode ({}, 0): the plate's transverse orders start at 1",
                    m.circ_order
                )))
            }
            _ => {}
        }
    }
    Ok(t.modes.clone())
}

/// The kept bins of the band with their weights.
pub(super) fn frf_part(t: &FrfTarget, weight: f64, sigma: f64) -> Result<FrfPart> {
    let n = t.freqs_hz.len();
    if t.mobility.len() != n || t.keep.as_ref().is_some_and(|k| k.len() != n) {
        return Err(error::file(
            &t.source,
            None,
            "frequencies, mobility and mask differ in length",
        ));
    }
    if n == 0 {
        return Err(error::file(
            &t.source,
            None,
            "the measured frf holds no bin",
        ));
    }
    for (k, (&f, y)) in t.freqs_hz.iter().zip(&t.mobility).enumerate() {
        if bad_number(f) || bad_number(y.re) || bad_number(y.im) {
            return Err(error::file(
                &t.source,
                None,
                format!("bin {k} ({f} Hz): mobility {y} is not finite"),
            ));
        }
        if k > 0 && f <= t.freqs_hz[k - 1] {
            return Err(error::file(
                &t.source,
                None,
                format!("bin {k} ({f} Hz): frequencies must increase"),
            ));
        }
    }
    let (lo, hi) = match t.band_hz {
        Some((lo, hi)) => {
            if !(lo.is_finite() && lo > 0.0) {
                return Err(error::invalid(
                    "fit.fmin_hz",
                    lo,
                    "must be a finite frequency above 0 (the bins are weighted on a log axis)",
                ));
            }
            if !(hi.is_finite() && hi > lo) {
                return Err(error::invalid(
                    "fit.fmax_hz",
                    hi,
                    &format!("must be finite and above fmin_hz = {lo}"),
                ));
            }
            (lo, hi)
        }
        None => (f64::MIN_POSITIVE, f64::INFINITY),
    };
    let band: Vec<usize> = (0..n)
        .filter(|&k| t.freqs_hz[k] > 0.0 && t.freqs_hz[k] >= lo && t.freqs_hz[k] <= hi)
        .collect();
    if band.is_empty() {
        return Err(error::file(
            &t.source,
            None,
            format!(
                "no measured bin lies in the band {}..{} Hz (the file holds {}..{} Hz)",
                error::num(lo),
                error::num(hi),
                t.freqs_hz[0],
                t.freqs_hz[n - 1]
            ),
        ));
    }
    let ln: Vec<f64> = band.iter().map(|&k| t.freqs_hz[k].ln()).collect();
    let width: Vec<f64> = (0..band.len())
        .map(|i| match (i.checked_sub(1), ln.get(i + 1)) {
            (Some(a), Some(&b)) => 0.5 * (b - ln[a]),
            (None, Some(&b)) => b - ln[i],
            (Some(a), None) => ln[i] - ln[a],
            (None, None) => 1.0,
        })
        .collect();
    let kept: Vec<(usize, f64)> = band
        .iter()
        .zip(&width)
        .filter(|(&k, _)| t.keep.as_ref().is_none_or(|m| m[k]))
        .map(|(&k, &w)| (k, w))
        .collect();
    if kept.is_empty() {
        return Err(error::file(
            &t.source,
            None,
            format!(
                "every bin of the band {}..{} Hz is masked (coherence below the threshold)",
                t.freqs_hz[band[0]],
                t.freqs_hz[band[band.len() - 1]]
            ),
        ));
    }
    if let Some(&(k, _)) = kept.iter().find(|(k, _)| t.mobility[*k].norm() == 0.0) {
        return Err(error::file(
            &t.source,
            None,
            format!(
                "bin {k} ({} Hz): the measured mobility is 0, and its log ratio has no value",
                t.freqs_hz[k]
            ),
        ));
    }
    let mean = kept.iter().map(|(_, w)| w).sum::<f64>() / kept.len() as f64;
    Ok(FrfPart {
        freqs_hz: kept.iter().map(|(k, _)| t.freqs_hz[*k]).collect(),
        omegas: kept
            .iter()
            .map(|(k, _)| 2.0 * PI * t.freqs_hz[*k])
            .collect(),
        measured: kept.iter().map(|(k, _)| t.mobility[*k]).collect(),
        w: kept.iter().map(|(_, w)| weight * w / mean).collect(),
        sigma,
    })
}
