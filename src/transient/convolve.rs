//! A sampled history's kernels: the hold's `κ(z)` and `ψ(z)`, and the
//! convolution of the force with the kernels, direct for short forces and
//! by FFT (padded so that nothing wraps) for long ones.

use super::C;
use rustfft::FftPlanner;

/// Forces of at most this many samples are convolved directly.
const DIRECT_CONVOLUTION_MAX: usize = 256;

/// `κ(z) / Δt = (2 sinh(z/2) / z)²`: the triangle of half-width Δt seen by
/// a mode of exponent `z / Δt`.
pub fn hold_kappa(z: C) -> C {
    if z.norm() < 0.5 {
        // Σ_k 2 z^{2k} / (2k + 2)!
        let z2 = z * z;
        let mut term = C::new(1.0, 0.0);
        let mut sum = term;
        for k in 1..12 {
            let k = k as f64;
            term = term * z2 / ((2.0 * k + 1.0) * (2.0 * k + 2.0));
            sum += term;
        }
        sum
    } else {
        let h = (z * 0.5).exp() - (-z * 0.5).exp();
        (h / z) * (h / z)
    }
}

/// `ψ(z) = (e^z − 1 − z) / z²`: the triangle's rising half, seen at its
/// peak.
pub fn hold_psi(z: C) -> C {
    if z.norm() < 0.5 {
        // Σ_k z^k / (k + 2)!
        let mut term = C::new(0.5, 0.0);
        let mut sum = term;
        for k in 1..20 {
            term = term * z / (k as f64 + 2.0);
            sum += term;
        }
        sum
    } else {
        (z.exp() - 1.0 - z) / (z * z)
    }
}

/// `Σ_{j ≤ k} f_j g_{k−j}` for `k < n`: direct for short `f`, else by FFT
/// (rustfft, f64) padded to at least `len(f) + n − 1` so nothing wraps.
/// Two kernels at once (`g1`, `g2`).
pub fn convolve2(f: &[f64], g1: &[f64], g2: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let n = g1.len();
    let f = &f[..f.len().min(n)];
    // Leading zeros shift the result (so that nothing, not even FFT
    // rounding, appears before the force); trailing zeros add nothing.
    let Some(lead) = f.iter().position(|&v| v != 0.0) else {
        return (vec![0.0; n], vec![0.0; n]);
    };
    let last = f.iter().rposition(|&v| v != 0.0).map_or(0, |i| i + 1);
    if lead > 0 {
        let (t1, t2) = convolve2(&f[lead..last], &g1[..n - lead], &g2[..n - lead]);
        let pad = |t: Vec<f64>| {
            let mut v = vec![0.0; lead];
            v.extend(t);
            v
        };
        return (pad(t1), pad(t2));
    }
    let f = &f[..last];
    if f.len() <= DIRECT_CONVOLUTION_MAX {
        let (mut y1, mut y2) = (vec![0.0; n], vec![0.0; n]);
        for (j, &fj) in f.iter().enumerate() {
            if fj == 0.0 {
                continue;
            }
            for k in j..n {
                y1[k] += fj * g1[k - j];
                y2[k] += fj * g2[k - j];
            }
        }
        return (y1, y2);
    }
    let len = (f.len() + n - 1).next_power_of_two();
    let mut planner = FftPlanner::<f64>::new();
    let fwd = planner.plan_fft_forward(len);
    let inv = planner.plan_fft_inverse(len);
    let mut fs: Vec<C> = (0..len)
        .map(|i| C::new(f.get(i).copied().unwrap_or(0.0), 0.0))
        .collect();
    // Both real kernels in one complex transform: g1 + i g2.
    let mut gs: Vec<C> = (0..len)
        .map(|i| {
            C::new(
                g1.get(i).copied().unwrap_or(0.0),
                g2.get(i).copied().unwrap_or(0.0),
            )
        })
        .collect();
    fwd.process(&mut fs);
    fwd.process(&mut gs);
    for (g, f) in gs.iter_mut().zip(&fs) {
        *g *= *f;
    }
    inv.process(&mut gs);
    let scale = 1.0 / len as f64;
    (
        gs[..n].iter().map(|c| c.re * scale).collect(),
        gs[..n].iter().map(|c| c.im * scale).collect(),
    )
}
