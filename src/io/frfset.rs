//! A set of measured FRFs for modal identification: every FRF dataset
//! (function type 4) of each UFF file, or one CSV curve per file, as
//! mobility on one frequency grid, arranged responses × references.
//!
//! A **response channel** is a response degree of freedom of one file
//! (a CSV file is one channel); a **reference** is a reference degree of
//! freedom (a CSV file's is unnamed). Every channel must hold an FRF for
//! every reference, exactly once, and every FRF the same frequencies (to
//! 1e-9, relative): otherwise the file and dataset are named.

use super::measured::{self, detect_format, Format};
use super::uff::{self, function_type, Convert, Dof};
use crate::error::{self, Result};
use crate::identify::FrfSet;
use num_complex::Complex64;
use std::path::Path;

/// Where a response channel comes from.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// The file, as given.
    pub file: String,
    /// Its response degree of freedom (UFF), `None` for a CSV file.
    pub response: Option<Dof>,
    /// What it held before it was read as mobility: `mobility`,
    /// `accelerance` or `receptance`, with the UFF numerator type.
    pub held: String,
}

impl Channel {
    /// `FILE` or `FILE (response NODE:DIR)`.
    pub fn label(&self) -> String {
        match self.response {
            Some(d) => format!("{} (response {d})", self.file),
            None => self.file.clone(),
        }
    }
}

/// The FRF set of `paths`, its channels (responses) and references (in
/// order of first appearance).
pub fn load(paths: &[&Path], opts: Convert) -> Result<(FrfSet, Vec<Channel>, Vec<Option<Dof>>)> {
    // (channel, reference, file, dataset label, freqs, values)
    struct Curve {
        channel: usize,
        reference: usize,
        at: String,
        freqs: Vec<f64>,
        y: Vec<Complex64>,
    }
    let mut channels: Vec<Channel> = Vec::new();
    let mut refs: Vec<Option<Dof>> = Vec::new();
    let mut curves: Vec<Curve> = Vec::new();
    for path in paths {
        let name = path.display().to_string();
        let bytes = super::read_limited_bytes(path, super::MAX_MEASURED_BYTES, "measured file")?;
        match detect_format(&name, &bytes) {
            Format::Csv => {
                let m = measured::read_frf(&bytes, &name, uff::Selection::Only, opts)?;
                if !m.phase {
                    return Err(error::file(
                        &name,
                        None,
                        "holds magnitudes (`mag_db`) without `phase_deg`: identification needs the phase",
                    ));
                }
                let r = index_of(&mut refs, None);
                channels.push(Channel {
                    file: name.clone(),
                    response: None,
                    held: format!("csv, {}", opts.csv_quantity.name()),
                });
                curves.push(Curve {
                    channel: channels.len() - 1,
                    reference: r,
                    at: name.clone(),
                    freqs: m.freqs_hz,
                    y: m.mobility,
                });
            }
            Format::Uff => {
                let sets = uff::read(&bytes, &name)?;
                let first = channels.len();
                let mut any = false;
                for (k, ds) in sets.iter().enumerate() {
                    if ds.function_type != function_type::FRF {
                        continue;
                    }
                    any = true;
                    let m = uff::to_mobility(ds, &name, opts)?;
                    let ch = match channels[first..]
                        .iter()
                        .position(|c| c.response == Some(ds.response))
                    {
                        Some(i) => first + i,
                        None => {
                            channels.push(Channel {
                                file: name.clone(),
                                response: Some(ds.response),
                                held: format!(
                                    "uff numerator type {} ({})",
                                    m.numerator,
                                    match m.numerator {
                                        uff::data_type::ACCELERATION => "accelerance",
                                        uff::data_type::DISPLACEMENT => "receptance",
                                        _ => "mobility",
                                    }
                                ),
                            });
                            channels.len() - 1
                        }
                    };
                    let r = index_of(&mut refs, Some(ds.reference));
                    curves.push(Curve {
                        channel: ch,
                        reference: r,
                        at: format!(
                            "{name}, dataset {} (response {}, reference {})",
                            k + 1,
                            ds.response,
                            ds.reference
                        ),
                        freqs: m.freqs_hz,
                        y: m.y,
                    });
                }
                if !any {
                    return Err(error::file(
                        &name,
                        None,
                        "holds no FRF dataset 58 (function type 4)",
                    ));
                }
            }
        }
    }
    for c in &curves {
        if let Some(why) = crate::identify::curve_problem(&c.freqs, &c.y) {
            return Err(error::file(&c.at, None, why));
        }
    }
    let grid = curves[0].freqs.clone();
    for c in &curves[1..] {
        let same = c.freqs.len() == grid.len()
            && c.freqs
                .iter()
                .zip(&grid)
                .all(|(a, b)| (a - b).abs() <= 1e-9 * a.abs().max(b.abs()));
        if !same {
            // Where the grids part: the first bin that differs, or the
            // count where one is a prefix of the other.
            let at = c
                .freqs
                .iter()
                .zip(&grid)
                .position(|(a, b)| (a - b).abs() > 1e-9 * a.abs().max(b.abs()));
            let first_difference = match at {
                Some(k) => format!(
                    "; bin {k} is {} Hz here and {} Hz there",
                    error::num(c.freqs[k]),
                    error::num(grid[k])
                ),
                None => String::new(),
            };
            return Err(error::file(
                &c.at,
                None,
                format!(
                    "its frequencies ({} from {} to {} Hz) are not those of {} ({} from {} to {} Hz){first_difference}: identification needs every FRF on one grid",
                    c.freqs.len(),
                    c.freqs.first().copied().unwrap_or(f64::NAN),
                    c.freqs.last().copied().unwrap_or(f64::NAN),
                    curves[0].at,
                    grid.len(),
                    grid[0],
                    grid[grid.len() - 1]
                ),
            ));
        }
    }
    let (l, m, nf) = (channels.len(), refs.len(), grid.len());
    // The set is a second copy of what was read.
    crate::budget::check(
        "the FRF set",
        Some(16 * (l * m * nf) as u128),
        "the number of FRF files",
    )?;
    let mut slot: Vec<Option<usize>> = vec![None; l * m];
    for (i, c) in curves.iter().enumerate() {
        let s = c.channel * m + c.reference;
        if let Some(j) = slot[s] {
            return Err(error::file(
                &c.at,
                None,
                format!("repeats the FRF of {}", curves[j].at),
            ));
        }
        slot[s] = Some(i);
    }
    for (s, v) in slot.iter().enumerate() {
        if v.is_none() {
            let ch = &channels[s / m];
            let r = refs[s % m].map_or("of a csv file".to_string(), |d| d.to_string());
            return Err(error::file(
                &ch.file,
                None,
                format!(
                    "{} has no FRF for reference {r}, which other FRFs have: every response needs an FRF for every reference (FRFs of different references cannot be mixed otherwise)",
                    ch.label()
                ),
            ));
        }
    }
    let mut data = Vec::with_capacity(l * m * nf);
    for v in slot.iter().flatten() {
        data.extend_from_slice(&curves[*v].y);
    }
    let set = FrfSet::new(grid, l, m, data)?;
    Ok((set, channels, refs))
}

fn index_of(refs: &mut Vec<Option<Dof>>, r: Option<Dof>) -> usize {
    match refs.iter().position(|x| *x == r) {
        Some(i) => i,
        None => {
            refs.push(r);
            refs.len() - 1
        }
    }
}
