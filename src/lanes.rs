//! The lanes every vectorised sum shares, in the models and the backends
//! alike: the instruction set detected at run time ([`Isa`], [`isa`]), the
//! lane count of a chunk ([`LANES`]), the pairwise reduction of lanes
//! ([`pairwise`]), and the maps of a per-bin or per-block evaluation over
//! bins in parallel (rayon: [`map_bins`], [`map_blocks`]).
//!
//! A leaf: it knows of the error type and of [`crate::cancel`] (each block
//! of bins looks for a request to stop) and nothing else of the crate.

use num_complex::Complex64;
use rayon::prelude::*;

/// Lanes per chunk of the vector kernels (the closed forms' and the
/// rolling sums'); blocks of bins are multiples of it.
pub const LANES: usize = 32;

/// Bins per block of [`map_bins`].
const BIN_BLOCK: usize = 32;

/// The instruction set the kernels run with on this processor.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Isa {
    /// AVX-512 (F, DQ) with AVX2 and FMA: 8 lanes per instruction.
    Avx512,
    /// AVX2 with FMA: 4 lanes per instruction.
    Avx2,
    /// The target's baseline (SSE2 on x86-64): 2 lanes per instruction.
    Portable,
}

impl Isa {
    /// The best set this processor has (detected once).
    pub fn detect() -> Isa {
        #[cfg(target_arch = "x86_64")]
        {
            use std::sync::OnceLock;
            static ISA: OnceLock<Isa> = OnceLock::new();
            *ISA.get_or_init(|| {
                if std::env::var_os("TIRESWEEP_PORTABLE").is_some() {
                    Isa::Portable
                } else if std::is_x86_feature_detected!("avx512f")
                    && std::is_x86_feature_detected!("avx512dq")
                    && std::is_x86_feature_detected!("avx2")
                    && std::is_x86_feature_detected!("fma")
                {
                    Isa::Avx512
                } else if std::is_x86_feature_detected!("avx2")
                    && std::is_x86_feature_detected!("fma")
                {
                    Isa::Avx2
                } else {
                    Isa::Portable
                }
            })
        }
        #[cfg(not(target_arch = "x86_64"))]
        {
            Isa::Portable
        }
    }

    /// `avx512`, `avx2` or `portable`.
    pub fn name(self) -> &'static str {
        match self {
            Isa::Avx512 => "avx512",
            Isa::Avx2 => "avx2",
            Isa::Portable => "portable",
        }
    }
}

/// The instruction set the vector paths use here.
pub fn isa() -> Isa {
    Isa::detect()
}

/// `f(ω)` at every bin, in parallel over blocks of bins (rayon), for
/// evaluations that are not modal sums (the closed forms); the first error
/// is returned. `progress(n)`: n more bins done.
pub fn map_bins<F>(
    omegas_rad_s: &[f64],
    progress: &(dyn Fn(u64) + Sync),
    f: F,
) -> crate::error::Result<Vec<Complex64>>
where
    F: Fn(f64) -> crate::error::Result<Complex64> + Sync,
{
    map_chunks(omegas_rad_s, BIN_BLOCK, progress, |ws| {
        ws.iter().map(|&w| f(w)).collect()
    })
}

/// `f` over chunks of `block` bins in parallel, results in order, the first
/// error returned.
fn map_chunks<F>(
    omegas_rad_s: &[f64],
    block: usize,
    progress: &(dyn Fn(u64) + Sync),
    f: F,
) -> crate::error::Result<Vec<Complex64>>
where
    F: Fn(&[f64]) -> crate::error::Result<Vec<Complex64>> + Sync,
{
    let mut out = Vec::with_capacity(omegas_rad_s.len());
    for b in par_blocks(omegas_rad_s, block, progress, f)? {
        out.extend(b);
    }
    Ok(out)
}

/// `f(ω-block)` over blocks of `block` bins in parallel (rayon), the
/// blocks' results in bin order, the first error (by block) returned; each
/// block looks for a request to stop first ([`crate::cancel`]);
/// `progress(k)`: k more bins done.
pub fn par_blocks<T, F>(
    omegas_rad_s: &[f64],
    block: usize,
    progress: &(dyn Fn(u64) + Sync),
    f: F,
) -> crate::error::Result<Vec<T>>
where
    T: Send,
    F: Fn(&[f64]) -> crate::error::Result<T> + Sync,
{
    let blocks: Vec<crate::error::Result<T>> = omegas_rad_s
        .par_chunks(block.max(1))
        .map(|ws| {
            crate::cancel::check()?;
            let out = f(ws);
            progress(ws.len() as u64);
            out
        })
        .collect();
    blocks.into_iter().collect()
}

/// `f(ω-block)` over blocks of bins in parallel (rayon), for evaluations
/// that take many bins at once (the closed forms' vector paths); blocks are
/// multiples of the vector kernels' lane count, small enough to share the
/// work out. The first error is returned; `progress(n)`: n more bins done.
pub fn map_blocks<F>(
    omegas_rad_s: &[f64],
    progress: &(dyn Fn(u64) + Sync),
    f: F,
) -> crate::error::Result<Vec<Complex64>>
where
    F: Fn(&[f64]) -> crate::error::Result<Vec<Complex64>> + Sync,
{
    let lanes = LANES;
    let share = omegas_rad_s
        .len()
        .div_ceil(8 * rayon::current_num_threads())
        .div_ceil(lanes)
        * lanes;
    map_chunks(omegas_rad_s, share.clamp(lanes, 32 * lanes), progress, f)
}

/// `f(ω-block)` over blocks of `block` bins in parallel (rayon), each block
/// giving `n` series (one per pair of points, say) over its bins; each
/// series joined in bin order, the first error returned; `progress(k)`: k
/// more bins done.
pub fn map_series_blocks<F>(
    omegas_rad_s: &[f64],
    block: usize,
    n: usize,
    progress: &(dyn Fn(u64) + Sync),
    f: F,
) -> crate::error::Result<Vec<Vec<Complex64>>>
where
    F: Fn(&[f64]) -> crate::error::Result<Vec<Vec<Complex64>>> + Sync,
{
    let mut out = vec![Vec::with_capacity(omegas_rad_s.len()); n];
    for b in par_blocks(omegas_rad_s, block, progress, f)? {
        for (o, v) in out.iter_mut().zip(b) {
            o.extend(v);
        }
    }
    Ok(out)
}

/// The sum of `N` lanes (a power of two) added pairwise, the last step of
/// every lane-parallel sum of the CPU backends (frequency and time).
#[inline(always)]
pub fn pairwise<const N: usize>(x: &[f64; N]) -> f64 {
    let mut v = *x;
    let mut width = N / 2;
    while width > 0 {
        for j in 0..width {
            v[j] += v[j + width];
        }
        width /= 2;
    }
    v[0]
}
