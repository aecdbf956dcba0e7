//! How a problem of any size is cut into dispatches that respect the
//! device's limits: at most `max_binding` bytes per storage binding, at most
//! `max_groups` workgroups per dimension, and short loops in every kernel;
//! and what the cut costs in host memory ([`HostBytes`]), known before any
//! buffer exists.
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

use super::layout::{Params, WORKGROUP};
use crate::error::{Error, Result};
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

/// Bytes per element of each buffer of one precision (see
/// [`super::pack::Format`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sizes {
    /// Bytes per mode in the main mode buffer.
    pub mode: u64,
    /// Bytes per mode in the second mode buffer (`Re Λ̂ lo`); 0 for none.
    pub mode_lo: u64,
    /// Bytes per bin of `ŵ²`.
    pub omega2: u64,
    /// Bytes per partial sum (and per group sum).
    pub partial: u64,
    /// Bytes per accumulator.
    pub acc: u64,
}

/// Bytes of a device buffer holding `bytes`: the context rounds every
/// buffer up to 16 bytes, at least 16.
fn buffer_bytes(bytes: u64) -> u128 {
    bytes.max(16).next_multiple_of(16) as u128
}

/// Host memory one GPU call allocates beyond its inputs, by purpose.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct HostBytes {
    /// Device buffers (modes, bins, partial sums, accumulators, offsets),
    /// counted only where the adapter's memory is the host's (software and
    /// integrated adapters); 0 otherwise.
    pub device: u128,
    /// Upload staging: the largest single upload (one mode batch, one bin
    /// batch or the offsets); uploads are flushed one at a time.
    pub staging: u128,
    /// The mapped readback buffer of one bin batch.
    pub readback: u128,
    /// The results, f64 complex.
    pub output: u128,
}

impl HostBytes {
    /// The sum of every part.
    pub fn total(&self) -> u128 {
        self.device + self.staging + self.readback + self.output
    }

    /// Refuses a call whose total exceeds `budget_bytes` (`None`:
    /// unlimited), with an [`Error::TooLarge`] naming `what` and the parts.
    pub fn check(&self, budget_bytes: Option<u128>, what: &str) -> Result<()> {
        let Some(limit) = budget_bytes else {
            return Ok(());
        };
        if self.total() <= limit {
            return Ok(());
        }
        Err(Error::TooLarge {
            what: format!(
                "{what} ({} bytes of device buffers in host memory, {} bytes of upload staging, {} bytes of readback, {} bytes of results)",
                self.device, self.staging, self.readback, self.output
            ),
            needed_bytes: self.total(),
            limit_bytes: limit,
            hint: "the number of modes or frequency bins".into(),
        })
    }
}

fn cut(n: usize, step: u64) -> Vec<Range<usize>> {
    let step = step as usize;
    (0..n.div_ceil(step))
        .map(|i| i * step..((i + 1) * step).min(n))
        .collect()
}

/// The cut of one problem.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Plan {
    /// Modes per chunk: the one asked for, at most [`MAX_LOOP`] and at most
    /// one binding's worth of modes.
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
        let wg = WORKGROUP as u64;
        let binding_modes = (limits.max_binding / sizes.mode).max(1);
        let mpc = modes_per_chunk.clamp(1, MAX_LOOP).min(binding_modes);
        let max_chunks = limits.max_groups.min(MAX_LOOP);
        let modes_per_batch = (binding_modes.min(max_chunks * mpc) / mpc * mpc).max(mpc);
        let chunks_per_batch = (n_modes as u64).min(modes_per_batch).div_ceil(mpc).max(1);
        let bins_per_batch = (limits.max_groups * wg)
            .min(limits.max_binding / sizes.acc)
            .min(limits.max_binding / sizes.omega2)
            .min(limits.max_binding / (sizes.partial * chunks_per_batch))
            .max(1);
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

    /// Bins of the largest bin batch.
    pub fn max_bins(&self) -> u64 {
        self.bin_batches.iter().map(|b| b.len()).max().unwrap_or(0) as u64
    }

    /// Chunks of the largest mode batch.
    pub fn max_chunks(&self) -> u64 {
        self.mode_batches
            .iter()
            .map(|m| self.chunks(m.len()))
            .max()
            .unwrap_or(1)
    }

    /// Host memory of an evaluation with this plan in format `sizes`;
    /// `unified`: the device's buffers live in host memory.
    pub fn host_bytes(&self, sizes: Sizes, unified: bool) -> HostBytes {
        let n_bins = self.bin_batches.last().map_or(0, |b| b.end);
        let bins = self.max_bins();
        let modes: u128 = self
            .mode_batches
            .iter()
            .map(|m| {
                let n = m.len() as u64;
                buffer_bytes(n * sizes.mode) + buffer_bytes(n * sizes.mode_lo)
            })
            .sum();
        let largest_upload = self
            .mode_batches
            .iter()
            .map(|m| m.len() as u64 * (sizes.mode + sizes.mode_lo))
            .max()
            .unwrap_or(0)
            .max(bins * sizes.omega2);
        let device = modes
            + buffer_bytes(bins * sizes.omega2)
            + buffer_bytes(bins * self.max_chunks() * sizes.partial)
            + buffer_bytes(bins * sizes.acc);
        HostBytes {
            device: if unified { device } else { 0 },
            staging: largest_upload as u128,
            readback: buffer_bytes(bins * sizes.acc),
            output: n_bins as u128 * 16,
        }
    }
}

/// Longest group `group_sum.wgsl` sums in one invocation; longer groups are
/// cut into pieces whose sums the host adds.
pub const MAX_GROUP_LEN: usize = 4096;

/// Alignment of a storage binding's offset, in offsets entries (256 bytes,
/// the largest `min_storage_buffer_offset_alignment` WebGPU allows, so it
/// suits every device).
pub const OFFSETS_ALIGN: usize = 256 / 4;

/// The cut of a grouped sum (`group_sum.wgsl`).
///
/// Offsets layout: every batch's entries (its pieces' starts relative to the
/// batch's first mode, then the closing entry) lie one after another in
/// [`GroupPlan::offsets`]. Batch `k` binds the window
/// [`GroupPlan::window`]`(k)`, which starts at a multiple of
/// [`OFFSETS_ALIGN`] entries, and finds its own entries from `group_base`
/// on. The GPU and the twin read the same layout.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GroupPlan {
    /// Pieces `(start, end, parent group)`, each at most [`MAX_GROUP_LEN`]
    /// modes and at most one binding.
    pub pieces: Vec<(usize, usize, usize)>,
    /// Ranges of pieces, one per group batch: their modes fit one binding,
    /// their count one dispatch dimension, their sums per bin and their
    /// offsets window one binding.
    pub batches: Vec<Range<usize>>,
    /// Bin ranges.
    pub bin_batches: Vec<Range<usize>>,
    /// Every batch's offsets, one after another.
    pub offsets: Vec<u32>,
    /// Index in [`GroupPlan::offsets`] of each batch's first entry.
    pub bases: Vec<usize>,
}

impl GroupPlan {
    /// Cuts groups `offsets[g]..offsets[g + 1]` over `n_bins` bins.
    pub fn new(offsets: &[usize], n_bins: usize, limits: Limits, sizes: Sizes) -> Self {
        let max_modes = ((limits.max_binding / sizes.mode) as usize).max(1);
        let piece_len = MAX_GROUP_LEN.min(max_modes);
        let mut pieces = Vec::new();
        for (g, w) in offsets.windows(2).enumerate() {
            let mut s = w[0];
            loop {
                let e = (s + piece_len).min(w[1]);
                pieces.push((s, e, g));
                if e >= w[1] {
                    break;
                }
                s = e;
            }
        }
        // Pieces per batch: one dispatch dimension (and no more than
        // MAX_LOOP), one bin's sums in a binding, and the offsets window
        // (alignment slack below OFFSETS_ALIGN, the entries, the closing
        // entry) in a binding.
        let window_count = (limits.max_binding / 4).saturating_sub(OFFSETS_ALIGN as u64);
        let max_count = limits
            .max_groups
            .min(MAX_LOOP)
            .min(limits.max_binding / sizes.partial)
            .min(window_count)
            .max(1) as usize;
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
        let bins_per_batch = (limits.max_groups * WORKGROUP as u64)
            .min(limits.max_binding / sizes.omega2)
            .min(limits.max_binding / (sizes.partial * max_batch))
            .max(1);
        let mut all = Vec::new();
        let mut bases = Vec::new();
        for r in &batches {
            bases.push(all.len());
            let first = pieces[r.start].0;
            all.extend(pieces[r.clone()].iter().map(|p| (p.0 - first) as u32));
            all.push((pieces[r.end - 1].1 - first) as u32);
        }
        Self {
            pieces,
            batches,
            bin_batches: cut(n_bins, bins_per_batch),
            offsets: all,
            bases,
        }
    }

    /// The entries of [`GroupPlan::offsets`] that batch `k` binds: from the
    /// aligned entry at or before its first one to its closing one.
    pub fn window(&self, k: usize) -> Range<usize> {
        let base = self.bases[k];
        base / OFFSETS_ALIGN * OFFSETS_ALIGN..base + self.batches[k].len() + 1
    }

    /// The kernel parameters of group batch `k` over `n_bins`: its entries
    /// start at `group_base` within its window.
    pub fn params(&self, k: usize, n_bins: usize) -> Params {
        Params {
            n_modes: self.batch_modes(k).len() as u32,
            n_bins: n_bins as u32,
            n_chunks: self.batches[k].len() as u32,
            guard: 1.0,
            group_base: (self.bases[k] - self.window(k).start) as u32,
            ..Params::default()
        }
    }

    /// Mode range of batch `k`.
    pub fn batch_modes(&self, k: usize) -> Range<usize> {
        let r = self.batches[k].clone();
        self.pieces[r.start].0..self.pieces[r.end - 1].1
    }

    /// Bins of the largest bin batch.
    pub fn max_bins(&self) -> u64 {
        self.bin_batches.iter().map(|b| b.len()).max().unwrap_or(0) as u64
    }

    /// Pieces of the largest batch.
    pub fn max_batch(&self) -> u64 {
        self.batches.iter().map(|b| b.len()).max().unwrap_or(0) as u64
    }

    /// Host memory of grouped sums with this plan in format `sizes`;
    /// `unified`: the device's buffers live in host memory.
    pub fn host_bytes(&self, sizes: Sizes, unified: bool) -> HostBytes {
        let n_bins = self.bin_batches.last().map_or(0, |b| b.end);
        let n_groups = self.pieces.last().map_or(0, |p| p.2 + 1);
        let bins = self.max_bins();
        let out = bins * self.max_batch() * sizes.partial;
        let offsets = self.offsets.len() as u64 * 4;
        let (mut modes, mut largest) = (0u128, offsets.max(bins * sizes.omega2));
        for k in 0..self.batches.len() {
            let n = self.batch_modes(k).len() as u64;
            modes += buffer_bytes(n * sizes.mode) + buffer_bytes(n * sizes.mode_lo);
            largest = largest.max(n * (sizes.mode + sizes.mode_lo));
        }
        let device =
            modes + buffer_bytes(bins * sizes.omega2) + buffer_bytes(offsets) + buffer_bytes(out);
        HostBytes {
            device: if unified { device } else { 0 },
            staging: largest as u128,
            readback: buffer_bytes(out),
            output: (n_bins * n_groups) as u128 * 16,
        }
    }
}
