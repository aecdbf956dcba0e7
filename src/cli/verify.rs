//! `tiresweep verify`: the f64 CPU reference against the GPU on the same
//! problems, with per-bin errors, speeds, a CSV and a plot.

use super::sweep::{evaluate, plate_problem, ring_problem, Problem};
use super::{BackendChoice, BackendPlan, ModelChoice, PointArgs};
use crate::io::{csv, Staged};
use crate::plot;
use crate::sweep::cpu::CpuBackend;
use crate::sweep::gpu::Precision;
use crate::verify::{bin_errors, BinErrors, ErrorStats};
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
    precision: Precision,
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
    stats: ErrorStats,
    errors: BinErrors,
    cpu_s: f64,
    gpu_s: f64,
    invocations: u64,
}

pub(super) fn run(args: VerifyArgs) -> Result<()> {
    let mut point = args.common.clone();
    let m = &mut point.model;
    m.m_max = m.m_max.or(Some(2499));
    m.n_max = m.n_max.or(Some(40));
    m.ring_n_max = m.ring_n_max.or(Some(1000));
    point.grid.bins = point.grid.bins.or(Some(4096));
    let plan = point.plan(BackendPlan {
        choice: BackendChoice::Gpu,
        precision: args.precision,
    })?;
    let (tol_cond, tol_rms) = match plan.backend.precision {
        Precision::F32 => (
            args.tol_cond.unwrap_or(5e-6),
            args.tol_rms_rel.unwrap_or(1e-5),
        ),
        Precision::F64 => (
            args.tol_cond.unwrap_or(1e-12),
            args.tol_rms_rel.unwrap_or(1e-12),
        ),
    };
    crate::error::positive("tol_cond", tol_cond)?;
    crate::error::positive("tol_rms_rel", tol_rms)?;
    let grid = plan.config.grid()?;
    let freqs = grid.freqs_hz();
    let omegas = grid.omegas_rad_s();
    let mut problems: Vec<Problem> = Vec::new();
    if args.model != ModelChoice::Ring {
        problems.push(plate_problem(&plan)?);
    }
    if args.model != ModelChoice::Plate {
        problems.push(ring_problem(&plan)?);
    }
    let mut out = Staged::new(&plan.out)?;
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
        let errors = bin_errors(&p.set, &omegas, &y, &y_ref);
        outcomes.push(Outcome {
            model: p.model,
            n_modes: p.set.len(),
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
    print!("{report}");

    let meta = vec![
        ("tiresweep".to_string(), format!("{} verify", env!("CARGO_PKG_VERSION"))),
        ("units".to_string(), "freq_hz in Hz; rel_err = |Y_gpu - Y_ref| / |Y_ref|, 1; cond_err = |Y_gpu - Y_ref| / (omega sum_r |R_r| / |Lambda_r - omega^2|), 1".to_string()),
        ("reference".to_string(), "cpu-f64".to_string()),
        ("backend".to_string(), gpu_desc.clone()),
        ("params_source".to_string(), plan.params_source.clone()),
    ];
    let mut text = csv::metadata(&meta);
    text.push_str("model,freq_hz,rel_err,cond_err\n");
    for o in &outcomes {
        for ((f, r), c) in freqs.iter().zip(&o.errors.rel).zip(&o.errors.cond) {
            let _ = writeln!(text, "{},{},{},{}", o.model, f, r, c);
        }
    }
    out.write("verify.csv", text.as_bytes())?;
    out.write("verify.txt", report.as_bytes())?;
    let curves: Vec<plot::ErrorCurve> = outcomes
        .iter()
        .flat_map(|o| {
            [
                plot::ErrorCurve {
                    label: format!("{} condition-normalised", o.model),
                    freqs_hz: &freqs,
                    values: &o.errors.cond,
                },
                plot::ErrorCurve {
                    label: format!("{} relative", o.model),
                    freqs_hz: &freqs,
                    values: &o.errors.rel,
                },
            ]
        })
        .collect();
    let png = out.temp_path("verify.png");
    plot::errors(
        &png,
        &format!("GPU against the f64 reference: {gpu_desc}"),
        &curves,
        tol_cond,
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
