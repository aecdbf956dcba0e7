//! The closed forms' vector kernels: the same sums as the scalar forms of
//! this module's parent, evaluated [`W`] lanes at a time with the
//! branch-free arithmetic of [`super::lanes`], compiled three times (AVX-512,
//! AVX2 with FMA, and the portable baseline) and chosen at run time.
//!
//! * [`plate_sums`]: lanes over frequency bins, one transverse order after
//!   another; each lane finds the roots of `P_n` itself (one complex square
//!   root), then `g` at both roots. At the drive line (`ξ = 0`) `g` needs
//!   one `sincos` and one `expm1` per root.
//! * [`rational_lanes`]: lanes with their own roots, numerator and `ξ`: the
//!   ring's sum over bins (roots from the scalar cubic) and the line maps
//!   of both models (one set of roots, lanes over points).
//!
//! A lane the vector form flags (a confluent pair of roots, a root near a
//! lattice point, arguments outside the lanes' range) is evaluated by the
//! scalar form, which also reports an undamped resonance; the two agree to
//! rounding (tests/exact_lanes.rs).

use super::lanes::{cdiv, cmul, csqrt, green};
use num_complex::Complex64;

type C = Complex64;

/// Lanes per chunk.
pub const W: usize = crate::lanes::LANES;

pub use crate::lanes::Isa;

/// Runs `$body` (an expression using only inlined lane code) compiled for
/// the detected instruction set.
macro_rules! dispatch {
    ($isa:expr, $f:ident, ($($arg:expr),*)) => {{
        #[cfg(target_arch = "x86_64")]
        {
            match $isa {
                // SAFETY: the features were detected at run time.
                Isa::Avx512 => unsafe { $f::avx512($($arg),*) },
                Isa::Avx2 => unsafe { $f::avx2($($arg),*) },
                Isa::Portable => $f::portable($($arg),*),
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            let _ = $isa;
            $f::portable($($arg),*)
        }
    }};
}

/// Defines a module `$name` with `portable`, `avx2` and `avx512` versions
/// of one inlined kernel.
macro_rules! kernel {
    ($name:ident, fn($($arg:ident : $ty:ty),*) $body:block) => {
        mod $name {
            #[allow(unused_imports)]
            use super::*;
            // `F`: fused multiply-adds in the polynomials (the AVX2 and
            // AVX-512 builds; the baseline has no FMA instruction).
            #[inline(always)]
            fn body<const F: bool>($($arg: $ty),*) $body
            pub fn portable($($arg: $ty),*) { body::<false>($($arg),*) }
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx2,fma")]
            pub unsafe fn avx2($($arg: $ty),*) { body::<true>($($arg),*) }
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx512f,avx512dq,avx2,fma")]
            pub unsafe fn avx512($($arg: $ty),*) { body::<true>($($arg),*) }
        }
    };
}

/// One transverse order's polynomial `P_n(u) = bx u² + b1 u + (c0 − ρhω²)`
/// (`bx ≠ 0`), by real and imaginary parts.
#[derive(Debug, Clone, Copy)]
pub struct Quadratic {
    /// `bx`.
    pub bx: [f64; 2],
    /// `b1`.
    pub b1: [f64; 2],
    /// `c0`, the constant term before `− ρhω²`.
    pub c0: [f64; 2],
}

/// Lane outputs: a complex value per lane and whether the lane is good.
#[derive(Debug, Clone, Copy)]
pub struct Out {
    /// Real parts.
    pub re: [f64; W],
    /// Imaginary parts.
    pub im: [f64; W],
    /// False where the scalar form must decide.
    pub ok: [bool; W],
}

impl Default for Out {
    fn default() -> Self {
        Out {
            re: [0.0; W],
            im: [0.0; W],
            ok: [false; W],
        }
    }
}

/// `S_n(ξ) = Σ_{m∈Z} e^{i k_m ξ} / P_n(k_m²)` in one lane (`mu = ρhω²`,
/// `0 ≤ ξ < l`). The roots by the cancellation-free quadratic formula,
/// `S = (F(u2) − F(u1)) / s` since `bx (u1 − u2) = −s`.
#[inline(always)]
fn plate_lane<const DRIVE: bool, const F: bool>(
    c: &Quadratic,
    mu: f64,
    xi: f64,
    l: f64,
) -> (f64, f64, bool) {
    let (b0r, b0i) = (c.c0[0] - mu, c.c0[1]);
    let [b1r, b1i] = c.b1;
    let [bxr, bxi] = c.bx;
    // disc = b1² − 4 bx b0.
    let (t1r, t1i) = cmul(b1r, b1i, b1r, b1i);
    let (t2r, t2i) = cmul(bxr, bxi, b0r, b0i);
    let (sr, si, ok_s) = csqrt(t1r - t2r * 4.0, t1i - t2i * 4.0);
    let flip = b1r * sr + b1i * si < 0.0;
    let sr = if flip { -sr } else { sr };
    let si = if flip { -si } else { si };
    let (qr, qi) = (-(b1r + sr) * 0.5, -(b1i + si) * 0.5);
    let (u1r, u1i) = cdiv(qr, qi, bxr, bxi);
    let (u2r, u2i) = cdiv(b0r, b0i, qr, qi);
    let (g1r, g1i, ok1) = green::<DRIVE, F>(u1r, u1i, xi, l);
    let (g2r, g2i, ok2) = green::<DRIVE, F>(u2r, u2i, xi, l);
    let (dr, di) = cdiv(g2r - g1r, g2i - g1i, sr, si);
    let (vr, vi) = (dr * (0.5 * l), di * (0.5 * l));
    // A confluent pair (|u1 − u2| ≤ 1e-5 |u1 + u2| / 2) takes the
    // derivative form of the scalar path.
    let (gr, gi) = (u1r - u2r, u1i - u2i);
    let (mr, mi) = (u1r + u2r, u1i + u2i);
    let apart = gr * gr + gi * gi > 0.25e-10 * (mr * mr + mi * mi);
    let ok = ok_s && ok1 && ok2 && apart && vr.is_finite() && vi.is_finite();
    (vr, vi, ok)
}

kernel!(plate_kernel, fn(c: &Quadratic, mu: &[f64; W], xi: f64, l: f64, drive: bool, out: &mut Out) {
    if drive {
        for i in 0..W {
            let (r, m, ok) = plate_lane::<true, F>(c, mu[i], xi, l);
            out.re[i] = r;
            out.im[i] = m;
            out.ok[i] = ok;
        }
    } else {
        for i in 0..W {
            let (r, m, ok) = plate_lane::<false, F>(c, mu[i], xi, l);
            out.re[i] = r;
            out.im[i] = m;
            out.ok[i] = ok;
        }
    }
});

/// `S_n(ξ)` for `W` lanes of `mu = ρhω²` (pad unused lanes with any
/// finite value), `0 ≤ ξ < l`.
pub fn plate_sums(isa: Isa, c: &Quadratic, mu: &[f64; W], xi: f64, l: f64, out: &mut Out) {
    dispatch!(isa, plate_kernel, (c, mu, xi, l, xi == 0.0, out))
}

/// Lanes of rational lattice sums: per lane up to three roots (`roots[j]`,
/// `j < count`), the numerator `n0 + n1 u`, the leading coefficient and
/// `ξ` in `[0, l)`.
#[derive(Debug, Clone, Copy)]
pub struct Rational {
    /// Number of roots, 1 to 3.
    pub count: usize,
    /// Roots: `[root][re/im][lane]`.
    pub roots: [[[f64; W]; 2]; 3],
    /// Numerator's constant term: `[re/im][lane]`.
    pub n0: [[f64; W]; 2],
    /// Numerator's linear term.
    pub n1: [[f64; W]; 2],
    /// Leading coefficient of the denominator.
    pub lead: [[f64; W]; 2],
    /// Separations, in `[0, l)`.
    pub xi: [f64; W],
}

impl Default for Rational {
    fn default() -> Self {
        Rational {
            count: 1,
            roots: [[[1.0; W]; 2]; 3],
            n0: [[1.0; W], [0.0; W]],
            n1: [[0.0; W]; 2],
            lead: [[1.0; W], [0.0; W]],
            xi: [0.0; W],
        }
    }
}

#[inline(always)]
fn rational_lane<const R: usize, const F: bool>(
    a: &Rational,
    i: usize,
    l: f64,
) -> (f64, f64, bool) {
    let mut f = [(0.0, 0.0); 3];
    let mut ok = true;
    for (j, fj) in f.iter_mut().enumerate().take(R) {
        let (ur, ui) = (a.roots[j][0][i], a.roots[j][1][i]);
        let (gr, gi, okj) = green::<false, F>(ur, ui, a.xi[i], l);
        let (nr, ni) = cmul(a.n1[0][i], a.n1[1][i], ur, ui);
        let (nr, ni) = (nr + a.n0[0][i], ni + a.n0[1][i]);
        let (vr, vi) = cmul(nr, ni, gr, gi);
        *fj = (vr * (0.5 * l), vi * (0.5 * l));
        ok &= okj;
    }
    let root = |j: usize| (a.roots[j][0][i], a.roots[j][1][i]);
    // F[u_j, u_k] and whether the pair is apart (not confluent).
    let dd = |x: (f64, f64), y: (f64, f64), fx: (f64, f64), fy: (f64, f64)| {
        let (gr, gi) = (x.0 - y.0, x.1 - y.1);
        let (mr, mi) = (x.0 + y.0, x.1 + y.1);
        let apart = gr * gr + gi * gi > 0.25e-10 * (mr * mr + mi * mi);
        let (v, w) = cdiv(fx.0 - fy.0, fx.1 - fy.1, gr, gi);
        (v, w, apart)
    };
    let (sr, si) = match R {
        1 => f[0],
        2 => {
            let (v, w, apart) = dd(root(0), root(1), f[0], f[1]);
            ok &= apart;
            (v, w)
        }
        _ => {
            let (v12, w12, a12) = dd(root(0), root(1), f[0], f[1]);
            let (v23, w23, a23) = dd(root(1), root(2), f[1], f[2]);
            let (u1, u3) = (root(0), root(2));
            let (gr, gi) = (u1.0 - u3.0, u1.1 - u3.1);
            let (mr, mi) = (u1.0 + u3.0, u1.1 + u3.1);
            let a13 = gr * gr + gi * gi > 0.25e-10 * (mr * mr + mi * mi);
            ok &= a12 && a23 && a13;
            cdiv(v12 - v23, w12 - w23, gr, gi)
        }
    };
    let (vr, vi) = cdiv(sr, si, a.lead[0][i], a.lead[1][i]);
    (vr, vi, ok && vr.is_finite() && vi.is_finite())
}

kernel!(rational_kernel, fn(a: &Rational, l: f64, out: &mut Out) {
    match a.count {
        1 => for i in 0..W {
            let (r, m, ok) = rational_lane::<1, F>(a, i, l);
            out.re[i] = r;
            out.im[i] = m;
            out.ok[i] = ok;
        },
        2 => for i in 0..W {
            let (r, m, ok) = rational_lane::<2, F>(a, i, l);
            out.re[i] = r;
            out.im[i] = m;
            out.ok[i] = ok;
        },
        _ => for i in 0..W {
            let (r, m, ok) = rational_lane::<3, F>(a, i, l);
            out.re[i] = r;
            out.im[i] = m;
            out.ok[i] = ok;
        },
    }
});

/// `Σ_{m∈Z} e^{i k_m ξ} N(k_m²) / D(k_m²)` per lane, period `l`.
pub fn rational_lanes(isa: Isa, a: &Rational, l: f64, out: &mut Out) {
    dispatch!(isa, rational_kernel, (a, l, out))
}

/// A lane's complex value.
pub fn lane(out: &Out, i: usize) -> C {
    C::new(out.re[i], out.im[i])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::plate::PlateParams;
    use crate::model::ring::{PressureForm, RingParams};

    /// On the reference tire (damped, no root near a lattice point) every
    /// lane stays in the vector form: the plate's orders 1..200 over 512
    /// bins to 3 kHz at the drive line and off it, and the ring's sum.
    #[test]
    fn the_reference_tire_keeps_every_lane() {
        let isa = Isa::detect();
        let p = PlateParams::reference();
        let ws: Vec<f64> = (1..=512)
            .map(|k| 2.0 * std::f64::consts::PI * (k as f64 * 3000.0 / 512.0))
            .collect();
        let mut out = Out::default();
        let mut flagged = 0;
        for n in 1..=200 {
            let (bx, b1, c0) = super::super::plate_coefs(&p, n);
            let quad = Quadratic {
                bx: [bx.re, bx.im],
                b1: [b1.re, b1.im],
                c0: [c0.re, c0.im],
            };
            for chunk in ws.chunks(W) {
                let mut mu = [0.0; W];
                for (m, &w) in mu.iter_mut().zip(chunk) {
                    *m = p.rho_h_kg_m2 * w * w;
                }
                for xi in [0.0, p.lx_m / 8.0] {
                    plate_sums(isa, &quad, &mu, xi, p.lx_m, &mut out);
                    flagged += out.ok.iter().filter(|&&ok| !ok).count();
                }
            }
        }
        assert_eq!(flagged, 0, "plate lanes handed to the scalar form");
        let r = RingParams::reference();
        let mut a = Rational {
            count: 3,
            ..Default::default()
        };
        for chunk in ws.chunks(W) {
            for (i, &w) in chunk.iter().enumerate() {
                let (num, den) = super::super::ring_rational(&r, PressureForm::Prestress, w);
                let roots = super::super::cubic_roots(den[3], den[2], den[1], den[0]);
                for (j, u) in roots.iter().enumerate() {
                    (a.roots[j][0][i], a.roots[j][1][i]) = (u.re, u.im);
                }
                (a.n0[0][i], a.n0[1][i]) = (num[0].re, num[0].im);
                (a.n1[0][i], a.n1[1][i]) = (num[1].re, num[1].im);
                (a.lead[0][i], a.lead[1][i]) = (den[3].re, den[3].im);
            }
            rational_lanes(isa, &a, 2.0 * std::f64::consts::PI, &mut out);
            flagged += out.ok.iter().filter(|&&ok| !ok).count();
        }
        assert_eq!(flagged, 0, "ring lanes handed to the scalar form");
    }
}
