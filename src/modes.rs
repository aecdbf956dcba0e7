//! The mode tables: the rows `tiresweep modes` prints and writes and the
//! binding's `modes()` returns, for the free tire at rest, at speed and on
//! its contact patch. One recipe each; the command line and the binding
//! print or return the rows.

use crate::loaded::modes::{LoadedModes, Member};
use crate::model::{freq_and_loss, plate, ring, rolling};
use crate::params::Config;

/// One mode of the free tire at rest.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeRow {
    /// `ring` or `plate`.
    pub model: &'static str,
    /// Circumferential order (ring n, plate m).
    pub circ_order: usize,
    /// Transverse order (plate n; 0 for the ring).
    pub trans_order: usize,
    /// `flexural`, `extensional`, `rotation`, `breathing`; `-` for the plate.
    pub branch: &'static str,
    /// Natural frequency, Hz.
    pub freq_hz: f64,
    /// Modal loss factor, 1.
    pub loss_factor: f64,
}

/// The plate's truncation for a mode table: the configured one, every m
/// below `fmax` where it is exact.
fn plate_truncation(c: &Config) -> plate::Truncation {
    c.plate_truncation_or(usize::MAX - 1)
}

/// The ring's modes below `fmax_hz` within the configured truncation,
/// every branch, sorted by frequency.
pub fn ring_rows(c: &Config, fmax_hz: f64) -> Vec<ModeRow> {
    let n_max = c.truncation.ring_n_max.finite();
    ring::modes_below(&c.ring, c.truncation.pressure, n_max, fmax_hz)
        .into_iter()
        .map(|(n, mode)| {
            let (f, eta) = freq_and_loss(mode.eigenvalue);
            ModeRow {
                model: "ring",
                circ_order: n,
                trans_order: 0,
                branch: mode.branch.name(),
                freq_hz: f,
                loss_factor: eta,
            }
        })
        .collect()
}

/// The plate's modes (m, n) below `fmax_hz` within the configured
/// truncation, sorted by frequency.
pub fn plate_rows(c: &Config, fmax_hz: f64) -> Vec<ModeRow> {
    plate::modes_below(&c.plate, plate_truncation(c), fmax_hz)
        .into_iter()
        .map(|m| {
            let (f, eta) = freq_and_loss(m.eigenvalue);
            ModeRow {
                model: "plate",
                circ_order: m.m,
                trans_order: m.n,
                branch: "-",
                freq_hz: f,
                loss_factor: eta,
            }
        })
        .collect()
}

/// Both models' modes below `fmax_hz`, the ring's first.
pub fn free_rows(c: &Config, fmax_hz: f64) -> Vec<ModeRow> {
    let mut rows = ring_rows(c, fmax_hz);
    rows.extend(plate_rows(c, fmax_hz));
    rows
}

/// The first plate modes for pictures: those below `fmax_hz` (at least
/// 1 kHz), lowest first.
pub fn plate_modes_for_shapes(c: &Config, fmax_hz: f64) -> Vec<plate::PlateMode> {
    plate::modes_below(&c.plate, plate_truncation(c), fmax_hz.max(1000.0))
}

/// One mode of the turning tire (docs/model.md §9).
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedRow {
    /// `ring` or `plate`.
    pub model: &'static str,
    /// Circumferential order |n| (ring) or |m| (plate).
    pub circ_order: usize,
    /// `backward`, `forward` or `standing` (order 0).
    pub direction: &'static str,
    /// Transverse order (plate n; 0 for the ring).
    pub trans_order: usize,
    /// The at-rest branch (ring), `-` for the plate.
    pub branch: &'static str,
    /// Ground-frame natural frequency, Hz.
    pub freq_hz: f64,
    /// Loss factor, 1.
    pub loss_factor: f64,
    /// The frequency the material vibrates at, Hz.
    pub rotating_hz: f64,
    /// The order's frequency at rest, Hz.
    pub rest_hz: f64,
}

/// The table at speed with the orders it looked at.
#[derive(Debug, Clone)]
pub struct SpeedTable {
    /// Ring rows then plate rows, each by ground frequency.
    pub rows: Vec<SpeedRow>,
    /// The ring's orders `0..=ring_n`.
    pub ring_n: usize,
    /// The plate's orders `m = 0..=plate_m`, `n = 1..=plate_n`.
    pub plate_m: usize,
    /// See `plate_m`.
    pub plate_n: usize,
}

/// Both models' ground-frame modes below the configuration's `fmax` at its
/// road speed: each order's backward and forward waves with their
/// rotating-frame frequencies and the frequency at rest. The ring takes
/// every order whose at-rest flexural branch lies below fmax and a margin
/// of two (at speed the backward wave falls).
pub fn speed_rows(c: &Config) -> SpeedTable {
    let fmax = c.sweep.fmax_hz;
    let form = c.truncation.pressure;
    let (ring_rot, plate_rot) = (c.ring_rotation(), c.plate_rotation());
    let n_plate = c.truncation.plate_n_max.finite_or(40);
    let mut rows: Vec<SpeedRow> = Vec::new();
    let rest = ring::modes_below(&c.ring, form, c.truncation.ring_n_max.finite(), fmax);
    let n_ring = rest.iter().map(|(n, _)| *n).max().unwrap_or(0) + 2;
    for n in 0..=n_ring {
        let at_rest = ring::eigenpairs(&c.ring, form, n);
        let signs: &[i64] = if n == 0 { &[0] } else { &[1, -1] };
        for &s in signs {
            let signed = s * n as i64;
            for (j, m) in rolling::ring_modes(&c.ring, form, signed, ring_rot)
                .iter()
                .enumerate()
            {
                let f = m.ground_hz();
                if f > fmax {
                    continue;
                }
                let rest_mode = at_rest[j.min(1)];
                rows.push(SpeedRow {
                    model: "ring",
                    circ_order: n,
                    direction: m.direction.name(),
                    trans_order: 0,
                    branch: rest_mode.branch.name(),
                    freq_hz: f,
                    loss_factor: m.loss_factor(),
                    rotating_hz: m.rotating_hz(),
                    rest_hz: freq_and_loss(rest_mode.eigenvalue).0,
                });
            }
        }
    }
    let m_plate = c.truncation.plate_m_max.finite_or(1000);
    for n in 1..=n_plate {
        for m in 0..=m_plate {
            let rest_hz = freq_and_loss(c.plate.eigenvalue(m, n)).0;
            let signs: &[i64] = if m == 0 { &[0] } else { &[1, -1] };
            for &s in signs {
                if let Some(mode) = rolling::plate_mode(&c.plate, s * m as i64, n, plate_rot) {
                    let f = mode.ground_hz();
                    if f <= fmax {
                        rows.push(SpeedRow {
                            model: "plate",
                            circ_order: m,
                            direction: mode.direction.name(),
                            trans_order: n,
                            branch: "-",
                            freq_hz: f,
                            loss_factor: mode.loss_factor(),
                            rotating_hz: mode.rotating_hz(),
                            rest_hz,
                        });
                    }
                }
            }
        }
    }
    rows.sort_by(|a, b| {
        (a.model != "ring")
            .cmp(&(b.model != "ring"))
            .then(a.freq_hz.total_cmp(&b.freq_hz))
    });
    SpeedTable {
        rows,
        ring_n: n_ring,
        plate_m: m_plate,
        plate_n: n_plate,
    }
}

/// A free mode as a label of a loaded one.
#[derive(Debug, Clone, PartialEq)]
pub struct FreeLabel {
    /// Circumferential order of the free mode.
    pub circ_order: usize,
    /// Transverse order of the free mode.
    pub trans_order: usize,
    /// Branch of the free mode.
    pub branch: &'static str,
    /// `single`, `even` or `odd` about the patch centre.
    pub member: &'static str,
    /// The free mode's frequency, Hz, and loss factor.
    pub free_hz: f64,
    /// See `free_hz`.
    pub free_loss: f64,
    /// The free mode's share of the loaded eigenvector, 1.
    pub share: f64,
}

impl FreeLabel {
    fn of(m: &LoadedModes, free: usize, share: f64) -> Self {
        let fm = &m.free[free];
        let (free_hz, free_loss) = freq_and_loss(fm.lambda);
        Self {
            circ_order: fm.circ,
            trans_order: fm.trans,
            branch: fm.branch,
            member: fm.member.name(),
            free_hz,
            free_loss,
            share,
        }
    }
}

/// One loaded mode beside the free modes it is labelled with: its
/// dominant one (the largest share of its eigenvector), the second, and
/// the continuation (the free mode of its rank in its block).
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedRow {
    /// The dominant free mode, which labels the row.
    pub label: FreeLabel,
    /// The free mode of the second-largest share (`None` for a mode alone
    /// in its block).
    pub second: Option<FreeLabel>,
    /// The continuation label: the free mode of the same rank by
    /// frequency in the block of modes the patch couples.
    pub continuation: FreeLabel,
    /// The loaded mode's frequency, Hz, and loss factor.
    pub loaded_hz: f64,
    /// See `loaded_hz`.
    pub loaded_loss: f64,
    /// The refinement on the contact determinant: its frequency, Hz, and
    /// `|Λ_modal − Λ_det| / |Λ_det|`; `None` for a mode with a node at
    /// every cell (it keeps its free pole).
    pub det: Option<(f64, f64)>,
}

impl LoadedRow {
    /// Loaded minus the dominant free mode's frequency, Hz: negative where
    /// the dominant free mode lies above the loaded one (the patch mixes
    /// the orders of a block; the continuation's shift is never negative
    /// for a stiffening patch).
    pub fn shift_hz(&self) -> f64 {
        self.loaded_hz - self.label.free_hz
    }
}

/// The loaded modes found, as rows, in their order.
pub fn loaded_rows(m: &LoadedModes) -> Vec<LoadedRow> {
    m.loaded
        .iter()
        .map(|lm| {
            let (loaded_hz, loaded_loss) = freq_and_loss(lm.lambda);
            LoadedRow {
                label: FreeLabel::of(m, lm.free, lm.share),
                second: lm.second.map(|(f, s)| FreeLabel::of(m, f, s)),
                continuation: FreeLabel::of(m, lm.continuation.0, lm.continuation.1),
                loaded_hz,
                loaded_loss,
                det: lm
                    .det_lambda
                    .map(|d| (freq_and_loss(d).0, (lm.lambda - d).norm() / d.norm())),
            }
        })
        .collect()
}

/// How many loaded modes each kept free mode is the dominant one of.
fn dominant_counts(m: &LoadedModes) -> Vec<usize> {
    let mut count = vec![0usize; m.free.len()];
    for lm in &m.loaded {
        count[lm.free] += 1;
    }
    count
}

/// `(circ, trans, branch, even Hz, odd Hz)` for each order whose even and
/// odd members are each the dominant free mode of exactly one loaded mode.
pub fn split_pairs(m: &LoadedModes) -> Vec<(usize, usize, &'static str, f64, f64)> {
    let count = dominant_counts(m);
    let only = |member: Member, fm: &crate::loaded::modes::FreeMode| {
        m.loaded.iter().find(|o| {
            let g = &m.free[o.free];
            count[o.free] == 1
                && g.member == member
                && g.circ == fm.circ
                && g.trans == fm.trans
                && g.branch == fm.branch
        })
    };
    let mut out = Vec::new();
    for lm in &m.loaded {
        let fm = &m.free[lm.free];
        if fm.member != Member::Even || count[lm.free] != 1 {
            continue;
        }
        if let Some(o) = only(Member::Odd, fm) {
            out.push((
                fm.circ,
                fm.trans,
                fm.branch,
                freq_and_loss(lm.lambda).0,
                freq_and_loss(o.lambda).0,
            ));
        }
    }
    out
}

/// The free modes up to `fmax_hz` that label no loaded mode (the dominant
/// free mode of none), and those that label more than one, as labels
/// (share 0), by frequency.
pub fn unmatched(m: &LoadedModes, fmax_hz: f64) -> (Vec<FreeLabel>, Vec<FreeLabel>) {
    let count = dominant_counts(m);
    let mut order: Vec<usize> = (0..m.free.len()).collect();
    order.sort_by(|&a, &b| m.free[a].lambda.re.total_cmp(&m.free[b].lambda.re));
    let (mut none, mut several) = (Vec::new(), Vec::new());
    for r in order {
        let label = FreeLabel::of(m, r, 0.0);
        if label.free_hz > fmax_hz {
            continue;
        }
        match count[r] {
            0 => none.push(label),
            1 => {}
            _ => several.push(label),
        }
    }
    (none, several)
}
