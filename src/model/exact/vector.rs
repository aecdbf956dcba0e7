//! The vector paths: the same sums over many bins or points at once
//! (`blocks`), each flagged lane recomputed by the scalar form.

use super::super::plate::{Basis, PlateParams, PlatePoint};
use super::super::ring::{PressureForm, RingParams, RingPoints};
use super::{
    blocks, cubic_roots, plate_coefs, plate_failure, plate_order_sum, plate_separations,
    rational_lattice_sum, reduce, ring_flexibility, ring_rational, trans_factor, ExactFailure, C,
    I, ZERO,
};
use crate::error::Result;
use crate::lanes::isa;
use std::f64::consts::PI;

/// The plate's `Σ_{n ∈ orders} w_n S_n` per bin, vector path, with the sum
/// of `|w_n S_n|` beside it; `w_n = sin(k_n y) sin(k_n y0)` gives
/// `(l_x l_y / 2)` times `point::plate_flexibility`. Orders with `w_n = 0`
/// cost nothing.
pub(super) fn plate_order_sums(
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
/// [`plate_mobility_orders`](super::plate_mobility_orders), equal to it to
/// rounding.
pub fn plate_mobilities_orders(
    p: &PlateParams,
    orders: std::ops::RangeInclusive<usize>,
    basis: Basis,
    drive: PlatePoint,
    resp: PlatePoint,
    omegas_rad_s: &[f64],
) -> Result<Vec<C>> {
    let scale = super::super::plate::residue_scale(p) * p.rho_h_kg_m2;
    let mut weights = orders.map(|n| (n, trans_factor(p, n, drive, resp)));
    let (sums, _) = plate_order_sums(p, &mut weights, basis, drive, resp, omegas_rad_s)?;
    Ok(sums
        .iter()
        .zip(omegas_rad_s)
        .map(|(s, &w)| I * w * (s * scale))
        .collect())
}

/// The ring's radial mobility at every bin, exact in n, m/(N s): the vector
/// path of [`ring_mobility`](super::ring_mobility) (the cubic's roots per
/// bin by the scalar formula, the lattice sums in lanes).
pub fn ring_mobilities(
    p: &RingParams,
    form: PressureForm,
    pts: RingPoints,
    omegas_rad_s: &[f64],
) -> Result<Vec<C>> {
    let isa = isa();
    let l = 2.0 * PI;
    let xi = reduce(pts.resp_rad - pts.drive_rad, l);
    let scale = super::super::ring::residue_scale(p) * p.rho_h_kg_m2;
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
pub(super) fn line_sums(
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
