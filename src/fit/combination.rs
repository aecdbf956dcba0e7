//! The combinations the data pin down where single parameters are not
//! identified: well-determined monomials of the flagged parameters, and for
//! the plate the combinations of each transverse order the data hold.

use super::{stats, Combination, Objective, ParamFit, Scale};
use crate::problem::Model;

/// The combinations pinned down where parameters are flagged: the
/// well-determined directions among the flagged parameters (monomials), and
/// for the plate the combinations of docs/model.md §8 of the transverse
/// orders the data hold.
pub(super) fn combinations(
    obj: &Objective,
    fitted: &Model,
    q: &[f64],
    cov: &stats::Covariance,
    params: &[ParamFit],
) -> Vec<Combination> {
    let flagged: Vec<usize> = params
        .iter()
        .enumerate()
        .filter(|(_, p)| !p.identified() && p.at_bound.is_none())
        .map(|(i, _)| i)
        .collect();
    if flagged.is_empty() {
        return Vec::new();
    }
    let scale: Vec<f64> = params
        .iter()
        .map(|p| match p.info.scale() {
            Scale::Log => 1.0,
            Scale::Linear => 1.0 / p.value.abs().max(0.01),
        })
        .collect();
    let mut out: Vec<Combination> = stats::pinned_combinations(cov, &flagged, &scale, 0.1)
        .into_iter()
        .map(|m| Combination {
            text: m
                .terms
                .iter()
                .map(|(i, e)| format!("{}^{e:.3}", params[*i].info.key))
                .collect::<Vec<_>>()
                .join(" * "),
            value: None,
            rel_se: m.rel_se,
        })
        .collect();
    if let Model::Plate(_) = fitted {
        out.extend(plate_combinations(obj, q, cov, params));
    }
    out
}

/// A combination of the plate's parameters for transverse order n.
struct PlateCombo {
    text: &'static str,
    unit: &'static str,
    keys: &'static [&'static str],
    value: fn(&crate::model::plate::PlateParams, usize) -> f64,
}

const PLATE_COMBOS: &[PlateCombo] = &[
    PlateCombo {
        text: "s + T_y k_n^2 + B_y k_n^4",
        unit: "N/m^3",
        keys: &["s_n_m3", "ty_n_m", "by_nm"],
        value: |p, n| {
            let k2 = p.k_n(n).powi(2);
            p.s_n_m3 + p.ty_n_m * k2 + p.by_nm * k2 * k2
        },
    },
    PlateCombo {
        text: "eta_s s + eta_Ty T_y k_n^2 + eta_By B_y k_n^4",
        unit: "N/m^3",
        keys: &["eta_s", "eta_ty", "eta_by", "s_n_m3", "ty_n_m", "by_nm"],
        value: |p, n| {
            let k2 = p.k_n(n).powi(2);
            p.eta_s * p.s_n_m3 + p.eta_ty * p.ty_n_m * k2 + p.eta_by * p.by_nm * k2 * k2
        },
    },
    PlateCombo {
        text: "T_x + 2 B_xy k_n^2",
        unit: "N/m",
        keys: &["tx_n_m", "bxy_nm"],
        value: |p, n| p.tx_n_m + 2.0 * p.bxy_nm * p.k_n(n).powi(2),
    },
    PlateCombo {
        text: "eta_Tx T_x + 2 eta_Bxy B_xy k_n^2",
        unit: "N/m",
        keys: &["eta_tx", "eta_bxy", "tx_n_m", "bxy_nm"],
        value: |p, n| p.eta_tx * p.tx_n_m + 2.0 * p.eta_bxy * p.bxy_nm * p.k_n(n).powi(2),
    },
];

/// The transverse orders the targets hold: those of the table's rows, and
/// for an FRF those seen at its points that cut on below its top bin.
fn transverse_orders(obj: &Objective, q: &[f64]) -> Vec<usize> {
    let mut orders: Vec<usize> = obj.rows().iter().map(|m| m.trans_order).collect();
    if let (Some(fp), Model::Plate(p)) = (&obj.frf, obj.model_at(q)) {
        let top = fp.omegas.iter().copied().fold(0.0, f64::max);
        for n in 1..=p.n_max.min(64) {
            let seen = crate::model::sin_pi(n as f64 * p.drive.y_m / p.params.ly_m)
                * crate::model::sin_pi(n as f64 * p.resp.y_m / p.params.ly_m);
            if seen != 0.0 && p.params.cut_on_rad_s(n) < top {
                orders.push(n);
            }
        }
    }
    orders.sort_unstable();
    orders.dedup();
    orders
}

fn plate_combinations(
    obj: &Objective,
    q: &[f64],
    cov: &stats::Covariance,
    params: &[ParamFit],
) -> Vec<Combination> {
    let mut out = Vec::new();
    for combo in PLATE_COMBOS {
        let involved: Vec<usize> = (0..params.len())
            .filter(|&i| combo.keys.contains(&params[i].info.key))
            .collect();
        if !involved.iter().any(|&i| !params[i].identified()) {
            continue;
        }
        for n in transverse_orders(obj, q) {
            let f = |q: &[f64]| match obj.model_at(q) {
                Model::Plate(p) => (combo.value)(&p.params, n),
                Model::Ring(_) => f64::NAN,
            };
            let v = f(q);
            if !(v.is_finite() && v != 0.0) {
                continue;
            }
            // Gradient on the fit scales by central differences.
            let g: Vec<f64> = (0..q.len())
                .map(|i| {
                    let h = 1e-6 * q[i].abs().max(1e-3);
                    let (mut a, mut b) = (q.to_vec(), q.to_vec());
                    a[i] += h;
                    b[i] -= h;
                    (f(&a) - f(&b)) / (2.0 * h)
                })
                .collect();
            let se = cov.se_of(&g);
            out.push(Combination {
                text: format!("{} (n = {n}), {}", combo.text, combo.unit),
                value: Some(v),
                rel_se: se / v.abs(),
            });
        }
    }
    out
}
