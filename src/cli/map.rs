//! `tiresweep map line` and `tiresweep map surface`: the mobility along the
//! circumference for every bin (with its wavenumber transform), and over
//! the tread at chosen frequencies. Arrays go to `.npy` files, written bin
//! by bin so that memory stays bounded whatever the map's size.

use super::{
    check_memory, progress_bar, BackendArgs, DriveArgs, GridArgs, ModelArgs, Plan, RespArgs,
};
use crate::error;
use crate::io::Staged;
use crate::map::{self, CircSeries, LineSynth};
use crate::plot;
use anyhow::{Context, Result};
use clap::{Args, Subcommand, ValueEnum};
use num_complex::Complex64;
use std::fmt::Write as _;
use std::io::BufWriter;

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
    /// Points across the tread, edges included.
    #[arg(long, default_value_t = 48)]
    ny: usize,
}

pub(super) fn run(cmd: MapCommand) -> Result<()> {
    match cmd {
        MapCommand::Line(a) => line(a),
        MapCommand::Surface(a) => surface(a),
    }
}

/// A `.npy` of complex128 or float64 written row by row under a staged
/// temporary name.
struct NpyOut<T: npyz::AutoSerialize> {
    w: npyz::NpyWriter<T, BufWriter<std::fs::File>>,
}

impl<T: npyz::AutoSerialize> NpyOut<T> {
    fn create(out: &mut Staged, name: &str, shape: &[u64]) -> Result<Self> {
        let path = out.temp_path(name);
        let f = std::fs::File::create(&path)
            .with_context(|| format!("cannot create {}", path.display()))?;
        use npyz::WriterBuilder;
        let w = npyz::WriteOptions::new()
            .default_dtype()
            .shape(shape)
            .writer(BufWriter::new(f))
            .begin_nd()?;
        Ok(Self { w })
    }

    fn push_all(&mut self, v: &[T]) -> Result<()> {
        for x in v {
            self.w.push(x)?;
        }
        Ok(())
    }

    fn finish(self) -> Result<()> {
        self.w.finish()?;
        Ok(())
    }
}

fn write_vec(out: &mut Staged, name: &str, v: &[f64]) -> Result<()> {
    let mut n = NpyOut::<f64>::create(out, name, &[v.len() as u64])?;
    n.push_all(v)?;
    n.finish()
}

/// A decimated dB image of at most `rows × cols` cells, filled bin by bin.
struct Image {
    rows: usize,
    cols: usize,
    bins: usize,
    values: Vec<Vec<f64>>,
}

impl Image {
    fn new(bins: usize, width: usize, max_rows: usize, max_cols: usize) -> Self {
        let rows = bins.min(max_rows).max(1);
        let cols = width.min(max_cols).max(1);
        Self {
            rows,
            cols,
            bins,
            values: vec![vec![f64::NAN; cols]; rows],
        }
    }

    /// Offers bin `b`'s row `v` (already in the plotted unit).
    fn offer(&mut self, b: usize, v: &[f64]) {
        let r = b * self.rows / self.bins.max(1);
        if r < self.rows && (b == 0 || (b - 1) * self.rows / self.bins.max(1) != r) {
            let w = v.len();
            for c in 0..self.cols {
                self.values[r][c] = v[c * w / self.cols];
            }
        }
    }
}

impl MapModel {
    fn title(self) -> &'static str {
        match self {
            MapModel::Plate => "Plate",
            MapModel::Ring => "Ring",
        }
    }
}

/// The largest finite value of an image (its level in dB), the top of its
/// colour window.
fn finite_max(values: &[Vec<f64>]) -> f64 {
    values
        .iter()
        .flatten()
        .copied()
        .filter(|v| v.is_finite())
        .fold(f64::NEG_INFINITY, f64::max)
}

fn db(v: &Complex64) -> f64 {
    20.0 * v.norm().log10()
}

fn line(a: LineArgs) -> Result<()> {
    let plan = a
        .common
        .plan(&a.grid, &a.drive, &RespArgs::default(), a.backend.plan())?;
    let c = &plan.config;
    let nx = a.nx;
    if nx == 0 {
        return Err(error::invalid("nx", 0, "must be at least 1 grid point").into());
    }
    check_memory(
        "the FFT plans and one line",
        (nx as u128).checked_mul(96),
        "--nx",
    )?;
    let grid = c.grid()?;
    let freqs = grid.freqs_hz();
    let omegas = grid.omegas_rad_s();
    let (series, name, pos_label, pos_scale, k_label): (CircSeries, &str, &str, f64, &str) =
        match a.model {
            MapModel::Plate => {
                let (drive, _) = c.plate_points();
                let y = a.y.unwrap_or(0.5 * c.plate.ly_m);
                if !(y.is_finite() && (0.0..=c.plate.ly_m).contains(&y)) {
                    return Err(error::invalid(
                        "y",
                        y,
                        &format!(
                            "the line must lie on the plate, 0 <= y <= l_y = {} m",
                            c.plate.ly_m
                        ),
                    )
                    .into());
                }
                let t = c.plate_truncation();
                super::check_plate_memory(t, "--m-max or --n-max")?;
                (
                    map::plate_series(&c.plate, t, c.truncation.basis, drive, y),
                    "map-line-plate",
                    "x (m)",
                    1.0,
                    "circumferential wavenumber k (rad/m)",
                )
            }
            MapModel::Ring => {
                let n_max = c.truncation.ring_n_max;
                check_memory(
                    "ring modal set",
                    (n_max as u128 + 1).checked_mul(64),
                    "--ring-n-max",
                )?;
                (
                    map::ring_series(
                        &c.ring,
                        c.truncation.pressure,
                        n_max,
                        c.ring_points().drive_rad,
                    ),
                    "map-line-ring",
                    "theta (degrees)",
                    180.0 / std::f64::consts::PI,
                    "circumferential order n",
                )
            }
        };
    // Bins per chunk: about 64 MiB of lines and transforms at a time.
    let per_bin = (nx as u128 * 32 + series.orders() as u128 * 16).max(1);
    let chunk = ((64u128 << 20) / per_bin).clamp(1, 4096) as usize;
    check_memory(
        "one chunk of the line map",
        Some(per_bin * chunk as u128),
        "--nx",
    )?;
    let synth = LineSynth::new(nx).map_err(anyhow::Error::new)?;

    let mut out = Staged::new(&plan.out)?;
    let mut backend = plan.backend.open(plan.quiet)?;
    let backend_desc = backend.describe();
    let positions = synth.positions(series.period);
    let ks = synth.wavenumbers(series.period);
    let shape = [freqs.len() as u64, nx as u64];
    let mut y_npy = NpyOut::<Complex64>::create(&mut out, &format!("{name}.npy"), &shape)?;
    let mut k_npy = NpyOut::<Complex64>::create(&mut out, &format!("{name}-k.npy"), &shape)?;
    // Images: positions over [0, period); wavenumbers 0 ≤ k ≤ k_vis, 1.5
    // times the largest free wavenumber of the lowest branch at fmax.
    let half = nx / 2;
    let f_top = *freqs.last().unwrap();
    let k_vis = 1.5
        * match a.model {
            MapModel::Plate => {
                let p = &c.plate;
                let k1 = p.k_n(1);
                let w = 2.0 * std::f64::consts::PI * f_top;
                let rhs =
                    p.rho_h_kg_m2 * w * w - p.s_n_m3 - p.ty_n_m * k1 * k1 - p.by_nm * k1.powi(4);
                let b = p.tx_n_m + 2.0 * p.bxy_nm * k1 * k1;
                let kk = (-b + (b * b + 4.0 * p.bx_nm * rhs.max(0.0)).sqrt()) / (2.0 * p.bx_nm);
                kk.max(0.0).sqrt().max(4.0 * p.k_m(1))
            }
            MapModel::Ring => {
                let n_top = (0..=c.truncation.ring_n_max)
                    .take_while(|&n| {
                        let m =
                            crate::model::ring::eigenpairs(&c.ring, c.truncation.pressure, n)[0];
                        crate::model::freq_and_loss(m.eigenvalue).0 <= f_top
                    })
                    .last()
                    .unwrap_or(1);
                n_top as f64 + 3.0
            }
        };
    let n_kcols = ks[half..]
        .iter()
        .take_while(|&&k| k <= k_vis)
        .count()
        .max(2);
    let mut img_y = Image::new(freqs.len(), nx, 700, 900);
    let mut img_k = Image::new(freqs.len(), n_kcols, 700, 900);
    let bar = progress_bar(freqs.len() as u64, "map line", plan.quiet);
    let g = series.orders();
    for (ci, w) in omegas.chunks(chunk).enumerate() {
        let sums = backend.group_sums(&series.set, &series.offsets, w, &|_| {})?;
        for (i, &omega) in w.iter().enumerate() {
            let b = ci * chunk + i;
            let y = synth.line(&series, &sums[i * g..(i + 1) * g], omega);
            let k = synth.transform(&y);
            y_npy.push_all(&y)?;
            k_npy.push_all(&k)?;
            img_y.offer(b, &y.iter().map(db).collect::<Vec<_>>());
            img_k.offer(
                b,
                &k[half..half + n_kcols].iter().map(db).collect::<Vec<_>>(),
            );
        }
        bar.inc(w.len() as u64);
    }
    bar.finish_and_clear();
    y_npy.finish()?;
    k_npy.finish()?;
    write_vec(&mut out, &format!("{name}-freq_hz.npy"), &freqs)?;
    let pos_name = if a.model == MapModel::Plate {
        "x_m"
    } else {
        "theta_rad"
    };
    write_vec(&mut out, &format!("{name}-{pos_name}.npy"), &positions)?;
    let k_name = if a.model == MapModel::Plate {
        "k_rad_m"
    } else {
        "order"
    };
    write_vec(&mut out, &format!("{name}-{k_name}.npy"), &ks)?;

    let mut meta = String::new();
    let _ = writeln!(
        meta,
        "# tiresweep {} map line ({:?})",
        env!("CARGO_PKG_VERSION"),
        a.model
    );
    let _ = writeln!(meta, "{name}.npy: complex128 [bins, nx], radial mobility Y = v/F in m/(N s) at (bin, grid point)");
    let _ = writeln!(meta, "{name}-k.npy: complex128 [bins, nx], circumferential transform K_q = (1/nx) sum_j Y_j exp(-2 pi i q j / nx), m/(N s), q from -nx/2 (fftshifted)");
    let _ = writeln!(meta, "{name}-freq_hz.npy: float64 [bins], Hz");
    let _ = writeln!(
        meta,
        "{name}-{pos_name}.npy: float64 [nx], {}",
        if a.model == MapModel::Plate {
            "m"
        } else {
            "rad"
        }
    );
    let _ = writeln!(
        meta,
        "{name}-{k_name}.npy: float64 [nx], {}",
        if a.model == MapModel::Plate {
            "rad/m"
        } else {
            "circumferential order (1/rad)"
        }
    );
    let _ = writeln!(
        meta,
        "orders: {} ({} terms), backend: {backend_desc}, params: {}",
        g,
        series.set.len(),
        plan.params_source
    );
    if a.model == MapModel::Plate {
        let (d, _) = c.plate_points();
        let _ = writeln!(
            meta,
            "force at x0 = {} m, y0 = {} m; line at y = {} m",
            d.x_m,
            d.y_m,
            a.y.unwrap_or(0.5 * c.plate.ly_m)
        );
    }
    out.write(&format!("{name}.txt"), meta.as_bytes())?;

    let (f0, f1) = (freqs[0], *freqs.last().unwrap());
    let zmax = finite_max(&img_y.values);
    let png = out.temp_path(&format!("{name}.png"));
    plot::heatmap(
        &png,
        &plot::Heatmap {
            title: format!(
                "{} mobility along the circumference, {} points",
                a.model.title(),
                nx
            ),
            x_label: pos_label.into(),
            y_label: "frequency (Hz)".into(),
            z_label: "|Y| (dB re 1 m/(N s))".into(),
            x_range: (0.0, series.period * pos_scale),
            y_range: (f0, f1.max(f0 + 1e-9)),
            values: &img_y.values,
            z_range: Some((zmax - 60.0, zmax)),
            hlines: vec![],
            log_axes: false,
        },
    )?;
    let kmax = ks[half + n_kcols - 1].max(ks[half] + 1e-9);
    let mut hlines = Vec::new();
    if a.model == MapModel::Plate {
        for n in 1..=c.truncation.plate_n_max {
            let fc = c.plate.cut_on_rad_s(n) / (2.0 * std::f64::consts::PI);
            if fc > f1 || hlines.len() >= 8 {
                break;
            }
            hlines.push((fc, format!("n = {n} cut-on {fc:.0} Hz")));
        }
    }
    let zk = finite_max(&img_k.values);
    let png = out.temp_path(&format!("{name}-dispersion.png"));
    plot::heatmap(
        &png,
        &plot::Heatmap {
            title: format!(
                "Wavenumber-frequency transform ({})",
                a.model.title().to_lowercase()
            ),
            x_label: k_label.into(),
            y_label: "frequency (Hz)".into(),
            z_label: "|K| (dB re 1 m/(N s))".into(),
            x_range: (0.0, kmax),
            y_range: (f0, f1.max(f0 + 1e-9)),
            values: &img_k.values,
            z_range: Some((zk - 60.0, zk)),
            hlines,
            log_axes: false,
        },
    )?;
    super::commit(out, plan.quiet)
}

fn surface(a: SurfaceArgs) -> Result<()> {
    let plan: Plan = a.common.plan(
        &GridArgs::default(),
        &a.drive,
        &RespArgs::default(),
        a.backend.plan(),
    )?;
    let c = &plan.config;
    if a.freqs.is_empty() {
        return Err(error::invalid("freqs", "[]", "needs at least one frequency").into());
    }
    for f in &a.freqs {
        error::non_negative("freqs", *f)?;
    }
    if a.ny < 2 {
        return Err(
            error::invalid("ny", a.ny, "must be at least 2 points across the tread").into(),
        );
    }
    if a.nx == 0 {
        return Err(error::invalid("nx", 0, "must be at least 1 grid point").into());
    }
    let t = c.plate_truncation();
    super::check_plate_memory(t, "--m-max or --n-max")?;
    check_memory(
        "one surface (n_max FFT rows and the grid)",
        (a.nx as u128).checked_mul((t.n_max + a.ny) as u128 * 16),
        "--nx, --ny or --n-max",
    )?;
    let synth = LineSynth::new(a.nx).map_err(anyhow::Error::new)?;
    let (drive, _) = c.plate_points();
    let ys: Vec<f64> = (0..a.ny)
        .map(|l| c.plate.ly_m * l as f64 / (a.ny - 1) as f64)
        .collect();
    let xs = synth.positions(c.plate.lx_m);
    let mut out = Staged::new(&plan.out)?;
    let mut backend = plan.backend.open(plan.quiet)?;
    let backend_desc = backend.describe();
    let shape = [a.freqs.len() as u64, a.ny as u64, a.nx as u64];
    let mut npy = NpyOut::<Complex64>::create(&mut out, "map-surface.npy", &shape)?;
    let bar = progress_bar(a.freqs.len() as u64, "map surface", plan.quiet);
    // On the CPU: the separable evaluation, frequency by frequency. On the
    // GPU: one line per row through the grouped modal sums, each row's
    // modal set uploaded once for every frequency (the grids of all the
    // chosen frequencies are held in memory).
    let omegas: Vec<f64> = a
        .freqs
        .iter()
        .map(|f| 2.0 * std::f64::consts::PI * f)
        .collect();
    let mut gpu_grids: Vec<Vec<Complex64>> = Vec::new();
    if !backend.is_cpu() {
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
        let grid: Vec<Complex64> = if backend.is_cpu() {
            map::surface(&c.plate, t, c.truncation.basis, drive, &synth, &ys, w)
        } else {
            std::mem::take(&mut gpu_grids[b])
        };
        npy.push_all(&grid)?;
        let values: Vec<Vec<f64>> = grid
            .chunks(a.nx)
            .map(|r| r.iter().map(db).collect())
            .collect();
        let zmax = finite_max(&values);
        let name = format!("map-surface-{}hz.png", fmt_hz(f));
        let png = out.temp_path(&name);
        plot::heatmap(
            &png,
            &plot::Heatmap {
                title: format!(
                    "Plate mobility over the tread at {f} Hz (force at x0 = {} m, y0 = {} m)",
                    drive.x_m, drive.y_m
                ),
                x_label: "x, around the circumference (m)".into(),
                y_label: "y, across the tread (m)".into(),
                z_label: "|Y| (dB re 1 m/(N s))".into(),
                x_range: (0.0, c.plate.lx_m),
                y_range: (0.0, c.plate.ly_m),
                values: &values,
                z_range: Some((zmax - 50.0, zmax)),
                hlines: vec![],
                log_axes: false,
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
    let _ = writeln!(
        meta,
        "truncation: m = 0..{}, n = 1..{}, basis {:?}; backend: {backend_desc}; params: {}",
        t.m_max, t.n_max, c.truncation.basis, plan.params_source
    );
    let _ = writeln!(meta, "pictures: {}", pngs.join(", "));
    out.write("map-surface.txt", meta.as_bytes())?;
    super::commit(out, plan.quiet)
}

fn fmt_hz(f: f64) -> String {
    let s = format!("{f}");
    s.replace('.', "p")
}
