//! CPU twin of `shaders/modal_sum_f64.wgsl`: same bindings, same result.
//!
//! `partials[k * n_bins + b] = Σ_{r in chunk k} R̂_r / (Λ̂_r − ŵ_b²)`, f64.

use crate::sweep::gpu::layout::Params;

/// Runs the kernel over every (chunk, bin).
pub fn main(params: &Params, modes: &[[f64; 4]], omega2: &[f64], partials: &mut [[f64; 2]]) {
    let n_bins = params.n_bins as usize;
    let mpc = params.modes_per_chunk as usize;
    let n_modes = params.n_modes as usize;
    for chunk in 0..params.n_chunks as usize {
        let (start, end) = ((chunk * mpc).min(n_modes), ((chunk + 1) * mpc).min(n_modes));
        for (bin, &w2) in omega2.iter().enumerate().take(n_bins) {
            let mut s = [0.0f64; 2];
            for m in &modes[start..end] {
                let dr = m[0] - w2;
                let di = m[1];
                let inv = 1.0 / (dr * dr + di * di);
                s[0] += (m[2] * dr + m[3] * di) * inv;
                s[1] += (m[3] * dr - m[2] * di) * inv;
            }
            partials[chunk * n_bins + bin] = s;
        }
    }
}
