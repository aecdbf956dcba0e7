//! Modal identification (`tiresweep::identify`) against FRFs whose modes
//! are known: closed-form modal sums, and the models' own FRFs at 24
//! angles around the circumference with 1 % complex noise.

use crate::common::rng;
use crate::fit::normal;
use num_complex::Complex64;
use rand::rngs::StdRng;
use std::f64::consts::PI;
use tiresweep::identify::{self, FrfSet, Identification, Options};
use tiresweep::model::plate::{Basis, PlateParams, PlatePoint};
use tiresweep::model::ring::{PressureForm, RingParams, RingPoints};
use tiresweep::problem::{Model, Order, PlateProblem, RingProblem};

fn same(s: &str) -> String {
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
            params: p,
            m_max: Order::Exact,
            n_max: 40,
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

fn show(id: &Identification) {
    for (r, m) in id.modes.iter().enumerate() {
        eprintln!(
            "mode {r}: {:.3} Hz eta {:.5} order {} share {:.3} ell {:.3} orient {:.1} stable {} from {}",
            m.freq_hz, m.loss_factor, m.circ.order, m.circ.share, m.circ.ellipticity, m.circ.orientation_deg,
            m.stable_orders, m.from_order
        );
    }
    for n in &id.notes {
        eprintln!("note: {n}");
    }
}

/// The identified mode nearest `f`.
fn near(id: &Identification, f: f64) -> &identify::Mode {
    id.modes
        .iter()
        .min_by(|a, b| (a.freq_hz - f).abs().total_cmp(&(b.freq_hz - f).abs()))
        .unwrap()
}

#[test]
fn identify_single_hysteretic_mode_loss_factor_exact_without_noise() {
    let freqs = grid(50.0, 300.0, 1000);
    let ang = angles(3);
    let lam = lambda(150.0, 0.05);
    let shape = |phi: f64| 1.0 + 0.5 * phi.cos();
    let frf = modal_frfs(&freqs, &ang, &[(lam, Complex64::new(0.02, 0.0), &shape)]);
    for order in [10, 20, 40] {
        let opts = Options {
            max_model_order: order,
            ..Options::default()
        };
        let id = identify::identify(&frf, &ang, &opts, &same).unwrap();
        show(&id);
        let m = near(&id, 150.0);
        eprintln!(
            "order {order}: f err {:e} eta err {:e}",
            m.freq_hz / 150.0 - 1.0,
            m.loss_factor - 0.05
        );
    }
}

#[test]
fn identify_ring_flexural_orders_1_to_7_with_noise() {
    let freqs = grid(100.0, 380.0, 1200);
    let ang = angles(24);
    let mut frf = model_frfs(ring_at(270.0), &freqs, &ang);
    add_noise(&mut frf.data, 0.01, &mut rng(19));
    let opts = Options::default();
    let t = std::time::Instant::now();
    let id = identify::identify(&frf, &ang, &opts, &same).unwrap();
    eprintln!("{:?}", t.elapsed());
    show(&id);
}

#[test]
fn identify_plate_experiment() {
    let freqs = grid(120.0, 380.0, 1200);
    let ang = angles(24);
    let mut frf = model_frfs(plate_at(0.0), &freqs, &ang);
    add_noise(&mut frf.data, 0.01, &mut rng(20));
    let id = identify::identify(&frf, &ang, &Options::default(), &same).unwrap();
    show(&id);
}

#[test]
fn identify_doublet_experiment() {
    let freqs = grid(100.0, 300.0, 1200);
    let ang = angles(24);
    for (split, seed) in [0.03, 0.02, 0.015, 0.01]
        .iter()
        .flat_map(|s| (0..4).map(move |k| (*s, k)))
    {
        let a = 10f64.to_radians();
        let c = move |phi: f64| (3.0 * (phi - a)).cos();
        let s = move |phi: f64| (3.0 * (phi - a)).sin();
        let one = |phi: f64| 0.3 * (phi).cos();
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
        add_noise(&mut frf.data, 0.01, &mut rng(21 + seed));
        let id = identify::identify(&frf, &ang, &Options::default(), &same).unwrap();
        let m: Vec<String> = id
            .modes
            .iter()
            .map(|m| format!("{:.2}/{:.4}/{}", m.freq_hz, m.loss_factor, m.circ.order))
            .collect();
        eprintln!(
            "split {split} seed {seed}: {} doublets; {}",
            id.doublets.len(),
            m.join(" ")
        );
    }
}
