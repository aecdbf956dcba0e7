//! `tiresweep map surface`: the plate over the tread at chosen frequencies,
//! on the CPU by the separable evaluation (or the closed form, or at
//! speed), on the GPU one row at a time through the grouped modal sums.

use super::super::{check_memory, progress_bar, GridArgs, Plan, RespArgs};
use super::SurfaceArgs;
use crate::error;
use crate::io::npy::{write_vec, NpyOut};
use crate::io::Staged;
use crate::map::{self, check_line_model, LineKind, LineSynth};
use crate::modal::level_db;
use crate::plot;
use crate::problem::Order;
use anyhow::{bail, Result};
use num_complex::Complex64;
use std::f64::consts::PI;
use std::fmt::Write as _;

use crate::plot::style::SURFACE_WINDOW_DB;

pub(super) fn surface(a: SurfaceArgs, dry: bool) -> Result<()> {
    let plan: Plan = a.common.plan(
        &GridArgs::default(),
        &a.drive,
        &RespArgs::default(),
        a.backend.plan(),
        super::super::Uses::models(super::super::ModelChoice::Plate),
    )?;
    super::super::refuse_loaded(&plan, "map surface")?;
    let c = &plan.config;
    c.refuse_converged_n("a surface map", &super::super::spell)?;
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
            plan.backend.choice == super::super::BackendChoice::Gpu,
            &super::super::spell,
        )?;
    }
    if exact {
        super::super::refuse_gpu_for_exact(&plan, "plate")?;
    }
    let t = c.plate_truncation_or(0);
    if !exact {
        super::super::check_plate_memory(t, "--m-max or --n-max")?;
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
    if !exact && plan.backend.choice != super::super::BackendChoice::Cpu {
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
    super::super::commit(out, plan.quiet)
}

fn fmt_hz(f: f64) -> String {
    let s = format!("{f}");
    s.replace('.', "p")
}
