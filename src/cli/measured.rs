//! Comparisons with measured data on the command line: `--measured-frf` on
//! `sweep` (the band comparison), `--measured-modes` on `modes` (the modal
//! comparison). Reading the formats is `crate::io::{uff, measured}`, which
//! mode a measured row means is `problem::Model::mode_at`; this module
//! turns flags into those calls and writes the comparisons.

use crate::io::csv;
use crate::io::measured::{self, BandComparison, MeasuredFrf, MeasuredMode};
use crate::io::uff::{self, Convert};
use crate::modal::level_db;
use crate::model::freq_and_loss;
use crate::problem::Model;
use anyhow::{bail, Context, Result};
use clap::Args;
use num_complex::Complex64;
use std::fmt::Write as _;
use std::path::Path;

/// `--measured-frf` and its options.
#[derive(Debug, Clone, Default, Args)]
pub(super) struct MeasuredFrfArgs {
    /// A measured FRF to compare with: UFF 58/58b (`FILE`, `FILE#K` for the
    /// K-th dataset 58, `FILE@RESP:DIR,REF:DIR` by nodes) or a CSV
    /// `freq_hz,re,im` or `freq_hz,mag_db[,phase_deg]`. The models are
    /// evaluated on its own frequencies (the grid options are then refused).
    #[arg(long, value_name = "FILE")]
    pub measured_frf: Option<String>,
    /// The measured file uses the e^{-i omega t} convention: conjugate it.
    #[arg(long)]
    pub conjugate: bool,
    /// Drop the bins whose measured coherence is below this (0 to 1) from the
    /// band comparison (needs a coherence dataset for the same nodes).
    #[arg(long, value_name = "X")]
    pub min_coherence: Option<f64>,
}

impl MeasuredFrfArgs {
    /// Reads the measured FRF, if one was given; refuses the options that
    /// need one when none was.
    pub fn load(&self) -> Result<Option<MeasuredFrf>> {
        let Some(arg) = &self.measured_frf else {
            if self.conjugate || self.min_coherence.is_some() {
                bail!("--conjugate and --min-coherence apply to a --measured-frf file, and none was given");
            }
            return Ok(None);
        };
        if let Some(c) = self.min_coherence {
            if !(0.0..=1.0).contains(&c) {
                bail!(crate::error::invalid(
                    "min_coherence",
                    c,
                    "must lie between 0 and 1"
                ));
            }
        }
        let (path, selection) = uff::parse_source(arg)?;
        let frf = measured::load_frf(
            Path::new(&path),
            selection,
            Convert {
                conjugate: self.conjugate,
                ..Convert::default()
            },
        )?;
        if frf.freqs_hz.is_empty() {
            bail!("{path}: the measured FRF holds no frequency bin");
        }
        if self.min_coherence.is_some() && frf.coherence.is_none() {
            bail!("--min-coherence needs a coherence dataset for the same nodes in {path}, and it holds none");
        }
        Ok(Some(frf))
    }

    /// The bins kept for the comparison (`None`: all).
    pub fn keep(&self, frf: &MeasuredFrf) -> Option<Vec<bool>> {
        match (self.min_coherence, &frf.coherence) {
            (Some(c), Some(coh)) => Some(measured::coherence_mask(coh, c)),
            _ => None,
        }
    }
}

/// `compare.csv`: for each model, the level difference
/// `20 log10(rms |Y_model| / rms |Y_meas|)` per octave and third-octave band,
/// then per bin.
pub fn compare_csv(
    meta: &[(String, String)],
    frf: &MeasuredFrf,
    keep: Option<&[bool]>,
    models: &[(&str, &[Complex64])],
) -> Result<(String, Vec<(String, BandComparison)>)> {
    let mut all = Vec::new();
    let mut meta = meta.to_vec();
    for (name, y) in models {
        let c = measured::compare_bands(&frf.freqs_hz, y, &frf.mobility, keep)?;
        meta.push((
            format!("{name}_bins_not_compared"),
            format!(
                "{} (0 Hz, or a magnitude that is zero or not finite: no level difference; left out of bands and rows)",
                c.not_compared
            ),
        ));
        all.push((name.to_string(), c));
    }
    let mut text = csv::metadata(&meta);
    text.push_str("model,kind,nominal_hz,lower_hz,upper_hz,bins,diff_db\n");
    for ((name, y), (_, c)) in models.iter().zip(&all) {
        for b in c.octaves.iter().chain(&c.thirds) {
            let kind = match b.kind {
                measured::BandKind::Octave => "octave",
                measured::BandKind::Third => "third",
            };
            let _ = writeln!(
                text,
                "{name},{kind},{},{},{},{},{}",
                b.nominal_hz, b.lower_hz, b.upper_hz, b.bins, b.diff_db
            );
        }
        for (i, (&f, (ym, yx))) in frf
            .freqs_hz
            .iter()
            .zip(y.iter().zip(&frf.mobility))
            .enumerate()
        {
            if keep.is_some_and(|k| !k[i]) || !measured::comparable(f, *ym, *yx) {
                continue;
            }
            let _ = writeln!(
                text,
                "{name},bin,{f},{f},{f},1,{}",
                level_db(*ym) - level_db(*yx)
            );
        }
    }
    Ok((text, all))
}

/// One model's natural frequency (Hz) and loss factor for a measured row;
/// an error naming the row where the model has no such mode.
fn model_mode(model: &Model, m: &MeasuredMode) -> Result<(f64, f64)> {
    model
        .check_orders(m.circ_order, m.trans_order, &super::spell)
        .map_err(|e| anyhow::anyhow!("line {}: {e}", m.line))?;
    Ok(freq_and_loss(model.mode_at(m.circ_order, m.trans_order).0))
}

/// One row of the modal comparison.
pub struct ModeComparison {
    /// The measured row.
    pub measured: MeasuredMode,
    /// Per model: name, frequency (Hz), loss factor.
    pub models: Vec<(&'static str, f64, f64)>,
}

/// Compares a measured modal table with each model. A split doublet (an
/// order measured twice) pairs both rows with the model's degenerate pair.
pub fn compare_modes(
    path: &str,
    table: &[MeasuredMode],
    models: &[Model],
) -> Result<Vec<ModeComparison>> {
    if table.is_empty() {
        bail!("{path}: the modal table holds no mode");
    }
    table
        .iter()
        .map(|m| {
            let mut v = Vec::new();
            for model in models {
                let (f, eta) = model_mode(model, m).with_context(|| path.to_string())?;
                v.push((model.name(), f, eta));
            }
            Ok(ModeComparison {
                measured: m.clone(),
                models: v,
            })
        })
        .collect()
}

/// The comparison as a table for stdout and as `modes-compare.csv`.
pub fn modes_compare_texts(meta: &[(String, String)], rows: &[ModeComparison]) -> (String, String) {
    let mut csv_text = csv::metadata(meta);
    let mut table = String::new();
    let names: Vec<&str> = rows
        .first()
        .map(|r| r.models.iter().map(|m| m.0).collect())
        .unwrap_or_default();
    csv_text.push_str("circ_order,trans_order,doublet,freq_meas_hz,loss_meas");
    let _ = write!(
        table,
        "{:>5} {:>5} {:>7} {:>10} {:>8}",
        "circ", "trans", "doublet", "meas (Hz)", "meas eta"
    );
    for n in &names {
        let _ = write!(
            csv_text,
            ",{n}_freq_hz,{n}_loss,{n}_freq_err_pct,{n}_loss_err_pts"
        );
        let _ = write!(
            table,
            " {:>11} {:>9} {:>8} {:>9}",
            format!("{n} (Hz)"),
            format!("{n} eta"),
            "df (%)",
            "deta (pt)"
        );
    }
    csv_text.push('\n');
    table.push('\n');
    let mut sq: Vec<(f64, f64)> = vec![(0.0, 0.0); names.len()];
    for r in rows {
        let m = &r.measured;
        let doublet = match m.doublet {
            Some(measured::Doublet::Lower) => "lower",
            Some(measured::Doublet::Upper) => "upper",
            None => "-",
        };
        let _ = write!(
            csv_text,
            "{},{},{doublet},{},{}",
            m.circ_order, m.trans_order, m.freq_hz, m.loss_factor
        );
        let _ = write!(
            table,
            "{:>5} {:>5} {:>7} {:>10.2} {:>8.4}",
            m.circ_order, m.trans_order, doublet, m.freq_hz, m.loss_factor
        );
        for (k, (_, f, eta)) in r.models.iter().enumerate() {
            let df = 100.0 * (f - m.freq_hz) / m.freq_hz;
            let de = 100.0 * (eta - m.loss_factor);
            sq[k].0 += df * df;
            sq[k].1 += de * de;
            let _ = write!(csv_text, ",{f},{eta},{df},{de}");
            let _ = write!(table, " {:>11.2} {:>9.4} {:>8.2} {:>9.2}", f, eta, df, de);
        }
        csv_text.push('\n');
        table.push('\n');
    }
    let n = rows.len().max(1) as f64;
    for (k, name) in names.iter().enumerate() {
        let _ = writeln!(
            table,
            "{name}: rms frequency error {:.2} %, rms loss-factor error {:.2} percentage points",
            (sq[k].0 / n).sqrt(),
            (sq[k].1 / n).sqrt()
        );
    }
    (table, csv_text)
}

/// A model's modes for the comparison picture: `(order, Hz, loss factor)`.
pub type ModePointsOf = Vec<(usize, f64, f64)>;

/// The model curves of the modal comparison picture: per model, the
/// circumferential orders and each order's natural frequency (Hz) and loss
/// factor, over the measured orders' range (transverse order 1).
pub fn mode_curves(models: &[Model], table: &[MeasuredMode]) -> Vec<(&'static str, ModePointsOf)> {
    let top = table.iter().map(|m| m.circ_order).max().unwrap_or(1) + 1;
    models
        .iter()
        .map(|model| {
            let pts = (0..=top)
                .filter_map(|n| {
                    let probe = MeasuredMode {
                        circ_order: n,
                        trans_order: 1,
                        freq_hz: 1.0,
                        loss_factor: 0.0,
                        doublet: None,
                        line: 0,
                    };
                    model_mode(model, &probe).ok().map(|(f, e)| (n, f, e))
                })
                .filter(|&(n, _, _)| n >= 1 || matches!(model, Model::Plate(_)))
                .collect();
            (model.name(), pts)
        })
        .collect()
}
