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
            mode_batches: if n_modes == 0 {
                vec![0..0]
            } else {
                cut(n_modes, modes_per_batch)
            },
            bin_batches: cut(n_bins, bins_per_batch),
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
