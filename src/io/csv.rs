//! The CSV formats. Other tools read them, so they are stable:
//!
//! * leading lines starting with `#` carry metadata (model, parameters,
//!   truncation, backend, units);
//! * one header row;
//! * sweep columns `freq_hz,re,im,mag_db,phase_deg` (`re`, `im` in m/(N s),
//!   `mag_db` in dB re 1 m/(N s), `phase_deg` in degrees);
//! * modes columns `model,circ_order,trans_order,branch,freq_hz,loss_factor`;
//! * numbers in Rust's shortest round-trip form.

use super::table::{self, Cell, Column};
use crate::modes::{ModeRow, SpeedRow};
use num_complex::Complex64;
use std::fmt::Write;

/// Phase in degrees, `atan2(Im, Re)`.
pub fn phase_deg(y: Complex64) -> f64 {
    y.im.atan2(y.re).to_degrees()
}

/// Metadata lines: each `(key, value)` becomes `# key: value`.
pub fn metadata(lines: &[(String, String)]) -> String {
    let mut s = String::new();
    for (k, v) in lines {
        let _ = writeln!(s, "# {k}: {v}");
    }
    s
}

/// Header of the sweep CSV.
pub const SWEEP_HEADER: &str = "freq_hz,re,im,mag_db,phase_deg";

/// The columns of the modes table (`modes.csv` and the terminal's).
pub const MODE_COLUMNS: [Column; 6] = [
    Column::text("model", "model", 6),
    Column::int("circ_order", "circ_order", 10),
    Column::int("trans_order", "trans_order", 11),
    Column::text("branch", "branch", 12),
    Column::num("freq_hz", "freq (Hz)", 12, 2),
    Column::num("loss_factor", "loss factor", 11, 4),
];

/// The columns of the modes table at speed.
pub const SPEED_COLUMNS: [Column; 9] = [
    Column::text("model", "model", 6),
    Column::int("circ_order", "circ_order", 10),
    Column::text("direction", "direction", 9),
    Column::int("trans_order", "trans_order", 11),
    Column::text("branch", "branch", 12),
    Column::num("freq_hz", "freq (Hz)", 12, 2),
    Column::num("loss_factor", "loss factor", 11, 4),
    Column::num("rotating_freq_hz", "rotating (Hz)", 15, 2),
    Column::num("rest_freq_hz", "at rest (Hz)", 14, 2),
];

/// A mode's cells, in [`MODE_COLUMNS`]' order.
pub fn mode_cells(r: &ModeRow) -> Vec<Cell> {
    vec![
        r.model.into(),
        r.circ_order.into(),
        r.trans_order.into(),
        r.branch.into(),
        r.freq_hz.into(),
        r.loss_factor.into(),
    ]
}

/// A mode at speed's cells, in [`SPEED_COLUMNS`]' order.
pub fn speed_cells(r: &SpeedRow) -> Vec<Cell> {
    vec![
        r.model.into(),
        r.circ_order.into(),
        r.direction.into(),
        r.trans_order.into(),
        r.branch.into(),
        r.freq_hz.into(),
        r.loss_factor.into(),
        r.rotating_hz.into(),
        r.rest_hz.into(),
    ]
}

/// Units line shared by the sweep files.
pub const SWEEP_UNITS: &str =
    "freq_hz in Hz; re and im (mobility v/F) in m/(N s); mag_db in dB re 1 m/(N s); phase_deg in degrees";

/// A sweep CSV: metadata, header, one row per bin.
pub fn sweep(meta: &[(String, String)], freqs_hz: &[f64], y: &[Complex64]) -> String {
    let mut s = metadata(meta);
    s.push_str(SWEEP_HEADER);
    s.push('\n');
    for (f, y) in freqs_hz.iter().zip(y) {
        let _ = writeln!(
            s,
            "{},{},{},{},{}",
            f,
            y.re,
            y.im,
            crate::modal::level_db(*y),
            phase_deg(*y)
        );
    }
    s
}

/// The modes CSV.
pub fn modes(meta: &[(String, String)], rows: &[ModeRow]) -> String {
    let cells: Vec<Vec<Cell>> = rows.iter().map(mode_cells).collect();
    metadata(meta) + &table::csv(&MODE_COLUMNS, &cells)
}

/// The modes CSV at speed.
pub fn speed_modes(meta: &[(String, String)], rows: &[SpeedRow]) -> String {
    let cells: Vec<Vec<Cell>> = rows.iter().map(speed_cells).collect();
    metadata(meta) + &table::csv(&SPEED_COLUMNS, &cells)
}

/// Parses a sweep CSV back: `(freq_hz, Y)` per row. For tests and for
/// tools that compare runs.
pub fn parse_sweep(text: &str) -> Result<Vec<(f64, Complex64)>, String> {
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    match lines.next() {
        Some(h) if h.starts_with(SWEEP_HEADER) => {}
        other => return Err(format!("expected header `{SWEEP_HEADER}`, found {other:?}")),
    }
    lines
        .enumerate()
        .map(|(i, l)| {
            let v: Vec<&str> = l.split(',').collect();
            let num = |j: usize| -> Result<f64, String> {
                v.get(j)
                    .ok_or_else(|| format!("row {}: missing column {j}", i + 1))?
                    .parse::<f64>()
                    .map_err(|e| format!("row {}: {e}", i + 1))
            };
            Ok((num(0)?, Complex64::new(num(1)?, num(2)?)))
        })
        .collect()
}
