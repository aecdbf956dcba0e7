//! `--backend auto|cpu|gpu`: which backend evaluates the modal sums.

use crate::sweep::cpu::CpuBackend;
use crate::sweep::gpu::{GpuBackend, GpuContext, Options, Precision};
use crate::sweep::Backend;
use anyhow::{anyhow, Result};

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

/// Backend choice and GPU precision.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BackendPlan {
    /// Which backend.
    pub choice: BackendChoice,
    /// GPU arithmetic.
    pub precision: Precision,
}

impl BackendPlan {
    /// Opens the backend; reports the choice on stderr unless quiet.
    pub fn open(&self, quiet: bool) -> Result<Box<dyn Backend>> {
        let opts = Options {
            precision: self.precision,
            ..Options::default()
        };
        let backend: Box<dyn Backend> = match self.choice {
            BackendChoice::Cpu => Box::new(CpuBackend),
            BackendChoice::Gpu => Box::new(self.open_gpu()?),
            BackendChoice::Auto => match GpuContext::new() {
                Ok(ctx)
                    if !ctx.is_software()
                        && (self.precision == Precision::F32 || ctx.has_f64()) =>
                {
                    Box::new(GpuBackend {
                        ctx,
                        opts,
                        last: Default::default(),
                    })
                }
                Ok(ctx) => {
                    if !quiet {
                        eprintln!(
                            "auto: adapter {} is a software or f64-less one; using the CPU",
                            ctx.describe()
                        );
                    }
                    Box::new(CpuBackend)
                }
                Err(e) => {
                    if !quiet {
                        eprintln!("auto: {e}; using the CPU");
                    }
                    Box::new(CpuBackend)
                }
            },
        };
        if !quiet {
            eprintln!("backend: {}", backend.describe());
        }
        Ok(backend)
    }

    /// Opens a GPU backend, whatever `choice` says.
    pub fn open_gpu(&self) -> Result<GpuBackend> {
        GpuBackend::new(Options {
            precision: self.precision,
            ..Options::default()
        })
        .map_err(|e| anyhow!("--backend gpu: {e}"))
    }
}
