//! Time domain: the response to an impulse or any force history by modal
//! superposition in time (docs/model.md §7), at one point and along the
//! circumference.
//!
//! **Modes.** A model's modal set becomes time-domain modes
//! ([`crate::model::transient`]): `h(t) = Σ_r 2 Re(a_r e^{s_r t})`, the
//! declared viscous equivalents (plate: one viscous mode per hysteretic
//! pole with the same magnitude response; ring: the real per-order system
//! with `G_n = Im S_n / (ρh ω_n)`).
//!
//! **Which modes, and the rest.** An impulse at a point excites every
//! mode, and the plate's point response to one contains `Y∞ δ(t)`, so "all
//! modes" has no limit. Modes whose natural frequency `|s_r| / 2π` is at or
//! below a cut-off are kept; by default the cut-off is the lower of
//! [`CUTOFF_NYQUIST_FRACTION`] × the Nyquist frequency and
//! [`CUTOFF_BANDWIDTH_MULTIPLE`] × the force's bandwidth (the first zero of
//! a pulse's spectrum). The modes left out, far above what the force
//! excites, follow it quasi-statically: their static flexibility
//! `F = Σ_out H_r(0)` times the force, differentiated for velocity and
//! acceleration. A kept mode above the Nyquist frequency is an error.
//!
//! **The sums.** An impulse gives the impulse response itself (its value
//! at `t = 0` is the limit `t → 0+`). A pulse (Hann, half-sine) is a sum
//! of exponentials `Σ_p c_p e^{p t}` on `[0, T]`, so each mode's response
//! to it is closed form: during the pulse
//! `2 Re(a Σ_p c_p (e^{p t} − e^{s t}) / (p − s))`, after it a free decay
//! from `T` with coefficient `a Σ_p c_p (e^{pT} − e^{sT}) / (p − s)`; the
//! `e^{s t}` parts are decaying sums over modes × samples and the
//! `e^{p t}` parts cost one sum over modes per exponential. For a force
//! sampled every Δt (a history) and linear between samples,
//! the response is exactly `y_k = Σ_j f_j φ_{k−j}`, with `φ` the response
//! to a unit triangle of half-width Δt. For `m ≥ 1`,
//! `φ_m = Σ_r 2 Re(a_r κ_r e^{s_r m Δt})` with
//! `κ_r = Δt (2 sinh(z/2) / z)²`, `z = s_r Δt`: the same decaying sum as
//! the impulse response, with modified coefficients. It runs over modes ×
//! samples on a [`TimeBackend`] (the f64 CPU reference, or the GPU). Lag 0
//! (the triangle half applied) is `Σ 2 Re(a_r Δt ψ(z))`,
//! `ψ(z) = (e^z − 1 − z) / z²`, on the host. The convolution is direct for
//! short forces and FFT-based for long ones, padded so that nothing wraps.
//!
//! **Direct terms.** With `J0 = Σ_kept 2 Re a` (zero unless a ring order
//! is split by the cut-off), `J1 = Σ_kept 2 Re(a s)` and `F` the residual:
//! `x += F f`, `v += J0 f + F ḟ`, `a += J1 f + J0 ḟ + F f̈`, with a
//! pulse's exact derivatives (the mean of both sides where one jumps; a
//! half-sine's `f̈` also holds delta terms at 0 and T, not sampled) and
//! central differences of a history's samples. For an impulse these are
//! delta terms at `t = 0`, reported, not sampled.

/// The CPU time backend, [`crate::sweep::time::cpu`].
pub use crate::sweep::time::cpu;
pub use crate::sweep::time::{DecaySums, TimeBackend};
pub mod force;

pub use force::{Force, Record};

mod convolve;
mod kept;
mod line;
mod response;

pub use convolve::{convolve2, hold_kappa, hold_psi};
pub use kept::{
    cutoff_words, default_cutoff_hz, time_modes, Kept, CUTOFF_BANDWIDTH_MULTIPLE,
    CUTOFF_NYQUIST_FRACTION,
};
pub use line::{line_map, map_angles_deg, map_bytes, map_orders};
pub use response::{respond, response_bytes, Response};

use kept::{finite_model, rename};
use response::{force_and_derivatives, modal_part};

use num_complex::Complex64;

type C = Complex64;
