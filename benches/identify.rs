//! Modal identification at a tire lab's size: 36 response FRFs × 4000
//! bins, one reference, model orders 1..40 and the automatic orders
//! (PolyMAX, the stabilisation diagram, output-error refinement, LSFD,
//! orders); and a structure without angles measured with 3 accelerometers
//! at 79 hammer points (13 modes, 3,401 bins). Prints the time per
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

/// 3 responses × 79 references of 13 viscous modes in 10–180 Hz (two
/// pairs 0.5 % apart), 0.05 Hz bins, real shapes from a fixed sequence.
fn structure() -> FrfSet {
    let modes = [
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
    let freqs: Vec<f64> = (0..=3400).map(|k| 10.0 + 0.05 * k as f64).collect();
    let phi = |k: usize, r: usize| ((k * 79 + r) as f64 * 0.618_034).sin() / 10.0;
    let resp = [2usize, 40, 70];
    let mut data = Vec::with_capacity(3 * 79 * freqs.len());
    for &o in &resp {
        for r in 0..79 {
            for (b, &f) in freqs.iter().enumerate() {
                let iw = Complex64::new(0.0, 2.0 * PI * f);
                let y: Complex64 = modes
                    .iter()
                    .enumerate()
                    .map(|(k, &(fk, z)): (usize, &(f64, f64))| {
                        let wk = 2.0 * PI * fk;
                        let wd = wk * (1.0 - z * z).sqrt();
                        let s = Complex64::new(-z * wk, wd);
                        let a = phi(k, o) * phi(k, r) / Complex64::new(0.0, 2.0 * wd);
                        a / (iw - s) + a.conj() / (iw - s.conj())
                    })
                    .sum::<Complex64>()
                    * iw;
                let g = Complex64::new(
                    (b as f64 * 1.7 + r as f64).sin(),
                    (b as f64 * 2.3 + o as f64).cos(),
                ) * 0.007;
                data.push(y * (Complex64::ONE + g));
            }
        }
    }
    FrfSet::new(freqs, 3, 79, data).unwrap()
}

fn bench(c: &mut Criterion) {
    let (frf, angles) = frfs(36, 4000);
    let forty = Options {
        max_model_order: Some(40),
        ..Options::default()
    };
    let auto = Options::default();
    let spell = |s: &str| s.to_string();
    for (name, opts) in [("orders 1..40", &forty), ("automatic orders", &auto)] {
        let t = std::time::Instant::now();
        let id = identify::identify(&frf, Some(&angles), opts, &spell).unwrap();
        let s = t.elapsed().as_secs_f64();
        println!(
            "identify 36 FRFs x 4000 bins, {name} (1..{}): {:.2} s, {} modes, {:.3e} FRF bins/s",
            id.orders.len(),
            s,
            id.modes.len(),
            36.0 * 4000.0 / s
        );
    }
    let many = structure();
    let t = std::time::Instant::now();
    let id = identify::identify(&many, None, &auto, &spell).unwrap();
    let s = t.elapsed().as_secs_f64();
    println!(
        "identify 3 x 79 FRFs x 3401 bins, no angles, automatic orders (1..{}): {:.2} s, {} modes, {:.3e} FRF bins/s",
        id.orders.len(),
        s,
        id.modes.len(),
        237.0 * 3401.0 / s
    );
    let mut g = c.benchmark_group("identify");
    g.sample_size(10);
    g.bench_function("36x4000_orders40", |b| {
        b.iter(|| identify::identify(&frf, Some(&angles), &forty, &spell).unwrap())
    });
    g.finish();
}
criterion_group!(benches, bench);
criterion_main!(benches);
