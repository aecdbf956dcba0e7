//! The rolling tire (docs/model.md §9): both models turning at `Ω`, seen
//! from the ground, where a fixed force and a fixed sensor make the
//! response stationary.
//!
//! A ground harmonic `e^{iωt} e^{inφ}` is, on the material, the rotating-
//! frame harmonic of frequency `ω' = ω + nΩ`. Each signed order is its own
//! problem; hysteretic loss belongs to the material, so every loss factor
//! takes the sign of `ω'` ([`signed_loss`]). The centrifugal load is carried
//! by a rise of the hoop tension, `N_c = χ ρh a² Ω²`, which enters as the
//! ring's prestress pattern `χ ρh Ω² P_n`.
//!
//! Ring, per signed n (`w = W e^{inθ}`, `v = −iV e^{inθ}`, so that `S_12`
//! is odd in n):
//!
//! ```text
//! A_n(ω) = S_n(ω') + χ ρh Ω² P_n − ρh (ω'² + Ω²) I − 2 ρh Ω ω' J
//! P_n = [[n² + 1, 2n], [2n, n² + 1]],  J = [[0, 1], [1, 0]]
//! Y(φ; φ*; ω) = (iω / 2πab) Σ_{n∈Z} [A_n(ω)⁻¹]_11 e^{in(φ − φ*)}
//! ```
//!
//! Plate (full basis), per signed m and n ≥ 1:
//!
//! ```text
//! D_mn(ω) = ρh Λ_mn(ω') + χ ρh Ω² (m² + 1) − ρh (ω'² + Ω²),  ω' = ω + mΩ
//! Y = (2iω / (l_x l_y)) Σ_{m∈Z} Σ_{n≥1} e^{ik_m(x − x0)} sin(k_n y) sin(k_n y0) / D_mn(ω)
//! ```
//!
//! This module is the direct (truncated) evaluation, the natural
//! frequencies at speed and the critical speed: the reference every faster
//! path is held to. At `Ω = 0` each sum folds into the at-rest model's.

use super::plate::{PlateParams, PlatePoint};
use super::ring::{self, PressureForm, RingParams, RingPoints};
use nalgebra::{Matrix4, Schur};

mod direct;
mod exact;
mod lerch;

pub use direct::{PlateRollingSet, RingRollingSet};
pub use exact::{
    plate_mobilities_exact, plate_mobilities_truncated, plate_mobility_exact, plate_order_sums,
    ring_mobilities_exact, ring_mobility_exact, ring_receptances_exact, Weight, BACKWARD_TERMS,
};
pub use lerch::HalfSum;
use num_complex::Complex64;
use std::f64::consts::PI;

type C = Complex64;

/// Which reading a mobility of the turning tire is, at a point fixed in
/// the ground frame (docs/model.md §9). At rest the two are one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Sensor {
    /// `iω` times the displacement at the ground-fixed point: a
    /// displacement probe (differentiated), and the normal velocity the
    /// air sees.
    #[default]
    Fixed,
    /// The material velocity of whatever material is at the ground-fixed
    /// point, `i(ω + nΩ)` times the displacement per harmonic (to first
    /// order): a radially aimed laser vibrometer.
    Material,
}

impl Sensor {
    /// `fixed` or `material`.
    pub fn name(self) -> &'static str {
        match self {
            Sensor::Fixed => "fixed",
            Sensor::Material => "material",
        }
    }

    /// The reading in words, for metadata.
    pub fn words(self) -> &'static str {
        match self {
            Sensor::Fixed => "sensor fixed: i omega times the displacement at the ground-fixed point (a displacement probe; the normal velocity the air sees)",
            Sensor::Material => "sensor material: the material velocity at the ground-fixed point, i (omega + n Omega) times the displacement per harmonic n (a radially aimed laser vibrometer)",
        }
    }
}

/// The rotation of the tire: its angular speed, the share of the
/// centrifugal load its hoop tension carries, and which reading its
/// mobilities give.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rotation {
    /// `Ω`, rad/s; positive turns the tire in the direction of increasing
    /// ground angle φ (and plate x).
    pub omega_rad_s: f64,
    /// `χ`, the hoop-tension fraction: 1 for the classical rotating ring.
    pub hoop_fraction: f64,
    /// The reading of the mobilities at speed.
    pub sensor: Sensor,
}

impl Rotation {
    /// At rest.
    pub const REST: Rotation = Rotation {
        omega_rad_s: 0.0,
        hoop_fraction: 1.0,
        sensor: Sensor::Fixed,
    };

    /// This rotation read by `sensor`.
    pub fn with_sensor(self, sensor: Sensor) -> Self {
        Self { sensor, ..self }
    }

    /// The factor `c` of the convective term of the reading: a mobility is
    /// `i (ω S₀ + c S₁)` with `S₀ = Σ G_n e^{inψ}` and `S₁ = Σ n G_n
    /// e^{inψ}`; `c = Ω` for the material velocity, 0 for the fixed point.
    pub fn convective(&self) -> f64 {
        match self.sensor {
            Sensor::Fixed => 0.0,
            Sensor::Material => self.omega_rad_s,
        }
    }

    /// The mobility `i (ω S₀ + c S₁)` of the sums `S₀` and `S₁` of
    /// [`Rotation::convective`].
    pub fn reading(&self, omega_rad_s: f64, s0: C, s1: C) -> C {
        C::new(0.0, 1.0) * (s0 * omega_rad_s + s1 * self.convective())
    }

    /// A road speed in km/h on a belt of radius `radius_m`: `Ω = V / a`.
    pub fn from_speed(speed_km_h: f64, radius_m: f64, hoop_fraction: f64) -> Self {
        Rotation {
            omega_rad_s: speed_km_h / 3.6 / radius_m,
            hoop_fraction,
            sensor: Sensor::Fixed,
        }
    }
}

/// The largest road speed a turning tire is summed at, km/h (either
/// direction): twice the rating of the fastest road tires (about 500 km/h),
/// a bound on every speed given, so that no sum runs at a rim speed no tire
/// reaches (at 10¹⁶⁰ km/h and beyond, the terms overflow or the loops over
/// signed orders never end).
pub const MAX_SPEED_KM_H: f64 = 1000.0;

/// The road speed, km/h, of an angular speed `omega_rad_s` on a belt of
/// radius `radius_m` (the inverse of [`Rotation::from_speed`]).
pub fn km_h(omega_rad_s: f64, radius_m: f64) -> f64 {
    omega_rad_s * radius_m * 3.6
}

/// The ring's static-equilibrium hoop fraction `χ = (K/a²) / (K/a² + k_r)`:
/// the share of the centrifugal load the belt's tension carries when the
/// sidewalls' radial springs take the rest.
pub fn ring_static_hoop_fraction(p: &RingParams) -> f64 {
    let k = p.k_n_m / (p.a_m * p.a_m);
    k / (k + p.kr_n_m3)
}

/// A damped quantity with its loss signed by the rotating-frame frequency
/// `w_rot` (rad/s): as it is for `w_rot > 0`, conjugated for `w_rot < 0`,
/// without loss at `w_rot = 0`. Every stiffness here is real-linear in the
/// loss factors, so conjugation flips each of them.
pub fn signed_loss(x: C, w_rot: f64) -> C {
    if w_rot > 0.0 {
        x
    } else if w_rot < 0.0 {
        x.conj()
    } else {
        C::new(x.re, 0.0)
    }
}

/// Which way a ground-frame wave travels against the material.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// Travels with the rotation: `n Ω < 0` for the harmonic
    /// `e^{i(ωt + nφ)}`; the higher ground frequency of a pair.
    Forward,
    /// Travels against the rotation: `n Ω > 0`; the lower one.
    Backward,
    /// `n = 0` or `Ω = 0`.
    Standing,
}

impl Direction {
    /// The direction of the signed order `n` at speed `omega_rad_s`.
    pub fn of(n: i64, omega_rad_s: f64) -> Self {
        let s = n as f64 * omega_rad_s;
        if s > 0.0 {
            Direction::Backward
        } else if s < 0.0 {
            Direction::Forward
        } else {
            Direction::Standing
        }
    }

    /// Name used in tables.
    pub fn name(self) -> &'static str {
        match self {
            Direction::Forward => "forward",
            Direction::Backward => "backward",
            Direction::Standing => "standing",
        }
    }
}

/// One natural frequency of the turning tire.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RollingMode {
    /// The signed order (ring: n, plate: m) of the harmonic `e^{inφ}`.
    pub order: i64,
    /// Lower (0) or upper (1) branch of the ring's order; 0 for the plate.
    pub branch: usize,
    /// `ω_g = λ − nΩ`, the complex ground-frame frequency, rad/s.
    pub ground: C,
    /// `λ`, the complex rotating-frame frequency, rad/s.
    pub rotating: C,
    /// Forward, backward or standing.
    pub direction: Direction,
}

impl RollingMode {
    /// Ground-frame natural frequency `√(Re ω_g²) / 2π`, Hz.
    pub fn ground_hz(&self) -> f64 {
        (self.ground * self.ground).re.max(0.0).sqrt() / (2.0 * PI)
    }

    /// Ground-frame loss factor `Im ω_g² / Re ω_g²`.
    pub fn loss_factor(&self) -> f64 {
        let g2 = self.ground * self.ground;
        if g2.re != 0.0 {
            g2.im / g2.re
        } else {
            0.0
        }
    }

    /// Rotating-frame natural frequency `|Re λ| / 2π`, Hz.
    pub fn rotating_hz(&self) -> f64 {
        self.rotating.re.abs() / (2.0 * PI)
    }
}

// ---------------------------------------------------------------------------
// Ring

/// The stiffness terms of the signed order n with the loss of `ω' > 0`:
/// `[S_11, S_12, S_22, k]` (`S_12` odd in n, `k = K*/a²` the membrane
/// term), N/m³. [`signed_terms`] gives them for any loss sign.
pub fn ring_terms(p: &RingParams, form: PressureForm, n: i64) -> [C; 4] {
    let [s11, s12, s22] = ring::stiffness(p, form, n.unsigned_abs() as usize);
    let sign = if n < 0 { -1.0 } else { 1.0 };
    [s11, s12 * sign, s22, p.terms().1]
}

/// `terms` with their loss signed by `loss` ([`signed_loss`]).
pub fn signed_terms(terms: &[C; 4], loss: f64) -> [C; 4] {
    terms.map(|x| signed_loss(x, loss))
}

/// `det A_n` for a rotating-frame frequency `lambda` (complex: a root
/// search), from the stiffness terms `st` of [`ring_terms`] with their
/// loss already signed, and its derivative in `lambda`. The membrane
/// stiffness `k` enters `A_n` as `k [[1, n], [n, n²]]`, a matrix of rank
/// one, so `det A_n = k B + det A'_n` with `A'_n` the matrix without `k`
/// and `B = A'_22 + n² A'_11 − 2n A'_12`: no `k²` appears, and an
/// extensible ring as stiff as `K = 10¹³` keeps its flexural root to full
/// precision. Also returns `A_22`.
pub fn ring_det_terms(st: &[C; 4], n: i64, rho: f64, rot: Rotation, lambda: C) -> (C, C, C) {
    let [s11, s12, s22, k] = *st;
    let nf = n as f64;
    let om = rot.omega_rad_s;
    let chi = rot.hoop_fraction;
    let q = lambda * lambda + om * om;
    let cent = chi * rho * om * om;
    let a11 = s11 - k + cent * (nf * nf + 1.0) - q * rho;
    let a22 = s22 - k * (nf * nf) + cent * (nf * nf + 1.0) - q * rho;
    let a12 = s12 - k * nf + cent * (2.0 * nf) - lambda * (2.0 * rho * om);
    let b = a22 + a11 * (nf * nf) - a12 * (2.0 * nf);
    let det = k * b + a11 * a22 - a12 * a12;
    // d/dλ: A'_11 and A'_22 change by −2ρhλ, A'_12 by −2ρhΩ.
    let d11 = lambda * (-2.0 * rho);
    let d12 = C::new(-2.0 * rho * om, 0.0);
    let db = d11 + d11 * (nf * nf) - d12 * (2.0 * nf);
    let ddet = k * db + d11 * a22 + a11 * d11 - a12 * d12 * 2.0;
    (det, ddet, a22 + k * (nf * nf))
}

/// [`ring_det_terms`] of the ring's order n, the loss signed by `w_rot`.
fn ring_det(
    p: &RingParams,
    form: PressureForm,
    n: i64,
    rot: Rotation,
    lambda: C,
    w_rot: f64,
) -> (C, C) {
    let st = signed_terms(&ring_terms(p, form, n), w_rot);
    let (det, ddet, _) = ring_det_terms(&st, n, p.rho_h_kg_m2, rot, lambda);
    (det, ddet)
}

/// `[A_n(ω)⁻¹]_11` of the signed order n at ground frequency `omega_rad_s`,
/// m³/N: `A_22 / det A_n`.
pub fn ring_g(p: &RingParams, form: PressureForm, n: i64, rot: Rotation, omega_rad_s: f64) -> C {
    let w_rot = omega_rad_s + n as f64 * rot.omega_rad_s;
    ring_g_loss(p, form, n, rot, omega_rad_s, w_rot)
}

/// [`ring_g`] with the loss signed by `loss` instead of by `ω'` (the
/// correction of the exact sum, and the power without the sign).
pub(crate) fn ring_g_loss(
    p: &RingParams,
    form: PressureForm,
    n: i64,
    rot: Rotation,
    omega_rad_s: f64,
    loss: f64,
) -> C {
    let w_rot = omega_rad_s + n as f64 * rot.omega_rad_s;
    let st = signed_terms(&ring_terms(p, form, n), loss);
    let (det, _, a22) = ring_det_terms(&st, n, p.rho_h_kg_m2, rot, C::new(w_rot, 0.0));
    a22 / det
}

/// The ring's ground-frame radial mobility, m/(N s), summed directly over
/// the signed orders `−n_max..=n_max`: the velocity a sensor fixed at the
/// ground angle `pts.resp_rad` sees under a force fixed at
/// `pts.drive_rad`.
pub fn ring_mobility(
    p: &RingParams,
    form: PressureForm,
    n_max: usize,
    pts: RingPoints,
    rot: Rotation,
    omega_rad_s: f64,
) -> C {
    let psi = pts.resp_rad - pts.drive_rad;
    let n_max = n_max as i64;
    let (mut s0, mut s1) = (C::new(0.0, 0.0), C::new(0.0, 0.0));
    for n in -n_max..=n_max {
        let t = ring_g(p, form, n, rot, omega_rad_s) * C::from_polar(1.0, n as f64 * psi);
        s0 += t;
        s1 += t * n as f64;
    }
    rot.reading(omega_rad_s, s0, s1) / (2.0 * PI * p.a_m * p.b_m)
}

/// The power a unit force fixed at the drive point puts into harmonic n of
/// the ring (per unit force amplitude squared, W/N², up to the common
/// factor `1 / (4π a b)`): `Re[i ω' G_n]`, the material velocity under the
/// force times the force. With the loss signed by `ω'` it is `≥ 0` for every
/// harmonic; `signed = false` uses the loss of `ω' > 0` throughout (what a
/// model that ignored the sign would compute).
pub fn ring_harmonic_power(
    p: &RingParams,
    form: PressureForm,
    n: i64,
    rot: Rotation,
    omega_rad_s: f64,
    signed: bool,
) -> f64 {
    let w_rot = omega_rad_s + n as f64 * rot.omega_rad_s;
    let loss = if signed {
        w_rot
    } else {
        w_rot.abs().max(f64::MIN_POSITIVE)
    };
    (C::new(0.0, w_rot) * ring_g_loss(p, form, n, rot, omega_rad_s, loss)).re
}

/// Newton's method on `det A_n(λ) = 0` from `start`, the loss signed by
/// `w_rot`: a root to full precision.
fn ring_polish(
    p: &RingParams,
    form: PressureForm,
    n: i64,
    rot: Rotation,
    start: C,
    w_rot: f64,
) -> C {
    super::roots::newton(
        start,
        super::roots::Stop {
            max_steps: 50,
            rel: 1e-15,
            floor_one: false,
        },
        |x| ring_det(p, form, n, rot, x, w_rot),
    )
}

/// The four roots `λ` of `det(S̃_n − ρh(λ² + Ω²) I − 2ρhΩλ J) = 0` (the
/// quadratic eigenproblem of §9, `S̃_n` with the centrifugal prestress),
/// the loss signed by `w_rot`, from the companion linearisation, each
/// polished by Newton.
fn ring_roots(p: &RingParams, form: PressureForm, n: i64, rot: Rotation, w_rot: f64) -> [C; 4] {
    let [s11, s12, s22, _] = signed_terms(&ring_terms(p, form, n), w_rot);
    let nf = n as f64;
    let rho = p.rho_h_kg_m2;
    let om = rot.omega_rad_s;
    let cent = rot.hoop_fraction * om * om;
    // M λ² + G λ − S̃ = 0 with M = ρh I, G = 2ρhΩJ:
    // [x, λx]' = [[0, I], [S̃/ρh, −2ΩJ]] [x, λx].
    let t11 = s11 / rho + cent * (nf * nf + 1.0) - om * om;
    let t22 = s22 / rho + cent * (nf * nf + 1.0) - om * om;
    let t12 = s12 / rho + cent * (2.0 * nf);
    let z = C::new(0.0, 0.0);
    let one = C::new(1.0, 0.0);
    let g = C::new(-2.0 * om, 0.0);
    let m = Matrix4::new(
        z, z, one, z, //
        z, z, z, one, //
        t11, t12, z, g, //
        t12, t22, g, z,
    );
    let eig = Schur::new(m)
        .eigenvalues()
        .map(|v| [v[0], v[1], v[2], v[3]]);
    let start = eig.unwrap_or([z; 4]);
    start.map(|s| ring_polish(p, form, n, rot, s, w_rot))
}

/// The ring's two natural frequencies of the signed order n at speed, lower
/// ground frequency first: the roots of the quadratic eigenproblem with a
/// positive ground frequency `ω_g = λ − nΩ`, each from the problem whose
/// loss is signed by its own rotating-frame frequency `Re λ`. At `Ω = 0`
/// these are the at-rest eigenvalues: `ω_g² = Λ`.
pub fn ring_modes(p: &RingParams, form: PressureForm, n: i64, rot: Rotation) -> Vec<RollingMode> {
    let shift = n as f64 * rot.omega_rad_s;
    let mut found: Vec<RollingMode> = Vec::with_capacity(2);
    for sign in [1.0, -1.0] {
        for lambda in ring_roots(p, form, n, rot, sign) {
            let ground = lambda - shift;
            let own = if lambda.re >= 0.0 { 1.0 } else { -1.0 };
            if ground.re > 0.0 && own == sign {
                found.push(RollingMode {
                    order: n,
                    branch: 0,
                    ground,
                    rotating: lambda,
                    direction: Direction::of(n, rot.omega_rad_s),
                });
            }
        }
    }
    found.sort_by(|a, b| a.ground.re.total_cmp(&b.ground.re));
    for (i, m) in found.iter_mut().enumerate() {
        m.branch = i;
    }
    found
}

/// Orders searched for the critical speed: past them bending outgrows any
/// centrifugal softening.
pub const CRITICAL_ORDERS: usize = 200;

/// The lowest speed (rad/s, `Ω > 0`) at which a ground-frame natural
/// frequency of the ring reaches zero, or `None` (`χ = 1`: never). A
/// ground frequency 0 means `λ = nΩ`; there `χρhΩ²P_n − ρh(n²+1)Ω² I −
/// 2ρhnΩ² J = −(1 − χ)ρhΩ² P_n`, so the speed solves `det(S_n − c P_n) =
/// 0` with `c = (1 − χ) ρh Ω²` (undamped `S_n`).
pub fn ring_critical_speed(p: &RingParams, form: PressureForm, chi: f64) -> Option<(f64, usize)> {
    if chi >= 1.0 {
        return None;
    }
    let mut best: Option<(f64, usize)> = None;
    for n in 0..=CRITICAL_ORDERS {
        let [s11, s12, s22] = ring::stiffness(p, form, n).map(|s| s.re);
        let nf = n as f64;
        let (p11, p12) = (nf * nf + 1.0, 2.0 * nf);
        // det(S − cP) = det P c² − (s11 p22 + s22 p11 − 2 s12 p12) c + det S.
        let a = p11 * p11 - p12 * p12;
        let b = -(s11 * p11 + s22 * p11 - 2.0 * s12 * p12);
        let c0 = ring::determinant(p, form, n).re;
        let c = if a.abs() <= 1e-12 * p11 * p11 {
            -c0 / b
        } else {
            // The smaller positive root, without cancellation.
            let disc = (b * b - 4.0 * a * c0).max(0.0).sqrt();
            let q = -0.5 * (b + b.signum() * disc);
            let r = [q / a, c0 / q];
            r.into_iter()
                .filter(|x| *x > 0.0 && x.is_finite())
                .fold(f64::INFINITY, f64::min)
        };
        if c > 0.0 && c.is_finite() {
            let om = (c / ((1.0 - chi) * p.rho_h_kg_m2)).sqrt();
            if best.is_none_or(|(b, _)| om < b) {
                best = Some((om, n));
            }
        }
    }
    best
}

// ---------------------------------------------------------------------------
// Plate

/// `D_mn(ω)` of the signed order m, N/m³.
pub fn plate_denominator(p: &PlateParams, m: i64, n: usize, rot: Rotation, omega_rad_s: f64) -> C {
    let w_rot = omega_rad_s + m as f64 * rot.omega_rad_s;
    plate_denominator_loss(p, m, n, rot, omega_rad_s, w_rot)
}

/// `B_mn = S_mn + χρhΩ²(m² + 1) − ρhΩ²` of the signed order m, with the
/// loss of `ω' > 0`, N/m³: the part of `D_mn(ω) = B_mn − ρh ω'²` that does
/// not depend on the frequency (its loss signed by `ω'` where it is used).
pub fn plate_base(p: &PlateParams, m: i64, n: usize, rot: Rotation) -> C {
    let rho = p.rho_h_kg_m2;
    let om = rot.omega_rad_s;
    let mf = m as f64;
    p.stiffness(p.k_m(m.unsigned_abs() as usize), p.k_n(n))
        + rot.hoop_fraction * rho * om * om * (mf * mf + 1.0)
        - rho * om * om
}

/// [`plate_denominator`] with the loss signed by `loss` instead of by `ω'`.
pub(crate) fn plate_denominator_loss(
    p: &PlateParams,
    m: i64,
    n: usize,
    rot: Rotation,
    omega_rad_s: f64,
    loss: f64,
) -> C {
    let w_rot = omega_rad_s + m as f64 * rot.omega_rad_s;
    signed_loss(plate_base(p, m, n, rot), loss) - p.rho_h_kg_m2 * w_rot * w_rot
}

/// The plate's ground-frame radial mobility, m/(N s), summed directly over
/// `m = −m_max..=m_max` and `n = 1..=n_max` (full basis): the velocity at
/// the point `resp` fixed in space under a force fixed at `drive`.
pub fn plate_mobility(
    p: &PlateParams,
    m_max: usize,
    n_max: usize,
    drive: PlatePoint,
    resp: PlatePoint,
    rot: Rotation,
    omega_rad_s: f64,
) -> C {
    let (mut s0, mut s1) = (C::new(0.0, 0.0), C::new(0.0, 0.0));
    let m_max = m_max as i64;
    for n in 1..=n_max {
        let kn = p.k_n(n);
        let shape_y = (kn * resp.y_m).sin() * (kn * drive.y_m).sin();
        for m in -m_max..=m_max {
            let km = 2.0 * PI * m as f64 / p.lx_m;
            let shape_x = C::from_polar(1.0, km * (resp.x_m - drive.x_m));
            let t = shape_x * shape_y / plate_denominator(p, m, n, rot, omega_rad_s);
            s0 += t;
            s1 += t * m as f64;
        }
    }
    rot.reading(omega_rad_s, s0, s1) * (2.0 / (p.lx_m * p.ly_m))
}

/// The plate's natural frequency of the signed order m and transverse order
/// n at speed: `ω'² = Λ_mn + Ω² (χ (m² + 1) − 1)` with the loss signed by
/// the root, ground `ω_g = ω' − mΩ > 0` (of the two roots, the one with a
/// positive ground frequency; at `Ω = 0`, `ω_g² = Λ_mn`).
pub fn plate_mode(p: &PlateParams, m: i64, n: usize, rot: Rotation) -> Option<RollingMode> {
    let om = rot.omega_rad_s;
    let mf = m as f64;
    let lam = p.eigenvalue(m.unsigned_abs() as usize, n);
    let extra = om * om * (rot.hoop_fraction * (mf * mf + 1.0) - 1.0);
    let mut best: Option<RollingMode> = None;
    for sign in [1.0, -1.0] {
        let l = signed_loss(lam, sign) + extra;
        let root = l.sqrt();
        for w in [root, -root] {
            let own = if w.re >= 0.0 { 1.0 } else { -1.0 };
            let ground = w - mf * om;
            if own == sign && ground.re > 0.0 && best.is_none_or(|b| ground.re < b.ground.re) {
                best = Some(RollingMode {
                    order: m,
                    branch: 0,
                    ground,
                    rotating: w,
                    direction: Direction::of(m, om),
                });
            }
        }
    }
    best
}

/// The lowest speed (rad/s) at which a plate's ground frequency reaches
/// zero, with its orders `(m, n)`, or `None` (`χ = 1`): `ω_g = 0` means
/// `ω' = mΩ`, so `Re Λ_mn = (1 − χ)(m² + 1) Ω²`.
pub fn plate_critical_speed(
    p: &PlateParams,
    chi: f64,
    n_max: usize,
) -> Option<(f64, usize, usize)> {
    if chi >= 1.0 {
        return None;
    }
    let mut best: Option<(f64, usize, usize)> = None;
    for n in 1..=n_max.max(1) {
        for m in 0..=CRITICAL_ORDERS {
            let lam = p.eigenvalue(m, n).re;
            let mf = m as f64;
            let om = (lam / ((1.0 - chi) * (mf * mf + 1.0))).sqrt();
            if om.is_finite() && best.is_none_or(|(b, _, _)| om < b) {
                best = Some((om, m, n));
            }
        }
    }
    best
}
