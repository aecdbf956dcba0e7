//! Adapter choice: which backends to look on (`WGPU_BACKEND`), which
//! adapter to take (`WGPU_ADAPTER_NAME`, else the best device type that
//! meets the request) and what it can do ([`Capabilities`]). Also the one
//! piece of process environment the GPU path repairs: `XDG_RUNTIME_DIR`,
//! without which the Vulkan loader's window-system probing prints an error
//! line on every run.
//!
//! The choice itself ([`choose`]) is a pure function of the candidates, so
//! it is tested on made-up adapters.

use super::family::Precision;
use crate::error::GpuError;

/// What an adapter offers that the engine cares about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Capabilities {
    /// `SHADER_F64`: the f64 kernels can run.
    pub shader_f64: bool,
    /// `TIMESTAMP_QUERY`: GPU timestamps around passes.
    pub timestamps: bool,
}

impl Capabilities {
    /// The capabilities in a wgpu feature set.
    pub fn from_features(f: wgpu::Features) -> Self {
        Self {
            shader_f64: f.contains(wgpu::Features::SHADER_F64),
            timestamps: f.contains(wgpu::Features::TIMESTAMP_QUERY),
        }
    }

    /// The wgpu features to request for these capabilities.
    pub fn features(&self) -> wgpu::Features {
        let mut f = wgpu::Features::empty();
        f.set(wgpu::Features::SHADER_F64, self.shader_f64);
        f.set(wgpu::Features::TIMESTAMP_QUERY, self.timestamps);
        f
    }

    /// Whether kernels of `precision` can run.
    pub fn supports(&self, precision: Precision) -> bool {
        match precision {
            Precision::F32 => true,
            Precision::F64 => self.shader_f64,
        }
    }

    /// `Ok` when kernels of `precision` can run on adapter `name`, else the
    /// error that says why not.
    pub fn require(&self, precision: Precision, name: &str) -> Result<(), GpuError> {
        if self.supports(precision) {
            Ok(())
        } else {
            Err(GpuError::NoShaderF64 {
                adapter: name.to_string(),
            })
        }
    }
}

/// What the caller needs of an adapter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct AdapterRequest {
    /// Leave software adapters (lavapipe, llvmpipe, SwiftShader) out: they
    /// are slower than the CPU backend.
    pub hardware_only: bool,
    /// The kernels that must run (f64 needs `SHADER_F64`).
    pub precision: Precision,
}

/// One adapter as [`choose`] sees it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Candidate {
    /// Its name.
    pub name: String,
    /// Its device type.
    pub device_type: wgpu::DeviceType,
    /// What it offers.
    pub caps: Capabilities,
}

impl Candidate {
    fn of(a: &wgpu::Adapter) -> Self {
        let info = a.get_info();
        Self {
            name: info.name,
            device_type: info.device_type,
            caps: Capabilities::from_features(a.features()),
        }
    }

    fn label(&self) -> String {
        format!("{} ({})", self.name, device_type_name(self.device_type))
    }
}

/// Human name of a device type.
pub fn device_type_name(t: wgpu::DeviceType) -> &'static str {
    match t {
        wgpu::DeviceType::DiscreteGpu => "discrete GPU",
        wgpu::DeviceType::IntegratedGpu => "integrated GPU",
        wgpu::DeviceType::VirtualGpu => "virtual GPU",
        wgpu::DeviceType::Cpu => "CPU (software)",
        wgpu::DeviceType::Other => "other",
    }
}

/// Whether a device of this type keeps its buffers in host memory
/// (software and integrated adapters).
pub fn shares_host_memory(t: wgpu::DeviceType) -> bool {
    matches!(t, wgpu::DeviceType::Cpu | wgpu::DeviceType::IntegratedGpu)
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

/// Index of the adapter to take among `cands`: those whose name contains
/// `wanted_name` (case-insensitive) when it is given, without software
/// adapters when the request says so, the best device type first (discrete,
/// integrated, virtual, CPU, other), and among those the first that
/// supports the request's precision. `backends` (the `WGPU_BACKEND` value)
/// only goes into the error.
pub fn choose(
    cands: &[Candidate],
    wanted_name: Option<&str>,
    req: AdapterRequest,
    backends: Option<&str>,
) -> Result<usize, GpuError> {
    let wanted = wanted_name.map(str::to_lowercase);
    let mut idx: Vec<usize> = (0..cands.len())
        .filter(|&i| {
            wanted
                .as_ref()
                .is_none_or(|w| cands[i].name.to_lowercase().contains(w))
        })
        .filter(|&i| !(req.hardware_only && cands[i].device_type == wgpu::DeviceType::Cpu))
        .collect();
    idx.sort_by_key(|&i| rank(cands[i].device_type));
    let Some(&best) = idx.first() else {
        return Err(GpuError::NoAdapter {
            backends: backends.map(String::from),
            wanted_name: wanted_name.map(String::from),
            hardware_only: req.hardware_only,
            found: cands.iter().map(Candidate::label).collect(),
        });
    };
    idx.into_iter()
        .find(|&i| cands[i].caps.supports(req.precision))
        .ok_or_else(|| {
            cands[best]
                .caps
                .require(req.precision, &cands[best].name)
                .unwrap_err()
        })
}

/// The backends named by a `WGPU_BACKEND` value: a comma-separated list of
/// wgpu's names (case-insensitive, spaces ignored). Unknown names are an
/// error rather than ignored.
pub fn parse_backends(value: &str) -> Result<wgpu::Backends, GpuError> {
    let mut b = wgpu::Backends::empty();
    for name in value.split(',').filter(|n| !n.trim().is_empty()) {
        b |= match name.trim().to_lowercase().as_str() {
            "vulkan" | "vk" => wgpu::Backends::VULKAN,
            "dx12" | "d3d12" => wgpu::Backends::DX12,
            "metal" | "mtl" => wgpu::Backends::METAL,
            "opengl" | "gles" | "gl" => wgpu::Backends::GL,
            "webgpu" => wgpu::Backends::BROWSER_WEBGPU,
            "noop" => wgpu::Backends::NOOP,
            _ => {
                return Err(GpuError::UnknownBackend {
                    value: value.to_string(),
                    unknown: name.trim().to_string(),
                })
            }
        };
    }
    if b.is_empty() {
        return Err(GpuError::UnknownBackend {
            value: value.to_string(),
            unknown: value.trim().to_string(),
        });
    }
    Ok(b)
}

/// A variable of the environment, `None` when unset or blank.
fn env_var(name: &str) -> Option<String> {
    std::env::var(name).ok().filter(|v| !v.trim().is_empty())
}

/// Picks the adapter for `req` on the backends of `WGPU_BACKEND` (all when
/// unset or blank), by [`choose`].
pub fn pick(req: AdapterRequest) -> Result<wgpu::Adapter, GpuError> {
    let backends_var = env_var("WGPU_BACKEND");
    let backends = match &backends_var {
        Some(v) => parse_backends(v)?,
        None => wgpu::Backends::all(),
    };
    ensure_runtime_dir();
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
    desc.backends = backends;
    let instance = wgpu::Instance::new(desc);
    let mut adapters = pollster::block_on(instance.enumerate_adapters(backends));
    let cands: Vec<Candidate> = adapters.iter().map(Candidate::of).collect();
    let wanted = env_var("WGPU_ADAPTER_NAME");
    let i = choose(&cands, wanted.as_deref(), req, backends_var.as_deref())?;
    Ok(adapters.swap_remove(i))
}

/// Whether `value` is a usable `XDG_RUNTIME_DIR`: an absolute path to a
/// directory (libwayland, which the Vulkan loader and Mesa probe, prints
/// "error: XDG_RUNTIME_DIR is invalid or not set in the environment." for
/// anything else).
pub fn runtime_dir_is_valid(value: Option<&std::ffi::OsStr>) -> bool {
    value
        .map(std::path::Path::new)
        .is_some_and(|p| p.is_absolute() && p.is_dir())
}

/// Points `XDG_RUNTIME_DIR` of this process at a private directory (mode
/// 700 under the temporary directory, reused by later runs of the same
/// user) when it is unset or not a directory, once, before the first wgpu
/// instance exists. A valid value is left alone.
pub fn ensure_runtime_dir() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        if runtime_dir_is_valid(std::env::var_os("XDG_RUNTIME_DIR").as_deref()) {
            return;
        }
        if let Some(dir) = private_runtime_dir() {
            // Before any wgpu instance: the only other readers of the
            // environment in this process are behind the same `Once`.
            std::env::set_var("XDG_RUNTIME_DIR", dir);
        }
    });
}

#[cfg(unix)]
fn private_runtime_dir() -> Option<std::path::PathBuf> {
    use std::os::unix::fs::{DirBuilderExt, MetadataExt, PermissionsExt};
    let fresh = || {
        tempfile::Builder::new()
            .prefix("tiresweep-runtime-")
            .tempdir()
            .ok()
            .map(|d| d.keep())
    };
    // Our uid: the owner of a file we create (an unnamed temporary one).
    let uid = tempfile::tempfile().ok()?.metadata().ok()?.uid();
    let dir = std::env::temp_dir().join(format!("tiresweep-runtime-{uid}"));
    match std::fs::DirBuilder::new().mode(0o700).create(&dir) {
        Ok(()) => return Some(dir),
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
        Err(_) => return fresh(),
    }
    // Reuse it only if it is a real directory of ours that nobody else can
    // enter; otherwise take a fresh one.
    let m = std::fs::symlink_metadata(&dir).ok()?;
    if m.is_dir() && m.uid() == uid && m.permissions().mode() & 0o077 == 0 {
        Some(dir)
    } else {
        fresh()
    }
}

#[cfg(not(unix))]
fn private_runtime_dir() -> Option<std::path::PathBuf> {
    None
}
