//! The canvas of every picture: the embedded font, the PNG file (its
//! errors name the picture), titles, charts with the house margins and
//! their mesh.

use super::{style, Axis};
use anyhow::{anyhow, Result};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;
use std::sync::Once;

static FONTS: Once = Once::new();

/// Registers the embedded font under the family name `sans-serif`, once.
pub fn register_fonts() {
    FONTS.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
        let _ = plotters::style::register_font("sans-serif", FontStyle::Bold, dejavu::sans::bold());
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Italic,
            dejavu::sans::oblique(),
        );
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Oblique,
            dejavu::sans::oblique(),
        );
    });
}

/// A drawing error, as this module reports it.
pub(super) fn err<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow!("plot: {e}")
}

/// A failure to write a picture (a full disk), naming the file: its final
/// name where `path` is a staged temporary one.
fn write_err<E: std::fmt::Display>(path: &Path, e: E) -> anyhow::Error {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let shown = name
        .strip_prefix('.')
        .and_then(|n| n.split(".partial-").next())
        .unwrap_or(&name)
        .to_string();
    anyhow!("cannot write picture {shown} ({}): {e}", path.display())
}

pub(super) type Canvas<'b> = DrawingArea<BitMapBackend<'b>, Shift>;
pub(super) type Chart<'a, 'b> = ChartContext<'a, BitMapBackend<'b>, Cartesian2d<Axis, Axis>>;

pub(super) fn font(px: u32) -> TextStyle<'static> {
    TextStyle::from((style::FONT, px))
}

pub(super) fn canvas(path: &Path, size: (u32, u32)) -> Result<Canvas<'_>> {
    register_fonts();
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    Ok(root)
}

pub(super) fn finish(root: &Canvas, path: &Path) -> Result<()> {
    root.present().map_err(|e| write_err(path, e))
}

/// Text no wider than `max_w`: the font shrunk (not below 10 px) to fit.
fn fitted(area: &Canvas, text: &str, px: u32, max_w: u32) -> Result<TextStyle<'static>> {
    let mut size = px;
    loop {
        let (w, _) = area.estimate_text_size(text, &font(size)).map_err(err)?;
        if w <= max_w || size <= 10 {
            return Ok(font(size));
        }
        size -= 1;
    }
}

/// Draws a centred title at the top of `area`, one line per `\n`, each
/// shrunk to fit, and returns the area below.
pub(super) fn title<'b>(area: &Canvas<'b>, text: &str, px: u32) -> Result<Canvas<'b>> {
    if text.is_empty() {
        return Ok(area.clone());
    }
    let (w, _) = area.dim_in_pixel();
    let mut y = 6;
    for (i, line) in text.lines().enumerate() {
        let size = if i == 0 {
            px
        } else {
            px.saturating_sub(4).max(10)
        };
        let f = fitted(area, line, size, w.saturating_sub(30))?;
        let (_, h) = area.estimate_text_size(line, &f).map_err(err)?;
        area.draw(&Text::new(
            line.to_string(),
            (w as i32 / 2, y),
            f.pos(Pos::new(HPos::Center, VPos::Top)),
        ))
        .map_err(err)?;
        y += h as i32 + 5;
    }
    Ok(area.margin(y + 4, 0, 0, 0))
}

/// A chart on `area` with the house margins and label areas.
pub(super) fn chart<'a, 'b>(
    area: &'a Canvas<'b>,
    x: Axis,
    y: Axis,
    caption: Option<&str>,
) -> Result<Chart<'a, 'b>> {
    let mut b = ChartBuilder::on(area);
    b.margin(style::MARGIN_PX)
        .margin_right(style::MARGIN_RIGHT_PX)
        .x_label_area_size(style::X_LABEL_AREA_PX)
        .y_label_area_size(style::Y_LABEL_AREA_PX);
    if let Some(c) = caption {
        let (w, _) = area.dim_in_pixel();
        b.caption(
            c,
            fitted(area, c, style::PANEL_TITLE_PX, w.saturating_sub(20))?,
        );
    }
    b.build_cartesian_2d(x, y).map_err(err)
}

/// The mesh of every chart: the axes' own ticks and labels, descriptions
/// with units, light grid lines where `grid`.
pub(super) fn mesh(chart: &mut Chart, x_desc: &str, y_desc: &str, grid: bool) -> Result<()> {
    mesh_sized(
        chart,
        (x_desc, y_desc),
        grid,
        (style::TICK_PX, style::AXIS_PX),
    )
}

/// The mesh of a small panel: smaller fonts, no grid lines.
pub(super) fn mesh_small(chart: &mut Chart, x_desc: &str, y_desc: &str) -> Result<()> {
    mesh_sized(
        chart,
        (x_desc, y_desc),
        false,
        (style::TICK_PX - 3, style::AXIS_PX - 4),
    )
}

/// A mesh with tick labels and axis descriptions of the given sizes, px.
fn mesh_sized(chart: &mut Chart, desc: (&str, &str), grid: bool, px: (u32, u32)) -> Result<()> {
    let xa = chart.as_coord_spec().x_spec().clone();
    let ya = chart.as_coord_spec().y_spec().clone();
    let fx = |v: &f64| xa.label(*v);
    let fy = |v: &f64| ya.label(*v);
    let mut m = chart.configure_mesh();
    m.x_labels(xa.ticks().len().max(1))
        .y_labels(ya.ticks().len().max(1))
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .label_style(font(px.0))
        .axis_desc_style(font(px.1))
        .bold_line_style(BLACK.mix(0.16))
        .light_line_style(BLACK.mix(0.05))
        .axis_style(BLACK);
    if !desc.0.is_empty() {
        m.x_desc(desc.0);
    }
    if !desc.1.is_empty() {
        m.y_desc(desc.1);
    }
    if !grid {
        m.disable_mesh();
    }
    m.draw().map_err(err)
}
