//! Speed of coupler-design, measured (not asserted): `cargo bench`.
//!
//! 1. one whole `check designs/ngw.toml` process (spawned, wall time, median of 30);
//! 2. one mesh rating, every ISO 6336 factor and both stresses (the sun–planet mesh of the
//!    paper's stage in its 2 B case, median time per call over many calls on one core);
//! 3. what-if sweeps of designs/ngw-study.toml on all cores: keys that do not feed the
//!    tooth-count search and keys that do (variants/s, median and spread of three runs), then
//!    10 000, 100 000 and 1 000 000 variants with the peak memory after each to show that it
//!    stays flat (`BENCH_SWEEP_MAX=100000` stops earlier);
//! 4. the time-domain simulation: one 10 s manoeuvre, and all eight runs of the paper's
//!    section 5 (`cargo bench -- simulate`).

use std::path::Path;
use std::time::Instant;

use coupler_design::whatif::{self, Objective, SweepSpec};

/// The allocator the binary uses (src/main.rs), so that in-process figures match it.
#[global_allocator]
static GLOBAL: coupler_design::alloc::Allocator = coupler_design::alloc::Allocator;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// CPU time this thread has run, in seconds (/proc/thread-self/schedstat, nanoseconds): on a
/// machine shared with other jobs the wall time includes waiting for a core.
fn thread_cpu_s() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(0.0, |ns| ns * 1e-9)
}

fn peak_rss_kb() -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines().find(|l| l.starts_with("VmHWM:")).and_then(|l| l.split_whitespace().nth(1)?.parse().ok())
        })
        .unwrap_or(0)
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let bin = env!("CARGO_BIN_EXE_coupler-design");
    let only = std::env::args().nth(1).filter(|a| !a.starts_with('-'));
    let want = |name: &str| only.as_deref().is_none_or(|o| name.contains(o));

    if want("check") {
        let mut t = Vec::new();
        for _ in 0..30 {
            let s = Instant::now();
            let out = std::process::Command::new(bin)
                .current_dir(root)
                .args(["check", "designs/ngw.toml"])
                .output()
                .expect("runs");
            assert!(out.status.code() == Some(1));
            t.push(s.elapsed().as_secs_f64());
        }
        println!("check designs/ngw.toml (whole process): median {:.2} ms over 30 runs", median(t) * 1e3);
    }

    if want("resources") {
        // Issue 9's stated bounds, measured on the largest inputs the reader accepts: the
        // tooth-count search of i = 20 ± 19 % with 1 planet over designs/ngw-study.toml's 17 to
        // 60 sun teeth (19 298 candidates, within MAX_SEARCH_CANDIDATES) plus its alternatives,
        // and a check of MAX_LOAD_CASES load cases. Each as a process: wall time and peak RSS.
        let dir = std::env::temp_dir().join(format!("coupler-bench-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let mut many = std::fs::read_to_string(root.join("designs/ngw-study.toml")).unwrap();
        let case =
            "\n[[load_cases]]\nname = \"c{i}\"\nregime = \"steady\"\nradius_in_treads = {r}\nyaw_rate_rad_s = 1.309\n";
        let have = many.matches("[[load_cases]]").count();
        for i in have..coupler_design::design::MAX_LOAD_CASES {
            many.push_str(&case.replace("{i}", &i.to_string()).replace("{r}", &format!("{}", 2.0 + i as f64 * 0.01)));
        }
        std::fs::write(dir.join("many.toml"), &many).unwrap();
        let study = root.join("designs/ngw-study.toml");
        let runs: [(&str, Vec<String>); 2] = [
            (
                "largest accepted tooth search (19 298 candidates + alternatives)",
                [
                    "teeth",
                    study.to_str().unwrap(),
                    "--ratio",
                    "20",
                    "--tolerance-pct",
                    "19",
                    "--planets",
                    "1",
                    "--top",
                    "1",
                ]
                .map(String::from)
                .to_vec(),
            ),
            (
                "check with MAX_LOAD_CASES load cases",
                ["check", dir.join("many.toml").to_str().unwrap(), "--format", "json"].map(String::from).to_vec(),
            ),
        ];
        for (what, args) in runs {
            let s = Instant::now();
            let out = std::process::Command::new("/usr/bin/time")
                .args(["-f", "%M"])
                .arg(bin)
                .args(&args)
                .output()
                .expect("runs");
            let wall = s.elapsed().as_secs_f64();
            let err = String::from_utf8_lossy(&out.stderr);
            let kb = err.lines().last().and_then(|l| l.trim().parse::<u64>().ok()).unwrap_or(0);
            println!(
                "{what}: {wall:.2} s, peak {:.0} MiB, {} bytes out, exit {:?}",
                kb as f64 / 1024.0,
                out.stdout.len(),
                out.status.code()
            );
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    let text = std::fs::read_to_string(root.join("designs/ngw.toml")).unwrap();
    let design = coupler_design::design::parse("designs/ngw.toml", &text).unwrap();
    let a = coupler_design::analyse(design.clone());

    if want("rating") {
        let g = a.gear_stage.chosen.as_ref().unwrap().gear_set.as_ref().unwrap();
        // The sun–planet mesh of the 2 B case (outer side) as the planetary driver sets it up.
        let c = &a.couplings[6].outer;
        let sp = coupler_design::gears::kinematics::speeds(g.teeth, c.propulsion.speed_rpm, c.ring_speed_rpm);
        let none = coupler_design::rating::Overrides::new();
        let f_t = 2000.0 * c.sun_torque_nm / (g.sun.reference_diameter_mm * 3.0);
        let [mesh, _] =
            coupler_design::rating::planetary::pair_inputs(&design, g, [3.9e7, 6.0e6, 7.3e6], f_t, &sp, &none);
        let mut samples = Vec::new();
        for _ in 0..20 {
            let n = 20_000;
            let s = Instant::now();
            for _ in 0..n {
                std::hint::black_box(coupler_design::rating::rate_pair(std::hint::black_box(&mesh)));
            }
            samples.push(s.elapsed().as_secs_f64() / n as f64);
        }
        let fastest = samples.iter().copied().fold(f64::INFINITY, f64::min);
        println!(
            "one mesh rating (every ISO 6336 factor, contact and bending, both gears): median {:.2} µs, fastest sample {:.2} µs",
            median(samples) * 1e6,
            fastest * 1e6
        );
        let s = Instant::now();
        let n = 500;
        for _ in 0..n {
            std::hint::black_box(coupler_design::analyse(std::hint::black_box(design.clone())));
        }
        println!("one analyse() of designs/ngw.toml in-process: {:.1} µs", s.elapsed().as_secs_f64() / n as f64 * 1e6);
    }

    if want("simulate") {
        // 4. the time-domain simulation (src/simulate): one 10 s manoeuvre at the design's step
        //    (centre steering with the device), and all eight runs of designs/ngw.toml (four
        //    manoeuvres with and without the device), on one core, without time series.
        use coupler_design::simulate::{self, Capacities};
        let caps = Capacities::from_devices(&a.device_results);
        let spec = design.simulation.as_ref().unwrap();
        let m = &spec.manoeuvres[0];
        let mut one = Vec::new();
        let mut one_cpu = Vec::new();
        for _ in 0..15 {
            let (s, c) = (Instant::now(), thread_cpu_s());
            std::hint::black_box(simulate::run(&design, spec, &caps, m, true, 0.0).unwrap());
            one.push(s.elapsed().as_secs_f64());
            one_cpu.push(thread_cpu_s() - c);
        }
        let mut all = Vec::new();
        let mut all_cpu = Vec::new();
        for _ in 0..7 {
            let (s, c) = (Instant::now(), thread_cpu_s());
            std::hint::black_box(simulate::run_all(&design, "designs/ngw.toml", &caps, None, 0.0).unwrap());
            all.push(s.elapsed().as_secs_f64());
            all_cpu.push(thread_cpu_s() - c);
        }
        println!(
            "simulate: one 10 s manoeuvre ({}, {} s steps): median {:.1} ms wall, {:.1} ms CPU; all {} runs: median {:.1} ms wall, {:.1} ms CPU",
            m.name,
            spec.step_s,
            median(one) * 1e3,
            median(one_cpu) * 1e3,
            2 * spec.manoeuvres.len(),
            median(all) * 1e3,
            median(all_cpu) * 1e3
        );
    }

    if want("sweep") {
        // Issue 14's sweep targets on designs/ngw-study.toml (which searches its tooth counts):
        // keys that do not feed the search (rating.life_h × materials.sun) and keys that do
        // (planetary.target_ratio), each run three times for the median and spread, then one
        // long run for the memory (VmHWM is the process's peak so far: flat means it stops
        // growing between the sizes).
        let text = std::fs::read_to_string(root.join("designs/ngw-study.toml")).unwrap();
        let table = coupler_design::design::parse_toml("designs/ngw-study.toml", &text).unwrap();
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        let run = |vary: &[String]| {
            let s = Instant::now();
            let sweep = whatif::run(SweepSpec {
                path: "designs/ngw-study.toml",
                base: &table,
                dir: &root.join("designs"),
                variations: vary.iter().map(|v| whatif::parse_variation(v).unwrap()).collect(),
                objective: Objective::MinMass,
                keep: 10,
                max_variants: 10_000_000,
                progress: false,
                shard: None,
            })
            .unwrap();
            (sweep.total, s.elapsed().as_secs_f64())
        };
        let life = |n: usize| format!("rating.life_h=1000..{}:1", 1000 + n - 1);
        let cases: [(&str, Vec<String>); 2] = [
            ("keys that do not feed the search", vec![life(5000), "materials.sun=20CrMnTi,16MnCr5".into()]),
            ("keys that feed the search", vec!["planetary.target_ratio=5.0..7.0:0.001".into()]),
        ];
        for (what, vary) in &cases {
            let mut rates = Vec::new();
            let mut n = 0;
            for _ in 0..3 {
                let (total, secs) = run(vary);
                n = total;
                rates.push(total as f64 / secs);
            }
            let (lo, hi) = rates.iter().fold((f64::INFINITY, 0.0f64), |(l, h), r| (l.min(*r), h.max(*r)));
            println!(
                "sweep, {what} ({n} variants, {threads} threads): median {:.0} variants/s, spread {lo:.0} to {hi:.0}",
                median(rates.clone())
            );
        }
        for n in [10_000, 100_000, 1_000_000] {
            if std::env::var("BENCH_SWEEP_MAX").ok().and_then(|m| m.parse::<usize>().ok()).is_some_and(|m| n > m) {
                break;
            }
            let (total, secs) = run(&[life(n / 2), "materials.sun=20CrMnTi,16MnCr5".into()]);
            println!(
                "sweep of {total} variants (keys that do not feed the search): {secs:.1} s, {:.0} variants/s, peak RSS so far {} MiB",
                total as f64 / secs,
                peak_rss_kb() / 1024
            );
        }
    }
}
