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

use crate::budget;
use crate::error::{self, Result, Spell};
use crate::modal::ModalSet;
use crate::model::plate::{Basis, PlateParams, PlatePoint, Truncation};
use crate::model::ring::{self, PressureForm, RingParams};
use crate::model::rolling::{self, Rotation};
use crate::model::{cos_pi, exact, sin_pi};
use crate::params::Config;
use crate::problem::Order;
use crate::sweep::Backend;
use num_complex::Complex64;
use rayon::prelude::*;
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
    let scale = crate::model::plate::residue_scale(p);
    let sn: Vec<f64> = (1..=trunc.n_max)
        .map(|n| sin_pi(n as f64 * (y_resp / p.ly_m)) * sin_pi(n as f64 * (drive.y_m / p.ly_m)))
        .collect();
    let mut set = ModalSet::with_capacity((trunc.m_max + 1) * trunc.n_max);
    let mut offsets = vec![0];
    for m in 0..=trunc.m_max {
        let cx = basis.series_factor(p, m, drive);
        for (i, s) in sn.iter().enumerate() {
            set.push(p.eigenvalue(m, i + 1), C::new(scale * cx * s, 0.0));
        }
        offsets.push(set.len());
    }
    let x0 = basis.series_origin_m(drive);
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
    let scale = ring::residue_scale(p);
    let mut set = ModalSet::with_capacity(2 * (n_max + 1));
    let mut offsets = vec![0];
    for n in 0..=n_max {
        for mode in ring::eigenpairs(p, form, n) {
            let w = mode.vector[0];
            set.push(mode.eigenvalue, w * w * scale);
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

/// Adds order m's coefficient `c` of a cosine series in `k_m (x − x0)` to
/// the DFT array `d` (length `N_x`), `t0 = x0 / L`:
/// `ε_m cos(k_m (x − x0)) = e^{i k_m (x − x0)} + e^{−i k_m (x − x0)}`, so `c`
/// goes at `+m` with phase `e^{−i k_m x0}` and at `−m` with its conjugate
/// (both mod `N_x`: orders at or past `N_x / 2` alias, as they must).
fn place(d: &mut [C], m: usize, c: C, t0: f64) {
    let nx = d.len();
    if m == 0 {
        d[0] += c;
        return;
    }
    let t = 2.0 * m as f64 * t0;
    let phase = C::new(cos_pi(t), -sin_pi(t));
    d[m % nx] += c * phase;
    d[(nx - m % nx) % nx] += c * phase.conj();
}

/// What a line map is computed from: a cosine series (its group sums on a
/// backend, then one FFT per bin) or the closed form, exact in the
/// circumferential order (on the CPU, in f64).
#[derive(Debug, Clone)]
pub enum LineModel {
    /// A truncated series.
    Series(CircSeries),
    /// The plate, exact in m, along the circumference at `y_m`.
    ExactPlate {
        /// Parameters.
        params: PlateParams,
        /// Transverse orders `1..=n_max`.
        n_max: usize,
        /// Basis.
        basis: Basis,
        /// Force point.
        drive: PlatePoint,
        /// Transverse position of the line, m.
        y_m: f64,
    },
    /// The ring, exact in n, over θ.
    ExactRing {
        /// Parameters.
        params: RingParams,
        /// Pressure form.
        form: PressureForm,
        /// Force angle, rad.
        drive_rad: f64,
    },
    /// The turning plate along the circumference at `y_m`, in the ground
    /// frame, over the signed orders `−m_max..=m_max` ([`rolling_plate_coefficients`]).
    RollingPlate {
        /// Parameters.
        params: PlateParams,
        /// Truncation (`m_max` signed both ways).
        trunc: Truncation,
        /// Force point.
        drive: PlatePoint,
        /// Transverse position of the line, m.
        y_m: f64,
        /// Rotation.
        rot: Rotation,
    },
    /// The turning ring over the ground angle φ, signed orders
    /// `−n_max..=n_max`.
    RollingRing {
        /// Parameters.
        params: RingParams,
        /// Pressure form.
        form: PressureForm,
        /// Highest order, both signs.
        n_max: usize,
        /// Force angle, rad.
        drive_rad: f64,
        /// Rotation.
        rot: Rotation,
    },
}

/// The turning plate's line coefficients: `a_m = (2 / l_x l_y) Σ_n
/// sin(k_n y) sin(k_n y0) e^{−ik_m x0} / D_mn(ω)` for the signed orders
/// `m = −m_max..=m_max` (index `m + m_max`), so that `Y(x) = iω Σ_m a_m
/// e^{ik_m x}` (docs/model.md §9). With `y_m = None`, per transverse order
/// instead, `sin(k_n y)` left out (the rows of a surface),
/// `[n − 1][m + m_max]`. What does not depend on the frequency is computed
/// once: `D_mn(ω) = B_mn − ρh ω'²`, the loss of `B_mn` signed by `ω'`.
#[derive(Debug, Clone)]
pub struct RollingPlateTerms {
    m_max: usize,
    /// `B_mn` of [`rolling::plate_base`], n-major.
    base: Vec<C>,
    /// `e^{−ik_m x0}`, per signed m.
    phase: Vec<C>,
    /// Per n: `(2 / l_x l_y) sin(k_n y0)`, times `sin(k_n y)` on a line.
    factor: Vec<f64>,
    line: bool,
    rho: f64,
    om: f64,
}

impl RollingPlateTerms {
    /// The terms of a truncation at a rotation.
    pub fn new(
        p: &PlateParams,
        trunc: Truncation,
        drive: PlatePoint,
        y_m: Option<f64>,
        rot: Rotation,
    ) -> Self {
        let rho = p.rho_h_kg_m2;
        let om = rot.omega_rad_s;
        let m_max = trunc.m_max as i64;
        let scale = 2.0 / (p.lx_m * p.ly_m);
        let base = (1..=trunc.n_max)
            .flat_map(|n| (-m_max..=m_max).map(move |m| rolling::plate_base(p, m, n, rot)))
            .collect();
        Self {
            m_max: trunc.m_max,
            base,
            phase: (-m_max..=m_max)
                .map(|m| C::from_polar(1.0, -2.0 * PI * m as f64 / p.lx_m * drive.x_m))
                .collect(),
            factor: (1..=trunc.n_max)
                .map(|n| {
                    scale
                        * sin_pi(n as f64 * (drive.y_m / p.ly_m))
                        * y_m.map_or(1.0, |y| sin_pi(n as f64 * (y / p.ly_m)))
                })
                .collect(),
            line: y_m.is_some(),
            rho,
            om,
        }
    }

    /// The coefficients at one bin: one row on a line, a row per n for a
    /// surface.
    pub fn coefficients(&self, omega_rad_s: f64) -> Vec<Vec<C>> {
        let width = 2 * self.m_max + 1;
        let m_max = self.m_max as i64;
        let mut rows = Vec::new();
        let mut sum = vec![C::new(0.0, 0.0); width];
        for (ni, &f) in self.factor.iter().enumerate() {
            let mut row = vec![C::new(0.0, 0.0); width];
            if f != 0.0 {
                let base = &self.base[ni * width..(ni + 1) * width];
                for (k, (b, ph)) in base.iter().zip(&self.phase).enumerate() {
                    let w_rot = omega_rad_s + (k as i64 - m_max) as f64 * self.om;
                    let d = rolling::signed_loss(*b, w_rot) - self.rho * w_rot * w_rot;
                    row[k] = ph * f / d;
                }
            }
            if self.line {
                sum.iter_mut().zip(&row).for_each(|(s, r)| *s += r);
            } else {
                rows.push(row);
            }
        }
        if self.line {
            vec![sum]
        } else {
            rows
        }
    }
}

/// [`RollingPlateTerms::coefficients`] of one bin, the terms built for it.
pub fn rolling_plate_coefficients(
    p: &PlateParams,
    trunc: Truncation,
    drive: PlatePoint,
    y_m: Option<f64>,
    rot: Rotation,
    omega_rad_s: f64,
) -> Vec<Vec<C>> {
    RollingPlateTerms::new(p, trunc, drive, y_m, rot).coefficients(omega_rad_s)
}

/// Which model a line map runs along.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LineKind {
    /// The plate, along x at a transverse position y.
    Plate,
    /// The ring, over θ.
    Ring,
}

/// Every check [`line_model`] makes, without building anything (a dry
/// run): `y` on the plate (and none for the ring), the series' modal set
/// within the memory budget, the closed form not asked of the GPU. `spell`
/// names the options as the caller's user writes them.
pub fn check_line_model(
    c: &Config,
    kind: LineKind,
    y_m: Option<f64>,
    gpu_requested: bool,
    spell: Spell,
) -> Result<()> {
    if !c.rolling.is_rest() {
        let exact = match kind {
            LineKind::Plate => c.truncation.plate_m_max == Order::Exact,
            LineKind::Ring => c.truncation.ring_n_max == Order::Exact,
        };
        if exact {
            return Err(error::invalid(
                &spell(match kind {
                    LineKind::Plate => "plate_m_max",
                    LineKind::Ring => "ring_n_max",
                }),
                "inf",
                &format!(
                    "a map at speed ({} {}) takes a finite truncation: its signed orders are placed on the grid's transform",
                    spell("speed"),
                    error::num(c.rolling.speed_km_h)
                ),
            ));
        }
        if gpu_requested {
            return Err(error::invalid(
                &spell("backend"),
                "gpu",
                &format!(
                    "a map at speed ({} {}) runs on the CPU in f64 only (a turning tire has no modal set)",
                    spell("speed"),
                    error::num(c.rolling.speed_km_h)
                ),
            ));
        }
    }
    match kind {
        LineKind::Plate => {
            let y = y_m.unwrap_or(0.5 * c.plate.ly_m);
            if !(y.is_finite() && (0.0..=c.plate.ly_m).contains(&y)) {
                return Err(error::invalid(
                    &spell("y"),
                    y,
                    &format!(
                        "the line must lie on the plate, 0 <= y <= l_y = {} m",
                        c.plate.ly_m
                    ),
                ));
            }
            c.refuse_converged_n("a map", spell)?;
            match c.truncation.plate_m_max {
                Order::Exact => crate::problem::refuse_gpu_for_exact("plate", gpu_requested, spell),
                Order::Finite(_) => budget::check_plate_set(
                    c.plate_truncation_or(0),
                    &format!("{} or {}", spell("plate_m_max"), spell("plate_n_max")),
                ),
            }
        }
        LineKind::Ring => {
            if let Some(y) = y_m {
                return Err(error::invalid(
                    &spell("y"),
                    y,
                    "places a plate line across the tread; the ring has no transverse position (drop it, or map the plate)",
                ));
            }
            match c.truncation.ring_n_max {
                Order::Exact => crate::problem::refuse_gpu_for_exact("ring", gpu_requested, spell),
                Order::Finite(n_max) => budget::check(
                    "ring modal set",
                    (n_max as u128 + 1).checked_mul(64),
                    &spell("ring_n_max"),
                ),
            }
        }
    }
}

/// The line model of a parameter set, after every check of
/// [`check_line_model`]: the plate along x at `y_m` (default mid-width) or
/// the ring over θ, each as a series of its truncation or in closed form
/// where the truncation is `inf`.
pub fn line_model(
    c: &Config,
    kind: LineKind,
    y_m: Option<f64>,
    gpu_requested: bool,
    spell: Spell,
) -> Result<LineModel> {
    check_line_model(c, kind, y_m, gpu_requested, spell)?;
    if !c.rolling.is_rest() {
        return Ok(match kind {
            LineKind::Plate => LineModel::RollingPlate {
                params: c.plate,
                trunc: c.plate_truncation_or(0),
                drive: c.plate_points().0,
                y_m: y_m.unwrap_or(0.5 * c.plate.ly_m),
                rot: c.plate_rotation(),
            },
            LineKind::Ring => LineModel::RollingRing {
                params: c.ring,
                form: c.truncation.pressure,
                n_max: c.truncation.ring_n_max.finite_or(0),
                drive_rad: c.ring_points().drive_rad,
                rot: c.ring_rotation(),
            },
        });
    }
    Ok(match kind {
        LineKind::Plate => {
            let (drive, _) = c.plate_points();
            let y = y_m.unwrap_or(0.5 * c.plate.ly_m);
            match c.truncation.plate_m_max {
                Order::Exact => LineModel::ExactPlate {
                    params: c.plate,
                    n_max: c
                        .truncation
                        .plate_n_max
                        .finite_or(crate::model::exact::N_CAP),
                    basis: c.truncation.basis,
                    drive,
                    y_m: y,
                },
                Order::Finite(_) => LineModel::Series(plate_series(
                    &c.plate,
                    c.plate_truncation_or(0),
                    c.truncation.basis,
                    drive,
                    y,
                )),
            }
        }
        LineKind::Ring => {
            let drive_rad = c.ring_points().drive_rad;
            let form = c.truncation.pressure;
            match c.truncation.ring_n_max {
                Order::Exact => LineModel::ExactRing {
                    params: c.ring,
                    form,
                    drive_rad,
                },
                Order::Finite(n_max) => {
                    LineModel::Series(ring_series(&c.ring, form, n_max, drive_rad))
                }
            }
        }
    })
}

impl LineModel {
    /// The period: `l_x` in m, or 2π rad for the ring.
    pub fn period(&self) -> f64 {
        match self {
            LineModel::Series(s) => s.period,
            LineModel::ExactPlate { params, .. } | LineModel::RollingPlate { params, .. } => {
                params.lx_m
            }
            LineModel::ExactRing { .. } | LineModel::RollingRing { .. } => 2.0 * PI,
        }
    }

    /// Group sums held per bin (0 for a closed form).
    pub fn orders(&self) -> usize {
        match self {
            LineModel::Series(s) => s.orders(),
            _ => 0,
        }
    }

    /// Words for metadata: the orders and terms, or "exact".
    pub fn describe(&self) -> String {
        match self {
            LineModel::Series(s) => format!("{} orders ({} terms)", s.orders(), s.set.len()),
            LineModel::ExactPlate { n_max, .. } => {
                format!("exact in m (closed form), n = 1..{n_max}")
            }
            LineModel::ExactRing { .. } => "exact in n (closed form)".into(),
            LineModel::RollingPlate { trunc, rot, .. } => format!(
                "signed orders m = -{0}..{0}, n = 1..{1} at Omega = {2} rad/s (ground frame)",
                trunc.m_max,
                trunc.n_max,
                error::num(rot.omega_rad_s)
            ),
            LineModel::RollingRing { n_max, rot, .. } => format!(
                "signed orders n = -{0}..{0} at Omega = {1} rad/s (ground frame)",
                n_max,
                error::num(rot.omega_rad_s)
            ),
        }
    }

    /// The lines `Y(x_j)` of every bin of `omegas`, m/(N s).
    pub fn lines(
        &self,
        backend: &mut dyn Backend,
        synth: &LineSynth,
        omegas: &[f64],
    ) -> Result<Vec<Vec<C>>> {
        let xs = synth.positions(self.period());
        match self {
            LineModel::Series(series) => {
                let g = series.orders();
                let sums = backend.group_sums(&series.set, &series.offsets, omegas, &|_| {})?;
                Ok(omegas
                    .iter()
                    .enumerate()
                    .map(|(i, &w)| synth.line(series, &sums[i * g..(i + 1) * g], w))
                    .collect())
            }
            LineModel::ExactPlate {
                params,
                n_max,
                basis,
                drive,
                y_m,
            } => omegas
                .par_iter()
                .map(|&w| exact::plate_line(params, *n_max, *basis, *drive, *y_m, &xs, w))
                .collect(),
            LineModel::ExactRing {
                params,
                form,
                drive_rad,
            } => omegas
                .par_iter()
                .map(|&w| exact::ring_line(params, *form, *drive_rad, &xs, w))
                .collect(),
            LineModel::RollingPlate {
                params,
                trunc,
                drive,
                y_m,
                rot,
            } => {
                let terms = RollingPlateTerms::new(params, *trunc, *drive, Some(*y_m), *rot);
                Ok(omegas
                    .par_iter()
                    .map(|&w| synth.signed_line(&terms.coefficients(w)[0], w, rot.convective()))
                    .collect())
            }
            LineModel::RollingRing {
                params,
                form,
                n_max,
                drive_rad,
                rot,
            } => {
                // The set's shape e^{in(φ − φ*)} at φ = 0 is the line's
                // coefficient phase e^{−inφ*}.
                let pts = ring::RingPoints {
                    drive_rad: *drive_rad,
                    resp_rad: 0.0,
                };
                let set = rolling::RingRollingSet::new(params, *form, *n_max, pts, *rot);
                Ok(omegas
                    .par_iter()
                    .map(|&w| {
                        synth.signed_line(&set.terms(w).collect::<Vec<C>>(), w, rot.convective())
                    })
                    .collect())
            }
        }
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
    /// Bytes the plans and one line of `nx` points take (96 per point: the
    /// two plans' twiddles and scratch, a complex line and its transform),
    /// for the memory budget before [`LineSynth::new`]; `None` on overflow.
    pub fn plan_bytes(nx: usize) -> Option<u128> {
        (nx as u128).checked_mul(96)
    }

    /// Plans for `nx` points; `nx ≥ 1`. Check [`LineSynth::plan_bytes`]
    /// against the memory budget first: the planner allocates them.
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
            place(&mut d, m, *c, series.x0 / series.period);
        }
        self.inverse.process(&mut d);
        let f = C::new(0.0, omega_rad_s);
        d.iter_mut().for_each(|v| *v *= f);
        d
    }

    /// `Y(x_j) = iω Σ_m a_m e^{2πi m j / N_x}` from coefficients of the
    /// signed orders `m = −M..=M` (index `m + M`, `2M + 1` of them), each
    /// placed at `m mod N_x` (orders past `N_x / 2` alias, as they must on
    /// the grid).
    ///
    /// The factor is the reading of the turning tire's sensor: `i(ω + mc)`
    /// for order m, `c = convective` (0 for the fixed sensor's `iω`, `Ω`
    /// for the material velocity; [`crate::model::rolling::Rotation::convective`]).
    pub fn signed_line(&self, coefs: &[C], omega_rad_s: f64, convective: f64) -> Vec<C> {
        let nx = self.nx as i64;
        let m_max = (coefs.len() as i64 - 1) / 2;
        let mut d = vec![C::new(0.0, 0.0); self.nx];
        for (i, c) in coefs.iter().enumerate() {
            let m = i as i64 - m_max;
            let f = C::new(0.0, omega_rad_s + m as f64 * convective);
            d[m.rem_euclid(nx) as usize] += c * f;
        }
        self.inverse.process(&mut d);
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
    let scale = crate::model::plate::residue_scale(p);
    let x0 = basis.series_origin_m(drive);
    // F_n(x_j) for every n: one FFT each.
    let mut f = Vec::with_capacity(trunc.n_max);
    for n in 1..=trunc.n_max {
        let sy0 = scale * sin_pi(n as f64 * (drive.y_m / p.ly_m));
        let mut d = vec![C::new(0.0, 0.0); nx];
        if sy0 != 0.0 {
            for m in 0..=trunc.m_max {
                let cx = basis.series_factor(p, m, drive);
                let a = sy0 * cx / (p.eigenvalue(m, n) - w2);
                place(&mut d, m, a, x0 / p.lx_m);
            }
            synth.inverse.process(&mut d);
            f.push((n, d));
        }
    }
    combine_rows(p, &f, ys, nx, C::new(0.0, omega_rad_s))
}

/// The plate's mobility over `xs × ys` at one angular frequency, exact in m
/// (docs/model.md §6), row-major `[l * N_x + j]`, m/(N s).
pub fn surface_exact(
    p: &PlateParams,
    n_max: usize,
    basis: Basis,
    drive: PlatePoint,
    xs: &[f64],
    ys: &[f64],
    omega_rad_s: f64,
) -> Result<Vec<C>> {
    let mut f = Vec::new();
    exact::plate_order_lines(
        p,
        n_max,
        basis,
        drive,
        xs,
        omega_rad_s,
        &|_| true,
        &mut |n, line| f.push((n, line.to_vec())),
    )?;
    Ok(combine_rows(p, &f, ys, xs.len(), C::new(0.0, omega_rad_s)))
}

/// The turning plate's mobility over `x_j = j l_x / N_x` × `ys` at one
/// angular frequency, in the ground frame: per transverse order one FFT of
/// its signed-order coefficients ([`rolling_plate_coefficients`]), row-major
/// `[l * N_x + j]`, m/(N s).
pub fn surface_rolling(
    p: &PlateParams,
    trunc: Truncation,
    drive: PlatePoint,
    rot: Rotation,
    synth: &LineSynth,
    ys: &[f64],
    omega_rad_s: f64,
) -> Vec<C> {
    let rows = rolling_plate_coefficients(p, trunc, drive, None, rot, omega_rad_s);
    let f: Vec<(usize, Vec<C>)> = rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r.iter().any(|v| *v != C::new(0.0, 0.0)))
        // The line with the sensor's reading per order: combine_rows adds
        // no factor.
        .map(|(i, r)| (i + 1, synth.signed_line(r, omega_rad_s, rot.convective())))
        .collect();
    combine_rows(p, &f, ys, synth.nx, C::new(1.0, 0.0))
}

/// `Y(x_j, y_l) = factor Σ_n F_n(x_j) sin(k_n y_l)` from the per-order
/// lines `(n, F_n)`, row-major `[l * N_x + j]` (the factor `iω`, or 1 for
/// lines that carry their reading).
fn combine_rows(
    p: &PlateParams,
    f: &[(usize, Vec<C>)],
    ys: &[f64],
    nx: usize,
    factor: C,
) -> Vec<C> {
    let mut out = vec![C::new(0.0, 0.0); ys.len() * nx];
    for (l, &y) in ys.iter().enumerate() {
        let row = &mut out[l * nx..(l + 1) * nx];
        for (n, fi) in f {
            let s = sin_pi(*n as f64 * (y / p.ly_m));
            if s == 0.0 {
                continue;
            }
            for (o, v) in row.iter_mut().zip(fi) {
                *o += v * s;
            }
        }
        row.iter_mut().for_each(|v| *v *= factor);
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
