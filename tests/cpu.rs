//! The vectorised CPU backend against the plain term-by-term sum.

use crate::common::{omega, rng};
use num_complex::Complex64;
use rand::Rng;
use tiresweep::modal::ModalSet;
use tiresweep::sweep::cpu;

/// A random modal set with complex residues, poles spread over 0..3 kHz
/// with loss factors 0.001..0.3.
pub fn random_set(seed: u64, n_modes: usize) -> ModalSet {
    let mut r = rng(seed);
    let mut set = ModalSet::with_capacity(n_modes);
    for _ in 0..n_modes {
        let w = omega(r.gen_range(1.0..3000.0));
        let eta = r.gen_range(0.001..0.3);
        set.push(
            Complex64::new(w * w, eta * w * w),
            Complex64::new(r.gen_range(-1.0..1.0), r.gen_range(-1.0..1.0)),
        );
    }
    set
}

#[test]
fn backend_equals_plain_sum_for_odd_sizes() {
    for (seed, n_modes, n_bins) in [
        (1, 1, 1),
        (2, 15, 3),
        (3, 17, 33),
        (4, 1023, 65),
        (5, 1025, 31),
        (6, 5000, 100),
    ] {
        let set = random_set(seed, n_modes);
        let omegas: Vec<f64> = (0..n_bins).map(|i| omega(3.7 * i as f64 + 0.1)).collect();
        let done = std::sync::atomic::AtomicU64::new(0);
        let y = cpu::evaluate(&set, &omegas, &|n| {
            done.fetch_add(n, std::sync::atomic::Ordering::Relaxed);
        });
        assert_eq!(
            done.into_inner(),
            n_bins as u64,
            "progress must count every bin"
        );
        for (w, y) in omegas.iter().zip(&y) {
            let plain = set.mobility(*w);
            let scale = set.abs_term_sum(*w);
            assert!(
                (y - plain).norm() <= 1e-14 * scale,
                "{n_modes} modes, ω = {w}: {y} vs {plain}"
            );
        }
    }
}

#[test]
fn zero_frequency_gives_zero_mobility() {
    let set = random_set(7, 100);
    let y = cpu::evaluate(&set, &[0.0], &|_| {});
    assert_eq!(y[0], Complex64::new(0.0, 0.0));
}
