//! Poles by the poly-reference least-squares complex frequency-domain
//! method (pLSCF, PolyMAX), docs/model.md §11.1.
//!
//! A right matrix-fraction model in `Ω_k = e^{−iω_k Δt}` with real
//! coefficients, `H_o(ω_k) ≈ Σ_r Ω_k^r β_{o,r} · [Σ_r Ω_k^r α_r]^{−1}`
//! (`β_{o,r}`: 1 × m, `α_r`: m × m, `α_p = I`), with `Δt = 1/(2 f_top)` so
//! that the band `[0, f_top]` maps onto the upper half of the unit circle
//! and real coefficients mirror it onto the lower half. Only the band's
//! bins enter. The numerator unknowns are eliminated from the real normal
//! equations, `M = Σ_o (T_o − S_oᵀ R⁻¹ S_o)`, and the constraint
//! `α_p = I` gives the denominator from `M`'s leading block. `R`, `S_o`
//! and `T_o` depend on `r − s` only (Toeplitz), so one pass over the data
//! at the highest order gives every order's matrices as leading blocks.
//!
//! Poles are the eigenvalues `Ω_r` of the block companion matrix,
//! `s_r = −ln(Ω_r)/Δt`. With several references a pole's participation
//! vector is the **left** null vector ℓ of `A(Ω_r) = Σ α_r Ω_r^r`
//! (`ℓᵀ A(Ω_r) = 0`): near the pole `A⁻¹ ≈ r ℓᵀ / (ℓᵀ A′ r (Ω − Ω_r))` with
//! `A r = 0`, so the residue of `H = B A⁻¹` is `(B r) ℓᵀ`, the shape `B r`
//! over the responses times the participation ℓ over the references
//! (Peeters et al. 2004: the block companion's left eigenvectors). With one
//! reference ℓ is a scalar, and each pole carries instead its shape, the
//! numerators `B_o(Ω_r)` over the responses (proportional to the residues).
//!
//! With more references than responses the model is fitted to `Hᵀ`
//! (references and responses swapped): the poles are the same, and the
//! matrices are sized by the smaller of the two, so that 3 accelerometers
//! and 79 hammer points cost what 3 references do.

use super::FrfSet;
use crate::error::{Error, Result};
use nalgebra::{DMatrix, Schur, SVD};
use num_complex::Complex64;

/// A pole of one model order.
#[derive(Debug, Clone, PartialEq)]
pub struct Pole {
    /// Laplace-domain pole `s = −σ + iω_d`, rad/s (`e^{st}`).
    pub s: Complex64,
    /// With several references the participation vector (length m); with
    /// one, the shape over the responses (length l). Compared between
    /// orders by MAC.
    pub vector: Vec<Complex64>,
}

/// The band the poles are estimated in: bins `lo..hi` of the FRFs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Band {
    /// First bin.
    pub lo: usize,
    /// One past the last bin.
    pub hi: usize,
    /// Lowest frequency, Hz.
    pub f_lo: f64,
    /// Highest frequency, Hz.
    pub f_hi: f64,
}

/// Which null vector of `A(Ω_r)` a pole's participation vector is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Null {
    /// `ℓᵀ A = 0`: the participation factors of `H = B A⁻¹` (the method's).
    Left,
    /// `A r = 0`: the vector that multiplies `B` into the shape, not the
    /// participation; kept to show in tests what it would do.
    Right,
}

/// The lag sums of one band, from which every model order up to the cap
/// is solved ([`Plscf::order`]).
pub struct Plscf {
    /// Responses and references of the model (swapped when the data has
    /// more references than responses).
    l: usize,
    m: usize,
    p_max: usize,
    dt: f64,
    band: Band,
    g0: Vec<f64>,
    lags: Vec<(Vec<f64>, Vec<f64>)>,
    null: Null,
}

impl Plscf {
    /// The lag sums of `band` for model orders up to `max_order`.
    pub fn new(frf: &FrfSet, band: Band, max_order: usize) -> Result<Plscf> {
        Self::with_null(frf, band, max_order, Null::Left)
    }

    /// [`Plscf::new`] with the participation vectors taken as `null`.
    pub fn with_null(frf: &FrfSet, band: Band, max_order: usize, null: Null) -> Result<Plscf> {
        let swap = frf.n_ref > frf.n_resp;
        let (l, m) = if swap {
            (frf.n_ref, frf.n_resp)
        } else {
            (frf.n_resp, frf.n_ref)
        };
        // Curve (o, i) of the model: (o, i) of the data, or (i, o) swapped.
        let curve = |o: usize, i: usize| {
            let c = if swap {
                frf.curve(i, o)
            } else {
                frf.curve(o, i)
            };
            &c[band.lo..band.hi]
        };
        let p_max = max_order;
        let dt = 0.5 / band.f_hi;
        let phases: Vec<f64> = frf.freqs_hz[band.lo..band.hi]
            .iter()
            .map(|f| 2.0 * std::f64::consts::PI * f * dt)
            .collect();
        // Scale the data to order 1 (the normal equations square it).
        let scale = (0..l)
            .flat_map(|o| (0..m).map(move |i| (o, i)))
            .flat_map(|(o, i)| curve(o, i).iter().map(|h| h.norm()))
            .fold(0.0_f64, f64::max);
        if !(scale > 0.0 && scale.is_finite()) {
            return Err(Error::Identification(format!(
                "the FRFs are zero over {}–{} Hz: nothing to identify",
                band.f_lo, band.f_hi
            )));
        }
        let nd = 2 * p_max + 1;
        // The band's data, scaled: h[(o * m + i)][k].
        let h: Vec<Vec<Complex64>> = (0..l * m)
            .map(|c| curve(c / m, c % m).iter().map(|v| v / scale).collect())
            .collect();
        // Per lag d − p_max, with e_k = exp(i phase_k (d − p_max)): Σ e_k,
        // Σ e_k H_oj and Σ e_k conj(H_oi) H_oj, real parts (all the real
        // normal equations use), one row of e at a time, lags in parallel.
        let lags: Vec<(f64, Vec<f64>, Vec<f64>)> = {
            use rayon::prelude::*;
            (0..nd)
                .into_par_iter()
                .map(|d| {
                    crate::cancel::check()?;
                    let dd = d as f64 - p_max as f64;
                    let e: Vec<Complex64> = phases
                        .iter()
                        .map(|&ph| Complex64::from_polar(1.0, ph * dd))
                        .collect();
                    let g0: f64 = e.iter().map(|v| v.re).sum();
                    let mut g = vec![0.0; l * m];
                    let mut q = vec![0.0; l * m * m];
                    for o in 0..l {
                        for j in 0..m {
                            let hj = &h[o * m + j];
                            g[o * m + j] = e.iter().zip(hj).map(|(a, b)| (a * b).re).sum();
                            for i in 0..m {
                                let hi = &h[o * m + i];
                                q[(o * m + i) * m + j] = e
                                    .iter()
                                    .zip(hi.iter().zip(hj))
                                    .map(|(a, (x, y))| (a * x.conj() * y).re)
                                    .sum();
                            }
                        }
                    }
                    Ok((g0, g, q))
                })
                .collect::<Result<_>>()?
        };
        let g0 = lags.iter().map(|x| x.0).collect();
        let lags = lags.into_iter().map(|x| (x.1, x.2)).collect();
        Ok(Plscf {
            l,
            m,
            p_max,
            dt,
            band,
            g0,
            lags,
            null,
        })
    }

    /// The highest model order the lag sums hold.
    pub fn max_order(&self) -> usize {
        self.p_max
    }

    /// The poles of model order `p` (`1..=max_order`) that are stable,
    /// underdamped and in the band (`0 < ζ < 1/√2`, `f_lo ≤ ω_d/2π ≤
    /// f_hi`), by frequency.
    pub fn order(&self, p: usize) -> Result<Vec<Pole>> {
        crate::cancel::check()?;
        let (l, m, p_max, dt, band) = (self.l, self.m, self.p_max, self.dt, self.band);
        let g = |o: usize, j: usize, d: usize| self.lags[d].0[o * m + j];
        let q = |o: usize, i: usize, j: usize, d: usize| self.lags[d].1[(o * m + i) * m + j];
        let at = |r: usize, s: usize| p_max + r - s; // index of lag r − s
        let nn = p + 1;
        // R⁺ = W Wᵀ from the eigenpairs of R above 1e-13 of the largest: on
        // a narrow arc the monomials' Gram matrix loses rank at high orders,
        // and the directions it loses are left out rather than amplified.
        let r_mat = DMatrix::from_fn(nn, nn, |r, s| self.g0[at(r, s)]);
        let eig = r_mat.symmetric_eigen();
        let top = eig.eigenvalues.max();
        let keep: Vec<usize> = (0..nn)
            .filter(|&i| eig.eigenvalues[i] > 1e-13 * top)
            .collect();
        let w = DMatrix::from_fn(nn, keep.len(), |r, c| {
            eig.eigenvectors[(r, keep[c])] / eig.eigenvalues[keep[c]].sqrt()
        });
        let nm = m * nn;
        let mut big = DMatrix::<f64>::zeros(nm, nm);
        let mut w_all = Vec::with_capacity(if m == 1 { l } else { 0 });
        for o in 0..l {
            let s_o = DMatrix::from_fn(nn, nm, |r, c| -g(o, c % m, at(r, c / m)));
            let t_o = DMatrix::from_fn(nm, nm, |a, b| q(o, a % m, b % m, at(a / m, b / m)));
            let z_o = w.transpose() * &s_o;
            big += t_o - z_o.transpose() * &z_o;
            if m == 1 {
                // R⁺ S_o
                w_all.push(&w * z_o);
            }
        }
        let n = m * p;
        let a = big.view((0, 0), (n, n)).into_owned();
        let b = big.view((0, n), (n, m)).into_owned();
        // No poles at an order whose equations do not solve: the entry
        // stays (empty), so that entry p − 1 is always order p.
        let Some(svd) = SVD::try_new(a, true, true, f64::EPSILON, 10_000) else {
            return Ok(Vec::new());
        };
        let tol = svd.singular_values.max() * 1e-14;
        let Ok(sol) = svd.solve(&(-b), tol) else {
            return Ok(Vec::new());
        };
        // theta = [α_0; …; α_{p−1}; I].
        let mut theta = DMatrix::<f64>::zeros(n + m, m);
        theta.view_mut((0, 0), (n, m)).copy_from(&sol);
        for i in 0..m {
            theta[(n + i, i)] = 1.0;
        }
        let mut comp = DMatrix::<f64>::zeros(n, n);
        for i in 0..n - m {
            comp[(i, i + m)] = 1.0;
        }
        for a_ in 0..m {
            for c in 0..n {
                comp[(n - m + a_, c)] = -theta[(c, a_)];
            }
        }
        let Some(schur) = Schur::try_new(comp, f64::EPSILON, 10_000) else {
            return Ok(Vec::new());
        };
        let zs = schur.complex_eigenvalues();
        let betas: Vec<DMatrix<f64>> = w_all.iter().map(|w| -(w * &theta)).collect();
        let mut kept = Vec::new();
        for &z in zs.iter() {
            if !(z.norm() > 0.0) || !z.is_finite() {
                continue;
            }
            let s = -z.ln() / dt;
            let f_d = s.im / (2.0 * std::f64::consts::PI);
            let zeta = -s.re / s.norm();
            if !(f_d >= band.f_lo
                && f_d <= band.f_hi
                && zeta > 0.0
                && zeta < std::f64::consts::FRAC_1_SQRT_2)
            {
                continue;
            }
            let vector = if m == 1 {
                let powers: Vec<Complex64> = (0..nn).map(|r| z.powu(r as u32)).collect();
                betas
                    .iter()
                    .map(|beta| (0..nn).map(|r| powers[r] * beta[(r, 0)]).sum())
                    .collect()
            } else {
                participation(&theta, z, m, p, self.null)
            };
            kept.push(Pole { s, vector });
        }
        kept.sort_by(|a, b| a.s.im.total_cmp(&b.s.im));
        Ok(kept)
    }
}

/// The participation vector of the pole `z`: the left (or, asked for,
/// the right) null vector of `A(z) = Σ_r α_r z^r` (m × m).
fn participation(
    theta: &DMatrix<f64>,
    z: Complex64,
    m: usize,
    p: usize,
    null: Null,
) -> Vec<Complex64> {
    let mut a = DMatrix::<Complex64>::zeros(m, m);
    let mut zr = Complex64::ONE;
    for r in 0..=p {
        for i in 0..m {
            for j in 0..m {
                a[(i, j)] += theta[(r * m + i, j)] * zr;
            }
        }
        zr *= z;
    }
    // With A = U Σ Vᴴ (singular values descending): ℓᵀ A = 0 for ℓ the
    // conjugate of U's last column; A r = 0 for r Vᴴ's last row, conjugated.
    let svd = a.svd(null == Null::Left, null == Null::Right);
    match (null, svd.u, svd.v_t) {
        (Null::Left, Some(u), _) => (0..m).map(|i| u[(i, m - 1)].conj()).collect(),
        (Null::Right, _, Some(vt)) => (0..m).map(|j| vt[(m - 1, j)].conj()).collect(),
        _ => vec![Complex64::ONE; m],
    }
}
