//! The reader: every dataset 58 (ASCII or 58b) of a file, in order, with
//! the dataset 164 (units) before it remembered; other dataset types are
//! skipped. Errors name the file, the dataset and the line.

use super::fortran::{column, data_widths, is_end, text, trim, At};
use super::records::{binary_header, id_line, read_axis, read_record6, read_record7, BinaryHeader};
use super::{Dataset58, Encoding, Origin, UnitSystem};
use crate::error::{self, Result};
use num_complex::Complex64;

/// Lines of a byte buffer, numbered from 1, line ends (`\n`, `\r\n`)
/// removed.
struct Lines<'a> {
    data: &'a [u8],
    pos: usize,
    next_line: usize,
}

impl<'a> Lines<'a> {
    fn next(&mut self) -> Option<(&'a [u8], usize)> {
        let rest = self.data.get(self.pos..)?;
        if rest.is_empty() {
            return None;
        }
        let (line, used) = match rest.iter().position(|&b| b == b'\n') {
            Some(i) => (&rest[..i], i + 1),
            None => (rest, rest.len()),
        };
        self.pos += used;
        let n = self.next_line;
        self.next_line += 1;
        Some((line.strip_suffix(b"\r").unwrap_or(line), n))
    }

    /// The last line number handed out.
    fn last(&self) -> usize {
        self.next_line.saturating_sub(1).max(1)
    }
}

/// Reads every dataset 58 of a UFF file, in order; other dataset types are
/// skipped. `name` is the file's name for messages: every error names it,
/// the dataset (its number among the file's datasets 58) and the line, and
/// no partial result is returned.
pub fn read(bytes: &[u8], name: &str) -> Result<Vec<Dataset58>> {
    let mut lines = Lines {
        data: bytes,
        pos: 0,
        next_line: 1,
    };
    let mut out = Vec::new();
    let mut units: Option<UnitSystem> = None;
    loop {
        let (open, open_line) = loop {
            match lines.next() {
                None => return Ok(out),
                Some((l, n)) if !trim(l).is_empty() => break (l, n),
                Some(_) => {}
            }
        };
        if !is_end(open) {
            return Err(error::file(
                name,
                Some(open_line),
                format!(
                    "expected `    -1` opening a dataset, found `{}`",
                    text(trim(open))
                ),
            ));
        }
        let Some((head, head_line)) = lines.next() else {
            return Err(error::file(
                name,
                Some(open_line),
                "truncated: the file ends after a dataset's opening `-1`",
            ));
        };
        let head_text = text(trim(head));
        let digits: String = head_text
            .chars()
            .take_while(|c| c.is_ascii_digit())
            .collect();
        let number: i64 = digits.parse().map_err(|_| {
            error::file(
                name,
                Some(head_line),
                format!("dataset number `{head_text}` is not an integer"),
            )
        })?;
        let binary = head_text
            .get(digits.len()..)
            .is_some_and(|t| t.starts_with(['b', 'B']));
        if number == 58 {
            let at = At {
                name,
                dataset: out.len() + 1,
                line: head_line,
            };
            let binary = if binary {
                let rest = head_text.get(digits.len() + 1..).unwrap_or_default();
                Some(binary_header(&at, rest)?)
            } else {
                None
            };
            let ds = read58(&mut lines, at, open_line, binary, units)?;
            out.push(ds);
            continue;
        }
        if binary {
            return Err(error::file(
                name,
                Some(head_line),
                format!("binary dataset {number}b cannot be skipped; only 58b is read"),
            ));
        }
        let mut first = None;
        loop {
            match lines.next() {
                None => {
                    return Err(error::file(
                        name,
                        Some(lines.last()),
                        format!(
                            "truncated: dataset {number} opened on line {open_line} has no closing `-1`"
                        ),
                    ))
                }
                Some((l, _)) if is_end(l) => break,
                Some((l, n)) => {
                    first.get_or_insert((l, n));
                }
            }
        }
        if number == 164 {
            let (l, n) = first.unwrap_or((&[], head_line + 1));
            let code = column(l, 0, 10);
            let code: i64 = code.trim().parse().map_err(|_| {
                error::file(
                    name,
                    Some(n),
                    format!(
                        "dataset 164: units code `{}` is not an integer",
                        code.trim()
                    ),
                )
            })?;
            units = Some(UnitSystem {
                code,
                line: open_line,
            });
        }
    }
}

fn read58<'a>(
    lines: &mut Lines<'a>,
    mut at: At,
    open_line: usize,
    binary: Option<BinaryHeader>,
    unit_system: Option<UnitSystem>,
) -> Result<Dataset58> {
    let mut records: Vec<(&'a [u8], usize)> = Vec::with_capacity(11);
    for r in 1..=11 {
        match lines.next() {
            Some((l, n)) if !is_end(l) => records.push((l, n)),
            Some((_, n)) => {
                at.line = n;
                return Err(at.err(format!(
                    "truncated: the dataset ends before record {r} (a dataset 58 has 11 header records)"
                )));
            }
            None => {
                at.line = lines.last();
                return Err(at.err(format!(
                    "truncated: the file ends before record {r} (a dataset 58 has 11 header records)"
                )));
            }
        }
    }
    fn record<'a>(records: &[(&'a [u8], usize)], at: &mut At, r: usize) -> &'a [u8] {
        let (l, n) = records.get(r - 1).copied().unwrap_or((&[], 0));
        at.line = n;
        l
    }
    let mut id_lines: [String; 5] = Default::default();
    for (r, id) in id_lines.iter_mut().enumerate() {
        *id = id_line(record(&records, &mut at, r + 1));
    }
    let l6 = record(&records, &mut at, 6);
    let r6 = read_record6(&at, l6)?;
    let l7 = record(&records, &mut at, 7);
    let r7 = read_record7(&at, l7)?;
    let (n, even, complex, single) = (r7.points, r7.even, r7.complex, r7.single);

    let l = record(&records, &mut at, 8);
    let abscissa = read_axis(&at, l, 8)?;
    let l = record(&records, &mut at, 9);
    let numerator = read_axis(&at, l, 9)?;
    let l = record(&records, &mut at, 10);
    let denominator = read_axis(&at, l, 10)?;
    let l = record(&records, &mut at, 11);
    let z_axis = read_axis(&at, l, 11)?;

    let per_point = usize::from(complex) + 1 + usize::from(!even);
    let values = match &binary {
        Some(h) => read_binary(lines, &mut at, h, n, per_point, single, even)?,
        None => read_ascii(lines, &mut at, n, per_point, single, even, complex)?,
    };
    let mut x = Vec::with_capacity(n);
    let mut y = Vec::with_capacity(n);
    for (k, p) in values.chunks_exact(per_point).enumerate() {
        let (xk, rest) = if even {
            (r7.min + k as f64 * r7.inc, p)
        } else {
            (
                p.first().copied().unwrap_or_default(),
                p.get(1..).unwrap_or_default(),
            )
        };
        x.push(xk);
        let re = rest.first().copied().unwrap_or_default();
        let im = if complex {
            rest.get(1).copied().unwrap_or_default()
        } else {
            0.0
        };
        y.push(Complex64::new(re, im));
    }
    Ok(Dataset58 {
        id_lines,
        complex,
        z_value: r7.z_value,
        abscissa,
        numerator,
        denominator,
        z_axis,
        x,
        y,
        origin: Some(Origin {
            index: at.dataset,
            line: open_line,
            encoding: if binary.is_some() {
                Encoding::Binary
            } else {
                Encoding::Ascii
            },
            ordinate_type: r7.ordinate_type,
            even,
            unit_system,
        }),
        ..r6
    })
}

fn read_ascii(
    lines: &mut Lines,
    at: &mut At,
    n: usize,
    per_point: usize,
    single: bool,
    even: bool,
    complex: bool,
) -> Result<Vec<f64>> {
    let pattern = data_widths(single, even, complex);
    let expected = n.saturating_mul(per_point);
    let mut values = Vec::new();
    let mut short: Option<(usize, usize)> = None;
    loop {
        let Some((line, ln)) = lines.next() else {
            at.line = lines.last();
            return Err(at.err("truncated: the file ends inside the data (no closing `-1`)"));
        };
        at.line = ln;
        if is_end(line) {
            break;
        }
        if let Some((count, short_line)) = short {
            at.line = short_line;
            return Err(at.err(format!(
                "a data line holds {count} values, {} expected (only the last may hold fewer): wrong field count",
                pattern.len()
            )));
        }
        let mut start = 0;
        let mut count = 0;
        for &w in pattern {
            let field = column(line, start, w);
            let rest_blank = line.get(start..).is_none_or(|r| trim(r).is_empty());
            if rest_blank {
                break;
            }
            if field.trim().is_empty() {
                return Err(at.err(format!(
                    "blank field at column {} inside a data line",
                    start + 1
                )));
            }
            values.push(at.real(&field, "data value")?);
            count += 1;
            start += w;
        }
        at.nothing_past(line, start, "a data line")?;
        if values.len() > expected {
            return Err(at.err(format!(
                "the data holds more than the {n} points ({expected} values) record 7 declares"
            )));
        }
        if count < pattern.len() {
            short = Some((count, ln));
        }
    }
    if values.len() != expected {
        return Err(at.err(format!(
            "record 7 declares {n} points ({expected} values), the data holds {} values",
            values.len()
        )));
    }
    Ok(values)
}

fn read_binary(
    lines: &mut Lines,
    at: &mut At,
    h: &BinaryHeader,
    n: usize,
    per_point: usize,
    single: bool,
    even: bool,
) -> Result<Vec<f64>> {
    let value_bytes: u64 = if single { 4 } else { 8 };
    let n64 = n as u64;
    let ordinates = (per_point - usize::from(!even)) as u64;
    // UC-SDRL's reading (4-byte abscissa) when the declared count says so.
    let x_single = single || (!even && h.bytes == n64.saturating_mul(4 + ordinates * value_bytes));
    let x_bytes: u64 = if even {
        0
    } else if x_single {
        4
    } else {
        8
    };
    let size = n64.saturating_mul(x_bytes + ordinates * value_bytes);
    // pyuff 2.5.8 declares 8 (double) or 4 (single) bytes per point,
    // whatever the ordinates and the spacing.
    let pyuff = n64.saturating_mul(value_bytes);
    at.line = lines.next_line;
    if h.bytes != size && h.bytes != pyuff {
        return Err(at.err(format!(
            "the 58b line declares {} bytes, but record 7's {n} points take {size}",
            h.bytes
        )));
    }
    let start = lines.pos;
    let left = lines.data.len().saturating_sub(start) as u64;
    if left < size {
        return Err(at.err(format!(
            "truncated: record 7's {n} points take {size} bytes of binary data, the file has {left} left"
        )));
    }
    let end = start + size as usize;
    let block = lines.data.get(start..end).unwrap_or_default();
    let mut values = Vec::with_capacity(n * per_point);
    let mut offset = 0usize;
    let mut take = |bytes: u64| -> f64 {
        let b = block
            .get(offset..offset + bytes as usize)
            .unwrap_or_default();
        offset += bytes as usize;
        match (bytes, h.little_endian) {
            (4, true) => b
                .try_into()
                .map(f32::from_le_bytes)
                .map_or(f64::NAN, f64::from),
            (4, false) => b
                .try_into()
                .map(f32::from_be_bytes)
                .map_or(f64::NAN, f64::from),
            (_, true) => b.try_into().map(f64::from_le_bytes).unwrap_or(f64::NAN),
            (_, false) => b.try_into().map(f64::from_be_bytes).unwrap_or(f64::NAN),
        }
    };
    for k in 0..n {
        if !even {
            values.push(take(x_bytes));
        }
        for _ in 0..ordinates {
            values.push(take(value_bytes));
        }
        if let Some(v) = values.iter().rev().take(per_point).find(|v| !v.is_finite()) {
            return Err(at.err(format!(
                "binary data: point {} holds {v}, not a finite number",
                k + 1
            )));
        }
    }
    // Line numbers after the block count its newline bytes, as an editor
    // would.
    lines.next_line += block.iter().filter(|&&b| b == b'\n').count();
    lines.pos = end;
    let rest = lines.data.get(end..).unwrap_or_default();
    // The closing `    -1` follows the data directly (UC-SDRL, pyuff) or
    // after one line end (other writers).
    let skip = if rest.starts_with(b"\r\n") {
        2
    } else if rest.starts_with(b"\n") || rest.starts_with(b"\r") {
        1
    } else {
        0
    };
    let after = rest.get(skip..).unwrap_or_default();
    let line_end = after
        .iter()
        .position(|&b| b == b'\n')
        .unwrap_or(after.len());
    let closing = after.get(..line_end).unwrap_or_default();
    at.line = lines.next_line;
    if !is_end(closing) {
        let found = find_closing(lines.data, start)
            .map(|i| {
                format!(
                    "; the binary data up to the next `    -1` holds {} bytes",
                    i - start
                )
            })
            .unwrap_or_default();
        return Err(at.err(format!(
            "no closing `    -1` after the {size} bytes of binary data that record 7 declares{found}"
        )));
    }
    if rest.get(..skip).is_some_and(|s| s.contains(&b'\n')) {
        lines.next_line += 1;
    }
    lines.pos = end + skip;
    // Consume the closing line itself.
    let _ = lines.next();
    Ok(values)
}

/// Offset of the next `    -1` that ends a line, at or after `from`.
fn find_closing(data: &[u8], from: usize) -> Option<usize> {
    let tag = b"    -1";
    (from..data.len().saturating_sub(tag.len() - 1)).find(|&i| {
        data.get(i..i + tag.len()) == Some(tag)
            && matches!(data.get(i + tag.len()), None | Some(b'\n') | Some(b'\r'))
    })
}
