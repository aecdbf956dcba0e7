//! Every reader fuzzed for a fixed time budget, in the normal test command:
//! seeded mutations of valid files (bytes flipped, inserted and deleted,
//! control bytes and escape sequences, numbers replaced by extremes, lines
//! duplicated, files cut short) fed to the UFF 58/58b reader, the measured
//! FRF and modal-table CSV readers, the force CSV reader and the parameter
//! file. Each outcome must keep the promises, not merely not panic: an
//! error is one message that names the file and carries no raw control
//! character; a success holds only numbers in the reader's stated ranges.

use crate::common::rng;
use num_complex::Complex64 as C;
use rand::rngs::StdRng;
use rand::Rng;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::{Duration, Instant};
use tiresweep::io::measured::{self, MAX_LOSS_FACTOR};
use tiresweep::io::uff::{self, Convert, Dataset58, Dof, Encoding, Header, Selection};

/// Time per reader.
const BUDGET: Duration = Duration::from_secs(3);

const EXTREMES: [&str; 10] = [
    "1e309",
    "-1e309",
    "nan",
    "inf",
    "-0",
    "1e-320",
    "99999999999999999999",
    "-1",
    "0",
    "1e300",
];
const NOISE: [u8; 12] = [
    0x1b, b'[', b'2', b'J', 0x07, 0x9b, 0, b'\r', b'\n', b',', b'-', b'e',
];

fn mutate(g: &mut StdRng, seed: &[u8]) -> Vec<u8> {
    let mut b = seed.to_vec();
    for _ in 0..g.gen_range(1..=6) {
        if b.is_empty() {
            b.push(b'1');
        }
        let at = g.gen_range(0..b.len());
        match g.gen_range(0..7) {
            0 => b[at] ^= 1 << g.gen_range(0..8),
            1 => b.insert(at, NOISE[g.gen_range(0..NOISE.len())]),
            2 => {
                let end = (at + g.gen_range(1..40)).min(b.len());
                b.drain(at..end);
            }
            3 => {
                // A number replaced by an extreme.
                let (start, end) = if b[at].is_ascii_digit() {
                    (
                        (0..=at)
                            .rev()
                            .find(|&i| !b[i].is_ascii_digit())
                            .map_or(0, |i| i + 1),
                        (at..b.len())
                            .find(|&i| !b[i].is_ascii_digit())
                            .unwrap_or(b.len()),
                    )
                } else {
                    (at, at)
                };
                let x = EXTREMES[g.gen_range(0..EXTREMES.len())].as_bytes();
                b.splice(start..end, x.iter().copied());
            }
            4 => {
                // A line duplicated.
                let start = b[..at]
                    .iter()
                    .rposition(|&c| c == b'\n')
                    .map_or(0, |i| i + 1);
                let end = b[at..]
                    .iter()
                    .position(|&c| c == b'\n')
                    .map_or(b.len(), |i| at + i + 1);
                let line = b[start..end].to_vec();
                b.splice(start..start, line);
            }
            5 => b.truncate(at),
            _ => b[at] = g.gen(),
        }
    }
    b
}

/// One error message's promises.
fn check_error(msg: &str, name: &str, input: &[u8]) {
    assert!(
        msg.contains(name),
        "the message does not name the file: {msg:?} for {:?}",
        String::from_utf8_lossy(input)
    );
    assert!(
        !msg.chars().any(|c| c.is_control()),
        "raw control character in {msg:?}"
    );
}

/// Runs `case` on mutations of each seed until the budget is spent; a panic
/// fails with the input.
fn fuzz(what: &str, seeds: &[Vec<u8>], seed: u64, case: impl Fn(&[u8])) -> usize {
    let mut g = rng(seed);
    let t0 = Instant::now();
    let mut n = 0;
    while t0.elapsed() < BUDGET {
        let s = &seeds[n % seeds.len()];
        let input = mutate(&mut g, s);
        if catch_unwind(AssertUnwindSafe(|| case(&input))).is_err() {
            panic!(
                "{what}: panic on input {:?}",
                String::from_utf8_lossy(&input)
            );
        }
        n += 1;
    }
    eprintln!("fuzz {what}: {n} inputs in {:?}", BUDGET);
    assert!(n > 100, "{what}: only {n} inputs");
    n
}

fn uff_seeds() -> Vec<Vec<u8>> {
    let header = Header {
        id_lines: [
            "fuzz".into(),
            String::new(),
            String::new(),
            String::new(),
            String::new(),
        ],
        response: Dof {
            node: 1,
            direction: 3,
        },
        reference: Dof {
            node: 1,
            direction: 3,
        },
    };
    let f: Vec<f64> = (1..=12).map(|k| 50.0 * k as f64).collect();
    let y: Vec<C> = f.iter().map(|x| C::new(1e-4, 1e-3 / x)).collect();
    let ds = Dataset58::mobility(&header, &f, &y);
    vec![
        uff::write(&ds, Encoding::Ascii).unwrap(),
        uff::write(&ds, Encoding::Binary).unwrap(),
    ]
}

fn check_frf(r: &tiresweep::error::Result<measured::MeasuredFrf>, name: &str, input: &[u8]) {
    match r {
        Err(e) => check_error(&e.to_string(), name, input),
        Ok(frf) => {
            assert!(frf.freqs_hz.windows(2).all(|w| w[0] < w[1]));
            assert!(frf.freqs_hz.iter().all(|f| f.is_finite() && *f >= 0.0));
            assert!(frf
                .mobility
                .iter()
                .all(|y| y.re.is_finite() && y.im.is_finite()));
            if let Some(c) = &frf.coherence {
                assert!(c.iter().all(|g| (0.0..=1.0).contains(g)));
            }
        }
    }
}

#[test]
fn uff_reader_keeps_its_promises_under_fuzzing() {
    let name = "fuzz.uff";
    fuzz("uff", &uff_seeds(), 1, |input| {
        match uff::read(input, name) {
            Err(e) => check_error(&e.to_string(), name, input),
            Ok(sets) => {
                for ds in &sets {
                    assert!(ds.x.iter().all(|v| v.is_finite()), "abscissa");
                    assert!(
                        ds.y.iter().all(|v| v.re.is_finite() && v.im.is_finite()),
                        "ordinate"
                    );
                }
            }
        }
        let r = measured::read_frf(input, name, Selection::Only, Convert::default());
        check_frf(&r, name, input);
    });
}

#[test]
fn frf_csv_reader_keeps_its_promises_under_fuzzing() {
    let mut text = String::from("# fuzz\nfreq_hz,re,im,coherence\n");
    for k in 1..=12 {
        text.push_str(&format!("{},{},{},0.9\n", 50 * k, 1e-4, 1e-3));
    }
    let seeds = vec![
        text.into_bytes(),
        b"freq_hz,mag_db,phase_deg\n100,-60,45\n200,-55,30\n".to_vec(),
    ];
    let name = "fuzz.csv";
    fuzz("frf csv", &seeds, 2, |input| {
        let r = measured::read_frf(input, name, Selection::Only, Convert::default());
        check_frf(&r, name, input);
    });
}

#[test]
fn modal_table_reader_keeps_its_promises_under_fuzzing() {
    let seeds = vec![
        std::fs::read(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/docs/examples/modal-table.csv"
        ))
        .unwrap(),
        b"circ_order,trans_order,freq_hz,loss_factor\n1,1,140,0.07\n2,2,410,0.08\n".to_vec(),
    ];
    let name = "fuzz-modes.csv";
    fuzz("modal table", &seeds, 3, |input| {
        let Ok(text) = std::str::from_utf8(input) else {
            return;
        };
        match measured::read_modal_table(text, name) {
            Err(e) => check_error(&e.to_string(), name, input),
            Ok(rows) => {
                for m in rows {
                    assert!(m.freq_hz > 0.0 && m.freq_hz <= tiresweep::grid::MAX_FREQ_HZ);
                    assert!((0.0..=MAX_LOSS_FACTOR).contains(&m.loss_factor));
                    assert!(m.circ_order <= tiresweep::model::MAX_ORDER);
                    assert!(m.trans_order <= tiresweep::model::MAX_ORDER);
                }
            }
        }
    });
}

#[test]
fn force_csv_reader_keeps_its_promises_under_fuzzing() {
    let mut text = String::from("time_s,force_n\n");
    for k in 0..40 {
        text.push_str(&format!(
            "{},{}\n",
            k as f64 * 1e-5,
            if k > 5 { 1.0 } else { 0.0 }
        ));
    }
    let name = "fuzz-force.csv";
    fuzz("force csv", &[text.into_bytes()], 4, |input| {
        let Ok(text) = std::str::from_utf8(input) else {
            return;
        };
        match tiresweep::transient::force::parse_csv(text, name) {
            Err(e) => check_error(&e.to_string(), name, input),
            Ok((t, f, lines)) => {
                assert!(t.len() == f.len() && f.len() == lines.len());
                match tiresweep::transient::Force::from_history(&t, &f, name, |k| {
                    lines.get(k).copied()
                }) {
                    Err(e) => check_error(&e.to_string(), name, input),
                    Ok(force) => assert!(force.start_s().is_finite()),
                }
            }
        }
    });
}

#[test]
fn parameter_file_keeps_its_promises_under_fuzzing() {
    let seeds = vec![
        tiresweep::params::default_toml().into_bytes(),
        b"[ring]\nd_nm = 30.0\n[fit.bounds]\nd_nm = [5.0, 200.0]\n[truncation]\nring_n_max = 50\n"
            .to_vec(),
        b"[contact]\nloaded = true\nlength_m = 0.12\ncells_x = 4\ncells_y = 3\nkc_n_m3 = 2e8\n[points]\nring_drive_deg = 100.0\n"
            .to_vec(),
    ];
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("fuzz.toml");
    let name = path.display().to_string();
    fuzz("parameter file", &seeds, 5, |input| {
        std::fs::write(&path, input).unwrap();
        match tiresweep::io::load_config(&path) {
            Err(e) => check_error(&e.to_string(), &name, input),
            Ok(c) => {
                if let Err(e) = c.validate() {
                    let m = e.to_string();
                    assert!(m.starts_with("parameter `"), "{m}");
                    assert!(!m.chars().any(|c| c.is_control()), "{m:?}");
                } else if c.contact.loaded {
                    // A valid loaded file: the patch is built or refused by
                    // name, never a panic.
                    for m in [c.ring_model(), c.plate_model()] {
                        if let Err(e) = c.loaded(m) {
                            let m = e.to_string();
                            assert!(m.starts_with("parameter `"), "{m}");
                        }
                    }
                }
            }
        }
    });
}
