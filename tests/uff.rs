//! UFF dataset 58 / 58b: round trips, conversions to mobility, selection,
//! every refused file with its message, the deviations read leniently, and
//! files exchanged with pyuff 2.5.8 (Python) both ways.

use crate::common::python;
use num_complex::Complex64;
use std::collections::HashMap;
use std::f64::consts::PI;
use std::path::Path;
use tiresweep::grid::{FreqGrid, Spacing};
use tiresweep::io::uff::{
    self, data_type, function_type, Convert, Dataset58, Dof, Encoding, Header, Selection, PLUS_Z,
};
use tiresweep::model::ring::{self, PressureForm, RingParams, RingPoints};

type C = Complex64;

fn header() -> Header {
    Header {
        id_lines: [
            "tiresweep test".into(),
            "ring, reference tire".into(),
            String::new(),
            "NONE".into(),
            "point mobility".into(),
        ],
        response: Dof {
            node: 101,
            direction: PLUS_Z,
        },
        reference: Dof {
            node: 1,
            direction: -3,
        },
    }
}

/// The reference ring's point mobility at 270°.
fn ring_mobility(freqs_hz: &[f64]) -> Vec<C> {
    let theta = 1.5 * PI;
    let set = ring::modal_set(
        &RingParams::reference(),
        PressureForm::Prestress,
        100,
        RingPoints {
            drive_rad: theta,
            resp_rad: theta,
        },
    );
    freqs_hz
        .iter()
        .map(|&f| set.mobility(2.0 * PI * f))
        .collect()
}

fn linear(fmin: f64, fmax: f64, bins: usize) -> Vec<f64> {
    FreqGrid::new(fmin, fmax, bins, Spacing::Linear)
        .unwrap()
        .freqs_hz()
}

fn log(fmin: f64, fmax: f64, bins: usize) -> Vec<f64> {
    FreqGrid::new(fmin, fmax, bins, Spacing::Log)
        .unwrap()
        .freqs_hz()
}

fn read_one(bytes: &[u8]) -> Dataset58 {
    let mut sets = uff::read(bytes, "test.uff").unwrap();
    assert_eq!(sets.len(), 1);
    sets.remove(0)
}

fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / b.abs()
    }
}

/// Every component within `tol` relative (of itself).
fn assert_close(got: &[C], want: &[C], tol: f64, what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: lengths");
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            rel(g.re, w.re) <= tol && rel(g.im, w.im) <= tol,
            "{what}: point {k}: {g} vs {w}"
        );
    }
}

fn assert_bits(got: &[C], want: &[C], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: lengths");
    for (k, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            g.re.to_bits() == w.re.to_bits() && g.im.to_bits() == w.im.to_bits(),
            "{what}: point {k}: {g} vs {w}"
        );
    }
}

#[test]
fn frf_round_trips_in_ascii_and_binary_even_and_uneven() {
    // 1 Hz steps survive E13.5 (even); 4096 bins over 2 kHz and a log grid
    // do not (uneven).
    let grids = [
        ("linear 1 Hz", linear(0.0, 2000.0, 2001), true),
        ("linear 4096", linear(0.0, 2000.0, 4096), false),
        ("log", log(10.0, 2000.0, 500), false),
    ];
    for (what, f, even) in &grids {
        let y = ring_mobility(f);
        let ds = Dataset58::mobility(&header(), f, &y);
        for enc in [Encoding::Ascii, Encoding::Binary] {
            let what = format!("{what}, {enc:?}");
            let bytes = uff::write(&ds, enc).unwrap();
            let back = read_one(&bytes);
            let o = back.origin.unwrap();
            assert_eq!((o.index, o.line, o.encoding), (1, 1, enc), "{what}");
            assert_eq!(o.even, *even, "{what}: spacing");
            assert_eq!(o.ordinate_type, 6, "{what}");
            assert_eq!(
                back.id_lines,
                [
                    "tiresweep test",
                    "ring, reference tire",
                    "NONE",
                    "NONE",
                    "point mobility"
                ]
            );
            assert_eq!(back.function_type, function_type::FRF);
            assert_eq!(
                (back.response, back.reference),
                (header().response, header().reference)
            );
            assert_eq!(
                (back.abscissa.data_type, back.abscissa.units.as_str()),
                (data_type::FREQUENCY, "Hz")
            );
            assert_eq!(
                (back.numerator.data_type, back.numerator.units.as_str()),
                (data_type::VELOCITY, "m/s")
            );
            assert_eq!(
                (back.denominator.data_type, back.denominator.units.as_str()),
                (data_type::FORCE, "N")
            );
            assert_eq!(back.z_axis, uff::Axis::unused());
            // Abscissa: exact to 1e-9 when even, bit for bit in 58b, six
            // digits (E13.5) in ASCII uneven.
            let tol_x = match (even, enc) {
                (true, _) => 1e-9,
                (false, Encoding::Binary) => 0.0,
                (false, Encoding::Ascii) => 5e-6,
            };
            assert_eq!(back.x.len(), f.len());
            for (k, (a, b)) in back.x.iter().zip(f).enumerate() {
                assert!(rel(*a, *b) <= tol_x, "{what}: x[{k}] {a} vs {b}");
            }
            match enc {
                Encoding::Binary => assert_bits(&back.y, &y, &what),
                // E20.12: 13 significant digits.
                Encoding::Ascii => assert_close(&back.y, &y, 5e-13, &what),
            }
            let m = uff::to_mobility(&back, "test.uff", Convert::default()).unwrap();
            assert!(!m.dropped_zero_hz);
            assert_eq!(m.y, back.y);
        }
    }
}

#[test]
fn headers_state_spacing_and_the_true_byte_count() {
    let f = linear(0.0, 100.0, 11);
    let y = ring_mobility(&f);
    let even = Dataset58::mobility(&header(), &f, &y);
    let text = String::from_utf8(uff::write(&even, Encoding::Ascii).unwrap()).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "    -1");
    assert_eq!(lines[1], "    58");
    assert_eq!(
        lines[7],
        "    4         0    0         0 NONE             101   3 NONE               1  -3"
    );
    assert_eq!(
        lines[8],
        "         6        11         1  0.00000E+00  1.00000E+01  0.00000E+00"
    );
    assert_eq!(
        lines[9],
        "        18    0    0    0 Frequency            Hz"
    );
    assert_eq!(lines[13].len(), 80, "4E20.12");
    assert_eq!(lines.last(), Some(&"    -1"));

    let bin = uff::write(&even, Encoding::Binary).unwrap();
    let second = bin.split(|&b| b == b'\n').nth(1).unwrap();
    assert_eq!(
        std::str::from_utf8(second).unwrap(),
        format!(
            "    58b     1     2          11{:>12}     0     0           0           0",
            11 * 16
        )
    );
    let f = log(10.0, 100.0, 11);
    let uneven = Dataset58::mobility(&header(), &f, &ring_mobility(&f));
    let bin = uff::write(&uneven, Encoding::Binary).unwrap();
    let second = bin.split(|&b| b == b'\n').nth(1).unwrap();
    assert!(std::str::from_utf8(second)
        .unwrap()
        .contains(&format!("{:>12}", 11 * 24)));
    let text = String::from_utf8(uff::write(&uneven, Encoding::Ascii).unwrap()).unwrap();
    let rec7 = text.lines().nth(8).unwrap();
    assert_eq!(
        rec7,
        "         6        11         0  0.00000E+00  0.00000E+00  0.00000E+00"
    );
    assert_eq!(text.lines().nth(13).unwrap().len(), 53, "E13.5,2E20.12");
}

#[test]
fn time_responses_round_trip() {
    let t: Vec<f64> = (0..1000).map(|k| k as f64 * 1e-4).collect();
    let v: Vec<f64> = t
        .iter()
        .map(|&t| (-40.0 * t).exp() * (2.0 * PI * 150.0 * t).sin() * 3e-2)
        .collect();
    let ds = Dataset58::time_response(&header(), &t, &v);
    for enc in [Encoding::Ascii, Encoding::Binary] {
        let back = read_one(&uff::write(&ds, enc).unwrap());
        let o = back.origin.unwrap();
        assert!(o.even && o.ordinate_type == 4 && !back.complex);
        assert_eq!(back.function_type, function_type::TIME_RESPONSE);
        assert_eq!(back.abscissa.data_type, data_type::TIME);
        assert_eq!(back.denominator.units, "N s");
        let (tb, vb) = uff::time_response(&back, "t.uff").unwrap();
        for (a, b) in tb.iter().zip(&t) {
            assert!(rel(*a, *b) <= 1e-9);
        }
        for (a, b) in vb.iter().zip(&v) {
            let tol = if enc == Encoding::Binary { 0.0 } else { 5e-13 };
            assert!(rel(*a, *b) <= tol, "{enc:?}: {a} vs {b}");
        }
        let e = uff::to_mobility(&back, "t.uff", Convert::default())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("function type 1 (time response), where 4 (frequency response function) is expected")
                && e.contains("t.uff, line 8: dataset 1"),
            "{e}"
        );
    }
}

/// A dataset of `kind` (numerator data type) holding the FRF `data`.
fn frf_of(kind: i64, units: &str, f: &[f64], data: &[C]) -> Dataset58 {
    let mut ds = Dataset58::mobility(&header(), f, data);
    ds.numerator = uff::Axis::new(kind, "Response", units);
    ds
}

#[test]
fn receptance_accelerance_and_mobility_files_read_back_as_the_same_mobility() {
    let f = linear(0.0, 1000.0, 1001);
    let y = ring_mobility(&f);
    let iw = |f: f64| C::new(0.0, 2.0 * PI * f);
    let accel: Vec<C> = f.iter().zip(&y).map(|(&f, &y)| iw(f) * y).collect();
    // Receptance needs f > 0.
    let (fr, yr) = (&f[1..], &y[1..]);
    let recept: Vec<C> = fr.iter().zip(yr).map(|(&f, &y)| y / iw(f)).collect();
    let g = 9.806_65;
    // (what, dataset, expected frequencies and mobility, 0 Hz dropped)
    type Case<'a> = (&'a str, Dataset58, &'a [f64], &'a [C], bool);
    let cases: Vec<Case> = vec![
        (
            "accelerance",
            frf_of(12, "m/s^2", &f, &accel),
            &f[1..],
            &y[1..],
            true,
        ),
        (
            "accelerance in g",
            frf_of(
                12,
                "g",
                &f,
                &accel.iter().map(|a| a / g).collect::<Vec<_>>(),
            ),
            &f[1..],
            &y[1..],
            true,
        ),
        ("receptance", frf_of(8, "m", fr, &recept), fr, yr, false),
        (
            "receptance in mm",
            frf_of(
                8,
                "mm",
                fr,
                &recept.iter().map(|x| x * 1e3).collect::<Vec<_>>(),
            ),
            fr,
            yr,
            false,
        ),
        (
            "mobility in mm/s",
            frf_of(
                11,
                "mm/s",
                &f,
                &y.iter().map(|v| v * 1e3).collect::<Vec<_>>(),
            ),
            &f[..],
            &y[..],
            false,
        ),
    ];
    for (what, ds, want_f, want_y, dropped) in cases {
        for enc in [Encoding::Binary, Encoding::Ascii] {
            let back = read_one(&uff::write(&ds, enc).unwrap());
            let m = uff::to_mobility(&back, "x.uff", Convert::default()).unwrap();
            assert_eq!(m.dropped_zero_hz, dropped, "{what}");
            assert_eq!(m.freqs_hz.len(), want_f.len(), "{what}");
            for (a, b) in m.freqs_hz.iter().zip(want_f) {
                assert!(rel(*a, *b) <= 1e-9, "{what}");
            }
            let tol = if enc == Encoding::Binary {
                1e-14
            } else {
                2e-12
            };
            assert_close(&m.y, want_y, tol, &format!("{what}, {enc:?}"));
        }
    }
}

#[test]
fn conjugate_reads_data_of_the_other_time_convention() {
    let f = linear(0.0, 500.0, 501);
    let y = ring_mobility(&f);
    // With e^{-iωt}: the same FRFs conjugated; velocity = -iω displacement.
    let y_minus: Vec<C> = y.iter().map(|v| v.conj()).collect();
    let a_minus: Vec<C> = f
        .iter()
        .zip(&y_minus)
        .map(|(&f, &v)| C::new(0.0, -2.0 * PI * f) * v)
        .collect();
    for (ds, want) in [
        (frf_of(11, "m/s", &f, &y_minus), &y[..]),
        (frf_of(12, "m/s^2", &f, &a_minus), &y[1..]),
    ] {
        let back = read_one(&uff::write(&ds, Encoding::Binary).unwrap());
        let m = uff::to_mobility(
            &back,
            "c.uff",
            Convert {
                conjugate: true,
                ..Convert::default()
            },
        )
        .unwrap();
        assert_close(&m.y, want, 1e-14, "conjugated");
        let plain = uff::to_mobility(&back, "c.uff", Convert::default()).unwrap();
        assert!(plain
            .y
            .iter()
            .zip(want)
            .any(|(a, b)| (a - b).norm() > 1e-3 * b.norm()));
    }
}

#[test]
fn selection_by_number_and_by_dofs() {
    let f = linear(0.0, 100.0, 101);
    let y = ring_mobility(&f);
    let a = Dataset58::mobility(&header(), &f, &y);
    let mut coh = Dataset58::mobility(&header(), &f, &vec![C::new(0.9, 0.0); f.len()]);
    coh.function_type = function_type::COHERENCE;
    coh.complex = false;
    let mut b = a.clone();
    b.response.node = 102;
    let mut file = uff::write(&a, Encoding::Ascii).unwrap();
    // A dataset of another type between them is skipped.
    file.extend_from_slice(b"    -1\n   151\nmodel\ndescription\n    -1\n");
    file.extend(uff::write(&coh, Encoding::Binary).unwrap());
    file.extend(uff::write(&b, Encoding::Ascii).unwrap());
    let sets = uff::read(&file, "m.uff").unwrap();
    assert_eq!(sets.len(), 3);
    let idx: Vec<usize> = sets.iter().map(|d| d.origin.unwrap().index).collect();
    assert_eq!(idx, [1, 2, 3]);
    let e = uff::select(&sets, Selection::Only, "m.uff")
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        "m.uff: holds several frfs (#1 (101:+3, 1:-3), #3 (102:+3, 1:-3)); choose one with `#K` or `@resp:dir,ref:dir`"
    );
    let c = uff::select(&sets, Selection::Index(2), "m.uff").unwrap();
    assert_eq!(c.function_type, function_type::COHERENCE);
    let e = uff::to_mobility(c, "m.uff", Convert::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("dataset 2: record 6: function type 6 (coherence)"),
        "{e}"
    );
    let (path, sel) = uff::parse_source("m.uff@102:+Z,1:-Z").unwrap();
    assert_eq!(path, "m.uff");
    let d = uff::select(&sets, sel, &path).unwrap();
    assert_eq!(d.origin.unwrap().index, 3);
    let e = uff::select(&sets, Selection::Index(9), "m.uff")
        .unwrap_err()
        .to_string();
    assert_eq!(e, "m.uff: #9: the file holds 3 datasets 58");
    let (_, sel) = uff::parse_source("m.uff@7:3,1:3").unwrap();
    let e = uff::select(&sets, sel, "m.uff").unwrap_err().to_string();
    assert!(
        e.contains("holds no frf with response 7:+3 and reference 1:+3"),
        "{e}"
    );
    let e = uff::select(&[], Selection::Only, "e.uff")
        .unwrap_err()
        .to_string();
    assert_eq!(e, "e.uff: holds no dataset 58");
    assert!(uff::read(b"", "e.uff").unwrap().is_empty());
}

#[test]
fn parse_source_forms() {
    let dof = |node, direction| Dof { node, direction };
    assert_eq!(
        uff::parse_source("a.uff").unwrap(),
        ("a.uff".into(), Selection::Only)
    );
    assert_eq!(
        uff::parse_source("dir/a.uff#12").unwrap(),
        ("dir/a.uff".into(), Selection::Index(12))
    );
    assert_eq!(
        uff::parse_source("a.uff@101:+Z,1:3").unwrap().1,
        Selection::Dofs {
            response: dof(101, 3),
            reference: dof(1, 3)
        }
    );
    assert_eq!(
        uff::parse_source("a.uff@5:-x,6:-6").unwrap().1,
        Selection::Dofs {
            response: dof(5, -1),
            reference: dof(6, -6)
        }
    );
    assert_eq!(
        uff::parse_source("take#2/a.uff").unwrap(),
        ("take#2/a.uff".into(), Selection::Only)
    );
    for bad in [
        "a.uff#0",
        "a.uff#x",
        "#3",
        "a.uff@1:3",
        "a.uff@1:7,1:3",
        "a.uff@x:3,1:3",
    ] {
        let e = uff::parse_source(bad).unwrap_err().to_string();
        assert!(e.contains(bad), "{bad}: {e}");
    }
}

#[test]
fn the_writer_refuses_what_the_format_cannot_hold() {
    let f = [10.0, 20.0, 30.0];
    let y = [C::new(1e-3, 0.0); 3];
    let cases: Vec<(Dataset58, Encoding, &str)> = vec![
        (
            Dataset58::mobility(&header(), &f, &[C::new(f64::NAN, 0.0); 3]),
            Encoding::Binary,
            "`ordinates` = value 1: must be finite",
        ),
        (
            Dataset58::mobility(&header(), &[10.0, 10.0, 30.0], &y),
            Encoding::Binary,
            "value 2 must be above the one before",
        ),
        (
            Dataset58::mobility(&header(), &f, &y[..2]),
            Encoding::Binary,
            "one per abscissa value",
        ),
        (
            Dataset58::mobility(&header(), &[1000.0001, 1000.0002, 1000.0004], &y),
            Encoding::Ascii,
            "write binary 58b",
        ),
        (
            {
                let mut d = Dataset58::mobility(&header(), &f, &y);
                d.id_lines[2] = "x".repeat(81);
                d
            },
            Encoding::Ascii,
            "id line 3",
        ),
        (
            {
                let mut d = Dataset58::mobility(&header(), &f, &y);
                d.response.direction = 7;
                d
            },
            Encoding::Ascii,
            "response direction",
        ),
        (
            {
                let mut d = Dataset58::mobility(&header(), &f, &y);
                d.reference.node = 12_345_678_901;
                d
            },
            Encoding::Ascii,
            "reference node",
        ),
        (
            Dataset58::time_response(&header(), &f, &[1.0; 3]),
            Encoding::Ascii,
            "",
        ),
    ];
    for (ds, enc, want) in cases {
        match uff::write(&ds, enc) {
            Ok(_) => assert!(want.is_empty(), "accepted, expected {want}"),
            Err(e) => assert!(!want.is_empty() && e.to_string().contains(want), "{e}"),
        }
    }
    // The same close abscissa is exact in 58b.
    let close = [1000.0001, 1000.0002, 1000.0004];
    let ds = Dataset58::mobility(&header(), &close, &y);
    let back = read_one(&uff::write(&ds, Encoding::Binary).unwrap());
    assert_eq!(back.x, close);
}

// ---------------------------------------------------------------- bad files

/// A small ASCII file: 5 points, even, complex (lines 14–16 hold data,
/// line 17 closes).
fn small() -> String {
    let f = [0.0, 10.0, 20.0, 30.0, 40.0];
    let y: Vec<C> = (1..=5).map(|k| C::new(k as f64 * 1e-3, -1e-4)).collect();
    String::from_utf8(uff::write(&Dataset58::mobility(&header(), &f, &y), Encoding::Ascii).unwrap())
        .unwrap()
}

fn with_line(text: &str, n: usize, new: &str) -> String {
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    lines[n - 1] = new.to_string();
    lines.join("\n") + "\n"
}

fn first_lines(text: &str, n: usize) -> String {
    text.lines().take(n).collect::<Vec<_>>().join("\n") + "\n"
}

fn read_err(bytes: &[u8]) -> String {
    uff::read(bytes, "bad.uff").unwrap_err().to_string()
}

fn convert_err(bytes: &[u8]) -> String {
    let sets = uff::read(bytes, "bad.uff").unwrap();
    uff::to_mobility(&sets[0], "bad.uff", Convert::default())
        .unwrap_err()
        .to_string()
}

#[test]
fn every_bad_ascii_file_gets_one_message_naming_file_dataset_and_line() {
    let good = small();
    let line = |n: usize| good.lines().nth(n - 1).unwrap().to_string();
    assert_eq!(line(17), "    -1");
    assert_eq!(line(16).len(), 40);
    let field = |n: usize, k: usize, new: &str| {
        let mut l = line(n);
        l.replace_range(20 * k..20 * (k + 1), &format!("{new:>20}"));
        with_line(&good, n, &l)
    };
    let mut rec6 = line(8);
    rec6.replace_range(41..51, "       abc");
    let rec7_count = |n: usize| {
        let mut l = line(9);
        l.replace_range(10..20, &format!("{n:>10}"));
        with_line(&good, 9, &l)
    };
    let cases: Vec<(String, &str)> = vec![
        (
            first_lines(&good, 10),
            "bad.uff, line 10: dataset 1: truncated: the file ends before record 9",
        ),
        (
            first_lines(&good, 16),
            "bad.uff, line 16: dataset 1: truncated: the file ends inside the data (no closing `-1`)",
        ),
        (
            first_lines(&good, 8) + "    -1\n",
            "bad.uff, line 9: dataset 1: truncated: the dataset ends before record 7",
        ),
        (
            with_line(&good, 9, &(line(9) + "  1.00000E+00")),
            "bad.uff, line 9: dataset 1: record 7 has text past its last field (column 70 on: `1.00000E+00`): wrong field count",
        ),
        (
            with_line(&good, 14, &line(14)[..60]),
            "bad.uff, line 14: dataset 1: a data line holds 3 values, 4 expected (only the last may hold fewer): wrong field count",
        ),
        (
            with_line(&good, 16, &(line(16) + &format!("{:>20}", "1.0E+00").repeat(3))),
            "bad.uff, line 16: dataset 1: a data line has text past its last field (column 81 on",
        ),
        (
            field(15, 1, "1.2.3E+00"),
            "bad.uff, line 15: dataset 1: data value `1.2.3E+00` is not a number",
        ),
        (
            field(14, 2, "NaN"),
            "bad.uff, line 14: dataset 1: data value `NaN` is not finite",
        ),
        (
            field(16, 0, "-inf"),
            "bad.uff, line 16: dataset 1: data value `-inf` is not finite",
        ),
        (
            with_line(&good, 8, &rec6),
            "bad.uff, line 8: dataset 1: record 6: response node `abc` is not an integer",
        ),
        (
            rec7_count(6),
            "bad.uff, line 17: dataset 1: record 7 declares 6 points (12 values), the data holds 10 values",
        ),
        (
            rec7_count(4),
            "bad.uff, line 16: dataset 1: the data holds more than the 4 points (8 values) record 7 declares",
        ),
        (
            rec7_count(0),
            "bad.uff, line 9: dataset 1: record 7: number of points 0 is not positive",
        ),
        (
            with_line(&good, 9, &("         3".to_string() + &line(9)[10..])),
            "bad.uff, line 9: dataset 1: record 7: ordinate data type 3 is none of 2 (real single), 4 (real double), 5 (complex single), 6 (complex double)",
        ),
        (
            with_line(&good, 9, &(line(9)[..20].to_string() + "         2" + &line(9)[30..])),
            "bad.uff, line 9: dataset 1: record 7: abscissa spacing 2 is neither 0 (uneven) nor 1 (even)",
        ),
        (
            with_line(&good, 8, &(line(8)[..51].to_string() + "   9" + &line(8)[55..])),
            "bad.uff, line 8: dataset 1: record 6: response direction 9 is not a direction code (-6 to 6)",
        ),
        (
            with_line(&good, 1, "hello"),
            "bad.uff, line 1: expected `    -1` opening a dataset, found `hello`",
        ),
        (
            with_line(&good, 2, "  fifty-eight"),
            "bad.uff, line 2: dataset number `fifty-eight` is not an integer",
        ),
        (
            "    -1\n   151\nmodel\n".to_string(),
            "bad.uff, line 3: truncated: dataset 151 opened on line 1 has no closing `-1`",
        ),
        (
            "    -1\n".to_string(),
            "bad.uff, line 1: truncated: the file ends after a dataset's opening `-1`",
        ),
        (
            "    -1\n  2414b     1     2\n    -1\n".to_string(),
            "bad.uff, line 2: binary dataset 2414b cannot be skipped; only 58b is read",
        ),
        (
            // A bad second dataset is named as dataset 2, lines counted on.
            good.clone() + &field(15, 1, "x"),
            "bad.uff, line 32: dataset 2: data value `x` is not a number",
        ),
    ];
    for (text, want) in &cases {
        let e = read_err(text.as_bytes());
        assert!(e.starts_with(want), "\n got: {e}\nwant: {want}");
    }
}

#[test]
fn conversion_refusals_name_the_record() {
    let good = small();
    let line = |n: usize| good.lines().nth(n - 1).unwrap().to_string();
    let units = |n: usize, u: &str| {
        let l = line(n);
        with_line(&good, n, &format!("{} {u}", &l[..46]))
    };
    let code = |n: usize, c: i64| with_line(&good, n, &format!("{c:>10}{}", &line(n)[10..]));
    let cases: Vec<(String, &str)> = vec![
        (
            with_line(&good, 8, &format!("    2{}", &line(8)[5..])),
            "bad.uff, line 8: dataset 1: record 6: function type 2 (auto spectrum), where 4 (frequency response function) is expected",
        ),
        (
            with_line(&good, 8, &format!("   99{}", &line(8)[5..])),
            "bad.uff, line 8: dataset 1: record 6: function type 99 (not a defined function type)",
        ),
        (
            units(11, "in/s"),
            "bad.uff, line 11: dataset 1: record 9: unknown units `in/s` for velocity",
        ),
        (
            units(12, "lbf"),
            "bad.uff, line 12: dataset 1: record 10: unknown units `lbf` for excitation force",
        ),
        (
            units(10, "rad/s"),
            "bad.uff, line 10: dataset 1: record 8: unknown units `rad/s` for frequency",
        ),
        (
            code(10, 17),
            "bad.uff, line 10: dataset 1: record 8: abscissa data type 17 (time), where 18 (frequency) is expected",
        ),
        (
            code(11, 15),
            "bad.uff, line 11: dataset 1: record 9: ordinate numerator data type 15 (pressure) is none of 8 (displacement), 11 (velocity), 12 (acceleration)",
        ),
        (
            code(12, 9),
            "bad.uff, line 12: dataset 1: record 10: ordinate denominator data type 9 (reaction force) is not 13 (excitation force)",
        ),
        (
            "    -1\n   164\n         5  mm (milli newton)         2\n  1.0D+03  1.0D+03  1.0D+00\n  2.7315D+02\n    -1\n".to_string()
                + &units(11, "NONE"),
            "bad.uff, line 17: dataset 1: record 9: unknown units: no units label, and dataset 164 on line 1 sets unit system 5 (not si, 1)",
        ),
    ];
    for (text, want) in &cases {
        let e = convert_err(text.as_bytes());
        assert!(e.starts_with(want), "\n got: {e}\nwant: {want}");
    }
    // An SI dataset 164 is fine, and so are explicit labels under another
    // unit system.
    let si = "    -1\n   164\n         1  SI                        2\n  1.0D+00  1.0D+00  1.0D+00\n  2.7315D+02\n    -1\n";
    let mm = si.replace("         1  SI", "         5  MM");
    for text in [si.to_string() + &good, mm + &good] {
        let sets = uff::read(text.as_bytes(), "ok.uff").unwrap();
        assert_eq!(sets[0].origin.unwrap().unit_system.unwrap().line, 1);
        uff::to_mobility(&sets[0], "ok.uff", Convert::default()).unwrap();
    }
}

/// The binary file of `ds`, split into header text (through record 11),
/// data and the closing line.
fn split_binary(ds: &Dataset58) -> (String, Vec<u8>) {
    let bytes = uff::write(ds, Encoding::Binary).unwrap();
    let mut ends = bytes
        .iter()
        .enumerate()
        .filter(|(_, &b)| b == b'\n')
        .map(|(i, _)| i);
    let cut = ends.nth(12).unwrap() + 1;
    let head = String::from_utf8(bytes[..cut].to_vec()).unwrap();
    let data = bytes[cut..bytes.len() - 7].to_vec();
    assert_eq!(&bytes[bytes.len() - 7..], b"    -1\n");
    (head, data)
}

fn with_byte_count(head: &str, bytes: usize) -> String {
    let mut lines: Vec<String> = head.lines().map(String::from).collect();
    lines[1].replace_range(31..43, &format!("{bytes:>12}"));
    lines.join("\n") + "\n"
}

fn assemble(head: &str, data: &[u8], tail: &[u8]) -> Vec<u8> {
    let mut out = head.as_bytes().to_vec();
    out.extend_from_slice(data);
    out.extend_from_slice(tail);
    out
}

#[test]
fn bad_binary_files_get_messages_too() {
    let f = linear(0.0, 40.0, 5);
    let y = ring_mobility(&f);
    let (head, data) = split_binary(&Dataset58::mobility(&header(), &f, &y));
    assert_eq!(data.len(), 5 * 16);
    let mut nan = data.clone();
    nan[16 * 2 + 8..16 * 2 + 16].copy_from_slice(&f64::NAN.to_le_bytes());
    let header_field = |k: usize, v: &str| {
        let mut lines: Vec<String> = head.lines().map(String::from).collect();
        let cols = [(7, 13), (13, 19), (19, 31), (31, 43)][k];
        lines[1].replace_range(cols.0..cols.1, &format!("{v:>w$}", w = cols.1 - cols.0));
        lines.join("\n") + "\n"
    };
    let cases: Vec<(Vec<u8>, &str)> = vec![
        (
            assemble(&head, &data[..70], b""),
            "bad.uff, line 14: dataset 1: truncated: record 7's 5 points take 80 bytes of binary data, the file has 70 left",
        ),
        (
            assemble(&head, &data[..72], b"    -1\n"),
            "bad.uff, line 14: dataset 1: truncated: record 7's 5 points take 80 bytes of binary data, the file has 79 left",
        ),
        (
            assemble(&with_byte_count(&head, 64), &data[..64], b"    -1\n"),
            "bad.uff, line 14: dataset 1: the 58b line declares 64 bytes, but record 7's 5 points take 80",
        ),
        (
            assemble(&head, &[&data[..], &[0u8; 8]].concat(), b"    -1\n"),
            "bad.uff, line 14: dataset 1: no closing `    -1` after the 80 bytes of binary data that record 7 declares; the binary data up to the next `    -1` holds 88 bytes",
        ),
        (
            assemble(&head, &nan, b"    -1\n"),
            "bad.uff, line 14: dataset 1: binary data: point 3 holds NaN, not a finite number",
        ),
        (
            assemble(&header_field(1, "3"), &data, b"    -1\n"),
            "bad.uff, line 2: dataset 1: 58b floating-point format 3 (ibm 5/370) is not read; only 2 (ieee 754)",
        ),
        (
            assemble(&header_field(0, "0"), &data, b"    -1\n"),
            "bad.uff, line 2: dataset 1: 58b byte ordering 0 is neither 1 (little endian) nor 2 (big endian)",
        ),
        (
            assemble(&header_field(2, "12"), &data, b"    -1\n"),
            "bad.uff, line 2: dataset 1: 58b declares 12 ascii lines; dataset 58 has 11",
        ),
        (
            assemble(&header_field(3, "lots"), &data, b"    -1\n"),
            "bad.uff, line 2: dataset 1: 58b number of bytes `lots` is not an integer",
        ),
        (
            assemble("    -1\n    58b     1     2\n", &[], b""),
            "bad.uff, line 2: dataset 1: the 58b line holds 2 fields after `58b`, 4 expected",
        ),
    ];
    for (bytes, want) in &cases {
        let e = read_err(bytes);
        assert!(e.starts_with(want), "\n got: {e}\nwant: {want}");
    }
    // Lines go on being counted through binary data (its newline bytes).
    let file = assemble(&head, &data, b"    -1\n");
    let bad = with_line(&small(), 14, "garbage");
    let mut both = file.clone();
    both.extend_from_slice(bad.as_bytes());
    let newlines = file.iter().filter(|&&b| b == b'\n').count();
    let e = read_err(&both);
    assert!(
        e.starts_with(&format!(
            "bad.uff, line {}: dataset 2: data value `garbage`",
            newlines + 14
        )),
        "{e}"
    );
}

#[test]
fn deviations_from_the_spec_are_read_leniently() {
    let f = log(10.0, 100.0, 7);
    let y = ring_mobility(&f);
    let want =
        read_one(&uff::write(&Dataset58::mobility(&header(), &f, &y), Encoding::Binary).unwrap());
    let (head, data) = split_binary(&Dataset58::mobility(&header(), &f, &y));
    assert_eq!(data.len(), 7 * 24);
    let same = |bytes: &[u8], what: &str| {
        let got = read_one(bytes);
        assert_eq!((&got.x, &got.y), (&want.x, &want.y), "{what}");
    };
    // pyuff 2.5.8: 8 bytes per point declared, closing line straight after.
    same(
        &assemble(&with_byte_count(&head, 7 * 8), &data, b"    -1\n"),
        "pyuff count",
    );
    // A line end before the closing line; CR LF; no final line end.
    same(&assemble(&head, &data, b"\n    -1\n"), "line end");
    same(&assemble(&head, &data, b"\r\n    -1\r\n"), "crlf");
    same(&assemble(&head, &data, b"    -1"), "no final line end");
    // UC-SDRL's reading: a 4-byte abscissa, told by the declared count.
    let mut single_x = Vec::new();
    for (x, y) in f.iter().zip(&y) {
        single_x.extend_from_slice(&(*x as f32).to_le_bytes());
        single_x.extend_from_slice(&y.re.to_le_bytes());
        single_x.extend_from_slice(&y.im.to_le_bytes());
    }
    let got = read_one(&assemble(
        &with_byte_count(&head, 7 * 20),
        &single_x,
        b"    -1\n",
    ));
    assert_eq!(got.y, want.y);
    for (a, b) in got.x.iter().zip(&f) {
        assert!(rel(*a, *b) < 1e-7);
    }
    // Big endian.
    let big: Vec<u8> = data
        .chunks(8)
        .flat_map(|c| c.iter().rev().copied().collect::<Vec<_>>())
        .collect();
    let big_head = head.replacen("    58b     1", "    58b     2", 1);
    same(&assemble(&big_head, &big, b"    -1\n"), "big endian");
    // ASCII with CR LF line ends, Fortran `D` exponents, lowercase `e`.
    let text = String::from_utf8(uff::write(&want, Encoding::Ascii).unwrap()).unwrap();
    let ascii = read_one(text.as_bytes());
    for variant in [
        text.replace('\n', "\r\n"),
        text.replace("E+", "D+").replace("E-", "D-"),
        text.replace('E', "e").replace("NONe", "NONE"),
    ] {
        let got = read_one(variant.as_bytes());
        assert_eq!((&got.x, &got.y), (&ascii.x, &ascii.y));
    }
    // Blank lines between datasets.
    let two = format!("{text}\n\n{text}");
    assert_eq!(uff::read(two.as_bytes(), "two.uff").unwrap().len(), 2);
}

#[test]
fn single_precision_and_real_cases_are_read() {
    // Cases 1–6 of record 12 written by hand: 6E13.5 for single precision,
    // 2(E13.5,E20.12) for real double uneven.
    let head = |ord: i64, n: usize, even: bool| {
        let mut s = String::from("    -1\n    58\nNONE\nNONE\nNONE\nNONE\nNONE\n");
        s += &format!(
            "{:>5}{:>10}{:>5}{:>10} {:<10}{:>10}{:>4} {:<10}{:>10}{:>4}\n",
            4, 0, 0, 0, "NONE", 1, 3, "NONE", 1, 3
        );
        s += &format!(
            "{ord:>10}{n:>10}{:>10}  0.00000E+00  1.00000E+01  0.00000E+00\n",
            u8::from(even)
        );
        for (t, u) in [(18, "Hz"), (11, "m/s"), (13, "N"), (0, "NONE")] {
            s += &format!("{t:>10}{:>5}{:>5}{:>5} {:<20} {u}\n", 0, 0, 0, "NONE");
        }
        s
    };
    let e13 = |v: f64| {
        format!(
            "{:>13}",
            format!("{v:.5E}")
                .replace("E", "E+0")
                .replace("E+0-", "E-0")
        )
    };
    let cases: Vec<(String, Vec<f64>, Vec<C>)> = vec![
        (
            head(2, 7, true)
                + &(1..=6).map(|k| e13(k as f64)).collect::<String>()
                + "\n"
                + &e13(7.0)
                + "\n",
            (0..7).map(|k| 10.0 * k as f64).collect(),
            (1..=7).map(|k| C::new(k as f64, 0.0)).collect(),
        ),
        (
            head(5, 4, false)
                + &[1.0, 2.0, 3.0, 2.0, 4.0, 5.0].map(e13).concat()
                + "\n"
                + &[3.0, 6.0, 7.0, 4.0, 8.0, 9.0].map(e13).concat()
                + "\n",
            vec![1.0, 2.0, 3.0, 4.0],
            vec![
                C::new(2.0, 3.0),
                C::new(4.0, 5.0),
                C::new(6.0, 7.0),
                C::new(8.0, 9.0),
            ],
        ),
        (
            head(4, 3, false)
                + &format!(
                    "{}{:>20}{}{:>20}\n",
                    e13(1.0),
                    "2.500000000000E+00",
                    e13(2.0),
                    "3.500000000000E+00"
                )
                + &format!("{}{:>20}\n", e13(3.0), "4.500000000000E+00"),
            vec![1.0, 2.0, 3.0],
            vec![C::new(2.5, 0.0), C::new(3.5, 0.0), C::new(4.5, 0.0)],
        ),
    ];
    for (text, x, y) in cases {
        let d = read_one((text + "    -1\n").as_bytes());
        assert_eq!(d.x, x);
        assert_eq!(d.y, y);
    }
}

// ---------------------------------------------------------------- pyuff

fn write_npy_f64(path: &Path, v: &[f64]) {
    npyz::to_file_1d(path, v.iter().copied()).unwrap();
}

fn write_npy_c64(path: &Path, v: &[C]) {
    npyz::to_file_1d(path, v.iter().copied()).unwrap();
}

fn read_npy<T: npyz::Deserialize>(path: &Path) -> Vec<T> {
    let bytes = std::fs::read(path).unwrap();
    npyz::NpyFile::new(&bytes[..])
        .unwrap()
        .into_vec::<T>()
        .unwrap()
}

/// pyuff's view of a file: fields per dataset 58 (from 1), x and data.
struct PyuffView {
    fields: HashMap<(usize, String), String>,
    dir: tempfile::TempDir,
}

impl PyuffView {
    fn read(py: &Path, file: &Path) -> Self {
        let dir = tempfile::tempdir().unwrap();
        let out = python::run(
            py,
            "uff_read.py",
            &[file.as_os_str(), dir.path().as_os_str()],
        );
        let mut fields = HashMap::new();
        for line in out.lines() {
            let mut it = line.splitn(3, ' ');
            let (k, key, value) = (
                it.next().unwrap(),
                it.next().unwrap(),
                it.next().unwrap_or(""),
            );
            fields.insert((k.parse().unwrap(), key.to_string()), value.to_string());
        }
        Self { fields, dir }
    }

    fn get(&self, k: usize, key: &str) -> &str {
        &self.fields[&(k, key.to_string())]
    }

    fn int(&self, k: usize, key: &str) -> i64 {
        self.get(k, key).parse().unwrap()
    }

    fn x(&self, k: usize) -> Vec<f64> {
        read_npy(&self.dir.path().join(format!("{k}_x.npy")))
    }

    fn data(&self, k: usize) -> Vec<C> {
        read_npy(&self.dir.path().join(format!("{k}_data.npy")))
    }
}

#[test]
fn pyuff_reads_the_files_tiresweep_writes() {
    let Some(py) = python::python("pyuff_reads_the_files_tiresweep_writes") else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let even_f = linear(0.0, 2000.0, 2001);
    let log_f = log(10.0, 2000.0, 300);
    let t: Vec<f64> = (0..256).map(|k| k as f64 * 1e-4).collect();
    let v: Vec<f64> = t
        .iter()
        .map(|&t| (2.0 * PI * 120.0 * t).sin() * (-30.0 * t).exp())
        .collect();
    let mut other = header();
    other.response = Dof {
        node: 7,
        direction: -2,
    };
    other.reference = Dof {
        node: 33,
        direction: 1,
    };
    let sets = [
        Dataset58::mobility(&header(), &even_f, &ring_mobility(&even_f)),
        Dataset58::mobility(&other, &log_f, &ring_mobility(&log_f)),
        Dataset58::time_response(&header(), &t, &v),
    ];
    for enc in [Encoding::Ascii, Encoding::Binary] {
        let path = tmp.path().join(format!("{enc:?}.uff"));
        let bytes: Vec<u8> = sets
            .iter()
            .flat_map(|d| uff::write(d, enc).unwrap())
            .collect();
        std::fs::write(&path, bytes).unwrap();
        let view = PyuffView::read(&py, &path);
        for (k, ds) in sets.iter().enumerate() {
            let k = k + 1;
            let what = format!("{enc:?}, dataset {k}");
            assert_eq!(
                view.int(k, "binary"),
                i64::from(enc == Encoding::Binary),
                "{what}"
            );
            assert_eq!(view.int(k, "func_type"), ds.function_type, "{what}");
            assert_eq!(view.int(k, "rsp_node"), ds.response.node, "{what}");
            assert_eq!(
                view.int(k, "rsp_dir"),
                i64::from(ds.response.direction),
                "{what}"
            );
            assert_eq!(view.int(k, "ref_node"), ds.reference.node, "{what}");
            assert_eq!(
                view.int(k, "ref_dir"),
                i64::from(ds.reference.direction),
                "{what}"
            );
            assert_eq!(
                view.int(k, "ordinate_spec_data_type"),
                data_type::VELOCITY,
                "{what}"
            );
            assert_eq!(
                view.int(k, "orddenom_spec_data_type"),
                data_type::FORCE,
                "{what}"
            );
            assert_eq!(
                view.int(k, "abscissa_spec_data_type"),
                ds.abscissa.data_type,
                "{what}"
            );
            assert_eq!(
                view.get(k, "abscissa_axis_units_lab"),
                ds.abscissa.units,
                "{what}"
            );
            assert_eq!(view.get(k, "id1"), "tiresweep test", "{what}");
            assert_eq!(view.get(k, "id5"), "point mobility", "{what}");
            let even = k != 2;
            assert_eq!(view.int(k, "abscissa_spacing"), i64::from(even), "{what}");
            let x = view.x(k);
            assert_eq!(x.len(), ds.x.len(), "{what}");
            let tol_x = match (even, enc) {
                (true, _) => 1e-9,
                (false, Encoding::Binary) => 0.0,
                (false, Encoding::Ascii) => 5e-6,
            };
            for (a, b) in x.iter().zip(&ds.x) {
                assert!(rel(*a, *b) <= tol_x, "{what}: x {a} vs {b}");
            }
            let data = view.data(k);
            match enc {
                Encoding::Binary => assert_bits(&data, &ds.y, &what),
                Encoding::Ascii => assert_close(&data, &ds.y, 5e-13, &what),
            }
        }
    }
}

#[test]
fn tiresweep_reads_the_files_pyuff_writes() {
    let Some(py) = python::python("tiresweep_reads_the_files_pyuff_writes") else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let f = linear(0.0, 1000.0, 1001);
    let y = ring_mobility(&f);
    let (fp, yp) = (tmp.path().join("f.npy"), tmp.path().join("y.npy"));
    write_npy_f64(&fp, &f);
    write_npy_c64(&yp, &y);
    let (f1, y1) = (tmp.path().join("f1.npy"), tmp.path().join("y1.npy"));
    write_npy_f64(&f1, &f[1..]);
    write_npy_c64(&y1, &y[1..]);
    for binary in [false, true] {
        for even in [false, true] {
            for kind in ["mobility", "accelerance", "receptance"] {
                let what = format!("{kind}, binary {binary}, even {even}");
                let out = tmp.path().join("p.uff");
                let (fa, ya) = if kind == "receptance" {
                    (&f1, &y1)
                } else {
                    (&fp, &yp)
                };
                let mut args: Vec<String> = vec![
                    out.display().to_string(),
                    "--freq".into(),
                    fa.display().to_string(),
                    "--mobility".into(),
                    ya.display().to_string(),
                    "--as".into(),
                    kind.into(),
                    "--rsp".into(),
                    "101:3".into(),
                    "--ref".into(),
                    "1:-3".into(),
                    "--units".into(),
                ];
                if binary {
                    args.push("--binary".into());
                }
                if even {
                    args.push("--even".into());
                }
                python::run(&py, "uff_write.py", &args);
                let bytes = std::fs::read(&out).unwrap();
                let sets = uff::read(&bytes, "p.uff").unwrap();
                assert_eq!(sets.len(), 1, "{what}");
                let d = uff::select(&sets, Selection::Only, "p.uff").unwrap();
                let o = d.origin.unwrap();
                assert_eq!(o.encoding == Encoding::Binary, binary, "{what}");
                assert_eq!((o.even, o.ordinate_type), (even, 6), "{what}");
                assert_eq!(o.unit_system.unwrap().code, 1);
                assert_eq!(
                    (d.response, d.reference),
                    (header().response, header().reference)
                );
                assert_eq!(d.id_lines[0], "pyuff");
                let m = uff::to_mobility(d, "p.uff", Convert::default()).unwrap();
                let skip = usize::from(kind != "mobility");
                assert_eq!(m.dropped_zero_hz, kind == "accelerance", "{what}");
                // pyuff writes E13.5 abscissas in ASCII uneven data, %20.11e
                // ordinates (12 digits) in ASCII.
                let tol_x = if !binary && !even { 5e-6 } else { 1e-12 };
                let tol_y = if binary { 1e-14 } else { 5e-11 };
                assert_eq!(m.freqs_hz.len(), f.len() - skip, "{what}");
                for (a, b) in m.freqs_hz.iter().zip(&f[skip..]) {
                    assert!(rel(*a, *b) <= tol_x, "{what}: {a} vs {b}");
                }
                assert_close(&m.y, &y[skip..], tol_y, &what);
            }
        }
    }
}

#[test]
fn mangled_files_give_errors_not_panics() {
    use rand::Rng;
    let f = log(10.0, 100.0, 9);
    let y = ring_mobility(&f);
    let t: Vec<f64> = (0..9).map(|k| k as f64 * 0.5).collect();
    let seeds: Vec<Vec<u8>> = [Encoding::Ascii, Encoding::Binary]
        .into_iter()
        .flat_map(|enc| {
            [
                uff::write(&Dataset58::mobility(&header(), &f, &y), enc).unwrap(),
                uff::write(&Dataset58::time_response(&header(), &t, &[1.0; 9]), enc).unwrap(),
            ]
        })
        .collect();
    let mut rng = crate::common::rng(58);
    let alphabet = b" -0123456789.Eb\n\r\xff";
    for _ in 0..20_000 {
        let mut b = seeds[rng.gen_range(0..seeds.len())].clone();
        for _ in 0..rng.gen_range(1..4) {
            let i = rng.gen_range(0..b.len());
            match rng.gen_range(0..4) {
                0 => b[i] = alphabet[rng.gen_range(0..alphabet.len())],
                1 => b.truncate(i),
                2 => b.insert(i, alphabet[rng.gen_range(0..alphabet.len())]),
                _ => {
                    b.remove(i);
                }
            }
            if b.is_empty() {
                break;
            }
        }
        if let Ok(sets) = uff::read(&b, "m.uff") {
            for d in &sets {
                let _ = uff::to_mobility(
                    d,
                    "m.uff",
                    Convert {
                        conjugate: true,
                        ..Convert::default()
                    },
                );
                let _ = uff::time_response(d, "m.uff");
            }
            let _ = uff::select(&sets, Selection::Only, "m.uff");
        }
    }
}
