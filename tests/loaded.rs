//! The loaded tire (docs/model.md §10): the receptance coupling against
//! scalar formulas and the free tire's own sums, the limits of the contact
//! stiffness, the modes a point contact cannot move, modal against
//! receptance coupling, reciprocity, refinement of the patch, and hostile
//! input on the command line.

use crate::common::tiresweep;
use num_complex::Complex64 as C;
use tiresweep::loaded::modes::{self, Member};
use tiresweep::loaded::Loaded;
use tiresweep::model::contact::{Cell, ContactParams};
use tiresweep::model::plate::{Basis, PlateParams, PlatePoint};
use tiresweep::model::ring::{PressureForm, RingParams, RingPoints};
use tiresweep::model::rolling::Rotation;
use tiresweep::problem::{Model, Order, PlateProblem, Problem, RingProblem};
use tiresweep::sweep::cpu::CpuBackend;

const TAU: f64 = 2.0 * std::f64::consts::PI;
const BUDGET: u128 = 1 << 32;

fn ring(n_max: Order, drive_deg: f64, resp_deg: f64, rot: Rotation) -> Model {
    Model::Ring(RingProblem {
        params: RingParams::reference(),
        form: PressureForm::Prestress,
        n_max,
        points: RingPoints {
            drive_rad: drive_deg.to_radians(),
            resp_rad: resp_deg.to_radians(),
        },
        rotation: rot,
    })
}

fn plate(m_max: Order, n_max: usize, drive: (f64, f64), resp: (f64, f64), rot: Rotation) -> Model {
    Model::Plate(PlateProblem {
        params: PlateParams::reference(),
        m_max,
        n_max,
        n_tol: None,
        basis: Basis::Full,
        drive: PlatePoint {
            x_m: drive.0,
            y_m: drive.1,
        },
        resp: PlatePoint {
            x_m: resp.0,
            y_m: resp.1,
        },
        rotation: rot,
    })
}

fn contact(cells_x: usize, cells_y: usize, kc: f64) -> ContactParams {
    ContactParams {
        loaded: true,
        cells_x,
        cells_y,
        kc_n_m3: kc,
        ..ContactParams::default()
    }
}

/// The free mobility through the established path (`Problem`).
fn free(model: Model, ws: &[f64]) -> Vec<C> {
    Problem::new(model, BUDGET)
        .unwrap()
        .evaluate(&mut CpuBackend, ws, &|_| {})
        .unwrap()
}

fn omegas(fmax: f64, n: usize) -> Vec<f64> {
    (1..=n).map(|k| TAU * fmax * k as f64 / n as f64).collect()
}

fn worst(a: &[C], b: &[C]) -> f64 {
    let scale = b.iter().map(|v| v.norm()).fold(0.0, f64::max);
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).norm() / scale)
        .fold(0.0, f64::max)
}

fn speed(v_km_h: f64, radius: f64) -> Rotation {
    Rotation::from_speed(v_km_h, radius, 1.0)
}

#[test]
fn a_vanishing_contact_stiffness_gives_the_free_tire() {
    // k_c = 1e-6 N/m³ through the coupling (no short cut): every model,
    // truncated and exact, at rest and at speed, point and transfer.
    let ws = omegas(1200.0, 40);
    let lx = PlateParams::reference().lx_m;
    let a = RingParams::reference().a_m;
    let cases = [
        ring(Order::Finite(60), 60.0, 60.0, Rotation::REST),
        ring(Order::Exact, 60.0, 100.0, Rotation::REST),
        ring(Order::Finite(60), 60.0, 20.0, speed(80.0, a)),
        ring(Order::Exact, 60.0, 100.0, speed(-60.0, a)),
        plate(
            Order::Finite(200),
            8,
            (0.7, 0.095),
            (0.7, 0.095),
            Rotation::REST,
        ),
        plate(Order::Exact, 8, (0.7, 0.05), (0.3, 0.12), Rotation::REST),
        plate(
            Order::Finite(200),
            6,
            (0.7, 0.05),
            (0.4, 0.12),
            speed(90.0, lx / TAU),
        ),
        plate(
            Order::Exact,
            6,
            (0.7, 0.05),
            (0.4, 0.12),
            speed(90.0, lx / TAU),
        ),
    ];
    for m in cases {
        let l = Loaded::new(m, contact(4, 3, 1e-6)).unwrap();
        let yl = l.mobilities(&ws, &|_| {}).unwrap();
        let yf = free(m, &ws);
        let e = worst(&yl, &yf);
        assert!(
            e < 1e-12,
            "{}: loaded with k_c = 1e-6 vs free: {e:.2e}",
            m.label()
        );
    }
}

#[test]
fn a_soft_patch_leaves_the_free_modes_where_they_are() {
    // The loaded modes under k_c from 1e-250 to 1 N/m³: each the free mode it
    // comes from shifted by first-order perturbation, k Σ_c φ_r(c)² (mass
    // normalised shapes; the pairs split even and odd about the patch): the
    // modal coupling to 1e-12 of λ, the determinant's zero to 1e-6 of the
    // shift or 1e-12 of λ (within that of a pole it is the pole), finite, and confirmed on the
    // determinant (which must not overflow: K_c⁻¹ is up to 1e250 m/N a cell).
    for kc in [1e-250, 1e-6, 1.0] {
        for m in [
            ring(Order::Finite(60), 60.0, 60.0, Rotation::REST),
            plate(
                Order::Finite(120),
                5,
                (0.69, 0.07),
                (0.69, 0.07),
                Rotation::REST,
            ),
        ] {
            let l = Loaded::patch_only(m, contact(4, 3, kc)).unwrap();
            let found = modes::loaded_modes(&l, 1500.0, &|_, _| {}).unwrap();
            assert!(found.loaded.len() > 10);
            let patch = l.patch();
            let ly = match &m {
                Model::Plate(p) => p.params.ly_m,
                Model::Ring(_) => 1.0,
            };
            for lm in &found.loaded {
                let fm = &found.free[lm.free];
                let shift: C = patch
                    .cells
                    .iter()
                    .map(|c| {
                        let phi = fm.shape(c.circ, found.centre, c.trans_m, ly);
                        patch.spring * phi * phi
                    })
                    .sum();
                let want = fm.lambda + shift;
                let e = (lm.lambda - want).norm();
                // The eigenvalues of the coupled block carry the rounding of
                // its largest; the determinant's zero resolves the shift.
                assert!(
                    e < 1e-12 * want.norm(),
                    "{} k_c {kc}: {e:.1e} (shift {:.1e})",
                    m.label(),
                    shift.norm()
                );
                let Some(d) = lm.det_lambda else {
                    // A node at every cell (the ring's rotation).
                    assert!(shift.norm() <= 1e-14 * want.norm(), "{}", m.label());
                    continue;
                };
                assert!(d.re.is_finite() && d.im.is_finite());
                let e = (d - want).norm();
                assert!(
                    e <= 1e-6 * shift.norm() + 1e-12 * want.norm(),
                    "{} k_c {kc} det: {e:.1e} (shift {:.1e})",
                    m.label(),
                    shift.norm()
                );
            }
        }
    }
}

#[test]
fn one_and_two_cells_are_the_scalar_and_two_by_two_formulas() {
    // The free receptances each from the model's established sums (a
    // Problem per pair), coupled by hand.
    let ws = omegas(900.0, 12);
    let m = plate(
        Order::Finite(150),
        6,
        (0.6, 0.07),
        (0.9, 0.12),
        Rotation::REST,
    );
    let mut c = contact(1, 1, 4.4e8);
    c.plate_centre_x_m = 0.1;
    let l = Loaded::new(m, c).unwrap();
    let cell = l.patch().cells[0];
    let h = |d: (f64, f64), r: (f64, f64)| -> Vec<C> {
        let mm = plate(Order::Finite(150), 6, d, r, Rotation::REST);
        free(mm, &ws)
            .into_iter()
            .zip(&ws)
            .map(|(y, &w)| y / C::new(0.0, w))
            .collect()
    };
    let (b, a, cc) = ((0.6, 0.07), (0.9, 0.12), (cell.circ, cell.trans_m));
    let (hab, hac, hcb, hcc) = (h(b, a), h(cc, a), h(b, cc), h(cc, cc));
    let k = l.patch().spring;
    let want: Vec<C> = (0..ws.len())
        .map(|i| C::new(0.0, ws[i]) * (hab[i] - hac[i] * hcb[i] / (hcc[i] + 1.0 / k)))
        .collect();
    let got = l.mobilities(&ws, &|_| {}).unwrap();
    let e = worst(&got, &want);
    assert!(e < 1e-12, "one cell: {e:.2e}");
    // Two cells along the ring: the 2×2 inverse written out.
    let m = ring(Order::Finite(80), 60.0, 120.0, Rotation::REST);
    let mut c = contact(2, 1, 4.4e8);
    c.length_m = 0.05;
    let l = Loaded::new(m, c).unwrap();
    let cells = l.patch().cells;
    let hr = |d: f64, r: f64| -> Vec<C> {
        free(
            ring(
                Order::Finite(80),
                d.to_degrees(),
                r.to_degrees(),
                Rotation::REST,
            ),
            &ws,
        )
        .into_iter()
        .zip(&ws)
        .map(|(y, &w)| y / C::new(0.0, w))
        .collect()
    };
    let (a, b) = (120f64.to_radians(), 60f64.to_radians());
    let (c1, c2) = (cells[0].circ, cells[1].circ);
    let k = l.patch().spring;
    let (hab, ha1, ha2, h1b, h2b) = (hr(b, a), hr(c1, a), hr(c2, a), hr(b, c1), hr(b, c2));
    let (h11, h12, h21, h22) = (hr(c1, c1), hr(c2, c1), hr(c1, c2), hr(c2, c2));
    let want: Vec<C> = (0..ws.len())
        .map(|i| {
            let (p, q, r, s) = (h11[i] + 1.0 / k, h12[i], h21[i], h22[i] + 1.0 / k);
            let det = p * s - q * r;
            let x1 = (s * h1b[i] - q * h2b[i]) / det;
            let x2 = (-r * h1b[i] + p * h2b[i]) / det;
            C::new(0.0, ws[i]) * (hab[i] - ha1[i] * x1 - ha2[i] * x2)
        })
        .collect();
    let got = l.mobilities(&ws, &|_| {}).unwrap();
    let e = worst(&got, &want);
    assert!(e < 1e-12, "two cells: {e:.2e}");
}

/// The loaded receptance `H_L(q ← p)` coupled here from free receptances
/// `free(from, to)` (m/N) between the points and the patch's cells:
/// `H(q, p) − H(q, C) [H(C, C) + K_c⁻¹]⁻¹ H(C, p)`.
fn coupled_here(l: &Loaded, p: Cell, q: Cell, free: &dyn Fn(Cell, Cell) -> C) -> C {
    let patch = l.patch();
    let cells = &patch.cells;
    let np = cells.len();
    let mut a = nalgebra::DMatrix::from_fn(np, np, |i, j| free(cells[j], cells[i]));
    for i in 0..np {
        a[(i, i)] += C::new(1.0, 0.0) / patch.spring;
    }
    let h_cp = nalgebra::DVector::from_fn(np, |i, _| free(p, cells[i]));
    let x = a.lu().solve(&h_cp).unwrap();
    free(p, q) - (0..np).map(|j| free(cells[j], q) * x[j]).sum::<C>()
}

#[test]
fn loaded_transfer_receptances_match_a_coupling_of_unfolded_direct_sums() {
    // The engine's loaded transfer receptance (its kernel folds ±ξ at rest
    // and sums each distinct separation once) against a coupling written
    // here over the free sums of docs/model.md §9 (tests/rolling.rs), each
    // pair summed as it is, no fold: at rest and at ±100 km/h, ring and
    // plate, both directions of the pair. The wrong variant, the at-rest
    // fold (H(ξ) = H(−ξ), and the plate's y swap) applied at speed, fails
    // the same comparison.
    use crate::rolling::{plate_direct, ring_direct};
    let ws = omegas(800.0, 12);
    let a = RingParams::reference().a_m;
    let q = PlateParams::reference();
    let c = contact(5, 3, 4.4e8);
    for v in [0.0, 100.0, -100.0] {
        let r_rot = speed(v, a);
        let p_rot = speed(v, q.lx_m / TAU);
        let models = [
            ring(Order::Finite(60), 40.0, 130.0, r_rot),
            ring(Order::Finite(60), 130.0, 40.0, r_rot),
            plate(Order::Finite(60), 4, (0.5, 0.06), (1.1, 0.13), p_rot),
            plate(Order::Finite(60), 4, (1.1, 0.13), (0.5, 0.06), p_rot),
        ];
        for m in models {
            let l = Loaded::new(m, c).unwrap();
            let h = l
                .receptances(&[(l.drive(), l.resp())], &ws, &|_| {})
                .unwrap();
            let period = match m {
                Model::Ring(_) => TAU,
                Model::Plate(_) => q.lx_m,
            };
            for fold in [false, true] {
                let mut worst = 0.0f64;
                for (k, &w) in ws.iter().enumerate() {
                    let free = |from: Cell, to: Cell| {
                        let mut d = (to.circ - from.circ).rem_euclid(period);
                        let (mut y0, mut y1) = (from.trans_m, to.trans_m);
                        if fold {
                            d = d.min(period - d);
                            if y1 < y0 {
                                std::mem::swap(&mut y0, &mut y1);
                            }
                        }
                        match m {
                            Model::Ring(r) => ring_direct(
                                &r.params,
                                60,
                                d,
                                r.rotation.omega_rad_s,
                                r.rotation.hoop_fraction,
                                w,
                                1.0,
                                1.0,
                            ),
                            Model::Plate(p) => plate_direct(
                                &p.params,
                                60,
                                4,
                                d,
                                (y0, y1),
                                p.rotation.omega_rad_s,
                                w,
                                1.0,
                            ),
                        }
                    };
                    let mine = coupled_here(&l, l.drive(), l.resp(), &free);
                    worst = worst.max((h[0][k] - mine).norm() / mine.norm());
                }
                match (fold, v == 0.0) {
                    (false, _) | (true, true) => assert!(
                        worst < 1e-10,
                        "{} at {v} km/h, fold {fold}: {worst:.2e}",
                        m.label()
                    ),
                    (true, false) => {
                        println!(
                            "{} at {v} km/h, the at-rest fold at speed: {worst:.2e} off",
                            m.label()
                        );
                        assert!(
                            worst > 1e-3,
                            "{} at {v} km/h: the fold must be wrong at speed ({worst:.2e})",
                            m.label()
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn refining_the_patch_converges() {
    // The ring's patch cut into 4, 8, 16, 32, 64 cells, and the plate's into
    // 2×2, 4×4, 8×8: the change of the loaded FRF per refinement falls.
    let ws = omegas(1500.0, 60);
    let m = ring(Order::Exact, 60.0, 60.0, Rotation::REST);
    let ys: Vec<Vec<C>> = [4, 8, 16, 32, 64]
        .iter()
        .map(|&n| {
            Loaded::new(m, contact(n, 1, 4.4e8))
                .unwrap()
                .mobilities(&ws, &|_| {})
                .unwrap()
        })
        .collect();
    let changes: Vec<f64> = ys.windows(2).map(|w| worst(&w[1], &w[0])).collect();
    println!(
        "ring: change per refinement 4→8→16→32→64: {:?}",
        changes
            .iter()
            .map(|c| format!("{c:.2e}"))
            .collect::<Vec<_>>()
    );
    for w in changes.windows(2) {
        assert!(w[1] < 0.6 * w[0], "ring: {changes:?}");
    }
    let m = plate(
        Order::Exact,
        10,
        (0.69, 0.095),
        (0.69, 0.095),
        Rotation::REST,
    );
    let ys: Vec<Vec<C>> = [2, 4, 8]
        .iter()
        .map(|&n| {
            Loaded::new(m, contact(n, n, 4.4e8))
                .unwrap()
                .mobilities(&ws, &|_| {})
                .unwrap()
        })
        .collect();
    let changes: Vec<f64> = ys.windows(2).map(|w| worst(&w[1], &w[0])).collect();
    println!(
        "plate: change per refinement 2x2→4x4→8x8: {:?}",
        changes
            .iter()
            .map(|c| format!("{c:.2e}"))
            .collect::<Vec<_>>()
    );
    assert!(changes[1] < 0.6 * changes[0], "plate: {changes:?}");
}

/// `Σ_r R_r / (Λ_r − λ)` of a modal set: the free point receptance at a
/// complex `λ`, from the modal form (independent of the contact code).
fn modal_receptance(set: &tiresweep::modal::ModalSet, lambda: C) -> (C, C) {
    let (mut h, mut dh) = (C::new(0.0, 0.0), C::new(0.0, 0.0));
    for r in 0..set.len() {
        let d = set.pole(r) - lambda;
        h += set.residue(r) / d;
        dh += set.residue(r) / (d * d);
    }
    (h, dh)
}

#[test]
fn a_stiff_point_contact_puts_the_loaded_modes_at_the_anti_resonances() {
    // One cell, k_c → ∞: the loaded tire's natural frequencies are the zeros
    // of the free point receptance at the contact, found here by Newton on
    // the modal sum of the same truncation; the modes odd about the contact
    // keep their frequency exactly.
    let fmax = 900.0;
    for m in [
        ring(Order::Finite(100), 60.0, 60.0, Rotation::REST),
        plate(
            Order::Finite(120),
            5,
            (0.69, 0.07),
            (0.69, 0.07),
            Rotation::REST,
        ),
    ] {
        let mut c = contact(1, 1, 1e20);
        c.length_m = 0.01;
        c.width_m = 0.01;
        let l = Loaded::new(m, c).unwrap();
        let cell = l.patch().cells[0];
        let at_contact = match m {
            Model::Ring(mut r) => {
                r.points = RingPoints {
                    drive_rad: cell.circ,
                    resp_rad: cell.circ,
                };
                Model::Ring(r)
            }
            Model::Plate(mut p) => {
                p.drive = PlatePoint {
                    x_m: cell.circ,
                    y_m: cell.trans_m,
                };
                p.resp = p.drive;
                Model::Plate(p)
            }
        };
        let set = Problem::new(at_contact, BUDGET)
            .unwrap()
            .into_modal_set()
            .unwrap();
        let found = modes::loaded_modes(&l, fmax, &|_, _| {}).unwrap();
        let mut zeros = 0;
        for lm in &found.loaded {
            let fm = &found.free[lm.free];
            match lm.det_lambda {
                None => {
                    // A node at the contact: the free pole, exactly.
                    assert_eq!(lm.lambda, fm.lambda, "{}", m.label());
                    assert!(
                        fm.member == Member::Odd
                            || fm.shape(cell.circ, found.centre, cell.trans_m, 0.19)
                                == C::new(0.0, 0.0)
                    );
                }
                Some(d) => {
                    // Newton on the modal sum from the loaded value.
                    let mut x = d;
                    for _ in 0..30 {
                        let (h, dh) = modal_receptance(&set, x);
                        let step = h / dh;
                        x -= step;
                        if step.norm() < 1e-14 * x.norm() {
                            break;
                        }
                    }
                    let (h, _) = modal_receptance(&set, x);
                    assert!(h.norm() < 1e-12 * modal_receptance(&set, x * 1.01).0.norm());
                    let e = (x - d).norm() / d.norm();
                    assert!(
                        e < 1e-8,
                        "{}: det zero {d} vs anti-resonance {x}: {e:.2e}",
                        m.label()
                    );
                    // Modal coupling (kept modes and residual) is close too.
                    let e = (lm.lambda - d).norm() / d.norm();
                    assert!(e < 1e-3, "{}: modal coupling {e:.2e}", m.label());
                    zeros += 1;
                }
            }
        }
        assert!(zeros >= 5, "{}: {zeros} anti-resonances", m.label());
        // The odd members all kept their poles.
        let odd_moved = found
            .loaded
            .iter()
            .filter(|lm| {
                found.free[lm.free].member == Member::Odd && lm.lambda != found.free[lm.free].lambda
            })
            .count();
        assert_eq!(odd_moved, 0, "{}", m.label());
    }
}

#[test]
fn the_plates_even_transverse_orders_do_not_move_under_a_row_on_the_centre_line() {
    // A patch of one row of cells on y = l_y/2: the even n (odd about the
    // tread centre) have a node at every cell.
    let m = plate(
        Order::Finite(100),
        6,
        (0.69, 0.07),
        (0.69, 0.07),
        Rotation::REST,
    );
    let l = Loaded::new(m, contact(6, 1, 4.4e8)).unwrap();
    let found = modes::loaded_modes(&l, 1200.0, &|_, _| {}).unwrap();
    let mut even = 0;
    for lm in &found.loaded {
        let fm = &found.free[lm.free];
        if fm.trans.is_multiple_of(2) {
            assert_eq!(lm.lambda, fm.lambda, "(m, n) = ({}, {})", fm.circ, fm.trans);
            assert!(lm.det_lambda.is_none());
            even += 1;
        }
    }
    assert!(even >= 4, "{even} even-n modes below 1200 Hz");
    // And the odd orders did move.
    assert!(found.loaded.iter().any(|lm| found.free[lm.free].trans == 1
        && (lm.lambda - found.free[lm.free].lambda).norm() > 1.0));
}

#[test]
fn modal_coupling_and_receptance_coupling_agree() {
    // The loaded FRF from the modal coupling's eigenpairs (Σ_k (φ_a·v_k)
    // (φ_b·v_k) / (vₖᵀvₖ (λ_k − ω²)) plus the static residual of the free
    // modes not kept) against the receptance coupling, below half the
    // listing's top; and every loaded mode against the determinant's zero.
    let fmax = 1500.0;
    for m in [
        ring(Order::Finite(100), 60.0, 95.0, Rotation::REST),
        plate(
            Order::Finite(200),
            6,
            (0.69, 0.07),
            (0.8, 0.12),
            Rotation::REST,
        ),
    ] {
        let l = Loaded::new(m, contact(6, 4, 4.4e8)).unwrap();
        let found = modes::loaded_modes(&l, 1e9_f64.min(fmax * 4.0), &|_, _| {}).unwrap();
        let worst_det = found
            .loaded
            .iter()
            .filter_map(|lm| lm.det_lambda.map(|d| (lm.lambda - d).norm() / d.norm()))
            .fold(0.0, f64::max);
        println!(
            "{}: worst |λ_modal − λ_det| / |λ_det| = {worst_det:.2e}",
            m.label()
        );
        assert!(worst_det < 1e-5, "{}: {worst_det:.2e}", m.label());
        let (a, b) = (l.resp(), l.drive());
        let ly = 0.19;
        let ws = omegas(fmax / 2.0, 25);
        let static_ab = |w: f64| {
            // The free modes not kept, quasi-statically: H(a,b; 0) less the
            // kept modes' share.
            let h0 = free_receptance_at_zero(m);
            let kept: C = found
                .free
                .iter()
                .map(|fm| {
                    fm.shape(a.circ, found.centre, a.trans_m, ly)
                        * fm.shape(b.circ, found.centre, b.trans_m, ly)
                        / fm.lambda
                })
                .sum();
            let _ = w;
            h0 - kept
        };
        let modal: Vec<C> = ws
            .iter()
            .map(|&w| {
                let sum: C = found
                    .loaded
                    .iter()
                    .map(|lm| {
                        let pa: C = lm
                            .vector
                            .iter()
                            .zip(&found.free)
                            .map(|(v, f)| v * f.shape(a.circ, found.centre, a.trans_m, ly))
                            .sum();
                        let pb: C = lm
                            .vector
                            .iter()
                            .zip(&found.free)
                            .map(|(v, f)| v * f.shape(b.circ, found.centre, b.trans_m, ly))
                            .sum();
                        let vv: C = lm.vector.iter().map(|v| v * v).sum();
                        pa * pb / (vv * (lm.lambda - w * w))
                    })
                    .sum();
                C::new(0.0, w) * (sum + static_ab(w))
            })
            .collect();
        let direct = l.mobilities(&ws, &|_| {}).unwrap();
        let e = worst(&modal, &direct);
        println!(
            "{}: loaded FRF, modal coupling vs receptance coupling below {} Hz: {e:.2e}",
            m.label(),
            fmax / 2.0
        );
        assert!(e < 2e-3, "{}: {e:.2e}", m.label());
    }
}

fn free_receptance_at_zero(m: Model) -> C {
    // The static flexibility from the modal set, Σ R / Λ.
    let set = Problem::new(m, BUDGET).unwrap().into_modal_set().unwrap();
    (0..set.len()).map(|r| set.residue(r) / set.pole(r)).sum()
}

#[test]
fn the_contact_greens_functions_are_the_free_receptances_between_cells() {
    // H(C_i ← C_j) against a Problem per pair (the established sums, which
    // fold nothing), at rest exact in m and at speed, each pair and its
    // swap checked on its own (the kernel's fold of ±ξ at rest would make
    // a symmetry loop over its own output hold by construction).
    let ws = omegas(800.0, 8);
    let lx = PlateParams::reference().lx_m;
    for m in [
        plate(Order::Exact, 8, (0.7, 0.095), (0.7, 0.095), Rotation::REST),
        plate(
            Order::Finite(150),
            6,
            (0.7, 0.095),
            (0.7, 0.095),
            speed(70.0, lx / TAU),
        ),
    ] {
        let l = Loaded::patch_only(m, contact(3, 2, 4.4e8)).unwrap();
        let g = l.green(&ws, &|_| {}).unwrap();
        let cells = l.patch().cells;
        let np = cells.len();
        for (i, j) in [(0, 0), (0, 5), (5, 0), (2, 3), (3, 2), (4, 1), (1, 4)] {
            let (ci, cj) = (cells[i], cells[j]);
            let mm = match m {
                Model::Plate(mut p) => {
                    p.drive = PlatePoint {
                        x_m: cj.circ,
                        y_m: cj.trans_m,
                    };
                    p.resp = PlatePoint {
                        x_m: ci.circ,
                        y_m: ci.trans_m,
                    };
                    Model::Plate(p)
                }
                _ => unreachable!(),
            };
            let want: Vec<C> = free(mm, &ws)
                .into_iter()
                .zip(&ws)
                .map(|(y, &w)| y / C::new(0.0, w))
                .collect();
            let got: Vec<C> = (0..ws.len())
                .map(|k| g[(i * np + j) * ws.len() + k])
                .collect();
            let e = worst(&got, &want);
            assert!(e < 1e-12, "{} cells ({i}, {j}): {e:.2e}", m.label());
        }
    }
}

#[test]
fn hostile_contact_input_is_refused_by_name_with_no_output() {
    let dir = tempfile::tempdir().unwrap();
    // (file, the name and the reason the message gives, which commands
    // refuse it: s = sweep --loaded, m = modes --loaded, c = contact on the
    // ring, p = contact on the plate).
    let cases: [(&str, &str, &str, &str); 12] = [
        (
            "[contact]\nwidth_m = 0.3\n",
            "contact.width_m",
            "wider than the tread",
            "smp",
        ),
        (
            "[contact]\nlength_m = 2.0\n",
            "contact.length_m",
            "circumference",
            "smcp",
        ),
        (
            "[contact]\ncells_x = 0\n",
            "contact.cells_x",
            "at least 1",
            "smcp",
        ),
        (
            "[contact]\ncells_y = 0\n",
            "contact.cells_y",
            "at least 1",
            "smcp",
        ),
        (
            "[contact]\ncells_y = 1000\n",
            "contact.cells_x × contact.cells_y",
            "4096",
            "smp",
        ),
        (
            "[contact]\nkc_n_m3 = -4e8\n",
            "contact.kc_n_m3",
            "> 0",
            "smcp",
        ),
        (
            "[contact]\nkc_n_m3 = 1e31\n",
            "contact.kc_n_m3",
            "at most",
            "smcp",
        ),
        ("[contact]\neta_kc = nan\n", "contact.eta_kc", "", "smcp"),
        (
            "[contact]\nring_centre_deg = 1e17\n",
            "contact.ring_centre_deg",
            "within one turn",
            "smcp",
        ),
        (
            "[contact]\nplate_centre_x_m = nan\n",
            "contact.plate_centre_x_m",
            "finite",
            "smcp",
        ),
        (
            "[contact]\nplate_centre_x_m = 1e17\n",
            "contact.plate_centre_x_m",
            "within one turn",
            "smcp",
        ),
        (
            "[points]\nring_drive_deg = 272.0\n",
            "contact patch",
            "inside",
            "s",
        ),
    ];
    for (k, (toml, name, why, refused_by)) in cases.iter().enumerate() {
        let path = dir.path().join(format!("p{k}.toml"));
        std::fs::write(&path, toml).unwrap();
        for (tag, cmd) in [
            ('s', &["sweep", "--loaded"][..]),
            ('m', &["modes", "--loaded"][..]),
            ('c', &["contact", "--model", "ring"][..]),
            ('p', &["contact", "--bins", "8"][..]),
        ] {
            let out = dir.path().join(format!("out{k}-{tag}"));
            let mut args = cmd.to_vec();
            let (p, o) = (path.display().to_string(), out.display().to_string());
            args.extend(["--params", &p, "--out", &o, "-q"]);
            let r = tiresweep(&args);
            let err = String::from_utf8_lossy(&r.stderr);
            assert!(!err.contains("panicked"), "{err}");
            if !refused_by.contains(tag) {
                // The ring has no width of its own, and the loaded modes
                // and Green's functions take no drive.
                assert!(r.status.success(), "{toml} {cmd:?} refused: {err}");
                continue;
            }
            assert!(!r.status.success(), "{toml} {cmd:?} was accepted");
            assert!(
                err.contains(name) && err.contains(why),
                "{toml} {cmd:?}: {err}"
            );
            assert!(
                !out.exists() || std::fs::read_dir(&out).unwrap().next().is_none(),
                "{toml}: output left"
            );
        }
    }
    // A record shorter than two samples, and a GPU asked for the coupling.
    for (args, says) in [
        (
            &["contact", "--time", "--rate", "10"][..],
            "at least 2 samples",
        ),
        (
            &["sweep", "--loaded", "--backend", "gpu"][..],
            "--backend gpu",
        ),
    ] {
        let mut a = args.to_vec();
        let o = dir.path().join("y").display().to_string();
        a.extend(["--out", &o, "-q"]);
        let r = tiresweep(&a);
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(!r.status.success() && err.contains(says), "{args:?}: {err}");
    }
    // The commands that do not take the loaded tire say so.
    for cmd in [
        &["verify"][..],
        &["truncation"][..],
        &["transient"][..],
        &["map", "line"][..],
    ] {
        let mut args = cmd.to_vec();
        let o = dir.path().join("x").display().to_string();
        args.extend(["--loaded", "--out", &o, "-q"]);
        let r = tiresweep(&args);
        let err = String::from_utf8_lossy(&r.stderr);
        assert!(
            !r.status.success() && err.contains("--loaded"),
            "{cmd:?}: {err}"
        );
    }
}

#[test]
fn sweep_and_modes_loaded_write_both_curves_and_the_split_pairs() {
    let dir = tempfile::tempdir().unwrap();
    let o = |n: &str| dir.path().join(n).display().to_string();
    let small = [
        "--bins", "81", "--fmax", "600", "--m-max", "150", "--n-max", "6", "-q",
    ];
    let mut args = vec!["sweep", "--loaded", "--out"];
    let so = o("sweep");
    args.push(&so);
    args.extend_from_slice(&small);
    let r = tiresweep(&args);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    for f in [
        "ring.csv",
        "ring-free.csv",
        "plate.csv",
        "plate-free.csv",
        "mobility.png",
    ] {
        assert!(dir.path().join("sweep").join(f).exists(), "{f}");
    }
    let text = std::fs::read_to_string(dir.path().join("sweep").join("plate.csv")).unwrap();
    assert!(
        text.contains("# contact: loaded: patch 0.1 m by 0.11 m"),
        "{text:.900}"
    );
    assert!(
        text.contains("# drive_note: loaded: the default drive moved 139 deg"),
        "{text:.1500}"
    );
    // The CSV's values are Loaded::mobilities at the moved drive (139/360 l_x).
    let lx = PlateParams::reference().lx_m;
    let m = plate(
        Order::Finite(150),
        6,
        (139.0 * lx / 360.0, 0.095),
        (139.0 * lx / 360.0, 0.095),
        Rotation::REST,
    );
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("freq"))
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    let ws: Vec<f64> = rows
        .iter()
        .skip(1)
        .step_by(10)
        .map(|r| TAU * r[0])
        .collect();
    let y = Loaded::new(
        m,
        ContactParams {
            loaded: true,
            ..Default::default()
        },
    )
    .unwrap()
    .mobilities(&ws, &|_| {})
    .unwrap();
    for (r, v) in rows.iter().skip(1).step_by(10).zip(&y) {
        assert!(
            (C::new(r[1], r[2]) - v).norm() <= 1e-12 * v.norm(),
            "{} Hz",
            r[0]
        );
    }
    let mo = o("modes");
    let r = tiresweep(&[
        "modes", "--loaded", "--fmax", "400", "--m-max", "150", "--n-max", "6", "--out", &mo, "-q",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let table = String::from_utf8_lossy(&r.stdout);
    assert!(table.contains("split pairs"), "{table}");
    assert!(table.contains("ring n = 2 flexural: even"), "{table}");
    assert!(table.contains("plate (m, n) = 1, 1 -: even"), "{table}");
    // The even (2, 1) labels no loaded mode (the one of its rank is mostly
    // (3, 1)): said so.
    assert!(
        table.contains("plate: the dominant free mode of no loaded mode: 2,1 even"),
        "{table}"
    );
    let csv = std::fs::read_to_string(dir.path().join("modes").join("modes-loaded.csv")).unwrap();
    assert!(csv.contains(",share,second_circ_order,second_trans_order,second_branch,second_share,continuation_circ_order,"));
    assert!(csv.contains("# labels: "));
    for f in ["modes-loaded.csv", "modes.csv", "modes.png"] {
        assert!(dir.path().join("modes").join(f).exists(), "{f}");
    }
}

#[test]
fn the_contact_command_writes_the_greens_functions_and_impulse_responses() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().join("c").display().to_string();
    let r = tiresweep(&[
        "contact",
        "--bins",
        "64",
        "--fmax",
        "800",
        "--m-max",
        "150",
        "--n-max",
        "5",
        "--time",
        "--duration",
        "0.4",
        "--rate",
        "8000",
        "--out",
        &o,
        "-q",
    ]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let d = dir.path().join("c");
    let bytes = std::fs::read(d.join("contact-green.npy")).unwrap();
    let npy = npyz::NpyFile::new(&bytes[..]).unwrap();
    assert_eq!(npy.shape(), &[80, 80, 64]);
    let h: Vec<C> = npy.into_vec().unwrap();
    // One entry against the free model at those cells.
    let cells = Loaded::patch_only(
        plate(
            Order::Finite(150),
            5,
            (0.0, 0.095),
            (0.0, 0.095),
            Rotation::REST,
        ),
        ContactParams {
            loaded: true,
            ..Default::default()
        },
    )
    .unwrap()
    .patch()
    .cells;
    let (i, j, k) = (13, 47, 20);
    let f = 800.0 * k as f64 / 63.0;
    let mm = plate(
        Order::Finite(150),
        5,
        (cells[j].circ, cells[j].trans_m),
        (cells[i].circ, cells[i].trans_m),
        Rotation::REST,
    );
    let want = free(mm, &[TAU * f])[0] / C::new(0.0, TAU * f);
    assert!((h[(i * 80 + j) * 64 + k] - want).norm() < 1e-12 * want.norm());
    let cells_csv = std::fs::read_to_string(d.join("contact-cells.csv")).unwrap();
    assert_eq!(
        cells_csv.lines().filter(|l| !l.starts_with('#')).count(),
        81
    );
    // The impulse response's transform against the receptance at a
    // resonance-free bin: the viscous equivalent of the time modes and the
    // record's sampling give a few per cent.
    let bytes = std::fs::read(d.join("contact-impulse.npy")).unwrap();
    let npy = npyz::NpyFile::new(&bytes[..]).unwrap();
    assert_eq!(npy.shape(), &[80, 80, 3200]);
    let g: Vec<f64> = npy.into_vec().unwrap();
    let dt = 1.0 / 8000.0;
    let w = TAU * f;
    let series = &g[(i * 80 + j) * 3200..(i * 80 + j + 1) * 3200];
    let hn: C = series
        .iter()
        .enumerate()
        .map(|(n, &v)| v * C::from_polar(dt, -w * n as f64 * dt))
        .sum::<C>()
        - C::new(0.5 * series[0] * dt, 0.0);
    let e = (hn - want).norm() / want.norm();
    println!("impulse response transform vs receptance at {f:.1} Hz: {e:.2e}");
    assert!(e < 0.1, "{e:.2e}: {hn} vs {want}");
}

/// `iω h` at each bin: a receptance as a mobility.
fn times_i_omega(h: &[C], ws: &[f64]) -> Vec<C> {
    h.iter().zip(ws).map(|(h, &w)| C::new(0.0, w) * h).collect()
}

/// `Problem::receptances` of the free tire against the mobilities of the
/// established sums (a modal set at rest, the closed form, the ground-frame
/// sums at speed), one Problem per pair; and of the loaded tire, several
/// pairs at once against each pair's own loaded mobility and, with one
/// cell, against the scalar coupling of free receptances.
#[test]
fn receptances_of_a_problem_match_its_mobilities_and_the_scalar_coupling() {
    use tiresweep::model::contact::Cell;
    let ws = omegas(900.0, 20);
    let rot = Rotation::from_speed(80.0, RingParams::reference().a_m, 1.0);
    let pts = [(30.0, 100.0), (200.0, 40.0), (75.0, 75.0)];
    let cell = |deg: f64| Cell {
        circ: f64::to_radians(deg),
        trans_m: 0.0,
    };
    for (n_max, r) in [
        (Order::Finite(60), Rotation::REST),
        (Order::Exact, Rotation::REST),
        (Order::Finite(60), rot),
        (Order::Exact, rot),
    ] {
        let p = Problem::new(ring(n_max, 0.0, 0.0, r), BUDGET).unwrap();
        let pairs: Vec<(Cell, Cell)> = pts.iter().map(|&(d, q)| (cell(d), cell(q))).collect();
        let h = p.receptances(&pairs, &ws, &|_| {}).unwrap();
        for (k, &(d, q)) in pts.iter().enumerate() {
            let want = free(ring(n_max, d, q, r), &ws);
            let got = times_i_omega(&h[k], &ws);
            let e = worst(&got, &want);
            assert!(
                e < 1e-9,
                "ring {n_max:?} at {} rad/s, pair {k}: {e:.2e}",
                r.omega_rad_s
            );
        }
    }
    let (d, q) = ((0.6, 0.07), (0.9, 0.12));
    for m_max in [Order::Finite(120), Order::Exact] {
        let p = Problem::new(plate(m_max, 6, d, q, Rotation::REST), BUDGET).unwrap();
        let pc = |x: (f64, f64)| Cell {
            circ: x.0,
            trans_m: x.1,
        };
        let h = p
            .receptances(&[(pc(d), pc(q)), (pc(q), pc(q))], &ws, &|_| {})
            .unwrap();
        for (k, (dd, qq)) in [(d, q), (q, q)].into_iter().enumerate() {
            let want = free(plate(m_max, 6, dd, qq, Rotation::REST), &ws);
            let got = times_i_omega(&h[k], &ws);
            let e = worst(&got, &want);
            assert!(e < 1e-9, "plate {m_max:?}, pair {k}: {e:.2e}");
        }
    }
    // Loaded, ten cells: three pairs at once, each against its own run.
    let c = contact(10, 1, 4.4e8);
    let model = ring(Order::Finite(60), 150.0, 150.0, Rotation::REST);
    let lp = Problem::loaded(Loaded::new(model, c).unwrap(), BUDGET).unwrap();
    let pairs: Vec<(Cell, Cell)> = pts.iter().map(|&(d, q)| (cell(d), cell(q))).collect();
    let h = lp.receptances(&pairs, &ws, &|_| {}).unwrap();
    for (k, &(d, q)) in pts.iter().enumerate() {
        let l = Loaded::new(ring(Order::Finite(60), d, q, Rotation::REST), c).unwrap();
        let want = l.mobilities(&ws, &|_| {}).unwrap();
        let got = times_i_omega(&h[k], &ws);
        let e = worst(&got, &want);
        assert!(e < 1e-12, "loaded ring, pair {k}: {e:.2e}");
    }
    // One cell: H_L = H_qp − H_qc H_cp / (H_cc + 1/k) from free receptances.
    let c1 = contact(1, 1, 4.4e8);
    let l1 = Loaded::new(ring(Order::Finite(60), 150.0, 150.0, Rotation::REST), c1).unwrap();
    let cc = l1.patch().cells[0];
    let spring = l1.patch().spring;
    let lp1 = Problem::loaded(l1, BUDGET).unwrap();
    let fp = Problem::new(ring(Order::Finite(60), 0.0, 0.0, Rotation::REST), BUDGET).unwrap();
    let (a, b) = (cell(40.0), cell(250.0));
    let got = &lp1.receptances(&[(a, b)], &ws, &|_| {}).unwrap()[0];
    let f = fp
        .receptances(&[(a, b), (cc, b), (a, cc), (cc, cc)], &ws, &|_| {})
        .unwrap();
    let want: Vec<C> = (0..ws.len())
        .map(|i| f[0][i] - f[1][i] * f[2][i] / (f[3][i] + 1.0 / spring))
        .collect();
    let e = worst(got, &want);
    assert!(e < 1e-12, "one cell, a transfer pair: {e:.2e}");
}

/// The loaded mode at `lambda` from the determinant side, independent of
/// the modal coupling: the null vector `u_C` of `I + k H(C, C; λ)` (free
/// receptances from the modal sets of `Problem`), the radial shape
/// `w(θ) = −k H(θ ← C; λ) u_C` on `grid` angles round the ring, and the
/// power of its Fourier orders `0..=orders` (cosine and sine about the
/// patch centre together). Also the smallest singular value of the
/// contact matrix relative to the largest (≈ 0 at a loaded pole).
fn shape_orders(l: &Loaded, lambda: C, grid: usize, orders: usize) -> (Vec<f64>, f64) {
    let cells = l.patch().cells;
    let spring = l.patch().spring;
    let np = cells.len();
    let receptance = |from: f64, to: f64| {
        let set = Problem::new(
            ring(
                Order::Finite(100),
                from.to_degrees(),
                to.to_degrees(),
                Rotation::REST,
            ),
            BUDGET,
        )
        .unwrap()
        .into_modal_set()
        .unwrap();
        modal_receptance(&set, lambda).0
    };
    let t = nalgebra::DMatrix::from_fn(np, np, |i, j| {
        spring * receptance(cells[j].circ, cells[i].circ)
            + if i == j {
                C::new(1.0, 0.0)
            } else {
                C::new(0.0, 0.0)
            }
    });
    let svd = t.svd(false, true);
    let (k, smallest) = svd
        .singular_values
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(k, s)| (k, *s))
        .unwrap();
    let largest = svd.singular_values.iter().copied().fold(0.0, f64::max);
    let v_t = svd.v_t.unwrap();
    let u_c: Vec<C> = (0..np).map(|j| v_t[(k, j)].conj()).collect();
    let centre = l.contact.ring_centre_deg.to_radians();
    let w: Vec<(f64, C)> = (0..grid)
        .map(|g| {
            let theta = TAU * g as f64 / grid as f64;
            let v: C = (0..np)
                .map(|j| -spring * receptance(cells[j].circ, theta) * u_c[j])
                .sum();
            (theta - centre, v)
        })
        .collect();
    let power = (0..=orders)
        .map(|n| {
            let (mut c, mut s) = (C::new(0.0, 0.0), C::new(0.0, 0.0));
            for &(d, v) in &w {
                c += v * (n as f64 * d).cos();
                s += v * (n as f64 * d).sin();
            }
            c.norm_sqr() + s.norm_sqr()
        })
        .collect();
    (power, smallest / largest)
}

#[test]
fn loaded_modes_are_labelled_by_the_order_their_shape_is_mostly() {
    // The reference ring on the default patch: the even family's loaded
    // modes at 206.2, 244.4, 288.9 and 339.7 Hz are mostly n = 4, 5, 6, 7,
    // one above the order of their rank (3, 4, 5, 6: the continuation
    // label). The dominant order is checked here on the shape from the
    // determinant side (null vector of the contact matrix, Fourier orders
    // of the radial shape round the ring), not on the modal coupling's
    // eigenvector; filling the label by rank fails it.
    let m = ring(Order::Finite(100), 150.0, 150.0, Rotation::REST);
    let l = Loaded::new(
        m,
        ContactParams {
            loaded: true,
            ..ContactParams::default()
        },
    )
    .unwrap();
    let found = modes::loaded_modes(&l, 1000.0, &|_, _| {}).unwrap();
    let rows = tiresweep::modes::loaded_rows(&found);
    let mut checked = 0;
    for (lm, row) in found.loaded.iter().zip(&rows) {
        let f = freq_of(lm.det_lambda.unwrap_or(lm.lambda));
        if !(200.0..350.0).contains(&f) || row.label.member != "even" {
            continue;
        }
        let (power, sv) = shape_orders(&l, lm.det_lambda.unwrap(), 120, 20);
        assert!(
            sv < 1e-9,
            "{f:.1} Hz: contact matrix not singular ({sv:.1e})"
        );
        let dominant = (0..power.len())
            .max_by(|&a, &b| power[a].total_cmp(&power[b]))
            .unwrap();
        assert_eq!(
            row.label.circ_order, dominant,
            "{f:.1} Hz: labelled n = {} (share {:.2}), the shape is mostly n = {dominant}",
            row.label.circ_order, row.label.share
        );
        // The case where the labels differ: the rank is one order lower.
        assert_eq!(row.continuation.circ_order + 1, dominant, "{f:.1} Hz");
        assert!(row.label.share > row.continuation.share, "{f:.1} Hz");
        assert!(row
            .second
            .as_ref()
            .is_some_and(|s| s.share <= row.label.share));
        assert!(
            row.shift_hz() < 0.0,
            "{f:.1} Hz: the dominant free mode lies above"
        );
        checked += 1;
    }
    assert_eq!(checked, 4, "even loaded modes between 200 and 350 Hz");
    // An order left without a loaded mode is reported: the even n = 3.
    let (none, _) = tiresweep::modes::unmatched(&found, 1000.0);
    assert!(none.iter().any(|l| l.circ_order == 3 && l.member == "even"));
}

fn freq_of(lambda: C) -> f64 {
    lambda.re.sqrt() / TAU
}

#[test]
fn the_default_loaded_drive_sees_every_member_of_the_orders_one_to_ten() {
    // The rule: at the default loaded drive (and response) `α` round from
    // the patch centre, every member of n = 1..10, even (cos nα) and odd
    // (sin nα) about the patch, has a shape of at least 0.1 there. On both
    // models, from the configuration a user gets with `--loaded`.
    use tiresweep::model::contact::{LOADED_DRIVE_MIN_SHAPE, LOADED_DRIVE_ORDERS};
    let c = tiresweep::params::Config::from_toml("[contact]\nloaded = true\n").unwrap();
    let ring_alpha = (c.ring_drive_deg() - c.contact.ring_centre_deg).to_radians();
    let (drive, resp) = c.plate_points();
    assert_eq!(drive, resp, "the response defaults to the drive");
    let lx = c.plate.lx_m;
    let plate_alpha = TAU * (drive.x_m - c.contact.plate_centre_x_m) / lx;
    let worst = |alpha: f64| {
        (1..=LOADED_DRIVE_ORDERS)
            .map(|n| {
                let a = n as f64 * alpha;
                a.cos().abs().min(a.sin().abs())
            })
            .fold(f64::INFINITY, f64::min)
    };
    for (what, alpha) in [("ring", ring_alpha), ("plate", plate_alpha)] {
        let w = worst(alpha);
        assert!(
            w >= LOADED_DRIVE_MIN_SHAPE,
            "{what}: α = {:.1}°, min |cos nα|, |sin nα| = {w:.3}",
            alpha.to_degrees()
        );
        assert!(w > 0.13, "{what}: {w:.3}");
    }
    // The earlier default, 150°, fails the rule (n = 3: cos 450° = 0).
    assert!(worst(150f64.to_radians()) < 1e-12);
}

#[test]
fn contact_impulse_responses_at_speed_are_the_inverse_transform_of_the_receptances() {
    // `contact --time --speed 100`: the ground-frame impulse responses
    // between the cells (the turning tire's time modes) against the inverse
    // FFT of the frequency-domain contact receptances at the same speed
    // (`Loaded::green`, the signed hysteretic loss), both models. Light
    // loss (η = 2e-3): the time modes are the causal equivalent of the
    // hysteretic sums, whose inverse transform has a non-causal part of
    // about η/π of the peak; the record (12 s period, 64 kHz) holds the
    // ring-down and the receptance's 1/ω² tail.
    use rustfft::FftPlanner;
    let dir = tempfile::tempdir().unwrap();
    // (model, parameters, sampling rate: the cut-off, half the Nyquist
    // frequency, above every mode, the ring's extensional ones included)
    for (model, toml, rate) in [
        (
            "plate",
            "[plate]\neta_tx = 0.001\neta_ty = 0.001\neta_bx = 0.001\neta_by = 0.001\neta_bxy = 0.001\neta_s = 0.001\n[truncation]\nplate_m_max = 6\nplate_n_max = 1\n[contact]\ncells_x = 2\ncells_y = 1\n[rolling]\nspeed_km_h = 100.0\n",
            8000usize,
        ),
        (
            "ring",
            "[ring]\neta_d = 0.001\neta_k = 0.001\neta_kr = 0.001\neta_ktheta = 0.001\n[truncation]\nring_n_max = 6\n[contact]\ncells_x = 2\n[rolling]\nspeed_km_h = 100.0\n",
            32000,
        ),
    ] {
        let ns = rate / 5;
        let file = dir.path().join(format!("{model}.toml"));
        std::fs::write(&file, toml).unwrap();
        let o = dir.path().join(model).display().to_string();
        let r = tiresweep(&[
            "contact",
            "--model",
            model,
            "--params",
            file.to_str().unwrap(),
            "--bins",
            "8",
            "--fmax",
            "800",
            "--time",
            "--duration",
            "0.2",
            "--rate",
            &rate.to_string(),
            "--out",
            &o,
            "-q",
        ]);
        assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
        let bytes = std::fs::read(dir.path().join(model).join("contact-impulse.npy")).unwrap();
        let npy = npyz::NpyFile::new(&bytes[..]).unwrap();
        assert_eq!(npy.shape(), &[2, 2, ns as u64]);
        let g: Vec<f64> = npy.into_vec().unwrap();
        let txt = std::fs::read_to_string(dir.path().join(model).join("contact.txt")).unwrap_or_default();
        // The frequency-domain receptances at speed on the FFT's grid.
        let c = tiresweep::params::Config::from_toml(toml).unwrap();
        let m = if model == "plate" { c.plate_model() } else { c.ring_model() };
        let l = Loaded::patch_only(m, c.contact).unwrap();
        let (tp, up) = (24.0, 64_000 / rate.min(64_000) + 2); // period, s; FFT samples per record sample
        let n_fft = (rate as f64 * up as f64 * tp) as usize;
        let ws: Vec<f64> = (0..=n_fft / 2).map(|k| TAU * k as f64 / tp).collect();
        let h = l.green(&ws, &|_| {}).unwrap();
        let fft = FftPlanner::new().plan_fft_inverse(n_fft);
        let nb = ws.len();
        let mut worst = 0.0f64;
        for pair in 0..4 {
            let hp = &h[pair * nb..(pair + 1) * nb];
            let mut x = vec![C::new(0.0, 0.0); n_fft];
            x[0] = C::new(hp[0].re, 0.0);
            for k in 1..nb {
                let v = if k == n_fft / 2 { C::new(hp[k].re, 0.0) } else { hp[k] };
                x[k] = v;
                if k != n_fft / 2 {
                    x[n_fft - k] = v.conj();
                }
            }
            fft.process(&mut x);
            let series = &g[pair * ns..(pair + 1) * ns];
            let peak = series.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            // Sample 0 is the jump at t = 0 (the inverse transform gives its
            // mean); compare from sample 1.
            for k in 1..ns {
                let want = x[k * up].re / tp;
                worst = worst.max((series[k] - want).abs() / peak);
            }
        }
        println!("{model} at 100 km/h: impulse responses against the inverse FFT of the receptances: {worst:.2e} of the peak");
        assert!(worst < 1e-3, "{model}: {worst:.2e} of the peak ({txt:.300})");
    }
}

#[test]
fn loaded_modes_by_windows_match_the_dense_coupling() {
    // The reference plate on the default patch: listed to 4 kHz every
    // family is coupled densely over its kept modes (free modes to 10 kHz);
    // listed to 5.5 kHz the families are too large and are coupled by
    // windows with the dynamic residual. Below 4 kHz the two must find the
    // same loaded modes, the same zeros of the contact determinant.
    let c = tiresweep::params::Config::from_toml("[contact]\nloaded = true\n").unwrap();
    let l = Loaded::new(c.plate_model(), c.contact).unwrap();
    let dense = modes::loaded_modes(&l, 4000.0, &|_, _| {}).unwrap();
    let windows = modes::loaded_modes(&l, 5500.0, &|_, _| {}).unwrap();
    let top = (TAU * 3900.0).powi(2);
    let zeros = |m: &modes::LoadedModes| {
        let mut z: Vec<C> = m
            .loaded
            .iter()
            .map(|lm| lm.det_lambda.unwrap_or(lm.lambda))
            .filter(|z| z.re <= top)
            .collect();
        z.sort_by(|a, b| a.re.total_cmp(&b.re));
        z
    };
    let (a, b) = (zeros(&dense), zeros(&windows));
    assert!(a.len() > 250, "{} loaded modes below 3.9 kHz", a.len());
    assert_eq!(
        a.len(),
        b.len(),
        "dense {} against windows {}",
        a.len(),
        b.len()
    );
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).norm() / x.norm())
        .fold(0.0, f64::max);
    println!(
        "loaded plate below 3.9 kHz: {} modes ({} and {} free modes kept), dense against windowed coupling {worst:.2e}",
        a.len(),
        dense.free.len(),
        windows.free.len()
    );
    // Four families: a quarter of the kept modes each, below and above the
    // dense limit (320).
    assert!(dense.free.len() < 4 * 300 && windows.free.len() > 4 * 340);
    assert!(worst < 1e-9, "{worst:.2e}");
    // The labels agree where the shares are clear.
    let mut same = 0;
    for lm in windows
        .loaded
        .iter()
        .filter(|m| m.det_lambda.is_some_and(|z| z.re <= top))
    {
        let z = lm.det_lambda.unwrap();
        let d = dense
            .loaded
            .iter()
            .find(|m| {
                m.det_lambda
                    .is_some_and(|y| (y - z).norm() <= 1e-9 * z.norm())
            })
            .unwrap();
        if d.share > 0.6 {
            let (fw, fd) = (&windows.free[lm.free], &dense.free[d.free]);
            assert_eq!(
                (fw.circ, fw.trans, fw.member),
                (fd.circ, fd.trans, fd.member)
            );
            same += 1;
        }
    }
    assert!(same > 100, "{same} clear labels compared");
}

#[test]
fn loaded_modes_at_speed_tend_to_the_loaded_modes_at_rest_and_sit_at_the_loaded_peaks() {
    // `modes --loaded --speed`: modal coupling of the turning tire's
    // ground-frame poles. Two independent checks: at a crawl (0.01 km/h)
    // the loaded modes are those at rest (second-order modal coupling
    // refined on the determinant, another formulation), and at 100 km/h
    // with light loss the loaded transfer mobility at speed peaks at them.
    use tiresweep::loaded::modes::speed;
    for (model, toml) in [
        ("ring", "[contact]\nloaded = true\n[truncation]\nring_n_max = 60\n"),
        ("plate", "[contact]\nloaded = true\ncells_x = 6\ncells_y = 4\n[truncation]\nplate_m_max = 60\nplate_n_max = 3\n"),
    ] {
        let at = |v: f64, extra: &str| {
            let c = tiresweep::params::Config::from_toml(&format!("{toml}[rolling]\nspeed_km_h = {v}\n{extra}")).unwrap();
            let m = if model == "ring" { c.ring_model() } else { c.plate_model() };
            Loaded::new(m, c.contact).unwrap()
        };
        let rest = modes::loaded_modes(&at(0.0, ""), 350.0, &|_, _| {}).unwrap();
        let crawl = speed::loaded_modes_at_speed(&at(0.01, ""), 350.0).unwrap();
        let mut worst = 0.0f64;
        let mut n = 0;
        for lm in &rest.loaded {
            let z = lm.det_lambda.unwrap_or(lm.lambda);
            let f = z.re.sqrt() / TAU;
            if f > 300.0 {
                continue;
            }
            let near = crawl
                .loaded
                .iter()
                .map(|m| (speed::omega_freq_and_loss(m.omega).0 - f).abs() / f)
                .fold(f64::INFINITY, f64::min);
            worst = worst.max(near);
            n += 1;
        }
        println!("{model}: {n} loaded modes at rest against the poles at 0.01 km/h: {worst:.2e}");
        assert!(n >= 8 && worst < 2e-3, "{model}: {n} modes, {worst:.2e}");
        assert_eq!(
            crawl.loaded.iter().filter(|m| speed::omega_freq_and_loss(m.omega).0 <= 300.0).count(),
            n,
            "{model}: as many loaded modes below 300 Hz"
        );
    }
    // At 100 km/h with light loss, the ring's loaded point mobility peaks
    // at its loaded modes (the isolated ones).
    let light = "[ring]\neta_d = 0.005\neta_k = 0.005\neta_kr = 0.005\neta_ktheta = 0.005\n";
    let c = tiresweep::params::Config::from_toml(&format!(
        "[contact]\nloaded = true\n[truncation]\nring_n_max = 60\n[rolling]\nspeed_km_h = 100.0\n{light}"
    ))
    .unwrap();
    let l = Loaded::new(c.ring_model(), c.contact).unwrap();
    let found = speed::loaded_modes_at_speed(&l, 350.0).unwrap();
    let fs: Vec<f64> = found
        .loaded
        .iter()
        .map(|m| speed::omega_freq_and_loss(m.omega).0)
        .collect();
    let ws: Vec<f64> = (0..=6000)
        .map(|k| TAU * (100.0 + 0.04 * k as f64))
        .collect();
    let y = l.mobilities(&ws, &|_| {}).unwrap();
    let mag: Vec<f64> = y.iter().map(|v| v.norm()).collect();
    let mut matched = 0;
    for k in 1..mag.len() - 1 {
        if mag[k] > mag[k - 1] && mag[k] > mag[k + 1] {
            let f = ws[k] / TAU;
            let near = fs
                .iter()
                .map(|g| (g - f).abs())
                .fold(f64::INFINITY, f64::min);
            // Isolated peaks only (no other loaded mode within 8 Hz), within
            // half the half-power bandwidth (η f, η = 0.005).
            let crowded = fs.iter().filter(|g| (*g - f).abs() < 8.0).count() > 1;
            if !crowded {
                assert!(
                    near < 0.5 * 0.005 * f,
                    "peak at {f:.2} Hz, nearest loaded mode {near:.3} Hz off"
                );
                matched += 1;
            }
        }
    }
    println!("ring at 100 km/h: {matched} isolated peaks of the loaded FRF at its loaded modes");
    assert!(matched >= 4, "{matched} isolated peaks matched");
}
