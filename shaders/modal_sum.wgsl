// modal_sum.wgsl: f32 partial modal sums, one chunk of modes per workgroup
// row, four frequency bins per invocation.
//
// CPU twin: src/sweep/gpu/twin/modal_sum.rs (same bindings, same result).
// Prepended by src/sweep/gpu/layout.rs: shared/params.wgsl, shared/term_f32.wgsl,
// shared/modes_f32.wgsl (bindings 1 to 3 and blocked_sum4).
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

// Partial sums, chunk-major: [chunk * n_bins + bin].
@group(0) @binding(4) var<storage, read_write> partials: array<vec2<f32>>;

// Bins per invocation: bins wid.x * 1024 + k * 256 + lid.x, k = 0..3.
const BPI: u32 = 4u;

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
    // Lanes whose four bins all lie past the grid have nothing to do: with
    // few bins (one frequency, a handful of map frequencies) this is most
    // of the workgroup. No barrier follows, so the early return is safe.
    if (bin0 >= params.n_bins) {
        return;
    }
    let chunk = wid.y;
    let start = chunk * params.modes_per_chunk;
    let end = min(start + params.modes_per_chunk, params.n_modes);
    let s = blocked_sum4(start, end, bin0);
    store(chunk, bin0, s.s0);
    store(chunk, bin0 + WG, s.s1);
    store(chunk, bin0 + 2u * WG, s.s2);
    store(chunk, bin0 + 3u * WG, s.s3);
}
