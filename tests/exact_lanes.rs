//! The closed forms' vector paths against their scalar forms: random
//! parameters, loss factors from 1e-6 to 1, frequencies on and between
//! resonances, drive and transfer points, both bases and both models. The
//! two agree to 1e-13 of the bin's condition scale `ω Σ_n |term_n|` (the
//! scalar forms are themselves checked against brute force in
//! tests/exact.rs).

use crate::common::omega;
use crate::common::tiresweep;
use num_complex::Complex64;
use proptest::prelude::*;
use std::f64::consts::PI;
use tiresweep::model::exact;
use tiresweep::model::plate::{self, Basis, PlateParams, PlatePoint, Truncation};
use tiresweep::model::ring::{self, PressureForm, RingParams, RingPoints};

type C = Complex64;

const TOL: f64 = 1e-13;

fn plate_with(f: &[f64], eta: f64) -> PlateParams {
    let r = PlateParams::reference();
    PlateParams {
        lx_m: r.lx_m * f[0],
        ly_m: r.ly_m * f[1],
        rho_h_kg_m2: r.rho_h_kg_m2 * f[2],
        tx_n_m: r.tx_n_m * f[3],
        ty_n_m: r.ty_n_m * f[4],
        bx_nm: r.bx_nm * f[5],
        by_nm: r.by_nm * f[6],
        bxy_nm: r.bxy_nm * f[7],
        s_n_m3: r.s_n_m3 * f[8],
        eta_tx: eta * f[9],
        eta_ty: eta,
        eta_bx: eta * f[10],
        eta_by: eta,
        eta_bxy: eta * f[11],
        eta_s: eta,
    }
}

fn ring_with(f: &[f64], eta: f64) -> RingParams {
    let r = RingParams::reference();
    RingParams {
        a_m: r.a_m * f[0],
        b_m: r.b_m * f[1],
        rho_h_kg_m2: r.rho_h_kg_m2 * f[2],
        d_nm: r.d_nm * f[3],
        k_n_m: r.k_n_m * f[4],
        p0_pa: r.p0_pa * f[5],
        kr_n_m3: r.kr_n_m3 * f[6],
        ktheta_n_m3: r.ktheta_n_m3 * f[7],
        eta_d: eta * f[8],
        eta_k: eta,
        eta_p0: eta * f[9],
        eta_kr: eta,
        eta_ktheta: eta * f[10],
    }
}

/// Bins between resonances (random) and on them (`√Re Λ` of random modes).
fn bins(between: &[f64], on: &[C]) -> Vec<f64> {
    let mut w: Vec<f64> = between.iter().map(|&f| omega(f)).collect();
    w.extend(on.iter().map(|l| l.re.max(0.0).sqrt()));
    w
}

/// Both results equal, or both errors; the worst difference over the
/// condition scale.
fn compare(vector: &[Result<C, String>], scalar: &[Result<C, String>], scale: &[f64]) -> f64 {
    let mut worst: f64 = 0.0;
    for ((v, s), &c) in vector.iter().zip(scalar).zip(scale) {
        match (v, s) {
            (Ok(v), Ok(s)) => worst = worst.max((v - s).norm() / c),
            (Err(_), Err(_)) => {}
            _ => return f64::INFINITY,
        }
    }
    worst
}

fn spread<T: Clone>(r: Result<Vec<T>, String>, n: usize) -> Vec<Result<T, String>> {
    match r {
        Ok(v) => v.into_iter().map(Ok).collect(),
        Err(e) => vec![Err(e); n],
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, .. ProptestConfig::default() })]

    /// The plate's sweep path (lanes over bins) and its line path (lanes
    /// over points) against the scalar form.
    #[test]
    fn plate_vector_path_equals_the_scalar_form(
        f in prop::collection::vec(0.33f64..3.0, 12),
        log_eta in -6.0f64..0.0,
        cos in any::<bool>(),
        at_drive in any::<bool>(),
        pts in prop::collection::vec(0.0f64..1.0, 4),
        between in prop::collection::vec(1.0f64..3000.0, 40),
        modes in prop::collection::vec((0usize..60, 1usize..8), 8),
    ) {
        let p = plate_with(&f, 10f64.powf(log_eta));
        let basis = if cos { Basis::Cos } else { Basis::Full };
        let drive = PlatePoint { x_m: pts[0] * p.lx_m, y_m: pts[1] * p.ly_m };
        let resp = if at_drive {
            drive
        } else {
            PlatePoint { x_m: pts[2] * p.lx_m, y_m: pts[3] * p.ly_m }
        };
        let on: Vec<C> = modes.iter().map(|&(m, n)| p.eigenvalue(m, n)).collect();
        let ws = bins(&between, &on);
        let n_max = 40;
        let vector = spread(
            exact::plate_mobilities_orders(&p, 1..=n_max, basis, drive, resp, &ws).map_err(|e| e.to_string()),
            ws.len(),
        );
        let scalar: Vec<Result<C, String>> = ws
            .iter()
            .map(|&w| exact::plate_mobility(&p, n_max, basis, drive, resp, w).map_err(|e| e.to_string()))
            .collect();
        // The condition scale ω Σ_n |term_n|, each image of the cosine basis
        // (the mean of the full basis' series at x − x0 and x + x0) a term
        // of its own: on a light resonance the two can cancel.
        let images: Vec<(PlatePoint, f64)> = match basis {
            Basis::Full => vec![(drive, 1.0)],
            Basis::Cos => vec![(drive, 0.5), (PlatePoint { x_m: -drive.x_m, ..drive }, 0.5)],
        };
        let scale: Vec<f64> = ws
            .iter()
            .map(|&w| {
                (1..=n_max)
                    .map(|n| {
                        images
                            .iter()
                            .map(|&(d, h)| {
                                exact::plate_mobility_orders(&p, n..=n, Basis::Full, d, resp, w)
                                    .map(|v| h * v.norm())
                                    .unwrap_or(0.0)
                            })
                            .sum::<f64>()
                    })
                    .sum::<f64>()
                    .max(f64::MIN_POSITIVE)
            })
            .collect();
        let worst = compare(&vector, &scalar, &scale);
        prop_assert!(worst <= TOL, "sweep path: {worst:e} of the condition scale");

        // The line path: points along the circumference at resp.y.
        let xs: Vec<f64> = (0..37).map(|j| (j as f64 / 36.0) * p.lx_m).chain([drive.x_m]).collect();
        let w = ws[ws.len() / 2];
        let line = spread(
            exact::plate_line(&p, n_max, basis, drive, resp.y_m, &xs, w).map_err(|e| e.to_string()),
            xs.len(),
        );
        let at = |x: f64| PlatePoint { x_m: x, y_m: resp.y_m };
        let single: Vec<Result<C, String>> = xs
            .iter()
            .map(|&x| exact::plate_mobility(&p, n_max, basis, drive, at(x), w).map_err(|e| e.to_string()))
            .collect();
        // Along a line the points pass the nodes of each order's standing
        // waves, where S_n(x − x0) (and the cosine basis' two images) cancel
        // within the m-sum: the scale there is the modal sum of
        // |R / (Λ − ω²)| over m ≤ 1000 as well as over n.
        let scale: Vec<f64> = xs
            .iter()
            .map(|&x| {
                let set = plate::modal_set(&p, Truncation { m_max: 1000, n_max }, basis, drive, at(x));
                let s: f64 = (0..set.len())
                    .map(|r| (set.residue(r) / (set.pole(r) - w * w)).norm())
                    .sum();
                (w * s).max(f64::MIN_POSITIVE)
            })
            .collect();
        let worst = compare(&line, &single, &scale);
        prop_assert!(worst <= TOL, "line path: {worst:e} of the condition scale");
    }

    /// The ring's sweep path (lanes over bins, roots per bin) and its line
    /// path against the scalar form; the condition scale is the modal sum of
    /// `|R / (Λ − ω²)|` over n ≤ 4000.
    #[test]
    fn ring_vector_path_equals_the_scalar_form(
        f in prop::collection::vec(0.5f64..2.0, 11),
        log_eta in -6.0f64..0.0,
        follower in any::<bool>(),
        angles in prop::collection::vec(0.0f64..(2.0 * PI), 2),
        at_drive in any::<bool>(),
        between in prop::collection::vec(1.0f64..3000.0, 40),
        orders in prop::collection::vec(0usize..40, 6),
    ) {
        let p = ring_with(&f, 10f64.powf(log_eta));
        let form = if follower { PressureForm::Follower } else { PressureForm::Prestress };
        let pts = RingPoints {
            drive_rad: angles[0],
            resp_rad: if at_drive { angles[0] } else { angles[1] },
        };
        let on: Vec<C> = orders.iter().map(|&n| ring::radial_mode(&p, form, n).eigenvalue).collect();
        let ws = bins(&between, &on);
        let vector = spread(
            exact::ring_mobilities(&p, form, pts, &ws).map_err(|e| e.to_string()),
            ws.len(),
        );
        let scalar: Vec<Result<C, String>> = ws
            .iter()
            .map(|&w| exact::ring_mobility(&p, form, pts, w).map_err(|e| e.to_string()))
            .collect();
        let set = ring::modal_set(&p, form, 4000, pts);
        let scale_at = |w: f64| -> f64 {
            let s: f64 = (0..set.len())
                .map(|r| (set.residue(r) / (set.pole(r) - w * w)).norm())
                .sum();
            (w * s).max(f64::MIN_POSITIVE)
        };
        let scale: Vec<f64> = ws.iter().map(|&w| scale_at(w)).collect();
        let worst = compare(&vector, &scalar, &scale);
        prop_assert!(worst <= TOL, "sweep path: {worst:e} of the condition scale");

        let thetas: Vec<f64> = (0..41).map(|j| j as f64 * 2.0 * PI / 40.0).chain([pts.drive_rad]).collect();
        let w = ws[ws.len() / 2];
        let line = spread(
            exact::ring_line(&p, form, pts.drive_rad, &thetas, w).map_err(|e| e.to_string()),
            thetas.len(),
        );
        let single: Vec<Result<C, String>> = thetas
            .iter()
            .map(|&t| {
                let at = RingPoints { drive_rad: pts.drive_rad, resp_rad: t };
                exact::ring_mobility(&p, form, at, w).map_err(|e| e.to_string())
            })
            .collect();
        let worst = compare(&line, &single, &vec![scale_at(w); thetas.len()]);
        prop_assert!(worst <= TOL, "line path: {worst:e} of the condition scale");
    }
}

/// The reference tire's sweep (512 bins to 3 kHz, N = 200, belt centre):
/// the vector path against the scalar form, relative to |Y| itself (that
/// its lanes are not quietly handed to the scalar form is a unit test of
/// `model::exact::blocks`).
#[test]
fn the_reference_sweep_agrees_with_the_scalar_form() {
    let p = PlateParams::reference();
    let drive = PlatePoint {
        x_m: 0.0,
        y_m: p.ly_m / 2.0,
    };
    let ws: Vec<f64> = (1..=512)
        .map(|k| omega(k as f64 * 3000.0 / 512.0))
        .collect();
    let (v, s) = (
        exact::plate_mobilities_orders(&p, 1..=200, Basis::Full, drive, drive, &ws).unwrap(),
        ws.iter()
            .map(|&w| exact::plate_mobility(&p, 200, Basis::Full, drive, drive, w).unwrap())
            .collect::<Vec<_>>(),
    );
    let worst = v
        .iter()
        .zip(&s)
        .map(|(a, b)| (a - b).norm() / b.norm())
        .fold(0.0, f64::max);
    println!(
        "reference sweep, 512 bins, N = 200: vector against scalar {worst:.2e} relative; isa {}",
        tiresweep::lanes::isa().name()
    );
    assert!(worst < 1e-13, "{worst:e}");
}

/// `--n-max inf`: the converged transverse series against transverse
/// orders 1..10⁵ (the closed form in m, itself checked against brute force
/// with 10⁵ orders in tests/exact.rs), 256 bins to 3 kHz: within 1e-6 of
/// |Y| at the drive point (belt centre) and of the condition scale at a
/// transfer point (y = l_y/4, x = l_x/8), with fewer orders than the plain
/// N = 400 sum, which misses by more.
#[test]
fn converged_transverse_series_meets_its_tolerance() {
    let p = PlateParams::reference();
    let ws: Vec<f64> = (0..256)
        .map(|k| omega(1.0 + k as f64 * 3000.0 / 256.0))
        .collect();
    let centre = PlatePoint {
        x_m: 0.0,
        y_m: p.ly_m / 2.0,
    };
    let off = PlatePoint {
        x_m: p.lx_m / 8.0,
        y_m: p.ly_m / 4.0,
    };
    for (name, drive, resp, cos) in [
        ("drive point", centre, centre, false),
        ("transfer point", centre, off, false),
        ("drive point, cosine basis", off, off, true),
    ] {
        let basis = if cos { Basis::Cos } else { Basis::Full };
        let tails = exact::TailSums::new(&p, drive, resp);
        let t = std::time::Instant::now();
        let (y, report) =
            exact::plate_converged(&p, basis, drive, resp, &ws, 1e-6, &tails).unwrap();
        let secs = t.elapsed().as_secs_f64();
        let t = std::time::Instant::now();
        let y400 = exact::plate_mobilities_orders(&p, 1..=400, basis, drive, resp, &ws).unwrap();
        let secs400 = t.elapsed().as_secs_f64();
        let reference = tiresweep::lanes::map_blocks(&ws, &|_| {}, |b| {
            exact::plate_mobilities_orders(&p, 1..=100_000, basis, drive, resp, b)
        })
        .unwrap();
        let scale: Vec<f64> = if resp == drive {
            reference.iter().map(|v| v.norm()).collect()
        } else {
            let mut s = vec![0.0; ws.len()];
            for n in 1..=2000 {
                let term =
                    exact::plate_mobilities_orders(&p, n..=n, basis, drive, resp, &ws).unwrap();
                s.iter_mut().zip(term).for_each(|(a, b)| *a += b.norm());
            }
            s
        };
        let err = |v: &[C]| {
            v.iter()
                .zip(&reference)
                .zip(&scale)
                .map(|((a, b), s)| (a - b).norm() / s)
                .fold(0.0, f64::max)
        };
        let (e, e400) = (err(&y), err(&y400));
        println!(
            "{name}: {} orders, estimated {:.1e}, error {e:.1e} ({secs:.4} s); N = 400: error {e400:.1e} ({secs400:.4} s)",
            report.orders, report.est_rel
        );
        assert!(report.met(), "{name}: {report:?}");
        assert!(e <= 1e-6, "{name}: error {e:e}");
        // The estimate is an upper bound here, by a margin.
        assert!(
            e <= report.est_rel.max(1e-12) * 10.0,
            "{name}: error {e:e} above its estimate"
        );
        assert!(report.orders <= 128, "{name}: {} orders", report.orders);
        if resp == drive {
            assert!(
                e400 > 10.0 * e,
                "{name}: N = 400 should miss by more ({e400:e})"
            );
        }
    }
}

/// `sweep --m-max inf --n-max inf`: the CSV equals transverse orders
/// 1..20000 (whose own tail is below 1e-8 of |Y| at the belt centre) within
/// 1e-6 of |Y|, and its metadata says how many orders and what error;
/// combinations that cannot converge are refused by name, with no output.
#[test]
fn sweep_with_n_max_inf_converges_and_says_so() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = tiresweep(&[
        "sweep",
        "--model",
        "plate",
        "--m-max",
        "inf",
        "--n-max",
        "inf",
        "--bins",
        "97",
        "--fmin",
        "10",
        "--fmax",
        "3000",
        "--backend",
        "cpu",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(out.join("plate.csv")).unwrap();
    let meta = csv
        .lines()
        .find(|l| l.starts_with("# transverse_series:"))
        .expect("transverse_series metadata");
    assert!(
        meta.contains("orders n = 1..") && meta.contains("tolerance 1e-6"),
        "{meta}"
    );
    let p = PlateParams::reference();
    let centre = PlatePoint {
        x_m: 0.0,
        y_m: p.ly_m / 2.0,
    };
    let rows = tiresweep::io::csv::parse_sweep(&csv).unwrap();
    let ws: Vec<f64> = rows.iter().map(|r| omega(r.0)).collect();
    let many =
        exact::plate_mobilities_orders(&p, 1..=20_000, Basis::Full, centre, centre, &ws).unwrap();
    let worst = rows
        .iter()
        .zip(&many)
        .map(|((_, y), m)| (y - m).norm() / m.norm())
        .fold(0.0, f64::max);
    println!("{meta}; against 20000 orders: {worst:.1e} of |Y|");
    assert!(worst < 1e-6, "{worst:e}");

    for (args, says) in [
        (
            vec![
                "sweep", "--model", "plate", "--m-max", "100", "--n-max", "inf",
            ],
            "needs truncation.plate_m_max",
        ),
        (
            vec![
                "map", "line", "--model", "plate", "--m-max", "inf", "--n-max", "inf",
            ],
            "`--n-max` = inf: a map",
        ),
        (
            vec!["map", "surface", "--m-max", "inf", "--n-max", "inf"],
            "`--n-max` = inf: a surface map",
        ),
        (
            vec![
                "sweep", "--model", "plate", "--m-max", "inf", "--n-max", "inf", "--n-tol", "0",
            ],
            "plate_n_tol",
        ),
    ] {
        let bad = dir.path().join("bad");
        let mut a = args.clone();
        a.extend(["--quiet", "--out", bad.to_str().unwrap()]);
        let o = tiresweep(&a);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains(says), "{args:?}: {err}");
        assert!(!bad.exists(), "{args:?} left output");
    }
}
