//! Maps: the mobility along a line of the tire for every bin and its
//! wavenumber transform (`map line`), and the plate over the tread
//! (`map surface`).

use crate::args::{check_bytes, check_freqs, f64s, kind_arg, omegas_of, Kind};
use crate::config::{model_of, PyConfig};
use crate::engine::{check_backend, parse_engine, with_backend, Choice};
use crate::errors::{invalid, lib_err, run_detached, Fail};
use crate::keywords::spell;
use crate::sweep::piece_bins;
use crate::C;
use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use tiresweep::error;
use tiresweep::map::{self, LineModel, LineSynth};
use tiresweep::problem;
use tiresweep::sweep::cpu::CpuBackend;
use tiresweep::sweep::Backend;

#[pymethods]
impl PyConfig {
    /// A line map: the mobility along the circumference (plate: at
    /// transverse position `y_m`) for every bin, and its wavenumber
    /// transform, as `map line` computes them.
    #[pyo3(signature = (model, freq_hz, y_m = None, nx = 1024, opts = None, backend = "auto", precision = "f32"))]
    #[allow(clippy::too_many_arguments)]
    fn line_map<'py>(
        &self,
        py: Python<'py>,
        model: &str,
        freq_hz: PyReadonlyArray1<'py, f64>,
        y_m: Option<f64>,
        nx: usize,
        opts: Option<&Bound<'py, PyDict>>,
        backend: &str,
        precision: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let kind = kind_arg(model)?;
        let engine = parse_engine(backend, precision)?;
        let c = self.with_at_rest(kind, opts, "line_map")?;
        let freqs = f64s(&freq_hz);
        check_freqs("freq_hz", &freqs)?;
        let synth = line_synth(nx)?;
        check_bytes(
            "the line map",
            (freqs.len() as u128).checked_mul(nx as u128 * 32),
            "the length of freq_hz or nx",
        )?;
        let line_kind = match kind {
            Kind::Plate => map::LineKind::Plate,
            Kind::Ring => map::LineKind::Ring,
        };
        let line_model = map::line_model(&c, line_kind, y_m, engine.choice == Choice::Gpu, &spell)
            .map_err(lib_err)?;
        let omegas = omegas_of(&freqs);
        let name = kind.name();
        let (lines, ks) = run_detached(py, |cancel| {
            let run = |b: &mut dyn Backend| -> Result<(Vec<C>, Vec<C>), Fail> {
                let per_bin = nx * 2 + line_model.orders();
                let chunk = piece_bins(match &line_model {
                    LineModel::Series(s) => s.set.len().max(per_bin),
                    LineModel::ExactPlate { n_max, .. } => n_max * nx * 64,
                    LineModel::ExactRing { .. } => nx * 256,
                    LineModel::RollingPlate { trunc, .. } => {
                        (2 * trunc.m_max + 1) * trunc.n_max + per_bin
                    }
                    LineModel::RollingRing { n_max, .. } => (2 * n_max + 1) * 64 + per_bin,
                });
                let mut ys = Vec::with_capacity(freqs.len() * nx);
                let mut ks = Vec::with_capacity(freqs.len() * nx);
                for (ci, w) in omegas.chunks(chunk).enumerate() {
                    cancel.check()?;
                    for (i, line) in line_model.lines(b, &synth, w)?.into_iter().enumerate() {
                        problem::check_finite(name, &w[i..=i], &line).map_err(|e| {
                            error::invalid(
                                &format!("{name} line map"),
                                format!("bin {}", ci * chunk + i),
                                &e.to_string(),
                            )
                        })?;
                        ks.extend(synth.transform(&line));
                        ys.extend(line);
                    }
                }
                Ok((ys, ks))
            };
            match line_model {
                LineModel::Series(_) => with_backend(engine, run),
                _ => run(&mut CpuBackend),
            }
        })?;
        let bins = freqs.len();
        let period = line_model.period();
        let d = PyDict::new(py);
        d.set_item(
            "y",
            Array2::from_shape_vec((bins, nx), lines)
                .expect("shape")
                .into_pyarray(py),
        )?;
        d.set_item(
            "k",
            Array2::from_shape_vec((bins, nx), ks)
                .expect("shape")
                .into_pyarray(py),
        )?;
        d.set_item("freq_hz", PyArray1::from_vec(py, freqs))?;
        d.set_item("position", PyArray1::from_vec(py, synth.positions(period)))?;
        d.set_item(
            "wavenumber",
            PyArray1::from_vec(py, synth.wavenumbers(period)),
        )?;
        d.set_item("truncation", line_model.describe())?;
        Ok(d)
    }

    /// The plate over the tread: `[freqs, ny, nx]` mobilities at the grid
    /// `x_j = j l_x / nx`, `y_l = l l_y / (ny − 1)`, as `map surface`.
    #[pyo3(signature = (freq_hz, nx = 256, ny = 48, opts = None, backend = "auto", precision = "f32"))]
    #[allow(clippy::too_many_arguments)]
    fn surface_map<'py>(
        &self,
        py: Python<'py>,
        freq_hz: PyReadonlyArray1<'py, f64>,
        nx: usize,
        ny: usize,
        opts: Option<&Bound<'py, PyDict>>,
        backend: &str,
        precision: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let engine = parse_engine(backend, precision)?;
        let c = self.with_at_rest(Kind::Plate, opts, "surface_map")?;
        let freqs = f64s(&freq_hz);
        check_freqs("freq_hz", &freqs)?;
        let mut sorted = freqs.clone();
        sorted.sort_by(f64::total_cmp);
        if let Some(w) = sorted.windows(2).find(|w| w[0] == w[1]) {
            return Err(invalid(
                "freq_hz",
                w[0],
                "is given twice; each frequency once",
            ));
        }
        if ny < 2 {
            return Err(invalid(
                "ny",
                ny,
                "must be at least 2 points across the tread",
            ));
        }
        let synth = line_synth(nx)?;
        let m = model_of(&c, Kind::Plate);
        c.refuse_converged_n("a surface map", &spell)
            .map_err(lib_err)?;
        check_backend(&m, engine)?;
        m.check_budget(tiresweep::budget::memory_limit_bytes())
            .map_err(lib_err)?;
        let t = c.plate_truncation_or(0);
        check_bytes(
            "the surfaces of every frequency",
            (freqs.len() as u128).checked_mul((nx as u128) * (ny + t.n_max) as u128 * 16),
            "the length of freq_hz, nx, ny or n_max",
        )?;
        let exact = m.is_exact();
        let (drive, _) = c.plate_points();
        let ys: Vec<f64> = (0..ny)
            .map(|l| c.plate.ly_m * l as f64 / (ny - 1) as f64)
            .collect();
        let xs = synth.positions(c.plate.lx_m);
        let omegas = omegas_of(&freqs);
        let basis = c.truncation.basis;
        let grids = run_detached(py, |cancel| {
            let per_freq = |b: &mut dyn Backend| -> Result<Vec<C>, Fail> {
                let mut out = Vec::with_capacity(freqs.len() * nx * ny);
                if exact || b.is_cpu() {
                    // The separable evaluation, frequency by frequency.
                    for &w in &omegas {
                        cancel.check()?;
                        let g = if exact {
                            map::surface_exact(&c.plate, t.n_max, basis, drive, &xs, &ys, w)?
                        } else {
                            map::surface(&c.plate, t, basis, drive, &synth, &ys, w)
                        };
                        problem::check_finite("plate surface", &vec![w; g.len()], &g)?;
                        out.extend(g);
                    }
                } else {
                    // On the GPU: one line per row through the grouped sums,
                    // each row's modal set uploaded once for every frequency.
                    let mut per: Vec<Vec<C>> = vec![Vec::with_capacity(nx * ny); omegas.len()];
                    for &y in &ys {
                        cancel.check()?;
                        let row = map::plate_series(&c.plate, t, basis, drive, y);
                        let g = row.orders();
                        let sums = b.group_sums(&row.set, &row.offsets, &omegas, &|_| {})?;
                        for (k, &w) in omegas.iter().enumerate() {
                            per[k].extend(synth.line(&row, &sums[k * g..(k + 1) * g], w));
                        }
                    }
                    for (g, &w) in per.iter().zip(&omegas) {
                        problem::check_finite("plate surface", &vec![w; g.len()], g)?;
                    }
                    out.extend(per.into_iter().flatten());
                }
                Ok(out)
            };
            if exact {
                per_freq(&mut CpuBackend)
            } else {
                with_backend(engine, per_freq)
            }
        })?;
        let d = PyDict::new(py);
        d.set_item(
            "y",
            Array3::from_shape_vec((freqs.len(), ny, nx), grids)
                .expect("shape")
                .into_pyarray(py),
        )?;
        d.set_item("freq_hz", PyArray1::from_vec(py, freqs))?;
        d.set_item("x_m", PyArray1::from_vec(py, xs))?;
        d.set_item("y_m", PyArray1::from_vec(py, ys))?;
        Ok(d)
    }
}

/// The FFT plans of `nx` points, within the memory budget.
fn line_synth(nx: usize) -> PyResult<LineSynth> {
    check_bytes(
        "the FFT plans and one line",
        LineSynth::plan_bytes(nx),
        "nx",
    )?;
    LineSynth::new(nx).map_err(lib_err)
}
