//! The rolling tire (docs/model.md §9), the direct evaluation: the limits,
//! closed forms and identities that pin it down.

use crate::common::tiresweep;
use num_complex::Complex64;
use std::path::Path;
use tiresweep::model::plate::{self, Basis, PlateParams, PlatePoint, Truncation};
use tiresweep::model::ring::{self, PressureForm, RingParams, RingPoints};
use tiresweep::model::rolling::{self, Direction, Rotation, Sensor};

const TAU: f64 = 2.0 * std::f64::consts::PI;

fn rot(omega: f64, chi: f64) -> Rotation {
    Rotation {
        omega_rad_s: omega,
        hoop_fraction: chi,
        sensor: Sensor::Fixed,
    }
}

fn rel(a: Complex64, b: Complex64) -> f64 {
    (a - b).norm() / b.norm()
}

/// The reference ring, inextensible (`K = 10¹³`), with or without loss.
fn stiff_ring(loss: bool) -> RingParams {
    let mut p = RingParams::reference();
    p.k_n_m = 1e13;
    if !loss {
        p.eta_d = 0.0;
        p.eta_k = 0.0;
        p.eta_p0 = 0.0;
        p.eta_kr = 0.0;
        p.eta_ktheta = 0.0;
    }
    p
}

#[test]
fn at_rest_the_sums_are_the_models_at_rest() {
    let p = RingParams::reference();
    let pts = RingPoints {
        drive_rad: 1.2,
        resp_rad: 4.0,
    };
    for f in [3.0, 90.0, 142.4, 300.0, 1100.0] {
        let w = TAU * f;
        let at_rest = ring::mobility_direct(&p, PressureForm::Prestress, 80, pts, w);
        let y = rolling::ring_mobility(&p, PressureForm::Prestress, 80, pts, Rotation::REST, w);
        assert!(
            rel(y, at_rest) < 1e-12,
            "ring at {f} Hz: {y} against {at_rest}"
        );
    }
    let q = PlateParams::reference();
    let drive = PlatePoint {
        x_m: 0.1,
        y_m: 0.05,
    };
    let resp = PlatePoint {
        x_m: 0.7,
        y_m: 0.12,
    };
    let trunc = Truncation {
        m_max: 60,
        n_max: 6,
    };
    for f in [5.0, 140.0, 600.0, 1500.0] {
        let w = TAU * f;
        let at_rest = plate::mobility_direct(&q, trunc, Basis::Full, drive, resp, w);
        let y = rolling::plate_mobility(&q, 60, 6, drive, resp, Rotation::REST, w);
        assert!(
            rel(y, at_rest) < 1e-12,
            "plate at {f} Hz: {y} against {at_rest}"
        );
    }
    // A small speed is a small change.
    let w = TAU * 200.0;
    let y0 = rolling::ring_mobility(&p, PressureForm::Prestress, 80, pts, Rotation::REST, w);
    let y1 = rolling::ring_mobility(&p, PressureForm::Prestress, 80, pts, rot(1e-6, 1.0), w);
    assert!(rel(y1, y0) < 1e-6, "{y1} against {y0}");
}

#[test]
fn at_rest_the_modes_are_the_eigenvalues() {
    let p = RingParams::reference();
    for n in 0..=12 {
        let at_rest = ring::eigenpairs(&p, PressureForm::Prestress, n);
        for signed in [n as i64, -(n as i64)] {
            let modes = rolling::ring_modes(&p, PressureForm::Prestress, signed, Rotation::REST);
            assert_eq!(modes.len(), 2, "n = {signed}: {modes:?}");
            for (m, e) in modes.iter().zip(at_rest.iter()) {
                let g2 = m.ground * m.ground;
                assert!(
                    rel(g2, e.eigenvalue) < 1e-10,
                    "n = {signed}: {g2} against {}",
                    e.eigenvalue
                );
                assert_eq!(m.direction, Direction::Standing);
            }
        }
    }
}

/// The inextensible closed form of §9: `(n² + 1) λ² − 4nΩλ − K̂_n = 0`,
/// `K̂_n = (n² + 1) ω_n² + Ω² [χ (n² − 1)² − (n² + 1)]`, ground `λ − nΩ`:
/// the positive ground root.
fn inextensible_ground(p: &RingParams, n: i64, omega: f64, chi: f64) -> f64 {
    let nf = n as f64;
    let n2 = nf * nf;
    let wn2 = ring::inextensional_eigenvalue(p, PressureForm::Prestress, n.unsigned_abs() as usize);
    let k_hat = (n2 + 1.0) * wn2 + omega * omega * (chi * (n2 - 1.0).powi(2) - (n2 + 1.0));
    let (a, b, c) = (n2 + 1.0, -4.0 * nf * omega, -k_hat);
    let disc = (b * b - 4.0 * a * c).sqrt();
    [(-b + disc) / (2.0 * a), (-b - disc) / (2.0 * a)]
        .into_iter()
        .map(|l| l - nf * omega)
        .filter(|g| *g > 0.0)
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn inextensible_ring_matches_the_closed_form() {
    let p = stiff_ring(false);
    for chi in [1.0, 0.9] {
        for omega in [30.0, 100.0, 180.0] {
            for n in 1..=10i64 {
                for signed in [n, -n] {
                    let modes =
                        rolling::ring_modes(&p, PressureForm::Prestress, signed, rot(omega, chi));
                    let got = modes[0].ground.re;
                    let want = inextensible_ground(&p, signed, omega, chi);
                    assert!(
                        (got - want).abs() <= 1e-6 * want,
                        "n = {signed}, Ω = {omega}, χ = {chi}: {got} against {want}"
                    );
                }
            }
            // The rigid translation keeps its frequency at any speed.
            let rest = ring::inextensional_eigenvalue(&p, PressureForm::Prestress, 1).sqrt();
            for signed in [1, -1] {
                let g = rolling::ring_modes(&p, PressureForm::Prestress, signed, rot(omega, chi))
                    [0]
                .ground
                .re;
                assert!(
                    (g - rest).abs() <= 1e-6 * rest,
                    "n = {signed}: {g} against {rest}"
                );
            }
        }
    }
}

#[test]
fn the_frames_sign_is_pinned() {
    // Ω > 0: the harmonic e^{i(ωt + 2φ)} travels against the rotation and
    // is the lower of the n = 2 pair, 145.0 Hz; e^{i(ωt − 2φ)} the higher,
    // 183.2 Hz (163.0 at rest). A code with ω − nΩ would swap them.
    let p = stiff_ring(false);
    let r = rot(100.0, 1.0);
    let back = rolling::ring_modes(&p, PressureForm::Prestress, 2, r)[0];
    let fwd = rolling::ring_modes(&p, PressureForm::Prestress, -2, r)[0];
    assert_eq!(back.direction, Direction::Backward);
    assert_eq!(fwd.direction, Direction::Forward);
    assert!(
        (back.ground_hz() - 145.0).abs() < 0.05,
        "{}",
        back.ground_hz()
    );
    assert!(
        (fwd.ground_hz() - 183.2).abs() < 0.05,
        "{}",
        fwd.ground_hz()
    );
    let n7 = rolling::ring_modes(&p, PressureForm::Prestress, 7, r)[0].ground_hz();
    let n7f = rolling::ring_modes(&p, PressureForm::Prestress, -7, r)[0].ground_hz();
    assert!(
        (n7 - 260.2).abs() < 0.05 && (n7f - 474.1).abs() < 0.05,
        "{n7} {n7f}"
    );
    // Turning the other way swaps the directions.
    let back_neg = rolling::ring_modes(&p, PressureForm::Prestress, -2, rot(-100.0, 1.0))[0];
    assert_eq!(back_neg.direction, Direction::Backward);
    assert!((back_neg.ground_hz() - back.ground_hz()).abs() < 1e-9);
}

#[test]
fn harmonic_peaks_sit_at_the_modes_at_speed() {
    // Light loss: the peak of |G_n(ω)| of each signed harmonic lies at its
    // ground-frame natural frequency.
    let mut p = RingParams::reference();
    for eta in [&mut p.eta_d, &mut p.eta_k, &mut p.eta_kr, &mut p.eta_ktheta] {
        *eta = 1e-3;
    }
    let r = rot(120.0, 0.96);
    for n in [-5i64, -2, 2, 3, 6] {
        let mode = rolling::ring_modes(&p, PressureForm::Prestress, n, r)[0];
        let f0 = mode.ground_hz();
        let peak = (0..=4000)
            .map(|i| f0 * (0.99 + 0.02 * i as f64 / 4000.0))
            .max_by(|a, b| {
                let g = |f: f64| rolling::ring_g(&p, PressureForm::Prestress, n, r, TAU * f).norm();
                g(*a).total_cmp(&g(*b))
            })
            .unwrap();
        assert!(
            (peak - f0).abs() < 2e-4 * f0,
            "n = {n}: peak {peak} Hz, mode {f0} Hz"
        );
        assert!(
            mode.loss_factor() > 0.0 && mode.loss_factor() < 1e-2,
            "{}",
            mode.loss_factor()
        );
    }
}

/// The ring's ground-frame receptance (m/N) written here from
/// docs/model.md §9, summed over `n = −n_max..=n_max`, with the two signs
/// the model fixes as parameters: `frame` in `ω' = ω + frame·nΩ` and
/// `coriolis` in the Coriolis term `−coriolis·2ρhΩω'J`; `(1, 1)` is the
/// model, the others the wrong-sign variants a test must reject.
#[allow(clippy::too_many_arguments)]
pub(crate) fn ring_direct(
    p: &RingParams,
    n_max: i64,
    psi: f64,
    om: f64,
    chi: f64,
    w: f64,
    frame: f64,
    coriolis: f64,
) -> Complex64 {
    ring_direct_weighted(p, n_max, psi, om, chi, w, frame, coriolis, &|_| 1.0)
}

/// [`ring_direct`] with each signed order's term times `weight(n)`.
#[allow(clippy::too_many_arguments)]
fn ring_direct_weighted(
    p: &RingParams,
    n_max: i64,
    psi: f64,
    om: f64,
    chi: f64,
    w: f64,
    frame: f64,
    coriolis: f64,
    weight: &dyn Fn(i64) -> f64,
) -> Complex64 {
    let rho = p.rho_h_kg_m2;
    let mut sum = Complex64::new(0.0, 0.0);
    for n in -n_max..=n_max {
        let nf = n as f64;
        let wr = w + frame * nf * om;
        let [s11, mut s12, s22] =
            ring::stiffness(p, PressureForm::Prestress, n.unsigned_abs() as usize);
        if n < 0 {
            s12 = -s12;
        }
        // The loss of the material, signed by its own frequency ω'.
        let signed = |x: Complex64| match wr.partial_cmp(&0.0) {
            Some(std::cmp::Ordering::Less) => x.conj(),
            Some(std::cmp::Ordering::Equal) => Complex64::new(x.re, 0.0),
            _ => x,
        };
        let pre = chi * rho * om * om;
        let diag = -rho * (wr * wr + om * om);
        let a11 = signed(s11) + pre * (nf * nf + 1.0) + diag;
        let a12 = signed(s12) + pre * 2.0 * nf - coriolis * 2.0 * rho * om * wr;
        let a22 = signed(s22) + pre * (nf * nf + 1.0) + diag;
        sum += a22 / (a11 * a22 - a12 * a12) * Complex64::from_polar(weight(n), nf * psi);
    }
    sum / (TAU * p.a_m * p.b_m)
}

/// The harmonic `n` of a receptance `h(ψ, ω)` round the circumference:
/// `(1/J) Σ_j h(ψ_j, ω) e^{−inψ_j}` over `J = 64` equally spaced
/// separations (exact for sums over `|n| < 32`).
fn harmonic(h: &dyn Fn(f64, f64) -> Complex64, n: i64, w: f64) -> Complex64 {
    const J: usize = 64;
    (0..J)
        .map(|j| {
            let psi = TAU * j as f64 / J as f64;
            h(psi, w) * Complex64::from_polar(1.0, -(n as f64) * psi)
        })
        .sum::<Complex64>()
        / J as f64
}

/// `Ok` when `|g|` peaks within `tol` Hz of `f0` inside `f0 ± 3 Hz` (and
/// not at the window's edge); otherwise where it peaks.
fn peaks_at(g: &dyn Fn(f64) -> f64, f0: f64, tol: f64) -> Result<(), String> {
    let fs: Vec<f64> = (0..=3000).map(|i| f0 - 3.0 + 0.002 * i as f64).collect();
    let best = fs
        .iter()
        .copied()
        .max_by(|a, b| g(*a).total_cmp(&g(*b)))
        .unwrap();
    if (best - f0).abs() <= tol
        && (best - fs[0]).abs() > 0.1
        && (fs[fs.len() - 1] - best).abs() > 0.1
    {
        Ok(())
    } else {
        Err(format!("peaks at {best:.3} Hz, not at {f0} Hz"))
    }
}

/// The stiff ring's split at speed, a published closed form (docs/model.md
/// §9, inextensible limit, Ω = 100 rad/s, χ = 1; checked against the 2×2
/// quadratic eigenproblem to 1e-3 Hz): harmonic `n` of the transfer
/// receptance `h(ψ, ω)` peaks at the ground frequency of its direction
/// (n = +2: 145.0 Hz backward, −2: 183.2 Hz forward; ±7: 260.2, 474.1 Hz),
/// and n = ±1, the rigid translation, where it peaks at rest (`f1`).
fn stiff_ring_split(h: &dyn Fn(f64, f64) -> Complex64, f1: f64) -> Result<(), String> {
    for (n, f0) in [
        (2i64, 145.0),
        (-2, 183.2),
        (7, 260.2),
        (-7, 474.1),
        (1, f1),
        (-1, f1),
    ] {
        peaks_at(&|f| harmonic(h, n, TAU * f).norm(), f0, 0.15)
            .map_err(|e| format!("harmonic {n}: {e}"))?;
    }
    Ok(())
}

#[test]
fn the_frame_and_coriolis_signs_are_pinned_and_their_wrong_variants_fail() {
    // The inextensible ring with light loss at Ω = 100 rad/s: the harmonics
    // of the engine's transfer receptance (response round the ring, the
    // FRF a user gets, not its per-order term) peak at the closed form's
    // ground frequencies. The same check on the sum written here with
    // ω − nΩ (frame sign flipped) or with the Coriolis sign flipped fails:
    // the first swaps the directions of each pair, the second moves the
    // pairs and splits n = 1.
    let mut p = stiff_ring(false);
    for eta in [&mut p.eta_d, &mut p.eta_k, &mut p.eta_kr, &mut p.eta_ktheta] {
        *eta = 1e-3;
    }
    let n_max = 30;
    let at = |om: f64, frame: f64, coriolis: f64| {
        move |psi: f64, w: f64| ring_direct(&p, n_max, psi, om, 1.0, w, frame, coriolis)
    };
    let engine = |psi: f64, w: f64| {
        let pts = RingPoints {
            drive_rad: 0.3,
            resp_rad: 0.3 + psi,
        };
        rolling::ring_mobility(
            &p,
            PressureForm::Prestress,
            n_max as usize,
            pts,
            rot(100.0, 1.0),
            w,
        ) / Complex64::new(0.0, w)
    };
    // n = 1 at rest, from §3's sum (Ω = 0).
    let rest = at(0.0, 1.0, 1.0);
    let g1 = |f: f64| harmonic(&rest, 1, TAU * f).norm();
    let argmax = |fs: Vec<f64>| {
        fs.into_iter()
            .max_by(|a, b| g1(*a).total_cmp(&g1(*b)))
            .unwrap()
    };
    let coarse = argmax((0..=1000).map(|i| 100.0 + 0.1 * i as f64).collect());
    let f1 = argmax((0..=400).map(|i| coarse - 0.2 + 0.001 * i as f64).collect());
    stiff_ring_split(&engine, f1).unwrap();
    let frame = stiff_ring_split(&at(100.0, -1.0, 1.0), f1);
    let coriolis = stiff_ring_split(&at(100.0, 1.0, -1.0), f1);
    println!("ω − nΩ: {frame:?}\nCoriolis flipped: {coriolis:?}");
    assert!(frame.is_err(), "the check must reject ω − nΩ");
    assert!(
        coriolis.is_err(),
        "the check must reject the flipped Coriolis sign"
    );
    assert!(stiff_ring_split(&at(100.0, 1.0, 1.0), f1).is_ok());
    // The engine's sums are the sum written here, term for term (reference
    // ring with its loss, both directions, a transfer point, the truncated
    // and the closed-form sums).
    let q = RingParams::reference();
    for om in [90.0, -90.0] {
        for f in [40.0, 150.0, 333.0] {
            let w = TAU * f;
            let pts = RingPoints {
                drive_rad: 0.5,
                resp_rad: 4.4,
            };
            let mine = ring_direct(&q, 60, 3.9, om, 0.96, w, 1.0, 1.0);
            let direct =
                rolling::ring_mobility(&q, PressureForm::Prestress, 60, pts, rot(om, 0.96), w)
                    / Complex64::new(0.0, w);
            assert!(
                rel(direct, mine) < 1e-12,
                "{om} rad/s, {f} Hz: {direct} against {mine}"
            );
            let wrong = ring_direct(&q, 60, 3.9, om, 0.96, w, -1.0, 1.0);
            assert!(
                rel(wrong, mine) > 1e-3,
                "{om} rad/s, {f} Hz: the frame sign matters here"
            );
        }
    }
}

/// The plate's ground-frame receptance (m/N) written here from §9, over
/// `m = −m_max..=m_max`, `n = 1..=n_max`, with `frame` the sign in
/// `ω' = ω + frame·mΩ` (1: the model).
#[allow(clippy::too_many_arguments)]
pub(crate) fn plate_direct(
    q: &PlateParams,
    m_max: i64,
    n_max: usize,
    xi: f64,
    ys: (f64, f64),
    om: f64,
    w: f64,
    frame: f64,
) -> Complex64 {
    plate_direct_weighted(q, m_max, n_max, xi, ys, om, w, frame, &|_| 1.0)
}

/// [`plate_direct`] with each signed order's term times `weight(m)`.
#[allow(clippy::too_many_arguments)]
fn plate_direct_weighted(
    q: &PlateParams,
    m_max: i64,
    n_max: usize,
    xi: f64,
    (y0, y1): (f64, f64),
    om: f64,
    w: f64,
    frame: f64,
    weight: &dyn Fn(i64) -> f64,
) -> Complex64 {
    let rho = q.rho_h_kg_m2;
    let mut sum = Complex64::new(0.0, 0.0);
    for n in 1..=n_max {
        let shape_y = (q.k_n(n) * y0).sin() * (q.k_n(n) * y1).sin();
        for m in -m_max..=m_max {
            let mf = m as f64;
            let wr = w + frame * mf * om;
            let s = q.stiffness(q.k_m(m.unsigned_abs() as usize), q.k_n(n));
            let s = if wr < 0.0 { s.conj() } else { s };
            let d = s + rho * om * om * (mf * mf + 1.0) - rho * om * om - rho * wr * wr;
            sum += Complex64::from_polar(weight(m), TAU * mf * xi / q.lx_m) * shape_y / d;
        }
    }
    sum * (2.0 / (q.lx_m * q.ly_m))
}

#[test]
fn the_plates_doppler_split_is_pinned_and_its_wrong_variant_fails() {
    // The turning plate (χ = 1, light loss, n = 1 only): harmonic m of the
    // engine's transfer receptance round the tread peaks at
    // √(ω_m1² + m²Ω²) − mΩ, ω_m1 from the plate at rest (docs/model.md §9:
    // for χ = 1 only −ρh(ω² + 2mΩω) is left); m > 0 backward and lower.
    // With ω − mΩ the same check fails (the directions swap).
    let mut q = PlateParams::reference();
    for eta in [
        &mut q.eta_tx,
        &mut q.eta_ty,
        &mut q.eta_bx,
        &mut q.eta_by,
        &mut q.eta_bxy,
        &mut q.eta_s,
    ] {
        *eta = 1e-3;
    }
    let om = 80.0;
    let y = 0.3 * q.ly_m;
    let split = |h: &dyn Fn(f64, f64) -> Complex64| -> Result<(), String> {
        for m in [1i64, -1, 3, -3, 8, -8] {
            let w0 = q.eigenvalue(m.unsigned_abs() as usize, 1).re.sqrt();
            let mf = m as f64;
            let f0 = ((w0 * w0 + mf * mf * om * om).sqrt() - mf * om) / TAU;
            peaks_at(
                &|f| harmonic(h, m, TAU * f).norm(),
                f0,
                0.02 * f0.max(1.0) / 10.0,
            )
            .map_err(|e| format!("harmonic {m}: {e}"))?;
        }
        Ok(())
    };
    let lx = q.lx_m;
    let engine = |psi: f64, w: f64| {
        let drive = PlatePoint { x_m: 0.2, y_m: y };
        let resp = PlatePoint {
            x_m: 0.2 + psi / TAU * lx,
            y_m: y,
        };
        rolling::plate_mobility(&q, 30, 1, drive, resp, rot(om, 1.0), w) / Complex64::new(0.0, w)
    };
    split(&engine).unwrap();
    let wrong =
        split(&|psi: f64, w: f64| plate_direct(&q, 30, 1, psi / TAU * lx, (y, y), om, w, -1.0));
    println!("ω − mΩ: {wrong:?}");
    assert!(wrong.is_err(), "the check must reject ω − mΩ");
    assert!(
        split(&|psi: f64, w: f64| plate_direct(&q, 30, 1, psi / TAU * lx, (y, y), om, w, 1.0))
            .is_ok()
    );
    // The engine's sum is the one written here (reference plate, loss,
    // both directions, several transverse orders).
    let r = PlateParams::reference();
    let (a, b) = (
        PlatePoint {
            x_m: 0.2,
            y_m: 0.06,
        },
        PlatePoint {
            x_m: 1.1,
            y_m: 0.06,
        },
    );
    for om in [70.0, -70.0] {
        for f in [120.0, 700.0] {
            let w = TAU * f;
            let engine =
                rolling::plate_mobility(&r, 80, 5, a, b, rot(om, 1.0), w) / Complex64::new(0.0, w);
            let mine = plate_direct(&r, 80, 5, 0.9, (0.06, 0.06), om, w, 1.0);
            assert!(
                rel(engine, mine) < 1e-12,
                "{om} rad/s, {f} Hz: {engine} against {mine}"
            );
        }
    }
}

#[test]
fn the_signed_loss_keeps_every_harmonics_power_positive() {
    let p = RingParams::reference();
    let r = rot(100.0, 1.0);
    let mut negative_without = 0;
    for f in [5.0, 20.0, 50.0, 120.0, 300.0] {
        for n in -80..=80i64 {
            let w = TAU * f;
            let with = rolling::ring_harmonic_power(&p, PressureForm::Prestress, n, r, w, true);
            assert!(with >= 0.0, "n = {n}, {f} Hz: power {with}");
            let without = rolling::ring_harmonic_power(&p, PressureForm::Prestress, n, r, w, false);
            if without < 0.0 {
                negative_without += 1;
            }
        }
    }
    assert!(
        negative_without > 0,
        "without the sign some backward harmonic must hand power back"
    );
}

#[test]
fn the_point_mobility_at_low_frequency_takes_the_signed_loss() {
    // §9: the reference ring at Ω = 100 rad/s, 50 Hz: Re Y = 7.05e-5 m/(N s).
    let p = RingParams::reference();
    let pts = RingPoints {
        drive_rad: 1.5 * std::f64::consts::PI,
        resp_rad: 1.5 * std::f64::consts::PI,
    };
    let y = rolling::ring_mobility(
        &p,
        PressureForm::Prestress,
        2000,
        pts,
        rot(100.0, 1.0),
        TAU * 50.0,
    );
    assert!((y.re - 7.05e-5).abs() < 0.005e-5, "Re Y = {}", y.re);
}

#[test]
fn a_critical_speed_exists_only_below_a_full_hoop_fraction() {
    let p = RingParams::reference();
    assert_eq!(
        rolling::ring_critical_speed(&p, PressureForm::Prestress, 1.0),
        None
    );
    let (om, n) = rolling::ring_critical_speed(&p, PressureForm::Prestress, 0.5).expect("χ = 0.5");
    // There, the order's ground frequency is 0: det A_n(λ = nΩ) = 0.
    let just_below =
        rolling::ring_modes(&p, PressureForm::Prestress, n as i64, rot(0.999 * om, 0.5));
    let well_below = rolling::ring_modes(&p, PressureForm::Prestress, n as i64, rot(0.5 * om, 0.5));
    assert!(
        just_below[0].ground.re < 0.1 * well_below[0].ground.re,
        "n = {n}: {} rad/s just below {om} rad/s against {}",
        just_below[0].ground.re,
        well_below[0].ground.re
    );
    // With the ring's own static fraction it lies near 1,500 km/h.
    let chi = rolling::ring_static_hoop_fraction(&p);
    assert!((chi - 0.957).abs() < 1e-3, "{chi}");
    let (om, _) = rolling::ring_critical_speed(&p, PressureForm::Prestress, chi).expect("χ < 1");
    let kmh = om * p.a_m * 3.6;
    assert!((1000.0..2000.0).contains(&kmh), "{kmh} km/h");
    // The plate's: Re Λ_mn = (1 − χ)(m² + 1) Ω² at the lowest.
    let q = PlateParams::reference();
    let (om, m, n) = rolling::plate_critical_speed(&q, 0.5, 4).expect("χ = 0.5");
    let mode = rolling::plate_mode(&q, m as i64, n, rot(0.999 * om, 0.5)).expect("a mode");
    let rest = rolling::plate_mode(&q, m as i64, n, rot(0.5 * om, 0.5)).expect("a mode");
    assert!(mode.ground.re < 0.1 * rest.ground.re, "{mode:?}");
}

#[test]
fn the_ring_summed_over_every_order_at_speed_matches_brute_force() {
    let p = RingParams::reference();
    let n_brute = 100_000;
    let mut worst: f64 = 0.0;
    for (omega, chi) in [(0.0, 1.0), (100.0, 1.0), (-60.0, 0.96), (150.0, 0.5)] {
        for (drive, resp) in [(4.712, 4.712), (0.3, 2.0)] {
            let pts = RingPoints {
                drive_rad: drive,
                resp_rad: resp,
            };
            for f in [2.0, 50.0, 141.0, 260.0, 433.3, 900.0] {
                let w = TAU * f;
                let exact = rolling::ring_mobility_exact(
                    &p,
                    PressureForm::Prestress,
                    pts,
                    rot(omega, chi),
                    w,
                )
                .unwrap();
                let brute = rolling::ring_mobility(
                    &p,
                    PressureForm::Prestress,
                    n_brute,
                    pts,
                    rot(omega, chi),
                    w,
                );
                let e = rel(exact, brute);
                worst = worst.max(e);
                assert!(
                    e < 1e-9,
                    "Ω = {omega}, χ = {chi}, ψ = {}, {f} Hz: {exact} against {brute} ({e:.1e})",
                    resp - drive
                );
            }
        }
    }
    eprintln!("rolling ring, exact against 1e5 orders: worst {worst:.1e}");
}

#[test]
fn the_plate_summed_over_every_order_at_speed_matches_brute_force() {
    let q = PlateParams::reference();
    let m_brute = 100_000;
    let n_max = 3;
    let mut worst: f64 = 0.0;
    let centre = PlatePoint {
        x_m: 0.0,
        y_m: q.ly_m / 2.0,
    };
    let off = PlatePoint {
        x_m: 0.4,
        y_m: 0.05,
    };
    for (omega, chi) in [(0.0, 1.0), (100.0, 1.0), (-60.0, 0.96)] {
        for (drive, resp) in [(centre, centre), (centre, off)] {
            for f in [3.0, 60.0, 140.0, 480.0, 1300.0] {
                let w = TAU * f;
                let exact =
                    rolling::plate_mobility_exact(&q, n_max, drive, resp, rot(omega, chi), w)
                        .unwrap();
                let brute =
                    rolling::plate_mobility(&q, m_brute, n_max, drive, resp, rot(omega, chi), w);
                let e = rel(exact, brute);
                worst = worst.max(e);
                assert!(
                    e < 1e-9,
                    "Ω = {omega}, χ = {chi}, {f} Hz: {exact} against {brute} ({e:.1e})"
                );
            }
        }
    }
    eprintln!("rolling plate, exact in m against 1e5 orders: worst {worst:.1e}");
}

#[test]
fn modes_at_speed_lists_the_split_pairs_and_refuses_a_critical_speed() {
    let dir = tempfile::tempdir().unwrap();
    let out = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    // At rest, `--speed 0` changes nothing, byte for byte.
    let (a, b) = (out("rest"), out("zero"));
    assert!(tiresweep(&["modes", "--fmax", "400", "--out", &a, "-q"])
        .status
        .success());
    assert!(
        tiresweep(&["modes", "--fmax", "400", "--speed", "0", "--out", &b, "-q"])
            .status
            .success()
    );
    let read = |d: &str| std::fs::read_to_string(Path::new(d).join("modes.csv")).unwrap();
    assert_eq!(read(&a), read(&b));
    // 95.4 km/h on the reference ring (a = 0.265 m): Ω = 100 rad/s.
    let s = out("speed");
    let o = tiresweep(&[
        "modes", "--fmax", "400", "--speed", "95.4", "--out", &s, "-q",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = read(&s);
    assert!(
        text.contains("# rolling: speed 95.4 km/h, hoop fraction 1"),
        "{text}"
    );
    // The Campbell diagram replaces the shapes' picture.
    let png = std::fs::read(Path::new(&s).join("modes.png")).unwrap();
    assert!(
        png.starts_with(b"\x89PNG") && png.len() > 20_000,
        "{}",
        png.len()
    );
    let rows: Vec<Vec<String>> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    let find = |model: &str, order: &str, dir: &str| -> f64 {
        rows.iter()
            .find(|r| {
                r[0] == model
                    && r[1] == order
                    && r[2] == dir
                    && (r[4] == "flexural" || r[4] == "-")
                    && (model == "ring" || r[3] == "1")
            })
            .unwrap_or_else(|| panic!("no {model} {order} {dir} row in\n{text}"))[5]
            .parse()
            .unwrap()
    };
    let p = RingParams::reference();
    let r = rot(95.4 / 3.6 / p.a_m, 1.0);
    for n in [2i64, 5] {
        let back = rolling::ring_modes(&p, PressureForm::Prestress, n, r)[0].ground_hz();
        let fwd = rolling::ring_modes(&p, PressureForm::Prestress, -n, r)[0].ground_hz();
        assert_eq!(find("ring", &n.to_string(), "backward"), back);
        assert_eq!(find("ring", &n.to_string(), "forward"), fwd);
        assert!(back < fwd);
    }
    // The plate's pair of (m, n) = (3, 1) from the closed form's library
    // routine, and the standing m = 0.
    let q = PlateParams::reference();
    let rq = rot(95.4 / 3.6 / (q.lx_m / TAU), 1.0);
    let back = rolling::plate_mode(&q, 3, 1, rq).unwrap().ground_hz();
    assert_eq!(find("plate", "3", "backward"), back);
    assert!(find("plate", "0", "standing") > 0.0);
    // Past the critical speed of χ = 0 (about 310 km/h; every speed is held
    // within ±1000 km/h as well): refused by name.
    let o = tiresweep(&[
        "modes",
        "--speed",
        "900",
        "--hoop-fraction",
        "0",
        "--out",
        &out("crit"),
        "-q",
    ]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("--speed") && e.contains("900") && e.contains("critical speed"),
        "{e}"
    );
    assert!(!Path::new(&out("crit")).exists(), "nothing may be written");
    for bad in [["--hoop-fraction", "1.5"], ["--hoop-fraction", "nan"]] {
        let o = tiresweep(&[
            "modes",
            "--speed",
            "50",
            bad[0],
            bad[1],
            "--out",
            &out("bad"),
            "-q",
        ]);
        assert!(
            !o.status.success() && String::from_utf8_lossy(&o.stderr).contains("--hoop-fraction")
        );
    }
    let o = tiresweep(&["modes", "--speed", "inf", "--out", &out("bad"), "-q"]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("--speed"));
}

#[test]
fn the_block_paths_at_speed_match_the_per_bin_forms() {
    // The exact sums followed from bin to bin (roots continued by Aberth's
    // iteration) against each bin alone (Schur), and the precomputed
    // truncated sets against the direct sums, on a dense grid through
    // resonances, both turning directions.
    let p = RingParams::reference();
    let q = PlateParams::reference();
    let omegas: Vec<f64> = (0..400).map(|i| TAU * (0.5 + 3.0 * i as f64)).collect();
    for om in [90.0, -90.0] {
        let r = rot(om, 1.0);
        let pts = RingPoints {
            drive_rad: 4.712,
            resp_rad: 1.0,
        };
        let block =
            rolling::ring_mobilities_exact(&p, PressureForm::Prestress, pts, r, &omegas).unwrap();
        let set = rolling::RingRollingSet::new(&p, PressureForm::Prestress, 60, pts, r);
        let set_y = set.evaluate(&omegas);
        for (i, &w) in omegas.iter().enumerate() {
            let single =
                rolling::ring_mobility_exact(&p, PressureForm::Prestress, pts, r, w).unwrap();
            assert!(
                rel(block[i], single) < 1e-12,
                "ring {w}: {} vs {single}",
                block[i]
            );
            let direct = rolling::ring_mobility(&p, PressureForm::Prestress, 60, pts, r, w);
            assert!(
                rel(set_y[i], direct) < 1e-12,
                "ring set {w}: {} vs {direct}",
                set_y[i]
            );
        }
        let drive = PlatePoint {
            x_m: 0.1,
            y_m: q.ly_m / 2.0,
        };
        let resp = PlatePoint {
            x_m: 0.5,
            y_m: 0.04,
        };
        let block = rolling::plate_mobilities_exact(&q, 8, drive, resp, r, &omegas).unwrap();
        for (i, &w) in omegas.iter().enumerate() {
            let single = rolling::plate_mobility_exact(&q, 8, drive, resp, r, w).unwrap();
            assert!(
                rel(block[i], single) < 1e-12,
                "plate {w}: {} vs {single}",
                block[i]
            );
        }
        // The truncated sum as the closed form less its tails, against the
        // direct sum: a point and a transfer mobility; with m_max = 20 the
        // bins above (m_max + 1)|Ω| (300 Hz) take the direct path.
        let centre = PlatePoint {
            x_m: 0.1,
            y_m: q.ly_m / 2.0,
        };
        for (m_max, (d, s)) in [
            (300, (drive, resp)),
            (300, (centre, centre)),
            (20, (drive, resp)),
        ] {
            let set = rolling::PlateRollingSet::new(&q, m_max, 8, d, s, r);
            let set_y = set.evaluate(&omegas);
            let cut = rolling::plate_mobilities_truncated(
                &q,
                m_max,
                8,
                d,
                s,
                r,
                &omegas,
                &Default::default(),
            )
            .unwrap();
            for (i, &w) in omegas.iter().enumerate() {
                let direct = rolling::plate_mobility(&q, m_max, 8, d, s, r, w);
                assert!(
                    rel(set_y[i], direct) < 1e-12,
                    "plate set {w}: {} vs {direct}",
                    set_y[i]
                );
                assert!(
                    rel(cut[i], direct) < 1e-11,
                    "plate truncated, m_max {m_max}, {w}: {} vs {direct}",
                    cut[i]
                );
            }
        }
    }
}

#[test]
fn the_exact_sum_at_speed_holds_for_a_sensor_beside_the_force() {
    // ψ = 1e-4 rad: too near 0 for the half-lattice series, so the
    // correction walks the orders; ψ = 0.02: the series with a long shift.
    let p = RingParams::reference();
    for psi in [1e-4, 0.02] {
        let pts = RingPoints {
            drive_rad: 1.0,
            resp_rad: 1.0 + psi,
        };
        for f in [40.0, 300.0] {
            let w = TAU * f;
            let r = rot(120.0, 1.0);
            let exact =
                rolling::ring_mobility_exact(&p, PressureForm::Prestress, pts, r, w).unwrap();
            let brute = rolling::ring_mobility(&p, PressureForm::Prestress, 100_000, pts, r, w);
            assert!(
                rel(exact, brute) < 1e-9,
                "ψ = {psi}, {f} Hz: {exact} vs {brute}"
            );
        }
    }
}

/// One RK4 step of `q'' = (f(t) − (G + C) q' − K q) / m` for a vector
/// state `(q, q')`, complex, any size.
fn rk4_step(
    q: &mut [Complex64],
    v: &mut [Complex64],
    t: f64,
    dt: f64,
    accel: &dyn Fn(f64, &[Complex64], &[Complex64]) -> Vec<Complex64>,
) {
    let n = q.len();
    let add = |a: &[Complex64], b: &[Complex64], s: f64| -> Vec<Complex64> {
        a.iter().zip(b).map(|(x, y)| x + y * s).collect()
    };
    let k1q = v.to_vec();
    let k1v = accel(t, q, v);
    let (q2, v2) = (add(q, &k1q, dt / 2.0), add(v, &k1v, dt / 2.0));
    let k2q = v2.clone();
    let k2v = accel(t + dt / 2.0, &q2, &v2);
    let (q3, v3) = (add(q, &k2q, dt / 2.0), add(v, &k2v, dt / 2.0));
    let k3q = v3.clone();
    let k3v = accel(t + dt / 2.0, &q3, &v3);
    let (q4, v4) = (add(q, &k3q, dt), add(v, &k3v, dt));
    let k4q = v4.clone();
    let k4v = accel(t + dt, &q4, &v4);
    for i in 0..n {
        q[i] += (k1q[i] + k2q[i] * 2.0 + k3q[i] * 2.0 + k4q[i]) * (dt / 6.0);
        v[i] += (k1v[i] + k2v[i] * 2.0 + k3v[i] * 2.0 + k4v[i]) * (dt / 6.0);
    }
}

#[test]
fn a_time_integration_in_the_rotating_frame_gives_the_ground_frame_frf() {
    // The ring turning at Ω under a force fixed in space, integrated in
    // time in the rotating frame from rest: each material harmonic n is a
    // 2-DOF system with the Coriolis coupling 2iρhΩJ d/dt and the
    // centrifugal stiffness, driven by the force as it moves round the
    // material (θ_F = φ* − Ωt), its loss a viscous damper C_n = Im S_n /
    // |ω + nΩ| (dissipative whatever the sign of the forcing frequency).
    // Sampled at a point fixed in space once the transients have died, the
    // response at e^{iωt} is the ground-frame FRF summed over the same
    // orders, with its signed loss.
    let mut p = RingParams::reference();
    p.eta_k = 0.2;
    p.eta_kr = 0.2;
    p.eta_ktheta = 0.2;
    let form = PressureForm::Prestress;
    let om = 100.0;
    let r = rot(om, 0.9);
    let n_max = 8i64;
    let (phi_f, phi_s) = (0.4, 2.1);
    let rho = p.rho_h_kg_m2;
    // Both bins have harmonics turning backwards in the material frame
    // (ω + nΩ < 0 for n ≤ −3 and n ≤ −5).
    for f in [45.0, 70.0] {
        let w = TAU * f;
        // Per harmonic: K' (real), C (viscous), the fastest rotating-frame
        // frequency for the step.
        let mut fastest: f64 = w;
        let blocks: Vec<(i64, [[f64; 2]; 2], [[f64; 2]; 2])> = (-n_max..=n_max)
            .map(|n| {
                let [s11, s12, s22] = ring::stiffness(&p, form, n.unsigned_abs() as usize);
                let s12 = if n < 0 { -s12 } else { s12 };
                let nf = n as f64;
                let cent = r.hoop_fraction * rho * om * om;
                let k = [
                    [
                        s11.re + cent * (nf * nf + 1.0) - rho * om * om,
                        s12.re + cent * 2.0 * nf,
                    ],
                    [
                        s12.re + cent * 2.0 * nf,
                        s22.re + cent * (nf * nf + 1.0) - rho * om * om,
                    ],
                ];
                let wr = (w + nf * om).abs();
                let c = [[s11.im / wr, s12.im / wr], [s12.im / wr, s22.im / wr]];
                // The fastest rate of this harmonic's first-order system
                // [[0, I], [−K'/ρh, −(2iρhΩJ + C)/ρh]], damping included.
                let z = Complex64::new(0.0, 0.0);
                let one = Complex64::new(1.0, 0.0);
                let re = |x: f64| Complex64::new(-x / rho, 0.0);
                let g = Complex64::new(0.0, -2.0 * om);
                let sys = nalgebra::Matrix4::new(
                    z,
                    z,
                    one,
                    z, //
                    z,
                    z,
                    z,
                    one, //
                    re(k[0][0]),
                    re(k[0][1]),
                    re(c[0][0]),
                    g + re(c[0][1]), //
                    re(k[1][0]),
                    re(k[1][1]),
                    g + re(c[1][0]),
                    re(c[1][1]),
                );
                if let Some(ev) = nalgebra::Schur::new(sys).eigenvalues() {
                    for l in ev.iter() {
                        fastest = fastest.max(l.norm());
                    }
                }
                (n, k, c)
            })
            .collect();
        let dt = 1.0 / fastest;
        let t_end = 0.5;
        let steps = (t_end / dt).ceil() as usize;
        let dt = t_end / steps as f64;
        let i = Complex64::new(0.0, 1.0);
        let scale = 1.0 / (TAU * p.a_m * p.b_m);
        let accel = |t: f64, q: &[Complex64], v: &[Complex64]| -> Vec<Complex64> {
            let mut out = vec![Complex64::new(0.0, 0.0); q.len()];
            for (j, (n, k, c)) in blocks.iter().enumerate() {
                let nf = *n as f64;
                let theta_f = phi_f - om * t;
                let force = Complex64::from_polar(scale, w * t - nf * theta_f);
                let (w0, v0) = (q[2 * j], q[2 * j + 1]);
                let (dw, dv) = (v[2 * j], v[2 * j + 1]);
                // ρh q'' = f − 2iρhΩ J q' − C q' − K' q.
                let gyro = i * (2.0 * rho * om);
                let a0 = force
                    - gyro * dv
                    - (dw * c[0][0] + dv * c[0][1])
                    - (w0 * k[0][0] + v0 * k[0][1]);
                let a1 = -gyro * dw - (dw * c[1][0] + dv * c[1][1]) - (w0 * k[1][0] + v0 * k[1][1]);
                out[2 * j] = a0 / rho;
                out[2 * j + 1] = a1 / rho;
            }
            out
        };
        let size = 2 * blocks.len();
        let (mut q, mut v) = (
            vec![Complex64::new(0.0, 0.0); size],
            vec![Complex64::new(0.0, 0.0); size],
        );
        let sample = |t: f64, q: &[Complex64]| -> Complex64 {
            let theta_s = phi_s - om * t;
            let disp: Complex64 = blocks
                .iter()
                .enumerate()
                .map(|(j, (n, _, _))| q[2 * j] * Complex64::from_polar(1.0, *n as f64 * theta_s))
                .sum();
            // Y = iω w / F at e^{iωt}.
            i * w * disp * Complex64::from_polar(1.0, -w * t)
        };
        let mut t = 0.0;
        let mut late = Vec::new();
        for s in 0..steps {
            rk4_step(&mut q, &mut v, t, dt, &accel);
            t += dt;
            if s + 200 >= steps {
                late.push(sample(t, &q));
            }
        }
        let y_time = late[late.len() - 1];
        let drift = late.iter().map(|y| (y - y_time).norm()).fold(0.0, f64::max) / y_time.norm();
        let pts = RingPoints {
            drive_rad: phi_f,
            resp_rad: phi_s,
        };
        let y_frf = rolling::ring_mobility(&p, form, n_max as usize, pts, r, w);
        let e = rel(y_time, y_frf);
        eprintln!("ring in time at {f} Hz, Ω = {om}: {y_time} against the FRF {y_frf} ({e:.1e}, drift {drift:.1e})");
        assert!(drift < 1e-6, "transients left: {drift:.1e}");
        assert!(e < 1e-5, "{f} Hz: {e:.1e}");
    }
}

#[test]
fn sweep_at_speed_writes_ground_frame_curves_and_speed_zero_changes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = |name: &str| dir.path().join(name).display().to_string();
    let small = [
        "--bins", "101", "--fmax", "500", "--m-max", "200", "--n-max", "6", "-q",
    ];
    let run = |extra: &[&str], name: &str| {
        let mut args = vec!["sweep", "--out"];
        let o = out(name);
        args.push(&o);
        args.extend_from_slice(&small);
        args.extend_from_slice(extra);
        let r = tiresweep(&args);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    };
    run(&[], "rest");
    run(&["--speed", "0"], "zero");
    run(&["--speed", "100"], "speed");
    for f in ["ring.csv", "plate.csv", "mobility.png"] {
        let a = std::fs::read(dir.path().join("rest").join(f)).unwrap();
        let b = std::fs::read(dir.path().join("zero").join(f)).unwrap();
        assert!(a == b, "{f}: --speed 0 must be bit-identical to no speed");
    }
    // At speed: the rolling line in the metadata, and the values the direct
    // ground-frame sums give (an independent evaluation, term by term).
    let text = std::fs::read_to_string(dir.path().join("speed").join("plate.csv")).unwrap();
    assert!(text.contains("# rolling: speed 100 km/h"), "{text:.600}");
    let q = PlateParams::reference();
    let rq = Rotation::from_speed(100.0, q.lx_m / TAU, 1.0);
    let centre = PlatePoint {
        x_m: 0.0,
        y_m: q.ly_m / 2.0,
    };
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("freq"))
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 101);
    for row in rows.iter().skip(1).step_by(17) {
        let y = Complex64::new(row[1], row[2]);
        let direct = rolling::plate_mobility(&q, 200, 6, centre, centre, rq, TAU * row[0]);
        assert!(rel(y, direct) < 1e-12, "{} Hz: {y} vs {direct}", row[0]);
    }
    let ring = std::fs::read_to_string(dir.path().join("speed").join("ring.csv")).unwrap();
    assert!(
        ring.contains("# rolling: speed 100 km/h") && ring.contains("signed orders n = -100..100")
    );
    assert!(dir.path().join("speed").join("mobility.png").exists());
    // What runs at rest only refuses a speed by name, writing nothing.
    for cmd in [vec!["verify"], vec!["truncation"], vec!["transient"]] {
        let o = out("refused");
        let mut args = cmd.clone();
        args.extend_from_slice(&["--speed", "50", "-q", "--out", &o]);
        let r = tiresweep(&args);
        let e = String::from_utf8_lossy(&r.stderr);
        assert!(
            !r.status.success() && e.contains("--speed 50") && e.contains(cmd[0]),
            "{cmd:?}: {e}"
        );
        assert!(!Path::new(&o).exists(), "{cmd:?} wrote output");
    }
    let o = out("gpu");
    let r = tiresweep(&[
        "sweep",
        "--speed",
        "50",
        "--backend",
        "gpu",
        "-q",
        "--out",
        &o,
    ]);
    let e = String::from_utf8_lossy(&r.stderr);
    assert!(
        !r.status.success() && e.contains("--backend") && e.contains("CPU"),
        "{e}"
    );
    let r = tiresweep(&[
        "sweep", "--speed", "50", "--basis", "cos", "-q", "--out", &o,
    ]);
    let e = String::from_utf8_lossy(&r.stderr);
    assert!(
        !r.status.success() && e.contains("basis") && e.contains("rotation"),
        "{e}"
    );
    let r = tiresweep(&["sweep", "--hoop-fraction", "0.5", "-q", "--out", &o]);
    assert!(!r.status.success() && String::from_utf8_lossy(&r.stderr).contains("--hoop-fraction"));
    assert!(!Path::new(&o).exists());
}

#[test]
fn a_time_integration_of_the_turning_plate_gives_its_ground_frame_frf() {
    // The plate's twin of the ring's time-domain check: per signed m and
    // n a 1-DOF system in the rotating frame with the centrifugal terms,
    // a viscous damper Im S_mn / |ω + mΩ|, driven by the force as it moves
    // round the material (x_F = x* − RΩt, R = l_x / 2π), sampled at a point
    // fixed in space.
    let mut q = PlateParams::reference();
    q.eta_s = 0.4;
    q.eta_tx = 0.4;
    q.eta_ty = 0.4;
    let om = 80.0;
    let r = rot(om, 0.8);
    let (m_max, n_max) = (12i64, 3usize);
    let drive = PlatePoint {
        x_m: 0.2,
        y_m: 0.07,
    };
    let sensor = PlatePoint {
        x_m: 0.9,
        y_m: 0.11,
    };
    let rho = q.rho_h_kg_m2;
    let radius = q.lx_m / TAU;
    let i = Complex64::new(0.0, 1.0);
    for f in [60.0, 150.0] {
        let w = TAU * f;
        let mut terms = Vec::new();
        let mut fastest: f64 = w;
        for n in 1..=n_max {
            for m in -m_max..=m_max {
                let mf = m as f64;
                let s = q.stiffness(q.k_m(m.unsigned_abs() as usize), q.k_n(n));
                let k = s.re + r.hoop_fraction * rho * om * om * (mf * mf + 1.0) - rho * om * om;
                let c = s.im / (w + mf * om).abs();
                fastest = fastest.max((k / rho).abs().sqrt()).max(c / rho);
                terms.push((m, n, k, c));
            }
        }
        let t_end = 0.35;
        let steps = (t_end * fastest).ceil() as usize;
        let dt = t_end / steps as f64;
        let scale = 2.0 / (q.lx_m * q.ly_m);
        let accel = |t: f64, x: &[Complex64], v: &[Complex64]| -> Vec<Complex64> {
            terms
                .iter()
                .enumerate()
                .map(|(j, &(m, n, k, c))| {
                    let km = TAU * m as f64 / q.lx_m;
                    let x_f = drive.x_m - radius * om * t;
                    let force = Complex64::from_polar(
                        scale * (q.k_n(n) * drive.y_m).sin(),
                        w * t - km * x_f,
                    );
                    (force - v[j] * c - x[j] * k) / rho
                })
                .collect()
        };
        let (mut x, mut v) = (
            vec![Complex64::new(0.0, 0.0); terms.len()],
            vec![Complex64::new(0.0, 0.0); terms.len()],
        );
        let mut t = 0.0;
        for _ in 0..steps {
            rk4_step(&mut x, &mut v, t, dt, &accel);
            t += dt;
        }
        let x_s = sensor.x_m - radius * om * t;
        let disp: Complex64 = terms
            .iter()
            .enumerate()
            .map(|(j, &(m, n, _, _))| {
                x[j] * Complex64::from_polar(
                    (q.k_n(n) * sensor.y_m).sin(),
                    TAU * m as f64 / q.lx_m * x_s,
                )
            })
            .sum();
        let y_time = i * w * disp * Complex64::from_polar(1.0, -w * t);
        let y_frf = rolling::plate_mobility(&q, m_max as usize, n_max, drive, sensor, r, w);
        let e = rel(y_time, y_frf);
        eprintln!("plate in time at {f} Hz, Ω = {om}: {y_time} against the FRF {y_frf} ({e:.1e})");
        assert!(e < 1e-6, "{f} Hz: {e:.1e}");
    }
}

#[test]
fn maps_at_speed_are_the_ground_frame_mobility_point_by_point() {
    // The line (one FFT of the signed orders' coefficients per bin) and the
    // surface (one per transverse order) against the direct double sum at
    // each grid point, both models, a turning tire.
    use tiresweep::map::{self, LineKind, LineModel, LineSynth};
    use tiresweep::params::Config;
    let mut c = Config::default();
    c.rolling.speed_km_h = 90.0;
    c.rolling.hoop_fraction = 0.95;
    c.truncation.plate_m_max = tiresweep::problem::Order::Finite(60);
    c.truncation.plate_n_max = tiresweep::problem::Order::Finite(5);
    c.truncation.ring_n_max = tiresweep::problem::Order::Finite(40);
    c.points.plate_drive_x_m = Some(0.3);
    c.points.plate_drive_y_m = Some(0.06);
    c.points.ring_drive_deg = Some(40.0);
    let spell = |s: &str| s.to_string();
    let synth = LineSynth::new(64).unwrap();
    let omegas = [TAU * 75.0, TAU * 333.0];
    let mut backend = tiresweep::sweep::cpu::CpuBackend;
    let q = c.plate;
    let (drive, _) = c.plate_points();
    let plate = map::line_model(&c, LineKind::Plate, Some(0.11), false, &spell).unwrap();
    assert!(matches!(plate, LineModel::RollingPlate { .. }));
    let lines = plate.lines(&mut backend, &synth, &omegas).unwrap();
    let xs = synth.positions(q.lx_m);
    let ys = [0.03, 0.11];
    for (b, &w) in omegas.iter().enumerate() {
        let surface = map::surface_rolling(
            &q,
            c.plate_truncation_or(0),
            drive,
            c.plate_rotation(),
            &synth,
            &ys,
            w,
        );
        for j in [0, 7, 31, 50] {
            let at = |y: f64| {
                let resp = PlatePoint { x_m: xs[j], y_m: y };
                rolling::plate_mobility(&q, 60, 5, drive, resp, c.plate_rotation(), w)
            };
            assert!(
                rel(lines[b][j], at(0.11)) < 1e-12,
                "plate line, bin {b}, point {j}"
            );
            for (l, &y) in ys.iter().enumerate() {
                assert!(
                    rel(surface[l * 64 + j], at(y)) < 1e-12,
                    "surface, bin {b}, ({j}, {l})"
                );
            }
        }
    }
    let ring = map::line_model(&c, LineKind::Ring, None, false, &spell).unwrap();
    let lines = ring.lines(&mut backend, &synth, &omegas).unwrap();
    let thetas = synth.positions(TAU);
    for (b, &w) in omegas.iter().enumerate() {
        for j in [0, 9, 40] {
            let pts = RingPoints {
                drive_rad: 40f64.to_radians(),
                resp_rad: thetas[j],
            };
            let direct = rolling::ring_mobility(
                &c.ring,
                PressureForm::Prestress,
                40,
                pts,
                c.ring_rotation(),
                w,
            );
            assert!(
                rel(lines[b][j], direct) < 1e-12,
                "ring line, bin {b}, point {j}"
            );
        }
    }
    // An exact truncation and the GPU are refused at speed, by name.
    let mut e = c.clone();
    e.truncation.plate_m_max = tiresweep::problem::Order::Exact;
    let err = map::line_model(&e, LineKind::Plate, None, false, &spell)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("plate_m_max") && err.contains("finite truncation"),
        "{err}"
    );
    let err = map::line_model(&c, LineKind::Ring, None, true, &spell)
        .unwrap_err()
        .to_string();
    assert!(err.contains("backend") && err.contains("CPU"), "{err}");
}

#[test]
fn map_line_at_speed_draws_both_signs_of_the_wavenumber() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().join("m").display().to_string();
    let r = tiresweep(&[
        "map", "line", "--speed", "100", "--bins", "60", "--fmax", "600", "--m-max", "200",
        "--n-max", "4", "--nx", "128", "-q", "--out", &o,
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let meta = std::fs::read_to_string(dir.path().join("m").join("map-line-plate.txt")).unwrap();
    assert!(
        meta.contains("rolling at 100 km/h") && meta.contains("signed orders m = -200..200"),
        "{meta}"
    );
    assert!(dir
        .path()
        .join("m")
        .join("map-line-plate-dispersion.png")
        .exists());
}

#[test]
fn the_material_sensor_is_the_direct_sum_of_i_omega_plus_n_omega() {
    // `--sensor material`: i(ω + nΩ) per harmonic, against the direct sum
    // written here, at Ω = ±100 rad/s (the plate ±50), the ring and the
    // plate, point and transfer, every order in closed form and a finite
    // truncation; `fixed` is iω times the same displacement sum.
    //
    // The direct sum's own tail sets how many orders it needs. The loss
    // changes sign with ω' = ω + nΩ, so n (G_n − G_{−n}) falls only like
    // n⁻³ and the material reading's S₁ = Σ n G_n truncated at |n| ≤ N is
    // off by about N⁻²: on the ring's point at 3 Hz, 1.2e-6 at N = 10⁴,
    // 1.2e-8 at 10⁵ (measured), so 10⁴ orders cannot check a closed form
    // to 1e-9. Both direct sums here run to N = 10⁶ (tail near 1e-10); a
    // finite truncation is its own direct sum to rounding.
    use tiresweep::problem::{Model, Order, PlateProblem, Problem, RingProblem};
    let ws: Vec<f64> = [3.0, 50.0, 142.0, 300.0, 820.0]
        .iter()
        .map(|f| TAU * f)
        .collect();
    let big = 1_000_000i64;
    let tolerance = 1e-9;
    // The same direct sum to 10⁴ orders misses the closed form by its
    // tail, and by the N⁻² law: checked on the ring's point at 3 Hz below.
    let mut short_tail = None;
    for om in [100.0, -100.0] {
        for sensor in [Sensor::Fixed, Sensor::Material] {
            let r = Rotation {
                sensor,
                ..rot(om, 1.0)
            };
            let reading = |n: i64, w: f64| match sensor {
                Sensor::Fixed => w,
                Sensor::Material => w + n as f64 * om,
            };
            for (order, n_sum) in [(Order::Exact, big), (Order::Finite(100), 100)] {
                for (d, q) in [(0.4, 0.4), (0.4, 2.9)] {
                    let ring = Model::Ring(RingProblem {
                        params: RingParams::reference(),
                        form: PressureForm::Prestress,
                        n_max: order,
                        points: RingPoints {
                            drive_rad: d,
                            resp_rad: q,
                        },
                        rotation: r,
                    });
                    let y = Problem::new(ring, 1 << 32)
                        .unwrap()
                        .evaluate(&mut tiresweep::sweep::cpu::CpuBackend, &ws, &|_| {})
                        .unwrap();
                    for (v, &w) in y.iter().zip(&ws) {
                        let want = Complex64::new(0.0, 1.0)
                            * ring_direct_weighted(
                                &RingParams::reference(),
                                n_sum,
                                q - d,
                                om,
                                1.0,
                                w,
                                1.0,
                                1.0,
                                &|n| reading(n, w),
                            );
                        let e = rel(*v, want);
                        let tol = tolerance;
                        if order == Order::Exact
                            && sensor == Sensor::Material
                            && d == q
                            && w == ws[0]
                            && om > 0.0
                        {
                            let short = Complex64::new(0.0, 1.0)
                                * ring_direct_weighted(
                                    &RingParams::reference(),
                                    10_000,
                                    0.0,
                                    om,
                                    1.0,
                                    w,
                                    1.0,
                                    1.0,
                                    &|n| reading(n, w),
                                );
                            short_tail = Some((rel(short, *v), rel(short, want)));
                        }
                        assert!(
                            e < tol,
                            "ring {order:?}, {sensor:?}, Ω = {om}, {} Hz, ψ = {}: {e:.2e}",
                            w / TAU,
                            q - d
                        );
                    }
                }
            }
            let p = PlateParams::reference();
            for (order, m_sum) in [(Order::Exact, big), (Order::Finite(150), 150)] {
                for (x0, x1) in [(0.3, 0.3), (0.3, 1.2)] {
                    let (y0, y1) = (0.07, 0.12);
                    let plate = Model::Plate(PlateProblem {
                        params: p,
                        m_max: order,
                        n_max: 3,
                        n_tol: None,
                        basis: Basis::Full,
                        drive: PlatePoint { x_m: x0, y_m: y0 },
                        resp: PlatePoint { x_m: x1, y_m: y1 },
                        rotation: Rotation {
                            sensor,
                            ..rot(om * 0.5, 1.0)
                        },
                    });
                    let y = Problem::new(plate, 1 << 32)
                        .unwrap()
                        .evaluate(&mut tiresweep::sweep::cpu::CpuBackend, &ws, &|_| {})
                        .unwrap();
                    for (v, &w) in y.iter().zip(&ws) {
                        let omp = om * 0.5;
                        let want = Complex64::new(0.0, 1.0)
                            * plate_direct_weighted(
                                &p,
                                m_sum,
                                3,
                                x1 - x0,
                                (y0, y1),
                                omp,
                                w,
                                1.0,
                                &|m| match sensor {
                                    Sensor::Fixed => w,
                                    Sensor::Material => w + m as f64 * omp,
                                },
                            );
                        let e = rel(*v, want);
                        let tol = tolerance;
                        assert!(
                            e < tol,
                            "plate {order:?}, {sensor:?}, Ω = {omp}, {} Hz, {x0} {x1}: {e:.2e}",
                            w / TAU
                        );
                    }
                }
            }
        }
    }
    // The 10⁴-order sum misses both the closed form and the 10⁶-order sum
    // by one and the same tail, of the size the N⁻² law gives.
    let (to_closed, to_long) = short_tail.expect("the ring's point at 3 Hz was checked");
    assert!(
        (5e-7..3e-6).contains(&to_closed) && (to_closed - to_long).abs() < 1e-2 * to_closed,
        "10⁴ orders: {to_closed:.3e} from the closed form, {to_long:.3e} from 10⁶ orders"
    );
    // The two readings differ at speed (the figures: Ω = 100 rad/s,
    // point, 50 Hz, Re Y 7.05e-5 fixed against 2.98e-4 material).
    let q = RingParams::reference();
    let w = TAU * 50.0;
    let fixed = Complex64::new(0.0, w) * ring_direct(&q, big, 0.0, 100.0, 1.0, w, 1.0, 1.0);
    let material = Complex64::new(0.0, 1.0)
        * ring_direct_weighted(&q, big, 0.0, 100.0, 1.0, w, 1.0, 1.0, &|n| {
            w + n as f64 * 100.0
        });
    assert!((fixed.re - 7.05e-5).abs() < 0.01e-5, "{fixed}");
    assert!((material.re - 2.98e-4).abs() < 0.01e-4, "{material}");
}
