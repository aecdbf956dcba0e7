//! Modes: the mode-shape picture ([`mode_shapes`]: ring panels over the
//! undeformed circle, plate panels in diverging colours) and the pictures
//! against circumferential order ([`modes_compare`], and the two panels it
//! shares with the fit's modes picture).

use super::axis::{finite_range, nice_step};
use super::canvas::{canvas, err, finish, font, mesh_small, title, Canvas};
use super::panel::{cell, panel, Entry, Look, Panel};
use super::{style, Axis, Shape};
use anyhow::Result;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// A ring mode shape for the picture: wavenumber n, radial and tangential
/// amplitudes.
pub struct RingShape {
    /// Title of the panel.
    pub title: String,
    /// Wavenumber n.
    pub n: usize,
    /// Radial amplitude W (real, normalised).
    pub w: f64,
    /// Tangential amplitude V (real, same normalisation).
    pub v: f64,
}

/// A plate mode shape for the picture.
pub struct PlateShape {
    /// Title of the panel.
    pub title: String,
    /// Circumferential wavenumber k_m, rad/m.
    pub km: f64,
    /// Transverse wavenumber k_n, rad/m.
    pub kn: f64,
}

/// A titled panel with a square plotting area over `[-lim, lim]²`, no axes:
/// circles stay circles.
pub(super) fn square_panel<'b>(
    area: &Canvas<'b>,
    title: &str,
    title_px: u32,
    lim: f64,
) -> Result<Panel<'b>> {
    let (w, h) = area.dim_in_pixel();
    let cap = style::PANEL_TITLE_PX as i32 + 12;
    area.draw(&Text::new(
        title.to_string(),
        (w as i32 / 2, 4),
        font(title_px).pos(Pos::new(HPos::Center, VPos::Top)),
    ))
    .map_err(err)?;
    let side = (w as i32 - 10).min(h as i32 - cap - 6).max(10);
    let left = (w as i32 - side) / 2;
    let top = cap + (h as i32 - cap - side) / 2;
    let sq = area.margin(top, h as i32 - top - side, left, w as i32 - left - side);
    let ch = ChartBuilder::on(&sq)
        .build_cartesian_2d(Axis::linear(-lim, lim, 3), Axis::linear(-lim, lim, 3))
        .map_err(err)?;
    Ok(Panel::of(&ch))
}

/// One ring mode shape: the deformed ring over the undeformed circle.
fn ring_panel(area: &Canvas, s: &RingShape, a_m: f64) -> Result<()> {
    let lim = 1.45 * a_m.abs().max(1e-30);
    let pan = square_panel(area, &s.title, style::PANEL_TITLE_PX - 2, lim)?;
    let n_pts = 241;
    let angle = |i: usize| 2.0 * std::f64::consts::PI * i as f64 / (n_pts - 1) as f64;
    pan.line(
        (0..n_pts).map(|i| (a_m * angle(i).cos(), a_m * angle(i).sin())),
        style::UNDEFORMED,
        1,
    )?;
    let amp = s.w.abs().max(s.v.abs()).max(1e-30);
    let scale = 0.3 * a_m / amp;
    let nf = s.n as f64;
    // A 2 px line as three 1 px ones a pixel apart: smoother than the
    // backend's thick polylines on a closed curve of short segments.
    let pieces = pan.pieces((0..n_pts).map(|i| {
        let t = angle(i);
        let r = a_m + scale * s.w * (nf * t).cos();
        let th = t + scale * s.v * (nf * t).sin() / a_m;
        (r * th.cos(), r * th.sin())
    }));
    for (dx, dy) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)] {
        let shifted: Vec<Vec<(f64, f64)>> = pieces
            .iter()
            .map(|p| p.iter().map(|q| (q.0 + dx, q.1 + dy)).collect())
            .collect();
        pan.stroke(&shifted, style::model("ring").stroke_width(1))?;
    }
    Ok(())
}

/// One plate mode shape, `cos k_m x · sin k_n y` in the diverging colours.
fn plate_panel(area: &Canvas, s: &PlateShape, lx_m: f64, ly_m: f64) -> Result<()> {
    let mut ch = ChartBuilder::on(area);
    ch.caption(&s.title, font(style::PANEL_TITLE_PX - 2))
        .margin(8)
        .margin_right(style::MARGIN_RIGHT_PX - 10)
        .x_label_area_size(42)
        .y_label_area_size(58);
    let mut ch = ch
        .build_cartesian_2d(Axis::linear(0.0, lx_m, 5), Axis::linear(0.0, ly_m, 3))
        .map_err(err)?;
    let pan = Panel::of(&ch);
    let (nx, ny) = (240, 24);
    let (dx, dy) = (lx_m / nx as f64, ly_m / ny as f64);
    for i in 0..nx {
        for j in 0..ny {
            let (x, y) = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dy);
            let v = (s.km * x).cos() * (s.kn * y).sin();
            let a = pan.pixel((i as f64 * dx, j as f64 * dy));
            let b = pan.pixel(((i + 1) as f64 * dx, (j + 1) as f64 * dy));
            cell(&pan, a, b, style::diverging(v))?;
        }
    }
    mesh_small(&mut ch, "x (m)", "y (m)")?;
    Ok(())
}

/// The first ring and plate mode shapes: one row of ring panels (deformed
/// shape over the undeformed circle, equal axes), then plate panels below
/// (the analogue of the source's Figure 3).
pub fn mode_shapes(
    path: &Path,
    ring: &[RingShape],
    a_m: f64,
    plate: &[PlateShape],
    lx_m: f64,
    ly_m: f64,
) -> Result<()> {
    let root = canvas(path, style::MODES_PX)?;
    let body = title(
        &root,
        "Mode shapes: ring (deformed over the undeformed circle, radial and tangential motion) and plate (cos k_m x · sin k_n y: red > 0, white 0, blue < 0)",
        style::TITLE_PX - 2,
    )?;
    let (top, bottom) = body.split_vertically(300);
    let cols = ring.len().max(1);
    for (area, s) in top.split_evenly((1, cols)).iter().zip(ring) {
        ring_panel(area, s, a_m)?;
    }
    let rows = plate.len().div_ceil(2).max(1);
    for (area, s) in bottom.split_evenly((rows, 2)).iter().zip(plate) {
        plate_panel(area, s, lx_m, ly_m)?;
    }
    finish(&root, path)
}

/// Measured modes for [`modes_compare`]: one point per mode, drawn as
/// black markers (a second set gets another shape).
pub struct ModePoints<'a> {
    /// Legend text.
    pub label: String,
    /// Circumferential order of each mode (waves around the circumference).
    pub orders: &'a [usize],
    /// Natural frequencies, Hz.
    pub freqs_hz: &'a [f64],
    /// Loss factors η (dimensionless, drawn in %).
    pub loss_factors: &'a [f64],
}

/// A model's modes against order for [`modes_compare`], drawn as a line
/// through small markers: the ring's flexural branch n = 1..N, the plate's
/// n = 1 family m = 1..M.
pub struct ModeCurve<'a> {
    /// Legend text.
    pub label: String,
    /// Colour ([`style::model`]).
    pub colour: RGBColor,
    /// Circumferential order of each mode.
    pub orders: &'a [usize],
    /// Natural frequencies, Hz.
    pub freqs_hz: &'a [f64],
    /// Loss factors η (dimensionless, drawn in %).
    pub loss_factors: &'a [f64],
}

/// Natural frequency (Hz) and loss factor (%) against circumferential
/// order: measured points (black markers) with each model's curve, one
/// panel above the other, a legend in each. Slices of one set are read up
/// to the shortest; points that are not finite are left out.
pub fn modes_compare(
    path: &Path,
    title_text: &str,
    measured: &[ModePoints],
    models: &[ModeCurve],
) -> Result<()> {
    let orders = measured
        .iter()
        .flat_map(|m| m.orders.iter())
        .chain(models.iter().flat_map(|m| m.orders.iter()))
        .copied();
    let modes: Vec<(f64, f64)> = measured
        .iter()
        .flat_map(|m| m.freqs_hz.iter().zip(m.loss_factors))
        .chain(
            models
                .iter()
                .flat_map(|m| m.freqs_hz.iter().zip(m.loss_factors)),
        )
        .map(|(f, e)| (*f, *e))
        .collect();
    order_panels(path, title_text, orders, &modes, |pan, pick| {
        let points = |orders: &[usize], freqs: &[f64], etas: &[f64]| -> Vec<(f64, f64)> {
            orders
                .iter()
                .zip(freqs.iter().zip(etas))
                .map(|(n, (f, e))| (*n as f64, pick(*f, *e)))
                .collect()
        };
        let mut entries = Vec::new();
        for m in models {
            let pts = points(m.orders, m.freqs_hz, m.loss_factors);
            let look = Look::line(m.colour, style::CURVE_PX).with_markers(Shape::Circle, 3, true);
            entries.push(pan.curve(&m.label, &pts, look)?);
        }
        for (i, m) in measured.iter().enumerate() {
            let pts = points(m.orders, m.freqs_hz, m.loss_factors);
            let shape = style::SHAPES[i % style::SHAPES.len()];
            let look = Look::markers(style::MEASURED, shape, 5, i % 2 == 0);
            entries.push(pan.curve(&m.label, &pts, look)?);
        }
        Ok(entries)
    })
}

/// How a picture against order takes its value from a mode's natural
/// frequency (Hz) and loss factor.
pub(super) type Pick = fn(f64, f64) -> f64;

/// A picture against circumferential order: natural frequency (Hz) above,
/// loss factor (%) below, a legend in each panel. The axes hold `orders`
/// and the modes' `(natural frequency, loss factor)`; `draw` draws a
/// panel's data, picking each mode's value with the [`Pick`] it is given,
/// and returns the panel's legend entries.
pub(super) fn order_panels(
    path: &Path,
    title_text: &str,
    orders: impl Iterator<Item = usize>,
    modes: &[(f64, f64)],
    mut draw: impl FnMut(&Panel, Pick) -> Result<Vec<Entry>>,
) -> Result<()> {
    let root = canvas(path, style::MODES_COMPARE_PX)?;
    let body = title(&root, title_text, style::TITLE_PX)?;
    let (_, h) = body.dim_in_pixel();
    let (top, bottom) = body.split_vertically(h / 2);
    let (o_lo, o_hi) = finite_range(orders.map(|n| n as f64)).unwrap_or((0.0, 1.0));
    let (o_lo, o_hi) = ((o_lo - 0.5).max(-0.5), o_hi + 0.5);
    let ox = Axis::with_step(o_lo, o_hi, nice_step(o_hi - o_lo, 13).max(1.0));
    let x_desc = "circumferential order (waves around the circumference)";
    let panels: [(&Canvas, &str, Pick); 2] = [
        (&top, "natural frequency (Hz)", (|f, _| f) as Pick),
        (&bottom, "loss factor η (%)", (|_, eta| 100.0 * eta) as Pick),
    ];
    for (area, y_desc, pick) in panels {
        let (lo, hi) = finite_range(modes.iter().map(|m| pick(m.0, m.1))).unwrap_or((0.0, 1.0));
        let pad = 0.06 * (hi - lo).max(hi.abs() * 0.1).max(1e-12);
        let ya = Axis::linear(
            (lo - pad).min(if lo >= 0.0 { 0.0 } else { lo }),
            hi + pad,
            9,
        );
        let pan = panel(area, ox.clone(), ya, None, (x_desc, y_desc), true)?;
        let entries = draw(&pan, pick)?;
        pan.legend(&entries, &style::ORDER_CORNERS)?;
    }
    finish(&root, path)
}

/// One branch of a Campbell diagram: a ground-frame natural frequency
/// against the road speed.
pub struct CampbellCurve {
    /// `ring` or `plate` (its colour, [`style::model`]).
    pub model: &'static str,
    /// Backward (solid) or forward (dashed).
    pub backward: bool,
    /// Road speeds, km/h.
    pub speeds_km_h: Vec<f64>,
    /// Ground-frame natural frequencies, Hz.
    pub freqs_hz: Vec<f64>,
}

/// The Campbell diagram: ground-frame natural frequency (Hz) against road
/// speed (km/h), each model's colour, backward waves solid and forward ones
/// dashed, one legend entry per model and direction.
pub fn campbell(path: &Path, title_text: &str, curves: &[CampbellCurve]) -> Result<()> {
    let root = canvas(path, style::MODES_COMPARE_PX)?;
    let body = title(&root, title_text, style::TITLE_PX)?;
    let (x_lo, x_hi) = finite_range(curves.iter().flat_map(|c| c.speeds_km_h.iter().copied()))
        .unwrap_or((0.0, 1.0));
    let (_, y_hi) =
        finite_range(curves.iter().flat_map(|c| c.freqs_hz.iter().copied())).unwrap_or((0.0, 1.0));
    let xa = Axis::linear(x_lo.min(0.0), x_hi.max(x_lo + 1.0), 11);
    let ya = Axis::linear(0.0, y_hi * 1.05, 11);
    let pan = panel(
        &body,
        xa,
        ya,
        None,
        ("road speed (km/h)", "ground-frame natural frequency (Hz)"),
        true,
    )?;
    let mut entries = Vec::new();
    let mut shown: Vec<(&str, bool)> = Vec::new();
    for c in curves {
        let pts: Vec<(f64, f64)> = c
            .speeds_km_h
            .iter()
            .copied()
            .zip(c.freqs_hz.iter().copied())
            .collect();
        let colour = style::model(c.model);
        let look = if c.backward {
            Look::line(colour, style::CURVE_PX)
        } else {
            Look::dashed(colour, style::CURVE_PX, (10.0, 6.0))
        };
        let label = format!(
            "{}, {}",
            c.model,
            if c.backward { "backward" } else { "forward" }
        );
        let entry = pan.curve(&label, &pts, look)?;
        if !shown.contains(&(c.model, c.backward)) {
            shown.push((c.model, c.backward));
            entries.push(entry);
        }
    }
    pan.legend(&entries, &style::ORDER_CORNERS)?;
    finish(&root, path)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::testing::{out_dir, png_ok};

    #[test]
    fn degenerate_mode_pictures_draw() {
        let (_keep, dir) = out_dir();
        let path = dir.join("modes-compare.png");
        modes_compare(
            &path,
            "modes",
            &[ModePoints {
                label: "measured".into(),
                orders: &[1, 2, 3],
                freqs_hz: &[140.0, 160.0, f64::NAN],
                loss_factors: &[0.05, 0.06, 0.07],
            }],
            &[ModeCurve {
                label: "ring".into(),
                colour: style::RING,
                orders: &[1, 2, 3, 4],
                freqs_hz: &[142.0, 163.0, 188.0, 220.0],
                loss_factors: &[0.06, 0.06, 0.06, 0.06],
            }],
        )
        .unwrap();
        png_ok(&path);
        let path = dir.join("modes-compare-empty.png");
        modes_compare(&path, "", &[], &[]).unwrap();
        png_ok(&path);

        let path = dir.join("shapes.png");
        mode_shapes(
            &path,
            &[RingShape {
                title: "ring n = 0".into(),
                n: 0,
                w: 0.0,
                v: 0.0,
            }],
            0.3,
            &[PlateShape {
                title: "plate".into(),
                km: 0.0,
                kn: 16.5,
            }],
            1.6,
            0.19,
        )
        .unwrap();
        png_ok(&path);
    }

    #[test]
    fn measured_modes_draw() {
        let (_keep, dir) = out_dir();
        let path = dir.join("modes-compare-measured.png");
        let n: Vec<usize> = (1..=8).collect();
        let ring_f: Vec<f64> = n
            .iter()
            .map(|n| 120.0 + 20.0 * (*n as f64).powf(1.6))
            .collect();
        let plate_f: Vec<f64> = n
            .iter()
            .map(|n| 125.0 + 22.0 * (*n as f64).powf(1.5))
            .collect();
        let eta: Vec<f64> = n.iter().map(|n| 0.05 + 0.002 * *n as f64).collect();
        let meas_f: Vec<f64> = ring_f.iter().map(|f| f * 1.03).collect();
        modes_compare(
            &path,
            "Measured modes against the models",
            &[ModePoints {
                label: "measured (table.csv)".into(),
                orders: &n[..6],
                freqs_hz: &meas_f[..6],
                loss_factors: &eta[..6],
            }],
            &[
                ModeCurve {
                    label: "ring, flexural n = 1..8".into(),
                    colour: style::RING,
                    orders: &n,
                    freqs_hz: &ring_f,
                    loss_factors: &eta,
                },
                ModeCurve {
                    label: "plate, n = 1 family, m = 1..8".into(),
                    colour: style::PLATE,
                    orders: &n,
                    freqs_hz: &plate_f,
                    loss_factors: &eta,
                },
            ],
        )
        .unwrap();
        png_ok(&path);
    }
}
