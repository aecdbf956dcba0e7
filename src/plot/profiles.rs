//! `fit-profiles.png`: one small panel per free parameter, the profile's
//! cost rise against the parameter's value with its 95 % threshold, the
//! Wald interval's quadratic for comparison, the fitted value and the
//! interval's ends (filled where the data set them, hollow where only a
//! parameter bound does).

use super::canvas::{canvas, finish, title, Canvas};
use super::panel::{draw_legend, panel, Entry, Glyph};
use super::{style, Axis, Shape};
use anyhow::Result;
use plotters::style::RGBColor;
use std::path::Path;

/// One parameter's panel of [`fit_profiles`].
pub struct ProfilePanel<'a> {
    /// Caption: model, key, unit and verdict.
    pub caption: String,
    /// The model's colour ([`style::model`]).
    pub colour: RGBColor,
    /// The parameter is fitted on a log scale (its quadratic is in `ln`;
    /// the x axis is logarithmic where the points span a decade).
    pub log: bool,
    /// The parameter's unit (`1` for a loss factor).
    pub unit: String,
    /// `(value, cost rise)` by increasing value, the optimum included.
    pub points: &'a [(f64, f64)],
    /// The 95 % threshold of the cost rise.
    pub threshold: f64,
    /// The fitted value.
    pub value: f64,
    /// The Wald half-width on the fit scale (`ln` of the value on a log
    /// scale): the quadratic `threshold · (δq / half)²` is drawn.
    pub wald_half_q: f64,
    /// The interval's ends, each with whether the data (not a bound) set it.
    pub ends: [(f64, bool); 2],
}

/// What [`fit_profiles`] draws.
#[derive(Default)]
pub struct FitProfiles<'a> {
    /// Picture title.
    pub title: String,
    /// One panel per free parameter.
    pub panels: Vec<ProfilePanel<'a>>,
}

/// Draws the [`ProfilePanel`]s [`style::PROFILES_COLS`] to a row under the
/// title, one legend below them all.
pub fn fit_profiles(path: &Path, p: &FitProfiles) -> Result<()> {
    let cols = style::PROFILES_COLS;
    let legend_h = style::PROFILES_LEGEND_PX;
    let rows = p.panels.len().div_ceil(cols).max(1);
    let (w, row_h) = style::PROFILES_PX;
    let root = canvas(path, (w, 40 + legend_h + row_h * rows as u32))?;
    let body = title(&root, &p.title, style::TITLE_PX - 2)?;
    let (_, h) = body.dim_in_pixel();
    let (grid, strip) = body.split_vertically(h.saturating_sub(legend_h));
    let areas = grid.split_evenly((rows, cols));
    let mut entries = Vec::new();
    for (area, p) in areas.iter().zip(&p.panels) {
        entries = profile_panel(area, p)?;
    }
    entries.push(Entry::new(
        "95 % interval's end: set by the data (filled), by a parameter bound (hollow)",
        Glyph::Marker(style::MEASURED, Shape::Diamond, true),
    ));
    draw_legend(&strip, (20, 10), &entries)?;
    finish(&root, path)
}

/// One panel; the legend entries of what it drew.
fn profile_panel(area: &Canvas, p: &ProfilePanel) -> Result<Vec<Entry>> {
    let xs: Vec<f64> = p
        .points
        .iter()
        .map(|q| q.0)
        .chain(p.ends.iter().map(|e| e.0))
        .chain([p.value])
        .filter(|v| v.is_finite() && (!p.log || *v > 0.0))
        .collect();
    let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let wide = p.log && lo > 0.0 && hi > 10.0 * lo;
    // Large or small values on a linear axis are shown in units of a power
    // of ten, named in the axis description.
    let big = lo.abs().max(hi.abs());
    let e = if !wide && big.is_finite() && big > 0.0 && !(1e-2..1e4).contains(&big) {
        big.log10().floor() as i32
    } else {
        0
    };
    let k = 10f64.powi(-e);
    let x = if wide {
        let pad = (hi / lo).powf(0.04);
        Axis::log(lo / pad, hi * pad)
    } else {
        let span = if hi > lo {
            hi - lo
        } else {
            0.01 * big.max(1e-300)
        };
        Axis::linear(k * (lo - 0.04 * span), k * (hi + 0.04 * span), 5)
    };
    let unit = if p.unit == "1" {
        String::new()
    } else {
        p.unit.clone()
    };
    let x_desc = match (e, unit.is_empty()) {
        (0, true) => "value".to_string(),
        (0, false) => format!("value ({unit})"),
        (_, true) => format!("value (x 10^{e})"),
        (_, false) => format!("value (10^{e} {unit})"),
    };
    let kx = if wide { 1.0 } else { k };
    let thr = if p.threshold > 0.0 && p.threshold.is_finite() {
        p.threshold
    } else {
        1.0
    };
    let y = Axis::linear(0.0, 2.0 * thr, 5);
    let pan = panel(
        area,
        x.clone(),
        y,
        Some(&p.caption),
        (&x_desc, "cost rise"),
        true,
    )?;
    let (xlo, xhi) = x.bounds();
    let quad: Vec<(f64, f64)> = (0..=80)
        .map(|j| {
            let t = j as f64 / 80.0;
            let u = if wide {
                xlo * (xhi / xlo).powf(t)
            } else {
                xlo + t * (xhi - xlo)
            };
            let v = u / kx;
            let dq = if p.log {
                (v / p.value).ln()
            } else {
                v - p.value
            };
            (u, thr * (dq / p.wald_half_q).powi(2))
        })
        .collect();
    let mut entries = Vec::new();
    if pan.dashed(quad, style::MARK, 1, (6.0, 4.0))? {
        entries.push(Entry::new(
            "the Wald interval's quadratic",
            Glyph::Dashed(style::MARK, 1),
        ));
    }
    let pts: Vec<(f64, f64)> = p.points.iter().map(|q| (kx * q.0, q.1.max(0.0))).collect();
    if pan.line(pts.iter().copied(), p.colour, style::CURVE_PX)?
        | pan.markers(pts.iter().copied(), Shape::Circle, p.colour, 3, true)?
    {
        entries.push(Entry::new(
            "profile: the parameter held, the others re-fitted (model colour)",
            Glyph::LineMarker(p.colour, style::CURVE_PX, Shape::Circle),
        ));
    }
    if pan.hline(thr, style::MEASURED, 1, (3.0, 3.0))? {
        entries.push(Entry::new(
            "95 % threshold of the cost rise",
            Glyph::Dotted(style::MEASURED, 1),
        ));
    }
    if pan.vline(kx * p.value, p.colour, (2.0, 3.0))? {
        entries.push(Entry::new("fitted value", Glyph::Dashed(p.colour, 1)));
    }
    for (v, by_data) in p.ends {
        pan.markers([(kx * v, thr)], Shape::Diamond, style::MEASURED, 6, by_data)?;
    }
    Ok(entries)
}
