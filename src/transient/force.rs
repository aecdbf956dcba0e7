//! Force histories and the record they are sampled on.
//!
//! A force is a unit impulse at `t = 0`, a hammer pulse of peak 1 N (Hann
//! or half-sine) starting at `t = 0`, or a measured history: evenly spaced
//! samples (a CSV `time_s,force_n` or a UFF 58 time response read by the
//! command line). Between samples the force is taken as linear (a
//! first-order hold); the responses are exact for that force. Errors name
//! parameters (`duration_s`, `rate_hz`, `force.duration_s`) or the file and
//! its line; the command line adds its flags.

use crate::error::{self, Result};
use std::f64::consts::PI;

/// Steps a pulse must span at least, so that its samples show it (its
/// response is exact at any rate).
pub const MIN_PULSE_STEPS: f64 = 2.0;

/// Largest deviation of a force file's time from its even grid, as a
/// fraction of the step.
pub const EVEN_TOLERANCE: f64 = 0.01;

/// The samples of a record: `t_k = t0 + k / rate`, `k = 0..n_samples`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Record {
    /// Time of the first sample, s.
    pub t0_s: f64,
    /// Samples per second, Hz.
    pub rate_hz: f64,
    /// Number of samples.
    pub n_samples: usize,
}

impl Record {
    /// The record of `duration_s` from `t0_s` at `rate_hz`: samples
    /// `t0 + k / rate` below `t0 + duration`. Zero, negative or non-finite
    /// durations and rates are errors naming the parameter.
    pub fn new(t0_s: f64, duration_s: f64, rate_hz: f64) -> Result<Self> {
        error::positive("duration_s", duration_s)?;
        error::positive("rate_hz", rate_hz)?;
        error::finite("t0_s", t0_s)?;
        let n = (duration_s * rate_hz - 1e-9).ceil();
        if !(n.is_finite() && n < u32::MAX as f64) {
            return Err(error::invalid(
                "duration_s",
                error::num(duration_s),
                &format!(
                    "times rate_hz = {} is {} samples, more than {} (reduce the duration or the rate)",
                    error::num(rate_hz),
                    error::num(n),
                    u32::MAX
                ),
            ));
        }
        Ok(Self {
            t0_s,
            rate_hz,
            n_samples: (n as usize).max(1),
        })
    }

    /// The sample step, s.
    pub fn dt_s(&self) -> f64 {
        1.0 / self.rate_hz
    }

    /// The Nyquist frequency `rate / 2`, Hz.
    pub fn nyquist_hz(&self) -> f64 {
        0.5 * self.rate_hz
    }

    /// Time of sample k, s.
    pub fn time(&self, k: usize) -> f64 {
        self.t0_s + k as f64 / self.rate_hz
    }

    /// Every sample time, s.
    pub fn times(&self) -> Vec<f64> {
        (0..self.n_samples).map(|k| self.time(k)).collect()
    }

    /// The duration the record covers, `n_samples / rate`, s.
    pub fn duration_s(&self) -> f64 {
        self.n_samples as f64 / self.rate_hz
    }
}

/// A force history, N.
#[derive(Debug, Clone, PartialEq)]
pub enum Force {
    /// A unit impulse (1 N s) at `t = 0`.
    Impulse,
    /// `f(t) = (1 − cos(2π t / T)) / 2` for `0 ≤ t ≤ T`: peak 1 N at T/2.
    Hann {
        /// T, s.
        duration_s: f64,
    },
    /// `f(t) = sin(π t / T)` for `0 ≤ t ≤ T`: peak 1 N at T/2.
    HalfSine {
        /// T, s.
        duration_s: f64,
    },
    /// Evenly spaced samples `values[k]` at `t0 + k / rate`, zero outside.
    Samples {
        /// Time of the first sample, s.
        t0_s: f64,
        /// Samples per second, Hz.
        rate_hz: f64,
        /// Force, N.
        values: Vec<f64>,
        /// Where they came from, for metadata.
        source: String,
    },
}

impl Force {
    /// Checks a pulse's duration (`force.duration_s`).
    pub fn validate(&self) -> Result<()> {
        match self {
            Force::Hann { duration_s } | Force::HalfSine { duration_s } => {
                error::positive("force.duration_s", *duration_s)
            }
            _ => Ok(()),
        }
    }

    /// A short name: `impulse`, `hann`, `halfsine`, `file`.
    pub fn kind(&self) -> &'static str {
        match self {
            Force::Impulse => "impulse",
            Force::Hann { .. } => "hann",
            Force::HalfSine { .. } => "halfsine",
            Force::Samples { .. } => "file",
        }
    }

    /// Words for metadata.
    pub fn describe(&self) -> String {
        match self {
            Force::Impulse => "unit impulse, 1 N s at t = 0".into(),
            Force::Hann { duration_s } => format!(
                "Hann pulse (1 - cos(2 pi t / T)) / 2, T = {} s, peak 1 N at t = T/2",
                error::num(*duration_s)
            ),
            Force::HalfSine { duration_s } => format!(
                "half-sine pulse sin(pi t / T), T = {} s, peak 1 N at t = T/2",
                error::num(*duration_s)
            ),
            Force::Samples {
                t0_s,
                rate_hz,
                values,
                source,
            } => format!(
                "force history from {source}: {} samples from t = {} s at {} Hz",
                values.len(),
                error::num(*t0_s),
                error::num(*rate_hz)
            ),
        }
    }

    /// The bandwidth the default cut-off is a multiple of: the first zero
    /// of the pulse's spectrum (Hann `2/T`, half-sine `1.5/T`), Hz; `None`
    /// for an impulse or a sampled history (the Nyquist rule alone).
    pub fn bandwidth_hz(&self) -> Option<f64> {
        match self {
            Force::Hann { duration_s } => Some(2.0 / duration_s),
            Force::HalfSine { duration_s } => Some(1.5 / duration_s),
            _ => None,
        }
    }

    /// A sampled history's own rate, Hz.
    pub fn own_rate_hz(&self) -> Option<f64> {
        match self {
            Force::Samples { rate_hz, .. } => Some(*rate_hz),
            _ => None,
        }
    }

    /// Where the record starts: a history's first sample, else `t = 0`.
    pub fn start_s(&self) -> f64 {
        match self {
            Force::Samples { t0_s, .. } => *t0_s,
            _ => 0.0,
        }
    }

    /// Checks that `record` resolves the force: a pulse spans at least
    /// [`MIN_PULSE_STEPS`] steps.
    pub fn check_record(&self, record: &Record) -> Result<()> {
        if let Force::Hann { duration_s } | Force::HalfSine { duration_s } = self {
            let steps = duration_s * record.rate_hz;
            if steps < MIN_PULSE_STEPS {
                return Err(error::invalid(
                    "force.duration_s",
                    error::num(*duration_s),
                    &format!(
                        "spans {:.2} steps at rate_hz = {}; a pulse needs at least {MIN_PULSE_STEPS} (raise the rate, or use an impulse)",
                        steps,
                        error::num(record.rate_hz)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The pulse's value at `t`, N (0 outside the pulse).
    fn pulse(&self, t: f64) -> f64 {
        match *self {
            Force::Hann { duration_s: d } if (0.0..=d).contains(&t) => {
                0.5 * (1.0 - (2.0 * PI * t / d).cos())
            }
            Force::HalfSine { duration_s: d } if (0.0..=d).contains(&t) => (PI * t / d).sin(),
            _ => 0.0,
        }
    }

    /// The force at the record's samples and one more (`n_samples + 1`
    /// values, the last for the central difference at the end), N. An
    /// impulse is written as `1 / Δt` at `t = 0` (one step's worth of
    /// force carrying its 1 N s).
    pub fn samples(&self, record: &Record) -> Vec<f64> {
        let n = record.n_samples + 1;
        match self {
            Force::Impulse => {
                let mut v = vec![0.0; n];
                if record.t0_s == 0.0 {
                    v[0] = record.rate_hz;
                }
                v
            }
            Force::Hann { .. } | Force::HalfSine { .. } => {
                (0..n).map(|k| self.pulse(record.time(k))).collect()
            }
            Force::Samples { values, .. } => (0..n)
                .map(|k| values.get(k).copied().unwrap_or(0.0))
                .collect(),
        }
    }

    /// A history from a file's times (s) and values (N): finite, strictly
    /// increasing, evenly spaced within [`EVEN_TOLERANCE`] of a step, at
    /// least two samples. `line(k)` gives the line of sample k for
    /// messages (`None` when the format has no lines for samples).
    pub fn from_history(
        times_s: &[f64],
        values: &[f64],
        source: &str,
        line: impl Fn(usize) -> Option<usize>,
    ) -> Result<Force> {
        let at = |k: usize, why: String| error::file(source, line(k), why);
        if times_s.len() < 2 || times_s.len() != values.len() {
            return Err(error::file(
                source,
                None,
                format!(
                    "a force history needs at least two samples (time, force), found {}",
                    times_s.len().min(values.len())
                ),
            ));
        }
        for (k, (&t, &f)) in times_s.iter().zip(values).enumerate() {
            if !t.is_finite() {
                return Err(at(
                    k,
                    format!("time of sample {} is {t}, not a finite number", k + 1),
                ));
            }
            if !f.is_finite() {
                return Err(at(
                    k,
                    format!("force of sample {} is {f}, not a finite number", k + 1),
                ));
            }
            if k > 0 && t <= times_s[k - 1] {
                return Err(at(
                    k,
                    format!(
                        "time {} s of sample {} is not above the one before ({} s): times must increase",
                        t,
                        k + 1,
                        times_s[k - 1]
                    ),
                ));
            }
        }
        let n = times_s.len();
        let (t0, t1) = (times_s[0], times_s[n - 1]);
        // Step by step against the first step, then the whole record
        // against its mean step (no slow drift).
        let first = times_s[1] - t0;
        for k in 2..n {
            let step = times_s[k] - times_s[k - 1];
            if (step - first).abs() > EVEN_TOLERANCE * first {
                return Err(at(
                    k,
                    format!(
                        "the step from sample {} to {} is {} s, the first step {} s: a force history must be evenly spaced (within {} of a step)",
                        k,
                        k + 1,
                        error::num(step),
                        error::num(first),
                        EVEN_TOLERANCE
                    ),
                ));
            }
        }
        let dt = (t1 - t0) / (n - 1) as f64;
        for (k, &t) in times_s.iter().enumerate() {
            let dev = (t - (t0 + k as f64 * dt)).abs();
            if dev > EVEN_TOLERANCE * dt {
                return Err(at(
                    k,
                    format!(
                        "time {} s of sample {} is {:.3} steps off the even grid of step {} s from {} s: a force history must be evenly spaced (within {} of a step)",
                        t,
                        k + 1,
                        dev / dt,
                        error::num(dt),
                        t0,
                        EVEN_TOLERANCE
                    ),
                ));
            }
        }
        // A rate within 1e-9 of a round number (decimal times) is that
        // number.
        let rate = 1.0 / dt;
        let round: f64 = format!("{rate:.9e}").parse().unwrap_or(rate);
        let rate = if (round - rate).abs() <= 1e-9 * rate {
            round
        } else {
            rate
        };
        Ok(Force::Samples {
            t0_s: t0,
            rate_hz: rate,
            values: values.to_vec(),
            source: source.to_string(),
        })
    }
}

/// Parses a force CSV: `#` lines and one optional header row naming the
/// columns `time_s` and `force_n` (in either order; read by name, any other
/// names refused), then rows of two numbers in s and N (`time,force` where
/// there is no header). Returns the columns and the 1-based line of each
/// sample.
pub fn parse_csv(text: &str, name: &str) -> Result<(Vec<f64>, Vec<f64>, Vec<usize>)> {
    let (mut t, mut f, mut lines) = (Vec::new(), Vec::new(), Vec::new());
    let mut header_seen = false;
    // Column of the time and of the force.
    let mut at = (0usize, 1usize);
    for (i, raw) in text.lines().enumerate() {
        let l = raw.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let cols: Vec<&str> = l.split(',').map(str::trim).collect();
        let nums: Option<Vec<f64>> = cols.iter().map(|c| c.parse::<f64>().ok()).collect();
        match nums {
            Some(v) if v.len() == 2 => {
                t.push(v[at.0]);
                f.push(v[at.1]);
                lines.push(i + 1);
            }
            Some(v) => {
                return Err(error::file(
                    name,
                    Some(i + 1),
                    format!("expected two columns time_s,force_n, found {}", v.len()),
                ))
            }
            None if !header_seen && t.is_empty() => {
                let lower: Vec<String> = cols.iter().map(|c| c.to_ascii_lowercase()).collect();
                let pos = |n: &str| lower.iter().position(|c| c == n);
                match (cols.len(), pos("time_s"), pos("force_n")) {
                    (2, Some(a), Some(b)) => at = (a, b),
                    _ => {
                        return Err(error::file(
                            name,
                            Some(i + 1),
                            format!(
                                "the header `{l}` does not name the columns time_s and force_n (s and N): a force history is read by its column names"
                            ),
                        ))
                    }
                }
                header_seen = true;
            }
            None => {
                return Err(error::file(
                    name,
                    Some(i + 1),
                    format!("`{l}` is not two numbers time_s,force_n"),
                ))
            }
        }
    }
    Ok((t, f, lines))
}
