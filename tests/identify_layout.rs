//! Modal identification on measurement layouts met in practice: a band
//! with a mode just past its edge, two references, angles that cannot
//! resolve every order in the band, half a circle of angles, and a
//! structure without angles (3 accelerometers, 20 hammer points, 13
//! modes with two close pairs). The FRFs are modal sums or the ring's
//! closed form; every figure is checked against the modes put in.

use crate::common::rng;
use crate::fit::normal;
use crate::identify::{add_noise, angles, model_frfs, ring_at, same};
use num_complex::Complex64;
use std::f64::consts::PI;
use tiresweep::identify::plscf::{Band, Null, Plscf};
use tiresweep::identify::{self, stab, FrfSet, Options};

fn grid(f0: f64, f1: f64, df: f64) -> Vec<f64> {
    let n = ((f1 - f0) / df).round() as usize;
    (0..=n).map(|k| f0 + df * k as f64).collect()
}

/// The ring's flexural mode of order n: frequency (Hz), loss factor.
fn ring_mode(n: usize) -> (f64, f64) {
    tiresweep::model::freq_and_loss(ring_at(0.0)(0.0).mode_at(n, 1).0)
}

#[test]
fn a_mode_just_above_the_band_does_not_bend_the_modes_inside() {
    // The ring at 30 angles, 2 % noise, band 80–400 Hz: n = 1..7 inside
    // (loss factors 0.066–0.084), n = 8 at 407 Hz, 1.8 % above the band
    // (loss factor 0.097), in data that reach 450 Hz.
    let freqs = grid(60.0, 450.0, 0.25);
    let ang = angles(30);
    let mut frf = model_frfs(ring_at(270.0), &freqs, &ang);
    add_noise(&mut frf.data, 0.02, &mut rng(34));
    let (f8, _) = ring_mode(8);
    assert!(f8 > 400.0 && f8 < 410.0, "n = 8 at {f8} Hz");
    let opts = Options {
        fmin_hz: Some(80.0),
        fmax_hz: Some(400.0),
        ..Options::default()
    };
    let id = identify::identify(&frf, Some(&ang), &opts, &same).unwrap();
    // Widened to 420 Hz, n = 8 lies 3 % inside the edge: found as well.
    let wide = Options {
        fmax_hz: Some(420.0),
        ..opts.clone()
    };
    let id_wide = identify::identify(&frf, Some(&ang), &wide, &same).unwrap();
    for (id, n) in (1..=7)
        .map(|n| (&id, n))
        .chain((1..=8).map(|n| (&id_wide, n)))
    {
        let (f, eta) = ring_mode(n);
        let of_n: Vec<&identify::Mode> = id
            .modes
            .iter()
            .filter(|m| m.circ.as_ref().is_some_and(|c| c.order == n))
            .collect();
        assert_eq!(of_n.len(), 1, "order {n}: {} modes", of_n.len());
        let m = of_n[0];
        eprintln!(
            "order {n}: {:.3} Hz against {f:.3} ({:+.4} %), loss factor {:.5} against {eta:.5} ({:+.2} points)",
            m.freq_hz,
            100.0 * (m.freq_hz / f - 1.0),
            m.loss_factor,
            100.0 * (m.loss_factor - eta)
        );
        assert!(
            (m.freq_hz / f - 1.0).abs() < 1e-3,
            "order {n}: {} Hz against {f}",
            m.freq_hz
        );
        // n = 8 at 3 % inside the widened band has n = 9 (469 Hz) beyond
        // the margin: its loss factor within 0.5 points (measured 0.38).
        let tol = if n == 8 { 5e-3 } else { 3e-3 };
        assert!(
            (m.loss_factor - eta).abs() < tol,
            "order {n}: loss factor {} against {eta}",
            m.loss_factor
        );
    }
    // The mode past the edge is fitted, not reported.
    assert!(
        id.modes.iter().all(|m| m.freq_hz <= 400.0),
        "{:?}",
        id.modes.iter().map(|m| m.freq_hz).collect::<Vec<_>>()
    );
    assert!(id.choice.contains("fitted as background"), "{}", id.choice);
}

/// `H_oi = iω Σ_k ψ_k,o L_k,i / (Λ_k − ω²)` at `freqs`: responses ×
/// references.
fn modal_sum(freqs: &[f64], modes: &[(f64, f64)], psi: &[Vec<f64>], part: &[Vec<f64>]) -> FrfSet {
    let (l, m) = (psi[0].len(), part[0].len());
    let mut data = Vec::with_capacity(l * m * freqs.len());
    for o in 0..l {
        for i in 0..m {
            for &f in freqs {
                let w = 2.0 * PI * f;
                let y: Complex64 = modes
                    .iter()
                    .enumerate()
                    .map(|(k, &(fk, eta))| {
                        let wk = 2.0 * PI * fk;
                        let lam = Complex64::new(wk * wk, wk * wk * eta);
                        Complex64::I * w * psi[k][o] * part[k][i] / (lam - w * w)
                    })
                    .sum();
                data.push(y);
            }
        }
    }
    FrfSet::new(freqs.to_vec(), l, m, data).unwrap()
}

#[test]
fn two_references_give_the_left_participation_vectors() {
    // 8 responses, 2 references, 3 modes, 1 % noise: the participation
    // vector of each pole is its column L_k of the references (the
    // residue is ψ_k L_kᵀ). The left null vector of A(z_r) is it, with
    // MAC ≥ 0.99 against L_k and between successive model orders; the
    // right null vector (what multiplies the numerator into the shape) is
    // not, and the same checks fail with it.
    let freqs = grid(50.0, 400.0, 0.25);
    let modes = [(120.0, 0.02), (190.0, 0.03), (300.0, 0.025)];
    let mut g = rng(3);
    let psi: Vec<Vec<f64>> = (0..3)
        .map(|_| (0..8).map(|_| normal(&mut g)).collect())
        .collect();
    let part = vec![vec![1.0, 0.3], vec![-0.4, 1.0], vec![0.8, 0.9]];
    let mut frf = modal_sum(&freqs, &modes, &psi, &part);
    add_noise(&mut frf.data, 0.01, &mut rng(4));
    let band = Band {
        lo: 0,
        hi: freqs.len(),
        f_lo: freqs[0],
        f_hi: freqs[freqs.len() - 1],
    };
    let worst = |null: Null| -> (f64, f64) {
        let fit = Plscf::with_null(&frf, band, 20, null).unwrap();
        let (mut to_truth, mut between) = (1.0f64, 1.0f64);
        let mut prev: Vec<Option<Vec<Complex64>>> = vec![None; 3];
        for p in 5..=20 {
            let poles = fit.order(p).unwrap();
            for (k, &(fk, _)) in modes.iter().enumerate() {
                let Some(pole) = poles
                    .iter()
                    .filter(|q| (stab::freq_loss(q.s).0 / fk - 1.0).abs() < 0.01)
                    .min_by(|a, b| {
                        let da = (stab::freq_loss(a.s).0 - fk).abs();
                        let db = (stab::freq_loss(b.s).0 - fk).abs();
                        da.total_cmp(&db)
                    })
                else {
                    panic!("order {p}: no pole near {fk} Hz");
                };
                let truth: Vec<Complex64> =
                    part[k].iter().map(|&x| Complex64::new(x, 0.0)).collect();
                to_truth = to_truth.min(stab::mac(&pole.vector, &truth));
                if let Some(v) = &prev[k] {
                    between = between.min(stab::mac(&pole.vector, v));
                }
                prev[k] = Some(pole.vector.clone());
            }
        }
        (to_truth, between)
    };
    let (left_truth, left_between) = worst(Null::Left);
    let (right_truth, right_between) = worst(Null::Right);
    eprintln!(
        "participation MAC, orders 5–20: left {left_truth:.4} with the truth, {left_between:.4} between orders; right {right_truth:.4}, {right_between:.4}"
    );
    assert!(
        left_truth >= 0.99 && left_between >= 0.99,
        "left: {left_truth}, {left_between}"
    );
    assert!(
        right_truth < 0.99 || right_between < 0.99,
        "the right null vector passes too: the check cannot tell them apart ({right_truth}, {right_between})"
    );
}

/// Standing waves `cos n(φ − 20°)` of orders `orders`, rising in frequency
/// (`f_n = 90 + 12 n²` Hz, loss factor 0.03), at `angles_deg`, 0.5 % noise.
fn folded_case(
    orders: std::ops::RangeInclusive<usize>,
    angles_deg: &[f64],
) -> (FrfSet, Vec<(usize, f64)>) {
    let truth: Vec<(usize, f64)> = orders.map(|n| (n, 90.0 + 12.0 * (n * n) as f64)).collect();
    let f_top = truth.last().map_or(0.0, |t| t.1);
    let freqs = grid(60.0, f_top * 1.15, 0.25);
    let modes: Vec<(f64, f64)> = truth.iter().map(|&(_, f)| (f, 0.03)).collect();
    let psi: Vec<Vec<f64>> = truth
        .iter()
        .map(|&(n, _)| {
            angles_deg
                .iter()
                .map(|a| (n as f64 * (a - 20.0).to_radians()).cos())
                .collect()
        })
        .collect();
    let part: Vec<Vec<f64>> = truth.iter().map(|_| vec![0.02]).collect();
    let mut frf = modal_sum(&freqs, &modes, &psi, &part);
    add_noise(&mut frf.data, 0.005, &mut rng(8));
    (frf, truth)
}

#[test]
fn an_order_past_what_the_angles_resolve_is_not_written_as_another() {
    let uneven = [0.0, 40.0, 95.0, 130.0, 180.0, 220.0, 275.0, 320.0];
    let cases: Vec<(&str, Vec<f64>, usize)> = vec![
        ("8 equally spaced", angles(8), 8),
        ("24 equally spaced", angles(24), 14),
        ("8 uneven", uneven.to_vec(), 6),
    ];
    for (what, ang, top) in cases {
        let (frf, truth) = folded_case(1..=top, &ang);
        let id = identify::identify(&frf, Some(&ang), &Options::default(), &same).unwrap();
        let rows = id.table_rows();
        let n_max = id.circ_max;
        assert!(top > n_max, "{what}: resolves {n_max}");
        let mut table = Vec::new();
        for (m, row) in id.modes.iter().zip(&rows) {
            let (n_true, _) = *truth
                .iter()
                .min_by(|a, b| (a.1 - m.freq_hz).abs().total_cmp(&(b.1 - m.freq_hz).abs()))
                .unwrap();
            let c = m.circ.as_ref().unwrap();
            eprintln!(
                "{what}: {:.2} Hz (true order {n_true}) labelled {} share {:.3}, table {:?}, could be {:?}",
                m.freq_hz, c.order, c.share, row, m.folded
            );
            if row.is_none() {
                assert_eq!(
                    c.order, n_true,
                    "{what}: the mode of order {n_true} at {:.2} Hz is written as order {}",
                    m.freq_hz, c.order
                );
                table.push(n_true);
            }
            if n_true > n_max {
                if let Some(could) = &m.folded {
                    if what.contains("equally") {
                        assert!(
                            could.contains(&n_true),
                            "{what}: {n_true} not among {could:?}"
                        );
                    }
                }
            }
        }
        // Every order the angles resolve (above 0) is in the table.
        for n in 1..=n_max {
            assert!(
                table.contains(&n),
                "{what}: order {n} missing from the table {table:?}"
            );
        }
    }
}

#[test]
fn half_a_circle_with_the_drive_known_labels_orders_two_to_five() {
    // 12 angles over 0–165°, the ring driven at 0°.
    let ang: Vec<f64> = (0..12).map(|k| 15.0 * k as f64).collect();
    let freqs = grid(100.0, 300.0, 0.25);
    let mut frf = model_frfs(ring_at(0.0), &freqs, &ang);
    add_noise(&mut frf.data, 0.01, &mut rng(12));
    // Without the drive: refused, naming the coverage and what works.
    let e = identify::identify(&frf, Some(&ang), &Options::default(), &same)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("165.0°")
            && e.contains("drive_deg")
            && e.contains("max_circ_order to 3 or less"),
        "{e}"
    );
    // Angles within a degree: no order above 0, even with the drive.
    let tiny = [0.0, 0.3, 0.7];
    let three = FrfSet::new(freqs.clone(), 3, 1, frf.data[..3 * freqs.len()].to_vec()).unwrap();
    let e = identify::identify(
        &three,
        Some(&tiny),
        &Options {
            drive_deg: Some(0.0),
            ..Options::default()
        },
        &same,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("angles_deg") && e.contains("too little to tell any order above 0"),
        "{e}"
    );
    // The options of the order need angles.
    for (o, key) in [
        (
            Options {
                drive_deg: Some(0.0),
                ..Options::default()
            },
            "drive_deg",
        ),
        (
            Options {
                max_circ_order: Some(3),
                ..Options::default()
            },
            "max_circ_order",
        ),
    ] {
        let e = identify::identify(&frf, None, &o, &same)
            .unwrap_err()
            .to_string();
        assert!(e.contains(&format!("{key} applies")), "{e}");
    }
    let opts = Options {
        drive_deg: Some(0.0),
        ..Options::default()
    };
    let id = identify::identify(&frf, Some(&ang), &opts, &same).unwrap();
    assert!(id.circ_max >= 5, "resolves {}", id.circ_max);
    let rows = id.table_rows();
    for n in 2..=5 {
        let (f, eta) = ring_mode(n);
        let hit: Vec<(&identify::Mode, &Option<&str>)> = id
            .modes
            .iter()
            .zip(&rows)
            .filter(|(m, _)| (m.freq_hz / f - 1.0).abs() < 0.01)
            .collect();
        assert_eq!(hit.len(), 1, "order {n}: {} modes near {f} Hz", hit.len());
        let (m, row) = hit[0];
        let c = m.circ.as_ref().unwrap();
        eprintln!(
            "order {n}: {:.3} Hz against {f:.3}, loss factor {:.4} against {eta:.4}, labelled {} (share {:.3})",
            m.freq_hz, m.loss_factor, c.order, c.share
        );
        assert_eq!(c.order, n, "the mode at {:.2} Hz", m.freq_hz);
        assert!(row.is_none(), "order {n}: {row:?}");
        assert!((m.freq_hz / f - 1.0).abs() < 2e-3);
    }
}

/// The structure of the acceptance case: 13 modes in 10–180 Hz, two pairs
/// 0.5 % apart (60.0/60.3 Hz, 130.0/130.65 Hz), damping ratios 0.05 to
/// 0.9 %, the lightest at the higher frequencies.
pub(crate) const STRUCTURE: [(f64, f64); 13] = [
    (12.0, 0.0090),
    (20.0, 0.0070),
    (31.5, 0.0060),
    (45.0, 0.0040),
    (60.0, 0.0020),
    (60.3, 0.0025),
    (78.0, 0.0050),
    (95.0, 0.0030),
    (112.0, 0.0015),
    (130.0, 0.0010),
    (130.65, 0.0012),
    (155.0, 0.0008),
    (172.0, 0.0005),
];

#[test]
fn a_structure_without_angles_gives_all_thirteen_poles() {
    // 3 accelerometers × 20 hammer points, viscous modes with real shapes
    // (seeded), H = iω Σ [A/(iω − s) + A*/(iω − s*)], A = φ_o φ_r/(2iω_d),
    // 1 % complex noise, 0.05 Hz bins.
    let freqs = grid(10.0, 180.0, 0.05);
    let mut g = rng(13);
    let phi: Vec<Vec<f64>> = STRUCTURE
        .iter()
        .map(|_| (0..20).map(|_| normal(&mut g) / 10.0).collect())
        .collect();
    let resp = [2usize, 9, 15];
    let mut data = Vec::new();
    for &o in &resp {
        for r in 0..20 {
            for &f in &freqs {
                let iw = Complex64::new(0.0, 2.0 * PI * f);
                let y: Complex64 = STRUCTURE
                    .iter()
                    .zip(&phi)
                    .map(|(&(fk, z), ph)| {
                        let wk = 2.0 * PI * fk;
                        let wd = wk * (1.0 - z * z).sqrt();
                        let s = Complex64::new(-z * wk, wd);
                        let a = ph[o] * ph[r] / Complex64::new(0.0, 2.0 * wd);
                        a / (iw - s) + a.conj() / (iw - s.conj())
                    })
                    .sum::<Complex64>()
                    * iw;
                data.push(y);
            }
        }
    }
    let mut frf = FrfSet::new(freqs, 3, 20, data).unwrap();
    add_noise(&mut frf.data, 0.01, &mut rng(14));
    let t0 = std::time::Instant::now();
    let id = identify::identify(&frf, None, &Options::default(), &same).unwrap();
    eprintln!(
        "{} modes in {:.1} s at model orders 1 to {} ({:?}): {}",
        id.modes.len(),
        t0.elapsed().as_secs_f64(),
        id.orders.len(),
        id.converged,
        id.choice
    );
    assert!(id.modes.iter().all(|m| m.circ.is_none()));
    for &(f, z) in &STRUCTURE {
        let near: Vec<&identify::Mode> = id
            .modes
            .iter()
            .filter(|m| (m.viscous_freq_hz / f - 1.0).abs() < 1e-3)
            .collect();
        assert_eq!(near.len(), 1, "{f} Hz: {} poles within 0.1 %", near.len());
        let m = near[0];
        eprintln!(
            "{f} Hz, zeta {:.3} %: {:.4} Hz ({:+.4} %), zeta {:.4} % ({:+.4} points)",
            100.0 * z,
            m.viscous_freq_hz,
            100.0 * (m.viscous_freq_hz / f - 1.0),
            100.0 * m.damping_ratio,
            100.0 * (m.damping_ratio - z)
        );
        assert!(
            (m.viscous_freq_hz / f - 1.0).abs() < 2e-4,
            "{f} Hz: {}",
            m.viscous_freq_hz
        );
        assert!(
            (m.damping_ratio - z).abs() < 2e-4,
            "{f} Hz: zeta {}",
            m.damping_ratio
        );
    }
    assert_eq!(
        id.modes.len(),
        13,
        "{:?}",
        id.modes.iter().map(|m| m.freq_hz).collect::<Vec<_>>()
    );
}

/// Writes the FRFs of response `o` (reference 0) as `freq_hz,re,im`,
/// each value times `factor(f)`.
fn write_csv(path: &std::path::Path, frf: &FrfSet, o: usize, factor: &dyn Fn(f64) -> Complex64) {
    let mut s = String::from("freq_hz,re,im\n");
    for (f, y) in frf.freqs_hz.iter().zip(frf.curve(o, 0)) {
        let v = y * factor(*f);
        s.push_str(&format!("{f},{:e},{:e}\n", v.re, v.im));
    }
    std::fs::write(path, s).unwrap();
}

#[test]
fn the_command_identifies_without_angles_over_half_a_circle_and_from_accelerance() {
    use crate::common::tiresweep;
    let dir = tempfile::tempdir().unwrap();
    let ang: Vec<f64> = (0..12).map(|k| 15.0 * k as f64).collect();
    let freqs = grid(100.0, 300.0, 0.25);
    let frf = model_frfs(ring_at(0.0), &freqs, &ang);
    let (mut mob, mut acc) = (Vec::new(), Vec::new());
    for o in 0..12 {
        let m = dir.path().join(format!("m{o}.csv"));
        let a = dir.path().join(format!("a{o}.csv"));
        write_csv(&m, &frf, o, &|_| Complex64::ONE);
        write_csv(&a, &frf, o, &|f| Complex64::new(0.0, 2.0 * PI * f));
        mob.push(m.display().to_string());
        acc.push(a.display().to_string());
    }
    let run = |files: &[String], extra: &[&str], out: &str| {
        let out = dir.path().join(out).display().to_string();
        let mut args = vec!["identify", "--out", &out, "-q"];
        args.extend(files.iter().map(String::as_str));
        args.extend(extra);
        let o = tiresweep(&args);
        (o, out)
    };
    // Without angles: the poles, residues and synthesis, no modal table.
    let (o, out) = run(&mob, &[], "plain");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "poles-identified.csv",
        "identify.txt",
        "identify-stabilisation.png",
        "identify-frf.png",
        "residues.npy",
        "residue-rows.csv",
        "frf-synthesised.npy",
        "frf-synthesised-freq_hz.npy",
    ] {
        assert!(std::path::Path::new(&out).join(f).exists(), "{f} missing");
    }
    assert!(!std::path::Path::new(&out)
        .join("modes-identified.csv")
        .exists());
    let poles =
        std::fs::read_to_string(std::path::Path::new(&out).join("poles-identified.csv")).unwrap();
    let freqs_of = |text: &str| -> Vec<f64> {
        text.lines()
            .filter(|l| !l.starts_with('#') && !l.starts_with("mode"))
            .map(|l| l.split(',').nth(1).unwrap().parse().unwrap())
            .collect()
    };
    let plain = freqs_of(&poles);
    for n in 2..=5 {
        let (f, _) = ring_mode(n);
        assert!(
            plain.iter().any(|p| (p / f - 1.0).abs() < 2e-3),
            "order {n} ({f} Hz) not among {plain:?}"
        );
    }
    // The angles over half a circle: refused without the drive, naming
    // the coverage, --drive-deg and the --max-circ-order that works.
    let list = ang
        .iter()
        .map(|a| a.to_string())
        .collect::<Vec<_>>()
        .join(",");
    let (o, out) = run(&mob, &["--angles", &list], "half");
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success());
    assert!(
        e.contains("165.0°")
            && e.contains("--drive-deg")
            && e.contains("--max-circ-order to 3 or less"),
        "{e}"
    );
    assert!(!std::path::Path::new(&out).exists(), "partial output left");
    let (o, out) = run(&mob, &["--angles", &list, "--drive-deg", "0"], "drive");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table =
        std::fs::read_to_string(std::path::Path::new(&out).join("modes-identified.csv")).unwrap();
    for n in 2..=5 {
        let (f, _) = ring_mode(n);
        assert!(
            table.lines().any(|l| {
                let c: Vec<&str> = l.split(',').collect();
                c.len() == 3
                    && c[0] == n.to_string()
                    && (c[1].parse::<f64>().unwrap_or(0.0) / f - 1.0).abs() < 2e-3
            }),
            "order {n} missing:\n{table}"
        );
    }
    // Accelerance CSVs read as such give the mobility's poles; read as
    // mobility (the default), other ones.
    let (o, out) = run(&acc, &["--quantity", "accelerance"], "acc");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let read = freqs_of(
        &std::fs::read_to_string(std::path::Path::new(&out).join("poles-identified.csv")).unwrap(),
    );
    assert_eq!(read.len(), plain.len(), "{read:?} against {plain:?}");
    for (a, b) in read.iter().zip(&plain) {
        assert!((a / b - 1.0).abs() < 1e-6, "{a} against {b}");
    }
    let report = std::fs::read_to_string(std::path::Path::new(&out).join("identify.txt")).unwrap();
    assert!(report.contains("[csv, accelerance]"), "{report}");
    let (o, out) = run(&acc, &[], "acc-as-mobility");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let wrong = freqs_of(
        &std::fs::read_to_string(std::path::Path::new(&out).join("poles-identified.csv")).unwrap(),
    );
    assert!(
        wrong.len() != plain.len()
            || wrong
                .iter()
                .zip(&plain)
                .any(|(a, b)| (a / b - 1.0).abs() > 1e-4),
        "an accelerance read as mobility gave the same poles"
    );
    // Magnitudes without phase, and an accelerance holding 0 Hz alone,
    // are refused naming the file; --quantity with UFF files only too.
    let db = dir.path().join("db.csv");
    std::fs::write(&db, "freq_hz,mag_db\n100,-40\n101,-41\n102,-42\n").unwrap();
    let zero = dir.path().join("zero.csv");
    std::fs::write(&zero, "freq_hz,re,im\n0,1,0.5\n").unwrap();
    for (file, extra, want) in [
        (&db, vec![], "without `phase_deg`"),
        (
            &zero,
            vec!["--quantity", "accelerance"],
            "holds no frequency bin",
        ),
    ] {
        let f = file.display().to_string();
        let (o, out) = run(&[f.clone(), f.clone() + "x"][..1], &extra, "bad");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(
            !o.status.success() && e.contains(&f) && e.contains(want),
            "{e}"
        );
        assert!(!std::path::Path::new(&out).exists());
    }
    // --help names both ways of declaring the quantity.
    let h = String::from_utf8_lossy(&tiresweep(&["identify", "--help"]).stdout).to_string();
    assert!(
        h.contains("--quantity") && h.contains("numerator type"),
        "{h}"
    );
}
