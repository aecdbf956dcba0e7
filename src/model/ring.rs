//! Thin ring on an elastic foundation with inflation pressure (docs/model.md §3).
//!
//! Per circumferential wavenumber n, `w = W cos nθ`, `v = V sin nθ`, the
//! equations reduce to `(S_n − ω² ρh I) [W, V]ᵀ = Q` with, in the source's
//! "prestress" form (`d = D/a⁴`, `k = K/a²`, `p = p0/a`, each damped):
//!
//! ```text
//! S_11 = d n⁴ + k + p (n² + 1) + k_r
//! S_22 = d n² + k n² + p (n² + 1) + k_θ
//! S_12 = d n³ + k n + 2 n p
//! ```
//!
//! and in the "follower" form `S_11 = d n⁴ + k + p (n² − 1) + k_r`,
//! `S_22 = d n² + k n² + k_θ`, `S_12 = d n³ + k n`.
//!
//! The radial mobility, force `F` at `θ*` spread over the width b:
//!
//! ```text
//! Y(θ; θ*) = (iω / (2π a b)) Σ_n ε_n G_n(ω) cos(n (θ − θ*)),
//! G_n = [(S_n − ω² ρh I)⁻¹]_11 = Σ_j v_j[0]² / (ρh (λ_j − ω²))
//! ```
//!
//! where `S_n v_j = λ_j ρh v_j`, `v_jᵀ v_j = 1` (complex symmetric, no
//! conjugate). The determinant of `S_n` is evaluated in a form with the
//! cancellation of `S_11 S_22 − S_12²` removed analytically, so that the
//! flexural eigenvalue `det / λ_extensional` keeps full f64 precision.

use super::{damped, freq_and_loss};
use crate::error::{self, Result};
use crate::modal::ModalSet;
use nalgebra::Matrix2;
use num_complex::Complex64;
use serde::{Deserialize, Serialize};

type C = Complex64;

/// Ring parameters, per unit area of belt, SI units, each stiffness-like
/// term with its own loss factor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RingParams {
    /// Mean radius of the belt, m.
    pub a_m: f64,
    /// Effective belt width, m.
    pub b_m: f64,
    /// Mass per unit area, kg/m².
    pub rho_h_kg_m2: f64,
    /// Bending stiffness `D = E h³ / (12 (1 − ν²))`, N m.
    pub d_nm: f64,
    /// Membrane stiffness `K = E h / (1 − ν²)`, N/m.
    pub k_n_m: f64,
    /// Inflation pressure, Pa.
    pub p0_pa: f64,
    /// Radial foundation stiffness (sidewalls), N/m³.
    pub kr_n_m3: f64,
    /// Tangential foundation stiffness (sidewalls), N/m³.
    pub ktheta_n_m3: f64,
    /// Loss factor of D.
    pub eta_d: f64,
    /// Loss factor of K.
    pub eta_k: f64,
    /// Loss factor of p0.
    pub eta_p0: f64,
    /// Loss factor of k_r.
    pub eta_kr: f64,
    /// Loss factor of k_θ.
    pub eta_ktheta: f64,
}

impl RingParams {
    /// The reference tire of docs/model.md §4.
    pub fn reference() -> Self {
        Self {
            a_m: 0.265,
            b_m: 0.095,
            rho_h_kg_m2: 12.3,
            d_nm: 27.6,
            k_n_m: 2.0e7,
            p0_pa: 2.0e5,
            kr_n_m3: 1.26e7,
            ktheta_n_m3: 7.1e6,
            eta_d: 0.30,
            eta_k: 0.05,
            eta_p0: 0.0,
            eta_kr: 0.10,
            eta_ktheta: 0.01,
        }
    }

    /// Checks every parameter; the error names the first bad one.
    pub fn validate(&self) -> Result<()> {
        error::positive("ring.a_m", self.a_m)?;
        error::positive("ring.b_m", self.b_m)?;
        error::positive("ring.rho_h_kg_m2", self.rho_h_kg_m2)?;
        error::positive("ring.d_nm", self.d_nm)?;
        error::positive("ring.k_n_m", self.k_n_m)?;
        error::non_negative("ring.p0_pa", self.p0_pa)?;
        error::non_negative("ring.kr_n_m3", self.kr_n_m3)?;
        error::non_negative("ring.ktheta_n_m3", self.ktheta_n_m3)?;
        for (name, eta) in [
            ("ring.eta_d", self.eta_d),
            ("ring.eta_k", self.eta_k),
            ("ring.eta_p0", self.eta_p0),
            ("ring.eta_kr", self.eta_kr),
            ("ring.eta_ktheta", self.eta_ktheta),
        ] {
            error::non_negative(name, eta)?;
        }
        Ok(())
    }

    /// Damped `d = D*/a⁴, k = K*/a², p = p0*/a, k_r*, k_θ*`.
    pub(crate) fn terms(&self) -> (C, C, C, C, C) {
        let a = self.a_m;
        (
            damped(self.d_nm, self.eta_d) / a.powi(4),
            damped(self.k_n_m, self.eta_k) / (a * a),
            damped(self.p0_pa, self.eta_p0) / a,
            damped(self.kr_n_m3, self.eta_kr),
            damped(self.ktheta_n_m3, self.eta_ktheta),
        )
    }
}

/// How the inflation pressure enters the ring equations.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PressureForm {
    /// The source's form: pressure as a prestress, in all three entries.
    #[default]
    Prestress,
    /// Pressure as a follower load: only `(p0/a)(n² − 1)` in `S_11`.
    Follower,
}

impl PressureForm {
    /// Name used in file metadata.
    pub fn name(self) -> &'static str {
        match self {
            PressureForm::Prestress => "prestress",
            PressureForm::Follower => "follower",
        }
    }
}

/// The complex symmetric stiffness matrix `S_n`, N/m³, as
/// `[S_11, S_12, S_22]`.
pub fn stiffness(p: &RingParams, form: PressureForm, n: usize) -> [C; 3] {
    let (d, k, pr, kr, kt) = p.terms();
    let nf = n as f64;
    let n2 = nf * nf;
    match form {
        PressureForm::Prestress => [
            d * n2 * n2 + k + pr * (n2 + 1.0) + kr,
            d * n2 * nf + k * nf + pr * (2.0 * nf),
            d * n2 + k * n2 + pr * (n2 + 1.0) + kt,
        ],
        PressureForm::Follower => [
            d * n2 * n2 + k + pr * (n2 - 1.0) + kr,
            d * n2 * nf + k * nf,
            d * n2 + k * n2 + kt,
        ],
    }
}

/// `det S_n = S_11 S_22 − S_12²`, expanded so that the terms that cancel
/// exactly (`d²`, `k²`, ...) never appear.
pub fn determinant(p: &RingParams, form: PressureForm, n: usize) -> C {
    let (d, k, pr, kr, kt) = p.terms();
    let [s11, _, s22] = stiffness(p, form, n);
    let nf = n as f64;
    let n2 = nf * nf;
    let q = (n2 - 1.0) * (n2 - 1.0);
    match form {
        PressureForm::Prestress => {
            (k + pr) * (d * n2 + pr) * q + kt * (d * n2 * n2 + k + pr * (n2 + 1.0)) + kr * s22
        }
        PressureForm::Follower => {
            d * k * (n2 * q) + pr * (d + k) * (n2 * (n2 - 1.0)) + kt * (s11 - kr) + kr * s22
        }
    }
}

/// The two branches of the ring per wavenumber.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Branch {
    /// n ≥ 1, lower: nearly inextensional bending.
    Flexural,
    /// n ≥ 1, upper: membrane stretching.
    Extensional,
    /// n = 0, tangential: rigid rotation on `k_θ`, not excited by a radial
    /// force.
    Rotation,
    /// n = 0, radial: uniform breathing.
    Breathing,
}

impl Branch {
    /// Name used in the modes CSV.
    pub fn name(self) -> &'static str {
        match self {
            Branch::Flexural => "flexural",
            Branch::Extensional => "extensional",
            Branch::Rotation => "rotation",
            Branch::Breathing => "breathing",
        }
    }
}

/// One eigenpair of the ring at wavenumber n.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingMode {
    /// Circumferential wavenumber n.
    pub n: usize,
    /// Which branch.
    pub branch: Branch,
    /// `Λ = λ / ρh`, rad²/s².
    pub eigenvalue: C,
    /// Eigenvector `[W, V]`, normalised `vᵀ v = 1` (no conjugate).
    pub vector: [C; 2],
}

/// The two eigenpairs of `S_n v = λ ρh v`, lower branch first.
pub fn eigenpairs(p: &RingParams, form: PressureForm, n: usize) -> [RingMode; 2] {
    let [s11, s12, s22] = stiffness(p, form, n);
    let rho = p.rho_h_kg_m2;
    let one = C::new(1.0, 0.0);
    let zero = C::new(0.0, 0.0);
    if n == 0 {
        // Decoupled: S_12 = 0.
        let breathing = RingMode {
            n,
            branch: Branch::Breathing,
            eigenvalue: s11 / rho,
            vector: [one, zero],
        };
        let rotation = RingMode {
            n,
            branch: Branch::Rotation,
            eigenvalue: s22 / rho,
            vector: [zero, one],
        };
        return if rotation.eigenvalue.re <= breathing.eigenvalue.re {
            [rotation, breathing]
        } else {
            [breathing, rotation]
        };
    }
    let half_tr = (s11 + s22) * 0.5;
    let half_diff = (s11 - s22) * 0.5;
    let mut root = (half_diff * half_diff + s12 * s12).sqrt();
    if (half_tr.conj() * root).re < 0.0 {
        root = -root;
    }
    let big = half_tr + root;
    let small = determinant(p, form, n) / big;
    let vector = |lambda: C| -> [C; 2] {
        // Of the two null vectors of S − λ, take the one with the larger
        // entries (no cancellation in S_ii − λ).
        let (a, b) = (s22 - lambda, s11 - lambda);
        let v = if a.norm() >= b.norm() {
            [a, -s12]
        } else {
            [-s12, b]
        };
        let norm = (v[0] * v[0] + v[1] * v[1]).sqrt();
        [v[0] / norm, v[1] / norm]
    };
    [
        RingMode {
            n,
            branch: Branch::Flexural,
            eigenvalue: small / rho,
            vector: vector(small),
        },
        RingMode {
            n,
            branch: Branch::Extensional,
            eigenvalue: big / rho,
            vector: vector(big),
        },
    ]
}

/// Every mode of the ring at or below `fmax_hz`, both branches of each
/// n = 0..=n_max (`None`: every n, until the flexural branch, which rises
/// with n, has passed `fmax_hz`), with its order, sorted by frequency.
pub fn modes_below(
    p: &RingParams,
    form: PressureForm,
    n_max: Option<usize>,
    fmax_hz: f64,
) -> Vec<(usize, RingMode)> {
    const EVERY_N: usize = 1_000_000;
    let n_last = n_max.unwrap_or_else(|| {
        (1..EVERY_N)
            .find(|&n| freq_and_loss(eigenpairs(p, form, n)[0].eigenvalue).0 > fmax_hz)
            .unwrap_or(EVERY_N)
    });
    let mut rows: Vec<(usize, RingMode, f64)> = Vec::new();
    for n in 0..=n_last {
        for mode in eigenpairs(p, form, n) {
            let f = freq_and_loss(mode.eigenvalue).0;
            if f <= fmax_hz {
                rows.push((n, mode, f));
            }
        }
    }
    rows.sort_by(|a, b| a.2.total_cmp(&b.2));
    rows.into_iter().map(|(n, m, _)| (n, m)).collect()
}

/// The radial mode of order n, the one a measured mode of order n means:
/// the flexural branch for n ≥ 1, the breathing mode at n = 0.
pub fn radial_mode(p: &RingParams, form: PressureForm, n: usize) -> RingMode {
    let [lower, upper] = eigenpairs(p, form, n);
    if n == 0 && lower.branch != Branch::Breathing {
        upper
    } else {
        lower
    }
}

/// Wavenumbers checked for stability when the sum runs over every n: past
/// them the bending term `D n⁴ / a⁴` outgrows any pressure term.
pub const STABILITY_ORDERS: usize = 1000;

/// Refuses a ring with a mode of `Re Λ < 0` (it would grow without bound:
/// the pressure overcomes the stiffness) or a negative modal loss factor
/// (`Im Λ < 0`, a mode that gains energy), for `n = 0..=n_max`; the error
/// names the order, the branch and the parameters responsible. Rigid-body
/// modes (`Λ = 0`, a ring without foundation) are legitimate.
pub fn check_stability(p: &RingParams, form: PressureForm, n_max: usize) -> Result<()> {
    for n in 0..=n_max {
        for mode in eigenpairs(p, form, n) {
            let l = mode.eigenvalue;
            if !(l.re.is_finite() && l.im.is_finite()) {
                return Err(error::invalid(
                    "ring",
                    format!("n = {n}, {}", mode.branch.name()),
                    "has a non-finite eigenvalue: the parameters (d_nm, k_n_m, p0_pa, kr_n_m3, ktheta_n_m3) exceed what f64 can hold",
                ));
            }
            let why = if l.re < 0.0 {
                "has Re Lambda < 0 (an unstable mode: the inflation pressure p0_pa overcomes the stiffness d_nm, k_n_m, kr_n_m3, ktheta_n_m3)"
            } else if l.im < 0.0 {
                "has a negative modal loss factor (a mode that gains energy; check eta_p0 and the loss factors against p0_pa)"
            } else {
                continue;
            };
            return Err(error::invalid(
                "ring",
                format!(
                    "n = {n}, {} branch, Lambda = {:.4e} + {:.4e}i rad^2/s^2, pressure form {}",
                    mode.branch.name(),
                    l.re,
                    l.im,
                    form.name()
                ),
                why,
            ));
        }
    }
    Ok(())
}

/// Drive and response angles, rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingPoints {
    /// Angle of the radial point force θ*, rad.
    pub drive_rad: f64,
    /// Angle of the radial response θ, rad.
    pub resp_rad: f64,
}

/// The residue factor `1 / (2π a b ρh)` (1/kg) that multiplies
/// `ε_n cos(n (θ − θ*)) v_0²`: the force spread over the belt width b,
/// docs/model.md §3.
pub fn residue_scale(p: &RingParams) -> f64 {
    1.0 / (2.0 * std::f64::consts::PI * p.a_m * p.b_m * p.rho_h_kg_m2)
}

/// The modal set of the ring, wavenumbers `0..=n_max`, two terms per n
/// (index `2 n + j`, j = 0 the lower branch).
pub fn modal_set(p: &RingParams, form: PressureForm, n_max: usize, pts: RingPoints) -> ModalSet {
    let mut set = ModalSet::with_capacity(2 * (n_max + 1));
    let scale = residue_scale(p);
    for n in 0..=n_max {
        let eps = super::neumann(n);
        let shape = eps * (n as f64 * (pts.resp_rad - pts.drive_rad)).cos() * scale;
        for mode in eigenpairs(p, form, n) {
            let w = mode.vector[0];
            set.push(mode.eigenvalue, w * w * shape);
        }
    }
    set
}

/// `G_n(ω) = [(S_n − ω² ρh I)⁻¹]_11` by the inverse of the 2×2 complex
/// matrix (nalgebra), m³/N: one order's radial receptance at any ω, which
/// the loaded tire's kernel sums over the orders (and the oracle of the
/// modal form, [`mobility_direct`]). NaN where the matrix is singular (an
/// undamped resonance).
pub fn g_inverse(p: &RingParams, form: PressureForm, n: usize, omega_rad_s: f64) -> C {
    let [s11, s12, s22] = stiffness(p, form, n);
    let mu = C::new(omega_rad_s * omega_rad_s * p.rho_h_kg_m2, 0.0);
    let a = Matrix2::new(s11 - mu, s12, s12, s22 - mu);
    a.try_inverse()
        .map(|inv| inv[(0, 0)])
        .unwrap_or(C::new(f64::NAN, f64::NAN))
}

/// The radial mobility summed from the direct 2×2 inverses, m/(N s).
pub fn mobility_direct(
    p: &RingParams,
    form: PressureForm,
    n_max: usize,
    pts: RingPoints,
    omega_rad_s: f64,
) -> C {
    let sum: C = (0..=n_max)
        .map(|n| {
            let eps = super::neumann(n);
            g_inverse(p, form, n, omega_rad_s)
                * (eps * (n as f64 * (pts.resp_rad - pts.drive_rad)).cos())
        })
        .sum();
    // G_n is per ρh: (S − ω² ρh I)⁻¹ carries the mass.
    C::new(0.0, omega_rad_s * residue_scale(p) * p.rho_h_kg_m2) * sum
}

/// Inextensional (K → ∞) flexural eigenvalue of docs/model.md §3, undamped,
/// rad²/s².
pub fn inextensional_eigenvalue(p: &RingParams, form: PressureForm, n: usize) -> f64 {
    let a = p.a_m;
    let n2 = (n * n) as f64;
    let q = (n2 - 1.0) * (n2 - 1.0);
    let pressure = match form {
        PressureForm::Prestress => p.p0_pa * q / a,
        PressureForm::Follower => p.p0_pa * n2 * (n2 - 1.0) / a,
    };
    (p.d_nm * n2 * q / a.powi(4) + pressure + p.kr_n_m3 * n2 + p.ktheta_n_m3)
        / (p.rho_h_kg_m2 * (n2 + 1.0))
}
