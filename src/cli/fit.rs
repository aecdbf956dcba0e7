//! `tiresweep fit`: the ring's and the plate's parameters fitted to a
//! measured modal table, a measured FRF or both (docs/model.md §8), with
//! standard errors, Wald and profile-likelihood intervals, correlations and
//! the identifiability rule's verdicts; `fitted.toml`, `fit.txt`,
//! `fit-modes.png`, `fit-profiles.png` where profiles were computed and,
//! with an FRF, `fit-frf.png`. The fitting is `crate::fit`; this module turns flags
//! into its specs, shows progress and writes the files.

use super::{DriveArgs, GridArgs, ModelArgs, ModelChoice, RespArgs, Uses};
use crate::fit::{self, Event, FitResult, FitSpec, FrfTarget, ModalTarget, Noise, Weights};
use crate::io::measured::{self, MeasuredMode};
use crate::io::Staged;
use crate::model::freq_and_loss;
use crate::params::Config;
use crate::plot;
use crate::problem::Model;
use anyhow::{bail, Context, Result};
use clap::Args;
use std::cell::Cell;
use std::path::{Path, PathBuf};

/// `tiresweep fit`.
#[derive(Debug, Args)]
pub struct FitArgs {
    /// Which model to fit; `both` fits the ring and the plate separately,
    /// each with its own parameters, into one report.
    #[arg(long, value_enum, default_value = "both")]
    model: ModelChoice,
    /// Target: a measured modal table (CSV: circ_order, optional
    /// trans_order, freq_hz, and loss_factor or damping_ratio, optionally
    /// with `_pct`); for the plate a row is the mode (m, trans_order, 1 when
    /// absent); for the ring the flexural mode of order n (n = 0: breathing).
    #[arg(long, value_name = "FILE")]
    measured_modes: Option<PathBuf>,
    /// Target: a measured FRF (`--measured-frf`, as in `sweep`), with the
    /// force and response points as in `sweep`.
    #[command(flatten)]
    frf: super::measured::MeasuredFrfArgs,
    /// First frequency of the FRF band fitted, Hz (> 0; default: the
    /// file's first bin above 0 Hz).
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    fmin: Option<f64>,
    /// Last frequency of the FRF band fitted, Hz (default: the file's last).
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    fmax: Option<f64>,
    /// Weight of the modal residuals against the FRF's (both targets).
    #[arg(long, value_name = "W", allow_negative_numbers = true)]
    weight_modes: Option<f64>,
    /// Weight of the FRF residuals against the modal ones (both targets).
    #[arg(long, value_name = "W", allow_negative_numbers = true)]
    weight_frf: Option<f64>,
    /// Free parameters by their parameter-file keys, comma-separated
    /// (`d_nm,kr_n_m3`); with `--model both` each key goes to the model that
    /// has it. Default: a set per model and target (see the README).
    ///
    /// The default sets, and why: ring with a modal table: d_nm, kr_n_m3,
    /// ktheta_n_m3, eta_d, eta_p0, eta_kr, eta_ktheta (flexural frequencies
    /// see stiffness over rho_h, so the mass stays out and the inflation
    /// pressure at its nominal value sets the scale; the membrane stiffness
    /// k_n_m moves the modes of n = 1..7 little and stays out with eta_k;
    /// eta_p0 stays in: without it the ring's loss factors fit several
    /// times worse on real tables). Plate with a modal table: all six
    /// stiffnesses and their loss factors, rho_h out (a table of one
    /// transverse order cannot separate s, ty_n_m and by_nm: the report
    /// says so and names the combinations it pins down). With an FRF: the
    /// same plus rho_h_kg_m2, which the level identifies.
    #[arg(long, value_name = "KEYS", value_delimiter = ',')]
    free: Option<Vec<String>>,
    /// Scale of the modal frequency residuals, percent of the measured
    /// frequency (a modal table; default 1).
    #[arg(long, value_name = "PCT", allow_negative_numbers = true)]
    sigma_freq: Option<f64>,
    /// Scale of the modal loss-factor residuals, percentage points (a modal
    /// table; default 1).
    #[arg(long, value_name = "PTS", allow_negative_numbers = true)]
    sigma_loss: Option<f64>,
    /// Scale of the FRF residuals per bin: ln|Y| and phase in rad (an FRF;
    /// default 0.05).
    #[arg(long, value_name = "X", allow_negative_numbers = true)]
    sigma_frf: Option<f64>,
    /// The --sigma-* scales are the measurement's known noise (standard
    /// deviations): standard errors use them as they are instead of the
    /// noise estimated from the residuals.
    #[arg(long)]
    noise: bool,
    /// Levenberg-Marquardt runs: the given start and the best screened
    /// low-discrepancy starts (default 24 for a modal table, 12 with an
    /// FRF; at most 10000).
    #[arg(long, value_name = "N")]
    starts: Option<usize>,
    /// Iterations allowed per run (at most 100000).
    #[arg(long, value_name = "N", default_value_t = fit::DEFAULT_MAX_ITER)]
    max_iter: usize,
    /// Profile-likelihood 95 % intervals with an FRF target (each free
    /// parameter held on a walk from the optimum, the others re-fitted:
    /// tens of re-fits per parameter). On by default for a modal table
    /// alone, where they take milliseconds.
    #[arg(long, conflicts_with = "no_profile")]
    profile: bool,
    /// No profiles: the verdicts read the Wald intervals.
    #[arg(long)]
    no_profile: bool,
    /// Identifiability rule: largest upper/lower ratio of the 95 % interval
    /// of an identified stiffness or mass.
    #[arg(
        long,
        value_name = "R",
        default_value = "2",
        allow_negative_numbers = true
    )]
    identified_ratio: f64,
    /// Identifiability rule: largest full width of the 95 % interval of an
    /// identified loss factor, percentage points (or the value itself where
    /// that is larger).
    #[arg(
        long,
        value_name = "PTS",
        default_value = "2",
        allow_negative_numbers = true
    )]
    identified_loss_width: f64,
    #[command(flatten)]
    common: ModelArgs,
    #[command(flatten)]
    drive: DriveArgs,
    #[command(flatten)]
    resp: RespArgs,
}

/// What the flags ask for, validated: one spec per model.
struct FitPlan {
    config: Config,
    specs: Vec<FitSpec>,
    out: PathBuf,
    quiet: bool,
    params_source: String,
}

/// Refuses the options that the targets given do not use.
fn refuse_unused(a: &FitArgs, has_modes: bool, has_frf: bool) -> Result<()> {
    let m = &a.common;
    if m.m_max.is_some() || m.ring_n_max.is_some() {
        bail!(
            "{} not used by fit: an FRF is fitted with every circumferential order summed in closed form (exact in m and in n); --n-max sets the plate's transverse truncation",
            if m.m_max.is_some() { "--m-max is" } else { "--ring-n-max is" }
        );
    }
    let mut unused = Vec::new();
    let mut flag = |given: bool, used: bool, name: &'static str| {
        if given && !used {
            unused.push(name);
        }
    };
    let frf_plate = has_frf && a.model != ModelChoice::Ring;
    flag(a.frf.conjugate, has_frf, "--conjugate");
    flag(a.frf.min_coherence.is_some(), has_frf, "--min-coherence");
    flag(a.fmin.is_some(), has_frf, "--fmin");
    flag(a.fmax.is_some(), has_frf, "--fmax");
    // A target's weight counts against the other target's only.
    flag(
        a.weight_modes.is_some(),
        has_modes && has_frf,
        "--weight-modes",
    );
    flag(a.weight_frf.is_some(), has_modes && has_frf, "--weight-frf");
    flag(a.sigma_freq.is_some(), has_modes, "--sigma-freq");
    flag(a.sigma_loss.is_some(), has_modes, "--sigma-loss");
    flag(a.sigma_frf.is_some(), has_frf, "--sigma-frf");
    flag(m.n_max.is_some(), frf_plate, "--n-max");
    flag(m.basis.is_some(), frf_plate, "--basis");
    let d = &a.drive;
    let r = &a.resp;
    for (given, name) in [
        (d.drive_x.is_some(), "--drive-x"),
        (d.drive_y.is_some(), "--drive-y"),
        (r.resp_x.is_some(), "--resp-x"),
        (r.resp_y.is_some(), "--resp-y"),
    ] {
        flag(given, frf_plate, name);
    }
    let frf_ring = has_frf && a.model != ModelChoice::Plate;
    flag(d.drive_theta.is_some(), frf_ring, "--drive-theta");
    flag(r.resp_theta.is_some(), frf_ring, "--resp-theta");
    if !unused.is_empty() {
        bail!(
            "{} {} not used by fit with these targets and models (an option is never accepted and ignored)",
            unused.join(", "),
            if unused.len() == 1 { "is" } else { "are" }
        );
    }
    Ok(())
}

fn load_modes(path: &Path) -> Result<ModalTarget> {
    let modes = measured::load_modal_table(path)?;
    Ok(ModalTarget {
        modes,
        source: path.display().to_string(),
    })
}

fn load_frf(a: &FitArgs) -> Result<Option<FrfTarget>> {
    let Some(frf) = a.frf.load()? else {
        return Ok(None);
    };
    let keep = a.frf.keep(&frf);
    let path = a.frf.measured_frf.clone().unwrap_or_default();
    Ok(Some(FrfTarget::new(
        frf.freqs_hz,
        frf.mobility,
        keep,
        a.fmin,
        a.fmax,
        format!("{path} ({})", frf.source),
    )))
}

/// The free keys of one model from `--free`, or `None` for the default.
fn free_for(
    keys: &Option<Vec<String>>,
    model: &Model,
    choice: ModelChoice,
) -> Result<Option<Vec<String>>> {
    let Some(keys) = keys else {
        return Ok(None);
    };
    let keys: Vec<String> = keys
        .iter()
        .map(|k| k.trim().to_string())
        .filter(|k| !k.is_empty())
        .collect();
    if choice != ModelChoice::Both {
        return Ok(Some(keys));
    }
    for k in &keys {
        if fit::space::info(&Config::default().ring_model(), k).is_none()
            && fit::space::info(&Config::default().plate_model(), k).is_none()
        {
            bail!("--free: `{k}` is a parameter of neither the ring nor the plate");
        }
    }
    let mine: Vec<String> = keys
        .into_iter()
        .filter(|k| fit::space::info(model, k).is_some())
        .collect();
    if mine.is_empty() {
        bail!(
            "--free names no parameter of the {} (with --model both each model needs at least one)",
            model.name()
        );
    }
    Ok(Some(mine))
}

fn plan(a: &FitArgs) -> Result<FitPlan> {
    let modal = a.measured_modes.as_deref().map(load_modes).transpose()?;
    let frf = load_frf(a)?;
    if modal.is_none() && frf.is_none() {
        bail!("fit needs a target: --measured-modes FILE, --measured-frf FILE, or both");
    }
    refuse_unused(a, modal.is_some(), frf.is_some())?;
    let uses = Uses {
        plate: a.model != ModelChoice::Ring,
        plate_truncation: a.model != ModelChoice::Ring,
        ring: a.model != ModelChoice::Plate,
    };
    let backend = super::BackendPlan {
        choice: super::BackendChoice::Cpu,
        precision: crate::sweep::gpu::Precision::F64,
    };
    let p = a
        .common
        .plan(&GridArgs::default(), &a.drive, &a.resp, backend, uses)?;
    super::refuse_rolling(&p, "fit")?;
    let d = Noise::default();
    let noise = Noise {
        freq_rel: a.sigma_freq.map_or(d.freq_rel, |v| v / 100.0),
        loss_abs: a.sigma_loss.map_or(d.loss_abs, |v| v / 100.0),
        frf_log: a.sigma_frf.unwrap_or(d.frf_log),
        known: a.noise,
    };
    let weights = Weights {
        modes: a.weight_modes.unwrap_or(1.0),
        frf: a.weight_frf.unwrap_or(1.0),
    };
    let mut models = Vec::new();
    if a.model != ModelChoice::Plate {
        models.push(p.config.ring_model());
    }
    if a.model != ModelChoice::Ring {
        models.push(p.config.plate_model());
    }
    let mut specs = Vec::new();
    for model in models {
        let mut spec = FitSpec::new(model, modal.clone(), frf.clone());
        spec.free = free_for(&a.free, &model, a.model)?;
        spec.bounds = p.config.fit.bounds.clone();
        spec.noise = noise;
        spec.weights = weights;
        spec.plate_n_max = match a.common.n_max {
            Some(crate::problem::Order::Finite(n)) => Some(n),
            _ => None,
        };
        spec.starts = a.starts;
        spec.max_iter = a.max_iter;
        spec.profile = match (a.profile, a.no_profile) {
            (true, _) => Some(true),
            (_, true) => Some(false),
            _ => None,
        };
        spec.rule = fit::Rule {
            max_ratio: a.identified_ratio,
            max_loss_width: a.identified_loss_width / 100.0,
        };
        // Every check of the targets, the free set and the bounds.
        fit::objective(&spec).map_err(|e| flag_context(e, &p.params_source))?;
        specs.push(spec);
    }
    Ok(FitPlan {
        config: p.config,
        specs,
        out: p.out,
        quiet: p.quiet,
        params_source: p.params_source,
    })
}

/// A library error with the flag or file that set its parameter.
fn flag_context(e: crate::error::Error, params_source: &str) -> anyhow::Error {
    let text = e.to_string();
    let hint = [
        ("fit.max_iter", "--max-iter"),
        ("fit.starts", "--starts"),
        ("fit.free", "--free"),
        ("fit.fmin_hz", "--fmin"),
        ("fit.fmax_hz", "--fmax"),
        ("fit.sigma_freq", "--sigma-freq"),
        ("fit.sigma_loss", "--sigma-loss"),
        ("fit.sigma_frf", "--sigma-frf"),
        ("fit.weight_modes", "--weight-modes"),
        ("fit.weight_frf", "--weight-frf"),
        ("fit.identified_ratio", "--identified-ratio"),
        ("fit.identified_loss_width", "--identified-loss-width"),
        ("truncation.plate_n_max", "--n-max"),
        ("fit.bounds.", "[fit.bounds] of the parameter file"),
        ("default bounds of", "[fit.bounds] of the parameter file"),
    ]
    .iter()
    .find(|(k, _)| text.contains(&format!("`{k}")))
    .map(|(_, f)| f.to_string());
    let context = match hint {
        Some(f) => format!("fit ({f})"),
        None => format!("fit (parameters from {params_source})"),
    };
    anyhow::Error::new(e).context(context)
}

fn run_fits(plan: &FitPlan) -> Result<Vec<FitResult>> {
    let bar = super::out::spinner(plan.quiet);
    let of = Cell::new(0usize);
    let progress = |e: &Event| match *e {
        Event::Truncation {
            model,
            n_max,
            error,
        } => bar.set_message(format!(
            "{model}: transverse orders n = 1..{n_max} (estimated error {error:.1e})"
        )),
        Event::Screening { model, points } => {
            bar.set_message(format!("{model}: screening {points} starts"));
        }
        Event::Start {
            model,
            index,
            of: n,
        } => {
            of.set(n);
            bar.set_message(format!("{model}: start {index}/{n}"));
        }
        Event::Iteration {
            model,
            start,
            iteration,
            cost,
        } => {
            bar.set_message(format!(
                "{model}: start {start}/{}, iteration {iteration}, cost {cost:.5e}",
                of.get().max(start)
            ));
            bar.tick();
        }
    };
    let mut out = Vec::new();
    for spec in &plan.specs {
        let r = fit::fit(spec, &progress).map_err(|e| flag_context(e, &plan.params_source))?;
        bar.suspend(|| {
            if !plan.quiet {
                summary(&r);
            }
        });
        out.push(r);
    }
    bar.finish_and_clear();
    Ok(out)
}

fn summary(r: &FitResult) {
    let name = r.fitted.name();
    let mut s = format!(
        "{name}: cost {:.5e} (start {:.5e}), {} runs, {:.3} s",
        r.cost,
        r.start_cost,
        r.runs.len(),
        r.seconds
    );
    if !r.modes.is_empty() {
        let (rf, _, re, _) = r.mode_errors();
        s.push_str(&format!(
            "; modes: rms {rf:.3} % in frequency, {re:.3} points in loss factor"
        ));
    }
    for v in [fit::Verdict::PoorlyDetermined, fit::Verdict::NotIdentified] {
        let keys: Vec<&str> = r
            .params
            .iter()
            .filter(|p| p.verdict == v)
            .map(|p| p.info.key)
            .collect();
        if !keys.is_empty() {
            s.push_str(&format!("; {}: {}", v.words(), keys.join(", ")));
        }
    }
    if r.profiled {
        s.push_str(&format!(
            "; profiles {} re-fits, {:.3} s",
            r.profile_fits, r.profile_seconds
        ));
    }
    eprintln!("{s}");
}

/// The orders shown for a model without a measured table: ring n = 1..8,
/// plate (m = 0..8, n = 1).
fn default_orders(model: &Model) -> Vec<MeasuredMode> {
    let ms: Vec<usize> = match model {
        Model::Ring(_) => (1..=8).collect(),
        Model::Plate(_) => (0..=8).collect(),
    };
    ms.into_iter()
        .map(|m| MeasuredMode {
            circ_order: m,
            trans_order: 1,
            freq_hz: 1.0,
            loss_factor: 0.0,
            doublet: None,
            line: 0,
        })
        .collect()
}

fn mode_points(model: &Model, rows: &[MeasuredMode]) -> Vec<plot::FitMode> {
    rows.iter()
        .map(|m| {
            let (f, eta) = freq_and_loss(fit::mode_of(model, m).0);
            (m.circ_order, m.trans_order, f, eta)
        })
        .collect()
}

fn draw(out: &mut Staged, plan: &FitPlan, results: &[FitResult]) -> Result<()> {
    let rows: Vec<MeasuredMode> = plan
        .specs
        .first()
        .and_then(|s| s.modal.as_ref())
        .map(|t| {
            // One model mode per order: both rows of a doublet are one mode.
            let mut seen = std::collections::BTreeSet::new();
            t.modes
                .iter()
                .filter(|m| seen.insert((m.trans_order, m.circ_order)))
                .cloned()
                .collect::<Vec<_>>()
        })
        .unwrap_or_default();
    let measured: Vec<plot::FitMode> = plan
        .specs
        .first()
        .and_then(|s| s.modal.as_ref())
        .map(|t| {
            t.modes
                .iter()
                .map(|m| (m.circ_order, m.trans_order, m.freq_hz, m.loss_factor))
                .collect()
        })
        .unwrap_or_default();
    let sets: Vec<(Vec<plot::FitMode>, Vec<plot::FitMode>)> = results
        .iter()
        .map(|r| {
            let rows = if rows.is_empty() {
                default_orders(&r.fitted)
            } else {
                rows.clone()
            };
            (mode_points(&r.start, &rows), mode_points(&r.fitted, &rows))
        })
        .collect();
    let models: Vec<plot::FitModeSet> = results
        .iter()
        .zip(&sets)
        .map(|(r, (s, f))| plot::FitModeSet {
            label: r.fitted.name().to_string(),
            colour: plot::style::model(r.fitted.name()),
            start: s,
            fitted: f,
        })
        .collect();
    let measured_label = plan
        .specs
        .first()
        .and_then(|s| s.modal.as_ref())
        .map_or("measured".to_string(), |t| {
            format!("measured ({})", t.source)
        });
    let png = out.temp_path("fit-modes.png")?;
    plot::fit_modes(
        &png,
        &plot::FitModes {
            title: "Model updating: natural frequencies and loss factors".into(),
            measured_label,
            measured: &measured,
            models,
        },
    )?;
    draw_profiles(out, results)?;
    let with_frf: Vec<&FitResult> = results.iter().filter(|r| r.frf.is_some()).collect();
    if let Some(first) = with_frf.first().and_then(|r| r.frf.as_ref()) {
        let mut curves = Vec::new();
        for r in &with_frf {
            let f = r.frf.as_ref().expect("frf");
            let name = r.fitted.name();
            for (dashed, y, what) in [(true, &f.start, "start"), (false, &f.fitted, "fitted")] {
                curves.push(plot::FitFrfCurve {
                    label: format!("{name} {what}"),
                    colour: plot::style::model(name),
                    dashed,
                    y,
                });
            }
        }
        // The file as given (the target's source also names its columns).
        let source = plan
            .specs
            .first()
            .and_then(|s| s.frf.as_ref())
            .map_or(String::new(), |t| {
                t.source
                    .split_once(" (")
                    .map_or(t.source.clone(), |(f, _)| f.to_string())
            });
        let png = out.temp_path("fit-frf.png")?;
        plot::fit_frf(
            &png,
            &plot::FitFrf {
                title: "Model updating: measured, start and fitted mobility".into(),
                freqs_hz: &first.freqs_hz,
                measured_label: format!("measured ({source})"),
                measured: &first.measured,
                curves,
            },
        )?;
    }
    Ok(())
}

/// `fit-profiles.png` where profiles were computed.
fn draw_profiles(out: &mut Staged, results: &[FitResult]) -> Result<()> {
    let mut panels = Vec::new();
    for r in results {
        let name = r.fitted.name();
        for p in &r.params {
            let Some(pr) = &p.profile else { continue };
            panels.push(plot::ProfilePanel {
                caption: format!("{name} {}: {}", p.info.key, p.verdict.words()),
                colour: plot::style::model(name),
                log: p.info.scale() == fit::Scale::Log,
                unit: p.info.unit.to_string(),
                points: &pr.points,
                threshold: pr.threshold,
                value: p.value,
                wald_half_q: pr.wald_half_q,
                ends: [
                    (pr.lower.value(), pr.lower.by_data()),
                    (pr.upper.value(), pr.upper.by_data()),
                ],
            });
        }
    }
    if panels.is_empty() {
        return Ok(());
    }
    let png = out.temp_path("fit-profiles.png")?;
    plot::fit_profiles(
        &png,
        &plot::FitProfiles {
            title: "Model updating: profile of the cost (sum of squared residuals) for each free parameter, the others re-fitted".into(),
            panels,
        },
    )
}

/// Runs `tiresweep fit`; with `dry`, validates everything (flags, files,
/// targets, free sets, bounds) and computes nothing.
pub fn run(a: FitArgs, dry: bool) -> Result<()> {
    let plan = plan(&a)?;
    if dry {
        return Ok(());
    }
    // Fail on an unwritable output path before any work.
    let mut out = Staged::new(&plan.out, "fit")?;
    let results = run_fits(&plan)?;
    let pairs: Vec<(&FitSpec, &FitResult)> = plan.specs.iter().zip(&results).collect();
    let toml =
        fit::report::fitted_toml(&plan.config, &pairs).context("cannot write fitted.toml")?;
    out.write("fitted.toml", toml.as_bytes())?;
    let mut text = format!(
        "tiresweep {} fit (parameters from {})\n\n",
        env!("CARGO_PKG_VERSION"),
        plan.params_source
    );
    for (spec, r) in &pairs {
        text.push_str(&fit::report::text(spec, r));
        text.push('\n');
    }
    out.write("fit.txt", text.as_bytes())?;
    draw(&mut out, &plan, &results)?;
    super::commit(out, plan.quiet)
}
