//! The rolling tire (docs/model.md §9), the direct evaluation: the limits,
//! closed forms and identities that pin it down.

use num_complex::Complex64;
use std::path::Path;
use tiresweep::model::plate::{self, Basis, PlateParams, PlatePoint, Truncation};
use tiresweep::model::ring::{self, PressureForm, RingParams, RingPoints};
use tiresweep::model::rolling::{self, Direction, Rotation};

const TAU: f64 = 2.0 * std::f64::consts::PI;

fn rot(omega: f64, chi: f64) -> Rotation {
    Rotation {
        omega_rad_s: omega,
        hoop_fraction: chi,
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

#[test]
fn reciprocity_with_rotation_reverses_the_speed() {
    let p = RingParams::reference();
    let (a, b) = (0.5, 4.4);
    for f in [40.0, 150.0, 333.0] {
        let w = TAU * f;
        let ab = rolling::ring_mobility(
            &p,
            PressureForm::Prestress,
            60,
            RingPoints {
                drive_rad: b,
                resp_rad: a,
            },
            rot(90.0, 0.96),
            w,
        );
        let ba = rolling::ring_mobility(
            &p,
            PressureForm::Prestress,
            60,
            RingPoints {
                drive_rad: a,
                resp_rad: b,
            },
            rot(-90.0, 0.96),
            w,
        );
        let same_speed = rolling::ring_mobility(
            &p,
            PressureForm::Prestress,
            60,
            RingPoints {
                drive_rad: a,
                resp_rad: b,
            },
            rot(90.0, 0.96),
            w,
        );
        assert!(rel(ab, ba) < 1e-12, "{f} Hz: {ab} against {ba}");
        assert!(
            rel(same_speed, ab) > 1e-3,
            "rotation must break the symmetry at {f} Hz"
        );
    }
    let q = PlateParams::reference();
    let pa = PlatePoint {
        x_m: 0.2,
        y_m: 0.06,
    };
    let pb = PlatePoint {
        x_m: 1.1,
        y_m: 0.11,
    };
    for f in [120.0, 700.0] {
        let w = TAU * f;
        let ab = rolling::plate_mobility(&q, 80, 5, pb, pa, rot(70.0, 1.0), w);
        let ba = rolling::plate_mobility(&q, 80, 5, pa, pb, rot(-70.0, 1.0), w);
        assert!(rel(ab, ba) < 1e-12, "plate {f} Hz: {ab} against {ba}");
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
fn the_plates_modes_at_speed_follow_the_closed_form() {
    // χ = 1, undamped: ground frequencies √(ω_mn² + m²Ω²) ∓ |m|Ω.
    let mut q = PlateParams::reference();
    for eta in [
        &mut q.eta_tx,
        &mut q.eta_ty,
        &mut q.eta_bx,
        &mut q.eta_by,
        &mut q.eta_bxy,
        &mut q.eta_s,
    ] {
        *eta = 0.0;
    }
    let om = 80.0;
    for n in 1..=3 {
        for m in 0..=20i64 {
            let w0 = q.eigenvalue(m as usize, n).re.sqrt();
            let base = (w0 * w0 + (m * m) as f64 * om * om).sqrt();
            let back = rolling::plate_mode(&q, m, n, rot(om, 1.0)).unwrap();
            let fwd = rolling::plate_mode(&q, -m, n, rot(om, 1.0)).unwrap();
            let mf = m as f64;
            assert!(
                (back.ground.re - (base - mf * om)).abs() < 1e-9 * base,
                "m = {m}, n = {n}"
            );
            assert!(
                (fwd.ground.re - (base + mf * om)).abs() < 1e-9 * base,
                "m = -{m}, n = {n}"
            );
        }
    }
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

fn tiresweep(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_tiresweep"))
        .args(args)
        .output()
        .expect("run tiresweep")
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
    // Past the critical speed of χ = 0.9577 (about 1,505 km/h): refused by name.
    let o = tiresweep(&[
        "modes",
        "--speed",
        "3000",
        "--hoop-fraction",
        "0.9577",
        "--out",
        &out("crit"),
        "-q",
    ]);
    assert!(!o.status.success());
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("--speed") && e.contains("3000") && e.contains("critical speed"),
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
            let cut =
                rolling::plate_mobilities_truncated(&q, m_max, 8, d, s, r, &omegas, &set).unwrap();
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
