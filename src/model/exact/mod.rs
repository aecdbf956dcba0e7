//! Exact sums over the circumferential order (docs/model.md §6): both models
//! summed in closed form over every circumferential order, no truncation.
//!
//! The one identity needed: for a period `L`, `k_m = 2π m / L`,
//! `0 ≤ ξ < L` and complex `u` off the lattice `{k_m²}`,
//!
//! ```text
//! g(u, ξ) = Σ_{m∈Z} e^{i k_m ξ} / (k_m² − u)
//!         = (i L / 2κ) (e^{iκξ} + e^{iκ(L−ξ)}) / (1 − e^{iκL}),   κ = √u, Im κ > 0,
//! ```
//!
//! the infinite line's Green's function plus its periodic images summed as a
//! geometric series. Every exponential is bounded by 1 in modulus, so the
//! form is stable for strongly evanescent orders (large `Im κ`); the
//! denominator is `−expm1(iκL)`, accurate for small `|κL|` and near the
//! lattice points (an undamped resonance), where `1 − e^{iκL}` cancels.
//!
//! A series `Σ_{m∈Z} e^{i k_m ξ} N(k_m²) / D(k_m²)` with polynomials
//! `deg N < deg D = d`, `D(u) = lead Π_j (u − u_j)`, is by partial fractions
//!
//! ```text
//! Σ_j N(u_j) g(u_j, ξ) / (lead Π_{k≠j} (u_j − u_k)) = (N g)[u_1, …, u_d] / lead,
//! ```
//!
//! the divided difference of `F(u) = N(u) g(u, ξ)` over the roots. Where two
//! (or three) roots nearly coincide, the divided difference is evaluated in
//! its confluent (derivative) form, so close roots lose no precision.
//!
//! **Plate**, order n: `ρh (Λ_mn − ω²) = P_n(k_m²)` with
//! `P_n(u) = B̃x u² + (T̃x + 2 B̃xy k_n²) u + (T̃y k_n² + B̃y k_n⁴ + s̃ − ρh ω²)`;
//! `ε_m cos(k_m ξ)` over m ≥ 0 is the sum over m ∈ Z, so
//! `Y = (2iω / (l_x l_y)) Σ_n sin(k_n y) sin(k_n y0) S_n(x − x0)` with
//! `S_n(ξ) = Σ_{m∈Z} e^{i k_m ξ} / P_n(k_m²)`. The cosine basis is the
//! average of `S_n(x − x0)` and `S_n(x + x0)`. `B̃x = 0` makes `P_n` linear
//! (one root).
//!
//! **Ring**: `G_n = (S22 − ρhω²) / det(S_n − ρhω² I)` is rational in `u = n²`
//! (numerator linear, determinant cubic, expanded here with the cancelling
//! terms removed analytically), and
//! `Y = (iω / 2πab) Σ_{n∈Z} G_n e^{in(θ−θ*)}` with `L = 2π`.
//!
//! Roots: the quadratic in its cancellation-free form (`q = −(b + s)/2`,
//! `u_1 = q/a`, `u_2 = c/q`, and `a (u_1 − u_2) = −s`); the cubic by
//! Cardano's formula followed by Newton steps on the undeflated polynomial
//! (tested against cubics with known roots). Without damping the lattice
//! points are poles: a root on one is reported as an undamped resonance, never
//! as a silent NaN.

mod blocks;
pub mod lanes;
mod lattice;
mod line;
mod point;
mod roots;
mod tail;
mod vector;

pub use tail::{plate_converged, Convergence, TailSums, N_CAP};

pub use lattice::{green, green_value, rational_lattice_sum, ExactFailure, Green};
pub use line::{
    plate_line, plate_order_lines, plate_order_receptance_at, plate_order_receptances, ring_line,
    ring_receptance_at, ring_receptance_line,
};
pub use point::{plate_mobility, plate_mobility_orders, plate_static, ring_mobility, ring_static};
pub use roots::{cubic_roots, quadratic_roots};
pub use vector::{plate_mobilities_orders, ring_mobilities};

pub(crate) use lattice::reduce;
use point::{
    plate_coefs, plate_failure, plate_order, plate_order_mu, plate_order_sum, plate_separations,
    ring_failure, ring_flexibility, ring_rational, ring_rational_mu, trans_factor,
};
use vector::{line_sums, plate_order_sums};

use num_complex::Complex64;

type C = Complex64;

const ZERO: C = C::new(0.0, 0.0);
const ONE: C = C::new(1.0, 0.0);
const I: C = C::new(0.0, 1.0);
