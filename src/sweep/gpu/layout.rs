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
    /// Modes one invocation sums for its bins (the chunk length).
    pub modes_per_chunk: u32,
    /// Chunks in this mode batch (`ceil(n_modes / modes_per_chunk)`), or
    /// groups of this dispatch (`group_sum.wgsl`).
    pub n_chunks: u32,
    /// Always 1.0: keeps compensated-summation terms opaque to the shader
    /// compiler.
    pub guard: f32,
    /// Reduce: add onto the accumulator (1) or start it afresh (0).
    pub accumulate: u32,
    /// `group_sum.wgsl`: index, in the bound offsets window, of this
    /// dispatch's first entry.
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

/// Shared WGSL prepended to shaders: `shaders/shared/*.wgsl`.
pub const SHARED: [(&str, &str); 3] = [
    (
        "params",
        include_str!("../../../shaders/shared/params.wgsl"),
    ),
    (
        "term_f32",
        include_str!("../../../shaders/shared/term_f32.wgsl"),
    ),
    (
        "modes_f32",
        include_str!("../../../shaders/shared/modes_f32.wgsl"),
    ),
];

/// Every shader of the engine: `(name, own WGSL, shared parts prepended)`.
/// The name is the file stem in `shaders/` and the module name of its CPU
/// twin.
pub const SHADERS: [(&str, &str, &[&str]); 7] = [
    (
        "modal_sum",
        include_str!("../../../shaders/modal_sum.wgsl"),
        &["params", "term_f32", "modes_f32"],
    ),
    (
        "reduce",
        include_str!("../../../shaders/reduce.wgsl"),
        &["params", "term_f32"],
    ),
    (
        "modal_sum_f64",
        include_str!("../../../shaders/modal_sum_f64.wgsl"),
        &["params"],
    ),
    (
        "reduce_f64",
        include_str!("../../../shaders/reduce_f64.wgsl"),
        &["params"],
    ),
    (
        "naive_sum",
        include_str!("../../../shaders/naive_sum.wgsl"),
        &["params", "term_f32", "modes_f32"],
    ),
    (
        "group_sum",
        include_str!("../../../shaders/group_sum.wgsl"),
        &["params", "term_f32", "modes_f32"],
    ),
    (
        "transient_sum",
        include_str!("../../../shaders/transient_sum.wgsl"),
        &["params", "term_f32"],
    ),
];

/// The complete WGSL of shader `name`: its shared parts, then its own text.
pub fn shader(name: &str) -> String {
    let (_, own, parts) = SHADERS
        .iter()
        .find(|(n, _, _)| *n == name)
        .expect("known shader");
    let mut src = String::new();
    for part in *parts {
        let (_, text) = SHARED
            .iter()
            .find(|(n, _)| n == part)
            .expect("known shared part");
        src.push_str(text);
        src.push('\n');
    }
    src.push_str(own);
    src
}
