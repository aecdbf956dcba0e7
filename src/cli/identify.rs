//! `tiresweep identify`: modal identification from measured FRFs: the
//! modal table, labelled by circumferential order, that `fit
//! --measured-modes` and `modes --measured-modes` read, with its quality
//! figures, a report and three pictures.

use super::identify_report as report;
use super::out::print_stdout;
use crate::identify::{self, Class, Criteria, Identification, Options};
use crate::io::frfset::{self, Channel};
use crate::io::uff::{Convert, Quantity};
use crate::io::Staged;
use crate::plot;
use anyhow::{bail, Context, Result};
use clap::Args;
use num_complex::Complex64;
use std::path::{Path, PathBuf};

/// `tiresweep identify`.
#[derive(Debug, Args)]
pub struct IdentifyArgs {
    /// Measured FRFs: UFF 58/58b files (every FRF dataset of each: one
    /// response channel per response node and direction, one reference per
    /// reference node and direction) or CSV files (`freq_hz,re,im` or
    /// `freq_hz,mag_db[,phase_deg]`, one response each), all on one
    /// frequency grid.
    #[arg(required = true, value_name = "FRF")]
    pub(super) frfs: Vec<PathBuf>,
    /// Response angles around the circumference, degrees, in the order of
    /// the response channels (files as given, then datasets), measured as
    /// the ring's `ring_resp_deg`; or a CSV file with columns `node,angle_deg`
    /// giving the angle of each UFF response node. Without it (any
    /// structure) the poles, residues and synthesised FRFs are identified
    /// with no circumferential order and no modal table.
    #[arg(long, value_name = "DEG,...|FILE", allow_hyphen_values = true)]
    pub(super) angles: Option<String>,
    /// The drive's angle, degrees (default: the parameter file's
    /// `ring_drive_deg`, with --params). Where the angles cover too little of
    /// the circle to tell cos nθ from sin nθ (12 angles over 0–165°), the
    /// shapes are projected onto the standing wave even about the drive,
    /// cos n(θ − θ_drive), which resolves orders up to one less than the
    /// number of angles.
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    pub(super) drive_deg: Option<f64>,
    /// What the values of CSV files are: mobility (m/(N s), the default),
    /// accelerance (m/(N s²), divided by iω, its 0 Hz bin dropped) or
    /// receptance (m/N, times iω). A UFF file's numerator type says it for
    /// itself (8 displacement, 11 velocity, 12 acceleration) and is used
    /// and printed; --quantity applies to CSV files only.
    #[arg(long, value_name = "QUANTITY", value_parser = ["mobility", "accelerance", "receptance"])]
    pub(super) quantity: Option<String>,
    /// Lowest frequency of the band, Hz (default: the first bin above 0 Hz).
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    pub(super) fmin: Option<f64>,
    /// Highest frequency of the band, Hz (default: the last bin).
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    pub(super) fmax: Option<f64>,
    /// Model orders 1..N of the stabilisation diagram (2 to 400). Default:
    /// automatic, orders 1 to 40 doubled (to at most 160, and 480 poles
    /// per order) until the modes chosen stop changing; the report says
    /// whether they did.
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub(super) max_model_order: Option<usize>,
    /// A pole stable at this many model orders or more is a mode (default: a
    /// quarter of --max-model-order, rounded up).
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub(super) min_stable: Option<usize>,
    /// Stability: largest frequency change between successive orders, %.
    #[arg(
        long,
        value_name = "PCT",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    pub(super) freq_tol: f64,
    /// Stability: largest loss-factor change between successive orders, %
    /// of the loss factor.
    #[arg(
        long,
        value_name = "PCT",
        default_value_t = 5.0,
        allow_negative_numbers = true
    )]
    pub(super) damp_tol: f64,
    /// Stability: smallest MAC between successive orders of the
    /// participation vectors (several references) or the shapes (one).
    #[arg(
        long,
        value_name = "MAC",
        default_value_t = 0.98,
        allow_negative_numbers = true
    )]
    pub(super) mac_min: f64,
    /// Approximate natural frequencies, Hz, comma separated: the poles
    /// nearest to them (within 5 %) instead of the automatic choice.
    #[arg(
        long,
        value_name = "HZ,...",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    pub(super) poles: Option<Vec<f64>>,
    /// Highest circumferential order of the projection (default: all the
    /// angles resolve, (J − 1)/2 for J angles, at most 128).
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    pub(super) max_circ_order: Option<usize>,
    /// Keep PolyMAX's poles as they are: no output-error refinement.
    #[arg(long)]
    pub(super) no_refine: bool,
    /// Write to the modal table a mode whose labelled order falls with
    /// frequency (a second family of modes), which is otherwise taken as an
    /// order folded past what the angles resolve and kept out.
    #[arg(long)]
    pub(super) no_fold_check: bool,
    /// The measured files use the e^{-i omega t} convention: conjugate them.
    #[arg(long)]
    pub(super) conjugate: bool,
    /// A parameter file: the identified shapes are compared (MAC) with the
    /// ring's standing wave cos n(θ − θ*) at its force angle
    /// `ring_drive_deg` (the drive angle unless --drive-deg gives one).
    #[arg(long, value_name = "FILE")]
    pub(super) params: Option<PathBuf>,
    /// Output directory.
    #[arg(long, value_name = "DIR", default_value = "tiresweep-out")]
    pub(super) out: PathBuf,
    /// No summary on stderr.
    #[arg(long, short)]
    pub(super) quiet: bool,
}

/// How the command line spells the library's parameters.
fn spell(key: &str) -> String {
    match key {
        "fmin_hz" => "--fmin".into(),
        "fmax_hz" => "--fmax".into(),
        "angles_deg" => "--angles".into(),
        "poles_hz" => "--poles".into(),
        other => format!("--{}", other.replace('_', "-")),
    }
}

/// The angles: a list of numbers, or a `node,angle_deg` CSV read against
/// the channels' response nodes.
fn angles(arg: &str, channels: &[Channel]) -> Result<Vec<f64>> {
    let parsed: std::result::Result<Vec<f64>, _> =
        arg.split(',').map(|s| s.trim().parse::<f64>()).collect();
    if let Ok(v) = parsed {
        return Ok(v);
    }
    let path = Path::new(arg);
    if !path.exists() {
        bail!(
            "--angles {}: neither a list of degrees nor an existing file",
            crate::error::quote(arg, 80)
        );
    }
    let name = path.display().to_string();
    let text = crate::io::read_limited_text(path, 1 << 20, "angle file")?;
    let mut by_node = std::collections::BTreeMap::new();
    let mut header = false;
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = t.split(',').map(str::trim).collect();
        if !header {
            if cells != ["node", "angle_deg"] {
                bail!(
                    "{name}, line {}: the header must be `node,angle_deg`",
                    i + 1
                );
            }
            header = true;
            continue;
        }
        let (Some(n), Some(a), 2) = (
            cells.first().and_then(|c| c.parse::<i64>().ok()),
            cells.get(1).and_then(|c| c.parse::<f64>().ok()),
            cells.len(),
        ) else {
            bail!(
                "{name}, line {}: expected a node number and an angle in degrees",
                i + 1
            );
        };
        if !a.is_finite() {
            bail!(
                "{name}, line {}: angle {a} is not a finite number of degrees",
                i + 1
            );
        }
        if by_node.insert(n, a).is_some() {
            bail!("{name}, line {}: node {n} appears twice", i + 1);
        }
    }
    channels
        .iter()
        .map(|c| {
            let Some(d) = c.response else {
                bail!(
                    "{name}: {} is a csv file, which names no node; give --angles as a list",
                    c.file
                );
            };
            by_node
                .get(&d.node)
                .copied()
                .with_context(|| format!("{name}: no angle for node {} of {}", d.node, c.label()))
        })
        .collect()
}

fn percent(flag: &str, v: f64) -> Result<f64> {
    if !(v > 0.0 && v < 100.0) {
        bail!("{flag} {v}: a percentage above 0 and below 100");
    }
    Ok(v / 100.0)
}

/// The real shape (rotated to its most real phase, largest magnitude 1) and
/// the rotation, `e^{−iγ}/max`.
fn real_shape(psi: &[Complex64]) -> (Vec<f64>, Complex64) {
    let sq: Complex64 = psi.iter().map(|v| v * v).sum();
    let rot = Complex64::from_polar(1.0, -0.5 * sq.arg());
    let re: Vec<f64> = psi.iter().map(|v| (v * rot).re).collect();
    let m = re.iter().fold(0.0_f64, |a, b| a.max(b.abs())).max(1e-300);
    (re.iter().map(|v| v / m).collect(), rot / m)
}

pub fn run(a: IdentifyArgs, dry: bool) -> Result<()> {
    let paths: Vec<&Path> = a.frfs.iter().map(PathBuf::as_path).collect();
    let criteria = Criteria {
        freq_rel: percent("--freq-tol", a.freq_tol)?,
        damp_rel: percent("--damp-tol", a.damp_tol)?,
        mac_min: a.mac_min,
    };
    let params_drive = match &a.params {
        Some(p) => {
            let c = crate::io::load_config(p)?;
            c.validate()
                .with_context(|| format!("parameter file {}", p.display()))?;
            Some(c.ring_drive_deg())
        }
        None => None,
    };
    let drive_deg = a.drive_deg.or(params_drive);
    for (i, p) in a.frfs.iter().enumerate() {
        let key = std::fs::canonicalize(p).unwrap_or_else(|_| p.clone());
        if let Some(j) = a.frfs[..i]
            .iter()
            .position(|q| std::fs::canonicalize(q).unwrap_or_else(|_| q.clone()) == key)
        {
            bail!(
                "FRF file {} is given twice (arguments {} and {}): each response once",
                p.display(),
                j + 1,
                i + 1
            );
        }
    }
    let quantity = a.quantity.as_deref().map_or(Quantity::Mobility, |q| {
        Quantity::from_name(q).unwrap_or_default()
    });
    let (frf, channels, refs) = frfset::load(
        &paths,
        Convert {
            conjugate: a.conjugate,
            csv_quantity: quantity,
        },
    )?;
    let ang = match &a.angles {
        Some(s) => Some(angles(s, &channels)?),
        None => None,
    };
    if ang.is_none() && a.drive_deg.is_some() {
        bail!("--drive-deg names the drive's angle for --angles: give the response angles too");
    }
    if ang.is_none() && a.no_fold_check {
        bail!("--no-fold-check applies to the circumferential orders of --angles: give the response angles too");
    }
    if a.quantity.is_some() && channels.iter().all(|c| c.response.is_some()) {
        bail!("--quantity applies to CSV files: the UFF files given say what they hold (their numerator type)");
    }
    let opts = Options {
        fmin_hz: a.fmin,
        fmax_hz: a.fmax,
        max_model_order: a.max_model_order,
        criteria,
        min_stable: a.min_stable,
        poles_hz: a.poles.clone(),
        max_circ_order: a.max_circ_order,
        drive_deg,
        fold_check: !a.no_fold_check,
        refine: !a.no_refine,
        ..Options::default()
    };
    if dry {
        return Ok(());
    }
    let mut out = Staged::new(&a.out, "identify")?;
    let t0 = std::time::Instant::now();
    let bar = super::out::spinner(a.quiet);
    bar.set_message(format!(
        "identifying {} FRFs: PolyMAX at model orders 1 to {}, refinement, LSFD",
        frf.n_resp * frf.n_ref,
        a.max_model_order
            .map_or("40 (doubled until the choice settles)".to_string(), |p| p
                .to_string())
    ));
    let id = identify::identify_watched(&frf, ang.as_deref(), &opts, &spell, &|stage| {
        bar.set_message(format!("identifying: {stage}"))
    });
    bar.finish_and_clear();
    let id = id?;
    let seconds = t0.elapsed().as_secs_f64();
    let mac_model: Vec<Option<f64>> = id
        .modes
        .iter()
        .map(|m| {
            let (d, ang, circ) = (drive_deg?, ang.as_ref()?, m.circ.as_ref()?);
            let n = circ.order as f64;
            let model: Vec<Complex64> = ang
                .iter()
                .map(|a| Complex64::new((n * (a - d).to_radians()).cos(), 0.0))
                .collect();
            Some(identify::stab::mac(&m.shape, &model))
        })
        .collect();
    let input = report::Input {
        frf: &frf,
        channels: &channels,
        refs: &refs,
        angles: ang.as_deref(),
        drive_deg,
        args: &a,
        seconds,
    };
    let in_table = id.table_rows();
    let table_written = ang.is_some() && in_table.iter().any(Option::is_none);
    if ang.is_some() {
        let (table, quality) = report::tables(&input, &id, &mac_model);
        if table_written {
            out.write("modes-identified.csv", table.as_bytes())?;
        }
        out.write("modes-identified-quality.csv", quality.as_bytes())?;
    }
    out.write(
        "poles-identified.csv",
        report::poles(&input, &id).as_bytes(),
    )?;
    let text = report::text(&input, &id, table_written);
    out.write("identify.txt", text.as_bytes())?;
    report::arrays(&mut out, &input, &id)?;
    draw(&mut out, &id, &frf, ang.as_deref(), &a, &channels)?;
    print_stdout(&text)?;
    if ang.is_some() && !table_written && !a.quiet {
        eprintln!(
            "identify: none of the {} modes found has a circumferential order its shape shows clearly (an order share of at least {}, not folded): no modal table (modes-identified.csv); the poles, the quality table, the report and the pictures are written",
            id.modes.len(),
            identify::TABLE_SHARE_MIN
        );
    }
    super::commit(out, a.quiet)
}

fn draw(
    out: &mut Staged,
    id: &Identification,
    frf: &identify::FrfSet,
    ang: Option<&[f64]>,
    a: &IdentifyArgs,
    channels: &[Channel],
) -> Result<()> {
    let numbers: Vec<f64> = (1..=frf.n_resp).map(|k| k as f64).collect();
    let at = ang.unwrap_or(&numbers);
    let (lo, hi) = id.bins;
    let freqs = &frf.freqs_hz[lo..hi];
    let sum: Vec<f64> = (lo..hi)
        .map(|k| {
            (0..frf.n_resp)
                .flat_map(|o| (0..frf.n_ref).map(move |i| (o, i)))
                .map(|(o, i)| frf.curve(o, i)[k].norm())
                .sum()
        })
        .collect();
    let poles: Vec<(f64, usize, Class)> = id
        .orders
        .iter()
        .zip(&id.classes)
        .enumerate()
        .flat_map(|(p, (ps, cs))| {
            ps.iter()
                .zip(cs)
                .map(move |(q, c)| (identify::stab::freq_loss(q.s).0, p + 1, *c))
        })
        .collect();
    let chosen: Vec<f64> = id.modes.iter().map(|m| m.freq_hz).collect();
    let png = out.temp_path("identify-stabilisation.png")?;
    plot::stabilisation(
        &png,
        &plot::Stabilisation {
            title: format!(
                "Stabilisation diagram (PolyMAX): stable = frequency within {} %, loss factor within {} %, MAC > {} between orders",
                a.freq_tol, a.damp_tol, a.mac_min
            ),
            freqs_hz: freqs,
            sum: &sum,
            poles: &poles,
            chosen_hz: &chosen,
            max_order: id.orders.len(),
        },
    )?;
    let n = frf.n_resp;
    let picks: Vec<usize> = {
        let mut v: Vec<usize> = (0..4).map(|k| k * n / 4).collect();
        v.dedup();
        v
    };
    let curves: Vec<plot::IdFrf> = picks
        .iter()
        .map(|&o| plot::IdFrf {
            label: match ang {
                Some(ang) => format!("{:.1} deg", ang[o]),
                None => format!("response {}", o + 1),
            },
            measured: &frf.curve(o, 0)[lo..hi],
            synthesised: &id.fit.synthesised[o * frf.n_ref],
        })
        .collect();
    let errors: Vec<f64> = id
        .fit
        .error
        .chunks(frf.n_ref)
        .map(|e| e.iter().cloned().fold(0.0, f64::max))
        .collect();
    let png = out.temp_path("identify-frf.png")?;
    plot::identified_frfs(
        &png,
        &plot::IdentifiedFrfs {
            title: format!(
                "Measured FRFs and the LSFD synthesis of {} modes ({} responses{})",
                id.modes.len(),
                channels.len(),
                if frf.n_ref > 1 {
                    ", first reference"
                } else {
                    ""
                }
            ),
            freqs_hz: freqs,
            curves,
            angles_deg: at,
            x_label: if ang.is_some() {
                "response angle (degrees)"
            } else {
                "response"
            },
            errors: &errors,
        },
    )?;
    let Some(ang) = ang else {
        return Ok(());
    };
    let shapes: Vec<plot::IdShape> = id
        .modes
        .iter()
        .enumerate()
        .filter_map(|(r, m)| m.circ.as_ref().map(|c| (r, m, c)))
        .map(|(r, m, circ)| {
            let (values, rot) = real_shape(&m.shape);
            let (ca, cb) = circ.coefficients;
            let order = circ.order as f64;
            let harmonic: Box<dyn Fn(f64) -> f64> = Box::new(move |phi: f64| {
                let h = if order == 0.0 {
                    ca
                } else {
                    ca * (order * phi).cos() + cb * (order * phi).sin()
                };
                (h * rot).re
            });
            plot::IdShape {
                title: format!(
                    "{}: {:.1} Hz, n = {} ({:.0} %)",
                    r + 1,
                    m.freq_hz,
                    circ.order,
                    100.0 * circ.share
                ),
                angles_deg: ang.to_vec(),
                values,
                harmonic,
            }
        })
        .collect();
    let png = out.temp_path("identify-shapes.png")?;
    plot::identified_shapes(
        &png,
        "Identified mode shapes around the circumference (points: measured, line: fitted harmonic cos/sin n theta)",
        &shapes,
    )?;
    Ok(())
}
