//! The identifiability rule: one verdict per free parameter from its 95 %
//! interval (the profile's, or the Wald interval's where profiles were not
//! computed), with its reason.
//!
//! * **identified**: the interval is bounded on both sides by the data (not
//!   by a parameter bound) and is narrow: upper / lower ≤ `max_ratio` (2 by
//!   default) for a stiffness or the mass, full width ≤ the larger of
//!   `max_loss_width` (two points, 0.02) and the value itself for a loss
//!   factor;
//! * **poorly determined**: bounded on both sides by the data, more widely;
//! * **not identified**: only a parameter bound, or nothing, limits it on a
//!   side (a value pushed to a bound is never identified).
//!
//! Correlations beyond ±0.99 and values on a bound are flagged besides.

use super::profile::{Limit, Profile, AT_BOUND};
use super::space::{self, Scale};
use super::stats::Covariance;
use super::{Bound, ParamFit};
use crate::error::{self, Result};
use crate::fit::objective::Objective;
use crate::problem::Model;

/// The rule's resolutions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rule {
    /// Largest upper / lower ratio of an identified stiffness or mass.
    pub max_ratio: f64,
    /// Largest full width of an identified loss factor's interval, where
    /// the value itself is smaller (0.02: two percentage points).
    pub max_loss_width: f64,
}

impl Default for Rule {
    fn default() -> Self {
        Self {
            max_ratio: 2.0,
            max_loss_width: 0.02,
        }
    }
}

impl Rule {
    /// Checks the resolutions (`fit.identified_ratio` above 1,
    /// `fit.identified_loss_width` above 0).
    pub fn validate(&self) -> Result<()> {
        if !(self.max_ratio > 1.0 && self.max_ratio.is_finite()) {
            return Err(error::invalid(
                "fit.identified_ratio",
                error::num(self.max_ratio),
                "must be a finite number above 1 (an upper / lower ratio)",
            ));
        }
        error::positive("fit.identified_loss_width", self.max_loss_width)
    }

    /// The rule in words, for reports.
    pub fn words(&self, source: &str) -> String {
        format!(
            "a parameter is identified when its 95 % {source} interval is bounded on both sides by the data \
             (not by a parameter bound) and is narrow: upper/lower <= {} for stiffnesses and the mass, \
             full width <= {} points or the value itself where that is larger for loss factors; \
             poorly determined when the data bound it on both sides more widely; not identified when only \
             a parameter bound, or nothing, limits it on a side. Correlations beyond +-0.99 are flagged besides",
            error::num(self.max_ratio),
            error::num(100.0 * self.max_loss_width)
        )
    }
}

/// The verdict of the rule on one parameter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// Bounded by the data on both sides, within the resolution.
    Identified,
    /// Bounded by the data on both sides, more widely.
    PoorlyDetermined,
    /// A side limited only by a parameter bound.
    NotIdentified,
}

impl Verdict {
    /// In words, as reports print it.
    pub fn words(&self) -> &'static str {
        match self {
            Verdict::Identified => "identified",
            Verdict::PoorlyDetermined => "poorly determined",
            Verdict::NotIdentified => "not identified",
        }
    }
}

/// Three significant digits.
fn g(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return error::num(x);
    }
    let d = (2 - x.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{x:.d$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// The verdict and its reason for a parameter of `scale` at `value` whose
/// interval ends at `lower` and `upper`.
pub fn judge(
    rule: &Rule,
    scale: Scale,
    value: f64,
    lower: Limit,
    upper: Limit,
) -> (Verdict, String) {
    let (lo, hi) = (lower.value(), upper.value());
    match (lower.by_data(), upper.by_data()) {
        (false, false) => {
            return (
                Verdict::NotIdentified,
                format!(
                    "not bounded by the data: the interval reaches both bounds [{}, {}]",
                    error::num(lo),
                    error::num(hi)
                ),
            )
        }
        (false, true) => {
            return (
                Verdict::NotIdentified,
                format!(
                    "bounded above only: nothing but its lower bound {} limits it below",
                    error::num(lo)
                ),
            )
        }
        (true, false) => {
            return (
                Verdict::NotIdentified,
                format!(
                    "bounded below only: nothing but its upper bound {} limits it above",
                    error::num(hi)
                ),
            )
        }
        (true, true) => {}
    }
    match scale {
        Scale::Log => {
            let ratio = hi / lo;
            if ratio <= rule.max_ratio {
                (
                    Verdict::Identified,
                    format!(
                        "upper/lower = {} <= {}",
                        g(ratio),
                        error::num(rule.max_ratio)
                    ),
                )
            } else {
                (
                    Verdict::PoorlyDetermined,
                    format!(
                        "bounded by the data, but upper/lower = {} > {}",
                        g(ratio),
                        error::num(rule.max_ratio)
                    ),
                )
            }
        }
        Scale::Linear => {
            let width = hi - lo;
            let allowed = rule.max_loss_width.max(value.abs());
            let words = format!(
                "full width {} points, allowed {} points (the larger of {} and the value)",
                g(100.0 * width),
                g(100.0 * allowed),
                g(100.0 * rule.max_loss_width)
            );
            if width <= allowed {
                (Verdict::Identified, words)
            } else {
                (
                    Verdict::PoorlyDetermined,
                    format!("bounded by the data, but {words}"),
                )
            }
        }
    }
}

/// Every free parameter's value, errors, Wald and profile intervals,
/// verdict and flags at the optimum `q` of `obj`.
pub fn param_fits(
    obj: &Objective,
    start: &Model,
    fitted: &Model,
    q: &[f64],
    cov: &Covariance,
    profiles: Option<&[Profile]>,
    rule: &Rule,
) -> Vec<ParamFit> {
    let n = obj.free.len();
    (0..n)
        .map(|i| {
            let f = &obj.free[i];
            let key = f.info.key;
            let value = space::get(fitted, key);
            let se_q = cov.se[i];
            let (se, rel_se, lo, hi) = match f.info.scale() {
                Scale::Log => (
                    value * se_q,
                    se_q,
                    value * (-cov.t95 * se_q).exp(),
                    value * (cov.t95 * se_q).exp(),
                ),
                Scale::Linear => (
                    se_q,
                    if value != 0.0 {
                        se_q / value.abs()
                    } else {
                        f64::INFINITY
                    },
                    value - cov.t95 * se_q,
                    value + cov.t95 * se_q,
                ),
            };
            let (lo_c, hi_c) = (lo.max(f.bounds[0]), hi.min(f.bounds[1]));
            let t = f.unit_of(q[i]);
            let at_bound = if t <= AT_BOUND {
                Some(Bound::Lower)
            } else if t >= 1.0 - AT_BOUND {
                Some(Bound::Upper)
            } else {
                None
            };
            let mut flags = Vec::new();
            if let Some(b) = at_bound {
                let (which, v) = match b {
                    Bound::Lower => ("lower", f.bounds[0]),
                    Bound::Upper => ("upper", f.bounds[1]),
                };
                flags.push(format!(
                    "at its {which} bound {}: the data push it there",
                    error::num(v)
                ));
            }
            let worst = (0..n)
                .filter(|&k| k != i)
                .map(|k| (k, cov.corr[(i, k)]))
                .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()));
            if let Some((k, r)) = worst {
                if r.abs() > 0.99 {
                    flags.push(format!(
                        "not separated from {}: correlation {r:+.5}",
                        obj.free[k].info.key
                    ));
                }
            }
            let profile = profiles.map(|p| p[i].clone());
            // The interval the rule reads: the profile's, or the Wald
            // interval, a side clipped to a bound (or a value on it) being
            // limited by that bound.
            let (lower, upper) = match &profile {
                Some(p) => (p.lower, p.upper),
                None => {
                    let side = |clipped: bool, on: bool, v: f64| {
                        if clipped || on || !v.is_finite() {
                            Limit::Bound(v)
                        } else {
                            Limit::Data(v)
                        }
                    };
                    (
                        side(
                            lo_c != lo,
                            at_bound == Some(Bound::Lower),
                            if at_bound == Some(Bound::Lower) {
                                f.bounds[0]
                            } else {
                                lo_c
                            },
                        ),
                        side(
                            hi_c != hi,
                            at_bound == Some(Bound::Upper),
                            if at_bound == Some(Bound::Upper) {
                                f.bounds[1]
                            } else {
                                hi_c
                            },
                        ),
                    )
                }
            };
            let (verdict, reason) = judge(rule, f.info.scale(), value, lower, upper);
            ParamFit {
                info: f.info,
                bounds: f.bounds,
                start: space::get(start, key),
                value,
                se_q,
                se,
                rel_se,
                ci95: [lo_c, hi_c],
                ci_clipped: lo_c != lo || hi_c != hi,
                at_bound,
                profile,
                verdict,
                reason,
                flags,
            }
        })
        .collect()
}
