//! A model as posed: its parameters, truncation (or exact sum over the
//! circumferential order), basis or pressure form, drive and response, and
//! rotation; the [`Strategy`] by which it is summed, decided here once; the
//! sums that run on the CPU in f64 (the closed forms at rest, the
//! ground-frame sums at speed) and the metadata words of each.
//!
//! It speaks in model parameters, never in command-line flags.

use super::exact;
use super::order::Order;
use super::plate::{self, Basis, PlateParams, PlatePoint, Truncation};
use super::ring::{self, PressureForm, RingParams, RingPoints};
use super::rolling::{self, PlateRollingSet, RingRollingSet, Rotation};
use crate::error::{self, Error, Result, Spell};
use crate::modal::ModalSet;
use num_complex::Complex64;
use serde::Serialize;

/// The plate problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateProblem {
    /// Parameters.
    pub params: PlateParams,
    /// Circumferential orders `m = 0..=m_max`, or every m.
    pub m_max: Order,
    /// Transverse orders `n = 1..=n_max`; with `n_tol`, the most a
    /// converged sum may take.
    pub n_max: usize,
    /// `Some(tol)`: the transverse series summed until its estimated tail is
    /// at most `tol` of each bin's condition scale (exact in m only).
    pub n_tol: Option<f64>,
    /// Circumferential basis.
    pub basis: Basis,
    /// Force point.
    pub drive: PlatePoint,
    /// Response point.
    pub resp: PlatePoint,
    /// The tire's rotation ([`Rotation::REST`] at rest): at speed the sum
    /// runs over the signed orders in the ground frame (docs/model.md §9).
    pub rotation: Rotation,
}

/// The ring problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingProblem {
    /// Parameters.
    pub params: RingParams,
    /// Pressure form.
    pub form: PressureForm,
    /// Wavenumbers `n = 0..=n_max`, or every n.
    pub n_max: Order,
    /// Force and response angles (ground angles φ at speed).
    pub points: RingPoints,
    /// The tire's rotation ([`Rotation::REST`] at rest).
    pub rotation: Rotation,
}

/// One model's problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Model {
    /// The orthotropic plate.
    Plate(PlateProblem),
    /// The ring.
    Ring(RingProblem),
}

/// Words for a basis, as file metadata writes them.
pub fn basis_words(b: Basis) -> &'static str {
    match b {
        Basis::Full => "full (cos + sin)",
        Basis::Cos => "cos (the source's cosine family)",
    }
}

/// `key=value` pairs of a parameter set, in the parameter file's keys and
/// order, derived from its serde form (a new parameter appears by itself).
pub fn param_pairs<T: Serialize>(params: &T) -> String {
    match toml::Value::try_from(params) {
        Ok(toml::Value::Table(t)) => t
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .collect::<Vec<_>>()
            .join(" "),
        _ => String::new(),
    }
}

/// The closed forms run on the CPU in f64 only: `model` (`plate` or `ring`)
/// summed exactly with the GPU asked for by name is refused rather than
/// run elsewhere than asked. `spell` names the options as the user wrote
/// them.
pub fn refuse_gpu_for_exact(model: &str, gpu_requested: bool, spell: Spell) -> Result<()> {
    if !gpu_requested {
        return Ok(());
    }
    let order = spell(if model == "plate" {
        "plate_m_max"
    } else {
        "ring_n_max"
    });
    let backend = spell("backend");
    Err(error::invalid(
        &backend,
        "gpu",
        &format!(
            "the {model} is summed exactly in closed form ({order} inf), which runs on the CPU in f64 only: use {backend} cpu or auto, or a finite {order} on the GPU"
        ),
    ))
}

/// How a problem is summed, decided once from the model (and whether it
/// stands on its contact patch): the one place that looks at the rotation
/// and the truncation to choose a path, and the one backend rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Strategy {
    /// A finite modal set at rest, `iω Σ R_r / (Λ_r − ω²)`: any backend.
    Modal,
    /// Every circumferential order in closed form at rest (docs/model.md
    /// §6): the CPU in f64.
    Closed,
    /// The turning tire's ground-frame sum over the signed orders,
    /// truncated or in closed form (docs/model.md §9): the CPU in f64.
    Rolling,
    /// The free tire (at rest or turning) coupled to its contact patch by
    /// its receptances (docs/model.md §10): the CPU in f64.
    Loaded,
}

impl Strategy {
    /// The free model's strategy: rolling when it turns, closed when exact
    /// in the circumferential order, modal otherwise.
    pub fn free(model: &Model) -> Strategy {
        if model.rotation().omega_rad_s != 0.0 {
            Strategy::Rolling
        } else if model.is_exact() {
            Strategy::Closed
        } else {
            Strategy::Modal
        }
    }

    /// The strategy of `model`, on its contact patch when `loaded`.
    pub fn of(model: &Model, loaded: bool) -> Strategy {
        if loaded {
            Strategy::Loaded
        } else {
            Strategy::free(model)
        }
    }

    /// True when the sum is a modal set, the one thing a backend evaluates.
    pub fn is_modal(self) -> bool {
        self == Strategy::Modal
    }

    /// The backend rule: the GPU evaluates modal sets only; the closed
    /// forms, the ground-frame sums and the coupling run on the CPU in f64,
    /// and an explicit request for the GPU with one of them is refused
    /// rather than run elsewhere than asked. `spell` names the options as
    /// the caller's user writes them.
    pub fn check_backend(self, model: &Model, gpu_requested: bool, spell: Spell) -> Result<()> {
        if !gpu_requested {
            return Ok(());
        }
        if model.is_exact() {
            refuse_gpu_for_exact(model.name(), true, spell)?;
        }
        let backend = spell("backend");
        let why = if Strategy::free(model) == Strategy::Rolling {
            format!(
                "the {} turns ({} {}): a rolling tire's ground-frame sum runs on the CPU in f64 only (each signed order has its own rotating-frame frequency and loss sign, which the GPU's modal set does not carry); use {backend} cpu or auto",
                model.name(),
                spell("speed"),
                error::num(model.speed_km_h())
            )
        } else if self == Strategy::Loaded {
            format!(
                "the {} is loaded: its receptance coupling runs on the CPU in f64 only ({backend} gpu cannot run it); use {backend} cpu or auto",
                model.name()
            )
        } else {
            return Ok(());
        };
        Err(error::invalid(&backend, "gpu", &why))
    }
}

impl Model {
    /// `plate` or `ring`.
    pub fn name(&self) -> &'static str {
        match self {
            Model::Plate(_) => "plate",
            Model::Ring(_) => "ring",
        }
    }

    /// True when the circumferential order is summed in closed form.
    pub fn is_exact(&self) -> bool {
        match self {
            Model::Plate(p) => p.m_max == Order::Exact,
            Model::Ring(r) => r.n_max == Order::Exact,
        }
    }

    /// The tire's rotation.
    pub fn rotation(&self) -> Rotation {
        match self {
            Model::Plate(p) => p.rotation,
            Model::Ring(r) => r.rotation,
        }
    }

    /// How the free model is summed: [`Strategy::free`].
    pub fn strategy(&self) -> Strategy {
        Strategy::free(self)
    }

    /// The road speed, km/h, of a turning model (0 at rest).
    pub fn speed_km_h(&self) -> f64 {
        let radius = match self {
            Model::Plate(p) => p.params.radius_m(),
            Model::Ring(r) => r.params.a_m,
        };
        rolling::km_h(self.rotation().omega_rad_s, radius)
    }

    /// The same model at rest.
    pub fn at_rest(mut self) -> Model {
        match &mut self {
            Model::Plate(p) => p.rotation = Rotation::REST,
            Model::Ring(r) => r.rotation = Rotation::REST,
        }
        self
    }

    /// The mode a measured mode of orders `(circ, trans)` means: its
    /// eigenvalue `Λ` (rad²/s²) and, for the ring, its eigenvector. The
    /// ring's is [`ring::radial_mode`] of order `circ`; the plate's is
    /// `(m, n) = (circ, trans)`. [`Model::check_orders`] says whether the
    /// model has it.
    pub fn mode_at(&self, circ: usize, trans: usize) -> (Complex64, Option<[Complex64; 2]>) {
        match self {
            Model::Ring(r) => {
                let mode = ring::radial_mode(&r.params, r.form, circ);
                (mode.eigenvalue, Some(mode.vector))
            }
            Model::Plate(p) => (p.params.eigenvalue(circ, trans), None),
        }
    }

    /// Refuses orders `(circ, trans)` the model does not have: the ring's
    /// transverse order is 1 only, the plate's run 1..=n_max, and neither
    /// goes beyond a finite circumferential truncation. `spell` names the
    /// truncation's options.
    pub fn check_orders(&self, circ: usize, trans: usize, spell: Spell) -> Result<()> {
        let bad = |what: &str, value: usize, reason: String| {
            Err(Error::NoSuchMode(format!("{what} {value} {reason}")))
        };
        match self {
            Model::Ring(r) => {
                if trans != 1 {
                    return bad(
                        "transverse order",
                        trans,
                        "is not 1: the ring has transverse order 1 only".into(),
                    );
                }
                if let Order::Finite(n_max) = r.n_max {
                    if circ > n_max {
                        return bad(
                            "circumferential order",
                            circ,
                            format!(
                                "lies beyond the ring's truncation n = 0..{n_max} ({})",
                                spell("ring_n_max")
                            ),
                        );
                    }
                }
            }
            Model::Plate(p) => {
                if trans == 0 || trans > p.n_max {
                    return bad(
                        "transverse order",
                        trans,
                        format!(
                            "lies outside the plate's n = 1..{} ({})",
                            p.n_max,
                            spell("plate_n_max")
                        ),
                    );
                }
                if let Order::Finite(m_max) = p.m_max {
                    if circ > m_max {
                        return bad(
                            "circumferential order",
                            circ,
                            format!(
                                "lies beyond the plate's m = 0..{m_max} ({})",
                                spell("plate_m_max")
                            ),
                        );
                    }
                }
            }
        }
        Ok(())
    }

    /// Terms of the modal set (`None` when exact); at speed the signed
    /// orders' terms.
    pub fn n_terms(&self) -> Option<u128> {
        if self.strategy() == Strategy::Rolling {
            return match self {
                Model::Plate(p) => match p.m_max {
                    Order::Finite(m) => Some((2 * m as u128 + 1) * p.n_max as u128),
                    Order::Exact => None,
                },
                Model::Ring(r) => match r.n_max {
                    Order::Finite(n) => Some(2 * n as u128 + 1),
                    Order::Exact => None,
                },
            };
        }
        match self {
            Model::Plate(p) => match p.m_max {
                Order::Finite(m) => Some((m as u128 + 1) * p.n_max as u128),
                Order::Exact => None,
            },
            Model::Ring(r) => match r.n_max {
                Order::Finite(n) => Some((n as u128 + 1) * 2),
                Order::Exact => None,
            },
        }
    }

    /// A short label for legends: the number of terms, or "exact in m".
    pub fn label(&self) -> String {
        match (self, self.n_terms()) {
            (Model::Plate(p), None) if p.n_tol.is_some() => "plate (exact in m and n)".into(),
            (Model::Plate(p), None) => format!("plate (exact in m, n = 1..{})", p.n_max),
            (Model::Ring(_), None) => "ring (exact in n)".into(),
            (Model::Plate(_), Some(t)) if self.strategy() == Strategy::Rolling => {
                format!("plate ({} signed (m, n) terms)", thousands(t))
            }
            (Model::Ring(_), Some(t)) if self.strategy() == Strategy::Rolling => {
                format!("ring ({} signed orders)", thousands(t))
            }
            (Model::Plate(_), Some(t)) => format!("plate ({} (m, n) pairs)", thousands(t)),
            (Model::Ring(_), Some(t)) => format!("ring ({} terms)", thousands(t)),
        }
    }

    /// Metadata lines: model, truncation, drive, response, parameters, and
    /// at speed the rotation.
    pub fn describe(&self) -> Vec<(String, String)> {
        let mut lines = self.describe_at_rest();
        if self.strategy() == Strategy::Rolling {
            let rot = self.rotation();
            let orders = match (self, self.n_terms()) {
                (Model::Plate(p), Some(_)) => format!(
                    "signed orders m = -{0}..{0}, n = 1..{1}, {2} terms",
                    p.m_max,
                    p.n_max,
                    self.n_terms().map_or(String::new(), thousands)
                ),
                (Model::Ring(r), Some(_)) => format!("signed orders n = -{0}..{0}", r.n_max),
                (_, None) => "every signed order".into(),
            };
            lines.push((
                "rolling".to_string(),
                format!(
                    "speed {} km/h, Omega = {} rad/s, hoop fraction {}; ground frame (force and sensor fixed in space while the tire turns), {orders}, loss signed by each order's rotating-frame frequency; {}",
                    error::num(self.speed_km_h()),
                    error::num(rot.omega_rad_s),
                    error::num(rot.hoop_fraction),
                    rot.sensor.words()
                ),
            ));
        }
        lines
    }

    fn describe_at_rest(&self) -> Vec<(String, String)> {
        let kv = |k: &str, v: String| (k.to_string(), v);
        match self {
            Model::Plate(p) => vec![
                kv("model", "plate (orthotropic thin plate under tension on a Winkler foundation)".into()),
                kv(
                    "truncation",
                    match p.m_max {
                        Order::Finite(m) => format!(
                            "m = 0..{m}, n = 1..{}, {} (m, n) pairs, basis {}",
                            p.n_max,
                            (m as u128 + 1) * p.n_max as u128,
                            basis_words(p.basis)
                        ),
                        Order::Exact => match p.n_tol {
                            Some(tol) => format!(
                                "exact in m (every circumferential order, closed form), n = 1..inf (orders doubled until the estimated tail is at most {tol:e} of each bin's condition scale omega sum_n |term_n|), basis {}",
                                basis_words(p.basis)
                            ),
                            None => format!(
                                "exact in m (every circumferential order, closed form), n = 1..{}, basis {}",
                                p.n_max,
                                basis_words(p.basis)
                            ),
                        },
                    },
                ),
                kv("drive", format!("x0 = {} m, y0 = {} m", p.drive.x_m, p.drive.y_m)),
                kv("response", format!("x = {} m, y = {} m", p.resp.x_m, p.resp.y_m)),
                kv("params", param_pairs(&p.params)),
            ],
            Model::Ring(r) => vec![
                kv("model", "ring (thin ring on an elastic foundation)".into()),
                kv(
                    "truncation",
                    match r.n_max {
                        Order::Finite(n) => format!(
                            "n = 0..{n}, two branches per n, {} terms, pressure form {}",
                            2 * (n as u128 + 1),
                            r.form.name()
                        ),
                        Order::Exact => format!(
                            "exact in n (every circumferential wavenumber, closed form), pressure form {}",
                            r.form.name()
                        ),
                    },
                ),
                kv("drive", format!("theta* = {} deg", degrees(r.points.drive_rad))),
                kv("response", format!("theta = {} deg", degrees(r.points.resp_rad))),
                kv("params", param_pairs(&r.params)),
            ],
        }
    }

    /// Refuses a modal set larger than `budget_bytes` (nothing to check for
    /// an exact sum).
    pub fn check_budget(&self, budget_bytes: u128) -> Result<()> {
        if let Model::Plate(p) = self {
            if p.n_tol.is_some() && p.m_max != Order::Exact {
                return Err(error::invalid(
                    "truncation.plate_n_max",
                    "inf",
                    "needs truncation.plate_m_max = \"inf\" as well: the transverse series is converged for the closed form in m (a modal set cannot hold every order)",
                ));
            }
        }
        let Some(terms) = self.n_terms() else {
            return Ok(());
        };
        let per_term = match (self, self.strategy() == Strategy::Rolling) {
            (Model::Plate(_), true) => PlateRollingSet::BYTES_PER_TERM,
            (Model::Ring(_), true) => RingRollingSet::BYTES_PER_TERM,
            _ => ModalSet::BYTES_PER_MODE,
        };
        let needed = terms.saturating_mul(per_term as u128);
        if needed > budget_bytes {
            return Err(Error::TooLarge {
                what: format!("{} modal set of {terms} terms", self.name()),
                needed_bytes: needed,
                limit_bytes: budget_bytes,
                hint: match self {
                    Model::Plate(_) => "plate_m_max or plate_n_max".into(),
                    Model::Ring(_) => "ring_n_max".into(),
                },
            });
        }
        Ok(())
    }

    /// The modal set of a finite truncation, checked against `budget_bytes`
    /// first; `None` for an exact sum.
    pub fn modal_set(&self, budget_bytes: u128) -> Result<Option<ModalSet>> {
        self.check_budget(budget_bytes)?;
        if !self.strategy().is_modal() {
            return Ok(None);
        }
        Ok(Some(match self {
            Model::Plate(p) => plate::modal_set(
                &p.params,
                Truncation {
                    m_max: p.m_max.finite_or(0),
                    n_max: p.n_max,
                },
                p.basis,
                p.drive,
                p.resp,
            ),
            Model::Ring(r) => ring::modal_set(&r.params, r.form, r.n_max.finite_or(0), r.points),
        }))
    }

    /// The mode of term `r` of the modal set: `(m, n)` for the plate (terms
    /// n-major), `n` and branch for the ring.
    pub fn mode_name(&self, r: usize) -> String {
        match self {
            Model::Plate(p) => {
                let row = p.m_max.finite_or(0) + 1;
                format!("(m, n) = ({}, {})", r % row, r / row + 1)
            }
            Model::Ring(_) => format!(
                "n = {}, {}",
                r / 2,
                if r.is_multiple_of(2) {
                    "lower branch"
                } else {
                    "upper branch"
                }
            ),
        }
    }

    /// The parameters of the model whose magnitude is beyond 1e100, in
    /// words, for messages about overflow.
    pub fn huge_params(&self) -> String {
        let table = match self {
            Model::Plate(p) => toml::Value::try_from(p.params),
            Model::Ring(r) => toml::Value::try_from(r.params),
        };
        let mut out: Vec<String> = match table {
            Ok(toml::Value::Table(t)) => t
                .iter()
                .filter_map(|(k, v)| {
                    v.as_float()
                        .filter(|x| x.abs() > 1e100)
                        .map(|x| format!("{k} = {}", error::num(x)))
                })
                .collect(),
            _ => vec![],
        };
        if out.is_empty() {
            out.push("a product of stiffness and wavenumber powers overflows".into());
        }
        out.join(", ")
    }

    /// The mobility at one angular frequency, exact in the circumferential
    /// order, m/(N s).
    pub fn exact_mobility(&self, omega_rad_s: f64) -> Result<Complex64> {
        match self {
            Model::Plate(p) => {
                exact::plate_mobility(&p.params, p.n_max, p.basis, p.drive, p.resp, omega_rad_s)
            }
            Model::Ring(r) => exact::ring_mobility(&r.params, r.form, r.points, omega_rad_s),
        }
    }

    /// The mobility at rest at every bin of `omegas_rad_s`, exact in the
    /// circumferential order ([`Strategy::Closed`]), m/(N s): the vector
    /// paths over blocks of bins in parallel.
    pub fn closed_mobilities(
        &self,
        omegas_rad_s: &[f64],
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Vec<Complex64>> {
        Ok(self.closed_mobilities_reported(omegas_rad_s, progress)?.0)
    }

    /// [`Model::closed_mobilities`] with, for a plate whose transverse
    /// series converges to a tolerance, the report of orders used and
    /// estimated error (the worst over the blocks of bins). A turning model
    /// is refused (its sum is [`Model::rolling_mobilities`]).
    pub fn closed_mobilities_reported(
        &self,
        omegas_rad_s: &[f64],
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<(Vec<Complex64>, Option<exact::Convergence>)> {
        let blocks = |f: &(dyn Fn(&[f64]) -> Result<Vec<Complex64>> + Sync)| {
            crate::lanes::map_blocks(omegas_rad_s, progress, f)
        };
        if self.strategy() == Strategy::Rolling {
            return Err(error::invalid(
                "rolling.speed_km_h",
                error::num(self.speed_km_h()),
                "the closed form at rest was asked of a turning tire: its sum is the ground-frame one",
            ));
        }
        match self {
            Model::Plate(p) => match p.n_tol {
                Some(tol) => {
                    let tails = exact::TailSums::new(&p.params, p.drive, p.resp);
                    let report = std::sync::Mutex::new(None::<exact::Convergence>);
                    let y = blocks(&|ws| {
                        let (y, r) = exact::plate_converged(
                            &p.params, p.basis, p.drive, p.resp, ws, tol, &tails,
                        )?;
                        if let Ok(mut g) = report.lock() {
                            *g = Some(g.map_or(r, |old| old.merge(r)));
                        }
                        Ok(y)
                    })?;
                    Ok((y, report.into_inner().ok().flatten()))
                }
                None => Ok((
                    blocks(&|ws| {
                        exact::plate_mobilities_orders(
                            &p.params,
                            1..=p.n_max,
                            p.basis,
                            p.drive,
                            p.resp,
                            ws,
                        )
                    })?,
                    None,
                )),
            },
            Model::Ring(r) => Ok((
                blocks(&|ws| exact::ring_mobilities(&r.params, r.form, r.points, ws))?,
                None,
            )),
        }
    }

    /// The ground-frame mobility of a turning model at every bin, m/(N s):
    /// the truncated signed orders from their precomputed terms, or every
    /// order in closed form, on the CPU in f64 over blocks of bins
    /// ([`Strategy::Rolling`]).
    pub fn rolling_mobilities(
        &self,
        omegas_rad_s: &[f64],
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Vec<Complex64>> {
        let blocks = |f: &(dyn Fn(&[f64]) -> Result<Vec<Complex64>> + Sync)| {
            crate::lanes::map_blocks(omegas_rad_s, progress, f)
        };
        match self {
            Model::Plate(p) => {
                if p.n_tol.is_some() {
                    return Err(error::invalid(
                        "truncation.plate_n_max",
                        "inf",
                        "is for the tire at rest: at speed give a finite number of transverse orders (the converged transverse series does not take the rotation yet)",
                    ));
                }
                match p.m_max {
                    Order::Finite(m) => {
                        let set = std::sync::OnceLock::new();
                        blocks(&|ws| {
                            rolling::plate_mobilities_truncated(
                                &p.params, m, p.n_max, p.drive, p.resp, p.rotation, ws, &set,
                            )
                        })
                    }
                    Order::Exact => blocks(&|ws| {
                        rolling::plate_mobilities_exact(
                            &p.params, p.n_max, p.drive, p.resp, p.rotation, ws,
                        )
                    }),
                }
            }
            Model::Ring(r) => match r.n_max {
                Order::Finite(n) => {
                    let set = RingRollingSet::new(&r.params, r.form, n, r.points, r.rotation);
                    blocks(&|ws| Ok(set.evaluate(ws)))
                }
                Order::Exact => blocks(&|ws| {
                    rolling::ring_mobilities_exact(&r.params, r.form, r.points, r.rotation, ws)
                }),
            },
        }
    }

    /// The static flexibility `lim_{ω→0} Y / (iω)`, exact in the
    /// circumferential order, m/N.
    pub fn exact_static(&self) -> Result<Complex64> {
        match self {
            Model::Plate(p) => exact::plate_static(&p.params, p.n_max, p.basis, p.drive, p.resp),
            Model::Ring(r) => exact::ring_static(&r.params, r.form, r.points),
        }
    }
}

/// Refuses a result with a non-finite bin, naming the first one.
pub fn check_finite(what: &str, omegas_rad_s: &[f64], y: &[Complex64]) -> Result<()> {
    if let Some(i) = y
        .iter()
        .position(|v| !(v.re.is_finite() && v.im.is_finite()))
    {
        let f = omegas_rad_s.get(i).copied().unwrap_or(f64::NAN) / (2.0 * std::f64::consts::PI);
        return Err(error::invalid(
            &format!("{what} mobility"),
            format!("{}", y[i]),
            &format!(
                "is not finite at bin {i} ({f} Hz): the parameters or the frequency are beyond the \
                 range f64 can sum (check for huge stiffnesses or frequencies, or a resonance without damping)"
            ),
        ));
    }
    Ok(())
}

/// An angle in degrees for words, rounded to 1e-9 degree (the radians'
/// round trip leaves `59.99999999999999` for 60).
pub fn degrees(rad: f64) -> f64 {
    let d = rad.to_degrees();
    let r = (d * 1e9).round() / 1e9;
    if r.is_finite() {
        r
    } else {
        d
    }
}

/// `40040` as `40,040`.
pub fn thousands(n: u128) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, ch) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(ch);
    }
    out
}
