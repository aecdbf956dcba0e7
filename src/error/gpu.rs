//! What can go wrong on the GPU path, as values (here, with the other
//! errors, so that nothing below the GPU backend imports from it): the library wraps a
//! [`GpuError`] in [`crate::error::Error::Gpu`]. Messages name the
//! library's parameters (`precision`) and environment variables, never
//! command-line flags: the command line adds its own context.

use thiserror::Error;

/// A failure of the GPU backend.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum GpuError {
    /// `WGPU_BACKEND` holds a name wgpu does not know.
    #[error("WGPU_BACKEND={value:?} is not recognised: {unknown:?} is not a backend (give a comma-separated list of vulkan, metal, dx12, gl, webgpu, noop, or unset it)")]
    UnknownBackend {
        /// The whole value of the variable.
        value: String,
        /// The first entry that is not a backend name.
        unknown: String,
    },
    /// No adapter satisfies the request.
    #[error("{}", no_adapter(.backends, .wanted_name, *.hardware_only, .found))]
    NoAdapter {
        /// `WGPU_BACKEND`, when it limited the search.
        backends: Option<String>,
        /// `WGPU_ADAPTER_NAME`, when it limited the search.
        wanted_name: Option<String>,
        /// Whether software adapters were excluded.
        hardware_only: bool,
        /// The adapters that were found, `name (device type)`.
        found: Vec<String>,
    },
    /// Precision f64 on an adapter without `SHADER_F64`.
    #[error("precision f64 needs the adapter feature SHADER_F64, which adapter {adapter} does not offer; use precision f32")]
    NoShaderF64 {
        /// The adapter's name.
        adapter: String,
    },
    /// The adapter refused to open a device.
    #[error("cannot open a device on adapter {adapter}: {reason}")]
    RequestDevice {
        /// The adapter's name.
        adapter: String,
        /// wgpu's message.
        reason: String,
    },
    /// A shader failed to compile into a pipeline.
    #[error("pipeline creation failed on adapter {adapter}: {reason}")]
    Pipeline {
        /// The adapter's name.
        adapter: String,
        /// wgpu's message.
        reason: String,
    },
    /// A buffer larger than one storage binding of the device.
    #[error("{what} needs {bytes} bytes in one storage binding, more than the {limit_bytes} bytes the device allows")]
    BindingTooLarge {
        /// The buffer.
        what: String,
        /// Its size, bytes.
        bytes: u64,
        /// The device's (or the caller's) binding limit, bytes.
        limit_bytes: u64,
    },
    /// wgpu could not stage an upload.
    #[error("cannot stage an upload of {bytes} bytes to the GPU (out of memory?)")]
    Upload {
        /// Its size, bytes.
        bytes: u64,
    },
    /// Mapping or polling a result buffer failed.
    #[error("reading results back from the GPU failed: {reason}")]
    Readback {
        /// wgpu's message.
        reason: String,
    },
    /// A mode whose scaled pole or residue overflows f32.
    #[error("mode {mode} does not fit in f32 after scaling (pole {pole}, residue {residue}); use precision f64 or the CPU backend")]
    NotRepresentable {
        /// Index of the mode in its set.
        mode: usize,
        /// Its pole, rad²/s².
        pole: String,
        /// Its residue, 1/kg.
        residue: String,
    },
    /// An operation the GPU runs in f32 only, asked for in f64.
    #[error("{operation} run in f32 on the GPU; precision f64 is not offered there (use precision f32, or the CPU backend for f64)")]
    F32Only {
        /// The operation.
        operation: &'static str,
    },
}

/// The library error of a GPU failure (its message once, not as a source:
/// `Error::Gpu` prints it).
impl From<GpuError> for crate::error::Error {
    fn from(e: GpuError) -> Self {
        crate::error::Error::Gpu(e)
    }
}

impl GpuError {
    /// Whether `auto` may run on the CPU instead: every failure to find or
    /// open an adapter, but not a misspelt `WGPU_BACKEND`, which is a
    /// mistake to report rather than a reason to fall back quietly.
    pub fn auto_falls_back(&self) -> bool {
        !matches!(self, GpuError::UnknownBackend { .. })
    }
}

fn no_adapter(
    backends: &Option<String>,
    wanted_name: &Option<String>,
    hardware_only: bool,
    found: &[String],
) -> String {
    let mut m = if let Some(w) = wanted_name {
        format!("no GPU adapter matches WGPU_ADAPTER_NAME={w:?}")
    } else if hardware_only {
        "no hardware GPU adapter found (software ones are left out)".to_string()
    } else {
        "no GPU adapter found".to_string()
    };
    if let Some(b) = backends {
        m += &format!(" on WGPU_BACKEND={b:?}");
    }
    if !found.is_empty() {
        m += &format!(" (available: {})", found.join(", "));
    }
    if found.is_empty() {
        m += "; install a Vulkan driver, or Mesa's lavapipe for a software one (see README)";
    }
    m
}
