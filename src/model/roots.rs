//! Roots of polynomials and of scalar functions, one home for the root
//! finders of the models: the eigenvalues of a companion matrix (complex
//! Schur form) as starts, and Newton's method to polish them on the
//! function itself.
//!
//! The time-domain modes (a real quartic per order), the rolling ring's
//! quadratic eigenproblem (polished on its determinant) and the closed
//! forms at speed (a complex polynomial in the signed order) all go
//! through [`newton`]; [`companion_eigenvalues`] and [`polynomial_roots`]
//! serve the polynomials.

use nalgebra::{DMatrix, Schur};
use num_complex::Complex64;

type C = Complex64;

/// When Newton's method stops: after `max_steps` steps, at a zero
/// derivative, or at a step of at most `rel` times `|x|` (or times
/// `max(|x|, 1)` with `floor_one`).
#[derive(Debug, Clone, Copy)]
pub struct Stop {
    /// Most steps.
    pub max_steps: usize,
    /// Relative size of the last step.
    pub rel: f64,
    /// Measure the step against `max(|x|, 1)` rather than `|x|`.
    pub floor_one: bool,
}

/// Newton's method from `x`: `f(x)` gives the value and the derivative.
pub fn newton(mut x: C, stop: Stop, f: impl Fn(C) -> (C, C)) -> C {
    for _ in 0..stop.max_steps {
        let (v, d) = f(x);
        if d.norm() == 0.0 {
            break;
        }
        let step = v / d;
        x -= step;
        let scale = if stop.floor_one {
            x.norm().max(1.0)
        } else {
            x.norm()
        };
        if step.norm() <= stop.rel * scale {
            break;
        }
    }
    x
}

/// The value and the derivative of the polynomial `Σ a_k x^k` (constant
/// term first) at `x`, by Horner's scheme.
pub fn poly_eval(a: &[C], x: C) -> (C, C) {
    let mut v = C::new(0.0, 0.0);
    let mut d = C::new(0.0, 0.0);
    for c in a.iter().rev() {
        d = d * x + v;
        v = v * x + c;
    }
    (v, d)
}

/// The eigenvalues of the companion matrix of `Σ a_k x^k` (constant term
/// first, leading coefficient non-zero): the polynomial's roots to the
/// accuracy of the complex Schur form, as starts for [`newton`]. Empty
/// where the Schur iteration does not converge.
pub fn companion_eigenvalues(a: &[C]) -> Vec<C> {
    let deg = a.len() - 1;
    let lead = a[deg];
    let mut m = DMatrix::<C>::zeros(deg, deg);
    for i in 1..deg {
        m[(i, i - 1)] = C::new(1.0, 0.0);
    }
    for i in 0..deg {
        m[(i, deg - 1)] = -a[i] / lead;
    }
    Schur::new(m)
        .eigenvalues()
        .map(|v| v.iter().copied().collect())
        .unwrap_or_default()
}

/// The eigenvalues of the companion matrix of the real monic quartic
/// `x⁴ + h_3 x³ + h_2 x² + h_1 x + h_0` (`h` constant term first), by the
/// real Schur form: the starts of the time-domain modes' roots, whose real
/// coefficients keep the real form (conjugate pairs come out as pairs).
pub fn real_quartic_companion_eigenvalues(h: [f64; 4]) -> [C; 4] {
    let comp = nalgebra::Matrix4::new(
        0.0, 0.0, 0.0, -h[0], //
        1.0, 0.0, 0.0, -h[1], //
        0.0, 1.0, 0.0, -h[2], //
        0.0, 0.0, 1.0, -h[3],
    );
    let ev = comp.complex_eigenvalues();
    [ev[0], ev[1], ev[2], ev[3]]
}

/// The roots of `Σ a_k x^k` (constant term first, leading coefficient
/// non-zero): [`companion_eigenvalues`], each polished by [`newton`] on the
/// polynomial.
pub fn polynomial_roots(a: &[C], stop: Stop) -> Vec<C> {
    companion_eigenvalues(a)
        .into_iter()
        .map(|x| newton(x, stop, |x| poly_eval(a, x)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `(x − 1)(x + 2)(x − 3i)` expanded, against its roots.
    #[test]
    fn roots_of_a_product_of_known_factors() {
        let roots = [C::new(1.0, 0.0), C::new(-2.0, 0.0), C::new(0.0, 3.0)];
        let mut a = vec![C::new(1.0, 0.0)];
        for r in roots {
            // a(x) (x − r): new_k = a_{k−1} − r a_k.
            let mut next = vec![C::new(0.0, 0.0); a.len() + 1];
            for (k, &c) in a.iter().enumerate() {
                next[k + 1] += c;
                next[k] -= r * c;
            }
            a = next;
        }
        let stop = Stop {
            max_steps: 50,
            rel: 1e-16,
            floor_one: true,
        };
        let mut got = polynomial_roots(&a, stop);
        got.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        let mut want = roots.to_vec();
        want.sort_by(|x, y| x.re.total_cmp(&y.re).then(x.im.total_cmp(&y.im)));
        for (g, w) in got.iter().zip(&want) {
            assert!((g - w).norm() < 1e-13, "{g} against {w}");
        }
        assert_eq!(got.len(), 3);
    }

    /// Newton on `x² − 2` from 1 reaches √2, and stops at a zero
    /// derivative instead of dividing by it.
    #[test]
    fn newton_converges_and_stops_at_a_flat_point() {
        let stop = Stop {
            max_steps: 50,
            rel: 1e-15,
            floor_one: false,
        };
        let r = newton(C::new(1.0, 0.0), stop, |x| (x * x - 2.0, 2.0 * x));
        assert!((r.re - 2f64.sqrt()).abs() < 1e-15 && r.im == 0.0, "{r}");
        let flat = newton(C::new(0.0, 0.0), stop, |x| (x * x - 2.0, 2.0 * x));
        assert_eq!(flat, C::new(0.0, 0.0));
    }
}
