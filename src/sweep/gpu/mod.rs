//! The GPU backend (wgpu, WGSL compute shaders).
//!
//! **Invariant:** this is the only part of the crate that knows f32 or the
//! GPU, and [`pack`] (the frequency kernels) and [`transient`] (the time
//! kernel's phases and decays) are the only modules that narrow f64 to f32.
//!
//! Work is split two ways (see [`plan`]): each invocation sums one chunk of
//! modes ([`DEFAULT_MODES_PER_CHUNK`], 2048, by default) for four bins,
//! with compensated summation (`modal_sum.wgsl`); a second kernel adds the
//! chunks' partial sums into a compensated accumulator per bin
//! (`reduce.wgsl`). Mode buffers beyond the binding limit and bins beyond
//! the workgroup limit become further batches, accumulated without loss.
//! The host multiplies by `iω` and undoes the scaling in f64.
//!
//! The pieces: [`adapter`] chooses the adapter, [`device`] holds the device
//! and its buffers, [`family`] describes the f32 and f64 engines as values,
//! [`context`] drives the dispatches; what went wrong is
//! [`crate::error::GpuError`], re-exported here.

pub mod adapter;
pub mod context;
pub mod device;
pub mod family;
pub mod layout;
pub mod pack;
pub mod plan;
pub mod transient;
pub mod twin;

pub use crate::error::GpuError;
pub use adapter::{AdapterRequest, Capabilities};
pub use context::{GpuContext, Options, Timing, DEFAULT_MODES_PER_CHUNK};
pub use family::Precision;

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
    /// Opens any adapter the environment allows (`WGPU_BACKEND`,
    /// `WGPU_ADAPTER_NAME`) that runs `opts.precision`.
    pub fn new(opts: Options) -> Result<Self> {
        Self::open(
            AdapterRequest {
                hardware_only: false,
                precision: opts.precision,
            },
            opts,
        )
    }

    /// Opens the adapter that meets `req`; `opts.precision` must run on it.
    pub fn open(req: AdapterRequest, opts: Options) -> Result<Self> {
        let ctx = GpuContext::open(req)?;
        ctx.require(opts.precision)?;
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
            self.opts.precision.name(),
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
        self.ctx
            .group_sums_with(set, offsets, omegas_rad_s, self.opts, progress)
    }
}

/// Whether tests that need an adapter must fail without one
/// (`TIRESWEEP_REQUIRE_GPU=1`, set by CI).
pub fn gpu_required() -> bool {
    std::env::var("TIRESWEEP_REQUIRE_GPU").is_ok_and(|v| v == "1")
}
