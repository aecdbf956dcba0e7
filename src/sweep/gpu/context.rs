//! The dispatch drivers: the modal sum ([`GpuContext::evaluate`]), the
//! unchunked baseline and grouped sums, on a [`Device`] with its compiled
//! kernel families. A driver packs through its family's format, cuts by the
//! plan, checks the plan's host memory against the budget before any
//! buffer exists, and never branches on precision.

use super::adapter::{self, AdapterRequest, Capabilities};
use super::device::Device;
use super::family::{Family, Precision, F32};
use super::layout::{Params, WORKGROUP};
use super::pack::{self, Scale};
use super::plan::{GroupPlan, Limits, Plan};
use crate::error::GpuError;
use crate::error::Result;
use crate::modal::ModalSet;
use num_complex::Complex64;
use std::time::Instant;

/// What one evaluation cost.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timing {
    /// Wall time of the whole call: upload, dispatch, readback, s.
    pub wall_s: f64,
    /// Sum of GPU timestamps over the compute passes, s, where the adapter
    /// offers timestamp queries and they were asked for.
    pub kernel_s: Option<f64>,
    /// Invocations launched by the summation kernel.
    pub invocations: u64,
}

/// Modes per chunk by default: 2048 keeps at least 1e5 invocations in
/// flight for 1024 bins × 1e6 modes (4 bins per invocation, 489 chunks).
pub const DEFAULT_MODES_PER_CHUNK: u64 = 2048;

/// Options of one evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Kernel arithmetic.
    pub precision: Precision,
    /// Modes per chunk (one invocation's share of a mode batch).
    pub modes_per_chunk: u64,
    /// Cap on the storage binding size, bytes (the device's limit when
    /// larger); lets tests force many batches.
    pub max_binding: Option<u64>,
    /// Read GPU timestamps around every pass.
    pub timestamps: bool,
    /// Host memory one call may allocate (device buffers where they live in
    /// host memory, upload staging, readback, results), bytes; `None`:
    /// unlimited. A call that would need more is refused before it
    /// allocates anything.
    pub host_budget_bytes: Option<u128>,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            precision: Precision::F32,
            modes_per_chunk: DEFAULT_MODES_PER_CHUNK,
            max_binding: None,
            timestamps: false,
            host_budget_bytes: None,
        }
    }
}

/// One family's compiled kernels.
#[derive(Clone)]
struct Kernels {
    family: &'static Family,
    sum: wgpu::ComputePipeline,
    reduce: wgpu::ComputePipeline,
}

/// A device with every kernel compiled.
pub struct GpuContext {
    dev: Device,
    f32: Kernels,
    f64: Option<Kernels>,
    naive: wgpu::ComputePipeline,
    group: wgpu::ComputePipeline,
}

impl GpuContext {
    /// Any adapter (the best by device type, or the one `WGPU_ADAPTER_NAME`
    /// names), on the backends of `WGPU_BACKEND`.
    pub fn new() -> Result<Self> {
        Self::open(AdapterRequest::default())
    }

    /// The adapter that meets `req` ([`adapter::choose`]).
    pub fn open(req: AdapterRequest) -> Result<Self> {
        Self::from_adapter(adapter::pick(req)?)
    }

    /// Builds the context on a given adapter.
    pub fn from_adapter(adapter: wgpu::Adapter) -> Result<Self> {
        let dev = Device::open(&adapter)?;
        let kernels = |dev: &Device, family: &'static Family| -> Result<Kernels> {
            let p = dev.pipelines(&[family.sum_shader, family.reduce_shader])?;
            let [sum, reduce] = <[_; 2]>::try_from(p).expect("two pipelines");
            Ok(Kernels {
                family,
                sum,
                reduce,
            })
        };
        let f32 = kernels(&dev, &F32)?;
        let f64 = match dev.caps().shader_f64 {
            true => Some(kernels(&dev, Precision::F64.family())?),
            false => None,
        };
        let [naive, group] =
            <[_; 2]>::try_from(dev.pipelines(&["naive_sum", "group_sum"])?).expect("two pipelines");
        Ok(Self {
            dev,
            f32,
            f64,
            naive,
            group,
        })
    }

    /// `name (backend, device type, driver)` of the adapter.
    pub fn describe(&self) -> String {
        let info = self.dev.info();
        format!(
            "{} ({:?}, {}, driver {} {})",
            info.name,
            info.backend,
            adapter::device_type_name(info.device_type),
            info.driver,
            info.driver_info
        )
    }

    /// Adapter information.
    pub fn info(&self) -> &wgpu::AdapterInfo {
        self.dev.info()
    }

    /// What the adapter offers.
    pub fn capabilities(&self) -> Capabilities {
        self.dev.caps()
    }

    /// True on a software adapter (lavapipe, SwiftShader, llvmpipe).
    pub fn is_software(&self) -> bool {
        self.dev.info().device_type == wgpu::DeviceType::Cpu
    }

    /// True when the f64 kernels are available.
    pub fn has_f64(&self) -> bool {
        self.f64.is_some()
    }

    /// True when GPU timestamps can be read.
    pub fn has_timestamps(&self) -> bool {
        self.dev.has_timestamps()
    }

    /// The limits the batch plan must respect.
    pub fn plan_limits(&self, max_binding: Option<u64>) -> Limits {
        self.dev.plan_limits(max_binding)
    }

    /// The cut [`GpuContext::evaluate`] runs for `n_modes × n_bins` with
    /// `opts` (precision, chunk length, binding cap).
    pub fn plan(&self, n_modes: usize, n_bins: usize, opts: Options) -> Plan {
        Plan::new(
            n_modes,
            n_bins,
            opts.modes_per_chunk,
            self.plan_limits(opts.max_binding),
            opts.precision.family().format.sizes,
        )
    }

    /// The cut [`GpuContext::group_sums_with`] runs for `offsets` over
    /// `n_bins` with `opts` (binding cap).
    pub fn group_plan(&self, offsets: &[usize], n_bins: usize, opts: Options) -> GroupPlan {
        GroupPlan::new(
            offsets,
            n_bins,
            self.plan_limits(opts.max_binding),
            F32.format.sizes,
        )
    }

    /// Whether this adapter's buffers live in host memory (they count
    /// against [`Options::host_budget_bytes`]).
    pub fn unified_memory(&self) -> bool {
        self.dev.unified_memory()
    }

    /// `Ok` when kernels of `precision` run here.
    pub fn require(&self, precision: Precision) -> Result<()> {
        Ok(self.capabilities().require(precision, &self.info().name)?)
    }

    fn kernels(&self, precision: Precision) -> Result<Kernels> {
        self.require(precision)?;
        Ok(match precision {
            Precision::F32 => self.f32.clone(),
            Precision::F64 => self
                .f64
                .clone()
                .expect("compiled where SHADER_F64 is offered"),
        })
    }

    /// Uploads the modes of every batch; one list of buffers (the format's
    /// parts) per batch.
    fn upload_modes(
        &mut self,
        format: &pack::Format,
        set: &ModalSet,
        batches: &[std::ops::Range<usize>],
        scale: &Scale,
    ) -> Result<Vec<Vec<wgpu::Buffer>>> {
        let sizes = format.sizes;
        let elem: Vec<u64> = [sizes.mode, sizes.mode_lo]
            .into_iter()
            .filter(|&e| e > 0)
            .collect();
        let mut out = Vec::with_capacity(batches.len());
        for (i, m) in batches.iter().enumerate() {
            let n = m.len();
            let bytes: Vec<u64> = elem.iter().map(|e| e * n as u64).collect();
            let bufs = self.dev.mode_buffers(i, batches.len(), &bytes);
            self.dev.upload(&bufs, &elem, n, |r, parts| {
                let (main, lo) = match parts {
                    [main, lo] => (&mut **main, &mut **lo),
                    [main] => (&mut **main, &mut [] as &mut [u8]),
                    _ => unreachable!("one or two parts"),
                };
                (format.pack_modes)(set, m.start + r.start..m.start + r.end, scale, main, lo)
            })?;
            out.push(bufs);
        }
        Ok(out)
    }

    /// Uploads `ŵ²` of `w` into `buf` in `format`.
    fn upload_omega2(
        &self,
        format: &pack::Format,
        buf: &wgpu::Buffer,
        w: &[f64],
        scale: &Scale,
    ) -> Result<()> {
        self.dev.upload(
            std::slice::from_ref(buf),
            &[format.sizes.omega2],
            w.len(),
            |r, parts| {
                (format.pack_omega2)(&w[r], scale, parts[0]);
                Ok(())
            },
        )
    }

    /// `Y(ω)` in m/(N s) for every bin, on the GPU.
    pub fn evaluate(
        &mut self,
        set: &ModalSet,
        omegas: &[f64],
        opts: Options,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<(Vec<Complex64>, Timing)> {
        let t0 = Instant::now();
        let k = self.kernels(opts.precision)?;
        let (family, format) = (k.family, k.family.format);
        let plan = self.plan(set.len(), omegas.len(), opts);
        plan.host_bytes(format.sizes, self.unified_memory()).check(
            opts.host_budget_bytes,
            &format!(
                "the GPU {} evaluation of {} modes x {} bins",
                family.precision.name(),
                set.len(),
                omegas.len()
            ),
        )?;
        let scale = Scale::new(set, omegas);
        let timed = opts.timestamps && self.has_timestamps();
        let mut kernel_s = 0.0;
        let mut invocations = 0;

        // Modes go up once per call, one set of buffers per mode batch.
        let mode_bufs = self.upload_modes(format, set, &plan.mode_batches, &scale)?;
        let bins = plan.max_bins();
        let omega_buf = self.dev.storage("omega2", bins * format.sizes.omega2);
        let partials = self
            .dev
            .storage("partials", bins * plan.max_chunks() * format.sizes.partial);
        let acc = self.dev.storage("acc", bins * format.sizes.acc);
        let params = self.dev.params().clone();
        let sum_groups: Vec<wgpu::BindGroup> = mode_bufs
            .iter()
            .map(|modes| {
                let mut b = vec![(&params, None)];
                b.extend(modes.iter().map(|m| (m, None)));
                b.extend([(&omega_buf, None), (&partials, None)]);
                self.dev.bind(&k.sum, family.sum_shader, &b)
            })
            .collect();
        let reduce_group = self.dev.bind(
            &k.reduce,
            family.reduce_shader,
            &[(&params, None), (&partials, None), (&acc, None)],
        );

        let mut out = Vec::with_capacity(omegas.len());
        for bins in &plan.bin_batches {
            let w = &omegas[bins.clone()];
            self.upload_omega2(format, &omega_buf, w, &scale)?;
            for (i, sum_group) in sum_groups.iter().enumerate() {
                let p = plan.params(i, w.len());
                invocations += family.invocations(w.len(), p.n_chunks);
                self.dev.write_params(&p);
                kernel_s += self.dev.run_pass(
                    "modal sum",
                    timed,
                    &[
                        (
                            &k.sum,
                            sum_group,
                            [family.sum_groups(w.len()), p.n_chunks, 1],
                        ),
                        (
                            &k.reduce,
                            &reduce_group,
                            [family.reduce_groups(w.len()), 1, 1],
                        ),
                    ],
                )?;
            }
            self.dev
                .read_back(&acc, w.len() as u64 * format.sizes.acc, |raw| {
                    (format.unpack)(raw, w, &scale, &mut out)
                })?;
            progress(w.len() as u64);
        }
        let timing = Timing {
            wall_s: t0.elapsed().as_secs_f64(),
            kernel_s: timed.then_some(kernel_s),
            invocations,
        };
        Ok((out, timing))
    }

    /// The baseline: one invocation per bin looping over every mode
    /// (`naive_sum.wgsl`), f32, plain summation. For the benchmark and for
    /// showing why the engine chunks; never for results. Errors when the
    /// modes do not fit one binding.
    pub fn evaluate_naive(
        &mut self,
        set: &ModalSet,
        omegas: &[f64],
    ) -> Result<(Vec<Complex64>, Timing)> {
        let t0 = Instant::now();
        let format = F32.format;
        let limits = self.plan_limits(None);
        let bytes = set.len() as u64 * format.sizes.mode;
        if bytes > limits.max_binding {
            return Err(GpuError::BindingTooLarge {
                what: format!("the unchunked kernel's buffer of {} modes", set.len()),
                bytes,
                limit_bytes: limits.max_binding,
            }
            .into());
        }
        let scale = Scale::new(set, omegas);
        #[allow(clippy::single_range_in_vec_init)]
        let modes = self
            .upload_modes(format, set, &[0..set.len()], &scale)?
            .remove(0);
        let max_bins = (limits.max_groups * WORKGROUP as u64).min(limits.max_binding / 8) as usize;
        let n = omegas.len().min(max_bins) as u64;
        let omega_buf = self.dev.storage("omega2", n * format.sizes.omega2);
        let out_buf = self.dev.storage("naive_out", n * 8);
        let params = self.dev.params().clone();
        let group = self.dev.bind(
            &self.naive,
            "naive_sum",
            &[
                (&params, None),
                (&modes[0], None),
                (&modes[1], None),
                (&omega_buf, None),
                (&out_buf, None),
            ],
        );
        let naive = self.naive.clone();
        let mut out = Vec::with_capacity(omegas.len());
        let mut invocations = 0;
        for w in omegas.chunks(max_bins) {
            self.upload_omega2(format, &omega_buf, w, &scale)?;
            self.dev.write_params(&Params {
                n_modes: set.len() as u32,
                n_bins: w.len() as u32,
                guard: 1.0,
                ..Params::default()
            });
            let groups = (w.len() as u64).div_ceil(WORKGROUP as u64) as u32;
            invocations += groups as u64 * WORKGROUP as u64;
            self.dev
                .run_pass("naive sum", false, &[(&naive, &group, [groups, 1, 1])])?;
            self.dev.read_back(&out_buf, w.len() as u64 * 8, |raw| {
                out.extend(
                    raw.chunks_exact(8)
                        .zip(w)
                        .map(|(s, &wb)| Complex64::new(0.0, wb) * pack::group_sum_f32(s, &scale)),
                )
            })?;
        }
        Ok((
            out,
            Timing {
                wall_s: t0.elapsed().as_secs_f64(),
                kernel_s: None,
                invocations,
            },
        ))
    }

    /// [`GpuContext::group_sums_with`] with the default [`Options`].
    pub fn group_sums(
        &mut self,
        set: &ModalSet,
        offsets: &[usize],
        omegas: &[f64],
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Vec<Complex64>> {
        self.group_sums_with(set, offsets, omegas, Options::default(), progress)
    }

    /// Grouped sums `Σ_{r in group g} R_r / (Λ_r − ω²)` (no `iω`) on the GPU
    /// (`group_sum.wgsl`, f32 only); groups `offsets[g]..offsets[g + 1]`,
    /// output `[bin * n_groups + g]` in f64. `opts.max_binding` and
    /// `opts.host_budget_bytes` apply; `modes_per_chunk` and `timestamps`
    /// do not.
    pub fn group_sums_with(
        &mut self,
        set: &ModalSet,
        offsets: &[usize],
        omegas: &[f64],
        opts: Options,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Vec<Complex64>> {
        if opts.precision != Precision::F32 {
            return Err(GpuError::F32Only {
                operation: "group sums (maps, truncation studies)",
            }
            .into());
        }
        let format = F32.format;
        let n_groups = offsets.len().saturating_sub(1);
        if n_groups == 0 || omegas.is_empty() {
            return Ok(vec![Complex64::new(0.0, 0.0); omegas.len() * n_groups]);
        }
        let plan = self.group_plan(offsets, omegas.len(), opts);
        plan.host_bytes(format.sizes, self.unified_memory()).check(
            opts.host_budget_bytes,
            &format!(
                "the GPU group sums of {} modes in {n_groups} groups x {} bins",
                set.len(),
                omegas.len()
            ),
        )?;
        let mut out = vec![Complex64::new(0.0, 0.0); omegas.len() * n_groups];
        let scale = Scale::new(set, omegas);
        let batches: Vec<_> = (0..plan.batches.len())
            .map(|k| plan.batch_modes(k))
            .collect();
        let mode_bufs = self.upload_modes(format, set, &batches, &scale)?;
        let bins = plan.max_bins();
        let omega_buf = self.dev.storage("omega2", bins * format.sizes.omega2);
        let out_buf = self
            .dev
            .storage("group_out", bins * plan.max_batch() * format.sizes.partial);
        let offsets_buf = self.dev.storage("offsets", plan.offsets.len() as u64 * 4);
        self.dev.upload(
            std::slice::from_ref(&offsets_buf),
            &[4],
            plan.offsets.len(),
            |r, parts| {
                parts[0].copy_from_slice(bytemuck::cast_slice(&plan.offsets[r]));
                Ok(())
            },
        )?;
        let params = self.dev.params().clone();
        let bind_groups: Vec<wgpu::BindGroup> = mode_bufs
            .iter()
            .enumerate()
            .map(|(k, modes)| {
                let win = plan.window(k);
                let mut b = vec![(&params, None)];
                b.extend(modes.iter().map(|m| (m, None)));
                b.extend([
                    (&omega_buf, None),
                    (&offsets_buf, Some(win.start as u64 * 4..win.end as u64 * 4)),
                    (&out_buf, None),
                ]);
                self.dev.bind(&self.group, "group_sum", &b)
            })
            .collect();
        let pipeline = self.group.clone();
        for bins in &plan.bin_batches {
            let w = &omegas[bins.clone()];
            self.upload_omega2(format, &omega_buf, w, &scale)?;
            for (k, bind_group) in bind_groups.iter().enumerate() {
                let p = plan.params(k, w.len());
                self.dev.write_params(&p);
                self.dev.run_pass(
                    "group sum",
                    false,
                    &[(
                        &pipeline,
                        bind_group,
                        [F32.sum_groups(w.len()), p.n_chunks, 1],
                    )],
                )?;
                let bytes = p.n_chunks as u64 * w.len() as u64 * format.sizes.partial;
                self.dev.read_back(&out_buf, bytes, |raw| {
                    super::twin::scatter_group_sums(
                        &plan,
                        k,
                        bins.clone(),
                        raw,
                        n_groups,
                        &scale,
                        &mut out,
                    )
                })?;
            }
            progress(w.len() as u64);
        }
        Ok(out)
    }
}
