//! The poles refined by output error (docs/model.md §11.3).
//!
//! PolyMAX's linear least squares minimise an equation error, `B − H A`,
//! in which the noise of `H` multiplies the unknowns: with noisy data the
//! estimates are biased, most for close poles (a doublet's pair is pulled
//! together). Here the chosen eigenvalues `Λ_r` start a Levenberg–
//! Marquardt minimisation of the output error itself, `Σ |Y − Ŷ(Λ)|²` over
//! every FRF of the band, with the residues (and residual terms) eliminated
//! by LSFD at each step (variable projection). The Jacobian is taken by
//! forward differences, two columns per mode.

use super::{lsfd, FrfSet};
use crate::error::Result;
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;

/// Iterations at most.
pub const MAX_ITER: usize = 30;

/// The output-error cost, `Σ |Y − Ŷ|²` over the band's FRFs.
fn cost(frf: &FrfSet, lo: usize, hi: usize, lambdas: &[Complex64]) -> Option<(f64, Vec<f64>)> {
    let fit = lsfd::fit(frf, lo, hi, lambdas).ok()?;
    let mut r = Vec::with_capacity(2 * (hi - lo) * fit.synthesised.len());
    for (c, syn) in fit.synthesised.iter().enumerate() {
        let meas = &frf.curve(c / frf.n_ref, c % frf.n_ref)[lo..hi];
        for (s, m) in syn.iter().zip(meas) {
            let d = s - m;
            r.push(d.re);
            r.push(d.im);
        }
    }
    let c = r.iter().map(|x| x * x).sum();
    Some((c, r))
}

/// The refined eigenvalues and the number of iterations, or the start
/// when no step lowers the cost (or a step would leave the band or make a
/// loss factor negative).
pub fn refine(
    frf: &FrfSet,
    lo: usize,
    hi: usize,
    start: &[Complex64],
) -> Result<(Vec<Complex64>, usize)> {
    let nm = start.len();
    let scale: Vec<f64> = start.iter().map(|l| l.re.abs().max(1.0)).collect();
    let to_lambda = |p: &[f64]| -> Vec<Complex64> {
        (0..nm)
            .map(|r| Complex64::new(scale[r] * (1.0 + p[2 * r]), scale[r] * p[2 * r + 1]))
            .collect()
    };
    let mut p: Vec<f64> = (0..nm)
        .flat_map(|r| [start[r].re / scale[r] - 1.0, start[r].im / scale[r]])
        .collect();
    let (w_lo, w_hi) = (
        (2.0 * std::f64::consts::PI * frf.freqs_hz[lo]).powi(2),
        (2.0 * std::f64::consts::PI * frf.freqs_hz[hi - 1]).powi(2),
    );
    // A step stays in the band, keeps each frequency within
    // `POLE_WINDOW` of its start and each loss factor within a factor 2
    // (or 0.01) of it: the refinement polishes the poles it was given; it
    // does not wander to a mode the choice left out.
    let admissible = |l: &[Complex64]| {
        l.iter().zip(start).all(|(l, s0)| {
            let (f, eta) = (l.re.max(0.0).sqrt(), l.im / l.re);
            let (f0, eta0) = (s0.re.max(0.0).sqrt(), s0.im / s0.re);
            l.re >= w_lo
                && l.re <= w_hi
                && l.im >= 0.0
                && (f / f0 - 1.0).abs() <= super::POLE_WINDOW
                && (eta - eta0).abs() <= eta0.abs().max(0.01)
        })
    };
    let Some((mut c0, mut r0)) = cost(frf, lo, hi, &to_lambda(&p)) else {
        return Ok((start.to_vec(), 0));
    };
    let np = 2 * nm;
    let mut mu = 1e-3;
    let mut iters = 0;
    for _ in 0..MAX_ITER {
        crate::cancel::check()?;
        let h = 1e-7;
        let mut jac = DMatrix::<f64>::zeros(r0.len(), np);
        for k in 0..np {
            let mut q = p.clone();
            q[k] += h;
            let Some((_, rk)) = cost(frf, lo, hi, &to_lambda(&q)) else {
                return Ok((to_lambda(&p), iters));
            };
            for (i, (a, b)) in rk.iter().zip(&r0).enumerate() {
                jac[(i, k)] = (a - b) / h;
            }
        }
        let jtj = jac.transpose() * &jac;
        let jtr = jac.transpose() * DVector::from_column_slice(&r0);
        let mut improved = false;
        for _ in 0..10 {
            let mut a = jtj.clone();
            for k in 0..np {
                a[(k, k)] += mu * jtj[(k, k)].max(1e-300);
            }
            let Some(step) = a.lu().solve(&(-&jtr)) else {
                mu *= 4.0;
                continue;
            };
            let q: Vec<f64> = p.iter().zip(step.iter()).map(|(a, b)| a + b).collect();
            let lq = to_lambda(&q);
            if !admissible(&lq) {
                mu *= 4.0;
                continue;
            }
            match cost(frf, lo, hi, &lq) {
                Some((c1, r1)) if c1 < c0 => {
                    let gain = (c0 - c1) / c0;
                    p = q;
                    c0 = c1;
                    r0 = r1;
                    mu = (mu / 3.0).max(1e-12);
                    improved = gain > 1e-12;
                    break;
                }
                _ => mu *= 4.0,
            }
        }
        iters += 1;
        if !improved {
            break;
        }
    }
    Ok((to_lambda(&p), iters))
}
