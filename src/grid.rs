//! Frequency grids: linear (0 Hz allowed) or logarithmic.

use crate::error::{self, Result};
use std::f64::consts::PI;

/// Spacing of a frequency grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Spacing {
    /// Equal steps in Hz.
    #[default]
    Linear,
    /// Equal ratios; needs `fmin > 0`.
    Log,
}

/// The highest frequency a grid may reach, Hz: far beyond any structural
/// vibration, and low enough that `ω²` times any validated stiffness ratio
/// stays well inside the f64 range.
pub const MAX_FREQ_HZ: f64 = 1e9;

/// Bytes a command holds per frequency bin (the grid, one or two models'
/// mobilities, their CSV text and plot points), for the memory budget.
pub const BYTES_PER_BIN: u128 = 512;

/// A frequency grid of `bins` points from `fmin_hz` to `fmax_hz` inclusive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreqGrid {
    /// First frequency, Hz.
    pub fmin_hz: f64,
    /// Last frequency, Hz.
    pub fmax_hz: f64,
    /// Number of points (≥ 1; 1 means `fmin_hz` alone).
    pub bins: usize,
    /// Spacing.
    pub spacing: Spacing,
}

impl FreqGrid {
    /// A validated grid; the error names the bad option.
    pub fn new(fmin_hz: f64, fmax_hz: f64, bins: usize, spacing: Spacing) -> Result<Self> {
        error::non_negative("fmin", fmin_hz)?;
        error::finite("fmax", fmax_hz)?;
        for (name, f) in [("fmin", fmin_hz), ("fmax", fmax_hz)] {
            if f > MAX_FREQ_HZ {
                return Err(error::invalid(
                    name,
                    error::num(f),
                    &format!("must be at most {MAX_FREQ_HZ:e} Hz"),
                ));
            }
        }
        if bins == 0 {
            return Err(error::invalid("bins", bins, "must be at least 1"));
        }
        if bins > 1 && fmax_hz <= fmin_hz {
            return Err(error::invalid(
                "fmax",
                fmax_hz,
                &format!(
                    "must be greater than fmin = {fmin_hz} Hz (empty or inverted frequency range)"
                ),
            ));
        }
        if spacing == Spacing::Log && fmin_hz <= 0.0 {
            return Err(error::invalid(
                "fmin",
                fmin_hz,
                "must be > 0 Hz for a logarithmic grid",
            ));
        }
        Ok(Self {
            fmin_hz,
            fmax_hz,
            bins,
            spacing,
        })
    }

    /// Frequency of bin `i`, Hz.
    pub fn freq_hz(&self, i: usize) -> f64 {
        if self.bins == 1 {
            return self.fmin_hz;
        }
        let t = i as f64 / (self.bins - 1) as f64;
        match self.spacing {
            Spacing::Linear => self.fmin_hz + t * (self.fmax_hz - self.fmin_hz),
            Spacing::Log => self.fmin_hz * (self.fmax_hz / self.fmin_hz).powf(t),
        }
    }

    /// Every frequency, Hz.
    pub fn freqs_hz(&self) -> Vec<f64> {
        (0..self.bins).map(|i| self.freq_hz(i)).collect()
    }

    /// Every angular frequency, rad/s.
    pub fn omegas_rad_s(&self) -> Vec<f64> {
        (0..self.bins).map(|i| 2.0 * PI * self.freq_hz(i)).collect()
    }
}
