//! CPU twin of `shaders/modal_sum.wgsl`: same bindings, same result.
//!
//! `partials[k * n_bins + b] = Σ_{r in chunk k} R̂_r / (Λ̂_r − ŵ_b²)`, f32:
//! `Re(Λ̂ − ŵ²) = (hi − hi) + (lo − lo)`, plain sums over blocks of
//! [`BLOCK`] terms, block sums added with Neumaier's compensation.

use super::blocked_sum;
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
        let range = (chunk * mpc).min(n_modes)..((chunk + 1) * mpc).min(n_modes);
        for (bin, w2) in omega2.iter().enumerate().take(n_bins) {
            partials[chunk * n_bins + bin] = blocked_sum(modes, modes_lo, range.clone(), *w2);
        }
    }
}
