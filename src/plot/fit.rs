//! The pictures of model updating (`tiresweep fit`): the measured and
//! fitted modes against circumferential order ([`fit_modes`]) and the
//! measured, start and fitted mobility ([`fit_frf`]); the profile
//! pictures are in `profiles.rs`.

use super::axis::positive_range;
use super::canvas::{canvas, finish, title};
use super::frf::{db, db_window, magnitude_panel, magnitude_points, phase_panel, phase_points};
use super::modes::{order_panels, Pick};
use super::panel::{Entry, Look};
use super::{style, Axis, Shape};
use anyhow::Result;
use num_complex::Complex64;
use plotters::style::RGBColor;
use std::path::Path;

/// One mode of a fit picture: circumferential order, transverse order,
/// natural frequency (Hz), loss factor (dimensionless).
pub type FitMode = (usize, usize, f64, f64);

/// One model's modes in [`fit_modes`]: at the start (dashed, hollow
/// markers) and fitted (solid, filled), in the model's colour.
pub struct FitModeSet<'a> {
    /// Legend text of the model (`ring`, `plate`).
    pub label: String,
    /// Colour ([`style::model`]).
    pub colour: RGBColor,
    /// Modes at the start.
    pub start: &'a [FitMode],
    /// Fitted modes.
    pub fitted: &'a [FitMode],
}

/// The polylines of a mode set: one per transverse order, by increasing
/// circumferential order, with `pick` choosing the plotted value.
fn fit_mode_lines(modes: &[FitMode], pick: Pick) -> Vec<(usize, Vec<(f64, f64)>)> {
    let mut orders: Vec<usize> = modes.iter().map(|m| m.1).collect();
    orders.sort_unstable();
    orders.dedup();
    orders
        .into_iter()
        .map(|n| {
            let mut pts: Vec<(usize, f64, f64)> = modes
                .iter()
                .filter(|m| m.1 == n)
                .map(|m| (m.0, m.2, m.3))
                .collect();
            pts.sort_by_key(|p| p.0);
            (
                n,
                pts.iter().map(|p| (p.0 as f64, pick(p.1, p.2))).collect(),
            )
        })
        .collect()
}

/// What [`fit_modes`] draws.
#[derive(Default)]
pub struct FitModes<'a> {
    /// Picture title.
    pub title: String,
    /// Legend text of the measured modes (the file).
    pub measured_label: String,
    /// The measured modes.
    pub measured: &'a [FitMode],
    /// Each model's modes at the start and fitted.
    pub models: Vec<FitModeSet<'a>>,
}

/// `fit-modes.png`: natural frequency (Hz) and loss factor (%) against
/// circumferential order, one panel above the other: the measured modes
/// (black markers, a shape per transverse order) and each model's modes at
/// the start (dashed) and fitted (solid), one line per transverse order.
pub fn fit_modes(path: &Path, p: &FitModes) -> Result<()> {
    let all = || {
        p.measured.iter().chain(
            p.models
                .iter()
                .flat_map(|m| m.start.iter().chain(m.fitted.iter())),
        )
    };
    let modes: Vec<(f64, f64)> = all().map(|m| (m.2, m.3)).collect();
    let mut trans: Vec<usize> = all().map(|m| m.1).collect();
    trans.sort_unstable();
    trans.dedup();
    let shape_of = |n: usize| {
        style::SHAPES[trans.iter().position(|t| *t == n).unwrap_or(0) % style::SHAPES.len()]
    };
    let suffix = |n: usize| {
        if trans.len() > 1 {
            format!(", n = {n}")
        } else {
            String::new()
        }
    };
    order_panels(path, &p.title, all().map(|m| m.0), &modes, |pan, pick| {
        let mut entries = Vec::new();
        for m in &p.models {
            for (fitted, set) in [(false, m.start), (true, m.fitted)] {
                let what = if fitted { "fitted" } else { "start" };
                for (n, pts) in fit_mode_lines(set, pick) {
                    let shape = shape_of(n);
                    let look = if fitted {
                        Look::line(m.colour, style::CURVE_PX).with_markers(shape, 3, true)
                    } else {
                        Look::dashed(m.colour, 1, (7.0, 4.0)).with_markers(shape, 3, false)
                    };
                    let label = format!("{} {what}{}", m.label, suffix(n));
                    entries.push(pan.curve(&label, &pts, look)?);
                }
            }
        }
        for n in &trans {
            let pts: Vec<(f64, f64)> = p
                .measured
                .iter()
                .filter(|m| m.1 == *n)
                .map(|m| (m.0 as f64, pick(m.2, m.3)))
                .collect();
            if pts.is_empty() {
                continue;
            }
            let look = Look::markers(style::MEASURED, shape_of(*n), 5, true);
            let label = format!("{}{}", p.measured_label, suffix(*n));
            entries.push(pan.curve(&label, &pts, look)?);
        }
        Ok(entries)
    })
}

/// One model curve of [`fit_frf`].
pub struct FitFrfCurve<'a> {
    /// Legend text.
    pub label: String,
    /// Colour ([`style::model`]).
    pub colour: RGBColor,
    /// Dashed (the start) rather than solid (the fit).
    pub dashed: bool,
    /// Mobility, m/(N s), at the measured frequencies.
    pub y: &'a [Complex64],
}

/// What [`fit_frf`] draws.
#[derive(Default)]
pub struct FitFrf<'a> {
    /// Picture title.
    pub title: String,
    /// The measured frequencies, Hz (the models' too).
    pub freqs_hz: &'a [f64],
    /// Legend text of the measured mobility (the file).
    pub measured_label: String,
    /// The measured mobility, m/(N s).
    pub measured: &'a [Complex64],
    /// Each model at the start and fitted.
    pub curves: Vec<FitFrfCurve<'a>>,
}

/// `fit-frf.png`: magnitude (dB re 1 m/(N s)) and phase (degrees) against
/// frequency on a logarithmic axis (the axis the residuals are weighted
/// on): the measured mobility (black) and each model at the start (dashed)
/// and fitted (solid).
pub fn fit_frf(path: &Path, p: &FitFrf) -> Result<()> {
    let root = canvas(path, style::FRF_PX)?;
    let body = title(&root, &p.title, style::TITLE_PX)?;
    let (_, h) = body.dim_in_pixel();
    let (mag_area, phase_area) = body.split_vertically(h * 61 / 100);
    let (f_lo, f_hi) = positive_range(p.freqs_hz.iter().copied()).unwrap_or((1.0, 1000.0));
    let fx = Axis::log(f_lo, f_hi);
    let levels = p
        .measured
        .iter()
        .chain(p.curves.iter().flat_map(|c| c.y.iter()))
        .map(|y| db(*y));
    let mag = magnitude_panel(&mag_area, fx.clone(), db_window(levels))?;
    let ph = phase_panel(&phase_area, fx)?;
    // Black, with markers where there are few points; listed last.
    let look = Look::line(style::MEASURED, 1);
    let look = if p.freqs_hz.len() <= 300 {
        look.with_markers(Shape::Circle, 2, true)
    } else {
        look
    };
    let label = &p.measured_label;
    let measured = [
        mag.curve(label, &magnitude_points(p.freqs_hz, p.measured), look)?,
        ph.curve(label, &phase_points(p.freqs_hz, p.measured), look)?,
    ];
    let mut entries: [Vec<Entry>; 2] = [Vec::new(), Vec::new()];
    for c in &p.curves {
        let look = if c.dashed {
            Look::dashed(c.colour, style::CURVE_PX, (8.0, 5.0))
        } else {
            Look::line(c.colour, style::CURVE_PX)
        };
        entries[0].push(mag.curve(&c.label, &magnitude_points(p.freqs_hz, c.y), look)?);
        entries[1].push(ph.curve(&c.label, &phase_points(p.freqs_hz, c.y), look)?);
    }
    for ((pan, mut list), m) in [&mag, &ph].into_iter().zip(entries).zip(measured) {
        list.push(m);
        pan.legend(&list, &style::CORNERS)?;
    }
    finish(&root, path)
}
