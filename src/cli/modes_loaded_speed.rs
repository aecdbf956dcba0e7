//! `tiresweep modes --loaded --speed`: the turning tire's loaded natural
//! frequencies and loss factors in the ground frame beside its free poles,
//! each labelled by its dominant free pole (signed order and direction).

use super::Plan;
use crate::error;
use crate::io::{csv, Staged};
use crate::loaded::modes::speed::{self, omega_freq_and_loss};
use anyhow::Result;
use std::fmt::Write;

/// The header of `modes-loaded.csv` at speed.
const HEADER: &str = "model,circ_order,direction,trans_order,branch,free_freq_hz,free_loss_factor,loaded_freq_hz,loaded_loss_factor,shift_hz,share,second_circ_order,second_trans_order,second_share";

pub(super) fn run(plan: &Plan) -> Result<()> {
    let c = &plan.config;
    let fmax = c.sweep.fmax_hz;
    let mut table = String::new();
    let _ = writeln!(
        table,
        "{:<6} {:>5} {:<9} {:>5} {:>6} {:>10} {:>10} {:>9} {:>8} {:>6} {:>13}",
        "model",
        "circ",
        "direction",
        "trans",
        "branch",
        "free (Hz)",
        "loaded(Hz)",
        "shift(Hz)",
        "loss",
        "share",
        "2nd (share)"
    );
    let mut body = String::new();
    let mut meta = vec![
        ("tiresweep".to_string(), format!("{} modes --loaded --speed", env!("CARGO_PKG_VERSION"))),
        ("units".to_string(), "ground-frame frequencies in Hz (sqrt(Re omega^2)/2pi of the complex ground frequency omega); loss factors Im omega^2 / Re omega^2, 1; shift_hz = loaded - free; share = the free pole's share of the loaded eigenvector, 1".to_string()),
        ("method".to_string(), format!("modal coupling of the turning tire's ground-frame poles below {}x fmax (each signed order's poles of positive ground frequency, docs/model.md §9) with the contact springs: eigenvalues of diag(omega_k) - diag(r_k) Psi^T K'' Phi, K'' = (K_c^-1 + R)^-1 with R the model's own ground-frame receptance between the cells at fmax/2 less the kept poles' terms; families by the plate's transverse parity (the patch's symmetry about its centre does not survive the rotation); labels: circ_order (signed), direction, trans_order and share of the dominant free pole, second_* the second-largest; no refinement on the contact determinant at speed (the receptances at complex frequency are the tire's at rest)", crate::loaded::modes::KEEP_FACTOR)),
        ("fmax_hz".to_string(), fmax.to_string()),
        ("params_source".to_string(), plan.params_source.clone()),
    ];
    for m in [c.ring_model(), c.plate_model()] {
        let Some(l) = c.loaded_patch(m).map_err(super::flag_hint)? else {
            continue;
        };
        let t0 = std::time::Instant::now();
        let found = speed::loaded_modes_at_speed(&l, fmax).map_err(super::flag_hint)?;
        let name = l.model.name();
        if !plan.quiet {
            eprintln!(
                "loaded {name} at speed: {} free poles kept (below {} Hz), {} loaded modes below {} Hz in {:.2} s",
                found.free.len(),
                error::num(found.keep_hz),
                found.loaded.len(),
                error::num(fmax),
                t0.elapsed().as_secs_f64()
            );
        }
        for lm in &found.loaded {
            let f = &found.free[lm.free];
            let (ff, fl) = f.freq_and_loss();
            let (lf, ll) = omega_freq_and_loss(lm.omega);
            let second = lm.second.map(|(s, sh)| (found.free[s], sh));
            let _ = writeln!(
                table,
                "{:<6} {:>5} {:<9} {:>5} {:>6} {:>10.2} {:>10.2} {:>9.2} {:>8.4} {:>6.2} {:>13}",
                name,
                f.order,
                f.direction.name(),
                f.trans,
                f.branch,
                ff,
                lf,
                lf - ff,
                ll,
                lm.share,
                second.map_or("-".to_string(), |(s, sh)| format!(
                    "{} ({sh:.2})",
                    speed::pole_words(&l.model, &s)
                ))
            );
            let (sc, st, ss) = second
                .map_or((String::new(), String::new(), String::new()), |(s, sh)| {
                    (s.order.to_string(), s.trans.to_string(), sh.to_string())
                });
            let _ = writeln!(
                body,
                "{name},{},{},{},{},{ff},{fl},{lf},{ll},{},{},{sc},{st},{ss}",
                f.order,
                f.direction.name(),
                f.trans,
                f.branch,
                lf - ff,
                lm.share
            );
        }
        meta.extend(
            l.describe()
                .into_iter()
                .map(|(k, v)| (format!("{name}_{k}"), v)),
        );
        meta.push((
            format!("{name}_kept"),
            format!(
                "{} free poles below {} Hz; the residual at {} Hz",
                found.free.len(),
                error::num(found.keep_hz),
                error::num(found.residual_hz)
            ),
        ));
    }
    let mut text = csv::metadata(&meta);
    text.push_str(HEADER);
    text.push('\n');
    text.push_str(&body);
    let mut out = Staged::new(&plan.out, "modes")?;
    out.write("modes-loaded.csv", text.as_bytes())?;
    super::print_stdout(&table)?;
    super::commit(out, plan.quiet)?;
    Ok(())
}
