//! CPU twins of the shaders: one file per shader, same name, same
//! bindings, same result, as plain sequential loops (the twin mirrors what a
//! kernel computes, not how its invocations share the work).
//!
//! [`evaluate_f32`], [`evaluate_f64`], [`evaluate_naive`] and
//! [`group_sums_f32`] drive the twins through the same packed formats
//! ([`super::pack`]), the same batch plans and offsets layout
//! ([`super::plan`]) as the GPU, so packing, indexing and batching are
//! tested without a GPU.

pub mod group_sum;
pub mod modal_sum;
pub mod modal_sum_f64;
pub mod naive_sum;
pub mod reduce;
pub mod reduce_f64;
pub mod transient_sum;

use super::family::{F32, F64};
use super::pack::{self, Format, Scale};
use super::plan::{GroupPlan, Limits, Plan, Sizes};
use crate::error::Result;
use crate::modal::ModalSet;
use bytemuck::{cast_slice, cast_slice_mut, Pod};
use num_complex::Complex64;

/// Buffer element sizes of the f32 kernels (those of [`pack::F32`]).
pub const SIZES_F32: Sizes = pack::F32.sizes;
/// Buffer element sizes of the f64 kernels (those of [`pack::F64`]).
pub const SIZES_F64: Sizes = pack::F64.sizes;

/// Modes `range` packed by `format` into typed buffers, as the GPU's mode
/// buffers hold them: main part and `lo` part (empty when the format has
/// none).
fn packed_modes<M: Pod, L: Pod>(
    format: &Format,
    set: &ModalSet,
    range: std::ops::Range<usize>,
    scale: &Scale,
) -> Result<(Vec<M>, Vec<L>)> {
    let n = range.len() as u64;
    let count = |bytes: u64, elem: usize| (bytes / elem as u64) as usize;
    debug_assert_eq!(std::mem::size_of::<M>() as u64, format.sizes.mode);
    let mut main = vec![M::zeroed(); count(n * format.sizes.mode, std::mem::size_of::<M>())];
    let mut lo = vec![L::zeroed(); count(n * format.sizes.mode_lo, std::mem::size_of::<L>())];
    (format.pack_modes)(
        set,
        range,
        scale,
        cast_slice_mut(&mut main),
        cast_slice_mut(&mut lo),
    )?;
    Ok((main, lo))
}

/// `ŵ²` of `w` packed by `format`.
fn packed_omega2<T: Pod>(format: &Format, w: &[f64], scale: &Scale) -> Vec<T> {
    let mut out =
        vec![T::zeroed(); w.len() * format.sizes.omega2 as usize / std::mem::size_of::<T>()];
    (format.pack_omega2)(w, scale, cast_slice_mut(&mut out));
    out
}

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
    let format = F32.format;
    let scale = Scale::new(set, omegas);
    let plan = Plan::new(
        set.len(),
        omegas.len(),
        modes_per_chunk,
        limits,
        format.sizes,
    );
    let mut out = Vec::with_capacity(omegas.len());
    for bins in &plan.bin_batches {
        let w = &omegas[bins.clone()];
        let omega2: Vec<[f32; 2]> = packed_omega2(format, w, &scale);
        let mut acc = vec![[0.0f32; 4]; w.len()];
        for (i, modes) in plan.mode_batches.iter().enumerate() {
            let (hi, lo): (Vec<[f32; 4]>, Vec<f32>) =
                packed_modes(format, set, modes.clone(), &scale)?;
            let params = plan.params(i, w.len());
            let mut partials = vec![[0.0f32; 2]; params.n_chunks as usize * w.len()];
            modal_sum::main(&params, &hi, &lo, &omega2, &mut partials);
            reduce::main(&params, &partials, &mut acc);
        }
        (format.unpack)(cast_slice(&acc), w, &scale, &mut out);
    }
    Ok(out)
}

/// The f64 engine, run on the twins.
pub fn evaluate_f64(
    set: &ModalSet,
    omegas: &[f64],
    modes_per_chunk: u64,
    limits: Limits,
) -> Result<Vec<Complex64>> {
    let format = F64.format;
    let scale = Scale::new(set, omegas);
    let plan = Plan::new(
        set.len(),
        omegas.len(),
        modes_per_chunk,
        limits,
        format.sizes,
    );
    let mut out = Vec::with_capacity(omegas.len());
    for bins in &plan.bin_batches {
        let w = &omegas[bins.clone()];
        let omega2: Vec<f64> = packed_omega2(format, w, &scale);
        let mut acc = vec![[0.0f64; 2]; w.len()];
        for (i, modes) in plan.mode_batches.iter().enumerate() {
            let (m, _): (Vec<[f64; 4]>, Vec<f64>) =
                packed_modes(format, set, modes.clone(), &scale)?;
            let params = plan.params(i, w.len());
            let mut partials = vec![[0.0f64; 2]; params.n_chunks as usize * w.len()];
            modal_sum_f64::main(&params, &m, &omega2, &mut partials);
            reduce_f64::main(&params, &partials, &mut acc);
        }
        (format.unpack)(cast_slice(&acc), w, &scale, &mut out);
    }
    Ok(out)
}

/// The unchunked baseline, run on the twin of `naive_sum.wgsl`: one plain
/// f32 sum over every mode per bin.
pub fn evaluate_naive(set: &ModalSet, omegas: &[f64]) -> Result<Vec<Complex64>> {
    let format = F32.format;
    let scale = Scale::new(set, omegas);
    let (hi, lo): (Vec<[f32; 4]>, Vec<f32>) = packed_modes(format, set, 0..set.len(), &scale)?;
    let omega2: Vec<[f32; 2]> = packed_omega2(format, omegas, &scale);
    let params = crate::sweep::gpu::layout::Params {
        n_modes: set.len() as u32,
        n_bins: omegas.len() as u32,
        guard: 1.0,
        ..Default::default()
    };
    let mut sums = vec![[0.0f32; 2]; omegas.len()];
    naive_sum::main(&params, &hi, &lo, &omega2, &mut sums);
    Ok(cast_slice::<_, u8>(&sums)
        .chunks_exact(8)
        .zip(omegas)
        .map(|(s, &w)| Complex64::new(0.0, w) * pack::group_sum_f32(s, &scale))
        .collect())
}

/// Grouped sums `Σ_{r in group g} R_r / (Λ_r − ω²)` (no `iω`), run on the
/// twin of `group_sum.wgsl` with the GPU's packing, plan and offsets
/// layout (each batch reads its window of the plan's offsets from
/// `group_base` on); output `[bin * n_groups + g]`.
pub fn group_sums_f32(
    set: &ModalSet,
    offsets: &[usize],
    omegas: &[f64],
    limits: Limits,
) -> Result<Vec<Complex64>> {
    let format = F32.format;
    let scale = Scale::new(set, omegas);
    let plan = GroupPlan::new(offsets, omegas.len(), limits, format.sizes);
    let n_groups = offsets.len().saturating_sub(1);
    let mut out = vec![Complex64::new(0.0, 0.0); omegas.len() * n_groups];
    for bins in &plan.bin_batches {
        let w = &omegas[bins.clone()];
        let omega2: Vec<[f32; 2]> = packed_omega2(format, w, &scale);
        for k in 0..plan.batches.len() {
            let (hi, lo): (Vec<[f32; 4]>, Vec<f32>) =
                packed_modes(format, set, plan.batch_modes(k), &scale)?;
            let params = plan.params(k, w.len());
            let window = &plan.offsets[plan.window(k)];
            let mut sums = vec![[0.0f32; 2]; plan.batches[k].len() * w.len()];
            group_sum::main(&params, &hi, &lo, &omega2, window, &mut sums);
            scatter_group_sums(
                &plan,
                k,
                bins.clone(),
                cast_slice(&sums),
                n_groups,
                &scale,
                &mut out,
            );
        }
    }
    Ok(out)
}

/// Adds the f32 sums of group batch `k` over `bins` (`group_sum.wgsl`'s
/// output, 8 bytes each, `[piece * n_bins + bin]`) into `out`
/// (`[bin * n_groups + parent]`), unscaled, in f64.
pub fn scatter_group_sums(
    plan: &GroupPlan,
    k: usize,
    bins: std::ops::Range<usize>,
    sums: &[u8],
    n_groups: usize,
    scale: &Scale,
    out: &mut [Complex64],
) {
    let n_bins = bins.len();
    for (i, piece) in plan.pieces[plan.batches[k].clone()].iter().enumerate() {
        for (j, bin) in bins.clone().enumerate() {
            let at = (i * n_bins + j) * 8;
            out[bin * n_groups + piece.2] += pack::group_sum_f32(&sums[at..at + 8], scale);
        }
    }
}
