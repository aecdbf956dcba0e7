//! Which modes, and the rest: the default cut-off, the modes of one
//! response kept below it with the quasi-static residual and the jumps of
//! those left out, and a model's time modes at its points.

use super::{Force, Record, C};
use crate::error::{self, Result};
use crate::model::transient::{self as tm, TimeMode, TimeSet};
use crate::problem::{Model, Problem};
use std::f64::consts::PI;

/// The default cut-off is at most this fraction of the Nyquist frequency
/// (kept modes have at least four samples per period).
pub const CUTOFF_NYQUIST_FRACTION: f64 = 0.5;

/// ... and at most this multiple of the force's bandwidth.
pub const CUTOFF_BANDWIDTH_MULTIPLE: f64 = 4.0;

/// The default cut-off, Hz: `min(0.5 f_Nyquist, 4 f_force)`.
pub fn default_cutoff_hz(record: &Record, force: &Force) -> f64 {
    let nyq = CUTOFF_NYQUIST_FRACTION * record.nyquist_hz();
    match force.bandwidth_hz() {
        Some(b) => nyq.min(CUTOFF_BANDWIDTH_MULTIPLE * b),
        None => nyq,
    }
}

/// Words for the cut-off rule, for metadata.
pub fn cutoff_words(record: &Record, force: &Force, cutoff_hz: f64, given: bool) -> String {
    if given {
        return format!("{} Hz (given)", error::num(cutoff_hz));
    }
    let nyq = CUTOFF_NYQUIST_FRACTION * record.nyquist_hz();
    match force.bandwidth_hz() {
        Some(b) => format!(
            "{} Hz, the lower of {CUTOFF_NYQUIST_FRACTION} x the Nyquist frequency ({} Hz) and {CUTOFF_BANDWIDTH_MULTIPLE} x the force's bandwidth (first spectral zero, {} Hz)",
            error::num(cutoff_hz),
            error::num(nyq),
            error::num(CUTOFF_BANDWIDTH_MULTIPLE * b)
        ),
        None => format!(
            "{} Hz, {CUTOFF_NYQUIST_FRACTION} x the Nyquist frequency (the force's bandwidth is not bounded)",
            error::num(cutoff_hz)
        ),
    }
}

/// The modes of one response kept below a cut-off, and what the others do.
#[derive(Debug, Clone, PartialEq)]
pub struct Kept {
    /// The kept modes.
    pub set: TimeSet,
    /// Cut-off, Hz.
    pub cutoff_hz: f64,
    /// Static flexibility of the modes left out, m/N: the quasi-static
    /// residual.
    pub residual_m_n: f64,
    /// `J0 = Σ_kept 2 Re a`, m/(N s).
    pub jump0: f64,
    /// `J1 = Σ_kept 2 Re(a s)`, m/(N s²).
    pub jump1: f64,
    /// Modes left out.
    pub n_left: usize,
    /// Modes of zero coefficient (a node at the drive or the response),
    /// dropped.
    pub n_silent: usize,
    /// Lowest and highest kept natural frequency, Hz.
    pub freq_range_hz: Option<(f64, f64)>,
    /// Lowest and highest kept damping ratio.
    pub zeta_range: Option<(f64, f64)>,
}

fn widen(r: &mut Option<(f64, f64)>, v: f64) {
    *r = Some(match *r {
        Some((lo, hi)) => (lo.min(v), hi.max(v)),
        None => (v, v),
    });
}

impl Kept {
    /// Nothing yet.
    pub fn new(cutoff_hz: f64) -> Self {
        Self {
            set: TimeSet::default(),
            cutoff_hz,
            residual_m_n: 0.0,
            jump0: 0.0,
            jump1: 0.0,
            n_left: 0,
            n_silent: 0,
            freq_range_hz: None,
            zeta_range: None,
        }
    }

    /// Keeps `m` (natural frequency at or below the cut-off) or adds it to
    /// the residual. A kept mode above `nyquist_hz` is an error naming it
    /// (`name`).
    pub fn offer(
        &mut self,
        m: TimeMode,
        nyquist_hz: f64,
        name: impl FnOnce() -> String,
    ) -> Result<()> {
        if m.a == C::new(0.0, 0.0) {
            self.n_silent += 1;
            return Ok(());
        }
        let f = m.natural_rad_s() / (2.0 * PI);
        if !(f.is_finite() && m.a.re.is_finite() && m.a.im.is_finite()) {
            return Err(error::invalid(
                &name(),
                format!("s = {}, a = {}", m.s, m.a),
                "is not finite: parameters beyond the range of f64",
            ));
        }
        if f > self.cutoff_hz {
            self.residual_m_n += m.static_flexibility();
            self.n_left += 1;
            return Ok(());
        }
        if f > nyquist_hz {
            return Err(error::invalid(
                "cutoff_hz",
                error::num(self.cutoff_hz),
                &format!(
                    "keeps {} at {} Hz, above the Nyquist frequency {} Hz of the sampling rate: it would alias (lower the cut-off or raise the rate)",
                    name(),
                    error::num(f),
                    error::num(nyquist_hz)
                ),
            ));
        }
        self.jump0 += m.jump0();
        self.jump1 += m.jump1();
        widen(&mut self.freq_range_hz, f);
        widen(&mut self.zeta_range, m.damping_ratio());
        self.set.push(m);
        Ok(())
    }

    /// Kept modes.
    pub fn n_kept(&self) -> usize {
        self.set.len()
    }

    /// Metadata lines: the cut-off, what is kept and the residual.
    pub fn describe(&self) -> Vec<(String, String)> {
        let kv = |k: &str, v: String| (k.to_string(), v);
        let range = |r: Option<(f64, f64)>, unit: &str| match r {
            Some((lo, hi)) => format!("{} to {}{unit}", fmt4(lo), fmt4(hi)),
            None => "none".into(),
        };
        vec![
            kv(
                "modes kept",
                format!(
                    "{} with natural frequency at or below the cut-off ({} Hz), natural frequencies {}, damping ratios {}",
                    self.n_kept(),
                    error::num(self.cutoff_hz),
                    range(self.freq_range_hz, " Hz"),
                    range(self.zeta_range, "")
                ),
            ),
            kv(
                "modes left out",
                format!(
                    "{} above the cut-off, added as a quasi-static residual: their static flexibility F = {} m/N times the force (x), its derivative (v) and second derivative (a){}",
                    self.n_left,
                    error::num(self.residual_m_n),
                    if self.n_silent > 0 {
                        format!("; {} modes of zero coefficient (nodes) dropped", self.n_silent)
                    } else {
                        String::new()
                    }
                ),
            ),
            kv(
                "jumps",
                format!(
                    "J0 = sum 2 Re a = {} m/(N s) (displacement at 0+ per unit impulse; nonzero where the cut-off splits a ring order), J1 = sum 2 Re(a s) = {} m/(N s^2) (velocity at 0+)",
                    error::num(self.jump0),
                    error::num(self.jump1)
                ),
            ),
        ]
    }
}

fn fmt4(x: f64) -> String {
    format!("{:.4}", x)
        .trim_end_matches('0')
        .trim_end_matches('.')
        .to_string()
}

/// Refuses a closed-form (exact) truncation: the time domain sums modes.
pub(super) fn finite_model(model: &Model) -> Result<()> {
    if model.is_exact() {
        let key = match model {
            Model::Plate(_) => "truncation.plate_m_max",
            Model::Ring(_) => "truncation.ring_n_max",
        };
        return Err(error::invalid(
            key,
            "inf",
            "is a closed-form sum over every order; the time domain sums modes: give a finite truncation",
        ));
    }
    Ok(())
}

/// The time-domain modes of `model` at its drive and response points,
/// split at `cutoff_hz` (checked against `nyquist_hz`), the modal set built
/// within `budget_bytes`.
pub fn time_modes(
    model: &Model,
    cutoff_hz: f64,
    nyquist_hz: f64,
    budget_bytes: u128,
) -> Result<Kept> {
    finite_model(model)?;
    error::positive("cutoff_hz", cutoff_hz)?;
    let mut kept = Kept::new(cutoff_hz);
    if model.rotation().omega_rad_s != 0.0 {
        model.check_budget(budget_bytes)?;
        let modes = match model {
            Model::Plate(p) => tm::rolling_plate_modes(
                &p.params,
                p.m_max.finite_or(0),
                p.n_max,
                p.drive,
                p.resp,
                p.rotation,
            )?,
            Model::Ring(r) => tm::rolling_ring_modes(
                &r.params,
                r.form,
                r.n_max.finite_or(0),
                r.points,
                r.rotation,
            )?,
        };
        for (j, m) in modes.into_iter().enumerate() {
            kept.offer(m, nyquist_hz, || {
                format!("{} time mode {} at speed", model.name(), j + 1)
            })?;
        }
        return Ok(kept);
    }
    match model {
        Model::Plate(_) => {
            let problem = Problem::new(*model, budget_bytes)?;
            let set = problem.modal_set().expect("finite truncation");
            for r in 0..set.len() {
                let q = set.residue(r);
                if q.re == 0.0 && q.im == 0.0 {
                    kept.n_silent += 1;
                    continue;
                }
                let m = tm::plate_mode(set.pole(r), q.re)
                    .map_err(|e| rename(e, &format!("plate mode {}", model.mode_name(r))))?;
                kept.offer(m, nyquist_hz, || {
                    format!("plate mode {}", model.mode_name(r))
                })?;
            }
        }
        Model::Ring(r) => {
            model.check_budget(budget_bytes)?;
            for (n, modes) in tm::ring_modes(&r.params, r.form, r.n_max.finite_or(0), r.points)? {
                for (j, m) in modes.into_iter().enumerate() {
                    kept.offer(m, nyquist_hz, || {
                        format!("ring mode n = {n}, root {}", j + 1)
                    })?;
                }
            }
        }
    }
    Ok(kept)
}

pub(super) fn rename(e: error::Error, name: &str) -> error::Error {
    match e {
        error::Error::InvalidParameter { value, reason, .. } => error::Error::InvalidParameter {
            name: name.to_string(),
            value,
            reason,
        },
        e => e,
    }
}
