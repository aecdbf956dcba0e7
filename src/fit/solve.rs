//! Levenberg–Marquardt (the `levenberg-marquardt` crate, MINPACK's
//! trust-region method on nalgebra) from several deterministic starts.
//!
//! The optimiser moves `z` (see [`super::space`]), so every step stays in
//! the bounds; its Jacobian is `∂r/∂q · diag(dq/dz)`. Starts: the given
//! parameters, and the best-screened points of a Kronecker (R_d)
//! low-discrepancy sequence over the box on the fit scales,
//! `t_k = frac(1/2 + k α)`, `α_j = φ_d^{−(j+1)}` with `φ_d` the root of
//! `x^{d+1} = x + 1` (Roberts' generalised golden ratio): the cost is
//! evaluated at every screened point, and LM runs from the given start and
//! from the lowest-cost points. The best converged result wins, so a bad
//! starting point does not decide the answer, and the same inputs always
//! give the same starts.

use super::objective::Objective;
use super::Event;
use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt, TerminationReason};
use nalgebra::storage::Owned;
use nalgebra::{DMatrix, DVector, Dyn};
use std::cell::Cell;

/// How far inside the box a start is put (fraction of the box): a start
/// exactly on a bound could not leave it.
const START_MARGIN: f64 = 1e-3;

/// A run whose cost falls by less than `STALL.0` of itself plus `STALL.1`
/// over ten iterations has stalled: it is over (a crawl along a valley or
/// towards a bound gains nothing a noise level could tell apart) and counts
/// as converged.
pub const STALL: (f64, f64) = (1e-7, 1e-12);

/// A run still above `PRUNE.1` times the best cost of the runs before it
/// after `PRUNE.0` iterations is abandoned: it is in another basin, and
/// crawling on would cost time without a chance of winning.
pub const PRUNE: (usize, f64) = (20, 1.5);

/// Each residual where the model cannot be evaluated.
const PENALTY: f64 = 1e100;

/// The outcome of one LM run.
#[derive(Debug, Clone)]
pub struct Run {
    /// Fit-scale values at the end.
    pub q: Vec<f64>,
    /// `Σ r²` at the start.
    pub start_cost: f64,
    /// `Σ r²` at the end.
    pub cost: f64,
    /// Jacobian evaluations (LM iterations).
    pub iterations: usize,
    /// Residual evaluations.
    pub evaluations: usize,
    /// Whether LM met its convergence test.
    pub converged: bool,
    /// LM's reason for stopping, in words.
    pub reason: String,
    /// Abandoned by [`PRUNE`] (not converged, not a failure).
    pub abandoned: bool,
    /// The run started from the given parameters.
    pub given: bool,
}

struct Lm<'a> {
    obj: &'a Objective,
    z: DVector<f64>,
    r: DVector<f64>,
    /// The model could not be evaluated at `z`: `r` is a penalty.
    failed: bool,
    iterations: Cell<usize>,
    max_iter: usize,
    on_iter: &'a dyn Fn(usize, f64),
    /// Cost at each iteration, for the stall test.
    costs: std::cell::RefCell<Vec<f64>>,
    /// Stopped because the cost no longer moved ([`STALL`]).
    stalled: Cell<bool>,
    /// The best cost of the runs before this one ([`PRUNE`]).
    best_before: Option<f64>,
    /// Abandoned by [`PRUNE`].
    abandoned: Cell<bool>,
    /// The stall test's relative and absolute parts ([`STALL`]).
    stall: (f64, f64),
}

impl Lm<'_> {
    fn q(&self, z: &DVector<f64>) -> (Vec<f64>, Vec<f64>) {
        self.obj
            .free
            .iter()
            .zip(z.iter())
            .map(|(f, &zi)| f.q_of_z(zi))
            .unzip()
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Lm<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, z: &DVector<f64>) {
        self.z.copy_from(z);
        let (q, _) = self.q(z);
        match self.obj.eval(&q, false) {
            Ok(e) => {
                self.r = e.r;
                self.failed = false;
            }
            Err(_) => {
                // A step into parameters the model cannot evaluate is
                // rejected by its cost, not the end of the run.
                self.r = DVector::from_element(self.obj.len(), PENALTY);
                self.failed = true;
            }
        }
    }

    fn params(&self) -> DVector<f64> {
        self.z.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        Some(self.r.clone())
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let it = self.iterations.get();
        if it >= self.max_iter || self.failed {
            return None;
        }
        {
            let mut costs = self.costs.borrow_mut();
            costs.push(self.r.norm_squared());
            let now = costs[costs.len() - 1];
            if let Some(best) = self.best_before {
                if costs.len() > PRUNE.0 && now > PRUNE.1 * best {
                    self.abandoned.set(true);
                    return None;
                }
            }
            if let [.., a, _, _, _, _, _, _, _, _, _, b] = costs[..] {
                if a - b <= self.stall.0 * a + self.stall.1 {
                    self.stalled.set(true);
                    return None;
                }
            }
        }
        self.iterations.set(it + 1);
        let (q, dq) = self.q(&self.z);
        let e = self.obj.eval(&q, true).ok()?;
        (self.on_iter)(it + 1, e.r.norm_squared());
        let mut j = e.j?;
        for (c, d) in dq.iter().enumerate() {
            j.column_mut(c).scale_mut(*d);
        }
        Some(j)
    }
}

fn words(t: &TerminationReason) -> String {
    match t {
        TerminationReason::User(_) => {
            "stopped at the iteration limit or where the model could not be evaluated".into()
        }
        TerminationReason::Numerical(w) => format!("non-finite {w}"),
        TerminationReason::ResidualsZero => "residuals zero".into(),
        TerminationReason::Orthogonal => "gradient test met".into(),
        TerminationReason::Converged { ftol, xtol } => match (ftol, xtol) {
            (true, true) => "cost and step tests met".into(),
            (true, false) => "cost test met".into(),
            _ => "step test met".into(),
        },
        TerminationReason::NoImprovementPossible(w) => {
            format!("no further improvement possible ({w})")
        }
        TerminationReason::LostPatience => "evaluation limit reached".into(),
        other => format!("{other:?}"),
    }
}

/// One LM run from fit-scale box position `t0` (fractions of the box).
pub fn run_from(
    obj: &Objective,
    t0: &[f64],
    max_iter: usize,
    best_before: Option<f64>,
    on_iter: &dyn Fn(usize, f64),
) -> Run {
    run_with_stall(obj, t0, max_iter, best_before, on_iter, STALL)
}

/// [`run_from`] with the stall test's tolerances `(relative, absolute)`:
/// a profile's re-fit needs its cost to a fraction of its threshold only.
pub fn run_with_stall(
    obj: &Objective,
    t0: &[f64],
    max_iter: usize,
    best_before: Option<f64>,
    on_iter: &dyn Fn(usize, f64),
    stall: (f64, f64),
) -> Run {
    let z0 = DVector::from_iterator(
        t0.len(),
        obj.free
            .iter()
            .zip(t0)
            .map(|(f, &t)| f.z_of_unit(t, START_MARGIN)),
    );
    let mut lm = Lm {
        obj,
        z: z0.clone(),
        r: DVector::zeros(obj.len()),
        failed: true,
        iterations: Cell::new(0),
        max_iter,
        on_iter,
        costs: std::cell::RefCell::new(Vec::new()),
        stalled: Cell::new(false),
        best_before,
        abandoned: Cell::new(false),
        stall,
    };
    lm.set_params(&z0);
    let start_cost = if lm.failed {
        f64::INFINITY
    } else {
        lm.r.norm_squared()
    };
    let (lm, report) = LevenbergMarquardt::new()
        .with_ftol(1e-12)
        .with_xtol(1e-10)
        .with_gtol(1e-10)
        .with_patience(max_iter.max(1))
        .minimize(lm);
    let stalled = lm.stalled.get();
    let converged = stalled
        || matches!(
            report.termination,
            TerminationReason::ResidualsZero
                | TerminationReason::Orthogonal
                | TerminationReason::Converged { .. }
                | TerminationReason::NoImprovementPossible(_)
        );
    let (q, _) = lm.q(&lm.z);
    let cost = if lm.failed {
        f64::INFINITY
    } else {
        lm.r.norm_squared()
    };
    Run {
        q,
        start_cost,
        cost,
        iterations: lm.iterations.get(),
        evaluations: report.number_of_evaluations,
        converged: converged && cost.is_finite(),
        reason: if stalled {
            format!(
                "stalled: the cost fell by less than {:.0e} of itself{} over ten iterations",
                stall.0,
                if stall.1 > STALL.1 {
                    format!(" plus {:.1e}", stall.1)
                } else {
                    String::new()
                }
            )
        } else if lm.abandoned.get() {
            format!(
                "abandoned after {} iterations: cost still above {} times the best run's",
                PRUNE.0, PRUNE.1
            )
        } else {
            words(&report.termination)
        },
        abandoned: lm.abandoned.get(),
        given: false,
    }
}

/// `φ_d`, the positive root of `x^{d+1} = x + 1`.
fn phi(d: usize) -> f64 {
    let mut x = 2.0f64;
    for _ in 0..64 {
        x = (1.0 + x).powf(1.0 / (d as f64 + 1.0));
    }
    x
}

/// Point `k` of the R_d sequence in `[0, 1)^d`.
pub fn kronecker(d: usize, k: usize) -> Vec<f64> {
    let g = phi(d);
    (0..d)
        .map(|j| (0.5 + k as f64 * g.powi(-(j as i32 + 1))).fract())
        .collect()
}

/// What the multi-start did.
#[derive(Debug, Clone)]
pub struct MultiStart {
    /// Every LM run, the given start first.
    pub runs: Vec<Run>,
    /// Index of the best converged run.
    pub best: usize,
    /// Points screened.
    pub screened: usize,
}

/// Runs LM from the given start (`t_start`, box fractions) and from the
/// `starts − 1` lowest-cost of `screen` screened points; `Err` with every
/// run when none converged.
pub fn multi_start(
    obj: &Objective,
    t_start: &[f64],
    starts: usize,
    screen: usize,
    max_iter: usize,
    model: &'static str,
    progress: &dyn Fn(&Event),
) -> std::result::Result<MultiStart, Vec<Run>> {
    let d = obj.free.len();
    let cost_at = |t: &[f64]| -> f64 {
        let q: Vec<f64> = obj
            .free
            .iter()
            .zip(t)
            .map(|(f, &ti)| f.q_at(ti.clamp(START_MARGIN, 1.0 - START_MARGIN)))
            .collect();
        obj.eval(&q, false)
            .map_or(f64::INFINITY, |e| e.r.norm_squared())
    };
    // (screened cost, box position, the given start).
    let mut points: Vec<(f64, Vec<f64>, bool)> = vec![(cost_at(t_start), t_start.to_vec(), true)];
    if starts > 1 {
        progress(&Event::Screening {
            model,
            points: screen,
        });
        // Half the points over the whole box, half over a box around the
        // given start (a factor e either way on a log scale, a fifth of the
        // box on a linear one), clipped to the bounds.
        let candidates: Vec<Vec<f64>> = (1..=screen)
            .map(|k| {
                let u = kronecker(d, k.div_ceil(2));
                if k % 2 == 1 {
                    return u;
                }
                obj.free
                    .iter()
                    .zip(&u)
                    .zip(t_start)
                    .map(|((f, &ui), &t0)| {
                        let half = match f.info.scale() {
                            super::Scale::Log => 1.0 / (f.q_hi - f.q_lo),
                            super::Scale::Linear => 0.2,
                        };
                        (t0 + (2.0 * ui - 1.0) * half).clamp(0.0, 1.0)
                    })
                    .collect()
            })
            .collect();
        let mut scored: Vec<(f64, Vec<f64>, bool)> = candidates
            .into_iter()
            .map(|t| (cost_at(&t), t, false))
            .filter(|(c, _, _)| c.is_finite())
            .collect();
        scored.sort_by(|a, b| a.0.total_cmp(&b.0));
        points.extend(scored.into_iter().take(starts - 1));
    }
    // Lowest screened cost first, so that later runs can be pruned against
    // a good one; the order does not change which run wins where none is
    // pruned.
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut runs: Vec<Run> = Vec::with_capacity(points.len());
    for (i, (_, t, given)) in points.iter().enumerate() {
        progress(&Event::Start {
            model,
            index: i + 1,
            of: points.len(),
        });
        let on_iter = |iteration: usize, cost: f64| {
            progress(&Event::Iteration {
                model,
                start: i + 1,
                iteration,
                cost,
            })
        };
        let best_before = runs
            .iter()
            .filter(|r| r.converged)
            .map(|r| r.cost)
            .fold(None, |a: Option<f64>, c| Some(a.map_or(c, |a| a.min(c))));
        let mut run = run_from(obj, t, max_iter, best_before, &on_iter);
        run.given = *given;
        runs.push(run);
    }
    let best = runs
        .iter()
        .enumerate()
        .filter(|(_, r)| r.converged)
        .min_by(|a, b| a.1.cost.total_cmp(&b.1.cost))
        .map(|(i, _)| i);
    match best {
        Some(best) => Ok(MultiStart {
            runs,
            best,
            screened: if starts > 1 { screen } else { 0 },
        }),
        None => Err(runs),
    }
}
