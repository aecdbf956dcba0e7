//! Measured data through the command line: `sweep --uff` read by pyuff,
//! `sweep --measured-frf` against a pyuff-written measurement 3 dB up, and
//! `modes --measured-modes` against a table of known offsets.

use crate::common::python;
use num_complex::Complex64;
use std::path::Path;
use std::process::{Command, Output};
use tiresweep::io::csv::parse_sweep;
use tiresweep::model::freq_and_loss;
use tiresweep::model::ring::{self, PressureForm, RingParams};

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tiresweep"))
        .args(args)
        .output()
        .expect("run tiresweep")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn read_npy<T: npyz::Deserialize>(path: &Path) -> Vec<T> {
    let bytes = std::fs::read(path).unwrap();
    npyz::NpyFile::new(&bytes[..])
        .unwrap()
        .into_vec::<T>()
        .unwrap()
}

#[test]
fn sweep_uff_output_opens_in_pyuff_with_the_csv_values() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    // pyuff reports `binary` as 0 or 1.
    for (flag, binary) in [("--uff", "0"), ("--uff-binary", "1")] {
        let o = run(&[
            "sweep",
            flag,
            "--bins",
            "41",
            "--fmin",
            "10",
            "--m-max",
            "60",
            "--n-max",
            "5",
            "--resp-x",
            "0.3",
            "--backend",
            "cpu",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        for model in ["ring", "plate"] {
            assert!(out.join(format!("{model}-uff.txt")).exists());
            let rows =
                parse_sweep(&std::fs::read_to_string(out.join(format!("{model}.csv"))).unwrap())
                    .unwrap();
            let Some(py) = python::python("sweep_uff_output_opens_in_pyuff_with_the_csv_values")
            else {
                return;
            };
            let view = tempfile::tempdir().unwrap();
            let text = python::run(
                &py,
                "uff_read.py",
                &[
                    out.join(format!("{model}.uff")).as_os_str(),
                    view.path().as_os_str(),
                ],
            );
            let field = |key: &str| {
                text.lines()
                    .find_map(|l| l.strip_prefix(&format!("1 {key} ")))
                    .unwrap_or_else(|| panic!("{key} missing in {text}"))
                    .to_string()
            };
            assert_eq!(field("binary"), binary);
            assert_eq!(field("func_type"), "4");
            assert_eq!(field("ref_node"), "1");
            assert_eq!(field("ref_dir"), "3");
            assert_eq!(field("rsp_dir"), "3");
            // The plate's response is off the drive (a transfer mobility,
            // node 2); the ring's is on it (node 1).
            assert_eq!(field("rsp_node"), if model == "plate" { "2" } else { "1" });
            assert_eq!(field("ordinate_spec_data_type"), "11");
            assert_eq!(field("orddenom_spec_data_type"), "13");
            assert_eq!(field("abscissa_spec_data_type"), "18");
            assert!(field("id5").contains(&format!("{model}-uff.txt")));
            let x: Vec<f64> = read_npy(&view.path().join("1_x.npy"));
            let y: Vec<Complex64> = read_npy(&view.path().join("1_data.npy"));
            assert_eq!(x.len(), rows.len());
            for ((f, want), (&xf, got)) in rows.iter().zip(x.iter().zip(&y)) {
                assert!((xf - f).abs() <= 1e-9 * f.max(1.0), "{xf} vs {f}");
                // ASCII holds 13 significant digits, 58b every bit.
                let tol = if binary == "1" { 0.0 } else { 1e-12 };
                assert!(
                    (got - want).norm() <= tol * want.norm(),
                    "{model} {f} Hz: {got} vs {want}"
                );
            }
        }
    }
}

#[test]
fn measured_frf_three_db_up_gives_band_differences_of_three_db() {
    let Some(py) = python::python("measured_frf_three_db_up_gives_band_differences_of_three_db")
    else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    // The known mobility: the model's own ring point mobility on a log grid,
    // as tiresweep writes it.
    let model_out = dir.path().join("model");
    let o = run(&[
        "sweep",
        "--model",
        "ring",
        "--log",
        "--fmin",
        "20",
        "--fmax",
        "2000",
        "--bins",
        "300",
        "--backend",
        "cpu",
        "--quiet",
        "--out",
        model_out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows = parse_sweep(&std::fs::read_to_string(model_out.join("ring.csv")).unwrap()).unwrap();
    let (fp, yp) = (dir.path().join("f.npy"), dir.path().join("y.npy"));
    npyz::to_file_1d(&fp, rows.iter().map(|r| r.0)).unwrap();
    npyz::to_file_1d(&yp, rows.iter().map(|r| r.1)).unwrap();
    let meas = dir.path().join("meas.uff");
    python::run(
        &py,
        "uff_write.py",
        &[
            meas.to_str().unwrap(),
            "--freq",
            fp.to_str().unwrap(),
            "--mobility",
            yp.to_str().unwrap(),
            "--gain-db",
            "3",
            "--noise-db",
            "0.1",
            "--seed",
            "7",
            "--binary",
        ],
    );
    let out = dir.path().join("o");
    let o = run(&[
        "sweep",
        "--model",
        "ring",
        "--measured-frf",
        meas.to_str().unwrap(),
        "--backend",
        "cpu",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.join("mobility.png").exists());
    let text = std::fs::read_to_string(out.join("compare.csv")).unwrap();
    let mut octaves = 0;
    for line in text.lines().filter(|l| l.starts_with("ring,octave,")) {
        let v: Vec<&str> = line.split(',').collect();
        let (bins, diff): (usize, f64) = (v[5].parse().unwrap(), v[6].parse().unwrap());
        if bins >= 10 {
            assert!((diff + 3.0).abs() <= 0.05, "{line}");
            octaves += 1;
        }
    }
    assert!(octaves >= 6, "{text:.800}");
    // The models ran on the measurement's own frequencies.
    let bins = text.lines().filter(|l| l.starts_with("ring,bin,")).count();
    assert_eq!(bins, rows.len());
    // Grid options are refused with a measurement: never accepted and ignored.
    let o = run(&[
        "sweep",
        "--measured-frf",
        meas.to_str().unwrap(),
        "--bins",
        "10",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("measurement's own frequencies"));
    let o = run(&[
        "sweep",
        "--conjugate",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
}

#[test]
fn measured_modes_are_compared_in_hz_percent_and_points() {
    let dir = tempfile::tempdir().unwrap();
    let r = RingParams::reference();
    // A table 2 % above the ring's flexural modes n = 1..7 with loss factors
    // 1 point above, damping given as ζ in percent (η = 2ζ); order 3 as a
    // split doublet.
    let mut table = String::from("circ_order,freq_hz,damping_ratio_pct\n");
    let mut want = Vec::new();
    for n in 1..=7 {
        let (f, eta) =
            freq_and_loss(ring::eigenpairs(&r, PressureForm::Prestress, n)[0].eigenvalue);
        let (fm, em) = (f * 1.02, eta + 0.01);
        table.push_str(&format!("{n},{fm},{}\n", 100.0 * em / 2.0));
        want.push((n, f, fm, eta, em));
        if n == 3 {
            table.push_str(&format!("{n},{},{}\n", fm * 1.001, 100.0 * em / 2.0));
        }
    }
    let path = dir.path().join("table.csv");
    std::fs::write(&path, table).unwrap();
    let out = dir.path().join("o");
    let o = run(&[
        "modes",
        "--measured-modes",
        path.to_str().unwrap(),
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("ring: rms frequency error"), "{stdout}");
    assert!(out.join("modes-compare.png").exists());
    let text = std::fs::read_to_string(out.join("modes-compare.csv")).unwrap();
    let header: Vec<&str> = text
        .lines()
        .find(|l| l.starts_with("circ_order"))
        .unwrap()
        .split(',')
        .collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let rows: Vec<Vec<String>> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("circ_order"))
        .map(|l| l.split(',').map(String::from).collect())
        .collect();
    assert_eq!(rows.len(), 8);
    for row in &rows {
        let n: usize = row[col("circ_order")].parse().unwrap();
        let (_, f, _, eta, _) = want[n - 1];
        let got_f: f64 = row[col("ring_freq_hz")].parse().unwrap();
        let got_eta: f64 = row[col("ring_loss")].parse().unwrap();
        assert!((got_f - f).abs() < 1e-9 * f && (got_eta - eta).abs() < 1e-12);
        let df: f64 = row[col("ring_freq_err_pct")].parse().unwrap();
        let de: f64 = row[col("ring_loss_err_pts")].parse().unwrap();
        let doublet = &row[col("doublet")];
        if doublet == "upper" {
            assert!(
                (df - 100.0 * (1.0 / (1.02 * 1.001) - 1.0)).abs() < 1e-9,
                "{df}"
            );
        } else {
            assert!((df - 100.0 * (1.0 / 1.02 - 1.0)).abs() < 1e-9, "{df}");
        }
        assert!((de + 1.0).abs() < 1e-9, "{de}");
    }
    // An order the model lacks is refused, naming the file and line.
    std::fs::write(
        &path,
        "circ_order,trans_order,freq_hz,loss_factor\n150,1,300,0.1\n",
    )
    .unwrap();
    let o = run(&[
        "modes",
        "--measured-modes",
        path.to_str().unwrap(),
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(
        e.contains("table.csv")
            && e.contains("line 2")
            && e.contains("circumferential order 150 lies beyond"),
        "{e}"
    );
}

#[test]
fn map_line_uff_holds_one_dataset_per_grid_point() {
    use tiresweep::io::uff;
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let o = run(&[
        "map",
        "line",
        "--uff-binary",
        "--nx",
        "8",
        "--bins",
        "6",
        "--backend",
        "cpu",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let sets = uff::read(
        &std::fs::read(out.join("map-line-plate.uff")).unwrap(),
        "map-line-plate.uff",
    )
    .unwrap();
    assert_eq!(sets.len(), 8);
    let bytes = std::fs::read(out.join("map-line-plate.npy")).unwrap();
    let y: Vec<Complex64> = npyz::NpyFile::new(&bytes[..]).unwrap().into_vec().unwrap();
    let f: Vec<f64> = read_npy(&out.join("map-line-plate-freq_hz.npy"));
    for (j, ds) in sets.iter().enumerate() {
        assert_eq!(ds.function_type, uff::function_type::FRF);
        assert_eq!(
            (ds.response.node, ds.response.direction),
            (j as i64 + 1, uff::PLUS_Z)
        );
        assert_eq!(
            (ds.reference.node, ds.reference.direction),
            (1, uff::PLUS_Z)
        );
        assert!(ds.id_lines[4].contains("map-line-plate.txt"));
        let m = uff::to_mobility(ds, "map-line-plate.uff", uff::Convert::default()).unwrap();
        for b in 0..6 {
            assert!((m.freqs_hz[b] - f[b]).abs() <= 1e-9 * f[b].max(1.0));
            assert_eq!(m.y[b], y[b * 8 + j], "point {j}, bin {b}");
        }
    }
}
