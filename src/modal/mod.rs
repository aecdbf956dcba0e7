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
