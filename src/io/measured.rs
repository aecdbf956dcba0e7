//! Measured data: a frequency response (CSV or UFF), a modal table (CSV),
//! and the band-by-band level difference between a model curve and a
//! measured one.
//!
//! # Frequency response
//!
//! * **CSV**: lines starting with `#` are comments; one header row names
//!   the comma-separated columns: `freq_hz` (Hz) and either `re`, `im`
//!   (mobility, m/(N s)) or `mag_db` (dB re 1 m/(N s)) with an optional
//!   `phase_deg` (degrees; 0 when absent), and optionally `coherence`
//!   (0 to 1). Where both `re, im` and `mag_db` are present (tiresweep's own
//!   sweep CSV, `freq_hz,re,im,mag_db,phase_deg`), `re, im` are read.
//!   Other columns are refused.
//! * **UFF**: a dataset 58 FRF ([`uff`]), chosen by a [`Selection`] and
//!   converted to mobility by [`uff::to_mobility`] (accelerance and
//!   receptance included). A coherence curve comes along when the file
//!   holds one coherence dataset (function type 6) with the FRF's response
//!   and reference degrees of freedom and abscissa.
//!
//! The format is told by the extension (`.csv`, `.txt`; `.uff`, `.unv`)
//! and otherwise by the content (a UFF file starts with a line `-1`).
//! Frequencies come out strictly increasing, finite and ≥ 0; mobility in
//! m/(N s) with time dependence `e^{+iωt}` (docs/model.md §1), conjugated
//! on request for data of the `e^{-iωt}` convention.
//!
//! # Modal table
//!
//! CSV with `#` comments and a header row: `circ_order`, optional
//! `trans_order` (default 1), `freq_hz`, and exactly one damping column:
//! `loss_factor`, `loss_factor_pct`, `damping_ratio` or
//! `damping_ratio_pct`, read as the loss factor `η = 2ζ` (docs/model.md
//! §1, §8). An order may appear twice, a split doublet: both rows are kept
//! and marked.
//!
//! # Bands
//!
//! Base-10 bands (IEC 61260-1): third-octave band `k` has the exact centre
//! `10^(k/10)` Hz and edges `centre · 10^(±1/20)`; octave band `j` the
//! centre `10^(3j/10)` Hz and edges `centre · 10^(±3/20)` (it spans the
//! thirds `3j − 1 ..= 3j + 1`). Bands are labelled by their ISO 266 nominal
//! centres (…, 31.5, 63, 125, 250, 500, 1000, … Hz). A bin at `f` belongs
//! to the band with `lower ≤ f < upper`; 0 Hz belongs to none. Per band
//! with at least one kept bin, the level difference is
//! `20 log10(rms|Y_model| / rms|Y_meas|)` over its kept bins, in dB.

use crate::error::{self, invalid, Result};
use crate::io::uff::{self, function_type, Convert, Dataset58, Selection};
use num_complex::Complex64;
use std::collections::BTreeMap;
use std::path::Path;

/// A measured frequency response as mobility.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredFrf {
    /// Frequencies, Hz: strictly increasing, finite, ≥ 0.
    pub freqs_hz: Vec<f64>,
    /// Mobility, m/(N s), `e^{+iωt}`.
    pub mobility: Vec<Complex64>,
    /// Coherence per frequency (0 to 1), when the file holds one.
    pub coherence: Option<Vec<f64>>,
    /// A 0 Hz accelerance bin was dropped (no mobility there).
    pub dropped_zero_hz: bool,
    /// The values carry their phase (false for a CSV of `mag_db` alone,
    /// read as real and positive).
    pub phase: bool,
    /// What was read, for metadata: the columns, or the dataset, its
    /// degrees of freedom and what it held.
    pub source: String,
}

/// A file format of measured responses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Comma-separated values.
    Csv,
    /// Universal File Format, datasets 58 and 58b.
    Uff,
}

/// The format of a file, by its extension, else by its content.
pub fn detect_format(name: &str, bytes: &[u8]) -> Format {
    let ext = Path::new(name)
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("csv" | "txt") => return Format::Csv,
        Some("uff" | "unv") => return Format::Uff,
        _ => {}
    }
    let first = bytes
        .split(|&b| b == b'\n')
        .map(|l| l.trim_ascii())
        .find(|l| !l.is_empty());
    if first == Some(b"-1") {
        Format::Uff
    } else {
        Format::Csv
    }
}

fn read_bytes(path: &Path) -> Result<(Vec<u8>, String)> {
    let bytes = super::read_limited_bytes(path, super::MAX_MEASURED_BYTES, "measured file")?;
    Ok((bytes, path.display().to_string()))
}

/// The text of a measured file's bytes, a byte-order mark at its start
/// dropped; not UTF-8 is an error naming the line.
fn utf8<'a>(bytes: &'a [u8], name: &str) -> Result<&'a str> {
    std::str::from_utf8(bytes)
        .map(super::strip_bom)
        .map_err(|e| {
            let line = bytes
                .get(..e.valid_up_to())
                .map_or(0, |b| b.iter().filter(|&&c| c == b'\n').count())
                + 1;
            error::file(name, Some(line), "not utf-8 text")
        })
}

/// Reads a measured frequency response file (see the module doc).
pub fn load_frf(path: &Path, selection: Selection, opts: Convert) -> Result<MeasuredFrf> {
    let (bytes, name) = read_bytes(path)?;
    read_frf(&bytes, &name, selection, opts)
}

/// A measured frequency response from a file's bytes; `name` is the file
/// as the user gave it, for messages. A selection other than
/// [`Selection::Only`] applies to UFF files only.
pub fn read_frf(
    bytes: &[u8],
    name: &str,
    selection: Selection,
    opts: Convert,
) -> Result<MeasuredFrf> {
    match detect_format(name, bytes) {
        Format::Uff => read_uff_frf(bytes, name, selection, opts),
        Format::Csv => {
            if selection != Selection::Only {
                return Err(error::file(
                    name,
                    None,
                    "a csv file holds one curve: `#K` and `@resp:dir,ref:dir` select uff datasets",
                ));
            }
            read_csv_frf(utf8(bytes, name)?, name, opts)
        }
    }
}

fn read_uff_frf(
    bytes: &[u8],
    name: &str,
    selection: Selection,
    opts: Convert,
) -> Result<MeasuredFrf> {
    let sets = uff::read(bytes, name)?;
    let frf = uff::select(&sets, selection, name)?;
    let m = uff::to_mobility(frf, name, opts)?;
    let coherence = coherence_for(&sets, frf, name, m.dropped_zero_hz)?;
    let held = match m.numerator {
        uff::data_type::ACCELERATION => "accelerance",
        uff::data_type::DISPLACEMENT => "receptance",
        _ => "mobility",
    };
    let index = frf.origin.map_or(0, |o| o.index);
    Ok(MeasuredFrf {
        freqs_hz: m.freqs_hz,
        mobility: m.y,
        coherence,
        dropped_zero_hz: m.dropped_zero_hz,
        phase: true,
        source: format!(
            "uff dataset {index}: response {}, reference {}, {held}{}",
            frf.response,
            frf.reference,
            if opts.conjugate { ", conjugated" } else { "" }
        ),
    })
}

/// The coherence dataset of the FRF's degrees of freedom, if there is one.
fn coherence_for(
    sets: &[Dataset58],
    frf: &Dataset58,
    name: &str,
    dropped_zero_hz: bool,
) -> Result<Option<Vec<f64>>> {
    let mut it = uff::with_dofs(sets, function_type::COHERENCE, frf.response, frf.reference);
    let Some(c) = it.next() else {
        return Ok(None);
    };
    if let Some(other) = it.next() {
        return Err(other.error(
            name,
            6,
            format!(
                "a second coherence dataset for response {}, reference {}",
                frf.response, frf.reference
            ),
        ));
    }
    let same = c.x.len() == frf.x.len()
        && c.x
            .iter()
            .zip(&frf.x)
            .all(|(a, b)| (a - b).abs() <= 1e-9 * a.abs().max(b.abs()));
    if !same {
        return Err(c.error(
            name,
            7,
            "the coherence's abscissa is not the frf's (same points, same frequencies)",
        ));
    }
    let mut out = Vec::with_capacity(c.y.len());
    for (k, (&x, v)) in c.x.iter().zip(&c.y).enumerate() {
        if v.im != 0.0 || !(0.0..=1.0).contains(&v.re) {
            return Err(c.error(
                name,
                12,
                format!(
                    "coherence of point {} is {v}, not a real number from 0 to 1",
                    k + 1
                ),
            ));
        }
        if !(dropped_zero_hz && x == 0.0) {
            out.push(v.re);
        }
    }
    Ok(Some(out))
}

/// A CSV table: header names and numbered rows, comments and blank lines
/// skipped. Each row has the header's field count.
struct Table {
    columns: Vec<String>,
    rows: Vec<(usize, Vec<String>)>,
}

impl Table {
    fn parse(text: &str, name: &str, known: &[&str]) -> Result<Self> {
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let Some((hline, header)) = lines.next() else {
            return Err(error::file(name, None, "holds no header row"));
        };
        let columns: Vec<String> = header.split(',').map(|c| c.trim().to_string()).collect();
        for (i, c) in columns.iter().enumerate() {
            if !known.contains(&c.as_str()) {
                return Err(error::file(
                    name,
                    Some(hline),
                    format!("unknown column `{c}` (known: {})", known.join(", ")),
                ));
            }
            if columns[..i].contains(c) {
                return Err(error::file(
                    name,
                    Some(hline),
                    format!("column `{c}` appears twice"),
                ));
            }
        }
        let mut rows = Vec::new();
        for (n, l) in lines {
            let fields: Vec<String> = l.split(',').map(|f| f.trim().to_string()).collect();
            if fields.len() != columns.len() {
                return Err(error::file(
                    name,
                    Some(n),
                    format!(
                        "row holds {} fields, the header names {}: wrong field count",
                        fields.len(),
                        columns.len()
                    ),
                ));
            }
            rows.push((n, fields));
        }
        if rows.is_empty() {
            return Err(error::file(
                name,
                Some(hline),
                "no data rows after the header",
            ));
        }
        Ok(Self { columns, rows })
    }

    fn index(&self, column: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == column)
    }
}

/// A finite number from a CSV field.
fn number(name: &str, line: usize, column: &str, field: Option<&String>) -> Result<f64> {
    let f = field.map_or("", String::as_str);
    let v: f64 = f
        .parse()
        .map_err(|_| error::file(name, Some(line), format!("{column} `{f}` is not a number")))?;
    if !v.is_finite() {
        return Err(error::file(
            name,
            Some(line),
            format!("{column} `{f}` is not finite"),
        ));
    }
    Ok(v)
}

fn read_csv_frf(text: &str, name: &str, opts: Convert) -> Result<MeasuredFrf> {
    const KNOWN: [&str; 6] = ["freq_hz", "re", "im", "mag_db", "phase_deg", "coherence"];
    let t = Table::parse(text, name, &KNOWN)?;
    let Some(f_col) = t.index("freq_hz") else {
        return Err(error::file(name, None, "no `freq_hz` column"));
    };
    let (re, im, mag, phase) = (
        t.index("re"),
        t.index("im"),
        t.index("mag_db"),
        t.index("phase_deg"),
    );
    enum Value {
        Cartesian(usize, usize),
        Polar(usize, Option<usize>),
    }
    let value = match (re, im, mag) {
        (Some(r), Some(i), _) => Value::Cartesian(r, i),
        (Some(_), None, _) | (None, Some(_), _) => {
            return Err(error::file(name, None, "`re` and `im` come together"))
        }
        (None, None, Some(m)) => Value::Polar(m, phase),
        (None, None, None) => {
            return Err(error::file(
                name,
                None,
                "needs columns `re, im` or `mag_db` (with an optional `phase_deg`)",
            ))
        }
    };
    let coh = t.index("coherence");
    let mut out = MeasuredFrf {
        freqs_hz: Vec::with_capacity(t.rows.len()),
        mobility: Vec::with_capacity(t.rows.len()),
        coherence: coh.map(|_| Vec::with_capacity(t.rows.len())),
        dropped_zero_hz: false,
        phase: !matches!(value, Value::Polar(_, None)),
        source: String::new(),
    };
    for (n, row) in &t.rows {
        let num = |c: usize| number(name, *n, &t.columns[c], row.get(c));
        let f = num(f_col)?;
        if f < 0.0 {
            return Err(error::file(
                name,
                Some(*n),
                format!("freq_hz {f} is negative"),
            ));
        }
        if f > crate::grid::MAX_FREQ_HZ {
            return Err(error::file(
                name,
                Some(*n),
                format!(
                    "freq_hz {} is above {:e} Hz",
                    error::num(f),
                    crate::grid::MAX_FREQ_HZ
                ),
            ));
        }
        if let Some(&prev) = out.freqs_hz.last() {
            if f <= prev {
                return Err(error::file(
                    name,
                    Some(*n),
                    format!("freq_hz {f} is not above the row before ({prev})"),
                ));
            }
        }
        let y = match value {
            Value::Cartesian(r, i) => Complex64::new(num(r)?, num(i)?),
            Value::Polar(m, p) => {
                let phase = match p {
                    Some(p) => num(p)?.to_radians(),
                    None => 0.0,
                };
                Complex64::from_polar(10f64.powf(num(m)? / 20.0), phase)
            }
        };
        if !(y.norm() <= MAX_MOBILITY) {
            return Err(error::file(
                name,
                Some(*n),
                format!(
                    "the value is a magnitude of {}, above {MAX_MOBILITY:e} (in the file's units) or not a finite number",
                    error::num(y.norm())
                ),
            ));
        }
        let y = if opts.conjugate { y.conj() } else { y };
        let Some(y) = opts.csv_quantity.to_mobility(f, y) else {
            out.dropped_zero_hz = true;
            continue;
        };
        out.freqs_hz.push(f);
        out.mobility.push(y);
        if let (Some(c), Some(list)) = (coh, out.coherence.as_mut()) {
            let g = num(c)?;
            if !(0.0..=1.0).contains(&g) {
                return Err(error::file(
                    name,
                    Some(*n),
                    format!("coherence {g} is not from 0 to 1"),
                ));
            }
            list.push(g);
        }
    }
    let used: Vec<&str> = match value {
        Value::Cartesian(..) => vec!["freq_hz", "re", "im"],
        Value::Polar(_, Some(_)) => vec!["freq_hz", "mag_db", "phase_deg"],
        Value::Polar(_, None) => vec!["freq_hz", "mag_db"],
    };
    out.source = format!(
        "csv columns {}{}{}{}",
        used.join(", "),
        if coh.is_some() { ", coherence" } else { "" },
        match opts.csv_quantity {
            uff::Quantity::Mobility => String::new(),
            q => format!(", {} converted to mobility", q.name()),
        },
        if opts.conjugate { ", conjugated" } else { "" }
    );
    Ok(out)
}

// ---------------------------------------------------------------- modal table

/// Which member of a split doublet a row is, by frequency.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Doublet {
    /// The lower frequency of the pair.
    Lower,
    /// The upper frequency of the pair.
    Upper,
}

/// One row of a measured modal table.
#[derive(Debug, Clone, PartialEq)]
pub struct MeasuredMode {
    /// Circumferential order.
    pub circ_order: usize,
    /// Transverse order (1 when the table has no such column).
    pub trans_order: usize,
    /// Natural frequency, Hz (> 0).
    pub freq_hz: f64,
    /// Modal loss factor η (= 2ζ), 1.
    pub loss_factor: f64,
    /// Set when the order appears twice (a split doublet).
    pub doublet: Option<Doublet>,
    /// Line of the row in the file.
    pub line: usize,
}

/// Reads a modal table file (see the module doc).
pub fn load_modal_table(path: &Path) -> Result<Vec<MeasuredMode>> {
    let (bytes, name) = read_bytes(path)?;
    read_modal_table(utf8(&bytes, &name)?, &name)
}

/// The largest magnitude a measured FRF value may have, in its file's
/// units: far beyond any receptance, mobility or accelerance of a tire
/// (about 1e-3 m/(N s)), far inside f64 once squared and summed.
pub const MAX_MOBILITY: f64 = crate::identify::MAX_FRF;

/// The largest loss factor a measured mode may have (a damping ratio of
/// 5): beyond it a peak is no resonance a modal analysis identifies.
pub const MAX_LOSS_FACTOR: f64 = 10.0;

/// A modal table from its text; `name` is the file for messages. Rows
/// keep the file's order; frequencies lie in `(0, 1e9]` Hz, orders at most
/// [`crate::model::MAX_ORDER`], loss factors in `[0, 10]`.
pub fn read_modal_table(text: &str, name: &str) -> Result<Vec<MeasuredMode>> {
    let text = super::strip_bom(text);
    const DAMPING: [(&str, f64); 4] = [
        ("loss_factor", 1.0),
        ("loss_factor_pct", 0.01),
        ("damping_ratio", 2.0),
        ("damping_ratio_pct", 0.02),
    ];
    let known = ["circ_order", "trans_order", "freq_hz"]
        .into_iter()
        .chain(DAMPING.iter().map(|d| d.0))
        .collect::<Vec<_>>();
    let t = Table::parse(text, name, &known)?;
    let need = |c: &str| {
        t.index(c)
            .ok_or_else(|| error::file(name, None, format!("no `{c}` column")))
    };
    let circ = need("circ_order")?;
    let freq = need("freq_hz")?;
    let trans = t.index("trans_order");
    let damping: Vec<(usize, f64)> = DAMPING
        .iter()
        .filter_map(|&(c, factor)| t.index(c).map(|i| (i, factor)))
        .collect();
    let [(damp, factor)] = damping[..] else {
        return Err(error::file(
            name,
            None,
            format!(
                "needs exactly one damping column of {}; found {}",
                DAMPING.map(|d| d.0).join(", "),
                damping.len()
            ),
        ));
    };
    let order = |n: usize, row: &[String], c: usize| -> Result<usize> {
        let f = row.get(c).map_or("", String::as_str);
        let v: usize = f.parse().map_err(|_| {
            error::file(
                name,
                Some(n),
                format!("{} `{f}` is not an order (an integer ≥ 0)", t.columns[c]),
            )
        })?;
        if v > crate::model::MAX_ORDER {
            return Err(error::file(
                name,
                Some(n),
                format!(
                    "{} {v} is above {}, the highest order a model takes",
                    t.columns[c],
                    crate::model::MAX_ORDER
                ),
            ));
        }
        Ok(v)
    };
    let mut modes = Vec::with_capacity(t.rows.len());
    for (n, row) in &t.rows {
        let freq_hz = number(name, *n, "freq_hz", row.get(freq))?;
        if !(freq_hz > 0.0 && freq_hz <= crate::grid::MAX_FREQ_HZ) {
            return Err(error::file(
                name,
                Some(*n),
                format!(
                    "freq_hz {} is not above 0 and at most {:e} Hz",
                    error::num(freq_hz),
                    crate::grid::MAX_FREQ_HZ
                ),
            ));
        }
        let d = number(name, *n, &t.columns[damp], row.get(damp))?;
        if d < 0.0 {
            return Err(error::file(
                name,
                Some(*n),
                format!("{} {d} is negative", t.columns[damp]),
            ));
        }
        if d * factor > MAX_LOSS_FACTOR {
            return Err(error::file(
                name,
                Some(*n),
                format!(
                    "{} {} is a loss factor of {}, above {MAX_LOSS_FACTOR}: not a resonance a modal table can hold",
                    t.columns[damp],
                    error::num(d),
                    error::num(d * factor)
                ),
            ));
        }
        modes.push(MeasuredMode {
            circ_order: order(*n, row, circ)?,
            trans_order: match trans {
                Some(c) => order(*n, row, c)?,
                None => 1,
            },
            freq_hz,
            loss_factor: d * factor,
            doublet: None,
            line: *n,
        });
    }
    let mut by_order: BTreeMap<(usize, usize), Vec<usize>> = BTreeMap::new();
    for (i, m) in modes.iter().enumerate() {
        by_order
            .entry((m.circ_order, m.trans_order))
            .or_default()
            .push(i);
    }
    for ((c, tr), rows) in by_order {
        match rows[..] {
            [_] => {}
            [a, b] => {
                let (lo, hi) = if modes[b].freq_hz < modes[a].freq_hz {
                    (b, a)
                } else {
                    (a, b)
                };
                modes[lo].doublet = Some(Doublet::Lower);
                modes[hi].doublet = Some(Doublet::Upper);
            }
            _ => {
                let lines: Vec<String> = rows.iter().map(|&i| modes[i].line.to_string()).collect();
                return Err(error::file(
                    name,
                    rows.get(2).map(|&i| modes[i].line),
                    format!(
                        "order ({c}, {tr}) appears {} times (lines {}); at most twice, a split doublet",
                        rows.len(),
                        lines.join(", ")
                    ),
                ));
            }
        }
    }
    Ok(modes)
}

// ---------------------------------------------------------------- bands

/// Octave or third-octave.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BandKind {
    /// Octave band, edges `centre · 10^(±3/20)`.
    Octave,
    /// Third-octave band, edges `centre · 10^(±1/20)`.
    Third,
}

/// The level difference in one band.
#[derive(Debug, Clone, PartialEq)]
pub struct Band {
    /// Octave or third.
    pub kind: BandKind,
    /// ISO 266 nominal centre, Hz (31.5, 63, 125, …).
    pub nominal_hz: f64,
    /// Exact centre, Hz.
    pub centre_hz: f64,
    /// Lower edge, Hz (inclusive).
    pub lower_hz: f64,
    /// Upper edge, Hz (exclusive).
    pub upper_hz: f64,
    /// Bins counted (kept by the mask).
    pub bins: usize,
    /// `20 log10(rms|Y_model| / rms|Y_meas|)`, dB, over comparable bins
    /// (both rms above zero).
    pub diff_db: f64,
}

/// Octave and third-octave comparisons, each in ascending frequency.
#[derive(Debug, Clone, PartialEq)]
pub struct BandComparison {
    /// Octave bands with at least one kept bin.
    pub octaves: Vec<Band>,
    /// Third-octave bands with at least one kept bin.
    pub thirds: Vec<Band>,
    /// Kept bins that could not be compared ([`comparable`]: 0 Hz, or a
    /// magnitude that is zero or not finite on either side), left out of
    /// every band and counted here.
    pub not_compared: usize,
}

/// A bin whose level difference exists: above 0 Hz, both magnitudes finite
/// and above zero (a 0 Hz row of an export, an all-zero FRF are not).
pub fn comparable(freq_hz: f64, model: Complex64, measured: Complex64) -> bool {
    let ok = |y: Complex64| {
        let a = y.norm();
        a > 0.0 && a.is_finite()
    };
    freq_hz > 0.0 && ok(model) && ok(measured)
}

/// ISO 266 nominal value of the third-octave centre `10^(k/10)`.
fn nominal(k: i64) -> f64 {
    const MANTISSA_X100: [f64; 10] = [
        100.0, 125.0, 160.0, 200.0, 250.0, 315.0, 400.0, 500.0, 630.0, 800.0,
    ];
    let m = MANTISSA_X100[k.rem_euclid(10) as usize];
    let e = k.div_euclid(10) - 2;
    if e >= 0 {
        m * 10f64.powi(e as i32)
    } else {
        m / 10f64.powi(-e as i32)
    }
}

/// The bands of `sums`, each `(Σ|Y_model|², Σ|Y_meas|², bins)` of data
/// divided by `2^k_model` and `2^k_meas` ([`crate::modal::square_scale_exp`]).
fn bands(
    kind: BandKind,
    sums: BTreeMap<i64, (f64, f64, usize)>,
    (k_model, k_meas): (i32, i32),
) -> Vec<Band> {
    let step = match kind {
        BandKind::Octave => 3,
        BandKind::Third => 1,
    };
    sums.into_iter()
        .map(|(j, (model, meas, bins))| {
            let k = j * step;
            let centre = 10f64.powf(k as f64 / 10.0);
            let half = 10f64.powf(step as f64 / 20.0);
            Band {
                kind,
                nominal_hz: nominal(k),
                centre_hz: centre,
                lower_hz: centre / half,
                upper_hz: centre * half,
                bins,
                diff_db: 10.0 * (model / meas).log10()
                    + if k_model == k_meas {
                        0.0
                    } else {
                        20.0 * f64::from(k_model - k_meas) * std::f64::consts::LOG10_2
                    },
            }
        })
        .collect()
}

/// Keeps the bins whose coherence is at least `threshold`.
pub fn coherence_mask(coherence: &[f64], threshold: f64) -> Vec<bool> {
    coherence.iter().map(|&g| g >= threshold).collect()
}

/// Per octave and third-octave band, the level difference between a model
/// and a measured curve on the same frequencies (Hz, finite, ≥ 0), over
/// the bins `keep` marks (all when `None`; see [`coherence_mask`]).
pub fn compare_bands(
    freqs_hz: &[f64],
    model: &[Complex64],
    measured: &[Complex64],
    keep: Option<&[bool]>,
) -> Result<BandComparison> {
    let n = freqs_hz.len();
    for (what, len) in [
        ("model", model.len()),
        ("measured", measured.len()),
        ("mask", keep.map_or(n, <[bool]>::len)),
    ] {
        if len != n {
            return Err(invalid(
                what,
                len,
                &format!("must hold one value per frequency ({n})"),
            ));
        }
    }
    if let Some(f) = freqs_hz.iter().find(|f| !(f.is_finite() && **f >= 0.0)) {
        return Err(invalid("frequency", f, "must be finite and >= 0 Hz"));
    }
    // Each side scaled by a power of two near its size, so that data of any
    // scale (1e±300) give the level differences they give at unit scale.
    let kept =
        |i: usize| keep.is_none_or(|k| k[i]) && comparable(freqs_hz[i], model[i], measured[i]);
    let largest = |y: &[Complex64]| {
        (0..n)
            .filter(|&i| kept(i))
            .fold(0.0f64, |m, i| m.max(y[i].norm()))
    };
    let scales = (
        crate::modal::square_scale_exp(largest(model)),
        crate::modal::square_scale_exp(largest(measured)),
    );
    let sq = |y: Complex64, k: i32| crate::modal::scale_pow2(y, k).norm_sqr();
    let mut octaves = BTreeMap::new();
    let mut thirds = BTreeMap::new();
    let mut not_compared = 0;
    for (i, &f) in freqs_hz.iter().enumerate() {
        if keep.is_some_and(|k| !k[i]) {
            continue;
        }
        if !comparable(f, model[i], measured[i]) {
            not_compared += 1;
            continue;
        }
        let decidb = 10.0 * f.log10();
        let third = (decidb + 0.5).floor() as i64;
        let octave = (decidb / 3.0 + 0.5).floor() as i64;
        let (ym, yd) = (sq(model[i], scales.0), sq(measured[i], scales.1));
        for (map, j) in [(&mut octaves, octave), (&mut thirds, third)] {
            let e: &mut (f64, f64, usize) = map.entry(j).or_default();
            e.0 += ym;
            e.1 += yd;
            e.2 += 1;
        }
    }
    Ok(BandComparison {
        octaves: bands(BandKind::Octave, octaves, scales),
        thirds: bands(BandKind::Third, thirds, scales),
        not_compared,
    })
}
