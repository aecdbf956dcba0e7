//! Pictures (plotters, PNG), drawn with an embedded DejaVu font so that they
//! work on a machine without system fonts.
//!
//! Every picture follows the habits a reviewer of a vibration paper expects:
//! axes with units; ticks at round values, one precision per axis and no
//! spurious `.0`; decades on logarithmic axes; the last tick inside the
//! plotted range and its label never clipped; legends placed where they hide
//! no data; nothing listed in a legend that is not drawn; one colour per
//! model ([`style::model`]) in every picture. Each picture takes its path
//! and what it draws.
//!
//! Data is clipped to the plotting area here (plotters does not clip), and
//! points that are not finite break a curve instead of being joined across.
//! Degenerate data (all-zero or constant images, −∞ dB cells, one row, one
//! column, NaN) draws a picture and never panics; a picture that cannot be
//! written is an error that names its file.
//!
//! Where things live:
//! - [`style`]: every setting — fonts, sizes, colours and colour maps,
//!   margins, picture sizes, legend layout, marker shapes, colour windows;
//! - `axis.rs`: ticks and axes ([`Axis`]) and the ranges of data;
//! - `canvas.rs`: the font, the PNG file, titles, charts and their mesh;
//! - `panel.rs`: drawing clipped to a chart's plotting area, markers,
//!   legends, and the curve helper that returns its own legend entry;
//! - the pictures, a file per family: `frf.rs` (mobility), `modes.rs`
//!   (mode shapes, modes against order), `map.rs` (heatmaps, colour bars,
//!   decimated images), `convergence.rs` (errors, log-log curves),
//!   `time.rs` (transient), `fit.rs` and `profiles.rs` (model updating),
//!   `identify.rs` (modal identification).

pub mod style;

mod axis;
mod canvas;
mod convergence;
mod fit;
mod frf;
mod identify;
mod loaded;
mod map;
mod modes;
mod panel;
mod profiles;
#[cfg(test)]
mod testing;
mod time;

pub use axis::{tick_label, Axis};
pub use canvas::register_fonts;
pub use convergence::{errors, loglog, ErrorCurve, ErrorPanel, Level, LogCurve, LogLog};
pub use fit::{fit_frf, fit_modes, FitFrf, FitFrfCurve, FitMode, FitModeSet, FitModes};
pub use frf::{frf, Coherence, CutOn, Frf, Measured, Reference, Series};
pub use identify::{
    identified_frfs, identified_shapes, stabilisation, IdFrf, IdShape, IdentifiedFrfs,
    Stabilisation,
};
pub use loaded::{loaded_shapes, receptances, LoadedShape, ReceptanceCurve};
pub use map::{finite_max, heatmap, Decimated, Heatmap};
pub use modes::{
    campbell, mode_shapes, modes_compare, CampbellCurve, ModeCurve, ModePoints, PlateShape,
    RingShape,
};
pub use profiles::{fit_profiles, FitProfiles, ProfilePanel};
pub use style::diverging;
pub use style::Shape;
pub use time::{transient, transient_map, TimeCurve, TimeForce, TimeMap};
