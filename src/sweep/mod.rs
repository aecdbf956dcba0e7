//! Backends that evaluate a [`ModalSet`] on a frequency grid.
//!
//! Every backend computes `Y(ω_i) = iω_i Σ_r R_r / (Λ_r − ω_i²)` for every
//! bin i and nothing else; the models have already reduced themselves to a
//! modal set.

pub mod cpu;
pub mod gpu;
pub mod time;

use crate::modal::ModalSet;
use num_complex::Complex64;

/// Something that evaluates modal sets.
pub trait Backend {
    /// A one-line description for file metadata and stderr
    /// (`cpu-f64 (rayon, 2 threads)`, or the GPU adapter).
    fn describe(&self) -> String;

    /// True for the f64 CPU backend, which has faster structured paths of
    /// its own for some maps.
    fn is_cpu(&self) -> bool {
        false
    }

    /// `Y(ω)` in m/(N s) for every `omegas_rad_s`. `progress` is called with
    /// the number of bins finished since its last call.
    fn evaluate(
        &mut self,
        set: &ModalSet,
        omegas_rad_s: &[f64],
        progress: &(dyn Fn(u64) + Sync),
    ) -> crate::error::Result<Vec<Complex64>>;

    /// Grouped sums `S_g(ω) = Σ_{r in group g} R_r / (Λ_r − ω²)`, without the
    /// factor `iω`, for groups `offsets[g]..offsets[g + 1]` of `set`; output
    /// `[bin * n_groups + g]`. Maps and truncation studies are built on it.
    fn group_sums(
        &mut self,
        set: &ModalSet,
        offsets: &[usize],
        omegas_rad_s: &[f64],
        progress: &(dyn Fn(u64) + Sync),
    ) -> crate::error::Result<Vec<Complex64>>;
}
