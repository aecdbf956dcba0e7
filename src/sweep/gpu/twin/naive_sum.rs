//! CPU twin of `shaders/naive_sum.wgsl`: same bindings, same result.
//!
//! `out[b] = Σ_r R̂_r / (Λ̂_r − ŵ_b²)`, f32, plain summation over every mode.

use crate::sweep::gpu::layout::Params;

/// Runs the kernel over every bin.
pub fn main(
    params: &Params,
    modes: &[[f32; 4]],
    modes_lo: &[f32],
    omega2: &[[f32; 2]],
    out: &mut [[f32; 2]],
) {
    for (bin, w2) in omega2.iter().enumerate().take(params.n_bins as usize) {
        let mut s = [0.0f32; 2];
        for (m, lo) in modes.iter().zip(modes_lo).take(params.n_modes as usize) {
            let dr = (m[0] - w2[0]) + (lo - w2[1]);
            let di = m[1];
            let inv = 1.0 / (dr * dr + di * di);
            s[0] += (m[2] * dr + m[3] * di) * inv;
            s[1] += (m[3] * dr - m[2] * di) * inv;
        }
        out[bin] = s;
    }
}
