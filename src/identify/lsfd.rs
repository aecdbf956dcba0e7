//! Residues by least squares in the frequency domain (LSFD) with lower
//! and upper residual terms (docs/model.md §11.3).
//!
//! With the chosen poles fixed (`Λ_r = −s_r²`), every FRF of the band is
//! fitted, linearly, by
//! `Y(ω) = iω [Σ_r R_r / (Λ_r − ω²) + U − L/ω²]`, complex `R_r`, `U`
//! (upper residual: the modes above the band, a stiffness) and `L` (lower
//! residual: the modes below, a mass). All FRFs share the basis, so one
//! SVD of the column-normalised basis solves them all.

use super::FrfSet;
use crate::error::{Error, Result};
use nalgebra::{DMatrix, SVD};
use num_complex::Complex64;

/// The fit of every FRF.
#[derive(Debug, Clone, PartialEq)]
pub struct Fit {
    /// Residues `R[r][o * n_ref + i]`, 1/kg (for a mobility in m/(N s)).
    pub residues: Vec<Vec<Complex64>>,
    /// Upper residual per FRF, m/N.
    pub upper: Vec<Complex64>,
    /// Lower residual per FRF, N⁻¹ m s⁻² … (a mass⁻¹: 1/kg).
    pub lower: Vec<Complex64>,
    /// The synthesised FRFs over the band, per FRF.
    pub synthesised: Vec<Vec<Complex64>>,
    /// Relative rms error per FRF over the band, `‖Y_fit − Y‖ / ‖Y‖`.
    pub error: Vec<f64>,
}

/// Fits the FRFs over bins `lo..hi` (all above 0 Hz) with eigenvalues
/// `lambdas` (rad²/s²).
pub fn fit(frf: &FrfSet, lo: usize, hi: usize, lambdas: &[Complex64]) -> Result<Fit> {
    let nf = hi - lo;
    let nm = lambdas.len();
    let ncol = nm + 2;
    let omegas: Vec<f64> = frf.freqs_hz[lo..hi]
        .iter()
        .map(|f| 2.0 * std::f64::consts::PI * f)
        .collect();
    let i = Complex64::I;
    let mut a = DMatrix::<Complex64>::from_fn(nf, ncol, |k, c| {
        let w = omegas[k];
        match c {
            _ if c < nm => i * w / (lambdas[c] - w * w),
            _ if c == nm => i * w,
            _ => -i / w,
        }
    });
    let norms: Vec<f64> = (0..ncol).map(|c| a.column(c).norm()).collect();
    for (c, &n) in norms.iter().enumerate() {
        if !(n > 0.0 && n.is_finite()) {
            return Err(Error::Identification(format!(
                "the basis of LSFD has a column that is not finite (a pole on a bin?): column {c}"
            )));
        }
        a.column_mut(c).unscale_mut(n);
    }
    let nrhs = frf.n_resp * frf.n_ref;
    let b = DMatrix::<Complex64>::from_fn(nf, nrhs, |k, c| {
        frf.curve(c / frf.n_ref, c % frf.n_ref)[lo + k]
    });
    let Some(svd) = SVD::try_new(a.clone(), true, true, f64::EPSILON, 10_000) else {
        return Err(Error::Identification(
            "LSFD: the SVD did not converge".into(),
        ));
    };
    let tol = svd.singular_values.max() * 1e-13;
    let x = svd
        .solve(&b, tol)
        .map_err(|e| Error::Identification(format!("LSFD: {e}")))?;
    let fitted = &a * &x;
    let mut out = Fit {
        residues: vec![Vec::with_capacity(nrhs); nm],
        upper: Vec::with_capacity(nrhs),
        lower: Vec::with_capacity(nrhs),
        synthesised: Vec::with_capacity(nrhs),
        error: Vec::with_capacity(nrhs),
    };
    for c in 0..nrhs {
        for r in 0..nm {
            out.residues[r].push(x[(r, c)] / norms[r]);
        }
        out.upper.push(x[(nm, c)] / norms[nm]);
        out.lower.push(x[(nm + 1, c)] / norms[nm + 1]);
        let syn: Vec<Complex64> = fitted.column(c).iter().copied().collect();
        // Data of ordinary scale: `identify` brings any other to it first.
        let num: f64 = syn
            .iter()
            .zip(b.column(c).iter())
            .map(|(s, m)| (s - m).norm_sqr())
            .sum();
        let den: f64 = b.column(c).iter().map(|m| m.norm_sqr()).sum();
        out.error
            .push(if den > 0.0 { (num / den).sqrt() } else { 0.0 });
        out.synthesised.push(syn);
    }
    let finite = out
        .residues
        .iter()
        .flatten()
        .chain(&out.upper)
        .chain(&out.lower)
        .all(|v| v.is_finite());
    if !finite {
        return Err(Error::Identification(
            "LSFD gave a residue that is not a finite number".into(),
        ));
    }
    Ok(out)
}
