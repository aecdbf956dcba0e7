//! Helpers shared by the test modules.

pub mod python;

use num_complex::Complex64;
use rand::rngs::StdRng;
use rand::{Rng, SeedableRng};
use tiresweep::model::plate::PlateParams;

/// Runs the built `tiresweep` with `args` and waits for it.
pub fn tiresweep(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_tiresweep"))
        .args(args)
        .output()
        .expect("run tiresweep")
}

/// A seeded generator.
pub fn rng(seed: u64) -> StdRng {
    StdRng::seed_from_u64(seed)
}

/// Random plate parameters around the reference tire (each within a
/// factor of ~3), loss factors 0.01..0.3.
pub fn random_plate(rng: &mut StdRng) -> PlateParams {
    let r = PlateParams::reference();
    let mut f = |x: f64| x * rng.gen_range(0.33..3.0);
    PlateParams {
        lx_m: f(r.lx_m),
        ly_m: f(r.ly_m),
        rho_h_kg_m2: f(r.rho_h_kg_m2),
        tx_n_m: f(r.tx_n_m),
        ty_n_m: f(r.ty_n_m),
        bx_nm: f(r.bx_nm),
        by_nm: f(r.by_nm),
        bxy_nm: f(r.bxy_nm),
        s_n_m3: f(r.s_n_m3),
        eta_tx: rng.gen_range(0.01..0.3),
        eta_ty: rng.gen_range(0.01..0.3),
        eta_bx: rng.gen_range(0.01..0.3),
        eta_by: rng.gen_range(0.01..0.3),
        eta_bxy: rng.gen_range(0.01..0.3),
        eta_s: rng.gen_range(0.01..0.3),
    }
}

/// `|a − b| / |b|`.
pub fn rel(a: Complex64, b: Complex64) -> f64 {
    (a - b).norm() / b.norm()
}

/// Angular frequency of `f_hz`.
pub fn omega(f_hz: f64) -> f64 {
    2.0 * std::f64::consts::PI * f_hz
}
