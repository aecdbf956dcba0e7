//! The residuals of the two targets and their Jacobians.
//!
//! **Modal table.** Each measured row `i` (natural frequency `f_i`, loss
//! factor `η_i`) is compared with one model mode (docs/model.md §8): for the
//! ring the flexural mode of order n (n ≥ 1) or the breathing mode (n = 0),
//! for the plate the mode (m, n) with n the row's transverse order (1 when
//! the table has none). Both rows of a split doublet compare with the one
//! model mode (the model's degenerate pair). With `Λ` the mode's eigenvalue,
//! `f = √(Re Λ)/2π` and `η = Im Λ / Re Λ`, two residuals per row:
//!
//! ```text
//! r_f = √w (f − f_i) / (f_i σ_f)        relative frequency error, σ_f = 1 % by default
//! r_η = √w (η − η_i) / σ_η              absolute loss-factor error, σ_η = 0.01 (one point)
//! ```
//!
//! Their Jacobian is analytic. The stiffness is linear in the complex terms
//! `X* = X (1 + iη_X)`, so `∂Λ/∂X* = vᵀ (∂S/∂X*) v / ρh` for the ring
//! (`S v = λ v`, `vᵀ v = 1`, complex symmetric) and `∂S_mn/∂X* / ρh` for the
//! plate, `∂S/∂X*` being the stiffness of the model with that term alone at
//! one ([`super::space::unit`]); then `∂Λ/∂ln X = X* ∂Λ/∂X*`,
//! `∂Λ/∂η_X = iX ∂Λ/∂X*` and `∂Λ/∂ln ρh = −Λ`.
//!
//! **FRF.** Per kept bin `k` of the band, with `Y` the model's mobility,
//! exact in the circumferential order (the plate with transverse orders
//! `1..=N`), two residuals, the real and imaginary parts of
//!
//! ```text
//! √w_k ln(Y / Y_meas) / σ_Y,        Re: log magnitude, Im: phase (rad)
//! ```
//!
//! The log of the ratio, not of each, keeps the phase free of wrapping. The
//! band weight `w_k` is the bin's width on a log-frequency axis
//! (`(ln f_{k+1} − ln f_{k−1}) / 2`, one-sided at the ends), divided by the
//! mean width, so that each band counts by its width on a log axis and not
//! by its number of bins. The Jacobian is a central difference per complex
//! term: `Y` depends on `X` and `η_X` only through `X*`, so one difference
//! `D = ∂Y/∂X` (step `10⁻⁵ X`) gives `∂Y/∂ln X = X D` and
//! `∂Y/∂η_X = iX D / (1 + iη_X)`.
//!
//! The weights `w` (a target's `--weight`, times the band weight for an FRF)
//! are also what the noise model scales: residual `k` has variance `c² w_k`
//! when each measured quantity has noise `c σ`.

use super::space::{self, Free, Role};
use crate::error::{self, Result};
use crate::io::measured::MeasuredMode;
use crate::model::{freq_and_loss, ring};
use crate::problem::{Model, Order};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64 as C;
use rayon::prelude::*;
use std::f64::consts::PI;

/// A measured modal table.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalTarget {
    /// The rows (see [`crate::io::measured::read_modal_table`]).
    pub modes: Vec<MeasuredMode>,
    /// The file, for messages and reports.
    pub source: String,
}

/// A measured frequency response.
#[derive(Debug, Clone, PartialEq)]
pub struct FrfTarget {
    /// Frequencies, Hz, strictly increasing.
    pub freqs_hz: Vec<f64>,
    /// Mobility, m/(N s), `e^{+iωt}`.
    pub mobility: Vec<C>,
    /// Bins to keep (a coherence mask); `None`: all.
    pub keep: Option<Vec<bool>>,
    /// The band fitted, Hz, inclusive; `None`: every bin above 0 Hz.
    pub band_hz: Option<(f64, f64)>,
    /// The file and what was read, for messages and reports.
    pub source: String,
}

impl FrfTarget {
    /// A measured FRF as a target, fitted over `fmin_hz..=fmax_hz`: with
    /// neither given every bin above 0 Hz; with one, the other is the
    /// measurement's first bin above 0 Hz or its last bin.
    pub fn new(
        freqs_hz: Vec<f64>,
        mobility: Vec<C>,
        keep: Option<Vec<bool>>,
        fmin_hz: Option<f64>,
        fmax_hz: Option<f64>,
        source: String,
    ) -> Self {
        let band_hz = match (fmin_hz, fmax_hz) {
            (None, None) => None,
            (lo, hi) => Some((
                lo.unwrap_or_else(|| {
                    freqs_hz
                        .iter()
                        .copied()
                        .find(|f| *f > 0.0)
                        .unwrap_or(f64::MIN_POSITIVE)
                }),
                hi.unwrap_or_else(|| freqs_hz.last().copied().unwrap_or(f64::INFINITY)),
            )),
        };
        FrfTarget {
            freqs_hz,
            mobility,
            keep,
            band_hz,
            source,
        }
    }
}

/// The residual scales, and whether they are the measurement's known noise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Noise {
    /// Natural frequencies: relative scale σ_f (0.01 = 1 %).
    pub freq_rel: f64,
    /// Loss factors: absolute scale σ_η (0.01 = one percentage point).
    pub loss_abs: f64,
    /// FRF: scale σ_Y of `ln|Y|` and of the phase in rad, per bin.
    pub frf_log: f64,
    /// The scales are the measurement's known standard deviations: the
    /// covariance takes them as they are instead of estimating σ from the
    /// residuals.
    pub known: bool,
}

impl Default for Noise {
    fn default() -> Self {
        Self {
            freq_rel: 0.01,
            loss_abs: 0.01,
            frf_log: 0.05,
            known: false,
        }
    }
}

/// The relative weights of the two targets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weights {
    /// Every modal residual's weight.
    pub modes: f64,
    /// The FRF residuals' weight (times the band weights).
    pub frf: f64,
}

impl Default for Weights {
    fn default() -> Self {
        Self {
            modes: 1.0,
            frf: 1.0,
        }
    }
}

#[derive(Debug, Clone)]
struct ModesPart {
    rows: Vec<MeasuredMode>,
    w: f64,
    sigma_f: f64,
    sigma_eta: f64,
}

/// The FRF part of an objective: the kept bins of the band.
#[derive(Debug, Clone)]
pub struct FrfPart {
    /// Frequencies of the kept bins, Hz.
    pub freqs_hz: Vec<f64>,
    /// Angular frequencies, rad/s.
    pub omegas: Vec<f64>,
    /// Measured mobility, m/(N s).
    pub measured: Vec<C>,
    /// Weight per bin (band weight times the target weight).
    pub w: Vec<f64>,
    /// σ_Y.
    pub sigma: f64,
}

/// What one evaluation gives.
#[derive(Debug, Clone)]
pub struct Eval {
    /// Residuals: two per modal row, then two per FRF bin.
    pub r: DVector<f64>,
    /// `∂r/∂q` (fit scale), when asked for.
    pub j: Option<DMatrix<f64>>,
    /// Model eigenvalue per modal row, rad²/s².
    pub lambdas: Vec<C>,
    /// Model mobility per FRF bin, m/(N s).
    pub y: Vec<C>,
}

/// One model's residuals against its targets, as a function of the free
/// parameters on their fit scales.
#[derive(Debug, Clone)]
pub struct Objective {
    /// The model; its non-free parameters are held.
    pub template: Model,
    /// The free parameters.
    pub free: Vec<Free>,
    modes: Option<ModesPart>,
    /// The FRF part.
    pub frf: Option<FrfPart>,
    /// The plate's FRF with its far transverse orders interpolated
    /// ([`plate_frf`]); `false`: every order summed at every bin.
    pub fast: bool,
}

fn bad_number(x: f64) -> bool {
    !x.is_finite()
}

impl Objective {
    /// Builds the objective, checking the targets against the model: an
    /// empty table, an order the model lacks, a value that is not finite, a
    /// band without bins are errors naming the file and line or band. The
    /// plate's FRF is summed exactly in m with the template's `n_max`.
    pub fn new(
        template: Model,
        free: Vec<Free>,
        modal: Option<&ModalTarget>,
        frf: Option<&FrfTarget>,
        noise: Noise,
        weights: Weights,
    ) -> Result<Self> {
        if modal.is_none() && frf.is_none() {
            return Err(error::invalid(
                "fit.target",
                "none",
                "needs a measured modal table, a measured frf or both",
            ));
        }
        if free.is_empty() {
            return Err(error::invalid(
                "fit.free",
                "(empty)",
                &format!("names no parameter of the {}", template.name()),
            ));
        }
        // Scales and weights within ranges that keep every residual and
        // its square far inside f64 (a scale of 1e-300 would overflow the
        // cost, and the failure would be blamed on the iterations).
        for (what, v, lo, hi, unit) in [
            (
                "fit.sigma_freq",
                noise.freq_rel,
                1e-8,
                1.0,
                "(relative: 1e-6 % to 100 %)",
            ),
            (
                "fit.sigma_loss",
                noise.loss_abs,
                1e-8,
                1.0,
                "(loss factor: 1e-6 to 100 points)",
            ),
            (
                "fit.sigma_frf",
                noise.frf_log,
                1e-8,
                10.0,
                "(ln|Y| and rad)",
            ),
            ("fit.weight_modes", weights.modes, 1e-6, 1e6, ""),
            ("fit.weight_frf", weights.frf, 1e-6, 1e6, ""),
        ] {
            error::positive(what, v)?;
            if !(lo..=hi).contains(&v) {
                return Err(error::invalid(
                    what,
                    error::num(v),
                    &format!(
                        "must lie in [{}, {}] {unit}",
                        error::num(lo),
                        error::num(hi)
                    ),
                ));
            }
        }
        let mut template = template;
        match &mut template {
            Model::Plate(p) => p.m_max = Order::Exact,
            Model::Ring(r) => r.n_max = Order::Exact,
        }
        let modes = match modal {
            Some(t) => Some(ModesPart {
                rows: check_table(&template, t)?,
                w: weights.modes,
                sigma_f: noise.freq_rel,
                sigma_eta: noise.loss_abs,
            }),
            None => None,
        };
        let frf = match frf {
            Some(t) => Some(frf_part(t, weights.frf, noise.frf_log)?),
            None => None,
        };
        Ok(Self {
            template,
            free,
            modes,
            frf,
            fast: true,
        })
    }

    /// The measured rows compared.
    pub fn rows(&self) -> &[MeasuredMode] {
        self.modes.as_ref().map_or(&[], |m| &m.rows)
    }

    /// Number of residuals.
    pub fn len(&self) -> usize {
        2 * (self.rows().len() + self.frf.as_ref().map_or(0, |f| f.freqs_hz.len()))
    }

    /// True when there is no residual (never, for a built objective).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The weight of each residual: its variance under the noise model is
    /// `c² w`.
    pub fn weights(&self) -> Vec<f64> {
        let mut w = Vec::with_capacity(self.len());
        if let Some(m) = &self.modes {
            w.extend(std::iter::repeat_n(m.w, 2 * m.rows.len()));
        }
        if let Some(f) = &self.frf {
            for &wk in &f.w {
                w.extend([wk, wk]);
            }
        }
        w
    }

    /// The model at fit-scale values `q`.
    pub fn model_at(&self, q: &[f64]) -> Model {
        let mut m = self.template;
        for (f, &qi) in self.free.iter().zip(q) {
            space::set(&mut m, f.info.key, f.from_q(qi));
        }
        m
    }

    /// The fit-scale values of a model's free parameters.
    pub fn q_of(&self, model: &Model) -> Vec<f64> {
        self.free
            .iter()
            .map(|f| f.to_q(space::get(model, f.info.key)))
            .collect()
    }

    /// The same objective with free parameter `i` held at fit-scale value
    /// `q_i` (a point of its profile): the others stay free.
    pub fn fixing(&self, i: usize, q_i: f64) -> Self {
        let mut o = self.clone();
        let f = o.free.remove(i);
        space::set(&mut o.template, f.info.key, f.from_q(q_i));
        o
    }

    /// The same objective with the plate's FRF summed over transverse
    /// orders `1..=n_max`.
    pub fn with_plate_n_max(&self, n_max: usize) -> Self {
        let mut o = self.clone();
        if let Model::Plate(p) = &mut o.template {
            p.n_max = n_max;
        }
        o
    }

    /// Residuals (and, with `jacobian`, their derivatives in `q`) at `q`.
    /// An error where the model cannot be evaluated (a mode that is not
    /// finite or has `Re Λ ≤ 0`, an undamped resonance on a bin).
    pub fn eval(&self, q: &[f64], jacobian: bool) -> Result<Eval> {
        let model = self.model_at(q);
        let (n, p) = (self.len(), self.free.len());
        let mut r = DVector::zeros(n);
        let mut j = jacobian.then(|| DMatrix::zeros(n, p));
        let mut lambdas = Vec::new();
        let mut row0 = 0;
        if let Some(m) = &self.modes {
            for (i, meas) in m.rows.iter().enumerate() {
                let (lambda, vector) = mode_of(&model, meas);
                let (f, eta) = freq_and_loss(lambda);
                if !(lambda.re > 0.0 && lambda.re.is_finite() && lambda.im.is_finite()) {
                    return Err(error::invalid(
                        &format!("{} mode of row {}", model.name(), meas.line),
                        format!("Lambda = {lambda}"),
                        "has no positive finite natural frequency at these parameters",
                    ));
                }
                let sw = m.w.sqrt();
                let kf = sw / (meas.freq_hz * m.sigma_f);
                let ke = sw / m.sigma_eta;
                r[2 * i] = kf * (f - meas.freq_hz);
                r[2 * i + 1] = ke * (eta - meas.loss_factor);
                if let Some(j) = j.as_mut() {
                    for (c, free) in self.free.iter().enumerate() {
                        let dl = dlambda(&model, meas, lambda, vector, free);
                        j[(2 * i, c)] = kf * f * dl.re / (2.0 * lambda.re);
                        j[(2 * i + 1, c)] = ke * (dl.im - eta * dl.re) / lambda.re;
                    }
                }
                lambdas.push(lambda);
            }
            row0 = 2 * m.rows.len();
        }
        let mut y = Vec::new();
        if let Some(fp) = &self.frf {
            let split = plate_split(&model, &fp.omegas);
            y = self.frf_values(&model, &fp.omegas, split)?;
            let groups = if jacobian {
                groups(&model, &self.free)
            } else {
                Vec::new()
            };
            // ∂Y/∂X per group, by central differences over every bin.
            let mut d: Vec<Vec<C>> = Vec::with_capacity(groups.len());
            for g in &groups {
                if g.x == 0.0 {
                    d.push(vec![C::new(0.0, 0.0); y.len()]);
                    continue;
                }
                let yp = self.frf_values(&g.plus, &fp.omegas, split)?;
                let ym = self.frf_values(&g.minus, &fp.omegas, split)?;
                d.push(
                    yp.iter()
                        .zip(&ym)
                        .map(|(a, b)| (a - b) / (2.0 * g.h))
                        .collect(),
                );
            }
            let group_of: Vec<usize> = self
                .free
                .iter()
                .map(|f| {
                    groups
                        .iter()
                        .position(|g| g.key == group_key(f))
                        .unwrap_or(0)
                })
                .collect();
            for (k, yk) in y.iter().enumerate() {
                let rho = (yk / fp.measured[k]).ln();
                let s = fp.w[k].sqrt() / fp.sigma;
                r[row0 + 2 * k] = s * rho.re;
                r[row0 + 2 * k + 1] = s * rho.im;
                if let Some(j) = j.as_mut() {
                    for (c, free) in self.free.iter().enumerate() {
                        let dy = dy_dq(&model, free, d[group_of[c]][k]) / yk;
                        j[(row0 + 2 * k, c)] = s * dy.re;
                        j[(row0 + 2 * k + 1, c)] = s * dy.im;
                    }
                }
            }
        }
        if let Some(i) = r.iter().position(|v| bad_number(*v)) {
            return Err(error::invalid(
                &format!("{} residual {i}", model.name()),
                r[i],
                "is not finite at these parameters",
            ));
        }
        Ok(Eval { r, j, lambdas, y })
    }
}

impl Objective {
    /// The model's mobility at every bin: the ring exact in n, the plate
    /// exact in m with orders `1..=n_max` ([`plate_frf`] when `fast`, with
    /// its far orders from `split` on interpolated).
    fn frf_values(&self, model: &Model, omegas: &[f64], split: Option<usize>) -> Result<Vec<C>> {
        match (model, split) {
            (Model::Plate(p), Some(n_split)) if self.fast => plate_frf(p, omegas, n_split),
            _ => model.closed_mobilities(omegas, &|_| {}),
        }
    }
}

/// Far transverse orders: those whose cut-on lies above this multiple of
/// the band's top frequency are interpolated.
pub const FAR_ORDER: f64 = 2.0;

/// Chebyshev nodes (in ω²) of the far orders' interpolation.
pub const FAR_NODES: usize = 10;

/// The first transverse order of the plate whose cut-on lies above
/// [`FAR_ORDER`] times the band's top (`None`: no such order within
/// `n_max`, or not a plate).
fn plate_split(model: &Model, omegas: &[f64]) -> Option<usize> {
    let Model::Plate(p) = model else {
        return None;
    };
    if p.n_tol.is_some() {
        // Converged: the orders are chosen per bin, not split.
        return None;
    }
    let top = omegas.iter().copied().fold(0.0, f64::max);
    (1..=p.n_max).find(|&n| p.params.cut_on_rad_s(n) > FAR_ORDER * top)
}

/// The plate's mobility at every bin, exact in m with transverse orders
/// `1..=n_max`: the orders below `n_split` summed at every bin, the far
/// ones (cut-on above twice the band's top, so that every pole of theirs
/// lies beyond `4 ω_max²`) as a flexibility `F(ω²)` interpolated on
/// [`FAR_NODES`] Chebyshev nodes over `[ω_min², ω_max²]` (barycentric form;
/// the nearest singularity at seven half-widths, an error near `14^-10`
/// relative to the far orders' part) and multiplied by `iω`.
pub fn plate_frf(
    p: &crate::problem::PlateProblem,
    omegas: &[f64],
    n_split: usize,
) -> Result<Vec<C>> {
    use crate::model::exact::plate_mobility_orders;
    let model = Model::Plate(*p);
    let near = plate_orders(&model, omegas, 1..=n_split.saturating_sub(1))?;
    let far = |w: f64| -> Result<C> {
        plate_mobility_orders(&p.params, n_split..=p.n_max, p.basis, p.drive, p.resp, w)
    };
    let (lo, hi) = omegas
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), &w| (a.min(w), b.max(w)));
    if n_split > p.n_max || omegas.len() <= FAR_NODES || !(hi > lo && lo > 0.0) {
        let far = plate_orders(&model, omegas, n_split..=p.n_max)?;
        return Ok(near.iter().zip(far).map(|(a, b)| a + b).collect());
    }
    let (a, b) = (lo * lo, hi * hi);
    let k = FAR_NODES;
    let theta: Vec<f64> = (0..k)
        .map(|j| (2 * j + 1) as f64 * PI / (2 * k) as f64)
        .collect();
    let nodes: Vec<f64> = theta
        .iter()
        .map(|t| 0.5 * (a + b) + 0.5 * (b - a) * t.cos())
        .collect();
    let weights: Vec<f64> = theta
        .iter()
        .enumerate()
        .map(|(j, t)| if j % 2 == 0 { t.sin() } else { -t.sin() })
        .collect();
    let flex: Vec<C> = nodes
        .par_iter()
        .map(|&x| {
            let w = x.sqrt();
            far(w).map(|y| y / C::new(0.0, w))
        })
        .collect::<Result<_>>()?;
    omegas
        .par_iter()
        .zip(&near)
        .map(|(&w, near)| {
            let x = w * w;
            let (mut num, mut den) = (C::new(0.0, 0.0), 0.0);
            let mut exact = None;
            for j in 0..k {
                let d = x - nodes[j];
                if d == 0.0 {
                    exact = Some(flex[j]);
                    break;
                }
                num += flex[j] * (weights[j] / d);
                den += weights[j] / d;
            }
            let f = exact.unwrap_or(num / den);
            Ok(near + C::new(0.0, w) * f)
        })
        .collect()
}

/// Checks a modal table against the model: not empty, finite values, only
/// orders the model has.
fn check_table(model: &Model, t: &ModalTarget) -> Result<Vec<MeasuredMode>> {
    if t.modes.is_empty() {
        return Err(error::file(
            &t.source,
            None,
            "the modal table holds no mode",
        ));
    }
    for m in &t.modes {
        let at = |why: String| error::file(&t.source, Some(m.line), why);
        if bad_number(m.freq_hz) || m.freq_hz <= 0.0 {
            return Err(at(format!(
                "freq_hz {} is not a finite frequency above 0",
                m.freq_hz
            )));
        }
        if bad_number(m.loss_factor) || m.loss_factor < 0.0 {
            return Err(at(format!(
                "loss factor {} is not a finite number >= 0",
                m.loss_factor
            )));
        }
        match model {
            Model::Ring(_) if m.trans_order != 1 => {
                return Err(at(format!(
                "mode ({}, {}): the ring has transverse order 1 only (no motion across the tread)",
                m.circ_order, m.trans_order
            )))
            }
            Model::Plate(_) if m.trans_order == 0 => {
                return Err(at(format!(
                    "mode ({}, 0): the plate's transverse orders start at 1",
                    m.circ_order
                )))
            }
            _ => {}
        }
    }
    Ok(t.modes.clone())
}

/// The kept bins of the band with their weights.
fn frf_part(t: &FrfTarget, weight: f64, sigma: f64) -> Result<FrfPart> {
    let n = t.freqs_hz.len();
    if t.mobility.len() != n || t.keep.as_ref().is_some_and(|k| k.len() != n) {
        return Err(error::file(
            &t.source,
            None,
            "frequencies, mobility and mask differ in length",
        ));
    }
    if n == 0 {
        return Err(error::file(
            &t.source,
            None,
            "the measured frf holds no bin",
        ));
    }
    for (k, (&f, y)) in t.freqs_hz.iter().zip(&t.mobility).enumerate() {
        if bad_number(f) || bad_number(y.re) || bad_number(y.im) {
            return Err(error::file(
                &t.source,
                None,
                format!("bin {k} ({f} Hz): mobility {y} is not finite"),
            ));
        }
        if k > 0 && f <= t.freqs_hz[k - 1] {
            return Err(error::file(
                &t.source,
                None,
                format!("bin {k} ({f} Hz): frequencies must increase"),
            ));
        }
    }
    let (lo, hi) = match t.band_hz {
        Some((lo, hi)) => {
            if !(lo.is_finite() && lo > 0.0) {
                return Err(error::invalid(
                    "fit.fmin_hz",
                    lo,
                    "must be a finite frequency above 0 (the bins are weighted on a log axis)",
                ));
            }
            if !(hi.is_finite() && hi > lo) {
                return Err(error::invalid(
                    "fit.fmax_hz",
                    hi,
                    &format!("must be finite and above fmin_hz = {lo}"),
                ));
            }
            (lo, hi)
        }
        None => (f64::MIN_POSITIVE, f64::INFINITY),
    };
    let band: Vec<usize> = (0..n)
        .filter(|&k| t.freqs_hz[k] > 0.0 && t.freqs_hz[k] >= lo && t.freqs_hz[k] <= hi)
        .collect();
    if band.is_empty() {
        return Err(error::file(
            &t.source,
            None,
            format!(
                "no measured bin lies in the band {}..{} Hz (the file holds {}..{} Hz)",
                error::num(lo),
                error::num(hi),
                t.freqs_hz[0],
                t.freqs_hz[n - 1]
            ),
        ));
    }
    let ln: Vec<f64> = band.iter().map(|&k| t.freqs_hz[k].ln()).collect();
    let width: Vec<f64> = (0..band.len())
        .map(|i| match (i.checked_sub(1), ln.get(i + 1)) {
            (Some(a), Some(&b)) => 0.5 * (b - ln[a]),
            (None, Some(&b)) => b - ln[i],
            (Some(a), None) => ln[i] - ln[a],
            (None, None) => 1.0,
        })
        .collect();
    let kept: Vec<(usize, f64)> = band
        .iter()
        .zip(&width)
        .filter(|(&k, _)| t.keep.as_ref().is_none_or(|m| m[k]))
        .map(|(&k, &w)| (k, w))
        .collect();
    if kept.is_empty() {
        return Err(error::file(
            &t.source,
            None,
            format!(
                "every bin of the band {}..{} Hz is masked (coherence below the threshold)",
                t.freqs_hz[band[0]],
                t.freqs_hz[band[band.len() - 1]]
            ),
        ));
    }
    if let Some(&(k, _)) = kept.iter().find(|(k, _)| t.mobility[*k].norm() == 0.0) {
        return Err(error::file(
            &t.source,
            None,
            format!(
                "bin {k} ({} Hz): the measured mobility is 0, and its log ratio has no value",
                t.freqs_hz[k]
            ),
        ));
    }
    let mean = kept.iter().map(|(_, w)| w).sum::<f64>() / kept.len() as f64;
    Ok(FrfPart {
        freqs_hz: kept.iter().map(|(k, _)| t.freqs_hz[*k]).collect(),
        omegas: kept
            .iter()
            .map(|(k, _)| 2.0 * PI * t.freqs_hz[*k])
            .collect(),
        measured: kept.iter().map(|(k, _)| t.mobility[*k]).collect(),
        w: kept.iter().map(|(_, w)| weight * w / mean).collect(),
        sigma,
    })
}

/// The model mode a measured row compares with: its eigenvalue and, for
/// the ring, its eigenvector.
pub fn mode_of(model: &Model, m: &MeasuredMode) -> (C, Option<[C; 2]>) {
    model.mode_at(m.circ_order, m.trans_order)
}

/// `∂Λ/∂X*` of the stiffness `key` for the mode of row `m`.
fn dlambda_dstiffness(model: &Model, m: &MeasuredMode, vector: Option<[C; 2]>, key: &str) -> C {
    match space::unit(model, key) {
        Model::Ring(u) => {
            let [s11, s12, s22] = ring::stiffness(&u.params, u.form, m.circ_order);
            let [v0, v1] = vector.unwrap_or([C::new(1.0, 0.0), C::new(0.0, 0.0)]);
            (v0 * v0 * s11 + v0 * v1 * s12 * 2.0 + v1 * v1 * s22) / u.params.rho_h_kg_m2
        }
        Model::Plate(u) => {
            let p = u.params;
            p.stiffness(p.k_m(m.circ_order), p.k_n(m.trans_order)) / p.rho_h_kg_m2
        }
    }
}

/// `∂Λ/∂q` of one free parameter (its fit scale) for the mode of row `m`.
fn dlambda(model: &Model, m: &MeasuredMode, lambda: C, vector: Option<[C; 2]>, free: &Free) -> C {
    match free.info.role {
        Role::Stiffness { loss } => {
            let x = space::get(model, free.info.key);
            let eta = space::get(model, loss);
            C::new(x, x * eta) * dlambda_dstiffness(model, m, vector, free.info.key)
        }
        Role::Loss { of } => {
            let x = space::get(model, of);
            C::new(0.0, x) * dlambda_dstiffness(model, m, vector, of)
        }
        Role::Mass => -lambda,
        Role::Geometry => C::new(0.0, 0.0),
    }
}

/// A complex term whose value is differenced for the FRF Jacobian: the
/// models at `X (1 ± h)`.
struct Group {
    key: &'static str,
    x: f64,
    h: f64,
    plus: Model,
    minus: Model,
}

/// Relative step of the central differences.
const STEP: f64 = 1e-5;

fn group_key(f: &Free) -> &'static str {
    match f.info.role {
        Role::Loss { of } => of,
        _ => f.info.key,
    }
}

fn groups(model: &Model, free: &[Free]) -> Vec<Group> {
    let mut out: Vec<Group> = Vec::new();
    for f in free {
        let key = group_key(f);
        if out.iter().any(|g| g.key == key) {
            continue;
        }
        let x = space::get(model, key);
        let (mut plus, mut minus) = (*model, *model);
        space::set(&mut plus, key, x * (1.0 + STEP));
        space::set(&mut minus, key, x * (1.0 - STEP));
        out.push(Group {
            key,
            x,
            h: STEP * x,
            plus,
            minus,
        });
    }
    out
}

/// `∂Y/∂q` of one free parameter from its group's `∂Y/∂X`.
fn dy_dq(model: &Model, free: &Free, d: C) -> C {
    match free.info.role {
        Role::Stiffness { .. } | Role::Mass => d * space::get(model, free.info.key),
        Role::Loss { of } => {
            let x = space::get(model, of);
            let eta = space::get(model, free.info.key);
            C::new(0.0, x) * d / C::new(1.0, eta)
        }
        Role::Geometry => C::new(0.0, 0.0),
    }
}

/// The plate's mobility per bin from transverse orders `orders`, exact in m
/// (zero for an empty range).
fn plate_orders(
    model: &Model,
    omegas: &[f64],
    orders: std::ops::RangeInclusive<usize>,
) -> Result<Vec<C>> {
    let Model::Plate(p) = model else {
        return Ok(vec![C::new(0.0, 0.0); omegas.len()]);
    };
    crate::sweep::cpu::map_blocks(omegas, &|_| {}, |ws| {
        crate::model::exact::plate_mobilities_orders(
            &p.params,
            orders.clone(),
            p.basis,
            p.drive,
            p.resp,
            ws,
        )
    })
}

/// The largest transverse truncation [`plate_truncation`] tries.
pub const MAX_PLATE_N: usize = 4096;

/// The estimated error of the plate's FRF with transverse orders `1..=n`:
/// a third of the change over the last doubling (the tail falls like
/// `1/N²`, docs/model.md §6), as the largest relative error over the bins.
/// Returns the mobility with `n` orders as well.
pub fn plate_truncation_error(model: &Model, omegas: &[f64], n: usize) -> Result<(f64, Vec<C>)> {
    let half = n / 2;
    let low = plate_orders(model, omegas, 1..=half)?;
    let tail = plate_orders(model, omegas, half + 1..=n)?;
    let err = low
        .iter()
        .zip(&tail)
        .map(|(a, d)| d.norm() / (3.0 * (a + d).norm()))
        .fold(0.0, f64::max);
    Ok((err, low.iter().zip(&tail).map(|(a, d)| a + d).collect()))
}

/// The smallest transverse truncation `N = 4, 8, 16, …` (at most
/// [`MAX_PLATE_N`]) whose estimated relative error is at most `target` on
/// every bin; with that error. Each doubling evaluates only the orders it
/// adds.
pub fn plate_truncation(model: &Model, omegas: &[f64], target: f64) -> Result<(usize, f64)> {
    let mut sum = plate_orders(model, omegas, 1..=2)?;
    let mut n = 2;
    loop {
        let tail = plate_orders(model, omegas, n + 1..=2 * n)?;
        let err = sum
            .iter()
            .zip(&tail)
            .map(|(a, d)| d.norm() / (3.0 * (a + d).norm()))
            .fold(0.0, f64::max);
        n *= 2;
        sum.iter_mut().zip(&tail).for_each(|(a, d)| *a += d);
        if err <= target || n >= MAX_PLATE_N {
            return Ok((n, err));
        }
    }
}
