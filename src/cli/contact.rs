//! `tiresweep contact`: the contact Green's functions, the free tire's
//! receptances between the cells of the contact patch at every bin, as a
//! complex `.npy` array with the cell centres and areas, and with `--time`
//! the impulse responses between cells from the transient command's
//! time-domain modes; the pictures of the point and transfer receptances
//! against frequency and distance.

use super::args::{GridArgs, ModelArgs, Plan};
use super::{progress_bar, DriveArgs, RespArgs, Uses};
use crate::error;
use crate::io::npy::{self, NpyOut};
use crate::io::{csv, Staged};
use crate::loaded::{kernel, Loaded};
use crate::model::contact::Cell;
use crate::plot;
use crate::problem::Model;
use crate::transient::{self, cpu::CpuTime, Force, Record};
use anyhow::Result;
use clap::{Args, ValueEnum};
use num_complex::Complex64;
use std::fmt::Write as _;
use std::time::Instant;

/// Which model's patch.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(super) enum ContactModel {
    /// The plate: `cells_x × cells_y` cells.
    Plate,
    /// The ring: `cells_x` points along the circumference.
    Ring,
}

#[derive(Debug, Args)]
pub(super) struct ContactArgs {
    /// Model.
    #[arg(long, value_enum, default_value = "plate")]
    model: ContactModel,
    #[command(flatten)]
    common: ModelArgs,
    #[command(flatten)]
    grid: GridArgs,
    /// Also the impulse responses g_ij(t) between cells (displacement per
    /// unit impulse, m/(N s)), from the time-domain modes of `tiresweep
    /// transient` (viscous equivalent damping; a finite truncation; at
    /// speed the turning tire's ground-frame time modes)
    #[arg(long)]
    time: bool,
    /// With `--time`: record length, s (default 0.05)
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    duration: Option<f64>,
    /// With `--time`: sampling rate, Hz (default 10 × the grid's fmax)
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    rate: Option<f64>,
}

/// The array's name.
pub const GREEN_NPY: &str = "contact-green.npy";

pub(super) fn run(a: ContactArgs, dry: bool) -> Result<()> {
    if a.common.loaded {
        anyhow::bail!(
            "--loaded has no effect on `tiresweep contact`: it writes the free tire's receptances between the cells of the patch, H(C,C), the Green's functions a contact model couples through the patch's springs (the patch's keys of [contact] apply without it)"
        );
    }
    if a.common.sensor.is_some() {
        anyhow::bail!(
            "--sensor is not used by contact: the Green's functions are displacements per force between the cells (sweep and the maps take it)"
        );
    }
    if !a.time && (a.duration.is_some() || a.rate.is_some()) {
        anyhow::bail!(
            "--duration and --rate are the impulse responses' record: give --time with them"
        );
    }
    let mut plan: Plan = a.common.plan(
        &a.grid,
        &DriveArgs::default(),
        &RespArgs::default(),
        super::BackendPlan {
            choice: super::BackendChoice::Cpu,
            precision: crate::sweep::gpu::Precision::F64,
        },
        Uses::models(match a.model {
            ContactModel::Plate => super::ModelChoice::Plate,
            ContactModel::Ring => super::ModelChoice::Ring,
        }),
    )?;
    plan.config.contact.loaded = true;
    plan.config
        .validate()
        .map_err(|e| super::args::with_source(e, &plan.params_source))?;
    let c = &plan.config;
    let model = match a.model {
        ContactModel::Plate => c.plate_model(),
        ContactModel::Ring => c.ring_model(),
    };
    let loaded = Loaded::patch_only(model, c.contact).map_err(super::flag_hint)?;
    let grid = c.grid()?;
    super::check_memory(
        "the contact Green's functions",
        Some(loaded.green_bytes(grid.bins)),
        &format!("--bins or {}", loaded.cell_keys()),
    )?;
    let record = if a.time {
        let duration = a.duration.unwrap_or(0.05);
        let rate = a.rate.unwrap_or(10.0 * c.sweep.fmax_hz);
        let rec = Record::new(0.0, duration, rate).map_err(super::transient::flagged)?;
        if rec.n_samples < 2 {
            anyhow::bail!(
                "--duration {} s at --rate {} Hz is {} sample: an impulse response needs a record of at least 2 samples (raise --duration or --rate)",
                crate::error::num(duration),
                crate::error::num(rate),
                rec.n_samples
            );
        }
        let p = loaded.patch().cells.len() as u128;
        super::check_memory(
            "the contact impulse responses",
            Some(p * p * rec.n_samples as u128 * 8 * 2),
            &format!("--duration, --rate or {}", loaded.cell_keys()),
        )?;
        Some(rec)
    } else {
        None
    };
    if dry {
        return Ok(());
    }
    let (freqs, omegas) = (grid.freqs_hz(), grid.omegas_rad_s());
    let patch = loaded.patch();
    let np = patch.cells.len();
    let mut out = Staged::new(&plan.out, "contact")?;
    let bar = progress_bar(omegas.len() as u64, "contact", plan.quiet);
    let t0 = Instant::now();
    let h = loaded.green(&omegas, &|n| bar.inc(n))?;
    bar.finish_and_clear();
    let t_eval = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let mut green = NpyOut::<Complex64>::create(
        &mut out,
        GREEN_NPY,
        &[np as u64, np as u64, omegas.len() as u64],
    )?;
    green.push_all(&h)?;
    green.finish()?;
    npy::write_vec(&mut out, "contact-freqs.npy", &freqs)?;
    let t_write = t1.elapsed().as_secs_f64();
    let is_ring = matches!(model, Model::Ring(_));
    // Cells.
    let mut cells = csv::metadata(&[(
        "units".to_string(),
        if is_ring {
            "index; ix along the circumference; angle_deg in degrees; area_m2 in m²".to_string()
        } else {
            "index; ix along the circumference, iy across the tread; x_m, y_m in m; area_m2 in m²"
                .to_string()
        },
    )]);
    cells.push_str(if is_ring {
        "index,ix,angle_deg,area_m2\n"
    } else {
        "index,ix,iy,x_m,y_m,area_m2\n"
    });
    for (k, cell) in patch.cells.iter().enumerate() {
        let (ix, iy) = (k % patch.cells_x, k / patch.cells_x);
        if is_ring {
            let _ = writeln!(
                cells,
                "{k},{ix},{},{}",
                cell.circ.to_degrees(),
                patch.area_m2
            );
        } else {
            let _ = writeln!(
                cells,
                "{k},{ix},{iy},{},{},{}",
                cell.circ, cell.trans_m, patch.area_m2
            );
        }
    }
    out.write("contact-cells.csv", cells.as_bytes())?;
    let mut meta = vec![
        ("tiresweep".to_string(), format!("{} contact", env!("CARGO_PKG_VERSION"))),
        ("quantity".to_string(), "contact Green's functions: the free tire's radial receptance H = Y / (i omega) between the patch's cells, time dependence e^{+i omega t}".to_string()),
        ("layout".to_string(), format!("{GREEN_NPY}: complex128, shape ({np}, {np}, {}) = (response cell i, force cell j, bin k): H[i, j, k] = displacement at cell i per unit force at cell j at frequency contact-freqs.npy[k]; cells as contact-cells.csv lists them (ix fastest)", omegas.len())),
        ("units".to_string(), "H in m/N; frequencies in Hz; cell coordinates in m (ring: degrees), areas in m²".to_string()),
        ("grid".to_string(), format!("{} bins, {} to {} Hz", grid.bins, grid.fmin_hz, grid.fmax_hz)),
    ];
    meta.extend(
        loaded
            .describe()
            .into_iter()
            .filter(|(k, _)| k != "drive" && k != "response" && k != "contact"),
    );
    meta.push((
        "contact".to_string(),
        format!(
            "patch {} on a rigid road; {GREEN_NPY} holds the free tire's receptances between its cells, H(C,C), the matrix the loaded tire's coupling H_L = H - H(a,C) [H(C,C) + K_c^-1]^-1 H(C,b) inverts",
            loaded.patch_words()
        ),
    ));
    meta.push(("params_source".to_string(), plan.params_source.clone()));
    meta.push((
        "timing".to_string(),
        format!("receptances {t_eval:.3} s, npy write {t_write:.3} s"),
    ));
    if let Some(rec) = &record {
        let t2 = Instant::now();
        let (g, words) = impulse_responses(&loaded, &patch.cells, rec)?;
        let mut imp = NpyOut::<f64>::create(
            &mut out,
            "contact-impulse.npy",
            &[np as u64, np as u64, rec.n_samples as u64],
        )?;
        imp.push_all(&g)?;
        imp.finish()?;
        npy::write_vec(&mut out, "contact-times.npy", &rec.times())?;
        meta.push(("impulse".to_string(), format!(
            "contact-impulse.npy: float64, shape ({np}, {np}, {}) = (response cell i, force cell j, sample k): g_ij(t_k), displacement in m per unit impulse (1 N s) at t = 0, at contact-times.npy (s); {words}; {:.3} s",
            rec.n_samples,
            t2.elapsed().as_secs_f64()
        )));
    }
    let text = csv::metadata(&meta);
    out.write("contact.txt", text.as_bytes())?;
    pictures(&mut out, &loaded, &patch, &freqs, &h)?;
    if !plan.quiet {
        eprintln!(
            "contact {}: {np} cells x {} bins, receptances in {t_eval:.3} s, {GREEN_NPY} ({:.0} MB) written in {t_write:.3} s",
            model.name(),
            omegas.len(),
            (np * np * omegas.len() * 16) as f64 / 1e6
        );
    }
    super::commit(out, plan.quiet)
}

/// `g_ij(t)` for every pair of cells, `[i][j][sample]`: each distinct pair
/// (by the model's invariance) through the transient command's time modes
/// and its quasi-static residual.
fn impulse_responses(l: &Loaded, cells: &[Cell], rec: &Record) -> Result<(Vec<f64>, String)> {
    let np = cells.len();
    let ns = rec.n_samples;
    let force = Force::Impulse;
    let cutoff = transient::default_cutoff_hz(rec, &force);
    let mut memo: std::collections::HashMap<(i64, i64, i64), Vec<f64>> = Default::default();
    let mut out = vec![0.0; np * np * ns];
    let mut kept_words = String::new();
    // At rest a separation and its negative give the same response; at
    // speed they do not (the transverse positions are symmetric at any).
    let fold = l.model.rotation().omega_rad_s == 0.0;
    let (period, ly) = match &l.model {
        Model::Ring(_) => (2.0 * std::f64::consts::PI, 1.0),
        Model::Plate(p) => (p.params.lx_m, p.params.ly_m),
    };
    let mut backend = CpuTime;
    for (i, ci) in cells.iter().enumerate() {
        for (j, cj) in cells.iter().enumerate() {
            let d = kernel::reduce(ci.circ - cj.circ, period, fold);
            let (a, b) = (kernel::key(cj.trans_m, ly), kernel::key(ci.trans_m, ly));
            let key = (kernel::key(d, period), a.min(b), a.max(b));
            if let std::collections::hash_map::Entry::Vacant(slot) = memo.entry(key) {
                let m = with_points(&l.model, *cj, *ci);
                let kept = transient::time_modes(
                    &m,
                    cutoff,
                    rec.nyquist_hz(),
                    super::memory_limit_bytes(),
                )
                .map_err(super::flag_hint)?;
                if kept.n_kept() == 0 {
                    anyhow::bail!(
                        "--rate {} Hz keeps no mode: the time-domain modes are those below the cut-off {} Hz ({} of the Nyquist frequency), and the model's lowest lies above it; raise --rate",
                        error::num(rec.rate_hz),
                        error::num(cutoff),
                        transient::CUTOFF_NYQUIST_FRACTION
                    );
                }
                if kept_words.is_empty() {
                    let damping = if fold {
                        "viscous equivalent damping as in tiresweep transient"
                    } else {
                        crate::model::transient::ROLLING_DAMPING
                    };
                    kept_words = format!(
                        "modes up to {} Hz kept ({} of them), the rest as their static flexibility; {damping}",
                        error::num(cutoff),
                        kept.n_kept()
                    );
                }
                let r = transient::respond(&mut backend, &kept, &force, rec, &|_| {})?;
                slot.insert(r.disp_m);
            }
            let base = (i * np + j) * ns;
            out[base..base + ns].copy_from_slice(&memo[&key]);
        }
    }
    Ok((
        out,
        format!("{kept_words}; {} distinct pairs computed", memo.len()),
    ))
}

/// The model with force at `drive` and response at `resp`.
fn with_points(m: &Model, drive: Cell, resp: Cell) -> Model {
    let mut m = *m;
    match &mut m {
        Model::Ring(r) => {
            r.points.drive_rad = drive.circ;
            r.points.resp_rad = resp.circ;
        }
        Model::Plate(p) => {
            p.drive.x_m = drive.circ;
            p.drive.y_m = drive.trans_m;
            p.resp.x_m = resp.circ;
            p.resp.y_m = resp.trans_m;
        }
    }
    m
}

/// `contact.png` (point and transfer receptances against frequency) and
/// `contact-distance.png` (against distance along the circumference at a
/// few frequencies), from the cell nearest the patch centre.
fn pictures(
    out: &mut Staged,
    l: &Loaded,
    patch: &crate::model::contact::Patch,
    freqs: &[f64],
    h: &[Complex64],
) -> Result<()> {
    let np = patch.cells.len();
    let nb = freqs.len();
    let (nx, ny) = (patch.cells_x, patch.cells_y);
    // The force cell: the middle of the row nearest the tread centre.
    let row = ny / 2;
    let j0 = row * nx + nx / 2;
    let at = |i: usize, j: usize, k: usize| h[(i * np + j) * nb + k];
    let step = |i: usize| -> f64 {
        let (a, b) = (patch.cells[i], patch.cells[j0]);
        match &l.model {
            Model::Ring(r) => (a.circ - b.circ).abs() * r.params.a_m,
            Model::Plate(_) => ((a.circ - b.circ).powi(2) + (a.trans_m - b.trans_m).powi(2)).sqrt(),
        }
    };
    let mut curves = vec![plot::ReceptanceCurve {
        label: "point receptance at the centre cell".into(),
        points: (0..nb).map(|k| (freqs[k], at(j0, j0, k).norm())).collect(),
    }];
    let mut targets: Vec<usize> = [1usize, 2, 4]
        .iter()
        .filter_map(|&d| (j0 % nx + d < nx).then_some(j0 + d))
        .collect();
    if ny > 1 {
        targets.push((row - 1) * nx + nx / 2);
    }
    for &i in &targets {
        let (a, b) = (patch.cells[i], patch.cells[j0]);
        let across = a.circ == b.circ;
        curves.push(plot::ReceptanceCurve {
            label: format!(
                "transfer to a cell {} m away {}",
                error::num((step(i) * 1e4).round() / 1e4),
                if across {
                    "across the tread"
                } else {
                    "along the circumference"
                }
            ),
            points: (0..nb).map(|k| (freqs[k], at(i, j0, k).norm())).collect(),
        });
    }
    let png = out.temp_path("contact.png")?;
    plot::receptances(
        &png,
        &format!(
            "Contact Green's functions of the {}: |H| between patch cells against frequency",
            l.model.name()
        ),
        "frequency (Hz)",
        &curves,
    )?;
    // Against distance along the row, at a few frequencies.
    let mut curves = Vec::new();
    for f in [100.0, 300.0, 1000.0] {
        let Some(k) =
            (0..nb).min_by(|&a, &b| (freqs[a] - f).abs().total_cmp(&(freqs[b] - f).abs()))
        else {
            continue;
        };
        let mut points: Vec<(f64, f64)> = (0..nx)
            .map(|ix| row * nx + ix)
            .filter(|&i| i != j0)
            .map(|i| (step(i), at(i, j0, k).norm()))
            .collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        curves.push(plot::ReceptanceCurve {
            label: format!("{:.0} Hz", freqs[k]),
            points,
        });
    }
    let png = out.temp_path("contact-distance.png")?;
    plot::receptances(
        &png,
        &format!("Contact Green's functions of the {}: |H| against distance from the centre cell along the circumference", l.model.name()),
        "distance (m)",
        &curves,
    )?;
    Ok(())
}
