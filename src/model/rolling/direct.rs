//! The truncated sums at speed over many bins: each signed order's terms
//! computed once, then per bin only what depends on the frequency.
//!
//! Plate: `D_mn(ω) = B_mn − ρh ω'²` with `B_mn = S_mn + χρhΩ²(m² + 1) −
//! ρhΩ²` and `ω' = ω + mΩ`, the loss of `S_mn` signed by `ω'`, so a term is
//! one complex division, as at rest; the signed orders `−M..M` make twice
//! the terms of the at-rest full basis. Ring: the 2×2 determinant of
//! [`super::ring_det_terms`] per signed order. The direct functions
//! ([`super::plate_mobility`], [`super::ring_mobility`]) are the reference
//! these are tested against.

use super::{ring_det_terms, ring_terms, signed_terms, Rotation};
use crate::model::plate::{PlateParams, PlatePoint};
use crate::model::ring::{PressureForm, RingParams, RingPoints};
use num_complex::Complex64;
use std::f64::consts::PI;

type C = Complex64;

/// Independent accumulators of the plate's inner loop (vector lanes).
const LANES: usize = 8;
/// Terms per tile: a tile's five arrays stay in L2 while a block of bins
/// runs over it.
const TILE: usize = 2048;

/// The plate's terms at speed, structure of arrays.
#[derive(Debug, Clone)]
pub struct PlateRollingSet {
    base_re: Vec<f64>,
    base_im: Vec<f64>,
    shift: Vec<f64>,
    shape_re: Vec<f64>,
    shape_im: Vec<f64>,
    rho: f64,
    scale: f64,
}

impl PlateRollingSet {
    /// Bytes per term.
    pub const BYTES_PER_TERM: usize = 5 * 8;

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
        let len = (2 * m_max + 1) * n_max;
        let mut set = Self {
            base_re: Vec::with_capacity(len),
            base_im: Vec::with_capacity(len),
            shift: Vec::with_capacity(len),
            shape_re: Vec::with_capacity(len),
            shape_im: Vec::with_capacity(len),
            rho,
            scale: 2.0 / (p.lx_m * p.ly_m),
        };
        let m_max = m_max as i64;
        for n in 1..=n_max {
            let kn = p.k_n(n);
            let shape_y = (kn * resp.y_m).sin() * (kn * drive.y_m).sin();
            for m in -m_max..=m_max {
                let mf = m as f64;
                let s = p.stiffness(p.k_m(m.unsigned_abs() as usize), kn);
                let base = s + rot.hoop_fraction * rho * om * om * (mf * mf + 1.0) - rho * om * om;
                let km = 2.0 * PI * mf / p.lx_m;
                let shape = C::from_polar(1.0, km * (resp.x_m - drive.x_m)) * shape_y;
                set.base_re.push(base.re);
                set.base_im.push(base.im);
                set.shift.push(mf * om);
                set.shape_re.push(shape.re);
                set.shape_im.push(shape.im);
            }
        }
        set
    }

    /// Number of terms.
    pub fn len(&self) -> usize {
        self.base_re.len()
    }

    /// True when there are no terms.
    pub fn is_empty(&self) -> bool {
        self.base_re.is_empty()
    }

    /// The ground-frame mobility, m/(N s), at every bin of a block.
    pub fn evaluate(&self, omegas_rad_s: &[f64]) -> Vec<C> {
        let mut sums = vec![(0.0, 0.0); omegas_rad_s.len()];
        let mut start = 0;
        while start < self.len() {
            let end = (start + TILE).min(self.len());
            for (s, &w) in sums.iter_mut().zip(omegas_rad_s) {
                let (a, b) = self.tile(start, end, w);
                s.0 += a;
                s.1 += b;
            }
            start = end;
        }
        sums.iter()
            .zip(omegas_rad_s)
            .map(|(&(re, im), &w)| C::new(-w * im, w * re) * self.scale)
            .collect()
    }

    /// `Σ shape / D` over terms `start..end` at `ω`.
    #[inline(always)]
    fn tile(&self, start: usize, end: usize, w: f64) -> (f64, f64) {
        let mut acc_re = [0.0f64; LANES];
        let mut acc_im = [0.0f64; LANES];
        let br = &self.base_re[start..end];
        let bi = &self.base_im[start..end];
        let sh = &self.shift[start..end];
        let sr = &self.shape_re[start..end];
        let si = &self.shape_im[start..end];
        let rho = self.rho;
        let full = br.len() / LANES * LANES;
        let mut k = 0;
        while k < full {
            for l in 0..LANES {
                let j = k + l;
                let wr = w + sh[j];
                let sign = f64::from(u8::from(wr > 0.0)) - f64::from(u8::from(wr < 0.0));
                let dr = br[j] - rho * wr * wr;
                let di = sign * bi[j];
                let inv = 1.0 / (dr * dr + di * di);
                acc_re[l] += (sr[j] * dr + si[j] * di) * inv;
                acc_im[l] += (si[j] * dr - sr[j] * di) * inv;
            }
            k += LANES;
        }
        let (mut re, mut im) = (0.0, 0.0);
        for j in full..br.len() {
            let wr = w + sh[j];
            let sign = f64::from(u8::from(wr > 0.0)) - f64::from(u8::from(wr < 0.0));
            let dr = br[j] - rho * wr * wr;
            let di = sign * bi[j];
            let inv = 1.0 / (dr * dr + di * di);
            re += (sr[j] * dr + si[j] * di) * inv;
            im += (si[j] * dr - sr[j] * di) * inv;
        }
        (
            re + acc_re.iter().sum::<f64>(),
            im + acc_im.iter().sum::<f64>(),
        )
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

    /// The ground-frame mobility, m/(N s), at every bin of a block.
    pub fn evaluate(&self, omegas_rad_s: &[f64]) -> Vec<C> {
        omegas_rad_s
            .iter()
            .map(|&w| {
                let sum: C = self
                    .orders
                    .iter()
                    .map(|(n, st, shape)| {
                        let w_rot = w + *n as f64 * self.rot.omega_rad_s;
                        let st = signed_terms(st, w_rot);
                        let (det, _, a22) =
                            ring_det_terms(&st, *n, self.rho, self.rot, C::new(w_rot, 0.0));
                        a22 / det * shape
                    })
                    .sum();
                C::new(0.0, w * self.scale) * sum
            })
            .collect()
    }
}
