//! The exact sums at speed: every signed circumferential order at once.
//!
//! Per bin the sum over the signed order is a rational function of the
//! order, so it is partial fractions over its roots and lattice sums
//! `Σ_{n∈Z} e^{inψ} / (n − r)` in closed form, with the loss of `ω' > 0`
//! throughout; the harmonics whose rotating-frame frequency is negative
//! carry the conjugate loss instead, and their correction is a half-lattice
//! sum of the same roots, conjugated ([`super::lerch`]). Roots are followed
//! from bin to bin over a block of bins (Aberth's iteration from the last
//! bin's roots), the companion matrix's Schur form where that fails.

use super::lerch::HalfSum;
use super::{plate_denominator_loss, ring_g_loss, Rotation};
use crate::error::{self, Result};
use crate::model::plate::{PlateParams, PlatePoint};
use crate::model::ring::{PressureForm, RingParams, RingPoints};
use crate::model::roots::{self, poly_eval};
use num_complex::Complex64;
use std::f64::consts::PI;

type C = Complex64;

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
    roots::polynomial_roots(
        a,
        roots::Stop {
            max_steps: 50,
            rel: 1e-16,
            floor_one: true,
        },
    )
}

/// Roots followed from bin to bin: the last bin's roots.
#[derive(Default)]
struct RootTrack {
    last: Option<Vec<C>>,
}

impl RootTrack {
    /// The roots of `a`, from the last bin's, or afresh.
    fn roots(&mut self, a: &[C]) -> Vec<C> {
        let roots = roots_from(a, self.last.as_deref());
        self.last = Some(roots.clone());
        roots
    }
}

/// The roots of `a` followed from `guess` (the roots of a nearby
/// polynomial, the last bin's) by Aberth's simultaneous iteration; where
/// it does not settle in a few steps on distinct roots, [`poly_roots`].
fn roots_from(a: &[C], guess: Option<&[C]>) -> Vec<C> {
    let deg = a.len() - 1;
    let Some(g) = guess.filter(|g| g.len() == deg) else {
        return poly_roots(a);
    };
    let mut z = g.to_vec();
    // Convergence is cubic: a sweep that moves no root by more than 1e-11
    // of its size leaves errors of order (1e-11)³ over the roots'
    // relative separation squared, far below rounding.
    for _ in 0..12 {
        let mut worst = 0.0f64;
        for k in 0..deg {
            let (f, df) = poly_eval(a, z[k]);
            if f == C::default() {
                continue;
            }
            let ratio = f / df;
            let mut s = C::new(0.0, 0.0);
            for j in 0..deg {
                if j != k {
                    s += C::new(1.0, 0.0) / (z[k] - z[j]);
                }
            }
            let step = ratio / (C::new(1.0, 0.0) - ratio * s);
            z[k] -= step;
            // L1 sizes: no square roots in the loop.
            worst = worst.max(step.l1_norm() / z[k].l1_norm().max(1.0));
        }
        if !worst.is_finite() {
            break;
        }
        if worst <= 1e-11 {
            let scale = z.iter().fold(1.0f64, |m, x| m.max(x.l1_norm()));
            let distinct =
                (0..deg).all(|i| (i + 1..deg).all(|j| (z[i] - z[j]).l1_norm() > 1e-6 * scale));
            if distinct {
                return z;
            }
            break;
        }
    }
    poly_roots(a)
}

/// `Σ_{n∈Z} e^{inψ} num(n) / den(n)` by partial fractions over the roots
/// of `den` (`num` of lower degree; 1 when `None`): the sum, and the
/// residues `c_r = num(r) / den'(r)` the backward correction reuses. A root
/// whose term is not finite (on an order: an undamped resonance) is the
/// error.
fn lattice_sum(
    den: &[C],
    num: Option<&[C]>,
    roots: &[C],
    psi: f64,
) -> std::result::Result<(C, Vec<C>), C> {
    let mut sum = C::new(0.0, 0.0);
    let mut res = Vec::with_capacity(roots.len());
    for &r in roots {
        let (_, dd) = poly_eval(den, r);
        let c = num.map_or(C::new(1.0, 0.0), |a| poly_eval(a, r).0) / dd;
        let term = c * lattice(r, psi);
        if !(term.re.is_finite() && term.im.is_finite()) {
            return Err(r);
        }
        sum += term;
        res.push(c);
    }
    Ok((sum, res))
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
/// `Ω < 0`). `G_+(n) = Σ_r c_r / (n − r)` over the roots `roots` with
/// residues `res`; with every loss conjugated `G_−(n) = conj G_+(n)` for
/// real n, so the half-lattice sums of the roots and of their conjugates
/// give it in closed form. An order exactly at `ω' = 0` is `g(n, 0)`
/// directly; `g(n, loss)` is the order's term with the loss signed by
/// `loss`; `half` is [`half_sum`] of `ψ` and `Ω`. Empty at rest. For `ψ`
/// so near (not at) 0 that the half-lattice series would take too many
/// terms, the orders are walked instead.
fn backward_correction(
    omega: f64,
    om: f64,
    psi: f64,
    half: &HalfSum,
    roots: &[C],
    res: &[C],
    g: impl Fn(i64, f64) -> C,
) -> C {
    if om == 0.0 {
        return C::new(0.0, 0.0);
    }
    let edge = -omega / om;
    let forward = om > 0.0;
    if !half.usable() {
        return backward_walked(omega, om, psi, g);
    }
    let mut out = C::new(0.0, 0.0);
    let mut n0 = if forward { edge.floor() } else { edge.ceil() };
    if n0 == edge {
        let n = n0 as i64;
        out += (g(n, 0.0) - g(n, 1.0)) * C::from_polar(1.0, n0 * psi);
        n0 += if forward { -1.0 } else { 1.0 };
    }
    let zn0 = C::from_polar(1.0, (n0 * psi).rem_euclid(2.0 * PI));
    let mut s = C::new(0.0, 0.0);
    for (&r, &c) in roots.iter().zip(res) {
        let rc = r.conj();
        if half.is_unit() {
            // At ψ = 0, S(conj a) = conj S(a): the pair is conj X − X.
            let a = if forward { r - n0 } else { -(r - n0) };
            let x = c * half.eval(a);
            let pair = C::new(0.0, -2.0 * x.im);
            s += if forward { -pair } else { pair };
            continue;
        }
        if forward {
            // Σ_{n≤n0} z^n/(n − r) = −z^{n0} S_{1/z}(r − n0).
            s -= c.conj() * half.eval(rc - n0) - c * half.eval(r - n0);
        } else {
            // Σ_{n≥n0} z^n/(n − r) = z^{n0} S_z(n0 − r).
            s += c.conj() * half.eval(-(rc - n0)) - c * half.eval(-(r - n0));
        }
    }
    out + zn0 * s
}

/// The half-lattice sums [`backward_correction`] takes: over `w = e^{−iψ}`
/// for `Ω > 0` (orders below the edge), `e^{iψ}` for `Ω < 0`.
fn half_sum(psi: f64, om: f64) -> HalfSum {
    HalfSum::new(if om > 0.0 { -psi } else { psi })
}

/// [`backward_correction`] walked from the boundary over [`BACKWARD_TERMS`]
/// orders (`Ω ≠ 0`), for a sensor so near the force that the half-lattice
/// series would be long.
fn backward_walked(omega: f64, om: f64, psi: f64, g: impl Fn(i64, f64) -> C) -> C {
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

/// Orders from the first with `ω' ≤ 0` that [`backward_walked`] sums;
/// beyond them its terms, falling like `η n⁻⁴`, are below 1e-13 of the sum
/// for every band of interest.
pub const BACKWARD_TERMS: i64 = 1 << 16;

/// The ring's ground-frame radial mobility at speed, m/(N s), summed over
/// every signed order: partial fractions over the six roots of `det A_n`
/// (a sextic in n with the loss of `ω' > 0`) and the lattice sums
/// `Σ e^{inψ}/(n − r)`, then the correction for the harmonics whose
/// rotating-frame frequency is negative (the conjugate loss) or zero
/// (none), in closed form over the same roots ([`backward_correction`]).
/// At `Ω = 0` the correction is empty.
pub fn ring_mobility_exact(
    p: &RingParams,
    form: PressureForm,
    pts: RingPoints,
    rot: Rotation,
    omega_rad_s: f64,
) -> Result<C> {
    Ok(ring_mobilities_exact(p, form, pts, rot, &[omega_rad_s])?[0])
}

/// [`ring_mobility_exact`] at every bin of `omegas_rad_s`, the roots
/// followed from bin to bin.
pub fn ring_mobilities_exact(
    p: &RingParams,
    form: PressureForm,
    pts: RingPoints,
    rot: Rotation,
    omegas_rad_s: &[f64],
) -> Result<Vec<C>> {
    let h = ring_receptances_exact(p, form, pts, rot, omegas_rad_s, Weight::One)?;
    let h1 = if rot.convective() != 0.0 {
        ring_receptances_exact(p, form, pts, rot, omegas_rad_s, Weight::Order)?
    } else {
        vec![C::new(0.0, 0.0); h.len()]
    };
    Ok(h.into_iter()
        .zip(h1)
        .zip(omegas_rad_s)
        .map(|((v, v1), &w)| rot.reading(w, v, v1))
        .collect())
}

/// The ground-frame receptance (m/N, the mobility divided by iω; at 0 Hz
/// the static flexibility) of [`ring_mobilities_exact`], with
/// [`Weight::Order`] each order's term weighted by its signed order n (the
/// sum `S₁` of [`Rotation::convective`]).
pub fn ring_receptances_exact(
    p: &RingParams,
    form: PressureForm,
    pts: RingPoints,
    rot: Rotation,
    omegas_rad_s: &[f64],
    weight: Weight,
) -> Result<Vec<C>> {
    let psi = (pts.resp_rad - pts.drive_rad).rem_euclid(2.0 * PI);
    let half = half_sum(psi, rot.omega_rad_s);
    let mut track = RootTrack::default();
    let mut out = Vec::with_capacity(omegas_rad_s.len());
    for &omega_rad_s in omegas_rad_s {
        let (det, a22) = ring_polys(p, form, rot, omega_rad_s);
        let roots = track.roots(&det);
        let num = weight.numerator(&a22);
        let (mut sum, res) = lattice_sum(&det, Some(&num), &roots, psi).map_err(|r| {
            error::invalid(
                "ring",
                format!(
                    "a root n = {r} of det A_n at {} Hz",
                    omega_rad_s / (2.0 * PI)
                ),
                "lies on an order: an undamped resonance on this bin",
            )
        })?;
        sum += backward_correction(
            omega_rad_s,
            rot.omega_rad_s,
            psi,
            &half,
            &roots,
            &res,
            |n, loss| ring_g_loss(p, form, n, rot, omega_rad_s, loss) * weight.of(n),
        );
        out.push(finite(
            "ring",
            omega_rad_s,
            sum / (2.0 * PI * p.a_m * p.b_m),
        )?);
    }
    Ok(out)
}

// ---------------------------------------------------------------------------
// The plate's exact sum at speed

/// `D_mn(ω)` of transverse order n as a polynomial in the signed order m
/// (`k_m = 2πm / l_x`), with the loss of `ω' > 0`: a quartic (a quadratic
/// where `B_x = 0`).
fn plate_poly(p: &PlateParams, n: usize, rot: Rotation, omega: f64) -> Poly {
    use crate::model::damped;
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
/// `D_mn` in m and the lattice sums, then the correction for the orders
/// with `ω' ≤ 0`, as for the ring ([`ring_mobility_exact`]).
pub fn plate_mobility_exact(
    p: &PlateParams,
    n_max: usize,
    drive: PlatePoint,
    resp: PlatePoint,
    rot: Rotation,
    omega_rad_s: f64,
) -> Result<C> {
    Ok(plate_mobilities_exact(p, n_max, drive, resp, rot, &[omega_rad_s])?[0])
}

/// [`plate_mobility_exact`] at every bin of `omegas_rad_s`, each order's
/// roots followed from bin to bin.
pub fn plate_mobilities_exact(
    p: &PlateParams,
    n_max: usize,
    drive: PlatePoint,
    resp: PlatePoint,
    rot: Rotation,
    omegas_rad_s: &[f64],
) -> Result<Vec<C>> {
    plate_closed(p, n_max, drive, resp, rot, omegas_rad_s, None)
}

/// The plate's truncated ground-frame sum over `m = −m_max..=m_max` and
/// `n = 1..=n_max`, m/(N s), at every bin: per n the closed form over every
/// m less its two tails `|m| > m_max`, each a half-lattice sum of the same
/// roots, where every order of a tail has one loss sign (`m_max + 1 >
/// ω/|Ω|`); the other bins, and every bin of a sensor so near the force
/// that the half-lattice series would be long, from the same sum term by
/// term (`direct`, built on first need and kept for the caller's next
/// block). The same numbers as [`super::plate_mobility`] to rounding, at
/// the cost of the exact sum.
#[allow(clippy::too_many_arguments)]
pub fn plate_mobilities_truncated(
    p: &PlateParams,
    m_max: usize,
    n_max: usize,
    drive: PlatePoint,
    resp: PlatePoint,
    rot: Rotation,
    omegas_rad_s: &[f64],
    direct: &std::sync::OnceLock<super::PlateRollingSet>,
) -> Result<Vec<C>> {
    let psi = plate_psi(p, drive, resp);
    let edge = (m_max + 1) as f64 * rot.omega_rad_s.abs();
    let series = HalfSum::usable_at(psi);
    let (fast, slow): (Vec<usize>, Vec<usize>) =
        (0..omegas_rad_s.len()).partition(|&i| series && edge > omegas_rad_s[i].abs());
    let pick = |idx: &[usize]| idx.iter().map(|&i| omegas_rad_s[i]).collect::<Vec<f64>>();
    let mut out = vec![C::new(0.0, 0.0); omegas_rad_s.len()];
    if !fast.is_empty() {
        let y = plate_closed(p, n_max, drive, resp, rot, &pick(&fast), Some(m_max))?;
        for (&i, v) in fast.iter().zip(y) {
            out[i] = v;
        }
    }
    if !slow.is_empty() {
        let set =
            direct.get_or_init(|| super::PlateRollingSet::new(p, m_max, n_max, drive, resp, rot));
        for (&i, v) in slow.iter().zip(set.evaluate(&pick(&slow))) {
            out[i] = v;
        }
    }
    Ok(out)
}

/// `y`, or an error naming the model and the bin where it is not finite.
fn finite(model: &str, omega_rad_s: f64, y: C) -> Result<C> {
    if y.re.is_finite() && y.im.is_finite() {
        Ok(y)
    } else {
        Err(error::invalid(
            model,
            format!("{} Hz", omega_rad_s / (2.0 * PI)),
            "gives a mobility that is not finite",
        ))
    }
}

/// `ψ = 2π (x − x0) / l_x`, in `[0, 2π)`.
fn plate_psi(p: &PlateParams, drive: PlatePoint, resp: PlatePoint) -> f64 {
    (2.0 * PI * (resp.x_m - drive.x_m) / p.lx_m).rem_euclid(2.0 * PI)
}

/// The tails `Σ_{m > M} + Σ_{m < −M}` of the signed-order sum of `G_+ =
/// Σ_r c_r / (m − r)` with `z^m`, the orders whose `ω' < 0` (all of one
/// tail, by the caller's condition) with the conjugate loss: `ahead` and
/// `behind` are the half-lattice sums of `z` and `1/z`.
fn tails(
    forward: bool,
    cut: usize,
    psi: f64,
    ahead: &HalfSum,
    behind: &HalfSum,
    roots: &[C],
    res: &[C],
) -> C {
    let m1 = (cut + 1) as f64;
    let (mut hi, mut lo) = (C::new(0.0, 0.0), C::new(0.0, 0.0));
    for (&r, &c) in roots.iter().zip(res) {
        // The tail above takes the loss of ω' > 0 when Ω > 0, the one below
        // the conjugate; the other way round when Ω < 0.
        let (rh, ch, rl, cl) = if forward {
            (r, c, r.conj(), c.conj())
        } else {
            (r.conj(), c.conj(), r, c)
        };
        // Σ_{m≥M+1} z^m/(m − r) = z^{M+1} S_z(M + 1 − r).
        hi += ch * ahead.eval(C::new(m1, 0.0) - rh);
        // Σ_{m≤−M−1} z^m/(m − r) = −z^{−M−1} S_{1/z}(M + 1 + r).
        lo += cl * behind.eval(C::new(m1, 0.0) + rl);
    }
    let phase = (m1 * psi).rem_euclid(2.0 * PI);
    C::from_polar(1.0, phase) * hi - C::from_polar(1.0, -phase) * lo
}

/// One transverse order's signed-order sum `Σ_m e^{imψ} / D_mn(ω)` (m³/N)
/// at every separation `ψ` of `psis` and every bin (`[psi][bin]`; the
/// roots found once per bin for all of them), in closed form (every m, or with `cut = Some(M)` less the
/// tails `|m| > M`, which the caller sees to have one loss sign each), the
/// roots followed from bin to bin. Times `2 / l_x l_y` it is the order's
/// ground-frame receptance per unit transverse shape.
pub fn plate_order_sums(
    p: &PlateParams,
    n: usize,
    psis: &[f64],
    rot: Rotation,
    omegas_rad_s: &[f64],
    cut: Option<usize>,
    weight: Weight,
) -> Result<Vec<Vec<C>>> {
    let num = weight.numerator(&[C::new(1.0, 0.0)]);
    let om = rot.omega_rad_s;
    let psis: Vec<f64> = psis.iter().map(|x| x.rem_euclid(2.0 * PI)).collect();
    let halves: Vec<(HalfSum, HalfSum, HalfSum)> = psis
        .iter()
        .map(|&psi| (half_sum(psi, om), HalfSum::new(psi), HalfSum::new(-psi)))
        .collect();
    let mut track = RootTrack::default();
    let mut out = vec![Vec::with_capacity(omegas_rad_s.len()); psis.len()];
    for &omega_rad_s in omegas_rad_s {
        let d = plate_poly(p, n, rot, omega_rad_s);
        let roots = track.roots(&d);
        for ((o, &psi), (half, ahead, behind)) in out.iter_mut().zip(&psis).zip(&halves) {
            let (mut sum, res) = lattice_sum(&d, Some(&num), &roots, psi).map_err(|r| {
                error::invalid(
                    "plate",
                    format!(
                        "a root m = {r} of D_mn, n = {n}, at {} Hz",
                        omega_rad_s / (2.0 * PI)
                    ),
                    "lies on an order: an undamped resonance on this bin",
                )
            })?;
            sum += backward_correction(omega_rad_s, om, psi, half, &roots, &res, |m, loss| {
                weight.of(m) / plate_denominator_loss(p, m, n, rot, omega_rad_s, loss)
            });
            if let Some(m_cut) = cut {
                sum -= tails(om > 0.0, m_cut, psi, ahead, behind, &roots, &res);
            }
            o.push(sum);
        }
    }
    Ok(out)
}

/// The plate's closed forms per transverse order over the bins: every
/// signed m, or with `cut = Some(M)` every m less the tails `|m| > M`
/// ([`tails`]; the caller sees to `M + 1 > ω/|Ω|`).
fn plate_closed(
    p: &PlateParams,
    n_max: usize,
    drive: PlatePoint,
    resp: PlatePoint,
    rot: Rotation,
    omegas_rad_s: &[f64],
    cut: Option<usize>,
) -> Result<Vec<C>> {
    let psi = plate_psi(p, drive, resp);
    let material = rot.convective() != 0.0;
    let mut total = vec![C::new(0.0, 0.0); omegas_rad_s.len()];
    let mut total1 = total.clone();
    for n in 1..=n_max {
        let kn = p.k_n(n);
        let shape_y = (kn * resp.y_m).sin() * (kn * drive.y_m).sin();
        if shape_y == 0.0 {
            continue;
        }
        let sums = plate_order_sums(p, n, &[psi], rot, omegas_rad_s, cut, Weight::One)?;
        for (t, s) in total.iter_mut().zip(sums.into_iter().flatten()) {
            *t += s * shape_y;
        }
        if material {
            let sums = plate_order_sums(p, n, &[psi], rot, omegas_rad_s, cut, Weight::Order)?;
            for (t, s) in total1.iter_mut().zip(sums.into_iter().flatten()) {
                *t += s * shape_y;
            }
        }
    }
    let mut out = Vec::with_capacity(omegas_rad_s.len());
    for ((t, t1), &omega_rad_s) in total.iter().zip(&total1).zip(omegas_rad_s) {
        out.push(finite(
            "plate",
            omega_rad_s,
            rot.reading(omega_rad_s, *t, *t1) * (2.0 / (p.lx_m * p.ly_m)),
        )?);
    }
    Ok(out)
}

/// Which sum over the signed orders: `Σ G_n e^{inψ}` (`One`), or `Σ n G_n
/// e^{inψ}` (`Order`), the convective part of the material velocity
/// ([`Rotation::convective`]). Both by the same partial fractions: `n
/// num(n) / den(n)` stays proper (every model's numerator is at least two
/// degrees below its denominator).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Weight {
    /// Each term as it is.
    One,
    /// Each term times its signed order.
    Order,
}

impl Weight {
    /// The numerator polynomial (coefficients by rising power) of the
    /// weighted term, from the term's own.
    fn numerator(self, num: &[C]) -> Poly {
        match self {
            Weight::One => num.to_vec(),
            Weight::Order => poly_mul(num, &[C::new(0.0, 0.0), C::new(1.0, 0.0)]),
        }
    }

    /// The weight of the signed order `n`.
    pub fn of(self, n: i64) -> f64 {
        match self {
            Weight::One => 1.0,
            Weight::Order => n as f64,
        }
    }
}
