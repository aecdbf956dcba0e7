//! Chart styling, in one place: fonts, sizes, colours and colour maps,
//! margins, picture sizes, legend layout, marker shapes and colour
//! windows. The drawing functions take every such setting from here; a
//! model keeps its colour ([`model`]) in every picture.

use plotters::style::RGBColor;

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

/// Where a legend goes inside a panel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Corner {
    UpperRight,
    UpperLeft,
    LowerRight,
    LowerLeft,
}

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

/// The undeformed ring under a mode shape.
pub const UNDEFORMED: RGBColor = RGBColor(150, 150, 150);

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
/// Panels in one row of a profile-likelihood picture.
pub const PROFILES_COLS: usize = 4;
/// Height of the legend strip under a profile-likelihood picture's
/// panels, px.
pub const PROFILES_LEGEND_PX: u32 = 150;
/// Force against time and velocity against time, px.
pub const TRANSIENT_PX: (u32, u32) = (1200, 900);
/// Two space–time maps side by side, px.
pub const TRANSIENT_MAP_PX: (u32, u32) = (1500, 850);

/// Magnitude shown below the peak of a mobility plot, dB.
pub const MAG_WINDOW_DB: f64 = 80.0;
/// Colour window of line maps and dispersion pictures below their peak, dB.
pub const LINE_WINDOW_DB: f64 = 60.0;
/// Colour window of surface maps below their peak, dB.
pub const SURFACE_WINDOW_DB: f64 = 50.0;
/// The colour window of a space–time map: this quantile of |v|, so that
/// the drive point's early peak saturates and the waves elsewhere show.
pub const TRANSIENT_MAP_QUANTILE: f64 = 0.995;
/// Largest number of (rows, columns) a map picture holds.
pub const IMAGE_CELLS: (usize, usize) = (700, 900);

/// Height of one legend row, px.
pub const LEGEND_ROW_PX: i32 = LEGEND_PX as i32 + 8;
/// Width of a legend entry's glyph, px.
pub const LEGEND_GLYPH_PX: i32 = 34;
/// Where a legend inside a panel may go, in order of preference (the
/// corner that hides the least data wins).
pub(super) const CORNERS: [Corner; 4] = [
    Corner::UpperRight,
    Corner::LowerRight,
    Corner::UpperLeft,
    Corner::LowerLeft,
];
/// The corners of the legends of the pictures against circumferential
/// order (their curves rise to the right).
pub(super) const ORDER_CORNERS: [Corner; 4] = [
    Corner::UpperLeft,
    Corner::LowerRight,
    Corner::UpperRight,
    Corner::LowerLeft,
];
/// Marker shapes that tell curves apart besides their colour, in order.
pub const SHAPES: [Shape; 4] = [
    Shape::Circle,
    Shape::Square,
    Shape::Triangle,
    Shape::Diamond,
];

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

/// The viridis colour for `t ∈ [0, 1]` (heatmaps; NaN takes the lowest).
pub fn viridis(t: f64) -> RGBColor {
    use plotters::style::colors::colormaps::ViridisRGB;
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    ViridisRGB::get_color(t as f32)
}
