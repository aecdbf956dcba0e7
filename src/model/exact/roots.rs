//! The denominators' roots: the quadratic in its cancellation-free form,
//! the cubic by Cardano's formula and Newton steps on the undeflated
//! polynomial.

use super::{lanes, ExactFailure, C, ONE, ZERO};

/// The roots of `a u² + b u + c` (one root where `a = 0`), in the
/// cancellation-free form.
pub fn quadratic_roots(a: C, b: C, c: C) -> std::result::Result<Vec<C>, ExactFailure> {
    if a == ZERO {
        if b == ZERO {
            return Err(ExactFailure::Degenerate);
        }
        return Ok(vec![-c / b]);
    }
    // The same operations as the vector path's lanes (blocks::plate_lane).
    let mut s = lanes::sqrt(b * b - a * c * 4.0);
    if b.re * s.re + b.im * s.im < 0.0 {
        s = -s;
    }
    let q = -(b + s) * 0.5;
    if q == ZERO {
        // b = 0 and c = 0: a double root at 0.
        return Ok(vec![ZERO, ZERO]);
    }
    Ok(vec![lanes::div(q, a), lanes::div(c, q)])
}

/// The three roots of `c3 u³ + c2 u² + c1 u + c0` (`c3 ≠ 0`): Cardano's
/// formula, then Newton steps on the original polynomial.
pub fn cubic_roots(c3: C, c2: C, c1: C, c0: C) -> [C; 3] {
    let (b, c, d) = (c2 / c3, c1 / c3, c0 / c3);
    // Depressed cubic t³ + p t + q, u = t − b/3.
    let p = c - b * b / 3.0;
    let q = b * b * b * (2.0 / 27.0) - b * c / 3.0 + d;
    let disc = (q * q * 0.25 + p * p * p / 27.0).sqrt();
    // Take the larger of −q/2 ± √disc for the cube root (no cancellation).
    let w = {
        let a = -q * 0.5 + disc;
        let b2 = -q * 0.5 - disc;
        if a.norm() >= b2.norm() {
            a
        } else {
            b2
        }
    };
    let omega = C::new(-0.5, 3f64.sqrt() / 2.0);
    let s = w.powf(1.0 / 3.0);
    let mut roots = [ZERO; 3];
    let mut rot = ONE;
    for r in roots.iter_mut() {
        let sk = s * rot;
        let t = if sk == ZERO {
            ZERO
        } else {
            sk - p / (sk * 3.0)
        };
        *r = t - b / 3.0;
        rot *= omega;
    }
    let poly = |u: C| ((u + b) * u + c) * u + d;
    let dpoly = |u: C| (u * 3.0 + b * 2.0) * u + c;
    for r in roots.iter_mut() {
        for _ in 0..3 {
            let dp = dpoly(*r);
            if dp == ZERO {
                break;
            }
            let step = poly(*r) / dp;
            if !(step.re.is_finite() && step.im.is_finite()) {
                break;
            }
            *r -= step;
            if step.norm() <= f64::EPSILON * r.norm() {
                break;
            }
        }
    }
    roots
}
