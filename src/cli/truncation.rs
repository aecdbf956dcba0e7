//! `tiresweep truncation`: the plate's mobility for a grid of truncations
//! (M, N) in one pass over the modes, and its error against the largest.

use super::{progress_bar, PointSweepArgs};
use crate::error;
use crate::io::{csv, Staged};
use crate::plot;
use crate::truncation::{self, CellError, Grid, OCTAVES_HZ};
use anyhow::Result;
use clap::Args;
use std::fmt::Write as _;

/// A list `a,b,c` or a logarithmic grid `START:STOP:COUNT`.
fn parse_orders(name: &str, text: &str) -> Result<Vec<usize>> {
    let bad = |why: &str| anyhow::Error::new(error::invalid(name, text, why));
    if let Some((a, rest)) = text.split_once(':') {
        let (b, n) = rest
            .split_once(':')
            .ok_or_else(|| bad("expected START:STOP:COUNT"))?;
        let (a, b, n): (f64, f64, usize) = (
            a.trim()
                .parse()
                .map_err(|_| bad("START must be an integer"))?,
            b.trim()
                .parse()
                .map_err(|_| bad("STOP must be an integer"))?,
            n.trim()
                .parse()
                .map_err(|_| bad("COUNT must be an integer"))?,
        );
        if !(a >= 0.0 && b >= a && n >= 1) {
            return Err(bad("needs 0 <= START <= STOP and COUNT >= 1"));
        }
        if n == 1 && a != b {
            return Err(bad(
                "COUNT = 1 gives one truncation, but START and STOP differ: give COUNT >= 2, or one value",
            ));
        }
        let lo = a.max(1.0);
        let mut v: Vec<usize> = (0..n)
            .map(|i| {
                if n == 1 {
                    b
                } else {
                    lo * (b / lo).powf(i as f64 / (n - 1) as f64)
                }
            })
            .map(|x| x.round() as usize)
            .collect();
        if a == 0.0 {
            v[0] = 0;
        }
        Ok(v)
    } else {
        text.split(',')
            .map(|s| {
                s.trim()
                    .parse::<usize>()
                    .map_err(|_| bad("expected non-negative integers separated by commas"))
            })
            .collect()
    }
}

/// Options of `tiresweep truncation`.
#[derive(Debug, Args)]
pub(super) struct TruncationArgs {
    #[command(flatten)]
    common: PointSweepArgs,
    /// Circumferential truncations M: a list `10,20,50` or a logarithmic
    /// grid `START:STOP:COUNT`.
    #[arg(long, default_value = "10:4000:20")]
    m: String,
    /// Transverse truncations N: a list or `START:STOP:COUNT`.
    #[arg(long, default_value = "1:200:10")]
    n: String,
}

pub(super) fn run(a: TruncationArgs, dry: bool) -> Result<()> {
    // The grid of truncations comes from --m and --n; the ring is not studied.
    let plan = a.common.plan(super::Uses {
        plate: true,
        plate_truncation: false,
        ring: false,
    })?;
    super::refuse_rolling(&plan, "truncation")?;
    let c = &plan.config;
    let grid = Grid::new(parse_orders("m", &a.m)?, parse_orders("n", &a.n)?)?;
    let big = grid.largest();
    let n_trunc = (grid.ms.len() * grid.ns.len()) as u128;
    truncation::check_budget(&grid, c.sweep.bins, "--m or --n", "--m, --n or --bins")?;
    if dry {
        return Ok(());
    }
    let g = c.grid()?;
    let freqs = g.freqs_hz();
    let omegas = g.omegas_rad_s();
    let (drive, resp) = c.plate_points();
    let mut out = Staged::new(&plan.out, "truncation")?;
    let mut backend = plan.backend.open(plan.quiet)?;
    let backend_desc = backend.describe();
    let bar = progress_bar(omegas.len() as u64, "truncation", plan.quiet);
    let t0 = std::time::Instant::now();
    let study = truncation::study(
        backend.as_mut(),
        &c.plate,
        &grid,
        c.truncation.basis,
        drive,
        resp,
        &omegas,
        &|n| bar.inc(n),
    )?;
    let secs = t0.elapsed().as_secs_f64();
    bar.finish_and_clear();
    if !plan.quiet {
        eprintln!(
            "{} truncations from one pass over {} modes x {} bins in {:.3} s",
            n_trunc,
            big.n_pairs().unwrap_or(0),
            omegas.len(),
            secs
        );
    }
    let (ni, nj) = (grid.ms.len(), grid.ns.len());
    // The reference: exact in m, with transverse orders doubled from 4 N
    // until its own estimated error is below 1 % of the smallest plain error
    // in the table.
    let t1 = std::time::Instant::now();
    let (exact, target) =
        study.reference(&c.plate, c.truncation.basis, drive, resp, &freqs, &omegas)?;
    if !plan.quiet {
        eprintln!(
            "exact reference (every m, n = 1..{}) in {:.3} s: estimated rms error {:.2e} dB, target {:.2e} dB (1 % of the smallest plain error)",
            exact.n_max,
            t1.elapsed().as_secs_f64(),
            exact.est_rms_db,
            target
        );
    }
    let meta = vec![
        ("tiresweep".to_string(), format!("{} truncation", env!("CARGO_PKG_VERSION"))),
        ("quantity".to_string(), "level error of the truncated plate mobility against the exact answer (closed-form sum over every circumferential order m)".to_string()),
        ("units".to_string(), "m_max, n_max: orders (m = 0..m_max, n = 1..n_max); *_db: dB (difference of 20 log10 |Y|, Y in m/(N s)); octave columns: rms over the octave band of that centre frequency in Hz, empty where no bin falls in it; *_residual: the same truncation plus the static residual i omega (F_exact - sum_kept R/Lambda), F_exact the exact static flexibility".to_string()),
        ("reference".to_string(), format!("exact in m (closed form), n = 1..{}", exact.n_max)),
        ("reference_error".to_string(), format!("estimated rms level error of the reference {:e} dB (a third of its change over the last doubling of n_max); target {:e} dB, 1 % of the smallest plain error in the table{}", exact.est_rms_db, target, if exact.est_rms_db <= target { "" } else { "; NOT reached at the cap of n_max" })),
        ("drive".to_string(), format!("x0 = {} m, y0 = {} m", drive.x_m, drive.y_m)),
        ("response".to_string(), format!("x = {} m, y = {} m", resp.x_m, resp.y_m)),
        ("grid".to_string(), format!("{} bins, {} to {} Hz", g.bins, g.fmin_hz, g.fmax_hz)),
        ("backend".to_string(), backend_desc.clone()),
        ("params_source".to_string(), plan.params_source.clone()),
    ];
    let mut text = csv::metadata(&meta);
    text.push_str("m_max,n_max,n_pairs,max_db_err,rms_db_err");
    for fc in OCTAVES_HZ {
        let _ = write!(text, ",octave_{fc}hz_rms_db");
    }
    text.push_str(",max_db_err_residual,rms_db_err_residual\n");
    let mut rms = vec![vec![f64::NAN; ni]; nj];
    let mut rms_res = vec![vec![f64::NAN; ni]; nj];
    let errors = study.errors(&exact, &freqs, &omegas);
    for (i, &m) in grid.ms.iter().enumerate() {
        for (j, &n) in grid.ns.iter().enumerate() {
            let CellError {
                plain: e,
                residual: r,
            } = &errors[i * nj + j];
            rms[j][i] = e.rms_db;
            let _ = write!(
                text,
                "{},{},{},{},{}",
                m,
                n,
                (m + 1) * n,
                e.max_db,
                e.rms_db
            );
            for o in &e.octave_rms_db {
                if o.is_finite() {
                    let _ = write!(text, ",{o}");
                } else {
                    text.push(',');
                }
            }
            rms_res[j][i] = r.rms_db;
            let _ = writeln!(text, ",{},{}", r.max_db, r.rms_db);
        }
    }
    out.write("truncation.csv", text.as_bytes())?;
    let where_ = if drive.x_m == resp.x_m && drive.y_m == resp.y_m {
        format!("point mobility at x = {} m, y = {} m", drive.x_m, drive.y_m)
    } else {
        format!(
            "transfer mobility, force at ({} m, {} m), response at ({} m, {} m)",
            drive.x_m, drive.y_m, resp.x_m, resp.y_m
        )
    };
    let mut curves = Vec::new();
    for (j, &n) in grid.ns.iter().enumerate() {
        let pts = |v: &[Vec<f64>]| {
            grid.ms
                .iter()
                .enumerate()
                .map(|(i, &m)| ((m + 1) as f64, v[j][i]))
                .collect()
        };
        // Orders added since the previous N that this point does not see
        // leave the curve unchanged: say why.
        let prev = if j == 0 { 0 } else { grid.ns[j - 1] };
        let added: Vec<usize> = (prev + 1..=n).collect();
        let label = if j > 0
            && !added.is_empty()
            && added
                .iter()
                .all(|&k| !c.plate.order_seen(k, resp.y_m, drive.y_m))
        {
            let orders = match added.as_slice() {
                [k] => format!("n = {k} has a node"),
                _ => format!("n = {}..{} have nodes", prev + 1, n),
            };
            format!("N = {n}: {orders} here")
        } else {
            format!("N = {n}")
        };
        curves.push(plot::LogCurve {
            label,
            points: pts(&rms),
            color: j,
            dashed: false,
        });
        curves.push(plot::LogCurve {
            label: String::new(),
            points: pts(&rms_res),
            color: j,
            dashed: true,
        });
    }
    let png = out.temp_path("truncation-convergence.png")?;
    plot::loglog(
        &png,
        &plot::LogLog {
            title: format!(
                "Truncation error against the exact sum (every m, n = 1..{}), {where_}",
                exact.n_max
            ),
            x_label: "M + 1, circumferential orders kept".into(),
            y_label: format!("rms level error, {} to {} Hz (dB)", g.fmin_hz, g.fmax_hz),
            curves,
            dashed_label: Some("dashed: the same N with the static residual".into()),
            levels: vec![(
                exact.est_rms_db,
                format!(
                    "estimated rms error of the reference, {:.1e} dB",
                    exact.est_rms_db
                ),
            )],
        },
    )?;
    let png = out.temp_path("truncation-heatmap.png")?;
    plot::heatmap(
        &png,
        &plot::Heatmap {
            title: format!(
                "rms level error of each truncation against the exact sum (every m, n = 1..{}): no cell is the reference",
                exact.n_max
            ),
            x_label: "M + 1, circumferential orders kept".into(),
            y_label: "N, transverse orders kept".into(),
            z_label: format!(
                "rms level error, {} to {} Hz (dB)",
                g.fmin_hz, g.fmax_hz
            ),
            x_centres: grid.ms.iter().map(|m| (m + 1) as f64).collect(),
            y_centres: grid.ns.iter().map(|n| *n as f64).collect(),
            values: &rms,
            z_log: true,
            log_axes: true,
            ..Default::default()
        },
    )?;
    super::commit(out, plan.quiet)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::parse_orders;

    #[test]
    fn order_lists_and_log_grids_parse_as_written() {
        assert_eq!(parse_orders("m", "10,20,50").unwrap(), vec![10, 20, 50]);
        // 1, 10, 100, 1000: a logarithmic grid of four, rounded.
        assert_eq!(
            parse_orders("m", "1:1000:4").unwrap(),
            vec![1, 10, 100, 1000]
        );
        // START = 0 keeps the m = 0 truncation; the grid runs from 1.
        assert_eq!(parse_orders("m", "0:100:3").unwrap(), vec![0, 10, 100]);
        assert_eq!(parse_orders("m", "7:7:1").unwrap(), vec![7]);
        for bad in ["10:100:1", "100:10:3", "a,b", "1:2", "-1:5:3", "1:5:x"] {
            let e = parse_orders("m", bad).unwrap_err().to_string();
            assert!(e.contains("`m`"), "{bad}: {e}");
        }
    }
}
