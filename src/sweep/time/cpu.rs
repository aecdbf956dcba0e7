//! The f64 CPU reference of the time sums: rayon over blocks of samples,
//! modes in L1-sized tiles, vectorised over modes with independent lanes
//! (AVX-512 where the processor has it, chosen at run time).
//!
//! For each mode the exponential is advanced by a recurrence,
//! `e^{s (m + 1) Δt} = e^{s m Δt} e^{s Δt}` (one complex product per
//! mode-sample pair, no transcendental function), restarted at the start of
//! every block of [`BLOCK_SAMPLES`] samples from `exp`, `cos` and `sin` of
//! the exact argument, so its rounding error stays below
//! `BLOCK_SAMPLES · 2ε` relative whatever the record's length.

use super::{DecaySums, TimeBackend};
use crate::lanes::pairwise;
use crate::modal::TimeSet;
use rayon::prelude::*;

/// Samples between restarts of the recurrence.
pub const BLOCK_SAMPLES: usize = 512;
/// Modes per tile: 12 arrays × 256 × 8 bytes = 24 KiB, inside L1.
const TILE_MODES: usize = 256;
/// Independent accumulator lanes.
const LANES: usize = 8;

/// The f64 CPU backend of the time sums.
#[derive(Debug, Default, Clone, Copy)]
pub struct CpuTime;

impl TimeBackend for CpuTime {
    fn describe(&self) -> String {
        format!(
            "cpu-f64 (rayon, {} threads, {})",
            rayon::current_num_threads(),
            if crate::sweep::cpu::has_avx512() {
                "avx512"
            } else {
                "portable"
            }
        )
    }

    fn decay_sums(
        &mut self,
        set: &TimeSet,
        dt_s: f64,
        n_samples: usize,
        progress: &(dyn Fn(u64) + Sync),
    ) -> crate::error::Result<DecaySums> {
        Ok(decay_sums(set, dt_s, n_samples, progress))
    }
}

/// The constants of [`LANES`] modes, lane by lane (a padded lane has zero
/// coefficients).
#[derive(Clone, Copy, Default)]
struct Group {
    /// `e^{s Δt}`.
    w_re: [f64; LANES],
    w_im: [f64; LANES],
    /// `s`, for the restarts.
    s_re: [f64; LANES],
    s_im: [f64; LANES],
    /// Coefficients `a`, `a s`, `a s²`: (re, im) pairs.
    c: [[f64; LANES]; 6],
}

/// Modes in groups of [`LANES`], tiles of [`TILE_MODES`] modes.
fn tiles(set: &TimeSet, dt: f64) -> Vec<Vec<Group>> {
    let groups: Vec<Group> = (0..set.len())
        .step_by(LANES)
        .map(|start| {
            let mut g = Group::default();
            for (l, r) in (start..(start + LANES).min(set.len())).enumerate() {
                let m = set.mode(r);
                let w = (m.s * dt).exp();
                g.w_re[l] = w.re;
                g.w_im[l] = w.im;
                g.s_re[l] = m.s.re;
                g.s_im[l] = m.s.im;
                for (q, c) in [m.a, m.a * m.s, m.a * m.s * m.s].iter().enumerate() {
                    g.c[2 * q][l] = c.re;
                    g.c[2 * q + 1][l] = c.im;
                }
            }
            g
        })
        .collect();
    groups
        .chunks(TILE_MODES / LANES)
        .map(|c| c.to_vec())
        .collect()
}

/// `D_q[m] = Σ_r 2 Re(a_r s_r^q e^{s_r m Δt})` for q = 0, 1, 2 and
/// `m = 0..n_samples`, f64. `progress` is called with the samples finished
/// since its last call.
pub fn decay_sums(
    set: &TimeSet,
    dt_s: f64,
    n_samples: usize,
    progress: &(dyn Fn(u64) + Sync),
) -> DecaySums {
    let tiles = tiles(set, dt_s);
    let mut out = [
        vec![0.0; n_samples],
        vec![0.0; n_samples],
        vec![0.0; n_samples],
    ];
    let wide = crate::sweep::cpu::has_avx512();
    let [x, v, a] = &mut out;
    x.par_chunks_mut(BLOCK_SAMPLES)
        .zip(v.par_chunks_mut(BLOCK_SAMPLES))
        .zip(a.par_chunks_mut(BLOCK_SAMPLES))
        .enumerate()
        .for_each(|(b, ((x, v), a))| {
            let m0 = b * BLOCK_SAMPLES;
            #[cfg(target_arch = "x86_64")]
            if wide {
                // SAFETY: the features were detected at run time.
                unsafe { block_avx512(&tiles, dt_s, m0, [x, v, a]) };
            } else {
                block(&tiles, dt_s, m0, [x, v, a]);
            }
            #[cfg(not(target_arch = "x86_64"))]
            {
                let _ = wide;
                block(&tiles, dt_s, m0, [x, v, a]);
            }
            progress(x.len() as u64);
        });
    let [x, v, a] = out;
    DecaySums { x, v, a }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq,avx2,fma")]
unsafe fn block_avx512(tiles: &[Vec<Group>], dt: f64, m0: usize, out: [&mut [f64]; 3]) {
    block(tiles, dt, m0, out)
}

/// One block of samples `m0..m0 + out.len()`, every tile.
#[inline(always)]
fn block(tiles: &[Vec<Group>], dt: f64, m0: usize, out: [&mut [f64]; 3]) {
    let [ox, ov, oa] = out;
    let t0 = m0 as f64 * dt;
    let mut state: Vec<[[f64; LANES]; 2]> = Vec::with_capacity(TILE_MODES / LANES);
    for tile in tiles {
        // The exponential at the block's first sample, from the exact
        // argument. A mode decayed past 1e-200 of its start is flushed to
        // zero, so that the recurrence never runs on subnormal numbers.
        state.clear();
        for g in tile {
            let mut e = [[0.0; LANES]; 2];
            for l in 0..LANES {
                let mag = (g.s_re[l] * t0).exp();
                let mag = if mag < 1e-200 { 0.0 } else { mag };
                let (s, c) = (g.s_im[l] * t0).sin_cos();
                e[0][l] = mag * c;
                e[1][l] = mag * s;
            }
            state.push(e);
        }
        for j in 0..ox.len() {
            let mut acc = [[0.0f64; LANES]; 3];
            for (g, e) in tile.iter().zip(state.iter_mut()) {
                // Local copies, so that the compiler sees no aliasing
                // between the state and the constants and vectorises.
                let [p, q] = *e;
                let g = *g;
                let mut next = [[0.0f64; LANES]; 2];
                for l in 0..LANES {
                    acc[0][l] += g.c[0][l] * p[l] - g.c[1][l] * q[l];
                    acc[1][l] += g.c[2][l] * p[l] - g.c[3][l] * q[l];
                    acc[2][l] += g.c[4][l] * p[l] - g.c[5][l] * q[l];
                    next[0][l] = p[l] * g.w_re[l] - q[l] * g.w_im[l];
                    next[1][l] = p[l] * g.w_im[l] + q[l] * g.w_re[l];
                }
                *e = next;
            }
            ox[j] += 2.0 * pairwise(&acc[0]);
            ov[j] += 2.0 * pairwise(&acc[1]);
            oa[j] += 2.0 * pairwise(&acc[2]);
        }
    }
}
