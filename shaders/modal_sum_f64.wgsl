// modal_sum_f64.wgsl: f64 partial modal sums, the same work as
// modal_sum.wgsl in double precision. Uses only + − × ÷ and comparisons in
// f64 (no f64 transcendental functions, which some drivers get wrong).
//
// CPU twin: src/sweep/gpu/twin/modal_sum_f64.rs (same bindings, same result).
// Keep `Params` in sync with src/sweep/gpu/layout.rs.
//
//   partials[k * n_bins + b] = Σ_{r in chunk k} R_r / (Λ_r − ω_b²)
//
// Dispatch: x = bins / 256, y = chunks.

struct Params {
    n_modes: u32,
    n_bins: u32,
    modes_per_chunk: u32,
    n_chunks: u32,
    guard: f32,
    accumulate: u32,
    pad0: u32,
    pad1: u32,
}

@group(0) @binding(0) var<uniform> params: Params;
// (Re Λ, Im Λ, Re R, Im R) per mode, scaled as the f32 path.
@group(0) @binding(1) var<storage, read> modes: array<vec4<f64>>;
// ω² per bin, scaled.
@group(0) @binding(2) var<storage, read> omega2: array<f64>;
@group(0) @binding(3) var<storage, read_write> partials: array<vec2<f64>>;

const WG: u32 = 256u;

var<workgroup> tile: array<vec4<f64>, WG>;

@compute @workgroup_size(256)
fn main(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
) {
    let bin = wid.x * WG + lid.x;
    let chunk = wid.y;
    let start = chunk * params.modes_per_chunk;
    let end = min(start + params.modes_per_chunk, params.n_modes);
    var w2 = f64(0.0);
    if (bin < params.n_bins) {
        w2 = omega2[bin];
    }
    var s = vec2<f64>(f64(0.0), f64(0.0));
    for (var base = start; base < end; base += WG) {
        let r = base + lid.x;
        if (r < end) {
            tile[lid.x] = modes[r];
        }
        workgroupBarrier();
        let count = min(WG, end - base);
        for (var j = 0u; j < count; j++) {
            let m = tile[j];
            let dr = m.x - w2;
            let di = m.y;
            let inv = f64(1.0) / (dr * dr + di * di);
            s += vec2<f64>((m.z * dr + m.w * di) * inv, (m.w * dr - m.z * di) * inv);
        }
        workgroupBarrier();
    }
    if (bin < params.n_bins) {
        partials[chunk * params.n_bins + bin] = s;
    }
}
