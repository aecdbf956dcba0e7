//! The point forms: each model's polynomial in the circumferential order
//! (the plate's `P_n` per transverse order, the ring's rational `G(u)`), its
//! lattice sum at one separation, the mobility and static flexibility at a
//! point, and the library errors of a failed sum.

use super::super::damped;
use super::super::plate::{Basis, PlateParams, PlatePoint};
use super::super::ring::{PressureForm, RingParams, RingPoints};
use super::{cubic_roots, quadratic_roots, rational_lattice_sum, ExactFailure, C, I, ONE, ZERO};
use crate::error::{self, Result};
use std::f64::consts::PI;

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
pub(super) fn plate_failure(e: ExactFailure, n: usize, omega_rad_s: f64) -> error::Error {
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
pub(super) fn ring_failure(e: ExactFailure, omega_rad_s: f64) -> error::Error {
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

/// The separations of the plate's series for a response at circumferential
/// position `x_m`, each with its weight (the cosine basis averages two).
pub(super) fn plate_separations(basis: Basis, drive: PlatePoint, x_m: f64) -> Vec<(f64, f64)> {
    match basis {
        Basis::Full => vec![(x_m - drive.x_m, 1.0)],
        Basis::Cos => vec![(x_m - drive.x_m, 0.5), (x_m + drive.x_m, 0.5)],
    }
}

/// The transverse factor `sin(k_n y) sin(k_n y0)` of order n.
pub(super) fn trans_factor(p: &PlateParams, n: usize, drive: PlatePoint, resp: PlatePoint) -> f64 {
    let nf = n as f64;
    super::super::sin_pi(nf * (resp.y_m / p.ly_m)) * super::super::sin_pi(nf * (drive.y_m / p.ly_m))
}

/// `P_n`'s coefficients `(bx, b1, c0)`: `P_n(u) = bx u² + b1 u + c0 − ρhω²`.
pub(super) fn plate_coefs(p: &PlateParams, n: usize) -> (C, C, C) {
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
pub(super) fn plate_order(
    p: &PlateParams,
    n: usize,
    omega_rad_s: f64,
) -> std::result::Result<(Vec<C>, Vec<C>), ExactFailure> {
    plate_order_mu(p, n, C::new(p.rho_h_kg_m2 * omega_rad_s * omega_rad_s, 0.0))
}

/// [`plate_order`] at `μ = ρh λ` for any complex `λ` (rad²/s²).
pub(super) fn plate_order_mu(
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
pub(super) fn plate_order_sum(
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
    Ok(sum * (super::super::plate::residue_scale(p) * p.rho_h_kg_m2))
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
pub(super) fn ring_rational(
    p: &RingParams,
    form: PressureForm,
    omega_rad_s: f64,
) -> ([C; 2], [C; 4]) {
    ring_rational_mu(
        p,
        form,
        C::new(p.rho_h_kg_m2 * omega_rad_s * omega_rad_s, 0.0),
    )
}

/// [`ring_rational`] at `μ = ρh λ` for any complex `λ` (rad²/s²; `ω²` on
/// the real axis): the loaded tire's determinant is searched for its zeros
/// off the axis.
pub(super) fn ring_rational_mu(p: &RingParams, form: PressureForm, mu: C) -> ([C; 2], [C; 4]) {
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
pub(super) fn ring_flexibility(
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
    Ok(s * (super::super::ring::residue_scale(p) * p.rho_h_kg_m2))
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
