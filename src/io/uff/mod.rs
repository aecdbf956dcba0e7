//! Universal File Format (UFF) dataset 58, "function at nodal DOF": the
//! writer and reader of ASCII (`58`) and binary (`58b`) datasets, the
//! conversion of a frequency response function to mobility and of a time
//! response to times and values, and the choice of one dataset of a file,
//! of any function type.
//!
//! `mod.rs` holds the types; the work is done in `fortran.rs`
//! (fixed-width fields), `records.rs` (the dataset number line and
//! records 1–11, written and read), `write.rs`, `read.rs` (the datasets
//! and record 12's data), `convert.rs` (units, mobility, time responses)
//! and `select.rs` (`FILE#K`, `FILE@resp:dir,ref:dir` and the dataset
//! they name, for any function type: [`select_kind`]). Their public items
//! are re-exported here.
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

mod convert;
mod fortran;
mod read;
mod records;
mod select;
mod write;

pub use convert::{time_response, to_mobility, Convert, Mobility, Quantity};
pub use read::read;
pub use select::{parse_source, select, select_kind, with_dofs, Kind, Selection};
pub use write::write;

use crate::error::{self, Error};
use num_complex::Complex64;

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
