//! The infinite orthotropic plate, the high-frequency limit of the finite
//! plate (docs/model.md §2.1).
//!
//! Point mobility, from the wavenumber integral
//! `Y = (iω / 4π²) ∫∫ d²k / (S(k) − ρh ω²)` in polar coordinates, with
//! `S = F(φ) k⁴ + T(φ) k² + s`, `F = B_x cos⁴φ + 2 B_xy cos²φ sin²φ + B_y sin⁴φ`,
//! `T = T_x cos²φ + T_y sin²φ`. The radial integral is done in closed form:
//! with `c = ρh ω² − s` and `u± = (−T ± Q) / 2F`, `Q = sqrt(T² + 4 F c)`,
//!
//! ```text
//! Y = (iω / 8π²) ∫_0^{2π} [Log(−u₋) − Log(−u₊)] / Q  dφ
//! ```
//!
//! which, undamped and above `ω_s = sqrt(s/ρh)`, is docs/model.md's
//! `Re Y = (ω/8π) ∫ dφ/Q`, `Im Y = (ω/8π²) ∫ ln[(Q+T)/(Q−T)]/Q dφ`. With
//! loss factors (complex F, T, s) the same expression holds exactly, with
//! principal logarithms: the damped infinite plate, which a damped finite
//! plate approaches.
//!
//! The angular integrals are periodic and smooth, so the trapezoidal rule
//! converges exponentially.

use super::damped;
use super::plate::PlateParams;
use num_complex::Complex64;
use std::f64::consts::PI;

/// Number of trapezoidal points over `[0, 2π)`.
pub const N_ANGLES: usize = 4096;

/// The trapezoidal rule's points `(cos²φ, sin²φ, weight)`: the integrands
/// depend on φ through `cos²φ` and `sin²φ` only, which repeat with period π
/// and mirror about π/2, so the `N_ANGLES` points over `[0, 2π)` reduce to
/// the first quarter, `φ = 0..=π/2`, with weights 2 at its ends and 4
/// inside (tabulated once).
fn angles() -> impl Iterator<Item = (f64, f64, f64)> {
    use std::sync::OnceLock;
    static TABLE: OnceLock<Vec<(f64, f64, f64)>> = OnceLock::new();
    let quarter = N_ANGLES / 4;
    TABLE
        .get_or_init(|| {
            (0..=quarter)
                .map(|i| {
                    let phi = 2.0 * PI * i as f64 / N_ANGLES as f64;
                    let w = if i == 0 || i == quarter { 2.0 } else { 4.0 };
                    (phi.cos().powi(2), phi.sin().powi(2), w)
                })
                .collect()
        })
        .iter()
        .copied()
}

const DPHI: f64 = 2.0 * PI / N_ANGLES as f64;

/// Pure-bending (`T = s = 0`), undamped point mobility by quadrature,
/// `(1 / 16π sqrt(ρh)) ∫ dφ / sqrt(F(φ))`, m/(N s).
pub fn bending_quadrature(p: &PlateParams) -> f64 {
    let sum: f64 = angles()
        .map(|(c2, s2, w)| {
            let f = p.bx_nm * c2 * c2 + 2.0 * p.bxy_nm * c2 * s2 + p.by_nm * s2 * s2;
            w / f.sqrt()
        })
        .sum();
    sum * DPHI / (16.0 * PI * p.rho_h_kg_m2.sqrt())
}

/// Complete elliptic integral of the first kind `K(m)` (parameter
/// convention), by the arithmetic-geometric mean, `m < 1`.
pub fn elliptic_k(m: f64) -> f64 {
    let (mut a, mut g) = (1.0_f64, (1.0 - m).sqrt());
    for _ in 0..64 {
        let (an, gn) = (0.5 * (a + g), (a * g).sqrt());
        a = an;
        g = gn;
        if (a - g).abs() <= 1e-16 * a {
            break;
        }
    }
    PI / (2.0 * a)
}

/// Pure-bending, undamped point mobility in closed form,
/// `K(m) / (4π sqrt(ρh) (B_x B_y)^{1/4})`, `m = (1 − λ)/2`,
/// `λ = B_xy / sqrt(B_x B_y)`, m/(N s).
pub fn bending_closed_form(p: &PlateParams) -> f64 {
    let lambda = p.bxy_nm / (p.bx_nm * p.by_nm).sqrt();
    elliptic_k(0.5 * (1.0 - lambda))
        / (4.0 * PI * p.rho_h_kg_m2.sqrt() * (p.bx_nm * p.by_nm).powf(0.25))
}

/// Undamped point mobility with tension and foundation, docs/model.md §2.1,
/// m/(N s). `None` at or below `ω_s = sqrt(s / ρh)`, where no wave
/// propagates.
pub fn mobility_undamped(p: &PlateParams, omega_rad_s: f64) -> Option<Complex64> {
    let c = p.rho_h_kg_m2 * omega_rad_s * omega_rad_s - p.s_n_m3;
    if c <= 0.0 {
        return None;
    }
    let (mut re, mut im) = (0.0, 0.0);
    for (c2, s2, w) in angles() {
        let f = p.bx_nm * c2 * c2 + 2.0 * p.bxy_nm * c2 * s2 + p.by_nm * s2 * s2;
        let t = p.tx_n_m * c2 + p.ty_n_m * s2;
        let q = (t * t + 4.0 * f * c).sqrt();
        re += w / q;
        im += w * ((q + t) / (q - t)).ln() / q;
    }
    Some(Complex64::new(
        omega_rad_s / (8.0 * PI) * re * DPHI,
        omega_rad_s / (8.0 * PI * PI) * im * DPHI,
    ))
}

/// Point mobility of the damped infinite plate (every loss factor of `p`
/// applied), any ω > 0, m/(N s).
pub fn mobility_damped(p: &PlateParams, omega_rad_s: f64) -> Complex64 {
    let bx = damped(p.bx_nm, p.eta_bx);
    let by = damped(p.by_nm, p.eta_by);
    let bxy = damped(p.bxy_nm, p.eta_bxy);
    let tx = damped(p.tx_n_m, p.eta_tx);
    let ty = damped(p.ty_n_m, p.eta_ty);
    let c =
        Complex64::new(p.rho_h_kg_m2 * omega_rad_s * omega_rad_s, 0.0) - damped(p.s_n_m3, p.eta_s);
    let mut sum = Complex64::new(0.0, 0.0);
    for (c2, s2, w) in angles() {
        let f = bx * (c2 * c2) + bxy * (2.0 * c2 * s2) + by * (s2 * s2);
        let t = tx * c2 + ty * s2;
        let q = (t * t + 4.0 * f * c).sqrt();
        let u_plus = (-t + q) / (2.0 * f);
        let u_minus = (-t - q) / (2.0 * f);
        sum += ((-u_minus).ln() - (-u_plus).ln()) * w / q;
    }
    Complex64::new(0.0, omega_rad_s / (8.0 * PI * PI)) * sum * DPHI
}
