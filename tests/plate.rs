//! Plate model: eigenvalues, closed forms, reciprocity, invariance, basis.

use crate::common::{omega, random_plate, rel, rng};
use num_complex::Complex64;
use rand::Rng;
use std::f64::consts::PI;
use tiresweep::model::plate::{self, Basis, PlateParams, PlatePoint, Truncation};
use tiresweep::sweep::cpu;

fn eval(set: &tiresweep::modal::ModalSet, freqs_hz: &[f64]) -> Vec<Complex64> {
    let omegas: Vec<f64> = freqs_hz.iter().map(|&f| omega(f)).collect();
    cpu::evaluate(set, &omegas, &|_| {})
}

#[test]
fn eigenvalue_matches_closed_form_for_random_parameters() {
    let mut r = rng(1);
    for _ in 0..50 {
        let p = random_plate(&mut r);
        let m = r.gen_range(0..300usize);
        let n = r.gen_range(1..40usize);
        let km = 2.0 * PI * m as f64 / p.lx_m;
        let kn = PI * n as f64 / p.ly_m;
        let c = |x: f64, eta: f64| Complex64::new(x, x * eta);
        let expect = (c(p.tx_n_m, p.eta_tx) * km.powi(2)
            + c(p.ty_n_m, p.eta_ty) * kn.powi(2)
            + c(p.bx_nm, p.eta_bx) * km.powi(4)
            + c(2.0 * p.bxy_nm, p.eta_bxy) * (km * kn).powi(2)
            + c(p.by_nm, p.eta_by) * kn.powi(4)
            + c(p.s_n_m3, p.eta_s))
            / p.rho_h_kg_m2;
        let got = p.eigenvalue(m, n);
        assert!(
            rel(got, expect) < 1e-14,
            "(m, n) = ({m}, {n}): {got} vs {expect}"
        );
    }
}

#[test]
fn one_mode_truncation_is_the_one_term_closed_form() {
    let p = PlateParams::reference();
    let pt = PlatePoint {
        x_m: 0.3,
        y_m: 0.07,
    };
    let set = plate::modal_set(&p, Truncation { m_max: 0, n_max: 1 }, Basis::Full, pt, pt);
    assert_eq!(set.len(), 1);
    let k1 = PI / p.ly_m;
    for f in [0.0, 50.0, 136.5, 400.0, 1999.0] {
        let w = omega(f);
        let lambda = p.eigenvalue(0, 1);
        // m = 0 shape sin(k_1 y) with modal mass ρh l_x l_y / 2.
        let expect = Complex64::new(0.0, w) * (k1 * pt.y_m).sin().powi(2)
            / (p.rho_h_kg_m2 * p.lx_m * p.ly_m / 2.0)
            / (lambda - w * w);
        let got = eval(&set, &[f])[0];
        if f == 0.0 {
            assert_eq!(got, Complex64::new(0.0, 0.0));
        } else {
            assert!(rel(got, expect) < 1e-13, "f = {f}: {got} vs {expect}");
        }
    }
}

#[test]
fn transfer_mobility_is_reciprocal() {
    let mut r = rng(2);
    let freqs: Vec<f64> = (0..64).map(|i| 10.0 + 31.0 * i as f64).collect();
    for basis in [Basis::Full, Basis::Cos] {
        for _ in 0..10 {
            let p = random_plate(&mut r);
            let a = PlatePoint {
                x_m: r.gen_range(0.0..p.lx_m),
                y_m: r.gen_range(0.0..p.ly_m),
            };
            let b = PlatePoint {
                x_m: r.gen_range(0.0..p.lx_m),
                y_m: r.gen_range(0.0..p.ly_m),
            };
            let t = Truncation {
                m_max: 120,
                n_max: 12,
            };
            let ab = eval(&plate::modal_set(&p, t, basis, a, b), &freqs);
            let ba = eval(&plate::modal_set(&p, t, basis, b, a), &freqs);
            for (x, y) in ab.iter().zip(&ba) {
                assert!(
                    (x - y).norm() <= 1e-13 * x.norm().max(1e-12),
                    "{basis:?}: {x} vs {y}"
                );
            }
        }
    }
}

#[test]
fn full_basis_is_rotation_invariant() {
    let mut r = rng(3);
    let freqs: Vec<f64> = (0..64).map(|i| 5.0 + 30.0 * i as f64).collect();
    for _ in 0..10 {
        let p = random_plate(&mut r);
        let a = PlatePoint {
            x_m: r.gen_range(0.0..p.lx_m),
            y_m: r.gen_range(0.0..p.ly_m),
        };
        let b = PlatePoint {
            x_m: r.gen_range(0.0..p.lx_m),
            y_m: r.gen_range(0.0..p.ly_m),
        };
        let dx = r.gen_range(-3.0..3.0);
        let shift = |q: PlatePoint| PlatePoint {
            x_m: q.x_m + dx,
            y_m: q.y_m,
        };
        let t = Truncation {
            m_max: 150,
            n_max: 9,
        };
        let y0 = eval(&plate::modal_set(&p, t, Basis::Full, a, b), &freqs);
        let y1 = eval(
            &plate::modal_set(&p, t, Basis::Full, shift(a), shift(b)),
            &freqs,
        );
        for (x, y) in y0.iter().zip(&y1) {
            // Shifting changes the arguments of cos(k_m (x − x0)) only by
            // rounding: a few ulps of k_m l_x.
            assert!((x - y).norm() <= 1e-10 * x.norm().max(1e-12), "{x} vs {y}");
        }
        // The cosine basis is not invariant (unless a and b are special).
        let c0 = eval(&plate::modal_set(&p, t, Basis::Cos, a, b), &freqs);
        let c1 = eval(
            &plate::modal_set(&p, t, Basis::Cos, shift(a), shift(b)),
            &freqs,
        );
        let diff: f64 = c0
            .iter()
            .zip(&c1)
            .map(|(x, y)| (x - y).norm())
            .fold(0.0, f64::max);
        assert!(diff > 1e-6 * c0.iter().map(|x| x.norm()).fold(0.0, f64::max));
    }
}

#[test]
fn cos_basis_equals_full_basis_on_x_zero() {
    let mut r = rng(4);
    let freqs: Vec<f64> = (0..128).map(|i| 15.7 * i as f64).collect();
    for _ in 0..10 {
        let p = random_plate(&mut r);
        let a = PlatePoint {
            x_m: 0.0,
            y_m: r.gen_range(0.0..p.ly_m),
        };
        let b = PlatePoint {
            x_m: 0.0,
            y_m: r.gen_range(0.0..p.ly_m),
        };
        let t = Truncation {
            m_max: 200,
            n_max: 10,
        };
        let full = plate::modal_set(&p, t, Basis::Full, a, b);
        let cos = plate::modal_set(&p, t, Basis::Cos, a, b);
        assert_eq!(full, cos);
        let _ = eval(&full, &freqs);
    }
}

#[test]
fn cpu_backend_matches_the_written_double_sum() {
    // docs/model.md §2 evaluated term by term (both members of each pair
    // written out) against the modal set through the vectorised backend.
    let mut r = rng(5);
    for basis in [Basis::Full, Basis::Cos] {
        let p = random_plate(&mut r);
        let a = PlatePoint {
            x_m: 0.21,
            y_m: 0.3 * p.ly_m,
        };
        let b = PlatePoint {
            x_m: 0.77,
            y_m: 0.6 * p.ly_m,
        };
        let t = Truncation {
            m_max: 333,
            n_max: 7,
        };
        let freqs: Vec<f64> = (0..97).map(|i| 21.0 * i as f64).collect();
        let set = plate::modal_set(&p, t, basis, a, b);
        let got = eval(&set, &freqs);
        for (f, y) in freqs.iter().zip(&got) {
            let expect = plate::mobility_direct(&p, t, basis, a, b, omega(*f));
            // A transfer mobility cancels: judge against Σ |terms|.
            let scale = set.abs_term_sum(omega(*f));
            assert!(
                (y - expect).norm() <= 1e-12 * scale,
                "f = {f}: {y} vs {expect}"
            );
        }
    }
}

#[test]
fn point_mobility_converges_with_truncation() {
    let p = PlateParams::reference();
    let c = PlatePoint {
        x_m: 0.0,
        y_m: p.ly_m / 2.0,
    };
    let freqs: Vec<f64> = (1..=200).map(|i| 10.0 * i as f64).collect();
    let mut prev: Option<Vec<Complex64>> = None;
    let mut last_change = f64::INFINITY;
    for (m, n) in [(25, 3), (50, 6), (100, 12), (200, 24), (400, 48), (800, 96)] {
        let y = eval(
            &plate::modal_set(&p, Truncation { m_max: m, n_max: n }, Basis::Full, c, c),
            &freqs,
        );
        if let Some(prev) = prev {
            let change = y
                .iter()
                .zip(&prev)
                .map(|(a, b)| (a - b).norm() / a.norm())
                .fold(0.0, f64::max);
            assert!(
                change < 0.75 * last_change,
                "(M, N) = ({m}, {n}): change {change} vs previous {last_change}"
            );
            last_change = change;
        }
        prev = Some(y);
    }
    assert!(last_change < 0.01, "last change {last_change}");
}

#[test]
fn centre_point_does_not_see_even_transverse_orders() {
    let p = PlateParams::reference();
    let c = PlatePoint {
        x_m: 0.0,
        y_m: p.ly_m / 2.0,
    };
    let set = plate::modal_set(
        &p,
        Truncation {
            m_max: 10,
            n_max: 4,
        },
        Basis::Full,
        c,
        c,
    );
    for n in [2usize, 4] {
        for m in 0..=10 {
            let r = set.residue((n - 1) * 11 + m);
            assert!(r.norm() < 1e-14, "n = {n}, m = {m}: residue {r}");
        }
    }
    // Cut-on of n = 2 is near 400 Hz for the reference tire (docs/model.md §4).
    let f2 = p.cut_on_rad_s(2) / (2.0 * PI);
    assert!((350.0..450.0).contains(&f2), "n = 2 cut-on {f2} Hz");
}

#[test]
fn reduced_trig_is_exact_at_nodes_and_agrees_elsewhere() {
    use tiresweep::model::{cos_pi, sin_pi};
    for k in -50..50 {
        assert_eq!(sin_pi(k as f64), 0.0);
        assert_eq!(cos_pi(k as f64 + 0.5), 0.0);
        assert_eq!(cos_pi(k as f64).abs(), 1.0);
    }
    let mut r = rng(9);
    for _ in 0..10_000 {
        let t: f64 = r.gen_range(-100.0..100.0);
        assert!((sin_pi(t) - (PI * t).sin()).abs() < 1e-13, "{t}");
        assert!((cos_pi(t) - (PI * t).cos()).abs() < 1e-13, "{t}");
    }
}
