//! `tiresweep sweep`: both models over a frequency grid, CSV per model and
//! the magnitude/phase plot with the infinite-plate level.

use super::measured::{self, MeasuredFrfArgs};
use super::uff::UffArgs;
use super::{check_memory, memory_limit_bytes, progress_bar, ModelChoice, Plan};
use crate::io::uff::Encoding;
use crate::io::{csv, Staged};
use crate::model::{infinite, plate};
use crate::plot;
use crate::problem::{Model, Problem, Strategy, Sum};
use crate::sweep::Backend;
use anyhow::Result;
use num_complex::Complex64;
use std::fmt::Write as _;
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
        super::check_backend(plan, &m)?;
        m.check_budget(memory_limit_bytes())
            .map_err(super::flag_hint)?;
    }
    Ok(())
}

/// The problems of the plan for `model`, each summed as the configuration
/// decides ([`crate::params::Config::problem`]) within the memory budget.
/// A sum that runs on the CPU in f64 whatever the backend refuses an
/// explicit request for the GPU.
pub fn problems(model: ModelChoice, plan: &Plan) -> Result<Vec<Problem>> {
    let mut out = Vec::new();
    for m in models(model, plan) {
        super::check_backend(plan, &m)?;
        out.push(
            plan.config
                .problem(m, memory_limit_bytes())
                .map_err(super::flag_hint)?,
        );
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
    let (y, secs, _) = evaluate_reported(backend, problem, omegas, quiet)?;
    Ok((y, secs))
}

/// [`evaluate`] with the report of a converged transverse series.
pub fn evaluate_reported(
    backend: &mut dyn Backend,
    problem: &Problem,
    omegas: &[f64],
    quiet: bool,
) -> Result<(
    Vec<Complex64>,
    f64,
    Option<crate::model::exact::Convergence>,
)> {
    let what = match problem.strategy() {
        Strategy::Loaded => format!("loaded {}", problem.model.name()),
        _ => problem.model.name().to_string(),
    };
    let bar = progress_bar(omegas.len() as u64, &what, quiet);
    let t0 = Instant::now();
    let (y, report) = problem.evaluate_reported(backend, omegas, &|n| bar.inc(n))?;
    let secs = t0.elapsed().as_secs_f64();
    bar.finish_and_clear();
    Ok((y, secs, report))
}

/// Metadata words of a converged transverse series.
pub fn convergence_words(r: &crate::model::exact::Convergence) -> String {
    format!(
        "orders n = 1..{} (the most any bin took), estimated tail error {:.2e} of the condition scale (tolerance {:e}){}",
        r.orders,
        r.est_rel,
        r.tol,
        if r.met() {
            ""
        } else {
            "; NOT MET within the order cap"
        }
    )
}

/// The summary line of one evaluation: mode-bin pairs per second for a
/// modal set, the bins and their time otherwise.
fn timing_words(p: &Problem, bins: usize, secs: f64) -> String {
    match &p.sum {
        Sum::Modal(set) => {
            let pairs = set.len() as f64 * bins as f64;
            format!(
                "{}: {} modes x {} bins in {:.3} s ({:.3e} mode-bin pairs/s)",
                p.model.name(),
                set.len(),
                bins,
                secs,
                pairs / secs.max(1e-12)
            )
        }
        Sum::Loaded(l) => format!(
            "loaded {}: {} cells, {} bins in {:.3} s",
            p.model.name(),
            l.patch().cells.len(),
            bins,
            secs
        ),
        Sum::Rolling => format!(
            "{} at {} km/h: {} bins in {:.3} s",
            p.model.label(),
            crate::error::num(p.model.speed_km_h()),
            bins,
            secs
        ),
        Sum::Closed => format!("{}: {} bins in {:.3} s", p.model.label(), bins, secs),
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

/// The cut-ons that bound the ring's validity (docs/model.md §2.2), up to
/// `f_top_hz`: the plate's n = 2, above which waves travel across the tread
/// and the ring (one transverse shape) no longer holds, and, where the
/// points do not see n = 2 (a node, as at the belt centre), the first order
/// they do see.
pub fn validity_cut_ons(
    p: &plate::PlateParams,
    drive: plate::PlatePoint,
    resp: plate::PlatePoint,
    f_top_hz: f64,
) -> Vec<plot::CutOn> {
    let seen = |n| p.order_seen(n, resp.y_m, drive.y_m);
    let mut out = vec![plot::CutOn {
        freq_hz: p.cut_on_hz(2),
        label: format!(
            "n = 2 cut-on, {:.0} Hz{}",
            p.cut_on_hz(2),
            if seen(2) { "" } else { " (node here)" }
        ),
    }];
    if !seen(2) {
        if let Some(n) = (3..=1000).find(|&n| seen(n)) {
            out.push(plot::CutOn {
                freq_hz: p.cut_on_hz(n),
                label: format!("n = {n} cut-on, {:.0} Hz (first seen here)", p.cut_on_hz(n)),
            });
        }
    }
    out.retain(|c| c.freq_hz <= f_top_hz);
    out
}

/// The title of mobility.png: point or transfer mobility, where, and at
/// speed the speed.
fn mobility_title(plan: &Plan) -> String {
    let r = &plan.config.rolling;
    let mut title = mobility_title_at_rest(plan);
    if plan.config.contact.loaded {
        title = format!(
            "{title}, loaded on a {} m × {} m contact patch",
            crate::error::num(plan.config.contact.length_m),
            crate::error::num(plan.config.contact.width_m)
        );
    }
    if r.is_rest() {
        title
    } else {
        format!(
            "{title}, rolling at {} km/h (force and sensor fixed in space)",
            crate::error::num(r.speed_km_h)
        )
    }
}

/// A coordinate for a title: four significant digits.
fn short(x_m: f64) -> String {
    crate::error::num(format!("{x_m:.4e}").parse::<f64>().unwrap_or(x_m))
}

fn mobility_title_at_rest(plan: &Plan) -> String {
    let c = &plan.config;
    let (d, r) = c.plate_points();
    let ring = c.ring_points();
    let point = d.x_m == r.x_m && d.y_m == r.y_m && ring.drive_rad == ring.resp_rad;
    if point {
        format!(
            "Radial point mobility of the tire at x = {} m, y = {} m (ring: θ = {}°)",
            short(d.x_m),
            short(d.y_m),
            crate::problem::degrees(ring.drive_rad)
        )
    } else {
        format!(
            "Radial transfer mobility of the tire: force at ({} m, {} m), response at ({} m, {} m) (ring: {}° to {}°)",
            short(d.x_m),
            short(d.y_m),
            short(r.x_m),
            short(r.y_m),
            crate::problem::degrees(ring.drive_rad),
            crate::problem::degrees(ring.resp_rad)
        )
    }
}

pub(super) fn run(
    model: ModelChoice,
    plan: &Plan,
    measured_args: &MeasuredFrfArgs,
    uff_args: UffArgs,
    dry: bool,
) -> Result<()> {
    let measured = measured_args.load()?;
    if let Some(m) = &measured {
        check_memory(
            &format!(
                "{} measured frequency bins and their results",
                m.freqs_hz.len()
            ),
            (m.freqs_hz.len() as u128).checked_mul(crate::grid::BYTES_PER_BIN),
            "the measured file's bins",
        )?;
    }
    if dry {
        return check(model, plan);
    }
    let c = &plan.config;
    let grid = c.grid()?;
    // On a measurement's own frequencies, or on the grid.
    let (freqs, grid_words) = match &measured {
        Some(m) => (
            m.freqs_hz.clone(),
            format!(
                "{} bins, the measured file's frequencies ({})",
                m.freqs_hz.len(),
                m.source
            ),
        ),
        None => (
            grid.freqs_hz(),
            format!(
                "{} bins, {} to {} Hz, {}",
                grid.bins,
                grid.fmin_hz,
                grid.fmax_hz,
                if c.sweep.log { "log" } else { "linear" }
            ),
        ),
    };
    let omegas: Vec<f64> = freqs
        .iter()
        .map(|f| 2.0 * std::f64::consts::PI * f)
        .collect();
    let problems = problems(model, plan)?;
    // A loaded problem's free tire, at the same points, for its own file
    // and the picture; one entry per problem.
    let frees = problems
        .iter()
        .map(|p| p.free(memory_limit_bytes()))
        .collect::<crate::error::Result<Vec<_>>>()
        .map_err(super::flag_hint)?;
    // Fail on an unwritable output path before any work.
    let mut out = Staged::new(&plan.out, "sweep")?;
    let mut backend = plan.backend.open(plan.quiet)?;
    let backend_desc = backend.describe();
    let mut results = Vec::new();
    let mut reports = Vec::new();
    for (p, free) in problems.iter().zip(&frees) {
        let p = free.as_ref().unwrap_or(p);
        let (y, secs, report) = evaluate_reported(backend.as_mut(), p, &omegas, plan.quiet)?;
        reports.push(report);
        if let Some(r) = &report {
            if !r.met() {
                eprintln!(
                    "warning: {}: the transverse series did not meet its tolerance within {} orders: {}",
                    p.model.name(),
                    r.orders,
                    convergence_words(r)
                );
            }
        }
        if !plan.quiet {
            eprintln!("{}", timing_words(p, omegas.len(), secs));
        }
        results.push(y);
    }
    // Loaded: the loaded mobilities replace the free ones, which are kept
    // for their own files and the picture.
    let mut free_y: Vec<Option<Vec<Complex64>>> = problems.iter().map(|_| None).collect();
    if frees.iter().any(Option::is_some) {
        let runs = |ring: bool| {
            problems
                .iter()
                .any(|p| matches!(p.model, Model::Ring(_)) == ring)
        };
        if let Some(note) = c.loaded_drive_note(runs(true), runs(false)) {
            if !plan.quiet {
                eprintln!("{note}");
            }
        }
    }
    for ((p, y), slot) in problems.iter().zip(results.iter_mut()).zip(&mut free_y) {
        if p.loaded_tire().is_none() {
            continue;
        }
        let (yl, secs, _) = evaluate_reported(backend.as_mut(), p, &omegas, plan.quiet)?;
        if !plan.quiet {
            eprintln!("{}", timing_words(p, omegas.len(), secs));
        }
        *slot = Some(std::mem::replace(y, yl));
    }
    // At speed, the same models at rest, for the picture.
    let mut at_rest = Vec::new();
    if problems.iter().any(|p| p.strategy() == Strategy::Rolling) {
        for p in &problems {
            let rest =
                Problem::new(p.model.at_rest(), memory_limit_bytes()).map_err(super::flag_hint)?;
            let (y, _) = evaluate(backend.as_mut(), &rest, &omegas, plan.quiet)?;
            at_rest.push((rest, y));
        }
    }

    for (i, ((p, y), report)) in problems.iter().zip(&results).zip(&reports).enumerate() {
        let mut meta = vec![
            kv("tiresweep", format!("{} sweep", env!("CARGO_PKG_VERSION"))),
            kv("quantity", "radial mobility Y = v/F (velocity per unit force), time dependence e^{+i omega t}, hysteretic damping"),
            kv("units", csv::SWEEP_UNITS),
        ];
        let this = free_y[i].as_ref();
        meta.extend(p.describe());
        if this.is_some() {
            let ring = matches!(p.model, Model::Ring(_));
            if let Some(note) = c.loaded_drive_note(ring, !ring) {
                meta.push(kv("drive_note", note));
            }
        }
        if let Some(r) = report {
            meta.push(kv("transverse_series", convergence_words(r)));
        }
        meta.push(kv("grid", &grid_words));
        let free_backend = frees[i].as_ref().unwrap_or(p).evaluated_on(&backend_desc);
        meta.push(kv("backend", p.evaluated_on(&backend_desc)));
        meta.push(kv("params_source", &plan.params_source));
        out.write(
            &format!("{}.csv", p.model.name()),
            csv::sweep(&meta, &freqs, y).as_bytes(),
        )?;
        if let Some(yf) = this {
            let mut fmeta = meta.clone();
            fmeta.retain(|(k, _)| k != "contact" && k != "drive_note");
            for (k, v) in fmeta.iter_mut() {
                if k == "backend" {
                    *v = free_backend.clone();
                }
            }
            fmeta.insert(
                3,
                kv("contact", "free tire (no contact patch), at the loaded run's drive and response points, for comparison with "
                    .to_string() + p.model.name() + ".csv"),
            );
            out.write(
                &format!("{}-free.csv", p.model.name()),
                csv::sweep(&fmeta, &freqs, yf).as_bytes(),
            )?;
        }
        if let Some(enc) = uff_args.encoding() {
            // The UFF ID lines hold model, truncation and points; the rest of
            // the metadata goes in the sidecar they name.
            let sidecar = format!("{}-uff.txt", p.model.name());
            let mut text = csv::metadata(&meta);
            let _ = writeln!(
                text,
                "# uff: {}.uff, dataset 58{} (function type 4, FRF), velocity (m/s) over force (N), abscissa frequency (Hz); drive node 1 +Z, response node {} +Z",
                p.model.name(),
                if enc == Encoding::Binary { "b" } else { "" },
                super::uff::header(&p.model, &sidecar).response.node
            );
            out.write(&sidecar, text.as_bytes())?;
            super::uff::write_uff(&mut out, &p.model, &freqs, y, enc, &sidecar)?;
        }
    }
    if let Some(m) = &measured {
        let keep = measured_args.keep(m);
        let meta = vec![
            kv("tiresweep", format!("{} sweep, comparison with a measured FRF", env!("CARGO_PKG_VERSION"))),
            kv("quantity", "level difference model minus measured, 20 log10(rms |Y_model| / rms |Y_meas|) over the bins of each band (kind octave or third, base-10 bands labelled by ISO 266 nominal centres), then per bin (kind bin: 20 log10 |Y_model| - 20 log10 |Y_meas| at nominal_hz = freq_hz)"),
            kv("units", "nominal_hz, lower_hz, upper_hz in Hz (lower inclusive, upper exclusive); diff_db in dB"),
            kv("measured", &m.source),
            kv(
                "bins",
                match measured_args.min_coherence {
                    Some(c) => format!("bins with coherence >= {c} only"),
                    None => "every measured bin".into(),
                },
            ),
            kv("params_source", &plan.params_source),
        ];
        let named: Vec<(&str, &[Complex64])> = problems
            .iter()
            .zip(&results)
            .map(|(p, y)| (p.model.name(), &y[..]))
            .collect();
        let (text, bands) = measured::compare_csv(&meta, m, keep.as_deref(), &named)?;
        out.write("compare.csv", text.as_bytes())?;
        if !plan.quiet {
            for (name, b) in &bands {
                let list: Vec<String> = b
                    .octaves
                    .iter()
                    .map(|o| format!("{} Hz {:+.2} dB", o.nominal_hz, o.diff_db))
                    .collect();
                eprintln!("{name} minus measured, octaves: {}", list.join(", "));
            }
        }
    }
    let mut series: Vec<plot::Series> = problems
        .iter()
        .zip(&results)
        .map(|(p, y)| plot::Series {
            label: match p.strategy() {
                Strategy::Loaded => format!("{}, loaded", p.model.label()),
                Strategy::Rolling => format!(
                    "{} at {} km/h, ground frame",
                    p.model.label(),
                    crate::error::num(c.rolling.speed_km_h)
                ),
                _ => p.model.label(),
            },
            colour: plot::style::model(p.model.name()),
            freqs_hz: &freqs,
            y,
            dashed: false,
        })
        .collect();
    for (p, y) in problems
        .iter()
        .zip(&free_y)
        .filter_map(|(p, y)| y.as_ref().map(|y| (p, y)))
    {
        series.push(plot::Series {
            label: format!("{}, free", p.model.label()),
            colour: plot::style::model(p.model.name()),
            freqs_hz: &freqs,
            y,
            dashed: true,
        });
    }
    for (p, y) in &at_rest {
        series.push(plot::Series {
            label: format!("{} at rest", p.model.label()),
            colour: plot::style::model(p.model.name()),
            freqs_hz: &freqs,
            y,
            dashed: true,
        });
    }
    let (tension, bending) = infinite_plate_refs(&c.plate, &freqs);
    let refs = vec![
        plot::Reference {
            label: "infinite plate (T, s; undamped), docs/model.md §2.1".into(),
            points: &tension,
        },
        plot::Reference {
            label: "infinite plate, pure bending".into(),
            points: &bending,
        },
    ];
    let (drive, resp) = c.plate_points();
    let f_top = freqs.iter().copied().fold(0.0, f64::max);
    let png = out.temp_path("mobility.png")?;
    plot::frf(
        &png,
        &plot::Frf {
            title: mobility_title(plan),
            series,
            refs,
            cut_ons: validity_cut_ons(&c.plate, drive, resp, f_top),
            cut_on_legend: "plate cut-ons bounding the ring (valid below n = 2)".into(),
            log_freq: c.sweep.log || measured.is_some(),
            measured: measured.as_ref().map(|m| plot::Measured {
                label: format!("measured ({})", m.source),
                freqs_hz: &m.freqs_hz,
                y: &m.mobility,
            }),
            coherence: measured.as_ref().and_then(|m| {
                m.coherence.as_deref().map(|values| plot::Coherence {
                    freqs_hz: &m.freqs_hz,
                    values,
                })
            }),
        },
    )?;
    super::commit(out, plan.quiet)?;
    Ok(())
}
