//! The circumferential order of a mode shape from its response angles
//! (docs/model.md §11.4).
//!
//! The complex shape `ψ_j` at angles `φ_j` is fitted by least squares with
//! `c_0 + Σ_{n=1}^{N} (a_n cos nφ + b_n sin nφ)` (complex coefficients),
//! `N = ⌊(J − 1)/2⌋` for `J` distinct angles unless asked lower. The share
//! of order n is `‖ψ̂_n‖² / ‖ψ‖²`, `ψ̂_n` the fitted part of that order; the
//! order with the largest share labels the mode, and that share is its
//! quality. For `n ≥ 1` the pair `(a_n, b_n)` traces an ellipse in time:
//! its axes' ratio (0 for a standing wave `cos n(φ − φ_0)`, 1 for a
//! travelling wave) is the shape's ellipticity, and its major axis the
//! standing wave's orientation `φ_0` (modulo 180°/n).

use nalgebra::{DMatrix, Matrix2, SVD};
use num_complex::Complex64;

/// The label of one shape.
#[derive(Debug, Clone, PartialEq)]
pub struct Label {
    /// The order with the largest share.
    pub order: usize,
    /// Its share, 0 to 1.
    pub share: f64,
    /// The share of every order 0..=N.
    pub shares: Vec<f64>,
    /// Minor over major axis of the order's ellipse (0: standing wave).
    pub ellipticity: f64,
    /// Orientation `φ_0` of the standing wave `cos n(φ − φ_0)`, degrees in
    /// `[0, 180/n)` (0 at order 0).
    pub orientation_deg: f64,
    /// The fitted harmonic of the labelled order, `(a_n, b_n)` (`(c_0, 0)`
    /// at order 0), for pictures.
    pub coefficients: (Complex64, Complex64),
}

/// The least-squares projector onto orders `0..=n_max` at the given angles.
#[derive(Debug, Clone)]
pub struct Projector {
    basis: DMatrix<f64>,
    pinv: DMatrix<f64>,
    n_max: usize,
}

impl Projector {
    /// A projector for angles (radians, distinct modulo 2π) and the highest
    /// order `n_max` (`2 n_max + 1 ≤` the number of angles).
    pub fn new(angles_rad: &[f64], n_max: usize) -> Option<Projector> {
        let j = angles_rad.len();
        let basis = DMatrix::from_fn(j, 2 * n_max + 1, |r, c| {
            let phi = angles_rad[r];
            match c {
                0 => 1.0,
                _ => {
                    let n = ((c + 1) / 2) as f64;
                    if c % 2 == 1 {
                        (n * phi).cos()
                    } else {
                        (n * phi).sin()
                    }
                }
            }
        });
        let svd = SVD::try_new(basis.clone(), true, true, f64::EPSILON, 10_000)?;
        let smax = svd.singular_values.max();
        if svd.singular_values.min() < 1e-9 * smax {
            return None;
        }
        let pinv = svd.pseudo_inverse(0.0).ok()?;
        Some(Projector { basis, pinv, n_max })
    }

    /// The highest order.
    pub fn n_max(&self) -> usize {
        self.n_max
    }

    /// The label of a shape (one value per angle).
    pub fn label(&self, shape: &[Complex64]) -> Label {
        let j = shape.len();
        let re = DMatrix::from_fn(j, 1, |r, _| shape[r].re);
        let im = DMatrix::from_fn(j, 1, |r, _| shape[r].im);
        let cr = &self.pinv * re;
        let ci = &self.pinv * im;
        let c = |k: usize| Complex64::new(cr[k], ci[k]);
        let total: f64 = shape.iter().map(|v| v.norm_sqr()).sum();
        let part = |cols: &[usize]| -> f64 {
            (0..j)
                .map(|r| {
                    cols.iter()
                        .map(|&k| c(k) * self.basis[(r, k)])
                        .sum::<Complex64>()
                        .norm_sqr()
                })
                .sum::<f64>()
        };
        let shares: Vec<f64> = (0..=self.n_max)
            .map(|n| {
                let e = if n == 0 {
                    part(&[0])
                } else {
                    part(&[2 * n - 1, 2 * n])
                };
                if total > 0.0 {
                    e / total
                } else {
                    0.0
                }
            })
            .collect();
        let order = (0..shares.len())
            .max_by(|&a, &b| shares[a].total_cmp(&shares[b]))
            .unwrap_or(0);
        if order == 0 {
            return Label {
                order,
                share: shares[0],
                shares,
                ellipticity: 0.0,
                orientation_deg: 0.0,
                coefficients: (c(0), Complex64::ZERO),
            };
        }
        let (a, b) = (c(2 * order - 1), c(2 * order));
        let (ellipticity, axis) = ellipse(a, b);
        let n = order as f64;
        let period = 180.0 / n;
        let orientation_deg = (axis.1.atan2(axis.0).to_degrees() / n).rem_euclid(period);
        Label {
            order,
            share: shares[order],
            shares,
            ellipticity,
            orientation_deg,
            coefficients: (a, b),
        }
    }
}

/// Axis ratio and major axis `(u_a, u_b)` of the ellipse traced by
/// `Re[(a, b) e^{iωt}]`.
fn ellipse(a: Complex64, b: Complex64) -> (f64, (f64, f64)) {
    let m = Matrix2::new(a.re, a.im, b.re, b.im);
    let svd = m.svd(true, false);
    let s = svd.singular_values;
    let (big, small, k) = if s[0] >= s[1] {
        (s[0], s[1], 0)
    } else {
        (s[1], s[0], 1)
    };
    let ratio = if big > 0.0 { small / big } else { 0.0 };
    let u = svd.u.map(|u| (u[(0, k)], u[(1, k)])).unwrap_or((1.0, 0.0));
    (ratio, u)
}

/// The highest order `J` distinct angles resolve, `⌊(J − 1)/2⌋`.
pub fn resolvable(n_angles: usize) -> usize {
    n_angles.saturating_sub(1) / 2
}
