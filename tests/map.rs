//! Maps and truncation studies against independent point-by-point sums.

use crate::common::{omega, rel};
use num_complex::Complex64;
use tiresweep::map::{self, LineSynth};
use tiresweep::model::plate::{self, Basis, PlateParams, PlatePoint, Truncation};
use tiresweep::model::ring::{self, PressureForm, RingParams, RingPoints};
use tiresweep::sweep::cpu::{self, CpuBackend};
use tiresweep::sweep::gpu::plan::{GroupPlan, Limits};
use tiresweep::sweep::gpu::twin::{self, SIZES_F32};
use tiresweep::sweep::Backend;
use tiresweep::truncation::{self, Grid};

fn lines(series: &map::CircSeries, nx: usize, omegas: &[f64]) -> Vec<Vec<Complex64>> {
    let sums = cpu::group_sums(&series.set, &series.offsets, omegas, &|_| {});
    let synth = LineSynth::new(nx).unwrap();
    let g = series.orders();
    omegas
        .iter()
        .enumerate()
        .map(|(b, &w)| synth.line(series, &sums[b * g..(b + 1) * g], w))
        .collect()
}

fn max_abs(v: &[Complex64]) -> f64 {
    v.iter().map(|z| z.norm()).fold(0.0, f64::max)
}

#[test]
fn line_map_at_the_drive_point_is_the_point_mobility() {
    let p = PlateParams::reference();
    let nx = 64;
    for (basis, j0) in [(Basis::Full, 0usize), (Basis::Full, 5), (Basis::Cos, 0)] {
        let drive = PlatePoint {
            x_m: j0 as f64 * p.lx_m / nx as f64,
            y_m: 0.3 * p.ly_m,
        };
        let t = Truncation {
            m_max: 120,
            n_max: 11,
        };
        let series = map::plate_series(&p, t, basis, drive, drive.y_m);
        let omegas: Vec<f64> = (1..50).map(|i| omega(40.0 * i as f64)).collect();
        let point = cpu::evaluate(
            &plate::modal_set(&p, t, basis, drive, drive),
            &omegas,
            &|_| {},
        );
        for (line, y) in lines(&series, nx, &omegas).iter().zip(&point) {
            assert!(
                rel(line[j0], *y) < 1e-12,
                "{basis:?} j0 = {j0}: {} vs {y}",
                line[j0]
            );
        }
    }
}

#[test]
fn line_map_equals_point_by_point_sums_even_when_orders_alias() {
    let p = PlateParams::reference();
    let drive = PlatePoint {
        x_m: 0.37,
        y_m: 0.25 * p.ly_m,
    };
    let y = 0.6 * p.ly_m;
    for (nx, m_max) in [(64, 20), (64, 150), (100, 49)] {
        let t = Truncation { m_max, n_max: 9 };
        let series = map::plate_series(&p, t, Basis::Full, drive, y);
        let omegas: Vec<f64> = [55.0, 140.0, 390.0, 875.0, 1900.0]
            .iter()
            .map(|&f| omega(f))
            .collect();
        let synth = LineSynth::new(nx).unwrap();
        let xs = synth.positions(p.lx_m);
        for (line, &w) in lines(&series, nx, &omegas).iter().zip(&omegas) {
            let scale = max_abs(line);
            for (x, v) in xs.iter().zip(line) {
                let naive =
                    map::naive_point(&p, t, Basis::Full, drive, PlatePoint { x_m: *x, y_m: y }, w);
                assert!(
                    (v - naive).norm() < 1e-10 * scale,
                    "nx {nx}, M {m_max}, x {x}: {v} vs {naive}"
                );
            }
        }
    }
}

#[test]
fn ring_line_map_equals_its_modal_sums() {
    let p = RingParams::reference();
    let drive = 1.5 * std::f64::consts::PI;
    let series = map::ring_series(&p, PressureForm::Prestress, 60, drive);
    let nx = 90;
    let omegas: Vec<f64> = [80.0, 150.0, 300.0, 1200.0]
        .iter()
        .map(|&f| omega(f))
        .collect();
    let synth = LineSynth::new(nx).unwrap();
    for (line, &w) in lines(&series, nx, &omegas).iter().zip(&omegas) {
        let scale = max_abs(line);
        for (theta, v) in synth.positions(2.0 * std::f64::consts::PI).iter().zip(line) {
            let pts = RingPoints {
                drive_rad: drive,
                resp_rad: *theta,
            };
            let naive = ring::modal_set(&p, PressureForm::Prestress, 60, pts).mobility(w);
            assert!(
                (v - naive).norm() < 1e-10 * scale,
                "θ = {theta}: {v} vs {naive}"
            );
        }
    }
}

#[test]
fn surface_equals_point_by_point_sums() {
    let p = PlateParams::reference();
    let t = Truncation {
        m_max: 40,
        n_max: 9,
    };
    for basis in [Basis::Full, Basis::Cos] {
        let drive = PlatePoint {
            x_m: 0.21,
            y_m: 0.3 * p.ly_m,
        };
        let synth = LineSynth::new(32).unwrap();
        let ys: Vec<f64> = (0..7).map(|l| p.ly_m * l as f64 / 6.0).collect();
        for f in [90.0, 410.0, 1500.0] {
            let w = omega(f);
            let s = map::surface(&p, t, basis, drive, &synth, &ys, w);
            let scale = max_abs(&s);
            for (l, &y) in ys.iter().enumerate() {
                for (j, &x) in synth.positions(p.lx_m).iter().enumerate() {
                    let naive =
                        map::naive_point(&p, t, basis, drive, PlatePoint { x_m: x, y_m: y }, w);
                    let v = s[l * 32 + j];
                    assert!(
                        (v - naive).norm() < 1e-10 * scale,
                        "{basis:?} f {f}, ({x}, {y}): {v} vs {naive}"
                    );
                }
            }
        }
    }
}

#[test]
fn one_mode_plate_transform_peaks_at_its_wavenumber() {
    let p = PlateParams::reference();
    let m0 = 5;
    let drive = PlatePoint {
        x_m: 0.4,
        y_m: 0.5 * p.ly_m,
    };
    let mut series = map::plate_series(
        &p,
        Truncation {
            m_max: 12,
            n_max: 1,
        },
        Basis::Full,
        drive,
        drive.y_m,
    );
    for m in (0..=12).filter(|&m| m != m0) {
        for r in series.offsets[m]..series.offsets[m + 1] {
            series.set.res_re[r] = 0.0;
        }
    }
    let nx = 128;
    let synth = LineSynth::new(nx).unwrap();
    let k = synth.wavenumbers(p.lx_m);
    let km = p.k_m(m0);
    for line in lines(&series, nx, &[omega(100.0), omega(226.0), omega(700.0)]) {
        let tr = synth.transform(&line);
        let (imax, _) = tr
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.norm().total_cmp(&b.1.norm()))
            .unwrap();
        assert!(
            (k[imax].abs() - km).abs() < 1e-9 * km,
            "peak at {} rad/m, mode at {km}",
            k[imax]
        );
        // Everything else is rounding.
        let second = tr
            .iter()
            .enumerate()
            .filter(|(i, _)| (k[*i].abs() - km).abs() > 1e-9)
            .map(|(_, v)| v.norm())
            .fold(0.0, f64::max);
        assert!(second < 1e-12 * tr[imax].norm());
    }
}

#[test]
fn one_pass_truncation_study_equals_direct_sweeps() {
    let p = PlateParams::reference();
    let drive = PlatePoint {
        x_m: 0.0,
        y_m: 0.25 * p.ly_m,
    };
    let resp = PlatePoint {
        x_m: 0.3,
        y_m: 0.5 * p.ly_m,
    };
    let grid = Grid::new(vec![0, 3, 10, 64, 200], vec![1, 2, 5, 13]).unwrap();
    let omegas: Vec<f64> = (0..64).map(|i| omega(5.0 + 31.0 * i as f64)).collect();
    let s = truncation::study(
        &mut CpuBackend,
        &p,
        &grid,
        Basis::Full,
        drive,
        resp,
        &omegas,
        &|_| {},
    )
    .unwrap();
    for (i, &m) in grid.ms.iter().enumerate() {
        for (j, &n) in grid.ns.iter().enumerate() {
            let set = plate::modal_set(
                &p,
                Truncation { m_max: m, n_max: n },
                Basis::Full,
                drive,
                resp,
            );
            let direct = cpu::evaluate(&set, &omegas, &|_| {});
            for ((a, b), w) in s.get(i, j).iter().zip(&direct).zip(&omegas) {
                assert!(
                    (a - b).norm() <= 1e-10 * set.abs_term_sum(*w).max(b.norm()),
                    "(M, N) = ({m}, {n}): {a} vs {b}"
                );
            }
        }
    }
}

#[test]
fn db_error_reads_levels_and_octaves() {
    let f: Vec<f64> = (0..=2000).map(|i| i as f64).collect();
    let y_ref: Vec<Complex64> = f.iter().map(|_| Complex64::new(1e-3, 0.0)).collect();
    // +1 dB in the 250 Hz octave (177 ≤ f < 354), exact elsewhere.
    let g = 10f64.powf(1.0 / 20.0);
    let y: Vec<Complex64> = f
        .iter()
        .zip(&y_ref)
        .map(|(f, r)| {
            if (177.0..354.0).contains(f) {
                r * g
            } else {
                *r
            }
        })
        .collect();
    let e = truncation::db_error(&f, &y, &y_ref);
    assert!((e.max_db - 1.0).abs() < 1e-12);
    let i250 = truncation::OCTAVES_HZ
        .iter()
        .position(|&c| c == 250.0)
        .unwrap();
    assert!(
        (e.octave_rms_db[i250] - 1.0).abs() < 1e-6,
        "{:?}",
        e.octave_rms_db
    );
    assert!(e.octave_rms_db[i250 + 1].abs() < 1e-12);
    let frac = (177..354).count() as f64 / 2000.0;
    assert!((e.rms_db - frac.sqrt()).abs() < 1e-9);
}

#[test]
fn group_sum_twin_matches_cpu_and_cuts_long_groups() {
    let p = PlateParams::reference();
    let drive = PlatePoint {
        x_m: 0.0,
        y_m: 0.3 * p.ly_m,
    };
    // Groups of 5 (m = 0..2999) and a grid whose segments exceed 4096 modes.
    let series = map::plate_series(
        &p,
        Truncation {
            m_max: 2999,
            n_max: 5,
        },
        Basis::Full,
        drive,
        0.5 * p.ly_m,
    );
    let long = vec![0, 10, 9000, series.set.len()];
    let omegas: Vec<f64> = (0..300).map(|i| omega(7.0 * i as f64 + 1.0)).collect();
    let tiny = Limits {
        max_binding: 64 * 1024,
        max_groups: 40,
    };
    assert!(
        GroupPlan::new(&long, omegas.len(), tiny, SIZES_F32)
            .pieces
            .len()
            > 3
    );
    for offsets in [&series.offsets, &long] {
        let reference = cpu::group_sums(&series.set, offsets, &omegas, &|_| {});
        let got = twin::group_sums_f32(&series.set, offsets, &omegas, tiny).unwrap();
        // Judge each group sum against the sum of its absolute terms.
        let g = offsets.len() - 1;
        for (b, &w) in omegas.iter().enumerate() {
            for k in 0..g {
                let sub = series.set.slice(offsets[k]..offsets[k + 1]);
                let scale = sub.abs_term_sum(w) / w.max(1e-300);
                let (a, r) = (got[b * g + k], reference[b * g + k]);
                assert!(
                    (a - r).norm() <= 2e-6 * scale + 1e-300,
                    "group {k}, bin {b}: {a} vs {r}"
                );
            }
        }
    }
}

#[test]
fn gpu_group_sums_and_maps_match_the_cpu() {
    crate::gpu::with_gpu("gpu_group_sums_and_maps_match_the_cpu", |ctx| {
        let p = PlateParams::reference();
        let drive = PlatePoint {
            x_m: 0.0,
            y_m: 0.25 * p.ly_m,
        };
        let series = map::plate_series(
            &p,
            Truncation {
                m_max: 1500,
                n_max: 30,
            },
            Basis::Full,
            drive,
            0.25 * p.ly_m,
        );
        let omegas: Vec<f64> = (0..700).map(|i| omega(3.0 * i as f64)).collect();
        let cpu_sums = cpu::group_sums(&series.set, &series.offsets, &omegas, &|_| {});
        let gpu_sums = ctx
            .group_sums(&series.set, &series.offsets, &omegas, &|_| {})
            .unwrap();
        let synth = LineSynth::new(256).unwrap();
        let g = series.orders();
        let mut worst: f64 = 0.0;
        for (b, &w) in omegas.iter().enumerate().skip(1) {
            let a = synth.line(&series, &cpu_sums[b * g..(b + 1) * g], w);
            let c = synth.line(&series, &gpu_sums[b * g..(b + 1) * g], w);
            let scale = max_abs(&a);
            worst = worst.max(
                a.iter()
                    .zip(&c)
                    .map(|(x, y)| (x - y).norm())
                    .fold(0.0, f64::max)
                    / scale,
            );
        }
        eprintln!("gpu line map vs cpu: worst |ΔY| / max|Y| = {worst:.3e}");
        assert!(worst < 5e-6, "{worst}");
        // Truncation study through the GPU backend.
        let grid = Grid::new(vec![10, 100, 1000], vec![3, 10]).unwrap();
        let mut gpu = tiresweep::sweep::gpu::GpuBackend::new(Default::default()).unwrap();
        let resp = drive;
        let s_gpu = truncation::study(
            &mut gpu,
            &p,
            &grid,
            Basis::Full,
            drive,
            resp,
            &omegas,
            &|_| {},
        )
        .unwrap();
        let s_cpu = truncation::study(
            &mut CpuBackend,
            &p,
            &grid,
            Basis::Full,
            drive,
            resp,
            &omegas,
            &|_| {},
        )
        .unwrap();
        for (a, b) in s_gpu.y.iter().zip(&s_cpu.y).filter(|(_, b)| b.norm() > 0.0) {
            assert!((a - b).norm() < 1e-5 * b.norm(), "{a} vs {b}");
        }
        let _ = gpu.describe();
    });
}

#[test]
fn static_residual_adds_the_left_out_flexibility() {
    let p = PlateParams::reference();
    let drive = PlatePoint {
        x_m: 0.0,
        y_m: 0.25 * p.ly_m,
    };
    let resp = PlatePoint {
        x_m: 0.2,
        y_m: 0.4 * p.ly_m,
    };
    let grid = Grid::new(vec![5, 40, 300], vec![2, 9, 30]).unwrap();
    let omegas: Vec<f64> = (0..40).map(|i| omega(10.0 + 50.0 * i as f64)).collect();
    let s = truncation::study(
        &mut CpuBackend,
        &p,
        &grid,
        Basis::Full,
        drive,
        resp,
        &omegas,
        &|_| {},
    )
    .unwrap();
    let big = plate::modal_set(
        &p,
        Truncation {
            m_max: 300,
            n_max: 30,
        },
        Basis::Full,
        drive,
        resp,
    );
    // The static flexibility the residual completes to: here that of the
    // largest truncation, so the residual is that of the modes left out of it.
    let big_static: Complex64 = (0..big.len()).map(|r| big.residue(r) / big.pole(r)).sum();
    for (i, &m) in grid.ms.iter().enumerate() {
        for (j, &n) in grid.ns.iter().enumerate() {
            // Σ R/Λ over the reference's modes with m' > M or n' > N, by index.
            let mut tail = Complex64::new(0.0, 0.0);
            for r in 0..big.len() {
                let (nn, mm) = (r / 301 + 1, r % 301);
                if mm > m || nn > n {
                    tail += big.residue(r) / big.pole(r);
                }
            }
            let set = plate::modal_set(
                &p,
                Truncation { m_max: m, n_max: n },
                Basis::Full,
                drive,
                resp,
            );
            let direct = cpu::evaluate(&set, &omegas, &|_| {});
            for ((a, d), &w) in s
                .residual_corrected(i, j, big_static, &omegas)
                .iter()
                .zip(&direct)
                .zip(&omegas)
            {
                let expect = d + Complex64::new(0.0, w) * tail;
                assert!(
                    (a - expect).norm() <= 1e-10 * big.abs_term_sum(w),
                    "(M, N) = ({m}, {n}): {a} vs {expect}"
                );
            }
        }
    }
    // The largest truncation then needs no residual.
    let last = s.residual_corrected(2, 2, big_static, &omegas);
    for ((a, b), &w) in last.iter().zip(s.get(2, 2)).zip(&omegas) {
        assert!((a - b).norm() <= 1e-12 * big.abs_term_sum(w));
    }
}
