//! `tiresweep verify`: the f64 CPU reference against the GPU on the same
//! problems, with per-bin errors, speeds, a CSV and a plot.

use super::sweep::evaluate;
use super::{BackendChoice, BackendPlan, ModelChoice, PointArgs};
use crate::io::{csv, Staged};
use crate::plot;
use crate::problem::{Model, Order, Problem};
use crate::sweep::cpu::CpuBackend;
use crate::sweep::gpu::Precision;
use crate::verify::{bin_errors, max_rms, relative, BinErrors, ErrorStats};
use anyhow::{bail, Result};
use clap::Args;
use std::fmt::Write;

/// Options of `tiresweep verify`. Defaults differ from `sweep`: 4096 bins,
/// plate (m_max, n_max) = (2499, 40), i.e. 1e5 (m, n) pairs, ring n up to
/// 1000; flags override them.
#[derive(Debug, Args)]
pub struct VerifyArgs {
    #[command(flatten)]
    common: PointArgs,
    /// GPU arithmetic: f32 (compensated) or f64 (needs SHADER_F64). The
    /// reference is always the f64 CPU backend; the GPU is any adapter
    /// (`WGPU_BACKEND`, `WGPU_ADAPTER_NAME` choose), software ones included.
    #[arg(long, value_enum, default_value = "f32")]
    precision: super::backend::PrecisionArg,
    /// Which model(s) to verify.
    #[arg(long, value_enum, default_value = "both")]
    model: ModelChoice,
    /// Largest condition-normalised error allowed at any bin (default 5e-6
    /// for f32, 1e-12 for f64).
    #[arg(long)]
    tol_cond: Option<f64>,
    /// Largest rms of the per-bin relative error allowed (default 1e-5 for
    /// f32, 1e-12 for f64).
    #[arg(long)]
    tol_rms_rel: Option<f64>,
}

struct Outcome {
    model: &'static str,
    n_modes: usize,
    trunc: (f64, f64),
    trunc_rel: Vec<f64>,
    stats: ErrorStats,
    errors: BinErrors,
    cpu_s: f64,
    gpu_s: f64,
    invocations: u64,
}

pub(super) fn run(args: VerifyArgs, dry: bool) -> Result<()> {
    // Options of the model not verified are refused before the defaults of
    // verify fill in the truncations.
    let c = &args.common;
    super::refuse_unused(&c.model, &c.drive, &c.resp, super::Uses::models(args.model))?;
    let mut point = args.common.clone();
    let m = &mut point.model;
    m.m_max = m.m_max.or(Some(Order::Finite(2499)));
    m.n_max = m.n_max.or(Some(Order::Finite(40)));
    m.ring_n_max = m.ring_n_max.or(Some(Order::Finite(1000)));
    point.grid.bins = point.grid.bins.or(Some(4096));
    let plan = point.plan(
        BackendPlan {
            choice: BackendChoice::Gpu,
            precision: args.precision.into(),
        },
        super::Uses::ALL,
    )?;
    super::refuse_rolling(&plan, "verify")?;
    let (tol_cond, tol_rms) = match plan.backend.precision {
        Precision::F32 => (
            args.tol_cond.unwrap_or(crate::verify::F32_TOL_COND),
            args.tol_rms_rel.unwrap_or(crate::verify::F32_TOL_RMS_REL),
        ),
        Precision::F64 => (
            args.tol_cond.unwrap_or(crate::verify::F64_TOL),
            args.tol_rms_rel.unwrap_or(crate::verify::F64_TOL),
        ),
    };
    crate::error::positive("tol_cond", tol_cond)?;
    crate::error::positive("tol_rms_rel", tol_rms)?;
    let grid = plan.config.grid()?;
    let freqs = grid.freqs_hz();
    let omegas = grid.omegas_rad_s();
    let c = &plan.config;
    let mut models = Vec::new();
    if args.model != ModelChoice::Ring {
        models.push(c.plate_model());
    }
    if args.model != ModelChoice::Plate {
        models.push(c.ring_model());
    }
    let mut problems: Vec<Problem> = Vec::new();
    for m in models {
        if m.is_exact() {
            bail!(
                "verify runs the GPU on a finite truncation and reports its truncation error against the exact sum: give a finite {} instead of inf",
                if m.name() == "plate" { "--m-max" } else { "--ring-n-max" }
            );
        }
        if dry {
            m.check_budget(super::memory_limit_bytes())
                .map_err(super::flag_hint)?;
            continue;
        }
        problems.push(Problem::new(m, super::memory_limit_bytes()).map_err(super::flag_hint)?);
    }
    if dry {
        return Ok(());
    }
    let mut out = Staged::new(&plan.out, "verify")?;
    let mut gpu = plan.backend.open_gpu()?;
    let gpu_desc = crate::sweep::Backend::describe(&gpu);
    if !plan.quiet {
        eprintln!("gpu: {gpu_desc}");
    }
    let mut cpu = CpuBackend;
    let mut outcomes = Vec::new();
    for p in &problems {
        let (y_ref, cpu_s) = evaluate(&mut cpu, p, &omegas, plan.quiet)?;
        let (y, gpu_s) = evaluate(&mut gpu, p, &omegas, plan.quiet)?;
        let set = p.modal_set().expect("finite truncations only");
        let errors = bin_errors(set, &omegas, &y, &y_ref);
        // The truncation error: the f64 sum of this truncation against the
        // exact sum over the circumferential order (same transverse orders).
        let exact = {
            let mut m = p.model;
            match &mut m {
                Model::Plate(pp) => pp.m_max = Order::Exact,
                Model::Ring(rr) => rr.n_max = Order::Exact,
            }
            m.closed_mobilities(&omegas, &|_| {})?
        };
        let trunc_rel: Vec<f64> = y_ref
            .iter()
            .zip(&exact)
            .map(|(a, b)| relative(*a, *b))
            .collect();
        outcomes.push(Outcome {
            model: p.model.name(),
            n_modes: set.len(),
            trunc: max_rms(&trunc_rel),
            trunc_rel,
            stats: errors.stats(),
            errors,
            cpu_s,
            gpu_s,
            invocations: gpu.last.invocations,
        });
    }

    let mut report = String::new();
    let _ = writeln!(report, "gpu: {gpu_desc}");
    let _ = writeln!(report, "tolerances: condition-normalised error <= {tol_cond:e} at every bin, rms relative error <= {tol_rms:e}");
    for o in &outcomes {
        let pairs = o.n_modes as f64 * omegas.len() as f64;
        let s = &o.stats;
        let _ = writeln!(
            report,
            "{}: {} modes x {} bins ({:.3e} mode-bin pairs)",
            o.model,
            o.n_modes,
            omegas.len(),
            pairs
        );
        let _ = writeln!(
            report,
            "  arithmetic error (gpu against the f64 cpu sum of the same truncation):"
        );
        let _ = writeln!(
            report,
            "  relative error:             max {:.3e}, rms {:.3e}",
            s.max_rel, s.rms_rel
        );
        let _ = writeln!(
            report,
            "  condition-normalised error: max {:.3e}, rms {:.3e}",
            s.max_cond, s.rms_cond
        );
        let _ = writeln!(
            report,
            "  truncation error (this truncation in f64 against the exact sum over the circumferential order): max {:.3e}, rms {:.3e} relative",
            o.trunc.0, o.trunc.1
        );
        let _ = writeln!(
            report,
            "  cpu-f64: {:.4} s, {:.3e} pairs/s",
            o.cpu_s,
            pairs / o.cpu_s.max(1e-12)
        );
        let _ = writeln!(
            report,
            "  gpu:     {:.4} s, {:.3e} pairs/s (upload, dispatch and readback; {} invocations)",
            o.gpu_s,
            pairs / o.gpu_s.max(1e-12),
            o.invocations
        );
    }
    super::print_stdout(&report)?;

    let meta = vec![
        ("tiresweep".to_string(), format!("{} verify", env!("CARGO_PKG_VERSION"))),
        ("units".to_string(), "freq_hz in Hz; rel_err = |Y_gpu - Y_ref| / |Y_ref|, 1; cond_err = |Y_gpu - Y_ref| / (omega sum_r |R_r| / |Lambda_r - omega^2|), 1; trunc_rel_err = |Y_ref - Y_exact| / |Y_exact|, 1 (Y_exact: the closed-form sum over every circumferential order)".to_string()),
        ("reference".to_string(), "cpu-f64".to_string()),
        ("backend".to_string(), gpu_desc.clone()),
        ("params_source".to_string(), plan.params_source.clone()),
    ];
    let mut text = csv::metadata(&meta);
    text.push_str("model,freq_hz,rel_err,cond_err,trunc_rel_err\n");
    for o in &outcomes {
        for (((f, r), c), t) in freqs
            .iter()
            .zip(&o.errors.rel)
            .zip(&o.errors.cond)
            .zip(&o.trunc_rel)
        {
            let _ = writeln!(text, "{},{},{},{},{}", o.model, f, r, c, t);
        }
    }
    out.write("verify.csv", text.as_bytes())?;
    out.write("verify.txt", report.as_bytes())?;
    // One panel per problem: the per-bin errors, both tolerances in the
    // colour of the error they bound, and the rms relative error that the
    // second tolerance is checked against.
    let (cond_c, rel_c) = (plot::style::SERIES[0], plot::style::SERIES[1]);
    let panels: Vec<plot::ErrorPanel> = outcomes
        .iter()
        .map(|o| plot::ErrorPanel {
            title: format!(
                "{}: {} modes × {} bins",
                o.model,
                crate::problem::thousands(o.n_modes as u128),
                omegas.len()
            ),
            curves: vec![
                plot::ErrorCurve {
                    label: "relative error per bin".into(),
                    colour: rel_c,
                    freqs_hz: &freqs,
                    values: &o.errors.rel,
                },
                plot::ErrorCurve {
                    label: "condition-normalised error per bin".into(),
                    colour: cond_c,
                    freqs_hz: &freqs,
                    values: &o.errors.cond,
                },
            ],
            levels: vec![
                plot::Level {
                    label: format!("tolerance, condition-normalised (every bin) {tol_cond:e}"),
                    value: tol_cond,
                    colour: cond_c,
                    dotted: false,
                },
                plot::Level {
                    label: format!("tolerance, rms relative {tol_rms:e}"),
                    value: tol_rms,
                    colour: rel_c,
                    dotted: false,
                },
                plot::Level {
                    label: format!("rms relative error {:.2e}", o.stats.rms_rel),
                    value: o.stats.rms_rel,
                    colour: plot::style::MARK,
                    dotted: true,
                },
            ],
        })
        .collect();
    let png = out.temp_path("verify.png")?;
    plot::errors(
        &png,
        &format!("GPU against the f64 CPU reference: {gpu_desc}"),
        &panels,
    )?;
    super::commit(out, plan.quiet)?;

    let mut failed = Vec::new();
    for o in &outcomes {
        if o.stats.max_cond.is_nan() || o.stats.max_cond > tol_cond {
            failed.push(format!(
                "{} max condition-normalised error {:.3e} > {tol_cond:e}",
                o.model, o.stats.max_cond
            ));
        }
        if o.stats.rms_rel.is_nan() || o.stats.rms_rel > tol_rms {
            failed.push(format!(
                "{} rms relative error {:.3e} > {tol_rms:e}",
                o.model, o.stats.rms_rel
            ));
        }
    }
    if !failed.is_empty() {
        bail!("tolerance exceeded: {}", failed.join("; "));
    }
    Ok(())
}
