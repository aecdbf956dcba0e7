//! CPU twin of `shaders/group_sum.wgsl`: same bindings, same result.
//!
//! `out[g * n_bins + b] = Σ_{r = offsets[G] .. offsets[G + 1]} R̂_r / (Λ̂_r − ŵ_b²)`,
//! `G = group_base + g`, f32, the same blocked compensated sum as
//! `modal_sum`; `offsets` is the window of the plan's offsets that the
//! dispatch binds.

use super::blocked_sum;
use crate::sweep::gpu::layout::Params;

/// Runs the kernel over every (group, bin) of the dispatch.
pub fn main(
    params: &Params,
    modes: &[[f32; 4]],
    modes_lo: &[f32],
    omega2: &[[f32; 2]],
    offsets: &[u32],
    out: &mut [[f32; 2]],
) {
    let n_bins = params.n_bins as usize;
    for g in 0..params.n_chunks as usize {
        let grp = params.group_base as usize + g;
        let range = offsets[grp] as usize..offsets[grp + 1] as usize;
        for (bin, w2) in omega2.iter().enumerate().take(n_bins) {
            out[g * n_bins + bin] = blocked_sum(modes, modes_lo, range.clone(), *w2);
        }
    }
}
