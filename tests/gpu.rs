//! The GPU backend: shader validation, host/WGSL layout, CPU twins, and GPU
//! against the f64 reference on a real adapter (lavapipe in CI).

use crate::common::{omega, rng};
use crate::cpu::random_set;
use rand::Rng;
use std::sync::{Mutex, OnceLock};
use tiresweep::modal::ModalSet;
use tiresweep::model::plate::{self, Basis, PlateParams, PlatePoint, Truncation};
use tiresweep::model::ring::{self, PressureForm, RingParams, RingPoints};
use tiresweep::sweep::cpu;
use tiresweep::sweep::gpu::layout::{shader, Params, SHADERS, SHARED};
use tiresweep::sweep::gpu::plan::{Limits, Plan};
use tiresweep::sweep::gpu::twin::{self, SIZES_F32};
use tiresweep::sweep::gpu::{gpu_required, GpuContext, Options, Precision};
use tiresweep::verify::bin_errors;

/// One context for the whole test binary; `None` (with a visible message)
/// when no adapter exists and `TIRESWEEP_REQUIRE_GPU` is not 1.
pub fn with_gpu(test: &str, f: impl FnOnce(&mut GpuContext)) {
    static CTX: OnceLock<Mutex<Option<GpuContext>>> = OnceLock::new();
    let ctx = CTX.get_or_init(|| {
        Mutex::new(match GpuContext::new() {
            Ok(c) => {
                eprintln!("gpu tests on {}", c.describe());
                Some(c)
            }
            Err(e) if gpu_required() => panic!("TIRESWEEP_REQUIRE_GPU=1 but no adapter: {e}"),
            Err(e) => {
                eprintln!(
                    "SKIPPED gpu tests: {e} (set TIRESWEEP_REQUIRE_GPU=1 to make this a failure)"
                );
                None
            }
        })
    });
    let mut guard = ctx.lock().unwrap_or_else(|p| p.into_inner());
    match guard.as_mut() {
        Some(c) => f(c),
        None => eprintln!("SKIPPED {test}: no GPU adapter"),
    }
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
        let f64_many = twin::evaluate_f64(&set, &w, 64, tiny);
        let s3 = bin_errors(&set, &w, &f64_many, &reference).stats();
        assert!(s3.max_cond < 1e-13, "{name}: f64 twin {s3:?}");
    }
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
) {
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
            if ctx.has_f64() {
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
        check_gpu(
            ctx,
            "many batches",
            &random_set(51, 30_000),
            &omegas(5000, 3000.0),
            opts,
            5e-6,
        );
    });
}

#[test]
fn gpu_f64_kernel_matches_reference_to_1e12() {
    with_gpu("gpu_f64_kernel_matches_reference_to_1e12", |ctx| {
        let opts = Options {
            precision: Precision::F64,
            ..Options::default()
        };
        if !ctx.has_f64() {
            if gpu_required() {
                panic!("adapter {} has no SHADER_F64", ctx.describe());
            }
            eprintln!("SKIPPED f64 kernel: no SHADER_F64");
            return;
        }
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
