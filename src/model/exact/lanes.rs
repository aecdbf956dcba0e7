//! Branch-free per-lane arithmetic for the closed forms' vector kernels:
//! every function here is straight-line f64 code (selects, no calls, no
//! table lookups) so that a loop applying it across an array of lanes
//! vectorises, at whatever width the enclosing `target_feature` allows.
//!
//! * `sincos`: Cody–Waite reduction by π/2 in three parts (exact products
//!   for `|k| < 2^20`, so `|x| <` [`TRIG_MAX`]) and the classic minimax
//!   kernels on `[−π/4, π/4]`, about 1 ulp.
//! * `exp_expm1` of a non-positive argument: reduction by ln 2 (two parts),
//!   one Taylor polynomial of `e^r − 1` to degree 13 on `|r| ≤ ln2/2`
//!   (truncation 1e-17 relative), and `2^k` built from its bits; `expm1`
//!   as `2^k p + (2^k − 1)`, so it keeps full relative accuracy near 0.
//! * `csqrt`: the principal square root without cancellation.
//! * `green`: `g(u, ξ)` of docs/model.md §6, every exponential bounded by
//!   1 and `1 − e^{iκL}` formed from `expm1` and `sin²(Re κL/2)`: near an
//!   undamped resonance it carries no cancellation.
//!
//! Each result comes with a flag: a lane whose input lies outside the range
//! these forms are accurate on (a huge trigonometric argument, a value near
//! the f64 limits, a near-lattice root) is flagged, and the caller
//! evaluates it with the scalar form instead.

/// `1.5 · 2^52`: adding and subtracting it rounds to the nearest integer
/// (`|x| < 2^51`), and the sum's low bits hold that integer.
const MAGIC: f64 = 6755399441055744.0;

/// Largest trigonometric argument the three-part reduction is exact for.
pub const TRIG_MAX: f64 = 1.6e6;

/// Magnitudes inside which squares and products of two lane values stay
/// normal f64 numbers.
const BIG: f64 = 1e140;
const SMALL: f64 = 1e-140;

/// `sin r = r + r z (S1 + z S2 + …)`, `z = r²`, on `[−π/4, π/4]`.
const SIN: [f64; 6] = [
    -1.66666666666666324348e-01,
    8.33333333332248946124e-03,
    -1.98412698298579493134e-04,
    2.75573137070700676789e-06,
    -2.50507602534068634195e-08,
    1.58969099521155010221e-10,
];

/// `cos r = 1 − z/2 + z² (C1 + z C2 + …)`.
const COS: [f64; 6] = [
    4.16666666666666019037e-02,
    -1.38888888888741095749e-03,
    2.48015872894767294178e-05,
    -2.75573143513906633035e-07,
    2.08757232129817482790e-09,
    -1.13596475577881948265e-11,
];

/// `(e^r − 1) / r = 1 + r/2! + r²/3! + … + r^12/13!`.
const EXPM1: [f64; 13] = [
    1.0,
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5040.0,
    1.0 / 40320.0,
    1.0 / 362880.0,
    1.0 / 3628800.0,
    1.0 / 39916800.0,
    1.0 / 479001600.0,
    1.0 / 6227020800.0,
];

/// `c[0] + x c[1] + x² c[2] + …` by Horner's rule (unrolled: `N` is fixed),
/// with fused multiply-adds where `F` (the AVX2 and AVX-512 kernels; the
/// portable one has no FMA instruction).
#[inline(always)]
fn horner<const F: bool, const N: usize>(x: f64, c: &[f64; N]) -> f64 {
    let mut acc = c[N - 1];
    for k in (0..N - 1).rev() {
        acc = if F {
            acc.mul_add(x, c[k])
        } else {
            acc * x + c[k]
        };
    }
    acc
}

#[inline(always)]
fn select(c: bool, a: f64, b: f64) -> f64 {
    if c {
        a
    } else {
        b
    }
}

/// `(sin x, cos x)` for `|x| <` [`TRIG_MAX`].
#[inline(always)]
pub fn sincos<const F: bool>(x: f64) -> (f64, f64) {
    const TWO_OVER_PI: f64 = std::f64::consts::FRAC_2_PI;
    const PIO2_1: f64 = 1.57079632673412561417e+00;
    const PIO2_2: f64 = 6.07710050630396597660e-11;
    const PIO2_2T: f64 = 2.02226624879595063154e-21;
    let t = x * TWO_OVER_PI + MAGIC;
    let quad = t.to_bits();
    let k = t - MAGIC;
    let r = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_2T;
    let z = r * r;
    let s = r + r * z * horner::<F, 6>(z, &SIN);
    let c = 1.0 - 0.5 * z + z * z * horner::<F, 6>(z, &COS);
    // x = r + k π/2: quadrant k mod 4 swaps and negates.
    let swap = quad & 1 != 0;
    let (sv, cv) = (select(swap, c, s), select(swap, s, c));
    let sin = f64::from_bits(sv.to_bits() ^ ((quad & 2) << 62));
    let cos = f64::from_bits(cv.to_bits() ^ (((quad + 1) & 2) << 62));
    (sin, cos)
}

/// `(e^x, e^x − 1)` for `x ≤ 0`; below −700 they are `(0, −1)`.
#[inline(always)]
pub fn exp_expm1<const F: bool>(x: f64) -> (f64, f64) {
    const INV_LN2: f64 = std::f64::consts::LOG2_E;
    const LN2_HI: f64 = 6.93147180369123816490e-01;
    const LN2_LO: f64 = 1.90821492927058770002e-10;
    let under = x < -700.0;
    let x = select(under, 0.0, x);
    let t = x * INV_LN2 + MAGIC;
    let k = t - MAGIC;
    let r = (x - k * LN2_HI) - k * LN2_LO;
    // e^r − 1 = r + r²/2! + … + r^13/13!.
    let p = r * horner::<F, 13>(r, &EXPM1);
    // 2^k from its exponent bits: the low bits of t are k (two's complement).
    let two_k = f64::from_bits(t.to_bits().wrapping_add(1023) << 52);
    let e = two_k * (1.0 + p);
    let em1 = two_k * p + (two_k - 1.0);
    (select(under, 0.0, e), select(under, -1.0, em1))
}

/// The principal square root of `a + ib` (`Re ≥ 0`), and whether `|a|`,
/// `|b|` lie where it is accurate (the larger in `[1e-140, 1e140]`).
#[inline(always)]
pub fn csqrt(a: f64, b: f64) -> (f64, f64, bool) {
    let m = a.abs().max(b.abs());
    let ok = m > SMALL && m < BIG;
    let r = (a * a + b * b).sqrt();
    let t = (0.5 * (r + a.abs())).sqrt();
    let half_inv = 0.5 / t;
    let other = b.abs() * half_inv;
    let neg = a < 0.0;
    let re = select(neg, other, t);
    let im = select(neg, t.copysign(b), b * half_inv);
    (re, im, ok)
}

/// The principal square root of `z`: [`csqrt`] where it is accurate, the
/// polar form elsewhere. The scalar forms take their roots through this, so
/// that a root is the same number on both paths: near an undamped
/// resonance the sum amplifies a root's last bit by about `1/η`.
pub fn sqrt(z: num_complex::Complex64) -> num_complex::Complex64 {
    let (re, im, ok) = csqrt(z.re, z.im);
    if ok {
        num_complex::Complex64::new(re, im)
    } else {
        z.sqrt()
    }
}

/// `a / b` by [`cdiv`], as the lanes divide (where it stays finite).
pub fn div(a: num_complex::Complex64, b: num_complex::Complex64) -> num_complex::Complex64 {
    let (re, im) = cdiv(a.re, a.im, b.re, b.im);
    if re.is_finite() && im.is_finite() {
        num_complex::Complex64::new(re, im)
    } else {
        a / b
    }
}

/// `(a + ib) / (c + id)`.
#[inline(always)]
pub fn cdiv(a: f64, b: f64, c: f64, d: f64) -> (f64, f64) {
    let inv = 1.0 / (c * c + d * d);
    ((a * c + b * d) * inv, (b * c - a * d) * inv)
}

/// `(a + ib)(c + id)`.
#[inline(always)]
pub fn cmul(a: f64, b: f64, c: f64, d: f64) -> (f64, f64) {
    (a * c - b * d, a * d + b * c)
}

/// `g(u, ξ) · 2/L = i (e^{iκξ} + e^{iκ(L−ξ)}) / (κ D)`, `D = −expm1(iκL)`
/// (`κ = √u`, `Im κ ≥ 0`) for `0 ≤ ξ < L`, with `DRIVE` meaning `ξ = 0`:
/// the scalar form's arithmetic, with the same trigonometric arguments
/// (`Re κ ξ`, `Re κ (L − ξ)`, `Re κ L / 2`), so that near a lattice point,
/// where `D` is small and the sum amplifies each argument's rounding, both
/// paths round alike. `D`'s real part is `−expm1(−Im κ L) cos(Re κ L) +
/// 2 sin²(Re κ L / 2)`, free of cancellation. The flag is false where the
/// lane must be evaluated by the scalar form: `u` near the f64 limits or
/// near a lattice point (`|D|` within about `1e-6 (|κ|L + 1)`, where the scalar form
/// decides whether it is an undamped resonance), a trigonometric argument
/// beyond [`TRIG_MAX`], or a result not finite.
#[inline(always)]
pub fn green<const DRIVE: bool, const F: bool>(
    u_re: f64,
    u_im: f64,
    xi: f64,
    l: f64,
) -> (f64, f64, bool) {
    let (kr, ki, ok_u) = csqrt(u_re, u_im);
    // Im κ ≥ 0: the decaying root.
    let flip = ki < 0.0 || (ki == 0.0 && kr < 0.0);
    let kr = select(flip, -kr, kr);
    let ki = select(flip, -ki, ki);
    let (sh, ch) = sincos::<F>(kr * (0.5 * l));
    let (e, em1) = exp_expm1::<F>(-ki * l);
    // e^{iκL} = e (cos y + i sin y), y = Re κ L, from the half angle.
    let (cy, sy) = (1.0 - 2.0 * sh * sh, 2.0 * sh * ch);
    let d_re = -(em1 * cy) + 2.0 * sh * sh;
    let d_im = -(e * sy);
    // e^{iκξ} + e^{iκ(L−ξ)}.
    let (n_re, n_im, ok_x) = if DRIVE {
        (1.0 + e * cy, e * sy, true)
    } else {
        let (a1, a2) = (kr * xi, kr * (l - xi));
        let (s1, c1) = sincos::<F>(a1);
        let (s2, c2) = sincos::<F>(a2);
        let (p1, _) = exp_expm1::<F>(-ki * xi);
        let (p2, _) = exp_expm1::<F>(-ki * (l - xi));
        (
            p1 * c1 + p2 * c2,
            p1 * s1 + p2 * s2,
            a1.abs() < TRIG_MAX && a2.abs() < TRIG_MAX,
        )
    };
    let (den_re, den_im) = cmul(d_re, d_im, kr, ki);
    let (q_re, q_im) = cdiv(n_re, n_im, den_re, den_im);
    // × i.
    let (g_re, g_im) = (-q_im, q_re);
    // |D| > 1e-6 (|κ|L + 1), by squares: (|κ|L + 1)² ≤ 2 (|κ|²L² + 1).
    let k2 = (kr * kr + ki * ki) * (l * l);
    let d2 = d_re * d_re + d_im * d_im;
    let ok = ok_u
        && ok_x
        && (kr * (0.5 * l)).abs() < TRIG_MAX
        && d2 > 2e-12 * (k2 + 1.0)
        && g_re.is_finite()
        && g_im.is_finite();
    (g_re, g_im, ok)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sincos_matches_libm_over_the_reduction_range() {
        let mut worst: f64 = 0.0;
        let mut x = -TRIG_MAX;
        while x < TRIG_MAX {
            for y in [x, x * 1e-3, x * 1e-6, x * 1e-9] {
                let (s, c) = sincos::<false>(y);
                let (sf, cf) = sincos::<true>(y);
                worst = worst.max((sf - y.sin()).abs()).max((cf - y.cos()).abs());
                worst = worst.max((s - y.sin()).abs()).max((c - y.cos()).abs());
            }
            x += 997.13;
        }
        assert!(worst < 4e-16, "sincos error {worst:e}");
    }

    #[test]
    fn exp_and_expm1_match_libm() {
        let mut x = 0.0f64;
        while x > -720.0 {
            let (e, m) = exp_expm1::<false>(x);
            let (re, rm) = (x.exp(), x.exp_m1());
            if x < -700.0 {
                // Flushed: e^x < 1e-304.
                assert!(e == 0.0 && m == -1.0, "exp({x}) flushes");
                x = x * 1.01 - 0.1;
                continue;
            }
            assert!(
                (e - re).abs() <= 4e-16 * re.max(1e-300),
                "exp({x}) {e:e} vs {re:e}"
            );
            assert!(
                (m - rm).abs() <= 4e-16 * rm.abs(),
                "expm1({x}) {m:e} vs {rm:e}"
            );
            x = if x > -1e-3 {
                x * 1.7 - 1e-12
            } else {
                x * 1.01 - 0.1
            };
        }
    }

    #[test]
    fn csqrt_matches_num_complex() {
        for (a, b) in [
            (4.0, 0.0),
            (-4.0, 0.0),
            (-4.0, -0.0),
            (3.0, -4.0),
            (-3.0, 4.0),
            (1e-3, 1e9),
        ] {
            let (re, im, ok) = csqrt(a, b);
            let z = num_complex::Complex64::new(a, b).sqrt();
            assert!(ok);
            assert!(
                (re - z.re).abs() + (im - z.im).abs() <= 1e-15 * z.norm(),
                "√({a} + {b}i)"
            );
        }
    }
}
