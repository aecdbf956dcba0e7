//! Drawing in pixels, clipped to the plotting area (plotters does not
//! clip): a chart's [`Panel`] with its lines, dashes, markers and text,
//! the pixels it has covered, and legends placed where they hide the
//! least; [`Panel::curve`] draws a curve and returns its own legend entry.

use super::canvas::{chart, err, font, mesh, Canvas, Chart};
use super::style::{self, Corner, Shape};
use super::Axis;
use anyhow::Result;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::cell::RefCell;

/// Draws a marker of radius `r` px centred on pixel `at`.
fn draw_marker(
    screen: &Canvas,
    at: (i32, i32),
    shape: Shape,
    colour: RGBColor,
    r: i32,
    filled: bool,
) -> Result<()> {
    let st = if filled {
        colour.filled()
    } else {
        colour.stroke_width(2)
    };
    let (x, y) = at;
    let outline = |pts: Vec<(i32, i32)>| -> Result<()> {
        if filled {
            screen.draw(&Polygon::new(pts, st)).map_err(err)
        } else {
            let mut closed = pts.clone();
            closed.push(pts[0]);
            screen.draw(&PathElement::new(closed, st)).map_err(err)
        }
    };
    match shape {
        Shape::Circle => screen.draw(&Circle::new(at, r, st)).map_err(err),
        Shape::Square => screen
            .draw(&Rectangle::new([(x - r, y - r), (x + r, y + r)], st))
            .map_err(err),
        Shape::Triangle => outline(vec![(x, y - r - 1), (x + r + 1, y + r), (x - r - 1, y + r)]),
        Shape::Diamond => outline(vec![
            (x, y - r - 1),
            (x + r + 1, y),
            (x, y + r + 1),
            (x - r - 1, y),
        ]),
    }
}

/// How a legend entry shows its curve.
#[derive(Clone, Copy, Debug)]
pub(super) enum Glyph {
    Line(RGBColor, u32),
    Dashed(RGBColor, u32),
    Dotted(RGBColor, u32),
    Marker(RGBColor, Shape, bool),
    LineMarker(RGBColor, u32, Shape),
    /// Nothing: the curve is not drawn (the label says why).
    None,
}

/// One row of a legend.
pub(super) struct Entry {
    label: String,
    glyph: Glyph,
}

impl Entry {
    /// An entry that shows `glyph` beside `label`.
    pub(super) fn new(label: impl Into<String>, glyph: Glyph) -> Self {
        Entry {
            label: label.into(),
            glyph,
        }
    }
}

/// The size of a legend of `entries`, px.
pub(super) fn legend_size(area: &Canvas, entries: &[Entry]) -> Result<(i32, i32)> {
    let mut w = 0;
    for e in entries {
        let (tw, _) = area
            .estimate_text_size(&e.label, &font(style::LEGEND_PX))
            .map_err(err)?;
        w = w.max(tw as i32);
    }
    Ok((
        w + style::LEGEND_GLYPH_PX + 26,
        entries.len() as i32 * style::LEGEND_ROW_PX + 10,
    ))
}

/// Draws a legend of `entries` with its upper left corner at pixel `at`.
pub(super) fn draw_legend(screen: &Canvas, at: (i32, i32), entries: &[Entry]) -> Result<()> {
    if entries.is_empty() {
        return Ok(());
    }
    let (w, h) = legend_size(screen, entries)?;
    let (x0, y0) = at;
    screen
        .draw(&Rectangle::new(
            [(x0, y0), (x0 + w, y0 + h)],
            WHITE.mix(0.92).filled(),
        ))
        .map_err(err)?;
    screen
        .draw(&Rectangle::new(
            [(x0, y0), (x0 + w, y0 + h)],
            BLACK.mix(0.6),
        ))
        .map_err(err)?;
    for (i, e) in entries.iter().enumerate() {
        let y = y0 + 5 + i as i32 * style::LEGEND_ROW_PX + style::LEGEND_ROW_PX / 2;
        let (gx0, gx1) = (x0 + 8, x0 + 8 + style::LEGEND_GLYPH_PX);
        let line = |c: RGBColor, wd: u32, a: i32, b: i32| {
            screen
                .draw(&PathElement::new(vec![(a, y), (b, y)], c.stroke_width(wd)))
                .map_err(err)
        };
        match e.glyph {
            Glyph::Line(c, wd) => line(c, wd, gx0, gx1)?,
            Glyph::Dashed(c, wd) => {
                for k in 0..3 {
                    let a = gx0 + k * 13;
                    line(c, wd, a, (a + 8).min(gx1))?;
                }
            }
            Glyph::Dotted(c, wd) => {
                for k in 0..6 {
                    let a = gx0 + k * 6;
                    line(c, wd, a, a + 2)?;
                }
            }
            Glyph::Marker(c, s, filled) => {
                draw_marker(screen, ((gx0 + gx1) / 2, y), s, c, 4, filled)?
            }
            Glyph::LineMarker(c, wd, s) => {
                line(c, wd, gx0, gx1)?;
                draw_marker(screen, ((gx0 + gx1) / 2, y), s, c, 3, true)?;
            }
            Glyph::None => {}
        }
        screen
            .draw(&Text::new(
                e.label.clone(),
                (gx1 + 10, y),
                font(style::LEGEND_PX).pos(Pos::new(HPos::Left, VPos::Center)),
            ))
            .map_err(err)?;
    }
    Ok(())
}

/// The part of segment `a`–`b` inside the rectangle (Liang–Barsky), with
/// the ends returned unchanged where they are inside.
fn clip_segment(
    a: (f64, f64),
    b: (f64, f64),
    r: (f64, f64, f64, f64),
) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a.0 - r.0),
        (dx, r.2 - a.0),
        (-dy, a.1 - r.1),
        (dy, r.3 - a.1),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    if t0 > t1 {
        return None;
    }
    let at = |t: f64| {
        if t == 0.0 {
            a
        } else if t == 1.0 {
            b
        } else {
            (a.0 + t * dx, a.1 + t * dy)
        }
    };
    Some((at(t0), at(t1)))
}

/// Splits polyline pieces into dashes `on` px long, `off` px apart.
fn dashes(pieces: Vec<Vec<(f64, f64)>>, on: f64, off: f64) -> Vec<Vec<(f64, f64)>> {
    let mut out = Vec::new();
    for piece in pieces {
        let (mut drawing, mut phase) = (true, 0.0);
        let mut cur: Vec<(f64, f64)> = Vec::new();
        for w in piece.windows(2) {
            let (a, b) = (w[0], w[1]);
            let len = ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt();
            if len == 0.0 {
                continue;
            }
            let lerp = |t: f64| (a.0 + (b.0 - a.0) * t / len, a.1 + (b.1 - a.1) * t / len);
            let mut t = 0.0;
            while t < len {
                let left = if drawing { on - phase } else { off - phase };
                let step = left.min(len - t);
                if drawing {
                    if cur.is_empty() {
                        cur.push(lerp(t));
                    }
                    cur.push(lerp(t + step));
                }
                t += step;
                phase += step;
                if phase >= (if drawing { on } else { off }) - 1e-9 {
                    if drawing && cur.len() >= 2 {
                        out.push(std::mem::take(&mut cur));
                    }
                    cur.clear();
                    drawing = !drawing;
                    phase = 0.0;
                }
            }
        }
        if cur.len() >= 2 {
            out.push(cur);
        }
    }
    out
}

/// A chart's plotting area in pixels, for drawing data clipped to it, with
/// the pixels it has covered (for placing a legend where it hides nothing).
pub(super) struct Panel<'b> {
    /// The plotting area, in pixels.
    pub(super) screen: Canvas<'b>,
    /// The x axis.
    pub(super) x: Axis,
    /// The y axis.
    pub(super) y: Axis,
    /// Pixel x of `x.lo` and `x.hi`; pixel y of `y.lo` and `y.hi`.
    pub(super) px: (f64, f64),
    pub(super) py: (f64, f64),
    /// `(x0, y0, x1, y1)`, pixels.
    pub(super) rect: (f64, f64, f64, f64),
    occupied: RefCell<Vec<(f64, f64)>>,
}

impl<'b> Panel<'b> {
    /// The plotting area of `chart`.
    pub(super) fn of(chart: &Chart<'_, 'b>) -> Self {
        let area = chart.plotting_area();
        let (xr, yr) = area.get_pixel_range();
        let (x0, x1) = (xr.start as f64, (xr.end - 1) as f64);
        let (y0, y1) = (yr.start as f64, (yr.end - 1) as f64);
        Panel {
            screen: area.use_screen_coord(),
            x: chart.as_coord_spec().x_spec().clone(),
            y: chart.as_coord_spec().y_spec().clone(),
            px: (x0, x1),
            py: (y1, y0),
            rect: (x0, y0, x1, y1),
            occupied: RefCell::new(Vec::new()),
        }
    }

    /// The pixel of data point `p` (not finite where `p` is off a
    /// logarithmic axis).
    pub(super) fn pixel(&self, p: (f64, f64)) -> (f64, f64) {
        let (tx, ty) = (self.x.frac(p.0), self.y.frac(p.1));
        (
            self.px.0 + tx * (self.px.1 - self.px.0),
            self.py.0 + ty * (self.py.1 - self.py.0),
        )
    }

    /// Whether pixel `q` lies in the plotting area.
    pub(super) fn inside(&self, q: (f64, f64)) -> bool {
        let r = self.rect;
        q.0 >= r.0 && q.0 <= r.2 && q.1 >= r.1 && q.1 <= r.3
    }

    /// The visible pieces of a polyline, in pixels: broken where a point is
    /// not finite (or not positive on a logarithmic axis), clipped to the
    /// plotting area.
    pub(super) fn pieces(&self, pts: impl IntoIterator<Item = (f64, f64)>) -> Vec<Vec<(f64, f64)>> {
        let mut out = Vec::new();
        let mut cur: Vec<(f64, f64)> = Vec::new();
        let mut prev: Option<(f64, f64)> = None;
        let flush = |cur: &mut Vec<(f64, f64)>, out: &mut Vec<Vec<(f64, f64)>>| {
            if !cur.is_empty() {
                out.push(std::mem::take(cur));
            }
        };
        for p in pts {
            let q = self.pixel(p);
            if !(q.0.is_finite() && q.1.is_finite()) {
                flush(&mut cur, &mut out);
                prev = None;
                continue;
            }
            match prev {
                None => {
                    if self.inside(q) {
                        cur.push(q);
                    }
                }
                Some(a) => match clip_segment(a, q, self.rect) {
                    Some((c0, c1)) => {
                        if cur.last() != Some(&c0) {
                            flush(&mut cur, &mut out);
                            cur.push(c0);
                        }
                        cur.push(c1);
                        if c1 != q {
                            flush(&mut cur, &mut out);
                        }
                    }
                    None => flush(&mut cur, &mut out),
                },
            }
            prev = Some(q);
        }
        flush(&mut cur, &mut out);
        out
    }

    /// Counts the pixels of `pieces` as covered.
    fn occupy(&self, pieces: &[Vec<(f64, f64)>]) {
        let mut occ = self.occupied.borrow_mut();
        for piece in pieces {
            if let [only] = piece.as_slice() {
                occ.push(*only);
            }
            for w in piece.windows(2) {
                let (a, b) = (w[0], w[1]);
                let n = (((b.0 - a.0).abs() + (b.1 - a.1).abs()) / 6.0)
                    .ceil()
                    .max(1.0) as usize;
                for k in 0..=n {
                    let t = k as f64 / n as f64;
                    occ.push((a.0 + t * (b.0 - a.0), a.1 + t * (b.1 - a.1)));
                }
            }
        }
    }

    /// Strokes pixel polylines (a lone point as a dot), counted as covered.
    pub(super) fn stroke(&self, pieces: &[Vec<(f64, f64)>], st: ShapeStyle) -> Result<()> {
        for piece in pieces {
            let px: Vec<(i32, i32)> = piece
                .iter()
                .map(|p| (p.0.round() as i32, p.1.round() as i32))
                .collect();
            if px.len() == 1 {
                self.screen
                    .draw(&Circle::new(
                        px[0],
                        st.stroke_width.max(1) as i32,
                        st.filled(),
                    ))
                    .map_err(err)?;
            } else {
                self.screen.draw(&PathElement::new(px, st)).map_err(err)?;
            }
        }
        self.occupy(pieces);
        Ok(())
    }

    /// A solid line; true when any of it is visible.
    pub(super) fn line(
        &self,
        pts: impl IntoIterator<Item = (f64, f64)>,
        colour: RGBColor,
        width: u32,
    ) -> Result<bool> {
        let pieces = self.pieces(pts);
        self.stroke(&pieces, colour.stroke_width(width))?;
        Ok(!pieces.is_empty())
    }

    /// A dashed line (`on`, `off` in pixels); true when any of it is visible.
    pub(super) fn dashed(
        &self,
        pts: impl IntoIterator<Item = (f64, f64)>,
        colour: RGBColor,
        width: u32,
        on_off: (f64, f64),
    ) -> Result<bool> {
        let pieces = self.pieces(pts);
        let any = !pieces.is_empty();
        self.occupy(&pieces);
        let d = dashes(pieces, on_off.0, on_off.1);
        for piece in &d {
            let px: Vec<(i32, i32)> = piece
                .iter()
                .map(|p| (p.0.round() as i32, p.1.round() as i32))
                .collect();
            self.screen
                .draw(&PathElement::new(px, colour.stroke_width(width)))
                .map_err(err)?;
        }
        Ok(any)
    }

    /// Markers at the visible points; true when any is visible.
    pub(super) fn markers(
        &self,
        pts: impl IntoIterator<Item = (f64, f64)>,
        shape: Shape,
        colour: RGBColor,
        r: i32,
        filled: bool,
    ) -> Result<bool> {
        let mut any = false;
        for p in pts {
            let q = self.pixel(p);
            if q.0.is_finite() && q.1.is_finite() && self.inside(q) {
                draw_marker(
                    &self.screen,
                    (q.0.round() as i32, q.1.round() as i32),
                    shape,
                    colour,
                    r,
                    filled,
                )?;
                let mut occ = self.occupied.borrow_mut();
                for (dx, dy) in [(0.0, 0.0), (-4.0, 0.0), (4.0, 0.0), (0.0, -4.0), (0.0, 4.0)] {
                    occ.push((q.0 + dx, q.1 + dy));
                }
                any = true;
            }
        }
        Ok(any)
    }

    /// A vertical line across the panel at `x`.
    pub(super) fn vline(&self, x: f64, colour: RGBColor, on_off: (f64, f64)) -> Result<bool> {
        let (lo, hi) = self.y.bounds();
        self.dashed([(x, lo), (x, hi)], colour, 1, on_off)
    }

    /// A horizontal line across the panel at `y`.
    pub(super) fn hline(
        &self,
        y: f64,
        colour: RGBColor,
        width: u32,
        on_off: (f64, f64),
    ) -> Result<bool> {
        let (lo, hi) = self.x.bounds();
        self.dashed([(lo, y), (hi, y)], colour, width, on_off)
    }

    /// Text at pixel `at`, counted as occupied.
    pub(super) fn text(
        &self,
        text: &str,
        at: (i32, i32),
        st: TextStyle,
        rotated: bool,
    ) -> Result<()> {
        let (w, h) = self.screen.estimate_text_size(text, &st).map_err(err)?;
        let (w, h) = if rotated { (h, w) } else { (w, h) };
        self.screen
            .draw(&Text::new(text.to_string(), at, st))
            .map_err(err)?;
        let mut occ = self.occupied.borrow_mut();
        let (x0, y1) = (at.0 as f64, at.1 as f64);
        for i in 0..=(w / 6) {
            for j in 0..=(h / 6) {
                occ.push((x0 + 6.0 * i as f64, y1 - 6.0 * j as f64));
            }
        }
        Ok(())
    }

    /// A legend in the corner (of `prefer`, in order) that covers the
    /// fewest drawn pixels.
    pub(super) fn legend(&self, entries: &[Entry], prefer: &[Corner]) -> Result<()> {
        if entries.is_empty() {
            return Ok(());
        }
        let (w, h) = legend_size(&self.screen, entries)?;
        let r = self.rect;
        let pad = 10.0;
        let at = |c: Corner| -> (i32, i32) {
            let x = match c {
                Corner::UpperLeft | Corner::LowerLeft => r.0 + pad,
                _ => r.2 - pad - w as f64,
            };
            let y = match c {
                Corner::UpperLeft | Corner::UpperRight => r.1 + pad,
                _ => r.3 - pad - h as f64,
            };
            (x.round() as i32, y.round() as i32)
        };
        let occ = self.occupied.borrow();
        let covered = |c: Corner| {
            let (x, y) = at(c);
            let (x, y) = (x as f64 - 3.0, y as f64 - 3.0);
            occ.iter()
                .filter(|p| {
                    p.0 >= x && p.0 <= x + w as f64 + 6.0 && p.1 >= y && p.1 <= y + h as f64 + 6.0
                })
                .count()
        };
        let best = prefer
            .iter()
            .copied()
            .min_by_key(|c| covered(*c))
            .unwrap_or(Corner::UpperRight);
        let pos = at(best);
        drop(occ);
        draw_legend(&self.screen, pos, entries)
    }
}

/// Builds a chart, draws its mesh and returns its panel.
pub(super) fn panel<'b>(
    area: &Canvas<'b>,
    x: Axis,
    y: Axis,
    caption: Option<&str>,
    desc: (&str, &str),
    grid: bool,
) -> Result<Panel<'b>> {
    let mut ch = chart(area, x, y, caption)?;
    mesh(&mut ch, desc.0, desc.1, grid)?;
    Ok(Panel::of(&ch))
}

/// How [`Panel::curve`] draws a curve (a line, solid or dashed, and
/// markers on its points) and the glyph its legend entry shows.
#[derive(Clone, Copy, Debug)]
pub(super) struct Look {
    colour: RGBColor,
    /// Line width, px, and the `(on, off)` px of a dashed line; `None`:
    /// no line.
    line: Option<(u32, Option<(f64, f64)>)>,
    /// Marker shape, radius (px) and fill; `None`: no markers.
    markers: Option<(Shape, i32, bool)>,
    glyph: Glyph,
}

impl Look {
    /// A solid line `width` px wide.
    pub(super) fn line(colour: RGBColor, width: u32) -> Self {
        Look {
            colour,
            line: Some((width, None)),
            markers: None,
            glyph: Glyph::Line(colour, width),
        }
    }

    /// A dashed line `width` px wide, dashes `on_off` px.
    pub(super) fn dashed(colour: RGBColor, width: u32, on_off: (f64, f64)) -> Self {
        Look {
            colour,
            line: Some((width, Some(on_off))),
            markers: None,
            glyph: Glyph::Dashed(colour, width),
        }
    }

    /// Markers alone, radius `r` px.
    pub(super) fn markers(colour: RGBColor, shape: Shape, r: i32, filled: bool) -> Self {
        Look {
            colour,
            line: None,
            markers: Some((shape, r, filled)),
            glyph: Glyph::Marker(colour, shape, filled),
        }
    }

    /// Markers on the line's points too, drawn over it: the legend of a
    /// solid line shows one on the line, that of a dashed line the dashes.
    pub(super) fn with_markers(self, shape: Shape, r: i32, filled: bool) -> Self {
        let glyph = match self.glyph {
            Glyph::Line(c, w) => Glyph::LineMarker(c, w, shape),
            g => g,
        };
        Look {
            markers: Some((shape, r, filled)),
            glyph,
            ..self
        }
    }

    /// The legend shows `glyph` instead (a thin line listed as a thicker
    /// one, to be seen).
    pub(super) fn shown_as(self, glyph: Glyph) -> Self {
        Look { glyph, ..self }
    }
}

impl Panel<'_> {
    /// Draws the curve through `pts` as `look` (the line, then the
    /// markers) and returns its legend entry ([`entry`]): finite where any
    /// point is.
    pub(super) fn curve(&self, label: &str, pts: &[(f64, f64)], look: Look) -> Result<Entry> {
        let finite = pts.iter().any(|q| q.0.is_finite() && q.1.is_finite());
        let visible = match look.line {
            Some((width, None)) => self.line(pts.iter().copied(), look.colour, width)?,
            Some((width, Some(on_off))) => {
                self.dashed(pts.iter().copied(), look.colour, width, on_off)?
            }
            None => false,
        };
        let marked = match look.markers {
            Some((shape, r, filled)) => {
                self.markers(pts.iter().copied(), shape, look.colour, r, filled)?
            }
            None => false,
        };
        Ok(entry(label, finite, visible || marked, look.glyph))
    }
}

/// The legend entry of something that may not be drawn: `label` with
/// `glyph` where it is visible; otherwise no glyph, and the label says why
/// ([`drawn_label`]).
pub(super) fn entry(label: &str, finite: bool, visible: bool, glyph: Glyph) -> Entry {
    let glyph = if visible { glyph } else { Glyph::None };
    Entry::new(drawn_label(label, finite, visible), glyph)
}

/// Legend text of a curve that may not be drawn: it says so.
fn drawn_label(label: &str, finite: bool, visible: bool) -> String {
    if !finite {
        format!("{label}: not finite, not drawn")
    } else if !visible {
        format!("{label}: outside the plotted range")
    } else {
        label.to_string()
    }
}

/// Fills the pixel rectangle between corners `a` and `b`, clipped to the
/// panel; nothing where a corner is not finite.
pub(super) fn cell(pan: &Panel, a: (f64, f64), b: (f64, f64), colour: RGBColor) -> Result<()> {
    if !(a.0.is_finite() && a.1.is_finite() && b.0.is_finite() && b.1.is_finite()) {
        return Ok(());
    }
    let r = pan.rect;
    let (x0, x1) = (a.0.min(b.0).max(r.0), a.0.max(b.0).min(r.2 + 1.0));
    let (y0, y1) = (a.1.min(b.1).max(r.1), a.1.max(b.1).min(r.3 + 1.0));
    if x1 <= x0 || y1 <= y0 {
        return Ok(());
    }
    let (x0, x1) = (
        x0.round() as i32,
        (x1.round() as i32).max(x0.round() as i32 + 1),
    );
    let (y0, y1) = (
        y0.round() as i32,
        (y1.round() as i32).max(y0.round() as i32 + 1),
    );
    // The bitmap backend fills up to its bottom-right corner, exclusive:
    // neighbouring cells share edges without gaps or overlaps.
    pan.screen
        .draw(&Rectangle::new([(x0, y0), (x1, y1)], colour.filled()))
        .map_err(err)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clipping_keeps_what_is_inside() {
        let r = (0.0, 0.0, 10.0, 10.0);
        assert_eq!(
            clip_segment((1.0, 1.0), (2.0, 2.0), r),
            Some(((1.0, 1.0), (2.0, 2.0)))
        );
        assert_eq!(
            clip_segment((-5.0, 5.0), (5.0, 5.0), r),
            Some(((0.0, 5.0), (5.0, 5.0)))
        );
        assert_eq!(clip_segment((-5.0, -5.0), (-1.0, 20.0), r), None);
    }
}
