//! The truncated sums at speed over many bins: each signed order's terms
//! computed once, then per bin only what depends on the frequency.
//!
//! Plate: `D_mn(ω) = B_mn − ρh ω'²` with `B_mn = S_mn + χρhΩ²(m² + 1) −
//! ρhΩ²` and `ω' = ω + mΩ`, the loss of `S_mn` signed by `ω'`, so a term is
//! one complex division, as at rest; the signed orders `−M..M` make twice
//! the terms of the at-rest full basis, summed a pair `±m` at a time. Ring: the 2×2 determinant of
//! [`super::ring_det_terms`] per signed order. The direct functions
//! ([`super::plate_mobility`], [`super::ring_mobility`]) are the reference
//! these are tested against.

use super::{plate_base, ring_det_terms, ring_terms, signed_terms, Rotation};
use crate::model::plate::{PlateParams, PlatePoint};
use crate::model::ring::{PressureForm, RingParams, RingPoints};
use num_complex::Complex64;
use std::f64::consts::PI;

type C = Complex64;

/// Independent accumulators of the plate's inner loop (vector lanes).
const LANES: usize = 16;
/// Pairs per tile: a tile's five arrays stay in L2 while a block of bins
/// runs over it.
const TILE: usize = 2048;

/// The plate's terms at speed, structure of arrays, one entry per pair of
/// signed orders `±m` (they share `B_mn`; their shapes are conjugate): per
/// bin two divisions, `ω ± mΩ`. The entry of `m = 0` carries half its shape
/// twice.
#[derive(Debug, Clone)]
pub struct PlateRollingSet {
    base_re: Vec<f64>,
    base_im: Vec<f64>,
    shift: Vec<f64>,
    shape_re: Vec<f64>,
    shape_im: Vec<f64>,
    rho: f64,
    scale: f64,
    terms: usize,
    rot: Rotation,
}

impl PlateRollingSet {
    /// Bytes per signed term (half a pair's five f64s).
    pub const BYTES_PER_TERM: usize = 5 * 8 / 2 + 1;

    /// Terms of `m = −m_max..=m_max`, `n = 1..=n_max`, full basis.
    pub fn new(
        p: &PlateParams,
        m_max: usize,
        n_max: usize,
        drive: PlatePoint,
        resp: PlatePoint,
        rot: Rotation,
    ) -> Self {
        let om = rot.omega_rad_s;
        let rho = p.rho_h_kg_m2;
        let len = (m_max + 1) * n_max;
        let mut set = Self {
            base_re: Vec::with_capacity(len),
            base_im: Vec::with_capacity(len),
            shift: Vec::with_capacity(len),
            shape_re: Vec::with_capacity(len),
            shape_im: Vec::with_capacity(len),
            rho,
            scale: 2.0 / (p.lx_m * p.ly_m),
            terms: (2 * m_max + 1) * n_max,
            rot,
        };
        for n in 1..=n_max {
            let kn = p.k_n(n);
            let shape_y = (kn * resp.y_m).sin() * (kn * drive.y_m).sin();
            for m in 0..=m_max {
                let mf = m as f64;
                let base = plate_base(p, m as i64, n, rot);
                let km = p.k_m(m);
                let half = if m == 0 { 0.5 } else { 1.0 };
                let shape = C::from_polar(1.0, km * (resp.x_m - drive.x_m)) * (shape_y * half);
                set.base_re.push(base.re);
                set.base_im.push(base.im);
                set.shift.push(mf * om);
                set.shape_re.push(shape.re);
                set.shape_im.push(shape.im);
            }
        }
        set
    }

    /// Number of signed terms.
    pub fn len(&self) -> usize {
        self.terms
    }

    /// True when there are no terms.
    pub fn is_empty(&self) -> bool {
        self.terms == 0
    }

    /// The ground-frame mobility, m/(N s), at every bin of a block, read
    /// by the rotation's sensor ([`Rotation::reading`]).
    pub fn evaluate(&self, omegas_rad_s: &[f64]) -> Vec<C> {
        let material = self.rot.convective() != 0.0;
        let mut sums = vec![[0.0; 4]; omegas_rad_s.len()];
        let pairs = self.base_re.len();
        let mut start = 0;
        while start < pairs {
            let end = (start + TILE).min(pairs);
            for (s, &w) in sums.iter_mut().zip(omegas_rad_s) {
                let t = if material {
                    self.tile::<true>(start, end, w)
                } else {
                    self.tile::<false>(start, end, w)
                };
                for (a, b) in s.iter_mut().zip(t) {
                    *a += b;
                }
            }
            start = end;
        }
        // The order sum S₁ carries mΩ already: read with c = 1.
        let one = Rotation {
            omega_rad_s: 1.0,
            ..self.rot
        };
        sums.iter()
            .zip(omegas_rad_s)
            .map(|(s, &w)| one.reading(w, C::new(s[0], s[1]), C::new(s[2], s[3])) * self.scale)
            .collect()
    }

    /// `Σ shape / D` over the pairs `start..end` at `ω` (re, im), and with
    /// `ORDER` the same weighted by each signed order's `mΩ` (re, im).
    #[inline(always)]
    fn tile<const ORDER: bool>(&self, start: usize, end: usize, w: f64) -> [f64; 4] {
        let mut acc_re = [0.0f64; LANES];
        let mut acc_im = [0.0f64; LANES];
        let mut ord_re = [0.0f64; LANES];
        let mut ord_im = [0.0f64; LANES];
        let br = &self.base_re[start..end];
        let bi = &self.base_im[start..end];
        let sh = &self.shift[start..end];
        let sr = &self.shape_re[start..end];
        let si = &self.shape_im[start..end];
        let rho = self.rho;
        // One pair: `s / D(ω + mΩ) + conj(s) / D(ω − mΩ)`, the loss of each
        // signed by its own rotating-frame frequency (none at 0).
        let pair = |br: f64, bi: f64, sh: f64, sr: f64, si: f64| {
            let (wa, wb) = (w + sh, w - sh);
            let da = br - rho * wa * wa;
            let db = br - rho * wb * wb;
            let ia = if wa == 0.0 { 0.0 } else { bi.copysign(wa) };
            let ib = if wb == 0.0 { 0.0 } else { bi.copysign(wb) };
            let inva = 1.0 / (da * da + ia * ia);
            let invb = 1.0 / (db * db + ib * ib);
            // s conj(d_a) / |d_a|² and conj(s) conj(d_b) / |d_b|².
            (
                (sr * da + si * ia) * inva,
                (si * da - sr * ia) * inva,
                (sr * db - si * ib) * invb,
                -(si * db + sr * ib) * invb,
            )
        };
        let full = br.len() / LANES * LANES;
        for base in (0..full).step_by(LANES) {
            let b_r: &[f64; LANES] = br[base..base + LANES].try_into().unwrap();
            let b_i: &[f64; LANES] = bi[base..base + LANES].try_into().unwrap();
            let s_h: &[f64; LANES] = sh[base..base + LANES].try_into().unwrap();
            let s_r: &[f64; LANES] = sr[base..base + LANES].try_into().unwrap();
            let s_i: &[f64; LANES] = si[base..base + LANES].try_into().unwrap();
            for j in 0..LANES {
                let (ar, ai, br, bi) = pair(b_r[j], b_i[j], s_h[j], s_r[j], s_i[j]);
                acc_re[j] += ar + br;
                acc_im[j] += ai + bi;
                if ORDER {
                    ord_re[j] += s_h[j] * (ar - br);
                    ord_im[j] += s_h[j] * (ai - bi);
                }
            }
        }
        for j in full..br.len() {
            let (ar, ai, b_r, b_i) = pair(br[j], bi[j], sh[j], sr[j], si[j]);
            acc_re[j - full] += ar + b_r;
            acc_im[j - full] += ai + b_i;
            if ORDER {
                ord_re[j - full] += sh[j] * (ar - b_r);
                ord_im[j - full] += sh[j] * (ai - b_i);
            }
        }
        let sum = crate::lanes::pairwise;
        [sum(&acc_re), sum(&acc_im), sum(&ord_re), sum(&ord_im)]
    }
}

/// The ring's terms at speed: per signed order its stiffness terms and
/// shape `e^{inψ}`.
#[derive(Debug, Clone)]
pub struct RingRollingSet {
    orders: Vec<(i64, [C; 4], C)>,
    rho: f64,
    rot: Rotation,
    scale: f64,
}

impl RingRollingSet {
    /// Bytes per signed order.
    pub const BYTES_PER_TERM: usize = 8 + 5 * 16;

    /// Orders `−n_max..=n_max`.
    pub fn new(
        p: &RingParams,
        form: PressureForm,
        n_max: usize,
        pts: RingPoints,
        rot: Rotation,
    ) -> Self {
        let psi = pts.resp_rad - pts.drive_rad;
        let n_max = n_max as i64;
        Self {
            orders: (-n_max..=n_max)
                .map(|n| {
                    (
                        n,
                        ring_terms(p, form, n),
                        C::from_polar(1.0, n as f64 * psi),
                    )
                })
                .collect(),
            rho: p.rho_h_kg_m2,
            rot,
            scale: 1.0 / (2.0 * PI * p.a_m * p.b_m),
        }
    }

    /// Each signed order's term at one bin, `[A_n⁻¹]_11 e^{inψ} / 2πab`
    /// (m/N, without the `iω`), orders `−n_max..=n_max`: the coefficients
    /// of a line map, whose sum is the receptance.
    pub fn terms(&self, omega_rad_s: f64) -> impl Iterator<Item = C> + '_ {
        self.orders.iter().map(move |(n, st, shape)| {
            let w_rot = omega_rad_s + *n as f64 * self.rot.omega_rad_s;
            let st = signed_terms(st, w_rot);
            let (det, _, a22) = ring_det_terms(&st, *n, self.rho, self.rot, C::new(w_rot, 0.0));
            a22 / det * shape * self.scale
        })
    }

    /// Each signed order's term weighted by its order, `n [A_n⁻¹]_11
    /// e^{inψ} / 2πab` (m/N): the sum `S₁` of [`Rotation::convective`].
    pub fn order_terms(&self, omega_rad_s: f64) -> impl Iterator<Item = C> + '_ {
        self.orders
            .iter()
            .zip(self.terms(omega_rad_s))
            .map(|((n, _, _), t)| t * *n as f64)
    }

    /// The ground-frame mobility, m/(N s), at every bin of a block, read
    /// by the rotation's sensor ([`Rotation::reading`]).
    pub fn evaluate(&self, omegas_rad_s: &[f64]) -> Vec<C> {
        let material = self.rot.convective() != 0.0;
        omegas_rad_s
            .iter()
            .map(|&w| {
                let s0 = self.terms(w).sum::<C>();
                let s1 = if material {
                    self.order_terms(w).sum::<C>()
                } else {
                    C::new(0.0, 0.0)
                };
                self.rot.reading(w, s0, s1)
            })
            .collect()
    }
}
