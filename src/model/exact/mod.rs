//! Exact sums over the circumferential order (docs/model.md §6): both models
//! summed in closed form over every circumferential order, no truncation.
//!
//! The one identity needed: for a period `L`, `k_m = 2π m / L`,
//! `0 ≤ ξ < L` and complex `u` off the lattice `{k_m²}`,
//!
//! ```text
//! g(u, ξ) = Σ_{m∈Z} e^{i k_m ξ} / (k_m² − u)
//!         = (i L / 2κ) (e^{iκξ} + e^{iκ(L−ξ)}) / (1 − e^{iκL}),   κ = √u, Im κ > 0,
//! ```
//!
//! the infinite line's Green's function plus its periodic images summed as a
//! geometric series. Every exponential is bounded by 1 in modulus, so the
//! form is stable for strongly evanescent orders (large `Im κ`); the
//! denominator is `−expm1(iκL)`, accurate for small `|κL|` and near the
//! lattice points (an undamped resonance), where `1 − e^{iκL}` cancels.
//!
//! A series `Σ_{m∈Z} e^{i k_m ξ} N(k_m²) / D(k_m²)` with polynomials
//! `deg N < deg D = d`, `D(u) = lead Π_j (u − u_j)`, is by partial fractions
//!
//! ```text
//! Σ_j N(u_j) g(u_j, ξ) / (lead Π_{k≠j} (u_j − u_k)) = (N g)[u_1, …, u_d] / lead,
//! ```
//!
//! the divided difference of `F(u) = N(u) g(u, ξ)` over the roots. Where two
//! (or three) roots nearly coincide, the divided difference is evaluated in
//! its confluent (derivative) form, so close roots lose no precision.
//!
//! **Plate**, order n: `ρh (Λ_mn − ω²) = P_n(k_m²)` with
//! `P_n(u) = B̃x u² + (T̃x + 2 B̃xy k_n²) u + (T̃y k_n² + B̃y k_n⁴ + s̃ − ρh ω²)`;
//! `ε_m cos(k_m ξ)` over m ≥ 0 is the sum over m ∈ Z, so
//! `Y = (2iω / (l_x l_y)) Σ_n sin(k_n y) sin(k_n y0) S_n(x − x0)` with
//! `S_n(ξ) = Σ_{m∈Z} e^{i k_m ξ} / P_n(k_m²)`. The cosine basis is the
//! average of `S_n(x − x0)` and `S_n(x + x0)`. `B̃x = 0` makes `P_n` linear
//! (one root).
//!
//! **Ring**: `G_n = (S22 − ρhω²) / det(S_n − ρhω² I)` is rational in `u = n²`
//! (numerator linear, determinant cubic, expanded here with the cancelling
//! terms removed analytically), and
//! `Y = (iω / 2πab) Σ_{n∈Z} G_n e^{in(θ−θ*)}` with `L = 2π`.
//!
//! Roots: the quadratic in its cancellation-free form (`q = −(b + s)/2`,
//! `u_1 = q/a`, `u_2 = c/q`, and `a (u_1 − u_2) = −s`); the cubic by
//! Cardano's formula followed by Newton steps on the undeflated polynomial
//! (tested against cubics with known roots). Without damping the lattice
//! points are poles: a root on one is reported as an undamped resonance, never
//! as a silent NaN.

mod blocks;
pub mod lanes;
mod tail;

pub use tail::{plate_converged, Convergence, TailSums, N_CAP};

pub use blocks::Isa;

/// Lanes per chunk of the vector paths: blocks of bins handed to them are
/// best a multiple of this.
pub const LANES: usize = blocks::W;

use super::damped;
use super::plate::{Basis, PlateParams, PlatePoint};
use super::ring::{PressureForm, RingParams, RingPoints};
use crate::error::{self, Result};
use num_complex::Complex64;
use std::f64::consts::PI;

type C = Complex64;

const ZERO: C = C::new(0.0, 0.0);
const ONE: C = C::new(1.0, 0.0);
const I: C = C::new(0.0, 1.0);

/// Two roots closer than this fraction of the scale on which `g` varies are
/// treated as confluent: the neglected term of the derivative form is then
/// about `1e-10` of the sum, and the direct difference would lose no more
/// than `ε / 1e-5 ≈ 2e-11`.
const CONFLUENT: f64 = 1e-5;

/// `g(u, ξ)` and its first two derivatives in u.
#[derive(Debug, Clone, Copy)]
pub struct Green {
    /// `g`.
    pub g: C,
    /// `∂g/∂u`.
    pub dg: C,
    /// `∂²g/∂u²`.
    pub d2g: C,
}

/// The lattice point `k_m²` of period `period` nearest to `u`, and that
/// order m.
fn nearest_lattice(u: C, period: f64) -> (u64, f64) {
    let k = u.re.max(0.0).sqrt();
    let m = (k * period / (2.0 * PI)).round();
    let km = 2.0 * PI * m / period;
    (m as u64, km * km)
}

/// `e^{z} − 1`, accurate for small `|z|`.
fn expm1(z: C) -> C {
    let (x, y) = (z.re, z.im);
    let s = (0.5 * y).sin();
    C::new(x.exp_m1() * y.cos() - 2.0 * s * s, x.exp() * y.sin())
}

/// The exponentials of `g(u, ξ)`: `κ`, `ξ` reduced modulo the period,
/// `e^{iκξ}`, `e^{iκ(L−ξ)}`, `q = e^{iκL}` and `D = 1 − q`. `None` where `u`
/// lies on a lattice point (an undamped resonance), to working precision.
struct Parts {
    kappa: C,
    xi: f64,
    e1: C,
    e2: C,
    q: C,
    d: C,
}

fn parts(u: C, xi: f64, l: f64) -> Option<Parts> {
    let xi = reduce(xi, l);
    let mut kappa = lanes::sqrt(u);
    if kappa.im < 0.0 || (kappa.im == 0.0 && kappa.re < 0.0) {
        kappa = -kappa;
    }
    let e1 = if xi == 0.0 {
        ONE
    } else {
        (I * kappa * xi).exp()
    };
    let e2 = (I * kappa * (l - xi)).exp();
    // q = e^{iκξ} e^{iκ(L−ξ)}; D = 1 − q by expm1 (its real part as
    // `expm1(−Im κL) cos(Re κL) − 2 sin²(Re κL / 2)`), free of the
    // cancellation `1 − q` suffers near a lattice point.
    let q = e1 * e2;
    let kl = kappa * l;
    let d = -expm1(I * kl);
    // 1 − e^{iκL} vanishes on the lattice. Within 1e-10 of a lattice point
    // (relative to κL) the sum is dominated by one undamped pole whose
    // position f64 rounding alone moves by more than the distance: that is a
    // resonance on the bin, not a number.
    if kappa.norm() == 0.0 || d.norm() <= 1e-10 * (kl.norm() + 1.0) {
        return None;
    }
    Some(Parts {
        kappa,
        xi,
        e1,
        e2,
        q,
        d,
    })
}

/// `g(u, ξ)`, `ξ` reduced modulo the period first; `None` on a lattice
/// point.
pub fn green_value(u: C, xi: f64, period: f64) -> Option<C> {
    let p = parts(u, xi, period)?;
    Some(I * (0.5 * period) * (p.e1 + p.e2) / (p.d * p.kappa))
}

/// `g(u, ξ)` with its u-derivatives (for the confluent form of close
/// roots), `ξ` reduced modulo the period first; `None` on a lattice point.
pub fn green(u: C, xi: f64, period: f64) -> Option<Green> {
    let l = period;
    let Parts {
        kappa,
        xi,
        e1,
        e2,
        q,
        d,
    } = parts(u, xi, l)?;
    let n0 = e1 + e2;
    let n1 = I * (e1 * xi + e2 * (l - xi));
    let n2 = -(e1 * (xi * xi) + e2 * ((l - xi) * (l - xi)));
    let d1 = -I * l * q;
    let d2 = q * (l * l);
    let h0 = n0 / d;
    let h1 = (n1 - h0 * d1) / d;
    let h2 = (n2 - h1 * d1 * 2.0 - h0 * d2) / d;
    let c = I * (0.5 * l);
    let g0 = c * h0 / kappa;
    let g1 = c * (h1 / kappa - h0 / (kappa * kappa));
    let g2 = c * (h2 / kappa - h1 * 2.0 / (kappa * kappa) + h0 * 2.0 / (kappa * kappa * kappa));
    Some(Green {
        g: g0,
        dg: g1 / (2.0 * kappa),
        d2g: (g2 - g1 / kappa) / (4.0 * kappa * kappa),
    })
}

/// The scale over which `g(·, ξ)` changes by order one near `u`: the
/// smaller of the distance to the nearest lattice point and
/// `|u| / (1 + |κ| L)`.
fn green_scale(u: C, period: f64) -> f64 {
    let (_, lat) = nearest_lattice(u, period);
    let by_size = u.norm() / (1.0 + u.norm().sqrt() * period);
    (u - lat).norm().min(by_size)
}

/// `F(u) = N(u) g(u, ξ)` and its derivatives, with `N` given by ascending
/// coefficients (degree at most 1).
fn f_values(num: &[C], gr: Green, u: C) -> [C; 3] {
    let (n0, n1) = match num {
        [a] => (*a, ZERO),
        [a, b] => (*a + *b * u, *b),
        _ => unreachable!("numerators here are of degree 0 or 1"),
    };
    [
        n0 * gr.g,
        n1 * gr.g + n0 * gr.dg,
        n1 * gr.dg * 2.0 + n0 * gr.d2g,
    ]
}

/// Why an exact sum could not be formed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ExactFailure {
    /// A root lies on a lattice point: an undamped resonance of this
    /// circumferential order.
    Resonance {
        /// The circumferential order m (plate) or n (ring).
        order: u64,
    },
    /// The polynomial degenerates (every coefficient zero).
    Degenerate,
}

/// `Σ_{m∈Z} e^{i k_m ξ} N(k_m²) / D(k_m²)` for a denominator `D` of degree
/// one to three with the given roots and a numerator of lower degree (both
/// by ascending coefficients).
///
/// A lattice point that is a root of `D` to working precision (checked on
/// `D` itself, so a double root such as a rigid-body mode is caught however
/// its computed roots split) is an undamped resonance.
pub fn rational_lattice_sum(
    num: &[C],
    den: &[C],
    roots: &[C],
    xi: f64,
    period: f64,
) -> std::result::Result<C, ExactFailure> {
    let lead = *den.last().ok_or(ExactFailure::Degenerate)?;
    for &r in roots {
        let (order, v) = nearest_lattice(r, period);
        // Only a root within rounding of a lattice point can be one.
        if (r - v).norm() > 1e-6 * v.abs().max(r.norm()) {
            continue;
        }
        let (mut val, mut size, mut pow) = (ZERO, 0.0, 1.0);
        for c in den {
            val += c * pow;
            size += c.norm() * pow;
            pow *= v;
        }
        if val.norm() <= 64.0 * f64::EPSILON * size {
            return Err(ExactFailure::Resonance { order });
        }
    }
    let resonance = |u: C| ExactFailure::Resonance {
        order: nearest_lattice(u, period).0,
    };
    // F = N g and, where roots are confluent, its derivatives.
    let eval = |u: C| -> std::result::Result<[C; 3], ExactFailure> {
        green(u, xi, period)
            .map(|gr| f_values(num, gr, u))
            .ok_or_else(|| resonance(u))
    };
    let eval0 = |u: C| -> std::result::Result<C, ExactFailure> {
        let n = match num {
            [a] => *a,
            [a, b] => *a + *b * u,
            _ => return Err(ExactFailure::Degenerate),
        };
        green_value(u, xi, period)
            .map(|g| n * g)
            .ok_or_else(|| resonance(u))
    };
    let close = |a: C, b: C| -> bool {
        let mid = (a + b) * 0.5;
        let gap = (a - b).norm();
        // green_scale(mid) ≤ |mid|: most pairs are decided without it.
        gap <= CONFLUENT * mid.norm() && gap <= CONFLUENT * green_scale(mid, period)
    };
    // First divided difference F[a, b].
    let dd2 = |a: C, b: C| -> std::result::Result<C, ExactFailure> {
        if close(a, b) {
            Ok(eval((a + b) * 0.5)?[1])
        } else {
            Ok((eval0(a)? - eval0(b)?) / (a - b))
        }
    };
    let sum = match *roots {
        [u1] => eval0(u1)?,
        [u1, u2] => dd2(u1, u2)?,
        [u1, u2, u3] => {
            let (c12, c13, c23) = (close(u1, u2), close(u1, u3), close(u2, u3));
            // Two of the three pairs close: all three together.
            if [c12, c13, c23].iter().filter(|&&c| c).count() >= 2 {
                // All three together: F[a, b, c] ≈ F''(mean) / 2.
                eval((u1 + u2 + u3) / 3.0)?[2] * 0.5
            } else {
                // Order so that any close pair comes first and the third root
                // is far from both: F[a, b, c] = (F[a, b] − F[b, c]) / (a − c).
                let (a, b, c) = if c13 {
                    (u1, u3, u2)
                } else if c23 {
                    (u2, u3, u1)
                } else {
                    (u1, u2, u3)
                };
                (dd2(a, b)? - dd2(b, c)?) / (a - c)
            }
        }
        _ => return Err(ExactFailure::Degenerate),
    };
    Ok(sum / lead)
}

/// The roots of `a u² + b u + c` (one root where `a = 0`), in the
/// cancellation-free form.
pub fn quadratic_roots(a: C, b: C, c: C) -> std::result::Result<Vec<C>, ExactFailure> {
    if a == ZERO {
        if b == ZERO {
            return Err(ExactFailure::Degenerate);
        }
        return Ok(vec![-c / b]);
    }
    // The same operations as the vector path's lanes (blocks::plate_lane).
    let mut s = lanes::sqrt(b * b - a * c * 4.0);
    if b.re * s.re + b.im * s.im < 0.0 {
        s = -s;
    }
    let q = -(b + s) * 0.5;
    if q == ZERO {
        // b = 0 and c = 0: a double root at 0.
        return Ok(vec![ZERO, ZERO]);
    }
    Ok(vec![lanes::div(q, a), lanes::div(c, q)])
}

/// The three roots of `c3 u³ + c2 u² + c1 u + c0` (`c3 ≠ 0`): Cardano's
/// formula, then Newton steps on the original polynomial.
pub fn cubic_roots(c3: C, c2: C, c1: C, c0: C) -> [C; 3] {
    let (b, c, d) = (c2 / c3, c1 / c3, c0 / c3);
    // Depressed cubic t³ + p t + q, u = t − b/3.
    let p = c - b * b / 3.0;
    let q = b * b * b * (2.0 / 27.0) - b * c / 3.0 + d;
    let disc = (q * q * 0.25 + p * p * p / 27.0).sqrt();
    // Take the larger of −q/2 ± √disc for the cube root (no cancellation).
    let w = {
        let a = -q * 0.5 + disc;
        let b2 = -q * 0.5 - disc;
        if a.norm() >= b2.norm() {
            a
        } else {
            b2
        }
    };
    let omega = C::new(-0.5, 3f64.sqrt() / 2.0);
    let s = w.powf(1.0 / 3.0);
    let mut roots = [ZERO; 3];
    let mut rot = ONE;
    for r in roots.iter_mut() {
        let sk = s * rot;
        let t = if sk == ZERO {
            ZERO
        } else {
            sk - p / (sk * 3.0)
        };
        *r = t - b / 3.0;
        rot *= omega;
    }
    let poly = |u: C| ((u + b) * u + c) * u + d;
    let dpoly = |u: C| (u * 3.0 + b * 2.0) * u + c;
    for r in roots.iter_mut() {
        for _ in 0..3 {
            let dp = dpoly(*r);
            if dp == ZERO {
                break;
            }
            let step = poly(*r) / dp;
            if !(step.re.is_finite() && step.im.is_finite()) {
                break;
            }
            *r -= step;
            if step.norm() <= f64::EPSILON * r.norm() {
                break;
            }
        }
    }
    roots
}

fn resonance_error(model: &str, order: &str, o: u64, omega_rad_s: f64) -> error::Error {
    error::invalid(
        &format!("{model} exact sum"),
        format!("{:.6} Hz", omega_rad_s / (2.0 * PI)),
        &format!(
            "an undamped resonance of circumferential order {order} = {o} lies on this frequency bin; \
             the mobility is infinite there (give the model some damping or move the bin)"
        ),
    )
}

/// The library error of a plate sum that failed at transverse order n.
fn plate_failure(e: ExactFailure, n: usize, omega_rad_s: f64) -> error::Error {
    match e {
        ExactFailure::Resonance { order } => resonance_error(
            "plate",
            &format!("m (transverse order n = {n})"),
            order,
            omega_rad_s,
        ),
        ExactFailure::Degenerate => degenerate_error("plate"),
    }
}

/// The library error of a ring sum that failed.
fn ring_failure(e: ExactFailure, omega_rad_s: f64) -> error::Error {
    match e {
        ExactFailure::Resonance { order } => resonance_error("ring", "n", order, omega_rad_s),
        ExactFailure::Degenerate => degenerate_error("ring"),
    }
}

fn degenerate_error(model: &str) -> error::Error {
    error::invalid(
        &format!("{model} exact sum"),
        "degenerate",
        "the circumferential polynomial has no terms (every stiffness of the order is zero)",
    )
}

/// `P_n`'s coefficients `(bx, b1, c0)`: `P_n(u) = bx u² + b1 u + c0 − ρhω²`.
fn plate_coefs(p: &PlateParams, n: usize) -> (C, C, C) {
    let kn = p.k_n(n);
    let kn2 = kn * kn;
    let bx = damped(p.bx_nm, p.eta_bx);
    let b1 = damped(p.tx_n_m, p.eta_tx) + damped(p.bxy_nm, p.eta_bxy) * (2.0 * kn2);
    let c0 = damped(p.ty_n_m, p.eta_ty) * kn2
        + damped(p.by_nm, p.eta_by) * (kn2 * kn2)
        + damped(p.s_n_m3, p.eta_s);
    (bx, b1, c0)
}

/// The denominator `P_n` (ascending coefficients, `ρh (Λ_mn − ω²)` as a
/// polynomial in `u = k_m²`) and its roots, for transverse order n.
fn plate_order(
    p: &PlateParams,
    n: usize,
    omega_rad_s: f64,
) -> std::result::Result<(Vec<C>, Vec<C>), ExactFailure> {
    plate_order_mu(p, n, C::new(p.rho_h_kg_m2 * omega_rad_s * omega_rad_s, 0.0))
}

/// [`plate_order`] at `μ = ρh λ` for any complex `λ` (rad²/s²).
fn plate_order_mu(
    p: &PlateParams,
    n: usize,
    mu: C,
) -> std::result::Result<(Vec<C>, Vec<C>), ExactFailure> {
    let (bx, b1, c0) = plate_coefs(p, n);
    let b0 = c0 - mu;
    let roots = quadratic_roots(bx, b1, b0)?;
    let den = if bx == ZERO {
        vec![b0, b1]
    } else {
        vec![b0, b1, bx]
    };
    Ok((den, roots))
}

/// The plate's `S_n(ξ) = Σ_{m∈Z} e^{i k_m ξ} / P_n(k_m²)`, m²/N.
fn plate_order_sum(
    p: &PlateParams,
    n: usize,
    omega_rad_s: f64,
    xi: f64,
) -> std::result::Result<C, ExactFailure> {
    let (den, roots) = plate_order(p, n, omega_rad_s)?;
    rational_lattice_sum(&[ONE], &den, &roots, xi, p.lx_m)
}

/// `(2 / l_x l_y) Σ_n sin(k_n y) sin(k_n y0) S_n`, the plate's mobility
/// divided by iω (m/N), exact in m, over the transverse orders `orders`.
/// Orders whose transverse factor vanishes exactly (nodes) cost nothing.
fn plate_flexibility(
    p: &PlateParams,
    orders: std::ops::RangeInclusive<usize>,
    basis: Basis,
    drive: PlatePoint,
    resp: PlatePoint,
    omega_rad_s: f64,
) -> Result<C> {
    let seps = plate_separations(basis, drive, resp.x_m);
    let mut sum = ZERO;
    for n in orders {
        let t = trans_factor(p, n, drive, resp);
        if t == 0.0 {
            continue;
        }
        for &(xi, weight) in &seps {
            let s = plate_order_sum(p, n, omega_rad_s, xi)
                .map_err(|e| plate_failure(e, n, omega_rad_s))?;
            sum += s * (t * weight);
        }
    }
    // P_n carries ρh: (2 / ρh l_x l_y) / (Λ − ω²) = (2 / l_x l_y) / P_n.
    Ok(sum * (super::plate::residue_scale(p) * p.rho_h_kg_m2))
}

/// The part of the plate's mobility from the transverse orders `orders`,
/// exact in m, m/(N s): sums over consecutive ranges add up to the whole.
pub fn plate_mobility_orders(
    p: &PlateParams,
    orders: std::ops::RangeInclusive<usize>,
    basis: Basis,
    drive: PlatePoint,
    resp: PlatePoint,
    omega_rad_s: f64,
) -> Result<C> {
    Ok(I * omega_rad_s * plate_flexibility(p, orders, basis, drive, resp, omega_rad_s)?)
}

/// The plate's transfer mobility at one angular frequency, exact in m, with
/// transverse orders `n = 1..=n_max`, m/(N s).
pub fn plate_mobility(
    p: &PlateParams,
    n_max: usize,
    basis: Basis,
    drive: PlatePoint,
    resp: PlatePoint,
    omega_rad_s: f64,
) -> Result<C> {
    plate_mobility_orders(p, 1..=n_max, basis, drive, resp, omega_rad_s)
}

/// The plate's static flexibility `lim_{ω→0} Y / (iω)`, exact in m, m/N:
/// the exact counterpart of a truncation's `Σ_r R_r / Λ_r`.
pub fn plate_static(
    p: &PlateParams,
    n_max: usize,
    basis: Basis,
    drive: PlatePoint,
    resp: PlatePoint,
) -> Result<C> {
    plate_flexibility(p, 1..=n_max, basis, drive, resp, 0.0)
}

/// The ring's `G(u) = N(u) / Det(u)` at one angular frequency: numerator
/// (ascending), leading coefficient and the cubic's coefficients, each
/// expanded with the cancelling terms removed analytically.
fn ring_rational(p: &RingParams, form: PressureForm, omega_rad_s: f64) -> ([C; 2], [C; 4]) {
    ring_rational_mu(
        p,
        form,
        C::new(p.rho_h_kg_m2 * omega_rad_s * omega_rad_s, 0.0),
    )
}

/// [`ring_rational`] at `μ = ρh λ` for any complex `λ` (rad²/s²; `ω²` on
/// the real axis): the loaded tire's determinant is searched for its zeros
/// off the axis.
fn ring_rational_mu(p: &RingParams, form: PressureForm, mu: C) -> ([C; 2], [C; 4]) {
    let a = p.a_m;
    let d = damped(p.d_nm, p.eta_d) / a.powi(4);
    let k = damped(p.k_n_m, p.eta_k) / (a * a);
    let pr = damped(p.p0_pa, p.eta_p0) / a;
    let kr = damped(p.kr_n_m3, p.eta_kr);
    let kt = damped(p.ktheta_n_m3, p.eta_ktheta);
    match form {
        PressureForm::Prestress => {
            // S11 = d u² + p u + (k + p + kr), S22 = (d + k + p) u + (p + kt),
            // S12² = u (d u + k + 2p)².
            let c2 = pr + kt - mu;
            let c1 = k + pr + kr - mu;
            let e = d + k + pr;
            let num = [c2, e];
            let cub = [
                c1 * c2,
                pr * c2 + d * (k + pr) - k * pr * 2.0 - pr * pr * 3.0 + (kr - mu) * e,
                d * (kt - mu - k * 2.0 - pr * 2.0) + pr * (k + pr),
                d * (k + pr),
            ];
            (num, cub)
        }
        PressureForm::Follower => {
            // S11 = d u² + p u + (k − p + kr), S22 = (d + k) u + kt,
            // S12² = u (d u + k)².
            let c2 = kt - mu;
            let c1 = k - pr + kr - mu;
            let e = d + k;
            let num = [c2, e];
            let cub = [
                c1 * c2,
                pr * c2 + k * d - pr * d - pr * k + (kr - mu) * e,
                d * (kt - mu) + pr * d + pr * k - d * k * 2.0,
                d * k,
            ];
            (num, cub)
        }
    }
}

/// The ring's radial mobility divided by iω (m/N), exact in n.
fn ring_flexibility(
    p: &RingParams,
    form: PressureForm,
    pts: RingPoints,
    omega_rad_s: f64,
) -> Result<C> {
    let (num, den) = ring_rational(p, form, omega_rad_s);
    let roots = cubic_roots(den[3], den[2], den[1], den[0]);
    let xi = pts.resp_rad - pts.drive_rad;
    let s = rational_lattice_sum(&num, &den, &roots, xi, 2.0 * PI)
        .map_err(|e| ring_failure(e, omega_rad_s))?;
    Ok(s * (super::ring::residue_scale(p) * p.rho_h_kg_m2))
}

/// The ring's radial mobility at one angular frequency, exact in n (every
/// circumferential wavenumber), m/(N s).
pub fn ring_mobility(
    p: &RingParams,
    form: PressureForm,
    pts: RingPoints,
    omega_rad_s: f64,
) -> Result<C> {
    Ok(I * omega_rad_s * ring_flexibility(p, form, pts, omega_rad_s)?)
}

/// The ring's static flexibility `lim_{ω→0} Y / (iω)`, exact in n, m/N. A
/// ring without foundation has rigid-body modes and no static flexibility:
/// that is reported as a resonance at 0 Hz.
pub fn ring_static(p: &RingParams, form: PressureForm, pts: RingPoints) -> Result<C> {
    ring_flexibility(p, form, pts, 0.0)
}

/// The plate's per-order lines `F_n(x_j) = (2 / l_x l_y) sin(k_n y0) S_n(x_j − x0)`
/// (cosine basis: averaged with `S_n(x_j + x0)`), m/N, exact in m, for each
/// transverse order `n = 1..=n_max` with `wanted(n)`; `each(n, F_n)` receives
/// them one at a time. The roots of `P_n` are found once per order. The
/// mobility at `(x_j, y)` is then `iω Σ_n sin(k_n y) F_n(x_j)`.
#[allow(clippy::too_many_arguments)]
pub fn plate_order_lines(
    p: &PlateParams,
    n_max: usize,
    basis: Basis,
    drive: PlatePoint,
    xs: &[f64],
    omega_rad_s: f64,
    wanted: &dyn Fn(usize) -> bool,
    each: &mut dyn FnMut(usize, &[C]),
) -> Result<()> {
    let scale = super::plate::residue_scale(p) * p.rho_h_kg_m2;
    let mut line = vec![ZERO; xs.len()];
    let mut seps = Vec::with_capacity(xs.len());
    for n in 1..=n_max {
        let sy0 = super::sin_pi(n as f64 * (drive.y_m / p.ly_m));
        if sy0 == 0.0 || !wanted(n) {
            continue;
        }
        let fail = |e: ExactFailure| plate_failure(e, n, omega_rad_s);
        let (den, roots) = plate_order(p, n, omega_rad_s).map_err(fail)?;
        line.iter_mut().for_each(|v| *v = ZERO);
        for (sign, weight) in match basis {
            Basis::Full => &[(-1.0, 1.0)][..],
            Basis::Cos => &[(-1.0, 0.5), (1.0, 0.5)][..],
        } {
            seps.clear();
            seps.extend(xs.iter().map(|&x| x + sign * drive.x_m));
            let s = line_sums(&[ONE], &den, &roots, &seps, p.lx_m).map_err(fail)?;
            for (v, s) in line.iter_mut().zip(s) {
                *v += s * weight;
            }
        }
        line.iter_mut().for_each(|v| *v *= scale * sy0);
        each(n, &line);
    }
    Ok(())
}

/// The plate's mobility along the circumference at `xs` (m), transverse
/// position `y_m`, exact in m, m/(N s).
pub fn plate_line(
    p: &PlateParams,
    n_max: usize,
    basis: Basis,
    drive: PlatePoint,
    y_m: f64,
    xs: &[f64],
    omega_rad_s: f64,
) -> Result<Vec<C>> {
    let mut out = vec![ZERO; xs.len()];
    let sy = |n: usize| super::sin_pi(n as f64 * (y_m / p.ly_m));
    plate_order_lines(
        p,
        n_max,
        basis,
        drive,
        xs,
        omega_rad_s,
        &|n| sy(n) != 0.0,
        &mut |n, f| {
            let s = sy(n);
            for (o, v) in out.iter_mut().zip(f) {
                *o += v * s;
            }
        },
    )?;
    let iw = I * omega_rad_s;
    out.iter_mut().for_each(|v| *v *= iw);
    Ok(out)
}

/// The ring's radial mobility at the angles `thetas` (rad), force at
/// `drive_rad`, exact in n, m/(N s). The cubic's roots are found once.
pub fn ring_line(
    p: &RingParams,
    form: PressureForm,
    drive_rad: f64,
    thetas: &[f64],
    omega_rad_s: f64,
) -> Result<Vec<C>> {
    let seps: Vec<f64> = thetas.iter().map(|&t| t - drive_rad).collect();
    let iw = I * omega_rad_s;
    Ok(ring_receptance_line(p, form, &seps, omega_rad_s)?
        .into_iter()
        .map(|v| v * iw)
        .collect())
}

/// The ring's radial receptance (m/N, the mobility divided by iω) at the
/// separations `seps` (response angle less force angle, rad), exact in n,
/// at one angular frequency (0 included: the static flexibility).
pub fn ring_receptance_line(
    p: &RingParams,
    form: PressureForm,
    seps: &[f64],
    omega_rad_s: f64,
) -> Result<Vec<C>> {
    let (num, den) = ring_rational(p, form, omega_rad_s);
    let roots = cubic_roots(den[3], den[2], den[1], den[0]);
    let scale = super::ring::residue_scale(p) * p.rho_h_kg_m2;
    let s =
        line_sums(&num, &den, &roots, seps, 2.0 * PI).map_err(|e| ring_failure(e, omega_rad_s))?;
    Ok(s.into_iter().map(|v| v * scale).collect())
}

/// The ring's radial receptance at separation `sep` (rad), exact in n, at
/// a complex `λ` (rad²/s²) in place of `ω²`: the analytic continuation
/// whose zeros, with the contact springs, are the loaded tire's modes.
pub fn ring_receptance_at(p: &RingParams, form: PressureForm, lambda: C, sep: f64) -> Result<C> {
    let (num, den) = ring_rational_mu(p, form, lambda * p.rho_h_kg_m2);
    let roots = cubic_roots(den[3], den[2], den[1], den[0]);
    let s = rational_lattice_sum(&num, &den, &roots, sep, 2.0 * PI)
        .map_err(|e| ring_failure(e, lambda.norm().sqrt()))?;
    Ok(s * (super::ring::residue_scale(p) * p.rho_h_kg_m2))
}

/// The plate's receptance of transverse order n per unit transverse shape,
/// `G_n(ξ) = (2 / ρh l_x l_y) Σ_{m∈Z} e^{i k_m ξ} / (Λ_mn − ω²)` (m/N) at the
/// separations `seps` (response x less force x, m), exact in m, full basis:
/// the receptance between `(x0, y0)` and `(x0 + ξ, y)` is
/// `Σ_n sin(k_n y) sin(k_n y0) G_n(ξ)`.
pub fn plate_order_receptances(
    p: &PlateParams,
    n: usize,
    seps: &[f64],
    omega_rad_s: f64,
) -> Result<Vec<C>> {
    let fail = |e: ExactFailure| plate_failure(e, n, omega_rad_s);
    let (den, roots) = plate_order(p, n, omega_rad_s).map_err(fail)?;
    let scale = super::plate::residue_scale(p) * p.rho_h_kg_m2;
    let s = line_sums(&[ONE], &den, &roots, seps, p.lx_m).map_err(fail)?;
    Ok(s.into_iter().map(|v| v * scale).collect())
}

/// [`plate_order_receptances`] at one separation and a complex `λ`
/// (rad²/s²) in place of `ω²`.
pub fn plate_order_receptance_at(p: &PlateParams, n: usize, lambda: C, sep: f64) -> Result<C> {
    let w = lambda.norm().sqrt();
    let fail = |e: ExactFailure| plate_failure(e, n, w);
    let (den, roots) = plate_order_mu(p, n, lambda * p.rho_h_kg_m2).map_err(fail)?;
    let s = rational_lattice_sum(&[ONE], &den, &roots, sep, p.lx_m).map_err(fail)?;
    Ok(s * (super::plate::residue_scale(p) * p.rho_h_kg_m2))
}

// ---------------------------------------------------------------------------
// The vector paths: the same sums over many bins or points at once
// (`blocks`), each flagged lane recomputed by the scalar form above.

/// `ξ` reduced to `[0, l)` (a remainder that rounds up to `l` is 0).
pub(crate) fn reduce(xi: f64, l: f64) -> f64 {
    let r = xi.rem_euclid(l);
    if r >= l {
        0.0
    } else {
        r
    }
}

/// The separations of the plate's series for a response at circumferential
/// position `x_m`, each with its weight (the cosine basis averages two).
fn plate_separations(basis: Basis, drive: PlatePoint, x_m: f64) -> Vec<(f64, f64)> {
    match basis {
        Basis::Full => vec![(x_m - drive.x_m, 1.0)],
        Basis::Cos => vec![(x_m - drive.x_m, 0.5), (x_m + drive.x_m, 0.5)],
    }
}

/// The instruction set the vector paths use here.
pub fn isa() -> Isa {
    Isa::detect()
}

/// The transverse factor `sin(k_n y) sin(k_n y0)` of order n.
fn trans_factor(p: &PlateParams, n: usize, drive: PlatePoint, resp: PlatePoint) -> f64 {
    let nf = n as f64;
    super::sin_pi(nf * (resp.y_m / p.ly_m)) * super::sin_pi(nf * (drive.y_m / p.ly_m))
}

/// The plate's `Σ_{n ∈ orders} w_n S_n` per bin, vector path, with the sum
/// of `|w_n S_n|` beside it; `w_n = sin(k_n y) sin(k_n y0)` gives
/// `(l_x l_y / 2)` times [`plate_flexibility`]. Orders with `w_n = 0` cost
/// nothing.
fn plate_order_sums(
    p: &PlateParams,
    orders: &mut dyn Iterator<Item = (usize, f64)>,
    basis: Basis,
    drive: PlatePoint,
    resp: PlatePoint,
    omegas_rad_s: &[f64],
) -> Result<(Vec<C>, Vec<f64>)> {
    let isa = isa();
    let seps: Vec<(f64, f64)> = plate_separations(basis, drive, resp.x_m)
        .into_iter()
        .map(|(xi, weight)| (reduce(xi, p.lx_m), weight))
        .collect();
    let mut terms = Vec::new();
    for (n, t) in orders {
        if t == 0.0 {
            continue;
        }
        let (bx, b1, c0) = plate_coefs(p, n);
        let quad = blocks::Quadratic {
            bx: [bx.re, bx.im],
            b1: [b1.re, b1.im],
            c0: [c0.re, c0.im],
        };
        terms.push((n, t, quad));
    }
    let linear = p.bx_nm == 0.0;
    let mut out = Vec::with_capacity(omegas_rad_s.len());
    let mut abs = Vec::with_capacity(omegas_rad_s.len());
    let mut lanes = blocks::Out::default();
    for ws in omegas_rad_s.chunks(blocks::W) {
        let mut mu = [0.0; blocks::W];
        for (m, &w) in mu.iter_mut().zip(ws) {
            *m = p.rho_h_kg_m2 * w * w;
        }
        let mut acc = [ZERO; blocks::W];
        let mut size = [0.0; blocks::W];
        for &(n, t, quad) in &terms {
            let mut term = [ZERO; blocks::W];
            for &(xi, weight) in &seps {
                let tw = t * weight;
                if !linear {
                    blocks::plate_sums(isa, &quad, &mu, xi, p.lx_m, &mut lanes);
                }
                for (i, (a, &w)) in term.iter_mut().zip(ws).enumerate() {
                    let s = if !linear && lanes.ok[i] {
                        blocks::lane(&lanes, i)
                    } else {
                        plate_order_sum(p, n, w, xi).map_err(|e| plate_failure(e, n, w))?
                    };
                    *a += s * tw;
                }
            }
            for ((a, z), v) in acc.iter_mut().zip(size.iter_mut()).zip(term) {
                *a += v;
                *z += v.norm();
            }
        }
        out.extend_from_slice(&acc[..ws.len()]);
        abs.extend_from_slice(&size[..ws.len()]);
    }
    Ok((out, abs))
}

/// The part of the plate's mobility from the transverse orders `orders` at
/// every bin, exact in m, m/(N s): the vector path of
/// [`plate_mobility_orders`], equal to it to rounding.
pub fn plate_mobilities_orders(
    p: &PlateParams,
    orders: std::ops::RangeInclusive<usize>,
    basis: Basis,
    drive: PlatePoint,
    resp: PlatePoint,
    omegas_rad_s: &[f64],
) -> Result<Vec<C>> {
    let scale = super::plate::residue_scale(p) * p.rho_h_kg_m2;
    let mut weights = orders.map(|n| (n, trans_factor(p, n, drive, resp)));
    let (sums, _) = plate_order_sums(p, &mut weights, basis, drive, resp, omegas_rad_s)?;
    Ok(sums
        .iter()
        .zip(omegas_rad_s)
        .map(|(s, &w)| I * w * (s * scale))
        .collect())
}

/// The ring's radial mobility at every bin, exact in n, m/(N s): the vector
/// path of [`ring_mobility`] (the cubic's roots per bin by the scalar
/// formula, the lattice sums in lanes).
pub fn ring_mobilities(
    p: &RingParams,
    form: PressureForm,
    pts: RingPoints,
    omegas_rad_s: &[f64],
) -> Result<Vec<C>> {
    let isa = isa();
    let l = 2.0 * PI;
    let xi = reduce(pts.resp_rad - pts.drive_rad, l);
    let scale = super::ring::residue_scale(p) * p.rho_h_kg_m2;
    let mut out = Vec::with_capacity(omegas_rad_s.len());
    let mut lanes = blocks::Out::default();
    let mut a = blocks::Rational {
        count: 3,
        ..Default::default()
    };
    a.xi = [xi; blocks::W];
    for ws in omegas_rad_s.chunks(blocks::W) {
        for (i, &w) in ws.iter().enumerate() {
            let (num, den) = ring_rational(p, form, w);
            let roots = cubic_roots(den[3], den[2], den[1], den[0]);
            for (j, r) in roots.iter().enumerate() {
                a.roots[j][0][i] = r.re;
                a.roots[j][1][i] = r.im;
            }
            (a.n0[0][i], a.n0[1][i]) = (num[0].re, num[0].im);
            (a.n1[0][i], a.n1[1][i]) = (num[1].re, num[1].im);
            (a.lead[0][i], a.lead[1][i]) = (den[3].re, den[3].im);
        }
        blocks::rational_lanes(isa, &a, l, &mut lanes);
        for (i, &w) in ws.iter().enumerate() {
            let f = if lanes.ok[i] {
                blocks::lane(&lanes, i) * scale
            } else {
                ring_flexibility(p, form, pts, w)?
            };
            out.push(I * w * f);
        }
    }
    Ok(out)
}

/// `Σ_{m∈Z} e^{i k_m ξ_j} N(k_m²) / D(k_m²)` at every separation `xis`, one
/// denominator (roots found once), vector path of [`rational_lattice_sum`].
fn line_sums(
    num: &[C],
    den: &[C],
    roots: &[C],
    xis: &[f64],
    period: f64,
) -> std::result::Result<Vec<C>, ExactFailure> {
    let isa = isa();
    let lead = *den.last().ok_or(ExactFailure::Degenerate)?;
    let n1 = num.get(1).copied().unwrap_or(ZERO);
    let n0 = num.first().copied().ok_or(ExactFailure::Degenerate)?;
    let mut a = blocks::Rational {
        count: roots.len(),
        ..Default::default()
    };
    if !(1..=3).contains(&roots.len()) || num.len() > 2 {
        return Err(ExactFailure::Degenerate);
    }
    for (j, r) in roots.iter().enumerate() {
        a.roots[j] = [[r.re; blocks::W], [r.im; blocks::W]];
    }
    a.n0 = [[n0.re; blocks::W], [n0.im; blocks::W]];
    a.n1 = [[n1.re; blocks::W], [n1.im; blocks::W]];
    a.lead = [[lead.re; blocks::W], [lead.im; blocks::W]];
    let mut lanes = blocks::Out::default();
    let mut out = Vec::with_capacity(xis.len());
    for chunk in xis.chunks(blocks::W) {
        for (v, &x) in a.xi.iter_mut().zip(chunk) {
            *v = reduce(x, period);
        }
        blocks::rational_lanes(isa, &a, period, &mut lanes);
        for (i, &x) in chunk.iter().enumerate() {
            out.push(if lanes.ok[i] {
                blocks::lane(&lanes, i)
            } else {
                rational_lattice_sum(num, den, roots, x, period)?
            });
        }
    }
    Ok(out)
}
