//! The models' mobilities as UFF on the command line (`--uff`,
//! `--uff-binary`): the flags, the nodes and headers that say which drive
//! and response a dataset holds, and the file written beside the CSVs.
//! The format itself is `crate::io::uff`.

use crate::io::uff::{self, Dataset58, Dof, Encoding, Header};
use crate::io::Staged;
use crate::problem::Model;
use anyhow::Result;
use clap::Args;
use num_complex::Complex64;

/// `--uff` / `--uff-binary`.
#[derive(Debug, Clone, Copy, Default, Args)]
pub(super) struct UffArgs {
    /// Also write each model's mobility as UFF dataset 58 (ASCII), `MODEL.uff`.
    #[arg(long, conflicts_with = "uff_binary")]
    pub uff: bool,
    /// Also write each model's mobility as UFF dataset 58b (binary),
    /// `MODEL.uff`.
    #[arg(long)]
    pub uff_binary: bool,
}

impl UffArgs {
    /// The encoding asked for, if any.
    pub fn encoding(self) -> Option<Encoding> {
        if self.uff {
            Some(Encoding::Ascii)
        } else if self.uff_binary {
            Some(Encoding::Binary)
        } else {
            None
        }
    }
}

/// The UFF node of a model's response: 1 for a point response (on the
/// drive, which is node 1), 2 for a transfer response.
pub fn response_node(model: &Model) -> i64 {
    let point = match model {
        Model::Plate(p) => p.drive == p.resp,
        Model::Ring(r) => r.points.drive_rad == r.points.resp_rad,
    };
    if point {
        1
    } else {
        2
    }
}

/// A UFF header for one of a model's datasets: ID lines with `title`, the
/// model's truncation and points, and the sidecar that holds the rest of the
/// metadata (each clipped to the format's 80 columns); the drive is
/// reference node 1 +Z, the response `response` +Z.
pub fn header_for(model: &Model, title: &str, sidecar: &str, response: i64) -> Header {
    let meta = model.describe();
    let get = |k: &str| {
        meta.iter()
            .find(|(key, _)| key == k)
            .map(|(_, v)| v.clone())
            .unwrap_or_default()
    };
    let clip = |s: String| -> String { s.chars().take(80).collect() };
    Header {
        id_lines: [
            clip(format!(
                "tiresweep {} {} {title}",
                env!("CARGO_PKG_VERSION"),
                model.name()
            )),
            clip(get("truncation")),
            clip(format!("drive {}", get("drive"))),
            clip(format!("response {}", get("response"))),
            clip(format!("metadata: {sidecar}")),
        ],
        response: Dof {
            node: response,
            direction: uff::PLUS_Z,
        },
        reference: Dof {
            node: 1,
            direction: uff::PLUS_Z,
        },
    }
}

/// The UFF header of a model's sweep: the mobility at its response node.
pub fn header(model: &Model, sidecar: &str) -> Header {
    header_for(
        model,
        "radial mobility, m/(N s)",
        sidecar,
        response_node(model),
    )
}

/// Writes `MODEL.uff`, one dataset 58.
pub fn write_uff(
    out: &mut Staged,
    model: &Model,
    freqs_hz: &[f64],
    y: &[Complex64],
    encoding: Encoding,
    sidecar: &str,
) -> Result<()> {
    let ds = Dataset58::mobility(&header(model, sidecar), freqs_hz, y);
    let bytes = uff::write(&ds, encoding)?;
    out.write(&format!("{}.uff", model.name()), &bytes)
}
