//! Model updating (`fit`): a model's parameters fitted to a measured modal
//! table, a measured FRF or both, and the result as a dict.

use crate::args::{c_array, kind_arg};
use crate::config::{model_of, PyConfig};
use crate::errors::{invalid, lib_err, run_detached};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict};
use std::path::PathBuf;
use tiresweep::error;
use tiresweep::fit::{self, FitSpec, FrfTarget, ModalTarget, Noise};
use tiresweep::io::measured;
use tiresweep::problem::Model;

/// A measured file for the fit or a reader: a path (with a UFF selection,
/// as `--measured-frf` takes it), or the text of a CSV file made from
/// arrays or a data frame by the Python package, named for messages.
#[derive(FromPyObject)]
pub(crate) enum Target {
    /// `(text, name)`: the file's contents, and what to call it.
    Text(String, String),
    /// A path.
    Path(PathBuf),
}

/// `FileNotFoundError` unless `path` exists (as for a parameter file).
fn exists(path: &std::path::Path, what: &str) -> PyResult<()> {
    if path.exists() {
        return Ok(());
    }
    Err(pyo3::exceptions::PyFileNotFoundError::new_err(format!(
        "{what} {} does not exist",
        path.display()
    )))
}

/// A modal table (the library's reader), and where it came from.
pub(crate) fn read_modes(t: Target) -> PyResult<(Vec<measured::MeasuredMode>, String)> {
    match t {
        Target::Path(path) => {
            exists(&path, "measured modal table")?;
            Ok((
                measured::load_modal_table(&path).map_err(lib_err)?,
                path.display().to_string(),
            ))
        }
        Target::Text(text, name) => Ok((
            measured::read_modal_table(&text, &name).map_err(lib_err)?,
            name,
        )),
    }
}

/// A measured FRF as mobility (the library's reader: CSV or UFF, a UFF
/// selection after the path), and where it came from.
pub(crate) fn read_frf(t: Target) -> PyResult<(measured::MeasuredFrf, String)> {
    let convert = tiresweep::io::uff::Convert::default();
    match t {
        Target::Path(arg) => {
            let arg = arg.to_string_lossy();
            // A file whose own name holds `#` or `@` is that file, not a
            // selection within another.
            let (path, selection) = if std::path::Path::new(arg.as_ref()).is_file() {
                (arg.to_string(), tiresweep::io::uff::Selection::Only)
            } else {
                tiresweep::io::uff::parse_source(&arg).map_err(lib_err)?
            };
            exists(std::path::Path::new(&path), "measured FRF file")?;
            let frf = measured::load_frf(std::path::Path::new(&path), selection, convert)
                .map_err(lib_err)?;
            Ok((frf, path))
        }
        Target::Text(text, name) => {
            let selection = tiresweep::io::uff::Selection::Only;
            let frf =
                measured::read_frf(text.as_bytes(), &name, selection, convert).map_err(lib_err)?;
            Ok((frf, name))
        }
    }
}

/// `read_modal_table(source)`: a modal table's columns as numpy arrays.
#[pyfunction]
pub(crate) fn read_modal_table<'py>(
    py: Python<'py>,
    source: Target,
) -> PyResult<Bound<'py, PyDict>> {
    let (modes, name) = read_modes(source)?;
    let d = PyDict::new(py);
    let col =
        |f: &dyn Fn(&measured::MeasuredMode) -> f64| -> Vec<f64> { modes.iter().map(f).collect() };
    d.set_item(
        "circ_order",
        modes
            .iter()
            .map(|m| m.circ_order as i64)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    d.set_item(
        "trans_order",
        modes
            .iter()
            .map(|m| m.trans_order as i64)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    d.set_item("freq_hz", col(&|m| m.freq_hz).into_pyarray(py))?;
    d.set_item("loss_factor", col(&|m| m.loss_factor).into_pyarray(py))?;
    d.set_item(
        "doublet",
        modes
            .iter()
            .map(|m| m.doublet.is_some())
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    d.set_item("source", name)?;
    Ok(d)
}

/// `read_measured_frf(source)`: a measured FRF as mobility, numpy arrays.
#[pyfunction]
pub(crate) fn read_measured_frf<'py>(
    py: Python<'py>,
    source: Target,
) -> PyResult<Bound<'py, PyDict>> {
    let (frf, name) = read_frf(source)?;
    let d = PyDict::new(py);
    d.set_item("freq_hz", frf.freqs_hz.into_pyarray(py))?;
    d.set_item("mobility", c_array(py, frf.mobility))?;
    d.set_item("coherence", frf.coherence.map(|c| c.into_pyarray(py)))?;
    d.set_item("dropped_zero_hz", frf.dropped_zero_hz)?;
    d.set_item("source", format!("{name} ({})", frf.source))?;
    Ok(d)
}

#[pymethods]
impl PyConfig {
    /// Model updating (`tiresweep fit`, docs/model.md §8): the model's
    /// parameters fitted to a measured modal table (`measured_modes`, a CSV
    /// path), a measured FRF (`measured_frf`, a path as `--measured-frf`
    /// takes it) or both, by the library's `fit::fit`, from this model's
    /// values with the bounds of its `[fit.bounds]`. `profile`: profile-
    /// likelihood intervals (`None`: on for a modal table alone). A dict:
    /// `params`, `start`, `se`, `rel_se`, `ci95` (Wald), `profile_ci95`,
    /// `profile_limits`, `profile_points`, `verdict`, `reason`,
    /// `identified`, `flags` (by key), `rule`,
    /// `warnings`, `combinations`, per-mode arrays under `modes`, the FRF
    /// under `frf`, `cost`, `start_cost`, `residuals`, `dof`,
    /// `noise_factor`, `runs`, `seconds`, and `config` (a `_Config` with the
    /// fitted parameters).
    #[pyo3(signature = (model, measured_modes = None, measured_frf = None, free = None, fmin = None, fmax = None, starts = None, noise = false, profile = None, opts = None))]
    #[allow(clippy::too_many_arguments)]
    fn fit<'py>(
        &self,
        py: Python<'py>,
        model: &str,
        measured_modes: Option<Target>,
        measured_frf: Option<Target>,
        free: Option<Vec<String>>,
        fmin: Option<f64>,
        fmax: Option<f64>,
        starts: Option<usize>,
        noise: bool,
        profile: Option<bool>,
        opts: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let kind = kind_arg(model)?;
        let c = self.with_at_rest(kind, opts, "fit")?;
        if measured_modes.is_none() && measured_frf.is_none() {
            return Err(invalid(
                "measured_modes",
                "None",
                "fit needs a target: measured_modes, measured_frf, or both",
            ));
        }
        if measured_frf.is_none() {
            for (name, v) in [("fmin_hz", fmin), ("fmax_hz", fmax)] {
                if let Some(v) = v {
                    return Err(invalid(
                        name,
                        error::num(v),
                        "sets the FRF band and needs measured_frf",
                    ));
                }
            }
        }
        let modal = measured_modes
            .map(|t| -> PyResult<ModalTarget> {
                let (modes, source) = read_modes(t)?;
                Ok(ModalTarget { modes, source })
            })
            .transpose()?;
        let frf = measured_frf
            .map(|t| -> PyResult<FrfTarget> {
                let (frf, source) = read_frf(t)?;
                if frf.freqs_hz.is_empty() {
                    return Err(invalid(
                        "measured_frf",
                        format!("{source:?}"),
                        "holds no frequency bin",
                    ));
                }
                Ok(FrfTarget::new(
                    frf.freqs_hz,
                    frf.mobility,
                    None,
                    fmin,
                    fmax,
                    format!("{source} ({})", frf.source),
                ))
            })
            .transpose()?;
        let mut spec = FitSpec::new(model_of(&c, kind), modal, frf);
        spec.free = free.map(|keys| {
            keys.iter()
                .map(|k| k.trim().to_string())
                .filter(|k| !k.is_empty())
                .collect()
        });
        spec.bounds = c.fit.bounds.clone();
        spec.noise = Noise {
            known: noise,
            ..Noise::default()
        };
        spec.starts = starts;
        spec.profile = profile;
        let r = run_detached(py, |cancel| {
            // Every check of the targets, the free set and the bounds first.
            fit::objective(&spec)?;
            cancel.check()?;
            Ok(fit::fit(&spec, &|_| {})?)
        })?;
        let mut fitted = c.clone();
        match r.fitted {
            Model::Ring(p) => fitted.ring = p.params,
            Model::Plate(p) => fitted.plate = p.params,
        }
        let fitted = PyConfig {
            config: fitted,
            source: format!("fitted by tiresweep fit from {}", self.source),
        };
        result_dict(py, model, &r, fitted)
    }
}

/// The dict of a fit's result (see `PyConfig::fit`), with `fitted`, the
/// parameter set of the fitted model, under `config`.
fn result_dict<'py>(
    py: Python<'py>,
    model: &str,
    r: &fit::FitResult,
    fitted: PyConfig,
) -> PyResult<Bound<'py, PyDict>> {
    let by_key = |f: &dyn Fn(&fit::ParamFit) -> PyResult<Bound<'py, PyAny>>| {
        let d = PyDict::new(py);
        for p in &r.params {
            d.set_item(p.info.key, f(p)?)?;
        }
        PyResult::Ok(d)
    };
    let d = PyDict::new(py);
    d.set_item("model", model)?;
    d.set_item(
        "free",
        r.params.iter().map(|p| p.info.key).collect::<Vec<_>>(),
    )?;
    d.set_item(
        "params",
        by_key(&|p| Ok(p.value.into_pyobject(py)?.into_any()))?,
    )?;
    d.set_item(
        "start",
        by_key(&|p| Ok(p.start.into_pyobject(py)?.into_any()))?,
    )?;
    d.set_item("se", by_key(&|p| Ok(p.se.into_pyobject(py)?.into_any()))?)?;
    d.set_item(
        "rel_se",
        by_key(&|p| Ok(p.rel_se.into_pyobject(py)?.into_any()))?,
    )?;
    d.set_item(
        "ci95",
        by_key(&|p| Ok((p.ci95[0], p.ci95[1]).into_pyobject(py)?.into_any()))?,
    )?;
    d.set_item(
        "bounds",
        by_key(&|p| Ok((p.bounds[0], p.bounds[1]).into_pyobject(py)?.into_any()))?,
    )?;
    d.set_item(
        "units",
        by_key(&|p| Ok(p.info.unit.into_pyobject(py)?.into_any()))?,
    )?;
    d.set_item(
        "identified",
        by_key(&|p| Ok(PyBool::new(py, p.identified()).to_owned().into_any()))?,
    )?;
    d.set_item(
        "flags",
        by_key(&|p| Ok(p.flags.clone().into_pyobject(py)?.into_any()))?,
    )?;
    d.set_item(
        "verdict",
        by_key(&|p| Ok(p.verdict.words().into_pyobject(py)?.into_any()))?,
    )?;
    d.set_item(
        "reason",
        by_key(&|p| Ok(p.reason.clone().into_pyobject(py)?.into_any()))?,
    )?;
    d.set_item(
        "profile_ci95",
        by_key(&|p| match &p.profile {
            Some(pr) => Ok((pr.lower.value(), pr.upper.value())
                .into_pyobject(py)?
                .into_any()),
            None => Ok(py.None().into_bound(py)),
        })?,
    )?;
    let limit = |l: fit::Limit| if l.by_data() { "data" } else { "bound" };
    d.set_item(
        "profile_limits",
        by_key(&|p| match &p.profile {
            Some(pr) => Ok((limit(pr.lower), limit(pr.upper))
                .into_pyobject(py)?
                .into_any()),
            None => Ok(py.None().into_bound(py)),
        })?,
    )?;
    d.set_item(
        "profile_points",
        by_key(&|p| match &p.profile {
            Some(pr) => {
                let flat: Vec<f64> = pr.points.iter().flat_map(|q| [q.0, q.1]).collect();
                Ok(Array2::from_shape_vec((pr.points.len(), 2), flat)
                    .expect("shape")
                    .into_pyarray(py)
                    .into_any())
            }
            None => Ok(py.None().into_bound(py)),
        })?,
    )?;
    d.set_item(
        "profile_threshold",
        by_key(&|p| match &p.profile {
            Some(pr) => Ok(pr.threshold.into_pyobject(py)?.into_any()),
            None => Ok(py.None().into_bound(py)),
        })?,
    )?;
    d.set_item(
        "rule",
        r.rule.words(if r.profiled { "profile" } else { "Wald" }),
    )?;
    d.set_item("profiled", r.profiled)?;
    d.set_item("warnings", r.warnings.clone())?;
    d.set_item(
        "combinations",
        r.combinations
            .iter()
            .map(|k| (k.text.clone(), k.value, k.rel_se))
            .collect::<Vec<_>>(),
    )?;
    let modes = PyDict::new(py);
    let col = |f: &dyn Fn(&fit::ModeFit) -> f64| {
        PyArray1::from_vec(py, r.modes.iter().map(f).collect::<Vec<f64>>())
    };
    modes.set_item(
        "circ_order",
        PyArray1::from_vec(
            py,
            r.modes
                .iter()
                .map(|m| m.measured.circ_order as i64)
                .collect(),
        ),
    )?;
    modes.set_item(
        "trans_order",
        PyArray1::from_vec(
            py,
            r.modes
                .iter()
                .map(|m| m.measured.trans_order as i64)
                .collect(),
        ),
    )?;
    modes.set_item("measured_freq_hz", col(&|m| m.measured.freq_hz))?;
    modes.set_item("measured_loss_factor", col(&|m| m.measured.loss_factor))?;
    modes.set_item("start_freq_hz", col(&|m| m.start.0))?;
    modes.set_item("start_loss_factor", col(&|m| m.start.1))?;
    modes.set_item("freq_hz", col(&|m| m.fitted.0))?;
    modes.set_item("loss_factor", col(&|m| m.fitted.1))?;
    modes.set_item("df_hz", col(&|m| m.df_hz()))?;
    modes.set_item("df_pct", col(&|m| m.df_pct()))?;
    modes.set_item("deta_pts", col(&|m| m.deta_pts()))?;
    d.set_item("modes", modes)?;
    let (rf, mf, re, me) = r.mode_errors();
    d.set_item("mode_errors", (rf, mf, re, me))?;
    match &r.frf {
        None => d.set_item("frf", py.None())?,
        Some(f) => {
            let e = PyDict::new(py);
            e.set_item("freq_hz", PyArray1::from_vec(py, f.freqs_hz.clone()))?;
            e.set_item("measured", c_array(py, f.measured.clone()))?;
            e.set_item("start", c_array(py, f.start.clone()))?;
            e.set_item("fitted", c_array(py, f.fitted.clone()))?;
            e.set_item("weights", PyArray1::from_vec(py, f.weights.clone()))?;
            let errs = f.errors();
            e.set_item(
                "level_error_db",
                PyArray1::from_vec(py, errs.iter().map(|x| x.0).collect()),
            )?;
            e.set_item(
                "phase_error_deg",
                PyArray1::from_vec(py, errs.iter().map(|x| x.1).collect()),
            )?;
            d.set_item("frf", e)?;
        }
    }
    d.set_item("cost", r.cost)?;
    d.set_item("start_cost", r.start_cost)?;
    d.set_item("residuals", r.residuals)?;
    d.set_item("dof", r.dof)?;
    d.set_item("noise_factor", r.noise_factor)?;
    d.set_item("noise_estimated", r.noise_estimated)?;
    d.set_item("t95", r.t95)?;
    d.set_item("runs", r.runs.len())?;
    d.set_item("seconds", r.seconds)?;
    let (ni, nj) = (r.corr.nrows(), r.corr.ncols());
    let corr: Vec<f64> = (0..ni)
        .flat_map(|i| (0..nj).map(move |j| (i, j)))
        .map(|(i, j)| r.corr[(i, j)])
        .collect();
    d.set_item(
        "corr",
        Array2::from_shape_vec((ni, nj), corr)
            .expect("shape")
            .into_pyarray(py),
    )?;
    d.set_item("config", fitted)?;
    Ok(d)
}
