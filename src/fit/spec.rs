//! A fit's problem: the spec (model, targets, free set, bounds, noise,
//! starts, iterations, profiles, rule) with its defaults and limits, and
//! its checks, resolved into the free parameters and the objective.

use super::{
    default_free, space, Free, FrfTarget, ModalTarget, Noise, Objective, Role, Rule, Weights,
};
use crate::error::{self, Result};
use crate::problem::Model;
use std::collections::BTreeMap;

/// The most LM runs a fit may ask for (`fit.starts`): each screens 32
/// points and runs up to `fit.max_iter` iterations.
pub const MAX_STARTS: usize = 10_000;

/// The most iterations a run may take (`fit.max_iter`).
pub const MAX_ITER: usize = 100_000;

/// One model's fit problem.
#[derive(Debug, Clone)]
pub struct FitSpec {
    /// The model at the start values; every parameter not free keeps its
    /// value. Its points, basis and pressure form are those of the FRF.
    pub model: Model,
    /// Free parameters by key; `None`: [`default_free`].
    pub free: Option<Vec<String>>,
    /// Bounds replacing the defaults, by key (`[fit.bounds]`).
    pub bounds: BTreeMap<String, [f64; 2]>,
    /// A measured modal table.
    pub modal: Option<ModalTarget>,
    /// A measured FRF.
    pub frf: Option<FrfTarget>,
    /// Residual scales and whether they are known noise.
    pub noise: Noise,
    /// Target weights.
    pub weights: Weights,
    /// The plate FRF's transverse truncation; `None`: chosen (see the
    /// module doc).
    pub plate_n_max: Option<usize>,
    /// LM runs (the given start and screened ones); `None`:
    /// [`default_starts`].
    pub starts: Option<usize>,
    /// Iterations (Jacobian evaluations) allowed per LM run.
    pub max_iter: usize,
    /// Profile-likelihood intervals ([`profile`](super::profile)); `None`:
    /// on for a modal table alone (milliseconds), off with an FRF (each
    /// re-fit costs what a fit's iterations cost, seconds to minutes in
    /// all).
    pub profile: Option<bool>,
    /// The identifiability rule ([`verdict`](super::verdict)).
    pub rule: Rule,
}

impl FitSpec {
    /// A spec with defaults: free set, bounds, noise scales, weights, starts
    /// and 200 iterations.
    pub fn new(model: Model, modal: Option<ModalTarget>, frf: Option<FrfTarget>) -> Self {
        Self {
            model,
            free: None,
            bounds: BTreeMap::new(),
            modal,
            frf,
            noise: Noise::default(),
            weights: Weights::default(),
            plate_n_max: None,
            starts: None,
            max_iter: DEFAULT_MAX_ITER,
            profile: None,
            rule: Rule::default(),
        }
    }
}

/// Iterations per LM run by default.
pub const DEFAULT_MAX_ITER: usize = 200;

/// LM runs by default: 24 for a modal table alone (each costs microseconds
/// to milliseconds), 12 with an FRF.
pub fn default_starts(has_frf: bool) -> usize {
    if has_frf {
        12
    } else {
        24
    }
}

/// The free parameters of a spec, bounds resolved and start values checked.
pub fn resolve_free(spec: &FitSpec) -> Result<Vec<Free>> {
    let model = &spec.model;
    let keys: Vec<String> = match &spec.free {
        Some(k) => k.clone(),
        None => default_free(model, spec.frf.is_some())
            .into_iter()
            .map(String::from)
            .collect(),
    };
    let mut out: Vec<Free> = Vec::with_capacity(keys.len());
    for key in &keys {
        if out.iter().any(|f| f.info.key == key) {
            return Err(error::invalid("fit.free", key, "is named twice"));
        }
        let default = space::info(model, key).map_or([0.0, 1.0], |i| i.bounds);
        let (bounds, name) = match spec.bounds.get(key.as_str()) {
            Some(b) => (*b, format!("fit.bounds.{key}")),
            None => (default, format!("default bounds of {key}")),
        };
        let f = Free::new(model, key, bounds, &name)?;
        let v = space::get(model, key);
        if !(v >= bounds[0] && v <= bounds[1]) {
            return Err(error::invalid(
                &space::qualified(model, key),
                error::num(v),
                &format!(
                    "lies outside its fit bounds [{}, {}]: widen them in [fit.bounds] or start inside",
                    error::num(bounds[0]),
                    error::num(bounds[1])
                ),
            ));
        }
        out.push(f);
    }
    for key in spec.bounds.keys() {
        let known = space::RING
            .iter()
            .chain(space::PLATE)
            .any(|p| p.key == key && p.role != Role::Geometry);
        if !known {
            return Err(error::invalid(
                &format!("fit.bounds.{key}"),
                key,
                "is not a parameter a fit can free",
            ));
        }
    }
    Ok(out)
}

/// Builds the objective of a spec (every check of the targets and the free
/// set, nothing fitted): what a dry run validates.
pub fn objective(spec: &FitSpec) -> Result<Objective> {
    let free = resolve_free(spec)?;
    spec.rule.validate()?;
    if !(1..=MAX_ITER).contains(&spec.max_iter) {
        return Err(error::invalid(
            "fit.max_iter",
            spec.max_iter,
            &format!("must be 1 to {MAX_ITER}"),
        ));
    }
    if let Some(n) = spec.starts.filter(|n| !(1..=MAX_STARTS).contains(n)) {
        return Err(error::invalid(
            "fit.starts",
            n,
            &format!("must be 1 to {MAX_STARTS}"),
        ));
    }
    if let Some(0) = spec.plate_n_max {
        return Err(error::invalid(
            "truncation.plate_n_max",
            0,
            "must be at least 1",
        ));
    }
    Objective::new(
        spec.model,
        free,
        spec.modal.as_ref(),
        spec.frf.as_ref(),
        spec.noise,
        spec.weights,
    )
}
