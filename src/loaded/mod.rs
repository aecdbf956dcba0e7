//! The loaded tire as a problem (docs/model.md §10): a free model and its
//! contact patch, the loaded mobility by receptance coupling, the contact
//! Green's functions `H(C, C; ω)`, and the loaded modes by modal coupling
//! ([`modes`]).
//!
//! The free receptances come from the model's own sums at its own
//! truncation (exact sums included, at speed in the ground frame), through
//! [`kernel`]; the coupling is [`crate::model::contact`]'s. It speaks in
//! parameters, never in flags, like [`crate::problem`], which holds a
//! loaded tire as one of its sums ([`crate::problem::Sum::Loaded`]).

pub mod kernel;
pub mod modes;

use crate::error::{self, Result};
use crate::model::contact::{self, Cell, ContactParams, Patch};
use crate::model::rolling::Weight;
use crate::model::setup::{check_finite, Model};
use kernel::At;
use nalgebra::DMatrix;
use num_complex::Complex64 as C;

/// Bins per block of the loaded evaluations (shared out over threads).
const BLOCK: usize = 64;

/// A free model standing on its contact patch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Loaded {
    /// The free model (its drive and response are the loaded FRF's).
    pub model: Model,
    /// The patch.
    pub contact: ContactParams,
}

impl Loaded {
    /// The model on its patch, refused where the coupling does not apply:
    /// the plate's cosine basis (not invariant round the circumference), the
    /// converged transverse series, a drive or response inside the patch.
    pub fn new(model: Model, contact: ContactParams) -> Result<Self> {
        let l = Self::patch_only(model, contact)?;
        l.check_points()?;
        Ok(l)
    }

    /// The model on its patch without its drive and response (the contact
    /// Green's functions need neither): refused for the cosine basis and
    /// the converged transverse series as [`Loaded::new`].
    pub fn patch_only(model: Model, contact: ContactParams) -> Result<Self> {
        let l = Self { model, contact };
        match &model {
            Model::Ring(r) => contact.validate_ring(&r.params)?,
            Model::Plate(p) => contact.validate_plate(&p.params)?,
        }
        kernel::check_model(&model)?;
        Ok(l)
    }

    /// Refuses a drive or response inside the patch, naming it.
    pub fn check_points(&self) -> Result<()> {
        let (l, model) = (self, self.model);
        for (what, cell) in [("drive", l.drive()), ("response", l.resp())] {
            if l.inside(cell) {
                return Err(error::invalid(
                    &format!("points ({} {what})", model.name()),
                    l.cell_words(cell),
                    &format!(
                        "lies inside the contact patch ({}): the patch is held on the road there; drive and read the loaded tire outside it",
                        l.patch_words()
                    ),
                ));
            }
        }
        Ok(())
    }

    /// True when `cell` lies inside the patch.
    pub fn inside(&self, cell: Cell) -> bool {
        match &self.model {
            Model::Ring(r) => self.contact.ring_inside(&r.params, cell.circ),
            Model::Plate(p) => self.contact.plate_inside(
                &p.params,
                crate::model::plate::PlatePoint {
                    x_m: cell.circ,
                    y_m: cell.trans_m,
                },
            ),
        }
    }

    /// The patch's cells.
    pub fn patch(&self) -> Patch {
        match &self.model {
            Model::Ring(r) => self.contact.ring_patch(&r.params),
            Model::Plate(p) => self.contact.plate_patch(&p.params),
        }
    }

    /// The drive point as a cell.
    pub fn drive(&self) -> Cell {
        match &self.model {
            Model::Ring(r) => Cell {
                circ: r.points.drive_rad,
                trans_m: 0.0,
            },
            Model::Plate(p) => Cell {
                circ: p.drive.x_m,
                trans_m: p.drive.y_m,
            },
        }
    }

    /// The response point as a cell.
    pub fn resp(&self) -> Cell {
        match &self.model {
            Model::Ring(r) => Cell {
                circ: r.points.resp_rad,
                trans_m: 0.0,
            },
            Model::Plate(p) => Cell {
                circ: p.resp.x_m,
                trans_m: p.resp.y_m,
            },
        }
    }

    fn cell_words(&self, c: Cell) -> String {
        match self.model {
            Model::Ring(_) => format!("theta = {} deg", error::num(c.circ.to_degrees())),
            Model::Plate(_) => format!(
                "x = {} m, y = {} m",
                error::num(c.circ),
                error::num(c.trans_m)
            ),
        }
    }

    /// The patch in words, for messages and metadata.
    pub fn patch_words(&self) -> String {
        let c = &self.contact;
        let patch = self.patch();
        match self.model {
            Model::Ring(_) => format!(
                "{} m long centred at {} deg, {} cells of {} m² (length / cells_x times the ring's width b), k_c = {} N/m³, eta_c = {}",
                error::num(c.length_m),
                error::num(c.ring_centre_deg),
                patch.cells.len(),
                error::num(patch.area_m2),
                error::num(c.kc_n_m3),
                error::num(c.eta_kc)
            ),
            Model::Plate(_) => format!(
                "{} m by {} m centred at x = {} m across the tread, {} × {} cells of {} m², k_c = {} N/m³, eta_c = {}",
                error::num(c.length_m),
                error::num(c.width_m),
                error::num(c.plate_centre_x_m),
                c.cells_x,
                c.cells_y,
                error::num(patch.area_m2),
                error::num(c.kc_n_m3),
                error::num(c.eta_kc)
            ),
        }
    }

    /// The keys that set the number of cells, for messages.
    pub fn cell_keys(&self) -> &'static str {
        match self.model {
            Model::Ring(_) => "contact.cells_x",
            Model::Plate(_) => "contact.cells_x or contact.cells_y",
        }
    }

    /// Metadata lines: the free model's, and the contact.
    pub fn describe(&self) -> Vec<(String, String)> {
        let mut lines = self.model.describe();
        let unused = match self.model {
            Model::Ring(_) => "; width_m and cells_y are the plate's and not used by the ring",
            Model::Plate(_) => "",
        };
        lines.push((
            "contact".to_string(),
            format!(
                "loaded: patch {} on a rigid road, receptance coupling H_L = H - H(a,C) [H(C,C) + K_c^-1]^-1 H(C,b){unused}",
                self.patch_words()
            ),
        ));
        lines
    }

    /// Bytes the loaded FRF holds per block at once, for the budget.
    pub fn block_bytes(&self) -> u128 {
        self.block_bytes_for(1)
    }

    /// Bytes the coupled receptances of `n_pairs` pairs hold per block at
    /// once: the free receptances of the pairs, between each pair's points
    /// and the cells and between the cells, over a block, plus the matrix.
    fn block_bytes_for(&self, n_pairs: usize) -> u128 {
        let p = self.patch().cells.len() as u128;
        let k = n_pairs as u128;
        let threads = rayon::current_num_threads() as u128;
        ((p * p + 2 * k * p + k) * BLOCK as u128 + p * p) * 16 * threads * 2
    }

    /// The loaded mobility at every bin, m/(N s): `Y_L = iω H_L(resp,
    /// drive)`, the coupled receptance of [`Loaded::receptances`] between
    /// the drive and the response, read by the rotation's sensor at speed
    /// (the material velocity adds `iΩ` times the coupling of the
    /// order-weighted response row, [`crate::model::rolling::Rotation::reading`]).
    /// A non-finite bin or a singular coupling is an error naming the bin.
    pub fn mobilities(
        &self,
        omegas_rad_s: &[f64],
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Vec<C>> {
        let rot = self.model.rotation();
        let pair = [(self.drive(), self.resp())];
        let order = rot.convective() != 0.0;
        let h = self.coupled(&pair, omegas_rad_s, progress, order)?;
        let zero = vec![C::new(0.0, 0.0); omegas_rad_s.len()];
        let h1 = h.get(1).unwrap_or(&zero);
        let y: Vec<C> = h[0]
            .iter()
            .zip(h1)
            .zip(omegas_rad_s)
            .map(|((hl, hl1), &w)| rot.reading(w, *hl, *hl1))
            .collect();
        check_finite(&format!("loaded {}", self.model.name()), omegas_rad_s, &y)?;
        Ok(y)
    }

    /// The loaded tire's receptances `H_L(q ← p) = H(q, p) − H(q, C) [H(C,
    /// C) + K_c⁻¹]⁻¹ H(C, p)` (m/N) for every pair `(p, q)` (force point,
    /// response point) at every bin, laid out `[pair][bin]`: the free
    /// receptances from the model's own sums, coupled through the patch's
    /// springs at each bin, checked against the memory budget first. A
    /// singular coupling is an error naming the bin.
    pub fn receptances(
        &self,
        pairs: &[(Cell, Cell)],
        omegas_rad_s: &[f64],
        progress: &(dyn Fn(u64) + Sync),
    ) -> Result<Vec<Vec<C>>> {
        self.coupled(pairs, omegas_rad_s, progress, false)
    }

    /// [`Loaded::receptances`], and with `order` after them the same
    /// coupling with each response row (`H(q, p)`, `H(q, C)`) summed with
    /// every signed order's term weighted by its order (the `S₁` of the
    /// material velocity), `[2 × pairs][bin]`.
    fn coupled(
        &self,
        pairs: &[(Cell, Cell)],
        omegas_rad_s: &[f64],
        progress: &(dyn Fn(u64) + Sync),
        order: bool,
    ) -> Result<Vec<Vec<C>>> {
        let copies = if order { 2 } else { 1 };
        crate::budget::check(
            "the loaded FRF's receptances per block",
            Some(self.block_bytes_for(copies * pairs.len())),
            self.cell_keys(),
        )?;
        let patch = self.patch();
        let np = patch.cells.len();
        let nk = pairs.len();
        // The free receptances the coupling needs: each pair's own, each
        // response point's from the cells, the cells' from each force
        // point, and between the cells.
        let mut free = Vec::with_capacity(nk * (2 * np + 1) + np * np);
        free.extend(pairs.iter().copied());
        for &(_, q) in pairs {
            free.extend(patch.cells.iter().map(|&c| (c, q)));
        }
        let rows = free.len();
        for &(p, _) in pairs {
            free.extend(patch.cells.iter().map(|&c| (p, c)));
        }
        free.extend(cell_pairs(&patch.cells));
        let cells_at = nk + 2 * nk * np;
        crate::lanes::map_series_blocks(omegas_rad_s, BLOCK, copies * nk, progress, |ws| {
            let h = kernel::receptances(&self.model, &free, At::Bins(ws))?;
            let h1 = if order {
                Some(kernel::weighted(
                    &self.model,
                    &free[..rows],
                    At::Bins(ws),
                    Weight::Order,
                )?)
            } else {
                None
            };
            let mut out = vec![Vec::with_capacity(ws.len()); copies * nk];
            for (k, &w) in ws.iter().enumerate() {
                let h_cc = DMatrix::from_fn(np, np, |i, j| h[cells_at + i * np + j][k]);
                for pair in 0..nk {
                    let h_cp: Vec<C> = (0..np).map(|i| h[nk + (nk + pair) * np + i][k]).collect();
                    let x = contact::contact_solve(h_cc.clone(), patch.spring, &h_cp)
                        .ok_or_else(|| singular(self.model.name(), self.contact.kc_n_m3, w))?;
                    // H(q, p) − H(q, C) x, for each response row asked.
                    let row = |g: &[Vec<C>]| {
                        let h_qc: Vec<C> = (0..np).map(|j| g[nk + pair * np + j][k]).collect();
                        contact::couple(g[pair][k], &h_qc, &x)
                    };
                    out[pair].push(row(&h));
                    if let Some(h1) = &h1 {
                        out[nk + pair].push(row(h1));
                    }
                }
            }
            Ok(out)
        })
    }

    /// Bytes of the contact Green's functions over `bins` bins.
    pub fn green_bytes(&self, bins: usize) -> u128 {
        let p = self.patch().cells.len() as u128;
        p * p * bins as u128 * 16
    }

    /// The free tire's receptances between the patch's cells at every bin,
    /// `H(C_i ← C_j; ω)` (m/N), laid out `[i][j][bin]` (bins fastest): the
    /// contact Green's functions a time-domain contact model convolves with
    /// the contact pressure. Checked against the memory budget first.
    pub fn green(&self, omegas_rad_s: &[f64], progress: &(dyn Fn(u64) + Sync)) -> Result<Vec<C>> {
        crate::budget::check(
            "the contact Green's functions",
            Some(self.green_bytes(omegas_rad_s.len())),
            &format!("{} or the number of bins", self.cell_keys()),
        )?;
        let patch = self.patch();
        let np = patch.cells.len();
        let nb = omegas_rad_s.len();
        let pairs = cell_pairs(&patch.cells);
        // Every block first, so that a failed one (a request to stop among
        // them) is an error before the whole array is laid out.
        let blocks = crate::lanes::par_blocks(omegas_rad_s, BLOCK, progress, |ws| {
            kernel::receptances(&self.model, &pairs, At::Bins(ws))
        })?;
        let mut out = vec![C::new(0.0, 0.0); np * np * nb];
        for (bi, h) in blocks.into_iter().enumerate() {
            crate::cancel::check()?;
            let start = bi * BLOCK;
            for (pair, v) in h.iter().enumerate() {
                let base = pair * nb + start;
                out[base..base + v.len()].copy_from_slice(v);
            }
        }
        if let Some(i) = out
            .iter()
            .position(|v| !(v.re.is_finite() && v.im.is_finite()))
        {
            let bin = i % nb;
            return Err(error::invalid(
                &format!("{} contact receptance", self.model.name()),
                format!("{}", out[i]),
                &format!(
                    "is not finite at bin {bin} ({} Hz): a resonance without damping, or parameters beyond the range of f64",
                    omegas_rad_s[bin] / (2.0 * std::f64::consts::PI)
                ),
            ));
        }
        Ok(out)
    }
}

/// Every (force cell, response cell) pair, response-major: pair `i·P + j`
/// is `H(C_i ← C_j)`.
pub(crate) fn cell_pairs(cells: &[Cell]) -> Vec<(Cell, Cell)> {
    let mut pairs = Vec::with_capacity(cells.len() * cells.len());
    for &ci in cells {
        for &cj in cells {
            pairs.push((cj, ci));
        }
    }
    pairs
}

fn singular(model: &str, kc: f64, w: f64) -> error::Error {
    error::invalid(
        "contact.kc_n_m3",
        error::num(kc),
        &format!(
            "makes the {model}'s contact system H(C,C) + K_c^-1 singular at {} Hz (check contact.kc_n_m3, the cells and the damping)",
            error::num(w / (2.0 * std::f64::consts::PI))
        ),
    )
}
