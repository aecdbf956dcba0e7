//! CPU twins of the shaders: one file per shader, same name, same
//! bindings, same result, as plain sequential loops (the twin mirrors what a
//! kernel computes, not how its invocations share the work).
//!
//! [`evaluate_f32`] and [`evaluate_f64`] drive the twins through the same
//! packing ([`super::pack`]) and the same batch plan ([`super::plan`]) as
//! the GPU, so packing, indexing and batching are tested without a GPU.

pub mod group_sum;
pub mod modal_sum;
pub mod modal_sum_f64;
pub mod naive_sum;
pub mod reduce;
pub mod reduce_f64;

use super::pack::{self, Scale};
use super::plan::{GroupPlan, Limits, Plan, Sizes};
use crate::error::Result;
use crate::modal::ModalSet;
use num_complex::Complex64;

/// Buffer element sizes of the f32 kernels.
pub const SIZES_F32: Sizes = Sizes {
    mode: 16,
    partial: 8,
    acc: 16,
};
/// Buffer element sizes of the f64 kernels.
pub const SIZES_F64: Sizes = Sizes {
    mode: 32,
    partial: 16,
    acc: 16,
};

/// Neumaier's compensated step, written as the shaders write it
/// (`guard` = 1).
#[inline]
pub fn neumaier(s: &mut [f32; 2], c: &mut [f32; 2], t: [f32; 2]) {
    for k in 0..2 {
        let sum = s[k] + t[k];
        c[k] += if s[k].abs() >= t[k].abs() {
            (s[k] - sum) + t[k]
        } else {
            (t[k] - sum) + s[k]
        };
        s[k] = sum;
    }
}

/// `Σ_{r in range} R̂_r / (Λ̂_r − ŵ²)` in f32, plainly summed in blocks of
/// [`modal_sum::BLOCK`] whose sums join a Neumaier total, as
/// `modal_sum.wgsl` and `group_sum.wgsl` do for one bin.
pub fn blocked_sum(
    modes: &[[f32; 4]],
    modes_lo: &[f32],
    range: std::ops::Range<usize>,
    w2: [f32; 2],
) -> [f32; 2] {
    let (mut s, mut c) = ([0.0f32; 2], [0.0f32; 2]);
    for base in range.clone().step_by(modal_sum::BLOCK) {
        let mut b = [0.0f32; 2];
        for r in base..(base + modal_sum::BLOCK).min(range.end) {
            let m = modes[r];
            let dr = (m[0] - w2[0]) + (modes_lo[r] - w2[1]);
            let di = m[1];
            let inv = 1.0 / (dr * dr + di * di);
            b[0] += (m[2] * dr + m[3] * di) * inv;
            b[1] += (m[3] * dr - m[2] * di) * inv;
        }
        neumaier(&mut s, &mut c, b);
    }
    [s[0] + c[0], s[1] + c[1]]
}

/// The f32 engine, run on the twins: `Y(ω)` for every bin.
pub fn evaluate_f32(
    set: &ModalSet,
    omegas: &[f64],
    modes_per_chunk: u64,
    limits: Limits,
) -> Result<Vec<Complex64>> {
    let scale = Scale::new(set, omegas);
    let plan = Plan::new(set.len(), omegas.len(), modes_per_chunk, limits, SIZES_F32);
    let mut out = Vec::with_capacity(omegas.len());
    for bins in &plan.bin_batches {
        let omega2 = pack::omega2_f32(&omegas[bins.clone()], &scale);
        let mut acc = vec![[0.0f32; 4]; bins.len()];
        for (i, modes) in plan.mode_batches.iter().enumerate() {
            let (hi, lo) = pack::modes_f32(set, modes.clone(), &scale)?;
            let params = plan.params(i, bins.len());
            let mut partials = vec![[0.0f32; 2]; params.n_chunks as usize * bins.len()];
            modal_sum::main(&params, &hi, &lo, &omega2, &mut partials);
            reduce::main(&params, &partials, &mut acc);
        }
        out.extend(pack::unpack_f32(&acc, &omegas[bins.clone()], &scale));
    }
    Ok(out)
}

/// The f64 engine, run on the twins.
pub fn evaluate_f64(
    set: &ModalSet,
    omegas: &[f64],
    modes_per_chunk: u64,
    limits: Limits,
) -> Vec<Complex64> {
    let scale = Scale::new(set, omegas);
    let plan = Plan::new(set.len(), omegas.len(), modes_per_chunk, limits, SIZES_F64);
    let mut out = Vec::with_capacity(omegas.len());
    for bins in &plan.bin_batches {
        let omega2 = pack::omega2_f64(&omegas[bins.clone()], &scale);
        let mut acc = vec![[0.0f64; 2]; bins.len()];
        for (i, modes) in plan.mode_batches.iter().enumerate() {
            let m = pack::modes_f64(set, modes.clone(), &scale);
            let params = plan.params(i, bins.len());
            let mut partials = vec![[0.0f64; 2]; params.n_chunks as usize * bins.len()];
            modal_sum_f64::main(&params, &m, &omega2, &mut partials);
            reduce_f64::main(&params, &partials, &mut acc);
        }
        out.extend(pack::unpack_f64(&acc, &omegas[bins.clone()], &scale));
    }
    out
}

/// Grouped sums `Σ_{r in group g} R_r / (Λ_r − ω²)` (no `iω`), run on the
/// twin of `group_sum.wgsl` with the GPU's packing and plan; output
/// `[bin * n_groups + g]`.
pub fn group_sums_f32(
    set: &ModalSet,
    offsets: &[usize],
    omegas: &[f64],
    limits: Limits,
) -> Result<Vec<Complex64>> {
    let scale = Scale::new(set, omegas);
    let plan = GroupPlan::new(offsets, omegas.len(), limits, SIZES_F32);
    let n_groups = offsets.len() - 1;
    let mut out = vec![Complex64::new(0.0, 0.0); omegas.len() * n_groups];
    for bins in &plan.bin_batches {
        let omega2 = pack::omega2_f32(&omegas[bins.clone()], &scale);
        for k in 0..plan.batches.len() {
            let (hi, lo) = pack::modes_f32(set, plan.batch_modes(k), &scale)?;
            let offs = plan.batch_offsets(k);
            let params = plan.params(k, bins.len(), 0);
            let mut sums = vec![[0.0f32; 2]; plan.batches[k].len() * bins.len()];
            group_sum::main(&params, &hi, &lo, &omega2, &offs, &mut sums);
            scatter_group_sums(&plan, k, bins.clone(), &sums, n_groups, &scale, &mut out);
        }
    }
    Ok(out)
}

/// Adds the f32 sums of group batch `k` over `bins` into `out`
/// (`[bin * n_groups + parent]`), unscaled, in f64.
pub fn scatter_group_sums(
    plan: &GroupPlan,
    k: usize,
    bins: std::ops::Range<usize>,
    sums: &[[f32; 2]],
    n_groups: usize,
    scale: &Scale,
    out: &mut [Complex64],
) {
    let n_bins = bins.len();
    for (i, piece) in plan.pieces[plan.batches[k].clone()].iter().enumerate() {
        for (j, bin) in bins.clone().enumerate() {
            out[bin * n_groups + piece.2] += pack::sum_f32(sums[i * n_bins + j], scale);
        }
    }
}
