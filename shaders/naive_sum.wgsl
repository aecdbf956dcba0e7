// naive_sum.wgsl: the baseline, one invocation per bin looping over every
// mode, plain f32 summation. Used by the benchmark as the reference
// throughput and by a test that shows why the engine splits the mode range
// (a driver may stop long loops silently). Not used for results.
//
// CPU twin: src/sweep/gpu/twin/naive_sum.rs (same bindings, same result).
// Prepended by src/sweep/gpu/layout.rs: shared/params.wgsl, shared/term_f32.wgsl,
// shared/modes_f32.wgsl (bindings 1 to 3).
//
//   out[b] = Σ_r R̂_r / (Λ̂_r − ŵ_b²)

@group(0) @binding(4) var<storage, read_write> out: array<vec2<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let bin = gid.x;
    if (bin >= params.n_bins) {
        return;
    }
    let w2 = omega2[bin];
    var s = vec2<f32>(0.0, 0.0);
    for (var r = 0u; r < params.n_modes; r++) {
        s += term(modes[r], modes_lo[r], w2);
    }
    out[bin] = s;
}
