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
use crate::problem::{Model, Order};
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
    /// The free mode it comes from: of the same block of coupled modes, the
    /// one of the same rank by frequency.
    pub free: usize,
    /// That free mode's share of the eigenvector, `|v_r|² / Σ |v|²`.
    pub share: f64,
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
                m_max: p.m_max.finite_or(crate::params::MAX_ORDER),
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
pub fn loaded_modes(l: &Loaded, fmax_hz: f64) -> Result<LoadedModes> {
    if l.model.is_rolling() {
        return Err(error::invalid(
            "rolling.speed_km_h",
            error::num(l.model.speed_km_h()),
            "the loaded modes are found at rest (the loaded FRFs take the speed): modal coupling of a turning tire is not built",
        ));
    }
    let keep_hz = KEEP_FACTOR * fmax_hz;
    let free = free_modes(l, keep_hz);
    let patch = l.patch();
    let np = patch.cells.len();
    let (centre, ly) = centre_and_width(l);
    let nf = free.len();
    // Φ_C: cells × kept modes.
    let phi = DMatrix::from_fn(np, nf, |i, r| {
        let c = patch.cells[i];
        free[r].shape(c.circ, centre, c.trans_m, ly)
    });
    // R_CC: the model's static receptance less the kept modes' share.
    let pairs = cell_pairs(&patch.cells);
    let h0 = kernel::receptances(&l.model, &pairs, At::Bins(&[0.0]))?;
    let mut k_eff = DMatrix::from_fn(np, np, |i, j| h0[i * np + j][0]);
    for r in 0..nf {
        let inv = C::new(1.0, 0.0) / free[r].lambda;
        for i in 0..np {
            for j in 0..np {
                k_eff[(i, j)] -= phi[(i, r)] * phi[(j, r)] * inv;
            }
        }
    }
    let spring_inv = C::new(1.0, 0.0) / patch.spring;
    for i in 0..np {
        k_eff[(i, i)] += spring_inv;
    }
    let k_eff = k_eff.try_inverse().ok_or_else(|| {
        error::invalid(
            "contact",
            "K_c^-1 + R_CC",
            "is singular: the contact springs in series with the residual cannot be inverted",
        )
    })?;
    let coupling = phi.transpose() * &k_eff * &phi;
    let blocks = components(&coupling);
    let w2_max = (2.0 * PI * fmax_hz).powi(2);
    // Each block's eigenvalues, paired by rank with its free modes (the
    // springs raise the spectrum: the i-th loaded mode of a family lies at
    // or above its i-th free mode).
    let mut found = Vec::new();
    for block in blocks {
        let nb = block.len();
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
        let mut eig: Vec<C> = if nb == 1 {
            vec![a[(0, 0)]]
        } else {
            Schur::new(a.clone())
                .eigenvalues()
                .map(|v| v.iter().copied().collect())
                .ok_or_else(|| {
                    error::invalid(
                        "loaded modes",
                        format!("{nb} coupled modes"),
                        "the eigenvalue iteration did not converge",
                    )
                })?
        };
        eig.sort_by(|x, y| x.re.total_cmp(&y.re));
        let mut ranked = block.clone();
        ranked.sort_by(|&x, &y| free[x].lambda.re.total_cmp(&free[y].lambda.re));
        for (rank, lambda) in eig.into_iter().enumerate() {
            if lambda.re > w2_max {
                continue;
            }
            let v = eigenvector(&a, lambda);
            let total: f64 = v.iter().map(|x| x.norm_sqr()).sum();
            let r = ranked[rank];
            let pos = block.iter().position(|&b| b == r).unwrap_or(0);
            let share = v.get(pos).map_or(0.0, |x| x.norm_sqr() / total);
            let mut vector = vec![C::new(0.0, 0.0); nf];
            for (i, &b) in block.iter().enumerate() {
                vector[b] = v[i];
            }
            found.push((lambda, coupled, r, share, vector));
        }
    }
    use rayon::prelude::*;
    let mut loaded = found
        .into_par_iter()
        .map(|(lambda, coupled, r, share, vector)| {
            let det_lambda = if coupled {
                Some(refine(l, &pairs, np, patch.spring, lambda)?)
            } else {
                None
            };
            Ok(LoadedMode {
                lambda,
                det_lambda,
                free: r,
                share,
                vector,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    loaded.sort_by(|a, b| a.lambda.re.total_cmp(&b.lambda.re));
    Ok(LoadedModes {
        free,
        loaded,
        keep_hz,
        centre,
    })
}

/// Every (force cell, response cell) pair, response-major: pair `i·P + j`
/// is `H(C_i ← C_j)`.
fn cell_pairs(cells: &[Cell]) -> Vec<(Cell, Cell)> {
    let mut pairs = Vec::with_capacity(cells.len() * cells.len());
    for &ci in cells {
        for &cj in cells {
            pairs.push((cj, ci));
        }
    }
    pairs
}

/// The blocks of modes the coupling joins (connected components of its
/// non-negligible entries).
fn components(c: &DMatrix<C>) -> Vec<Vec<usize>> {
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
    groups.into_values().collect()
}

/// An eigenvector of `a` for `lambda`, by two steps of inverse iteration.
fn eigenvector(a: &DMatrix<C>, lambda: C) -> Vec<C> {
    let n = a.nrows();
    if n == 1 {
        return vec![C::new(1.0, 0.0)];
    }
    let shift = lambda + C::new(1e-10 * lambda.norm().max(1.0), 0.0);
    let mut m = a.clone();
    for i in 0..n {
        m[(i, i)] -= shift;
    }
    let lu = m.lu();
    let mut v = nalgebra::DVector::from_element(n, C::new(1.0, 0.0));
    for _ in 0..2 {
        match lu.solve(&v) {
            Some(x) => {
                let norm = x.norm();
                if !(norm.is_finite() && norm > 0.0) {
                    break;
                }
                v = x / C::new(norm, 0.0);
            }
            None => break,
        }
    }
    v.iter().copied().collect()
}

/// `T(λ) = H(C, C; λ) + K_c⁻¹` with the model's own receptances.
fn contact_matrix(
    l: &Loaded,
    pairs: &[(Cell, Cell)],
    np: usize,
    spring: C,
    lambda: C,
) -> Result<DMatrix<C>> {
    let h = kernel::receptances(&l.model, pairs, At::Lambda(lambda))?;
    let inv = C::new(1.0, 0.0) / spring;
    Ok(DMatrix::from_fn(np, np, |i, j| {
        h[i * np + j][0] + if i == j { inv } else { C::new(0.0, 0.0) }
    }))
}

/// Newton's iteration on `det T(λ)` from `lambda`: `λ ← λ − 1 / tr(T⁻¹ T')`,
/// `T'` by a central difference.
fn refine(l: &Loaded, pairs: &[(Cell, Cell)], np: usize, spring: C, lambda: C) -> Result<C> {
    let mut x = lambda;
    for _ in 0..8 {
        let h = 1e-7 * x.norm();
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
        x -= step;
        if step.norm() <= 1e-11 * x.norm() {
            break;
        }
    }
    Ok(x)
}

/// `(frequency Hz, loss factor)` of an eigenvalue.
pub fn hz_and_loss(lambda: C) -> (f64, f64) {
    freq_and_loss(lambda)
}
