//! Ring model: modal form against the direct inverse, inextensional limit,
//! rigid translation, symmetry of S_n from the equations of motion.

use crate::common::{omega, rel, rng};
use num_complex::Complex64;
use rand::Rng;
use tiresweep::model::ring::{self, Branch, PressureForm, RingParams, RingPoints};

type C = Complex64;

fn forms() -> [PressureForm; 2] {
    [PressureForm::Prestress, PressureForm::Follower]
}

/// The residual of docs/model.md §3's equations of motion (prestress form)
/// for `u_3 = W cos nθ`, `u_θ = V sin nθ`, static (ω = 0), at angle θ:
/// derivatives taken as `d^k/dθ^k cos(nθ) = n^k cos(nθ + kπ/2)`.
fn operator(p: &RingParams, n: usize, w: f64, v: f64, theta: f64) -> (C, C) {
    let nf = n as f64;
    let hp = std::f64::consts::FRAC_PI_2;
    let u3 = |k: i32| w * nf.powi(k) * (nf * theta + k as f64 * hp).cos();
    let ut = |k: i32| v * nf.powi(k) * (nf * theta + k as f64 * hp).sin();
    let a = p.a_m;
    let dd = C::new(p.d_nm, p.d_nm * p.eta_d) / a.powi(4);
    let kk = C::new(p.k_n_m, p.k_n_m * p.eta_k) / (a * a);
    let pp = C::new(p.p0_pa, p.p0_pa * p.eta_p0) / a;
    let kr = C::new(p.kr_n_m3, p.kr_n_m3 * p.eta_kr);
    let kt = C::new(p.ktheta_n_m3, p.ktheta_n_m3 * p.eta_ktheta);
    let tangential = dd * (u3(3) - ut(2)) - kk * (ut(2) + u3(1)) - pp * (2.0 * u3(1) + ut(2))
        + (pp + kt) * ut(0);
    let radial = dd * (u3(4) - ut(3))
        + kk * (u3(0) + ut(1))
        + pp * (2.0 * ut(1) - u3(2))
        + (pp + kr) * u3(0);
    (radial, tangential)
}

#[test]
fn stiffness_matrix_follows_from_the_equations_of_motion_and_is_symmetric() {
    let p = RingParams::reference();
    let theta = 0.3719;
    for n in 1..30 {
        let nf = n as f64;
        let (c, s) = ((nf * theta).cos(), (nf * theta).sin());
        let (r_w, t_w) = operator(&p, n, 1.0, 0.0, theta);
        let (r_v, t_v) = operator(&p, n, 0.0, 1.0, theta);
        // Radial residual ∝ cos nθ, tangential ∝ sin nθ.
        let from_eom = [r_w / c, r_v / c, t_w / s, t_v / s]; // S11, S12, S21, S22
        let [s11, s12, s22] = ring::stiffness(&p, PressureForm::Prestress, n);
        for (got, want) in [
            (s11, from_eom[0]),
            (s12, from_eom[1]),
            (s12, from_eom[2]),
            (s22, from_eom[3]),
        ] {
            assert!(rel(got, want) < 1e-9, "n = {n}: {got} vs {want}");
        }
        assert!(
            rel(from_eom[1], from_eom[2]) < 1e-9,
            "n = {n}: S12 {} vs S21 {}",
            from_eom[1],
            from_eom[2]
        );
    }
}

#[test]
fn determinant_without_cancellation_equals_the_plain_one() {
    let mut r = rng(11);
    for form in forms() {
        for _ in 0..20 {
            let mut p = RingParams::reference();
            p.kr_n_m3 *= r.gen_range(0.1..10.0);
            p.ktheta_n_m3 *= r.gen_range(0.1..10.0);
            p.p0_pa *= r.gen_range(0.1..3.0);
            p.eta_p0 = r.gen_range(0.0..0.1);
            let n = r.gen_range(0..60);
            let [a, b, c] = ring::stiffness(&p, form, n);
            let plain = a * c - b * b;
            let got = ring::determinant(&p, form, n);
            // The plain form loses up to (S11 S22)/det digits.
            let cond = (a * c).norm() / plain.norm();
            assert!(
                rel(got, plain) < 1e-15 * cond.max(1.0) * 8.0,
                "{form:?} n = {n}: {got} vs {plain}"
            );
        }
    }
}

#[test]
fn modal_form_equals_direct_inverse() {
    let p = RingParams::reference();
    let pts = RingPoints {
        drive_rad: 1.5 * std::f64::consts::PI,
        resp_rad: 0.4,
    };
    let mut worst: f64 = 0.0;
    for form in forms() {
        for n in 0..=100 {
            let modes = ring::eigenpairs(&p, form, n);
            for i in 0..400 {
                let w = omega(5.0 * i as f64 + 0.5);
                let g_modal: C = modes
                    .iter()
                    .map(|m| m.vector[0] * m.vector[0] / (p.rho_h_kg_m2 * (m.eigenvalue - w * w)))
                    .sum();
                let g = ring::g_inverse(&p, form, n, w);
                worst = worst.max(rel(g_modal, g));
            }
        }
        // And the whole mobility, through the modal set and the backend.
        let set = ring::modal_set(&p, form, 100, pts);
        let omegas: Vec<f64> = (0..400).map(|i| omega(5.0 * i as f64)).collect();
        let y = tiresweep::sweep::cpu::evaluate(&set, &omegas, &|_| {});
        for (w, y) in omegas.iter().zip(&y).skip(1) {
            let direct = ring::mobility_direct(&p, form, 100, pts, *w);
            let scale = set.abs_term_sum(*w);
            assert!(
                (y - direct).norm() < 1e-12 * scale,
                "{form:?} ω = {w}: {y} vs {direct}"
            );
        }
    }
    assert!(worst < 1e-12, "worst relative difference of G_n {worst}");
}

#[test]
fn eigenvectors_are_normalised_and_satisfy_the_eigenproblem() {
    let p = RingParams::reference();
    for form in forms() {
        for n in 0..50 {
            let [s11, s12, s22] = ring::stiffness(&p, form, n);
            for m in ring::eigenpairs(&p, form, n) {
                let [a, b] = m.vector;
                assert!((a * a + b * b - 1.0).norm() < 1e-12);
                let lam = m.eigenvalue * p.rho_h_kg_m2;
                let r0 = (s11 - lam) * a + s12 * b;
                let r1 = s12 * a + (s22 - lam) * b;
                let scale = s11.norm() + s22.norm() + s12.norm();
                assert!(
                    r0.norm() < 1e-12 * scale && r1.norm() < 1e-12 * scale,
                    "{form:?} n = {n}"
                );
            }
        }
    }
}

#[test]
fn stiff_membrane_gives_the_inextensional_formula() {
    for form in forms() {
        let mut p = RingParams::reference();
        p.k_n_m = 1e15;
        (p.eta_d, p.eta_k, p.eta_kr, p.eta_ktheta, p.eta_p0) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for n in 1..=40 {
            let modes = ring::eigenpairs(&p, form, n);
            assert_eq!(modes[0].branch, Branch::Flexural);
            let expect = ring::inextensional_eigenvalue(&p, form, n);
            let got = modes[0].eigenvalue.re;
            assert!(
                (got - expect).abs() < 1e-6 * expect,
                "{form:?} n = {n}: {got} vs {expect}"
            );
            // V = −W/n for the inextensional mode.
            let ratio = modes[0].vector[1] / modes[0].vector[0];
            assert!(
                (ratio + 1.0 / n as f64).norm() < 1e-6,
                "{form:?} n = {n}: V/W = {ratio}"
            );
        }
    }
}

#[test]
fn no_foundation_makes_n1_a_rigid_translation() {
    for form in forms() {
        let mut p = RingParams::reference();
        p.kr_n_m3 = 0.0;
        p.ktheta_n_m3 = 0.0;
        let modes = ring::eigenpairs(&p, form, 1);
        let flex = modes[0].eigenvalue;
        let ext = modes[1].eigenvalue;
        assert!(
            flex.norm() < 1e-12 * ext.norm(),
            "{form:?}: Λ_flex = {flex}, Λ_ext = {ext}"
        );
        // Rigid translation: |W| = |V| (u_r = cos θ, u_θ = −sin θ).
        let [w, v] = modes[0].vector;
        assert!((w + v).norm() < 1e-9, "{form:?}: W = {w}, V = {v}");
    }
}

#[test]
fn reference_flexural_modes_lie_between_140_and_355_hz() {
    let p = RingParams::reference();
    for n in 1..=7 {
        let m = ring::eigenpairs(&p, PressureForm::Prestress, n)[0];
        let (f, eta) = tiresweep::model::freq_and_loss(m.eigenvalue);
        assert!((140.0..=355.0).contains(&f), "n = {n}: {f} Hz");
        assert!((0.05..0.15).contains(&eta), "n = {n}: η = {eta}");
    }
}

#[test]
fn n0_branches_are_rotation_and_breathing_and_rotation_is_not_excited() {
    let p = RingParams::reference();
    let modes = ring::eigenpairs(&p, PressureForm::Prestress, 0);
    let rot = modes.iter().find(|m| m.branch == Branch::Rotation).unwrap();
    let br = modes
        .iter()
        .find(|m| m.branch == Branch::Breathing)
        .unwrap();
    // Rotation on k_θ (plus the pressure term): Λ = (p0/a + k_θ*)/ρh.
    let expect = C::new(
        p.p0_pa / p.a_m + p.ktheta_n_m3,
        p.ktheta_n_m3 * p.eta_ktheta,
    ) / p.rho_h_kg_m2;
    assert!(rel(rot.eigenvalue, expect) < 1e-14);
    assert!(rot.vector[0].norm() == 0.0);
    assert!(br.vector[1].norm() == 0.0);
    let set = ring::modal_set(
        &p,
        PressureForm::Prestress,
        3,
        RingPoints {
            drive_rad: 0.0,
            resp_rad: 0.0,
        },
    );
    let rot_index = modes
        .iter()
        .position(|m| m.branch == Branch::Rotation)
        .unwrap();
    assert_eq!(set.residue(rot_index), C::new(0.0, 0.0));
}

#[test]
fn ring_mobility_is_reciprocal() {
    let p = RingParams::reference();
    let a = RingPoints {
        drive_rad: 4.71,
        resp_rad: 0.9,
    };
    let b = RingPoints {
        drive_rad: 0.9,
        resp_rad: 4.71,
    };
    for form in forms() {
        for i in 1..100 {
            let w = omega(20.0 * i as f64);
            let ya = ring::modal_set(&p, form, 80, a).mobility(w);
            let yb = ring::modal_set(&p, form, 80, b).mobility(w);
            assert!(rel(ya, yb) < 1e-13);
        }
    }
}
