//! `tiresweep modes --loaded`: the loaded tire's natural frequencies and
//! loss factors beside the free ones, the split pairs, the check on the
//! contact determinant, and the loaded shapes over the free ones.

use super::Plan;
use crate::error;
use crate::io::{csv, Staged};
use crate::loaded::modes::{self, LoadedModes};
use crate::loaded::Loaded;
use crate::model::freq_and_loss;
use crate::plot;
use crate::problem::Model;
use anyhow::Result;
use std::fmt::Write;

/// The header of `modes-loaded.csv`.
const HEADER: &str = "model,circ_order,trans_order,branch,member,free_freq_hz,free_loss_factor,loaded_freq_hz,loaded_loss_factor,shift_hz,det_freq_hz,det_rel_diff,share,second_circ_order,second_trans_order,second_branch,second_share,continuation_circ_order,continuation_trans_order,continuation_branch,continuation_share";

/// A free mode as a label in the terminal table: `n` on the ring,
/// `m,n` on the plate, the branch where the ring has several.
fn label_words(model: &str, l: &crate::modes::FreeLabel) -> String {
    if model == "ring" {
        let b = l.branch.chars().next().unwrap_or('-');
        format!("{}{b}", l.circ_order)
    } else {
        format!("{},{}", l.circ_order, l.trans_order)
    }
}

/// Panels per model in the picture.
const PANELS: usize = 6;

/// The loaded modes of one model and its words.
struct Found {
    loaded: Loaded,
    modes: LoadedModes,
}

pub(super) fn run(plan: &Plan) -> Result<()> {
    let c = &plan.config;
    if !c.rolling.is_rest() {
        return super::modes_loaded_speed::run(plan);
    }
    let fmax = c.sweep.fmax_hz;
    let mut found = Vec::new();
    for m in [c.ring_model(), c.plate_model()] {
        let Some(l) = c.loaded_patch(m).map_err(super::flag_hint)? else {
            continue;
        };
        let t0 = std::time::Instant::now();
        let bar = super::progress_bar(0, &format!("loaded {} modes", m.name()), plan.quiet);
        let modes = modes::loaded_modes(&l, fmax, &|n, total| {
            bar.set_length(total);
            bar.inc(n);
        })
        .map_err(super::flag_hint)?;
        bar.finish_and_clear();
        if !plan.quiet {
            eprintln!(
                "loaded {}: {} free modes kept (below {} Hz, {}× fmax) and the static residual of the rest, {} loaded modes below {} Hz in {:.2} s",
                m.name(),
                modes.free.len(),
                error::num(modes.keep_hz),
                modes::KEEP_FACTOR,
                modes.loaded.len(),
                error::num(fmax),
                t0.elapsed().as_secs_f64()
            );
        }
        found.push(Found { loaded: l, modes });
    }
    let mut table = String::new();
    let mut body = String::new();
    let _ = writeln!(
        table,
        "{:<6} {:>5} {:>5} {:<11} {:<6} {:>10} {:>10} {:>9} {:>8} {:>10} {:>10} {:>6} {:>13} {:>13}",
        "model",
        "circ",
        "trans",
        "branch",
        "member",
        "free (Hz)",
        "loaded(Hz)",
        "shift(Hz)",
        "loss",
        "det (Hz)",
        "det diff",
        "share",
        "2nd (share)",
        "rank (share)"
    );
    let mut pairs_text = String::from("\nsplit pairs (the patch splits each degenerate pair into a member even and one odd about its centre):\n");
    for f in &found {
        let name = f.loaded.model.name();
        for r in crate::modes::loaded_rows(&f.modes) {
            let (df, rel) = r.det.unwrap_or((f64::NAN, 0.0));
            let _ =
                writeln!(
                table,
                "{:<6} {:>5} {:>5} {:<11} {:<6} {:>10.2} {:>10.2} {:>9.2} {:>8.4} {:>10} {:>10} {:>6.2} {:>13} {:>13}",
                name,
                r.label.circ_order,
                r.label.trans_order,
                r.label.branch,
                r.label.member,
                r.label.free_hz,
                r.loaded_hz,
                r.shift_hz(),
                r.loaded_loss,
                if df.is_nan() { "node".to_string() } else { format!("{df:.2}") },
                if df.is_nan() { "-".to_string() } else { format!("{rel:.1e}") },
                r.label.share,
                r.second.as_ref().map_or("-".to_string(), |l| format!("{} ({:.2})", label_words(name, l), l.share)),
                format!("{} ({:.2})", label_words(name, &r.continuation), r.continuation.share)
            );
            let (sc, st, sb, ss) =
                r.second
                    .as_ref()
                    .map_or((String::new(), String::new(), "", String::new()), |l| {
                        (
                            l.circ_order.to_string(),
                            l.trans_order.to_string(),
                            l.branch,
                            l.share.to_string(),
                        )
                    });
            let k = &r.continuation;
            let _ = writeln!(
                body,
                "{name},{},{},{},{},{},{},{},{},{},{},{},{},{sc},{st},{sb},{ss},{},{},{},{}",
                r.label.circ_order,
                r.label.trans_order,
                r.label.branch,
                r.label.member,
                r.label.free_hz,
                r.label.free_loss,
                r.loaded_hz,
                r.loaded_loss,
                r.shift_hz(),
                if df.is_nan() {
                    String::new()
                } else {
                    df.to_string()
                },
                if df.is_nan() {
                    String::new()
                } else {
                    rel.to_string()
                },
                r.label.share,
                k.circ_order,
                k.trans_order,
                k.branch,
                k.share
            );
        }
        for (circ, trans, branch, even, odd) in crate::modes::split_pairs(&f.modes) {
            let _ = writeln!(
                pairs_text,
                "  {name} {} = {circ}{} {branch}: even {even:.2} Hz, odd {odd:.2} Hz, split {:.2} Hz",
                if name == "ring" { "n" } else { "(m, n)" },
                if name == "ring" { String::new() } else { format!(", {trans}") },
                even - odd
            );
        }
        let (none, several) = crate::modes::unmatched(&f.modes, fmax);
        for (what, list) in [
            ("the dominant free mode of no loaded mode", none),
            (
                "the dominant free mode of more than one loaded mode",
                several,
            ),
        ] {
            if !list.is_empty() {
                let words: Vec<String> = list
                    .iter()
                    .map(|l| {
                        format!(
                            "{} {} ({:.2} Hz)",
                            label_words(name, l),
                            l.member,
                            l.free_hz
                        )
                    })
                    .collect();
                let _ = writeln!(pairs_text, "  {name}: {what}: {}", words.join(", "));
            }
        }
    }
    table.push_str(&pairs_text);
    let mut meta = vec![
        ("tiresweep".to_string(), format!("{} modes --loaded", env!("CARGO_PKG_VERSION"))),
        ("units".to_string(), "frequencies in Hz (undamped natural frequency sqrt(Re Lambda)/2pi); loss factors Im Lambda / Re Lambda, 1; shift_hz = loaded - free; det_rel_diff = |Lambda_modal - Lambda_det| / |Lambda_det|, 1; share = the free mode's share of the loaded eigenvector, 1".to_string()),
        ("labels".to_string(), "circ_order, trans_order, branch, member, free_freq_hz, free_loss_factor, shift_hz and share are those of the dominant free mode, the largest share |v_r|^2 / sum |v|^2 of the loaded eigenvector over the kept free modes (mass normalised); second_* the second-largest; continuation_* the free mode of the same rank by frequency within the block of modes the patch couples (the loaded mode it becomes as k_c grows from 0; loaded modes interlace the free ones). The dominant labels need not be one to one: a free mode up to fmax that is the dominant one of no loaded mode, or of several, is listed after the split pairs on the terminal; shift_hz is negative where the dominant free mode lies above the loaded one, and is written as it is. Split pairs are the orders whose even and odd members are each the dominant free mode of exactly one loaded mode".to_string()),
        ("method".to_string(), format!("modal coupling: eigenvalues of diag(Lambda) + Phi_C^T K' Phi_C over the free modes below {}x fmax (mass normalised, both members of each pair, even and odd about the patch centre), K' = (K_c^-1 + R_CC)^-1 with R_CC the static receptance of the modes not kept; each refined by Newton's iteration on det(H(C,C; lambda) + K_c^-1) with the model's own receptances at complex lambda (det_freq_hz); 'node' marks a free mode with a node at every cell, which keeps its pole", modes::KEEP_FACTOR)),
        ("fmax_hz".to_string(), c.sweep.fmax_hz.to_string()),
        ("params_source".to_string(), plan.params_source.clone()),
    ];
    for f in &found {
        meta.extend(
            f.loaded
                .describe()
                .into_iter()
                .map(|(k, v)| (format!("{}_{k}", f.loaded.model.name()), v)),
        );
        meta.push((
            format!("{}_kept", f.loaded.model.name()),
            format!(
                "{} free modes below {} Hz",
                f.modes.free.len(),
                error::num(f.modes.keep_hz)
            ),
        ));
    }
    let mut text = csv::metadata(&meta);
    text.push_str(HEADER);
    text.push('\n');
    text.push_str(&body);
    let mut out = Staged::new(&plan.out, "modes")?;
    out.write("modes-loaded.csv", text.as_bytes())?;
    // The free table as without --loaded.
    let rows = crate::modes::free_rows(c, c.sweep.fmax_hz);
    out.write("modes.csv", csv::modes(&meta[..2], &rows).as_bytes())?;
    let shapes: Vec<plot::LoadedShape> = found.iter().flat_map(shape_panels).collect();
    let png = out.temp_path("modes.png")?;
    plot::loaded_shapes(
        &png,
        "Loaded mode shapes (solid) over the free modes they come from (dashed); the contact patch shaded; the plate along y = l_y/2 + width/4",
        &shapes,
    )?;
    super::print_stdout(&table)?;
    super::commit(out, plan.quiet)?;
    Ok(())
}

/// The first loaded modes' panels: the shape along the circumference,
/// centred on the patch.
fn shape_panels(f: &Found) -> Vec<plot::LoadedShape> {
    let l = &f.loaded;
    let m = &f.modes;
    let n_pts = 361;
    type Axis = (f64, f64, f64, &'static str, fn(f64) -> f64);
    let (period, ly, y, unit, to_axis): Axis = match &l.model {
        Model::Ring(_) => (
            2.0 * std::f64::consts::PI,
            1.0,
            0.0,
            "angle from the patch centre (deg)",
            f64::to_degrees,
        ),
        Model::Plate(p) => (
            p.params.lx_m,
            p.params.ly_m,
            0.5 * p.params.ly_m + 0.25 * l.contact.width_m,
            "x from the patch centre (m)",
            |x| x,
        ),
    };
    let half = match &l.model {
        Model::Ring(r) => 0.5 * l.contact.length_m / r.params.a_m,
        Model::Plate(_) => 0.5 * l.contact.length_m,
    };
    let ss: Vec<f64> = (0..n_pts)
        .map(|i| m.centre - 0.5 * period + period * i as f64 / (n_pts - 1) as f64)
        .collect();
    let norm = |v: Vec<num_complex::Complex64>| -> Vec<f64> {
        let peak = v
            .iter()
            .copied()
            .fold(num_complex::Complex64::new(0.0, 0.0), |a, b| {
                if b.norm() > a.norm() {
                    b
                } else {
                    a
                }
            });
        if peak.norm() == 0.0 {
            return vec![0.0; v.len()];
        }
        let rot = peak.conj() / peak.norm();
        v.iter().map(|x| (x * rot).re / peak.norm()).collect()
    };
    m.loaded
        .iter()
        .take(PANELS)
        .map(|lm| {
            let fm = &m.free[lm.free];
            let free = norm(ss.iter().map(|&s| fm.shape(s, m.centre, y, ly)).collect());
            let loaded = norm(
                ss.iter()
                    .map(|&s| {
                        lm.vector
                            .iter()
                            .zip(&m.free)
                            .filter(|(v, _)| v.norm() > 0.0)
                            .map(|(v, g)| v * g.shape(s, m.centre, y, ly))
                            .sum()
                    })
                    .collect(),
            );
            let (ff, _) = freq_and_loss(fm.lambda);
            let (lf, _) = freq_and_loss(lm.lambda);
            let order = match l.model {
                Model::Ring(_) => format!("n = {} {}", fm.circ, fm.branch),
                Model::Plate(_) => format!("(m, n) = ({}, {})", fm.circ, fm.trans),
            };
            plot::LoadedShape {
                title: format!(
                    "{} {order} {}: {ff:.0} -> {lf:.0} Hz",
                    l.model.name(),
                    fm.member.name()
                ),
                model: l.model.name(),
                xs: ss.iter().map(|&s| to_axis(s - m.centre)).collect(),
                free,
                loaded,
                patch: (to_axis(-half), to_axis(half)),
                x_label: unit.to_string(),
            }
        })
        .collect()
}
