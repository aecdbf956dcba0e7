//! CPU twin of `shaders/reduce.wgsl`: same bindings, same result.
//!
//! `acc[b] = (s, c)`, `s + c = (accumulate ? acc[b] : 0) + Σ_k partials[k n_bins + b]`.

use super::neumaier;
use crate::sweep::gpu::layout::Params;

/// Runs the kernel over every bin.
pub fn main(params: &Params, partials: &[[f32; 2]], acc: &mut [[f32; 4]]) {
    let n_bins = params.n_bins as usize;
    for (bin, a) in acc.iter_mut().enumerate().take(n_bins) {
        let (mut s, mut c) = if params.accumulate != 0 {
            ([a[0], a[1]], [a[2], a[3]])
        } else {
            ([0.0; 2], [0.0; 2])
        };
        for k in 0..params.n_chunks as usize {
            neumaier(&mut s, &mut c, partials[k * n_bins + bin]);
        }
        *a = [s[0], s[1], c[0], c[1]];
    }
}
