//! Modal identification (`tiresweep::identify`) against FRFs whose modes
//! are known: closed-form modal sums, and the models' own FRFs at 24
//! angles around the circumference with 1 % complex noise.

use crate::common::rng;
use crate::common::tiresweep;
use crate::fit::normal;
use num_complex::Complex64;
use rand::rngs::StdRng;
use std::f64::consts::PI;
use tiresweep::identify::{self, FrfSet, Identification, Options};
use tiresweep::model::plate::{Basis, PlateParams, PlatePoint};
use tiresweep::model::ring::{PressureForm, RingParams, RingPoints};
use tiresweep::problem::{Model, Order, PlateProblem, RingProblem};

/// The label of a mode identified with angles.
trait Labelled {
    fn circ(&self) -> &identify::circ::Label;
}

impl Labelled for identify::Mode {
    fn circ(&self) -> &identify::circ::Label {
        self.circ.as_ref().expect("identified with angles")
    }
}

pub(crate) fn same(s: &str) -> String {
    s.to_string()
}

/// `n` equally spaced angles, degrees.
pub(crate) fn angles(n: usize) -> Vec<f64> {
    (0..n).map(|j| 360.0 * j as f64 / n as f64).collect()
}

/// A linear grid.
fn grid(f0: f64, f1: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|k| f0 + (f1 - f0) * k as f64 / (n - 1) as f64)
        .collect()
}

/// Multiplies every value by `1 + σ (g₁ + i g₂)/√2`, g standard normal.
pub(crate) fn add_noise(data: &mut [Complex64], sigma: f64, rng: &mut StdRng) {
    for v in data {
        let g = Complex64::new(normal(rng), normal(rng)) * (sigma / 2f64.sqrt());
        *v *= Complex64::ONE + g;
    }
}

/// A modal sum `iω Σ_r R_r ψ_r(φ_j) / (Λ_r − ω²)` at the angles.
fn modal_frfs(
    freqs: &[f64],
    angles_deg: &[f64],
    modes: &[(Complex64, Complex64, &dyn Fn(f64) -> f64)],
) -> FrfSet {
    let mut data = Vec::new();
    for &a in angles_deg {
        for &f in freqs {
            let w = 2.0 * PI * f;
            let y: Complex64 = modes
                .iter()
                .map(|(lam, r, shape)| Complex64::I * w * r * shape(a.to_radians()) / (lam - w * w))
                .sum();
            data.push(y);
        }
    }
    FrfSet::new(freqs.to_vec(), angles_deg.len(), 1, data).unwrap()
}

fn lambda(f_hz: f64, eta: f64) -> Complex64 {
    let w = 2.0 * PI * f_hz;
    Complex64::new(w * w, w * w * eta)
}

/// The model's mobility at each angle (drive fixed), the closed form.
pub(crate) fn model_frfs(
    model: impl Fn(f64) -> Model,
    freqs: &[f64],
    angles_deg: &[f64],
) -> FrfSet {
    let mut data = Vec::new();
    for &a in angles_deg {
        let m = model(a);
        for &f in freqs {
            data.push(m.exact_mobility(2.0 * PI * f).unwrap());
        }
    }
    FrfSet::new(freqs.to_vec(), angles_deg.len(), 1, data).unwrap()
}

pub(crate) fn ring_at(drive_deg: f64) -> impl Fn(f64) -> Model {
    move |a| {
        Model::Ring(RingProblem {
            rotation: tiresweep::model::rolling::Rotation::REST,
            params: RingParams::reference(),
            form: PressureForm::Prestress,
            n_max: Order::Exact,
            points: RingPoints {
                drive_rad: drive_deg.to_radians(),
                resp_rad: a.to_radians(),
            },
        })
    }
}

fn plate_at(drive_deg: f64) -> impl Fn(f64) -> Model {
    move |a| {
        let p = PlateParams::reference();
        let y = 0.5 * p.ly_m;
        Model::Plate(PlateProblem {
            rotation: tiresweep::model::rolling::Rotation::REST,
            params: p,
            m_max: Order::Exact,
            n_max: 40,
            n_tol: None,
            basis: Basis::Full,
            drive: PlatePoint {
                x_m: drive_deg / 360.0 * p.lx_m,
                y_m: y,
            },
            resp: PlatePoint {
                x_m: a / 360.0 * p.lx_m,
                y_m: y,
            },
        })
    }
}

/// The model's mode of orders (circ, trans) (ring: the flexural branch):
/// frequency (Hz) and loss factor.
fn model_mode(model: &Model, circ: usize, trans: usize) -> (f64, f64) {
    tiresweep::model::freq_and_loss(model.mode_at(circ, trans).0)
}

/// Every mode of orders `orders` found once, within 0.2 % in frequency and
/// 0.3 points in loss factor of `truth`, labelled right.
fn assert_found(
    id: &Identification,
    orders: std::ops::RangeInclusive<usize>,
    truth: impl Fn(usize) -> (f64, f64),
) {
    for n in orders {
        let (f, eta) = truth(n);
        let of_n: Vec<&identify::Mode> = id.modes.iter().filter(|m| m.circ().order == n).collect();
        assert_eq!(of_n.len(), 1, "order {n}: {} modes labelled n", of_n.len());
        let m = of_n[0];
        // The figures measured (`-- --nocapture`).
        eprintln!(
            "order {n}: {:.4} Hz against {f:.4} ({:+.4} %), loss factor {:.5} against {eta:.5} ({:+.5}), share {:.4}",
            m.freq_hz,
            100.0 * (m.freq_hz / f - 1.0),
            m.loss_factor,
            m.loss_factor - eta,
            m.circ().share
        );
        assert!(
            (m.freq_hz / f - 1.0).abs() < 2e-3,
            "order {n}: {} Hz against {f}",
            m.freq_hz
        );
        assert!(
            (m.loss_factor - eta).abs() < 3e-3,
            "order {n}: loss factor {} against {eta}",
            m.loss_factor
        );
        assert!(m.circ().share > 0.9, "order {n}: share {}", m.circ().share);
    }
}

#[test]
fn identify_single_hysteretic_mode_loss_factor_exact() {
    let freqs = grid(50.0, 300.0, 1000);
    let ang = angles(3);
    let lam = lambda(150.0, 0.05);
    let shape = |phi: f64| 1.0 + 0.5 * phi.cos();
    let frf = modal_frfs(&freqs, &ang, &[(lam, Complex64::new(0.02, 0.0), &shape)]);
    // PolyMAX alone (real coefficients, a discrete-time model of an
    // s-domain hysteretic FRF) reaches 1e-5 at order 20; refined by output
    // error, the pole is exact to rounding from order 10.
    for (order, refine, tol) in [(20, false, 1e-5), (10, true, 1e-12)] {
        let opts = Options {
            max_model_order: Some(order),
            refine,
            ..Options::default()
        };
        let id = identify::identify(&frf, Some(&ang), &opts, &same).unwrap();
        assert_eq!(id.modes.len(), 1, "{:?}", id.modes);
        let m = &id.modes[0];
        eprintln!(
            "order {order}, refine {refine}: loss factor error {:e}, frequency error {:e} (relative)",
            m.loss_factor - 0.05,
            m.freq_hz / 150.0 - 1.0
        );
        assert!(
            (m.loss_factor - 0.05).abs() < tol,
            "order {order}: eta {}",
            m.loss_factor
        );
        assert!(
            (m.freq_hz / 150.0 - 1.0).abs() < tol,
            "order {order}: f {}",
            m.freq_hz
        );
        // The viscous figures of the pole put in, from Λ = ω²(1 + iη) in
        // closed form: |s| = ω (1 + η²)^¼ and ζ = sin(½ atan η).
        let (f_v, zeta) = (
            150.0 * (1.0 + 0.05f64.powi(2)).powf(0.25),
            (0.5 * 0.05f64.atan()).sin(),
        );
        assert!(
            (m.viscous_freq_hz / f_v - 1.0).abs() < tol,
            "f_visc {} against {f_v}",
            m.viscous_freq_hz
        );
        assert!(
            (m.damping_ratio - zeta).abs() < tol,
            "zeta {} against {zeta}",
            m.damping_ratio
        );
        // 1 + cos φ / 2: order 0 holds 8/9 of it.
        assert_eq!(m.circ().order, 0);
        assert!((m.circ().share - 8.0 / 9.0).abs() < 1e-9);
    }
}

#[test]
fn identify_two_separated_modes_and_their_residues() {
    let freqs = grid(60.0, 500.0, 1500);
    let ang = angles(8);
    let (r1, r2) = (Complex64::new(0.02, 0.001), Complex64::new(0.01, -0.002));
    let c2 = |phi: f64| (2.0 * phi).cos();
    let s3 = |phi: f64| (3.0 * phi).sin();
    let frf = modal_frfs(
        &freqs,
        &ang,
        &[
            (lambda(150.0, 0.03), r1, &c2),
            (lambda(320.0, 0.06), r2, &s3),
        ],
    );
    let id = identify::identify(&frf, Some(&ang), &Options::default(), &same).unwrap();
    assert_eq!(id.modes.len(), 2);
    for (m, (f, eta, n, r, shape)) in id.modes.iter().zip([
        (150.0, 0.03, 2, r1, &c2 as &dyn Fn(f64) -> f64),
        (320.0, 0.06, 3, r2, &s3),
    ]) {
        assert!(
            (m.freq_hz / f - 1.0).abs() < 1e-9 && (m.loss_factor - eta).abs() < 1e-9,
            "{m:?}"
        );
        assert_eq!(m.circ().order, n);
        assert!((m.circ().share - 1.0).abs() < 1e-9);
        for (j, a) in ang.iter().enumerate() {
            let want = r * shape(a.to_radians());
            assert!(
                (m.shape[j] - want).norm() < 1e-8 * r.norm(),
                "residue at {a}°: {} against {want}",
                m.shape[j]
            );
        }
    }
    assert!(id.fit.error.iter().all(|e| *e < 1e-8), "{:?}", id.fit.error);
}

#[test]
fn identify_ring_flexural_orders_1_to_7_with_noise() {
    let freqs = grid(100.0, 430.0, 1320);
    let ang = angles(24);
    let mut frf = model_frfs(ring_at(270.0), &freqs, &ang);
    add_noise(&mut frf.data, 0.01, &mut rng(19));
    let id = identify::identify(&frf, Some(&ang), &Options::default(), &same).unwrap();
    let model = ring_at(270.0)(0.0);
    assert_found(&id, 1..=7, |n| model_mode(&model, n, 1));
    // One drive: each order's standing wave is cos n(θ − θ*).
    for m in id
        .modes
        .iter()
        .filter(|m| (1..=7).contains(&m.circ().order))
    {
        let period = 180.0 / m.circ().order as f64;
        let want = 270f64.rem_euclid(period);
        let d = (m.circ().orientation_deg - want).rem_euclid(period);
        assert!(
            d.min(period - d) < 0.5,
            "order {}: orientation {}",
            m.circ().order,
            m.circ().orientation_deg
        );
        assert!(m.circ().ellipticity < 0.05);
    }
}

#[test]
fn identify_plate_n1_family_with_noise() {
    let freqs = grid(120.0, 430.0, 1240);
    let ang = angles(24);
    let mut frf = model_frfs(plate_at(0.0), &freqs, &ang);
    add_noise(&mut frf.data, 0.01, &mut rng(20));
    let id = identify::identify(&frf, Some(&ang), &Options::default(), &same).unwrap();
    let model = plate_at(0.0)(0.0);
    assert_found(&id, 0..=7, |m| model_mode(&model, m, 1));
}

/// Two poles of order 3, shapes in quadrature (oriented at 10° and 40°),
/// split by `split`, beside a mode of order 1; 1 % noise.
fn doublet(split: f64) -> (FrfSet, Vec<f64>) {
    let freqs = grid(100.0, 300.0, 1200);
    let ang = angles(24);
    let a = 10f64.to_radians();
    let c = move |phi: f64| (3.0 * (phi - a)).cos();
    let s = move |phi: f64| (3.0 * (phi - a)).sin();
    let one = |phi: f64| 0.3 * phi.cos();
    let r = Complex64::new(0.02, 0.0);
    let mut frf = modal_frfs(
        &freqs,
        &ang,
        &[
            (lambda(180.0, 0.08), r, &c),
            (lambda(180.0 * (1.0 + split), 0.08), r * 0.8, &s),
            (lambda(140.0, 0.07), r, &one),
        ],
    );
    add_noise(&mut frf.data, 0.01, &mut rng(21));
    (frf, ang)
}

#[test]
fn identify_doublet_split_by_3_percent_paired() {
    let (frf, ang) = doublet(0.03);
    let id = identify::identify(&frf, Some(&ang), &Options::default(), &same).unwrap();
    assert_eq!(id.doublets.len(), 1, "{:?}", id.modes);
    let d = id.doublets[0];
    for m in [&id.modes[d.lower], &id.modes[d.upper]] {
        eprintln!(
            "doublet member: {:.4} Hz, loss factor {:.5}, order {}, orientation {:.2} deg",
            m.freq_hz,
            m.loss_factor,
            m.circ().order,
            m.circ().orientation_deg
        );
    }
    eprintln!("split {:.5}, quadrature {:.4}", d.split, d.quadrature);
    let (lo, hi) = (&id.modes[d.lower], &id.modes[d.upper]);
    assert_eq!((lo.circ().order, hi.circ().order), (3, 3));
    for (m, f) in [(lo, 180.0), (hi, 180.0 * 1.03)] {
        assert!(
            (m.freq_hz / f - 1.0).abs() < 2e-3,
            "{} against {f}",
            m.freq_hz
        );
        assert!((m.loss_factor - 0.08).abs() < 3e-3, "{}", m.loss_factor);
    }
    assert!((d.split - 0.03).abs() < 0.003, "{}", d.split);
    // In quadrature: orientations 30° apart at n = 3.
    assert!(d.quadrature < 0.1, "{}", d.quadrature);
    assert!(
        (lo.circ().orientation_deg - 10.0).abs() < 2.0,
        "{}",
        lo.circ().orientation_deg
    );
    assert!(id.notes.iter().all(|n| !n.contains("modes 2, 3 ")));
}

#[test]
fn identify_doublet_too_close_is_one_pole_and_said() {
    // At 40 model orders one reference shows the 0.5 % doublet as one pole
    // (the automatic choice, doubling the orders to 160, separates it).
    let (frf, ang) = doublet(0.005);
    let forty = Options {
        max_model_order: Some(40),
        ..Options::default()
    };
    let id = identify::identify(&frf, Some(&ang), &forty, &same).unwrap();
    let of3: Vec<&identify::Mode> = id.modes.iter().filter(|m| m.circ().order == 3).collect();
    assert_eq!(of3.len(), 1, "{:?}", id.modes);
    assert!(id.doublets.is_empty());
    assert!(
        id.notes.iter().any(|n| n.contains("cannot be resolved")),
        "{:?}",
        id.notes
    );
}

#[test]
fn identify_user_poles_pick_the_nearest() {
    let (frf, ang) = doublet(0.03);
    let opts = Options {
        poles_hz: Some(vec![141.0, 179.0, 186.0]),
        ..Options::default()
    };
    let id = identify::identify(&frf, Some(&ang), &opts, &same).unwrap();
    let got: Vec<f64> = id.modes.iter().map(|m| m.freq_hz).collect();
    for (g, want) in got.iter().zip([140.0, 180.0, 185.4]) {
        assert!((g / want - 1.0).abs() < 2e-3, "{got:?}");
    }
    assert_eq!(id.doublets.len(), 1);
    // One pole asked of three: the others join as background, and the one
    // asked for keeps its place.
    let one = Options {
        poles_hz: Some(vec![141.0]),
        ..Options::default()
    };
    let id = identify::identify(&frf, Some(&ang), &one, &same).unwrap();
    assert_eq!(id.modes.len(), 1);
    assert!(
        (id.modes[0].freq_hz / 140.0 - 1.0).abs() < 2e-3
            && (id.modes[0].loss_factor - 0.07).abs() < 3e-3,
        "{:?}",
        id.modes[0]
    );
    assert!(id.choice.contains("background"), "{}", id.choice);
    let far = Options {
        poles_hz: Some(vec![250.0]),
        ..Options::default()
    };
    let e = identify::identify(&frf, Some(&ang), &far, &same)
        .unwrap_err()
        .to_string();
    assert!(e.contains("no pole within 5 % of 250 Hz"), "{e}");
}

#[test]
fn identify_refuses_what_it_cannot_identify() {
    let freqs = grid(50.0, 300.0, 400);
    let ang = angles(6);
    let shape = |phi: f64| (2.0 * phi).cos();
    let frf = modal_frfs(
        &freqs,
        &ang,
        &[(lambda(150.0, 0.05), Complex64::new(0.02, 0.0), &shape)],
    );
    let err = |frf: &FrfSet, ang: &[f64], o: &Options| {
        identify::identify(frf, Some(ang), o, &same)
            .map(|_| ())
            .unwrap_err()
            .to_string()
    };
    let d = Options::default();
    // One FRF.
    let one = FrfSet::new(freqs.clone(), 1, 1, frf.curve(0, 0).to_vec()).unwrap();
    assert!(err(&one, &[0.0], &d).contains("1 response FRF"));
    // Angles that repeat (modulo 360).
    let mut rep = ang.clone();
    rep[3] = rep[1] + 360.0;
    let e = err(&frf, &rep, &d);
    assert!(
        e.contains("angles_deg") && e.contains("repeats the angle of response 2"),
        "{e}"
    );
    assert!(err(&frf, &ang[..5], &d).contains("one angle per response"));
    // A band with no resonance.
    let e = err(
        &frf,
        &ang,
        &Options {
            fmin_hz: Some(250.0),
            max_model_order: Some(20),
            ..d.clone()
        },
    );
    assert!(e.contains("no pole is stable"), "{e}");
    // Noise alone.
    let mut noise = frf.clone();
    let mut g = rng(7);
    for v in &mut noise.data {
        *v = Complex64::new(normal(&mut g), normal(&mut g)) * 1e-3;
    }
    let e = err(
        &noise,
        &ang,
        &Options {
            max_model_order: Some(20),
            ..d.clone()
        },
    );
    assert!(e.contains("no pole is stable"), "{e}");
    // More orders than the data hold (the automatic choice starts lower).
    let e = err(
        &frf,
        &ang,
        &Options {
            fmin_hz: Some(140.0),
            fmax_hz: Some(160.0),
            max_model_order: Some(40),
            ..d.clone()
        },
    );
    assert!(
        e.contains("max_model_order") && e.contains("needs at least 82 bins"),
        "{e}"
    );
    // Options out of range, each named.
    for (o, key) in [
        (
            Options {
                max_model_order: Some(1),
                ..d.clone()
            },
            "max_model_order",
        ),
        (
            Options {
                min_stable: Some(40),
                ..d.clone()
            },
            "min_stable",
        ),
        (
            Options {
                max_circ_order: Some(3),
                ..d.clone()
            },
            "max_circ_order",
        ),
        (
            Options {
                fmin_hz: Some(400.0),
                fmax_hz: Some(500.0),
                ..d.clone()
            },
            "fmin_hz",
        ),
        (
            Options {
                poles_hz: Some(vec![10.0]),
                ..d.clone()
            },
            "poles_hz",
        ),
        (
            Options {
                criteria: identify::Criteria {
                    mac_min: 1.5,
                    ..Default::default()
                },
                ..d.clone()
            },
            "mac_min",
        ),
    ] {
        let e = err(&frf, &ang, &o);
        assert!(e.contains(key), "{key}: {e}");
    }
    // Angles on a partial arc cannot tell the orders apart.
    let arc: Vec<f64> = (0..6).map(|j| 5.0 * j as f64).collect();
    let e = err(&frf, &arc, &d);
    assert!(e.contains("cannot tell orders"), "{e}");
    // Magnitudes beyond any mobility, and an FRF that is zero everywhere.
    let mut huge = frf.data.clone();
    huge[5] = Complex64::new(1e300, 0.0);
    let e = FrfSet::new(freqs.clone(), 6, 1, huge)
        .unwrap_err()
        .to_string();
    assert!(e.contains("above 1e100"), "{e}");
    let mut zero = frf.data.clone();
    zero[400..800].fill(Complex64::ZERO);
    let e = FrfSet::new(freqs.clone(), 6, 1, zero)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("FRF 1 (response 1, reference 0): zero at every frequency"),
        "{e}"
    );
    // Not finite data.
    let mut bad = frf.data.clone();
    bad[17] = Complex64::new(f64::NAN, 0.0);
    let e = FrfSet::new(freqs.clone(), 6, 1, bad)
        .unwrap_err()
        .to_string();
    assert!(e.contains("not a finite number"), "{e}");
}

// ---------------------------------------------------------------- command line

fn ok(args: &[&str]) {
    let o = tiresweep(args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn identify_sweep_frfs_at_24_angles_give_a_table_fit_accepts_and_fits_back() {
    let dir = tempfile::tempdir().unwrap();
    let d = |s: &str| dir.path().join(s).display().to_string();
    let mut files = Vec::new();
    for j in 0..24 {
        let a = (15 * j).to_string();
        let out = d(&format!("s{a}"));
        ok(&[
            "sweep",
            "--model",
            "ring",
            "--resp-theta",
            &a,
            "--fmin",
            "100",
            "--fmax",
            "430",
            "--bins",
            "1320",
            "--uff",
            "--out",
            &out,
            "-q",
        ]);
        files.push(format!("{out}/ring.uff"));
    }
    let angles: Vec<String> = (0..24).map(|j| (15 * j).to_string()).collect();
    let angles = angles.join(",");
    let mut args: Vec<&str> = vec!["identify"];
    args.extend(files.iter().map(String::as_str));
    let id = d("id");
    args.extend(["--angles", &angles, "--out", &id, "-q"]);
    ok(&args);
    for f in [
        "modes-identified.csv",
        "modes-identified-quality.csv",
        "identify.txt",
        "identify-stabilisation.png",
        "identify-frf.png",
        "identify-shapes.png",
    ] {
        assert!(dir.path().join("id").join(f).is_file(), "{f}");
    }
    let table = format!("{id}/modes-identified.csv");
    let rows = tiresweep::io::measured::load_modal_table(std::path::Path::new(&table)).unwrap();
    let reference = ring_at(270.0)(0.0);
    for n in 1..=7 {
        let r = rows
            .iter()
            .find(|r| r.circ_order == n)
            .unwrap_or_else(|| panic!("order {n} missing"));
        let (f, eta) = model_mode(&reference, n, 1);
        assert!(
            (r.freq_hz / f - 1.0).abs() < 2e-3 && (r.loss_factor - eta).abs() < 3e-3,
            "{r:?} against {f}, {eta}"
        );
    }
    ok(&[
        "modes",
        "--measured-modes",
        &table,
        "--out",
        &d("modes"),
        "-q",
    ]);
    let fit = d("fit");
    ok(&[
        "fit",
        "--model",
        "ring",
        "--measured-modes",
        &table,
        "--out",
        &fit,
        "-q",
    ]);
    // Noise-free FRFs: the fit lands on the reference tire's stiffnesses.
    let fitted = tiresweep::io::load_config(&dir.path().join("fit/fitted.toml")).unwrap();
    let r0 = RingParams::reference();
    for (key, got, want) in [
        ("d_nm", fitted.ring.d_nm, r0.d_nm),
        ("kr_n_m3", fitted.ring.kr_n_m3, r0.kr_n_m3),
        ("ktheta_n_m3", fitted.ring.ktheta_n_m3, r0.ktheta_n_m3),
    ] {
        eprintln!(
            "fitted {key}: {got} against {want} ({:+.3} %)",
            100.0 * (got / want - 1.0)
        );
        assert!(
            (got / want - 1.0).abs() < 0.01,
            "{key}: {got} against {want}"
        );
    }
    assert!((fitted.ring.eta_kr - r0.eta_kr).abs() < 0.01);
}

#[test]
fn identify_refuses_mixed_files_cleanly() {
    use tiresweep::io::uff::{self, Dataset58, Dof, Encoding, Header};
    let dir = tempfile::tempdir().unwrap();
    let p = |s: &str| dir.path().join(s).display().to_string();
    let out = p("never");
    let refused = |args: &[&str], needle: &str| {
        let o = tiresweep(args);
        let e = String::from_utf8_lossy(&o.stderr).into_owned();
        assert!(!o.status.success(), "{args:?}");
        assert!(e.contains(needle), "{args:?}: {e}");
        assert_eq!(e.trim().lines().count(), 1, "{e}");
        assert!(!std::path::Path::new(&out).exists(), "{args:?} wrote {out}");
    };
    let csv = |name: &str, f0: f64| {
        let mut s = String::from("freq_hz,re,im\n");
        for k in 0..300 {
            let f = f0 + k as f64;
            s.push_str(&format!(
                "{f},{},{}\n",
                1e-3 / (1.0 + (f - 150.0).powi(2) / 25.0),
                1e-4
            ));
        }
        std::fs::write(p(name), s).unwrap();
        p(name)
    };
    let a2 = csv("a2.csv", 50.0);
    let (a, b, c) = (csv("a.csv", 50.0), csv("b.csv", 50.0), csv("c.csv", 51.0));
    refused(
        &[
            "identify",
            &a,
            &b,
            &c,
            "--angles",
            "0,120,240",
            "--out",
            &out,
        ],
        "not those of",
    );
    refused(
        &["identify", &a, &b, &a2, "--angles", "0,120", "--out", &out],
        "--angles",
    );
    refused(
        &["identify", &a, "--angles", "0", "--out", &out],
        "1 response FRF",
    );
    refused(
        &[
            "identify", &a, &b, &a2, "--angles", "0,90,90", "--out", &out,
        ],
        "repeats the angle",
    );
    refused(
        &["identify", &a, &b, &a2, "--angles", "0,x,9", "--out", &out],
        "neither a list of degrees nor an existing file",
    );
    // UFF files of different references.
    let freqs: Vec<f64> = (0..300).map(|k| 50.0 + k as f64).collect();
    let y: Vec<Complex64> = freqs
        .iter()
        .map(|f| Complex64::new(1e-3 / (1.0 + (f - 150.0).powi(2) / 25.0), 1e-4))
        .collect();
    let write = |name: &str, resp: i64, reference: i64| {
        let h = Header {
            id_lines: Default::default(),
            response: Dof {
                node: resp,
                direction: 3,
            },
            reference: Dof {
                node: reference,
                direction: 3,
            },
        };
        let ds = Dataset58::mobility(&h, &freqs, &y);
        std::fs::write(p(name), uff::write(&ds, Encoding::Ascii).unwrap()).unwrap();
        p(name)
    };
    let (u1, u2, u3) = (
        write("u1.uff", 2, 1),
        write("u2.uff", 3, 1),
        write("u3.uff", 4, 9),
    );
    refused(
        &[
            "identify",
            &u1,
            &u2,
            &u3,
            "--angles",
            "0,120,240",
            "--out",
            &out,
        ],
        "has no FRF for reference",
    );
    refused(
        &[
            "identify", &a, &b, &a, "--angles", "0,90,180", "--out", &out,
        ],
        "is given twice",
    );
    std::fs::write(p("nan.toml"), "[points]\nring_drive_deg = nan\n").unwrap();
    refused(
        &[
            "identify",
            &a,
            &b,
            &c,
            "--angles",
            "0,90,180",
            "--params",
            &p("nan.toml"),
            "--out",
            &out,
        ],
        "ring_drive_deg",
    );
    // An angle file by node: node 4 has none.
    std::fs::write(p("ang.csv"), "node,angle_deg\n2,0\n3,120\n").unwrap();
    let u4 = write("u4.uff", 4, 1);
    refused(
        &[
            "identify",
            &u1,
            &u2,
            &u4,
            "--angles",
            &p("ang.csv"),
            "--out",
            &out,
        ],
        "no angle for node 4",
    );
    std::fs::write(p("ang2.csv"), "node,angle_deg\n2,0\n3,nan\n4,240\n").unwrap();
    refused(
        &[
            "identify",
            &u1,
            &u2,
            &u4,
            "--angles",
            &p("ang2.csv"),
            "--out",
            &out,
        ],
        "line 3",
    );
}

/// The doublet of [`doublet`] driven at two references, 0° and 25°
/// (`H_oi = iω Σ_r R_r ψ_r(φ_o) ψ_r(θ_i) / (Λ_r − ω²)`).
fn doublet_two_references(split: f64) -> (FrfSet, Vec<f64>) {
    let freqs = grid(100.0, 300.0, 1200);
    let ang = angles(24);
    let a = 10f64.to_radians();
    let shapes: [(Complex64, &dyn Fn(f64) -> f64); 3] = [
        (lambda(180.0, 0.08), &|phi: f64| (3.0 * (phi - a)).cos()),
        (lambda(180.0 * (1.0 + split), 0.08), &|phi: f64| {
            (3.0 * (phi - a)).sin()
        }),
        (lambda(140.0, 0.07), &|phi: f64| phi.cos()),
    ];
    let refs = [0f64.to_radians(), 25f64.to_radians()];
    let mut data = Vec::new();
    for &o in &ang {
        for &t in &refs {
            for &f in &freqs {
                let w = 2.0 * PI * f;
                let y: Complex64 = shapes
                    .iter()
                    .map(|(lam, psi)| {
                        Complex64::I * w * 0.02 * psi(o.to_radians()) * psi(t) / (lam - w * w)
                    })
                    .sum();
                data.push(y);
            }
        }
    }
    let mut frf = FrfSet::new(freqs, ang.len(), 2, data).unwrap();
    add_noise(&mut frf.data, 0.01, &mut rng(22));
    (frf, ang)
}

#[test]
fn identify_two_references_resolve_a_doublet_one_cannot() {
    // Split by 0.5 %: one reference shows one pole (see above); two
    // references, whose participation vectors differ between the members,
    // resolve both, each within the tolerances, in quadrature.
    let (frf, ang) = doublet_two_references(0.005);
    let id = identify::identify(&frf, Some(&ang), &Options::default(), &same).unwrap();
    assert_eq!(
        id.doublets.len(),
        1,
        "{:?}",
        id.modes
            .iter()
            .map(|m| (m.freq_hz, m.circ().order))
            .collect::<Vec<_>>()
    );
    let d = id.doublets[0];
    for m in [&id.modes[d.lower], &id.modes[d.upper]] {
        eprintln!(
            "doublet member: {:.4} Hz, loss factor {:.5}, order {}, orientation {:.2} deg",
            m.freq_hz,
            m.loss_factor,
            m.circ().order,
            m.circ().orientation_deg
        );
    }
    eprintln!("split {:.5}, quadrature {:.4}", d.split, d.quadrature);
    for (m, f) in [(&id.modes[d.lower], 180.0), (&id.modes[d.upper], 180.9)] {
        assert_eq!(m.circ().order, 3);
        assert!(
            (m.freq_hz / f - 1.0).abs() < 2e-3,
            "{} against {f}",
            m.freq_hz
        );
        assert!((m.loss_factor - 0.08).abs() < 3e-3, "{}", m.loss_factor);
    }
    assert!(d.quadrature < 0.1, "{}", d.quadrature);
    let one = id.modes.iter().find(|m| m.circ().order == 1).unwrap();
    assert!((one.freq_hz / 140.0 - 1.0).abs() < 2e-3 && (one.loss_factor - 0.07).abs() < 3e-3);
    assert!(id.notes.iter().all(|n| !n.contains("one reference")));
}

#[test]
fn identify_command_reads_two_references_per_file() {
    use tiresweep::io::uff::{self, Dataset58, Dof, Encoding, Header};
    let (frf, ang) = doublet_two_references(0.005);
    let dir = tempfile::tempdir().unwrap();
    let mut files = Vec::new();
    for (o, a) in ang.iter().enumerate() {
        let mut bytes = Vec::new();
        for i in 0..2 {
            let h = Header {
                id_lines: Default::default(),
                response: Dof {
                    node: 100 + o as i64,
                    direction: 3,
                },
                reference: Dof {
                    node: 1 + i as i64,
                    direction: 3,
                },
            };
            let ds = Dataset58::mobility(&h, &frf.freqs_hz, frf.curve(o, i));
            bytes.extend(uff::write(&ds, Encoding::Binary).unwrap());
        }
        let path = dir.path().join(format!("r{a}.uff"));
        std::fs::write(&path, bytes).unwrap();
        files.push(path.display().to_string());
    }
    let angles: Vec<String> = ang.iter().map(|a| a.to_string()).collect();
    let angles = angles.join(",");
    let out = dir.path().join("id").display().to_string();
    let mut args: Vec<&str> = vec!["identify"];
    args.extend(files.iter().map(String::as_str));
    args.extend(["--angles", &angles, "--out", &out, "-q"]);
    let o = tiresweep(&args);
    let report = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        report.contains("24 response channel(s) x 2 reference(s)"),
        "{report}"
    );
    assert!(report.contains("participation vectors"), "{report}");
    let rows =
        tiresweep::io::measured::load_modal_table(&dir.path().join("id/modes-identified.csv"))
            .unwrap();
    let of3: Vec<_> = rows.iter().filter(|r| r.circ_order == 3).collect();
    assert_eq!(of3.len(), 2, "{rows:?}");
    assert!(
        (of3[0].freq_hz / 180.0 - 1.0).abs() < 2e-3 && (of3[1].freq_hz / 180.9 - 1.0).abs() < 2e-3,
        "{of3:?}"
    );
}
