// modal_sum.wgsl: f32 partial modal sums, one chunk of modes per workgroup
// row, one frequency bin per invocation.
//
// CPU twin: src/sweep/gpu/twin/modal_sum.rs (same bindings, same result).
// Keep `Params` in sync with src/sweep/gpu/layout.rs (checked by a test
// against naga's layout).
//
// For bin b and chunk k, with d = Λ̂ − ŵ² computed from split (hi, lo)
// values so that it keeps its own f32 precision next to a resonance:
//
//   partials[k * n_bins + b] = Σ_{r in chunk k} R̂_r / (Λ̂_r − ŵ_b²)
//
// summed with Neumaier's compensated summation. Dispatch: x = bins / 256,
// y = chunks. Every loop runs at most modes_per_chunk / 256 times (outer)
// and 256 times (inner), far below any driver's iteration cap.

struct Params {
    n_modes: u32,
    n_bins: u32,
    modes_per_chunk: u32,
    n_chunks: u32,
    // Always 1.0; read from memory so that the compiler cannot prove the
    // compensation terms are zero and fold them away.
    guard: f32,
    accumulate: u32,
    pad0: u32,
    pad1: u32,
}

@group(0) @binding(0) var<uniform> params: Params;
// (Re Λ̂ hi, Im Λ̂, Re R̂, Im R̂) per mode.
@group(0) @binding(1) var<storage, read> modes: array<vec4<f32>>;
// Re Λ̂ lo per mode: Re Λ̂ = hi + lo.
@group(0) @binding(2) var<storage, read> modes_lo: array<f32>;
// (ŵ² hi, ŵ² lo) per bin.
@group(0) @binding(3) var<storage, read> omega2: array<vec2<f32>>;
// Partial sums, chunk-major: [chunk * n_bins + bin].
@group(0) @binding(4) var<storage, read_write> partials: array<vec2<f32>>;

const WG: u32 = 256u;

var<workgroup> tile: array<vec4<f32>, WG>;
var<workgroup> tile_lo: array<f32, WG>;

@compute @workgroup_size(256)
fn main(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
) {
    let bin = wid.x * WG + lid.x;
    let chunk = wid.y;
    let start = chunk * params.modes_per_chunk;
    let end = min(start + params.modes_per_chunk, params.n_modes);
    let g = params.guard;
    var w2 = vec2<f32>(0.0, 0.0);
    if (bin < params.n_bins) {
        w2 = omega2[bin];
    }
    var s = vec2<f32>(0.0, 0.0);
    var c = vec2<f32>(0.0, 0.0);
    for (var base = start; base < end; base += WG) {
        let r = base + lid.x;
        if (r < end) {
            tile[lid.x] = modes[r];
            tile_lo[lid.x] = modes_lo[r];
        }
        workgroupBarrier();
        let count = min(WG, end - base);
        for (var j = 0u; j < count; j++) {
            let m = tile[j];
            let dr = (m.x - w2.x) + (tile_lo[j] - w2.y);
            let di = m.y;
            let inv = 1.0 / (dr * dr + di * di);
            let t = vec2<f32>((m.z * dr + m.w * di) * inv, (m.w * dr - m.z * di) * inv);
            // Neumaier: t_sum = s + t, with the lost low part kept in c.
            let sum = s + t;
            let big = abs(s) >= abs(t);
            let lost = select((t - sum * g) + s, (s - sum * g) + t, big);
            c += lost;
            s = sum;
        }
        workgroupBarrier();
    }
    if (bin < params.n_bins) {
        partials[chunk * params.n_bins + bin] = s + c;
    }
}
