//! The long run of the fuzz harness (issue 9): `cargo run --release --example fuzz --
//! --cases N --seed S [--from K] [--threads T]` runs N mutants of the bundled designs and prints
//! the tally and every failure (with its mutant). Cases are numbered, so a run can be continued
//! or split: `--from K` starts at case K of the same seed. `--threads T` (default: the
//! machine's available parallelism) runs the cases on T threads; the tally, the refusals and
//! the failure list are the same for any T (see `fuzz_support::campaign_threads`). Exit code 1
//! when any case failed.

#[path = "../tests/fuzz_support/mod.rs"]
mod fuzz_support;

/// The allocator of the `coupler-design` binary (src/main.rs), so that the run allocates as the
/// CLI does.
#[global_allocator]
static GLOBAL: coupler_design::alloc::Allocator = coupler_design::alloc::Allocator;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let get = |flag: &str, default: u64| {
        args.iter().position(|a| a == flag).and_then(|i| args.get(i + 1)).map_or(default, |v| {
            v.replace('_', "").parse().unwrap_or_else(|_| panic!("{flag} takes a whole number, not {v}"))
        })
    };
    let cases = get("--cases", 100_000);
    let seed = get("--seed", 0x00C0_FFEE);
    let from = get("--from", 0);
    let chunk = get("--report-every", 100_000).max(1);
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get() as u64);
    let threads = get("--threads", cores).max(1) as usize;
    let keep = 50;
    println!("{cases} cases from case {from}, seed {seed:#x}, on {threads} thread(s)");
    let start = std::time::Instant::now();
    let mut total = fuzz_support::Tally::default();
    let mut done = 0;
    while done < cases {
        let n = chunk.min(cases - done);
        let t = fuzz_support::campaign_threads(seed, n, from + done, keep, threads);
        done += n;
        let (refusals, failures) = (total.refusals.len(), total.failures.len());
        total.merge(t, keep);
        for r in &total.refusals[refusals..] {
            println!("REFUSED (non-finite result): {r}");
        }
        for f in &total.failures[failures..] {
            println!("FAILURE {} case {}: {}\n--- mutant ---\n{}\n---", f.0, f.1, f.2, f.3);
        }
        let s = start.elapsed().as_secs_f64();
        println!(
            "{} cases ({} to {}) in {s:.1} s, {:.0} cases/s: {} syntax, {} invalid, {} analysed, {} non-finite refused, {} failed",
            total.cases,
            from,
            from + done,
            total.cases as f64 / s,
            total.syntax,
            total.invalid,
            total.analysed,
            total.non_finite_refused,
            total.failed
        );
    }
    // Where the time goes: each bundled design's share of the cases and of the threads' time.
    let busy: u64 = total.per_seed.values().map(|v| v.2).sum();
    println!("per design: cases, analysed, mean time per case, share of the time");
    for (file, (n, analysed, ns)) in &total.per_seed {
        println!(
            "  {file:<40} {n:>9} {analysed:>9} {:>9.1} µs {:>5.1} %",
            *ns as f64 / 1e3 / (*n).max(1) as f64,
            100.0 * *ns as f64 / busy.max(1) as f64
        );
    }
    std::process::exit(if total.failed == 0 { 0 } else { 1 });
}
