//! Fixed-width Fortran fields: `Ew.d` reals as the writer prints them, the
//! columns of a line as the reader takes them (blank integers read 0, `D`
//! exponents accepted), the field widths of record 12's data lines, and
//! [`At`], a line's context whose field readers name the file, the dataset
//! and the line in their errors.

use crate::error::{self, Error, Result};

/// `v` as a Fortran `Ew.d` field: `d` decimals, `E±xx` exponent, right
/// aligned in `width` columns.
pub(super) fn fortran_e(v: f64, width: usize, decimals: usize) -> String {
    let s = format!("{v:.decimals$e}");
    let body = match s.split_once('e') {
        Some((mantissa, exp)) => {
            let (sign, digits) = match exp.strip_prefix('-') {
                Some(d) => ('-', d),
                None => ('+', exp),
            };
            format!("{mantissa}E{sign}{digits:0>2}")
        }
        None => s,
    };
    format!("{body:>width$}")
}

/// A value as it reads back from its Fortran field.
pub(super) fn printed(v: f64, width: usize, decimals: usize) -> f64 {
    parse_real(&fortran_e(v, width, decimals)).unwrap_or(f64::NAN)
}

/// A Fortran real: `E` or `D` exponent, surrounding blanks.
pub(super) fn parse_real(field: &str) -> Option<f64> {
    field.trim().replace(['D', 'd'], "E").parse().ok()
}

/// The field widths of one data line of record 12: `6E13.5` for single
/// precision; in double precision `4E20.12` (even abscissa),
/// `2(E13.5,E20.12)` (uneven, real) or `E13.5,2E20.12` (uneven, complex).
pub(super) fn data_widths(single: bool, even: bool, complex: bool) -> &'static [usize] {
    match (single, even, complex) {
        (true, _, _) => &[13; 6],
        (false, true, _) => &[20; 4],
        (false, false, false) => &[13, 20, 13, 20],
        (false, false, true) => &[13, 20, 20],
    }
}

/// The decimals of a data field of `width` columns: E13.5 or E20.12.
pub(super) fn data_decimals(width: usize) -> usize {
    if width == 13 {
        5
    } else {
        12
    }
}

/// Bytes as text, invalid UTF-8 replaced.
pub(super) fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Bytes without leading and trailing ASCII white space.
pub(super) fn trim(b: &[u8]) -> &[u8] {
    let start = b.iter().position(|c| !c.is_ascii_whitespace());
    let end = b.iter().rposition(|c| !c.is_ascii_whitespace());
    match (start, end) {
        (Some(s), Some(e)) => &b[s..=e],
        _ => &[],
    }
}

/// A line `-1`: a dataset's opening or closing delimiter.
pub(super) fn is_end(line: &[u8]) -> bool {
    trim(line) == b"-1"
}

/// Columns `[start, start + width)` of a line, blank past its end.
pub(super) fn column(line: &[u8], start: usize, width: usize) -> String {
    let end = (start + width).min(line.len());
    line.get(start..end).map(text).unwrap_or_default()
}

/// A numbered line's context for messages.
pub(super) struct At<'a> {
    /// The file, for messages.
    pub name: &'a str,
    /// The dataset's number among the file's datasets 58, from 1.
    pub dataset: usize,
    /// The line that errors name.
    pub line: usize,
}

impl At<'_> {
    pub(super) fn err(&self, reason: impl std::fmt::Display) -> Error {
        error::file(
            self.name,
            Some(self.line),
            format!("dataset {}: {reason}", self.dataset),
        )
    }

    /// An integer field; blank reads 0, as in Fortran.
    pub(super) fn int(&self, line: &[u8], start: usize, width: usize, what: &str) -> Result<i64> {
        let f = column(line, start, width);
        let t = f.trim();
        if t.is_empty() {
            return Ok(0);
        }
        t.parse()
            .map_err(|_| self.err(format!("{what} `{t}` is not an integer")))
    }

    /// A finite real field; blank reads 0.
    pub(super) fn real(&self, field: &str, what: &str) -> Result<f64> {
        let t = field.trim();
        if t.is_empty() {
            return Ok(0.0);
        }
        let v = parse_real(t).ok_or_else(|| self.err(format!("{what} `{t}` is not a number")))?;
        if !v.is_finite() {
            return Err(self.err(format!("{what} `{t}` is not finite")));
        }
        Ok(v)
    }

    /// Refuses text past `column` of a line (a record with a field too
    /// many).
    pub(super) fn nothing_past(&self, line: &[u8], column: usize, record: &str) -> Result<()> {
        match line.get(column..) {
            Some(rest) if !trim(rest).is_empty() => Err(self.err(format!(
                "{record} has text past its last field (column {} on: `{}`): wrong field count",
                column + 1,
                text(trim(rest))
            ))),
            _ => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn e_fields_print_as_fortran_does() {
        // E13.5 and E20.12 with one digit before the point, a signed
        // exponent of at least two digits, right aligned.
        assert_eq!(fortran_e(1.5, 13, 5), "  1.50000E+00");
        assert_eq!(fortran_e(-2.5e-7, 13, 5), " -2.50000E-07");
        assert_eq!(fortran_e(0.0, 20, 12), "  0.000000000000E+00");
        assert_eq!(fortran_e(6.02e23, 13, 5), "  6.02000E+23");
        assert_eq!(fortran_e(1e-100, 13, 5), " 1.00000E-100");
    }

    #[test]
    fn fields_read_by_column() {
        assert_eq!(parse_real(" 1.25D+02 "), Some(125.0));
        assert_eq!(parse_real("-3.0e-1"), Some(-0.3));
        assert_eq!(parse_real("x"), None);
        assert_eq!(column(b"abcdef", 2, 3), "cde");
        assert_eq!(column(b"abc", 2, 3), "c");
        assert_eq!(column(b"abc", 5, 3), "");
        assert!(is_end(b"    -1\r"));
        assert!(!is_end(b"    58"));
        let at = At {
            name: "f.uff",
            dataset: 2,
            line: 9,
        };
        assert_eq!(at.int(b"        12   ", 0, 10, "n").unwrap(), 12);
        assert_eq!(at.int(b"          ", 0, 10, "n").unwrap(), 0);
        assert_eq!(
            at.int(b"       1.5", 0, 10, "n").unwrap_err().to_string(),
            "f.uff, line 9: dataset 2: n `1.5` is not an integer"
        );
        assert!(at.real("NaN", "v").is_err());
        assert!(at.nothing_past(b"ab  c", 2, "record 7").is_err());
        assert!(at.nothing_past(b"ab   ", 2, "record 7").is_ok());
    }
}
