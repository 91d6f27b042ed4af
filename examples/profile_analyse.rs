//! Profiling helper: the whole pipeline on designs/ngw.toml, from its parsed table, many times
//! (`valgrind --tool=callgrind target/release/examples/profile_analyse 50`).

/// The allocator the binary uses (src/main.rs).
#[global_allocator]
static GLOBAL: coupler_design::alloc::Allocator = coupler_design::alloc::Allocator;

fn main() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/designs/ngw.toml")).unwrap();
    let table = coupler_design::design::parse_toml("designs/ngw.toml", &text).unwrap();
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(50);
    let quiet = std::env::args().nth(2).is_some();
    let once = || {
        let d = coupler_design::design::from_table(
            "designs/ngw.toml",
            std::hint::black_box(&table),
            std::path::Path::new("designs"),
        )
        .unwrap();
        std::hint::black_box(coupler_design::analyse(d));
    };
    for _ in 0..n {
        if quiet { coupler_design::with_quiet(once) } else { once() }
    }
}
