//! Convergence and error pictures: errors against frequency with their
//! tolerances ([`errors`], `tiresweep verify`) and curves on log-log axes
//! ([`loglog`], truncation convergence), each with its legend beside the
//! chart.

use super::axis::{finite_range, positive_range};
use super::canvas::{canvas, finish, title, Canvas};
use super::panel::{draw_legend, entry, legend_size, panel, Entry, Glyph, Look, Panel};
use super::{style, Axis, Shape};
use anyhow::Result;
use plotters::prelude::*;
use std::path::Path;

/// One error curve against frequency.
pub struct ErrorCurve<'a> {
    /// Legend text.
    pub label: String,
    /// Colour (a tolerance on this error takes the same colour).
    pub colour: RGBColor,
    /// Frequencies, Hz.
    pub freqs_hz: &'a [f64],
    /// Errors, dimensionless; values ≤ 0 (exact agreement) leave a gap.
    pub values: &'a [f64],
}

/// A horizontal level on an error panel: a tolerance (dashed) or a
/// measured statistic (dotted).
pub struct Level {
    /// Legend text, with the value.
    pub label: String,
    /// Value, dimensionless.
    pub value: f64,
    /// Colour.
    pub colour: RGBColor,
    /// Dotted (a statistic) rather than dashed (a tolerance).
    pub dotted: bool,
}

/// One panel of [`errors`]: a problem's error curves and levels.
pub struct ErrorPanel<'a> {
    /// Panel title (the problem).
    pub title: String,
    /// Curves, drawn in order (the last on top).
    pub curves: Vec<ErrorCurve<'a>>,
    /// Levels.
    pub levels: Vec<Level>,
}

/// Errors against frequency on logarithmic axes, one panel per problem,
/// each with its levels and a legend beside it (outside the data).
pub fn errors(path: &Path, title_text: &str, panels: &[ErrorPanel]) -> Result<()> {
    let n = panels.len().max(1) as u32;
    let root = canvas(path, (style::ERRORS_PX.0, 50 + n * style::ERRORS_PX.1))?;
    let body = title(&root, title_text, style::TITLE_PX - 4)?;
    for (area, p) in body.split_evenly((n as usize, 1)).iter().zip(panels) {
        // The legend's room, for the longest it can be.
        let mut entries = Vec::new();
        for c in &p.curves {
            entries.push(Entry::new(c.label.clone(), Glyph::Line(c.colour, 2)));
        }
        for l in &p.levels {
            entries.push(Entry::new(l.label.clone(), Glyph::Dashed(l.colour, 2)));
        }
        let (plot_area, legend_area) = legend_room(area, &entries)?;
        let f = finite_range(p.curves.iter().flat_map(|c| c.freqs_hz.iter().copied()))
            .unwrap_or((0.0, 1.0));
        let vals = p
            .curves
            .iter()
            .flat_map(|c| c.values.iter().copied())
            .chain(p.levels.iter().map(|l| l.value));
        let (lo, hi) = positive_range(vals).unwrap_or((1e-18, 1.0));
        let lo = lo.max(hi * 1e-14);
        let pan = panel(
            &plot_area,
            Axis::linear(f.0, f.1, 11),
            Axis::log(lo / 2.0, hi * 3.0),
            Some(&p.title),
            ("frequency (Hz)", "error (1)"),
            true,
        )?;
        let mut entries = Vec::new();
        for c in &p.curves {
            let pts: Vec<(f64, f64)> = c
                .freqs_hz
                .iter()
                .zip(c.values)
                .map(|(f, v)| (*f, *v))
                .collect();
            // A thin line, listed thicker to be seen.
            let look = Look::line(c.colour, 1).shown_as(Glyph::Line(c.colour, 2));
            entries.push(pan.curve(&c.label, &pts, look)?);
        }
        for l in &p.levels {
            let on_off = if l.dotted { (2.0, 4.0) } else { (10.0, 6.0) };
            let visible = pan.hline(l.value, l.colour, 2, on_off)?;
            let glyph = if l.dotted {
                Glyph::Dotted(l.colour, 2)
            } else {
                Glyph::Dashed(l.colour, 2)
            };
            entries.push(entry(&l.label, l.value.is_finite(), visible, glyph));
        }
        legend_beside(&legend_area, &pan, &entries)?;
    }
    finish(&root, path)
}

/// `area` split into a plotting area and, on its right, room for a legend
/// of `entries` (at most half the width).
fn legend_room<'b>(area: &Canvas<'b>, entries: &[Entry]) -> Result<(Canvas<'b>, Canvas<'b>)> {
    let (lw, _) = legend_size(area, entries)?;
    let (w, _) = area.dim_in_pixel();
    let lw = lw.min(w as i32 / 2);
    Ok(area.split_horizontally(w as i32 - lw - 20))
}

/// A legend in the room beside a panel, level with the panel's top.
fn legend_beside(room: &Canvas, pan: &Panel, entries: &[Entry]) -> Result<()> {
    let top = pan.rect.1 as i32;
    let (lx, _) = room.get_base_pixel();
    draw_legend(&room.use_screen_coord(), (lx + 5, top), entries)
}

// ---------------------------------------------------------------------------
// Log-log curves

/// One curve of a log-log plot.
pub struct LogCurve {
    /// Legend text; empty: not listed (see [`LogLog::dashed_label`]).
    pub label: String,
    /// `(x, y)` points; those not positive and finite are skipped.
    pub points: Vec<(f64, f64)>,
    /// Colour and marker index (curves of one family share it).
    pub color: usize,
    /// Dashed, without markers.
    pub dashed: bool,
}

/// What [`loglog`] draws.
#[derive(Default)]
pub struct LogLog {
    /// Title.
    pub title: String,
    /// x axis label, with unit.
    pub x_label: String,
    /// y axis label, with unit.
    pub y_label: String,
    /// Curves.
    pub curves: Vec<LogCurve>,
    /// One legend entry (a grey dashed line) for every dashed curve, in
    /// place of listing each.
    pub dashed_label: Option<String>,
    /// Horizontal levels `(y, label)`, dotted black (a floor such as a
    /// reference's own error).
    pub levels: Vec<(f64, String)>,
}

/// Whether two curves are the same (to rounding).
fn same_curve(a: &[(f64, f64)], b: &[(f64, f64)]) -> bool {
    a.len() == b.len()
        && !a.is_empty()
        && a.iter().zip(b).all(|(p, q)| {
            p.0 == q.0 && (p.1 == q.1 || (p.1 - q.1).abs() <= 1e-9 * p.1.abs().max(q.1.abs()))
        })
}

/// Curves on log-log axes (truncation convergence), ticks at decades, the
/// legend beside the chart. A curve that coincides with an earlier one is
/// drawn as open rings around it and says so in the legend.
pub fn loglog(path: &Path, p: &LogLog) -> Result<()> {
    let root = canvas(path, style::LOGLOG_PX)?;
    let body = title(&root, &p.title, style::TITLE_PX - 4)?;
    let ok = |q: &(f64, f64)| q.0 > 0.0 && q.1 > 0.0 && q.0.is_finite() && q.1.is_finite();
    let pts: Vec<Vec<(f64, f64)>> = p
        .curves
        .iter()
        .map(|c| c.points.iter().copied().filter(ok).collect())
        .collect();
    let coincides: Vec<Option<usize>> = (0..p.curves.len())
        .map(|i| {
            (0..i)
                .find(|&j| p.curves[j].dashed == p.curves[i].dashed && same_curve(&pts[i], &pts[j]))
        })
        .collect();
    let colour = |c: &LogCurve| style::SERIES[c.color % style::SERIES.len()];
    let shape = |c: &LogCurve| style::SHAPES[c.color % style::SHAPES.len()];
    let mut entries = Vec::new();
    for (i, c) in p.curves.iter().enumerate() {
        if (c.dashed && p.dashed_label.is_some()) || c.label.is_empty() {
            continue;
        }
        let any = !pts[i].is_empty();
        let glyph = match (any, coincides[i], c.dashed) {
            (false, _, _) => Glyph::None,
            (true, Some(_), _) => Glyph::Marker(colour(c), Shape::Circle, false),
            (true, None, true) => Glyph::Dashed(colour(c), 2),
            (true, None, false) => Glyph::LineMarker(colour(c), 2, shape(c)),
        };
        let label = match coincides[i] {
            Some(j) if !p.curves[j].label.is_empty() => {
                format!("{} (coincides with {})", c.label, p.curves[j].label)
            }
            _ => c.label.clone(),
        };
        entries.push(Entry::new(
            if any {
                label
            } else {
                format!("{}: nothing positive and finite, not drawn", c.label)
            },
            glyph,
        ));
    }
    if let Some(l) = &p.dashed_label {
        if p.curves.iter().any(|c| c.dashed) {
            entries.push(Entry::new(l.clone(), Glyph::Dashed(style::SERIES[7], 2)));
        }
    }
    // Levels lie inside the plotted range unless they are not positive and
    // finite (the range is made to hold them).
    for (y, label) in &p.levels {
        let shown = y.is_finite() && *y > 0.0;
        entries.push(entry(
            label,
            y.is_finite(),
            shown,
            Glyph::Dotted(style::MARK, 2),
        ));
    }
    let (plot_area, legend_area) = legend_room(&body, &entries)?;
    let all = || pts.iter().flatten();
    let (x0, x1) = positive_range(all().map(|q| q.0)).unwrap_or((1.0, 10.0));
    let (y0, y1) = positive_range(all().map(|q| q.1).chain(p.levels.iter().map(|l| l.0)))
        .unwrap_or((1.0, 10.0));
    let pan = panel(
        &plot_area,
        Axis::log(x0 / 1.25, x1 * 1.25),
        Axis::log(y0 / 2.5, y1 * 2.5),
        None,
        (&p.x_label, &p.y_label),
        true,
    )?;
    // Coinciding curves first, so that the curve they coincide with stays
    // on top and shows through the rings.
    let order: Vec<usize> = (0..p.curves.len())
        .filter(|i| coincides[*i].is_some())
        .chain((0..p.curves.len()).filter(|i| coincides[*i].is_none()))
        .collect();
    for i in order {
        let c = &p.curves[i];
        let v = pts[i].iter().copied();
        match (coincides[i].is_some(), c.dashed) {
            (_, true) => {
                pan.dashed(v, colour(c), 2, (7.0, 4.0))?;
            }
            (true, false) => {
                pan.markers(v, Shape::Circle, colour(c), 7, false)?;
            }
            (false, false) => {
                pan.line(v.clone(), colour(c), 2)?;
                pan.markers(v, shape(c), colour(c), 3, true)?;
            }
        }
    }
    for (y, _) in &p.levels {
        pan.hline(*y, style::MARK, 2, (2.0, 4.0))?;
    }
    legend_beside(&legend_area, &pan, &entries)?;
    finish(&root, path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::testing::{out_dir, png_ok};

    #[test]
    fn degenerate_error_curves_draw() {
        let (_keep, dir) = out_dir();
        let f = [0.0, 1.0, 2.0, 3.0];
        let path = dir.join("errors.png");
        let e = [0.0, 1e-7, f64::NAN, 3e-7];
        errors(
            &path,
            "errors",
            &[
                ErrorPanel {
                    title: "plate".into(),
                    curves: vec![ErrorCurve {
                        label: "relative".into(),
                        colour: style::SERIES[1],
                        freqs_hz: &f,
                        values: &e,
                    }],
                    levels: vec![Level {
                        label: "tolerance".into(),
                        value: 1e-5,
                        colour: style::SERIES[1],
                        dotted: false,
                    }],
                },
                ErrorPanel {
                    title: "all zero".into(),
                    curves: vec![ErrorCurve {
                        label: "relative".into(),
                        colour: style::SERIES[0],
                        freqs_hz: &f,
                        values: &[0.0; 4],
                    }],
                    levels: vec![],
                },
            ],
        )
        .unwrap();
        png_ok(&path);

        let path = dir.join("loglog.png");
        let c = |color, dashed, points: Vec<(f64, f64)>| LogCurve {
            label: format!("N = {color}"),
            points,
            color,
            dashed,
        };
        loglog(
            &path,
            &LogLog {
                title: "loglog".into(),
                x_label: "M".into(),
                y_label: "e (dB)".into(),
                curves: vec![
                    c(1, false, vec![(10.0, 1.0), (100.0, 0.1)]),
                    c(2, false, vec![(10.0, 1.0), (100.0, 0.1)]),
                    c(3, false, vec![(10.0, 0.0), (100.0, f64::NAN)]),
                    c(4, true, vec![(10.0, 0.5)]),
                ],
                dashed_label: Some("dashed: residual".into()),
                levels: vec![(0.3, "floor".into()), (f64::NAN, "none".into())],
            },
        )
        .unwrap();
        png_ok(&path);
        let path = dir.join("loglog-empty.png");
        loglog(&path, &LogLog::default()).unwrap();
        png_ok(&path);
    }
}
