//! The f64 → f32 boundary: the one module where values are narrowed, and
//! the packed [`Format`] of each precision (element sizes, packing and
//! unpacking), shared by the GPU and the CPU twins.
//!
//! Scaling, before narrowing: `Λ̂ = Λ / ω0²`, `ŵ² = ω² / ω0²`,
//! `R̂ = R / R0`, with `ω0² = max(ω_max², max|Λ| / 1e15)` and
//! `R0 = max|R|`. Then `Σ R / (Λ − ω²) = (R0 / ω0²) Σ R̂ / (Λ̂ − ŵ²)`, every
//! packed value is of order one or below 1e15, and `|Λ̂ − ŵ²|²` stays far
//! from the f32 range limits. `Re Λ̂` and `ŵ²` travel as unevaluated sums
//! `hi + lo` of two f32, so that the kernel forms `Re(Λ̂ − ŵ²)` with f32
//! precision relative to itself even next to a resonance, where the two
//! nearly cancel (docs/model.md §5). The f64 format carries the same scaled
//! values unsplit.
//!
//! Packers write little-endian bytes into caller-given slices (a staging
//! buffer on the GPU, a typed vector for the twins); unpackers read bytes
//! at any alignment.

use super::plan::Sizes;
use crate::error::GpuError;
use crate::error::Result;
use crate::modal::ModalSet;
use bytemuck::{bytes_of, pod_read_unaligned};
use num_complex::Complex64;
use std::ops::Range;

/// The scale factors of one evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scale {
    /// `ω0²`, rad²/s².
    pub omega0_sq: f64,
    /// `R0`, 1/kg.
    pub res0: f64,
}

impl Scale {
    /// Scale factors for `set` on `omegas_rad_s`.
    pub fn new(set: &ModalSet, omegas_rad_s: &[f64]) -> Self {
        let w2_max = omegas_rad_s.iter().map(|w| w * w).fold(0.0, f64::max);
        let lam_max = (0..set.len())
            .map(|r| set.pole(r).norm())
            .fold(0.0, f64::max);
        let res_max = (0..set.len())
            .map(|r| set.residue(r).norm())
            .fold(0.0, f64::max);
        let omega0_sq = w2_max.max(lam_max / 1e15);
        Self {
            omega0_sq: if omega0_sq > 0.0 { omega0_sq } else { 1.0 },
            res0: if res_max > 0.0 { res_max } else { 1.0 },
        }
    }

    /// `(R0 / ω0²) Ŝ`: the unscaled sum of a scaled sum `Ŝ`, without `iω`.
    pub fn sum(&self, scaled: Complex64) -> Complex64 {
        scaled * (self.res0 / self.omega0_sq)
    }

    /// `Y = iω (R0 / ω0²) Ŝ` from the scaled sum `Ŝ`.
    pub fn mobility(&self, omega_rad_s: f64, scaled: Complex64) -> Complex64 {
        Complex64::new(0.0, omega_rad_s) * self.sum(scaled)
    }
}

/// `x` as `hi + lo`, both f32.
pub fn split(x: f64) -> [f32; 2] {
    let hi = x as f32;
    let lo = (x - hi as f64) as f32;
    [hi, lo]
}

/// Packs modes `range` of a set: `main` takes [`Sizes::mode`] bytes per
/// mode, `lo` [`Sizes::mode_lo`] (empty when that is 0).
pub type PackModes = fn(&ModalSet, Range<usize>, &Scale, &mut [u8], &mut [u8]) -> Result<()>;
/// Packs `ŵ²` of some bins, [`Sizes::omega2`] bytes each.
pub type PackOmega2 = fn(&[f64], &Scale, &mut [u8]);
/// Appends the mobilities of accumulators ([`Sizes::acc`] bytes per bin) at
/// the given angular frequencies.
pub type Unpack = fn(&[u8], &[f64], &Scale, &mut Vec<Complex64>);

/// The packed form of one precision: element sizes, and the pack/unpack
/// pair. The dispatch driver and the twins use it without asking which
/// precision it is.
#[derive(Debug, Clone, Copy)]
pub struct Format {
    /// Bytes per element of each buffer.
    pub sizes: Sizes,
    /// Modes, scaled and narrowed.
    pub pack_modes: PackModes,
    /// Bins, scaled and narrowed.
    pub pack_omega2: PackOmega2,
    /// Accumulators to mobilities, in f64.
    pub unpack: Unpack,
}

/// f32: `(Re Λ̂ hi, Im Λ̂, Re R̂, Im R̂)` and `Re Λ̂ lo` per mode, `(ŵ² hi,
/// ŵ² lo)` per bin, compensated accumulators `(s.re, s.im, c.re, c.im)`.
pub const F32: Format = Format {
    sizes: Sizes {
        mode: 16,
        mode_lo: 4,
        omega2: 8,
        partial: 8,
        acc: 16,
    },
    pack_modes: modes_f32,
    pack_omega2: omega2_f32,
    unpack: unpack_f32,
};

/// f64: `(Re Λ̂, Im Λ̂, Re R̂, Im R̂)` per mode, `ŵ²` per bin, `(s.re, s.im)`
/// accumulators.
pub const F64: Format = Format {
    sizes: Sizes {
        mode: 32,
        mode_lo: 0,
        omega2: 8,
        partial: 16,
        acc: 16,
    },
    pack_modes: modes_f64,
    pack_omega2: omega2_f64,
    unpack: unpack_f64,
};

fn modes_f32(
    set: &ModalSet,
    range: Range<usize>,
    scale: &Scale,
    main: &mut [u8],
    lo: &mut [u8],
) -> Result<()> {
    let slots = main.chunks_exact_mut(16).zip(lo.chunks_exact_mut(4));
    for (r, (m, l)) in range.zip(slots) {
        let lam = set.pole(r) / scale.omega0_sq;
        let res = set.residue(r) / scale.res0;
        let [h, lo_part] = split(lam.re);
        let v = [h, lam.im as f32, res.re as f32, res.im as f32];
        if !v.iter().all(|x| x.is_finite()) {
            return Err(GpuError::NotRepresentable {
                mode: r,
                pole: set.pole(r).to_string(),
                residue: set.residue(r).to_string(),
            }
            .into());
        }
        m.copy_from_slice(bytes_of(&v));
        l.copy_from_slice(bytes_of(&lo_part));
    }
    Ok(())
}

fn omega2_f32(omegas_rad_s: &[f64], scale: &Scale, out: &mut [u8]) {
    for (w, o) in omegas_rad_s.iter().zip(out.chunks_exact_mut(8)) {
        o.copy_from_slice(bytes_of(&split(w * w / scale.omega0_sq)));
    }
}

fn unpack_f32(acc: &[u8], omegas_rad_s: &[f64], scale: &Scale, out: &mut Vec<Complex64>) {
    out.extend(acc.chunks_exact(16).zip(omegas_rad_s).map(|(a, &w)| {
        let a: [f32; 4] = pod_read_unaligned(a);
        let s = Complex64::new(a[0] as f64 + a[2] as f64, a[1] as f64 + a[3] as f64);
        scale.mobility(w, s)
    }));
}

fn modes_f64(
    set: &ModalSet,
    range: Range<usize>,
    scale: &Scale,
    main: &mut [u8],
    _lo: &mut [u8],
) -> Result<()> {
    for (r, m) in range.zip(main.chunks_exact_mut(32)) {
        let lam = set.pole(r) / scale.omega0_sq;
        let res = set.residue(r) / scale.res0;
        m.copy_from_slice(bytes_of(&[lam.re, lam.im, res.re, res.im]));
    }
    Ok(())
}

fn omega2_f64(omegas_rad_s: &[f64], scale: &Scale, out: &mut [u8]) {
    for (w, o) in omegas_rad_s.iter().zip(out.chunks_exact_mut(8)) {
        o.copy_from_slice(bytes_of(&(w * w / scale.omega0_sq)));
    }
}

fn unpack_f64(acc: &[u8], omegas_rad_s: &[f64], scale: &Scale, out: &mut Vec<Complex64>) {
    out.extend(acc.chunks_exact(16).zip(omegas_rad_s).map(|(a, &w)| {
        let a: [f64; 2] = pod_read_unaligned(a);
        scale.mobility(w, Complex64::new(a[0], a[1]))
    }));
}

/// The unscaled sum `(R0 / ω0²) Ŝ` of one f32 group sum (`group_sum.wgsl`
/// output, 8 bytes), without `iω`.
pub fn group_sum_f32(s: &[u8], scale: &Scale) -> Complex64 {
    let s: [f32; 2] = pod_read_unaligned(s);
    scale.sum(Complex64::new(s[0] as f64, s[1] as f64))
}
