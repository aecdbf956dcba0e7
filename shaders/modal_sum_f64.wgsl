// modal_sum_f64.wgsl: f64 partial modal sums, the same work as
// modal_sum.wgsl in double precision. Uses only + − × ÷ and comparisons in
// f64 (no f64 transcendental functions, which some drivers get wrong).
//
// CPU twin: src/sweep/gpu/twin/modal_sum_f64.rs (same bindings, same result).
// Prepended by src/sweep/gpu/layout.rs: shared/params.wgsl.
//
//   partials[k * n_bins + b] = Σ_{r in chunk k} R_r / (Λ_r − ω_b²)
//
// Dispatch: x = bins / 1024 (4 bins per invocation), y = chunks. The loop
// runs modes_per_chunk times.

// (Re Λ, Im Λ, Re R, Im R) per mode, scaled as the f32 path.
@group(0) @binding(1) var<storage, read> modes: array<vec4<f64>>;
// ω² per bin, scaled.
@group(0) @binding(2) var<storage, read> omega2: array<f64>;
@group(0) @binding(3) var<storage, read_write> partials: array<vec2<f64>>;

const WG: u32 = 256u;
// Bins per invocation, as in modal_sum.wgsl.
const BPI: u32 = 4u;

fn term(m: vec4<f64>, w2: f64) -> vec2<f64> {
    let dr = m.x - w2;
    let di = m.y;
    let inv = f64(1.0) / (dr * dr + di * di);
    return vec2<f64>((m.z * dr + m.w * di) * inv, (m.w * dr - m.z * di) * inv);
}

fn load_w2(bin: u32) -> f64 {
    if (bin < params.n_bins) {
        return omega2[bin];
    }
    return f64(0.0);
}

fn store(chunk: u32, bin: u32, v: vec2<f64>) {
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
    // Lanes whose four bins all lie past the grid have nothing to do: with
    // few bins (one frequency, a handful of map frequencies) this is most
    // of the workgroup. No barrier follows, so the early return is safe.
    if (bin0 >= params.n_bins) {
        return;
    }
    let chunk = wid.y;
    let start = chunk * params.modes_per_chunk;
    let end = min(start + params.modes_per_chunk, params.n_modes);
    let w0 = load_w2(bin0);
    let w1 = load_w2(bin0 + WG);
    let w2 = load_w2(bin0 + 2u * WG);
    let w3 = load_w2(bin0 + 3u * WG);
    var s0 = vec2<f64>(f64(0.0), f64(0.0));
    var s1 = s0;
    var s2 = s0;
    var s3 = s0;
    for (var r = start; r < end; r++) {
        let m = modes[r];
        s0 += term(m, w0);
        s1 += term(m, w1);
        s2 += term(m, w2);
        s3 += term(m, w3);
    }
    store(chunk, bin0, s0);
    store(chunk, bin0 + WG, s1);
    store(chunk, bin0 + 2u * WG, s2);
    store(chunk, bin0 + 3u * WG, s3);
}
