//! Modal identification from measured FRFs (docs/model.md §11): poles by
//! PolyMAX over a range of model orders ([`plscf`]), a stabilisation
//! diagram and the choice of stable poles ([`stab`]), residues and shapes
//! by LSFD ([`lsfd`]), and each shape's circumferential order from the
//! response angles ([`circ`]), with doublets paired.
//!
//! Pure f64: it reads no file. Parameters are named as the binding spells
//! them (`fmin_hz`, `angles_deg`, …); a layer respells them with a
//! [`Spell`].

pub mod circ;
mod frf;
pub mod lsfd;
pub mod plscf;
pub mod refine;
pub mod stab;

use crate::error::{invalid, Error, Result, Spell};
pub use frf::{curve_problem, FrfSet};
use num_complex::Complex64;
pub use stab::{Class, Criteria};

/// What to identify, and how.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Lowest frequency of the band, Hz (default: the first bin above 0 Hz).
    pub fmin_hz: Option<f64>,
    /// Highest frequency, Hz (default: the last bin).
    pub fmax_hz: Option<f64>,
    /// Model orders `1..=max_model_order` (default 40).
    pub max_model_order: usize,
    /// Stability criteria.
    pub criteria: Criteria,
    /// Poles stable at this many orders or more are modes (default: a
    /// quarter of the orders, rounded up).
    pub min_stable: Option<usize>,
    /// The user's approximate frequencies, Hz, in place of the automatic
    /// choice.
    pub poles_hz: Option<Vec<f64>>,
    /// Highest circumferential order the projection uses (default: all
    /// the angles resolve).
    pub max_circ_order: Option<usize>,
    /// Two modes of one order whose frequencies differ by less than this
    /// (relative) are a doublet (default 0.1).
    pub doublet_window: f64,
    /// Refine the chosen poles by output error ([`refine`]; default on).
    pub refine: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            fmin_hz: None,
            fmax_hz: None,
            max_model_order: 40,
            criteria: Criteria::default(),
            min_stable: None,
            poles_hz: None,
            max_circ_order: None,
            doublet_window: 0.1,
            refine: true,
        }
    }
}

/// The most model orders asked at once.
pub const MAX_MODEL_ORDER: usize = 400;

/// The largest FRF magnitude taken, in the data's units: far beyond any
/// tire's mobility (about 1e-3 m/(N s)), far inside f64 once squared and
/// summed. Measured files are read against the same bound.
pub const MAX_FRF: f64 = 1e100;

/// The largest angle magnitude taken, degrees (beyond it `φ mod 360` has
/// lost its fractions of a degree).
pub const MAX_ANGLE_DEG: f64 = 1e6;

/// A user's pole near this (relative) of its frequency is taken.
pub const POLE_WINDOW: f64 = 0.05;

/// Ellipticity above which a shape is a travelling mixture: an unresolved
/// doublet, when no partner of its order was found.
pub const UNRESOLVED_ELLIPTICITY: f64 = 0.25;

/// One identified mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// Laplace pole `s`, rad/s.
    pub s: Complex64,
    /// `Λ = −s²`, rad²/s².
    pub lambda: Complex64,
    /// `√Re Λ / 2π`, Hz.
    pub freq_hz: f64,
    /// Hysteretic loss factor `Im Λ / Re Λ`.
    pub loss_factor: f64,
    /// Viscous natural frequency `|s| / 2π`, Hz.
    pub viscous_freq_hz: f64,
    /// Viscous damping ratio `−Re s / |s|`.
    pub damping_ratio: f64,
    /// Shape over the responses: the residues (1/kg) of the best-driven
    /// reference direction.
    pub shape: Vec<Complex64>,
    /// Circumferential order and its quality.
    pub circ: circ::Label,
    /// Model orders at which the pole is stable.
    pub stable_orders: usize,
    /// Model order the pole was taken from.
    pub from_order: usize,
    /// Index of the other member of its doublet.
    pub doublet: Option<usize>,
}

/// A doublet: two modes of one order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Doublet {
    /// Lower mode (index in [`Identification::modes`]).
    pub lower: usize,
    /// Upper mode.
    pub upper: usize,
    /// `(f_upper − f_lower) / f_lower`.
    pub split: f64,
    /// `|cos n(φ_0,a − φ_0,b)|`: 0 when the shapes are in quadrature.
    pub quadrature: f64,
}

/// The result.
#[derive(Debug, Clone, PartialEq)]
pub struct Identification {
    /// Bins used, `lo..hi` of the FRFs' grid.
    pub bins: (usize, usize),
    /// The band, Hz.
    pub band_hz: (f64, f64),
    /// Poles of every model order (index p − 1), the stabilisation diagram.
    pub orders: Vec<Vec<plscf::Pole>>,
    /// Their classes.
    pub classes: Vec<Vec<Class>>,
    /// Modes, by frequency.
    pub modes: Vec<Mode>,
    /// Doublets.
    pub doublets: Vec<Doublet>,
    /// The LSFD fit (with the user's poles, its residues include the
    /// automatic choice's other modes, fitted as background and not
    /// reported; `synthesised` and `error` are of the whole fit).
    pub fit: lsfd::Fit,
    /// Highest circumferential order the angles resolve (and the
    /// projection used).
    pub circ_max: usize,
    /// How the poles were chosen (for reports).
    pub choice: String,
    /// Findings the user should read: unresolved doublets, orders at the
    /// resolution limit.
    pub notes: Vec<String>,
}

/// A mode's share of its labelled order must be at least this for the
/// modal table.
pub const TABLE_SHARE_MIN: f64 = 0.5;

impl Identification {
    /// Which modes go into the modal table (what `fit --measured-modes`
    /// reads): a labelled order (share at least [`TABLE_SHARE_MIN`]), at
    /// most two modes per order (a doublet; beyond that the two of best
    /// share). One entry per mode: `None` when it goes in, else the reason
    /// it does not.
    pub fn table_rows(&self) -> Vec<Option<&'static str>> {
        let mut out: Vec<Option<&'static str>> = self
            .modes
            .iter()
            .map(|m| (m.circ.share < TABLE_SHARE_MIN).then_some("order share below 0.5"))
            .collect();
        let mut orders: Vec<usize> = self.modes.iter().map(|m| m.circ.order).collect();
        orders.sort_unstable();
        orders.dedup();
        for n in orders {
            let mut idx: Vec<usize> = (0..self.modes.len())
                .filter(|&r| self.modes[r].circ.order == n && out[r].is_none())
                .collect();
            idx.sort_by(|&a, &b| {
                self.modes[b]
                    .circ
                    .share
                    .total_cmp(&self.modes[a].circ.share)
            });
            for &r in idx.iter().skip(2) {
                out[r] = Some("a third mode of its order");
            }
        }
        out
    }
}

/// Identifies the modes of `frf` with responses at `angles_deg` (degrees,
/// one per response, distinct modulo 360). `spell` names parameters for
/// messages.
///
/// Data of any scale give the result they give at unit scale: FRFs whose
/// largest magnitude lies outside `2^±200` (where sums of their squares
/// underflow or overflow) are divided by a power of two near it first, and
/// the residues and synthesised FRFs multiplied back (both exactly).
pub fn identify(
    frf: &FrfSet,
    angles_deg: &[f64],
    opts: &Options,
    spell: Spell,
) -> Result<Identification> {
    use crate::modal::{scale_pow2, square_scale_exp};
    let k = square_scale_exp(frf.data.iter().fold(0.0, |a, v| a.max(v.norm())));
    if k == 0 {
        return identify_unit(frf, angles_deg, opts, spell);
    }
    let unit = FrfSet {
        freqs_hz: frf.freqs_hz.clone(),
        n_resp: frf.n_resp,
        n_ref: frf.n_ref,
        data: frf.data.iter().map(|&v| scale_pow2(v, k)).collect(),
    };
    let mut id = identify_unit(&unit, angles_deg, opts, spell)?;
    let back = |v: &mut Vec<Complex64>| v.iter_mut().for_each(|z| *z = scale_pow2(*z, -k));
    for m in &mut id.modes {
        back(&mut m.shape);
    }
    let f = &mut id.fit;
    f.residues
        .iter_mut()
        .chain(f.synthesised.iter_mut())
        .for_each(back);
    back(&mut f.upper);
    back(&mut f.lower);
    Ok(id)
}

/// [`identify`] of FRFs of ordinary scale.
fn identify_unit(
    frf: &FrfSet,
    angles_deg: &[f64],
    opts: &Options,
    spell: Spell,
) -> Result<Identification> {
    let bad = |key: &str, v: &dyn std::fmt::Display, why: &str| invalid(&spell(key), v, why);
    if frf.n_resp < 3 {
        return Err(Error::Identification(format!(
            "{} response FRF{}: the circumferential order needs responses at 3 or more angles",
            frf.n_resp,
            if frf.n_resp == 1 { "" } else { "s" }
        )));
    }
    if angles_deg.len() != frf.n_resp {
        return Err(bad(
            "angles_deg",
            &angles_deg.len(),
            &format!("one angle per response: {} responses", frf.n_resp),
        ));
    }
    if let Some(a) = angles_deg
        .iter()
        .find(|a| !(a.is_finite() && a.abs() <= MAX_ANGLE_DEG))
    {
        return Err(bad(
            "angles_deg",
            &format!("{a:e}"),
            &format!(
                "angles must be finite numbers of degrees, at most {MAX_ANGLE_DEG:e} in magnitude"
            ),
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
    if opts.max_model_order < 2 || opts.max_model_order > MAX_MODEL_ORDER {
        return Err(bad(
            "max_model_order",
            &opts.max_model_order,
            &format!("must be 2 to {MAX_MODEL_ORDER}"),
        ));
    }
    let min_stable = opts.min_stable.unwrap_or(opts.max_model_order.div_ceil(4));
    if min_stable == 0 || min_stable >= opts.max_model_order {
        return Err(bad(
            "min_stable",
            &min_stable,
            &format!(
                "must be 1 to {} (below {} {})",
                opts.max_model_order - 1,
                spell("max_model_order"),
                opts.max_model_order
            ),
        ));
    }
    let freqs = &frf.freqs_hz;
    let nf = freqs.len();
    if freqs.iter().filter(|&&f| f > 0.0).count() < 2 {
        return Err(Error::Identification(format!(
            "the FRFs hold {} frequencies above 0 Hz: a band needs many",
            freqs.iter().filter(|&&f| f > 0.0).count()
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
    let nb = hi - lo;
    let need = 2 * (opts.max_model_order + 1);
    if nb < need {
        return Err(bad(
            "max_model_order",
            &opts.max_model_order,
            &format!(
                "needs at least {need} bins in the band; {fmin}–{fmax} Hz holds {nb}: lower the order or widen the band"
            ),
        ));
    }
    let n_angles = angles_deg.len();
    let circ_max = match opts.max_circ_order {
        Some(n) if n > circ::resolvable(n_angles) || n == 0 => {
            return Err(bad(
                "max_circ_order",
                &n,
                &format!(
                    "{n_angles} angles resolve orders 1 to {}",
                    circ::resolvable(n_angles)
                ),
            ))
        }
        Some(n) if n > circ::MAX_CIRC_ORDER => {
            return Err(bad(
                "max_circ_order",
                &n,
                &format!(
                    "must be at most {} (the projection's cost grows as the cube of the orders)",
                    circ::MAX_CIRC_ORDER
                ),
            ))
        }
        Some(n) => n,
        None => circ::resolvable(n_angles).min(circ::MAX_CIRC_ORDER),
    };
    let angles_rad: Vec<f64> = angles_deg.iter().map(|a| a.to_radians()).collect();
    let projector = circ::Projector::new(&angles_rad, circ_max).ok_or_else(|| {
        bad(
            "angles_deg",
            &format!("{n_angles} angles"),
            &format!(
                "cannot tell orders 0 to {circ_max} apart (angles too close together); lower {}",
                spell("max_circ_order")
            ),
        )
    })?;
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

    // What PolyMAX and LSFD allocate: the band's data (scaled copy), the
    // lag sums, the LSFD basis with its SVD (at most m·P/2 modes, real
    // coefficients giving poles in pairs).
    let (nb_, l_, m_, p_) = (
        nb as u128,
        frf.n_resp as u128,
        frf.n_ref as u128,
        opts.max_model_order as u128,
    );
    let modes_max = m_ * p_ / 2 + 2;
    let bytes = 16 * l_ * m_ * nb_
        + 8 * (2 * p_ + 1) * (1 + l_ * m_ + l_ * m_ * m_)
        + 16 * 4 * nb_ * modes_max
        + 16 * 2 * nb_ * l_ * m_;
    crate::budget::check(
        "identification (the band's sums and the LSFD basis)",
        Some(bytes),
        "fmin_hz or fmax_hz or max_model_order",
    )
    .map_err(|e| e.respelled(spell))?;
    let band = plscf::Band {
        lo,
        hi,
        f_lo: freqs[lo],
        f_hi: freqs[hi - 1],
    };
    let orders = plscf::poles(frf, band, opts.max_model_order)?;
    let classes = stab::classify(&orders, c);
    let (chosen, choice) = match &opts.poles_hz {
        Some(p) => {
            let ch = stab::nearest(&orders, &classes, p, POLE_WINDOW, c).map_err(|f| {
                Error::Identification(format!(
                    "no pole within {} % of {f} Hz at any model order up to {}",
                    POLE_WINDOW * 100.0,
                    opts.max_model_order
                ))
            })?;
            (ch, format!("the poles nearest to {} Hz", join(p)))
        }
        None => {
            let ch = stab::select(&orders, &classes, c, min_stable);
            (
                ch,
                format!(
                    "automatic: poles stable at {} or more of model orders 1 to {}",
                    min_stable, opts.max_model_order
                ),
            )
        }
    };
    if chosen.is_empty() {
        return Err(Error::Identification(format!(
            "no pole is stable at {} or more of model orders 1 to {} in {}–{} Hz: the FRFs show no resonance there the model can stand behind (noise, or no mode in the band); widen the band, raise {}, or give {}",
            min_stable,
            opts.max_model_order,
            band.f_lo,
            band.f_hi,
            spell("max_model_order"),
            spell("poles_hz")
        )));
    }
    // With the user's poles, the automatic choice's other modes join the
    // refinement and LSFD as background (so that the modes the user left
    // out do not pull the ones asked for), and are not reported.
    let f_of = |c: &stab::Chosen| stab::freq_loss(orders[c.order - 1][c.index].s).0;
    let mut chosen: Vec<(stab::Chosen, bool)> = chosen.into_iter().map(|c| (c, true)).collect();
    if opts.poles_hz.is_some() {
        for b in stab::select(&orders, &classes, c, min_stable) {
            let fb = f_of(&b);
            if chosen
                .iter()
                .all(|(u, _)| (f_of(u) - fb).abs() > c.freq_rel * fb)
            {
                chosen.push((b, false));
            }
        }
    }
    chosen.sort_by(|a, b| f_of(&a.0).total_cmp(&f_of(&b.0)));
    chosen.dedup_by(|a, b| a.0.order == b.0.order && a.0.index == b.0.index);
    let reported: Vec<bool> = chosen.iter().map(|c| c.1).collect();
    let chosen: Vec<stab::Chosen> = chosen.into_iter().map(|c| c.0).collect();
    let poles: Vec<&plscf::Pole> = chosen
        .iter()
        .map(|c| &orders[c.order - 1][c.index])
        .collect();
    let start: Vec<Complex64> = poles.iter().map(|p| -(p.s * p.s)).collect();
    if opts.refine {
        // The Jacobian: two columns per mode over every FRF's band.
        let jac = 8 * 2 * nb_ * l_ * m_ * 2 * start.len() as u128;
        crate::budget::check(
            "the output-error refinement's Jacobian (refine off skips it)",
            Some(jac),
            "fmin_hz or fmax_hz",
        )
        .map_err(|e| e.respelled(spell))?;
    }
    let (lambdas, iterations) = if opts.refine {
        refine::refine(frf, lo, hi, &start)?
    } else {
        (start, 0)
    };
    let background = reported.iter().filter(|r| !**r).count();
    let choice = if background > 0 {
        format!("{choice}, with {background} other stable mode(s) of the automatic choice fitted as background, not reported")
    } else {
        choice
    };
    let choice = if opts.refine {
        format!("{choice}; refined by output error ({iterations} iterations)")
    } else {
        choice
    };
    let fit = lsfd::fit(frf, lo, hi, &lambdas)?;
    let mut modes = Vec::with_capacity(poles.len());
    for (r, ch) in chosen.iter().enumerate() {
        if !reported[r] {
            continue;
        }
        let lambda = lambdas[r];
        // s = i√Λ: the stable pole of positive frequency.
        let s = Complex64::I * lambda.sqrt();
        let (freq_hz, loss_factor) = crate::model::freq_and_loss(lambda);
        let shape = dominant_shape(&fit.residues[r], frf.n_resp, frf.n_ref);
        let label = projector.label(&shape);
        modes.push(Mode {
            s,
            lambda,
            freq_hz,
            loss_factor,
            viscous_freq_hz: s.norm() / (2.0 * std::f64::consts::PI),
            damping_ratio: -s.re / s.norm(),
            shape,
            circ: label,
            stable_orders: ch.stable_count,
            from_order: ch.order,
            doublet: None,
        });
    }
    let mut notes = vec![format!(
        "{n_angles} angles resolve circumferential orders 0 to {circ_max}{}: a mode of a higher order n shows as a lower one ({})",
        if opts.max_circ_order.is_some() { " as asked" } else { "" },
        if is_uniform(angles_deg) {
            format!("equally spaced, order n looks like |n − {n_angles}k|, k the nearest whole number to n/{n_angles}")
        } else {
            "the angles are not equally spaced: how it aliases depends on them".to_string()
        }
    )];
    let doublets = pair_doublets(&mut modes, opts.doublet_window);
    let single: Vec<String> = modes
        .iter()
        .enumerate()
        .filter(|(_, m)| m.doublet.is_none() && m.circ.order > 0)
        .map(|(r, _)| (r + 1).to_string())
        .collect();
    if frf.n_ref == 1 && !single.is_empty() {
        notes.push(format!(
            "one reference: a doublet split by less than about a tenth of its loss factor (a fifth of its half-power bandwidth) cannot be resolved and shows as one pole; modes {} are single poles and each may hide an unresolved doublet (more references or less noise resolve it)",
            single.join(", ")
        ));
    }
    for (r, m) in modes.iter().enumerate() {
        if m.doublet.is_none() && m.circ.order > 0 && m.circ.ellipticity > UNRESOLVED_ELLIPTICITY {
            notes.push(format!(
                "mode {} ({:.2} Hz, order {}): its shape is a travelling mixture (ellipticity {:.2}), the mark of a doublet split too little to resolve here; more references or less noise would separate it",
                r + 1,
                m.freq_hz,
                m.circ.order,
                m.circ.ellipticity
            ));
        }
    }
    for (r, m) in modes.iter().enumerate() {
        let numbers = [
            m.freq_hz,
            m.loss_factor,
            m.viscous_freq_hz,
            m.damping_ratio,
            m.circ.share,
            m.circ.ellipticity,
            m.circ.orientation_deg,
        ];
        if !numbers.iter().chain(&m.circ.shares).all(|v| v.is_finite())
            || !m.shape.iter().all(|v| v.is_finite())
        {
            return Err(Error::Identification(format!(
                "mode {} ({} Hz): a figure of it is not a finite number",
                r + 1,
                m.freq_hz
            )));
        }
    }
    if let Some(k) = fit.error.iter().position(|e| !e.is_finite()) {
        return Err(Error::Identification(format!(
            "the LSFD fit error of FRF {k} is not a finite number"
        )));
    }
    Ok(Identification {
        bins: (lo, hi),
        band_hz: (band.f_lo, band.f_hi),
        orders,
        classes,
        modes,
        doublets,
        fit,
        circ_max,
        choice,
        notes,
    })
}

/// Whether the angles are equally spaced around the circle (to 1e-6°).
fn is_uniform(angles_deg: &[f64]) -> bool {
    let mut a: Vec<f64> = angles_deg.iter().map(|x| x.rem_euclid(360.0)).collect();
    a.sort_by(f64::total_cmp);
    let step = 360.0 / a.len() as f64;
    a.iter()
        .enumerate()
        .all(|(k, x)| ((x - a[0]) - step * k as f64).abs() < 1e-6)
}

fn join(v: &[f64]) -> String {
    v.iter()
        .map(|f| f.to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The shape of a mode from its residues (`o * n_ref + i`): with one
/// reference the residues themselves; with several, the dominant left
/// singular vector of the l × m residue matrix, scaled by its singular
/// value.
fn dominant_shape(residues: &[Complex64], l: usize, m: usize) -> Vec<Complex64> {
    if m == 1 {
        return residues.to_vec();
    }
    let a = nalgebra::DMatrix::from_fn(l, m, |o, i| residues[o * m + i]);
    let svd = a.svd(true, false);
    match svd.u {
        Some(u) => {
            let s0 = svd.singular_values[0];
            (0..l).map(|o| u[(o, 0)] * s0).collect()
        }
        None => (0..l).map(|o| residues[o * m]).collect(),
    }
}

/// Pairs modes of one order within `window` of each other, nearest first.
fn pair_doublets(modes: &mut [Mode], window: f64) -> Vec<Doublet> {
    let mut cands: Vec<(f64, usize, usize)> = Vec::new();
    for a in 0..modes.len() {
        for b in a + 1..modes.len() {
            let (ma, mb) = (&modes[a], &modes[b]);
            if ma.circ.order == 0 || ma.circ.order != mb.circ.order {
                continue;
            }
            let split = (mb.freq_hz - ma.freq_hz).abs() / ma.freq_hz.min(mb.freq_hz);
            if split <= window {
                cands.push((split, a, b));
            }
        }
    }
    cands.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut out = Vec::new();
    for (split, a, b) in cands {
        if modes[a].doublet.is_some() || modes[b].doublet.is_some() {
            continue;
        }
        let (lower, upper) = if modes[a].freq_hz <= modes[b].freq_hz {
            (a, b)
        } else {
            (b, a)
        };
        let n = modes[a].circ.order as f64;
        let d = (modes[a].circ.orientation_deg - modes[b].circ.orientation_deg).to_radians();
        modes[a].doublet = Some(b);
        modes[b].doublet = Some(a);
        out.push(Doublet {
            lower,
            upper,
            split,
            quadrature: (n * d).cos().abs(),
        });
    }
    out.sort_by_key(|d| d.lower);
    out
}
