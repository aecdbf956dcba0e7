//! The two analytical tire models, pure f64.
//!
//! **Invariant:** nothing here knows of the GPU, f32, files or the terminal.
//! Parameters go in, a [`crate::modal::ModalSet`] (or a direct evaluation
//! used as an oracle) comes out.

pub mod contact;
pub mod exact;
pub mod infinite;
pub mod order;
pub mod plate;
pub mod ring;
pub mod rolling;
pub mod roots;
pub mod setup;
pub mod transient;

pub use order::{Order, MAX_ORDER};
pub use setup::{Model, PlateProblem, RingProblem, Strategy};

use num_complex::Complex64;

/// The Neumann factor `ε_n` of a circumferential order: 1 for `n = 0`, 2
/// otherwise (the weight of order n in a cosine series over both signs of
/// n, `Σ_{n ∈ ℤ} = Σ_{n ≥ 0} ε_n`). Its one home: every series over the
/// orders calls it.
pub fn neumann(n: usize) -> f64 {
    if n == 0 {
        1.0
    } else {
        2.0
    }
}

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

/// `sin(π t)` with the argument reduced exactly first, so that integer `t`
/// gives exactly 0 and large `t` loses no phase (a node of a mode shape
/// stays a node).
pub fn sin_pi(t: f64) -> f64 {
    use std::f64::consts::PI;
    // r ∈ [−1, 1], exact.
    let r = t - 2.0 * (t / 2.0).round();
    let a = r.abs();
    // sin(π a) = sin(π (1 − a)); 1 − a is exact for a ∈ [1/2, 1].
    let s = if a > 0.5 {
        (PI * (1.0 - a)).sin()
    } else {
        (PI * a).sin()
    };
    s.copysign(r)
}

/// `cos(π t)` with the argument reduced exactly first (see [`sin_pi`]).
pub fn cos_pi(t: f64) -> f64 {
    use std::f64::consts::PI;
    let a = (t - 2.0 * (t / 2.0).round()).abs();
    if a < 0.25 {
        (PI * a).cos()
    } else {
        // cos(π a) = sin(π (1/2 − a)); 1/2 − a is exact for a ∈ [1/4, 1].
        (PI * (0.5 - a)).sin()
    }
}
