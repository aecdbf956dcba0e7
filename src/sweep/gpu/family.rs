//! Kernel families: everything that differs between the f32 and the f64
//! engine, as one value per precision: the summation and reduction shaders,
//! the dispatch geometry and the packed [`Format`]. The dispatch driver
//! ([`super::context`]) and the twins ([`super::twin`]) take a family and
//! never ask which precision it is.

use super::layout::{BINS_PER_INVOCATION, WORKGROUP};
use super::pack::{self, Format};

/// Arithmetic of the GPU kernels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Precision {
    /// f32 with compensated summation and split poles.
    #[default]
    F32,
    /// f64 (needs the adapter's SHADER_F64), + − × ÷ only.
    F64,
}

impl Precision {
    /// `"f32"` or `"f64"`.
    pub fn name(self) -> &'static str {
        match self {
            Precision::F32 => "f32",
            Precision::F64 => "f64",
        }
    }

    /// The kernel family of this precision.
    pub fn family(self) -> &'static Family {
        match self {
            Precision::F32 => &F32,
            Precision::F64 => &F64,
        }
    }
}

/// The summation engine of one precision.
#[derive(Debug, Clone, Copy)]
pub struct Family {
    /// Its precision.
    pub precision: Precision,
    /// Shader of the partial sums per chunk (`shaders/<name>.wgsl`).
    pub sum_shader: &'static str,
    /// Shader adding the partial sums into the accumulators.
    pub reduce_shader: &'static str,
    /// Invocations per workgroup of both shaders.
    pub workgroup: u32,
    /// Bins one summation invocation evaluates.
    pub bins_per_invocation: u32,
    /// Packing and unpacking.
    pub format: &'static Format,
}

/// The f32 engine (`modal_sum`, `reduce`).
pub const F32: Family = Family {
    precision: Precision::F32,
    sum_shader: "modal_sum",
    reduce_shader: "reduce",
    workgroup: WORKGROUP,
    bins_per_invocation: BINS_PER_INVOCATION,
    format: &pack::F32,
};

/// The f64 engine (`modal_sum_f64`, `reduce_f64`).
pub const F64: Family = Family {
    precision: Precision::F64,
    sum_shader: "modal_sum_f64",
    reduce_shader: "reduce_f64",
    workgroup: WORKGROUP,
    bins_per_invocation: BINS_PER_INVOCATION,
    format: &pack::F64,
};

impl Family {
    /// Workgroups along x of the summation kernel over `n_bins`.
    pub fn sum_groups(&self, n_bins: usize) -> u32 {
        (n_bins as u64).div_ceil(self.workgroup as u64 * self.bins_per_invocation as u64) as u32
    }

    /// Workgroups along x of the reduction over `n_bins` (one bin per
    /// invocation).
    pub fn reduce_groups(&self, n_bins: usize) -> u32 {
        (n_bins as u64).div_ceil(self.workgroup as u64) as u32
    }

    /// Invocations the summation kernel launches over `n_bins` and
    /// `n_chunks` chunks.
    pub fn invocations(&self, n_bins: usize, n_chunks: u32) -> u64 {
        self.sum_groups(n_bins) as u64 * self.workgroup as u64 * n_chunks as u64
    }
}
