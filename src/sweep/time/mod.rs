//! The time-domain backends: [`TimeBackend`], something that sums the
//! decaying exponentials of time-domain modes over samples, and the f64 CPU
//! reference ([`cpu`]); the GPU's is `sweep::gpu::transient`. They see
//! time-domain modal sets and a time step only, as the frequency backends
//! see modal sets and angular frequencies.

pub mod cpu;

use crate::error::Result;
use crate::modal::TimeSet;

/// Sums of decaying exponentials at lags `m Δt`:
/// `D_q[m] = Σ_r 2 Re(a_r s_r^q e^{s_r m Δt})`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DecaySums {
    /// q = 0 (displacement).
    pub x: Vec<f64>,
    /// q = 1 (velocity).
    pub v: Vec<f64>,
    /// q = 2 (acceleration).
    pub a: Vec<f64>,
}

/// Something that sums time-domain modes over samples.
pub trait TimeBackend {
    /// A one-line description for metadata.
    fn describe(&self) -> String;

    /// [`DecaySums`] of `set` for `m = 0..n_samples` at step `dt_s`.
    /// `progress` is called with the samples finished since its last call.
    fn decay_sums(
        &mut self,
        set: &TimeSet,
        dt_s: f64,
        n_samples: usize,
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<DecaySums>;
}
