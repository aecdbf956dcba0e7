//! `tiresweep transient`: the response to an impulse, a hammer pulse or a
//! force history by modal superposition in time, at the response point
//! (CSV, NPY, UFF 58 type 1, `transient.png`) and along the circumference
//! (`transient-map.npy`, `transient-map.png`).

use super::uff::UffArgs;
use super::{
    check_memory, memory_limit_bytes, progress_bar, BackendArgs, BackendChoice, DriveArgs,
    GridArgs, ModelArgs, ModelChoice, RespArgs, Uses,
};
use crate::error::{self, Error};
use crate::io::uff::{self, Axis, Dataset58, Encoding};
use crate::io::{csv, npy, Staged};
use crate::model::transient as tm;
use crate::plot;
use crate::problem::Model;
use crate::sweep::gpu::Precision;
use crate::transient::{self, cpu::CpuTime, Force, Kept, Record, Response, TimeBackend};
use anyhow::{bail, Context, Result};
use clap::Args;
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// Samples per second when the force does not set them.
pub const DEFAULT_RATE_HZ: f64 = 100_000.0;
/// Record length, s.
pub const DEFAULT_DURATION_S: f64 = 0.05;
/// The largest force file read, bytes.
pub const MAX_FORCE_BYTES: u64 = crate::io::MAX_MEASURED_BYTES;

/// Options of `tiresweep transient`.
#[derive(Debug, Args)]
pub(super) struct TransientArgs {
    /// Which model.
    #[arg(long, value_enum, default_value = "both")]
    model: ModelChoice,
    /// The force: `impulse` (1 N s at t = 0), `hann:DURATION` or
    /// `halfsine:DURATION` (a hammer pulse of that duration in s, peak 1 N),
    /// or FILE: a CSV `time_s,force_n` or a UFF 58 time history (function
    /// type 1; `FILE#K` for the K-th dataset), evenly spaced, linear
    /// between samples.
    #[arg(long, value_name = "FORCE", default_value = "halfsine:0.5e-3")]
    force: String,
    /// Record length, s (from t = 0, or from a force file's first time).
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    duration: Option<f64>,
    /// Samples per second, Hz (default 100000; a force file sets its own).
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    rate: Option<f64>,
    /// Keep the modes with natural frequency at or below this, Hz; the rest
    /// join the quasi-static residual. Default: the lower of 0.5 x the
    /// Nyquist frequency and 4 x the pulse's bandwidth (its first spectral
    /// zero).
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    f_cut: Option<f64>,
    /// Points of the space-time map around the circumference.
    #[arg(long, value_name = "N", default_value = "360")]
    map_points: usize,
    #[command(flatten)]
    common: ModelArgs,
    #[command(flatten)]
    drive: DriveArgs,
    #[command(flatten)]
    resp: RespArgs,
    #[command(flatten)]
    backend: BackendArgs,
    #[command(flatten)]
    uff: UffArgs,
}

/// A library error with the flag behind its parameter.
pub(super) fn flagged(e: Error) -> anyhow::Error {
    let flag = match &e {
        Error::InvalidParameter { name, .. } => match name.as_str() {
            "duration_s" => Some("--duration"),
            "rate_hz" => Some("--rate"),
            "force.duration_s" => Some("--force"),
            "cutoff_hz" => Some("--f-cut"),
            "truncation.plate_m_max" => Some("--m-max"),
            "truncation.ring_n_max" => Some("--ring-n-max"),
            _ => None,
        },
        Error::TooLarge { .. } => Some("reduce --duration, --rate, --map-points or the truncation"),
        _ => None,
    };
    match flag {
        Some(f) => anyhow::Error::new(e).context(f.to_string()),
        None => anyhow::Error::new(e),
    }
}

/// `impulse`, `hann:T`, `halfsine:T`, or a file (read here).
fn parse_force(spec: &str) -> Result<Force> {
    let pulse = |kind: &str, rest: &str| -> Result<f64> {
        rest.trim().parse::<f64>().map_err(|_| {
            anyhow::anyhow!("--force {kind}:DURATION takes a duration in s, found `{rest}`")
        })
    };
    let force = if spec == "impulse" {
        Force::Impulse
    } else if let Some(rest) = spec.strip_prefix("hann:") {
        Force::Hann {
            duration_s: pulse("hann", rest)?,
        }
    } else if let Some(rest) = spec.strip_prefix("halfsine:") {
        Force::HalfSine {
            duration_s: pulse("halfsine", rest)?,
        }
    } else {
        read_force_file(spec)?
    };
    force.validate().map_err(flagged)?;
    Ok(force)
}

/// A CSV `time_s,force_n` or a UFF 58 time history (`FILE`, `FILE#K`).
fn read_force_file(spec: &str) -> Result<Force> {
    let (path, selection) = uff::parse_source(spec)?;
    let p = Path::new(&path);
    let bytes =
        crate::io::read_limited_bytes(p, MAX_FORCE_BYTES, "force file").context("--force")?;
    let is_csv = p
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
    if is_csv {
        if selection != uff::Selection::Only {
            bail!("--force {spec}: a CSV holds one history; `#K` and `@...` select UFF datasets");
        }
        let text =
            String::from_utf8(bytes).map_err(|_| anyhow::anyhow!("{path} is not UTF-8 text"))?;
        let (t, f, lines) = transient::force::parse_csv(crate::io::strip_bom(&text), &path)?;
        return Ok(Force::from_history(&t, &f, &path, |k| {
            lines.get(k).copied()
        })?);
    }
    let sets = uff::read(&bytes, &path)?;
    // The only time history; among several, the only force.
    let ds = uff::select_kind(&sets, selection, &path, uff::Kind::FORCE_HISTORY)?;
    // The quantity must be a force: a displacement, velocity or
    // acceleration history given as a force is refused, not used in N.
    let q = ds.numerator.data_type;
    if !matches!(q, 0 | 1 | 9 | uff::data_type::FORCE) {
        bail!(
            "--force {spec}: the time history is of {} (specific data type {q}), not a force: --force needs a force in N (data type 13, excitation force)",
            uff::data_type_name(q)
        );
    }
    let (t, f) = uff::time_response(ds, &path)?;
    // The line of the data record (record 12), as the UFF reader counts.
    let first_line = ds.origin.map(|o| o.line + 13);
    Ok(Force::from_history(&t, &f, &path, |_| first_line)?)
}

/// The backend of the time sums. f32 only on the GPU (the f64 kernel would
/// need transcendental functions, which some drivers get wrong).
fn open_backend(b: &BackendArgs, quiet: bool) -> Result<Box<dyn TimeBackend>> {
    if b.backend != BackendChoice::Cpu && b.plan().precision == Precision::F64 {
        bail!("--precision f64: the transient's GPU kernel runs in f32 only (use --backend cpu for the f64 reference)");
    }
    let backend: Box<dyn TimeBackend> = match b.backend {
        BackendChoice::Cpu => Box::new(CpuTime),
        choice => match crate::sweep::gpu::transient::open(
            choice == BackendChoice::Gpu,
            super::memory_limit_bytes(),
        ) {
            Ok(g) => Box::new(g),
            Err(e) if choice == BackendChoice::Gpu => {
                return Err(anyhow::Error::new(e).context("--backend gpu"))
            }
            Err(Error::Gpu(e)) if !e.auto_falls_back() => return Err(Error::Gpu(e).into()),
            Err(e) => {
                if !quiet {
                    eprintln!("auto: {e}; using the CPU");
                }
                Box::new(CpuTime)
            }
        },
    };
    if !quiet {
        eprintln!("backend: {}", backend.describe());
    }
    Ok(backend)
}

fn kv(k: &str, v: impl ToString) -> (String, String) {
    (k.to_string(), v.to_string())
}

/// The CSV header.
pub const HEADER: &str = "time_s,force_n,velocity_m_s,displacement_m,acceleration_m_s2";

fn damping(model: &Model) -> &'static str {
    match model {
        Model::Plate(_) => tm::PLATE_DAMPING,
        Model::Ring(_) => tm::RING_DAMPING,
    }
}

/// What the force's representation means, for metadata.
fn force_notes(force: &Force) -> String {
    match force {
        Force::Impulse => "the response is the impulse response (per N s); its value at t = 0 is the limit t -> 0+; force_n holds the impulse as 1/dt at t = 0; the residual and J0 terms are delta functions at t = 0, not sampled: x += F delta(t), v += J0 delta(t) + F delta'(t), a += J1 delta(t) + J0 delta'(t) + F delta''(t)".into(),
        Force::Hann { .. } => "each mode's response to the pulse in closed form (exact at every sample); residual terms with the pulse's exact derivatives".into(),
        Force::HalfSine { .. } => "each mode's response to the pulse in closed form (exact at every sample); residual terms with the pulse's exact derivatives (the mean of both sides where the derivative jumps, at t = 0 and T; the delta terms of F f'' at t = 0 and T are not sampled)".into(),
        Force::Samples { .. } => "the force is linear between samples (first-order hold) and zero outside the file; each response is exact for that force (modal kernels of the hold, convolved with the samples, FFT-based for long forces, padded so nothing wraps); residual terms with central differences of the samples".into(),
    }
}

fn csv_text(meta: &[(String, String)], times: &[f64], force: &[f64], r: &Response) -> String {
    let mut s = csv::metadata(meta);
    s.push_str(HEADER);
    s.push('\n');
    for k in 0..times.len() {
        let _ = writeln!(
            s,
            "{},{},{},{},{}",
            times[k], force[k], r.vel_m_s[k], r.disp_m[k], r.acc_m_s2[k]
        );
    }
    s
}

/// UFF 58 time histories (function type 1): the force and the three
/// responses, drive node 1 +Z, response node 1 (point) or 2 (transfer).
fn uff_bytes(
    model: &Model,
    times: &[f64],
    force: &Force,
    force_n: &[f64],
    r: &Response,
    enc: Encoding,
) -> Result<Vec<u8>> {
    let sidecar = format!("transient-{}.csv", model.name());
    let header = |resp_node: i64, what: &str| {
        super::uff::header_for(
            model,
            &format!("transient {what} (viscous equivalent)"),
            &sidecar,
            resp_node,
        )
    };
    let node = super::uff::response_node(model);
    let impulse = matches!(force, Force::Impulse);
    let mut out = Vec::new();
    let mut push = |ds: Dataset58| -> Result<()> {
        out.extend(uff::write(&ds, enc)?);
        Ok(())
    };
    let mut f = Dataset58::time_response(&header(1, "force"), times, force_n);
    f.numerator = Axis::new(uff::data_type::FORCE, "Force", "N");
    f.denominator = Axis::unused();
    push(f)?;
    for (what, dt, label, unit, v) in [
        (
            "velocity",
            uff::data_type::VELOCITY,
            "Velocity",
            "m/s",
            &r.vel_m_s,
        ),
        (
            "displacement",
            uff::data_type::DISPLACEMENT,
            "Displacement",
            "m",
            &r.disp_m,
        ),
        (
            "acceleration",
            uff::data_type::ACCELERATION,
            "Acceleration",
            "m/s^2",
            &r.acc_m_s2,
        ),
    ] {
        let mut d = Dataset58::time_response(&header(node, what), times, v);
        d.numerator = Axis::new(dt, label, unit);
        if !impulse {
            d.denominator = Axis::unused();
        }
        push(d)?;
    }
    Ok(out)
}

/// One model's results.
struct Run {
    model: Model,
    kept: Kept,
    response: Response,
    map: Vec<f64>,
    secs: f64,
}

pub(super) fn run(a: TransientArgs, dry: bool) -> Result<()> {
    let plan = a.common.plan(
        &GridArgs::default(),
        &a.drive,
        &a.resp,
        a.backend.plan(),
        Uses::models(a.model),
    )?;
    super::refuse_rolling(&plan, "transient")?;
    let force = parse_force(&a.force)?;
    let rate = match (force.own_rate_hz(), a.rate) {
        (Some(_), Some(_)) => bail!(
            "--rate is set by the force file ({}); it is not used with one",
            a.force
        ),
        (Some(r), None) => r,
        (None, r) => r.unwrap_or(DEFAULT_RATE_HZ),
    };
    let duration = a.duration.unwrap_or(DEFAULT_DURATION_S);
    let record = Record::new(force.start_s(), duration, rate).map_err(flagged)?;
    force.check_record(&record).map_err(flagged)?;
    let cutoff = a
        .f_cut
        .unwrap_or_else(|| transient::default_cutoff_hz(&record, &force));
    error::positive("cutoff_hz", cutoff).map_err(flagged)?;
    if a.map_points < 2 {
        bail!("--map-points must be at least 2, found {}", a.map_points);
    }
    let c = &plan.config;
    let mut models = Vec::new();
    if a.model.ring() {
        models.push(c.ring_model());
    }
    if a.model.plate() {
        models.push(c.plate_model());
    }
    let budget = memory_limit_bytes();
    let n = record.n_samples;
    let force_len = n + 1;
    for m in &models {
        m.check_budget(budget).map_err(super::flag_hint)?;
        if m.is_exact() {
            return Err(flagged(error::invalid(
                match m {
                    Model::Plate(_) => "truncation.plate_m_max",
                    Model::Ring(_) => "truncation.ring_n_max",
                },
                "inf",
                "is a closed-form sum over every order; the time domain sums modes: give a finite truncation",
            )));
        }
    }
    check_memory(
        &format!(
            "{} models' responses of {n} samples and their {} x {n} maps",
            models.len(),
            a.map_points
        ),
        Some(
            models.len() as u128
                * (transient::response_bytes(n, force_len)
                    + transient::map_bytes(n, a.map_points, force_len)
                    + n as u128 * 200),
        ),
        "--duration, --rate or --map-points",
    )?;
    if dry {
        return Ok(());
    }
    let mut out = Staged::new(&plan.out, "transient")?;
    let mut backend = open_backend(&a.backend, plan.quiet)?;
    let backend_desc = backend.describe();
    let force_n = {
        let mut v = force.samples(&record);
        v.truncate(n);
        v
    };
    let times = record.times();
    let mut runs = Vec::new();
    for m in models {
        let kept =
            transient::time_modes(&m, cutoff, record.nyquist_hz(), budget).map_err(flagged)?;
        let bar = progress_bar(n as u64, m.name(), plan.quiet);
        let t0 = Instant::now();
        let response =
            transient::respond(backend.as_mut(), &kept, &force, &record, &|k| bar.inc(k))
                .map_err(flagged)?;
        let secs = t0.elapsed().as_secs_f64();
        bar.finish_and_clear();
        let mbar = progress_bar(
            transient::map_orders(&m),
            &format!("{} map", m.name()),
            plan.quiet,
        );
        let map = transient::line_map(&m, &force, &record, cutoff, a.map_points, budget, &|k| {
            mbar.inc(k)
        })
        .map_err(flagged)?;
        mbar.finish_and_clear();
        if !plan.quiet {
            eprintln!(
                "{}: {} modes kept at or below {} Hz ({} left out, a residual of {:.4e} m/N), {} samples in {:.3} s ({:.3e} mode-sample pairs/s)",
                m.name(),
                kept.n_kept(),
                error::num(cutoff),
                kept.n_left,
                kept.residual_m_n,
                n,
                secs,
                kept.n_kept() as f64 * n as f64 / secs.max(1e-12)
            );
        }
        runs.push(Run {
            model: m,
            kept,
            response,
            map,
            secs,
        });
    }

    let cutoff_words = transient::cutoff_words(&record, &force, cutoff, a.f_cut.is_some());
    for r in &runs {
        let name = r.model.name();
        let mut meta = vec![
            kv("tiresweep", format!("{} transient", env!("CARGO_PKG_VERSION"))),
            kv("quantity", "radial response at the response point to the force at the drive point, by modal superposition in time, VISCOUS damping (declared below)"),
            kv("units", "time_s in s; force_n in N; velocity_m_s in m/s; displacement_m in m; acceleration_m_s2 in m/s^2 (per N s of impulse for an impulse)"),
        ];
        meta.extend(r.model.describe());
        meta.push(kv("damping", damping(&r.model)));
        meta.push(kv("force", force.describe()));
        meta.push(kv("force representation", force_notes(&force)));
        meta.push(kv(
            "record",
            format!(
                "{} samples from t = {} s every {} s ({} Hz, Nyquist {} Hz)",
                n,
                error::num(record.t0_s),
                error::num(record.dt_s()),
                error::num(record.rate_hz),
                error::num(record.nyquist_hz())
            ),
        ));
        meta.push(kv("cut-off", &cutoff_words));
        meta.extend(r.kept.describe());
        meta.push(kv(
            "backend",
            format!("{backend_desc}; {:.3} s for the point response", r.secs),
        ));
        meta.push(kv(
            "map",
            format!(
                "transient-map.npy, on the CPU in f64 ({} points)",
                a.map_points
            ),
        ));
        meta.push(kv("params_source", &plan.params_source));
        out.write(
            &format!("transient-{name}.csv"),
            csv_text(&meta, &times, &force_n, &r.response).as_bytes(),
        )?;
        let mut arr =
            npy::NpyOut::<f64>::create(&mut out, &format!("transient-{name}.npy"), &[n as u64, 5])?;
        for k in 0..n {
            arr.push_all(&[
                times[k],
                force_n[k],
                r.response.vel_m_s[k],
                r.response.disp_m[k],
                r.response.acc_m_s2[k],
            ])?;
        }
        arr.finish()?;
        if let Some(enc) = a.uff.encoding() {
            out.write(
                &format!("transient-{name}.uff"),
                &uff_bytes(&r.model, &times, &force, &force_n, &r.response, enc)?,
            )?;
        }
    }

    // The map: [models, samples, positions], ring first.
    let angles = transient::map_angles_deg(a.map_points);
    let mut arr = npy::NpyOut::<f64>::create(
        &mut out,
        "transient-map.npy",
        &[runs.len() as u64, n as u64, a.map_points as u64],
    )?;
    for r in &runs {
        arr.push_all(&r.map)?;
    }
    arr.finish()?;
    npy::write_vec(&mut out, "transient-map-time_s.npy", &times)?;
    npy::write_vec(&mut out, "transient-map-angle_deg.npy", &angles)?;
    let mut txt = String::new();
    let _ = writeln!(
        txt,
        "transient-map.npy: float64 [models, samples, positions] = [{}, {n}, {}], radial velocity in m/s along the circumference through the response point (the plate at the response's y), models in order: {}",
        runs.len(),
        a.map_points,
        runs.iter().map(|r| r.model.name()).collect::<Vec<_>>().join(", ")
    );
    let _ = writeln!(txt, "transient-map-time_s.npy: the sample times, s; transient-map-angle_deg.npy: positions, degrees from the drive point (-180 + 360 j / positions), the plate's x = x0 + angle / 360 * l_x");
    let _ = writeln!(txt, "force: {}; cut-off: {cutoff_words}; each circumferential order's modes in time (CPU, f64), left-out modes as their quasi-static residual; damping viscous, as the CSVs declare", force.describe());
    out.write("transient-map.txt", txt.as_bytes())?;

    let curves: Vec<plot::TimeCurve> = runs
        .iter()
        .map(|r| plot::TimeCurve {
            label: format!(
                "{} ({} modes kept at or below {} Hz, residual {:.3e} m/N)",
                r.model.name(),
                r.kept.n_kept(),
                error::num(cutoff),
                r.kept.residual_m_n
            ),
            model: r.model.name(),
            time_s: &times,
            vel_m_s: &r.response.vel_m_s,
        })
        .collect();
    let force_plot = plot::TimeForce {
        label: force.describe(),
        time_s: &times,
        force_n: &force_n,
        impulse: matches!(force, Force::Impulse),
        window_s: match force {
            Force::Hann { duration_s } | Force::HalfSine { duration_s } => {
                Some((0.0, (5.0 * duration_s).max(1e-3).min(record.duration_s())))
            }
            _ => None,
        },
    };
    let png = out.temp_path("transient.png")?;
    plot::transient(
        &png,
        "Radial velocity at the response point (viscous equivalent damping)",
        &force_plot,
        &curves,
    )?;
    let maps: Vec<plot::TimeMap> = runs
        .iter()
        .map(|r| plot::TimeMap {
            label: format!(
                "{}: {} modes at or below {} Hz, the rest quasi-static",
                r.model.name(),
                r.kept.n_kept(),
                error::num(cutoff)
            ),
            angles_deg: &angles,
            time_s: &times,
            vel_m_s: &r.map,
        })
        .collect();
    let png = out.temp_path("transient-map.png")?;
    plot::transient_map(
        &png,
        &format!(
            "Radial velocity around the circumference after the impact ({})",
            force.kind()
        ),
        &maps,
    )?;
    super::commit(out, plan.quiet)?;
    Ok(())
}
