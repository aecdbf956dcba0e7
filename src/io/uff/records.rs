//! The header of a dataset 58: the dataset number line (`58`, or `58b`
//! with its binary fields) and records 1–11, written and read here so that
//! each record's columns are defined in one file (the module doc of
//! [`super`] lists them).

use super::fortran::{column, fortran_e, text, At};
use super::{Axis, Dataset58, Dof, Encoding, Header};
use crate::error::Result;
use std::fmt::Write as _;

// ---------------------------------------------------------------- writing

/// `NONE` for an unused text field.
fn none(t: &str) -> &str {
    if t.trim().is_empty() {
        "NONE"
    } else {
        t
    }
}

/// Records 8–11: I10,3I5,2(1X,20A1).
fn axis_record(s: &mut String, a: &Axis) {
    let line = format!(
        "{:>10}{:>5}{:>5}{:>5} {:<20} {:<20}",
        a.data_type,
        a.length_exp,
        a.force_exp,
        a.temp_exp,
        none(&a.label),
        none(&a.units)
    );
    s.push_str(line.trim_end());
    s.push('\n');
}

/// The lines of a dataset from its opening `    -1` to record 11: `even`
/// is the (min, inc) of an even abscissa, `None` for an uneven one;
/// `data_bytes` the size of a 58b block (unused in ASCII).
pub(super) fn header_lines(
    ds: &Dataset58,
    encoding: Encoding,
    even: Option<(f64, f64)>,
    data_bytes: usize,
) -> String {
    let mut s = String::from("    -1\n");
    match encoding {
        Encoding::Ascii => s.push_str("    58\n"),
        Encoding::Binary => {
            let _ = writeln!(
                s,
                "{:>6}b{:>6}{:>6}{:>12}{:>12}{:>6}{:>6}{:>12}{:>12}",
                58, 1, 2, 11, data_bytes, 0, 0, 0, 0
            );
        }
    }
    for id in &ds.id_lines {
        s.push_str(none(id));
        s.push('\n');
    }
    let _ = writeln!(
        s,
        "{:>5}{:>10}{:>5}{:>10} {:<10}{:>10}{:>4} {:<10}{:>10}{:>4}",
        ds.function_type,
        ds.function_id,
        ds.version,
        ds.load_case,
        none(&ds.response_entity),
        ds.response.node,
        ds.response.direction,
        none(&ds.reference_entity),
        ds.reference.node,
        ds.reference.direction
    );
    let (min, inc) = even.unwrap_or((0.0, 0.0));
    let _ = writeln!(
        s,
        "{:>10}{:>10}{:>10}{}{}{}",
        if ds.complex { 6 } else { 4 },
        ds.x.len(),
        u8::from(even.is_some()),
        fortran_e(min, 13, 5),
        fortran_e(inc, 13, 5),
        fortran_e(ds.z_value, 13, 5)
    );
    for axis in [&ds.abscissa, &ds.numerator, &ds.denominator, &ds.z_axis] {
        axis_record(&mut s, axis);
    }
    s
}

// ---------------------------------------------------------------- reading

/// The 58b fields of the second line.
pub(super) struct BinaryHeader {
    pub little_endian: bool,
    pub bytes: u64,
}

/// The fields of a `58b` line after `58b`: byte ordering, floating-point
/// format, ASCII lines, bytes (the four zeros that follow are not read).
pub(super) fn binary_header(at: &At, rest: &str) -> Result<BinaryHeader> {
    let fields: Vec<&str> = rest.split_whitespace().collect();
    if fields.len() < 4 {
        return Err(at.err(format!(
            "the 58b line holds {} fields after `58b`, 4 expected (byte ordering, floating-point format, ascii lines, bytes): wrong field count",
            fields.len()
        )));
    }
    let int = |i: usize, what: &str| -> Result<i64> {
        let f = fields.get(i).copied().unwrap_or_default();
        f.parse()
            .map_err(|_| at.err(format!("58b {what} `{f}` is not an integer")))
    };
    let little_endian = match int(0, "byte ordering")? {
        1 => true,
        2 => false,
        v => {
            return Err(at.err(format!(
                "58b byte ordering {v} is neither 1 (little endian) nor 2 (big endian)"
            )))
        }
    };
    match int(1, "floating-point format")? {
        2 => {}
        1 => {
            return Err(
                at.err("58b floating-point format 1 (dec vms) is not read; only 2 (ieee 754)")
            )
        }
        3 => {
            return Err(
                at.err("58b floating-point format 3 (ibm 5/370) is not read; only 2 (ieee 754)")
            )
        }
        v => return Err(at.err(format!("58b floating-point format {v} is not 2 (ieee 754)"))),
    }
    let ascii = int(2, "number of ascii lines")?;
    if ascii != 11 {
        return Err(at.err(format!(
            "58b declares {ascii} ascii lines; dataset 58 has 11"
        )));
    }
    let bytes = int(3, "number of bytes")?;
    let bytes = u64::try_from(bytes)
        .map_err(|_| at.err(format!("58b number of bytes {bytes} is negative")))?;
    Ok(BinaryHeader {
        little_endian,
        bytes,
    })
}

/// Record 6: 2(I5,I10),2(1X,10A1,I10,I4); `at` names its line. The
/// dataset returned holds record 6's fields, the others empty.
pub(super) fn read_record6(at: &At, l6: &[u8]) -> Result<Dataset58> {
    let function_type = at.int(l6, 0, 5, "record 6: function type")?;
    let function_id = at.int(l6, 5, 10, "record 6: function id")?;
    let version = at.int(l6, 15, 5, "record 6: version number")?;
    let load_case = at.int(l6, 20, 10, "record 6: load case")?;
    let response_entity = column(l6, 30, 11).trim().to_string();
    let response_node = at.int(l6, 41, 10, "record 6: response node")?;
    let response_dir = at.int(l6, 51, 4, "record 6: response direction")?;
    let reference_entity = column(l6, 55, 11).trim().to_string();
    let reference_node = at.int(l6, 66, 10, "record 6: reference node")?;
    let reference_dir = at.int(l6, 76, 4, "record 6: reference direction")?;
    at.nothing_past(l6, 80, "record 6")?;
    let dir = |d: i64, what: &str| -> Result<i32> {
        if (-6..=6).contains(&d) {
            Ok(d as i32)
        } else {
            Err(at.err(format!(
                "record 6: {what} direction {d} is not a direction code (-6 to 6)"
            )))
        }
    };
    let response = Dof {
        node: response_node,
        direction: dir(response_dir, "response")?,
    };
    let reference = Dof {
        node: reference_node,
        direction: dir(reference_dir, "reference")?,
    };
    Ok(Dataset58 {
        function_id,
        version,
        load_case,
        response_entity,
        reference_entity,
        ..Dataset58::from_header(
            &Header {
                id_lines: Default::default(),
                response,
                reference,
            },
            function_type,
            false,
        )
    })
}

/// Record 7's fields, checked.
pub(super) struct Record7 {
    /// 2, 4, 5 or 6.
    pub ordinate_type: i64,
    /// Number of points, > 0.
    pub points: usize,
    pub even: bool,
    pub min: f64,
    pub inc: f64,
    pub z_value: f64,
    /// Ordinate types 5 and 6.
    pub complex: bool,
    /// Ordinate types 2 and 5.
    pub single: bool,
}

/// Record 7: 3I10,3E13.5; `at` names its line.
pub(super) fn read_record7(at: &At, l7: &[u8]) -> Result<Record7> {
    let ordinate_type = at.int(l7, 0, 10, "record 7: ordinate data type")?;
    let points = at.int(l7, 10, 10, "record 7: number of points")?;
    let spacing = at.int(l7, 20, 10, "record 7: abscissa spacing")?;
    let min = at.real(&column(l7, 30, 13), "record 7: abscissa minimum")?;
    let inc = at.real(&column(l7, 43, 13), "record 7: abscissa increment")?;
    let z_value = at.real(&column(l7, 56, 13), "record 7: z-axis value")?;
    at.nothing_past(l7, 69, "record 7")?;
    let (complex, single) = match ordinate_type {
        2 => (false, true),
        4 => (false, false),
        5 => (true, true),
        6 => (true, false),
        t => {
            return Err(at.err(format!(
                "record 7: ordinate data type {t} is none of 2 (real single), 4 (real double), 5 (complex single), 6 (complex double)"
            )))
        }
    };
    let even = match spacing {
        0 => false,
        1 => true,
        s => {
            return Err(at.err(format!(
                "record 7: abscissa spacing {s} is neither 0 (uneven) nor 1 (even)"
            )))
        }
    };
    let n = usize::try_from(points)
        .ok()
        .filter(|&n| n > 0)
        .ok_or_else(|| {
            at.err(format!(
                "record 7: number of points {points} is not positive"
            ))
        })?;
    if even && n > 1 && inc <= 0.0 {
        return Err(at.err(format!(
            "record 7: abscissa increment {inc} of an even abscissa is not positive"
        )));
    }
    Ok(Record7 {
        ordinate_type,
        points: n,
        even,
        min,
        inc,
        z_value,
        complex,
        single,
    })
}

/// Records 8–11: I10,3I5,2(1X,20A1); `at` names its line.
pub(super) fn read_axis(at: &At, line: &[u8], record: usize) -> Result<Axis> {
    let what = |f: &str| format!("record {record}: {f}");
    let label = |start: usize| {
        let t = column(line, start, 21);
        t.trim().to_string()
    };
    Ok(Axis {
        data_type: at.int(line, 0, 10, &what("specific data type"))?,
        length_exp: at.int(line, 10, 5, &what("length units exponent"))?,
        force_exp: at.int(line, 15, 5, &what("force units exponent"))?,
        temp_exp: at.int(line, 20, 5, &what("temperature units exponent"))?,
        label: label(25),
        units: label(46),
    })
}

/// Records 1–5: the ID lines, trailing blanks removed.
pub(super) fn id_line(line: &[u8]) -> String {
    text(line).trim_end().to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_complex::Complex64;

    #[test]
    fn header_records_read_back() {
        let header = Header {
            id_lines: ["a".into(), "".into(), "c".into(), "".into(), "e".into()],
            response: Dof {
                node: 101,
                direction: -3,
            },
            reference: Dof {
                node: 1,
                direction: 3,
            },
        };
        let ds = Dataset58::mobility(&header, &[10.0, 20.0], &[Complex64::new(1.0, 2.0); 2]);
        let text = header_lines(&ds, Encoding::Binary, Some((10.0, 10.0)), 32);
        let lines: Vec<&[u8]> = text.lines().map(str::as_bytes).collect();
        assert_eq!(lines.len(), 13);
        assert_eq!(
            text.lines().nth(1).unwrap(),
            "    58b     1     2          11          32     0     0           0           0"
        );
        let at = At {
            name: "h.uff",
            dataset: 1,
            line: 2,
        };
        let b = binary_header(&at, &text.lines().nth(1).unwrap()[7..]).unwrap();
        assert!(b.little_endian);
        assert_eq!(b.bytes, 32);
        let ids: Vec<String> = lines[2..7].iter().map(|l| id_line(l)).collect();
        assert_eq!(ids, ["a", "NONE", "c", "NONE", "e"]);
        let r6 = read_record6(&at, lines[7]).unwrap();
        assert_eq!(
            (r6.function_type, r6.response, r6.reference),
            (4, header.response, header.reference)
        );
        assert_eq!(
            (&*r6.response_entity, &*r6.reference_entity),
            ("NONE", "NONE")
        );
        let r7 = read_record7(&at, lines[8]).unwrap();
        assert_eq!(
            (r7.ordinate_type, r7.points, r7.even, r7.min, r7.inc),
            (6, 2, true, 10.0, 10.0)
        );
        assert!(r7.complex && !r7.single);
        for (k, axis) in [&ds.abscissa, &ds.numerator, &ds.denominator, &ds.z_axis]
            .into_iter()
            .enumerate()
        {
            assert_eq!(&read_axis(&at, lines[9 + k], 8 + k).unwrap(), axis);
        }
    }
}
