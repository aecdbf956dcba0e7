//! The loaded modes' refinement: each a zero of its family's block of the
//! contact determinant, with the model's own receptances at complex `λ`.

use super::centre_and_width;
use crate::error::{self, Result};
use crate::loaded::kernel::{self, At};
use crate::loaded::Loaded;
use crate::model::{freq_and_loss, Model};
use nalgebra::DMatrix;
use num_complex::Complex64 as C;
use std::f64::consts::PI;

/// A vector of the cells' space in sparse form: `(cell, coefficient)`.
pub(super) type CellVector = Vec<(usize, f64)>;

/// The symmetry-adapted basis of one family in the cells' space: each orbit
/// of cells under the reflections about the patch centre (and on the plate
/// about the tread centre) combined with the family's signs, normalised.
/// The contact matrix is block diagonal in it, so a family's loaded modes
/// are the zeros of its own block. `None` where a cell has no mirror (a
/// patch not symmetric: refine over every cell).
pub(super) fn family_basis(l: &Loaded, fam: (bool, bool)) -> Option<Vec<CellVector>> {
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
pub(super) fn refine(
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
