//! Modal identification at a tire lab's size: 36 response FRFs × 4000
//! bins, one reference, model orders 1..40 (PolyMAX, the stabilisation
//! diagram, output-error refinement, LSFD, orders). Prints the time per
//! identification and the FRF bins per second.

use criterion::{criterion_group, criterion_main, Criterion};
use num_complex::Complex64;
use std::f64::consts::PI;
use tiresweep::identify::{self, FrfSet, Options};
use tiresweep::model::ring::{PressureForm, RingParams, RingPoints};
use tiresweep::problem::{Model, Order, RingProblem};

fn frfs(n_resp: usize, bins: usize) -> (FrfSet, Vec<f64>) {
    let freqs: Vec<f64> = (0..bins)
        .map(|k| 100.0 + 330.0 * k as f64 / (bins - 1) as f64)
        .collect();
    let angles: Vec<f64> = (0..n_resp)
        .map(|j| 360.0 * j as f64 / n_resp as f64)
        .collect();
    let mut data = Vec::with_capacity(n_resp * bins);
    for &a in &angles {
        let m = Model::Ring(RingProblem {
            rotation: tiresweep::model::rolling::Rotation::REST,
            params: RingParams::reference(),
            form: PressureForm::Prestress,
            n_max: Order::Exact,
            points: RingPoints {
                drive_rad: 1.5 * PI,
                resp_rad: a.to_radians(),
            },
        });
        for (k, &f) in freqs.iter().enumerate() {
            // 1 % deterministic complex ripple in place of noise.
            let g = Complex64::new((k as f64 * 1.7 + a).sin(), (k as f64 * 2.3 + a).cos()) * 0.007;
            data.push(m.exact_mobility(2.0 * PI * f).unwrap() * (Complex64::ONE + g));
        }
    }
    (FrfSet::new(freqs, n_resp, 1, data).unwrap(), angles)
}

fn bench(c: &mut Criterion) {
    let (frf, angles) = frfs(36, 4000);
    let opts = Options::default();
    let spell = |s: &str| s.to_string();
    let t = std::time::Instant::now();
    let id = identify::identify(&frf, &angles, &opts, &spell).unwrap();
    let s = t.elapsed().as_secs_f64();
    println!(
        "identify 36 FRFs x 4000 bins, orders 1..40: {:.2} s, {} modes, {:.3e} FRF bins/s",
        s,
        id.modes.len(),
        36.0 * 4000.0 / s
    );
    let mut g = c.benchmark_group("identify");
    g.sample_size(10);
    g.bench_function("36x4000_orders40", |b| {
        b.iter(|| identify::identify(&frf, &angles, &opts, &spell).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
