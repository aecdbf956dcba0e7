//! What `tiresweep identify` writes: the modal table and its quality
//! table (with angles), the poles (always), the report, and the residues
//! and synthesised FRFs as arrays.

use super::identify::IdentifyArgs;
use crate::identify::{self, FrfSet, Identification};
use crate::io::frfset::Channel;
use crate::io::npy::NpyOut;
use crate::io::uff::Dof;
use crate::io::Staged;
use anyhow::Result;
use num_complex::Complex64;
use std::fmt::Write;

/// What the run read and was asked.
pub struct Input<'a> {
    pub frf: &'a FrfSet,
    pub channels: &'a [Channel],
    pub refs: &'a [Option<Dof>],
    pub angles: Option<&'a [f64]>,
    pub drive_deg: Option<f64>,
    pub args: &'a IdentifyArgs,
    pub seconds: f64,
}

/// The CSVs' metadata, as the project writes it (`io::csv`).
fn meta(inp: &Input, id: &Identification, what: &str, units: &str) -> String {
    crate::io::csv::metadata(&[
        (
            "tiresweep".into(),
            format!("{} identify, {what}", env!("CARGO_PKG_VERSION")),
        ),
        (
            "frfs".into(),
            format!(
                "{} responses x {} references, band {}-{} Hz (fitted over {}-{} Hz, {} bins)",
                inp.frf.n_resp,
                inp.frf.n_ref,
                id.band_hz.0,
                id.band_hz.1,
                id.fit_hz.0,
                id.fit_hz.1,
                id.bins.1 - id.bins.0,
            ),
        ),
        ("units".into(), format!("freq_hz in Hz (sqrt(Re Lambda)/2pi, Lambda = -s^2); loss_factor = Im Lambda / Re Lambda, 1 (hysteretic, exact from the pole){units}")),
        ("poles".into(), id.choice.clone()),
    ])
}

/// `modes-identified.csv` (what `fit --measured-modes` reads) and
/// `modes-identified-quality.csv`.
pub fn tables(inp: &Input, id: &Identification, mac_model: &[Option<f64>]) -> (String, String) {
    let in_table = id.table_rows();
    let mut table = meta(
        inp,
        id,
        "modal table (read by fit --measured-modes and modes --measured-modes)",
        "",
    );
    table.push_str("circ_order,freq_hz,loss_factor\n");
    let mut quality = meta(inp, id, "quality of each identified mode", "; viscous_freq_hz = |s|/2pi, Hz; damping_ratio = -Re s/|s|, 1; mpc: modal phase collinearity of the shape, 0 to 1; order_share: share of the labelled circumferential order in the shape, 0 to 1; ellipticity: 0 standing wave, 1 travelling; orientation_deg: phi_0 of cos n(phi - phi_0), degrees; could_be: the higher orders of a folded mode; share_N: share of order N, 0 to 1");
    let _ = write!(quality, "mode,freq_hz,loss_factor,viscous_freq_hz,damping_ratio,mpc,circ_order,order_share,ellipticity,orientation_deg,stable_orders,from_model_order,doublet_with,in_table,could_be,mac_model");
    for n in 0..=id.circ_max {
        let _ = write!(quality, ",share_{n}");
    }
    quality.push('\n');
    for (r, m) in id.modes.iter().enumerate() {
        let Some(c) = &m.circ else { continue };
        if in_table[r].is_none() {
            let _ = writeln!(table, "{},{},{}", c.order, m.freq_hz, m.loss_factor);
        }
        let could = m.folded.as_ref().map_or(String::new(), |v| {
            v.iter().map(usize::to_string).collect::<Vec<_>>().join(" ")
        });
        let _ = write!(
            quality,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r + 1,
            m.freq_hz,
            m.loss_factor,
            m.viscous_freq_hz,
            m.damping_ratio,
            m.mpc,
            c.order,
            c.share,
            c.ellipticity,
            c.orientation_deg,
            m.stable_orders,
            m.from_order,
            m.doublet.map_or(String::new(), |d| (d + 1).to_string()),
            in_table[r].map_or("yes".to_string(), |why| format!("no: {why}")),
            could,
            mac_model[r].map_or(String::new(), |v| v.to_string()),
        );
        for s in &c.shares {
            let _ = write!(quality, ",{s}");
        }
        quality.push('\n');
    }
    (table, quality)
}

/// `poles-identified.csv`: every mode found, with or without angles.
pub fn poles(inp: &Input, id: &Identification) -> String {
    let mut s = meta(inp, id, "poles of the modes identified", "; viscous_freq_hz = |s|/2pi, Hz; damping_ratio = -Re s/|s|, 1; sigma_rad_s, omega_d_rad_s: the pole s = -sigma + i omega_d, rad/s; stable_orders: model orders at which the pole is stable; mpc: modal phase collinearity of the shape (residues of the best-driven reference), 0 to 1; lsfd_error: relative rms error of the fit over every FRF, 1");
    let num: f64 = id.fit.error.iter().map(|e| e * e).sum::<f64>();
    let lsfd = (num / id.fit.error.len() as f64).sqrt();
    s.push_str("mode,freq_hz,loss_factor,viscous_freq_hz,damping_ratio,sigma_rad_s,omega_d_rad_s,stable_orders,from_model_order,mpc,lsfd_error\n");
    for (r, m) in id.modes.iter().enumerate() {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{},{},{}",
            r + 1,
            m.freq_hz,
            m.loss_factor,
            m.viscous_freq_hz,
            m.damping_ratio,
            -m.s.re,
            m.s.im,
            m.stable_orders,
            m.from_order,
            m.mpc,
            lsfd
        );
    }
    s
}

/// `residues.npy` (modes × responses × references, complex, 1/kg for a
/// mobility), `residue-rows.csv` (each response row's file, node and
/// direction, and each reference's), `frf-synthesised.npy` (responses ×
/// references × bins, m/(N s)) and its `frf-synthesised-freq_hz.npy`.
pub fn arrays(out: &mut Staged, inp: &Input, id: &Identification) -> Result<()> {
    let (l, m) = (inp.frf.n_resp, inp.frf.n_ref);
    // The modes' residues: the LSFD's rows of the reported modes (those
    // fitted as background are left out), from their shapes' source.
    let mut res = NpyOut::<Complex64>::create(
        out,
        "residues.npy",
        &[id.modes.len() as u64, l as u64, m as u64],
    )?;
    for mode in &id.modes {
        res.push_all(&id.fit.residues[mode.fit_row])?;
    }
    res.finish()?;
    let mut rows = crate::io::csv::metadata(&[
        (
            "tiresweep".into(),
            format!("{} identify, the rows of residues.npy and frf-synthesised.npy", env!("CARGO_PKG_VERSION")),
        ),
        ("units".into(), "residues.npy: 1/kg (residue R of i omega R/(Lambda - omega^2)), modes x responses x references; frf-synthesised.npy: m/(N s), responses x references x bins at frf-synthesised-freq_hz.npy (Hz)".into()),
        (
            "references".into(),
            inp.refs
                .iter()
                .enumerate()
                .map(|(i, r)| format!("{i}: {}", r.map_or("(csv)".into(), |d| d.to_string())))
                .collect::<Vec<_>>()
                .join(", "),
        ),
    ]);
    rows.push_str("row,file,node,direction,angle_deg\n");
    for (k, c) in inp.channels.iter().enumerate() {
        let (node, dir) = c.response.map_or((String::new(), String::new()), |d| {
            (d.node.to_string(), d.direction.to_string())
        });
        let angle = inp.angles.map_or(String::new(), |a| a[k].to_string());
        let _ = writeln!(rows, "{k},{},{node},{dir},{angle}", cell(&c.file));
    }
    out.write("residue-rows.csv", rows.as_bytes())?;
    let nb = id.bins.1 - id.bins.0;
    let mut syn =
        NpyOut::<Complex64>::create(out, "frf-synthesised.npy", &[l as u64, m as u64, nb as u64])?;
    for c in &id.fit.synthesised {
        syn.push_all(c)?;
    }
    syn.finish()?;
    crate::io::npy::write_vec(
        out,
        "frf-synthesised-freq_hz.npy",
        &inp.frf.freqs_hz[id.bins.0..id.bins.1],
    )
}

/// A CSV cell: quoted (quotes doubled) when it holds a comma, a quote or
/// a line break.
fn cell(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// `identify.txt`.
pub fn text(inp: &Input, id: &Identification, table_written: bool) -> String {
    let (frf, a) = (inp.frf, inp.args);
    let mut report = String::new();
    let _ = writeln!(report, "tiresweep {} identify", env!("CARGO_PKG_VERSION"));
    let _ = writeln!(
        report,
        "\nFRFs: {} response channel(s) x {} reference(s), read as mobility (m/(N s)) from what each held:",
        frf.n_resp,
        frf.n_ref,
    );
    for (k, c) in inp.channels.iter().enumerate() {
        match inp.angles {
            Some(ang) => {
                let _ = writeln!(report, "  {:>8.2} deg  {}  [{}]", ang[k], c.label(), c.held);
            }
            None => {
                let _ = writeln!(report, "  {:>4}  {}  [{}]", k + 1, c.label(), c.held);
            }
        }
    }
    let refs_text: Vec<String> = inp
        .refs
        .iter()
        .map(|r| r.map_or("(csv)".into(), |d| d.to_string()))
        .collect();
    let _ = writeln!(report, "references: {}", refs_text.join(", "));
    let _ = writeln!(
        report,
        "band: {} to {} Hz; poles and fit over {} to {} Hz ({} bins: the band widened by {} % where the data reach, modes in the margins fitted as background)",
        id.band_hz.0,
        id.band_hz.1,
        id.fit_hz.0,
        id.fit_hz.1,
        id.bins.1 - id.bins.0,
        100.0 * identify::EDGE_MARGIN
    );
    let swapped = if frf.n_ref > frf.n_resp {
        " (fitted to the transposed FRFs: more references than responses)"
    } else {
        ""
    };
    let _ = writeln!(report, "method: PolyMAX (poly-reference least-squares complex frequency, real coefficients, z = exp(-i omega dt), dt = 1/(2 f_top)){swapped}, model orders 1 to {}", id.orders.len());
    let _ = writeln!(report, "stability: frequency within {} %, loss factor within {} %, MAC > {} of the {} between successive orders", a.freq_tol, a.damp_tol, a.mac_min, if frf.n_ref > 1 && frf.n_resp > 1 { "participation vectors (left null vectors)" } else { "shapes" });
    let _ = writeln!(report, "poles: {}", id.choice);
    match (inp.angles, id.basis) {
        (Some(ang), Some(basis)) => {
            let proj = match basis {
                identify::circ::Basis::Full => "cos n phi, sin n phi".to_string(),
                identify::circ::Basis::Even { drive_rad } => format!(
                    "cos n(phi - {} deg), even about the drive",
                    crate::error::num(drive_rad.to_degrees())
                ),
            };
            let _ = writeln!(report, "residues: LSFD with lower and upper residual terms; circumferential orders 0 to {} from {} angles, projected onto {proj}", id.circ_max, ang.len());
        }
        _ => {
            let _ = writeln!(report, "residues: LSFD with lower and upper residual terms; no angles: no circumferential order, no modal table");
        }
    }
    let _ = writeln!(report, "time: {:.2} s\n", inp.seconds);
    let in_table = id.table_rows();
    if inp.angles.is_some() {
        let _ = writeln!(
            report,
            "{:>4} {:>11} {:>9} {:>11} {:>9} {:>6} {:>5} {:>6} {:>6} {:>8} {:>6}  table",
            "mode",
            "freq (Hz)",
            "eta",
            "f_visc (Hz)",
            "zeta",
            "mpc",
            "order",
            "share",
            "ellip",
            "phi0 (deg)",
            "stable"
        );
    } else {
        let _ = writeln!(
            report,
            "{:>4} {:>11} {:>9} {:>11} {:>9} {:>6} {:>6}",
            "mode", "freq (Hz)", "eta", "f_visc (Hz)", "zeta", "mpc", "stable"
        );
    }
    for (r, m) in id.modes.iter().enumerate() {
        let head = format!(
            "{:>4} {:>11.3} {:>9.5} {:>11.3} {:>9.5} {:>6.3}",
            r + 1,
            m.freq_hz,
            m.loss_factor,
            m.viscous_freq_hz,
            m.damping_ratio,
            m.mpc
        );
        match &m.circ {
            Some(c) => {
                let _ = writeln!(
                    report,
                    "{head} {:>5} {:>6.3} {:>6.3} {:>8.1} {:>6}  {}",
                    c.order,
                    c.share,
                    c.ellipticity,
                    c.orientation_deg,
                    m.stable_orders,
                    in_table[r].unwrap_or("yes")
                );
            }
            None => {
                let _ = writeln!(report, "{head} {:>6}", m.stable_orders);
            }
        }
    }
    if !id.doublets.is_empty() {
        let _ = writeln!(report, "\ndoublets:");
        for d in &id.doublets {
            let (lo, hi) = (&id.modes[d.lower], &id.modes[d.upper]);
            let _ = writeln!(
                report,
                "  order {}: modes {} and {} ({:.3} and {:.3} Hz), split {:.2} %, |cos n(phi0_a - phi0_b)| = {:.3} (0: shapes in quadrature)",
                lo.circ.as_ref().map_or(0, |c| c.order),
                d.lower + 1,
                d.upper + 1,
                lo.freq_hz,
                hi.freq_hz,
                100.0 * d.split,
                d.quadrature
            );
        }
    }
    if frf.n_ref == 1 && inp.angles.is_some() {
        let _ = writeln!(report, "\nwith one reference a doublet is told apart by its shapes alone: one split by much less than its loss factor (a fraction of the half-power bandwidth) shows as one pole; more references (or less noise) resolve it.");
    }
    for n in &id.notes {
        let _ = writeln!(report, "note: {n}");
    }
    if inp.angles.is_some() && !table_written {
        let _ = writeln!(report, "note: no mode has a circumferential order its shape shows clearly (an order share of at least {}, not folded): no modal table was written", identify::TABLE_SHARE_MIN);
    }
    let errs = &id.fit.error;
    let worst = errs.iter().cloned().fold(0.0, f64::max);
    let mean = errs.iter().sum::<f64>() / errs.len() as f64;
    let _ = writeln!(
        report,
        "\nLSFD fit error (relative rms over the fitted band): mean {:.3} %, worst {:.3} %",
        100.0 * mean,
        100.0 * worst
    );
    for (k, (c, e)) in inp.channels.iter().zip(errs.chunks(frf.n_ref)).enumerate() {
        let es: Vec<String> = e.iter().map(|v| format!("{:.3} %", 100.0 * v)).collect();
        let at = inp
            .angles
            .map_or(format!("{:>4}", k + 1), |a| format!("{:>8.2} deg", a[k]));
        let _ = writeln!(report, "  {at}  {}  {}", es.join(", "), c.label());
    }
    if let (Some(d), Some(_)) = (inp.drive_deg, inp.angles) {
        let from = if a.drive_deg.is_some() {
            "--drive-deg"
        } else {
            "the parameter file's ring_drive_deg"
        };
        let _ = writeln!(report, "\nMAC with the ring's standing wave cos n(theta - {d} deg) ({from}) at each mode's order: see mac_model in modes-identified-quality.csv");
    }
    report
}
