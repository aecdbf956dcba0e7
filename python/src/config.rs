//! The parameter set of a model (`_Config`): how the Python classes hold
//! it, the options of a call applied to it and their validation, and its
//! construction and serialisation. The methods that compute live in the
//! file of their subject, each with its own `#[pymethods]` block
//! (`sweep.rs`, `maps.rs`, `modal.rs`, `fit.rs`, `truncation.rs`).

use crate::args::{
    bad_value, float_arg, kind_arg, named, order_arg, point_arg, toml_scalar, toml_to_py, Kind,
};
use crate::errors::{invalid, lib_err};
use pyo3::exceptions::{PyFileNotFoundError, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use tiresweep::model::plate::Basis;
use tiresweep::model::ring::PressureForm;
use tiresweep::params::Config;
use tiresweep::problem::Model;

/// A validated parameter set: the whole parameter file of the library
/// (`tiresweep::params::Config`), of which a `Ring` uses `[ring]`, the ring
/// truncation and the ring points, and a `Plate` the plate's.
#[pyclass(name = "_Config", module = "tiresweep._tiresweep", frozen)]
#[derive(Clone)]
pub(crate) struct PyConfig {
    pub(crate) config: Config,
    pub(crate) source: String,
}

impl PyConfig {
    /// A copy with the call's options (`opts`, a dict) applied and the
    /// result validated as the command line validates its plan.
    pub(crate) fn with(&self, kind: Kind, opts: Option<&Bound<'_, PyDict>>) -> PyResult<Config> {
        let mut c = self.config.clone();
        let (mut hoop_given, mut n_tol_given) = (None, None);
        let mut sensor_given = false;
        if let Some(opts) = opts {
            for (k, v) in opts.iter() {
                let key: String = k.extract()?;
                if v.is_none() {
                    continue;
                }
                match (kind, key.as_str()) {
                    (Kind::Plate, "m_max") => c.truncation.plate_m_max = order_arg("m_max", &v)?,
                    (Kind::Plate, "n_max") => {
                        c.truncation.plate_n_max = order_arg("n_max", &v)?;
                    }
                    (Kind::Plate, "n_tol") => {
                        c.truncation.plate_n_tol = float_arg("n_tol", &v)?;
                        n_tol_given = Some(c.truncation.plate_n_tol);
                    }
                    (Kind::Plate, "basis") => c.truncation.basis = named::<Basis>("basis", &v)?,
                    (Kind::Plate, "drive") => {
                        let (x, y) = point_arg("drive", &v)?;
                        c.points.plate_drive_x_m = Some(x);
                        c.points.plate_drive_y_m = Some(y);
                    }
                    (Kind::Plate, "resp") => {
                        let (x, y) = point_arg("resp", &v)?;
                        c.points.plate_resp_x_m = Some(x);
                        c.points.plate_resp_y_m = Some(y);
                    }
                    (Kind::Ring, "n_max") => c.truncation.ring_n_max = order_arg("n_max", &v)?,
                    (Kind::Ring, "pressure") => {
                        c.truncation.pressure = named::<PressureForm>("pressure", &v)?;
                    }
                    (Kind::Ring, "drive_deg") => {
                        c.points.ring_drive_deg = Some(float_arg("drive_deg", &v)?);
                    }
                    (Kind::Ring, "resp_deg") => {
                        c.points.ring_resp_deg = Some(float_arg("resp_deg", &v)?);
                    }
                    (_, "speed_km_h") => c.rolling.speed_km_h = float_arg("speed_km_h", &v)?,
                    (_, "loaded") => {
                        c.contact.loaded = v
                            .extract::<bool>()
                            .map_err(|_| bad_value("loaded", &v, "must be True or False"))?;
                    }
                    (_, "sensor") => {
                        c.rolling.sensor =
                            named::<tiresweep::model::rolling::Sensor>("sensor", &v)?;
                        sensor_given = true;
                    }
                    (_, "hoop_fraction") => {
                        c.rolling.hoop_fraction = float_arg("hoop_fraction", &v)?;
                        hoop_given = Some(c.rolling.hoop_fraction);
                    }
                    _ => {
                        return Err(invalid(
                            &key,
                            v.repr()?,
                            &format!("is not an option of the {}", kind.name()),
                        ))
                    }
                }
            }
        }
        // An option that has no effect in this call is refused, with what
        // it needs.
        if let Some(h) = hoop_given {
            if c.rolling.is_rest() {
                return Err(invalid(
                    "hoop_fraction",
                    tiresweep::error::num(h),
                    "is not used at speed 0: it shares the centrifugal load of a turning tire (give speed_km_h, or [rolling] speed_km_h in the parameter file)",
                ));
            }
        }
        if sensor_given && c.rolling.is_rest() {
            return Err(invalid(
                "sensor",
                c.rolling.sensor.name(),
                "is not used at speed 0: at rest the fixed and the material readings are one (give speed_km_h, or [rolling] speed_km_h in the parameter file)",
            ));
        }
        if let Some(t) = n_tol_given {
            if c.truncation.plate_n_max != tiresweep::model::Order::Exact {
                return Err(invalid(
                    "n_tol",
                    tiresweep::error::num(t),
                    "has no effect with a finite n_max: it is the tolerance of the converged transverse series (n_max=\"inf\")",
                ));
            }
        }
        validate(&c)?;
        Ok(c)
    }

    /// [`PyConfig::with`] for a call that runs at rest only (`what`, its
    /// name): a speed, from the call or the parameter file's `[rolling]`,
    /// is refused by name.
    pub(crate) fn with_at_rest(
        &self,
        kind: Kind,
        opts: Option<&Bound<'_, PyDict>>,
        what: &str,
    ) -> PyResult<Config> {
        let c = self.with(kind, opts)?;
        if c.contact.loaded && what != "modes" {
            return Err(invalid(
                "loaded",
                "True",
                &format!(
                    "{}.{what} does not take the loaded tire yet (the parameter file's [contact] loaded = true); mobility, modes and contact_green take it",
                    match kind {
                        Kind::Ring => "Ring",
                        Kind::Plate => "Plate",
                    }
                ),
            ));
        }
        if !c.rolling.is_rest() {
            return Err(invalid(
                "speed_km_h",
                tiresweep::error::num(c.rolling.speed_km_h),
                &format!(
                    "{}.{what} does not take the rolling tire yet and runs at rest only; mobility and mobility_batch take the speed",
                    match kind {
                        Kind::Ring => "Ring",
                        Kind::Plate => "Plate",
                    }
                ),
            ));
        }
        Ok(c)
    }
}

/// The checks of the command line's plan that concern the parameters: every
/// value, and the stability of the ring.
pub(crate) fn validate(c: &Config) -> PyResult<()> {
    c.validate().map_err(lib_err)?;
    c.check_ring_stability().map_err(lib_err)
}

pub(crate) fn model_of(c: &Config, kind: Kind) -> Model {
    match kind {
        Kind::Ring => c.ring_model(),
        Kind::Plate => c.plate_model(),
    }
}

#[pymethods]
impl PyConfig {
    /// The reference tire (docs/model.md §4).
    #[staticmethod]
    fn reference() -> Self {
        Self {
            config: Config::default(),
            source: "built-in reference tire".into(),
        }
    }

    /// A parameter file (TOML), read through the library's 1 MiB limit;
    /// messages name the file, line, column and key.
    #[staticmethod]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        from_file(path)
    }

    /// The reference tire with the keys of `params` (one model's table of
    /// the parameter file: `{"rho_h_kg_m2": 12.0}`) replaced.
    #[staticmethod]
    fn from_params(model: &str, params: &Bound<'_, PyDict>) -> PyResult<Self> {
        from_params(model, params)
    }

    /// A parameter file's text (what `to_toml` writes), checked as a file
    /// is; `source` says where it came from. Pickling goes through it.
    #[staticmethod]
    fn from_toml(text: &str, source: String) -> PyResult<Self> {
        let config = Config::from_toml(text).map_err(|e| {
            let (_, words) = Config::toml_error_words(text, &e);
            pyo3::exceptions::PyValueError::new_err(format!("parameter text of {source}: {words}"))
        })?;
        validate(&config)?;
        Ok(PyConfig { config, source })
    }

    /// Where the parameters came from.
    #[getter]
    fn source(&self) -> String {
        self.source.clone()
    }

    /// One model's parameters, or the whole file (`model=None`), as a dict.
    #[pyo3(signature = (model = None))]
    fn params<'py>(&self, py: Python<'py>, model: Option<&str>) -> PyResult<Bound<'py, PyAny>> {
        params(self, py, model)
    }

    /// The whole parameter set as parameter-file text.
    fn to_toml(&self) -> PyResult<String> {
        toml::to_string(&self.config).map_err(|e| PyRuntimeError::new_err(e.to_string()))
    }

    fn __repr__(&self) -> String {
        format!("_Config(source={:?})", self.source)
    }
}

/// A parameter file (TOML), validated.
fn from_file(path: PathBuf) -> PyResult<PyConfig> {
    if !path.exists() {
        return Err(PyFileNotFoundError::new_err(format!(
            "parameter file {} does not exist",
            path.display()
        )));
    }
    let config = tiresweep::io::load_config(&path).map_err(lib_err)?;
    validate(&config)?;
    Ok(PyConfig {
        config,
        source: path.display().to_string(),
    })
}

/// The reference tire with one model's keys replaced (see
/// [`PyConfig::from_params`]).
fn from_params(model: &str, params: &Bound<'_, PyDict>) -> PyResult<PyConfig> {
    kind_arg(model)?;
    let mut table = toml::map::Map::new();
    for (k, v) in params.iter() {
        let key: String = k
            .extract()
            .map_err(|_| bad_value(model, &k, "parameter names must be strings"))?;
        let value = toml_scalar(&format!("{model}.{key}"), &v)?;
        table.insert(key, value);
    }
    let mut root = match toml::Value::try_from(Config::default()) {
        Ok(toml::Value::Table(t)) => t,
        _ => unreachable!("a Config serialises to a table"),
    };
    let section = root
        .get_mut(model)
        .and_then(|v| v.as_table_mut())
        .expect("the config has the model's table");
    // Unknown keys must reach serde (deny_unknown_fields): insert them
    // all, then deserialise the whole file.
    for (k, v) in table {
        section.insert(k, v);
    }
    let config: Config = toml::Value::Table(root)
        .try_into()
        .map_err(|e: toml::de::Error| {
            PyValueError::new_err(format!("{model}: {}", e.message().trim_end()))
        })?;
    validate(&config)?;
    Ok(PyConfig {
        config,
        source: "Python dict over the built-in reference tire".into(),
    })
}

/// One model's parameters, or the whole file, as a dict.
fn params<'py>(
    cfg: &PyConfig,
    py: Python<'py>,
    model: Option<&str>,
) -> PyResult<Bound<'py, PyAny>> {
    let v = match model {
        None => toml::Value::try_from(&cfg.config),
        Some(m) => match kind_arg(m)? {
            Kind::Ring => toml::Value::try_from(cfg.config.ring),
            Kind::Plate => toml::Value::try_from(cfg.config.plate),
        },
    }
    .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    toml_to_py(py, &v)
}
