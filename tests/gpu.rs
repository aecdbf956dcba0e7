//! The GPU backend: shader validation, host/WGSL layout, CPU twins, and GPU
//! against the f64 reference on a real adapter (lavapipe in CI).

use crate::common::{omega, rng};
use crate::cpu::random_set;
use rand::Rng;
use std::sync::{Mutex, OnceLock};
use tiresweep::error::Error;
use tiresweep::modal::ModalSet;
use tiresweep::model::plate::{self, Basis, PlateParams, PlatePoint, Truncation};
use tiresweep::model::ring::{self, PressureForm, RingParams, RingPoints};
use tiresweep::sweep::cpu;
use tiresweep::sweep::gpu::adapter::{self, AdapterRequest, Candidate, Capabilities};
use tiresweep::sweep::gpu::layout::{shader, Params, SHADERS, SHARED};
use tiresweep::sweep::gpu::plan::{
    GroupPlan, Limits, Plan, MAX_GROUP_LEN, MAX_LOOP, OFFSETS_ALIGN,
};
use tiresweep::sweep::gpu::twin::{self, SIZES_F32, SIZES_F64};
use tiresweep::sweep::gpu::{
    family, gpu_required, GpuContext, GpuError, Options, Precision, Timing,
};
use tiresweep::verify::bin_errors;

/// Writes a `SKIPPED` line where `cargo test` shows it without
/// `--nocapture`: libtest captures only the `print!` family, not writes to
/// the process's stderr handle.
pub fn skipped(test: &str, reason: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr().lock(), "SKIPPED {test}: {reason}");
}

/// Whether a GPU case runs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Case {
    /// It runs.
    Run,
    /// It skips, for this reason.
    Skip(String),
}

/// The decision for a case that needs kernels of `precision` on an adapter
/// with `caps`: a missing feature skips it (a missing adapter is decided by
/// [`with_gpu`]). A function of the capability flags alone, so it is tested
/// on made-up ones.
pub fn gpu_case(caps: Capabilities, precision: Precision, adapter: &str) -> Case {
    match caps.require(precision, adapter) {
        Ok(()) => Case::Run,
        Err(e) => Case::Skip(e.to_string()),
    }
}

/// One context for the whole test binary. Without an adapter every GPU
/// test prints a visible `SKIPPED` line, and fails instead when
/// `TIRESWEEP_REQUIRE_GPU=1`.
pub fn with_gpu(test: &str, f: impl FnOnce(&mut GpuContext)) {
    static CTX: OnceLock<Mutex<Result<GpuContext, String>>> = OnceLock::new();
    let ctx = CTX.get_or_init(|| {
        Mutex::new(match GpuContext::new() {
            Ok(c) => {
                eprintln!("gpu tests on {}", c.describe());
                Ok(c)
            }
            Err(e) => Err(e.to_string()),
        })
    });
    let mut guard = ctx.lock().unwrap_or_else(|p| p.into_inner());
    match guard.as_mut() {
        Ok(c) => f(c),
        Err(e) if gpu_required() => panic!("TIRESWEEP_REQUIRE_GPU=1 but no adapter: {e}"),
        Err(e) => skipped(
            test,
            &format!("{e} (set TIRESWEEP_REQUIRE_GPU=1 to make this a failure)"),
        ),
    }
}

/// [`with_gpu`] for a case that needs kernels of `precision`: skipped,
/// visibly, on an adapter that cannot run them.
pub fn with_gpu_in(test: &str, precision: Precision, f: impl FnOnce(&mut GpuContext)) {
    with_gpu(test, |ctx| {
        match gpu_case(ctx.capabilities(), precision, &ctx.info().name) {
            Case::Run => f(ctx),
            Case::Skip(why) => skipped(test, &why),
        }
    })
}

fn omegas(n: usize, fmax: f64) -> Vec<f64> {
    (0..n)
        .map(|i| omega(fmax * i as f64 / n.max(2) as f64 + 0.37))
        .collect()
}

fn shader_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders")
}

#[test]
fn every_shader_validates_with_naga_and_is_loaded() {
    let mut found = Vec::new();
    for entry in std::fs::read_dir(shader_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("wgsl") {
            continue;
        }
        let own = std::fs::read_to_string(&path).unwrap();
        let stem = path.file_stem().unwrap().to_str().unwrap().to_string();
        assert!(
            SHADERS.iter().any(|(n, s, _)| *n == stem && *s == own),
            "{stem}.wgsl is not in layout::SHADERS"
        );
        // The shader as the engine loads it: shared parts first.
        let src = shader(&stem);
        let module = naga::front::wgsl::parse_str(&src)
            .unwrap_or_else(|e| panic!("{}: {}", path.display(), e.emit_to_string(&src)));
        naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::all(),
        )
        .validate(&module)
        .unwrap_or_else(|e| panic!("{}: {e:?}", path.display()));
        // Its CPU twin exists, says so, and the shader names it.
        let twin = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("src/sweep/gpu/twin/{stem}.rs"));
        let twin_src = std::fs::read_to_string(&twin)
            .unwrap_or_else(|_| panic!("no CPU twin {}", twin.display()));
        assert!(twin_src.contains(&format!("shaders/{stem}.wgsl")));
        assert!(own.contains(&format!("src/sweep/gpu/twin/{stem}.rs")));
        found.push(stem);
    }
    assert_eq!(found.len(), SHADERS.len());
    // The shared parts validate as part of every shader above; each is on disk.
    for (name, text) in SHARED {
        let on_disk =
            std::fs::read_to_string(shader_dir().join(format!("shared/{name}.wgsl"))).unwrap();
        assert_eq!(on_disk, text);
    }
}

#[test]
fn params_layout_matches_naga_in_every_shader() {
    use std::mem::{offset_of, size_of};
    let expect = [
        ("n_modes", offset_of!(Params, n_modes)),
        ("n_bins", offset_of!(Params, n_bins)),
        ("modes_per_chunk", offset_of!(Params, modes_per_chunk)),
        ("n_chunks", offset_of!(Params, n_chunks)),
        ("guard", offset_of!(Params, guard)),
        ("accumulate", offset_of!(Params, accumulate)),
        ("group_base", offset_of!(Params, group_base)),
        ("pad1", offset_of!(Params, pad1)),
    ];
    for (name, _, _) in SHADERS {
        let module = naga::front::wgsl::parse_str(&shader(name)).unwrap();
        let (_, ty) = module
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some("Params"))
            .expect("Params in shader");
        let naga::TypeInner::Struct { members, span } = &ty.inner else {
            panic!("{name}: Params is not a struct")
        };
        assert_eq!(*span as usize, size_of::<Params>(), "{name}: span");
        assert_eq!(members.len(), expect.len(), "{name}: member count");
        for (m, (en, eo)) in members.iter().zip(expect) {
            assert_eq!(m.name.as_deref(), Some(en), "{name}: member order");
            assert_eq!(m.offset as usize, eo, "{name}: offset of {en}");
        }
    }
}

fn plate_set(m_max: usize, n_max: usize, y_frac: f64) -> ModalSet {
    let p = PlateParams::reference();
    let d = PlatePoint {
        x_m: 0.0,
        y_m: p.ly_m * y_frac,
    };
    let r = PlatePoint {
        x_m: 0.31,
        y_m: p.ly_m * 0.5,
    };
    plate::modal_set(&p, Truncation { m_max, n_max }, Basis::Full, d, r)
}

fn ring_set() -> ModalSet {
    let pts = RingPoints {
        drive_rad: 1.5 * std::f64::consts::PI,
        resp_rad: 0.7,
    };
    ring::modal_set(&RingParams::reference(), PressureForm::Prestress, 400, pts)
}

#[test]
fn twins_match_the_reference_and_batching_changes_nothing() {
    let big = Limits {
        max_binding: 1 << 40,
        max_groups: 65_535,
    };
    // Tiny limits: many mode batches, many bin batches, short chunks.
    let tiny = Limits {
        max_binding: 4096,
        max_groups: 3,
    };
    let plan = Plan::new(20_000, 700, 64, tiny, SIZES_F32);
    assert!(
        plan.mode_batches.len() > 10 && plan.bin_batches.len() > 3,
        "{plan:?}"
    );
    for (name, set) in [
        ("random", random_set(21, 20_000)),
        ("ring", ring_set()),
        ("plate", plate_set(400, 12, 0.3)),
    ] {
        let w = omegas(700, 2500.0);
        let reference = cpu::evaluate(&set, &w, &|_| {});
        let one = twin::evaluate_f32(&set, &w, 4096, big).unwrap();
        let many = twin::evaluate_f32(&set, &w, 64, tiny).unwrap();
        let s1 = bin_errors(&set, &w, &one, &reference).stats();
        let s2 = bin_errors(&set, &w, &many, &reference).stats();
        assert!(
            s1.max_cond < 2e-6 && s2.max_cond < 2e-6,
            "{name}: {s1:?} {s2:?}"
        );
        let f64_many = twin::evaluate_f64(&set, &w, 64, tiny).unwrap();
        let s3 = bin_errors(&set, &w, &f64_many, &reference).stats();
        assert!(s3.max_cond < 1e-13, "{name}: f64 twin {s3:?}");
    }
    // The unchunked baseline's twin: one plain f32 sum per bin, right on a
    // short set (the GPU kernel is the one with a loop cap).
    let set = ring_set();
    let w = omegas(300, 2500.0);
    let reference = cpu::evaluate(&set, &w, &|_| {});
    let naive = twin::evaluate_naive(&set, &w).unwrap();
    let s = bin_errors(&set, &w, &naive, &reference).stats();
    assert!(s.max_cond < 1e-5, "naive twin {s:?}");
}

#[test]
fn compensated_sum_does_not_grow_with_the_mode_count() {
    // 2e5 terms of one sign and similar size: a plain f32 sum would drift by
    // ~1e-4 relative; the compensated one stays at the f32 rounding of
    // the terms.
    let mut set = ModalSet::with_capacity(200_000);
    let mut r = rng(5);
    for _ in 0..200_000 {
        let w = omega(r.gen_range(3000.0..4000.0));
        set.push(
            num_complex::Complex64::new(w * w, 0.05 * w * w),
            num_complex::Complex64::new(1.0, 0.0),
        );
    }
    let w = omegas(4, 500.0);
    let reference = cpu::evaluate(&set, &w, &|_| {});
    let y = twin::evaluate_f32(
        &set,
        &w,
        1 << 20,
        Limits {
            max_binding: 1 << 40,
            max_groups: 65_535,
        },
    )
    .unwrap();
    let s = bin_errors(&set, &w, &y, &reference).stats();
    assert!(s.max_cond < 1e-6, "{s:?}");
}

fn check_gpu(
    ctx: &mut GpuContext,
    name: &str,
    set: &ModalSet,
    w: &[f64],
    opts: Options,
    tol_cond: f64,
) -> Timing {
    let reference = cpu::evaluate(set, w, &|_| {});
    let (y, t) = ctx.evaluate(set, w, opts, &|_| {}).unwrap();
    let s = bin_errors(set, w, &y, &reference).stats();
    eprintln!(
        "{name}: {} modes x {} bins, {:?}, {} invocations, {s:?}",
        set.len(),
        w.len(),
        opts.precision,
        t.invocations
    );
    assert!(s.max_cond <= tol_cond, "{name}: {s:?}");
    t
}

#[test]
fn gpu_matches_reference_beyond_65536_modes() {
    with_gpu("gpu_matches_reference_beyond_65536_modes", |ctx| {
        let opts = Options::default();
        check_gpu(
            ctx,
            "random 70k",
            &random_set(31, 70_000),
            &omegas(48, 3000.0),
            opts,
            5e-6,
        );
        check_gpu(
            ctx,
            "plate 80k",
            &plate_set(3999, 20, 0.25),
            &omegas(40, 2000.0),
            opts,
            5e-6,
        );
        check_gpu(ctx, "ring", &ring_set(), &omegas(3000, 2000.0), opts, 5e-6);
    });
}

#[test]
fn reference_plate_with_a_million_pairs_meets_the_f32_tolerances() {
    with_gpu(
        "reference_plate_with_a_million_pairs_meets_the_f32_tolerances",
        |ctx| {
            // The acceptance problem: reference tire plate, point mobility at the
            // belt centre, (m_max, n_max) = (24999, 40) = 1e6 pairs, 4096 bins
            // over 0..2000 Hz.
            let p = PlateParams::reference();
            let c = PlatePoint {
                x_m: 0.0,
                y_m: p.ly_m / 2.0,
            };
            let set = plate::modal_set(
                &p,
                Truncation {
                    m_max: 24_999,
                    n_max: 40,
                },
                Basis::Full,
                c,
                c,
            );
            assert_eq!(set.len(), 1_000_000);
            let w: Vec<f64> = (0..4096)
                .map(|i| omega(2000.0 * i as f64 / 4095.0))
                .collect();
            let reference = cpu::evaluate(&set, &w, &|_| {});
            let (y, t) = ctx.evaluate(&set, &w, Options::default(), &|_| {}).unwrap();
            let s = bin_errors(&set, &w, &y, &reference).stats();
            eprintln!(
                "reference plate 1e6 x 4096 on {}: {s:?}, {:.3} s, {} invocations",
                ctx.describe(),
                t.wall_s,
                t.invocations
            );
            assert!(s.max_cond <= 5e-6, "{s:?}");
            assert!(s.rms_rel <= 1e-5, "{s:?}");
        },
    );
}

/// Bin counts at the edges of the kernels' layout (four bins per lane, 256
/// lanes, 1024 bins per workgroup): lanes whose bins all lie past the grid
/// return early, and the others must still write every bin they own.
#[test]
fn gpu_matches_reference_at_layout_edge_bin_counts() {
    with_gpu("gpu_matches_reference_at_layout_edge_bin_counts", |ctx| {
        let set = random_set(53, 5000);
        let f64_case = gpu_case(ctx.capabilities(), Precision::F64, &ctx.info().name);
        if let Case::Skip(why) = &f64_case {
            skipped(
                "gpu_matches_reference_at_layout_edge_bin_counts (f64 part)",
                why,
            );
        }
        for n in [1, 2, 255, 256, 257, 1023, 1024, 1025] {
            let w = omegas(n, 3000.0);
            check_gpu(
                ctx,
                &format!("{n} bins"),
                &set,
                &w,
                Options::default(),
                5e-6,
            );
            if f64_case == Case::Run {
                let f64_opts = Options {
                    precision: Precision::F64,
                    ..Options::default()
                };
                check_gpu(ctx, &format!("{n} bins f64"), &set, &w, f64_opts, 1e-12);
            }
            // Group sums: 7 uneven groups.
            let offsets = [0, 1, 40, 41, 900, 2000, 4999, 5000];
            let reference = cpu::group_sums(&set, &offsets, &w, &|_| {});
            let got = ctx.group_sums(&set, &offsets, &w, &|_| {}).unwrap();
            assert_eq!(got.len(), reference.len());
            let n_groups = offsets.len() - 1;
            for (g, pair) in offsets.windows(2).enumerate() {
                let part = set.slice(pair[0]..pair[1]);
                for (b, &wb) in w.iter().enumerate() {
                    // Output is bin-major; the scale Σ|R|/|Λ − ω²| has no ω.
                    let (x, y) = (got[b * n_groups + g], reference[b * n_groups + g]);
                    let e = (x - y).norm() / (part.abs_term_sum(wb) / wb);
                    assert!(e < 5e-6, "{n} bins, group {g}, bin {b}: {x} vs {y} ({e:e})");
                }
            }
        }
    });
}

#[test]
fn gpu_matches_reference_beyond_65535_workgroups_of_bins() {
    with_gpu(
        "gpu_matches_reference_beyond_65535_workgroups_of_bins",
        |ctx| {
            // 65,535 workgroups × 256 bins = 16,776,960 bins; go past it. The
            // accumulators (16 bytes a bin) also pass the 128 MiB binding.
            let n = 65_535 * 256 + 1000;
            let set = random_set(41, 3);
            check_gpu(
                ctx,
                "17M bins",
                &set,
                &omegas(n, 3000.0),
                Options::default(),
                5e-6,
            );
        },
    );
}

#[test]
fn gpu_matches_reference_with_forced_small_batches() {
    with_gpu("gpu_matches_reference_with_forced_small_batches", |ctx| {
        let opts = Options {
            modes_per_chunk: 300,
            max_binding: Some(64 * 1024),
            ..Options::default()
        };
        let (n_modes, n_bins) = (30_000, 5000);
        let t = check_gpu(
            ctx,
            "many batches",
            &random_set(51, n_modes),
            &omegas(n_bins, 3000.0),
            opts,
            5e-6,
        );
        // The cut the context runs honours the options: many mode and bin
        // batches, and the invocations it launched are those of that cut.
        let plan = ctx.plan(n_modes, n_bins, opts);
        assert_eq!(plan.modes_per_chunk, 300);
        assert!(
            plan.mode_batches.len() > 5 && plan.bin_batches.len() > 5,
            "{plan:?}"
        );
        let expect: u64 = plan
            .bin_batches
            .iter()
            .flat_map(|b| (0..plan.mode_batches.len()).map(move |i| (b.len(), i)))
            .map(|(n, i)| family::F32.invocations(n, plan.params(i, n).n_chunks))
            .sum();
        assert_eq!(t.invocations, expect);
    });
}

#[test]
fn gpu_f64_kernel_matches_reference_to_1e12() {
    let test = "gpu_f64_kernel_matches_reference_to_1e12";
    with_gpu_in(test, Precision::F64, |ctx| {
        let opts = Options {
            precision: Precision::F64,
            ..Options::default()
        };
        check_gpu(
            ctx,
            "f64 random",
            &random_set(61, 70_000),
            &omegas(64, 3000.0),
            opts,
            1e-12,
        );
        check_gpu(
            ctx,
            "f64 plate",
            &plate_set(999, 30, 0.5),
            &omegas(256, 2000.0),
            opts,
            1e-12,
        );
        // And per bin relative, on a point mobility.
        let set = plate_set(999, 30, 0.5);
        let w = omegas(256, 2000.0);
        let reference = cpu::evaluate(&set, &w, &|_| {});
        let (y, _) = ctx.evaluate(&set, &w, opts, &|_| {}).unwrap();
        assert!(bin_errors(&set, &w, &y, &reference).stats().max_rel < 1e-12);
    });
}

#[test]
fn gpu_equals_its_cpu_twin_closely() {
    with_gpu("gpu_equals_its_cpu_twin_closely", |ctx| {
        let set = random_set(71, 10_000);
        let w = omegas(300, 3000.0);
        let (y, _) = ctx.evaluate(&set, &w, Options::default(), &|_| {}).unwrap();
        let twin = twin::evaluate_f32(&set, &w, 4096, ctx.plan_limits(None)).unwrap();
        let s = bin_errors(&set, &w, &y, &twin).stats();
        // Same packing, same order of operations: differences come only from
        // the driver's division (up to 2.5 ulp in Vulkan) and contraction.
        assert!(s.max_cond < 1e-6, "{s:?}");
    });
}

/// The driver fact the chunked design exists for, checked both ways with
/// the deliberately unchunked kernel (one invocation per bin looping over
/// every mode): right below lavapipe's loop cap of about 65,536 iterations,
/// wrong above it. So the test with more than 65,536 modes above can fail,
/// and would fail an unchunked kernel. Hardware drivers have no such cap:
/// there only the first half is asserted.
#[test]
fn unchunked_kernel_is_right_below_the_loop_cap_and_wrong_above_it_on_lavapipe() {
    with_gpu("unchunked_kernel_loop_cap", |ctx| {
        let w = omegas(64, 3000.0);
        let mut run = |n_modes: usize| {
            let set = random_set(81, n_modes);
            let reference = cpu::evaluate(&set, &w, &|_| {});
            let (y, _) = ctx.evaluate_naive(&set, &w).unwrap();
            bin_errors(&set, &w, &y, &reference).stats()
        };
        let below = run(60_000);
        let above = run(100_000);
        eprintln!(
            "unchunked kernel on {}: 60k modes {below:?}; 100k modes {above:?}",
            ctx.describe()
        );
        assert!(below.max_cond < 1e-5, "below the cap: {below:?}");
        if ctx.is_software() {
            assert!(above.max_cond > 1e-3, "no loop cap seen: {above:?}");
        }
    });
}

/// Checks grouped sums against the f64 reference, each judged against the
/// sum of its absolute terms (output bin-major; that scale has no ω).
fn check_group_sums(
    name: &str,
    set: &ModalSet,
    offsets: &[usize],
    w: &[f64],
    got: &[num_complex::Complex64],
) {
    let reference = cpu::group_sums(set, offsets, w, &|_| {});
    assert_eq!(got.len(), reference.len(), "{name}");
    let n_groups = offsets.len() - 1;
    for (g, pair) in offsets.windows(2).enumerate() {
        let part = set.slice(pair[0]..pair[1]);
        for (b, &wb) in w.iter().enumerate() {
            let (x, y) = (got[b * n_groups + g], reference[b * n_groups + g]);
            let scale = part.abs_term_sum(wb) / wb;
            assert!(
                (x - y).norm() <= 5e-6 * scale + 1e-300,
                "{name}: group {g}, bin {b}: {x} vs {y}"
            );
        }
    }
}

/// Uneven groups over 30,000 modes: empty, one mode, longer than
/// MAX_GROUP_LEN, and thousands of short ones.
fn uneven_offsets() -> Vec<usize> {
    let mut offsets = vec![0, 0, 1, 9000, 9001];
    offsets.extend((9008..30_000).step_by(7));
    offsets.push(30_000);
    offsets
}

#[test]
fn plans_respect_every_binding_and_workgroup_limit_even_tiny_ones() {
    let offsets = uneven_offsets();
    for (max_binding, max_groups) in [
        (4096, 3),
        (4096, 65_535),
        (64 * 1024, 40),
        (128 << 20, 65_535),
    ] {
        let limits = Limits {
            max_binding,
            max_groups,
        };
        let max_dim = max_groups.min(MAX_LOOP);
        for sizes in [SIZES_F32, SIZES_F64] {
            for mpc in [1, 64, 2048, 1 << 20] {
                let plan = Plan::new(20_000, 3000, mpc, limits, sizes);
                let at = format!("{limits:?} {sizes:?} mpc {mpc}");
                assert!(plan.modes_per_chunk <= MAX_LOOP, "{at}");
                assert!(plan.modes_per_chunk * sizes.mode <= max_binding, "{at}");
                let mut next = 0;
                for m in &plan.mode_batches {
                    assert_eq!(m.start, next, "{at}");
                    next = m.end;
                    assert!(m.len() as u64 * sizes.mode <= max_binding, "{at}");
                    assert!(plan.chunks(m.len()) <= max_dim, "{at}");
                }
                assert_eq!(next, 20_000, "{at}");
                let mut next = 0;
                for b in &plan.bin_batches {
                    assert_eq!(b.start, next, "{at}");
                    next = b.end;
                    let n = b.len() as u64;
                    assert!(
                        n * sizes.acc <= max_binding && n * sizes.omega2 <= max_binding,
                        "{at}"
                    );
                    assert!(n * plan.max_chunks() * sizes.partial <= max_binding, "{at}");
                    assert!(n.div_ceil(256) <= max_groups, "{at}: reduction workgroups");
                }
                assert_eq!(next, 3000, "{at}");
            }
        }
        let gp = GroupPlan::new(&offsets, 3000, limits, SIZES_F32);
        let at = format!("group plan {limits:?}");
        for (k, r) in gp.batches.iter().enumerate() {
            let modes = gp.batch_modes(k);
            assert!(modes.len() as u64 * SIZES_F32.mode <= max_binding, "{at}");
            assert!(r.len() as u64 <= max_dim, "{at}");
            let win = gp.window(k);
            assert_eq!(win.start % OFFSETS_ALIGN, 0, "{at}");
            assert!(win.len() as u64 * 4 <= max_binding, "{at}: offsets window");
            // What the kernel reads from its window, from group_base on:
            // its pieces' bounds relative to the batch's first mode.
            let base = gp.params(k, 1).group_base as usize;
            let entries = &gp.offsets[win][base..];
            for (i, p) in gp.pieces[r.clone()].iter().enumerate() {
                assert!(p.1 - p.0 <= MAX_GROUP_LEN, "{at}");
                assert_eq!(entries[i] as usize, p.0 - modes.start, "{at}");
                assert_eq!(entries[i + 1] as usize, p.1 - modes.start, "{at}");
            }
        }
        for b in &gp.bin_batches {
            assert!(
                b.len() as u64 * gp.max_batch() * SIZES_F32.partial <= max_binding,
                "{at}"
            );
            assert!(b.len() as u64 * SIZES_F32.omega2 <= max_binding, "{at}");
        }
    }
}

#[test]
fn group_sum_twin_matches_the_reference_with_tiny_bindings() {
    let set = random_set(91, 30_000);
    let offsets = uneven_offsets();
    let w = omegas(200, 3000.0);
    let tiny = Limits {
        max_binding: 4096,
        max_groups: 65_535,
    };
    let plan = GroupPlan::new(&offsets, w.len(), tiny, SIZES_F32);
    assert!(
        plan.batches.len() > 20 && plan.bin_batches.len() > 1,
        "{:?}",
        plan.batches.len()
    );
    assert!((0..plan.batches.len()).any(|k| plan.params(k, 1).group_base > 0));
    let got = twin::group_sums_f32(&set, &offsets, &w, tiny).unwrap();
    check_group_sums("twin, 4 KiB bindings", &set, &offsets, &w, &got);
}

#[test]
fn gpu_group_sums_with_forced_tiny_bindings_match_the_cpu() {
    with_gpu(
        "gpu_group_sums_with_forced_tiny_bindings_match_the_cpu",
        |ctx| {
            let set = random_set(91, 30_000);
            let offsets = uneven_offsets();
            let w = omegas(200, 3000.0);
            let opts = Options {
                max_binding: Some(4096),
                ..Options::default()
            };
            // The cut the GPU runs: many group batches, several bin batches,
            // offsets windows that start before the batch's own entries.
            let plan = ctx.group_plan(&offsets, w.len(), opts);
            assert!(plan.batches.len() > 20 && plan.bin_batches.len() > 1);
            assert!((0..plan.batches.len()).any(|k| plan.params(k, 1).group_base > 0));
            let got = ctx
                .group_sums_with(&set, &offsets, &w, opts, &|_| {})
                .unwrap();
            check_group_sums("gpu, 4 KiB bindings", &set, &offsets, &w, &got);
            // Group sums are f32 only on the GPU, and say so in the library's terms.
            let f64_opts = Options {
                precision: Precision::F64,
                ..opts
            };
            match ctx.group_sums_with(&set, &offsets, &w, f64_opts, &|_| {}) {
                Err(Error::Gpu(GpuError::F32Only { .. })) => {}
                other => panic!("{:?}", other.map(|v| v.len())),
            }
        },
    );
}

#[test]
fn host_memory_of_a_huge_plate_on_a_software_adapter_is_known_before_allocating() {
    // `sweep --backend gpu --m-max 9000000 --n-max 40 --bins 4` on lavapipe
    // (128 MiB bindings, buffers in host memory): 360,000,040 modes of 16 + 4
    // bytes in f32 mode buffers, whatever the plan.
    let n_modes = 9_000_001 * 40;
    let limits = Limits {
        max_binding: 128 << 20,
        max_groups: 65_535,
    };
    let plan = Plan::new(n_modes, 4, 2048, limits, SIZES_F32);
    let unified = plan.host_bytes(SIZES_F32, true);
    assert!(unified.device >= n_modes as u128 * 20, "{unified:?}");
    // Uploads are flushed one mode batch at a time.
    assert!(unified.staging <= (128 << 20) / 16 * 20, "{unified:?}");
    assert_eq!(unified.output, 4 * 16);
    let discrete = plan.host_bytes(SIZES_F32, false);
    assert_eq!((discrete.device, discrete.staging), (0, unified.staging));
    // 6 GiB, about half of what a 24 GiB machine has left once the 11.5 GB
    // f64 modal set exists (the command line's budget), is refused, naming
    // what and how much.
    match unified.check(
        Some(6 << 30),
        "the GPU f32 evaluation of 360000040 modes x 4 bins",
    ) {
        Err(Error::TooLarge {
            what,
            needed_bytes,
            limit_bytes,
            ..
        }) => {
            assert_eq!((needed_bytes, limit_bytes), (unified.total(), 6 << 30));
            assert!(
                what.contains("360000040 modes") && what.contains("device buffers"),
                "{what}"
            );
        }
        other => panic!("{other:?}"),
    }
    assert!(unified.check(None, "unlimited").is_ok());
    assert!(unified.check(Some(unified.total()), "exactly").is_ok());
}

#[test]
fn gpu_calls_over_the_host_budget_are_refused_and_within_it_run() {
    with_gpu(
        "gpu_calls_over_the_host_budget_are_refused_and_within_it_run",
        |ctx| {
            let set = random_set(97, 5000);
            let w = omegas(300, 3000.0);
            // On a software or integrated adapter the device buffers are
            // host memory, and count.
            let unified = ctx.unified_memory();
            assert_eq!(unified, adapter::shares_host_memory(ctx.info().device_type));
            let need = ctx
                .plan(set.len(), w.len(), Options::default())
                .host_bytes(SIZES_F32, unified)
                .total();
            let budget = |b: u128| Options {
                host_budget_bytes: Some(b),
                ..Options::default()
            };
            match ctx.evaluate(&set, &w, budget(need - 1), &|_| {}) {
                Err(Error::TooLarge {
                    what, needed_bytes, ..
                }) => {
                    assert_eq!(needed_bytes, need);
                    assert!(what.contains("5000 modes x 300 bins"), "{what}");
                }
                other => panic!("{:?}", other.map(|v| v.0.len())),
            }
            check_gpu(ctx, "exact budget", &set, &w, budget(need), 5e-6);
            let offsets = [0, 10, 2000, 5000];
            let need = ctx
                .group_plan(&offsets, w.len(), Options::default())
                .host_bytes(SIZES_F32, unified)
                .total();
            assert!(matches!(
                ctx.group_sums_with(&set, &offsets, &w, budget(need - 1), &|_| {}),
                Err(Error::TooLarge { .. })
            ));
            let got = ctx
                .group_sums_with(&set, &offsets, &w, budget(need), &|_| {})
                .unwrap();
            check_group_sums("exact budget", &set, &offsets, &w, &got);
        },
    );
}

#[test]
fn f64_cases_skip_on_an_adapter_without_shader_f64() {
    // No adapter without SHADER_F64 need exist here: the decision is a
    // function of the feature flags, tested on made-up ones.
    let none = Capabilities::from_features(wgpu::Features::empty());
    let f64 = Capabilities::from_features(wgpu::Features::SHADER_F64);
    assert_eq!(gpu_case(none, Precision::F32, "gl"), Case::Run);
    assert_eq!(gpu_case(f64, Precision::F64, "vk"), Case::Run);
    match gpu_case(none, Precision::F64, "ANGLE (gl)") {
        Case::Skip(why) => assert!(
            why.contains("SHADER_F64") && why.contains("ANGLE (gl)"),
            "{why}"
        ),
        Case::Run => panic!("f64 would run without SHADER_F64"),
    }
    // The library refuses f64 there by the same rule.
    assert_eq!(
        none.require(Precision::F64, "x"),
        Err(GpuError::NoShaderF64 {
            adapter: "x".into()
        })
    );
    assert!(none.features().is_empty());
    assert!(f64.features().contains(wgpu::Features::SHADER_F64));
}

#[test]
fn adapter_choice_follows_the_request() {
    use wgpu::DeviceType::{Cpu, DiscreteGpu, IntegratedGpu};
    let c = |name: &str, device_type, shader_f64| Candidate {
        name: name.into(),
        device_type,
        caps: Capabilities {
            shader_f64,
            timestamps: false,
        },
    };
    let cands = [
        c("llvmpipe (LLVM 15)", Cpu, true),
        c("Intel UHD 620", IntegratedGpu, false),
        c("RTX 4090", DiscreteGpu, false),
    ];
    let req = |hardware_only, precision| AdapterRequest {
        hardware_only,
        precision,
    };
    let choose = |name: Option<&str>, r| adapter::choose(&cands, name, r, None);
    assert_eq!(choose(None, req(false, Precision::F32)), Ok(2));
    assert_eq!(choose(None, req(true, Precision::F32)), Ok(2));
    // f64: the best adapter that has it, software included unless excluded.
    assert_eq!(choose(None, req(false, Precision::F64)), Ok(0));
    assert_eq!(
        choose(None, req(true, Precision::F64)),
        Err(GpuError::NoShaderF64 {
            adapter: "RTX 4090".into()
        })
    );
    assert_eq!(choose(Some("INTEL"), req(false, Precision::F32)), Ok(1));
    // The only name match is a software adapter, which hardware_only leaves out.
    assert!(matches!(
        choose(Some("pipe"), req(true, Precision::F32)),
        Err(GpuError::NoAdapter {
            hardware_only: true,
            ..
        })
    ));
    let e = choose(Some("radeon"), req(false, Precision::F32))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("WGPU_ADAPTER_NAME=\"radeon\"") && e.contains("RTX 4090"),
        "{e}"
    );
    let soft = [c("llvmpipe", Cpu, true)];
    let e = adapter::choose(&soft, None, req(true, Precision::F32), None)
        .unwrap_err()
        .to_string();
    assert!(e.contains("no hardware") && e.contains("llvmpipe"), "{e}");
    let e = adapter::choose(&[], None, req(false, Precision::F32), Some("gl"))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("WGPU_BACKEND=\"gl\"") && e.contains("lavapipe"),
        "{e}"
    );
}

#[test]
fn wgpu_backend_values_are_parsed_and_unknown_ones_refused() {
    use wgpu::Backends;
    assert_eq!(adapter::parse_backends("vulkan"), Ok(Backends::VULKAN));
    assert_eq!(
        adapter::parse_backends(" Vulkan, gl "),
        Ok(Backends::VULKAN | Backends::GL)
    );
    assert_eq!(adapter::parse_backends("vk,"), Ok(Backends::VULKAN));
    for (value, unknown) in [("bogus", "bogus"), ("vulkan,bogus", "bogus"), (",", ",")] {
        let e = adapter::parse_backends(value).unwrap_err();
        assert_eq!(
            e,
            GpuError::UnknownBackend {
                value: value.into(),
                unknown: unknown.into()
            }
        );
        let m = e.to_string();
        assert!(m.contains(&format!("WGPU_BACKEND={value:?}")), "{m}");
    }
}

#[test]
fn gpu_errors_name_parameters_not_flags() {
    let s = String::from;
    let errors = [
        GpuError::UnknownBackend {
            value: s("x"),
            unknown: s("x"),
        },
        GpuError::NoAdapter {
            backends: Some(s("vulkan")),
            wanted_name: Some(s("y")),
            hardware_only: true,
            found: vec![s("z")],
        },
        GpuError::NoShaderF64 { adapter: s("a") },
        GpuError::RequestDevice {
            adapter: s("a"),
            reason: s("r"),
        },
        GpuError::Pipeline {
            adapter: s("a"),
            reason: s("r"),
        },
        GpuError::BindingTooLarge {
            what: s("w"),
            bytes: 2,
            limit_bytes: 1,
        },
        GpuError::Upload { bytes: 1 },
        GpuError::Readback { reason: s("r") },
        GpuError::NotRepresentable {
            mode: 1,
            pole: s("p"),
            residue: s("r"),
        },
        GpuError::F32Only {
            operation: "group sums",
        },
    ];
    for e in errors {
        let m = Error::Gpu(e).to_string();
        assert!(!m.contains("--"), "{m}");
        assert!(m.starts_with("gpu: "), "{m}");
    }
}

#[test]
fn runtime_dir_check_matches_what_the_loader_accepts() {
    use std::ffi::OsStr;
    let tmp = tempfile::tempdir().unwrap();
    let file = tmp.path().join("f");
    std::fs::write(&file, "").unwrap();
    assert!(adapter::runtime_dir_is_valid(Some(tmp.path().as_os_str())));
    for bad in [
        None,
        Some(OsStr::new("")),
        Some(OsStr::new("relative/dir")),
        Some(file.as_os_str()),
    ] {
        assert!(!adapter::runtime_dir_is_valid(bad), "{bad:?}");
    }
    assert!(!adapter::runtime_dir_is_valid(Some(OsStr::new(
        "/nonexistent/tiresweep"
    ))));
}

fn tiresweep_cmd(backend: &str, out: &std::path::Path) -> std::process::Command {
    let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_tiresweep"));
    c.args(["sweep", "--backend", backend, "--quiet", "--out"])
        .arg(out)
        .args(["--bins", "8", "--m-max", "10", "--n-max", "2"]);
    c
}

#[test]
fn a_bogus_wgpu_backend_is_an_error_naming_the_variable_and_its_value() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x");
    for backend in ["gpu", "auto"] {
        let o = tiresweep_cmd(backend, &out)
            .env("WGPU_BACKEND", "bogus")
            .output()
            .unwrap();
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "--backend {backend}: {e}");
        assert!(
            e.contains("WGPU_BACKEND=\"bogus\""),
            "--backend {backend}: {e}"
        );
        assert_eq!(e.matches("not recognised").count(), 1, "{e}");
        assert!(!out.exists());
    }
}

#[test]
fn probing_for_a_gpu_prints_nothing_without_a_valid_xdg_runtime_dir() {
    let dir = tempfile::tempdir().unwrap();
    let run = |backend: &str, xdg: Option<&str>| {
        let out = dir
            .path()
            .join(format!("{backend}-{}", xdg.unwrap_or("unset").len()));
        let mut c = tiresweep_cmd(backend, &out);
        match xdg {
            None => c.env_remove("XDG_RUNTIME_DIR"),
            Some(v) => c.env("XDG_RUNTIME_DIR", v),
        };
        let o = c.output().unwrap();
        let e = String::from_utf8_lossy(&o.stderr).into_owned();
        assert!(
            o.status.success(),
            "--backend {backend}, XDG_RUNTIME_DIR {xdg:?}: {e}"
        );
        assert_eq!(e, "", "--backend {backend}, XDG_RUNTIME_DIR {xdg:?}");
    };
    let cases = [
        None,
        Some(""),
        Some("relative/dir"),
        Some("/nonexistent/tiresweep"),
    ];
    // auto probes for an adapter whatever it finds, then may take the CPU.
    for xdg in cases {
        run("auto", xdg);
    }
    with_gpu("probing_for_a_gpu_prints_nothing (--backend gpu)", |_| {
        for xdg in cases {
            run("gpu", xdg);
        }
    });
}
