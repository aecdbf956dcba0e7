// modal_sum.wgsl: f32 partial modal sums, one chunk of modes per workgroup
// row, four frequency bins per invocation.
//
// CPU twin: src/sweep/gpu/twin/modal_sum.rs (same bindings, same result).
// Prepended by src/sweep/gpu/layout.rs: shared/params.wgsl, shared/term_f32.wgsl.
//
// For bin b and chunk k, with d = Λ̂ − ŵ² computed from split (hi, lo)
// values so that it keeps its own f32 precision next to a resonance:
//
//   partials[k * n_bins + b] = Σ_{r in chunk k} R̂_r / (Λ̂_r − ŵ_b²)
//
// summed in blocks of 32 terms whose sums join a Neumaier-compensated
// total. Each invocation evaluates 4 bins (bin0 + k * 256), which reuses
// every mode load four times. Dispatch: x = bins / 1024, y = chunks. The
// loops run modes_per_chunk / 32 and 32 times, far below any driver's
// iteration cap.

// (Re Λ̂ hi, Im Λ̂, Re R̂, Im R̂) per mode.
@group(0) @binding(1) var<storage, read> modes: array<vec4<f32>>;
// Re Λ̂ lo per mode: Re Λ̂ = hi + lo.
@group(0) @binding(2) var<storage, read> modes_lo: array<f32>;
// (ŵ² hi, ŵ² lo) per bin.
@group(0) @binding(3) var<storage, read> omega2: array<vec2<f32>>;
// Partial sums, chunk-major: [chunk * n_bins + bin].
@group(0) @binding(4) var<storage, read_write> partials: array<vec2<f32>>;

const WG: u32 = 256u;
// Bins per invocation: bins wid.x * 1024 + k * 256 + lid.x, k = 0..3.
const BPI: u32 = 4u;
// Terms added plainly before their block sum joins the compensated total.
const BLOCK: u32 = 32u;

fn load_w2(bin: u32) -> vec2<f32> {
    if (bin < params.n_bins) {
        return omega2[bin];
    }
    return vec2<f32>(0.0, 0.0);
}

fn store(chunk: u32, bin: u32, v: vec2<f32>) {
    if (bin < params.n_bins) {
        partials[chunk * params.n_bins + bin] = v;
    }
}

@compute @workgroup_size(256)
fn main(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
) {
    let bin0 = wid.x * WG * BPI + lid.x;
    let chunk = wid.y;
    let start = chunk * params.modes_per_chunk;
    let end = min(start + params.modes_per_chunk, params.n_modes);
    let g = params.guard;
    let w0 = load_w2(bin0);
    let w1 = load_w2(bin0 + WG);
    let w2 = load_w2(bin0 + 2u * WG);
    let w3 = load_w2(bin0 + 3u * WG);
    var s0 = vec2<f32>(0.0); var c0 = vec2<f32>(0.0);
    var s1 = vec2<f32>(0.0); var c1 = vec2<f32>(0.0);
    var s2 = vec2<f32>(0.0); var c2 = vec2<f32>(0.0);
    var s3 = vec2<f32>(0.0); var c3 = vec2<f32>(0.0);
    for (var base = start; base < end; base += BLOCK) {
        let stop = min(base + BLOCK, end);
        var b0 = vec2<f32>(0.0);
        var b1 = vec2<f32>(0.0);
        var b2 = vec2<f32>(0.0);
        var b3 = vec2<f32>(0.0);
        for (var r = base; r < stop; r++) {
            let m = modes[r];
            let lo = modes_lo[r];
            b0 += term(m, lo, w0);
            b1 += term(m, lo, w1);
            b2 += term(m, lo, w2);
            b3 += term(m, lo, w3);
        }
        neumaier(&s0, &c0, b0, g);
        neumaier(&s1, &c1, b1, g);
        neumaier(&s2, &c2, b2, g);
        neumaier(&s3, &c3, b3, g);
    }
    store(chunk, bin0, s0 + c0);
    store(chunk, bin0 + WG, s1 + c1);
    store(chunk, bin0 + 2u * WG, s2 + c2);
    store(chunk, bin0 + 3u * WG, s3 + c3);
}
