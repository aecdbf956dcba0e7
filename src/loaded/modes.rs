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
use crate::model::contact::Cell;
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

/// The loaded modes with natural frequency up to `fmax_hz`: modal coupling
/// of the free modes below [`KEEP_FACTOR`] `× fmax_hz` and the static
/// residual of the rest, each refined on the determinant. At rest only.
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
    // R_CC: the model's static receptance less the kept modes' share.
    let pairs = super::cell_pairs(&patch.cells);
    let h0 = kernel::receptances(&l.model, &pairs, At::Bins(&[0.0]))?;
    let mut k_eff = DMatrix::from_fn(np, np, |i, j| h0[i * np + j][0]);
    for r in 0..nf {
        if r % 256 == 0 {
            crate::cancel::check()?;
        }
        let inv = C::new(1.0, 0.0) / free[r].lambda;
        for i in 0..np {
            for j in 0..np {
                k_eff[(i, j)] -= phi[(i, r)] * phi[(j, r)] * inv;
            }
        }
    }
    // K' = (K_c⁻¹ + R_CC)⁻¹ = k (I + k R_CC)⁻¹ for the cells' one spring k:
    // no K_c⁻¹ to overflow under a soft patch, none to vanish under a stiff
    // one.
    let k = patch.spring;
    k_eff *= k;
    for i in 0..np {
        k_eff[(i, i)] += C::new(1.0, 0.0);
    }
    let k_eff = k_eff
        .try_inverse()
        .filter(|m| m.iter().all(|x| x.re.is_finite() && x.im.is_finite()))
        .ok_or_else(|| {
            error::invalid(
                "contact",
                "K_c^-1 + R_CC",
                "is singular: the contact springs in series with the residual cannot be inverted",
            )
        })?
        * k;
    let coupling = coupling_matrix(&phi, &k_eff)?;
    let blocks = components(&coupling)?;

    let w2_max = (2.0 * PI * fmax_hz).powi(2);
    // Each block's eigenvalues, labelled by their dominant free modes and
    // by rank with the block's free modes.
    use rayon::prelude::*;
    let per_block = blocks
        .par_iter()
        .map(|block| {
            crate::cancel::check()?;
            block_modes(&free, &coupling, block, w2_max)
        })
        .collect::<Result<Vec<_>>>()?;
    let found: Vec<_> = per_block.into_iter().flatten().collect();
    let total = found.len() as u64;
    let mut loaded = found
        .into_par_iter()
        .map(|(lambda, coupled, labels, vector)| {
            crate::cancel::check()?;
            let det_lambda = if coupled {
                let pole = free
                    .iter()
                    .map(|f| f.lambda)
                    .min_by(|a, b| (a - lambda).norm().total_cmp(&(b - lambda).norm()))
                    .unwrap_or(lambda);
                Some(refine(l, &pairs, np, patch.spring, lambda, pole)?)
            } else {
                None
            };
            progress(1, total);
            let Labels {
                dominant,
                second,
                continuation,
            } = labels;
            Ok(LoadedMode {
                lambda,
                det_lambda,
                free: dominant.0,
                share: dominant.1,
                second,
                continuation,
                vector,
            })
        })
        .collect::<Result<Vec<_>>>()?;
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

/// The blocks of modes the coupling joins (connected components of its
/// non-negligible entries).
/// `Φ_Cᵀ K' Φ_C`, as `(Φ_Cᵀ K') Φ_C`, by blocks of columns so that a
/// request to stop is looked at between them.
fn coupling_matrix(phi: &DMatrix<C>, k_eff: &DMatrix<C>) -> Result<DMatrix<C>> {
    const COLUMNS: usize = 256;
    let left = phi.transpose() * k_eff;
    let nf = phi.ncols();
    let mut out = DMatrix::<C>::zeros(nf, nf);
    for start in (0..nf).step_by(COLUMNS) {
        crate::cancel::check()?;
        let w = COLUMNS.min(nf - start);
        out.columns_mut(start, w)
            .copy_from(&(&left * phi.columns(start, w)));
    }
    Ok(out)
}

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
/// eigenvector over all kept modes)`, each labelled by its dominant free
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
    let nf = free.len();
    let a = DMatrix::from_fn(nb, nb, |i, j| {
        let (r, s) = (block[i], block[j]);
        coupling[(r, s)]
            + if r == s {
                free[r].lambda
            } else {
                C::new(0.0, 0.0)
            }
    });
    let coupled = nb > 1 || coupling[(block[0], block[0])].norm() > 0.0;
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
        let labels = labels(&v, block, ranked[rank]);
        let mut vector = vec![C::new(0.0, 0.0); nf];
        for (i, &b) in block.iter().enumerate() {
            vector[b] = v[i];
        }
        out.push((lambda, coupled, labels, vector));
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
    l: &Loaded,
    pairs: &[(Cell, Cell)],
    np: usize,
    spring: C,
    lambda: C,
) -> Result<DMatrix<C>> {
    let h = kernel::receptances(&l.model, pairs, At::Lambda(lambda))?;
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
    pairs: &[(Cell, Cell)],
    np: usize,
    spring: C,
    lambda: C,
    pole: C,
) -> Result<C> {
    let mut x = lambda;
    let mut converged = false;
    for _ in 0..12 {
        let gap = (x - pole).norm();
        if gap <= ON_POLE * pole.norm() {
            return Ok(pole);
        }
        let h = (1e-7 * x.norm()).min(1e-3 * gap);
        let tp = contact_matrix(l, pairs, np, spring, x + h)?;
        let tm = contact_matrix(l, pairs, np, spring, x - h)?;
        let dt = (&tp - &tm) / C::new(2.0 * h, 0.0);
        let t = (tp + tm) * C::new(0.5, 0.0);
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
        if step.norm() <= 1e-11 * x.norm() {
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
