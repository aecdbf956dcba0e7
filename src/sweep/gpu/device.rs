//! Device resources: the wgpu device and queue of one adapter, the uniform
//! buffer, reusable storage and staging buffers, timestamp queries, and the
//! few operations every dispatch driver needs (upload, bind, run a pass,
//! read back). Created once per [`super::GpuContext`] and reused across
//! dispatches and calls. Knows nothing of modes or precisions.

use super::adapter::{shares_host_memory, Capabilities};
use super::layout::Params;
use super::plan::Limits;
use crate::error::GpuError;
use crate::error::Result;
use std::borrow::Cow;
use std::collections::HashMap;
use std::ops::Range;

/// Usage of every storage buffer: bound to kernels, written by uploads,
/// copied to readback staging.
const STORAGE: wgpu::BufferUsages = wgpu::BufferUsages::STORAGE
    .union(wgpu::BufferUsages::COPY_DST)
    .union(wgpu::BufferUsages::COPY_SRC);

/// Elements packed per step of an upload: the host scratch stays below
/// 2 MiB whatever the batch.
const UPLOAD_BLOCK: usize = 1 << 16;

/// Bytes of a buffer for `bytes` of data (multiples of 16, at least 16).
fn padded(bytes: u64) -> u64 {
    bytes.max(16).next_multiple_of(16)
}

struct Cached {
    buffer: wgpu::Buffer,
    size: u64,
}

/// One dispatch of a pass: pipeline, its bind group, workgroup counts.
pub type Dispatch<'a> = (&'a wgpu::ComputePipeline, &'a wgpu::BindGroup, [u32; 3]);

/// Device, queue and reusable buffers.
pub struct Device {
    device: wgpu::Device,
    queue: wgpu::Queue,
    info: wgpu::AdapterInfo,
    limits: wgpu::Limits,
    caps: Capabilities,
    timestamps: Option<(wgpu::QuerySet, f64)>,
    params: wgpu::Buffer,
    buffers: HashMap<&'static str, Cached>,
    /// Per mode batch, one buffer per part of the packed modes.
    mode_buffers: Vec<Vec<Cached>>,
}

impl Device {
    /// Opens a device on `adapter` with its full limits, `SHADER_F64` and
    /// `TIMESTAMP_QUERY` where offered.
    pub fn open(adapter: &wgpu::Adapter) -> Result<Self> {
        let info = adapter.get_info();
        let caps = Capabilities::from_features(adapter.features());
        let limits = adapter.limits();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("tiresweep"),
            required_features: caps.features(),
            required_limits: limits.clone(),
            ..Default::default()
        }))
        .map_err(|e| GpuError::RequestDevice {
            adapter: info.name.clone(),
            reason: e.to_string(),
        })?;
        let timestamps = caps.timestamps.then(|| {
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
            caps,
            timestamps,
            params,
            buffers: HashMap::new(),
            mode_buffers: Vec::new(),
        })
    }

    /// Compiles shader `name` (its composed WGSL) into a pipeline with
    /// entry point `main`, checking for validation errors.
    pub fn pipelines(&self, names: &[&'static str]) -> Result<Vec<wgpu::ComputePipeline>> {
        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let out = names
            .iter()
            .map(|name| {
                let module = self
                    .device
                    .create_shader_module(wgpu::ShaderModuleDescriptor {
                        label: Some(name),
                        source: wgpu::ShaderSource::Wgsl(Cow::Owned(super::layout::shader(name))),
                    });
                self.device
                    .create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                        label: Some(name),
                        layout: None,
                        module: &module,
                        entry_point: Some("main"),
                        compilation_options: Default::default(),
                        cache: None,
                    })
            })
            .collect();
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(GpuError::Pipeline {
                adapter: self.info.name.clone(),
                reason: e.to_string(),
            }
            .into());
        }
        Ok(out)
    }

    /// Adapter information.
    pub fn info(&self) -> &wgpu::AdapterInfo {
        &self.info
    }

    /// What the device offers.
    pub fn caps(&self) -> Capabilities {
        self.caps
    }

    /// Whether the device's buffers live in host memory.
    pub fn unified_memory(&self) -> bool {
        shares_host_memory(self.info.device_type)
    }

    /// Whether timestamps can be read.
    pub fn has_timestamps(&self) -> bool {
        self.timestamps.is_some()
    }

    /// The uniform buffer of every kernel.
    pub fn params(&self) -> &wgpu::Buffer {
        &self.params
    }

    /// The limits a plan must respect; `max_binding` caps the binding size
    /// below the device's.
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

    fn cached(
        &mut self,
        name: &'static str,
        bytes: u64,
        usage: wgpu::BufferUsages,
    ) -> wgpu::Buffer {
        let size = padded(bytes);
        if let Some(c) = self.buffers.get(name) {
            if c.size >= size {
                return c.buffer.clone();
            }
        }
        // Drop the old one first, so that both never exist at once.
        self.buffers.remove(name);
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

    /// A reusable storage buffer of at least `bytes`, kept under `name`.
    pub fn storage(&mut self, name: &'static str, bytes: u64) -> wgpu::Buffer {
        self.cached(name, bytes, STORAGE)
    }

    /// The storage buffers of mode batch `index`, part by part, each of at
    /// least the given bytes; batches from `keep` on are released first, so
    /// that an earlier, larger call does not hold memory.
    pub fn mode_buffers(&mut self, index: usize, keep: usize, bytes: &[u64]) -> Vec<wgpu::Buffer> {
        self.mode_buffers.truncate(keep);
        while self.mode_buffers.len() <= index {
            self.mode_buffers.push(Vec::new());
        }
        let parts = &mut self.mode_buffers[index];
        parts.truncate(bytes.len());
        for (p, &b) in bytes.iter().enumerate() {
            let size = padded(b);
            if parts.get(p).is_none_or(|c| c.size < size) {
                let c = Cached {
                    buffer: self.device.create_buffer(&wgpu::BufferDescriptor {
                        label: Some("modes"),
                        size,
                        usage: STORAGE,
                        mapped_at_creation: false,
                    }),
                    size,
                };
                if p < parts.len() {
                    parts[p] = c;
                } else {
                    parts.push(c);
                }
            }
        }
        parts.iter().map(|c| c.buffer.clone()).collect()
    }

    /// Writes `n` elements into `buffers` (element sizes `elem`, one per
    /// buffer) through wgpu's staging: `pack(range, parts)` fills elements
    /// `range` (relative to 0..n) of every part, a block at a time. The
    /// upload is flushed and waited for before returning, so its staging is
    /// released and at most one upload's staging exists at a time.
    pub fn upload(
        &self,
        buffers: &[wgpu::Buffer],
        elem: &[u64],
        n: usize,
        mut pack: impl FnMut(Range<usize>, &mut [&mut [u8]]) -> Result<()>,
    ) -> Result<()> {
        let mut views = Vec::new();
        for (b, &e) in buffers.iter().zip(elem) {
            let Some(size) = wgpu::BufferSize::new(n as u64 * e) else {
                continue;
            };
            let view = self
                .queue
                .write_buffer_with(b, 0, size)
                .ok_or(GpuError::Upload { bytes: size.get() })?;
            views.push((view, e as usize));
        }
        if views.is_empty() {
            return Ok(());
        }
        let mut scratch: Vec<Vec<u8>> = views
            .iter()
            .map(|(_, e)| vec![0; n.min(UPLOAD_BLOCK) * e])
            .collect();
        for start in (0..n).step_by(UPLOAD_BLOCK) {
            let end = (start + UPLOAD_BLOCK).min(n);
            let mut parts: Vec<&mut [u8]> = scratch
                .iter_mut()
                .zip(&views)
                .map(|(s, (_, e))| &mut s[..(end - start) * e])
                .collect();
            pack(start..end, &mut parts)?;
            for ((view, e), part) in views.iter_mut().zip(&parts) {
                view.slice(start * *e..end * *e).copy_from_slice(part);
            }
        }
        drop(views);
        self.queue.submit([]);
        self.wait()
    }

    /// Writes the uniform parameters of the next submission.
    pub fn write_params(&self, params: &Params) {
        self.queue
            .write_buffer(&self.params, 0, bytemuck::bytes_of(params));
    }

    /// A bind group for `pipeline`'s group 0: binding i is `buffers[i]`,
    /// whole, or the byte range given with it.
    pub fn bind(
        &self,
        pipeline: &wgpu::ComputePipeline,
        label: &str,
        buffers: &[(&wgpu::Buffer, Option<Range<u64>>)],
    ) -> wgpu::BindGroup {
        let entries: Vec<wgpu::BindGroupEntry> = buffers
            .iter()
            .enumerate()
            .map(|(i, (b, range))| wgpu::BindGroupEntry {
                binding: i as u32,
                resource: match range {
                    None => b.as_entire_binding(),
                    Some(r) => wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                        buffer: b,
                        offset: r.start,
                        size: wgpu::BufferSize::new(r.end - r.start),
                    }),
                },
            })
            .collect();
        self.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(label),
            layout: &pipeline.get_bind_group_layout(0),
            entries: &entries,
        })
    }

    /// Runs `dispatches` in one compute pass and submits it; with `timed`
    /// (and timestamps offered), returns the pass's GPU time in seconds,
    /// else 0.
    pub fn run_pass(&mut self, label: &str, timed: bool, dispatches: &[Dispatch]) -> Result<f64> {
        let timed = timed && self.timestamps.is_some();
        let mut enc = self.device.create_command_encoder(&Default::default());
        {
            let ts = self.timestamps.as_ref().filter(|_| timed).map(|(set, _)| {
                wgpu::ComputePassTimestampWrites {
                    query_set: set,
                    beginning_of_pass_write_index: Some(0),
                    end_of_pass_write_index: Some(1),
                }
            });
            let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some(label),
                timestamp_writes: ts,
            });
            for (pipeline, group, [x, y, z]) in dispatches {
                pass.set_pipeline(pipeline);
                pass.set_bind_group(0, *group, &[]);
                pass.dispatch_workgroups(*x, *y, *z);
            }
        }
        self.queue.submit([enc.finish()]);
        if !timed {
            return Ok(0.0);
        }
        let (set, period) = self.timestamps.clone().expect("timed only with timestamps");
        let resolve = self.cached(
            "timestamps",
            16,
            wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
        );
        let mut enc = self.device.create_command_encoder(&Default::default());
        enc.resolve_query_set(&set, 0..2, &resolve, 0);
        self.queue.submit([enc.finish()]);
        self.read_back(&resolve, 16, |raw| {
            let t0: u64 = bytemuck::pod_read_unaligned(&raw[0..8]);
            let t1: u64 = bytemuck::pod_read_unaligned(&raw[8..16]);
            t1.saturating_sub(t0) as f64 * period
        })
    }

    fn wait(&self) -> Result<()> {
        self.device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| GpuError::Readback {
                reason: format!("device poll failed: {e}"),
            })?;
        Ok(())
    }

    /// Copies the first `bytes` of `src` to the readback buffer, waits, and
    /// gives them to `read`.
    pub fn read_back<T>(
        &mut self,
        src: &wgpu::Buffer,
        bytes: u64,
        read: impl FnOnce(&[u8]) -> T,
    ) -> Result<T> {
        let staging = self.cached(
            "readback",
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
        self.wait()?;
        let lost = |reason: String| GpuError::Readback { reason };
        rx.recv()
            .map_err(|e| lost(format!("map callback lost: {e}")))?
            .map_err(|e| lost(format!("map failed: {e}")))?;
        let out = {
            let view = slice
                .get_mapped_range()
                .map_err(|e| lost(format!("cannot view the mapped buffer: {e:?}")))?;
            read(&view)
        };
        staging.unmap();
        Ok(out)
    }
}
