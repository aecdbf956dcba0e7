//! A line map's files besides its arrays: the UFF datasets, the `.txt`
//! that describes the arrays, and the two pictures.

use super::{LineImages, LineJob, MapModel};
use crate::error;
use crate::io::Staged;
use crate::map::{LineModel, LineSynth};
use crate::plot::{self, Decimated};
use anyhow::Result;
use num_complex::Complex64;
use std::fmt::Write as _;

use crate::plot::style::LINE_WINDOW_DB;

/// `NAME.uff`: one dataset 58 per grid point, response node = grid index + 1
/// (+Z), the drive reference node 1 (+Z); the ID lines name the `.txt`
/// sidecar with the rest of the metadata.
pub(super) fn write_line_uff(
    job: &LineJob,
    synth: &LineSynth,
    freqs: &[f64],
    columns: Vec<Vec<Complex64>>,
    encoding: crate::io::uff::Encoding,
    out: &mut Staged,
) -> Result<()> {
    use crate::io::uff::{self, Dataset58, Dof, Header};
    let positions = synth.positions(job.model.period());
    let sidecar = format!("{}.txt", job.name);
    let clip = |s: String| -> String { s.chars().take(80).collect() };
    let mut bytes = Vec::new();
    for (j, col) in columns.iter().enumerate() {
        let header = Header {
            id_lines: [
                clip(format!(
                    "tiresweep {} map line ({}) radial mobility, m/(N s)",
                    env!("CARGO_PKG_VERSION"),
                    job.kind.title()
                )),
                clip(job.model.describe()),
                clip(job.notes.join("; ")),
                clip(format!(
                    "grid point {j} of {}: {} = {} {}",
                    job.nx, job.pos.2, positions[j], job.pos.3
                )),
                clip(format!("metadata: {sidecar}")),
            ],
            response: Dof {
                node: j as i64 + 1,
                direction: uff::PLUS_Z,
            },
            reference: Dof {
                node: 1,
                direction: uff::PLUS_Z,
            },
        };
        bytes.extend(uff::write(
            &Dataset58::mobility(&header, freqs, col),
            encoding,
        )?);
    }
    out.write(&format!("{}.uff", job.name), &bytes)
}

/// The `.txt` that describes a line map's arrays.
pub(super) fn line_description(job: &LineJob, backend_desc: &str, params_source: &str) -> String {
    let name = job.name;
    let mut meta = String::new();
    let _ = writeln!(
        meta,
        "# tiresweep {} map line ({})",
        env!("CARGO_PKG_VERSION"),
        job.kind.title()
    );
    let _ = writeln!(meta, "{name}.npy: complex128 [bins, nx], radial mobility Y = v/F in m/(N s) at (bin, grid point)");
    let _ = writeln!(meta, "{name}-k.npy: complex128 [bins, nx], circumferential transform K_q = (1/nx) sum_j Y_j exp(-2 pi i q j / nx), m/(N s), q from -nx/2 (fftshifted)");
    let _ = writeln!(meta, "{name}-freq_hz.npy: float64 [bins], Hz");
    let _ = writeln!(
        meta,
        "{name}-{}.npy: float64 [nx], {}",
        job.pos.2, job.pos.3
    );
    let _ = writeln!(meta, "{name}-{}.npy: float64 [nx], {}", job.k.1, job.k.2);
    let evaluated = match job.model {
        LineModel::Series(_) => backend_desc.to_string(),
        LineModel::RollingPlate { .. } | LineModel::RollingRing { .. } => {
            "cpu-f64, ground-frame sum over the signed orders at speed".into()
        }
        _ => "cpu-f64, closed-form sum over the circumferential order".into(),
    };
    let _ = writeln!(
        meta,
        "truncation: {}; evaluated on: {evaluated}; parameters: {params_source}",
        job.truncation
    );
    for n in &job.notes {
        let _ = writeln!(meta, "{n}");
    }
    meta
}

/// The position-frequency and wavenumber-frequency pictures.
pub(super) fn draw_line(
    job: &LineJob,
    images: &LineImages,
    ks: &[f64],
    freqs: &[f64],
    out: &mut Staged,
) -> Result<()> {
    // Cells centred on the samples they show: rows on their bins, columns
    // on their grid points or wavenumbers.
    let rows = |d: &Decimated| -> Vec<f64> {
        (0..d.values.len())
            .map(|r| freqs[d.row_bin(r).min(freqs.len() - 1)])
            .collect()
    };
    let zmax = images.line.finite_max();
    let model = match job.kind {
        MapModel::Plate => "Plate",
        MapModel::Ring => "Ring",
    };
    let step = job.model.period() * job.pos.1 / job.nx as f64;
    let cols = images.line.values.first().map_or(0, |r| r.len());
    plot::heatmap(
        &out.temp_path(&format!("{}.png", job.name))?,
        &plot::Heatmap {
            title: format!(
                "{model} mobility along the circumference, {}\n{}; {} points",
                job.notes.join("; "),
                job.truncation,
                job.nx
            ),
            x_label: job.pos.0.into(),
            y_label: "frequency (Hz)".into(),
            z_label: format!("|Y| (dB re 1 m/(N s)), {LINE_WINDOW_DB} dB window"),
            x_centres: (0..cols)
                .map(|c| images.line.col_index(c, job.nx) as f64 * step)
                .collect(),
            y_centres: rows(&images.line),
            values: &images.line.values,
            z_range: Some((zmax - LINE_WINDOW_DB, zmax)),
            x_step: (job.kind == MapModel::Ring).then_some(45.0),
            ..Default::default()
        },
    )?;
    let kmin = ks[images.k_lo];
    let kmax = ks[images.k_lo + images.n_kcols - 1];
    let zk = images.k.finite_max();
    let kcols = images.k.values.first().map_or(0, |r| r.len());
    let shown = match job.kind {
        MapModel::Plate => format!(
            "{kmin:.0} ≤ k ≤ {kmax:.0} rad/m shown of |k| ≤ {:.0} rad/m",
            ks[0].abs()
        ),
        MapModel::Ring => format!(
            "orders {kmin:.0} ≤ n ≤ {kmax:.0} shown of |n| ≤ {:.0}",
            ks[0].abs()
        ),
    };
    let symmetry = match (job.speed_km_h, job.kind) {
        (None, MapModel::Ring) => "|K| is even in n".to_string(),
        (None, MapModel::Plate) => "|K| is even in k".to_string(),
        (Some(v), _) => format!(
            "rolling at {} km/h: ±k differ, the backward and forward branches split",
            error::num(v)
        ),
    };
    plot::heatmap(
        &out.temp_path(&format!("{}-dispersion.png", job.name))?,
        &plot::Heatmap {
            title: format!(
                "{model}: wavenumber–frequency transform |K| around the circumference, {shown}\n{} ({symmetry})",
                job.notes.join("; ")
            ),
            x_label: job.k.0.into(),
            y_label: "frequency (Hz)".into(),
            z_label: format!("|K| (dB re 1 m/(N s)), {LINE_WINDOW_DB} dB window"),
            x_centres: (0..kcols)
                .map(|c| ks[images.k_lo + images.k.col_index(c, images.n_kcols)])
                .collect(),
            y_centres: rows(&images.k),
            values: &images.k.values,
            z_range: Some((zk - LINE_WINDOW_DB, zk)),
            hlines: job.cut_ons.clone(),
            ..Default::default()
        },
    )
}
