// transient_sum.wgsl: f32 partial sums of decaying exponentials (the time
// kernel of `tiresweep transient`), one chunk of modes per workgroup row,
// four samples per invocation.
//
// CPU twin: src/sweep/gpu/twin/transient_sum.rs (same bindings, same result).
// Prepended by src/sweep/gpu/layout.rs: shared/params.wgsl, shared/term_f32.wgsl
// (for neumaier). Packing: src/sweep/gpu/transient.rs (keep in sync).
//
// Mode r is (b̂, ŝ) = (b / B0, s / S0) with the decay per sample
// σΔ = −Re(s) Δt and the turns per sample ν = Im(s) Δt / 2π split as
// ν = ν_q / 2^32 + ν_r, ν_q a u32 and ν_r a tiny f32. At lag
// m the phase in turns is (ν_q m mod 2^32) / 2^32 + ν_r m: the u32 product
// wraps exactly, so the phase is reduced modulo 2π without error whatever
// m, and f32 keeps its accuracy (about 3e-8 turns) at any time. Then
// P = b̂ e^{−σΔ m} e^{2πi turns}, and for sample j (lag lags[j]) of this
// batch and chunk k (n_bins = 2 × samples):
//
//   partials[k * n_bins + 2j]     = (Σ_r Re P, Σ_r Re(P ŝ))
//   partials[k * n_bins + 2j + 1] = (Σ_r Re(P ŝ²), 0)
//
// summed in blocks of 32 modes whose sums join a Neumaier total; the
// reduce kernel then adds the chunks as 2 × samples bins. Dispatch:
// x = samples / 1024, y = chunks. The loops run modes_per_chunk / 32 and
// 32 times, far below any driver's iteration cap.

// One mode, 32 bytes: keep in sync with `TimeModeF32` in
// src/sweep/gpu/transient.rs (a test compares naga's layout with it).
struct TimeMode {
    // (Re b̂, Im b̂, Re ŝ, Im ŝ)
    c: vec4<f32>,
    // σΔ = −Re(s) Δt, nepers per sample.
    decay: f32,
    // ν_r, turns per sample.
    nu_r: f32,
    // ν_q, 2^-32 turns per sample.
    nu_q: u32,
    pad: u32,
}

@group(0) @binding(1) var<storage, read> modes: array<TimeMode>;
// The lag m of each sample of this batch.
@group(0) @binding(2) var<storage, read> lags: array<u32>;
// Partial sums, chunk-major: [chunk * n_bins + 2 sample + part].
@group(0) @binding(3) var<storage, read_write> partials: array<vec2<f32>>;

const WG: u32 = 256u;
// Samples per invocation: j0 + k * 256, k = 0..3.
const SPI: u32 = 4u;
const BLOCK: u32 = 32u;
const TAU: f32 = 6.2831855;
// 2^-32.
const TURN: f32 = 2.3283064e-10;

struct Term {
    xv: vec2<f32>,
    a: vec2<f32>,
}

// One mode at lag m: (Re P, Re P ŝ) and (Re P ŝ², 0).
fn decay(md: TimeMode, m: u32) -> Term {
    let c = md.c;
    let mf = f32(m);
    let turns = f32(bitcast<i32>(md.nu_q * m)) * TURN + md.nu_r * mf;
    let th = TAU * turns;
    let e = exp(-md.decay * mf);
    let er = e * cos(th);
    let ei = e * sin(th);
    let pr = c.x * er - c.y * ei;
    let pi = c.x * ei + c.y * er;
    let qr = pr * c.z - pi * c.w;
    let qi = pr * c.w + pi * c.z;
    return Term(vec2<f32>(pr, qr), vec2<f32>(qr * c.z - qi * c.w, 0.0));
}

fn lag(j: u32) -> u32 {
    if (j < params.n_bins / 2u) {
        return lags[j];
    }
    return 0u;
}

fn store(chunk: u32, j: u32, xv: vec2<f32>, a: vec2<f32>) {
    if (j < params.n_bins / 2u) {
        let at = chunk * params.n_bins + 2u * j;
        partials[at] = xv;
        partials[at + 1u] = a;
    }
}

@compute @workgroup_size(256)
fn main(
    @builtin(local_invocation_id) lid: vec3<u32>,
    @builtin(workgroup_id) wid: vec3<u32>,
) {
    let j0 = wid.x * WG * SPI + lid.x;
    // Lanes whose four samples all lie past the batch have nothing to do;
    // no barrier follows, so the early return is safe.
    if (j0 >= params.n_bins / 2u) {
        return;
    }
    let g = params.guard;
    let chunk = wid.y;
    let start = chunk * params.modes_per_chunk;
    let end = min(start + params.modes_per_chunk, params.n_modes);
    let m0 = lag(j0);
    let m1 = lag(j0 + WG);
    let m2 = lag(j0 + 2u * WG);
    let m3 = lag(j0 + 3u * WG);
    var s0 = vec2<f32>(0.0); var c0 = vec2<f32>(0.0); var t0 = vec2<f32>(0.0); var u0 = vec2<f32>(0.0);
    var s1 = vec2<f32>(0.0); var c1 = vec2<f32>(0.0); var t1 = vec2<f32>(0.0); var u1 = vec2<f32>(0.0);
    var s2 = vec2<f32>(0.0); var c2 = vec2<f32>(0.0); var t2 = vec2<f32>(0.0); var u2 = vec2<f32>(0.0);
    var s3 = vec2<f32>(0.0); var c3 = vec2<f32>(0.0); var t3 = vec2<f32>(0.0); var u3 = vec2<f32>(0.0);
    for (var base = start; base < end; base += BLOCK) {
        let stop = min(base + BLOCK, end);
        var b0 = vec2<f32>(0.0); var a0 = vec2<f32>(0.0);
        var b1 = vec2<f32>(0.0); var a1 = vec2<f32>(0.0);
        var b2 = vec2<f32>(0.0); var a2 = vec2<f32>(0.0);
        var b3 = vec2<f32>(0.0); var a3 = vec2<f32>(0.0);
        for (var r = base; r < stop; r++) {
            let md = modes[r];
            let k0 = decay(md, m0);
            let k1 = decay(md, m1);
            let k2 = decay(md, m2);
            let k3 = decay(md, m3);
            b0 += k0.xv; a0 += k0.a;
            b1 += k1.xv; a1 += k1.a;
            b2 += k2.xv; a2 += k2.a;
            b3 += k3.xv; a3 += k3.a;
        }
        neumaier(&s0, &c0, b0, g); neumaier(&t0, &u0, a0, g);
        neumaier(&s1, &c1, b1, g); neumaier(&t1, &u1, a1, g);
        neumaier(&s2, &c2, b2, g); neumaier(&t2, &u2, a2, g);
        neumaier(&s3, &c3, b3, g); neumaier(&t3, &u3, a3, g);
    }
    store(chunk, j0, s0 + c0, t0 + u0);
    store(chunk, j0 + WG, s1 + c1, t1 + u1);
    store(chunk, j0 + 2u * WG, s2 + c2, t2 + u2);
    store(chunk, j0 + 3u * WG, s3 + c3, t3 + u3);
}
