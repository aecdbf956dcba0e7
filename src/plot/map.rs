//! Maps: [`heatmap`] (cells centred on their samples, linear or
//! logarithmic axes, marked lines and points) with its colour bar, which
//! the space–time maps share, and the [`Decimated`] images of streamed
//! maps.

use super::axis::{finite_range, sane_range, sane_range_or_unit};
use super::canvas::{canvas, err, finish, font, title, Canvas};
use super::panel::{cell, panel, Panel};
use super::{style, Axis};
use anyhow::Result;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// A heatmap: `values[row][col]`, rows along y (bottom to top), columns
/// along x, with a colour bar.
#[derive(Default)]
pub struct Heatmap<'a> {
    /// Title.
    pub title: String,
    /// x axis label, with unit.
    pub x_label: String,
    /// y axis label, with unit.
    pub y_label: String,
    /// Colour bar label, with unit.
    pub z_label: String,
    /// x range covered by the columns, edge to edge (equal cells; equal in
    /// log on logarithmic axes). Ignored where `x_centres` is given.
    pub x_range: (f64, f64),
    /// y range covered by the rows, edge to edge. Ignored where
    /// `y_centres` is given.
    pub y_range: (f64, f64),
    /// The x of each column's centre (one per column): cells are centred
    /// on their samples, edges half-way between (geometrically on
    /// logarithmic axes). Empty: `x_range`.
    pub x_centres: Vec<f64>,
    /// The y of each row's centre (one per row). Empty: `y_range`.
    pub y_centres: Vec<f64>,
    /// Cell values; NaN cells are left white; −∞ (and values ≤ 0 with
    /// `z_log`) take the lowest colour.
    pub values: &'a [Vec<f64>],
    /// Colour range; `None`: the finite data range.
    pub z_range: Option<(f64, f64)>,
    /// Colours by log10 of the values, with a logarithmic colour bar
    /// (values and `z_range` in their own unit, not in log).
    pub z_log: bool,
    /// Horizontal marker lines `(y, label)`, dashed white.
    pub hlines: Vec<(f64, String)>,
    /// Marked points `(x, y, label)`: a white cross.
    pub points: Vec<(f64, f64, String)>,
    /// Logarithmic x and y axes (for grids of truncations).
    pub log_axes: bool,
    /// Tick step of the x axis (e.g. 45 for degrees); `None`: chosen.
    pub x_step: Option<f64>,
}

/// Cell edges: `n` equal cells over `range` (equal in log on logarithmic
/// axes), or cells centred on `centres` (when there is one per cell).
fn cell_edges(range: (f64, f64), centres: &[f64], n: usize, log: bool) -> Vec<f64> {
    let fwd = |v: f64| if log { v.ln() } else { v };
    let back = |v: f64| if log { v.exp() } else { v };
    let c: Vec<f64> = centres.iter().map(|v| fwd(*v)).collect();
    if n > 0 && c.len() == n && c.iter().all(|v| v.is_finite()) {
        if n == 1 {
            let h = if log || c[0] == 0.0 {
                0.5
            } else {
                0.05 * c[0].abs()
            };
            return vec![back(c[0] - h), back(c[0] + h)];
        }
        let mut e = vec![back(c[0] - 0.5 * (c[1] - c[0]))];
        e.extend(c.windows(2).map(|w| back(0.5 * (w[0] + w[1]))));
        e.push(back(c[n - 1] + 0.5 * (c[n - 1] - c[n - 2])));
        return e;
    }
    let (a, b) = if log {
        let (a, b) = Axis::log(range.0, range.1).bounds();
        (a.ln(), b.ln())
    } else {
        sane_range(range.0, range.1)
    };
    // Keep the given orientation of a sane range.
    let (a, b) = if range.0 > range.1 { (b, a) } else { (a, b) };
    (0..=n)
        .map(|i| back(a + (b - a) * i as f64 / n.max(1) as f64))
        .collect()
}

/// Draws a heatmap with a colour bar.
pub fn heatmap(path: &Path, h: &Heatmap) -> Result<()> {
    let root = canvas(path, style::HEATMAP_PX)?;
    let (w, _) = root.dim_in_pixel();
    let (main, bar) = root.split_horizontally(w - style::COLOUR_BAR_PX);
    let rows = h.values.len().max(1);
    let cols = h.values.iter().map(|r| r.len()).max().unwrap_or(0).max(1);
    let ex = cell_edges(h.x_range, &h.x_centres, cols, h.log_axes);
    let ey = cell_edges(h.y_range, &h.y_centres, rows, h.log_axes);
    let (x0, x1) = (ex[0].min(ex[cols]), ex[0].max(ex[cols]));
    let (y0, y1) = (ey[0].min(ey[rows]), ey[0].max(ey[rows]));
    let (xa, ya) = if h.log_axes {
        (Axis::log(x0, x1), Axis::log(y0, y1))
    } else {
        (
            match h.x_step {
                Some(s) => Axis::with_step(x0, x1, s),
                None => Axis::linear(x0, x1, 11),
            },
            Axis::linear(y0, y1, 11),
        )
    };
    let zval = |v: f64| if h.z_log { v.log10() } else { v };
    let z = match h.z_range {
        Some((a, b)) => sane_range(zval(a), zval(b)),
        None => sane_range_or_unit(finite_range(h.values.iter().flatten().map(|v| zval(*v)))),
    };
    let body = title(&main, &h.title, style::PANEL_TITLE_PX + 2)?;
    let pan = panel(&body, xa, ya, None, (&h.x_label, &h.y_label), false)?;
    let span = z.1 - z.0;
    for (r, row) in h.values.iter().enumerate() {
        for (c, v) in row.iter().enumerate() {
            if v.is_nan() {
                continue;
            }
            // A zero mobility (−∞ dB, at a node such as the tread edges)
            // takes the lowest colour; only NaN is left blank.
            let t = (zval(*v) - z.0) / span;
            let t = if t.is_nan() { 0.0 } else { t };
            let a = pan.pixel((ex[c], ey[r]));
            let b = pan.pixel((ex[c + 1], ey[r + 1]));
            cell(&pan, a, b, style::viridis(t))?;
        }
    }
    for (y, label) in &h.hlines {
        if pan.hline(*y, WHITE, 2, (10.0, 6.0))? {
            let q = pan.pixel((pan.x.bounds().1, *y));
            pan.screen
                .draw(&Text::new(
                    label.clone(),
                    (q.0 as i32 - 10, q.1 as i32 - 4),
                    font(style::NOTE_PX + 1)
                        .color(&WHITE)
                        .pos(Pos::new(HPos::Right, VPos::Bottom)),
                ))
                .map_err(err)?;
        }
    }
    for (x, y, label) in &h.points {
        let q = pan.pixel((*x, *y));
        if q.0.is_finite() && q.1.is_finite() && pan.inside(q) {
            let (px, py) = (q.0.round() as i32, q.1.round() as i32);
            for (c, wd) in [(BLACK, 4), (WHITE, 2)] {
                for d in [[(-7, -7), (7, 7)], [(-7, 7), (7, -7)]] {
                    pan.screen
                        .draw(&PathElement::new(
                            vec![(px + d[0].0, py + d[0].1), (px + d[1].0, py + d[1].1)],
                            c.stroke_width(wd),
                        ))
                        .map_err(err)?;
                }
            }
            // The label on a white box, right of the mark (left of it near
            // the right edge), above it (below it near the top).
            let st = font(style::NOTE_PX + 1);
            let (tw, th) = pan.screen.estimate_text_size(label, &st).map_err(err)?;
            let (tw, th) = (tw as i32 + 8, th as i32 + 6);
            let bx = if q.0 < pan.rect.2 - 40.0 - tw as f64 {
                px + 12
            } else {
                px - 12 - tw
            };
            let by = if q.1 > pan.rect.1 + 40.0 + th as f64 {
                py - 12 - th
            } else {
                py + 12
            };
            pan.screen
                .draw(&Rectangle::new(
                    [(bx, by), (bx + tw, by + th)],
                    WHITE.mix(0.9).filled(),
                ))
                .map_err(err)?;
            pan.screen
                .draw(&Text::new(
                    label.clone(),
                    (bx + 4, by + th / 2),
                    st.pos(Pos::new(HPos::Left, VPos::Center)),
                ))
                .map_err(err)?;
        }
    }
    let za = if h.z_log {
        Axis::log(10f64.powf(z.0), 10f64.powf(z.1))
    } else {
        Axis::linear(z.0, z.1, 9)
    };
    colour_bar(&bar, pan.rect, &za, &h.z_label, style::viridis)?;
    finish(&root, path)
}

/// A colour bar in `bar`, aligned with a panel whose plotting area is
/// `rect`: the axis `za` on its right, described by `desc`, and the colours
/// `colour(t)` for `t` from 0 (bottom) to 1 (top).
pub(super) fn colour_bar(
    bar: &Canvas,
    rect: (f64, f64, f64, f64),
    za: &Axis,
    desc: &str,
    colour: impl Fn(f64) -> RGBColor,
) -> Result<()> {
    let (_, bh) = bar.dim_in_pixel();
    let bar = bar.margin(
        (rect.1 as i32 - 5).max(0),
        (bh as i32 - rect.3 as i32 - 5).max(0),
        10,
        0,
    );
    let mut cb = ChartBuilder::on(&bar)
        .margin_top(5)
        .margin_bottom(5)
        .margin_right(5)
        .y_label_area_size(0)
        .right_y_label_area_size(style::COLOUR_BAR_PX - 50)
        .build_cartesian_2d(Axis::linear(0.0, 1.0, 2), za.clone())
        .map_err(err)?;
    {
        let fy = |v: &f64| za.label(*v);
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .set_tick_mark_size(LabelAreaPosition::Right, 6)
            .y_labels(za.ticks().len().max(1))
            .y_label_formatter(&fy)
            .y_desc(desc)
            .label_style(font(style::TICK_PX - 2))
            .axis_desc_style(font(style::AXIS_PX - 2))
            .draw()
            .map_err(err)?;
    }
    let cpan = Panel::of(&cb);
    let n = 200;
    for i in 0..n {
        let (t0, t1) = (i as f64 / n as f64, (i + 1) as f64 / n as f64);
        let ya = cpan.py.0 + t0 * (cpan.py.1 - cpan.py.0);
        let yb = cpan.py.0 + t1 * (cpan.py.1 - cpan.py.0);
        cell(
            &cpan,
            (cpan.px.0, ya),
            (cpan.px.1 + 1.0, yb),
            colour((i as f64 + 0.5) / n as f64),
        )?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------
// Decimated images for streamed maps

/// A decimated image of at most `rows × cols` cells (values already in the
/// plotted unit), filled row by row as a map streams past: bin `b` of
/// `bins` lands in row `b · rows / bins`, the first bin of each row wins;
/// column `c` of a row of `w` values takes value `c · w / cols`.
pub struct Decimated {
    rows: usize,
    cols: usize,
    bins: usize,
    /// Cell values, NaN where no bin landed.
    pub values: Vec<Vec<f64>>,
}

impl Decimated {
    /// An image for `bins` rows of `width` values, at most `max_cells`
    /// (rows, columns).
    pub fn new(bins: usize, width: usize, max_cells: (usize, usize)) -> Self {
        let rows = bins.min(max_cells.0).max(1);
        let cols = width.min(max_cells.1).max(1);
        Self {
            rows,
            cols,
            bins,
            values: vec![vec![f64::NAN; cols]; rows],
        }
    }

    /// Offers bin `b`'s row `v`.
    pub fn offer(&mut self, b: usize, v: &[f64]) {
        let bins = self.bins.max(1);
        let r = b * self.rows / bins;
        if v.is_empty() || r >= self.rows || (b > 0 && (b - 1) * self.rows / bins == r) {
            return;
        }
        let w = v.len();
        for c in 0..self.cols {
            self.values[r][c] = v[c * w / self.cols];
        }
    }

    /// The bin shown in row `r` (the first that lands in it).
    pub fn row_bin(&self, r: usize) -> usize {
        (r * self.bins.max(1)).div_ceil(self.rows)
    }

    /// The index, in a row of `width` values, shown in column `c`.
    pub fn col_index(&self, c: usize, width: usize) -> usize {
        c * width / self.cols
    }

    /// The largest finite value (the top of a colour window).
    pub fn finite_max(&self) -> f64 {
        finite_max(&self.values)
    }
}

/// The largest finite value of an image; 0 when none is finite (an image
/// of zeros: −∞ dB everywhere).
pub fn finite_max(values: &[Vec<f64>]) -> f64 {
    let m = values
        .iter()
        .flatten()
        .copied()
        .filter(|v| v.is_finite())
        .fold(f64::NEG_INFINITY, f64::max);
    if m.is_finite() {
        m
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::testing::{out_dir, png_ok};

    #[test]
    fn degenerate_pictures_draw() {
        let (_keep, dir) = out_dir();
        let nan = f64::NAN;
        let ninf = f64::NEG_INFINITY;
        let images: Vec<(&str, Vec<Vec<f64>>, bool)> = vec![
            ("zeros", vec![vec![0.0; 5]; 4], false),
            ("constant", vec![vec![-42.0; 3]; 3], false),
            ("minus-inf", vec![vec![ninf; 4]; 2], false),
            ("one-row", vec![vec![1.0, 2.0, 3.0]], false),
            ("one-column", vec![vec![1.0], vec![2.0]], false),
            ("one-cell-log", vec![vec![0.3]], true),
            ("nan", vec![vec![nan; 3]; 3], false),
            (
                "mixed",
                vec![vec![nan, ninf, 1.0], vec![f64::INFINITY, 0.0, -1.0]],
                true,
            ),
            ("empty", vec![], false),
        ];
        for (name, v, log) in &images {
            let path = dir.join(format!("{name}.png"));
            heatmap(
                &path,
                &Heatmap {
                    title: name.to_string(),
                    x_label: "x (m)".into(),
                    y_label: "y (m)".into(),
                    z_label: "z (1)".into(),
                    x_range: (0.0, if *log { 4000.0 } else { 1.0 }),
                    y_range: (if *log { 1.0 } else { 0.0 }, 1.0),
                    x_centres: if *log && v.len() == 1 {
                        vec![4001.0]
                    } else {
                        vec![]
                    },
                    y_centres: if *log && v.len() == 1 {
                        vec![200.0]
                    } else {
                        vec![]
                    },
                    values: v,
                    z_range: None,
                    z_log: *log,
                    hlines: vec![(0.5, "a line".into()), (nan, "none".into())],
                    points: vec![(0.5, 0.5, "force".into()), (nan, 1.0, "x".into())],
                    log_axes: *log,
                    x_step: None,
                },
            )
            .unwrap_or_else(|e| panic!("{name}: {e}"));
            png_ok(&path);
        }
        // Ranges that are empty or not finite.
        let path = dir.join("bad-range.png");
        heatmap(
            &path,
            &Heatmap {
                x_range: (1.0, 1.0),
                y_range: (nan, nan),
                values: &images[0].1,
                z_range: Some((nan, nan)),
                ..Default::default()
            },
        )
        .unwrap();
        png_ok(&path);
    }
}
