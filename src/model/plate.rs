//! Orthotropic thin plate under tension on a Winkler foundation, periodic in
//! the circumferential direction `x ∈ [0, l_x)` and simply supported at
//! `y = 0` and `y = l_y` (docs/model.md §2).
//!
//! Mode (m, n), `k_m = 2π m / l_x`, `k_n = π n / l_y`:
//!
//! ```text
//! S_mn = T_x* k_m² + T_y* k_n² + B_x* k_m⁴ + 2 B_xy* k_m² k_n² + B_y* k_n⁴ + s*
//! Λ_mn = S_mn / ρh                                   (starred: X (1 + iη_X))
//! ```
//!
//! Transfer mobility, force at `(x0, y0)`, response at `(x, y)`:
//!
//! ```text
//! Y = (2iω / (ρh l_x l_y)) Σ_n Σ_m ε_m c_m sin(k_n y) sin(k_n y0) / (Λ_mn − ω²)
//! ```
//!
//! with `ε_0 = 1`, `ε_m = 2`, and `c_m = cos(k_m (x − x0))` in the full
//! (cos + sin, rotation invariant) basis or `c_m = cos(k_m x) cos(k_m x0)`
//! in the source's cosine-only basis.

use super::{cos_pi, damped, sin_pi};
use crate::error::{self, Result};
use crate::modal::ModalSet;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Plate parameters, SI units, each stiffness-like term with its own loss
/// factor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlateParams {
    /// Circumference (periodic length), m.
    pub lx_m: f64,
    /// Width across the tread, m.
    pub ly_m: f64,
    /// Mass per unit area, kg/m².
    pub rho_h_kg_m2: f64,
    /// Circumferential membrane tension, N/m.
    pub tx_n_m: f64,
    /// Transverse membrane tension, N/m.
    pub ty_n_m: f64,
    /// Circumferential bending stiffness, N m.
    pub bx_nm: f64,
    /// Transverse bending stiffness, N m.
    pub by_nm: f64,
    /// Cross (twisting) stiffness, N m; `2 B_xy` multiplies the mixed term.
    pub bxy_nm: f64,
    /// Foundation (bedding) stiffness, N/m³.
    pub s_n_m3: f64,
    /// Loss factor of `T_x`.
    pub eta_tx: f64,
    /// Loss factor of `T_y`.
    pub eta_ty: f64,
    /// Loss factor of `B_x`.
    pub eta_bx: f64,
    /// Loss factor of `B_y`.
    pub eta_by: f64,
    /// Loss factor of `B_xy`.
    pub eta_bxy: f64,
    /// Loss factor of `s`.
    pub eta_s: f64,
}

impl PlateParams {
    /// The reference tire of docs/model.md §4.
    pub fn reference() -> Self {
        Self {
            lx_m: 2.0 * PI * 0.265,
            ly_m: 0.19,
            rho_h_kg_m2: 12.3,
            tx_n_m: 5.3e4,
            ty_n_m: 5.0e3,
            bx_nm: 10.5,
            by_nm: 60.0,
            bxy_nm: 25.0,
            s_n_m3: 3.2e6,
            eta_tx: 0.12,
            eta_ty: 0.12,
            eta_bx: 0.08,
            eta_by: 0.08,
            eta_bxy: 0.08,
            eta_s: 0.05,
        }
    }

    /// Checks every parameter; the error names the first bad one.
    pub fn validate(&self) -> Result<()> {
        error::positive("plate.lx_m", self.lx_m)?;
        error::positive("plate.ly_m", self.ly_m)?;
        error::positive("plate.rho_h_kg_m2", self.rho_h_kg_m2)?;
        error::non_negative("plate.tx_n_m", self.tx_n_m)?;
        error::non_negative("plate.ty_n_m", self.ty_n_m)?;
        error::positive("plate.bx_nm", self.bx_nm)?;
        error::positive("plate.by_nm", self.by_nm)?;
        error::non_negative("plate.bxy_nm", self.bxy_nm)?;
        error::non_negative("plate.s_n_m3", self.s_n_m3)?;
        for (name, eta) in [
            ("plate.eta_tx", self.eta_tx),
            ("plate.eta_ty", self.eta_ty),
            ("plate.eta_bx", self.eta_bx),
            ("plate.eta_by", self.eta_by),
            ("plate.eta_bxy", self.eta_bxy),
            ("plate.eta_s", self.eta_s),
        ] {
            error::non_negative(name, eta)?;
        }
        Ok(())
    }

    /// The radius of the circle the circumference closes, `l_x / 2π`, m:
    /// a rolling plate turns at `Ω = V / radius`.
    pub fn radius_m(&self) -> f64 {
        self.lx_m / (2.0 * PI)
    }

    /// Circumferential wavenumber `k_m = 2π m / l_x`, rad/m.
    pub fn k_m(&self, m: usize) -> f64 {
        2.0 * PI * m as f64 / self.lx_m
    }

    /// Transverse wavenumber `k_n = π n / l_y`, rad/m.
    pub fn k_n(&self, n: usize) -> f64 {
        PI * n as f64 / self.ly_m
    }

    /// Complex modal stiffness `S(k_x, k_y)`, N/m³, at any wavenumbers.
    pub fn stiffness(&self, kx: f64, ky: f64) -> Complex64 {
        let (kx2, ky2) = (kx * kx, ky * ky);
        damped(self.tx_n_m, self.eta_tx) * kx2
            + damped(self.ty_n_m, self.eta_ty) * ky2
            + damped(self.bx_nm, self.eta_bx) * (kx2 * kx2)
            + damped(self.bxy_nm, self.eta_bxy) * (2.0 * kx2 * ky2)
            + damped(self.by_nm, self.eta_by) * (ky2 * ky2)
            + damped(self.s_n_m3, self.eta_s)
    }

    /// Complex eigenvalue `Λ_mn = S_mn / ρh`, rad²/s².
    pub fn eigenvalue(&self, m: usize, n: usize) -> Complex64 {
        self.stiffness(self.k_m(m), self.k_n(n)) / self.rho_h_kg_m2
    }

    /// Whether transverse order n is seen by a force at `y0_m` and a
    /// response at `y_m`: `sin(k_n y) sin(k_n y0) ≠ 0`, reduced exactly, so
    /// that the even orders at the belt centre are nodes (docs/model.md §2.2).
    pub fn order_seen(&self, n: usize, y_m: f64, y0_m: f64) -> bool {
        let nf = n as f64;
        let f = sin_pi(nf * (y_m / self.ly_m)) * sin_pi(nf * (y0_m / self.ly_m));
        f.abs() > 1e-9
    }

    /// Cut-on frequency of transverse order n, Hz (see [`Self::cut_on_rad_s`]).
    pub fn cut_on_hz(&self, n: usize) -> f64 {
        self.cut_on_rad_s(n) / (2.0 * PI)
    }

    /// Cut-on angular frequency of transverse order n (docs/model.md §2.2),
    /// undamped, rad/s.
    pub fn cut_on_rad_s(&self, n: usize) -> f64 {
        let kn = self.k_n(n);
        let kn2 = kn * kn;
        ((self.s_n_m3 + self.ty_n_m * kn2 + self.by_nm * kn2 * kn2) / self.rho_h_kg_m2).sqrt()
    }
}

/// Circumferential basis of the plate modes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Basis {
    /// Both members of each degenerate pair, `cos(k_m x)` and `sin(k_m x)`:
    /// rotation invariant, correct for any drive point.
    #[default]
    Full,
    /// The source's cosine family only, `cos(k_m x)`: reproduces the paper,
    /// exact only when drive and response lie on `x = 0` or `x = l_x / 2`.
    Cos,
}

impl Basis {
    /// The basis as a cosine series in `k_m (x − x_s)` around the
    /// circumference, for a force at `drive`: the series origin `x_s` and
    /// order m's factor that joins the residues. Full basis:
    /// `cos(k_m (x − x0))`, origin x0, factor 1; cosine basis:
    /// `cos(k_m x) cos(k_m x0)`, origin 0, factor `cos(k_m x0)`.
    pub fn series_origin_m(self, drive: PlatePoint) -> f64 {
        match self {
            Basis::Full => drive.x_m,
            Basis::Cos => 0.0,
        }
    }

    /// Order m's factor of [`Self::series_origin_m`]'s series.
    pub fn series_factor(self, p: &PlateParams, m: usize, drive: PlatePoint) -> f64 {
        match self {
            Basis::Full => 1.0,
            Basis::Cos => cos_pi(2.0 * m as f64 * (drive.x_m / p.lx_m)),
        }
    }
}

/// A point on the plate, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlatePoint {
    /// Circumferential coordinate, m.
    pub x_m: f64,
    /// Transverse coordinate, m, `0 ≤ y ≤ l_y`.
    pub y_m: f64,
}

/// Truncation: circumferential orders `m = 0..=m_max`, transverse orders
/// `n = 1..=n_max`; `(m_max + 1) n_max` distinct (m, n) pairs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Truncation {
    /// Highest circumferential order kept.
    pub m_max: usize,
    /// Highest transverse order kept (≥ 1).
    pub n_max: usize,
}

impl Truncation {
    /// Number of (m, n) pairs, the number of modal-set terms; `None` on
    /// overflow.
    pub fn n_pairs(&self) -> Option<usize> {
        self.m_max.checked_add(1)?.checked_mul(self.n_max)
    }
}

/// Checks that a point lies on the plate; `what` names it in the error.
pub fn check_point(p: &PlateParams, point: PlatePoint, what: &str) -> Result<()> {
    error::finite(&format!("{what}.x_m"), point.x_m)?;
    if !(point.y_m.is_finite() && (0.0..=p.ly_m).contains(&point.y_m)) {
        return Err(error::invalid(
            &format!("{what}.y_m"),
            point.y_m,
            &format!("must lie on the plate, 0 <= y <= l_y = {} m", p.ly_m),
        ));
    }
    Ok(())
}

/// The circumferential factor `ε_m c_m` for every m in `0..=m_max`.
fn circ_factors(
    p: &PlateParams,
    m_max: usize,
    basis: Basis,
    drive: PlatePoint,
    resp: PlatePoint,
) -> Vec<f64> {
    (0..=m_max)
        .map(|m| {
            // cos(k_m x) = cos(π · 2m x / l_x), reduced exactly.
            let mf = 2.0 * m as f64;
            let eps = super::neumann(m);
            let c = match basis {
                Basis::Full => cos_pi(mf * ((resp.x_m - drive.x_m) / p.lx_m)),
                Basis::Cos => cos_pi(mf * (resp.x_m / p.lx_m)) * cos_pi(mf * (drive.x_m / p.lx_m)),
            };
            eps * c
        })
        .collect()
}

/// The transverse factor `sin(k_n y) sin(k_n y0)` for every n in `1..=n_max`
/// (index 0 is n = 1).
fn trans_factors(p: &PlateParams, n_max: usize, drive: PlatePoint, resp: PlatePoint) -> Vec<f64> {
    (1..=n_max)
        .map(|n| {
            // sin(k_n y) = sin(π · n y / l_y), reduced exactly: the nodes of
            // the even orders at the belt centre are exact zeros.
            let nf = n as f64;
            sin_pi(nf * (resp.y_m / p.ly_m)) * sin_pi(nf * (drive.y_m / p.ly_m))
        })
        .collect()
}

/// The residue factor `2 / (ρh l_x l_y)` (1/kg) that multiplies the shape
/// factors `ε_m c_m sin(k_n y) sin(k_n y0)`: both members of a degenerate
/// pair (modal mass `ρh l_x l_y / 4` each) or the m = 0 shape (modal mass
/// `ρh l_x l_y / 2`), docs/model.md §2.
pub fn residue_scale(p: &PlateParams) -> f64 {
    2.0 / (p.rho_h_kg_m2 * p.lx_m * p.ly_m)
}

/// The free circumferential wavenumber (rad/m, the propagating root of the
/// dispersion relation of docs/model.md §2.2) of transverse order n at
/// `omega_rad_s`, undamped; `None` below that order's cut-on.
pub fn free_wavenumber(p: &PlateParams, n: usize, omega_rad_s: f64) -> Option<f64> {
    let kn2 = p.k_n(n).powi(2);
    let rhs =
        p.rho_h_kg_m2 * omega_rad_s * omega_rad_s - p.s_n_m3 - p.ty_n_m * kn2 - p.by_nm * kn2 * kn2;
    if rhs <= 0.0 {
        return None;
    }
    let b = p.tx_n_m + 2.0 * p.bxy_nm * kn2;
    // k² = (−b + √(b² + 4 B_x rhs)) / (2 B_x), written without cancellation.
    let k2 = 2.0 * rhs / (b + (b * b + 4.0 * p.bx_nm * rhs).sqrt());
    Some(k2.sqrt())
}

/// The modal set of the plate for one drive and one response point.
///
/// Terms are ordered n-major: index `(n − 1) (m_max + 1) + m`. Each (m, n)
/// pair is one term; for `m ≥ 1` its residue already sums both members of
/// the degenerate pair. The residues are real.
pub fn modal_set(
    p: &PlateParams,
    trunc: Truncation,
    basis: Basis,
    drive: PlatePoint,
    resp: PlatePoint,
) -> ModalSet {
    let cm = circ_factors(p, trunc.m_max, basis, drive, resp);
    let sn = trans_factors(p, trunc.n_max, drive, resp);
    let scale = residue_scale(p);
    let mut set = ModalSet::with_capacity(cm.len() * sn.len());
    for (i, s) in sn.iter().enumerate() {
        let n = i + 1;
        for (m, c) in cm.iter().enumerate() {
            set.push(p.eigenvalue(m, n), Complex64::new(scale * c * s, 0.0));
        }
    }
    set
}

/// The mobility written as docs/model.md writes it, a double sum evaluated
/// term by term at one angular frequency. An oracle for tests; the engine
/// goes through [`modal_set`].
pub fn mobility_direct(
    p: &PlateParams,
    trunc: Truncation,
    basis: Basis,
    drive: PlatePoint,
    resp: PlatePoint,
    omega_rad_s: f64,
) -> Complex64 {
    let w2 = omega_rad_s * omega_rad_s;
    let mut sum = Complex64::new(0.0, 0.0);
    for n in 1..=trunc.n_max {
        let kn = p.k_n(n);
        let shape_y = (kn * resp.y_m).sin() * (kn * drive.y_m).sin();
        for m in 0..=trunc.m_max {
            let km = p.k_m(m);
            let shape_x = match basis {
                Basis::Full if m == 0 => 1.0,
                Basis::Full => {
                    2.0 * ((km * resp.x_m).cos() * (km * drive.x_m).cos()
                        + (km * resp.x_m).sin() * (km * drive.x_m).sin())
                }
                Basis::Cos if m == 0 => 1.0,
                Basis::Cos => 2.0 * (km * resp.x_m).cos() * (km * drive.x_m).cos(),
            };
            sum += shape_x * shape_y / (p.eigenvalue(m, n) - w2);
        }
    }
    Complex64::new(0.0, omega_rad_s * residue_scale(p)) * sum
}

/// One plate mode for the mode table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateMode {
    /// Circumferential order m.
    pub m: usize,
    /// Transverse order n.
    pub n: usize,
    /// Complex eigenvalue, rad²/s².
    pub eigenvalue: Complex64,
}

/// The plate modes with natural frequency up to `fmax_hz`, within the
/// truncation, sorted by frequency.
pub fn modes_below(p: &PlateParams, trunc: Truncation, fmax_hz: f64) -> Vec<PlateMode> {
    let w2_max = (2.0 * PI * fmax_hz).powi(2);
    let mut out = Vec::new();
    for n in 1..=trunc.n_max {
        for m in 0..=trunc.m_max {
            let lambda = p.eigenvalue(m, n);
            if lambda.re > w2_max {
                // Λ grows with m at fixed n.
                break;
            }
            out.push(PlateMode {
                m,
                n,
                eigenvalue: lambda,
            });
        }
    }
    out.sort_by(|a, b| a.eigenvalue.re.total_cmp(&b.eigenvalue.re));
    out
}
