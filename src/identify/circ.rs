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
//!
//! Angles over part of the circle cannot tell `cos nφ` from `sin nφ` at
//! many orders. With the drive angle `φ_d` known, a point-driven standing
//! wave is even about the drive, and the projection is onto
//! `cos n(φ − φ_d)` alone ([`Basis::Even`]): J angles then take orders up
//! to J − 1 over a half circle.
//!
//! An order above those the angles resolve shows as a lower one (for J
//! equally spaced angles, n as |n − Jk|, with the same share). The
//! projector lists the higher orders that explain a shape as well as its
//! label does ([`Projector::could_be`]); which of them it is, the data at
//! these angles cannot say.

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

/// Which harmonics a shape is projected onto.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Basis {
    /// `1, cos nφ, sin nφ`: both members of every order (any standing or
    /// travelling wave; needs angles round the circle).
    Full,
    /// `cos n(φ − φ_d)`: the standing wave even about a point drive at
    /// `drive_rad` (a half circle suffices).
    Even {
        /// The drive angle, radians.
        drive_rad: f64,
    },
}

/// The largest spread of the basis' singular values taken.
const CONDITION_MAX: f64 = 1e3;

/// The least-squares projector onto orders `0..=n_max` at the given angles.
#[derive(Debug, Clone)]
pub struct Projector {
    /// Per order n = 0..=n_max: its columns (`1`, or `cos nφ`, `sin nφ`)
    /// and their pseudo-inverse, made once for every shape.
    orders: Vec<(DMatrix<f64>, DMatrix<f64>)>,
    angles_rad: Vec<f64>,
    basis: Basis,
}

/// The columns of order `n` at the angles: one at order 0 or in the even
/// basis, two (`cos nφ`, `sin nφ`) otherwise.
fn columns(angles_rad: &[f64], n: usize, basis: Basis) -> DMatrix<f64> {
    let nf = n as f64;
    match basis {
        _ if n == 0 => DMatrix::from_element(angles_rad.len(), 1, 1.0),
        Basis::Full => DMatrix::from_fn(angles_rad.len(), 2, |r, c| {
            if c == 0 {
                (nf * angles_rad[r]).cos()
            } else {
                (nf * angles_rad[r]).sin()
            }
        }),
        Basis::Even { drive_rad } => DMatrix::from_fn(angles_rad.len(), 1, |r, _| {
            (nf * (angles_rad[r] - drive_rad)).cos()
        }),
    }
}

impl Projector {
    /// A projector for angles (radians, distinct modulo 2π) and the highest
    /// order `n_max`, or `None` when the angles cannot tell the orders
    /// apart (the basis' singular values spread by more than 1000).
    pub fn new(angles_rad: &[f64], n_max: usize, basis: Basis) -> Option<Projector> {
        let j = angles_rad.len();
        let blocks: Vec<DMatrix<f64>> =
            (0..=n_max).map(|n| columns(angles_rad, n, basis)).collect();
        let width: usize = blocks.iter().map(|b| b.ncols()).sum();
        if width > j {
            return None;
        }
        let mut all = DMatrix::<f64>::zeros(j, width);
        let mut at = 0;
        for b in &blocks {
            all.view_mut((0, at), (j, b.ncols())).copy_from(b);
            at += b.ncols();
        }
        let svd = SVD::try_new(all, false, false, f64::EPSILON, 10_000)?;
        let smax = svd.singular_values.max();
        if !(svd.singular_values.min() * CONDITION_MAX >= smax) {
            return None;
        }
        let orders = blocks
            .into_iter()
            .map(|b| {
                let pinv = b.clone().pseudo_inverse(1e-12).ok()?;
                Some((b, pinv))
            })
            .collect::<Option<Vec<_>>>()?;
        Some(Projector {
            orders,
            angles_rad: angles_rad.to_vec(),
            basis,
        })
    }

    /// The highest order `n ≤ cap` whose projector exists (0 always does).
    pub fn largest(angles_rad: &[f64], cap: usize, basis: Basis) -> usize {
        (1..=cap)
            .rev()
            .find(|&n| Projector::new(angles_rad, n, basis).is_some())
            .unwrap_or(0)
    }

    /// The highest order of the projection.
    pub fn n_max(&self) -> usize {
        self.orders.len() - 1
    }

    /// The basis.
    pub fn basis(&self) -> Basis {
        self.basis
    }

    /// The orders above [`Projector::n_max`], up to [`ALIAS_REACH`] times
    /// the number of angles, whose harmonic alone explains `shape` as well
    /// as its label's does (share within [`ALIAS_SHARE`] of it), first
    /// [`ALIAS_LIST`] of them: what a labelled mode could be instead.
    pub fn could_be(&self, shape: &[Complex64], label: &Label) -> Vec<usize> {
        let top = self.n_max();
        let reach = ALIAS_REACH * self.angles_rad.len();
        let mut out = Vec::new();
        for n in top + 1..=reach.max(top + 1) {
            let b = columns(&self.angles_rad, n, self.basis);
            let Ok(pinv) = b.clone().pseudo_inverse(1e-12) else {
                continue;
            };
            if share_of(&b, &pinv, shape) >= label.share - ALIAS_SHARE {
                out.push(n);
                if out.len() == ALIAS_LIST {
                    break;
                }
            }
        }
        out
    }

    /// The label of a shape (one value per angle).
    pub fn label(&self, shape: &[Complex64]) -> Label {
        if let Basis::Even { drive_rad } = self.basis {
            return self.label_even(shape, drive_rad);
        }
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

    /// The label in the even basis: the standing wave `c cos n(φ − φ_d)`,
    /// so the ellipticity is 0 and the orientation the drive's.
    fn label_even(&self, shape: &[Complex64], drive_rad: f64) -> Label {
        let fits: Vec<(Complex64, f64)> = self
            .orders
            .iter()
            .map(|(b, pinv)| {
                let big = shape.iter().fold(0.0_f64, |a, v| a.max(v.norm()));
                let share = share_of(b, pinv, shape);
                let re = DMatrix::from_fn(shape.len(), 1, |r, _| shape[r].re);
                let im = DMatrix::from_fn(shape.len(), 1, |r, _| shape[r].im);
                let c = if big > 0.0 {
                    Complex64::new((pinv * re)[(0, 0)], (pinv * im)[(0, 0)])
                } else {
                    Complex64::ZERO
                };
                (c, share)
            })
            .collect();
        let shares: Vec<f64> = fits.iter().map(|f| f.1).collect();
        let order = (0..shares.len())
            .max_by(|&a, &b| shares[a].total_cmp(&shares[b]))
            .unwrap_or(0);
        let (c, share) = fits[order];
        let n = order as f64;
        // c cos n(φ − φ_d) = c cos nφ_d cos nφ + c sin nφ_d sin nφ.
        let coefficients = if order == 0 {
            (c, Complex64::ZERO)
        } else {
            (c * (n * drive_rad).cos(), c * (n * drive_rad).sin())
        };
        let orientation_deg = if order == 0 {
            0.0
        } else {
            drive_rad.to_degrees().rem_euclid(180.0 / n)
        };
        Label {
            order,
            share,
            shares,
            ellipticity: 0.0,
            orientation_deg,
            coefficients,
        }
    }
}

/// The share `‖P ψ‖² / ‖ψ‖²` of the columns `b` (pseudo-inverse `pinv`).
fn share_of(b: &DMatrix<f64>, pinv: &DMatrix<f64>, shape: &[Complex64]) -> f64 {
    let big = shape.iter().fold(0.0_f64, |a, v| a.max(v.norm()));
    if !(big > 0.0) {
        return 0.0;
    }
    let rhs = DMatrix::from_fn(shape.len(), 2, |r, c| {
        let v = shape[r] / big;
        if c == 0 {
            v.re
        } else {
            v.im
        }
    });
    let total: f64 = rhs.iter().map(|v| v * v).sum();
    let fitted = b * (pinv * &rhs);
    (fitted.iter().map(|v| v * v).sum::<f64>() / total).min(1.0)
}

/// How far [`Projector::could_be`] looks: orders up to this many times the
/// number of angles.
pub const ALIAS_REACH: usize = 4;
/// A higher order whose share is within this of the label's could be it.
pub const ALIAS_SHARE: f64 = 0.05;
/// The most candidates [`Projector::could_be`] lists.
pub const ALIAS_LIST: usize = 3;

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
