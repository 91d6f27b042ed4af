//! Speed of the time-domain simulation (issue 14's target: one 10 s manoeuvre of
//! designs/ngw.toml at its 2 ms step in at most 20 ms on one core; all eight runs of the paper's
//! section 5 in at most 0.2 s), measured, not asserted: `cargo bench --bench simulate`.
//!
//! Each figure is the median of repeated runs, as wall time and as this thread's CPU time
//! (/proc/thread-self/schedstat): on a machine shared with other jobs the wall time includes
//! the waits for a core, the CPU time does not. No time series is kept (`sample_s = 0`), as in
//! `check` with `load_cases_from = "simulation"`.

use std::time::Instant;

use coupler_design::simulate::{self, Capacities};

/// The allocator the binary uses (src/main.rs), so that in-process figures match it.
#[global_allocator]
static GLOBAL: coupler_design::alloc::Allocator = coupler_design::alloc::Allocator;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// CPU time this thread has run, in seconds.
fn thread_cpu_s() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(0.0, |ns| ns * 1e-9)
}

/// Median wall and CPU seconds of `f` over `n` calls.
fn time(n: usize, mut f: impl FnMut()) -> (f64, f64) {
    let (mut wall, mut cpu) = (Vec::new(), Vec::new());
    for _ in 0..n {
        let (s, c) = (Instant::now(), thread_cpu_s());
        f();
        wall.push(s.elapsed().as_secs_f64());
        cpu.push(thread_cpu_s() - c);
    }
    (median(wall), median(cpu))
}

fn main() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/designs/ngw.toml");
    let text = std::fs::read_to_string(path).expect("designs/ngw.toml");
    let design = coupler_design::design::parse("designs/ngw.toml", &text).expect("parses");
    let caps = Capacities::from_devices(&coupler_design::analyse(design.clone()).device_results);
    let spec = design.simulation.as_ref().expect("designs/ngw.toml has manoeuvres");
    println!("simulation of designs/ngw.toml, {} s steps, {} segments per track", spec.step_s, spec.segments_per_track);
    let mut worst: f64 = 0.0;
    for m in &spec.manoeuvres {
        for with in [true, false] {
            let (wall, cpu) = time(11, || {
                std::hint::black_box(simulate::run(&design, spec, &caps, m, with, 0.0).unwrap());
            });
            worst = worst.max(cpu);
            println!(
                "  {:<16} {:<8} {:>5.1} s: {:>6.2} ms CPU, {:>6.2} ms wall",
                m.name,
                if with { "with" } else { "without" },
                m.duration_s,
                cpu * 1e3,
                wall * 1e3
            );
        }
    }
    let (wall, cpu) = time(5, || {
        std::hint::black_box(simulate::run_all(&design, "designs/ngw.toml", &caps, None, 0.0).unwrap());
    });
    println!(
        "one 10 s manoeuvre: at most {:.2} ms CPU (target 20 ms); all {} runs: {:.1} ms CPU, {:.1} ms wall (target 200 ms)",
        worst * 1e3,
        2 * spec.manoeuvres.len(),
        cpu * 1e3,
        wall * 1e3
    );
    let with_sim = format!("load_cases_from = \"simulation\"\n{text}");
    let d = coupler_design::design::parse("designs/ngw.toml", &with_sim).expect("parses");
    let (wall, cpu) = time(5, || {
        std::hint::black_box(coupler_design::analyse(d.clone()));
    });
    println!(
        "analyse() with load_cases_from = \"simulation\" (the file's pass and the sizing passes, four runs each): {:.1} ms CPU, {:.1} ms wall",
        cpu * 1e3,
        wall * 1e3
    );
}
