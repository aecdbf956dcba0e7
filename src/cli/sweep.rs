//! `tiresweep sweep`: both models over a frequency grid, CSV per model and
//! the magnitude/phase plot with the infinite-plate level.

use super::{memory_limit_bytes, progress_bar, ModelChoice, Plan};
use crate::io::{csv, Staged};
use crate::model::{infinite, plate};
use crate::plot;
use crate::problem::Problem;
use crate::sweep::Backend;
use anyhow::Result;
use num_complex::Complex64;
use std::time::Instant;

fn kv(k: &str, v: impl ToString) -> (String, String) {
    (k.to_string(), v.to_string())
}

/// The models of the plan for `model`, ring first.
fn models(model: ModelChoice, plan: &Plan) -> Vec<crate::problem::Model> {
    let c = &plan.config;
    let mut models = Vec::new();
    if model.ring() {
        models.push(c.ring_model());
    }
    if model.plate() {
        models.push(c.plate_model());
    }
    models
}

/// Every check [`problems`] makes, without building a modal set.
pub fn check(model: ModelChoice, plan: &Plan) -> Result<()> {
    for m in models(model, plan) {
        if m.is_exact() {
            super::refuse_gpu_for_exact(plan, m.name())?;
        }
        m.check_budget(memory_limit_bytes())
            .map_err(|e| super::flag_hint(e, m.name()))?;
    }
    Ok(())
}

/// The problems of the plan for `model`, their modal sets built within the
/// memory budget. An exact sum runs on the CPU in f64 whatever the backend:
/// asking for the GPU with one is refused.
pub fn problems(model: ModelChoice, plan: &Plan) -> Result<Vec<Problem>> {
    let mut out = Vec::new();
    for m in models(model, plan) {
        if m.is_exact() {
            super::refuse_gpu_for_exact(plan, m.name())?;
        }
        out.push(Problem::new(m, memory_limit_bytes()).map_err(|e| super::flag_hint(e, m.name()))?);
    }
    Ok(out)
}

/// Evaluates a problem with a progress bar; returns the mobilities and the
/// seconds taken.
pub fn evaluate(
    backend: &mut dyn Backend,
    problem: &Problem,
    omegas: &[f64],
    quiet: bool,
) -> Result<(Vec<Complex64>, f64)> {
    let bar = progress_bar(omegas.len() as u64, problem.model.name(), quiet);
    let t0 = Instant::now();
    let y = problem.evaluate(backend, omegas, &|n| bar.inc(n))?;
    let secs = t0.elapsed().as_secs_f64();
    bar.finish_and_clear();
    Ok((y, secs))
}

/// Where a problem was evaluated, for metadata.
pub fn evaluated_on(problem: &Problem, backend_desc: &str) -> String {
    if problem.set.is_some() {
        backend_desc.to_string()
    } else {
        "cpu-f64, closed-form sum over the circumferential order".to_string()
    }
}

/// `(freq_hz, |Y| in m/(N s))` points.
pub type Curve = Vec<(f64, f64)>;

/// The infinite-plate reference curves for the plot: the undamped
/// §2.1 mobility above ω_s, and the pure-bending level.
pub fn infinite_plate_refs(p: &plate::PlateParams, freqs: &[f64]) -> (Curve, Curve) {
    let n = freqs.len();
    let step = (n / 400).max(1);
    let tension: Vec<(f64, f64)> = freqs
        .iter()
        .step_by(step)
        .filter_map(|&f| {
            infinite::mobility_undamped(p, 2.0 * std::f64::consts::PI * f).map(|y| (f, y.norm()))
        })
        .collect();
    let level = infinite::bending_closed_form(p);
    let (lo, hi) = (
        freqs.first().copied().unwrap_or(0.0),
        freqs.last().copied().unwrap_or(1.0),
    );
    (tension, vec![(lo, level), (hi, level)])
}

pub(super) fn run(model: ModelChoice, plan: &Plan, dry: bool) -> Result<()> {
    if dry {
        return check(model, plan);
    }
    let c = &plan.config;
    let grid = c.grid()?;
    let freqs = grid.freqs_hz();
    let omegas = grid.omegas_rad_s();
    let problems = problems(model, plan)?;
    // Fail on an unwritable output path before any work.
    let mut out = Staged::new(&plan.out, "sweep")?;
    let mut backend = plan.backend.open(plan.quiet)?;
    let backend_desc = backend.describe();
    let mut results = Vec::new();
    for p in &problems {
        let (y, secs) = evaluate(backend.as_mut(), p, &omegas, plan.quiet)?;
        if !plan.quiet {
            match &p.set {
                Some(set) => {
                    let pairs = set.len() as f64 * omegas.len() as f64;
                    eprintln!(
                        "{}: {} modes x {} bins in {:.3} s ({:.3e} mode-bin pairs/s)",
                        p.model.name(),
                        set.len(),
                        omegas.len(),
                        secs,
                        pairs / secs.max(1e-12)
                    );
                }
                None => eprintln!(
                    "{}: {} bins in {:.3} s",
                    p.model.label(),
                    omegas.len(),
                    secs
                ),
            }
        }
        results.push(y);
    }

    for (p, y) in problems.iter().zip(&results) {
        let mut meta = vec![
            kv("tiresweep", format!("{} sweep", env!("CARGO_PKG_VERSION"))),
            kv("quantity", "radial mobility Y = v/F (velocity per unit force), time dependence e^{+i omega t}, hysteretic damping"),
            kv("units", csv::SWEEP_UNITS),
        ];
        meta.extend(p.model.describe());
        meta.push(kv(
            "grid",
            format!(
                "{} bins, {} to {} Hz, {}",
                grid.bins,
                grid.fmin_hz,
                grid.fmax_hz,
                if c.sweep.log { "log" } else { "linear" }
            ),
        ));
        meta.push(kv("backend", evaluated_on(p, &backend_desc)));
        meta.push(kv("params_source", &plan.params_source));
        out.write(
            &format!("{}.csv", p.model.name()),
            csv::sweep(&meta, &freqs, y).as_bytes(),
        )?;
    }
    let series: Vec<plot::Series> = problems
        .iter()
        .zip(&results)
        .map(|(p, y)| plot::Series {
            label: p.model.label(),
            freqs_hz: &freqs,
            y,
        })
        .collect();
    let (tension, bending) = infinite_plate_refs(&c.plate, &freqs);
    let refs = [
        plot::Reference {
            label: "infinite plate (T, s; undamped)".into(),
            points: &tension,
        },
        plot::Reference {
            label: "infinite plate, pure bending".into(),
            points: &bending,
        },
    ];
    let png = out.temp_path("mobility.png")?;
    plot::frf(&png, "Radial point mobility of the tire", &series, &refs)?;
    super::commit(out, plan.quiet)?;
    Ok(())
}
