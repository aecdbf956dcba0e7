//! CPU twin of `shaders/modal_sum.wgsl`: same bindings, same result.
//!
//! `partials[k * n_bins + b] = Σ_{r in chunk k} R̂_r / (Λ̂_r − ŵ_b²)`, f32,
//! Neumaier-compensated, `Re(Λ̂ − ŵ²) = (hi − hi) + (lo − lo)`.

use super::neumaier;
use crate::sweep::gpu::layout::Params;

/// Runs the kernel over every (chunk, bin).
pub fn main(
    params: &Params,
    modes: &[[f32; 4]],
    modes_lo: &[f32],
    omega2: &[[f32; 2]],
    partials: &mut [[f32; 2]],
) {
    let n_bins = params.n_bins as usize;
    let mpc = params.modes_per_chunk as usize;
    let n_modes = params.n_modes as usize;
    for chunk in 0..params.n_chunks as usize {
        let (start, end) = ((chunk * mpc).min(n_modes), ((chunk + 1) * mpc).min(n_modes));
        for (bin, w2) in omega2.iter().enumerate().take(n_bins) {
            let (mut s, mut c) = ([0.0f32; 2], [0.0f32; 2]);
            for r in start..end {
                let m = modes[r];
                let dr = (m[0] - w2[0]) + (modes_lo[r] - w2[1]);
                let di = m[1];
                let inv = 1.0 / (dr * dr + di * di);
                neumaier(
                    &mut s,
                    &mut c,
                    [(m[2] * dr + m[3] * di) * inv, (m[3] * dr - m[2] * di) * inv],
                );
            }
            partials[chunk * n_bins + bin] = [s[0] + c[0], s[1] + c[1]];
        }
    }
}
