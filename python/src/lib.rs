//! `tiresweep._tiresweep`: the compiled half of the Python package.
//!
//! Every number comes from the library crate (`tiresweep`): this module
//! converts arguments (numpy arrays, dicts, parameter files) into the
//! library's types, calls it and converts the results back. It computes
//! nothing of its own. The Python package around it (`tiresweep/`) holds the
//! documented classes, the result containers and the type stubs.
//!
//! One file a subject: [`errors`] (exceptions, running with the GIL
//! released), [`args`] (arguments in, results out), [`engine`] (backends),
//! [`config`] (the `_Config` class and its methods, each handing its work
//! to one of) [`sweep`], [`maps`], [`truncation`], [`fit`] and [`modal`];
//! [`identify`] (modal identification from measured FRFs).

use num_complex::Complex64;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use tiresweep::truncation::OCTAVES_HZ;

mod args;
mod config;
mod engine;
mod errors;
mod fit;
mod identify;
mod keywords;
mod maps;
mod modal;
mod sweep;
mod truncation;

type C = Complex64;

#[pymodule]
fn _tiresweep(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<config::PyConfig>()?;
    m.add_function(wrap_pyfunction!(modal::modal_sum, m)?)?;
    m.add_function(wrap_pyfunction!(modal::default_toml, m)?)?;
    m.add_function(wrap_pyfunction!(identify::identify, m)?)?;
    m.add_function(wrap_pyfunction!(fit::read_modal_table, m)?)?;
    m.add_function(wrap_pyfunction!(fit::read_measured_frf, m)?)?;
    m.add_function(wrap_pyfunction!(sweep::mobility_batch, m)?)?;
    m.add_function(wrap_pyfunction!(engine::backend_info, m)?)?;
    m.add_function(wrap_pyfunction!(engine::gpu_available, m)?)?;
    m.add_function(wrap_pyfunction!(modal::_bench_native, m)?)?;
    m.add("GpuError", m.py().get_type::<errors::GpuError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add(
        "OCTAVES_HZ",
        PyTuple::new(m.py(), OCTAVES_HZ.iter().copied())?,
    )?;
    Ok(())
}
