//! Modes and modal sets: the `modes` table of either model, the modal sum
//! of a user's set (`modal_sum`), the default parameter file, and the
//! benchmark of the library alone.

use crate::args::{c64s, c_array, check_bytes, f64s, kind_arg, omegas_of, Kind};
use crate::config::PyConfig;
use crate::engine::{parse_engine, with_backend};
use crate::errors::{invalid, lib_err, run_detached, run_watched};
use crate::sweep::piece_bins;
use crate::C;
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::time::Instant;
use tiresweep::error::{self, Error};
use tiresweep::modal::ModalSet;
use tiresweep::modes;
use tiresweep::params::Config;
use tiresweep::problem::{self, Order, Problem};
use tiresweep::sweep::cpu::{self, CpuBackend};
use tiresweep::sweep::Backend;

#[pymethods]
impl PyConfig {
    /// Natural frequencies (Hz) and loss factors below `fmax_hz`, as the
    /// `modes` command lists them: a dict of arrays `circ_order`,
    /// `trans_order`, `branch`, `freq_hz`, `loss_factor`.
    #[pyo3(signature = (model, fmax_hz = None, opts = None))]
    fn modes<'py>(
        &self,
        py: Python<'py>,
        model: &str,
        fmax_hz: Option<f64>,
        opts: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let kind = kind_arg(model)?;
        let c = self.with_at_rest(kind, opts, "modes")?;
        let fmax = fmax_hz.unwrap_or(c.sweep.fmax_hz);
        error::non_negative("fmax_hz", fmax).map_err(lib_err)?;
        let m = crate::config::model_of(&c, kind);
        if let Some(l) = c.loaded_patch(m).map_err(lib_err)? {
            return loaded_modes(py, &l, fmax);
        }
        let rows = run_detached(py, |_| {
            Ok(match kind {
                Kind::Ring => modes::ring_rows(&c, fmax),
                Kind::Plate => modes::plate_rows(&c, fmax),
            })
        })?;
        let d = PyDict::new(py);
        let (ints, floats) = (|f| ints(py, &rows, f), |f| floats(py, &rows, f));
        d.set_item("circ_order", ints(|r| r.circ_order))?;
        d.set_item("trans_order", ints(|r| r.trans_order))?;
        d.set_item("branch", rows.iter().map(|r| r.branch).collect::<Vec<_>>())?;
        d.set_item("freq_hz", floats(|r| r.freq_hz))?;
        d.set_item("loss_factor", floats(|r| r.loss_factor))?;
        Ok(d)
    }
}

/// A column of whole numbers of a mode table, int64.
fn ints<'py, T>(py: Python<'py>, rows: &[T], f: fn(&T) -> usize) -> Bound<'py, PyArray1<i64>> {
    PyArray1::from_vec(py, rows.iter().map(|r| f(r) as i64).collect())
}

/// A column of numbers of a mode table, float64.
fn floats<'py, T>(py: Python<'py>, rows: &[T], f: fn(&T) -> f64) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_vec(py, rows.iter().map(f).collect())
}

/// The loaded tire's modes as a dict of arrays: the free mode each comes
/// from, its frequency and loss factor free and loaded, and the
/// determinant's check.
fn loaded_modes<'py>(
    py: Python<'py>,
    l: &tiresweep::loaded::Loaded,
    fmax: f64,
) -> PyResult<Bound<'py, PyDict>> {
    use tiresweep::loaded::modes::loaded_modes as find;
    let found = run_watched(py, |_| Ok(find(l, fmax, &|_, _| {})?))?;
    let rows = modes::loaded_rows(&found);
    let d = PyDict::new(py);
    let (ints, floats) = (|f| ints(py, &rows, f), |f| floats(py, &rows, f));
    d.set_item("circ_order", ints(|r| r.label.circ_order))?;
    d.set_item("trans_order", ints(|r| r.label.trans_order))?;
    d.set_item(
        "branch",
        rows.iter().map(|r| r.label.branch).collect::<Vec<_>>(),
    )?;
    d.set_item(
        "member",
        rows.iter().map(|r| r.label.member).collect::<Vec<_>>(),
    )?;
    d.set_item("free_freq_hz", floats(|r| r.label.free_hz))?;
    d.set_item("free_loss_factor", floats(|r| r.label.free_loss))?;
    d.set_item("freq_hz", floats(|r| r.loaded_hz))?;
    d.set_item("loss_factor", floats(|r| r.loaded_loss))?;
    d.set_item("det_freq_hz", floats(|r| r.det.map_or(f64::NAN, |d| d.0)))?;
    d.set_item("share", floats(|r| r.label.share))?;
    // -1 and NaN where a mode is alone in its block.
    d.set_item(
        "second_circ_order",
        PyArray1::from_vec(
            py,
            rows.iter()
                .map(|r| r.second.as_ref().map_or(-1, |l| l.circ_order as i64))
                .collect(),
        ),
    )?;
    d.set_item(
        "second_trans_order",
        PyArray1::from_vec(
            py,
            rows.iter()
                .map(|r| r.second.as_ref().map_or(-1, |l| l.trans_order as i64))
                .collect(),
        ),
    )?;
    d.set_item(
        "second_share",
        floats(|r| r.second.as_ref().map_or(f64::NAN, |l| l.share)),
    )?;
    d.set_item(
        "continuation_circ_order",
        ints(|r| r.continuation.circ_order),
    )?;
    d.set_item(
        "continuation_trans_order",
        ints(|r| r.continuation.trans_order),
    )?;
    d.set_item("continuation_share", floats(|r| r.continuation.share))?;
    d.set_item("n_kept", found.free.len())?;
    d.set_item("keep_hz", found.keep_hz)?;
    Ok(d)
}

// ---------------------------------------------------------------------------
// User modal sets

/// A user's modal set, checked as the engine checks the models' sets: same
/// length, at least one term, every term finite (named by index).
fn user_set(
    poles: &PyReadonlyArray1<'_, C>,
    residues: &PyReadonlyArray1<'_, C>,
) -> PyResult<ModalSet> {
    // Straight from numpy's memory where it is contiguous (the Python layer
    // makes it so), one pass per array of the structure.
    let (pv, rv);
    let poles: &[C] = match poles.as_slice() {
        Ok(s) => s,
        Err(_) => {
            pv = c64s(poles);
            &pv
        }
    };
    let residues: &[C] = match residues.as_slice() {
        Ok(s) => s,
        Err(_) => {
            rv = c64s(residues);
            &rv
        }
    };
    if poles.len() != residues.len() {
        return Err(invalid(
            "residues",
            format!("{} terms", residues.len()),
            &format!("must have as many terms as poles ({})", poles.len()),
        ));
    }
    if poles.is_empty() {
        return Err(invalid("poles", "[]", "needs at least one term"));
    }
    let finite = |c: &C| c.re.is_finite() && c.im.is_finite();
    if let Some(r) = (0..poles.len()).find(|&r| !(finite(&poles[r]) && finite(&residues[r]))) {
        return Err(invalid(
            &format!("term {r}"),
            format!("Lambda = {}, R = {}", poles[r], residues[r]),
            "is not finite",
        ));
    }
    Ok(ModalSet {
        pole_re: poles.iter().map(|c| c.re).collect(),
        pole_im: poles.iter().map(|c| c.im).collect(),
        res_re: residues.iter().map(|c| c.re).collect(),
        res_im: residues.iter().map(|c| c.im).collect(),
    })
}

/// `Σ_r R_r / (Λ_r − ω²)` (`times_i_omega=False`) or
/// `iω Σ_r R_r / (Λ_r − ω²)` (`True`) at the angular frequencies `omega`
/// (rad/s), on `backend`, by the engine's own `evaluate`.
#[pyfunction]
#[pyo3(signature = (poles, residues, omega, backend = "auto", precision = "f32", times_i_omega = false))]
pub(crate) fn modal_sum<'py>(
    py: Python<'py>,
    poles: PyReadonlyArray1<'py, C>,
    residues: PyReadonlyArray1<'py, C>,
    omega: PyReadonlyArray1<'py, f64>,
    backend: &str,
    precision: &str,
    times_i_omega: bool,
) -> PyResult<Bound<'py, PyArray1<C>>> {
    let engine = parse_engine(backend, precision)?;
    let set = user_set(&poles, &residues)?;
    let omegas = f64s(&omega);
    if omegas.is_empty() {
        return Err(invalid("omega", "[]", "needs at least one frequency"));
    }
    let w_max = 2.0 * std::f64::consts::PI * tiresweep::grid::MAX_FREQ_HZ;
    for &w in &omegas {
        error::non_negative("omega", w).map_err(lib_err)?;
        if w > w_max {
            return Err(invalid(
                "omega",
                error::num(w),
                &format!("must be at most {w_max:e} rad/s"),
            ));
        }
    }
    check_bytes(
        &format!("{} bins and their results", omegas.len()),
        (omegas.len() as u128).checked_mul(tiresweep::grid::BYTES_PER_BIN),
        "the length of omega",
    )?;
    if omegas.contains(&0.0) {
        if let Some(r) = (0..set.len()).find(|&r| set.pole(r) == C::new(0.0, 0.0)) {
            return Err(invalid(
                &format!("term {r}"),
                "Lambda = 0",
                "is a rigid-body mode: the sum at omega = 0 is infinite; leave omega = 0 out",
            ));
        }
    }
    let y = run_detached(py, |cancel| {
        let y = with_backend(engine, |b| {
            let mut y = Vec::with_capacity(omegas.len());
            for w in omegas.chunks(piece_bins(set.len())) {
                cancel.check()?;
                y.extend(b.evaluate(&set, w, &|_| {})?);
            }
            Ok(y)
        })?;
        problem::check_finite("modal sum", &omegas, &y)?;
        if times_i_omega {
            return Ok(y);
        }
        // Undo the engine's factor iω; at ω = 0, the static sum Σ R/Λ
        // (f64, CPU).
        let statics = if omegas.contains(&0.0) {
            cpu::group_sums(&set, &[0, set.len()], &[0.0], &|_| {})[0]
        } else {
            C::new(0.0, 0.0)
        };
        Ok(y.iter()
            .zip(&omegas)
            .map(|(v, &w)| {
                if w == 0.0 {
                    statics
                } else {
                    v / C::new(0.0, w)
                }
            })
            .collect())
    })?;
    Ok(c_array(py, y))
}

// ---------------------------------------------------------------------------
// Odds and ends

/// The default parameter file, the reference tire, units in comments.
#[pyfunction]
pub(crate) fn default_toml() -> String {
    tiresweep::params::default_toml()
}

/// Times the library alone, in Rust with no Python between the
/// repetitions, on the plate's modal set of `n_modes` terms (n = 1..40,
/// m = 0..n_modes/40 − 1) over `n_bins` bins from 0 to 2000 Hz on the CPU
/// backend; returns the seconds of each of `reps` repetitions. `what`:
/// `"problem"` times `Problem::new` + `Problem::evaluate` (what
/// `Plate().mobility(...)` runs), `"set"` times `Backend::evaluate` of the
/// built set (what `modal_mobility(poles, residues, omega)` runs). The
/// overhead benchmark (`python/bench/overhead.py`) alternates these with
/// the Python calls.
#[pyfunction]
#[pyo3(signature = (n_modes, n_bins, reps, what = "problem"))]
pub(crate) fn _bench_native(
    py: Python<'_>,
    n_modes: usize,
    n_bins: usize,
    reps: usize,
    what: &str,
) -> PyResult<Vec<f64>> {
    let n_max = 40;
    if n_modes < n_max || !n_modes.is_multiple_of(n_max) {
        return Err(invalid("n_modes", n_modes, "must be a multiple of 40"));
    }
    if what != "problem" && what != "set" {
        return Err(invalid(
            "what",
            format!("{what:?}"),
            "must be \"problem\" or \"set\"",
        ));
    }
    let mut c = Config::default();
    c.truncation.plate_m_max = Order::Finite(n_modes / n_max - 1);
    c.truncation.plate_n_max = Order::Finite(n_max);
    let model = c.plate_model();
    let freqs: Vec<f64> = (0..n_bins)
        .map(|i| 2000.0 * i as f64 / (n_bins.max(2) - 1) as f64)
        .collect();
    let omegas = omegas_of(&freqs);
    let budget = tiresweep::budget::memory_limit_bytes();
    py.detach(|| {
        let built = Problem::new(model, budget)?;
        (0..reps)
            .map(|_| {
                let t0 = Instant::now();
                let y = if what == "problem" {
                    let p = Problem::new(model, budget)?;
                    p.evaluate(&mut CpuBackend, &omegas, &|_| {})?
                } else {
                    let set = built.modal_set().expect("finite");
                    CpuBackend.evaluate(set, &omegas, &|_| {})?
                };
                std::hint::black_box(y);
                Ok(t0.elapsed().as_secs_f64())
            })
            .collect::<Result<Vec<f64>, Error>>()
    })
    .map_err(lib_err)
}
