//! The command line, run as a user runs it.

use std::path::Path;
use std::process::{Command, Output};
use tiresweep::io::csv::parse_sweep;
use tiresweep::model::plate::PlatePoint;
use tiresweep::model::plate::{self, Basis, PlateParams, Truncation};
use tiresweep::model::ring::{self, PressureForm, RingParams, RingPoints};

fn tiresweep(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_tiresweep"))
        .args(args)
        .output()
        .expect("run tiresweep")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn sweep_writes_csvs_and_plot_that_match_the_formulas() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = tiresweep(&[
        "sweep",
        "--out",
        out.to_str().unwrap(),
        "--bins",
        "401",
        "--m-max",
        "150",
        "--n-max",
        "9",
        "--ring-n-max",
        "60",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in ["ring.csv", "plate.csv", "mobility.png"] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let png = std::fs::read(out.join("mobility.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");

    let p = PlateParams::reference();
    let c = PlatePoint {
        x_m: 0.0,
        y_m: p.ly_m / 2.0,
    };
    let t = Truncation {
        m_max: 150,
        n_max: 9,
    };
    let text = std::fs::read_to_string(out.join("plate.csv")).unwrap();
    assert!(
        text.contains("# units:") && text.contains("m/(N s)") && text.contains("dB re 1 m/(N s)")
    );
    assert!(text.lines().any(|l| l == "freq_hz,re,im,mag_db,phase_deg"));
    let rows = parse_sweep(&text).unwrap();
    assert_eq!(rows.len(), 401);
    let mut worst: f64 = 0.0;
    for (f, y) in &rows[1..] {
        let expect =
            plate::mobility_direct(&p, t, Basis::Full, c, c, 2.0 * std::f64::consts::PI * f);
        worst = worst.max((y - expect).norm() / expect.norm());
    }
    assert!(worst < 1e-9, "plate CSV vs docs/model.md formula: {worst}");

    let r = RingParams::reference();
    let pts = RingPoints {
        drive_rad: 1.5 * std::f64::consts::PI,
        resp_rad: 1.5 * std::f64::consts::PI,
    };
    let rows = parse_sweep(&std::fs::read_to_string(out.join("ring.csv")).unwrap()).unwrap();
    let mut worst: f64 = 0.0;
    for (f, y) in &rows[1..] {
        let expect = ring::mobility_direct(
            &r,
            PressureForm::Prestress,
            60,
            pts,
            2.0 * std::f64::consts::PI * f,
        );
        worst = worst.max((y - expect).norm() / expect.norm());
    }
    assert!(worst < 1e-9, "ring CSV vs direct 2x2 inverse: {worst}");
}

#[test]
fn modes_lists_the_seven_flexural_ring_modes() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("m");
    let o = tiresweep(&["modes", "--out", out.to_str().unwrap(), "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.join("modes.png").is_file());
    let text = std::fs::read_to_string(out.join("modes.csv")).unwrap();
    assert!(text
        .lines()
        .any(|l| l == "model,circ_order,trans_order,branch,freq_hz,loss_factor"));
    let flex: Vec<(usize, f64)> = text
        .lines()
        .filter(|l| l.starts_with("ring,") && l.contains(",flexural,"))
        .map(|l| {
            let v: Vec<&str> = l.split(',').collect();
            (v[1].parse().unwrap(), v[4].parse().unwrap())
        })
        .collect();
    for n in 1..=7 {
        let f = flex
            .iter()
            .find(|(k, _)| *k == n)
            .map(|x| x.1)
            .expect("mode listed");
        assert!((140.0..=355.0).contains(&f), "n = {n}: {f} Hz");
    }
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("flexural") && stdout.contains("breathing") && stdout.contains("plate")
    );
}

#[test]
fn modes_fmax_bounds_the_list_and_unused_options_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let rows = |fmax: Option<&str>, name: &str| -> Vec<String> {
        let out = dir.path().join(name);
        let mut args = vec!["modes", "--out", out.to_str().unwrap(), "--quiet"];
        if let Some(f) = fmax {
            args.extend(["--fmax", f]);
        }
        let o = tiresweep(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        std::fs::read_to_string(out.join("modes.csv"))
            .unwrap()
            .lines()
            .filter(|l| l.starts_with("ring,") || l.starts_with("plate,"))
            .map(str::to_string)
            .collect()
    };
    let freq = |l: &String| l.split(',').nth(4).unwrap().parse::<f64>().unwrap();
    let all = rows(None, "all");
    let low = rows(Some("300"), "low");
    // The bounded list is exactly the full list's rows at or below 300 Hz.
    let expect: Vec<String> = all.iter().filter(|l| freq(l) <= 300.0).cloned().collect();
    assert!(!low.is_empty() && low.len() < all.len());
    assert_eq!(low, expect);
    // Natural frequencies are CPU eigenvalues: `modes` takes no backend,
    // grid or point options rather than ignoring them.
    for bad in [["--backend", "gpu"], ["--bins", "10"], ["--drive-x", "0.1"]] {
        let out = dir.path().join("bad");
        let mut args = vec!["modes", "--out", out.to_str().unwrap(), "--quiet"];
        args.extend(bad);
        let o = tiresweep(&args);
        assert!(!o.status.success(), "modes accepted {bad:?}");
        assert!(stderr(&o).contains(bad[0]), "{}", stderr(&o));
        assert!(!out.exists());
    }
    // `verify` always compares the GPU with the f64 CPU reference, and a
    // surface map takes a grid of responses, not a frequency grid.
    for args in [
        &["verify", "--backend", "cpu"][..],
        &["map", "surface", "--bins", "10"][..],
        &["map", "line", "--resp-x", "0.1"][..],
    ] {
        let out = dir.path().join("bad");
        let mut all = args.to_vec();
        all.extend(["--out", out.to_str().unwrap(), "--quiet"]);
        let o = tiresweep(&all);
        assert!(!o.status.success(), "accepted {args:?}");
        assert!(stderr(&o).contains(args[args.len() - 2]), "{}", stderr(&o));
        assert!(!out.exists());
    }
}

#[test]
fn params_prints_a_file_that_sweep_accepts() {
    let o = tiresweep(&["params"]);
    assert!(o.status.success());
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("tire.toml");
    std::fs::write(&file, &o.stdout).unwrap();
    let out = dir.path().join("o");
    let o = tiresweep(&[
        "sweep",
        "--params",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--bins",
        "11",
        "--model",
        "ring",
        "-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.join("ring.csv").is_file() && !out.join("plate.csv").exists());
}

fn assert_refused(args: &[&str], needle: &str, out: &Path) {
    let o = tiresweep(args);
    let e = stderr(&o);
    assert!(!o.status.success(), "{args:?} should fail");
    assert!(
        e.contains(needle),
        "{args:?}: stderr {e:?} should name {needle:?}"
    );
    assert_eq!(e.trim().lines().count(), 1, "one clear message: {e:?}");
    if out.exists() {
        assert_eq!(
            std::fs::read_dir(out).unwrap().count(),
            0,
            "{args:?} left files in {}",
            out.display()
        );
    }
}

#[test]
fn bad_input_is_refused_cleanly_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("never");
    let o = out.to_str().unwrap();
    let file = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let unknown = file("unknown.toml", "[plate]\nbx_nm = 10.0\nfoo = 1\n");
    assert_refused(&["sweep", "--params", &unknown, "--out", o], "foo", &out);
    assert_refused(&["sweep", "--params", &unknown, "--out", o], "line 3", &out);
    let malformed = file("malformed.toml", "[plate\nbx_nm = \n");
    assert_refused(
        &["sweep", "--params", &malformed, "--out", o],
        "malformed.toml",
        &out,
    );
    let negative = file("negative.toml", "[ring]\nd_nm = -27.6\n");
    assert_refused(
        &["sweep", "--params", &negative, "--out", o],
        "ring.d_nm",
        &out,
    );
    assert_refused(
        &["sweep", "--params", "/nonexistent/tire.toml", "--out", o],
        "/nonexistent/tire.toml",
        &out,
    );
    assert_refused(&["sweep", "--fmax", "NaN", "--out", o], "fmax", &out);
    assert_refused(&["sweep", "--fmin", "-5", "--out", o], "fmin", &out);
    assert_refused(
        &["sweep", "--fmin", "500", "--fmax", "100", "--out", o],
        "fmax",
        &out,
    );
    assert_refused(
        &["sweep", "--fmin", "100", "--fmax", "100", "--out", o],
        "fmax",
        &out,
    );
    assert_refused(&["sweep", "--bins", "0", "--out", o], "bins", &out);
    assert_refused(&["sweep", "--log", "--out", o], "fmin", &out);
    assert_refused(
        &["sweep", "--drive-y", "0.5", "--out", o],
        "plate_drive.y_m",
        &out,
    );
    assert_refused(
        &[
            "sweep",
            "--m-max",
            "100000000000",
            "--n-max",
            "100000",
            "--out",
            o,
        ],
        "--m-max",
        &out,
    );
    assert_refused(
        &[
            "sweep",
            "--ring-n-max",
            "18446744073709551615",
            "--model",
            "ring",
            "--out",
            o,
        ],
        "--ring-n-max",
        &out,
    );
    assert!(!out.exists(), "nothing may be created on bad input");
    // Unwritable output: a path below a regular file.
    let blocker = file("blocker", "x");
    let below = format!("{blocker}/out");
    assert_refused(
        &["sweep", "--bins", "5", "--out", &below],
        "blocker",
        Path::new(&below),
    );
}

fn gpu_available() -> bool {
    let ok = tiresweep::sweep::gpu::GpuContext::new().is_ok();
    if !ok {
        assert!(
            !tiresweep::sweep::gpu::gpu_required(),
            "TIRESWEEP_REQUIRE_GPU=1 but no adapter"
        );
        crate::gpu::skipped("cli GPU test", "no GPU adapter");
    }
    ok
}

#[test]
fn verify_reports_errors_within_tolerance_and_writes_its_files() {
    if !gpu_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("v");
    let o = tiresweep(&[
        "verify",
        "--out",
        out.to_str().unwrap(),
        "--bins",
        "512",
        "--m-max",
        "999",
        "--n-max",
        "20",
        "--quiet",
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}\n{stdout}", stderr(&o));
    assert!(
        stdout.contains("condition-normalised error") && stdout.contains("pairs/s"),
        "{stdout}"
    );
    for f in ["verify.csv", "verify.png", "verify.txt"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    // The truncation error is reported apart from the arithmetic error: the
    // f64 sum of (999, 20) against the exact sum in m, recomputed here.
    assert!(stdout.contains("truncation error"), "{stdout}");
    let csv_text = std::fs::read_to_string(out.join("verify.csv")).unwrap();
    let p = PlateParams::reference();
    let c = PlatePoint {
        x_m: 0.0,
        y_m: p.ly_m / 2.0,
    };
    let set = plate::modal_set(
        &p,
        Truncation {
            m_max: 999,
            n_max: 20,
        },
        Basis::Full,
        c,
        c,
    );
    let mut checked = 0;
    for line in csv_text
        .lines()
        .filter(|l| l.starts_with("plate,"))
        .step_by(37)
    {
        let v: Vec<f64> = line
            .split(',')
            .skip(1)
            .map(|x| x.parse().unwrap())
            .collect();
        let (f, trunc) = (v[0], v[3]);
        if f == 0.0 {
            continue;
        }
        let w = 2.0 * std::f64::consts::PI * f;
        let y = set.mobility(w);
        let e = tiresweep::model::exact::plate_mobility(&p, 20, Basis::Full, c, c, w).unwrap();
        let want = (y - e).norm() / e.norm();
        assert!(
            (trunc - want).abs() <= 1e-6 * want + 1e-15,
            "{f} Hz: {trunc} vs {want}"
        );
        checked += 1;
    }
    assert!(checked >= 10);
    // A tolerance nobody can meet fails, naming it.
    let o = tiresweep(&[
        "verify",
        "--out",
        out.to_str().unwrap(),
        "--bins",
        "64",
        "--m-max",
        "99",
        "--n-max",
        "5",
        "--tol-cond",
        "1e-30",
        "-q",
    ]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("condition-normalised error"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn sweep_on_the_gpu_matches_the_cpu_csv() {
    if !gpu_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let run = |backend: &str, precision: &str| {
        let out = dir.path().join(format!("{backend}-{precision}"));
        let o = tiresweep(&[
            "sweep",
            "--backend",
            backend,
            "--precision",
            precision,
            "--out",
            out.to_str().unwrap(),
            "--bins",
            "300",
            "--m-max",
            "300",
            "--n-max",
            "15",
            "-q",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let text = std::fs::read_to_string(out.join("plate.csv")).unwrap();
        let backend_line = text
            .lines()
            .find(|l| l.starts_with("# backend:"))
            .unwrap()
            .to_string();
        (parse_sweep(&text).unwrap(), backend_line)
    };
    let (cpu, cpu_line) = run("cpu", "f32");
    let (gpu, gpu_line) = run("gpu", "f32");
    let (gpu64, _) = run("gpu", "f64");
    assert!(cpu_line.contains("cpu-f64"), "{cpu_line}");
    assert!(gpu_line.contains("gpu-f32 on "), "{gpu_line}");
    for ((a, b), c) in cpu.iter().zip(&gpu).zip(&gpu64) {
        assert_eq!(a.0, b.0);
        if a.0 > 0.0 {
            assert!(
                (a.1 - b.1).norm() < 1e-5 * a.1.norm(),
                "{} Hz: {} vs {}",
                a.0,
                a.1,
                b.1
            );
            assert!(
                (a.1 - c.1).norm() < 1e-12 * a.1.norm(),
                "{} Hz: {} vs {}",
                a.0,
                a.1,
                c.1
            );
        }
    }
}

#[test]
fn gpu_backend_without_adapter_is_a_clear_error() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("none");
    let o = Command::new(env!("CARGO_BIN_EXE_tiresweep"))
        .args([
            "sweep",
            "--backend",
            "gpu",
            "--out",
            out.to_str().unwrap(),
            "--bins",
            "8",
        ])
        .env("WGPU_ADAPTER_NAME", "no-such-adapter-anywhere")
        .output()
        .unwrap();
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains("--backend gpu") && e.contains("no-such-adapter-anywhere"),
        "{e}"
    );
    assert!(!out.exists());
}

fn read_npy_c64(path: &Path) -> (Vec<u64>, Vec<num_complex::Complex64>) {
    let bytes = std::fs::read(path).unwrap();
    let npy = npyz::NpyFile::new(&bytes[..]).unwrap();
    let shape = npy.shape().to_vec();
    (shape, npy.into_vec::<num_complex::Complex64>().unwrap())
}

fn read_npy_f64(path: &Path) -> Vec<f64> {
    let bytes = std::fs::read(path).unwrap();
    npyz::NpyFile::new(&bytes[..])
        .unwrap()
        .into_vec::<f64>()
        .unwrap()
}

#[test]
fn map_line_writes_npy_that_matches_point_sums() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ml");
    let o = tiresweep(&[
        "map",
        "line",
        "--out",
        out.to_str().unwrap(),
        "--nx",
        "48",
        "--bins",
        "40",
        "--m-max",
        "60",
        "--n-max",
        "7",
        "--drive-y",
        "0.0475",
        "--y",
        "0.0475",
        "--backend",
        "cpu",
        "-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "map-line-plate.png",
        "map-line-plate-dispersion.png",
        "map-line-plate.txt",
        "map-line-plate-k.npy",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let (shape, y) = read_npy_c64(&out.join("map-line-plate.npy"));
    assert_eq!(shape, vec![40, 48]);
    let f = read_npy_f64(&out.join("map-line-plate-freq_hz.npy"));
    let x = read_npy_f64(&out.join("map-line-plate-x_m.npy"));
    assert_eq!((f.len(), x.len()), (40, 48));
    let p = PlateParams::reference();
    let t = Truncation {
        m_max: 60,
        n_max: 7,
    };
    let drive = PlatePoint {
        x_m: 0.0,
        y_m: 0.0475,
    };
    let scale = y.iter().map(|v| v.norm()).fold(0.0, f64::max);
    for b in [1, 17, 39] {
        for j in [0, 5, 30] {
            let naive = plate::modal_set(
                &p,
                t,
                Basis::Full,
                drive,
                PlatePoint {
                    x_m: x[j],
                    y_m: 0.0475,
                },
            )
            .mobility(2.0 * std::f64::consts::PI * f[b]);
            assert!(
                (y[b * 48 + j] - naive).norm() < 1e-10 * scale,
                "bin {b}, point {j}"
            );
        }
    }
}

#[test]
fn map_surface_and_truncation_write_their_files() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("ms");
    let o = tiresweep(&[
        "map",
        "surface",
        "--out",
        out.to_str().unwrap(),
        "--nx",
        "32",
        "--ny",
        "9",
        "--freqs",
        "150,400.5",
        "--m-max",
        "40",
        "--n-max",
        "9",
        "--backend",
        "cpu",
        "-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (shape, _) = read_npy_c64(&out.join("map-surface.npy"));
    assert_eq!(shape, vec![2, 9, 32]);
    assert!(
        out.join("map-surface-150hz.png").is_file()
            && out.join("map-surface-400p5hz.png").is_file()
    );
    let out = dir.path().join("tr");
    let o = tiresweep(&[
        "truncation",
        "--out",
        out.to_str().unwrap(),
        "--m",
        "10,50,200",
        "--n",
        "1:20:4",
        "--bins",
        "64",
        "-q",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(out.join("truncation.csv")).unwrap();
    let rows: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
    assert!(rows[0].starts_with("m_max,n_max,n_pairs,max_db_err,rms_db_err,octave_31.5hz_rms_db"));
    assert_eq!(rows.len(), 1 + 3 * 4);
    // Against the exact answer the largest truncation has an error of its
    // own, the smallest of the table.
    let rms: Vec<f64> = rows[1..]
        .iter()
        .map(|r| r.split(',').nth(4).unwrap().parse().unwrap())
        .collect();
    let last = *rms.last().unwrap();
    assert!(rows.last().unwrap().starts_with("200,20,4020,"));
    assert!(last > 0.0 && rms.iter().all(|&e| e >= last), "{rms:?}");
    assert!(
        out.join("truncation-convergence.png").is_file()
            && out.join("truncation-heatmap.png").is_file()
    );
}

#[test]
fn bad_grids_are_refused_cleanly() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("never");
    let o = out.to_str().unwrap();
    assert_refused(&["map", "line", "--nx", "0", "--out", o], "nx", &out);
    assert_refused(&["map", "line", "--y", "0.5", "--out", o], "y", &out);
    assert_refused(&["map", "line", "--y", "-0.01", "--out", o], "y", &out);
    assert_refused(
        &[
            "map",
            "line",
            "--m-max",
            "100000000000",
            "--n-max",
            "100000",
            "--out",
            o,
        ],
        "--m-max",
        &out,
    );
    assert_refused(&["map", "surface", "--ny", "1", "--out", o], "ny", &out);
    assert_refused(&["map", "surface", "--nx", "0", "--out", o], "nx", &out);
    assert_refused(
        &["map", "surface", "--freqs", "-5", "--out", o],
        "freqs",
        &out,
    );
    assert_refused(
        &[
            "map",
            "surface",
            "--nx",
            "4000000000",
            "--ny",
            "4000000000",
            "--out",
            o,
        ],
        "--nx",
        &out,
    );
    assert_refused(&["truncation", "--m", "10,x", "--out", o], "m", &out);
    assert_refused(&["truncation", "--n", "0,5", "--out", o], "n_list", &out);
    assert_refused(&["truncation", "--n", "5:1:3", "--out", o], "n", &out);
    assert_refused(
        &[
            "truncation",
            "--m",
            "1000000000000",
            "--n",
            "1000000",
            "--out",
            o,
        ],
        "--m",
        &out,
    );
    assert!(!out.exists());
}

#[test]
fn gpu_surface_and_line_maps_match_the_cpu_ones() {
    if !gpu_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    for (cmd, file, extra) in [
        (
            "surface",
            "map-surface.npy",
            vec!["--nx", "64", "--ny", "11", "--freqs", "120,410,1333"],
        ),
        (
            "line",
            "map-line-plate.npy",
            vec![
                "--nx",
                "96",
                "--bins",
                "50",
                "--drive-y",
                "0.0475",
                "--y",
                "0.07",
            ],
        ),
    ] {
        let mut maps = Vec::new();
        for backend in ["cpu", "gpu"] {
            let out = dir.path().join(format!("{cmd}-{backend}"));
            let mut args = vec![
                "map",
                cmd,
                "--backend",
                backend,
                "--out",
                out.to_str().unwrap(),
                "--m-max",
                "300",
                "--n-max",
                "20",
                "-q",
            ];
            args.extend(extra.iter().copied());
            let o = tiresweep(&args);
            assert!(o.status.success(), "{}", stderr(&o));
            maps.push(read_npy_c64(&out.join(file)));
        }
        assert_eq!(maps[0].0, maps[1].0);
        let scale = maps[0].1.iter().map(|v| v.norm()).fold(0.0, f64::max);
        let worst = maps[0]
            .1
            .iter()
            .zip(&maps[1].1)
            .map(|(a, b)| (a - b).norm())
            .fold(0.0, f64::max)
            / scale;
        assert!(
            worst < tiresweep::verify::F32_TOL_COND,
            "{cmd}: gpu vs cpu {worst}"
        );
    }
}

/// README's options table is the command line's own reference
/// (`tiresweep::cli::reference::options_table`, from the parser's
/// definitions), between its markers; `tools/readme-options.sh` rewrites it
/// (this test with `TIRESWEEP_BLESS=1`).
#[test]
fn readme_options_table_is_generated_and_current() {
    const BEGIN: &str = "<!-- options: generated by tools/readme-options.sh from the command line's definitions; do not edit -->\n";
    const END: &str = "<!-- options: end -->";
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md");
    let readme = std::fs::read_to_string(&path).expect("README.md");
    let a = readme
        .find(BEGIN)
        .expect("README has the options table's begin marker")
        + BEGIN.len();
    let b = a + readme[a..]
        .find(END)
        .expect("README has the options table's end marker");
    let table = tiresweep::cli::reference::options_table();
    if std::env::var_os("TIRESWEEP_BLESS").is_some() {
        let mut new = readme.clone();
        new.replace_range(a..b, &table);
        std::fs::write(&path, new).expect("README.md written");
        return;
    }
    assert!(
        readme[a..b] == table,
        "README's options table is stale: run tools/readme-options.sh"
    );
    // Every flag of every command is in it.
    for flag in [
        "--measured-frf",
        "--uff",
        "--force",
        "--free",
        "--identified-ratio",
        "--map-points",
        "--tol-cond",
    ] {
        assert!(table.contains(flag), "{flag} missing from the table");
    }
}

/// ARCHITECTURE.md's code map names every file and folder of `src/` and
/// every command (a new file or command without its line in the map fails).
#[test]
fn architecture_names_every_file_folder_and_command() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("ARCHITECTURE.md")).expect("ARCHITECTURE.md");
    fn walk(dir: &Path, base: &Path, out: &mut Vec<(String, bool)>) {
        for e in std::fs::read_dir(dir).expect("src/ readable") {
            let p = e.expect("entry").path();
            let rel = p
                .strip_prefix(base)
                .expect("under src")
                .to_string_lossy()
                .replace('\\', "/");
            if p.is_dir() {
                out.push((rel, true));
                walk(&p, base, out);
            } else if rel.ends_with(".rs") {
                out.push((rel, false));
            }
        }
    }
    let mut entries = Vec::new();
    walk(&root.join("src"), &root.join("src"), &mut entries);
    let mut missing = Vec::new();
    for (rel, dir) in &entries {
        let name = rel.rsplit('/').next().unwrap_or(rel);
        let named = if *dir {
            text.contains(&format!("src/{rel}/")) || text.contains(&format!("`{name}/`"))
        } else {
            text.contains(&format!("src/{rel}")) || text.contains(&format!("`{name}`"))
        };
        if !named {
            missing.push(rel.clone());
        }
    }
    for c in tiresweep::cli::reference::command_names() {
        if !text.contains(&format!("`{c}`")) {
            missing.push(format!("command {c}"));
        }
    }
    assert!(
        missing.is_empty(),
        "ARCHITECTURE.md does not name: {missing:?}"
    );
}
