//! The catalogue of the models' parameters a fit can see: their
//! parameter-file keys, symbols, units, roles (which set the scale they are
//! fitted on) and default bounds. It belongs to the parameters, so that the
//! parameter file's `[fit]` is checked here without reaching up into the
//! fit; the fit (`fit::space`) maps these to its coordinates.

use crate::error::{self, Result};

/// What a parameter is, which sets its scale.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// A stiffness-like term `X (1 + iη)` with the key of its loss factor;
    /// fitted on a log scale.
    Stiffness {
        /// Key of its loss factor.
        loss: &'static str,
    },
    /// The loss factor of the stiffness `of`; fitted on a linear scale that
    /// includes 0.
    Loss {
        /// Key of its stiffness.
        of: &'static str,
    },
    /// The mass per unit area; fitted on a log scale.
    Mass,
    /// A length: measured, never fitted.
    Geometry,
}

/// The scale a parameter is fitted on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// `q = ln p`.
    Log,
    /// `q = p`.
    Linear,
}

/// One parameter of a model, as the parameter file names it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamInfo {
    /// The parameter-file key (`d_nm`).
    pub key: &'static str,
    /// The symbol of docs/model.md (`D`).
    pub symbol: &'static str,
    /// Its unit (`N m`; `1` for a loss factor).
    pub unit: &'static str,
    /// Its role.
    pub role: Role,
    /// Default bounds `[lo, hi]` in its unit: a physically plausible range
    /// for a passenger-car tire, wide around the reference tire of
    /// docs/model.md §4.
    pub bounds: [f64; 2],
}

impl ParamInfo {
    /// The scale it is fitted on.
    pub fn scale(&self) -> Scale {
        match self.role {
            Role::Loss { .. } => Scale::Linear,
            _ => Scale::Log,
        }
    }

    /// `bounds` on the fit scale, `[q_lo, q_hi]`, checked: finite, lower
    /// below upper, above 0 on a log scale, not below 0 for a loss factor;
    /// `name` is the parameter an error names.
    pub fn fit_scale(&self, bounds: [f64; 2], name: &str) -> Result<(f64, f64)> {
        let [lo, hi] = bounds;
        let shown = format!("[{}, {}]", error::num(lo), error::num(hi));
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(error::invalid(
                name,
                &shown,
                "must be two finite numbers, lower below upper",
            ));
        }
        Ok(match self.scale() {
            Scale::Log => {
                if lo <= 0.0 {
                    return Err(error::invalid(
                        name,
                        &shown,
                        "must lie above 0: the parameter is fitted on a log scale",
                    ));
                }
                (lo.ln(), hi.ln())
            }
            Scale::Linear => {
                if lo < 0.0 {
                    return Err(error::invalid(
                        name,
                        &shown,
                        "must not go below 0: a loss factor is never negative",
                    ));
                }
                (lo, hi)
            }
        })
    }
}

const LOSS_BOUNDS: [f64; 2] = [0.0, 1.0];

const fn stiff(
    key: &'static str,
    symbol: &'static str,
    unit: &'static str,
    loss: &'static str,
    bounds: [f64; 2],
) -> ParamInfo {
    ParamInfo {
        key,
        symbol,
        unit,
        role: Role::Stiffness { loss },
        bounds,
    }
}

const fn loss(key: &'static str, symbol: &'static str, of: &'static str) -> ParamInfo {
    ParamInfo {
        key,
        symbol,
        unit: "1",
        role: Role::Loss { of },
        bounds: LOSS_BOUNDS,
    }
}

const fn geometry(key: &'static str, symbol: &'static str) -> ParamInfo {
    ParamInfo {
        key,
        symbol,
        unit: "m",
        role: Role::Geometry,
        bounds: [0.0, 0.0],
    }
}

const MASS: ParamInfo = ParamInfo {
    key: "rho_h_kg_m2",
    symbol: "rho h",
    unit: "kg/m^2",
    role: Role::Mass,
    bounds: [1.0, 100.0],
};

/// The ring's parameters (docs/model.md §3), in the parameter file's order.
pub const RING: &[ParamInfo] = &[
    geometry("a_m", "a"),
    geometry("b_m", "b"),
    MASS,
    stiff("d_nm", "D", "N m", "eta_d", [0.5, 500.0]),
    stiff("k_n_m", "K", "N/m", "eta_k", [1e5, 1e9]),
    stiff("p0_pa", "p0", "Pa", "eta_p0", [2e4, 1e6]),
    stiff("kr_n_m3", "k_r", "N/m^3", "eta_kr", [1e5, 1e9]),
    stiff("ktheta_n_m3", "k_theta", "N/m^3", "eta_ktheta", [1e4, 1e9]),
    loss("eta_d", "eta_D", "d_nm"),
    loss("eta_k", "eta_K", "k_n_m"),
    loss("eta_p0", "eta_p0", "p0_pa"),
    loss("eta_kr", "eta_kr", "kr_n_m3"),
    loss("eta_ktheta", "eta_ktheta", "ktheta_n_m3"),
];

/// The plate's parameters (docs/model.md §2), in the parameter file's order.
pub const PLATE: &[ParamInfo] = &[
    geometry("lx_m", "l_x"),
    geometry("ly_m", "l_y"),
    MASS,
    stiff("tx_n_m", "T_x", "N/m", "eta_tx", [1e2, 1e6]),
    stiff("ty_n_m", "T_y", "N/m", "eta_ty", [1e1, 1e6]),
    stiff("bx_nm", "B_x", "N m", "eta_bx", [1e-2, 1e3]),
    stiff("by_nm", "B_y", "N m", "eta_by", [1e-1, 1e4]),
    stiff("bxy_nm", "B_xy", "N m", "eta_bxy", [1e-2, 1e4]),
    stiff("s_n_m3", "s", "N/m^3", "eta_s", [1e4, 1e9]),
    loss("eta_tx", "eta_Tx", "tx_n_m"),
    loss("eta_ty", "eta_Ty", "ty_n_m"),
    loss("eta_bx", "eta_Bx", "bx_nm"),
    loss("eta_by", "eta_By", "by_nm"),
    loss("eta_bxy", "eta_Bxy", "bxy_nm"),
    loss("eta_s", "eta_s", "s_n_m3"),
];
