//! `--backend auto|cpu|gpu` and `--precision f32|f64`: which backend
//! evaluates the modal sums, in which arithmetic. The adapter choice itself
//! is the library's (`sweep::gpu::adapter`); this layer maps flags onto
//! it and adds the flags to its errors.

use crate::error::Error;
use crate::sweep::cpu::CpuBackend;
use crate::sweep::gpu::{AdapterRequest, GpuBackend, GpuError, Options, Precision};
use crate::sweep::Backend;
use anyhow::Result;

/// The user's backend choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum BackendChoice {
    /// A hardware GPU adapter when one exists (discrete, integrated or
    /// virtual), otherwise the CPU. A software adapter such as lavapipe is
    /// slower than the CPU backend, so auto does not pick it.
    Auto,
    /// The f64 CPU reference.
    Cpu,
    /// A GPU adapter of any kind; an error when there is none.
    Gpu,
}

/// `--precision`: the GPU arithmetic, as the command line spells it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum PrecisionArg {
    /// f32 with compensated summation and split poles.
    #[default]
    F32,
    /// f64 (needs the adapter's SHADER_F64), + − × ÷ only.
    F64,
}

impl From<PrecisionArg> for Precision {
    fn from(p: PrecisionArg) -> Self {
        match p {
            PrecisionArg::F32 => Precision::F32,
            PrecisionArg::F64 => Precision::F64,
        }
    }
}

/// Backend choice and GPU precision.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BackendPlan {
    /// Which backend.
    pub choice: BackendChoice,
    /// GPU arithmetic.
    pub precision: Precision,
}

/// A library error with the flag that led to it: `--precision f64` for a
/// missing SHADER_F64, `flag` (when given) for any other GPU error.
fn with_flag(e: Error, flag: Option<&str>) -> anyhow::Error {
    let context = match &e {
        Error::Gpu(GpuError::NoShaderF64 { .. }) => Some("--precision f64"),
        Error::Gpu(_) => flag,
        _ => None,
    };
    match context {
        Some(c) => anyhow::Error::new(e).context(c.to_string()),
        None => anyhow::Error::new(e),
    }
}

impl BackendPlan {
    /// Options of every GPU call: this precision, and the machine's memory
    /// budget (read now) for host-side buffers.
    pub fn options(&self) -> Options {
        Options {
            precision: self.precision,
            host_budget_bytes: Some(super::memory_limit_bytes()),
            ..Options::default()
        }
    }

    /// Opens the backend; reports the choice on stderr unless quiet.
    pub fn open(&self, quiet: bool) -> Result<Box<dyn Backend>> {
        let backend: Box<dyn Backend> = match self.choice {
            BackendChoice::Cpu => Box::new(CpuBackend),
            BackendChoice::Gpu => Box::new(
                GpuBackend::new(self.options()).map_err(|e| with_flag(e, Some("--backend gpu")))?,
            ),
            BackendChoice::Auto => {
                let req = AdapterRequest {
                    hardware_only: true,
                    precision: self.precision,
                };
                match GpuBackend::open(req, self.options()) {
                    Ok(gpu) => Box::new(gpu),
                    Err(Error::Gpu(e)) if !e.auto_falls_back() => return Err(Error::Gpu(e).into()),
                    Err(e) => {
                        if !quiet {
                            eprintln!("auto: {e}; using the CPU");
                        }
                        Box::new(CpuBackend)
                    }
                }
            }
        };
        if !quiet {
            eprintln!("backend: {}", backend.describe());
        }
        Ok(backend)
    }

    /// Opens a GPU backend, whatever `choice` says (`verify`).
    pub fn open_gpu(&self) -> Result<GpuBackend> {
        GpuBackend::new(self.options()).map_err(|e| with_flag(e, None))
    }
}
