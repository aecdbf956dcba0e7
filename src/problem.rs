//! A problem: one model with the way it is summed, decided once
//! ([`Sum`]): a modal set on any backend, a closed form or a ground-frame
//! sum on the CPU in f64, or the free tire coupled to its contact patch.
//!
//! This is what `sweep`, `verify`, `truncation` and the maps build from a
//! validated configuration, and what a binding builds from its own
//! arguments: it speaks in model parameters, never in command-line flags.

use crate::error::{self, Result, Spell};
use crate::loaded::kernel::{self, At};
use crate::loaded::Loaded;
use crate::modal::ModalSet;
use crate::model::contact::Cell;
use crate::model::exact;
pub use crate::model::order::{Order, MAX_ORDER};
pub use crate::model::setup::{
    basis_words, check_finite, degrees, param_pairs, refuse_gpu_for_exact, thousands, Model,
    PlateProblem, RingProblem, Strategy,
};
use crate::sweep::Backend;
use num_complex::Complex64;

/// How a [`Problem`] is summed, with what the sum needs built: the data of
/// its [`Strategy`].
#[derive(Debug, Clone)]
pub enum Sum {
    /// A finite modal set at rest, evaluated on any backend.
    Modal(ModalSet),
    /// Every circumferential order in closed form at rest (CPU f64).
    Closed,
    /// The turning tire's ground-frame sum (CPU f64).
    Rolling,
    /// The free tire coupled to its contact patch (CPU f64).
    Loaded(Loaded),
}

/// A model with the way it is summed, decided once by [`Problem::new`] or
/// [`Problem::loaded`] and checked against the memory budget there.
#[derive(Debug, Clone)]
pub struct Problem {
    /// The model (for a loaded problem, the free tire on the patch).
    pub model: Model,
    /// How it is summed.
    pub sum: Sum,
}

impl Problem {
    /// The free tire's problem: its modal set built within `budget_bytes`
    /// where it has one; a term that is not finite (parameters beyond the
    /// f64 range) is an error naming the mode.
    pub fn new(model: Model, budget_bytes: u128) -> Result<Self> {
        let set = model.modal_set(budget_bytes)?;
        let sum = match set {
            Some(set) => {
                check_terms(&model, &set)?;
                Sum::Modal(set)
            }
            None => match model.strategy() {
                Strategy::Rolling => Sum::Rolling,
                _ => Sum::Closed,
            },
        };
        Ok(Self { model, sum })
    }

    /// The tire on its contact patch, its free model's terms checked
    /// against `budget_bytes` (the coupling checks its memory per block as
    /// it runs, [`Loaded::mobilities`]).
    pub fn loaded(loaded: Loaded, budget_bytes: u128) -> Result<Self> {
        loaded.model.check_budget(budget_bytes)?;
        Ok(Self {
            model: loaded.model,
            sum: Sum::Loaded(loaded),
        })
    }

    /// The strategy of the sum.
    pub fn strategy(&self) -> Strategy {
        match self.sum {
            Sum::Modal(_) => Strategy::Modal,
            Sum::Closed => Strategy::Closed,
            Sum::Rolling => Strategy::Rolling,
            Sum::Loaded(_) => Strategy::Loaded,
        }
    }

    /// The modal set, for a modal sum.
    pub fn modal_set(&self) -> Option<&ModalSet> {
        match &self.sum {
            Sum::Modal(set) => Some(set),
            _ => None,
        }
    }

    /// The modal set, for a modal sum, taken out of the problem.
    pub fn into_modal_set(self) -> Option<ModalSet> {
        match self.sum {
            Sum::Modal(set) => Some(set),
            _ => None,
        }
    }

    /// The tire on its patch, for a loaded problem.
    pub fn loaded_tire(&self) -> Option<&Loaded> {
        match &self.sum {
            Sum::Loaded(l) => Some(l),
            _ => None,
        }
    }

    /// The same tire without its patch, for a loaded problem (its free
    /// curve, at the loaded run's points); `None` for a free one.
    pub fn free(&self, budget_bytes: u128) -> Result<Option<Problem>> {
        match &self.sum {
            Sum::Loaded(l) => Problem::new(l.model, budget_bytes).map(Some),
            _ => Ok(None),
        }
    }

    /// The backend rule of [`Strategy::check_backend`] for this problem.
    pub fn check_backend(&self, gpu_requested: bool, spell: Spell) -> Result<()> {
        self.strategy()
            .check_backend(&self.model, gpu_requested, spell)
    }

    /// Metadata lines: the model's, and the contact's when loaded.
    pub fn describe(&self) -> Vec<(String, String)> {
        match &self.sum {
            Sum::Loaded(l) => l.describe(),
            _ => self.model.describe(),
        }
    }

    /// Where the sum ran, in words for metadata: `backend` describes the
    /// backend a modal set ran on.
    pub fn evaluated_on(&self, backend: &str) -> String {
        let threads = rayon::current_num_threads();
        match &self.sum {
            Sum::Modal(_) => backend.to_string(),
            Sum::Closed => "cpu-f64, closed-form sum over the circumferential order".to_string(),
            Sum::Rolling => format!(
                "cpu-f64 (rayon, {threads} threads), ground-frame sum over the signed orders{}",
                if self.model.is_exact() {
                    ", closed form in the circumferential order"
                } else {
                    ""
                }
            ),
            Sum::Loaded(_) => format!(
                "cpu-f64 (rayon, {threads} threads), receptance coupling with the free tire's receptances from the model's own sums in f64"
            ),
        }
    }

    /// The receptances `H(q ← p)` (m/N) for every pair `(p, q)` (force
    /// point, response point) at every bin, laid out `[pair][bin]`, on the
    /// CPU in f64: the free tire's from the model's own sums (its
    /// truncation, exact sum or speed), the loaded tire's coupled through
    /// its patch. The plate takes the full basis and a finite transverse
    /// count here.
    pub fn receptances(
        &self,
        pairs: &[(Cell, Cell)],
        omegas_rad_s: &[f64],
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Vec<Vec<Complex64>>> {
        if let Sum::Loaded(l) = &self.sum {
            return l.receptances(pairs, omegas_rad_s, progress);
        }
        crate::budget::check(
            "the receptances",
            (pairs.len() as u128).checked_mul(omegas_rad_s.len() as u128 * 16),
            "the number of points or bins",
        )?;
        kernel::check_model(&self.model)?;
        crate::lanes::map_series_blocks(omegas_rad_s, 64, pairs.len(), progress, |ws| {
            kernel::receptances(&self.model, pairs, At::Bins(ws))
        })
    }

    /// `Y(ω)` in m/(N s) at every bin: the modal set on `backend`, the
    /// other sums in f64 on the CPU (rayon over bins). A bin whose result is
    /// not finite is an error naming it.
    pub fn evaluate(
        &self,
        backend: &mut dyn Backend,
        omegas_rad_s: &[f64],
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Vec<Complex64>> {
        Ok(self.evaluate_reported(backend, omegas_rad_s, progress)?.0)
    }

    /// [`Problem::evaluate`] with the report of a converged transverse
    /// series (orders used, estimated error), where there is one.
    pub fn evaluate_reported(
        &self,
        backend: &mut dyn Backend,
        omegas_rad_s: &[f64],
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<(Vec<Complex64>, Option<exact::Convergence>)> {
        let (y, report) = match &self.sum {
            Sum::Modal(set) => {
                refuse_rigid_at_zero(&self.model, set, omegas_rad_s)?;
                (backend.evaluate(set, omegas_rad_s, progress)?, None)
            }
            Sum::Closed => self
                .model
                .closed_mobilities_reported(omegas_rad_s, progress)?,
            Sum::Rolling => (self.model.rolling_mobilities(omegas_rad_s, progress)?, None),
            // The coupling checks its own bins, naming the loaded tire.
            Sum::Loaded(l) => return Ok((l.mobilities(omegas_rad_s, progress)?, None)),
        };
        check_finite(self.model.name(), omegas_rad_s, &y)?;
        Ok((y, report))
    }
}

/// Refuses a modal term that is not finite, naming the mode.
fn check_terms(model: &Model, set: &ModalSet) -> Result<()> {
    let bad = (0..set.len()).find(|&r| {
        let (l, q) = (set.pole(r), set.residue(r));
        !(l.re.is_finite() && l.im.is_finite() && q.re.is_finite() && q.im.is_finite())
    });
    match bad {
        Some(r) => Err(error::invalid(
            &format!("{} mode {}", model.name(), model.mode_name(r)),
            format!("Lambda = {}, R = {}", set.pole(r), set.residue(r)),
            &format!(
                "is not finite: parameters beyond the range of f64 ({})",
                model.huge_params()
            ),
        )),
        None => Ok(()),
    }
}

/// A rigid-body mode (Λ = 0, a ring without foundation) has an infinite
/// response at 0 Hz: say so rather than write NaN.
fn refuse_rigid_at_zero(model: &Model, set: &ModalSet, omegas_rad_s: &[f64]) -> Result<()> {
    if !omegas_rad_s.contains(&0.0) {
        return Ok(());
    }
    match (0..set.len()).find(|&r| set.pole(r) == Complex64::new(0.0, 0.0)) {
        Some(r) => Err(error::invalid(
            &format!("{} mode {}", model.name(), model.mode_name(r)),
            "Lambda = 0",
            "is a rigid-body mode (no foundation stiffness holds it): the response at 0 Hz is infinite; start the frequency grid above 0 Hz (fmin)",
        )),
        None => Ok(()),
    }
}
