//! The drivetrain's report content (`[design] kind = "drivetrain"`, the paper's device): the
//! load cases, the coupling, the steering motor, the device torques, the gear stage, the
//! ratings, the EM clutches and brake as document blocks, and the CSV folder's tables.
//! Nothing here computes or renders: the numbers are the pipeline's, the text the exporters'.

use crate::Analysis;
use crate::design::symbol::Symbol;
use crate::ids::{Side, sides};
use crate::report::document::{Align, Block, DataTable, Section, SectionId, Table};
use crate::report::format::{num, precise as n};
use crate::vehicle::coupling::SideCoupling;

/// The sections of `loads` (load cases, coupling, steering motor, device torques, notes).
pub(crate) fn load_sections(a: &Analysis) -> Vec<Section> {
    load_sections_for(a, &|_| true)
}

/// [`load_sections`], each section whose id `shows` refuses left with its id and title only
/// (see [`sections_for`]).
fn load_sections_for(a: &Analysis, shows: &dyn Fn(SectionId) -> bool) -> Vec<Section> {
    let mut out = Vec::new();
    let mut s = Section::new(SectionId::Loads, "load cases");
    if shows(s.id) {
        s.table(load_case_table(a).captioned("load cases (Eqs. (1)–(7), analogue of Table 3)"));
    }
    out.push(s);
    let mut s = Section::new(SectionId::Coupling, "coupling");
    if shows(s.id) {
        s.table(
            coupling_table(a).captioned("coupling (Table 5, Fig. 9, analogue of Table 6); motor-equivalent torques"),
        );
    }
    out.push(s);
    let mut s = Section::new(SectionId::Motor, "steering motor");
    if shows(s.id) {
        s.table(steering_motor_table(a).captioned("steering motor"));
    }
    out.push(s);
    let mut s = Section::new(SectionId::Torques, "device torques");
    if shows(s.id) {
        s.table(devices_table(a).captioned("devices (section 3.4)"));
    }
    out.push(s);
    let mut s = Section::new(SectionId::Notes, "notes");
    if shows(s.id) {
        s.push(Block::Line(match a.r0_m {
            Some(r0) => format!("R0 (Eq. (7), inner track force zero): {} m", num(r0, 2)),
            None => "R0 (Eq. (7)): no radius above B/2 makes the inner track force zero".to_string(),
        }));
        if !a.notes.is_empty() {
            s.push(Block::Para("notes:".into()));
            s.extend(super::document::note_items(&a.notes));
        }
    }
    out.push(s);
    out
}

/// Every section of `check`: those of `loads`, then the gear stage, the ratings, the drawing
/// data, the EM clutches and brake, the life over the duty, the checks and the verdict.
pub fn sections(a: &Analysis) -> Vec<Section> {
    sections_for(a, &|_| true)
}

/// [`sections`], with the content only of those whose id `shows` accepts: the others keep their
/// id and title, with no blocks, so that the document lists the same sections (`check
/// --detail`'s names) without building text the terminal does not show (the sections of
/// `check` without `--detail` were 1.2 M instructions, a seventh of the run).
pub(crate) fn sections_for(a: &Analysis, shows: &dyn Fn(SectionId) -> bool) -> Vec<Section> {
    let mut out = load_sections_for(a, shows);
    let notes = out.pop();
    let mut s = Section::new(SectionId::Gears, "gear set and geometry");
    if shows(s.id) {
        s.extend(gear_stage(a));
    }
    out.push(s);
    let mut s = Section::new(SectionId::Ratings, "ratings and load factors");
    if shows(s.id) {
        s.extend(ratings(a));
    }
    out.push(s);
    if let Some(d) = &a.drawings {
        let mut s = Section::new(SectionId::Drawings, "drawing data");
        if shows(s.id) {
            s.extend(super::drawing::text(d));
        }
        out.push(s);
    }
    if let Some(sc) = &a.scuffing {
        let mut s = Section::new(SectionId::Scuffing, "scuffing");
        if shows(s.id) {
            s.extend(super::scuffing::text(sc));
        }
        out.push(s);
    }
    if !a.efficiency.is_empty() {
        let mut s = Section::new(SectionId::Efficiency, "mesh efficiency per load case");
        if shows(s.id) {
            s.extend(super::scuffing::efficiency_text(&a.efficiency));
        }
        out.push(s);
    }
    let mut s = Section::new(SectionId::Clutches, "EM clutches and brake");
    if shows(s.id) {
        s.extend(device_design(a));
    }
    out.push(s);
    if let Some(l) = &a.life {
        let mut s = Section::new(SectionId::Life, "life over the duty");
        if shows(s.id) {
            s.extend(super::life::text(l));
        }
        out.push(s);
    }
    out.extend(notes);
    out
}

/// The CSV folder's tables, in the folder's order.
pub fn data(a: &Analysis) -> Vec<DataTable> {
    let mut out = vec![load_cases_data(a), coupling_data(a)];
    if let Some(g) = a.gear_stage.chosen.as_ref().and_then(|c| c.gear_set.as_ref()) {
        out.extend([gears_data(g), meshes_data(g), planets_data(g)]);
    }
    if let Some(r) = &a.rating {
        out.push(ratings_data(r));
    }
    out.push(devices_data(a));
    if let Some(l) = &a.life {
        out.extend(super::life::data(l));
    }
    if let Some(d) = &a.drawings {
        out.extend(super::drawing::data(d));
    }
    if let Some(sc) = &a.scuffing {
        out.push(super::scuffing::data(sc));
    }
    if !a.efficiency.is_empty() {
        out.push(super::scuffing::efficiency_data(&a.efficiency));
    }
    out.push(super::document::checks_data(&a.checks));
    out.push(super::document::notes_data(&a.notes));
    out.push(super::document::defaulted_data(&a.design.defaulted));
    out
}

fn load_cases_data(a: &Analysis) -> DataTable {
    let mut t = DataTable::new(
        "load_cases.csv",
        &[
            "load_case",
            "regime",
            "radius_m",
            "speed_kmh",
            "yaw_rate_rad_s",
            "side",
            "direction",
            "force_n",
            "motor_torque_nm",
            "motor_speed_rpm",
            "motor_power_kw",
            "within_peak_envelope",
        ],
    );
    for l in &a.load_cases {
        for (side, s) in sides(&l.outer, &l.inner) {
            t.add_row(vec![
                l.name.clone(),
                l.regime.as_str().into(),
                n(l.radius_m),
                n(l.speed_kmh),
                n(l.yaw_rate_rad_s),
                side.as_str().into(),
                s.direction.as_str().into(),
                n(s.force_n),
                n(s.motor_torque_nm),
                n(s.motor_speed_rpm),
                n(s.motor_power_kw),
                s.limits.within_peak().to_string(),
            ]);
        }
    }
    t
}

fn coupling_data(a: &Analysis) -> DataTable {
    let mut t = DataTable::new(
        "coupling.csv",
        &[
            "load_case",
            "side",
            "mode",
            "needed_mode",
            "required_torque_nm",
            "propulsion_torque_nm",
            "propulsion_speed_rpm",
            "steering_motor_torque_nm",
            "steering_motor_speed_rpm",
            "steering_motor_power_kw",
            "ring_torque_nm",
            "ring_speed_rpm",
            "unmet_torque_nm",
            "unmet_power_kw",
        ],
    );
    for c in &a.couplings {
        for (side, x) in sides(&c.outer, &c.inner) {
            t.add_row(vec![
                c.name.clone(),
                side.as_str().into(),
                x.mode.as_str().into(),
                x.needed_mode.as_str().into(),
                n(x.required.torque_nm),
                n(x.propulsion.torque_nm),
                n(x.propulsion.speed_rpm),
                n(x.steering_motor.torque_nm),
                n(x.steering_motor.speed_rpm),
                n(x.steering_motor.power_kw),
                n(x.ring_torque_nm),
                n(x.ring_speed_rpm),
                n(x.unmet_torque_nm),
                n(x.unmet_power_kw),
            ]);
        }
    }
    t
}

fn gears_data(g: &crate::gears::stage::GearSet) -> DataTable {
    let mut t = DataTable::new(
        "gears.csv",
        &[
            "gear",
            "teeth",
            "profile_shift",
            "reference_diameter_mm",
            "base_diameter_mm",
            "tip_diameter_mm",
            "root_diameter_mm",
            "face_width_mm",
            "virtual_teeth",
            "tip_normal_thickness_mm",
        ],
    );
    for (name, r) in [("sun", &g.sun), ("planet", &g.planet), ("ring", &g.ring)] {
        t.add_row(vec![
            name.into(),
            r.teeth.to_string(),
            n(r.profile_shift),
            n(r.reference_diameter_mm),
            n(r.base_diameter_mm),
            n(r.tip_diameter_mm),
            n(r.root_diameter_mm),
            n(r.face_width_mm),
            n(r.virtual_teeth),
            n(r.tip_normal_thickness_mm),
        ]);
    }
    t
}

fn meshes_data(g: &crate::gears::stage::GearSet) -> DataTable {
    let mut t = DataTable::new(
        "meshes.csv",
        &[
            "mesh",
            "working_center_distance_mm",
            "working_pressure_angle_deg",
            "contact_ratio_alpha",
            "contact_ratio_beta",
            "contact_ratio_gamma",
        ],
    );
    for (name, m) in [("sun_planet", &g.sun_planet), ("planet_ring", &g.planet_ring)] {
        t.add_row(vec![
            name.into(),
            n(m.working_center_distance_mm),
            n(m.working_pressure_angle_deg),
            n(m.contact_ratio_alpha),
            n(m.contact_ratio_beta),
            n(m.contact_ratio_gamma),
        ]);
    }
    t
}

/// The planets' positions and mesh phases (docs/tooth-search.md for the convention).
fn planets_data(g: &crate::gears::stage::GearSet) -> DataTable {
    let mut t = DataTable::new(
        "planets.csv",
        &["planet", "angle_deg", "sun_mesh_phase", "ring_mesh_phase", "sun_mesh_lag", "ring_mesh_lag"],
    );
    for p in &g.phasing.planets {
        t.add_row(vec![
            p.planet.to_string(),
            n(p.angle_deg),
            n(p.sun_mesh_phase),
            n(p.ring_mesh_phase),
            n(p.sun_mesh_lag),
            n(p.ring_mesh_lag),
        ]);
    }
    t
}

fn ratings_data(r: &crate::rating::planetary::StageRating) -> DataTable {
    let symbols: Vec<Symbol> =
        r.rows.first().map(|row| row.factors.entries().map(|(k, _)| k).collect()).unwrap_or_default();
    let keys: Vec<&str> = symbols.iter().map(|k| k.as_str()).collect();
    let mut header: Vec<&str> = vec![
        "mesh",
        "load_case",
        "side",
        "gear",
        "sigma_h_mpa",
        "sigma_hp_mpa",
        "s_h",
        "sigma_f_mpa",
        "sigma_fp_mpa",
        "s_f",
    ];
    header.extend(&keys);
    let mut t = DataTable::new("ratings.csv", &header);
    for row in &r.rows {
        let mut v = vec![
            row.mesh.as_str().into(),
            row.load_case.clone(),
            crate::ids::side_text(row.side).into(),
            row.gear.as_str().into(),
            n(row.sigma_h_mpa),
            n(row.sigma_hp_mpa),
            n(row.s_h),
            n(row.sigma_f_mpa),
            n(row.sigma_fp_mpa),
            n(row.s_f),
        ];
        v.extend(symbols.iter().map(|&k| row.factors.value(k).map_or(String::new(), n)));
        t.add_row(v);
    }
    t
}

fn devices_data(a: &Analysis) -> DataTable {
    let mut t = DataTable::new(
        "devices.csv",
        &[
            "device",
            "static_torque_nm",
            "required_dynamic_nm",
            "slip_speed_rpm",
            "outer_diameter_mm",
            "inner_diameter_mm",
            "friction_surfaces",
            "axial_force_n",
            "envelope_diameter_mm",
            "envelope_length_mm",
            "energy_j",
            "temperature_rise_k",
            "catalogue_size",
            "pass",
        ],
    );
    for (name, d) in [
        ("clutch_1", &a.device_results.clutch_1),
        ("clutch_2", &a.device_results.clutch_2),
        ("brake_1", &a.device_results.brake_1),
    ] {
        let p = d.design.as_ref();
        let e = d.engagement.as_ref();
        t.add_row(vec![
            name.into(),
            n(d.duty.static_torque_nm),
            n(d.required_dynamic_nm),
            n(d.duty.slip_speed_rpm),
            p.map_or(String::new(), |p| n(p.outer_diameter_mm)),
            p.map_or(String::new(), |p| n(p.inner_diameter_mm)),
            p.map_or(String::new(), |p| p.friction_surfaces.to_string()),
            p.map_or(String::new(), |p| n(p.axial_force_n)),
            p.map_or(String::new(), |p| n(p.envelope_diameter_mm)),
            p.map_or(String::new(), |p| n(p.envelope_length_mm)),
            e.map_or(String::new(), |e| n(e.energy_j)),
            e.map_or(String::new(), |e| n(e.temperature_rise_k)),
            d.catalogue_choice.as_ref().map_or(String::new(), |c| c.size.size.clone()),
            d.pass.to_string(),
        ]);
    }
    t
}

/// The load-case table, the analogue of the paper's Table 3.
pub(crate) fn load_case_table(a: &Analysis) -> Table {
    let mut t = Table::new(&[
        "load case",
        "R [m]",
        "V [km/h]",
        "T_o [N·m]",
        "T_i [N·m]",
        "n_o [1/min]",
        "n_i [1/min]",
        "P_o [kW]",
        "P_i [kW]",
        "inner track",
        "beyond peak envelope",
    ]);
    for l in &a.load_cases {
        let mut beyond = Vec::new();
        for (side, s) in sides(&l.outer, &l.inner) {
            for e in &s.limits.peak {
                beyond.push(format!("{side} {} +{}%", e.limit.as_str().replace('_', " "), num(e.excess_pct, 0)));
            }
        }
        t.add_row(vec![
            l.name.clone(),
            num(l.radius_m, 2),
            num(l.speed_kmh, 2),
            num(l.outer.motor_torque_nm, 1),
            num(l.inner.motor_torque_nm, 1),
            num(l.outer.motor_speed_rpm, 0),
            num(l.inner.motor_speed_rpm, 0),
            num(l.outer.motor_power_kw, 2),
            num(l.inner.motor_power_kw, 2),
            l.inner.direction.as_str().to_string(),
            if beyond.is_empty() { "-".to_string() } else { beyond.join(", ") },
        ]);
    }
    t.right_from(1);
    t.align(9, Align::Left);
    t.align(10, Align::Left);
    t
}

fn coupling_row(case: &str, side: Side, s: &SideCoupling) -> Vec<String> {
    vec![
        case.to_string(),
        side.to_string(),
        if s.mode == s.needed_mode {
            s.mode.as_str().to_string()
        } else {
            format!("{} (needs {})", s.mode.as_str(), s.needed_mode.as_str())
        },
        num(s.required.torque_nm, 1),
        num(s.without.torque_nm, 1),
        num(s.without.speed_rpm, 0),
        num(s.without.power_kw, 1),
        num(s.propulsion.torque_nm, 1),
        num(s.propulsion.speed_rpm, 0),
        num(s.steering_motor.torque_nm, 1),
        num(s.steering_motor.speed_rpm, 0),
        num(s.steering_motor.power_kw, 1),
        num(s.unmet_torque_nm, 1),
        num(s.unmet_power_kw, 1),
    ]
}

/// The coupling table, the analogue of the paper's Table 6.
pub(crate) fn coupling_table(a: &Analysis) -> Table {
    let mut t = Table::new(&[
        "load case",
        "side",
        "mode",
        "required T [N·m]",
        "without: T [N·m]",
        "n [1/min]",
        "P [kW]",
        "with: T_prop [N·m]",
        "n_prop [1/min]",
        "T_s [N·m]",
        "n_s [1/min]",
        "P_s [kW]",
        "unmet T [N·m]",
        "unmet P [kW]",
    ]);
    for c in &a.couplings {
        t.add_row(coupling_row(&c.name, Side::Outer, &c.outer));
        t.add_row(coupling_row("", Side::Inner, &c.inner));
    }
    t.right_from(3);
    t
}

/// The steering motor in each case.
pub(crate) fn steering_motor_table(a: &Analysis) -> Table {
    let mut t = Table::new(&["load case", "serves", "T_s [N·m]", "n_s [1/min]", "P_s [kW]", "available [N·m]", "why"]);
    for c in &a.couplings {
        let s = &c.steering_motor;
        t.add_row(vec![
            c.name.clone(),
            s.serves.to_string(),
            num(s.point.torque_nm, 1),
            num(s.point.speed_rpm, 0),
            num(s.point.power_kw, 1),
            num(s.available_torque_nm, 1),
            s.reason.clone(),
        ]);
    }
    t.right_from(2);
    t.align(6, Align::Left);
    t
}

/// Required device torques (section 3.4).
pub(crate) fn devices_table(a: &Analysis) -> Table {
    let mut t = Table::new(&["device", "carries", "required T [N·m]", "governing load case", "side"]);
    for (name, what, d) in [
        ("EM clutch 1", "steering motor → ring (power coupling)", &a.devices.clutch_1),
        ("EM clutch 2", "steering motor → sun (torque coupling)", &a.devices.clutch_2),
        ("brake 1", "holds the ring", &a.devices.brake_1),
    ] {
        t.add_row(vec![
            name.to_string(),
            what.to_string(),
            num(d.required_torque_nm, 1),
            d.governing_load_case.clone().unwrap_or_else(|| "-".into()),
            crate::ids::side_text(d.governing_side).to_string(),
        ]);
    }
    t.align(2, Align::Right);
    t
}

/// The gear-set summary, sizing, geometry (analogue of Table 7) and mesh tables.
/// The geometry table (ISO 21771, analogue of Table 7) and the meshes table of a gear set.
pub(crate) fn gear_set_tables(g: &crate::gears::stage::GearSet) -> Vec<Block> {
    let mut out = Vec::new();
    let mut t = Table::new(&[
        "gear",
        "z",
        "x",
        "d [mm]",
        "d_b [mm]",
        "d_a [mm]",
        "d_f [mm]",
        "d_Ff [mm]",
        "b [mm]",
        "z_n",
        "s_an [mm]",
        "k",
        "W_k [mm]",
    ]);
    for (name, r) in [("sun", &g.sun), ("planet", &g.planet), ("ring (internal)", &g.ring)] {
        t.add_row(vec![
            name.to_string(),
            r.teeth.to_string(),
            num(r.profile_shift, 4),
            num(r.reference_diameter_mm, 3),
            num(r.base_diameter_mm, 3),
            num(r.tip_diameter_mm, 3),
            num(r.root_diameter_mm, 3),
            r.root_form_diameter_mm.map_or("-".into(), |v| num(v, 3)),
            num(r.face_width_mm, 1),
            num(r.virtual_teeth, 2),
            num(r.tip_normal_thickness_mm, 3),
            r.span_teeth.map_or("-".into(), |k| k.to_string()),
            r.base_tangent_length_mm.map_or("-".into(), |v| num(v, 3)),
        ]);
    }
    t.right_from(1);
    out.push(Block::Table(t.captioned("geometry (ISO 21771, analogue of Table 7)")));
    let mut t = Table::new(&[
        "mesh",
        "a_w [mm]",
        "α_wt [deg]",
        "ε_α",
        "ε_β",
        "ε_γ",
        "tip clearances [mm]",
        "interference margin [mm]",
        "G_s",
    ]);
    for (name, m) in [("sun–planet", &g.sun_planet), ("planet–ring", &g.planet_ring)] {
        t.add_row(vec![
            name.to_string(),
            num(m.working_center_distance_mm, 3),
            num(m.working_pressure_angle_deg, 4),
            num(m.contact_ratio_alpha, 3),
            num(m.contact_ratio_beta, 3),
            num(m.contact_ratio_gamma, 3),
            format!("{} / {}", num(m.tip_clearances_mm[0], 3), num(m.tip_clearances_mm[1], 3)),
            num(m.involute_interference_margin_mm, 3),
            m.tip_overlap_g_s.map_or("-".into(), |v| num(v, 4)),
        ]);
    }
    t.right_from(1);
    out.push(Block::Table(t.captioned("meshes")));
    out
}

/// The gear set blocks: how the tooth counts were chosen, the set, its Eq. (8) sizing.
pub fn gear_stage(a: &Analysis) -> Vec<Block> {
    let st = &a.gear_stage;
    let mut out = Vec::new();
    let Some(c) = &st.chosen else {
        out.push(Block::Para(format!("gear set: {}", st.choice)));
        return out;
    };
    let Some(g) = &c.gear_set else {
        out.push(Block::Para(format!(
            "gear set {}/{}/{}: cannot be built: {}",
            c.teeth.sun, c.teeth.planet, c.teeth.ring, c.reason
        )));
        return out;
    };
    out.push(Block::Para(format!(
        "gear set ({}): z = {}/{}/{} (sun/planet/ring), {} planets, i = {:.4} ({:+.3} %), m_n = {} mm, β = {:.4}° ({}), a_w = {:.3} mm",
        st.choice,
        g.teeth.sun,
        g.teeth.planet,
        g.teeth.ring,
        g.planets,
        g.ratio,
        g.ratio_error_pct,
        g.normal_module_mm,
        g.helix_angle_deg,
        g.helix_source,
        g.center_distance_mm
    )));
    if let Some(s) = &c.sizing {
        let caption = format!(
            "module sizing (the paper's Eq. (8)): m = {:.3} mm → {} mm ({}); T = {:.1} N·m / {} planets from \"{}\" ({})",
            s.calculated_mm,
            s.chosen_mm,
            s.chosen_from,
            st.sun_load.torque_nm,
            g.planets,
            st.sun_load.load_case,
            st.sun_load.reason
        );
        let mut t = Table::new(&["factor", "value", &format!("range giving m = {} mm", s.chosen_mm)]);
        t.add_row(vec!["K_m".to_string(), num(s.inputs.k_m, 2), "-".into()]);
        for r in &s.ranges {
            let hi = if r.high >= f64::MAX / 2.0 { "∞".to_string() } else { num(r.high, 3) };
            t.add_row(vec![r.factor.to_string(), num(r.value, 4), format!("({}, {hi}]", num(r.low, 3))]);
        }
        t.add_row(vec!["z_sun".to_string(), g.teeth.sun.to_string(), "-".into()]);
        t.right_from(1);
        out.push(Block::Table(t.captioned(caption)));
    }
    out.extend(gear_set_tables(g));
    out.push(Block::Line(format!(
        "planet spacing: {}; phasing: {}",
        g.positions.spacing.as_str(),
        g.phasing.describe()
    )));
    out
}

/// The governing ratings (analogue of Table 8) and the factors behind them.
pub fn ratings(a: &Analysis) -> Vec<Block> {
    let Some(r) = &a.rating else { return Vec::new() };
    vec![governing_table(r), governing_factors_table(r)]
}

/// The governing contact and bending safety of each gear against its minimum (the analogue of
/// the paper's Table 8).
fn governing_table(r: &crate::rating::planetary::StageRating) -> Block {
    let mut t = Table::new(&[
        "mesh",
        "gear",
        "σ_H [MPa]",
        "σ_HP [MPa]",
        "S_H",
        "governing (contact)",
        "σ_F [MPa]",
        "σ_FP [MPa]",
        "S_F",
        "governing (bending)",
        "result",
    ]);
    for g in &r.governing {
        let pass = g.s_h >= r.min_safety.0 && g.s_f >= r.min_safety.1;
        t.add_row_with_verdict(
            vec![
                g.mesh.label().to_string(),
                g.gear.to_string(),
                num(g.sigma_h_mpa, 1),
                num(g.sigma_hp_mpa, 1),
                num(g.s_h, 3),
                g.s_h_case.clone(),
                num(g.sigma_f_mpa, 1),
                num(g.sigma_fp_mpa, 1),
                num(g.s_f, 3),
                g.s_f_case.clone(),
            ],
            pass,
        );
    }
    t.right_from(2);
    for col in [5, 9, 10] {
        t.align(col, Align::Left);
    }
    Block::Table(t.captioned(format!(
        "ratings (ISO 6336-2/-3:2006 method B, analogue of Table 8); S_Hmin = {}, S_Fmin = {}; σ_HP, σ_FP include S_min",
        r.min_safety.0, r.min_safety.1
    )))
}

/// The factors shown for each governing contact case, in the order of ISO 6336-1/-2/-3:2006.
const GOVERNING_FACTORS: [Symbol; 33] = [
    Symbol::FTN,
    Symbol::VMS,
    Symbol::KA,
    Symbol::KGamma,
    Symbol::KV,
    Symbol::KHBeta,
    Symbol::KFBeta,
    Symbol::KHAlpha,
    Symbol::KFAlpha,
    Symbol::ZH,
    Symbol::ZE,
    Symbol::ZEps,
    Symbol::ZBeta,
    Symbol::ZB,
    Symbol::ZD,
    Symbol::ZL,
    Symbol::ZV,
    Symbol::ZR,
    Symbol::ZW,
    Symbol::ZX,
    Symbol::ZNT,
    Symbol::LoadCycles,
    Symbol::YF,
    Symbol::YS,
    Symbol::YBeta,
    Symbol::YDeltaRelT,
    Symbol::YRRelT,
    Symbol::YX,
    Symbol::YNT,
    Symbol::YST,
    Symbol::YM,
    Symbol::CGammaAlpha,
    Symbol::ResonanceRatioN,
];

/// The factors of each governing contact case, gear by gear (ISO 6336-1/-2/-3:2006).
fn governing_factors_table(r: &crate::rating::planetary::StageRating) -> Block {
    let mut header = vec!["factor".to_string()];
    let mut cols: Vec<&crate::rating::planetary::RatingRow> = Vec::new();
    for g in &r.governing {
        if let Some(row) = r.rows.iter().find(|row| {
            row.mesh == g.mesh && row.gear == g.gear && row.load_case == g.s_h_at.0 && row.side == g.s_h_at.1
        }) {
            header.push(format!("{} / {} ({})", g.mesh.label(), g.gear, row.load_case));
            cols.push(row);
        }
    }
    let mut t = Table::new(&header);
    for k in GOVERNING_FACTORS {
        let mut row = vec![k.as_str().to_string()];
        for c in &cols {
            row.push(
                c.factors
                    .value(k)
                    .map_or("-".into(), |v| if k == Symbol::LoadCycles { format!("{v:.3e}") } else { num(v, 4) }),
            );
        }
        t.add_row(row);
    }
    t.right_from(1);
    Block::Table(t.captioned("factors of the governing contact cases (ISO 6336-1/-2/-3:2006)"))
}

/// The devices table (section 3.4): duty, pack, engagement, catalogue, beside the paper.
pub fn device_design(a: &Analysis) -> Vec<Block> {
    let r = &a.device_results;
    let mut t = Table::new(&["", "EM clutch 1", "EM clutch 2", "brake 1"]);
    let all = [&r.clutch_1, &r.clutch_2, &r.brake_1];
    let row = |label: &str, f: &dyn Fn(&crate::clutch::DeviceResult) -> String| {
        let mut v = vec![label.to_string()];
        v.extend(all.iter().map(|d| f(d)));
        v
    };
    let dash = || "-".to_string();
    t.add_row(row("holding torque [N·m]", &|d| num(d.duty.static_torque_nm, 1)));
    t.add_row(row("paper, section 3.4 [N·m]", &|d| num(d.paper.0, 0)));
    t.add_row(row("governing load case", &|d| d.duty.governing_load_case.clone().unwrap_or_else(dash)));
    t.add_row(row("service factor", &|d| num(d.service_factor, 2)));
    t.add_row(row("required dynamic / static [N·m]", &|d| {
        format!("{} / {}", num(d.required_dynamic_nm, 1), num(d.required_static_nm, 1))
    }));
    t.add_row(row("slip speed at engagement [1/min]", &|d| num(d.duty.slip_speed_rpm, 0)));
    t.add_row(row("friction d_o / d_i [mm]", &|d| {
        d.design
            .as_ref()
            .map_or_else(dash, |p| format!("{} / {}", num(p.outer_diameter_mm, 1), num(p.inner_diameter_mm, 1)))
    }));
    t.add_row(row("surfaces / discs", &|d| {
        d.design.as_ref().map_or_else(dash, |p| format!("{} / {}", p.friction_surfaces, p.discs))
    }));
    t.add_row(row("axial force [N]", &|d| d.design.as_ref().map_or_else(dash, |p| num(p.axial_force_n, 0))));
    t.add_row(row("p_max [MPa]", &|d| d.design.as_ref().map_or_else(dash, |p| num(p.max_pressure_mpa, 3))));
    t.add_row(row("magnet force [N] / pole area [mm²]", &|d| {
        d.design
            .as_ref()
            .map_or_else(dash, |p| format!("{} / {}", num(p.magnet_force_n, 0), num(p.armature_area_mm2, 0)))
    }));
    t.add_row(row("envelope Φ × L [mm]", &|d| {
        d.design
            .as_ref()
            .map_or_else(dash, |p| format!("{} × {}", num(p.envelope_diameter_mm, 0), num(p.envelope_length_mm, 0)))
    }));
    t.add_row(row("paper envelope Φ × L [mm]", &|d| format!("{} × {}", num(d.paper.1, 0), num(d.paper.2, 0))));
    t.add_row(row("slip time [s] / energy [J]", &|d| {
        d.engagement.as_ref().map_or_else(dash, |e| format!("{} / {}", num(e.slip_time_s, 3), num(e.energy_j, 0)))
    }));
    t.add_row(row("temperature rise [K]", &|d| {
        d.engagement.as_ref().map_or_else(dash, |e| num(e.temperature_rise_k, 1))
    }));
    t.add_row(row("wear life [engagements]", &|d| {
        d.engagement.as_ref().and_then(|e| e.wear_life_engagements).map_or_else(dash, |w| format!("{w:.2e}"))
    }));
    t.add_row(row("catalogue size", &|d| {
        d.catalogue_choice
            .as_ref()
            .map_or_else(dash, |c| format!("{} ({} × {} mm)", c.size.size, c.size.outer_diameter_mm, c.size.length_mm))
    }));
    t.add_row(row("result", &|d| super::format::pass_fail(d.pass).into()));
    for (i, d) in all.iter().enumerate() {
        t.verdict_cell(i + 1, d.pass);
    }
    // The friction material row, filled here to keep the closure simple.
    let names = [&a.design.clutch_1, &a.design.clutch_2, &a.design.brake_1].map(|s| s.friction_material.name.clone());
    let mut out = vec![Block::Table(
        t.captioned(format!("EM clutches and brake (section 3.4; friction materials: {})", names.join(", "))),
    )];
    for (n, d) in [("EM clutch 1", &r.clutch_1), ("EM clutch 2", &r.clutch_2), ("brake 1", &r.brake_1)] {
        out.push(Block::Item(format!("{n}: {}", d.duty.basis)));
        if let Some(c) = &d.catalogue_choice {
            if !c.smaller_failed.is_empty() {
                out.push(Block::SubItem(format!("smaller sizes failed: {}", c.smaller_failed.join("; "))));
            }
            out.push(Block::SubItem(c.why.clone()));
        }
    }
    out
}
