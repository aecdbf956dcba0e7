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

mod jacobian;
mod plate;
mod target;

pub use jacobian::mode_of;
pub use plate::{
    plate_frf, plate_truncation, plate_truncation_error, FAR_NODES, FAR_ORDER, MAX_PLATE_N,
};
pub use target::{FrfTarget, ModalTarget, Noise, Weights};

use jacobian::{dlambda, dy_dq, group_key, groups};
use plate::plate_split;
use target::{check_table, frf_part};

use super::space::{self, Free};
use crate::error::{self, Result};
use crate::io::measured::MeasuredMode;
use crate::model::freq_and_loss;
use crate::problem::{Model, Order};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64 as C;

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
