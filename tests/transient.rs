//! The time domain (docs/model.md §7): modal responses against a damped
//! oscillator's closed form, the inverse FFT of the viscous FRF, direct
//! numerical integration of the ring's per-order system and a static solve;
//! causality, ring-down rates, bad inputs, the GPU against the CPU and the
//! command line.

use crate::common::tiresweep;
use nalgebra::Matrix2;
use num_complex::Complex64 as C;
use rustfft::FftPlanner;
use std::f64::consts::PI;
use tiresweep::model::plate::{self, Basis, PlateParams, PlatePoint, Truncation};
use tiresweep::model::ring::{self, PressureForm, RingParams, RingPoints};
use tiresweep::model::transient::{self as tm, TimeMode, TimeSet};
use tiresweep::problem::{Model, Order, PlateProblem, RingProblem};
use tiresweep::transient::{self, cpu::CpuTime, Force, Kept, Record, TimeBackend};

const BUDGET: u128 = 1 << 30;

fn centre(p: &PlateParams) -> PlatePoint {
    PlatePoint {
        x_m: 0.0,
        y_m: p.ly_m / 2.0,
    }
}

fn plate_model(p: PlateParams, m_max: usize, n_max: usize) -> Model {
    Model::Plate(PlateProblem {
        rotation: tiresweep::model::rolling::Rotation::REST,
        params: p,
        m_max: Order::Finite(m_max),
        n_max,
        n_tol: None,
        basis: Basis::Full,
        drive: centre(&p),
        resp: centre(&p),
    })
}

fn ring_model(p: RingParams, n_max: usize, resp_deg: f64) -> Model {
    Model::Ring(RingProblem {
        rotation: tiresweep::model::rolling::Rotation::REST,
        params: p,
        form: PressureForm::Prestress,
        n_max: Order::Finite(n_max),
        points: RingPoints {
            drive_rad: 1.5 * PI,
            resp_rad: resp_deg.to_radians(),
        },
    })
}

fn peak(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()))
}

/// One plate mode's impulse response against the damped oscillator
/// `x = R e^{−ζ ω_n t} sin(ω_d t) / ω_d`, `ω_d = ω_n sqrt(1 − ζ²)`, written
/// from ω_n and ζ alone, sample by sample, with its velocity and
/// acceleration.
#[test]
fn one_mode_is_a_damped_oscillator_sample_by_sample() {
    let (wn, zeta, r): (f64, f64, f64) = (2.0 * PI * 250.0, 0.04, 0.37);
    // The hysteretic pole whose viscous equivalent has (ω_n, ζ):
    // α = ω_n (sqrt(1 − ζ²) + i ζ), Λ = α².
    let alpha = C::new(wn * (1.0 - zeta * zeta).sqrt(), wn * zeta);
    let mode = tm::plate_mode(alpha * alpha, r).unwrap();
    assert!((mode.natural_rad_s() - wn).abs() < 1e-9 * wn);
    assert!((mode.damping_ratio() - zeta).abs() < 1e-12);
    let mut kept = Kept::new(1e4);
    kept.offer(mode, 5e4, || "mode".into()).unwrap();
    let record = Record::new(0.0, 0.2, 1e5).unwrap();
    let y = transient::respond(&mut CpuTime, &kept, &Force::Impulse, &record, &|_| {}).unwrap();
    let wd = wn * (1.0 - zeta * zeta).sqrt();
    let sg = zeta * wn;
    let (mut ex, mut ev, mut ea) = (0.0f64, 0.0f64, 0.0f64);
    for (k, t) in record.times().into_iter().enumerate() {
        let e = (-sg * t).exp();
        let (s, c) = (wd * t).sin_cos();
        let x = r * e * s / wd;
        let v = r * e * (c - sg / wd * s);
        let a = r * e * ((sg * sg - wd * wd) / wd * s - 2.0 * sg * c);
        ex = ex.max((y.disp_m[k] - x).abs());
        ev = ev.max((y.vel_m_s[k] - v).abs());
        ea = ea.max((y.acc_m_s2[k] - a).abs());
    }
    let (px, pv, pa) = (r / wd, r, r * wn);
    eprintln!(
        "one mode, 20000 samples: max error x {:.2e}, v {:.2e}, a {:.2e} of peak",
        ex / px,
        ev / pv,
        ea / pa
    );
    assert!(ex < 1e-12 * px && ev < 1e-12 * pv && ea < 1e-12 * pa);
}

/// The ring's partial fractions against the direct 2×2 inverse of
/// `s² + sG + K` at points of the complex plane.
#[test]
fn ring_partial_fractions_match_the_direct_inverse() {
    let p = RingParams::reference();
    for n in [0usize, 1, 2, 5, 20, 150] {
        let o = tm::ring_order(&p, PressureForm::Prestress, n).unwrap();
        let modes = o.modes().unwrap();
        for s in [C::new(0.0, 300.0), C::new(-50.0, 4000.0), C::new(10.0, 0.5)] {
            let sum: C = modes
                .iter()
                .map(|m| m.a / (s - m.s) + m.a.conj() / (s - m.s.conj()))
                .sum();
            let direct = o.transfer(s);
            assert!(
                (sum - direct).norm() < 1e-10 * direct.norm(),
                "n = {n}, s = {s}: {sum} vs {direct}"
            );
        }
    }
}

/// `F(ω) = ∫_0^T (1 − cos(2π t / T)) / 2 e^{−iωt} dt`, closed form.
fn hann_spectrum(w: f64, t: f64) -> C {
    // ∫_0^T e^{−iνt} dt = T e^{−iνT/2} sinc(νT/2), stable at ν = 0.
    let e = |nu: f64| {
        let x = 0.5 * nu * t;
        let sinc = if x.abs() < 1e-8 { 1.0 } else { x.sin() / x };
        C::from_polar(t * sinc, -x)
    };
    let om = 2.0 * PI / t;
    e(w) * 0.5 - e(w - om) * 0.25 - e(w + om) * 0.25
}

/// `y(t_k) = (1 / (N Δt)) Σ_j X(ω_j) F(ω_j) e^{iω_j t_k}`, the inverse FFT
/// of a frequency response times the Hann spectrum, for displacement,
/// velocity and acceleration (`X`, `iωX`, `−ω²X`), on a grid `fine` times
/// denser than the record (so that the spectrum beyond its Nyquist
/// frequency is negligible), read back at the record's samples.
fn ifft_reference(
    n: usize,
    dt: f64,
    fine: usize,
    t_pulse: f64,
    x_frf: impl Fn(f64) -> C,
) -> [Vec<f64>; 3] {
    let nf = n * fine;
    let dtf = dt / fine as f64;
    let fft = FftPlanner::<f64>::new().plan_fft_inverse(nf);
    let dw = 2.0 * PI / (nf as f64 * dtf);
    let spectrum: Vec<C> = (0..nf)
        .map(|j| {
            let jj = if j <= nf / 2 {
                j as f64
            } else {
                j as f64 - nf as f64
            };
            let w = jj * dw;
            x_frf(w) * hann_spectrum(w, t_pulse)
        })
        .collect();
    let mut out: [Vec<f64>; 3] = Default::default();
    for (q, o) in out.iter_mut().enumerate() {
        let mut buf: Vec<C> = spectrum
            .iter()
            .enumerate()
            .map(|(j, x)| {
                let jj = if j <= nf / 2 {
                    j as f64
                } else {
                    j as f64 - nf as f64
                };
                x * C::new(0.0, jj * dw).powi(q as i32)
            })
            .collect();
        // The Nyquist bin of a real signal: its real part.
        buf[nf / 2] = C::new(buf[nf / 2].re, 0.0);
        fft.process(&mut buf);
        *o = buf
            .iter()
            .step_by(fine)
            .map(|c| c.re / (nf as f64 * dtf))
            .collect();
    }
    out
}

fn check_hann(label: &str, model: &Model, x_frf: impl Fn(f64) -> C, slowest: f64) {
    let (rate, t_pulse, n) = (2e4, 0.02, 1usize << 14);
    let dt = 1.0 / rate;
    assert!(
        n as f64 * dt * slowest > 10.0,
        "{label}: the record must exceed ten decay times"
    );
    let record = Record::new(0.0, n as f64 * dt, rate).unwrap();
    assert_eq!(record.n_samples, n);
    let force = Force::Hann {
        duration_s: t_pulse,
    };
    let kept =
        transient::time_modes(model, record.nyquist_hz(), record.nyquist_hz(), BUDGET).unwrap();
    assert_eq!(kept.n_left, 0);
    let y = transient::respond(&mut CpuTime, &kept, &force, &record, &|_| {}).unwrap();
    let r = ifft_reference(n, dt, 16, t_pulse, x_frf);
    for (q, (got, name)) in [
        (&y.disp_m, "displacement"),
        (&y.vel_m_s, "velocity"),
        (&y.acc_m_s2, "acceleration"),
    ]
    .into_iter()
    .enumerate()
    {
        let e = max_diff(got, &r[q]) / peak(&r[q]);
        eprintln!(
            "{label} Hann 20 ms, {n} samples at 20 kHz ({:.1} decay times): {name} max error {e:.2e} of its peak",
            n as f64 * dt * slowest
        );
        assert!(e < 1e-6, "{label} {name}: {e:e}");
    }
}

/// A Hann pulse on the ring (n ≤ 6, every mode kept) against the inverse
/// FFT of the ring's viscous FRF, the direct 2×2 inverse of
/// `K + iωG − ω²` per order, times the pulse's spectrum, on a record of
/// twenty decay times of the slowest mode.
#[test]
fn hann_response_of_the_ring_matches_the_inverse_fft_of_its_viscous_frf() {
    let p = RingParams::reference();
    let model = ring_model(p, 6, 270.0);
    let orders: Vec<_> = (0..=6)
        .map(|n| tm::ring_order(&p, PressureForm::Prestress, n).unwrap())
        .collect();
    let scale = ring::residue_scale(&p);
    let frf = |w: f64| -> C {
        orders
            .iter()
            .map(|o| {
                let eps = if o.n == 0 { 1.0 } else { 2.0 };
                o.transfer(C::new(0.0, w)) * (eps * scale)
            })
            .sum()
    };
    let slowest = orders
        .iter()
        .flat_map(|o| o.modes().unwrap())
        .map(|m| -m.s.re)
        .fold(f64::INFINITY, f64::min);
    check_hann("ring", &model, frf, slowest);
}

/// The same for plate modes (m ≤ 30, n ≤ 3) against
/// `Σ R / (|Λ| + 2i Im(√Λ) ω − ω²)`, docs/model.md §7's viscous mode.
#[test]
fn hann_response_of_the_plate_matches_the_inverse_fft_of_its_viscous_frf() {
    let p = PlateParams::reference();
    let model = plate_model(p, 30, 3);
    let c = centre(&p);
    let set = plate::modal_set(
        &p,
        Truncation {
            m_max: 30,
            n_max: 3,
        },
        Basis::Full,
        c,
        c,
    );
    let frf = |w: f64| -> C {
        (0..set.len())
            .map(|r| {
                let l = set.pole(r);
                set.residue(r) / C::new(l.norm() - w * w, 2.0 * l.sqrt().im * w)
            })
            .sum()
    };
    let slowest = (0..set.len())
        .map(|r| set.pole(r).sqrt().im)
        .fold(f64::INFINITY, f64::min);
    check_hann("plate", &model, frf, slowest);
}

/// A sampled history (the Hann pulse's samples, linear between them)
/// against the pulse's closed form: the hold's error falls as Δt², by 4
/// per halving of the step.
#[test]
fn a_sampled_history_converges_to_the_pulse_at_second_order() {
    let model = ring_model(RingParams::reference(), 20, 270.0);
    let t_pulse = 2e-3;
    let mut errs = Vec::new();
    for rate in [2e4, 4e4, 8e4] {
        let record = Record::new(0.0, 0.05, rate).unwrap();
        let pulse = Force::Hann {
            duration_s: t_pulse,
        };
        let times = record.times();
        let values: Vec<f64> = (0..times.len())
            .map(|k| pulse.samples(&record)[k])
            .collect();
        let hist = Force::from_history(&times, &values, "samples", |_| None).unwrap();
        let kept = transient::time_modes(&model, 5e3, record.nyquist_hz(), BUDGET).unwrap();
        let exact = transient::respond(&mut CpuTime, &kept, &pulse, &record, &|_| {}).unwrap();
        let held = transient::respond(&mut CpuTime, &kept, &hist, &record, &|_| {}).unwrap();
        errs.push(max_diff(&held.vel_m_s, &exact.vel_m_s) / peak(&exact.vel_m_s));
    }
    eprintln!(
        "sampled Hann 2 ms against its closed form at 20, 40, 80 kHz: velocity errors {:.2e}, {:.2e}, {:.2e} of peak",
        errs[0], errs[1], errs[2]
    );
    for w in errs.windows(2) {
        assert!((3.5..4.5).contains(&(w[0] / w[1])), "{errs:?}");
    }
}

/// `ẍ + G ẋ + K x = 0`, `x(0) = 0`, `ẋ(0) = (1, 0)` (a unit radial impulse
/// per unit mass) by classical fourth-order Runge–Kutta with step h:
/// radial displacement and velocity at every multiple of `every` steps.
fn rk4(o: &tm::RingOrder, h: f64, steps: usize, every: usize) -> (Vec<f64>, Vec<f64>) {
    let [k11, k12, k22] = o.k;
    let [g11, g12, g22] = o.g;
    let f = |y: [f64; 4]| -> [f64; 4] {
        let (x1, x2, v1, v2) = (y[0], y[1], y[2], y[3]);
        [
            v1,
            v2,
            -(g11 * v1 + g12 * v2) - (k11 * x1 + k12 * x2),
            -(g12 * v1 + g22 * v2) - (k12 * x1 + k22 * x2),
        ]
    };
    let add = |a: [f64; 4], b: [f64; 4], s: f64| {
        [
            a[0] + s * b[0],
            a[1] + s * b[1],
            a[2] + s * b[2],
            a[3] + s * b[3],
        ]
    };
    let mut y = [0.0, 0.0, 1.0, 0.0];
    let (mut xs, mut vs) = (vec![y[0]], vec![y[2]]);
    for i in 1..=steps {
        let k1 = f(y);
        let k2 = f(add(y, k1, 0.5 * h));
        let k3 = f(add(y, k2, 0.5 * h));
        let k4 = f(add(y, k3, h));
        for j in 0..4 {
            y[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
        if i % every == 0 {
            xs.push(y[0]);
            vs.push(y[2]);
        }
    }
    (xs, vs)
}

/// Each ring order's impulse response (its modes, per unit mass) against
/// direct integration of the real 2×2 system by RK4 at steps h, h/2, h/4:
/// the error falls by 2⁴ per halving, and the finest is within 1e-7 of the
/// peak.
#[test]
fn ring_orders_match_runge_kutta_with_its_fourth_order_error() {
    let p = RingParams::reference();
    for n in [0usize, 1, 3, 7] {
        let o = tm::ring_order(&p, PressureForm::Prestress, n).unwrap();
        let mut set = TimeSet::default();
        for m in o.modes().unwrap() {
            set.push(m);
        }
        let mut kept = Kept::new(1e5);
        for r in 0..set.len() {
            kept.offer(set.mode(r), 5e5, || "mode".into()).unwrap();
        }
        // 0.03 s at 20 kHz output; RK4 at 4e-6 s (ω_e h ≈ 0.1 at n = 7).
        let record = Record::new(0.0, 0.03, 2e4).unwrap();
        let y = transient::respond(&mut CpuTime, &kept, &Force::Impulse, &record, &|_| {}).unwrap();
        let mut errs = Vec::new();
        for k in [1usize, 2, 4] {
            let every = 12 * k;
            let h = record.dt_s() / every as f64;
            let (xs, vs) = rk4(&o, h, every * (record.n_samples - 1), every);
            let ex = max_diff(&xs, &y.disp_m) / peak(&xs);
            let ev = max_diff(&vs, &y.vel_m_s) / peak(&vs);
            errs.push(ex.max(ev));
        }
        let (r1, r2) = (errs[0] / errs[1], errs[1] / errs[2]);
        eprintln!(
            "ring n = {n} against RK4 at h = {:.2e} s and halvings: errors {:.2e}, {:.2e}, {:.2e} of peak (ratios {r1:.1}, {r2:.1})",
            record.dt_s() / 12.0,
            errs[0],
            errs[1],
            errs[2]
        );
        assert!(errs[2] < 1e-7, "n = {n}: {errs:?}");
        assert!(
            (12.0..20.0).contains(&r1) && (12.0..20.0).contains(&r2),
            "n = {n}: ratios {r1}, {r2}"
        );
    }
}

/// The total static flexibility of the ring's modes (kept ones' `H_r(0)`
/// plus the residual of the left-out ones) against the static solve
/// `Σ_n ε_n cos(n Δθ) [(Re S_n)⁻¹]_11 / (2π a b)` (nalgebra inverse); a
/// cut-off below every mode leaves the residual alone equal to it.
#[test]
fn quasi_static_residual_matches_a_static_solve() {
    let p = RingParams::reference();
    let (n_max, resp) = (30usize, 250.0f64);
    let model = ring_model(p, n_max, resp);
    let dth = resp.to_radians() - 1.5 * PI;
    let solve: f64 = (0..=n_max)
        .map(|n| {
            let [s11, s12, s22] = ring::stiffness(&p, PressureForm::Prestress, n).map(|v| v.re);
            let k = Matrix2::new(s11, s12, s12, s22);
            let inv = if n == 0 {
                1.0 / s11
            } else {
                k.try_inverse().unwrap()[(0, 0)]
            };
            let eps = if n == 0 { 1.0 } else { 2.0 };
            eps * (n as f64 * dth).cos() * inv / (2.0 * PI * p.a_m * p.b_m)
        })
        .sum();
    let split = transient::time_modes(&model, 300.0, 5e4, BUDGET).unwrap();
    assert!(split.n_kept() > 0 && split.n_left > 0);
    let kept_static: f64 = (0..split.set.len())
        .map(|r| split.set.mode(r).static_flexibility())
        .sum();
    let total = split.residual_m_n + kept_static;
    let all_out = transient::time_modes(&model, 1.0, 5e4, BUDGET).unwrap();
    assert_eq!(all_out.n_kept(), 0);
    eprintln!(
        "ring static: solve {solve:.6e} m/N, kept + residual {total:.6e} (error {:.1e}), residual alone {:.6e} (error {:.1e})",
        (total - solve).abs() / solve.abs(),
        all_out.residual_m_n,
        (all_out.residual_m_n - solve).abs() / solve.abs()
    );
    assert!((total - solve).abs() < 1e-10 * solve.abs());
    assert!((all_out.residual_m_n - solve).abs() < 1e-10 * solve.abs());

    // The plate without damping: the residual of every mode (m ≤ 20000,
    // n ≤ 3) against the closed-form static flexibility over every m.
    let mut q = PlateParams::reference();
    q.eta_tx = 0.0;
    q.eta_ty = 0.0;
    q.eta_bx = 0.0;
    q.eta_by = 0.0;
    q.eta_bxy = 0.0;
    q.eta_s = 0.0;
    let c = centre(&q);
    let exact = tiresweep::model::exact::plate_static(&q, 3, Basis::Full, c, c).unwrap();
    let plate_out = transient::time_modes(&plate_model(q, 20_000, 3), 1.0, 5e4, BUDGET).unwrap();
    let e = (plate_out.residual_m_n - exact.re).abs() / exact.re;
    eprintln!(
        "plate static (undamped): closed form {:.6e} m/N, residual of 20001 x 3 modes {:.6e} (error {e:.1e})",
        exact.re, plate_out.residual_m_n
    );
    assert!(e < 1e-9);
}

/// Nothing responds before the force. A rectangular pulse of 1 N that
/// starts at non-zero force late in the record (samples 0..K zero, then
/// 1 N from sample K on for `len` samples): with the force linear between
/// samples it is zero up to and including `t_{K−1}` and ramps to 1 N at
/// `t_K`, so every sample before `t_{K−1}` is exactly zero, and so is the
/// displacement at `t_{K−1}` (velocity and acceleration there carry the
/// mean of the derivative's two sides, by the convention of a kink), while
/// the samples from `t_K` on are not. A short pulse takes the direct
/// convolution, a long one the FFT; ring and plate. A response shifted by
/// one sample towards the past fails this.
#[test]
fn nothing_happens_before_the_force() {
    let ring = ring_model(RingParams::reference(), 40, 200.0);
    let plate = plate_model(PlateParams::reference(), 60, 6);
    for model in [ring, plate] {
        for (k_on, len) in [(137usize, 50usize), (411, 2000)] {
            let rate = 1e5;
            let n = 3000;
            let times: Vec<f64> = (0..n).map(|k| k as f64 / rate).collect();
            let values: Vec<f64> = (0..n)
                .map(|k| {
                    if (k_on..k_on + len).contains(&k) {
                        1.0
                    } else {
                        0.0
                    }
                })
                .collect();
            let force = Force::from_history(&times, &values, "test", |_| None).unwrap();
            let record = Record::new(force.start_s(), 0.03, rate).unwrap();
            let kept = transient::time_modes(&model, 5e3, record.nyquist_hz(), BUDGET).unwrap();
            let y = transient::respond(&mut CpuTime, &kept, &force, &record, &|_| {}).unwrap();
            for (what, v) in [
                ("displacement", &y.disp_m),
                ("velocity", &y.vel_m_s),
                ("acceleration", &y.acc_m_s2),
            ] {
                let first = v.iter().position(|&x| x != 0.0).unwrap();
                eprintln!(
                    "{} k_on {k_on}: first non-zero {what} at sample {first}",
                    model.name()
                );
                assert!(
                    first >= k_on - 1,
                    "{}: {what} is {:.3e} at sample {first}, before the force starts at sample {k_on}",
                    model.name(),
                    v[first]
                );
                if what == "displacement" {
                    assert_eq!(first, k_on, "{}: displacement", model.name());
                }
                assert!(v[k_on] != 0.0 && peak(&v[k_on..]) > 0.0);
            }
        }
    }
}

/// Late in each ring order's impulse response only the flexural mode is
/// left: the decay of its peaks gives back that mode's `ζ ω_n` to 0.1 %,
/// and ζ is the hysteretic `η / 2` within 1 %.
#[test]
fn ring_down_rate_is_each_modes_damping() {
    let p = RingParams::reference();
    for n in 1..=7usize {
        let modes = tm::ring_line_modes(&p, PressureForm::Prestress, n).unwrap();
        let flex = modes
            .iter()
            .min_by(|a, b| a.natural_rad_s().total_cmp(&b.natural_rad_s()))
            .copied()
            .unwrap();
        let mut kept = Kept::new(1e5);
        for m in &modes {
            kept.offer(*m, 5e5, || "mode".into()).unwrap();
        }
        let rate = 1e6;
        let record = Record::new(0.0, 0.12, rate).unwrap();
        let y = transient::respond(&mut CpuTime, &kept, &Force::Impulse, &record, &|_| {}).unwrap();
        // Peaks of |v| after 20 ms, refined by a parabola through three samples.
        let v = &y.vel_m_s;
        let start = (0.02 * rate) as usize;
        let mut pts = Vec::new();
        for k in start..v.len() - 1 {
            let (a, b, c) = (v[k - 1].abs(), v[k].abs(), v[k + 1].abs());
            if b > a && b >= c {
                let d = 0.5 * (a - c) / (a - 2.0 * b + c);
                let t = (k as f64 + d) / rate;
                let val = b - 0.25 * (a - c) * d;
                pts.push((t, val.ln()));
            }
        }
        let m = pts.len() as f64;
        let (st, sy) = pts.iter().fold((0.0, 0.0), |s, p| (s.0 + p.0, s.1 + p.1));
        let (mt, my) = (st / m, sy / m);
        let slope = pts.iter().map(|p| (p.0 - mt) * (p.1 - my)).sum::<f64>()
            / pts.iter().map(|p| (p.0 - mt).powi(2)).sum::<f64>();
        let sigma = -flex.s.re;
        let eta = ring::eigenpairs(&p, PressureForm::Prestress, n)[0].eigenvalue;
        let eta = eta.im / eta.re;
        let zeta = flex.damping_ratio();
        eprintln!(
            "ring n = {n}: fitted decay {:.4} 1/s, mode's zeta omega_n {sigma:.4} 1/s ({:.1e}); zeta {zeta:.4}, eta/2 {:.4} ({:+.3} %)",
            -slope,
            (-slope - sigma).abs() / sigma,
            eta / 2.0,
            100.0 * (zeta / (eta / 2.0) - 1.0)
        );
        assert!((-slope - sigma).abs() < 1e-3 * sigma, "n = {n}");
        assert!((zeta / (eta / 2.0) - 1.0).abs() < 0.01, "n = {n}");
    }
}

/// Zero, negative or non-finite durations and rates, uneven, NaN or
/// non-monotonic force histories, CSV rows that are not two numbers, a
/// pulse too short for the rate and a kept mode above the Nyquist
/// frequency are errors naming the parameter, file and line.
#[test]
fn bad_inputs_are_refused_by_name() {
    let e = |r: tiresweep::error::Result<Record>| r.unwrap_err().to_string();
    assert!(e(Record::new(0.0, 0.0, 1e4)).contains("duration_s"));
    assert!(e(Record::new(0.0, -1.0, 1e4)).contains("duration_s"));
    assert!(e(Record::new(0.0, 0.1, 0.0)).contains("rate_hz"));
    assert!(e(Record::new(0.0, 0.1, -5.0)).contains("rate_hz"));
    assert!(e(Record::new(0.0, f64::NAN, 1e4)).contains("duration_s"));
    assert!(e(Record::new(0.0, 1e9, 1e9)).contains("samples"));
    let hist = |t: &[f64], f: &[f64]| {
        Force::from_history(t, f, "f.csv", |k| Some(k + 2))
            .unwrap_err()
            .to_string()
    };
    let m = hist(&[0.0, 1e-3, 2.5e-3, 3e-3], &[0.0; 4]);
    assert!(
        m.contains("f.csv, line 4") && m.contains("evenly spaced"),
        "{m}"
    );
    let m = hist(&[0.0, f64::NAN, 2e-3], &[0.0; 3]);
    assert!(
        m.contains("line 3") && m.contains("not a finite number"),
        "{m}"
    );
    let m = hist(&[0.0, 2e-3, 1e-3], &[0.0; 3]);
    assert!(
        m.contains("line 4") && m.contains("times must increase"),
        "{m}"
    );
    let m = hist(&[0.0, 1e-3], &[0.0, f64::INFINITY]);
    assert!(m.contains("force of sample 2"), "{m}");
    let m = hist(&[0.0], &[0.0]);
    assert!(m.contains("at least two samples"), "{m}");
    let csv = |text: &str| {
        transient::force::parse_csv(text, "f.csv")
            .unwrap_err()
            .to_string()
    };
    assert!(csv("time_s,force_n\n0,1\n1e-3,2,3\n").contains("line 3"));
    assert!(csv("time_s,force_n\n0,1\nx,2\n").contains("line 3"));
    let (t, f, lines) =
        transient::force::parse_csv("# c\ntime_s,force_n\n0,1\n1e-3,nan\n", "f.csv").unwrap();
    assert_eq!((t.len(), f.len(), lines.clone()), (2, 2, vec![3, 4]));
    assert!(Force::from_history(&t, &f, "f.csv", |k| Some(lines[k]))
        .unwrap_err()
        .to_string()
        .contains("line 4"));

    let short = Force::HalfSine { duration_s: 5e-5 };
    let rec = Record::new(0.0, 0.01, 2e4).unwrap();
    let m = short.check_record(&rec).unwrap_err().to_string();
    assert!(m.contains("force.duration_s") && m.contains("steps"), "{m}");
    assert!(Force::Hann { duration_s: -1.0 }
        .validate()
        .unwrap_err()
        .to_string()
        .contains("force.duration_s"));

    // A cut-off above the Nyquist frequency that keeps a mode there.
    let model = ring_model(RingParams::reference(), 10, 270.0);
    let m = transient::time_modes(&model, 5e3, 1e3, BUDGET)
        .unwrap_err()
        .to_string();
    assert!(m.contains("cutoff_hz") && m.contains("Nyquist"), "{m}");
    // Exact sums have no modes.
    let mut exact = model;
    if let Model::Ring(r) = &mut exact {
        r.n_max = Order::Exact;
    }
    let m = transient::time_modes(&exact, 5e3, 1e4, BUDGET)
        .unwrap_err()
        .to_string();
    assert!(m.contains("truncation.ring_n_max"), "{m}");
    // A ring without foundation has a rigid-body translation at n = 1.
    let mut free = RingParams::reference();
    free.kr_n_m3 = 0.0;
    free.ktheta_n_m3 = 0.0;
    let m = tm::ring_order(&free, PressureForm::Prestress, 1)
        .unwrap_err()
        .to_string();
    assert!(m.contains("n = 1") && m.contains("rigid-body"), "{m}");
}

/// The hold factors against their closed forms on both sides of the
/// series' switch.
#[test]
fn hold_factors_match_their_closed_forms() {
    for z in [
        C::new(-0.01, 0.02),
        C::new(-0.2, 0.45),
        C::new(-0.3, 0.41),
        C::new(-0.1, 2.5),
        C::new(-1.0, 0.0),
    ] {
        let kappa = ((z * 0.5).sinh() * 2.0 / z).powi(2);
        let psi = (z.exp() - 1.0 - z) / (z * z);
        let tol = 1e-13 / z.norm().min(1.0).powi(2);
        assert!(
            (transient::hold_kappa(z) - kappa).norm() < tol * kappa.norm(),
            "{z}"
        );
        assert!(
            (transient::hold_psi(z) - psi).norm() < tol * psi.norm(),
            "{z}"
        );
    }
}

/// The plain term-by-term sum of a time set against the CPU kernel.
#[test]
fn cpu_decay_sums_match_the_plain_sum() {
    let model = plate_model(PlateParams::reference(), 200, 9);
    let kept = transient::time_modes(&model, 8e3, 5e4, BUDGET).unwrap();
    assert!(kept.n_kept() > 100, "{}", kept.n_kept());
    let dt = 1e-5;
    let n = 3000;
    let d = CpuTime.decay_sums(&kept.set, dt, n, &|_| {}).unwrap();
    let vel = kept.set.map_coefficients(|m: TimeMode| m.a * m.s);
    let mut e = 0.0f64;
    let mut scale = 0.0f64;
    for k in (0..n).step_by(97) {
        let t = k as f64 * dt;
        e = e.max((d.x[k] - kept.set.displacement(t)).abs());
        e = e.max((d.v[k] - vel.displacement(t)).abs() * dt);
        scale = scale.max(kept.set.displacement(t).abs());
    }
    assert!(e < 1e-11 * scale, "{e} vs {scale}");
}

// ---------------------------------------------------------------------------
// The GPU kernel: layout, twin, GPU against the f64 reference

use std::sync::{Mutex, OnceLock};
use tiresweep::sweep::gpu::adapter::{self, AdapterRequest};
use tiresweep::sweep::gpu::layout::shader;
use tiresweep::sweep::gpu::plan::Limits;
use tiresweep::sweep::gpu::transient::{GpuTime, TimeModeF32, TimeOptions, TIME_F32_TOL};
use tiresweep::sweep::gpu::twin::transient_sum;
use tiresweep::sweep::gpu::{gpu_required, Precision};
use tiresweep::transient::DecaySums;

/// One time-kernel device for the whole test binary: `SKIPPED` without an
/// adapter, a failure with `TIRESWEEP_REQUIRE_GPU=1`.
fn with_time_gpu(test: &str, f: impl FnOnce(&mut GpuTime)) {
    static CTX: OnceLock<Mutex<Result<GpuTime, String>>> = OnceLock::new();
    let ctx = CTX.get_or_init(|| {
        let req = AdapterRequest {
            hardware_only: false,
            precision: Precision::F32,
        };
        Mutex::new(
            adapter::pick(req)
                .map_err(|e| e.to_string())
                .and_then(|a| GpuTime::from_adapter(a).map_err(|e| e.to_string())),
        )
    });
    let mut guard = ctx.lock().unwrap_or_else(|p| p.into_inner());
    match guard.as_mut() {
        Ok(g) => {
            g.opts = TimeOptions::default();
            f(g)
        }
        Err(e) if gpu_required() => panic!("TIRESWEEP_REQUIRE_GPU=1 but no adapter: {e}"),
        Err(e) => crate::gpu::skipped(
            test,
            &format!("{e} (set TIRESWEEP_REQUIRE_GPU=1 to make this a failure)"),
        ),
    }
}

/// `max_m |D_q[m] − R_q[m]| / Σ_r 2 |a_r| |s_r|^q e^{Re s_r m Δt}` for
/// q = 0, 1, 2: the error against the sum of the terms' magnitudes.
fn cond_errors(d: &DecaySums, r: &DecaySums, set: &TimeSet, dt: f64) -> [f64; 3] {
    let mut e = [0.0f64; 3];
    for m in 0..r.x.len() {
        let t = m as f64 * dt;
        let mut abs = [0.0f64; 3];
        for k in 0..set.len() {
            let md = set.mode(k);
            let base = 2.0 * md.a.norm() * (md.s.re * t).exp();
            abs[0] += base;
            abs[1] += base * md.s.norm();
            abs[2] += base * md.s.norm_sqr();
        }
        for (q, (a, b)) in [(&d.x, &r.x), (&d.v, &r.v), (&d.a, &r.a)]
            .into_iter()
            .enumerate()
        {
            if abs[q] > 0.0 {
                e[q] = e[q].max((a[m] - b[m]).abs() / abs[q]);
            }
        }
    }
    e
}

fn sci(e: &[f64; 3]) -> String {
    format!("{:.1e}, {:.1e}, {:.1e}", e[0], e[1], e[2])
}

fn plate_time_set() -> TimeSet {
    let model = plate_model(PlateParams::reference(), 300, 12);
    transient::time_modes(&model, 2e4, 5e4, BUDGET).unwrap().set
}

/// `TimeModeF32` against naga's layout of `TimeMode` in the shader.
#[test]
fn time_mode_layout_matches_naga() {
    use std::mem::{offset_of, size_of};
    let module = naga::front::wgsl::parse_str(&shader("transient_sum")).unwrap();
    let (_, ty) = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some("TimeMode"))
        .expect("TimeMode in the shader");
    let naga::TypeInner::Struct { members, span } = &ty.inner else {
        panic!("TimeMode is not a struct")
    };
    assert_eq!(*span as usize, size_of::<TimeModeF32>());
    let expect = [
        ("c", offset_of!(TimeModeF32, c)),
        ("decay", offset_of!(TimeModeF32, decay)),
        ("nu_r", offset_of!(TimeModeF32, nu_r)),
        ("nu_q", offset_of!(TimeModeF32, nu_q)),
        ("pad", offset_of!(TimeModeF32, pad)),
    ];
    assert_eq!(members.len(), expect.len());
    for (m, (name, off)) in members.iter().zip(expect) {
        assert_eq!(m.name.as_deref(), Some(name));
        assert_eq!(m.offset as usize, off, "{name}");
    }
}

/// The twins of the time kernels (the GPU's packing, plan and reduction)
/// against the f64 reference, with the device's limits and with bindings
/// so small that modes, chunks and samples all come in many batches.
#[test]
fn time_twin_matches_the_reference_and_batching_changes_nothing() {
    let set = plate_time_set();
    let (dt, n) = (1e-5, 2500);
    let reference = CpuTime.decay_sums(&set, dt, n, &|_| {}).unwrap();
    let wide = Limits {
        max_binding: 128 << 20,
        max_groups: 65_535,
    };
    let tiny = Limits {
        max_binding: 32 * 97,
        max_groups: 5,
    };
    let a = transient_sum::decay_sums_f32(&set, dt, n, 4096, wide).unwrap();
    let b = transient_sum::decay_sums_f32(&set, dt, n, 64, tiny).unwrap();
    let ea = cond_errors(&a, &reference, &set, dt);
    let eb = cond_errors(&b, &reference, &set, dt);
    eprintln!(
        "time twin, {} modes x {n} samples: condition-normalised errors (x, v, a) {} (one batch), {} (97-mode batches, 64-mode chunks, 5 workgroups)",
        set.len(),
        sci(&ea),
        sci(&eb)
    );
    for e in ea.iter().chain(&eb) {
        assert!(*e < TIME_F32_TOL, "{ea:?} {eb:?}");
    }
}

/// The GPU against the f64 reference at 2^17 + 3 samples (phases of lags
/// far past 65,536), with the default plan and with forced small batches,
/// and against its twin.
#[test]
fn gpu_time_sums_match_the_reference_at_long_times() {
    with_time_gpu("gpu_time_sums_match_the_reference_at_long_times", |g| {
        let set = plate_time_set();
        let (dt, n) = (1e-5, (1 << 17) + 3);
        let reference = CpuTime.decay_sums(&set, dt, n, &|_| {}).unwrap();
        let got = g.decay_sums(&set, dt, n, &|_| {}).unwrap();
        let e = cond_errors(&got, &reference, &set, dt);
        g.opts = TimeOptions {
            modes_per_chunk: 100,
            max_binding: Some(32 * 250),
            host_budget_bytes: None,
        };
        let small = g.decay_sums(&set, dt, 5000, &|_| {}).unwrap();
        let es = cond_errors(
            &small,
            &CpuTime.decay_sums(&set, dt, 5000, &|_| {}).unwrap(),
            &set,
            dt,
        );
        let twin = transient_sum::decay_sums_f32(&set, dt, 5000, 100, g.plan_limits()).unwrap();
        let et = cond_errors(&small, &twin, &set, dt);
        eprintln!(
            "gpu time sums, {} modes x {n} samples on {}: condition-normalised errors (x, v, a) {}; forced batches {}; against the twin {}",
            set.len(),
            g.info().name,
            sci(&e),
            sci(&es),
            sci(&et)
        );
        for e in e.iter().chain(&es).chain(&et) {
            assert!(*e < TIME_F32_TOL, "{e}");
        }
    });
}

/// Whole responses on the GPU against the CPU: a half-sine on the plate
/// and the ring, and a sampled history (the hold kernels), within 1e-5 of
/// the peak; a call over the host budget is refused.
#[test]
fn gpu_responses_match_the_cpu() {
    with_time_gpu("gpu_responses_match_the_cpu", |g| {
        let record = Record::new(0.0, 0.05, 1e5).unwrap();
        let pulse = Force::HalfSine { duration_s: 0.5e-3 };
        let hist = {
            let v = pulse.samples(&record);
            Force::from_history(&record.times(), &v[..record.n_samples], "samples", |_| None)
                .unwrap()
        };
        for (label, model) in [
            ("plate", plate_model(PlateParams::reference(), 1000, 40)),
            ("ring", ring_model(RingParams::reference(), 100, 200.0)),
        ] {
            let cutoff = transient::default_cutoff_hz(&record, &pulse);
            let kept = transient::time_modes(&model, cutoff, record.nyquist_hz(), BUDGET).unwrap();
            for (fname, force) in [("half-sine", &pulse), ("history", &hist)] {
                let c = transient::respond(&mut CpuTime, &kept, force, &record, &|_| {}).unwrap();
                let d = transient::respond(g, &kept, force, &record, &|_| {}).unwrap();
                let ev = max_diff(&d.vel_m_s, &c.vel_m_s) / peak(&c.vel_m_s);
                let ex = max_diff(&d.disp_m, &c.disp_m) / peak(&c.disp_m);
                let ea = max_diff(&d.acc_m_s2, &c.acc_m_s2) / peak(&c.acc_m_s2);
                eprintln!(
                    "gpu {label} {fname} ({} modes x {} samples): errors of peak x {ex:.1e}, v {ev:.1e}, a {ea:.1e}",
                    kept.n_kept(),
                    record.n_samples
                );
                assert!(ex < 1e-5 && ev < 1e-5 && ea < 1e-5, "{label} {fname}");
            }
        }
        g.opts.host_budget_bytes = Some(1000);
        let set = plate_time_set();
        let e = g
            .decay_sums(&set, 1e-5, 100_000, &|_| {})
            .unwrap_err()
            .to_string();
        assert!(e.contains("GPU time sums") && e.contains("bytes"), "{e}");
    });
}

// ---------------------------------------------------------------------------
// The command line

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const SMALL: [&str; 12] = [
    "--m-max",
    "100",
    "--n-max",
    "5",
    "--ring-n-max",
    "30",
    "--map-points",
    "64",
    "--backend",
    "cpu",
    "--duration",
    "0.01",
];

/// `transient` writes CSV, NPY and UFF per model, both pictures, the map
/// and its manifest; the CSV's velocity is the library's; the UFF's force
/// read back as `--force FILE` gives the same response within the linear
/// hold's error; a CSV history runs too.
#[test]
fn transient_command_writes_every_output_and_reads_its_own_force_back() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let o = out.to_str().unwrap();
    let mut args = vec![
        "transient",
        "--force",
        "halfsine:0.5e-3",
        "--rate",
        "50000",
        "--uff",
        "-q",
        "--out",
        o,
    ];
    args.extend(SMALL);
    let r = tiresweep(&args);
    assert!(r.status.success(), "{}", stderr(&r));
    for f in [
        "transient-ring.csv",
        "transient-plate.csv",
        "transient-ring.npy",
        "transient-plate.npy",
        "transient-ring.uff",
        "transient-plate.uff",
        "transient.png",
        "transient-map.png",
        "transient-map.npy",
        "transient-map-time_s.npy",
        "transient-map-angle_deg.npy",
        "transient-map.txt",
        "manifest-transient.json",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let text = std::fs::read_to_string(out.join("transient-plate.csv")).unwrap();
    for key in [
        "# damping: viscous",
        "# cut-off:",
        "# modes kept:",
        "# modes left out:",
        "# model: plate",
    ] {
        assert!(text.contains(key), "{key}");
    }
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert!(text.contains("\ntime_s,force_n,velocity_m_s,displacement_m,acceleration_m_s2\n"));
    let record = Record::new(0.0, 0.01, 5e4).unwrap();
    assert_eq!(rows.len(), record.n_samples);
    let model = plate_model(PlateParams::reference(), 100, 5);
    let pulse = Force::HalfSine { duration_s: 0.5e-3 };
    let kept = transient::time_modes(
        &model,
        transient::default_cutoff_hz(&record, &pulse),
        2.5e4,
        BUDGET,
    )
    .unwrap();
    let lib = transient::respond(&mut CpuTime, &kept, &pulse, &record, &|_| {}).unwrap();
    let csv_v: Vec<f64> = rows.iter().map(|r| r[2]).collect();
    assert!(max_diff(&csv_v, &lib.vel_m_s) <= 1e-15 * peak(&lib.vel_m_s));

    let sets = tiresweep::io::uff::read(
        &std::fs::read(out.join("transient-plate.uff")).unwrap(),
        "u",
    )
    .unwrap();
    assert_eq!(sets.len(), 4);
    assert!(sets.iter().all(|d| d.function_type == 1));
    let again = dir.path().join("again");
    let uff_path = out.join("transient-plate.uff");
    let mut args = vec![
        "transient",
        "--model",
        "plate",
        "--force",
        uff_path.to_str().unwrap(),
        "-q",
        "--out",
        again.to_str().unwrap(),
        "--f-cut",
    ];
    let cut = format!("{}", kept.cutoff_hz);
    args.push(&cut);
    args.extend(&SMALL[..2]);
    args.extend(&SMALL[2..4]);
    args.extend(["--backend", "cpu", "--duration", "0.01"]);
    let r = tiresweep(&args);
    assert!(r.status.success(), "{}", stderr(&r));
    let text = std::fs::read_to_string(again.join("transient-plate.csv")).unwrap();
    let v2: Vec<f64> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').nth(2).unwrap().parse().unwrap())
        .collect();
    let e = max_diff(&v2, &lib.vel_m_s) / peak(&lib.vel_m_s);
    eprintln!("the UFF force read back (linear between its samples at 50 kHz): velocity within {e:.1e} of the pulse's peak");
    assert!(e < 1e-2, "{e}");

    // A CSV history.
    let csv = dir.path().join("f.csv");
    let mut s = String::from("time_s,force_n\n");
    for k in 0..200 {
        let t = k as f64 * 2e-5;
        let _ = std::fmt::Write::write_fmt(
            &mut s,
            format_args!(
                "{t},{}\n",
                (PI * t / 1e-3).sin().max(0.0) * (t <= 1e-3) as i32 as f64
            ),
        );
    }
    std::fs::write(&csv, s).unwrap();
    let third = dir.path().join("third");
    let r = tiresweep(&[
        "transient",
        "--model",
        "ring",
        "--ring-n-max",
        "20",
        "--force",
        csv.to_str().unwrap(),
        "--backend",
        "cpu",
        "--duration",
        "0.005",
        "--map-points",
        "16",
        "-q",
        "--out",
        third.to_str().unwrap(),
    ]);
    assert!(r.status.success(), "{}", stderr(&r));
    let text = std::fs::read_to_string(third.join("transient-ring.csv")).unwrap();
    assert!(
        text.contains("linear between samples") && text.contains("50000 Hz"),
        "{text:.2000}"
    );
}

/// Bad inputs on the command line: one message naming the option (and the
/// library's parameter, file and line), exit status 1, no output.
#[test]
fn transient_command_refuses_bad_inputs_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let o = out.to_str().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let uneven = write(
        "uneven.csv",
        "time_s,force_n\n0,0\n1e-4,1\n2e-4,1\n3.5e-4,0\n",
    );
    let nan = write("nan.csv", "time_s,force_n\n0,0\nnan,1\n2e-4,0\n");
    let back = write("back.csv", "time_s,force_n\n0,0\n2e-4,1\n1e-4,0\n");
    let even = write("even.csv", "time_s,force_n\n0,0\n1e-4,1\n2e-4,0\n");
    let cases: Vec<(Vec<&str>, Vec<&str>)> = vec![
        (vec!["--duration", "0"], vec!["--duration", "duration_s"]),
        (vec!["--duration", "-1"], vec!["--duration", "duration_s"]),
        (vec!["--rate", "0"], vec!["--rate", "rate_hz"]),
        (vec!["--rate", "-5"], vec!["--rate", "rate_hz"]),
        (
            vec!["--force", "hann:0"],
            vec!["--force", "force.duration_s"],
        ),
        (vec!["--force", "hann:abc"], vec!["--force hann:DURATION"]),
        (
            vec!["--force", &uneven],
            vec!["uneven.csv, line 5", "evenly spaced"],
        ),
        (
            vec!["--force", &nan],
            vec!["nan.csv, line 3", "not a finite number"],
        ),
        (
            vec!["--force", &back],
            vec!["back.csv, line 4", "times must increase"],
        ),
        (
            vec!["--force", "/nonexistent/f.csv"],
            vec!["cannot read force file"],
        ),
        (
            vec!["--force", &even, "--rate", "1000"],
            vec!["--rate is set by the force file"],
        ),
        (
            vec!["--force", "impulse", "--rate", "2000", "--f-cut", "5000"],
            vec!["--f-cut", "Nyquist"],
        ),
        (
            vec!["--m-max", "inf"],
            vec!["--m-max", "truncation.plate_m_max"],
        ),
        (
            vec!["--backend", "gpu", "--precision", "f64"],
            vec!["--precision f64", "f32 only"],
        ),
        (vec!["--map-points", "1"], vec!["--map-points"]),
        (
            vec!["--model", "ring", "--m-max", "10"],
            vec!["--m-max is not used"],
        ),
    ];
    for (extra, needles) in cases {
        let mut args = vec!["transient", "--out", o, "-q", "--duration", "0.005"];
        if extra.contains(&"--duration") {
            args.truncate(4);
        }
        args.extend(&extra);
        let r = tiresweep(&args);
        let e = stderr(&r);
        assert_eq!(r.status.code(), Some(1), "{args:?}: {e}");
        for n in needles {
            assert!(e.contains(n), "{args:?}: `{n}` not in {e}");
        }
        assert!(
            !out.exists() || std::fs::read_dir(&out).unwrap().next().is_none(),
            "{args:?} wrote output"
        );
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 128, .. proptest::prelude::ProptestConfig::default() })]
    /// `transient`'s plan with random option values ends in a plan or a
    /// clean error, never a panic (nothing is computed).
    #[test]
    fn transient_options_end_in_a_plan_or_a_clean_error(
        opts in proptest::collection::vec(
            (
                proptest::sample::select(vec![
                    "--force", "--duration", "--rate", "--f-cut", "--map-points", "--m-max",
                    "--n-max", "--ring-n-max", "--model", "--drive-theta", "--resp-y", "--backend",
                ]),
                proptest::sample::select(vec![
                    "0", "1", "-1", "1e9", "1e308", "nan", "inf", "-inf", "1e-300", "18446744073709551615",
                    "impulse", "hann:1e-3", "halfsine:0", "hann:nan", "hann:", "x.csv", "ring", "plate",
                    "cpu", "300",
                ]),
            ),
            0..6,
        ),
    ) {
        let mut args = vec!["tiresweep".to_string(), "transient".to_string()];
        for (flag, value) in &opts {
            args.push(flag.to_string());
            args.push(value.to_string());
        }
        args.extend(["--out".into(), "/nonexistent-dir-for-dry-runs/o".into()]);
        let r = std::panic::catch_unwind(|| tiresweep::cli::dry_run(args.clone()));
        proptest::prop_assert!(r.is_ok(), "panic for {:?}", args);
    }
}
