//! The loaded tire's mode shapes beside the free ones ([`loaded_shapes`]):
//! one panel per loaded mode, the radial shape along the circumference
//! (the plate's along the tread centre line), the contact patch shaded.

use super::canvas::{canvas, finish, title};
use super::panel::{cell, panel, Look};
use super::style::Corner;
use super::{style, Axis};
use anyhow::Result;
use plotters::prelude::*;
use std::path::Path;

/// One loaded mode's panel.
pub struct LoadedShape {
    /// Panel title (model, order, frequencies).
    pub title: String,
    /// `ring` or `plate` (the colour).
    pub model: &'static str,
    /// Circumferential coordinate of each point (degrees or m).
    pub xs: Vec<f64>,
    /// The free mode's shape, scaled to peak 1.
    pub free: Vec<f64>,
    /// The loaded mode's shape (real part after the phase that makes it
    /// most real), scaled to peak 1.
    pub loaded: Vec<f64>,
    /// The patch's extent along the coordinate.
    pub patch: (f64, f64),
    /// The coordinate's axis label with its unit.
    pub x_label: String,
}

/// Loaded mode shapes (solid) over the free ones they come from (dashed),
/// patch shaded, in a grid of panels.
pub fn loaded_shapes(path: &Path, heading: &str, shapes: &[LoadedShape]) -> Result<()> {
    let root = canvas(path, style::MODES_PX)?;
    let body = title(&root, heading, style::TITLE_PX - 4)?;
    let cols = 3;
    let rows = shapes.len().div_ceil(cols).max(1);
    for (area, s) in body.split_evenly((rows, cols)).iter().zip(shapes) {
        let lo = s.xs.first().copied().unwrap_or(0.0);
        let hi = s.xs.last().copied().unwrap_or(1.0);
        let pan = panel(
            area,
            Axis::linear(lo, hi, 4),
            Axis::linear(-1.2, 1.2, 3),
            Some(&s.title),
            (&s.x_label, "radial shape (peak 1)"),
            true,
        )?;
        let a = pan.pixel((s.patch.0.max(lo), 1.2));
        let b = pan.pixel((s.patch.1.min(hi), -1.2));
        cell(&pan, a, b, RGBColor(225, 225, 225))?;
        let free: Vec<(f64, f64)> = s.xs.iter().copied().zip(s.free.iter().copied()).collect();
        let loaded: Vec<(f64, f64)> = s.xs.iter().copied().zip(s.loaded.iter().copied()).collect();
        let e1 = pan.curve(
            "free",
            &free,
            Look::dashed(style::UNDEFORMED, 2, (8.0, 5.0)),
        )?;
        let e2 = pan.curve("loaded", &loaded, Look::line(style::model(s.model), 2))?;
        pan.legend(&[e1, e2], &[Corner::LowerRight, Corner::UpperRight])?;
    }
    finish(&root, path)
}

/// One curve of [`receptances`].
pub struct ReceptanceCurve {
    /// Legend text.
    pub label: String,
    /// `(x, |H| m/N)` points; those not positive and finite are skipped.
    pub points: Vec<(f64, f64)>,
}

/// Receptance magnitudes on log-log axes, solid lines in the series
/// colours: the contact Green's functions against frequency or distance.
pub fn receptances(
    path: &Path,
    heading: &str,
    x_label: &str,
    curves: &[ReceptanceCurve],
) -> Result<()> {
    let ok = |q: &(f64, f64)| q.0 > 0.0 && q.1 > 0.0 && q.0.is_finite() && q.1.is_finite();
    let pts = || {
        curves
            .iter()
            .flat_map(|c| c.points.iter().filter(|q| ok(q)))
    };
    let (x0, x1) = pts().fold((f64::INFINITY, 0.0f64), |a, q| (a.0.min(q.0), a.1.max(q.0)));
    let (y0, y1) = pts().fold((f64::INFINITY, 0.0f64), |a, q| (a.0.min(q.1), a.1.max(q.1)));
    let (x0, x1) = if x0 < x1 { (x0, x1) } else { (1.0, 10.0) };
    let (y0, y1) = if y0 < y1 {
        (y0 / 1.5, y1 * 1.5)
    } else {
        (1e-9, 1e-3)
    };
    let root = canvas(path, style::LOGLOG_PX)?;
    let body = title(&root, heading, style::TITLE_PX - 4)?;
    let pan = panel(
        &body,
        Axis::log(x0, x1),
        Axis::log(y0, y1),
        None,
        (x_label, "|H| receptance (m/N)"),
        true,
    )?;
    let mut entries = Vec::new();
    for (i, c) in curves.iter().enumerate() {
        let p: Vec<(f64, f64)> = c.points.iter().copied().filter(ok).collect();
        let colour = style::SERIES[i % style::SERIES.len()];
        entries.push(pan.curve(&c.label, &p, Look::line(colour, 2))?);
    }
    pan.legend(&entries, &[Corner::LowerLeft, Corner::UpperRight])?;
    finish(&root, path)
}
