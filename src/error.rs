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
    Gpu(String),
}

/// Result with the library's error.
pub type Result<T> = std::result::Result<T, Error>;

/// Checks that `value` is finite and `> 0`.
pub fn positive(name: &str, value: f64) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(invalid(name, value, "must be a finite number > 0"))
    }
}

/// Checks that `value` is finite and `>= 0`.
pub fn non_negative(name: &str, value: f64) -> Result<()> {
    if value.is_finite() && value >= 0.0 {
        Ok(())
    } else {
        Err(invalid(name, value, "must be a finite number >= 0"))
    }
}

/// Checks that `value` is finite.
pub fn finite(name: &str, value: f64) -> Result<()> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(invalid(name, value, "must be a finite number"))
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
