//! The parameters a fit can free: their parameter-file keys, roles, scales
//! and default bounds, and the map between a bounded fit scale and the
//! unbounded coordinates the optimiser moves.
//!
//! **Scales.** A stiffness-like parameter or a mass `p > 0` is fitted as
//! `q = ln p` (positivity by construction, relative steps); a loss factor
//! `η ≥ 0` as `q = η` itself, so that `η = 0`, a normal value (the pressure's
//! loss factor), is an ordinary point of its scale (docs/model.md §8).
//!
//! **Bounds.** Each free parameter has a box `[lo, hi]` in its own unit
//! ([`ParamInfo::bounds`], overridable in `[fit.bounds]`), mapped to
//! `[q_lo, q_hi]` on its scale. The optimiser sees `z ∈ R` with
//!
//! ```text
//! q = q_lo + (q_hi − q_lo) (1 + sin z) / 2,      dq/dz = (q_hi − q_lo) cos z / 2
//! ```
//!
//! (MINUIT's transformation): every `z` is inside the box, and a parameter
//! whose optimum lies on a bound settles there with `cos z = 0`.

use crate::error::{self, Result};
use crate::problem::Model;

pub use crate::params::catalogue::{ParamInfo, Role, Scale, PLATE, RING};

/// The parameters of a model.
pub fn catalogue(model: &Model) -> &'static [ParamInfo] {
    match model {
        Model::Ring(_) => RING,
        Model::Plate(_) => PLATE,
    }
}

/// The entry of `key` in a model's catalogue.
pub fn info(model: &Model, key: &str) -> Option<&'static ParamInfo> {
    catalogue(model).iter().find(|p| p.key == key)
}

/// The parameter-file key with its table, `ring.d_nm`.
pub fn qualified(model: &Model, key: &str) -> String {
    format!("{}.{key}", model.name())
}

fn field<'a>(model: &'a mut Model, key: &str) -> Option<&'a mut f64> {
    Some(match model {
        Model::Ring(r) => {
            let p = &mut r.params;
            match key {
                "a_m" => &mut p.a_m,
                "b_m" => &mut p.b_m,
                "rho_h_kg_m2" => &mut p.rho_h_kg_m2,
                "d_nm" => &mut p.d_nm,
                "k_n_m" => &mut p.k_n_m,
                "p0_pa" => &mut p.p0_pa,
                "kr_n_m3" => &mut p.kr_n_m3,
                "ktheta_n_m3" => &mut p.ktheta_n_m3,
                "eta_d" => &mut p.eta_d,
                "eta_k" => &mut p.eta_k,
                "eta_p0" => &mut p.eta_p0,
                "eta_kr" => &mut p.eta_kr,
                "eta_ktheta" => &mut p.eta_ktheta,
                _ => return None,
            }
        }
        Model::Plate(q) => {
            let p = &mut q.params;
            match key {
                "lx_m" => &mut p.lx_m,
                "ly_m" => &mut p.ly_m,
                "rho_h_kg_m2" => &mut p.rho_h_kg_m2,
                "tx_n_m" => &mut p.tx_n_m,
                "ty_n_m" => &mut p.ty_n_m,
                "bx_nm" => &mut p.bx_nm,
                "by_nm" => &mut p.by_nm,
                "bxy_nm" => &mut p.bxy_nm,
                "s_n_m3" => &mut p.s_n_m3,
                "eta_tx" => &mut p.eta_tx,
                "eta_ty" => &mut p.eta_ty,
                "eta_bx" => &mut p.eta_bx,
                "eta_by" => &mut p.eta_by,
                "eta_bxy" => &mut p.eta_bxy,
                "eta_s" => &mut p.eta_s,
                _ => return None,
            }
        }
    })
}

/// The value of parameter `key` (NaN for a key the model lacks).
pub fn get(model: &Model, key: &str) -> f64 {
    let mut m = *model;
    field(&mut m, key).map_or(f64::NAN, |v| *v)
}

/// Sets parameter `key` (a key the model lacks is ignored; keys come from
/// the catalogue).
pub fn set(model: &mut Model, key: &str, value: f64) {
    if let Some(v) = field(model, key) {
        *v = value;
    }
}

/// The model with every stiffness-like term and loss factor zero and the
/// stiffness `key` equal to one, undamped: since each model's stiffness is
/// linear in its complex terms `X* = X (1 + iη)` jointly, its stiffness
/// matrix (ring) or modal stiffness (plate) is `∂S/∂X*`.
pub fn unit(model: &Model, key: &str) -> Model {
    let mut m = *model;
    for p in catalogue(model) {
        if matches!(p.role, Role::Stiffness { .. } | Role::Loss { .. }) {
            set(&mut m, p.key, 0.0);
        }
    }
    set(&mut m, key, 1.0);
    m
}

/// The default free set of a model for a target: what a modal table or an
/// FRF can identify, with the inflation pressure and the geometry at their
/// nominal values.
///
/// * Ring, modal table: `d_nm, kr_n_m3, ktheta_n_m3` and their loss factors
///   with `eta_p0`. Flexural frequencies see stiffness over `ρh` and set by
///   the pressure's scale (docs/model.md §8), so `ρh` stays out; `K` moves
///   the flexural modes of n = 1..7 little and is left out with `η_K`.
/// * Plate, modal table: all six stiffnesses and their loss factors, `ρh`
///   out. A table of one transverse order cannot separate them (§8): the
///   report flags those it does not identify and names the combinations it
///   pins down.
/// * With an FRF: the same plus `rho_h_kg_m2`, which the level identifies.
pub fn default_free(model: &Model, has_frf: bool) -> Vec<&'static str> {
    let mut keys: Vec<&'static str> = match model {
        Model::Ring(_) => vec![
            "d_nm",
            "kr_n_m3",
            "ktheta_n_m3",
            "eta_d",
            "eta_p0",
            "eta_kr",
            "eta_ktheta",
        ],
        Model::Plate(_) => vec![
            "tx_n_m", "ty_n_m", "bx_nm", "by_nm", "bxy_nm", "s_n_m3", "eta_tx", "eta_ty", "eta_bx",
            "eta_by", "eta_bxy", "eta_s",
        ],
    };
    if has_frf {
        keys.insert(0, "rho_h_kg_m2");
    }
    keys
}

/// One free parameter with its box on its fit scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Free {
    /// The catalogue entry.
    pub info: &'static ParamInfo,
    /// Bounds in the parameter's unit.
    pub bounds: [f64; 2],
    /// Lower bound on the fit scale.
    pub q_lo: f64,
    /// Upper bound on the fit scale.
    pub q_hi: f64,
}

impl Free {
    /// A free parameter of `model`, bounds checked (`name` is the key as the
    /// bounds' source names it, for messages).
    pub fn new(model: &Model, key: &str, bounds: [f64; 2], name: &str) -> Result<Self> {
        let Some(info) = info(model, key) else {
            return Err(error::invalid(
                "fit.free",
                key,
                &format!(
                    "is not a parameter of the {} (its keys: {})",
                    model.name(),
                    catalogue(model)
                        .iter()
                        .filter(|p| p.role != Role::Geometry)
                        .map(|p| p.key)
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        };
        if info.role == Role::Geometry {
            return Err(error::invalid(
                "fit.free",
                key,
                &format!(
                    "is the {}'s geometry, which is measured, not fitted",
                    model.name()
                ),
            ));
        }
        Self::from_info(info, bounds, name)
    }

    /// A free parameter of catalogue entry `info` (not geometry), its
    /// bounds checked: finite, lower below upper, above 0 on a log scale,
    /// not below 0 for a loss factor.
    pub fn from_info(info: &'static ParamInfo, bounds: [f64; 2], name: &str) -> Result<Self> {
        let (q_lo, q_hi) = info.fit_scale(bounds, name)?;
        Ok(Self {
            info,
            bounds,
            q_lo,
            q_hi,
        })
    }

    /// The value of the parameter on its fit scale.
    pub fn to_q(&self, value: f64) -> f64 {
        match self.info.scale() {
            Scale::Log => value.ln(),
            Scale::Linear => value,
        }
    }

    /// The parameter's value from its fit scale.
    pub fn from_q(&self, q: f64) -> f64 {
        match self.info.scale() {
            Scale::Log => q.exp(),
            Scale::Linear => q,
        }
    }

    /// The position `t ∈ [0, 1]` of `q` in the box.
    pub fn unit_of(&self, q: f64) -> f64 {
        (q - self.q_lo) / (self.q_hi - self.q_lo)
    }

    /// `q` at position `t` of the box.
    pub fn q_at(&self, t: f64) -> f64 {
        self.q_lo + (self.q_hi - self.q_lo) * t
    }

    /// `q(z)` and `dq/dz`.
    pub fn q_of_z(&self, z: f64) -> (f64, f64) {
        let half = 0.5 * (self.q_hi - self.q_lo);
        (self.q_lo + half * (1.0 + z.sin()), half * z.cos())
    }

    /// The `z` of a box position `t`, kept `margin` inside the bounds so that
    /// a start on a bound can still move (at a bound `dq/dz = 0`).
    pub fn z_of_unit(&self, t: f64, margin: f64) -> f64 {
        (2.0 * t.clamp(margin, 1.0 - margin) - 1.0).asin()
    }
}
