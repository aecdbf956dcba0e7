//! Pictures (plotters, PNG), drawn with an embedded DejaVu font so that they
//! work on a machine without system fonts.
//!
//! Every picture follows the habits a reviewer of a vibration paper expects:
//! axes with units; ticks at round values, one precision per axis and no
//! spurious `.0`; decades on logarithmic axes; the last tick inside the
//! plotted range and its label never clipped; legends placed where they hide
//! no data; nothing listed in a legend that is not drawn. The styling (fonts,
//! sizes, colours, margins, image sizes, colour windows) lives in [`style`],
//! the ticks in [`Axis`], the mesh in one function; the drawing functions
//! only choose what to show.
//!
//! Data is clipped to the plotting area here (plotters does not clip), and
//! points that are not finite break a curve instead of being joined across.
//! Degenerate data (all-zero or constant images, −∞ dB cells, one row, one
//! column, NaN) draws a picture and never panics; a picture that cannot be
//! written is an error that names its file.

use anyhow::{anyhow, Result};
use num_complex::Complex64;
use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::cell::RefCell;
use std::ops::Range;
use std::path::Path;
use std::sync::Once;

mod profiles;
pub use profiles::{fit_profiles, ProfilePanel};

/// Chart styling, in one place: fonts, sizes, colours, margins, image sizes
/// and colour windows.
pub mod style {
    use plotters::style::RGBColor;

    /// Font family (the embedded DejaVu Sans, see [`super::register_fonts`]).
    pub const FONT: &str = "sans-serif";
    /// Picture title, px.
    pub const TITLE_PX: u32 = 24;
    /// Panel title, px.
    pub const PANEL_TITLE_PX: u32 = 18;
    /// Tick labels, px.
    pub const TICK_PX: u32 = 16;
    /// Axis descriptions, px.
    pub const AXIS_PX: u32 = 18;
    /// Legend text, px.
    pub const LEGEND_PX: u32 = 15;
    /// Notes written on a chart (cut-on labels), px.
    pub const NOTE_PX: u32 = 14;
    /// Margin around a chart, px.
    pub const MARGIN_PX: u32 = 15;
    /// Right margin of a chart: room for half of the last x tick label.
    pub const MARGIN_RIGHT_PX: u32 = 42;
    /// Height of the x tick-label area, px.
    pub const X_LABEL_AREA_PX: u32 = 52;
    /// Width of the y tick-label area, px.
    pub const Y_LABEL_AREA_PX: u32 = 92;
    /// Line width of model curves, px.
    pub const CURVE_PX: u32 = 2;

    /// The ring, in every picture whatever else is drawn.
    pub const RING: RGBColor = RGBColor(31, 119, 180);
    /// The plate, in every picture whatever else is drawn.
    pub const PLATE: RGBColor = RGBColor(214, 39, 40);
    /// Measured data.
    pub const MEASURED: RGBColor = RGBColor(0, 0, 0);
    /// Reference levels (infinite plate), dashed.
    pub const REFERENCES: [RGBColor; 3] = [
        RGBColor(44, 160, 44),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
    ];
    /// Marks (cut-on frequencies, tolerances).
    pub const MARK: RGBColor = RGBColor(80, 80, 80);
    /// Families of curves (truncations, error kinds): ten distinguishable
    /// colours (Tableau 10).
    pub const SERIES: [RGBColor; 10] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
        RGBColor(188, 189, 34),
        RGBColor(23, 190, 207),
    ];

    /// The colour of a model by its name (`ring`, `plate`), the same in
    /// every picture.
    pub fn model(name: &str) -> RGBColor {
        match name {
            "ring" => RING,
            "plate" => PLATE,
            _ => SERIES[7],
        }
    }

    /// Mobility against frequency, px.
    pub const FRF_PX: (u32, u32) = (1200, 900);
    /// Mobility against frequency with a coherence panel, px.
    pub const FRF_COHERENCE_PX: (u32, u32) = (1200, 1060);
    /// Mode shapes, px.
    pub const MODES_PX: (u32, u32) = (1500, 1000);
    /// Measured and model modes against order, px.
    pub const MODES_COMPARE_PX: (u32, u32) = (1200, 950);
    /// Width of an error picture and height of one of its panels, px.
    pub const ERRORS_PX: (u32, u32) = (1400, 430);
    /// Heatmaps, px.
    pub const HEATMAP_PX: (u32, u32) = (1200, 800);
    /// Width of a heatmap's colour bar area, px.
    pub const COLOUR_BAR_PX: u32 = 150;
    /// Log-log curves, px.
    pub const LOGLOG_PX: (u32, u32) = (1350, 800);
    /// Profile-likelihood pictures: width, and height of one row of
    /// panels, px.
    pub const PROFILES_PX: (u32, u32) = (1500, 330);

    /// Magnitude shown below the peak of a mobility plot, dB.
    pub const MAG_WINDOW_DB: f64 = 80.0;
    /// Colour window of line maps and dispersion pictures below their peak, dB.
    pub const LINE_WINDOW_DB: f64 = 60.0;
    /// Colour window of surface maps below their peak, dB.
    pub const SURFACE_WINDOW_DB: f64 = 50.0;
    /// Largest number of (rows, columns) a map picture holds.
    pub const IMAGE_CELLS: (usize, usize) = (700, 900);
}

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

// ---------------------------------------------------------------------------
// Ticks and axes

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
fn nice_step(span: f64, max_ticks: usize) -> f64 {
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
fn sane_range(lo: f64, hi: f64) -> (f64, f64) {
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

// ---------------------------------------------------------------------------
// Canvas, charts, mesh

type Canvas<'b> = DrawingArea<BitMapBackend<'b>, Shift>;
type Chart<'a, 'b> = ChartContext<'a, BitMapBackend<'b>, Cartesian2d<Axis, Axis>>;

fn font(px: u32) -> TextStyle<'static> {
    TextStyle::from((style::FONT, px))
}

fn canvas(path: &Path, size: (u32, u32)) -> Result<Canvas<'_>> {
    register_fonts();
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE).map_err(err)?;
    Ok(root)
}

fn finish(root: &Canvas, path: &Path) -> Result<()> {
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
fn title<'b>(area: &Canvas<'b>, text: &str, px: u32) -> Result<Canvas<'b>> {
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
fn chart<'a, 'b>(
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
fn mesh(chart: &mut Chart, x_desc: &str, y_desc: &str, grid: bool) -> Result<()> {
    let xa = chart.as_coord_spec().x_spec().clone();
    let ya = chart.as_coord_spec().y_spec().clone();
    let fx = |v: &f64| xa.label(*v);
    let fy = |v: &f64| ya.label(*v);
    let mut m = chart.configure_mesh();
    m.x_labels(xa.ticks.len().max(1))
        .y_labels(ya.ticks.len().max(1))
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .label_style(font(style::TICK_PX))
        .axis_desc_style(font(style::AXIS_PX))
        .bold_line_style(BLACK.mix(0.16))
        .light_line_style(BLACK.mix(0.05))
        .axis_style(BLACK);
    if !x_desc.is_empty() {
        m.x_desc(x_desc);
    }
    if !y_desc.is_empty() {
        m.y_desc(y_desc);
    }
    if !grid {
        m.disable_mesh();
    }
    m.draw().map_err(err)
}

// ---------------------------------------------------------------------------
// Drawing in pixels, clipped to the plotting area

/// Marker shapes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// ●
    Circle,
    /// ■
    Square,
    /// ▲
    Triangle,
    /// ◆
    Diamond,
}

/// Shapes that tell curves apart besides their colour.
const SHAPES: [Shape; 4] = [
    Shape::Circle,
    Shape::Square,
    Shape::Triangle,
    Shape::Diamond,
];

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
enum Glyph {
    Line(RGBColor, u32),
    Dashed(RGBColor, u32),
    Dotted(RGBColor, u32),
    Marker(RGBColor, Shape, bool),
    LineMarker(RGBColor, u32, Shape),
    /// Nothing: the curve is not drawn (the label says why).
    None,
}

struct Entry {
    label: String,
    glyph: Glyph,
}

impl Entry {
    fn new(label: impl Into<String>, glyph: Glyph) -> Self {
        Entry {
            label: label.into(),
            glyph,
        }
    }
}

const LEGEND_ROW_PX: i32 = style::LEGEND_PX as i32 + 8;
const LEGEND_GLYPH_PX: i32 = 34;

fn legend_size(area: &Canvas, entries: &[Entry]) -> Result<(i32, i32)> {
    let mut w = 0;
    for e in entries {
        let (tw, _) = area
            .estimate_text_size(&e.label, &font(style::LEGEND_PX))
            .map_err(err)?;
        w = w.max(tw as i32);
    }
    Ok((
        w + LEGEND_GLYPH_PX + 26,
        entries.len() as i32 * LEGEND_ROW_PX + 10,
    ))
}

fn draw_legend(screen: &Canvas, at: (i32, i32), entries: &[Entry]) -> Result<()> {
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
        let y = y0 + 5 + i as i32 * LEGEND_ROW_PX + LEGEND_ROW_PX / 2;
        let (gx0, gx1) = (x0 + 8, x0 + 8 + LEGEND_GLYPH_PX);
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

/// Where a legend goes inside a panel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Corner {
    UpperRight,
    UpperLeft,
    LowerRight,
    LowerLeft,
}

const CORNERS: [Corner; 4] = [
    Corner::UpperRight,
    Corner::LowerRight,
    Corner::UpperLeft,
    Corner::LowerLeft,
];

/// A chart's plotting area in pixels, for drawing data clipped to it, with
/// the pixels it has covered (for placing a legend where it hides nothing).
struct Panel<'b> {
    screen: Canvas<'b>,
    x: Axis,
    y: Axis,
    /// Pixel x of `x.lo` and `x.hi`; pixel y of `y.lo` and `y.hi`.
    px: (f64, f64),
    py: (f64, f64),
    /// `(x0, y0, x1, y1)`, pixels.
    rect: (f64, f64, f64, f64),
    occupied: RefCell<Vec<(f64, f64)>>,
}

impl<'b> Panel<'b> {
    fn of(chart: &Chart<'_, 'b>) -> Self {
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

    fn pixel(&self, p: (f64, f64)) -> (f64, f64) {
        let (tx, ty) = (self.x.frac(p.0), self.y.frac(p.1));
        (
            self.px.0 + tx * (self.px.1 - self.px.0),
            self.py.0 + ty * (self.py.1 - self.py.0),
        )
    }

    fn inside(&self, q: (f64, f64)) -> bool {
        let r = self.rect;
        q.0 >= r.0 && q.0 <= r.2 && q.1 >= r.1 && q.1 <= r.3
    }

    /// The visible pieces of a polyline, in pixels: broken where a point is
    /// not finite (or not positive on a logarithmic axis), clipped to the
    /// plotting area.
    fn pieces(&self, pts: impl IntoIterator<Item = (f64, f64)>) -> Vec<Vec<(f64, f64)>> {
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

    fn stroke(&self, pieces: &[Vec<(f64, f64)>], st: ShapeStyle) -> Result<()> {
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
    fn line(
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
    fn dashed(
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
    fn markers(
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
    fn vline(&self, x: f64, colour: RGBColor, on_off: (f64, f64)) -> Result<bool> {
        let (lo, hi) = self.y.bounds();
        self.dashed([(x, lo), (x, hi)], colour, 1, on_off)
    }

    /// A horizontal line across the panel at `y`.
    fn hline(&self, y: f64, colour: RGBColor, width: u32, on_off: (f64, f64)) -> Result<bool> {
        let (lo, hi) = self.x.bounds();
        self.dashed([(lo, y), (hi, y)], colour, width, on_off)
    }

    /// Text at pixel `at`, counted as occupied.
    fn text(&self, text: &str, at: (i32, i32), st: TextStyle, rotated: bool) -> Result<()> {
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
    fn legend(&self, entries: &[Entry], prefer: &[Corner]) -> Result<()> {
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
fn panel<'a, 'b>(
    area: &'a Canvas<'b>,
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

fn finite_range(vals: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in vals.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    (lo <= hi).then_some((lo, hi))
}

fn positive_range(vals: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    finite_range(vals.filter(|v| *v > 0.0))
}

/// The magnitude axis of a mobility picture, dB: whole tens around the
/// finite levels, at most `style::MAG_WINDOW_DB` below the highest.
fn db_window(levels: impl Iterator<Item = f64>) -> (f64, f64) {
    match finite_range(levels) {
        Some((lo, hi)) => (
            ((lo.max(hi - style::MAG_WINDOW_DB) - 2.0) / 10.0).floor() * 10.0,
            ((hi + 2.0) / 10.0).ceil() * 10.0,
        ),
        None => (-100.0, 0.0),
    }
}

/// Level in dB re 1 m/(N s) (one home: [`crate::modal::level_db`]).
fn db(y: Complex64) -> f64 {
    crate::modal::level_db(y)
}

// ---------------------------------------------------------------------------
// Mobility against frequency

/// One model curve of a frequency-response plot.
pub struct Series<'a> {
    /// Legend text.
    pub label: String,
    /// Colour: [`style::model`] of the model's name, so that a model keeps
    /// its colour whatever else is drawn.
    pub colour: RGBColor,
    /// Frequencies, Hz.
    pub freqs_hz: &'a [f64],
    /// Mobility, m/(N s).
    pub y: &'a [Complex64],
}

/// A horizontal or frequency-dependent reference level, magnitude only,
/// drawn dashed in the colours of [`style::REFERENCES`].
pub struct Reference<'a> {
    /// Legend text.
    pub label: String,
    /// `(freq_hz, |Y| in m/(N s))` points.
    pub points: &'a [(f64, f64)],
}

/// A frequency marked by a dashed vertical line in every panel, with its
/// label written along it (a cut-on frequency).
pub struct CutOn {
    /// Frequency, Hz.
    pub freq_hz: f64,
    /// Label, e.g. `n = 2 cut-on, 407 Hz`.
    pub label: String,
}

/// A measured frequency response: drawn in black in the magnitude and phase
/// panels, as a thin line, with markers where it has at most 300 points.
pub struct Measured<'a> {
    /// Legend text (the file, the test).
    pub label: String,
    /// Frequencies, Hz.
    pub freqs_hz: &'a [f64],
    /// Mobility, m/(N s), time dependence `e^{+iωt}`.
    pub y: &'a [Complex64],
}

/// A coherence curve (0 to 1), drawn in a small third panel under the
/// phase.
pub struct Coherence<'a> {
    /// Frequencies, Hz.
    pub freqs_hz: &'a [f64],
    /// Coherence, 0 to 1.
    pub values: &'a [f64],
}

/// What [`frf`] draws. Every field but `title` and `series` may be left at
/// its default (`..Default::default()`).
#[derive(Default)]
pub struct Frf<'a> {
    /// Picture title.
    pub title: String,
    /// Model curves, magnitude and phase.
    pub series: Vec<Series<'a>>,
    /// Reference levels, magnitude panel only.
    pub refs: Vec<Reference<'a>>,
    /// Marked frequencies.
    pub cut_ons: Vec<CutOn>,
    /// Legend text of the marks (a grey dashed line); empty: not listed.
    pub cut_on_legend: String,
    /// A measured curve, black, in both panels.
    pub measured: Option<Measured<'a>>,
    /// A coherence curve: adds a third panel.
    pub coherence: Option<Coherence<'a>>,
    /// A logarithmic frequency axis (frequencies ≤ 0 are then left out).
    pub log_freq: bool,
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

/// Phase points in degrees, broken (NaN) where |Y| = 0 and at wraps.
fn phase_points(freqs: &[f64], y: &[Complex64]) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(freqs.len());
    let mut last: Option<f64> = None;
    for (f, v) in freqs.iter().zip(y) {
        let ph = if v.norm() > 0.0 {
            v.im.atan2(v.re).to_degrees()
        } else {
            f64::NAN
        };
        if let (Some(a), true) = (last, ph.is_finite()) {
            if (ph - a).abs() > 180.0 {
                out.push((f64::NAN, f64::NAN));
            }
        }
        last = ph.is_finite().then_some(ph);
        out.push((*f, ph));
    }
    out
}

/// Magnitude (dB re 1 m/(N s)) and phase (degrees) against frequency (Hz):
/// the model curves, the reference levels (magnitude), the marked
/// frequencies, an optional measured curve (black) and an optional
/// coherence panel. Each panel has its own legend.
pub fn frf(path: &Path, p: &Frf) -> Result<()> {
    let size = if p.coherence.is_some() {
        style::FRF_COHERENCE_PX
    } else {
        style::FRF_PX
    };
    let root = canvas(path, size)?;
    let body = title(&root, &p.title, style::TITLE_PX)?;
    let (_, h) = body.dim_in_pixel();
    let (mag_area, rest) = body.split_vertically(if p.coherence.is_some() {
        h * 51 / 100
    } else {
        h * 61 / 100
    });
    let (phase_area, coh_area) = if p.coherence.is_some() {
        let (_, hr) = rest.dim_in_pixel();
        let (a, b) = rest.split_vertically(hr * 60 / 100);
        (a, Some(b))
    } else {
        (rest, None)
    };

    let all_freqs = p
        .series
        .iter()
        .flat_map(|s| s.freqs_hz.iter())
        .chain(p.measured.iter().flat_map(|m| m.freqs_hz.iter()))
        .chain(p.coherence.iter().flat_map(|c| c.freqs_hz.iter()))
        .copied();
    let fx = if p.log_freq {
        let (lo, hi) = positive_range(all_freqs).unwrap_or((1.0, 1000.0));
        Axis::log(lo, hi)
    } else {
        let (lo, hi) = finite_range(all_freqs).unwrap_or((0.0, 1.0));
        Axis::linear(lo, hi, 11)
    };
    let levels = p
        .series
        .iter()
        .flat_map(|s| s.y.iter().map(|y| db(*y)))
        .chain(p.measured.iter().flat_map(|m| m.y.iter().map(|y| db(*y))))
        .chain(
            p.refs
                .iter()
                .flat_map(|r| r.points.iter().map(|q| 20.0 * q.1.log10())),
        );
    let (lo_db, hi_db) = db_window(levels);
    let freq_desc = "frequency (Hz)";

    // Magnitude.
    let mag = panel(
        &mag_area,
        fx.clone(),
        Axis::with_step(lo_db, hi_db, 10.0),
        None,
        (freq_desc, "|Y| (dB re 1 m/(N s))"),
        true,
    )?;
    for c in &p.cut_ons {
        if mag.vline(c.freq_hz, style::MARK, (6.0, 4.0))? {
            let q = mag.pixel((c.freq_hz, lo_db));
            let st = font(style::NOTE_PX)
                .color(&style::MARK)
                .transform(FontTransform::Rotate270)
                .pos(Pos::new(HPos::Left, VPos::Top));
            mag.text(
                &c.label,
                (q.0.round() as i32 + 4, q.1.round() as i32 - 8),
                st,
                true,
            )?;
        }
    }
    let mut mag_entries = Vec::new();
    let mut phase_entries = Vec::new();
    for s in &p.series {
        let pts: Vec<(f64, f64)> = s
            .freqs_hz
            .iter()
            .zip(s.y)
            .map(|(f, y)| (*f, db(*y)))
            .collect();
        let finite = pts.iter().any(|q| q.0.is_finite() && q.1.is_finite());
        let visible = mag.line(pts, s.colour, style::CURVE_PX)?;
        let glyph = if visible {
            Glyph::Line(s.colour, style::CURVE_PX)
        } else {
            Glyph::None
        };
        mag_entries.push(Entry::new(drawn_label(&s.label, finite, visible), glyph));
        phase_entries.push((s.label.clone(), s.colour, finite));
    }
    let measured_glyph = |m: &Measured| {
        if m.freqs_hz.len() <= 300 {
            Glyph::LineMarker(style::MEASURED, 1, Shape::Circle)
        } else {
            Glyph::Line(style::MEASURED, 1)
        }
    };
    if let Some(m) = &p.measured {
        let pts: Vec<(f64, f64)> = m
            .freqs_hz
            .iter()
            .zip(m.y)
            .map(|(f, y)| (*f, db(*y)))
            .collect();
        let finite = pts.iter().any(|q| q.0.is_finite() && q.1.is_finite());
        let mut visible = mag.line(pts.iter().copied(), style::MEASURED, 1)?;
        if m.freqs_hz.len() <= 300 {
            visible |= mag.markers(pts, Shape::Circle, style::MEASURED, 3, true)?;
        }
        let glyph = if visible {
            measured_glyph(m)
        } else {
            Glyph::None
        };
        mag_entries.push(Entry::new(drawn_label(&m.label, finite, visible), glyph));
    }
    for (i, r) in p.refs.iter().enumerate() {
        let c = style::REFERENCES[i % style::REFERENCES.len()];
        let pts: Vec<(f64, f64)> = r.points.iter().map(|q| (q.0, 20.0 * q.1.log10())).collect();
        let finite = pts.iter().any(|q| q.0.is_finite() && q.1.is_finite());
        let visible = mag.dashed(pts, c, style::CURVE_PX, (9.0, 5.0))?;
        let glyph = if visible {
            Glyph::Dashed(c, style::CURVE_PX)
        } else {
            Glyph::None
        };
        mag_entries.push(Entry::new(drawn_label(&r.label, finite, visible), glyph));
    }
    if !p.cut_on_legend.is_empty() && !p.cut_ons.is_empty() {
        mag_entries.push(Entry::new(
            p.cut_on_legend.clone(),
            Glyph::Dashed(style::MARK, 1),
        ));
    }
    mag.legend(&mag_entries, &CORNERS)?;

    // Phase.
    let ph = panel(
        &phase_area,
        fx.clone(),
        Axis::with_ticks(-180.0, 180.0, &[-180.0, -90.0, 0.0, 90.0, 180.0], 45.0),
        None,
        (freq_desc, "phase of Y (degrees)"),
        true,
    )?;
    for c in &p.cut_ons {
        ph.vline(c.freq_hz, style::MARK, (6.0, 4.0))?;
    }
    let mut entries = Vec::new();
    for (s, (label, colour, finite)) in p.series.iter().zip(phase_entries) {
        let visible = ph.line(phase_points(s.freqs_hz, s.y), colour, 1)?;
        let glyph = if visible {
            Glyph::Line(colour, style::CURVE_PX)
        } else {
            Glyph::None
        };
        entries.push(Entry::new(drawn_label(&label, finite, visible), glyph));
    }
    if let Some(m) = &p.measured {
        let pts = phase_points(m.freqs_hz, m.y);
        let finite = pts.iter().any(|q| q.1.is_finite());
        let mut visible = ph.line(pts.iter().copied(), style::MEASURED, 1)?;
        if m.freqs_hz.len() <= 300 {
            visible |= ph.markers(pts, Shape::Circle, style::MEASURED, 3, true)?;
        }
        let glyph = if visible {
            measured_glyph(m)
        } else {
            Glyph::None
        };
        entries.push(Entry::new(drawn_label(&m.label, finite, visible), glyph));
    }
    ph.legend(&entries, &CORNERS)?;

    // Coherence.
    if let (Some(c), Some(area)) = (&p.coherence, coh_area) {
        let co = panel(
            &area,
            fx,
            Axis::with_ticks(0.0, 1.05, &[0.0, 0.5, 1.0], 0.1),
            None,
            (freq_desc, "coherence"),
            true,
        )?;
        for m in &p.cut_ons {
            co.vline(m.freq_hz, style::MARK, (6.0, 4.0))?;
        }
        co.line(
            c.freqs_hz.iter().zip(c.values).map(|(f, v)| (*f, *v)),
            style::MEASURED,
            1,
        )?;
    }
    finish(&root, path)
}

// ---------------------------------------------------------------------------
// Mode shapes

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
    let t = if t.is_nan() { 0.0 } else { t.clamp(-1.0, 1.0) };
    let (r, g, b) = if t >= 0.0 {
        (1.0, 1.0 - t, 1.0 - t)
    } else {
        (1.0 + t, 1.0 + t, 1.0)
    };
    RGBColor((r * 255.0) as u8, (g * 255.0) as u8, (b * 255.0) as u8)
}

fn ring_panel(area: &Canvas, s: &RingShape, a_m: f64) -> Result<()> {
    let (w, h) = area.dim_in_pixel();
    let cap = style::PANEL_TITLE_PX as i32 + 12;
    area.draw(&Text::new(
        s.title.clone(),
        (w as i32 / 2, 4),
        font(style::PANEL_TITLE_PX - 2).pos(Pos::new(HPos::Center, VPos::Top)),
    ))
    .map_err(err)?;
    // A square plotting area: circles stay circles.
    let side = (w as i32 - 10).min(h as i32 - cap - 6).max(10);
    let left = (w as i32 - side) / 2;
    let top = cap + (h as i32 - cap - side) / 2;
    let sq = area.margin(top, h as i32 - top - side, left, w as i32 - left - side);
    let lim = 1.45 * a_m.abs().max(1e-30);
    let ch = ChartBuilder::on(&sq)
        .build_cartesian_2d(Axis::linear(-lim, lim, 3), Axis::linear(-lim, lim, 3))
        .map_err(err)?;
    let pan = Panel::of(&ch);
    let n_pts = 241;
    let angle = |i: usize| 2.0 * std::f64::consts::PI * i as f64 / (n_pts - 1) as f64;
    pan.line(
        (0..n_pts).map(|i| (a_m * angle(i).cos(), a_m * angle(i).sin())),
        RGBColor(150, 150, 150),
        1,
    )?;
    let amp = s.w.abs().max(s.v.abs()).max(1e-30);
    let scale = 0.3 * a_m / amp;
    let nf = s.n as f64;
    // A 2 px line as three 1 px ones a pixel apart: smoother than the
    // backend's thick polylines on a closed curve of short segments.
    let pieces = pan.pieces((0..n_pts).map(|i| {
        let t = angle(i);
        let r = a_m + scale * s.w * (nf * t).cos();
        let th = t + scale * s.v * (nf * t).sin() / a_m;
        (r * th.cos(), r * th.sin())
    }));
    for (dx, dy) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)] {
        let shifted: Vec<Vec<(f64, f64)>> = pieces
            .iter()
            .map(|p| p.iter().map(|q| (q.0 + dx, q.1 + dy)).collect())
            .collect();
        pan.stroke(&shifted, style::RING.stroke_width(1))?;
    }
    Ok(())
}

fn plate_panel(area: &Canvas, s: &PlateShape, lx_m: f64, ly_m: f64) -> Result<()> {
    let mut ch = ChartBuilder::on(area);
    ch.caption(&s.title, font(style::PANEL_TITLE_PX - 2))
        .margin(8)
        .margin_right(style::MARGIN_RIGHT_PX - 10)
        .x_label_area_size(42)
        .y_label_area_size(58);
    let mut ch = ch
        .build_cartesian_2d(Axis::linear(0.0, lx_m, 5), Axis::linear(0.0, ly_m, 3))
        .map_err(err)?;
    let pan = Panel::of(&ch);
    let (nx, ny) = (240, 24);
    let (dx, dy) = (lx_m / nx as f64, ly_m / ny as f64);
    for i in 0..nx {
        for j in 0..ny {
            let (x, y) = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dy);
            let v = (s.km * x).cos() * (s.kn * y).sin();
            let a = pan.pixel((i as f64 * dx, j as f64 * dy));
            let b = pan.pixel(((i + 1) as f64 * dx, (j + 1) as f64 * dy));
            cell(&pan, a, b, diverging(v))?;
        }
    }
    mesh_small(&mut ch, "x (m)", "y (m)")?;
    Ok(())
}

/// The mesh of a small panel (smaller fonts, no grid lines).
fn mesh_small(chart: &mut Chart, x_desc: &str, y_desc: &str) -> Result<()> {
    let xa = chart.as_coord_spec().x_spec().clone();
    let ya = chart.as_coord_spec().y_spec().clone();
    let fx = |v: &f64| xa.label(*v);
    let fy = |v: &f64| ya.label(*v);
    chart
        .configure_mesh()
        .disable_mesh()
        .x_labels(xa.ticks.len().max(1))
        .y_labels(ya.ticks.len().max(1))
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .label_style(font(style::TICK_PX - 3))
        .axis_desc_style(font(style::AXIS_PX - 4))
        .axis_style(BLACK)
        .x_desc(x_desc)
        .y_desc(y_desc)
        .draw()
        .map_err(err)
}

/// Fills the pixel rectangle between corners `a` and `b`, clipped to the
/// panel; nothing where a corner is not finite.
fn cell(pan: &Panel, a: (f64, f64), b: (f64, f64), colour: RGBColor) -> Result<()> {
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

/// The first ring and plate mode shapes: one row of ring panels (deformed
/// shape over the undeformed circle, equal axes), then plate panels below
/// (the analogue of the source's Figure 3).
pub fn mode_shapes(
    path: &Path,
    ring: &[RingShape],
    a_m: f64,
    plate: &[PlateShape],
    lx_m: f64,
    ly_m: f64,
) -> Result<()> {
    let root = canvas(path, style::MODES_PX)?;
    let body = title(
        &root,
        "Mode shapes: ring (deformed over the undeformed circle, radial and tangential motion) and plate (cos k_m x · sin k_n y: red > 0, white 0, blue < 0)",
        style::TITLE_PX - 2,
    )?;
    let (top, bottom) = body.split_vertically(300);
    let cols = ring.len().max(1);
    for (area, s) in top.split_evenly((1, cols)).iter().zip(ring) {
        ring_panel(area, s, a_m)?;
    }
    let rows = plate.len().div_ceil(2).max(1);
    for (area, s) in bottom.split_evenly((rows, 2)).iter().zip(plate) {
        plate_panel(area, s, lx_m, ly_m)?;
    }
    finish(&root, path)
}

// ---------------------------------------------------------------------------
// Measured and model modes

/// Measured modes for [`modes_compare`]: one point per mode, drawn as
/// black markers (a second set gets another shape).
pub struct ModePoints<'a> {
    /// Legend text.
    pub label: String,
    /// Circumferential order of each mode (waves around the circumference).
    pub orders: &'a [usize],
    /// Natural frequencies, Hz.
    pub freqs_hz: &'a [f64],
    /// Loss factors η (dimensionless, drawn in %).
    pub loss_factors: &'a [f64],
}

/// A model's modes against order for [`modes_compare`], drawn as a line
/// through small markers: the ring's flexural branch n = 1..N, the plate's
/// n = 1 family m = 1..M.
pub struct ModeCurve<'a> {
    /// Legend text.
    pub label: String,
    /// Colour ([`style::model`]).
    pub colour: RGBColor,
    /// Circumferential order of each mode.
    pub orders: &'a [usize],
    /// Natural frequencies, Hz.
    pub freqs_hz: &'a [f64],
    /// Loss factors η (dimensionless, drawn in %).
    pub loss_factors: &'a [f64],
}

/// Natural frequency (Hz) and loss factor (%) against circumferential
/// order: measured points (black markers) with each model's curve, one
/// panel above the other, a legend in each. Slices of one set are read up
/// to the shortest; points that are not finite are left out.
pub fn modes_compare(
    path: &Path,
    title_text: &str,
    measured: &[ModePoints],
    models: &[ModeCurve],
) -> Result<()> {
    let root = canvas(path, style::MODES_COMPARE_PX)?;
    let body = title(&root, title_text, style::TITLE_PX)?;
    let (_, h) = body.dim_in_pixel();
    let (top, bottom) = body.split_vertically(h / 2);
    let orders = measured
        .iter()
        .flat_map(|m| m.orders.iter())
        .chain(models.iter().flat_map(|m| m.orders.iter()))
        .map(|n| *n as f64);
    let (o_lo, o_hi) = finite_range(orders).unwrap_or((0.0, 1.0));
    let (o_lo, o_hi) = ((o_lo - 0.5).max(-0.5), o_hi + 0.5);
    let span = o_hi - o_lo;
    let ox = Axis::with_step(o_lo, o_hi, nice_step(span, 13).max(1.0));
    let x_desc = "circumferential order (waves around the circumference)";
    type Pick = fn(f64, f64) -> f64;
    let panels: [(&Canvas, &str, Pick); 2] = [
        (&top, "natural frequency (Hz)", (|f, _| f) as Pick),
        (&bottom, "loss factor η (%)", (|_, eta| 100.0 * eta) as Pick),
    ];
    for (area, y_desc, pick) in panels {
        let values = measured
            .iter()
            .flat_map(|m| {
                m.freqs_hz
                    .iter()
                    .zip(m.loss_factors)
                    .map(|(f, e)| pick(*f, *e))
            })
            .chain(models.iter().flat_map(|m| {
                m.freqs_hz
                    .iter()
                    .zip(m.loss_factors)
                    .map(|(f, e)| pick(*f, *e))
            }));
        let (lo, hi) = finite_range(values).unwrap_or((0.0, 1.0));
        let pad = 0.06 * (hi - lo).max(hi.abs() * 0.1).max(1e-12);
        let ya = Axis::linear(
            (lo - pad).min(if lo >= 0.0 { 0.0 } else { lo }),
            hi + pad,
            9,
        );
        let pan = panel(area, ox.clone(), ya, None, (x_desc, y_desc), true)?;
        let mut entries = Vec::new();
        for m in models {
            let pts: Vec<(f64, f64)> = m
                .orders
                .iter()
                .zip(m.freqs_hz.iter().zip(m.loss_factors))
                .map(|(n, (f, e))| (*n as f64, pick(*f, *e)))
                .collect();
            let finite = pts.iter().any(|q| q.1.is_finite());
            let mut visible = pan.line(pts.iter().copied(), m.colour, style::CURVE_PX)?;
            visible |= pan.markers(pts, Shape::Circle, m.colour, 3, true)?;
            let glyph = if visible {
                Glyph::LineMarker(m.colour, style::CURVE_PX, Shape::Circle)
            } else {
                Glyph::None
            };
            entries.push(Entry::new(drawn_label(&m.label, finite, visible), glyph));
        }
        for (i, m) in measured.iter().enumerate() {
            let shape = [
                Shape::Circle,
                Shape::Square,
                Shape::Triangle,
                Shape::Diamond,
            ][i % 4];
            let filled = i % 2 == 0;
            let pts: Vec<(f64, f64)> = m
                .orders
                .iter()
                .zip(m.freqs_hz.iter().zip(m.loss_factors))
                .map(|(n, (f, e))| (*n as f64, pick(*f, *e)))
                .collect();
            let finite = pts.iter().any(|q| q.1.is_finite());
            let visible = pan.markers(pts, shape, style::MEASURED, 5, filled)?;
            let glyph = if visible {
                Glyph::Marker(style::MEASURED, shape, filled)
            } else {
                Glyph::None
            };
            entries.push(Entry::new(drawn_label(&m.label, finite, visible), glyph));
        }
        pan.legend(
            &entries,
            &[
                Corner::UpperLeft,
                Corner::LowerRight,
                Corner::UpperRight,
                Corner::LowerLeft,
            ],
        )?;
    }
    finish(&root, path)
}

// ---------------------------------------------------------------------------
// Errors against frequency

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
        let mut entries = Vec::new();
        for c in &p.curves {
            entries.push(Entry::new(c.label.clone(), Glyph::Line(c.colour, 2)));
        }
        for l in &p.levels {
            entries.push(Entry::new(l.label.clone(), Glyph::Dashed(l.colour, 2)));
        }
        let (lw, _) = legend_size(area, &entries)?;
        let (w, _) = area.dim_in_pixel();
        let lw = lw.min(w as i32 / 2);
        let (plot_area, legend_area) = area.split_horizontally(w as i32 - lw - 20);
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
        let mut glyphs = Vec::new();
        for c in &p.curves {
            let finite = c.values.iter().any(|v| v.is_finite());
            let visible = pan.line(
                c.freqs_hz.iter().zip(c.values).map(|(f, v)| (*f, *v)),
                c.colour,
                1,
            )?;
            glyphs.push(Entry::new(
                drawn_label(&c.label, finite, visible),
                if visible {
                    Glyph::Line(c.colour, 2)
                } else {
                    Glyph::None
                },
            ));
        }
        for l in &p.levels {
            let on_off = if l.dotted { (2.0, 4.0) } else { (10.0, 6.0) };
            let visible = pan.hline(l.value, l.colour, 2, on_off)?;
            glyphs.push(Entry::new(
                drawn_label(&l.label, l.value.is_finite(), visible),
                match (visible, l.dotted) {
                    (false, _) => Glyph::None,
                    (true, true) => Glyph::Dotted(l.colour, 2),
                    (true, false) => Glyph::Dashed(l.colour, 2),
                },
            ));
        }
        let top = pan.rect.1 as i32;
        let (lx, _) = legend_area.get_base_pixel();
        draw_legend(&legend_area.use_screen_coord(), (lx + 5, top), &glyphs)?;
    }
    finish(&root, path)
}

// ---------------------------------------------------------------------------
// Heatmaps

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

fn viridis(t: f64) -> RGBColor {
    use plotters::style::colors::colormaps::ViridisRGB;
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    ViridisRGB::get_color(t as f32)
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
            cell(&pan, a, b, viridis(t))?;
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
    // Colour bar, aligned with the plotting area.
    let (_, bh) = bar.dim_in_pixel();
    let top = pan.rect.1 as i32;
    let bottom = bh as i32 - pan.rect.3 as i32;
    let bar = bar.margin((top - 5).max(0), (bottom - 5).max(0), 10, 0);
    let za = if h.z_log {
        Axis::log(10f64.powf(z.0), 10f64.powf(z.1))
    } else {
        Axis::linear(z.0, z.1, 9)
    };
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
            .y_labels(za.ticks.len().max(1))
            .y_label_formatter(&fy)
            .y_desc(h.z_label.as_str())
            .label_style(font(style::TICK_PX - 2))
            .axis_desc_style(font(style::AXIS_PX - 2))
            .draw()
            .map_err(err)?;
    }
    let cpan = Panel::of(&cb);
    let n = 200;
    for i in 0..n {
        let t0 = i as f64 / n as f64;
        let t1 = (i + 1) as f64 / n as f64;
        let ya = cpan.py.0 + t0 * (cpan.py.1 - cpan.py.0);
        let yb = cpan.py.0 + t1 * (cpan.py.1 - cpan.py.0);
        cell(
            &cpan,
            (cpan.px.0, ya),
            (cpan.px.1 + 1.0, yb),
            viridis((i as f64 + 0.5) / n as f64),
        )?;
    }
    finish(&root, path)
}

fn sane_range_or_unit(r: Option<(f64, f64)>) -> (f64, f64) {
    match r {
        Some((a, b)) => sane_range(a, b),
        None => (0.0, 1.0),
    }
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
    let shape = |c: &LogCurve| SHAPES[c.color % SHAPES.len()];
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
        entries.push(Entry::new(
            drawn_label(label, y.is_finite(), shown),
            if shown {
                Glyph::Dotted(style::MARK, 2)
            } else {
                Glyph::None
            },
        ));
    }
    let (lw, _) = legend_size(&body, &entries)?;
    let (w, _) = body.dim_in_pixel();
    let lw = lw.min(w as i32 / 2);
    let (plot_area, legend_area) = body.split_horizontally(w as i32 - lw - 20);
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
    let top = pan.rect.1 as i32;
    let (lx, _) = legend_area.get_base_pixel();
    draw_legend(&legend_area.use_screen_coord(), (lx + 5, top), &entries)?;
    finish(&root, path)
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

    /// A temporary directory, or `TIRESWEEP_PLOT_TEST_DIR` where set (to
    /// look at the pictures).
    fn out_dir() -> (Option<tempfile::TempDir>, std::path::PathBuf) {
        match std::env::var_os("TIRESWEEP_PLOT_TEST_DIR") {
            Some(d) => {
                std::fs::create_dir_all(&d).unwrap();
                (None, d.into())
            }
            None => {
                let t = tempfile::tempdir().unwrap();
                let p = t.path().to_path_buf();
                (Some(t), p)
            }
        }
    }

    fn png_ok(path: &Path) {
        let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert_eq!(&bytes[1..4], b"PNG", "{}", path.display());
    }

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

    #[test]
    fn degenerate_curves_draw() {
        let (_keep, dir) = out_dir();
        let f = [0.0, 1.0, 2.0, 3.0];
        let zeros = [Complex64::new(0.0, 0.0); 4];
        let nans = [Complex64::new(f64::NAN, 0.0); 4];
        let some = [
            Complex64::new(0.0, 0.0),
            Complex64::new(1e-3, 1e-3),
            Complex64::new(f64::NAN, 1.0),
            Complex64::new(-1e-3, -1e-4),
        ];
        for (name, y, log) in [
            ("zeros", &zeros, false),
            ("nan", &nans, true),
            ("some", &some, false),
        ] {
            let path = dir.join(format!("frf-{name}.png"));
            let pts = [(1.0, 1e-3), (3.0, 1e-3)];
            frf(
                &path,
                &Frf {
                    title: name.into(),
                    series: vec![Series {
                        label: "ring".into(),
                        colour: style::RING,
                        freqs_hz: &f,
                        y,
                    }],
                    refs: vec![Reference {
                        label: "level".into(),
                        points: &pts,
                    }],
                    cut_ons: vec![CutOn {
                        freq_hz: 1.5,
                        label: "n = 2 cut-on".into(),
                    }],
                    cut_on_legend: "cut-ons".into(),
                    measured: Some(Measured {
                        label: "measured".into(),
                        freqs_hz: &f,
                        y: &some,
                    }),
                    coherence: Some(Coherence {
                        freqs_hz: &f,
                        values: &[1.0, 0.5, f64::NAN, 2.0],
                    }),
                    log_freq: log,
                },
            )
            .unwrap_or_else(|e| panic!("{name}: {e}"));
            png_ok(&path);
        }
        let path = dir.join("frf-empty.png");
        frf(&path, &Frf::default()).unwrap();
        png_ok(&path);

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

        let path = dir.join("modes-compare.png");
        modes_compare(
            &path,
            "modes",
            &[ModePoints {
                label: "measured".into(),
                orders: &[1, 2, 3],
                freqs_hz: &[140.0, 160.0, f64::NAN],
                loss_factors: &[0.05, 0.06, 0.07],
            }],
            &[ModeCurve {
                label: "ring".into(),
                colour: style::RING,
                orders: &[1, 2, 3, 4],
                freqs_hz: &[142.0, 163.0, 188.0, 220.0],
                loss_factors: &[0.06, 0.06, 0.06, 0.06],
            }],
        )
        .unwrap();
        png_ok(&path);
        let path = dir.join("modes-compare-empty.png");
        modes_compare(&path, "", &[], &[]).unwrap();
        png_ok(&path);

        let path = dir.join("shapes.png");
        mode_shapes(
            &path,
            &[RingShape {
                title: "ring n = 0".into(),
                n: 0,
                w: 0.0,
                v: 0.0,
            }],
            0.3,
            &[PlateShape {
                title: "plate".into(),
                km: 0.0,
                kn: 16.5,
            }],
            1.6,
            0.19,
        )
        .unwrap();
        png_ok(&path);
    }

    /// A one-mode mobility `iω R / (Λ − ω²)`, m/(N s).
    fn one_mode(f_hz: f64, f0_hz: f64, eta: f64) -> Complex64 {
        let w = 2.0 * std::f64::consts::PI * f_hz;
        let w0 = 2.0 * std::f64::consts::PI * f0_hz;
        let lam = Complex64::new(w0 * w0, w0 * w0 * eta);
        Complex64::new(0.0, w) * 0.1 / (lam - w * w)
    }

    #[test]
    fn measured_overlays_draw() {
        let (_keep, dir) = out_dir();
        let f: Vec<f64> = (0..=1000).map(|i| i as f64 * 0.5).collect();
        let model: Vec<Complex64> = f.iter().map(|f| one_mode(*f, 150.0, 0.05)).collect();
        let fm: Vec<f64> = (1..=250).map(|i| i as f64 * 2.0).collect();
        let meas: Vec<Complex64> = fm
            .iter()
            .map(|f| one_mode(*f, 155.0, 0.06) * (1.0 + 0.05 * (f * 0.37).sin()))
            .collect();
        let coh: Vec<f64> = fm
            .iter()
            .map(|f| 0.99 - 0.5 * (-(f - 20.0).powi(2) / 400.0).exp())
            .collect();
        let path = dir.join("frf-measured.png");
        frf(
            &path,
            &Frf {
                title: "One mode against a measurement".into(),
                series: vec![Series {
                    label: "model".into(),
                    colour: style::PLATE,
                    freqs_hz: &f,
                    y: &model,
                }],
                measured: Some(Measured {
                    label: "measured (test.uff)".into(),
                    freqs_hz: &fm,
                    y: &meas,
                }),
                coherence: Some(Coherence {
                    freqs_hz: &fm,
                    values: &coh,
                }),
                ..Default::default()
            },
        )
        .unwrap();
        png_ok(&path);
        let path = dir.join("modes-compare-measured.png");
        let n: Vec<usize> = (1..=8).collect();
        let ring_f: Vec<f64> = n
            .iter()
            .map(|n| 120.0 + 20.0 * (*n as f64).powf(1.6))
            .collect();
        let plate_f: Vec<f64> = n
            .iter()
            .map(|n| 125.0 + 22.0 * (*n as f64).powf(1.5))
            .collect();
        let eta: Vec<f64> = n.iter().map(|n| 0.05 + 0.002 * *n as f64).collect();
        let meas_f: Vec<f64> = ring_f.iter().map(|f| f * 1.03).collect();
        modes_compare(
            &path,
            "Measured modes against the models",
            &[ModePoints {
                label: "measured (table.csv)".into(),
                orders: &n[..6],
                freqs_hz: &meas_f[..6],
                loss_factors: &eta[..6],
            }],
            &[
                ModeCurve {
                    label: "ring, flexural n = 1..8".into(),
                    colour: style::RING,
                    orders: &n,
                    freqs_hz: &ring_f,
                    loss_factors: &eta,
                },
                ModeCurve {
                    label: "plate, n = 1 family, m = 1..8".into(),
                    colour: style::PLATE,
                    orders: &n,
                    freqs_hz: &plate_f,
                    loss_factors: &eta,
                },
            ],
        )
        .unwrap();
        png_ok(&path);
    }

    #[test]
    fn an_unwritable_picture_names_its_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir
            .path()
            .join("no-such-dir")
            .join(".mobility.png.partial-1");
        let e = frf(&path, &Frf::default()).unwrap_err().to_string();
        assert!(e.contains("cannot write picture mobility.png"), "{e}");
    }
}

// ---------------------------------------------------------------------------
// Model updating (`tiresweep fit`)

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
fn fit_mode_lines(modes: &[FitMode], pick: fn(f64, f64) -> f64) -> Vec<(usize, Vec<(f64, f64)>)> {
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

/// `fit-modes.png`: natural frequency (Hz) and loss factor (%) against
/// circumferential order, one panel above the other: the measured modes
/// (black markers, a shape per transverse order) and each model's modes at
/// the start (dashed) and fitted (solid), one line per transverse order.
pub fn fit_modes(
    path: &Path,
    title_text: &str,
    measured_label: &str,
    measured: &[FitMode],
    models: &[FitModeSet],
) -> Result<()> {
    let root = canvas(path, style::MODES_COMPARE_PX)?;
    let body = title(&root, title_text, style::TITLE_PX)?;
    let (_, h) = body.dim_in_pixel();
    let (top, bottom) = body.split_vertically(h / 2);
    let all = || {
        measured.iter().chain(
            models
                .iter()
                .flat_map(|m| m.start.iter().chain(m.fitted.iter())),
        )
    };
    let (o_lo, o_hi) = finite_range(all().map(|m| m.0 as f64)).unwrap_or((0.0, 1.0));
    let (o_lo, o_hi) = ((o_lo - 0.5).max(-0.5), o_hi + 0.5);
    let ox = Axis::with_step(o_lo, o_hi, nice_step(o_hi - o_lo, 13).max(1.0));
    let x_desc = "circumferential order (waves around the circumference)";
    type Pick = fn(f64, f64) -> f64;
    let panels: [(&Canvas, &str, Pick); 2] = [
        (&top, "natural frequency (Hz)", (|f, _| f) as Pick),
        (&bottom, "loss factor η (%)", (|_, eta| 100.0 * eta) as Pick),
    ];
    let mut trans: Vec<usize> = all().map(|m| m.1).collect();
    trans.sort_unstable();
    trans.dedup();
    let shape_of =
        |n: usize| SHAPES[trans.iter().position(|t| *t == n).unwrap_or(0) % SHAPES.len()];
    let suffix = |n: usize| {
        if trans.len() > 1 {
            format!(", n = {n}")
        } else {
            String::new()
        }
    };
    for (area, y_desc, pick) in panels {
        let (lo, hi) = finite_range(all().map(|m| pick(m.2, m.3))).unwrap_or((0.0, 1.0));
        let pad = 0.06 * (hi - lo).max(hi.abs() * 0.1).max(1e-12);
        let ya = Axis::linear(
            (lo - pad).min(if lo >= 0.0 { 0.0 } else { lo }),
            hi + pad,
            9,
        );
        let pan = panel(area, ox.clone(), ya, None, (x_desc, y_desc), true)?;
        let mut entries = Vec::new();
        for m in models {
            for (fitted, set) in [(false, m.start), (true, m.fitted)] {
                let what = if fitted { "fitted" } else { "start" };
                for (n, pts) in fit_mode_lines(set, pick) {
                    let shape = shape_of(n);
                    let visible = if fitted {
                        pan.line(pts.iter().copied(), m.colour, style::CURVE_PX)?
                            | pan.markers(pts.iter().copied(), shape, m.colour, 3, true)?
                    } else {
                        pan.dashed(pts.iter().copied(), m.colour, 1, (7.0, 4.0))?
                            | pan.markers(pts.iter().copied(), shape, m.colour, 3, false)?
                    };
                    let glyph = match (visible, fitted) {
                        (false, _) => Glyph::None,
                        (true, true) => Glyph::LineMarker(m.colour, style::CURVE_PX, shape),
                        (true, false) => Glyph::Dashed(m.colour, 1),
                    };
                    let label = format!("{} {what}{}", m.label, suffix(n));
                    let finite = pts.iter().any(|q| q.1.is_finite());
                    entries.push(Entry::new(drawn_label(&label, finite, visible), glyph));
                }
            }
        }
        for n in &trans {
            let pts: Vec<(f64, f64)> = measured
                .iter()
                .filter(|m| m.1 == *n)
                .map(|m| (m.0 as f64, pick(m.2, m.3)))
                .collect();
            if pts.is_empty() {
                continue;
            }
            let shape = shape_of(*n);
            let visible = pan.markers(pts.iter().copied(), shape, style::MEASURED, 5, true)?;
            let glyph = if visible {
                Glyph::Marker(style::MEASURED, shape, true)
            } else {
                Glyph::None
            };
            let finite = pts.iter().any(|q| q.1.is_finite());
            let label = format!("{measured_label}{}", suffix(*n));
            entries.push(Entry::new(drawn_label(&label, finite, visible), glyph));
        }
        pan.legend(
            &entries,
            &[
                Corner::UpperLeft,
                Corner::LowerRight,
                Corner::UpperRight,
                Corner::LowerLeft,
            ],
        )?;
    }
    finish(&root, path)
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

/// `fit-frf.png`: magnitude (dB re 1 m/(N s)) and phase (degrees) against
/// frequency on a logarithmic axis (the axis the residuals are weighted
/// on): the measured mobility (black) and each model at the start (dashed)
/// and fitted (solid).
pub fn fit_frf(
    path: &Path,
    title_text: &str,
    freqs_hz: &[f64],
    measured_label: &str,
    measured: &[Complex64],
    curves: &[FitFrfCurve],
) -> Result<()> {
    let root = canvas(path, style::FRF_PX)?;
    let body = title(&root, title_text, style::TITLE_PX)?;
    let (_, h) = body.dim_in_pixel();
    let (mag_area, phase_area) = body.split_vertically(h * 61 / 100);
    let (f_lo, f_hi) = positive_range(freqs_hz.iter().copied()).unwrap_or((1.0, 1000.0));
    let fx = Axis::log(f_lo, f_hi);
    let levels = measured
        .iter()
        .chain(curves.iter().flat_map(|c| c.y.iter()))
        .map(|y| db(*y));
    let (lo_db, hi_db) = db_window(levels);
    let freq_desc = "frequency (Hz)";
    let mag = panel(
        &mag_area,
        fx.clone(),
        Axis::with_step(lo_db, hi_db, 10.0),
        None,
        (freq_desc, "|Y| (dB re 1 m/(N s))"),
        true,
    )?;
    let ph = panel(
        &phase_area,
        fx,
        Axis::with_ticks(-180.0, 180.0, &[-180.0, -90.0, 0.0, 90.0, 180.0], 45.0),
        None,
        (freq_desc, "phase of Y (degrees)"),
        true,
    )?;
    let markers = freqs_hz.len() <= 300;
    let meas_mag: Vec<(f64, f64)> = freqs_hz
        .iter()
        .zip(measured)
        .map(|(f, y)| (*f, db(*y)))
        .collect();
    let meas_ph = phase_points(freqs_hz, measured);
    let mut vis = [
        mag.line(meas_mag.iter().copied(), style::MEASURED, 1)?,
        ph.line(meas_ph.iter().copied(), style::MEASURED, 1)?,
    ];
    if markers {
        vis[0] |= mag.markers(meas_mag, Shape::Circle, style::MEASURED, 2, true)?;
        vis[1] |= ph.markers(meas_ph, Shape::Circle, style::MEASURED, 2, true)?;
    }
    let meas_glyph = if markers {
        Glyph::LineMarker(style::MEASURED, 1, Shape::Circle)
    } else {
        Glyph::Line(style::MEASURED, 1)
    };
    let mut entries: [Vec<Entry>; 2] = [Vec::new(), Vec::new()];
    for c in curves {
        let pts = [
            freqs_hz
                .iter()
                .zip(c.y)
                .map(|(f, y)| (*f, db(*y)))
                .collect::<Vec<_>>(),
            phase_points(freqs_hz, c.y),
        ];
        for (k, pan) in [&mag, &ph].into_iter().enumerate() {
            let finite = pts[k].iter().any(|q| q.0.is_finite() && q.1.is_finite());
            let visible = if c.dashed {
                pan.dashed(
                    pts[k].iter().copied(),
                    c.colour,
                    style::CURVE_PX,
                    (8.0, 5.0),
                )?
            } else {
                pan.line(pts[k].iter().copied(), c.colour, style::CURVE_PX)?
            };
            let glyph = match (visible, c.dashed) {
                (false, _) => Glyph::None,
                (true, true) => Glyph::Dashed(c.colour, style::CURVE_PX),
                (true, false) => Glyph::Line(c.colour, style::CURVE_PX),
            };
            entries[k].push(Entry::new(drawn_label(&c.label, finite, visible), glyph));
        }
    }
    for (k, pan) in [&mag, &ph].into_iter().enumerate() {
        let glyph = if vis[k] { meas_glyph } else { Glyph::None };
        entries[k].push(Entry::new(drawn_label(measured_label, true, vis[k]), glyph));
        pan.legend(&entries[k], &CORNERS)?;
    }
    finish(&root, path)
}

// ---------------------------------------------------------------------------
// Time domain (`tiresweep transient`)

/// Force against time and velocity against time, px.
const TRANSIENT_PX: (u32, u32) = (1200, 900);
/// Two space–time maps side by side, px.
const TRANSIENT_MAP_PX: (u32, u32) = (1500, 850);
/// The colour window of a space–time map: this quantile of |v|, so that
/// the drive point's early peak saturates and the waves elsewhere show.
const TRANSIENT_MAP_QUANTILE: f64 = 0.995;

/// One model's response in [`transient`].
pub struct TimeCurve<'a> {
    /// Legend text.
    pub label: String,
    /// The model's name (`ring`, `plate`), for its colour.
    pub model: &'a str,
    /// Times, s.
    pub time_s: &'a [f64],
    /// Velocity, m/s.
    pub vel_m_s: &'a [f64],
}

/// The force of [`transient`].
pub struct TimeForce<'a> {
    /// Legend text.
    pub label: String,
    /// Times, s.
    pub time_s: &'a [f64],
    /// Force, N.
    pub force_n: &'a [f64],
    /// An impulse: drawn as a stem at t = 0 instead of a curve.
    pub impulse: bool,
    /// The time range of the force panel, s (a short pulse is shown
    /// zoomed); `None`: the record's.
    pub window_s: Option<(f64, f64)>,
}

/// Every `step`-th point of a curve, each kept with the extreme of its
/// stretch, so that a long record keeps its peaks in a picture.
fn thinned(t: &[f64], v: &[f64], max_points: usize) -> Vec<(f64, f64)> {
    let n = t.len().min(v.len());
    let step = n.div_ceil(max_points.max(1)).max(1);
    if step == 1 {
        return t.iter().zip(v).map(|(a, b)| (*a, *b)).collect();
    }
    let mut out = Vec::with_capacity(2 * n / step + 2);
    for s in (0..n).step_by(step) {
        let e = (s + step).min(n);
        let (lo, hi) = (s..e).fold((s, s), |(lo, hi), k| {
            (
                if v[k] < v[lo] { k } else { lo },
                if v[k] > v[hi] { k } else { hi },
            )
        });
        for k in if lo <= hi { [lo, hi] } else { [hi, lo] } {
            out.push((t[k], v[k]));
        }
    }
    out
}

/// Force (top, N) and velocity (bottom, mm/s) against time (ms), one
/// velocity curve per model in its colour.
pub fn transient(
    path: &Path,
    title_text: &str,
    force: &TimeForce,
    curves: &[TimeCurve],
) -> Result<()> {
    let root = canvas(path, TRANSIENT_PX)?;
    let body = title(&root, title_text, style::TITLE_PX)?;
    let (_, h) = body.dim_in_pixel();
    let (top, bottom) = body.split_vertically(h * 36 / 100);
    let t_range = finite_range(
        force
            .time_s
            .iter()
            .chain(curves.iter().flat_map(|c| c.time_s.iter()))
            .map(|t| t * 1e3),
    )
    .unwrap_or((0.0, 1.0));
    let f_range = if force.impulse {
        (0.0, 1.0)
    } else {
        finite_range(force.force_n.iter().copied()).unwrap_or((0.0, 1.0))
    };
    let pad = |(a, b): (f64, f64)| {
        let (a, b) = sane_range(a.min(0.0), b.max(0.0));
        let m = 0.06 * (b - a);
        (a - m, b + m)
    };
    let (f0, f1) = pad(f_range);
    let x = || Axis::linear(t_range.0, t_range.1, 11);
    let fx = match force.window_s {
        Some((a, b)) => Axis::linear(a * 1e3, b * 1e3, 11),
        None => x(),
    };
    let fpan = panel(
        &top,
        fx,
        Axis::linear(f0, f1, 6),
        None,
        (
            if force.window_s.is_some() {
                "time (ms), the force's first part"
            } else {
                ""
            },
            if force.impulse {
                "force (impulse)"
            } else {
                "force (N)"
            },
        ),
        true,
    )?;
    let glyph = if force.impulse {
        let drawn = fpan.line([(0.0, 0.0), (0.0, 1.0)], style::MEASURED, 3)?;
        fpan.markers([(0.0, 1.0)], Shape::Triangle, style::MEASURED, 6, true)?;
        if drawn {
            Glyph::LineMarker(style::MEASURED, 3, Shape::Triangle)
        } else {
            Glyph::None
        }
    } else {
        let pts: Vec<(f64, f64)> = thinned(force.time_s, force.force_n, 4000)
            .into_iter()
            .map(|(t, f)| (t * 1e3, f))
            .collect();
        if fpan.line(pts, style::MEASURED, style::CURVE_PX)? {
            Glyph::Line(style::MEASURED, style::CURVE_PX)
        } else {
            Glyph::None
        }
    };
    fpan.legend(&[Entry::new(force.label.clone(), glyph)], &CORNERS)?;
    let v_range = finite_range(
        curves
            .iter()
            .flat_map(|c| c.vel_m_s.iter().map(|v| v * 1e3)),
    )
    .unwrap_or((-1.0, 1.0));
    let (v0, v1) = pad(v_range);
    let vpan = panel(
        &bottom,
        x(),
        Axis::linear(v0, v1, 9),
        None,
        ("time (ms)", "velocity (mm/s)"),
        true,
    )?;
    let mut entries = Vec::new();
    for c in curves {
        let colour = style::model(c.model);
        let pts: Vec<(f64, f64)> = thinned(c.time_s, c.vel_m_s, 4000)
            .into_iter()
            .map(|(t, v)| (t * 1e3, v * 1e3))
            .collect();
        let finite = pts.iter().all(|p| p.1.is_finite());
        let visible = vpan.line(pts, colour, style::CURVE_PX)?;
        entries.push(Entry::new(
            drawn_label(&c.label, finite, visible),
            if visible {
                Glyph::Line(colour, style::CURVE_PX)
            } else {
                Glyph::None
            },
        ));
    }
    vpan.legend(&entries, &CORNERS)?;
    finish(&root, path)
}

/// One model's space–time map in [`transient_map`].
pub struct TimeMap<'a> {
    /// Panel caption.
    pub label: String,
    /// Positions around the circumference, degrees from the drive point
    /// (equally spaced).
    pub angles_deg: &'a [f64],
    /// Times, s (equally spaced).
    pub time_s: &'a [f64],
    /// Velocity, m/s, `[time * angles + angle]`.
    pub vel_m_s: &'a [f64],
}

/// The `q` quantile of |v| over the finite values (0 when there is none).
fn abs_quantile(values: impl Iterator<Item = f64>, q: f64) -> f64 {
    let mut a: Vec<f64> = values.filter(|v| v.is_finite()).map(f64::abs).collect();
    if a.is_empty() {
        return 0.0;
    }
    let k = ((a.len() - 1) as f64 * q).round() as usize;
    let (_, v, _) = a.select_nth_unstable_by(k, f64::total_cmp);
    *v
}

/// Velocity over the circumference (x, degrees from the drive point)
/// against time (y, ms), one panel per model side by side, in a diverging
/// colour scale shared by the panels whose window is the
/// [`TRANSIENT_MAP_QUANTILE`] of |v| (larger values saturate), with a
/// colour bar in mm/s. At most [`style::IMAGE_CELLS`] cells per panel
/// (samples are taken, not averaged).
pub fn transient_map(path: &Path, title_text: &str, maps: &[TimeMap]) -> Result<()> {
    let root = canvas(path, TRANSIENT_MAP_PX)?;
    let (w, _) = root.dim_in_pixel();
    let (main, bar) = root.split_horizontally(w - style::COLOUR_BAR_PX);
    let body = title(&main, title_text, style::TITLE_PX)?;
    let window = abs_quantile(
        maps.iter().flat_map(|m| m.vel_m_s.iter().copied()),
        TRANSIENT_MAP_QUANTILE,
    ) * 1e3;
    let window = if window > 0.0 { window } else { 1.0 };
    let areas = body.split_evenly((1, maps.len().max(1)));
    let mut last = None;
    for (m, area) in maps.iter().zip(&areas) {
        let nx = m.angles_deg.len();
        let nt = m.time_s.len();
        if nx == 0 || nt == 0 || m.vel_m_s.len() < nx * nt {
            continue;
        }
        let da = if nx > 1 {
            m.angles_deg[1] - m.angles_deg[0]
        } else {
            360.0
        };
        let dt = if nt > 1 {
            m.time_s[1] - m.time_s[0]
        } else {
            1e-3
        };
        // Each sample fills the cell that starts at it, so that the
        // circumference spans exactly −180 to 180 degrees.
        let (x0, x1) = (m.angles_deg[0], m.angles_deg[0] + nx as f64 * da);
        let (y0, y1) = (m.time_s[0] * 1e3, (m.time_s[nt - 1] + dt) * 1e3);
        let pan = panel(
            area,
            Axis::with_step(x0, x1, 90.0),
            Axis::linear(y0, y1, 10),
            Some(&m.label),
            (
                "position around the circumference (deg from the drive)",
                "time (ms)",
            ),
            false,
        )?;
        let (rows, cols) = (nt.min(style::IMAGE_CELLS.0), nx.min(style::IMAGE_CELLS.1));
        for r in 0..rows {
            let k = r * nt / rows;
            let (ta, tb) = (
                (m.time_s[0] + (r * nt / rows) as f64 * dt) * 1e3,
                (m.time_s[0] + ((r + 1) * nt / rows) as f64 * dt) * 1e3,
            );
            for c in 0..cols {
                let j = c * nx / cols;
                let (xa, xb) = (
                    x0 + (c * nx / cols) as f64 * da,
                    x0 + ((c + 1) * nx / cols) as f64 * da,
                );
                let v = m.vel_m_s[k * nx + j] * 1e3 / window;
                let a = pan.pixel((xa, ta));
                let b = pan.pixel((xb, tb));
                cell(&pan, a, b, diverging(v))?;
            }
        }
        last = Some(pan.rect);
    }
    // Colour bar, aligned with the last panel's plotting area.
    let Some(rect) = last else {
        return finish(&root, path);
    };
    let (_, bh) = bar.dim_in_pixel();
    let bar = bar.margin(
        (rect.1 as i32 - 5).max(0) as u32,
        (bh as i32 - rect.3 as i32 - 5).max(0) as u32,
        10,
        0,
    );
    let za = Axis::linear(-window, window, 9);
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
            .y_labels(za.ticks.len().max(1))
            .y_label_formatter(&fy)
            .y_desc("radial velocity (mm/s), saturated beyond")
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
            diverging(2.0 * (i as f64 + 0.5) / n as f64 - 1.0),
        )?;
    }
    finish(&root, path)
}
