//! Errors of the library. The command line adds file and path context with
//! `anyhow`.

use thiserror::Error;

/// An error raised by the library.
#[derive(Debug, Error)]
pub enum Error {
    /// A physical or numerical parameter is out of its domain.
    #[error("parameter `{name}` = {value}: {reason}")]
    InvalidParameter {
        /// Dotted name, as in the parameter file (`plate.rho_h_kg_m2`).
        name: String,
        /// The offending value, as text.
        value: String,
        /// What the value must be.
        reason: String,
    },
    /// A problem too large for the memory of this machine.
    #[error("{what} needs {needed_bytes} bytes, more than the {limit_bytes} bytes allowed; reduce {hint}")]
    TooLarge {
        /// What would be allocated.
        what: String,
        /// Bytes it would take.
        needed_bytes: u128,
        /// Bytes allowed.
        limit_bytes: u128,
        /// Which parameter to reduce.
        hint: String,
    },
    /// The GPU backend failed or is missing.
    #[error("gpu: {0}")]
    Gpu(crate::sweep::gpu::GpuError),
    /// An input file that cannot be read or does not hold what it must.
    #[error("{path}{}: {reason}", .line.map(|l| format!(", line {l}")).unwrap_or_default())]
    File {
        /// The file's name as the user gave it.
        path: String,
        /// 1-based line of the problem, when it has one.
        line: Option<usize>,
        /// What is wrong, starting with the dataset where a file has several.
        reason: String,
    },
}

/// Result with the library's error.
pub type Result<T> = std::result::Result<T, Error>;

/// Checks that `value` is finite and `> 0`.
pub fn positive(name: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(name, num(value), "must be a finite number > 0"))
    }
}

/// Checks that `value` is finite and `>= 0`.
pub fn non_negative(name: &str, value: f64) -> Result<()> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(invalid(name, num(value), "must be a finite number >= 0"))
    }
}

/// Checks that `value` is finite.
pub fn finite(name: &str, value: f64) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(invalid(name, num(value), "must be a finite number"))
    }
}

/// An [`Error::File`].
pub fn file(path: &str, line: Option<usize>, reason: impl Into<String>) -> Error {
    Error::File {
        path: path.to_string(),
        line,
        reason: reason.into(),
    }
}

/// A number as messages write it: the shortest round-trip form, in
/// exponent notation when very large or small (`1e308`, not 309 digits).
pub fn num(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e16).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// An [`Error::InvalidParameter`].
pub fn invalid(name: &str, value: impl std::fmt::Display, reason: &str) -> Error {
    Error::InvalidParameter {
        name: name.to_string(),
        value: value.to_string(),
        reason: reason.to_string(),
    }
}
