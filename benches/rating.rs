//! Speed of one mesh rating, measured (not asserted): `cargo bench --bench rating`.
//!
//! The mesh is ISO/TR 6336-30 Example 1 (designs/iso-tr-6336-30-example-1.toml, through the
//! same gear-pair inputs `check` rates), once with the design's override (K_Hβ = 1.16 given)
//! and once without any override: a whole rating from the inputs (`rate_pair`: the mesh
//! prepared, then its load case), and a further load case on the mesh already prepared
//! (`PreparedMesh::rate`, 80 % of the torque at 120 % of the speed, half the cycles). Each
//! figure is the CPU time per rating (the thread's, so that waiting for a core on a shared
//! machine does not count): the median and the spread (fastest and slowest) of 21 samples of
//! 20 000 ratings each, on one core. Cases: `full-override`, `full-plain`,
//! `further-override`, `further-plain` (`cargo bench --bench rating -- further` runs these two),
//! and `cycles-override`, `cycles-plain`: the further load case at a quarter of its cycles from
//! its rating (`PreparedMesh::rate_at_cycles`, which `rating::planetary::rate_at_life` calls; no sweep does since 8c06096), beside
//! `fewer-plain`, the same load case at those cycles rated afresh; `stage-fresh` and
//! `stage-again`: the designs/ngw-study.toml stage at 1.5 times its hours, rated afresh and from
//! its rating at its own hours (`planetary::rate_at_life`; the stage afresh here prepares its
//! meshes again, which a sweep reuses, so the sweep would gain far less: README "Speed");
//! `into-full-override`, `into-full-plain`, `into-further-override`, `into-further-plain`: the
//! first four into a caller's buffer (`rate_pair_into`, `PreparedMesh::rate_into`), as a caller
//! rating many meshes or load cases keeps one. `libm-floor`: glibc's
//! transcendental calls of one `full-plain` rating alone, on its own arguments (`libm_floor`). Under `--calls N CASE` only the case named CASE
//! runs; otherwise every case whose name contains CASE.
//!
//! For instruction counts, run one case a given number of times under callgrind and take the
//! difference of two counts (the set-up is the same in both):
//! `valgrind --tool=callgrind target/release/deps/rating-* --calls 2000 full-override` and
//! `... --calls 0 full-override`, then (Ir₂₀₀₀ − Ir₀)/2000.

use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

use coupler_design::design::{AnyDesign, PairScope};
use coupler_design::rating::gear_pair::{self, LoadPoint};
use coupler_design::rating::{Method, Overrides, PairLoad, PairRating, planetary, rate_pair, rate_pair_into};

/// The allocator the binary uses (src/main.rs), so that in-process figures match it.
#[global_allocator]
static GLOBAL: coupler_design::alloc::Allocator = coupler_design::alloc::Allocator;

const SAMPLES: usize = 21;
const CALLS_PER_SAMPLE: usize = 20_000;

/// CPU time this thread has run, in seconds (`clock_gettime(CLOCK_THREAD_CPUTIME_ID)`, in
/// nanoseconds: /proc/thread-self/schedstat moved in steps of about 4 ms on this kernel, which
/// put the medians on a 0.2 µs grid): on a machine shared with other jobs the wall time
/// includes waiting for a core; None where the clock is not given.
fn thread_cpu_s() -> Option<f64> {
    let mut t = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: `t` is a valid timespec for the call to write.
    let ok = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) } == 0;
    ok.then_some(t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9)
}

/// The time of one call: CPU time where the kernel gives it, else wall time.
fn now() -> f64 {
    thread_cpu_s().unwrap_or_else(|| {
        static START: std::sync::OnceLock<Instant> = std::sync::OnceLock::new();
        START.get_or_init(Instant::now).elapsed().as_secs_f64()
    })
}

/// Median, fastest and slowest of `f` run `CALLS_PER_SAMPLE` times per sample, in µs per call
/// of this thread's CPU time.
fn measure(f: &dyn Fn()) -> (f64, f64, f64) {
    for _ in 0..CALLS_PER_SAMPLE {
        f();
    }
    let mut t: Vec<f64> = (0..SAMPLES)
        .map(|_| {
            let s = now();
            for _ in 0..CALLS_PER_SAMPLE {
                f();
            }
            (now() - s) / CALLS_PER_SAMPLE as f64 * 1e6
        })
        .collect();
    t.sort_by(f64::total_cmp);
    (t[SAMPLES / 2], t[0], t[SAMPLES - 1])
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let args: Vec<String> = std::env::args().skip(1).filter(|a| a != "--bench").collect();
    // `--calls N CASE`: only CASE, N times, for callgrind.
    let calls = args.iter().position(|a| a == "--calls").map(|i| match args.get(i + 1).map(|n| n.parse::<usize>()) {
        Some(Ok(n)) => n,
        _ => {
            eprintln!("usage: rating --calls N CASE (N a count of ratings)");
            std::process::exit(2)
        }
    });
    let only: Option<&str> =
        args.iter().rfind(|a| !a.starts_with('-') && a.parse::<usize>().is_err()).map(|s| s.as_str());
    // Under `--calls` only the case of that name (`full-plain` is part of `into-full-plain`).
    let want = |name: &str| only.is_none_or(|o| if calls.is_some() { name == o } else { name.contains(o) });

    let AnyDesign::GearPair(d) = coupler_design::design::load_any(&root.join("designs/iso-tr-6336-30-example-1.toml"))
        .expect("the bundled design reads")
    else {
        panic!("designs/iso-tr-6336-30-example-1.toml is a gear pair");
    };
    let geo = gear_pair::geometry(&d);
    let n1 = 60.0 * d.pinion_speed_rpm * d.life_h;
    let at = LoadPoint {
        torque_nm: d.pinion_torque_nm,
        speed_rpm: d.pinion_speed_rpm,
        cycles: [n1, n1 * f64::from(d.pinion_teeth) / f64::from(d.wheel_teeth)],
        k_a: d.application_factor,
        beyond: d.beyond_endurance,
    };
    let none = Overrides::new();
    let given = d.overrides.get(&PairScope::Mesh).expect("the design gives K_Hβ");
    let (with_override, _) = gear_pair::input(&d, &geo, at, given, &none);
    let (without, _) = gear_pair::input(&d, &geo, at, &none, &none);

    // A further load case on the same mesh: 80 % of the torque at 120 % of the speed.
    let further = PairLoad {
        f_t_n: 0.8 * with_override.f_t_n,
        n1_rpm: 1.2 * with_override.n1_rpm,
        load_cycles: with_override.load().load_cycles.map(|n| 0.5 * n),
        ..with_override.load()
    };
    let prepared = [Method::default().prepare(&with_override), Method::default().prepare(&without)];
    // The further load case's rating at a quarter of its cycles, from that rating (a sweep of
    // the life hours).
    let prior = [prepared[0].rate(&further), prepared[1].rate(&further)];
    let fewer = further.load_cycles.map(|n| 0.25 * n);
    let further_fewer = PairLoad { load_cycles: fewer, ..further };
    // A rating of the prepared mesh is rated again (a None would time the refusal only).
    assert!(prior.iter().zip(&prepared).all(|(r, m)| m.rate_at_cycles(r, fewer).is_some()));
    // The stage of designs/ngw-study.toml over its load cases, as a sweep of rating.life_h
    // rates it per variant: afresh, and from the rating at the design's hours.
    let study = {
        let path = root.join("designs/ngw-study.toml");
        let text = std::fs::read_to_string(&path).expect("the bundled study reads");
        coupler_design::analyse(coupler_design::design::parse("designs/ngw-study.toml", &text).expect("it parses"))
    };
    let set = study.gear_stage.chosen.as_ref().and_then(|c| c.gear_set.as_ref()).expect("the study has a gear set");
    let (_, memo) = planetary::rate_kept(&study.design, set, &study.couplings);
    let mut longer = study.design.clone();
    longer.rating.life_h *= 1.5;
    // The buffers of `rate_into` (a caller rating many load cases keeps one).
    let buffers: [std::cell::RefCell<PairRating>; 4] = Default::default();
    // The floor: the libm calls one plain rating makes, alone (see `libm_floor`), on the
    // arguments the gdb trace printed (rad; pow's base and exponent).
    let floor_args = LibmArgs {
        cos: [0.27576202181510406, 0.25873694031218536, 0.36162719037830543],
        tan: [0.27576202181510406, 0.36162719037830543, 0.36767271654588557],
        geometry_sin_cos: [0.3490658503988659, 0.36767271654588557],
        forms: [
            FormArgs {
                newton: [0.795344911882671, 0.7891453582935081, 0.7891392294484189],
                acos_x: 0.9178612401555034,
                gamma_fen: [0.07930311703254364, 0.3288353943094954],
                y_s: (1.7406490386493323, 0.41509938035397687),
            },
            FormArgs {
                newton: [0.998470694708387, 0.9927869803897975, 0.992784162116717],
                acos_x: 0.9350676254637182,
                gamma_fen: [0.011880323212375879, 0.3504662076294879],
                y_s: (2.3850435680459983, 0.41391699138514493),
            },
        ],
        y_r: (11.0, 0.1),
        exp2_x: 0.0,
        cbrt_x: 0.45758767085708446,
        z_r: (0.6488513803332613, 0.07999999999999999),
        load_case: [
            (1.059240586493129, 0.8137763485105127),
            (21.6, -0.030673687183004554),
            (360.0, -0.020035056381167243),
            (3.5650485436893207, -0.030673687183004554),
            (59.417475728155345, -0.020035056381167243),
        ],
    };
    type Case<'a> = (&'static str, &'static str, Box<dyn Fn() + 'a>);
    let cases: [Case; 14] = [
        (
            "full-override",
            "one mesh rating, with K_Hβ given",
            Box::new(|| {
                black_box(rate_pair(black_box(&with_override)));
            }),
        ),
        (
            "full-plain",
            "one mesh rating, no override",
            Box::new(|| {
                black_box(rate_pair(black_box(&without)));
            }),
        ),
        (
            "further-override",
            "a further load case on the prepared mesh, with K_Hβ given",
            Box::new(|| {
                black_box(black_box(&prepared[0]).rate(black_box(&further)));
            }),
        ),
        (
            "further-plain",
            "a further load case on the prepared mesh, no override",
            Box::new(|| {
                black_box(black_box(&prepared[1]).rate(black_box(&further)));
            }),
        ),
        (
            "into-full-override",
            "one mesh rating into a caller's buffer (rate_pair_into), with K_Hβ given",
            Box::new(|| {
                rate_pair_into(black_box(&with_override), &mut buffers[0].borrow_mut());
                black_box(&buffers[0]);
            }),
        ),
        (
            "into-full-plain",
            "one mesh rating into a caller's buffer (rate_pair_into), no override",
            Box::new(|| {
                rate_pair_into(black_box(&without), &mut buffers[1].borrow_mut());
                black_box(&buffers[1]);
            }),
        ),
        (
            "into-further-override",
            "a further load case into a caller's buffer (PreparedMesh::rate_into), with K_Hβ given",
            Box::new(|| {
                black_box(&prepared[0]).rate_into(black_box(&further), &mut buffers[2].borrow_mut());
                black_box(&buffers[2]);
            }),
        ),
        (
            "into-further-plain",
            "a further load case into a caller's buffer (PreparedMesh::rate_into), no override",
            Box::new(|| {
                black_box(&prepared[1]).rate_into(black_box(&further), &mut buffers[3].borrow_mut());
                black_box(&buffers[3]);
            }),
        ),
        (
            "cycles-override",
            "the further load case at other load cycles, from its rating, with K_Hβ given",
            Box::new(|| {
                black_box(black_box(&prepared[0]).rate_at_cycles(black_box(&prior[0]), black_box(fewer)));
            }),
        ),
        (
            "fewer-plain",
            "the further load case at a quarter of its cycles, rated afresh, no override",
            Box::new(|| {
                black_box(black_box(&prepared[1]).rate(black_box(&further_fewer)));
            }),
        ),
        (
            "cycles-plain",
            "the further load case at other load cycles, from its rating, no override",
            Box::new(|| {
                black_box(black_box(&prepared[1]).rate_at_cycles(black_box(&prior[1]), black_box(fewer)));
            }),
        ),
        (
            "libm-floor",
            "glibc's calls of one plain rating alone, on its arguments (12 sincos, 9 pow, 3 tan, 3 cos, 2 acos, cbrt, exp2)",
            Box::new(|| {
                black_box(libm_floor(black_box(&floor_args)));
            }),
        ),
        (
            "stage-fresh",
            "the designs/ngw-study.toml stage over its load cases at 1.5 times its hours, rated afresh",
            Box::new(|| {
                black_box(planetary::rate(black_box(&longer), set, &study.couplings));
            }),
        ),
        (
            "stage-again",
            "the same from the stage's rating at its own hours (planetary::rate_at_life)",
            Box::new(|| {
                black_box(planetary::rate_at_life(black_box(&longer), set, &study.couplings, &memo));
            }),
        ),
    ];
    for (name, what, f) in &cases {
        if !want(name) {
            continue;
        }
        if let Some(n) = calls {
            for _ in 0..n {
                f();
            }
            continue;
        }
        let (med, lo, hi) = measure(f.as_ref());
        println!("ISO/TR 6336-30 Example 1, {what}: median {med:.3} µs (fastest {lo:.3}, slowest {hi:.3})");
    }
}

/// The transcendental calls one plain rating of ISO/TR 6336-30 Example 1 makes (`full-plain`:
/// 12 `sincos`, 9 `pow`, 3 `tan`, 3 `cos`, 2 `acos`, one `cbrt` and one `exp2`), alone, in its
/// order and on its own arguments, traced from one `--calls 1 into-full-plain` run less a
/// `--calls 0` run under gdb (breakpoints on glibc's `__sincos_fma`, `pow`, `__tan_fma`,
/// `__cos_fma`, `acos`, `exp2` and the `cbrt` of compiler-builtins, printing `xmm0`/`xmm1`):
/// the time of glibc's calls that no rearranging of the rating's own code can take below while
/// its results keep their bits, since each is of a different argument. The count is this mesh's:
/// the 30° tangent iteration stops on its step, three steps a gear here.
fn libm_floor(a: &LibmArgs) -> f64 {
    let mut s = 0.0;
    // The geometry (`iso6336_2006::Geometry::of`): cos β, cos β_b, cos α_t; tan β, tan α_t,
    // tan α_wt; then (sin, cos) of α_n and α_wt.
    for x in a.cos {
        s += x.cos();
    }
    for x in a.tan {
        s += x.tan();
    }
    for x in a.geometry_sin_cos {
        let (p, q) = x.sin_cos();
        s += p * q;
    }
    // Each gear's tooth form (ISO 6336-3:2006 6.2): three Newton steps of Eq. (14) from π/6, then
    // α_en = acos(d_bn / d_en) (Eq. (9)), γ_e and α_Fen (Eqs. (10), (4)) and Y_S's power
    // (Eq. (15)).
    for g in &a.forms {
        for x in g.newton {
            let (p, q) = x.sin_cos();
            s += p * q;
        }
        s += g.acos_x.acos();
        for x in g.gamma_fen {
            let (p, q) = x.sin_cos();
            s += p * q;
        }
        s += g.y_s.0.powf(g.y_s.1);
    }
    // The preparation: Y_RrelT's (R_z + 1)^0.1 (ISO 6336-3:2006 Eq. (46)); ISO 1328-1:1995's
    // 2^((Q − 5)/2); ρ_red's cube root and Z_R's power (ISO 6336-2:2006 Eqs. (36), (35)).
    s += a.y_r.0.powf(a.y_r.1) + a.exp2_x.exp2() + a.cbrt_x.cbrt() + a.z_r.0.powf(a.z_r.1);
    // The load case: K_Fβ = K_Hβ^N_F (ISO 6336-1:2006 Eq. (57)), then Z_NT and Y_NT of each gear
    // (ISO 6336-2:2006 Table 2, ISO 6336-3:2006 Table 3, as `rating::life` forms them).
    for (b, e) in a.load_case {
        s += b.powf(e);
    }
    s
}

/// The arguments of [`libm_floor`], as the gdb trace printed them.
struct LibmArgs {
    cos: [f64; 3],
    tan: [f64; 3],
    geometry_sin_cos: [f64; 2],
    forms: [FormArgs; 2],
    y_r: (f64, f64),
    exp2_x: f64,
    cbrt_x: f64,
    z_r: (f64, f64),
    load_case: [(f64, f64); 5],
}

/// One gear's tooth-form arguments of [`libm_floor`].
struct FormArgs {
    newton: [f64; 3],
    acos_x: f64,
    gamma_fen: [f64; 2],
    y_s: (f64, f64),
}
