//! `tiresweep modes`: natural frequencies and modal loss factors of both
//! models, as a table on stdout and a CSV, and a picture of the first mode
//! shapes.

use super::Plan;
use crate::io::{csv, Staged};
use crate::model::{freq_and_loss, ring};
use crate::modes;
use crate::plot;
use anyhow::Result;
use std::fmt::Write;

pub(super) fn run(plan: &Plan, measured_modes: Option<&std::path::Path>) -> Result<()> {
    let r = plan.config.rolling;
    if plan.config.contact.loaded {
        if measured_modes.is_some() {
            anyhow::bail!(
                "--measured-modes with --loaded: the comparison with a measured modal table is made for the free tire; run it without --loaded"
            );
        }
        return super::modes_loaded::run(plan);
    }
    if !r.is_rest() {
        if measured_modes.is_some() {
            anyhow::bail!(
                "--measured-modes with a speed of {} km/h (--speed or rolling.speed_km_h): a measured table at speed needs a direction column, which the comparison does not read yet",
                r.speed_km_h
            );
        }
        return run_at_speed(plan);
    }
    let c = &plan.config;
    let rows = modes::free_rows(c, c.sweep.fmax_hz);
    let mut table = crate::io::table::text(
        &csv::MODE_COLUMNS,
        &rows.iter().map(csv::mode_cells).collect::<Vec<_>>(),
    );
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
    let plate_shapes: Vec<plot::PlateShape> = modes::plate_modes_for_shapes(c, c.sweep.fmax_hz)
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

/// `tiresweep modes --speed`: both models' ground-frame natural frequencies
/// and loss factors at the plan's road speed (docs/model.md §9), each
/// order's backward and forward waves, with their rotating-frame
/// frequencies and the frequency at rest (a critical speed was refused
/// with the plan).
fn run_at_speed(plan: &Plan) -> Result<()> {
    use crate::model::rolling::{self, Rotation};
    let c = &plan.config;
    let (speed_km_h, chi) = (c.rolling.speed_km_h, c.rolling.hoop_fraction);
    let fmax = c.sweep.fmax_hz;
    let form = c.truncation.pressure;
    let (ring_rot, plate_rot) = (c.ring_rotation(), c.plate_rotation());
    let plate_radius = c.plate.radius_m();
    let modes::SpeedTable {
        rows,
        ring_n: n_ring,
        plate_m: m_plate,
        plate_n: n_plate,
    } = modes::speed_rows(c);
    let table = crate::io::table::text(
        &csv::SPEED_COLUMNS,
        &rows.iter().map(csv::speed_cells).collect::<Vec<_>>(),
    );
    let meta = vec![
        ("tiresweep".to_string(), format!("{} modes at speed", env!("CARGO_PKG_VERSION"))),
        ("units".to_string(), "freq_hz in Hz, the ground-frame natural frequency sqrt(Re w_g^2)/2pi; loss_factor = Im w_g^2 / Re w_g^2, 1; rotating_freq_hz = |Re lambda|/2pi, Hz, the frequency the material vibrates at; rest_freq_hz the order's frequency at rest, Hz".to_string()),
        ("rolling".to_string(), format!(
            "speed {speed_km_h} km/h, hoop fraction {chi}: ring Omega = {:.4} rad/s (a = {} m), plate Omega = {:.4} rad/s (l_x / 2pi = {:.6} m); direction: backward travels against the rotation (the lower of a pair), forward with it",
            ring_rot.omega_rad_s, c.ring.a_m, plate_rot.omega_rad_s, plate_radius
        )),
        ("ring".to_string(), format!("pressure form {}, n = 0..{n_ring}", form.name())),
        ("plate".to_string(), format!("m = 0..{m_plate}, n = 1..{n_plate}")),
        ("fmax_hz".to_string(), fmax.to_string()),
        ("params_source".to_string(), plan.params_source.clone()),
    ];
    let csv_text = csv::speed_modes(&meta, &rows);
    let mut out = Staged::new(&plan.out, "modes")?;
    out.write("modes.csv", csv_text.as_bytes())?;
    // The Campbell diagram: the ring's flexural n = 1..8 and the plate's
    // n = 1 family m = 1..8, from rest to the speed, both directions.
    const STEPS: usize = 60;
    let speeds: Vec<f64> = (0..=STEPS)
        .map(|i| speed_km_h * i as f64 / STEPS as f64)
        .collect();
    let axis: Vec<f64> = speeds.iter().map(|v| v.abs()).collect();
    let mut curves = Vec::new();
    for order in 1..=8i64 {
        for (sign, backward) in [(1i64, true), (-1, false)] {
            let at = |v: f64, model: &str| -> f64 {
                if model == "ring" {
                    let r = Rotation::from_speed(v, c.ring.a_m, chi);
                    rolling::ring_modes(&c.ring, form, sign * order, r)
                        .first()
                        .map_or(f64::NAN, |m| m.ground_hz())
                } else {
                    let r = Rotation::from_speed(v, plate_radius, chi);
                    rolling::plate_mode(&c.plate, sign * order, 1, r)
                        .map_or(f64::NAN, |m| m.ground_hz())
                }
            };
            for model in ["ring", "plate"] {
                curves.push(plot::CampbellCurve {
                    model,
                    backward,
                    speeds_km_h: axis.clone(),
                    freqs_hz: speeds.iter().map(|v| at(*v, model)).collect(),
                });
            }
        }
    }
    let critical = match rolling::ring_critical_speed(&c.ring, form, chi) {
        Some((om, n)) => format!(
            "; the ring's critical speed {:.0} km/h (n = {n})",
            rolling::km_h(om, c.ring.a_m)
        ),
        None => String::new(),
    };
    let png = out.temp_path("modes.png")?;
    plot::campbell(
        &png,
        &format!(
            "Campbell diagram: ring flexural n = 1..8, plate n = 1, m = 1..8 (radial only: split by Doppler alone); hoop fraction {chi}{critical}"
        ),
        &curves,
    )?;
    super::print_stdout(&table)?;
    super::commit(out, plan.quiet)?;
    Ok(())
}
