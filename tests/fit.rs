//! Model updating: recovery of known parameters from noisy synthetic
//! modal tables and FRFs, the reported covariance against the spread of
//! repeated seeded fits, identifiability flags, the multi-start, both
//! pressure forms and bases, and bad targets (library and command line).

use crate::common::rng;
use crate::common::tiresweep;
use num_complex::Complex64 as C;
use rand::rngs::StdRng;
use rand::Rng;
use std::f64::consts::PI;
use tiresweep::fit::{self, FitResult, FitSpec, FrfTarget, ModalTarget, Noise, Scale};
use tiresweep::io::measured::MeasuredMode;
use tiresweep::model::plate::{Basis, PlateParams, PlatePoint};
use tiresweep::model::ring::{self, PressureForm, RingParams, RingPoints};
use tiresweep::model::{exact, freq_and_loss};
use tiresweep::problem::{Model, Order, PlateProblem, RingProblem};

/// A standard normal draw (Box–Muller).
pub(crate) fn normal(rng: &mut StdRng) -> f64 {
    let u1: f64 = rng.gen_range(f64::MIN_POSITIVE..1.0);
    let u2: f64 = rng.gen();
    (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
}

fn ring_model(params: RingParams, form: PressureForm) -> Model {
    Model::Ring(RingProblem {
        rotation: tiresweep::model::rolling::Rotation::REST,
        params,
        form,
        n_max: Order::Exact,
        points: RingPoints {
            drive_rad: 1.5 * PI,
            resp_rad: 1.5 * PI,
        },
    })
}

fn plate_model(params: PlateParams, basis: Basis, drive: PlatePoint, resp: PlatePoint) -> Model {
    Model::Plate(PlateProblem {
        rotation: tiresweep::model::rolling::Rotation::REST,
        params,
        m_max: Order::Exact,
        n_max: 40,
        n_tol: None,
        basis,
        drive,
        resp,
    })
}

fn centre(p: &PlateParams) -> PlatePoint {
    PlatePoint {
        x_m: 0.0,
        y_m: 0.5 * p.ly_m,
    }
}

pub(crate) fn row(circ: usize, trans: usize, f: f64, eta: f64, line: usize) -> MeasuredMode {
    MeasuredMode {
        circ_order: circ,
        trans_order: trans,
        freq_hz: f,
        loss_factor: eta,
        doublet: None,
        line,
    }
}

/// The ring's flexural modes n = 1..=7 from the 2×2 eigenproblem, with
/// relative frequency noise `sf` and absolute loss-factor noise `se`.
pub(crate) fn ring_table(
    p: &RingParams,
    form: PressureForm,
    sf: f64,
    se: f64,
    rng: &mut StdRng,
) -> ModalTarget {
    let modes = (1..=7)
        .map(|n| {
            let [flex, _] = ring::eigenpairs(p, form, n);
            let (f, eta) = freq_and_loss(flex.eigenvalue);
            row(
                n,
                1,
                f * (1.0 + sf * normal(rng)),
                eta + se * normal(rng),
                n + 1,
            )
        })
        .collect();
    ModalTarget {
        modes,
        source: "synthetic ring table".into(),
    }
}

/// The plate's modes (m, n) for m in `ms`, n in `ns`, from `Λ_mn = S_mn/ρh`.
pub(crate) fn plate_table(
    p: &PlateParams,
    ms: std::ops::RangeInclusive<usize>,
    ns: &[usize],
    sf: f64,
    se: f64,
    rng: &mut StdRng,
) -> ModalTarget {
    let mut modes = Vec::new();
    for &n in ns {
        for m in ms.clone() {
            let (f, eta) = freq_and_loss(p.eigenvalue(m, n));
            modes.push(row(
                m,
                n,
                f * (1.0 + sf * normal(rng)),
                eta + se * normal(rng),
                modes.len() + 2,
            ));
        }
    }
    ModalTarget {
        modes,
        source: "synthetic plate table".into(),
    }
}

/// Log-spaced frequencies.
fn log_freqs(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
        .collect()
}

/// A noisy FRF: `Y exp(σ (ξ1 + i ξ2))`.
fn noisy(freqs: Vec<f64>, y: Vec<C>, sigma: f64, rng: &mut StdRng, what: &str) -> FrfTarget {
    let mobility = y
        .iter()
        .map(|v| v * C::new(sigma * normal(rng), sigma * normal(rng)).exp())
        .collect();
    FrfTarget {
        freqs_hz: freqs,
        mobility,
        keep: None,
        band_hz: None,
        source: what.into(),
    }
}

/// The ring's point mobility from the direct 2×2 inverses, n ≤ 3000.
pub(crate) fn ring_frf(p: &RingParams, form: PressureForm, freqs: &[f64]) -> Vec<C> {
    let pts = RingPoints {
        drive_rad: 1.5 * PI,
        resp_rad: 1.5 * PI,
    };
    freqs
        .iter()
        .map(|f| ring::mobility_direct(p, form, 3000, pts, 2.0 * PI * f))
        .collect()
}

/// The plate's mobility, exact in m, with 400 transverse orders (far more
/// than the fit's choice).
fn plate_frf(
    p: &PlateParams,
    basis: Basis,
    drive: PlatePoint,
    resp: PlatePoint,
    freqs: &[f64],
) -> Vec<C> {
    freqs
        .iter()
        .map(|f| exact::plate_mobility(p, 400, basis, drive, resp, 2.0 * PI * f).unwrap())
        .collect()
}

/// Every start value 30 % away from the truth (stiffnesses and masses
/// times 1.3, loss factors times 0.7).
fn start_away(truth: &Model, keys: &[&str]) -> Model {
    let mut m = *truth;
    for &k in keys {
        let info = fit::space::info(truth, k).unwrap();
        let v = fit::space::get(truth, k);
        let s = match info.scale() {
            Scale::Log => 1.3 * v,
            Scale::Linear => 0.7 * v,
        };
        fit::space::set(&mut m, k, s);
    }
    m
}

pub(crate) fn quiet(_: &fit::Event) {}

/// Distance of each identified parameter from the truth in standard errors
/// (fit scale); the largest.
fn worst_z(r: &FitResult, truth: &Model, show: &str) -> f64 {
    let mut worst = 0.0f64;
    for p in &r.params {
        let t = fit::space::get(truth, p.info.key);
        let z = match p.info.scale() {
            Scale::Log => (p.value / t).ln() / p.se_q,
            Scale::Linear => (p.value - t) / p.se_q,
        };
        eprintln!(
            "{show}: {:<12} true {:>11.5e} fit {:>11.5e} se_q {:>9.3e} z {:>6.2} {}",
            p.info.key,
            t,
            p.value,
            p.se_q,
            z,
            if p.identified() { "" } else { "(flagged)" }
        );
        if p.identified() {
            worst = worst.max(z.abs());
        }
    }
    worst
}

#[test]
fn ring_modal_recovery_from_30_percent_away() {
    let mut truth_p = RingParams::reference();
    truth_p.eta_p0 = 0.02;
    let truth = ring_model(truth_p, PressureForm::Prestress);
    let mut g = rng(11);
    let noise = Noise {
        freq_rel: 0.005,
        loss_abs: 0.003,
        known: true,
        ..Noise::default()
    };
    let table = ring_table(
        &truth_p,
        PressureForm::Prestress,
        noise.freq_rel,
        noise.loss_abs,
        &mut g,
    );
    let keys = fit::default_free(&truth, false);
    let mut spec = FitSpec::new(start_away(&truth, &keys), Some(table), None);
    spec.noise = noise;
    let r = fit::fit(&spec, &quiet).unwrap();
    eprintln!("{}", fit::report::text(&spec, &r));
    let z = worst_z(&r, &truth, "ring modal");
    assert!(
        z < 3.0,
        "an identified parameter is {z:.2} standard errors off"
    );
    // The three stiffnesses are pinned to a few percent by seven
    // frequencies at 0.5 % noise; the rule's verdicts are tested against
    // closed forms in fit_profile.rs.
    for k in ["d_nm", "kr_n_m3", "ktheta_n_m3"] {
        let p = r.param(k).unwrap();
        assert!(p.identified(), "{k}: {}", p.reason);
    }
    assert!(r.seconds < 1.0, "ring modal fit took {} s", r.seconds);
}

/// The sample standard deviation of fit-scale estimates `est` over the
/// mean reported standard error `se`, printed with `key`.
pub(crate) fn spread_ratio(key: &str, est: &[f64], se: &[f64]) -> f64 {
    let n = est.len() as f64;
    let mean = est.iter().sum::<f64>() / n;
    let spread = (est.iter().map(|q| (q - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let reported = se.iter().sum::<f64>() / n;
    let ratio = spread / reported;
    eprintln!("spread/se {key:<12} spread {spread:.4e} se {reported:.4e} ratio {ratio:.3}");
    ratio
}

/// Seeded draws of the spread test. With 20 draws the sample standard
/// deviation of each of the seven parameters scatters by about 16 %, and a
/// factor of 1.5 fails for some parameter in about three of ten disjoint
/// sets of 20 (measured); 200 draws (under a second) make the check a
/// check of the covariance, not of the seeds. The ratios of each set of 20
/// are printed.
const DRAWS: u64 = 200;

#[test]
fn covariance_matches_the_spread_of_seeded_fits() {
    // Truth well inside the box, so that no draw reaches a bound.
    let mut truth_p = RingParams::reference();
    truth_p.eta_p0 = 0.04;
    truth_p.eta_ktheta = 0.05;
    let truth = ring_model(truth_p, PressureForm::Prestress);
    let noise = Noise {
        freq_rel: 0.003,
        loss_abs: 0.002,
        known: true,
        ..Noise::default()
    };
    let keys = fit::default_free(&truth, false);
    let mut est: Vec<Vec<f64>> = vec![Vec::new(); keys.len()];
    let mut se: Vec<Vec<f64>> = vec![Vec::new(); keys.len()];
    for seed in 0..DRAWS {
        let mut g = rng(1000 + seed);
        let table = ring_table(
            &truth_p,
            PressureForm::Prestress,
            noise.freq_rel,
            noise.loss_abs,
            &mut g,
        );
        let mut spec = FitSpec::new(start_away(&truth, &keys), Some(table), None);
        spec.noise = noise;
        spec.starts = Some(4);
        let r = fit::fit(&spec, &quiet).unwrap();
        for (k, p) in r.params.iter().enumerate() {
            let q = match p.info.scale() {
                Scale::Log => p.value.ln(),
                Scale::Linear => p.value,
            };
            est[k].push(q);
            se[k].push(p.se_q);
        }
    }
    for chunk in 0..(DRAWS / 20) as usize {
        let r: Vec<String> = (0..keys.len())
            .map(|k| {
                let v = &est[k][20 * chunk..20 * chunk + 20];
                let m = v.iter().sum::<f64>() / 20.0;
                let sp = (v.iter().map(|q| (q - m).powi(2)).sum::<f64>() / 19.0).sqrt();
                let se_m = se[k][20 * chunk..20 * chunk + 20].iter().sum::<f64>() / 20.0;
                format!("{:.2}", sp / se_m)
            })
            .collect();
        eprintln!(
            "draws {}..{}: spread / se {}",
            20 * chunk,
            20 * chunk + 19,
            r.join(" ")
        );
    }
    for (k, key) in keys.iter().enumerate() {
        let ratio = spread_ratio(key, &est[k], &se[k]);
        assert!(
            (1.0 / 1.5..=1.5).contains(&ratio),
            "{key}: the spread of {DRAWS} fits is {ratio:.3} times the reported standard error"
        );
    }
}

#[test]
fn follower_form_modal_recovery() {
    let mut truth_p = RingParams::reference();
    truth_p.eta_p0 = 0.02;
    let truth = ring_model(truth_p, PressureForm::Follower);
    let mut g = rng(12);
    let noise = Noise {
        freq_rel: 0.005,
        loss_abs: 0.003,
        known: true,
        ..Noise::default()
    };
    let table = ring_table(
        &truth_p,
        PressureForm::Follower,
        noise.freq_rel,
        noise.loss_abs,
        &mut g,
    );
    let keys = fit::default_free(&truth, false);
    let mut spec = FitSpec::new(start_away(&truth, &keys), Some(table), None);
    spec.noise = noise;
    let r = fit::fit(&spec, &quiet).unwrap();
    let z = worst_z(&r, &truth, "ring follower");
    assert!(
        z < 3.0,
        "an identified parameter is {z:.2} standard errors off"
    );
}

#[test]
fn plate_modal_recovery_with_three_transverse_orders() {
    let truth_p = PlateParams::reference();
    let truth = plate_model(truth_p, Basis::Full, centre(&truth_p), centre(&truth_p));
    let mut g = rng(13);
    let noise = Noise {
        freq_rel: 0.003,
        loss_abs: 0.002,
        known: true,
        ..Noise::default()
    };
    let table = plate_table(
        &truth_p,
        0..=7,
        &[1, 2, 3],
        noise.freq_rel,
        noise.loss_abs,
        &mut g,
    );
    let keys = fit::default_free(&truth, false);
    let mut spec = FitSpec::new(start_away(&truth, &keys), Some(table), None);
    spec.noise = noise;
    let r = fit::fit(&spec, &quiet).unwrap();
    eprintln!("{}", fit::report::text(&spec, &r));
    let z = worst_z(&r, &truth, "plate modal");
    assert!(
        z < 3.0,
        "an identified parameter is {z:.2} standard errors off"
    );
    for k in ["s_n_m3", "ty_n_m", "by_nm", "tx_n_m", "bx_nm", "bxy_nm"] {
        assert!(
            r.param(k).unwrap().identified(),
            "{k} should be identified by three transverse orders"
        );
    }
}

#[test]
fn ring_frf_recovery() {
    let mut truth_p = RingParams::reference();
    truth_p.eta_p0 = 0.02;
    let truth = ring_model(truth_p, PressureForm::Prestress);
    let mut g = rng(14);
    let freqs = log_freqs(60.0, 400.0, 200);
    let y = ring_frf(&truth_p, PressureForm::Prestress, &freqs);
    let sigma = 0.02;
    let target = noisy(freqs, y, sigma, &mut g, "synthetic ring frf");
    let keys = fit::default_free(&truth, true);
    let mut spec = FitSpec::new(start_away(&truth, &keys), None, Some(target));
    spec.noise = Noise {
        frf_log: sigma,
        known: true,
        ..Noise::default()
    };
    let r = fit::fit(&spec, &quiet).unwrap();
    eprintln!("{}", fit::report::text(&spec, &r));
    let z = worst_z(&r, &truth, "ring frf");
    assert!(
        z < 3.0,
        "an identified parameter is {z:.2} standard errors off"
    );
    assert!(r.param("rho_h_kg_m2").unwrap().identified());
}

#[test]
fn plate_frf_recovery_at_the_belt_centre() {
    let truth_p = PlateParams::reference();
    let c = centre(&truth_p);
    let truth = plate_model(truth_p, Basis::Full, c, c);
    let mut g = rng(15);
    let freqs = log_freqs(100.0, 800.0, 150);
    let y = plate_frf(&truth_p, Basis::Full, c, c, &freqs);
    let sigma = 0.02;
    let target = noisy(freqs, y, sigma, &mut g, "synthetic plate frf");
    let keys = fit::default_free(&truth, true);
    let mut spec = FitSpec::new(start_away(&truth, &keys), None, Some(target));
    spec.noise = Noise {
        frf_log: sigma,
        known: true,
        ..Noise::default()
    };
    let r = fit::fit(&spec, &quiet).unwrap();
    eprintln!("{}", fit::report::text(&spec, &r));
    let z = worst_z(&r, &truth, "plate frf");
    assert!(
        z < 3.0,
        "an identified parameter is {z:.2} standard errors off"
    );
    let (n, err) = r.frf.as_ref().unwrap().plate_truncation.unwrap();
    assert!(
        err < 0.1 * sigma,
        "truncation n = 1..{n} has error {err:.2e}"
    );
}

#[test]
fn cos_basis_frf_recovery_off_x0() {
    let truth_p = PlateParams::reference();
    let drive = PlatePoint {
        x_m: 0.3,
        y_m: 0.5 * truth_p.ly_m,
    };
    let resp = PlatePoint {
        x_m: 0.5,
        y_m: 0.5 * truth_p.ly_m,
    };
    let truth = plate_model(truth_p, Basis::Cos, drive, resp);
    let mut g = rng(16);
    let freqs = log_freqs(100.0, 600.0, 80);
    let y = plate_frf(&truth_p, Basis::Cos, drive, resp, &freqs);
    let sigma = 0.02;
    let target = noisy(freqs, y, sigma, &mut g, "synthetic cos-basis frf");
    let keys = [
        "rho_h_kg_m2",
        "tx_n_m",
        "bx_nm",
        "s_n_m3",
        "eta_tx",
        "eta_bx",
        "eta_s",
    ];
    let mut spec = FitSpec::new(start_away(&truth, &keys), None, Some(target));
    spec.free = Some(keys.iter().map(|k| k.to_string()).collect());
    spec.noise = Noise {
        frf_log: sigma,
        known: true,
        ..Noise::default()
    };
    let r = fit::fit(&spec, &quiet).unwrap();
    let z = worst_z(&r, &truth, "plate cos frf");
    assert!(
        z < 3.0,
        "an identified parameter is {z:.2} standard errors off"
    );
}

#[test]
fn identifiability_of_s_ty_by_needs_three_transverse_orders() {
    let truth_p = PlateParams::reference();
    let quarter = PlatePoint {
        x_m: 0.0,
        y_m: 0.25 * truth_p.ly_m,
    };
    let truth = plate_model(truth_p, Basis::Full, quarter, quarter);
    let noise = Noise {
        freq_rel: 0.003,
        loss_abs: 0.002,
        frf_log: 0.02,
        known: true,
    };
    let mut g = rng(17);
    let table = plate_table(
        &truth_p,
        0..=8,
        &[1],
        noise.freq_rel,
        noise.loss_abs,
        &mut g,
    );
    let keys = fit::default_free(&truth, false);
    let mut spec = FitSpec::new(start_away(&truth, &keys), Some(table.clone()), None);
    spec.noise = noise;
    let before = fit::fit(&spec, &quiet).unwrap();
    eprintln!("{}", fit::report::text(&spec, &before));
    let flagged = |r: &FitResult, k: &str| !r.param(k).unwrap().identified();
    for k in ["s_n_m3", "ty_n_m", "by_nm"] {
        assert!(
            flagged(&before, k),
            "{k} must be flagged by a table of n = 1 modes"
        );
    }
    // The same table with an FRF at y = l_y/4 past the n = 3 cut-on (883 Hz),
    // linearly spaced as an analyser gives it. (The separation of s and T_y
    // rests on the bins above the n = 2 and n = 3 cut-ons: with the same
    // number of log-spaced bins their correlation stays near -0.994 and
    // both remain flagged.)
    let freqs: Vec<f64> = (0..200)
        .map(|i| 100.0 + 1100.0 * i as f64 / 199.0)
        .collect();
    let y = plate_frf(&truth_p, Basis::Full, quarter, quarter, &freqs);
    let frf = noisy(
        freqs,
        y,
        noise.frf_log,
        &mut g,
        "synthetic plate frf at l_y/4",
    );
    let mut spec = FitSpec::new(start_away(&truth, &keys), Some(table), Some(frf));
    spec.free = Some(keys.iter().map(|k| k.to_string()).collect());
    spec.noise = noise;
    let after = fit::fit(&spec, &quiet).unwrap();
    eprintln!("{}", fit::report::text(&spec, &after));
    for k in ["s_n_m3", "ty_n_m", "by_nm"] {
        assert!(
            !flagged(&after, k),
            "{k} must be identified with the frf at l_y/4 added"
        );
    }
    let z = worst_z(&after, &truth, "plate modes + frf");
    assert!(
        z < 3.0,
        "an identified parameter is {z:.2} standard errors off"
    );
}

#[test]
fn multi_start_finds_the_optimum_from_a_bad_start() {
    let truth_p = RingParams::reference();
    let truth = ring_model(truth_p, PressureForm::Prestress);
    let mut g = rng(18);
    let table = ring_table(&truth_p, PressureForm::Prestress, 0.0, 0.0, &mut g);
    let keys = [
        "d_nm",
        "kr_n_m3",
        "ktheta_n_m3",
        "eta_d",
        "eta_kr",
        "eta_ktheta",
    ];
    let mut bad = truth;
    for (k, v) in [
        ("d_nm", 400.0),
        ("kr_n_m3", 2e5),
        ("ktheta_n_m3", 8e8),
        ("eta_d", 0.95),
        ("eta_kr", 0.9),
        ("eta_ktheta", 0.9),
    ] {
        fit::space::set(&mut bad, k, v);
    }
    let mut spec = FitSpec::new(bad, Some(table), None);
    spec.free = Some(keys.iter().map(|k| k.to_string()).collect());
    spec.starts = Some(1);
    let single = fit::fit(&spec, &quiet);
    spec.starts = None;
    let multi = fit::fit(&spec, &quiet).unwrap();
    eprintln!(
        "single start: {:?}; multi-start cost {:.3e}, best run {}",
        single.as_ref().map(|r| r.cost),
        multi.cost,
        multi.best + 1
    );
    assert!(
        multi.cost < 1e-12,
        "the multi-start missed the optimum: cost {}",
        multi.cost
    );
    for k in keys {
        let (v, t) = (multi.param(k).unwrap().value, fit::space::get(&truth, k));
        assert!((v - t).abs() <= 1e-5 * t, "{k}: {v} against the true {t}");
    }
}

// ---------------------------------------------------------------- bad targets

fn ring_spec(table: Vec<MeasuredMode>) -> FitSpec {
    let m = ring_model(RingParams::reference(), PressureForm::Prestress);
    FitSpec::new(
        m,
        Some(ModalTarget {
            modes: table,
            source: "t.csv".into(),
        }),
        None,
    )
}

fn reference_rows() -> Vec<MeasuredMode> {
    (1..=7)
        .map(|n| row(n, 1, 130.0 + 30.0 * n as f64, 0.06 + 0.01 * n as f64, n + 1))
        .collect()
}

fn fit_error(spec: &FitSpec) -> String {
    match fit::fit(spec, &quiet) {
        Ok(_) => panic!("the fit should have failed"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_targets_are_refused_with_clear_messages() {
    // An empty table.
    let e = fit_error(&ring_spec(vec![]));
    assert!(e.contains("t.csv") && e.contains("holds no mode"), "{e}");
    // Orders the model lacks: the ring has no transverse order 2, the plate
    // none 0.
    let mut rows = reference_rows();
    rows[3].trans_order = 2;
    let e = fit_error(&ring_spec(rows));
    assert!(
        e.contains("t.csv, line 5") && e.contains("transverse order 1 only"),
        "{e}"
    );
    let p = PlateParams::reference();
    let mut spec = FitSpec::new(
        plate_model(p, Basis::Full, centre(&p), centre(&p)),
        Some(ModalTarget {
            modes: vec![row(2, 0, 150.0, 0.08, 3)],
            source: "t.csv".into(),
        }),
        None,
    );
    let e = fit_error(&spec);
    assert!(e.contains("line 3") && e.contains("start at 1"), "{e}");
    // NaN in a table and in an FRF.
    let mut rows = reference_rows();
    rows[2].freq_hz = f64::NAN;
    let e = fit_error(&ring_spec(rows));
    assert!(e.contains("line 4") && e.contains("NaN"), "{e}");
    let freqs = log_freqs(100.0, 400.0, 20);
    let mut y = vec![C::new(1e-3, 1e-4); 20];
    y[7] = C::new(f64::NAN, 0.0);
    spec.modal = None;
    spec.frf = Some(FrfTarget {
        freqs_hz: freqs.clone(),
        mobility: y,
        keep: None,
        band_hz: None,
        source: "m.csv".into(),
    });
    let e = fit_error(&spec);
    assert!(
        e.contains("m.csv") && e.contains("bin 7") && e.contains("not finite"),
        "{e}"
    );
    // A band with no measured bin.
    spec.frf = Some(FrfTarget {
        freqs_hz: freqs,
        mobility: vec![C::new(1e-3, 1e-4); 20],
        keep: None,
        band_hz: Some((1000.0, 2000.0)),
        source: "m.csv".into(),
    });
    let e = fit_error(&spec);
    assert!(
        e.contains("no measured bin lies in the band 1000..2000 Hz"),
        "{e}"
    );
    // A fit that cannot converge in one iteration.
    let mut spec = ring_spec(reference_rows());
    spec.max_iter = 1;
    let e = fit_error(&spec);
    assert!(e.contains("fit.max_iter") && e.contains("converged"), "{e}");
    // Free keys: unknown, geometry, twice; a start outside its bounds.
    let mut spec = ring_spec(reference_rows());
    for (free, needle) in [
        (vec!["d_nm", "bx_nm"], "is not a parameter of the ring"),
        (vec!["a_m"], "geometry"),
        (vec!["d_nm", "d_nm"], "named twice"),
    ] {
        spec.free = Some(free.iter().map(|k| k.to_string()).collect());
        let e = fit_error(&spec);
        assert!(e.contains(needle), "{e}");
    }
    spec.free = None;
    spec.bounds.insert("d_nm".into(), [50.0, 200.0]);
    let e = fit_error(&spec);
    assert!(
        e.contains("ring.d_nm") && e.contains("outside its fit bounds [50, 200]"),
        "{e}"
    );
    spec.bounds.insert("d_nm".into(), [-1.0, 200.0]);
    let e = fit_error(&spec);
    assert!(
        e.contains("fit.bounds.d_nm") && e.contains("log scale"),
        "{e}"
    );
}

// ---------------------------------------------------------------- command line

fn table_csv(t: &ModalTarget) -> String {
    let mut s = String::from("# synthetic\ncirc_order,trans_order,freq_hz,loss_factor\n");
    for m in &t.modes {
        s.push_str(&format!(
            "{},{},{},{}\n",
            m.circ_order, m.trans_order, m.freq_hz, m.loss_factor
        ));
    }
    s
}

#[test]
fn cli_fit_writes_a_loadable_parameter_file_and_its_report() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let truth = RingParams::reference();
    let mut g = rng(21);
    let table = ring_table(&truth, PressureForm::Prestress, 0.003, 0.002, &mut g);
    std::fs::write(d.join("t.csv"), table_csv(&table)).unwrap();
    let p = PlateParams::reference();
    let freqs = log_freqs(80.0, 400.0, 60);
    let y = ring_frf(&truth, PressureForm::Prestress, &freqs);
    let frf = noisy(freqs, y, 0.02, &mut g, "f");
    let mut csv = String::from("freq_hz,re,im\n");
    for (f, v) in frf.freqs_hz.iter().zip(&frf.mobility) {
        csv.push_str(&format!("{f},{},{}\n", v.re, v.im));
    }
    std::fs::write(d.join("f.csv"), csv).unwrap();
    let out = d.join("out");
    let o = tiresweep(&[
        "fit",
        "--model",
        "ring",
        "--measured-modes",
        d.join("t.csv").to_str().unwrap(),
        "--measured-frf",
        d.join("f.csv").to_str().unwrap(),
        "--fmin",
        "90",
        "--fmax",
        "380",
        "--out",
        out.to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "fitted.toml",
        "fit.txt",
        "fit-modes.png",
        "fit-frf.png",
        "manifest-fit.json",
    ] {
        assert!(out.join(f).exists(), "{f} missing");
    }
    let text = std::fs::read_to_string(out.join("fitted.toml")).unwrap();
    assert!(
        text.contains("# ring target: modal table")
            && text.contains("# ring free: rho_h_kg_m2 (")
            && text.contains("profile 95 % not computed"),
        "{text}"
    );
    let c = tiresweep::params::Config::from_toml(&text).unwrap();
    assert!(
        ((c.ring.kr_n_m3 / truth.kr_n_m3) - 1.0).abs() < 0.05,
        "{}",
        c.ring.kr_n_m3
    );
    assert_eq!(c.plate, p, "the plate is not fitted and keeps its values");
    let report = std::fs::read_to_string(out.join("fit.txt")).unwrap();
    for needle in [
        "95 % interval",
        "correlation matrix",
        "rms frequency error",
        "frf (",
        "time",
    ] {
        assert!(report.contains(needle), "fit.txt lacks {needle}");
    }
    // Bounds from the parameter file's [fit.bounds], which every command
    // accepts; an unknown key in [fit] is refused.
    std::fs::write(d.join("b.toml"), "[fit.bounds]\nd_nm = [5.0, 200.0]\n").unwrap();
    let o = tiresweep(&[
        "fit",
        "--model",
        "ring",
        "--measured-modes",
        d.join("t.csv").to_str().unwrap(),
        "--params",
        d.join("b.toml").to_str().unwrap(),
        "--out",
        d.join("ob").to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report = std::fs::read_to_string(d.join("ob").join("fit.txt")).unwrap();
    let line = report.lines().find(|l| l.starts_with("d_nm ")).unwrap();
    assert!(line.contains("[5, 200]"), "{line}");
    let fitted = std::fs::read_to_string(d.join("ob").join("fitted.toml")).unwrap();
    assert!(
        fitted.contains("[fit.bounds]"),
        "the bounds travel with the fitted file"
    );
    let o = tiresweep(&[
        "sweep",
        "--model",
        "ring",
        "--bins",
        "5",
        "--params",
        d.join("b.toml").to_str().unwrap(),
        "--out",
        d.join("os").to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(tiresweep::params::Config::from_toml("[fit]\nbogus = 1\n").is_err());
    // It loads with --params elsewhere.
    let o = tiresweep(&[
        "modes",
        "--params",
        out.join("fitted.toml").to_str().unwrap(),
        "--fmax",
        "400",
        "--out",
        d.join("m").to_str().unwrap(),
        "-q",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn cli_fit_refuses_bad_targets_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("empty.csv"), "circ_order,freq_hz,loss_factor\n").unwrap();
    std::fs::write(
        d.join("nan.csv"),
        "circ_order,freq_hz,loss_factor\n1,nan,0.05\n",
    )
    .unwrap();
    std::fs::write(
        d.join("t2.csv"),
        "circ_order,trans_order,freq_hz,loss_factor\n1,2,150,0.05\n",
    )
    .unwrap();
    let rows: String = (1..=7)
        .map(|n| format!("{n},{},{}\n", 130 + 30 * n, 0.06 + 0.01 * n as f64))
        .collect();
    std::fs::write(
        d.join("t.csv"),
        format!("circ_order,freq_hz,loss_factor\n{rows}"),
    )
    .unwrap();
    std::fs::write(
        d.join("f.csv"),
        "freq_hz,re,im\n100,1e-3,1e-4\n200,1e-3,1e-4\n",
    )
    .unwrap();
    let p = |f: &str| d.join(f).to_str().unwrap().to_string();
    let out = d.join("out");
    let o = out.to_str().unwrap();
    let cases: Vec<(Vec<String>, &str)> = vec![
        (
            vec!["--measured-modes".into(), p("empty.csv")],
            "no data rows",
        ),
        (vec!["--measured-modes".into(), p("nan.csv")], "not finite"),
        (
            vec![
                "--model".into(),
                "ring".into(),
                "--measured-modes".into(),
                p("t2.csv"),
            ],
            "transverse order 1 only",
        ),
        (
            vec![
                "--measured-frf".into(),
                p("f.csv"),
                "--fmin".into(),
                "1000".into(),
                "--fmax".into(),
                "2000".into(),
            ],
            "no measured bin lies in the band",
        ),
        (
            vec![
                "--model".into(),
                "ring".into(),
                "--measured-modes".into(),
                p("t.csv"),
                "--max-iter".into(),
                "1".into(),
            ],
            "--max-iter",
        ),
        (
            vec![
                "--model".into(),
                "ring".into(),
                "--measured-modes".into(),
                p("t.csv"),
                "--free".into(),
                "bx_nm".into(),
            ],
            "not a parameter of the ring",
        ),
        (
            vec![
                "--model".into(),
                "ring".into(),
                "--measured-modes".into(),
                p("t.csv"),
                "--fmin".into(),
                "10".into(),
            ],
            "--fmin is not used",
        ),
        (
            vec![
                "--model".into(),
                "ring".into(),
                "--measured-modes".into(),
                p("t.csv"),
                "--m-max".into(),
                "10".into(),
            ],
            "--m-max is not used",
        ),
        (vec![], "fit needs a target"),
    ];
    for (args, needle) in cases {
        let mut a: Vec<&str> = vec!["fit", "--out", o, "-q"];
        a.extend(args.iter().map(String::as_str));
        let r = tiresweep(&a);
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(!r.status.success(), "{a:?} should fail");
        assert!(err.contains(needle), "{a:?}: {err}");
        assert!(!out.join("fitted.toml").exists(), "{a:?} wrote fitted.toml");
    }
    // The dry run validates without computing.
    let t = p("t.csv");
    let a = [
        "tiresweep",
        "fit",
        "--model",
        "ring",
        "--measured-modes",
        &t,
        "--out",
        o,
    ];
    if let Err(e) = tiresweep::cli::dry_run(a) {
        panic!("{e:#}");
    }
    assert!(!out.exists());
    let t2 = p("t2.csv");
    let a = [
        "tiresweep",
        "fit",
        "--model",
        "ring",
        "--measured-modes",
        &t2,
        "--out",
        o,
    ];
    assert!(tiresweep::cli::dry_run(a).is_err());
}

#[test]
fn multi_start_recovers_a_plate_frf_where_the_given_start_fails() {
    let truth_p = PlateParams::reference();
    let quarter = PlatePoint {
        x_m: 0.0,
        y_m: 0.25 * truth_p.ly_m,
    };
    let truth = plate_model(truth_p, Basis::Full, quarter, quarter);
    let mut g = rng(5);
    let freqs = log_freqs(100.0, 1200.0, 150);
    let y = plate_frf(&truth_p, Basis::Full, quarter, quarter, &freqs);
    let sigma = 0.02;
    let target = noisy(freqs, y, sigma, &mut g, "synthetic plate frf at l_y/4");
    // Every cut-on raised by 12 to 14 %: the peaks move by more than their
    // half-power bandwidths, and LM from here alone settles in another
    // basin.
    let mut bad = truth;
    for (k, v) in [
        ("tx_n_m", 68900.0),
        ("s_n_m3", 4.16e6),
        ("by_nm", 78.0),
        ("bx_nm", 13.65),
        ("eta_s", 0.035),
    ] {
        fit::space::set(&mut bad, k, v);
    }
    let mut spec = FitSpec::new(bad, None, Some(target));
    spec.noise = Noise {
        frf_log: sigma,
        known: true,
        ..Noise::default()
    };
    let multi = fit::fit(&spec, &quiet).unwrap();
    spec.starts = Some(1);
    let single = fit::fit(&spec, &quiet).map(|r| r.cost);
    eprintln!(
        "given start alone: {single:?}; multi-start: cost {:.4} (expected near {}), best run {}",
        multi.cost,
        2 * 150,
        multi.best + 1
    );
    assert!(
        single.as_ref().map_or(true, |c| *c > 10.0 * multi.cost),
        "the given start alone should not reach the optimum here: {single:?}"
    );
    let z = worst_z(&multi, &truth, "plate frf, bad start");
    assert!(
        z < 3.0,
        "an identified parameter is {z:.2} standard errors off"
    );
    assert!(
        multi.cost < 2.0 * 300.0,
        "cost {} for 300 residuals of unit variance",
        multi.cost
    );
}

#[test]
fn a_split_doublet_compares_both_rows_with_one_model_mode() {
    let text = "circ_order,freq_hz,loss_factor\n1,142,0.07\n2,163,0.08\n3,187,0.08\n3,190,0.081\n4,220,0.075\n5,258,0.076\n6,301,0.089\n7,351,0.098\n";
    let modes = tiresweep::io::measured::read_modal_table(text, "d.csv").unwrap();
    assert!(modes[2].doublet.is_some() && modes[3].doublet.is_some());
    let mut spec = ring_spec(modes);
    spec.modal.as_mut().unwrap().source = "d.csv".into();
    let r = fit::fit(&spec, &quiet).unwrap();
    assert_eq!(r.modes.len(), 8);
    assert_eq!(r.modes[2].fitted, r.modes[3].fitted);
    // The model mode lies between the two measured ones: the fit splits
    // the difference.
    let f = r.modes[2].fitted.0;
    assert!(f > 187.0 && f < 190.0, "{f}");
}
