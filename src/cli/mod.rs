//! The command line: argument parsing, the validated plan, progress bars,
//! files. This is the outer layer; it alone touches files and the terminal.

mod args;
mod backend;
mod contact;
mod fit;
mod identify;
mod identify_report;
mod map;
mod measured;
mod modes;
mod modes_loaded;
mod modes_loaded_speed;
mod out;
pub mod reference;
mod sweep;
mod transient;
mod truncation;
mod uff;
mod verify;

pub use args::*;
pub use backend::{BackendChoice, BackendPlan};
pub use out::*;

use anyhow::Result;
use clap::{Parser, Subcommand};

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
    /// Modal identification from measured FRFs (PolyMAX poles, LSFD
    /// residues): the modal table labelled by circumferential order that
    /// `fit --measured-modes` reads, its quality figures, a report, the
    /// stabilisation diagram, the synthesised FRFs and the mode shapes.
    Identify(identify::IdentifyArgs),
    /// The contact Green's functions of the loaded tire: the free tire's
    /// receptances between the cells of the contact patch at every bin
    /// (complex npy, P × P × bins, with the cells' centres and areas), with
    /// `--time` the impulse responses between cells, and pictures against
    /// frequency and distance.
    Contact(contact::ContactArgs),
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
            if a.common.sensor.is_some() {
                anyhow::bail!(
                    "--sensor is not used by modes: natural frequencies are the same whatever reads them (sweep and the maps take it)"
                );
            }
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
        Command::Identify(a) => identify::run(a, dry),
        Command::Contact(a) => contact::run(a, dry),
        Command::Params if dry => Ok(()),
        Command::Params => print_stdout(&crate::params::default_toml()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    #[test]
    fn unused_options_are_named() {
        let m = ModelArgs {
            params: None,
            m_max: Some(crate::problem::Order::Finite(3)),
            n_max: None,
            n_tol: None,
            ring_n_max: None,
            basis: None,
            pressure: Some(PressureArg::Follower),
            speed: None,
            hoop_fraction: None,
            sensor: None,
            loaded: false,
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
