//! Modal identification from measured FRFs (`identify`): the arrays in,
//! the library's `identify::identify`, and its result as a dict of numpy
//! arrays.

use crate::args::{vector, whole_arg};
use crate::errors::{invalid, run_watched};
use crate::C;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyReadonlyArrayDyn};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use tiresweep::identify::{self as lib, Criteria, FrfSet, Identification, Options};
use tiresweep::io::uff::Quantity;

/// The FRFs: `frf` of shape `(n_resp, n_bins)` (one reference) or
/// `(n_resp, n_ref, n_bins)`, `n_bins` the length of `freq_hz`; the
/// library checks the numbers.
fn frf_set(freqs: Vec<f64>, frf: &PyReadonlyArrayDyn<'_, C>) -> PyResult<FrfSet> {
    let v = frf.as_array();
    let shape = v.shape().to_vec();
    let (n_resp, n_ref, nf) = match shape[..] {
        [o, k] => (o, 1, k),
        [o, i, k] => (o, i, k),
        _ => {
            return Err(invalid(
                "frf",
                format!("an array of shape {shape:?}"),
                "must be of shape (n_resp, n_bins) or (n_resp, n_ref, n_bins)",
            ))
        }
    };
    if nf != freqs.len() {
        return Err(invalid(
            "frf",
            format!("an array of shape {shape:?}"),
            &format!(
                "its last axis must hold one value per frequency of freq_hz ({})",
                freqs.len()
            ),
        ));
    }
    // C order of (n_resp, n_ref, n_bins) is the library's layout (ndarray's
    // slice is C order only; its iterator walks C order whatever the
    // strides).
    let data: Vec<C> = match v.as_slice() {
        Some(s) => s.to_vec(),
        None => v.iter().copied().collect(),
    };
    FrfSet::new(freqs, n_resp, n_ref, data).map_err(crate::errors::lib_err)
}

/// The FRFs as mobility: an accelerance divided by iω (its 0 Hz bin
/// dropped), a receptance times iω.
fn as_mobility(set: FrfSet, quantity: Quantity) -> PyResult<FrfSet> {
    if quantity == Quantity::Mobility {
        return Ok(set);
    }
    let nf = set.freqs_hz.len();
    let keep: Vec<usize> = (0..nf)
        .filter(|&k| quantity.to_mobility(set.freqs_hz[k], C::ONE).is_some())
        .collect();
    let freqs: Vec<f64> = keep.iter().map(|&k| set.freqs_hz[k]).collect();
    let data: Vec<C> = set
        .data
        .chunks(nf)
        .flat_map(|c| {
            keep.iter()
                .filter_map(|&k| quantity.to_mobility(set.freqs_hz[k], c[k]))
                .collect::<Vec<C>>()
        })
        .collect();
    FrfSet::new(freqs, set.n_resp, set.n_ref, data).map_err(crate::errors::lib_err)
}

/// `tiresweep.identify`: see the Python package's docstring.
#[pyfunction]
#[pyo3(signature = (
    freq_hz, frf, angles_deg, fmin_hz, fmax_hz, max_model_order, min_stable,
    freq_tol, damp_tol, mac_min, poles_hz, max_circ_order, doublet_window, refine,
    drive_deg, fold_check, quantity
))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn identify<'py>(
    py: Python<'py>,
    freq_hz: PyReadonlyArrayDyn<'py, f64>,
    frf: PyReadonlyArrayDyn<'py, C>,
    angles_deg: Option<PyReadonlyArrayDyn<'py, f64>>,
    fmin_hz: Option<f64>,
    fmax_hz: Option<f64>,
    max_model_order: Option<&Bound<'py, PyAny>>,
    min_stable: Option<&Bound<'py, PyAny>>,
    freq_tol: f64,
    damp_tol: f64,
    mac_min: f64,
    poles_hz: Option<PyReadonlyArrayDyn<'py, f64>>,
    max_circ_order: Option<&Bound<'py, PyAny>>,
    doublet_window: f64,
    refine: bool,
    drive_deg: Option<f64>,
    fold_check: bool,
    quantity: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let freqs = vector("freq_hz", &freq_hz)?;
    let angles = angles_deg.map(|a| vector("angles_deg", &a)).transpose()?;
    if angles.is_none() && drive_deg.is_some() {
        return Err(invalid(
            "drive_deg",
            drive_deg.unwrap_or_default(),
            "names the drive's angle for angles_deg: give the response angles too",
        ));
    }
    let Some(quantity) = Quantity::from_name(quantity) else {
        return Err(invalid(
            "quantity",
            quantity,
            "must be \"mobility\", \"accelerance\" or \"receptance\"",
        ));
    };
    let set = as_mobility(frf_set(freqs, &frf)?, quantity)?;
    let opts = Options {
        fmin_hz,
        fmax_hz,
        max_model_order: max_model_order
            .map(|v| whole_arg("max_model_order", v))
            .transpose()?,
        criteria: Criteria {
            freq_rel: freq_tol,
            damp_rel: damp_tol,
            mac_min,
        },
        min_stable: min_stable.map(|v| whole_arg("min_stable", v)).transpose()?,
        poles_hz: poles_hz.map(|p| vector("poles_hz", &p)).transpose()?,
        max_circ_order: max_circ_order
            .map(|v| whole_arg("max_circ_order", v))
            .transpose()?,
        doublet_window,
        refine,
        drive_deg,
        fold_check,
    };
    let id = run_watched(py, |_| {
        Ok(lib::identify(&set, angles.as_deref(), &opts, &|k| {
            k.to_string()
        })?)
    })?;
    result_dict(py, &set, &id)
}

/// The dict of an identification (see the Python docstring).
fn result_dict<'py>(
    py: Python<'py>,
    frf: &FrfSet,
    id: &Identification,
) -> PyResult<Bound<'py, PyDict>> {
    let modes = &id.modes;
    let in_table = id.table_rows();
    let f64_col = |f: &dyn Fn(&lib::Mode) -> f64| {
        PyArray1::from_vec(py, modes.iter().map(f).collect::<Vec<f64>>())
    };
    let i64_col = |f: &dyn Fn(usize, &lib::Mode) -> i64| {
        PyArray1::from_vec(
            py,
            modes
                .iter()
                .enumerate()
                .map(|(r, m)| f(r, m))
                .collect::<Vec<i64>>(),
        )
    };
    let table = PyDict::new(py);
    table.set_item("mode", i64_col(&|r, _| r as i64))?;
    let circ =
        |m: &lib::Mode, f: &dyn Fn(&lib::circ::Label) -> f64| m.circ.as_ref().map_or(f64::NAN, f);
    table.set_item(
        "circ_order",
        i64_col(&|_, m| m.circ.as_ref().map_or(-1, |c| c.order as i64)),
    )?;
    table.set_item("freq_hz", f64_col(&|m| m.freq_hz))?;
    table.set_item("loss_factor", f64_col(&|m| m.loss_factor))?;
    table.set_item("viscous_freq_hz", f64_col(&|m| m.viscous_freq_hz))?;
    table.set_item("damping_ratio", f64_col(&|m| m.damping_ratio))?;
    table.set_item("mpc", f64_col(&|m| m.mpc))?;
    table.set_item("order_share", f64_col(&|m| circ(m, &|c| c.share)))?;
    table.set_item("ellipticity", f64_col(&|m| circ(m, &|c| c.ellipticity)))?;
    table.set_item(
        "orientation_deg",
        f64_col(&|m| circ(m, &|c| c.orientation_deg)),
    )?;
    table.set_item("stable_orders", i64_col(&|_, m| m.stable_orders as i64))?;
    table.set_item("from_model_order", i64_col(&|_, m| m.from_order as i64))?;
    table.set_item(
        "doublet_with",
        i64_col(&|_, m| m.doublet.map_or(-1, |d| d as i64)),
    )?;
    table.set_item(
        "in_table",
        PyArray1::from_vec(py, in_table.iter().map(Option::is_none).collect()),
    )?;

    let n = modes.len();
    let shapes: Vec<C> = modes.iter().flat_map(|m| m.shape.iter().copied()).collect();
    let n_shares = if id.basis.is_some() {
        id.circ_max + 1
    } else {
        0
    };
    let shares: Vec<f64> = modes
        .iter()
        .flat_map(|m| m.circ.iter().flat_map(|c| c.shares.iter().copied()))
        .collect();
    let residues: Vec<C> = modes
        .iter()
        .flat_map(|m| id.fit.residues[m.fit_row].iter().copied())
        .collect();
    let could_be: Vec<Option<Vec<usize>>> = modes.iter().map(|m| m.folded.clone()).collect();
    let (lo, hi) = id.bins;
    let nb = hi - lo;
    let n_frf = frf.n_resp * frf.n_ref;
    let synthesised: Vec<C> = id.fit.synthesised.iter().flatten().copied().collect();
    let d = PyDict::new(py);
    d.set_item("table", table)?;
    d.set_item("shapes", array2(py, (n, frf.n_resp), shapes)?)?;
    d.set_item("shares", array2(py, (n, n_shares), shares)?)?;
    d.set_item(
        "residues",
        numpy::ndarray::Array3::from_shape_vec((n, frf.n_resp, frf.n_ref), residues)
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("internal: {e}")))?
            .into_pyarray(py),
    )?;
    d.set_item("could_be", could_be)?;
    d.set_item("fit_hz", id.fit_hz)?;
    d.set_item("model_orders", id.orders.len())?;
    d.set_item("converged", id.converged)?;
    d.set_item("fit_error", PyArray1::from_vec(py, id.fit.error.clone()))?;
    d.set_item("synthesised", array2(py, (n_frf, nb), synthesised)?)?;
    d.set_item(
        "band_freq_hz",
        PyArray1::from_vec(py, frf.freqs_hz[lo..hi].to_vec()),
    )?;
    d.set_item("band_hz", id.band_hz)?;
    d.set_item("circ_max", id.circ_max)?;
    d.set_item("notes", id.notes.clone())?;
    d.set_item("choice", id.choice.clone())?;
    Ok(d)
}

fn array2<'py, T: numpy::Element>(
    py: Python<'py>,
    shape: (usize, usize),
    v: Vec<T>,
) -> PyResult<Bound<'py, PyAny>> {
    let a = Array2::from_shape_vec(shape, v)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(format!("internal: {e}")))?;
    Ok(a.into_pyarray(py).into_any())
}
