//! `[fit]` of the parameter file: bounds replacing the defaults, checked
//! when the file is read, whatever command reads it.

use super::catalogue::{self, ParamInfo, Role};
use crate::error::{self, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// `[fit]` of the parameter file.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FitConfig {
    /// `[fit.bounds]`: `key = [lower, upper]` in the parameter's unit,
    /// replacing the default bounds of that key (for every model that has
    /// it: `rho_h_kg_m2` is both the ring's and the plate's).
    #[serde(
        skip_serializing_if = "BTreeMap::is_empty",
        deserialize_with = "bound_pairs"
    )]
    pub bounds: BTreeMap<String, [f64; 2]>,
}

/// `[fit.bounds]` entries of exactly two numbers (a longer array is an
/// error, not cut to two).
fn bound_pairs<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> std::result::Result<BTreeMap<String, [f64; 2]>, D::Error> {
    use serde::de::Error as _;
    let raw: BTreeMap<String, Vec<f64>> = BTreeMap::deserialize(d)?;
    raw.into_iter()
        .map(|(k, v)| match v.as_slice() {
            [lo, hi] => Ok((k, [*lo, *hi])),
            _ => Err(D::Error::custom(format!(
                "fit.bounds.{k}: expected [lower, upper], found {} numbers",
                v.len()
            ))),
        })
        .collect()
}

impl FitConfig {
    /// True when the table holds nothing (it is then not written).
    pub fn is_empty(&self) -> bool {
        self.bounds.is_empty()
    }

    /// Checks every entry of `[fit.bounds]` when the file is read, whatever
    /// command reads it: a key a fit can free (of the ring or the plate),
    /// and bounds its scale allows ([`ParamInfo::fit_scale`]).
    pub fn validate(&self) -> Result<()> {
        for (key, b) in &self.bounds {
            let name = format!("fit.bounds.{key}");
            let infos: Vec<&'static ParamInfo> = catalogue::RING
                .iter()
                .chain(catalogue::PLATE)
                .filter(|p| p.key == key && p.role != Role::Geometry)
                .collect();
            if infos.is_empty() {
                return Err(error::invalid(
                    &name,
                    key,
                    "is not a parameter a fit can free",
                ));
            }
            for info in infos {
                info.fit_scale(*b, &name)?;
            }
        }
        Ok(())
    }
}
