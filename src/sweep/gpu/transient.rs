//! The time kernel of `tiresweep transient` on the GPU: sums of decaying
//! exponentials `D_q[m] = Σ_r 2 Re(b_r s_r^q e^{s_r m Δt})`, q = 0, 1, 2,
//! over modes × samples (`shaders/transient_sum.wgsl`, then `reduce.wgsl`),
//! in f32, with its kernel family, packing and dispatch driver.
//!
//! **Family.** [`TIME_F32`]: the summation and reduction shaders, four
//! samples per invocation, the packed sizes. The reduction is the
//! frequency engine's own: each sample is two of its "bins", `(x, v)` and
//! `(a, 0)`, so the dispatch plan is [`Plan`] with half the workgroup limit
//! (the reduction runs over twice as many bins as there are samples).
//!
//! **Packing** (the f64 → f32 boundary of time sets, beside
//! [`super::pack`] for modal sets): `b̂ = b / B0`, `ŝ = s / S0` with
//! `B0 = max |b|`, `S0 = max |s|`, so every packed value is at most one in
//! size and `D_q = 2 B0 S0^q Σ Re(b̂ ŝ^q E)`, unscaled in f64. The phase:
//! the turns per sample `ν = Im(s) Δt / 2π` are reduced modulo one in f64
//! and split as `ν = ν_q / 2^32 + ν_r` with `ν_q` a u32 and
//! `|ν_r| ≤ 2^-33`; the kernel forms the phase at lag m as
//! `(ν_q m mod 2^32) / 2^32 + ν_r m` turns, the first term by wrapping u32
//! multiplication, exact, so the argument of `cos` and `sin` lies in
//! `[−π, π]` with an error of about `2π × 3e-8` rad at any lag: f32 keeps
//! its accuracy at long times without any per-chunk host work. The decay
//! `exp(−σΔ m)` has a relative error of about `1e-7 σΔ m`, negligible
//! beside the size of the decayed term.
//!
//! **f32 only.** An f64 kernel would need `exp`, `cos` and `sin` in f64,
//! which some drivers (lavapipe) compute wrongly; the f64 reference is the
//! CPU's.

use super::adapter::{self, AdapterRequest};
use super::device::Device;
use super::family::Precision;
use super::layout::{Params, WORKGROUP};
use super::plan::{Limits, Plan, Sizes};
use crate::error::GpuError;
use crate::error::Result;
use crate::modal::TimeSet;
use crate::sweep::time::{DecaySums, TimeBackend};
use bytemuck::{Pod, Zeroable};
use std::f64::consts::PI;
use std::ops::Range;

/// One packed mode. Keep in sync with `TimeMode` in
/// `shaders/transient_sum.wgsl` (a test compares naga's offsets).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Pod, Zeroable)]
pub struct TimeModeF32 {
    /// `(Re b̂, Im b̂, Re ŝ, Im ŝ)`.
    pub c: [f32; 4],
    /// `σΔ = −Re(s) Δt`, nepers per sample.
    pub decay: f32,
    /// `ν_r`, turns per sample.
    pub nu_r: f32,
    /// `ν_q`, units of 2^-32 turns per sample.
    pub nu_q: u32,
    /// Padding to 32 bytes.
    pub pad: u32,
}

const _: () = assert!(std::mem::size_of::<TimeModeF32>() == 32);

/// The scale factors of one call: `B0 = max |b|`, `S0 = max |s|`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeScale {
    /// `B0`.
    pub b0: f64,
    /// `S0`, 1/s.
    pub s0: f64,
}

impl TimeScale {
    /// Scale factors of `set`.
    pub fn new(set: &TimeSet) -> Self {
        let (mut b0, mut s0) = (0.0f64, 0.0f64);
        for r in 0..set.len() {
            let m = set.mode(r);
            b0 = b0.max(m.a.norm());
            s0 = s0.max(m.s.norm());
        }
        Self {
            b0: if b0 > 0.0 { b0 } else { 1.0 },
            s0: if s0 > 0.0 { s0 } else { 1.0 },
        }
    }
}

/// Packs modes `range` of `set` for step `dt_s` (module docs).
pub fn pack_modes(
    set: &TimeSet,
    range: Range<usize>,
    dt_s: f64,
    scale: &TimeScale,
    out: &mut [TimeModeF32],
) -> Result<()> {
    for (r, o) in range.zip(out.iter_mut()) {
        let m = set.mode(r);
        let b = m.a / scale.b0;
        let s = m.s / scale.s0;
        let nu = m.s.im * dt_s / (2.0 * PI);
        let frac = nu - nu.floor();
        let q = (frac * 4294967296.0).round();
        let nu_r = frac - q / 4294967296.0;
        let v = TimeModeF32 {
            c: [b.re as f32, b.im as f32, s.re as f32, s.im as f32],
            decay: (-m.s.re * dt_s) as f32,
            nu_r: nu_r as f32,
            nu_q: (q as u64 & 0xffff_ffff) as u32,
            pad: 0,
        };
        if !(v.c.iter().all(|x| x.is_finite()) && v.decay.is_finite() && v.nu_r.is_finite()) {
            return Err(GpuError::NotRepresentable {
                mode: r,
                pole: format!("s = {}", m.s),
                residue: format!("a = {}", m.a),
            }
            .into());
        }
        *o = v;
    }
    Ok(())
}

/// Appends the decay sums of compensated accumulators (two `(s, c)`
/// vec4 per sample: `(x, v)` and `(a, 0)`) to `out`, unscaled in f64.
pub fn unpack(acc: &[[f32; 4]], scale: &TimeScale, out: &mut DecaySums) {
    let (kx, kv, ka) = (
        2.0 * scale.b0,
        2.0 * scale.b0 * scale.s0,
        2.0 * scale.b0 * scale.s0 * scale.s0,
    );
    for pair in acc.chunks_exact(2) {
        let (xv, a) = (pair[0], pair[1]);
        out.x.push(kx * (xv[0] as f64 + xv[2] as f64));
        out.v.push(kv * (xv[1] as f64 + xv[3] as f64));
        out.a.push(ka * (a[0] as f64 + a[2] as f64));
    }
}

/// The time kernel family.
#[derive(Debug, Clone, Copy)]
pub struct TimeFamily {
    /// Shader of the partial sums per chunk (`shaders/<name>.wgsl`).
    pub sum_shader: &'static str,
    /// Shader adding the partial sums into the accumulators.
    pub reduce_shader: &'static str,
    /// Invocations per workgroup of both.
    pub workgroup: u32,
    /// Samples one summation invocation evaluates.
    pub samples_per_invocation: u32,
    /// Bytes per element: mode, lag (`omega2`), partial and accumulator
    /// per sample (two reduce bins each).
    pub sizes: Sizes,
    /// Modes per chunk by default.
    pub modes_per_chunk: u64,
}

/// The f32 time kernels (`transient_sum`, `reduce`).
pub const TIME_F32: TimeFamily = TimeFamily {
    sum_shader: "transient_sum",
    reduce_shader: "reduce",
    workgroup: WORKGROUP,
    samples_per_invocation: 4,
    sizes: Sizes {
        mode: 32,
        mode_lo: 0,
        omega2: 4,
        partial: 16,
        acc: 32,
    },
    modes_per_chunk: 4096,
};

/// The condition-normalised tolerance of the f32 time kernel:
/// `|D_gpu − D_ref| ≤ TOL × Σ_r 2 |b_r| |s_r|^q e^{Re s_r m Δt}` at every
/// sample of a record up to about 40 nepers of its slowest mode's decay
/// (phase about 2e-7 rad and summation rounding about 1e-7 at any time,
/// Neumaier-compensated; the decay's f32 exponent adds about 1e-7 per
/// neper to the relative error of a decayed term, while its error against
/// the term's first amplitude stays below 4e-8).
pub const TIME_F32_TOL: f64 = 5e-6;

impl TimeFamily {
    /// The cut of `n_modes × n_samples` for `limits`: [`Plan`] with half
    /// the workgroup limit, since the reduction runs over two bins per
    /// sample.
    pub fn plan(
        &self,
        n_modes: usize,
        n_samples: usize,
        modes_per_chunk: u64,
        limits: Limits,
    ) -> Plan {
        let halved = Limits {
            max_binding: limits.max_binding,
            max_groups: (limits.max_groups / 2).max(1),
        };
        Plan::new(n_modes, n_samples, modes_per_chunk, halved, self.sizes)
    }

    /// The kernel parameters of mode batch `batch` over `n_samples`
    /// samples: `n_bins = 2 n_samples`.
    pub fn params(&self, plan: &Plan, batch: usize, n_samples: usize) -> Params {
        Params {
            n_bins: 2 * n_samples as u32,
            ..plan.params(batch, n_samples)
        }
    }

    /// Workgroups along x of the summation over `n_samples`.
    pub fn sum_groups(&self, n_samples: usize) -> u32 {
        (n_samples as u64).div_ceil(self.workgroup as u64 * self.samples_per_invocation as u64)
            as u32
    }

    /// Workgroups along x of the reduction (two bins per sample).
    pub fn reduce_groups(&self, n_samples: usize) -> u32 {
        (2 * n_samples as u64).div_ceil(self.workgroup as u64) as u32
    }
}

/// Options of the GPU time sums.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeOptions {
    /// Modes per chunk.
    pub modes_per_chunk: u64,
    /// Cap on the storage binding size, bytes (tests force batches).
    pub max_binding: Option<u64>,
    /// Host memory one call may allocate, bytes; `None`: unlimited.
    pub host_budget_bytes: Option<u128>,
}

impl Default for TimeOptions {
    fn default() -> Self {
        Self {
            modes_per_chunk: TIME_F32.modes_per_chunk,
            max_binding: None,
            host_budget_bytes: None,
        }
    }
}

/// A device with the time kernels compiled: a [`TimeBackend`].
pub struct GpuTime {
    dev: Device,
    sum: wgpu::ComputePipeline,
    reduce: wgpu::ComputePipeline,
    /// Options of every call.
    pub opts: TimeOptions,
    /// Wall time of the last call, s.
    pub last_wall_s: f64,
}

/// Opens the time kernels on an adapter: any (software ones included)
/// when `any_adapter`, else hardware only (the command line's `auto`),
/// with a host-memory budget.
pub fn open(any_adapter: bool, budget_bytes: u128) -> Result<GpuTime> {
    let req = AdapterRequest {
        hardware_only: !any_adapter,
        precision: Precision::F32,
    };
    let mut g = GpuTime::from_adapter(adapter::pick(req)?)?;
    g.opts.host_budget_bytes = Some(budget_bytes);
    Ok(g)
}

impl GpuTime {
    /// The time kernels on a given adapter, default options.
    pub fn from_adapter(adapter: wgpu::Adapter) -> Result<Self> {
        let dev = Device::open(&adapter)?;
        let p = dev.pipelines(&[TIME_F32.sum_shader, TIME_F32.reduce_shader])?;
        let [sum, reduce] = <[_; 2]>::try_from(p).expect("two pipelines");
        Ok(Self {
            dev,
            sum,
            reduce,
            opts: TimeOptions::default(),
            last_wall_s: 0.0,
        })
    }

    /// The limits a plan must respect.
    pub fn plan_limits(&self) -> Limits {
        self.dev.plan_limits(self.opts.max_binding)
    }

    /// Adapter information.
    pub fn info(&self) -> &wgpu::AdapterInfo {
        self.dev.info()
    }

    /// True on a software adapter (lavapipe).
    pub fn is_software(&self) -> bool {
        self.dev.info().device_type == wgpu::DeviceType::Cpu
    }
}

impl TimeBackend for GpuTime {
    fn describe(&self) -> String {
        let info = self.dev.info();
        format!(
            "gpu-f32 on {} ({:?}, {}, driver {} {})",
            info.name,
            info.backend,
            adapter::device_type_name(info.device_type),
            info.driver,
            info.driver_info
        )
    }

    fn decay_sums(
        &mut self,
        set: &TimeSet,
        dt_s: f64,
        n_samples: usize,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<DecaySums> {
        let t0 = std::time::Instant::now();
        let fam = TIME_F32;
        let mut out = DecaySums {
            x: Vec::with_capacity(n_samples),
            v: Vec::with_capacity(n_samples),
            a: Vec::with_capacity(n_samples),
        };
        if n_samples == 0 {
            return Ok(out);
        }
        let plan = fam.plan(
            set.len(),
            n_samples,
            self.opts.modes_per_chunk,
            self.plan_limits(),
        );
        let mut host = plan.host_bytes(fam.sizes, self.dev.unified_memory());
        // Three f64 results per sample, not one complex.
        host.output = n_samples as u128 * 24;
        host.check(
            self.opts.host_budget_bytes,
            &format!(
                "the GPU time sums of {} modes x {n_samples} samples",
                set.len()
            ),
        )?;
        let scale = TimeScale::new(set);
        let n_batches = plan.mode_batches.len();
        let mut mode_bufs = Vec::with_capacity(n_batches);
        for (i, m) in plan.mode_batches.iter().enumerate() {
            let bytes = m.len() as u64 * fam.sizes.mode;
            let bufs = self.dev.mode_buffers(i, n_batches, &[bytes]);
            self.dev
                .upload(&bufs, &[fam.sizes.mode], m.len(), |r, parts| {
                    let mut typed = vec![TimeModeF32::zeroed(); r.len()];
                    pack_modes(
                        set,
                        m.start + r.start..m.start + r.end,
                        dt_s,
                        &scale,
                        &mut typed,
                    )?;
                    parts[0].copy_from_slice(bytemuck::cast_slice(&typed));
                    Ok(())
                })?;
            mode_bufs.push(bufs);
        }
        let samples = plan.max_bins();
        let lags = self.dev.storage("lags", samples * fam.sizes.omega2);
        let partials = self
            .dev
            .storage("partials", samples * plan.max_chunks() * fam.sizes.partial);
        let acc = self.dev.storage("acc", samples * fam.sizes.acc);
        let params = self.dev.params().clone();
        let sum_groups: Vec<wgpu::BindGroup> = mode_bufs
            .iter()
            .map(|modes| {
                self.dev.bind(
                    &self.sum,
                    fam.sum_shader,
                    &[
                        (&params, None),
                        (&modes[0], None),
                        (&lags, None),
                        (&partials, None),
                    ],
                )
            })
            .collect();
        let reduce_group = self.dev.bind(
            &self.reduce,
            fam.reduce_shader,
            &[(&params, None), (&partials, None), (&acc, None)],
        );
        let (sum, reduce) = (self.sum.clone(), self.reduce.clone());
        for batch in &plan.bin_batches {
            let ns = batch.len();
            let start = batch.start;
            self.dev
                .upload(std::slice::from_ref(&lags), &[4], ns, |r, parts| {
                    let l: Vec<u32> = (start + r.start..start + r.end).map(|m| m as u32).collect();
                    parts[0].copy_from_slice(bytemuck::cast_slice(&l));
                    Ok(())
                })?;
            for (i, group) in sum_groups.iter().enumerate() {
                let p = fam.params(&plan, i, ns);
                self.dev.write_params(&p);
                self.dev.run_pass(
                    "transient sum",
                    false,
                    &[
                        (&sum, group, [fam.sum_groups(ns), p.n_chunks, 1]),
                        (&reduce, &reduce_group, [fam.reduce_groups(ns), 1, 1]),
                    ],
                )?;
            }
            self.dev.read_back(&acc, ns as u64 * fam.sizes.acc, |raw| {
                let a: Vec<[f32; 4]> = raw
                    .chunks_exact(16)
                    .map(bytemuck::pod_read_unaligned)
                    .collect();
                unpack(&a, &scale, &mut out)
            })?;
            progress(ns as u64);
        }
        self.last_wall_s = t0.elapsed().as_secs_f64();
        Ok(out)
    }
}
