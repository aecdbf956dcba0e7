//! The plate's transverse series summed to a tolerance (docs/model.md §6):
//! `Σ_n w_n S_n` with `w_n = sin(k_n y) sin(k_n y0)`, exact in m, over
//! every transverse order.
//!
//! For large n the per-order sum (the lattice sum over m) has the
//! asymptotic form `S_n = n^{-3} (a0 + a1 n^{-2} + a2 n^{-4} + …)`: the
//! m-sum becomes `∫ dk / P_n(k²)` up to images smaller than
//! `e^{−Im κ L}`, and scaling `k = k_n κ` leaves a series in `k_n^{-2}`
//! whose terms bring in the tensions, then `s − ρhω²`. Off the drive line
//! (`x ≠ x0`) the far orders decay exponentially instead, which the
//! estimate below sees as a tiny tail.
//!
//! The sum runs over `n = 1..N`, `N = 32, 64, …`; at each `N` the three
//! orders `N/2, 3N/4, N` (evaluated exactly) fix `a0, a1, a2` per bin, and
//! the tail is `a0 τ3 + a1 τ5 + a2 τ7` with `τp = Σ_{n>N} w_n n^{-p}`, sums
//! that do not depend on the bin (computed once, [`TailSums`], to
//! `n = 2^18`, beyond which `Σ |w_n| n^{-3} < 8e-12`). The estimated error
//! is the difference from the two-term tail fixed by `3N/4, N`, plus that
//! remainder; a bin is done when it is at most `tol` times its condition
//! scale `Σ_n |w_n S_n|` (which at the drive point equals |Y| within a small
//! factor).

use super::{plate_order_sums, trans_factor, C};

use crate::error::Result;
use crate::model::plate::{Basis, PlateParams, PlatePoint};

/// The most transverse orders a converged sum takes.
pub const N_CAP: usize = 32768;

/// The first `N` at which the tail is estimated.
const N_START: usize = 32;

/// The sums `τp` run to this order; the rest is bounded.
const N_FAR: usize = 1 << 18;

/// `τp(N) = Σ_{n>N} w_n n^{-p}` (p = 3, 5, 7) and `Σ_{n>N} |w_n| n^{-3}` at
/// every `N = 32, 64, …, N_CAP`, for one pair of transverse positions.
#[derive(Debug, Clone)]
pub struct TailSums {
    at: Vec<(usize, [f64; 4])>,
}

impl TailSums {
    /// The sums for drive and response positions `drive`, `resp`.
    pub fn new(p: &PlateParams, drive: PlatePoint, resp: PlatePoint) -> TailSums {
        let mut at = Vec::new();
        let mut marks: Vec<usize> = std::iter::successors(Some(N_START), |&n| Some(2 * n))
            .take_while(|&n| n <= N_CAP)
            .collect();
        let mut acc = [0.0f64; 4];
        // sin(n θ) by the three-term recurrence, run downwards (smallest
        // terms first) and restarted from the exact value every 1024 orders.
        let (ty, t0) = (resp.y_m / p.ly_m, drive.y_m / p.ly_m);
        let (cy, c0) = (
            2.0 * super::super::cos_pi(ty),
            2.0 * super::super::cos_pi(t0),
        );
        let exact = |n: usize| {
            let nf = n as f64;
            (super::super::sin_pi(nf * ty), super::super::sin_pi(nf * t0))
        };
        let (mut above, mut here) = (exact(N_FAR + 1), exact(N_FAR));
        for n in (1..=N_FAR).rev() {
            if marks.last() == Some(&n) {
                at.push((n, acc));
                marks.pop();
            }
            if n % 1024 == 0 {
                (above, here) = (exact(n + 1), exact(n));
            }
            let w = here.0 * here.1;
            let below = (cy * here.0 - above.0, c0 * here.1 - above.1);
            (above, here) = (here, below);
            let x = 1.0 / n as f64;
            let x3 = x * x * x;
            acc[0] += w * x3;
            acc[1] += w * x3 * x * x;
            acc[2] += w * x3 * x * x * x * x;
            acc[3] += w.abs() * x3;
        }
        at.reverse();
        TailSums { at }
    }

    fn at(&self, n: usize) -> [f64; 4] {
        self.at
            .iter()
            .find(|(m, _)| *m == n)
            .map(|(_, v)| *v)
            .unwrap_or([0.0; 4])
    }
}

/// `Σ_{n>N_FAR} |w_n| n^{-3} ≤ 1 / (2 N_FAR²)`.
const FAR_BOUND: f64 = 1.0 / (2.0 * (N_FAR as f64) * (N_FAR as f64));

/// How a converged sum ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Convergence {
    /// Transverse orders summed, the most over the bins.
    pub orders: usize,
    /// Estimated error of the tail, the largest over the bins, as a
    /// fraction of the bin's condition scale `ω Σ_n |term_n|`.
    pub est_rel: f64,
    /// The tolerance asked for.
    pub tol: f64,
}

impl Convergence {
    /// The larger report of two blocks of bins.
    pub fn merge(self, other: Convergence) -> Convergence {
        Convergence {
            orders: self.orders.max(other.orders),
            est_rel: self.est_rel.max(other.est_rel),
            tol: self.tol,
        }
    }

    /// True when every bin met the tolerance.
    pub fn met(&self) -> bool {
        self.est_rel <= self.tol
    }
}

/// The plate's mobility at every bin, exact in m and converged in n, m/(N s),
/// with the report of orders used and estimated error: `Σ_n w_n S_n` with
/// orders doubled from 32 until the estimated tail error is at most `tol`
/// of each bin's condition scale (see the module's notes), or [`N_CAP`]
/// orders; the tail estimate added.
pub fn plate_converged(
    p: &PlateParams,
    basis: Basis,
    drive: PlatePoint,
    resp: PlatePoint,
    omegas_rad_s: &[f64],
    tol: f64,
    tails: &TailSums,
) -> Result<(Vec<C>, Convergence)> {
    let weight = |n: usize| (n, trans_factor(p, n, drive, resp));
    let mut n = N_START;
    let (mut y, mut size) = plate_order_sums(
        p,
        &mut (1..=n).map(weight),
        basis,
        drive,
        resp,
        omegas_rad_s,
    )?;
    loop {
        let nodes = [n / 2, 3 * n / 4, n];
        let mut vals = Vec::with_capacity(3);
        for &k in &nodes {
            let (s, _) = plate_order_sums(
                p,
                &mut std::iter::once((k, 1.0)),
                basis,
                drive,
                resp,
                omegas_rad_s,
            )?;
            vals.push(s);
        }
        let xs = nodes.map(|k| 1.0 / (k as f64 * k as f64));
        let cubes = nodes.map(|k| (k as f64).powi(3));
        let [t3, t5, t7, t_abs] = tails.at(n);
        let mut worst: f64 = 0.0;
        let mut tails_now = Vec::with_capacity(y.len());
        for i in 0..y.len() {
            let v = [0, 1, 2].map(|j| vals[j][i] * cubes[j]);
            // Quadratic in x = n^{-2} through the three orders (Newton form).
            let d1 = (v[1] - v[0]) / (xs[1] - xs[0]);
            let d12 = (v[2] - v[1]) / (xs[2] - xs[1]);
            let d2 = (d12 - d1) / (xs[2] - xs[0]);
            let a2 = d2;
            let a1 = d1 - d2 * (xs[0] + xs[1]);
            let a0 = v[0] - d1 * xs[0] + d2 * (xs[0] * xs[1]);
            // The line through the last two.
            let b0 = v[2] - d12 * xs[2];
            let tail3 = a0 * t3 + a1 * t5 + a2 * t7;
            let tail2 = b0 * t3 + d12 * t5;
            let est = (tail3 - tail2).norm() + a0.norm() * FAR_BOUND;
            let cond = size[i] + a0.norm() * t_abs;
            let rel = if cond > 0.0 { est / cond } else { 0.0 };
            worst = worst.max(if rel.is_finite() { rel } else { f64::INFINITY });
            tails_now.push(tail3);
        }
        if worst <= tol || n >= N_CAP {
            let scale = super::super::plate::residue_scale(p) * p.rho_h_kg_m2;
            for ((a, t), &w) in y.iter_mut().zip(tails_now).zip(omegas_rad_s) {
                *a = C::new(0.0, w) * ((*a + t) * scale);
            }
            let report = Convergence {
                orders: n,
                est_rel: worst,
                tol,
            };
            return Ok((y, report));
        }
        let (more, more_size) = plate_order_sums(
            p,
            &mut (n + 1..=2 * n).map(weight),
            basis,
            drive,
            resp,
            omegas_rad_s,
        )?;
        for ((a, z), (b, w)) in y
            .iter_mut()
            .zip(size.iter_mut())
            .zip(more.into_iter().zip(more_size))
        {
            *a += b;
            *z += w;
        }
        n *= 2;
    }
}
