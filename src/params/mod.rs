//! The parameter file: TOML, unknown keys refused, every key optional (a
//! missing key keeps the reference tire's value of docs/model.md §4).
//!
//! This module parses and validates text; reading the file, within its
//! size limit, is `io::load_config`'s job, for the command line and the
//! binding alike.

pub mod catalogue;
pub mod fit;

use crate::error::{self, Result};
use crate::grid::{FreqGrid, Spacing};
use crate::model::contact::ContactParams;
use crate::model::plate::{Basis, PlateParams, PlatePoint, Truncation};
use crate::model::ring::{PressureForm, RingParams, RingPoints};
use crate::model::rolling::Rotation;
use crate::model::{Model, Order, PlateProblem, RingProblem, Strategy, MAX_ORDER};
use crate::problem::Problem;
use serde::{Deserialize, Serialize};

/// The whole parameter file; its default is the reference tire.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Config {
    /// Ring model.
    pub ring: RingParams,
    /// Plate model.
    pub plate: PlateParams,
    /// Frequency sweep.
    pub sweep: SweepConfig,
    /// Truncation and model options.
    pub truncation: TruncationConfig,
    /// Drive and response points.
    pub points: PointsConfig,
    /// `[rolling]`: the tire's road speed (written only when it turns).
    #[serde(skip_serializing_if = "RollingConfig::is_rest")]
    pub rolling: RollingConfig,
    /// `[contact]`: the tire on the road (written only when loaded).
    #[serde(skip_serializing_if = "ContactParams::is_free")]
    pub contact: ContactParams,
    /// `[fit]`: model updating (`[fit.bounds]`), read by `tiresweep fit`.
    #[serde(skip_serializing_if = "fit::FitConfig::is_empty")]
    pub fit: fit::FitConfig,
}

/// `[sweep]`: the frequency grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SweepConfig {
    /// First frequency, Hz.
    pub fmin_hz: f64,
    /// Last frequency, Hz.
    pub fmax_hz: f64,
    /// Number of frequency points.
    pub bins: usize,
    /// Logarithmic spacing (needs `fmin_hz > 0`).
    pub log: bool,
}

/// `[truncation]`: how many modes, and which model variants.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TruncationConfig {
    /// Plate: highest circumferential order m, or `"inf"` (every order,
    /// summed in closed form).
    pub plate_m_max: Order,
    /// Plate: highest transverse order n, or `"inf"` (orders summed until
    /// the estimated tail is below `plate_n_tol`; with `plate_m_max = "inf"`
    /// only).
    pub plate_n_max: Order,
    /// Plate, `plate_n_max = "inf"`: the tolerance on the transverse tail, a
    /// fraction of each bin's condition scale `ω Σ_n |term_n|`.
    pub plate_n_tol: f64,
    /// Ring: highest circumferential wavenumber n, or `"inf"` (every
    /// wavenumber, summed in closed form).
    pub ring_n_max: Order,
    /// Plate circumferential basis: "full" or "cos".
    pub basis: Basis,
    /// Ring pressure form: "prestress" or "follower".
    pub pressure: PressureForm,
}

/// `[points]`: where the force acts and where the response is read.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PointsConfig {
    /// Plate force, circumferential coordinate, m (default 0; loaded, 139°
    /// round from the patch centre).
    pub plate_drive_x_m: Option<f64>,
    /// Plate force, transverse coordinate, m (default: belt centre l_y/2).
    pub plate_drive_y_m: Option<f64>,
    /// Plate response, circumferential coordinate, m (default: drive).
    pub plate_resp_x_m: Option<f64>,
    /// Plate response, transverse coordinate, m (default: drive).
    pub plate_resp_y_m: Option<f64>,
    /// Ring force angle θ*, degrees (default 270; loaded, 139° round from
    /// the patch centre).
    pub ring_drive_deg: Option<f64>,
    /// Ring response angle θ, degrees (default: drive).
    pub ring_resp_deg: Option<f64>,
}

/// `[rolling]`: the rolling tire (docs/model.md §9). The ring's angles
/// and the plate's x stay ground coordinates: the force and the sensor are
/// fixed in space while the tire turns under them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RollingConfig {
    /// Road speed, km/h (0: at rest, every output as without rotation);
    /// negative turns the tire the other way. `Ω = V / a` on the ring's
    /// radius, `V / (l_x / 2π)` on the plate's.
    pub speed_km_h: f64,
    /// `χ`, the share of the centrifugal load the hoop tension carries, 0
    /// to 1: 1 is the classical rotating ring; the ring's static
    /// equilibrium gives `K / (K + k_r a²)`.
    pub hoop_fraction: f64,
    /// Which reading the mobilities at speed are: `"fixed"` (`iω` times the
    /// displacement at the ground-fixed point, a displacement probe) or
    /// `"material"` (the material velocity there, `i(ω + nΩ)` per harmonic,
    /// a radially aimed laser vibrometer). At rest the two are one.
    pub sensor: crate::model::rolling::Sensor,
}

impl Default for RollingConfig {
    fn default() -> Self {
        Self {
            speed_km_h: 0.0,
            hoop_fraction: 1.0,
            sensor: crate::model::rolling::Sensor::Fixed,
        }
    }
}

impl RollingConfig {
    /// True at speed 0 (the hoop fraction then changes nothing).
    pub fn is_rest(&self) -> bool {
        self.speed_km_h == 0.0
    }
}

impl Default for SweepConfig {
    fn default() -> Self {
        Self {
            fmin_hz: 0.0,
            fmax_hz: 2000.0,
            bins: 2001,
            log: false,
        }
    }
}

impl Default for TruncationConfig {
    fn default() -> Self {
        Self {
            plate_m_max: Order::Finite(1000),
            plate_n_max: Order::Finite(40),
            plate_n_tol: 1e-6,
            ring_n_max: Order::Finite(100),
            basis: Basis::Full,
            pressure: PressureForm::Prestress,
        }
    }
}

impl Default for PointsConfig {
    fn default() -> Self {
        Self {
            plate_drive_x_m: None,
            plate_drive_y_m: None,
            plate_resp_x_m: None,
            plate_resp_y_m: None,
            ring_drive_deg: None,
            ring_resp_deg: None,
        }
    }
}

impl Default for RingParams {
    fn default() -> Self {
        Self::reference()
    }
}

impl Default for PlateParams {
    fn default() -> Self {
        Self::reference()
    }
}

impl Config {
    /// Parses a parameter file's text. The error carries toml's line and
    /// column.
    pub fn from_toml(text: &str) -> std::result::Result<Self, toml::de::Error> {
        toml::from_str(text)
    }

    /// Where a [`Config::from_toml`] error of `text` lies and what it says:
    /// `(line, column)` (1-based) where toml has a position, and its message
    /// on one line, led by the key it is about (`` `rolling.speed_km_h`:
    /// invalid type: string "100", expected f64 ``) where the position is
    /// on a `key = value` line.
    pub fn toml_error_words(text: &str, e: &toml::de::Error) -> (Option<(usize, usize)>, String) {
        let message = e.message().trim_end().replace('\n', " ");
        let Some(span) = e.span() else {
            return (None, message);
        };
        let mut end = span.start.min(text.len());
        while !text.is_char_boundary(end) {
            end -= 1;
        }
        let before = &text[..end];
        let line = before.matches('\n').count() + 1;
        let col = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
        // A message that already names the key (`unknown field `rho``) is
        // left as it is.
        let key = key_at_line(text, line);
        let words = match key {
            Some(k) if !message.contains(&format!("`{}`", k.rsplit('.').next().unwrap_or(&k))) => {
                format!("`{k}`: {message}")
            }
            _ => message,
        };
        (Some((line, col)), words)
    }

    /// Checks every parameter; the error names the first bad one.
    pub fn validate(&self) -> Result<()> {
        self.ring.validate()?;
        self.plate.validate()?;
        self.fit.validate()?;
        self.grid()?;
        if self.truncation.plate_n_max == Order::Finite(0) {
            return Err(error::invalid(
                "truncation.plate_n_max",
                0,
                "must be at least 1",
            ));
        }
        let t = &self.truncation;
        if !(t.plate_n_tol >= 1e-9 && t.plate_n_tol <= 0.1) {
            return Err(error::invalid(
                "truncation.plate_n_tol",
                error::num(t.plate_n_tol),
                "must lie between 1e-9 and 0.1 (below 1e-9 the tail estimate's own rounding decides)",
            ));
        }
        for (name, n) in [
            ("truncation.plate_m_max", t.plate_m_max.finite_or(0)),
            ("truncation.plate_n_max", t.plate_n_max.finite_or(0)),
            ("truncation.ring_n_max", t.ring_n_max.finite_or(0)),
        ] {
            if n > MAX_ORDER {
                return Err(error::invalid(
                    name,
                    n,
                    &format!("must be at most {MAX_ORDER} (the highest order a truncation may name; use \"inf\" for every order)"),
                ));
            }
        }
        // Every key of [contact] is checked, loaded or not (the drive's
        // default follows the patch centre when loaded).
        self.contact.validate(&self.ring, &self.plate)?;
        let (drive, resp) = self.plate_points();
        crate::model::plate::check_point(&self.plate, drive, "points.plate_drive")?;
        crate::model::plate::check_point(&self.plate, resp, "points.plate_resp")?;
        if let Some(d) = self.points.ring_drive_deg {
            error::finite("points.ring_drive_deg", d)?;
        }
        if let Some(v) = self.points.ring_resp_deg {
            error::finite("points.ring_resp_deg", v)?;
        }
        self.validate_rolling()
    }

    /// The `[rolling]` table: a finite speed, `0 ≤ χ ≤ 1`, the full basis,
    /// and a speed below both models' critical speeds.
    fn validate_rolling(&self) -> Result<()> {
        let r = &self.rolling;
        error::finite("rolling.speed_km_h", r.speed_km_h)?;
        if r.speed_km_h.abs() > crate::model::rolling::MAX_SPEED_KM_H {
            return Err(error::invalid(
                "rolling.speed_km_h",
                error::num(r.speed_km_h),
                &format!(
                    "must lie within ±{} km/h: a rim speed far past any tire's (the fastest road tires are rated near 500 km/h), beyond which the sums at speed are not built",
                    crate::model::rolling::MAX_SPEED_KM_H
                ),
            ));
        }
        if !(r.hoop_fraction.is_finite() && (0.0..=1.0).contains(&r.hoop_fraction)) {
            return Err(error::invalid(
                "rolling.hoop_fraction",
                error::num(r.hoop_fraction),
                "must lie between 0 and 1 (the share of the centrifugal load the hoop tension carries)",
            ));
        }
        if r.is_rest() {
            return Ok(());
        }
        if self.truncation.basis == Basis::Cos {
            return Err(error::invalid(
                "rolling.speed_km_h",
                error::num(r.speed_km_h),
                "needs the plate's full basis (truncation.basis = \"full\"): the cosine family alone is not invariant under rotation, and a turning tire carries its waves round into the sine family",
            ));
        }
        self.check_critical_speed()
    }

    /// Refuses a speed at or past either model's critical speed, naming it.
    pub fn check_critical_speed(&self) -> Result<()> {
        use crate::model::rolling;
        let r = &self.rolling;
        let chi = r.hoop_fraction;
        let km_h = rolling::km_h;
        let ring = self.ring_rotation();
        if let Some((om, n)) =
            rolling::ring_critical_speed(&self.ring, self.truncation.pressure, chi)
        {
            if ring.omega_rad_s.abs() >= om {
                return Err(error::invalid(
                    "rolling.speed_km_h",
                    error::num(r.speed_km_h),
                    &format!(
                        "is at or past the ring's critical speed, {:.1} km/h (order n = {n}, hoop fraction {chi}), where a ground-frame natural frequency reaches 0",
                        km_h(om, self.ring.a_m)
                    ),
                ));
            }
        }
        let n_plate = self.truncation.plate_n_max.finite_or(40);
        if let Some((om, m, n)) = rolling::plate_critical_speed(&self.plate, chi, n_plate) {
            if self.plate_rotation().omega_rad_s.abs() >= om {
                return Err(error::invalid(
                    "rolling.speed_km_h",
                    error::num(r.speed_km_h),
                    &format!(
                        "is at or past the plate's critical speed, {:.1} km/h (orders (m, n) = ({m}, {n}), hoop fraction {chi}), where a ground-frame natural frequency reaches 0",
                        km_h(om, self.plate.radius_m())
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The ring's rotation ([`Rotation::REST`] at speed 0).
    pub fn ring_rotation(&self) -> Rotation {
        self.rotation_on(self.ring.a_m)
    }

    /// The plate's rotation ([`Rotation::REST`] at speed 0).
    pub fn plate_rotation(&self) -> Rotation {
        self.rotation_on(self.plate.radius_m())
    }

    fn rotation_on(&self, radius_m: f64) -> Rotation {
        let r = &self.rolling;
        if r.is_rest() {
            Rotation::REST
        } else {
            Rotation::from_speed(r.speed_km_h, radius_m, r.hoop_fraction).with_sensor(r.sensor)
        }
    }

    /// The ring's stability over the orders its truncation sums (all of
    /// them, up to [`crate::model::ring::STABILITY_ORDERS`], for `inf`):
    /// [`crate::model::ring::check_stability`]. With [`Config::validate`],
    /// what every caller checks before a model is built.
    pub fn check_ring_stability(&self) -> Result<()> {
        crate::model::ring::check_stability(
            &self.ring,
            self.truncation.pressure,
            self.truncation
                .ring_n_max
                .finite_or(usize::MAX)
                .min(crate::model::ring::STABILITY_ORDERS),
        )
    }

    /// The frequency grid.
    pub fn grid(&self) -> Result<FreqGrid> {
        let s = &self.sweep;
        FreqGrid::new(
            s.fmin_hz,
            s.fmax_hz,
            s.bins,
            if s.log { Spacing::Log } else { Spacing::Linear },
        )
    }

    /// The plate truncation; an exact m-sum gives `exact_m_max` orders here
    /// (for the listings that need a finite count).
    pub fn plate_truncation_or(&self, exact_m_max: usize) -> Truncation {
        Truncation {
            m_max: self.truncation.plate_m_max.finite_or(exact_m_max),
            n_max: self
                .truncation
                .plate_n_max
                .finite_or(crate::model::exact::N_CAP),
        }
    }

    /// The plate problem at the configured points.
    pub fn plate_model(&self) -> Model {
        let (drive, resp) = self.plate_points();
        Model::Plate(PlateProblem {
            params: self.plate,
            m_max: self.truncation.plate_m_max,
            n_max: self
                .truncation
                .plate_n_max
                .finite_or(crate::model::exact::N_CAP),
            n_tol: (self.truncation.plate_n_max == Order::Exact)
                .then_some(self.truncation.plate_n_tol),
            basis: self.truncation.basis,
            drive,
            resp,
            rotation: self.plate_rotation(),
        })
    }

    /// The ring problem at the configured points.
    pub fn ring_model(&self) -> Model {
        Model::Ring(RingProblem {
            params: self.ring,
            form: self.truncation.pressure,
            n_max: self.truncation.ring_n_max,
            points: self.ring_points(),
            rotation: self.ring_rotation(),
        })
    }

    /// Plate drive and response points, defaults filled in.
    pub fn plate_points(&self) -> (PlatePoint, PlatePoint) {
        let p = &self.points;
        let drive = PlatePoint {
            x_m: p.plate_drive_x_m.unwrap_or(if self.contact.loaded {
                self.contact.plate_loaded_drive_x_m(&self.plate)
            } else {
                0.0
            }),
            y_m: p.plate_drive_y_m.unwrap_or(0.5 * self.plate.ly_m),
        };
        let resp = PlatePoint {
            x_m: p.plate_resp_x_m.unwrap_or(drive.x_m),
            y_m: p.plate_resp_y_m.unwrap_or(drive.y_m),
        };
        (drive, resp)
    }

    /// The ring's drive angle, degrees: as given, or 270 (loaded, 139°
    /// round from the patch centre).
    pub fn ring_drive_deg(&self) -> f64 {
        self.points
            .ring_drive_deg
            .unwrap_or(if self.contact.loaded {
                self.contact.ring_loaded_drive_deg()
            } else {
                270.0
            })
    }

    /// Loaded with a drive left to its default: where it moved, in words
    /// (the output says so).
    /// `ring`, `plate`: which models run.
    pub fn loaded_drive_note(&self, ring: bool, plate: bool) -> Option<String> {
        if !self.contact.loaded {
            return None;
        }
        let mut parts = Vec::new();
        if ring && self.points.ring_drive_deg.is_none() {
            parts.push(format!(
                "ring drive at {} deg",
                error::num(self.ring_drive_deg())
            ));
        }
        if plate && self.points.plate_drive_x_m.is_none() {
            parts.push(format!(
                "plate drive at x = {} m (139 l_x / 360 from the patch)",
                error::num(self.plate_points().0.x_m)
            ));
        }
        (!parts.is_empty()).then(|| {
            format!(
                "loaded: the default drive moved {} deg round from the contact patch centre, off its axis of symmetry, where every member of the orders 1 to 10 even and odd about the patch shows (|cos n alpha|, |sin n alpha| >= 0.1): {} (responses default to the drive)",
                crate::model::contact::LOADED_DRIVE_OFFSET_DEG,
                parts.join(", ")
            )
        })
    }

    /// The loaded tire of `model` without its drive and response (the
    /// loaded modes and the contact Green's functions need neither), when
    /// `[contact] loaded`.
    pub fn loaded_patch(&self, model: Model) -> Result<Option<crate::loaded::Loaded>> {
        if !self.contact.loaded {
            return Ok(None);
        }
        crate::loaded::Loaded::patch_only(model, self.contact).map(Some)
    }

    /// How `model` is summed under this configuration: on its contact
    /// patch when `[contact] loaded`, else as the free tire.
    pub fn strategy(&self, model: &Model) -> Strategy {
        Strategy::of(model, self.contact.loaded)
    }

    /// The backend rule for `model` under this configuration: the free
    /// tire's ([`Strategy::check_backend`] of its own strategy) first, then,
    /// when `[contact] loaded`, its patch (drive and response outside it)
    /// and the coupling's. `spell` names the options as the user writes
    /// them.
    pub fn check_backend(
        &self,
        model: &Model,
        gpu_requested: bool,
        spell: error::Spell,
    ) -> Result<()> {
        model
            .strategy()
            .check_backend(model, gpu_requested, spell)?;
        if self.contact.loaded {
            self.loaded(*model)?;
            Strategy::Loaded.check_backend(model, gpu_requested, spell)?;
        }
        Ok(())
    }

    /// The problem of `model` under this configuration, its sum decided
    /// once: the tire on its patch when `[contact] loaded` (drive and
    /// response checked outside it), else the free tire.
    pub fn problem(&self, model: Model, budget_bytes: u128) -> Result<Problem> {
        match self.loaded(model)? {
            Some(l) => Problem::loaded(l, budget_bytes),
            None => Problem::new(model, budget_bytes),
        }
    }

    /// `plate_n_max = inf` (the transverse series converged to a tolerance)
    /// is for point FRFs; `what` (a line or surface map) takes a finite
    /// count, and says so by name. `spell` names the options as the user
    /// wrote them.
    pub fn refuse_converged_n(&self, what: &str, spell: error::Spell) -> Result<()> {
        if self.truncation.plate_n_max != Order::Exact {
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

    /// The loaded tire of `model`, when `[contact] loaded`.
    pub fn loaded(&self, model: Model) -> Result<Option<crate::loaded::Loaded>> {
        if !self.contact.loaded {
            return Ok(None);
        }
        crate::loaded::Loaded::new(model, self.contact).map(Some)
    }

    /// Ring drive and response angles, rad.
    pub fn ring_points(&self) -> RingPoints {
        let drive = self.ring_drive_deg();
        RingPoints {
            drive_rad: drive.to_radians(),
            resp_rad: self.points.ring_resp_deg.unwrap_or(drive).to_radians(),
        }
    }
}

/// An order as TOML writes it: a number, or the string `"inf"`.
fn toml_order(o: Order) -> String {
    match o {
        Order::Finite(m) => m.to_string(),
        Order::Exact => "\"inf\"".into(),
    }
}

/// The default parameter file, the reference tire, with units in comments.
pub fn default_toml() -> String {
    let c = Config::default();
    let (r, p, s, t, k) = (c.ring, c.plate, c.sweep, c.truncation, c.contact);
    format!(
        r#"# tiresweep parameter file: the reference tire (155/70R13 at 2 bar,
# illustrative values). Every key is optional; a missing key keeps the value
# shown here. Unknown keys are refused. SI units throughout.

[ring]                        # 2D ring on an elastic foundation, per unit belt area
a_m = {}                   # mean belt radius, m
b_m = {}                   # effective belt width, m
rho_h_kg_m2 = {}            # mass per unit area, kg/m^2
d_nm = {}                   # bending stiffness D, N m
k_n_m = {}              # membrane stiffness K, N/m
p0_pa = {}              # inflation pressure, Pa
kr_n_m3 = {}           # radial sidewall stiffness, N/m^3
ktheta_n_m3 = {}        # tangential sidewall stiffness, N/m^3
eta_d = {}                  # loss factor of D, 1
eta_k = {}                 # loss factor of K, 1
eta_p0 = {}                   # loss factor of p0, 1
eta_kr = {}                 # loss factor of k_r, 1
eta_ktheta = {}             # loss factor of k_theta, 1

[plate]                       # orthotropic plate under tension on a Winkler foundation
lx_m = {}    # circumference (periodic), m
ly_m = {}                  # width across the tread, m
rho_h_kg_m2 = {}            # mass per unit area, kg/m^2
tx_n_m = {}             # circumferential tension T_x, N/m
ty_n_m = {}              # transverse tension T_y, N/m
bx_nm = {}                 # circumferential bending stiffness B_x, N m
by_nm = {}                   # transverse bending stiffness B_y, N m
bxy_nm = {}                  # cross stiffness B_xy (2 B_xy on the mixed term), N m
s_n_m3 = {}           # foundation stiffness s, N/m^3
eta_tx = {}                # loss factor of T_x, 1
eta_ty = {}                # loss factor of T_y, 1
eta_bx = {}                # loss factor of B_x, 1
eta_by = {}                # loss factor of B_y, 1
eta_bxy = {}               # loss factor of B_xy, 1
eta_s = {}                 # loss factor of s, 1

[sweep]
fmin_hz = {:?}                 # first frequency, Hz (0 allowed on a linear grid)
fmax_hz = {:?}              # last frequency, Hz
bins = {}                   # number of frequency points
log = {}                   # logarithmic spacing (needs fmin_hz > 0)

[truncation]
plate_m_max = {}             # plate: circumferential orders m = 0..plate_m_max ("inf": every m, closed form)
plate_n_max = {}               # plate: transverse orders n = 1..plate_n_max ("inf": until the tail estimate is below plate_n_tol; needs plate_m_max = "inf")
plate_n_tol = {:e}           # plate, plate_n_max = "inf": tail tolerance, fraction of each bin's condition scale
ring_n_max = {}               # ring: wavenumbers n = 0..ring_n_max ("inf": every n, closed form)
basis = "{}"                # plate basis: "full" (cos + sin) or "cos" (the source's)
pressure = "{}"        # ring pressure form: "prestress" (the source's) or "follower"

[points]
# plate_drive_x_m = 0.0       # plate force, circumferential position, m (default 0; loaded: 139 l_x / 360 from the patch centre)
# plate_drive_y_m = 0.095     # plate force, transverse position, m (default: l_y/2)
# plate_resp_x_m = 0.0        # plate response, circumferential position, m (default: the drive's)
# plate_resp_y_m = 0.095      # plate response, transverse position, m (default: the drive's)
# ring_drive_deg = 270.0      # ring force angle theta*, degrees (default 270; loaded: 150 deg from the patch centre)
# ring_resp_deg = 270.0       # ring response angle theta, degrees (default: the drive's)

[rolling]                     # the rolling tire, seen from the ground (force and sensor fixed in space)
speed_km_h = 0.0              # road speed, km/h (0: at rest; negative turns the tire the other way)
hoop_fraction = 1.0           # share of the centrifugal load the hoop tension carries, 0 to 1
sensor = "fixed"              # the reading at speed: "fixed" (i omega x the ground-fixed displacement: a displacement probe) or "material" (the material velocity there: a laser vibrometer)

[contact]                     # the loaded tire: a patch held on a rigid road (estimate for about 3 kN)
loaded = false                # true (or --loaded): couple the patch; false: the free tire
length_m = {:?}               # patch length along the circumference, m
width_m = {:?}                # patch width across the tread, m (the plate only)
ring_centre_deg = {:?}       # ring: patch centre, degrees (-360 to 360)
plate_centre_x_m = {:?}        # plate: patch centre along the circumference, m, -l_x to l_x (centred across the tread)
kc_n_m3 = {:e}             # contact stiffness per unit area (tread and road), N/m^3, at most 1e30
eta_kc = {:?}                  # loss factor of k_c, 1, 0 to 10
cells_x = {}                  # cells along the circumference (each a spring k_c dA (1 + i eta_kc) at its centre)
cells_y = {}                   # cells across the tread (the plate only)
"#,
        r.a_m,
        r.b_m,
        r.rho_h_kg_m2,
        r.d_nm,
        r.k_n_m,
        r.p0_pa,
        r.kr_n_m3,
        r.ktheta_n_m3,
        r.eta_d,
        r.eta_k,
        r.eta_p0,
        r.eta_kr,
        r.eta_ktheta,
        p.lx_m,
        p.ly_m,
        p.rho_h_kg_m2,
        p.tx_n_m,
        p.ty_n_m,
        p.bx_nm,
        p.by_nm,
        p.bxy_nm,
        p.s_n_m3,
        p.eta_tx,
        p.eta_ty,
        p.eta_bx,
        p.eta_by,
        p.eta_bxy,
        p.eta_s,
        s.fmin_hz,
        s.fmax_hz,
        s.bins,
        s.log,
        toml_order(t.plate_m_max),
        toml_order(t.plate_n_max),
        t.plate_n_tol,
        toml_order(t.ring_n_max),
        match t.basis {
            Basis::Full => "full",
            Basis::Cos => "cos",
        },
        t.pressure.name(),
        k.length_m,
        k.width_m,
        k.ring_centre_deg,
        k.plate_centre_x_m,
        k.kc_n_m3,
        k.eta_kc,
        k.cells_x,
        k.cells_y,
    )
}

/// The dotted key (`rolling.speed_km_h`) of line `line` (1-based) of a
/// parameter file's text, where that line is `key = value` under a
/// `[table]` header (or at the top level).
fn key_at_line(text: &str, line: usize) -> Option<String> {
    let lines: Vec<&str> = text.lines().collect();
    let this = lines.get(line.checked_sub(1)?)?.trim();
    let (key, _) = this.split_once('=')?;
    let key = key.trim().trim_matches('"');
    if key.is_empty() || key.starts_with('[') || key.starts_with('#') {
        return None;
    }
    let table = lines[..line - 1].iter().rev().find_map(|l| {
        let t = l.trim();
        (t.starts_with('[') && !t.starts_with("[[")).then(|| {
            t.trim_start_matches('[')
                .split(']')
                .next()
                .unwrap_or("")
                .trim()
                .to_string()
        })
    });
    Some(match table {
        Some(t) if !t.is_empty() => format!("{t}.{key}"),
        _ => key.to_string(),
    })
}
