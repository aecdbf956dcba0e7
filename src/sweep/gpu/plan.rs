//! How a problem of any size is cut into dispatches that respect the
//! device's limits: at most `max_binding` bytes per storage binding, at most
//! `max_groups` workgroups per dimension, and short loops in every kernel.
//!
//! * A **chunk** is `modes_per_chunk` modes summed by one invocation for
//!   its four bins (one workgroup row covers 1024 bins). Its loops run at
//!   most `modes_per_chunk` times.
//! * A **mode batch** is one storage buffer of modes, at most
//!   `max_binding` bytes and at most `max_groups` (and 65,535) chunks, so
//!   that the reduction loop over chunks stays short too.
//! * A **bin batch** is at most `max_groups × 256` bins (the reduction
//!   runs one bin per invocation) whose accumulators and partial sums each
//!   fit one binding.
//!
//! The same plan drives the GPU and the CPU twins, so the twins exercise
//! the batching logic on machines without a GPU.

use super::layout::Params;
use std::ops::Range;

/// The longest loop any kernel may run; drivers may stop longer ones.
pub const MAX_LOOP: u64 = 65_535;

/// Device limits the plan respects.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Largest storage binding, bytes.
    pub max_binding: u64,
    /// Largest workgroup count per dispatch dimension.
    pub max_groups: u64,
}

/// Bytes per element of each buffer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sizes {
    /// Bytes per mode in the main mode buffer.
    pub mode: u64,
    /// Bytes per partial sum.
    pub partial: u64,
    /// Bytes per accumulator.
    pub acc: u64,
}

/// The cut of one problem.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Plan {
    /// Modes per chunk.
    pub modes_per_chunk: u64,
    /// Mode ranges, one per mode batch.
    pub mode_batches: Vec<Range<usize>>,
    /// Bin ranges, one per bin batch.
    pub bin_batches: Vec<Range<usize>>,
}

impl Plan {
    /// Cuts `n_modes × n_bins` for `limits`.
    pub fn new(
        n_modes: usize,
        n_bins: usize,
        modes_per_chunk: u64,
        limits: Limits,
        sizes: Sizes,
    ) -> Self {
        let wg = super::layout::WORKGROUP as u64;
        let mpc = modes_per_chunk.clamp(1, MAX_LOOP);
        let max_chunks = limits.max_groups.min(MAX_LOOP);
        let modes_per_batch =
            ((limits.max_binding / sizes.mode).min(max_chunks * mpc) / mpc * mpc).max(mpc);
        let chunks_per_batch = (n_modes as u64).min(modes_per_batch).div_ceil(mpc).max(1);
        let bins_per_batch = (limits.max_groups * wg)
            .min(limits.max_binding / sizes.acc)
            .min(limits.max_binding / (sizes.partial * chunks_per_batch))
            .max(1);
        let cut = |n: usize, step: u64| -> Vec<Range<usize>> {
            let step = step as usize;
            (0..n.div_ceil(step))
                .map(|i| i * step..((i + 1) * step).min(n))
                .collect()
        };
        Self {
            modes_per_chunk: mpc,
            // One empty batch, so that an empty set still writes zeros.
            #[allow(clippy::single_range_in_vec_init)]
            mode_batches: if n_modes == 0 {
                vec![0..0]
            } else {
                cut(n_modes, modes_per_batch)
            },
            bin_batches: cut(n_bins, bins_per_batch),
        }
    }

    /// The kernel parameters of mode batch `batch` over a bin batch of
    /// `n_bins` (the reduction accumulates after the first mode batch).
    pub fn params(&self, batch: usize, n_bins: usize) -> Params {
        let n = self.mode_batches[batch].len();
        Params {
            n_modes: n as u32,
            n_bins: n_bins as u32,
            modes_per_chunk: self.modes_per_chunk as u32,
            n_chunks: self.chunks(n) as u32,
            guard: 1.0,
            accumulate: (batch > 0) as u32,
            ..Params::default()
        }
    }

    /// Chunks in a mode batch of `n` modes.
    pub fn chunks(&self, n: usize) -> u64 {
        (n as u64).div_ceil(self.modes_per_chunk).max(1)
    }

    /// Invocations launched by the summation kernel for one bin batch of
    /// `n_bins` and every mode batch.
    pub fn invocations(&self, n_bins: usize) -> u64 {
        let wg = super::layout::WORKGROUP as u64;
        let groups_x = (n_bins as u64).div_ceil(wg * super::layout::BINS_PER_INVOCATION as u64);
        self.mode_batches
            .iter()
            .map(|m| groups_x * wg * self.chunks(m.len()))
            .sum()
    }
}

/// Longest group `group_sum.wgsl` sums in one invocation; longer groups are
/// cut into pieces whose sums the host adds.
pub const MAX_GROUP_LEN: usize = 4096;

/// The cut of a grouped sum (`group_sum.wgsl`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GroupPlan {
    /// Pieces `(start, end, parent group)`, each at most [`MAX_GROUP_LEN`]
    /// modes.
    pub pieces: Vec<(usize, usize, usize)>,
    /// Ranges of pieces, one per group batch: their modes fit one binding
    /// and their count one dispatch dimension.
    pub batches: Vec<Range<usize>>,
    /// Bin ranges.
    pub bin_batches: Vec<Range<usize>>,
}

impl GroupPlan {
    /// Cuts groups `offsets[g]..offsets[g + 1]` over `n_bins` bins.
    pub fn new(offsets: &[usize], n_bins: usize, limits: Limits, sizes: Sizes) -> Self {
        let mut pieces = Vec::new();
        for (g, w) in offsets.windows(2).enumerate() {
            let mut s = w[0];
            loop {
                let e = (s + MAX_GROUP_LEN).min(w[1]);
                pieces.push((s, e, g));
                if e >= w[1] {
                    break;
                }
                s = e;
            }
        }
        let max_modes = (limits.max_binding / sizes.mode) as usize;
        let max_count = limits.max_groups.min(MAX_LOOP) as usize;
        let mut batches = Vec::new();
        let mut a = 0;
        while a < pieces.len() {
            let base = pieces[a].0;
            let mut b = a + 1;
            while b < pieces.len() && b - a < max_count && pieces[b].1 - base <= max_modes {
                b += 1;
            }
            batches.push(a..b);
            a = b;
        }
        let max_batch = batches.iter().map(|r| r.len()).max().unwrap_or(1) as u64;
        let wg = super::layout::WORKGROUP as u64;
        let bins_per_batch = (limits.max_groups * wg)
            .min(limits.max_binding / 8)
            .min(limits.max_binding / (sizes.partial * max_batch))
            .max(1) as usize;
        let bin_batches = (0..n_bins.div_ceil(bins_per_batch))
            .map(|i| i * bins_per_batch..((i + 1) * bins_per_batch).min(n_bins))
            .collect();
        Self {
            pieces,
            batches,
            bin_batches,
        }
    }

    /// Offsets of the pieces of batch `k`, relative to its first mode, with
    /// the closing entry: what `group_sum.wgsl` reads.
    pub fn batch_offsets(&self, k: usize) -> Vec<u32> {
        let r = self.batches[k].clone();
        let base = self.pieces[r.start].0;
        let mut v: Vec<u32> = self.pieces[r.clone()]
            .iter()
            .map(|p| (p.0 - base) as u32)
            .collect();
        v.push((self.pieces[r.end - 1].1 - base) as u32);
        v
    }

    /// The kernel parameters of group batch `k` over `n_bins`, its offsets
    /// starting at entry `group_base` of the offsets buffer.
    pub fn params(&self, k: usize, n_bins: usize, group_base: u32) -> Params {
        Params {
            n_modes: self.batch_modes(k).len() as u32,
            n_bins: n_bins as u32,
            n_chunks: self.batches[k].len() as u32,
            guard: 1.0,
            group_base,
            ..Params::default()
        }
    }

    /// Mode range of batch `k`.
    pub fn batch_modes(&self, k: usize) -> Range<usize> {
        let r = self.batches[k].clone();
        self.pieces[r.start].0..self.pieces[r.end - 1].1
    }
}
