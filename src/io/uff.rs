//! Universal File Format (UFF) dataset 58, "function at nodal DOF": the
//! writer and reader of ASCII (`58`) and binary (`58b`) datasets, the
//! conversion of a frequency response function to mobility, and the choice
//! of one dataset of a file.
//!
//! # The format (SDRC's dataset 58 and UC-SDRL's 58b)
//!
//! A file is a sequence of datasets, each opened and closed by a line
//! `    -1` (I6) and numbered by its second line (I6: `    58`). Other
//! dataset types are skipped, but a dataset 164 (units) is remembered:
//! under a unit system other than SI (units code 1) a dataset 58 whose
//! units labels say nothing is not converted. A dataset 58 holds eleven
//! header records and the data (record 12):
//!
//! | record | format | fields |
//! |---|---|---|
//! | 1–5 | 80A1 | ID lines (`NONE` when unused; never blank) |
//! | 6 | 2(I5,I10),2(1X,10A1,I10,I4) | function type, function id, version, load case; response entity, node, direction; reference entity, node, direction |
//! | 7 | 3I10,3E13.5 | ordinate type (2 real single, 4 real double, 5 complex single, 6 complex double), number of points, abscissa spacing (0 uneven, 1 even), abscissa minimum, increment (0 when uneven), z value |
//! | 8–11 | I10,3I5,2(1X,20A1) | abscissa, ordinate numerator, ordinate denominator, z axis: specific data type, length, force and temperature exponents, axis label, units label |
//!
//! Function types ([`function_type_name`]): 1 time response, 4 frequency
//! response function, 6 coherence, among 0..27. Directions: 0 scalar,
//! ±1, ±2, ±3 translations along ±X, ±Y, ±Z, ±4..±6 rotations. Specific
//! data types ([`data_type_name`]): 8 displacement, 11 velocity,
//! 12 acceleration, 13 excitation force, 17 time, 18 frequency. The
//! exponents matter only for data type 1 (general) and are written 0.
//!
//! Record 12 by ordinate type and spacing: real or complex single,
//! `6E13.5`; real double even, `4E20.12`; real double uneven,
//! `2(E13.5,E20.12)`; complex double even, `4E20.12`; complex double uneven,
//! `E13.5,2E20.12`. Uneven data interleaves `x, y` or `x, Re y, Im y`;
//! even data stores no abscissa, `x_k = min + k inc`. Fields are read by
//! column, as the Fortran formats define them (blank integers read 0,
//! `D` exponents are accepted).
//!
//! **58b.** The second line is `    58b     1     2          11        4096     0     0           0           0`,
//! Format(I6,1A1,I6,I6,I12,I12,I6,I6,I12,I12): 58, `b`, byte ordering
//! (1 little endian, 2 big endian), floating-point format (2 IEEE 754; 1 DEC
//! VMS and 3 IBM 5/370 are refused), number of ASCII lines following (11),
//! number of bytes following them, four zeros. The bytes come right after
//! the line end of record 11, in record 12's order, with no line ends of
//! their own, and the closing `    -1` follows them.
//!
//! **Known deviations, read leniently.** pyuff 2.5.8 declares the byte
//! count as 8 × points for any double data (4 × points for single), which
//! is half or a third of the real count for complex or uneven data; the
//! reader takes the count that record 7 implies and accepts either
//! declaration. pyuff writes the closing `    -1` straight after the
//! binary block, as UC-SDRL's text says; other writers put a line end
//! first, also accepted. UC-SDRL's text keeps each value's data type in
//! binary, which makes an uneven abscissa 4-byte single precision; pyuff
//! (and this writer) store it as 8-byte doubles. The reader tells the two
//! apart by the declared byte count and takes doubles when it does not say.
//!
//! # What the writer writes
//!
//! Function type 4 (FRF: complex double ordinates, velocity over force,
//! abscissa frequency in Hz) or 1 (time response: real double ordinates,
//! the velocity response to a unit force impulse, abscissa time in s), SI
//! unit labels (`Hz`, `s`, `m/s`, `N`, `N s`), always double precision,
//! binary little endian with the true byte count. Record 7 prints the
//! abscissa minimum and increment as E13.5, so the abscissa is written even
//! only when `min + k inc`, from the printed numbers, gives back every
//! abscissa value to 1e-9 relative; otherwise it is written uneven, as
//! exact doubles in 58b and as E13.5 (six significant digits) in ASCII.
//!
//! # Conventions
//!
//! Time dependence `e^{+iωt}` (docs/model.md §1): velocity is `iω` times
//! displacement, acceleration `iω` times velocity. Data of the `e^{-iωt}`
//! convention is read with [`Convert::conjugate`].

use crate::error::{self, invalid, Error, Result};
use num_complex::Complex64;
use std::f64::consts::PI;
use std::fmt::Write as _;

/// Function types of record 6 used here.
pub mod function_type {
    /// Time response.
    pub const TIME_RESPONSE: i64 = 1;
    /// Frequency response function.
    pub const FRF: i64 = 4;
    /// (Ordinary) coherence.
    pub const COHERENCE: i64 = 6;
}

/// Specific data types of records 8–11 used here.
pub mod data_type {
    /// Unknown.
    pub const UNKNOWN: i64 = 0;
    /// Displacement.
    pub const DISPLACEMENT: i64 = 8;
    /// Velocity.
    pub const VELOCITY: i64 = 11;
    /// Acceleration.
    pub const ACCELERATION: i64 = 12;
    /// Excitation force.
    pub const FORCE: i64 = 13;
    /// Time.
    pub const TIME: i64 = 17;
    /// Frequency.
    pub const FREQUENCY: i64 = 18;
}

/// Direction code of a translation along +Z.
pub const PLUS_Z: i32 = 3;

/// The name of a function type (record 6, field 1).
pub fn function_type_name(code: i64) -> &'static str {
    const NAMES: [&str; 28] = [
        "general or unknown",
        "time response",
        "auto spectrum",
        "cross spectrum",
        "frequency response function",
        "transmissibility",
        "coherence",
        "auto correlation",
        "cross correlation",
        "power spectral density",
        "energy spectral density",
        "probability density function",
        "spectrum",
        "cumulative frequency distribution",
        "peaks valley",
        "stress/cycles",
        "strain/cycles",
        "orbit",
        "mode indicator function",
        "force pattern",
        "partial power",
        "partial coherence",
        "eigenvalue",
        "eigenvector",
        "shock response spectrum",
        "finite impulse response filter",
        "multiple coherence",
        "order function",
    ];
    usize::try_from(code)
        .ok()
        .and_then(|i| NAMES.get(i))
        .copied()
        .unwrap_or("not a defined function type")
}

/// The name of a specific data type (records 8–11, field 1).
pub fn data_type_name(code: i64) -> &'static str {
    match code {
        0 => "unknown",
        1 => "general",
        2 => "stress",
        3 => "strain",
        5 => "temperature",
        6 => "heat flux",
        8 => "displacement",
        9 => "reaction force",
        11 => "velocity",
        12 => "acceleration",
        13 => "excitation force",
        15 => "pressure",
        16 => "mass",
        17 => "time",
        18 => "frequency",
        19 => "rpm",
        20 => "order",
        _ => "not a defined data type",
    }
}

/// A degree of freedom of record 6: node and direction code.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Dof {
    /// Node number.
    pub node: i64,
    /// Direction: 0 scalar, ±1..±3 translations X, Y, Z, ±4..±6 rotations.
    pub direction: i32,
}

impl std::fmt::Display for Dof {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{:+}", self.node, self.direction)
    }
}

/// One of records 8–11: what an axis holds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Axis {
    /// Specific data type ([`data_type`]).
    pub data_type: i64,
    /// Length units exponent.
    pub length_exp: i64,
    /// Force units exponent.
    pub force_exp: i64,
    /// Temperature units exponent.
    pub temp_exp: i64,
    /// Axis label (`NONE` when unused).
    pub label: String,
    /// Axis units label (`NONE` when unused).
    pub units: String,
}

impl Axis {
    /// An axis of `data_type` with zero exponents.
    pub fn new(data_type: i64, label: &str, units: &str) -> Self {
        Self {
            data_type,
            length_exp: 0,
            force_exp: 0,
            temp_exp: 0,
            label: label.to_string(),
            units: units.to_string(),
        }
    }

    /// An unused axis (data type 0, labels `NONE`).
    pub fn unused() -> Self {
        Self::new(data_type::UNKNOWN, "NONE", "NONE")
    }
}

/// ASCII (`58`) or binary (`58b`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Encoding {
    /// Fixed-column text.
    Ascii,
    /// ASCII header records, IEEE 754 data.
    Binary,
}

/// The unit system a dataset 164 declared (its line and units code).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UnitSystem {
    /// Units code: 1 SI, 2 BG, 3 MG, 4 BA, 5 MM, 6 CM, 7 IN, 8 GM, 9 user.
    pub code: i64,
    /// Line of the dataset 164's opening `-1`.
    pub line: usize,
}

/// Where a dataset was read from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Origin {
    /// Its number among the file's datasets 58, from 1 (the `#K` of
    /// [`Selection::Index`]).
    pub index: usize,
    /// Line of its opening `-1`; record r is on line `line + 1 + r`.
    pub line: usize,
    /// ASCII or binary.
    pub encoding: Encoding,
    /// Ordinate data type of record 7 (2, 4, 5 or 6).
    pub ordinate_type: i64,
    /// Whether the abscissa was stored even.
    pub even: bool,
    /// The last dataset 164 before it, if any.
    pub unit_system: Option<UnitSystem>,
}

/// A dataset 58: every field of records 1–11 and the data.
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset58 {
    /// Records 1–5.
    pub id_lines: [String; 5],
    /// Record 6 field 1 ([`function_type`]).
    pub function_type: i64,
    /// Record 6 field 2.
    pub function_id: i64,
    /// Record 6 field 3.
    pub version: i64,
    /// Record 6 field 4 (0: single point excitation).
    pub load_case: i64,
    /// Record 6 field 5 (`NONE` when unused).
    pub response_entity: String,
    /// Record 6 fields 6 and 7.
    pub response: Dof,
    /// Record 6 field 8 (`NONE` when unused).
    pub reference_entity: String,
    /// Record 6 fields 9 and 10.
    pub reference: Dof,
    /// Whether the ordinates are complex (record 7 types 5 and 6).
    pub complex: bool,
    /// Record 7 field 6.
    pub z_value: f64,
    /// Record 8.
    pub abscissa: Axis,
    /// Record 9.
    pub numerator: Axis,
    /// Record 10.
    pub denominator: Axis,
    /// Record 11.
    pub z_axis: Axis,
    /// Abscissa values (for even spacing, `min + k inc` in f64).
    pub x: Vec<f64>,
    /// Ordinates (imaginary parts 0 for real data).
    pub y: Vec<Complex64>,
    /// Where it was read from; `None` for a dataset built in memory.
    pub origin: Option<Origin>,
}

/// What the caller gives the writer: ID lines and degrees of freedom.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Header {
    /// Records 1–5 (empty ones are written `NONE`).
    pub id_lines: [String; 5],
    /// Response node and direction.
    pub response: Dof,
    /// Reference (force) node and direction.
    pub reference: Dof,
}

impl Dataset58 {
    fn from_header(header: &Header, function_type: i64, complex: bool) -> Self {
        Self {
            id_lines: header.id_lines.clone(),
            function_type,
            function_id: 0,
            version: 0,
            load_case: 0,
            response_entity: "NONE".into(),
            response: header.response,
            reference_entity: "NONE".into(),
            reference: header.reference,
            complex,
            z_value: 0.0,
            abscissa: Axis::unused(),
            numerator: Axis::new(data_type::VELOCITY, "Velocity", "m/s"),
            denominator: Axis::new(data_type::FORCE, "Force", "N"),
            z_axis: Axis::unused(),
            x: Vec::new(),
            y: Vec::new(),
            origin: None,
        }
    }

    /// A mobility FRF: function type 4, velocity (m/s) over force (N),
    /// abscissa frequency in Hz, complex ordinates in m/(N s).
    pub fn mobility(header: &Header, freqs_hz: &[f64], mobility: &[Complex64]) -> Self {
        let mut ds = Self::from_header(header, function_type::FRF, true);
        ds.abscissa = Axis::new(data_type::FREQUENCY, "Frequency", "Hz");
        ds.x = freqs_hz.to_vec();
        ds.y = mobility.to_vec();
        ds
    }

    /// A time response: function type 1, the velocity (m/s) response to a
    /// unit force impulse (N s), abscissa time in s, real ordinates in
    /// m/(N s²).
    pub fn time_response(header: &Header, times_s: &[f64], values: &[f64]) -> Self {
        let mut ds = Self::from_header(header, function_type::TIME_RESPONSE, false);
        ds.abscissa = Axis::new(data_type::TIME, "Time", "s");
        ds.denominator = Axis::new(data_type::FORCE, "Force impulse", "N s");
        ds.x = times_s.to_vec();
        ds.y = values.iter().map(|&v| Complex64::new(v, 0.0)).collect();
        ds
    }

    /// `dataset K` for messages.
    fn label(&self) -> String {
        match self.origin {
            Some(o) => format!("dataset {}", o.index),
            None => "dataset".to_string(),
        }
    }

    /// Line of record `r` (12 for the first data line), if read from a file.
    fn record_line(&self, r: usize) -> Option<usize> {
        self.origin.map(|o| o.line + 1 + r)
    }

    /// An error at record `r` of this dataset (12: its data), naming the
    /// file, the dataset and the record's line when it was read from a
    /// file.
    pub fn error(&self, name: &str, r: usize, reason: impl std::fmt::Display) -> Error {
        error::file(
            name,
            self.record_line(r),
            format!("{}: {reason}", self.label()),
        )
    }
}

// ---------------------------------------------------------------- writing

/// `v` as a Fortran `Ew.d` field: `d` decimals, `E±xx` exponent, right
/// aligned in `width` columns.
fn fortran_e(v: f64, width: usize, decimals: usize) -> String {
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
fn printed(v: f64, width: usize, decimals: usize) -> f64 {
    parse_real(&fortran_e(v, width, decimals)).unwrap_or(f64::NAN)
}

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

/// `NONE` for an unused text field.
fn none(t: &str) -> &str {
    if t.trim().is_empty() {
        "NONE"
    } else {
        t
    }
}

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
    let mut s = String::from("    -1\n");
    match encoding {
        Encoding::Ascii => s.push_str("    58\n"),
        Encoding::Binary => {
            let bytes = n * per_point * 8;
            let _ = writeln!(
                s,
                "{:>6}b{:>6}{:>6}{:>12}{:>12}{:>6}{:>6}{:>12}{:>12}",
                58, 1, 2, 11, bytes, 0, 0, 0, 0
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
        n,
        u8::from(even.is_some()),
        fortran_e(min, 13, 5),
        fortran_e(inc, 13, 5),
        fortran_e(ds.z_value, 13, 5)
    );
    for axis in [&ds.abscissa, &ds.numerator, &ds.denominator, &ds.z_axis] {
        axis_record(&mut s, axis);
    }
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
            // Field widths of one line: 4E20.12, 2(E13.5,E20.12) or
            // E13.5,2E20.12.
            let pattern: &[usize] = match (even.is_some(), ds.complex) {
                (true, _) => &[20, 20, 20, 20],
                (false, false) => &[13, 20, 13, 20],
                (false, true) => &[13, 20, 20],
            };
            for chunk in values.chunks(pattern.len()) {
                for (v, &w) in chunk.iter().zip(pattern) {
                    s.push_str(&fortran_e(*v, w, if w == 13 { 5 } else { 12 }));
                }
                s.push('\n');
            }
            s.into_bytes()
        }
    };
    out.extend_from_slice(b"    -1\n");
    Ok(out)
}

// ---------------------------------------------------------------- reading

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

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn trim(b: &[u8]) -> &[u8] {
    let start = b.iter().position(|c| !c.is_ascii_whitespace());
    let end = b.iter().rposition(|c| !c.is_ascii_whitespace());
    match (start, end) {
        (Some(s), Some(e)) => &b[s..=e],
        _ => &[],
    }
}

fn is_end(line: &[u8]) -> bool {
    trim(line) == b"-1"
}

/// Columns `[start, start + width)` of a line, blank past its end.
fn column(line: &[u8], start: usize, width: usize) -> String {
    let end = (start + width).min(line.len());
    line.get(start..end).map(text).unwrap_or_default()
}

/// A Fortran real: `E` or `D` exponent, surrounding blanks.
fn parse_real(field: &str) -> Option<f64> {
    field.trim().replace(['D', 'd'], "E").parse().ok()
}

/// A numbered line's context for messages.
struct At<'a> {
    name: &'a str,
    dataset: usize,
    line: usize,
}

impl At<'_> {
    fn err(&self, reason: impl std::fmt::Display) -> Error {
        error::file(
            self.name,
            Some(self.line),
            format!("dataset {}: {reason}", self.dataset),
        )
    }

    /// An integer field; blank reads 0, as in Fortran.
    fn int(&self, line: &[u8], start: usize, width: usize, what: &str) -> Result<i64> {
        let f = column(line, start, width);
        let t = f.trim();
        if t.is_empty() {
            return Ok(0);
        }
        t.parse()
            .map_err(|_| self.err(format!("{what} `{t}` is not an integer")))
    }

    /// A finite real field; blank reads 0.
    fn real(&self, field: &str, what: &str) -> Result<f64> {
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

    fn nothing_past(&self, line: &[u8], column: usize, record: &str) -> Result<()> {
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

/// The 58b fields of the second line.
struct BinaryHeader {
    little_endian: bool,
    bytes: u64,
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

fn binary_header(at: &At, rest: &str) -> Result<BinaryHeader> {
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

fn read_axis(at: &At, line: &[u8], record: usize) -> Result<Axis> {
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
        *id = text(record(&records, &mut at, r + 1))
            .trim_end()
            .to_string();
    }

    let l6 = record(&records, &mut at, 6);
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
    let dir = |at: &At, d: i64, what: &str| -> Result<i32> {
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
        direction: dir(&at, response_dir, "response")?,
    };
    let reference = Dof {
        node: reference_node,
        direction: dir(&at, reference_dir, "reference")?,
    };

    let l7 = record(&records, &mut at, 7);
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
            (min + k as f64 * inc, p)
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
        function_type,
        function_id,
        version,
        load_case,
        response_entity,
        response,
        reference_entity,
        reference,
        complex,
        z_value,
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
            ordinate_type,
            even,
            unit_system,
        }),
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
    let pattern: &[usize] = match (single, even, complex) {
        (true, _, _) => &[13; 6],
        (false, true, _) => &[20; 4],
        (false, false, false) => &[13, 20, 13, 20],
        (false, false, true) => &[13, 20, 20],
    };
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

// ---------------------------------------------------------------- conversion

/// Options of [`to_mobility`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Convert {
    /// The data follows the `e^{-iωt}` convention: take complex conjugates
    /// (before any `iω` factor).
    pub conjugate: bool,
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
        let iw = Complex64::new(0.0, 2.0 * PI * f);
        let y = match num {
            data_type::ACCELERATION if f == 0.0 => {
                out.dropped_zero_hz = true;
                continue;
            }
            data_type::ACCELERATION => h / iw,
            data_type::DISPLACEMENT => h * iw,
            _ => h,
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

// ---------------------------------------------------------------- selection

/// Which dataset of a file: the command line's `FILE`, `FILE#K` or
/// `FILE@resp:dir,ref:dir`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Selection {
    /// The file's only FRF (function type 4).
    Only,
    /// The K-th dataset 58, from 1.
    Index(usize),
    /// The FRF with these response and reference degrees of freedom.
    Dofs {
        /// Response node and direction.
        response: Dof,
        /// Reference node and direction.
        reference: Dof,
    },
}

fn parse_direction(s: &str) -> Option<i32> {
    let (sign, body) = match s.strip_prefix('-') {
        Some(b) => (-1, b),
        None => (1, s.strip_prefix('+').unwrap_or(s)),
    };
    let d = match body {
        "X" | "x" => 1,
        "Y" | "y" => 2,
        "Z" | "z" => 3,
        _ => body.parse::<i32>().ok().filter(|d| (0..=6).contains(d))?,
    };
    Some(sign * d)
}

fn parse_dof(s: &str) -> Option<Dof> {
    let (node, dir) = s.split_once(':')?;
    Some(Dof {
        node: node.trim().parse().ok()?,
        direction: parse_direction(dir.trim())?,
    })
}

/// Splits `FILE`, `FILE#K` or `FILE@resp:dir,ref:dir` into the file and
/// the selection. Directions are codes (`3`, `-3`) or `X`, `Y`, `Z` with
/// an optional sign. A suffix holding a path separator is part of the
/// file name.
pub fn parse_source(arg: &str) -> Result<(String, Selection)> {
    let Some(cut) = arg.rfind(['#', '@']) else {
        return Ok((arg.to_string(), Selection::Only));
    };
    let (path, mark_rest) = arg.split_at(cut);
    let rest = mark_rest.get(1..).unwrap_or_default();
    if rest.contains(['/', '\\']) {
        return Ok((arg.to_string(), Selection::Only));
    }
    let bad = |why: &str| invalid("measured data", arg, why);
    if path.is_empty() {
        return Err(bad("names no file before its selection"));
    }
    let sel = if mark_rest.starts_with('#') {
        match rest.parse::<usize>() {
            Ok(k) if k >= 1 => Selection::Index(k),
            _ => return Err(bad("`#K` takes the number of a dataset 58, from 1")),
        }
    } else {
        let parsed = rest
            .split_once(',')
            .and_then(|(r, f)| Some((parse_dof(r)?, parse_dof(f)?)));
        match parsed {
            Some((response, reference)) => Selection::Dofs {
                response,
                reference,
            },
            None => {
                return Err(bad(
                    "`@resp:dir,ref:dir` takes node numbers and directions (-6..6 or X, Y, Z with a sign), as `@101:+Z,1:+Z`",
                ))
            }
        }
    };
    Ok((path.to_string(), sel))
}

fn list_frfs(sets: &[Dataset58]) -> String {
    let frfs: Vec<String> = sets
        .iter()
        .enumerate()
        .filter(|(_, d)| d.function_type == function_type::FRF)
        .map(|(i, d)| format!("#{} ({}, {})", i + 1, d.response, d.reference))
        .collect();
    if frfs.is_empty() {
        "none".into()
    } else {
        frfs.join(", ")
    }
}

/// The dataset a selection names among a file's datasets 58 (as
/// [`read`] returns them).
pub fn select<'a>(sets: &'a [Dataset58], sel: Selection, name: &str) -> Result<&'a Dataset58> {
    if sets.is_empty() {
        return Err(error::file(name, None, "holds no dataset 58"));
    }
    let frfs = || {
        sets.iter()
            .filter(|d| d.function_type == function_type::FRF)
    };
    match sel {
        Selection::Index(k) => sets.get(k.wrapping_sub(1)).ok_or_else(|| {
            error::file(
                name,
                None,
                format!("#{k}: the file holds {} datasets 58", sets.len()),
            )
        }),
        Selection::Only => {
            let mut it = frfs();
            match (it.next(), it.next()) {
                (Some(d), None) => Ok(d),
                (None, _) => Err(error::file(
                    name,
                    None,
                    "holds no frf (dataset 58 of function type 4)",
                )),
                _ => Err(error::file(
                    name,
                    None,
                    format!(
                        "holds several frfs ({}); choose one with `#K` or `@resp:dir,ref:dir`",
                        list_frfs(sets)
                    ),
                )),
            }
        }
        Selection::Dofs {
            response,
            reference,
        } => {
            let mut it = frfs().filter(|d| d.response == response && d.reference == reference);
            match (it.next(), it.next()) {
                (Some(d), None) => Ok(d),
                (None, _) => Err(error::file(
                    name,
                    None,
                    format!(
                        "holds no frf with response {response} and reference {reference}; frfs: {}",
                        list_frfs(sets)
                    ),
                )),
                _ => Err(error::file(
                    name,
                    None,
                    format!(
                        "holds several frfs with response {response} and reference {reference}; choose one with `#K` ({})",
                        list_frfs(sets)
                    ),
                )),
            }
        }
    }
}
