//! CPU twin of `shaders/modal_sum.wgsl`: same bindings, same result.
//!
//! `partials[k * n_bins + b] = Σ_{r in chunk k} R̂_r / (Λ̂_r − ŵ_b²)`, f32:
//! `Re(Λ̂ − ŵ²) = (hi − hi) + (lo − lo)`, plain sums over blocks of
//! [`BLOCK`] terms, block sums added with Neumaier's compensation.

use super::neumaier;
use crate::sweep::gpu::layout::Params;

/// Terms summed plainly before joining the compensated total (`BLOCK` in
/// the shader).
pub const BLOCK: usize = 32;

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
            for base in (start..end).step_by(BLOCK) {
                let mut b = [0.0f32; 2];
                for r in base..(base + BLOCK).min(end) {
                    let m = modes[r];
                    let dr = (m[0] - w2[0]) + (modes_lo[r] - w2[1]);
                    let di = m[1];
                    let inv = 1.0 / (dr * dr + di * di);
                    b[0] += (m[2] * dr + m[3] * di) * inv;
                    b[1] += (m[3] * dr - m[2] * di) * inv;
                }
                neumaier(&mut s, &mut c, b);
            }
            partials[chunk * n_bins + bin] = [s[0] + c[0], s[1] + c[1]];
        }
    }
}
