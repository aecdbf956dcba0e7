// shared/params.wgsl: the uniform parameters of every kernel, prepended to
// each shader by src/sweep/gpu/layout.rs. Keep `Params` in sync with
// `Params` there; a test compares naga's member offsets with offset_of!.

struct Params {
    // Modes in this mode batch.
    n_modes: u32,
    // Bins in this bin batch.
    n_bins: u32,
    // Modes one invocation sums for its bins (modal_sum*).
    modes_per_chunk: u32,
    // Chunks (modal_sum*, reduce*) or groups (group_sum) of this dispatch.
    n_chunks: u32,
    // Always 1.0; read from memory so that the compiler cannot prove the
    // compensation terms are zero and fold them away.
    guard: f32,
    // reduce*: add onto the accumulator (1) or start afresh (0).
    accumulate: u32,
    // group_sum: index, in the bound offsets window, of this dispatch's
    // first entry.
    group_base: u32,
    pad1: u32,
}

@group(0) @binding(0) var<uniform> params: Params;
