//! Validation against the paper's Table 7 (geometric sizes of each gear pair, mm) and the
//! stage data of section 3.3.1 (m_n = 2.5, a = 70 mm, β = 15.3589°), from designs/ngw.toml.
//!
//! Table 7 prints three decimals: ±0.0005, except where the paper derives a value from an
//! already rounded one (d_b from the rounded d: 44.074 · cos α_t = 41.2337 prints 41.234 where
//! the unrounded d gives 41.2345), which carries ±0.001. Values that do not follow from the
//! stated data keep the paper's number beside ours and the reason.

mod common;

use coupler_design::gears::stage::GearSet;

fn set() -> GearSet {
    let a = common::ngw();
    a.gear_stage.chosen.and_then(|c| c.gear_set).expect("the paper's stage builds")
}

fn within(name: &str, ours: f64, paper: f64, tol: f64) {
    assert!((ours - paper).abs() <= tol, "{name}: ours {ours:.4}, Table 7 prints {paper} (±{tol})");
}

fn differs(name: &str, ours: f64, hand: f64, paper: f64, reason: &str) {
    assert!((ours - hand).abs() <= 5e-4, "{name}: ours {ours:.4}, hand calculation {hand:.4}");
    assert!((ours - paper).abs() > 5e-4, "{name}: now matches Table 7's {paper}; drop the note ({reason})");
}

#[test]
fn section_3_3_1_stage_data() {
    let g = set();
    assert_eq!((g.teeth.sun, g.teeth.planet, g.teeth.ring, g.planets), (17, 37, 91, 3));
    // i = 1 + 91/17 = 6.35294, printed 6.353; error (6.35294/6.35 − 1) = 0.046 %, printed 0.05 %.
    within("ratio", g.ratio, 6.353, 5e-4);
    within("ratio error %", g.ratio_error_pct, 0.05, 0.005);
    assert_eq!(g.normal_module_mm, 2.5);
    within("centre distance", g.center_distance_mm, 70.0, 1e-9);
    // cos β = 2.5 · (17 + 37)/(2 · 70) = 0.964286 → β = 15.35889°, printed 15.3589.
    within("helix angle", g.helix_angle_deg, 15.3589, 5e-5);
}

#[test]
fn table_7_reference_tip_root_diameters_and_widths() {
    let g = set();
    within("d1", g.sun.reference_diameter_mm, 44.074, 5e-4);
    within("d2", g.planet.reference_diameter_mm, 95.926, 5e-4);
    within("d3", g.ring.reference_diameter_mm, 235.926, 5e-4);
    within("da1", g.sun.tip_diameter_mm, 49.074, 5e-4);
    within("da2", g.planet.tip_diameter_mm, 100.926, 5e-4);
    within("df1", g.sun.root_diameter_mm, 37.824, 5e-4);
    within("df2", g.planet.root_diameter_mm, 89.676, 5e-4);
    within("df3", g.ring.root_diameter_mm, 242.176, 5e-4);
    assert_eq!((g.sun.face_width_mm, g.planet.face_width_mm, g.ring.face_width_mm), (43.0, 48.0, 43.0));
}

#[test]
fn table_7_base_diameters() {
    let g = set();
    // d_b1 from the rounded d1 (see the module doc): ±0.001.
    within("db1", g.sun.base_diameter_mm, 41.234, 1e-3);
    // α_t = atan(tan 20°/cos β) = 20.6790°, cos α_t = 0.935573:
    // d_b2 = 95.9259 · 0.935573 = 89.7457; d_b3 = 235.9259 · 0.935573 = 220.7260.
    const WHY: &str = "Table 7's d_b2 and d_b3 are d · 0.93741 = d cos 20.38°, a pressure angle that fits neither \
         α_n = 20° nor the α_t = 20.68° its own d_b1 = 41.234 uses; with one basic rack all three gears share α_t";
    differs("db2", g.planet.base_diameter_mm, 95.925_926 * 0.935_573, 89.922, WHY);
    differs("db3", g.ring.base_diameter_mm, 235.925_926 * 0.935_573, 221.159, WHY);
}

#[test]
fn table_7_ring_tip_diameter() {
    let g = set();
    // Without correction d_a3 = d3 − 2 m_n = 230.926; the paper's 231.320 is corrected but its
    // method is not stated. Ours, the handbook correction with the transverse pressure angle:
    // Δh_a* = 1/(91 tan² 20.679°) = 1/(91 · 0.142469) = 0.077133;
    // d_a3 = 235.9259 − 2 · 2.5 · (1 − 0.077133) = 231.3116.
    // (With α_n = 20° instead: 231.3407; the paper's value lies between.)
    let hand = 235.925_926 - 5.0 * (1.0 - 1.0 / (91.0 * 0.142_469));
    differs("da3", g.ring.tip_diameter_mm, hand, 231.320, "Table 7's ring tip correction method is not stated");
    within("da3 within 0.01 mm of the paper", g.ring.tip_diameter_mm, 231.320, 0.01);
    within("Δh_a*", g.ring_tip_correction_modules, 0.077_133, 1e-6);
}

#[test]
fn eq_8_reproduces_the_papers_module_with_stated_assumptions() {
    // Hand calculation with designs/ngw.toml's inputs: T = 291.44 N·m (0.5 B dynamic, outer,
    // the largest sun torque) / 3 planets = 97.147 N·m; K_m = 11.5, K_A = 1.5, K_FΣ = 1.8,
    // K_Fp = 1.15; z_v = 17/cos³ 15.3589° = 18.960 → Y_Fa1 = 2.91 − 0.960 · 0.06 = 2.8524
    // (Table 10-5 between z_v 18 and 19); φ_d = 43/44.0741 = 0.97563; σ_Flim = 500 N/mm².
    // X = 97.147 · 1.5 · 1.8 · 1.15 · 2.8524/(0.97563 · 289 · 500) = 0.006268; ∛X = 0.18275;
    // m = 11.5 · 0.18275 = 2.1016 mm → 2.5 mm (series I, next below 2.0).
    let a = common::ngw();
    let c = a.gear_stage.chosen.as_ref().unwrap();
    let s = c.sizing.as_ref().unwrap();
    assert!((s.calculated_mm - 2.1016).abs() < 5e-4, "{}", s.calculated_mm);
    assert_eq!(s.chosen_mm, 2.5);
    assert_eq!(a.gear_stage.sun_load.load_case, "0.5 B dynamic");
    assert!((s.inputs.y_fa1 - 2.8524).abs() < 1e-4);
    // The chosen 2.5 mm holds while m_calc lies in (2.0, 2.5]: K_A from
    // 1.5 · (2.0/2.1016)³ = 1.293 to 1.5 · (2.5/2.1016)³ = 2.525.
    let ka = s.ranges.iter().find(|r| r.factor == "application_factor").unwrap();
    assert!((ka.low - 1.293).abs() < 1e-3 && (ka.high - 2.525).abs() < 1e-3, "{ka:?}");
}

#[test]
fn ring_form_diameter_from_a_shaper_cutter_by_hand() {
    // With planetary.ring_cutter_teeth = 25 (x0 = 0, tip 1.25 m_n above its pitch circle, the
    // ring's basic rack dedendum): the cutter meets the ring at α_t = 20.6790° (x0 + x_ring = 0);
    // r_b0 = 25 · 2.59259 · cos α_t / 2 = 30.3195, r_a0 = 32.4074 + 3.125 = 35.5324 mm;
    // the cutter tip reaches √(r_a0² − r_b0²) − r_b0 tan α_t = 6.0919 mm beyond the pitch point
    // on the line of action; the ring's r_b = 110.3630, so its form circle is
    // d_Ff = 2 √(r_b² + (r_b tan α_t + 6.0919)²) = 241.293 mm. The planet's tip (r_a = 50.4630,
    // r_b = 44.8729) reaches √(r_a² − r_b²) − r_b tan α_t = 6.148 mm beyond the pitch point:
    // d_Nf = 2 √(110.3630² + (110.3630 tan α_t + 6.148)²) = 240.543 mm, inside the form
    // circle, so contact stays on the ring's involute.
    let text = common::ngw_text().replacen(
        "ring_tip_correction = \"handbook\"",
        "ring_tip_correction = \"handbook\"\nring_cutter_teeth = 25",
        1,
    );
    let a = coupler_design::analyse(coupler_design::design::parse("t.toml", &text).unwrap());
    let g = a.gear_stage.chosen.unwrap().gear_set.unwrap();
    let ff = g.ring.root_form_diameter_mm.unwrap();
    assert!((ff - 241.293).abs() < 1e-3, "{ff}");
    let c = g.conditions.iter().find(|c| c.name == "contact on the involute: ring in planet–ring").unwrap();
    assert!(c.pass, "{}", c.detail);
    let nf = g.planet_ring.active_root_diameters_mm[1];
    assert!((nf - 240.543).abs() < 1e-3, "{nf}");
}
