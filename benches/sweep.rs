//! Throughput of the backends on the plate point mobility, in mode-bin
//! pairs per second, with the peak resident memory of the process.
//!
//! `cargo bench --bench sweep` (add `-- cpu` or `-- gpu` to filter).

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
                let opts = Options {
                    timestamps: true,
                    ..opts
                };
                let (_, t) = ctx.evaluate(&set, &omegas, opts, &|_| {}).unwrap();
                if let Some(k) = t.kernel_s {
                    report(
                        &format!("gpu {label} {id} dispatch alone (timestamps)"),
                        pairs,
                        k,
                    );
                }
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

criterion_group!(benches, bench_cpu, bench_gpu);
criterion_main!(benches);
