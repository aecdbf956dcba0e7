//! The loaded tire (docs/model.md §10): the belt held on a rigid road over a
//! contact patch by a distributed stiffness `k_c` (N/m³) with loss `η_c`,
//! the patch cut into equal cells, each a spring `k_c ΔA (1 + iη_c)` at its
//! centre, and the free tire's receptances coupled through them:
//!
//! ```text
//! H_L(a, b) = H(a, b) − H(a, C) [H(C, C) + K_c⁻¹]⁻¹ H(C, b)
//! ```
//!
//! This module holds the patch (its cells, their springs, which points lie
//! inside) and the coupling at one bin; the free receptances come from the
//! models' own sums (`crate::loaded` gathers them).

use crate::error::{self, Result};
use crate::model::plate::{PlateParams, PlatePoint};
use crate::model::ring::RingParams;
use nalgebra::DMatrix;
use num_complex::Complex64 as C;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// `[contact]`: the patch on the road. The default is an estimate for the
/// reference tire (a 155/70R13 at 2 bar) under about 3 kN: a patch of
/// 10 cm along the circumference by 11 cm across (3 kN over a mean contact
/// pressure of about 2.7 bar, somewhat above the inflation pressure), and a
/// tread of 8 mm depth, rubber of `E ≈ 5 MPa` and 30 % voids, so
/// `k_c ≈ E (1 − 0.3) / 8 mm ≈ 4.4e8 N/m³` with the compound's loss factor
/// 0.2.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ContactParams {
    /// The tire stands on the road (`--loaded`); false: every output as
    /// for the free tire.
    pub loaded: bool,
    /// Patch length along the circumference, m.
    pub length_m: f64,
    /// Patch width across the tread (the plate only), m.
    pub width_m: f64,
    /// The ring's patch centre, degrees.
    pub ring_centre_deg: f64,
    /// The plate's patch centre along the circumference, m (the patch is
    /// centred across the tread).
    pub plate_centre_x_m: f64,
    /// Contact stiffness per unit area (tread and road), N/m³.
    pub kc_n_m3: f64,
    /// Loss factor of `k_c`.
    pub eta_kc: f64,
    /// Cells along the circumference.
    pub cells_x: usize,
    /// Cells across the tread (the plate only).
    pub cells_y: usize,
}

impl Default for ContactParams {
    fn default() -> Self {
        Self {
            loaded: false,
            length_m: 0.10,
            width_m: 0.11,
            ring_centre_deg: 270.0,
            plate_centre_x_m: 0.0,
            kc_n_m3: 4.4e8,
            eta_kc: 0.2,
            cells_x: 10,
            cells_y: 8,
        }
    }
}

/// The most cells a patch may have: the coupling solves a dense system of
/// that size per bin.
pub const MAX_CELLS: usize = 4096;

/// The stiffest contact a parameter file may name, N/m³.
pub const MAX_KC_N_M3: f64 = 1e30;

/// How far round the tire the default drive moves from the patch centre
/// when the tire is loaded, degrees: off the patch's axis of symmetry, at
/// an angle `α` where every member of the orders 1 to 10, even and odd
/// about the patch centre, shows, `|cos nα|, |sin nα| ≥ 0.1` for
/// `n = 1..=10` (at 139°: 0.139 at the least, n = 4, 6 and 10; 139° left
/// n = 3, 6 and 9 on nodes). [`LOADED_DRIVE_MIN_SHAPE`] is the rule's
/// floor.
pub const LOADED_DRIVE_OFFSET_DEG: f64 = 139.0;

/// The floor of the loaded default drive's rule: every member of the
/// orders `1..=LOADED_DRIVE_ORDERS` has `|cos nα|, |sin nα|` at least this.
pub const LOADED_DRIVE_MIN_SHAPE: f64 = 0.1;

/// The orders the loaded default drive's rule covers.
pub const LOADED_DRIVE_ORDERS: usize = 10;

/// One cell centre: the ring's angle (rad) or the plate's `x` (m), and the
/// plate's `y` (m; 0 on the ring).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// Circumferential coordinate: angle, rad (ring) or `x`, m (plate).
    pub circ: f64,
    /// Transverse coordinate `y`, m (plate; 0 on the ring).
    pub trans_m: f64,
}

/// A patch cut into cells.
#[derive(Debug, Clone, PartialEq)]
pub struct Patch {
    /// Cell centres, circumferential index fastest.
    pub cells: Vec<Cell>,
    /// Cells along the circumference and across.
    pub cells_x: usize,
    /// Cells across the tread (1 on the ring).
    pub cells_y: usize,
    /// Area of one cell, m².
    pub area_m2: f64,
    /// One cell's spring `k_c ΔA (1 + iη_c)`, N/m.
    pub spring: C,
}

impl ContactParams {
    /// True when the tire is free (not loaded): the table is then not
    /// written back, so every output is as without it.
    pub fn is_free(&self) -> bool {
        !self.loaded
    }

    /// Checks every key's range, whichever model runs (the file is both
    /// models'); the error names the first bad key. The patch against a
    /// model's geometry is [`ContactParams::validate_ring`] and
    /// [`ContactParams::validate_plate`].
    pub fn validate(&self, ring: &RingParams, plate: &PlateParams) -> Result<()> {
        error::positive("contact.length_m", self.length_m)?;
        error::positive("contact.width_m", self.width_m)?;
        error::finite("contact.ring_centre_deg", self.ring_centre_deg)?;
        error::finite("contact.plate_centre_x_m", self.plate_centre_x_m)?;
        if self.ring_centre_deg.abs() > 360.0 {
            return Err(error::invalid(
                "contact.ring_centre_deg",
                error::num(self.ring_centre_deg),
                "must lie between -360 and 360 deg (the patch centre within one turn)",
            ));
        }
        if self.plate_centre_x_m.abs() > plate.lx_m {
            return Err(error::invalid(
                "contact.plate_centre_x_m",
                error::num(self.plate_centre_x_m),
                &format!(
                    "must lie between -l_x and l_x = {} m (the patch centre within one turn)",
                    error::num(plate.lx_m)
                ),
            ));
        }
        error::positive("contact.kc_n_m3", self.kc_n_m3)?;
        if self.kc_n_m3 > MAX_KC_N_M3 {
            return Err(error::invalid(
                "contact.kc_n_m3",
                error::num(self.kc_n_m3),
                &format!("must be at most {MAX_KC_N_M3:e} N/m³: a tread is 1e8 to 1e10, and 1e20 already holds the belt rigidly to working precision"),
            ));
        }
        error::non_negative("contact.eta_kc", self.eta_kc)?;
        if self.eta_kc > 10.0 {
            return Err(error::invalid(
                "contact.eta_kc",
                error::num(self.eta_kc),
                "must be at most 10 (a rubber tread's loss factor is 0.1 to 1)",
            ));
        }
        for (name, n) in [
            ("contact.cells_x", self.cells_x),
            ("contact.cells_y", self.cells_y),
        ] {
            if n == 0 {
                return Err(error::invalid(
                    name,
                    0,
                    "must be at least 1: the patch is cut into cells_x × cells_y equal cells",
                ));
            }
        }
        // Each cell's spring must be a number: a patch so small or so soft
        // that k_c ΔA underflows holds nothing.
        for (what, patch) in [
            ("ring", self.spring(self.ring_cell_area_m2(ring))),
            ("plate", self.spring(self.plate_cell_area_m2())),
        ] {
            if !(patch.re.is_finite() && patch.re > f64::MIN_POSITIVE && patch.im.is_finite()) {
                return Err(error::invalid(
                    "contact.kc_n_m3",
                    error::num(self.kc_n_m3),
                    &format!(
                        "gives the {what}'s cells a spring k_c ΔA (1 + iη_c) = {} N/m, not a positive finite number: check contact.kc_n_m3, length_m, width_m and the cell counts",
                        error::num(patch.re)
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The ring's patch against the ring: `cells_x` at most the cell limit
    /// and shorter than the circumference (`width_m` and `cells_y` are the
    /// plate's).
    pub fn validate_ring(&self, ring: &RingParams) -> Result<()> {
        self.check_cells("contact.cells_x", self.cells_x)?;
        self.check_length("the ring's circumference 2πa", 2.0 * PI * ring.a_m)
    }

    /// The plate's patch against the plate: `cells_x × cells_y` at most the
    /// cell limit, shorter than the circumference, not wider than the tread.
    pub fn validate_plate(&self, plate: &PlateParams) -> Result<()> {
        match self.cells_x.checked_mul(self.cells_y) {
            Some(n) => self.check_cells("contact.cells_x × contact.cells_y", n)?,
            None => {
                return Err(error::invalid(
                    "contact.cells_x × contact.cells_y",
                    format!("{} × {}", self.cells_x, self.cells_y),
                    &format!("is more than {MAX_CELLS} cells (the product overflows)"),
                ))
            }
        }
        self.check_length("the plate's circumference l_x", plate.lx_m)?;
        if self.width_m > plate.ly_m {
            return Err(error::invalid(
                "contact.width_m",
                error::num(self.width_m),
                &format!(
                    "is wider than the tread (plate.ly_m = {} m)",
                    error::num(plate.ly_m)
                ),
            ));
        }
        Ok(())
    }

    /// Refuses a patch not shorter than the circumference `circ_m`.
    fn check_length(&self, what: &str, circ_m: f64) -> Result<()> {
        if self.length_m >= circ_m {
            return Err(error::invalid(
                "contact.length_m",
                error::num(self.length_m),
                &format!(
                    "is not shorter than {what} = {} m: a patch covers part of it",
                    error::num(circ_m)
                ),
            ));
        }
        Ok(())
    }

    fn check_cells(&self, name: &str, cells: usize) -> Result<()> {
        if cells > MAX_CELLS {
            return Err(error::invalid(
                name,
                cells,
                &format!(
                    "is more than {MAX_CELLS} cells: the coupling solves a dense system of one row per cell at every bin"
                ),
            ));
        }
        Ok(())
    }

    /// One ring cell's area, m²: `(length / cells_x) · b`.
    fn ring_cell_area_m2(&self, ring: &RingParams) -> f64 {
        self.length_m / self.cells_x as f64 * ring.b_m
    }

    /// One plate cell's area, m².
    fn plate_cell_area_m2(&self) -> f64 {
        self.length_m / self.cells_x as f64 * (self.width_m / self.cells_y as f64)
    }

    /// The ring's patch: `cells_x` points along the circumference, each cell
    /// of area `(length / cells_x) · b` (the ring has no width of its own:
    /// `width_m` and `cells_y` are the plate's).
    pub fn ring_patch(&self, ring: &RingParams) -> Patch {
        let nx = self.cells_x;
        let dphi = self.length_m / (nx as f64 * ring.a_m);
        let centre = self.ring_centre_deg.to_radians();
        let area = self.ring_cell_area_m2(ring);
        Patch {
            cells: (0..nx)
                .map(|i| Cell {
                    circ: centre + offset(i, nx) * dphi,
                    trans_m: 0.0,
                })
                .collect(),
            cells_x: nx,
            cells_y: 1,
            area_m2: area,
            spring: self.spring(area),
        }
    }

    /// The plate's patch: `cells_x × cells_y` cells centred on
    /// `(plate_centre_x_m, l_y / 2)`.
    pub fn plate_patch(&self, plate: &PlateParams) -> Patch {
        let (nx, ny) = (self.cells_x, self.cells_y);
        let dx = self.length_m / nx as f64;
        let dy = self.width_m / ny as f64;
        let mut cells = Vec::with_capacity(nx * ny);
        for j in 0..ny {
            for i in 0..nx {
                cells.push(Cell {
                    circ: self.plate_centre_x_m + offset(i, nx) * dx,
                    trans_m: 0.5 * plate.ly_m + offset(j, ny) * dy,
                });
            }
        }
        let area = self.plate_cell_area_m2();
        Patch {
            cells,
            cells_x: nx,
            cells_y: ny,
            area_m2: area,
            spring: self.spring(area),
        }
    }

    fn spring(&self, area_m2: f64) -> C {
        C::new(self.kc_n_m3 * area_m2, self.kc_n_m3 * area_m2 * self.eta_kc)
    }

    /// True when the ring's angle (rad) lies inside the patch (its edges
    /// excluded).
    pub fn ring_inside(&self, ring: &RingParams, angle_rad: f64) -> bool {
        let d = wrap(angle_rad - self.ring_centre_deg.to_radians(), 2.0 * PI);
        d.abs() * ring.a_m < 0.5 * self.length_m * (1.0 - 1e-12)
    }

    /// True when the plate's point lies inside the patch (its edges
    /// excluded).
    pub fn plate_inside(&self, plate: &PlateParams, pt: PlatePoint) -> bool {
        let d = wrap(pt.x_m - self.plate_centre_x_m, plate.lx_m);
        d.abs() < 0.5 * self.length_m * (1.0 - 1e-12)
            && (pt.y_m - 0.5 * plate.ly_m).abs() < 0.5 * self.width_m * (1.0 - 1e-12)
    }

    /// The ring's default drive angle when loaded, degrees: 139° round from
    /// the patch centre.
    pub fn ring_loaded_drive_deg(&self) -> f64 {
        (self.ring_centre_deg + LOADED_DRIVE_OFFSET_DEG).rem_euclid(360.0)
    }

    /// The plate's default drive `x` when loaded, m: `139 l_x / 360` round from
    /// the patch centre (139°).
    pub fn plate_loaded_drive_x_m(&self, plate: &PlateParams) -> f64 {
        (self.plate_centre_x_m + LOADED_DRIVE_OFFSET_DEG / 360.0 * plate.lx_m)
            .rem_euclid(plate.lx_m)
    }
}

/// Cell `i` of `n`'s centre in cell widths from the patch centre.
fn offset(i: usize, n: usize) -> f64 {
    i as f64 + 0.5 - 0.5 * n as f64
}

/// `d` wrapped into `[−period/2, period/2)`.
fn wrap(d: f64, period: f64) -> f64 {
    (d + 0.5 * period).rem_euclid(period) - 0.5 * period
}

/// The loaded receptance at one bin, `H(a, b) − H(a, C) x` (m/N), with `x
/// = [H(C, C) + K_c⁻¹]⁻¹ H(C, b)` the contact forces of [`contact_solve`]
/// (solved once for a force point, used for every response row): `h_ac[j]`
/// the response at `a` to a force at cell j.
pub fn couple(h_ab: C, h_ac: &[C], x: &[C]) -> C {
    h_ab - h_ac.iter().zip(x).map(|(a, x)| a * x).sum::<C>()
}

/// `[H(C, C) + K_c⁻¹]⁻¹ h` by LU: the contact forces (per unit force at the
/// drive, with the sign of the springs' reaction) that a free response `h`
/// at the cells calls for. Solved as `k (I + k H(C, C))⁻¹ h` with the
/// cells' one spring `k`, so that neither a soft nor a stiff patch
/// overflows.
pub fn contact_solve(mut h_cc: DMatrix<C>, spring: C, h: &[C]) -> Option<Vec<C>> {
    h_cc *= spring;
    for i in 0..h_cc.nrows() {
        h_cc[(i, i)] += C::new(1.0, 0.0);
    }
    let lu = h_cc.lu();
    let rhs = nalgebra::DVector::from_column_slice(h) * spring;
    let x = lu.solve(&rhs)?;
    x.iter()
        .all(|v| v.re.is_finite() && v.im.is_finite())
        .then(|| x.iter().copied().collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cells_tile_the_patch_and_the_edges_are_outside() {
        let c = ContactParams::default();
        let plate = PlateParams::reference();
        let patch = c.plate_patch(&plate);
        assert_eq!(patch.cells.len(), 80);
        let area: f64 = patch.area_m2 * patch.cells.len() as f64;
        assert!((area - c.length_m * c.width_m).abs() < 1e-15);
        let xs: Vec<f64> = patch.cells[..10].iter().map(|c| c.circ).collect();
        assert!((xs[0] + 0.045).abs() < 1e-15 && (xs[9] - 0.045).abs() < 1e-15);
        for cell in &patch.cells {
            assert!(c.plate_inside(
                &plate,
                PlatePoint {
                    x_m: cell.circ,
                    y_m: cell.trans_m
                }
            ));
        }
        let edge = PlatePoint {
            x_m: 0.05,
            y_m: 0.095,
        };
        assert!(!c.plate_inside(&plate, edge));
        let ring = RingParams::reference();
        assert!(c.ring_inside(&ring, 270f64.to_radians()));
        assert!(!c.ring_inside(&ring, c.ring_loaded_drive_deg().to_radians()));
        assert!((c.ring_loaded_drive_deg() - 49.0).abs() < 1e-12);
        assert!((c.plate_loaded_drive_x_m(&plate) - 139.0 * plate.lx_m / 360.0).abs() < 1e-15);
    }

    #[test]
    fn one_cell_coupling_is_the_scalar_formula() {
        // One spring k between a and b through a cell c: H_L = H_ab − H_ac
        // H_cb / (H_cc + 1/k), by hand.
        let (hab, hac, hcb, hcc) = (
            C::new(1.0, -0.2),
            C::new(0.3, 0.1),
            C::new(-0.2, 0.4),
            C::new(0.7, -0.3),
        );
        let k = C::new(2.0, 0.5);
        let x = contact_solve(DMatrix::from_element(1, 1, hcc), k, &[hcb]).unwrap();
        let got = couple(hab, &[hac], &x);
        let want = hab - hac * hcb / (hcc + C::new(1.0, 0.0) / k);
        assert!((got - want).norm() < 1e-15);
    }
}
