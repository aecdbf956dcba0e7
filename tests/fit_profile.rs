//! Model updating, honest intervals: profile-likelihood coverage on seeded
//! synthetic tables, the sandwich covariance on the estimated-noise path
//! with unequal weights, the identifiability rule on parameters that are
//! truly unidentifiable or pushed to a bound, and intervals and verdicts
//! against independent closed forms (the inextensional ring of
//! docs/model.md §3 and the plate's `Λ_mn` of §2), not against the code's
//! own eigenpairs.

use crate::common::rng;
use crate::fit::{normal, quiet, ring_frf, ring_table, row};
use num_complex::Complex64 as C;
use std::f64::consts::PI;
use tiresweep::fit::{
    self, FitResult, FitSpec, FrfTarget, Limit, ModalTarget, Noise, Scale, Verdict,
};
use tiresweep::io::measured::MeasuredMode;
use tiresweep::model::freq_and_loss;
use tiresweep::model::plate::{Basis, PlateParams, PlatePoint};
use tiresweep::model::ring::{PressureForm, RingParams, RingPoints};
use tiresweep::problem::{Model, Order, PlateProblem, RingProblem};

fn ring_model(params: RingParams) -> Model {
    Model::Ring(RingProblem {
        rotation: tiresweep::model::rolling::Rotation::REST,
        params,
        form: PressureForm::Prestress,
        n_max: Order::Exact,
        points: RingPoints {
            drive_rad: 1.5 * PI,
            resp_rad: 1.5 * PI,
        },
    })
}

fn plate_model(params: PlateParams) -> Model {
    let c = PlatePoint {
        x_m: 0.0,
        y_m: 0.5 * params.ly_m,
    };
    Model::Plate(PlateProblem {
        rotation: tiresweep::model::rolling::Rotation::REST,
        params,
        m_max: Order::Exact,
        n_max: 40,
        n_tol: None,
        basis: Basis::Full,
        drive: c,
        resp: c,
    })
}

fn table(modes: Vec<MeasuredMode>, what: &str) -> ModalTarget {
    ModalTarget {
        modes,
        source: what.into(),
    }
}

/// The fit-scale value of a model's parameter.
fn q_of(model: &Model, key: &str, scale: Scale) -> f64 {
    let v = fit::space::get(model, key);
    match scale {
        Scale::Log => v.ln(),
        Scale::Linear => v,
    }
}

// ------------------------------------------------------------ coverage

/// Seeded draws of the coverage tests: with 200 draws the binomial
/// standard deviation of a 95 % coverage is 1.5 %, so the band accepted,
/// 0.90 to 0.99, is more than three of them on either side; a nonlinear
/// model with 7 degrees of freedom need not be exact, and the band says how
/// far it may be off.
const DRAWS: u64 = 200;
const COVERAGE: (f64, f64) = (0.90, 0.99);

/// Profile intervals of a seven-mode ring table cover the true parameters
/// 95 % of the time, on the default path (noise estimated from the
/// residuals, F threshold) with the noise 1.5 times the stated scales, and
/// with known noise (χ² threshold).
#[test]
fn profile_intervals_cover_the_truth() {
    let mut truth_p = RingParams::reference();
    truth_p.eta_p0 = 0.04;
    truth_p.eta_ktheta = 0.05;
    let truth = ring_model(truth_p);
    let keys = fit::default_free(&truth, false);
    for (known, factor, seed0) in [(false, 1.5, 3000), (true, 1.0, 4000)] {
        let noise = Noise {
            freq_rel: 0.003,
            loss_abs: 0.002,
            known,
            ..Noise::default()
        };
        let mut covered = vec![0usize; keys.len()];
        let mut wald = vec![0usize; keys.len()];
        let mut c_sum = 0.0;
        for seed in 0..DRAWS {
            let mut g = rng(seed0 + seed);
            let t = ring_table(
                &truth_p,
                PressureForm::Prestress,
                factor * noise.freq_rel,
                factor * noise.loss_abs,
                &mut g,
            );
            let mut spec = FitSpec::new(truth, Some(t), None);
            spec.noise = noise;
            spec.starts = Some(4);
            let r = fit::fit(&spec, &quiet).unwrap();
            assert!(r.profiled, "a modal table alone is profiled by default");
            c_sum += r.noise_factor;
            for (k, p) in r.params.iter().enumerate() {
                let v = fit::space::get(&truth, p.info.key);
                let [lo, hi] = p.profile.as_ref().unwrap().interval();
                if lo <= v && v <= hi {
                    covered[k] += 1;
                }
                if p.ci95[0] <= v && v <= p.ci95[1] {
                    wald[k] += 1;
                }
            }
        }
        let mean_c = c_sum / DRAWS as f64;
        eprintln!("known noise {known}: mean noise factor {mean_c:.3} (true {factor})");
        for (k, key) in keys.iter().enumerate() {
            let c = covered[k] as f64 / DRAWS as f64;
            let w = wald[k] as f64 / DRAWS as f64;
            eprintln!("  {key:<12} profile coverage {c:.3}, Wald {w:.3}");
            assert!(
                (COVERAGE.0..=COVERAGE.1).contains(&c),
                "{key}: the 95 % profile interval covered the truth in {c:.3} of {DRAWS} draws (known noise {known})"
            );
        }
        if !known {
            // E[ĉ] is a little below the true factor (E[√χ²/ν] < 1); within
            // 10 % at 7 degrees of freedom (the bias is about 3.5 %).
            assert!(
                (mean_c / factor - 1.0).abs() < 0.10,
                "the estimated noise factor averages {mean_c:.3}, the truth is {factor}"
            );
        }
    }
}

// ------------------------------------------------------------ sandwich

/// On the estimated-noise path with unequal weights (an FRF on linearly
/// spaced bins: each bin weighs its width on a log axis, so the weights
/// fall as 1/f and span a factor 6.7), the spread of 200 seeded fits
/// matches the reported standard errors, which the sandwich
/// `ĉ² (JᵀJ)⁻¹ JᵀWJ (JᵀJ)⁻¹` gives, and the estimated noise factor matches
/// the noise put in. (Without the sandwich, `ĉ² (JᵀJ)⁻¹`, the reported
/// errors of this case are up to 20 % off, `eta_d`'s spread 0.81 of it,
/// and the check fails.)
#[test]
fn spread_matches_the_sandwich_on_the_estimated_noise_path() {
    let mut truth_p = RingParams::reference();
    truth_p.eta_p0 = 0.04;
    truth_p.eta_ktheta = 0.05;
    let truth = ring_model(truth_p);
    let freqs: Vec<f64> = (0..120).map(|i| 60.0 + 340.0 * i as f64 / 119.0).collect();
    let y = ring_frf(&truth_p, PressureForm::Prestress, &freqs);
    let sigma_true = 0.03;
    let noise = Noise::default(); // σ_Y = 0.05, estimated
    let keys = fit::default_free(&truth, true);
    let mut est: Vec<Vec<f64>> = vec![Vec::new(); keys.len()];
    let mut se: Vec<Vec<f64>> = vec![Vec::new(); keys.len()];
    let mut c2 = 0.0;
    let mut weights = (f64::INFINITY, 0.0f64);
    for seed in 0..DRAWS {
        let mut g = rng(5000 + seed);
        let mobility = y
            .iter()
            .map(|v| v * C::new(sigma_true * normal(&mut g), sigma_true * normal(&mut g)).exp())
            .collect();
        let target = FrfTarget {
            freqs_hz: freqs.clone(),
            mobility,
            keep: None,
            band_hz: None,
            source: "synthetic ring frf, linear bins".into(),
        };
        let mut spec = FitSpec::new(truth, None, Some(target));
        spec.noise = noise;
        spec.starts = Some(1);
        let r = fit::fit(&spec, &quiet).unwrap();
        assert!(r.noise_estimated && !r.profiled);
        let w = &r.frf.as_ref().unwrap().weights;
        weights = (
            w.iter().copied().fold(weights.0, f64::min),
            w.iter().copied().fold(weights.1, f64::max),
        );
        c2 += r.noise_factor.powi(2);
        for (k, p) in r.params.iter().enumerate() {
            est[k].push(q_of(&r.fitted, p.info.key, p.info.scale()));
            se[k].push(p.se_q);
        }
    }
    eprintln!("weights {:.3}..{:.3}", weights.0, weights.1);
    assert!(weights.1 > 5.0 * weights.0, "the weights must be unequal");
    let c2 = c2 / DRAWS as f64;
    let expected = (sigma_true / noise.frf_log).powi(2);
    eprintln!("mean c^2 {c2:.4}, expected {expected:.4}");
    assert!(
        (c2 / expected - 1.0).abs() < 0.05,
        "mean estimated c^2 {c2:.4} against {expected:.4}"
    );
    for (k, key) in keys.iter().enumerate() {
        let ratio = crate::fit::spread_ratio(key, &est[k], &se[k]);
        assert!(
            (0.85..=1.18).contains(&ratio),
            "{key}: the spread of {DRAWS} fits is {ratio:.3} times the reported standard error"
        );
    }
}

// ------------------------------------------------------------ the rule

/// A table of one transverse order cannot tell `s`, `T_y` and `B_y` apart
/// (they appear only in `s + T_y k_1² + B_y k_1⁴`): holding one, the others
/// make up for it to a bound, so the profile is limited by bounds, not by
/// the data, and each is "not identified"; the combination is named. The
/// same three with three transverse orders are identified.
#[test]
fn a_truly_unidentifiable_parameter_is_not_identified() {
    let truth_p = PlateParams::reference();
    let truth = plate_model(truth_p);
    let noise = Noise {
        freq_rel: 0.003,
        loss_abs: 0.002,
        known: true,
        ..Noise::default()
    };
    for (ns, expect) in [(&[1usize][..], false), (&[1, 2, 3][..], true)] {
        let mut g = rng(41);
        let t =
            crate::fit::plate_table(&truth_p, 0..=8, ns, noise.freq_rel, noise.loss_abs, &mut g);
        let mut spec = FitSpec::new(truth, Some(t), None);
        spec.noise = noise;
        let r = fit::fit(&spec, &quiet).unwrap();
        eprintln!("{}", fit::report::text(&spec, &r));
        for k in ["s_n_m3", "ty_n_m", "by_nm"] {
            let p = r.param(k).unwrap();
            let pr = p.profile.as_ref().unwrap();
            if expect {
                assert_eq!(p.verdict, Verdict::Identified, "{k}: {}", p.reason);
            } else {
                assert_eq!(p.verdict, Verdict::NotIdentified, "{k}: {}", p.reason);
                assert!(
                    !(pr.lower.by_data() && pr.upper.by_data()),
                    "{k}: a side must be limited by a bound only"
                );
            }
        }
        if !expect {
            assert!(
                r.combinations
                    .iter()
                    .any(|c| c.text.contains("s + T_y k_n^2 + B_y k_n^4")),
                "the pinned combination must be named"
            );
        }
    }
}

/// A loss factor whose truth is 0 ends on its bound in about half the
/// seeds; such a value is never "identified", and its profile's lower side
/// is the bound's.
#[test]
fn a_parameter_pushed_to_a_bound_is_never_identified() {
    let mut truth_p = RingParams::reference();
    truth_p.eta_ktheta = 0.0;
    truth_p.eta_p0 = 0.04;
    let truth = ring_model(truth_p);
    let mut at_bound = 0;
    for seed in 0..20 {
        let mut g = rng(600 + seed);
        let t = ring_table(&truth_p, PressureForm::Prestress, 0.003, 0.002, &mut g);
        let mut spec = FitSpec::new(truth, Some(t), None);
        spec.noise = Noise {
            freq_rel: 0.003,
            loss_abs: 0.002,
            ..Noise::default()
        };
        spec.starts = Some(4);
        let r = fit::fit(&spec, &quiet).unwrap();
        for p in &r.params {
            if p.at_bound.is_some() {
                at_bound += 1;
                assert_ne!(p.verdict, Verdict::Identified, "{} on a bound", p.info.key);
                let pr = p.profile.as_ref().unwrap();
                assert!(matches!(pr.lower, Limit::Bound(_)) || matches!(pr.upper, Limit::Bound(_)));
            }
        }
        // The Wald path too (profiles off).
        spec.profile = Some(false);
        let r = fit::fit(&spec, &quiet).unwrap();
        for p in r.params.iter().filter(|p| p.at_bound.is_some()) {
            assert_ne!(
                p.verdict,
                Verdict::Identified,
                "{} on a bound (Wald)",
                p.info.key
            );
        }
    }
    assert!(
        at_bound >= 3,
        "only {at_bound} fits ended on a bound: the test tests nothing"
    );
}

// ------------------------------------------------------------ closed forms

/// One mode of a closed form: `Λ = Σ_X X* g_X / m` with `X* = X (1 + iη_X)`:
/// per stiffness key its value, loss factor and factor `g_X`.
struct ClosedMode {
    terms: Vec<(&'static str, &'static str, f64, f64, f64)>,
    mass: f64,
}

impl ClosedMode {
    fn lambda(&self) -> C {
        self.terms
            .iter()
            .map(|&(_, _, x, eta, g)| C::new(x, x * eta) * g)
            .sum::<C>()
            / self.mass
    }
}

/// The linearised covariance of the fit-scale parameters `keys` (stiffness
/// keys on `ln X`, their loss factors on `η`) for a table of `modes` with
/// known noise `σ_f` (relative) and `σ_η`, from the closed form alone:
/// `ln f = ½ ln Re Λ`, so `∂ln f/∂ln X = ½ w_X` with `w_X = X g_X / Σ Y g_Y`;
/// `η = Σ η_X w_X`, so `∂η/∂η_X = w_X` and `∂η/∂ln X = w_X (η_X − η)`.
fn closed_form_se(modes: &[ClosedMode], keys: &[&str], sf: f64, se: f64) -> Vec<f64> {
    let p = keys.len();
    let mut jt_j = nalgebra::DMatrix::<f64>::zeros(p, p);
    for m in modes {
        let re: f64 = m.terms.iter().map(|t| t.2 * t.4).sum();
        let eta: f64 = m.terms.iter().map(|t| t.2 * t.3 * t.4).sum::<f64>() / re;
        let mut rf = vec![0.0; p];
        let mut re_row = vec![0.0; p];
        for &(stiff, loss, x, eta_x, g) in &m.terms {
            let w = x * g / re;
            for (c, k) in keys.iter().enumerate() {
                if *k == stiff {
                    rf[c] = 0.5 * w / sf;
                    re_row[c] = w * (eta_x - eta) / se;
                } else if *k == loss {
                    re_row[c] = w / se;
                }
            }
        }
        for a in 0..p {
            for b in 0..p {
                jt_j[(a, b)] += rf[a] * rf[b] + re_row[a] * re_row[b];
            }
        }
    }
    let inv = jt_j.try_inverse().expect("closed-form information matrix");
    (0..p).map(|i| inv[(i, i)].sqrt()).collect()
}

/// Checks a fit of an exact closed-form table against the closed form's
/// own linearised intervals: standard errors within 2 %; profile intervals
/// within 10 % of their width of `q ± 1.96 se` (the quadratic limit: the
/// profile's own shape moves them by a few percent of the width where a
/// standard error is 10 % or more of its value, as the plate's `T_y`'s);
/// each side limited by the data where the closed form's is inside the
/// bounds; and each verdict equal to the rule applied to the closed form's
/// interval, where that interval is not within 15 % of the rule's limit.
fn check_against_closed_form(r: &FitResult, truth: &Model, modes: &[ClosedMode], noise: Noise) {
    let keys: Vec<&str> = r.params.iter().map(|p| p.info.key).collect();
    let se = closed_form_se(modes, &keys, noise.freq_rel, noise.loss_abs);
    let rule = fit::Rule::default();
    let mut decided = 0;
    for (p, se_c) in r.params.iter().zip(&se) {
        let q = q_of(truth, p.info.key, p.info.scale());
        let (lo, hi) = (q - 1.959964 * se_c, q + 1.959964 * se_c);
        eprintln!(
            "{:<12} se {:.4e} closed form {:.4e}; profile {:?}; {}: {}",
            p.info.key,
            p.se_q,
            se_c,
            p.profile.as_ref().unwrap().interval(),
            p.verdict.words(),
            p.reason
        );
        assert!(
            (p.se_q / se_c - 1.0).abs() < 0.02,
            "{}: standard error {:.4e} against the closed form's {:.4e}",
            p.info.key,
            p.se_q,
            se_c
        );
        let f = fit::space::Free::new(truth, p.info.key, p.bounds, "test").unwrap();
        let (lo_u, hi_u) = (f.from_q(lo.max(f.q_lo)), f.from_q(hi.min(f.q_hi)));
        let expected_lower = if lo < f.q_lo {
            Limit::Bound(lo_u)
        } else {
            Limit::Data(lo_u)
        };
        let expected_upper = if hi > f.q_hi {
            Limit::Bound(hi_u)
        } else {
            Limit::Data(hi_u)
        };
        let pr = p.profile.as_ref().unwrap();
        assert_eq!(
            pr.lower.by_data(),
            expected_lower.by_data(),
            "{}",
            p.info.key
        );
        assert_eq!(
            pr.upper.by_data(),
            expected_upper.by_data(),
            "{}",
            p.info.key
        );
        let [plo, phi] = pr.interval();
        let width = hi_u - lo_u;
        assert!(
            (plo - lo_u).abs() < 0.10 * width && (phi - hi_u).abs() < 0.10 * width,
            "{}: profile [{plo}, {phi}] against the closed form's [{lo_u}, {hi_u}]",
            p.info.key
        );
        let (v, _) = fit::verdict::judge(
            &rule,
            p.info.scale(),
            p.value,
            expected_lower,
            expected_upper,
        );
        let margin = match p.info.scale() {
            Scale::Log => ((hi_u / lo_u).ln() / rule.max_ratio.ln() - 1.0).abs(),
            Scale::Linear => (width / rule.max_loss_width.max(p.value.abs()) - 1.0).abs(),
        };
        if margin > 0.15 || !(expected_lower.by_data() && expected_upper.by_data()) {
            assert_eq!(p.verdict, v, "{}: {}", p.info.key, p.reason);
            decided += 1;
        }
    }
    assert!(decided >= keys.len() - 1, "too few verdicts decided");
}

/// The inextensional ring of docs/model.md §3 (prestress form):
/// `ω_n² = [D n² (n² − 1)² / a⁴ + p0 (n² − 1)² / a + k_r n² + k_θ] / (ρh (n² + 1))`
/// with complex stiffnesses, the table exact (noise-free) and the noise
/// stated as known. The fitted ring has `K = 10¹³`, where its flexural
/// modes equal the closed form. Every loss factor lies well inside its
/// bounds, so that the closed form's unbounded intervals apply (a bound
/// that holds another parameter narrows a profile, rightly).
#[test]
fn ring_intervals_and_verdicts_match_the_inextensional_closed_form() {
    let mut p = RingParams::reference();
    p.k_n_m = 1e13;
    p.eta_p0 = 0.03;
    p.eta_ktheta = 0.05;
    let a = p.a_m;
    let modes: Vec<ClosedMode> = (1..=7)
        .map(|n| {
            let n2 = (n * n) as f64;
            ClosedMode {
                terms: vec![
                    (
                        "d_nm",
                        "eta_d",
                        p.d_nm,
                        p.eta_d,
                        n2 * (n2 - 1.0).powi(2) / a.powi(4),
                    ),
                    ("p0_pa", "eta_p0", p.p0_pa, p.eta_p0, (n2 - 1.0).powi(2) / a),
                    ("kr_n_m3", "eta_kr", p.kr_n_m3, p.eta_kr, n2),
                    (
                        "ktheta_n_m3",
                        "eta_ktheta",
                        p.ktheta_n_m3,
                        p.eta_ktheta,
                        1.0,
                    ),
                ],
                mass: p.rho_h_kg_m2 * (n2 + 1.0),
            }
        })
        .collect();
    let rows = modes
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let (f, eta) = freq_and_loss(m.lambda());
            row(i + 1, 1, f, eta, i + 2)
        })
        .collect();
    let truth = ring_model(p);
    let noise = Noise {
        freq_rel: 0.005,
        loss_abs: 0.003,
        known: true,
        ..Noise::default()
    };
    let mut spec = FitSpec::new(truth, Some(table(rows, "inextensional ring")), None);
    spec.noise = noise;
    let r = fit::fit(&spec, &quiet).unwrap();
    eprintln!("{}", fit::report::text(&spec, &r));
    check_against_closed_form(&r, &truth, &modes, noise);
}

/// The plate's `Λ_mn = S_mn / ρh` of docs/model.md §2 written out here,
/// three transverse orders and m = 0..8, exact, the noise known.
#[test]
fn plate_intervals_and_verdicts_match_the_closed_form() {
    let p = PlateParams::reference();
    let mut modes = Vec::new();
    let mut rows = Vec::new();
    for n in 1..=3usize {
        for m in 0..=8usize {
            let km = 2.0 * PI * m as f64 / p.lx_m;
            let kn = PI * n as f64 / p.ly_m;
            let cm = ClosedMode {
                terms: vec![
                    ("tx_n_m", "eta_tx", p.tx_n_m, p.eta_tx, km * km),
                    ("ty_n_m", "eta_ty", p.ty_n_m, p.eta_ty, kn * kn),
                    ("bx_nm", "eta_bx", p.bx_nm, p.eta_bx, km.powi(4)),
                    (
                        "bxy_nm",
                        "eta_bxy",
                        p.bxy_nm,
                        p.eta_bxy,
                        2.0 * km * km * kn * kn,
                    ),
                    ("by_nm", "eta_by", p.by_nm, p.eta_by, kn.powi(4)),
                    ("s_n_m3", "eta_s", p.s_n_m3, p.eta_s, 1.0),
                ],
                mass: p.rho_h_kg_m2,
            };
            let (f, eta) = freq_and_loss(cm.lambda());
            rows.push(row(m, n, f, eta, rows.len() + 2));
            modes.push(cm);
        }
    }
    let truth = plate_model(p);
    let noise = Noise {
        freq_rel: 0.003,
        loss_abs: 0.002,
        known: true,
        ..Noise::default()
    };
    let mut spec = FitSpec::new(truth, Some(table(rows, "closed-form plate")), None);
    spec.noise = noise;
    let r = fit::fit(&spec, &quiet).unwrap();
    eprintln!("{}", fit::report::text(&spec, &r));
    check_against_closed_form(&r, &truth, &modes, noise);
}

// ------------------------------------------------------------ command line

/// `tiresweep fit --measured-modes TABLE ARGS --out OUT -q`.
fn fit_cli(table: &str, args: &[&str], out: &std::path::Path) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_tiresweep"))
        .args(["fit", "--measured-modes", table])
        .args(args)
        .args(["--out", out.to_str().unwrap(), "-q"])
        .output()
        .expect("run tiresweep")
}

/// The example table of docs/examples: the report prints the rule, both
/// kinds of interval and a verdict per parameter; fitted.toml carries them
/// in its comments; fit-profiles.png is drawn; no parameter on a bound is
/// identified (checked on the library's result for the same table). With
/// `--no-profile` the verdicts read the Wald intervals and say so; a rule
/// that cannot hold is refused naming its flag, and nothing is written.
#[test]
fn cli_report_prints_both_intervals_and_the_rule() {
    let table = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/examples/modal-table.csv");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = fit_cli(table, &["--model", "both"], &out);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(out.join("fit.txt")).unwrap();
    for needle in [
        "identifiability: a parameter is identified when its 95 % profile interval is bounded on both sides by the data",
        "Wald 95 %",
        "profile 95 %",
        "verdicts:",
    ] {
        assert!(text.contains(needle), "fit.txt lacks {needle:?}:\n{text}");
    }
    assert_eq!(
        text.matches("identifiability: ").count(),
        2,
        "one rule per model"
    );
    assert!(out.join("fit-profiles.png").exists());
    let toml = std::fs::read_to_string(out.join("fitted.toml")).unwrap();
    assert!(
        toml.contains("# ring.d_nm = ") && toml.contains("profile 95 % ["),
        "{toml}"
    );
    // Every parameter row ends with its verdict; a profile side limited by a
    // bound is never "identified".
    let rows: Vec<&str> = text
        .lines()
        .filter(|l| {
            l.ends_with("  identified")
                || l.ends_with("poorly determined")
                || l.ends_with("not identified")
        })
        .filter(|l| l.contains('['))
        .collect();
    assert_eq!(rows.len(), 7 + 12, "{text}");
    for r in &rows {
        if r.contains("(bound)") {
            assert!(r.ends_with("not identified"), "{r}");
        }
    }
    let modes = tiresweep::io::measured::load_modal_table(std::path::Path::new(table)).unwrap();
    let target = ModalTarget {
        modes,
        source: table.into(),
    };
    for model in [
        ring_model(RingParams::reference()),
        plate_model(PlateParams::reference()),
    ] {
        let r = fit::fit(&FitSpec::new(model, Some(target.clone()), None), &quiet).unwrap();
        for p in &r.params {
            if p.at_bound.is_some() {
                assert_eq!(
                    p.verdict,
                    Verdict::NotIdentified,
                    "{} on a bound",
                    p.info.key
                );
            }
        }
    }

    let wald = dir.path().join("wald");
    let o = fit_cli(table, &["--model", "ring", "--no-profile"], &wald);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(wald.join("fit.txt")).unwrap();
    assert!(
        text.contains("its 95 % Wald interval") && text.contains("profiles: not computed"),
        "{text}"
    );
    assert!(!wald.join("fit-profiles.png").exists());

    for (flag, value) in [
        ("--identified-ratio", "1"),
        ("--identified-loss-width", "0"),
    ] {
        let bad = dir.path().join("bad");
        let o = fit_cli(table, &["--model", "ring", flag, value], &bad);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains(flag), "{flag}: {err}");
        assert!(
            !bad.exists(),
            "{flag}: a refused run wrote {}",
            bad.display()
        );
    }
}
