//! Pictures (plotters, PNG), drawn with an embedded DejaVu font so that they
//! work on a machine without system fonts. Axes always carry units.

use anyhow::{anyhow, Result};
use num_complex::Complex64;
use plotters::coord::Shift;
use plotters::prelude::*;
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

fn err<E: std::fmt::Display>(e: E) -> anyhow::Error {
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

/// Line colours, one per series.
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

/// One curve of a frequency-response plot.
pub struct Series<'a> {
    /// Legend text.
    pub label: String,
    /// Frequencies, Hz.
    pub freqs_hz: &'a [f64],
    /// Mobility, m/(N s).
    pub y: &'a [Complex64],
}

/// A horizontal or frequency-dependent reference level, magnitude only.
pub struct Reference<'a> {
    /// Legend text.
    pub label: String,
    /// `(freq_hz, |Y| in m/(N s))` points.
    pub points: &'a [(f64, f64)],
}

fn range(vals: impl Iterator<Item = f64>) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-12 {
        return (lo - 1.0, hi + 1.0);
    }
    (lo, hi)
}

/// Magnitude (dB re 1 m/(N s)) and phase (degrees) against frequency (Hz),
/// every series, with reference levels on the magnitude panel.
pub fn frf(path: &Path, title: &str, series: &[Series], refs: &[Reference]) -> Result<()> {
    register_fonts();
    let root = BitMapBackend::new(path, (1200, 900)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(title, ("sans-serif", 26)).map_err(err)?;
    let (top, bottom) = root.split_vertically(560);
    let (f_lo, f_hi) = range(series.iter().flat_map(|s| s.freqs_hz.iter().copied()));
    let db = |y: Complex64| 20.0 * y.norm().log10();
    let (db_lo, db_hi) = range(
        series
            .iter()
            .flat_map(|s| s.y.iter().map(|y| db(*y)))
            .chain(
                refs.iter()
                    .flat_map(|r| r.points.iter().map(|p| 20.0 * p.1.log10())),
            ),
    );
    let (db_lo, db_hi) = (db_lo.max(db_hi - 80.0) - 2.0, db_hi + 3.0);
    {
        let mut chart = ChartBuilder::on(&top)
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(f_lo..f_hi, db_lo..db_hi)
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("frequency (Hz)")
            .y_desc("|Y| (dB re 1 m/(N s))")
            .label_style(("sans-serif", 16))
            .axis_desc_style(("sans-serif", 18))
            .draw()
            .map_err(err)?;
        for (i, s) in series.iter().enumerate() {
            let c = PALETTE[i % PALETTE.len()];
            chart
                .draw_series(LineSeries::new(
                    s.freqs_hz
                        .iter()
                        .zip(s.y)
                        .filter(|(_, y)| y.norm() > 0.0)
                        .map(|(f, y)| (*f, db(*y))),
                    c.stroke_width(2),
                ))
                .map_err(err)?
                .label(s.label.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
        }
        for (i, r) in refs.iter().enumerate() {
            let c = PALETTE[(series.len() + i) % PALETTE.len()];
            chart
                .draw_series(DashedLineSeries::new(
                    r.points.iter().map(|p| (p.0, 20.0 * p.1.log10())),
                    8,
                    5,
                    c.stroke_width(2),
                ))
                .map_err(err)?
                .label(r.label.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 15))
            .position(SeriesLabelPosition::LowerRight)
            .draw()
            .map_err(err)?;
    }
    let mut chart = ChartBuilder::on(&bottom)
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(80)
        .build_cartesian_2d(f_lo..f_hi, -180.0..180.0)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("frequency (Hz)")
        .y_desc("phase of Y (degrees)")
        .y_labels(9)
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .draw()
        .map_err(err)?;
    for (i, s) in series.iter().enumerate() {
        let c = PALETTE[i % PALETTE.len()];
        chart
            .draw_series(LineSeries::new(
                s.freqs_hz
                    .iter()
                    .zip(s.y)
                    .filter(|(_, y)| y.norm() > 0.0)
                    .map(|(f, y)| (*f, y.im.atan2(y.re).to_degrees())),
                c.stroke_width(1),
            ))
            .map_err(err)?;
    }
    root.present().map_err(|e| write_err(path, e))?;
    Ok(())
}

/// A ring mode shape for the picture: wavenumber n, radial and tangential
/// amplitudes.
pub struct RingShape {
    /// Title of the panel.
    pub title: String,
    /// Wavenumber n.
    pub n: usize,
    /// Radial amplitude W (real, normalised).
    pub w: f64,
    /// Tangential amplitude V (real, same normalisation).
    pub v: f64,
}

/// A plate mode shape for the picture.
pub struct PlateShape {
    /// Title of the panel.
    pub title: String,
    /// Circumferential wavenumber k_m, rad/m.
    pub km: f64,
    /// Transverse wavenumber k_n, rad/m.
    pub kn: f64,
}

/// A diverging colour for `t ∈ [−1, 1]` (blue, white, red).
pub fn diverging(t: f64) -> RGBColor {
    let t = t.clamp(-1.0, 1.0);
    let (r, g, b) = if t >= 0.0 {
        (1.0, 1.0 - t, 1.0 - t)
    } else {
        (1.0 + t, 1.0 + t, 1.0)
    };
    RGBColor((r * 255.0) as u8, (g * 255.0) as u8, (b * 255.0) as u8)
}

fn ring_panel(area: &DrawingArea<BitMapBackend, Shift>, s: &RingShape, a_m: f64) -> Result<()> {
    let lim = 1.45 * a_m;
    let mut chart = ChartBuilder::on(area)
        .caption(&s.title, ("sans-serif", 16))
        .margin(8)
        .build_cartesian_2d(-lim..lim, -lim..lim)
        .map_err(err)?;
    let n_pts = 361;
    let circle: Vec<(f64, f64)> = (0..n_pts)
        .map(|i| {
            let t = 2.0 * std::f64::consts::PI * i as f64 / (n_pts - 1) as f64;
            (a_m * t.cos(), a_m * t.sin())
        })
        .collect();
    chart
        .draw_series(LineSeries::new(
            circle,
            RGBColor(160, 160, 160).stroke_width(1),
        ))
        .map_err(err)?;
    let amp = s.w.abs().max(s.v.abs()).max(1e-30);
    let scale = 0.3 * a_m / amp;
    let nf = s.n as f64;
    let shape: Vec<(f64, f64)> = (0..n_pts)
        .map(|i| {
            let t = 2.0 * std::f64::consts::PI * i as f64 / (n_pts - 1) as f64;
            let r = a_m + scale * s.w * (nf * t).cos();
            let th = t + scale * s.v * (nf * t).sin() / a_m;
            (r * th.cos(), r * th.sin())
        })
        .collect();
    chart
        .draw_series(LineSeries::new(shape, PALETTE[0].stroke_width(3)))
        .map_err(err)?;
    Ok(())
}

fn plate_panel(
    area: &DrawingArea<BitMapBackend, Shift>,
    s: &PlateShape,
    lx_m: f64,
    ly_m: f64,
) -> Result<()> {
    let mut chart = ChartBuilder::on(area)
        .caption(&s.title, ("sans-serif", 16))
        .margin(8)
        .x_label_area_size(30)
        .y_label_area_size(45)
        .build_cartesian_2d(0.0..lx_m, 0.0..ly_m)
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("x (m)")
        .y_desc("y (m)")
        .x_labels(4)
        .y_labels(3)
        .label_style(("sans-serif", 12))
        .axis_desc_style(("sans-serif", 13))
        .draw()
        .map_err(err)?;
    let (nx, ny) = (160, 24);
    let (dx, dy) = (lx_m / nx as f64, ly_m / ny as f64);
    chart
        .draw_series((0..nx).flat_map(|i| {
            (0..ny).map(move |j| {
                let (x, y) = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dy);
                let v = (s.km * x).cos() * (s.kn * y).sin();
                Rectangle::new(
                    [
                        (i as f64 * dx, j as f64 * dy),
                        ((i + 1) as f64 * dx, (j + 1) as f64 * dy),
                    ],
                    diverging(v).filled(),
                )
            })
        }))
        .map_err(err)?;
    Ok(())
}

/// The first ring and plate mode shapes: one row of ring panels, then plate
/// panels below (the analogue of the source's Figure 3).
pub fn mode_shapes(
    path: &Path,
    ring: &[RingShape],
    a_m: f64,
    plate: &[PlateShape],
    lx_m: f64,
    ly_m: f64,
) -> Result<()> {
    register_fonts();
    let root = BitMapBackend::new(path, (1500, 1000)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let root = root
        .titled(
            "Mode shapes: ring (radial + tangential, deformed) and plate (cos k_m x sin k_n y)",
            ("sans-serif", 22),
        )
        .map_err(err)?;
    let (top, bottom) = root.split_vertically(320);
    let cols = ring.len().max(1);
    for (area, s) in top.split_evenly((1, cols)).iter().zip(ring) {
        ring_panel(area, s, a_m)?;
    }
    let rows = plate.len().div_ceil(2).max(1);
    for (area, s) in bottom.split_evenly((rows, 2)).iter().zip(plate) {
        plate_panel(area, s, lx_m, ly_m)?;
    }
    root.present().map_err(|e| write_err(path, e))?;
    Ok(())
}

/// One error curve against frequency.
pub struct ErrorCurve<'a> {
    /// Legend text.
    pub label: String,
    /// Frequencies, Hz.
    pub freqs_hz: &'a [f64],
    /// Errors, dimensionless.
    pub values: &'a [f64],
}

/// Errors against frequency on a logarithmic axis, with the tolerance as a
/// dashed line.
pub fn errors(path: &Path, title: &str, curves: &[ErrorCurve], tolerance: f64) -> Result<()> {
    register_fonts();
    let root = BitMapBackend::new(path, (1200, 700)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (f_lo, f_hi) = range(curves.iter().flat_map(|c| c.freqs_hz.iter().copied()));
    let floor = 1e-18;
    let (lo, hi) = range(
        curves
            .iter()
            .flat_map(|c| c.values.iter().copied().filter(|v| *v > floor))
            .chain([tolerance]),
    );
    let (lo, hi) = (lo.max(floor) / 3.0, hi * 3.0);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(90)
        .build_cartesian_2d(f_lo..f_hi, (lo..hi).log_scale())
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("frequency (Hz)")
        .y_desc("error (1)")
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .draw()
        .map_err(err)?;
    for (i, c) in curves.iter().enumerate() {
        let col = PALETTE[i % PALETTE.len()];
        chart
            .draw_series(LineSeries::new(
                c.freqs_hz
                    .iter()
                    .zip(c.values)
                    .map(|(f, v)| (*f, v.max(lo))),
                col.stroke_width(1),
            ))
            .map_err(err)?
            .label(c.label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2)));
    }
    chart
        .draw_series(DashedLineSeries::new(
            [(f_lo, tolerance), (f_hi, tolerance)],
            8,
            5,
            BLACK.stroke_width(2),
        ))
        .map_err(err)?
        .label(format!("tolerance {tolerance:e} (condition-normalised)"))
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 14))
        .position(SeriesLabelPosition::UpperRight)
        .draw()
        .map_err(err)?;
    root.present().map_err(|e| write_err(path, e))?;
    Ok(())
}

/// A heatmap: `values[row][col]`, rows along y (bottom to top), columns
/// along x, with a colour bar.
pub struct Heatmap<'a> {
    /// Title.
    pub title: String,
    /// x axis label, with unit.
    pub x_label: String,
    /// y axis label, with unit.
    pub y_label: String,
    /// Colour bar label, with unit.
    pub z_label: String,
    /// x range covered by the columns.
    pub x_range: (f64, f64),
    /// y range covered by the rows.
    pub y_range: (f64, f64),
    /// Cell values; NaN cells are left white.
    pub values: &'a [Vec<f64>],
    /// Colour range; `None`: the finite data range.
    pub z_range: Option<(f64, f64)>,
    /// Horizontal marker lines `(y, label)`.
    pub hlines: Vec<(f64, String)>,
    /// Logarithmic x and y axes (for grids of truncations).
    pub log_axes: bool,
}

fn viridis(t: f64) -> RGBColor {
    use plotters::style::colors::colormaps::ViridisRGB;
    ViridisRGB::get_color(t.clamp(0.0, 1.0) as f32)
}

fn draw_cells<DB: DrawingBackend, X, Y>(
    chart: &mut ChartContext<DB, Cartesian2d<X, Y>>,
    h: &Heatmap,
    edges_x: &[f64],
    edges_y: &[f64],
    z: (f64, f64),
) -> Result<()>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let span = (z.1 - z.0).max(1e-300);
    chart
        .draw_series(h.values.iter().enumerate().flat_map(|(r, row)| {
            row.iter()
                .enumerate()
                // A zero mobility (−∞ dB, at a node such as the tread
                // edges) takes the lowest colour; only NaN is left blank.
                .filter(|(_, v)| !v.is_nan())
                .map(move |(c, v)| {
                    Rectangle::new(
                        [(edges_x[c], edges_y[r]), (edges_x[c + 1], edges_y[r + 1])],
                        viridis((v.clamp(z.0, z.1) - z.0) / span).filled(),
                    )
                })
        }))
        .map_err(err)?;
    Ok(())
}

fn edges(range: (f64, f64), n: usize, log: bool) -> Vec<f64> {
    (0..=n)
        .map(|i| {
            let t = i as f64 / n.max(1) as f64;
            if log {
                range.0 * (range.1 / range.0).powf(t)
            } else {
                range.0 + t * (range.1 - range.0)
            }
        })
        .collect()
}

/// Draws a heatmap with a colour bar.
pub fn heatmap(path: &Path, h: &Heatmap) -> Result<()> {
    register_fonts();
    let root = BitMapBackend::new(path, (1200, 800)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let (main, bar) = root.split_horizontally(1060);
    let rows = h.values.len().max(1);
    let cols = h.values.first().map_or(1, |r| r.len()).max(1);
    let z = h
        .z_range
        .unwrap_or_else(|| range(h.values.iter().flatten().copied()));
    let ex = edges(h.x_range, cols, h.log_axes);
    let ey = edges(h.y_range, rows, h.log_axes);
    let mut builder = ChartBuilder::on(&main);
    builder
        .caption(&h.title, ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(80);
    if h.log_axes {
        let mut chart = builder
            .build_cartesian_2d(
                (h.x_range.0..h.x_range.1).log_scale(),
                (h.y_range.0..h.y_range.1).log_scale(),
            )
            .map_err(err)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(h.x_label.as_str())
            .y_desc(h.y_label.as_str())
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 17))
            .draw()
            .map_err(err)?;
        draw_cells(&mut chart, h, &ex, &ey, z)?;
    } else {
        let mut chart = builder
            .build_cartesian_2d(h.x_range.0..h.x_range.1, h.y_range.0..h.y_range.1)
            .map_err(err)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(h.x_label.as_str())
            .y_desc(h.y_label.as_str())
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 17))
            .draw()
            .map_err(err)?;
        draw_cells(&mut chart, h, &ex, &ey, z)?;
        for (y, label) in &h.hlines {
            chart
                .draw_series(DashedLineSeries::new(
                    [(h.x_range.0, *y), (h.x_range.1, *y)],
                    10,
                    6,
                    WHITE.stroke_width(2),
                ))
                .map_err(err)?;
            let x_text = h.x_range.0 + 0.6 * (h.x_range.1 - h.x_range.0);
            let y_text = *y + 0.035 * (h.y_range.1 - h.y_range.0);
            chart
                .draw_series(std::iter::once(Text::new(
                    label.clone(),
                    (x_text, y_text),
                    ("sans-serif", 16).into_font().color(&WHITE),
                )))
                .map_err(err)?;
        }
    }
    let mut cb = ChartBuilder::on(&bar)
        .margin_top(50)
        .margin_bottom(65)
        .margin_right(10)
        .y_label_area_size(0)
        .right_y_label_area_size(70)
        .build_cartesian_2d(0.0..1.0, z.0..z.1)
        .map_err(err)?;
    cb.configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(h.z_label.as_str())
        .label_style(("sans-serif", 14))
        .axis_desc_style(("sans-serif", 15))
        .draw()
        .map_err(err)?;
    let n = 200;
    cb.draw_series((0..n).map(|i| {
        let (a, b) = (
            z.0 + (z.1 - z.0) * i as f64 / n as f64,
            z.0 + (z.1 - z.0) * (i + 1) as f64 / n as f64,
        );
        Rectangle::new(
            [(0.0, a), (1.0, b)],
            viridis((i as f64 + 0.5) / n as f64).filled(),
        )
    }))
    .map_err(err)?;
    root.present().map_err(|e| write_err(path, e))?;
    Ok(())
}

/// One curve of a log-log plot.
pub struct LogCurve {
    /// Legend text.
    pub label: String,
    /// `(x, y)` points; those not positive and finite are skipped.
    pub points: Vec<(f64, f64)>,
    /// Colour index (curves of one family share it).
    pub color: usize,
    /// Dashed, without markers.
    pub dashed: bool,
}

/// Curves on log-log axes (truncation convergence).
pub fn loglog(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: &[LogCurve],
) -> Result<()> {
    register_fonts();
    let root = BitMapBackend::new(path, (1100, 750)).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    let pts = || {
        curves
            .iter()
            .flat_map(|c| c.points.iter())
            .filter(|p| p.0 > 0.0 && p.1 > 0.0 && p.1.is_finite())
    };
    let (x0, x1) = range(pts().map(|p| p.0));
    let (y0, y1) = range(pts().map(|p| p.1));
    let (x0, x1) = (x0.max(1e-300) / 1.2, x1 * 1.2);
    let (y0, y1) = (y0.max(1e-300) / 2.0, y1 * 2.0);
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(50)
        .y_label_area_size(90)
        .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .label_style(("sans-serif", 15))
        .axis_desc_style(("sans-serif", 17))
        .draw()
        .map_err(err)?;
    for c in curves {
        let col = Palette99::pick(c.color).to_rgba();
        let v: Vec<(f64, f64)> = c
            .points
            .iter()
            .copied()
            .filter(|p| p.0 > 0.0 && p.1 > 0.0 && p.1.is_finite())
            .collect();
        if c.dashed {
            chart
                .draw_series(DashedLineSeries::new(v, 7, 4, col.stroke_width(2)))
                .map_err(err)?
                .label(c.label.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 8, y)], col.stroke_width(2))
                });
        } else {
            chart
                .draw_series(LineSeries::new(v.clone(), col.stroke_width(2)))
                .map_err(err)?
                .label(c.label.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2))
                });
            chart
                .draw_series(v.iter().map(|p| Circle::new(*p, 3, col.filled())))
                .map_err(err)?;
        }
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 13))
        .position(SeriesLabelPosition::LowerLeft)
        .draw()
        .map_err(err)?;
    root.present().map_err(|e| write_err(path, e))?;
    Ok(())
}

/// A decimated image of at most `rows × cols` cells (values already in the
/// plotted unit), filled row by row as a map streams past: bin `b` of
/// `bins` lands in row `b · rows / bins`, the first bin of each row wins.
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
