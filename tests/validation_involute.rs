//! Validation rows: high-precision single-gear geometry (ISO 21771), from
//! tests/data/references/involute-single-gear.toml (a copy of shared/references/; computed in
//! 45-digit decimal arithmetic by a public test suite; case A is the pinion of ISO/TR 6336-30
//! Example 1). Every value within 1e-9 relative, as the issue asks: the reference carries 17
//! significant digits and our f64 arithmetic about 15, so 1e-9 is a floor well above rounding.

use coupler_design::gears::involute::{GearSpec, Involute, inv};

const TOL: f64 = 1e-9;

fn reference() -> toml::Table {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/references/involute-single-gear.toml"
    ))
    .unwrap();
    text.parse().unwrap()
}

fn f(t: &toml::Table, k: &str) -> f64 {
    t[k].as_float().or_else(|| t[k].as_integer().map(|i| i as f64)).unwrap_or_else(|| panic!("{k}"))
}

fn close(name: &str, ours: f64, expected: f64) {
    let rel = ((ours - expected) / expected).abs();
    assert!(rel <= TOL, "{name}: ours {ours:.15}, reference {expected:.15}, relative {rel:.2e}");
}

fn gear(case: &toml::Table) -> Involute {
    Involute::new(GearSpec {
        teeth: case["teeth"].as_integer().unwrap() as i32,
        normal_module_mm: f(case, "normal_module_mm"),
        normal_pressure_angle_deg: f(case, "normal_pressure_angle_deg"),
        helix_angle_deg: f(case, "helix_angle_deg"),
        profile_shift: f(case, "profile_shift"),
    })
}

fn check_case(name: &str, full: bool) {
    let r = reference();
    let case = r[name].as_table().unwrap();
    let e = case["expected"].as_table().unwrap();
    let g = gear(case);
    close("transverse_module_mm", g.transverse_module_mm, f(e, "transverse_module_mm"));
    close("reference_diameter_mm", g.reference_diameter_mm, f(e, "reference_diameter_mm"));
    close("base_diameter_mm", g.base_diameter_mm, f(e, "base_diameter_mm"));
    close("transverse_pressure_angle_deg", g.transverse_pressure_angle_deg, f(e, "transverse_pressure_angle_deg"));
    close("base_helix_angle_deg", g.base_helix_angle_deg, f(e, "base_helix_angle_deg"));
    close("transverse_tooth_thickness_mm", g.transverse_tooth_thickness_mm, f(e, "transverse_tooth_thickness_mm"));
    close("normal_tooth_thickness_mm", g.normal_tooth_thickness_mm, f(e, "normal_tooth_thickness_mm"));
    let y = g.at(f(e, "d_y_mm"));
    close("pressure_angle_at_d_y_deg", y.pressure_angle_deg, f(e, "pressure_angle_at_d_y_deg"));
    close("transverse_thickness_at_d_y_mm", y.transverse_thickness_mm, f(e, "transverse_thickness_at_d_y_mm"));
    close("radius_of_curvature_at_d_y_mm", y.radius_of_curvature_mm, f(e, "radius_of_curvature_at_d_y_mm"));
    if full {
        close("inv_transverse_pressure_angle", g.inv_transverse_pressure_angle, f(e, "inv_transverse_pressure_angle"));
        close("transverse_space_width_mm", g.transverse_space_width_mm, f(e, "transverse_space_width_mm"));
        close("normal_space_width_mm", g.normal_space_width_mm, f(e, "normal_space_width_mm"));
        close("helix_angle_at_d_y_deg", y.helix_angle_deg, f(e, "helix_angle_at_d_y_deg"));
    }
}

#[test]
fn case_a_pinion_of_iso_tr_6336_30_example_1() {
    check_case("case_a", true);
}

#[test]
fn case_b_helical_30_degrees() {
    check_case("case_b", false);
}

#[test]
fn involute_of_20_degrees() {
    let r = reference();
    close("inv_20_deg", inv(20f64.to_radians()), f(r["constants"].as_table().unwrap(), "inv_20_deg"));
}
