//! CPU twin of `shaders/group_sum.wgsl`: same bindings, same result.
//!
//! `out[g * n_bins + b] = Σ_{r in group group_base + g} R̂_r / (Λ̂_r − ŵ_b²)`,
//! f32, blocks of [`super::modal_sum::BLOCK`] terms joined with Neumaier's
//! compensation, as in `modal_sum`.

use super::modal_sum::BLOCK;
use super::neumaier;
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
        let (start, end) = (offsets[grp] as usize, offsets[grp + 1] as usize);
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
            out[g * n_bins + bin] = [s[0] + c[0], s[1] + c[1]];
        }
    }
}
