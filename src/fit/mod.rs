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

mod combination;
pub mod objective;
pub mod profile;
pub mod report;
mod result;
pub mod solve;
pub mod space;
mod spec;
pub mod stats;
pub mod verdict;

pub use crate::params::fit::FitConfig;
pub use objective::{mode_of, FrfTarget, ModalTarget, Noise, Objective, Weights};
pub use profile::{Limit, Profile};
pub use result::{Bound, Combination, FitResult, FrfFit, ModeFit, ParamFit, RunSummary};
pub use space::{default_free, Free, ParamInfo, Role, Scale};
pub use spec::{
    default_starts, objective, resolve_free, FitSpec, DEFAULT_MAX_ITER, MAX_ITER, MAX_STARTS,
};
pub use verdict::{Rule, Verdict};

use combination::combinations;

use crate::error::{self, Result};
use crate::model::freq_and_loss;
use crate::problem::Model;
use std::time::Instant;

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

/// Points screened for `starts` runs.
fn screen_count(starts: usize, has_frf: bool) -> usize {
    if has_frf {
        (32 * starts).max(128)
    } else {
        (32 * starts).max(512)
    }
}

/// A tenth: the plate FRF's transverse truncation error is kept below this
/// fraction of the FRF noise.
pub const TRUNCATION_FRACTION: f64 = 0.1;

/// Fits one model (see the module doc); `progress` hears each stage.
pub fn fit(spec: &FitSpec, progress: &dyn Fn(&Event)) -> Result<FitResult> {
    let t0 = Instant::now();
    let obj = objective(spec)?;
    let (mut obj, is_plate_frf, chosen_n) = choose_truncation(spec, obj, progress)?;
    let mut search = starts(spec, &obj, progress)?;
    let mut warnings = Vec::new();
    if is_plate_frf {
        refine(
            spec,
            &mut obj,
            chosen_n,
            &mut search,
            &mut warnings,
            progress,
        )?;
    }
    let opt = covariance(spec, &obj, &search.best, is_plate_frf, &mut warnings)?;
    let verdicts = profiles(spec, &obj, &search.best, &opt)?;
    warn(&search, &opt, &verdicts, &mut warnings);
    Ok(assemble(spec, &obj, search, opt, verdicts, warnings, t0))
}

/// The search: every LM run and the best one.
struct Search {
    /// The residuals at the given start.
    start_eval: objective::Eval,
    /// The multi-start's runs, winner and points screened.
    ms: solve::MultiStart,
    /// The best run (the refined one where the truncation was raised).
    best: solve::Run,
    /// Every run for the report, refinements last.
    runs: Vec<RunSummary>,
    /// The plate FRF's truncation at the optimum: `n`, its estimated error
    /// and the target.
    trunc: Option<(usize, f64, f64)>,
}

/// The optimum as the report sees it.
struct Optimum {
    /// Every transverse order summed at every bin, with the Jacobian.
    eval: objective::Eval,
    /// Plate: the interpolated FRF's largest relative difference from it.
    interp: Option<f64>,
    cov: stats::Covariance,
    fitted: Model,
}

/// The profiles (where computed) and each parameter's verdict.
struct Verdicts {
    params: Vec<ParamFit>,
    profiles: Option<Vec<Profile>>,
    profiled: bool,
    profile_seconds: f64,
}

/// The plate FRF's transverse truncation, given or chosen. With whether it
/// is checked again at the optimum (a plate FRF) and whether it was chosen
/// here (and may be raised there).
fn choose_truncation(
    spec: &FitSpec,
    mut obj: Objective,
    progress: &dyn Fn(&Event),
) -> Result<(Objective, bool, bool)> {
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
    Ok((obj, is_plate_frf, chosen_n))
}

/// The LM runs from the given start and from screened starts.
fn starts(spec: &FitSpec, obj: &Objective, progress: &dyn Fn(&Event)) -> Result<Search> {
    let name = spec.model.name();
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
    let ms = solve::multi_start(obj, &t_start, starts, screen, spec.max_iter, name, progress)
        .map_err(|runs| not_converged(name, spec.max_iter, &runs))?;
    let best = ms.runs[ms.best].clone();
    let runs: Vec<RunSummary> = ms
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
    Ok(Search {
        start_eval,
        ms,
        best,
        runs,
        trunc: None,
    })
}

/// The plate FRF's truncation, again at the optimum: below a tenth of
/// the noise (the estimated one where it is smaller than the scale).
/// Where it is chosen and too coarse, it is doubled and the best run
/// refined from its optimum.
fn refine(
    spec: &FitSpec,
    obj: &mut Objective,
    chosen_n: bool,
    search: &mut Search,
    warnings: &mut Vec<String>,
    progress: &dyn Fn(&Event),
) -> Result<()> {
    let name = spec.model.name();
    let Search {
        best, runs, trunc, ..
    } = search;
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
        *trunc = Some((n, err, target));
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
        *obj = obj.with_plate_n_max(n);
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
        let refined = solve::run_from(obj, &t, spec.max_iter, None, &on_iter);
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
        *best = refined;
    }
    Ok(())
}

/// The report's residuals and covariance with every transverse order
/// summed at every bin, and the interpolation's error against them.
fn covariance(
    spec: &FitSpec,
    obj: &Objective,
    best: &solve::Run,
    is_plate_frf: bool,
    warnings: &mut Vec<String>,
) -> Result<Optimum> {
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
    Ok(Optimum {
        eval,
        interp,
        cov,
        fitted,
    })
}

/// The profile likelihoods (by default for a modal table alone) and each
/// parameter's verdict from its interval.
fn profiles(spec: &FitSpec, obj: &Objective, best: &solve::Run, opt: &Optimum) -> Result<Verdicts> {
    let has_frf = obj.frf.is_some();
    let Optimum { cov, fitted, .. } = opt;
    let t_profile = Instant::now();
    let profiled = spec.profile.unwrap_or(!has_frf);
    let profiles = if profiled {
        let s0 = obj.eval(&best.q, false)?.r.norm_squared();
        Some(profile::profiles(obj, &best.q, s0, cov, spec.max_iter))
    } else {
        None
    };
    let profile_seconds = t_profile.elapsed().as_secs_f64();
    let params = verdict::param_fits(
        obj,
        &spec.model,
        fitted,
        &best.q,
        cov,
        profiles.as_deref(),
        &spec.rule,
    );
    Ok(Verdicts {
        params,
        profiles,
        profiled,
        profile_seconds,
    })
}

/// What a reader must know besides: each parameter not identified or
/// flagged, a profile below the optimum or not converged, starts that did
/// not converge, a given start that ended in another basin.
fn warn(search: &Search, opt: &Optimum, verdicts: &Verdicts, warnings: &mut Vec<String>) {
    let Search { ms, best, .. } = search;
    let Optimum { fitted, .. } = opt;
    let Verdicts { params, .. } = verdicts;
    for p in params {
        let name = space::qualified(fitted, p.info.key);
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
}

/// The result: the combinations pinned down, the modes and the FRF at the
/// start and at the fit, the fitted model back at the spec's truncation.
fn assemble(
    spec: &FitSpec,
    obj: &Objective,
    search: Search,
    opt: Optimum,
    verdicts: Verdicts,
    warnings: Vec<String>,
    t0: Instant,
) -> FitResult {
    let Search {
        start_eval,
        ms,
        best,
        runs,
        trunc,
    } = search;
    let Optimum {
        eval,
        interp,
        cov,
        fitted,
    } = opt;
    let Verdicts {
        params,
        profiles,
        profiled,
        profile_seconds,
    } = verdicts;
    let combinations = combinations(obj, &fitted, &best.q, &cov, &params);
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
    FitResult {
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
    }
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
