//! The command line's flag groups and the plan: the options every command
//! shares (model, grid, points, backend), their refusal when a command does
//! not use them, and the validated [`Plan`] the commands see instead of raw
//! flags, with the checks that name a flag (memory, the GPU and the exact
//! sums).

use super::backend::{self, BackendChoice, BackendPlan};
use super::measured;
use crate::error::Error;
use crate::params::Config;
use anyhow::Result;
use clap::{Args, ValueEnum};
use std::path::{Path, PathBuf};

/// Which model to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ModelChoice {
    /// The 2D ring on an elastic foundation.
    Ring,
    /// The 3D orthotropic plate under tension on a Winkler foundation.
    Plate,
    /// Both.
    Both,
}

impl ModelChoice {
    pub(super) fn ring(self) -> bool {
        self != ModelChoice::Plate
    }
    pub(super) fn plate(self) -> bool {
        self != ModelChoice::Ring
    }
}

/// `--basis`: the command line's names for [`crate::model::plate::Basis`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(super) enum BasisArg {
    /// Both members of each degenerate pair (rotation invariant).
    Full,
    /// The source's cosine family only.
    Cos,
}

impl From<BasisArg> for crate::model::plate::Basis {
    fn from(b: BasisArg) -> Self {
        match b {
            BasisArg::Full => Self::Full,
            BasisArg::Cos => Self::Cos,
        }
    }
}

/// `--pressure`: the command line's names for
/// [`crate::model::ring::PressureForm`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(super) enum PressureArg {
    /// Pressure as a prestress (the source's form).
    Prestress,
    /// Pressure as a follower load.
    Follower,
}

impl From<PressureArg> for crate::model::ring::PressureForm {
    fn from(p: PressureArg) -> Self {
        match p {
            PressureArg::Prestress => Self::Prestress,
            PressureArg::Follower => Self::Follower,
        }
    }
}

/// `--sensor`: the command line's names for
/// [`crate::model::rolling::Sensor`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(super) enum SensorArg {
    /// iω times the displacement at the ground-fixed point (a displacement
    /// probe).
    Fixed,
    /// The material velocity at the ground-fixed point (a laser
    /// vibrometer).
    Material,
}

impl From<SensorArg> for crate::model::rolling::Sensor {
    fn from(s: SensorArg) -> Self {
        match s {
            SensorArg::Fixed => Self::Fixed,
            SensorArg::Material => Self::Material,
        }
    }
}

/// Which model options a command uses: every other one given is refused
/// (an option is never accepted and ignored).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Uses {
    /// The plate's options (basis, plate points).
    pub plate: bool,
    /// The plate truncation `--m-max`, `--n-max`.
    pub plate_truncation: bool,
    /// The ring's options (truncation, pressure form, angles).
    pub ring: bool,
}

impl Uses {
    /// Everything.
    pub const ALL: Uses = Uses {
        plate: true,
        plate_truncation: true,
        ring: true,
    };

    /// What a command of one model choice uses.
    pub fn models(m: ModelChoice) -> Uses {
        Uses {
            plate: m.plate(),
            plate_truncation: m.plate(),
            ring: m.ring(),
        }
    }
}

/// Refuses the options given that `uses` does not cover, naming them.
pub(super) fn refuse_unused(m: &ModelArgs, d: &DriveArgs, r: &RespArgs, uses: Uses) -> Result<()> {
    let mut unused = Vec::new();
    let mut flag = |given: bool, used: bool, name: &'static str| {
        if given && !used {
            unused.push(name);
        }
    };
    flag(m.m_max.is_some(), uses.plate_truncation, "--m-max");
    flag(m.n_max.is_some(), uses.plate_truncation, "--n-max");
    flag(m.n_tol.is_some(), uses.plate_truncation, "--n-tol");
    flag(m.basis.is_some(), uses.plate, "--basis");
    flag(d.drive_x.is_some(), uses.plate, "--drive-x");
    flag(d.drive_y.is_some(), uses.plate, "--drive-y");
    flag(r.resp_x.is_some(), uses.plate, "--resp-x");
    flag(r.resp_y.is_some(), uses.plate, "--resp-y");
    flag(m.ring_n_max.is_some(), uses.ring, "--ring-n-max");
    flag(m.pressure.is_some(), uses.ring, "--pressure");
    flag(d.drive_theta.is_some(), uses.ring, "--drive-theta");
    flag(r.resp_theta.is_some(), uses.ring, "--resp-theta");
    if !unused.is_empty() {
        anyhow::bail!(
            "{} {} not used by this command with these options (an option is never accepted and ignored)",
            unused.join(", "),
            if unused.len() == 1 { "is" } else { "are" }
        );
    }
    Ok(())
}

/// Options shared by every command that builds a model: parameters,
/// truncation, output.
#[derive(Debug, Clone, Args)]
pub(super) struct ModelArgs {
    /// Parameter file (TOML); see `tiresweep params`. Default: the reference
    /// tire.
    #[arg(long, value_name = "FILE")]
    pub(super) params: Option<PathBuf>,
    /// Plate: highest circumferential order m (m = 0..M, M at most
    /// 10000000), or `inf`: every order, summed in closed form (exact in m).
    #[arg(long, value_name = "M", value_parser = crate::problem::Order::parse)]
    pub(super) m_max: Option<crate::problem::Order>,
    /// Plate: highest transverse order n (n = 1..N, N at most 10000000),
    /// or `inf` (with `--m-max inf`): orders summed until the estimated
    /// tail is below `--n-tol` of each bin's condition scale.
    #[arg(long, value_name = "N", value_parser = crate::problem::Order::parse)]
    pub(super) n_max: Option<crate::problem::Order>,
    /// Plate, `--n-max inf`: the tail tolerance, a fraction of each bin's
    /// condition scale `ω Σ_n |term_n|` (default 1e-6).
    #[arg(long, value_name = "TOL")]
    pub(super) n_tol: Option<f64>,
    /// Ring: highest circumferential wavenumber (n = 0..N, N at most
    /// 10000000), or `inf`: every wavenumber, summed in closed form (exact
    /// in n).
    #[arg(long, value_name = "N", value_parser = crate::problem::Order::parse)]
    pub(super) ring_n_max: Option<crate::problem::Order>,
    /// Plate circumferential basis: full (cos + sin, default) or cos (the
    /// source's).
    #[arg(long, value_enum)]
    pub(super) basis: Option<BasisArg>,
    /// Ring pressure form: prestress (the source's, default) or follower.
    #[arg(long, value_enum)]
    pub(super) pressure: Option<PressureArg>,
    /// Road speed, km/h (`[rolling] speed_km_h`): the rolling tire seen
    /// from the ground, force and sensor fixed in space while it turns;
    /// negative turns it the other way; 0 (the default) is the tire at
    /// rest; at most ±1000 km/h. `sweep`, `modes` and the maps take it; `verify`, `truncation`,
    /// `transient` and `fit` refuse it (they run at rest)
    #[arg(long, value_name = "KMH", allow_negative_numbers = true)]
    pub(super) speed: Option<f64>,
    /// With a speed: the share of the centrifugal load the hoop tension
    /// carries, 0 to 1 (`[rolling] hoop_fraction`; default 1, the classical
    /// rotating ring; the ring's static equilibrium gives K/(K + k_r a²))
    #[arg(long, value_name = "CHI", allow_negative_numbers = true)]
    pub(super) hoop_fraction: Option<f64>,
    /// With a speed: which reading the mobilities are (`[rolling] sensor`):
    /// fixed (the default: iω times the displacement at the ground-fixed
    /// point, a displacement probe; the velocity the air sees) or material
    /// (the material velocity at that point, i(ω + nΩ) per harmonic, a
    /// radially aimed laser vibrometer)
    #[arg(long, value_enum)]
    pub(super) sensor: Option<SensorArg>,
    /// The tire stands on the road (`[contact] loaded = true`): the belt
    /// held over the contact patch of `[contact]` by springs `k_c ΔA (1 +
    /// iη_c)`, coupled through the free tire's receptances. The default
    /// drive then moves 139° round from the patch centre (ring 49°, plate x
    /// = 139/360 l_x); a drive or response inside the patch is refused.
    /// `sweep`, `modes` and `contact` take it; the other commands refuse it
    #[arg(long)]
    pub(super) loaded: bool,
    /// Output directory.
    #[arg(long, value_name = "DIR", default_value = "tiresweep-out")]
    pub(super) out: PathBuf,
    /// No progress bars, no summary on stderr.
    #[arg(long, short)]
    pub(super) quiet: bool,
}

/// The frequency grid.
#[derive(Debug, Clone, Default, Args)]
pub(super) struct GridArgs {
    /// First frequency, Hz.
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    pub(super) fmin: Option<f64>,
    /// Last frequency, Hz.
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    pub(super) fmax: Option<f64>,
    /// Number of frequency points.
    #[arg(long)]
    pub(super) bins: Option<usize>,
    /// Logarithmic frequency spacing (needs --fmin > 0).
    #[arg(long)]
    pub(super) log: bool,
}

/// Where the force acts.
#[derive(Debug, Clone, Default, Args)]
pub(super) struct DriveArgs {
    /// Plate force position around the circumference x0, m (default 0; loaded, 139/360 l_x).
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub(super) drive_x: Option<f64>,
    /// Plate force position across the tread y0, m (default l_y/2).
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub(super) drive_y: Option<f64>,
    /// Ring force angle θ*, degrees (default 270; loaded, 60).
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub(super) drive_theta: Option<f64>,
}

/// Where the response is taken (one point; maps take a grid instead).
#[derive(Debug, Clone, Default, Args)]
pub(super) struct RespArgs {
    /// Plate response position x, m (default: the drive's).
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub(super) resp_x: Option<f64>,
    /// Plate response position y, m (default: the drive's).
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub(super) resp_y: Option<f64>,
    /// Ring response angle θ, degrees (default: the drive's).
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub(super) resp_theta: Option<f64>,
}

/// Where the modal sums run.
#[derive(Debug, Clone, Args)]
pub(super) struct BackendArgs {
    /// Where the modal sums run: auto (a hardware GPU adapter when one
    /// exists, else the CPU), cpu (f64 reference) or gpu (any adapter,
    /// software ones included; an error when there is none).
    #[arg(long, value_enum, default_value = "auto")]
    pub(super) backend: BackendChoice,
    /// GPU arithmetic: f32 (compensated) or f64 (needs SHADER_F64).
    #[arg(long, value_enum, default_value = "f32")]
    pub(super) precision: backend::PrecisionArg,
}

impl BackendArgs {
    pub(super) fn plan(&self) -> BackendPlan {
        BackendPlan {
            choice: self.backend,
            precision: self.precision.into(),
        }
    }
}

/// The problem of a command that evaluates one force point and one
/// response point: model, grid, drive and response.
#[derive(Debug, Clone, Args)]
pub(super) struct PointArgs {
    #[command(flatten)]
    pub(super) model: ModelArgs,
    #[command(flatten)]
    pub(super) grid: GridArgs,
    #[command(flatten)]
    pub(super) drive: DriveArgs,
    #[command(flatten)]
    pub(super) resp: RespArgs,
}

impl PointArgs {
    pub(super) fn plan(&self, backend: BackendPlan, uses: Uses) -> Result<Plan> {
        self.model
            .plan(&self.grid, &self.drive, &self.resp, backend, uses)
    }
}

/// A point problem and the backend that evaluates it.
#[derive(Debug, Clone, Args)]
pub(super) struct PointSweepArgs {
    #[command(flatten)]
    pub(super) point: PointArgs,
    #[command(flatten)]
    pub(super) backend: BackendArgs,
}

impl PointSweepArgs {
    pub(super) fn plan(&self, uses: Uses) -> Result<Plan> {
        self.point.plan(self.backend.plan(), uses)
    }
}

#[derive(Debug, Args)]
pub(super) struct SweepArgs {
    /// Which model to sweep.
    #[arg(long, value_enum, default_value = "both")]
    pub(super) model: ModelChoice,
    #[command(flatten)]
    pub(super) common: PointSweepArgs,
    #[command(flatten)]
    pub(super) measured: measured::MeasuredFrfArgs,
    #[command(flatten)]
    pub(super) uff: super::uff::UffArgs,
}

#[derive(Debug, Args)]
pub(super) struct ModesArgs {
    #[command(flatten)]
    pub(super) common: ModelArgs,
    /// A measured modal table (CSV: circ_order, optional trans_order,
    /// freq_hz, and loss_factor or damping_ratio, optionally with `_pct`) to
    /// compare both models with: a table on stdout, modes-compare.csv and
    /// modes-compare.png.
    #[arg(long, value_name = "FILE")]
    pub(super) measured_modes: Option<PathBuf>,
    /// Modes up to this natural frequency, Hz (default: the sweep's fmax,
    /// 2000 Hz for the reference tire).
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    pub(super) fmax: Option<f64>,
}

/// A validated configuration with the output options: what the commands
/// see instead of raw flags.
pub struct Plan {
    /// Model, grid, truncation and points, validated.
    pub config: Config,
    /// Output directory.
    pub out: PathBuf,
    /// Quiet: no progress, no summary.
    pub quiet: bool,
    /// The parameter file's path, for metadata.
    pub params_source: String,
    /// Backend choice.
    pub backend: BackendPlan,
}

impl ModelArgs {
    /// The validated plan: the parameter file (or the reference tire),
    /// overridden by the options given.
    pub(super) fn plan(
        &self,
        grid: &GridArgs,
        drive: &DriveArgs,
        resp: &RespArgs,
        backend: BackendPlan,
        uses: Uses,
    ) -> Result<Plan> {
        refuse_unused(self, drive, resp, uses)?;
        let (mut config, params_source) = match &self.params {
            Some(path) => (load_config(path)?, path.display().to_string()),
            None => (Config::default(), "built-in reference tire".to_string()),
        };
        let s = &mut config.sweep;
        s.fmin_hz = grid.fmin.unwrap_or(s.fmin_hz);
        s.fmax_hz = grid.fmax.unwrap_or(s.fmax_hz);
        s.bins = grid.bins.unwrap_or(s.bins);
        s.log |= grid.log;
        let t = &mut config.truncation;
        t.plate_m_max = self.m_max.unwrap_or(t.plate_m_max);
        t.plate_n_max = self.n_max.unwrap_or(t.plate_n_max);
        t.plate_n_tol = self.n_tol.unwrap_or(t.plate_n_tol);
        t.ring_n_max = self.ring_n_max.unwrap_or(t.ring_n_max);
        t.basis = self.basis.map_or(t.basis, Into::into);
        t.pressure = self.pressure.map_or(t.pressure, Into::into);
        let r = &mut config.rolling;
        r.speed_km_h = self.speed.unwrap_or(r.speed_km_h);
        r.hoop_fraction = self.hoop_fraction.unwrap_or(r.hoop_fraction);
        r.sensor = self.sensor.map_or(r.sensor, Into::into);
        if self.sensor.is_some() && r.is_rest() {
            anyhow::bail!(
                "--sensor is not used at speed 0: at rest the fixed and the material readings are one (give --speed, or [rolling] speed_km_h)"
            );
        }
        if self.hoop_fraction.is_some() && r.is_rest() {
            anyhow::bail!(
                "--hoop-fraction is not used at speed 0: it shares the centrifugal load of a turning tire (give --speed, or [rolling] speed_km_h)"
            );
        }
        if let Some(tol) = self.n_tol {
            if config.truncation.plate_n_max != crate::model::Order::Exact {
                anyhow::bail!(
                    "--n-tol {} has no effect with a finite --n-max ({}): it is the tolerance of the converged transverse series (--n-max inf)",
                    crate::error::num(tol),
                    config.truncation.plate_n_max
                );
            }
        }
        config.contact.loaded |= self.loaded;
        let p = &mut config.points;
        p.plate_drive_x_m = drive.drive_x.or(p.plate_drive_x_m);
        p.plate_drive_y_m = drive.drive_y.or(p.plate_drive_y_m);
        p.ring_drive_deg = drive.drive_theta.or(p.ring_drive_deg);
        p.plate_resp_x_m = resp.resp_x.or(p.plate_resp_x_m);
        p.plate_resp_y_m = resp.resp_y.or(p.plate_resp_y_m);
        p.ring_resp_deg = resp.resp_theta.or(p.ring_resp_deg);
        config
            .validate()
            .map_err(|e| with_source(e, &params_source))?;
        crate::budget::check_bins(config.sweep.bins, "--bins (sweep.bins)")?;
        config
            .check_ring_stability()
            .map_err(|e| with_source(e, &params_source))?;
        Ok(Plan {
            config,
            out: self.out.clone(),
            quiet: self.quiet,
            params_source,
            backend,
        })
    }
}

pub(super) fn with_source(e: Error, source: &str) -> anyhow::Error {
    // The truncation's orders are options too: name the flag.
    let flag = match &e {
        Error::InvalidParameter { name, .. } => match name.as_str() {
            "truncation.plate_m_max" => Some("--m-max"),
            "truncation.plate_n_max" => Some("--n-max"),
            "truncation.ring_n_max" => Some("--ring-n-max"),
            "truncation.plate_n_tol" => Some("--n-tol"),
            "rolling.speed_km_h" => Some("--speed"),
            "rolling.hoop_fraction" => Some("--hoop-fraction"),
            _ => None,
        },
        _ => None,
    };
    let also = flag.map_or(String::new(), |f| format!("; {f} sets it"));
    anyhow::Error::new(e).context(format!(
        "invalid input (parameters from {source}, overridden by options{also})"
    ))
}

pub use crate::io::MAX_PARAMS_BYTES;

/// Reads a text file of at most `limit` bytes ([`crate::io::read_limited_text`]).
pub fn read_limited(path: &Path, limit: u64, what: &str) -> Result<String> {
    Ok(crate::io::read_limited_text(path, limit, what)?)
}

/// Reads and parses a parameter file ([`crate::io::load_config`]).
pub fn load_config(path: &Path) -> Result<Config> {
    Ok(crate::io::load_config(path).map_err(anyhow::Error::new)?)
}

/// Bytes this machine lets one allocation plan take: the one budget of
/// [`crate::budget`] (half the smallest of the available memory, the
/// address-space limit's and the cgroup's headroom).
pub fn memory_limit_bytes() -> u128 {
    crate::budget::memory_limit_bytes()
}

/// Refuses a plan whose allocation exceeds [`memory_limit_bytes`].
pub fn check_memory(what: &str, needed_bytes: Option<u128>, hint: &str) -> Result<()> {
    Ok(crate::budget::check(what, needed_bytes, hint)?)
}

/// Refuses a plate truncation whose modal set would not fit in memory;
/// `hint` names the options to reduce.
pub fn check_plate_memory(t: crate::model::plate::Truncation, hint: &str) -> Result<()> {
    Ok(crate::budget::check_plate_set(t, hint)?)
}

/// A parameter of the library as its flag (see [`crate::error::Spell`]).
pub fn spell(param: &str) -> String {
    match param {
        "plate_m_max" => "--m-max".into(),
        "plate_n_max" => "--n-max".into(),
        "plate_n_tol" => "--n-tol".into(),
        other => format!("--{}", other.replace('_', "-")),
    }
}

/// The exact sums run on the CPU in f64 only: an explicit `--backend gpu`
/// with one is refused rather than silently ignored.
pub fn refuse_gpu_for_exact(plan: &Plan, model: &str) -> Result<()> {
    Ok(crate::problem::refuse_gpu_for_exact(
        model,
        plan.backend.choice == BackendChoice::Gpu,
        &spell,
    )?)
}

/// The backend rule by which the plan sums `m`, with the flags
/// ([`crate::params::Config::check_backend`]).
pub fn check_backend(plan: &Plan, m: &crate::problem::Model) -> Result<()> {
    let gpu = plan.backend.choice == BackendChoice::Gpu;
    plan.config
        .check_backend(m, gpu, &spell)
        .map_err(super::flag_hint)
}

/// Refuses the loaded tire on a command that runs the free tire only,
/// naming it.
pub fn refuse_loaded(plan: &Plan, command: &str) -> Result<()> {
    if !plan.config.contact.loaded {
        return Ok(());
    }
    anyhow::bail!(
        "--loaded (contact.loaded): `tiresweep {command}` does not take the loaded tire yet and runs the free tire only; `tiresweep sweep`, `tiresweep modes` and `tiresweep contact` take it"
    )
}

/// Refuses a speed on a command that runs at rest only, naming it, and the
/// loaded tire on the commands that run the free tire only
/// ([`refuse_loaded`]).
pub fn refuse_rolling(plan: &Plan, command: &str) -> Result<()> {
    refuse_loaded(plan, command)?;
    let r = &plan.config.rolling;
    if r.is_rest() {
        return Ok(());
    }
    anyhow::bail!(
        "--speed {} (rolling.speed_km_h): `tiresweep {command}` does not take the rolling tire yet and runs at rest only; `tiresweep sweep`, `tiresweep modes` and the maps take the speed",
        crate::error::num(r.speed_km_h)
    )
}

/// A library error about a model's size, with the flags that set it.
pub fn flag_hint(e: Error) -> anyhow::Error {
    anyhow::Error::new(e.respelled(&spell))
}
