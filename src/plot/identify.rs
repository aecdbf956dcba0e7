//! The pictures of modal identification (`tiresweep identify`): the
//! stabilisation diagram ([`stabilisation`]), the measured FRFs with the
//! synthesised ones and the fit error per FRF ([`identified_frfs`]), and
//! each mode shape around the circumference with its fitted harmonic
//! ([`identified_shapes`]).

use super::axis::finite_range;
use super::canvas::{canvas, finish, title, Canvas};
use super::frf::{db, db_window, magnitude_panel, magnitude_points};
use super::panel::{panel, Entry, Look};
use super::{style, Axis, Shape};
use crate::identify::Class;
use anyhow::Result;
use num_complex::Complex64;
use plotters::prelude::*;
use std::path::Path;

/// What [`stabilisation`] draws.
pub struct Stabilisation<'a> {
    /// Picture title (the criteria included).
    pub title: String,
    /// The band's frequencies, Hz.
    pub freqs_hz: &'a [f64],
    /// `Σ |Y|` over the FRFs at those frequencies, m/(N s).
    pub sum: &'a [f64],
    /// Every pole: frequency (Hz), model order, class.
    pub poles: &'a [(f64, usize, Class)],
    /// Frequencies of the chosen poles, Hz.
    pub chosen_hz: &'a [f64],
    /// Highest model order.
    pub max_order: usize,
}

const STABLE: RGBColor = RGBColor(44, 160, 44);
const FREQ_STABLE: RGBColor = RGBColor(31, 119, 180);
const UNSTABLE: RGBColor = RGBColor(170, 170, 170);

/// `identify-stabilisation.png`: the sum of the FRFs' magnitudes (dB re
/// 1 m/(N s)) above, and below every pole's frequency against model order,
/// stable (filled green), frequency-stable (hollow blue) and unstable
/// (grey diamonds), the chosen poles marked by dashed lines.
pub fn stabilisation(path: &Path, p: &Stabilisation) -> Result<()> {
    let root = canvas(path, style::FRF_PX)?;
    let body = title(&root, &p.title, style::TITLE_PX - 4)?;
    let (_, h) = body.dim_in_pixel();
    let (top, bottom) = body.split_vertically(h * 34 / 100);
    let (f_lo, f_hi) = finite_range(p.freqs_hz.iter().copied()).unwrap_or((0.0, 1.0));
    let fx = || Axis::linear(f_lo, f_hi, 10);
    let sum_y: Vec<Complex64> = p.sum.iter().map(|s| Complex64::new(*s, 0.0)).collect();
    let mag = magnitude_panel(&top, fx(), db_window(sum_y.iter().map(|y| db(*y))))?;
    let e = mag.curve(
        "Σ |Y| over the FRFs",
        &magnitude_points(p.freqs_hz, &sum_y),
        Look::line(style::MEASURED, 1),
    )?;
    mag.legend(&[e], &style::CORNERS)?;
    let orders = panel(
        &bottom,
        fx(),
        Axis::linear(0.0, p.max_order as f64 + 1.0, 8),
        None,
        ("frequency (Hz)", "model order"),
        true,
    )?;
    let mut entries: Vec<Entry> = Vec::new();
    for f in p.chosen_hz {
        orders.dashed(
            [(*f, 0.0), (*f, p.max_order as f64 + 1.0)],
            style::MARK,
            1,
            (4.0, 4.0),
        )?;
    }
    for (class, look) in [
        (
            Class::Unstable,
            Look::markers(UNSTABLE, Shape::Diamond, 2, false),
        ),
        (
            Class::FrequencyStable,
            Look::markers(FREQ_STABLE, Shape::Circle, 3, false),
        ),
        (Class::Stable, Look::markers(STABLE, Shape::Circle, 3, true)),
    ] {
        let pts: Vec<(f64, f64)> = p
            .poles
            .iter()
            .filter(|q| q.2 == class)
            .map(|q| (q.0, q.1 as f64))
            .collect();
        entries.push(orders.curve(class.word(), &pts, look)?);
    }
    if !p.chosen_hz.is_empty() {
        entries.push(Entry::new(
            "chosen (dashed)",
            super::panel::Glyph::Dashed(style::MARK, 1),
        ));
    }
    orders.legend(&entries, &style::CORNERS)?;
    finish(&root, path)
}

/// One FRF of [`identified_frfs`].
pub struct IdFrf<'a> {
    /// Legend text (the response and its angle).
    pub label: String,
    /// Measured mobility, m/(N s).
    pub measured: &'a [Complex64],
    /// Synthesised, m/(N s).
    pub synthesised: &'a [Complex64],
}

/// What [`identified_frfs`] draws.
pub struct IdentifiedFrfs<'a> {
    /// Picture title.
    pub title: String,
    /// Frequencies, Hz.
    pub freqs_hz: &'a [f64],
    /// A few FRFs, measured and synthesised.
    pub curves: Vec<IdFrf<'a>>,
    /// Angle of every response, degrees (or, without angles, its number).
    pub angles_deg: &'a [f64],
    /// The lower panel's abscissa: `response angle (degrees)` or `response`.
    pub x_label: &'a str,
    /// Relative rms fit error of every FRF, 1.
    pub errors: &'a [f64],
}

/// `identify-frf.png`: a few measured FRFs (dB re 1 m/(N s), solid) with
/// their LSFD synthesis (dashed, same colour) above; below, the relative
/// rms fit error (%) of every FRF against its response angle.
pub fn identified_frfs(path: &Path, p: &IdentifiedFrfs) -> Result<()> {
    let root = canvas(path, style::FRF_PX)?;
    let body = title(&root, &p.title, style::TITLE_PX - 4)?;
    let (_, h) = body.dim_in_pixel();
    let (top, bottom) = body.split_vertically(h * 64 / 100);
    let (f_lo, f_hi) = finite_range(p.freqs_hz.iter().copied()).unwrap_or((0.0, 1.0));
    let levels = p
        .curves
        .iter()
        .flat_map(|c| c.measured.iter().chain(c.synthesised.iter()))
        .map(|y| db(*y));
    let mag = magnitude_panel(&top, Axis::linear(f_lo, f_hi, 10), db_window(levels))?;
    let mut entries = Vec::new();
    for (k, c) in p.curves.iter().enumerate() {
        let colour = style::SERIES[k % style::SERIES.len()];
        entries.push(mag.curve(
            &format!("{}: measured", c.label),
            &magnitude_points(p.freqs_hz, c.measured),
            Look::line(colour, 1),
        )?);
        entries.push(mag.curve(
            &format!("{}: synthesised", c.label),
            &magnitude_points(p.freqs_hz, c.synthesised),
            Look::dashed(colour, style::CURVE_PX, (7.0, 4.0)),
        )?);
    }
    mag.legend(&entries, &style::CORNERS)?;
    let pct: Vec<(f64, f64)> = p
        .angles_deg
        .iter()
        .zip(p.errors)
        .map(|(a, e)| (*a, 100.0 * e))
        .collect();
    let (a_lo, a_hi) = finite_range(p.angles_deg.iter().copied()).unwrap_or((0.0, 360.0));
    let e_hi = finite_range(pct.iter().map(|q| q.1))
        .map_or(1.0, |r| r.1)
        .max(1e-3)
        * 1.15;
    let pan = panel(
        &bottom,
        Axis::linear(a_lo.min(0.0), a_hi.max(a_lo + 1.0), 8),
        Axis::linear(0.0, e_hi, 5),
        None,
        (p.x_label, "fit error (%)"),
        true,
    )?;
    let e = pan.curve(
        "relative rms error of each FRF over the band",
        &pct,
        Look::markers(style::MEASURED, Shape::Circle, 4, true),
    )?;
    pan.legend(&[e], &style::CORNERS)?;
    finish(&root, path)
}

/// One mode of [`identified_shapes`].
pub struct IdShape {
    /// Panel title.
    pub title: String,
    /// Response angles, degrees.
    pub angles_deg: Vec<f64>,
    /// The shape at the angles, real (rotated to its most real phase),
    /// largest magnitude 1.
    pub values: Vec<f64>,
    /// The fitted harmonic of the labelled order, same rotation and scale,
    /// as a function of the angle in radians.
    pub harmonic: Box<dyn Fn(f64) -> f64>,
}

/// `identify-shapes.png`: each mode shape around the circumference: the
/// undeformed circle (grey), the shape at the response angles (black
/// markers, radial displacement drawn outwards) and its fitted harmonic
/// (a blue line).
pub fn identified_shapes(path: &Path, title_text: &str, shapes: &[IdShape]) -> Result<()> {
    let cols = shapes.len().clamp(1, 5);
    let rows = shapes.len().div_ceil(cols).max(1);
    let size = (style::MODES_PX.0, (rows as u32 * 300 + 60).max(400));
    let root = canvas(path, size)?;
    let body = title(&root, title_text, style::TITLE_PX - 4)?;
    for (area, s) in body.split_evenly((rows, cols)).iter().zip(shapes) {
        shape_panel(area, s)?;
    }
    finish(&root, path)
}

fn shape_panel(area: &Canvas, s: &IdShape) -> Result<()> {
    let pan = super::modes::square_panel(area, &s.title, style::PANEL_TITLE_PX - 4, 1.45)?;
    let amp = 0.35;
    let n_pts = 361;
    let t = |i: usize| 2.0 * std::f64::consts::PI * i as f64 / (n_pts - 1) as f64;
    pan.line(
        (0..n_pts).map(|i| (t(i).cos(), t(i).sin())),
        style::UNDEFORMED,
        1,
    )?;
    let polar = |phi: f64, v: f64| {
        let r = 1.0 + amp * v;
        (r * phi.cos(), r * phi.sin())
    };
    pan.line(
        (0..n_pts).map(|i| polar(t(i), (s.harmonic)(t(i)))),
        style::model("ring"),
        style::CURVE_PX,
    )?;
    let pts = s
        .angles_deg
        .iter()
        .zip(&s.values)
        .map(|(a, v)| polar(a.to_radians(), *v));
    pan.markers(pts, Shape::Circle, style::MEASURED, 3, true)?;
    Ok(())
}
