//! The CSV formats. Other tools read them, so they are stable:
//!
//! * leading lines starting with `#` carry metadata (model, parameters,
//!   truncation, backend, units);
//! * one header row;
//! * sweep columns `freq_hz,re,im,mag_db,phase_deg` (`re`, `im` in m/(N s),
//!   `mag_db` in dB re 1 m/(N s), `phase_deg` in degrees);
//! * modes columns `model,circ_order,trans_order,branch,freq_hz,loss_factor`;
//! * numbers in Rust's shortest round-trip form.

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

/// Header of the modes CSV.
pub const MODES_HEADER: &str = "model,circ_order,trans_order,branch,freq_hz,loss_factor";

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
pub fn modes(meta: &[(String, String)], rows: &[crate::modes::ModeRow]) -> String {
    let mut s = metadata(meta);
    s.push_str(MODES_HEADER);
    s.push('\n');
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{}",
            r.model, r.circ_order, r.trans_order, r.branch, r.freq_hz, r.loss_factor
        );
    }
    s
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
