//! CPU twin of `shaders/reduce_f64.wgsl`: same bindings, same result.
//!
//! `acc[b] = (accumulate ? acc[b] : 0) + Σ_k partials[k n_bins + b]`, f64.

use crate::sweep::gpu::layout::Params;

/// Runs the kernel over every bin.
pub fn main(params: &Params, partials: &[[f64; 2]], acc: &mut [[f64; 2]]) {
    let n_bins = params.n_bins as usize;
    for (bin, a) in acc.iter_mut().enumerate().take(n_bins) {
        let mut s = if params.accumulate != 0 { *a } else { [0.0; 2] };
        for k in 0..params.n_chunks as usize {
            let p = partials[k * n_bins + bin];
            s[0] += p[0];
            s[1] += p[1];
        }
        *a = s;
    }
}
