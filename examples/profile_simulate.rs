//! Profiling helper for the time-domain simulation: `profile_simulate NAME 1|0 N` runs one
//! manoeuvre of designs/ngw.toml (with the device: 1) N times
//! (`valgrind --tool=callgrind target/release/examples/profile_simulate "2 B" 1 1`);
//! `profile_simulate all` prints every run's summary figures at full precision, to compare two
//! builds of the plant.

/// The allocator the binary uses (src/main.rs).
#[global_allocator]
static GLOBAL: coupler_design::alloc::Allocator = coupler_design::alloc::Allocator;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/designs/ngw.toml")).unwrap();
    let d = coupler_design::design::parse("designs/ngw.toml", &text).unwrap();
    let a = coupler_design::analyse(d.clone());
    let caps = coupler_design::simulate::Capacities::from_devices(&a.device_results);
    let spec = d.simulation.as_ref().unwrap();
    let name = args.get(1).map_or("all", |s| s.as_str());
    if name == "all" {
        for m in &spec.manoeuvres {
            for with in [true, false] {
                let r = coupler_design::simulate::run(&d, spec, &caps, m, with, 0.0).unwrap();
                let s = &r.summary;
                println!(
                    "{:<16} {:<5} final {:.9} peak {:.9} t90 {:?} shortfall {:.9} V {:.9} sprocket {:.6}/{:.6} \
                     power {:.6}/{:.6} sun {:.6}/{:.6} clutch {:?} energy {:?} residual {:.3e}",
                    m.name,
                    with,
                    s.final_yaw_rate_rad_s,
                    s.peak_yaw_rate_rad_s,
                    s.time_to_90pct_yaw_s,
                    s.yaw_shortfall_rad,
                    s.final_speed_kmh,
                    s.sides[0].sprocket_torque_nm,
                    s.sides[1].sprocket_torque_nm,
                    s.sides[0].sprocket_power_kw,
                    s.sides[1].sprocket_power_kw,
                    s.sides[0].sun_torque_nm,
                    s.sides[1].sun_torque_nm,
                    s.element_torque_nm,
                    s.energy_j,
                    s.energy_residual
                );
            }
        }
        return;
    }
    let m = spec.manoeuvres.iter().find(|m| m.name == name).unwrap();
    let with = args.get(2).is_none_or(|s| s == "1");
    let n: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    for _ in 0..n {
        std::hint::black_box(coupler_design::simulate::run(&d, spec, &caps, m, with, 0.0).unwrap());
    }
}
