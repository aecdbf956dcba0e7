//! Line maps: the velocity along the circumference, each circumferential
//! order's time response computed once and spread over the positions.

use super::{
    cpu, finite_model, force_and_derivatives, modal_part, rename, response_bytes, Force, Kept,
    Record,
};
use crate::error::{self, Result};
use crate::map;
use crate::model::transient::{self as tm};
use crate::model::{cos_pi, plate};
use crate::problem::Model;
use std::f64::consts::PI;

/// A group of modes sharing one circumferential order, without the
/// circumferential factor, for line maps.
struct Group {
    /// The order (m for the plate, n for the ring).
    order: usize,
    kept: Kept,
}

/// The circumferential orders of `model` as groups of time modes (residues
/// without the factor `ε cos(k (x − x0))`), and the series' period and
/// reference position (the drive's, or 0 in the plate's cosine basis).
fn groups(
    model: &Model,
    cutoff_hz: f64,
    nyquist_hz: f64,
    budget_bytes: u128,
) -> Result<(Vec<Group>, f64, f64)> {
    finite_model(model)?;
    model.check_budget(budget_bytes)?;
    let mut out = Vec::new();
    match model {
        Model::Plate(p) => {
            let trunc = plate::Truncation {
                m_max: p.m_max.finite_or(0),
                n_max: p.n_max,
            };
            let s = map::plate_series(&p.params, trunc, p.basis, p.drive, p.resp.y_m);
            for m in 0..s.orders() {
                let mut kept = Kept::new(cutoff_hz);
                for r in s.offsets[m]..s.offsets[m + 1] {
                    let q = s.set.residue(r).re;
                    if q == 0.0 {
                        kept.n_silent += 1;
                        continue;
                    }
                    let name = || format!("plate mode (m, n) = ({m}, {})", r - s.offsets[m] + 1);
                    let mode = tm::plate_mode(s.set.pole(r), q).map_err(|e| rename(e, &name()))?;
                    kept.offer(mode, nyquist_hz, name)?;
                }
                out.push(Group { order: m, kept });
            }
            Ok((out, s.period, s.x0))
        }
        Model::Ring(r) => {
            for n in 0..=r.n_max.finite_or(0) {
                let mut kept = Kept::new(cutoff_hz);
                for (j, m) in tm::ring_line_modes(&r.params, r.form, n)?
                    .into_iter()
                    .enumerate()
                {
                    kept.offer(m, nyquist_hz, || {
                        format!("ring mode n = {n}, root {}", j + 1)
                    })?;
                }
                out.push(Group { order: n, kept });
            }
            Ok((out, 2.0 * PI, r.points.drive_rad))
        }
    }
}

/// Positions of a line map: `nx` angles from the drive point, degrees,
/// `−180 + 360 j / nx`.
pub fn map_angles_deg(nx: usize) -> Vec<f64> {
    (0..nx)
        .map(|j| -180.0 + 360.0 * j as f64 / nx as f64)
        .collect()
}

/// Bytes a line map of `nx` points over `n_samples` takes, for the budget.
pub fn map_bytes(n_samples: usize, nx: usize, force_len: usize) -> u128 {
    (n_samples as u128) * (nx as u128) * 8 + response_bytes(n_samples, force_len)
}

/// The velocity along the circumference through the response point (the
/// plate at the response's y, the ring at every θ), at `nx` positions
/// `map_angles_deg(nx)` from the drive, on the CPU in f64:
/// `[sample * nx + position]`, m/s. Each circumferential order's time
/// response is computed once and spread over the positions with its factor
/// `ε cos(k (x − x0))`; its left-out modes join the residual there.
pub fn line_map(
    model: &Model,
    force: &Force,
    record: &Record,
    cutoff_hz: f64,
    nx: usize,
    budget_bytes: u128,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Vec<f64>> {
    force.check_record(record)?;
    let (groups, period, x0) = groups(model, cutoff_hz, record.nyquist_hz(), budget_bytes)?;
    let n = record.n_samples;
    let f = force.samples(record);
    let drive = match model {
        Model::Plate(p) => p.drive.x_m,
        Model::Ring(r) => r.points.drive_rad,
    };
    let pos: Vec<f64> = map_angles_deg(nx)
        .iter()
        .map(|a| drive + a / 360.0 * period)
        .collect();
    let mut out = vec![0.0; n * nx];
    let mut cpu = cpu::CpuTime;
    let mut direct0 = vec![0.0; nx];
    let mut direct1 = vec![0.0; nx];
    for g in &groups {
        let eps = crate::model::neumann(g.order);
        // ε cos(k (x − x0)) = ε cos(π · 2 order (x − x0) / period), reduced
        // exactly.
        let fac: Vec<f64> = pos
            .iter()
            .map(|x| eps * cos_pi(2.0 * g.order as f64 * ((x - x0) / period)))
            .collect();
        for (j, c) in fac.iter().enumerate() {
            direct0[j] += c * g.kept.jump0;
            direct1[j] += c * g.kept.residual_m_n;
        }
        progress(1);
        if g.kept.set.is_empty() {
            continue;
        }
        let v = modal_part(&mut cpu, &g.kept.set, force, record, &f, &|_| {})?.v;
        for (k, vk) in v.iter().enumerate() {
            let row = &mut out[k * nx..(k + 1) * nx];
            for (o, c) in row.iter_mut().zip(&fac) {
                *o += c * vk;
            }
        }
    }
    // The direct terms: J0 f + F ḟ at each position (an impulse's are
    // delta terms at t = 0, not sampled).
    let [f0, f1, _] = force_and_derivatives(force, record, &f);
    for k in 0..n {
        let row = &mut out[k * nx..(k + 1) * nx];
        for j in 0..nx {
            row[j] += direct0[j] * f0[k] + direct1[j] * f1[k];
        }
    }
    if let Some(i) = out.iter().position(|v| !v.is_finite()) {
        return Err(error::invalid(
            "line map",
            out[i],
            &format!("is not finite at sample {} position {}", i / nx, i % nx),
        ));
    }
    Ok(out)
}

/// How many circumferential orders a line map of `model` computes (for
/// progress).
pub fn map_orders(model: &Model) -> u64 {
    match model {
        Model::Plate(p) => p.m_max.finite_or(0) as u64 + 1,
        Model::Ring(r) => r.n_max.finite_or(0) as u64 + 1,
    }
}
