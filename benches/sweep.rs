//! Throughput of the backends on the plate point mobility, in mode-bin
//! pairs per second, with the peak resident memory of the process.
//!
//! `cargo bench --bench sweep` (add `-- cpu`, `-- gpu`, `-- map`,
//! `-- truncation`, `-- exact`, `-- transient` or `-- fit` to filter).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use std::time::Duration;
use tiresweep::grid::{FreqGrid, Spacing};
use tiresweep::modal::ModalSet;
use tiresweep::model::plate::{self, Basis, PlateParams, PlatePoint, Truncation};
use tiresweep::sweep::cpu;

/// The two sizes of the issue: (m_max, n_max, bins) for about 1e4 modes ×
/// 4096 bins and 1e6 modes × 1024 bins.
const SIZES: [(usize, usize, usize); 2] = [(999, 10, 4096), (9_999, 100, 1024)];

fn problem(m_max: usize, n_max: usize, bins: usize) -> (ModalSet, Vec<f64>) {
    let p = PlateParams::reference();
    let c = PlatePoint {
        x_m: 0.0,
        y_m: p.ly_m / 2.0,
    };
    let set = plate::modal_set(&p, Truncation { m_max, n_max }, Basis::Full, c, c);
    let grid = FreqGrid::new(0.0, 2000.0, bins, Spacing::Linear).unwrap();
    (set, grid.omegas_rad_s())
}

/// Peak resident set size of this process (VmHWM), bytes.
fn peak_rss_bytes() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|v| v.parse::<u64>().ok())
        })
        .map_or(0, |kib| kib * 1024)
}

/// One benchmark timed by hand: `f` per iteration, `say(seconds per
/// iteration)` printing the throughput line.
fn timed(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
    f: &dyn Fn(),
    say: &dyn Fn(f64),
) {
    g.bench_function(name, |b| {
        b.iter_custom(|iters| {
            let t0 = std::time::Instant::now();
            for _ in 0..iters {
                f();
            }
            let el = t0.elapsed();
            say(el.as_secs_f64() / iters as f64);
            el
        })
    });
}

fn report(label: &str, pairs: f64, secs: f64) {
    println!(
        "{label}: {:.3e} mode-bin pairs/s ({:.1} ms per sweep), peak RSS {:.1} MiB",
        pairs / secs,
        secs * 1e3,
        peak_rss_bytes() as f64 / (1 << 20) as f64
    );
}

fn bench_cpu(c: &mut Criterion) {
    let mut g = c.benchmark_group("cpu");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(4))
        .warm_up_time(Duration::from_secs(1));
    for (m_max, n_max, bins) in SIZES {
        let (set, omegas) = problem(m_max, n_max, bins);
        let pairs = set.len() as f64 * bins as f64;
        g.throughput(Throughput::Elements(pairs as u64));
        let id = format!("{}modes_x_{}bins", set.len(), bins);
        g.bench_with_input(BenchmarkId::new("plate_f64", &id), &(), |b, _| {
            b.iter_custom(|iters| {
                let t0 = std::time::Instant::now();
                for _ in 0..iters {
                    std::hint::black_box(cpu::evaluate(&set, &omegas, &|_| {}));
                }
                let el = t0.elapsed();
                report(
                    &format!("cpu f64 {id}"),
                    pairs,
                    el.as_secs_f64() / iters as f64,
                );
                el
            })
        });
    }
    g.finish();
}

fn bench_gpu(c: &mut Criterion) {
    use tiresweep::sweep::gpu::{GpuContext, Options, Precision};
    let mut ctx = match GpuContext::new() {
        Ok(ctx) => ctx,
        Err(e) => {
            println!("gpu benchmarks skipped: {e}");
            return;
        }
    };
    println!(
        "gpu adapter: {} (timestamps: {}, f64: {})",
        ctx.describe(),
        ctx.has_timestamps(),
        ctx.has_f64()
    );
    let mut g = c.benchmark_group("gpu");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(5))
        .warm_up_time(Duration::from_secs(1));
    for (m_max, n_max, bins) in SIZES {
        let (set, omegas) = problem(m_max, n_max, bins);
        let pairs = set.len() as f64 * bins as f64;
        g.throughput(Throughput::Elements(pairs as u64));
        let id = format!("{}modes_x_{}bins", set.len(), bins);
        for (label, precision) in [("f32", Precision::F32), ("f64", Precision::F64)] {
            if precision == Precision::F64 && !ctx.has_f64() {
                continue;
            }
            let opts = Options {
                precision,
                ..Options::default()
            };
            g.bench_with_input(
                BenchmarkId::new(format!("plate_{label}_dispatch_readback"), &id),
                &(),
                |b, _| {
                    b.iter_custom(|iters| {
                        let t0 = std::time::Instant::now();
                        let mut inv = 0;
                        for _ in 0..iters {
                            let (y, t) = ctx.evaluate(&set, &omegas, opts, &|_| {}).unwrap();
                            inv = t.invocations;
                            std::hint::black_box(y);
                        }
                        let el = t0.elapsed();
                        report(
                            &format!("gpu {label} {id} dispatch+readback ({inv} invocations)"),
                            pairs,
                            el.as_secs_f64() / iters as f64,
                        );
                        el
                    })
                },
            );
            if ctx.has_timestamps() {
                // Dispatch alone: the GPU's own timestamps around the
                // kernels, summed over the iterations.
                let opts = Options {
                    timestamps: true,
                    ..opts
                };
                g.bench_with_input(
                    BenchmarkId::new(format!("plate_{label}_dispatch_alone"), &id),
                    &(),
                    |b, _| {
                        b.iter_custom(|iters| {
                            let mut kernel_s = 0.0;
                            for _ in 0..iters {
                                let (y, t) = ctx.evaluate(&set, &omegas, opts, &|_| {}).unwrap();
                                kernel_s += t.kernel_s.expect("timestamps were requested");
                                std::hint::black_box(y);
                            }
                            report(
                                &format!("gpu {label} {id} dispatch alone (timestamps)"),
                                pairs,
                                kernel_s / iters as f64,
                            );
                            Duration::from_secs_f64(kernel_s)
                        })
                    },
                );
            }
        }
        g.bench_with_input(
            BenchmarkId::new("plate_f32_naive_one_invocation_per_bin", &id),
            &(),
            |b, _| {
                b.iter_custom(|iters| {
                    let t0 = std::time::Instant::now();
                    for _ in 0..iters {
                        std::hint::black_box(ctx.evaluate_naive(&set, &omegas).unwrap());
                    }
                    let el = t0.elapsed();
                    report(
                        &format!("gpu naive baseline {id} (wrong past the loop cap on lavapipe)"),
                        pairs,
                        el.as_secs_f64() / iters as f64,
                    );
                    el
                })
            },
        );
    }
    g.finish();
}

/// Surface map at (Nx, Ny, M, N, bins) = (1024, 64, 1000, 50, 512): the
/// separable evaluation against the naive point-by-point one. The naive one
/// would take minutes for all 65,536 points, so it is timed on 64 points
/// and scaled by the point count (its cost is the same at every point).
fn bench_map(c: &mut Criterion) {
    use tiresweep::map::{self, LineSynth};
    let (nx, ny, m_max, n_max, bins) = (1024usize, 64usize, 1000usize, 50usize, 512usize);
    let p = PlateParams::reference();
    let t = Truncation { m_max, n_max };
    let drive = PlatePoint {
        x_m: 0.0,
        y_m: 0.25 * p.ly_m,
    };
    let omegas = FreqGrid::new(1.0, 2000.0, bins, Spacing::Linear)
        .unwrap()
        .omegas_rad_s();
    let synth = LineSynth::new(nx).unwrap();
    let ys: Vec<f64> = (0..ny)
        .map(|l| p.ly_m * l as f64 / (ny - 1) as f64)
        .collect();
    let xs = synth.positions(p.lx_m);
    let mut g = c.benchmark_group("map");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(10))
        .warm_up_time(Duration::from_secs(1));
    let mut structured_s = f64::NAN;
    g.bench_function("surface_structured_1024x64_M1000_N50_512bins", |b| {
        b.iter_custom(|iters| {
            let t0 = std::time::Instant::now();
            for _ in 0..iters {
                for &w in &omegas {
                    std::hint::black_box(map::surface(&p, t, Basis::Full, drive, &synth, &ys, w));
                }
            }
            let el = t0.elapsed();
            structured_s = el.as_secs_f64() / iters as f64;
            report(
                "map surface structured (pairs = points x modes x bins)",
                (nx * ny * (m_max + 1) * n_max * bins) as f64,
                structured_s,
            );
            el
        })
    });
    let sample_points = 64;
    let mut naive_s = f64::NAN;
    g.bench_function("surface_naive_64_points_of_65536", |b| {
        b.iter_custom(|iters| {
            let t0 = std::time::Instant::now();
            for _ in 0..iters {
                for k in 0..sample_points {
                    let pt = PlatePoint {
                        x_m: xs[(k * 97) % nx],
                        y_m: ys[(k * 13) % ny],
                    };
                    let set = plate::modal_set(&p, t, Basis::Full, drive, pt);
                    std::hint::black_box(cpu::evaluate(&set, &omegas, &|_| {}));
                }
            }
            let el = t0.elapsed();
            naive_s = el.as_secs_f64() / iters as f64 * (nx * ny) as f64 / sample_points as f64;
            report(
                "map surface naive, scaled to all points",
                (nx * ny * (m_max + 1) * n_max * bins) as f64,
                naive_s,
            );
            el
        })
    });
    g.finish();
    if !(structured_s.is_finite() && naive_s.is_finite()) {
        return;
    }
    println!(
        "map surface (1024, 64, 1000, 50, 512): structured {structured_s:.2} s, naive {naive_s:.1} s (scaled from {sample_points} points), ratio {:.0}x, peak RSS {:.1} MiB",
        naive_s / structured_s,
        peak_rss_bytes() as f64 / (1 << 20) as f64
    );
}

/// A 20 × 10 grid of truncations, one pass against 200 separate sweeps.
fn bench_truncation(c: &mut Criterion) {
    use tiresweep::sweep::cpu::CpuBackend;
    use tiresweep::truncation::{self, Grid};
    let p = PlateParams::reference();
    let centre = PlatePoint {
        x_m: 0.0,
        y_m: p.ly_m / 2.0,
    };
    let omegas = FreqGrid::new(0.0, 2000.0, 128, Spacing::Linear)
        .unwrap()
        .omegas_rad_s();
    let grid = Grid::new(
        (1..=20).map(|i| 200 * i).collect(),
        (1..=10).map(|j| 20 * j).collect(),
    )
    .unwrap();
    let mut g = c.benchmark_group("truncation");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(5))
        .warm_up_time(Duration::from_secs(1));
    let mut one = f64::NAN;
    g.bench_function("one_pass_20x10_grid_M4000_N200_128bins", |b| {
        b.iter_custom(|iters| {
            let t0 = std::time::Instant::now();
            for _ in 0..iters {
                std::hint::black_box(
                    truncation::study(
                        &mut CpuBackend,
                        &p,
                        &grid,
                        Basis::Full,
                        centre,
                        centre,
                        &omegas,
                        &|_| {},
                    )
                    .unwrap(),
                );
            }
            let el = t0.elapsed();
            one = el.as_secs_f64() / iters as f64;
            el
        })
    });
    let mut separate = f64::NAN;
    g.bench_function("separate_sweeps_200_truncations_128bins", |b| {
        b.iter_custom(|iters| {
            let t0 = std::time::Instant::now();
            for _ in 0..iters {
                for &m in &grid.ms {
                    for &n in &grid.ns {
                        let set = plate::modal_set(
                            &p,
                            Truncation { m_max: m, n_max: n },
                            Basis::Full,
                            centre,
                            centre,
                        );
                        std::hint::black_box(cpu::evaluate(&set, &omegas, &|_| {}));
                    }
                }
            }
            let el = t0.elapsed();
            separate = el.as_secs_f64() / iters as f64;
            el
        })
    });
    g.finish();
    if !(one.is_finite() && separate.is_finite()) {
        return;
    }
    println!(
        "truncation 20x10 grid (M = 200..4000, N = 20..200, 128 bins): one pass {:.3} s, 200 sweeps {:.3} s, ratio {:.1}x, peak RSS {:.1} MiB",
        one,
        separate,
        separate / one,
        peak_rss_bytes() as f64 / (1 << 20) as f64
    );
}

/// Exact sums (closed form in the circumferential order) against the
/// brute-force modal sum: the reference plate's 4096-bin point mobility,
/// exact in m with N = 200, against (M, N) = (4000, 200); the ring exact at
/// 4096 bins. Accuracy of both plate results against an N = 10⁵ closed form
/// on every 16th bin (the reference itself takes seconds). The closed forms
/// run on their vector path with the instruction set detected here (run
/// again with `TIRESWEEP_PORTABLE=1` for the portable one); the scalar form
/// and the converged transverse series (`--n-max inf`) beside them.
fn bench_exact(c: &mut Criterion) {
    use num_complex::Complex64;
    use tiresweep::model::exact;
    use tiresweep::model::ring::{PressureForm, RingParams, RingPoints};
    let p = PlateParams::reference();
    let pt = PlatePoint {
        x_m: 0.0,
        y_m: p.ly_m / 2.0,
    };
    let omegas = FreqGrid::new(0.0, 2000.0, 4096, Spacing::Linear)
        .unwrap()
        .omegas_rad_s();
    let exact_plate = |n: usize, w: &[f64]| {
        tiresweep::lanes::map_blocks(w, &|_| {}, |w| {
            exact::plate_mobilities_orders(&p, 1..=n, Basis::Full, pt, pt, w)
        })
        .unwrap()
    };
    let scalar_plate = |n: usize, w: &[f64]| {
        tiresweep::lanes::map_bins(w, &|_| {}, |w| {
            exact::plate_mobility(&p, n, Basis::Full, pt, pt, w)
        })
        .unwrap()
    };
    let mut g = c.benchmark_group("exact");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(4))
        .warm_up_time(Duration::from_secs(1));
    let mut t_exact = f64::NAN;
    g.bench_function("plate_exact_in_m_N200_4096bins", |b| {
        b.iter_custom(|iters| {
            let t0 = std::time::Instant::now();
            for _ in 0..iters {
                std::hint::black_box(exact_plate(200, &omegas));
            }
            let el = t0.elapsed();
            t_exact = el.as_secs_f64() / iters as f64;
            el
        })
    });
    let mut t_scalar = f64::NAN;
    g.bench_function("plate_exact_in_m_scalar_N200_4096bins", |b| {
        b.iter_custom(|iters| {
            let t0 = std::time::Instant::now();
            for _ in 0..iters {
                std::hint::black_box(scalar_plate(200, &omegas));
            }
            let el = t0.elapsed();
            t_scalar = el.as_secs_f64() / iters as f64;
            el
        })
    });
    let mut t_conv = f64::NAN;
    let conv = std::sync::Mutex::new(None);
    g.bench_function("plate_exact_in_m_and_n_tol1e-6_4096bins", |b| {
        b.iter_custom(|iters| {
            let t0 = std::time::Instant::now();
            for _ in 0..iters {
                let tails = exact::TailSums::new(&p, pt, pt);
                let out = tiresweep::lanes::map_blocks(&omegas, &|_| {}, |w| {
                    exact::plate_converged(&p, Basis::Full, pt, pt, w, 1e-6, &tails).map(
                        |(y, r)| {
                            if let Ok(mut c) = conv.lock() {
                                *c = Some(r);
                            }
                            y
                        },
                    )
                });
                std::hint::black_box(out.unwrap());
            }
            let el = t0.elapsed();
            t_conv = el.as_secs_f64() / iters as f64;
            el
        })
    });
    let mut t_brute = f64::NAN;
    g.bench_function("plate_brute_M4000_N200_4096bins", |b| {
        b.iter_custom(|iters| {
            let t0 = std::time::Instant::now();
            for _ in 0..iters {
                let set = plate::modal_set(
                    &p,
                    Truncation {
                        m_max: 4000,
                        n_max: 200,
                    },
                    Basis::Full,
                    pt,
                    pt,
                );
                std::hint::black_box(cpu::evaluate(&set, &omegas, &|_| {}));
            }
            let el = t0.elapsed();
            t_brute = el.as_secs_f64() / iters as f64;
            el
        })
    });
    let r = RingParams::reference();
    let rp = RingPoints {
        drive_rad: 1.5 * std::f64::consts::PI,
        resp_rad: 1.5 * std::f64::consts::PI,
    };
    let mut t_ring = f64::NAN;
    g.bench_function("ring_exact_in_n_4096bins", |b| {
        b.iter_custom(|iters| {
            let t0 = std::time::Instant::now();
            for _ in 0..iters {
                std::hint::black_box(
                    tiresweep::lanes::map_blocks(&omegas, &|_| {}, |w| {
                        exact::ring_mobilities(&r, PressureForm::Prestress, rp, w)
                    })
                    .unwrap(),
                );
            }
            let el = t0.elapsed();
            t_ring = el.as_secs_f64() / iters as f64;
            el
        })
    });
    g.finish();
    if !(t_exact.is_finite() && t_brute.is_finite()) {
        return;
    }
    let sub: Vec<f64> = omegas.iter().copied().skip(1).step_by(16).collect();
    let reference = exact_plate(100_000, &sub);
    let err = |y: &[Complex64]| {
        y.iter()
            .zip(&reference)
            .map(|(a, b)| (a - b).norm() / b.norm())
            .fold(0.0, f64::max)
    };
    let e_exact = err(&exact_plate(200, &sub));
    let e_exact_1e4 = err(&exact_plate(10_000, &sub));
    let set = plate::modal_set(
        &p,
        Truncation {
            m_max: 4000,
            n_max: 200,
        },
        Basis::Full,
        pt,
        pt,
    );
    let e_brute = err(&cpu::evaluate(&set, &sub, &|_| {}));
    println!(
        "exact plate N = 200: {:.2} ms, max rel error {:.2e}; brute (4000, 200): {:.1} ms, max rel error {:.2e}; time ratio {:.1}x; exact N = 1e4: max rel error {:.2e} (all against N = 1e5 exact, every 16th of 4096 bins); ring exact 4096 bins: {:.2} ms",
        t_exact * 1e3,
        e_exact,
        t_brute * 1e3,
        e_brute,
        t_brute / t_exact,
        e_exact_1e4,
        t_ring * 1e3
    );
    // The centre line's even orders vanish: 100 of the 200 are evaluated.
    let pairs = 100.0 * omegas.len() as f64;
    println!(
        "closed form, {} ({} threads): vector path {:.2} ms ({:.3e} order-bin pairs/s, {:.1} ns per pair and thread), scalar form {:.2} ms ({:.1}x slower); converged in n (tol 1e-6): {:.2} ms, {:?}",
        tiresweep::lanes::isa().name(),
        rayon::current_num_threads(),
        t_exact * 1e3,
        pairs / t_exact,
        t_exact / pairs * 1e9 * rayon::current_num_threads() as f64,
        t_scalar * 1e3,
        t_scalar / t_exact,
        t_conv * 1e3,
        conv.lock().ok().and_then(|c| *c)
    );
}

/// The time kernel at 1e5 modes × 1e5 samples (1e10 mode-sample pairs):
/// the f64 CPU reference and the f32 GPU kernel (any adapter), on a
/// seeded synthetic set of modes between 100 Hz and 20 kHz with damping
/// ratios 0.01 to 0.08, sampled at 100 kHz (1 s). Each criterion sample
/// is one full evaluation (`cargo bench --bench sweep -- transient`).
fn bench_transient(c: &mut Criterion) {
    use num_complex::Complex64;
    use rand::{Rng, SeedableRng};
    use tiresweep::model::transient::{TimeMode, TimeSet};
    use tiresweep::transient::{cpu::CpuTime, TimeBackend};
    let (n_modes, n_samples, dt) = (100_000usize, 100_000usize, 1e-5);
    let mut rng = rand::rngs::StdRng::seed_from_u64(7);
    let mut set = TimeSet::with_capacity(n_modes);
    for _ in 0..n_modes {
        let wn = 2.0 * std::f64::consts::PI * rng.gen_range(100.0..20_000.0);
        let zeta: f64 = rng.gen_range(0.01..0.08);
        set.push(TimeMode {
            s: Complex64::new(-zeta * wn, wn * (1.0 - zeta * zeta).sqrt()),
            a: Complex64::new(0.0, -1.0 / (2.0 * wn)),
        });
    }
    let pairs = n_modes as f64 * n_samples as f64;
    let id = "1e5modes_x_1e5samples";
    let mut g = c.benchmark_group("transient");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(1))
        .warm_up_time(Duration::from_millis(1));
    g.throughput(Throughput::Elements(pairs as u64));
    let run = |g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
               label: &str,
               backend: &mut dyn TimeBackend| {
        g.bench_with_input(BenchmarkId::new(label, id), &(), |b, _| {
            b.iter_custom(|iters| {
                let t0 = std::time::Instant::now();
                for _ in 0..iters {
                    std::hint::black_box(backend.decay_sums(&set, dt, n_samples, &|_| {}).unwrap());
                }
                let el = t0.elapsed();
                println!(
                    "transient {label} {id}: {:.3e} mode-sample pairs/s ({:.2} s per evaluation), peak RSS {:.1} MiB",
                    pairs * iters as f64 / el.as_secs_f64(),
                    el.as_secs_f64() / iters as f64,
                    peak_rss_bytes() as f64 / (1 << 20) as f64
                );
                el
            })
        });
    };
    run(&mut g, "cpu_f64", &mut CpuTime);
    match tiresweep::sweep::gpu::transient::open(true, u128::MAX) {
        // Criterion's ten samples would take a quarter of an hour on a
        // software adapter (lavapipe runs about 1e8 pairs/s): there, one
        // evaluation is timed instead.
        Ok(mut gpu) if gpu.is_software() => {
            println!(
                "transient gpu: {} (software: one evaluation)",
                gpu.describe()
            );
            let t0 = std::time::Instant::now();
            std::hint::black_box(gpu.decay_sums(&set, dt, n_samples, &|_| {}).unwrap());
            let secs = t0.elapsed().as_secs_f64();
            println!(
                "transient gpu_f32 {id}: {:.3e} mode-sample pairs/s ({secs:.2} s, one evaluation), peak RSS {:.1} MiB",
                pairs / secs,
                peak_rss_bytes() as f64 / (1 << 20) as f64
            );
        }
        Ok(mut gpu) => {
            println!("transient gpu: {}", gpu.describe());
            run(&mut g, "gpu_f32", &mut gpu);
        }
        Err(e) => println!("transient gpu benchmark skipped: {e}"),
    }
    g.finish();
}

/// Model updating with profile-likelihood intervals: a ring fit to a
/// seven-mode table (24 runs, then the seven profiles), criterion-timed with
/// and without profiles; and one plate FRF fit of 500 linear bins at
/// `y = l_y/4` (13 free parameters) with profiles, timed once (it takes tens
/// of seconds).
fn bench_fit(c: &mut Criterion) {
    use num_complex::Complex64;
    use rand::{Rng, SeedableRng};
    use std::f64::consts::PI;
    use tiresweep::fit::{self, FitSpec, FrfTarget, ModalTarget};
    use tiresweep::io::measured::MeasuredMode;
    use tiresweep::model::ring::{self, PressureForm, RingParams, RingPoints};
    use tiresweep::problem::{Model, Order, PlateProblem, RingProblem};
    let mut rng = rand::rngs::StdRng::seed_from_u64(3);
    let mut normal = move || -> f64 {
        let u1: f64 = rng.gen_range(f64::MIN_POSITIVE..1.0);
        let u2: f64 = rng.gen();
        (-2.0 * u1.ln()).sqrt() * (2.0 * PI * u2).cos()
    };
    let rp = RingParams::reference();
    let modes: Vec<MeasuredMode> = (1..=7)
        .map(|n| {
            let [flex, _] = ring::eigenpairs(&rp, PressureForm::Prestress, n);
            let (f, eta) = tiresweep::model::freq_and_loss(flex.eigenvalue);
            MeasuredMode {
                circ_order: n,
                trans_order: 1,
                freq_hz: f * (1.0 + 0.005 * normal()),
                loss_factor: eta + 0.003 * normal(),
                doublet: None,
                line: n + 1,
            }
        })
        .collect();
    let ring_model = Model::Ring(RingProblem {
        rotation: tiresweep::model::rolling::Rotation::REST,
        params: rp,
        form: PressureForm::Prestress,
        n_max: Order::Exact,
        points: RingPoints {
            drive_rad: 1.5 * PI,
            resp_rad: 1.5 * PI,
        },
    });
    let table = ModalTarget {
        modes,
        source: "bench".into(),
    };
    let mut g = c.benchmark_group("fit");
    g.sample_size(20)
        .measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(200));
    for profile in [false, true] {
        let mut spec = FitSpec::new(ring_model, Some(table.clone()), None);
        spec.profile = Some(profile);
        let label = if profile {
            "with_profiles"
        } else {
            "without_profiles"
        };
        let r = fit::fit(&spec, &|_| {}).unwrap();
        println!(
            "fit ring_table_7_modes {label}: {:.1} ms in all, profiles {} re-fits in {:.1} ms",
            1e3 * r.seconds,
            r.profile_fits,
            1e3 * r.profile_seconds
        );
        g.bench_with_input(
            BenchmarkId::new("ring_table_7_modes", label),
            &(),
            |b, _| b.iter(|| std::hint::black_box(fit::fit(&spec, &|_| {}).unwrap())),
        );
    }
    g.finish();

    // Only where the run's filter (if any) names this case.
    let wanted = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .all(|f| "fit/plate_frf_500_bins".contains(f.as_str()));
    if !wanted {
        return;
    }
    let mut pp = PlateParams::reference();
    pp.tx_n_m = 6e4;
    pp.s_n_m3 = 2.6e6;
    pp.by_nm = 66.0;
    pp.bx_nm = 9.0;
    pp.eta_s = 0.07;
    pp.eta_by = 0.1;
    let quarter = PlatePoint {
        x_m: 0.0,
        y_m: 0.25 * pp.ly_m,
    };
    let freqs: Vec<f64> = (0..500)
        .map(|i| 100.0 + 1100.0 * i as f64 / 499.0)
        .collect();
    let mobility = freqs
        .iter()
        .map(|f| {
            let y = tiresweep::model::exact::plate_mobility(
                &pp,
                400,
                Basis::Full,
                quarter,
                quarter,
                2.0 * PI * f,
            )
            .unwrap();
            y * Complex64::new(0.02 * normal(), 0.02 * normal()).exp()
        })
        .collect();
    let plate_model = Model::Plate(PlateProblem {
        rotation: tiresweep::model::rolling::Rotation::REST,
        params: PlateParams::reference(),
        m_max: Order::Exact,
        n_max: 40,
        n_tol: None,
        basis: Basis::Full,
        drive: quarter,
        resp: quarter,
    });
    let frf = FrfTarget {
        freqs_hz: freqs,
        mobility,
        keep: None,
        band_hz: None,
        source: "bench".into(),
    };
    let mut spec = FitSpec::new(plate_model, None, Some(frf));
    spec.profile = Some(true);
    let r = fit::fit(&spec, &|_| {}).unwrap();
    println!(
        "fit plate_frf_500_bins with_profiles (one evaluation): {:.1} s in all, profiles {} re-fits in {:.1} s, peak RSS {:.1} MiB",
        r.seconds,
        r.profile_fits,
        r.profile_seconds,
        peak_rss_bytes() as f64 / (1 << 20) as f64
    );
}

/// The rolling tire at 100 km/h against the same plate at rest, one run:
/// the at-rest modal set (1000 × 40, CPU f64), the truncated signed sum
/// at speed (the closed form less its tails, `Problem`'s path), the same
/// term by term, and the closed form in m at rest and at speed, 2001 bins.
fn bench_rolling(c: &mut Criterion) {
    use tiresweep::model::rolling::{self, PlateRollingSet, Rotation};
    let p = PlateParams::reference();
    let centre = PlatePoint {
        x_m: 0.0,
        y_m: p.ly_m / 2.0,
    };
    let rot = Rotation::from_speed(100.0, p.radius_m(), 1.0);
    let (m_max, n_max, bins) = (1000, 40, 2001);
    let (set, omegas) = problem(m_max, n_max, bins);
    let signed = PlateRollingSet::new(&p, m_max, n_max, centre, centre, rot);
    // The closed form's fallback for bins it cannot take (none here).
    let fallback = std::sync::OnceLock::new();
    let rest_pairs = set.len() as f64 * bins as f64;
    let speed_pairs = signed.len() as f64 * bins as f64;
    let mut g = c.benchmark_group("rolling");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(4))
        .warm_up_time(Duration::from_secs(1));
    // `pairs`: the terms times the bins of a truncation; a closed form
    // has none, and prints its time per sweep.
    let mut case = |name: &str, pairs: Option<f64>, f: &dyn Fn()| {
        timed(&mut g, name, f, &|secs| match pairs {
            Some(pairs) => report(&format!("rolling {name}"), pairs, secs),
            None => println!(
                "rolling {name}: {:.1} ms per sweep of {bins} bins, peak RSS {:.1} MiB",
                secs * 1e3,
                peak_rss_bytes() as f64 / (1 << 20) as f64
            ),
        });
    };
    case("rest_modal_set_1000x40", Some(rest_pairs), &|| {
        std::hint::black_box(cpu::evaluate(&set, &omegas, &|_| {}));
    });
    case(
        "speed100_truncated_closed_form_less_tails",
        Some(speed_pairs),
        &|| {
            std::hint::black_box(
                tiresweep::lanes::map_blocks(&omegas, &|_| {}, |ws| {
                    rolling::plate_mobilities_truncated(
                        &p, m_max, n_max, centre, centre, rot, ws, &fallback,
                    )
                })
                .unwrap(),
            );
        },
    );
    case(
        "speed100_truncated_term_by_term",
        Some(speed_pairs),
        &|| {
            std::hint::black_box(
                tiresweep::lanes::map_blocks(&omegas, &|_| {}, |ws| Ok(signed.evaluate(ws)))
                    .unwrap(),
            );
        },
    );
    case("rest_exact_in_m", None, &|| {
        std::hint::black_box(
            tiresweep::lanes::map_blocks(&omegas, &|_| {}, |ws| {
                tiresweep::model::exact::plate_mobilities_orders(
                    &p,
                    1..=n_max,
                    Basis::Full,
                    centre,
                    centre,
                    ws,
                )
            })
            .unwrap(),
        );
    });
    case("speed100_exact_in_m", None, &|| {
        std::hint::black_box(
            tiresweep::lanes::map_blocks(&omegas, &|_| {}, |ws| {
                rolling::plate_mobilities_exact(&p, n_max, centre, centre, rot, ws)
            })
            .unwrap(),
        );
    });
    g.finish();
}

/// The loaded tire (docs/model.md §10): the loaded FRF of the plate on its
/// 10 × 8 patch (truncated and exact in m, at rest and at 100 km/h) and
/// the contact Green's functions (80 × 80 cells, 2048 bins, exact in m).
/// Throughput: cell-pair-bins per second (the receptances the coupling
/// takes, `(P + 1)²` per bin for the FRF, `P²` for the Green's functions).
fn bench_loaded(c: &mut Criterion) {
    use tiresweep::loaded::Loaded;
    use tiresweep::model::contact::ContactParams;
    use tiresweep::model::rolling::Rotation;
    use tiresweep::problem::{Model, Order, PlateProblem};
    let p = PlateParams::reference();
    // The loaded default drive, 139° round from the patch centre.
    let x = 139.0 * p.lx_m / 360.0;
    let at = PlatePoint {
        x_m: x,
        y_m: p.ly_m / 2.0,
    };
    let model = |m_max: Order, rot: Rotation| {
        Model::Plate(PlateProblem {
            params: p,
            m_max,
            n_max: 40,
            n_tol: None,
            basis: Basis::Full,
            drive: at,
            resp: at,
            rotation: rot,
        })
    };
    let contact = ContactParams {
        loaded: true,
        ..ContactParams::default()
    };
    let frf = FreqGrid::new(0.0, 2000.0, 2001, Spacing::Linear)
        .unwrap()
        .omegas_rad_s();
    let green = FreqGrid::new(0.0, 2000.0, 2048, Spacing::Linear)
        .unwrap()
        .omegas_rad_s();
    let rot = Rotation::from_speed(100.0, p.radius_m(), 1.0);
    let cells = 80.0;
    let mut g = c.benchmark_group("loaded");
    g.sample_size(10)
        .measurement_time(Duration::from_secs(6))
        .warm_up_time(Duration::from_secs(1));
    let times = std::cell::RefCell::new(std::collections::HashMap::<String, f64>::new());
    let mut case = |name: &str, pairs: f64, f: &dyn Fn()| {
        timed(&mut g, name, f, &|secs| {
            times.borrow_mut().insert(name.to_string(), secs);
            println!(
                "loaded {name}: {:.3e} cell-pair-bins/s ({:.1} ms), peak RSS {:.1} MiB",
                pairs / secs,
                secs * 1e3,
                peak_rss_bytes() as f64 / (1 << 20) as f64
            )
        });
    };
    let frf_pairs = (cells + 1.0) * (cells + 1.0) * frf.len() as f64;
    for (name, m) in [
        (
            "frf_truncated_1000x40",
            model(Order::Finite(1000), Rotation::REST),
        ),
        (
            "frf_speed100_truncated_1000x40",
            model(Order::Finite(1000), rot),
        ),
        ("frf_exact_in_m", model(Order::Exact, Rotation::REST)),
        ("frf_speed100_exact_in_m", model(Order::Exact, rot)),
    ] {
        let l = Loaded::new(m, contact).unwrap();
        case(name, frf_pairs, &|| {
            std::hint::black_box(l.mobilities(&frf, &|_| {}).unwrap());
        });
    }
    // The command's default truncation at speed against at rest, measured
    // in this one run (the target: within 2×).
    {
        let t = times.borrow();
        if let (Some(rest), Some(speed)) = (
            t.get("frf_truncated_1000x40"),
            t.get("frf_speed100_truncated_1000x40"),
        ) {
            println!(
                "loaded: at 100 km/h {:.1} ms against {:.1} ms at rest (m = 0..1000, n = 1..40, 2001 bins): {:.2}x",
                speed * 1e3,
                rest * 1e3,
                speed / rest
            );
        }
    }
    let l = Loaded::patch_only(model(Order::Exact, Rotation::REST), contact).unwrap();
    case(
        "green_10x8_2048_bins_exact_in_m",
        cells * cells * green.len() as f64,
        &|| {
            std::hint::black_box(l.green(&green, &|_| {}).unwrap());
        },
    );
    g.finish();
}

criterion_group!(
    benches,
    bench_fit,
    bench_cpu,
    bench_gpu,
    bench_map,
    bench_truncation,
    bench_exact,
    bench_rolling,
    bench_loaded,
    bench_transient
);
criterion_main!(benches);
