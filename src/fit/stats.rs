//! Uncertainty at the optimum: covariance, standard errors, intervals,
//! correlations and the combinations the data pin down.
//!
//! With `J = ∂r/∂q` at the optimum (fit scales), thin SVD `J = U S Vᵀ`, the
//! covariance is
//!
//! ```text
//! C = c² (JᵀJ)⁻¹ (Jᵀ W J) (JᵀJ)⁻¹ = c² V S⁻¹ (Uᵀ W U) S⁻¹ Vᵀ
//! ```
//!
//! where residual `k` has variance `c² w_k` under the noise model
//! ([`super::objective`]); with equal weights this is `σ² (JᵀJ)⁻¹`.
//! `c = 1` when the residual scales are the known noise; otherwise
//! `ĉ² = Σ_k r_k² / w_k / (m − p)` from the residuals, and the 95 %
//! intervals take Student's t with `m − p` degrees of freedom. Singular
//! values below `10⁻¹⁰ s_max` are raised to it, so a direction the data do
//! not see gets a huge variance (and the parameters along it correlations
//! of ±1) rather than a division by zero.

use nalgebra::{DMatrix, DVector};

/// Singular values below this fraction of the largest are raised to it.
pub const RCOND: f64 = 1e-10;

/// The covariance of the fit-scale parameters and what it rests on.
#[derive(Debug, Clone)]
pub struct Covariance {
    /// `C`, fit scales.
    pub cov: DMatrix<f64>,
    /// `B` with `C = B Bᵀ` (`c V S⁻¹ Uᵀ W^{1/2}`, p × m): variances of
    /// combinations come from `‖Bᵀ g‖`, which keeps their precision where
    /// `C` spans many decades (a direction the data do not see).
    pub factor: DMatrix<f64>,
    /// `√C_ii`.
    pub se: Vec<f64>,
    /// Correlation matrix.
    pub corr: DMatrix<f64>,
    /// `c²`: 1 with known noise, else estimated (1 when it cannot be).
    pub c2: f64,
    /// `c²` was estimated from the residuals.
    pub estimated: bool,
    /// Residuals minus free parameters.
    pub dof: usize,
    /// The two-sided 95 % quantile used for intervals.
    pub t95: f64,
    /// Singular values of `J`, largest first.
    pub singular: Vec<f64>,
    /// `[(JᵀJ)⁻¹]_ii`, the curvature of the cost alone (no noise factor,
    /// no weights): the profile's quadratic limit is
    /// `ΔS = δq_i² / [(JᵀJ)⁻¹]_ii`.
    pub hinv_diag: Vec<f64>,
}

impl Covariance {
    /// The standard error of `gᵀ q` (a gradient on the fit scales).
    pub fn se_of(&self, g: &[f64]) -> f64 {
        let gv = DVector::from_column_slice(g);
        (self.factor.transpose() * gv).norm()
    }

    /// `C_ii / [(JᵀJ)⁻¹]_ii`: the cost rise, per unit squared standard
    /// error, of parameter `i`'s profile in its quadratic limit. It is `c²`
    /// with equal weights; with unequal ones it carries the sandwich, so
    /// that a profile's threshold `t² C_ii / [(JᵀJ)⁻¹]_ii` gives the Wald
    /// interval `± t √C_ii` wherever the cost is quadratic.
    pub fn profile_scale(&self, i: usize) -> f64 {
        let h = self.hinv_diag[i];
        if h > 0.0 && h.is_finite() {
            self.cov[(i, i)] / h
        } else {
            self.c2
        }
    }
}

/// Two-sided 95 % quantile of Student's t with `dof` degrees of freedom
/// (exact table to 30, then the Cornish–Fisher expansion).
pub fn t975(dof: usize) -> f64 {
    const TABLE: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160,
        2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056,
        2.052, 2.048, 2.045, 2.042,
    ];
    const Z: f64 = 1.959_963_984_540_054;
    match dof {
        0 => f64::INFINITY,
        1..=30 => TABLE[dof - 1],
        _ => {
            let n = dof as f64;
            let z3 = Z * Z * Z;
            let z5 = z3 * Z * Z;
            Z + (z3 + Z) / (4.0 * n) + (5.0 * z5 + 16.0 * z3 + 3.0 * Z) / (96.0 * n * n)
        }
    }
}

/// The covariance at the optimum from the Jacobian `j` (m × p), residuals
/// `r` and weights `w` (see the module doc).
pub fn covariance(j: &DMatrix<f64>, r: &DVector<f64>, w: &[f64], known: bool) -> Covariance {
    let (m, p) = j.shape();
    // Zero rows (weight 0) where there are fewer residuals than parameters,
    // so that V spans every direction.
    let rows = m.max(p);
    let mut jp = DMatrix::zeros(rows, p);
    jp.view_mut((0, 0), (m, p)).copy_from(j);
    let mut wp = vec![0.0; rows];
    wp[..m].copy_from_slice(w);
    let svd = jp.svd(true, true);
    let (u, vt) = (svd.u.expect("svd with u"), svd.v_t.expect("svd with v_t"));
    let s = &svd.singular_values;
    let s_max = s.iter().copied().fold(0.0, f64::max);
    let floor = if s_max > 0.0 { RCOND * s_max } else { 1e-300 };
    let dof = m.saturating_sub(p);
    let (c2, estimated) = if known {
        (1.0, false)
    } else if dof > 0 {
        let chi: f64 = r
            .iter()
            .zip(w)
            .filter(|(_, &wk)| wk > 0.0)
            .map(|(rk, wk)| rk * rk / wk)
            .sum();
        (chi / dof as f64, true)
    } else {
        (1.0, false)
    };
    // B = c V S⁻¹ Uᵀ W^{1/2}.
    let mut a = u.transpose();
    for (k, mut row) in a.row_iter_mut().enumerate() {
        row.scale_mut(c2.sqrt() / s[k].max(floor));
    }
    for (i, mut col) in a.column_iter_mut().enumerate() {
        col.scale_mut(wp[i].sqrt());
    }
    let factor = vt.transpose() * a;
    let hinv_diag: Vec<f64> = (0..p)
        .map(|i| {
            (0..vt.nrows())
                .map(|k| (vt[(k, i)] / s[k].max(floor)).powi(2))
                .sum()
        })
        .collect();
    let cov = &factor * factor.transpose();
    let se: Vec<f64> = (0..p).map(|i| factor.row(i).norm()).collect();
    let corr = DMatrix::from_fn(p, p, |a, b| {
        let d = se[a] * se[b];
        if a == b {
            1.0
        } else if d > 0.0 {
            (factor.row(a).dot(&factor.row(b)) / d).clamp(-1.0, 1.0)
        } else {
            0.0
        }
    });
    let mut singular: Vec<f64> = s.iter().copied().collect();
    singular.sort_by(|a, b| b.total_cmp(a));
    Covariance {
        cov,
        factor,
        se,
        corr,
        c2,
        estimated,
        dof,
        t95: if estimated {
            t975(dof)
        } else {
            t975(usize::MAX)
        },
        singular,
        hinv_diag,
    }
}

/// A local combination `Π p_j^{e_j}` (exponents normalised to `Σ |e_j| = 1`)
/// and its relative standard error.
#[derive(Debug, Clone, PartialEq)]
pub struct Monomial {
    /// Parameter index and exponent.
    pub terms: Vec<(usize, f64)>,
    /// Relative standard error of the combination.
    pub rel_se: f64,
}

/// The combinations of parameters `idx` that the data pin down: the left
/// singular vectors of their rows of the covariance factor, in relative
/// coordinates (`d ln p`, or `dp / p` for a loss factor, `scale[j]`
/// converting the fit scale), whose relative standard error is below
/// `pinned`, as monomials.
pub fn pinned_combinations(
    cov: &Covariance,
    idx: &[usize],
    scale: &[f64],
    pinned: f64,
) -> Vec<Monomial> {
    if idx.len() < 2 {
        return Vec::new();
    }
    let m = cov.factor.ncols();
    let sub = DMatrix::from_fn(idx.len(), m, |a, k| cov.factor[(idx[a], k)] * scale[idx[a]]);
    let svd = sub.svd(true, false);
    let u = svd.u.expect("svd with u");
    let mut out: Vec<Monomial> = Vec::new();
    for (k, &sigma) in svd.singular_values.iter().enumerate() {
        let v = u.column(k);
        let norm: f64 = v.iter().map(|x| x.abs()).sum();
        let rel = sigma / norm;
        if !(rel < pinned) {
            continue;
        }
        let big = v
            .iter()
            .copied()
            .fold(0.0f64, |a, x| if x.abs() > a.abs() { x } else { a });
        let sign = if big < 0.0 { -1.0 } else { 1.0 };
        let terms: Vec<(usize, f64)> = v
            .iter()
            .enumerate()
            .map(|(a, &x)| (idx[a], sign * x / norm))
            .filter(|(_, e)| e.abs() >= 0.02)
            .collect();
        if terms.len() >= 2 {
            out.push(Monomial { terms, rel_se: rel });
        }
    }
    out.sort_by(|a, b| a.rel_se.total_cmp(&b.rel_se));
    out
}
