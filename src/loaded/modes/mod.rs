//! The loaded tire's modes (docs/model.md §10): modal coupling of the free
//! modes below a cut-off with the contact springs, the free modes above it
//! kept as the static residual in series with the springs, each loaded
//! eigenvalue then refined as a zero of `det(H(C, C; λ) + K_c⁻¹)` with the
//! model's own receptances at complex `λ` (an independent check, with no
//! modal truncation).
//!
//! In mass-normalised free modes `φ_r` the loaded eigenproblem is
//! `(diag(Λ) + Φ_Cᵀ K' Φ_C) v = λ v` with `K' = (K_c⁻¹ + R_CC)⁻¹`, `R_CC` the
//! static receptance of the free modes not kept. The coupling matrix splits
//! into blocks of modes that the patch couples (the families even and odd
//! about the patch, and on the plate about the tread centre); a mode whose
//! shape vanishes at every cell is a block of its own and keeps its pole.

mod coupling;
mod refine;
pub mod speed;

use super::kernel;
use super::Loaded;
use crate::error::{self, Result};
use crate::model::{plate, ring, sin_pi};
use crate::model::{Model, Order, Strategy};
use coupling::{
    continuation_by_rank, dense_family, family, static_springs, windowed_family, Found, Labels,
    DENSE_MAX,
};
use nalgebra::DMatrix;
use num_complex::Complex64 as C;
use refine::{family_basis, refine, CellVector};
use std::f64::consts::PI;

/// Free modes are kept up to this multiple of the highest frequency listed.
pub const KEEP_FACTOR: f64 = 2.5;

/// A member of a degenerate pair about the patch centre.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Member {
    /// Order 0: a single mode.
    Single,
    /// `cos(k (s − s_c))`: even about the patch centre.
    Even,
    /// `sin(k (s − s_c))`: odd about the patch centre.
    Odd,
}

impl Member {
    /// `single`, `even` or `odd`.
    pub fn name(self) -> &'static str {
        match self {
            Member::Single => "single",
            Member::Even => "even",
            Member::Odd => "odd",
        }
    }
}

/// One free mode, mass normalised (`Σ` over a pair is the modal set's
/// residue).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FreeMode {
    /// Circumferential order (the ring's n, the plate's m).
    pub circ: usize,
    /// Transverse order (the plate's n; 0 on the ring).
    pub trans: usize,
    /// The ring's branch name, or `-`.
    pub branch: &'static str,
    /// Which member of its pair.
    pub member: Member,
    /// `Λ`, rad²/s².
    pub lambda: C,
    /// The radial amplitude factor: the shape is
    /// `amp · {1, cos, sin}(k (s − s_c)) · sin(k_n y)`.
    amp: C,
    /// The circumferential wavenumber per unit of the coordinate (rad/rad
    /// on the ring, rad/m on the plate).
    k: f64,
}

impl FreeMode {
    /// The shape's radial amplitude at circumferential coordinate `s` and
    /// transverse `y` (patch centre `s_c`), m per unit modal coordinate.
    pub fn shape(&self, s: f64, s_c: f64, y_m: f64, ly_m: f64) -> C {
        let c = match self.member {
            Member::Single => 1.0,
            Member::Even => (self.k * (s - s_c)).cos(),
            Member::Odd => (self.k * (s - s_c)).sin(),
        };
        let t = if self.trans == 0 {
            1.0
        } else {
            sin_pi(self.trans as f64 * (y_m / ly_m))
        };
        self.amp * (c * t)
    }
}

/// One loaded mode.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedMode {
    /// By modal coupling, rad²/s².
    pub lambda: C,
    /// The zero of `det(H(C, C; λ) + K_c⁻¹)` refined from it (`None` for a
    /// mode with a node at every cell, which keeps its free pole).
    pub det_lambda: Option<C>,
    /// The dominant free mode: the one with the largest share of the
    /// eigenvector, `|v_r|² / Σ |v|²`, over the kept free modes (mass
    /// normalised). It labels the mode's order; it need not be one to one
    /// (two loaded modes may share a dominant free mode and a free mode be
    /// the dominant one of none).
    pub free: usize,
    /// That free mode's share of the eigenvector.
    pub share: f64,
    /// The free mode with the second-largest share, and that share (`None`
    /// for a block of one mode).
    pub second: Option<(usize, f64)>,
    /// The continuation label: the free mode of the same rank by frequency
    /// within the block of modes the patch couples, the one the loaded mode
    /// comes from as `k_c` grows from 0 (loaded modes interlace the free
    /// ones), and that free mode's share.
    pub continuation: (usize, f64),
    /// The eigenvector over the kept free modes.
    pub vector: Vec<C>,
}

/// The loaded modes and how they were found.
#[derive(Debug, Clone)]
pub struct LoadedModes {
    /// The free modes kept.
    pub free: Vec<FreeMode>,
    /// Loaded modes up to the listing's frequency, by frequency.
    pub loaded: Vec<LoadedMode>,
    /// The cut-off of the kept free modes, Hz.
    pub keep_hz: f64,
    /// The patch centre's circumferential coordinate.
    pub centre: f64,
}

/// The free modes below `keep_hz`, both members of each pair.
fn free_modes(l: &Loaded, keep_hz: f64) -> Vec<FreeMode> {
    let mut out = Vec::new();
    let mut push_pair = |circ, trans, branch, lambda, amp0: C, amp: C, k| {
        if circ == 0 {
            out.push(FreeMode {
                circ,
                trans,
                branch,
                member: Member::Single,
                lambda,
                amp: amp0,
                k,
            });
        } else {
            for member in [Member::Even, Member::Odd] {
                out.push(FreeMode {
                    circ,
                    trans,
                    branch,
                    member,
                    lambda,
                    amp,
                    k,
                });
            }
        }
    };
    match &l.model {
        Model::Ring(r) => {
            let n_max = match r.n_max {
                Order::Finite(n) => Some(n),
                Order::Exact => None,
            };
            let scale = ring::residue_scale(&r.params);
            for (n, mode) in ring::modes_below(&r.params, r.form, n_max, keep_hz) {
                let w = mode.vector[0];
                push_pair(
                    n,
                    0,
                    mode.branch.name(),
                    mode.eigenvalue,
                    w * scale.sqrt(),
                    w * (2.0 * scale).sqrt(),
                    n as f64,
                );
            }
        }
        Model::Plate(p) => {
            let trunc = plate::Truncation {
                m_max: p.m_max.finite_or(crate::model::MAX_ORDER),
                n_max: p.n_max,
            };
            let scale = plate::residue_scale(&p.params);
            for mode in plate::modes_below(&p.params, trunc, keep_hz) {
                push_pair(
                    mode.m,
                    mode.n,
                    "-",
                    mode.eigenvalue,
                    C::new(scale.sqrt(), 0.0),
                    C::new((2.0 * scale).sqrt(), 0.0),
                    p.params.k_m(mode.m),
                );
            }
        }
    }
    out
}

/// The plate's free modes below `keep_hz` (both members of each pair),
/// counted without listing them: `Λ` grows with m at fixed n.
fn plate_count(p: &crate::model::PlateProblem, keep_hz: f64) -> u128 {
    let w2_max = (2.0 * PI * keep_hz).powi(2);
    let m_max = p.m_max.finite_or(crate::model::MAX_ORDER);
    let mut count = 0u128;
    for n in 1..=p.n_max {
        if p.params.eigenvalue(0, n).re > w2_max {
            continue;
        }
        // The highest m with Λ below the top, by bisection.
        let (mut lo, mut hi) = (0usize, m_max);
        while lo < hi {
            let mid = lo + (hi - lo).div_ceil(2);
            if p.params.eigenvalue(mid, n).re <= w2_max {
                lo = mid;
            } else {
                hi = mid - 1;
            }
        }
        count += 1 + 2 * lo as u128;
    }
    count
}

/// Refuses a modal coupling of `nf` free modes over `np` cells that the
/// memory budget cannot hold (the coupling matrix, a block and its Schur
/// form, the shapes at the cells).
pub(super) fn check_budget(nf: u128, np: usize) -> Result<()> {
    crate::budget::check(
        "the loaded modes' modal coupling",
        Some(nf * nf * 16 * 4 + nf * np as u128 * 16 * 2),
        &format!("--fmax (sweep.fmax_hz; the free modes below {KEEP_FACTOR}× it are kept) or the truncation"),
    )
}

/// The patch centre and the plate's width (1 on the ring).
fn centre_and_width(l: &Loaded) -> (f64, f64) {
    match &l.model {
        Model::Ring(_) => (l.contact.ring_centre_deg.to_radians(), 1.0),
        Model::Plate(p) => (l.contact.plate_centre_x_m, p.params.ly_m),
    }
}

/// The loaded modes with natural frequency up to `fmax_hz`: modal coupling
/// of the free modes below [`KEEP_FACTOR`] `× fmax_hz`, each refined on the
/// determinant. At rest only.
///
/// The patch couples only modes of one family ([`family`]). A family of up
/// to [`DENSE_MAX`] kept modes is coupled at once, the free modes above the
/// cut-off as the static residual in series with the springs. A larger one
/// is coupled by windows of [`WINDOW`] modes with [`MARGIN`] modes either
/// side, every other mode (kept or not, below or above) in the residual
/// `R(λ_c) = H(C, C; λ_c) − Σ_near φ φᵀ / (Λ − λ_c)` at the window's centre
/// `λ_c` with the model's own receptances: exact at `λ_c`, and near it a
/// start for the refinement that is close (the patch's low rank: each
/// window's problem is its own modes plus a P × P residual, never the whole
/// family's dense eigenproblem).
///
/// `progress(n, total)`: `n` more of the `total` loaded modes refined.
pub fn loaded_modes(
    l: &Loaded,
    fmax_hz: f64,
    progress: &(dyn Fn(u64, u64) + Sync),
) -> Result<LoadedModes> {
    if l.model.strategy() == Strategy::Rolling {
        return Err(error::invalid(
            "rolling.speed_km_h",
            error::num(l.model.speed_km_h()),
            "is for loaded_modes_at_speed (speed::loaded_modes_at_speed, tiresweep modes --loaded --speed): this modal coupling of the free modes is the tire at rest",
        ));
    }
    let keep_hz = KEEP_FACTOR * fmax_hz;
    let patch = l.patch();
    let np = patch.cells.len();
    if let Model::Plate(p) = &l.model {
        check_budget(plate_count(p, keep_hz), np)?;
    }
    let free = free_modes(l, keep_hz);
    check_budget(free.len() as u128, np)?;
    let (centre, ly) = centre_and_width(l);
    let nf = free.len();
    // Φ_C: cells × kept modes.
    let phi = DMatrix::from_fn(np, nf, |i, r| {
        let c = patch.cells[i];
        free[r].shape(c.circ, centre, c.trans_m, ly)
    });
    let pairs = super::cell_pairs(&patch.cells);
    let prepared = kernel::Prepared::new(&l.model, &pairs);
    let k = patch.spring;
    let w2_max = (2.0 * PI * fmax_hz).powi(2);
    // The families, each by frequency; a mode with a node at every cell is
    // its own block and keeps its pole.
    let mut families: std::collections::BTreeMap<(bool, bool), Vec<usize>> = Default::default();
    let mut found: Vec<Found> = Vec::new();
    for r in 0..nf {
        if phi.column(r).iter().all(|x| x.norm() == 0.0) {
            if free[r].lambda.re <= w2_max {
                let labels = Labels {
                    dominant: (r, 1.0),
                    second: None,
                    continuation: (r, 1.0),
                };
                let mut v = vec![C::new(0.0, 0.0); nf];
                v[r] = C::new(1.0, 0.0);
                found.push((free[r].lambda, false, labels, v));
            }
        } else {
            families.entry(family(&free[r])).or_default().push(r);
        }
    }
    for modes in families.values_mut() {
        modes.sort_by(|&a, &b| free[a].lambda.re.total_cmp(&free[b].lambda.re));
    }
    let dense: Vec<&Vec<usize>> = families.values().filter(|m| m.len() <= DENSE_MAX).collect();
    if !dense.is_empty() {
        let k_eff = static_springs(l, &prepared, &phi, &free, np, k)?;
        for modes in dense {
            found.extend(dense_family(&free, &phi, &k_eff, modes, w2_max)?);
        }
    }
    let windowed: Vec<&Vec<usize>> = families.values().filter(|m| m.len() > DENSE_MAX).collect();
    use rayon::prelude::*;
    for modes in windowed {
        found.extend(windowed_family(&free, &phi, &prepared, k, modes, w2_max)?);
    }
    let bases: std::collections::BTreeMap<(bool, bool), Option<Vec<CellVector>>> =
        families.keys().map(|&f| (f, family_basis(l, f))).collect();
    let total = found.len() as u64;
    let refined = found
        .into_par_iter()
        .map(|(lambda, coupled, labels, vector)| {
            crate::cancel::check()?;
            let det_lambda = if coupled {
                let pole = free
                    .iter()
                    .map(|f| f.lambda)
                    .min_by(|a, b| (a - lambda).norm().total_cmp(&(b - lambda).norm()))
                    .unwrap_or(lambda);
                let basis = bases
                    .get(&family(&free[labels.dominant.0]))
                    .and_then(|b| b.as_deref());
                Some(refine(l, &prepared, np, k, lambda, pole, basis)?)
            } else {
                None
            };
            progress(1, total);
            Ok((lambda, det_lambda, labels, vector))
        })
        .collect::<Result<Vec<_>>>()?;
    // A mode two windows both offered is one: kept once, from the window
    // whose coupling came closer to the determinant's zero.
    let mut refined = refined;
    let fam = |x: &(C, Option<C>, Labels, Vec<C>)| family(&free[x.2.dominant.0]);
    refined.sort_by(|a, b| {
        let key = |x: &(C, Option<C>, Labels, Vec<C>)| x.1.unwrap_or(x.0).re;
        fam(a).cmp(&fam(b)).then(key(a).total_cmp(&key(b)))
    });
    let mut kept: Vec<(C, Option<C>, Labels, Vec<C>)> = Vec::with_capacity(refined.len());
    for m in refined {
        if let (Some(d), Some(last)) = (m.1, kept.last_mut()) {
            if let Some(e) = last.1 {
                if (d - e).norm() <= 1e-8 * d.norm() && fam(&m) == fam(last) {
                    if (m.0 - d).norm() < (last.0 - e).norm() {
                        *last = m;
                    }
                    continue;
                }
            }
        }
        kept.push(m);
    }
    let mut loaded: Vec<LoadedMode> = kept
        .into_iter()
        .filter(|m| m.0.re <= w2_max)
        .map(|(lambda, det_lambda, labels, vector)| LoadedMode {
            lambda,
            det_lambda,
            free: labels.dominant.0,
            share: labels.dominant.1,
            second: labels.second,
            continuation: labels.continuation,
            vector,
        })
        .collect();
    continuation_by_rank(&free, &mut loaded, &families);
    coupling::check_finite(
        &format!("loaded {} modes", l.model.name()),
        "Lambda",
        loaded.iter().map(|m| m.lambda),
    )?;
    loaded.sort_by(|a, b| a.lambda.re.total_cmp(&b.lambda.re));
    Ok(LoadedModes {
        free,
        loaded,
        keep_hz,
        centre,
    })
}
