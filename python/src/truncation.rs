//! The truncation study of the plate (`truncation`): every (M_i, N_j) of
//! a grid from one pass over the largest truncation's modes, and its level
//! errors against the exact answer.

use crate::args::{check_freqs, f64s, omegas_of, Kind};
use crate::config::PyConfig;
use crate::engine::{parse_engine, with_backend};
use crate::errors::{invalid, lib_err, run_detached};
use crate::sweep::piece_bins;
use crate::C;
use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use tiresweep::truncation::{self, Grid, OCTAVES_HZ};

#[pymethods]
impl PyConfig {
    /// A truncation study of the plate: the mobility of every (M_i, N_j)
    /// of the grid from one pass over the largest truncation's modes, its
    /// level errors against the exact answer (every m, transverse orders
    /// doubled until the reference's own estimated error is below 1 % of the
    /// smallest error in the table), as `truncation` computes them.
    #[pyo3(signature = (freq_hz, ms, ns, opts = None, backend = "auto", precision = "f32"))]
    #[allow(clippy::too_many_arguments)]
    fn truncation<'py>(
        &self,
        py: Python<'py>,
        freq_hz: PyReadonlyArray1<'py, f64>,
        ms: Vec<usize>,
        ns: Vec<usize>,
        opts: Option<&Bound<'py, PyDict>>,
        backend: &str,
        precision: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let engine = parse_engine(backend, precision)?;
        if let Some(o) = opts {
            for k in ["m_max", "n_max"] {
                if o.contains(k)? {
                    return Err(invalid(
                        k,
                        "given",
                        "a truncation study takes its truncations from m and n",
                    ));
                }
            }
        }
        let c = self.with_at_rest(Kind::Plate, opts, "truncation")?;
        let freqs = f64s(&freq_hz);
        check_freqs("freq_hz", &freqs)?;
        let grid = Grid::new(ms, ns).map_err(lib_err)?;
        let big = grid.largest();
        let (ni, nj) = (grid.ms.len(), grid.ns.len());
        truncation::check_budget(
            &grid,
            freqs.len(),
            "m or n",
            "m, n or the length of freq_hz",
        )
        .map_err(lib_err)?;
        let omegas = omegas_of(&freqs);
        let (drive, resp) = c.plate_points();
        let basis = c.truncation.basis;
        let bins = freqs.len();
        let (study, exact, target) = run_detached(py, |cancel| {
            let (y, statics) = with_backend(engine, |b| {
                let chunk = piece_bins(big.n_pairs().unwrap_or(1));
                let mut y = vec![C::new(0.0, 0.0); ni * nj * bins];
                let mut statics = Vec::new();
                for (ci, w) in omegas.chunks(chunk).enumerate() {
                    cancel.check()?;
                    let s = truncation::study(b, &c.plate, &grid, basis, drive, resp, w, &|_| {})?;
                    for i in 0..ni {
                        for j in 0..nj {
                            let k = i * nj + j;
                            y[k * bins + ci * chunk..k * bins + ci * chunk + w.len()]
                                .copy_from_slice(s.get(i, j));
                        }
                    }
                    statics = s.statics;
                }
                Ok((y, statics))
            })?;
            cancel.check()?;
            let study = truncation::Study {
                grid: grid.clone(),
                bins,
                y,
                statics,
            };
            let (exact, target) = study.reference(&c.plate, basis, drive, resp, &freqs, &omegas)?;
            Ok((study, exact, target))
        })?;
        let n_oct = OCTAVES_HZ.len();
        let errors = study.errors(&exact, &freqs, &omegas);
        let column =
            |f: &dyn Fn(&truncation::CellError) -> f64| errors.iter().map(f).collect::<Vec<f64>>();
        let octave: Vec<f64> = errors
            .iter()
            .flat_map(|e| e.plain.octave_rms_db.iter().copied())
            .collect();
        let (max_db, rms_db) = (column(&|e| e.plain.max_db), column(&|e| e.plain.rms_db));
        let (max_res, rms_res) = (
            column(&|e| e.residual.max_db),
            column(&|e| e.residual.rms_db),
        );
        let truncation::Study { y, statics, .. } = study;
        let d = PyDict::new(py);
        let a2 = |v: Vec<f64>| Array2::from_shape_vec((ni, nj), v).expect("shape");
        d.set_item(
            "m",
            PyArray1::from_vec(py, grid.ms.iter().map(|&m| m as i64).collect()),
        )?;
        d.set_item(
            "n",
            PyArray1::from_vec(py, grid.ns.iter().map(|&n| n as i64).collect()),
        )?;
        d.set_item("freq_hz", PyArray1::from_vec(py, freqs.clone()))?;
        d.set_item(
            "y",
            Array3::from_shape_vec((ni, nj, bins), y)
                .expect("shape")
                .into_pyarray(py),
        )?;
        d.set_item(
            "statics",
            Array2::from_shape_vec((ni, nj), statics)
                .expect("shape")
                .into_pyarray(py),
        )?;
        d.set_item("reference", PyArray1::from_vec(py, exact.y.clone()))?;
        d.set_item("reference_n_max", exact.n_max)?;
        d.set_item("reference_statics", exact.statics)?;
        d.set_item("reference_est_rms_db", exact.est_rms_db)?;
        d.set_item("target_db", target)?;
        d.set_item("max_db", a2(max_db).into_pyarray(py))?;
        d.set_item("rms_db", a2(rms_db).into_pyarray(py))?;
        d.set_item(
            "octave_rms_db",
            Array3::from_shape_vec((ni, nj, n_oct), octave)
                .expect("shape")
                .into_pyarray(py),
        )?;
        d.set_item("octaves_hz", PyArray1::from_vec(py, OCTAVES_HZ.to_vec()))?;
        d.set_item("max_db_residual", a2(max_res).into_pyarray(py))?;
        d.set_item("rms_db_residual", a2(rms_res).into_pyarray(py))?;
        Ok(d)
    }
}
