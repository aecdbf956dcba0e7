//! Host-side structs shared with the WGSL shaders, and the shader sources.
//!
//! Keep [`Params`] in sync with the `Params` struct of every file in
//! `shaders/`; a test compares its size and member offsets with naga's
//! layout of each shader.

use bytemuck::{Pod, Zeroable};

/// Uniform parameters of every kernel (one struct for all, so that one
/// uniform buffer serves a whole dispatch pair). Keep in sync with
/// `shaders/*.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, PartialEq, Pod, Zeroable)]
pub struct Params {
    /// Modes in this mode batch.
    pub n_modes: u32,
    /// Bins in this bin batch.
    pub n_bins: u32,
    /// Modes one workgroup row sums (the chunk length).
    pub modes_per_chunk: u32,
    /// Chunks in this mode batch (`ceil(n_modes / modes_per_chunk)`).
    pub n_chunks: u32,
    /// Always 1.0: keeps compensated-summation terms opaque to the shader
    /// compiler.
    pub guard: f32,
    /// Reduce: add onto the accumulator (1) or start it afresh (0).
    pub accumulate: u32,
    /// `group_sum.wgsl`: index of the first group of this dispatch.
    pub group_base: u32,
    /// Padding to 32 bytes.
    pub pad1: u32,
}

const _: () = assert!(std::mem::size_of::<Params>() == 32);

/// Invocations per workgroup of every kernel (`@workgroup_size(256)`).
pub const WORKGROUP: u32 = 256;

/// Bins one invocation of `modal_sum.wgsl` evaluates (`BPI` there): bins
/// `1024 w + 256 k + l` for workgroup w, k = 0..3, local index l.
pub const BINS_PER_INVOCATION: u32 = 4;

/// Every shader of the engine: `(name, WGSL source)`. The name is the file
/// stem in `shaders/` and the module name of its CPU twin.
pub const SHADERS: [(&str, &str); 6] = [
    ("modal_sum", include_str!("../../../shaders/modal_sum.wgsl")),
    ("reduce", include_str!("../../../shaders/reduce.wgsl")),
    (
        "modal_sum_f64",
        include_str!("../../../shaders/modal_sum_f64.wgsl"),
    ),
    (
        "reduce_f64",
        include_str!("../../../shaders/reduce_f64.wgsl"),
    ),
    ("naive_sum", include_str!("../../../shaders/naive_sum.wgsl")),
    ("group_sum", include_str!("../../../shaders/group_sum.wgsl")),
];

/// The WGSL source of shader `name`.
pub fn shader(name: &str) -> &'static str {
    SHADERS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, s)| *s)
        .expect("known shader")
}
