//! The response angles as a layout (docs/model.md §11.4): which projection
//! labels the shapes, how many orders it resolves and why no more, what
//! the report says of it; and the modes whose labelled order falls with
//! frequency, which are orders folded past what the angles resolve.

use super::circ::{self, Basis, Projector};
use super::{Mode, TABLE_SHARE_MIN};
use crate::error::{invalid, Result, Spell};

/// The projection chosen for a layout, and the sentence the report gives
/// it.
#[derive(Debug, Clone)]
pub struct Layout {
    /// The projector (its basis and highest order).
    pub projector: Projector,
    /// What the angles resolve and how a higher order shows.
    pub note: String,
}

/// The angles sorted into `[0, 360)`, the largest gap between neighbours
/// round the circle, and whether the steps between them are all equal
/// (the closing gap aside).
fn spread(angles_deg: &[f64]) -> (f64, bool) {
    let mut a: Vec<f64> = angles_deg.iter().map(|x| x.rem_euclid(360.0)).collect();
    a.sort_by(f64::total_cmp);
    let steps: Vec<f64> = a.windows(2).map(|w| w[1] - w[0]).collect();
    let closing = 360.0 - (a[a.len() - 1] - a[0]);
    let gap = steps.iter().copied().fold(closing, f64::max);
    // Equal steps over the arc that leaves out the largest gap.
    let mut all: Vec<f64> = steps.clone();
    all.push(closing);
    let k = all.iter().position(|&g| g == gap).unwrap_or(all.len() - 1);
    let inner: Vec<f64> = (1..all.len()).map(|i| all[(k + i) % all.len()]).collect();
    let equal = inner.iter().all(|s| (s - inner[0]).abs() < 1e-6);
    (gap, equal)
}

impl Layout {
    /// The projection for `angles_deg`: onto `cos nφ, sin nφ` where the
    /// angles tell those apart, else (with `drive_deg`) onto `cos n(φ −
    /// φ_d)`; refused, naming the coverage and the largest order that
    /// works, when neither does.
    pub fn new(
        angles_deg: &[f64],
        max_circ_order: Option<usize>,
        drive_deg: Option<f64>,
        spell: Spell,
    ) -> Result<Layout> {
        let j = angles_deg.len();
        let rad: Vec<f64> = angles_deg.iter().map(|a| a.to_radians()).collect();
        let full_cap = circ::resolvable(j).min(circ::MAX_CIRC_ORDER);
        let even_cap = (j - 1).min(circ::MAX_CIRC_ORDER);
        let (gap, equal) = spread(angles_deg);
        let coverage = 360.0 - gap;
        let full_n = max_circ_order.unwrap_or(full_cap);
        let full = (full_n <= full_cap)
            .then(|| Projector::new(&rad, full_n, Basis::Full))
            .flatten();
        let even = drive_deg.map(|d| Basis::Even {
            drive_rad: d.to_radians(),
        });
        let projector = match (full, even) {
            (Some(p), _) => p,
            (None, Some(basis)) => {
                let largest = Projector::largest(&rad, even_cap, basis);
                if largest == 0 {
                    return Err(invalid(
                        &spell("angles_deg"),
                        format!("{j} angles"),
                        &format!(
                            "the angles span {:.2}° of the circle: too little to tell any order above 0 apart, even about the drive",
                            coverage
                        ),
                    ));
                }
                let n = max_circ_order.unwrap_or(largest);
                match (n <= even_cap)
                    .then(|| Projector::new(&rad, n, basis))
                    .flatten()
                {
                    Some(p) if n >= 1 => p,
                    _ => {
                        return Err(invalid(
                            &spell("max_circ_order"),
                            n,
                            &format!(
                                "{j} angles over {coverage:.1}° of the circle, projected even about the drive at {}°, tell orders 0 to {largest} apart, no more: lower {} to {largest} or less",
                                drive_deg.unwrap_or(0.0),
                                spell("max_circ_order")
                            ),
                        ))
                    }
                }
            }
            (None, None) => {
                let largest = Projector::largest(&rad, full_cap, Basis::Full);
                if let Some(n) = max_circ_order.filter(|&n| n > largest) {
                    return Err(invalid(
                        &spell("max_circ_order"),
                        n,
                        &format!(
                            "{j} angles (over {coverage:.1}° of the circle) resolve orders 0 to {largest} with cos nφ and sin nφ: lower {} to {largest} or less, or give {} to project onto cos n(φ − φ_d), which resolves orders up to {}",
                            spell("max_circ_order"),
                            spell("drive_deg"),
                            drive_up_to(&rad)
                        ),
                    ));
                }
                let cause = if gap > 1.5 * 360.0 / j as f64 {
                    format!(
                        "the angles cover {coverage:.1}° of the circle (the largest gap between them is {gap:.1}°), too little to tell cos nφ from sin nφ"
                    )
                } else {
                    "the angles lie too close together".to_string()
                };
                let lower = if largest >= 1 {
                    format!("lower {} to {largest} or less", spell("max_circ_order"))
                } else {
                    "no order above 0 can be told apart without it".into()
                };
                let even = drive_up_to(&rad);
                let drive = if even >= 1 {
                    format!(
                        "give {} (a point-driven standing wave is even about the drive, and the projection onto cos n(φ − φ_d) then resolves orders up to {even}), or ",
                        spell("drive_deg")
                    )
                } else {
                    String::new()
                };
                return Err(invalid(
                    &spell("angles_deg"),
                    format!("{j} angles"),
                    &format!("cannot tell orders 0 to {full_n} apart: {cause}; {drive}{lower}"),
                ));
            }
        };
        let n = projector.n_max();
        let asked = if max_circ_order.is_some() {
            " as asked"
        } else {
            ""
        };
        let note = match projector.basis() {
            Basis::Full if equal && gap < 1.5 * 360.0 / j as f64 => format!(
                "{j} angles, equally spaced round the circle, resolve circumferential orders 0 to {n}{asked}: a mode of order n above them shows as |n − {j}k| (k the nearest whole number to n/{j}) with the same share{}",
                if j % 2 == 0 {
                    format!(", and one of order {} (or an odd multiple) with no share at all", j / 2)
                } else {
                    String::new()
                }
            ),
            Basis::Full => format!(
                "{j} angles ({}, over {coverage:.1}° of the circle) resolve circumferential orders 0 to {n}{asked}: a mode of a higher order shows as a lower one, in a way that depends on the angles",
                if equal { "equally spaced" } else { "not equally spaced" }
            ),
            Basis::Even { drive_rad } => format!(
                "{j} angles over {coverage:.1}° of the circle, projected onto cos n(φ − {}°) (the standing wave even about the drive), resolve circumferential orders 0 to {n}{asked}: a doublet's member in quadrature to the drive is not seen, and a higher order shows as a lower one",
                crate::error::num(drive_rad.to_degrees() + 0.0)
            ),
        };
        Ok(Layout { projector, note })
    }
}

/// The largest order the even projection resolves at these angles, for
/// a refusal's advice (with the drive at the first angle).
fn drive_up_to(rad: &[f64]) -> usize {
    let cap = (rad.len() - 1).min(circ::MAX_CIRC_ORDER);
    Projector::largest(rad, cap, Basis::Even { drive_rad: rad[0] })
}

/// Marks as folded the modes whose labelled order falls with frequency.
///
/// A tire's modes of one family rise in frequency with their
/// circumferential order from n = 1 up; an order above those the angles
/// resolve folds back onto a lower one. Taking the modes by frequency, a
/// mode labelled (with share at least [`TABLE_SHARE_MIN`], order 1 or
/// more; or 0, a breathing mode or a fold of order J) below the highest
/// order already seen, or at that order but beyond a doublet's `window` of
/// its modes, is such a fold when a higher
/// order explains its shape as well ([`Projector::could_be`]): its
/// `folded` lists those orders. Returns the notes for the report.
pub fn mark_folds(modes: &mut [Mode], projector: &Projector, window: f64) -> Vec<String> {
    let mut notes = Vec::new();
    // The highest order seen, and the lowest frequency of its modes.
    let mut top: Option<(usize, f64)> = None;
    for r in 0..modes.len() {
        let Some(label) = modes[r].circ.clone() else {
            continue;
        };
        if label.share < TABLE_SHARE_MIN {
            continue;
        }
        let f = modes[r].freq_hz;
        // An order-0 label above the orders seen is either a breathing
        // mode or a fold of order J, 2J, …: it is taken as a fold when such
        // an order explains it as well (--no-fold-check keeps it).
        let falls = match top {
            Some((n, _)) if label.order < n => true,
            Some((n, f_n)) if label.order == n => f > f_n * (1.0 + window),
            _ => false,
        };
        if falls {
            let could = projector.could_be(&modes[r].shape, &label);
            if !could.is_empty() {
                let (n, f_n) = top.unwrap_or((0, 0.0));
                notes.push(format!(
                    "mode {} ({:.2} Hz) is labelled n = {} (share {:.2}) above a mode of order {n} at {f_n:.2} Hz: an order past what the angles resolve, folded onto n = {}; it could be {}{}. It is kept out of the modal table",
                    r + 1,
                    f,
                    label.order,
                    label.share,
                    label.order,
                    list(&could),
                    if label.order == 0 {
                        " (or a breathing mode, order 0 indeed: the fold check's option keeps it)"
                    } else {
                        ""
                    }
                ));
                modes[r].folded = Some(could);
                continue;
            }
        }
        match top {
            _ if label.order == 0 => {}
            Some((n, _)) if label.order <= n => {}
            _ => top = Some((label.order, f)),
        }
    }
    notes
}

/// `a`, `a or b`, `a, b or c`.
fn list(v: &[usize]) -> String {
    match v {
        [] => String::new(),
        [a] => a.to_string(),
        [init @ .., last] => format!(
            "{} or {last}",
            init.iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}
