//! The checks of [`super::identify`]'s input, each naming the parameter
//! as the caller spells it, and the bins they leave: the band the user
//! asked for and the wider one the poles are fitted over.

use super::{circ, FrfSet, Options, AUTO_START, EDGE_MARGIN, MAX_ANGLE_DEG, MAX_MODEL_ORDER};
use crate::error::{invalid, Error, Result, Spell};

/// What the checks leave: bins and model orders.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Checked {
    /// The user's band, bins `lo..hi`.
    pub lo: usize,
    pub hi: usize,
    /// The fitted band, bins `fit_lo..fit_hi`: the user's widened by
    /// [`EDGE_MARGIN`] where the data reach, so that a mode just outside
    /// the band is fitted (as background) rather than bending the ones
    /// inside.
    pub fit_lo: usize,
    pub fit_hi: usize,
    /// The highest model order the fitted band's bins allow.
    pub order_cap: usize,
    /// Model orders of the first (or only) diagram.
    pub first_order: usize,
}

/// Checks `frf`, the angles and `opts`.
pub fn check(
    frf: &FrfSet,
    angles_deg: Option<&[f64]>,
    opts: &Options,
    spell: Spell,
) -> Result<Checked> {
    let bad = |key: &str, v: &dyn std::fmt::Display, why: &str| invalid(&spell(key), v, why);
    match angles_deg {
        Some(angles_deg) => check_angles(frf, angles_deg, opts, spell)?,
        None => {
            for (key, given) in [
                ("drive_deg", opts.drive_deg.is_some()),
                ("max_circ_order", opts.max_circ_order.is_some()),
            ] {
                if given {
                    return Err(Error::Identification(format!(
                        "{} applies to the shapes' circumferential order: give {} too",
                        spell(key),
                        spell("angles_deg")
                    )));
                }
            }
        }
    }
    let c = &opts.criteria;
    let in_unit = |key: &str, v: f64| -> Result<()> {
        if v > 0.0 && v < 1.0 {
            Ok(())
        } else {
            Err(bad(key, &v, "must be above 0 and below 1"))
        }
    };
    in_unit("freq_tol", c.freq_rel)?;
    in_unit("damp_tol", c.damp_rel)?;
    in_unit("mac_min", c.mac_min)?;
    in_unit("doublet_window", opts.doublet_window)?;
    if let Some(p) = opts.max_model_order {
        if !(2..=MAX_MODEL_ORDER).contains(&p) {
            return Err(bad(
                "max_model_order",
                &p,
                &format!("must be 2 to {MAX_MODEL_ORDER}"),
            ));
        }
    }
    let freqs = &frf.freqs_hz;
    let nf = freqs.len();
    let above = freqs.iter().filter(|&&f| f > 0.0).count();
    if above < 2 {
        return Err(Error::Identification(format!(
            "the FRFs hold {above} frequencies above 0 Hz: a band needs many"
        )));
    }
    let first = freqs.iter().copied().find(|&f| f > 0.0).unwrap_or(freqs[0]);
    let fmin = opts.fmin_hz.unwrap_or(first);
    let fmax = opts.fmax_hz.unwrap_or(freqs[nf - 1]);
    if !(fmin > 0.0 && fmin.is_finite()) {
        return Err(bad("fmin_hz", &fmin, "must be a frequency above 0 Hz"));
    }
    if opts.fmax_hz.is_none() && fmin > freqs[nf - 1] {
        return Err(bad(
            "fmin_hz",
            &fmin,
            &format!(
                "lies above the FRFs' highest frequency, {} Hz",
                freqs[nf - 1]
            ),
        ));
    }
    if !(fmax > fmin && fmax.is_finite()) {
        return Err(bad(
            "fmax_hz",
            &fmax,
            &format!("must be above fmin ({fmin} Hz)"),
        ));
    }
    if fmin > freqs[nf - 1] || fmax < freqs[0] {
        return Err(bad(
            "fmin_hz",
            &fmin,
            &format!(
                "the band {fmin}–{fmax} Hz lies outside the FRFs' {}–{} Hz",
                freqs[0],
                freqs[nf - 1]
            ),
        ));
    }
    let lo = freqs.partition_point(|&f| f < fmin);
    let hi = freqs.partition_point(|&f| f <= fmax);
    let fit_lo = freqs
        .partition_point(|&f| f < fmin / (1.0 + EDGE_MARGIN))
        .max(freqs.partition_point(|&f| f <= 0.0));
    let fit_hi = freqs.partition_point(|&f| f <= fmax * (1.0 + EDGE_MARGIN));
    let nb = fit_hi - fit_lo;
    let order_cap = (nb / 2).saturating_sub(1);
    let first_order = opts.max_model_order.unwrap_or(AUTO_START.min(order_cap));
    if opts.max_model_order.is_none() && first_order < 2 {
        return Err(bad(
            "fmin_hz",
            &fmin,
            &format!(
                "the band {fmin}–{fmax} Hz holds {} bins (with its margin, {nb}): identification needs at least 6 (model orders 1 to 2); widen the band",
                hi - lo
            ),
        ));
    }
    let need = 2 * (first_order + 1);
    if nb < need || first_order < 2 {
        return Err(bad(
            "max_model_order",
            &first_order,
            &format!(
                "needs at least {need} bins in the band; {fmin}–{fmax} Hz holds {} (with its margin, {nb}): lower the order or widen the band",
                hi - lo
            ),
        ));
    }
    let min_stable = opts.min_stable.unwrap_or(first_order.div_ceil(4));
    if min_stable == 0 || min_stable >= first_order {
        return Err(bad(
            "min_stable",
            &min_stable,
            &format!(
                "must be 1 to {} (below {} {})",
                first_order - 1,
                spell("max_model_order"),
                first_order
            ),
        ));
    }
    if let Some(p) = &opts.poles_hz {
        if p.is_empty() {
            return Err(bad("poles_hz", &"[]", "give at least one frequency"));
        }
        if let Some(f) = p.iter().find(|f| !(**f >= fmin && **f <= fmax)) {
            return Err(bad(
                "poles_hz",
                f,
                &format!("must lie in the band {fmin}–{fmax} Hz"),
            ));
        }
    }
    Ok(Checked {
        lo,
        hi,
        fit_lo,
        fit_hi,
        order_cap,
        first_order,
    })
}

/// One finite angle per response, distinct modulo 360°, a finite drive.
fn check_angles(frf: &FrfSet, angles_deg: &[f64], opts: &Options, spell: Spell) -> Result<()> {
    let bad = |key: &str, v: &dyn std::fmt::Display, why: &str| invalid(&spell(key), v, why);
    if frf.n_resp < 3 {
        return Err(Error::Identification(format!(
            "{} response FRF{}: the circumferential order needs responses at 3 or more angles (without {} the poles are identified alone)",
            frf.n_resp,
            if frf.n_resp == 1 { "" } else { "s" },
            spell("angles_deg")
        )));
    }
    if angles_deg.len() != frf.n_resp {
        return Err(bad(
            "angles_deg",
            &angles_deg.len(),
            &format!("one angle per response: {} responses", frf.n_resp),
        ));
    }
    let finite = |a: f64| a.is_finite() && a.abs() <= MAX_ANGLE_DEG;
    if let Some(a) = angles_deg.iter().find(|a| !finite(**a)) {
        return Err(bad(
            "angles_deg",
            &format!("{a:e}"),
            &format!(
                "angles must be finite numbers of degrees, at most {MAX_ANGLE_DEG:e} in magnitude"
            ),
        ));
    }
    if let Some(d) = opts.drive_deg.filter(|d| !finite(*d)) {
        return Err(bad(
            "drive_deg",
            &format!("{d:e}"),
            &format!("must be a finite number of degrees, at most {MAX_ANGLE_DEG:e} in magnitude"),
        ));
    }
    for i in 0..angles_deg.len() {
        for j in 0..i {
            let d = (angles_deg[i] - angles_deg[j]).rem_euclid(360.0);
            if d.min(360.0 - d) < 1e-6 {
                return Err(bad(
                    "angles_deg",
                    &angles_deg[i],
                    &format!(
                        "response {} repeats the angle of response {} ({}°): each response needs its own angle",
                        i + 1,
                        j + 1,
                        angles_deg[j]
                    ),
                ));
            }
        }
    }
    match opts.max_circ_order {
        Some(0) => Err(bad("max_circ_order", &0, "must be 1 or more")),
        Some(n) if n > circ::MAX_CIRC_ORDER => Err(bad(
            "max_circ_order",
            &n,
            &format!(
                "must be at most {} (the projection's cost grows as the cube of the orders)",
                circ::MAX_CIRC_ORDER
            ),
        )),
        _ => Ok(()),
    }
}
