//! The fit's texts: `fit.txt` (parameters with errors and intervals,
//! warnings, pinned-down combinations, correlations, the per-mode residual
//! table, rms and max errors, runs and time) and `fitted.toml` (a parameter
//! file with the fitted values, its target, cost and free set in comments).

use super::{FitResult, FitSpec, Scale};
use crate::error::{self, Result};
use crate::io::measured::Doublet;
use crate::params::Config;
use crate::problem::Model;
use std::fmt::Write as _;

/// A number for the report: 5 significant digits.
fn g(x: f64) -> String {
    if !x.is_finite() {
        return if x.is_nan() { "-".into() } else { "inf".into() };
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if (1e-3..1e5).contains(&a) {
        let digits = (4 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{x:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{x:.4e}");
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => s,
        }
    }
}

/// A standard error for the report: `inf` where `scale` (the error on
/// the fit scale, or the relative error) says the data do not see it.
fn g_se(se: f64, scale: f64) -> String {
    if scale > 1e6 || !scale.is_finite() {
        "inf".into()
    } else {
        g(se)
    }
}

/// A profile interval, a side limited by a parameter bound marked.
fn profile_interval(p: &super::Profile) -> String {
    let end = |l: super::Limit| match l {
        super::Limit::Data(v) => g(v),
        super::Limit::Bound(v) => format!("{} (bound)", g(v)),
    };
    format!("[{}, {}]", end(p.lower), end(p.upper))
}

/// The profiles' thresholds: one number with equal weights, else a range.
fn threshold_words(r: &FitResult) -> String {
    let th: Vec<f64> = r
        .params
        .iter()
        .filter_map(|p| p.profile.as_ref().map(|x| x.threshold))
        .collect();
    let lo = th.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = th.iter().copied().fold(0.0, f64::max);
    if th.is_empty() {
        "-".into()
    } else if hi - lo <= 1e-6 * hi {
        g(hi)
    } else {
        format!(
            "{}..{} by parameter (unequal weights: each threshold carries the sandwich covariance's ratio to (J^T J)^-1)",
            g(lo),
            g(hi)
        )
    }
}

/// The targets of a spec in words.
pub fn target_words(spec: &FitSpec) -> Vec<String> {
    let mut out = Vec::new();
    if let Some(m) = &spec.modal {
        out.push(format!(
            "modal table {} ({} modes), weight {}",
            m.source,
            m.modes.len(),
            spec.weights.modes
        ));
    }
    if let Some(f) = &spec.frf {
        let band = match f.band_hz {
            Some((lo, hi)) => format!("{}..{} Hz", error::num(lo), error::num(hi)),
            None => "every bin above 0 Hz".into(),
        };
        let points = spec
            .model
            .describe()
            .into_iter()
            .filter(|(k, _)| k == "drive" || k == "response")
            .map(|(k, v)| format!("{k} {v}"))
            .collect::<Vec<_>>()
            .join(", ");
        out.push(format!(
            "frf {}, band {band}, weight {}; {points}",
            f.source, spec.weights.frf
        ));
    }
    out
}

fn model_words(m: &Model) -> String {
    match m {
        Model::Ring(r) => format!("ring, pressure form {}", r.form.name()),
        Model::Plate(p) => format!("plate, basis {}", crate::problem::basis_words(p.basis)),
    }
}

/// `fit.txt` for one model's fit.
pub fn text(spec: &FitSpec, r: &FitResult) -> String {
    let mut t = String::new();
    let name = r.fitted.name();
    let _ = writeln!(t, "== {} ==", model_words(&r.fitted));
    for w in target_words(spec) {
        let _ = writeln!(t, "target: {w}");
    }
    let n = &r.noise;
    let _ = writeln!(
        t,
        "residuals: per mode (f - f_meas) / (f_meas sigma_f) and (eta - eta_meas) / sigma_eta, \
         sigma_f = {} %, sigma_eta = {} points; per frf bin ln(Y / Y_meas) / sigma_Y (log magnitude \
         and phase in rad), sigma_Y = {}, each bin weighted by its width on a log-frequency axis",
        g(100.0 * n.freq_rel),
        g(100.0 * n.loss_abs),
        g(n.frf_log)
    );
    if n.known {
        let _ = writeln!(
            t,
            "noise: known (the scales above are the measurement's standard deviations)"
        );
    } else if r.noise_estimated {
        let c = r.noise_factor;
        let _ = writeln!(
            t,
            "noise: estimated from the residuals, {} x the scales (frequency {} %, loss factor {} points, frf {})",
            g(c),
            g(100.0 * n.freq_rel * c),
            g(100.0 * n.loss_abs * c),
            g(n.frf_log * c)
        );
    } else {
        let _ = writeln!(
            t,
            "noise: not estimable (no degree of freedom): the scales are taken as the noise"
        );
    }
    let _ = writeln!(
        t,
        "cost (sum of squared residuals): start {}, fitted {}; {} residuals, {} free parameters, {} degrees of freedom",
        g(r.start_cost),
        g(r.cost),
        r.residuals,
        r.params.len(),
        r.dof
    );
    let converged = r.runs.iter().filter(|x| x.converged).count();
    let abandoned = r.runs.iter().filter(|x| x.abandoned).count();
    let best = &r.runs[r.best];
    let _ = writeln!(
        t,
        "runs: {} Levenberg-Marquardt starts (the given start and the best {} of {} screened low-discrepancy points, lowest screened cost first), {converged} converged, {abandoned} abandoned in another basin; best: run {}{}, {} iterations; total {} iterations; time {:.3} s",
        r.runs.len(),
        r.runs.iter().filter(|x| !x.given && !x.refined).count(),
        r.screened,
        r.best + 1,
        if r.runs[r.best].given { " (the given start)" } else { "" },
        best.iterations,
        r.runs.iter().map(|x| x.iterations).sum::<usize>(),
        r.seconds
    );
    if let Some(f) = &r.frf {
        if let Some((nmax, err)) = f.plate_truncation {
            let _ = writeln!(
                t,
                "plate frf: exact in m, transverse orders n = 1..{nmax}, estimated largest relative truncation error {} at the fitted parameters{}",
                g(err),
                f.far_orders_error.map_or(String::new(), |e| format!(
                    "; the optimiser interpolated the orders cutting on above twice the band's top, {} off the direct sum",
                    g(e)
                ))
            );
        }
    }
    let source = if r.profiled { "profile" } else { "Wald" };
    let _ = writeln!(t, "identifiability: {}", r.rule.words(source));
    if r.profiled {
        let _ = writeln!(
            t,
            "profiles: each free parameter held on a walk outwards from the optimum, the others re-fitted from the previous point's solution; \
             the 95 % interval is where the cost rises by {} ({}); {} re-fits, {:.3} s",
            threshold_words(r),
            if r.noise_estimated {
                format!("F(1, {}) at 95 % times the estimated noise factor squared", r.dof)
            } else {
                "chi-square with 1 degree of freedom at 95 %".to_string()
            },
            r.profile_fits,
            r.profile_seconds
        );
    } else {
        let _ = writeln!(
            t,
            "profiles: not computed (with an FRF each re-fit costs what a fit's iterations cost: ask with --profile); the verdicts read the Wald intervals"
        );
    }
    let _ = writeln!(
        t,
        "\nparameters (Wald 95 % intervals: {} x the standard error on the fit scale, ln for stiffnesses and the mass, the value for loss factors; profile 95 % intervals: see above):",
        g(r.t95)
    );
    let _ = writeln!(
        t,
        "{:<13} {:<8} {:>12} {:>12} {:>11} {:>8} {:>27} {:>36} {:>23}  verdict",
        "key",
        "unit",
        "start",
        "fitted",
        "std err",
        "rel err",
        "Wald 95 %",
        "profile 95 %",
        "bounds"
    );
    for p in &r.params {
        let _ = writeln!(
            t,
            "{:<13} {:<8} {:>12} {:>12} {:>11} {:>8} {:>27} {:>36} {:>23}  {}",
            p.info.key,
            p.info.unit,
            g(p.start),
            g(p.value),
            // The error itself where the data see the parameter (a value of
            // 0 makes only the relative error infinite).
            g_se(p.se, p.se_q),
            g_se(p.rel_se, p.rel_se),
            format!(
                "[{}, {}]{}",
                g(p.ci95[0]),
                g(p.ci95[1]),
                if p.ci_clipped { "*" } else { " " }
            ),
            p.profile.as_ref().map_or("-".to_string(), profile_interval),
            format!("[{}, {}]", g(p.bounds[0]), g(p.bounds[1])),
            p.verdict.words()
        );
    }
    if r.params.iter().any(|p| p.ci_clipped) {
        let _ = writeln!(t, "* Wald interval clipped to the bounds");
    }
    if r.params.iter().any(|p| p.profile.is_some()) {
        let _ = writeln!(
            t,
            "(bound): a parameter bound, not the data, limits the profile interval on that side"
        );
    }
    let _ = writeln!(t, "\nverdicts:");
    for p in &r.params {
        let _ = writeln!(
            t,
            "  {:<13} {}: {}",
            p.info.key,
            p.verdict.words(),
            p.reason
        );
    }
    let _ = writeln!(t, "\nwarnings:");
    if r.warnings.is_empty() {
        let _ = writeln!(
            t,
            "  none: every free parameter is identified by the rule above"
        );
    }
    for w in &r.warnings {
        let _ = writeln!(t, "  - {w}");
    }
    if !r.combinations.is_empty() {
        let _ = writeln!(
            t,
            "\ncombinations the data pin down where single parameters are not identified (relative standard error):"
        );
        for c in &r.combinations {
            match c.value {
                Some(v) => {
                    let _ = writeln!(t, "  {} = {}  ({} %)", c.text, g(v), g(100.0 * c.rel_se));
                }
                None => {
                    let _ = writeln!(t, "  {}  ({} %)", c.text, g(100.0 * c.rel_se));
                }
            }
        }
    }
    let _ = writeln!(t, "\ncorrelation matrix (fit scales):");
    let _ = write!(t, "{:<13}", "");
    for p in &r.params {
        let _ = write!(t, " {:>7}", p.info.key.chars().take(7).collect::<String>());
    }
    let _ = writeln!(t);
    for (i, p) in r.params.iter().enumerate() {
        let _ = write!(t, "{:<13}", p.info.key);
        for k in 0..r.params.len() {
            let _ = write!(t, " {:>7.3}", r.corr[(i, k)]);
        }
        let _ = writeln!(t);
    }
    if !r.modes.is_empty() {
        let _ = writeln!(
            t,
            "\nmodes (frequency errors in Hz and %, loss-factor errors in percentage points):"
        );
        let _ = writeln!(
            t,
            "{:>5} {:>5} {:>7} {:>10} {:>10} {:>9} {:>8} {:>9} {:>9} {:>10} {:>10}",
            "circ",
            "trans",
            "doublet",
            "f_meas Hz",
            "f_fit Hz",
            "df Hz",
            "df %",
            "eta_meas",
            "eta_fit",
            "deta pts",
            "f_start Hz"
        );
        for m in &r.modes {
            let d = match m.measured.doublet {
                Some(Doublet::Lower) => "lower",
                Some(Doublet::Upper) => "upper",
                None => "-",
            };
            let _ = writeln!(
                t,
                "{:>5} {:>5} {:>7} {:>10.2} {:>10.2} {:>9.2} {:>8.3} {:>9.4} {:>9.4} {:>10.3} {:>10.2}",
                m.measured.circ_order,
                m.measured.trans_order,
                d,
                m.measured.freq_hz,
                m.fitted.0,
                m.df_hz(),
                m.df_pct(),
                m.measured.loss_factor,
                m.fitted.1,
                m.deta_pts(),
                m.start.0
            );
        }
        let (rf, mf, re, me) = r.mode_errors();
        let (rf0, _, re0, _) = r.start_mode_errors();
        let _ = writeln!(
            t,
            "{name}: rms frequency error {:.3} % (max {:.3} %), rms loss-factor error {:.3} points (max {:.3}); at the start {:.3} % and {:.3} points",
            rf, mf, re, me, rf0, re0
        );
    }
    if let Some(f) = &r.frf {
        let e = f.errors();
        let wsum: f64 = f.weights.iter().sum();
        let rms = |k: usize| {
            (e.iter()
                .zip(&f.weights)
                .map(|(x, w)| w * if k == 0 { x.0 * x.0 } else { x.1 * x.1 })
                .sum::<f64>()
                / wsum)
                .sqrt()
        };
        let max = |k: usize| {
            e.iter()
                .map(|x| if k == 0 { x.0.abs() } else { x.1.abs() })
                .fold(0.0, f64::max)
        };
        let _ = writeln!(
            t,
            "\nfrf ({} bins): rms level error {:.3} dB (max {:.3} dB), rms phase error {:.3} deg (max {:.3} deg), rms weighted by log-frequency width",
            f.freqs_hz.len(),
            rms(0),
            max(0),
            rms(1),
            max(1)
        );
    }
    let _ = writeln!(t, "\nruns:");
    let _ = writeln!(
        t,
        "{:>4} {:>13} {:>13} {:>10} {:>9}  reason",
        "run", "start cost", "final cost", "iterations", "converged"
    );
    for (i, x) in r.runs.iter().enumerate() {
        let _ = writeln!(
            t,
            "{:>4} {:>13} {:>13} {:>10} {:>9}  {}{}",
            i + 1,
            g(x.start_cost),
            g(x.cost),
            x.iterations,
            if x.converged { "yes" } else { "no" },
            if x.given { "(the given start) " } else { "" },
            x.reason
        );
    }
    t
}

/// `fitted.toml`: `config` with each fit's parameters, loadable by
/// `--params`, the targets, costs and free sets in comments.
pub fn fitted_toml(config: &Config, fits: &[(&FitSpec, &FitResult)]) -> Result<String> {
    let mut c = config.clone();
    let mut head = String::from("# tiresweep fit: fitted parameters (load with --params).\n");
    for (spec, r) in fits {
        match r.fitted {
            Model::Ring(p) => c.ring = p.params,
            Model::Plate(p) => c.plate = p.params,
        }
        let name = r.fitted.name();
        for w in target_words(spec) {
            let _ = writeln!(head, "# {name} target: {w}");
        }
        let _ = writeln!(
            head,
            "# {name} cost (sum of squared residuals): {} (start {}), {} residuals",
            g(r.cost),
            g(r.start_cost),
            r.residuals
        );
        let free: Vec<String> = r
            .params
            .iter()
            .map(|p| format!("{} ({})", p.info.key, p.verdict.words()))
            .collect();
        let _ = writeln!(head, "# {name} free: {}", free.join(", "));
        for p in &r.params {
            let _ = writeln!(
                head,
                "# {name}.{} = {}{}: Wald 95 % [{}, {}], profile 95 % {}; {}: {}",
                p.info.key,
                g(p.value),
                if p.info.unit == "1" {
                    String::new()
                } else {
                    format!(" {}", p.info.unit)
                },
                g(p.ci95[0]),
                g(p.ci95[1]),
                p.profile
                    .as_ref()
                    .map_or("not computed".to_string(), profile_interval),
                p.verdict.words(),
                p.reason
            );
        }
        let log: Vec<&str> = r
            .params
            .iter()
            .filter(|p| p.info.scale() == Scale::Log)
            .map(|p| p.info.key)
            .collect();
        if !log.is_empty() {
            let _ = writeln!(head, "# {name} fitted on a log scale: {}", log.join(", "));
        }
    }
    let body = toml::to_string(&c)
        .map_err(|e| error::invalid("fitted parameters", "toml", &e.to_string()))?;
    Ok(format!("{head}\n{body}"))
}
