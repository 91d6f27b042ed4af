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
//! rating many meshes or load cases keeps one. `libm-floor`: the transcendental calls of
//! one `full-plain` rating alone (`libm_floor`), the part of its time that its results' bits fix. Under `--calls N CASE` only the case named CASE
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
    // The floor: the libm calls one plain rating makes, alone (see `libm_floor`).
    let floor_at = std::cell::Cell::new(0u32);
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
            "the libm calls of one plain rating alone (12 sincos, 9 pow, 3 tan, 3 cos, 2 acos, cbrt, exp2)",
            Box::new(|| {
                let k = floor_at.get();
                floor_at.set(k.wrapping_add(1));
                black_box(libm_floor(black_box(f64::from(k % 64) * 1e-4)));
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

/// The transcendental calls one plain rating of ISO/TR 6336-30 Example 1 makes (`full-plain`,
/// counted by callgrind: 12 `sincos`, 9 `pow`, 3 `tan`, 3 `cos`, 2 `acos`, one `cbrt` and one
/// `exp2`), alone, on arguments of the ranges the rating gives them (`e` moves them by at most
/// 0.0063 so that no call is folded or repeated): the time no rearranging of the rating's own
/// code can take below while its results keep their bits, since each of these calls is of a
/// different argument. By call site (ISO 6336-3:2006 6.2, ISO 6336-1, -2, ISO 1328-1):
fn libm_floor(e: f64) -> f64 {
    let mut s = 0.0;
    // Both gears' 30° tangent iteration (Eq. (14)): three Newton steps from π/6, then γ_e and
    // α_Fen (Eqs. (4), (10)).
    for th in [0.61, 0.58, 0.575, 0.64, 0.60, 0.598, 0.07, 0.38, 0.06, 0.41] {
        let (a, b) = (th + e).sin_cos();
        s += a * b;
    }
    // α_n and α_wt of the geometry.
    for a in [0.349, 0.37] {
        let (x, y) = (a + e).sin_cos();
        s += x - y;
    }
    // Y_S of both gears (Eq. (15)); K_Fβ (ISO 6336-1 Eq. (57)); Z_NT, Y_NT of both gears; Z_R
    // (ISO 6336-2 Eq. (35)); one more of the preparation's.
    for (b, x) in [(2.4, 0.47), (2.9, 0.45), (1.21, 0.88), (0.31, -0.0756), (1.7, -0.0756), (0.31, -0.0297)] {
        s += (b + e).powf(x);
    }
    for (b, x) in [(1.7, -0.0297), (0.62, 0.08), (1.08, 0.2)] {
        s += (b + e).powf(x);
    }
    // tan β, tan α_t, tan α_wt; cos β, cos β_b, cos α_t.
    for a in [0.262, 0.364, 0.37] {
        s += (a + e).tan();
    }
    for a in [0.262, 0.246, 0.364] {
        s += (a + e).cos();
    }
    // α_en of both gears (Eq. (9)); ρ_red's cube root in Z_R (Eq. (36)); ISO 1328-1's 2^(Q−5)/2.
    s += (0.89 + e).acos() + (0.93 + e).acos() + (0.62 + e).cbrt() + (0.5 + e).exp2();
    s
}
