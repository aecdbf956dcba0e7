//! The response at one point: the kept modes' sums for an impulse, a
//! pulse (closed form per mode) or a history (hold kernels and the
//! convolution), plus the direct terms of the residual and the jumps.

use super::{convolve2, hold_kappa, hold_psi, DecaySums, Force, Kept, Record, TimeBackend, C};
use crate::error::{self, Result};
use crate::model::transient::TimeSet;
use std::f64::consts::PI;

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
pub(super) fn force_and_derivatives(force: &Force, record: &Record, f: &[f64]) -> [Vec<f64>; 3] {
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
pub(super) fn modal_part(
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
