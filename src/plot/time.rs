//! The time domain (`tiresweep transient`): force and velocity against
//! time ([`transient`]) and the space–time maps of the velocity around the
//! circumference ([`transient_map`]).

use super::axis::{finite_range, sane_range};
use super::canvas::{canvas, finish, title};
use super::map::colour_bar;
use super::panel::{cell, panel, Entry, Glyph, Look};
use super::{style, Axis, Shape};
use anyhow::Result;
use std::path::Path;

/// One model's response in [`transient`].
pub struct TimeCurve<'a> {
    /// Legend text.
    pub label: String,
    /// The model's name (`ring`, `plate`), for its colour.
    pub model: &'a str,
    /// Times, s.
    pub time_s: &'a [f64],
    /// Velocity, m/s.
    pub vel_m_s: &'a [f64],
}

/// The force of [`transient`].
pub struct TimeForce<'a> {
    /// Legend text.
    pub label: String,
    /// Times, s.
    pub time_s: &'a [f64],
    /// Force, N.
    pub force_n: &'a [f64],
    /// An impulse: drawn as a stem at t = 0 instead of a curve.
    pub impulse: bool,
    /// The time range of the force panel, s (a short pulse is shown
    /// zoomed); `None`: the record's.
    pub window_s: Option<(f64, f64)>,
}

/// Every `step`-th point of a curve, each kept with the extreme of its
/// stretch, so that a long record keeps its peaks in a picture.
fn thinned(t: &[f64], v: &[f64], max_points: usize) -> Vec<(f64, f64)> {
    let n = t.len().min(v.len());
    let step = n.div_ceil(max_points.max(1)).max(1);
    if step == 1 {
        return t.iter().zip(v).map(|(a, b)| (*a, *b)).collect();
    }
    let mut out = Vec::with_capacity(2 * n / step + 2);
    for s in (0..n).step_by(step) {
        let e = (s + step).min(n);
        let (lo, hi) = (s..e).fold((s, s), |(lo, hi), k| {
            (
                if v[k] < v[lo] { k } else { lo },
                if v[k] > v[hi] { k } else { hi },
            )
        });
        for k in if lo <= hi { [lo, hi] } else { [hi, lo] } {
            out.push((t[k], v[k]));
        }
    }
    out
}

/// Force (top, N) and velocity (bottom, mm/s) against time (ms), one
/// velocity curve per model in its colour.
pub fn transient(
    path: &Path,
    title_text: &str,
    force: &TimeForce,
    curves: &[TimeCurve],
) -> Result<()> {
    let root = canvas(path, style::TRANSIENT_PX)?;
    let body = title(&root, title_text, style::TITLE_PX)?;
    let (_, h) = body.dim_in_pixel();
    let (top, bottom) = body.split_vertically(h * 36 / 100);
    let t_range = finite_range(
        force
            .time_s
            .iter()
            .chain(curves.iter().flat_map(|c| c.time_s.iter()))
            .map(|t| t * 1e3),
    )
    .unwrap_or((0.0, 1.0));
    let f_range = if force.impulse {
        (0.0, 1.0)
    } else {
        finite_range(force.force_n.iter().copied()).unwrap_or((0.0, 1.0))
    };
    let pad = |(a, b): (f64, f64)| {
        let (a, b) = sane_range(a.min(0.0), b.max(0.0));
        let m = 0.06 * (b - a);
        (a - m, b + m)
    };
    let (f0, f1) = pad(f_range);
    let x = || Axis::linear(t_range.0, t_range.1, 11);
    let fx = match force.window_s {
        Some((a, b)) => Axis::linear(a * 1e3, b * 1e3, 11),
        None => x(),
    };
    let fpan = panel(
        &top,
        fx,
        Axis::linear(f0, f1, 6),
        None,
        (
            if force.window_s.is_some() {
                "time (ms), the force's first part"
            } else {
                ""
            },
            if force.impulse {
                "force (impulse)"
            } else {
                "force (N)"
            },
        ),
        true,
    )?;
    let glyph = if force.impulse {
        let drawn = fpan.line([(0.0, 0.0), (0.0, 1.0)], style::MEASURED, 3)?;
        fpan.markers([(0.0, 1.0)], Shape::Triangle, style::MEASURED, 6, true)?;
        if drawn {
            Glyph::LineMarker(style::MEASURED, 3, Shape::Triangle)
        } else {
            Glyph::None
        }
    } else {
        let pts: Vec<(f64, f64)> = thinned(force.time_s, force.force_n, 4000)
            .into_iter()
            .map(|(t, f)| (t * 1e3, f))
            .collect();
        if fpan.line(pts, style::MEASURED, style::CURVE_PX)? {
            Glyph::Line(style::MEASURED, style::CURVE_PX)
        } else {
            Glyph::None
        }
    };
    fpan.legend(&[Entry::new(force.label.clone(), glyph)], &style::CORNERS)?;
    let v_range = finite_range(
        curves
            .iter()
            .flat_map(|c| c.vel_m_s.iter().map(|v| v * 1e3)),
    )
    .unwrap_or((-1.0, 1.0));
    let (v0, v1) = pad(v_range);
    let vpan = panel(
        &bottom,
        x(),
        Axis::linear(v0, v1, 9),
        None,
        ("time (ms)", "velocity (mm/s)"),
        true,
    )?;
    let mut entries = Vec::new();
    for c in curves {
        let colour = style::model(c.model);
        let pts: Vec<(f64, f64)> = thinned(c.time_s, c.vel_m_s, 4000)
            .into_iter()
            .map(|(t, v)| (t * 1e3, v * 1e3))
            .collect();
        entries.push(vpan.curve(&c.label, &pts, Look::line(colour, style::CURVE_PX))?);
    }
    vpan.legend(&entries, &style::CORNERS)?;
    finish(&root, path)
}

/// One model's space–time map in [`transient_map`].
pub struct TimeMap<'a> {
    /// Panel caption.
    pub label: String,
    /// Positions around the circumference, degrees from the drive point
    /// (equally spaced).
    pub angles_deg: &'a [f64],
    /// Times, s (equally spaced).
    pub time_s: &'a [f64],
    /// Velocity, m/s, `[time * angles + angle]`.
    pub vel_m_s: &'a [f64],
}

/// The `q` quantile of |v| over the finite values (0 when there is none).
fn abs_quantile(values: impl Iterator<Item = f64>, q: f64) -> f64 {
    let mut a: Vec<f64> = values.filter(|v| v.is_finite()).map(f64::abs).collect();
    if a.is_empty() {
        return 0.0;
    }
    let k = ((a.len() - 1) as f64 * q).round() as usize;
    let (_, v, _) = a.select_nth_unstable_by(k, f64::total_cmp);
    *v
}

/// Velocity over the circumference (x, degrees from the drive point)
/// against time (y, ms), one panel per model side by side, in a diverging
/// colour scale shared by the panels whose window is the
/// [`style::TRANSIENT_MAP_QUANTILE`] of |v| (larger values saturate), with a
/// colour bar in mm/s. At most [`style::IMAGE_CELLS`] cells per panel
/// (samples are taken, not averaged).
pub fn transient_map(path: &Path, title_text: &str, maps: &[TimeMap]) -> Result<()> {
    let root = canvas(path, style::TRANSIENT_MAP_PX)?;
    let (w, _) = root.dim_in_pixel();
    let (main, bar) = root.split_horizontally(w - style::COLOUR_BAR_PX);
    let body = title(&main, title_text, style::TITLE_PX)?;
    let window = abs_quantile(
        maps.iter().flat_map(|m| m.vel_m_s.iter().copied()),
        style::TRANSIENT_MAP_QUANTILE,
    ) * 1e3;
    let window = if window > 0.0 { window } else { 1.0 };
    let areas = body.split_evenly((1, maps.len().max(1)));
    let mut last = None;
    for (m, area) in maps.iter().zip(&areas) {
        let nx = m.angles_deg.len();
        let nt = m.time_s.len();
        if nx == 0 || nt == 0 || m.vel_m_s.len() < nx * nt {
            continue;
        }
        let da = if nx > 1 {
            m.angles_deg[1] - m.angles_deg[0]
        } else {
            360.0
        };
        let dt = if nt > 1 {
            m.time_s[1] - m.time_s[0]
        } else {
            1e-3
        };
        // Each sample fills the cell that starts at it, so that the
        // circumference spans exactly −180 to 180 degrees.
        let (x0, x1) = (m.angles_deg[0], m.angles_deg[0] + nx as f64 * da);
        let (y0, y1) = (m.time_s[0] * 1e3, (m.time_s[nt - 1] + dt) * 1e3);
        let pan = panel(
            area,
            Axis::with_step(x0, x1, 90.0),
            Axis::linear(y0, y1, 10),
            Some(&m.label),
            (
                "position around the circumference (deg from the drive)",
                "time (ms)",
            ),
            false,
        )?;
        let (rows, cols) = (nt.min(style::IMAGE_CELLS.0), nx.min(style::IMAGE_CELLS.1));
        for r in 0..rows {
            let k = r * nt / rows;
            let (ta, tb) = (
                (m.time_s[0] + (r * nt / rows) as f64 * dt) * 1e3,
                (m.time_s[0] + ((r + 1) * nt / rows) as f64 * dt) * 1e3,
            );
            for c in 0..cols {
                let j = c * nx / cols;
                let (xa, xb) = (
                    x0 + (c * nx / cols) as f64 * da,
                    x0 + ((c + 1) * nx / cols) as f64 * da,
                );
                let v = m.vel_m_s[k * nx + j] * 1e3 / window;
                let a = pan.pixel((xa, ta));
                let b = pan.pixel((xb, tb));
                cell(&pan, a, b, style::diverging(v))?;
            }
        }
        last = Some(pan.rect);
    }
    // The colour bar, aligned with the last panel's plotting area.
    let Some(rect) = last else {
        return finish(&root, path);
    };
    let za = Axis::linear(-window, window, 9);
    colour_bar(
        &bar,
        rect,
        &za,
        "radial velocity (mm/s), saturated beyond",
        |t| style::diverging(2.0 * t - 1.0),
    )?;
    finish(&root, path)
}
