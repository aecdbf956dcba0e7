//! Hostile input, as a new user and then an adversary would give it: every
//! case ends in one clear message (or a correct result), never a panic,
//! never a silent NaN, and leaves no partial output behind.

use proptest::prelude::*;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_tiresweep"))
}

fn run(args: &[&str]) -> Output {
    bin().args(args).output().expect("run tiresweep")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Files in `dir` (names), empty when it does not exist.
fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .map(|r| {
            r.flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// Runs a case that must fail cleanly: exit status 1 (never 101, a panic),
/// a message containing `expect`, and no output directory left.
fn refused(args: &[&str], expect: &str) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("a/b/c");
    let mut full: Vec<&str> = args.to_vec();
    let out_s = out.to_str().unwrap().to_string();
    full.extend(["--quiet", "--out", &out_s]);
    let o = run(&full);
    let msg = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{args:?}: {msg}");
    assert!(
        msg.contains(expect),
        "{args:?}: expected {expect:?} in {msg}"
    );
    assert!(!msg.contains("panicked"), "{args:?}: {msg}");
    assert!(
        !dir.path().join("a").exists(),
        "{args:?} left {:?}",
        files(&dir.path().join("a/b/c"))
    );
}

#[test]
fn hostile_inputs_are_refused_with_one_message_and_no_output() {
    let dir = tempfile::tempdir().unwrap();
    let p = |name: &str, text: &str| {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        path.to_str().unwrap().to_string()
    };
    let huge_t = p("t.toml", "[plate]\ntx_n_m = 1e308\n");
    let huge_d = p("d.toml", "[ring]\nd_nm = 1e308\n");
    let unstable = p("u.toml", "[ring]\np0_pa = 1e12\n");
    let rigid = p("r.toml", "[ring]\nkr_n_m3 = 0\nktheta_n_m3 = 0\n");
    let big = p("big.toml", &"# padding\n".repeat(120_000));
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["sweep", "--backend", "cpu", "--bins", "1000000000"],
            "reduce --bins",
        ),
        (vec!["verify", "--bins", "1000000000"], "reduce --bins"),
        (
            vec!["map", "line", "--backend", "cpu", "--bins", "1000000000"],
            "reduce --bins",
        ),
        (
            vec![
                "sweep",
                "--model",
                "ring",
                "--backend",
                "cpu",
                "--bins",
                "100000000",
            ],
            "reduce --bins",
        ),
        (
            vec!["sweep", "--backend", "cpu", "--params", "/dev/zero"],
            "larger than 1048576 bytes",
        ),
        (
            vec!["sweep", "--backend", "cpu", "--params", &big],
            "larger than 1048576 bytes",
        ),
        (
            vec!["sweep", "--backend", "cpu", "--fmax", "1e308"],
            "`fmax` = 1e308: must be at most",
        ),
        (
            vec![
                "sweep",
                "--backend",
                "cpu",
                "--log",
                "--fmin",
                "1e-300",
                "--fmax",
                "1e300",
            ],
            "`fmax` = 1e300",
        ),
        (
            vec![
                "sweep",
                "--model",
                "plate",
                "--backend",
                "cpu",
                "--params",
                &huge_t,
                "--bins",
                "11",
            ],
            "tx_n_m = 1e308",
        ),
        (
            vec![
                "sweep",
                "--model",
                "ring",
                "--backend",
                "cpu",
                "--params",
                &huge_d,
                "--bins",
                "11",
            ],
            "non-finite eigenvalue",
        ),
        (
            vec![
                "sweep",
                "--backend",
                "cpu",
                "--params",
                &unstable,
                "--pressure",
                "follower",
                "--bins",
                "11",
            ],
            "n = 0, breathing branch",
        ),
        (
            vec![
                "sweep",
                "--model",
                "ring",
                "--backend",
                "cpu",
                "--params",
                &rigid,
                "--bins",
                "11",
            ],
            "rigid-body mode",
        ),
        (
            vec![
                "sweep",
                "--model",
                "ring",
                "--ring-n-max",
                "inf",
                "--backend",
                "cpu",
                "--params",
                &rigid,
                "--bins",
                "11",
            ],
            "undamped resonance",
        ),
        (
            vec!["map", "surface", "--backend", "cpu", "--freqs", "100,100"],
            "is given twice",
        ),
        (
            vec!["truncation", "--backend", "cpu", "--m", "10:100:1"],
            "COUNT = 1",
        ),
        (vec!["truncation", "--m-max", "10"], "--m-max is not used"),
        (
            vec![
                "truncation",
                "--pressure",
                "follower",
                "--drive-theta",
                "10",
            ],
            "--pressure, --drive-theta are not used",
        ),
        (
            vec!["truncation", "--ring-n-max", "10"],
            "--ring-n-max is not used",
        ),
        (
            vec!["map", "surface", "--ring-n-max", "10"],
            "--ring-n-max is not used",
        ),
        (
            vec!["map", "line", "--model", "ring", "--y", "0.1"],
            "`--y` = 0.1: places a plate line",
        ),
        (
            vec!["map", "line", "--model", "ring", "--m-max", "10"],
            "--m-max is not used",
        ),
        (
            vec!["sweep", "--model", "ring", "--m-max", "5"],
            "--m-max is not used",
        ),
        (
            vec!["sweep", "--model", "plate", "--pressure", "follower"],
            "--pressure is not used",
        ),
        (
            vec!["verify", "--model", "ring", "--n-max", "5"],
            "--n-max is not used",
        ),
    ];
    for (args, expect) in &cases {
        refused(args, expect);
    }
    // A rigid-body ring is legitimate above 0 Hz: finite values, exit 0.
    let out = dir.path().join("rigid");
    let o = run(&[
        "sweep",
        "--model",
        "ring",
        "--backend",
        "cpu",
        "--params",
        &rigid,
        "--fmin",
        "1",
        "--bins",
        "11",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows =
        tiresweep::io::csv::parse_sweep(&std::fs::read_to_string(out.join("ring.csv")).unwrap())
            .unwrap();
    assert!(rows
        .iter()
        .all(|(_, y)| y.re.is_finite() && y.im.is_finite()));
}

#[test]
fn degenerate_maps_end_in_pictures_not_panics() {
    // A line of one point, lines and forces on nodal lines (all zeros), a
    // surface at 0 Hz and one of two rows: each writes its files.
    let cases: Vec<Vec<&str>> = vec![
        vec!["map", "line", "--nx", "1", "--bins", "5"],
        vec!["map", "line", "--y", "0.19", "--bins", "5", "--nx", "16"],
        vec!["map", "line", "--drive-y", "0", "--bins", "5", "--nx", "16"],
        vec!["map", "surface", "--freqs", "0", "--nx", "16"],
        vec![
            "map", "surface", "--ny", "2", "--nx", "16", "--freqs", "100",
        ],
        vec!["truncation", "--m", "10", "--n", "5", "--bins", "16"],
    ];
    for args in cases {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("o");
        let mut full = args.clone();
        full.extend([
            "--backend",
            "cpu",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ]);
        let o = run(&full);
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        let names = files(&out);
        assert!(
            names.iter().any(|n| n.ends_with(".png")),
            "{args:?}: {names:?}"
        );
        assert!(
            !names.iter().any(|n| n.contains("partial")),
            "{args:?}: {names:?}"
        );
    }
}

#[test]
fn closed_pipe_is_a_normal_end_and_a_full_device_an_error() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let mut child = bin()
        .args(["modes", "--quiet", "--out", out.to_str().unwrap()])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    drop(child.stdout.take());
    let o = child.wait_with_output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    if Path::new("/dev/full").exists() {
        let out = dir.path().join("full");
        let o = bin()
            .args(["modes", "--quiet", "--out", out.to_str().unwrap()])
            .stdout(std::fs::File::create("/dev/full").unwrap())
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(1));
        assert!(
            stderr(&o).contains("cannot write to standard output"),
            "{}",
            stderr(&o)
        );
        assert!(!out.join("modes.csv").exists());
    }
}

/// Starts a map that pauses once its first partial file exists; returns the
/// child and the partial file's path, read from the marker.
fn paused_run(out: &Path, marker: &Path) -> (std::process::Child, String) {
    let child = bin()
        .args([
            "map",
            "line",
            "--backend",
            "cpu",
            "--bins",
            "16",
            "--nx",
            "32",
            "--quiet",
            "--out",
        ])
        .arg(out)
        .env(tiresweep::io::PAUSE_ENV, marker)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let t0 = Instant::now();
    while !marker.exists()
        || std::fs::read_to_string(marker)
            .unwrap_or_default()
            .is_empty()
    {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "the run never paused"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    let partial = std::fs::read_to_string(marker).unwrap();
    assert!(Path::new(&partial).exists());
    (child, partial)
}

fn signal(child: &std::process::Child, sig: &str) {
    let ok = Command::new("kill")
        .args([sig, &child.id().to_string()])
        .status()
        .unwrap();
    assert!(ok.success());
}

#[test]
fn interrupted_runs_leave_no_partial_files_and_killed_ones_are_cleaned_later() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    // SIGINT and SIGTERM: the run removes its partial files and exits 130.
    for (k, sig) in ["-INT", "-TERM"].iter().enumerate() {
        let marker = dir.path().join(format!("marker{k}"));
        let (child, partial) = paused_run(&out, &marker);
        signal(&child, sig);
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.code(), Some(130), "{sig}: {}", stderr(&o));
        assert!(!Path::new(&partial).exists(), "{sig} left {partial}");
        assert!(
            !files(&out).iter().any(|n| n.contains("partial")),
            "{:?}",
            files(&out)
        );
    }
    // A run still going keeps its partial file while another run works in
    // the same directory; once it is killed (SIGKILL: no clean-up possible),
    // the next run removes what it left.
    let marker = dir.path().join("marker-kill");
    let (mut child, partial) = paused_run(&out, &marker);
    let o = run(&["modes", "--quiet", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        Path::new(&partial).exists(),
        "a live run's partial file was removed"
    );
    signal(&child, "-KILL");
    let _ = child.wait();
    assert!(Path::new(&partial).exists());
    let o = run(&["modes", "--quiet", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        !Path::new(&partial).exists(),
        "an orphaned partial file survived"
    );
}

#[test]
fn manifests_keep_runs_of_one_command_apart_and_leave_other_commands_alone() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let o_s = out.to_str().unwrap();
    let o = run(&[
        "sweep",
        "--backend",
        "cpu",
        "--bins",
        "21",
        "--quiet",
        "--out",
        o_s,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.join("plate.csv").exists() && out.join("ring.csv").exists());
    let o = run(&["modes", "--quiet", "--out", o_s]);
    assert!(o.status.success());
    // modes touched none of the sweep's files.
    assert!(out.join("plate.csv").exists() && out.join("manifest-sweep.json").exists());
    // A second sweep of the ring alone removes the first sweep's plate.csv.
    let o = run(&[
        "sweep",
        "--model",
        "ring",
        "--backend",
        "cpu",
        "--bins",
        "21",
        "--quiet",
        "--out",
        o_s,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(!out.join("plate.csv").exists(), "{:?}", files(&out));
    assert!(out.join("modes.csv").exists());
    let m: tiresweep::io::Manifest =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest-sweep.json")).unwrap())
            .unwrap();
    assert_eq!(m.command, "sweep");
    assert!(m.args.iter().any(|a| a == "ring"));
    let mut listed = m.files.clone();
    listed.sort();
    assert_eq!(
        listed,
        vec!["manifest-sweep.json", "mobility.png", "ring.csv"]
    );
}

#[test]
fn a_failed_commit_puts_the_previous_outputs_back() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let o_s = out.to_str().unwrap();
    let o = run(&[
        "sweep",
        "--backend",
        "cpu",
        "--bins",
        "21",
        "--quiet",
        "--out",
        o_s,
    ]);
    assert!(o.status.success());
    let ring_before = std::fs::read(out.join("ring.csv")).unwrap();
    // A writer that fails on demand: plate.csv becomes a non-empty
    // directory, so renaming the new plate.csv onto it fails mid-commit.
    std::fs::remove_file(out.join("plate.csv")).unwrap();
    std::fs::create_dir(out.join("plate.csv")).unwrap();
    std::fs::write(out.join("plate.csv/keep"), b"x").unwrap();
    let o = run(&[
        "sweep",
        "--backend",
        "cpu",
        "--bins",
        "31",
        "--quiet",
        "--out",
        o_s,
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("previous outputs are left as they were"),
        "{}",
        stderr(&o)
    );
    assert_eq!(std::fs::read(out.join("ring.csv")).unwrap(), ring_before);
    assert!(
        !files(&out)
            .iter()
            .any(|n| n.contains("partial") || n.contains(".old-")),
        "{:?}",
        files(&out)
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, .. ProptestConfig::default() })]
    /// The parser and the plan builder, with random option values: every
    /// case ends in a plan or a clean error, never a panic (no computation
    /// runs, so this takes seconds).
    #[test]
    fn random_options_end_in_a_plan_or_a_clean_error(
        cmd in prop::sample::select(vec!["sweep", "modes", "verify", "map line", "map surface", "truncation", "params"]),
        opts in prop::collection::vec(
            (
                prop::sample::select(vec![
                    "--bins", "--fmin", "--fmax", "--m-max", "--n-max", "--ring-n-max", "--nx", "--ny",
                    "--y", "--drive-x", "--drive-y", "--drive-theta", "--resp-x", "--resp-y", "--resp-theta",
                    "--freqs", "--m", "--n", "--basis", "--pressure", "--model", "--backend", "--precision",
                    "--tol-cond", "--log",
                ]),
                prop::sample::select(vec![
                    "0", "1", "2", "-1", "7", "1e9", "1e308", "-1e308", "nan", "inf", "-inf", "1e-300",
                    "18446744073709551615", "99999999999999999999", "0.095", "0.19", "300", "10:100:3",
                    "10:100:1", "5,5", "", "full", "cos", "ring", "plate", "both", "cpu", "f64", "x",
                ]),
            ),
            0..6,
        ),
    ) {
        let mut args = vec!["tiresweep".to_string()];
        args.extend(cmd.split(' ').map(String::from));
        for (flag, value) in &opts {
            args.push(flag.to_string());
            if *flag != "--log" {
                args.push(value.to_string());
            }
        }
        args.extend(["--out".into(), "/nonexistent-dir-for-dry-runs/o".into()]);
        let r = std::panic::catch_unwind(|| tiresweep::cli::dry_run(args.clone()));
        prop_assert!(r.is_ok(), "panic for {:?}", args);
    }
}

/// The newer surfaces: counts bounded with the bound in the message, fit
/// options that the targets given do not use refused by name, and
/// `[fit.bounds]` checked when the parameter file is read, whatever
/// command reads it.
#[test]
fn fit_counts_unused_options_and_bounds_tables_are_refused() {
    let table = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/examples/modal-table.csv");
    let fit = |extra: &[&str]| -> Vec<String> {
        let mut v: Vec<String> = ["fit", "--model", "ring", "--measured-modes", table]
            .iter()
            .map(|s| s.to_string())
            .collect();
        v.extend(extra.iter().map(|s| s.to_string()));
        v
    };
    for (extra, expect) in [
        (&["--starts", "1000000000"][..], "must be 1 to 10000"),
        (&["--max-iter", "1000000"][..], "must be 1 to 100000"),
        (&["--sigma-frf", "0.1"][..], "--sigma-frf is not used"),
        (&["--weight-modes", "2"][..], "--weight-modes is not used"),
        (&["--weight-frf", "2"][..], "--weight-frf is not used"),
    ] {
        let args = fit(extra);
        let args: Vec<&str> = args.iter().map(|s| s.as_str()).collect();
        refused(&args, expect);
    }
    let dir = tempfile::tempdir().unwrap();
    for (body, expect) in [
        ("d_nm = [10.0, 1.0]", "fit.bounds.d_nm"),
        ("eta_d = [-0.1, 0.5]", "a loss factor is never negative"),
        ("not_a_key = [1.0, 2.0]", "fit.bounds.not_a_key"),
        (
            "d_nm = [1.0, 2.0, 3.0]",
            "expected [lower, upper], found 3 numbers",
        ),
        ("tx_n_m = [0.0, 2.0]", "must lie above 0"),
    ] {
        let p = dir.path().join("p.toml");
        std::fs::write(&p, format!("[fit.bounds]\n{body}\n")).unwrap();
        let p = p.to_str().unwrap();
        refused(&["sweep", "--params", p, "--bins", "8"], expect);
        refused(&["modes", "--params", p], expect);
    }
    // Orders a loop would walk for hours are refused before it starts.
    for flag in ["--ring-n-max", "--m-max", "--n-max"] {
        refused(&["modes", flag, "99999999999"], "must be at most 10000000");
    }
    // Measured values outside any physical range, naming file and line.
    for (row, expect) in [
        (
            "1,1e300,0.05",
            "line 2: freq_hz 1e300 is not above 0 and at most 1e9 Hz",
        ),
        (
            "99999999999,140,0.05",
            "line 2: circ_order 99999999999 is above 10000000",
        ),
        (
            "1,140,50",
            "line 2: loss_factor 50 is a loss factor of 50, above 10",
        ),
    ] {
        let t = dir.path().join("t.csv");
        std::fs::write(&t, format!("circ_order,freq_hz,loss_factor\n{row}\n")).unwrap();
        let t = t.to_str().unwrap();
        refused(&["fit", "--model", "ring", "--measured-modes", t], expect);
        refused(&["modes", "--measured-modes", t], expect);
    }
}

/// The memory budget is the smallest of the available memory, the
/// address-space limit's headroom and the cgroup's: under `ulimit -v` of
/// 8 GB a line map of 1e8 points (about 9.6 GB, which half this machine's
/// available memory would allow) is refused by the budget, with a message
/// and exit status 1, not aborted by a failed allocation.
#[test]
fn the_memory_budget_honours_the_address_space_limit() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = Command::new("bash")
        .arg("-c")
        .arg(format!(
            "ulimit -v 8000000 && exec {} map line --nx 100000000 --bins 1 --fmin 100 --fmax 100 --quiet --out {}",
            env!("CARGO_BIN_EXE_tiresweep"),
            out.display()
        ))
        .output()
        .unwrap();
    let msg = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{msg}");
    assert!(
        msg.contains("bytes allowed") && msg.contains("--nx"),
        "{msg}"
    );
    assert!(!out.exists());
}

/// Measured files are read through a size limit (a 3 GB sparse file is
/// refused without reading it), and bins that have no level difference (a
/// 0 Hz row of an export, a zero magnitude) are counted in compare.csv's
/// metadata and left out, never written as inf or NaN.
#[test]
fn measured_files_are_bounded_and_incomparable_bins_are_counted() {
    let dir = tempfile::tempdir().unwrap();
    let huge = dir.path().join("huge.csv");
    std::fs::File::create(&huge)
        .unwrap()
        .set_len(3 << 30)
        .unwrap();
    let huge = huge.to_str().unwrap();
    let limit = "is larger than 268435456 bytes";
    refused(&["fit", "--model", "ring", "--measured-modes", huge], limit);
    refused(&["sweep", "--model", "ring", "--measured-frf", huge], limit);
    refused(&["modes", "--measured-modes", huge], limit);
    refused(&["transient", "--model", "ring", "--force", huge], limit);

    let frf = dir.path().join("frf.csv");
    let mut text = String::from("freq_hz,re,im\n0,0,0\n");
    for k in 1..=40 {
        let f = 50.0 * k as f64;
        let (re, im) = if k == 7 { (0.0, 0.0) } else { (1e-4, 1e-3) };
        text.push_str(&format!("{f},{re},{im}\n"));
    }
    std::fs::write(&frf, text).unwrap();
    let out = dir.path().join("out");
    let o = run(&[
        "sweep",
        "--model",
        "ring",
        "--measured-frf",
        frf.to_str().unwrap(),
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let c = std::fs::read_to_string(out.join("compare.csv")).unwrap();
    assert!(c.contains("# ring_bins_not_compared: 2 "), "{c}");
    let rows: Vec<&str> = c.lines().filter(|l| !l.starts_with('#')).collect();
    for r in &rows {
        let low = r.to_ascii_lowercase();
        assert!(!low.contains("inf") && !low.contains("nan"), "{r}");
    }
    assert_eq!(rows.iter().filter(|r| r.contains(",bin,")).count(), 39);
}

/// Force histories are read by what their columns and datasets say: a CSV
/// header must name `time_s` and `force_n` (either order; other names are
/// refused, not read by position), and a UFF time history of velocity,
/// displacement or acceleration is refused as a force.
#[test]
fn force_histories_are_read_by_name_and_quantity() {
    let dir = tempfile::tempdir().unwrap();
    let rows: String = (0..200)
        .map(|k| {
            let t = k as f64 * 1e-5;
            let f = if (10..30).contains(&k) { 1.0 } else { 0.0 };
            format!("{t},{f}\n")
        })
        .collect();
    let swapped: String = rows
        .lines()
        .map(|l| {
            let (t, f) = l.split_once(',').unwrap();
            format!("{f},{t}\n")
        })
        .collect();
    for header in ["t,f", "velocity,accel", "time,force_n"] {
        let p = dir.path().join("f.csv");
        std::fs::write(&p, format!("{header}\n{rows}")).unwrap();
        refused(
            &[
                "transient",
                "--model",
                "ring",
                "--force",
                p.to_str().unwrap(),
            ],
            "does not name the columns time_s and force_n",
        );
    }
    // Read by name: the swapped columns give the same response.
    let mut outs = Vec::new();
    for (name, text) in [
        ("a.csv", format!("time_s,force_n\n{rows}")),
        ("b.csv", format!("force_n,time_s\n{swapped}")),
    ] {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        let out = dir.path().join(format!("out-{name}"));
        let o = run(&[
            "transient",
            "--model",
            "ring",
            "--force",
            p.to_str().unwrap(),
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let csv = std::fs::read_to_string(out.join("transient-ring.csv")).unwrap();
        outs.push(
            csv.lines()
                .filter(|l| !l.starts_with('#'))
                .map(String::from)
                .collect::<Vec<_>>(),
        );
    }
    assert_eq!(outs[0], outs[1]);
    // The command's own UFF output: dataset 1 is the force, 2..4 responses.
    let out = dir.path().join("uff");
    let o = run(&[
        "transient",
        "--model",
        "ring",
        "--uff",
        "--duration",
        "0.01",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let uff = out.join("transient-ring.uff");
    let uff = uff.to_str().unwrap();
    for (k, what) in [(2, "velocity"), (3, "displacement"), (4, "acceleration")] {
        refused(
            &[
                "transient",
                "--model",
                "ring",
                "--force",
                &format!("{uff}#{k}"),
            ],
            &format!("the time history is of {what}"),
        );
    }
}

/// Every speed a command is given is checked once, before any work: finite,
/// within the stated bound of ±1000 km/h (and below a critical speed where
/// the model has one), for every command that takes a speed. Each refusal
/// names `--speed` and comes at once; speeds within the bound run.
#[test]
fn speeds_past_any_tire_are_refused_at_once_by_every_command() {
    let commands: Vec<Vec<&str>> = vec![
        vec![
            "sweep", "--model", "plate", "--m-max", "10", "--n-max", "2", "--bins", "10",
        ],
        vec![
            "sweep",
            "--model",
            "ring",
            "--ring-n-max",
            "inf",
            "--bins",
            "10",
        ],
        vec!["sweep", "--loaded", "--model", "plate", "--bins", "10"],
        vec!["modes"],
        vec!["contact", "--bins", "10"],
        vec![
            "map", "line", "--model", "ring", "--bins", "8", "--nx", "16",
        ],
    ];
    for speed in ["1e200", "1e308", "-1e160", "1001", "-1000.5"] {
        for c in &commands {
            let mut args = c.clone();
            args.extend(["--speed", speed]);
            let t0 = Instant::now();
            refused(&args, "--speed");
            assert!(
                t0.elapsed() < Duration::from_secs(10),
                "{args:?} took {:?}",
                t0.elapsed()
            );
        }
    }
    refused(
        &["sweep", "--speed", "1e20", "--bins", "10"],
        "within ±1000 km/h",
    );
    // Within the bound: a run, not a refusal.
    let dir = tempfile::tempdir().unwrap();
    let o = run(&[
        "sweep",
        "--model",
        "ring",
        "--speed",
        "-999",
        "--bins",
        "10",
        "--quiet",
        "--out",
        dir.path().to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    /// Any speed (any magnitude, either sign) and any hoop fraction: a
    /// result or one clear message naming the parameter, within seconds.
    #[test]
    fn any_speed_ends_in_a_result_or_a_named_refusal(
        mantissa in -9.99f64..9.99,
        exponent in -3i32..310,
        hoop in 0.0f64..=1.2,
    ) {
        let speed = format!("{mantissa}e{exponent}");
        if !speed.parse::<f64>().is_ok_and(f64::is_finite) {
            return Ok(());
        }
        let hoop = format!("{hoop}");
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("o");
        let t0 = Instant::now();
        let o = run(&[
            "sweep", "--model", "ring", "--bins", "8", "--fmax", "500", &format!("--speed={speed}"),
            &format!("--hoop-fraction={hoop}"), "--quiet", "--out", out.to_str().unwrap(),
        ]);
        let msg = stderr(&o);
        prop_assert!(t0.elapsed() < Duration::from_secs(20), "{speed} km/h took {:?}", t0.elapsed());
        match o.status.code() {
            Some(0) => prop_assert!(out.join("ring.csv").exists()),
            Some(1) => {
                prop_assert!(msg.contains("--speed") || msg.contains("--hoop-fraction"), "{msg}");
                prop_assert!(!out.exists());
            }
            other => prop_assert!(false, "{speed} km/h, hoop {hoop}: status {other:?}: {msg}"),
        }
    }
}

/// An option that has no effect in the call it is given to is refused by
/// name, with what it needs.
#[test]
fn options_without_effect_are_refused_with_what_they_need() {
    for args in [
        vec!["sweep", "--n-tol", "1e-4"],
        vec!["sweep", "--m-max", "inf", "--n-tol", "1e-4"],
        vec!["map", "line", "--n-tol", "1e-4"],
        vec!["map", "surface", "--n-tol", "1e-4"],
        vec!["contact", "--n-tol", "1e-4"],
        vec!["modes", "--n-tol", "1e-4"],
    ] {
        refused(&args, "--n-tol 0.0001 has no effect with a finite --n-max");
    }
    refused(
        &["contact", "--loaded"],
        "--loaded has no effect on `tiresweep contact`",
    );
    refused(
        &["sweep", "--hoop-fraction", "0.5"],
        "--hoop-fraction is not used at speed 0",
    );
}

/// Values in messages read as a user writes them: no number written out in
/// more than 20 digits, exclusive bounds said as such.
#[test]
fn messages_write_numbers_as_a_user_would() {
    let o = run(&["sweep", "--fmin", "1e81", "--quiet"]);
    let msg = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{msg}");
    assert!(msg.contains("1e81"), "{msg}");
    let longest = msg
        .split(|c: char| !(c.is_ascii_digit() || c == '.'))
        .map(|run| run.chars().filter(char::is_ascii_digit).count())
        .max()
        .unwrap_or(0);
    assert!(longest <= 20, "a number of {longest} digits: {msg}");
    // A parameter file's value of the wrong type is named by its key.
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("p.toml");
    std::fs::write(&p, "# a speed as text\n[rolling]\nspeed_km_h = \"100\"\n").unwrap();
    refused(
        &["sweep", "--params", p.to_str().unwrap()],
        "line 3, column 14: `rolling.speed_km_h`: invalid type: string \"100\"",
    );
    std::fs::write(&p, "\u{feff}[ring]\nrho_h_kg_m2 = true\n").unwrap();
    refused(
        &["sweep", "--params", p.to_str().unwrap()],
        "`ring.rho_h_kg_m2`: invalid type: boolean",
    );
}

/// A run that must end within `secs` in a result (status 0) or one clear
/// message (status 1 or 2, naming one of `names`), with nothing written
/// after a refusal.
fn result_or_named_refusal(
    args: &[String],
    secs: u64,
    names: &[&str],
) -> Result<(), TestCaseError> {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("o");
    let mut full = args.to_vec();
    full.extend([
        "--quiet".into(),
        "--out".into(),
        out.to_str().unwrap().into(),
    ]);
    let t0 = Instant::now();
    let o = bin().args(&full).output().expect("run tiresweep");
    let msg = stderr(&o);
    prop_assert!(
        t0.elapsed() < Duration::from_secs(secs),
        "{full:?} took {:?}",
        t0.elapsed()
    );
    prop_assert!(!msg.contains("panicked"), "{full:?}: {msg}");
    match o.status.code() {
        Some(0) => {}
        Some(1 | 2) => {
            prop_assert!(names.iter().any(|n| msg.contains(n)), "{full:?}: {msg}");
            prop_assert!(!out.exists(), "{full:?} left its output");
        }
        other => prop_assert!(false, "{full:?}: status {other:?}: {msg}"),
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Random contact patches (every key of `[contact]`, in and out of
    /// range) on both models: the Green's functions or a message naming
    /// the key.
    #[test]
    fn any_contact_patch_ends_in_greens_functions_or_a_named_refusal(
        ring in any::<bool>(),
        cells_x in prop::sample::select(vec![1i64, 3, 10, 0, 5000]),
        cells_y in prop::sample::select(vec![1i64, 4, 1, 0, 300]),
        kc in prop::sample::select(vec!["4.4e8", "1e-250", "1e9", "0.0", "1e31", "nan"]),
        eta in prop::sample::select(vec!["0.2", "0.0", "0.5", "11.0", "-0.1"]),
        length in prop::sample::select(vec!["0.1", "0.02", "0.05", "0.0", "5.0"]),
        width in prop::sample::select(vec!["0.05", "0.1", "0.01", "1.0"]),
    ) {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("c.toml");
        std::fs::write(
            &p,
            format!("[contact]\ncells_x = {cells_x}\ncells_y = {cells_y}\nkc_n_m3 = {kc}\neta_kc = {eta}\nlength_m = {length}\nwidth_m = {width}\n"),
        )
        .unwrap();
        let args: Vec<String> = [
            "contact", "--model", if ring { "ring" } else { "plate" }, "--bins", "8", "--fmax", "500",
            "--params", p.to_str().unwrap(),
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        result_or_named_refusal(&args, 60, &["contact.", "--bins"])?;
    }
}

/// The ring's FRFs at six angles, as `sweep --uff` writes them, for the
/// identification generator.
fn six_ring_frfs(dir: &Path) -> Vec<String> {
    (0..6)
        .map(|j| {
            let out = dir.join(format!("s{j}"));
            let o = run(&[
                "sweep",
                "--model",
                "ring",
                "--resp-theta",
                &(60 * j).to_string(),
                "--fmin",
                "100",
                "--fmax",
                "430",
                "--bins",
                "400",
                "--backend",
                "cpu",
                "--uff",
                "--quiet",
                "--out",
                out.to_str().unwrap(),
            ]);
            assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
            out.join("ring.uff").to_str().unwrap().to_string()
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 10, ..ProptestConfig::default() })]

    /// Random identification options (orders, stability criteria, band,
    /// poles, projection): a modal table or a message naming the option.
    #[test]
    fn any_identification_options_end_in_a_table_or_a_named_refusal(
        opts in prop::collection::vec(
            (
                prop::sample::select(vec![
                    "--max-model-order", "--min-stable", "--freq-tol", "--damp-tol", "--mac-min",
                    "--fmin", "--fmax", "--poles", "--max-circ-order",
                ]),
                prop::sample::select(vec![
                    "-1", "0", "1", "2", "3", "40", "401", "0.5", "1e81", "1e308", "1e-300", "nan",
                    "inf", "150", "300", "150,300", "99999999999999999999",
                ]),
            ),
            0..4,
        ),
    ) {
        static FRFS: std::sync::OnceLock<(tempfile::TempDir, Vec<String>)> = std::sync::OnceLock::new();
        let (_, files) = FRFS.get_or_init(|| {
            let d = tempfile::tempdir().unwrap();
            let f = six_ring_frfs(d.path());
            (d, f)
        });
        let mut args: Vec<String> = vec!["identify".into()];
        args.extend(files.iter().cloned());
        args.extend(["--angles".into(), "0,60,120,180,240,300".into()]);
        // A refusal names an option, the one given or the one it conflicts
        // with (a band too narrow for the default orders names both).
        let names = [
            "identify:", "--max-model-order", "--min-stable", "--freq-tol", "--damp-tol",
            "--mac-min", "--fmin", "--fmax", "--poles", "--max-circ-order",
        ];
        for (flag, value) in &opts {
            args.push(format!("{flag}={value}"));
        }
        result_or_named_refusal(&args, 60, &names)?;
    }
}
