//! The plate's FRF: its far transverse orders interpolated over the band,
//! and the transverse truncation chosen by its estimated error.

use crate::error::Result;
use crate::problem::Model;
use num_complex::Complex64 as C;
use rayon::prelude::*;
use std::f64::consts::PI;

/// Far transverse orders: those whose cut-on lies above this multiple of
/// the band's top frequency are interpolated.
pub const FAR_ORDER: f64 = 2.0;

/// Chebyshev nodes (in ω²) of the far orders' interpolation.
pub const FAR_NODES: usize = 10;

/// The first transverse order of the plate whose cut-on lies above
/// [`FAR_ORDER`] times the band's top (`None`: no such order within
/// `n_max`, or not a plate).
pub(super) fn plate_split(model: &Model, omegas: &[f64]) -> Option<usize> {
    let Model::Plate(p) = model else {
        return None;
    };
    if p.n_tol.is_some() {
        // Converged: the orders are chosen per bin, not split.
        return None;
    }
    let top = omegas.iter().copied().fold(0.0, f64::max);
    (1..=p.n_max).find(|&n| p.params.cut_on_rad_s(n) > FAR_ORDER * top)
}

/// The plate's mobility at every bin, exact in m with transverse orders
/// `1..=n_max`: the orders below `n_split` summed at every bin, the far
/// ones (cut-on above twice the band's top, so that every pole of theirs
/// lies beyond `4 ω_max²`) as a flexibility `F(ω²)` interpolated on
/// [`FAR_NODES`] Chebyshev nodes over `[ω_min², ω_max²]` (barycentric form;
/// the nearest singularity at seven half-widths, an error near `14^-10`
/// relative to the far orders' part) and multiplied by `iω`.
pub fn plate_frf(
    p: &crate::problem::PlateProblem,
    omegas: &[f64],
    n_split: usize,
) -> Result<Vec<C>> {
    use crate::model::exact::plate_mobility_orders;
    let model = Model::Plate(*p);
    let near = plate_orders(&model, omegas, 1..=n_split.saturating_sub(1))?;
    let far = |w: f64| -> Result<C> {
        plate_mobility_orders(&p.params, n_split..=p.n_max, p.basis, p.drive, p.resp, w)
    };
    let (lo, hi) = omegas
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &w| (a.min(w), b.max(w)));
    if n_split > p.n_max || omegas.len() <= FAR_NODES || !(hi > lo && lo > 0.0) {
        let far = plate_orders(&model, omegas, n_split..=p.n_max)?;
        return Ok(near.iter().zip(far).map(|(a, b)| a + b).collect());
    }
    let (a, b) = (lo * lo, hi * hi);
    let k = FAR_NODES;
    let theta: Vec<f64> = (0..k)
        .map(|j| (2 * j + 1) as f64 * PI / (2 * k) as f64)
        .collect();
    let nodes: Vec<f64> = theta
        .iter()
        .map(|t| 0.5 * (a + b) + 0.5 * (b - a) * t.cos())
        .collect();
    let weights: Vec<f64> = theta
        .iter()
        .enumerate()
        .map(|(j, t)| if j % 2 == 0 { t.sin() } else { -t.sin() })
        .collect();
    let flex: Vec<C> = nodes
        .par_iter()
        .map(|&x| {
            let w = x.sqrt();
            far(w).map(|y| y / C::new(0.0, w))
        })
        .collect::<Result<_>>()?;
    omegas
        .par_iter()
        .zip(&near)
        .map(|(&w, near)| {
            let x = w * w;
            let (mut num, mut den) = (C::new(0.0, 0.0), 0.0);
            let mut exact = None;
            for j in 0..k {
                let d = x - nodes[j];
                if d == 0.0 {
                    exact = Some(flex[j]);
                    break;
                }
                num += flex[j] * (weights[j] / d);
                den += weights[j] / d;
            }
            let f = exact.unwrap_or(num / den);
            Ok(near + C::new(0.0, w) * f)
        })
        .collect()
}

/// The plate's mobility per bin from transverse orders `orders`, exact in m
/// (zero for an empty range).
fn plate_orders(
    model: &Model,
    omegas: &[f64],
    orders: std::ops::RangeInclusive<usize>,
) -> Result<Vec<C>> {
    let Model::Plate(p) = model else {
        return Ok(vec![C::new(0.0, 0.0); omegas.len()]);
    };
    crate::lanes::map_blocks(omegas, &|_| {}, |ws| {
        crate::model::exact::plate_mobilities_orders(
            &p.params,
            orders.clone(),
            p.basis,
            p.drive,
            p.resp,
            ws,
        )
    })
}

/// The largest transverse truncation [`plate_truncation`] tries.
pub const MAX_PLATE_N: usize = 4096;

/// The estimated error of the plate's FRF with transverse orders `1..=n`:
/// a third of the change over the last doubling (the tail falls like
/// `1/N²`, docs/model.md §6), as the largest relative error over the bins.
/// Returns the mobility with `n` orders as well.
pub fn plate_truncation_error(model: &Model, omegas: &[f64], n: usize) -> Result<(f64, Vec<C>)> {
    let half = n / 2;
    let low = plate_orders(model, omegas, 1..=half)?;
    let tail = plate_orders(model, omegas, half + 1..=n)?;
    let err = low
        .iter()
        .zip(&tail)
        .map(|(a, d)| d.norm() / (3.0 * (a + d).norm()))
        .fold(0.0, f64::max);
    Ok((err, low.iter().zip(&tail).map(|(a, d)| a + d).collect()))
}

/// The smallest transverse truncation `N = 4, 8, 16, …` (at most
/// [`MAX_PLATE_N`]) whose estimated relative error is at most `target` on
/// every bin; with that error. Each doubling evaluates only the orders it
/// adds.
pub fn plate_truncation(model: &Model, omegas: &[f64], target: f64) -> Result<(usize, f64)> {
    let mut sum = plate_orders(model, omegas, 1..=2)?;
    let mut n = 2;
    loop {
        let tail = plate_orders(model, omegas, n + 1..=2 * n)?;
        let err = sum
            .iter()
            .zip(&tail)
            .map(|(a, d)| d.norm() / (3.0 * (a + d).norm()))
            .fold(0.0, f64::max);
        n *= 2;
        sum.iter_mut().zip(&tail).for_each(|(a, d)| *a += d);
        if err <= target || n >= MAX_PLATE_N {
            return Ok((n, err));
        }
    }
}
