// shared/term_f32.wgsl: one f32 modal term and Neumaier's compensated step,
// prepended to modal_sum.wgsl and group_sum.wgsl by src/sweep/gpu/layout.rs.
// CPU twin: blocked_sum in src/sweep/gpu/twin/mod.rs.

// R̂ / (Λ̂ − ŵ²) for m = (Re Λ̂ hi, Im Λ̂, Re R̂, Im R̂), Re Λ̂ = hi + lo,
// w2 = (ŵ² hi, ŵ² lo): Re(Λ̂ − ŵ²) = (hi − hi) + (lo − lo) keeps f32
// precision relative to itself next to a resonance.
fn term(m: vec4<f32>, lo: f32, w2: vec2<f32>) -> vec2<f32> {
    let dr = (m.x - w2.x) + (lo - w2.y);
    let di = m.y;
    let inv = 1.0 / (dr * dr + di * di);
    return vec2<f32>((m.z * dr + m.w * di) * inv, (m.w * dr - m.z * di) * inv);
}

// Neumaier: s + b, with the lost low part kept in c; g = params.guard = 1.
fn neumaier(s: ptr<function, vec2<f32>>, c: ptr<function, vec2<f32>>, b: vec2<f32>, g: f32) {
    let sum = *s + b;
    let big = abs(*s) >= abs(b);
    *c += select((b - sum * g) + *s, (*s - sum * g) + b, big);
    *s = sum;
}
