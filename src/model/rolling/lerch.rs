//! Half-lattice sums `S_w(a) = Σ_{k≥0} w^k / (k + a)` on the unit circle
//! `|w| = 1`: Lerch's transcendent `Φ(w, 1, a)`, and at `w = 1` the
//! regularised `−ψ(a)` (digamma), which is what a combination
//! `Σ_r c_r S_1(a_r)` with `Σ_r c_r = 0` sums to.
//!
//! `S_w(a) = Σ_{k<M} w^k / (a + k) + w^M S_w(a + M)` moves the argument out
//! to `|a + M| ≥ reach`, `Re(a + M) ≥ 0`; there Watson's lemma on
//! `S_w(b) = ∫_0^∞ e^{−bt} / (1 − w e^{−t}) dt` gives
//! `S_w(b) ~ Σ_j H_j b^{−j−1}`, `H_j = j! [t^j] 1/(1 − w e^{−t})`, whose
//! terms fall like `j! / (ρ|b|)^j` with `ρ` the distance from `t = 0` to the
//! nearest zero of `1 − w e^{−t}` (`ρ = min(β, 2π − β)`, `w = e^{iβ}`); at
//! `ρ|b| ≥ 40` the smallest is below 1e-16 of the sum. At `w = 1`,
//! `ψ(b) ~ ln b − 1/(2b) − Σ B_{2k} / (2k b^{2k})` from `|b| ≥ 12`.

use num_complex::Complex64;
use std::f64::consts::PI;

type C = Complex64;

/// Most Watson terms; the series is cut where its terms stop falling.
const TERMS: usize = 64;
/// `ρ|b|` at which the asymptotic series is summed.
const REACH: f64 = 40.0;
/// The most terms the shift may sum: below `ρ = REACH / MAX_SHIFT` (2e-3)
/// the caller sums directly instead ([`HalfSum::usable`]).
const MAX_SHIFT: usize = 20_000;

/// `S_w` for one `w = e^{iβ}`, its series coefficients computed once.
#[derive(Debug, Clone)]
pub struct HalfSum {
    w: C,
    unit: bool,
    rho: f64,
    reach: f64,
    coef: Vec<C>,
    /// `w^k` for `k` up to the shifts most arguments need (real and
    /// imaginary parts apart, for the vectorised direct sum).
    pow_re: Vec<f64>,
    pow_im: Vec<f64>,
}

/// Lanes of the direct sum's accumulators (independent chains the compiler
/// vectorises).
const LANES: usize = 8;

/// `w^k` for `k < len`: products, taken afresh from the angle every 64
/// steps so that rounding does not build up.
fn powers(beta: f64, len: usize) -> (Vec<f64>, Vec<f64>) {
    let w = C::from_polar(1.0, beta);
    let (mut re, mut im) = (Vec::with_capacity(len), Vec::with_capacity(len));
    let mut wk = C::new(1.0, 0.0);
    for k in 0..len {
        if k % 64 == 0 {
            wk = C::from_polar(1.0, beta * k as f64);
        }
        re.push(wk.re);
        im.push(wk.im);
        wk *= w;
    }
    (re, im)
}

/// `Σ_k w^k / (a + k)` over the whole chunks of [`LANES`] of the powers
/// `pr + i pi`, compiled for the detected instruction set (the same
/// operations in the same order on every one: no fused multiply-adds).
fn direct_lanes(pr: &[f64], pi: &[f64], ar: f64, ai: f64) -> (f64, f64) {
    use crate::lanes::Isa;
    #[cfg(target_arch = "x86_64")]
    {
        match Isa::detect() {
            // SAFETY: the features were detected at run time.
            Isa::Avx512 => unsafe { direct_avx512(pr, pi, ar, ai) },
            Isa::Avx2 => unsafe { direct_avx2(pr, pi, ar, ai) },
            Isa::Portable => direct_body(pr, pi, ar, ai),
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        direct_body(pr, pi, ar, ai)
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn direct_avx2(pr: &[f64], pi: &[f64], ar: f64, ai: f64) -> (f64, f64) {
    direct_body(pr, pi, ar, ai)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq,avx2,fma")]
unsafe fn direct_avx512(pr: &[f64], pi: &[f64], ar: f64, ai: f64) -> (f64, f64) {
    direct_body(pr, pi, ar, ai)
}

/// [`direct_lanes`]' arithmetic: `1/(a + k) = (x − i a_im) / (x² + a_im²)`,
/// `x = Re a + k`, in [`LANES`] independent accumulators.
#[inline(always)]
fn direct_body(pr: &[f64], pi: &[f64], ar: f64, ai: f64) -> (f64, f64) {
    let ai2 = ai * ai;
    let mut sr = [0.0f64; LANES];
    let mut si = [0.0f64; LANES];
    for (c, (prc, pic)) in pr
        .chunks_exact(LANES)
        .zip(pi.chunks_exact(LANES))
        .enumerate()
    {
        let k0 = (c * LANES) as f64;
        for l in 0..LANES {
            let x = ar + (k0 + l as f64);
            let d = 1.0 / (x * x + ai2);
            let (ir, ii) = (x * d, -ai * d);
            sr[l] += prc[l] * ir - pic[l] * ii;
            si[l] += prc[l] * ii + pic[l] * ir;
        }
    }
    (sr.iter().sum(), si.iter().sum())
}

/// The table's length for a reach: the shift of an argument with `Re a`
/// down to about `−reach / 2`, and `w^M` after it.
fn table_len(reach: f64) -> usize {
    (1.5 * reach.min(MAX_SHIFT as f64)).ceil() as usize + 2
}

/// `β` in `[0, 2π)` and `ρ = min(β, 2π − β)`, the distance from `t = 0` to
/// the nearest zero of `1 − e^{iβ} e^{−t}`.
fn angle_and_reach(beta: f64) -> (f64, f64) {
    let b = beta.rem_euclid(2.0 * PI);
    (b, b.min(2.0 * PI - b))
}

/// `|b|` from which the series of a `w` at distance `ρ` is summed.
fn reach(rho: f64) -> f64 {
    (REACH / rho).max(12.0)
}

/// `B_{2k} / (2k)` for k = 1..8.
const DIGAMMA: [f64; 8] = [
    1.0 / 12.0,
    -1.0 / 120.0,
    1.0 / 252.0,
    -1.0 / 240.0,
    1.0 / 132.0,
    -691.0 / 32760.0,
    1.0 / 12.0,
    -3617.0 / 8160.0,
];

impl HalfSum {
    /// The sums for `w = e^{iβ}`.
    pub fn new(beta: f64) -> Self {
        let (b, rho) = angle_and_reach(beta);
        if rho == 0.0 {
            let (pow_re, pow_im) = powers(0.0, table_len(12.0));
            return Self {
                w: C::new(1.0, 0.0),
                unit: true,
                rho: 0.0,
                reach: 12.0,
                coef: Vec::new(),
                pow_re,
                pow_im,
            };
        }
        let w = C::from_polar(1.0, b);
        // 1/(1 − w e^{−t}) = Σ h_j t^j; with g = 1 − w e^{−t}, g_0 = 1 − w and
        // i! g_i = −w (−1)^i, H_j = j! h_j obeys
        // H_j = (w / g_0) Σ_{i=1..j} C(j, i) (−1)^i H_{j−i}.
        let g0 = C::new(1.0, 0.0) - w;
        let mut coef = vec![C::new(1.0, 0.0) / g0];
        let mut binom = vec![1.0f64];
        for j in 1..TERMS {
            let mut next = vec![1.0f64; j + 1];
            for i in 1..j {
                next[i] = binom[i - 1] + binom[i];
            }
            binom = next;
            let mut s = C::new(0.0, 0.0);
            for i in 1..=j {
                let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
                s += coef[j - i] * (binom[i] * sign);
            }
            coef.push(s * w / g0);
        }
        let reach = reach(rho);
        let (pow_re, pow_im) = powers(b, table_len(reach));
        Self {
            w,
            unit: false,
            rho,
            reach,
            coef,
            pow_re,
            pow_im,
        }
    }

    /// True at `w = 1`, where `S` is real on the real line and
    /// `S(conj a) = conj S(a)`.
    pub fn is_unit(&self) -> bool {
        self.unit
    }

    /// False when `w` lies so near 1 (but not at it) that the shift would
    /// exceed its bound.
    pub fn usable(&self) -> bool {
        self.unit || self.reach <= MAX_SHIFT as f64
    }

    /// [`HalfSum::usable`] of `w = e^{iβ}`, without its coefficients.
    pub fn usable_at(beta: f64) -> bool {
        let (_, rho) = angle_and_reach(beta);
        rho == 0.0 || reach(rho) <= MAX_SHIFT as f64
    }

    /// `S_w(a)`; at `w = 1` the regularised `−ψ(a)`.
    pub fn eval(&self, a: C) -> C {
        let mut m = if a.re < 0.0 { (-a.re).ceil() } else { 0.0 };
        let need = self.reach * self.reach - a.im * a.im;
        if need > 0.0 {
            m = m.max((need.sqrt() - a.re).ceil());
        }
        let m = m as usize;
        if m < self.pow_re.len() {
            let wm = C::new(self.pow_re[m], self.pow_im[m]);
            return self.direct(a, m) + wm * self.tail(a + m as f64);
        }
        let mut sum = C::new(0.0, 0.0);
        let mut wk = C::new(1.0, 0.0);
        for k in 0..m {
            sum += wk / (a + k as f64);
            wk *= self.w;
        }
        if m > 64 {
            // Many products: take w^M afresh.
            wk = C::from_polar(1.0, self.w.arg() * m as f64);
        }
        sum + wk * self.tail(a + m as f64)
    }

    /// `Σ_{k<m} w^k / (a + k)` from the table of powers, in [`LANES`]
    /// independent accumulators: `1/(a + k) = (x − i a_im) / (x² + a_im²)`,
    /// `x = Re a + k`.
    fn direct(&self, a: C, m: usize) -> C {
        let (pr, pi) = (&self.pow_re[..m], &self.pow_im[..m]);
        let (re, im) = direct_lanes(pr, pi, a.re, a.im);
        let mut sum = C::new(re, im);
        for k in m / LANES * LANES..m {
            sum += C::new(pr[k], pi[k]) / (a + k as f64);
        }
        sum
    }

    /// The asymptotic series at `|b| ≥ reach`, `Re b ≥ 0`.
    fn tail(&self, b: C) -> C {
        let inv = C::new(1.0, 0.0) / b;
        if self.unit {
            let inv2 = inv * inv;
            let mut p = inv2;
            let mut s = C::new(0.0, 0.0);
            for c in DIGAMMA {
                s += p * c;
                p *= inv2;
            }
            // ln b without the square root of norm().
            let ln = C::new(0.5 * b.norm_sqr().ln(), b.im.atan2(b.re));
            return -(ln - inv * 0.5 - s);
        }
        // Optimal truncation: the terms fall while j < ρ|b|.
        let terms = ((self.rho * b.norm()) as usize).clamp(1, self.coef.len());
        // Sizes in the L1 norm: no square roots in the loop.
        let mut p = inv;
        let mut sum = C::new(0.0, 0.0);
        let mut small = 0;
        for c in &self.coef[..terms] {
            let t = c * p;
            sum += t;
            // Two terms in a row below rounding (some H_j vanish).
            small = if t.l1_norm() <= 1e-17 * sum.l1_norm() {
                small + 1
            } else {
                0
            };
            if small == 2 {
                break;
            }
            p *= inv;
        }
        sum
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `Σ_k w^k/(k+a)` by direct summation of 2^20 terms, the rest by
    /// summation by parts to second order (error `O(N⁻³ |1 − w|⁻³)`).
    fn brute(beta: f64, a: C) -> C {
        let w = C::from_polar(1.0, beta);
        let n = 1usize << 20;
        let mut s = C::new(0.0, 0.0);
        for k in 0..n {
            s += C::from_polar(1.0, beta * k as f64) / (a + k as f64);
        }
        let wn = C::from_polar(1.0, beta * n as f64);
        let one = C::new(1.0, 0.0);
        let (f0, f1) = (one / (a + n as f64), one / (a + (n + 1) as f64));
        s + wn * f0 / (one - w) + wn * w * (f1 - f0) / ((one - w) * (one - w))
    }

    #[test]
    fn lerch_matches_direct_summation() {
        for &beta in &[PI, 0.5, 2.0, 4.0, 6.0, 0.1] {
            let h = HalfSum::new(beta);
            for &a in &[
                C::new(3.5, 0.2),
                C::new(-7.3, 1.1),
                C::new(150.0, -40.0),
                C::new(0.7, 60.0),
                C::new(-30.0, -2.0),
            ] {
                let e = h.eval(a);
                let r = brute(beta, a);
                assert!(
                    (e - r).norm() <= 1e-11 * r.norm(),
                    "beta {beta} a {a}: {e} vs {r}"
                );
            }
        }
    }

    #[test]
    fn the_table_of_powers_and_the_walk_past_it_agree_with_direct_summation() {
        // Arguments whose shift falls inside the table of powers (the
        // vectorised sum) and far past it (the walk), for a w near 1 where
        // the shift is long.
        for &beta in &[0.05, 0.3, -0.05] {
            let h = HalfSum::new(beta);
            let len = h.pow_re.len() as f64;
            for &a in &[
                C::new(0.3, 0.01),
                C::new(-0.4 * len, 0.3),
                C::new(-2.0 * len, -0.7),
                C::new(-len - 0.5, 0.2),
            ] {
                let e = h.eval(a);
                let r = brute(beta, a);
                assert!(
                    (e - r).norm() <= 1e-10 * r.norm(),
                    "beta {beta} a {a}: {e} vs {r}"
                );
            }
        }
    }

    #[test]
    fn digamma_differences_match_direct_summation() {
        let h = HalfSum::new(0.0);
        for &(a, b) in &[
            (C::new(3.5, 0.2), C::new(-7.3, 1.1)),
            (C::new(150.0, -40.0), C::new(0.7, 60.0)),
        ] {
            let e = h.eval(a) - h.eval(b);
            let n = 1usize << 22;
            let mut s = C::new(0.0, 0.0);
            for k in 0..n {
                s += C::new(1.0, 0.0) / (a + k as f64) - C::new(1.0, 0.0) / (b + k as f64);
            }
            // The tail Σ_{k≥n} (1/(k+a) − 1/(k+b)) ≈ (b − a)/n.
            s += (b - a) / n as f64;
            assert!((e - s).norm() <= 1e-9 * s.norm(), "{a} {b}: {e} vs {s}");
        }
    }
}
