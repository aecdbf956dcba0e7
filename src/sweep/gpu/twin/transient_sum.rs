//! CPU twin of `shaders/transient_sum.wgsl`: same bindings, same result.
//!
//! For sample j (lag `lags[j]`) and chunk k, with
//! `P = b̂ e^{−σΔ m} e^{2πi ((ν_q m mod 2^32) / 2^32 + ν_r m)}`:
//! `partials[k n_bins + 2j] = (Σ Re P, Σ Re P ŝ)`,
//! `partials[k n_bins + 2j + 1] = (Σ Re P ŝ², 0)`, f32, plain sums over
//! blocks of [`BLOCK`] modes joined by Neumaier's compensation;
//! `n_bins = 2 × samples`.

use super::neumaier;
use crate::error::Result;
use crate::modal::TimeSet;
use crate::sweep::gpu::layout::Params;
use crate::sweep::gpu::plan::Limits;
use crate::sweep::gpu::transient::{pack_modes, unpack, TimeModeF32, TimeScale, TIME_F32};
use crate::sweep::time::DecaySums;

/// Modes summed plainly before joining the compensated total (`BLOCK` in
/// the shader).
pub const BLOCK: usize = 32;

/// One mode at lag m, as the shader's `decay`: `(Re P, Re P ŝ)` and
/// `(Re P ŝ², 0)`.
pub fn decay(md: &TimeModeF32, m: u32) -> ([f32; 2], [f32; 2]) {
    let c = md.c;
    let mf = m as f32;
    let turns = (md.nu_q.wrapping_mul(m) as i32) as f32 * (1.0 / 4294967296.0) + md.nu_r * mf;
    let th = std::f32::consts::TAU * turns;
    let e = (-md.decay * mf).exp();
    let (er, ei) = (e * th.cos(), e * th.sin());
    let (pr, pi) = (c[0] * er - c[1] * ei, c[0] * ei + c[1] * er);
    let (qr, qi) = (pr * c[2] - pi * c[3], pr * c[3] + pi * c[2]);
    ([pr, qr], [qr * c[2] - qi * c[3], 0.0])
}

/// Runs the kernel over every (chunk, sample).
pub fn main(params: &Params, modes: &[TimeModeF32], lags: &[u32], partials: &mut [[f32; 2]]) {
    let n_bins = params.n_bins as usize;
    let mpc = params.modes_per_chunk as usize;
    let n_modes = params.n_modes as usize;
    for chunk in 0..params.n_chunks as usize {
        let (start, end) = ((chunk * mpc).min(n_modes), ((chunk + 1) * mpc).min(n_modes));
        for (j, &m) in lags.iter().enumerate().take(n_bins / 2) {
            let (mut s, mut c, mut t, mut u) = ([0.0f32; 2], [0.0f32; 2], [0.0f32; 2], [0.0f32; 2]);
            for base in (start..end).step_by(BLOCK) {
                let (mut b, mut a) = ([0.0f32; 2], [0.0f32; 2]);
                for r in base..(base + BLOCK).min(end) {
                    let (xv, aa) = decay(&modes[r], m);
                    b = [b[0] + xv[0], b[1] + xv[1]];
                    a = [a[0] + aa[0], a[1] + aa[1]];
                }
                neumaier(&mut s, &mut c, b);
                neumaier(&mut t, &mut u, a);
            }
            let at = chunk * n_bins + 2 * j;
            partials[at] = [s[0] + c[0], s[1] + c[1]];
            partials[at + 1] = [t[0] + u[0], t[1] + u[1]];
        }
    }
}

/// The time kernels run on the twins with the GPU's packing and plan:
/// [`DecaySums`] of `set` for lags `0..n_samples` at step `dt_s`.
pub fn decay_sums_f32(
    set: &TimeSet,
    dt_s: f64,
    n_samples: usize,
    modes_per_chunk: u64,
    limits: Limits,
) -> Result<DecaySums> {
    let fam = TIME_F32;
    let scale = TimeScale::new(set);
    let plan = fam.plan(set.len(), n_samples, modes_per_chunk, limits);
    let mut out = DecaySums::default();
    for batch in &plan.bin_batches {
        let ns = batch.len();
        let lags: Vec<u32> = batch.clone().map(|m| m as u32).collect();
        let mut acc = vec![[0.0f32; 4]; 2 * ns];
        for (i, modes) in plan.mode_batches.iter().enumerate() {
            let mut packed = vec![TimeModeF32::default(); modes.len()];
            pack_modes(set, modes.clone(), dt_s, &scale, &mut packed)?;
            let params = fam.params(&plan, i, ns);
            let mut partials = vec![[0.0f32; 2]; params.n_chunks as usize * 2 * ns];
            main(&params, &packed, &lags, &mut partials);
            super::reduce::main(&params, &partials, &mut acc);
        }
        unpack(&acc, &scale, &mut out);
    }
    Ok(out)
}
