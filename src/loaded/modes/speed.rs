//! The loaded modes of the turning tire (docs/model.md §10): modal coupling
//! of the free tire's ground-frame poles with the contact springs.
//!
//! At speed the free receptance between the cells is, near its poles, a sum
//! over the signed orders' ground-frame poles `ω_k` (the time modes at speed
//! of docs/model.md §9, each with positive ground frequency):
//!
//! ```text
//! H(C_i ← C_j; ω) ≈ Σ_k r_k φ_k(i) ψ_k(j) / (ω − ω_k) + R(ω)
//! ```
//!
//! with `φ_k(i) = sin(k_n y_i) e^{ik_m x_i}`, `ψ_k(j) = sin(k_n y_j)
//! e^{−ik_m x_j}` on the plate (`e^{±inθ}` on the ring), `r_k` the order's
//! residue, and `R` the rest (the conjugate partners, the poles not kept),
//! taken at the middle of the band from the model's own ground-frame
//! receptances (`R = H − Σ_kept` there). With `f = −K_c u` at the cells the
//! loaded poles are the eigenvalues of
//!
//! ```text
//! W = diag(ω_k) − diag(r_k) Ψᵀ K'' Φ,   K'' = (K_c⁻¹ + R)⁻¹
//! ```
//!
//! over the kept poles. The patch no longer has the symmetry about its
//! centre at speed (the rotation breaks it); on the plate the tread centre's
//! remains, so the transverse orders' parities are coupled apart. Each
//! loaded mode is labelled by its dominant free pole (the largest share
//! `|x_k|² / Σ |x|²` of its eigenvector) with the second beside it.

use crate::error::{self, Result};
use crate::loaded::kernel::{self, At};
use crate::loaded::Loaded;
use crate::model::rolling::{self, Direction};
use crate::model::Model;
use nalgebra::DMatrix;
use num_complex::Complex64 as C;
use std::f64::consts::PI;

/// One free pole of the turning tire.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpeedFree {
    /// The signed circumferential order (the ring's n, the plate's m).
    pub order: i64,
    /// The transverse order (0 on the ring).
    pub trans: usize,
    /// The ring's branch (0 lower, 1 upper); 0 on the plate.
    pub branch: usize,
    /// Forward, backward or standing.
    pub direction: Direction,
    /// `ω_k`, the complex ground-frame frequency, rad/s.
    pub ground: C,
}

impl SpeedFree {
    /// Ground-frame natural frequency `√(Re ω²) / 2π`, Hz, and loss factor
    /// `Im ω² / Re ω²`.
    pub fn freq_and_loss(&self) -> (f64, f64) {
        omega_freq_and_loss(self.ground)
    }
}

/// `√(Re ω²) / 2π` (Hz) and `Im ω² / Re ω²` of a complex frequency.
pub fn omega_freq_and_loss(w: C) -> (f64, f64) {
    let w2 = w * w;
    let f = w2.re.max(0.0).sqrt() / (2.0 * PI);
    (f, if w2.re != 0.0 { w2.im / w2.re } else { 0.0 })
}

/// One loaded mode of the turning tire.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedLoadedMode {
    /// The complex ground-frame frequency, rad/s.
    pub omega: C,
    /// The dominant free pole and its share.
    pub free: usize,
    /// See `free`.
    pub share: f64,
    /// The free pole of the second-largest share (`None` alone).
    pub second: Option<(usize, f64)>,
}

/// The loaded modes of the turning tire and how they were found.
#[derive(Debug, Clone)]
pub struct SpeedLoadedModes {
    /// The free poles kept.
    pub free: Vec<SpeedFree>,
    /// Loaded modes up to the listing's frequency, by frequency.
    pub loaded: Vec<SpeedLoadedMode>,
    /// The cut-off of the kept poles, Hz.
    pub keep_hz: f64,
    /// Where the residual was taken, Hz.
    pub residual_hz: f64,
}

/// A pole with its shapes at the cells: `(free, r, φ, ψ)`.
type Pole = (SpeedFree, C, Vec<C>, Vec<C>);

/// The loaded modes of the turning tire with ground frequency up to
/// `fmax_hz`: the poles below [`super::KEEP_FACTOR`] `× fmax_hz` coupled,
/// the rest as the residual at `fmax_hz / 2`. A finite truncation only.
pub fn loaded_modes_at_speed(l: &Loaded, fmax_hz: f64) -> Result<SpeedLoadedModes> {
    if l.model.is_exact() {
        let key = match l.model {
            Model::Plate(_) => "truncation.plate_m_max",
            Model::Ring(_) => "truncation.ring_n_max",
        };
        return Err(error::invalid(
            key,
            "inf",
            "the loaded modes at speed couple the free tire's poles one by one: give a finite truncation",
        ));
    }
    let keep_hz = super::KEEP_FACTOR * fmax_hz;
    let w_keep = 2.0 * PI * keep_hz;
    let patch = l.patch();
    let cells = &patch.cells;
    let np = cells.len();
    let mut poles: Vec<Pole> = Vec::new();
    match &l.model {
        Model::Plate(pp) => {
            let p = &pp.params;
            let m_max = pp.m_max.finite_or(0) as i64;
            let scale = 2.0 / (p.lx_m * p.ly_m);
            for n in 1..=pp.n_max {
                if p.eigenvalue(0, n).re.sqrt() > 2.0 * w_keep {
                    break;
                }
                let kn = p.k_n(n);
                for m in -m_max..=m_max {
                    let Some(mode) = rolling::plate_mode(p, m, n, pp.rotation) else {
                        continue;
                    };
                    if mode.ground.re > w_keep {
                        continue;
                    }
                    let km = 2.0 * PI * m as f64 / p.lx_m;
                    let phi = cells
                        .iter()
                        .map(|c| C::from_polar((kn * c.trans_m).sin(), km * c.circ))
                        .collect();
                    let psi = cells
                        .iter()
                        .map(|c| C::from_polar((kn * c.trans_m).sin(), -km * c.circ))
                        .collect();
                    // The residue of 1 / D at the root, -1 / (2 rho_h lambda).
                    let r = -scale / (mode.rotating * (2.0 * p.rho_h_kg_m2));
                    let free = SpeedFree {
                        order: m,
                        trans: n,
                        branch: 0,
                        direction: mode.direction,
                        ground: mode.ground,
                    };
                    poles.push((free, r, phi, psi));
                }
            }
        }
        Model::Ring(rp) => {
            let p = &rp.params;
            let n_max = rp.n_max.finite_or(0) as i64;
            let scale = 1.0 / (2.0 * PI * p.a_m * p.b_m);
            for n in -n_max..=n_max {
                for mode in rolling::ring_modes(p, rp.form, n, rp.rotation) {
                    if mode.ground.re > w_keep {
                        continue;
                    }
                    let lam = mode.rotating;
                    let sign = if lam.re >= 0.0 { 1.0 } else { -1.0 };
                    let st = rolling::signed_terms(&rolling::ring_terms(p, rp.form, n), sign);
                    let (_, ddet, a22) =
                        rolling::ring_det_terms(&st, n, p.rho_h_kg_m2, rp.rotation, lam);
                    let phi = cells
                        .iter()
                        .map(|c| C::from_polar(1.0, n as f64 * c.circ))
                        .collect();
                    let psi = cells
                        .iter()
                        .map(|c| C::from_polar(1.0, -(n as f64) * c.circ))
                        .collect();
                    let free = SpeedFree {
                        order: n,
                        trans: 0,
                        branch: mode.branch,
                        direction: mode.direction,
                        ground: mode.ground,
                    };
                    poles.push((free, a22 / ddet * scale, phi, psi));
                }
            }
        }
    }
    super::check_budget(2 * poles.len() as u128, np)?;
    poles.sort_by(|a, b| a.0.ground.re.total_cmp(&b.0.ground.re));
    // Each pole's conjugate partner (the real system's response at −ω is
    // the conjugate): pole −conj ω_k, residue −conj r_k, shapes conjugated.
    // Coupled with the others, so that nothing resonant is left to the
    // residual; the loaded modes of negative frequency are their mirrors.
    let kept = poles.len();
    for q in 0..kept {
        let (f, r, phi, psi) = poles[q].clone();
        poles.push((
            SpeedFree {
                ground: -f.ground.conj(),
                ..f
            },
            -r.conj(),
            phi.iter().map(|x| x.conj()).collect(),
            psi.iter().map(|x| x.conj()).collect(),
        ));
    }
    // The residual at the middle of the band: the model's own receptances
    // less the kept poles' terms there.
    let w_c = PI * fmax_hz;
    let pairs = crate::loaded::cell_pairs(cells);
    let h = kernel::receptances(&l.model, &pairs, At::Bins(&[w_c]))?;
    let mut r = DMatrix::from_fn(np, np, |i, j| h[i * np + j][0]);
    for (q, (_, rk, phi, psi)) in poles.iter().enumerate() {
        if q % 256 == 0 {
            crate::cancel::check()?;
        }
        let inv = rk / (C::new(w_c, 0.0) - poles[q].0.ground);
        for i in 0..np {
            for j in 0..np {
                r[(i, j)] -= phi[i] * psi[j] * inv;
            }
        }
    }
    let k_eff = super::coupling::series(r, patch.spring, l.model.name())?;
    // Families: the plate's transverse parity (the tread centre's symmetry
    // survives the rotation); one on the ring.
    let mut families: std::collections::BTreeMap<bool, Vec<usize>> = Default::default();
    for (q, (f, ..)) in poles.iter().enumerate() {
        families
            .entry(f.trans != 0 && f.trans.is_multiple_of(2))
            .or_default()
            .push(q);
    }
    let w_top = 2.0 * PI * fmax_hz;
    use rayon::prelude::*;
    let per_family = families
        .into_values()
        .collect::<Vec<_>>()
        .into_par_iter()
        .map(|fam| family_modes(&poles, &fam, &k_eff, w_top))
        .collect::<Result<Vec<_>>>()?;
    let mut loaded: Vec<SpeedLoadedMode> = per_family.into_iter().flatten().collect();
    super::coupling::check_finite(
        &format!("loaded {} modes at speed", l.model.name()),
        "omega",
        loaded.iter().map(|m| m.omega),
    )?;
    loaded.sort_by(|a, b| a.omega.re.total_cmp(&b.omega.re));
    poles.truncate(kept);
    Ok(SpeedLoadedModes {
        free: poles.into_iter().map(|p| p.0).collect(),
        loaded,
        keep_hz,
        residual_hz: fmax_hz / 2.0,
    })
}

/// One family's loaded modes up to `w_top`: the eigenvalues of
/// `diag(ω_k) − diag(r_k) Ψᵀ K'' Φ` over its poles.
fn family_modes(
    poles: &[Pole],
    fam: &[usize],
    k_eff: &DMatrix<C>,
    w_top: f64,
) -> Result<Vec<SpeedLoadedMode>> {
    crate::cancel::check()?;
    let nb = fam.len();
    let np = k_eff.nrows();
    let phi = DMatrix::from_fn(np, nb, |i, b| poles[fam[b]].2[i]);
    let psi = DMatrix::from_fn(np, nb, |j, a| poles[fam[a]].3[j]);
    let mut w = -(psi.transpose() * k_eff * phi);
    for a in 0..nb {
        let rk = poles[fam[a]].1;
        for b in 0..nb {
            w[(a, b)] *= rk;
        }
        w[(a, a)] += poles[fam[a]].0.ground;
    }
    let (q, t) = super::coupling::schur(w, "loaded modes at speed", "coupled poles")?;
    let mut out = Vec::new();
    for k in 0..nb {
        let omega = t[(k, k)];
        if omega.re <= 0.0 || omega.re > w_top {
            continue;
        }
        let v = q.columns(0, k + 1) * super::coupling::triangular_eigenvector(&t, k);
        let total: f64 = v.iter().map(|x| x.norm_sqr()).sum();
        let mut by: Vec<usize> = (0..nb).collect();
        by.sort_by(|&a, &b| v[b].norm_sqr().total_cmp(&v[a].norm_sqr()));
        let share = |i: usize| {
            if total > 0.0 {
                v[i].norm_sqr() / total
            } else {
                0.0
            }
        };
        // A partner's share counts for its pole.
        let kept = poles.len() / 2;
        let mut shares: std::collections::BTreeMap<usize, f64> = Default::default();
        for &i in &by {
            *shares.entry(fam[i] % kept).or_default() += share(i);
        }
        let mut ranked: Vec<(usize, f64)> = shares.into_iter().collect();
        ranked.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
        out.push(SpeedLoadedMode {
            omega,
            free: ranked[0].0,
            share: ranked[0].1,
            second: ranked.get(1).copied(),
        });
    }
    Ok(out)
}

/// The free pole as the at-rest table's free mode would name it, for the
/// words of a table: `(circ, trans, branch name)`.
pub fn pole_words(model: &Model, f: &SpeedFree) -> String {
    match model {
        Model::Ring(_) => format!("{}{}", f.order, if f.branch == 0 { "l" } else { "u" }),
        Model::Plate(_) => format!("{},{}", f.order, f.trans),
    }
}
