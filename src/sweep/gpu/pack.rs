//! The f64 → f32 boundary: the one module where values are narrowed.
//!
//! Scaling, before narrowing: `Λ̂ = Λ / ω0²`, `ŵ² = ω² / ω0²`,
//! `R̂ = R / R0`, with `ω0² = max(ω_max², max|Λ| / 1e15)` and
//! `R0 = max|R|`. Then `Σ R / (Λ − ω²) = (R0 / ω0²) Σ R̂ / (Λ̂ − ŵ²)`, every
//! packed value is of order one or below 1e15, and `|Λ̂ − ŵ²|²` stays far
//! from the f32 range limits. `Re Λ̂` and `ŵ²` travel as unevaluated sums
//! `hi + lo` of two f32, so that the kernel forms `Re(Λ̂ − ŵ²)` with f32
//! precision relative to itself even next to a resonance, where the two
//! nearly cancel (docs/model.md §5).

use crate::error::{Error, Result};
use crate::modal::ModalSet;
use num_complex::Complex64;

/// The scale factors of one evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scale {
    /// `ω0²`, rad²/s².
    pub omega0_sq: f64,
    /// `R0`, 1/kg.
    pub res0: f64,
}

impl Scale {
    /// Scale factors for `set` on `omegas_rad_s`.
    pub fn new(set: &ModalSet, omegas_rad_s: &[f64]) -> Self {
        let w2_max = omegas_rad_s.iter().map(|w| w * w).fold(0.0, f64::max);
        let lam_max = (0..set.len())
            .map(|r| set.pole(r).norm())
            .fold(0.0, f64::max);
        let res_max = (0..set.len())
            .map(|r| set.residue(r).norm())
            .fold(0.0, f64::max);
        let omega0_sq = w2_max.max(lam_max / 1e15);
        Self {
            omega0_sq: if omega0_sq > 0.0 { omega0_sq } else { 1.0 },
            res0: if res_max > 0.0 { res_max } else { 1.0 },
        }
    }

    /// `Y = iω (R0 / ω0²) Ŝ` from the scaled sum `Ŝ`.
    pub fn mobility(&self, omega_rad_s: f64, sum: Complex64) -> Complex64 {
        Complex64::new(0.0, omega_rad_s * self.res0 / self.omega0_sq) * sum
    }
}

/// `x` as `hi + lo`, both f32.
pub fn split(x: f64) -> [f32; 2] {
    let hi = x as f32;
    let lo = (x - hi as f64) as f32;
    [hi, lo]
}

/// Modes `range` of `set` for the f32 kernels: `(Re Λ̂ hi, Im Λ̂, Re R̂,
/// Im R̂)` and `Re Λ̂ lo`.
pub fn modes_f32(
    set: &ModalSet,
    range: std::ops::Range<usize>,
    scale: &Scale,
) -> Result<(Vec<[f32; 4]>, Vec<f32>)> {
    let mut hi = Vec::with_capacity(range.len());
    let mut lo = Vec::with_capacity(range.len());
    for r in range {
        let lam = set.pole(r) / scale.omega0_sq;
        let res = set.residue(r) / scale.res0;
        let [h, l] = split(lam.re);
        let v = [h, lam.im as f32, res.re as f32, res.im as f32];
        if !v.iter().all(|x| x.is_finite()) {
            return Err(Error::Gpu(format!(
                "mode {r} does not fit in f32 after scaling (pole {}, residue {})",
                set.pole(r),
                set.residue(r)
            )));
        }
        hi.push(v);
        lo.push(l);
    }
    Ok((hi, lo))
}

/// `ŵ²` as `(hi, lo)` per bin, for the f32 kernels.
pub fn omega2_f32(omegas_rad_s: &[f64], scale: &Scale) -> Vec<[f32; 2]> {
    omegas_rad_s
        .iter()
        .map(|w| split(w * w / scale.omega0_sq))
        .collect()
}

/// Mobilities from the f32 accumulators `(s.re, s.im, c.re, c.im)`.
pub fn unpack_f32(acc: &[[f32; 4]], omegas_rad_s: &[f64], scale: &Scale) -> Vec<Complex64> {
    acc.iter()
        .zip(omegas_rad_s)
        .map(|(a, &w)| {
            let sum = Complex64::new(a[0] as f64 + a[2] as f64, a[1] as f64 + a[3] as f64);
            scale.mobility(w, sum)
        })
        .collect()
}

/// The unscaled sum `(R0 / ω0²) Ŝ` of one f32 group sum, without `iω`.
pub fn sum_f32(s: [f32; 2], scale: &Scale) -> Complex64 {
    Complex64::new(s[0] as f64, s[1] as f64) * (scale.res0 / scale.omega0_sq)
}

/// Modes `range` for the f64 kernels, same scaling: `(Re Λ̂, Im Λ̂, Re R̂, Im R̂)`.
pub fn modes_f64(set: &ModalSet, range: std::ops::Range<usize>, scale: &Scale) -> Vec<[f64; 4]> {
    range
        .map(|r| {
            let lam = set.pole(r) / scale.omega0_sq;
            let res = set.residue(r) / scale.res0;
            [lam.re, lam.im, res.re, res.im]
        })
        .collect()
}

/// `ŵ²` per bin for the f64 kernels.
pub fn omega2_f64(omegas_rad_s: &[f64], scale: &Scale) -> Vec<f64> {
    omegas_rad_s
        .iter()
        .map(|w| w * w / scale.omega0_sq)
        .collect()
}

/// Mobilities from the f64 accumulators.
pub fn unpack_f64(acc: &[[f64; 2]], omegas_rad_s: &[f64], scale: &Scale) -> Vec<Complex64> {
    acc.iter()
        .zip(omegas_rad_s)
        .map(|(a, &w)| scale.mobility(w, Complex64::new(a[0], a[1])))
        .collect()
}
