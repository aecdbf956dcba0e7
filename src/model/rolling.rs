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
use crate::error::{self, Result};
use nalgebra::{Matrix4, Schur};
use num_complex::Complex64;
use std::f64::consts::PI;

type C = Complex64;

/// The rotation of the tire: its angular speed and the share of the
/// centrifugal load its hoop tension carries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rotation {
    /// `Ω`, rad/s; positive turns the tire in the direction of increasing
    /// ground angle φ (and plate x).
    pub omega_rad_s: f64,
    /// `χ`, the hoop-tension fraction: 1 for the classical rotating ring.
    pub hoop_fraction: f64,
}

impl Rotation {
    /// At rest.
    pub const REST: Rotation = Rotation {
        omega_rad_s: 0.0,
        hoop_fraction: 1.0,
    };

    /// A road speed in km/h on a belt of radius `radius_m`: `Ω = V / a`.
    pub fn from_speed(speed_km_h: f64, radius_m: f64, hoop_fraction: f64) -> Self {
        Rotation {
            omega_rad_s: speed_km_h / 3.6 / radius_m,
            hoop_fraction,
        }
    }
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

/// `S_n` of the signed order `n` (`S_12` odd in n), its loss signed by
/// `w_rot`, as `[S_11, S_12, S_22]`, N/m³.
fn ring_signed_stiffness(p: &RingParams, form: PressureForm, n: i64, w_rot: f64) -> [C; 3] {
    let [s11, s12, s22] = ring::stiffness(p, form, n.unsigned_abs() as usize);
    let sign = if n < 0 { -1.0 } else { 1.0 };
    [
        signed_loss(s11, w_rot),
        signed_loss(s12 * sign, w_rot),
        signed_loss(s22, w_rot),
    ]
}

/// The membrane term `k = K*/a²` of `S_n` (in `S_11`, `n k` in `S_12`,
/// `n² k` in `S_22`), its loss signed by `w_rot`.
fn ring_membrane(p: &RingParams, w_rot: f64) -> C {
    signed_loss(p.terms().1, w_rot)
}

/// `det A_n` for a rotating-frame frequency `lambda` (complex: a root
/// search), with the loss signed by `w_rot`, and its derivative in
/// `lambda`. The membrane stiffness `k` enters `A_n` as `k [[1, n], [n,
/// n²]]`, a matrix of rank one, so `det A_n = k B + det A'_n` with `A'_n`
/// the matrix without `k` and `B = A'_22 + n² A'_11 − 2n A'_12`: no `k²`
/// appears, and an extensible ring as stiff as `K = 10¹³` keeps its
/// flexural root to full precision.
fn ring_det(
    p: &RingParams,
    form: PressureForm,
    n: i64,
    rot: Rotation,
    lambda: C,
    w_rot: f64,
) -> (C, C) {
    let [s11, s12, s22] = ring_signed_stiffness(p, form, n, w_rot);
    let k = ring_membrane(p, w_rot);
    let nf = n as f64;
    let rho = p.rho_h_kg_m2;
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
fn ring_g_loss(
    p: &RingParams,
    form: PressureForm,
    n: i64,
    rot: Rotation,
    omega_rad_s: f64,
    loss: f64,
) -> C {
    let w_rot = omega_rad_s + n as f64 * rot.omega_rad_s;
    let [_, _, s22] = ring_signed_stiffness(p, form, n, loss);
    let nf = n as f64;
    let rho = p.rho_h_kg_m2;
    let om = rot.omega_rad_s;
    let a22 =
        s22 + rot.hoop_fraction * rho * om * om * (nf * nf + 1.0) - rho * (w_rot * w_rot + om * om);
    let (det, _) = ring_det(p, form, n, rot, C::new(w_rot, 0.0), loss);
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
    let sum: C = (-n_max..=n_max)
        .map(|n| ring_g(p, form, n, rot, omega_rad_s) * C::from_polar(1.0, n as f64 * psi))
        .sum();
    C::new(0.0, omega_rad_s / (2.0 * PI * p.a_m * p.b_m)) * sum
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
    let mut x = start;
    for _ in 0..50 {
        let (f, df) = ring_det(p, form, n, rot, x, w_rot);
        if df.norm() == 0.0 {
            break;
        }
        let step = f / df;
        x -= step;
        if step.norm() <= 1e-15 * x.norm() {
            break;
        }
    }
    x
}

/// The four roots `λ` of `det(S̃_n − ρh(λ² + Ω²) I − 2ρhΩλ J) = 0` (the
/// quadratic eigenproblem of §9, `S̃_n` with the centrifugal prestress),
/// the loss signed by `w_rot`, from the companion linearisation, each
/// polished by Newton.
fn ring_roots(p: &RingParams, form: PressureForm, n: i64, rot: Rotation, w_rot: f64) -> [C; 4] {
    let [s11, s12, s22] = ring_signed_stiffness(p, form, n, w_rot);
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
fn plate_denominator(p: &PlateParams, m: i64, n: usize, rot: Rotation, omega_rad_s: f64) -> C {
    let w_rot = omega_rad_s + m as f64 * rot.omega_rad_s;
    plate_denominator_loss(p, m, n, rot, omega_rad_s, w_rot)
}

/// [`plate_denominator`] with the loss signed by `loss` instead of by `ω'`.
fn plate_denominator_loss(
    p: &PlateParams,
    m: i64,
    n: usize,
    rot: Rotation,
    omega_rad_s: f64,
    loss: f64,
) -> C {
    let w_rot = omega_rad_s + m as f64 * rot.omega_rad_s;
    let rho = p.rho_h_kg_m2;
    let om = rot.omega_rad_s;
    let mf = m as f64;
    let s = signed_loss(
        p.stiffness(p.k_m(m.unsigned_abs() as usize), p.k_n(n)),
        loss,
    );
    s + rot.hoop_fraction * rho * om * om * (mf * mf + 1.0) - rho * (w_rot * w_rot + om * om)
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
    let mut sum = C::new(0.0, 0.0);
    let m_max = m_max as i64;
    for n in 1..=n_max {
        let kn = p.k_n(n);
        let shape_y = (kn * resp.y_m).sin() * (kn * drive.y_m).sin();
        for m in -m_max..=m_max {
            let km = 2.0 * PI * m as f64 / p.lx_m;
            let shape_x = C::from_polar(1.0, km * (resp.x_m - drive.x_m));
            sum += shape_x * shape_y / plate_denominator(p, m, n, rot, omega_rad_s);
        }
    }
    C::new(0.0, 2.0 * omega_rad_s / (p.lx_m * p.ly_m)) * sum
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

// ---------------------------------------------------------------------------
// The ring's exact sum at speed

/// A polynomial in the signed order n, `c[i]` the coefficient of `nⁱ`.
type Poly = Vec<C>;

fn poly_add(a: &[C], b: &[C]) -> Poly {
    (0..a.len().max(b.len()))
        .map(|i| a.get(i).copied().unwrap_or_default() + b.get(i).copied().unwrap_or_default())
        .collect()
}

fn poly_mul(a: &[C], b: &[C]) -> Poly {
    let mut out = vec![C::new(0.0, 0.0); a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

fn poly_scale(a: &[C], s: C) -> Poly {
    a.iter().map(|x| x * s).collect()
}

/// `(p(x), p'(x))` by Horner's rule.
fn poly_eval(a: &[C], x: C) -> (C, C) {
    let mut v = C::new(0.0, 0.0);
    let mut d = C::new(0.0, 0.0);
    for c in a.iter().rev() {
        d = d * x + v;
        v = v * x + c;
    }
    (v, d)
}

/// `det A_n` and `[A_n]_22` of the ring at ground frequency `omega` as
/// polynomials in the signed order n, with the loss of `ω' > 0`. The
/// bending `d` and membrane `k` stiffnesses enter `A_n` as the rank-one
/// matrices `d v vᵀ` (`v = (n², n)`) and `k u uᵀ` (`u = (1, n)`), so with
/// `A''` the rest,
/// `det A_n = det A'' + k uᵀ adj(A'') u + d vᵀ adj(A'') v + k d n² (n² − 1)²`:
/// no product of two stiffnesses that cancels (`d²`, `k²`) is ever formed.
fn ring_polys(p: &RingParams, form: PressureForm, rot: Rotation, omega: f64) -> (Poly, Poly) {
    let (d, k, pr, kr, kt) = p.terms();
    let rho = p.rho_h_kg_m2;
    let om = rot.omega_rad_s;
    let c = C::new(rot.hoop_fraction * rho * om * om, 0.0);
    let r = |x: f64| C::new(x, 0.0);
    // ρh (ω'² + Ω²) = ρh (ω² + Ω² + 2ωΩ n + Ω² n²).
    let inertia = vec![
        r(rho * (omega * omega + om * om)),
        r(2.0 * rho * omega * om),
        r(rho * om * om),
    ];
    let minus = |a: Poly| poly_add(&a, &poly_scale(&inertia, r(-1.0)));
    let (p11, p22, p12) = match form {
        PressureForm::Prestress => (
            vec![pr + kr + c, C::default(), pr + c],
            vec![pr + kt + c, C::default(), pr + c],
            vec![C::default(), pr * 2.0 + c * 2.0],
        ),
        PressureForm::Follower => (
            vec![kr - pr + c, C::default(), pr + c],
            vec![kt + c, C::default(), c],
            vec![C::default(), c * 2.0],
        ),
    };
    let a11 = minus(p11);
    let a22 = minus(p22);
    // A''_12 = (pressure and centrifugal part) − 2ρhΩ ω' = ... − 2ρhΩ(ω + Ωn).
    let a12 = poly_add(&p12, &[r(-2.0 * rho * om * omega), r(-2.0 * rho * om * om)]);
    let n1 = [C::default(), r(1.0)];
    let n2 = [C::default(), C::default(), r(1.0)];
    let det0 = poly_add(
        &poly_mul(&a11, &a22),
        &poly_scale(&poly_mul(&a12, &a12), r(-1.0)),
    );
    // uᵀ adj(A'') u = A''_22 − 2n A''_12 + n² A''_11.
    let uu = poly_add(
        &poly_add(&a22, &poly_scale(&poly_mul(&n1, &a12), r(-2.0))),
        &poly_mul(&n2, &a11),
    );
    // vᵀ adj(A'') v = n⁴ A''_22 − 2n³ A''_12 + n² A''_11.
    let n3 = poly_mul(&n2, &n1);
    let n4 = poly_mul(&n2, &n2);
    let vv = poly_add(
        &poly_add(
            &poly_mul(&n4, &a22),
            &poly_scale(&poly_mul(&n3, &a12), r(-2.0)),
        ),
        &poly_mul(&n2, &a11),
    );
    // n² (n² − 1)² = n⁶ − 2n⁴ + n².
    let kd = vec![
        C::default(),
        C::default(),
        r(1.0),
        C::default(),
        r(-2.0),
        C::default(),
        r(1.0),
    ];
    let det = poly_add(
        &poly_add(&det0, &poly_scale(&uu, k)),
        &poly_add(&poly_scale(&vv, d), &poly_scale(&kd, k * d)),
    );
    let a22_full = poly_add(&a22, &poly_scale(&n2, k + d));
    (det, a22_full)
}

/// The roots of a polynomial (leading coefficient non-zero), from the
/// companion matrix's complex Schur form, each polished by Newton.
fn poly_roots(a: &[C]) -> Vec<C> {
    let deg = a.len() - 1;
    let lead = a[deg];
    let mut m = nalgebra::DMatrix::<C>::zeros(deg, deg);
    for i in 1..deg {
        m[(i, i - 1)] = C::new(1.0, 0.0);
    }
    for i in 0..deg {
        m[(i, deg - 1)] = -a[i] / lead;
    }
    let start: Vec<C> = Schur::new(m)
        .eigenvalues()
        .map(|v| v.iter().copied().collect())
        .unwrap_or_default();
    start
        .into_iter()
        .map(|mut x| {
            for _ in 0..50 {
                let (f, df) = poly_eval(a, x);
                if df.norm() == 0.0 {
                    break;
                }
                let step = f / df;
                x -= step;
                if step.norm() <= 1e-16 * x.norm().max(1.0) {
                    break;
                }
            }
            x
        })
        .collect()
}

/// `Σ_{n∈Z} e^{inψ} / (n − r)` for `0 < ψ < 2π`, and the symmetric sum
/// `−π cot(πr)` at `ψ = 0`, in forms whose exponentials are bounded.
fn lattice(r: C, psi: f64) -> C {
    let i = C::new(0.0, 1.0);
    let two_pi_i = C::new(0.0, 2.0 * PI);
    if psi == 0.0 {
        // −π cot(πr) = πi (1 + e^{2πir}) / (1 − e^{2πir}), with |e^{±2πir}| ≤ 1.
        let (e, s) = if r.im >= 0.0 {
            ((two_pi_i * r).exp(), 1.0)
        } else {
            ((-two_pi_i * r).exp(), -1.0)
        };
        return C::new(0.0, PI * s) * (C::new(1.0, 0.0) + e) / (C::new(1.0, 0.0) - e);
    }
    if r.im >= 0.0 {
        two_pi_i * (i * r * psi).exp() / (C::new(1.0, 0.0) - (two_pi_i * r).exp())
    } else {
        -two_pi_i * (i * r * (psi - 2.0 * PI)).exp() / (C::new(1.0, 0.0) - (-two_pi_i * r).exp())
    }
}

/// The correction of the exact sums for the harmonics whose rotating-frame
/// frequency `ω' = ω + nΩ` is negative (conjugate loss) or zero (none):
/// `Σ (G_σ(n) − G_+(n)) e^{inψ}` over `n ≤ −ω/Ω` (`Ω > 0`; `n ≥ −ω/Ω` for
/// `Ω < 0`), walked from the boundary over [`BACKWARD_TERMS`] orders;
/// `g(n, loss)` is the order's term with the loss signed by `loss`. Empty
/// at rest.
fn backward_correction(omega: f64, om: f64, psi: f64, g: impl Fn(i64, f64) -> C) -> C {
    if om == 0.0 {
        return C::new(0.0, 0.0);
    }
    let edge = -omega / om;
    let (first, step) = if om > 0.0 {
        (edge.floor() as i64, -1i64)
    } else {
        (edge.ceil() as i64, 1i64)
    };
    (0..BACKWARD_TERMS)
        .map(|j| {
            let n = first + step * j;
            let w_rot = omega + n as f64 * om;
            (g(n, w_rot) - g(n, 1.0)) * C::from_polar(1.0, n as f64 * psi)
        })
        .sum()
}

/// Signed orders past the last one with `ω' ≤ 0` that the correction of
/// [`ring_mobility_exact`] sums directly; beyond them its terms, falling
/// like `η n⁻⁴`, are below 1e-13 of the sum for every band of interest.
pub const BACKWARD_TERMS: i64 = 1 << 16;

/// The ring's ground-frame radial mobility at speed, m/(N s), summed over
/// every signed order: partial fractions over the six roots of `det A_n`
/// (a sextic in n with the loss of `ω' > 0`) and the lattice sums
/// `Σ e^{inψ}/(n − r)`, then the correction `Σ (G_σ(n) − G_+(n)) e^{inψ}`
/// over the harmonics whose rotating-frame frequency is negative (the
/// conjugate loss) or zero (none), summed directly over
/// [`BACKWARD_TERMS`] orders past the first. At `Ω = 0` the correction is
/// empty.
pub fn ring_mobility_exact(
    p: &RingParams,
    form: PressureForm,
    pts: RingPoints,
    rot: Rotation,
    omega_rad_s: f64,
) -> Result<C> {
    let psi = (pts.resp_rad - pts.drive_rad).rem_euclid(2.0 * PI);
    let (det, a22) = ring_polys(p, form, rot, omega_rad_s);
    let mut sum = C::new(0.0, 0.0);
    for r in poly_roots(&det) {
        let (_, ddet) = poly_eval(&det, r);
        let (num, _) = poly_eval(&a22, r);
        let term = num / ddet * lattice(r, psi);
        if !(term.re.is_finite() && term.im.is_finite()) {
            return Err(error::invalid(
                "ring",
                format!(
                    "a root n = {r} of det A_n at {} Hz",
                    omega_rad_s / (2.0 * PI)
                ),
                "lies on an order: an undamped resonance on this bin",
            ));
        }
        sum += term;
    }
    sum += backward_correction(omega_rad_s, rot.omega_rad_s, psi, |n, loss| {
        ring_g_loss(p, form, n, rot, omega_rad_s, loss)
    });
    let y = C::new(0.0, omega_rad_s / (2.0 * PI * p.a_m * p.b_m)) * sum;
    if !(y.re.is_finite() && y.im.is_finite()) {
        return Err(error::invalid(
            "ring",
            format!("{} Hz", omega_rad_s / (2.0 * PI)),
            "gives a mobility that is not finite",
        ));
    }
    Ok(y)
}

// ---------------------------------------------------------------------------
// The plate's exact sum at speed

/// `D_mn(ω)` of transverse order n as a polynomial in the signed order m
/// (`k_m = 2πm / l_x`), with the loss of `ω' > 0`: a quartic (a quadratic
/// where `B_x = 0`).
fn plate_poly(p: &PlateParams, n: usize, rot: Rotation, omega: f64) -> Poly {
    use super::damped;
    let g = 2.0 * PI / p.lx_m;
    let ky2 = p.k_n(n).powi(2);
    let rho = p.rho_h_kg_m2;
    let om = rot.omega_rad_s;
    let c = rot.hoop_fraction * rho * om * om;
    let r = |x: f64| C::new(x, 0.0);
    let c0 = damped(p.ty_n_m, p.eta_ty) * ky2
        + damped(p.by_nm, p.eta_by) * (ky2 * ky2)
        + damped(p.s_n_m3, p.eta_s);
    let c2 = (damped(p.tx_n_m, p.eta_tx) + damped(p.bxy_nm, p.eta_bxy) * (2.0 * ky2)) * (g * g);
    let c4 = damped(p.bx_nm, p.eta_bx) * g.powi(4);
    let mut d = vec![
        c0 + r(c - rho * (omega * omega + om * om)),
        r(-2.0 * rho * omega * om),
        c2 + r(c - rho * om * om),
        C::default(),
        c4,
    ];
    while d.len() > 1 && d.last().is_some_and(|x| *x == C::default()) {
        d.pop();
    }
    d
}

/// The plate's ground-frame radial mobility at speed, m/(N s), summed over
/// every signed circumferential order and transverse orders `1..=n_max`
/// (full basis): per n, partial fractions over the roots of the quartic
/// `D_mn` in m and the lattice sums, then the direct correction over the
/// orders with `ω' ≤ 0`, as for the ring ([`ring_mobility_exact`]).
pub fn plate_mobility_exact(
    p: &PlateParams,
    n_max: usize,
    drive: PlatePoint,
    resp: PlatePoint,
    rot: Rotation,
    omega_rad_s: f64,
) -> Result<C> {
    let psi = (2.0 * PI * (resp.x_m - drive.x_m) / p.lx_m).rem_euclid(2.0 * PI);
    let om = rot.omega_rad_s;
    let mut total = C::new(0.0, 0.0);
    for n in 1..=n_max {
        let kn = p.k_n(n);
        let shape_y = (kn * resp.y_m).sin() * (kn * drive.y_m).sin();
        if shape_y == 0.0 {
            continue;
        }
        let d = plate_poly(p, n, rot, omega_rad_s);
        let mut sum = C::new(0.0, 0.0);
        for r in poly_roots(&d) {
            let (_, dd) = poly_eval(&d, r);
            let term = lattice(r, psi) / dd;
            if !(term.re.is_finite() && term.im.is_finite()) {
                return Err(error::invalid(
                    "plate",
                    format!(
                        "a root m = {r} of D_mn, n = {n}, at {} Hz",
                        omega_rad_s / (2.0 * PI)
                    ),
                    "lies on an order: an undamped resonance on this bin",
                ));
            }
            sum += term;
        }
        sum += backward_correction(omega_rad_s, om, psi, |m, loss| {
            C::new(1.0, 0.0) / plate_denominator_loss(p, m, n, rot, omega_rad_s, loss)
        });
        total += sum * shape_y;
    }
    let y = C::new(0.0, 2.0 * omega_rad_s / (p.lx_m * p.ly_m)) * total;
    if !(y.re.is_finite() && y.im.is_finite()) {
        return Err(error::invalid(
            "plate",
            format!("{} Hz", omega_rad_s / (2.0 * PI)),
            "gives a mobility that is not finite",
        ));
    }
    Ok(y)
}
