//! `tiresweep modes`: natural frequencies and modal loss factors of both
//! models, as a table on stdout and a CSV, and a picture of the first mode
//! shapes.

use super::Plan;
use crate::io::{csv, Staged};
use crate::model::{freq_and_loss, plate, ring};
use crate::plot;
use crate::problem::Order;
use anyhow::Result;
use std::fmt::Write;

/// Mode rows of both models below the plan's `fmax`: every ring branch and
/// every plate (m, n) within the truncation, each sorted by frequency.
pub fn mode_rows(plan: &Plan) -> Vec<csv::ModeRow> {
    let c = &plan.config;
    let fmax = c.sweep.fmax_hz;
    let mut rows = Vec::new();
    let n_max = match c.truncation.ring_n_max {
        Order::Finite(n) => Some(n),
        Order::Exact => None,
    };
    for (n, mode) in ring::modes_below(&c.ring, c.truncation.pressure, n_max, fmax) {
        let (f, eta) = freq_and_loss(mode.eigenvalue);
        rows.push(csv::ModeRow {
            model: "ring",
            circ_order: n,
            trans_order: 0,
            branch: mode.branch.name(),
            freq_hz: f,
            loss_factor: eta,
        });
    }
    for m in plate::modes_below(&c.plate, c.plate_truncation_or(usize::MAX - 1), fmax) {
        let (f, eta) = freq_and_loss(m.eigenvalue);
        rows.push(csv::ModeRow {
            model: "plate",
            circ_order: m.m,
            trans_order: m.n,
            branch: "-",
            freq_hz: f,
            loss_factor: eta,
        });
    }
    rows
}

pub(super) fn run(plan: &Plan, measured_modes: Option<&std::path::Path>) -> Result<()> {
    let c = &plan.config;
    let rows = mode_rows(plan);
    let mut table = String::new();
    let _ = writeln!(
        table,
        "{:<6} {:>10} {:>11} {:<12} {:>12} {:>11}",
        "model", "circ_order", "trans_order", "branch", "freq (Hz)", "loss factor"
    );
    for r in &rows {
        let _ = writeln!(
            table,
            "{:<6} {:>10} {:>11} {:<12} {:>12.2} {:>11.4}",
            r.model, r.circ_order, r.trans_order, r.branch, r.freq_hz, r.loss_factor
        );
    }
    let meta = vec![
        ("tiresweep".to_string(), format!("{} modes", env!("CARGO_PKG_VERSION"))),
        ("units".to_string(), "freq_hz in Hz (undamped natural frequency sqrt(Re Lambda)/2pi); loss_factor = Im Lambda / Re Lambda, 1".to_string()),
        ("ring".to_string(), format!("pressure form {}, n = 0..{}", c.truncation.pressure.name(), c.truncation.ring_n_max)),
        ("plate".to_string(), format!("m = 0..{}, n = 1..{}; branch '-' (one branch per (m, n))", c.truncation.plate_m_max, c.truncation.plate_n_max)),
        ("fmax_hz".to_string(), c.sweep.fmax_hz.to_string()),
        ("params_source".to_string(), plan.params_source.clone()),
    ];

    let ring_shapes: Vec<plot::RingShape> = (1..=6)
        .map(|n| {
            let mode = ring::eigenpairs(&c.ring, c.truncation.pressure, n)[0];
            // Rotate the complex vector so that W is real, then take real parts.
            let phase = mode.vector[0].conj() / mode.vector[0].norm();
            let (w, v) = ((mode.vector[0] * phase).re, (mode.vector[1] * phase).re);
            let (f, _) = freq_and_loss(mode.eigenvalue);
            plot::RingShape {
                title: format!("ring n = {n}, {f:.0} Hz"),
                n,
                w,
                v,
            }
        })
        .collect();
    let plate_shapes: Vec<plot::PlateShape> = plate::modes_below(
        &c.plate,
        c.plate_truncation_or(usize::MAX - 1),
        c.sweep.fmax_hz.max(1000.0),
    )
    .into_iter()
    .take(6)
    .map(|m| {
        let (f, _) = freq_and_loss(m.eigenvalue);
        plot::PlateShape {
            title: format!("plate (m, n) = ({}, {}), {f:.0} Hz", m.m, m.n),
            km: c.plate.k_m(m.m),
            kn: c.plate.k_n(m.n),
        }
    })
    .collect();

    let mut out = Staged::new(&plan.out, "modes")?;
    out.write("modes.csv", csv::modes(&meta, &rows).as_bytes())?;
    let png = out.temp_path("modes.png")?;
    plot::mode_shapes(
        &png,
        &ring_shapes,
        c.ring.a_m,
        &plate_shapes,
        c.plate.lx_m,
        c.plate.ly_m,
    )?;
    if let Some(path) = measured_modes {
        let name = path.display().to_string();
        let measured = crate::io::measured::load_modal_table(path)?;
        let models = [c.ring_model(), c.plate_model()];
        let rows = super::measured::compare_modes(&name, &measured, &models)?;
        let meta = vec![
            ("tiresweep".to_string(), format!("{} modes, comparison with a measured modal table", env!("CARGO_PKG_VERSION"))),
            ("units".to_string(), "freq in Hz; loss factors eta (1); *_freq_err_pct = 100 (f_model - f_meas) / f_meas, %; *_loss_err_pts = 100 (eta_model - eta_meas), percentage points".to_string()),
            ("measured".to_string(), name.clone()),
            ("pairing".to_string(), "ring: the flexural branch of order n (breathing at n = 0); plate: mode (m, n) = (circ_order, trans_order); a doublet (an order measured twice) pairs both rows with the model's degenerate pair".to_string()),
            ("params_source".to_string(), plan.params_source.clone()),
        ];
        let (text, csv_text) = super::measured::modes_compare_texts(&meta, &rows);
        let _ = writeln!(table, "\ncomparison with {name}:");
        table.push_str(&text);
        out.write("modes-compare.csv", csv_text.as_bytes())?;
        // The picture: measured points, each model's curve over the orders.
        type Columns = (Vec<usize>, Vec<f64>, Vec<f64>);
        let cols = |v: &[(usize, f64, f64)]| -> Columns {
            (
                v.iter().map(|r| r.0).collect(),
                v.iter().map(|r| r.1).collect(),
                v.iter().map(|r| r.2).collect(),
            )
        };
        let meas: Vec<(usize, f64, f64)> = measured
            .iter()
            .filter(|m| m.trans_order == 1)
            .map(|m| (m.circ_order, m.freq_hz, m.loss_factor))
            .collect();
        let (mo, mf, ml) = cols(&meas);
        let curves: Vec<(&str, Columns)> = super::measured::mode_curves(&models, &measured)
            .into_iter()
            .map(|(name, pts)| (name, cols(&pts)))
            .collect();
        let model_curves: Vec<plot::ModeCurve> = curves
            .iter()
            .map(|(name, (o, f, l))| plot::ModeCurve {
                label: match *name {
                    "ring" => "ring, flexural branch".to_string(),
                    _ => "plate, n = 1 family".to_string(),
                },
                colour: plot::style::model(name),
                orders: o,
                freqs_hz: f,
                loss_factors: l,
            })
            .collect();
        let png = out.temp_path("modes-compare.png")?;
        plot::modes_compare(
            &png,
            &format!("Measured modes ({name}) against both models"),
            &[plot::ModePoints {
                label: "measured".into(),
                orders: &mo,
                freqs_hz: &mf,
                loss_factors: &ml,
            }],
            &model_curves,
        )?;
    }
    // The table first: a full device fails the command before any file is
    // committed (a closed pipe is a normal end).
    super::print_stdout(&table)?;
    super::commit(out, plan.quiet)?;
    Ok(())
}
