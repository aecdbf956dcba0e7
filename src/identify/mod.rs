//! Modal identification from measured FRFs (docs/model.md §11): poles by
//! PolyMAX over a range of model orders ([`plscf`]), a stabilisation
//! diagram and the choice of stable poles ([`stab`]), residues and shapes
//! by LSFD ([`lsfd`]), and each shape's circumferential order from the
//! response angles ([`circ`]), with doublets paired.
//!
//! Pure f64: it reads no file. Parameters are named as the binding spells
//! them (`fmin_hz`, `angles_deg`, …); a layer respells them with a
//! [`Spell`].

mod checks;
pub mod circ;
mod frf;
pub mod layout;
pub mod lsfd;
pub mod plscf;
pub mod refine;
pub mod stab;

use crate::error::{Error, Result, Spell};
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
    /// Model orders `1..=max_model_order`; `None`: automatic, from
    /// [`AUTO_START`] doubled until the modes chosen stop changing (at
    /// most [`AUTO_MAX`], and [`AUTO_SIZE`] poles per order).
    pub max_model_order: Option<usize>,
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
    /// The drive's angle, degrees: where the angles cover too little of the
    /// circle for `cos nφ, sin nφ`, shapes are projected onto the standing
    /// wave even about it, `cos n(φ − φ_d)`.
    pub drive_deg: Option<f64>,
    /// Keep out of the modal table a mode whose labelled order falls with
    /// frequency, an order folded past what the angles resolve
    /// ([`layout::mark_folds`]; default on).
    pub fold_check: bool,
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
            max_model_order: None,
            criteria: Criteria::default(),
            min_stable: None,
            poles_hz: None,
            max_circ_order: None,
            drive_deg: None,
            fold_check: true,
            doublet_window: 0.1,
            refine: true,
        }
    }
}

/// The most model orders asked at once.
pub const MAX_MODEL_ORDER: usize = 400;

/// The automatic choice's first diagram: model orders 1 to this.
pub const AUTO_START: usize = 40;
/// The automatic choice doubles the orders up to this at most.
pub const AUTO_MAX: usize = 160;
/// ... and up to this many poles per order (model order times the smaller
/// of responses and references), which bounds the companion's size.
pub const AUTO_SIZE: usize = 480;

/// The band is widened by this (relative) on each side, where the data
/// reach, for the poles and the fit: a mode just outside it is fitted as
/// background instead of bending the modes inside.
pub const EDGE_MARGIN: f64 = 0.05;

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
    /// Its row of [`Identification::fit`]'s residues (every FRF's).
    pub fit_row: usize,
    /// Circumferential order and its quality (`None` without angles).
    pub circ: Option<circ::Label>,
    /// Where its labelled order falls with frequency: the higher orders it
    /// could be instead ([`layout::mark_folds`]); such a mode stays out of
    /// the modal table.
    pub folded: Option<Vec<usize>>,
    /// The LSFD fit's modal phase collinearity of its shape, 0 to 1 (1: a
    /// real, normal mode).
    pub mpc: f64,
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
    /// The band, Hz (the user's; the poles and the fit take the bins
    /// `bins`, the band widened by [`EDGE_MARGIN`] where the data reach).
    pub band_hz: (f64, f64),
    /// The fitted band, Hz.
    pub fit_hz: (f64, f64),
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
    /// projection used); 0 without angles.
    pub circ_max: usize,
    /// The projection, when there are angles.
    pub basis: Option<circ::Basis>,
    /// Model orders of the diagram (`orders.len()`), and whether the
    /// automatic choice settled (`None`: orders as asked).
    pub converged: Option<bool>,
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
            .map(|m| match &m.circ {
                None => Some("no angles"),
                Some(_) if m.folded.is_some() => {
                    Some("its order falls with frequency: folded past what the angles resolve")
                }
                Some(c) if c.share < TABLE_SHARE_MIN => Some("order share below 0.5"),
                Some(_) => None,
            })
            .collect();
        let order = |r: usize| self.modes[r].circ.as_ref().map_or(0, |c| c.order);
        let share = |r: usize| self.modes[r].circ.as_ref().map_or(0.0, |c| c.share);
        let mut orders: Vec<usize> = (0..self.modes.len()).map(order).collect();
        orders.sort_unstable();
        orders.dedup();
        for n in orders {
            let mut idx: Vec<usize> = (0..self.modes.len())
                .filter(|&r| order(r) == n && out[r].is_none())
                .collect();
            idx.sort_by(|&a, &b| share(b).total_cmp(&share(a)));
            for &r in idx.iter().skip(2) {
                out[r] = Some("a third mode of its order");
            }
        }
        out
    }
}

/// Identifies the modes of `frf`; with `angles_deg` (degrees, one per
/// response, distinct modulo 360) each is labelled by its circumferential
/// order. `spell` names parameters for messages.
///
/// Data of any scale give the result they give at unit scale: FRFs whose
/// largest magnitude lies outside `2^±200` (where sums of their squares
/// underflow or overflow) are divided by a power of two near it first, and
/// the residues and synthesised FRFs multiplied back (both exactly).
pub fn identify(
    frf: &FrfSet,
    angles_deg: Option<&[f64]>,
    opts: &Options,
    spell: Spell,
) -> Result<Identification> {
    identify_watched(frf, angles_deg, opts, spell, &|_| {})
}

/// [`identify`], telling `progress` what it is doing (a line for a
/// terminal's spinner: the model order being solved, the refinement, the
/// fit).
pub fn identify_watched(
    frf: &FrfSet,
    angles_deg: Option<&[f64]>,
    opts: &Options,
    spell: Spell,
    progress: &dyn Fn(&str),
) -> Result<Identification> {
    use crate::modal::{scale_pow2, square_scale_exp};
    let k = square_scale_exp(frf.data.iter().fold(0.0, |a, v| a.max(v.norm())));
    if k == 0 {
        return identify_unit(frf, angles_deg, opts, spell, progress);
    }
    let unit = FrfSet {
        freqs_hz: frf.freqs_hz.clone(),
        n_resp: frf.n_resp,
        n_ref: frf.n_ref,
        data: frf.data.iter().map(|&v| scale_pow2(v, k)).collect(),
    };
    let mut id = identify_unit(&unit, angles_deg, opts, spell, progress)?;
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

/// The stabilisation diagram and the automatic choice from it: orders as
/// asked, or from [`AUTO_START`] doubled until the choice stops changing.
struct Diagram {
    orders: Vec<Vec<plscf::Pole>>,
    classes: Vec<Vec<Class>>,
    min_stable: usize,
    auto: Vec<stab::Chosen>,
    converged: Option<bool>,
}

fn diagram(
    frf: &FrfSet,
    band: plscf::Band,
    checked: &checks::Checked,
    opts: &Options,
    progress: &dyn Fn(&str),
) -> Result<Diagram> {
    let c = &opts.criteria;
    let size = frf.n_resp.min(frf.n_ref);
    let cap = match opts.max_model_order {
        Some(p) => p,
        None => AUTO_MAX
            .min(checked.order_cap)
            .min((AUTO_SIZE / size).max(checked.first_order)),
    };
    progress(&format!(
        "PolyMAX: sums over {} bins of {} FRFs",
        band.hi - band.lo,
        frf.n_resp * frf.n_ref
    ));
    let fit = plscf::Plscf::new(frf, band, cap)?;
    let f_of = |orders: &[Vec<plscf::Pole>], ch: &stab::Chosen| {
        stab::freq_loss(orders[ch.order - 1][ch.index].s).0
    };
    let mut orders: Vec<Vec<plscf::Pole>> = Vec::new();
    let mut p = checked.first_order;
    let mut last: Option<Vec<f64>> = None;
    loop {
        while orders.len() < p {
            progress(&format!(
                "PolyMAX: model order {} of {p}{}",
                orders.len() + 1,
                if opts.max_model_order.is_none() {
                    " (doubled until the choice settles)"
                } else {
                    ""
                }
            ));
            orders.push(fit.order(orders.len() + 1)?);
        }
        let classes = stab::classify(&orders, c);
        let min_stable = opts.min_stable.unwrap_or(p.div_ceil(4));
        let auto = stab::select(&orders, &classes, c, min_stable);
        let freqs: Vec<f64> = auto.iter().map(|ch| f_of(&orders, ch)).collect();
        let settled = last.as_ref().map(|prev| {
            prev.len() == freqs.len()
                && prev
                    .iter()
                    .zip(&freqs)
                    .all(|(a, b)| (a - b).abs() <= c.freq_rel * b)
        });
        let done = opts.max_model_order.is_some() || settled == Some(true) || p >= cap;
        if done {
            let converged = match opts.max_model_order {
                Some(_) => None,
                None => Some(settled == Some(true)),
            };
            return Ok(Diagram {
                orders,
                classes,
                min_stable,
                auto,
                converged,
            });
        }
        last = Some(freqs);
        p = (2 * p).min(cap);
    }
}

/// [`identify`] of FRFs of ordinary scale.
fn identify_unit(
    frf: &FrfSet,
    angles_deg: Option<&[f64]>,
    opts: &Options,
    spell: Spell,
    progress: &dyn Fn(&str),
) -> Result<Identification> {
    let checked = checks::check(frf, angles_deg, opts, spell)?;
    let layout = match angles_deg {
        Some(a) => Some(layout::Layout::new(
            a,
            opts.max_circ_order,
            opts.drive_deg,
            spell,
        )?),
        None => None,
    };
    let c = &opts.criteria;
    let freqs = &frf.freqs_hz;
    let (lo, hi) = (checked.fit_lo, checked.fit_hi);
    let nb = hi - lo;

    // What PolyMAX and LSFD allocate: the band's data (scaled copy), the
    // lag sums, the LSFD basis with its SVD (at most m·P/2 modes, real
    // coefficients giving poles in pairs).
    let p_top = opts.max_model_order.unwrap_or(AUTO_MAX);
    let (nb_, l_, m_, p_) = (
        nb as u128,
        frf.n_resp as u128,
        frf.n_ref as u128,
        p_top as u128,
    );
    let small = l_.min(m_);
    let modes_max = small * p_ / 2 + 2;
    let bytes = 16 * l_ * m_ * nb_
        + 8 * (2 * p_ + 1) * (1 + l_ * m_ + l_ * m_ * small)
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
    let (u_lo, u_hi) = (freqs[checked.lo], freqs[checked.hi - 1]);
    let in_band = |f: f64| f >= u_lo && f <= u_hi;
    let Diagram {
        orders,
        classes,
        min_stable,
        auto,
        converged,
    } = diagram(frf, band, &checked, opts, progress)?;
    let p_used = orders.len();
    let f_of = |c: &stab::Chosen| stab::freq_loss(orders[c.order - 1][c.index].s).0;
    let (chosen, choice) = match &opts.poles_hz {
        Some(p) => {
            let ch = stab::nearest(&orders, &classes, p, POLE_WINDOW, c).map_err(|f| {
                Error::Identification(format!(
                    "no pole within {} % of {f} Hz at any model order up to {p_used}",
                    POLE_WINDOW * 100.0,
                ))
            })?;
            (ch, format!("the poles nearest to {} Hz", join(p)))
        }
        None => {
            let ch: Vec<stab::Chosen> = auto.iter().copied().filter(|c| in_band(f_of(c))).collect();
            let auto_word = match converged {
                Some(true) => format!("automatic (model orders 1 to {p_used}, doubled from {} until the modes chosen stopped changing)", checked.first_order),
                Some(false) => format!("automatic (model orders 1 to {p_used}: the modes chosen still changed at the last doubling)"),
                None => "automatic".to_string(),
            };
            (
                ch,
                format!(
                    "{auto_word}: poles stable at {min_stable} or more of model orders 1 to {p_used}",
                ),
            )
        }
    };
    if chosen.is_empty() {
        return Err(Error::Identification(format!(
            "no pole is stable at {} or more of model orders 1 to {} in {}–{} Hz: the FRFs show no resonance there the model can stand behind (noise, or no mode in the band); widen the band, raise {}, or give {}",
            min_stable,
            p_used,
            u_lo,
            u_hi,
            spell("max_model_order"),
            spell("poles_hz")
        )));
    }
    // The automatic choice's other modes (with the user's poles, those
    // left out; always, those in the margins beyond the band) join the
    // refinement and LSFD as background, so that they do not pull the
    // reported ones, and are not reported.
    let mut chosen: Vec<(stab::Chosen, bool)> = chosen.into_iter().map(|c| (c, true)).collect();
    for b in auto {
        let fb = f_of(&b);
        if chosen
            .iter()
            .all(|(u, _)| (f_of(u) - fb).abs() > c.freq_rel * fb)
        {
            chosen.push((b, false));
        }
    }
    chosen.sort_by(|a, b| f_of(&a.0).total_cmp(&f_of(&b.0)));
    chosen.dedup_by(|a, b| a.0.order == b.0.order && a.0.index == b.0.index);
    let reported: Vec<bool> = chosen.iter().map(|c| c.1).collect();
    let chosen: Vec<stab::Chosen> = chosen.into_iter().map(|c| c.0).collect();
    let start: Vec<Complex64> = chosen
        .iter()
        .map(|c| {
            let s = orders[c.order - 1][c.index].s;
            -(s * s)
        })
        .collect();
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
        progress(&format!(
            "refining {} poles by output error over {} FRFs",
            start.len(),
            frf.n_resp * frf.n_ref
        ));
        refine::refine(frf, lo, hi, &start)?
    } else {
        (start, 0)
    };
    let background = reported.iter().filter(|r| !**r).count();
    let choice = if background > 0 {
        format!("{choice}, with {background} other stable mode(s) (left out, or in the margins of the band) fitted as background, not reported")
    } else {
        choice
    };
    let choice = if opts.refine {
        format!("{choice}; refined by output error ({iterations} iterations)")
    } else {
        choice
    };
    progress("residues by LSFD");
    let fit = lsfd::fit(frf, lo, hi, &lambdas)?;
    let mut modes = Vec::with_capacity(chosen.len());
    for (r, ch) in chosen.iter().enumerate() {
        let lambda = lambdas[r];
        let (freq_hz, loss_factor) = crate::model::freq_and_loss(lambda);
        // A refined pole that left the band is background too.
        if !reported[r] || (opts.poles_hz.is_none() && !in_band(freq_hz)) {
            continue;
        }
        // s = i√Λ: the stable pole of positive frequency.
        let s = Complex64::I * lambda.sqrt();
        let shape = dominant_shape(&fit.residues[r], frf.n_resp, frf.n_ref);
        modes.push(Mode {
            s,
            lambda,
            freq_hz,
            loss_factor,
            viscous_freq_hz: s.norm() / (2.0 * std::f64::consts::PI),
            damping_ratio: -s.re / s.norm(),
            circ: layout.as_ref().map(|l| l.projector.label(&shape)),
            folded: None,
            mpc: mpc(&shape),
            shape,
            fit_row: r,
            stable_orders: ch.stable_count,
            from_order: ch.order,
            doublet: None,
        });
    }
    let mut notes = Vec::new();
    if let Some(l) = &layout {
        notes.push(l.note.clone());
    }
    if converged == Some(false) {
        notes.push(format!(
            "the automatic choice of model orders had not settled at {p_used} (its limit here): the modes chosen changed at the last doubling; compare the stabilisation diagram, or give {} (and {})",
            spell("max_model_order"),
            spell("poles_hz")
        ));
    }
    if let (Some(l), true) = (&layout, opts.fold_check) {
        notes.extend(layout::mark_folds(
            &mut modes,
            &l.projector,
            opts.doublet_window,
        ));
    }
    let doublets = pair_doublets(&mut modes, opts.doublet_window);
    let labelled = |m: &Mode| m.circ.as_ref().is_some_and(|c| c.order > 0);
    let single: Vec<String> = modes
        .iter()
        .enumerate()
        .filter(|(_, m)| m.doublet.is_none() && labelled(m))
        .map(|(r, _)| (r + 1).to_string())
        .collect();
    if frf.n_ref == 1 && !single.is_empty() {
        notes.push(format!(
            "one reference: a doublet split by less than about a tenth of its loss factor (a fifth of its half-power bandwidth) cannot be resolved and shows as one pole; modes {} are single poles and each may hide an unresolved doublet (more references or less noise resolve it)",
            single.join(", ")
        ));
    }
    for (r, m) in modes.iter().enumerate() {
        let Some(circ) = m.circ.as_ref().filter(|c| c.order > 0) else {
            continue;
        };
        if m.doublet.is_none() && circ.ellipticity > UNRESOLVED_ELLIPTICITY {
            notes.push(format!(
                "mode {} ({:.2} Hz, order {}): its shape is a travelling mixture (ellipticity {:.2}), the mark of a doublet split too little to resolve here; more references or less noise would separate it",
                r + 1,
                m.freq_hz,
                circ.order,
                circ.ellipticity
            ));
        }
    }
    for (r, m) in modes.iter().enumerate() {
        let mut numbers = vec![
            m.freq_hz,
            m.loss_factor,
            m.viscous_freq_hz,
            m.damping_ratio,
            m.mpc,
        ];
        if let Some(c) = &m.circ {
            numbers.extend([c.share, c.ellipticity, c.orientation_deg]);
            numbers.extend(&c.shares);
        }
        if !numbers.iter().all(|v| v.is_finite()) || !m.shape.iter().all(|v| v.is_finite()) {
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
        band_hz: (u_lo, u_hi),
        fit_hz: (band.f_lo, band.f_hi),
        orders,
        classes,
        modes,
        doublets,
        fit,
        circ_max: layout.as_ref().map_or(0, |l| l.projector.n_max()),
        basis: layout.as_ref().map(|l| l.projector.basis()),
        converged,
        choice,
        notes,
    })
}

/// Modal phase collinearity of a shape, 0 to 1: `((λ₁ − λ₂)/(λ₁ + λ₂))²`
/// of the 2 × 2 covariance of its real and imaginary parts (1 when every
/// entry shares one phase, a real mode).
pub fn mpc(shape: &[Complex64]) -> f64 {
    let (sxx, syy, sxy) = shape.iter().fold((0.0, 0.0, 0.0), |(a, b, c), v| {
        (a + v.re * v.re, b + v.im * v.im, c + v.re * v.im)
    });
    let tr = sxx + syy;
    if !(tr > 0.0) {
        return 0.0;
    }
    let disc = ((sxx - syy).powi(2) + 4.0 * sxy * sxy).sqrt();
    (disc / tr).powi(2)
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
            let (Some(ca), Some(cb)) = (&modes[a].circ, &modes[b].circ) else {
                continue;
            };
            if modes[a].folded.is_some() || modes[b].folded.is_some() {
                continue;
            }
            if ca.order == 0 || ca.order != cb.order {
                continue;
            }
            let (ma, mb) = (&modes[a], &modes[b]);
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
        let (Some(ca), Some(cb)) = (&modes[a].circ, &modes[b].circ) else {
            continue;
        };
        let n = ca.order as f64;
        let d = (ca.orientation_deg - cb.orientation_deg).to_radians();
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
