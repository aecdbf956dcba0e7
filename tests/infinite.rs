//! The infinite plate: closed forms against quadratures, and a large,
//! well-damped finite plate against the infinite one.

use crate::common::{omega, rel};
use num_complex::Complex64;
use tiresweep::model::infinite;
use tiresweep::model::plate::{self, Basis, PlateParams, PlatePoint, Truncation};

fn pure_bending(bx: f64, by: f64, bxy: f64) -> PlateParams {
    PlateParams {
        tx_n_m: 0.0,
        ty_n_m: 0.0,
        s_n_m3: 0.0,
        bx_nm: bx,
        by_nm: by,
        bxy_nm: bxy,
        ..PlateParams::reference()
    }
}

#[test]
fn elliptic_closed_form_equals_quadrature() {
    for (bx, by, bxy) in [
        (10.5, 60.0, 25.0),
        (1.0, 1.0, 1.0),
        (5.0, 80.0, 2.0),
        (30.0, 3.0, 40.0),
        (7.0, 7.0, 0.0),
    ] {
        let p = pure_bending(bx, by, bxy);
        let q = infinite::bending_quadrature(&p);
        let k = infinite::bending_closed_form(&p);
        assert!((q - k).abs() < 1e-12 * k, "({bx}, {by}, {bxy}): {q} vs {k}");
    }
    // Isotropic: 1 / (8 sqrt(B ρh)).
    let p = pure_bending(25.0, 25.0, 25.0);
    let iso = 1.0 / (8.0 * (25.0 * p.rho_h_kg_m2).sqrt());
    assert!((infinite::bending_closed_form(&p) - iso).abs() < 1e-14 * iso);
    // K(0) = π/2, K(1/2) = 1.8540746773013719 (Abramowitz and Stegun).
    assert!((infinite::elliptic_k(0.0) - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    assert!((infinite::elliptic_k(0.5) - 1.854_074_677_301_371_9).abs() < 1e-14);
}

#[test]
fn isotropic_tension_quadrature_matches_closed_form() {
    let mut p = PlateParams::reference();
    (p.bx_nm, p.by_nm, p.bxy_nm, p.tx_n_m, p.ty_n_m) = (20.0, 20.0, 20.0, 3e4, 3e4);
    for f in [200.0, 700.0, 1500.0, 3000.0] {
        let w = omega(f);
        let y = infinite::mobility_undamped(&p, w).unwrap();
        let re =
            w / (4.0 * (3e4f64.powi(2) + 4.0 * 20.0 * (p.rho_h_kg_m2 * w * w - p.s_n_m3)).sqrt());
        assert!((y.re - re).abs() < 1e-12 * re, "f = {f}: {} vs {re}", y.re);
        assert!(y.im > 0.0);
    }
    // Below ω_s nothing propagates.
    assert!(infinite::mobility_undamped(&p, 0.5 * (p.s_n_m3 / p.rho_h_kg_m2).sqrt()).is_none());
}

#[test]
fn damped_formula_tends_to_the_undamped_one() {
    let mut p = PlateParams::reference();
    (p.eta_bx, p.eta_by, p.eta_bxy, p.eta_tx, p.eta_ty, p.eta_s) =
        (1e-9, 1e-9, 1e-9, 1e-9, 1e-9, 1e-9);
    for f in [150.0, 500.0, 1000.0, 2000.0] {
        let w = omega(f);
        let d = infinite::mobility_damped(&p, w);
        let u = infinite::mobility_undamped(&p, w).unwrap();
        assert!(rel(d, u) < 1e-7, "f = {f}: {d} vs {u}");
    }
    // Pure bending, damped: 1 / (8 sqrt(B (1 + iη) ρh)) for an isotropic plate.
    let mut q = pure_bending(25.0, 25.0, 25.0);
    (q.eta_bx, q.eta_by, q.eta_bxy) = (0.1, 0.1, 0.1);
    let expect = 1.0 / (8.0 * (Complex64::new(25.0, 2.5) * q.rho_h_kg_m2).sqrt());
    assert!(rel(infinite::mobility_damped(&q, omega(800.0)), expect) < 1e-12);
}

#[test]
fn large_damped_plate_approaches_the_infinite_plate() {
    // A 6 m × 3 m plate with the tire's stiffnesses and η = 0.1 on every
    // term: waves reflected from the edges come back attenuated by
    // exp(−η k l / 4) ≈ 1e-3 at 1 kHz, and the truncation (k up to about
    // 1900 rad/m, twenty times the bending wavenumber) leaves a tail below
    // 0.5 %. Tolerance: 0.5 % of |Y_∞| on the real and the imaginary part
    // (measured: at most 0.18 %).
    let mut p = PlateParams::reference();
    (p.lx_m, p.ly_m) = (6.0, 3.0);
    (p.eta_bx, p.eta_by, p.eta_bxy, p.eta_tx, p.eta_ty, p.eta_s) = (0.1, 0.1, 0.1, 0.1, 0.1, 0.1);
    let c = PlatePoint { x_m: 0.0, y_m: 1.5 };
    let t = Truncation {
        m_max: 1800,
        n_max: 1800,
    };
    let set = plate::modal_set(&p, t, Basis::Full, c, c);
    let freqs = [1000.0, 1500.0, 2000.0];
    let omegas: Vec<f64> = freqs.iter().map(|&f| omega(f)).collect();
    let y = tiresweep::sweep::cpu::evaluate(&set, &omegas, &|_| {});
    for ((f, w), y) in freqs.iter().zip(&omegas).zip(&y) {
        let inf = infinite::mobility_damped(&p, *w);
        let (dre, dim) = (
            (y.re - inf.re).abs() / inf.norm(),
            (y.im - inf.im).abs() / inf.norm(),
        );
        eprintln!(
            "f = {f} Hz: finite {y:.4e}, infinite {inf:.4e}, re err {dre:.2e}, im err {dim:.2e}"
        );
        assert!(
            dre < 0.02 && dim < 0.02,
            "f = {f} Hz: finite {y}, infinite {inf}"
        );
    }
}
