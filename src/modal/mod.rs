//! The common currency of every backend: a set of complex poles with complex
//! residues.
//!
//! A modal set evaluates to the mobility
//!
//! ```text
//! Y(ω) = iω Σ_r R_r / (Λ_r − ω²)        [m/(N s)]
//! ```
//!
//! with `Λ_r = ω_r² (1 + iη_r)` in rad²/s² and `R_r = φ_r(x) φ_r(x0)` the
//! product of mass-normalised mode shapes at the response and drive points,
//! in 1/kg. Both models (plate and ring) reduce to this form; the backends
//! evaluate nothing else.
//!
//! The set is stored as structure of arrays, which is what the CPU kernel
//! vectorises over and what the GPU backend packs.

mod time;

pub use time::{TimeMode, TimeSet};

use num_complex::Complex64;

/// Level in dB re 1 m/(N s) of a mobility in m/(N s): `20 log10 |Y|`
/// (−∞ for an exact zero, at a node or at 0 Hz).
pub fn level_db(y: Complex64) -> f64 {
    20.0 * y.norm().log10()
}

/// The exponent `k` of a power of two `2^k` near `max_abs`, by which data
/// of that largest magnitude are divided before their squares are summed:
/// 0 while `max_abs` lies within `2^±200` (the squares of such numbers
/// neither underflow nor overflow, and data of ordinary scale are summed as
/// they are), else the exponent of `max_abs`, so that relative figures of
/// data scaled by 1e±300 are those of the data at unit scale.
pub fn square_scale_exp(max_abs: f64) -> i32 {
    if !(max_abs.is_finite() && max_abs > 0.0) || (-200.0..=200.0).contains(&max_abs.log2()) {
        0
    } else {
        max_abs.log2().floor() as i32
    }
}

/// `x · 2^-k` (a real or a complex number), exactly (in two steps, so that
/// a `k` past the exponent range of one factor, as for subnormal data,
/// stays representable).
pub fn scale_pow2<T: std::ops::Mul<f64, Output = T>>(x: T, k: i32) -> T {
    let half = -k / 2;
    x * 2f64.powi(half) * 2f64.powi(-k - half)
}

/// Complex poles `Λ_r` (rad²/s²) and residues `R_r` (1/kg), stored as
/// structure of arrays.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ModalSet {
    /// `Re Λ_r = ω_r²`, rad²/s².
    pub pole_re: Vec<f64>,
    /// `Im Λ_r = η_r ω_r²`, rad²/s².
    pub pole_im: Vec<f64>,
    /// `Re R_r`, 1/kg.
    pub res_re: Vec<f64>,
    /// `Im R_r`, 1/kg.
    pub res_im: Vec<f64>,
}

impl ModalSet {
    /// An empty set with room for `n_modes` terms.
    pub fn with_capacity(n_modes: usize) -> Self {
        Self {
            pole_re: Vec::with_capacity(n_modes),
            pole_im: Vec::with_capacity(n_modes),
            res_re: Vec::with_capacity(n_modes),
            res_im: Vec::with_capacity(n_modes),
        }
    }

    /// Appends one term.
    pub fn push(&mut self, pole: Complex64, residue: Complex64) {
        self.pole_re.push(pole.re);
        self.pole_im.push(pole.im);
        self.res_re.push(residue.re);
        self.res_im.push(residue.im);
    }

    /// Number of terms.
    pub fn len(&self) -> usize {
        self.pole_re.len()
    }

    /// True when the set holds no term.
    pub fn is_empty(&self) -> bool {
        self.pole_re.is_empty()
    }

    /// Pole `Λ_r` of term `r`.
    pub fn pole(&self, r: usize) -> Complex64 {
        Complex64::new(self.pole_re[r], self.pole_im[r])
    }

    /// Residue `R_r` of term `r`.
    pub fn residue(&self, r: usize) -> Complex64 {
        Complex64::new(self.res_re[r], self.res_im[r])
    }

    /// Terms `range` as a new set.
    pub fn slice(&self, range: std::ops::Range<usize>) -> ModalSet {
        ModalSet {
            pole_re: self.pole_re[range.clone()].to_vec(),
            pole_im: self.pole_im[range.clone()].to_vec(),
            res_re: self.res_re[range.clone()].to_vec(),
            res_im: self.res_im[range].to_vec(),
        }
    }

    /// Mobility at one angular frequency, summed term by term in f64.
    ///
    /// This is the plain definition, used as an oracle; the fast path is
    /// [`crate::sweep::cpu`].
    pub fn mobility(&self, omega_rad_s: f64) -> Complex64 {
        let w2 = Complex64::new(omega_rad_s * omega_rad_s, 0.0);
        let sum: Complex64 = (0..self.len())
            .map(|r| self.residue(r) / (self.pole(r) - w2))
            .sum();
        Complex64::new(0.0, omega_rad_s) * sum
    }

    /// The scale of the sum at `omega_rad_s`: `ω Σ_r |R_r| / |Λ_r − ω²|`, in
    /// m/(N s). An error divided by this is the condition-normalised error:
    /// it measures arithmetic, not the cancellation near an anti-resonance.
    pub fn abs_term_sum(&self, omega_rad_s: f64) -> f64 {
        let w2 = omega_rad_s * omega_rad_s;
        // |R| / |Λ − ω²| = sqrt(|R|² / |Λ − ω²|²): one root and one division
        // per term, in a loop the compiler vectorises.
        let mut lanes = [0.0f64; 8];
        for (k, (((pr, pi), rr), ri)) in self
            .pole_re
            .iter()
            .zip(&self.pole_im)
            .zip(&self.res_re)
            .zip(&self.res_im)
            .enumerate()
        {
            let dr = pr - w2;
            lanes[k % 8] += ((rr * rr + ri * ri) / (dr * dr + pi * pi)).sqrt();
        }
        omega_rad_s.abs() * lanes.iter().sum::<f64>()
    }

    /// Bytes one term takes in this representation.
    pub const BYTES_PER_MODE: usize = 4 * std::mem::size_of::<f64>();
}

#[cfg(test)]
mod scale_tests {
    use super::*;

    /// The sum of squares of data scaled by 1e-300, 1e-310 (subnormal) and
    /// 1e300, summed scaled and carried in logarithms, against the sum at
    /// unit scale: the naive sum underflows or overflows, the scaled one
    /// keeps the figure (to the subnormal data's own rounding). Data of
    /// ordinary size are not scaled.
    #[test]
    fn scaled_sums_of_squares_keep_their_value() {
        let data = [0.3, -1.7, 2.25, 0.001];
        let unit: f64 = data.iter().map(|x| x * x).sum();
        assert_eq!(square_scale_exp(2.25), 0);
        assert_eq!(square_scale_exp(0.0), 0);
        for (scale, tol) in [(1e-300, 1e-13), (1e-310, 1e-5), (1e300, 1e-13)] {
            let v: Vec<f64> = data.iter().map(|x| x * scale).collect();
            let naive: f64 = v.iter().map(|x| x * x).sum();
            let want = unit.log2() + 2.0 * f64::log2(scale);
            assert!(
                !((naive.log2() - want).abs() < 1.0),
                "{scale:e}: naive kept it"
            );
            let k = square_scale_exp(v.iter().fold(0.0f64, |m, x| m.max(x.abs())));
            let sum: f64 = v.iter().map(|&x| scale_pow2(x, k).powi(2)).sum();
            let got = sum.log2() + 2.0 * k as f64;
            assert!(
                (got - want).abs() < tol * want.abs(),
                "{scale:e}: {got} against {want}"
            );
        }
    }
}
