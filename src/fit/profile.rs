//! Profile-likelihood intervals (docs/model.md §8).
//!
//! The profile of free parameter `i` is the cost with `q_i` held and every
//! other free parameter re-fitted,
//!
//! ```text
//! P_i(q_i) = min over q_{j≠i} of S(q),      ΔP_i = P_i(q_i) − S(q̂)
//! ```
//!
//! and its 95 % interval is where `ΔP_i` stays below the threshold
//!
//! ```text
//! Δ*_i = t² · C_ii / [(JᵀJ)⁻¹]_ii
//! ```
//!
//! With equal weights `C_ii / [(JᵀJ)⁻¹]_ii = c²`, so `Δ*` is `χ²₁(0.95) =
//! 1.96²` with known noise (`c = 1`) and `F(1, m − p; 0.95) · ĉ² =
//! t²_{m−p} ĉ²` with noise estimated from the residuals (the likelihood
//! ratio region of Bates and Watts). With unequal weights the cost is not a
//! log-likelihood; the ratio carries the sandwich covariance's magnitude
//! adjustment, so that wherever the cost is quadratic the profile interval
//! is exactly the Wald interval `q̂_i ± t √C_ii`, and where it is not (a
//! bound near, a cost that flattens or steepens) the profile says so.
//!
//! Each side is walked outwards from the optimum: first to half and then
//! to all of the Wald half-width `t √C_ii` (where the quadratic limit
//! crosses), then doubling, each point re-fitted by Levenberg–Marquardt
//! from the previous point's solution, until `ΔP` passes `Δ*` or the
//! parameter's bound is reached. A crossing is then refined by regula
//! falsi on `√ΔP − √Δ*` (linear in the distance where the cost is
//! quadratic) to a hundredth of its distance. A side whose profile stays
//! below the threshold up to the bound is limited by the bound, not by the
//! data. The `2p` sides run in parallel.

use super::objective::Objective;
use super::solve;
use super::space::Free;
use super::stats::Covariance;
use rayon::prelude::*;

/// What limits a 95 % interval on one side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Limit {
    /// The data: the profile crosses its threshold at this value (the
    /// parameter's unit).
    Data(f64),
    /// Only the parameter's bound, this value: the profile stays below its
    /// threshold up to it (or the value ended on it).
    Bound(f64),
}

impl Limit {
    /// The value, in the parameter's unit.
    pub fn value(&self) -> f64 {
        match *self {
            Limit::Data(v) | Limit::Bound(v) => v,
        }
    }

    /// The data limit this side.
    pub fn by_data(&self) -> bool {
        matches!(self, Limit::Data(_))
    }
}

/// One parameter's profile.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// The interval's lower end and what sets it.
    pub lower: Limit,
    /// The interval's upper end and what sets it.
    pub upper: Limit,
    /// `(value, ΔP)` at every point evaluated, by increasing value, the
    /// optimum `(value, 0)` included; value in the parameter's unit.
    pub points: Vec<(f64, f64)>,
    /// The threshold `Δ*` (see the module doc).
    pub threshold: f64,
    /// The Wald half-width `t √C_ii` on the fit scale, for comparison.
    pub wald_half_q: f64,
    /// Re-fits run.
    pub fits: usize,
    /// Re-fits that did not converge within the iteration limit (their
    /// cost is an upper bound of the profile there).
    pub not_converged: usize,
    /// The lowest cost a re-fit found, where it is below the optimum's
    /// (the fit did not reach the global optimum).
    pub lower_cost: Option<f64>,
}

impl Profile {
    /// `[lower, upper]`, in the parameter's unit.
    pub fn interval(&self) -> [f64; 2] {
        [self.lower.value(), self.upper.value()]
    }
}

/// A crossing is refined until its bracket is narrower than this fraction
/// of its distance from the optimum, or `√ΔP` is within it of `√Δ*`.
const REFINE_TOL: f64 = 0.01;

/// A re-fit whose cost falls by less than this fraction of the threshold
/// over ten iterations has stalled (converged for the profile's purpose:
/// the crossing moves by a few 1e-5 of its distance).
const STALL_OF_THRESHOLD: f64 = 1e-4;

/// At most this many regula-falsi steps per crossing.
const MAX_REFINE: usize = 5;

/// At most this many outward points per side before the bound is tried.
const MAX_STEPS: usize = 24;

/// A value within this fraction of its box from a bound is on it.
pub const AT_BOUND: f64 = 1e-4;

/// One evaluated point of a side: distance from the optimum (fit scale),
/// `ΔP`, and the re-fitted other parameters.
struct Point {
    d: f64,
    ds: f64,
    others: Vec<f64>,
}

struct Side {
    limit_q: f64,
    by_data: bool,
    points: Vec<(f64, f64)>,
    fits: usize,
    not_converged: usize,
    lowest: f64,
}

/// The profile cost rise at fit-scale value `q_i` of parameter `i`,
/// re-fitting the others from `warm`; `(ΔP, others, converged)`.
fn refit(
    obj: &Objective,
    i: usize,
    q_i: f64,
    warm: &[f64],
    s0: f64,
    thr: f64,
    max_iter: usize,
) -> (f64, Vec<f64>, bool) {
    let sub = obj.fixing(i, q_i);
    if sub.free.is_empty() {
        let c = sub
            .eval(&[], false)
            .map_or(f64::INFINITY, |e| e.r.norm_squared());
        return (c - s0, Vec::new(), true);
    }
    let t: Vec<f64> = sub
        .free
        .iter()
        .zip(warm)
        .map(|(f, &q)| f.unit_of(q))
        .collect();
    let stall = (solve::STALL.0, STALL_OF_THRESHOLD * thr);
    let run = solve::run_with_stall(&sub, &t, max_iter, None, &|_, _| {}, stall);
    (run.cost - s0, run.q, run.converged)
}

fn others(q: &[f64], i: usize) -> Vec<f64> {
    q.iter()
        .enumerate()
        .filter(|(k, _)| *k != i)
        .map(|(_, &v)| v)
        .collect()
}

/// `√ΔP − √Δ*`, with a negative `ΔP` (a lower cost) as zero.
fn gap(ds: f64, thr: f64) -> f64 {
    ds.max(0.0).sqrt() - thr.sqrt()
}

/// Walks one side (`dir` = ±1) of parameter `i`'s profile.
#[allow(clippy::too_many_arguments)]
fn side(
    obj: &Objective,
    q_hat: &[f64],
    s0: f64,
    i: usize,
    dir: f64,
    h: f64,
    thr: f64,
    max_iter: usize,
) -> Side {
    let f: &Free = &obj.free[i];
    let edge = if dir > 0.0 { f.q_hi } else { f.q_lo };
    let room = (edge - q_hat[i]).abs();
    let mut out = Side {
        limit_q: edge,
        by_data: false,
        points: Vec::new(),
        fits: 0,
        not_converged: 0,
        lowest: 0.0,
    };
    if room <= AT_BOUND * (f.q_hi - f.q_lo) {
        return out;
    }
    let h = if h.is_finite() && h > 0.0 {
        h.clamp(1e-6 * (f.q_hi - f.q_lo), room)
    } else {
        room
    };
    let eval = |d: f64, warm: &[f64], out: &mut Side| -> Point {
        let (ds, o, conv) = refit(obj, i, q_hat[i] + dir * d, warm, s0, thr, max_iter);
        out.fits += 1;
        if !conv {
            out.not_converged += 1;
        }
        out.lowest = out.lowest.min(ds);
        out.points.push((q_hat[i] + dir * d, ds));
        Point { d, ds, others: o }
    };
    let mut inner = Point {
        d: 0.0,
        ds: 0.0,
        others: others(q_hat, i),
    };
    let mut d = (0.5 * h).min(room);
    let mut outer = None;
    for _ in 0..MAX_STEPS {
        let p = eval(d, &inner.others, &mut out);
        if p.ds >= thr || p.ds.is_nan() {
            outer = Some(p);
            break;
        }
        inner = p;
        if d >= room {
            return out;
        }
        d = if d < h {
            h.min(room)
        } else {
            (2.0 * d).min(room)
        };
    }
    let Some(mut outer) = outer else {
        // Still below the threshold after every step: try the bound.
        let p = eval(room, &inner.others, &mut out);
        if p.ds < thr {
            return out;
        }
        return finish(out, q_hat[i], dir, &inner, &p, thr);
    };
    for _ in 0..MAX_REFINE {
        let (ga, gb) = (gap(inner.ds, thr), gap(outer.ds, thr));
        if outer.d - inner.d <= REFINE_TOL * outer.d || gb.abs() <= REFINE_TOL * thr.sqrt() {
            break;
        }
        let w = outer.d - inner.d;
        let t = if gb.is_finite() && gb > ga {
            (-ga / (gb - ga)).clamp(0.05, 0.95)
        } else {
            0.5
        };
        let p = eval(inner.d + t * w, &inner.others, &mut out);
        if p.ds < thr {
            inner = p;
        } else {
            outer = p;
        }
    }
    finish(out, q_hat[i], dir, &inner, &outer, thr)
}

/// The crossing between `inner` (below) and `outer` (at or above the
/// threshold), linear in `√ΔP`.
fn finish(mut out: Side, q0: f64, dir: f64, inner: &Point, outer: &Point, thr: f64) -> Side {
    let (ga, gb) = (gap(inner.ds, thr), gap(outer.ds, thr));
    let t = if gb.is_finite() && gb > ga {
        (-ga / (gb - ga)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    out.limit_q = q0 + dir * (inner.d + t * (outer.d - inner.d));
    out.by_data = true;
    out
}

/// The profiles of every free parameter of `obj` around its optimum `q_hat`
/// (cost `s0` there), with thresholds from `cov`; each re-fit may take
/// `max_iter` iterations.
pub fn profiles(
    obj: &Objective,
    q_hat: &[f64],
    s0: f64,
    cov: &Covariance,
    max_iter: usize,
) -> Vec<Profile> {
    let p = obj.free.len();
    let thr: Vec<f64> = (0..p).map(|i| threshold(cov, i)).collect();
    let sides: Vec<Side> = (0..2 * p)
        .into_par_iter()
        .map(|k| {
            let i = k / 2;
            let dir = if k % 2 == 0 { -1.0 } else { 1.0 };
            side(
                obj,
                q_hat,
                s0,
                i,
                dir,
                cov.t95 * cov.se[i],
                thr[i],
                max_iter,
            )
        })
        .collect();
    (0..p)
        .map(|i| {
            let f = &obj.free[i];
            let (lo, hi) = (&sides[2 * i], &sides[2 * i + 1]);
            // A bound is given as the user wrote it, not through exp(ln).
            let limit = |s: &Side, bound: f64| {
                if s.by_data {
                    Limit::Data(f.from_q(s.limit_q))
                } else {
                    Limit::Bound(bound)
                }
            };
            let tiny = 1e-12 * (f.q_hi - f.q_lo);
            let at = |q: f64| {
                if (q - f.q_lo).abs() <= tiny {
                    f.bounds[0]
                } else if (q - f.q_hi).abs() <= tiny {
                    f.bounds[1]
                } else {
                    f.from_q(q)
                }
            };
            let mut points: Vec<(f64, f64)> = lo
                .points
                .iter()
                .chain(&hi.points)
                .map(|&(q, ds)| (at(q), ds))
                .collect();
            points.push((f.from_q(q_hat[i]), 0.0));
            points.sort_by(|a, b| a.0.total_cmp(&b.0));
            let lowest = lo.lowest.min(hi.lowest);
            Profile {
                lower: limit(lo, f.bounds[0]),
                upper: limit(hi, f.bounds[1]),
                points,
                threshold: thr[i],
                wald_half_q: cov.t95 * cov.se[i],
                fits: lo.fits + hi.fits,
                not_converged: lo.not_converged + hi.not_converged,
                lower_cost: (lowest < -(1e-9 * s0.abs() + 1e-12)).then_some(s0 + lowest),
            }
        })
        .collect()
}

/// The 95 % threshold `Δ*_i` of parameter `i`'s profile (module doc).
pub fn threshold(cov: &Covariance, i: usize) -> f64 {
    cov.t95 * cov.t95 * cov.profile_scale(i)
}
