//! Truncation studies: the plate's mobility for a grid of truncations
//! (M_i, N_j) in one pass over the modes.
//!
//! With `T_mn(ω) = R_mn / (Λ_mn − ω²)`, the truncated mobility is
//! `Y_{M,N}(ω) = iω Σ_{n ≤ N} Σ_{m ≤ M} T_mn`. The modes of the largest
//! truncation are summed once, in groups (n, M_{i−1} < m ≤ M_i); prefix sums
//! over i and over n then give every (M_i, N_j) at once. The cost is that of
//! one sweep of the largest truncation, not of one sweep per truncation.

use crate::error::{self, Result};
use crate::model::exact;
use crate::model::plate::{self, Basis, PlateParams, PlatePoint, Truncation};
use crate::sweep::{cpu, Backend};
use num_complex::Complex64;

/// A grid of truncations.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Grid {
    /// Circumferential truncations M_i, increasing, distinct.
    pub ms: Vec<usize>,
    /// Transverse truncations N_j ≥ 1, increasing, distinct.
    pub ns: Vec<usize>,
}

impl Grid {
    /// A validated grid (sorted and deduplicated).
    pub fn new(mut ms: Vec<usize>, mut ns: Vec<usize>) -> Result<Self> {
        ms.sort_unstable();
        ms.dedup();
        ns.sort_unstable();
        ns.dedup();
        if ms.is_empty() {
            return Err(error::invalid(
                "m_list",
                "[]",
                "needs at least one circumferential truncation M",
            ));
        }
        if ns.is_empty() || ns[0] == 0 {
            return Err(error::invalid(
                "n_list",
                format!("{ns:?}"),
                "needs transverse truncations N >= 1",
            ));
        }
        Ok(Self { ms, ns })
    }

    /// The largest truncation.
    pub fn largest(&self) -> Truncation {
        Truncation {
            m_max: *self.ms.last().unwrap(),
            n_max: *self.ns.last().unwrap(),
        }
    }
}

/// Mobilities of every truncation: `y[(i * ns.len() + j) * bins + b]` for
/// `(M_i, N_j)` and bin b, m/(N s).
#[derive(Debug, Clone)]
pub struct Study {
    /// The grid.
    pub grid: Grid,
    /// Number of bins.
    pub bins: usize,
    /// Mobilities, truncation-major.
    pub y: Vec<Complex64>,
    /// Static flexibility `Σ R/Λ` of each truncation, `[i * ns.len() + j]`,
    /// m/N: what its modes give at ω = 0 before the factor iω.
    pub statics: Vec<Complex64>,
}

impl Study {
    /// Mobility of truncation `(M_i, N_j)`, every bin.
    pub fn get(&self, i: usize, j: usize) -> &[Complex64] {
        let k = i * self.grid.ns.len() + j;
        &self.y[k * self.bins..(k + 1) * self.bins]
    }

    /// Truncation `(M_i, N_j)` with the static residual of the modes it
    /// leaves out, `Y + iω (F_exact − Σ_{kept} R/Λ)` with `F_exact` the exact
    /// static flexibility: the modes beyond the truncation, if they lie far
    /// above ω, act as a frequency-independent flexibility.
    pub fn residual_corrected(
        &self,
        i: usize,
        j: usize,
        exact_static: Complex64,
        omegas: &[f64],
    ) -> Vec<Complex64> {
        let nj = self.grid.ns.len();
        let tail = exact_static - self.statics[i * nj + j];
        self.get(i, j)
            .iter()
            .zip(omegas)
            .map(|(y, &w)| y + Complex64::new(0.0, w) * tail)
            .collect()
    }

    /// Every truncation's mobility, `[i * ns.len() + j]`.
    pub fn table(&self) -> Vec<&[Complex64]> {
        let nj = self.grid.ns.len();
        (0..self.grid.ms.len() * nj)
            .map(|k| self.get(k / nj, k % nj))
            .collect()
    }

    /// The exact reference of this study and its target, dB
    /// ([`reference_for_table`] of [`Study::table`]).
    pub fn reference(
        &self,
        p: &PlateParams,
        basis: Basis,
        drive: PlatePoint,
        resp: PlatePoint,
        freqs_hz: &[f64],
        omegas: &[f64],
    ) -> Result<(ExactReference, f64)> {
        reference_for_table(
            p,
            basis,
            drive,
            resp,
            freqs_hz,
            omegas,
            self.grid.largest().n_max,
            &self.table(),
        )
    }

    /// The error table: every truncation's level error against `exact`,
    /// plain and with the static residual
    /// ([`Study::residual_corrected`]), `[i * ns.len() + j]`.
    pub fn errors(
        &self,
        exact: &ExactReference,
        freqs_hz: &[f64],
        omegas: &[f64],
    ) -> Vec<CellError> {
        let nj = self.grid.ns.len();
        (0..self.grid.ms.len() * nj)
            .map(|k| {
                let (i, j) = (k / nj, k % nj);
                CellError {
                    plain: db_error(freqs_hz, self.get(i, j), &exact.y),
                    residual: db_error(
                        freqs_hz,
                        &self.residual_corrected(i, j, exact.statics, omegas),
                        &exact.y,
                    ),
                }
            })
            .collect()
    }
}

/// One truncation's row of the error table.
#[derive(Debug, Clone)]
pub struct CellError {
    /// The truncated sum against the reference.
    pub plain: DbError,
    /// The truncated sum plus the static residual against the reference.
    pub residual: DbError,
}

/// Refuses a study whose modal set, sums and mobilities would not fit the
/// memory budget, before anything is allocated: `grid`'s largest
/// truncation over `bins` bins. `orders` names the options that set the
/// grid, `all` those of the grid and the bins, as the user writes them.
pub fn check_budget(grid: &Grid, bins: usize, orders: &str, all: &str) -> Result<()> {
    let big = grid.largest();
    crate::budget::check_plate_set(big, orders)?;
    let (ni, nj) = (grid.ms.len() as u128, grid.ns.len() as u128);
    crate::budget::check(
        "the truncation study's sums and mobilities",
        (big.n_max as u128 * ni + ni * nj).checked_mul(bins as u128 * 16),
        all,
    )
}

/// Every truncation's `Σ_{n ≤ N_j} Σ_{m ≤ M_i}` of one bin's group sums
/// `s[(n − 1) * ms.len() + i]`, `[i * ns.len() + j]`.
fn prefix_sums(grid: &Grid, n_max: usize, s: &[Complex64]) -> Vec<Complex64> {
    let (ni, nj) = (grid.ms.len(), grid.ns.len());
    let mut out = vec![Complex64::new(0.0, 0.0); ni * nj];
    // acc[i] = Σ_{n' ≤ n} Σ_{i' ≤ i} S_{n', i'}, advanced n by n.
    let mut acc = vec![Complex64::new(0.0, 0.0); ni];
    let mut j = 0;
    for n in 1..=n_max {
        let mut run = Complex64::new(0.0, 0.0);
        for (i, a) in acc.iter_mut().enumerate() {
            run += s[(n - 1) * ni + i];
            *a += run;
        }
        if j < nj && grid.ns[j] == n {
            for (i, a) in acc.iter().enumerate() {
                out[i * nj + j] = *a;
            }
            j += 1;
        }
    }
    out
}

/// Runs the study on `backend` in one pass over the largest truncation's
/// modes.
#[allow(clippy::too_many_arguments)]
pub fn study(
    backend: &mut dyn Backend,
    p: &PlateParams,
    grid: &Grid,
    basis: Basis,
    drive: PlatePoint,
    resp: PlatePoint,
    omegas: &[f64],
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Study> {
    let big = grid.largest();
    // n-major modal set: index (n − 1)(M + 1) + m.
    let set = plate::modal_set(p, big, basis, drive, resp);
    let row = big.m_max + 1;
    let mut offsets = vec![0];
    // Groups (n, M_{i−1} < m ≤ M_i); the last M_i is M, so group (n, 0)
    // starts where (n − 1, last) ends.
    for n in 0..big.n_max {
        for &m in &grid.ms {
            offsets.push(n * row + m + 1);
        }
    }
    let sums = backend.group_sums(&set, &offsets, omegas, progress)?;
    let n_groups = offsets.len() - 1;
    let bins = omegas.len();
    let (ni, nj) = (grid.ms.len(), grid.ns.len());
    let mut y = vec![Complex64::new(0.0, 0.0); ni * nj * bins];
    for (b, &w) in omegas.iter().enumerate() {
        let per = prefix_sums(grid, big.n_max, &sums[b * n_groups..(b + 1) * n_groups]);
        for (k, v) in per.iter().enumerate() {
            y[k * bins + b] = Complex64::new(0.0, w) * v;
        }
    }
    // The static terms Σ R/Λ of every group: one frequency, so O(modes)
    // work, always in f64 on the CPU (on a GPU a single bin would leave
    // nearly every lane idle).
    let statics = prefix_sums(
        grid,
        big.n_max,
        &cpu::group_sums(&set, &offsets, &[0.0], &|_| {}),
    );
    Ok(Study {
        grid: grid.clone(),
        bins,
        y,
        statics,
    })
}

/// Error of one truncation against a reference, in dB.
#[derive(Debug, Clone, PartialEq)]
pub struct DbError {
    /// Largest |ΔL| over the band, dB.
    pub max_db: f64,
    /// Rms ΔL over the band, dB.
    pub rms_db: f64,
    /// Rms ΔL per octave band (NaN where a band holds no bin), dB.
    pub octave_rms_db: Vec<f64>,
}

/// Nominal octave-band centre frequencies, Hz.
pub const OCTAVES_HZ: [f64; 8] = [31.5, 63.0, 125.0, 250.0, 500.0, 1000.0, 2000.0, 4000.0];

/// Level difference `20 log10 |y| − 20 log10 |y_ref|` over the bins with
/// `f > 0`, summarised overall and per octave band (`fc/√2 ≤ f < fc √2`).
pub fn db_error(freqs_hz: &[f64], y: &[Complex64], y_ref: &[Complex64]) -> DbError {
    let d: Vec<(f64, f64)> = freqs_hz
        .iter()
        .zip(y.iter().zip(y_ref))
        .filter(|(f, _)| **f > 0.0)
        .map(|(f, (a, b))| (*f, 20.0 * (a.norm() / b.norm()).log10()))
        .collect();
    let rms = |v: &[f64]| {
        if v.is_empty() {
            f64::NAN
        } else {
            (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
        }
    };
    let all: Vec<f64> = d.iter().map(|x| x.1).collect();
    let octave_rms_db = OCTAVES_HZ
        .iter()
        .map(|fc| {
            let (lo, hi) = (fc / 2f64.sqrt(), fc * 2f64.sqrt());
            let v: Vec<f64> = d
                .iter()
                .filter(|x| x.0 >= lo && x.0 < hi)
                .map(|x| x.1)
                .collect();
            rms(&v)
        })
        .collect();
    DbError {
        max_db: all.iter().fold(0.0, |m, x| m.max(x.abs())),
        rms_db: rms(&all),
        octave_rms_db,
    }
}

/// The reference of a truncation study: the plate's mobility exact in m
/// (closed form, docs/model.md §6) with transverse orders `1..=n_max`.
#[derive(Debug, Clone)]
pub struct ExactReference {
    /// Transverse orders of the reference.
    pub n_max: usize,
    /// Mobility per bin, m/(N s).
    pub y: Vec<Complex64>,
    /// Static flexibility `lim Y / (iω)`, exact in m with the same orders,
    /// m/N.
    pub statics: Complex64,
    /// Estimated rms level error of the reference itself, dB: a third of
    /// its change over the last doubling of `n_max` (the tail in n falls like
    /// `1/N²`, so the error after a doubling is a third of the change).
    pub est_rms_db: f64,
}

/// Builds the exact reference, doubling the transverse orders from
/// `n_start` until its estimated error is at most `target_db(y)` (a function
/// of the reference, so that it can be a fraction of the smallest error a
/// study measures against it) or `n_cap` is reached; each doubling adds only
/// the new orders.
#[allow(clippy::too_many_arguments)]
pub fn exact_reference(
    p: &PlateParams,
    basis: Basis,
    drive: PlatePoint,
    resp: PlatePoint,
    freqs_hz: &[f64],
    omegas: &[f64],
    n_start: usize,
    n_cap: usize,
    target_db: &dyn Fn(&[Complex64]) -> f64,
) -> Result<ExactReference> {
    let add = |y: &mut Vec<Complex64>, lo: usize, hi: usize| -> Result<()> {
        let part = crate::lanes::map_blocks(omegas, &|_| {}, |ws| {
            exact::plate_mobilities_orders(p, lo..=hi, basis, drive, resp, ws)
        })?;
        y.iter_mut().zip(part).for_each(|(a, b)| *a += b);
        Ok(())
    };
    let mut n = n_start.max(1);
    let mut y = vec![Complex64::new(0.0, 0.0); omegas.len()];
    add(&mut y, 1, n)?;
    loop {
        let prev = y.clone();
        add(&mut y, n + 1, 2 * n)?;
        n *= 2;
        let est = db_error(freqs_hz, &prev, &y).rms_db / 3.0;
        if est <= target_db(&y) || n >= n_cap {
            let statics = exact::plate_static(p, n, basis, drive, resp)?;
            return Ok(ExactReference {
                n_max: n,
                y,
                statics,
                est_rms_db: est,
            });
        }
    }
}

/// The reference a truncation study is measured against: exact in m, with
/// transverse orders doubled from 4 N (N the table's largest) until its own
/// estimated error is at most 1 % of the smallest plain error in the table
/// (`table`: every truncation's mobility per bin), capped at 2¹⁷ orders.
/// Returns the reference and that target, dB.
#[allow(clippy::too_many_arguments)]
pub fn reference_for_table(
    p: &PlateParams,
    basis: Basis,
    drive: PlatePoint,
    resp: PlatePoint,
    freqs_hz: &[f64],
    omegas: &[f64],
    n_largest: usize,
    table: &[&[Complex64]],
) -> Result<(ExactReference, f64)> {
    let target = |y_ref: &[Complex64]| -> f64 {
        0.01 * table
            .iter()
            .map(|t| db_error(freqs_hz, t, y_ref).rms_db)
            .fold(f64::INFINITY, f64::min)
    };
    let exact = exact_reference(
        p,
        basis,
        drive,
        resp,
        freqs_hz,
        omegas,
        4 * n_largest,
        1 << 17,
        &target,
    )?;
    let t = target(&exact.y);
    Ok((exact, t))
}
