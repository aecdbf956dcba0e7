// reduce_f64.wgsl: adds the f64 partial sums of every chunk into one
// accumulator per bin (the f64 counterpart of reduce.wgsl).
//
// CPU twin: src/sweep/gpu/twin/reduce_f64.rs (same bindings, same result).
// Prepended by src/sweep/gpu/layout.rs: shared/params.wgsl.
//
//   acc[b] = (accumulate ? acc[b] : 0) + Σ_k partials[k * n_bins + b]

@group(0) @binding(1) var<storage, read> partials: array<vec2<f64>>;
@group(0) @binding(2) var<storage, read_write> acc: array<vec2<f64>>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let bin = gid.x;
    if (bin >= params.n_bins) {
        return;
    }
    var s = vec2<f64>(f64(0.0), f64(0.0));
    if (params.accumulate != 0u) {
        s = acc[bin];
    }
    for (var k = 0u; k < params.n_chunks; k++) {
        s += partials[k * params.n_bins + bin];
    }
    acc[bin] = s;
}
