//! Model updating (docs/model.md §8): the ring's or the plate's parameters
//! fitted to a measured modal table, a measured FRF, or both, with honest
//! uncertainty.
//!
//! A fit minimises `Σ_k r_k²` over the free parameters, each on its fit
//! scale (`ln p` for stiffnesses and the mass, the value for loss factors)
//! inside its bounds ([`space`]). The residuals ([`objective`]) are the
//! relative frequency error over `σ_f` and the loss-factor error over `σ_η`
//! per measured mode, and `ln(Y_model / Y_meas) / σ_Y` per FRF bin (real
//! and imaginary parts) with each bin weighted by its width on a log axis.
//! Levenberg–Marquardt runs from the given start and from screened
//! low-discrepancy starts ([`solve`]); at the best optimum the covariance
//! `σ² (JᵀJ)⁻¹` (its sandwich form for unequal weights) gives standard
//! errors, Wald 95 % intervals and correlations ([`stats`]); profile
//! likelihoods give the 95 % intervals that a nonlinear, bounded problem
//! has ([`profile`]); and one stated rule ([`verdict`]) reads each
//! parameter's interval as identified, poorly determined or not identified,
//! flagging correlations beyond ±0.99 and values on a bound besides. Where
//! single parameters are not identified, the report names the combinations
//! the data do pin down.
//!
//! The plate's FRF is summed exactly in m ([`crate::model::exact`]) over
//! transverse orders `1..=N`, with N doubled until its estimated error is a
//! tenth of the FRF noise scale, and checked again at the optimum.
//!
//! This module speaks in parameter-file keys (`ring.d_nm`, `fit.max_iter`),
//! never in command-line flags.

pub mod objective;
pub mod profile;
pub mod report;
pub mod solve;
pub mod space;
pub mod stats;
pub mod verdict;

pub use crate::params::fit::FitConfig;
pub use objective::{mode_of, FrfTarget, ModalTarget, Noise, Objective, Weights};
pub use profile::{Limit, Profile};
pub use space::{default_free, Free, ParamInfo, Role, Scale};
pub use verdict::{Rule, Verdict};

use crate::error::{self, Result};
use crate::io::measured::MeasuredMode;
use crate::model::freq_and_loss;
use crate::problem::Model;
use nalgebra::DMatrix;
use num_complex::Complex64 as C;
use std::collections::BTreeMap;
use std::time::Instant;

/// The most LM runs a fit may ask for (`fit.starts`): each screens 32
/// points and runs up to `fit.max_iter` iterations.
pub const MAX_STARTS: usize = 10_000;

/// The most iterations a run may take (`fit.max_iter`).
pub const MAX_ITER: usize = 100_000;

/// What a fit reports while it runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Event {
    /// The plate's transverse truncation chosen for the FRF.
    Truncation {
        /// Model name.
        model: &'static str,
        /// Transverse orders `1..=n_max`.
        n_max: usize,
        /// Its estimated largest relative error.
        error: f64,
    },
    /// Screening candidate starts.
    Screening {
        /// Model name.
        model: &'static str,
        /// Points screened.
        points: usize,
    },
    /// An LM run begins.
    Start {
        /// Model name.
        model: &'static str,
        /// 1-based.
        index: usize,
        /// Number of runs.
        of: usize,
    },
    /// An LM iteration.
    Iteration {
        /// Model name.
        model: &'static str,
        /// 1-based run.
        start: usize,
        /// 1-based iteration.
        iteration: usize,
        /// `Σ r²` where it starts.
        cost: f64,
    },
}

/// One model's fit problem.
#[derive(Debug, Clone)]
pub struct FitSpec {
    /// The model at the start values; every parameter not free keeps its
    /// value. Its points, basis and pressure form are those of the FRF.
    pub model: Model,
    /// Free parameters by key; `None`: [`default_free`].
    pub free: Option<Vec<String>>,
    /// Bounds replacing the defaults, by key (`[fit.bounds]`).
    pub bounds: BTreeMap<String, [f64; 2]>,
    /// A measured modal table.
    pub modal: Option<ModalTarget>,
    /// A measured FRF.
    pub frf: Option<FrfTarget>,
    /// Residual scales and whether they are known noise.
    pub noise: Noise,
    /// Target weights.
    pub weights: Weights,
    /// The plate FRF's transverse truncation; `None`: chosen (see the
    /// module doc).
    pub plate_n_max: Option<usize>,
    /// LM runs (the given start and screened ones); `None`:
    /// [`default_starts`].
    pub starts: Option<usize>,
    /// Iterations (Jacobian evaluations) allowed per LM run.
    pub max_iter: usize,
    /// Profile-likelihood intervals ([`profile`]); `None`: on for a modal
    /// table alone (milliseconds), off with an FRF (each re-fit costs what
    /// a fit's iterations cost, seconds to minutes in all).
    pub profile: Option<bool>,
    /// The identifiability rule ([`verdict`]).
    pub rule: Rule,
}

impl FitSpec {
    /// A spec with defaults: free set, bounds, noise scales, weights, starts
    /// and 200 iterations.
    pub fn new(model: Model, modal: Option<ModalTarget>, frf: Option<FrfTarget>) -> Self {
        Self {
            model,
            free: None,
            bounds: BTreeMap::new(),
            modal,
            frf,
            noise: Noise::default(),
            weights: Weights::default(),
            plate_n_max: None,
            starts: None,
            max_iter: DEFAULT_MAX_ITER,
            profile: None,
            rule: Rule::default(),
        }
    }
}

/// Iterations per LM run by default.
pub const DEFAULT_MAX_ITER: usize = 200;

/// LM runs by default: 24 for a modal table alone (each costs microseconds
/// to milliseconds), 12 with an FRF.
pub fn default_starts(has_frf: bool) -> usize {
    if has_frf {
        12
    } else {
        24
    }
}

/// Points screened for `starts` runs.
fn screen_count(starts: usize, has_frf: bool) -> usize {
    if has_frf {
        (32 * starts).max(128)
    } else {
        (32 * starts).max(512)
    }
}

/// Which bound a parameter ended on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bound {
    /// The lower bound.
    Lower,
    /// The upper bound.
    Upper,
}

/// One fitted parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamFit {
    /// Catalogue entry.
    pub info: &'static ParamInfo,
    /// Bounds used, in its unit.
    pub bounds: [f64; 2],
    /// Start value.
    pub start: f64,
    /// Fitted value.
    pub value: f64,
    /// Standard error on the fit scale (`ln p` or `η`).
    pub se_q: f64,
    /// Standard error in the parameter's unit (`p · se_q` on a log scale).
    pub se: f64,
    /// Relative standard error (`se_q` on a log scale, `se / |η|` else).
    pub rel_se: f64,
    /// Wald 95 % interval (`± t` standard errors on the fit scale), in its
    /// unit, clipped to the bounds.
    pub ci95: [f64; 2],
    /// The Wald interval was clipped to a bound.
    pub ci_clipped: bool,
    /// Ended on a bound.
    pub at_bound: Option<Bound>,
    /// The profile and its 95 % interval, where profiles were computed.
    pub profile: Option<Profile>,
    /// The rule's verdict ([`verdict`]), from the profile interval (the
    /// Wald interval where there is none).
    pub verdict: Verdict,
    /// Why, in words.
    pub reason: String,
    /// What else a reader must know: a value on a bound, a correlation
    /// beyond ±0.99.
    pub flags: Vec<String>,
}

impl ParamFit {
    /// True when the rule's verdict is "identified".
    pub fn identified(&self) -> bool {
        self.verdict == Verdict::Identified
    }
}

/// One measured mode with the model's at the start and at the fit.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeFit {
    /// The measured row.
    pub measured: MeasuredMode,
    /// Start: natural frequency (Hz) and loss factor.
    pub start: (f64, f64),
    /// Fitted: natural frequency (Hz) and loss factor.
    pub fitted: (f64, f64),
}

impl ModeFit {
    /// Fitted frequency error, Hz.
    pub fn df_hz(&self) -> f64 {
        self.fitted.0 - self.measured.freq_hz
    }
    /// Fitted frequency error, %.
    pub fn df_pct(&self) -> f64 {
        100.0 * self.df_hz() / self.measured.freq_hz
    }
    /// Fitted loss-factor error, percentage points.
    pub fn deta_pts(&self) -> f64 {
        100.0 * (self.fitted.1 - self.measured.loss_factor)
    }
}

/// The FRF of the fit.
#[derive(Debug, Clone, PartialEq)]
pub struct FrfFit {
    /// Frequencies of the kept bins, Hz.
    pub freqs_hz: Vec<f64>,
    /// Measured mobility, m/(N s).
    pub measured: Vec<C>,
    /// Model at the start.
    pub start: Vec<C>,
    /// Model at the fit.
    pub fitted: Vec<C>,
    /// Weight per bin.
    pub weights: Vec<f64>,
    /// Plate: transverse orders `1..=n` and the estimated largest relative
    /// error of that truncation at the fitted parameters.
    pub plate_truncation: Option<(usize, f64)>,
    /// Plate: the largest relative difference, at the fitted parameters,
    /// between the mobility the optimiser used (far transverse orders
    /// interpolated, [`objective::plate_frf`]) and every order summed at
    /// every bin (what the report and the covariance use).
    pub far_orders_error: Option<f64>,
}

impl FrfFit {
    /// Level errors `20 log10 |Y/Y_meas|` (dB) and phase errors (degrees)
    /// per bin.
    pub fn errors(&self) -> Vec<(f64, f64)> {
        self.fitted
            .iter()
            .zip(&self.measured)
            .map(|(y, m)| {
                let l = (y / m).ln();
                (20.0 * l.re / std::f64::consts::LN_10, l.im.to_degrees())
            })
            .collect()
    }
}

/// A combination of parameters the data pin down.
#[derive(Debug, Clone, PartialEq)]
pub struct Combination {
    /// In words.
    pub text: String,
    /// Its value (1 for a normalised monomial).
    pub value: Option<f64>,
    /// Relative standard error.
    pub rel_se: f64,
}

/// One LM run, for the report.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// `Σ r²` at its start.
    pub start_cost: f64,
    /// `Σ r²` at its end.
    pub cost: f64,
    /// Iterations.
    pub iterations: usize,
    /// Converged.
    pub converged: bool,
    /// LM's reason for stopping.
    pub reason: String,
    /// Abandoned in another basin (see [`solve::PRUNE`]).
    pub abandoned: bool,
    /// Started from the given parameters.
    pub given: bool,
    /// A refinement from the best run with more transverse orders.
    pub refined: bool,
}

/// The result of one model's fit.
#[derive(Debug, Clone)]
pub struct FitResult {
    /// The model at the start.
    pub start: Model,
    /// The fitted model.
    pub fitted: Model,
    /// Free parameters.
    pub params: Vec<ParamFit>,
    /// Correlation matrix of the free parameters (fit scales).
    pub corr: DMatrix<f64>,
    /// Fit-scale covariance.
    pub cov: DMatrix<f64>,
    /// Warnings: every parameter not identified, and anything else a reader
    /// must know.
    pub warnings: Vec<String>,
    /// Combinations the data pin down where single parameters are not
    /// identified.
    pub combinations: Vec<Combination>,
    /// Measured modes with the model's.
    pub modes: Vec<ModeFit>,
    /// The FRF, when it was a target.
    pub frf: Option<FrfFit>,
    /// `Σ r²` at the given start.
    pub start_cost: f64,
    /// `Σ r²` at the fit.
    pub cost: f64,
    /// Number of residuals.
    pub residuals: usize,
    /// Residuals minus free parameters.
    pub dof: usize,
    /// The noise scale factor `c` (1: the scales; estimated or known).
    pub noise_factor: f64,
    /// `c` was estimated from the residuals.
    pub noise_estimated: bool,
    /// The residual scales and weights used.
    pub noise: Noise,
    /// Target weights.
    pub weights: Weights,
    /// The 95 % quantile used.
    pub t95: f64,
    /// The identifiability rule applied.
    pub rule: Rule,
    /// Profiles were computed (the verdicts read them; else the Wald
    /// intervals).
    pub profiled: bool,
    /// Re-fits of the profiles.
    pub profile_fits: usize,
    /// Wall time of the profiles, s (included in `seconds`).
    pub profile_seconds: f64,
    /// Every LM run, the given start first.
    pub runs: Vec<RunSummary>,
    /// Index of the winning run.
    pub best: usize,
    /// Points screened for starts.
    pub screened: usize,
    /// Wall time, s.
    pub seconds: f64,
}

impl FitResult {
    /// rms and max of the fitted frequency errors (%) and loss-factor errors
    /// (points): `(rms_f, max_f, rms_eta, max_eta)`.
    pub fn mode_errors(&self) -> (f64, f64, f64, f64) {
        mode_errors(&self.modes, |m| (m.df_pct(), m.deta_pts()))
    }

    /// The same at the start.
    pub fn start_mode_errors(&self) -> (f64, f64, f64, f64) {
        mode_errors(&self.modes, |m| {
            (
                100.0 * (m.start.0 - m.measured.freq_hz) / m.measured.freq_hz,
                100.0 * (m.start.1 - m.measured.loss_factor),
            )
        })
    }

    /// The free parameter `key`.
    pub fn param(&self, key: &str) -> Option<&ParamFit> {
        self.params.iter().find(|p| p.info.key == key)
    }
}

fn mode_errors(modes: &[ModeFit], e: impl Fn(&ModeFit) -> (f64, f64)) -> (f64, f64, f64, f64) {
    let n = modes.len().max(1) as f64;
    let (mut sf, mut mf, mut se, mut me) = (0.0, 0.0f64, 0.0, 0.0f64);
    for m in modes {
        let (df, de) = e(m);
        sf += df * df;
        se += de * de;
        mf = mf.max(df.abs());
        me = me.max(de.abs());
    }
    ((sf / n).sqrt(), mf, (se / n).sqrt(), me)
}

/// The free parameters of a spec, bounds resolved and start values checked.
pub fn resolve_free(spec: &FitSpec) -> Result<Vec<Free>> {
    let model = &spec.model;
    let keys: Vec<String> = match &spec.free {
        Some(k) => k.clone(),
        None => default_free(model, spec.frf.is_some())
            .into_iter()
            .map(String::from)
            .collect(),
    };
    let mut out: Vec<Free> = Vec::with_capacity(keys.len());
    for key in &keys {
        if out.iter().any(|f| f.info.key == key) {
            return Err(error::invalid("fit.free", key, "is named twice"));
        }
        let default = space::info(model, key).map_or([0.0, 1.0], |i| i.bounds);
        let (bounds, name) = match spec.bounds.get(key.as_str()) {
            Some(b) => (*b, format!("fit.bounds.{key}")),
            None => (default, format!("default bounds of {key}")),
        };
        let f = Free::new(model, key, bounds, &name)?;
        let v = space::get(model, key);
        if !(v >= bounds[0] && v <= bounds[1]) {
            return Err(error::invalid(
                &space::qualified(model, key),
                error::num(v),
                &format!(
                    "lies outside its fit bounds [{}, {}]: widen them in [fit.bounds] or start inside",
                    error::num(bounds[0]),
                    error::num(bounds[1])
                ),
            ));
        }
        out.push(f);
    }
    for key in spec.bounds.keys() {
        let known = space::RING
            .iter()
            .chain(space::PLATE)
            .any(|p| p.key == key && p.role != Role::Geometry);
        if !known {
            return Err(error::invalid(
                &format!("fit.bounds.{key}"),
                key,
                "is not a parameter a fit can free",
            ));
        }
    }
    Ok(out)
}

/// Builds the objective of a spec (every check of the targets and the free
/// set, nothing fitted): what a dry run validates.
pub fn objective(spec: &FitSpec) -> Result<Objective> {
    let free = resolve_free(spec)?;
    spec.rule.validate()?;
    if !(1..=MAX_ITER).contains(&spec.max_iter) {
        return Err(error::invalid(
            "fit.max_iter",
            spec.max_iter,
            &format!("must be 1 to {MAX_ITER}"),
        ));
    }
    if let Some(n) = spec.starts.filter(|n| !(1..=MAX_STARTS).contains(n)) {
        return Err(error::invalid(
            "fit.starts",
            n,
            &format!("must be 1 to {MAX_STARTS}"),
        ));
    }
    if let Some(0) = spec.plate_n_max {
        return Err(error::invalid(
            "truncation.plate_n_max",
            0,
            "must be at least 1",
        ));
    }
    Objective::new(
        spec.model,
        free,
        spec.modal.as_ref(),
        spec.frf.as_ref(),
        spec.noise,
        spec.weights,
    )
}

/// A tenth: the plate FRF's transverse truncation error is kept below this
/// fraction of the FRF noise.
pub const TRUNCATION_FRACTION: f64 = 0.1;

/// Fits one model (see the module doc); `progress` hears each stage.
pub fn fit(spec: &FitSpec, progress: &dyn Fn(&Event)) -> Result<FitResult> {
    let t0 = Instant::now();
    let mut obj = objective(spec)?;
    let name = spec.model.name();
    // A plate whose transverse series converges to a tolerance
    // (plate_n_max = inf) needs no truncation chosen or checked here.
    let is_plate_frf =
        obj.frf.is_some() && matches!(spec.model, Model::Plate(p) if p.n_tol.is_none());
    let chosen_n = is_plate_frf && spec.plate_n_max.is_none();
    if let Some(n) = spec.plate_n_max {
        obj = obj.with_plate_n_max(n);
    } else if is_plate_frf {
        let omegas = &obj.frf.as_ref().expect("frf").omegas;
        let (n, err) = objective::plate_truncation(
            &obj.template,
            omegas,
            TRUNCATION_FRACTION * spec.noise.frf_log,
        )?;
        progress(&Event::Truncation {
            model: name,
            n_max: n,
            error: err,
        });
        obj = obj.with_plate_n_max(n);
    }
    let q_start = obj.q_of(&spec.model);
    let t_start: Vec<f64> = obj
        .free
        .iter()
        .zip(&q_start)
        .map(|(f, &q)| f.unit_of(q))
        .collect();
    let has_frf = obj.frf.is_some();
    let starts = spec.starts.unwrap_or(default_starts(has_frf));
    let screen = screen_count(starts, has_frf);
    let start_eval = obj.eval(&q_start, false).map_err(|e| {
        error::invalid(
            &format!("{name} start"),
            "the given parameters",
            &format!("cannot be evaluated: {e}"),
        )
    })?;
    let ms = solve::multi_start(
        &obj,
        &t_start,
        starts,
        screen,
        spec.max_iter,
        name,
        progress,
    )
    .map_err(|runs| not_converged(name, spec.max_iter, &runs))?;
    let mut best = ms.runs[ms.best].clone();
    let mut runs: Vec<RunSummary> = ms
        .runs
        .iter()
        .map(|r| RunSummary {
            start_cost: r.start_cost,
            cost: r.cost,
            iterations: r.iterations,
            converged: r.converged,
            reason: r.reason.clone(),
            abandoned: r.abandoned,
            given: r.given,
            refined: false,
        })
        .collect();
    let mut warnings = Vec::new();

    // The plate FRF's truncation, again at the optimum: below a tenth of
    // the noise (the estimated one where it is smaller than the scale).
    let mut trunc = None;
    if is_plate_frf {
        let fp = obj.frf.as_ref().expect("frf");
        let omegas = fp.omegas.clone();
        let n0 = match obj.template {
            Model::Plate(p) => p.n_max,
            Model::Ring(_) => 0,
        };
        let mut n = n0;
        loop {
            let eval = obj.eval(&best.q, false)?;
            let w = obj.weights();
            let c2 = noise_factor2(&eval.r, &w, obj.free.len(), spec.noise.known);
            let sigma = spec.noise.frf_log * c2.sqrt().min(1.0);
            let target = TRUNCATION_FRACTION * sigma;
            let (err, _) = objective::plate_truncation_error(&obj.model_at(&best.q), &omegas, n)?;
            trunc = Some((n, err, target));
            if err <= target || !chosen_n || n >= objective::MAX_PLATE_N {
                if err > sigma {
                    warnings.push(format!(
                        "the plate's transverse truncation n = 1..{n} has an estimated error of {:.2e}, above the FRF noise {:.2e}: raise plate_n_max",
                        err, sigma
                    ));
                }
                break;
            }
            n = (2 * n).min(objective::MAX_PLATE_N);
            obj = obj.with_plate_n_max(n);
            progress(&Event::Truncation {
                model: name,
                n_max: n,
                error: err,
            });
            let t: Vec<f64> = obj
                .free
                .iter()
                .zip(&best.q)
                .map(|(f, &q)| f.unit_of(q))
                .collect();
            let on_iter = |iteration: usize, cost: f64| {
                progress(&Event::Iteration {
                    model: name,
                    start: runs.len() + 1,
                    iteration,
                    cost,
                })
            };
            let refined = solve::run_from(&obj, &t, spec.max_iter, None, &on_iter);
            runs.push(RunSummary {
                start_cost: refined.start_cost,
                cost: refined.cost,
                iterations: refined.iterations,
                converged: refined.converged,
                reason: format!("{} (refined with n = 1..{n})", refined.reason),
                abandoned: false,
                given: false,
                refined: true,
            });
            if !refined.converged {
                return Err(not_converged(name, spec.max_iter, &[refined]));
            }
            best = refined;
        }
    }

    // The report's residuals and covariance with every transverse order
    // summed at every bin, and the interpolation's error against them.
    let fast_y = obj.eval(&best.q, false)?.y;
    let mut direct = obj.clone();
    direct.fast = false;
    let eval = direct.eval(&best.q, true)?;
    let interp = (is_plate_frf).then(|| {
        fast_y
            .iter()
            .zip(&eval.y)
            .map(|(a, b)| (a - b).norm() / b.norm())
            .fold(0.0, f64::max)
    });
    let j = eval.j.clone().expect("jacobian asked for");
    let w = obj.weights();
    let cov = stats::covariance(&j, &eval.r, &w, spec.noise.known);
    if !spec.noise.known && !cov.estimated {
        warnings.push(format!(
            "{} residuals for {} free parameters leave no degree of freedom to estimate the noise: the residual scales are taken as the noise",
            obj.len(),
            obj.free.len()
        ));
    }
    let fitted = obj.model_at(&best.q);
    let t_profile = Instant::now();
    let profiled = spec.profile.unwrap_or(!has_frf);
    let profiles = if profiled {
        let s0 = obj.eval(&best.q, false)?.r.norm_squared();
        Some(profile::profiles(&obj, &best.q, s0, &cov, spec.max_iter))
    } else {
        None
    };
    let profile_seconds = t_profile.elapsed().as_secs_f64();
    let params = verdict::param_fits(
        &obj,
        &spec.model,
        &fitted,
        &best.q,
        &cov,
        profiles.as_deref(),
        &spec.rule,
    );
    for p in &params {
        let name = space::qualified(&fitted, p.info.key);
        if !p.identified() {
            warnings.push(format!("{name}: {}: {}", p.verdict.words(), p.reason));
        }
        if !p.flags.is_empty() {
            warnings.push(format!("{name}: {}", p.flags.join("; ")));
        }
        if let Some(pr) = &p.profile {
            if let Some(c) = pr.lower_cost {
                warnings.push(format!(
                    "{name}: its profile found a cost of {c:.6e}, below the fit's {:.6e}: the reported optimum is not the best one (raise fit.starts)",
                    best.cost
                ));
            }
            if pr.not_converged > 0 {
                warnings.push(format!(
                    "{name}: {} of its {} profile re-fits did not converge within fit.max_iter (their costs bound the profile from above: the interval may be too narrow)",
                    pr.not_converged, pr.fits
                ));
            }
        }
    }
    let failed = ms
        .runs
        .iter()
        .filter(|r| !r.converged && !r.abandoned)
        .count();
    if failed > 0 {
        warnings.push(format!(
            "{failed} of {} starts did not converge within fit.max_iter (the best converged one is reported)",
            ms.runs.len()
        ));
    }
    let given = ms.runs.iter().find(|r| r.given);
    if let Some(g) = given.filter(|_| !ms.runs[ms.best].given) {
        if !(g.converged && g.cost <= 1.01 * best.cost + 1.0) {
            warnings.push(format!(
                "the given start ended in another basin (cost {:.5e} against {:.5e}): another start won",
                g.cost, best.cost
            ));
        }
    }
    let combinations = combinations(&obj, &fitted, &best.q, &cov, &params);
    let profile_fits = profiles
        .as_ref()
        .map_or(0, |p| p.iter().map(|x| x.fits).sum());
    let modes = obj
        .rows()
        .iter()
        .zip(start_eval.lambdas.iter().zip(&eval.lambdas))
        .map(|(m, (ls, lf))| ModeFit {
            measured: m.clone(),
            start: freq_and_loss(*ls),
            fitted: freq_and_loss(*lf),
        })
        .collect();
    let frf = obj.frf.as_ref().map(|fp| FrfFit {
        freqs_hz: fp.freqs_hz.clone(),
        measured: fp.measured.clone(),
        start: start_eval.y.clone(),
        fitted: eval.y.clone(),
        weights: fp.w.clone(),
        plate_truncation: trunc.map(|(n, e, _)| (n, e)),
        far_orders_error: interp,
    });
    let mut fitted_full = fitted;
    // Back to the spec's truncation for the file (the fit sums exactly).
    match (&mut fitted_full, &spec.model) {
        (Model::Plate(a), Model::Plate(b)) => {
            a.m_max = b.m_max;
            a.n_max = b.n_max;
        }
        (Model::Ring(a), Model::Ring(b)) => a.n_max = b.n_max,
        _ => {}
    }
    Ok(FitResult {
        start: spec.model,
        fitted: fitted_full,
        params,
        corr: cov.corr.clone(),
        cov: cov.cov.clone(),
        warnings,
        combinations,
        modes,
        frf,
        start_cost: start_eval.r.norm_squared(),
        cost: best.cost,
        residuals: obj.len(),
        dof: cov.dof,
        noise_factor: cov.c2.sqrt(),
        noise_estimated: cov.estimated,
        noise: spec.noise,
        weights: spec.weights,
        t95: cov.t95,
        rule: spec.rule,
        profiled,
        profile_fits,
        profile_seconds,
        runs,
        best: ms.best,
        screened: ms.screened,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

fn noise_factor2(r: &nalgebra::DVector<f64>, w: &[f64], p: usize, known: bool) -> f64 {
    if known || r.len() <= p {
        return 1.0;
    }
    let chi: f64 = r
        .iter()
        .zip(w)
        .filter(|(_, &wk)| wk > 0.0)
        .map(|(rk, wk)| rk * rk / wk)
        .sum();
    chi / (r.len() - p) as f64
}

fn not_converged(name: &str, max_iter: usize, runs: &[solve::Run]) -> error::Error {
    let best = runs
        .iter()
        .map(|r| r.cost)
        .filter(|c| c.is_finite())
        .fold(f64::INFINITY, f64::min);
    let reasons: Vec<&str> = runs.iter().map(|r| r.reason.as_str()).collect();
    let mut reasons = reasons;
    reasons.dedup();
    error::invalid(
        "fit.max_iter",
        max_iter,
        &format!(
            "no start of the {name} fit converged within it ({} starts; best cost {}; {}): raise it, or check the target and the bounds",
            runs.len(),
            if best.is_finite() {
                format!("{best:.4e}")
            } else {
                "none".into()
            },
            reasons.join("; ")
        ),
    )
}

/// The combinations pinned down where parameters are flagged: the
/// well-determined directions among the flagged parameters (monomials), and
/// for the plate the combinations of docs/model.md §8 of the transverse
/// orders the data hold.
fn combinations(
    obj: &Objective,
    fitted: &Model,
    q: &[f64],
    cov: &stats::Covariance,
    params: &[ParamFit],
) -> Vec<Combination> {
    let flagged: Vec<usize> = params
        .iter()
        .enumerate()
        .filter(|(_, p)| !p.identified() && p.at_bound.is_none())
        .map(|(i, _)| i)
        .collect();
    if flagged.is_empty() {
        return Vec::new();
    }
    let scale: Vec<f64> = params
        .iter()
        .map(|p| match p.info.scale() {
            Scale::Log => 1.0,
            Scale::Linear => 1.0 / p.value.abs().max(0.01),
        })
        .collect();
    let mut out: Vec<Combination> = stats::pinned_combinations(cov, &flagged, &scale, 0.1)
        .into_iter()
        .map(|m| Combination {
            text: m
                .terms
                .iter()
                .map(|(i, e)| format!("{}^{e:.3}", params[*i].info.key))
                .collect::<Vec<_>>()
                .join(" * "),
            value: None,
            rel_se: m.rel_se,
        })
        .collect();
    if let Model::Plate(_) = fitted {
        out.extend(plate_combinations(obj, q, cov, params));
    }
    out
}

/// A combination of the plate's parameters for transverse order n.
struct PlateCombo {
    text: &'static str,
    unit: &'static str,
    keys: &'static [&'static str],
    value: fn(&crate::model::plate::PlateParams, usize) -> f64,
}

const PLATE_COMBOS: &[PlateCombo] = &[
    PlateCombo {
        text: "s + T_y k_n^2 + B_y k_n^4",
        unit: "N/m^3",
        keys: &["s_n_m3", "ty_n_m", "by_nm"],
        value: |p, n| {
            let k2 = p.k_n(n).powi(2);
            p.s_n_m3 + p.ty_n_m * k2 + p.by_nm * k2 * k2
        },
    },
    PlateCombo {
        text: "eta_s s + eta_Ty T_y k_n^2 + eta_By B_y k_n^4",
        unit: "N/m^3",
        keys: &["eta_s", "eta_ty", "eta_by", "s_n_m3", "ty_n_m", "by_nm"],
        value: |p, n| {
            let k2 = p.k_n(n).powi(2);
            p.eta_s * p.s_n_m3 + p.eta_ty * p.ty_n_m * k2 + p.eta_by * p.by_nm * k2 * k2
        },
    },
    PlateCombo {
        text: "T_x + 2 B_xy k_n^2",
        unit: "N/m",
        keys: &["tx_n_m", "bxy_nm"],
        value: |p, n| p.tx_n_m + 2.0 * p.bxy_nm * p.k_n(n).powi(2),
    },
    PlateCombo {
        text: "eta_Tx T_x + 2 eta_Bxy B_xy k_n^2",
        unit: "N/m",
        keys: &["eta_tx", "eta_bxy", "tx_n_m", "bxy_nm"],
        value: |p, n| p.eta_tx * p.tx_n_m + 2.0 * p.eta_bxy * p.bxy_nm * p.k_n(n).powi(2),
    },
];

/// The transverse orders the targets hold: those of the table's rows, and
/// for an FRF those seen at its points that cut on below its top bin.
fn transverse_orders(obj: &Objective, q: &[f64]) -> Vec<usize> {
    let mut orders: Vec<usize> = obj.rows().iter().map(|m| m.trans_order).collect();
    if let (Some(fp), Model::Plate(p)) = (&obj.frf, obj.model_at(q)) {
        let top = fp.omegas.iter().copied().fold(0.0, f64::max);
        for n in 1..=p.n_max.min(64) {
            let seen = crate::model::sin_pi(n as f64 * p.drive.y_m / p.params.ly_m)
                * crate::model::sin_pi(n as f64 * p.resp.y_m / p.params.ly_m);
            if seen != 0.0 && p.params.cut_on_rad_s(n) < top {
                orders.push(n);
            }
        }
    }
    orders.sort_unstable();
    orders.dedup();
    orders
}

fn plate_combinations(
    obj: &Objective,
    q: &[f64],
    cov: &stats::Covariance,
    params: &[ParamFit],
) -> Vec<Combination> {
    let mut out = Vec::new();
    for combo in PLATE_COMBOS {
        let involved: Vec<usize> = (0..params.len())
            .filter(|&i| combo.keys.contains(&params[i].info.key))
            .collect();
        if !involved.iter().any(|&i| !params[i].identified()) {
            continue;
        }
        for n in transverse_orders(obj, q) {
            let f = |q: &[f64]| match obj.model_at(q) {
                Model::Plate(p) => (combo.value)(&p.params, n),
                Model::Ring(_) => f64::NAN,
            };
            let v = f(q);
            if !(v.is_finite() && v != 0.0) {
                continue;
            }
            // Gradient on the fit scales by central differences.
            let g: Vec<f64> = (0..q.len())
                .map(|i| {
                    let h = 1e-6 * q[i].abs().max(1e-3);
                    let (mut a, mut b) = (q.to_vec(), q.to_vec());
                    a[i] += h;
                    b[i] -= h;
                    (f(&a) - f(&b)) / (2.0 * h)
                })
                .collect();
            let se = cov.se_of(&g);
            out.push(Combination {
                text: format!("{} (n = {n}), {}", combo.text, combo.unit),
                value: Some(v),
                rel_se: se / v.abs(),
            });
        }
    }
    out
}
