//! The lattice function `g(u, ξ)` (bounded exponentials, `expm1` near a
//! lattice point) with its u-derivatives, and the lattice sum of a rational
//! function as the divided difference of `N g` over the denominator's roots,
//! in its confluent form where roots nearly coincide.

use super::{lanes, C, I, ONE, ZERO};
use std::f64::consts::PI;

/// Two roots closer than this fraction of the scale on which `g` varies are
/// treated as confluent: the neglected term of the derivative form is then
/// about `1e-10` of the sum, and the direct difference would lose no more
/// than `ε / 1e-5 ≈ 2e-11`.
const CONFLUENT: f64 = 1e-5;

/// `g(u, ξ)` and its first two derivatives in u.
#[derive(Debug, Clone, Copy)]
pub struct Green {
    /// `g`.
    pub g: C,
    /// `∂g/∂u`.
    pub dg: C,
    /// `∂²g/∂u²`.
    pub d2g: C,
}

/// The lattice point `k_m²` of period `period` nearest to `u`, and that
/// order m.
fn nearest_lattice(u: C, period: f64) -> (u64, f64) {
    let k = u.re.max(0.0).sqrt();
    let m = (k * period / (2.0 * PI)).round();
    let km = 2.0 * PI * m / period;
    (m as u64, km * km)
}

/// `e^{z} − 1`, accurate for small `|z|`.
fn expm1(z: C) -> C {
    let (x, y) = (z.re, z.im);
    let s = (0.5 * y).sin();
    C::new(x.exp_m1() * y.cos() - 2.0 * s * s, x.exp() * y.sin())
}

/// The exponentials of `g(u, ξ)`: `κ`, `ξ` reduced modulo the period,
/// `e^{iκξ}`, `e^{iκ(L−ξ)}`, `q = e^{iκL}` and `D = 1 − q`. `None` where `u`
/// lies on a lattice point (an undamped resonance), to working precision.
struct Parts {
    kappa: C,
    xi: f64,
    e1: C,
    e2: C,
    q: C,
    d: C,
}

fn parts(u: C, xi: f64, l: f64) -> Option<Parts> {
    let xi = reduce(xi, l);
    let mut kappa = lanes::sqrt(u);
    if kappa.im < 0.0 || (kappa.im == 0.0 && kappa.re < 0.0) {
        kappa = -kappa;
    }
    let e1 = if xi == 0.0 {
        ONE
    } else {
        (I * kappa * xi).exp()
    };
    let e2 = (I * kappa * (l - xi)).exp();
    // q = e^{iκξ} e^{iκ(L−ξ)}; D = 1 − q by expm1 (its real part as
    // `expm1(−Im κL) cos(Re κL) − 2 sin²(Re κL / 2)`), free of the
    // cancellation `1 − q` suffers near a lattice point.
    let q = e1 * e2;
    let kl = kappa * l;
    let d = -expm1(I * kl);
    // 1 − e^{iκL} vanishes on the lattice. Within 1e-10 of a lattice point
    // (relative to κL) the sum is dominated by one undamped pole whose
    // position f64 rounding alone moves by more than the distance: that is a
    // resonance on the bin, not a number.
    if kappa.norm() == 0.0 || d.norm() <= 1e-10 * (kl.norm() + 1.0) {
        return None;
    }
    Some(Parts {
        kappa,
        xi,
        e1,
        e2,
        q,
        d,
    })
}

/// `g(u, ξ)`, `ξ` reduced modulo the period first; `None` on a lattice
/// point.
pub fn green_value(u: C, xi: f64, period: f64) -> Option<C> {
    let p = parts(u, xi, period)?;
    Some(I * (0.5 * period) * (p.e1 + p.e2) / (p.d * p.kappa))
}

/// `g(u, ξ)` with its u-derivatives (for the confluent form of close
/// roots), `ξ` reduced modulo the period first; `None` on a lattice point.
pub fn green(u: C, xi: f64, period: f64) -> Option<Green> {
    let l = period;
    let Parts {
        kappa,
        xi,
        e1,
        e2,
        q,
        d,
    } = parts(u, xi, l)?;
    let n0 = e1 + e2;
    let n1 = I * (e1 * xi + e2 * (l - xi));
    let n2 = -(e1 * (xi * xi) + e2 * ((l - xi) * (l - xi)));
    let d1 = -I * l * q;
    let d2 = q * (l * l);
    let h0 = n0 / d;
    let h1 = (n1 - h0 * d1) / d;
    let h2 = (n2 - h1 * d1 * 2.0 - h0 * d2) / d;
    let c = I * (0.5 * l);
    let g0 = c * h0 / kappa;
    let g1 = c * (h1 / kappa - h0 / (kappa * kappa));
    let g2 = c * (h2 / kappa - h1 * 2.0 / (kappa * kappa) + h0 * 2.0 / (kappa * kappa * kappa));
    Some(Green {
        g: g0,
        dg: g1 / (2.0 * kappa),
        d2g: (g2 - g1 / kappa) / (4.0 * kappa * kappa),
    })
}

/// The scale over which `g(·, ξ)` changes by order one near `u`: the
/// smaller of the distance to the nearest lattice point and
/// `|u| / (1 + |κ| L)`.
fn green_scale(u: C, period: f64) -> f64 {
    let (_, lat) = nearest_lattice(u, period);
    let by_size = u.norm() / (1.0 + u.norm().sqrt() * period);
    (u - lat).norm().min(by_size)
}

/// `F(u) = N(u) g(u, ξ)` and its derivatives, with `N` given by ascending
/// coefficients (degree at most 1).
fn f_values(num: &[C], gr: Green, u: C) -> [C; 3] {
    let (n0, n1) = match num {
        [a] => (*a, ZERO),
        [a, b] => (*a + *b * u, *b),
        _ => unreachable!("numerators here are of degree 0 or 1"),
    };
    [
        n0 * gr.g,
        n1 * gr.g + n0 * gr.dg,
        n1 * gr.dg * 2.0 + n0 * gr.d2g,
    ]
}

/// `ξ` reduced to `[0, l)` (a remainder that rounds up to `l` is 0).
pub(crate) fn reduce(xi: f64, l: f64) -> f64 {
    let r = xi.rem_euclid(l);
    if r >= l {
        0.0
    } else {
        r
    }
}

/// Why an exact sum could not be formed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ExactFailure {
    /// A root lies on a lattice point: an undamped resonance of this
    /// circumferential order.
    Resonance {
        /// The circumferential order m (plate) or n (ring).
        order: u64,
    },
    /// The polynomial degenerates (every coefficient zero).
    Degenerate,
}

/// `Σ_{m∈Z} e^{i k_m ξ} N(k_m²) / D(k_m²)` for a denominator `D` of degree
/// one to three with the given roots and a numerator of lower degree (both
/// by ascending coefficients).
///
/// A lattice point that is a root of `D` to working precision (checked on
/// `D` itself, so a double root such as a rigid-body mode is caught however
/// its computed roots split) is an undamped resonance.
pub fn rational_lattice_sum(
    num: &[C],
    den: &[C],
    roots: &[C],
    xi: f64,
    period: f64,
) -> std::result::Result<C, ExactFailure> {
    let lead = *den.last().ok_or(ExactFailure::Degenerate)?;
    for &r in roots {
        let (order, v) = nearest_lattice(r, period);
        // Only a root within rounding of a lattice point can be one.
        if (r - v).norm() > 1e-6 * v.abs().max(r.norm()) {
            continue;
        }
        let (mut val, mut size, mut pow) = (ZERO, 0.0, 1.0);
        for c in den {
            val += c * pow;
            size += c.norm() * pow;
            pow *= v;
        }
        if val.norm() <= 64.0 * f64::EPSILON * size {
            return Err(ExactFailure::Resonance { order });
        }
    }
    let resonance = |u: C| ExactFailure::Resonance {
        order: nearest_lattice(u, period).0,
    };
    // F = N g and, where roots are confluent, its derivatives.
    let eval = |u: C| -> std::result::Result<[C; 3], ExactFailure> {
        green(u, xi, period)
            .map(|gr| f_values(num, gr, u))
            .ok_or_else(|| resonance(u))
    };
    let eval0 = |u: C| -> std::result::Result<C, ExactFailure> {
        let n = match num {
            [a] => *a,
            [a, b] => *a + *b * u,
            _ => return Err(ExactFailure::Degenerate),
        };
        green_value(u, xi, period)
            .map(|g| n * g)
            .ok_or_else(|| resonance(u))
    };
    let close = |a: C, b: C| -> bool {
        let mid = (a + b) * 0.5;
        let gap = (a - b).norm();
        // green_scale(mid) ≤ |mid|: most pairs are decided without it.
        gap <= CONFLUENT * mid.norm() && gap <= CONFLUENT * green_scale(mid, period)
    };
    // First divided difference F[a, b].
    let dd2 = |a: C, b: C| -> std::result::Result<C, ExactFailure> {
        if close(a, b) {
            Ok(eval((a + b) * 0.5)?[1])
        } else {
            Ok((eval0(a)? - eval0(b)?) / (a - b))
        }
    };
    let sum = match *roots {
        [u1] => eval0(u1)?,
        [u1, u2] => dd2(u1, u2)?,
        [u1, u2, u3] => {
            let (c12, c13, c23) = (close(u1, u2), close(u1, u3), close(u2, u3));
            // Two of the three pairs close: all three together.
            if [c12, c13, c23].iter().filter(|&&c| c).count() >= 2 {
                // All three together: F[a, b, c] ≈ F''(mean) / 2.
                eval((u1 + u2 + u3) / 3.0)?[2] * 0.5
            } else {
                // Order so that any close pair comes first and the third root
                // is far from both: F[a, b, c] = (F[a, b] − F[b, c]) / (a − c).
                let (a, b, c) = if c13 {
                    (u1, u3, u2)
                } else if c23 {
                    (u2, u3, u1)
                } else {
                    (u1, u2, u3)
                };
                (dd2(a, b)? - dd2(b, c)?) / (a - c)
            }
        }
        _ => return Err(ExactFailure::Degenerate),
    };
    Ok(sum / lead)
}
