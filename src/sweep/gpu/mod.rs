//! The GPU backend (wgpu, WGSL compute shaders).
//!
//! **Invariant:** this is the only part of the crate that knows f32 or the
//! GPU, and [`pack`] is the only module that narrows f64 to f32.
//!
//! Work is split two ways (see [`plan`]): each invocation sums one chunk of
//! modes (4096 by default) for one bin, with compensated summation
//! (`modal_sum.wgsl`); a second kernel adds the chunks' partial sums into a
//! compensated accumulator per bin (`reduce.wgsl`). Mode buffers beyond the
//! binding limit and bins beyond the workgroup limit become further batches,
//! accumulated without loss. The host multiplies by `iω` and undoes the
//! scaling in f64.

pub mod context;
pub mod layout;
pub mod pack;
pub mod plan;
pub mod twin;

pub use context::{GpuContext, Options, Precision, Timing};

use super::Backend;
use crate::error::Result;
use crate::modal::ModalSet;
use num_complex::Complex64;

/// A [`Backend`] on a GPU adapter.
pub struct GpuBackend {
    /// The context (device, pipelines, buffers), kept across calls.
    pub ctx: GpuContext,
    /// Options of every evaluation.
    pub opts: Options,
    /// Timing of the last evaluation.
    pub last: Timing,
}

impl GpuBackend {
    /// Opens the adapter chosen by the environment (`WGPU_BACKEND`,
    /// `WGPU_ADAPTER_NAME`).
    pub fn new(opts: Options) -> Result<Self> {
        let ctx = GpuContext::new()?;
        if opts.precision == Precision::F64 && !ctx.has_f64() {
            return Err(crate::error::Error::Gpu(format!(
                "--precision f64 needs SHADER_F64, which adapter {} does not offer",
                ctx.info().name
            )));
        }
        Ok(Self {
            ctx,
            opts,
            last: Timing::default(),
        })
    }
}

impl Backend for GpuBackend {
    fn describe(&self) -> String {
        format!(
            "gpu-{} on {}",
            match self.opts.precision {
                Precision::F32 => "f32",
                Precision::F64 => "f64",
            },
            self.ctx.describe()
        )
    }

    fn evaluate(
        &mut self,
        set: &ModalSet,
        omegas_rad_s: &[f64],
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Vec<Complex64>> {
        let (y, t) = self.ctx.evaluate(set, omegas_rad_s, self.opts, progress)?;
        self.last = t;
        Ok(y)
    }

    fn group_sums(
        &mut self,
        set: &ModalSet,
        offsets: &[usize],
        omegas_rad_s: &[f64],
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Vec<Complex64>> {
        if self.opts.precision == Precision::F64 {
            return Err(crate::error::Error::Gpu(
                "maps and truncation studies run in f32 on the GPU; use --precision f32, or --backend cpu for f64".into(),
            ));
        }
        self.ctx.group_sums(set, offsets, omegas_rad_s, progress)
    }
}

/// Whether tests that need an adapter must fail without one
/// (`TIRESWEEP_REQUIRE_GPU=1`, set by CI).
pub fn gpu_required() -> bool {
    std::env::var("TIRESWEEP_REQUIRE_GPU").is_ok_and(|v| v == "1")
}
