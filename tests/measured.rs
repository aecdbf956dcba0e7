//! Measured data: frequency responses from CSV and UFF (with coherence),
//! modal tables, band comparisons against hand-computed cases, and the
//! band comparison of the model against a pyuff-written measurement 3 dB
//! above it with 0.1 dB of noise.

use crate::common::python;
use num_complex::Complex64;
use std::f64::consts::PI;
use tiresweep::grid::{FreqGrid, Spacing};
use tiresweep::io::measured::{self, BandKind, Doublet, Format, MeasuredFrf};
use tiresweep::io::uff::{
    self, function_type, Convert, Dataset58, Dof, Encoding, Header, Selection,
};
use tiresweep::model::ring::{self, PressureForm, RingParams, RingPoints};

type C = Complex64;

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

fn log(fmin: f64, fmax: f64, bins: usize) -> Vec<f64> {
    FreqGrid::new(fmin, fmax, bins, Spacing::Log)
        .unwrap()
        .freqs_hz()
}

fn csv(text: &str) -> MeasuredFrf {
    measured::read_frf(
        text.as_bytes(),
        "m.csv",
        Selection::Only,
        Convert::default(),
    )
    .unwrap()
}

fn csv_err(text: &str) -> String {
    measured::read_frf(
        text.as_bytes(),
        "m.csv",
        Selection::Only,
        Convert::default(),
    )
    .unwrap_err()
    .to_string()
}

#[test]
fn csv_with_re_im_or_mag_db_and_phase() {
    let m = csv("# measured at the belt centre\n# re, im in m/(N s)\nfreq_hz,re,im\n0,0,0\n10,1e-3,-2e-3\n\n20,2.5e-3,1e-3\n");
    assert_eq!(m.freqs_hz, [0.0, 10.0, 20.0]);
    assert_eq!(
        m.mobility,
        [C::new(0.0, 0.0), C::new(1e-3, -2e-3), C::new(2.5e-3, 1e-3)]
    );
    assert_eq!((m.coherence, m.dropped_zero_hz), (None, false));
    assert_eq!(m.source, "csv columns freq_hz, re, im");

    let m = csv("freq_hz , mag_db , phase_deg\n10,-40,90\n20,-20,-180\n");
    assert!((m.mobility[0] - C::new(0.0, 0.01)).norm() < 1e-16);
    assert!((m.mobility[1] - C::new(-0.1, 0.0)).norm() < 1e-16);
    let m = csv("freq_hz,mag_db\n10,-6.020599913279624\n");
    assert!((m.mobility[0] - C::new(0.5, 0.0)).norm() < 1e-15);
    assert_eq!(m.source, "csv columns freq_hz, mag_db");

    // tiresweep's own sweep CSV reads by re, im (its mag_db and phase here
    // are deliberately stale).
    let m = csv("# model: ring\nfreq_hz,re,im,mag_db,phase_deg\n5,1e-4,2e-4,0,0\n");
    assert_eq!(m.mobility, [C::new(1e-4, 2e-4)]);

    // Coherence column; the e^{-iωt} convention conjugated.
    let m = measured::read_frf(
        b"freq_hz,re,im,coherence\n1,1,2,0.25\n2,3,-4,1\n",
        "m.csv",
        Selection::Only,
        Convert {
            conjugate: true,
            ..Convert::default()
        },
    )
    .unwrap();
    assert_eq!(m.mobility, [C::new(1.0, -2.0), C::new(3.0, 4.0)]);
    assert_eq!(m.coherence, Some(vec![0.25, 1.0]));
    assert_eq!(
        m.source,
        "csv columns freq_hz, re, im, coherence, conjugated"
    );
}

#[test]
fn bad_csv_files_get_one_message_with_the_line() {
    let cases = [
        (
            "freq_hz,re,im,foo\n1,1,1,1\n",
            "m.csv, line 1: unknown column `foo` (known: freq_hz, re, im, mag_db, phase_deg, coherence)",
        ),
        ("freq_hz,re,re\n1,1,1\n", "m.csv, line 1: column `re` appears twice"),
        ("freq_hz,re\n1,2\n", "m.csv: `re` and `im` come together"),
        ("freq_hz,coherence\n1,0.5\n", "m.csv: needs columns `re, im` or `mag_db`"),
        ("re,im\n1,2\n", "m.csv: no `freq_hz` column"),
        (
            "freq_hz,re,im\n10,1,2\n10,1,2\n",
            "m.csv, line 3: freq_hz 10 is not above the row before (10)",
        ),
        ("freq_hz,re,im\n-1,1,2\n", "m.csv, line 2: freq_hz -1 is negative"),
        ("freq_hz,re,im\n# c\n10,1,abc\n", "m.csv, line 3: im `abc` is not a number"),
        ("freq_hz,re,im\n10,NaN,1\n", "m.csv, line 2: re `NaN` is not finite"),
        ("freq_hz,mag_db\n10,inf\n", "m.csv, line 2: mag_db `inf` is not finite"),
        (
            "freq_hz,re,im\n10,1\n",
            "m.csv, line 2: row holds 2 fields, the header names 3: wrong field count",
        ),
        ("freq_hz,re,im\n", "m.csv, line 1: no data rows after the header"),
        ("# nothing\n\n", "m.csv: holds no header row"),
        (
            "freq_hz,re,im,coherence\n10,1,1,1.5\n",
            "m.csv, line 2: coherence 1.5 is not from 0 to 1",
        ),
    ];
    for (text, want) in cases {
        let e = csv_err(text);
        assert!(e.starts_with(want), "\n got: {e}\nwant: {want}");
    }
    let e = measured::read_frf(
        b"freq_hz,re,im\n1,1,1\n",
        "m.csv",
        Selection::Index(2),
        Convert::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("a csv file holds one curve"), "{e}");
    let e = measured::read_frf(
        b"freq_hz,re,im\n1,1,\xff\n",
        "m.csv",
        Selection::Only,
        Convert::default(),
    )
    .unwrap_err()
    .to_string();
    assert_eq!(e, "m.csv, line 2: not utf-8 text");
}

#[test]
fn format_by_extension_then_content() {
    assert_eq!(measured::detect_format("a.CSV", b"    -1\n"), Format::Csv);
    assert_eq!(measured::detect_format("a.unv", b"freq_hz"), Format::Uff);
    assert_eq!(measured::detect_format("a.uff", b""), Format::Uff);
    assert_eq!(
        measured::detect_format("a.dat", b"\n\n    -1\n    58\n"),
        Format::Uff
    );
    assert_eq!(
        measured::detect_format("data", b"freq_hz,re,im\n"),
        Format::Csv
    );
}

fn header(node: i64) -> Header {
    Header {
        id_lines: Default::default(),
        response: Dof { node, direction: 3 },
        reference: Dof {
            node: 1,
            direction: 3,
        },
    }
}

fn coherence_set(node: i64, f: &[f64], c: &[f64]) -> Dataset58 {
    let mut d = Dataset58::mobility(
        &header(node),
        f,
        &c.iter().map(|&g| C::new(g, 0.0)).collect::<Vec<_>>(),
    );
    d.function_type = function_type::COHERENCE;
    d.complex = false;
    d
}

fn file(sets: &[Dataset58]) -> Vec<u8> {
    sets.iter()
        .flat_map(|d| uff::write(d, Encoding::Binary).unwrap())
        .collect()
}

#[test]
fn uff_frf_with_its_coherence() {
    let f: Vec<f64> = (0..50).map(|k| 2.0 * k as f64).collect();
    let y = ring_mobility(&f);
    let accel: Vec<C> = f
        .iter()
        .zip(&y)
        .map(|(&f, &y)| C::new(0.0, 2.0 * PI * f) * y)
        .collect();
    let mut frf = Dataset58::mobility(&header(101), &f, &accel);
    frf.numerator = uff::Axis::new(uff::data_type::ACCELERATION, "Acceleration", "m/s^2");
    let c: Vec<f64> = (0..50).map(|k| k as f64 / 49.0).collect();
    let other = Dataset58::mobility(&header(102), &f, &y);
    let bytes = file(&[
        other.clone(),
        coherence_set(101, &f, &c),
        frf.clone(),
        coherence_set(102, &f, &c),
    ]);
    let (path, sel) = uff::parse_source("m.uff@101:+Z,1:+Z").unwrap();
    let m = measured::read_frf(&bytes, &path, sel, Convert::default()).unwrap();
    assert!(m.dropped_zero_hz);
    assert_eq!(m.freqs_hz, f[1..]);
    for (a, b) in m.mobility.iter().zip(&y[1..]) {
        assert!((a - b).norm() <= 1e-14 * b.norm());
    }
    assert_eq!(m.coherence.as_deref(), Some(&c[1..]));
    assert_eq!(
        m.source,
        "uff dataset 3: response 101:+3, reference 1:+3, accelerance"
    );

    // Files on disk, by path; a file that is not there.
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("meas.dat");
    std::fs::write(&p, &bytes).unwrap();
    let m = measured::load_frf(&p, uff::Selection::Index(1), Convert::default()).unwrap();
    assert_eq!(
        (m.mobility.len(), m.coherence.map(|c| c.len())),
        (50, Some(50))
    );
    let e = measured::load_frf(
        &dir.path().join("none.uff"),
        Selection::Only,
        Convert::default(),
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("none.uff: cannot read measured file: "), "{e}");

    // A coherence on other frequencies, out of range, or twice; record r
    // of the dataset opened on line L is on line L + 1 + r, lines counted
    // through the binary data.
    let shifted: Vec<f64> = f.iter().map(|x| x + 1.0).collect();
    let lines = |sets: &[Dataset58]| file(sets).iter().filter(|&&b| b == b'\n').count();
    let open2 = lines(&[frf.clone()]) + 1;
    let open3 = lines(&[frf.clone(), coherence_set(101, &f, &c)]) + 1;
    let cases = [
        (
            file(&[frf.clone(), coherence_set(101, &shifted, &c)]),
            format!(
                "m.uff, line {}: dataset 2: the coherence's abscissa is not the frf's",
                open2 + 8
            ),
        ),
        (
            file(&[frf.clone(), coherence_set(101, &f, &[1.2; 50])]),
            format!(
                "m.uff, line {}: dataset 2: coherence of point 1 is 1.2+0i, not a real number from 0 to 1",
                open2 + 13
            ),
        ),
        (
            file(&[frf.clone(), coherence_set(101, &f, &c), coherence_set(101, &f, &c)]),
            format!(
                "m.uff, line {}: dataset 3: a second coherence dataset for response 101:+3, reference 1:+3",
                open3 + 7
            ),
        ),
    ];
    for (bytes, want) in &cases {
        let e = measured::read_frf(bytes, "m.uff", Selection::Only, Convert::default())
            .unwrap_err()
            .to_string();
        assert!(e.starts_with(want), "\n got: {e}\nwant: {want}");
    }
}

fn table(text: &str) -> Vec<measured::MeasuredMode> {
    measured::read_modal_table(text, "modes.csv").unwrap()
}

#[test]
fn modal_tables_with_every_damping_column_and_a_doublet() {
    let t = table("# circ_order n, trans_order 1\ncirc_order,trans_order,freq_hz,loss_factor_pct\n1,1,140,8\n2,1,172.5,9.5\n2,1,170,9\n3,2,410,12\n");
    let got: Vec<_> = t
        .iter()
        .map(|m| {
            (
                m.circ_order,
                m.trans_order,
                m.freq_hz,
                m.loss_factor,
                m.doublet,
                m.line,
            )
        })
        .collect();
    assert_eq!(
        got,
        [
            (1, 1, 140.0, 0.08, None, 3),
            (2, 1, 172.5, 0.095, Some(Doublet::Upper), 4),
            (2, 1, 170.0, 0.09, Some(Doublet::Lower), 5),
            (3, 2, 410.0, 0.12, None, 6),
        ]
    );
    for (column, value, eta) in [
        ("loss_factor", "0.1", 0.1),
        ("damping_ratio", "0.05", 0.1),
        ("damping_ratio_pct", "4", 0.08),
    ] {
        let t = table(&format!("circ_order,freq_hz,{column}\n5,250,{value}\n"));
        assert_eq!(t[0].trans_order, 1, "default transverse order");
        assert!((t[0].loss_factor - eta).abs() < 1e-15, "{column}");
    }
    let cases = [
        (
            "circ_order,freq_hz,loss_factor,damping_ratio\n1,100,0.1,0.05\n",
            "modes.csv: needs exactly one damping column of loss_factor, loss_factor_pct, damping_ratio, damping_ratio_pct; found 2",
        ),
        ("circ_order,freq_hz\n1,100\n", "modes.csv: needs exactly one damping column"),
        (
            "circ_order,freq_hz,loss_factor\n2,100,0.1\n2,101,0.1\n2,102,0.1\n",
            "modes.csv, line 4: order (2, 1) appears 3 times (lines 2, 3, 4); at most twice, a split doublet",
        ),
        (
            "circ_order,freq_hz,loss_factor\n1.5,100,0.1\n",
            "modes.csv, line 2: circ_order `1.5` is not an order",
        ),
        (
            "circ_order,trans_order,freq_hz,loss_factor\n1,-1,100,0.1\n",
            "modes.csv, line 2: trans_order `-1` is not an order",
        ),
        ("circ_order,freq_hz,loss_factor\n1,0,0.1\n", "modes.csv, line 2: freq_hz 0 is not above 0"),
        ("circ_order,freq_hz,loss_factor\n1,100,-0.1\n", "modes.csv, line 2: loss_factor -0.1 is negative"),
        ("circ_order,freq_hz,eta\n1,100,0.1\n", "modes.csv, line 1: unknown column `eta`"),
        ("circ_order,loss_factor\n1,0.1\n", "modes.csv: no `freq_hz` column"),
        ("circ_order,freq_hz,loss_factor\n1,abc,0.1\n", "modes.csv, line 2: freq_hz `abc` is not a number"),
    ];
    for (text, want) in cases {
        let e = measured::read_modal_table(text, "modes.csv")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with(want), "\n got: {e}\nwant: {want}");
    }
}

#[test]
fn band_differences_of_a_hand_computed_case() {
    // Third-octave 1000 Hz (891–1122 Hz) holds 900, 1000 and 1100 Hz;
    // 1500 Hz lies in the 1600 Hz third and the 2000 Hz octave; 0 Hz in no
    // band.
    let f = [0.0, 900.0, 1000.0, 1100.0, 1500.0];
    let model: Vec<C> = [5.0, 1.0, 3.0, 1.0, 2.0]
        .iter()
        .map(|&a| C::new(0.0, a))
        .collect();
    let meas = vec![C::new(1.0, 0.0); 5];
    let b = measured::compare_bands(&f, &model, &meas, None).unwrap();
    let summary = |bands: &[measured::Band]| -> Vec<(f64, usize, f64)> {
        bands
            .iter()
            .map(|b| (b.nominal_hz, b.bins, b.diff_db))
            .collect()
    };
    let db = |x: f64| 10.0 * x.log10();
    let near = |got: Vec<(f64, usize, f64)>, want: Vec<(f64, usize, f64)>| {
        assert_eq!(got.len(), want.len(), "{got:?}");
        for (g, w) in got.iter().zip(&want) {
            assert!(
                g.0 == w.0 && g.1 == w.1 && (g.2 - w.2).abs() < 1e-12,
                "{got:?} vs {want:?}"
            );
        }
    };
    near(
        summary(&b.thirds),
        vec![(1000.0, 3, db(11.0 / 3.0)), (1600.0, 1, db(4.0))],
    );
    near(
        summary(&b.octaves),
        vec![(1000.0, 3, db(11.0 / 3.0)), (2000.0, 1, db(4.0))],
    );
    let t = &b.thirds[0];
    assert_eq!(t.kind, BandKind::Third);
    assert!((t.centre_hz / 1000.0 - 1.0).abs() < 1e-15);
    assert!((t.lower_hz - 1000.0 * 10f64.powf(-0.05)).abs() < 1e-9);
    assert!((t.upper_hz - 1000.0 * 10f64.powf(0.05)).abs() < 1e-9);
    let o = &b.octaves[0];
    assert_eq!(o.kind, BandKind::Octave);
    assert!((o.upper_hz / o.lower_hz - 10f64.powf(0.3)).abs() < 1e-12);
    // The 0 Hz bin has no level difference: counted, in no band.
    assert_eq!(b.not_compared, 1);
    // Nor has a bin of zero magnitude (an all-zero export): the 1500 Hz
    // bin's bands vanish instead of carrying -inf, and it is counted.
    let mut zero = meas.clone();
    zero[4] = C::new(0.0, 0.0);
    let z = measured::compare_bands(&f, &model, &zero, None).unwrap();
    assert_eq!(z.not_compared, 2);
    near(summary(&z.thirds), vec![(1000.0, 3, db(11.0 / 3.0))]);
    assert!(z
        .octaves
        .iter()
        .chain(&z.thirds)
        .all(|b| b.diff_db.is_finite()));
    let all_zero = vec![C::new(0.0, 0.0); 5];
    let z = measured::compare_bands(&f, &model, &all_zero, None).unwrap();
    assert!(z.octaves.is_empty() && z.thirds.is_empty() && z.not_compared == 5);
    // A mask (coherence below 0.9) drops the 1000 Hz bin.
    let keep = measured::coherence_mask(&[1.0, 1.0, 0.5, 0.95, 0.9], 0.9);
    assert_eq!(keep, [true, true, false, true, true]);
    let b = measured::compare_bands(&f, &model, &meas, Some(&keep)).unwrap();
    near(
        summary(&b.thirds),
        vec![(1000.0, 2, 0.0), (1600.0, 1, db(4.0))],
    );
    // Lengths must agree.
    let e = measured::compare_bands(&f, &model[..4], &meas, None)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("`model` = 4: must hold one value per frequency (5)"),
        "{e}"
    );
    let e = measured::compare_bands(&f, &model, &meas, Some(&keep[..2]))
        .unwrap_err()
        .to_string();
    assert!(e.contains("`mask` = 2"), "{e}");
}

#[test]
fn a_scaled_curve_differs_by_exactly_its_factor_in_every_band() {
    let f = log(10.0, 10000.0, 3000);
    let model = ring_mobility(&f);
    let meas: Vec<C> = model.iter().map(|y| y / 2.5).collect();
    let b = measured::compare_bands(&f, &model, &meas, None).unwrap();
    let want = 20.0 * 2.5f64.log10();
    for band in b.octaves.iter().chain(&b.thirds) {
        assert!((band.diff_db - want).abs() < 1e-12, "{band:?}");
        assert!(band.lower_hz <= band.centre_hz && band.centre_hz < band.upper_hz);
    }
    let nominal = |bands: &[measured::Band]| bands.iter().map(|b| b.nominal_hz).collect::<Vec<_>>();
    assert_eq!(
        nominal(&b.octaves),
        [8.0, 16.0, 31.5, 63.0, 125.0, 250.0, 500.0, 1000.0, 2000.0, 4000.0, 8000.0]
    );
    let thirds = nominal(&b.thirds);
    assert_eq!(thirds.len(), 31);
    assert_eq!(thirds[..6], [10.0, 12.5, 16.0, 20.0, 25.0, 31.5]);
    assert_eq!(thirds[30], 10000.0);
    assert!(thirds.contains(&315.0) && thirds.contains(&6300.0));
    let bins: usize = b.thirds.iter().map(|b| b.bins).sum();
    assert_eq!(bins, f.len());
    let bins: usize = b.octaves.iter().map(|b| b.bins).sum();
    assert_eq!(bins, f.len());
}

/// pyuff writes the ring's mobility 3 dB up with 0.1 dB rms of seeded
/// noise (and a coherence dataset that is low over 100–110 Hz); read back,
/// the model is 3 dB below in every octave band with enough bins.
#[test]
fn model_against_a_pyuff_measurement_3_db_up() {
    let Some(py) = python::python("model_against_a_pyuff_measurement_3_db_up") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let f = log(10.0, 2000.0, 2000);
    let y = ring_mobility(&f);
    let coh: Vec<f64> = f
        .iter()
        .map(|&f| {
            if (100.0..110.0).contains(&f) {
                0.3
            } else {
                0.99
            }
        })
        .collect();
    let low = coh.iter().filter(|&&c| c < 0.9).count();
    let (fp, yp, cp) = (
        dir.path().join("f.npy"),
        dir.path().join("y.npy"),
        dir.path().join("c.npy"),
    );
    npyz::to_file_1d(&fp, f.iter().copied()).unwrap();
    npyz::to_file_1d(&yp, y.iter().copied()).unwrap();
    npyz::to_file_1d(&cp, coh.iter().copied()).unwrap();
    for binary in [true, false] {
        let out = dir.path().join("meas.uff");
        let mut args = vec![
            out.display().to_string(),
            "--freq".into(),
            fp.display().to_string(),
            "--mobility".into(),
            yp.display().to_string(),
            "--coherence".into(),
            cp.display().to_string(),
            "--gain-db".into(),
            "3".into(),
            "--noise-db".into(),
            "0.1".into(),
            "--seed".into(),
            "20260101".into(),
        ];
        if binary {
            args.push("--binary".into());
        }
        python::run(&py, "uff_write.py", &args);
        let m = measured::load_frf(&out, Selection::Only, Convert::default()).unwrap();
        assert_eq!(m.freqs_hz.len(), f.len());
        let model = ring_mobility(&m.freqs_hz);
        let b = measured::compare_bands(&m.freqs_hz, &model, &m.mobility, None).unwrap();
        eprintln!(
            "pyuff measurement 3 dB up, {}:",
            if binary { "58b" } else { "ascii 58" }
        );
        let mut checked = 0;
        for band in &b.octaves {
            eprintln!(
                "  octave {:>6} Hz: {:>4} bins, model − measured {:+.4} dB",
                band.nominal_hz, band.bins, band.diff_db
            );
            if band.bins >= 10 {
                assert!((band.diff_db + 3.0).abs() <= 0.05, "{band:?}");
                checked += 1;
            }
        }
        assert_eq!(checked, b.octaves.len());
        assert!(checked >= 8);
        // The coherence came along; the mask drops its low bins.
        let c = m.coherence.as_deref().unwrap();
        let keep = measured::coherence_mask(c, 0.9);
        let masked =
            measured::compare_bands(&m.freqs_hz, &model, &m.mobility, Some(&keep)).unwrap();
        let count = |bands: &[measured::Band]| bands.iter().map(|b| b.bins).sum::<usize>();
        assert_eq!(count(&b.octaves) - count(&masked.octaves), low);
    }
}

#[test]
fn mangled_tables_give_errors_not_panics() {
    use rand::Rng;
    let seeds = [
        "# c\nfreq_hz,re,im,coherence\n0,0,0,1\n10,1e-3,-2e-3,0.5\n",
        "freq_hz,mag_db,phase_deg\n10,-40,90\n20,-20,-180\n",
        "circ_order,trans_order,freq_hz,loss_factor_pct\n1,1,140,8\n2,1,172.5,9.5\n2,1,170,9\n",
    ];
    let alphabet = b",#-019.e\n\xce\xb7";
    let mut rng = crate::common::rng(7);
    for _ in 0..20_000 {
        let mut b = seeds[rng.gen_range(0..seeds.len())].as_bytes().to_vec();
        for _ in 0..rng.gen_range(1..4) {
            let i = rng.gen_range(0..b.len());
            match rng.gen_range(0..3) {
                0 => b[i] = alphabet[rng.gen_range(0..alphabet.len())],
                1 => b.insert(i, alphabet[rng.gen_range(0..alphabet.len())]),
                _ => {
                    b.remove(i);
                }
            }
            if b.is_empty() {
                break;
            }
        }
        let _ = measured::read_frf(&b, "m.csv", Selection::Only, Convert::default());
        if let Ok(text) = std::str::from_utf8(&b) {
            let _ = measured::read_modal_table(text, "modes.csv");
        }
    }
}

/// A measured curve scaled by 1e-300, 1e-310 (subnormal) or 1e300 differs
/// from the model by exactly that factor in every band: the sums of squares
/// are formed on scaled data, so that no band's level difference comes out
/// infinite or zero where the ratio is finite.
#[test]
fn band_differences_hold_for_data_at_any_scale() {
    let f = log(10.0, 10000.0, 600);
    let model = ring_mobility(&f);
    for factor in [1e-300, 1e-310, 1e300] {
        let meas: Vec<C> = model.iter().map(|y| y * factor).collect();
        let b = measured::compare_bands(&f, &model, &meas, None).unwrap();
        let want = -20.0 * factor.log10();
        assert!(!b.octaves.is_empty());
        for band in b.octaves.iter().chain(&b.thirds) {
            // The subnormal data carry their own rounding (about 1e-6).
            let tol = if factor < 1e-307 { 1e-3 } else { 1e-9 };
            assert!(
                (band.diff_db - want).abs() < tol,
                "{factor:e}: {} dB against {want} dB",
                band.diff_db
            );
        }
    }
}

/// A byte-order mark before the first column name (as spreadsheet exports
/// write one) is read as the CSV it starts.
#[test]
fn a_byte_order_mark_starts_a_csv_as_any_other() {
    let plain = "freq_hz,re,im\n10,1e-3,2e-3\n20,3e-3,-1e-3\n";
    let with_bom = format!("\u{feff}{plain}");
    let a = csv(plain);
    let b = csv(&with_bom);
    assert_eq!(a.freqs_hz, b.freqs_hz);
    assert_eq!(a.mobility, b.mobility);
    let t = "circ_order,freq_hz,loss_factor\n2,120,0.05\n";
    assert_eq!(
        table(&format!("\u{feff}{t}")),
        table(t),
        "a modal table with a byte-order mark"
    );
}
