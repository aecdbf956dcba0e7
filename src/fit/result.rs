//! What a fit returns: each fitted parameter with its intervals and
//! verdict, the modes and the FRF at the start and at the fit, the
//! combinations pinned down, the runs, and the whole result.

use super::{Noise, ParamInfo, Profile, Rule, Verdict, Weights};
use crate::io::measured::MeasuredMode;
use crate::problem::Model;
use nalgebra::DMatrix;
use num_complex::Complex64 as C;

/// Which bound a parameter ended on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bound {
    /// The lower bound.
    Lower,
    /// The upper bound.
    Upper,
}

/// One fitted parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamFit {
    /// Catalogue entry.
    pub info: &'static ParamInfo,
    /// Bounds used, in its unit.
    pub bounds: [f64; 2],
    /// Start value.
    pub start: f64,
    /// Fitted value.
    pub value: f64,
    /// Standard error on the fit scale (`ln p` or `η`).
    pub se_q: f64,
    /// Standard error in the parameter's unit (`p · se_q` on a log scale).
    pub se: f64,
    /// Relative standard error (`se_q` on a log scale, `se / |η|` else).
    pub rel_se: f64,
    /// Wald 95 % interval (`± t` standard errors on the fit scale), in its
    /// unit, clipped to the bounds.
    pub ci95: [f64; 2],
    /// The Wald interval was clipped to a bound.
    pub ci_clipped: bool,
    /// Ended on a bound.
    pub at_bound: Option<Bound>,
    /// The profile and its 95 % interval, where profiles were computed.
    pub profile: Option<Profile>,
    /// The rule's verdict ([`verdict`](super::verdict)), from the profile
    /// interval (the Wald interval where there is none).
    pub verdict: Verdict,
    /// Why, in words.
    pub reason: String,
    /// What else a reader must know: a value on a bound, a correlation
    /// beyond ±0.99.
    pub flags: Vec<String>,
}

impl ParamFit {
    /// True when the rule's verdict is "identified".
    pub fn identified(&self) -> bool {
        self.verdict == Verdict::Identified
    }
}

/// One measured mode with the model's at the start and at the fit.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeFit {
    /// The measured row.
    pub measured: MeasuredMode,
    /// Start: natural frequency (Hz) and loss factor.
    pub start: (f64, f64),
    /// Fitted: natural frequency (Hz) and loss factor.
    pub fitted: (f64, f64),
}

impl ModeFit {
    /// Fitted frequency error, Hz.
    pub fn df_hz(&self) -> f64 {
        self.fitted.0 - self.measured.freq_hz
    }
    /// Fitted frequency error, %.
    pub fn df_pct(&self) -> f64 {
        100.0 * self.df_hz() / self.measured.freq_hz
    }
    /// Fitted loss-factor error, percentage points.
    pub fn deta_pts(&self) -> f64 {
        100.0 * (self.fitted.1 - self.measured.loss_factor)
    }
}

/// The FRF of the fit.
#[derive(Debug, Clone, PartialEq)]
pub struct FrfFit {
    /// Frequencies of the kept bins, Hz.
    pub freqs_hz: Vec<f64>,
    /// Measured mobility, m/(N s).
    pub measured: Vec<C>,
    /// Model at the start.
    pub start: Vec<C>,
    /// Model at the fit.
    pub fitted: Vec<C>,
    /// Weight per bin.
    pub weights: Vec<f64>,
    /// Plate: transverse orders `1..=n` and the estimated largest relative
    /// error of that truncation at the fitted parameters.
    pub plate_truncation: Option<(usize, f64)>,
    /// Plate: the largest relative difference, at the fitted parameters,
    /// between the mobility the optimiser used (far transverse orders
    /// interpolated, [`objective::plate_frf`](super::objective::plate_frf))
    /// and every order summed at every bin (what the report and the
    /// covariance use).
    pub far_orders_error: Option<f64>,
}

impl FrfFit {
    /// Level errors `20 log10 |Y/Y_meas|` (dB) and phase errors (degrees)
    /// per bin.
    pub fn errors(&self) -> Vec<(f64, f64)> {
        self.fitted
            .iter()
            .zip(&self.measured)
            .map(|(y, m)| {
                let l = (y / m).ln();
                (20.0 * l.re / std::f64::consts::LN_10, l.im.to_degrees())
            })
            .collect()
    }
}

/// A combination of parameters the data pin down.
#[derive(Debug, Clone, PartialEq)]
pub struct Combination {
    /// In words.
    pub text: String,
    /// Its value (1 for a normalised monomial).
    pub value: Option<f64>,
    /// Relative standard error.
    pub rel_se: f64,
}

/// One LM run, for the report.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// `Σ r²` at its start.
    pub start_cost: f64,
    /// `Σ r²` at its end.
    pub cost: f64,
    /// Iterations.
    pub iterations: usize,
    /// Converged.
    pub converged: bool,
    /// LM's reason for stopping.
    pub reason: String,
    /// Abandoned in another basin (see [`solve::PRUNE`](super::solve::PRUNE)).
    pub abandoned: bool,
    /// Started from the given parameters.
    pub given: bool,
    /// A refinement from the best run with more transverse orders.
    pub refined: bool,
}

/// The result of one model's fit.
#[derive(Debug, Clone)]
pub struct FitResult {
    /// The model at the start.
    pub start: Model,
    /// The fitted model.
    pub fitted: Model,
    /// Free parameters.
    pub params: Vec<ParamFit>,
    /// Correlation matrix of the free parameters (fit scales).
    pub corr: DMatrix<f64>,
    /// Fit-scale covariance.
    pub cov: DMatrix<f64>,
    /// Warnings: every parameter not identified, and anything else a reader
    /// must know.
    pub warnings: Vec<String>,
    /// Combinations the data pin down where single parameters are not
    /// identified.
    pub combinations: Vec<Combination>,
    /// Measured modes with the model's.
    pub modes: Vec<ModeFit>,
    /// The FRF, when it was a target.
    pub frf: Option<FrfFit>,
    /// `Σ r²` at the given start.
    pub start_cost: f64,
    /// `Σ r²` at the fit.
    pub cost: f64,
    /// Number of residuals.
    pub residuals: usize,
    /// Residuals minus free parameters.
    pub dof: usize,
    /// The noise scale factor `c` (1: the scales; estimated or known).
    pub noise_factor: f64,
    /// `c` was estimated from the residuals.
    pub noise_estimated: bool,
    /// The residual scales and weights used.
    pub noise: Noise,
    /// Target weights.
    pub weights: Weights,
    /// The 95 % quantile used.
    pub t95: f64,
    /// The identifiability rule applied.
    pub rule: Rule,
    /// Profiles were computed (the verdicts read them; else the Wald
    /// intervals).
    pub profiled: bool,
    /// Re-fits of the profiles.
    pub profile_fits: usize,
    /// Wall time of the profiles, s (included in `seconds`).
    pub profile_seconds: f64,
    /// Every LM run, the given start first.
    pub runs: Vec<RunSummary>,
    /// Index of the winning run.
    pub best: usize,
    /// Points screened for starts.
    pub screened: usize,
    /// Wall time, s.
    pub seconds: f64,
}

impl FitResult {
    /// rms and max of the fitted frequency errors (%) and loss-factor errors
    /// (points): `(rms_f, max_f, rms_eta, max_eta)`.
    pub fn mode_errors(&self) -> (f64, f64, f64, f64) {
        mode_errors(&self.modes, |m| (m.df_pct(), m.deta_pts()))
    }

    /// The same at the start.
    pub fn start_mode_errors(&self) -> (f64, f64, f64, f64) {
        mode_errors(&self.modes, |m| {
            (
                100.0 * (m.start.0 - m.measured.freq_hz) / m.measured.freq_hz,
                100.0 * (m.start.1 - m.measured.loss_factor),
            )
        })
    }

    /// The free parameter `key`.
    pub fn param(&self, key: &str) -> Option<&ParamFit> {
        self.params.iter().find(|p| p.info.key == key)
    }
}

fn mode_errors(modes: &[ModeFit], e: impl Fn(&ModeFit) -> (f64, f64)) -> (f64, f64, f64, f64) {
    let n = modes.len().max(1) as f64;
    let (mut sf, mut mf, mut se, mut me) = (0.0, 0.0f64, 0.0, 0.0f64);
    for m in modes {
        let (df, de) = e(m);
        sf += df * df;
        se += de * de;
        mf = mf.max(df.abs());
        me = me.max(de.abs());
    }
    ((sf / n).sqrt(), mf, (se / n).sqrt(), me)
}
