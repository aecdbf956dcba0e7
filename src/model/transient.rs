//! Time-domain modes: the causal, declared viscous equivalents of the
//! hysteretic models (docs/model.md §7), as complex exponentials.
//!
//! Every model reduces in time to one list of exponents `s_r` (1/s,
//! `Re s_r < 0`) and displacement coefficients `a_r` (m/(N s)) for one drive
//! and one response point:
//!
//! ```text
//! x(t) = Σ_r 2 Re(a_r e^{s_r t}),   t > 0        (displacement per unit force impulse, m/(N s))
//! v(t) = Σ_r 2 Re(a_r s_r e^{s_r t})             (velocity, m/(N s²))
//! ```
//!
//! A complex `s_r` stands for the conjugate pair `s_r, conj(s_r)`; a real
//! one (an overdamped root) carries half its coefficient, so that the same
//! `2 Re` serves both.
//!
//! **Plate** (real residues `R_r`): each hysteretic pole `Λ_r` becomes the
//! viscous mode of §7 with the same magnitude response,
//!
//! ```text
//! α_r = sqrt(Λ_r),  ω_n = |α_r|,  ω_d = Re α_r,  ζ_r = Im α_r / |α_r| ≈ η_r / 2
//! s_r = −Im α_r + i Re α_r,   a_r = R_r / (2i ω_d)
//! ```
//!
//! so that `x_r(t) = R_r e^{−ζ ω_n t} sin(ω_d t) / ω_d`.
//!
//! **Ring** (complex residues, damping not proportional): per order n the
//! real system of §3, `ẍ + G_n ẋ + K_n x = Q_n / ρh`, with
//!
//! ```text
//! K_n = Re S_n / ρh,   G_n = Im S_n / (ρh ω_n)
//! ```
//!
//! and `ω_n` the order's undamped flexural frequency (the lower root of
//! `K_n`) for `n ≥ 1`: at resonance the viscous force `iω G_n x` equals the
//! hysteretic `i Im S_n x`, so the flexural mode keeps `ζ ≈ η/2`; the
//! extensional mode, `ω_e / ω_n` times higher, is `ω_e / ω_n` times more
//! damped. At `n = 0` (`S_0` diagonal: breathing and rotation apart) each
//! entry is divided by its own mode's frequency, so both keep `ζ ≈ η/2`.
//! The radial displacement per unit radial force is
//! `[(s² + s G_n + K_n)⁻¹]_11 / ρh = N(s) / (ρh D(s))`, with the quartic
//! `D = det(s² + s G_n + K_n)` and `N = s² + g_22 s + k_22`; its roots and
//! partial fractions `N(s_r) / D'(s_r)` give the modes. The quartic's
//! coefficients are formed from `ring::determinant`, which has the
//! cancellation of `S_11 S_22 − S_12²` removed: `det K` is the determinant
//! without loss factors, `det(Im S)` the determinant of the loss parts, and
//! the mixed term is `Im det S`.
//!
//! **Invariant:** pure f64, like the rest of `model`.

use super::ring::{self, PressureForm, RingParams};
use crate::error::{self, Result};
use num_complex::Complex64;

type C = Complex64;

pub use crate::modal::{TimeMode, TimeSet};

/// The declared damping model of the plate, for output metadata.
pub const PLATE_DAMPING: &str = "viscous equivalent of each hysteretic mode (docs/model.md §7): alpha = sqrt(Lambda), natural frequency |alpha|, damped frequency Re alpha, damping ratio Im alpha / |alpha| (about eta/2); the same magnitude response as the hysteretic mode at every frequency";

/// The declared damping model of the ring, for output metadata.
pub const RING_DAMPING: &str = "real per-order system x'' + G_n x' + K_n x = Q_n / rho_h with K_n = Re S_n / rho_h and viscous G_n = Im S_n / (rho_h omega_n), omega_n the order's undamped flexural frequency (n >= 1; at n = 0, S_0 diagonal, each entry by its own mode's frequency): flexural modes keep zeta about eta/2, extensional modes are omega_e / omega_n times more damped";

/// The viscous mode of one plate pole `Λ` (rad²/s², `Im Λ ≥ 0`) with real
/// residue `R` (1/kg). An error when `Λ` has no positive square root's real
/// part (a pole on the negative real axis or at zero).
pub fn plate_mode(lambda: C, residue: f64) -> Result<TimeMode> {
    let alpha = lambda.sqrt();
    if !(alpha.re > 0.0 && alpha.re.is_finite() && alpha.im.is_finite() && residue.is_finite()) {
        return Err(error::invalid(
            "plate mode",
            format!("Lambda = {lambda}"),
            "has no positive natural frequency: it cannot ring down in time",
        ));
    }
    Ok(TimeMode {
        s: C::new(-alpha.im, alpha.re),
        a: C::new(0.0, -residue / (2.0 * alpha.re)),
    })
}

/// The ring's parameters without loss factors: `S_n` of these is `Re S_n`.
fn undamped(p: &RingParams) -> RingParams {
    RingParams {
        eta_d: 0.0,
        eta_k: 0.0,
        eta_p0: 0.0,
        eta_kr: 0.0,
        eta_ktheta: 0.0,
        ..*p
    }
}

/// The loss parts `X η_X` as undamped parameters: `S_n` of these is
/// `Im S_n` (S is linear in the damped terms).
fn loss_parts(p: &RingParams) -> RingParams {
    RingParams {
        d_nm: p.d_nm * p.eta_d,
        k_n_m: p.k_n_m * p.eta_k,
        p0_pa: p.p0_pa * p.eta_p0,
        kr_n_m3: p.kr_n_m3 * p.eta_kr,
        ktheta_n_m3: p.ktheta_n_m3 * p.eta_ktheta,
        ..undamped(p)
    }
}

/// The real per-order system of the ring, per unit mass:
/// `ẍ + G ẋ + K x = Q / ρh`, symmetric 2×2 matrices as `[m11, m12, m22]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingOrder {
    /// Circumferential order n.
    pub n: usize,
    /// `K_n = Re S_n / ρh`, 1/s².
    pub k: [f64; 3],
    /// `G_n`, 1/s.
    pub g: [f64; 3],
    /// The frequencies that scale `Im S_n` into `G_n`, rad/s: the flexural
    /// one twice for `n ≥ 1`; breathing and rotation for `n = 0`.
    pub omega_ref_rad_s: [f64; 2],
    /// `det K_n`, 1/s⁴, without cancellation.
    det_k: f64,
    /// `det(Im S_n) / ρh²`.
    det_j: f64,
    /// `Im det S_n / ρh²`: `k11 j22 + j11 k22 − 2 k12 j12`.
    mix: f64,
}

/// The ring's real per-order system with its declared viscous damping
/// (module docs). An error names the order when it has a mode of zero or
/// negative stiffness (a rigid-body or unstable mode: nothing to ring down,
/// and `G_n` is undefined).
pub fn ring_order(p: &RingParams, form: PressureForm, n: usize) -> Result<RingOrder> {
    let rho = p.rho_h_kg_m2;
    let (pu, pl) = (undamped(p), loss_parts(p));
    let k = ring::stiffness(&pu, form, n).map(|v| v.re / rho);
    let j = ring::stiffness(&pl, form, n).map(|v| v.re / rho);
    let det_k = ring::determinant(&pu, form, n).re / (rho * rho);
    let det_j = ring::determinant(&pl, form, n).re / (rho * rho);
    let mix = ring::determinant(p, form, n).im / (rho * rho);
    let bad = |what: &str| {
        error::invalid(
            "ring",
            format!("n = {n}, pressure form {}", form.name()),
            &format!(
                "has {what}: its transient response does not ring down and the viscous damping Im S_n / (rho_h omega_n) is undefined (give the ring a foundation, kr_n_m3 and ktheta_n_m3 > 0, or a lower p0_pa)"
            ),
        )
    };
    let omega_ref = if n == 0 {
        if !(k[0] > 0.0 && k[2] > 0.0) {
            return Err(bad("a mode of zero or negative stiffness at n = 0"));
        }
        [k[0].sqrt(), k[2].sqrt()]
    } else {
        let half_tr = 0.5 * (k[0] + k[2]);
        let half_diff = 0.5 * (k[0] - k[2]);
        let big = half_tr + (half_diff * half_diff + k[1] * k[1]).sqrt();
        let small = det_k / big;
        if !(small > 0.0 && small.is_finite()) {
            return Err(bad("a rigid-body or unstable flexural mode"));
        }
        [small.sqrt(); 2]
    };
    let g = if n == 0 {
        [j[0] / omega_ref[0], 0.0, j[2] / omega_ref[1]]
    } else {
        j.map(|v| v / omega_ref[0])
    };
    Ok(RingOrder {
        n,
        k,
        g,
        omega_ref_rad_s: omega_ref,
        det_k,
        det_j,
        mix,
    })
}

impl RingOrder {
    /// `[(s² + s G + K)⁻¹]_11` at any complex s, by the direct 2×2 inverse:
    /// the radial displacement per unit radial force, times ρh. An oracle
    /// for the modes.
    pub fn transfer(&self, s: C) -> C {
        let [k11, k12, k22] = self.k;
        let [g11, g12, g22] = self.g;
        let a11 = s * s + s * g11 + k11;
        let a12 = s * g12 + k12;
        let a22 = s * s + s * g22 + k22;
        a22 / (a11 * a22 - a12 * a12)
    }

    /// Static flexibility `(K⁻¹)_11 = k22 / det K`, times ρh.
    pub fn static_flexibility(&self) -> f64 {
        if self.n == 0 {
            1.0 / self.k[0]
        } else {
            self.k[2] / self.det_k
        }
    }

    /// Coefficients of the monic quartic `D(s) = det(s² + sG + K)`,
    /// constant term first (for `n ≥ 1`).
    fn quartic(&self) -> [f64; 5] {
        let [k11, _, k22] = self.k;
        let [g11, _, g22] = self.g;
        let w = self.omega_ref_rad_s[0];
        [
            self.det_k,
            self.mix / w,
            k11 + k22 + self.det_j / (w * w),
            g11 + g22,
            1.0,
        ]
    }

    /// The radial modes of the order: roots of `D` with `Im s ≥ 0` (pairs)
    /// and real roots, with coefficients `N(s_r) / D'(s_r)` (halved for a
    /// real root), per unit radial force and per unit mass. At `n = 0` the
    /// radial breathing oscillator alone (the rotation is not excited by a
    /// radial force).
    pub fn modes(&self) -> Result<Vec<TimeMode>> {
        if self.n == 0 {
            return Ok(oscillator(self.g[0], self.k[0]));
        }
        let c = self.quartic();
        let roots = quartic_roots(&c).ok_or_else(|| {
            error::invalid(
                "ring",
                format!("n = {}", self.n),
                "has a viscous system whose roots could not be separated (a double root: critically damped)",
            )
        })?;
        let [_, _, k22] = self.k;
        let g22 = self.g[2];
        let mut out = Vec::with_capacity(4);
        for (i, &s) in roots.iter().enumerate() {
            if s.im < 0.0 {
                continue;
            }
            let num = s * s + s * g22 + k22;
            let den: C = roots
                .iter()
                .enumerate()
                .filter(|&(k, _)| k != i)
                .map(|(_, &r)| s - r)
                .product();
            let coef = num / den;
            out.push(if s.im == 0.0 {
                TimeMode {
                    s,
                    a: C::new(0.5 * coef.re, 0.0),
                }
            } else {
                TimeMode { s, a: coef }
            });
        }
        Ok(out)
    }
}

/// The modes of `ẍ + g ẋ + k x = δ(t)`: `1 / (s² + g s + k)`.
fn oscillator(g: f64, k: f64) -> Vec<TimeMode> {
    let disc = 0.25 * g * g - k;
    if disc < 0.0 {
        let wd = (-disc).sqrt();
        vec![TimeMode {
            s: C::new(-0.5 * g, wd),
            a: C::new(0.0, -0.5 / wd),
        }]
    } else {
        // Overdamped: two real roots, the small one without cancellation.
        let big = -0.5 * g - disc.sqrt();
        let small = k / big;
        let coef = 1.0 / (big - small);
        vec![
            TimeMode {
                s: C::new(big, 0.0),
                a: C::new(0.5 * coef, 0.0),
            },
            TimeMode {
                s: C::new(small, 0.0),
                a: C::new(-0.5 * coef, 0.0),
            },
        ]
    }
}

/// The four roots of a real monic quartic (constant term first): the
/// companion matrix's eigenvalues (on a scaled variable), polished by
/// Newton's method on the polynomial itself, conjugate pairs made exact and
/// real roots exactly real. `None` when two roots coincide.
fn quartic_roots(c: &[f64; 5]) -> Option<[C; 4]> {
    // s = w ŝ with w⁴ = |c0| keeps the companion matrix well scaled.
    let w = c[0].abs().sqrt().sqrt().max(f64::MIN_POSITIVE);
    let h = [c[0] / w.powi(4), c[1] / w.powi(3), c[2] / (w * w), c[3] / w];
    let ev = super::roots::real_quartic_companion_eigenvalues(h);
    let mut roots = [C::new(0.0, 0.0); 4];
    for (r, e) in roots.iter_mut().zip(ev.iter()) {
        let stop = super::roots::Stop {
            max_steps: 30,
            rel: 4.0 * f64::EPSILON,
            floor_one: false,
        };
        let a = c.map(|x| C::new(x, 0.0));
        *r = super::roots::newton(C::new(e.re, e.im) * w, stop, |s| {
            super::roots::poly_eval(&a, s)
        });
    }
    // Pairs: a root whose imaginary part is within rounding of zero is
    // real; the others come as exact conjugates of those above the axis.
    let scale = roots.iter().map(|r| r.norm()).fold(0.0, f64::max);
    let tiny = 1e-9 * scale;
    let mut upper: Vec<C> = Vec::new();
    let mut real: Vec<f64> = Vec::new();
    for r in roots {
        if r.im.abs() <= tiny {
            real.push(r.re);
        } else if r.im > 0.0 {
            upper.push(r);
        }
    }
    if 2 * upper.len() + real.len() != 4 {
        return None;
    }
    let mut out = Vec::with_capacity(4);
    for u in &upper {
        out.push(*u);
        out.push(u.conj());
    }
    out.extend(real.iter().map(|&x| C::new(x, 0.0)));
    let all: [C; 4] = out.try_into().ok()?;
    for i in 0..4 {
        for k in 0..i {
            if (all[i] - all[k]).norm() <= 1e-7 * scale {
                return None;
            }
        }
    }
    Some(all)
}

/// The modes of ring order n for the radial response to a radial force,
/// with the residue factor `1 / (2π a b ρh)` of docs/model.md §3 but
/// without the circumferential factor `ε_n cos(n (θ − θ*))`: what a line
/// around the ring is built from.
pub fn ring_line_modes(p: &RingParams, form: PressureForm, n: usize) -> Result<Vec<TimeMode>> {
    let scale = ring::residue_scale(p);
    Ok(ring_order(p, form, n)?
        .modes()?
        .into_iter()
        .map(|m| TimeMode {
            s: m.s,
            a: m.a * scale,
        })
        .collect())
}

/// The ring's time modes for the radial response at `θ` to a radial force
/// at `θ*` (`points`), orders `0..=n_max`, per order: [`ring_line_modes`]
/// times `ε_n cos(n (θ − θ*))`. An error names the order.
pub fn ring_modes(
    p: &RingParams,
    form: PressureForm,
    n_max: usize,
    points: ring::RingPoints,
) -> Result<Vec<(usize, Vec<TimeMode>)>> {
    (0..=n_max)
        .map(|n| {
            let eps = super::neumann(n);
            let shape = eps * (n as f64 * (points.resp_rad - points.drive_rad)).cos();
            let modes = ring_line_modes(p, form, n)?
                .into_iter()
                .map(|m| TimeMode {
                    s: m.s,
                    a: m.a * shape,
                })
                .collect();
            Ok((n, modes))
        })
        .collect()
}

// ---------------------------------------------------------------------------
// At speed: the ground-frame time modes of the turning tire

/// The declared damping model of the turning tire's time modes, for
/// output metadata.
pub const ROLLING_DAMPING: &str = "ground-frame time modes of the turning tire (docs/model.md §9): per signed order the rotating-frame roots lambda (loss signed by the root), ground exponent s = i (lambda - n Omega), coefficient i x the residue of the order's receptance at the root (the plate: -1/(2 rho_h Re lambda), the viscous equivalent of §7; the ring: A_22/det' at the root); the conjugate partners of the opposite order are the 2 Re";

/// The ground-frame time modes of the turning plate between `drive` and
/// `resp` (`m = −m_max..=m_max`, `n = 1..=n_max`, full basis): each signed
/// order's root of positive ground frequency, `s = i(λ − mΩ)`, with
/// `a = −i shape / (2ρh Re λ)` (the viscous equivalent of §7 in the
/// rotating frame) and `shape = (2 / l_x l_y) sin k_n y0 sin k_n y e^{ik_m(x − x0)}`;
/// the conjugate partner of each is the opposite order's other root, so
/// `x(t) = Σ 2 Re(a e^{st})` is the real response. An order with no such
/// root (at or past a critical speed) is the error.
pub fn rolling_plate_modes(
    p: &super::plate::PlateParams,
    m_max: usize,
    n_max: usize,
    drive: super::plate::PlatePoint,
    resp: super::plate::PlatePoint,
    rot: super::rolling::Rotation,
) -> Result<Vec<TimeMode>> {
    use std::f64::consts::PI;
    let scale = 2.0 / (p.lx_m * p.ly_m);
    let m_max = m_max as i64;
    let mut out = Vec::with_capacity((2 * m_max as usize + 1) * n_max);
    for n in 1..=n_max {
        let kn = p.k_n(n);
        let shape_y = (kn * resp.y_m).sin() * (kn * drive.y_m).sin();
        if shape_y == 0.0 {
            continue;
        }
        for m in -m_max..=m_max {
            let mode = super::rolling::plate_mode(p, m, n, rot).ok_or_else(|| {
                error::invalid(
                    "rolling.speed_km_h",
                    format!("Omega = {} rad/s", error::num(rot.omega_rad_s)),
                    &format!("leaves the plate's order (m, n) = ({m}, {n}) no positive ground frequency: at or past the critical speed"),
                )
            })?;
            let shape = C::from_polar(
                scale * shape_y,
                2.0 * PI * m as f64 * (resp.x_m - drive.x_m) / p.lx_m,
            );
            let g = mode.ground;
            out.push(TimeMode {
                s: C::new(-g.im, g.re),
                a: C::new(0.0, -1.0) * shape / (2.0 * p.rho_h_kg_m2 * mode.rotating.re),
            });
        }
    }
    Ok(out)
}

/// The ground-frame time modes of the turning ring between `points`
/// (`n = −n_max..=n_max`): each signed order's rotating-frame roots `λ` of
/// positive ground frequency (loss signed by the root), `s = i(λ − nΩ)`,
/// with `a = i [A_22 / det'](λ) e^{in(φ − φ*)} / 2πab`, the residue of
/// `[A_n⁻¹]_11` at the root; the conjugate partners are the opposite
/// order's roots, so `x(t) = Σ 2 Re(a e^{st})`.
pub fn rolling_ring_modes(
    p: &RingParams,
    form: PressureForm,
    n_max: usize,
    points: ring::RingPoints,
    rot: super::rolling::Rotation,
) -> Result<Vec<TimeMode>> {
    use super::rolling;
    use std::f64::consts::PI;
    let psi = points.resp_rad - points.drive_rad;
    let scale = 1.0 / (2.0 * PI * p.a_m * p.b_m);
    let n_max = n_max as i64;
    let mut out = Vec::new();
    for n in -n_max..=n_max {
        for mode in rolling::ring_modes(p, form, n, rot) {
            let lam = mode.rotating;
            let sign = if lam.re >= 0.0 { 1.0 } else { -1.0 };
            let st = rolling::signed_terms(&rolling::ring_terms(p, form, n), sign);
            let (_, ddet, a22) = rolling::ring_det_terms(&st, n, p.rho_h_kg_m2, rot, lam);
            let g = mode.ground;
            out.push(TimeMode {
                s: C::new(-g.im, g.re),
                a: C::new(0.0, 1.0) * a22 / ddet * C::from_polar(scale, n as f64 * psi),
            });
        }
    }
    Ok(out)
}
