//! Mobility against frequency ([`frf`]): magnitude and phase panels, with
//! reference levels, marked cut-on frequencies, a measured curve and a
//! coherence panel; the magnitude and phase helpers the fit pictures share.

use super::axis::{finite_range, positive_range};
use super::canvas::{canvas, finish, font, title, Canvas};
use super::panel::{panel, Entry, Glyph, Look, Panel};
use super::{style, Axis, Shape};
use anyhow::Result;
use num_complex::Complex64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// One model curve of a frequency-response plot.
pub struct Series<'a> {
    /// Legend text.
    pub label: String,
    /// Colour: [`style::model`] of the model's name, so that a model keeps
    /// its colour whatever else is drawn.
    pub colour: RGBColor,
    /// Frequencies, Hz.
    pub freqs_hz: &'a [f64],
    /// Mobility, m/(N s).
    pub y: &'a [Complex64],
    /// Drawn dashed and thinner: a companion curve (the tire at rest beside
    /// the rolling one).
    pub dashed: bool,
}

/// A horizontal or frequency-dependent reference level, magnitude only,
/// drawn dashed in the colours of [`style::REFERENCES`].
pub struct Reference<'a> {
    /// Legend text.
    pub label: String,
    /// `(freq_hz, |Y| in m/(N s))` points.
    pub points: &'a [(f64, f64)],
}

/// A frequency marked by a dashed vertical line in every panel, with its
/// label written along it (a cut-on frequency).
pub struct CutOn {
    /// Frequency, Hz.
    pub freq_hz: f64,
    /// Label, e.g. `n = 2 cut-on, 407 Hz`.
    pub label: String,
}

/// A measured frequency response: drawn in black in the magnitude and phase
/// panels, as a thin line, with markers where it has at most 300 points.
pub struct Measured<'a> {
    /// Legend text (the file, the test).
    pub label: String,
    /// Frequencies, Hz.
    pub freqs_hz: &'a [f64],
    /// Mobility, m/(N s), time dependence `e^{+iωt}`.
    pub y: &'a [Complex64],
}

/// A coherence curve (0 to 1), drawn in a small third panel under the
/// phase.
pub struct Coherence<'a> {
    /// Frequencies, Hz.
    pub freqs_hz: &'a [f64],
    /// Coherence, 0 to 1.
    pub values: &'a [f64],
}

/// What [`frf`] draws. Every field but `title` and `series` may be left at
/// its default (`..Default::default()`).
#[derive(Default)]
pub struct Frf<'a> {
    /// Picture title.
    pub title: String,
    /// Model curves, magnitude and phase.
    pub series: Vec<Series<'a>>,
    /// Reference levels, magnitude panel only.
    pub refs: Vec<Reference<'a>>,
    /// Marked frequencies.
    pub cut_ons: Vec<CutOn>,
    /// Legend text of the marks (a grey dashed line); empty: not listed.
    pub cut_on_legend: String,
    /// A measured curve, black, in both panels.
    pub measured: Option<Measured<'a>>,
    /// A coherence curve: adds a third panel.
    pub coherence: Option<Coherence<'a>>,
    /// A logarithmic frequency axis (frequencies ≤ 0 are then left out).
    pub log_freq: bool,
}

/// Phase points in degrees, broken (NaN) where |Y| = 0 and at wraps.
pub(super) fn phase_points(freqs: &[f64], y: &[Complex64]) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(freqs.len());
    let mut last: Option<f64> = None;
    for (f, v) in freqs.iter().zip(y) {
        let ph = if v.norm() > 0.0 {
            v.im.atan2(v.re).to_degrees()
        } else {
            f64::NAN
        };
        if let (Some(a), true) = (last, ph.is_finite()) {
            if (ph - a).abs() > 180.0 {
                out.push((f64::NAN, f64::NAN));
            }
        }
        last = ph.is_finite().then_some(ph);
        out.push((*f, ph));
    }
    out
}

/// Magnitude (dB re 1 m/(N s)) and phase (degrees) against frequency (Hz):
/// the model curves, the reference levels (magnitude), the marked
/// frequencies, an optional measured curve (black) and an optional
/// coherence panel. Each panel has its own legend.
pub fn frf(path: &Path, p: &Frf) -> Result<()> {
    let size = if p.coherence.is_some() {
        style::FRF_COHERENCE_PX
    } else {
        style::FRF_PX
    };
    let root = canvas(path, size)?;
    let body = title(&root, &p.title, style::TITLE_PX)?;
    let (_, h) = body.dim_in_pixel();
    let (mag_area, rest) = body.split_vertically(if p.coherence.is_some() {
        h * 51 / 100
    } else {
        h * 61 / 100
    });
    let (phase_area, coh_area) = if p.coherence.is_some() {
        let (_, hr) = rest.dim_in_pixel();
        let (a, b) = rest.split_vertically(hr * 60 / 100);
        (a, Some(b))
    } else {
        (rest, None)
    };

    let all_freqs = p
        .series
        .iter()
        .flat_map(|s| s.freqs_hz.iter())
        .chain(p.measured.iter().flat_map(|m| m.freqs_hz.iter()))
        .chain(p.coherence.iter().flat_map(|c| c.freqs_hz.iter()))
        .copied();
    let fx = if p.log_freq {
        let (lo, hi) = positive_range(all_freqs).unwrap_or((1.0, 1000.0));
        Axis::log(lo, hi)
    } else {
        let (lo, hi) = finite_range(all_freqs).unwrap_or((0.0, 1.0));
        Axis::linear(lo, hi, 11)
    };
    let levels = p
        .series
        .iter()
        .flat_map(|s| s.y.iter().map(|y| db(*y)))
        .chain(p.measured.iter().flat_map(|m| m.y.iter().map(|y| db(*y))))
        .chain(
            p.refs
                .iter()
                .flat_map(|r| r.points.iter().map(|q| 20.0 * q.1.log10())),
        );
    let (lo_db, hi_db) = db_window(levels);

    // Magnitude.
    let mag = magnitude_panel(&mag_area, fx.clone(), (lo_db, hi_db))?;
    for c in &p.cut_ons {
        if mag.vline(c.freq_hz, style::MARK, (6.0, 4.0))? {
            let q = mag.pixel((c.freq_hz, lo_db));
            let st = font(style::NOTE_PX)
                .color(&style::MARK)
                .transform(FontTransform::Rotate270)
                .pos(Pos::new(HPos::Left, VPos::Top));
            mag.text(
                &c.label,
                (q.0.round() as i32 + 4, q.1.round() as i32 - 8),
                st,
                true,
            )?;
        }
    }
    let mut entries = Vec::new();
    for s in &p.series {
        let pts = magnitude_points(s.freqs_hz, s.y);
        let look = if s.dashed {
            Look::dashed(s.colour, 1, (7.0, 4.0))
        } else {
            Look::line(s.colour, style::CURVE_PX)
        };
        entries.push(mag.curve(&s.label, &pts, look)?);
    }
    // Black, with markers where there are few points.
    let measured_look = |m: &Measured| {
        let look = Look::line(style::MEASURED, 1);
        if m.freqs_hz.len() <= 300 {
            look.with_markers(Shape::Circle, 3, true)
        } else {
            look
        }
    };
    if let Some(m) = &p.measured {
        let pts = magnitude_points(m.freqs_hz, m.y);
        entries.push(mag.curve(&m.label, &pts, measured_look(m))?);
    }
    for (i, r) in p.refs.iter().enumerate() {
        let c = style::REFERENCES[i % style::REFERENCES.len()];
        let pts: Vec<(f64, f64)> = r.points.iter().map(|q| (q.0, 20.0 * q.1.log10())).collect();
        entries.push(mag.curve(&r.label, &pts, Look::dashed(c, style::CURVE_PX, (9.0, 5.0)))?);
    }
    if !p.cut_on_legend.is_empty() && !p.cut_ons.is_empty() {
        entries.push(Entry::new(
            p.cut_on_legend.clone(),
            Glyph::Dashed(style::MARK, 1),
        ));
    }
    mag.legend(&entries, &style::CORNERS)?;

    // Phase.
    let ph = phase_panel(&phase_area, fx.clone())?;
    for c in &p.cut_ons {
        ph.vline(c.freq_hz, style::MARK, (6.0, 4.0))?;
    }
    let mut entries = Vec::new();
    for s in &p.series {
        // A thin line, listed as thick as in the magnitude panel.
        let look = if s.dashed {
            Look::dashed(s.colour, 1, (7.0, 4.0))
        } else {
            Look::line(s.colour, 1).shown_as(Glyph::Line(s.colour, style::CURVE_PX))
        };
        entries.push(ph.curve(&s.label, &phase_points(s.freqs_hz, s.y), look)?);
    }
    if let Some(m) = &p.measured {
        let pts = phase_points(m.freqs_hz, m.y);
        entries.push(ph.curve(&m.label, &pts, measured_look(m))?);
    }
    ph.legend(&entries, &style::CORNERS)?;

    // Coherence.
    if let (Some(c), Some(area)) = (&p.coherence, coh_area) {
        let co = panel(
            &area,
            fx,
            Axis::with_ticks(0.0, 1.05, &[0.0, 0.5, 1.0], 0.1),
            None,
            ("frequency (Hz)", "coherence"),
            true,
        )?;
        for m in &p.cut_ons {
            co.vline(m.freq_hz, style::MARK, (6.0, 4.0))?;
        }
        co.line(
            c.freqs_hz.iter().zip(c.values).map(|(f, v)| (*f, *v)),
            style::MEASURED,
            1,
        )?;
    }
    finish(&root, path)
}

/// The magnitude panel of a mobility picture, `db_range` in dB re
/// 1 m/(N s).
pub(super) fn magnitude_panel<'b>(
    area: &Canvas<'b>,
    fx: Axis,
    db_range: (f64, f64),
) -> Result<Panel<'b>> {
    panel(
        area,
        fx,
        Axis::with_step(db_range.0, db_range.1, 10.0),
        None,
        ("frequency (Hz)", "|Y| (dB re 1 m/(N s))"),
        true,
    )
}

/// The phase panel of a mobility picture, degrees.
pub(super) fn phase_panel<'b>(area: &Canvas<'b>, fx: Axis) -> Result<Panel<'b>> {
    panel(
        area,
        fx,
        Axis::with_ticks(-180.0, 180.0, &[-180.0, -90.0, 0.0, 90.0, 180.0], 45.0),
        None,
        ("frequency (Hz)", "phase of Y (degrees)"),
        true,
    )
}

/// Magnitude points, dB re 1 m/(N s), against frequency.
pub(super) fn magnitude_points(freqs: &[f64], y: &[Complex64]) -> Vec<(f64, f64)> {
    freqs.iter().zip(y).map(|(f, y)| (*f, db(*y))).collect()
}

/// The magnitude axis of a mobility picture, dB: whole tens around the
/// finite levels, at most [`style::MAG_WINDOW_DB`] below the highest.
pub(super) fn db_window(levels: impl Iterator<Item = f64>) -> (f64, f64) {
    match finite_range(levels) {
        Some((lo, hi)) => (
            ((lo.max(hi - style::MAG_WINDOW_DB) - 2.0) / 10.0).floor() * 10.0,
            ((hi + 2.0) / 10.0).ceil() * 10.0,
        ),
        None => (-100.0, 0.0),
    }
}

/// Level in dB re 1 m/(N s) (one home: [`crate::modal::level_db`]).
pub(super) fn db(y: Complex64) -> f64 {
    crate::modal::level_db(y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plot::testing::{one_mode, out_dir, png_ok};

    #[test]
    fn degenerate_frf_draws() {
        let (_keep, dir) = out_dir();
        let f = [0.0, 1.0, 2.0, 3.0];
        let zeros = [Complex64::new(0.0, 0.0); 4];
        let nans = [Complex64::new(f64::NAN, 0.0); 4];
        let some = [
            Complex64::new(0.0, 0.0),
            Complex64::new(1e-3, 1e-3),
            Complex64::new(f64::NAN, 1.0),
            Complex64::new(-1e-3, -1e-4),
        ];
        for (name, y, log) in [
            ("zeros", &zeros, false),
            ("nan", &nans, true),
            ("some", &some, false),
        ] {
            let path = dir.join(format!("frf-{name}.png"));
            let pts = [(1.0, 1e-3), (3.0, 1e-3)];
            frf(
                &path,
                &Frf {
                    title: name.into(),
                    series: vec![Series {
                        label: "ring".into(),
                        colour: style::RING,
                        freqs_hz: &f,
                        y,
                        dashed: false,
                    }],
                    refs: vec![Reference {
                        label: "level".into(),
                        points: &pts,
                    }],
                    cut_ons: vec![CutOn {
                        freq_hz: 1.5,
                        label: "n = 2 cut-on".into(),
                    }],
                    cut_on_legend: "cut-ons".into(),
                    measured: Some(Measured {
                        label: "measured".into(),
                        freqs_hz: &f,
                        y: &some,
                    }),
                    coherence: Some(Coherence {
                        freqs_hz: &f,
                        values: &[1.0, 0.5, f64::NAN, 2.0],
                    }),
                    log_freq: log,
                },
            )
            .unwrap_or_else(|e| panic!("{name}: {e}"));
            png_ok(&path);
        }
        let path = dir.join("frf-empty.png");
        frf(&path, &Frf::default()).unwrap();
        png_ok(&path);
    }

    #[test]
    fn measured_overlays_draw() {
        let (_keep, dir) = out_dir();
        let f: Vec<f64> = (0..=1000).map(|i| i as f64 * 0.5).collect();
        let model: Vec<Complex64> = f.iter().map(|f| one_mode(*f, 150.0, 0.05)).collect();
        let fm: Vec<f64> = (1..=250).map(|i| i as f64 * 2.0).collect();
        let meas: Vec<Complex64> = fm
            .iter()
            .map(|f| one_mode(*f, 155.0, 0.06) * (1.0 + 0.05 * (f * 0.37).sin()))
            .collect();
        let coh: Vec<f64> = fm
            .iter()
            .map(|f| 0.99 - 0.5 * (-(f - 20.0).powi(2) / 400.0).exp())
            .collect();
        let path = dir.join("frf-measured.png");
        frf(
            &path,
            &Frf {
                title: "One mode against a measurement".into(),
                series: vec![Series {
                    label: "model".into(),
                    colour: style::PLATE,
                    freqs_hz: &f,
                    y: &model,
                    dashed: false,
                }],
                measured: Some(Measured {
                    label: "measured (test.uff)".into(),
                    freqs_hz: &fm,
                    y: &meas,
                }),
                coherence: Some(Coherence {
                    freqs_hz: &fm,
                    values: &coh,
                }),
                ..Default::default()
            },
        )
        .unwrap();
        png_ok(&path);
    }

    #[test]
    fn an_unwritable_picture_names_its_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir
            .path()
            .join("no-such-dir")
            .join(".mobility.png.partial-1");
        let e = frf(&path, &Frf::default()).unwrap_err().to_string();
        assert!(e.contains("cannot write picture mobility.png"), "{e}");
    }
}
