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

use super::kernel::{self, At};
use super::Loaded;
use crate::error::{self, Result};
use crate::model::{freq_and_loss, plate, ring, sin_pi};
use crate::model::{Model, Order, Strategy};
use nalgebra::{DMatrix, Schur};
use num_complex::Complex64 as C;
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
fn check_budget(nf: u128, np: usize) -> Result<()> {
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

/// The families of modes the patch cannot couple: even or odd about the
/// patch centre (the `single` order 0 with the even), and on the plate
/// about the tread centre (odd transverse orders even, even orders odd);
/// the patch, centred both ways, is symmetric under both reflections.
fn family(fm: &FreeMode) -> (bool, bool) {
    let odd_x = fm.member == Member::Odd;
    let odd_y = fm.trans != 0 && fm.trans.is_multiple_of(2);
    (odd_x, odd_y)
}

/// A vector of the cells' space in sparse form: `(cell, coefficient)`.
type CellVector = Vec<(usize, f64)>;

/// The symmetry-adapted basis of one family in the cells' space: each orbit
/// of cells under the reflections about the patch centre (and on the plate
/// about the tread centre) combined with the family's signs, normalised.
/// The contact matrix is block diagonal in it, so a family's loaded modes
/// are the zeros of its own block. `None` where a cell has no mirror (a
/// patch not symmetric: refine over every cell).
fn family_basis(l: &Loaded, fam: (bool, bool)) -> Option<Vec<CellVector>> {
    let cells = l.patch().cells;
    let (centre, ly) = centre_and_width(l);
    let (period, plate) = match &l.model {
        Model::Ring(_) => (2.0 * PI, false),
        Model::Plate(p) => (p.params.lx_m, true),
    };
    let find = |circ: f64, trans: f64| {
        cells.iter().position(|c| {
            let d = (c.circ - circ).rem_euclid(period);
            d.min(period - d) <= 1e-9 * period && (c.trans_m - trans).abs() <= 1e-9 * ly.max(1.0)
        })
    };
    let mirror_x = |i: usize| find(2.0 * centre - cells[i].circ, cells[i].trans_m);
    let mirror_y = |i: usize| {
        if plate {
            find(cells[i].circ, ly - cells[i].trans_m)
        } else {
            Some(i)
        }
    };
    let (sx, sy) = (
        if fam.0 { -1.0 } else { 1.0 },
        if fam.1 { -1.0 } else { 1.0 },
    );
    let mut seen = vec![false; cells.len()];
    let mut basis = Vec::new();
    for i in 0..cells.len() {
        if seen[i] {
            continue;
        }
        let (x, y) = (mirror_x(i)?, mirror_y(i)?);
        let xy = mirror_y(x)?;
        let mut v: Vec<(usize, f64)> = Vec::new();
        for (j, c) in [(i, 1.0), (x, sx), (y, sy), (xy, sx * sy)] {
            seen[j] = true;
            match v.iter_mut().find(|(k, _)| *k == j) {
                Some(e) => e.1 += c,
                None => v.push((j, c)),
            }
        }
        v.retain(|(_, c)| *c != 0.0);
        let norm = v.iter().map(|(_, c)| c * c).sum::<f64>().sqrt();
        if norm > 0.0 {
            basis.push(v.into_iter().map(|(j, c)| (j, c / norm)).collect());
        }
    }
    Some(basis)
}

/// `Qᵀ M Q` of a cells' matrix `m` in the sparse basis `q`.
fn project(m: &DMatrix<C>, q: &[CellVector]) -> DMatrix<C> {
    DMatrix::from_fn(q.len(), q.len(), |a, b| {
        let mut sum = C::new(0.0, 0.0);
        for &(i, qi) in &q[a] {
            for &(j, qj) in &q[b] {
                sum += m[(i, j)] * (qi * qj);
            }
        }
        sum
    })
}

/// A family is coupled densely over all its kept modes up to this many
/// (the complex Schur form costs its cube); a larger one by windows.
const DENSE_MAX: usize = 320;
/// Modes of a family per window (the loaded modes found in it).
const WINDOW: usize = 48;
/// Modes either side of a window coupled with it.
const MARGIN: usize = 32;
/// Modes either side of a window's own range whose loaded modes it offers
/// too (the neighbours' ranges overlap, so none is missed; a mode found
/// twice is kept once after its refinement).
const OVERLAP: usize = 4;

/// A loaded mode found by modal coupling, before its refinement:
/// `(λ, coupled, labels, eigenvector over all kept modes)`.
type Found = (C, bool, Labels, Vec<C>);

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
            "the loaded modes are found at rest (the loaded FRFs take the speed): modal coupling of a turning tire is not built",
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
    if let Some(bad) = loaded
        .iter()
        .find(|m| !(m.lambda.re.is_finite() && m.lambda.im.is_finite()))
    {
        return Err(error::invalid(
            &format!("loaded {} modes", l.model.name()),
            format!("Lambda = {}", bad.lambda),
            "is not finite: the modal coupling of the contact springs failed (check contact.kc_n_m3 and the cells)",
        ));
    }
    loaded.sort_by(|a, b| a.lambda.re.total_cmp(&b.lambda.re));
    Ok(LoadedModes {
        free,
        loaded,
        keep_hz,
        centre,
    })
}

/// `K' = (K_c⁻¹ + R_CC)⁻¹`, the springs in series with the static residual
/// of the free modes not kept (`R_CC` the model's static receptance less
/// the kept modes' share), as `k (I + k R_CC)⁻¹` for the cells' one spring
/// `k`: no `K_c⁻¹` to overflow under a soft patch, none to vanish under a
/// stiff one.
fn static_springs(
    l: &Loaded,
    prepared: &kernel::Prepared,
    phi: &DMatrix<C>,
    free: &[FreeMode],
    np: usize,
    k: C,
) -> Result<DMatrix<C>> {
    let h0 = prepared.eval(At::Bins(&[0.0]))?;
    let mut r = DMatrix::from_fn(np, np, |i, j| h0[i * np + j][0]);
    for (q, fm) in free.iter().enumerate() {
        if q % 256 == 0 {
            crate::cancel::check()?;
        }
        let inv = C::new(1.0, 0.0) / fm.lambda;
        for i in 0..np {
            for j in 0..np {
                r[(i, j)] -= phi[(i, q)] * phi[(j, q)] * inv;
            }
        }
    }
    series(r, k, l.model.name())
}

/// `k (I + k R)⁻¹`, the cells' springs in series with the receptance `R`.
fn series(mut r: DMatrix<C>, k: C, model: &str) -> Result<DMatrix<C>> {
    let np = r.nrows();
    r *= k;
    for i in 0..np {
        r[(i, i)] += C::new(1.0, 0.0);
    }
    Ok(r.try_inverse()
        .filter(|m| m.iter().all(|x| x.re.is_finite() && x.im.is_finite()))
        .ok_or_else(|| {
            error::invalid(
                "contact",
                "K_c^-1 + R_CC",
                &format!("is singular on the {model}: the contact springs in series with the residual cannot be inverted"),
            )
        })?
        * k)
}

/// `Φ_aᵀ K Φ_b` over the modes `a` and `b` (columns of `phi`).
fn coupling_of(phi: &DMatrix<C>, k_eff: &DMatrix<C>, a: &[usize], b: &[usize]) -> DMatrix<C> {
    let pa = phi.select_columns(a);
    let pb = phi.select_columns(b);
    pa.transpose() * k_eff * pb
}

/// One family coupled at once over all its kept modes: its blocks of
/// coupled modes, each block's eigenpairs (the continuation by rank within
/// the block).
fn dense_family(
    free: &[FreeMode],
    phi: &DMatrix<C>,
    k_eff: &DMatrix<C>,
    modes: &[usize],
    w2_max: f64,
) -> Result<Vec<Found>> {
    crate::cancel::check()?;
    let local = coupling_of(phi, k_eff, modes, modes);
    let blocks = components(&local)?;
    let nf = free.len();
    let mut out = Vec::new();
    for block in blocks {
        let global: Vec<usize> = block.iter().map(|&i| modes[i]).collect();
        let sub = DMatrix::from_fn(block.len(), block.len(), |i, j| local[(block[i], block[j])]);
        for (lambda, coupled, labels, v) in block_modes(free, &sub, &global, w2_max)? {
            let mut vector = vec![C::new(0.0, 0.0); nf];
            for (i, &g) in global.iter().enumerate() {
                vector[g] = v[i];
            }
            out.push((lambda, coupled, labels, vector));
        }
    }
    Ok(out)
}

/// One large family coupled by windows ([`loaded_modes`]): the loaded
/// modes each window offers, the continuation left to
/// [`continuation_by_rank`].
fn windowed_family(
    free: &[FreeMode],
    phi: &DMatrix<C>,
    prepared: &kernel::Prepared,
    k: C,
    modes: &[usize],
    w2_max: f64,
) -> Result<Vec<Found>> {
    use rayon::prelude::*;
    let nf = free.len();
    let np = phi.nrows();
    let re = |i: usize| free[modes[i]].lambda.re;
    // Windows over the modes up to the listing's top and one window past.
    let top = modes
        .iter()
        .filter(|&&r| free[r].lambda.re <= w2_max)
        .count();
    let last = (top + WINDOW).min(modes.len());
    let starts: Vec<usize> = (0..last).step_by(WINDOW).collect();
    let per_window = starts
        .par_iter()
        .map(|&a| {
            crate::cancel::check()?;
            let b = (a + WINDOW).min(modes.len());
            let near: Vec<usize> =
                modes[a.saturating_sub(MARGIN)..(b + MARGIN).min(modes.len())].to_vec();
            // The range of Re λ this window offers.
            let lo = if a == 0 {
                f64::NEG_INFINITY
            } else {
                re(a.saturating_sub(OVERLAP))
            };
            let hi = if b >= modes.len() {
                f64::INFINITY
            } else {
                re((b - 1 + OVERLAP).min(modes.len() - 1))
            };
            let centre = (a..b).map(|i| free[modes[i]].lambda).sum::<C>() / (b - a) as f64;
            let h = prepared.eval(At::Lambda(centre))?;
            let mut r = DMatrix::from_fn(np, np, |i, j| h[i * np + j][0]);
            for &q in &near {
                let inv = C::new(1.0, 0.0) / (free[q].lambda - centre);
                for i in 0..np {
                    for j in 0..np {
                        r[(i, j)] -= phi[(i, q)] * phi[(j, q)] * inv;
                    }
                }
            }
            let k_eff = series(r, k, "model")?;
            let sub = coupling_of(phi, &k_eff, &near, &near);
            let mut out = Vec::new();
            for (lambda, coupled, labels, v) in block_modes(free, &sub, &near, f64::INFINITY)? {
                if !(lo..=hi).contains(&lambda.re) || lambda.re > w2_max * 1.2 {
                    continue;
                }
                let mut vector = vec![C::new(0.0, 0.0); nf];
                for (i, &g) in near.iter().enumerate() {
                    vector[g] = v[i];
                }
                out.push((lambda, coupled, labels, vector));
            }
            Ok(out)
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(per_window.into_iter().flatten().collect())
}

/// The continuation labels of the windowed families: within a family, the
/// i-th loaded mode by frequency and the i-th free mode.
fn continuation_by_rank(
    free: &[FreeMode],
    loaded: &mut [LoadedMode],
    families: &std::collections::BTreeMap<(bool, bool), Vec<usize>>,
) {
    for modes in families.values().filter(|m| m.len() > DENSE_MAX) {
        let fam = family(&free[modes[0]]);
        let mut mine: Vec<usize> = (0..loaded.len())
            .filter(|&i| loaded[i].det_lambda.is_some() && family(&free[loaded[i].free]) == fam)
            .collect();
        mine.sort_by(|&a, &b| {
            let f = |m: &LoadedMode| m.det_lambda.unwrap_or(m.lambda).re;
            f(&loaded[a]).total_cmp(&f(&loaded[b]))
        });
        for (rank, &i) in mine.iter().enumerate() {
            if let Some(&r) = modes.get(rank) {
                let total: f64 = loaded[i].vector.iter().map(|x| x.norm_sqr()).sum();
                let share = if total > 0.0 {
                    loaded[i].vector[r].norm_sqr() / total
                } else {
                    0.0
                };
                loaded[i].continuation = (r, share);
            }
        }
    }
}

/// The blocks of modes the coupling joins (connected components of its
/// non-negligible entries).
fn components(c: &DMatrix<C>) -> Result<Vec<Vec<usize>>> {
    let n = c.nrows();
    let big = c.iter().map(|x| x.norm()).fold(0.0, f64::max);
    let tol = 1e-10 * big;
    let mut parent: Vec<usize> = (0..n).collect();
    fn find(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    for i in 0..n {
        if i % 256 == 0 {
            crate::cancel::check()?;
        }
        for j in 0..i {
            if c[(i, j)].norm() > tol || c[(j, i)].norm() > tol {
                let (a, b) = (find(&mut parent, i), find(&mut parent, j));
                if a != b {
                    parent[a] = b;
                }
            }
        }
    }
    let mut groups: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
    for i in 0..n {
        let root = find(&mut parent, i);
        groups.entry(root).or_default().push(i);
    }
    Ok(groups.into_values().collect())
}

/// A loaded mode's labels: `(free mode, share)` of the dominant, the
/// second and the continuation (rank) free modes.
#[derive(Debug, Clone, Copy)]
struct Labels {
    dominant: (usize, f64),
    second: Option<(usize, f64)>,
    continuation: (usize, f64),
}

/// The labels of the eigenvector `v` over the block's modes `block`, the
/// continuation `rank_mode` being the free mode of its rank.
fn labels(v: &[C], block: &[usize], rank_mode: usize) -> Labels {
    let total: f64 = v.iter().map(|x| x.norm_sqr()).sum();
    let share = |i: usize| {
        if total > 0.0 {
            v[i].norm_sqr() / total
        } else {
            0.0
        }
    };
    let mut by_share: Vec<usize> = (0..block.len()).collect();
    // Largest first; ties to the lower free mode, so the label is stable.
    by_share.sort_by(|&a, &b| share(b).total_cmp(&share(a)).then(block[a].cmp(&block[b])));
    let pos = block.iter().position(|&b| b == rank_mode).unwrap_or(0);
    Labels {
        dominant: (block[by_share[0]], share(by_share[0])),
        second: by_share.get(1).map(|&i| (block[i], share(i))),
        continuation: (rank_mode, share(pos)),
    }
}

/// One block's loaded modes below `w2_max`: `(λ, coupled, labels,
/// eigenvector over the block)` from the block's coupling `coupling` (its
/// rows and columns the modes `block`), each labelled by its dominant free
/// mode and, in its own label, by rank with the block's free modes (the
/// continuation from `k_c → 0`: the springs raise the spectrum, the i-th
/// loaded mode of a family lies at or above its i-th free mode).
fn block_modes(
    free: &[FreeMode],
    coupling: &DMatrix<C>,
    block: &[usize],
    w2_max: f64,
) -> Result<Vec<(C, bool, Labels, Vec<C>)>> {
    let nb = block.len();
    let a = DMatrix::from_fn(nb, nb, |i, j| {
        coupling[(i, j)]
            + if i == j {
                free[block[i]].lambda
            } else {
                C::new(0.0, 0.0)
            }
    });
    let coupled = nb > 1 || coupling[(0, 0)].norm() > 0.0;
    // A = Q T Qᴴ: the eigenvalues on T's diagonal, the eigenvectors Q y
    // with y from back substitution in T.
    let (q, t) = if nb == 1 {
        (DMatrix::identity(1, 1), a)
    } else {
        Schur::try_new(a, f64::EPSILON, 1000 * nb)
            .ok_or_else(|| {
                error::invalid(
                    "loaded modes",
                    format!("{nb} coupled modes"),
                    "the eigenvalue iteration did not converge",
                )
            })?
            .unpack()
    };
    let mut order: Vec<usize> = (0..nb).collect();
    order.sort_by(|&x, &y| t[(x, x)].re.total_cmp(&t[(y, y)].re));
    let mut ranked = block.to_vec();
    ranked.sort_by(|&x, &y| free[x].lambda.re.total_cmp(&free[y].lambda.re));
    let mut out = Vec::new();
    for (rank, &k) in order.iter().enumerate() {
        let lambda = t[(k, k)];
        if lambda.re > w2_max {
            continue;
        }
        let v = q.columns(0, k + 1) * triangular_eigenvector(&t, k);
        let v: Vec<C> = v.iter().copied().collect();
        let labels = labels(&v, block, ranked[rank.min(ranked.len() - 1)]);
        out.push((lambda, coupled, labels, v));
    }
    Ok(out)
}

/// The eigenvector of the upper triangular `t` for its `k`-th diagonal
/// entry, over its first `k + 1` rows (the rest are zero): `y_k = 1` and
/// back substitution, a near-equal diagonal entry perturbed by the working
/// precision.
fn triangular_eigenvector(t: &DMatrix<C>, k: usize) -> nalgebra::DVector<C> {
    let lambda = t[(k, k)];
    let tiny = f64::EPSILON * lambda.norm().max(f64::MIN_POSITIVE);
    let mut y = nalgebra::DVector::from_element(k + 1, C::new(0.0, 0.0));
    y[k] = C::new(1.0, 0.0);
    for i in (0..k).rev() {
        let mut sum = C::new(0.0, 0.0);
        for j in i + 1..=k {
            sum += t[(i, j)] * y[j];
        }
        let mut d = t[(i, i)] - lambda;
        if d.norm() < tiny {
            d = C::new(tiny, 0.0);
        }
        y[i] = -sum / d;
    }
    y
}

/// `K_c T(λ) = I + k H(C, C; λ)` with the model's own receptances: the
/// zeros of `det(H(C, C; λ) + K_c⁻¹)`, scaled by the cells' one spring `k`
/// so that neither a soft nor a stiff patch overflows.
fn contact_matrix(
    prepared: &kernel::Prepared,
    np: usize,
    spring: C,
    lambda: C,
) -> Result<DMatrix<C>> {
    let h = prepared.eval(At::Lambda(lambda))?;
    Ok(DMatrix::from_fn(np, np, |i, j| {
        spring * h[i * np + j][0]
            + if i == j {
                C::new(1.0, 0.0)
            } else {
                C::new(0.0, 0.0)
            }
    }))
}

/// A loaded mode this close to a free pole (relative) is that pole to
/// working precision: the determinant's zero lies within the same distance.
const ON_POLE: f64 = 1e-12;

/// Newton's iteration on `det T(λ)` from `lambda`: `λ ← λ − 1 / tr(T⁻¹ T')`,
/// `T'` by a central difference of a step well inside the distance to the
/// nearest free pole `pole` (a soft patch leaves the zero just beside it).
/// A zero within [`ON_POLE`] of the pole is the pole; an iteration that
/// does not converge is an error naming the mode.
fn refine(
    l: &Loaded,
    prepared: &kernel::Prepared,
    np: usize,
    spring: C,
    lambda: C,
    pole: C,
    basis: Option<&[CellVector]>,
) -> Result<C> {
    let mut x = lambda;
    let mut converged = false;
    for _ in 0..12 {
        let gap = (x - pole).norm();
        if gap <= ON_POLE * pole.norm() {
            return Ok(pole);
        }
        let (t, dt) = match prepared.with_slope(x) {
            Some(r) => {
                let (h, dh) = r?;
                let one = |i: usize, j: usize| {
                    if i == j {
                        C::new(1.0, 0.0)
                    } else {
                        C::new(0.0, 0.0)
                    }
                };
                (
                    DMatrix::from_fn(np, np, |i, j| spring * h[i * np + j] + one(i, j)),
                    DMatrix::from_fn(np, np, |i, j| spring * dh[i * np + j]),
                )
            }
            None => {
                let h = (1e-7 * x.norm()).min(1e-3 * gap);
                let tp = contact_matrix(prepared, np, spring, x + h)?;
                let tm = contact_matrix(prepared, np, spring, x - h)?;
                let dt = (&tp - &tm) / C::new(2.0 * h, 0.0);
                ((tp + tm) * C::new(0.5, 0.0), dt)
            }
        };
        // The family's own block of the contact matrix, where the patch is
        // symmetric.
        let (t, dt) = match basis {
            Some(q) => (project(&t, q), project(&dt, q)),
            None => (t, dt),
        };
        let Some(sol) = t.lu().solve(&dt) else {
            break;
        };
        let tr = sol.trace();
        if tr.norm() == 0.0 || !(tr.re.is_finite() && tr.im.is_finite()) {
            break;
        }
        let step = C::new(1.0, 0.0) / tr;
        // Never step across the pole: at most half the way to it.
        let step = if step.norm() > 0.5 * gap {
            step * (0.5 * gap / step.norm())
        } else {
            step
        };
        x -= step;
        // Newton converges quadratically, the error after a step about
        // `step² / gap` (the free pole bends the determinant): below
        // 1e-13 of `λ`, the iteration is done.
        if step.norm_sqr() <= 1e-13 * x.norm() * gap {
            converged = true;
            break;
        }
    }
    if !(converged && x.re.is_finite() && x.im.is_finite()) {
        let (f, _) = freq_and_loss(lambda);
        return Err(error::invalid(
            &format!("loaded {} mode", l.model.name()),
            format!("{} Hz", error::num(f)),
            "is not confirmed: Newton's iteration on det(H(C,C) + K_c^-1) from the modal-coupling eigenvalue did not converge (check contact.kc_n_m3 and the cells)",
        ));
    }
    Ok(x)
}
