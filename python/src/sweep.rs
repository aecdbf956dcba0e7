//! A model's mobility and modal set, and the evaluation of a frequency
//! grid in pieces.
//!
//! Long calls release the GIL and run on the calling thread (the library's
//! rayon pool does the parallel work). The binding cuts frequency grids
//! into pieces of about [`PIECE_PAIRS`] mode-bin pairs and, between pieces,
//! takes the GIL back to check for signals: Ctrl-C stops the work at the
//! next piece and raises `KeyboardInterrupt`.

use crate::args::{c_array, check_freqs, f64s, kind_arg, omegas_of, Kind};
use crate::config::{model_of, PyConfig};
use crate::engine::{parse_engine, with_backend, Choice};
use crate::errors::{invalid, item_err, lib_err, run_detached, run_watched, Cancel, Fail};
use crate::keywords::spell;
use crate::C;
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use tiresweep::error::Error;
use tiresweep::problem::{Model, Problem};
use tiresweep::sweep::cpu::CpuBackend;
use tiresweep::sweep::Backend;

/// Mode-bin pairs per piece of a long evaluation: about 0.2 s on two CPU
/// cores, so that Ctrl-C is felt at once while pieces stay large enough
/// that their boundaries (a pass of rayon each) cost nothing measurable.
pub(crate) const PIECE_PAIRS: usize = 500_000_000;

/// Bins per piece for a set of `n_modes` terms.
pub(crate) fn piece_bins(n_modes: usize) -> usize {
    (PIECE_PAIRS / n_modes.max(1))
        .clamp(64, 1 << 20)
        .next_multiple_of(32)
}

/// `Y(ω)` of a problem, piece by piece (a cancellation point between
/// pieces), with the checks of [`Problem::evaluate`].
pub(crate) fn evaluate_problem(
    problem: &Problem,
    backend: &mut dyn Backend,
    omegas: &[f64],
    cancel: &Cancel,
) -> Result<Vec<C>, Fail> {
    // Work per bin in mode-bin pairs: the set's size, or for a closed form
    // about what a bin costs against a pair (the plate: ~0.1 µs per
    // transverse order, the ring: ~0.5 µs).
    let n = match (problem.modal_set(), &problem.model) {
        (Some(s), _) => s.len(),
        (None, Model::Plate(p)) if p.n_tol.is_some() => 512 * 128,
        (None, Model::Plate(p)) => 512 * p.n_max,
        (None, Model::Ring(_)) => 2048,
    };
    let mut y = Vec::with_capacity(omegas.len());
    for w in omegas.chunks(piece_bins(n)) {
        cancel.check()?;
        y.extend(
            problem
                .evaluate(backend, w, &|_| {})
                .map_err(|e| rebase_bin(e, omegas, w))?,
        );
    }
    Ok(y)
}

/// A non-finite-bin error of a piece, renamed with the bin's index in the
/// whole grid.
fn rebase_bin(e: Error, all: &[f64], piece: &[f64]) -> Error {
    let offset = (piece.as_ptr() as usize - all.as_ptr() as usize) / std::mem::size_of::<f64>();
    match e {
        Error::InvalidParameter {
            name,
            value,
            reason,
        } if offset > 0 && reason.starts_with("is not finite at bin ") => {
            let rest = &reason["is not finite at bin ".len()..];
            let (idx, tail) = rest.split_once(' ').unwrap_or((rest, ""));
            let reason = match idx.parse::<usize>() {
                Ok(i) => format!("is not finite at bin {} {tail}", i + offset),
                Err(_) => reason,
            };
            Error::InvalidParameter {
                name,
                value,
                reason,
            }
        }
        e => e,
    }
}

/// `(poles, residues)` as numpy arrays.
pub(crate) type ComplexPair<'py> = (Bound<'py, PyArray1<C>>, Bound<'py, PyArray1<C>>);

#[pymethods]
impl PyConfig {
    /// Metadata of the problem a call with `opts` would build: model,
    /// truncation, drive, response, parameters (the CSV `#` lines).
    #[pyo3(signature = (model, opts = None))]
    fn describe(
        &self,
        model: &str,
        opts: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Vec<(String, String)>> {
        let kind = kind_arg(model)?;
        Ok(model_of(&self.with(kind, opts)?, kind).describe())
    }

    /// The mobility `Y(2πf)` in m/(N s) at `freq_hz` (float64, 1-D),
    /// complex128.
    #[pyo3(signature = (model, freq_hz, opts = None, backend = "auto", precision = "f32"))]
    fn mobility<'py>(
        &self,
        py: Python<'py>,
        model: &str,
        freq_hz: PyReadonlyArray1<'py, f64>,
        opts: Option<&Bound<'py, PyDict>>,
        backend: &str,
        precision: &str,
    ) -> PyResult<Bound<'py, PyArray1<C>>> {
        let kind = kind_arg(model)?;
        let engine = parse_engine(backend, precision)?;
        let c = self.with(kind, opts)?;
        let freqs = f64s(&freq_hz);
        check_freqs("freq_hz", &freqs)?;
        let m = model_of(&c, kind);
        c.check_backend(&m, engine.choice == Choice::Gpu, &spell)
            .map_err(lib_err)?;
        let omegas = omegas_of(&freqs);
        let work = |cancel: &Cancel| {
            let problem = c.problem(m, tiresweep::budget::memory_limit_bytes())?;
            if !problem.strategy().is_modal() {
                return evaluate_problem(&problem, &mut CpuBackend, &omegas, cancel);
            }
            with_backend(engine, |b| evaluate_problem(&problem, b, &omegas, cancel))
        };
        // A modal set is cut into short pieces here; the other sums (closed
        // forms, at speed, loaded) run long in the library, which looks for
        // a request to stop between its blocks.
        let y = if c.strategy(&m).is_modal() {
            run_detached(py, work)?
        } else {
            run_watched(py, work)?
        };
        Ok(c_array(py, y))
    }

    /// The contact Green's functions at `freq_hz`: a dict with `h`
    /// (complex128, cells × cells × bins, m/N), the cells' coordinates and
    /// areas, as `tiresweep contact` writes them.
    #[pyo3(signature = (model, freq_hz, opts = None))]
    fn contact_green<'py>(
        &self,
        py: Python<'py>,
        model: &str,
        freq_hz: PyReadonlyArray1<'py, f64>,
        opts: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let kind = kind_arg(model)?;
        let mut c = self.with(kind, opts)?;
        c.contact.loaded = true;
        crate::config::validate(&c)?;
        let freqs = f64s(&freq_hz);
        check_freqs("freq_hz", &freqs)?;
        let l = tiresweep::loaded::Loaded::patch_only(model_of(&c, kind), c.contact)
            .map_err(lib_err)?;
        let omegas = omegas_of(&freqs);
        let h = run_watched(py, |_| Ok(l.green(&omegas, &|_| {})?))?;
        let patch = l.patch();
        let np = patch.cells.len();
        let d = PyDict::new(py);
        let arr = numpy::PyArray1::from_vec(py, h).reshape([np, np, freqs.len()])?;
        d.set_item("h", arr)?;
        d.set_item("freq_hz", numpy::PyArray1::from_vec(py, freqs))?;
        let circ: Vec<f64> = patch.cells.iter().map(|c| c.circ).collect();
        d.set_item(
            if kind == Kind::Ring {
                "angle_deg"
            } else {
                "x_m"
            },
            numpy::PyArray1::from_vec(
                py,
                if kind == Kind::Ring {
                    circ.iter().map(|a| a.to_degrees()).collect()
                } else {
                    circ
                },
            ),
        )?;
        d.set_item(
            "y_m",
            numpy::PyArray1::from_vec(py, patch.cells.iter().map(|c| c.trans_m).collect()),
        )?;
        d.set_item("area_m2", patch.area_m2)?;
        d.set_item("cells_x", patch.cells_x)?;
        d.set_item("cells_y", patch.cells_y)?;
        d.set_item("describe", l.describe())?;
        Ok(d)
    }

    /// `(poles, residues)` of a finite truncation, complex128: `Λ_r` in
    /// rad²/s², `R_r` in 1/kg.
    #[pyo3(signature = (model, opts = None))]
    fn modal_set<'py>(
        &self,
        py: Python<'py>,
        model: &str,
        opts: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<ComplexPair<'py>> {
        let kind = kind_arg(model)?;
        let c = self.with_at_rest(kind, opts, "modal_set")?;
        let m = model_of(&c, kind);
        if m.is_exact() {
            let arg = if kind == Kind::Plate {
                "m_max"
            } else {
                "n_max"
            };
            return Err(invalid(
                arg,
                "inf",
                "a modal set is a finite truncation; give a whole number",
            ));
        }
        let problem = run_detached(py, |_| {
            Ok(Problem::new(m, tiresweep::budget::memory_limit_bytes())?)
        })?;
        let set = problem.into_modal_set().expect("finite truncation");
        let poles: Vec<C> = (0..set.len()).map(|r| set.pole(r)).collect();
        let residues: Vec<C> = (0..set.len()).map(|r| set.residue(r)).collect();
        Ok((c_array(py, poles), c_array(py, residues)))
    }

    /// The infinite plate's point mobility (docs/model.md §2.1) at
    /// `freq_hz`: undamped (NaN below the foundation's cut-on, where it is
    /// not defined) or with the loss factors (`damped`).
    #[pyo3(signature = (freq_hz, damped = false))]
    fn infinite_plate<'py>(
        &self,
        py: Python<'py>,
        freq_hz: PyReadonlyArray1<'py, f64>,
        damped: bool,
    ) -> PyResult<Bound<'py, PyArray1<C>>> {
        let freqs = f64s(&freq_hz);
        check_freqs("freq_hz", &freqs)?;
        let p = self.config.plate;
        let nan = C::new(f64::NAN, f64::NAN);
        let y = omegas_of(&freqs)
            .into_iter()
            .map(|w| {
                if damped {
                    tiresweep::model::infinite::mobility_damped(&p, w)
                } else {
                    tiresweep::model::infinite::mobility_undamped(&p, w).unwrap_or(nan)
                }
            })
            .collect();
        Ok(c_array(py, y))
    }

    /// The level of the infinite plate in pure bending (no tension, no
    /// foundation), m/(N s): frequency independent (docs/model.md §2.1).
    fn infinite_bending(&self) -> f64 {
        tiresweep::model::infinite::bending_closed_form(&self.config.plate)
    }
}

/// `mobility_batch`: `Y(2πf)` of many parameter sets of one model at one
/// frequency grid, on the CPU. The sets go in groups of one per rayon
/// thread, each set of a group built with its share of the memory budget
/// (so that a group together stays within it), and each group's bins in
/// pieces of about [`PIECE_PAIRS`] mode-bin pairs over the whole group:
/// between pieces the calling thread checks for Ctrl-C. Rows follow
/// `configs`; a set's error names its index.
#[pyfunction]
#[pyo3(signature = (configs, model, freq_hz, opts = None))]
pub(crate) fn mobility_batch<'py>(
    py: Python<'py>,
    configs: Vec<PyRef<'py, PyConfig>>,
    model: &str,
    freq_hz: PyReadonlyArray1<'py, f64>,
    opts: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, numpy::PyArray2<C>>> {
    use rayon::prelude::*;
    let kind = kind_arg(model)?;
    let freqs = f64s(&freq_hz);
    check_freqs("freq_hz", &freqs)?;
    // The sets' problems, checked as each call checks its own; Ctrl-C is
    // looked for every few hundred sets (the GIL is held here), and a set
    // given again (the same frozen object) is not checked again.
    let mut last: Option<(&PyConfig, Model)> = None;
    let models = configs
        .iter()
        .enumerate()
        .map(|(i, cfg)| {
            if i % 256 == 0 {
                py.check_signals()?;
            }
            let here: &PyConfig = cfg;
            if let Some((at, m)) = last {
                if std::ptr::eq(at, here) {
                    return Ok(m);
                }
            }
            let m = cfg.with(kind, opts).and_then(|c| {
                if c.contact.loaded {
                    Err(invalid(
                        "loaded",
                        "True",
                        "mobility_batch does not take the loaded tire yet (a parameter file's [contact] loaded = true): call each model's mobility(..., loaded=True)",
                    ))
                } else {
                    Ok(c)
                }
            })
                .map(|c| model_of(&c, kind))
                .map_err(|e| item_err(e, i))?;
            last = Some((here, m));
            Ok(m)
        })
        .collect::<PyResult<Vec<Model>>>()?;
    let omegas = omegas_of(&freqs);
    let bins = omegas.len();
    // The result, sets × bins complex values, within the budget first.
    let out_bytes = (models.len() as u128)
        .checked_mul(bins as u128)
        .and_then(|n| n.checked_mul(std::mem::size_of::<C>() as u128));
    tiresweep::budget::check(
        "the batch's mobilities (sets x bins)",
        out_bytes,
        "fewer parameter sets per call or fewer bins",
    )
    .map_err(crate::errors::lib_err)?;
    let threads = rayon::current_num_threads().max(1);
    let share = tiresweep::budget::memory_limit_bytes() / threads as u128;
    let mut flat: Vec<C> = vec![C::new(0.0, 0.0); models.len() * bins];
    run_detached(py, |cancel| {
        for (g, (group, rows)) in models
            .chunks(threads)
            .zip(flat.chunks_mut(threads * bins.max(1)))
            .enumerate()
        {
            cancel.check()?;
            let problems = group
                .par_iter()
                .enumerate()
                .map(|(j, m)| {
                    tiresweep::cancel::check()
                        .and_then(|()| Problem::new(*m, share))
                        .map_err(|e| (g * threads + j, e))
                })
                .collect::<Result<Vec<_>, _>>()
                .map_err(|(at, e)| Fail::Batch(at, e))?;
            let per_bin = problems
                .iter()
                .map(|p| p.modal_set().map_or(2048, |s| s.len()))
                .sum::<usize>();
            let piece = piece_bins(per_bin);
            for start in (0..bins).step_by(piece.max(1)) {
                cancel.check()?;
                let end = (start + piece).min(bins);
                let w = &omegas[start..end];
                let done = problems
                    .par_iter()
                    .enumerate()
                    .map(|(j, p)| {
                        p.evaluate(&mut CpuBackend, w, &|_| {})
                            .map_err(|e| (g * threads + j, rebase_bin(e, &omegas, w)))
                    })
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(|(at, e)| Fail::Batch(at, e))?;
                for (j, y) in done.into_iter().enumerate() {
                    rows[j * bins + start..j * bins + end].copy_from_slice(&y);
                }
            }
        }
        Ok(())
    })?;
    let a = numpy::ndarray::Array2::from_shape_vec((models.len(), bins), flat)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    Ok(numpy::IntoPyArray::into_pyarray(a, py))
}
