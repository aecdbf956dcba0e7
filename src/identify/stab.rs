//! The stabilisation diagram and the choice of poles from it
//! (docs/model.md §11.2).
//!
//! A pole of order `p` is compared with the pole of order `p − 1` nearest
//! in frequency: **stable** when its frequency moved less than
//! `freq_rel`, its loss factor less than `damp_rel` (both relative) and
//! the MAC of its vector (participation vector, or shape with one
//! reference) with the other's is above `mac_min`; **frequency-stable**
//! when only the frequency holds; **unstable** otherwise (and at the
//! first order, which has nothing to compare with).
//!
//! Automatic choice: the stable poles of all orders, sorted by frequency,
//! fall into clusters wherever neighbours lie within `freq_rel` of each
//! other; a cluster holding two poles of one order is split at its widest
//! gap until none does; a cluster of at least `min_stable` poles is a
//! mode, represented by its pole of the highest order.

use super::plscf::Pole;
use num_complex::Complex64;

/// The stability criteria.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Criteria {
    /// Largest relative frequency change between orders (default 0.01).
    pub freq_rel: f64,
    /// Largest relative loss-factor change (default 0.05).
    pub damp_rel: f64,
    /// Smallest MAC of the vectors (default 0.98).
    pub mac_min: f64,
}

impl Default for Criteria {
    fn default() -> Self {
        Criteria {
            freq_rel: 0.01,
            damp_rel: 0.05,
            mac_min: 0.98,
        }
    }
}

/// How a pole compares with the previous order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Class {
    /// Frequency, damping and vector all within the criteria.
    Stable,
    /// Frequency within the criterion, damping or vector not.
    FrequencyStable,
    /// Neither (or the lowest order).
    Unstable,
}

impl Class {
    /// Word for reports and legends.
    pub fn word(self) -> &'static str {
        match self {
            Class::Stable => "stable",
            Class::FrequencyStable => "frequency-stable",
            Class::Unstable => "unstable",
        }
    }
}

/// Modal assurance criterion of two complex vectors, 0 to 1.
pub fn mac(a: &[Complex64], b: &[Complex64]) -> f64 {
    let ab: Complex64 = a.iter().zip(b).map(|(x, y)| x.conj() * y).sum();
    let aa: f64 = a.iter().map(|x| x.norm_sqr()).sum();
    let bb: f64 = b.iter().map(|x| x.norm_sqr()).sum();
    if aa > 0.0 && bb > 0.0 {
        ab.norm_sqr() / (aa * bb)
    } else {
        0.0
    }
}

/// Frequency (Hz) and loss factor of a Laplace pole (docs/model.md §11:
/// `Λ = −s²`, `f = √Re Λ / 2π`, `η = Im Λ / Re Λ`).
pub fn freq_loss(s: Complex64) -> (f64, f64) {
    crate::model::freq_and_loss(-(s * s))
}

/// The class of every pole of every order.
pub fn classify(orders: &[Vec<Pole>], c: &Criteria) -> Vec<Vec<Class>> {
    let mut out = Vec::with_capacity(orders.len());
    for (p, poles) in orders.iter().enumerate() {
        let prev = if p > 0 { &orders[p - 1][..] } else { &[][..] };
        out.push(
            poles
                .iter()
                .map(|pole| {
                    let (f, eta) = freq_loss(pole.s);
                    let Some(near) = prev.iter().min_by(|a, b| {
                        let fa = (freq_loss(a.s).0 - f).abs();
                        let fb = (freq_loss(b.s).0 - f).abs();
                        fa.total_cmp(&fb)
                    }) else {
                        return Class::Unstable;
                    };
                    let (f0, eta0) = freq_loss(near.s);
                    if (f - f0).abs() > c.freq_rel * f0 {
                        return Class::Unstable;
                    }
                    let damp_ok = (eta - eta0).abs() <= c.damp_rel * eta0.abs();
                    let vec_ok = mac(&pole.vector, &near.vector) >= c.mac_min;
                    if damp_ok && vec_ok {
                        Class::Stable
                    } else {
                        Class::FrequencyStable
                    }
                })
                .collect(),
        );
    }
    out
}

/// A chosen pole: where it comes from and how often it was stable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Chosen {
    /// Model order (1-based) of the pole taken.
    pub order: usize,
    /// Index among that order's poles.
    pub index: usize,
    /// Stable poles in its cluster (model orders at which it is stable).
    pub stable_count: usize,
}

/// The automatic choice (see the module doc), sorted by frequency.
pub fn select(
    orders: &[Vec<Pole>],
    classes: &[Vec<Class>],
    c: &Criteria,
    min_stable: usize,
) -> Vec<Chosen> {
    // (frequency, order index, pole index)
    let mut stable: Vec<(f64, usize, usize)> = Vec::new();
    for (p, cl) in classes.iter().enumerate() {
        for (i, &k) in cl.iter().enumerate() {
            if k == Class::Stable {
                stable.push((freq_loss(orders[p][i].s).0, p, i));
            }
        }
    }
    stable.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut clusters: Vec<Vec<(f64, usize, usize)>> = Vec::new();
    for item in stable {
        match clusters.last_mut() {
            Some(cl) if item.0 - cl.last().map_or(f64::NAN, |x| x.0) <= c.freq_rel * item.0 => {
                cl.push(item)
            }
            _ => clusters.push(vec![item]),
        }
    }
    let mut done = Vec::new();
    while let Some(cl) = clusters.pop() {
        let mut seen = std::collections::HashSet::new();
        let repeats = cl.iter().any(|x| !seen.insert(x.1));
        if repeats && cl.len() > 1 {
            let cut = (1..cl.len())
                .max_by(|&a, &b| (cl[a].0 - cl[a - 1].0).total_cmp(&(cl[b].0 - cl[b - 1].0)))
                .unwrap_or(1);
            let (lo, hi) = cl.split_at(cut);
            clusters.push(lo.to_vec());
            clusters.push(hi.to_vec());
        } else {
            done.push(cl);
        }
    }
    let mut chosen: Vec<Chosen> = done
        .into_iter()
        .filter(|cl| cl.len() >= min_stable)
        .filter_map(|cl| {
            let top = cl.iter().max_by_key(|x| x.1)?;
            Some(Chosen {
                order: top.1 + 1,
                index: top.2,
                stable_count: cl.len(),
            })
        })
        .collect();
    chosen.sort_by(|a, b| {
        let fa = freq_loss(orders[a.order - 1][a.index].s).0;
        let fb = freq_loss(orders[b.order - 1][b.index].s).0;
        fa.total_cmp(&fb)
    });
    chosen
}

/// The poles nearest to the user's approximate frequencies: for each, the
/// pole nearest to it at the highest model order that has a pole within
/// `window` (relative) of it, with the stable poles within the criteria's
/// frequency tolerance of it counted; `Err(f)` names a frequency with none.
pub fn nearest(
    orders: &[Vec<Pole>],
    classes: &[Vec<Class>],
    freqs_hz: &[f64],
    window: f64,
    c: &Criteria,
) -> std::result::Result<Vec<Chosen>, f64> {
    let mut out = Vec::with_capacity(freqs_hz.len());
    for &f in freqs_hz {
        let found = orders.iter().enumerate().rev().find_map(|(p, poles)| {
            poles
                .iter()
                .enumerate()
                .map(|(i, pole)| (i, (freq_loss(pole.s).0 - f).abs()))
                .filter(|&(_, d)| d <= window * f)
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(i, _)| (p, i))
        });
        let Some((p, i)) = found else {
            return Err(f);
        };
        let f_pole = freq_loss(orders[p][i].s).0;
        let stable_count = classes
            .iter()
            .enumerate()
            .flat_map(|(q, cl)| cl.iter().enumerate().map(move |(j, &k)| (q, j, k)))
            .filter(|&(q, j, k)| {
                k == Class::Stable
                    && (freq_loss(orders[q][j].s).0 - f_pole).abs() <= c.freq_rel * f_pole
            })
            .count();
        out.push(Chosen {
            order: p + 1,
            index: i,
            stable_count,
        });
    }
    Ok(out)
}
