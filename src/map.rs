//! Maps of the mobility over the tire: along the circumference (line maps)
//! and over the tread (surfaces), exploiting the structure of the modal
//! sum (docs/model.md §2).
//!
//! Along the circumference both models are cosine series in the
//! circumferential order m (plate) or n (ring):
//!
//! ```text
//! Y(x, ω) = iω Σ_m ε_m cos(k_m (x − x0)) C_m(ω),   C_m(ω) = Σ_{terms of order m} R'_r / (Λ_r − ω²)
//! ```
//!
//! with `k_m = 2π m / L` (L the circumference, or 2π for the ring over θ).
//! On the grid `x_j = j L / N_x` this is an inverse DFT of length `N_x` of
//! the coefficients `C_m e^{∓i k_m x0}` placed at `±m mod N_x` (orders at or
//! beyond `N_x / 2` alias, as they must on that grid). So a line costs the
//! group sums `C_m` (one pass over the modes) plus one FFT per bin.
//!
//! Over the tread the plate is separable: with
//! `A_mn = (2 / ρh l_x l_y) sin(k_n y0) / (Λ_mn − ω²)`,
//! `F_n(x_j) = Σ_m ε_m cos(k_m (x_j − x0)) A_mn` (N FFTs) and
//! `Y(x_j, y_l) = iω Σ_n F_n(x_j) sin(k_n y_l)` (an `N_x × N × N_y`
//! product): `N N_x log N_x + N_x N N_y` per frequency instead of
//! `N_x N_y M N`.
//!
//! The naive point-by-point evaluation ([`naive_point`]) is kept as the
//! oracle.

use crate::error::{self, Result};
use crate::modal::ModalSet;
use crate::model::plate::{Basis, PlateParams, PlatePoint, Truncation};
use crate::model::ring::{self, PressureForm, RingParams};
use crate::model::{cos_pi, sin_pi};
use num_complex::Complex64;
use rustfft::{Fft, FftPlanner};
use std::f64::consts::PI;
use std::sync::Arc;

type C = Complex64;

/// A model written as a cosine series around the circumference: terms
/// grouped by circumferential order, residues without the circumferential
/// factor.
#[derive(Debug, Clone)]
pub struct CircSeries {
    /// Circumference, m (plate) or 2π rad (ring).
    pub period: f64,
    /// Drive position around the circumference, same unit.
    pub x0: f64,
    /// Terms, order-major; group m is `offsets[m]..offsets[m + 1]`.
    pub set: ModalSet,
    /// Group boundaries, `orders + 1` entries.
    pub offsets: Vec<usize>,
}

impl CircSeries {
    /// Number of circumferential orders (M + 1).
    pub fn orders(&self) -> usize {
        self.offsets.len() - 1
    }
}

/// The plate along the circumference at transverse position `y_resp` (m),
/// force at `drive`: `R'_mn = (2 / ρh l_x l_y) sin(k_n y) sin(k_n y0)`. In the
/// cosine basis the factor `cos(k_m x0)` joins the residues and the series
/// is in `cos(k_m x)`.
pub fn plate_series(
    p: &PlateParams,
    trunc: Truncation,
    basis: Basis,
    drive: PlatePoint,
    y_resp: f64,
) -> CircSeries {
    let scale = 2.0 / (p.rho_h_kg_m2 * p.lx_m * p.ly_m);
    let sn: Vec<f64> = (1..=trunc.n_max)
        .map(|n| sin_pi(n as f64 * (y_resp / p.ly_m)) * sin_pi(n as f64 * (drive.y_m / p.ly_m)))
        .collect();
    let mut set = ModalSet::with_capacity((trunc.m_max + 1) * trunc.n_max);
    let mut offsets = vec![0];
    for m in 0..=trunc.m_max {
        let cx = match basis {
            Basis::Full => 1.0,
            Basis::Cos => cos_pi(2.0 * m as f64 * (drive.x_m / p.lx_m)),
        };
        for (i, s) in sn.iter().enumerate() {
            set.push(p.eigenvalue(m, i + 1), C::new(scale * cx * s, 0.0));
        }
        offsets.push(set.len());
    }
    let x0 = match basis {
        Basis::Full => drive.x_m,
        Basis::Cos => 0.0,
    };
    CircSeries {
        period: p.lx_m,
        x0,
        set,
        offsets,
    }
}

/// The ring over θ, force at `drive_rad`: two terms per n with
/// `R' = v_0² / (2π a b ρh)`.
pub fn ring_series(p: &RingParams, form: PressureForm, n_max: usize, drive_rad: f64) -> CircSeries {
    let area = 2.0 * PI * p.a_m * p.b_m;
    let mut set = ModalSet::with_capacity(2 * (n_max + 1));
    let mut offsets = vec![0];
    for n in 0..=n_max {
        for mode in ring::eigenpairs(p, form, n) {
            let w = mode.vector[0];
            set.push(mode.eigenvalue, w * w / (area * p.rho_h_kg_m2));
        }
        offsets.push(set.len());
    }
    CircSeries {
        period: 2.0 * PI,
        x0: drive_rad,
        set,
        offsets,
    }
}

/// Synthesises lines `Y(x_j)`, `x_j = j L / N_x`, from group sums, and
/// their wavenumber transforms; FFT plans are made once.
pub struct LineSynth {
    nx: usize,
    inverse: Arc<dyn Fft<f64>>,
    forward: Arc<dyn Fft<f64>>,
}

impl LineSynth {
    /// Plans for `nx` points; `nx ≥ 1`.
    pub fn new(nx: usize) -> Result<Self> {
        if nx == 0 {
            return Err(error::invalid("nx", 0, "must be at least 1 grid point"));
        }
        let mut planner = FftPlanner::new();
        Ok(Self {
            nx,
            inverse: planner.plan_fft_inverse(nx),
            forward: planner.plan_fft_forward(nx),
        })
    }

    /// Grid points, in the series' unit (m or rad).
    pub fn positions(&self, period: f64) -> Vec<f64> {
        (0..self.nx)
            .map(|j| j as f64 * period / self.nx as f64)
            .collect()
    }

    /// `Y(x_j, ω)` for every grid point from the group sums `C_m(ω)` of one
    /// bin (m/(N s)).
    pub fn line(&self, series: &CircSeries, sums: &[C], omega_rad_s: f64) -> Vec<C> {
        let nx = self.nx;
        let mut d = vec![C::new(0.0, 0.0); nx];
        for (m, c) in sums.iter().enumerate() {
            if m == 0 {
                d[0] += c;
                continue;
            }
            // ε_m cos(k_m (x − x0)) = e^{i k_m (x − x0)} + e^{−i k_m (x − x0)}.
            let t = 2.0 * m as f64 * (series.x0 / series.period);
            let phase = C::new(cos_pi(t), -sin_pi(t));
            d[m % nx] += c * phase;
            d[(nx - m % nx) % nx] += c * phase.conj();
        }
        self.inverse.process(&mut d);
        let f = C::new(0.0, omega_rad_s);
        d.iter_mut().for_each(|v| *v *= f);
        d
    }

    /// The circumferential wavenumber transform of a line,
    /// `K_q = (1/N_x) Σ_j Y(x_j) e^{−2πi q j / N_x}`, reordered so that
    /// `q` runs from `−⌊N_x/2⌋` to `⌈N_x/2⌉ − 1` ([`Self::wavenumbers`]).
    pub fn transform(&self, line: &[C]) -> Vec<C> {
        let mut v = line.to_vec();
        self.forward.process(&mut v);
        let n = self.nx as f64;
        let half = self.nx / 2;
        (0..self.nx)
            .map(|i| v[(i + self.nx - half) % self.nx] / n)
            .collect()
    }

    /// Wavenumbers of [`Self::transform`]'s entries, `2π q / L` (rad/m, or
    /// the order n for the ring when `period` is 2π).
    pub fn wavenumbers(&self, period: f64) -> Vec<f64> {
        let half = self.nx as i64 / 2;
        (0..self.nx as i64)
            .map(|i| 2.0 * PI * (i - half) as f64 / period)
            .collect()
    }
}

/// The plate's mobility over `x_j = j l_x / N_x` × `ys` at one angular
/// frequency, separable evaluation; row-major `[l * N_x + j]`.
pub fn surface(
    p: &PlateParams,
    trunc: Truncation,
    basis: Basis,
    drive: PlatePoint,
    synth: &LineSynth,
    ys: &[f64],
    omega_rad_s: f64,
) -> Vec<C> {
    let nx = synth.nx;
    let w2 = omega_rad_s * omega_rad_s;
    let scale = 2.0 / (p.rho_h_kg_m2 * p.lx_m * p.ly_m);
    let x0 = match basis {
        Basis::Full => drive.x_m,
        Basis::Cos => 0.0,
    };
    // F_n(x_j) for every n: one FFT each.
    let mut f = Vec::with_capacity(trunc.n_max);
    for n in 1..=trunc.n_max {
        let sy0 = scale * sin_pi(n as f64 * (drive.y_m / p.ly_m));
        let mut d = vec![C::new(0.0, 0.0); nx];
        if sy0 != 0.0 {
            for m in 0..=trunc.m_max {
                let cx = match basis {
                    Basis::Full => 1.0,
                    Basis::Cos => cos_pi(2.0 * m as f64 * (drive.x_m / p.lx_m)),
                };
                let a = sy0 * cx / (p.eigenvalue(m, n) - w2);
                if m == 0 {
                    d[0] += a;
                    continue;
                }
                let t = 2.0 * m as f64 * (x0 / p.lx_m);
                let phase = C::new(cos_pi(t), -sin_pi(t));
                d[m % nx] += a * phase;
                d[(nx - m % nx) % nx] += a * phase.conj();
            }
            synth.inverse.process(&mut d);
        }
        f.push(d);
    }
    // Y(x_j, y_l) = iω Σ_n F_n(x_j) sin(k_n y_l).
    let mut out = vec![C::new(0.0, 0.0); ys.len() * nx];
    for (l, &y) in ys.iter().enumerate() {
        let row = &mut out[l * nx..(l + 1) * nx];
        for (i, fi) in f.iter().enumerate() {
            let s = sin_pi((i + 1) as f64 * (y / p.ly_m));
            if s == 0.0 {
                continue;
            }
            for (o, v) in row.iter_mut().zip(fi) {
                *o += v * s;
            }
        }
        let iw = C::new(0.0, omega_rad_s);
        row.iter_mut().for_each(|v| *v *= iw);
    }
    out
}

/// The oracle: the plate's transfer mobility at one point and frequency,
/// from its own modal set, term by term.
pub fn naive_point(
    p: &PlateParams,
    trunc: Truncation,
    basis: Basis,
    drive: PlatePoint,
    resp: PlatePoint,
    omega_rad_s: f64,
) -> C {
    crate::model::plate::modal_set(p, trunc, basis, drive, resp).mobility(omega_rad_s)
}
