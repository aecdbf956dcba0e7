//! The Jacobians' parts: the model mode a measured row compares with and
//! its analytic `∂Λ/∂q`, and the complex terms differenced for the FRF's
//! `∂Y/∂q`.

use super::super::space::{self, Free, Role};
use crate::io::measured::MeasuredMode;
use crate::model::ring;
use crate::problem::Model;
use num_complex::Complex64 as C;

/// The model mode a measured row compares with: its eigenvalue and, for
/// the ring, its eigenvector.
pub fn mode_of(model: &Model, m: &MeasuredMode) -> (C, Option<[C; 2]>) {
    model.mode_at(m.circ_order, m.trans_order)
}

/// `∂Λ/∂X*` of the stiffness `key` for the mode of row `m`.
fn dlambda_dstiffness(model: &Model, m: &MeasuredMode, vector: Option<[C; 2]>, key: &str) -> C {
    match space::unit(model, key) {
        Model::Ring(u) => {
            let [s11, s12, s22] = ring::stiffness(&u.params, u.form, m.circ_order);
            let [v0, v1] = vector.unwrap_or([C::new(1.0, 0.0), C::new(0.0, 0.0)]);
            (v0 * v0 * s11 + v0 * v1 * s12 * 2.0 + v1 * v1 * s22) / u.params.rho_h_kg_m2
        }
        Model::Plate(u) => {
            let p = u.params;
            p.stiffness(p.k_m(m.circ_order), p.k_n(m.trans_order)) / p.rho_h_kg_m2
        }
    }
}

/// `∂Λ/∂q` of one free parameter (its fit scale) for the mode of row `m`.
pub(super) fn dlambda(
    model: &Model,
    m: &MeasuredMode,
    lambda: C,
    vector: Option<[C; 2]>,
    free: &Free,
) -> C {
    match free.info.role {
        Role::Stiffness { loss } => {
            let x = space::get(model, free.info.key);
            let eta = space::get(model, loss);
            C::new(x, x * eta) * dlambda_dstiffness(model, m, vector, free.info.key)
        }
        Role::Loss { of } => {
            let x = space::get(model, of);
            C::new(0.0, x) * dlambda_dstiffness(model, m, vector, of)
        }
        Role::Mass => -lambda,
        Role::Geometry => C::new(0.0, 0.0),
    }
}

/// A complex term whose value is differenced for the FRF Jacobian: the
/// models at `X (1 ± h)`.
pub(super) struct Group {
    pub(super) key: &'static str,
    pub(super) x: f64,
    pub(super) h: f64,
    pub(super) plus: Model,
    pub(super) minus: Model,
}

/// Relative step of the central differences.
const STEP: f64 = 1e-5;

pub(super) fn group_key(f: &Free) -> &'static str {
    match f.info.role {
        Role::Loss { of } => of,
        _ => f.info.key,
    }
}

pub(super) fn groups(model: &Model, free: &[Free]) -> Vec<Group> {
    let mut out: Vec<Group> = Vec::new();
    for f in free {
        let key = group_key(f);
        if out.iter().any(|g| g.key == key) {
            continue;
        }
        let x = space::get(model, key);
        let (mut plus, mut minus) = (*model, *model);
        space::set(&mut plus, key, x * (1.0 + STEP));
        space::set(&mut minus, key, x * (1.0 - STEP));
        out.push(Group {
            key,
            x,
            h: STEP * x,
            plus,
            minus,
        });
    }
    out
}

/// `∂Y/∂q` of one free parameter from its group's `∂Y/∂X`.
pub(super) fn dy_dq(model: &Model, free: &Free, d: C) -> C {
    match free.info.role {
        Role::Stiffness { .. } | Role::Mass => d * space::get(model, free.info.key),
        Role::Loss { of } => {
            let x = space::get(model, of);
            let eta = space::get(model, free.info.key);
            C::new(0.0, x) * d / C::new(1.0, eta)
        }
        Role::Geometry => C::new(0.0, 0.0),
    }
}
