//! The writer: a dataset 58 checked against what the format can hold, then
//! written as ASCII (`58`) or binary (`58b`).

use super::fortran::{data_decimals, data_widths, fortran_e, printed};
use super::records::header_lines;
use super::{Dataset58, Encoding};
use crate::error::{self, invalid, Result};

/// The (min, inc) of an even abscissa that survives E13.5, if there is one.
fn even_grid(x: &[f64]) -> Option<(f64, f64)> {
    let (first, last) = (*x.first()?, *x.last()?);
    if x.len() < 2 {
        return None;
    }
    let min = printed(first, 13, 5);
    let inc = printed((last - first) / (x.len() - 1) as f64, 13, 5);
    if inc <= 0.0 {
        return None;
    }
    let fits = x
        .iter()
        .enumerate()
        .all(|(k, &xk)| (min + k as f64 * inc - xk).abs() <= 1e-9 * xk.abs());
    fits.then_some((min, inc))
}

fn check_text(what: &str, text: &str, width: usize) -> Result<()> {
    if text.len() > width || !text.bytes().all(|b| (b' '..=b'~').contains(&b)) {
        return Err(invalid(
            what,
            format!("{text:?}"),
            &format!("must be at most {width} printable ascii characters"),
        ));
    }
    Ok(())
}

fn check_int(what: &str, v: i64, width: usize) -> Result<()> {
    if v.to_string().len() > width {
        return Err(invalid(
            what,
            v,
            &format!("does not fit the record's {width} columns"),
        ));
    }
    Ok(())
}

fn validate(ds: &Dataset58) -> Result<()> {
    for (i, id) in ds.id_lines.iter().enumerate() {
        check_text(&format!("id line {}", i + 1), id, 80)?;
    }
    check_int("function type", ds.function_type, 5)?;
    check_int("function id", ds.function_id, 10)?;
    check_int("version", ds.version, 5)?;
    check_int("load case", ds.load_case, 10)?;
    check_text("response entity", &ds.response_entity, 10)?;
    check_text("reference entity", &ds.reference_entity, 10)?;
    for (what, dof) in [("response", ds.response), ("reference", ds.reference)] {
        check_int(&format!("{what} node"), dof.node, 10)?;
        if !(-6..=6).contains(&dof.direction) {
            return Err(invalid(
                &format!("{what} direction"),
                dof.direction,
                "must be a direction code from -6 to 6",
            ));
        }
    }
    error::finite("z value", ds.z_value)?;
    for (what, axis) in [
        ("abscissa", &ds.abscissa),
        ("ordinate numerator", &ds.numerator),
        ("ordinate denominator", &ds.denominator),
        ("z axis", &ds.z_axis),
    ] {
        check_int(&format!("{what} data type"), axis.data_type, 10)?;
        for e in [axis.length_exp, axis.force_exp, axis.temp_exp] {
            check_int(&format!("{what} units exponent"), e, 5)?;
        }
        check_text(&format!("{what} label"), &axis.label, 20)?;
        check_text(&format!("{what} units"), &axis.units, 20)?;
    }
    if ds.x.is_empty() || ds.x.len() != ds.y.len() {
        return Err(invalid(
            "ordinates",
            ds.y.len(),
            &format!(
                "must be one per abscissa value ({}), at least one",
                ds.x.len()
            ),
        ));
    }
    if let Some(v) = ds.x.iter().find(|v| !v.is_finite()) {
        return Err(invalid("abscissa", v, "must be finite"));
    }
    for (k, pair) in ds.x.windows(2).enumerate() {
        if pair[1] <= pair[0] {
            return Err(invalid(
                "abscissa",
                pair[1],
                &format!("value {} must be above the one before ({})", k + 2, pair[0]),
            ));
        }
    }
    if let Some(k) = ds.y.iter().position(|v| !v.is_finite()) {
        return Err(invalid(
            "ordinates",
            format!("value {}", k + 1),
            "must be finite",
        ));
    }
    if !ds.complex && ds.y.iter().any(|v| v.im != 0.0) {
        return Err(invalid(
            "ordinates",
            "complex",
            "a real dataset holds no imaginary parts",
        ));
    }
    Ok(())
}

/// One dataset 58 as bytes (ASCII or 58b); a file is the concatenation of
/// its datasets. Fails, naming the field, on values the format cannot hold
/// (non-finite data, an abscissa not strictly increasing, text too long
/// for its columns or not printable ASCII, integers too wide), and in
/// ASCII on an uneven abscissa whose E13.5 values would no longer increase.
pub fn write(ds: &Dataset58, encoding: Encoding) -> Result<Vec<u8>> {
    validate(ds)?;
    let n = ds.x.len();
    let even = even_grid(&ds.x);
    let per_point = usize::from(ds.complex) + 1 + usize::from(even.is_none());
    if encoding == Encoding::Ascii && even.is_none() {
        let xs: Vec<f64> = ds.x.iter().map(|&x| printed(x, 13, 5)).collect();
        if let Some(k) = xs.windows(2).position(|p| p[1] <= p[0]) {
            return Err(invalid(
                "abscissa",
                ds.x[k + 1],
                &format!(
                    "prints as {} in ascii uff (E13.5, six digits), not above the value before; write binary 58b",
                    fortran_e(ds.x[k + 1], 13, 5).trim()
                ),
            ));
        }
    }
    let mut s = header_lines(ds, encoding, even, n * per_point * 8);
    let mut values = Vec::with_capacity(n * per_point);
    for (x, y) in ds.x.iter().zip(&ds.y) {
        if even.is_none() {
            values.push(*x);
        }
        values.push(y.re);
        if ds.complex {
            values.push(y.im);
        }
    }
    let mut out = match encoding {
        Encoding::Binary => {
            let mut out = s.into_bytes();
            for v in &values {
                out.extend_from_slice(&v.to_le_bytes());
            }
            out
        }
        Encoding::Ascii => {
            // The writer writes double precision only.
            let widths = data_widths(false, even.is_some(), ds.complex);
            for chunk in values.chunks(widths.len()) {
                for (v, &w) in chunk.iter().zip(widths) {
                    s.push_str(&fortran_e(*v, w, data_decimals(w)));
                }
                s.push('\n');
            }
            s.into_bytes()
        }
    };
    out.extend_from_slice(b"    -1\n");
    Ok(out)
}
