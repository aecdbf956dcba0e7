// reduce.wgsl: adds the f32 partial sums of every chunk into one
// compensated accumulator per bin.
//
// CPU twin: src/sweep/gpu/twin/reduce.rs (same bindings, same result).
// Prepended by src/sweep/gpu/layout.rs: shared/params.wgsl, shared/term_f32.wgsl.
//
//   acc[b] = (s, c) with s + c = (accumulate ? acc[b] : 0) + Σ_k partials[k * n_bins + b]
//
// Neumaier's summation, carried across dispatches in the accumulator, so
// that mode batches (buffers of at most the binding limit) add up without
// loss. Dispatch: x = bins / 256. The loop runs n_chunks times, which the
// host keeps at most 65,535.

@group(0) @binding(1) var<storage, read> partials: array<vec2<f32>>;
// (s.re, s.im, c.re, c.im) per bin.
@group(0) @binding(2) var<storage, read_write> acc: array<vec4<f32>>;

@compute @workgroup_size(256)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let bin = gid.x;
    if (bin >= params.n_bins) {
        return;
    }
    let g = params.guard;
    var s = vec2<f32>(0.0, 0.0);
    var c = vec2<f32>(0.0, 0.0);
    if (params.accumulate != 0u) {
        let a = acc[bin];
        s = a.xy;
        c = a.zw;
    }
    for (var k = 0u; k < params.n_chunks; k++) {
        neumaier(&s, &c, partials[k * params.n_bins + bin], g);
    }
    acc[bin] = vec4<f32>(s, c);
}
