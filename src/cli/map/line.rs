//! `tiresweep map line`: the options checked and the line's model built,
//! then the map computed chunk by chunk and streamed to its `.npy` files.

use super::super::{check_memory, progress_bar, Plan, RespArgs};
use super::{draw_line, line_description, write_line_uff, LineArgs, LineImages, LineJob, MapModel};
use crate::error;
use crate::io::npy::{write_vec, NpyOut};
use crate::io::Staged;
use crate::map::{check_line_model, line_model, LineKind, LineModel, LineSynth};
use crate::modal::level_db;
use crate::plot::Decimated;
use crate::problem::Order;
use crate::sweep::Backend;
use anyhow::{bail, Result};
use num_complex::Complex64;
use std::f64::consts::PI;
use std::fmt::Write as _;

use crate::plot::style::IMAGE_CELLS;

/// The truncation's words, with the speed and the signed orders of a
/// turning tire.
fn rolling_words(c: &crate::params::Config, at_rest: String, model: &LineModel) -> String {
    if c.rolling.is_rest() {
        return at_rest;
    }
    format!(
        "rolling at {} km/h, hoop fraction {}, ground frame (force and grid fixed in space): {}",
        error::num(c.rolling.speed_km_h),
        error::num(c.rolling.hoop_fraction),
        model.describe()
    )
}

/// Validates the options and builds the line's model; `None` for a dry run
/// (every check made, nothing built).
fn build_line(a: &LineArgs, plan: &Plan, dry: bool) -> Result<Option<LineJob>> {
    let c = &plan.config;
    if a.nx == 0 {
        bail!(error::invalid("nx", 0, "must be at least 1 grid point"));
    }
    check_memory(
        "the FFT plans and one line",
        LineSynth::plan_bytes(a.nx),
        "--nx",
    )?;
    let f_top = c.sweep.fmax_hz;
    let gpu = plan.backend.choice == super::super::BackendChoice::Gpu;
    match a.model {
        MapModel::Plate => {
            if dry {
                check_line_model(c, LineKind::Plate, a.y, gpu, &super::super::spell)?;
                return Ok(None);
            }
            let model = line_model(c, LineKind::Plate, a.y, gpu, &super::super::spell)?;
            let (drive, _) = c.plate_points();
            let y = a.y.unwrap_or(0.5 * c.plate.ly_m);
            let p = &c.plate;
            let w_top = 2.0 * PI * f_top;
            let k_free = crate::model::plate::free_wavenumber(p, 1, w_top).unwrap_or(0.0);
            let n_max = c
                .truncation
                .plate_n_max
                .finite_or(crate::model::exact::N_CAP);
            let cut_ons = (1..=n_max)
                .map(|n| (n, p.cut_on_hz(n)))
                .take_while(|&(_, fc)| fc <= f_top)
                .take(8)
                .map(|(n, fc)| {
                    let node = if p.order_seen(n, y, drive.y_m) {
                        ""
                    } else {
                        " (node on this line)"
                    };
                    (fc, format!("n = {n} cut-on, {fc:.0} Hz{node}"))
                })
                .collect();
            let basis = crate::problem::basis_words(c.truncation.basis);
            let truncation = match c.truncation.plate_m_max {
                Order::Exact => format!("exact in m (closed form), n = 1..{n_max}, basis {basis}"),
                Order::Finite(m) => format!(
                    "m = 0..{m}, n = 1..{n_max}, {} (m, n) pairs, basis {basis}",
                    crate::problem::thousands((m as u128 + 1) * n_max as u128)
                ),
            };
            Ok(Some(LineJob {
                kind: a.model,
                name: "map-line-plate",
                nx: a.nx,
                pos: ("x, around the circumference (m)", 1.0, "x_m", "m"),
                k: ("circumferential wavenumber k (rad/m)", "k_rad_m", "rad/m"),
                k_vis: 1.5 * k_free.max(4.0 * p.k_m(1)),
                cut_ons,
                notes: vec![format!(
                    "force at x0 = {} m, y0 = {} m; line at y = {y} m",
                    drive.x_m, drive.y_m
                )],
                truncation: rolling_words(c, truncation, &model),
                speed_km_h: (!c.rolling.is_rest()).then_some(c.rolling.speed_km_h),
                model,
            }))
        }
        MapModel::Ring => {
            if dry {
                check_line_model(c, LineKind::Ring, a.y, gpu, &super::super::spell)?;
                return Ok(None);
            }
            let model = line_model(c, LineKind::Ring, a.y, gpu, &super::super::spell)?;
            let drive_rad = c.ring_points().drive_rad;
            let form = c.truncation.pressure;
            // Orders up to the last flexural mode below fmax, and three more.
            let n_top = (1..100_000)
                .take_while(|&n| {
                    let m = crate::model::ring::eigenpairs(&c.ring, form, n)[0];
                    crate::model::freq_and_loss(m.eigenvalue).0 <= f_top
                })
                .last()
                .unwrap_or(1);
            Ok(Some(LineJob {
                kind: a.model,
                name: "map-line-ring",
                nx: a.nx,
                pos: (
                    "θ, around the circumference (degrees)",
                    180.0 / PI,
                    "theta_rad",
                    "rad",
                ),
                k: (
                    "circumferential order n",
                    "order",
                    "circumferential order (1/rad)",
                ),
                k_vis: n_top as f64 + 3.0,
                cut_ons: vec![],
                notes: vec![format!("force at theta* = {} deg", drive_rad.to_degrees())],
                truncation: rolling_words(
                    c,
                    match c.truncation.ring_n_max {
                        Order::Exact => {
                            format!("exact in n (closed form), pressure form {}", form.name())
                        }
                        Order::Finite(n) => format!(
                            "n = 0..{n}, two branches each ({} terms), pressure form {}",
                            2 * (n as u128 + 1),
                            form.name()
                        ),
                    },
                    &model,
                ),
                speed_km_h: (!c.rolling.is_rest()).then_some(c.rolling.speed_km_h),
                model,
            }))
        }
    }
}

/// Computes the map chunk by chunk (about 64 MiB of lines at a time) and
/// streams lines and transforms to their `.npy` files.
fn stream_line(
    job: &LineJob,
    synth: &LineSynth,
    omegas: &[f64],
    backend: &mut dyn Backend,
    out: &mut Staged,
    quiet: bool,
    keep_columns: bool,
) -> Result<LineImages> {
    let nx = job.nx;
    if keep_columns {
        check_memory(
            "the line map held whole for its UFF file",
            (omegas.len() as u128).checked_mul(nx as u128 * 16),
            "--bins or --nx (or drop --uff)",
        )?;
    }
    let per_bin = (nx as u128 * 32 + job.model.orders() as u128 * 16).max(1);
    let chunk = ((64u128 << 20) / per_bin).clamp(1, 4096) as usize;
    check_memory(
        "one chunk of the line map",
        Some(per_bin * chunk as u128),
        "--nx",
    )?;
    let ks = synth.wavenumbers(job.model.period());
    let half = nx / 2;
    let n_pos = ks[half..]
        .iter()
        .take_while(|&&k| k <= job.k_vis)
        .count()
        .max(2)
        .min(nx - half);
    // At rest |K| is even in k and the picture shows k ≥ 0; at speed the
    // Doppler-split branches differ, and both signs are shown.
    let k_lo = if job.speed_km_h.is_some() {
        half - (n_pos - 1).min(half)
    } else {
        half
    };
    let n_kcols = half + n_pos - k_lo;
    let shape = [omegas.len() as u64, nx as u64];
    let mut y_npy = NpyOut::<Complex64>::create(out, &format!("{}.npy", job.name), &shape)?;
    let mut k_npy = NpyOut::<Complex64>::create(out, &format!("{}-k.npy", job.name), &shape)?;
    let mut images = LineImages {
        line: Decimated::new(omegas.len(), nx, IMAGE_CELLS),
        k: Decimated::new(omegas.len(), n_kcols, IMAGE_CELLS),
        k_lo,
        n_kcols,
        columns: if keep_columns {
            vec![Vec::with_capacity(omegas.len()); nx]
        } else {
            Vec::new()
        },
    };
    let bar = progress_bar(omegas.len() as u64, "map line", quiet);
    for (ci, w) in omegas.chunks(chunk).enumerate() {
        let lines = job.model.lines(backend, synth, w)?;
        for (i, y) in lines.iter().enumerate() {
            let b = ci * chunk + i;
            crate::problem::check_finite(job.kind.title(), &w[i..=i], &y[..])
                .map_err(|e| anyhow::anyhow!("{e} (bin {b} of the line map)"))?;
            let k = synth.transform(y);
            for (col, v) in images.columns.iter_mut().zip(y) {
                col.push(*v);
            }
            y_npy.push_all(y)?;
            k_npy.push_all(&k)?;
            images
                .line
                .offer(b, &y.iter().map(|v| level_db(*v)).collect::<Vec<_>>());
            images.k.offer(
                b,
                &k[k_lo..k_lo + n_kcols]
                    .iter()
                    .map(|v| level_db(*v))
                    .collect::<Vec<_>>(),
            );
        }
        bar.inc(w.len() as u64);
    }
    bar.finish_and_clear();
    y_npy.finish()?;
    k_npy.finish()?;
    Ok(images)
}

pub(super) fn line(a: LineArgs, dry: bool) -> Result<()> {
    let plan = a.common.plan(
        &a.grid,
        &a.drive,
        &RespArgs::default(),
        a.backend.plan(),
        super::super::Uses::models(match a.model {
            MapModel::Plate => super::super::ModelChoice::Plate,
            MapModel::Ring => super::super::ModelChoice::Ring,
        }),
    )?;
    super::super::refuse_loaded(&plan, "map line")?;
    let Some(job) = build_line(&a, &plan, dry)? else {
        return Ok(());
    };
    let grid = plan.config.grid()?;
    let (freqs, omegas) = (grid.freqs_hz(), grid.omegas_rad_s());
    let synth = LineSynth::new(job.nx).map_err(anyhow::Error::new)?;
    let mut out = Staged::new(&plan.out, "map-line")?;
    let mut backend = plan.backend.open(plan.quiet)?;
    let encoding = a.uff.encoding();
    let mut images = stream_line(
        &job,
        &synth,
        &omegas,
        backend.as_mut(),
        &mut out,
        plan.quiet,
        encoding.is_some(),
    )?;
    if let Some(enc) = encoding {
        let columns = std::mem::take(&mut images.columns);
        write_line_uff(&job, &synth, &freqs, columns, enc, &mut out)?;
    }
    let ks = synth.wavenumbers(job.model.period());
    write_vec(&mut out, &format!("{}-freq_hz.npy", job.name), &freqs)?;
    write_vec(
        &mut out,
        &format!("{}-{}.npy", job.name, job.pos.2),
        &synth.positions(job.model.period()),
    )?;
    write_vec(&mut out, &format!("{}-{}.npy", job.name, job.k.1), &ks)?;
    let mut meta = line_description(&job, &backend.describe(), &plan.params_source);
    if encoding.is_some() {
        let _ = writeln!(
            meta,
            "{}.uff: UFF dataset 58{} per grid point (function type 4, FRF), velocity (m/s) over force (N), abscissa frequency (Hz); response node = grid index + 1, +Z; drive reference node 1, +Z",
            job.name,
            if encoding == Some(crate::io::uff::Encoding::Binary) { "b" } else { "" }
        );
    }
    out.write(&format!("{}.txt", job.name), meta.as_bytes())?;
    draw_line(&job, &images, &ks, &freqs, &mut out)?;
    super::super::commit(out, plan.quiet)
}
