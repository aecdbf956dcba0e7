//! Exact sums over the circumferential order: the lattice Green's function,
//! root finders, close roots, and both models against brute-force modal
//! sums, the infinite plate and reciprocity.

use crate::common::tiresweep;
use crate::common::{omega, rel, rng};
use num_complex::Complex64;
use rand::Rng;
use std::f64::consts::PI;
use tiresweep::model::exact::{self, cubic_roots, green, quadratic_roots, rational_lattice_sum};
use tiresweep::model::infinite;
use tiresweep::model::plate::{self, Basis, PlateParams, PlatePoint, Truncation};
use tiresweep::model::ring::{self, PressureForm, RingParams, RingPoints};
use tiresweep::sweep::cpu;

type C = Complex64;

/// `Σ_{|m| ≤ m_max} e^{i k_m ξ} / Π_j (k_m² − u_j)`, term by term.
fn brute_lattice(roots: &[C], num: &[C], xi: f64, period: f64, m_max: i64) -> C {
    let mut s = C::new(0.0, 0.0);
    // Smallest terms first.
    for m in (0..=m_max).rev() {
        for sign in [1i64, -1] {
            if m == 0 && sign < 0 {
                continue;
            }
            let k = 2.0 * PI * (sign * m) as f64 / period;
            let u = C::new(k * k, 0.0);
            let mut d = C::new(1.0, 0.0);
            for r in roots {
                d *= u - r;
            }
            let n = num
                .iter()
                .rev()
                .fold(C::new(0.0, 0.0), |acc, c| acc * u + c);
            s += C::from_polar(1.0, k * xi) * n / d;
        }
    }
    s
}

/// Ascending coefficients of `Π_j (u − u_j)`.
fn poly_from_roots(roots: &[C]) -> Vec<C> {
    let mut c = vec![C::new(1.0, 0.0)];
    for r in roots {
        let mut next = vec![C::new(0.0, 0.0); c.len() + 1];
        for (k, ck) in c.iter().enumerate() {
            next[k + 1] += ck;
            next[k] -= ck * r;
        }
        c = next;
    }
    c
}

fn plate_brute(
    p: &PlateParams,
    m_max: usize,
    n_max: usize,
    basis: Basis,
    drive: PlatePoint,
    resp: PlatePoint,
    omegas: &[f64],
) -> Vec<C> {
    let set = plate::modal_set(p, Truncation { m_max, n_max }, basis, drive, resp);
    cpu::evaluate(&set, omegas, &|_| {})
}

fn plate_exact(
    p: &PlateParams,
    n_max: usize,
    basis: Basis,
    drive: PlatePoint,
    resp: PlatePoint,
    omegas: &[f64],
) -> Vec<C> {
    omegas
        .iter()
        .map(|&w| exact::plate_mobility(p, n_max, basis, drive, resp, w).unwrap())
        .collect()
}

fn max_err_over_peak(a: &[C], b: &[C]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).norm() / y.norm().max(1e-300))
        .fold(0.0, f64::max)
}

#[test]
fn green_function_derivatives_match_finite_differences() {
    let mut r = rng(11);
    for _ in 0..40 {
        let period = r.gen_range(0.5..3.0);
        let u = C::new(r.gen_range(-50.0..400.0), r.gen_range(0.5..40.0));
        let xi = r.gen_range(0.0..period);
        let h = 1e-4 * u.norm();
        let g = |v: C| green(v, xi, period).unwrap().g;
        let g0 = green(u, xi, period).unwrap();
        // Five-point stencils, error O(h⁴).
        let (p1, m1, p2, m2) = (g(u + h), g(u - h), g(u + 2.0 * h), g(u - 2.0 * h));
        let fd1 = (-p2 + p1 * 8.0 - m1 * 8.0 + m2) / (12.0 * h);
        let fd2 = (-p2 + p1 * 16.0 - g0.g * 30.0 + m1 * 16.0 - m2) / (12.0 * h * h);
        assert!(rel(g0.dg, fd1) < 1e-8, "dg {} vs {}", g0.dg, fd1);
        assert!(rel(g0.d2g, fd2) < 1e-6, "d2g {} vs {}", g0.d2g, fd2);
    }
}

#[test]
fn rational_lattice_sums_match_brute_force_including_close_roots() {
    let period = 1.7;
    // Two and three roots, well separated and nearly coincident (down to
    // 1e-12 relative), a linear numerator, ξ at 0, inside and near L.
    let base = C::new(37.0, 4.0);
    let cases: Vec<(Vec<C>, Vec<C>)> = vec![
        (vec![base, C::new(-20.0, 1.0)], vec![C::new(1.0, 0.0)]),
        (vec![base, base * (1.0 + 1e-7)], vec![C::new(1.0, 0.0)]),
        (vec![base, base * (1.0 + 1e-12)], vec![C::new(1.0, 0.0)]),
        (vec![base, base], vec![C::new(1.0, 0.0)]),
        (
            vec![base, C::new(-20.0, 1.0), C::new(300.0, -9.0)],
            vec![C::new(2.0, 1.0), C::new(-0.5, 0.0)],
        ),
        (
            vec![base, base * (1.0 + 1e-9), C::new(300.0, -9.0)],
            vec![C::new(2.0, 1.0), C::new(-0.5, 0.0)],
        ),
        (
            vec![C::new(300.0, -9.0), base, base * (1.0 - 3e-11)],
            vec![C::new(2.0, 1.0), C::new(-0.5, 0.0)],
        ),
        (
            vec![base, base * (1.0 + 1e-9), base * (1.0 - 2e-9)],
            vec![C::new(2.0, 1.0), C::new(-0.5, 0.0)],
        ),
    ];
    for (roots, num) in &cases {
        for xi in [
            0.0,
            0.3,
            1.1,
            period * (1.0 - 1e-12),
            period,
            -0.4,
            2.0 * period + 0.3,
        ] {
            let got =
                rational_lattice_sum(num, &poly_from_roots(roots), roots, xi, period).unwrap();
            let want = brute_lattice(roots, num, xi, period, 100_000);
            assert!(
                rel(got, want) < 1e-9,
                "roots {roots:?} xi {xi}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn root_finders_recover_known_roots() {
    let mut r = rng(5);
    for _ in 0..200 {
        let mut z = || C::new(r.gen_range(-1e3..1e3), r.gen_range(-1e3..1e3));
        let (a, b, c) = (z(), z(), z());
        let lead = z();
        let got = cubic_roots(
            lead,
            -lead * (a + b + c),
            lead * (a * b + b * c + c * a),
            -lead * a * b * c,
        );
        for want in [a, b, c] {
            let best = got
                .iter()
                .map(|g| (g - want).norm())
                .fold(f64::MAX, f64::min);
            assert!(best < 1e-9 * want.norm().max(1.0), "{want} not in {got:?}");
        }
        let q = quadratic_roots(lead, -lead * (a + b), lead * a * b).unwrap();
        for want in [a, b] {
            let best = q.iter().map(|g| (g - want).norm()).fold(f64::MAX, f64::min);
            assert!(best < 1e-10 * want.norm().max(1.0), "{want} not in {q:?}");
        }
    }
    // Widely separated magnitudes, where Cardano alone would lose the small
    // root: 1e-6, 1, 1e6.
    let (a, b, c) = (C::new(1e-6, 1e-8), C::new(1.0, 0.1), C::new(1e6, 3e4));
    let got = cubic_roots(
        C::new(1.0, 0.0),
        -(a + b + c),
        a * b + b * c + c * a,
        -a * b * c,
    );
    for want in [a, b, c] {
        let best = got
            .iter()
            .map(|g| (g - want).norm())
            .fold(f64::MAX, f64::min);
        assert!(best < 1e-12 * want.norm(), "{want} not in {got:?}");
    }
}

fn centre(p: &PlateParams) -> PlatePoint {
    PlatePoint {
        x_m: 0.0,
        y_m: p.ly_m / 2.0,
    }
}

#[test]
fn plate_exact_equals_brute_force_with_a_hundred_thousand_orders() {
    let p = PlateParams::reference();
    let omegas: Vec<f64> = (0..24).map(|i| omega(5.0 + 83.0 * i as f64)).collect();
    let n_max = 12;
    let drive = PlatePoint {
        x_m: 0.21,
        y_m: 0.061,
    };
    for (resp, basis) in [
        (centre(&p), Basis::Full),
        (
            PlatePoint {
                x_m: 1.3,
                y_m: 0.15,
            },
            Basis::Full,
        ),
        (
            PlatePoint {
                x_m: 0.9,
                y_m: 0.02,
            },
            Basis::Cos,
        ),
    ] {
        let brute = plate_brute(&p, 100_000, n_max, basis, drive, resp, &omegas);
        let ex = plate_exact(&p, n_max, basis, drive, resp, &omegas);
        let err = max_err_over_peak(&ex, &brute);
        assert!(err < 1e-9, "{basis:?} resp {resp:?}: {err:e}");
    }
}

#[test]
fn plate_m_tail_falls_like_the_inverse_cube() {
    let p = PlateParams::reference();
    let pt = centre(&p);
    let omegas: Vec<f64> = [150.0, 700.0, 1500.0].iter().map(|&f| omega(f)).collect();
    let n_max = 5;
    let ex = plate_exact(&p, n_max, Basis::Full, pt, pt, &omegas);
    let errs: Vec<f64> = [200usize, 400, 800]
        .iter()
        .map(|&m| {
            max_err_over_peak(
                &plate_brute(&p, m, n_max, Basis::Full, pt, pt, &omegas),
                &ex,
            )
        })
        .collect();
    for w in errs.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (6.5..9.5).contains(&ratio),
            "errors {errs:?}: ratio {ratio}"
        );
    }
}

#[test]
fn ring_exact_equals_brute_force_and_tail_falls_like_the_inverse_cube() {
    let p = RingParams::reference();
    let omegas: Vec<f64> = (0..24).map(|i| omega(3.0 + 87.0 * i as f64)).collect();
    for form in [PressureForm::Prestress, PressureForm::Follower] {
        for pts in [
            RingPoints {
                drive_rad: 1.5 * PI,
                resp_rad: 1.5 * PI,
            },
            RingPoints {
                drive_rad: 1.5 * PI,
                resp_rad: 0.3,
            },
            RingPoints {
                drive_rad: 0.1,
                resp_rad: 2.0,
            },
        ] {
            let ex: Vec<C> = omegas
                .iter()
                .map(|&w| exact::ring_mobility(&p, form, pts, w).unwrap())
                .collect();
            let brute =
                |n: usize| cpu::evaluate(&ring::modal_set(&p, form, n, pts), &omegas, &|_| {});
            let err = max_err_over_peak(&ex, &brute(100_000));
            assert!(err < 1e-9, "{form:?} {pts:?}: {err:e}");
            if pts.drive_rad == pts.resp_rad {
                let e: Vec<f64> = [100usize, 200, 400]
                    .iter()
                    .map(|&n| max_err_over_peak(&brute(n), &ex))
                    .collect();
                for w in e.windows(2) {
                    let ratio = w[0] / w[1];
                    assert!((6.5..9.5).contains(&ratio), "{form:?} errors {e:?}");
                }
            }
        }
    }
}

#[test]
fn wide_plate_approaches_the_infinite_plate() {
    let mut p = PlateParams::reference();
    p.ly_m *= 10.0;
    let pt = centre(&p);
    let freqs: Vec<f64> = (0..21).map(|i| 1000.0 + 50.0 * i as f64).collect();
    let mut worst: f64 = 0.0;
    let mut mean = 0.0;
    for &f in &freqs {
        let w = omega(f);
        let y = exact::plate_mobility(&p, 4000, Basis::Full, pt, pt, w).unwrap();
        let yi = infinite::mobility_damped(&p, w);
        let db = 20.0 * (y.norm() / yi.norm()).log10();
        worst = worst.max(db.abs());
        mean += db.abs() / freqs.len() as f64;
    }
    eprintln!("plate 10x wider, exact in m, N = 4000, 1-2 kHz against the damped infinite plate: worst {worst:.3} dB, mean {mean:.3} dB");
    assert!(worst < 0.5, "worst {worst} dB, mean {mean} dB");
}

#[test]
fn plate_exact_is_reciprocal_in_both_bases_and_every_quadrant() {
    let p = PlateParams::reference();
    let l = p.lx_m;
    let w = omega(640.0);
    for basis in [Basis::Full, Basis::Cos] {
        for (xa, xb) in [
            (0.1, 0.2),
            (0.1, 0.3 * l),
            (0.05, 0.6 * l),
            (0.2, 0.9 * l),
            (0.0, 0.0),
            (0.4, l - 1e-13),
        ] {
            let a = PlatePoint { x_m: xa, y_m: 0.04 };
            let b = PlatePoint { x_m: xb, y_m: 0.13 };
            let ab = exact::plate_mobility(&p, 30, basis, a, b, w).unwrap();
            let ba = exact::plate_mobility(&p, 30, basis, b, a, w).unwrap();
            assert!(rel(ab, ba) < 1e-12, "{basis:?} ({xa}, {xb}): {ab} vs {ba}");
        }
    }
    // Rotation invariance of the full basis: only x − x0 matters.
    let a = exact::plate_mobility(
        &p,
        30,
        Basis::Full,
        PlatePoint {
            x_m: 0.3,
            y_m: 0.05,
        },
        PlatePoint { x_m: 0.8, y_m: 0.1 },
        w,
    )
    .unwrap();
    let b = exact::plate_mobility(
        &p,
        30,
        Basis::Full,
        PlatePoint {
            x_m: 0.3 + l,
            y_m: 0.05,
        },
        PlatePoint {
            x_m: 0.8 + 3.0 * l,
            y_m: 0.1,
        },
        w,
    )
    .unwrap();
    assert!(rel(a, b) < 1e-9);
}

#[test]
fn plate_exact_edge_cases_match_brute_force() {
    let omegas: Vec<f64> = [40.0, 333.0, 1234.0].iter().map(|&f| omega(f)).collect();
    let r = PlateParams::reference();
    // Isotropic B_xy = √(B_x B_y): the roots nearly coincide at large n.
    let mut iso = r;
    iso.bxy_nm = (r.bx_nm * r.by_nm).sqrt();
    iso.eta_bx = 0.08;
    iso.eta_by = 0.08;
    iso.eta_bxy = 0.08;
    // Loss factors of 1e-6 and of 1.
    let mut light = r;
    let mut heavy = r;
    for (pp, eta) in [(&mut light, 1e-6), (&mut heavy, 1.0)] {
        pp.eta_tx = eta;
        pp.eta_ty = eta;
        pp.eta_bx = eta;
        pp.eta_by = eta;
        pp.eta_bxy = eta;
        pp.eta_s = eta;
    }
    let drive = PlatePoint {
        x_m: 0.0,
        y_m: 0.07,
    };
    let resp = PlatePoint {
        x_m: 0.5,
        y_m: 0.07,
    };
    for (name, p, n_max) in [
        ("isotropic", iso, 400),
        ("eta 1e-6", light, 10),
        ("eta 1", heavy, 10),
    ] {
        let m = if name == "isotropic" { 20_000 } else { 100_000 };
        let brute = plate_brute(&p, m, n_max, Basis::Full, drive, resp, &omegas);
        let ex = plate_exact(&p, n_max, Basis::Full, drive, resp, &omegas);
        let err = max_err_over_peak(&ex, &brute);
        assert!(err < 1e-9, "{name}: {err:e}");
    }
    // B_x = 0: P_n is linear, the terms fall like 1/m² only; compare with a
    // brute-force sum plus its tail `2 Σ_{m>M} t/(b k_m²)` in closed form.
    let mut nobx = r;
    nobx.bx_nm = 0.0;
    let pt = PlatePoint {
        x_m: 0.0,
        y_m: 0.07,
    };
    let (m_max, n_max) = (100_000usize, 4);
    let brute = plate_brute(&nobx, m_max, n_max, Basis::Full, pt, pt, &omegas);
    for (k, &w) in omegas.iter().enumerate() {
        let mut tail = C::new(0.0, 0.0);
        for n in 1..=n_max {
            let kn = nobx.k_n(n);
            let b = C::new(nobx.tx_n_m, nobx.tx_n_m * nobx.eta_tx)
                + C::new(nobx.bxy_nm, nobx.bxy_nm * nobx.eta_bxy) * (2.0 * kn * kn);
            let t = (kn * pt.y_m).sin().powi(2);
            // Σ_{m>M} 1/m² = 1/M − 1/(2M²) + …
            let mm = m_max as f64;
            let s = 1.0 / mm - 0.5 / (mm * mm);
            tail += t * 2.0 * (nobx.lx_m / (2.0 * PI)).powi(2) * s / b;
        }
        let tail = C::new(0.0, 2.0 * w / (nobx.lx_m * nobx.ly_m)) * tail;
        let ex = exact::plate_mobility(&nobx, n_max, Basis::Full, pt, pt, w).unwrap();
        assert!(
            rel(ex, brute[k] + tail) < 1e-9,
            "B_x = 0 at bin {k}: {ex} vs {}",
            brute[k] + tail
        );
    }
}

#[test]
fn undamped_resonance_on_a_bin_is_an_error_not_a_nan() {
    let mut p = PlateParams::reference();
    p.eta_tx = 0.0;
    p.eta_ty = 0.0;
    p.eta_bx = 0.0;
    p.eta_by = 0.0;
    p.eta_bxy = 0.0;
    p.eta_s = 0.0;
    let w = p.eigenvalue(7, 1).re.sqrt();
    let pt = centre(&p);
    let e = exact::plate_mobility(&p, 3, Basis::Full, pt, pt, w).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.contains("undamped resonance") && msg.contains("m (transverse order n = 1) = 7"),
        "{msg}"
    );
    // Off the resonance, undamped, the sum is finite and equals brute force.
    let w2 = w * 1.01;
    let ex = exact::plate_mobility(&p, 3, Basis::Full, pt, pt, w2).unwrap();
    let brute = plate_brute(&p, 100_000, 3, Basis::Full, pt, pt, &[w2])[0];
    assert!(rel(ex, brute) < 1e-9);
    // A ring without foundation has rigid-body modes: its static flexibility
    // is reported, not NaN.
    let mut r = RingParams::reference();
    r.kr_n_m3 = 0.0;
    r.ktheta_n_m3 = 0.0;
    let pts = RingPoints {
        drive_rad: 0.0,
        resp_rad: 0.0,
    };
    let e = exact::ring_static(&r, PressureForm::Prestress, pts).unwrap_err();
    assert!(e.to_string().contains("undamped resonance"), "{e}");
}

#[test]
fn static_flexibility_is_the_limit_of_the_mobility() {
    let p = PlateParams::reference();
    let pt = centre(&p);
    let w = 1e-3;
    let y = exact::plate_mobility(&p, 40, Basis::Full, pt, pt, w).unwrap();
    let s = exact::plate_static(&p, 40, Basis::Full, pt, pt).unwrap();
    assert!(rel(y / C::new(0.0, w), s) < 1e-9);
    // And against the truncation's Σ R/Λ with a very large m.
    let set = plate::modal_set(
        &p,
        Truncation {
            m_max: 100_000,
            n_max: 40,
        },
        Basis::Full,
        pt,
        pt,
    );
    let st: C = (0..set.len()).map(|r| set.residue(r) / set.pole(r)).sum();
    assert!(rel(s, st) < 1e-9, "{s} vs {st}");
    let r = RingParams::reference();
    let pts = RingPoints {
        drive_rad: 1.5 * PI,
        resp_rad: 1.0,
    };
    let rs = exact::ring_static(&r, PressureForm::Follower, pts).unwrap();
    let set = ring::modal_set(&r, PressureForm::Follower, 100_000, pts);
    let st: C = (0..set.len()).map(|k| set.residue(k) / set.pole(k)).sum();
    assert!(rel(rs, st) < 1e-9, "{rs} vs {st}");
}

#[test]
fn sweep_with_inf_writes_exact_csvs_that_match_brute_force() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = tiresweep(&[
        "sweep",
        "--m-max",
        "inf",
        "--n-max",
        "9",
        "--ring-n-max",
        "inf",
        "--bins",
        "41",
        "--backend",
        "cpu",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let plate_csv = std::fs::read_to_string(out.join("plate.csv")).unwrap();
    assert!(plate_csv.contains("exact in m"), "{plate_csv:.600}");
    let ring_csv = std::fs::read_to_string(out.join("ring.csv")).unwrap();
    assert!(ring_csv.contains("exact in n"));
    let p = PlateParams::reference();
    let pt = centre(&p);
    let rows = tiresweep::io::csv::parse_sweep(&plate_csv).unwrap();
    let omegas: Vec<f64> = rows.iter().map(|r| omega(r.0)).collect();
    let brute = plate_brute(&p, 100_000, 9, Basis::Full, pt, pt, &omegas);
    for ((_, y), b) in rows.iter().zip(&brute).skip(1) {
        assert!(rel(*y, *b) < 1e-9, "{y} vs {b}");
    }
    let r = RingParams::reference();
    let pts = RingPoints {
        drive_rad: 1.5 * PI,
        resp_rad: 1.5 * PI,
    };
    let rows = tiresweep::io::csv::parse_sweep(&ring_csv).unwrap();
    let brute = cpu::evaluate(
        &ring::modal_set(&r, PressureForm::Prestress, 100_000, pts),
        &omegas,
        &|_| {},
    );
    for ((_, y), b) in rows.iter().zip(&brute).skip(1) {
        assert!(rel(*y, *b) < 1e-9, "{y} vs {b}");
    }
    // The exact sums run on the CPU: an explicit GPU is refused, not ignored.
    let o = tiresweep(&[
        "sweep",
        "--m-max",
        "inf",
        "--backend",
        "gpu",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("CPU in f64 only"));
    let o = tiresweep(&[
        "sweep",
        "--m-max",
        "many",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("nor `inf`"));
}

#[test]
fn exact_line_and_surface_maps_equal_the_fft_maps_of_a_large_truncation() {
    use tiresweep::map::{self, LineModel, LineSynth};
    use tiresweep::sweep::cpu::CpuBackend;
    let p = PlateParams::reference();
    let drive = PlatePoint {
        x_m: 0.13,
        y_m: 0.061,
    };
    let synth = LineSynth::new(64).unwrap();
    let omegas: Vec<f64> = [0.5, 210.0, 905.0, 1800.0]
        .iter()
        .map(|&f| omega(f))
        .collect();
    let (m_big, n_max) = (20_000, 10);
    let trunc = Truncation {
        m_max: m_big,
        n_max,
    };
    let mut cpu = CpuBackend;
    for basis in [Basis::Full, Basis::Cos] {
        for y in [0.0475, 0.095] {
            let series = LineModel::Series(map::plate_series(&p, trunc, basis, drive, y));
            let exact = LineModel::ExactPlate {
                params: p,
                n_max,
                basis,
                drive,
                y_m: y,
            };
            let a = series.lines(&mut cpu, &synth, &omegas).unwrap();
            let b = exact.lines(&mut cpu, &synth, &omegas).unwrap();
            let peak = a.iter().flatten().map(|v| v.norm()).fold(0.0, f64::max);
            let worst = a
                .iter()
                .flatten()
                .zip(b.iter().flatten())
                .map(|(u, v)| (u - v).norm())
                .fold(0.0, f64::max);
            assert!(
                worst < 1e-9 * peak,
                "{basis:?} y {y}: {worst:e} of {peak:e}"
            );
        }
    }
    // The ring over θ.
    let r = RingParams::reference();
    for form in [PressureForm::Prestress, PressureForm::Follower] {
        let series = LineModel::Series(map::ring_series(&r, form, 100_000, 1.5 * PI));
        let exact = LineModel::ExactRing {
            params: r,
            form,
            drive_rad: 1.5 * PI,
        };
        let a = series.lines(&mut cpu, &synth, &omegas).unwrap();
        let b = exact.lines(&mut cpu, &synth, &omegas).unwrap();
        let peak = a.iter().flatten().map(|v| v.norm()).fold(0.0, f64::max);
        let worst = a
            .iter()
            .flatten()
            .zip(b.iter().flatten())
            .map(|(u, v)| (u - v).norm())
            .fold(0.0, f64::max);
        assert!(worst < 1e-9 * peak, "ring {form:?}: {worst:e} of {peak:e}");
    }
    // The surface over the tread.
    let ys: Vec<f64> = (0..7).map(|l| p.ly_m * l as f64 / 6.0).collect();
    let xs = synth.positions(p.lx_m);
    for &w in &omegas {
        let a = map::surface(&p, trunc, Basis::Full, drive, &synth, &ys, w);
        let b = map::surface_exact(&p, n_max, Basis::Full, drive, &xs, &ys, w).unwrap();
        let peak = a.iter().map(|v| v.norm()).fold(0.0, f64::max);
        let worst = a
            .iter()
            .zip(&b)
            .map(|(u, v)| (u - v).norm())
            .fold(0.0, f64::max);
        assert!(worst < 1e-9 * peak, "surface: {worst:e} of {peak:e}");
    }
}

#[test]
fn truncation_study_measures_against_the_exact_answer() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = tiresweep(&[
        "truncation",
        "--m",
        "10,40,160",
        "--n",
        "1,5,20",
        "--bins",
        "64",
        "--backend",
        "cpu",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(out.join("truncation.csv")).unwrap();
    assert!(text.contains("# reference: exact in m"), "{text:.900}");
    let est: f64 = text
        .lines()
        .find(|l| l.starts_with("# reference_error:"))
        .and_then(|l| l.split("reference ").nth(1))
        .and_then(|s| s.split(' ').next())
        .and_then(|s| s.parse().ok())
        .expect("reference error line");
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("m_max"))
        .map(|l| {
            l.split(',')
                .map(|v| v.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), 9);
    let smallest = rows.iter().map(|r| r[4]).fold(f64::INFINITY, f64::min);
    // The largest truncation has an error of its own now (it was the
    // reference before), and the reference is 100 times better than it.
    assert!(
        smallest > 0.0 && est <= 0.01 * smallest,
        "est {est} smallest {smallest}"
    );
    // Independently: the (160, 20) error against an exact sum computed here.
    let p = PlateParams::reference();
    let pt = centre(&p);
    let freqs: Vec<f64> = (0..64).map(|i| 2000.0 * i as f64 / 63.0).collect();
    let omegas: Vec<f64> = freqs.iter().map(|&f| omega(f)).collect();
    let t = plate_brute(&p, 160, 20, Basis::Full, pt, pt, &omegas);
    let e = plate_exact(&p, 4000, Basis::Full, pt, pt, &omegas);
    let want = tiresweep::truncation::db_error(&freqs, &t, &e).rms_db;
    let got = rows.iter().find(|r| r[0] == 160.0 && r[1] == 20.0).unwrap()[4];
    assert!((got - want).abs() < 0.01 * want, "{got} vs {want}");
}
