//! The wgpu context: adapter, device, queue, pipelines and buffers, created
//! once and reused across dispatches and calls.

use super::layout::{shader, Params, BINS_PER_INVOCATION, WORKGROUP};
use super::pack::{self, Scale};
use super::plan::{GroupPlan, Limits, Plan};
use super::twin::{SIZES_F32, SIZES_F64};
use crate::error::{Error, Result};
use crate::modal::ModalSet;
use num_complex::Complex64;
use std::borrow::Cow;
use std::time::Instant;

/// Arithmetic of the GPU kernels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Precision {
    /// f32 with compensated summation and split poles.
    #[default]
    F32,
    /// f64 (needs the adapter's SHADER_F64), + − × ÷ only.
    F64,
}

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
}

impl Default for Options {
    fn default() -> Self {
        Self {
            precision: Precision::F32,
            modes_per_chunk: DEFAULT_MODES_PER_CHUNK,
            max_binding: None,
            timestamps: false,
        }
    }
}

struct Cached {
    buffer: wgpu::Buffer,
    size: u64,
}

struct Pipelines {
    sum: wgpu::ComputePipeline,
    reduce: wgpu::ComputePipeline,
}

/// Device, queue, pipelines and reusable buffers.
pub struct GpuContext {
    device: wgpu::Device,
    queue: wgpu::Queue,
    info: wgpu::AdapterInfo,
    limits: wgpu::Limits,
    f32: Pipelines,
    f64: Option<Pipelines>,
    naive: wgpu::ComputePipeline,
    group: wgpu::ComputePipeline,
    timestamps: Option<(wgpu::QuerySet, f64)>,
    params: wgpu::Buffer,
    buffers: std::collections::HashMap<&'static str, Cached>,
    mode_buffers: Vec<(Cached, Cached)>,
}

fn device_type_name(t: wgpu::DeviceType) -> &'static str {
    match t {
        wgpu::DeviceType::DiscreteGpu => "discrete GPU",
        wgpu::DeviceType::IntegratedGpu => "integrated GPU",
        wgpu::DeviceType::VirtualGpu => "virtual GPU",
        wgpu::DeviceType::Cpu => "CPU (software)",
        wgpu::DeviceType::Other => "other",
    }
}

fn rank(t: wgpu::DeviceType) -> u8 {
    match t {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Cpu => 3,
        wgpu::DeviceType::Other => 4,
    }
}

/// Picks an adapter: the one whose name contains `WGPU_ADAPTER_NAME`
/// (case-insensitive) when that is set, otherwise the best by device type
/// (discrete, integrated, virtual, CPU). Backends follow `WGPU_BACKEND`.
fn pick_adapter() -> Result<wgpu::Adapter> {
    let instance =
        wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
    let backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::all());
    let mut adapters = pollster::block_on(instance.enumerate_adapters(backends));
    if let Ok(want) = std::env::var("WGPU_ADAPTER_NAME") {
        let want_l = want.to_lowercase();
        let names: Vec<String> = adapters.iter().map(|a| a.get_info().name).collect();
        return adapters
            .into_iter()
            .find(|a| a.get_info().name.to_lowercase().contains(&want_l))
            .ok_or_else(|| {
                Error::Gpu(format!(
                    "no adapter matches WGPU_ADAPTER_NAME={want:?}; available: {names:?}"
                ))
            });
    }
    adapters.sort_by_key(|a| rank(a.get_info().device_type));
    adapters.into_iter().next().ok_or_else(|| {
        Error::Gpu("no GPU adapter found (install a Vulkan driver, or Mesa's lavapipe for a software one; see README)".into())
    })
}

impl GpuContext {
    /// Acquires an adapter and a device, compiles every pipeline.
    pub fn new() -> Result<Self> {
        let adapter = pick_adapter()?;
        Self::from_adapter(adapter)
    }

    /// Builds the context on a given adapter.
    pub fn from_adapter(adapter: wgpu::Adapter) -> Result<Self> {
        let info = adapter.get_info();
        let features =
            adapter.features() & (wgpu::Features::SHADER_F64 | wgpu::Features::TIMESTAMP_QUERY);
        let limits = adapter.limits();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("tiresweep"),
            required_features: features,
            required_limits: limits.clone(),
            ..Default::default()
        }))
        .map_err(|e| Error::Gpu(format!("cannot open device on {}: {e}", info.name)))?;
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let pipeline = |name: &'static str| -> wgpu::ComputePipeline {
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(name),
                source: wgpu::ShaderSource::Wgsl(Cow::Owned(shader(name))),
            });
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(name),
                layout: None,
                module: &module,
                entry_point: Some("main"),
                compilation_options: Default::default(),
                cache: None,
            })
        };
        let f32 = Pipelines {
            sum: pipeline("modal_sum"),
            reduce: pipeline("reduce"),
        };
        let naive = pipeline("naive_sum");
        let group = pipeline("group_sum");
        let f64 = features
            .contains(wgpu::Features::SHADER_F64)
            .then(|| Pipelines {
                sum: pipeline("modal_sum_f64"),
                reduce: pipeline("reduce_f64"),
            });
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(Error::Gpu(format!("pipeline creation failed: {e}")));
        }
        let timestamps = features.contains(wgpu::Features::TIMESTAMP_QUERY).then(|| {
            let set = device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: 2,
            });
            (set, queue.get_timestamp_period() as f64 * 1e-9)
        });
        let params = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("params"),
            size: std::mem::size_of::<Params>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        Ok(Self {
            device,
            queue,
            info,
            limits,
            f32,
            f64,
            naive,
            group,
            timestamps,
            params,
            buffers: Default::default(),
            mode_buffers: Vec::new(),
        })
    }

    /// `name (backend, device type)` of the adapter.
    pub fn describe(&self) -> String {
        format!(
            "{} ({:?}, {}, driver {} {})",
            self.info.name,
            self.info.backend,
            device_type_name(self.info.device_type),
            self.info.driver,
            self.info.driver_info
        )
    }

    /// Adapter information.
    pub fn info(&self) -> &wgpu::AdapterInfo {
        &self.info
    }

    /// True on a software adapter (lavapipe, SwiftShader, llvmpipe).
    pub fn is_software(&self) -> bool {
        self.info.device_type == wgpu::DeviceType::Cpu
    }

    /// True when the f64 kernels are available.
    pub fn has_f64(&self) -> bool {
        self.f64.is_some()
    }

    /// True when GPU timestamps can be read.
    pub fn has_timestamps(&self) -> bool {
        self.timestamps.is_some()
    }

    /// The limits the batch plan must respect.
    pub fn plan_limits(&self, max_binding: Option<u64>) -> Limits {
        let device_max = self
            .limits
            .max_storage_buffer_binding_size
            .min(self.limits.max_buffer_size);
        Limits {
            max_binding: max_binding.map_or(device_max, |m| m.min(device_max)),
            max_groups: self.limits.max_compute_workgroups_per_dimension as u64,
        }
    }

    /// A bind group for `pipeline`'s group 0: binding i is `buffers[i]`.
    fn bind(
        &self,
        pipeline: &wgpu::ComputePipeline,
        label: &str,
        buffers: &[&wgpu::Buffer],
    ) -> wgpu::BindGroup {
        let entries: Vec<wgpu::BindGroupEntry> = buffers
            .iter()
            .enumerate()
            .map(|(i, b)| wgpu::BindGroupEntry {
                binding: i as u32,
                resource: b.as_entire_binding(),
            })
            .collect();
        self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(label),
            layout: &pipeline.get_bind_group_layout(0),
            entries: &entries,
        })
    }

    fn buffer(&mut self, name: &'static str, size: u64, usage: wgpu::BufferUsages) -> wgpu::Buffer {
        let size = size.max(16).next_multiple_of(16);
        if let Some(c) = self.buffers.get(name) {
            if c.size >= size {
                return c.buffer.clone();
            }
        }
        let buffer = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(name),
            size,
            usage,
            mapped_at_creation: false,
        });
        self.buffers.insert(
            name,
            Cached {
                buffer: buffer.clone(),
                size,
            },
        );
        buffer
    }

    fn mode_buffer(
        &mut self,
        index: usize,
        main_bytes: &[u8],
        lo_bytes: &[u8],
    ) -> (wgpu::Buffer, wgpu::Buffer) {
        let usage = wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST;
        let make = |device: &wgpu::Device, size: u64, label: &str| Cached {
            buffer: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: size.max(16).next_multiple_of(16),
                usage,
                mapped_at_creation: false,
            }),
            size: size.max(16).next_multiple_of(16),
        };
        while self.mode_buffers.len() <= index {
            self.mode_buffers.push((
                make(&self.device, 16, "modes"),
                make(&self.device, 16, "modes_lo"),
            ));
        }
        let (main, lo) = &mut self.mode_buffers[index];
        if main.size < main_bytes.len() as u64 {
            *main = make(&self.device, main_bytes.len() as u64, "modes");
        }
        if lo.size < lo_bytes.len() as u64 {
            *lo = make(&self.device, lo_bytes.len() as u64, "modes_lo");
        }
        self.queue.write_buffer(&main.buffer, 0, main_bytes);
        if !lo_bytes.is_empty() {
            self.queue.write_buffer(&lo.buffer, 0, lo_bytes);
        }
        (main.buffer.clone(), lo.buffer.clone())
    }

    fn read_back(&mut self, src: &wgpu::Buffer, bytes: u64) -> Result<Vec<u8>> {
        let staging = self.buffer(
            "staging",
            bytes,
            wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        );
        let mut enc = self.device.create_command_encoder(&Default::default());
        enc.copy_buffer_to_buffer(src, 0, &staging, 0, bytes);
        self.queue.submit([enc.finish()]);
        let slice = staging.slice(0..bytes);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| Error::Gpu(format!("device poll failed: {e}")))?;
        rx.recv()
            .map_err(|e| Error::Gpu(format!("readback lost: {e}")))?
            .map_err(|e| Error::Gpu(format!("readback failed: {e}")))?;
        let data = slice
            .get_mapped_range()
            .map_err(|e| Error::Gpu(format!("cannot map readback buffer: {e:?}")))?
            .to_vec();
        staging.unmap();
        Ok(data)
    }

    fn pass_time(&mut self) -> Result<f64> {
        let Some((set, period)) = &self.timestamps else {
            return Ok(0.0);
        };
        let (set, period) = (set.clone(), *period);
        let resolve = self.buffer(
            "timestamps",
            16,
            wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
        );
        let mut enc = self.device.create_command_encoder(&Default::default());
        enc.resolve_query_set(&set, 0..2, &resolve, 0);
        self.queue.submit([enc.finish()]);
        let raw = self.read_back(&resolve, 16)?;
        let t: &[u64] = bytemuck::cast_slice(&raw);
        Ok(t[1].saturating_sub(t[0]) as f64 * period)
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
        let f64_mode = opts.precision == Precision::F64;
        if f64_mode && self.f64.is_none() {
            return Err(Error::Gpu(format!(
                "--precision f64 needs SHADER_F64, which adapter {} does not offer",
                self.info.name
            )));
        }
        let sizes = if f64_mode { SIZES_F64 } else { SIZES_F32 };
        let plan = Plan::new(
            set.len(),
            omegas.len(),
            opts.modes_per_chunk,
            self.plan_limits(opts.max_binding),
            sizes,
        );
        let scale = Scale::new(set, omegas);
        let timing_on = opts.timestamps && self.timestamps.is_some();
        let mut kernel_s = 0.0;
        let mut invocations = 0;

        // Modes go up once per call, one buffer per mode batch.
        let mut mode_bufs = Vec::new();
        for (i, m) in plan.mode_batches.iter().enumerate() {
            let bufs = if f64_mode {
                let modes = pack::modes_f64(set, m.clone(), &scale);
                self.mode_buffer(i, bytemuck::cast_slice(&modes), &[])
            } else {
                let (hi, lo) = pack::modes_f32(set, m.clone(), &scale)?;
                self.mode_buffer(i, bytemuck::cast_slice(&hi), bytemuck::cast_slice(&lo))
            };
            mode_bufs.push(bufs);
        }
        let max_bins = plan.bin_batches.iter().map(|b| b.len()).max().unwrap_or(0) as u64;
        let max_chunks = plan
            .mode_batches
            .iter()
            .map(|m| plan.chunks(m.len()))
            .max()
            .unwrap_or(1);
        let storage = wgpu::BufferUsages::STORAGE
            | wgpu::BufferUsages::COPY_DST
            | wgpu::BufferUsages::COPY_SRC;
        let omega_buf = self.buffer("omega2", max_bins * 8, storage);
        let partials = self.buffer("partials", max_bins * max_chunks * sizes.partial, storage);
        let acc = self.buffer("acc", max_bins * sizes.acc, storage);
        let pipes = if f64_mode {
            self.f64.as_ref().unwrap()
        } else {
            &self.f32
        };
        let (sum_pipe, reduce_pipe) = (pipes.sum.clone(), pipes.reduce.clone());
        let sum_groups: Vec<wgpu::BindGroup> = mode_bufs
            .iter()
            .map(|(main, lo)| {
                if f64_mode {
                    self.bind(
                        &sum_pipe,
                        "modal_sum_f64",
                        &[&self.params, main, &omega_buf, &partials],
                    )
                } else {
                    self.bind(
                        &sum_pipe,
                        "modal_sum",
                        &[&self.params, main, lo, &omega_buf, &partials],
                    )
                }
            })
            .collect();
        let reduce_group = self.bind(&reduce_pipe, "reduce", &[&self.params, &partials, &acc]);

        let mut out = Vec::with_capacity(omegas.len());
        for bins in &plan.bin_batches {
            let w = &omegas[bins.clone()];
            if f64_mode {
                self.queue.write_buffer(
                    &omega_buf,
                    0,
                    bytemuck::cast_slice(&pack::omega2_f64(w, &scale)),
                );
            } else {
                self.queue.write_buffer(
                    &omega_buf,
                    0,
                    bytemuck::cast_slice(&pack::omega2_f32(w, &scale)),
                );
            }
            let groups_x = (bins.len() as u64).div_ceil(WORKGROUP as u64) as u32;
            let sum_groups_x =
                (bins.len() as u64).div_ceil(WORKGROUP as u64 * BINS_PER_INVOCATION as u64) as u32;
            for (i, sum_group) in sum_groups.iter().enumerate() {
                let params = plan.params(i, bins.len());
                invocations += sum_groups_x as u64 * WORKGROUP as u64 * params.n_chunks as u64;
                self.queue
                    .write_buffer(&self.params, 0, bytemuck::bytes_of(&params));
                let mut enc = self.device.create_command_encoder(&Default::default());
                {
                    let ts = if timing_on {
                        self.timestamps
                            .as_ref()
                            .map(|(set, _)| wgpu::ComputePassTimestampWrites {
                                query_set: set,
                                beginning_of_pass_write_index: Some(0),
                                end_of_pass_write_index: Some(1),
                            })
                    } else {
                        None
                    };
                    let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                        label: Some("modal sum"),
                        timestamp_writes: ts,
                    });
                    pass.set_pipeline(&sum_pipe);
                    pass.set_bind_group(0, sum_group, &[]);
                    pass.dispatch_workgroups(sum_groups_x, params.n_chunks, 1);
                    pass.set_pipeline(&reduce_pipe);
                    pass.set_bind_group(0, &reduce_group, &[]);
                    pass.dispatch_workgroups(groups_x, 1, 1);
                }
                self.queue.submit([enc.finish()]);
                if timing_on {
                    kernel_s += self.pass_time()?;
                }
            }
            let raw = self.read_back(&acc, bins.len() as u64 * sizes.acc)?;
            if f64_mode {
                out.extend(pack::unpack_f64(bytemuck::cast_slice(&raw), w, &scale));
            } else {
                out.extend(pack::unpack_f32(bytemuck::cast_slice(&raw), w, &scale));
            }
            progress(bins.len() as u64);
        }
        let timing = Timing {
            wall_s: t0.elapsed().as_secs_f64(),
            kernel_s: timing_on.then_some(kernel_s),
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
        let limits = self.plan_limits(None);
        if set.len() as u64 * 16 > limits.max_binding {
            return Err(Error::Gpu("naive kernel: modes exceed one binding".into()));
        }
        let scale = Scale::new(set, omegas);
        let (hi, lo) = pack::modes_f32(set, 0..set.len(), &scale)?;
        let (main, lo_buf) =
            self.mode_buffer(0, bytemuck::cast_slice(&hi), bytemuck::cast_slice(&lo));
        let max_bins = (limits.max_groups * WORKGROUP as u64).min(limits.max_binding / 8) as usize;
        let storage = wgpu::BufferUsages::STORAGE
            | wgpu::BufferUsages::COPY_DST
            | wgpu::BufferUsages::COPY_SRC;
        let n = omegas.len().min(max_bins) as u64;
        let omega_buf = self.buffer("omega2", n * 8, storage);
        let out_buf = self.buffer("naive_out", n * 8, storage);
        let group = self.bind(
            &self.naive,
            "naive_sum",
            &[&self.params, &main, &lo_buf, &omega_buf, &out_buf],
        );
        let mut out = Vec::with_capacity(omegas.len());
        let mut invocations = 0;
        for w in omegas.chunks(max_bins) {
            self.queue.write_buffer(
                &omega_buf,
                0,
                bytemuck::cast_slice(&pack::omega2_f32(w, &scale)),
            );
            let params = Params {
                n_modes: set.len() as u32,
                n_bins: w.len() as u32,
                guard: 1.0,
                ..Params::default()
            };
            self.queue
                .write_buffer(&self.params, 0, bytemuck::bytes_of(&params));
            let groups = (w.len() as u64).div_ceil(WORKGROUP as u64) as u32;
            invocations += groups as u64 * WORKGROUP as u64;
            let mut enc = self.device.create_command_encoder(&Default::default());
            {
                let mut pass = enc.begin_compute_pass(&Default::default());
                pass.set_pipeline(&self.naive);
                pass.set_bind_group(0, &group, &[]);
                pass.dispatch_workgroups(groups, 1, 1);
            }
            self.queue.submit([enc.finish()]);
            let raw = self.read_back(&out_buf, w.len() as u64 * 8)?;
            let sums: &[[f32; 2]] = bytemuck::cast_slice(&raw);
            let acc: Vec<[f32; 4]> = sums.iter().map(|s| [s[0], s[1], 0.0, 0.0]).collect();
            out.extend(pack::unpack_f32(&acc, w, &scale));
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

    /// Grouped sums `Σ_{r in group g} R_r / (Λ_r − ω²)` (no `iω`) on the GPU
    /// (`group_sum.wgsl`, f32); groups `offsets[g]..offsets[g + 1]`, output
    /// `[bin * n_groups + g]` in f64.
    pub fn group_sums(
        &mut self,
        set: &ModalSet,
        offsets: &[usize],
        omegas: &[f64],
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Vec<Complex64>> {
        let n_groups = offsets.len().saturating_sub(1);
        let mut out = vec![Complex64::new(0.0, 0.0); omegas.len() * n_groups];
        if n_groups == 0 || omegas.is_empty() {
            return Ok(out);
        }
        let scale = Scale::new(set, omegas);
        let plan = GroupPlan::new(offsets, omegas.len(), self.plan_limits(None), SIZES_F32);
        let storage = wgpu::BufferUsages::STORAGE
            | wgpu::BufferUsages::COPY_DST
            | wgpu::BufferUsages::COPY_SRC;
        let max_bins = plan.bin_batches.iter().map(|b| b.len()).max().unwrap_or(0) as u64;
        let max_batch = plan.batches.iter().map(|b| b.len()).max().unwrap_or(0) as u64;
        let omega_buf = self.buffer("omega2", max_bins * 8, storage);
        let out_buf = self.buffer("group_out", max_bins * max_batch * 8, storage);
        // Every batch's offsets, one after another, each with its closing
        // entry; group_base points at a batch's first entry.
        let mut all_offsets = Vec::new();
        let mut bases = Vec::new();
        let mut groups = Vec::new();
        for k in 0..plan.batches.len() {
            bases.push(all_offsets.len() as u32);
            all_offsets.extend(plan.batch_offsets(k));
            let (hi, lo) = pack::modes_f32(set, plan.batch_modes(k), &scale)?;
            groups.push(self.mode_buffer(k, bytemuck::cast_slice(&hi), bytemuck::cast_slice(&lo)));
        }
        let offsets_buf = self.buffer("offsets", all_offsets.len() as u64 * 4, storage);
        self.queue
            .write_buffer(&offsets_buf, 0, bytemuck::cast_slice(&all_offsets));
        let pipeline = self.group.clone();
        let bind_groups: Vec<wgpu::BindGroup> = groups
            .iter()
            .map(|(main, lo)| {
                self.bind(
                    &pipeline,
                    "group_sum",
                    &[&self.params, main, lo, &omega_buf, &offsets_buf, &out_buf],
                )
            })
            .collect();
        for bins in &plan.bin_batches {
            let w = &omegas[bins.clone()];
            self.queue.write_buffer(
                &omega_buf,
                0,
                bytemuck::cast_slice(&pack::omega2_f32(w, &scale)),
            );
            let groups_x =
                (bins.len() as u64).div_ceil(WORKGROUP as u64 * BINS_PER_INVOCATION as u64) as u32;
            for k in 0..plan.batches.len() {
                let n_in_batch = plan.batches[k].len();
                let params = plan.params(k, bins.len(), bases[k]);
                self.queue
                    .write_buffer(&self.params, 0, bytemuck::bytes_of(&params));
                let mut enc = self.device.create_command_encoder(&Default::default());
                {
                    let mut pass = enc.begin_compute_pass(&Default::default());
                    pass.set_pipeline(&pipeline);
                    pass.set_bind_group(0, &bind_groups[k], &[]);
                    pass.dispatch_workgroups(groups_x, n_in_batch as u32, 1);
                }
                self.queue.submit([enc.finish()]);
                let raw = self.read_back(&out_buf, (n_in_batch * bins.len()) as u64 * 8)?;
                super::twin::scatter_group_sums(
                    &plan,
                    k,
                    bins.clone(),
                    bytemuck::cast_slice(&raw),
                    n_groups,
                    &scale,
                    &mut out,
                );
            }
            progress(bins.len() as u64);
        }
        Ok(out)
    }
}
