//! A problem: one model with its truncation (or its exact sum over the
//! circumferential order), basis or pressure form, drive and response.
//!
//! This is what `sweep`, `verify`, `truncation` and the maps build from a
//! validated configuration, and what a binding would build from its own
//! arguments: it speaks in model parameters, never in command-line flags.

use crate::error::{self, Error, Result, Spell};
use crate::modal::ModalSet;
use crate::model::exact;
use crate::model::plate::{self, Basis, PlateParams, PlatePoint, Truncation};
use crate::model::ring::{self, PressureForm, RingParams, RingPoints};
use crate::model::rolling::{self, PlateRollingSet, RingRollingSet, Rotation};
use crate::sweep::Backend;
use num_complex::Complex64;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// The highest circumferential order of a truncation, or every order (the
/// closed-form sum of docs/model.md §6).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Order {
    /// Orders `0..=max`.
    Finite(usize),
    /// Every order, summed in closed form.
    Exact,
}

impl Order {
    /// The finite value, or `fallback` for [`Order::Exact`].
    pub fn finite_or(self, fallback: usize) -> usize {
        match self {
            Order::Finite(m) => m,
            Order::Exact => fallback,
        }
    }

    /// Parses `inf` (or `infinity`, `infinite`, `exact`, in any case) or a
    /// whole number.
    pub fn parse(s: &str) -> std::result::Result<Self, String> {
        let t = s.trim();
        match t.to_ascii_lowercase().as_str() {
            "inf" | "+inf" | "infinity" | "infinite" | "exact" => Ok(Order::Exact),
            _ => t
                .parse::<usize>()
                .map(Order::Finite)
                .map_err(|_| format!("`{t}` is neither a whole number >= 0 nor `inf`")),
        }
    }
}

impl std::fmt::Display for Order {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Order::Finite(m) => write!(f, "{m}"),
            Order::Exact => f.write_str("inf"),
        }
    }
}

impl Serialize for Order {
    fn serialize<S: Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        match self {
            Order::Finite(m) => s.serialize_u64(*m as u64),
            Order::Exact => s.serialize_str("inf"),
        }
    }
}

impl<'de> Deserialize<'de> for Order {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = Order;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a whole number >= 0 or \"inf\"")
            }
            fn visit_u64<E: serde::de::Error>(self, n: u64) -> std::result::Result<Order, E> {
                usize::try_from(n).map(Order::Finite).map_err(E::custom)
            }
            fn visit_i64<E: serde::de::Error>(self, n: i64) -> std::result::Result<Order, E> {
                u64::try_from(n)
                    .map_err(|_| {
                        E::custom(format!(
                            "{n} is negative: expected a whole number >= 0 or \"inf\""
                        ))
                    })
                    .and_then(|n| self.visit_u64(n))
            }
            fn visit_str<E: serde::de::Error>(self, s: &str) -> std::result::Result<Order, E> {
                Order::parse(s).map_err(E::custom)
            }
        }
        d.deserialize_any(V)
    }
}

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

/// `plate_n_max = inf` (the transverse series converged to a tolerance) is
/// for point FRFs; `what` (a line or surface map) takes a finite count, and
/// says so by name. `spell` names the options as the user wrote them.
pub fn refuse_converged_n(c: &crate::params::Config, what: &str, spell: Spell) -> Result<()> {
    if c.truncation.plate_n_max != Order::Exact {
        return Ok(());
    }
    Err(error::invalid(
        &spell("plate_n_max"),
        "inf",
        &format!(
            "{what} takes a finite number of transverse orders: the converged sum (tail estimate below {}) is built for point FRFs (sweep, verify, fit, the binding's mobility)",
            spell("plate_n_tol")
        ),
    ))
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

    /// True when the tire turns: the sum runs over the signed orders in the
    /// ground frame, on the CPU in f64.
    pub fn is_rolling(&self) -> bool {
        self.rotation().omega_rad_s != 0.0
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

    /// [`refuse_gpu_for_exact`] of this model, and the GPU refused at
    /// speed: a turning tire's terms are not the modal set's `R / (Λ − ω²)`
    /// (each signed order has its own frequency `ω + nΩ` and loss sign), so
    /// they are summed on the CPU in f64.
    pub fn check_backend(&self, gpu_requested: bool, spell: Spell) -> Result<()> {
        if self.is_exact() {
            refuse_gpu_for_exact(self.name(), gpu_requested, spell)?;
        }
        if self.is_rolling() && gpu_requested {
            let backend = spell("backend");
            return Err(error::invalid(
                &backend,
                "gpu",
                &format!(
                    "the {} turns ({} {}): a rolling tire's ground-frame sum runs on the CPU in f64 only (each signed order has its own rotating-frame frequency and loss sign, which the GPU's modal set does not carry); use {backend} cpu or auto",
                    self.name(),
                    spell("speed"),
                    error::num(self.speed_km_h())
                ),
            ));
        }
        Ok(())
    }

    /// Terms of the modal set (`None` when exact); at speed the signed
    /// orders' terms.
    pub fn n_terms(&self) -> Option<u128> {
        if self.is_rolling() {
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
            (Model::Plate(_), Some(t)) if self.is_rolling() => {
                format!("plate ({} signed (m, n) terms)", thousands(t))
            }
            (Model::Ring(_), Some(t)) if self.is_rolling() => {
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
        if self.is_rolling() {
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
                    "speed {} km/h, Omega = {} rad/s, hoop fraction {}; ground frame (force and sensor fixed in space while the tire turns), {orders}, loss signed by each order's rotating-frame frequency",
                    error::num(self.speed_km_h()),
                    error::num(rot.omega_rad_s),
                    error::num(rot.hoop_fraction)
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
        let per_term = match (self, self.is_rolling()) {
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
        if self.is_exact() || self.is_rolling() {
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

    /// The mobility at every bin of `omegas_rad_s`, exact in the
    /// circumferential order, m/(N s): the vector paths over blocks of bins
    /// in parallel.
    pub fn exact_mobilities_par(
        &self,
        omegas_rad_s: &[f64],
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Vec<Complex64>> {
        Ok(self.exact_mobilities_reported(omegas_rad_s, progress)?.0)
    }

    /// [`Model::exact_mobilities_par`] with, for a plate whose transverse
    /// series converges to a tolerance, the report of orders used and
    /// estimated error (the worst over the blocks of bins).
    pub fn exact_mobilities_reported(
        &self,
        omegas_rad_s: &[f64],
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<(Vec<Complex64>, Option<exact::Convergence>)> {
        let blocks = |f: &(dyn Fn(&[f64]) -> Result<Vec<Complex64>> + Sync)| {
            crate::sweep::cpu::map_blocks(omegas_rad_s, progress, f)
        };
        if self.is_rolling() {
            return Ok((self.rolling_mobilities(omegas_rad_s, progress)?, None));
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
    /// order in closed form, on the CPU in f64 over blocks of bins.
    fn rolling_mobilities(
        &self,
        omegas_rad_s: &[f64],
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Vec<Complex64>> {
        let blocks = |f: &(dyn Fn(&[f64]) -> Result<Vec<Complex64>> + Sync)| {
            crate::sweep::cpu::map_blocks(omegas_rad_s, progress, f)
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

/// A model with its modal set built (or none, for an exact sum).
#[derive(Debug, Clone)]
pub struct Problem {
    /// The model.
    pub model: Model,
    /// Its modal set; `None` when exact.
    pub set: Option<ModalSet>,
}

impl Problem {
    /// Builds the modal set within `budget_bytes`; a term that is not
    /// finite (parameters beyond the f64 range) is an error naming the mode.
    pub fn new(model: Model, budget_bytes: u128) -> Result<Self> {
        let set = model.modal_set(budget_bytes)?;
        if let Some(set) = &set {
            let bad = (0..set.len()).find(|&r| {
                let (l, q) = (set.pole(r), set.residue(r));
                !(l.re.is_finite() && l.im.is_finite() && q.re.is_finite() && q.im.is_finite())
            });
            if let Some(r) = bad {
                return Err(error::invalid(
                    &format!("{} mode {}", model.name(), model.mode_name(r)),
                    format!("Lambda = {}, R = {}", set.pole(r), set.residue(r)),
                    &format!(
                        "is not finite: parameters beyond the range of f64 ({})",
                        model.huge_params()
                    ),
                ));
            }
        }
        Ok(Self { model, set })
    }

    /// `Y(ω)` in m/(N s) at every bin: the modal set on `backend`, or the
    /// closed form in f64 on the CPU (rayon over bins). A bin whose result is
    /// not finite is an error naming it.
    pub fn evaluate(
        &self,
        backend: &mut dyn Backend,
        omegas_rad_s: &[f64],
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Vec<Complex64>> {
        Ok(self.evaluate_reported(backend, omegas_rad_s, progress)?.0)
    }

    /// [`Problem::evaluate`] with the report of a converged transverse
    /// series (orders used, estimated error), where there is one.
    pub fn evaluate_reported(
        &self,
        backend: &mut dyn Backend,
        omegas_rad_s: &[f64],
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<(Vec<Complex64>, Option<exact::Convergence>)> {
        // A rigid-body mode (Λ = 0, a ring without foundation) has an
        // infinite response at 0 Hz: say so rather than write NaN.
        if let Some(set) = &self.set {
            if omegas_rad_s.contains(&0.0) {
                if let Some(r) = (0..set.len()).find(|&r| set.pole(r) == Complex64::new(0.0, 0.0)) {
                    return Err(error::invalid(
                        &format!("{} mode {}", self.model.name(), self.model.mode_name(r)),
                        "Lambda = 0",
                        "is a rigid-body mode (no foundation stiffness holds it): the response at 0 Hz is infinite; start the frequency grid above 0 Hz (fmin)",
                    ));
                }
            }
        }
        let (y, report) = match &self.set {
            Some(set) => (backend.evaluate(set, omegas_rad_s, progress)?, None),
            None => self
                .model
                .exact_mobilities_reported(omegas_rad_s, progress)?,
        };
        check_finite(self.model.name(), omegas_rad_s, &y)?;
        Ok((y, report))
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

#[cfg(test)]
mod order_tests {
    use super::Order;

    #[test]
    fn infinity_is_read_in_any_case_and_numbers_as_they_are() {
        for s in ["inf", "Inf", "INF", " inf ", "+inf", "Infinity", "exact"] {
            assert_eq!(Order::parse(s), Ok(Order::Exact), "{s:?}");
        }
        assert_eq!(Order::parse(" 40 "), Ok(Order::Finite(40)));
        let e = Order::parse("-3").unwrap_err();
        assert!(e.contains("`-3`") && e.contains("whole number"), "{e}");
        let e = Order::parse("Infx").unwrap_err();
        assert!(e.contains("`Infx`"), "{e}");
    }
}
