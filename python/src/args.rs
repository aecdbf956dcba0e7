//! Arguments from Python, checked as the library checks its own: arrays,
//! frequencies, truncation orders, counts, points, numbers, the values of
//! a parameter dict, the model's name; and the conversions back (TOML
//! values, complex arrays).

use crate::errors::{invalid, lib_err};
use crate::C;
use numpy::{PyArray1, PyReadonlyArray1, PyReadonlyArrayDyn};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList};
use tiresweep::error;
use tiresweep::problem::Order;

/// The invalid-parameter error of a Python value `v` given for `name`,
/// shown by its `repr` (empty where `repr` itself fails).
pub(crate) fn bad_value(name: &str, v: &Bound<'_, PyAny>, reason: &str) -> PyErr {
    invalid(
        name,
        v.repr().map(|r| r.to_string()).unwrap_or_default(),
        reason,
    )
}

pub(crate) fn f64s(a: &PyReadonlyArray1<'_, f64>) -> Vec<f64> {
    match a.as_slice() {
        Ok(s) => s.to_vec(),
        Err(_) => a.as_array().iter().copied().collect(),
    }
}

pub(crate) fn c64s(a: &PyReadonlyArray1<'_, C>) -> Vec<C> {
    match a.as_slice() {
        Ok(s) => s.to_vec(),
        Err(_) => a.as_array().iter().copied().collect(),
    }
}

/// Frequencies in Hz: at least one, each finite, `>= 0` and at most
/// [`tiresweep::grid::MAX_FREQ_HZ`], within the memory budget per bin.
pub(crate) fn check_freqs(name: &str, freqs: &[f64]) -> PyResult<()> {
    if freqs.is_empty() {
        return Err(invalid(name, "[]", "needs at least one frequency"));
    }
    for &f in freqs {
        error::non_negative(name, f).map_err(lib_err)?;
        if f > tiresweep::grid::MAX_FREQ_HZ {
            return Err(invalid(
                name,
                error::num(f),
                &format!("must be at most {:e} Hz", tiresweep::grid::MAX_FREQ_HZ),
            ));
        }
    }
    tiresweep::budget::check_bins(freqs.len(), &format!("the length of {name}")).map_err(lib_err)
}

pub(crate) fn check_bytes(what: &str, needed: Option<u128>, hint: &str) -> PyResult<()> {
    tiresweep::budget::check(what, needed, hint).map_err(lib_err)
}

pub(crate) fn omegas_of(freqs: &[f64]) -> Vec<f64> {
    freqs
        .iter()
        .map(|f| 2.0 * std::f64::consts::PI * f)
        .collect()
}

/// A Python number as a TOML value (bool, int or float: every model
/// parameter is a number).
pub(crate) fn toml_scalar(key: &str, v: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if v.is_instance_of::<PyBool>() {
        return Err(invalid(key, v.repr()?, "must be a number"));
    }
    if v.is_instance_of::<PyInt>() {
        return Ok(toml::Value::Integer(v.extract()?));
    }
    if v.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(v.extract()?));
    }
    // numpy scalars and anything else with __float__.
    if let Ok(x) = v.extract::<f64>() {
        return Ok(toml::Value::Float(x));
    }
    Err(bad_value(key, v, "must be a number"))
}

/// A TOML value as a Python object.
pub(crate) fn toml_to_py<'py>(py: Python<'py>, v: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        toml::Value::String(s) => s.into_pyobject(py)?.into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(x) => x.into_pyobject(py)?.into_any(),
        toml::Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any(),
        toml::Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        toml::Value::Array(a) => {
            let l = PyList::empty(py);
            for x in a {
                l.append(toml_to_py(py, x)?)?;
            }
            l.into_any()
        }
        toml::Value::Table(t) => {
            let d = PyDict::new(py);
            for (k, x) in t {
                d.set_item(k, toml_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// `m_max` / `n_max` as an [`Order`]: a whole number, `math.inf` or
/// `"inf"`.
pub(crate) fn order_arg(name: &str, v: &Bound<'_, PyAny>) -> PyResult<Order> {
    count_arg(name, v, true)
}

/// A count that has no `inf` (`max_model_order`, `starts`): a whole number
/// >= 0, said so by name otherwise.
pub(crate) fn whole_arg(name: &str, v: &Bound<'_, PyAny>) -> PyResult<usize> {
    match count_arg(name, v, false)? {
        Order::Finite(n) => Ok(n),
        Order::Exact => Err(invalid(name, "inf", "must be a whole number >= 0")),
    }
}

/// A whole number >= 0, or with `inf_ok` also `math.inf` or `"inf"`.
fn count_arg(name: &str, v: &Bound<'_, PyAny>, inf_ok: bool) -> PyResult<Order> {
    let expected = if inf_ok {
        "must be a whole number >= 0 or inf"
    } else {
        "must be a whole number >= 0"
    };
    if v.is_instance_of::<PyBool>() {
        return Err(invalid(name, v.repr()?, expected));
    }
    if let Ok(s) = v.extract::<String>() {
        return match Order::parse(&s) {
            Ok(Order::Exact) if !inf_ok => Err(invalid(name, format!("{s:?}"), expected)),
            Ok(o) => Ok(o),
            Err(_) if !inf_ok => Err(invalid(name, format!("{s:?}"), expected)),
            Err(why) => Err(invalid(name, format!("{s:?}"), &why)),
        };
    }
    if let Ok(n) = v.extract::<i64>() {
        return usize::try_from(n)
            .map(Order::Finite)
            .map_err(|_| invalid(name, n, expected));
    }
    if let Ok(x) = v.extract::<f64>() {
        if x == f64::INFINITY && inf_ok {
            return Ok(Order::Exact);
        }
        if x.is_finite() && x >= 0.0 && x.fract() == 0.0 && x < 2f64.powi(53) {
            return Ok(Order::Finite(x as usize));
        }
        return Err(invalid(name, error::num(x), expected));
    }
    Err(invalid(name, v.repr()?, expected))
}

pub(crate) fn point_arg(name: &str, v: &Bound<'_, PyAny>) -> PyResult<(f64, f64)> {
    v.extract::<(f64, f64)>()
        .map_err(|_| bad_value(name, v, "must be a pair (x_m, y_m)"))
}

pub(crate) fn float_arg(name: &str, v: &Bound<'_, PyAny>) -> PyResult<f64> {
    if v.is_instance_of::<PyBool>() {
        return Err(invalid(name, v.repr()?, "must be a number"));
    }
    v.extract::<f64>()
        .map_err(|_| bad_value(name, v, "must be a number"))
}

/// An enum of the parameter file from its name, with serde's message.
pub(crate) fn named<T: serde::de::DeserializeOwned>(
    name: &str,
    v: &Bound<'_, PyAny>,
) -> PyResult<T> {
    let s: String = v
        .extract()
        .map_err(|_| bad_value(name, v, "must be a string"))?;
    toml::Value::String(s.clone())
        .try_into::<T>()
        .map_err(|e| invalid(name, format!("{s:?}"), &e.to_string()))
}

/// Which model a call is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    Ring,
    Plate,
}

pub(crate) fn kind_arg(model: &str) -> PyResult<Kind> {
    match model {
        "ring" => Ok(Kind::Ring),
        "plate" => Ok(Kind::Plate),
        _ => Err(invalid(
            "model",
            format!("{model:?}"),
            "must be \"ring\" or \"plate\"",
        )),
    }
}

impl Kind {
    /// The model's name, as `model=` spells it.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Kind::Ring => "ring",
            Kind::Plate => "plate",
        }
    }
}

/// A complex vector as a numpy array (complex128).
pub(crate) fn c_array<'py>(py: Python<'py>, v: Vec<C>) -> Bound<'py, PyArray1<C>> {
    PyArray1::from_vec(py, v)
}

/// A one-dimensional real array as a vector; `ValueError` naming `name`
/// for any other number of dimensions.
pub(crate) fn vector(name: &str, a: &PyReadonlyArrayDyn<'_, f64>) -> PyResult<Vec<f64>> {
    let v = a.as_array();
    if v.ndim() != 1 {
        return Err(invalid(
            name,
            format!("an array of shape {:?}", v.shape()),
            "must be one-dimensional",
        ));
    }
    Ok(match a.as_slice() {
        Ok(s) => s.to_vec(),
        Err(_) => v.iter().copied().collect(),
    })
}
