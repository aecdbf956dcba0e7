//! The f64 CPU reference backend: parallel over frequency bins (rayon),
//! blocked over modes so that a tile of the modal set stays in L1 while a
//! block of bins runs over it, and vectorised over modes with independent
//! lane accumulators (AVX-512 where the processor has it, chosen at run
//! time).
//!
//! Per pair the work is one division: `R / (Λ − ω²) = R conj(d) / |d|²`
//! with `d = Λ − ω²`. Lane sums are added pairwise, then tile by tile, so
//! the rounding error grows far slower than the number of modes.

use super::Backend;
use crate::lanes::pairwise;
use crate::modal::ModalSet;
use num_complex::Complex64;
use rayon::prelude::*;

/// Modes per tile: 4 arrays × 1024 × 8 bytes = 32 KiB, inside L1.
const TILE_MODES: usize = 1024;
/// Bins per block: each block walks the whole modal set once.
const BIN_BLOCK: usize = 32;
/// Independent accumulator lanes.
const LANES: usize = 16;

/// The f64 CPU backend.
#[derive(Debug, Default, Clone, Copy)]
pub struct CpuBackend;

impl Backend for CpuBackend {
    fn is_cpu(&self) -> bool {
        true
    }

    fn describe(&self) -> String {
        format!(
            "cpu-f64 (rayon, {} threads, modal sums {}, closed forms {})",
            rayon::current_num_threads(),
            if has_avx512() { "avx512" } else { "portable" },
            crate::lanes::isa().name()
        )
    }

    fn evaluate(
        &mut self,
        set: &ModalSet,
        omegas_rad_s: &[f64],
        progress: &(dyn Fn(u64) + Sync),
    ) -> crate::error::Result<Vec<Complex64>> {
        Ok(evaluate(set, omegas_rad_s, progress))
    }

    fn group_sums(
        &mut self,
        set: &ModalSet,
        offsets: &[usize],
        omegas_rad_s: &[f64],
        progress: &(dyn Fn(u64) + Sync),
    ) -> crate::error::Result<Vec<Complex64>> {
        Ok(group_sums(set, offsets, omegas_rad_s, progress))
    }
}

/// `S_g(ω) = Σ_{r in group g} R_r / (Λ_r − ω²)` (no `iω`) for groups
/// `offsets[g]..offsets[g + 1]`, every bin, f64; output `[bin * n_groups + g]`.
/// Parallel over bins; each group summed with the vectorised tile kernel.
pub fn group_sums(
    set: &ModalSet,
    offsets: &[usize],
    omegas_rad_s: &[f64],
    progress: &(dyn Fn(u64) + Sync),
) -> Vec<Complex64> {
    let n_groups = offsets.len().saturating_sub(1);
    let mut out = vec![Complex64::new(0.0, 0.0); omegas_rad_s.len() * n_groups];
    if n_groups == 0 {
        return out;
    }
    let wide = has_avx512();
    out.par_chunks_mut(n_groups)
        .zip(omegas_rad_s.par_iter())
        .for_each(|(row, &w)| {
            #[cfg(target_arch = "x86_64")]
            if wide {
                // SAFETY: the features were detected at run time.
                unsafe { groups_avx512(set, offsets, w * w, row) };
            } else {
                groups(set, offsets, w * w, row);
            }
            #[cfg(not(target_arch = "x86_64"))]
            {
                let _ = wide;
                groups(set, offsets, w * w, row);
            }
            progress(1);
        });
    out
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq,avx2,fma")]
unsafe fn groups_avx512(set: &ModalSet, offsets: &[usize], w2: f64, row: &mut [Complex64]) {
    groups(set, offsets, w2, row)
}

#[inline(always)]
fn groups(set: &ModalSet, offsets: &[usize], w2: f64, row: &mut [Complex64]) {
    for (g, y) in row.iter_mut().enumerate() {
        let (a, b) = (offsets[g], offsets[g + 1]);
        let mut sum = (0.0, 0.0);
        let mut s = a;
        while s < b {
            let e = (s + TILE_MODES).min(b);
            let (re, im) = tile_sum(
                &set.pole_re[s..e],
                &set.pole_im[s..e],
                &set.res_re[s..e],
                &set.res_im[s..e],
                w2,
            );
            sum.0 += re;
            sum.1 += im;
            s = e;
        }
        *y = Complex64::new(sum.0, sum.1);
    }
}

/// Whether the CPU has every feature the AVX-512 kernels enable (this
/// file's and `transient::cpu`'s; a unit test checks both lists).
pub(crate) fn has_avx512() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        // Exactly the features the `target_feature` kernels enable (a unit
        // test checks the two lists against each other).
        std::is_x86_feature_detected!("avx512f")
            && std::is_x86_feature_detected!("avx512dq")
            && std::is_x86_feature_detected!("avx2")
            && std::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// `Y(ω)` in m/(N s) for every `omegas_rad_s`, f64.
pub fn evaluate(
    set: &ModalSet,
    omegas_rad_s: &[f64],
    progress: &(dyn Fn(u64) + Sync),
) -> Vec<Complex64> {
    let mut out = vec![Complex64::new(0.0, 0.0); omegas_rad_s.len()];
    let wide = has_avx512();
    out.par_chunks_mut(BIN_BLOCK)
        .zip(omegas_rad_s.par_chunks(BIN_BLOCK))
        .for_each(|(out, omegas)| {
            let mut sums = [(0.0, 0.0); BIN_BLOCK];
            #[cfg(target_arch = "x86_64")]
            if wide {
                // SAFETY: the features were detected at run time.
                unsafe { block_avx512(set, omegas, &mut sums) };
            } else {
                block(set, omegas, &mut sums);
            }
            #[cfg(not(target_arch = "x86_64"))]
            {
                let _ = wide;
                block(set, omegas, &mut sums);
            }
            for ((y, &w), &(sr, si)) in out.iter_mut().zip(omegas).zip(sums.iter()) {
                // iω (sr + i si)
                *y = Complex64::new(-w * si, w * sr);
            }
            progress(omegas.len() as u64);
        });
    out
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq,avx2,fma")]
unsafe fn block_avx512(set: &ModalSet, omegas: &[f64], sums: &mut [(f64, f64); BIN_BLOCK]) {
    block(set, omegas, sums)
}

/// `Σ_r R_r / (Λ_r − ω²)` for each ω of a block of bins.
#[inline(always)]
fn block(set: &ModalSet, omegas: &[f64], sums: &mut [(f64, f64); BIN_BLOCK]) {
    let n = set.len();
    let mut start = 0;
    while start < n {
        let end = (start + TILE_MODES).min(n);
        let pr = &set.pole_re[start..end];
        let pi = &set.pole_im[start..end];
        let rr = &set.res_re[start..end];
        let ri = &set.res_im[start..end];
        for (s, &w) in sums.iter_mut().zip(omegas) {
            let (a, b) = tile_sum(pr, pi, rr, ri, w * w);
            s.0 += a;
            s.1 += b;
        }
        start = end;
    }
}

#[inline(always)]
fn tile_sum(pr: &[f64], pi: &[f64], rr: &[f64], ri: &[f64], w2: f64) -> (f64, f64) {
    let mut acc_re = [0.0f64; LANES];
    let mut acc_im = [0.0f64; LANES];
    let full = pr.len() / LANES * LANES;
    for base in (0..full).step_by(LANES) {
        let pr: &[f64; LANES] = pr[base..base + LANES].try_into().unwrap();
        let pi: &[f64; LANES] = pi[base..base + LANES].try_into().unwrap();
        let rr: &[f64; LANES] = rr[base..base + LANES].try_into().unwrap();
        let ri: &[f64; LANES] = ri[base..base + LANES].try_into().unwrap();
        for j in 0..LANES {
            let dr = pr[j] - w2;
            let di = pi[j];
            let inv = 1.0 / (dr * dr + di * di);
            acc_re[j] += (rr[j] * dr + ri[j] * di) * inv;
            acc_im[j] += (ri[j] * dr - rr[j] * di) * inv;
        }
    }
    for r in full..pr.len() {
        let dr = pr[r] - w2;
        let di = pi[r];
        let inv = 1.0 / (dr * dr + di * di);
        acc_re[r - full] += (rr[r] * dr + ri[r] * di) * inv;
        acc_im[r - full] += (ri[r] * dr - rr[r] * di) * inv;
    }
    (pairwise(&acc_re), pairwise(&acc_im))
}

#[cfg(test)]
mod tests {
    /// The features every `#[target_feature(enable = ...)]` kernel of this
    /// file enables, against those `has_avx512` detects at run time: calling
    /// a kernel on a CPU without one of its features is undefined behaviour.
    #[test]
    fn avx512_kernels_enable_exactly_the_detected_features() {
        let src = include_str!("cpu.rs");
        let transient = include_str!("time/cpu.rs");
        let mut enabled = Vec::new();
        for part in src
            .split("#[target_feature(enable = \"")
            .skip(1)
            .chain(transient.split("#[target_feature(enable = \"").skip(1))
        {
            let list = part.split('"').next().unwrap_or("");
            let mut f: Vec<&str> = list.split(',').map(str::trim).collect();
            f.sort_unstable();
            enabled.push(f);
        }
        assert!(enabled.len() >= 3, "kernels not found");
        let body = src
            .split("pub(crate) fn has_avx512() -> bool {")
            .nth(1)
            .and_then(|b| b.split("\n}\n").next())
            .expect("has_avx512");
        let mut detected: Vec<&str> = body
            .split("is_x86_feature_detected!(\"")
            .skip(1)
            .filter_map(|p| p.split('"').next())
            .collect();
        detected.sort_unstable();
        for f in &enabled {
            assert_eq!(f, &detected, "enabled {f:?} vs detected {detected:?}");
        }
    }
}
