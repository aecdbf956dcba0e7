//! Ticks and axes: [`Axis`], a plotters coordinate that labels exactly
//! the ticks it chose (round values, one precision per axis, decades on
//! logarithmic axes), and the ranges of data that axes are built on.

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use std::ops::Range;

/// The number of decimals that writes every multiple of `step` exactly
/// (at most 12): 200 → 0, 0.5 → 1, 0.02 → 2.
fn decimals(step: f64) -> usize {
    let step = step.abs();
    if !step.is_finite() || step == 0.0 {
        return 0;
    }
    (0..=12)
        .find(|&d| {
            let s = step * 10f64.powi(d as i32);
            (s - s.round()).abs() <= 1e-6 * s.max(1.0)
        })
        .unwrap_or(12)
}

/// A number with `d` decimals, a true minus sign, and no negative zero.
fn fixed(v: f64, d: usize) -> String {
    let s = format!("{v:.d$}");
    let digits = s.trim_start_matches('-');
    if digits.chars().all(|c| c == '0' || c == '.') {
        return digits.to_string();
    }
    s.replacen('-', "\u{2212}", 1)
}

/// The label of tick `v` on an axis whose ticks are `step` apart: one
/// precision for the whole axis, no spurious `.0` (1000 with step 200 is
/// `1000`, 0.5 with step 0.5 is `0.5`, 0.1 with step 0.02 is `0.10`).
pub fn tick_label(v: f64, step: f64) -> String {
    fixed(v, decimals(step))
}

const SUPERSCRIPT: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];

/// `10^k` written with superscripts: `10⁻⁵`.
fn power_of_ten(k: i32) -> String {
    let mut s = String::from("10");
    if k < 0 {
        s.push('⁻');
    }
    for c in k.unsigned_abs().to_string().chars() {
        s.push(SUPERSCRIPT[c.to_digit(10).unwrap_or(0) as usize]);
    }
    s
}

/// The largest "nice" step (1, 2 or 5 × 10^k) at most `max_ticks` of which
/// span `span`.
pub(super) fn nice_step(span: f64, max_ticks: usize) -> f64 {
    let intervals = max_ticks.max(2) as f64 - 1.0;
    let raw = span / intervals;
    if !(raw.is_finite() && raw > 0.0) {
        return 1.0;
    }
    let mag = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * mag)
        // 1 % slack: a range padded by half a cell keeps its round step.
        .find(|s| *s >= raw * 0.99)
        .unwrap_or(10.0 * mag)
}

/// The multiples of `step` inside `[lo, hi]` (the ends included within
/// rounding, and then clamped into the range).
fn multiples(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    if !(step > 0.0 && step.is_finite()) {
        return vec![];
    }
    let k0 = (lo / step - 1e-9).ceil();
    let k1 = (hi / step + 1e-9).floor();
    if !(k0.is_finite() && k1.is_finite()) || k1 - k0 > 10_000.0 {
        return vec![];
    }
    let mut k = k0;
    let mut out = Vec::new();
    while k <= k1 {
        out.push((k * step).clamp(lo, hi));
        k += 1.0;
    }
    out
}

/// A finite range with `lo < hi`: infinite or NaN ends replaced, an empty
/// range widened around its value.
pub(super) fn sane_range(lo: f64, hi: f64) -> (f64, f64) {
    let (a, b) = (lo.min(hi), lo.max(hi));
    match (a.is_finite(), b.is_finite()) {
        (false, false) => (0.0, 1.0),
        (true, false) => (a, a + 1.0),
        (false, true) => (b - 1.0, b),
        (true, true) if b - a <= 1e-12 * a.abs().max(b.abs()) || b == a => {
            let h = if a == 0.0 { 1.0 } else { 0.05 * a.abs() };
            (a - h, b + h)
        }
        _ => (a, b),
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum TickFormat {
    /// Every tick with this many decimals.
    Fixed(usize),
    /// Each tick with the decimals it needs (decades: 0.01, 1, 1000).
    Plain,
    /// Decades as `10ⁿ`.
    Power,
}

/// One axis of a chart: its range, its mapping (linear or logarithmic), the
/// ticks it labels, the minor ticks of its light grid lines, and the format
/// of its labels. It is a plotters coordinate, so a chart drawn with it
/// shows exactly these ticks.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    lo: f64,
    hi: f64,
    log: bool,
    ticks: Vec<f64>,
    minor: Vec<f64>,
    format: TickFormat,
}

impl Axis {
    /// A linear axis over `[lo, hi]` with at most `max_ticks` ticks at
    /// multiples of 1, 2 or 5 × 10^k.
    pub fn linear(lo: f64, hi: f64, max_ticks: usize) -> Self {
        let (lo, hi) = sane_range(lo, hi);
        Self::with_step(lo, hi, nice_step(hi - lo, max_ticks))
    }

    /// A linear axis over `[lo, hi]` with ticks at the multiples of `step`
    /// (a step that would give no tick or thousands falls back to
    /// [`Axis::linear`]).
    pub fn with_step(lo: f64, hi: f64, step: f64) -> Self {
        let (lo, hi) = sane_range(lo, hi);
        let n = (hi - lo) / step;
        let step = if step > 0.0 && step.is_finite() && (1.0..=200.0).contains(&n) {
            step
        } else {
            nice_step(hi - lo, 10)
        };
        let mant = (step / 10f64.powf(step.log10().floor())).round();
        let minor_div = if mant == 2.0 { 4.0 } else { 5.0 };
        Axis {
            lo,
            hi,
            log: false,
            ticks: multiples(lo, hi, step),
            minor: multiples(lo, hi, step / minor_div),
            format: TickFormat::Fixed(decimals(step)),
        }
    }

    /// A linear axis with the given ticks (those inside the range) and
    /// minor ticks every `minor_step`.
    pub fn with_ticks(lo: f64, hi: f64, ticks: &[f64], minor_step: f64) -> Self {
        let (lo, hi) = sane_range(lo, hi);
        let d = ticks.iter().map(|t| decimals(*t)).max().unwrap_or(0);
        Axis {
            lo,
            hi,
            log: false,
            ticks: ticks
                .iter()
                .copied()
                .filter(|t| (lo..=hi).contains(t))
                .collect(),
            minor: multiples(lo, hi, minor_step),
            format: TickFormat::Fixed(d),
        }
    }

    /// A logarithmic axis over `[lo, hi]` (both made positive): ticks at
    /// the decades, minor ticks at 2..9 times them; with fewer than two
    /// decades inside, ticks at 1, 2 and 5 times them, or else round linear
    /// values, so that any range has labelled ticks. Decades beyond
    /// 10⁻³..10⁴ are written `10ⁿ`.
    pub fn log(lo: f64, hi: f64) -> Self {
        let (mut lo, mut hi) = (lo.min(hi), lo.max(hi));
        if !(hi > 0.0 && hi.is_finite()) {
            hi = if lo > 0.0 && lo.is_finite() {
                lo * 10.0
            } else {
                1.0
            };
        }
        if !(lo > 0.0 && lo.is_finite()) {
            lo = hi / 1e3;
        }
        if hi <= lo * (1.0 + 1e-12) {
            (lo, hi) = (lo / 1.5, hi * 1.5);
        }
        let (l0, l1) = (lo.log10(), hi.log10());
        let (k0, k1) = ((l0 - 1e-9).ceil() as i32, (l1 + 1e-9).floor() as i32);
        let decade = |k: i32| 10f64.powi(k).clamp(lo, hi);
        let inside = |v: &f64| *v >= lo * (1.0 - 1e-12) && *v <= hi * (1.0 + 1e-12);
        let mut minor = Vec::new();
        for k in (k0 - 1)..=k1 {
            for j in 2..=9 {
                let v = j as f64 * 10f64.powi(k);
                if inside(&v) {
                    minor.push(v.clamp(lo, hi));
                }
            }
        }
        let mut axis = Axis {
            lo,
            hi,
            log: true,
            ticks: vec![],
            minor,
            format: TickFormat::Plain,
        };
        if k1 - k0 >= 1 {
            axis.ticks = (k0..=k1).map(decade).collect();
            if k0 < -3 || k1 > 4 {
                axis.format = TickFormat::Power;
            }
            return axis;
        }
        let ones: Vec<f64> = ((k0 - 1)..=k1)
            .flat_map(|k| [1.0, 2.0, 5.0].map(|m| m * 10f64.powi(k)))
            .filter(inside)
            .map(|v| v.clamp(lo, hi))
            .collect();
        if ones.len() >= 2 {
            axis.ticks = ones;
            return axis;
        }
        let lin = Axis::linear(lo, hi, 5);
        axis.ticks = lin.ticks;
        axis.format = lin.format;
        axis
    }

    /// The labelled ticks.
    pub fn ticks(&self) -> &[f64] {
        &self.ticks
    }

    /// The range `(lo, hi)`.
    pub fn bounds(&self) -> (f64, f64) {
        (self.lo, self.hi)
    }

    /// The label of a tick.
    pub fn label(&self, v: f64) -> String {
        match self.format {
            TickFormat::Fixed(d) => fixed(v, d),
            TickFormat::Plain => fixed(v, decimals(v)),
            TickFormat::Power => power_of_ten(v.log10().round() as i32),
        }
    }

    /// Where `v` lies along the axis, 0 at `lo` and 1 at `hi`; not finite
    /// for NaN, infinities, and values ≤ 0 on a logarithmic axis.
    pub fn frac(&self, v: f64) -> f64 {
        if self.log {
            (v.ln() - self.lo.ln()) / (self.hi.ln() - self.lo.ln())
        } else {
            (v - self.lo) / (self.hi - self.lo)
        }
    }
}

impl Ranged for Axis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let t = self.frac(*v);
        let t = if t.is_nan() { 0.0 } else { t.clamp(-4.0, 5.0) };
        limit.0 + ((limit.1 - limit.0) as f64 * t).round() as i32
    }

    fn key_points<H: KeyPointHint>(&self, hint: H) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.minor.clone()
        } else {
            self.ticks.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.lo..self.hi
    }
}

/// The range of the finite values; `None` when there is none.
pub(super) fn finite_range(vals: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    (lo <= hi).then_some((lo, hi))
}

/// The range of the positive finite values; `None` when there is none.
pub(super) fn positive_range(vals: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    finite_range(vals.filter(|v| *v > 0.0))
}

/// A range, made sane; `(0, 1)` where there is none.
pub(super) fn sane_range_or_unit(r: Option<(f64, f64)>) -> (f64, f64) {
    match r {
        Some((a, b)) => sane_range(a, b),
        None => (0.0, 1.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_have_one_precision_and_no_spurious_zero() {
        assert_eq!(tick_label(1000.0, 200.0), "1000");
        assert_eq!(tick_label(0.5, 0.5), "0.5");
        assert_eq!(tick_label(0.1, 0.02), "0.10");
        assert_eq!(tick_label(-40.0, 10.0), "\u{2212}40");
        assert_eq!(tick_label(-0.0, 10.0), "0");
        assert_eq!(tick_label(1e-12, 0.5), "0.0");
        let a = Axis::linear(0.0, 2000.0, 11);
        let labels: Vec<String> = a.ticks().iter().map(|t| a.label(*t)).collect();
        assert_eq!(labels.first().unwrap(), "0");
        assert_eq!(labels.last().unwrap(), "2000");
        assert!(labels.iter().all(|l| !l.contains('.')), "{labels:?}");
        let s = Axis::linear(0.0, 0.19, 11);
        let labels: Vec<String> = s.ticks().iter().map(|t| s.label(*t)).collect();
        assert!(labels.iter().all(|l| l.len() == 4), "{labels:?}");
    }

    #[test]
    fn ticks_lie_inside_the_range() {
        for (lo, hi) in [
            (0.0, 2000.0),
            (0.0, 0.19),
            (-104.0, -33.0),
            (-0.0024, 0.1924),
            (1e-9, 3e-9),
            (7.0, 7.0),
            (f64::NAN, 3.0),
            (f64::NEG_INFINITY, f64::INFINITY),
        ] {
            let a = Axis::linear(lo, hi, 11);
            let (l, h) = a.bounds();
            assert!(l < h);
            assert!(!a.ticks().is_empty(), "{lo}..{hi}");
            assert!(
                a.ticks().iter().all(|t| *t >= l && *t <= h),
                "{lo}..{hi}: {:?}",
                a.ticks()
            );
            assert!(a.ticks().len() <= 11);
        }
        let d = Axis::log(9.0, 4800.0);
        assert_eq!(d.ticks(), &[10.0, 100.0, 1000.0]);
        assert_eq!(d.label(1000.0), "1000");
        let p = Axis::log(1e-13, 20.0);
        assert_eq!(p.label(1e-5), "10⁻⁵");
        assert_eq!(p.label(10.0), "10¹");
        // No decade inside: still labelled ticks.
        for (lo, hi) in [(3200.0, 5000.0), (11.0, 19.0), (0.0, 0.0), (-1.0, -2.0)] {
            let a = Axis::log(lo, hi);
            assert!(a.ticks().len() >= 2, "{lo}..{hi}: {:?}", a.ticks());
            let (l, h) = a.bounds();
            assert!(a.ticks().iter().all(|t| *t >= l && *t <= h));
        }
    }
}
