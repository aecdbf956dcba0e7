//! Unit conversion: a frequency response function as mobility in SI
//! units (accelerance and receptance converted by `iω`), a time response
//! as times in s and real values, units labels scaled to SI and a dataset
//! 164's unit system honoured.

use super::{data_type, data_type_name, function_type, function_type_name, Axis, Dataset58};
use crate::error::{self, Result};
use num_complex::Complex64;
use std::f64::consts::PI;

/// Options of [`to_mobility`] and of the CSV readers.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Convert {
    /// The data follows the `e^{-iωt}` convention: take complex conjugates
    /// (before any `iω` factor).
    pub conjugate: bool,
    /// What a CSV file's values are (a UFF file's numerator type says it
    /// for itself).
    pub csv_quantity: Quantity,
}

/// The quantity of a frequency response per unit force.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Quantity {
    /// Velocity, m/(N s).
    #[default]
    Mobility,
    /// Acceleration, m/(N s²): divided by iω (its 0 Hz bin dropped).
    Accelerance,
    /// Displacement, m/N: times iω.
    Receptance,
}

impl Quantity {
    /// Its name, as the command line and files spell it.
    pub fn name(self) -> &'static str {
        match self {
            Quantity::Mobility => "mobility",
            Quantity::Accelerance => "accelerance",
            Quantity::Receptance => "receptance",
        }
    }

    /// The quantity named `s`, if any.
    pub fn from_name(s: &str) -> Option<Quantity> {
        [
            Quantity::Mobility,
            Quantity::Accelerance,
            Quantity::Receptance,
        ]
        .into_iter()
        .find(|q| q.name() == s)
    }

    /// The mobility of a value `h` at `f_hz`; `None` for an accelerance at
    /// 0 Hz, which has none.
    pub fn to_mobility(self, f_hz: f64, h: Complex64) -> Option<Complex64> {
        let iw = Complex64::new(0.0, 2.0 * PI * f_hz);
        match self {
            Quantity::Mobility => Some(h),
            Quantity::Accelerance if f_hz == 0.0 => None,
            Quantity::Accelerance => Some(h / iw),
            Quantity::Receptance => Some(h * iw),
        }
    }
}

/// A frequency response as mobility.
#[derive(Debug, Clone, PartialEq)]
pub struct Mobility {
    /// Frequencies, Hz, strictly increasing, ≥ 0.
    pub freqs_hz: Vec<f64>,
    /// Mobility, m/(N s), `e^{+iωt}`.
    pub y: Vec<Complex64>,
    /// The FRF's numerator data type (8, 11 or 12).
    pub numerator: i64,
    /// An accelerance bin at 0 Hz was dropped (`A / iω` has no value
    /// there).
    pub dropped_zero_hz: bool,
}

fn is_none_label(units: &str) -> bool {
    units.is_empty() || units.eq_ignore_ascii_case("none")
}

/// Scale to SI of a units label for a data type, `None` if unknown.
/// An empty or `NONE` label means SI.
fn si_scale(data_type: i64, units: &str) -> Option<f64> {
    if is_none_label(units) {
        return Some(1.0);
    }
    let u = units.trim();
    match data_type {
        data_type::DISPLACEMENT => match u {
            "m" => Some(1.0),
            "mm" => Some(1e-3),
            "um" | "µm" => Some(1e-6),
            _ => None,
        },
        data_type::VELOCITY => match u {
            "m/s" => Some(1.0),
            "mm/s" => Some(1e-3),
            _ => None,
        },
        data_type::ACCELERATION => match u {
            "m/s^2" | "m/s2" | "m/s**2" | "m/s²" => Some(1.0),
            "mm/s^2" | "mm/s2" | "mm/s**2" | "mm/s²" => Some(1e-3),
            "g" => Some(9.806_65),
            _ => None,
        },
        data_type::FORCE => match u {
            "N" => Some(1.0),
            "kN" => Some(1e3),
            _ => None,
        },
        data_type::FREQUENCY => u.eq_ignore_ascii_case("hz").then_some(1.0),
        data_type::TIME => match u {
            "s" => Some(1.0),
            "ms" => Some(1e-3),
            _ => None,
        },
        _ => None,
    }
}

fn units_of(ds: &Dataset58, name: &str, record: usize, axis: &Axis, as_type: i64) -> Result<f64> {
    if let Some(us) = ds.origin.and_then(|o| o.unit_system) {
        if us.code != 1 && is_none_label(&axis.units) {
            return Err(error::file(
                name,
                ds.record_line(record),
                format!(
                    "{}: record {record}: unknown units: no units label, and dataset 164 on line {} sets unit system {} (not si, 1)",
                    ds.label(),
                    us.line,
                    us.code
                ),
            ));
        }
    }
    si_scale(as_type, &axis.units).ok_or_else(|| {
        ds.error(
            name,
            record,
            format!(
                "record {record}: unknown units `{}` for {}",
                axis.units,
                data_type_name(as_type)
            ),
        )
    })
}

fn check_function(ds: &Dataset58, name: &str, want: i64) -> Result<()> {
    if ds.function_type != want {
        return Err(ds.error(
            name,
            6,
            format!(
                "record 6: function type {} ({}), where {want} ({}) is expected",
                ds.function_type,
                function_type_name(ds.function_type),
                function_type_name(want)
            ),
        ));
    }
    Ok(())
}

fn check_increasing(ds: &Dataset58, name: &str, x: &[f64], what: &str) -> Result<()> {
    if let Some(v) = x.first().filter(|&&v| v < 0.0) {
        return Err(ds.error(name, 12, format!("{what} {v} of point 1 is negative")));
    }
    if let Some(k) = x.windows(2).position(|p| p[1] <= p[0]) {
        return Err(ds.error(
            name,
            12,
            format!(
                "{what} of point {} ({}) is not above the one before ({})",
                k + 2,
                x[k + 1],
                x[k]
            ),
        ));
    }
    Ok(())
}

fn check_abscissa(ds: &Dataset58, name: &str, want: i64) -> Result<f64> {
    let t = ds.abscissa.data_type;
    if t != want && t != data_type::UNKNOWN {
        return Err(ds.error(
            name,
            8,
            format!(
                "record 8: abscissa data type {t} ({}), where {want} ({}) is expected",
                data_type_name(t),
                data_type_name(want)
            ),
        ));
    }
    units_of(ds, name, 8, &ds.abscissa, want)
}

/// The mobility of an FRF dataset (function type 4): velocity over force
/// as it is, accelerance (numerator 12) divided by `iω`, receptance
/// (numerator 8) multiplied by `iω`, units labels scaled to SI. An
/// accelerance bin at 0 Hz is dropped and reported. The abscissa must be
/// frequency (data type 18, or 0) in Hz, strictly increasing from ≥ 0; the
/// denominator force (13).
pub fn to_mobility(ds: &Dataset58, name: &str, opts: Convert) -> Result<Mobility> {
    check_function(ds, name, function_type::FRF)?;
    let hz = check_abscissa(ds, name, data_type::FREQUENCY)?;
    let num = ds.numerator.data_type;
    if ![
        data_type::DISPLACEMENT,
        data_type::VELOCITY,
        data_type::ACCELERATION,
    ]
    .contains(&num)
    {
        return Err(ds.error(
            name,
            9,
            format!(
                "record 9: ordinate numerator data type {num} ({}) is none of 8 (displacement), 11 (velocity), 12 (acceleration)",
                data_type_name(num)
            ),
        ));
    }
    let den = ds.denominator.data_type;
    if den != data_type::FORCE {
        return Err(ds.error(
            name,
            10,
            format!(
                "record 10: ordinate denominator data type {den} ({}) is not 13 (excitation force)",
                data_type_name(den)
            ),
        ));
    }
    let scale =
        units_of(ds, name, 9, &ds.numerator, num)? / units_of(ds, name, 10, &ds.denominator, den)?;
    let freqs: Vec<f64> = ds.x.iter().map(|&x| x * hz).collect();
    check_increasing(ds, name, &freqs, "frequency")?;
    let mut out = Mobility {
        freqs_hz: Vec::with_capacity(freqs.len()),
        y: Vec::with_capacity(freqs.len()),
        numerator: num,
        dropped_zero_hz: false,
    };
    for (&f, &h) in freqs.iter().zip(&ds.y) {
        let h = if opts.conjugate { h.conj() } else { h } * scale;
        let quantity = match num {
            data_type::ACCELERATION => Quantity::Accelerance,
            data_type::DISPLACEMENT => Quantity::Receptance,
            _ => Quantity::Mobility,
        };
        let Some(y) = quantity.to_mobility(f, h) else {
            out.dropped_zero_hz = true;
            continue;
        };
        out.freqs_hz.push(f);
        out.y.push(y);
    }
    if out.freqs_hz.is_empty() {
        return Err(ds.error(name, 12, "no frequency left once the 0 hz bin is dropped"));
    }
    Ok(out)
}

/// The times (s) and real values of a time-response dataset (function
/// type 1, abscissa time, data type 17 or 0, strictly increasing).
pub fn time_response(ds: &Dataset58, name: &str) -> Result<(Vec<f64>, Vec<f64>)> {
    check_function(ds, name, function_type::TIME_RESPONSE)?;
    let s = check_abscissa(ds, name, data_type::TIME)?;
    if ds.complex {
        return Err(ds.error(name, 7, "record 7: a time response with complex ordinates"));
    }
    let t: Vec<f64> = ds.x.iter().map(|&x| x * s).collect();
    if let Some(k) = t.windows(2).position(|p| p[1] <= p[0]) {
        return Err(ds.error(
            name,
            12,
            format!("time of point {} is not above the one before", k + 2),
        ));
    }
    Ok((t, ds.y.iter().map(|v| v.re).collect()))
}
