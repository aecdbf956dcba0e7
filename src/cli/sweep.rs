//! `tiresweep sweep`: both models over a frequency grid, CSV per model and
//! the magnitude/phase plot with the infinite-plate level.

use super::{check_memory, progress_bar, ModelChoice, Plan};
use crate::io::{csv, Staged};
use crate::modal::ModalSet;
use crate::model::{infinite, plate, ring};
use crate::plot;
use crate::sweep::Backend;
use anyhow::Result;
use num_complex::Complex64;
use std::time::Instant;

/// The modal set of one model for the plan, with the metadata that
/// describes it.
pub struct Problem {
    /// `ring` or `plate`.
    pub model: &'static str,
    /// The modal set.
    pub set: ModalSet,
    /// Metadata lines describing the model, truncation and points.
    pub meta: Vec<(String, String)>,
}

fn kv(k: &str, v: impl ToString) -> (String, String) {
    (k.to_string(), v.to_string())
}

/// The plate problem of the plan.
pub fn plate_problem(plan: &Plan) -> Result<Problem> {
    let c = &plan.config;
    let trunc = c.plate_truncation();
    super::check_plate_memory(
        trunc,
        "--m-max or --n-max (truncation.plate_m_max, truncation.plate_n_max)",
    )?;
    let (drive, resp) = c.plate_points();
    let set = plate::modal_set(&c.plate, trunc, c.truncation.basis, drive, resp);
    let p = &c.plate;
    let meta = vec![
        kv("model", "plate (orthotropic thin plate under tension on a Winkler foundation)"),
        kv(
            "truncation",
            format!(
                "m = 0..{}, n = 1..{}, {} (m, n) pairs, basis {}",
                trunc.m_max,
                trunc.n_max,
                set.len(),
                match c.truncation.basis {
                    plate::Basis::Full => "full (cos + sin)",
                    plate::Basis::Cos => "cos (source's cosine family)",
                }
            ),
        ),
        kv("drive", format!("x0 = {} m, y0 = {} m", drive.x_m, drive.y_m)),
        kv("response", format!("x = {} m, y = {} m", resp.x_m, resp.y_m)),
        kv(
            "params",
            format!(
                "lx_m={} ly_m={} rho_h_kg_m2={} tx_n_m={} ty_n_m={} bx_nm={} by_nm={} bxy_nm={} s_n_m3={} eta_tx={} eta_ty={} eta_bx={} eta_by={} eta_bxy={} eta_s={}",
                p.lx_m, p.ly_m, p.rho_h_kg_m2, p.tx_n_m, p.ty_n_m, p.bx_nm, p.by_nm, p.bxy_nm, p.s_n_m3,
                p.eta_tx, p.eta_ty, p.eta_bx, p.eta_by, p.eta_bxy, p.eta_s
            ),
        ),
    ];
    Ok(Problem {
        model: "plate",
        set,
        meta,
    })
}

/// The ring problem of the plan.
pub fn ring_problem(plan: &Plan) -> Result<Problem> {
    let c = &plan.config;
    let n_max = c.truncation.ring_n_max;
    check_memory(
        &format!("ring modal set with n_max = {n_max}"),
        (n_max as u128 + 1).checked_mul(2 * ModalSet::BYTES_PER_MODE as u128),
        "--ring-n-max (truncation.ring_n_max)",
    )?;
    let pts = c.ring_points();
    let set = ring::modal_set(&c.ring, c.truncation.pressure, n_max, pts);
    let r = &c.ring;
    let meta = vec![
        kv("model", "ring (thin ring on an elastic foundation)"),
        kv(
            "truncation",
            format!("n = 0..{n_max}, two branches per n, {} terms, pressure form {}", set.len(), c.truncation.pressure.name()),
        ),
        kv("drive", format!("theta* = {} deg", pts.drive_rad.to_degrees())),
        kv("response", format!("theta = {} deg", pts.resp_rad.to_degrees())),
        kv(
            "params",
            format!(
                "a_m={} b_m={} rho_h_kg_m2={} d_nm={} k_n_m={} p0_pa={} kr_n_m3={} ktheta_n_m3={} eta_d={} eta_k={} eta_p0={} eta_kr={} eta_ktheta={}",
                r.a_m, r.b_m, r.rho_h_kg_m2, r.d_nm, r.k_n_m, r.p0_pa, r.kr_n_m3, r.ktheta_n_m3,
                r.eta_d, r.eta_k, r.eta_p0, r.eta_kr, r.eta_ktheta
            ),
        ),
    ];
    Ok(Problem {
        model: "ring",
        set,
        meta,
    })
}

/// Evaluates a problem with a progress bar; returns the mobilities and the
/// seconds taken.
pub fn evaluate(
    backend: &mut dyn Backend,
    problem: &Problem,
    omegas: &[f64],
    quiet: bool,
) -> Result<(Vec<Complex64>, f64)> {
    let bar = progress_bar(omegas.len() as u64, problem.model, quiet);
    let t0 = Instant::now();
    let y = backend.evaluate(&problem.set, omegas, &|n| bar.inc(n))?;
    let secs = t0.elapsed().as_secs_f64();
    bar.finish_and_clear();
    Ok((y, secs))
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

pub(super) fn run(model: ModelChoice, plan: &Plan) -> Result<()> {
    let c = &plan.config;
    let grid = c.grid()?;
    let freqs = grid.freqs_hz();
    let omegas = grid.omegas_rad_s();
    let mut problems = Vec::new();
    if model.ring() {
        problems.push(ring_problem(plan)?);
    }
    if model.plate() {
        problems.push(plate_problem(plan)?);
    }
    // Fail on an unwritable output path before any work.
    let mut out = Staged::new(&plan.out)?;
    let mut backend = plan.backend.open(plan.quiet)?;
    let backend_desc = backend.describe();
    let mut results = Vec::new();
    for p in &problems {
        let (y, secs) = evaluate(backend.as_mut(), p, &omegas, plan.quiet)?;
        if !plan.quiet {
            let pairs = p.set.len() as f64 * omegas.len() as f64;
            eprintln!(
                "{}: {} modes x {} bins in {:.3} s ({:.3e} mode-bin pairs/s)",
                p.model,
                p.set.len(),
                omegas.len(),
                secs,
                pairs / secs.max(1e-12)
            );
        }
        results.push(y);
    }

    for (p, y) in problems.iter().zip(&results) {
        let mut meta = vec![
            kv("tiresweep", format!("{} sweep", env!("CARGO_PKG_VERSION"))),
            kv("quantity", "radial mobility Y = v/F (velocity per unit force), time dependence e^{+i omega t}, hysteretic damping"),
            kv("units", csv::SWEEP_UNITS),
        ];
        meta.extend(p.meta.iter().cloned());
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
        meta.push(kv("backend", &backend_desc));
        meta.push(kv("params_source", &plan.params_source));
        out.write(
            &format!("{}.csv", p.model),
            csv::sweep(&meta, &freqs, y).as_bytes(),
        )?;
    }
    let series: Vec<plot::Series> = problems
        .iter()
        .zip(&results)
        .map(|(p, y)| plot::Series {
            label: format!("{} ({} modes)", p.model, p.set.len()),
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
    let png = out.temp_path("mobility.png");
    plot::frf(&png, "Radial point mobility of the tire", &series, &refs)?;
    super::commit(out, plan.quiet)?;
    Ok(())
}
