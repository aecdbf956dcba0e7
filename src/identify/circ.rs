//! The circumferential order of a mode shape from its response angles
//! (docs/model.md §11.4).
//!
//! The complex shape `ψ_j` at angles `φ_j` is fitted by least squares with
//! `c_0 + Σ_{n=1}^{N} (a_n cos nφ + b_n sin nφ)` (complex coefficients),
//! `N = ⌊(J − 1)/2⌋` for `J` distinct angles unless asked lower, refused
//! when the angles cannot tell the orders apart (the basis' singular values
//! spread by more than 1000: a partial arc, angles bunched together). The
//! share of order n is `‖P_n ψ‖² / ‖ψ‖²`, `P_n` the least-squares projection
//! onto that order's columns alone: at most 1, and for equally spaced
//! angles (orthogonal columns) the shares of all orders and the misfit sum
//! to 1. The order with the largest share labels the mode, and that share
//! is its quality. For `n ≥ 1` the pair `(a_n, b_n)` traces an ellipse in time:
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
    /// Per order n = 0..=n_max: its columns (`1`, or `cos nφ`, `sin nφ`)
    /// and their pseudo-inverse, made once for every shape.
    orders: Vec<(DMatrix<f64>, DMatrix<f64>)>,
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
        if svd.singular_values.min() < 1e-3 * smax {
            return None;
        }
        let orders = (0..=n_max)
            .map(|n| {
                let cols: Vec<usize> = if n == 0 {
                    vec![0]
                } else {
                    vec![2 * n - 1, 2 * n]
                };
                let b = DMatrix::from_fn(j, cols.len(), |r, c| basis[(r, cols[c])]);
                let pinv = b.clone().pseudo_inverse(1e-12).ok()?;
                Some((b, pinv))
            })
            .collect::<Option<Vec<_>>>()?;
        Some(Projector { orders })
    }

    /// The label of a shape (one value per angle).
    pub fn label(&self, shape: &[Complex64]) -> Label {
        let j = shape.len();
        // Scaled to magnitude 1 first: the sums of squares stay finite
        // whatever the data's units.
        let big = shape.iter().fold(0.0_f64, |a, v| a.max(v.norm()));
        let unit: Vec<Complex64> = shape
            .iter()
            .map(|v| if big > 0.0 { v / big } else { *v })
            .collect();
        let total: f64 = unit.iter().map(|v| v.norm_sqr()).sum();
        let rhs = DMatrix::from_fn(j, 2, |r, c| if c == 0 { unit[r].re } else { unit[r].im });
        // Order n alone: its one or two columns, fitted by least squares.
        let fit_order = |(n, (b, pinv)): (usize, &(DMatrix<f64>, DMatrix<f64>))| {
            let x = pinv * &rhs;
            let fitted = b * &x;
            let e: f64 = fitted.iter().map(|v| v * v).sum();
            let c = |k: usize| Complex64::new(x[(k, 0)], x[(k, 1)]) * big;
            let share = if total > 0.0 {
                (e / total).min(1.0)
            } else {
                0.0
            };
            if n == 0 {
                (c(0), Complex64::ZERO, share)
            } else {
                (c(0), c(1), share)
            }
        };
        let fits: Vec<(Complex64, Complex64, f64)> =
            self.orders.iter().enumerate().map(fit_order).collect();
        let shares: Vec<f64> = fits.iter().map(|f| f.2).collect();
        let order = (0..shares.len())
            .max_by(|&a, &b| shares[a].total_cmp(&shares[b]))
            .unwrap_or(0);
        let (a, b, share) = fits[order];
        if order == 0 {
            return Label {
                order,
                share,
                shares,
                ellipticity: 0.0,
                orientation_deg: 0.0,
                coefficients: (a, Complex64::ZERO),
            };
        }
        let (ellipticity, axis) = ellipse(a, b);
        let n = order as f64;
        let period = 180.0 / n;
        let orientation_deg = (axis.1.atan2(axis.0).to_degrees() / n).rem_euclid(period);
        Label {
            order,
            share,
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

/// The highest circumferential order the projection takes: far past what a
/// tire's modes show round the circumference (its cost grows as the cube of
/// the orders: 2,000 orders of 4,000 angles would take minutes).
pub const MAX_CIRC_ORDER: usize = 128;

/// The highest order `J` distinct angles resolve, `⌊(J − 1)/2⌋`.
pub fn resolvable(n_angles: usize) -> usize {
    n_angles.saturating_sub(1) / 2
}
