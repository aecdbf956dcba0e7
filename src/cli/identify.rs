//! `tiresweep identify`: modal identification from measured FRFs: the
//! modal table, labelled by circumferential order, that `fit
//! --measured-modes` and `modes --measured-modes` read, with its quality
//! figures, a report and three pictures.

use super::out::print_stdout;
use crate::identify::{self, Class, Criteria, Identification, Options};
use crate::io::frfset::{self, Channel};
use crate::io::uff::Convert;
use crate::io::Staged;
use crate::plot;
use anyhow::{bail, Context, Result};
use clap::Args;
use num_complex::Complex64;
use std::fmt::Write;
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
    frfs: Vec<PathBuf>,
    /// Response angles around the circumference, degrees, in the order of
    /// the response channels (files as given, then datasets), measured as
    /// the ring's `ring_resp_deg`; or a CSV file with columns `node,angle_deg`
    /// giving the angle of each UFF response node.
    #[arg(long, value_name = "DEG,...|FILE", allow_hyphen_values = true)]
    angles: String,
    /// Lowest frequency of the band, Hz (default: the first bin above 0 Hz).
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    fmin: Option<f64>,
    /// Highest frequency of the band, Hz (default: the last bin).
    #[arg(long, value_name = "HZ", allow_negative_numbers = true)]
    fmax: Option<f64>,
    /// Model orders 1..N of the stabilisation diagram (2 to 400).
    #[arg(
        long,
        value_name = "N",
        default_value_t = 40,
        allow_negative_numbers = true
    )]
    max_model_order: usize,
    /// A pole stable at this many model orders or more is a mode (default: a
    /// quarter of --max-model-order, rounded up).
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    min_stable: Option<usize>,
    /// Stability: largest frequency change between successive orders, %.
    #[arg(
        long,
        value_name = "PCT",
        default_value_t = 1.0,
        allow_negative_numbers = true
    )]
    freq_tol: f64,
    /// Stability: largest loss-factor change between successive orders, %
    /// of the loss factor.
    #[arg(
        long,
        value_name = "PCT",
        default_value_t = 5.0,
        allow_negative_numbers = true
    )]
    damp_tol: f64,
    /// Stability: smallest MAC between successive orders of the
    /// participation vectors (several references) or the shapes (one).
    #[arg(
        long,
        value_name = "MAC",
        default_value_t = 0.98,
        allow_negative_numbers = true
    )]
    mac_min: f64,
    /// Approximate natural frequencies, Hz, comma separated: the poles
    /// nearest to them (within 5 %) instead of the automatic choice.
    #[arg(
        long,
        value_name = "HZ,...",
        value_delimiter = ',',
        allow_negative_numbers = true
    )]
    poles: Option<Vec<f64>>,
    /// Highest circumferential order of the projection (default: all the
    /// angles resolve, (J − 1)/2 for J angles, at most 128).
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    max_circ_order: Option<usize>,
    /// Keep PolyMAX's poles as they are: no output-error refinement.
    #[arg(long)]
    no_refine: bool,
    /// The measured files use the e^{-i omega t} convention: conjugate them.
    #[arg(long)]
    conjugate: bool,
    /// A parameter file: the identified shapes are compared (MAC) with the
    /// ring's standing wave cos n(θ − θ*) at its force angle
    /// `ring_drive_deg`.
    #[arg(long, value_name = "FILE")]
    params: Option<PathBuf>,
    /// Output directory.
    #[arg(long, value_name = "DIR", default_value = "tiresweep-out")]
    out: PathBuf,
    /// No summary on stderr.
    #[arg(long, short)]
    quiet: bool,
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
    let drive_deg = match &a.params {
        Some(p) => {
            let c = crate::io::load_config(p)?;
            c.validate()
                .with_context(|| format!("parameter file {}", p.display()))?;
            Some(c.ring_drive_deg())
        }
        None => None,
    };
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
    let (frf, channels, refs) = frfset::load(
        &paths,
        Convert {
            conjugate: a.conjugate,
        },
    )?;
    let ang = angles(&a.angles, &channels)?;
    let opts = Options {
        fmin_hz: a.fmin,
        fmax_hz: a.fmax,
        max_model_order: a.max_model_order,
        criteria,
        min_stable: a.min_stable,
        poles_hz: a.poles.clone(),
        max_circ_order: a.max_circ_order,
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
    ));
    let id = identify::identify(&frf, &ang, &opts, &spell);
    bar.finish_and_clear();
    let id = id?;
    let seconds = t0.elapsed().as_secs_f64();
    let in_table = id.table_rows();
    if in_table.iter().all(Option::is_some) {
        bail!(
            "identify: none of the {} modes found has a circumferential order its shape shows clearly (an order share of at least {}): no modal table; check --angles and the band",
            id.modes.len(),
            identify::TABLE_SHARE_MIN
        );
    }
    let mac_model: Vec<Option<f64>> = id
        .modes
        .iter()
        .map(|m| {
            drive_deg.map(|d| {
                let n = m.circ.order as f64;
                let model: Vec<Complex64> = ang
                    .iter()
                    .map(|a| Complex64::new((n * (a - d).to_radians()).cos(), 0.0))
                    .collect();
                identify::stab::mac(&m.shape, &model)
            })
        })
        .collect();

    // The CSVs as the project writes them (`io::csv`): `# key: value`
    // metadata, one header row, numbers in shortest round-trip form.
    let meta = |what: &str, units: &str| -> String {
        crate::io::csv::metadata(&[
            ("tiresweep".into(), format!("{} identify, {what}", env!("CARGO_PKG_VERSION"))),
            (
                "frfs".into(),
                format!(
                    "{} responses x {} references, {} bins in {}-{} Hz",
                    frf.n_resp,
                    frf.n_ref,
                    id.bins.1 - id.bins.0,
                    id.band_hz.0,
                    id.band_hz.1
                ),
            ),
            ("units".into(), format!("freq_hz in Hz (sqrt(Re Lambda)/2pi, Lambda = -s^2); loss_factor = Im Lambda / Re Lambda, 1 (hysteretic, exact from the pole){units}")),
            ("poles".into(), id.choice.clone()),
        ])
    };
    let mut table = meta(
        "modal table (read by fit --measured-modes and modes --measured-modes)",
        "",
    );
    table.push_str("circ_order,freq_hz,loss_factor\n");
    let mut quality = meta("quality of each identified mode", "; viscous_freq_hz = |s|/2pi, Hz; damping_ratio = -Re s/|s|, 1; order_share: share of the labelled circumferential order in the shape, 0 to 1; ellipticity: 0 standing wave, 1 travelling; orientation_deg: phi_0 of cos n(phi - phi_0), degrees; share_N: share of order N, 0 to 1");
    let _ = write!(quality, "mode,freq_hz,loss_factor,viscous_freq_hz,damping_ratio,circ_order,order_share,ellipticity,orientation_deg,stable_orders,from_model_order,doublet_with,in_table,mac_model");
    for n in 0..=id.circ_max {
        let _ = write!(quality, ",share_{n}");
    }
    quality.push('\n');
    for (r, m) in id.modes.iter().enumerate() {
        if in_table[r].is_none() {
            let _ = writeln!(table, "{},{},{}", m.circ.order, m.freq_hz, m.loss_factor);
        }
        let _ = write!(
            quality,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r + 1,
            m.freq_hz,
            m.loss_factor,
            m.viscous_freq_hz,
            m.damping_ratio,
            m.circ.order,
            m.circ.share,
            m.circ.ellipticity,
            m.circ.orientation_deg,
            m.stable_orders,
            m.from_order,
            m.doublet.map_or(String::new(), |d| (d + 1).to_string()),
            in_table[r].map_or("yes".to_string(), |why| format!("no: {why}")),
            mac_model[r].map_or(String::new(), |v| v.to_string()),
        );
        for s in &m.circ.shares {
            let _ = write!(quality, ",{s}");
        }
        quality.push('\n');
    }

    let mut report = String::new();
    let _ = writeln!(report, "tiresweep {} identify", env!("CARGO_PKG_VERSION"));
    let _ = writeln!(
        report,
        "\nFRFs: {} response channel(s) x {} reference(s):",
        frf.n_resp, frf.n_ref
    );
    for (c, a_deg) in channels.iter().zip(&ang) {
        let _ = writeln!(report, "  {:>8.2} deg  {}", a_deg, c.label());
    }
    let refs_text: Vec<String> = refs
        .iter()
        .map(|r| r.map_or("(csv)".into(), |d| d.to_string()))
        .collect();
    let _ = writeln!(report, "references: {}", refs_text.join(", "));
    let _ = writeln!(
        report,
        "band: {} to {} Hz, {} bins",
        id.band_hz.0,
        id.band_hz.1,
        id.bins.1 - id.bins.0
    );
    let _ = writeln!(report, "method: PolyMAX (poly-reference least-squares complex frequency, real coefficients, z = exp(-i omega dt), dt = 1/(2 f_top)), model orders 1 to {}", a.max_model_order);
    let _ = writeln!(report, "stability: frequency within {} %, loss factor within {} %, MAC > {} of the {} between successive orders", a.freq_tol, a.damp_tol, a.mac_min, if frf.n_ref > 1 { "participation vectors" } else { "shapes" });
    let _ = writeln!(report, "poles: {}", id.choice);
    let _ = writeln!(report, "residues: LSFD with lower and upper residual terms; circumferential orders 0 to {} from {} angles", id.circ_max, ang.len());
    let _ = writeln!(report, "time: {seconds:.2} s\n");
    let _ = writeln!(
        report,
        "{:>4} {:>11} {:>9} {:>11} {:>9} {:>5} {:>6} {:>6} {:>8} {:>6}  table",
        "mode",
        "freq (Hz)",
        "eta",
        "f_visc (Hz)",
        "zeta",
        "order",
        "share",
        "ellip",
        "phi0 (deg)",
        "stable"
    );
    for (r, m) in id.modes.iter().enumerate() {
        let _ = writeln!(
            report,
            "{:>4} {:>11.3} {:>9.5} {:>11.3} {:>9.5} {:>5} {:>6.3} {:>6.3} {:>8.1} {:>6}  {}",
            r + 1,
            m.freq_hz,
            m.loss_factor,
            m.viscous_freq_hz,
            m.damping_ratio,
            m.circ.order,
            m.circ.share,
            m.circ.ellipticity,
            m.circ.orientation_deg,
            m.stable_orders,
            in_table[r].unwrap_or("yes")
        );
    }
    if !id.doublets.is_empty() {
        let _ = writeln!(report, "\ndoublets:");
        for d in &id.doublets {
            let (lo, hi) = (&id.modes[d.lower], &id.modes[d.upper]);
            let _ = writeln!(
                report,
                "  order {}: modes {} and {} ({:.3} and {:.3} Hz), split {:.2} %, |cos n(phi0_a - phi0_b)| = {:.3} (0: shapes in quadrature)",
                lo.circ.order,
                d.lower + 1,
                d.upper + 1,
                lo.freq_hz,
                hi.freq_hz,
                100.0 * d.split,
                d.quadrature
            );
        }
    }
    if frf.n_ref == 1 {
        let _ = writeln!(report, "\nwith one reference a doublet is told apart by its shapes alone: one split by much less than its loss factor (a fraction of the half-power bandwidth) shows as one pole; more references (or less noise) resolve it.");
    }
    for n in &id.notes {
        let _ = writeln!(report, "note: {n}");
    }
    let errs = &id.fit.error;
    let worst = errs.iter().cloned().fold(0.0, f64::max);
    let mean = errs.iter().sum::<f64>() / errs.len() as f64;
    let _ = writeln!(
        report,
        "\nLSFD fit error (relative rms over the band): mean {:.3} %, worst {:.3} %",
        100.0 * mean,
        100.0 * worst
    );
    for ((c, e), a_deg) in channels.iter().zip(errs.chunks(frf.n_ref)).zip(&ang) {
        let es: Vec<String> = e.iter().map(|v| format!("{:.3} %", 100.0 * v)).collect();
        let _ = writeln!(
            report,
            "  {:>8.2} deg  {}  {}",
            a_deg,
            es.join(", "),
            c.label()
        );
    }
    if let Some(d) = drive_deg {
        let _ = writeln!(report, "\nMAC with the ring's standing wave cos n(theta - {d} deg) at each mode's order: see mac_model in modes-identified-quality.csv");
    }

    out.write("modes-identified.csv", table.as_bytes())?;
    out.write("modes-identified-quality.csv", quality.as_bytes())?;
    out.write("identify.txt", report.as_bytes())?;
    draw(&mut out, &id, &frf, &ang, &a, &channels)?;
    print_stdout(&report)?;
    super::commit(out, a.quiet)
}

fn draw(
    out: &mut Staged,
    id: &Identification,
    frf: &identify::FrfSet,
    ang: &[f64],
    a: &IdentifyArgs,
    channels: &[Channel],
) -> Result<()> {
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
            max_order: a.max_model_order,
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
            label: format!("{:.1} deg", ang[o]),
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
            angles_deg: ang,
            errors: &errors,
        },
    )?;
    let shapes: Vec<plot::IdShape> = id
        .modes
        .iter()
        .enumerate()
        .map(|(r, m)| {
            let (values, rot) = real_shape(&m.shape);
            let (ca, cb) = m.circ.coefficients;
            let order = m.circ.order as f64;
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
                    m.circ.order,
                    100.0 * m.circ.share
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
