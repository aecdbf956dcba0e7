// group_sum.wgsl: f32 modal sums over contiguous groups of modes, for maps
// (one group per circumferential order) and truncation studies (one group
// per transverse order and range of circumferential orders).
//
// CPU twin: src/sweep/gpu/twin/group_sum.rs (same bindings, same result).
// Prepended by src/sweep/gpu/layout.rs: shared/params.wgsl, shared/term_f32.wgsl.
//
//   out[g * n_bins + b] = Σ_{r = offsets[G] .. offsets[G + 1]} R̂_r / (Λ̂_r − ŵ_b²),
//   G = group_base + g,
//
// with the same term, split poles and blocked Neumaier summation as
// modal_sum.wgsl, four bins per invocation. Dispatch: x = bins / 1024,
// y = groups of this dispatch (n_chunks). The host keeps every group at
// most 4096 modes long, so no loop runs longer than that.

@group(0) @binding(1) var<storage, read> modes: array<vec4<f32>>;
@group(0) @binding(2) var<storage, read> modes_lo: array<f32>;
@group(0) @binding(3) var<storage, read> omega2: array<vec2<f32>>;
// Group boundaries into `modes`.
@group(0) @binding(4) var<storage, read> offsets: array<u32>;
// Group sums, group-major: [g * n_bins + bin].
@group(0) @binding(5) var<storage, read_write> out: array<vec2<f32>>;

const WG: u32 = 256u;
const BLOCK: u32 = 32u;

fn load_w2(bin: u32) -> vec2<f32> {
    if (bin < params.n_bins) {
        return omega2[bin];
    }
    return vec2<f32>(0.0, 0.0);
}

fn store(g: u32, bin: u32, v: vec2<f32>) {
    if (bin < params.n_bins) {
        out[g * params.n_bins + bin] = v;
    }
}

@compute @workgroup_size(256)
fn main(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
) {
    let bin0 = wid.x * WG * 4u + lid.x;
    let grp = params.group_base + wid.y;
    let start = offsets[grp];
    let end = offsets[grp + 1u];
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
    store(wid.y, bin0, s0 + c0);
    store(wid.y, bin0 + WG, s1 + c1);
    store(wid.y, bin0 + 2u * WG, s2 + c2);
    store(wid.y, bin0 + 3u * WG, s3 + c3);
}
