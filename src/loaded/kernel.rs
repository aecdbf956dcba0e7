//! The free tire's receptances between any points, the currency of the
//! contact coupling: `H(q ← p)` (m/N), the response at `q` to a unit force
//! at `p`, for many pairs at many bins.
//!
//! Both models are invariant round the circumference, so a receptance
//! depends on the circumferential separation only (and, on the plate, on
//! the two transverse positions through `Σ_n sin(k_n y_p) sin(k_n y_q)
//! G_n(ξ)`): the distinct separations are summed once per bin and order,
//! and every pair is assembled from them. At rest a separation and its
//! negative give the same receptance (the full basis), so they are folded.

use crate::error::{self, Result};
use crate::model::contact::Cell;
use crate::model::plate::{Basis, PlateParams};
use crate::model::ring::{self, RingPoints};
use crate::model::rolling::{self, HalfSum, RingRollingSet, Weight};
use crate::model::{exact, sin_pi};
use crate::model::{Model, Order, PlateProblem, RingProblem};
use nalgebra::Matrix2;
use num_complex::Complex64 as C;
use std::collections::HashMap;
use std::f64::consts::PI;

const ZERO: C = C::new(0.0, 0.0);

/// The distinct keys of `items` (key, value) in first-seen order, with the
/// first value of each, and each item's index among them.
fn distinct<K: Copy + Eq + std::hash::Hash, V: Copy>(
    items: impl Iterator<Item = (K, V)>,
) -> (Vec<V>, Vec<usize>) {
    let mut seen = HashMap::new();
    let mut values = Vec::new();
    let idx = items
        .map(|(k, v)| {
            *seen.entry(k).or_insert_with(|| {
                values.push(v);
                values.len() - 1
            })
        })
        .collect();
    (values, idx)
}

/// `d` reduced to `[0, period)`, folded to `[0, period/2]` when `fold`.
pub(crate) fn reduce(d: f64, period: f64, fold: bool) -> f64 {
    let r = exact::reduce(d, period);
    if fold && r > 0.5 * period {
        period - r
    } else {
        r
    }
}

/// `x` in units of `2⁻⁴⁰ scale`, rounded: the key under which coordinates
/// equal but for the rounding of their cells' positions are one (the
/// first one seen is the one evaluated).
pub(crate) fn key(x: f64, scale: f64) -> i64 {
    (x / scale * (1u64 << 40) as f64).round() as i64
}

/// Where a model is evaluated: on the real frequency axis at every bin, or
/// at one complex `λ` in place of `ω²` (at rest only).
#[derive(Clone, Copy)]
pub(crate) enum At<'a> {
    /// Bins, rad/s.
    Bins(&'a [f64]),
    /// One complex `λ`, rad²/s².
    Lambda(C),
}

impl At<'_> {
    fn len(&self) -> usize {
        match self {
            At::Bins(ws) => ws.len(),
            At::Lambda(_) => 1,
        }
    }
}

/// Refuses a model the kernel does not sum: the plate's cosine basis (not
/// invariant round the circumference) and the converged transverse series.
pub(crate) fn check_model(model: &Model) -> Result<()> {
    if let Model::Plate(p) = model {
        if p.basis == Basis::Cos {
            return Err(error::invalid(
                "truncation.basis",
                "cos",
                "cannot carry a contact patch: the cosine family alone is not invariant round the circumference (the patch's receptances depend on the separation only in the full basis); use basis = \"full\"",
            ));
        }
        if p.n_tol.is_some() {
            return Err(error::invalid(
                "truncation.plate_n_max",
                "inf",
                "is for the free tire's point FRFs: the loaded tire takes a finite number of transverse orders",
            ));
        }
    }
    Ok(())
}

/// `H(q ← p)` for every pair `(p, q)` (force cell, response cell) at each
/// bin: `out[pair][bin]`, m/N. The plate takes the full basis and a finite
/// transverse count ([`check_model`] refuses the rest).
pub(crate) fn receptances(model: &Model, pairs: &[(Cell, Cell)], at: At) -> Result<Vec<Vec<C>>> {
    weighted(model, pairs, at, Weight::One)
}

/// [`receptances`] with each signed order's term weighted by `weight`:
/// with [`Weight::Order`] the sums `S₁ = Σ n G_n e^{inψ}` of the material
/// velocity's convective part, at speed only (at rest the material and the
/// fixed readings are one and nothing asks for it).
pub(crate) fn weighted(
    model: &Model,
    pairs: &[(Cell, Cell)],
    at: At,
    weight: Weight,
) -> Result<Vec<Vec<C>>> {
    if weight == Weight::Order && model.rotation().omega_rad_s == 0.0 {
        return Err(error::invalid(
            "rolling.sensor",
            "material",
            "has no convective part at rest (the material and the fixed readings are one there)",
        ));
    }
    match model {
        Model::Ring(r) => ring(r, pairs, at, weight),
        Model::Plate(p) => plate(p, pairs, at, weight),
    }
}

fn ring(r: &RingProblem, pairs: &[(Cell, Cell)], at: At, weight: Weight) -> Result<Vec<Vec<C>>> {
    let rest = r.rotation.omega_rad_s == 0.0;
    let period = 2.0 * PI;
    let (seps, idx) = distinct(pairs.iter().map(|(p, q)| {
        let d = reduce(q.circ - p.circ, period, rest);
        (key(d, period), d)
    }));
    let per_sep: Vec<Vec<C>> = match at {
        At::Lambda(lambda) => {
            if !rest {
                return Err(speed_refused());
            }
            let v = seps
                .iter()
                .map(|&s| ring_at(r, lambda, s))
                .collect::<Result<Vec<C>>>()?;
            v.into_iter().map(|x| vec![x]).collect()
        }
        At::Bins(ws) => ring_bins(r, &seps, ws, weight)?,
    };
    Ok(idx.into_iter().map(|k| per_sep[k].clone()).collect())
}

/// `f(ω)` gives every separation's value at one bin; the result is laid out
/// `[sep][bin]`.
fn per_bin(
    n_seps: usize,
    ws: &[f64],
    mut f: impl FnMut(f64) -> Result<Vec<C>>,
) -> Result<Vec<Vec<C>>> {
    let mut out = vec![Vec::with_capacity(ws.len()); n_seps];
    for &w in ws {
        crate::cancel::check()?;
        for (o, v) in out.iter_mut().zip(f(w)?) {
            o.push(v);
        }
    }
    Ok(out)
}

fn speed_refused() -> crate::error::Error {
    error::invalid(
        "rolling.speed_km_h",
        "not 0",
        "the loaded modes are found at rest: the contact's modal coupling of a turning tire is not built",
    )
}

/// `[(S_n − λ ρh I)⁻¹]_11`, the ring's order-n term at a complex `λ`.
fn ring_g_at(r: &RingProblem, n: usize, lambda: C) -> C {
    let [s11, s12, s22] = ring::stiffness(&r.params, r.form, n);
    let mu = lambda * r.params.rho_h_kg_m2;
    Matrix2::new(s11 - mu, s12, s12, s22 - mu)
        .try_inverse()
        .map_or(C::new(f64::NAN, f64::NAN), |inv| inv[(0, 0)])
}

fn ring_at(r: &RingProblem, lambda: C, sep: f64) -> Result<C> {
    let p = &r.params;
    match r.n_max {
        Order::Exact => exact::ring_receptance_at(p, r.form, lambda, sep),
        Order::Finite(n_max) => {
            let sum: C = (0..=n_max)
                .map(|n| {
                    let eps = crate::model::neumann(n);
                    ring_g_at(r, n, lambda) * (eps * (n as f64 * sep).cos())
                })
                .sum();
            Ok(sum * (ring::residue_scale(p) * p.rho_h_kg_m2))
        }
    }
}

fn ring_bins(r: &RingProblem, seps: &[f64], ws: &[f64], weight: Weight) -> Result<Vec<Vec<C>>> {
    let p = &r.params;
    let rest = r.rotation.omega_rad_s == 0.0;
    let pts = |s: f64| RingPoints {
        drive_rad: 0.0,
        resp_rad: s,
    };
    match (r.n_max, rest) {
        (Order::Exact, true) => per_bin(seps.len(), ws, |w| {
            exact::ring_receptance_line(p, r.form, seps, w)
        }),
        (Order::Finite(n_max), true) => {
            let scale = ring::residue_scale(p) * p.rho_h_kg_m2;
            let cos: Vec<Vec<f64>> = seps
                .iter()
                .map(|&s| {
                    (0..=n_max)
                        .map(|n| crate::model::neumann(n) * (n as f64 * s).cos())
                        .collect()
                })
                .collect();
            let mut g = vec![ZERO; n_max + 1];
            per_bin(seps.len(), ws, |w| {
                for (n, gn) in g.iter_mut().enumerate() {
                    *gn = ring::g_inverse(p, r.form, n, w) * scale;
                }
                Ok(cos
                    .iter()
                    .map(|c| g.iter().zip(c).map(|(g, c)| g * c).sum())
                    .collect())
            })
        }
        (Order::Finite(n_max), false) => Ok(seps
            .iter()
            .map(|&s| {
                let set = RingRollingSet::new(p, r.form, n_max, pts(s), r.rotation);
                ws.iter()
                    .map(|&w| match weight {
                        Weight::One => set.terms(w).sum(),
                        Weight::Order => set.order_terms(w).sum(),
                    })
                    .collect()
            })
            .collect()),
        (Order::Exact, false) => seps
            .iter()
            .map(|&s| rolling::ring_receptances_exact(p, r.form, pts(s), r.rotation, ws, weight))
            .collect(),
    }
}

fn plate(pp: &PlateProblem, pairs: &[(Cell, Cell)], at: At, weight: Weight) -> Result<Vec<Vec<C>>> {
    PlateLayout::new(pp, pairs).eval(pp, at, weight)
}

/// What the plate's receptances between a list of pairs share whatever the
/// frequency: the distinct (separation, y_p, y_q), their separations, the
/// transverse factors and the truncation's cosine table at rest.
struct PlateLayout {
    /// Each distinct combination's separation index.
    sep_of: Vec<usize>,
    /// Each pair's combination.
    idx: Vec<usize>,
    /// The distinct separations.
    seps: Vec<f64>,
    /// `sin(k_n y_p) sin(k_n y_q)` per combination and order.
    shapes: Vec<Vec<f64>>,
    /// `ε_m cos(k_m ξ)` per separation (the truncated plate at rest).
    cos: Vec<Vec<f64>>,
    /// `Λ_mn` per transverse order and `m = 0..=M` (the truncated plate at
    /// rest), for evaluations at complex `λ`.
    lambdas: Vec<Vec<C>>,
    /// The truncated plate at speed summed by tables: each separation's
    /// folded table and the sign of its sine part, and per table
    /// `cos mψ`, `sin mψ` for `m = 0..=M` ([`plate_order_rolling_tables`]).
    folded: Vec<(usize, f64)>,
    trig: Vec<(Vec<f64>, Vec<f64>)>,
}

impl PlateLayout {
    fn new(pp: &PlateProblem, pairs: &[(Cell, Cell)]) -> Self {
        let p = &pp.params;
        let rest = pp.rotation.omega_rad_s == 0.0;
        // Distinct (separation, y_p, y_q); (y_p, y_q) is symmetric at any
        // speed (the transverse factor sin(k_n y_p) sin(k_n y_q) is), the
        // separation's sign only at rest.
        let combo = |(a, b): &(Cell, Cell)| {
            let xi = reduce(b.circ - a.circ, p.lx_m, rest);
            let (mut y0, mut y1) = (a.trans_m, b.trans_m);
            if key(y1, p.ly_m) < key(y0, p.ly_m) {
                std::mem::swap(&mut y0, &mut y1);
            }
            let k = (key(xi, p.lx_m), key(y0, p.ly_m), key(y1, p.ly_m));
            (k, (k.0, xi, y0, y1))
        };
        let (combos, idx) = distinct(pairs.iter().map(combo));
        let (seps, sep_of) = distinct(combos.iter().map(|c| (c.0, c.1)));
        let shapes = combos
            .iter()
            .map(|&(_, _, y0, y1)| {
                (1..=pp.n_max)
                    .map(|n| sin_pi(n as f64 * (y0 / p.ly_m)) * sin_pi(n as f64 * (y1 / p.ly_m)))
                    .collect()
            })
            .collect();
        let (cos, lambdas) = match pp.m_max {
            Order::Finite(m_max) if rest => (
                cos_table(p, m_max, &seps),
                (1..=pp.n_max)
                    .map(|n| (0..=m_max).map(|m| p.eigenvalue(m, n)).collect())
                    .collect(),
            ),
            _ => (Vec::new(), Vec::new()),
        };
        let (folded, trig) = match pp.m_max {
            Order::Finite(m_max) if !rest && m_max <= TABLE_MAX_ORDER => {
                rolling_trig(p, m_max, &seps)
            }
            _ => (Vec::new(), Vec::new()),
        };
        Self {
            sep_of,
            idx,
            seps,
            shapes,
            cos,
            lambdas,
            folded,
            trig,
        }
    }

    /// One transverse order of the truncated plate at rest at each `λ` of
    /// `lambdas` (complex, or `ω²` on the frequency axis), every
    /// separation, `[sep][λ]`: `Σ_m R ε_m cos(k_m ξ) / (Λ_mn − λ)` from the
    /// layout's tables.
    fn order_at(&self, pp: &PlateProblem, n: usize, lambdas: &[C]) -> Vec<Vec<C>> {
        let mut out = vec![Vec::with_capacity(lambdas.len()); self.seps.len()];
        for &lambda in lambdas {
            for (o, v) in out
                .iter_mut()
                .zip(self.order_and_slope(pp, n, lambda, false).0)
            {
                o.push(v);
            }
        }
        out
    }

    /// [`PlateLayout::order_at`] per separation and, with `slope`, its
    /// derivative in `λ`, `Σ_m R ε_m cos(k_m ξ) / (Λ_mn − λ)²`.
    fn order_and_slope(
        &self,
        pp: &PlateProblem,
        n: usize,
        lambda: C,
        slope: bool,
    ) -> (Vec<C>, Vec<C>) {
        let resid = crate::model::plate::residue_scale(&pp.params);
        let ls = &self.lambdas[n - 1];
        let len = ls.len();
        let (mut re, mut im) = (vec![0.0; len], vec![0.0; len]);
        let (mut dre, mut dim) = if slope {
            (vec![0.0; len], vec![0.0; len])
        } else {
            (Vec::new(), Vec::new())
        };
        // `1 / (Λ − λ)` and its square written out as the complex division
        // and product do them (the same numbers), in straight lines.
        let inv = |l: &C| {
            let (x, y) = (l.re - lambda.re, l.im - lambda.im);
            let n2 = x * x + y * y;
            ((1.0 * x + 0.0 * y) / n2, (0.0 * x - 1.0 * y) / n2)
        };
        for (k, l) in ls.iter().enumerate() {
            let (ir, ii) = inv(l);
            re[k] = ir * resid;
            im[k] = ii * resid;
        }
        if slope {
            for (k, l) in ls.iter().enumerate() {
                let (ir, ii) = inv(l);
                dre[k] = re[k] * ir - im[k] * ii;
                dim[k] = re[k] * ii + im[k] * ir;
            }
        }
        let value = self
            .cos
            .iter()
            .map(|c| C::new(dot(&re, c), dot(&im, c)))
            .collect();
        let deriv = if slope {
            self.cos
                .iter()
                .map(|c| C::new(dot(&dre, c), dot(&dim, c)))
                .collect()
        } else {
            Vec::new()
        };
        (value, deriv)
    }

    /// Every pair's receptance and its derivative in `λ` at a complex `λ`
    /// (the truncated plate at rest), one value per pair.
    fn at_with_slope(&self, pp: &PlateProblem, lambda: C) -> Result<(Vec<C>, Vec<C>)> {
        let ncombo = self.shapes.len();
        let (mut v, mut d) = (vec![ZERO; ncombo], vec![ZERO; ncombo]);
        for n in 1..=pp.n_max {
            crate::cancel::check()?;
            if self.shapes.iter().all(|s| s[n - 1] == 0.0) {
                continue;
            }
            let (g, dg) = self.order_and_slope(pp, n, lambda, true);
            for (c, shape) in self.shapes.iter().enumerate() {
                let s = shape[n - 1];
                if s != 0.0 {
                    v[c] += g[self.sep_of[c]] * s;
                    d[c] += dg[self.sep_of[c]] * s;
                }
            }
        }
        Ok((
            self.idx.iter().map(|&c| v[c]).collect(),
            self.idx.iter().map(|&c| d[c]).collect(),
        ))
    }

    fn eval(&self, pp: &PlateProblem, at: At, weight: Weight) -> Result<Vec<Vec<C>>> {
        let bins = at.len();
        // g[n − 1][sep][bin]
        let mut g = Vec::with_capacity(pp.n_max);
        for n in 1..=pp.n_max {
            crate::cancel::check()?;
            if self.shapes.iter().all(|s| s[n - 1] == 0.0) {
                g.push(Vec::new());
                continue;
            }
            g.push(plate_order(pp, n, self, at, weight)?);
        }
        let mut per_combo = Vec::with_capacity(self.shapes.len());
        for (c, shape) in self.shapes.iter().enumerate() {
            let k = self.sep_of[c];
            let mut v = vec![ZERO; bins];
            for (n, s) in shape.iter().enumerate() {
                if *s == 0.0 || g[n].is_empty() {
                    continue;
                }
                for (o, x) in v.iter_mut().zip(&g[n][k]) {
                    *o += x * *s;
                }
            }
            per_combo.push(v);
        }
        Ok(self.idx.iter().map(|&c| per_combo[c].clone()).collect())
    }
}

/// The free receptances between one list of pairs, prepared once for many
/// evaluations at complex `λ` (the loaded modes' refinement): the plate's
/// layout kept, the ring's few terms recomputed.
pub(crate) struct Prepared<'a> {
    model: &'a Model,
    pairs: &'a [(Cell, Cell)],
    plate: Option<PlateLayout>,
}

impl<'a> Prepared<'a> {
    /// The layout of `pairs` on `model`.
    pub(crate) fn new(model: &'a Model, pairs: &'a [(Cell, Cell)]) -> Self {
        let plate = match model {
            Model::Plate(pp) => Some(PlateLayout::new(pp, pairs)),
            Model::Ring(_) => None,
        };
        Self {
            model,
            pairs,
            plate,
        }
    }

    /// Every prepared pair's receptance and its derivative in `λ` at a
    /// complex `λ`, where the model has them in closed form (the truncated
    /// plate at rest; `None` otherwise: difference the values).
    pub(crate) fn with_slope(&self, lambda: C) -> Option<Result<(Vec<C>, Vec<C>)>> {
        match (self.model, &self.plate) {
            (Model::Plate(pp), Some(layout)) if !layout.lambdas.is_empty() => {
                Some(layout.at_with_slope(pp, lambda))
            }
            _ => None,
        }
    }

    /// [`receptances`] of the prepared pairs.
    pub(crate) fn eval(&self, at: At) -> Result<Vec<Vec<C>>> {
        match (self.model, &self.plate) {
            (Model::Plate(pp), Some(layout)) => layout.eval(pp, at, Weight::One),
            _ => receptances(self.model, self.pairs, at),
        }
    }
}

/// `G_n(ξ)` of one transverse order at every separation and bin,
/// `[sep][bin]`, m/N per unit transverse shape.
fn plate_order(
    pp: &PlateProblem,
    n: usize,
    layout: &PlateLayout,
    at: At,
    weight: Weight,
) -> Result<Vec<Vec<C>>> {
    let p = &pp.params;
    let rest = pp.rotation.omega_rad_s == 0.0;
    let seps = &layout.seps[..];
    let ws = match at {
        At::Lambda(lambda) => {
            if !rest {
                return Err(speed_refused());
            }
            if let Order::Finite(_) = pp.m_max {
                return Ok(layout.order_at(pp, n, &[lambda]));
            }
            return seps
                .iter()
                .map(|&s| exact::plate_order_receptance_at(p, n, lambda, s).map(|v| vec![v]))
                .collect();
        }
        At::Bins(ws) => ws,
    };
    let scale = 2.0 / (p.lx_m * p.ly_m);
    match (pp.m_max, rest) {
        (Order::Exact, true) => per_bin(seps.len(), ws, |w| {
            exact::plate_order_receptances(p, n, seps, w)
        }),
        // From the layout's tables at `λ = ω²`, as at a complex `λ`.
        (Order::Finite(_), true) => {
            let l2: Vec<C> = ws.iter().map(|&w| C::new(w * w, 0.0)).collect();
            Ok(layout.order_at(pp, n, &l2))
        }
        (Order::Exact, false) => {
            let psis: Vec<f64> = seps.iter().map(|&s| 2.0 * PI * s / p.lx_m).collect();
            Ok(
                rolling::plate_order_sums(p, n, &psis, pp.rotation, ws, None, weight)?
                    .into_iter()
                    .map(|v| v.into_iter().map(|x| x * scale).collect())
                    .collect(),
            )
        }
        (Order::Finite(m_max), false) if m_max <= TABLE_MAX_ORDER => {
            Ok(plate_order_rolling_tables(pp, n, m_max, layout, ws, weight))
        }
        (Order::Finite(m_max), false) => {
            plate_order_rolling_truncated(pp, n, m_max, seps, ws, weight)
        }
    }
}

/// `ε_m cos(k_m ξ)` for `m = 0..=m_max` at each separation.
fn cos_table(p: &PlateParams, m_max: usize, seps: &[f64]) -> Vec<Vec<f64>> {
    seps.iter()
        .map(|&s| {
            (0..=m_max)
                .map(|m| {
                    let eps = crate::model::neumann(m);
                    eps * crate::model::cos_pi(2.0 * m as f64 * (s / p.lx_m))
                })
                .collect()
        })
        .collect()
}

/// The highest circumferential order the truncated plate at speed is summed
/// for by tables of its terms ([`plate_order_rolling_tables`]); above it
/// the closed form less its tails costs less.
const TABLE_MAX_ORDER: usize = 4096;

/// `Σ_j a_j b_j` in eight independent accumulators (vector lanes).
fn dot(a: &[f64], b: &[f64]) -> f64 {
    const L: usize = 8;
    let mut acc = [0.0f64; L];
    let full = a.len().min(b.len()) / L * L;
    for (x, y) in a[..full].chunks_exact(L).zip(b[..full].chunks_exact(L)) {
        for j in 0..L {
            acc[j] += x[j] * y[j];
        }
    }
    for (j, (x, y)) in a[full..].iter().zip(&b[full..]).enumerate() {
        acc[j] += x * y;
    }
    crate::lanes::pairwise(&acc)
}

/// One order of the truncated plate at speed at every separation, summed
/// directly over `m = −M..=M` from tables: per bin the signed orders'
/// terms `t_±m = 1 / D_{±m,n}(ω)` once, paired as `a_m = t_m + t_−m` and
/// `b_m = i(t_m − t_−m)` (weighted by m: `m(t_m − t_−m)` and
/// `im(t_m + t_−m)`), so that `Σ_m t_m e^{imψ} = Σ_{m≥0} a_m cos mψ + b_m
/// sin mψ` and its mirror `ψ → −ψ` only flips the sine part: each
/// separation and its negative from one pair of real tables, as the fold
/// does at rest.
/// Each separation's folded table and the sign of its sine part, and per
/// distinct table `cos mψ`, `sin mψ` for `m = 0..=m_max`: what
/// [`plate_order_rolling_tables`] takes from the layout, made once for
/// every transverse order and bin.
#[allow(clippy::type_complexity)]
fn rolling_trig(
    p: &PlateParams,
    m_max: usize,
    seps: &[f64],
) -> (Vec<(usize, f64)>, Vec<(Vec<f64>, Vec<f64>)>) {
    let folded: Vec<(f64, f64)> = seps
        .iter()
        .map(|&s| {
            let r = reduce(s, p.lx_m, false);
            if r > 0.5 * p.lx_m {
                (p.lx_m - r, -1.0)
            } else {
                (r, 1.0)
            }
        })
        .collect();
    let (tables, which) = distinct(folded.iter().map(|&(f, _)| (key(f, p.lx_m), f)));
    let trig = tables
        .iter()
        .map(|&f| {
            (0..=m_max)
                .map(|m| {
                    let t = 2.0 * m as f64 * (f / p.lx_m);
                    (crate::model::cos_pi(t), sin_pi(t))
                })
                .unzip()
        })
        .collect();
    (
        which
            .into_iter()
            .zip(folded)
            .map(|(k, (_, sign))| (k, sign))
            .collect(),
        trig,
    )
}

fn plate_order_rolling_tables(
    pp: &PlateProblem,
    n: usize,
    m_max: usize,
    layout: &PlateLayout,
    ws: &[f64],
    weight: Weight,
) -> Vec<Vec<C>> {
    let p = &pp.params;
    let rot = pp.rotation;
    let rho = p.rho_h_kg_m2;
    let om = rot.omega_rad_s;
    let scale = 2.0 / (p.lx_m * p.ly_m);
    let (folded, trig) = (&layout.folded, &layout.trig);
    let base: Vec<C> = (0..=m_max)
        .map(|m| rolling::plate_base(p, m as i64, n, rot))
        .collect();
    let len = m_max + 1;
    let (mut ar, mut ai, mut br, mut bi) = (
        vec![0.0; len],
        vec![0.0; len],
        vec![0.0; len],
        vec![0.0; len],
    );
    let mut out = vec![Vec::with_capacity(ws.len()); folded.len()];
    let mut per_table = vec![(C::new(0.0, 0.0), C::new(0.0, 0.0)); trig.len()];
    let (base_re, base_im): (Vec<f64>, Vec<f64>) = base.iter().map(|b| (b.re, b.im)).unzip();
    for &w in ws {
        // `1 / (signed_loss(b, ω') − ρω'²)` with `ω' = ω ± mΩ`, written out
        // (the same operations as the complex division, so the same
        // numbers) in straight lines over m that the compiler vectorises.
        let term = |re: f64, im: f64, wr: f64| {
            let im = if wr > 0.0 {
                im
            } else if wr < 0.0 {
                -im
            } else {
                0.0
            };
            let x = re - rho * wr * wr;
            let n2 = x * x + im * im;
            (x / n2, -im / n2)
        };
        for m in 0..len {
            let mf = m as f64;
            let (pr, pi) = term(base_re[m], base_im[m], w + mf * om);
            let (qr, qi) = term(base_re[m], base_im[m], w - mf * om);
            let (qr, qi) = if m == 0 { (0.0, 0.0) } else { (qr, qi) };
            let (tp, tm) = (C::new(pr, pi), C::new(qr, qi));
            let (a, bb) = match weight {
                Weight::One => (tp + tm, C::new(0.0, 1.0) * (tp - tm)),
                Weight::Order => ((tp - tm) * mf, C::new(0.0, mf) * (tp + tm)),
            };
            ar[m] = a.re;
            ai[m] = a.im;
            br[m] = bb.re;
            bi[m] = bb.im;
        }
        for (t, (c, sn)) in per_table.iter_mut().zip(trig) {
            *t = (
                C::new(dot(&ar, c), dot(&ai, c)),
                C::new(dot(&br, sn), dot(&bi, sn)),
            );
        }
        for (o, &(k, sign)) in out.iter_mut().zip(folded) {
            let (cos_part, sin_part) = per_table[k];
            o.push((cos_part + sin_part * sign) * scale);
        }
    }
    out
}

/// One order of the truncated plate at speed at every separation: the
/// closed form less its tails where each tail has one loss sign (and the
/// half-lattice series is short), the direct sum over `m = −M..=M`
/// elsewhere.
fn plate_order_rolling_truncated(
    pp: &PlateProblem,
    n: usize,
    m_max: usize,
    seps: &[f64],
    ws: &[f64],
    weight: Weight,
) -> Result<Vec<Vec<C>>> {
    let p = &pp.params;
    let rot = pp.rotation;
    let scale = 2.0 / (p.lx_m * p.ly_m);
    let psis: Vec<f64> = seps.iter().map(|&s| 2.0 * PI * s / p.lx_m).collect();
    let edge = (m_max + 1) as f64 * rot.omega_rad_s.abs();
    let fast: Vec<usize> = (0..ws.len()).filter(|&i| edge > ws[i].abs()).collect();
    let series: Vec<usize> = (0..psis.len())
        .filter(|&k| HalfSum::usable_at(psis[k].rem_euclid(2.0 * PI)))
        .collect();
    let mut out = vec![vec![C::new(f64::NAN, 0.0); ws.len()]; seps.len()];
    if !fast.is_empty() && !series.is_empty() {
        let wf: Vec<f64> = fast.iter().map(|&i| ws[i]).collect();
        let ps: Vec<f64> = series.iter().map(|&k| psis[k]).collect();
        let sums = rolling::plate_order_sums(p, n, &ps, rot, &wf, Some(m_max), weight)?;
        for (&k, v) in series.iter().zip(sums) {
            for (&i, x) in fast.iter().zip(v) {
                out[k][i] = x * scale;
            }
        }
    }
    let m = m_max as i64;
    for (k, &psi) in psis.iter().enumerate() {
        for (i, &w) in ws.iter().enumerate() {
            if !out[k][i].re.is_nan() {
                continue;
            }
            out[k][i] = (-m..=m)
                .map(|mm| {
                    C::from_polar(weight.of(mm), mm as f64 * psi)
                        / rolling::plate_denominator(p, mm, n, rot, w)
                })
                .sum::<C>()
                * scale;
        }
    }
    Ok(out)
}
