//! `tiresweep map line` and `tiresweep map surface`: the mobility along the
//! circumference for every bin (with its wavenumber transform), and over
//! the tread at chosen frequencies. Arrays go to `.npy` files, written bin
//! by bin so that memory stays bounded whatever the map's size.

mod line;
mod line_out;
mod surface;

use line::line;
use line_out::{draw_line, line_description, write_line_uff};
use surface::surface;

use super::{BackendArgs, DriveArgs, GridArgs, ModelArgs};
use crate::map::LineModel;
use crate::plot::Decimated;
use anyhow::Result;
use clap::{Args, Subcommand, ValueEnum};
use num_complex::Complex64;

#[derive(Debug, Subcommand)]
pub(super) enum MapCommand {
    /// Mobility along the circumference (m, or degrees for the ring) at every
    /// frequency bin, and its circumferential wavenumber-frequency transform
    /// (the dispersion picture), as .npy arrays and PNG heatmaps.
    Line(LineArgs),
    /// Mobility of the plate over the tread (x by y) at chosen frequencies:
    /// operating deflection shapes, as .npy arrays and PNG heatmaps.
    Surface(SurfaceArgs),
}

/// Which model a line map is of.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(super) enum MapModel {
    /// The plate, along x at a transverse position y.
    Plate,
    /// The ring, over θ.
    Ring,
}

#[derive(Debug, Args)]
pub(super) struct LineArgs {
    #[command(flatten)]
    common: ModelArgs,
    #[command(flatten)]
    grid: GridArgs,
    #[command(flatten)]
    drive: DriveArgs,
    #[command(flatten)]
    backend: BackendArgs,
    /// Model.
    #[arg(long, value_enum, default_value = "plate")]
    model: MapModel,
    /// Transverse position of the line, m (default: the belt centre l_y/2).
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    y: Option<f64>,
    /// Points around the circumference.
    #[arg(long, default_value_t = 1024)]
    nx: usize,
    #[command(flatten)]
    uff: super::uff::UffArgs,
}

#[derive(Debug, Args)]
pub(super) struct SurfaceArgs {
    #[command(flatten)]
    common: ModelArgs,
    #[command(flatten)]
    drive: DriveArgs,
    #[command(flatten)]
    backend: BackendArgs,
    /// Frequencies, Hz, comma separated.
    #[arg(long, value_delimiter = ',', default_values_t = [150.0, 250.0, 400.0, 880.0, 1500.0], allow_negative_numbers = true)]
    freqs: Vec<f64>,
    /// Points around the circumference.
    #[arg(long, default_value_t = 256)]
    nx: usize,
    /// Points across the tread, edges included (odd: a row on the belt
    /// centre, where the default force is).
    #[arg(long, default_value_t = 49)]
    ny: usize,
}

pub(super) fn run(cmd: MapCommand, dry: bool) -> Result<()> {
    match cmd {
        MapCommand::Line(a) => line(a, dry),
        MapCommand::Surface(a) => surface(a, dry),
    }
}

impl MapModel {
    fn title(self) -> &'static str {
        match self {
            MapModel::Plate => "plate",
            MapModel::Ring => "ring",
        }
    }
}

/// A line map, validated: what to compute and how to name and label it.
struct LineJob {
    kind: MapModel,
    model: LineModel,
    /// File prefix, `map-line-plate` or `map-line-ring`.
    name: &'static str,
    nx: usize,
    /// `(axis label, scale from the model's unit, npy suffix, npy unit)`.
    pos: (&'static str, f64, &'static str, &'static str),
    k: (&'static str, &'static str, &'static str),
    /// The largest wavenumber shown in the dispersion picture.
    k_vis: f64,
    /// Cut-on frequencies marked on the dispersion picture.
    cut_ons: Vec<(f64, String)>,
    /// Metadata lines describing the force and the line.
    notes: Vec<String>,
    /// The truncation in words, for metadata and titles.
    truncation: String,
    /// The road speed, km/h, of a turning tire (`None` at rest): the
    /// transform then differs between `±k` and is drawn on both sides.
    speed_km_h: Option<f64>,
}

/// The two pictures of a line map, filled bin by bin.
struct LineImages {
    line: Decimated,
    k: Decimated,
    /// First column of the transform shown: wavenumber 0 at rest, `−k_vis`
    /// at speed.
    k_lo: usize,
    /// Columns of the transform shown (up to `k_vis`).
    n_kcols: usize,
    /// Every grid point's mobility over the bins (`[point][bin]`), kept
    /// only when the map is also written as UFF.
    columns: Vec<Vec<Complex64>>,
}
