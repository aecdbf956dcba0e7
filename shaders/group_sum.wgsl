// group_sum.wgsl: f32 modal sums over contiguous groups of modes, for maps
// (one group per circumferential order) and truncation studies (one group
// per transverse order and range of circumferential orders).
//
// CPU twin: src/sweep/gpu/twin/group_sum.rs (same bindings, same result).
// Prepended by src/sweep/gpu/layout.rs: shared/params.wgsl, shared/term_f32.wgsl,
// shared/modes_f32.wgsl (bindings 1 to 3 and blocked_sum4).
//
//   out[g * n_bins + b] = Σ_{r = offsets[G] .. offsets[G + 1]} R̂_r / (Λ̂_r − ŵ_b²),
//   G = group_base + g,
//
// with the same term, split poles and blocked Neumaier summation as
// modal_sum.wgsl, four bins per invocation. Dispatch: x = bins / 1024,
// y = groups of this dispatch (n_chunks). The host keeps every group at
// most 4096 modes long, so no loop runs longer than that.

// Group boundaries into `modes`.
@group(0) @binding(4) var<storage, read> offsets: array<u32>;
// Group sums, group-major: [g * n_bins + bin].
@group(0) @binding(5) var<storage, read_write> out: array<vec2<f32>>;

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
    // Lanes whose four bins all lie past the grid have nothing to do: with
    // few bins (one frequency, a handful of map frequencies) this is most
    // of the workgroup. No barrier follows, so the early return is safe.
    if (bin0 >= params.n_bins) {
        return;
    }
    let grp = params.group_base + wid.y;
    let s = blocked_sum4(offsets[grp], offsets[grp + 1u], bin0);
    store(wid.y, bin0, s.s0);
    store(wid.y, bin0 + WG, s.s1);
    store(wid.y, bin0 + 2u * WG, s.s2);
    store(wid.y, bin0 + 3u * WG, s.s3);
}
