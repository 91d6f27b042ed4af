//! Profiling helper: rates the sun–planet mesh of the paper's stage in its 2 B case many times
//! (`valgrind --tool=callgrind target/release/examples/profile_rating 2000`).
/// The allocator the binary uses (src/main.rs).
#[global_allocator]
static GLOBAL: coupler_design::alloc::Allocator = coupler_design::alloc::Allocator;

fn main() {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/designs/ngw.toml")).unwrap();
    let design = coupler_design::design::parse("designs/ngw.toml", &text).unwrap();
    let a = coupler_design::analyse(design.clone());
    let g = a.gear_stage.chosen.as_ref().unwrap().gear_set.as_ref().unwrap();
    let c = &a.couplings[6].outer;
    let sp = coupler_design::gears::kinematics::speeds(g.teeth, c.propulsion.speed_rpm, c.ring_speed_rpm);
    let none = coupler_design::rating::Overrides::new();
    let f_t = 2000.0 * c.sun_torque_nm / (g.sun.reference_diameter_mm * 3.0);
    let [mesh, _] = coupler_design::rating::planetary::pair_inputs(&design, g, [3.9e7, 6.0e6, 7.3e6], f_t, &sp, &none);
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(2000);
    for _ in 0..n {
        std::hint::black_box(coupler_design::rating::rate_pair(std::hint::black_box(&mesh)));
    }
}
