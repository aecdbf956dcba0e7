// shared/modes_f32.wgsl: the f32 mode and bin bindings and the blocked,
// compensated sum of a range of modes for four bins, prepended to
// modal_sum.wgsl and group_sum.wgsl (after params.wgsl and term_f32.wgsl)
// by src/sweep/gpu/layout.rs. CPU twin: blocked_sum in
// src/sweep/gpu/twin/mod.rs.

// (Re Λ̂ hi, Im Λ̂, Re R̂, Im R̂) per mode.
@group(0) @binding(1) var<storage, read> modes: array<vec4<f32>>;
// Re Λ̂ lo per mode: Re Λ̂ = hi + lo.
@group(0) @binding(2) var<storage, read> modes_lo: array<f32>;
// (ŵ² hi, ŵ² lo) per bin.
@group(0) @binding(3) var<storage, read> omega2: array<vec2<f32>>;

const WG: u32 = 256u;
// Terms added plainly before their block sum joins the compensated total.
const BLOCK: u32 = 32u;

// ŵ² of a bin, zero past the last one.
fn load_w2(bin: u32) -> vec2<f32> {
    if (bin < params.n_bins) {
        return omega2[bin];
    }
    return vec2<f32>(0.0, 0.0);
}

// Sums for the four bins bin0 + k * 256 of an invocation.
struct Sums4 {
    s0: vec2<f32>,
    s1: vec2<f32>,
    s2: vec2<f32>,
    s3: vec2<f32>,
}

// Σ_{r in start..end} R̂_r / (Λ̂_r − ŵ_k²) for the four bins of bin0, in
// blocks of BLOCK terms whose sums join a Neumaier total. Every mode load
// serves four bins.
fn blocked_sum4(start: u32, end: u32, bin0: u32) -> Sums4 {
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
    return Sums4(s0 + c0, s1 + c1, s2 + c2, s3 + c3);
}
