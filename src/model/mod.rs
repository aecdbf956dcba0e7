//! The two analytical tire models, pure f64.
//!
//! **Invariant:** nothing here knows of the GPU, f32, files or the terminal.
//! Parameters go in, a [`crate::modal::ModalSet`] (or a direct evaluation
//! used as an oracle) comes out.

pub mod infinite;
pub mod plate;
pub mod ring;

use num_complex::Complex64;

/// A stiffness-like quantity with hysteretic damping: `X (1 + iη)`.
pub fn damped(value: f64, loss_factor: f64) -> Complex64 {
    Complex64::new(value, value * loss_factor)
}

/// Natural frequency in Hz and modal loss factor of a complex eigenvalue
/// `Λ = ω_r² (1 + iη_r)`.
pub fn freq_and_loss(lambda: Complex64) -> (f64, f64) {
    let f = lambda.re.max(0.0).sqrt() / (2.0 * std::f64::consts::PI);
    let eta = if lambda.re != 0.0 {
        lambda.im / lambda.re
    } else {
        0.0
    };
    (f, eta)
}
