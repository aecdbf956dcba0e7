//! The loaded modes' modal coupling: the families the patch's symmetry
//! keeps apart, a family coupled at once or by windows, the eigenpairs of a
//! block, their labels.

use super::{FreeMode, LoadedMode, Member};
use crate::error::{self, Result};
use crate::loaded::kernel::{self, At};
use crate::loaded::Loaded;
use nalgebra::{DMatrix, Schur};
use num_complex::Complex64 as C;

/// The families of modes the patch cannot couple: even or odd about the
/// patch centre (the `single` order 0 with the even), and on the plate
/// about the tread centre (odd transverse orders even, even orders odd);
/// the patch, centred both ways, is symmetric under both reflections.
pub(super) fn family(fm: &FreeMode) -> (bool, bool) {
    let odd_x = fm.member == Member::Odd;
    let odd_y = fm.trans != 0 && fm.trans.is_multiple_of(2);
    (odd_x, odd_y)
}

/// A family is coupled densely over all its kept modes up to this many
/// (the complex Schur form costs its cube); a larger one by windows.
pub(super) const DENSE_MAX: usize = 320;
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
pub(super) type Found = (C, bool, Labels, Vec<C>);

/// `K' = (K_c⁻¹ + R_CC)⁻¹`, the springs in series with the static residual
/// of the free modes not kept (`R_CC` the model's static receptance less
/// the kept modes' share), as `k (I + k R_CC)⁻¹` for the cells' one spring
/// `k`: no `K_c⁻¹` to overflow under a soft patch, none to vanish under a
/// stiff one.
pub(super) fn static_springs(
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
pub(super) fn series(mut r: DMatrix<C>, k: C, model: &str) -> Result<DMatrix<C>> {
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
pub(super) fn dense_family(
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
pub(super) fn windowed_family(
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
pub(super) fn continuation_by_rank(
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

/// `A = Q T Qᴴ`, the complex Schur form: the eigenvalues on `T`'s
/// diagonal, the eigenvectors `Q y` with `y` from back substitution in `T`
/// ([`triangular_eigenvector`]). An iteration that does not converge is an
/// error naming `what` and the number of `items`.
pub(super) fn schur(a: DMatrix<C>, what: &str, items: &str) -> Result<(DMatrix<C>, DMatrix<C>)> {
    let nb = a.nrows();
    if nb == 1 {
        return Ok((DMatrix::identity(1, 1), a));
    }
    Ok(Schur::try_new(a, f64::EPSILON, 1000 * nb)
        .ok_or_else(|| {
            error::invalid(
                what,
                format!("{nb} {items}"),
                "the eigenvalue iteration did not converge",
            )
        })?
        .unpack())
}

/// The first non-finite value of `values`, as the error naming `what` (the
/// modal coupling of the contact springs failed).
pub(super) fn check_finite(
    what: &str,
    symbol: &str,
    values: impl Iterator<Item = C>,
) -> Result<()> {
    for v in values {
        if !(v.re.is_finite() && v.im.is_finite()) {
            return Err(error::invalid(
                what,
                format!("{symbol} = {v}"),
                "is not finite: the modal coupling of the contact springs failed (check contact.kc_n_m3 and the cells)",
            ));
        }
    }
    Ok(())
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
pub(super) struct Labels {
    pub(super) dominant: (usize, f64),
    pub(super) second: Option<(usize, f64)>,
    pub(super) continuation: (usize, f64),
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
    let (q, t) = schur(a, "loaded modes", "coupled modes")?;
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
pub(super) fn triangular_eigenvector(t: &DMatrix<C>, k: usize) -> nalgebra::DVector<C> {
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
