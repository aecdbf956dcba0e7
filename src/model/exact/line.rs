//! Lines and receptances: the closed forms at many points of one bin (roots
//! found once, the lattice sums over the points in lanes), the plate per
//! transverse order, and the receptances at a complex `λ` whose zeros, with
//! the contact springs, are the loaded tire's modes.

use super::super::plate::{Basis, PlateParams, PlatePoint};
use super::super::ring::{PressureForm, RingParams};
use super::{
    cubic_roots, line_sums, plate_failure, plate_order, plate_order_mu, rational_lattice_sum,
    ring_failure, ring_rational, ring_rational_mu, ExactFailure, C, I, ONE, ZERO,
};
use crate::error::Result;
use std::f64::consts::PI;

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
    let scale = super::super::plate::residue_scale(p) * p.rho_h_kg_m2;
    let mut line = vec![ZERO; xs.len()];
    let mut seps = Vec::with_capacity(xs.len());
    for n in 1..=n_max {
        let sy0 = super::super::sin_pi(n as f64 * (drive.y_m / p.ly_m));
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
    let sy = |n: usize| super::super::sin_pi(n as f64 * (y_m / p.ly_m));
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
    let scale = super::super::ring::residue_scale(p) * p.rho_h_kg_m2;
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
    Ok(s * (super::super::ring::residue_scale(p) * p.rho_h_kg_m2))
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
    let scale = super::super::plate::residue_scale(p) * p.rho_h_kg_m2;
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
    Ok(s * (super::super::plate::residue_scale(p) * p.rho_h_kg_m2))
}
