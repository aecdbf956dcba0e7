//! `tiresweep map line` and `tiresweep map surface`: the mobility along the
//! circumference for every bin (with its wavenumber transform), and over
//! the tread at chosen frequencies. Arrays go to `.npy` files, written bin
//! by bin so that memory stays bounded whatever the map's size.

use super::{
    check_memory, progress_bar, BackendArgs, DriveArgs, GridArgs, ModelArgs, Plan, RespArgs,
};
use crate::error;
use crate::io::npy::{write_vec, NpyOut};
use crate::io::Staged;
use crate::map::{self, check_line_model, line_model, LineKind, LineModel, LineSynth};
use crate::modal::level_db;
use crate::plot::{self, Decimated};
use crate::problem::Order;
use crate::sweep::Backend;
use anyhow::{bail, Result};
use clap::{Args, Subcommand, ValueEnum};
use num_complex::Complex64;
use std::f64::consts::PI;
use std::fmt::Write as _;

#[derive(Debug, Subcommand)]
pub(super) enum MapCommand {
    /// Mobility along the circumference (m, or degrees for the ring) at every
    /// frequency bin, and its circumferential wavenumber-frequency transform
    /// (the dispersion picture), as .npy arrays and PNG heatmaps.
    Line(LineArgs),
    /// Mobility of the plate over the tread (x by y) at chosen frequencies:
    /// operating deflection shapes, as .npy arrays and PNG heatmaps.
    Surface(SurfaceArgs),
}

/// Which model a line map is of.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(super) enum MapModel {
    /// The plate, along x at a transverse position y.
    Plate,
    /// The ring, over θ.
    Ring,
}

#[derive(Debug, Args)]
pub(super) struct LineArgs {
    #[command(flatten)]
    common: ModelArgs,
    #[command(flatten)]
    grid: GridArgs,
    #[command(flatten)]
    drive: DriveArgs,
    #[command(flatten)]
    backend: BackendArgs,
    /// Model.
    #[arg(long, value_enum, default_value = "plate")]
    model: MapModel,
    /// Transverse position of the line, m (default: the belt centre l_y/2).
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    y: Option<f64>,
    /// Points around the circumference.
    #[arg(long, default_value_t = 1024)]
    nx: usize,
    #[command(flatten)]
    uff: super::uff::UffArgs,
}

#[derive(Debug, Args)]
pub(super) struct SurfaceArgs {
    #[command(flatten)]
    common: ModelArgs,
    #[command(flatten)]
    drive: DriveArgs,
    #[command(flatten)]
    backend: BackendArgs,
    /// Frequencies, Hz, comma separated.
    #[arg(long, value_delimiter = ',', default_values_t = [150.0, 250.0, 400.0, 880.0, 1500.0], allow_negative_numbers = true)]
    freqs: Vec<f64>,
    /// Points around the circumference.
    #[arg(long, default_value_t = 256)]
    nx: usize,
    /// Points across the tread, edges included (odd: a row on the belt
    /// centre, where the default force is).
    #[arg(long, default_value_t = 49)]
    ny: usize,
}

pub(super) fn run(cmd: MapCommand, dry: bool) -> Result<()> {
    match cmd {
        MapCommand::Line(a) => line(a, dry),
        MapCommand::Surface(a) => surface(a, dry),
    }
}

impl MapModel {
    fn title(self) -> &'static str {
        match self {
            MapModel::Plate => "plate",
            MapModel::Ring => "ring",
        }
    }
}

use crate::plot::style::{IMAGE_CELLS, LINE_WINDOW_DB, SURFACE_WINDOW_DB};

/// A line map, validated: what to compute and how to name and label it.
struct LineJob {
    kind: MapModel,
    model: LineModel,
    /// File prefix, `map-line-plate` or `map-line-ring`.
    name: &'static str,
    nx: usize,
    /// `(axis label, scale from the model's unit, npy suffix, npy unit)`.
    pos: (&'static str, f64, &'static str, &'static str),
    k: (&'static str, &'static str, &'static str),
    /// The largest wavenumber shown in the dispersion picture.
    k_vis: f64,
    /// Cut-on frequencies marked on the dispersion picture.
    cut_ons: Vec<(f64, String)>,
    /// Metadata lines describing the force and the line.
    notes: Vec<String>,
    /// The truncation in words, for metadata and titles.
    truncation: String,
    /// The road speed, km/h, of a turning tire (`None` at rest): the
    /// transform then differs between `±k` and is drawn on both sides.
    speed_km_h: Option<f64>,
}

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
    let gpu = plan.backend.choice == super::BackendChoice::Gpu;
    match a.model {
        MapModel::Plate => {
            if dry {
                check_line_model(c, LineKind::Plate, a.y, gpu, &super::spell)?;
                return Ok(None);
            }
            let model = line_model(c, LineKind::Plate, a.y, gpu, &super::spell)?;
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
                check_line_model(c, LineKind::Ring, a.y, gpu, &super::spell)?;
                return Ok(None);
            }
            let model = line_model(c, LineKind::Ring, a.y, gpu, &super::spell)?;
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

/// The two pictures of a line map, filled bin by bin.
struct LineImages {
    line: Decimated,
    k: Decimated,
    /// First column of the transform shown: wavenumber 0 at rest, `−k_vis`
    /// at speed.
    k_lo: usize,
    /// Columns of the transform shown (up to `k_vis`).
    n_kcols: usize,
    /// Every grid point's mobility over the bins (`[point][bin]`), kept
    /// only when the map is also written as UFF.
    columns: Vec<Vec<Complex64>>,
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

/// `NAME.uff`: one dataset 58 per grid point, response node = grid index + 1
/// (+Z), the drive reference node 1 (+Z); the ID lines name the `.txt`
/// sidecar with the rest of the metadata.
fn write_line_uff(
    job: &LineJob,
    synth: &LineSynth,
    freqs: &[f64],
    columns: Vec<Vec<Complex64>>,
    encoding: crate::io::uff::Encoding,
    out: &mut Staged,
) -> Result<()> {
    use crate::io::uff::{self, Dataset58, Dof, Header};
    let positions = synth.positions(job.model.period());
    let sidecar = format!("{}.txt", job.name);
    let clip = |s: String| -> String { s.chars().take(80).collect() };
    let mut bytes = Vec::new();
    for (j, col) in columns.iter().enumerate() {
        let header = Header {
            id_lines: [
                clip(format!(
                    "tiresweep {} map line ({}) radial mobility, m/(N s)",
                    env!("CARGO_PKG_VERSION"),
                    job.kind.title()
                )),
                clip(job.model.describe()),
                clip(job.notes.join("; ")),
                clip(format!(
                    "grid point {j} of {}: {} = {} {}",
                    job.nx, job.pos.2, positions[j], job.pos.3
                )),
                clip(format!("metadata: {sidecar}")),
            ],
            response: Dof {
                node: j as i64 + 1,
                direction: uff::PLUS_Z,
            },
            reference: Dof {
                node: 1,
                direction: uff::PLUS_Z,
            },
        };
        bytes.extend(uff::write(
            &Dataset58::mobility(&header, freqs, col),
            encoding,
        )?);
    }
    out.write(&format!("{}.uff", job.name), &bytes)
}

/// The `.txt` that describes a line map's arrays.
fn line_description(job: &LineJob, backend_desc: &str, params_source: &str) -> String {
    let name = job.name;
    let mut meta = String::new();
    let _ = writeln!(
        meta,
        "# tiresweep {} map line ({})",
        env!("CARGO_PKG_VERSION"),
        job.kind.title()
    );
    let _ = writeln!(meta, "{name}.npy: complex128 [bins, nx], radial mobility Y = v/F in m/(N s) at (bin, grid point)");
    let _ = writeln!(meta, "{name}-k.npy: complex128 [bins, nx], circumferential transform K_q = (1/nx) sum_j Y_j exp(-2 pi i q j / nx), m/(N s), q from -nx/2 (fftshifted)");
    let _ = writeln!(meta, "{name}-freq_hz.npy: float64 [bins], Hz");
    let _ = writeln!(
        meta,
        "{name}-{}.npy: float64 [nx], {}",
        job.pos.2, job.pos.3
    );
    let _ = writeln!(meta, "{name}-{}.npy: float64 [nx], {}", job.k.1, job.k.2);
    let evaluated = match job.model {
        LineModel::Series(_) => backend_desc.to_string(),
        LineModel::RollingPlate { .. } | LineModel::RollingRing { .. } => {
            "cpu-f64, ground-frame sum over the signed orders at speed".into()
        }
        _ => "cpu-f64, closed-form sum over the circumferential order".into(),
    };
    let _ = writeln!(
        meta,
        "truncation: {}; evaluated on: {evaluated}; parameters: {params_source}",
        job.truncation
    );
    for n in &job.notes {
        let _ = writeln!(meta, "{n}");
    }
    meta
}

/// The position-frequency and wavenumber-frequency pictures.
fn draw_line(
    job: &LineJob,
    images: &LineImages,
    ks: &[f64],
    freqs: &[f64],
    out: &mut Staged,
) -> Result<()> {
    // Cells centred on the samples they show: rows on their bins, columns
    // on their grid points or wavenumbers.
    let rows = |d: &Decimated| -> Vec<f64> {
        (0..d.values.len())
            .map(|r| freqs[d.row_bin(r).min(freqs.len() - 1)])
            .collect()
    };
    let zmax = images.line.finite_max();
    let model = match job.kind {
        MapModel::Plate => "Plate",
        MapModel::Ring => "Ring",
    };
    let step = job.model.period() * job.pos.1 / job.nx as f64;
    let cols = images.line.values.first().map_or(0, |r| r.len());
    plot::heatmap(
        &out.temp_path(&format!("{}.png", job.name))?,
        &plot::Heatmap {
            title: format!(
                "{model} mobility along the circumference, {}\n{}; {} points",
                job.notes.join("; "),
                job.truncation,
                job.nx
            ),
            x_label: job.pos.0.into(),
            y_label: "frequency (Hz)".into(),
            z_label: format!("|Y| (dB re 1 m/(N s)), {LINE_WINDOW_DB} dB window"),
            x_centres: (0..cols)
                .map(|c| images.line.col_index(c, job.nx) as f64 * step)
                .collect(),
            y_centres: rows(&images.line),
            values: &images.line.values,
            z_range: Some((zmax - LINE_WINDOW_DB, zmax)),
            x_step: (job.kind == MapModel::Ring).then_some(45.0),
            ..Default::default()
        },
    )?;
    let kmin = ks[images.k_lo];
    let kmax = ks[images.k_lo + images.n_kcols - 1];
    let zk = images.k.finite_max();
    let kcols = images.k.values.first().map_or(0, |r| r.len());
    let shown = match job.kind {
        MapModel::Plate => format!(
            "{kmin:.0} ≤ k ≤ {kmax:.0} rad/m shown of |k| ≤ {:.0} rad/m",
            ks[0].abs()
        ),
        MapModel::Ring => format!(
            "orders {kmin:.0} ≤ n ≤ {kmax:.0} shown of |n| ≤ {:.0}",
            ks[0].abs()
        ),
    };
    let symmetry = match (job.speed_km_h, job.kind) {
        (None, MapModel::Ring) => "|K| is even in n".to_string(),
        (None, MapModel::Plate) => "|K| is even in k".to_string(),
        (Some(v), _) => format!(
            "rolling at {} km/h: ±k differ, the backward and forward branches split",
            error::num(v)
        ),
    };
    plot::heatmap(
        &out.temp_path(&format!("{}-dispersion.png", job.name))?,
        &plot::Heatmap {
            title: format!(
                "{model}: wavenumber–frequency transform |K| around the circumference, {shown}\n{} ({symmetry})",
                job.notes.join("; ")
            ),
            x_label: job.k.0.into(),
            y_label: "frequency (Hz)".into(),
            z_label: format!("|K| (dB re 1 m/(N s)), {LINE_WINDOW_DB} dB window"),
            x_centres: (0..kcols)
                .map(|c| ks[images.k_lo + images.k.col_index(c, images.n_kcols)])
                .collect(),
            y_centres: rows(&images.k),
            values: &images.k.values,
            z_range: Some((zk - LINE_WINDOW_DB, zk)),
            hlines: job.cut_ons.clone(),
            ..Default::default()
        },
    )
}

fn line(a: LineArgs, dry: bool) -> Result<()> {
    let plan = a.common.plan(
        &a.grid,
        &a.drive,
        &RespArgs::default(),
        a.backend.plan(),
        super::Uses::models(match a.model {
            MapModel::Plate => super::ModelChoice::Plate,
            MapModel::Ring => super::ModelChoice::Ring,
        }),
    )?;
    super::refuse_loaded(&plan, "map line")?;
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
    super::commit(out, plan.quiet)
}

fn surface(a: SurfaceArgs, dry: bool) -> Result<()> {
    let plan: Plan = a.common.plan(
        &GridArgs::default(),
        &a.drive,
        &RespArgs::default(),
        a.backend.plan(),
        super::Uses::models(super::ModelChoice::Plate),
    )?;
    super::refuse_loaded(&plan, "map surface")?;
    let c = &plan.config;
    crate::problem::refuse_converged_n(c, "a surface map", &super::spell)?;
    if a.freqs.is_empty() {
        bail!(error::invalid(
            "freqs",
            "[]",
            "needs at least one frequency"
        ));
    }
    for f in &a.freqs {
        error::non_negative("freqs", *f)?;
    }
    if a.ny < 2 {
        bail!(error::invalid(
            "ny",
            a.ny,
            "must be at least 2 points across the tread"
        ));
    }
    if a.nx == 0 {
        bail!(error::invalid("nx", 0, "must be at least 1 grid point"));
    }
    let exact = c.truncation.plate_m_max == Order::Exact;
    let rolling = !c.rolling.is_rest();
    if rolling {
        // A finite truncation, on the CPU (the line's rules).
        check_line_model(
            c,
            LineKind::Plate,
            None,
            plan.backend.choice == super::BackendChoice::Gpu,
            &super::spell,
        )?;
    }
    if exact {
        super::refuse_gpu_for_exact(&plan, "plate")?;
    }
    let t = c.plate_truncation_or(0);
    if !exact {
        super::check_plate_memory(t, "--m-max or --n-max")?;
    }
    check_memory(
        "one surface (n_max FFT rows and the grid)",
        (a.nx as u128).checked_mul((t.n_max + a.ny) as u128 * 16),
        "--nx, --ny or --n-max",
    )?;
    let mut sorted = a.freqs.clone();
    sorted.sort_by(f64::total_cmp);
    if let Some(w) = sorted.windows(2).find(|w| w[0] == w[1]) {
        bail!(error::invalid(
            "freqs",
            w[0],
            "is given twice; each frequency once"
        ));
    }
    if !exact && plan.backend.choice != super::BackendChoice::Cpu {
        check_memory(
            "the surfaces of every chosen frequency (GPU path)",
            (a.freqs.len() as u128).checked_mul(a.nx as u128 * a.ny as u128 * 16),
            "--freqs, --nx or --ny",
        )?;
    }
    if dry {
        return Ok(());
    }
    let synth = LineSynth::new(a.nx).map_err(anyhow::Error::new)?;
    let (drive, _) = c.plate_points();
    let ys: Vec<f64> = (0..a.ny)
        .map(|l| c.plate.ly_m * l as f64 / (a.ny - 1) as f64)
        .collect();
    let xs = synth.positions(c.plate.lx_m);
    let mut out = Staged::new(&plan.out, "map-surface")?;
    let mut backend = plan.backend.open(plan.quiet)?;
    let backend_desc = if exact {
        "cpu-f64, closed-form sum over the circumferential order".to_string()
    } else if rolling {
        "cpu-f64, ground-frame sum over the signed orders at speed".to_string()
    } else {
        backend.describe()
    };
    let shape = [a.freqs.len() as u64, a.ny as u64, a.nx as u64];
    let mut npy = NpyOut::<Complex64>::create(&mut out, "map-surface.npy", &shape)?;
    let bar = progress_bar(a.freqs.len() as u64, "map surface", plan.quiet);
    // On the CPU: the separable evaluation, frequency by frequency (exact in
    // m, or from the truncation). On the GPU: one line per row through the
    // grouped modal sums, each row's modal set uploaded once for every
    // frequency (the grids of all the chosen frequencies are held in memory).
    let omegas: Vec<f64> = a.freqs.iter().map(|f| 2.0 * PI * f).collect();
    let mut gpu_grids: Vec<Vec<Complex64>> = Vec::new();
    let on_gpu = !exact && !rolling && !backend.is_cpu();
    if on_gpu {
        check_memory(
            "the surfaces of every chosen frequency",
            (a.freqs.len() as u128).checked_mul(a.nx as u128 * a.ny as u128 * 16),
            "--freqs, --nx or --ny",
        )?;
        gpu_grids = vec![Vec::with_capacity(a.nx * a.ny); omegas.len()];
        for &y in &ys {
            let row = map::plate_series(&c.plate, t, c.truncation.basis, drive, y);
            let g = row.orders();
            let sums = backend.group_sums(&row.set, &row.offsets, &omegas, &|_| {})?;
            for (b, &w) in omegas.iter().enumerate() {
                gpu_grids[b].extend(synth.line(&row, &sums[b * g..(b + 1) * g], w));
            }
        }
    }
    let mut pngs = Vec::new();
    for (b, (&f, &w)) in a.freqs.iter().zip(&omegas).enumerate() {
        let grid: Vec<Complex64> = if exact {
            map::surface_exact(&c.plate, t.n_max, c.truncation.basis, drive, &xs, &ys, w)?
        } else if rolling {
            map::surface_rolling(&c.plate, t, drive, c.plate_rotation(), &synth, &ys, w)
        } else if on_gpu {
            std::mem::take(&mut gpu_grids[b])
        } else {
            map::surface(&c.plate, t, c.truncation.basis, drive, &synth, &ys, w)
        };
        crate::problem::check_finite("plate surface", &vec![w; grid.len()], &grid)?;
        npy.push_all(&grid)?;
        let values: Vec<Vec<f64>> = grid
            .chunks(a.nx)
            .map(|r| r.iter().map(|v| level_db(*v)).collect())
            .collect();
        let zmax = plot::finite_max(&values);
        let name = format!("map-surface-{}hz.png", fmt_hz(f));
        let png = out.temp_path(&name)?;
        plot::heatmap(
            &png,
            &plot::Heatmap {
                title: format!(
                    "Plate mobility over the tread at {f} Hz, force at x0 = {} m, y0 = {} m\n{}; {} × {} points",
                    drive.x_m,
                    drive.y_m,
                    if exact {
                        format!("exact in m, n = 1..{}", t.n_max)
                    } else if rolling {
                        format!(
                            "rolling at {v} km/h (ground frame), signed m = -{m}..{m}, n = 1..{n}",
                            v = error::num(c.rolling.speed_km_h),
                            m = t.m_max,
                            n = t.n_max
                        )
                    } else {
                        format!("m = 0..{}, n = 1..{}", t.m_max, t.n_max)
                    },
                    a.nx,
                    a.ny
                ),
                x_label: "x, around the circumference (m)".into(),
                y_label: "y, across the tread (m)".into(),
                z_label: format!("|Y| (dB re 1 m/(N s)), {SURFACE_WINDOW_DB} dB window"),
                // Cells centred on the grid points (the tread edges, y = 0
                // and l_y, are rows of zeros: the lowest colour).
                x_centres: xs.clone(),
                y_centres: ys.clone(),
                values: &values,
                z_range: Some((zmax - SURFACE_WINDOW_DB, zmax)),
                points: vec![(drive.x_m, drive.y_m, "force".into())],
                ..Default::default()
            },
        )?;
        pngs.push(name);
        bar.inc(1);
    }
    bar.finish_and_clear();
    npy.finish()?;
    write_vec(&mut out, "map-surface-freq_hz.npy", &a.freqs)?;
    write_vec(&mut out, "map-surface-x_m.npy", &xs)?;
    write_vec(&mut out, "map-surface-y_m.npy", &ys)?;
    let mut meta = String::new();
    let _ = writeln!(
        meta,
        "# tiresweep {} map surface",
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(meta, "map-surface.npy: complex128 [freqs, ny, nx], radial transfer mobility Y = v/F in m/(N s), force at x0 = {} m, y0 = {} m", drive.x_m, drive.y_m);
    let _ = writeln!(meta, "map-surface-freq_hz.npy: float64, Hz; map-surface-x_m.npy, map-surface-y_m.npy: float64, m");
    let trunc = if exact {
        format!("exact in m (closed form), n = 1..{}", t.n_max)
    } else if rolling {
        format!(
            "rolling at {v} km/h, Omega = {om} rad/s, hoop fraction {chi}, ground frame (force and grid fixed in space): signed orders m = -{m}..{m}, n = 1..{n}",
            v = error::num(c.rolling.speed_km_h),
            om = error::num(c.plate_rotation().omega_rad_s),
            chi = error::num(c.rolling.hoop_fraction),
            m = t.m_max,
            n = t.n_max,
        )
    } else {
        format!("m = 0..{}, n = 1..{}", t.m_max, t.n_max)
    };
    let _ = writeln!(
        meta,
        "truncation: {trunc}, basis {}; evaluated on: {backend_desc}; parameters: {}",
        crate::problem::basis_words(c.truncation.basis),
        plan.params_source
    );
    let _ = writeln!(meta, "pictures: {}", pngs.join(", "));
    out.write("map-surface.txt", meta.as_bytes())?;
    super::commit(out, plan.quiet)
}

fn fmt_hz(f: f64) -> String {
    let s = format!("{f}");
    s.replace('.', "p")
}
