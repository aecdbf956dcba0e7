//! The command line: argument parsing, the validated plan, progress bars,
//! files. This is the outer layer; it alone touches files and the terminal.

mod backend;
mod fit;
mod map;
mod measured;
mod modes;
pub mod reference;
mod sweep;
mod transient;
mod truncation;
mod verify;

pub use backend::{BackendChoice, BackendPlan};

use crate::error::Error;
use crate::params::Config;
use anyhow::Result;
use clap::{Args, Parser, Subcommand, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// Radial mobility of a car tire, m/(N s), from a 2D ring and a 3D
/// orthotropic plate model, by modal expansion.
///
/// Frequencies are in Hz, lengths in m, angles in degrees, mobilities in
/// m/(N s), levels in dB re 1 m/(N s).
#[derive(Debug, Parser)]
#[command(name = "tiresweep", version, about, long_about = None, allow_negative_numbers = true)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Frequency sweep of the mobility: CSV per model and a magnitude/phase
    /// plot with the infinite-plate level.
    Sweep(SweepArgs),
    /// Natural frequencies (Hz) and modal loss factors of both models, and a
    /// picture of the first mode shapes.
    Modes(ModesArgs),
    /// Prints the default parameter file (the reference tire), units in
    /// comments.
    Params,
    /// Runs the f64 CPU reference and the GPU on the same problems (plate and
    /// ring) and reports their errors and speeds; exits non-zero when a
    /// tolerance is exceeded.
    Verify(verify::VerifyArgs),
    /// Maps of the mobility: along the circumference for every frequency
    /// (`line`, with the wavenumber-frequency transform) or over the tread at
    /// chosen frequencies (`surface`).
    #[command(subcommand)]
    Map(map::MapCommand),
    /// The plate's mobility for a grid of truncations (M, N) in one pass over
    /// the modes: level errors against the largest (CSV, per octave band),
    /// a convergence plot and a heatmap.
    Truncation(truncation::TruncationArgs),
    /// The response in time to an impulse, a hammer pulse or a force
    /// history (viscous equivalent damping, declared in the outputs): force
    /// and velocity at the response point (CSV, NPY, UFF) and the velocity
    /// around the circumference against time (a space-time map).
    Transient(transient::TransientArgs),
    /// Model updating: fits the ring's and the plate's parameters to a
    /// measured modal table, a measured FRF or both, with standard errors,
    /// 95 % intervals, correlations and a warning for every parameter the
    /// data do not identify.
    Fit(fit::FitArgs),
}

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
    fn ring(self) -> bool {
        self != ModelChoice::Plate
    }
    fn plate(self) -> bool {
        self != ModelChoice::Ring
    }
}

/// `--basis`: the command line's names for [`crate::model::plate::Basis`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum BasisArg {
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
enum PressureArg {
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
fn refuse_unused(m: &ModelArgs, d: &DriveArgs, r: &RespArgs, uses: Uses) -> Result<()> {
    let mut unused = Vec::new();
    let mut flag = |given: bool, used: bool, name: &'static str| {
        if given && !used {
            unused.push(name);
        }
    };
    flag(m.m_max.is_some(), uses.plate_truncation, "--m-max");
    flag(m.n_max.is_some(), uses.plate_truncation, "--n-max");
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
struct ModelArgs {
    /// Parameter file (TOML); see `tiresweep params`. Default: the reference
    /// tire.
    #[arg(long, value_name = "FILE")]
    params: Option<PathBuf>,
    /// Plate: highest circumferential order m (m = 0..M, M at most
    /// 10000000), or `inf`: every order, summed in closed form (exact in m).
    #[arg(long, value_name = "M", value_parser = crate::problem::Order::parse)]
    m_max: Option<crate::problem::Order>,
    /// Plate: highest transverse order n (n = 1..N, N at most 10000000).
    #[arg(long, value_name = "N")]
    n_max: Option<usize>,
    /// Ring: highest circumferential wavenumber (n = 0..N, N at most
    /// 10000000), or `inf`: every wavenumber, summed in closed form (exact
    /// in n).
    #[arg(long, value_name = "N", value_parser = crate::problem::Order::parse)]
    ring_n_max: Option<crate::problem::Order>,
    /// Plate circumferential basis: full (cos + sin, default) or cos (the
    /// source's).
    #[arg(long, value_enum)]
    basis: Option<BasisArg>,
    /// Ring pressure form: prestress (the source's, default) or follower.
    #[arg(long, value_enum)]
    pressure: Option<PressureArg>,
    /// Output directory.
    #[arg(long, value_name = "DIR", default_value = "tiresweep-out")]
    out: PathBuf,
    /// No progress bars, no summary on stderr.
    #[arg(long, short)]
    quiet: bool,
}

/// The frequency grid.
#[derive(Debug, Clone, Default, Args)]
struct GridArgs {
    /// First frequency, Hz.
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    fmin: Option<f64>,
    /// Last frequency, Hz.
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    fmax: Option<f64>,
    /// Number of frequency points.
    #[arg(long)]
    bins: Option<usize>,
    /// Logarithmic frequency spacing (needs --fmin > 0).
    #[arg(long)]
    log: bool,
}

/// Where the force acts.
#[derive(Debug, Clone, Default, Args)]
struct DriveArgs {
    /// Plate force position around the circumference x0, m.
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    drive_x: Option<f64>,
    /// Plate force position across the tread y0, m (default l_y/2).
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    drive_y: Option<f64>,
    /// Ring force angle θ*, degrees (default 270).
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    drive_theta: Option<f64>,
}

/// Where the response is taken (one point; maps take a grid instead).
#[derive(Debug, Clone, Default, Args)]
struct RespArgs {
    /// Plate response position x, m (default: the drive's).
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    resp_x: Option<f64>,
    /// Plate response position y, m (default: the drive's).
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    resp_y: Option<f64>,
    /// Ring response angle θ, degrees (default: the drive's).
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    resp_theta: Option<f64>,
}

/// Where the modal sums run.
#[derive(Debug, Clone, Args)]
struct BackendArgs {
    /// Where the modal sums run: auto (a hardware GPU adapter when one
    /// exists, else the CPU), cpu (f64 reference) or gpu (any adapter,
    /// software ones included; an error when there is none).
    #[arg(long, value_enum, default_value = "auto")]
    backend: BackendChoice,
    /// GPU arithmetic: f32 (compensated) or f64 (needs SHADER_F64).
    #[arg(long, value_enum, default_value = "f32")]
    precision: backend::PrecisionArg,
}

impl BackendArgs {
    fn plan(&self) -> BackendPlan {
        BackendPlan {
            choice: self.backend,
            precision: self.precision.into(),
        }
    }
}

/// The problem of a command that evaluates one force point and one
/// response point: model, grid, drive and response.
#[derive(Debug, Clone, Args)]
struct PointArgs {
    #[command(flatten)]
    model: ModelArgs,
    #[command(flatten)]
    grid: GridArgs,
    #[command(flatten)]
    drive: DriveArgs,
    #[command(flatten)]
    resp: RespArgs,
}

impl PointArgs {
    fn plan(&self, backend: BackendPlan, uses: Uses) -> Result<Plan> {
        self.model
            .plan(&self.grid, &self.drive, &self.resp, backend, uses)
    }
}

/// A point problem and the backend that evaluates it.
#[derive(Debug, Clone, Args)]
struct PointSweepArgs {
    #[command(flatten)]
    point: PointArgs,
    #[command(flatten)]
    backend: BackendArgs,
}

impl PointSweepArgs {
    fn plan(&self, uses: Uses) -> Result<Plan> {
        self.point.plan(self.backend.plan(), uses)
    }
}

#[derive(Debug, Args)]
struct SweepArgs {
    /// Which model to sweep.
    #[arg(long, value_enum, default_value = "both")]
    model: ModelChoice,
    #[command(flatten)]
    common: PointSweepArgs,
    #[command(flatten)]
    measured: measured::MeasuredFrfArgs,
    #[command(flatten)]
    uff: measured::UffArgs,
}

#[derive(Debug, Args)]
struct ModesArgs {
    #[command(flatten)]
    common: ModelArgs,
    /// A measured modal table (CSV: circ_order, optional trans_order,
    /// freq_hz, and loss_factor or damping_ratio, optionally with `_pct`) to
    /// compare both models with: a table on stdout, modes-compare.csv and
    /// modes-compare.png.
    #[arg(long, value_name = "FILE")]
    measured_modes: Option<PathBuf>,
    /// Modes up to this natural frequency, Hz (default: the sweep's fmax,
    /// 2000 Hz for the reference tire).
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    fmax: Option<f64>,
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
    fn plan(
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
        t.ring_n_max = self.ring_n_max.unwrap_or(t.ring_n_max);
        t.basis = self.basis.map_or(t.basis, Into::into);
        t.pressure = self.pressure.map_or(t.pressure, Into::into);
        let p = &mut config.points;
        p.plate_drive_x_m = drive.drive_x.unwrap_or(p.plate_drive_x_m);
        p.plate_drive_y_m = drive.drive_y.or(p.plate_drive_y_m);
        p.ring_drive_deg = drive.drive_theta.unwrap_or(p.ring_drive_deg);
        p.plate_resp_x_m = resp.resp_x.or(p.plate_resp_x_m);
        p.plate_resp_y_m = resp.resp_y.or(p.plate_resp_y_m);
        p.ring_resp_deg = resp.resp_theta.or(p.ring_resp_deg);
        config
            .validate()
            .map_err(|e| with_source(e, &params_source))?;
        check_memory(
            &format!(
                "a grid of {} frequency bins and its results",
                config.sweep.bins
            ),
            (config.sweep.bins as u128).checked_mul(crate::grid::BYTES_PER_BIN),
            "--bins (sweep.bins)",
        )?;
        crate::model::ring::check_stability(
            &config.ring,
            config.truncation.pressure,
            config
                .truncation
                .ring_n_max
                .finite_or(usize::MAX)
                .min(crate::model::ring::STABILITY_ORDERS),
        )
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

fn with_source(e: Error, source: &str) -> anyhow::Error {
    // The truncation's orders are options too: name the flag.
    let flag = match &e {
        Error::InvalidParameter { name, .. } => match name.as_str() {
            "truncation.plate_m_max" => Some("--m-max"),
            "truncation.plate_n_max" => Some("--n-max"),
            "truncation.ring_n_max" => Some("--ring-n-max"),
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

/// A library error about a model's size, with the flags that set it.
pub fn flag_hint(e: Error, model: &str) -> anyhow::Error {
    let flags = if model == "plate" {
        "--m-max or --n-max"
    } else {
        "--ring-n-max"
    };
    match e {
        Error::TooLarge { .. } => anyhow::Error::new(e).context(format!("reduce {flags}")),
        e => anyhow::Error::new(e),
    }
}

/// Renames every staged file into place and lists them on stderr unless
/// quiet.
pub fn commit(out: crate::io::Staged, quiet: bool) -> Result<()> {
    let written = out.commit()?;
    if !quiet {
        for w in written {
            eprintln!("wrote {}", w.display());
        }
    }
    Ok(())
}

/// A progress bar on stderr, hidden when quiet or when stderr is not a
/// terminal.
pub fn progress_bar(len: u64, msg: &str, quiet: bool) -> ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len);
    bar.set_style(
        ProgressStyle::with_template("{msg:>12} [{bar:40}] {pos}/{len} bins ({eta})")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
    );
    bar.set_message(msg.to_string());
    bar
}

/// Writes `text` to standard output. A closed pipe (`| head -1`) is a
/// normal end, as for any Unix filter; any other failure (a full device) is
/// an error naming standard output.
pub fn print_stdout(text: &str) -> Result<()> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(anyhow::Error::new(e).context("cannot write to standard output")),
    }
}

/// On SIGINT or SIGTERM (and SIGHUP): removes this run's partial files and
/// exits with status 130, so an interrupted run leaves nothing behind.
pub fn install_signal_handler() {
    let _ = ctrlc::set_handler(|| {
        crate::io::remove_partials();
        eprintln!("interrupted: partial outputs removed");
        std::process::exit(130);
    });
}

/// Parses `args` and runs the command.
pub fn run<I, T>(args: I) -> Result<()>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    dispatch(Cli::parse_from(args), false)
}

/// Parses `args` and builds the command's validated plan, every check of
/// sizes and options included, without computing or writing anything: what
/// a property test drives with random options. A parse error (help and
/// version included) is an error here.
pub fn dry_run<I, T>(args: I) -> Result<()>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    let cli = Cli::try_parse_from(args).map_err(|e| anyhow::anyhow!("{}", e.render()))?;
    dispatch(cli, true)
}

fn dispatch(cli: Cli, dry: bool) -> Result<()> {
    match cli.command {
        Command::Sweep(a) => {
            let g = &a.common.point.grid;
            if a.measured.measured_frf.is_some()
                && (g.fmin.is_some() || g.fmax.is_some() || g.bins.is_some() || g.log)
            {
                anyhow::bail!("--measured-frf evaluates the models on the measurement's own frequencies: --fmin, --fmax, --bins and --log are not used with it");
            }
            let plan = a.common.plan(Uses::models(a.model))?;
            sweep::run(a.model, &plan, &a.measured, a.uff, dry)
        }
        Command::Modes(a) => {
            let grid = GridArgs {
                fmax: a.fmax,
                ..GridArgs::default()
            };
            // Natural frequencies are eigenvalues, computed on the CPU in f64.
            let backend = BackendPlan {
                choice: BackendChoice::Cpu,
                precision: crate::sweep::gpu::Precision::F64,
            };
            let plan = a.common.plan(
                &grid,
                &DriveArgs::default(),
                &RespArgs::default(),
                backend,
                Uses::ALL,
            )?;
            if dry {
                return Ok(());
            }
            modes::run(&plan, a.measured_modes.as_deref())
        }
        Command::Verify(a) => verify::run(a, dry),
        Command::Map(m) => map::run(m, dry),
        Command::Truncation(a) => truncation::run(a, dry),
        Command::Transient(a) => transient::run(a, dry),
        Command::Fit(a) => fit::run(a, dry),
        Command::Params if dry => Ok(()),
        Command::Params => print_stdout(&crate::params::default_toml()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unused_options_are_named() {
        let m = ModelArgs {
            params: None,
            m_max: Some(crate::problem::Order::Finite(3)),
            n_max: None,
            ring_n_max: None,
            basis: None,
            pressure: Some(PressureArg::Follower),
            out: PathBuf::from("o"),
            quiet: true,
        };
        let d = DriveArgs::default();
        let r = RespArgs::default();
        let ring_only = Uses::models(ModelChoice::Ring);
        let e = refuse_unused(&m, &d, &r, ring_only)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("--m-max is not used"), "{e}");
        let e = refuse_unused(&m, &d, &r, Uses::models(ModelChoice::Plate))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("--pressure is not used"), "{e}");
        assert!(refuse_unused(&m, &d, &r, Uses::ALL).is_ok());
    }

    #[test]
    fn files_are_read_through_the_limit() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("f.toml");
        std::fs::write(&p, vec![b'#'; 11]).unwrap();
        assert_eq!(read_limited(&p, 11, "file").unwrap().len(), 11);
        let e = read_limited(&p, 10, "file").unwrap_err().to_string();
        assert!(e.contains("larger than 10 bytes"), "{e}");
        std::fs::write(&p, [0xff, 0xfe]).unwrap();
        assert!(read_limited(&p, 10, "file")
            .unwrap_err()
            .to_string()
            .contains("UTF-8"));
    }
}
