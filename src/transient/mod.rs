//! Time domain: the response to an impulse or any force history by modal
//! superposition in time (docs/model.md §7), at one point and along the
//! circumference.
//!
//! **Modes.** A model's modal set becomes time-domain modes
//! ([`crate::model::transient`]): `h(t) = Σ_r 2 Re(a_r e^{s_r t})`, the
//! declared viscous equivalents (plate: one viscous mode per hysteretic
//! pole with the same magnitude response; ring: the real per-order system
//! with `G_n = Im S_n / (ρh ω_n)`).
//!
//! **Which modes, and the rest.** An impulse at a point excites every
//! mode, and the plate's point response to one contains `Y∞ δ(t)`, so "all
//! modes" has no limit. Modes whose natural frequency `|s_r| / 2π` is at or
//! below a cut-off are kept; by default the cut-off is the lower of
//! [`CUTOFF_NYQUIST_FRACTION`] × the Nyquist frequency and
//! [`CUTOFF_BANDWIDTH_MULTIPLE`] × the force's bandwidth (the first zero of
//! a pulse's spectrum). The modes left out, far above what the force
//! excites, follow it quasi-statically: their static flexibility
//! `F = Σ_out H_r(0)` times the force, differentiated for velocity and
//! acceleration. A kept mode above the Nyquist frequency is an error.
//!
//! **The sums.** An impulse gives the impulse response itself (its value
//! at `t = 0` is the limit `t → 0+`). A pulse (Hann, half-sine) is a sum
//! of exponentials `Σ_p c_p e^{p t}` on `[0, T]`, so each mode's response
//! to it is closed form: during the pulse
//! `2 Re(a Σ_p c_p (e^{p t} − e^{s t}) / (p − s))`, after it a free decay
//! from `T` with coefficient `a Σ_p c_p (e^{pT} − e^{sT}) / (p − s)`; the
//! `e^{s t}` parts are decaying sums over modes × samples and the
//! `e^{p t}` parts cost one sum over modes per exponential. For a force
//! sampled every Δt (a history) and linear between samples,
//! the response is exactly `y_k = Σ_j f_j φ_{k−j}`, with `φ` the response
//! to a unit triangle of half-width Δt. For `m ≥ 1`,
//! `φ_m = Σ_r 2 Re(a_r κ_r e^{s_r m Δt})` with
//! `κ_r = Δt (2 sinh(z/2) / z)²`, `z = s_r Δt`: the same decaying sum as
//! the impulse response, with modified coefficients. It runs over modes ×
//! samples on a [`TimeBackend`] (the f64 CPU reference, or the GPU). Lag 0
//! (the triangle half applied) is `Σ 2 Re(a_r Δt ψ(z))`,
//! `ψ(z) = (e^z − 1 − z) / z²`, on the host. The convolution is direct for
//! short forces and FFT-based for long ones, padded so that nothing wraps.
//!
//! **Direct terms.** With `J0 = Σ_kept 2 Re a` (zero unless a ring order
//! is split by the cut-off), `J1 = Σ_kept 2 Re(a s)` and `F` the residual:
//! `x += F f`, `v += J0 f + F ḟ`, `a += J1 f + J0 ḟ + F f̈`, with a
//! pulse's exact derivatives (the mean of both sides where one jumps; a
//! half-sine's `f̈` also holds delta terms at 0 and T, not sampled) and
//! central differences of a history's samples. For an impulse these are
//! delta terms at `t = 0`, reported, not sampled.

/// The CPU time backend, [`crate::sweep::time::cpu`].
pub use crate::sweep::time::cpu;
pub use crate::sweep::time::{DecaySums, TimeBackend};
pub mod force;

pub use force::{Force, Record};

use crate::error::{self, Result};
use crate::map;
use crate::model::transient::{self as tm, TimeMode, TimeSet};
use crate::model::{cos_pi, plate};
use crate::problem::{Model, Problem};
use num_complex::Complex64;
use rustfft::FftPlanner;
use std::f64::consts::PI;

type C = Complex64;

/// The default cut-off is at most this fraction of the Nyquist frequency
/// (kept modes have at least four samples per period).
pub const CUTOFF_NYQUIST_FRACTION: f64 = 0.5;

/// ... and at most this multiple of the force's bandwidth.
pub const CUTOFF_BANDWIDTH_MULTIPLE: f64 = 4.0;

/// Forces of at most this many samples are convolved directly.
const DIRECT_CONVOLUTION_MAX: usize = 256;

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
fn finite_model(model: &Model) -> Result<()> {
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

fn rename(e: error::Error, name: &str) -> error::Error {
    match e {
        error::Error::InvalidParameter { value, reason, .. } => error::Error::InvalidParameter {
            name: name.to_string(),
            value,
            reason,
        },
        e => e,
    }
}

/// `κ(z) / Δt = (2 sinh(z/2) / z)²`: the triangle of half-width Δt seen by
/// a mode of exponent `z / Δt`.
pub fn hold_kappa(z: C) -> C {
    if z.norm() < 0.5 {
        // Σ_k 2 z^{2k} / (2k + 2)!
        let z2 = z * z;
        let mut term = C::new(1.0, 0.0);
        let mut sum = term;
        for k in 1..12 {
            let k = k as f64;
            term = term * z2 / ((2.0 * k + 1.0) * (2.0 * k + 2.0));
            sum += term;
        }
        sum
    } else {
        let h = (z * 0.5).exp() - (-z * 0.5).exp();
        (h / z) * (h / z)
    }
}

/// `ψ(z) = (e^z − 1 − z) / z²`: the triangle's rising half, seen at its
/// peak.
pub fn hold_psi(z: C) -> C {
    if z.norm() < 0.5 {
        // Σ_k z^k / (k + 2)!
        let mut term = C::new(0.5, 0.0);
        let mut sum = term;
        for k in 1..20 {
            term = term * z / (k as f64 + 2.0);
            sum += term;
        }
        sum
    } else {
        (z.exp() - 1.0 - z) / (z * z)
    }
}

/// A response sampled on a record.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Response {
    /// Displacement, m (per N s for an impulse).
    pub disp_m: Vec<f64>,
    /// Velocity, m/s.
    pub vel_m_s: Vec<f64>,
    /// Acceleration, m/s².
    pub acc_m_s2: Vec<f64>,
}

/// `Σ_{j ≤ k} f_j g_{k−j}` for `k < n`: direct for short `f`, else by FFT
/// (rustfft, f64) padded to at least `len(f) + n − 1` so nothing wraps.
/// Two kernels at once (`g1`, `g2`).
pub fn convolve2(f: &[f64], g1: &[f64], g2: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let n = g1.len();
    let f = &f[..f.len().min(n)];
    // Leading zeros shift the result (so that nothing, not even FFT
    // rounding, appears before the force); trailing zeros add nothing.
    let Some(lead) = f.iter().position(|&v| v != 0.0) else {
        return (vec![0.0; n], vec![0.0; n]);
    };
    let last = f.iter().rposition(|&v| v != 0.0).map_or(0, |i| i + 1);
    if lead > 0 {
        let (t1, t2) = convolve2(&f[lead..last], &g1[..n - lead], &g2[..n - lead]);
        let pad = |t: Vec<f64>| {
            let mut v = vec![0.0; lead];
            v.extend(t);
            v
        };
        return (pad(t1), pad(t2));
    }
    let f = &f[..last];
    if f.len() <= DIRECT_CONVOLUTION_MAX {
        let (mut y1, mut y2) = (vec![0.0; n], vec![0.0; n]);
        for (j, &fj) in f.iter().enumerate() {
            if fj == 0.0 {
                continue;
            }
            for k in j..n {
                y1[k] += fj * g1[k - j];
                y2[k] += fj * g2[k - j];
            }
        }
        return (y1, y2);
    }
    let len = (f.len() + n - 1).next_power_of_two();
    let mut planner = FftPlanner::<f64>::new();
    let fwd = planner.plan_fft_forward(len);
    let inv = planner.plan_fft_inverse(len);
    let mut fs: Vec<C> = (0..len)
        .map(|i| C::new(f.get(i).copied().unwrap_or(0.0), 0.0))
        .collect();
    // Both real kernels in one complex transform: g1 + i g2.
    let mut gs: Vec<C> = (0..len)
        .map(|i| {
            C::new(
                g1.get(i).copied().unwrap_or(0.0),
                g2.get(i).copied().unwrap_or(0.0),
            )
        })
        .collect();
    fwd.process(&mut fs);
    fwd.process(&mut gs);
    for (g, f) in gs.iter_mut().zip(&fs) {
        *g *= *f;
    }
    inv.process(&mut gs);
    let scale = 1.0 / len as f64;
    (
        gs[..n].iter().map(|c| c.re * scale).collect(),
        gs[..n].iter().map(|c| c.im * scale).collect(),
    )
}

/// Bytes a response of `n_samples` takes while it is computed (kernels,
/// FFT buffers, outputs, force samples), for the memory budget.
pub fn response_bytes(n_samples: usize, force_len: usize) -> u128 {
    let fft = (n_samples + force_len).next_power_of_two() as u128 * 16 * 2;
    n_samples as u128 * 8 * 9 + fft + force_len as u128 * 8
}

/// A pulse as `Σ_p c_p e^{p t}` on `[0, T]`: `(T, [(c_p, p)])`.
fn exponentials(force: &Force) -> Option<(f64, Vec<(C, C)>)> {
    match *force {
        Force::Hann { duration_s: t } => {
            let w = 2.0 * PI / t;
            Some((
                t,
                vec![
                    (C::new(0.5, 0.0), C::new(0.0, 0.0)),
                    (C::new(-0.25, 0.0), C::new(0.0, w)),
                    (C::new(-0.25, 0.0), C::new(0.0, -w)),
                ],
            ))
        }
        Force::HalfSine { duration_s: t } => {
            let w = PI / t;
            // sin(w t) = (e^{iwt} − e^{−iwt}) / 2i
            Some((
                t,
                vec![
                    (C::new(0.0, -0.5), C::new(0.0, w)),
                    (C::new(0.0, 0.5), C::new(0.0, -w)),
                ],
            ))
        }
        _ => None,
    }
}

/// `(e^{pT} − e^{sT}) / (p − s)` without cancellation: `e^{sT} T E1((p − s) T)`
/// with `E1(z) = (e^z − 1) / z` where `Re z` is small, the plain form
/// where `e^{sT}` is negligible beside `e^{pT}`.
fn pulse_gain(p: C, s: C, t: f64) -> C {
    let z = (p - s) * t;
    if z.re > 1.0 {
        return ((p * t).exp() - (s * t).exp()) / (p - s);
    }
    let e1 = if z.norm() < 0.5 {
        // Σ_k z^k / (k + 1)!
        let mut term = C::new(1.0, 0.0);
        let mut sum = term;
        for k in 1..20 {
            term = term * z / (k as f64 + 1.0);
            sum += term;
        }
        sum
    } else {
        (z.exp() - 1.0) / z
    };
    (s * t).exp() * t * e1
}

/// The force at every sample and its first and second derivatives: exact
/// for a pulse (the mean of the two sides where a derivative jumps, at
/// `t = 0` and `t = T`), central differences of the samples for a history
/// (linear between samples), zero for an impulse.
fn force_and_derivatives(force: &Force, record: &Record, f: &[f64]) -> [Vec<f64>; 3] {
    let n = record.n_samples;
    let dt = record.dt_s();
    match *force {
        Force::Impulse => [vec![0.0; n], vec![0.0; n], vec![0.0; n]],
        Force::Hann { duration_s: t } | Force::HalfSine { duration_s: t } => {
            let hann = matches!(force, Force::Hann { .. });
            let mut out = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
            for k in 0..n {
                let tk = record.time(k);
                let at = |x: f64| (tk - x).abs() <= 1e-9 * dt;
                if tk > t && !at(t) {
                    break;
                }
                // One-sided values inside the pulse; halved at its ends.
                let half = if at(0.0) || at(t) { 0.5 } else { 1.0 };
                let (d1, d2) = if hann {
                    let w = 2.0 * PI / t;
                    (0.5 * w * (w * tk).sin(), 0.5 * w * w * (w * tk).cos())
                } else {
                    let w = PI / t;
                    (w * (w * tk).cos(), -w * w * (w * tk).sin())
                };
                out[0][k] = f[k];
                out[1][k] = half * d1;
                out[2][k] = half * d2;
            }
            out
        }
        Force::Samples { .. } => {
            let fk = |k: isize| -> f64 {
                if k < 0 {
                    0.0
                } else {
                    f.get(k as usize).copied().unwrap_or(0.0)
                }
            };
            let mut out = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
            for k in 0..n {
                let i = k as isize;
                out[0][k] = fk(i);
                out[1][k] = (fk(i + 1) - fk(i - 1)) * (0.5 / dt);
                out[2][k] = (fk(i + 1) - 2.0 * fk(i) + fk(i - 1)) / (dt * dt);
            }
            out
        }
    }
}

/// The response of the kept modes alone (no direct terms) to `force`:
/// the impulse response; a pulse's response in closed form per mode; or a
/// sampled history's through the hold kernels and the convolution.
fn modal_part(
    backend: &mut dyn TimeBackend,
    set: &TimeSet,
    force: &Force,
    record: &Record,
    f: &[f64],
    progress: &(dyn Fn(u64) + Sync),
) -> Result<DecaySums> {
    let dt = record.dt_s();
    let n = record.n_samples;
    if let Force::Impulse = force {
        return backend.decay_sums(set, dt, n, progress);
    }
    if let Some((t_pulse, terms)) = exponentials(force) {
        // During the pulse (t_k < T): Σ_p 2 Re(c_p e^{p t} Σ_r a s^q / (p − s))
        // on the host, and the decaying sum of b_r = −a_r Σ_p c_p / (p − s_r)
        // on the backend. After it: the decaying sum of
        // a_r Σ_p c_p (e^{pT} − e^{s_r T}) / (p − s_r) from T.
        // The first sample at or after T.
        let mut k_end = ((t_pulse * record.rate_hz).ceil() as usize).min(n);
        while k_end > 0 && record.time(k_end - 1) >= t_pulse {
            k_end -= 1;
        }
        while k_end < n && record.time(k_end) < t_pulse {
            k_end += 1;
        }
        for r in 0..set.len() {
            let s = set.mode(r).s;
            if let Some(&(_, p)) = terms
                .iter()
                .find(|(_, p)| (p - s).norm() <= 1e-12 * s.norm())
            {
                return Err(error::invalid(
                    "force.duration_s",
                    error::num(t_pulse),
                    &format!(
                        "puts the pulse's frequency {} Hz on an undamped mode: its response grows without bound",
                        error::num(p.im / (2.0 * PI))
                    ),
                ));
            }
        }
        let inside =
            set.map_coefficients(|m| -m.a * terms.iter().map(|&(c, p)| c / (p - m.s)).sum::<C>());
        let mut d_in = backend.decay_sums(&inside, dt, k_end.max(1), progress)?;
        d_in.x.truncate(k_end);
        d_in.v.truncate(k_end);
        d_in.a.truncate(k_end);
        for &(c, p) in &terms {
            let mut amp = [C::new(0.0, 0.0); 3];
            for r in 0..set.len() {
                let m = set.mode(r);
                let base = m.a / (p - m.s);
                amp[0] += base;
                amp[1] += base * m.s;
                amp[2] += base * m.s * m.s;
            }
            for k in 0..k_end {
                let e = (p * record.time(k)).exp() * c;
                d_in.x[k] += 2.0 * (e * amp[0]).re;
                d_in.v[k] += 2.0 * (e * amp[1]).re;
                d_in.a[k] += 2.0 * (e * amp[2]).re;
            }
        }
        if k_end < n {
            let delta = record.time(k_end) - t_pulse;
            let after = set.map_coefficients(|m| {
                m.a * terms
                    .iter()
                    .map(|&(c, p)| c * pulse_gain(p, m.s, t_pulse))
                    .sum::<C>()
                    * (m.s * delta).exp()
            });
            let d = backend.decay_sums(&after, dt, n - k_end, progress)?;
            d_in.x.extend(d.x);
            d_in.v.extend(d.v);
            d_in.a.extend(d.a);
        }
        return Ok(d_in);
    }
    let held = set.map_coefficients(|m| m.a * hold_kappa(m.s * dt) * dt);
    let mut d = backend.decay_sums(&held, dt, n, progress)?;
    let mut lag0 = [0.0; 3];
    for r in 0..set.len() {
        let m = set.mode(r);
        let c = m.a * hold_psi(m.s * dt) * dt;
        lag0[0] += 2.0 * c.re;
        lag0[1] += 2.0 * (c * m.s).re;
        lag0[2] += 2.0 * (c * m.s * m.s).re;
    }
    d.x[0] = lag0[0];
    d.v[0] = lag0[1];
    d.a[0] = lag0[2];
    let (x, v) = convolve2(f, &d.x, &d.v);
    let (a, _) = convolve2(f, &d.a, &vec![0.0; n]);
    Ok(DecaySums { x, v, a })
}

/// [`modal_part`] plus the direct terms: `x += F f`, `v += J0 f + F ḟ`,
/// `a += J1 f + J0 ḟ + F f̈`.
fn respond_groups(
    backend: &mut dyn TimeBackend,
    kept: &Kept,
    force: &Force,
    record: &Record,
    f: &[f64],
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Response> {
    let DecaySums {
        x: mut dx,
        v: mut dv,
        a: mut da,
    } = modal_part(backend, &kept.set, force, record, f, progress)?;
    let [f0, f1, f2] = force_and_derivatives(force, record, f);
    let (fr, j0, j1) = (kept.residual_m_n, kept.jump0, kept.jump1);
    for k in 0..record.n_samples {
        dx[k] += fr * f0[k];
        dv[k] += j0 * f0[k] + fr * f1[k];
        da[k] += j1 * f0[k] + j0 * f1[k] + fr * f2[k];
    }
    Ok(Response {
        disp_m: dx,
        vel_m_s: dv,
        acc_m_s2: da,
    })
}

/// The response of the kept modes and the residual to `force` on `record`
/// (the force sampled there), on `backend`. A sample that is not finite is
/// an error naming it.
pub fn respond(
    backend: &mut dyn TimeBackend,
    kept: &Kept,
    force: &Force,
    record: &Record,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Response> {
    force.check_record(record)?;
    let f = force.samples(record);
    let r = respond_groups(backend, kept, force, record, &f, progress)?;
    for (what, v) in [
        ("displacement", &r.disp_m),
        ("velocity", &r.vel_m_s),
        ("acceleration", &r.acc_m_s2),
    ] {
        if let Some(k) = v.iter().position(|y| !y.is_finite()) {
            return Err(error::invalid(
                &format!("{what} response"),
                v[k],
                &format!(
                    "is not finite at sample {k} (t = {} s): the modes or the force are beyond the range of f64",
                    record.time(k)
                ),
            ));
        }
    }
    Ok(r)
}

/// A group of modes sharing one circumferential order, without the
/// circumferential factor, for line maps.
struct Group {
    /// The order (m for the plate, n for the ring).
    order: usize,
    kept: Kept,
}

/// The circumferential orders of `model` as groups of time modes (residues
/// without the factor `ε cos(k (x − x0))`), and the series' period and
/// reference position (the drive's, or 0 in the plate's cosine basis).
fn groups(
    model: &Model,
    cutoff_hz: f64,
    nyquist_hz: f64,
    budget_bytes: u128,
) -> Result<(Vec<Group>, f64, f64)> {
    finite_model(model)?;
    model.check_budget(budget_bytes)?;
    let mut out = Vec::new();
    match model {
        Model::Plate(p) => {
            let trunc = plate::Truncation {
                m_max: p.m_max.finite_or(0),
                n_max: p.n_max,
            };
            let s = map::plate_series(&p.params, trunc, p.basis, p.drive, p.resp.y_m);
            for m in 0..s.orders() {
                let mut kept = Kept::new(cutoff_hz);
                for r in s.offsets[m]..s.offsets[m + 1] {
                    let q = s.set.residue(r).re;
                    if q == 0.0 {
                        kept.n_silent += 1;
                        continue;
                    }
                    let name = || format!("plate mode (m, n) = ({m}, {})", r - s.offsets[m] + 1);
                    let mode = tm::plate_mode(s.set.pole(r), q).map_err(|e| rename(e, &name()))?;
                    kept.offer(mode, nyquist_hz, name)?;
                }
                out.push(Group { order: m, kept });
            }
            Ok((out, s.period, s.x0))
        }
        Model::Ring(r) => {
            for n in 0..=r.n_max.finite_or(0) {
                let mut kept = Kept::new(cutoff_hz);
                for (j, m) in tm::ring_line_modes(&r.params, r.form, n)?
                    .into_iter()
                    .enumerate()
                {
                    kept.offer(m, nyquist_hz, || {
                        format!("ring mode n = {n}, root {}", j + 1)
                    })?;
                }
                out.push(Group { order: n, kept });
            }
            Ok((out, 2.0 * PI, r.points.drive_rad))
        }
    }
}

/// Positions of a line map: `nx` angles from the drive point, degrees,
/// `−180 + 360 j / nx`.
pub fn map_angles_deg(nx: usize) -> Vec<f64> {
    (0..nx)
        .map(|j| -180.0 + 360.0 * j as f64 / nx as f64)
        .collect()
}

/// Bytes a line map of `nx` points over `n_samples` takes, for the budget.
pub fn map_bytes(n_samples: usize, nx: usize, force_len: usize) -> u128 {
    (n_samples as u128) * (nx as u128) * 8 + response_bytes(n_samples, force_len)
}

/// The velocity along the circumference through the response point (the
/// plate at the response's y, the ring at every θ), at `nx` positions
/// `map_angles_deg(nx)` from the drive, on the CPU in f64:
/// `[sample * nx + position]`, m/s. Each circumferential order's time
/// response is computed once and spread over the positions with its factor
/// `ε cos(k (x − x0))`; its left-out modes join the residual there.
pub fn line_map(
    model: &Model,
    force: &Force,
    record: &Record,
    cutoff_hz: f64,
    nx: usize,
    budget_bytes: u128,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Vec<f64>> {
    force.check_record(record)?;
    let (groups, period, x0) = groups(model, cutoff_hz, record.nyquist_hz(), budget_bytes)?;
    let n = record.n_samples;
    let f = force.samples(record);
    let drive = match model {
        Model::Plate(p) => p.drive.x_m,
        Model::Ring(r) => r.points.drive_rad,
    };
    let pos: Vec<f64> = map_angles_deg(nx)
        .iter()
        .map(|a| drive + a / 360.0 * period)
        .collect();
    let mut out = vec![0.0; n * nx];
    let mut cpu = cpu::CpuTime;
    let mut direct0 = vec![0.0; nx];
    let mut direct1 = vec![0.0; nx];
    for g in &groups {
        let eps = if g.order == 0 { 1.0 } else { 2.0 };
        // ε cos(k (x − x0)) = ε cos(π · 2 order (x − x0) / period), reduced
        // exactly.
        let fac: Vec<f64> = pos
            .iter()
            .map(|x| eps * cos_pi(2.0 * g.order as f64 * ((x - x0) / period)))
            .collect();
        for (j, c) in fac.iter().enumerate() {
            direct0[j] += c * g.kept.jump0;
            direct1[j] += c * g.kept.residual_m_n;
        }
        progress(1);
        if g.kept.set.is_empty() {
            continue;
        }
        let v = modal_part(&mut cpu, &g.kept.set, force, record, &f, &|_| {})?.v;
        for (k, vk) in v.iter().enumerate() {
            let row = &mut out[k * nx..(k + 1) * nx];
            for (o, c) in row.iter_mut().zip(&fac) {
                *o += c * vk;
            }
        }
    }
    // The direct terms: J0 f + F ḟ at each position (an impulse's are
    // delta terms at t = 0, not sampled).
    let [f0, f1, _] = force_and_derivatives(force, record, &f);
    for k in 0..n {
        let row = &mut out[k * nx..(k + 1) * nx];
        for j in 0..nx {
            row[j] += direct0[j] * f0[k] + direct1[j] * f1[k];
        }
    }
    if let Some(i) = out.iter().position(|v| !v.is_finite()) {
        return Err(error::invalid(
            "line map",
            out[i],
            &format!("is not finite at sample {} position {}", i / nx, i % nx),
        ));
    }
    Ok(out)
}

/// How many circumferential orders a line map of `model` computes (for
/// progress).
pub fn map_orders(model: &Model) -> u64 {
    match model {
        Model::Plate(p) => p.m_max.finite_or(0) as u64 + 1,
        Model::Ring(r) => r.n_max.finite_or(0) as u64 + 1,
    }
}
